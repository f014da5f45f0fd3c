// TN D-8080's series-hydraulic active control (ACOLAG): mirrors src/model/active_control.rs
// function by function, and the control's parts of forces.rs, events.rs and landing.rs. The
// control is the private gear's (`gear.active_control`, behind its flag `has_active_control`).
// Its discrete state (Rust's `Discrete::control`, `spool_side` and `spool_at_stop`) is the
// private `control`, its eight fields of Rust's `Forces` are `ControlForces` and its record the
// private `control_recorder`: kept out of `Discrete`, `Forces` and `Run`, so that every other
// build carries exactly what it carried before (lavapipe carries every field of those from pass
// to pass, and a build without the part has none of this code: HAS_ACTIVE_CONTROL is false).
//
// f32: the flows are some 1e-2 m^3/s and the conductances some 1e-11 m^6/(s^2 Pa), so
// control_flow's quadratic has terms near 1e-4 and its discriminant near 1e-8, far inside f32's
// range; its roots are taken without cancellation, as in Rust.

// The modes of model::active_control::ControlMode (`ControlMode::code`), the ramp's start with
// them.
const CONTROL_PASSIVE: u32 = 0u;
const CONTROL_IMPACT: u32 = 1u;
const CONTROL_RAMP: u32 = 2u;
const CONTROL_ROLLOUT: u32 = 3u;
// Beyond every flow: control_flow's open intervals (Rust's infinities).
const CONTROL_HUGE: f32 = 3.4028235e38;

// mirrors model::active_control::ControlMode (Ramp's start_s in `start_s`, else unread)
struct ControlMode {
    code: u32,
    start_s: f32,
}

// mirrors model::state::Discrete's control, spool_side and spool_at_stop (flags are u32, as in
// Discrete)
struct ControlState {
    mode: ControlMode,
    spool_side: f32,
    spool_at_stop: u32,
}

var<private> control: ControlState;

// mirrors model::active_control::ControlMode::code
fn control_mode_code(mode: ControlMode, side: f32) -> f32 {
    if mode.code == CONTROL_PASSIVE {
        return 0.0;
    }
    if mode.code == CONTROL_IMPACT {
        return select(2.0f, 1.0f, side > 0.0);
    }
    return select(4.0f, 3.0f, mode.code == CONTROL_RAMP);
}

// mirrors model::active_control::ControlFlow
struct ControlFlow {
    flow_m3_s: f32,
    orifice_rate_mps: f32,
    source_pressure_pa: f32,
}

// mirrors model::active_control::air_volume_ratio
fn control_air_volume_ratio(s_m: f32, v_c_m3: f32) -> f32 {
    return 1.0 - (gear.strut.pneumatic_area_m2 * s_m + v_c_m3) / gear.strut.air_volume_m3;
}

// mirrors model::active_control::air_pressure_ratio
fn control_air_pressure_ratio(s_m: f32, v_c_m3: f32) -> f32 {
    if gear.strut.polytropic_exponent == 0.0 {
        return 1.0;
    }
    let ratio = max(control_air_volume_ratio(s_m, v_c_m3), MIN_AIR_VOLUME_RATIO);
    return exp2(-gear.strut.polytropic_exponent * log2(ratio));
}

// mirrors model::active_control::air_pressure_ratio_rate
fn control_air_pressure_ratio_rate(q: f32, s_m: f32, sdot_mps: f32, v_c_m3: f32, q_c: f32) -> f32 {
    let volume_m3 = gear.strut.air_volume_m3 * max(control_air_volume_ratio(s_m, v_c_m3), MIN_AIR_VOLUME_RATIO);
    return gear.strut.polytropic_exponent * q * (gear.strut.pneumatic_area_m2 * sdot_mps + q_c) / volume_m3;
}

// mirrors model::active_control::air_energy_j
fn air_energy_j(s_m: f32, v_c_m3: f32) -> f32 {
    let v = control_air_volume_ratio(s_m, v_c_m3);
    let n = gear.strut.polytropic_exponent;
    let p0v0 = gear.strut.air_pressure_abs_pa * gear.strut.air_volume_m3;
    if n == 0.0 {
        return p0v0 * (1.0 - v);
    } else if n == 1.0 {
        return -p0v0 * log(v);
    }
    return p0v0 * (exp(-(n - 1.0) * log(v)) - 1.0) / (n - 1.0);
}

// mirrors model::active_control::orifice_resistances: (compression, extension)
fn orifice_resistances(s_m: f32) -> vec2<f32> {
    let cda_c = gear.strut.discharge_coefficient * net_orifice_area_m2(s_m, 1.0);
    let cda_e = gear.strut.extension_discharge_coefficient * net_orifice_area_m2(s_m, -1.0);
    let rho = gear.strut.oil_density_kg_m3;
    return vec2<f32>(rho / (2.0 * cda_c * cda_c), rho / (2.0 * cda_e * cda_e));
}

// mirrors model::active_control::path_conductance
fn path_conductance(rho: f32, area_m2: f32) -> f32 {
    let cda = gear.active_control.discharge_coefficient * area_m2;
    let cda2 = cda * cda;
    let line = gear.active_control.line_area_m2;
    return 2.0 / rho * cda2 / (1.0 + gear.active_control.line_loss_heads * cda2 / (line * line));
}

// mirrors model::active_control::port_area_m2
fn port_area_m2(side: f32, spool: f32) -> f32 {
    let opening = clamp(side * spool, 0.0, 1.0);
    if side > 0.0 {
        return gear.active_control.bleed_area_m2 * opening;
    }
    return gear.active_control.injection_area_m2 * opening;
}

// mirrors model::active_control::source_pressure_pa
fn source_pressure_pa(rho: f32, side: f32) -> f32 {
    let p = select(gear.active_control.reservoir_pressure_pa, gear.active_control.accumulator_pressure_pa, side > 0.0);
    return p + rho * G * gear.active_control.head_m;
}

// mirrors model::active_control::root_in
fn root_in(a: f32, b: f32, c: f32, lo: f32, hi: f32) -> f32 {
    if a == 0.0 {
        return clamp(-c / b, lo, hi);
    }
    let disc = max(b * b - 4.0 * a * c, 0.0);
    let q = -0.5 * (b + select(-sqrt(disc), sqrt(disc), b >= 0.0));
    let r1 = q / a;
    var r2 = r1;
    if q != 0.0 {
        r2 = c / q;
    }
    let d1 = abs(r1 - clamp(r1, lo, hi));
    let d2 = abs(r2 - clamp(r2, lo, hi));
    return clamp(select(r2, r1, d1 <= d2), lo, hi);
}

// control_flow's phi: Q|Q| + k(w) w|w| with w = u + Q.
fn control_phi(q: f32, u: f32, k_c: f32, k_e: f32) -> f32 {
    let w = u + q;
    return q * abs(q) + select(k_e, k_c, w >= 0.0) * w * abs(w);
}

// mirrors model::active_control::control_flow (the strut and the control are the private gear's)
fn control_flow(side: f32, area_m2: f32, s_m: f32, sdot_mps: f32, air_pa: f32) -> ControlFlow {
    let rho = gear.strut.oil_density_kg_m3;
    let a1 = gear.strut.hydraulic_area_m2;
    let source_pressure_pa = source_pressure_pa(rho, side);
    let g = path_conductance(rho, area_m2);
    let u = a1 * sdot_mps;
    let r = orifice_resistances(s_m);
    let k_c = g * r.x;
    let k_e = g * r.y;
    let e = g * (source_pressure_pa - air_pa);
    // The breaks in order, lo <= hi: Q = 0 and Q = -u.
    var lo: f32 = 0.0;
    var hi = -u;
    if u > 0.0 {
        lo = -u;
        hi = 0.0;
    }
    // sigma_q Q^2 + k sigma_w (u + Q)^2 = e in the interval where phi meets e.
    var sq: f32 = 1.0;
    var sw: f32 = -1.0;
    var k = k_e;
    var q_lo = lo;
    var q_hi = hi;
    if e >= control_phi(hi, u, k_c, k_e) {
        sw = 1.0;
        k = k_c;
        q_lo = hi;
        q_hi = CONTROL_HUGE;
    } else if e <= control_phi(lo, u, k_c, k_e) {
        sq = -1.0;
        q_lo = -CONTROL_HUGE;
        q_hi = lo;
    } else if u > 0.0 {
        sq = -1.0;
        sw = 1.0;
        k = k_c;
    }
    let flow_m3_s = root_in(sq + k * sw, 2.0 * k * sw * u, k * sw * u * u - e, q_lo, q_hi);
    return ControlFlow(flow_m3_s, sdot_mps + flow_m3_s / a1, source_pressure_pa);
}

// mirrors model::active_control::rollout_reference_n, the wing force at rest from the case's
// constants `cc`
fn rollout_reference_n() -> f32 {
    return gear.active_control.rollout_limit_n + (cc.m_f * G - cc.lift_f_n);
}

// mirrors model::active_control::reference_n: (limit, tolerance)
fn reference_n(mode: ControlMode, t_s: f32) -> vec2<f32> {
    if mode.code == CONTROL_RAMP {
        let f = min((t_s - mode.start_s) / gear.active_control.ramp_time_s, 1.0);
        return vec2<f32>(gear.active_control.limit_force_n + f * (rollout_reference_n() - gear.active_control.limit_force_n),
            gear.active_control.tolerance_n + f * (gear.active_control.rollout_tolerance_n - gear.active_control.tolerance_n));
    } else if mode.code == CONTROL_ROLLOUT {
        return vec2<f32>(rollout_reference_n(), gear.active_control.rollout_tolerance_n);
    }
    return vec2<f32>(gear.active_control.limit_force_n, gear.active_control.tolerance_n);
}

// mirrors model::active_control::ramp_fraction
fn ramp_fraction(mode: ControlMode, t_s: f32) -> f32 {
    if mode.code == CONTROL_RAMP {
        return (t_s - mode.start_s) / gear.active_control.ramp_time_s;
    }
    return 0.0;
}

// mirrors model::active_control::dead_band_n
fn dead_band_n(error_n: f32, tol_n: f32) -> f32 {
    if error_n > tol_n {
        return error_n - tol_n;
    } else if error_n < -tol_n {
        return error_n + tol_n;
    }
    return 0.0;
}

// mirrors model::active_control::commanded_spool_rate
fn commanded_spool_rate(mode: ControlMode, t_s: f32, stroke_accel_mps2: f32, sensed_n: f32) -> f32 {
    if mode.code == CONTROL_PASSIVE {
        return 0.0;
    }
    let reference = reference_n(mode, t_s);
    return stroke_accel_mps2 / gear.active_control.stroke_rate_span_mps
        + dead_band_n(sensed_n - reference.x, reference.y) / (gear.active_control.limit_force_n * gear.active_control.force_time_s);
}

// mirrors model::active_control::sensor_accel
fn sensor_accel(wing_force_n: f32, sensed_n: f32, sensed_rate: f32) -> f32 {
    let w = gear.active_control.sensor_omega_rad_s;
    return w * w * (wing_force_n - sensed_n) - 2.0 * gear.active_control.sensor_damping_ratio * w * sensed_rate;
}

// ---- The control's parts of src/model/forces.rs ----------------------------------------------

// mirrors model::forces::Forces' control_flow_m3_s to control_ramp_fraction
struct ControlForces {
    control_flow_m3_s: f32,
    control_source_power_w: f32,
    control_loss_power_w: f32,
    orifice_power_w: f32,
    spool_command_per_s: f32,
    sensor_accel_n_s2: f32,
    control_limit_n: f32,
    control_tolerance_n: f32,
    control_ramp_fraction: f32,
}

// What controlled_orifice_force_n gives: the orifice's force F_h1, the flow Q_c and the powers
// p_s Q_c, the valve's and line's loss and the orifice's.
struct ControlledOrifice {
    force_n: f32,
    flow_m3_s: f32,
    source_power_w: f32,
    loss_power_w: f32,
    orifice_power_w: f32,
}

// mirrors model::forces::controlled_orifice_force_n (the flow and the powers returned with the
// force, where Rust writes them into its forces; the spool's side is `side`)
fn controlled_orifice_force_n(side: f32, y: State, s: f32, sdot: f32) -> ControlledOrifice {
    let air_pa = gear.strut.air_pressure_abs_pa * y[IX_Q_AIR];
    let area = port_area_m2(side, opt_state(y, IX_SPOOL));
    let cf = control_flow(side, area, s, sdot, air_pa);
    let f_h1 = metering_force_n(s, cf.orifice_rate_mps);
    let q = cf.flow_m3_s;
    return ControlledOrifice(f_h1, q, cf.source_pressure_pa * q,
        (cf.source_pressure_pa - (air_pa + f_h1 / gear.strut.hydraulic_area_m2)) * q, f_h1 * cf.orifice_rate_mps);
}

// Whether the case's strut has the active control. Only a build with the part computes such a
// case (`simulate_cases` hands it back in the others).
fn has_active_control() -> bool {
    return HAS_ACTIVE_CONTROL && gear.active_control.has_active_control != 0u;
}

// mirrors model::forces::evaluate's control fields: those of Forces `f`, which `evaluate`
// returned at (t_s, y) in the discrete state `d` and `control`, the orifice's flow solved again
// (see the top of this file).
fn control_forces(d: Discrete, t_s: f32, y: State, f: Forces) -> ControlForces {
    var cf = ControlForces();
    let reference = reference_n(control.mode, t_s);
    cf.control_limit_n = reference.x;
    cf.control_tolerance_n = reference.y;
    cf.control_ramp_fraction = ramp_fraction(control.mode, t_s);
    // The spool is commanded while the strut telescopes (a locked strut passes no flow).
    if d.locked == 0u {
        let o = controlled_orifice_force_n(control.spool_side, y, f.stroke_m, f.stroke_rate_mps);
        cf.control_flow_m3_s = o.flow_m3_s;
        cf.control_source_power_w = o.source_power_w;
        cf.control_loss_power_w = o.loss_power_w;
        cf.orifice_power_w = o.orifice_power_w;
        let stroke_accel = (f.a1_mps2 - f.a2_mps2) / cc.cos_phi;
        cf.spool_command_per_s = commanded_spool_rate(control.mode, t_s, stroke_accel, opt_state(y, IX_SENSOR));
    }
    cf.sensor_accel_n_s2 = sensor_accel(f.wing_force_n, opt_state(y, IX_SENSOR), opt_state(y, IX_SENSOR_RATE));
    return cf;
}

// mirrors model::forces::derivative's rates of the control's states (`dy` with them set)
fn control_derivative(dy0: State, y: State, cf: ControlForces) -> State {
    var dy = dy0;
    set_opt_state(&dy, IX_CONTROL_VOLUME, cf.control_flow_m3_s);
    set_opt_state(&dy, IX_SPOOL, select(cf.spool_command_per_s, 0.0, control.spool_at_stop != 0u));
    set_opt_state(&dy, IX_SENSOR, opt_state(y, IX_SENSOR_RATE));
    set_opt_state(&dy, IX_SENSOR_RATE, cf.sensor_accel_n_s2);
    set_opt_state(&dy, IX_W_SOURCE, cf.control_source_power_w);
    set_opt_state(&dy, IX_W_CONTROL_LOSS, cf.control_loss_power_w);
    set_opt_state(&dy, IX_W_ORIFICE, cf.orifice_power_w);
    return dy;
}

// ---- The control's parts of src/solver/events.rs and landing.rs ------------------------------

// mirrors model::active_control::event_functions, as solver::events::control_events calls it
// (the mode and the spool are `control`'s)
fn control_events(g0: Events, y: State, cf: ControlForces) -> Events {
    var g = g0;
    let sensed = opt_state(y, IX_SENSOR);
    let scale = gear.active_control.limit_force_n;
    let mode = control.mode.code;
    if mode == CONTROL_PASSIVE {
        g[EV_CONTROL_MODE] = (sensed - gear.active_control.limit_force_n - gear.active_control.tolerance_n) / scale;
        return g;
    }
    if mode == CONTROL_IMPACT {
        let momentum = gear.mass.upper_kg * y[IX_V1];
        g[EV_CONTROL_MODE] = (gear.active_control.designed_impulse_n_s - momentum) / gear.active_control.designed_impulse_n_s;
    } else if mode == CONTROL_RAMP {
        // By its time (the limit, held at the roll-out value past the ramp's end, gives no crossing).
        g[EV_CONTROL_MODE] = cf.control_ramp_fraction - 1.0;
    }
    let spool = opt_state(y, IX_SPOOL);
    let side = control.spool_side;
    g[EV_CONTROL_SIDE] = side * spool;
    g[EV_CONTROL_BAND] = (abs(sensed - cf.control_limit_n) - cf.control_tolerance_n) / scale;
    if control.spool_at_stop != 0u {
        g[EV_SPOOL_STOP] = -side * cf.spool_command_per_s * gear.active_control.force_time_s;
    } else {
        g[EV_SPOOL_STOP] = side * spool - 1.0;
    }
    return g;
}

// mirrors solver::landing::ControlRecorder (its ControlRecord's times, each Some as its bit of
// `times_set`: 0 the start, 1 the high pressure, 2 the ramp, 3 the roll-out; CaseResult's order)
struct ControlRecorder {
    times_set: u32,
    time_start_s: f32,
    time_high_pressure_s: f32,
    time_ramp_s: f32,
    time_rollout_s: f32,
    peak_bleed_flow_m3_s: f32,
    time_peak_bleed_flow_s: f32,
    peak_injection_flow_m3_s: f32,
    time_peak_injection_flow_s: f32,
}

var<private> control_recorder: ControlRecorder;

// mirrors solver::landing::ControlRecorder::sample
fn control_sample(t: f32, flow_m3_s: f32) {
    if flow_m3_s < control_recorder.peak_bleed_flow_m3_s {
        control_recorder.peak_bleed_flow_m3_s = flow_m3_s;
        control_recorder.time_peak_bleed_flow_s = t;
    }
    if flow_m3_s > control_recorder.peak_injection_flow_m3_s {
        control_recorder.peak_injection_flow_m3_s = flow_m3_s;
        control_recorder.time_peak_injection_flow_s = t;
    }
}

// A phase's time, set once (Rust's Option::get_or_insert): bit `bit` of `times_set`.
fn control_record_time(bit: u32, t: f32) {
    if ((control_recorder.times_set >> bit) & 1u) == 0u {
        control_recorder.times_set |= 1u << bit;
        if bit == 0u {
            control_recorder.time_start_s = t;
        } else if bit == 1u {
            control_recorder.time_high_pressure_s = t;
        } else if bit == 2u {
            control_recorder.time_ramp_s = t;
        } else {
            control_recorder.time_rollout_s = t;
        }
    }
}

// mirrors model::active_control::apply_events, as solver::landing::control_events calls it and
// records the phases, with the forces' control fields `cf` at the event
fn apply_control_events(fired: array<u32, N_EVENTS>, t: f32, y: ptr<function, State>, cf: ControlForces) {
    if fired[EV_CONTROL_MODE] != 0u {
        let mode = control.mode.code;
        if mode == CONTROL_PASSIVE {
            // Active low pressure: the sensed force is over the band, so the spool moves to
            // bleed, unless the stroke's deceleration already commands it the other way.
            control.mode = ControlMode(CONTROL_IMPACT, 0.0);
            control.spool_side = select(1.0f, -1.0f, cf.spool_command_per_s < 0.0);
            control_record_time(0u, t);
        } else if mode == CONTROL_IMPACT {
            control.mode = ControlMode(CONTROL_RAMP, t);
            control_record_time(2u, t);
        } else if mode == CONTROL_RAMP {
            control.mode = ControlMode(CONTROL_ROLLOUT, 0.0);
            control_record_time(3u, t);
        }
    }
    if fired[EV_CONTROL_SIDE] != 0u && control.mode.code != CONTROL_PASSIVE {
        control.spool_side = -control.spool_side;
        control.spool_at_stop = 0u;
        if control.spool_side < 0.0 && control.mode.code == CONTROL_IMPACT {
            control_record_time(1u, t);
        }
    }
    if fired[EV_SPOOL_STOP] != 0u && control.mode.code != CONTROL_PASSIVE {
        control.spool_at_stop = 1u - control.spool_at_stop;
        if control.spool_at_stop != 0u {
            set_opt_state(y, IX_SPOOL, control.spool_side);
        }
    }
}

// mirrors solver::landing::strut_energy_residual, from the start's state `y0`
fn strut_energy_residual(c: CaseConstants, y: State, y0: State) -> f32 {
    let s = (y[IX_Z1] - y[IX_Z2]) / c.cos_phi;
    let s0 = (y0[IX_Z1] - y0[IX_Z2]) / c.cos_phi;
    let air_j = air_energy_j(s, opt_state(y, IX_CONTROL_VOLUME)) - air_energy_j(s0, opt_state(y0, IX_CONTROL_VOLUME));
    let work_in = y[IX_W_AXIAL] + gear.strut.atmospheric_pressure_pa * gear.strut.pneumatic_area_m2 * (s - s0)
        + opt_state(y, IX_W_SOURCE);
    let losses = opt_state(y, IX_W_ORIFICE) + opt_state(y, IX_W_CONTROL_LOSS);
    let size = abs(y[IX_W_AXIAL]) + abs(opt_state(y, IX_W_SOURCE)) + abs(air_j);
    return (work_in - air_j - losses) / max(size, 1.17549435e-38);
}
