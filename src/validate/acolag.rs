//! NASA TN D-8080 (ACOLAG): the series-hydraulic active control on the single gear, in the
//! vertical drop A-DROP (`acolag-active.toml`) against its passive twin P-DROP (the same file with
//! `strut.active_control.enabled = 0`, which must be `acolag.toml` bit for bit).
//!
//! Exact checks hold the control's equations: the air law with the control volume (C1), the
//! strut's own energy balance with the control's work p Q, and the landing's mechanical balance.
//! The TN's A-DROP figures (digest §5.4, §7 V2) are compared with the tolerances of V2. The
//! control's gains, pressures and ramp are placeholders (see the gear file); docs/validation.md
//! says which of these checks the placeholders were calibrated on and which are predictions.
//! V8, the fatigue arithmetic of §5.3, and the A-DROP ratios and life ratio of the shipped pair
//! are computed by the code that writes `fatigue.json`.

use super::check::{Check, Tolerance};
use super::runs::{gear, run, tight_opts};
use crate::campaign::{Campaign, Overrides};
use crate::engine::{CpuEngine, Engine};
use crate::fatigue::WingFatigue;
use crate::model::active_control;
use crate::model::params::{GearParams, LandingConditions};
use crate::output::fatigue::{Fatigue, FatigueGroup, Landing, STROKE, WING_FORCE};
use crate::run::sample_batch;
use crate::shipped;
use crate::solver::{HistoryRow, Outcome, SolverOptions};
use crate::units::LBF;

const SRC: &str = "TN D-8080";
const CASE: &str = "TN D-8080 V2 A-DROP";
/// The end of the TN's A-DROP data (Fig. 9), s: the ratios are taken up to it.
const END_S: f64 = 0.18;

/// All checks of the active control.
pub fn checks() -> Vec<Check> {
    let mut c = Vec::new();
    let g_active = gear("acolag-active", &[]);
    let g_off = gear("acolag-active", &[("strut.active_control.enabled", "0")]);
    let l = landing_of("acolag-active");
    // The TN's plots end at 0.18 s, where its roll-out control starts: so do the runs (beyond it
    // the hub, thrown up by the tire as the limit falls, strokes this strut to its stop).
    let opts = SolverOptions { record_history: true, max_time_s: END_S, ..tight_opts() };
    let active = run(&g_active, &l, &opts);
    let passive = run(&g_off, &l, &opts);
    limit_force(&mut c, &g_active, &l);
    exact(&mut c, &g_active, &g_off, &l, &active);
    timeline(&mut c, &active);
    ratios(&mut c, &active, &passive);
    drop_onto_a_moving_platform(&mut c, &g_active, &g_off, &l);
    match shipped_pair() {
        Ok((fatigue, estimate)) => {
            fatigue_arithmetic(&mut c, &fatigue);
            shipped_pair_ratios(&mut c, &estimate);
        }
        Err(problem) => c.push(Check::finding(
            "TN D-8080 V8 fatigue",
            &format!("the shipped drop pair loads and runs ({problem})"),
            "campaigns/acolag-drop-pair.toml",
            false,
        )),
    }
    c
}

/// The shipped drop pair (`campaigns/acolag-drop-pair.toml`) loaded as `touchdown run` loads it
/// (from a scratch copy of the embedded files), its cases run on the CPU path under its solver
/// options, and its fatigue estimate computed as `fatigue.json`'s (`Fatigue::of`): its
/// `[fatigue]` table and that estimate.
fn shipped_pair() -> Result<(WingFatigue, Fatigue), String> {
    let campaign = super::in_scratch("drop-pair", |dir| -> Result<_, String> {
        let path = shipped::write_campaign(dir, shipped::ACOLAG_DROP_PAIR, "campaigns/gears/acolag-active.toml")
            .map_err(|e| e.to_string())?;
        Campaign::load(&path, Overrides::default()).map_err(|e| e.to_string())
    })?;
    let criteria = campaign.fatigue_criteria().ok_or("the campaign has no [fatigue] table")?;
    let by = criteria.compare_by.clone().ok_or("the campaign has no [report] compare_by")?;
    let column = campaign.value_columns().iter().position(|c| c.0 == by).ok_or("compare_by is not an input")?;
    let (values, cases) = sample_batch(&campaign, 0..campaign.cases).map_err(|e| e.to_string())?;
    let outcomes = CpuEngine { opts: campaign.solver }.run_batch(&cases);
    let width = values.len() / cases.len();
    let landings = outcomes.iter().enumerate().map(|(i, o)| {
        let metric = |name: &str| o.metrics().into_iter().find(|m| m.0 == name).and_then(|m| m.1);
        Landing {
            case_id: i as u64,
            group: Some(values[i * width + column]),
            peak_wing_force_n: metric(WING_FORCE),
            max_stroke_m: metric(STROKE),
            weight: 1.0,
        }
    });
    Ok((criteria.fatigue, Fatigue::of(&criteria, "1/1", landings)))
}

/// V8 (TN p. 27, digest §5.3): the S-N law of the shipped pair's `[fatigue]` table, as
/// `fatigue.json` evaluates it. A = 2.76e46 Pa^5 is the digest's reading of 241 MPa -> 34,000
/// cycles, to its three digits (0.5 %); 154,000 is the TN's 34,000 x 4.5 rounded (1 %).
fn fatigue_arithmetic(c: &mut Vec<Check>, f: &WingFatigue) {
    const CASE: &str = "TN D-8080 V8 fatigue";
    let src = format!("{SRC} p. 27 (§5.3)");
    let life = f.life_cycles(241e6);
    c.push(Check::value(
        CASE,
        "life at 241 MPa fully reversed, cycles (N = A sigma^-5, A of the shipped [fatigue])",
        34_000.0,
        &format!("{src}: 241 MN/m^2 (35,000 psi), 34,000 cycles"),
        life,
        Tolerance::Relative(0.005),
    ));
    c.push(Check::value(
        CASE,
        "life ratio at 74 % of the wing force (N(0.74 sigma) / N(sigma))",
        4.51,
        &format!("{src}: about 4.5 times longer; (1/0.74)^5 = 4.51"),
        f.life_cycles(0.74 * 241e6) / life,
        Tolerance::Relative(0.001),
    ));
    c.push(Check::value(
        CASE,
        "life at 0.74 x 241 MPa, cycles",
        154_000.0,
        &format!("{src}: 154,000 cycles"),
        f.life_cycles(0.74 * 241e6),
        Tolerance::Relative(0.01),
    ));
}

/// The A-DROP ratios as `fatigue.json` gives them for the shipped pair, run to the TN's 0.18 s:
/// the largest wing force and stroke of the active gear over the passive's (V2's +-3 pp about
/// the TN's 74-75 % and +15-17 %), and the life ratio that follows, whose tolerance is V2's
/// wing-force band carried through the fifth power (0.71^-5 = 5.55, 0.78^-5 = 3.46: +-1.05).
fn shipped_pair_ratios(c: &mut Vec<Check>, estimate: &Fatigue) {
    const CASE: &str = "TN D-8080 V2 A-DROP pair";
    let src = format!("{SRC} pp. 27-28, 33; campaigns/acolag-drop-pair.toml");
    let active = estimate.groups.iter().find(|g| g.value == Some(1.0));
    let get = |f: fn(&FatigueGroup) -> Option<f64>| active.and_then(f).unwrap_or(f64::NAN);
    c.push(Check::value(
        CASE,
        "wing_force_ratio, active / passive (fatigue.json)",
        0.745,
        &format!("{src}: 74 % (conclusions 75 %)"),
        get(|g| g.wing_force_ratio),
        Tolerance::Absolute(0.035),
    ));
    c.push(Check::value(
        CASE,
        "stroke_ratio, largest stroke to 0.18 s, active / passive (fatigue.json)",
        1.16,
        &format!("{src}: +17 % at 0.18 s (conclusions +15 %)"),
        get(|g| g.stroke_ratio),
        Tolerance::Absolute(0.03),
    ));
    c.push(Check::value(
        CASE,
        "life_ratio, active / passive at their peak wing forces (fatigue.json)",
        4.51,
        &format!("{src}; p. 27: 34,000 vs 154,000 cycles"),
        get(|g| g.life_ratio),
        Tolerance::Absolute(1.05),
    ));
}

/// V3, A-DROP-OSC (TN p. 28, Fig. 10): the drop onto a platform moving as 0.0254 m sin(2 pi 10 Hz
/// t), upward at touchdown. The passive gear's first wing-force rise (its largest value before
/// 0.075 s, while the platform is past its crest and moving away) stays below the control's
/// 21.80 kN activation bound, and the active gear's control starts in the
/// fourth quarter of the first ground cycle (0.075-0.100 s). The active/passive ratios (64 % wing
/// force, +25 % stroke) are not checks: the placeholders, calibrated on A-DROP, bottom the active
/// strut here (docs/validation.md).
fn drop_onto_a_moving_platform(c: &mut Vec<Check>, g_active: &GearParams, g_off: &GearParams, l: &LandingConditions) {
    const CASE: &str = "TN D-8080 V3 A-DROP-OSC";
    let on_platform = |g: &GearParams| {
        let mut g = *g;
        g.ground.platform_half_amplitude_m = 0.0254;
        g.ground.platform_frequency_hz = 10.0;
        g
    };
    let opts = SolverOptions { record_history: true, max_time_s: 0.3, ..tight_opts() };
    let passive = run(&on_platform(g_off), l, &opts);
    let first_rise =
        passive.history.iter().take_while(|r| r.t_s < 0.075).map(|r| r.wing_force_n).fold(f64::NEG_INFINITY, f64::max);
    c.push(Check::finding(
        CASE,
        &format!("passive: the wing force before 0.075 s (largest {first_rise:.0} N) stays below the 21.80 kN bound"),
        &format!("{SRC} p. 28: \"below the 21.80 kN upper bound\", no activation"),
        first_rise < 21.80e3,
    ));
    let active = run(&on_platform(g_active), l, &opts);
    let start = active.control.and_then(|r| r.time_start_s).unwrap_or(f64::NAN);
    c.push(Check::value(
        CASE,
        "control start, s (the fourth quarter of the first 10 Hz cycle)",
        0.0875,
        &format!("{SRC} p. 28: 0.075-0.100 s"),
        start,
        Tolerance::Absolute(0.0125),
    ));
}

/// The shipped file's landing.
fn landing_of(name: &str) -> LandingConditions {
    let file = crate::shipped::gear(name, &[]).expect("shipped gear");
    file.landing.conditions_or(LandingConditions::default())
}

/// V0: the limit force is W1 z0'^2 / (2 s_avail) with s_avail the air-volume limit V2/A2: the
/// digest's reading of the TN's formula with the factor 1/2 its numbers need (4825 lbf printed).
fn limit_force(c: &mut Vec<Check>, g: &GearParams, l: &LandingConditions) {
    let s_avail = g.strut.air_volume_m3 / g.strut.pneumatic_area_m2;
    let f = g.mass.upper_kg * l.sink_rate_mps.powi(2) / (2.0 * s_avail);
    c.push(Check::value(
        "TN D-8080 V0",
        "limit force W1 z0'^2 / (2 V2/A2), N",
        4825.0 * LBF,
        &format!("{SRC} p. 16 (4825 lbf); digest §3.6, the 1/2"),
        f,
        Tolerance::Relative(0.01),
    ));
}

/// The exact checks: the switch, the air law, the strut's and the landing's energy balances.
fn exact(c: &mut Vec<Check>, g_active: &GearParams, g_off: &GearParams, l: &LandingConditions, active: &Outcome) {
    // acolag.toml at the active file's available stroke (0.61 ft for 0.6: the TN's s_avail).
    let acolag = run(&gear("acolag", &[("strut.max_stroke", "0.61 ft")]), l, &tight_opts());
    let off = run(g_off, l, &tight_opts());
    c.push(Check::finding(
        "TN D-8080 control off",
        "enabled = 0 gives acolag.toml's passive drop bit for bit (peaks, steps, end; max_stroke 0.61 ft)",
        "exact: the passive strut",
        off.peaks == acolag.peaks && off.steps == acolag.steps && off.end_time_s == acolag.end_time_s,
    ));
    // C1: the integrated air force against the closed form at the stroke and control volume.
    let p = &g_active.strut;
    let moved = active.history.iter().map(|r| r.control_volume_l.abs()).fold(0.0, f64::max);
    let worst = active
        .history
        .iter()
        .map(|r| {
            let q = active_control::air_pressure_ratio(p, r.stroke_m, r.control_volume_l * 1e-3);
            let closed = p.pneumatic_area_m2 * (p.air_pressure_abs_pa * q - p.atmospheric_pressure_pa);
            (r.air_force_n - closed).abs() / closed
        })
        .fold(0.0, f64::max);
    c.push(Check::value(
        "TN D-8080 C1",
        &format!("air force vs p0 [V2/(V2 - A2 s - V_c)]^n, max rel. error (|V_c| up to {moved:.3} L)"),
        0.0,
        "exact: TN D-8080 (C1), the control volume in the air law",
        if moved > 0.01 { worst } else { f64::NAN },
        Tolerance::Absolute(1e-7),
    ));
    let record = active.control.expect("an active control");
    c.push(Check::value(
        "TN D-8080 strut energy",
        "strut balance W_axial + W_source = E_air + orifice + valve and line losses, rel. residual",
        0.0,
        "exact: energy conservation in the strut with the control's work p Q",
        record.strut_energy_residual,
        Tolerance::Absolute(1e-7),
    ));
    c.push(Check::value(
        "TN D-8080 strut energy",
        "relative energy residual of the landing with the control",
        0.0,
        "energy conservation (mechanical)",
        active.energy_error,
        Tolerance::Absolute(1e-8),
    ));
}

/// The TN's timeline of A-DROP (TN pp. 27-28, Fig. 9), event times +-0.01 s (digest §7 V2).
fn timeline(c: &mut Vec<Check>, active: &Outcome) {
    let r = active.control.expect("an active control");
    let nan = f64::NAN;
    for (what, expected, computed) in [
        ("control start (wing force over 21.80 kN), s", 0.047, r.time_start_s.unwrap_or(nan)),
        ("peak bleed flow, s", 0.084, r.time_peak_bleed_flow_s),
        ("low to high pressure, s", 0.11, r.time_high_pressure_s.unwrap_or(nan)),
        ("peak injection flow, s", 0.129, r.time_peak_injection_flow_s),
        ("designed impulse: start of the limit's ramp, s", 0.143, r.time_ramp_s.unwrap_or(nan)),
    ] {
        c.push(Check::value(CASE, what, expected, &format!("{SRC} pp. 27-28"), computed, Tolerance::Absolute(0.01)));
    }
    // The injection peak's +458 L/min is not a check: at a held force the orifice fixes the
    // flow, Q = A1 (s'_t - s'), and this strut's reaches about 290 (docs/validation.md).
    c.push(Check::value(
        CASE,
        "peak bleed flow, L/min",
        -428.0,
        &format!("{SRC} p. 28: -428 L/min (-113 gal/min)"),
        r.peak_bleed_flow_m3_s * 6e4,
        Tolerance::Relative(0.20),
    ));
}

/// Value of `value` at time `t`, linear between history rows.
fn at_time(h: &[HistoryRow], value: impl Fn(&HistoryRow) -> f64, t: f64) -> f64 {
    h.windows(2).find(|w| w[0].t_s <= t && w[1].t_s >= t).map_or(f64::NAN, |w| {
        let f = (t - w[0].t_s) / (w[1].t_s - w[0].t_s);
        value(&w[0]) + f * (value(&w[1]) - value(&w[0]))
    })
}

/// The largest `value` over the history (the runs end at `END_S`).
fn peak_until(h: &[HistoryRow], value: impl Fn(&HistoryRow) -> f64) -> f64 {
    h.iter().map(value).fold(f64::NEG_INFINITY, f64::max)
}

/// The area under the wing force against the wing (upper-mass) displacement up to the lowest
/// point, J (trapezoids over the history).
fn wing_energy_j(h: &[HistoryRow]) -> f64 {
    h.windows(2)
        .take_while(|w| w[0].v1_mps > 0.0)
        .map(|w| 0.5 * (w[0].wing_force_n + w[1].wing_force_n) * (w[1].z1_m - w[0].z1_m))
        .sum()
}

/// Active against passive: the TN's ratios (+-3 pp) and the energy areas (+-3 %).
fn ratios(c: &mut Vec<Check>, active: &Outcome, passive: &Outcome) {
    let src = format!("{SRC} pp. 27-28, 33");
    c.push(Check::value(
        CASE,
        "peak wing force to 0.18 s, active / passive",
        0.745,
        &format!("{src}: 74 % (conclusions 75 %)"),
        peak_until(&active.history, |r| r.wing_force_n) / peak_until(&passive.history, |r| r.wing_force_n),
        Tolerance::Absolute(0.035),
    ));
    let stroke = |o: &Outcome| at_time(&o.history, |r| r.stroke_m, END_S);
    c.push(Check::value(
        CASE,
        "stroke at 0.18 s, active / passive",
        1.16,
        &format!("{src}: +17 % (conclusions +15 %)"),
        stroke(active) / stroke(passive),
        Tolerance::Absolute(0.03),
    ));
    c.push(Check::value(
        CASE,
        "largest wing displacement to 0.18 s, active / passive",
        1.10,
        &format!("{src}: about +10 %"),
        peak_until(&active.history, |r| r.z1_m) / peak_until(&passive.history, |r| r.z1_m),
        Tolerance::Absolute(0.03),
    ));
    c.push(Check::value(
        CASE,
        "area under wing force vs displacement to the lowest point, active / passive",
        1.0,
        &format!("{src}: the areas \"nearly the same\" (Fig. 9(a))"),
        wing_energy_j(&active.history) / wing_energy_j(&passive.history),
        Tolerance::Relative(0.03),
    ));
}
