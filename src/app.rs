//! Orchestration of the commands: reads inputs, runs the engine, prints results.

use crate::cli::{Cli, Command, DeviceArg, MethodArg};
use crate::error::Error;
use crate::gear::{load_gear, split_assignment};
use crate::model::params::LandingConditions;
use crate::solver::{Method, Outcome, SolverOptions, simulate, simulate_batch};
use crate::units::{FT, LBF};
use crate::{shipped, validate};
use std::path::Path;
use std::time::Instant;

/// Run one command.
pub fn run(cli: Cli) -> Result<(), Error> {
    match cli.command {
        Command::Case { gear, set, history, json, method, rtol, dt, max_time } => {
            let method = match method {
                MethodArg::Dopri5 => Method::Dopri5 { rtol },
                MethodArg::Rk4 => Method::Rk4 { dt_s: dt },
            };
            case(&gear, &set, history.as_deref(), json, method, max_time)
        }
        Command::Validate { failures_only } => validate_all(failures_only),
        Command::Bench { cases, device } => bench(cases, device),
    }
}

fn case(
    path: &Path,
    set: &[String],
    history: Option<&Path>,
    json: bool,
    method: Method,
    max_time_s: f64,
) -> Result<(), Error> {
    if let Some(h) = history {
        crate::output::history::history_format(h)?;
    }
    let overrides = set.iter().map(|s| split_assignment(s)).collect::<Result<Vec<_>, _>>()?;
    let file = load_gear(path, &overrides)?;
    let sink_rate_mps = file.landing.sink_rate_mps.ok_or_else(|| {
        Error::Input(format!(
            "{}: no sink rate: add --set sink_rate_mps=VALUE or `sink_rate = \"...\"` under [landing]",
            path.display()
        ))
    })?;
    let landing = LandingConditions {
        sink_rate_mps,
        lift_factor: file.landing.lift_factor.unwrap_or(1.0),
        forward_speed_mps: file.landing.forward_speed_mps.unwrap_or(0.0),
    };
    if !(max_time_s > 0.0 && max_time_s.is_finite()) {
        return Err(Error::Input(format!("--max-time {max_time_s}: must be a positive number of seconds")));
    }
    let (Method::Dopri5 { rtol: x } | Method::Rk4 { dt_s: x }) = method;
    if !(x > 0.0 && x < 1.0) {
        return Err(Error::Input(format!("--rtol/--dt {x}: must lie between 0 and 1")));
    }
    let opts = SolverOptions { method, max_time_s, record_history: history.is_some(), ..SolverOptions::default() };
    let out = simulate(&file.gear, &landing, &opts);
    if let Some(h) = history {
        crate::output::write_history(h, &out.history)?;
    }
    if json {
        print_json(&file.name, &landing, &out);
    } else {
        print_table(path, &file.name, &landing, &out, history);
    }
    Ok(())
}

fn print_json(name: &str, landing: &LandingConditions, out: &Outcome) {
    let mut m = serde_json::Map::new();
    m.insert("gear".into(), name.into());
    m.insert("sink_rate_mps".into(), landing.sink_rate_mps.into());
    m.insert("lift_factor".into(), landing.lift_factor.into());
    m.insert("forward_speed_mps".into(), landing.forward_speed_mps.into());
    m.insert("status".into(), out.status.as_str().into());
    m.insert("end_reason".into(), out.end_reason.as_str().into());
    for (k, v) in out.metrics() {
        m.insert(k.into(), v.map_or(serde_json::Value::Null, Into::into));
    }
    m.insert("impacts".into(), out.impacts.into());
    m.insert("steps".into(), out.steps.into());
    println!("{}", serde_json::Value::Object(m));
}

/// The metric in the units of the source reports, for a reader who thinks in them.
fn us_units(name: &str, v: f64) -> String {
    if name.ends_with("_n") {
        format!("{:.1} lbf", v / LBF)
    } else if name.ends_with("_mps") {
        format!("{:.4} ft/s", v / FT)
    } else if name.ends_with("_m") {
        format!("{:.4} ft", v / FT)
    } else {
        String::new()
    }
}

fn print_table(path: &Path, name: &str, l: &LandingConditions, out: &Outcome, history: Option<&Path>) {
    println!("gear       {} ({name})", path.display());
    println!(
        "landing    sink_rate_mps = {}, lift_factor = {}, forward_speed_mps = {}",
        l.sink_rate_mps, l.lift_factor, l.forward_speed_mps
    );
    println!(
        "status     {} (ended by {} at {:.4} s; {} impact(s); {} steps, {} rejected, {} evaluations)",
        out.status.as_str(),
        out.end_reason.as_str(),
        out.end_time_s,
        out.impacts,
        out.steps,
        out.rejected_steps,
        out.evaluations
    );
    println!();
    println!("{:<28} {:>16}   in report units", "metric", "value");
    for (k, v) in out.metrics() {
        match v {
            // Small values (the energy residual) in scientific notation, so they do not read as 0.
            Some(v) if v != 0.0 && v.abs() < 1e-3 => println!("{k:<28} {v:>16.3e}   {}", us_units(k, v)),
            Some(v) => println!("{k:<28} {v:>16.6}   {}", us_units(k, v)),
            None => println!("{k:<28} {:>16}", "null"),
        }
    }
    if let Some(h) = history {
        println!("\ntime history: {} ({} rows)", h.display(), out.history.len());
    }
}

fn validate_all(failures_only: bool) -> Result<(), Error> {
    let started = Instant::now();
    let checks = validate::all();
    let failed = checks.iter().filter(|c| !c.passed()).count();
    print!("{}", validate::table(&checks, failures_only));
    println!(
        "\n{} passed, {} failed ({} checks in {:.1} s)",
        checks.len() - failed,
        failed,
        checks.len(),
        started.elapsed().as_secs_f64()
    );
    if failed > 0 {
        return Err(Error::Failed(format!("{failed} validation check(s) failed")));
    }
    Ok(())
}

/// Throughput of the CPU reference path on the NACA 1154 gear, sink rates spread over
/// 1 to 4 m/s (the range of the regulations' limit and reserve-energy sink rates).
fn bench(cases: usize, device: DeviceArg) -> Result<(), Error> {
    if cases == 0 {
        return Err(Error::Input("--cases 0: give at least one case".into()));
    }
    let file = shipped::gear("naca1154", &[])?;
    let landings: Vec<LandingConditions> = (0..cases)
        .map(|i| LandingConditions {
            sink_rate_mps: 1.0 + 3.0 * (i as f64 + 0.5) / cases as f64,
            lift_factor: 1.0,
            forward_speed_mps: 0.0,
        })
        .collect();
    if device == DeviceArg::Auto {
        println!("device auto: no GPU path in this build; using the CPU reference path");
    }
    let opts = SolverOptions::default();
    let started = Instant::now();
    let outs = simulate_batch(&file.gear, &landings, &opts);
    let wall = started.elapsed().as_secs_f64();
    let steps: u64 = outs.iter().map(|o| u64::from(o.steps)).sum();
    let evals: u64 = outs.iter().map(|o| u64::from(o.evaluations)).sum();
    println!(
        "cpu  {} threads  {cases} cases in {wall:.3} s  {:.0} cases/s  ({:.1} steps, {:.1} evaluations per case)",
        rayon::current_num_threads(),
        cases as f64 / wall,
        steps as f64 / cases as f64,
        evals as f64 / cases as f64
    );
    Ok(())
}
