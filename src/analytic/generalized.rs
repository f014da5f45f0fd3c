//! The generalized (dimensionless) solution of NACA Report 1154, eq. (21):
//! upper mass on a quadratic orifice damper, massless lower mass (W2 = 0), linear tire through
//! the origin, lift = weight. With `w = u1'` (Appendix A, eqs. A27-A31):
//!
//! ```text
//! u1' = w,   w' = -u2,   u2' = w - √u2,      (u1, w, u2)(0) = (0, u0', 0)
//! ```
//!
//! Two extra quadrature states ride along: `I_s = ∫ u2^{3/2} dθ` (= ∫ u2 dσ, the strut work,
//! since the strut force equals the tire force u2 when W2 = 0 and σ' = u1' - u2' = √u2) and
//! `J_g = ∫ u2 w dθ` (= ∫ u2 du1, the gear work).
//!
//! **Maximum stroke.** σ' = √u2 >= 0, so the stroke σ = u1 - u2 never decreases during the
//! compression stroke; at u1,max (w = 0) the tire is still loaded (u2 > 0) and σ is still
//! growing. The strut velocity and the tire force vanish together when u2 returns to 0 (Theisen:
//! "compression ends when z2 returns to 0"), which is where the reference table takes
//! σ_max ("at tire unload, u2 → 0"). So σ_max = σ(θ_end) with u2(θ_end) = 0, θ_end > 0.
//!
//! **No rest below a threshold.** u2 can return to 0 only after w < 0. For small u0' the state
//! is captured by the slow manifold √u2 ≈ w, w' ≈ -w², so w ~ 1/θ never reaches 0 and u1 grows
//! like ln θ: no finite u1,max, σ_max or θ_end. `rest_threshold`
//! bisects for the threshold (computed: u0' ≈ 1.4271083, against the 1.43 of the reference).

use super::driver::{StepView, run_dopri5, run_rk4};

/// Right-hand side of eq. (21) in first-order form (A29-A31) with the two work integrals:
/// state `[u1, w, u2, I_s, J_g]`. Uses √max(u2, 0) so that a step past the tire unload stays
/// defined. NACA Report 1154 eq. (21), App. A eqs. (A30)-(A31) [RECON-HIGH].
pub fn rhs(y: &[f64; 5]) -> [f64; 5] {
    let (w, u2) = (y[1], y[2]);
    let u2p = u2.max(0.0);
    let r = u2p.sqrt();
    [w, -u2, w - r, u2p * r, u2 * w]
}

/// Start-up series of eq. (21) at small θ (the √u2 start is not Lipschitz), with `a = u0'`:
/// `u2 = aθ - (2/3)√a θ^{3/2} + θ²/6 - θ^{5/2}/(90√a) + O(θ³)`, `w = a - ∫u2`, `u1 = ∫w`, and
/// the leading terms of `I_s` and `J_g`. Derived by matching powers of θ^{1/2} in eq. (21);
/// the first two terms are Theisen's start-up hint.
pub fn series_start(u0p: f64, theta: f64) -> [f64; 5] {
    let (a, t) = (u0p, theta);
    let (sa, st) = (a.sqrt(), theta.sqrt());
    let u2 = a * t - 2.0 / 3.0 * sa * t * st + t * t / 6.0 - t * t * st / (90.0 * sa);
    let w = a - a * t * t / 2.0 + 4.0 / 15.0 * sa * t * t * st - t * t * t / 18.0;
    let u1 = a * t - a * t * t * t / 6.0 + 8.0 / 105.0 * sa * t * t * t * st;
    let is = 0.4 * a * sa * t * t * st - a * t * t * t / 3.0 + 5.0 / 42.0 * sa * t * t * t * st;
    let jg = 0.5 * a * a * t * t - 4.0 / 15.0 * a * sa * t * t * st + a * t * t * t / 18.0;
    [u1, w, u2, is, jg]
}

/// Settings of the adaptive Dormand-Prince run.
#[derive(Clone, Copy, Debug)]
pub struct AdaptiveOptions {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance (all components).
    pub atol: f64,
    /// Give up (upper mass "never comes to rest") at this θ.
    pub theta_max: f64,
    /// Accepted-step limit.
    pub max_steps: usize,
    /// Stop as soon as `never_rests` certifies that w stays positive for ever (see there);
    /// otherwise a no-rest run goes on to `theta_max`.
    pub certify: bool,
}

impl Default for AdaptiveOptions {
    fn default() -> Self {
        AdaptiveOptions { rtol: 1e-11, atol: 1e-14, theta_max: 1e3, max_steps: 10_000_000, certify: false }
    }
}

/// A sufficient condition, checked on one state `[u1, w, u2, ..]` of eq. (21), for the upper
/// mass never to come to rest. In the variables of Theisen eq. (37) with K1 = 0 (ξ = √u2,
/// p = dξ/dx = u2' = w - √u2): `ξ'' + ξ' + 2ξ³ = 0`, `E = p²/2 + ξ⁴/2` has `dE/dx = -p²`, and on the
/// line `p = -ξ/2` the field gives `d(p + ξ/2)/dx = ξ/4 - 2ξ³ > 0` while `ξ² < 1/8`. So the set
/// `{ξ > 0, p > -ξ/2, E < 1/128}` is invariant, and in it `w = p + ξ > ξ/2 > 0`: w never
/// reaches 0 (and u2 never returns to 0). Derived here from Theisen eqs. (31)-(38).
pub fn never_rests(y: &[f64]) -> bool {
    let u2 = y[2];
    if u2.is_nan() || u2 <= 0.0 {
        return false;
    }
    let xi = u2.sqrt();
    let p = y[1] - xi;
    p + 0.5 * xi > 0.0 && 0.5 * p * p + 0.5 * u2 * u2 < 1.0 / 128.0
}

/// The upper mass comes to rest: w = u1' = 0 (u1,max; the effectiveness).
#[derive(Clone, Copy, Debug)]
pub struct Rest {
    /// θ at w = 0.
    pub theta: f64,
    /// u1,max.
    pub u1_max: f64,
    /// η_g = u0'² / (2 u2,max u1,max) (NACA Report 1154, identity from lift = weight).
    pub eta_g: f64,
    /// η_g computed directly, ∫₀^{u1,max} u2 du1 / (u2,max u1,max) (NACA Report 1154).
    pub eta_g_direct: f64,
}

/// End of the compression stroke: u2 (tire force = strut force) returns to 0.
#[derive(Clone, Copy, Debug)]
pub struct EndOfCompression {
    /// θ_end.
    pub theta: f64,
    /// σ_max = u1 - u2 at θ_end (module doc: why there).
    pub sigma_max: f64,
    /// η_s = ∫₀^{σmax} u2 dσ / (u2,max σ_max) (NACA Report 1154).
    pub eta_s: f64,
    /// w = u1' at θ_end (negative).
    pub w: f64,
}

/// Results of one run of eq. (21) for one u0'.
#[derive(Clone, Copy, Debug)]
pub struct GeneralizedSolution {
    /// Initial-velocity parameter u0'.
    pub u0p: f64,
    /// max u2 (= max |u1''|, the peak dimensionless upper-mass acceleration).
    pub u2_max: f64,
    /// θ at max u2 (u2' = 0, i.e. w = √u2).
    pub theta_u2_max: f64,
    /// The rest event, `None` when w stays positive up to `theta_max`.
    pub rest: Option<Rest>,
    /// End of compression, `None` when not reached.
    pub end: Option<EndOfCompression>,
    /// max over the steps of |w²/2 + u2²/2 + ∫u2^{3/2}dθ - u0'²/2| / (u0'²/2) (NACA Report 1154, case V3).
    pub energy_drift: f64,
    /// Whether the run stopped because `never_rests` held (only with `AdaptiveOptions::certify`).
    pub no_rest_certified: bool,
    /// θ where the run stopped.
    pub theta_last: f64,
    /// w at `theta_last` (≈ 1/θ when the mass never comes to rest).
    pub w_last: f64,
    /// u2/w² at `theta_last` = d(1/w)/dθ: tends to 1 on the slow manifold √u2 ≈ w, where
    /// w' ≈ -w² and w ≈ 1/(θ + c).
    pub decay_slope: f64,
    /// Times u2 fell through 0 while w > 0, which eq. (21) forbids (u2' = w > 0 at u2 = 0): a
    /// stepper artifact, seen with RK4 at Δθ = 0.08 when the path hugs the stiff slow manifold
    /// (linearized rate -1/(2√u2)). Such crossings are not taken as the end of compression.
    pub spurious_unloads: usize,
    /// Accepted steps.
    pub steps: usize,
}

/// Event bookkeeping shared by the adaptive and the RK4 runs.
struct Tracker {
    u0p: f64,
    stop_at_rest: bool,
    certify: bool,
    certified: bool,
    u2max: Option<(f64, f64)>,
    rest: Option<(f64, [f64; 5])>,
    end: Option<(f64, [f64; 5])>,
    drift: f64,
    last: (f64, [f64; 5]),
    spurious_unloads: usize,
}

impl Tracker {
    fn new(u0p: f64, stop_at_rest: bool, certify: bool, t0: f64, y0: [f64; 5]) -> Self {
        Tracker {
            u0p,
            stop_at_rest,
            certify,
            certified: false,
            u2max: None,
            rest: None,
            end: None,
            drift: 0.0,
            last: (t0, y0),
            spurious_unloads: 0,
        }
    }

    fn energy(&self, y: &[f64; 5]) -> f64 {
        let e0 = 0.5 * self.u0p * self.u0p;
        ((0.5 * y[1] * y[1] + 0.5 * y[2] * y[2] + y[3]) - e0).abs() / e0
    }

    /// Returns `true` to stop.
    fn observe(&mut self, s: &StepView<5>) -> bool {
        if self.u2max.is_none()
            && let Some((t, y)) = s.falling_root(|y| y[1] - y[2].max(0.0).sqrt())
        {
            self.u2max = Some((t, y[2]));
        }
        if self.rest.is_none() {
            self.rest = s.falling_root(|y| y[1]);
            if self.rest.is_some() && self.stop_at_rest {
                return true;
            }
        }
        if let Some((t, y)) = s.falling_root(|y| y[2]) {
            if self.rest.is_none() {
                // u2 cannot reach 0 while w > 0 (u2' = w there): a stepper artifact (RK4 at a
                // coarse step near the stiff slow manifold). Count it and carry on.
                self.spurious_unloads += 1;
                self.drift = self.drift.max(self.energy(s.y1));
                self.last = (s.t1(), *s.y1);
                return false;
            }
            self.drift = self.drift.max(self.energy(&y));
            self.end = Some((t, y));
            self.last = (t, y);
            return true;
        }
        self.drift = self.drift.max(self.energy(s.y1));
        self.last = (s.t1(), *s.y1);
        if self.certify && self.rest.is_none() && never_rests(s.y1) {
            self.certified = true;
            return true;
        }
        false
    }

    fn finish(self, steps: usize) -> GeneralizedSolution {
        let (theta_u2_max, u2_max) = self.u2max.unwrap_or((f64::NAN, f64::NAN));
        let rest = self.rest.map(|(t, y)| Rest {
            theta: t,
            u1_max: y[0],
            eta_g: self.u0p * self.u0p / (2.0 * u2_max * y[0]),
            eta_g_direct: y[4] / (u2_max * y[0]),
        });
        let end = self.end.map(|(t, y)| {
            let sigma = y[0] - y[2].max(0.0);
            EndOfCompression { theta: t, sigma_max: sigma, eta_s: y[3] / (u2_max * sigma), w: y[1] }
        });
        GeneralizedSolution {
            u0p: self.u0p,
            u2_max,
            theta_u2_max,
            rest,
            end,
            energy_drift: self.drift,
            no_rest_certified: self.certified,
            theta_last: self.last.0,
            w_last: self.last.1[1],
            decay_slope: self.last.1[2] / (self.last.1[1] * self.last.1[1]),
            spurious_unloads: self.spurious_unloads,
            steps,
        }
    }
}

fn run_adaptive(u0p: f64, opts: &AdaptiveOptions, stop_at_rest: bool) -> GeneralizedSolution {
    assert!(u0p > 0.0, "u0' must be positive");
    let theta0 = 1e-8 * u0p.min(1.0);
    let y0 = series_start(u0p, theta0);
    let mut tr = Tracker::new(u0p, stop_at_rest, opts.certify, theta0, y0);
    let mut sys = |_t: f64, y: &[f64; 5]| rhs(y);
    let st = run_dopri5(&mut sys, theta0, y0, theta0, opts.rtol, [opts.atol; 5], opts.theta_max, opts.max_steps, |s| {
        tr.observe(s)
    });
    tr.finish(st.accepted)
}

/// Solve eq. (21) for `u0p` with the adaptive Dormand-Prince stepper, started from the series
/// `series_start` at θ0 = 1e-8·min(u0', 1), events located on the dense output: max u2, w = 0,
/// u2 = 0 (end). NACA Report 1154 eq. (21), case V3 [RECON-HIGH].
pub fn solve_adaptive(u0p: f64, opts: &AdaptiveOptions) -> GeneralizedSolution {
    run_adaptive(u0p, opts, false)
}

/// Eq. (21) for `u0p` with the default (tight, rtol 1e-11) adaptive settings: shorthand for
/// `solve_adaptive(u0p, &AdaptiveOptions::default())`. NACA Report 1154 eq. (21), case V3.
pub fn generalized_solution(u0p: f64) -> GeneralizedSolution {
    solve_adaptive(u0p, &AdaptiveOptions::default())
}

/// Solve eq. (21) with classical fixed-step RK4 of step `dtheta` from θ = 0 (the report used
/// Δθ = 0.08, App. A eq. A32), events on the cubic Hermite interpolant, up to `theta_max`.
/// NACA Report 1154 App. A eqs. (A27)-(A32).
pub fn solve_rk4(u0p: f64, dtheta: f64, theta_max: f64) -> GeneralizedSolution {
    let y0 = [0.0, u0p, 0.0, 0.0, 0.0];
    let mut tr = Tracker::new(u0p, false, false, 0.0, y0);
    let mut sys = |_t: f64, y: &[f64; 5]| rhs(y);
    let st = run_rk4(&mut sys, 0.0, y0, dtheta, theta_max, |s| tr.observe(s));
    tr.finish(st.accepted)
}

/// Whether the upper mass comes to rest (w = u1' reaches 0) before `opts.theta_max`
/// (NACA Report 1154, the generalized solution's footnote). Stops at the rest event (or at the
/// `never_rests` certificate when `opts.certify`).
pub fn comes_to_rest(u0p: f64, opts: &AdaptiveOptions) -> bool {
    run_adaptive(u0p, opts, true).rest.is_some()
}

/// A bracket on the threshold u0' below which the upper mass never comes to rest.
#[derive(Clone, Copy, Debug)]
pub struct RestThreshold {
    /// Largest tried u0' that does not come to rest within θ_max.
    pub below: f64,
    /// Smallest tried u0' that does.
    pub above: f64,
    /// Bisection steps taken.
    pub iterations: usize,
}

impl RestThreshold {
    /// Midpoint of the bracket.
    pub fn estimate(&self) -> f64 {
        0.5 * (self.below + self.above)
    }
}

/// Bisect for the rest threshold of eq. (21) between `lo` (must not come to rest) and `hi`
/// (must), until the bracket is narrower than `tol`. Each trial stops at the rest event or as
/// soon as `never_rests` certifies that there will be none (`opts.certify` is forced on, and
/// `opts.atol` lowered to 1e-30 for purely relative error control near u2 = w = 0), so
/// no trial depends on `theta_max`: just below the threshold the path passes very close to
/// u2 = w = 0 and then creeps along w ≈ 1/(θ + c) with a huge c, which no finite θ limit
/// resolves. NACA Report 1154, the generalized solution's footnote, and case V3 ("at a u0'
/// just below it there is no finite u1,max, and just above it there is").
pub fn rest_threshold(lo: f64, hi: f64, tol: f64, opts: &AdaptiveOptions) -> RestThreshold {
    // Pure relative error control: the deciding states u2 and w pass very close to 0.
    let opts = AdaptiveOptions { certify: true, atol: opts.atol.min(1e-30), ..*opts };
    let rests = |u: f64| {
        let s = run_adaptive(u, &opts, true);
        assert!(s.rest.is_some() || s.no_rest_certified, "u0' = {u}: undecided at θ = {}", s.theta_last);
        s.rest.is_some()
    };
    assert!(!rests(lo), "u0' = {lo} comes to rest: not a lower bracket");
    assert!(rests(hi), "u0' = {hi} does not come to rest: not an upper bracket");
    let (mut below, mut above, mut iterations) = (lo, hi, 0);
    while above - below > tol {
        let mid = 0.5 * (below + above);
        if rests(mid) {
            above = mid
        } else {
            below = mid
        }
        iterations += 1;
    }
    RestThreshold { below, above, iterations }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytic::theisen;

    /// The start-up series satisfies eq. (21) to its order: residuals by central differences.
    #[test]
    fn series_start_satisfies_eq_21() {
        for a in [0.5, 2.39, 8.0] {
            let (t, h) = (1e-3, 1e-6);
            let (p, q, y) = (series_start(a, t + h), series_start(a, t - h), series_start(a, t));
            let f = rhs(&y);
            for i in 0..5 {
                let d = (p[i] - q[i]) / (2.0 * h);
                assert!((d - f[i]).abs() < 1e-6 * (1.0 + f[i].abs()), "a {a} component {i}: {d} vs {}", f[i]);
            }
        }
    }

    /// Tight and loose tolerances agree; the invariants hold to round-off level.
    #[test]
    fn adaptive_results_converge_and_keep_invariants() {
        for u in [1.5, 2.0, 2.57, 5.0, 8.0] {
            let a = solve_adaptive(u, &AdaptiveOptions { rtol: 1e-13, ..Default::default() });
            let b = generalized_solution(u);
            let (ra, rb) = (a.rest.unwrap(), b.rest.unwrap());
            let (ea, eb) = (a.end.unwrap(), b.end.unwrap());
            for (x, y) in [
                (a.u2_max, b.u2_max),
                (ra.u1_max, rb.u1_max),
                (ea.sigma_max, eb.sigma_max),
                (ea.eta_s, eb.eta_s),
                (ea.theta, eb.theta),
            ] {
                assert!((x / y - 1.0).abs() < 1e-9, "u0' {u}: {x} vs {y}");
            }
            assert!(b.energy_drift < 1e-9 && (rb.eta_g_direct / rb.eta_g - 1.0).abs() < 1e-9);
            assert!(b.theta_u2_max < rb.theta && rb.theta < eb.theta && eb.w < 0.0);
            // σ keeps growing after u1,max: the maximum stroke is at the tire unload.
            assert!(
                eb.sigma_max > rb.u1_max - b.u2_max && eb.sigma_max < rb.u1_max && ea.eta_s > 0.0 && ea.eta_s < 1.0
            );
            assert_eq!(b.spurious_unloads, 0);
        }
    }

    /// Eq. (21) in θ and Theisen's ξ-x form with K1 = 0 are the same problem.
    #[test]
    fn agrees_with_theisen_k1_zero() {
        for u in [1.5, 2.39, 6.0] {
            let g = generalized_solution(u);
            let t = theisen::solve(u, 0.0, &[], &theisen::TheisenOptions::default());
            let (r, e) = (g.rest.unwrap(), g.end.unwrap());
            let (te, u1e, u1pe) = t.end.unwrap();
            for (x, y) in [
                (g.u2_max, t.u_m),
                (g.theta_u2_max, t.theta_u_m),
                (r.u1_max, t.rest.unwrap().1),
                (r.theta, t.rest.unwrap().0),
                (e.theta, te),
                (e.sigma_max, u1e),
                (e.w, u1pe),
            ] {
                assert!((x - y).abs() < 1e-8 * (1.0 + y.abs()), "u0' {u}: {x} vs {y}");
            }
        }
    }

    /// The report's RK4 at Δθ = 0.08 is within 0.1 % on the peaks, and its error falls with
    /// the step.
    #[test]
    fn rk4_at_report_step() {
        for u in [2.0, 2.39, 2.57, 4.0] {
            let a = generalized_solution(u);
            let (r1, r2) = (solve_rk4(u, 0.08, 100.0), solve_rk4(u, 0.02, 100.0));
            let e1 = (r1.rest.unwrap().u1_max / a.rest.unwrap().u1_max - 1.0).abs();
            let e2 = (r2.rest.unwrap().u1_max / a.rest.unwrap().u1_max - 1.0).abs();
            assert!(e1 < 1e-3 && (r1.u2_max / a.u2_max - 1.0).abs() < 1e-3, "u0' {u}: {e1}");
            assert!(e2 < 0.5 * e1, "u0' {u}: {e2} vs {e1}");
        }
        // Below the threshold RK4 at 0.08 cannot follow the stiff slow creep (rate -1/(2√u2)).
        assert!(solve_rk4(1.0, 0.08, 1e3).spurious_unloads > 0);
    }

    /// The threshold: certificate and long runs agree away from it; bracket near 1.4271.
    #[test]
    fn rest_threshold_is_sharp() {
        let o = AdaptiveOptions::default();
        let th = rest_threshold(1.0, 2.0, 1e-6, &o);
        assert!(th.above - th.below <= 1e-6 && th.below > 1.4270 && th.above < 1.4272, "{th:?}");
        let cert = AdaptiveOptions { certify: true, ..o };
        for u in [0.1, 1.0, 1.3, 1.42, 1.44, 1.6, 3.0] {
            let long = solve_adaptive(u, &o);
            let short = solve_adaptive(u, &cert);
            assert_eq!(long.rest.is_some(), u > 1.4271, "u0' {u}");
            assert_eq!(short.rest.is_some(), u > 1.4271, "u0' {u}");
            assert_eq!(short.no_rest_certified, u < 1.4271, "u0' {u}");
            if long.rest.is_none() {
                // w ≈ 1/(θ + c): d(1/w)/dθ = u2/w² → 1, and u1 keeps growing.
                assert!((long.decay_slope - 1.0).abs() < 0.01 && long.w_last > 0.0, "u0' {u}: {}", long.decay_slope);
                assert!(long.end.is_none() && long.theta_last >= o.theta_max);
            }
        }
    }
}
