//! Theisen (1956), with the engine: the dead zone of the tire, and the engine's
//! two-mass model in the limit W2 -> 0 against the thesis's exact solutions.

use super::check::{Check, Tolerance};
use super::runs::{damping_coefficient, gear, landing_fps, linear_tire, run, tight_opts};
use crate::analytic;
use crate::solver::SolverOptions;
use crate::units::{FT, G, LBF};

const SRC: &str = "Theisen (1956)";

/// All engine-based Theisen checks.
pub fn checks() -> Vec<Check> {
    let mut c = Vec::new();
    let k_g = 21_300.0 * LBF / FT;
    // VC9: no force over the 0.0508-ft dead zone, crossed at constant velocity when L = W_T.
    let g = gear("theisen", &[]);
    let l = landing_fps(8.86, 1.0);
    let o = run(&g, &l, &SolverOptions { record_history: true, ..tight_opts() });
    let t1 = 0.0508 * FT / l.sink_rate_mps;
    // The dead zone's end is a kink event: the solver lands on it, a rounding error to either
    // side (where the force is 0 or just positive), so one sample lies at t1 itself.
    let at_kink = o.history.iter().map(|r| r.t_s).min_by(|a, b| (a - t1).abs().total_cmp(&(b - t1).abs()));
    c.push(Check::value(
        "Theisen VC9",
        "sample at the end of the dead zone (a kink event), s",
        t1,
        &format!("{SRC} eqs. (13), (25)"),
        at_kink.unwrap_or(f64::NAN),
        Tolerance::Relative(1e-9),
    ));
    let (before, after) = (t1 * (1.0 - 1e-9), t1 * (1.0 + 1e-9));
    c.push(Check::finding(
        "Theisen VC9",
        "no ground force before the dead zone ends",
        &format!("{SRC} eq. (13)"),
        o.history.iter().take_while(|r| r.t_s < before).all(|r| r.ground_force_n == 0.0),
    ));
    c.push(Check::finding(
        "Theisen VC9",
        "ground force at the first sample after the dead zone",
        &format!("{SRC} eq. (13)"),
        o.history.iter().find(|r| r.t_s > after).is_some_and(|r| r.ground_force_n > 0.0),
    ));
    let steady = o
        .history
        .iter()
        .take_while(|r| r.t_s <= t1)
        .all(|r| (r.v1_mps - l.sink_rate_mps).abs() < 1e-12 * l.sink_rate_mps);
    c.push(Check::finding(
        "Theisen VC9",
        "constant velocity across the dead zone (L = W_T)",
        &format!("{SRC} eq. (25)"),
        steady,
    ));

    // VC6/VC7: the thesis's drop test, W2 -> 0 (0.5 lb), against the exact dimensionless
    // solution (K1 = 0) scaled back: F_V,max = (u_m/u0') z'0 sqrt(K_G W1/g).
    let g0 = gear("theisen", &[("mass.lower", "0.5 lb")]);
    let w1 = g0.mass.upper_kg * G;
    let a = damping_coefficient(&g0);
    let u0: f64 = crate::analytic::initial_velocity_parameter(a, w1, k_g, l.sink_rate_mps, G);
    let exact = analytic::theisen::solve(u0, 0.0, &[], &analytic::theisen::TheisenOptions::default());
    let f_max = exact.u_m / u0 * l.sink_rate_mps * (k_g * w1 / G).sqrt();
    let o0 = run(&g0, &landing_fps(8.86, 1.0), &tight_opts());
    c.push(Check::value(
        "Theisen VC6/VC7",
        &format!("peak ground force, W2 -> 0, u0' = {u0:.3}, N"),
        f_max,
        &format!("{SRC} eqs. (22)-(30)"),
        o0.peaks.peak_ground_force_n,
        Tolerance::Relative(5e-3),
    ));

    // VC1 with the engine: K1 = 1/9 (lift L = W1 (1 + K_G/(9 A g))), tire through the origin, so
    // compression ends exactly at theta = pi: t = pi sqrt(W1/(g K_G)), with the stroke
    // u1(pi) W1/(A g), u1(pi) = 2 pi sqrt(u0'/2)(1/K - 1/lambda).
    let mut g9 = g0;
    g9.tire.law = linear_tire(21_300.0, 0.0);
    let lift = w1 * (1.0 + k_g / (9.0 * a * G));
    let k_l = lift / ((g9.mass.upper_kg + g9.mass.lower_kg) * G);
    let o9 = run(&g9, &landing_fps(8.86, k_l), &tight_opts());
    let tau = (w1 / (G * k_g)).sqrt();
    let kk = analytic::elliptic::ellip_k(0.5);
    let lambda = 3.0 * (2.0 * u0).sqrt();
    let u1_end = 2.0 * std::f64::consts::PI * (u0 / 2.0).sqrt() * (1.0 / kk - 1.0 / lambda);
    c.push(Check::value(
        "Theisen VC1 engine",
        "end of compression (max stroke) time, s",
        std::f64::consts::PI * tau,
        &format!("{SRC} eq. (40), H = 1: theta_end = pi"),
        o9.peaks.time_max_stroke_s,
        Tolerance::Relative(5e-3),
    ));
    c.push(Check::value(
        "Theisen VC1 engine",
        "max stroke at the end of compression, m",
        u1_end * w1 / (a * G),
        &format!("{SRC} eqs. (43)-(51), K1 = 1/9"),
        o9.peaks.max_stroke_m,
        Tolerance::Relative(5e-3),
    ));
    c
}
