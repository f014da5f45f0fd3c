//! The files of `touchdown optimize` (docs/reference.md, Optimisation outputs): the optimised
//! gear file, the history, the summary, the plots and a page. Everything is computed and drawn
//! in memory first; then each file is written under a temporary name and all are renamed at
//! the end, `report.html` last, so that DIR never holds half a result.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use serde_json::{Value, json};

use super::{Design, Evaluation, GenerationRecord, Optimum, PinVariable, Problem};
use crate::engine::EngineInfo;
use crate::error::Error;
use crate::gear::edit::{Edit, edit, toml_float, toml_string};
use crate::gear::parse_gear;
use crate::input::InputKind;
use crate::output::OutputError;
use crate::output::atomic::AtomicFile;
use crate::report::{Figure, LinePlot, STYLE, esc, figures, render};
use crate::solver::{HistoryRow, SolverOptions, simulate};
use crate::units::INCH;

/// The files written into DIR, in the order they are renamed into place.
pub const FILES: [&str; 8] = [
    "gear.toml",
    "history.csv",
    "summary.json",
    "load_stroke.svg",
    "load_stroke.png",
    "objective.svg",
    "objective.png",
    "report.html",
];

/// Writes the outputs of `optimum` into `out`; returns the paths written.
pub fn write_outputs(
    problem: &Problem,
    optimum: &Optimum,
    engine: &EngineInfo,
    out: &Path,
) -> Result<Vec<PathBuf>, Error> {
    let gear_text = gear_file(problem, optimum, engine)?;
    let history = history_csv(optimum, problem.objective.unit);
    // The load-stroke curves at the condition of the largest weight, on the CPU path (f64).
    let k = (0..problem.conditions.len())
        .fold(0, |b, i| if problem.conditions[i].weight > problem.conditions[b].weight { i } else { b });
    let curves = |design: Option<&Design>| -> Result<Vec<HistoryRow>, Error> {
        let case = problem.cases(design)?.swap_remove(k);
        Ok(simulate(&case.gear, &case.landing, &SolverOptions { record_history: true, ..SolverOptions::default() })
            .history)
    };
    let (before, after) = (curves(None)?, curves(Some(&optimum.design))?);
    let load = |h: &[HistoryRow]| h.iter().map(|r| (r.stroke_m * 1e3, r.strut_force_n / 1e3)).collect::<Vec<_>>();
    let condition = &problem.conditions[k].label;
    let load_stroke = render(
        "load_stroke",
        format!("Axial strut force against stroke before and after the optimisation, at {condition} (CPU path, f64)"),
        &LinePlot {
            title: "Strut force against stroke".into(),
            x_desc: "stroke, mm".into(),
            y_desc: "axial strut force, kN".into(),
            series: vec![
                (
                    format!(
                        "the gear file ({})",
                        shown(problem, optimum.baseline.conditions.get(k).and_then(|c| c.value))
                    ),
                    load(&before),
                ),
                (
                    format!(
                        "optimised ({})",
                        shown(problem, optimum.evaluation.conditions.get(k).and_then(|c| c.value))
                    ),
                    load(&after),
                ),
            ],
        },
    )?;
    let o = &problem.objective;
    let per_generation = |f: fn(&GenerationRecord) -> f64| {
        optimum.history.iter().map(|r| (r.generation as f64, f(r))).collect::<Vec<_>>()
    };
    let objective_plot = render(
        "objective",
        format!("The weighted {} of the best and the mean feasible candidate of each generation", o.metric),
        &LinePlot {
            title: format!("Weighted {} by generation", o.metric),
            x_desc: "generation".into(),
            y_desc: format!("{}, {}", o.metric, o.unit),
            series: vec![
                ("mean of the feasible members".into(), per_generation(|r| r.mean_objective)),
                ("best member".into(), per_generation(|r| r.best_objective)),
            ],
        },
    )?;
    let summary = summary_json(problem, optimum, engine, k);
    let summary_text = serde_json::to_string_pretty(&summary).expect("a JSON value prints") + "\n";
    let figs = [load_stroke, objective_plot];
    let html = page(problem, optimum, &figs);

    std::fs::create_dir_all(out).map_err(|source| OutputError::Io { path: out.to_path_buf(), source })?;
    let contents: [&[u8]; 8] = [
        gear_text.as_bytes(),
        history.as_bytes(),
        summary_text.as_bytes(),
        figs[0].svg.as_bytes(),
        &figs[0].png,
        figs[1].svg.as_bytes(),
        &figs[1].png,
        html.as_bytes(),
    ];
    let mut pending = Vec::with_capacity(FILES.len());
    for (name, bytes) in FILES.iter().zip(contents) {
        let path = out.join(name);
        let mut file = AtomicFile::create(&path)?;
        file.file().write_all(bytes).map_err(|source| OutputError::Io { path: path.clone(), source })?;
        pending.push((file, path));
    }
    let mut written = Vec::with_capacity(pending.len());
    for (file, path) in pending {
        file.commit()?;
        written.push(path);
    }
    Ok(written)
}

/// A value of the objective with its unit.
fn shown(problem: &Problem, v: Option<f64>) -> String {
    let o = &problem.objective;
    match v {
        Some(v) if o.unit == "1" => format!("{} {:.4}", o.metric, v),
        Some(v) => format!("{} {:.6e} {}", o.metric, v, o.unit),
        None => format!("no {}", o.metric),
    }
}

/// The gear file's text with the optimum written in, checked to read back as the optimum's gear.
fn gear_file(problem: &Problem, optimum: &Optimum, engine: &EngineInfo) -> Result<String, Error> {
    let text =
        crate::input::read(&problem.gear_path, InputKind::Gear).and_then(crate::input::text).map_err(|source| {
            Error::Input(format!("{}: cannot read the gear file: {source}", problem.gear_path.display()))
        })?;
    let o = &problem.objective;
    let goal = if o.maximise { "maximise" } else { "minimise" };
    let (best, base) = (&optimum.evaluation, &optimum.baseline);
    let mut header = vec![
        format!(
            "Optimised by touchdown optimize {} from the gear file {}",
            crate::LONG_VERSION,
            problem.gear_path.display()
        ),
        format!(
            "(sha256 {}) and the optimisation file {} (sha256 {}).",
            problem.gear_sha256,
            problem.path.display(),
            problem.sha256
        ),
        format!(
            "Objective: {goal} {} weighted over {} condition(s): {} here against {} for the gear file as it was.",
            o.metric,
            problem.conditions.len(),
            num(best.objective),
            num(base.objective)
        ),
        format!(
            "Constraints: largest stroke at most {:.6} m, no bottoming: {}.",
            problem.max_stroke_m,
            if best.score.feasible() { "met at every condition" } else { "NOT met (see summary.json)" }
        ),
        format!(
            "Differential evolution: seed {}, population {}, {} generations, {} landings on {} ({}, {}).",
            problem.settings.seed,
            problem.settings.population,
            problem.generations,
            optimum.landings,
            engine.device,
            engine.adapter,
            engine.precision
        ),
    ];
    for c in &problem.conditions {
        header.push(format!("Condition (weight {}): {}", c.weight, c.label));
    }
    header.push("The lines marked \"was:\" are the gear file's own, replaced by the optimum below them.".into());
    let mut edits = vec![Edit {
        table: Vec::new(),
        replaces: vec!["name".into()],
        line: format!("name = {}", toml_string(&format!("{}-optimized", problem.template.file().name))),
        comment: None,
    }];
    if let (Some(p), Some(knots)) = (&problem.pin, &optimum.design.pin) {
        let strokes = p.stroke_m.iter().map(|s| toml_float(*s)).collect::<Vec<_>>().join(", ");
        let values = knots.iter().map(|v| toml_float(*v)).collect::<Vec<_>>().join(", ");
        let table = p.table(knots);
        let inches = |xs: &[f64], power: i32| {
            xs.iter().map(|x| format!("{:.5}", x / INCH.powi(power))).collect::<Vec<_>>().join(", ")
        };
        let (line, comment) = match p.variable {
            PinVariable::Area => (
                format!("metering_pin = {{ stroke_m = [{strokes}], area_m2 = [{values}] }}"),
                format!(
                    "optimised pin: stroke [{}] in, net area [{}] in^2",
                    inches(&p.stroke_m, 1),
                    inches(&table.area_m2[..table.len], 2)
                ),
            ),
            PinVariable::Clearance { orifice_diameter_m } => (
                format!(
                    "metering_pin = {{ stroke_m = [{strokes}], orifice_diameter_m = {}, clearance_m = [{values}] }}",
                    toml_float(orifice_diameter_m)
                ),
                format!(
                    "optimised pin in a {:.5} in hole: stroke [{}] in, diametral clearance [{}] in, net area [{}] in^2",
                    orifice_diameter_m / INCH,
                    inches(&p.stroke_m, 1),
                    inches(knots, 1),
                    inches(&table.area_m2[..table.len], 2)
                ),
            ),
        };
        let mut replaces: Vec<String> = ["orifice_area", "orifice_area_m2", "metering_pin"].map(String::from).to_vec();
        if let Ok(s) = problem.template.setter("strut.orifice_area") {
            replaces.extend(s.place_in_file().2);
        }
        edits.push(Edit { table: vec!["strut".into()], replaces, line, comment: Some(comment) });
    }
    for (v, x) in problem.variables.iter().zip(&optimum.design.values) {
        let (table, leaf, forms) = v.setter.place_in_file();
        let unit = if v.setter.unit().is_empty() { String::new() } else { format!(" {}", v.setter.unit()) };
        let comment = format!("optimised {} within [{}, {}]{unit}", v.setter.key(), v.lo, v.hi);
        edits.push(Edit {
            table,
            replaces: forms,
            line: format!("{leaf} = {}", toml_float(*x)),
            comment: Some(comment),
        });
    }
    let written = edit(&text, &header, &edits).map_err(|e| {
        Error::Runtime(format!(
            "{}: the optimum cannot be written into the gear file: {e}",
            problem.gear_path.display()
        ))
    })?;
    let check = parse_gear(&written, &problem.gear_path, &[])
        .map_err(|e| Error::Runtime(format!("the optimised gear file does not read back: {e}")))?;
    let expected = problem.gear(&optimum.design)?;
    if check.gear != expected {
        return Err(Error::Runtime("the optimised gear file reads back as another gear than the optimum".into()));
    }
    Ok(written)
}

fn num(x: f64) -> String {
    if x.is_finite() { format!("{x:.6}") } else { "none".into() }
}

/// One line per generation, under a line of units (as `touchdown export` writes its CSVs; the
/// objective's unit for the objective).
fn history_csv(optimum: &Optimum, unit: &str) -> String {
    let mut s = String::from(
        "generation,landings,best_objective,mean_objective,feasible,infeasible,best_violation,elapsed_s\n",
    );
    let _ = writeln!(s, "1,1,{unit},{unit},1,1,1,s");
    let cell = |x: f64| if x.is_finite() { format!("{x:?}") } else { String::new() };
    for r in &optimum.history {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{}",
            r.generation,
            r.landings,
            cell(r.best_objective),
            cell(r.mean_objective),
            r.feasible,
            r.infeasible,
            cell(r.best_violation),
            cell(r.elapsed_s)
        );
    }
    s
}

fn finite(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { Value::Null }
}

fn evaluation_json(problem: &Problem, e: &Evaluation) -> Value {
    let conditions: Vec<Value> = problem
        .conditions
        .iter()
        .zip(&e.conditions)
        .map(|(c, r)| {
            json!({
                "condition": c.label,
                "weight": c.weight,
                "status": r.status.as_str(),
                "value": r.value,
                "max_stroke_m": r.max_stroke_m,
                "violation": r.violation,
            })
        })
        .collect();
    json!({
        "objective": finite(e.objective),
        "feasible": e.score.feasible(),
        "violation": finite(e.score.violation),
        "conditions": conditions,
    })
}

fn summary_json(problem: &Problem, optimum: &Optimum, engine: &EngineInfo, plotted: usize) -> Value {
    let o = &problem.objective;
    let pin = match (&problem.pin, &optimum.design.pin) {
        (Some(p), Some(knots)) => {
            let t = p.table(knots);
            let (variable, clearance, hole) = match p.variable {
                PinVariable::Area => ("area", Value::Null, Value::Null),
                PinVariable::Clearance { orifice_diameter_m } => ("clearance", json!(knots), json!(orifice_diameter_m)),
            };
            json!({
                "variable": variable,
                "shape": if p.monotone { "monotone" } else { "piecewise_linear" },
                "stroke_m": p.stroke_m,
                "area_m2": t.area_m2[..t.len].to_vec(),
                "clearance_m": clearance,
                "orifice_diameter_m": hole,
                "lower_bound": p.lo,
                "upper_bound": p.hi,
            })
        }
        _ => Value::Null,
    };
    let variables: Vec<Value> = problem
        .variables
        .iter()
        .zip(&optimum.design.values)
        .map(|(v, x)| json!({ "key": v.setter.key(), "unit": v.setter.unit(), "value": x, "min": v.lo, "max": v.hi }))
        .collect();
    json!({
        "name": problem.name,
        "description": problem.description,
        "touchdown_version": crate::LONG_VERSION,
        "optimisation_file": problem.path.display().to_string(),
        "optimisation_sha256": problem.sha256,
        "gear_file": problem.gear_path.display().to_string(),
        "gear_sha256": problem.gear_sha256,
        "device": engine.device,
        "adapter": engine.adapter,
        "precision": engine.precision,
        "objective": { "metric": o.metric, "unit": o.unit, "goal": if o.maximise { "maximize" } else { "minimize" } },
        "max_stroke_limit_m": problem.max_stroke_m,
        "seed": problem.settings.seed,
        "population": problem.settings.population,
        "generations": problem.generations,
        "differential_weight": problem.settings.differential_weight,
        "crossover": problem.settings.crossover,
        "landings": optimum.landings,
        "evaluations_per_landing": optimum.evaluations as f64 / optimum.landings.max(1) as f64,
        "integration_s": optimum.integration_s,
        "wall_s": optimum.wall_s,
        "landings_per_second": optimum.landings as f64 / optimum.integration_s.max(f64::MIN_POSITIVE),
        "optimum": evaluation_json(problem, &optimum.evaluation),
        "baseline": evaluation_json(problem, &optimum.baseline),
        "pin": pin,
        "variables": variables,
        "plotted_condition": problem.conditions[plotted].label,
        "files": FILES,
    })
}

fn page(problem: &Problem, optimum: &Optimum, figs: &[Figure]) -> String {
    let o = &problem.objective;
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}: touchdown optimize</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>{}</h1>\n",
        esc(&problem.name),
        esc(&problem.name)
    );
    if let Some(d) = &problem.description {
        let _ = writeln!(h, "<p>{}</p>", esc(d));
    }
    let goal = if o.maximise { "Maximise" } else { "Minimise" };
    let _ = writeln!(
        h,
        "<p class=\"note\">{goal} <code>{}</code> ({}) of <code>{}</code>, weighted over {} condition(s), subject to a largest stroke of at most {:.6} m and no bottoming; {} landings, touchdown {}. The optimised gear file is <code>gear.toml</code>.</p>",
        esc(o.metric),
        esc(o.unit),
        esc(&problem.gear_path.display().to_string()),
        problem.conditions.len(),
        problem.max_stroke_m,
        optimum.landings,
        esc(crate::LONG_VERSION)
    );
    h.push_str("<h2>Conditions</h2>\n<table>\n<tr><th>condition</th><th>weight</th><th>gear file</th><th>optimised</th><th>status</th><th>largest stroke, m</th></tr>\n");
    for (i, c) in problem.conditions.iter().enumerate() {
        let value =
            |e: &Evaluation| e.conditions.get(i).and_then(|r| r.value).map_or("null".into(), |v| format!("{v:.5}"));
        let r = optimum.evaluation.conditions.get(i);
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td><td class=\"num\">{}</td></tr>",
            esc(&c.label),
            c.weight,
            value(&optimum.baseline),
            value(&optimum.evaluation),
            r.map_or("", |r| r.status.as_str()),
            r.and_then(|r| r.max_stroke_m).map_or("null".into(), |s| format!("{s:.5}"))
        );
    }
    let _ = writeln!(
        h,
        "<tr><th>weighted</th><td></td><td class=\"num\">{}</td><td class=\"num\">{}</td><td></td><td></td></tr>\n</table>",
        num(optimum.baseline.objective),
        num(optimum.evaluation.objective)
    );
    if let (Some(p), Some(knots)) = (&problem.pin, &optimum.design.pin) {
        let strut = &problem.template.file().gear.strut;
        let t = p.table(knots);
        h.push_str("<h2>Metering pin</h2>\n<table>\n<tr><th>knot</th><th>stroke, mm</th><th>net area before, mm^2</th><th>net area after, mm^2</th>");
        if matches!(p.variable, PinVariable::Clearance { .. }) {
            h.push_str("<th>diametral clearance, mm</th>");
        }
        h.push_str("</tr>\n");
        for (i, &s) in p.stroke_m.iter().enumerate() {
            let before = crate::model::strut::net_orifice_area_m2(strut, s, 1.0);
            let _ = write!(
                h,
                "<tr><td class=\"num\">{i}</td><td class=\"num\">{:.2}</td><td class=\"num\">{:.3}</td><td class=\"num\">{:.3}</td>",
                s * 1e3,
                before * 1e6,
                t.area_m2[i] * 1e6
            );
            if matches!(p.variable, PinVariable::Clearance { .. }) {
                let _ = write!(h, "<td class=\"num\">{:.4}</td>", knots[i] * 1e3);
            }
            h.push_str("</tr>\n");
        }
        h.push_str("</table>\n");
    }
    h.push_str("<h2>Plots</h2>\n");
    figures(&mut h, figs);
    h.push_str("</body>\n</html>\n");
    h
}
