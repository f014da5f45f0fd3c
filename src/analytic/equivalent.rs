//! Theisen's "equivalent nonlinearization" (Theisen pp. 29-34, App. A-B): the closed-form
//! solution of the comparison equation (40), `ξ'' + ξ' + (2/9)ξ + 2H²ξ³ = 0`, in Jacobi elliptic
//! functions with k² = ½ (exact for K1 = 1/9, H = 1), the equal-energy constant H (eq. 42), the
//! Appendix-B approximation (B7)-(B9) for u_m when K1 = 0, and the energy ratio (eq. 52).

use super::elliptic::{ellip_k, inverse_cd, jacobi};
use crate::solver::ode::find_root;
use std::f64::consts::{FRAC_1_SQRT_2, PI, SQRT_2};

/// The elliptic parameter of the closed-form solution, k² = ½ (Theisen eq. A18).
pub const M: f64 = 0.5;

/// The equal-energy constant H of eq. (42): `H = √(1 - (2/u_m)(1/9 - K1))` (Theisen;
/// eq. B8 for K1 = 0). H = 1 for K1 = 1/9.
pub fn equal_energy_h(u_m: f64, k1: f64) -> f64 {
    (1.0 - 2.0 / u_m * (1.0 / 9.0 - k1)).sqrt()
}

/// Energy share of the artificial linear spring, `r = 2/(9 u_m)` (Theisen eq. 52, K1 = 0);
/// the thesis distrusts the analytic solution for r ≳ 0.2 (thesis pp. 38-39).
pub fn energy_ratio(u_m: f64) -> f64 {
    2.0 / (9.0 * u_m)
}

/// The closed-form solution of the comparison equation (40), `ξ'' + ξ' + (2/9)ξ + 2H²ξ³ = 0`,
/// from ξ(0) = 0, ξ'(0) = u0': Theisen eqs. (43)-(50) with k² = ½ and λ = 3√(2Hu0').
/// It solves eqs. (28)-(29) exactly when K1 = 1/9 (H = 1).
#[derive(Clone, Copy, Debug)]
pub struct EquivalentSolution {
    /// u0'.
    pub u0p: f64,
    /// H (eq. 42).
    pub h: f64,
    /// λ = 3√(2 H u0').
    pub lambda: f64,
}

impl EquivalentSolution {
    /// The solution for a given H. Theisen pp. 31-34.
    pub fn new(u0p: f64, h: f64) -> Self {
        EquivalentSolution { u0p, h, lambda: 3.0 * (2.0 * h * u0p).sqrt() }
    }

    /// The exact case K1 = 1/9, H = 1 (Theisen, case VC1).
    pub fn exact_k1_ninth(u0p: f64) -> Self {
        Self::new(u0p, 1.0)
    }

    /// K1 = 0 with H from (B8) and u_m from (B9) (Theisen App. B, case VC3); `None` below the (B9)
    /// minimum.
    pub fn from_b9(u0p: f64) -> Option<Self> {
        b9_u_m(u0p).map(|um| Self::new(u0p, equal_energy_h(um, 0.0)))
    }

    /// Whether the analytic ξ returns to 0 (end of compression): λ > 2K.
    pub fn reaches_end(&self) -> bool {
        self.lambda > 2.0 * ellip_k(M)
    }

    /// θ at the end of compression, `π/H` (v = 2K in eq. 45), when `reaches_end`.
    pub fn theta_end(&self) -> f64 {
        PI / self.h
    }

    /// u1'(θ_end) = -u0'(1 - 2K/λ)² (from eq. 50 at v = 2K).
    pub fn u1p_end(&self) -> f64 {
        -self.u0p * (1.0 - 2.0 * ellip_k(M) / self.lambda).powi(2)
    }

    /// u1(θ_end) = max stroke = (2π/H) √(u0'/(2H)) (1/K - 1/λ) (from eq. 51b with
    /// ∫₀^{2K} sd² = 2π/K by Legendre's relation).
    pub fn u1_end(&self) -> f64 {
        let k = ellip_k(M);
        2.0 * PI / self.h * (self.u0p / (2.0 * self.h)).sqrt() * (1.0 / k - 1.0 / self.lambda)
    }

    /// θ as a function of v = λ(1 - e^{-x/3}): eq. (45), `θ = (2/H)[asin(1/√2) - asin(cd v/√2)]`.
    pub fn theta_of_v(&self, v: f64) -> f64 {
        2.0 / self.h * (FRAC_1_SQRT_2.asin() - (jacobi(v, M).cd() / SQRT_2).asin())
    }

    /// Ω(θ) of eq. (47): `cd⁻¹[√2 sin(π/4 - Hθ/2)]` on [0, 2K]; NaN past the end of validity
    /// (θ > π/H, or Ω > λ when λ < 2K).
    pub fn omega(&self, theta: f64) -> f64 {
        if !(0.0..=PI / self.h).contains(&theta) {
            return f64::NAN;
        }
        let v = inverse_cd(SQRT_2 * (PI / 4.0 - 0.5 * self.h * theta).sin(), M);
        if v > self.lambda { f64::NAN } else { v }
    }

    /// u(θ), eq. (46): `(u0'/(2H)) [1 - Ω/λ]² sd²Ω` (lower-mass displacement; = -u1'' - K1).
    pub fn u(&self, theta: f64) -> f64 {
        let o = self.omega(theta);
        self.u0p / (2.0 * self.h) * (1.0 - o / self.lambda).powi(2) * jacobi(o, M).sd().powi(2)
    }

    /// u'(θ), eq. (48): `u0'{[1 - Ω/λ]² cd nd - (1/λ)[1 - Ω/λ] sd}` (lower-mass velocity).
    pub fn up(&self, theta: f64) -> f64 {
        let o = self.omega(theta);
        let (e, j) = (1.0 - o / self.lambda, jacobi(o, M));
        self.u0p * (e * e * j.cd() * j.nd() - e * j.sd() / self.lambda)
    }

    /// u1'(θ), eq. (50): `u0'{[1 - Ω/λ]² cd nd + (2/λ)[1 - Ω/λ] sd}` (upper-mass velocity).
    pub fn u1p(&self, theta: f64) -> f64 {
        let o = self.omega(theta);
        let (e, j) = (1.0 - o / self.lambda, jacobi(o, M));
        self.u0p * (e * e * j.cd() * j.nd() + 2.0 * e * j.sd() / self.lambda)
    }

    /// The analytic peak of u: the root v of `(λ - v) cn v = sn v dn v` on (0, K), and
    /// (θ, u_m) there from eqs. (45) and (44).
    pub fn peak(&self) -> (f64, f64) {
        let k = ellip_k(M);
        let g = |f: f64| {
            let (v, j) = (f * k, jacobi(f * k, M));
            (self.lambda - v) * j.cn - j.sn * j.dn
        };
        let v = find_root(g, g(0.0), g(1.0)) * k;
        let e = 1.0 - v / self.lambda;
        (self.theta_of_v(v), self.u0p / (2.0 * self.h) * e * e * jacobi(v, M).sd().powi(2))
    }

    /// θ where u1' = 0 by eq. (50): the root of `u1p` on (θ at the peak, π/H), if it changes sign.
    pub fn theta_rest(&self) -> Option<f64> {
        let (t0, t1) = (self.peak().0, if self.reaches_end() { PI / self.h } else { f64::NAN });
        let (g0, g1) = (self.u1p(t0), self.u1p(t1));
        (g0 > 0.0 && g1 < 0.0).then(|| t0 + find_root(|f| self.u1p(t0 + f * (t1 - t0)), g0, g1) * (t1 - t0))
    }
}

/// (B9): u0' as a function of u_m for K1 = 0, `u0' = (1/H)[H√u_m + K/(3√2)]²` with
/// `H = √(1 - 2/(9u_m))` (B8); defined for u_m > 2/9. Theisen App. B [R✓].
pub fn b9_u0p(u_m: f64) -> f64 {
    let h = equal_energy_h(u_m, 0.0);
    (h * u_m.sqrt() + ellip_k(M) / (3.0 * SQRT_2)).powi(2) / h
}

/// (B7): u_m = (u0'/H)[1 - K/(3√(2Hu0'))]² (Theisen App. B).
pub fn b7_u_m(u0p: f64, h: f64) -> f64 {
    u0p / h * (1.0 - ellip_k(M) / (3.0 * (2.0 * h * u0p).sqrt())).powi(2)
}

/// The minimum of (B9) over u_m > 2/9, `(u0'_min, u_m at the minimum)`, by golden-section
/// search: (B7)-(B9) have no solution for u0' below it (Theisen App. B).
pub fn b9_minimum() -> (f64, f64) {
    let (mut a, mut b) = (2.0 / 9.0 * (1.0 + 1e-9), 20.0);
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - r * (b - a), a + r * (b - a));
    let (mut fc, mut fd) = (b9_u0p(c), b9_u0p(d));
    while b - a > 1e-9 {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            fc = b9_u0p(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            fd = b9_u0p(d);
        }
    }
    let um = 0.5 * (a + b);
    (b9_u0p(um), um)
}

/// u_m from (B9) for a given u0' (K1 = 0), on the physical branch (u_m above the (B9) minimum,
/// where u0'(u_m) increases); `None` when u0' is below the minimum. Theisen App. B, case VC3.
pub fn b9_u_m(u0p: f64) -> Option<f64> {
    let (u0_min, um_min) = b9_minimum();
    if u0p < u0_min {
        return None;
    }
    let mut hi = 2.0 * um_min;
    while b9_u0p(hi) < u0p {
        hi *= 2.0;
    }
    let g = |f: f64| b9_u0p(um_min + f * (hi - um_min)) - u0p;
    Some(um_min + find_root(g, g(0.0), g(1.0)) * (hi - um_min))
}

#[cfg(test)]
mod tests {
    use super::*;

    const K1_NINTH: f64 = 1.0 / 9.0;

    /// Eqs. (46), (48), (50), differentiated numerically, satisfy eqs. (28)-(29) at K1 = 1/9
    /// and, for H != 1, the θ-form of the comparison eq. (40): u'' + ½u^{-1/2}u' + H²u + 1/9 = 0.
    #[test]
    fn closed_forms_satisfy_their_odes() {
        let h = 1e-4;
        for (u0, hh) in [(2.39, 1.0), (5.0, 1.0), (1.0, 1.0), (3.0, 0.9)] {
            let cf = EquivalentSolution::new(u0, hh);
            for i in 1..30 {
                let t = i as f64 * (PI / hh) / 30.0;
                let (u, up, u1p) = (cf.u(t), cf.up(t), cf.u1p(t));
                let dudt = (cf.u(t + h) - cf.u(t - h)) / (2.0 * h);
                let d2u = (cf.u(t + h) - 2.0 * u + cf.u(t - h)) / (h * h);
                let du1p = (cf.u1p(t + h) - cf.u1p(t - h)) / (2.0 * h);
                assert!((dudt - up).abs() < 1e-7 * (1.0 + up.abs()), "u0' {u0} θ {t}: eq. 48");
                // eq. (28): (u1' - u')² = u, with u1' - u' >= 0 (eq. 31).
                assert!((u1p - up - u.sqrt()).abs() < 1e-10 * (1.0 + u0), "u0' {u0} θ {t}: eq. 28");
                let resid = d2u + 0.5 * up / u.sqrt() + hh * hh * u + 1.0 / 9.0;
                assert!(resid.abs() < 1e-4 * (1.0 + u0), "u0' {u0} θ {t}: eq. 33/40 residual {resid}");
                if hh == 1.0 {
                    // eq. (29) with K1 = 1/9.
                    assert!((du1p + u + K1_NINTH).abs() < 1e-7 * (1.0 + u0), "u0' {u0} θ {t}: eq. 29");
                }
            }
            // Eq. (45) and eq. (47) are inverse to each other.
            for v in [0.3, 1.0, 2.0, 3.5] {
                assert!((cf.omega(cf.theta_of_v(v)) - v).abs() < 1e-9);
            }
        }
    }

    /// (B7)-(B9): the minimum of (B9), the upper branch, and (B7) consistent with (B9).
    #[test]
    fn appendix_b_approximation() {
        let (u_min, um) = b9_minimum();
        assert!(u_min > 1.0 && u_min < 1.01 && um > 0.25 && um < 0.35, "{u_min} {um}");
        for d in [1e-3, 1e-2, 0.05] {
            assert!(b9_u0p(um + d) > u_min && b9_u0p(um - d) > u_min);
        }
        assert!(b9_u_m(u_min - 1e-6).is_none() && b9_u_m(1.0).is_none());
        for u in [1.01, 1.5, 2.0, 2.39, 5.0, 20.0] {
            let x = b9_u_m(u).unwrap();
            assert!(x >= um && (b9_u0p(x) - u).abs() < 1e-10 * u);
            assert!((b7_u_m(u, equal_energy_h(x, 0.0)) - x).abs() < 1e-10 * x);
        }
        assert_eq!(equal_energy_h(0.7, K1_NINTH), 1.0);
        assert!((energy_ratio(10.0 / 9.0) - 0.2).abs() < 1e-15);
    }
}
