//! Choosing the computing path of a command: the CPU reference path or the GPU path on an
//! adapter, from `--device` and `--adapter`, with a line that says which and why.

use crate::cli::DeviceArg;
use crate::engine::{CpuEngine, Engine};
use crate::error::Error;
use crate::gpu::GpuEngine;
use crate::solver::SolverOptions;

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
