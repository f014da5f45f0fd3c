//! NASA TN D-8080 (ACOLAG): the passive vertical drop P-DROP
//! on `acolag.toml`, and the parts of its model the drop leaves out (the first
//! wing-bending mode, fit and binding friction, and the gear's fore-aft compliance for spin-up and
//! spring-back) on `tnd8080-elastic.toml`: the energy balance with them, and two exact solutions,
//! the fore-aft free vibration after spin-up and the wing mode in a bounce's flight. The TN's
//! wing, friction and fore-aft data are lost, so those checks run on the file's
//! marked placeholders: they test the equations, not the airplane.

use super::check::{Check, Tolerance};
use super::runs::{gear, run, tight_opts};
use crate::model::params::{GearParams, LandingConditions};
use crate::solver::{HistoryRow, Outcome, SolverOptions};

const SRC: &str = "TN D-8080";

/// All TN D-8080 checks.
pub fn checks() -> Vec<Check> {
    let mut c = Vec::new();
    passive_drop(&mut c);
    energy_balance(&mut c);
    fore_aft_free_vibration(&mut c);
    wing_mode_in_flight(&mut c);
    c
}

/// The shipped file's landing.
fn landing_of(name: &str) -> LandingConditions {
    let file = crate::shipped::gear(name, &[]).expect("shipped gear");
    file.landing.conditions_or(LandingConditions::default())
}

fn history_opts() -> SolverOptions {
    SolverOptions { record_history: true, ..tight_opts() }
}

/// First time `value` rises through `level`, linear between history rows.
fn first_rise(h: &[HistoryRow], value: impl Fn(&HistoryRow) -> f64, level: f64) -> f64 {
    h.windows(2).find(|w| value(&w[0]) < level && value(&w[1]) >= level).map_or(f64::NAN, |w| {
        let (a, b) = (value(&w[0]), value(&w[1]));
        w[0].t_s + (level - a) / (b - a) * (w[1].t_s - w[0].t_s)
    })
}

/// V1, P-DROP: 2.7 m/s, lift 10.73 kN, rigid airframe, vertical strut, no drag (TN pp. 23-27).
/// - The wing force first exceeds the limit band's upper bound, 21.80 kN (4900 lbf), at about
///   0.047 s (TN p. 27: control starts there; the passive and active gears are the same up
///   to then). The TN's C_d, n, p_at and lift (10.73 or ref. 7's 11.31 kN) are uncertain; varied
///   over C_d 0.85-0.95, p_at 0 or 1 atm and either lift, the crossing moves by at most 1.1 ms,
///   so 5 ms covers them and the "approximately" of the print.
/// - Rebound of the upper mass (its velocity reversal) at about 0.16 s in experiment and
///   simulation (TN p. 25). The same variations move it by 4 ms; it is 0.019 s early
///   here. The reversal is a flat extremum: the upper mass stays within 3 mm of its lowest point
///   from 0.124 to 0.161 s, 1 % of the 0.8-ft axis the time was read from; the tolerance is
///   0.025 s.
/// - Peak wing force: the active gear held it at the 21.46 kN limit and "74 %" of the passive
///   value (TN pp. 27-28), so the passive peak is 21.46 / 0.74 = 29.0 kN; +-10 % (which also
///   spans the 74-75 % and the 21.13-21.80 kN band).
/// - With lift near the weight the strut force is the only varying force on the upper mass, so
///   the wing force (interface sum) follows the strut force (TN p. 26).
fn passive_drop(c: &mut Vec<Check>) {
    let case = "TN D-8080 V1 P-DROP";
    let g = gear("acolag", &[]);
    let l = landing_of("acolag");
    let o = run(&g, &l, &history_opts());
    let t_limit = first_rise(&o.history, |r| r.wing_force_n, 4900.0 * crate::units::LBF);
    c.push(Check::value(
        case,
        "time the wing force reaches 21.80 kN, s",
        0.047,
        &format!("{SRC} p. 27"),
        t_limit,
        Tolerance::Absolute(0.005),
    ));
    let t_rebound = first_rise(&o.history, |r| -r.v1_mps, 0.0);
    c.push(Check::value(
        case,
        "upper-mass rebound (velocity reversal), s",
        0.16,
        &format!("{SRC} p. 25"),
        t_rebound,
        Tolerance::Absolute(0.025),
    ));
    c.push(Check::value(
        case,
        "peak wing force = 21.46 kN / 0.74, N",
        21.46e3 / 0.74,
        &format!("{SRC} pp. 27-28: active 74 % of passive"),
        o.peaks.peak_wing_force_n,
        Tolerance::Relative(0.10),
    ));
    c.push(Check::finding(
        case,
        "peak wing force within 1 % of peak strut force (rigid drop)",
        &format!("{SRC} p. 26"),
        (o.peaks.peak_wing_force_n - o.peaks.peak_strut_force_n).abs() <= 0.01 * o.peaks.peak_strut_force_n,
    ));
}

/// The energy balance with the wing mode and the fore-aft compliance (the NACA Report 1154 balance, extended by
/// their kinetic and spring energies and damper losses, and the drag load's work on the axle's
/// fore-aft motion): closed to the integration tolerance, on the ground and through a bounce.
fn energy_balance(c: &mut Vec<Check>) {
    let g = gear("tnd8080-elastic", &[]);
    let base = landing_of("tnd8080-elastic");
    for (what, lift_factor) in [("landing, lift = weight", 1.0), ("bounce, lift 0.8 W", 0.8)] {
        let o = run(&g, &LandingConditions { lift_factor, ..base }, &tight_opts());
        c.push(Check::value(
            "TN D-8080 energy",
            &format!("relative energy residual, wing + fore-aft ({what})"),
            0.0,
            "energy conservation, with the wing mode of TN D-8080",
            o.energy_error,
            Tolerance::Absolute(1e-8),
        ));
    }
}

/// Free vibration of a damped oscillator of natural frequency `wn` and damping ratio `zeta`
/// from `x0`, `v0` after time `t`.
fn free_vibration(wn: f64, zeta: f64, x0: f64, v0: f64, t: f64) -> f64 {
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    (-zeta * wn * t).exp() * (x0 * (wd * t).cos() + (v0 + zeta * wn * x0) / wd * (wd * t).sin())
}

/// Largest |x - x_exact| over the rows `rows`, relative to the largest |x|: the motion of a mass
/// `m` on a spring `k` and damper `cd` from the first row, `x` and its spring-and-damper force
/// read from each row.
fn oscillator_error(
    rows: &[HistoryRow],
    x: impl Fn(&HistoryRow) -> f64,
    force: impl Fn(&HistoryRow) -> f64,
    m: f64,
    k: f64,
    cd: f64,
) -> f64 {
    let Some(first) = rows.first() else { return f64::NAN };
    let (wn, zeta) = ((k / m).sqrt(), cd / (2.0 * (k * m).sqrt()));
    let (x0, v0) = (x(first), (force(first) - k * x(first)) / cd);
    let amplitude = rows.iter().map(|r| x(r).abs()).fold(0.0, f64::max);
    let worst =
        rows.iter().map(|r| (x(r) - free_vibration(wn, zeta, x0, v0, r.t_s - first.t_s)).abs()).fold(0.0, f64::max);
    worst / amplitude
}

/// After spin-up, with the tire on the ground, the wheel rolls with the axle, so the fore-aft
/// motion is (m2 + I/r^2) x'' + c x' + k x = 0 whatever the vertical motion does: the gear
/// springs back as a free damped oscillator from its deflection at spin-up (the vertical motion
/// is not frozen: it does not enter). Checked over the rows from spin-up to lift-off.
fn fore_aft_free_vibration(c: &mut Vec<Check>) {
    let g = gear("tnd8080-elastic", &[]);
    let o = run(&g, &landing_of("tnd8080-elastic"), &history_opts());
    let fa = g.fore_aft.expect("fore-aft compliance");
    let t_spin = o.time_spin_up_s.unwrap_or(f64::NAN);
    let rows: Vec<HistoryRow> =
        o.history.iter().copied().skip_while(|r| r.t_s < t_spin).take_while(|r| r.z2_m > 0.0).collect();
    let j = g.tire.wheel_inertia_kg_m2 / g.tire.rolling_radius_m.powi(2);
    let err = oscillator_error(
        &rows,
        |r| r.fore_aft_deflection_m,
        |r| r.fore_aft_force_n,
        g.mass.lower_kg + j,
        fa.stiffness_n_per_m,
        fa.damping_n_s_per_m,
    );
    c.push(Check::value(
        "TN D-8080 spring-back",
        &format!("fore-aft free vibration after spin-up ({} rows), rel. error", rows.len()),
        0.0,
        "exact: (m2 + I/r^2) x'' + c x' + k x = 0 after spin-up",
        err,
        Tolerance::Absolute(1e-6),
    ));
    c.push(Check::finding(
        "TN D-8080 spring-back",
        "the gear springs forward after spin-up (spring-back load > 0)",
        "TN D-8080 spin-up and spring-back",
        o.peaks.peak_spring_back_force_n > 0.0 && spring_back_rows(&o, t_spin),
    ));
}

/// Whether the forward load appears only after spin-up (the drag loads the gear aft before it).
fn spring_back_rows(o: &Outcome, t_spin: f64) -> bool {
    o.history.iter().filter(|r| r.t_s < t_spin).all(|r| r.fore_aft_force_n >= 0.0)
}

/// In a bounce's flight, with the strut locked at top-out, the wing mass and the gear move as one
/// body and lift is in proportion to weight, so the bending deflection is a free damped
/// oscillator of the reduced mass m_f (m_w + m2) / (m_f + m_w + m2) (the rigid-gear wing mode).
fn wing_mode_in_flight(c: &mut Vec<Check>) {
    let g: GearParams = gear("tnd8080-elastic", &[]);
    let l = LandingConditions { lift_factor: 0.8, ..landing_of("tnd8080-elastic") };
    let o = run(&g, &l, &history_opts());
    let w = g.wing.expect("wing mode");
    let m_f = g.mass.upper_kg - w.mass_kg;
    let m_b = w.mass_kg + g.mass.lower_kg;
    let rows: Vec<HistoryRow> = o
        .history
        .iter()
        .copied()
        .skip_while(|r| !(r.z2_m < 0.0 && r.locked == 1.0))
        .take_while(|r| r.z2_m < 0.0 && r.locked == 1.0)
        .collect();
    let err = oscillator_error(
        &rows,
        |r| r.wing_deflection_m,
        |r| r.wing_force_n,
        m_f * m_b / (m_f + m_b),
        w.stiffness_n_per_m,
        w.damping_n_s_per_m,
    );
    // The flight must hold several periods of the mode for the check to mean something.
    let periods = rows.last().zip(rows.first()).map_or(0.0, |(b, a)| b.t_s - a.t_s)
        * (w.stiffness_n_per_m * (m_f + m_b) / (m_f * m_b)).sqrt()
        / (2.0 * std::f64::consts::PI);
    c.push(Check::value(
        "TN D-8080 wing mode",
        &format!("wing bending in flight ({periods:.1} periods), rel. error"),
        0.0,
        "exact: mu Z'' + C_B Z' + K_B Z = 0, lift in proportion to weight",
        if periods >= 2.0 { err } else { f64::NAN },
        Tolerance::Absolute(1e-6),
    ));
}
