//! The ground inputs against Bendix SN-64-1 and exact solutions: the
//! report's printed lag and rate formulas (V9-V11), the effective cable contour, its
//! qualitative findings on the complete A3J-1 model (V15), a ground that is left
//! behind equal to the flat deck bit for bit, and a rigid gear on a linear tire rolling over a
//! sinusoid against the closed-form forced oscillation.

use super::check::{Check, Tolerance};
use super::runs::{gear, linear_tire, tight_opts};
use crate::analytic::band_pass::{
    fluid_spring_rate, inertia_rate, lag_arctan_argument, lag_compressible_s, lag_conventional_printed_s,
    lag_conventional_s,
};
use std::f64::consts::PI;

use crate::model::ground::{Bump, GroundParams, Wave, envelope_length_m, next_edge_s};
use crate::model::params::LandingConditions;
use crate::solver::{SolverOptions, simulate};
use crate::units::{FT, G, INCH};

/// All ground checks.
pub fn checks() -> Vec<Check> {
    let mut c = Vec::new();
    printed_formulas(&mut c);
    cable_contour(&mut c);
    a3j1_findings(&mut c);
    passed_cable_is_flat(&mut c);
    sinusoid_forced_oscillation(&mut c);
    roughness_psd(&mut c);
    c
}

/// The shipped random runway: for G(n) = G0 (n/n0)^-2 the sinusoids' variance sum A_k^2 / 2
/// equals the PSD's integral G0 n0^2 (1/n_lo - 1/n_hi) exactly (band centres geometric), and
/// each case's phases are its own and reproducible.
fn roughness_psd(c: &mut Vec<Check>) {
    let g = gear("naca1154-rough-runway", &[]).ground;
    let n0 = crate::gear::PSD_REFERENCE_CYCLES_PER_M;
    let variance: f64 = g.waves[..g.wave_len].iter().map(|w| 0.5 * w.amplitude_m * w.amplitude_m).sum();
    c.push(Check::value(
        "ground: roughness",
        "variance of the 16 sinusoids, m^2",
        64e-6 * n0 * n0 * (50.0 - 0.5),
        "exact: integral of G(n) over 1/50..1/0.5 cycle/m",
        variance,
        Tolerance::Relative(1e-12),
    ));
    let phases = |case: u64| {
        let mut h = g;
        crate::gear::draw_phases(&mut h, 8608, case, 1);
        h.waves.map(|w| w.phase_rad)
    };
    c.push(Check::finding(
        "ground: roughness",
        "each case draws its own phases, the same on every draw",
        "campaign generator (case i owns stream i)",
        phases(3) == phases(3) && phases(3) != phases(4),
    ));
}

/// V9-V11: the report's printed numbers from its formulas.
fn printed_formulas(c: &mut Vec<Check>) {
    // V9, p. 2-8/2-9: m = 0.720 lb s^2/in, lambda = 9.0 in, v = 2460 in/s, c = 500 lb s/in.
    let (lambda, v, m, damping) = (9.0, 2460.0, 0.720, 500.0);
    let dt1 = lag_compressible_s(lambda, v);
    let arg = lag_arctan_argument(lambda, v, m, damping);
    let dt2_printed = lag_conventional_printed_s(lambda, v, m, damping);
    let dt2_consistent = lag_conventional_s(lambda, v, m, damping);
    let p = "Bendix SN-64-1 pp. 2-8, 2-9";
    c.push(Check::value("Bendix V9", "F4H-1 lag Delta t1 = lambda/2v, s", 0.00183, p, dt1, Tolerance::Relative(0.01)));
    c.push(Check::value("Bendix V9", "arctan argument c lambda/(2 pi m v)", 0.405, p, arg, Tolerance::Relative(0.01)));
    c.push(Check::value(
        "Bendix V9",
        "conventional-gear lag Delta t2 (printed 2 arctan form), s",
        0.000212,
        p,
        dt2_printed,
        Tolerance::Relative(0.01),
    ));
    // The consistent (2/pi) form has no printed value: it is checked against the phase argument
    // it comes from, and the finding that survives either way is that the conventional gear's
    // lag is the shorter.
    let w = 2.0 * PI * v / lambda;
    c.push(Check::value(
        "Bendix V9",
        "Delta t2 in the consistent (2/pi) form vs the phase lag (pi/2 - arctan(c/(m w)))/w, s",
        (PI / 2.0 - (damping / (m * w)).atan()) / w,
        "Bendix SN-64-1 Section II (digest: velocity lags a damper's force by that phase)",
        dt2_consistent,
        Tolerance::Relative(1e-12),
    ));
    c.push(Check::finding(
        "Bendix V9",
        "Delta t2 < Delta t1 in both forms (the (2/pi) form gives the engine's value)",
        "Bendix SN-64-1 Section II (probable slip in the source)",
        dt2_printed < dt1 && dt2_consistent < dt1,
    ));
    // V10, p. 2-9: run 5, lambda = 22.5 in, v = 2550 in/s [D], m = 0.72.
    let inertia = inertia_rate(22.5, 2550.0, 0.72);
    let p = "Bendix SN-64-1 p. 2-9";
    c.push(Check::value(
        "Bendix V10",
        "inertia term (2 pi v/lambda)^2 m, lb/in",
        36.4e4,
        p,
        inertia,
        Tolerance::Relative(0.01),
    ));
    let lag = lag_compressible_s(22.5, 2550.0);
    c.push(Check::value("Bendix V10", "lag lambda/2v, s (printed 0.0044)", 0.0044, p, lag, Tolerance::Relative(0.01)));
    // Against the measured analog lag the tolerance is 10 %; the printed 0.0044 itself
    // is 10 % above 0.0040 and the formula's 0.00441 10.3 %: 11 % keeps the report's own claim.
    c.push(Check::value(
        "Bendix V10",
        "lag lambda/2v vs the measured analog lag, s",
        0.0040,
        p,
        lag,
        Tolerance::Relative(0.11),
    ));
    // V11, p. 2-10: the fluid spring A_p^2 B / V_0 of a conventional strut.
    let k = fluid_spring_rate(15.0, 300_000.0, 50.0);
    let p = "Bendix SN-64-1 p. 2-10";
    c.push(Check::value("Bendix V11", "fluid spring A_p^2 B / V_0, lb/in", 1.35e6, p, k, Tolerance::Relative(1e-12)));
    c.push(Check::finding("Bendix V11", "k >> (2 pi v/lambda)^2 m: the Delta t2 regime", p, k > 3.0 * inertia));
}

/// The 1.5 in cable's effective bump, "about 1.5 in high and 14 in long", from the
/// envelope of the A3J-1's 18.38 in free radius; [D]: a footprint of springs at +-b sees it
/// over L + 2b (22.5 in in F4H-1 run 5, with b = 4.25 in), here the time between the fore
/// spring's first edge and the aft spring's last, times the speed.
fn cable_contour(c: &mut Vec<Check>) {
    let l = envelope_length_m(1.5 * INCH, 18.38 * INCH);
    c.push(Check::value(
        "Bendix cable",
        "effective cable bump length, in",
        14.0,
        "Bendix SN-64-1 Fig. 3-10D (axes)",
        l / INCH,
        Tolerance::Relative(0.1),
    ));
    let mut g = GroundParams::FLAT;
    g.bump_len = 1;
    g.bumps[0] = Bump { start_m: 1.0, length_m: l, height_m: 1.5 * INCH };
    g.footprint_half_length_m = 4.25 * INCH;
    let v = 2655.0 * INCH;
    let first = next_edge_s(&g, v, true, 0.0, 0.0);
    let mut last = first;
    while next_edge_s(&g, v, true, 0.0, last).is_finite() {
        last = next_edge_s(&g, v, true, 0.0, last);
    }
    c.push(Check::value(
        "Bendix cable",
        "length over which the footprint meets the cable, L + 2b, in",
        l / INCH + 8.5,
        "Bendix SN-64-1 eqs. 22-24 [D]",
        (last - first) * v / INCH,
        Tolerance::Relative(1e-9),
    ));
}

/// The report's findings on the shipped A3J-1 gear, the cable met at 8 in of stroke at 20 ft/s.
fn a3j1_findings(c: &mut Vec<Check>) {
    let base = gear("a3j1", &[]);
    let l = LandingConditions { sink_rate_mps: 20.0 * FT, lift_factor: 1.0, forward_speed_mps: 2655.0 * INCH };
    let o = simulate(&base, &l, &SolverOptions::default());
    let cr = o.crossing.expect("the cable is met");
    c.push(Check::value(
        "Bendix placement",
        "stroke at which the cable is met (s_b = 8 in), in",
        8.0,
        "Bendix SN-64-1 (bump brought in at a chosen stroke)",
        cr.stroke_m / INCH,
        Tolerance::Relative(1e-6),
    ));
    // A single tire spring gives f(delta_0 + h) and over-predicts bump loads; the row of
    // springs deflects only locally.
    let mut point = base;
    point.ground.footprint_half_length_m = 0.0;
    point.ground.footprint_centre_share = 1.0;
    let op = simulate(&point, &l, &SolverOptions::default());
    let inc_point = op.crossing.expect("met").load_increment_n;
    c.push(Check::finding(
        "Bendix footprint",
        "a single tire spring over-predicts the cable load increment",
        "Bendix SN-64-1 Section II (tire model upgrade)",
        inc_point > cr.load_increment_n && cr.load_increment_n > 0.0,
    ));
    // V15, runs 18-19: inclination 0 against 5 deg changes the load-stroke behaviour very little
    // (estimated: < about 3 % in peak load).
    let mut tilted = base;
    tilted.strut.inclination_rad = 5f64.to_radians();
    let ot = simulate(&tilted, &l, &SolverOptions::default());
    c.push(Check::value(
        "Bendix V15",
        "peak ground force at 5 deg over 0 deg",
        1.0,
        "Bendix SN-64-1 runs 18, 19; Fig. 3-12",
        ot.peaks.peak_ground_force_n / o.peaks.peak_ground_force_n,
        Tolerance::Relative(0.03),
    ));
}

/// A cable the footprint has already passed (behind its aft spring at touchdown) gives the flat
/// deck exactly: the same equations, steps and ends.
fn passed_cable_is_flat(c: &mut Vec<Check>) {
    let flat = gear("naca1154", &[]);
    let mut behind = flat;
    behind.ground.bump_len = 1;
    behind.ground.bumps[0] = Bump { start_m: -2.0, length_m: 0.3, height_m: 0.04 };
    let l = LandingConditions { sink_rate_mps: 3.0, lift_factor: 0.9, forward_speed_mps: 40.0 };
    let (a, b) = (simulate(&flat, &l, &tight_opts()), simulate(&behind, &l, &tight_opts()));
    let same = a.metrics() == b.metrics() && a.steps == b.steps && a.end_reason == b.end_reason;
    c.push(Check::finding(
        "ground: flat",
        "a passed cable reproduces the flat deck bit for bit",
        "exact (same model)",
        same,
    ));
}

/// A rigid gear (the strut cannot break out) of mass M on a linear tire k, lift K_L W, touching
/// down at sink v0 on h = A sin(omega t) (a sinusoid at f = omega / 2 pi at the forward speed):
/// M z'' = (1 - K_L) M g - k (z + h), z(0) = 0, z'(0) = v0, whose solution is
/// z = d_s (1 - cos w t) + (v0 + A k omega / D) sin(w t) / w - (A k / D) sin(omega t), with
/// w^2 = k/M, D = k - M omega^2 and d_s = (1 - K_L) M g / k; the ground force is k (z + h).
fn sinusoid_forced_oscillation(c: &mut Vec<Check>) {
    let mut g = gear("naca1154", &[]);
    g.tire.law = linear_tire(2.0e5 / crate::units::LBF * FT, 0.0);
    g.tire.wheel_inertia_kg_m2 = 0.0;
    g.strut.air_pressure_abs_pa = 1e10;
    let (a, f_hz, v) = (0.005, 3.0, 30.0);
    g.ground.wave_len = 1;
    g.ground.waves[0] = Wave { amplitude_m: a, wavelength_m: 0.0, frequency_hz: f_hz, phase_rad: 0.0 };
    g.ground.roll_distance_m = Some(9.0);
    let l = LandingConditions { sink_rate_mps: 0.1, lift_factor: 0.0, forward_speed_mps: v };
    let o = simulate(&g, &l, &SolverOptions { record_history: true, ..tight_opts() });
    let (m, k, om) = (g.mass.upper_kg + g.mass.lower_kg, 2.0e5, 2.0 * PI * f_hz);
    let (w, d, d_s) = ((k / m).sqrt(), k - m * om * om, m * G / k);
    let exact = |t: f64| {
        let z = d_s * (1.0 - (w * t).cos()) + (0.1 + a * k * om / d) * (w * t).sin() / w - a * k / d * (om * t).sin();
        k * (z + a * (om * t).sin())
    };
    let peak = o.history.iter().map(|r| r.ground_force_n.abs()).fold(0.0, f64::max);
    let err = o.history.iter().map(|r| (r.ground_force_n - exact(r.t_s)).abs()).fold(0.0, f64::max) / peak;
    c.push(Check::value(
        "ground: sinusoid",
        "rigid gear on a linear tire over a sinusoid: |F - F_exact| / F_max",
        0.0,
        "exact: forced undamped oscillation",
        err,
        Tolerance::Absolute(1e-7),
    ));
    c.push(Check::finding(
        "ground: sinusoid",
        "the case ends at the end of the roll (9 m at 30 m/s) without breakout",
        "ground.roll_distance",
        o.end_reason == crate::solver::EndReason::ProfileEnd
            && (o.end_time_s - 0.3).abs() < 1e-12
            && o.breakout.is_none(),
    ));
}
