//! `touchdown fit`: the fit file's keys fitted to its drop tests on the CPU path (`--device
//! cpu` or `auto`) or with the candidates' landings on the GPU path (`--device gpu`), the
//! outputs written into DIR, and a summary on stdout.

use std::path::{Path, PathBuf};
use std::time::Instant;

use super::Say;
use crate::cli::DeviceArg;
use crate::device::captured_stderr;
use crate::engine::Engine;
use crate::error::Error;
use crate::fit::{self, load_fit, write_outputs};
use crate::gpu::GpuEngine;

/// Runs `touchdown fit`.
pub(super) fn fit(
    path: &Path,
    out: Option<PathBuf>,
    device: DeviceArg,
    adapter: Option<&str>,
    say: Say,
) -> Result<(), Error> {
    if let (Some(a), DeviceArg::Cpu | DeviceArg::Auto) = (adapter, device) {
        return Err(Error::Input(format!(
            "--adapter {a:?}: touchdown fit runs the CPU path unless --device gpu, which uses no GPU adapter: \
             drop --adapter, or give --device gpu to fit on that adapter"
        )));
    }
    let mut plan = load_fit(path)?;
    // auto is the CPU path: a fit's batches are a few candidates times its tests, far below the
    // thousands of cases from which a GPU pays, and the f64 path is the reference.
    let mut gpu = match device {
        DeviceArg::Gpu => {
            let solver = plan.on_gpu();
            // The drivers' messages while the adapter starts go to the details, as for `run`.
            let (gpu, driver) = captured_stderr(|| GpuEngine::new(adapter, solver));
            if !driver.trim().is_empty() {
                say.detail(driver.trim_end());
            }
            let gpu = gpu?;
            plan.device = Some((gpu.info(), solver));
            Some(gpu)
        }
        DeviceArg::Cpu | DeviceArg::Auto => None,
    };
    let path_name = match &gpu {
        Some(g) => format!("the GPU path ({})", g.info().adapter),
        None => "the CPU path".to_string(),
    };
    let out = out.unwrap_or_else(|| PathBuf::from("output").join(format!("{}-fit", plan.name)));
    let points: usize = plan.tests.iter().map(|t| t.channels.len() * t.data.t_s.len()).sum();
    say.note(&format!(
        "fitting {} to {} ({points} measured values) on {path_name}",
        count(plan.keys.len(), "key"),
        count(plan.tests.len(), "test")
    ));
    let started = Instant::now();
    let result = fit::fit_on(&plan, gpu.as_mut().map(|g| g as &mut dyn Engine))?;
    if let Some(reason) = gpu.as_ref().and_then(|g| g.fallback_reason()) {
        say.note(&format!("the GPU device failed, and the fit went on on the CPU path: {reason}"));
    }
    let wall_s = started.elapsed().as_secs_f64();
    let files = write_outputs(&plan, &result, &out)?;
    let lm = &result.lm;
    println!(
        "fit        {}: {} ({}) after {}, {} candidates x {}, {wall_s:.2} s",
        plan.name,
        if lm.stop.converged() { "converged" } else { "not converged" },
        lm.stop.as_str(),
        count(lm.iterations, "iteration"),
        lm.evaluations,
        count(plan.tests.len(), "test")
    );
    println!(
        "cost       {:.6e} (from {:.6e}), s^2 {:.4e} on {} degrees of freedom",
        result.cost,
        lm.cost_history[0],
        result.residual_variance,
        result.points - result.keys.len()
    );
    println!();
    println!("{:<36} {:>14} {:>14} {:>12}  unit", "key", "initial", "fitted", "std. error");
    for k in &result.keys {
        let se = k.standard_error.map_or_else(|| "unknown".into(), |s| format!("{s:.3e}"));
        let bound = if k.at_bound { "  (at a bound)" } else { "" };
        println!("{:<36} {:>14.6} {:>14.8} {se:>12}  {}{bound}", k.key, k.initial, k.value, k.unit);
    }
    println!();
    println!("{:<20} {:<20} {:>14}  unit", "test", "channel", "rms residual");
    for t in &result.tests {
        for c in &t.channels {
            println!("{:<20} {:<20} {:>14.6e}  {}", t.name, c.name, c.rms, c.unit);
        }
        if t.past_end > 0 {
            println!(
                "{:<20} {} times past the end of the model's landing (their model value is its last)",
                t.name, t.past_end
            );
        }
    }
    println!("output     {} ({} files)", out.display(), files.len());
    if !lm.stop.converged() {
        eprintln!(
            "touchdown: the fit did not converge in {} iterations: raise [options] max_iterations or start nearer",
            lm.iterations
        );
    }
    Ok(())
}

/// `n thing` or `n things`.
fn count(n: usize, thing: &str) -> String {
    if n == 1 { format!("1 {thing}") } else { format!("{n} {thing}s") }
}
