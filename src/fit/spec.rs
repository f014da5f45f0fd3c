//! The fit file (TOML): the gear, the keys to fit with their bounds, and the drop tests with
//! their landing conditions, CSV files, channels and noise (docs/reference.md, Fit files).
//!
//! Paths are relative to the fit file. Key values are numbers in the key's own unit (as a
//! campaign's inputs: `strut.orifice_area_m2` in m^2, `strut.inclination_deg` in degrees) or
//! strings with a unit (`"0.08 in^2"`). Unknown keys are errors with a "did you mean" hint.

use std::path::{Path, PathBuf};

use toml::{Table, Value};

use super::data::{DropTestData, channel_names, read_drop_test};
use super::error::FitError;
use super::lm::{LmOptions, Param};
use crate::engine::EngineInfo;
use crate::gear::{Dimension, GearError, GearTemplate, Setter, parse_quantity, toml_problem, unit_in_si};
use crate::input::InputKind;
use crate::solver::{Method, SolverOptions};

/// Relative tolerance of the solver in a fit unless `[solver]` gives one: well below the
/// finite-difference step, so the differences see the keys and not the step control.
pub const FIT_RTOL: f64 = 1e-9;
/// Longest solver step in a fit unless `[options] max_step` gives one, s: the model's history
/// is interpolated linearly onto the tests' times. At 0.1 ms that interpolation moved two
/// strongly correlated keys (the upper and lower bearing friction, correlation -0.99) by 1e-4
/// of their values in a clean synthetic fit; at 0.05 ms by 2e-5. A 2 s landing then takes
/// 40,000 steps, within the default step budget.
pub const FIT_MAX_STEP_S: f64 = 5e-5;
/// The solver's relative tolerance on the GPU path (f32, `--device gpu`): f32 resolves 6e-8, and
/// at 1e-5 (steps of at most `FIT_GPU_MAX_STEP_S`) a drop's sampled ground force is within 2e-6
/// of its peak of the f64 path's at `FIT_RTOL`, and its difference over a change of 1e-3 in the
/// discharge coefficient within 0.1 % of f64's (lavapipe, the NACA 1154 gear with friction).
pub const FIT_GPU_RTOL: f64 = 1e-5;
/// Longest solver step on the GPU path, s: the samples are the dense output, so the step need
/// not be `FIT_MAX_STEP_S` (which serves the history's lines), and fewer steps gather less f32
/// rounding.
pub const FIT_GPU_MAX_STEP_S: f64 = 1e-3;
/// Smallest finite-difference step on the GPU path, relative: a difference over 1e-5 of a key
/// is within f32's noise (5 to 10 % off f64's), over 1e-3 within 0.1 %.
pub const FIT_GPU_REL_STEP: f64 = 1e-3;
/// The defaults of `[options]`.
pub const DEFAULT_LM: LmOptions = LmOptions { max_iterations: 50, rel_step: 1e-5, ftol: 1e-10, xtol: 1e-8 };

/// A key to fit.
#[derive(Clone, Debug)]
pub struct FitKey {
    /// The gear key, resolved.
    pub setter: Setter,
    /// Start, bounds and typical size, in the key's unit.
    pub param: Param,
}

/// A measured drop test with its landing.
#[derive(Clone, Debug)]
pub struct Test {
    /// Its name (`name`, else the CSV's stem).
    pub name: String,
    /// Its landing conditions and other gear keys: setters and their values (key units).
    pub setters: Vec<Setter>,
    /// The values of `setters`.
    pub values: Vec<f64>,
    /// The CSV as read.
    pub data: DropTestData,
    /// The channels fitted: indices into `data.channels`.
    pub channels: Vec<usize>,
    /// The weight of each fitted channel, per unit of its history column.
    pub weights: Vec<f64>,
    /// Whether each weight comes from a given noise (else the channel's range).
    pub from_noise: Vec<bool>,
}

/// A fit file, read and checked, its CSVs read.
#[derive(Clone, Debug)]
pub struct FitPlan {
    /// `name`, else the fit file's stem.
    pub name: String,
    /// The fit file.
    pub path: PathBuf,
    /// The gear file, as the fit file names it resolved against the fit file's folder.
    pub gear_path: PathBuf,
    /// The gear file, read once.
    pub template: GearTemplate,
    /// The gear file's text (for the fitted gear).
    pub gear_text: String,
    /// The keys fitted.
    pub keys: Vec<FitKey>,
    /// The drop tests.
    pub tests: Vec<Test>,
    /// The solver's options for every landing of the fit (with the history recorded).
    pub solver: SolverOptions,
    /// The iteration's options.
    pub lm: LmOptions,
    /// A measured value this near a jump of the model, s, is left out of an iteration: the
    /// solver's longest step (`on_gpu` widens it to the GPU path's).
    pub jump_guard_s: f64,
    /// Where the candidates' landings run, when not the CPU path (set with `on_gpu`'s
    /// options by `touchdown fit --device gpu`): the engine's record and its solver options.
    pub device: Option<(EngineInfo, SolverOptions)>,
}

/// A test's fitted channels (indices into its CSV's), their weights, and whether each weight
/// comes from a given noise.
type Weighted = (Vec<usize>, Vec<f64>, Vec<bool>);

/// The closest of `known` to `key` (`campaign::closest`, as for every input file), as a hint.
fn hint(known: &[&str], key: &str) -> String {
    crate::campaign::closest(known, key)
        .map_or_else(|| format!("the keys here are {}", known.join(", ")), |k| format!("did you mean {k:?}?"))
}

/// Reads a fit file: the gear, the keys and every drop test's CSV.
pub fn load_fit(path: &Path) -> Result<FitPlan, FitError> {
    let io = |source| FitError::Io { path: path.to_path_buf(), what: "fit file", source };
    let text = crate::input::read(path, InputKind::Fit).and_then(crate::input::text).map_err(io)?;
    let table: Table = text.parse().map_err(|e: toml::de::Error| {
        let mut offset = e.span().map_or(0, |s| s.start.min(text.len()));
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        let before = &text[..offset];
        FitError::Syntax {
            path: path.to_path_buf(),
            line: before.matches('\n').count() + 1,
            column: before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1,
            message: toml_problem(&e, &text),
        }
    })?;
    Reader { path }.plan(&table)
}

/// Reads the tables of one fit file, naming it in errors.
struct Reader<'a> {
    path: &'a Path,
}

impl Reader<'_> {
    fn bad(&self, key: impl Into<String>, problem: impl Into<String>) -> FitError {
        FitError::Bad { path: self.path.to_path_buf(), key: key.into(), problem: problem.into() }
    }

    fn gear(&self, key: impl Into<String>, e: GearError) -> FitError {
        FitError::Gear { path: self.path.to_path_buf(), key: key.into(), source: Box::new(e) }
    }

    /// Refuses keys of `table` (at `at`) that are not in `known`.
    fn only(&self, table: &Table, at: &str, known: &[&str]) -> Result<(), FitError> {
        match table.keys().find(|k| !known.contains(&k.as_str())) {
            Some(k) => Err(self.bad(join(at, k), format!("unknown key; {}", hint(known, k)))),
            None => Ok(()),
        }
    }

    fn text<'t>(&self, table: &'t Table, at: &str, key: &str) -> Result<Option<&'t str>, FitError> {
        match table.get(key) {
            None => Ok(None),
            Some(Value::String(s)) => Ok(Some(s)),
            Some(_) => Err(self.bad(join(at, key), "expected a string")),
        }
    }

    fn number(&self, table: &Table, at: &str, key: &str) -> Result<Option<f64>, FitError> {
        match table.get(key) {
            None => Ok(None),
            Some(Value::Float(v)) if v.is_finite() => Ok(Some(*v)),
            Some(Value::Integer(v)) => Ok(Some(*v as f64)),
            Some(_) => Err(self.bad(join(at, key), "expected a finite number")),
        }
    }

    /// A path relative to the fit file's folder.
    fn relative(&self, p: &str) -> PathBuf {
        self.path.parent().unwrap_or(Path::new("")).join(p)
    }

    /// A value of the key `s`: a number in the key's unit, or a string with a unit.
    fn key_value(&self, s: &Setter, value: &Value, at: &str) -> Result<f64, FitError> {
        match value {
            Value::Float(v) if v.is_finite() => Ok(*v),
            Value::Integer(v) => Ok(*v as f64),
            Value::String(text) if s.dimension() != Dimension::Dimensionless => {
                parse_quantity(text, s.dimension()).map(|si| si / s.to_si(1.0)).map_err(|e| self.bad(at, e.to_string()))
            }
            _ => Err(self.bad(
                at,
                match s.unit() {
                    "" => "expected a number".to_string(),
                    u => format!("expected a number in {u} or a string with a unit"),
                },
            )),
        }
    }

    fn plan(&self, table: &Table) -> Result<FitPlan, FitError> {
        self.only(table, "", &["name", "gear", "keys", "tests", "solver", "options"])?;
        let name = match self.text(table, "", "name")? {
            Some(n) => n.to_string(),
            None => self.path.file_stem().map_or_else(|| "fit".into(), |s| s.to_string_lossy().into_owned()),
        };
        let gear = self.text(table, "", "gear")?.ok_or_else(|| self.bad("gear", "missing: name the gear file"))?;
        let gear_path = self.relative(gear);
        // Read once: the fitted gear file is this text with the fitted keys set.
        let gear_text = crate::input::read(&gear_path, InputKind::Gear)
            .and_then(crate::input::text)
            .map_err(|source| self.gear("gear", GearError::Io { path: gear_path.clone(), source }))?;
        let template = GearTemplate::parse(&gear_text, &gear_path).map_err(|e| self.gear("gear", e))?;
        let keys = self.keys(table, &template)?;
        let tests = self.tests(table, &template, &keys)?;
        let (solver, lm) = self.options(table)?;
        let residuals: usize = tests.iter().map(|t| t.channels.len() * t.data.t_s.len()).sum();
        if residuals <= keys.len() {
            return Err(self.bad(
                "tests",
                format!("{residuals} measured values for {} keys: a fit needs more values than keys", keys.len()),
            ));
        }
        let jump_guard_s = solver.max_step_s;
        Ok(FitPlan {
            name,
            path: self.path.to_path_buf(),
            gear_path,
            template,
            gear_text,
            keys,
            tests,
            solver,
            lm,
            jump_guard_s,
            device: None,
        })
    }

    fn keys(&self, table: &Table, template: &GearTemplate) -> Result<Vec<FitKey>, FitError> {
        let Some(Value::Array(items)) = table.get("keys") else {
            return Err(self.bad("keys", "missing: give the keys to fit as [[keys]] tables with key = \"...\""));
        };
        if items.is_empty() {
            return Err(self.bad("keys", "empty: give at least one key to fit"));
        }
        let mut keys: Vec<FitKey> = Vec::new();
        for (i, item) in items.iter().enumerate() {
            let at = format!("keys.{i}");
            let Value::Table(t) = item else { return Err(self.bad(&at, "expected a table")) };
            self.only(t, &at, &["key", "initial", "min", "max", "typical"])?;
            let key = self.text(t, &at, "key")?.ok_or_else(|| self.bad(join(&at, "key"), "missing"))?;
            let setter = template.setter(key).map_err(|e| self.gear(join(&at, "key"), e))?;
            let key_at = join(&at, "key");
            if setter.parameter().starts_with("landing.") {
                return Err(
                    self.bad(key_at, format!("{key} is a landing condition, which each test gives; fit gear keys"))
                );
            }
            if setter.place_in_file().2.is_empty() {
                return Err(self.bad(
                    key_at,
                    format!(
                        "{key} cannot be fitted: it is one number of an array, and a fit sets keys that \
                         hold one number (an entry of an array of tables, such as tire.loading.0.coefficient, \
                         is one)"
                    ),
                ));
            }
            if let Some(k) = keys.iter().find(|k| k.setter.parameter() == setter.parameter()) {
                return Err(self.bad(key_at, format!("the same parameter as {}: fit each key once", k.setter.key())));
            }
            let value = |name: &str| t.get(name).map(|v| self.key_value(&setter, v, &join(&at, name))).transpose();
            let initial = match value("initial")? {
                Some(v) => v,
                None => template.value(&setter).ok_or_else(|| {
                    self.bad(join(&at, "initial"), format!("missing, and the gear file gives {key} no value"))
                })?,
            };
            let min = value("min")?.unwrap_or(f64::NEG_INFINITY);
            let max = value("max")?.unwrap_or(f64::INFINITY);
            if min >= max || !(min..=max).contains(&initial) {
                return Err(
                    self.bad(&at, format!("needs min < max with initial between them; got {min}, {max} and {initial}"))
                );
            }
            let typical = match value("typical")? {
                Some(v) if v > 0.0 => v,
                Some(_) => return Err(self.bad(join(&at, "typical"), "must be positive")),
                None if initial != 0.0 => initial.abs(),
                None => 1.0,
            };
            keys.push(FitKey { setter, param: Param { initial, min, max, typical } });
        }
        Ok(keys)
    }

    fn tests(&self, table: &Table, template: &GearTemplate, keys: &[FitKey]) -> Result<Vec<Test>, FitError> {
        let Some(Value::Array(items)) = table.get("tests") else {
            return Err(self.bad("tests", "missing: give the drop tests as [[tests]] tables with csv = \"...\""));
        };
        if items.is_empty() {
            return Err(self.bad("tests", "empty: give at least one drop test"));
        }
        let mut tests: Vec<Test> = Vec::new();
        for (i, item) in items.iter().enumerate() {
            let at = format!("tests.{i}");
            let Value::Table(t) = item else { return Err(self.bad(&at, "expected a table")) };
            let csv = self.text(t, &at, "csv")?.ok_or_else(|| self.bad(join(&at, "csv"), "missing: name the CSV"))?;
            let csv_path = self.relative(csv);
            let name = match self.text(t, &at, "name")? {
                Some(n) => n.to_string(),
                None => csv_path.file_stem().map_or_else(|| format!("test-{i}"), |s| s.to_string_lossy().into_owned()),
            };
            if name.is_empty() || name.contains(['/', '\\']) || tests.iter().any(|x| x.name == name) {
                return Err(
                    self.bad(join(&at, "name"), format!("{name:?}: give each test a name of its own, without slashes"))
                );
            }
            let (mut setters, mut values) = (Vec::new(), Vec::new());
            let mut sink_rate = template.file().landing.sink_rate_mps.is_some();
            let mut add = |key: &str, value: &Value, key_at: String, landing: bool| -> Result<(), FitError> {
                let s = template.setter(key).map_err(|e| self.gear(&key_at, e))?;
                if landing != s.parameter().starts_with("landing.") {
                    return Err(self.bad(
                        key_at,
                        if landing {
                            "unknown key of a test; its gear keys go in set = { ... }".to_string()
                        } else {
                            "a landing condition: give it in the test's table, not in set".to_string()
                        },
                    ));
                }
                if keys.iter().any(|k| k.setter.parameter() == s.parameter()) {
                    return Err(self.bad(key_at, "a fitted key: a test cannot set it"));
                }
                sink_rate |= s.sets_sink_rate();
                values.push(self.key_value(&s, value, &key_at)?);
                setters.push(s);
                Ok(())
            };
            for (k, v) in t {
                match k.as_str() {
                    "csv" | "name" | "channels" | "noise" => {}
                    "set" => {
                        let Value::Table(set) = v else { return Err(self.bad(join(&at, "set"), "expected a table")) };
                        for (sk, sv) in set {
                            add(sk, sv, format!("{at}.set.\"{sk}\""), false)?;
                        }
                    }
                    _ => add(k, v, join(&at, k), true)?,
                }
            }
            if !sink_rate {
                return Err(
                    self.bad(&at, "no sink rate: give sink_rate (or sink_rate_mps) here or in the gear's [landing]")
                );
            }
            let data = read_drop_test(&csv_path)?;
            let (channels, weights, from_noise) = self.channels(t, &at, &data)?;
            tests.push(Test { name, setters, values, data, channels, weights, from_noise });
        }
        Ok(tests)
    }

    /// The fitted channels of a test and their weights: 1 / noise where `noise` gives it, else
    /// 1 / the channel's range in the test.
    fn channels(&self, t: &Table, at: &str, data: &DropTestData) -> Result<Weighted, FitError> {
        let in_file: Vec<&str> = data.channels.iter().map(|c| c.name.as_str()).collect();
        let chosen: Vec<usize> = match t.get("channels") {
            None => (0..data.channels.len()).collect(),
            Some(Value::Array(names)) => names
                .iter()
                .enumerate()
                .map(|(j, n)| {
                    let key = format!("{at}.channels.{j}");
                    let n = n.as_str().ok_or_else(|| self.bad(&key, "expected a channel name"))?;
                    in_file.iter().position(|c| *c == n).ok_or_else(|| {
                        let all = channel_names();
                        let what = if all.contains(&n) { "not in the test's CSV" } else { "not a channel" };
                        self.bad(&key, format!("{n:?} is {what}; the CSV has {}", in_file.join(", ")))
                    })
                })
                .collect::<Result<_, _>>()?,
            Some(_) => return Err(self.bad(join(at, "channels"), "expected a list of channel names")),
        };
        if chosen.is_empty() {
            return Err(self.bad(join(at, "channels"), "no channel to fit: the CSV has only its time"));
        }
        let noise = match t.get("noise") {
            None => Table::new(),
            Some(Value::Table(n)) => n.clone(),
            Some(_) => return Err(self.bad(join(at, "noise"), "expected a table of channel = \"VALUE UNIT\"")),
        };
        let fitted: Vec<&str> = chosen.iter().map(|&j| in_file[j]).collect();
        if let Some(k) = noise.keys().find(|k| !fitted.contains(&k.as_str())) {
            return Err(
                self.bad(format!("{at}.noise.{k}"), format!("not a fitted channel; they are {}", fitted.join(", ")))
            );
        }
        let (mut weights, mut from_noise) = (Vec::new(), Vec::new());
        for &j in &chosen {
            let c = &data.channels[j];
            let w = match noise.get(&c.name) {
                Some(v) => {
                    let key = format!("{at}.noise.{}", c.name);
                    let sigma = self.noise(v, c.column_unit(), &key)?;
                    from_noise.push(true);
                    1.0 / sigma
                }
                None => {
                    let range = c.range();
                    if range <= 0.0 {
                        return Err(FitError::Data {
                            path: data.path.clone(),
                            row: 1,
                            column: c.header.clone(),
                            problem: format!(
                                "constant, so its range cannot weight it: give its noise in the fit file's {at}.noise, or leave it out of {at}.channels"
                            ),
                        });
                    }
                    from_noise.push(false);
                    1.0 / range
                }
            };
            weights.push(w);
        }
        Ok((chosen, weights, from_noise))
    }

    /// A noise level: "VALUE UNIT", in the history column's unit `unit`.
    fn noise(&self, v: &Value, unit: &str, key: &str) -> Result<f64, FitError> {
        let expected = || self.bad(key, format!("expected a positive value and its unit, as \"0.5 {unit}\""));
        let text = v.as_str().ok_or_else(expected)?.trim();
        let (number, u) = text.split_once(char::is_whitespace).unwrap_or((text, ""));
        let number: f64 = number.parse().map_err(|_| expected())?;
        let (factor, dims) = unit_in_si(u.trim()).map_err(|e| self.bad(key, e.to_string()))?;
        let (column_factor, column_dims) = unit_in_si(unit).expect("every history unit parses");
        if dims != column_dims {
            return Err(self.bad(key, format!("{} is {dims}, but the channel is {column_dims}", u.trim())));
        }
        let sigma = number * factor / column_factor;
        if !(sigma > 0.0 && sigma.is_finite()) {
            return Err(expected());
        }
        Ok(sigma)
    }

    fn options(&self, table: &Table) -> Result<(SolverOptions, LmOptions), FitError> {
        let mut solver = match table.get("solver") {
            None => SolverOptions { method: Method::Dopri5 { rtol: FIT_RTOL }, ..SolverOptions::default() },
            Some(v) => {
                let mut o = crate::campaign::read_solver(self.path, v).map_err(|e| match e {
                    crate::campaign::CampaignError::Bad { key, problem, .. } => self.bad(key, problem),
                    e => self.bad("solver", e.to_string()),
                })?;
                let gives_rtol = v.as_table().is_some_and(|t| t.contains_key("rtol"));
                if let (Method::Dopri5 { rtol }, false) = (&mut o.method, gives_rtol) {
                    *rtol = FIT_RTOL;
                }
                o
            }
        };
        solver.max_step_s = FIT_MAX_STEP_S;
        solver.record_history = true;
        let mut lm = DEFAULT_LM;
        if let Some(v) = table.get("options") {
            let Value::Table(t) = v else { return Err(self.bad("options", "expected a table")) };
            self.only(t, "options", &["max_iterations", "rel_step", "max_step"])?;
            if let Some(n) = self.number(t, "options", "max_iterations")? {
                if !(n >= 1.0 && n.fract() == 0.0 && n <= 10_000.0) {
                    return Err(self.bad("options.max_iterations", "must be a whole number from 1 to 10000"));
                }
                lm.max_iterations = n as usize;
            }
            if let Some(h) = self.number(t, "options", "rel_step")? {
                if !(h > 0.0 && h < 0.1) {
                    return Err(self.bad("options.rel_step", "must be in (0, 0.1)"));
                }
                lm.rel_step = h;
            }
            if let Some(text) = self.text(t, "options", "max_step")? {
                let s =
                    parse_quantity(text, Dimension::Time).map_err(|e| self.bad("options.max_step", e.to_string()))?;
                if !(s > 0.0 && s <= 0.01) {
                    return Err(self.bad("options.max_step", "must be in (0, 10 ms]"));
                }
                solver.max_step_s = s;
            }
        }
        if let Method::Dopri5 { rtol } = solver.method {
            if rtol * 10.0 > lm.rel_step {
                return Err(self.bad(
                    "options.rel_step",
                    format!(
                        "{} is not well above the solver's rtol {rtol}: the differences would see the step control",
                        lm.rel_step
                    ),
                ));
            }
        }
        Ok((solver, lm))
    }
}

fn join(at: &str, key: &str) -> String {
    if at.is_empty() { key.to_string() } else { format!("{at}.{key}") }
}

impl FitPlan {
    /// The solver options for the GPU path (f32): the adaptive method at `FIT_GPU_RTOL` with
    /// steps of at most `FIT_GPU_MAX_STEP_S` (a fixed step is kept), no history. The iteration
    /// takes finite differences of at least `FIT_GPU_REL_STEP`, and leaves out the values within
    /// `FIT_GPU_MAX_STEP_S` of a jump: a difference over 1e-3 of a key moves an event by some
    /// 1e-4 s, past the CPU path's guard of one of its steps.
    pub fn on_gpu(&mut self) -> SolverOptions {
        let method = match self.solver.method {
            Method::Dopri5 { .. } => Method::Dopri5 { rtol: FIT_GPU_RTOL },
            m => m,
        };
        self.lm.rel_step = self.lm.rel_step.max(FIT_GPU_REL_STEP);
        self.jump_guard_s = self.jump_guard_s.max(FIT_GPU_MAX_STEP_S);
        SolverOptions { method, max_step_s: FIT_GPU_MAX_STEP_S, record_history: false, ..self.solver }
    }
}
