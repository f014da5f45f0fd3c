// Event functions: mirrors src/solver/events.rs. Event indices (EV_*), their directions
// (EVENT_DIRECTIONS) and the direction codes (DIR_*) are generated from Rust.

// mirrors solver::events::crossed
fn crossed(dir: u32, g0: f32, g1: f32) -> bool {
    let rising = g0 < 0.0 && g1 >= 0.0;
    let falling = g0 > 0.0 && g1 <= 0.0;
    if dir == DIR_RISING {
        return rising;
    } else if dir == DIR_FALLING {
        return falling;
    }
    return rising || falling;
}

alias Events = array<f32, N_EVENTS>;

// mirrors solver::events::event_values
fn event_values(c: CaseConstants, d: Discrete, y: State, f: Forces) -> Events {
    var e = INACTIVE_EVENTS;
    e[EV_CONTACT] = f.tire_deflection_m;
    // Only a peak beyond the memory changes it.
    if f.tire_deflection_m > 0.0 && f.tire_deflection_m >= d.tire_memory.deflection_m && is_hysteretic() {
        e[EV_TIRE_PEAK] = f.tire_deflection_rate_mps;
    }
    // With a wing mode the airframe's rebound is the fuselage's, not the wing mass's.
    let v_upper = select(y[IX_V1], opt_state(y, IX_VF), gear.airframe.has_wing != 0u);
    // The first lowest point is the one that counts.
    if d.passed_lowest == 0u {
        e[EV_UPPER_LOWEST] = v_upper;
    }
    e[EV_UPPER_HIGHEST] = v_upper;
    if d.spun_up == 0u && c.forward_speed_mps > 0.0 {
        // The wheel spins up to the axle's ground speed, V - x' with fore-aft compliance.
        let v_hub = c.forward_speed_mps - opt_state(y, IX_VX);
        e[EV_SPIN_UP] = (y[IX_OMEGA] * gear.tire.rolling_radius_m - v_hub) / c.forward_speed_mps;
    }
    if d.locked == 0u {
        e[EV_STROKE_REVERSAL] = d.slip_dir * f.stroke_rate_mps;
        // Armed in either sliding direction (see solver::events::event_values).
        e[EV_TOP_OUT] = f.stroke_m;
        e[EV_END_STOP] = f.stroke_m - gear.strut.max_stroke_m;
        e[EV_AIR_EXHAUSTED] = air_volume_ratio(f.stroke_m) - MIN_AIR_VOLUME_RATIO;
    } else {
        let stroke_m = d.locked_stroke_m;
        let scale = (c.m1 + c.m2) * G;
        let band = static_friction_n(stroke_m, f.normal_force_n);
        e[EV_BREAKOUT_COMPRESSION] = (f.strut_force_n - f.air_force_n - band) / scale;
        if stroke_m > 0.0 {
            e[EV_BREAKOUT_EXTENSION] = (f.air_force_n - band - f.strut_force_n) / scale;
        }
    }
    if d.tire_memory.deflection_m > 0.0 && is_hysteretic() {
        e[EV_TIRE_MEMORY] = f.tire_deflection_m - d.tire_memory.deflection_m;
    }
    for (var i = 0u; i < MAX_TIRE_SEGMENTS; i++) {
        let zk = kink_m(i);
        if zk > 0.0 {
            e[EV_TIRE_KINK + i] = f.tire_deflection_m - zk;
        }
    }
    if gear.ground.has_met_at_stroke != 0u && d.bumps_placed == 0u && !ground_is_flat(c.forward_speed_mps) {
        e[EV_BUMP_MET] = f.stroke_m - gear.ground.met_at_stroke_m;
    }
    return e;
}

// mirrors solver::events::would_stick
fn would_stick(c: CaseConstants, f: Forces) -> bool {
    let b = f.ground_force_n * c.sin_phi - f.fore_aft_force_n * c.cos_phi - c.m2 * G * c.sin_phi;
    let lk = locked_strut_force_n(c, f.ground_force_n, b, f.bending_force_n);
    let band = static_friction_n(f.stroke_m, lk.y);
    return band > 0.0 && abs(lk.z - air_force_n(f.stroke_m)) <= band;
}

// The forces that `event_values` reads, and only those: the kinematics, and for a locked strut the
// lock's force, its air force and the normal force. They are the same expressions as in
// `evaluate`, so the event functions take the same values; the free strut's hydraulic force and
// friction solve, which no event function reads, are left out so that the root finder's loop stays
// small (a full `evaluate` there made the driver's compiler take many minutes).
fn event_forces(c: CaseConstants, d: Discrete, t_s: f32, y: State) -> Forces {
    var f = Forces();
    f.stroke_m = (y[IX_Z1] - y[IX_Z2]) / c.cos_phi;
    f.stroke_rate_mps = (y[IX_V1] - y[IX_V2]) / c.cos_phi;
    let contact = ground_contact(c, d, t_s, y[IX_Z2], y[IX_V2], d.locked != 0u);
    f.tire_deflection_m = contact.x;
    f.tire_deflection_rate_mps = contact.y;
    if d.locked != 0u {
        let fv = contact.z;
        let f_x = fore_aft_loads(c, d, y, fv).z;
        let b = fv * c.sin_phi - f_x * c.cos_phi - c.m2 * G * c.sin_phi;
        var f_b = 0.0;
        if gear.airframe.has_wing != 0u {
            f_b = bending_force_n(y);
        }
        let lk = locked_strut_force_n(c, fv, b, f_b);
        f.air_force_n = air_force_at_ratio_n(y[IX_Q_AIR]);
        f.strut_force_n = lk.z;
        f.normal_force_n = lk.y;
    }
    return f;
}

// Value of event `e` at the fraction `theta` of the step whose interpolant is `dense`: the
// closure that solver::landing::simulate hands to the root finder.
fn event_value_at(dense: ptr<function, Dense>, theta: f32, e: u32) -> f32 {
    let ys = dense_eval(dense, theta);
    let fs = event_forces(cc, disc, (*dense).t0 + theta * (*dense).h, ys);
    return event_values(cc, disc, ys, fs)[e];
}

// mirrors solver::ode::find_root (Illinois), for event `e` on the step's interpolant. The
// resolution ROOT_TOL is that of f32 fractions of a step, where f64 uses 1e-13.
fn find_event_root(dense: ptr<function, Dense>, e: u32, g0: f32, g1: f32) -> f32 {
    var a = 0.0;
    var b = 1.0;
    var ga = g0;
    var gb = g1;
    var side = 0;
    // The side where the event has already happened, so the caller lands just past the root,
    // unless an iterate hits the root exactly. The loop ends by its condition only: a `break` or
    // `return` inside it ended the caller's loop on lavapipe.
    var root = -1.0;
    for (var it = 0u; it < 60u && root < 0.0; it++) {
        var m = 0.5 * (a + b);
        if ga != gb {
            m = (a * gb - b * ga) / (gb - ga);
        }
        if !(m > a && m < b) {
            m = 0.5 * (a + b);
        }
        let gm = event_value_at(dense, m, e);
        if gm == 0.0 {
            root = m;
        } else {
            if (gm > 0.0) == (gb > 0.0) {
                b = m;
                gb = gm;
                if side == 1 {
                    ga *= 0.5;
                }
                side = 1;
            } else {
                a = m;
                ga = gm;
                if side == -1 {
                    gb *= 0.5;
                }
                side = -1;
            }
            if b - a < ROOT_TOL {
                root = b;
            }
        }
    }
    return select(b, root, root >= 0.0);
}

// The root of every event function that crossed in the step (2 = none), as solver::landing finds
// them event by event.
fn find_event_roots(dense: ptr<function, Dense>, g: Events, g1: Events) -> Events {
    var roots = Events();
    // A copy: naga's SPIR-V writer cannot index a module constant dynamically.
    var directions = EVENT_DIRECTIONS;
    // Which events crossed, in a loop the driver unrolls; then one pass per crossed event only,
    // as lavapipe counts every pass of a runtime loop against a limit per invocation.
    var crossed_mask = 0u;
    for (var e = 0u; e < N_EVENTS; e++) {
        roots[e] = 2.0;
        if crossed(directions[e], g[e], g1[e]) {
            crossed_mask |= 1u << e;
        }
    }
    while crossed_mask != 0u {
        let e = firstTrailingBit(crossed_mask);
        crossed_mask &= crossed_mask - 1u;
        roots[e] = find_event_root(dense, e, g[e], g1[e]);
    }
    return roots;
}
