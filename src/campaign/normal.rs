//! The standard normal distribution: CDF, survival function and quantile (inverse CDF).
//!
//! The quantile is Acklam's rational approximation (relative error 1.15e-9) refined by one
//! Halley step on `libm::erfc`, which brings it to about 1e-15: truncated normal and lognormal
//! inputs are sampled by inverse CDF, so their quantiles must be accurate far into the tails.

use std::f64::consts::{PI, SQRT_2};

/// Standard normal density, phi(x).
pub fn pdf(x: f64) -> f64 {
    (-0.5 * x * x).exp() / (2.0 * PI).sqrt()
}

/// Standard normal CDF, Phi(x).
pub fn cdf(x: f64) -> f64 {
    0.5 * libm::erfc(-x / SQRT_2)
}

/// Standard normal quantile: the x with Phi(x) = p, for p in (0, 1).
pub fn quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969683028665376e1,
        2.209460984245205e2,
        -2.759285104469687e2,
        1.38357751867269e2,
        -3.066479806614716e1,
        2.506628277459239,
    ];
    const B: [f64; 5] =
        [-5.447609879822406e1, 1.615858368580409e2, -1.556989798598866e2, 6.680131188771972e1, -1.328068155288572e1];
    const C: [f64; 6] = [
        -7.784894002430293e-3,
        -3.223964580411365e-1,
        -2.400758277161838,
        -2.549732539343734,
        4.374664141464968,
        2.938163982698783,
    ];
    const D: [f64; 4] = [7.784695709041462e-3, 3.224671290700398e-1, 2.445134137142996, 3.754408661907416];
    const P_LOW: f64 = 0.02425;
    let tail = |q: f64| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    let x = if p < P_LOW {
        tail((-2.0 * p.ln()).sqrt())
    } else if p <= 1.0 - P_LOW {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        -tail((-2.0 * (1.0 - p).ln()).sqrt())
    };
    // One Halley step on the error Phi(x) - p; in the upper half through the complement
    // 1 - Phi(x), which keeps its digits where Phi(x) is close to 1.
    let e = if p < 0.5 { cdf(x) - p } else { (1.0 - p) - 0.5 * libm::erfc(x / SQRT_2) };
    let u = e * (2.0 * PI).sqrt() * (x * x / 2.0).exp();
    x - u / (1.0 + x * u / 2.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference quantiles from an independent implementation, Wichura's AS241 (Python's
    /// `statistics.NormalDist().inv_cdf`); 0.02425 is where Acklam's regions meet.
    #[test]
    fn known_quantiles() {
        let table = [
            (0.5, 0.0),
            (0.975, 1.959963984540054),
            (0.95, 1.644853626951472),
            (0.9, 1.281551565544601),
            (0.99, 2.326347874040841),
            (0.999, 3.090232306167814),
            (1e-6, -4.753424308822899),
            (1e-10, -6.361340902404056),
            (0.02425, -1.9729610513118845),
        ];
        for (p, z) in table {
            let got = quantile(p);
            assert!((got - z).abs() <= 1e-13 * z.abs().max(1.0), "quantile({p}) = {got}, want {z}");
        }
    }

    #[test]
    fn quantile_inverts_cdf_in_both_tails() {
        for k in 1..400 {
            let p = k as f64 / 400.0;
            let x = quantile(p);
            assert!((cdf(x) - p).abs() < 1e-15, "p = {p}");
        }
        for p in [1e-15, 1e-12, 1e-8, 1e-4] {
            assert!((cdf(quantile(p)) / p - 1.0).abs() < 1e-12, "p = {p}");
        }
        // 1 - p is exact to 1e-16 absolute, so the upper quantile is as good as the lower one.
        for p in [1e-8, 1e-4, 0.01, 0.2] {
            assert!((quantile(1.0 - p) + quantile(p)).abs() < 1e-7, "symmetry at {p}");
        }
    }
}
