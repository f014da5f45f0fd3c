//! `touchdown optimize`: the search of `api::optimize_file` (the optimisation file read and
//! checked, the engine chosen, a line per ten generations, the outputs written), then the result
//! printed.

use super::Say;
use crate::api::{OptimizeRun, Said, optimize_file};
use crate::cli::OptimizeArgs;
use crate::error::Error;

/// Runs `touchdown optimize`.
pub(super) fn optimize(args: &OptimizeArgs, say: Say) -> Result<(), Error> {
    let run = optimize_file(args, &mut |said| match said {
        Said::Note(line) => say.note(line),
        Said::Detail(line) => say.detail(line),
    })?;
    let failed = run.infeasible();
    let OptimizeRun { problem, optimum, engine: info, device_note: note, recomputed_on_cpu, out, files } = run;
    if recomputed_on_cpu.0 > 0 {
        eprintln!(
            "touchdown: {} landings were computed on the CPU path instead{}",
            recomputed_on_cpu.0,
            recomputed_on_cpu.1.map_or(String::new(), |r| format!(" ({r})"))
        );
    }
    let o = problem.objective;
    let (best, base) = (&optimum.evaluation, &optimum.baseline);
    let goal = if o.maximise { "maximise" } else { "minimise" };
    println!("optimisation {} ({goal} {}, {} condition(s))", problem.name, o.metric, problem.conditions.len());
    println!("gear file    {:.6} (feasible: {})", base.objective, base.score.feasible());
    println!("optimised    {:.6} (feasible: {})", best.objective, best.score.feasible());
    println!(
        "search       seed {}, population {}, {} generations: {} landings ({:.0} evaluations each), {:.0} landings/s in \
         the engine, {:.2} s wall",
        problem.settings.seed,
        problem.settings.population,
        problem.generations,
        optimum.landings,
        optimum.evaluations as f64 / optimum.landings.max(1) as f64,
        optimum.landings as f64 / optimum.integration_s.max(f64::MIN_POSITIVE),
        optimum.wall_s
    );
    println!("device       {} ({}, {}): {note}", info.device, info.adapter, info.precision);
    println!("output       {} ({} files)", out.display(), files.len());
    failed.map_or(Ok(()), Err)
}
