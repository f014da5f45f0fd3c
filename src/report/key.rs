//! The numbers a reviewer looks for first, read off the run's own exceedance curves: the value
//! of a metric exceeded in 1 landing in 1000 (and in a million) with its 95 % interval, the
//! smallest probability the run can show at all, and a sweep's governing case.
//!
//! A 1-in-K value is *estimable* when the curve itself reaches 1/K (some case lies beyond the
//! value) and the 95 % interval of the exceedance probability at the first level at or below
//! 1/K spans at most a factor `MAX_INTERVAL_RATIO`. For plain Monte Carlo that is about ten
//! cases beyond the value: some 10,000 cases for 1 in 1000 and ten million for 1 in a million;
//! an importance-sampled run reaches it with far fewer, where its weights are even enough.

use super::data::{CHOICE_METRIC, CaseRow, ExceedanceCurve, ExceedancePoint, RunData};
use crate::statistics::QUANTILES;

/// The probabilities the key results quote, with their names.
pub const RARE: [(f64, &str); 2] = [(1e-3, "1 in 1000"), (1e-6, "1 in a million")];

/// The widest 95 % interval, as hi / lo of the exceedance probability, at which a value is
/// still quoted: 3.5 holds for ten cases beyond it in plain Monte Carlo, not for nine.
pub const MAX_INTERVAL_RATIO: f64 = 3.5;

/// A value exceeded with a given probability, in the metric's SI unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RareValue {
    /// The value.
    pub value: f64,
    /// Its 95 % interval: the levels where the interval's upper and lower probability bounds
    /// cross the probability.
    pub interval: (f64, f64),
}

/// The value of `metric` exceeded with probability `p` in this run, where it estimates it; at
/// 1 in 1000 the central value is the statistics table's p999.
pub fn rare(data: &RunData, metric: &str, p: f64) -> Option<RareValue> {
    let curve = data.exceedance.iter().find(|c| c.metric == metric)?;
    let p999 = QUANTILES.iter().position(|q| q.0 == "p999").expect("p999 is a quantile column");
    let central = if p == 1e-3 { data.stats(metric).and_then(|s| s.quantiles[p999]) } else { None };
    rare_value(curve, p, central)
}

/// The value of `curve` exceeded with probability `p`, where the run can estimate it; `central`
/// replaces the curve's interpolated value (the statistics table's p999, an exact quantile).
pub fn rare_value(curve: &ExceedanceCurve, p: f64, central: Option<f64>) -> Option<RareValue> {
    let at = curve.points.iter().position(|q| q.probability <= p)?;
    if !estimable(&curve.points[at]) {
        return None;
    }
    let value = central.or_else(|| crossing(curve, p, |q| q.probability))?;
    // The true value lies where lo(x) <= p <= hi(x): from the lower bound's crossing to the
    // upper bound's.
    let interval = (crossing(curve, p, |q| q.interval.0)?, crossing(curve, p, |q| q.interval.1)?);
    Some(RareValue { value, interval })
}

/// The level at which the non-increasing `f` of the curve's points falls to `p`, interpolated
/// linearly in log f between the two levels around it (linearly in f onto a zero); `None` where
/// f never falls to `p`, or is at or below it from the first level.
fn crossing(curve: &ExceedanceCurve, p: f64, f: impl Fn(&ExceedancePoint) -> f64) -> Option<f64> {
    let at = curve.points.iter().position(|q| f(q) <= p)?;
    if at == 0 {
        return None;
    }
    let (a, b) = (&curve.points[at - 1], &curve.points[at]);
    let (fa, fb) = (f(a), f(b));
    let t = if fb > 0.0 { (fa.ln() - p.ln()) / (fa.ln() - fb.ln()) } else { (fa - p) / fa };
    Some(a.level + t.clamp(0.0, 1.0) * (b.level - a.level))
}

/// Whether the run estimates the exceedance probability of this level: it is positive and its
/// 95 % interval spans at most a factor `MAX_INTERVAL_RATIO`.
fn estimable(q: &ExceedancePoint) -> bool {
    let (lo, hi) = q.interval;
    q.probability > 0.0 && lo > 0.0 && hi <= MAX_INTERVAL_RATIO * lo
}

/// The smallest exceedance probability the run can show for this metric, where the tail axes
/// end: its smallest positive probability whose 95 % interval has a positive lower end, about
/// 1 / N for N plain Monte Carlo cases (the values quoted, `rare_value`, need more).
pub fn smallest_shown(curve: &ExceedanceCurve) -> Option<f64> {
    curve
        .points
        .iter()
        .filter(|q| q.probability > 0.0 && q.interval.0 > 0.0)
        .map(|q| q.probability)
        .min_by(f64::total_cmp)
}

/// A sweep's governing case and the metric that governs it.
pub struct Governing<'a> {
    /// The metric: the quantity of the first check of `compliance.json` that names a case and
    /// is a column of `cases.parquet`, else `CHOICE_METRIC`.
    pub metric: String,
    /// The case: the one that check names, else the largest `CHOICE_METRIC`.
    pub row: &'a CaseRow,
}

/// The governing case of a sweep, if it has one among its rows.
pub fn governing(data: &RunData) -> Option<Governing<'_>> {
    let rows = &data.cases.rows;
    let named = data.compliance.as_ref().and_then(|c| {
        c.checks.iter().find_map(|k| {
            let row = rows.iter().find(|r| Some(r.case_id) == k.case_id)?;
            row.metrics.iter().any(|(m, _)| *m == k.quantity).then(|| Governing { metric: k.quantity.clone(), row })
        })
    });
    named.or_else(|| {
        let worst = data.cases.worst.as_ref()?;
        let row = rows.iter().find(|r| r.case_id == worst.case_id)?;
        Some(Governing { metric: CHOICE_METRIC.to_string(), row })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::statistics::{Column, exceedance};

    /// The exceedance curve of n evenly spread quantiles of the unit exponential law, whose
    /// value exceeded with probability p is -ln p.
    fn curve(n: usize) -> ExceedanceCurve {
        let col = Column::unweighted((0..n).map(|i| -(1.0 - (i as f64 + 0.5) / n as f64).ln()).collect());
        let points = exceedance(&col)
            .into_iter()
            .map(|e| ExceedancePoint { level: e.level, probability: e.probability, interval: (e.lo, e.hi) })
            .collect();
        ExceedanceCurve { metric: "m".into(), points }
    }

    #[test]
    fn a_value_needs_about_ten_cases_beyond_it() {
        // 100,000 cases: 100 lie beyond the 1-in-1000 value, none can show 1 in a million.
        let c = curve(100_000);
        let v = rare_value(&c, 1e-3, None).expect("estimable");
        assert!((v.value - 1000f64.ln()).abs() < 0.01, "{v:?}");
        assert!(v.interval.0 < v.value && v.value < v.interval.1, "{v:?}");
        assert!(rare_value(&c, 1e-6, None).is_none());
        // 2,000 cases put only two beyond it: the interval is too wide to quote a value.
        assert!(rare_value(&curve(2_000), 1e-3, None).is_none());
        assert!(rare_value(&curve(300), 1e-3, None).is_none());
        assert!(rare_value(&curve(20_000), 1e-3, Some(6.9)).is_some_and(|v| v.value == 6.9));
    }

    #[test]
    fn the_tail_axis_ends_at_about_one_over_n() {
        let p = smallest_shown(&curve(20_000)).unwrap();
        assert!((1.0 / 20_000.0..=2.0 / 20_000.0).contains(&p), "{p}");
    }
}
