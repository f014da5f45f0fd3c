//! Axial forces of the oleo-pneumatic strut: orifice (hydraulic), air spring, bearing friction
//! factor and end stop. All positive when resisting compression (`units` sign conventions).

use super::params::StrutParams;

/// Net orifice area at stroke `s_m` for flow in the direction of `sdot_mps`: the metering-pin
/// table (linear between points, constant beyond) in compression, the rebound orifice in
/// extension when one is given. Seed 000 §1.3 (A_n = A_o - A_p(s)) [RECON-HIGH].
pub fn net_orifice_area_m2(p: &StrutParams, s_m: f64, sdot_mps: f64) -> f64 {
    if sdot_mps < 0.0 {
        if let Some(a) = p.extension_orifice_area_m2 {
            return a;
        }
    }
    let t = &p.orifice;
    if t.len == 1 || s_m <= t.stroke_m[0] {
        return t.area_m2[0];
    }
    for i in 1..t.len {
        if s_m < t.stroke_m[i] {
            let f = (s_m - t.stroke_m[i - 1]) / (t.stroke_m[i] - t.stroke_m[i - 1]);
            return t.area_m2[i - 1] + f * (t.area_m2[i] - t.area_m2[i - 1]);
        }
    }
    t.area_m2[t.len - 1]
}

/// Hydraulic (orifice) force, velocity-squared law with separate C_d in compression and
/// extension: F_h = rho A_h^3 sdot |sdot| / (2 (C_d A_n)^2). Seed 000 eq. (2a) [RECON-HIGH].
pub fn hydraulic_force_n(p: &StrutParams, s_m: f64, sdot_mps: f64) -> f64 {
    let cd = if sdot_mps >= 0.0 { p.discharge_coefficient } else { p.extension_discharge_coefficient };
    let cda = cd * net_orifice_area_m2(p, s_m, sdot_mps);
    let ah = p.hydraulic_area_m2;
    p.oil_density_kg_m3 * ah * ah * ah * sdot_mps * sdot_mps.abs() / (2.0 * cda * cda)
}

/// Air volume over its fully extended value, v / v0 (1 at full extension, 0 when exhausted).
pub fn air_volume_ratio(p: &StrutParams, s_m: f64) -> f64 {
    1.0 - p.pneumatic_area_m2 * s_m / p.air_volume_m3
}

/// Smallest air volume ratio the model accepts; below it the case ends as `air_exhausted`.
pub const MIN_AIR_VOLUME_RATIO: f64 = 1e-3;

/// Pneumatic force, polytropic law p v^n = const on the absolute pressure, less the ambient
/// pressure on the pneumatic area: F_a = A_a (p_0 (v0/v)^n - p_atm). Seed 000 eq. (3)
/// [RECON-HIGH]; seed 004 §3.4 (absolute pressure in the gas law) \[I\]. The volume ratio is held
/// at `MIN_AIR_VOLUME_RATIO`, where the solver ends the case, so the force stays finite.
pub fn air_force_n(p: &StrutParams, s_m: f64) -> f64 {
    let ratio = air_volume_ratio(p, s_m).max(MIN_AIR_VOLUME_RATIO);
    let pressure = if p.polytropic_exponent == 0.0 {
        p.air_pressure_abs_pa
    } else {
        p.air_pressure_abs_pa * ratio.powf(-p.polytropic_exponent)
    };
    p.pneumatic_area_m2 * (pressure - p.atmospheric_pressure_pa)
}

/// Bearing friction factor k(s): friction force = k |F_N| for bearing coefficients mu1 (upper)
/// and mu2 (lower), k = (mu1 + mu2)(l2 - s)/(l1 + s) + mu2. Seed 000 eq. (4), seed 004 eq. (9)
/// [RECON-HIGH].
pub fn bearing_friction_factor(p: &StrutParams, s_m: f64, mu1: f64, mu2: f64) -> f64 {
    (mu1 + mu2) * (p.axle_to_lower_bearing_m - s_m) / (p.bearing_spacing_m + s_m) + mu2
}

/// Penetration of the end stop over which its damping builds up, as a fraction of the stroke.
pub const END_STOP_DAMPING_RAMP: f64 = 0.01;

/// Stiff end stop beyond the maximum stroke: a spring with damping that never pulls. The damping
/// grows linearly over the first `END_STOP_DAMPING_RAMP` of penetration, so that the force is
/// continuous when the stop is struck at speed (a jump there would make the peak depend on the
/// step size).
pub fn end_stop_force_n(p: &StrutParams, s_m: f64, sdot_mps: f64) -> f64 {
    let pen = s_m - p.max_stroke_m;
    if pen <= 0.0 {
        return 0.0;
    }
    let ramp = (pen / (END_STOP_DAMPING_RAMP * p.max_stroke_m)).min(1.0);
    (p.end_stop_stiffness_n_per_m * pen + ramp * p.end_stop_damping_n_s_per_m * sdot_mps).max(0.0)
}
