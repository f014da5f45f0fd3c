//! Wahi, "Oleopneumatic Shock Strut Dynamic Analysis and Its Real-Time Simulation":
//! exact checks derived from its equations (A1-A10), the metering and snubber forces at prescribed rates
//! against the orifice equations, and the structural finding B2. The paper gives no gear data,
//! so the orifice checks run on the placeholders of `wahi-example.toml`: they test
//! the equations, not a gear.

use super::check::{Check, Tolerance};
use super::runs::{gear, landing_fps, linear_tire, run, tight_opts};
use std::f64::consts::PI;

use crate::model::params::{GearParams, LandingConditions, StrutParams, WahiDischarge};
use crate::model::strut::{
    air_force_n, hydraulic_diameter_m, hydraulic_force_n, merritt_discharge_coefficient,
    metering_discharge_coefficient, metering_force_n, metering_reynolds_number, net_orifice_area_m2, snubber_force_n,
};
use crate::solver::SolverOptions;
use crate::solver::ode::{dopri5_step, error_norm, step_factor};
use crate::units::{G, INCH};

const SRC: &str = "Wahi";

/// All Wahi checks.
pub fn checks() -> Vec<Check> {
    let mut c = Vec::new();
    polytropic_ode(&mut c);
    locked_and_vertical(&mut c);
    equations_of_motion(&mut c);
    conservative_energy(&mut c);
    spin_up(&mut c);
    orifice_geometry(&mut c);
    metering_discharge(&mut c);
    snubber_discharge(&mut c);
    forces_at_prescribed_rates(&mut c);
    wahi_gear_run(&mut c);
    c
}

/// The orifice hole D_0 and the clearances Delta D of `wahi-example.toml`'s pin, in, at its
/// strokes (in): the file's placeholders, restated so the checks do not read them back.
const PIN_D0_IN: f64 = 0.6;
const PIN_STROKE_IN: [f64; 4] = [0.0, 3.0, 5.0, 7.2];
const PIN_CLEARANCE_IN: [f64; 4] = [0.0924, 0.085, 0.072, 0.062];

/// A1: the net area of each clearance, A_n = (pi/4)(D_0^2 - (D_0 - Delta D)^2) (eq. 22 with
/// d = D_0 - Delta D), and the annulus' hydraulic diameter back from it equals the clearance
/// (the nomenclature: Re = (D - d) G_0 / mu). A2: Re_1 at a pin point, eq. (25),
/// 4 rho Q_1 / (pi mu (2 D_0 - Delta D)) with Q_1 = A_h sdot.
fn orifice_geometry(c: &mut Vec<Check>) {
    let s = gear("wahi-example", &[]).strut;
    let d0 = PIN_D0_IN * INCH;
    let (mut area_err, mut dh_err) = (0.0f64, 0.0f64);
    for (i, dd_in) in PIN_CLEARANCE_IN.iter().enumerate() {
        let dd = dd_in * INCH;
        let a_n = PI / 4.0 * (d0 * d0 - (d0 - dd) * (d0 - dd));
        let engine = net_orifice_area_m2(&s, PIN_STROKE_IN[i] * INCH, 1.0);
        area_err = area_err.max((engine - a_n).abs() / a_n);
        dh_err = dh_err.max((hydraulic_diameter_m(&s, engine, 1.0) - dd).abs() / dd);
    }
    c.push(Check::value(
        "Wahi A1",
        "clearance pin net area at its 4 points, worst rel. error",
        0.0,
        &format!("{SRC} eq. (22)"),
        area_err,
        Tolerance::Absolute(1e-12),
    ));
    c.push(Check::value(
        "Wahi A1",
        "annulus D_h = diametral clearance, worst rel. error",
        0.0,
        &format!("{SRC} nomenclature (D - d)"),
        dh_err,
        Tolerance::Absolute(1e-12),
    ));
    for (i, sdot) in [(1, 2.0), (2, -0.3)] {
        let dd = PIN_CLEARANCE_IN[i] * INCH;
        let q = s.hydraulic_area_m2 * sdot;
        let expected = 4.0 * s.oil_density_kg_m3 * q.abs() / (PI * s.oil_viscosity_pa_s * (2.0 * d0 - dd));
        c.push(Check::value(
            "Wahi A2",
            &format!("Re_1 at stroke {} in, sdot = {sdot} m/s", PIN_STROKE_IN[i]),
            expected,
            &format!("{SRC} eq. (25)"),
            metering_reynolds_number(&s, PIN_STROKE_IN[i] * INCH, sdot),
            Tolerance::Relative(1e-12),
        ));
    }
}

/// A6: eq. (29) with f_p = 0 (Re -> infinity): 1/C_d1^2 = 2.25 - F(Z), F from eq. (30), held
/// at 0 for Z <= 1.15. So C_d1 = 1/1.5 for Z <= 1.15, 1/sqrt(1.25 +
/// exp(-0.95 x 1.85)) at Z = 3 and 1/sqrt(1.25) as Z -> infinity. Also
/// eq. (24) at high Re (1/sqrt(K)) and both laws at a finite Re with f_p = 24/Re [I].
fn metering_discharge(c: &mut Vec<Check>) {
    let w = WahiDischarge { orifice_length_m: 0.0, compression_kinetic_heads: 1.2346 };
    let ext = |z: f64| metering_discharge_coefficient(&w, f64::INFINITY, z, false);
    for (label, z, expected) in [
        ("Z = 0.5 (F clamped to 0)", 0.5, 1.0 / 1.5),
        ("Z = 1.15", 1.15, 1.0 / 1.5),
        ("Z = 3", 3.0, 1.0 / (1.25 + (-0.95f64 * 1.85).exp()).sqrt()),
        ("Z -> infinity (Z = 1e3)", 1e3, 1.0 / 1.25f64.sqrt()),
    ] {
        c.push(Check::value(
            "Wahi A6",
            &format!("extension C_d1, f_p = 0, {label}"),
            expected,
            &format!("{SRC} eqs. (29)-(30)"),
            ext(z),
            Tolerance::Absolute(1e-4),
        ));
    }
    c.push(Check::value(
        "Wahi A6",
        "compression C_d1 as Re -> infinity, K = 1.2346",
        1.0 / 1.2346f64.sqrt(),
        &format!("{SRC} eq. (24): 1/C_d1^2 -> K"),
        metering_discharge_coefficient(&w, f64::INFINITY, 5.0, true),
        Tolerance::Relative(1e-12),
    ));
    // Re = 1000, Z = 5: 1/C_d1^2 = 64/Re + 2 (24/Re) Z + K (compression), 2.25 + 2 (24/Re) Z - F(5).
    let (re, z) = (1000.0, 5.0);
    let compression = 1.0 / (64.0 / re + 48.0 * z / re + 1.2346f64).sqrt();
    let extension = 1.0 / (2.25 + 48.0 * z / re - (1.0 - (-0.95f64 * 3.85).exp())).sqrt();
    for (dir, expected, comp) in [("compression", compression, true), ("extension", extension, false)] {
        c.push(Check::value(
            "Wahi C_d1(Re)",
            &format!("{dir} C_d1 at Re = 1000, Z = 5, f_p = 24/Re"),
            expected,
            &format!("{SRC} eqs. (24), (29); f_p laminar (not tabulated by Wahi)"),
            metering_discharge_coefficient(&w, re, z, comp),
            Tolerance::Relative(1e-12),
        ));
    }
}

/// A7: eq. (32) squared, C_d2 = (1.5 + 13.74 sqrt(x))^(-1/2) for x = L/(D Re)
/// <= 0.02 (D Re / L >= 50), and Merritt's low-Re branch (2.28 + 64 x)^(-1/2) above [X].
fn snubber_discharge(c: &mut Vec<Check>) {
    for (label, x, expected) in [
        ("Re -> infinity", 0.0, 1.0 / 1.5f64.sqrt()),
        ("D Re/L = 50, upper branch", 0.02, 1.0 / (1.5 + 13.74 * 0.02f64.sqrt()).sqrt()),
        ("D Re/L = 20, low-Re branch", 0.05, 1.0 / (2.28f64 + 64.0 * 0.05).sqrt()),
        ("D Re/L = 10, low-Re branch", 0.1, 1.0 / (2.28f64 + 64.0 * 0.1).sqrt()),
    ] {
        c.push(Check::value(
            "Wahi A7",
            &format!("Merritt C_d2, {label}"),
            expected,
            &format!("{SRC} eq. (32) squared; Merritt low-Re branch"),
            merritt_discharge_coefficient(x),
            Tolerance::Absolute(1e-4),
        ));
    }
    // Just past the switch the low-Re branch takes over: 1/C_d2^2 = 2.28 + 64 x, not 1.5 + ...
    let x = 0.02 * (1.0 + 1e-9);
    c.push(Check::value(
        "Wahi A7",
        "Merritt C_d2 just past D Re/L = 50, low-Re branch",
        1.0 / (2.28f64 + 64.0 * x).sqrt(),
        &format!("{SRC} eq. (32); Merritt low-Re branch"),
        merritt_discharge_coefficient(x),
        Tolerance::Absolute(1e-4),
    ));
}

/// The metering force at a prescribed stroke and rate, F_h1 = rho A_h^3 sdot |sdot| /
/// (2 A_n^2 C_d1^2) (eqs. 19-21, density restored), with C_d1 from eqs. (24)/(29) at the
/// Re of eq. (25) and Z = 2 L_1 / Delta D (eq. 27); the snubber force F_h2 = rho (A_2 - A_1)^3
/// sdot |sdot| / (2 A_or^2 C_d2^2) (eq. 31) with x = L/(D Re) from the holes' own diameter and
/// velocity (D = sqrt(4 A_or / (n pi)), V = (A_2 - A_1) |sdot| / A_or). All worked here from
/// the equations, apart from the engine's functions.
fn forces_at_prescribed_rates(c: &mut Vec<Check>) {
    let g = gear("wahi-example", &[]);
    let s = g.strut;
    let (rho, mu, ah) = (s.oil_density_kg_m3, s.oil_viscosity_pa_s, s.hydraulic_area_m2);
    let w = s.wahi_discharge.expect("wahi-example uses Wahi's law");
    let d0 = PIN_D0_IN * INCH;
    // At the pin's second point (3 in), where the table holds the clearance exactly.
    let (stroke, dd) = (PIN_STROKE_IN[1] * INCH, PIN_CLEARANCE_IN[1] * INCH);
    let a_n = PI / 4.0 * dd * (2.0 * d0 - dd);
    for sdot in [1.5f64, 0.05, -1.5] {
        let re = 4.0 * rho * ah * sdot.abs() / (PI * mu * (2.0 * d0 - dd));
        let z = 2.0 * w.orifice_length_m / dd;
        let f_p = 24.0 / re;
        let inv_cd2 = if sdot >= 0.0 {
            64.0 / re + 2.0 * f_p * z + w.compression_kinetic_heads
        } else {
            2.25 + 2.0 * f_p * z - (1.0 - (-0.95 * (z - 1.15)).exp()).max(0.0)
        };
        let expected = rho * ah.powi(3) * sdot * sdot.abs() * inv_cd2 / (2.0 * a_n * a_n);
        c.push(Check::value(
            "Wahi F_h1",
            &format!("metering force at 3 in, sdot = {sdot} m/s, N"),
            expected,
            &format!("{SRC} eqs. (19)-(30)"),
            metering_force_n(&s, stroke, sdot),
            Tolerance::Relative(1e-12),
        ));
    }
    let sn = s.snubber.expect("wahi-example has a snubber");
    let a = sn.annulus_area_m2;
    // 1 m/s and 0.5 mm/s: the upper and the low-Re branch of eq. (32) in each direction.
    for sdot in [1.0f64, 5e-4, -1.0, -5e-4] {
        let path = if sdot >= 0.0 { sn.compression } else { sn.extension };
        let d = (4.0 * path.area_m2 / (path.count * PI)).sqrt();
        let v_hole = a * sdot.abs() / path.area_m2;
        let x = path.length_m / (d * rho * v_hole * d / mu);
        let inv_cd2 = if x <= 0.02 { 1.5 + 13.74 * x.sqrt() } else { 2.28 + 64.0 * x };
        let expected = rho * a.powi(3) * sdot * sdot.abs() * inv_cd2 / (2.0 * path.area_m2 * path.area_m2);
        c.push(Check::value(
            "Wahi F_h2",
            &format!("snubber force, sdot = {sdot} m/s (x = {x:.3e}), N"),
            expected,
            &format!("{SRC} eqs. (31)-(32)"),
            snubber_force_n(&s, &sn, sdot),
            Tolerance::Relative(1e-12),
        ));
    }
    let (stroke, sdot) = (4.0 * INCH, -0.8);
    c.push(Check::value(
        "Wahi F_h",
        "F_h = F_h1 + F_h2 at 4 in, sdot = -0.8 m/s, N",
        metering_force_n(&s, stroke, sdot) + snubber_force_n(&s, &sn, sdot),
        &format!("{SRC} eq. (18)"),
        hydraulic_force_n(&s, stroke, sdot),
        Tolerance::Relative(1e-15),
    ));
}

/// A8 on the Wahi gear (the upper-mass equation holds with C_d1(Re) and the snubber), and B2
/// (Fig. 4, structural): through a drop with rebound, C_d1 and Re_1 vary along the stroke,
/// and the snubber resists the extension (F_h2 opposes sdot).
fn wahi_gear_run(c: &mut Vec<Check>) {
    let g = gear("wahi-example", &[]);
    let l = landing_fps(10.0, 0.8);
    let o = run(&g, &l, &SolverOptions { record_history: true, ..tight_opts() });
    c.push(Check::value(
        "Wahi A8",
        "upper-mass residual / weight, wahi-example gear",
        0.0,
        &format!("{SRC} eqs. (1)-(3)"),
        upper_mass_residual(&g, &l, &o.history),
        Tolerance::Absolute(1e-12),
    ));
    let s: StrutParams = g.strut;
    let w = s.wahi_discharge.expect("Wahi's law");
    let moving: Vec<_> = o.history.iter().filter(|r| r.locked == 0.0 && r.stroke_rate_mps.abs() > 0.05).collect();
    let cd = |r: &&crate::solver::outcome::HistoryRow| {
        let (st, sd) = (r.stroke_m, r.stroke_rate_mps);
        let dh = hydraulic_diameter_m(&s, net_orifice_area_m2(&s, st, sd), sd);
        metering_discharge_coefficient(
            &w,
            metering_reynolds_number(&s, st, sd),
            2.0 * w.orifice_length_m / dh,
            sd >= 0.0,
        )
    };
    let (lo, hi) = moving.iter().map(cd).fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(x), b.max(x)));
    let re: Vec<f64> = moving.iter().map(|r| metering_reynolds_number(&s, r.stroke_m, r.stroke_rate_mps)).collect();
    let re_ratio = re.iter().copied().fold(0.0, f64::max) / re.iter().copied().fold(f64::INFINITY, f64::min);
    c.push(Check::finding(
        "Wahi B2",
        "C_d1 varies > 1 %, Re_1 > 10x through the stroke",
        "Wahi Fig. 4",
        hi / lo > 1.01 && re_ratio > 10.0,
    ));
    let sn = s.snubber.expect("a snubber");
    let rebound: Vec<_> = moving.iter().filter(|r| r.stroke_rate_mps < 0.0).collect();
    c.push(Check::finding(
        "Wahi B2",
        "the snubber resists the rebound: F_h2 < 0 while sdot < 0",
        "Wahi, the snubber (p_b rises in rebound)",
        !rebound.is_empty() && rebound.iter().all(|r| snubber_force_n(&s, &sn, r.stroke_rate_mps) < 0.0),
    ));
}

/// Largest residual of M1 z1'' = M1 g - L - F_s cos(phi) - F_Na sin(phi) over `history`, per
/// unit of the gear's weight.
fn upper_mass_residual(g: &GearParams, l: &LandingConditions, history: &[crate::solver::outcome::HistoryRow]) -> f64 {
    let (m1, m2) = (g.mass.upper_kg, g.mass.lower_kg);
    let lift = l.lift_factor * (m1 + m2) * G;
    let (cp, sp) = (g.strut.inclination_rad.cos(), g.strut.inclination_rad.sin());
    history
        .iter()
        .map(|r| {
            let a1 = -r.upper_accel_g * G;
            (m1 * a1 - (m1 * G - lift - r.strut_force_n * cp - r.normal_force_n * sp)).abs() / ((m1 + m2) * G)
        })
        .fold(0.0, f64::max)
}

/// A3: the analog form of the air spring, y' = n (A_a/V0)(y + 1)/(1 - A_a S/V0) S', integrated
/// along a stroke path, equals the closed form used by the engine: 1 + y = F_a/F_a0.
fn polytropic_ode(c: &mut Vec<Check>) {
    let mut g = gear("naca1154", &[("strut.polytropic_exponent", "1.1")]).strut;
    g.atmospheric_pressure_pa = 0.0;
    let (aa, v0, n) = (g.pneumatic_area_m2, g.air_volume_m3, g.polytropic_exponent);
    let f_a0 = air_force_n(&g, 0.0);
    for r in [0.1, 0.3, 0.5, 0.7] {
        // Along S(t) = S_end t, t in [0, 1].
        let s_end = r * v0 / aa;
        let mut f = |t: f64, y: &[f64; 1]| [n * (aa / v0) * (y[0] + 1.0) / (1.0 - aa * s_end * t / v0) * s_end];
        let (mut t, mut y, mut h): (f64, [f64; 1], f64) = (0.0, [0.0], 1e-3);
        let mut k = f(t, &y);
        while t < 1.0 {
            let step = dopri5_step(&mut f, t, &y, &k, h.min(1.0 - t));
            let err = error_norm(&step.err, &y, &step.y, 1e-12, &[1e-14]);
            if err <= 1.0 {
                t += h.min(1.0 - t);
                y = step.y;
                k = step.f_end;
            }
            h *= step_factor(err);
        }
        let closed = air_force_n(&g, s_end) / f_a0 - 1.0;
        c.push(Check::value(
            "Wahi A3",
            &format!("air spring y at A_a S/V0 = {r}, n = 1.1"),
            y[0],
            &format!("{SRC} eq. (7) integrated"),
            closed,
            Tolerance::Relative(1e-6),
        ));
    }
}

/// A4: while locked, z1'' = z2'' = g - (L + F_V)/(m1 + m2) and the stroke stays 0 until the
/// required force exceeds the preload. A5: with phi = 0 and no drag, friction coefficients have
/// no effect at all (F_N = 0).
fn locked_and_vertical(c: &mut Vec<Check>) {
    let g = gear("naca1154", &[]);
    let l = landing_fps(8.86, 1.0);
    let o = run(&g, &l, &SolverOptions { record_history: true, ..tight_opts() });
    let m = g.mass.upper_kg + g.mass.lower_kg;
    let t_b = o.breakout.map_or(0.0, |b| b.time_s);
    let locked: Vec<_> = o.history.iter().filter(|r| r.t_s < t_b).collect();
    let worst = locked
        .iter()
        .map(|r| ((-r.upper_accel_g * G) - (G - (l.lift_factor * m * G + r.ground_force_n) / m)).abs())
        .fold(0.0, f64::max);
    c.push(Check::value(
        "Wahi A4",
        "locked phase: |z'' - (g - (L + F_V)/M)|, m/s^2",
        0.0,
        &format!("{SRC} eqs. (2), (4)"),
        worst,
        Tolerance::Absolute(1e-9),
    ));
    let f_a0 = air_force_n(&g.strut, 0.0);
    let held = locked.iter().all(|r| r.stroke_m == 0.0 && r.strut_force_n <= f_a0 * (1.0 + 1e-9));
    c.push(Check::finding(
        "Wahi A4",
        "stroke 0 and strut force <= F_a0 until breakout",
        &format!("{SRC} eq. (6)"),
        held && !locked.is_empty(),
    ));
    let gf = gear("naca1154", &[("strut.upper_bearing_friction", "0.2"), ("strut.lower_bearing_friction", "0.2")]);
    let (a, b) = (run(&g, &l, &tight_opts()), run(&gf, &l, &tight_opts()));
    c.push(Check::value(
        "Wahi A5",
        "phi = 0, no drag: peak upper accel with mu = 0.2 vs mu = 0, g",
        a.peaks.peak_upper_accel_g,
        &format!("{SRC} eqs. (9)-(10): F_Na = 0"),
        b.peaks.peak_upper_accel_g,
        Tolerance::Relative(1e-14),
    ));
}

/// A8: on an inclined strut with friction and spin-up drag, every sample satisfies the
/// upper-mass equation M1 z1'' = M1 g - L - F_s cos(phi) - F_Na sin(phi) and the normal force
/// F_Na = F_Vg sin(phi) - F_Hg cos(phi) + (W2/g) z1'' sin(phi) - W2 sin(phi).
fn equations_of_motion(c: &mut Vec<Check>) {
    let g = gear(
        "naca1154",
        &[
            ("strut.inclination", "12 deg"),
            ("strut.upper_bearing_friction", "0.1"),
            ("strut.lower_bearing_friction", "0.1"),
            ("strut.seal_friction", "300 N"),
        ],
    );
    let l = LandingConditions { sink_rate_mps: 3.0, lift_factor: 0.9, forward_speed_mps: 50.0 };
    let o = run(&g, &l, &SolverOptions { record_history: true, ..tight_opts() });
    let (m1, m2) = (g.mass.upper_kg, g.mass.lower_kg);
    let lift = l.lift_factor * (m1 + m2) * G;
    let (cp, sp) = (g.strut.inclination_rad.cos(), g.strut.inclination_rad.sin());
    let scale = (m1 + m2) * G;
    let (mut upper, mut normal) = (0.0f64, 0.0f64);
    for r in &o.history {
        let a1 = -r.upper_accel_g * G;
        upper = upper.max((m1 * a1 - (m1 * G - lift - r.strut_force_n * cp - r.normal_force_n * sp)).abs() / scale);
        let f_na = r.ground_force_n * sp - r.drag_force_n * cp + m2 * a1 * sp - m2 * G * sp;
        normal = normal.max((r.normal_force_n - f_na).abs() / scale);
    }
    c.push(Check::value(
        "Wahi A8",
        "upper-mass equation residual / weight, all samples",
        0.0,
        &format!("{SRC} eqs. (1)-(3)"),
        upper,
        Tolerance::Absolute(1e-12),
    ));
    c.push(Check::value(
        "Wahi A8",
        "normal-force equation residual / weight, all samples",
        0.0,
        &format!("{SRC} eq. (10)"),
        normal,
        Tolerance::Absolute(1e-12),
    ));
    c.push(Check::finding(
        "Wahi A8",
        "friction acts (inclined strut with drag)",
        &format!("{SRC} eq. (9)"),
        o.history.iter().any(|r| r.normal_force_n.abs() > 100.0),
    ));
}

/// A9: no orifice, no friction, linear tire, no lift, no drag: kinetic + gravity + tire +
/// polytropic air energy (in closed form, independent of the engine's work integrals) stays
/// constant until the first top-out, where re-locking is inelastic (or the end stop, which is
/// damped).
fn conservative_energy(c: &mut Vec<Check>) {
    let mut g = gear("naca1154", &[]);
    g.strut.oil_density_kg_m3 = 0.0;
    g.tire.law = linear_tire(21.3e3, 0.0);
    let k = 21.3e3 * crate::units::LBF / crate::units::FT;
    let l = LandingConditions { sink_rate_mps: 2.0, lift_factor: 0.0, forward_speed_mps: 0.0 };
    let o = run(&g, &l, &SolverOptions { record_history: true, max_time_s: 0.5, ..tight_opts() });
    let s = g.strut;
    let (p0, v0, aa, n) = (s.air_pressure_abs_pa, s.air_volume_m3, s.pneumatic_area_m2, s.polytropic_exponent);
    let air = |st: f64| p0 * v0 / (n - 1.0) * ((1.0 - aa * st / v0).powf(1.0 - n) - 1.0);
    let (m1, m2) = (g.mass.upper_kg, g.mass.lower_kg);
    let energy = |r: &crate::solver::outcome::HistoryRow| {
        0.5 * m1 * r.v1_mps.powi(2) + 0.5 * m2 * r.v2_mps.powi(2) - (m1 * r.z1_m + m2 * r.z2_m) * G
            + 0.5 * k * r.z2_m.max(0.0).powi(2)
            + air(r.stroke_m)
    };
    let e0 = energy(&o.history[0]);
    let t_b = o.breakout.map_or(0.0, |b| b.time_s);
    let drift = o
        .history
        .iter()
        .skip_while(|r| r.t_s <= t_b)
        .take_while(|r| r.locked == 0.0 && r.stroke_m < s.max_stroke_m)
        .map(|r| (energy(r) - e0).abs() / e0)
        .fold(0.0, f64::max);
    c.push(Check::value(
        "Wahi A9",
        "energy drift until first top-out, relative",
        0.0,
        &format!("{SRC} A9 (conservative system)"),
        drift,
        Tolerance::Absolute(1e-6),
    ));
}

/// A10: during spin-up the impulse of the drag load equals I V_H / r^2 (impulse-momentum on the
/// wheel), with the drag F_H = mu F_V integrated from the time history, independent of the
/// engine's wheel state.
fn spin_up(c: &mut Vec<Check>) {
    let g = gear("naca1154", &[("tire.wheel_inertia", "2.0 slug*ft^2")]);
    let l = LandingConditions { sink_rate_mps: 2.7, lift_factor: 1.0, forward_speed_mps: 25.0 };
    let o = run(
        &g,
        &l,
        &SolverOptions {
            record_history: true,
            method: crate::solver::Method::Dopri5 { rtol: 1e-10 },
            max_step_s: 2e-5,
            ..SolverOptions::default()
        },
    );
    let t_su = o.time_spin_up_s.unwrap_or(f64::NAN);
    let impulse: f64 = o
        .history
        .windows(2)
        .filter(|w| w[1].t_s <= t_su)
        .map(|w| 0.5 * (w[0].drag_force_n + w[1].drag_force_n) * (w[1].t_s - w[0].t_s))
        .sum();
    let r = g.tire.rolling_radius_m;
    let expected = g.tire.wheel_inertia_kg_m2 * l.forward_speed_mps / (r * r);
    c.push(Check::value(
        "Wahi A10",
        "drag impulse until spin-up, N s",
        expected,
        "NACA Rep. 1154 spin-up drag, Wahi eqs. (12)-(17)",
        impulse,
        Tolerance::Relative(1e-4),
    ));
    let after = o.history.iter().filter(|h| h.t_s > t_su + 1e-9).all(|h| h.drag_force_n == 0.0);
    c.push(Check::finding("Wahi A10", "no drag after spin-up", "NACA Rep. 1154 spin-up drag", after && t_su > 0.0));
}
