//! Dimensional scale factors of NACA Report 1154's generalized solution:
//! `u = α z`, `θ = β t`, with `α = A g / W1`, `β = √(a g / W1)` and the initial-velocity
//! parameter `u0' = ż0 A √(g / (W1 a))`, where `A = ρ A_h³ / (2 (C_d A_n)²)` is the quadratic
//! orifice coefficient. Any consistent unit system.

/// Scale factors of the generalized solution (NACA Report 1154): `u = α z`, `θ = β t`.
#[derive(Clone, Copy, Debug)]
pub struct GeneralizedScales {
    /// α = A g / W1 (1/length).
    pub alpha: f64,
    /// β = √(a g / W1) (1/time).
    pub beta: f64,
    /// u0' = ż0 A √(g / (W1 a)).
    pub u0p: f64,
}

impl GeneralizedScales {
    /// Scale factors from the upper-mass weight `w1` (force), tire spring constant `a`
    /// (force/length), orifice coefficient `damping_a` (force·time²/length²), gravity `g` and
    /// contact sink speed `zdot0`, in any consistent unit system. NACA Report 1154, eqs. after (20).
    pub fn new(w1: f64, a: f64, damping_a: f64, g: f64, zdot0: f64) -> Self {
        GeneralizedScales {
            alpha: damping_a * g / w1,
            beta: (a * g / w1).sqrt(),
            u0p: zdot0 * damping_a * (g / (w1 * a)).sqrt(),
        }
    }

    /// Displacement z = u / α.
    pub fn displacement(&self, u: f64) -> f64 {
        u / self.alpha
    }

    /// Time t = θ / β.
    pub fn time(&self, theta: f64) -> f64 {
        theta / self.beta
    }

    /// Velocity ż = u' β / α.
    pub fn velocity(&self, up: f64) -> f64 {
        up * self.beta / self.alpha
    }

    /// Acceleration z̈ = u'' β² / α (= u'' a / A).
    pub fn acceleration(&self, upp: f64) -> f64 {
        upp * self.beta * self.beta / self.alpha
    }
}

/// The initial-velocity parameter `u0' = ż0 A √(g / (W1 a))` of NACA Report 1154 (after eq. 20),
/// from the orifice coefficient `damping_a`, upper-mass weight `w1`, tire spring constant `a`,
/// sink speed `zdot0` and gravity `g`, in any consistent unit system.
pub fn initial_velocity_parameter(damping_a: f64, w1: f64, a: f64, zdot0: f64, g: f64) -> f64 {
    GeneralizedScales::new(w1, a, damping_a, g, zdot0).u0p
}

/// The quadratic orifice coefficient `A = ρ A_h³ / (2 (C_d A_n)²)` (NACA Report 1154; Theisen
/// eq. 3), from fluid density, hydraulic area, discharge coefficient and net orifice area.
pub fn orifice_coefficient(rho: f64, a_h: f64, c_d: f64, a_n: f64) -> f64 {
    rho * a_h.powi(3) / (2.0 * (c_d * a_n).powi(2))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Table III of NACA Report 1154 gives the printed u0' = 2.57 and 2.39 (ρ = 1.65 slug/ft³ inferred)
    /// and Δθ = 0.08 ≈ 0.005 s; the scale factors invert consistently.
    #[test]
    fn scale_factors_reproduce_table_iii() {
        let damping = orifice_coefficient(1.65, 0.04708, 0.9, 0.0005585);
        let (w1, g, v) = (2411.0, 32.2, 8.86);
        for (a, printed) in [(18.5e3, 2.57), (21.3e3, 2.39)] {
            let s = GeneralizedScales::new(w1, a, damping, g, v);
            assert!((s.u0p - printed).abs() < 0.01, "{} vs {printed}", s.u0p);
            assert_eq!(s.u0p, initial_velocity_parameter(damping, w1, a, v, g));
            assert!((s.velocity(s.u0p) - v).abs() < 1e-12);
            assert!((s.acceleration(1.0) - a / damping).abs() < 1e-9 * a / damping);
        }
        let s = GeneralizedScales::new(w1, 18.5e3, damping, g, v);
        assert!((s.time(0.08) - 0.005).abs() < 5e-4, "{}", s.time(0.08));
        assert!((s.displacement(s.alpha) - 1.0).abs() < 1e-15);
    }
}
