//! What a fit gives: the fitted values with their standard errors and correlations (from the
//! Jacobian at the fit), the residuals, and the files of `--out DIR` (docs/reference.md, Fit
//! outputs): the fitted gear file, fit.json, residuals.csv and an overlay plot (SVG and PNG) per
//! test and channel. Every file is written under a temporary name and renamed once all are
//! complete.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde_json::{Value, json};

use super::lm::{LmResult, gram, spd_inverse};
use super::problem::{Mask, Modelled};
use super::spec::FitPlan;
use crate::gear::GearTemplate;
use crate::gear::edit::{Edit, edit, toml_float};
use crate::output::OutputError;
use crate::output::atomic::AtomicFile;
use crate::report::{LinePlot, render};

/// One fitted key.
#[derive(Clone, Debug)]
pub struct FittedKey {
    /// The key as the fit file gives it.
    pub key: String,
    /// Its unit ("" for a plain number).
    pub unit: &'static str,
    /// The start.
    pub initial: f64,
    /// The fitted value.
    pub value: f64,
    /// Its standard error; `None` where the keys are not identifiable (JᵀJ singular).
    pub standard_error: Option<f64>,
    /// Whether the value is at one of its bounds (its standard error then assumes it free).
    pub at_bound: bool,
}

/// The residuals of one fitted channel of a test.
#[derive(Clone, Debug)]
pub struct ChannelFit {
    /// The channel.
    pub name: String,
    /// The CSV's unit of it, in which the residuals below are given.
    pub unit: String,
    /// The weight, per unit of the CSV.
    pub weight: f64,
    /// Whether the weight is 1 / the given noise (else 1 / the channel's range).
    pub from_noise: bool,
    /// Root mean square of model - measured over the values fitted, in `unit`.
    pub rms: f64,
    /// Whether each value is in the fit (else next to a jump of the model, left out).
    pub in_fit: Vec<bool>,
    /// The model's values at the test's times, in `unit`.
    pub model: Vec<f64>,
    /// The measured values, in `unit`.
    pub measured: Vec<f64>,
}

/// The fit of one test.
#[derive(Clone, Debug)]
pub struct TestFit {
    /// The test's name.
    pub name: String,
    /// Its CSV.
    pub csv: PathBuf,
    /// Its times, s.
    pub t_s: Vec<f64>,
    /// Times past the end of the model's landing (their model values are its last).
    pub past_end: usize,
    /// Rows of the CSV left out at jumps (a time given twice).
    pub rows_at_jumps: usize,
    /// Values left out next to a jump of the fitted model.
    pub near_model_jumps: usize,
    /// Its channels.
    pub channels: Vec<ChannelFit>,
}

/// A finished fit.
#[derive(Clone, Debug)]
pub struct FitResult {
    /// The keys.
    pub keys: Vec<FittedKey>,
    /// Correlation matrix of the keys (`None` entries where not identifiable).
    pub correlation: Vec<Vec<Option<f64>>>,
    /// The weighted sum of squared residuals at the fit.
    pub cost: f64,
    /// Measured values in the fit (those next to a jump of the model left out).
    pub points: usize,
    /// Residual variance s^2 = cost / (points - keys), which scales the covariance.
    pub residual_variance: f64,
    /// The iteration's record.
    pub lm: LmResult,
    /// Each test.
    pub tests: Vec<TestFit>,
}

/// The standard errors and correlations of the fit `lm` of `plan`, and each test's channels.
/// `mask` is what the last iteration left out, test by test.
pub fn summarise(plan: &FitPlan, lm: LmResult, mask: &Mask) -> Result<FitResult, String> {
    let p = plan.keys.len();
    let points = lm.residuals.len() - mask.iter().flatten().filter(|m| **m).count();
    let cost = lm.cost();
    let s2 = cost / points.saturating_sub(p).max(1) as f64;
    let cov = spd_inverse(&gram(&lm.jacobian, p));
    let se: Vec<Option<f64>> = (0..p).map(|i| cov.as_ref().map(|c| (s2 * c[i][i]).sqrt())).collect();
    let correlation =
        (0..p).map(|i| (0..p).map(|j| cov.as_ref().map(|c| c[i][j] / (c[i][i] * c[j][j]).sqrt())).collect()).collect();
    let keys = plan
        .keys
        .iter()
        .zip(&lm.x)
        .zip(&se)
        .map(|((k, &value), &standard_error)| FittedKey {
            key: k.setter.key().to_string(),
            unit: k.setter.unit(),
            initial: k.param.initial,
            value,
            standard_error,
            at_bound: value == k.param.min || value == k.param.max,
        })
        .collect();
    let mut tests = Vec::new();
    for (test, left_out) in plan.tests.iter().zip(mask) {
        let Modelled { values, past_end, .. } = plan.model(test, &lm.x)?;
        let n = test.data.t_s.len();
        let channels = test
            .channels
            .iter()
            .zip(&values)
            .zip(test.weights.iter().zip(&test.from_noise))
            .zip(left_out.chunks(n))
            .map(|(((&j, model), (&w, &from_noise)), out)| {
                let c = &test.data.channels[j];
                let model: Vec<f64> = model.iter().map(|v| v / c.factor).collect();
                let measured: Vec<f64> = c.values.iter().map(|v| v / c.factor).collect();
                let in_fit: Vec<bool> = out.iter().map(|o| !o).collect();
                let (ss, count) = model
                    .iter()
                    .zip(&measured)
                    .zip(&in_fit)
                    .filter(|(_, k)| **k)
                    .fold((0.0, 0usize), |(s, n), ((a, b), _)| (s + (a - b) * (a - b), n + 1));
                ChannelFit {
                    name: c.name.clone(),
                    unit: c.unit.clone(),
                    weight: w * c.factor,
                    from_noise,
                    rms: (ss / count.max(1) as f64).sqrt(),
                    in_fit,
                    model,
                    measured,
                }
            })
            .collect();
        tests.push(TestFit {
            name: test.name.clone(),
            csv: test.data.path.clone(),
            t_s: test.data.t_s.clone(),
            past_end,
            rows_at_jumps: test.data.rows_at_jumps,
            near_model_jumps: left_out.iter().filter(|m| **m).count(),
            channels,
        });
    }
    Ok(FitResult { keys, correlation, cost, points, residual_variance: s2, lm, tests })
}

/// A number for JSON, `null` where it is not finite.
fn num(v: f64) -> Value {
    if v.is_finite() { json!(v) } else { Value::Null }
}

/// fit.json: no time stamps and no wall times, so one fit file gives the same bytes every time.
pub fn fit_json(plan: &FitPlan, fit: &FitResult) -> Value {
    let keys: Vec<Value> = plan
        .keys
        .iter()
        .zip(&fit.keys)
        .map(|(k, f)| {
            json!({
                "key": f.key,
                "unit": f.unit,
                "initial": f.initial,
                "value": f.value,
                "standard_error": f.standard_error.map_or(Value::Null, num),
                "min": num(k.param.min),
                "max": num(k.param.max),
                "at_bound": f.at_bound,
            })
        })
        .collect();
    let correlation: Vec<Vec<Value>> =
        fit.correlation.iter().map(|row| row.iter().map(|c| c.map_or(Value::Null, num)).collect()).collect();
    let tests: Vec<Value> = fit
        .tests
        .iter()
        .map(|t| {
            let channels: Vec<Value> = t
                .channels
                .iter()
                .map(|c| {
                    json!({
                        "channel": c.name,
                        "unit": c.unit,
                        "weight": c.weight,
                        "weight_from": if c.from_noise { "noise" } else { "range" },
                        "rms_residual": c.rms,
                        "weighted_rms_residual": c.rms * c.weight,
                    })
                })
                .collect();
            json!({
                "name": t.name,
                "csv": t.csv.display().to_string(),
                "points": t.t_s.len(),
                "points_past_model_end": t.past_end,
                "rows_at_jumps_left_out": t.rows_at_jumps,
                "values_near_model_jumps_left_out": t.near_model_jumps,
                "channels": channels,
            })
        })
        .collect();
    let solver = |o: &crate::solver::SolverOptions| {
        let (rtol, method) = match o.method {
            crate::solver::Method::Dopri5 { rtol } => (num(rtol), "dopri5"),
            crate::solver::Method::Rk4 { .. } => (Value::Null, "rk4"),
        };
        json!({ "method": method, "rtol": rtol, "max_step_s": o.max_step_s })
    };
    // The CPU path's record leaves its thread count out, so that a fit gives the same bytes on any.
    let device = match &plan.device {
        Some((info, o)) => json!({
            "device": info.device,
            "adapter": info.adapter,
            "precision": info.precision,
            "solver": solver(o),
        }),
        None => json!({ "device": "cpu", "precision": "f64" }),
    };
    json!({
        "fit_file": plan.path.display().to_string(),
        "gear": plan.gear_path.display().to_string(),
        "keys": keys,
        "correlation": correlation,
        "cost": fit.cost,
        "points": fit.points,
        "degrees_of_freedom": fit.points - fit.keys.len(),
        "residual_variance": fit.residual_variance,
        "iterations": fit.lm.iterations,
        "evaluations": fit.lm.evaluations,
        "cost_history": fit.lm.cost_history,
        "stop": fit.lm.stop.as_str(),
        "converged": fit.lm.stop.converged(),
        "solver": solver(&plan.solver),
        "device": device,
        "rel_step": plan.lm.rel_step,
        "tests": tests,
        "version": env!("CARGO_PKG_VERSION"),
        "commit": crate::COMMIT,
    })
}

/// The gear file's text with the fitted keys set in place (`gear::edit`: each replaced line kept
/// as a comment above its new value, with the standard error), under a header that says what
/// was fitted from what.
pub fn fitted_gear_text(plan: &FitPlan, fit: &FitResult) -> Result<String, String> {
    let se_text = |k: &FittedKey| match k.standard_error {
        Some(se) => format!("standard error {se:.3e}"),
        None => "standard error unknown: not identifiable".to_string(),
    };
    let mut header = vec![format!(
        "Fitted by touchdown fit {} from {}: {} key(s) to {} test(s), {} measured values:",
        env!("CARGO_PKG_VERSION"),
        plan.path.display(),
        fit.keys.len(),
        fit.tests.len(),
        fit.points
    )];
    let mut edits = Vec::new();
    for (k, f) in plan.keys.iter().zip(&fit.keys) {
        let unit = if f.unit.is_empty() { String::new() } else { format!(" {}", f.unit) };
        header.push(format!("  {} = {:?}{unit} ({}; was {:?})", f.key, f.value, se_text(f), f.initial));
        let (table, leaf, forms) = k.setter.place_in_file();
        edits.push(Edit {
            table,
            replaces: forms,
            line: format!("{leaf} = {}", toml_float(f.value)),
            comment: Some(format!("fitted: {}", se_text(f))),
        });
    }
    edit(&plan.gear_text, &header, &edits)
}

/// Writes the outputs of `fit` into `out`: `<gear name>-fitted.toml`, fit.json, residuals.csv
/// and `TEST-CHANNEL.svg` / `.png`; returns the files written.
pub fn write_outputs(plan: &FitPlan, fit: &FitResult, out: &Path) -> Result<Vec<PathBuf>, OutputError> {
    let gear_name = format!("{}-fitted.toml", plan.template.file().name);
    // The fitted gear must read back as the fitted gear: the reader checks every key.
    let gear_path = out.join(&gear_name);
    let fitted = |message: String| OutputError::Encode { path: gear_path.clone(), message };
    let gear_text = fitted_gear_text(plan, fit).map_err(fitted)?;
    let back = GearTemplate::parse(&gear_text, &gear_path).map_err(|e| fitted(e.to_string()))?;
    let setters: Vec<_> = plan.keys.iter().map(|k| k.setter.clone()).collect();
    let values: Vec<f64> = fit.keys.iter().map(|k| k.value).collect();
    let (expected, _) = plan.template.apply(&setters, &values).map_err(|e| fitted(e.to_string()))?;
    if back.file().gear != expected {
        return Err(fitted("the fitted gear file reads back as another gear than the fitted values give".into()));
    }
    let json = serde_json::to_string_pretty(&fit_json(plan, fit)).expect("fit.json serialises") + "\n";
    let mut csv = String::from("test,channel,unit,t_s,measured,model,residual,weighted_residual\n");
    for t in &fit.tests {
        for c in &t.channels {
            for ((time, m), f) in t.t_s.iter().zip(&c.measured).zip(&c.model) {
                csv += &format!(
                    "{},{},{},{time:e},{m:e},{f:e},{:e},{:e}\n",
                    t.name,
                    c.name,
                    c.unit,
                    f - m,
                    (f - m) * c.weight
                );
            }
        }
    }
    let mut files: Vec<(String, Vec<u8>)> = vec![
        (gear_name, gear_text.into_bytes()),
        ("fit.json".into(), json.into_bytes()),
        ("residuals.csv".into(), csv.into_bytes()),
    ];
    for t in &fit.tests {
        for c in &t.channels {
            let line = |values: &[f64]| t.t_s.iter().copied().zip(values.iter().copied()).collect();
            let plot = LinePlot {
                title: format!("{}: {}, test and fit", t.name, c.name.replace('_', " ")),
                x_desc: "time from tire contact, s".into(),
                y_desc: format!("{}, {}", c.name.replace('_', " "), c.unit),
                series: vec![("test".into(), line(&c.measured)), ("fit".into(), line(&c.model))],
            };
            let stem = format!("{}-{}", t.name, c.name);
            let fig = render(&stem, String::new(), &plot)
                .map_err(|e| OutputError::Encode { path: out.join(format!("{stem}.svg")), message: e.to_string() })?;
            files.push((format!("{stem}.svg"), fig.svg.into_bytes()));
            files.push((format!("{stem}.png"), fig.png));
        }
    }
    std::fs::create_dir_all(out).map_err(|source| OutputError::CreateDir { path: out.to_path_buf(), source })?;
    let mut pending = Vec::new();
    for (name, bytes) in &files {
        let path = out.join(name);
        let mut f = AtomicFile::create(&path)?;
        f.file().write_all(bytes).map_err(|source| OutputError::Io { path: path.clone(), source })?;
        pending.push(f);
    }
    let mut written = Vec::new();
    for f in pending {
        written.push(f.path().to_path_buf());
        f.commit()?;
    }
    Ok(written)
}
