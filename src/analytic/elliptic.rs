//! Complete elliptic integrals and Jacobi elliptic functions for real argument, parameter
//! `m = k²` in `[0, 1)`, by the arithmetic-geometric mean (AGM) and the descending Landen
//! transformation (Abramowitz & Stegun 16.4, 17.6).
//!
//! Theisen writes his closed-form solution with `sd`, `cd` and `nd` at `k² = ½`
//! (eqs. 43-51) and needs the inverse of `cd` on `[0, 2K]` (eq. 47); the constants `K(½)` and
//! `E(½)` enter eqs. (B3) and (51c). Accuracy is about 1e-14 for moderate arguments.

use crate::solver::ode::find_root;
use std::f64::consts::PI;

/// Stop the AGM when `|c_n|` falls below this (the AGM converges quadratically).
const AGM_EPS: f64 = 1e-16;
/// Enough iterations for any `m < 1 - 1e-300`.
const AGM_MAX: usize = 40;

/// The AGM sequences `a_n, c_n` (`a0 = 1`, `b0 = √(1-m)`, `c0 = √m`), until `c_N` is negligible.
fn agm_sequence(m: f64) -> (Vec<f64>, Vec<f64>) {
    let (mut a, mut b, mut c) = (1.0f64, (1.0 - m).sqrt(), m.sqrt());
    let (mut av, mut cv) = (vec![a], vec![c]);
    for _ in 0..AGM_MAX {
        if c.abs() <= AGM_EPS * a {
            break;
        }
        let an = 0.5 * (a + b);
        c = 0.5 * (a - b);
        b = (a * b).sqrt();
        a = an;
        av.push(a);
        cv.push(c);
    }
    (av, cv)
}

fn check_m(m: f64) {
    assert!((0.0..1.0).contains(&m), "elliptic parameter m = {m} outside [0, 1)");
}

/// Complete elliptic integral of the first kind, `K(m) = π / (2 AGM(1, √(1-m)))`
/// (A&S 17.6.1-17.6.2), parameter `m = k²`. Theisen eq. (B3): `K(½) ≈ 1.8541`.
pub fn ellip_k(m: f64) -> f64 {
    check_m(m);
    let (a, _) = agm_sequence(m);
    PI / (2.0 * a[a.len() - 1])
}

/// Complete elliptic integral of the second kind, `E(m) = K(m) (1 - ½ Σ 2ⁿ c_n²)`
/// (A&S 17.6.3), parameter `m = k²`. Enters Theisen eq. (51c) through `E(2K) = 2E(m)`.
pub fn ellip_e(m: f64) -> f64 {
    check_m(m);
    let (a, c) = agm_sequence(m);
    let sum: f64 = c.iter().enumerate().map(|(n, cn)| 2f64.powi(n as i32 - 1) * cn * cn).sum();
    PI / (2.0 * a[a.len() - 1]) * (1.0 - sum)
}

/// The three Jacobi elliptic functions at one argument, with the derived ratios of Glaisher's
/// notation used by Theisen eqs. (43)-(50).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jacobi {
    /// sn(u | m).
    pub sn: f64,
    /// cn(u | m).
    pub cn: f64,
    /// dn(u | m) (always positive for real u and m < 1).
    pub dn: f64,
}

impl Jacobi {
    /// sd = sn/dn (Theisen eq. 43).
    pub fn sd(&self) -> f64 {
        self.sn / self.dn
    }
    /// cd = cn/dn (Theisen eqs. 45, 47).
    pub fn cd(&self) -> f64 {
        self.cn / self.dn
    }
    /// nd = 1/dn (Theisen eqs. 48, 50: cn/dn² = cd·nd).
    pub fn nd(&self) -> f64 {
        1.0 / self.dn
    }
}

/// Jacobi sn, cn, dn of real `u`, parameter `0 <= m < 1`, by the AGM and the descending Landen
/// recurrence `φ_{n-1} = ½[φ_n + asin((c_n/a_n) sin φ_n)]`, `φ_N = 2ᴺ a_N u` (A&S 16.4.3).
/// `sn = sin φ0`, `cn = cos φ0`; dn is taken as `√(cn² + (1-m) sn²)` (no cancellation).
/// For `m = 0` this is (sin u, cos u, 1).
pub fn jacobi(u: f64, m: f64) -> Jacobi {
    check_m(m);
    let (a, c) = agm_sequence(m);
    let n = a.len() - 1;
    let mut phi = 2f64.powi(n as i32) * a[n] * u;
    for i in (1..=n).rev() {
        let s = (c[i] / a[i] * phi.sin()).clamp(-1.0, 1.0);
        phi = 0.5 * (phi + s.asin());
    }
    let (sn, cn) = phi.sin_cos();
    let dn = (cn * cn + (1.0 - m) * sn * sn).sqrt();
    Jacobi { sn, cn, dn }
}

/// sd(u | m) = sn/dn (Theisen eq. 43; sd(K | ½) = √2, eq. B6).
pub fn sd(u: f64, m: f64) -> f64 {
    jacobi(u, m).sd()
}

/// cd(u | m) = cn/dn (Theisen eqs. 45, 47).
pub fn cd(u: f64, m: f64) -> f64 {
    jacobi(u, m).cd()
}

/// nd(u | m) = 1/dn (Theisen eqs. 48, 50).
pub fn nd(u: f64, m: f64) -> f64 {
    jacobi(u, m).nd()
}

/// Gauss-Legendre nodes and weights on [-1, 1] (Newton on the Legendre recurrence).
fn gauss_legendre<const P: usize>() -> ([f64; P], [f64; P]) {
    let (mut x, mut w) = ([0.0; P], [0.0; P]);
    let n = P as f64;
    for i in 0..P {
        let mut z = (PI * (i as f64 + 0.75) / (n + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=P {
                let k = k as f64;
                let p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        x[i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
    (x, w)
}

/// `∫₀ᵘ f` by composite 10-point Gauss-Legendre, for integrands built from Jacobi functions of
/// parameter `m`: panels shorter than `min(0.5, K'/2)`, since those are analytic in a strip of
/// half-width `K' = K(1-m)` about the real axis.
fn integrate_jacobi(u: f64, m: f64, f: impl Fn(f64) -> f64) -> f64 {
    if u == 0.0 {
        return 0.0;
    }
    let (x, w) = gauss_legendre::<10>();
    let kp = if m > 0.0 { ellip_k(1.0 - m) } else { f64::INFINITY };
    let panels = (u.abs() / (0.5f64).min(0.5 * kp)).ceil().max(1.0) as usize;
    let h = u / panels as f64;
    let mut sum = 0.0;
    for p in 0..panels {
        let mid = (p as f64 + 0.5) * h;
        sum += x.iter().zip(w.iter()).map(|(xi, wi)| wi * f(mid + 0.5 * h * xi)).sum::<f64>();
    }
    0.5 * h * sum
}

/// Legendre's incomplete integral of the second kind as a function of `u`:
/// `E(am u, k) = ∫₀ᵘ dn²(t | m) dt` (Theisen nomenclature "E(v)", used in eq. 51c), by
/// composite Gauss-Legendre quadrature. Odd in `u`.
pub fn legendre_e_of_u(u: f64, m: f64) -> f64 {
    check_m(m);
    integrate_jacobi(u, m, |t| jacobi(t, m).dn.powi(2))
}

/// `∫₀ᵛ E(am t, k) dt = ∫₀ᵛ (v - s) dn²(s | m) ds` (Theisen eq. 51c and fig. 4, which the
/// thesis evaluated graphically), by the same quadrature.
pub fn integral_of_e(v: f64, m: f64) -> f64 {
    check_m(m);
    integrate_jacobi(v, m, |s| (v - s) * jacobi(s, m).dn.powi(2))
}

/// The inverse of cd on `[0, 2K]`: the `v` with `cd(v | m) = y`, for `-1 <= y <= 1` (clamped).
/// cd falls monotonically from 1 at `v = 0` through 0 at `K` to -1 at `2K`, so the root is
/// bracketed; it is found by the Illinois search `find_root` and polished by one Newton step
/// with `d cd/dv = -(1-m) sd nd`. Theisen eq. (47): `Ω(θ) = cd⁻¹[√2 sin(π/4 - Hθ/2)]`.
pub fn inverse_cd(y: f64, m: f64) -> f64 {
    let k2 = 2.0 * ellip_k(m);
    let y = y.clamp(-1.0, 1.0);
    if y >= 1.0 {
        return 0.0;
    }
    if y <= -1.0 {
        return k2;
    }
    let g = |f: f64| cd(f * k2, m) - y;
    let frac = find_root(g, 1.0 - y, -1.0 - y);
    let v = frac * k2;
    let j = jacobi(v, m);
    let slope = -(1.0 - m) * j.sd() * j.nd();
    if slope.abs() > 1e-3 {
        let vn = v - (j.cd() - y) / slope;
        if (0.0..=k2).contains(&vn) {
            return vn;
        }
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    const K_HALF: f64 = 1.854074677301372;
    const E_HALF: f64 = 1.350643881047675;

    #[test]
    fn complete_integrals_at_one_half() {
        assert!((ellip_k(0.5) - K_HALF).abs() < 1e-14, "{}", ellip_k(0.5));
        assert!((ellip_e(0.5) - E_HALF).abs() < 1e-14, "{}", ellip_e(0.5));
        assert!((ellip_k(0.0) - PI / 2.0).abs() < 1e-15);
        assert!((ellip_e(0.0) - PI / 2.0).abs() < 1e-15);
    }

    /// Legendre's relation E K' + E' K - K K' = π/2 for several m.
    #[test]
    fn legendre_relation() {
        for m in [0.01, 0.2, 0.5, 0.7, 0.9, 0.99] {
            let (k, e, kp, ep) = (ellip_k(m), ellip_e(m), ellip_k(1.0 - m), ellip_e(1.0 - m));
            assert!((e * kp + ep * k - k * kp - PI / 2.0).abs() < 1e-13, "m = {m}");
        }
    }

    #[test]
    fn special_values_at_one_half() {
        let k = ellip_k(0.5);
        assert!((sd(k, 0.5) - 2f64.sqrt()).abs() < 1e-14);
        let j = jacobi(k, 0.5);
        assert!((j.sn - 1.0).abs() < 1e-15 && j.cn.abs() < 1e-14);
        assert!((j.dn - 0.5f64.sqrt()).abs() < 1e-14);
        assert!((cd(2.0 * k, 0.5) + 1.0).abs() < 1e-14);
        assert!(sd(2.0 * k, 0.5).abs() < 1e-14);
        assert!((jacobi(4.0 * k, 0.5).sn).abs() < 1e-14);
    }

    #[test]
    fn identities_hold_for_real_arguments() {
        for m in [0.0, 0.1, 0.5, 0.8, 0.999] {
            for i in -40..=40 {
                let u = 0.37 * i as f64;
                let j = jacobi(u, m);
                assert!((j.sn * j.sn + j.cn * j.cn - 1.0).abs() < 1e-14, "m {m} u {u}");
                assert!((j.dn * j.dn + m * j.sn * j.sn - 1.0).abs() < 1e-14, "m {m} u {u}");
                // sn is odd, cn and dn even; sn(u + 2K) = -sn(u).
                let n = jacobi(-u, m);
                assert!((n.sn + j.sn).abs() < 1e-14 && (n.cn - j.cn).abs() < 1e-14);
                let s2 = jacobi(u + 2.0 * ellip_k(m), m);
                assert!((s2.sn + j.sn).abs() < 2e-13, "m {m} u {u}");
            }
        }
    }

    /// The derivatives sn' = cn dn, cn' = -sn dn, dn' = -m sn cn, by central differences.
    #[test]
    fn derivatives_match() {
        let h = 1e-5;
        for m in [0.3, 0.5, 0.9] {
            for i in 0..20 {
                let u = 0.29 * i as f64 - 1.0;
                let (p, q, j) = (jacobi(u + h, m), jacobi(u - h, m), jacobi(u, m));
                assert!(((p.sn - q.sn) / (2.0 * h) - j.cn * j.dn).abs() < 1e-9);
                assert!(((p.cn - q.cn) / (2.0 * h) + j.sn * j.dn).abs() < 1e-9);
                assert!(((p.dn - q.dn) / (2.0 * h) + m * j.sn * j.cn).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn m_zero_reduces_to_circular_functions() {
        for i in -20..20 {
            let u = 0.45 * i as f64;
            let j = jacobi(u, 0.0);
            assert!((j.sn - u.sin()).abs() < 1e-15 && (j.cn - u.cos()).abs() < 1e-15);
            assert!((j.dn - 1.0).abs() < 1e-15);
        }
    }

    /// E(am K) = E(m), E(am 2K) = 2E(m), and E(am u) = u for m = 0.
    #[test]
    fn incomplete_second_kind() {
        for m in [0.2, 0.5, 0.95] {
            let k = ellip_k(m);
            assert!((legendre_e_of_u(k, m) - ellip_e(m)).abs() < 1e-13, "m {m}");
            assert!((legendre_e_of_u(2.0 * k, m) - 2.0 * ellip_e(m)).abs() < 1e-13);
            assert!((legendre_e_of_u(-0.7, m) + legendre_e_of_u(0.7, m)).abs() < 1e-15);
        }
        assert!((legendre_e_of_u(1.3, 0.0) - 1.3).abs() < 1e-14);
    }

    /// ∫₀^{2K} E(am t) dt = 2K E(m), from E(am(2K - t)) = 2E(m) - E(am t); and the
    /// double integral against a trapezoid rule on E(am t).
    #[test]
    fn integral_of_second_kind() {
        let k = ellip_k(0.5);
        assert!((integral_of_e(2.0 * k, 0.5) - 2.0 * k * ellip_e(0.5)).abs() < 1e-12);
        let v = 1.7;
        let n = 2000;
        let h = v / n as f64;
        let trap: f64 =
            (0..=n).map(|i| legendre_e_of_u(i as f64 * h, 0.5) * if i == 0 || i == n { 0.5 } else { 1.0 }).sum::<f64>()
                * h;
        assert!((integral_of_e(v, 0.5) - trap).abs() < 1e-6);
        assert!((integral_of_e(v, 0.0) - v * v / 2.0).abs() < 1e-14);
    }

    #[test]
    fn inverse_cd_round_trip() {
        let k = ellip_k(0.5);
        for i in 0..=200 {
            let v = 2.0 * k * i as f64 / 200.0;
            let back = inverse_cd(cd(v, 0.5), 0.5);
            // cd is flat at 0 and 2K, so the inverse is ill-conditioned there.
            let tol = if v < 0.05 || v > 2.0 * k - 0.05 { 1e-7 } else { 1e-12 };
            assert!((back - v).abs() < tol, "v {v} back {back}");
        }
        assert_eq!(inverse_cd(1.0, 0.5), 0.0);
        assert!((inverse_cd(0.0, 0.5) - k).abs() < 1e-13);
        assert!((inverse_cd(-1.0, 0.5) - 2.0 * k).abs() < 1e-15);
    }
}
