// The landing driver and the entry point: mirrors src/solver/landing.rs. One invocation
// integrates one case from tire contact to its physical end, in f32 (read as f64 in an f64
// build, src/gpu/precision.rs). The constants chosen for f32's resolution (ROOT_TOL,
// SAME_ROOT_TOL, TIME_EPS, H_MIN_REL, H_MIN_S, EDGE_EPS) are declared there, with their f64
// values.

// No failure status (mirrors Option<Status>::None).
const NO_STATUS: u32 = 0xffffffffu;
// lavapipe (Mesa's llvmpipe) ends every loop of an invocation once 65,535 loop passes have run
// in all, inner loops included, counted for its SIMD group of 8 lanes together. A case cut short
// that way (STATUS_CUT) runs again from its last snapshot in a later dispatch, each lane with a
// budget of driver passes after which it saves its state and stops (STATUS_SUSPENDED): see
// gpu::runner.

@group(0) @binding(0) var<uniform> opts: SolverParams;
@group(0) @binding(1) var<storage, read> cases: array<CaseParams>;
@group(0) @binding(2) var<storage, read_write> results: array<CaseResult>;
@group(0) @binding(3) var<storage, read> gears: array<GearParams>;
// The batch's sample times and each case's samples, case by case (read and written only in a
// build with HAS_SAMPLES).
@group(0) @binding(6) var<storage, read> sample_times: array<f32>;
@group(0) @binding(7) var<storage, read_write> samples: array<SampleRow>;
// The case this invocation integrates (its samples' place).
var<private> case_index: u32;

// One invocation of a dispatch that resumes cases (a RESUMABLE build): its case, the slot of its
// snapshot and the driver passes it may run before it saves its state.
struct Lane {
    case_at: u32,
    snapshot: u32,
    budget: u32,
    _pad: u32,
}

@group(0) @binding(8) var<storage, read> lanes: array<Lane>;
@group(0) @binding(9) var<storage, read_write> snapshots: array<Snapshot>;
// No snapshot (a batch's first dispatch), and no budget.
const NO_SNAPSHOT: u32 = 0xffffffffu;
const NO_BUDGET: u32 = 0xffffffffu;

// mirrors solver::landing::LandingOde: the case's gear, constants and discrete state, the forces
// of the last evaluation and the evaluation count.
var<private> gear: GearParams;
var<private> cc: CaseConstants;
var<private> disc: Discrete;
var<private> last: Forces;
var<private> evaluations: u32;

// mirrors solver::landing::LandingOde::rhs
fn landing_rhs(t: f32, y: State) -> State {
    evaluations += 1u;
    last = evaluate(cc, disc, t, y);
    return derivative(cc, disc, t, y, last);
}

// mirrors solver::landing::LandingOde::forces
fn landing_forces(t: f32, y: State) -> Forces {
    evaluations += 1u;
    return evaluate(cc, disc, t, y);
}

// mirrors solver::landing::metric_values (reads the crossing under way from `run`)
fn metric_values(y: State, f: Forces) -> Metrics {
    var m = forces_sample(f);
    m[METRIC_UPPER_DISPLACEMENT] = y[IX_Z1];
    if run.crossing != 0u {
        m[METRIC_CROSSING_INCREMENT] = f.ground_force_n - run.crossing_base_n;
        m[METRIC_CROSSING_STRUT_INCREMENT] = f.strut_force_n - run.crossing_base_strut_n;
        m[METRIC_CROSSING_PRESSURE_RISE] = f.dynamic_pressure_pa - run.crossing_base_pa;
    }
    return m;
}

// mirrors solver::landing::Run (the time history is the CPU path's alone; samples at given
// times are run_take_samples'). The two interpolants are Rust's
// `dense: [Option<(Dense, f64)>; 2]`; `end`/`failure` are Rust's `end`.
struct Run {
    dense: array<Dense, 2>,
    dense_end: array<f32, 2>,
    dense_valid: array<u32, 2>,
    broke_out: u32,
    bottomed: u32,
    in_contact: u32,
    impacts: u32,
    breakout_time_s: f32,
    breakout_displacement_m: f32,
    breakout_velocity_mps: f32,
    breakout_accel_mps2: f32,
    breakout_ground_force_n: f32,
    spun_up: u32,
    spin_up_s: f32,
    energy_lost_j: f32,
    axial_work_at_max_stroke_j: f32,
    max_sampled_stroke_m: f32,
    max_impacts: u32,
    ended: u32,
    end_reason: u32,
    failure: u32,
    // Rust's t_edge, crossing_base (with `crossing` as its Some: ground force, strut force and
    // dynamic pressure) and first_crossing (`crossed`).
    t_edge: f32,
    crossing: u32,
    crossing_base_n: f32,
    crossing_base_strut_n: f32,
    crossing_base_pa: f32,
    crossed: u32,
    crossing_stroke_m: f32,
    crossing_time_s: f32,
    // Rust's valve: ValveRecorder, with `valve_open` as its open_since's Some.
    valve_openings: u32,
    valve_reversals: u32,
    valve_open_time_s: f32,
    valve_open: u32,
    valve_open_since_s: f32,
    // Rust's next_sample.
    next_sample: u32,
}

var<private> run: Run;
// Run::peaks, a variable of its own: naga passes pointers to whole variables only.
var<private> peaks: PeakTracker;
// Run::ground_turning and Run::strut_turning, for the same reason.
var<private> ground_turning: TurningRecorder;
var<private> strut_turning: TurningRecorder;

// The shader refines the two samples of a step after both are pushed (see run_evaluations). The
// end sample's refinements use the tracker's windows; the middle's, the windows before the end
// sample moved them, which differ only by the oldest point each: kept here by the pass.
struct Oldest {
    t: f32,
    v: Metrics,
}

var<private> mid_oldest: Oldest;

// A case between two dispatches: what the driver loop carries from one pass to the next (the
// loop's own variables and the private ones it does not set afresh in each pass). What the
// start computes from the case alone (its constants, scales and tolerances, the state it
// started from) is computed again on resuming. The host knows its size only
// (gpu::shader::snapshot_stride).
struct Snapshot {
    valid: u32,
    t: f32,
    h: f32,
    event_h: f32,
    h_after_event: f32,
    steps: u32,
    rejected: u32,
    event_fired: u32,
    evaluations: u32,
    y: State,
    k: State,
    g: Events,
    f_k: Forces,
    disc: Discrete,
    run: Run,
    peaks: PeakTracker,
    ground_turning: TurningRecorder,
    strut_turning: TurningRecorder,
    control: ControlState,
    control_recorder: ControlRecorder,
}

// Whether lavapipe's loop limiter has run out for this invocation's SIMD group: a loop of
// `probe_passes` (2) passes then stops after its first. Elsewhere it runs its two passes.
fn loop_budget_spent() -> bool {
    var passes = 0u;
    while passes < opts.probe_passes {
        passes += 1u;
    }
    return passes < opts.probe_passes;
}

// mirrors solver::landing::Run::sample, up to the refinements (run_evaluations): the refinement times its
// sample wants (negative for none)
fn run_sample(t: f32, y: State, f: Forces) -> Metrics {
    if has_active_control() {
        control_sample(t, control_forces(disc, t, y, f).control_flow_m3_s);
    }
    turning_sample(&ground_turning, f.ground_force_n);
    turning_sample(&strut_turning, f.strut_force_n);
    // The energy absorbed up to the largest stroke (see Run::sample).
    if f.stroke_m > run.max_sampled_stroke_m {
        run.max_sampled_stroke_m = f.stroke_m;
        run.axial_work_at_max_stroke_j = y[IX_W_AXIAL];
    }
    return peaks_push(&peaks, t, metric_values(y, f));
}

// The refinements a step's two samples want (`a` the middle's, `b` the end's): `a`'s in the low
// bits and `b`'s from bit 16.
fn wanted_bits(a: Metrics, b: Metrics) -> u32 {
    var bits = 0u;
    for (var j = 0u; j < N_METRICS; j++) {
        if a[j] >= 0.0 {
            bits |= 1u << j;
        }
        if b[j] >= 0.0 {
            bits |= 1u << (j + 16u);
        }
    }
    return bits;
}

// The evaluations a pass makes on interpolants besides its stages, in one loop: the roots of the
// events that crossed in a step (`crossed`, located event by event as solver::landing does, by
// find_root's Illinois iterations on the step's interpolant `step_dense`), or the refinements
// of Run::sample for the step's two samples (`refine`, see wanted_bits). A lane needs the one or
// the other, never both. lavapipe runs the body of every loop at least once, its lanes masked
// off or not, and every branch: one loop with one evaluation costs a pass one evaluation where
// a loop of each cost it two. Returns the roots (2 = none, as fractions lie in [0, 1]).
//
// A refinement uses the window its sample left; only the order in which the best values are
// raised differs from Rust's, and their maximum does not depend on it. Event and metric indices
// may differ between lanes, so arrays are read and written at them by comparison (see
// peaks_refine).
fn run_evaluations(step_dense: ptr<function, Dense>, g: Events, g1: Events, crossed: u32, a: Metrics, b: Metrics, refine: u32) -> Events {
    var roots = Events();
    for (var e = 0u; e < N_EVENTS; e++) {
        roots[e] = 2.0;
    }
    var pending = crossed;
    var wanted = refine;
    // The root finder's state for the event being located (mirrors solver::ode::find_root).
    var root_event = N_EVENTS;
    var ra = 0.0;
    var rb = 1.0;
    var ga = 0.0;
    var gb = 0.0;
    var side = 0;
    var iterations = 0u;
    // One pass per evaluation only (lavapipe counts every pass of a runtime loop against a limit
    // per invocation); the loop ends by its condition only (a `break` inside a loop ended the
    // caller's loop on lavapipe).
    while pending != 0u || wanted != 0u {
        let rooting = pending != 0u;
        if rooting && root_event == N_EVENTS {
            // The next crossed event: a bracket of the whole step.
            root_event = firstTrailingBit(pending);
            ra = 0.0;
            rb = 1.0;
            for (var e = 0u; e < N_EVENTS; e++) {
                if e == root_event {
                    ga = g[e];
                    gb = g1[e];
                }
            }
            side = 0;
            iterations = 0u;
        }
        // Where to evaluate: the Illinois iterate on the step, or a wanted refinement time on the
        // interpolant that covers it.
        var dense = *step_dense;
        var theta = 0.0;
        var j = 0u;
        var tr = 0.0;
        var wt = array<f32, 3>();
        var wv = array<f32, 3>();
        var covered = false;
        if rooting {
            theta = 0.5 * (ra + rb);
            if ga != gb {
                theta = (ra * gb - rb * ga) / (gb - ga);
            }
            if !(theta > ra && theta < rb) {
                theta = 0.5 * (ra + rb);
            }
        } else {
            let bit = firstTrailingBit(wanted);
            wanted &= wanted - 1u;
            j = bit & 15u;
            let middle = bit < 16u;
            var oldest_v = 0.0;
            for (var m = 0u; m < N_METRICS; m++) {
                if m == j {
                    tr = select(b[m], a[m], middle);
                    wv = peaks.win_v[m];
                    oldest_v = mid_oldest.v[m];
                }
            }
            wt = peaks.win_t;
            if middle {
                wt = array<f32, 3>(mid_oldest.t, wt[0], wt[1]);
                wv = array<f32, 3>(oldest_v, wv[0], wv[1]);
            }
            // The interpolant that covers the wanted time, the older one first (chosen by
            // comparison, as `j`).
            if run.dense_valid[0] != 0u && tr >= run.dense[0].t0 && tr <= run.dense_end[0] {
                dense = run.dense[0];
                covered = true;
            } else if run.dense_valid[1] != 0u && tr >= run.dense[1].t0 && tr <= run.dense_end[1] {
                dense = run.dense[1];
                covered = true;
            }
            theta = (tr - dense.t0) / dense.h;
        }
        let ys = dense_eval(&dense, theta);
        let ts = select(tr, dense.t0 + theta * dense.h, rooting);
        // All the forces, also for a root, where Rust computes only those event_values reads
        // (events::event_forces: the same expressions, so the event functions take the same
        // values) and does not count the evaluation.
        let fs = evaluate(cc, disc, ts, ys);
        if !rooting {
            evaluations += 1u;
        }
        if rooting {
            let values = event_values(cc, disc, ts, ys, fs);
            var gm = 0.0;
            for (var e = 0u; e < N_EVENTS; e++) {
                if e == root_event {
                    gm = values[e];
                }
            }
            // The side where the event has already happened, so the caller lands just past the
            // root, unless an iterate hits the root exactly.
            var root = -1.0;
            if gm == 0.0 {
                root = theta;
            } else {
                if (gm > 0.0) == (gb > 0.0) {
                    rb = theta;
                    gb = gm;
                    if side == 1 {
                        ga *= 0.5;
                    }
                    side = 1;
                } else {
                    ra = theta;
                    ga = gm;
                    if side == -1 {
                        gb *= 0.5;
                    }
                    side = -1;
                }
                if rb - ra < ROOT_TOL {
                    root = rb;
                }
            }
            iterations += 1u;
            if root >= 0.0 || iterations >= 60u {
                let found = select(rb, root, root >= 0.0);
                for (var e = 0u; e < N_EVENTS; e++) {
                    if e == root_event {
                        roots[e] = found;
                    }
                }
                pending &= ~(1u << root_event);
                root_event = N_EVENTS;
            }
        } else if covered {
            let values = metric_values(ys, fs);
            var v = 0.0;
            for (var m = 0u; m < N_METRICS; m++) {
                if m == j {
                    v = values[m];
                }
            }
            peaks_refine(&peaks, j, tr, v, wt, wv);
        }
    }
    return roots;
}

// Keep the interpolant of the (sub)step just taken, valid up to `t_end`, and the previous one.
fn run_push_dense(dense: Dense, t_end: f32) {
    run.dense[0] = run.dense[1];
    run.dense_end[0] = run.dense_end[1];
    run.dense_valid[0] = run.dense_valid[1];
    run.dense[1] = dense;
    run.dense_end[1] = t_end;
    run.dense_valid[1] = 1u;
}

fn run_end(reason: u32, failure: u32) {
    run.ended = 1u;
    run.end_reason = reason;
    run.failure = failure;
}

// mirrors solver::landing::history_row
fn history_row(t: f32, y: State, f: Forces) -> SampleRow {
    var r = SampleRow();
    r.t_s = t;
    r.z1_m = y[IX_Z1];
    r.z2_m = y[IX_Z2];
    r.v1_mps = y[IX_V1];
    r.v2_mps = y[IX_V2];
    r.stroke_m = f.stroke_m;
    r.stroke_rate_mps = f.stroke_rate_mps;
    r.ground_force_n = f.ground_force_n;
    r.drag_force_n = f.drag_force_n;
    r.strut_force_n = f.strut_force_n;
    r.hydraulic_force_n = f.hydraulic_force_n;
    r.air_force_n = f.air_force_n;
    r.friction_force_n = f.friction_force_n;
    r.normal_force_n = f.normal_force_n;
    r.upper_accel_g = -f.a1_mps2 / G;
    r.lower_accel_g = -f.a2_mps2 / G;
    r.locked = f32(disc.locked);
    r.fore_aft_deflection_m = opt_state(y, IX_X);
    r.fore_aft_force_n = f.fore_aft_force_n;
    r.wing_deflection_m = opt_state(y, IX_ZF) - y[IX_Z1];
    r.wing_force_n = f.wing_force_n;
    r.dynamic_pressure_pa = f.dynamic_pressure_pa;
    r.control_pressure_pa = f.dynamic_pressure_pa - opt_state(y, IX_VALVE_DYNAMIC) + opt_state(y, IX_VALVE_CONTROL);
    r.valve_lift_m = f.valve_lift_m;
    if has_active_control() {
        r.control_flow_lpm = control_forces(disc, t, y, f).control_flow_m3_s * LPM_PER_M3_S;
        r.control_volume_l = opt_state(y, IX_CONTROL_VOLUME) * 1e3;
        r.control_phase = control_mode_code(control.mode, control.spool_side);
    }
    return r;
}

// mirrors solver::landing::Run::take_samples
fn run_take_samples(t_end: f32, dense: ptr<function, Dense>) {
    loop {
        if run.next_sample >= opts.n_samples {
            break;
        }
        let ts = sample_times[run.next_sample];
        if ts > t_end {
            break;
        }
        let tr = max(ts, 0.0);
        let yr = dense_eval(dense, clamp((tr - (*dense).t0) / (*dense).h, 0.0, 1.0));
        let fr = evaluate(cc, disc, tr, yr);
        samples[case_index * opts.n_samples + run.next_sample] = history_row(tr, yr, fr);
        run.next_sample += 1u;
    }
}

// mirrors solver::landing::Run::at_edge (the end keeps an earlier one, as Rust's get_or_insert)
fn run_at_edge(t: f32, f: Forces) {
    let v = cc.forward_speed_mps;
    let next = next_edge_s(v, disc.bumps_placed, disc.bump_shift_m, t);
    // Whether a spring is on a bump just after `t`.
    let probe = t + 0.5 * min(next - t, 1e-3);
    disc.on_bump = u32(on_bump(v, disc.bumps_placed, disc.bump_shift_m, probe));
    if disc.on_bump != 0u {
        if run.crossing == 0u {
            run.crossing = 1u;
            run.crossing_base_n = f.ground_force_n;
            run.crossing_base_strut_n = f.strut_force_n;
            run.crossing_base_pa = f.dynamic_pressure_pa;
            if run.crossed == 0u {
                run.crossed = 1u;
                run.crossing_stroke_m = f.stroke_m;
                run.crossing_time_s = t;
            }
        }
    } else {
        run.crossing = 0u;
    }
    if gear.ground.has_roll_distance != 0u && v * t >= gear.ground.roll_distance_m * (1.0 - TIME_EPS) && !ground_is_flat(v) && run.ended == 0u {
        run_end(END_PROFILE_END, NO_STATUS);
    }
    peaks_break_segment(&peaks);
    run.dense_valid[0] = 0u;
    run.dense_valid[1] = 0u;
    run.t_edge = next;
}

// mirrors solver::landing::Step
struct Step {
    y: State,
    f: Forces,
    k: State,
    dense: Dense,
    err: State,
}

// mirrors solver::landing::take_step. A flight's one evaluation, at its end, is the stages'
// (rk_stages): lavapipe runs every branch its lanes reach, taken or not, so an evaluation of its
// own in the flight branch would cost every step of every case. For the same reason a
// Rosenbrock step's stages are those of the explicit methods, with its own rows.
fn take_step(t: f32, y: State, k: State, f0: Forces, h: f32, flight: bool) -> Step {
    var s = Step();
    // A band-pass valve's chambers and plunger are stiff: their block is integrated implicitly,
    // with the Jacobian at the step's start, from the forces there (`f0`).
    var method = opts.method;
    var jac = Block();
    if has_band_pass() && opts.method == METHOD_DOPRI5 && !flight {
        jac = valve_jacobian(disc, y, f0);
        method = METHOD_ROS34PW2;
    }
    var y_flight = y;
    if flight {
        // Constant acceleration; no strut, tire or wheel motion, so no work is done.
        let a = G - cc.lift_n / (cc.m1 + cc.m2);
        let dz = y[IX_V1] * h + 0.5 * a * h * h;
        y_flight[IX_Z1] += dz;
        y_flight[IX_Z2] += dz;
        y_flight[IX_V1] += a * h;
        y_flight[IX_V2] = y_flight[IX_V1];
    }
    let st = rk_stages(t, y, k, h, method, flight, y_flight, jac);
    s.y = st.y;
    s.f = last;
    s.k = st.k_end;
    // A build with the valve takes no DOPRI5 step (its stage loop has not the passes).
    if !HAS_BAND_PASS && method == METHOD_DOPRI5 && !flight {
        let d = dopri5_finish(t, y, h, st);
        s.dense = d.dense;
        s.err = d.err;
    } else if HAS_BAND_PASS && method == METHOD_ROS34PW2 {
        let d = ros34pw2_finish(t, y, k, h, st, jac);
        s.dense = d.dense;
        s.err = d.err;
    } else {
        // For a flight, the cubic Hermite interpolant is exact for its quadratic motion.
        s.dense = dense_hermite(t, h, y, k, s.y, s.k);
    }
    return s;
}

// solver::landing::simulate's `step_factor`: the implicit steps of a band-pass gear are 3rd order
// (embedded 2nd), with their own step-size law.
fn landing_step_factor(err: f32) -> f32 {
    if has_band_pass() {
        return rosenbrock_step_factor(err);
    }
    return step_factor(err);
}

// mirrors solver::landing::flight_time_s (reads `disc` and `run`); -1 for none
fn flight_time_s(c: CaseConstants, landing: LandingConditions, y: State) -> f32 {
    let rigid_at_top_out = disc.locked != 0u && disc.locked_stroke_m == 0.0;
    // A wing mode or a fore-aft compliance vibrates in the flight: it is integrated.
    if c.m_f > 0.0 || gear.airframe.has_fore_aft != 0u
        || run.in_contact != 0u || y[IX_Z2] >= 0.0 || !rigid_at_top_out || landing.lift_factor >= 1.0 {
        return -1.0;
    }
    let a = G - c.lift_n / (c.m1 + c.m2);
    let z = y[IX_Z2];
    let v = y[IX_V1];
    let root = sqrt(v * v - 2.0 * a * z);
    if v >= 0.0 {
        return -2.0 * z / (v + root);
    }
    return (root - v) / a;
}

// mirrors solver::landing::start_phase and rest_tire_memory, into `disc`: at rest the strut
// telescopes unless it rests topped out or static friction holds it, a hysteretic tire remembers
// its static deflection, and the wheel rolls
fn start_at_rest(c: CaseConstants, s0: f32, z0: f32) {
    let ground_n = (c.m1 + c.m2 + c.m_f) * G - c.lift_n - c.lift_f_n;
    let normal_n = (ground_n - c.m2 * G) * c.sin_phi;
    if s0 == 0.0 || static_friction_n(s0, normal_n) > 0.0 {
        disc.locked = 1u;
        disc.locked_stroke_m = s0;
    } else {
        disc.locked = 0u;
        disc.slip_dir = 1.0;
    }
    if z0 > 0.0 {
        disc.tire_memory = tire_memory_at(z0);
    }
    disc.spun_up = 1u;
}

// mirrors solver::landing::set_rest_state
fn rest_state(c: CaseConstants, y0: State, s0: f32, z0: f32) -> State {
    var y = y0;
    let bending_n = c.m_f * G - c.lift_f_n;
    y[IX_Z2] = z0;
    y[IX_Z1] = z0 + s0 * c.cos_phi;
    y[IX_Q_AIR] = air_pressure_ratio(s0);
    if gear.tire.rolling_radius_m > 0.0 {
        y[IX_OMEGA] = c.forward_speed_mps / gear.tire.rolling_radius_m;
    }
    if gear.airframe.has_wing != 0u {
        set_opt_state(&y, IX_ZF, y[IX_Z1] + bending_n / gear.airframe.wing_stiffness_n_per_m);
    }
    set_opt_state(&y, IX_SENSOR, bending_n);
    return y;
}

// mirrors solver::landing::rest_spool_side
fn rest_spool_side(f: Forces) -> f32 {
    return select(1.0f, -1.0f, f.tire_deflection_rate_mps < 0.0);
}

// mirrors solver::landing::simulate (the case's gear is already in `gear`), from the start or
// from the snapshot in `slot`, for at most `budget` passes of the driver loop
fn simulate(landing: LandingConditions, slot: u32, budget: u32) -> CaseResult {
    cc = case_constants(landing);
    let c = cc;
    let no_spin_up = landing.forward_speed_mps <= 0.0 || gear.tire.wheel_inertia_kg_m2 <= 0.0;
    // TireMemory::NONE; its logarithms are unread while the deflection is 0.
    let no_memory = TireMemory(0.0, 0.0, 0.0, 0.0);
    disc = Discrete(1u, 0.0, 1.0, no_memory, u32(no_spin_up), u32(gear.ground.has_met_at_stroke == 0u), 0.0, 0u, 0u, 1u,
        0u, 0u);
    // A roll-out starts at rest in static equilibrium, free rolling: its stroke and tire
    // deflection come solved from the host (model::rollout::static_state).
    let at_rest = gear.ground.static_start != 0u;
    let rest_stroke_m = cases[case_index].rest_stroke_m;
    let rest_tire_m = cases[case_index].rest_tire_deflection_m;
    if at_rest {
        start_at_rest(c, rest_stroke_m, rest_tire_m);
    }
    // The dynamic chamber starts at the air pressure of the starting stroke: full extension at
    // contact, the static stroke at rest.
    if has_hp_chamber() {
        let s0 = select(0.0, rest_stroke_m, at_rest);
        let p1 = gear.strut.air_pressure_abs_pa * air_pressure_ratio(s0);
        disc.hp_pushed = u32(hp_pushed_at(p1));
        disc.hp_tube = u32(hp_tube_at(s0, p1));
    }
    evaluations = 0u;
    let v0 = select(landing.sink_rate_mps, 0.0, at_rest);
    var y = State();
    y[IX_Q_AIR] = air_pressure_ratio(0.0);
    y[IX_V1] = v0;
    y[IX_V2] = v0;
    if gear.airframe.has_wing != 0u {
        set_opt_state(&y, IX_VF, v0);
    }
    if at_rest {
        y = rest_state(c, y, rest_stroke_m, rest_tire_m);
    }
    // The energy balances are taken from the start's positions and stored energies.
    let y0 = y;
    let m_total = c.m1 + c.m2;
    let ke0 = 0.5 * (m_total + c.m_f) * v0 * v0;

    // Natural scales of the variables, for the absolute tolerances.
    let len = max(gear.strut.max_stroke_m, 0.01);
    let vel = max(v0, 0.1);
    let omega = max(landing.forward_speed_mps / gear.tire.rolling_radius_m, 1.0);
    let work = max(ke0, m_total * G * len);
    var scale = State();
    scale[IX_Z1] = len;
    scale[IX_Z2] = len;
    scale[IX_V1] = vel;
    scale[IX_V2] = vel;
    scale[IX_OMEGA] = omega;
    scale[IX_W_STRUT] = work;
    scale[IX_W_TIRE] = work;
    scale[IX_W_AXIAL] = work;
    scale[IX_Q_AIR] = 1.0;
    set_opt_state(&scale, IX_ZF, len);
    set_opt_state(&scale, IX_VF, vel);
    set_opt_state(&scale, IX_X, len);
    set_opt_state(&scale, IX_VX, vel);
    set_opt_state(&scale, IX_W_WING_DAMPER, work);
    set_opt_state(&scale, IX_W_FORE_AFT_DAMPER, work);
    set_opt_state(&scale, IX_W_DRAG, work);
    // The valve's pressures on the scale of the static strut pressure, its lift on a millimetre
    // and its rate on 1 m/s (see solver::landing::simulate).
    let pressure = max(m_total * G / gear.strut.hydraulic_area_m2, gear.strut.air_pressure_abs_pa);
    set_opt_state(&scale, IX_VALVE_DYNAMIC, pressure);
    set_opt_state(&scale, IX_VALVE_CONTROL, pressure);
    set_opt_state(&scale, IX_VALVE_LIFT, 1e-3);
    set_opt_state(&scale, IX_VALVE_LIFT_RATE, 1.0);
    // The control volume on the hydraulic area's over the stroke, the spool on its travel, the
    // sensed force on the weight and its rate on the weight over a millisecond (see
    // solver::landing::simulate).
    if has_active_control() {
        let force = m_total * G;
        set_opt_state(&scale, IX_CONTROL_VOLUME, gear.strut.hydraulic_area_m2 * len);
        set_opt_state(&scale, IX_SPOOL, 1.0);
        set_opt_state(&scale, IX_SENSOR, force);
        set_opt_state(&scale, IX_SENSOR_RATE, 1e3 * force);
        set_opt_state(&scale, IX_W_SOURCE, work);
        set_opt_state(&scale, IX_W_CONTROL_LOSS, work);
        set_opt_state(&scale, IX_W_ORIFICE, work);
        // TN D-8080 §3.6: "the control starts in ground-roll mode".
        control = ControlState(ControlMode(select(CONTROL_PASSIVE, CONTROL_ROLLOUT, at_rest), 0.0), 1.0, 0u);
        control_recorder = ControlRecorder();
    }
    let n_active = active_states();

    let gate_n = TURNING_GATE_W * m_total * G;
    run = Run();
    peaks = peaks_new();
    ground_turning = turning_new(gate_n);
    strut_turning = turning_new(gate_n);
    run.in_contact = 1u;
    run.impacts = 1u;
    // A roll-out's strut at rest without friction telescopes from the start.
    run.broke_out = u32(at_rest && disc.locked == 0u);
    run.max_impacts = impact_limit(c.forward_speed_mps, opts.max_impacts);
    run.failure = NO_STATUS;

    let t_max = time_limit_s(c.forward_speed_mps, opts.max_time_s);
    var t = 0.0;
    var k = landing_rhs(t, y);
    // The forces at (t, y), with `k` (Rust's `f`): the Jacobian of an implicit step reads them
    // (4 of their fields, which the loop carries from pass to pass).
    var f_k = last;
    if at_rest && has_active_control() {
        control.spool_side = rest_spool_side(f_k);
    }
    if run.broke_out != 0u {
        // A strut free at rest has broken out at the start (time and velocity 0).
        run.breakout_displacement_m = y[IX_Z2];
        run.breakout_accel_mps2 = f_k.a1_mps2;
        run.breakout_ground_force_n = f_k.ground_force_n;
    }
    // The first sample: no window to refine yet.
    _ = run_sample(t, y, f_k);
    run_at_edge(t, f_k);
    var g = event_values(cc, disc, t, y, f_k);
    var h = opts.dt_s;
    var rtol = 0.0;
    if opts.method == METHOD_DOPRI5 {
        h = min(1e-4, opts.max_step_s);
        rtol = opts.rtol;
    }
    let h_start = h;
    var atol = State();
    for (var i = 0u; i < N_STATE; i++) {
        atol[i] = rtol * scale[i];
    }
    var steps = 0u;
    var rejected = 0u;

    // A step in which an event is found is redone up to the event on the next pass of the loop
    // (`event_h` > 0), where solver::landing redoes it at once: the shader then takes, samples
    // and accepts its steps in one place each, because drivers inline every call and the
    // copies made compiling slow. The order of the operations is the same.
    var event_h = 0.0;
    // The events whose root the step redone ends at (bit e for event e): the roots' fractions
    // within SAME_ROOT_TOL of the earliest, as a mask rather than the roots themselves, which
    // lavapipe would carry from pass to pass.
    var event_fired = 0u;
    var h_after_event = 0.0;
    if RESUMABLE && slot != NO_SNAPSHOT && snapshots[slot].valid != 0u {
        let s = snapshots[slot];
        t = s.t;
        h = s.h;
        event_h = s.event_h;
        h_after_event = s.h_after_event;
        steps = s.steps;
        rejected = s.rejected;
        event_fired = s.event_fired;
        evaluations = s.evaluations;
        y = s.y;
        k = s.k;
        g = s.g;
        f_k = s.f_k;
        disc = s.disc;
        run = s.run;
        peaks = s.peaks;
        ground_turning = s.ground_turning;
        strut_turning = s.strut_turning;
        control = s.control;
        control_recorder = s.control_recorder;
    }
    // Driver passes in this dispatch; whether the case stops at its budget, and whether the loop
    // limiter cut the pass in which it ended.
    var passes = 0u;
    var suspended = false;
    var cut = false;
    loop {
        suspended = RESUMABLE && run.ended == 0u && passes >= budget;
        if run.ended != 0u || suspended {
            break;
        }
        passes += 1u;
        var redo = event_h > 0.0;
        if !redo && steps + rejected >= opts.max_steps {
            run_end(END_FAILURE, STATUS_MAX_STEPS);
            break;
        }
        if !redo && t >= t_max * (1.0 - TIME_EPS) {
            run_end(END_TIME_LIMIT, NO_STATUS);
            break;
        }
        // Steps end at the bumps' edges (run_at_edge).
        let to_edge = run.t_edge - t;
        var h_try = min(min(min(h, opts.max_step_s), t_max - t), to_edge);
        var at_edge = h_try == to_edge;
        if redo {
            h_try = event_h;
            at_edge = false;
        }
        var flight_s = -1.0;
        if !redo && opts.exact_flights != 0u && level_from_now(c.forward_speed_mps, disc.bumps_placed, disc.on_bump, run.t_edge) {
            flight_s = flight_time_s(c, landing, y);
        }
        let flight = flight_s >= 0.0;
        if flight {
            // The whole flight in one step, accepted as a step redone to its contact event (or
            // ended by the time limit).
            h_try = min(flight_s, t_max - t);
            event_fired = select(0u, 1u << EV_CONTACT, h_try == flight_s);
            // The step in use when the gear left the ground: no ramp from h_start again.
            h_after_event = max(h, h_start);
            steps += 1u;
            redo = true;
        }
        // One step: new state, its forces and derivative, the dense output, the error norm.
        let step = take_step(t, y, k, f_k, h_try, flight);
        // The interpolant as a variable of its own, to pass by pointer.
        var dense = step.dense;
        // The forces at the pass's end: the step's, then those the events leave. Set at every pass
        // rather than kept from the last (lavapipe would carry every force from pass to pass).
        var f = step.f;
        // Whether this pass accepts a step (no `continue`: with it, lavapipe
        // ran some cases wrongly).
        var accept = true;
        var g1 = g;
        var crossed_mask = 0u;
        if !redo {
            var err = 0.0;
            if opts.method == METHOD_DOPRI5 {
                err = error_norm_of(step.err, y, step.y, rtol, atol, n_active);
            }
            var finite = is_finite(err);
            for (var i = 0u; i < N_STATE; i++) {
                finite = finite && is_finite(step.y[i]);
            }
            if !finite || err > 1.0 {
                accept = false;
                rejected += 1u;
                h = h_try * select(0.2, landing_step_factor(err), is_finite(err));
                if h < max(H_MIN_REL * max(t, 1e-3), H_MIN_S) {
                    run_end(END_FAILURE, STATUS_DIVERGED);
                }
            } else {
                steps += 1u;
                var h_next = opts.dt_s;
                if opts.method == METHOD_DOPRI5 {
                    h_next = h_try * landing_step_factor(err);
                }
                g1 = event_values(cc, disc, t + h_try, step.y, step.f);
                // The events that crossed inside the step (their roots are located below).
                var directions = EVENT_DIRECTIONS;
                for (var e = 0u; e < N_EVENTS; e++) {
                    if crossed(directions[e], g[e], g1[e]) {
                        crossed_mask |= 1u << e;
                    }
                }
                if crossed_mask != 0u {
                    // Redo the step up to the event, so that no stage sees past the switch or kink.
                    accept = false;
                    h_after_event = h_next;
                } else {
                    g = g1;
                    // A step cut short at an edge says nothing against the step the controller had.
                    h = select(h_next, max(h_next, h), at_edge);
                }
            }
        }
        var wanted_mid = Metrics();
        var wanted_end = Metrics();
        var refine = 0u;
        if accept {
            // Accept the step, or the step redone up to an event: sample its middle and its end
            // (the forces at the end are those of the step's last stage, FSAL).
            if HAS_SAMPLES {
                run_take_samples(select(t + h_try, run.t_edge, at_edge), &dense);
            }
            run_push_dense(dense, t + h_try);
            let ym = dense_eval(&dense, 0.5);
            let fm = landing_forces(t + 0.5 * h_try, ym);
            wanted_mid = run_sample(t + 0.5 * h_try, ym, fm);
            mid_oldest.t = peaks.win_t[0];
            for (var j = 0u; j < N_METRICS; j++) {
                mid_oldest.v[j] = peaks.win_v[j][0];
            }
            t = select(t + h_try, run.t_edge, at_edge);
            y = step.y;
            k = step.k;
            wanted_end = run_sample(t, y, f);
            refine = wanted_bits(wanted_mid, wanted_end);
        }
        let roots = run_evaluations(&dense, g, g1, crossed_mask, wanted_mid, wanted_end, refine);
        if crossed_mask != 0u {
            // The earliest event inside the step.
            var theta_ev = 2.0;
            for (var e = 0u; e < N_EVENTS; e++) {
                theta_ev = min(theta_ev, roots[e]);
            }
            event_h = theta_ev * h_try;
            event_fired = 0u;
            for (var e = 0u; e < N_EVENTS; e++) {
                event_fired |= u32(roots[e] <= theta_ev + SAME_ROOT_TOL) << e;
            }
        }
        if accept {
            if at_edge {
                run_at_edge(t, f);
            }
            if redo {
                // Every event whose root is here, and the direction of each crossing from the side
                // it started on (the event state may lie a hair before the root).
                var fired: array<u32, N_EVENTS>;
                var rising: array<u32, N_EVENTS>;
                for (var e = 0u; e < N_EVENTS; e++) {
                    fired[e] = (event_fired >> e) & 1u;
                    rising[e] = u32(g[e] < 0.0);
                }
                // A flight ends on the ground going down (its start was the lift-off root).
                if flight {
                    rising[EV_CONTACT] = 1u;
                }
                apply_events(fired, rising, t, &y, f);
                // The discrete state changed: no parabola or refinement may reach back across it.
                peaks_break_segment(&peaks);
                run.dense_valid[0] = 0u;
                run.dense_valid[1] = 0u;
                k = landing_rhs(t, y);
                f = last;
                // The windows were just emptied: this sample can want no refinement.
                _ = run_sample(t, y, f);
                // The bumps were just laid under the footprint (the crossing starts here), or an
                // event came at an edge (within next_edge_s's resolution).
                if fired[EV_BUMP_MET] != 0u || t >= run.t_edge - EDGE_EPS * max(t, 1.0) {
                    run_at_edge(t, f);
                }
                g = event_values(cc, disc, t, y, f);
                // A function that fired starts from 0, which triggers no direction.
                for (var e = 0u; e < N_EVENTS; e++) {
                    if fired[e] != 0u {
                        g[e] = 0.0;
                    }
                }
                h = h_after_event;
                event_h = 0.0;
            }
            f_k = f;
            // Airborne with lift at least the weight and the centre of mass rising: it never returns.
            if run.ended == 0u && run.in_contact == 0u && landing.lift_factor >= 1.0 && c.m1 * y[IX_V1] + c.m2 * y[IX_V2] + c.m_f * opt_state(y, IX_VF) < 0.0 {
                run_end(END_LIFT_OFF, NO_STATUS);
            }
        }
        // A pass the limiter cut short computed nonsense, which may have ended the case.
        if run.ended != 0u {
            cut = loop_budget_spent();
        }
    }

    var r = CaseResult();
    if suspended {
        snapshots[slot] = Snapshot(1u, t, h, event_h, h_after_event, steps, rejected, event_fired, evaluations, y, k, g,
            f_k, disc, run, peaks, ground_turning, strut_turning, control, control_recorder);
        r.status = STATUS_SUSPENDED;
        r.steps = passes;
        return r;
    }
    // A loop that left without an end or a budget: the limiter ended it.
    if run.ended == 0u || cut {
        r.status = STATUS_CUT;
        r.steps = passes;
        return r;
    }
    if HAS_SAMPLES && run.next_sample < opts.n_samples {
        // The times past the end: the state at the end (see solver::landing::simulate_sampled).
        let end_row = history_row(t, y, f_k);
        for (var j = run.next_sample; j < opts.n_samples; j++) {
            samples[case_index * opts.n_samples + j] = end_row;
        }
        // A neighbour's case that outlasted the limiter cuts this loop short too.
        if loop_budget_spent() {
            r.status = STATUS_CUT;
            r.steps = passes;
            return r;
        }
    }
    r.status = run.failure;
    // A stroke that grazes the end stop inside a step crosses no event (see solver::landing).
    if peaks.best[METRIC_STROKE] >= gear.strut.max_stroke_m {
        run.bottomed = 1u;
    }
    if run.failure == NO_STATUS {
        if run.bottomed != 0u {
            r.status = STATUS_BOTTOMED_OUT;
        } else if run.broke_out == 0u {
            r.status = STATUS_NO_BREAKOUT;
        } else {
            r.status = STATUS_OK;
        }
    }
    r.end_reason = run.end_reason;
    // Energy balance, with the wing mode and the fore-aft compliance (see
    // solver::landing::simulate).
    let balance = energy_residual(c, y, y0, run.energy_lost_j, ke0);
    let residual = balance.x;
    let work_in = balance.y;
    // A roll-out from rest: the weight's work over the static deflection (see solver::landing).
    let rest_j = (c.m1 + c.m2 + c.m_f) * G * abs(y0[IX_Z1]);
    let energy_ref = max(max(ke0 + abs(work_in), rest_j), 1.17549435e-38);
    let peak_strut = peaks.best[METRIC_STRUT_FORCE];
    let max_stroke = max(peaks.best[METRIC_STROKE], 0.0);
    for (var j = 0u; j < N_METRICS; j++) {
        r.best[j] = peaks.best[j];
        r.best_t[j] = peaks.best_t[j];
    }
    // Untracked without the optional states (peaks_push): no spring-back, and the rigid wing
    // force -m1 z1'' peaks with the upper-mass acceleration (see solver::landing::simulate).
    if !has_optional_states() {
        r.best[METRIC_SPRING_BACK_FORCE] = 0.0;
        r.best_t[METRIC_SPRING_BACK_FORCE] = 0.0;
        r.best[METRIC_WING_FORCE] = c.m1 * G * peaks.best[METRIC_UPPER_ACCEL];
        r.best_t[METRIC_WING_FORCE] = peaks.best_t[METRIC_UPPER_ACCEL];
    }
    if peak_strut > 0.0 && max_stroke > 0.0 {
        r.strut_efficiency = run.axial_work_at_max_stroke_j / (peak_strut * max_stroke);
    }
    r.energy_error = residual / energy_ref;
    r.broke_out = run.broke_out;
    r.breakout_time_s = run.breakout_time_s;
    r.breakout_displacement_m = run.breakout_displacement_m;
    r.breakout_velocity_mps = run.breakout_velocity_mps;
    r.breakout_accel_mps2 = run.breakout_accel_mps2;
    r.breakout_ground_force_n = run.breakout_ground_force_n;
    r.spun_up = run.spun_up;
    r.time_spin_up_s = run.spin_up_s;
    r.impacts = run.impacts;
    r.end_time_s = t;
    r.steps = steps;
    r.rejected_steps = rejected;
    r.evaluations = evaluations;
    turning_finish(&ground_turning);
    turning_finish(&strut_turning);
    r.ground_turning_n = ground_turning.points;
    r.ground_turning_len = ground_turning.len;
    r.ground_turning_truncated = ground_turning.truncated;
    r.strut_turning_n = strut_turning.points;
    r.strut_turning_len = strut_turning.len;
    r.strut_turning_truncated = strut_turning.truncated;
    r.crossed = run.crossed;
    r.crossing_stroke_m = run.crossing_stroke_m;
    r.crossing_time_s = run.crossing_time_s;
    if gear.band_pass.has_band_pass != 0u {
        r.has_valve = 1u;
        r.valve_open_time_s = run.valve_open_time_s + select(0.0, t - run.valve_open_since_s, run.valve_open != 0u);
        r.valve_openings = run.valve_openings;
        r.valve_reversals = run.valve_reversals;
    }
    if has_active_control() {
        r.has_control = 1u;
        r.control_times_set = control_recorder.times_set;
        r.time_control_start_s = control_recorder.time_start_s;
        r.time_high_pressure_s = control_recorder.time_high_pressure_s;
        r.time_ramp_s = control_recorder.time_ramp_s;
        r.time_rollout_s = control_recorder.time_rollout_s;
        r.peak_bleed_flow_m3_s = control_recorder.peak_bleed_flow_m3_s;
        r.time_peak_bleed_flow_s = control_recorder.time_peak_bleed_flow_s;
        r.peak_injection_flow_m3_s = control_recorder.peak_injection_flow_m3_s;
        r.time_peak_injection_flow_s = control_recorder.time_peak_injection_flow_s;
        r.control_volume_m3 = opt_state(y, IX_CONTROL_VOLUME);
        r.strut_energy_residual = strut_energy_residual(c, y, y0);
    }
    return r;
}

// mirrors solver::landing::energy_residual: (residual, work of gravity and lift), from the
// start's state `y0`
fn energy_residual(c: CaseConstants, y: State, y0: State, lost_j: f32, ke0: f32) -> vec2<f32> {
    var work_in = (c.m1 * G - c.lift_n) * (y[IX_Z1] - y0[IX_Z1]) + c.m2 * G * (y[IX_Z2] - y0[IX_Z2]);
    var ke = 0.5 * c.m1 * y[IX_V1] * y[IX_V1] + 0.5 * c.m2 * y[IX_V2] * y[IX_V2];
    var stored = 0.0;
    if gear.airframe.has_wing != 0u {
        let zf = opt_state(y, IX_ZF);
        let vf = opt_state(y, IX_VF);
        let dz = zf - y[IX_Z1];
        let bent0 = opt_state(y0, IX_ZF) - y0[IX_Z1];
        work_in += (c.m_f * G - c.lift_f_n) * (zf - opt_state(y0, IX_ZF));
        ke += 0.5 * c.m_f * vf * vf;
        stored += 0.5 * gear.airframe.wing_stiffness_n_per_m * (dz * dz - bent0 * bent0) + opt_state(y, IX_W_WING_DAMPER);
    }
    if gear.airframe.has_fore_aft != 0u {
        let x = opt_state(y, IX_X);
        let vx = opt_state(y, IX_VX);
        ke += 0.5 * c.m2 * vx * vx;
        stored += 0.5 * gear.airframe.fore_aft_stiffness_n_per_m * x * x + opt_state(y, IX_W_FORE_AFT_DAMPER)
            - opt_state(y, IX_W_DRAG);
    }
    return vec2<f32>(ke + y[IX_W_STRUT] + y[IX_W_TIRE] + stored + lost_j - ke0 - work_in, work_in);
}

// mirrors solver::landing::apply_events's `lock` closure: make the strut rigid at stroke
// `s`, with the momentum-conserving common velocity.
fn lock_strut(y: ptr<function, State>, s: f32) {
    let c = cc;
    let m_total = c.m1 + c.m2;
    let v = (c.m1 * y[IX_V1] + c.m2 * y[IX_V2]) / m_total;
    let dv = y[IX_V1] - y[IX_V2];
    run.energy_lost_j += 0.5 * c.m1 * c.m2 / m_total * dv * dv;
    y[IX_V1] = v;
    y[IX_V2] = v;
    y[IX_Z1] = y[IX_Z2] + s * c.cos_phi;
    if has_active_control() {
        y[IX_Q_AIR] = control_air_pressure_ratio(s, opt_state(*y, IX_CONTROL_VOLUME));
    } else {
        y[IX_Q_AIR] = air_pressure_ratio(s);
    }
    disc.locked = 1u;
    disc.locked_stroke_m = s;
}

// mirrors solver::landing::apply_events
fn apply_events(fired: array<u32, N_EVENTS>, rising: array<u32, N_EVENTS>, t: f32, y: ptr<function, State>, f: Forces) {
    if (fired[EV_CONTACT] != 0u) {
        if rising[EV_CONTACT] == 0u {
            run.in_contact = 0u;
        } else {
            run.in_contact = 1u;
            run.impacts += 1u;
            if run.impacts > run.max_impacts {
                run_end(END_IMPACT_LIMIT, NO_STATUS);
            }
        }
    }
    if (fired[EV_TIRE_PEAK] != 0u) {
        if f.tire_deflection_m > disc.tire_memory.deflection_m {
            disc.tire_memory = tire_memory_at(f.tire_deflection_m);
        }
    }
    if (fired[EV_UPPER_LOWEST] != 0u) {
        disc.passed_lowest = 1u;
    }
    let ground_ahead_now = ground_ahead(cc.forward_speed_mps, disc.bumps_placed, disc.bump_shift_m, t);
    // A roll-out runs to the end of its roll or the time limit.
    if (fired[EV_UPPER_HIGHEST] != 0u) && disc.passed_lowest != 0u && run.in_contact != 0u && !ground_ahead_now
        && gear.ground.static_start == 0u {
        run_end(END_REBOUND, NO_STATUS);
    }
    if (fired[EV_SPIN_UP] != 0u) {
        disc.spun_up = 1u;
        run.spun_up = 1u;
        run.spin_up_s = t;
    }
    if (fired[EV_END_STOP] != 0u) && (rising[EV_END_STOP] != 0u) {
        run.bottomed = 1u;
    }
    if (fired[EV_BUMP_MET] != 0u) {
        // Bendix SN-64-1's placement: the first bump's start is under the fore spring as the stroke reaches s_b.
        let x_fore = gear.ground.touchdown_position_m + cc.forward_speed_mps * t + gear.ground.footprint_half_length_m;
        disc.bumps_placed = 1u;
        disc.bump_shift_m = x_fore - gear.ground.bump_start_m[0];
    }
    if (fired[EV_AIR_EXHAUSTED] != 0u) {
        run_end(END_FAILURE, STATUS_AIR_EXHAUSTED);
    }
    if has_band_pass() {
        if (fired[EV_VALVE_OPEN] != 0u) && disc.valve_seated != 0u {
            disc.valve_seated = 0u;
            run.valve_openings += 1u;
            run.valve_open = 1u;
            run.valve_open_since_s = t;
        }
        if (fired[EV_VALVE_TURN] != 0u) && disc.valve_seated == 0u {
            run.valve_reversals += 1u;
        }
        if (fired[EV_VALVE_SEAT] != 0u) && disc.valve_seated == 0u {
            // The plunger stops on its seat (no rebound), and stays there unless the net force
            // already opens it again.
            set_opt_state(y, IX_VALVE_LIFT, 0.0);
            set_opt_state(y, IX_VALVE_LIFT_RATE, 0.0);
            let x = ValveState(opt_state(*y, IX_VALVE_DYNAMIC), opt_state(*y, IX_VALVE_CONTROL), 0.0, 0.0);
            if opening_force_n(x, f.a1_mps2 - G) <= 0.0 {
                disc.valve_seated = 1u;
                run.valve_open_time_s += t - select(t, run.valve_open_since_s, run.valve_open != 0u);
                run.valve_open = 0u;
            }
        }
    }
    if has_hp_chamber() && (fired[EV_HP_STOP] != 0u) {
        // The dynamic pressure crossed the precharge: the oil lifts the piston off its stop, or
        // it comes back to rest there.
        disc.hp_pushed = u32(gear.hp_chamber.blocked == 0u && rising[EV_HP_STOP] != 0u);
    }
    if has_hp_chamber() && (fired[EV_HP_CONTACT] != 0u) {
        // The tube meets the piston (beyond where the oil holds it), or leaves it.
        disc.hp_tube = rising[EV_HP_CONTACT];
    }
    if has_active_control() {
        apply_control_events(fired, t, y, control_forces(disc, t, *y, f));
    }
    if disc.locked != 0u {
        if (fired[EV_BREAKOUT_COMPRESSION] != 0u) || (fired[EV_BREAKOUT_EXTENSION] != 0u) {
            if run.broke_out == 0u {
                run.broke_out = 1u;
                run.breakout_time_s = t;
                run.breakout_displacement_m = y[IX_Z2];
                run.breakout_velocity_mps = y[IX_V2];
                run.breakout_accel_mps2 = f.a1_mps2;
                run.breakout_ground_force_n = f.ground_force_n;
            }
            disc.locked = 0u;
            disc.slip_dir = select(-1.0f, 1.0f, fired[EV_BREAKOUT_COMPRESSION] != 0u);
        }
    } else {
        // The strut locks at top-out, or where it sticks at a reversal: one call site of
        // lock_strut for both (lavapipe runs every branch, so each call would cost every pass).
        let slip_dir = disc.slip_dir;
        var lock = false;
        var lock_at_m = 0.0;
        if (fired[EV_TOP_OUT] != 0u) {
            lock = true;
        } else if (fired[EV_STROKE_REVERSAL] != 0u) {
            if would_stick(cc, disc, f) {
                lock = true;
                lock_at_m = max(f.stroke_m, 0.0);
            } else {
                disc.slip_dir = -slip_dir;
            }
        }
        if lock {
            lock_strut(y, lock_at_m);
        }
    }
    // Recycling (TN D-8080): after lift-off and full extension the control returns to its impact
    // mode, the valve shut; the volume it moved stays moved.
    if has_active_control() && control.mode.code != CONTROL_PASSIVE && run.in_contact == 0u && disc.locked != 0u
        && disc.locked_stroke_m == 0.0 {
        control = ControlState(ControlMode(CONTROL_PASSIVE, 0.0), 1.0, 0u);
        set_opt_state(y, IX_SPOOL, 0.0);
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn simulate_cases(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let lane = gid.x + gid.y * groups.x * WORKGROUP_SIZE;
    if lane >= opts.case_count {
        return;
    }
    // A resuming dispatch's lanes name their cases; its results are the lanes', in their order.
    var i = lane;
    var slot = NO_SNAPSHOT;
    var budget = NO_BUDGET;
    if opts.resuming != 0u {
        i = lanes[lane].case_at;
        slot = lanes[lane].snapshot;
        budget = lanes[lane].budget;
    }
    gear = gears[cases[i].gear];
    case_index = i;
    let needs_profile = !HAS_GROUND_PROFILE && (!has_flat_ground(cases[i].landing.forward_speed_mps) || has_platform());
    let needs_strut = (!HAS_METERING_PIN && gear.strut.orifice_len > 1u)
        || (!HAS_WAHI_DISCHARGE && gear.strut.has_wahi_discharge != 0u)
        || (!HAS_SNUBBER && gear.strut.has_snubber != 0u);
    let needs_tire = (!HAS_TIRE_TABLE && gear.tire.law == TIRE_LAW_TABLE) || (!HAS_TIRE_OFFSETS && tire_has_offsets());
    let needs_valve = !HAS_BAND_PASS && gear.band_pass.has_band_pass != 0u;
    let needs_control = !HAS_ACTIVE_CONTROL && gear.active_control.has_active_control != 0u;
    if (!HAS_OPTIONAL_STATES && active_states() > N_CORE_STATE) || needs_profile || needs_strut || needs_tire || needs_valve
        || needs_control {
        // A wing mode, fore-aft compliance, a ground profile, a strut or tire law beyond the
        // simplest, a band-pass valve or an active control needs a build with it (gpu::Variant; the host never sends
        // one here; should it, the case goes to the CPU rather than being computed without them).
        var r = CaseResult();
        r.status = STATUS_NEEDS_CPU;
        results[lane] = r;
        return;
    }
    results[lane] = simulate(cases[i].landing, slot, budget);
}
