//! Computing paths behind one interface: a batch of cases in, one `Outcome` per case out.
//!
//! The campaign runner and the benchmark see only `Engine`; `select` picks the CPU reference path
//! or the GPU path from the `--device` and `--adapter` options.

use crate::cli::DeviceArg;
use crate::error::Error;
use crate::gpu::GpuEngine;
use crate::model::params::{GearParams, LandingConditions};
use crate::solver::{Outcome, SolverOptions};
use rayon::prelude::*;

/// One case to integrate: its own gear (campaign inputs may change any gear key) and landing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CaseInput {
    /// Gear parameters of this case.
    pub gear: GearParams,
    /// Landing conditions of this case.
    pub landing: LandingConditions,
}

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

/// The engine chosen for a run, with a line saying which and why (printed unless `--quiet`).
pub struct Selected {
    /// The computing path.
    pub engine: Box<dyn Engine>,
    /// What was chosen and why, e.g. that `auto` fell back to the CPU path.
    pub note: String,
}

/// Choose the computing path for `--device` and `--adapter` (docs/reference.md, Commands): `cpu` the reference
/// path; `gpu` the best adapter (or the one matching `adapter`), an error if there is none;
/// `auto` a hardware GPU (or the adapter named), else the CPU path, saying which and why. An
/// adapter named with `cpu` is bad input: the run would not use what was asked for.
pub fn select(device: DeviceArg, adapter: Option<&str>, opts: SolverOptions) -> Result<Selected, Error> {
    let described = |e: &GpuEngine| format!("device gpu: {}, f32", e.info().adapter);
    match device {
        DeviceArg::Cpu => match adapter {
            Some(a) => Err(Error::Input(format!(
                "--adapter {a:?}: --device cpu runs the CPU reference path, which uses no GPU adapter: drop \
                 --adapter, or give --device gpu to run on that adapter"
            ))),
            None => {
                Ok(Selected { engine: Box::new(CpuEngine { opts }), note: "device cpu: f64 reference path".into() })
            }
        },
        DeviceArg::Gpu => {
            let e = GpuEngine::new(adapter, opts)?;
            Ok(Selected { note: described(&e), engine: Box::new(e) })
        }
        // A hardware GPU if there is one. A software adapter is not chosen by `auto`: on the
        // development machine lavapipe runs the Monte Carlo campaign's 100,000 cases in 7.9 s
        // against the CPU path's 5.4 s when it compiles its shader first (about 4.5 s, once per
        // machine and build, then cached by Mesa), and 200,000 in 9.0 to 9.5 s against 10.1 to
        // 10.8 s once compiled: it shares the two cores with the sampling and the output
        // (`touchdown bench`, the integration alone, has it twice as fast). `--device gpu` runs
        // it on request.
        DeviceArg::Auto => {
            let hardware = crate::gpu::context::adapters(&crate::gpu::context::instance())
                .into_iter()
                .find(|a| !crate::gpu::context::is_software(a))
                .map(|a| a.get_info().name);
            let wanted = adapter.map(str::to_string).or(hardware);
            match wanted.map(|name| GpuEngine::new(Some(&name), opts)) {
                Some(Ok(e)) => Ok(Selected { note: format!("device auto: {}", described(&e)), engine: Box::new(e) }),
                Some(Err(err)) => Ok(Selected {
                    engine: Box::new(CpuEngine { opts }),
                    note: format!("device auto: {err}; using the CPU reference path (f64)"),
                }),
                None => Ok(Selected {
                    engine: Box::new(CpuEngine { opts }),
                    note: "device auto: no hardware GPU; using the CPU reference path (f64), as fast here as a \
                           software adapter and without its shader compilation (--device gpu runs one)"
                        .into(),
                }),
            }
        }
    }
}
