//! Wahi, "Oleopneumatic Shock Strut Dynamic Analysis and Its Real-Time Simulation", seed 004:
//! the exact checks of its §7A that concern the physics core (A3, A4, A5, A8, A9, A10).

use super::check::{Check, Tolerance};
use super::runs::{gear, landing_fps, linear_tire, run, tight_opts};
use crate::model::params::LandingConditions;
use crate::model::strut::air_force_n;
use crate::solver::SolverOptions;
use crate::solver::ode::{dopri5_step, error_norm, step_factor};
use crate::units::G;

const SRC: &str = "Wahi §7A";

/// All Wahi checks.
pub fn checks() -> Vec<Check> {
    let mut c = Vec::new();
    polytropic_ode(&mut c);
    locked_and_vertical(&mut c);
    equations_of_motion(&mut c);
    conservative_energy(&mut c);
    spin_up(&mut c);
    c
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
        a.peak_upper_accel_g,
        &format!("{SRC} eqs. (9)-(10): F_Na = 0"),
        b.peak_upper_accel_g,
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
        "NACA 1154 §1.8, Wahi eqs. (12)-(17)",
        impulse,
        Tolerance::Relative(1e-4),
    ));
    let after = o.history.iter().filter(|h| h.t_s > t_su + 1e-9).all(|h| h.drag_force_n == 0.0);
    c.push(Check::finding("Wahi A10", "no drag after spin-up", "NACA 1154 §1.8", after && t_su > 0.0));
}
