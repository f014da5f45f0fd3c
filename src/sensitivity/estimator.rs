//! Sobol indices from a Saltelli sample: the first-order estimator of Saltelli et al. (2010,
//! table 2, (b)) and Jansen's total-effect estimator (the same table, (f)), with percentile
//! bootstrap intervals.
//!
//! Given N rows of the model's value on the base matrices A and B and on the k matrices AB_i
//! (A with column i taken from B):
//!
//! - V = the variance of the 2N values f(A), f(B);
//! - S_i = mean(f(B) (f(AB_i) - f(A))) / V;
//! - ST_i = mean((f(A) - f(AB_i))^2) / (2 V).
//!
//! The bootstrap resamples the N rows with replacement (all of a row's k + 2 values together),
//! `bootstrap` times, from a ChaCha8 stream of `seed`, so the intervals are a pure function of
//! the sample and the seed. This module knows nothing of campaigns or files.

use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};

/// Two-sided level of the bootstrap intervals.
pub const CONFIDENCE: f64 = 0.95;

/// The values of one metric on a Saltelli sample of N rows and k inputs.
#[derive(Clone, Debug)]
pub struct SaltelliValues {
    /// f(A), N values.
    pub a: Vec<f64>,
    /// f(B), N values.
    pub b: Vec<f64>,
    /// f(AB_i) for each input i, N values each.
    pub ab: Vec<Vec<f64>>,
}

/// One index with its bootstrap interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// The estimate from all the rows.
    pub value: f64,
    /// Lower end of the `CONFIDENCE` percentile interval.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
}

/// The indices of one input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Indices {
    /// First-order index S_i: the share of the variance input i explains alone.
    pub first_order: Estimate,
    /// Total index ST_i: the share it takes part in, interactions included.
    pub total: Estimate,
}

/// The first-order and total indices of each input (in the order of `values.ab`), or `None`
/// where the values have no variance (the indices are then undefined) or fewer than 2 rows.
pub fn sobol_indices(values: &SaltelliValues, bootstrap: usize, seed: u64) -> Option<Vec<Indices>> {
    let n = values.a.len();
    let all: Vec<usize> = (0..n).collect();
    let point = point_estimates(values, &all)?;
    let k = values.ab.len();
    let mut draws: Vec<Vec<(f64, f64)>> = vec![Vec::with_capacity(bootstrap); k];
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut rows = vec![0usize; n];
    for _ in 0..bootstrap {
        for r in rows.iter_mut() {
            // n is far below 2^32 for any campaign that fits in memory; the modulo bias of a
            // 64-bit word over n is below n / 2^64.
            *r = (rng.next_u64() % n as u64) as usize;
        }
        // A resample whose values happen to be all equal carries no information: it is left out.
        if let Some(e) = point_estimates(values, &rows) {
            for (d, e) in draws.iter_mut().zip(e) {
                d.push(e);
            }
        }
    }
    Some(
        point
            .into_iter()
            .zip(draws)
            .map(|((s, st), d)| {
                let (mut s_draws, mut st_draws): (Vec<f64>, Vec<f64>) = d.into_iter().unzip();
                Indices { first_order: interval(s, &mut s_draws), total: interval(st, &mut st_draws) }
            })
            .collect(),
    )
}

/// (S_i, ST_i) of each input over the rows `rows` (with repeats), or `None` without variance.
fn point_estimates(values: &SaltelliValues, rows: &[usize]) -> Option<Vec<(f64, f64)>> {
    let n = rows.len() as f64;
    if rows.len() < 2 {
        return None;
    }
    let mean = rows.iter().map(|&r| values.a[r] + values.b[r]).sum::<f64>() / (2.0 * n);
    let var = rows.iter().map(|&r| (values.a[r] - mean).powi(2) + (values.b[r] - mean).powi(2)).sum::<f64>()
        / (2.0 * n - 1.0);
    if !(var.is_finite() && var > 0.0) {
        return None;
    }
    Some(
        values
            .ab
            .iter()
            .map(|ab| {
                let (mut first, mut total) = (0.0, 0.0);
                for &r in rows {
                    first += values.b[r] * (ab[r] - values.a[r]);
                    total += (values.a[r] - ab[r]).powi(2);
                }
                (first / n / var, total / (2.0 * n) / var)
            })
            .collect(),
    )
}

/// `value` with the `CONFIDENCE` percentile interval of its bootstrap `draws` (the value itself
/// at both ends without draws).
fn interval(value: f64, draws: &mut [f64]) -> Estimate {
    if draws.is_empty() {
        return Estimate { value, lo: value, hi: value };
    }
    draws.sort_unstable_by(f64::total_cmp);
    let tail = (1.0 - CONFIDENCE) / 2.0;
    Estimate { value, lo: quantile(draws, tail), hi: quantile(draws, 1.0 - tail) }
}

/// The `p` quantile of sorted `x`, linear between order statistics (R's type 7).
fn quantile(x: &[f64], p: f64) -> f64 {
    let h = (x.len() - 1) as f64 * p;
    let (i, frac) = (h.floor() as usize, h - h.floor());
    match x.get(i + 1) {
        Some(next) => x[i] + frac * (next - x[i]),
        None => x[i],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    const A: f64 = 7.0;
    const B: f64 = 0.1;

    /// The Ishigami function (Ishigami & Homma 1990) on [-pi, pi]^3.
    fn ishigami(x: [f64; 3]) -> f64 {
        x[0].sin() + A * x[1].sin().powi(2) + B * x[2].powi(4) * x[0].sin()
    }

    /// Its exact (S_i, ST_i) from the closed-form partial variances: V1 = (1 + b pi^4 / 5)^2 / 2,
    /// V2 = a^2 / 8, V3 = 0, V13 = 8 b^2 pi^8 / 225, V = V1 + V2 + V13.
    fn exact() -> [(f64, f64); 3] {
        let v1 = (1.0 + B * PI.powi(4) / 5.0).powi(2) / 2.0;
        let v2 = A * A / 8.0;
        let v13 = 8.0 * B * B * PI.powi(8) / 225.0;
        let v = v1 + v2 + v13;
        [(v1 / v, (v1 + v13) / v), (v2 / v, v2 / v), (0.0, v13 / v)]
    }

    /// A Saltelli sample of the Ishigami function: the rows of A and B from independent uniforms.
    fn sample(n: usize, seed: u64) -> SaltelliValues {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut x = || -PI + 2.0 * PI * crate::campaign::unit(rng.next_u64());
        let rows: Vec<([f64; 3], [f64; 3])> = (0..n).map(|_| ([x(), x(), x()], [x(), x(), x()])).collect();
        let ab = (0..3)
            .map(|i| {
                rows.iter()
                    .map(|(a, b)| {
                        let mut m = *a;
                        m[i] = b[i];
                        ishigami(m)
                    })
                    .collect()
            })
            .collect();
        SaltelliValues {
            a: rows.iter().map(|r| ishigami(r.0)).collect(),
            b: rows.iter().map(|r| ishigami(r.1)).collect(),
            ab,
        }
    }

    #[test]
    fn the_closed_form_gives_the_published_ishigami_indices() {
        // Saltelli et al. (2010), section 4: S = 0.3139, 0.4424, 0; ST = 0.5576, 0.4424, 0.2437.
        let e = exact();
        let published = [(0.3139, 0.5576), (0.4424, 0.4424), (0.0, 0.2437)];
        for (i, (got, want)) in e.iter().zip(published).enumerate() {
            assert!((got.0 - want.0).abs() < 5e-5 && (got.1 - want.1).abs() < 5e-5, "input {i}: {got:?}");
        }
    }

    #[test]
    fn the_ishigami_indices_lie_within_their_bootstrap_intervals() {
        let indices = sobol_indices(&sample(20_000, 1990), 500, 7).expect("the Ishigami function varies");
        for (i, (got, (s, st))) in indices.iter().zip(exact()).enumerate() {
            let (f, t) = (got.first_order, got.total);
            assert!(f.lo <= s && s <= f.hi, "S_{} = {s} outside [{}, {}]", i + 1, f.lo, f.hi);
            assert!(t.lo <= st && st <= t.hi, "ST_{} = {st} outside [{}, {}]", i + 1, t.lo, t.hi);
            assert!(f.lo <= t.hi, "S_{} above ST_{} beyond their intervals", i + 1, i + 1);
            // The intervals are informative: at N = 20000 none is wider than 0.1.
            assert!(f.hi - f.lo < 0.1 && t.hi - t.lo < 0.1, "input {}: {got:?}", i + 1);
        }
        let sum_lo: f64 = indices.iter().map(|i| i.first_order.lo).sum();
        assert!(sum_lo <= 1.0, "sum of first-order indices {sum_lo} above 1");
    }

    #[test]
    fn the_bootstrap_is_deterministic_for_a_seed_and_moves_with_it() {
        let values = sample(500, 3);
        let one = sobol_indices(&values, 200, 11);
        assert_eq!(one, sobol_indices(&values, 200, 11));
        assert_ne!(one, sobol_indices(&values, 200, 12));
    }

    #[test]
    fn a_constant_metric_has_no_indices() {
        let values = SaltelliValues { a: vec![2.0; 10], b: vec![2.0; 10], ab: vec![vec![2.0; 10]] };
        assert_eq!(sobol_indices(&values, 50, 1), None);
    }
}
