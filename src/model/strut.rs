//! Axial forces of the oleo-pneumatic strut: orifice (hydraulic: metering orifice with a constant
//! or Reynolds-dependent C_d, and snubber), air spring, bearing friction factor and end stop. All positive when resisting compression (`units` sign conventions).

use super::Real;

use super::real_consts::PI;

use super::params::{Snubber, StrutParams, WahiDischarge};

/// Net orifice area at stroke `s_m` for flow in the direction of `sdot_mps`: the metering-pin
/// table (linear between points, constant beyond) in compression, the rebound orifice in
/// extension when one is given. NACA Report 1154 (A_n = A_o - A_p(s)) [RECON-HIGH].
pub fn net_orifice_area_m2(p: &StrutParams, s_m: Real, sdot_mps: Real) -> Real {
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

/// Hydraulic diameter D_h of the net orifice area `area_m2` for flow in the direction of
/// `sdot_mps`, m: the annulus between the hole D_0 and the pin, D_0 - d, which is the diametral
/// clearance Delta D (Wahi), from A_n = pi/4 (D_0^2 - d^2); a rebound orifice is a round
/// hole of its area. Written as (4 A_n / pi) / (D_0 + d), so that a small clearance loses no
/// digits to cancellation (the shader is f32).
pub fn hydraulic_diameter_m(p: &StrutParams, area_m2: Real, sdot_mps: Real) -> Real {
    let a4 = 4.0 * area_m2 / PI;
    if sdot_mps < 0.0 && p.extension_orifice_area_m2.is_some() {
        return a4.sqrt();
    }
    let d0 = p.orifice.diameter_m;
    a4 / (d0 + (d0 * d0 - a4).max(0.0).sqrt())
}

/// Stroke rate at which the metering orifice's Reynolds number is 1, m/s: with the orifice
/// velocity A_h |sdot| / A_n, Re_1 = rho (A_h |sdot| / A_n) D_h / mu = |sdot| / this.
/// Wahi eq. (25) and its check A2.
pub fn metering_unit_reynolds_rate_mps(p: &StrutParams, area_m2: Real, hydraulic_diameter_m: Real) -> Real {
    p.oil_viscosity_pa_s * area_m2 / (p.oil_density_kg_m3 * p.hydraulic_area_m2 * hydraulic_diameter_m)
}

/// Reynolds number Re_1 of the metering orifice at stroke `s_m` and rate `sdot_mps`.
/// Wahi eq. (25) \[S\].
pub fn metering_reynolds_number(p: &StrutParams, s_m: Real, sdot_mps: Real) -> Real {
    let area = net_orifice_area_m2(p, s_m, sdot_mps);
    sdot_mps.abs() / metering_unit_reynolds_rate_mps(p, area, hydraulic_diameter_m(p, area, sdot_mps))
}

/// Fanning friction factor times Re of laminar flow between parallel plates, f_p Re = 24, with Re
/// on the hydraulic diameter. Wahi's f_p = f2(Re) is not tabulated in the source; the laminar law
/// is the engine's choice, as the paper gives no f_p \[I\]. It underestimates turbulent wall friction, which is a few
/// per cent of the head at the Reynolds numbers of a stroke.
pub const LAMINAR_FANNING_RE: Real = 24.0;

/// Fraction F of the largest pressure recovery that an orifice of length/width Z regains in
/// extension, F = 1 - exp(-0.95 (Z - 1.15)), held at 0 for Z <= 1.15 where the formula turns
/// negative (the jet does not reattach). Wahi eq. (30) \[S\], the clamp the engine's \[I\].
pub fn recovery_fraction(z: Real) -> Real {
    (1.0 - (-0.95 * (z - 1.15)).exp()).max(0.0)
}

/// Velocity heads lost in the metering orifice, 1/C_d1^2 = viscous / Re_1 + kinetic, as
/// (viscous, kinetic), at Z = 2 L_1 / D_h (eq. 27). Compression, eq. (24):
/// 64/Re + 2 f_p Z + K; extension, eq. (29): 2.25 + 2 f_p Z - F(Z); f_p = 24/Re. The direction
/// labels are the paper's (the forms suggest viscous and turbulent regimes instead; this law keeps
/// the paper's labels). Wahi eqs. (24)-(30) \[S\]/\[R\].
pub fn metering_heads(w: &WahiDischarge, z: Real, compression: bool) -> (Real, Real) {
    let friction = 2.0 * LAMINAR_FANNING_RE * z;
    if compression { (64.0 + friction, w.compression_kinetic_heads) } else { (friction, 2.25 - recovery_fraction(z)) }
}

/// Wahi's discharge coefficient C_d1 at Reynolds number `re` (infinite: no viscous loss) and
/// length/width `z`. Wahi eqs. (24), (29).
pub fn metering_discharge_coefficient(w: &WahiDischarge, re: Real, z: Real, compression: bool) -> Real {
    let (viscous, kinetic) = metering_heads(w, z, compression);
    1.0 / (viscous / re + kinetic).sqrt()
}

/// Hydraulic force of the metering orifice, F_h1 = rho A_h^3 sdot |sdot| / (2 (C_d A_n)^2), with
/// the constant C_d of each direction (NACA Report 1154 eq. (2a) [RECON-HIGH]) or Wahi's C_d1(Re, Z)
/// (Wahi eqs. (19)-(30)). Re_1 follows from the stroke rate, a state variable, so the law is
/// explicit (no algebraic loop: it is evaluated before the forces). It is
/// written as |sdot| / C_d1^2 = viscous v_1 + kinetic |sdot| (v_1 the rate where Re_1 = 1), which
/// stays finite at sdot = 0 and gives the laminar limit F_h1 ∝ sdot.
pub fn metering_force_n(p: &StrutParams, s_m: Real, sdot_mps: Real) -> Real {
    let area = net_orifice_area_m2(p, s_m, sdot_mps);
    let ah = p.hydraulic_area_m2;
    let Some(w) = p.wahi_discharge else {
        let cd = if sdot_mps >= 0.0 { p.discharge_coefficient } else { p.extension_discharge_coefficient };
        let cda = cd * area;
        return p.oil_density_kg_m3 * ah * ah * ah * sdot_mps * sdot_mps.abs() / (2.0 * cda * cda);
    };
    let d_h = hydraulic_diameter_m(p, area, sdot_mps);
    let (viscous, kinetic) = metering_heads(&w, 2.0 * w.orifice_length_m / d_h, sdot_mps >= 0.0);
    let heads_rate = viscous * metering_unit_reynolds_rate_mps(p, area, d_h) + kinetic * sdot_mps.abs();
    p.oil_density_kg_m3 * ah * ah * ah * sdot_mps * heads_rate / (2.0 * area * area)
}

/// Merritt's short-tube law switches branches at D Re / L = 50.
pub const MERRITT_SWITCH: Real = 50.0;

/// |sdot| / C_d2^2 of Merritt's law for a snubber path whose x = L/(D Re) is `c_mps / v_mps`:
/// 1/C_d2^2 = 1.5 + 13.74 sqrt(x) for D Re / L >= 50 (Wahi eq. (32), read as squared:
/// the copy's exponent is lost), else 2.28 + 64 x (Merritt's laminar branch, \[X\]: the upper branch alone
/// would send C_d2 to 0 and the force to sdot^1.5 at low rates). The branches differ by 3 % at
/// the switch, as in Merritt. With `v_mps` = 1 this is 1/C_d2^2 at x = `c_mps`.
pub fn merritt_heads_rate_mps(c_mps: Real, v_mps: Real) -> Real {
    if v_mps >= MERRITT_SWITCH * c_mps {
        1.5 * v_mps + 13.74 * (c_mps * v_mps).sqrt()
    } else {
        2.28 * v_mps + 64.0 * c_mps
    }
}

/// Merritt's C_d2 at x = L/(D Re). Wahi eq. (32) \[R\], read as squared.
pub fn merritt_discharge_coefficient(x: Real) -> Real {
    1.0 / merritt_heads_rate_mps(x, 1.0).sqrt()
}

/// Snubber force F_h2 = rho (A_2 - A_1)^3 sdot |sdot| / (2 A_or^2 C_d2^2): the annulus oil through
/// the upper-bearing holes in compression, through the snubber orifices in extension (check
/// valve closed). Wahi eq. (31) \[R\], with the density the copy loses. With Merritt's
/// law, x = L/(D Re) = mu n pi L / (4 rho (A_2 - A_1) |sdot|) (the reading of (32)'s damaged
/// bracket: the hole diameter cancels, "(S)" is |sdot|).
pub fn snubber_force_n(p: &StrutParams, sn: &Snubber, sdot_mps: Real) -> Real {
    let path = if sdot_mps >= 0.0 { sn.compression } else { sn.extension };
    let a = sn.annulus_area_m2;
    let v = sdot_mps.abs();
    let heads_rate = match sn.discharge_coefficient {
        Some(cd) => v / (cd * cd),
        None => {
            let c = p.oil_viscosity_pa_s * path.count * PI * path.length_m / (4.0 * p.oil_density_kg_m3 * a);
            merritt_heads_rate_mps(c, v)
        }
    };
    p.oil_density_kg_m3 * a * a * a * sdot_mps * heads_rate / (2.0 * path.area_m2 * path.area_m2)
}

/// Hydraulic force F_h = F_h1 + F_h2: the metering orifice and, when there is one, the snubber.
/// Wahi eq. (18).
pub fn hydraulic_force_n(p: &StrutParams, s_m: Real, sdot_mps: Real) -> Real {
    let f_h1 = metering_force_n(p, s_m, sdot_mps);
    match &p.snubber {
        Some(sn) => f_h1 + snubber_force_n(p, sn, sdot_mps),
        None => f_h1,
    }
}

/// Air volume over its fully extended value, v / v0 (1 at full extension, 0 when exhausted).
pub fn air_volume_ratio(p: &StrutParams, s_m: Real) -> Real {
    1.0 - p.pneumatic_area_m2 * s_m / p.air_volume_m3
}

/// Smallest air volume ratio the model accepts; below it the case ends as `air_exhausted`.
pub const MIN_AIR_VOLUME_RATIO: Real = 1e-3;

/// Absolute air pressure over its value at full extension, p / p_0 = (v0/v)^n at stroke `s_m`:
/// the polytropic law p v^n = const. NACA Report 1154 eq. (3) [RECON-HIGH]; Wahi (absolute
/// pressure in the gas law) \[I\]. The volume ratio is held at `MIN_AIR_VOLUME_RATIO`, where
/// the solver ends the case, so the pressure stays finite.
pub fn air_pressure_ratio(p: &StrutParams, s_m: Real) -> Real {
    if p.polytropic_exponent == 0.0 {
        return 1.0;
    }
    let ratio = air_volume_ratio(p, s_m).max(MIN_AIR_VOLUME_RATIO);
    // ratio^-n as exp(-n ln ratio): half the cost of a general power, as accurate here.
    (-p.polytropic_exponent * ratio.ln()).exp()
}

/// Rate of the pressure ratio q = p / p_0 at stroke `s_m` and stroke rate `sdot_mps`: from
/// d(p v^n)/dt = 0, dq/dt = n q A_a sdot / V (the volume held as in `air_pressure_ratio`). The
/// solver integrates q with the motion (`state::ix::Q_AIR`), which needs no power.
pub fn air_pressure_ratio_rate(p: &StrutParams, q: Real, s_m: Real, sdot_mps: Real) -> Real {
    let volume_m3 = p.air_volume_m3 * air_volume_ratio(p, s_m).max(MIN_AIR_VOLUME_RATIO);
    p.polytropic_exponent * q * p.pneumatic_area_m2 * sdot_mps / volume_m3
}

/// Pneumatic force at the pressure ratio `q` = p / p_0, less the ambient pressure on the
/// pneumatic area: F_a = A_a (p_0 q - p_atm).
pub fn air_force_at_ratio_n(p: &StrutParams, q: Real) -> Real {
    p.pneumatic_area_m2 * (p.air_pressure_abs_pa * q - p.atmospheric_pressure_pa)
}

/// Pneumatic force at stroke `s_m`, F_a = A_a (p_0 (v0/v)^n - p_atm) (`air_pressure_ratio`).
pub fn air_force_n(p: &StrutParams, s_m: Real) -> Real {
    air_force_at_ratio_n(p, air_pressure_ratio(p, s_m))
}

/// Bearing friction factor k(s): friction force = k |F_N| for bearing coefficients mu1 (upper)
/// and mu2 (lower), k = (mu1 + mu2)(l2 - s)/(l1 + s) + mu2. NACA Report 1154 eq. (4), Wahi eq. (9)
/// [RECON-HIGH].
pub fn bearing_friction_factor(p: &StrutParams, s_m: Real, mu1: Real, mu2: Real) -> Real {
    (mu1 + mu2) * (p.axle_to_lower_bearing_m - s_m) / (p.bearing_spacing_m + s_m) + mu2
}

/// Penetration of the end stop over which its damping builds up, as a fraction of the stroke.
pub const END_STOP_DAMPING_RAMP: Real = 0.01;

/// Stiff end stop beyond the maximum stroke: a spring with damping that never pulls. The damping
/// grows linearly over the first `END_STOP_DAMPING_RAMP` of penetration, so that the force is
/// continuous when the stop is struck at speed (a jump there would make the peak depend on the
/// step size).
pub fn end_stop_force_n(p: &StrutParams, s_m: Real, sdot_mps: Real) -> Real {
    let pen = s_m - p.max_stroke_m;
    if pen <= 0.0 {
        return 0.0;
    }
    let ramp = (pen / (END_STOP_DAMPING_RAMP * p.max_stroke_m)).min(1.0);
    (p.end_stop_stiffness_n_per_m * pen + ramp * p.end_stop_damping_n_s_per_m * sdot_mps).max(0.0)
}
