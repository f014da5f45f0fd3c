//! ACOLAG's series-hydraulic active control (NASA TN D-8080 §3.6, seed 002 digest §3.6): a servo
//! valve between the strut's piston chamber (under the metering orifice) and either a
//! low-pressure accumulator (bleed) or a high-pressure reservoir (inject), commanded from a
//! sensor of the wing force so that the force at the wing-gear interface stays within a band
//! about a limit.
//!
//! The TN's control equations are lost but for their structure; this module is that structure
//! in continuous time, with the engine's choices marked X:
//! - (C1) the cumulative control volume V_c (positive injected) takes air volume:
//!   p_a = p_0 [V_2 / (V_2 - A_2 s - V_c)]^n (`air_volume_ratio`);
//! - (C2) the orifice passes the piston's displacement plus the control flow, so its law takes
//!   the temporary velocity s'_t = s' + Q_c / A_1 (`ControlFlow::orifice_rate_mps`);
//! - (C3) the effective pressure at the valve is the piston chamber's less the line's loss, with
//!   the hydrostatic head of the source's fluid level above the strut's (X: a quadratic loss of
//!   K velocity heads in a line of area A_L);
//! - (C5) Q_c = C_d,co A_co V_eff, V_eff = sqrt(2 |dp| / rho) across the valve;
//! - (C4) the valve opening follows the change of stroke velocity (the spool rate is the stroke
//!   acceleration over `stroke_rate_span_mps`), trimmed by the force error beyond the band
//!   (`spool_rate_per_s`).
//!
//! The valve's flow and the orifice's meet in the piston chamber, whose pressure both set: the
//! two square-root laws are solved together, exactly (`control_flow`), so that no algebraic loop
//! and no lag of one step (the TN's sampled scheme) enters. Mirrored in WGSL function by function
//! (`shaders/active_control.wgsl`), in the shader's builds with the control.

use super::G;
use super::Real;
use super::params::{ActiveControl, StrutParams};
use super::strut;

/// What the control does (the discrete state `state::Discrete::control`), switched at events.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ControlMode {
    /// The gear is passive (valve closed) until the sensed wing force exceeds the limit's
    /// upper bound (TN Fig. 5(a)).
    Passive,
    /// Impact: the wing force held in the limit's band, bleeding (low pressure) or injecting
    /// (high pressure) by the spool's side (TN Fig. 5(b), (c)).
    Impact,
    /// The impact-to-roll-out transition: the limit falls linearly from the impact value to the
    /// roll-out value from `start_s` over the ramp time, with the roll-out tolerance.
    Ramp {
        /// When the upper mass's remaining momentum reached the designed impulse, s.
        start_s: Real,
    },
    /// Roll-out: the wing force held about the roll-out limit.
    RollOut,
}

impl ControlMode {
    /// The history's and the record's code of the mode on the spool's `side`: 0 passive, 1 active
    /// low pressure (bleed), 2 active high pressure (inject), 3 the ramp, 4 roll-out.
    pub fn code(self, side: Real) -> Real {
        match self {
            ControlMode::Passive => 0.0,
            ControlMode::Impact if side > 0.0 => 1.0,
            ControlMode::Impact => 2.0,
            ControlMode::Ramp { .. } => 3.0,
            ControlMode::RollOut => 4.0,
        }
    }
}

/// The flows and pressures of the piston chamber at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ControlFlow {
    /// Control flow Q_c into the strut, m^3/s (negative: bleed).
    pub flow_m3_s: Real,
    /// The temporary velocity s'_t = s' + Q_c / A_1 that the orifice law takes (C2), m/s.
    pub orifice_rate_mps: Real,
    /// Pressure of the control's source at the strut's fluid level, absolute, Pa: the
    /// accumulator's or the reservoir's plus the hydrostatic head.
    pub source_pressure_pa: Real,
}

/// Air volume over its fully extended value with the control volume `v_c_m3` in the strut,
/// 1 - (A_2 s + V_c) / V_2 (C1).
pub fn air_volume_ratio(p: &StrutParams, s_m: Real, v_c_m3: Real) -> Real {
    1.0 - (p.pneumatic_area_m2 * s_m + v_c_m3) / p.air_volume_m3
}

/// The closed form of the air pressure ratio with the control volume (C1): (V_2 / V)^n, the
/// volume held at `strut::MIN_AIR_VOLUME_RATIO` as in `strut::air_pressure_ratio`.
pub fn air_pressure_ratio(p: &StrutParams, s_m: Real, v_c_m3: Real) -> Real {
    if p.polytropic_exponent == 0.0 {
        return 1.0;
    }
    let ratio = air_volume_ratio(p, s_m, v_c_m3).max(strut::MIN_AIR_VOLUME_RATIO);
    (-p.polytropic_exponent * ratio.ln()).exp()
}

/// Rate of the air pressure ratio q: the air volume shrinks at A_2 s' + Q_c, so
/// dq/dt = n q (A_2 s' + Q_c) / V.
pub fn air_pressure_ratio_rate(p: &StrutParams, q: Real, s_m: Real, sdot_mps: Real, v_c_m3: Real, q_c: Real) -> Real {
    let volume_m3 = p.air_volume_m3 * air_volume_ratio(p, s_m, v_c_m3).max(strut::MIN_AIR_VOLUME_RATIO);
    p.polytropic_exponent * q * (p.pneumatic_area_m2 * sdot_mps + q_c) / volume_m3
}

/// Work done on the air from full extension to stroke `s_m` with the control volume `v_c_m3`,
/// integral of p (-dV), J: p_0 V_2 ((V_2/V)^(n-1) - 1) / (n - 1) for the polytropic law (its
/// limits at n = 1 and at n = 0, a constant pressure).
pub fn air_energy_j(p: &StrutParams, s_m: Real, v_c_m3: Real) -> Real {
    let v = air_volume_ratio(p, s_m, v_c_m3);
    let n = p.polytropic_exponent;
    let p0v0 = p.air_pressure_abs_pa * p.air_volume_m3;
    if n == 0.0 {
        p0v0 * (1.0 - v)
    } else if n == 1.0 {
        -p0v0 * v.ln()
    } else {
        p0v0 * ((-(n - 1.0) * v.ln()).exp() - 1.0) / (n - 1.0)
    }
}

/// Square-root-law resistance of the metering orifice in each direction, R = rho / (2 (C_d A_n)^2),
/// Pa/(m^3/s)^2: (compression, extension).
pub fn orifice_resistances(p: &StrutParams, s_m: Real) -> (Real, Real) {
    let cda_c = p.discharge_coefficient * strut::net_orifice_area_m2(p, s_m, 1.0);
    let cda_e = p.extension_discharge_coefficient * strut::net_orifice_area_m2(p, s_m, -1.0);
    (p.oil_density_kg_m3 / (2.0 * cda_c * cda_c), p.oil_density_kg_m3 / (2.0 * cda_e * cda_e))
}

/// Conductance of the valve's open port and the line in series, G = Q|Q| / dp, m^6/(s^2 Pa):
/// dp = (rho / 2) Q|Q| (1 / (C_d,co A_co)^2 + K / A_L^2) (C3, C5), zero when the port is shut.
pub fn path_conductance(ac: &ActiveControl, rho: Real, area_m2: Real) -> Real {
    let cda = ac.discharge_coefficient * area_m2;
    let cda2 = cda * cda;
    2.0 / rho * cda2 / (1.0 + ac.line_loss_heads * cda2 / (ac.line_area_m2 * ac.line_area_m2))
}

/// Open port area of the valve at spool position `spool` on side `side` (+1 the accumulator's
/// port, -1 the reservoir's), m^2: its full area times the opening, held within [0, 1] (the
/// spool's travel stops at 1, `state::Discrete::spool_at_stop`; the clamp at 0 only takes up
/// rounding at the side's switch, where the spool crosses its centre).
pub fn port_area_m2(ac: &ActiveControl, side: Real, spool: Real) -> Real {
    let opening = (side * spool).clamp(0.0, 1.0);
    if side > 0.0 { ac.bleed_area_m2 * opening } else { ac.injection_area_m2 * opening }
}

/// The source pressure on `side` at the strut's fluid level, absolute, Pa.
pub fn source_pressure_pa(ac: &ActiveControl, rho: Real, side: Real) -> Real {
    let p = if side > 0.0 { ac.accumulator_pressure_pa } else { ac.reservoir_pressure_pa };
    p + rho * G * ac.head_m
}

/// The root in [lo, hi] (or the nearest to it) of a q^2 + b q + c = 0, roots taken without
/// cancellation.
pub fn root_in(a: Real, b: Real, c: Real, lo: Real, hi: Real) -> Real {
    let pick = |r: Real| r.clamp(lo, hi);
    let dist = |r: Real| (r - pick(r)).abs();
    if a == 0.0 {
        return pick(-c / b);
    }
    let disc = (b * b - 4.0 * a * c).max(0.0);
    let q = -0.5 * (b + if b >= 0.0 { disc.sqrt() } else { -disc.sqrt() });
    let r1 = q / a;
    let r2 = if q != 0.0 { c / q } else { r1 };
    pick(if dist(r1) <= dist(r2) { r1 } else { r2 })
}

/// The control flow at stroke `s_m`, stroke rate `sdot_mps` and absolute air pressure
/// `air_pa`, through the port of area `area_m2` to the source on `side`. The piston chamber's
/// pressure p_H is common to both paths: p_H - p_a = R_o w|w| with the orifice flow
/// w = A_1 s' + Q, and Q|Q| = G (p_s - p_H). Eliminating p_H,
/// phi(Q) = Q|Q| + G R_o(w) w|w| = G (p_s - p_a): phi increases strictly with Q, and it is one
/// quadratic between its breaks at Q = 0 and w = 0, so the root is found exactly in the
/// interval where phi crosses the right side.
pub fn control_flow(
    p: &StrutParams,
    ac: &ActiveControl,
    side: Real,
    area_m2: Real,
    s_m: Real,
    sdot_mps: Real,
    air_pa: Real,
) -> ControlFlow {
    let rho = p.oil_density_kg_m3;
    let a1 = p.hydraulic_area_m2;
    let source_pressure_pa = source_pressure_pa(ac, rho, side);
    let g = path_conductance(ac, rho, area_m2);
    let u = a1 * sdot_mps;
    let (r_c, r_e) = orifice_resistances(p, s_m);
    let (k_c, k_e) = (g * r_c, g * r_e);
    let e = g * (source_pressure_pa - air_pa);
    let phi = |q: Real| {
        let w = u + q;
        q * q.abs() + if w >= 0.0 { k_c } else { k_e } * w * w.abs()
    };
    // The breaks in order, lo <= hi: Q = 0 and Q = -u.
    let (lo, hi) = if u > 0.0 { (-u, 0.0) } else { (0.0, -u) };
    // sigma_q Q^2 + k sigma_w (u + Q)^2 = e in the interval where phi meets e.
    let (sq, sw, k, from, to) = if e >= phi(hi) {
        (1.0, 1.0, k_c, hi, Real::INFINITY)
    } else if e <= phi(lo) {
        (-1.0, -1.0, k_e, Real::NEG_INFINITY, lo)
    } else if u > 0.0 {
        (-1.0, 1.0, k_c, lo, hi)
    } else {
        (1.0, -1.0, k_e, lo, hi)
    };
    let flow_m3_s = root_in(sq + k * sw, 2.0 * k * sw * u, k * sw * u * u - e, from, to);
    ControlFlow { flow_m3_s, orifice_rate_mps: sdot_mps + flow_m3_s / a1, source_pressure_pa }
}

/// The roll-out limit as a wing force, N: the TN's roll-out limit is incremental, referenced to
/// the wing force at rest `rest_wing_n` (the fuselage's weight less its lift on the wing's
/// bending spring, `model::rollout::StaticState::bending_force_n`; 0 for a rigid airframe).
pub fn rollout_reference_n(ac: &ActiveControl, rest_wing_n: Real) -> Real {
    ac.rollout_limit_n + rest_wing_n
}

/// The limit force and its tolerance at time `t_s` in `mode`, N: the impact limit, the ramp's
/// linear fall from it to the roll-out limit with the tolerance raised linearly to the roll-out
/// one (the TN's "raised" tolerance; raised at once, it would leave the spool idle while the
/// limit falls away from the force), and the roll-out limit (`rollout_reference_n`).
pub fn reference_n(ac: &ActiveControl, mode: ControlMode, t_s: Real, rest_wing_n: Real) -> (Real, Real) {
    match mode {
        ControlMode::Passive | ControlMode::Impact => (ac.limit_force_n, ac.tolerance_n),
        ControlMode::Ramp { start_s } => {
            let f = ((t_s - start_s) / ac.ramp_time_s).min(1.0);
            (
                ac.limit_force_n + f * (rollout_reference_n(ac, rest_wing_n) - ac.limit_force_n),
                ac.tolerance_n + f * (ac.rollout_tolerance_n - ac.tolerance_n),
            )
        }
        ControlMode::RollOut => (rollout_reference_n(ac, rest_wing_n), ac.rollout_tolerance_n),
    }
}

/// The force error beyond the tolerance band, N: 0 within +-`tol_n` of the limit, the excess
/// outside (continuous; its kinks are the `CONTROL_BAND` event).
pub fn dead_band_n(error_n: Real, tol_n: Real) -> Real {
    if error_n > tol_n {
        error_n - tol_n
    } else if error_n < -tol_n {
        error_n + tol_n
    } else {
        0.0
    }
}

/// The commanded spool rate, 1/s (positive toward the bleed port): the stroke acceleration over
/// the span of stroke rate that strokes the spool fully (C4, the opening follows the change of
/// stroke velocity: in bleed as the stroke speeds up, in injection as the extension velocity
/// grows), plus the sensed force's error beyond the band over the limit force and the force
/// time (the TN's trim: the opening rate reduced, or the spool closed, to hold the band). 0 while
/// passive.
pub fn commanded_spool_rate(
    ac: &ActiveControl,
    mode: ControlMode,
    t_s: Real,
    stroke_accel_mps2: Real,
    sensed_n: Real,
    rest_wing_n: Real,
) -> Real {
    if mode == ControlMode::Passive {
        return 0.0;
    }
    let (limit_n, tol_n) = reference_n(ac, mode, t_s, rest_wing_n);
    stroke_accel_mps2 / ac.stroke_rate_span_mps
        + dead_band_n(sensed_n - limit_n, tol_n) / (ac.limit_force_n * ac.force_time_s)
}

/// Acceleration of the sensor's reading, N/s^2: the reading F_m of the wing force F_w through a
/// mass with (torsional) damping, F_m'' = w^2 (F_w - F_m) - 2 zeta w F_m' (TN D-8080: the sensor
/// mass and its critical damping coefficient; values lost).
pub fn sensor_accel(ac: &ActiveControl, wing_force_n: Real, sensed_n: Real, sensed_rate: Real) -> Real {
    let w = ac.sensor_omega_rad_s;
    w * w * (wing_force_n - sensed_n) - 2.0 * ac.sensor_damping_ratio * w * sensed_rate
}

/// What the control's event functions read at an instant besides its discrete state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ControlInstant {
    /// The sensor's reading, N.
    pub sensed_n: Real,
    /// The spool's position.
    pub spool: Real,
    /// The spool rate the control commands, 1/s.
    pub spool_command_per_s: Real,
    /// The limit and its tolerance at the instant, N (`reference_n`).
    pub limit_n: Real,
    /// See `limit_n`.
    pub tolerance_n: Real,
    /// The momentum at the wing-gear interface, down positive, N s: the upper mass's (the single
    /// gear), the mass on the gear times the interface's speed (the airframe).
    pub momentum_n_s: Real,
    /// The time since the ramp started over the ramp's time (`ramp_fraction`).
    pub ramp_fraction: Real,
}

/// The time since the ramp of `mode` started over the ramp's time at `t_s`, not held at 1
/// (0 outside the ramp): the ramp ends where it reaches 1.
pub fn ramp_fraction(ac: &ActiveControl, mode: ControlMode, t_s: Real) -> Real {
    match mode {
        ControlMode::Ramp { start_s } => (t_s - start_s) / ac.ramp_time_s,
        _ => 0.0,
    }
}

/// The number of the control's event functions (`event_functions`).
pub const N_EVENTS: usize = 4;

/// The control's event functions in the order: its mode (passive: the sensed force rising
/// through the limit's upper bound; impact: the momentum at the interface falling to the designed
/// impulse; the ramp: its time running out), the spool through its centre (the valve changes its
/// port), the sensed force through an edge of the band (a kink of the spool rate), and the spool
/// reaching its stop at full opening (on the stop: its command turning back). While passive only
/// the first is active; an inactive one reads 1.
pub fn event_functions(
    ac: &ActiveControl,
    mode: ControlMode,
    spool_side: Real,
    spool_at_stop: bool,
    at: &ControlInstant,
) -> [Real; N_EVENTS] {
    let mut g = [1.0; N_EVENTS];
    let scale = ac.limit_force_n;
    match mode {
        ControlMode::Passive => {
            g[0] = (at.sensed_n - ac.limit_force_n - ac.tolerance_n) / scale;
            return g;
        }
        ControlMode::Impact => g[0] = (ac.designed_impulse_n_s - at.momentum_n_s) / ac.designed_impulse_n_s,
        // By its time: the limit, held at the roll-out value past the ramp's end, would stay at
        // that value and give the root finder no crossing.
        ControlMode::Ramp { .. } => g[0] = at.ramp_fraction - 1.0,
        ControlMode::RollOut => {}
    }
    g[1] = spool_side * at.spool;
    g[2] = ((at.sensed_n - at.limit_n).abs() - at.tolerance_n) / scale;
    g[3] = if spool_at_stop {
        -spool_side * at.spool_command_per_s * ac.force_time_s
    } else {
        spool_side * at.spool - 1.0
    };
    g
}

/// What the control's events changed (`apply_events`): the phases that began, for the record,
/// and the spool reaching its stop, where its position is to be set to its side.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Switched {
    /// The control started (the impact's active low pressure).
    pub started: bool,
    /// The valve went from low to high pressure in the impact.
    pub high_pressure: bool,
    /// The ramp to the roll-out limit started.
    pub ramp: bool,
    /// The roll-out limit was reached.
    pub rollout: bool,
    /// The spool came onto its stop.
    pub spool_on_stop: bool,
}

impl Switched {
    /// Writes `t_s` into the record's time of each phase that began (start, low to high
    /// pressure, ramp, roll-out), where none is written yet.
    pub fn record(&self, t_s: Real, [start, high_pressure, ramp, rollout]: [&mut Option<Real>; 4]) {
        for (began, time) in
            [(self.started, start), (self.high_pressure, high_pressure), (self.ramp, ramp), (self.rollout, rollout)]
        {
            if began {
                time.get_or_insert(t_s);
            }
        }
    }
}

/// Carry out the control's events that fired at time `t_s` (`fired` in `event_functions`'
/// order) on its discrete state, with the spool rate commanded there (TN D-8080's phases).
pub fn apply_events(
    mode: &mut ControlMode,
    spool_side: &mut Real,
    spool_at_stop: &mut bool,
    fired: [bool; N_EVENTS],
    t_s: Real,
    spool_command_per_s: Real,
) -> Switched {
    let mut s = Switched::default();
    if fired[0] {
        match *mode {
            ControlMode::Passive => {
                // Active low pressure: the sensed force is over the band, so the spool moves to
                // bleed, unless the stroke's deceleration already commands it the other way.
                *mode = ControlMode::Impact;
                *spool_side = if spool_command_per_s < 0.0 { -1.0 } else { 1.0 };
                s.started = true;
            }
            ControlMode::Impact => {
                *mode = ControlMode::Ramp { start_s: t_s };
                s.ramp = true;
            }
            ControlMode::Ramp { .. } => {
                *mode = ControlMode::RollOut;
                s.rollout = true;
            }
            ControlMode::RollOut => {}
        }
    }
    if fired[1] && *mode != ControlMode::Passive {
        *spool_side = -*spool_side;
        *spool_at_stop = false;
        s.high_pressure = *spool_side < 0.0 && *mode == ControlMode::Impact;
    }
    if fired[3] && *mode != ControlMode::Passive {
        *spool_at_stop = !*spool_at_stop;
        s.spool_on_stop = *spool_at_stop;
    }
    s
}

/// Recycling (TN D-8080): after lift-off and full extension the control returns to its impact
/// mode, the valve shut (the caller sets the spool to 0); the volume it moved stays moved.
pub fn recycle(mode: &mut ControlMode, spool_side: &mut Real, spool_at_stop: &mut bool) {
    *mode = ControlMode::Passive;
    (*spool_side, *spool_at_stop) = (1.0, false);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::params::{OrificeTable, StrutParams};

    fn strut() -> StrutParams {
        StrutParams {
            hydraulic_area_m2: 4.374e-3,
            pneumatic_area_m2: 5.353e-3,
            orifice: OrificeTable::constant(5.189e-5),
            discharge_coefficient: 0.9,
            extension_discharge_coefficient: 0.7,
            oil_density_kg_m3: 850.0,
            air_volume_m3: 1.0038e-3,
            polytropic_exponent: 1.12,
            ..StrutParams::default()
        }
    }

    fn control() -> ActiveControl {
        ActiveControl {
            limit_force_n: 21.46e3,
            tolerance_n: 334.0,
            rollout_limit_n: 0.0,
            rollout_tolerance_n: 2134.0,
            ramp_time_s: 0.037,
            designed_impulse_n_s: 0.5 * 21.46e3 * 0.037,
            bleed_area_m2: 1e-4,
            injection_area_m2: 5e-5,
            discharge_coefficient: 0.61,
            accumulator_pressure_pa: 3e5,
            reservoir_pressure_pa: 2.1e7,
            line_loss_heads: 2.0,
            line_area_m2: 2e-4,
            head_m: 0.3,
            stroke_rate_span_mps: 1.5,
            force_time_s: 0.01,
            sensor_omega_rad_s: 600.0,
            sensor_damping_ratio: 0.7,
        }
    }

    /// The flow satisfies both square-root laws with one piston-chamber pressure, in every
    /// region of signs (bleed and injection, the orifice in either direction).
    #[test]
    fn the_flow_meets_both_laws_in_the_piston_chamber() {
        let (p, ac) = (strut(), control());
        let (r_c, r_e) = orifice_resistances(&p, 0.05);
        for side in [1.0, -1.0] {
            for sdot in [-2.0, -0.3, 0.0, 0.4, 1.3, 2.7] {
                for air in [3e5, 2e6, 6e6, 2.5e7] {
                    for area in [1e-6, 2e-5, 1e-4] {
                        let cf = control_flow(&p, &ac, side, area, 0.05, sdot, air);
                        let w = p.hydraulic_area_m2 * cf.orifice_rate_mps;
                        let p_h = air + if w >= 0.0 { r_c } else { r_e } * w * w.abs();
                        let g = path_conductance(&ac, p.oil_density_kg_m3, area);
                        let q = cf.flow_m3_s;
                        let residual = q * q.abs() - g * (cf.source_pressure_pa - p_h);
                        let scale = g * (cf.source_pressure_pa - air).abs() + q * q;
                        assert!(residual.abs() <= 1e-9 * scale, "side {side} sdot {sdot} air {air} area {area}");
                        assert!((w - p.hydraulic_area_m2 * sdot - q).abs() <= 1e-15 * (1.0 + q.abs()), "volume");
                    }
                }
            }
        }
    }

    /// A shut port passes nothing, and the orifice then sees the stroke rate itself.
    #[test]
    fn a_shut_port_leaves_the_passive_strut() {
        let (p, ac) = (strut(), control());
        let cf = control_flow(&p, &ac, 1.0, 0.0, 0.05, 1.1, 2e6);
        assert_eq!(cf.flow_m3_s, 0.0);
        assert_eq!(cf.orifice_rate_mps, 1.1);
    }

    /// The dead band is continuous and zero inside the band.
    #[test]
    fn the_dead_band_is_continuous() {
        assert_eq!(dead_band_n(300.0, 334.0), 0.0);
        assert_eq!(dead_band_n(-334.0, 334.0), 0.0);
        assert!((dead_band_n(334.0 + 1e-9, 334.0)).abs() < 1e-8);
        assert_eq!(dead_band_n(1334.0, 334.0), 1000.0);
        assert_eq!(dead_band_n(-1334.0, 334.0), -1000.0);
    }

    /// The ramp falls linearly from the impact limit to the roll-out limit over the ramp time.
    #[test]
    fn the_ramp_is_linear() {
        let ac = control();
        let mode = ControlMode::Ramp { start_s: 0.1 };
        assert_eq!(reference_n(&ac, mode, 0.1, 0.0).0, ac.limit_force_n);
        assert!((reference_n(&ac, mode, 0.1 + 0.5 * ac.ramp_time_s, 0.0).0 - 0.5 * ac.limit_force_n).abs() < 1e-9);
        assert_eq!(reference_n(&ac, mode, 1.0, 0.0).0, ac.rollout_limit_n);
    }
}
