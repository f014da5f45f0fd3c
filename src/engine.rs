//! Computing paths behind one interface: a batch of cases in, one `Outcome` per case out.
//!
//! The campaign runner and the benchmark see only `Engine` (`gpu::GpuEngine` is the GPU path;
//! `device::select` picks one from the `--device` and `--adapter` options).

use crate::model::CaseInput;
use crate::solver::{Outcome, SolverOptions};
use rayon::prelude::*;

/// What a run records about the path that computed it (the manifest's `device`, `adapter`,
/// `precision`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EngineInfo {
    /// `gpu` or `cpu`.
    pub device: String,
    /// Adapter name (GPU) or a description of the processor threads (CPU).
    pub adapter: String,
    /// Floating-point precision of the integration: `f32` or `f64`.
    pub precision: String,
}

/// How a GPU path orders a batch's cases for dispatch (`gpu::order`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LaneOrder {
    /// In their input order.
    Case,
    /// By their predicted cost, longest first.
    #[default]
    Cost,
}

/// A computing path.
pub trait Engine: Send {
    /// Which path this is.
    fn info(&self) -> EngineInfo;
    /// Integrate every case; results in input order.
    fn run_batch(&mut self, cases: &[CaseInput]) -> Vec<Outcome>;
    /// `run_batch`, with each outcome's `samples` at `sample_times` (s from contact, finite and
    /// ascending, the same for every case; `solver::simulate_sampled` says what a row holds).
    fn run_sampled(&mut self, cases: &[CaseInput], sample_times: &[f64]) -> Vec<Outcome>;
    /// Cases that had to be computed on the CPU path instead (a lost GPU device, or cases the
    /// shader handed back), so far.
    fn cases_recomputed_on_cpu(&self) -> u64 {
        0
    }
    /// Why cases went to the CPU path instead (the device failure), if they did.
    fn fallback_reason(&self) -> Option<String> {
        None
    }
    /// How a GPU path orders each batch's cases for dispatch (the CPU path has no lanes that
    /// wait for each other, and ignores it).
    fn set_lane_order(&mut self, _order: LaneOrder) {}
    /// On a GPU path, how long its lanes waited for the slowest of their group since the last
    /// call (`gpu::order::Divergence`, in dispatch order); `None` on the CPU path.
    fn take_lane_divergence(&mut self) -> Option<f64> {
        None
    }
}

/// The CPU reference path: f64, every core (rayon).
pub struct CpuEngine {
    /// Solver settings.
    pub opts: SolverOptions,
}

impl Engine for CpuEngine {
    fn info(&self) -> EngineInfo {
        EngineInfo {
            device: "cpu".into(),
            adapter: format!("cpu reference path, {} threads", rayon::current_num_threads()),
            precision: "f64".into(),
        }
    }

    fn run_batch(&mut self, cases: &[CaseInput]) -> Vec<Outcome> {
        cases.par_iter().map(|c| crate::solver::simulate(&c.gear, &c.landing, &self.opts)).collect()
    }

    fn run_sampled(&mut self, cases: &[CaseInput], sample_times: &[f64]) -> Vec<Outcome> {
        assert_sample_times(sample_times);
        cases
            .par_iter()
            .map(|c| crate::solver::simulate_sampled(&c.gear, &c.landing, &self.opts, sample_times))
            .collect()
    }
}

/// Sample times are the caller's to check: a time that is not finite, or out of order, is a bug.
pub(crate) fn assert_sample_times(times: &[f64]) {
    assert!(times.iter().all(|t| t.is_finite()) && times.is_sorted(), "sample times must be finite and ascending");
}
