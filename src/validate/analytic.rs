//! Validation rows of the closed forms of `analytic`: Theisen's closed forms and approximations
//! against the numerical solution of his system (Theisen's cases VC1, VC3, VC4, VC10, VC11), and
//! NACA 1154's generalized solution (NACA Report 1154 case V3: the report's RK4, invariants, the
//! rest threshold).
//! Every expected and computed value is computed here; none is a stored engine result.

use super::check::{Check, Tolerance};
use crate::analytic::elliptic::{ellip_e, ellip_k, integral_of_e, jacobi};
use crate::analytic::equivalent::{
    EquivalentSolution, b7_u_m, b9_minimum, b9_u_m, b9_u0p, energy_ratio, equal_energy_h,
};
use crate::analytic::generalized::{AdaptiveOptions, generalized_solution, rest_threshold, solve_adaptive, solve_rk4};
use crate::analytic::theisen::{self, TheisenOptions};
use crate::solver::ode::find_root;
use std::f64::consts::PI;

const T: &str = "Theisen 1956";
const N: &str = "NACA Rep. 1154";

/// Every analytic-module validation row: Theisen's VC1, VC3, VC4, VC10, VC11 and NACA Report 1154's V3.
pub fn checks() -> Vec<Check> {
    let mut c = Vec::new();
    theisen_vc1(&mut c, &[1.0, 2.0, 2.39, 5.0, 10.0]);
    theisen_vc3(&mut c, &[2.0, 2.39, 5.0, 10.0]);
    theisen_vc4(&mut c);
    theisen_vc11(&mut c);
    naca_v3(&mut c, &[2.39, 2.57]);
    naca_v3_threshold(&mut c);
    c
}

fn rel(case: &str, q: &str, expected: f64, src: &str, computed: f64, tol: f64) -> Check {
    Check::value(case, q, expected, src, computed, Tolerance::Relative(tol))
}

/// VC1 (and VC10 on the same runs): K1 = 1/9, where the closed form is exact (H = 1).
pub(crate) fn theisen_vc1(c: &mut Vec<Check>, u0ps: &[f64]) {
    let case = "Theisen VC1";
    let k1 = 1.0 / 9.0;
    let thetas = [0.5, 1.0, 2.0, 3.0];
    let two_k = 2.0 * ellip_k(crate::analytic::equivalent::M);
    for &u in u0ps {
        let cf = EquivalentSolution::exact_k1_ninth(u);
        if !cf.reaches_end() {
            // λ <= 2K: the closed form tends to ξ = 0 only as x → ∞; so must the exact solution.
            let o = TheisenOptions { certify: true, ..TheisenOptions::default() };
            let n = theisen::solve(u, k1, &[], &o);
            let q = format!(
                "u0'={u}: λ={:.4} <= 2K={two_k:.4}, closed-form end rows skipped; no end numerically",
                cf.lambda
            );
            c.push(Check::finding(
                case,
                &q,
                &format!("{T} pp. 31-34 (end needs λ > 2K)"),
                n.end.is_none() && n.no_end_certified,
            ));
            continue;
        }
        let n = theisen::solve(u, k1, &thetas, &TheisenOptions::default());
        let tag = format!("u0'={u} (λ={:.4} > 2K={two_k:.4})", cf.lambda);
        let (te, u1e, u1pe) = n.end.unwrap_or((f64::NAN, f64::NAN, f64::NAN));
        c.push(rel(
            case,
            &format!("θ_end (ξ = 0 again), {tag}"),
            PI,
            &format!("{T} eq. (45) at v = 2K: θ_end = π/H, H = 1"),
            te,
            1e-5,
        ));
        c.push(rel(
            case,
            &format!("u1'(θ_end), {tag}"),
            cf.u1p_end(),
            &format!("{T} pp. 31-34 from eq. (50): -u0'(1-2K/λ)²"),
            u1pe,
            1e-5,
        ));
        c.push(rel(
            case,
            &format!("u1(θ_end) = max stroke, {tag}"),
            cf.u1_end(),
            &format!("{T} pp. 31-34 from eq. (51b): (2π/H)√(u0'/2H)(1/K-1/λ)"),
            u1e,
            1e-5,
        ));
        for &(th, un) in &n.samples {
            c.push(rel(case, &format!("u(θ={th}), {tag}"), cf.u(th), &format!("{T} eqs. (46)-(47)"), un, 1e-5));
        }
        let (tp, up) = cf.peak();
        c.push(rel(
            case,
            &format!("u_m, {tag}"),
            up,
            &format!("{T} pp. 31-34 peak (λ-v)cn v = sn v dn v, eq. (44)"),
            n.u_m,
            1e-5,
        ));
        c.push(rel(case, &format!("θ at u_m, {tag}"), tp, &format!("{T} eq. (45) at the peak"), n.theta_u_m, 1e-5));
        let tr = cf.theta_rest().unwrap_or(f64::NAN);
        c.push(rel(
            case,
            &format!("θ at u1' = 0, {tag}"),
            tr,
            &format!("{T} root of eq. (50)"),
            n.rest.map_or(f64::NAN, |r| r.0),
            1e-5,
        ));
        c.push(Check::value(
            "Theisen VC10",
            &format!("energy drift, K1=1/9, u0'={u}"),
            0.0,
            &format!("{T} energy identity of the dimensionless system"),
            n.energy_drift,
            Tolerance::Absolute(1e-6),
        ));
    }
}

/// VC3 (K1 = 0): the equivalent nonlinearization with H from (B8)-(B9) against the exact
/// solution, in the thesis's range of validity u0' >= 2.
pub(crate) fn theisen_vc3(c: &mut Vec<Check>, u0ps: &[f64]) {
    let case = "Theisen VC3";
    let mut b9_errors = Vec::new();
    for &u in u0ps {
        let n = theisen::solve(u, 0.0, &[], &TheisenOptions::default());
        let an = EquivalentSolution::from_b9(u);
        let um_b9 = b9_u_m(u).unwrap_or(f64::NAN);
        let (_, um_an) = an.map_or((f64::NAN, f64::NAN), |a| a.peak());
        let src = format!("{T} VC3: 'good' for u0' >= 2 (thesis p. 41); u_m 2 %, times 5 %");
        c.push(rel(
            case,
            &format!("u_m, peak of eq. (46) with H(B8,B9), vs exact, u0'={u} (valid u0'>=2)"),
            n.u_m,
            &src,
            um_an,
            0.02,
        ));
        let te = an.map_or(f64::NAN, |a| a.theta_end());
        c.push(rel(
            case,
            &format!("θ_end = π/H(B8,B9) vs exact, u0'={u} (valid u0'>=2)"),
            n.end.map_or(f64::NAN, |e| e.0),
            &src,
            te,
            0.05,
        ));
        c.push(rel(
            case,
            &format!("(B7) at H(B8) reproduces (B9) u_m, u0'={u}"),
            um_b9,
            &format!("{T} App. B eqs. (B7)-(B9)"),
            b7_u_m(u, equal_energy_h(um_b9, 0.0)),
            1e-9,
        ));
        if u >= 5.0 {
            c.push(rel(case, &format!("u_m from (B9) vs exact, u0'={u}"), n.u_m, &src, um_b9, 0.02));
        }
        c.push(Check::value(
            "Theisen VC10",
            &format!("energy drift, K1=0, u0'={u}"),
            0.0,
            &format!("{T} energy identity of the dimensionless system"),
            n.energy_drift,
            Tolerance::Absolute(1e-6),
        ));
        b9_errors.push((um_b9 / n.u_m - 1.0).abs());
    }
    let grows = b9_errors.windows(2).all(|w| w[0] > w[1]);
    let q = format!(
        "(B9) u_m error grows as u0' falls ({})",
        b9_errors.iter().map(|e| format!("{:.2}%", 100.0 * e)).collect::<Vec<_>>().join(", ")
    );
    c.push(Check::finding(
        case,
        &q,
        &format!("{T} App. B ('its error against the exact u_m grows as u0' falls')"),
        grows,
    ));
    let (u_min, um_min) = b9_minimum();
    let is_min = b9_u0p(um_min * 0.9) > u_min && b9_u0p(um_min * 1.1) > u_min && b9_u_m(u_min - 1e-3).is_none();
    let q = format!("(B9) has a minimum u0'={u_min:.6} at u_m={um_min:.6}; no solution below it");
    c.push(Check::finding(case, &q, &format!("{T} App. B, pp. 59-60"), is_min));
}

/// VC4: the energy share r = 2/(9 u_m) (eq. 52) flags the analytic solution below u0' ≈ 2.
pub(crate) fn theisen_vc4(c: &mut Vec<Check>) {
    let case = "Theisen VC4";
    let o = TheisenOptions::default();
    let r_exact = |u: f64| energy_ratio(theisen::solve(u, 0.0, &[], &o).u_m);
    let src = format!("{T} eq. (52) (thesis p. 39: r > ~1/5 ⇔ u0' < 2)");
    for u in [1.0, 1.5] {
        c.push(Check::finding(
            case,
            &format!("u0'={u} (< 2): r = {:.4} > 0.2, analytic flagged", r_exact(u)),
            &src,
            r_exact(u) > 0.2,
        ));
    }
    for u in [2.39, 5.0, 10.0] {
        c.push(Check::finding(
            case,
            &format!("u0'={u}: r = {:.4} < 0.2, analytic trusted", r_exact(u)),
            &src,
            r_exact(u) < 0.2,
        ));
    }
    let (a, b) = (1.5, 3.0);
    let g = |f: f64| r_exact(a + f * (b - a)) - 0.2;
    let cross = a + find_root(g, g(0.0), g(1.0)) * (b - a);
    c.push(Check::value(case, "u0' where r(exact u_m) = 0.2", 2.0, &src, cross, Tolerance::Absolute(0.1)));
}

/// VC11: the elliptic kernel at k² = ½.
pub(crate) fn theisen_vc11(c: &mut Vec<Check>) {
    let case = "Theisen VC11";
    let (k, e) = (ellip_k(0.5), ellip_e(0.5));
    c.push(Check::value(
        case,
        "K(k²=½)",
        1.8541,
        &format!("{T} eq. (B3), printed 1.8541"),
        k,
        Tolerance::Absolute(5e-5),
    ));
    c.push(rel(case, "sd²(K, k²=½)", 2.0, &format!("{T} eq. (B6): sd²K = 1/k'²"), jacobi(k, 0.5).sd().powi(2), 1e-7));
    c.push(rel(
        case,
        "∫₀^{2K} E(am v) dv (quadrature)",
        2.0 * k * e,
        &format!("{T} eq. (51c)/fig. 4; identity 2K·E(½)"),
        integral_of_e(2.0 * k, 0.5),
        1e-7,
    ));
}

/// V3: the report's RK4 against the converged solution, the invariants, and the same system
/// solved in Theisen's ξ-x variables.
pub(crate) fn naca_v3(c: &mut Vec<Check>, u0ps: &[f64]) {
    let case = "NACA 1154 V3";
    for &u in u0ps {
        let ad = generalized_solution(u);
        let rk = solve_rk4(u, 0.08, 1e3);
        let src = format!("{N} App. A (A32), V3: RK4 at Δθ = 0.08 within 0.1 % on the peaks");
        c.push(rel(case, &format!("u2,max, RK4 Δθ=0.08 vs DP5 rtol 1e-11, u0'={u}"), ad.u2_max, &src, rk.u2_max, 1e-3));
        let (u1a, u1r) = (ad.rest.map_or(f64::NAN, |r| r.u1_max), rk.rest.map_or(f64::NAN, |r| r.u1_max));
        c.push(rel(case, &format!("u1,max, RK4 Δθ=0.08 vs DP5 rtol 1e-11, u0'={u}"), u1a, &src, u1r, 1e-3));
        let loose = solve_adaptive(u, &AdaptiveOptions { rtol: 1e-9, ..AdaptiveOptions::default() });
        c.push(rel(
            case,
            &format!("u1,max converged (DP5 rtol 1e-9 vs 1e-11), u0'={u}"),
            u1a,
            &format!("{N} V3 (tolerance 0.5 %)"),
            loose.rest.map_or(f64::NAN, |r| r.u1_max),
            1e-7,
        ));
        c.push(Check::value(
            case,
            &format!("energy drift u0'²/2 = w²/2+u2²/2+∫u2^1.5dθ, u0'={u}"),
            0.0,
            &format!("{N} V3 invariant"),
            ad.energy_drift,
            Tolerance::Absolute(1e-6),
        ));
        let (eg, egd) = ad.rest.map_or((f64::NAN, f64::NAN), |r| (r.eta_g, r.eta_g_direct));
        c.push(rel(
            case,
            &format!("η_g = ∫u2 du1/(u2max u1max) vs u0'²/(2 u2max u1max), u0'={u}"),
            eg,
            &format!("{N} generalized solution, effectiveness identity"),
            egd,
            1e-6,
        ));
        let th = theisen::solve(u, 0.0, &[], &TheisenOptions::default());
        let src = format!("{T} eqs. (28)-(39) with K1 = 0 ≡ {N} eq. (21)");
        let (te, u1e, _) = th.end.unwrap_or((f64::NAN, f64::NAN, f64::NAN));
        c.push(rel(case, &format!("u2,max in θ vs ξ-x variables, u0'={u}"), th.u_m, &src, ad.u2_max, 1e-8));
        c.push(rel(
            case,
            &format!("u1,max in θ vs ξ-x variables, u0'={u}"),
            th.rest.map_or(f64::NAN, |r| r.1),
            &src,
            u1a,
            1e-8,
        ));
        let end = ad.end.map_or((f64::NAN, f64::NAN), |e| (e.theta, e.sigma_max));
        c.push(rel(case, &format!("θ_end (u2 back to 0) in θ vs ξ-x variables, u0'={u}"), te, &src, end.0, 1e-8));
        c.push(rel(case, &format!("σ_max (at u2 = 0) in θ vs ξ-x variables, u0'={u}"), u1e, &src, end.1, 1e-8));
    }
}

/// V3: the u0' below which the upper mass never comes to rest.
pub(crate) fn naca_v3_threshold(c: &mut Vec<Check>) {
    let case = "NACA 1154 V3 threshold";
    let opts = AdaptiveOptions::default();
    let th = rest_threshold(1.3, 1.6, 1e-6, &opts);
    let q = format!("rest threshold u0' (bisection bracket [{:.7}, {:.7}])", th.below, th.above);
    let src = "NACA Rep. 1154, footnote of the generalized solution; 1.43 a computed reference (2 decimals)";
    c.push(Check::value(case, &q, 1.43, src, th.estimate(), Tolerance::Absolute(0.005)));
    let below = th.below - 0.005;
    let s = solve_adaptive(below, &opts);
    let q = format!("u0'={below:.4}: no rest by θ={}, w≈1/(θ+c): u2/w² = {:.4} ≈ 1", opts.theta_max, s.decay_slope);
    c.push(Check::finding(
        case,
        &q,
        &format!("{N} generalized solution, footnote on the rest threshold"),
        s.rest.is_none() && s.end.is_none() && (s.decay_slope - 1.0).abs() < 0.01,
    ));
    let above = th.above + 0.005;
    let s = solve_adaptive(above, &opts);
    let tr = s.rest.map_or(f64::NAN, |r| r.theta);
    let q = format!("u0'={above:.4}: comes to rest at θ = {tr:.4}, compression ends");
    c.push(Check::finding(case, &q, &format!("{N} V3"), tr < 10.0 && s.end.is_some()));
    let (tb, ta) = theisen::no_rebound_threshold(0.0, 1.2, 1.7, 1e-6);
    let q = format!("no-rebound threshold of Theisen K1 = 0, ξ-x variables ([{tb:.7}, {ta:.7}])");
    c.push(Check::value(
        case,
        &q,
        th.estimate(),
        &format!("{T} VC2 (no rebound below a threshold)"),
        0.5 * (tb + ta),
        Tolerance::Absolute(2e-6),
    ));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_checks_pass_quickly() {
        let t = std::time::Instant::now();
        let rows = checks();
        let dt = t.elapsed();
        let failed: Vec<_> = rows.iter().filter(|r| !r.passed()).collect();
        for r in &rows {
            println!(
                "{:<24} {:<90} {:>16.10e} {:>16.10e} {:?}",
                r.case, r.quantity, r.expected, r.computed, r.tolerance
            );
        }
        println!("{} rows, {} failed, {dt:?}", rows.len(), failed.len());
        assert!(failed.is_empty(), "failed: {failed:#?}");
        assert!(rows.len() > 80);
        assert!(dt.as_secs_f64() < 2.0, "checks() took {dt:?}");
        assert!(rows.iter().all(|r| !r.source.is_empty() && !r.case.is_empty()));
    }

    /// A u0' with λ <= 2K takes the skip path, which must itself hold.
    #[test]
    fn vc1_skips_lambda_below_2k() {
        let mut c = Vec::new();
        theisen_vc1(&mut c, &[0.7]);
        assert_eq!(c.len(), 1);
        assert!(c[0].passed() && c[0].quantity.contains("skipped"), "{:?}", c[0]);
    }
}
