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

/// A computing path.
pub trait Engine: Send {
    /// Which path this is.
    fn info(&self) -> EngineInfo;
    /// Integrate every case; results in input order.
    fn run_batch(&mut self, cases: &[CaseInput]) -> Vec<Outcome>;
    /// Cases that had to be computed on the CPU path instead (a lost GPU device, or cases the
    /// shader handed back), so far.
    fn cases_recomputed_on_cpu(&self) -> u64 {
        0
    }
    /// Why cases went to the CPU path instead (the device failure), if they did.
    fn fallback_reason(&self) -> Option<String> {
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
}
