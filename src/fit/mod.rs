//! `touchdown fit`: calibrates gear keys to measured drop tests by weighted least squares on
//! their time histories (docs/reference.md, touchdown fit).
//!
//! `spec` reads the fit file and `data` the tests' CSVs; `problem` turns a batch of candidate
//! key values into residuals, one parallel batch of CPU-path landings with their histories,
//! or on an engine (`fit_on`) batches sampled at the tests' times; `lm` is the Levenberg-Marquardt iteration over those
//! batches; `output` derives the standard errors and writes the results. Nothing here reads
//! argv or prints.

mod data;
mod error;
mod lm;
mod output;
mod problem;
mod spec;

pub use data::{Channel, DropTestData, channel_names, read_drop_test};
pub use error::FitError;
pub use lm::{LmOptions, LmResult, Param, Residuals, Stop};
pub use output::{ChannelFit, FitResult, FittedKey, TestFit, fit_json, fitted_gear_text, summarise, write_outputs};
pub use problem::{Mask, Modelled};
pub use spec::{
    DEFAULT_LM, FIT_GPU_MAX_STEP_S, FIT_GPU_REL_STEP, FIT_GPU_RTOL, FIT_MAX_STEP_S, FIT_RTOL, FitKey, FitPlan, Test,
    load_fit,
};

use crate::engine::Engine;

/// Fits the keys of `plan` to its tests: the iteration, then the standard errors.
pub fn fit(plan: &FitPlan) -> Result<FitResult, FitError> {
    fit_on(plan, None)
}

/// `fit`, with every candidate's landings on `engine` if given (`FitPlan::residuals_on`); the
/// values left out next to the model's jumps are still found at each base on the CPU path, and
/// the outputs (residuals, plots) are the CPU path's at the fitted values.
pub fn fit_on(plan: &FitPlan, engine: Option<&mut dyn Engine>) -> Result<FitResult, FitError> {
    let params: Vec<Param> = plan.keys.iter().map(|k| k.param).collect();
    let mut residuals = Batches { plan, mask: Vec::new(), engine };
    let lm = lm::minimise(&params, plan.lm, &mut residuals).map_err(|problem| FitError::Model { problem })?;
    summarise(plan, lm, &residuals.mask).map_err(|problem| FitError::Model { problem })
}

/// The plan's residuals with the mask of the last base, on the engine if there is one.
struct Batches<'a, 'e> {
    plan: &'a FitPlan,
    mask: problem::Mask,
    engine: Option<&'e mut dyn Engine>,
}

impl lm::Residuals for Batches<'_, '_> {
    fn rebase(&mut self, x: &[f64]) -> Result<Vec<f64>, String> {
        let (r, mask) = self.plan.rebase(x)?;
        self.mask = mask;
        match &mut self.engine {
            // The base's cost on the path its candidates are compared on.
            Some(e) => self.plan.residuals_on(&mut **e, &[x.to_vec()], &self.mask).remove(0),
            None => Ok(r),
        }
    }

    fn eval(&mut self, xs: &[Vec<f64>]) -> Vec<Result<Vec<f64>, String>> {
        match &mut self.engine {
            Some(e) => self.plan.residuals_on(&mut **e, xs, &self.mask),
            None => self.plan.residuals(xs, &self.mask),
        }
    }
}
