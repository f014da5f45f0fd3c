//! `touchdown._native`: the engine's entry points for the Python package (`touchdown/`), through
//! `touchdown::api`, so that Python gets the CLI's numbers and its error messages. The Python
//! layer builds the pyarrow tables and the result object; this module hands over plain values.

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use std::path::PathBuf;
use touchdown::api::{CampaignRun, case_record, fit_file, optimize_file, run_campaign_quietly, simulate_gear_file};
use touchdown::cli::{DeviceArg, OptimizeArgs};
use touchdown::error::Error;
use touchdown::output::history::COLUMNS;
use touchdown::solver::SolverOptions;
use touchdown::validate::Tolerance;

create_exception!(_native, TouchdownError, PyException, "A touchdown command failed.");
create_exception!(
    _native,
    InputError,
    TouchdownError,
    "Bad input: a gear file, campaign file, key or value (the CLI's exit code 2)."
);
create_exception!(_native, CheckFailed, TouchdownError, "A check or the validation failed (the CLI's exit code 1).");
create_exception!(
    _native,
    RuntimeFailure,
    TouchdownError,
    "Writing an output or the GPU path failed (the CLI's exit code 3)."
);

/// The Python exception of an engine error, by the CLI's exit code, with the CLI's message.
fn raise(e: Error) -> PyErr {
    let message = e.to_string();
    match e.exit_code() {
        1 => CheckFailed::new_err(message),
        2 => InputError::new_err(message),
        _ => RuntimeFailure::new_err(message),
    }
}

/// A time history as (column name, unit, values) triples, in SI units.
type HistoryColumns = Vec<(&'static str, &'static str, Vec<f64>)>;

/// One landing: the record of `touchdown case --json` as JSON text, and with `history` the time
/// history as (column name, unit, values) triples in SI units.
#[pyfunction]
#[pyo3(signature = (gear, overrides, history))]
fn case(
    py: Python<'_>,
    gear: PathBuf,
    overrides: Vec<String>,
    history: bool,
) -> PyResult<(String, Option<HistoryColumns>)> {
    let run = py.detach(|| simulate_gear_file(&gear, &overrides, SolverOptions::default(), history)).map_err(raise)?;
    let record = serde_json::Value::Object(case_record(&run)).to_string();
    let columns = history.then(|| {
        COLUMNS.iter().map(|(name, unit, get)| (*name, *unit, run.outcome.history.iter().map(get).collect())).collect()
    });
    Ok((record, columns))
}

/// The `--device` of `device`: "auto", "gpu" or "cpu".
fn device_arg(device: &str) -> PyResult<DeviceArg> {
    match device {
        "auto" => Ok(DeviceArg::Auto),
        "gpu" => Ok(DeviceArg::Gpu),
        "cpu" => Ok(DeviceArg::Cpu),
        other => Err(InputError::new_err(format!("device {other:?}: give \"auto\", \"gpu\" or \"cpu\""))),
    }
}

/// The `--precision` of `precision`: "f32" or "f64".
fn precision_arg(precision: &str) -> PyResult<touchdown::gpu::Precision> {
    match precision {
        "f32" => Ok(touchdown::gpu::Precision::F32),
        "f64" => Ok(touchdown::gpu::Precision::F64),
        other => Err(InputError::new_err(format!("precision {other:?}: give \"f32\" or \"f64\""))),
    }
}

/// Run a campaign to its output directory without progress output; returns the directory.
#[pyfunction]
#[pyo3(signature = (campaign, cases, seed, device, adapter, out, precision))]
#[allow(clippy::too_many_arguments)]
fn run(
    py: Python<'_>,
    campaign: PathBuf,
    cases: Option<u64>,
    seed: Option<u64>,
    device: &str,
    adapter: Option<String>,
    out: Option<PathBuf>,
    precision: &str,
) -> PyResult<PathBuf> {
    let device = device_arg(device)?;
    let request = CampaignRun {
        campaign: &campaign,
        cases,
        seed,
        device,
        adapter: adapter.as_deref(),
        precision: precision_arg(precision)?,
        out,
    };
    let (dir, _) = py.detach(|| run_campaign_quietly(&request)).map_err(raise)?;
    Ok(dir)
}

/// Optimise as `touchdown optimize` does, without progress output; returns the output
/// directory. An optimum that meets no constraint raises `CheckFailed` once its outputs are
/// written, as the CLI exits with 1.
#[pyfunction]
#[pyo3(signature = (file, out, device, adapter, seed, population, generations, precision))]
#[allow(clippy::too_many_arguments)]
fn optimize(
    py: Python<'_>,
    file: PathBuf,
    out: Option<PathBuf>,
    device: &str,
    adapter: Option<String>,
    seed: Option<u64>,
    population: Option<usize>,
    generations: Option<usize>,
    precision: &str,
) -> PyResult<PathBuf> {
    if let Some(n) = population.filter(|n| !(4..=100_000).contains(n)) {
        return Err(InputError::new_err(format!("population {n}: give a whole number from 4 to 100000")));
    }
    let args = OptimizeArgs {
        file,
        out,
        device: device_arg(device)?,
        adapter,
        precision: precision_arg(precision)?,
        seed,
        population,
        generations,
    };
    let run = py.detach(|| optimize_file(&args, &mut |_| {})).map_err(raise)?;
    match run.infeasible() {
        Some(e) => Err(raise(e)),
        None => Ok(run.out),
    }
}

/// Fit as `touchdown fit` does, without its printout; returns the output directory.
#[pyfunction]
#[pyo3(signature = (file, out, device, adapter))]
fn fit(
    py: Python<'_>,
    file: PathBuf,
    out: Option<PathBuf>,
    device: &str,
    adapter: Option<String>,
) -> PyResult<PathBuf> {
    let device = device_arg(device)?;
    let run = py.detach(|| fit_file(&file, out, device, adapter.as_deref(), &mut |_| {})).map_err(raise)?;
    Ok(run.out)
}

/// One validation check: case, quantity, expected, computed, source, the tolerance's kind
/// ("relative", "absolute" or "holds") and size, and whether it passed.
type CheckRow = (String, String, f64, f64, String, &'static str, Option<f64>, bool);

/// The validation suite, a row per check.
#[pyfunction]
fn validate(py: Python<'_>) -> Vec<CheckRow> {
    py.detach(touchdown::validate::all)
        .into_iter()
        .map(|c| {
            let passed = c.passed();
            let (kind, size) = match c.tolerance {
                Tolerance::Relative(t) => ("relative", Some(t)),
                Tolerance::Absolute(t) => ("absolute", Some(t)),
                Tolerance::Holds => ("holds", None),
            };
            (c.case, c.quantity, c.expected, c.computed, c.source, kind, size, passed)
        })
        .collect()
}

/// The native module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("COMMIT", touchdown::COMMIT)?;
    m.add("TouchdownError", m.py().get_type::<TouchdownError>())?;
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add("CheckFailed", m.py().get_type::<CheckFailed>())?;
    m.add("RuntimeFailure", m.py().get_type::<RuntimeFailure>())?;
    m.add_function(wrap_pyfunction!(case, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(optimize, m)?)?;
    m.add_function(wrap_pyfunction!(fit, m)?)?;
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    Ok(())
}
