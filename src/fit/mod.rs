//! `touchdown fit`: calibrates gear keys to measured drop tests by weighted least squares on
//! their time histories (docs/reference.md, touchdown fit).
//!
//! `spec` reads the fit file and `data` the tests' CSVs; `problem` turns a batch of candidate
//! key values into residuals, one parallel batch of CPU-path landings with their histories
//! (the GPU path records no history); `lm` is the Levenberg-Marquardt iteration over those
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
pub use spec::{DEFAULT_LM, FIT_MAX_STEP_S, FIT_RTOL, FitKey, FitPlan, Test, load_fit};

/// Fits the keys of `plan` to its tests: the iteration, then the standard errors.
pub fn fit(plan: &FitPlan) -> Result<FitResult, FitError> {
    let params: Vec<Param> = plan.keys.iter().map(|k| k.param).collect();
    let mut residuals = Batches { plan, mask: Vec::new() };
    let lm = lm::minimise(&params, plan.lm, &mut residuals).map_err(|problem| FitError::Model { problem })?;
    summarise(plan, lm, &residuals.mask).map_err(|problem| FitError::Model { problem })
}

/// The plan's residuals with the mask of the last base.
struct Batches<'a> {
    plan: &'a FitPlan,
    mask: problem::Mask,
}

impl lm::Residuals for Batches<'_> {
    fn rebase(&mut self, x: &[f64]) -> Result<Vec<f64>, String> {
        let (r, mask) = self.plan.rebase(x)?;
        self.mask = mask;
        Ok(r)
    }

    fn eval(&mut self, xs: &[Vec<f64>]) -> Vec<Result<Vec<f64>, String>> {
        self.plan.residuals(xs, &self.mask)
    }
}
