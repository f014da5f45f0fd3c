//! Closed-form and dimensionless solutions from the source reports, used to validate the engine
//! (`validate::analytic` holds the checks built on them).
//!
//! - `elliptic`: complete elliptic integrals, Jacobi sn/cn/dn (and sd, cd, nd), E(am u), the
//!   inverse of cd: the kernel of Theisen's closed form (Theisen App. B; k² = ½).
//! - `generalized`: NACA Report 1154's generalized dimensionless solution, eq. (21):
//!   adaptive Dormand-Prince and the report's RK4 at Δθ = 0.08, peaks, strokes,
//!   effectivenesses, the energy invariant, and the u0' threshold below which the upper mass
//!   never comes to rest.
//! - `scales`: the dimensional scale factors α, β and u0' of NACA Report 1154.
//! - `theisen`: Theisen's system, eqs. (28)-(29), integrated in the smooth ξ-x
//!   variables of eq. (37).
//! - `equivalent`: Theisen's closed forms, the equivalent nonlinearization (eqs. 42-52, App. B).
//! - `band_pass`: Bendix SN-64-1's simplified band-pass model (eqs. 4-12): the null pressures,
//!   the plunger's frequency, the linearised system's eigenvalues, the bump transient with the
//!   seat as an event; and the report's F4H-1 lag formulas.
//!
//! The integrations use the steppers of `solver::ode` through the small step loops of `driver`.
pub mod band_pass;
mod driver;
pub mod elliptic;
pub mod equivalent;
pub mod generalized;
pub mod scales;
pub mod theisen;

pub use equivalent::EquivalentSolution;
pub use generalized::{
    AdaptiveOptions, GeneralizedSolution, RestThreshold, generalized_solution, rest_threshold, solve_adaptive,
    solve_rk4,
};
pub use scales::{GeneralizedScales, initial_velocity_parameter, orifice_coefficient};
pub use theisen::{TheisenOptions, TheisenSolution};
