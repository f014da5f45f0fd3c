//! Levenberg-Marquardt with bounds, for a few parameters whose residuals come in batches.
//!
//! Written here rather than taken from the `levenberg-marquardt` crate: that crate brings
//! nalgebra, which touchdown does not otherwise build (a large compile on two cores), and the
//! fit needs two things it does not offer: each iteration's candidates evaluated together as one
//! batch (the forward-difference Jacobian's p columns in one batch, then three damped steps in
//! another), and bounds. The systems are p x p with p a handful of keys: Cholesky suffices.
//!
//! The step solves (JᵀJ + mu diag(JᵀJ)) d = -Jᵀr (Marquardt's scaling, so the step does not
//! depend on the keys' units) and is projected onto the bounds. Each iteration tries mu/10, mu
//! and 10 mu at once and keeps the best that lowers the cost; when none does, mu grows by 100
//! and the three are tried again. The cost is the sum of the squared weighted residuals.

/// What the fit evaluates. `Err` is a candidate whose residuals cannot be computed (its
/// landing failed).
pub trait Residuals {
    /// The residuals at `x`, the base of an iteration, which also fixes what the residuals of
    /// the iteration's other candidates leave out (set to 0).
    fn rebase(&mut self, x: &[f64]) -> Result<Vec<f64>, String>;
    /// The residual vectors of a batch of candidates, in order, as of the last `rebase`.
    fn eval(&mut self, xs: &[Vec<f64>]) -> Vec<Result<Vec<f64>, String>>;
}

/// Options of the iteration.
#[derive(Clone, Copy, Debug)]
pub struct LmOptions {
    /// Most iterations (Jacobians).
    pub max_iterations: usize,
    /// Relative finite-difference step: h_j = rel_step max(|x_j|, typical_j).
    pub rel_step: f64,
    /// Stop when an accepted step lowers the cost by less than this fraction.
    pub ftol: f64,
    /// Stop when an accepted step moves every key by less than this fraction of its size.
    pub xtol: f64,
}

/// One parameter: its start, bounds and typical size (for the difference step and `xtol`).
#[derive(Clone, Copy, Debug)]
pub struct Param {
    /// Starting value.
    pub initial: f64,
    /// Lower bound (may be -inf).
    pub min: f64,
    /// Upper bound (may be inf).
    pub max: f64,
    /// Typical size: where the value is 0, its difference step is `rel_step` times this.
    pub typical: f64,
}

/// Why the iteration stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// The cost fell by less than `ftol`.
    CostConverged,
    /// The step fell below `xtol`.
    StepConverged,
    /// The cost is zero to rounding.
    ZeroCost,
    /// No damping found a lower cost.
    NoDescent,
    /// `max_iterations` ran out.
    MaxIterations,
}

impl Stop {
    /// The name in fit.json.
    pub fn as_str(self) -> &'static str {
        match self {
            Stop::CostConverged => "cost_converged",
            Stop::StepConverged => "step_converged",
            Stop::ZeroCost => "zero_cost",
            Stop::NoDescent => "no_descent",
            Stop::MaxIterations => "max_iterations",
        }
    }

    /// Whether the fit converged (every reason but the iteration limit).
    pub fn converged(self) -> bool {
        self != Stop::MaxIterations
    }
}

/// The result of a fit.
#[derive(Clone, Debug)]
pub struct LmResult {
    /// The fitted parameters.
    pub x: Vec<f64>,
    /// The residuals at `x`.
    pub residuals: Vec<f64>,
    /// The Jacobian at `x`, by rows (one per residual, p columns).
    pub jacobian: Vec<Vec<f64>>,
    /// The cost at the start and after each iteration.
    pub cost_history: Vec<f64>,
    /// Iterations taken (Jacobians computed before the final one).
    pub iterations: usize,
    /// Candidates evaluated.
    pub evaluations: usize,
    /// Why it stopped.
    pub stop: Stop,
}

impl LmResult {
    /// The sum of squared residuals at `x`.
    pub fn cost(&self) -> f64 {
        sum_sq(&self.residuals)
    }
}

fn sum_sq(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum()
}

/// Minimises the sum of squared residuals over `params` (bounds projected).
pub fn minimise(params: &[Param], opts: LmOptions, f: &mut dyn Residuals) -> Result<LmResult, String> {
    let p = params.len();
    let clamp = |x: &mut [f64]| {
        for (v, q) in x.iter_mut().zip(params) {
            *v = v.clamp(q.min, q.max);
        }
    };
    let mut x: Vec<f64> = params.iter().map(|q| q.initial).collect();
    clamp(&mut x);
    let mut evaluations = 1;
    let mut r = f.rebase(&x).map_err(|e| format!("at the initial values: {e}"))?;
    let mut cost = sum_sq(&r);
    let mut cost_history = vec![cost];
    let mut mu = 1e-3;
    let mut iterations = 0;
    let mut jac_at_x = None;
    let stop = loop {
        if cost <= f64::MIN_POSITIVE {
            break Stop::ZeroCost;
        }
        if iterations == opts.max_iterations {
            break Stop::MaxIterations;
        }
        iterations += 1;
        let jac = jacobian(params, opts, &x, &r, f, &mut evaluations)?;
        let (a, g) = normal_equations(&jac, &r, p);
        let mut outcome = None;
        // mu grows by 100 per round where no damping lowers the cost: 1e12 is a step of ~1e-12
        // of the gradient's, past which nothing is left to find.
        while outcome.is_none() && mu < 1e12 {
            let mus = [mu / 10.0, mu, mu * 10.0];
            let trials: Vec<Vec<f64>> = mus
                .iter()
                .map(|&m| {
                    let d = damped_step(&a, &g, m).unwrap_or_else(|| vec![0.0; p]);
                    let mut xn: Vec<f64> = x.iter().zip(&d).map(|(a, b)| a + b).collect();
                    clamp(&mut xn);
                    xn
                })
                .collect();
            evaluations += trials.len();
            let results = f.eval(&trials);
            let best = results
                .into_iter()
                .enumerate()
                .filter_map(|(i, res)| res.ok().map(|rn| (i, sum_sq(&rn))))
                .filter(|(_, c)| c.is_finite() && *c < cost)
                .min_by(|a, b| a.1.total_cmp(&b.1));
            match best {
                Some((i, c)) => outcome = Some((trials[i].clone(), c, mus[i])),
                None => mu *= 100.0,
            }
        }
        let Some((xn, cn, m)) = outcome else {
            jac_at_x = Some(jac);
            break Stop::NoDescent;
        };
        let moved =
            xn.iter().zip(&x).zip(params).map(|((a, b), q)| (a - b).abs() / b.abs().max(q.typical)).fold(0.0, f64::max);
        let fell = (cost - cn) / cost;
        // The new base fixes the next iteration's mask: its cost under that mask.
        evaluations += 1;
        r = f.rebase(&xn)?;
        (x, cost, mu) = (xn, sum_sq(&r), m.max(1e-12));
        cost_history.push(cost);
        if fell < opts.ftol {
            break Stop::CostConverged;
        }
        if moved < opts.xtol {
            break Stop::StepConverged;
        }
    };
    let jacobian = match jac_at_x {
        Some(j) => j,
        None => jacobian(params, opts, &x, &r, f, &mut evaluations)?,
    };
    Ok(LmResult { x, residuals: r, jacobian, cost_history, iterations, evaluations, stop })
}

/// Forward differences at `x` (residuals `r`), every column in one batch; a step that would
/// leave the bounds is taken backwards.
fn jacobian(
    params: &[Param],
    opts: LmOptions,
    x: &[f64],
    r: &[f64],
    f: &mut dyn Residuals,
    evaluations: &mut usize,
) -> Result<Vec<Vec<f64>>, String> {
    let steps: Vec<f64> = x
        .iter()
        .zip(params)
        .map(|(&v, q)| {
            let h = opts.rel_step * v.abs().max(q.typical);
            if v + h > q.max { -h } else { h }
        })
        .collect();
    let candidates: Vec<Vec<f64>> = (0..x.len())
        .map(|j| {
            let mut c = x.to_vec();
            c[j] += steps[j];
            c
        })
        .collect();
    *evaluations += candidates.len();
    let mut jac = vec![vec![0.0; x.len()]; r.len()];
    for (j, res) in f.eval(&candidates).into_iter().enumerate() {
        let rj = res.map_err(|e| format!("in the finite difference of key {}: {e}", j + 1))?;
        for (row, (a, b)) in jac.iter_mut().zip(rj.iter().zip(r)) {
            row[j] = (a - b) / steps[j];
        }
    }
    Ok(jac)
}

/// JᵀJ and Jᵀr.
fn normal_equations(jac: &[Vec<f64>], r: &[f64], p: usize) -> (Vec<Vec<f64>>, Vec<f64>) {
    let mut a = vec![vec![0.0; p]; p];
    let mut g = vec![0.0; p];
    for (row, &ri) in jac.iter().zip(r) {
        for i in 0..p {
            g[i] += row[i] * ri;
            for j in 0..p {
                a[i][j] += row[i] * row[j];
            }
        }
    }
    (a, g)
}

/// The step -(A + mu diag A)^-1 g; `None` if the system is not positive definite.
fn damped_step(a: &[Vec<f64>], g: &[f64], mu: f64) -> Option<Vec<f64>> {
    let p = g.len();
    // A key that moves no residual has a zero diagonal: a floor keeps the system solvable.
    let floor = 1e-12 * a.iter().enumerate().map(|(i, row)| row[i]).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
    let mut m = a.to_vec();
    for (i, row) in m.iter_mut().enumerate() {
        row[i] += mu * a[i][i].max(floor);
    }
    let l = cholesky(&m)?;
    let neg: Vec<f64> = g.iter().map(|v| -v).collect();
    Some(cholesky_solve(&l, &neg, p))
}

/// The lower Cholesky factor of the symmetric matrix `m`, or `None` if it is not positive
/// definite.
pub fn cholesky(m: &[Vec<f64>]) -> Option<Vec<Vec<f64>>> {
    let p = m.len();
    let mut l = vec![vec![0.0; p]; p];
    for i in 0..p {
        for j in 0..=i {
            let s: f64 = m[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<f64>();
            if i == j {
                if s.is_nan() || s <= 0.0 {
                    return None;
                }
                l[i][i] = s.sqrt();
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    Some(l)
}

fn cholesky_solve(l: &[Vec<f64>], b: &[f64], p: usize) -> Vec<f64> {
    let mut y = vec![0.0; p];
    for i in 0..p {
        y[i] = (b[i] - (0..i).map(|k| l[i][k] * y[k]).sum::<f64>()) / l[i][i];
    }
    let mut x = vec![0.0; p];
    for i in (0..p).rev() {
        x[i] = (y[i] - (i + 1..p).map(|k| l[k][i] * x[k]).sum::<f64>()) / l[i][i];
    }
    x
}

/// The inverse of the symmetric positive definite `m`, or `None`.
pub fn spd_inverse(m: &[Vec<f64>]) -> Option<Vec<Vec<f64>>> {
    let p = m.len();
    let l = cholesky(m)?;
    let cols: Vec<Vec<f64>> = (0..p)
        .map(|j| {
            let e: Vec<f64> = (0..p).map(|i| f64::from(u8::from(i == j))).collect();
            cholesky_solve(&l, &e, p)
        })
        .collect();
    Some((0..p).map(|i| (0..p).map(|j| cols[j][i]).collect()).collect())
}

/// JᵀJ of a Jacobian by rows.
pub fn gram(jac: &[Vec<f64>], p: usize) -> Vec<Vec<f64>> {
    normal_equations(jac, &vec![0.0; jac.len()], p).0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An exponential decay y = a exp(-b t) recovered from exact data, with a bound that does
    /// not bind and one that does.
    #[test]
    fn recovers_an_exponential_and_respects_bounds() {
        let t: Vec<f64> = (0..30).map(|i| i as f64 * 0.1).collect();
        let data: Vec<f64> = t.iter().map(|t| 2.0 * (-1.3 * t).exp()).collect();
        struct Decay(Vec<f64>, Vec<f64>);
        impl Residuals for Decay {
            fn rebase(&mut self, x: &[f64]) -> Result<Vec<f64>, String> {
                self.eval(&[x.to_vec()]).remove(0)
            }
            fn eval(&mut self, xs: &[Vec<f64>]) -> Vec<Result<Vec<f64>, String>> {
                let (t, data) = (&self.0, &self.1);
                xs.iter().map(|x| Ok(t.iter().zip(data).map(|(t, d)| x[0] * (-x[1] * t).exp() - d).collect())).collect()
            }
        }
        let mut eval = Decay(t, data);
        let opts = LmOptions { max_iterations: 100, rel_step: 1e-7, ftol: 1e-14, xtol: 1e-12 };
        let params = [
            Param { initial: 1.0, min: 0.0, max: 10.0, typical: 1.0 },
            Param { initial: 0.5, min: 0.0, max: 10.0, typical: 1.0 },
        ];
        let fit = minimise(&params, opts, &mut eval).unwrap();
        assert!((fit.x[0] - 2.0).abs() < 1e-6 && (fit.x[1] - 1.3).abs() < 1e-6, "{:?}", fit.x);
        assert!(fit.cost_history.windows(2).all(|w| w[1] < w[0]));
        let bounded = [params[0], Param { max: 1.0, ..params[1] }];
        let fit = minimise(&bounded, opts, &mut eval).unwrap();
        assert_eq!(fit.x[1], 1.0, "held at its upper bound");
    }

    #[test]
    fn inverse_of_a_small_spd_matrix() {
        let m = vec![vec![4.0, 1.0], vec![1.0, 3.0]];
        let inv = spd_inverse(&m).unwrap();
        let det = 11.0;
        assert!((inv[0][0] - 3.0 / det).abs() < 1e-15 && (inv[0][1] + 1.0 / det).abs() < 1e-15);
        assert!(spd_inverse(&[vec![1.0, 1.0], vec![1.0, 1.0]]).is_none());
    }
}
