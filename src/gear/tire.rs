//! The `[tire]` table: power-law regimes, straight-line segments or a force-deflection table,
//! read into `TireParams`.
//!
//! A power-law regime `F = m (z/d)^r` (NACA Rep. 1154 form, d = tire diameter) becomes the
//! `TireSegment { k: m / d^r, z0_m: 0, r }`; a line `F = slope z + intercept` becomes
//! `{ k: slope, z0_m: -intercept/slope, r: 1 }`. Segment i takes over from segment i-1 where the
//! two meet; those deflections (`breaks_m`) are found here by bisection.

use super::error::GearError;
use super::reader::{Bound, Section, sig4};
use super::scalars;
use crate::model::params::{MAX_TIRE_SEGMENTS, MAX_TIRE_TABLE, TireHysteresis, TireLaw, TireParams, TireSegment};

/// Breaks are searched up to this many tire diameters.
const SEARCH_DIAMETERS: f64 = 10.0;

/// Reads `[tire]`.
pub(crate) fn read_tire(sec: &Section) -> Result<TireParams, GearError> {
    let model = sec.require_choice("model", &["power_law", "linear", "table"])?;
    let diameter_m = sec.check(&sec.require_quantity("diameter")?, Bound::Positive)?;
    let rolling_radius_m = match sec.quantity("rolling_radius")? {
        None => diameter_m / 2.0,
        Some(val) => {
            let r = sec.check(&val, Bound::Positive)?;
            if r > diameter_m / 2.0 {
                let problem = format!(
                    "must not exceed half the tire diameter ({} m), got {} ({} m)",
                    sig4(diameter_m / 2.0),
                    val.shown,
                    sig4(r)
                );
                return Err(sec.bad(&val.key, problem));
            }
            r
        }
    };
    let law = match model.as_str() {
        "table" => read_table(sec)?,
        m => read_segments(sec, m == "power_law", diameter_m)?,
    };
    // The plain keys, read from their declaration.
    let mut tire = TireParams { law, diameter_m, rolling_radius_m, ..TireParams::default() };
    scalars::read_tire(sec, &mut tire)?;
    Ok(tire)
}

/// `key` is present but belongs to another tire model.
fn forbid(sec: &Section, name: &str, why: &str) -> Result<(), GearError> {
    if sec.has(name) { Err(sec.bad(sec.key(name), why)) } else { Ok(()) }
}

fn read_table(sec: &Section) -> Result<TireLaw, GearError> {
    let why = "is for model = \"power_law\" or \"linear\"; a \"table\" tire takes deflection and force arrays";
    forbid(sec, "loading", why)?;
    forbid(sec, "hysteresis", "a \"table\" tire is elastic: remove [tire.hysteresis] or use a segment model")?;
    let z = sec.require_quantities("deflection")?;
    let f = sec.require_quantities("force")?;
    if z.len() != f.len() {
        let problem = format!("has {} points but deflection has {}: give one force per deflection", f.len(), z.len());
        return Err(sec.bad(sec.key("force"), problem));
    }
    if !(2..=MAX_TIRE_TABLE).contains(&z.len()) {
        let problem = format!("needs 2 to {MAX_TIRE_TABLE} points, got {}", z.len());
        return Err(sec.bad(sec.key("deflection"), problem));
    }
    if z[0].v != 0.0 || f[0].v != 0.0 {
        let problem = format!("the first point must be (0, 0), got ({}, {})", z[0].shown, f[0].shown);
        return Err(sec.bad(sec.key("deflection"), problem));
    }
    let (mut deflection_m, mut force_n) = ([0.0; MAX_TIRE_TABLE], [0.0; MAX_TIRE_TABLE]);
    for i in 0..z.len() {
        if i > 0 && z[i].v <= z[i - 1].v {
            let problem = format!("must be strictly increasing, got {} after {}", z[i].shown, z[i - 1].shown);
            return Err(sec.bad(&z[i].key, problem));
        }
        if i > 0 && f[i].v < f[i - 1].v {
            let problem = format!("must not decrease, got {} after {}", f[i].shown, f[i - 1].shown);
            return Err(sec.bad(&f[i].key, problem));
        }
        deflection_m[i] = z[i].v;
        force_n[i] = f[i].v;
    }
    Ok(TireLaw::Table { len: z.len(), deflection_m, force_n })
}

fn read_segments(sec: &Section, power: bool, diameter_m: f64) -> Result<TireLaw, GearError> {
    let why = "is for model = \"table\"; a segment tire takes loading = [...]";
    forbid(sec, "deflection", why)?;
    forbid(sec, "force", why)?;
    let example = if power {
        "loading = [{ coefficient = \"78.6e3 lb\", exponent = 1.34 }]"
    } else {
        "loading = [{ slope = \"21.3e3 lbf/ft\", intercept = \"-1080 lbf\" }]"
    };
    let items = sec.tables("loading")?.ok_or_else(|| sec.missing("loading", example))?;
    if !(1..=MAX_TIRE_SEGMENTS).contains(&items.len()) {
        let problem = format!("needs 1 to {MAX_TIRE_SEGMENTS} segments, got {}", items.len());
        return Err(sec.bad(sec.key("loading"), problem));
    }
    let mut loading = [TireSegment::default(); MAX_TIRE_SEGMENTS];
    for (i, item) in items.iter().enumerate() {
        loading[i] = read_segment(item, power, diameter_m)?;
    }
    if loading[0].z0_m < 0.0 {
        let problem = "the first segment must give no force at zero deflection: its intercept must be <= 0";
        return Err(sec.bad(items[0].key("intercept"), problem));
    }
    let mut breaks_m = [0.0; MAX_TIRE_SEGMENTS];
    for i in 1..items.len() {
        let z = intersection(&loading[i - 1], &loading[i], SEARCH_DIAMETERS * diameter_m).ok_or_else(|| {
            let problem = format!(
                "never meets segment {} below {} tire diameters: each segment must cross the one before, \
                 where it takes over",
                i - 1,
                SEARCH_DIAMETERS
            );
            sec.bad(items[i].prefix.clone(), problem)
        })?;
        if z <= breaks_m[i - 1] {
            let problem = format!(
                "meets segment {} at a deflection of {} m, not after segment {} starts ({} m): order the \
                 segments by deflection",
                i - 1,
                sig4(z),
                i - 1,
                sig4(breaks_m[i - 1])
            );
            return Err(sec.bad(items[i].prefix.clone(), problem));
        }
        breaks_m[i] = z;
    }
    let hysteresis = match sec.table("hysteresis")? {
        None => None,
        Some(h) => Some(read_hysteresis(&h, power, diameter_m)?),
    };
    Ok(TireLaw::Segments { len: items.len(), loading, breaks_m, hysteresis })
}

fn read_hysteresis(sec: &Section, power: bool, diameter_m: f64) -> Result<TireHysteresis, GearError> {
    let first_unloading_exponent = sec.require_number("first_unloading_exponent", Bound::Positive)?;
    let items = sec.tables("unloading")?.unwrap_or_default();
    if items.len() > MAX_TIRE_SEGMENTS {
        let problem = format!("has at most {MAX_TIRE_SEGMENTS} segments, got {}", items.len());
        return Err(sec.bad(sec.key("unloading"), problem));
    }
    let mut unloading = [TireSegment::default(); MAX_TIRE_SEGMENTS];
    for (i, item) in items.iter().enumerate() {
        unloading[i] = read_segment(item, power, diameter_m)?;
    }
    Ok(TireHysteresis { first_unloading_exponent, len: items.len(), unloading })
}

/// One segment, in the form of the tire model.
fn read_segment(sec: &Section, power: bool, diameter_m: f64) -> Result<TireSegment, GearError> {
    if power {
        let why = "is for model = \"linear\"; a power_law segment takes coefficient and exponent";
        forbid(sec, "slope", why)?;
        forbid(sec, "intercept", why)?;
        let m = sec.check(&sec.require_quantity("coefficient")?, Bound::Positive)?;
        let r = sec.require_number("exponent", Bound::Positive)?;
        Ok(TireSegment::new(m / diameter_m.powf(r), 0.0, r))
    } else {
        let why = "is for model = \"power_law\"; a linear segment takes slope and intercept";
        forbid(sec, "coefficient", why)?;
        forbid(sec, "exponent", why)?;
        let slope = sec.check(&sec.require_quantity("slope")?, Bound::Positive)?;
        let intercept = sec.quantity("intercept")?.map_or(0.0, |v| v.v);
        Ok(TireSegment::new(slope, -intercept / slope, 1.0))
    }
}

/// Force of one segment at deflection `z_m`.
fn segment_force(s: &TireSegment, z_m: f64) -> f64 {
    if z_m > s.z0_m { s.k * (z_m - s.z0_m).powf(s.r) } else { 0.0 }
}

/// The smallest deflection above both segments' zero-force points, and below `z_max`, where the
/// forces of `a` and `b` are equal (a sign change of their difference), by scan and bisection.
pub(crate) fn intersection(a: &TireSegment, b: &TireSegment, z_max: f64) -> Option<f64> {
    let lo = a.z0_m.max(b.z0_m);
    if z_max.is_nan() || z_max <= lo {
        return None;
    }
    let diff = |z: f64| segment_force(b, z) - segment_force(a, z);
    // geometric scan of z - lo over 15 decades up to z_max - lo
    const N: i32 = 3000;
    let span = z_max - lo;
    let at = |j: i32| lo + span * 10f64.powf(-15.0 * f64::from(N - j) / f64::from(N));
    let (mut z_prev, mut d_prev) = (at(0), diff(at(0)));
    for j in 1..=N {
        let z = at(j);
        let d = diff(z);
        if d == 0.0 && d_prev != 0.0 {
            return Some(z);
        }
        if d_prev != 0.0 && d.signum() != d_prev.signum() {
            let (mut l, mut h) = (z_prev, z);
            for _ in 0..200 {
                let m = 0.5 * (l + h);
                if m <= l || m >= h {
                    break;
                }
                if diff(m).signum() == d_prev.signum() { l = m } else { h = m }
            }
            return Some(0.5 * (l + h));
        }
        (z_prev, d_prev) = (z, d);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::{INCH, LBF};

    #[test]
    fn power_law_break_matches_closed_form() {
        let d = 27.0 * INCH;
        let a = TireSegment::new(78.6e3 * LBF / d.powf(1.34), 0.0, 1.34);
        let b = TireSegment::new(813.6e3 * LBF / d.powf(2.80), 0.0, 2.80);
        let z = intersection(&a, &b, 10.0 * d).unwrap();
        let closed = d * (78.6f64 / 813.6).powf(1.0 / 1.46);
        assert!((z - closed).abs() <= 1e-12 * closed, "{z} vs {closed}");
        assert!((z / 0.3048 - 0.454).abs() < 1e-3, "about 0.454 ft, got {} ft", z / 0.3048);
    }

    #[test]
    fn linear_break_matches_closed_form() {
        // F = 21.3e3 z - 1080 and F = 108.0e3 z - 41.0e3 (lbf, ft) meet at z = 39920 / 86700 ft
        let a = TireSegment::new(21.3e3 * LBF / 0.3048, 1080.0 / 21.3e3 * 0.3048, 1.0);
        let b = TireSegment::new(108.0e3 * LBF / 0.3048, 41.0e3 / 108.0e3 * 0.3048, 1.0);
        let z = intersection(&a, &b, 10.0).unwrap();
        let closed = 39920.0 / 86700.0 * 0.3048;
        assert!((z - closed).abs() <= 1e-12 * closed, "{z} vs {closed}");
    }

    #[test]
    fn parallel_segments_never_meet() {
        let a = TireSegment::new(1e5, 0.0, 1.0);
        let b = TireSegment::new(1e5, 0.01, 1.0);
        assert_eq!(intersection(&a, &b, 5.0), None);
    }
}
