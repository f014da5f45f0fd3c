//! `touchdown fit`: the fit file's keys fitted to its drop tests (`api::fit_file`: on the CPU
//! path with `--device cpu` or `auto`, the candidates' landings on the GPU path with `--device
//! gpu`), the outputs written into DIR, and a summary on stdout.

use std::path::{Path, PathBuf};

use super::Say;
use crate::api::{FitRun, Said, count, fit_file};
use crate::cli::DeviceArg;
use crate::error::Error;

/// Runs `touchdown fit`.
pub(super) fn fit(
    path: &Path,
    out: Option<PathBuf>,
    device: DeviceArg,
    adapter: Option<&str>,
    say: Say,
) -> Result<(), Error> {
    let FitRun { plan, result, wall_s, out, files } = fit_file(path, out, device, adapter, &mut |said| match said {
        Said::Note(line) => say.note(line),
        Said::Detail(line) => say.detail(line),
    })?;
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
