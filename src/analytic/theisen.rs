//! Theisen's simplified system: upper mass, massless lower mass, quadratic damper in
//! series with a linear tire, constant lift parameter K1. Dimensionless, eqs. (28)-(30):
//!
//! ```text
//! (u1' - u')² = u,   u1'' = -u - K1,   u = u1 = 0, u' = u1' = u0' at θ = 0
//! ```
//!
//! Integrated numerically in the smooth variables of eqs. (34)-(39): `u = ξ²`, `dθ = 2ξ dx`,
//! `ξ'' + ξ' + 2K1 ξ + 2ξ³ = 0` (eq. 37), `ξ(0) = 0`, `ξ'(0) = u0'` (eq. 39), with
//! `u' = dξ/dx` (eq. 38) and `u1' = u' + √u = ξ' + ξ` (eq. 31). K1 = 0 is NACA 1154 eq. (21).
//!
//! The closed forms of the "equivalent nonlinearization" (thesis pp. 29-34) are in `equivalent`.

use super::driver::run_dopri5;
/// Eq. (37) in first-order form with the physical quantities as quadratures, independent
/// variable x: state `[ξ, ξ', θ, u1, u1', I]` with `dθ/dx = 2ξ` (eq. 36b), `du1/dx = 2ξ(ξ' + ξ)`,
/// `du1'/dx = -2ξ(ξ² + K1)` (eq. 29) and `I = ∫u^{3/2}dθ`, `dI/dx = 2ξ⁴`. Theisen eqs. (31)-(39).
pub fn rhs(k1: f64, y: &[f64; 6]) -> [f64; 6] {
    let (xi, p) = (y[0], y[1]);
    let xi2 = xi * xi;
    [p, -p - 2.0 * k1 * xi - 2.0 * xi2 * xi, 2.0 * xi, 2.0 * xi * (p + xi), -2.0 * xi * (xi2 + k1), 2.0 * xi2 * xi2]
}

/// Settings of the numerical solution.
#[derive(Clone, Copy, Debug)]
pub struct TheisenOptions {
    /// Relative tolerance of the Dormand-Prince stepper.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Stop at this θ when compression has not ended.
    pub theta_max: f64,
    /// Stop at this x (for K1 > 0 and λ < 2K, θ tends to a finite limit as x → ∞).
    pub x_max: f64,
    /// Stop as soon as `never_ends` certifies that compression never ends.
    pub certify: bool,
}

impl Default for TheisenOptions {
    fn default() -> Self {
        TheisenOptions { rtol: 1e-11, atol: 1e-14, theta_max: 1e3, x_max: 1e6, certify: false }
    }
}

/// A sufficient condition, on one state `[ξ, ξ', ..]` of eq. (37) with `0 <= K1 < 1/8`, for
/// neither u1' nor ξ ever to reach 0 again. `E = ξ'²/2 + K1ξ² + ξ⁴/2` has `dE/dx = -ξ'²`; on the
/// line `ξ' = -ξ/2` the field gives `d(ξ' + ξ/2)/dx = ξ(1/4 - 2K1 - 2ξ²) > 0` while
/// `ξ² < s = 1/8 - K1`. So `{ξ > 0, ξ' > -ξ/2, E < K1 s + s²/2}` is invariant, and in it
/// `u1' = ξ' + ξ > ξ/2 > 0` (eq. 31). Derived here from Theisen eqs. (31)-(39).
pub fn never_ends(k1: f64, y: &[f64]) -> bool {
    let (xi, p) = (y[0], y[1]);
    let s = 0.125 - k1;
    if !(s > 0.0 && xi > 0.0) {
        return false;
    }
    let e = 0.5 * p * p + k1 * xi * xi + 0.5 * xi.powi(4);
    p + 0.5 * xi > 0.0 && e < k1 * s + 0.5 * s * s
}

/// Results of one numerical solution of eqs. (28)-(29).
#[derive(Clone, Debug)]
pub struct TheisenSolution {
    /// u0'.
    pub u0p: f64,
    /// K1.
    pub k1: f64,
    /// u_m, max lower-mass displacement (ξ' = 0).
    pub u_m: f64,
    /// θ at u_m.
    pub theta_u_m: f64,
    /// θ where u1' = 0 (upper mass at rest) and u1 there (u1,max); `None` if never.
    pub rest: Option<(f64, f64)>,
    /// End of compression (ξ = 0 again, x > 0): (θ_end, u1(end), u1'(end)); `None` if not reached.
    pub end: Option<(f64, f64, f64)>,
    /// u at the requested sample times, `(θ, u)`; NaN where not reached.
    pub samples: Vec<(f64, f64)>,
    /// Max relative drift of ½u1'² + ½u² + K1 u1 + ∫u^{3/2}dθ from ½u0'² (Theisen, case VC10).
    pub energy_drift: f64,
    /// Max |u1' - (ξ' + ξ)| between the integrated u1' and eq. (31).
    pub consistency: f64,
    /// θ and u1' where the run stopped.
    pub last: (f64, f64),
    /// Whether the run stopped because `never_ends` held (only with `TheisenOptions::certify`).
    pub no_end_certified: bool,
}

/// Integrate eq. (37) with the adaptive Dormand-Prince stepper and locate on the dense output:
/// u max (ξ' = 0), u1' = 0, end of compression (ξ = 0, x > 0) and u at the sample θs (sorted).
/// Theisen eqs. (28)-(39) [R✓]; invariant of VC10.
pub fn solve(u0p: f64, k1: f64, samples: &[f64], opts: &TheisenOptions) -> TheisenSolution {
    let y0 = [0.0, u0p, 0.0, 0.0, u0p, 0.0];
    let e0 = 0.5 * u0p * u0p;
    let energy = |y: &[f64; 6]| (0.5 * y[4] * y[4] + 0.5 * y[0].powi(4) + k1 * y[3] + y[5] - e0).abs() / e0;
    let mut sol = TheisenSolution {
        u0p,
        k1,
        u_m: f64::NAN,
        theta_u_m: f64::NAN,
        rest: None,
        end: None,
        samples: samples.iter().map(|&t| (t, f64::NAN)).collect(),
        energy_drift: 0.0,
        consistency: 0.0,
        last: (0.0, u0p),
        no_end_certified: false,
    };
    let mut next_sample = 0;
    let mut sys = |_x: f64, y: &[f64; 6]| rhs(k1, y);
    let h0 = 1e-3 / (1.0 + u0p);
    run_dopri5(&mut sys, 0.0, y0, h0, opts.rtol, [opts.atol; 6], opts.x_max, usize::MAX, |s| {
        if sol.u_m.is_nan()
            && let Some((_, y)) = s.falling_root(|y| y[1])
        {
            sol.u_m = y[0] * y[0];
            sol.theta_u_m = y[2];
        }
        if sol.rest.is_none() {
            sol.rest = s.falling_root(|y| y[4]).map(|(_, y)| (y[2], y[3]));
        }
        let end = s.falling_root(|y| y[0]);
        while next_sample < samples.len() {
            let ts = samples[next_sample];
            let hit = s.falling_root(|y| ts - y[2]);
            let Some((_, y)) = hit else { break };
            if end.is_some_and(|(_, ye)| ye[2] < ts) {
                break;
            }
            sol.samples[next_sample].1 = y[0] * y[0];
            next_sample += 1;
        }
        sol.consistency = sol.consistency.max((s.y1[4] - s.y1[1] - s.y1[0]).abs());
        if let Some((_, y)) = end {
            sol.energy_drift = sol.energy_drift.max(energy(&y));
            sol.end = Some((y[2], y[3], y[4]));
            sol.last = (y[2], y[4]);
            return true;
        }
        sol.energy_drift = sol.energy_drift.max(energy(s.y1));
        sol.last = (s.y1[2], s.y1[4]);
        if opts.certify && never_ends(k1, s.y1) {
            sol.no_end_certified = true;
            return true;
        }
        s.y1[2] >= opts.theta_max
    });
    sol
}

/// Bisect for the u0' below which compression never ends (no rebound; Theisen, case VC2, thesis pp. 38-39:
/// "the exact (RK) model with K1 = 0 does not rebound for u0' below a threshold"), between `lo`
/// (no end) and `hi` (end), to a bracket narrower than `tol`; returns `(below, above)`. Each
/// trial stops at the end of compression or at the `never_ends` certificate. Needs K1 < 1/8.
pub fn no_rebound_threshold(k1: f64, lo: f64, hi: f64, tol: f64) -> (f64, f64) {
    let opts = TheisenOptions { certify: true, ..TheisenOptions::default() };
    let ends = |u: f64| {
        let s = solve(u, k1, &[], &opts);
        assert!(s.end.is_some() || s.no_end_certified, "u0' = {u}: undecided");
        s.end.is_some()
    };
    assert!(!ends(lo) && ends(hi), "[{lo}, {hi}] does not bracket the threshold");
    let (mut below, mut above) = (lo, hi);
    while above - below > tol {
        let mid = 0.5 * (below + above);
        if ends(mid) { above = mid } else { below = mid }
    }
    (below, above)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytic::elliptic::ellip_k;
    use crate::analytic::equivalent::{EquivalentSolution, M, b9_u_m};
    use std::f64::consts::PI;

    const K1_NINTH: f64 = 1.0 / 9.0;

    /// K1 = 1/9: the numerical solution of eq. (37) reproduces every closed form of thesis pp. 31-34.
    #[test]
    fn exact_case_matches_closed_forms() {
        let thetas = [0.1, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.1];
        for u in [0.8, 1.0, 2.39, 5.0, 10.0, 30.0] {
            let cf = EquivalentSolution::exact_k1_ninth(u);
            assert!(cf.reaches_end());
            let n = solve(u, K1_NINTH, &thetas, &TheisenOptions::default());
            let (te, u1e, u1pe) = n.end.expect("ends");
            let close = |a: f64, b: f64, what: &str| {
                assert!((a - b).abs() < 1e-8 * (1.0 + b.abs()), "u0' {u} {what}: {a} vs {b}")
            };
            close(te, PI, "θ_end");
            close(u1e, cf.u1_end(), "u1(end)");
            close(u1pe, cf.u1p_end(), "u1'(end)");
            close(n.u_m, cf.peak().1, "u_m");
            close(n.theta_u_m, cf.peak().0, "θ(u_m)");
            close(n.rest.unwrap().0, cf.theta_rest().unwrap(), "θ(u1' = 0)");
            for &(t, un) in &n.samples {
                close(un, cf.u(t), "u(θ)");
            }
            assert!(n.energy_drift < 1e-9 && n.consistency < 1e-12);
        }
    }

    /// VC3 numbers: the analytic solution with H(B8, B9) is within 2 % (peak) and 5 % (θ_end)
    /// of the exact one for u0' >= 2; the (B9) estimate itself underestimates u_m.
    #[test]
    fn equivalent_nonlinearization_accuracy() {
        for u in [2.0, 2.39, 3.0, 5.0, 10.0, 20.0] {
            let n = solve(u, 0.0, &[], &TheisenOptions::default());
            let a = EquivalentSolution::from_b9(u).unwrap();
            assert!((a.peak().1 / n.u_m - 1.0).abs() < 0.02, "u0' {u}");
            assert!((a.theta_end() / n.end.unwrap().0 - 1.0).abs() < 0.05, "u0' {u}");
            assert!(b9_u_m(u).unwrap() < n.u_m);
        }
    }

    /// No rebound below the threshold for K1 = 0; with K1 = 1/9 ends iff λ > 2K.
    #[test]
    fn no_rebound_regimes() {
        let (b, a) = no_rebound_threshold(0.0, 1.0, 2.0, 1e-7);
        assert!(b > 1.42710 && a < 1.42712, "{b} {a}");
        let o = TheisenOptions::default();
        let slow = solve(1.0, 0.0, &[], &o);
        assert!(slow.end.is_none() && slow.rest.is_none() && slow.last.0 >= o.theta_max);
        // u1' ~ 1/θ on the slow manifold.
        assert!((slow.last.1 * slow.last.0 - 1.0).abs() < 0.05, "{:?}", slow.last);
        let cert = TheisenOptions { certify: true, ..o };
        let u_crit = 2.0 * ellip_k(M).powi(2) / 9.0;
        let below = solve(u_crit * 0.98, K1_NINTH, &[], &cert);
        assert!(below.end.is_none() && below.no_end_certified);
        assert!(solve(u_crit * 1.02, K1_NINTH, &[], &cert).end.is_some());
        assert!(!EquivalentSolution::exact_k1_ninth(u_crit * 0.98).reaches_end());
    }
}
