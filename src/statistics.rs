//! The statistics of a campaign's metrics, computed exactly from each metric's sorted values
//! (`output::statistics` reads them from `cases.parquet` and writes the tables), so the results
//! do not depend on row groups, shards or threads.
//!
//! - `mean` is the sum in sorted order over `count`; `std` the sample standard deviation (n - 1;
//!   null below 2 values); `pXX` the linear-interpolation quantile of the sorted values at
//!   h = (n - 1) p (numpy's default, Hyndman-Fan type 7).
//! - Exceedance: for each metric, 200 levels evenly spaced from its minimum to its maximum (one
//!   level if they are equal); `exceedance_probability` is the share of the cases with values
//!   whose value is strictly above the level, and `exceedances_per_1000_landings` is 1000 times it.
//!   `exceedance_probability_lo` and `_hi` bound it at 95 % confidence (Wilson's score interval).
//! - Spectrum: for each metric, 50 bins evenly spaced from its minimum to its maximum (the last
//!   bin closed), with the cases in each and their share per 1000 landings: the level x count
//!   table a fatigue analysis starts from.
//! - Importance-sampled campaigns (a `weight` column) weight every statistic: the share above a
//!   level is sum(w, above) / sum(w), its standard error sqrt(sum(w^2 (I - P)^2)) / sum(w) (the
//!   delta method for the self-normalized estimator), and the interval is Wilson's at the
//!   effective sample size P (1 - P) / SE^2 (Kish's (sum w)^2 / sum w^2 where P is 0 or 1), which
//!   is the case count itself when all weights are equal. The mean and standard deviation are
//!   weighted (reliability weights), and quantiles interpolate the order statistics placed at
//!   (weight below) / (total weight - the last weight), which is type 7 for equal weights.

/// The quantile columns and their probabilities.
pub const QUANTILES: [(&str, f64); 8] = [
    ("p01", 0.01),
    ("p05", 0.05),
    ("p10", 0.10),
    ("p50", 0.50),
    ("p90", 0.90),
    ("p95", 0.95),
    ("p99", 0.99),
    ("p999", 0.999),
];

/// Number of exceedance levels per metric.
pub const EXCEEDANCE_LEVELS: usize = 200;

/// Number of spectrum bins per metric.
pub const SPECTRUM_BINS: usize = 50;

/// Standard normal quantile of a two-sided 95 % interval.
const Z95: f64 = 1.959_963_984_540_054;

/// The statistics of one metric.
#[derive(Clone, Debug, PartialEq)]
pub struct MetricStats {
    /// The metric's name.
    pub metric: String,
    /// Cases with a value.
    pub count: u64,
    /// Mean.
    pub mean: Option<f64>,
    /// Sample standard deviation.
    pub std: Option<f64>,
    /// Smallest value.
    pub min: Option<f64>,
    /// The quantiles of `QUANTILES`, in order.
    pub quantiles: [Option<f64>; 8],
    /// Largest value.
    pub max: Option<f64>,
}

/// The non-null values of one metric, sorted, with their cases' weights (`None`: all 1).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Column {
    /// The values, increasing.
    pub values: Vec<f64>,
    /// The weight of each value's case.
    pub weights: Option<Vec<f64>>,
}

impl Column {
    /// An unweighted column of sorted `values`.
    pub fn unweighted(values: Vec<f64>) -> Self {
        Column { values, weights: None }
    }

    fn weight(&self, i: usize) -> f64 {
        self.weights.as_ref().map_or(1.0, |w| w[i])
    }
}

/// One exceedance level of a metric.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Exceedance {
    /// The level.
    pub level: f64,
    /// Share of the (weighted) cases strictly above it.
    pub probability: f64,
    /// Lower end of its 95 % interval.
    pub lo: f64,
    /// Upper end of its 95 % interval.
    pub hi: f64,
}

/// One spectrum bin of a metric.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bin {
    /// Lower edge.
    pub low: f64,
    /// Upper edge.
    pub high: f64,
    /// Cases in the bin (unweighted).
    pub cases: u64,
    /// Share of the (weighted) cases in the bin.
    pub probability: f64,
}

/// The type-7 quantile of sorted, non-empty `x` at probability `p`.
pub fn quantile(x: &[f64], p: f64) -> f64 {
    let h = (x.len() - 1) as f64 * p;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(x.len() - 1);
    x[lo] + (h - lo as f64) * (x[hi] - x[lo])
}

/// The weighted analogue of `quantile`: order statistic k sits at (weight below it) / (total
/// weight - the last weight), linear between.
fn weighted_quantile(x: &[f64], w: &[f64], p: f64) -> f64 {
    let n = x.len();
    let span = w.iter().sum::<f64>() - w[n - 1];
    if n == 1 || span <= 0.0 {
        return x[n - 1];
    }
    let target = p * span;
    let mut below = 0.0;
    for k in 0..n - 1 {
        let next = below + w[k];
        if target <= next {
            let t = if w[k] > 0.0 { (target - below) / w[k] } else { 0.0 };
            return x[k] + t * (x[k + 1] - x[k]);
        }
        below = next;
    }
    x[n - 1]
}

/// The statistics of metric `metric` from its sorted column.
pub fn summarize(metric: &str, col: &Column) -> MetricStats {
    let sorted = &col.values;
    let n = sorted.len();
    if n == 0 {
        return MetricStats {
            metric: metric.to_string(),
            count: 0,
            mean: None,
            std: None,
            min: None,
            quantiles: [None; 8],
            max: None,
        };
    }
    let (mean, std, quantiles) = match &col.weights {
        None => {
            let mean = sorted.iter().sum::<f64>() / n as f64;
            let std =
                (n > 1).then(|| (sorted.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1) as f64).sqrt());
            (mean, std, QUANTILES.map(|(_, p)| Some(quantile(sorted, p))))
        }
        Some(w) => {
            let total: f64 = w.iter().sum();
            let mean = sorted.iter().zip(w).map(|(x, w)| w * x).sum::<f64>() / total;
            let dof = total - w.iter().map(|w| w * w).sum::<f64>() / total;
            let var = sorted.iter().zip(w).map(|(x, w)| w * (x - mean) * (x - mean)).sum::<f64>();
            let std = (n > 1 && dof > 0.0).then(|| (var / dof).sqrt());
            (mean, std, QUANTILES.map(|(_, p)| Some(weighted_quantile(sorted, w, p))))
        }
    };
    MetricStats {
        metric: metric.to_string(),
        count: n as u64,
        mean: Some(mean),
        std,
        min: Some(sorted[0]),
        quantiles,
        max: Some(sorted[n - 1]),
    }
}

/// Wilson's 95 % score interval for a share `p` at the (effective) sample size `n`.
pub fn wilson(p: f64, n: f64) -> (f64, f64) {
    let z2 = Z95 * Z95;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = Z95 / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    // The interval holds p itself (rounding could lift the lower end off 0 at p = 0).
    ((centre - half).clamp(0.0, p), (centre + half).clamp(p, 1.0))
}

/// The exceedance levels of a sorted, non-empty column.
pub fn exceedance(col: &Column) -> Vec<Exceedance> {
    let sorted = &col.values;
    let (min, max) = (sorted[0], sorted[sorted.len() - 1]);
    let levels = if min == max { 1 } else { EXCEEDANCE_LEVELS };
    // Suffix sums of w and w^2: the weight above each position.
    let n = sorted.len();
    let (mut above_w, mut above_w2) = (vec![0.0; n + 1], vec![0.0; n + 1]);
    for i in (0..n).rev() {
        let w = col.weight(i);
        above_w[i] = above_w[i + 1] + w;
        above_w2[i] = above_w2[i + 1] + w * w;
    }
    let (total, total2) = (above_w[0], above_w2[0]);
    (0..levels)
        .map(|k| {
            let level =
                if k + 1 == levels { max } else { min + (max - min) * k as f64 / (EXCEEDANCE_LEVELS - 1) as f64 };
            let first_above = sorted.partition_point(|&x| x <= level);
            let (probability, n_eff) = match &col.weights {
                None => ((n - first_above) as f64 / n as f64, n as f64),
                Some(_) => {
                    let p = above_w[first_above] / total;
                    let (s2_above, s2_below) = (above_w2[first_above], total2 - above_w2[first_above]);
                    let se2 = ((1.0 - p) * (1.0 - p) * s2_above + p * p * s2_below) / (total * total);
                    let n_eff = if se2 > 0.0 { p * (1.0 - p) / se2 } else { total * total / total2 };
                    (p, n_eff)
                }
            };
            let (lo, hi) = wilson(probability, n_eff);
            Exceedance { level, probability, lo, hi }
        })
        .collect()
}

/// The spectrum bins of a sorted, non-empty column.
pub fn spectrum(col: &Column) -> Vec<Bin> {
    let sorted = &col.values;
    let (min, max) = (sorted[0], sorted[sorted.len() - 1]);
    let bins = if min == max { 1 } else { SPECTRUM_BINS };
    let total: f64 = (0..sorted.len()).map(|i| col.weight(i)).sum();
    let edge = |k: usize| if k == bins { max } else { min + (max - min) * k as f64 / bins as f64 };
    let mut start = 0;
    (0..bins)
        .map(|k| {
            let (low, high) = (edge(k), edge(k + 1));
            let end = if k + 1 == bins { sorted.len() } else { sorted.partition_point(|&x| x < high) };
            let weight: f64 = (start..end).map(|i| col.weight(i)).sum();
            let bin = Bin { low, high, cases: (end - start) as u64, probability: weight / total };
            start = end;
            bin
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn type7_quantiles() {
        let x = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(quantile(&x, 0.0), 1.0);
        assert_eq!(quantile(&x, 1.0), 4.0);
        assert_eq!(quantile(&x, 0.5), 2.5);
        assert!((quantile(&x, 0.1) - 1.3).abs() < 1e-12);
        assert_eq!(quantile(&[7.0], 0.999), 7.0);
    }

    #[test]
    fn equal_weights_give_the_unweighted_statistics() {
        let x: Vec<f64> = (0..37).map(|i| f64::from(i * i % 23)).collect();
        let mut sorted = x.clone();
        sorted.sort_by(f64::total_cmp);
        let plain = Column::unweighted(sorted.clone());
        let weighted = Column { values: sorted, weights: Some(vec![2.5; 37]) };
        let (a, b) = (summarize("m", &plain), summarize("m", &weighted));
        for (qa, qb) in a.quantiles.iter().zip(&b.quantiles) {
            assert!((qa.unwrap() - qb.unwrap()).abs() < 1e-12, "{qa:?} against {qb:?}");
        }
        assert!((a.mean.unwrap() - b.mean.unwrap()).abs() < 1e-12);
        assert!((a.std.unwrap() - b.std.unwrap()).abs() < 1e-12);
        for (ea, eb) in exceedance(&plain).iter().zip(exceedance(&weighted)) {
            assert!((ea.probability - eb.probability).abs() < 1e-12);
            assert!((ea.lo - eb.lo).abs() < 1e-9 && (ea.hi - eb.hi).abs() < 1e-9, "{ea:?} against {eb:?}");
        }
    }

    #[test]
    fn exceedance_counts_strictly_above() {
        let x = Column::unweighted((0..100).map(f64::from).collect());
        let e = exceedance(&x);
        assert_eq!(e.len(), EXCEEDANCE_LEVELS);
        assert_eq!((e[0].level, e[0].probability), (0.0, 0.99));
        assert_eq!((e[EXCEEDANCE_LEVELS - 1].level, e[EXCEEDANCE_LEVELS - 1].probability), (99.0, 0.0));
        assert!(e.windows(2).all(|w| w[1].level > w[0].level && w[1].probability <= w[0].probability));
        assert!(e.iter().all(|e| e.lo <= e.probability && e.probability <= e.hi));
        let single = exceedance(&Column::unweighted(vec![2.0, 2.0]));
        assert_eq!((single.len(), single[0].probability), (1, 0.0));
    }

    /// Wilson's interval, against the values of Newcombe (1998), Table I: 0/10 gives
    /// [0, 0.2775] and 81/263 gives [0.2553, 0.3662].
    #[test]
    fn wilson_interval_matches_newcombe() {
        let (lo, hi) = wilson(0.0, 10.0);
        assert!(lo == 0.0 && (hi - 0.2775).abs() < 1e-4, "{lo} {hi}");
        let (lo, hi) = wilson(81.0 / 263.0, 263.0);
        assert!((lo - 0.2553).abs() < 1e-4 && (hi - 0.3662).abs() < 1e-4, "{lo} {hi}");
    }

    #[test]
    fn spectrum_bins_hold_every_case_once() {
        let x = Column::unweighted((0..1000).map(|i| f64::from(i) * 0.01).collect());
        let bins = spectrum(&x);
        assert_eq!(bins.len(), SPECTRUM_BINS);
        assert_eq!(bins.iter().map(|b| b.cases).sum::<u64>(), 1000);
        assert!((bins.iter().map(|b| b.probability).sum::<f64>() - 1.0).abs() < 1e-12);
        assert_eq!((bins[0].low, bins[SPECTRUM_BINS - 1].high), (0.0, 9.99));
        assert!(bins.windows(2).all(|w| w[0].high == w[1].low));
    }

    #[test]
    fn summary_of_a_small_sample() {
        let s = summarize("m", &Column::unweighted(vec![1.0, 2.0, 3.0]));
        assert_eq!((s.count, s.mean, s.min, s.max), (3, Some(2.0), Some(1.0), Some(3.0)));
        assert_eq!(s.std, Some(1.0));
        assert_eq!(summarize("m", &Column::default()).mean, None);
        assert_eq!(summarize("m", &Column::unweighted(vec![5.0])).std, None);
    }
}
