//! The order in which a batch's cases are dispatched: by their expected cost, so that the lanes
//! a device advances together hold cases of about the same length and none waits long for the
//! slowest of its group.
//!
//! The cost of a case is its count of evaluations, which the shader reports. It is predicted by
//! least squares on the case's own input words (the landing conditions and the gear words that
//! vary within the batch, each with its square), fitted to the batch's cases already run: a
//! batch starts with a small submission in case order, and the rest is sorted by the fit, which
//! each later submission refines. The order is a function of the batch alone, and changes no
//! result of a case that ends within the adapter's loop budget: each invocation computes one
//! case. (On lavapipe a lane's budget also counts the inner loops its neighbours run, so which
//! case nearest that budget is handed back to the CPU path can depend on its neighbours; the
//! same batch always gives the same bytes.)

use super::layout::wide::{CaseParams, GearParams, LandingConditions};

/// Invocations a software adapter (lavapipe) advances together; the divergence is counted over
/// groups of this many neighbouring invocations.
pub const LANES: usize = 8;
/// Most input words a cost model regresses on (each with its square).
const MAX_WORDS: usize = 12;
/// Cases the varying words are looked for among.
const WORD_PROBE: usize = 1024;
/// Ridge added to the normal equations' diagonal, relative to its largest term (keeps a word
/// that turns out collinear from making the solve singular).
const RIDGE: f64 = 1e-9;

/// Word `w` of a case's input words, as the shader receives them in f64 (every field of the wide
/// structs is 8 bytes): its landing conditions, then its gear.
pub fn input_word(case: &CaseParams, gear: &GearParams, w: usize) -> u64 {
    let landing: &[u64] = bytemuck::cast_slice(std::slice::from_ref(&case.landing));
    match landing.get(w) {
        Some(&x) => x,
        None => bytemuck::cast_slice::<GearParams, u64>(std::slice::from_ref(gear))[w - landing.len()],
    }
}

/// Input words of a case: `input_word`'s count.
pub const INPUT_WORDS: usize = (size_of::<LandingConditions>() + size_of::<GearParams>()) / 8;

/// A least-squares fit of the evaluations of a case to its input words.
pub struct CostModel {
    /// Positions of the regressed words in `input_words`.
    words: Vec<usize>,
    /// Each word's centre and scale, from the cases that chose the words.
    centre: Vec<f64>,
    scale: Vec<f64>,
    /// Normal equations of the terms (1, then each word and its square): X^T X and X^T y.
    xtx: Vec<f64>,
    xty: Vec<f64>,
    /// The fitted coefficients, once any case has been added.
    coef: Option<Vec<f64>>,
}

impl CostModel {
    /// A model on the words that vary among (the first cases of) a batch of `count` cases,
    /// given word w of case i as `word(i, w)` for w below `n_words`; `None` if no word varies,
    /// since then every case costs alike.
    pub fn for_batch(word: impl Fn(usize, usize) -> u64, count: usize, n_words: usize) -> Option<CostModel> {
        let probe: Vec<Vec<u64>> =
            (0..count.min(WORD_PROBE)).map(|i| (0..n_words).map(|w| word(i, w)).collect()).collect();
        let first = probe.first()?;
        let value = f64::from_bits;
        let mut words = Vec::new();
        let (mut centre, mut scale) = (Vec::new(), Vec::new());
        for w in 0..first.len() {
            if words.len() == MAX_WORDS {
                break;
            }
            let values: Vec<f64> = probe.iter().map(|p| value(p[w])).collect();
            if probe.iter().all(|p| p[w] == first[w]) || values.iter().any(|v| !v.is_finite()) {
                continue;
            }
            let mean = values.iter().sum::<f64>() / values.len() as f64;
            let sd = (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / values.len() as f64).sqrt();
            if sd > 0.0 {
                words.push(w);
                centre.push(mean);
                scale.push(sd);
            }
        }
        if words.is_empty() {
            return None;
        }
        let terms = 1 + 2 * words.len();
        Some(CostModel { words, centre, scale, xtx: vec![0.0; terms * terms], xty: vec![0.0; terms], coef: None })
    }

    /// The regression's terms for a case whose word w is `word(w)`.
    fn terms(&self, word: impl Fn(usize) -> u64) -> Vec<f64> {
        let mut t = Vec::with_capacity(1 + 2 * self.words.len());
        t.push(1.0);
        for (k, &w) in self.words.iter().enumerate() {
            let z = (f64::from_bits(word(w)) - self.centre[k]) / self.scale[k];
            t.push(z);
            t.push(z * z);
        }
        t
    }

    /// Add a case whose word w is `word(w)` and that cost `evaluations`.
    pub fn add(&mut self, word: impl Fn(usize) -> u64, evaluations: u64) {
        let t = self.terms(word);
        let n = t.len();
        for i in 0..n {
            for j in 0..n {
                self.xtx[i * n + j] += t[i] * t[j];
            }
            self.xty[i] += t[i] * evaluations as f64;
        }
    }

    /// Fit the coefficients to every case added so far.
    pub fn refit(&mut self) {
        let n = self.xty.len();
        let mut a = self.xtx.clone();
        let largest = (0..n).map(|i| a[i * n + i]).fold(0.0, f64::max);
        for i in 0..n {
            a[i * n + i] += RIDGE * largest.max(1.0);
        }
        self.coef = solve_symmetric(&mut a, &self.xty);
    }

    /// The predicted evaluations of a case whose word w is `word(w)`, if the model has been
    /// fitted.
    pub fn predict(&self, word: impl Fn(usize) -> u64) -> Option<f64> {
        let coef = self.coef.as_ref()?;
        Some(self.terms(word).iter().zip(coef).map(|(t, c)| t * c).sum())
    }

    /// Whether the model has been fitted to any case.
    pub fn is_fitted(&self) -> bool {
        self.coef.is_some()
    }
}

/// Solve `a x = b` for a symmetric positive definite `a` (n x n, row-major) by Cholesky
/// factorization; `None` if `a` is not positive definite. Written here because the systems are
/// at most 25 x 25 and no linear-algebra crate is otherwise needed.
fn solve_symmetric(a: &mut [f64], b: &[f64]) -> Option<Vec<f64>> {
    let n = b.len();
    for j in 0..n {
        let d = a[j * n + j] - (0..j).map(|k| a[j * n + k] * a[j * n + k]).sum::<f64>();
        if d <= 0.0 || !d.is_finite() {
            return None;
        }
        let d = d.sqrt();
        a[j * n + j] = d;
        for i in j + 1..n {
            let s = a[i * n + j] - (0..j).map(|k| a[i * n + k] * a[j * n + k]).sum::<f64>();
            a[i * n + j] = s / d;
        }
    }
    let mut y = vec![0.0; n];
    for i in 0..n {
        y[i] = (b[i] - (0..i).map(|k| a[i * n + k] * y[k]).sum::<f64>()) / a[i * n + i];
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        x[i] = (y[i] - (i + 1..n).map(|k| a[k * n + i] * x[k]).sum::<f64>()) / a[i * n + i];
    }
    Some(x)
}

/// How long lanes waited for the slowest of their group: over groups of [`LANES`] neighbouring
/// invocations in dispatch order, the sum of each group's largest evaluation count over the sum
/// of its mean (1 = no waiting).
#[derive(Clone, Copy, Debug, Default)]
pub struct Divergence {
    slowest: f64,
    mean: f64,
}

impl Divergence {
    /// Add the evaluations of one submission's invocations, in dispatch order (a submission
    /// starts a new group).
    pub fn add(&mut self, evaluations: impl Iterator<Item = u64>) {
        let mut group = Vec::with_capacity(LANES);
        let close = |group: &mut Vec<u64>, d: &mut Divergence| {
            if let Some(&max) = group.iter().max() {
                d.slowest += max as f64;
                d.mean += group.iter().map(|&e| e as f64).sum::<f64>() / group.len() as f64;
                group.clear();
            }
        };
        for e in evaluations {
            group.push(e);
            if group.len() == LANES {
                close(&mut group, self);
            }
        }
        close(&mut group, self);
    }

    /// The ratio, or `None` before any invocation.
    pub fn ratio(&self) -> Option<f64> {
        (self.mean > 0.0).then(|| self.slowest / self.mean)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cholesky_solve_inverts_a_known_system() {
        // a = L L^T with L = [[2,0,0],[1,3,0],[-1,2,1]]; x = [1,-2,0.5].
        let l = [[2.0, 0.0, 0.0], [1.0, 3.0, 0.0], [-1.0, 2.0, 1.0]];
        let mut a = vec![0.0; 9];
        for i in 0..3 {
            for j in 0..3 {
                a[i * 3 + j] = (0..3).map(|k| l[i][k] * l[j][k]).sum();
            }
        }
        let x = [1.0, -2.0, 0.5];
        let b: Vec<f64> = (0..3).map(|i| (0..3).map(|j| a[i * 3 + j] * x[j]).sum()).collect();
        let got = solve_symmetric(&mut a, &b).expect("positive definite");
        for (g, w) in got.iter().zip(x) {
            assert!((g - w).abs() < 1e-12, "{got:?}");
        }
        assert!(solve_symmetric(&mut [1.0, 2.0, 2.0, 1.0], &[1.0, 1.0]).is_none());
    }

    #[test]
    fn the_cost_model_recovers_a_quadratic_cost_and_ranks_by_it() {
        // Two varying words (as f32 bits) and a constant one; cost = 100 + 40 u - 10 v^2.
        let word = |i: usize| -> Vec<u64> {
            let u = (i % 17) as f64 * 0.1;
            let v = (i % 5) as f64 - 2.0;
            vec![u.to_bits(), 7.0f64.to_bits(), v.to_bits()]
        };
        let cost = |i: usize| 100.0 + 40.0 * ((i % 17) as f64 * 0.1) - 10.0 * ((i % 5) as f64 - 2.0).powi(2);
        let mut m = CostModel::for_batch(|i, w| word(i)[w], 200, 3).expect("two words vary");
        assert_eq!(m.words, vec![0, 2]);
        assert!(!m.is_fitted());
        for i in 0..200 {
            m.add(|w| word(i)[w], cost(i).round() as u64);
        }
        m.refit();
        for i in [3, 50, 111] {
            let p = m.predict(|w| word(i)[w]).expect("fitted");
            assert!((p - cost(i)).abs() < 0.6, "case {i}: {p} against {}", cost(i));
        }
    }

    #[test]
    fn no_varying_word_gives_no_model() {
        assert!(CostModel::for_batch(|_, w| w as u64, 50, 3).is_none());
    }

    #[test]
    fn divergence_is_the_slowest_over_the_mean_of_each_group() {
        let mut d = Divergence::default();
        assert!(d.ratio().is_none());
        d.add([10, 10, 10, 10, 10, 10, 10, 50].into_iter());
        // slowest 50 over mean 15.
        assert!((d.ratio().unwrap() - 50.0 / 15.0).abs() < 1e-12);
        d.add([4, 4].into_iter());
        assert!((d.ratio().unwrap() - 54.0 / 19.0).abs() < 1e-12);
    }
}
