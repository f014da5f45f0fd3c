//! `touchdown band-pass`: Bendix SN-64-1's simplified band-pass model on a gear file
//! (`analytic::band_pass`): the closed forms, the linearised system's eigenvalues and the bump
//! transient with the valve active and locked shut, once or over a sweep of one gear key.

use crate::cli::BandPassArgs;
use std::io::Write;
use std::path::Path;

use serde_json::{Value, json};

use crate::analytic::band_pass::{
    HalfSine, NullPressures, PlungerFrequency, Simplified, Spectrum, Transient, TransientOptions, eigenvalues,
    linearised, null_pressures, plunger_natural_frequency, transient,
};
use crate::error::Error;
use crate::gear::{Dimension, load_gear, parse_quantity, split_assignment};
use crate::output::OutputError;
use crate::output::atomic::AtomicFile;
use crate::units::{INCH, LBF};

/// Pa per psi.
const PSI: f64 = LBF / (INCH * INCH);

/// The flags read: the input and the run's settings, SI.
struct Settings {
    input: HalfSine,
    end_time_s: f64,
    at_stroke_m: f64,
    locked: bool,
}

/// Everything computed for one gear.
struct Analysis {
    model: Simplified,
    null: NullPressures,
    frequency: PlungerFrequency,
    spectrum: Spectrum,
    locked: Transient,
    /// `None` with `--locked`.
    active: Option<Transient>,
}

impl Analysis {
    /// The band-pass rise over the locked one.
    fn ratio(&self) -> Option<f64> {
        self.active.as_ref().map(|a| a.max_rise_pa / self.locked.max_rise_pa)
    }
}

/// Run the command.
pub fn band_pass(args: &BandPassArgs) -> Result<(), Error> {
    if let Some(h) = &args.history {
        if h.extension().and_then(|e| e.to_str()) != Some("csv") {
            return Err(Error::Input(format!(
                "--history {}: the time history is written as CSV: name a .csv file",
                h.display()
            )));
        }
        if args.sweep.is_some() {
            return Err(Error::Input("--history writes one run: it cannot be used with --sweep".into()));
        }
    }
    let settings = read_settings(args)?;
    let mut overrides = args.set.iter().map(|s| split_assignment(s)).collect::<Result<Vec<_>, _>>()?;
    let Some(sweep) = &args.sweep else {
        let (name, a) = analyse(&args.gear, &overrides, &settings, args.history.is_some())?;
        if let Some(h) = &args.history {
            write_history(h, a.active.as_ref().unwrap_or(&a.locked))?;
        }
        if args.json {
            println!("{}", analysis_json(&a, &settings, Some(&name)));
        } else {
            print_analysis(&args.gear, &name, &a, &settings);
            if let Some(h) = &args.history {
                let t = a.active.as_ref().unwrap_or(&a.locked);
                println!("\ntime history: {} ({} rows)", h.display(), t.history.len());
            }
        }
        return Ok(());
    };
    let (key, values) = sweep.split_once('=').ok_or_else(|| {
        Error::Input(format!("--sweep {sweep}: expected KEY=V1,V2,..., e.g. strut.band_pass.preload=50lb,100lb"))
    })?;
    let key = key.trim();
    let values: Vec<&str> = values.split(',').map(str::trim).collect();
    if key.is_empty() || values.iter().any(|v| v.is_empty()) {
        return Err(Error::Input(format!("--sweep {sweep}: expected KEY=V1,V2,... with a value between every comma")));
    }
    overrides.retain(|(k, _)| k != key);
    let mut rows = Vec::new();
    for value in &values {
        let mut ov = overrides.clone();
        ov.push((key.to_string(), value.to_string()));
        rows.push((*value, analyse(&args.gear, &ov, &settings, false)?.1));
    }
    if args.json {
        let rows: Vec<Value> = rows
            .iter()
            .map(|(v, a)| {
                let mut o = analysis_json(a, &settings, None);
                o["value"] = Value::from(*v);
                o
            })
            .collect();
        println!("{}", json!({ "gear": args.gear.display().to_string(), "sweep": key, "rows": rows }));
    } else {
        print_sweep(&args.gear, key, &rows, &settings);
    }
    Ok(())
}

/// A flag's quantity, SI, at least `min` (or above it, `strict`).
fn flag(name: &str, text: &str, dim: Dimension, min: f64, strict: bool) -> Result<f64, Error> {
    let v = parse_quantity(text, dim).map_err(|e| Error::Input(format!("--{name} {text}: {e}")))?;
    if v < min || (strict && v == min) {
        let bound = if strict { "positive" } else { "0 or more" };
        return Err(Error::Input(format!("--{name} {text}: must be {bound}")));
    }
    Ok(v)
}

fn read_settings(args: &BandPassArgs) -> Result<Settings, Error> {
    let input = HalfSine {
        stroke_rate_mps: flag("stroke-rate", &args.stroke_rate, Dimension::Velocity, 0.0, true)?,
        amplitude_m: flag("amplitude", &args.amplitude, Dimension::Length, 0.0, false)?,
        duration_s: flag("duration", &args.duration, Dimension::Time, 0.0, true)?,
    };
    let end_time_s = match &args.end_time {
        Some(t) => flag("end-time", t, Dimension::Time, 0.0, true)?,
        None => TransientOptions::new(input, false).end_time_s,
    };
    let at_stroke_m = flag("at-stroke", &args.at_stroke, Dimension::Length, 0.0, false)?;
    Ok(Settings { input, end_time_s, at_stroke_m, locked: args.locked })
}

/// The gear's model and everything computed on it: (gear name, analysis).
fn analyse(
    path: &Path,
    overrides: &[(String, String)],
    s: &Settings,
    record_history: bool,
) -> Result<(String, Analysis), Error> {
    let file = load_gear(path, overrides)?;
    let model = Simplified::from_gear(&file.gear, s.at_stroke_m).ok_or_else(|| {
        Error::Input(format!(
            "{}: the gear has no band-pass valve: add a [strut.band_pass] table (see campaigns/gears/a3j1-simplified.toml)",
            path.display()
        ))
    })?;
    let v0 = s.input.stroke_rate_mps;
    let opts = |locked: bool| TransientOptions {
        end_time_s: s.end_time_s,
        record_history,
        ..TransientOptions::new(s.input, locked)
    };
    let analysis = Analysis {
        model,
        null: null_pressures(&model, v0),
        frequency: plunger_natural_frequency(&model.valve),
        spectrum: eigenvalues(&linearised(&model, v0)),
        locked: transient(&model, &opts(true)),
        active: (!s.locked).then(|| transient(&model, &opts(false))),
    };
    Ok((file.name, analysis))
}

/// `v` to 6 significant digits, without trailing zeros: the flags' values as a reader typed them.
fn num(v: f64) -> String {
    let digits = (5 - v.abs().log10().floor() as i32).clamp(0, 12) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
}

fn hz(rad_s: f64) -> f64 {
    rad_s / (2.0 * std::f64::consts::PI)
}

/// The eigenvalues as `-446.2, -6650, -605 +- 12100i`.
fn eigen_text(s: &Spectrum) -> String {
    let mut parts: Vec<String> = s.values[..s.real].iter().map(|z| format!("{:.5}", z.re)).collect();
    for z in s.values[s.real..].iter().filter(|z| z.im > 0.0) {
        parts.push(format!("{:.5} +- {:.5}i", z.re, z.im));
    }
    parts.join(", ")
}

fn print_analysis(path: &Path, name: &str, a: &Analysis, s: &Settings) {
    let m = &a.model;
    let bp = &m.valve;
    println!("gear         {} ({name})", path.display());
    println!(
        "input        V0 {} in/s, half sine {} in over {} ms (peak rate {} in/s); to {} ms",
        num(s.input.stroke_rate_mps / INCH),
        num(s.input.amplitude_m / INCH),
        num(s.input.duration_s * 1e3),
        num(s.input.peak_rate_mps() / INCH),
        num(s.end_time_s * 1e3)
    );
    println!(
        "strut        at stroke {} in: Ao1 {} in^2 (C_d {}), Ap1 {} in^2, Vp1 {} in^3, rho {:.4e} lb*s^2/in^4 ({} kg/m^3)",
        num(s.at_stroke_m / INCH),
        num(m.main_area_m2 / (INCH * INCH)),
        num(m.main_discharge_coefficient),
        num(m.hydraulic_area_m2 / (INCH * INCH)),
        num(m.dynamic_volume_m3 / INCH.powi(3)),
        m.oil_density_kg_m3 / (LBF / INCH.powi(4)),
        num(m.oil_density_kg_m3)
    );
    println!(
        "null         (P1-P3)0 = {:.4} psi, (P1-P2)0 = {:.2} psi, (P3-P2)0 = {:.2} psi (eqs. 7-8; ratio {:.6} = 1/(1+(Ao3/Ao2)^2))",
        a.null.across_plunger_pa / PSI,
        a.null.dynamic_pa / PSI,
        a.null.control_pa / PSI,
        a.null.across_plunger_pa / a.null.dynamic_pa
    );
    let opening = m.opening_pressure_pa();
    println!(
        "opening      R/Ap3 = {:.4} psi (R {} lb on Ap3 {} in^2): {} at the null",
        opening / PSI,
        num(bp.preload_n / LBF),
        num(bp.plunger_area_m2 / (INCH * INCH)),
        if a.null.across_plunger_pa < opening { "shut" } else { "open" }
    );
    println!(
        "plunger      eq. 12: {:.2} rad/s ({:.2} Hz); without the spring {:.2} rad/s; damping {:.6} lb*s/in",
        a.frequency.full_rad_s,
        hz(a.frequency.full_rad_s),
        a.frequency.approximate_rad_s,
        bp.plunger_damping_n_s_per_m / (LBF / INCH)
    );
    let pair = a.spectrum.complex_pair().map_or(String::new(), |z| {
        format!(
            "; the pair's modulus {:.2} rad/s, {:+.2} % from eq. 12",
            z.norm(),
            100.0 * (z.norm() / a.frequency.full_rad_s - 1.0)
        )
    });
    println!("eigenvalues  {} 1/s: {}{pair}", eigen_text(&a.spectrum), a.spectrum.describe());
    println!();
    println!(
        "{:<12} {:<10} {:>14} {:>9} {:>14} {:>9} {:>9} {:>10} {:>8}",
        "transient", "valve", "max dP1 (psi)", "at (ms)", "max lift (in)", "openings", "closures", "reversals", "steps"
    );
    let row = |label: &str, t: &Transient| {
        println!(
            "{:<12} {:<10} {:>14.2} {:>9.4} {:>14.6} {:>9} {:>9} {:>10} {:>8}{}",
            "",
            label,
            t.max_rise_pa / PSI,
            t.time_max_rise_s * 1e3,
            t.max_lift_m / INCH,
            t.openings,
            t.closures,
            t.reversals,
            t.steps,
            if t.reached_end { "" } else { "  (stopped early: step limit)" }
        )
    };
    row("locked", &a.locked);
    if let Some(t) = &a.active {
        row("band-pass", t);
    }
    if let Some(r) = a.ratio() {
        println!("\nratio        {r:.4} (band-pass / locked max dP1)");
    }
}

fn print_sweep(path: &Path, key: &str, rows: &[(&str, Analysis)], s: &Settings) {
    println!("gear       {}", path.display());
    println!(
        "input      V0 {} in/s, half sine {} in over {} ms; one row per value of {key}",
        num(s.input.stroke_rate_mps / INCH),
        num(s.input.amplitude_m / INCH),
        num(s.input.duration_s * 1e3)
    );
    println!();
    println!(
        "{:<16} {:>12} {:>10} {:>9} {:>12} {:>13} {:>7} {:>12} {:>9} {:>10}",
        "value",
        "(P1-P3)0 psi",
        "R/Ap3 psi",
        "eq. 12 Hz",
        "locked psi",
        "band-pass psi",
        "ratio",
        "max lift in",
        "openings",
        "reversals"
    );
    for (v, a) in rows {
        let active = a.active.as_ref();
        let opt = |f: fn(&Transient) -> String| active.map_or("-".to_string(), f);
        println!(
            "{:<16} {:>12.4} {:>10.3} {:>9.1} {:>12.2} {:>13} {:>7} {:>12} {:>9} {:>10}",
            v,
            a.null.across_plunger_pa / PSI,
            a.model.opening_pressure_pa() / PSI,
            hz(a.frequency.full_rad_s),
            a.locked.max_rise_pa / PSI,
            opt(|t| format!("{:.2}", t.max_rise_pa / PSI)),
            a.ratio().map_or("-".to_string(), |r| format!("{r:.4}")),
            opt(|t| format!("{:.6}", t.max_lift_m / INCH)),
            opt(|t| t.openings.to_string()),
            opt(|t| t.reversals.to_string()),
        );
    }
}

fn transient_json(t: &Transient) -> Value {
    json!({
        "max_rise_pa": t.max_rise_pa,
        "time_max_rise_s": t.time_max_rise_s,
        "max_lift_m": t.max_lift_m,
        "openings": t.openings,
        "closures": t.closures,
        "reversals": t.reversals,
        "steps": t.steps,
        "rejected_steps": t.rejected_steps,
        "reached_end": t.reached_end,
    })
}

fn analysis_json(a: &Analysis, s: &Settings, name: Option<&str>) -> Value {
    let m = &a.model;
    let mut o = json!({
        "stroke_rate_mps": s.input.stroke_rate_mps,
        "amplitude_m": s.input.amplitude_m,
        "duration_s": s.input.duration_s,
        "end_time_s": s.end_time_s,
        "at_stroke_m": s.at_stroke_m,
        "main_area_m2": m.main_area_m2,
        "main_discharge_coefficient": m.main_discharge_coefficient,
        "hydraulic_area_m2": m.hydraulic_area_m2,
        "dynamic_volume_m3": m.dynamic_volume_m3,
        "oil_density_kg_m3": m.oil_density_kg_m3,
        "null_dynamic_pa": a.null.dynamic_pa,
        "null_control_pa": a.null.control_pa,
        "null_across_plunger_pa": a.null.across_plunger_pa,
        "opening_pressure_pa": m.opening_pressure_pa(),
        "plunger_frequency_rad_s": a.frequency.full_rad_s,
        "plunger_frequency_approximate_rad_s": a.frequency.approximate_rad_s,
        "eigenvalues": a.spectrum.values.iter().map(|z| json!([z.re, z.im])).collect::<Vec<_>>(),
        "eigenvalue_structure": a.spectrum.describe(),
        "two_real_one_complex_pair": a.spectrum.is_two_real_one_pair(),
        "locked": transient_json(&a.locked),
        "band_pass": a.active.as_ref().map_or(Value::Null, transient_json),
        "ratio": a.ratio(),
    });
    if let Some(n) = name {
        o["gear"] = Value::from(n);
    }
    o
}

/// The transient's history as CSV, SI: time, stroke rate, the valve's state and whether the
/// plunger is seated.
fn write_history(path: &Path, t: &Transient) -> Result<(), Error> {
    let mut f = AtomicFile::create(path)?;
    let io = |source| OutputError::Io { path: path.to_path_buf(), source };
    let mut text = String::from("t_s,stroke_rate_mps,p1_minus_p2_pa,p3_minus_p2_pa,lift_m,lift_rate_mps,seated\n");
    for r in &t.history {
        let [d1, d3, y, yd] = r.state;
        text += &format!("{},{},{d1},{d3},{y},{yd},{}\n", r.t_s, r.stroke_rate_mps, u8::from(r.seated));
    }
    f.file().write_all(text.as_bytes()).map_err(io)?;
    f.commit()?;
    Ok(())
}
