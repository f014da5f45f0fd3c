//! Building blocks of the validation cases: the shipped gears and their variants, and runs.

use crate::model::params::{GearParams, LandingConditions, MAX_TIRE_SEGMENTS, TireLaw, TireSegment};
use crate::shipped;
use crate::solver::{Method, Outcome, SolverOptions, simulate};
use crate::units::{FT, LBF};

/// A shipped gear with overrides; panics if a shipped file is broken (a test covers them).
pub fn gear(name: &str, overrides: &[(&str, &str)]) -> GearParams {
    shipped::gear(name, overrides).unwrap_or_else(|e| panic!("shipped gear {name}: {e}")).gear
}

/// A landing at `sink_fps` ft/s (the reports' unit), lift factor `k_l`, no forward speed.
pub fn landing_fps(sink_fps: f64, k_l: f64) -> LandingConditions {
    LandingConditions { sink_rate_mps: sink_fps * FT, lift_factor: k_l, forward_speed_mps: 0.0 }
}

/// Default solver settings.
pub fn default_opts() -> SolverOptions {
    SolverOptions::default()
}

/// The converged reference: relative tolerance 1e-10.
pub fn tight_opts() -> SolverOptions {
    SolverOptions { method: Method::Dopri5 { rtol: 1e-10 }, ..SolverOptions::default() }
}

/// Run one case.
pub fn run(gear: &GearParams, landing: &LandingConditions, opts: &SolverOptions) -> Outcome {
    simulate(gear, landing, opts)
}

/// Orifice damping coefficient of a gear's compression orifice, A = rho A_h^3 / (2 (C_d A_n)^2).
pub fn damping_coefficient(g: &GearParams) -> f64 {
    let s = &g.strut;
    crate::analytic::orifice_coefficient(
        s.oil_density_kg_m3,
        s.hydraulic_area_m2,
        s.discharge_coefficient,
        s.orifice.area_m2[0],
    )
}

/// A single-segment tire law without hysteresis.
pub fn single_segment(seg: TireSegment) -> TireLaw {
    let mut loading = [TireSegment::default(); MAX_TIRE_SEGMENTS];
    loading[0] = seg;
    TireLaw::Segments { len: 1, loading, breaks_m: [0.0; MAX_TIRE_SEGMENTS], hysteresis: None }
}

/// "Exponential, regime 1 extended (no hysteresis)" of NACA 1154 Fig. 3: 78.6e3 (z/d)^1.34 lb.
pub fn regime1_only(gear: &GearParams) -> TireLaw {
    let d = gear.tire.diameter_m;
    single_segment(TireSegment::new(78.6e3 * LBF / d.powf(1.34), 0.0, 1.34))
}

/// A linear tire F = a z + b (a in lb/ft, b in lb, as NACA Report 1154 prints them); zero force
/// below the intercept.
pub fn linear_tire(a_lb_per_ft: f64, b_lb: f64) -> TireLaw {
    let k = a_lb_per_ft * LBF / FT;
    single_segment(TireSegment::new(k, -b_lb * LBF / k, 1.0))
}
