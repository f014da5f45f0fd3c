//! NASA TN D-8080 (ACOLAG): the landing impacts P-LAND and A-LAND of the whole airplane
//! (`airplanes/tnd8080-acolag.toml`: the TN airplane on its active mains, and its passive twin
//! with the control off), on the airframe's path, and A-LAND-SIN, the same pair on the shipped
//! campaign's sinusoidal runway.
//!
//! The TN's Fig. 6 (geometry, inertias, nose gear, aerodynamics) is lost, so the airframe is a
//! PLACEHOLDER and the digest (§7 V4, V5) asks only for trends and ratios: those are held here,
//! with V5's tolerances (flows and volumes +-20 %, ratios +-5 pp). What the placeholder airframe
//! does not reproduce (the A-LAND timeline after the bleed, its stroke ratio, the spin-up and the
//! nose gear's contact) is in docs/validation.md with its reason, not here.

use super::check::{Check, Tolerance};
use super::in_scratch;
use crate::airframe::{self, AirframeOptions, AirframeOutcome, Airplane, GearControl};
use crate::campaign::AirplaneCampaign;
use crate::shipped;
use crate::solver::landing::LPM_PER_M3_S;

const SRC: &str = "TN D-8080";
const A_LAND: &str = "TN D-8080 V5 A-LAND";
const P_LAND: &str = "TN D-8080 V4 P-LAND";
const A_LAND_SIN: &str = "TN D-8080 V6 A-LAND-SIN";
/// The nose gear's contact in the TN's A-LAND and P-LAND, after which it compares nothing, s.
const END_S: f64 = 0.18;

/// All checks of the landing impacts.
pub fn checks() -> Vec<Check> {
    let mut c = Vec::new();
    let (active, passive) = match landings() {
        Ok(pair) => pair,
        Err(problem) => {
            c.push(Check::finding(
                A_LAND,
                &format!("the shipped airplane loads and lands ({problem})"),
                "campaigns/airplanes/tnd8080-acolag.toml",
                false,
            ));
            return c;
        }
    };
    for (case, o) in [(A_LAND, &active), (P_LAND, &passive)] {
        c.push(Check::value(
            case,
            "relative energy residual of the airplane's landing",
            0.0,
            "energy conservation (mechanical)",
            o.energy_error,
            Tolerance::Absolute(1e-6),
        ));
    }
    active_landing(&mut c, &active, &passive);
    passive_landing(&mut c, &passive);
    match uneven_landings() {
        Ok((active, passive)) => uneven_landing(&mut c, &active, &passive),
        Err(problem) => c.push(Check::finding(
            A_LAND_SIN,
            &format!("the shipped campaign loads and lands ({problem})"),
            "campaigns/airplane-tnd8080-acolag-land-sin-pair.toml",
            false,
        )),
    }
    c
}

/// The shipped airplane (from a scratch copy of the embedded files) landed as its `[landing]`
/// says to 0.18 s with its history, the control on and off: (active, passive).
fn landings() -> Result<(AirframeOutcome, AirframeOutcome), String> {
    let active = in_scratch("airplane", |dir| -> Result<Airplane, String> {
        let path = shipped::write_airplane(dir, shipped::TND8080_ACOLAG).map_err(|e| e.to_string())?;
        airframe::load_airplane(&path).map_err(|e| e.to_string())
    })?;
    let mut passive = active.clone();
    for m in &mut passive.mounts {
        m.gear.strut.active_control = None;
    }
    let opts = AirframeOptions { rtol: 1e-9, max_time_s: END_S, record_history: true, ..AirframeOptions::default() };
    Ok((airframe::land(&active, &opts)?, airframe::land(&passive, &opts)?))
}

/// The left main's control record (the landing is symmetric).
fn control(o: &AirframeOutcome) -> GearControl {
    o.gears.iter().find(|g| g.name == "left_main").and_then(|g| g.control).expect("an active left main")
}

/// The left main's value of `get` at the end of the history.
fn final_value(o: &AirframeOutcome, get: impl Fn(&crate::airframe::GearSample) -> f64) -> f64 {
    let i = o.gears.iter().position(|g| g.name == "left_main").expect("a left main");
    o.history.last().map_or(f64::NAN, |s| get(&s.gears[i]))
}

/// A-LAND against the passive twin (TN pp. 29-30, Figs. 11 and 12; digest §5.4, §7 V5).
/// - The bleed's peak, about -360 L/min (-95 gal/min), read from Fig. 12: +-20 % (V2's and
///   V5's flows; the valve and its gains are placeholders calibrated on A-DROP, not on this).
/// - The net volume the control took out by the nose gear's contact, 0.130 L (0.0046 ft^3,
///   printed): +-20 % (V5's volumes).
/// - The wing force limited to 80 % of the passive gear's (the conclusions): +-5 pp (V5's
///   ratios). On this rigid airframe with lift = weight the wing force is the strut's (the
///   P-DROP check of `tnd8080`), so the ratio is of the peak strut forces.
/// - The peak ground force lower with the control (TN p. 29) and the phases in the TN's order
///   before the nose gear's contact: findings.
fn active_landing(c: &mut Vec<Check>, active: &AirframeOutcome, passive: &AirframeOutcome) {
    let r = control(active);
    c.push(Check::value(
        A_LAND,
        "peak bleed flow, L/min",
        -360.0,
        &format!("{SRC} Fig. 12: about -360 L/min (-95 gal/min)"),
        r.peak_bleed_flow_m3_s * LPM_PER_M3_S,
        Tolerance::Relative(0.20),
    ));
    c.push(Check::value(
        A_LAND,
        "net control volume at 0.18 s, L",
        -0.130,
        &format!("{SRC} p. 30: 0.130 L (0.0046 ft^3) removed"),
        final_value(active, |g| g.control.map_or(f64::NAN, |c| c.volume_l)),
        Tolerance::Relative(0.20),
    ));
    let main = |o: &AirframeOutcome| o.gears.iter().find(|g| g.name == "left_main").cloned().expect("a left main");
    let (a, p) = (main(active), main(passive));
    c.push(Check::value(
        A_LAND,
        "peak wing (strut) force to 0.18 s, active / passive",
        0.80,
        &format!("{SRC} p. 33: limited to 80 % of the modified passive gear"),
        a.peak_strut_n / p.peak_strut_n,
        Tolerance::Absolute(0.05),
    ));
    c.push(Check::finding(
        A_LAND,
        "peak vertical ground force lower with the control",
        &format!("{SRC} p. 29"),
        a.peak_vertical_n < p.peak_vertical_n,
    ));
    let phases = [r.time_start_s, r.time_high_pressure_s, r.time_ramp_s];
    let in_order = phases.windows(2).all(|w| matches!((w[0], w[1]), (Some(x), Some(y)) if x < y));
    c.push(Check::finding(
        A_LAND,
        "passive, bleed, injection, ramp, in that order before 0.18 s",
        &format!("{SRC} Fig. 12"),
        in_order && r.time_ramp_s.is_some_and(|t| t < END_S),
    ));
}

/// P-LAND (TN pp. 26-27, Fig. 8; digest §7 V4, qualitative): the X_b c.g. acceleration is
/// negative while the wheel skids (the spin-up drag) and positive once it rolls free, where the
/// small free-rolling friction leaves the X_b component of the vertical ground force.
fn passive_landing(c: &mut Vec<Check>, passive: &AirframeOutcome) {
    let main = passive.gears.iter().find(|g| g.name == "left_main").expect("a left main");
    let Some(spin_up) = main.time_spin_up_s else {
        c.push(Check::finding(P_LAND, "the mains spin up before 0.18 s", &format!("{SRC} p. 26"), false));
        return;
    };
    let xb = |from: f64, to: f64| -> Vec<f64> {
        passive.history.iter().filter(|s| s.t_s > from && s.t_s < to).map(|s| s.cg_accel_body_g[0]).collect()
    };
    let (skid, rolling) = (xb(0.5 * spin_up, spin_up), xb(spin_up, END_S));
    c.push(Check::finding(
        P_LAND,
        "X_b acceleration negative in the skid, positive after spin-up",
        &format!("{SRC} p. 26, Fig. 8(d)"),
        !skid.is_empty() && !rolling.is_empty() && skid.iter().all(|&a| a < 0.0) && rolling.iter().all(|&a| a > 0.0),
    ));
}

/// The shipped A-LAND-SIN pair (from scratch copies of the embedded files) landed as `touchdown
/// run` lands its two cases, to 1e-9 with the history: (active, passive).
fn uneven_landings() -> Result<(AirframeOutcome, AirframeOutcome), String> {
    let c = in_scratch("airplane-sin", |dir| -> Result<AirplaneCampaign, String> {
        shipped::write_airplane(dir, shipped::TND8080_ACOLAG).map_err(|e| e.to_string())?;
        let (path, text) = shipped::ACOLAG_LAND_SIN_PAIR;
        std::fs::write(dir.join(path), text).map_err(|e| e.to_string())?;
        AirplaneCampaign::load(&dir.join(path), None, None).map_err(|e| e.to_string())
    })?;
    let opts = AirframeOptions { rtol: 1e-9, record_history: true, ..c.options };
    let land = |case: u64| -> Result<AirframeOutcome, String> {
        let mut values = vec![0.0; c.value_columns().len()];
        c.draw(case, &mut values);
        airframe::land(&c.case_airplane(case, &values), &opts)
    };
    let (passive, active) = (land(0)?, land(1)?);
    Ok((active, passive))
}

/// A-LAND-SIN against its passive twin (TN pp. 30-31, Fig. 13; digest §5.4, §7 V6,
/// qualitative). The runway's half amplitude is calibrated on the first check, the control's
/// start within the surface's first quarter cycle; the rest are predictions:
/// - the high-pressure mode follows (the next half cycle, in phase with the wing motion, takes
///   the force below the band) before the ramp;
/// - its injection peak, +432 L/min (+114 gal/min) printed: +-20 % (V5's flows);
/// - with it the ground force rises above the passive gear's (the TN's "the active ground force
///   exceeds the passive"): the mean vertical force over the high-pressure phase, transfer to
///   ramp, as its impulse over the phase's length;
/// - the active mains' tires leave the runway first (the TN's "tire bounce").
fn uneven_landing(c: &mut Vec<Check>, active: &AirframeOutcome, passive: &AirframeOutcome) {
    for o in [active, passive] {
        c.push(Check::value(
            A_LAND_SIN,
            "relative energy residual of the airplane's landing",
            0.0,
            "energy conservation (mechanical)",
            o.energy_error,
            Tolerance::Absolute(1e-6),
        ));
    }
    let r = control(active);
    // 10 Hz (the campaign's runway): a quarter cycle is 25 ms.
    c.push(Check::value(
        A_LAND_SIN,
        "control start within the runway's first quarter cycle, s (CALIBRATED: the amplitude)",
        0.0125,
        &format!("{SRC} p. 30: low-pressure mode started within the first quarter cycle"),
        r.time_start_s.unwrap_or(f64::NAN),
        Tolerance::Absolute(0.0125),
    ));
    let (start, high, ramp) = (r.time_start_s, r.time_high_pressure_s, r.time_ramp_s);
    let ordered = matches!((start, high, ramp), (Some(s), Some(h), Some(p)) if s < h && h < p);
    c.push(Check::finding(
        A_LAND_SIN,
        "the high-pressure mode after the bleed and before the impact-to-roll-out ramp",
        &format!("{SRC} p. 30"),
        ordered,
    ));
    c.push(Check::value(
        A_LAND_SIN,
        "peak injection flow, L/min",
        432.0,
        &format!("{SRC} p. 31: +432 L/min (+114 gal/min) high pressure"),
        r.peak_injection_flow_m3_s * LPM_PER_M3_S,
        Tolerance::Relative(0.20),
    ));
    let (from, to) = (high.unwrap_or(f64::NAN), ramp.unwrap_or(f64::NAN));
    let (a, p) = (mean_vertical_n(active, from, to), mean_vertical_n(passive, from, to));
    c.push(Check::finding(
        A_LAND_SIN,
        &format!(
            "mean vertical ground force over the high-pressure phase above the passive's ({a:.0} against {p:.0} N)"
        ),
        &format!("{SRC} p. 31: after activation the active ground force exceeds the passive"),
        a > p,
    ));
    let leaves =
        |o: &AirframeOutcome| o.contacts.iter().find(|k| k.gear == "left_main" && !k.touchdown).map(|k| k.time_s);
    let (la, lp) = (leaves(active), leaves(passive));
    let shown = |t: Option<f64>| t.map_or("never".into(), |t| format!("{t:.3} s"));
    c.push(Check::finding(
        A_LAND_SIN,
        &format!("the active main's tire leaves the runway first ({} against {})", shown(la), shown(lp)),
        &format!("{SRC} p. 31: the tire bounce"),
        matches!((la, lp), (Some(a), Some(p)) if a < p) || (la.is_some() && lp.is_none()),
    ));
}

/// The left main's vertical ground force averaged over `[from, to]` of the history (trapezoids
/// between its samples), N.
fn mean_vertical_n(o: &AirframeOutcome, from: f64, to: f64) -> f64 {
    let i = o.gears.iter().position(|g| g.name == "left_main").expect("a left main");
    let s: Vec<(f64, f64)> =
        o.history.iter().filter(|s| s.t_s >= from && s.t_s <= to).map(|s| (s.t_s, s.gears[i].vertical_n)).collect();
    let area: f64 = s.windows(2).map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0)).sum();
    area / (s.last().map_or(f64::NAN, |l| l.0) - s.first().map_or(f64::NAN, |f| f.0))
}
