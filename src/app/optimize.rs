//! `touchdown optimize`: the optimisation file read and checked, the engine chosen, the search
//! run with a line per ten generations, then the outputs written and the result printed.

use std::path::PathBuf;

use super::Say;
use crate::cli::OptimizeArgs;
use crate::device::{self, Workload};
use crate::error::Error;
use crate::optimize::{self, GenerationRecord, SearchOverrides};
use crate::solver::SolverOptions;

/// Generations between progress lines.
const PROGRESS_EVERY: usize = 10;

/// Runs `touchdown optimize`.
pub(super) fn optimize(args: &OptimizeArgs, say: Say) -> Result<(), Error> {
    let overrides = SearchOverrides { seed: args.seed, population: args.population, generations: args.generations };
    let problem = optimize::load(&args.file, overrides)?;
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from("output").join(&problem.name));
    let sample = problem.first_cases();
    let per = problem.conditions.len() as u64;
    let cases = per * (problem.settings.population * (problem.generations + 1)) as u64;
    let workload = Workload { cases, sample: &sample, name: &problem.name };
    let mut details = Vec::new();
    let selected =
        device::select(args.device, args.adapter.as_deref(), SolverOptions::default(), workload, &mut details);
    for line in &details {
        say.detail(line);
    }
    let device::Selected { mut engine, note } = selected?;
    say.note(&note);
    let o = problem.objective;
    let mut progress = |r: &GenerationRecord| {
        if r.generation % PROGRESS_EVERY == 0 || r.generation == problem.generations {
            say.note(&format!(
                "touchdown: generation {}/{}: best {} {:.6}, mean {:.6}, {} of {} feasible, {} landings in {:.1} s",
                r.generation,
                problem.generations,
                o.metric,
                r.best_objective,
                r.mean_objective,
                r.feasible,
                r.feasible + r.infeasible,
                r.landings,
                r.elapsed_s
            ));
        }
    };
    let optimum = optimize::optimise(&problem, engine.as_mut(), &mut progress);
    if engine.cases_recomputed_on_cpu() > 0 {
        eprintln!(
            "touchdown: {} landings were computed on the CPU path instead{}",
            engine.cases_recomputed_on_cpu(),
            engine.fallback_reason().map_or(String::new(), |r| format!(" ({r})"))
        );
    }
    let files = optimize::write_outputs(&problem, &optimum, &engine.info(), &out)?;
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
    let info = engine.info();
    println!("device       {} ({}, {}): {note}", info.device, info.adapter, info.precision);
    println!("output       {} ({} files)", out.display(), files.len());
    if !best.score.feasible() {
        return Err(Error::Failed(format!(
            "no candidate met the constraints (largest stroke at most {} m, no bottoming): see {}",
            problem.max_stroke_m,
            out.join("summary.json").display()
        )));
    }
    Ok(())
}
