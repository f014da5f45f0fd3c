//! Many landings of one gear in parallel on all cores (the CPU reference path).

use super::landing::{SolverOptions, simulate};
use super::outcome::Outcome;
use crate::model::params::{GearParams, LandingConditions};
use rayon::prelude::*;

/// Simulate every landing of `cases` with `gear`, in parallel; results in input order.
pub fn simulate_batch(gear: &GearParams, cases: &[LandingConditions], opts: &SolverOptions) -> Vec<Outcome> {
    cases.par_iter().map(|c| simulate(gear, c, opts)).collect()
}
