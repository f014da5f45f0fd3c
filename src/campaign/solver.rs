//! The solver's options as users write them: the `[solver]` table of a campaign file and the
//! solver flags of `touchdown case`, both from one table of keys, [`SOLVER_KEYS`].
//!
//! ```toml
//! [solver]
//! method = "dopri5"        # or "rk4"
//! rtol = 1e-6              # dopri5 only
//! max_time = "0.5 s"       # or max_time_s = 0.5
//! max_impacts = 5
//! max_steps = 100_000
//! ```
//!
//! The table drives the campaign reader (unknown keys with a hint, each value checked), the
//! flags of `touchdown case` (`--max-time`, ...; `cli::SolverFlags`), the options a run records
//! ([`solver_record`]: `manifest.json`, the Parquet metadata, the checkpoint's identity) and, by
//! a test, the `[solver]` table of docs/reference.md. A new option of `SolverOptions` that
//! users set is one row here and one row in that table.

use std::fmt;
use std::path::Path;

use toml::Value;

use super::distributions::{closest, show};
use super::error::CampaignError;
use crate::gear::{Dimension, parse_quantity};
use crate::solver::{DEFAULT_RTOL, Method, SolverOptions};

/// The step of `rk4` when no `dt` is given, s.
pub const DEFAULT_DT_S: f64 = 1e-5;

/// What a solver key holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum KeyKind {
    /// One of these names.
    Choice(&'static [&'static str]),
    /// A plain number strictly between 0 and 1.
    Fraction,
    /// A time above 0 and below `below` s: `key = "0.5 s"` with a unit, or `key_s = 0.5`.
    Time {
        /// The time must be less than this, s (infinite for no bound).
        below: f64,
    },
    /// A whole number from 1 to `u32::MAX`.
    Count,
    /// `true` or `false`.
    Bool,
}

impl KeyKind {
    /// The placeholder of the flag's value in `--help`.
    pub fn value_name(self) -> &'static str {
        match self {
            KeyKind::Choice(_) => "NAME",
            KeyKind::Fraction => "X",
            KeyKind::Time { .. } => "S",
            KeyKind::Count => "N",
            KeyKind::Bool => "BOOL",
        }
    }
}

/// The value of a solver key.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum KeyValue {
    /// A choice.
    Name(&'static str),
    /// A fraction, or a time in s.
    Number(f64),
    /// A count.
    Count(u32),
    /// A switch.
    Bool(bool),
}

impl KeyValue {
    /// The value as JSON (the manifest's `solver`).
    pub fn to_json(self) -> serde_json::Value {
        match self {
            KeyValue::Name(s) => s.into(),
            KeyValue::Number(x) => x.into(),
            KeyValue::Count(n) => n.into(),
            KeyValue::Bool(b) => b.into(),
        }
    }

    // The reader makes each key's value of its kind, so a row's `set` meets only its own.
    fn name(self) -> &'static str {
        match self {
            KeyValue::Name(s) => s,
            other => unreachable!("{other:?} is not a choice"),
        }
    }

    fn number(self) -> f64 {
        match self {
            KeyValue::Number(x) => x,
            other => unreachable!("{other:?} is not a number"),
        }
    }

    fn count(self) -> u32 {
        match self {
            KeyValue::Count(n) => n,
            other => unreachable!("{other:?} is not a count"),
        }
    }
}

/// As recorded in the Parquet metadata and the checkpoint: a number in its shortest exact form.
impl fmt::Display for KeyValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            KeyValue::Name(s) => f.write_str(s),
            KeyValue::Number(x) => write!(f, "{x:?}"),
            KeyValue::Count(n) => write!(f, "{n}"),
            KeyValue::Bool(b) => write!(f, "{b}"),
        }
    }
}

/// One key of `[solver]`, which is also a flag of `touchdown case`.
#[derive(Clone, Copy, Debug)]
pub struct SolverKey {
    /// The key of `[solver]`; a time also has the form `<name>_s`, a number in s.
    pub name: &'static str,
    /// The flag of `touchdown case`, without the `--`.
    pub flag: &'static str,
    /// What it holds.
    pub kind: KeyKind,
    /// What it sets, for `--help`.
    pub help: &'static str,
    /// Its value in the options; `None` where it does not apply (`rtol` with `rk4`).
    pub get: fn(&SolverOptions) -> Option<KeyValue>,
    /// Sets it in the options, in which the keys above it are set already; `Err` says why it
    /// does not apply.
    pub set: fn(&mut SolverOptions, KeyValue) -> Result<(), String>,
}

/// Every key of `[solver]`, in the order they are applied: `method` first, since `rtol` and
/// `dt` belong to one method each.
pub const SOLVER_KEYS: &[SolverKey] = &[
    SolverKey {
        name: "method",
        flag: "method",
        kind: KeyKind::Choice(&["dopri5", "rk4"]),
        help: "Integration method: dopri5 (adaptive Dormand-Prince 5(4)) or rk4 (classical RK4 at the fixed step dt)",
        get: |o| {
            Some(KeyValue::Name(match o.method {
                Method::Dopri5 { .. } => "dopri5",
                Method::Rk4 { .. } => "rk4",
            }))
        },
        set: |o, v| {
            o.method = match v.name() {
                "rk4" => Method::Rk4 { dt_s: DEFAULT_DT_S },
                _ => Method::Dopri5 { rtol: DEFAULT_RTOL },
            };
            Ok(())
        },
    },
    SolverKey {
        name: "rtol",
        flag: "rtol",
        kind: KeyKind::Fraction,
        help: "Relative tolerance of dopri5, in (0, 1)",
        get: |o| match o.method {
            Method::Dopri5 { rtol } => Some(KeyValue::Number(rtol)),
            Method::Rk4 { .. } => None,
        },
        set: |o, v| match &mut o.method {
            Method::Dopri5 { rtol } => {
                *rtol = v.number();
                Ok(())
            }
            Method::Rk4 { .. } => Err("is the tolerance of the dopri5 method, but the method is rk4, which takes \
                                       fixed steps: remove it, or give the step as dt"
                .into()),
        },
    },
    SolverKey {
        name: "dt",
        flag: "dt",
        kind: KeyKind::Time { below: 1.0 },
        help: "Fixed step of rk4, in (0, 1) s; 1e-5 s unless given",
        get: |o| match o.method {
            Method::Rk4 { dt_s } => Some(KeyValue::Number(dt_s)),
            Method::Dopri5 { .. } => None,
        },
        set: |o, v| match &mut o.method {
            Method::Rk4 { dt_s } => {
                *dt_s = v.number();
                Ok(())
            }
            Method::Dopri5 { .. } => Err("is the step of the rk4 method, but the method is dopri5 (the default), \
                                          which sizes its own steps from rtol: choose rk4 as the method, or \
                                          remove it"
                .into()),
        },
    },
    SolverKey {
        name: "max_time",
        flag: "max-time",
        kind: KeyKind::Time { below: f64::INFINITY },
        help: "Longest simulated time; a ground profile's roll_distance may extend it",
        get: |o| Some(KeyValue::Number(o.max_time_s)),
        set: |o, v| {
            o.max_time_s = v.number();
            Ok(())
        },
    },
    SolverKey {
        name: "max_impacts",
        flag: "max-impacts",
        kind: KeyKind::Count,
        help: "Most tire contacts, the first impact and its bounces (a ground profile lifts the limit)",
        get: |o| Some(KeyValue::Count(o.max_impacts)),
        set: |o, v| {
            o.max_impacts = v.count();
            Ok(())
        },
    },
    SolverKey {
        name: "max_steps",
        flag: "max-steps",
        kind: KeyKind::Count,
        help: "Budget of attempted steps; a case that exhausts it has status max_steps",
        get: |o| Some(KeyValue::Count(o.max_steps)),
        set: |o, v| {
            o.max_steps = v.count();
            Ok(())
        },
    },
];

impl SolverKey {
    /// The forms of the key in `[solver]`: its name, and for a time also `<name>_s`.
    pub fn forms(&self) -> Vec<String> {
        match self.kind {
            KeyKind::Time { .. } => vec![self.name.to_string(), self.si_form()],
            _ => vec![self.name.to_string()],
        }
    }

    /// The key under which a run records the value: a time's SI form, else the name.
    pub fn record_key(&self) -> String {
        match self.kind {
            KeyKind::Time { .. } => self.si_form(),
            _ => self.name.to_string(),
        }
    }

    fn si_form(&self) -> String {
        format!("{}{}", self.name, Dimension::Time.si_suffix())
    }

    /// The help of the flag: what it sets, its values and its default.
    pub fn flag_help(&self) -> String {
        let time = matches!(self.kind, KeyKind::Time { .. });
        let mut help = self.help.to_string();
        if time {
            help += " (a number of s, or a value with a unit such as \"50 ms\")";
        }
        if let Some(v) = (self.get)(&SolverOptions::default()) {
            help += &format!(" [default: {v}{}]", if time { " s" } else { "" });
        }
        help
    }

    /// An example of the key with its default value, for messages (`max_impacts = 5`).
    fn example(&self) -> String {
        let value = match (self.kind, (self.get)(&SolverOptions::default())) {
            (KeyKind::Choice(names), _) => format!("\"{}\"", names[0]),
            (KeyKind::Time { .. }, Some(v)) => format!("\"{v} s\""),
            (KeyKind::Time { .. }, None) => format!("\"{}\"", Dimension::Time.example()),
            (_, Some(v)) => v.to_string(),
            (KeyKind::Fraction, None) => "0.5".into(),
            (KeyKind::Count, None) => "1".into(),
            (KeyKind::Bool, None) => "true".into(),
        };
        format!("{} = {value}", self.name)
    }

    /// Reads the value `v` given under the form `written`; `in_file` says whether it is a
    /// campaign key (whose messages may point to the other form) or a flag.
    fn read(&self, written: &str, v: &Value, in_file: bool) -> Result<KeyValue, String> {
        let shown = show(v);
        match self.kind {
            KeyKind::Choice(names) => {
                let Value::String(s) = v else {
                    return Err(format!("expected a string in quotes, such as {}, got {shown}", self.example()));
                };
                names.iter().find(|n| **n == s).map(|n| KeyValue::Name(n)).ok_or_else(|| {
                    let hint = closest(names, s).map_or(String::new(), |c| format!("did you mean \"{c}\"? "));
                    let list = names.iter().map(|n| format!("\"{n}\"")).collect::<Vec<_>>().join(" or ");
                    format!("unknown {} \"{s}\"; {hint}use {list}", self.name)
                })
            }
            KeyKind::Fraction => {
                let x = finite(v)
                    .ok_or_else(|| format!("expected a finite number such as {}, got {shown}", self.example()))?;
                if x > 0.0 && x < 1.0 {
                    Ok(KeyValue::Number(x))
                } else {
                    Err(format!("must be in (0, 1), got {shown}"))
                }
            }
            KeyKind::Time { below } => {
                let s = self.seconds(written, v, in_file)?;
                if s <= 0.0 {
                    Err(format!("must be a time > 0 s, got {shown}"))
                } else if s >= below {
                    Err(format!("must be below {below} s, got {shown}"))
                } else {
                    Ok(KeyValue::Number(s))
                }
            }
            KeyKind::Count => match v {
                Value::Integer(i) if *i < 1 => Err(format!("must be at least 1, got {i}")),
                Value::Integer(i) => {
                    u32::try_from(*i).map(KeyValue::Count).map_err(|_| format!("must be at most {}, got {i}", u32::MAX))
                }
                _ => Err(format!("expected a whole number such as {}, got {shown}", self.example())),
            },
            KeyKind::Bool => match v {
                Value::Boolean(b) => Ok(KeyValue::Bool(*b)),
                _ => Err(format!("expected true or false, such as {}, got {shown}", self.example())),
            },
        }
    }

    /// A time in s, from the bare form (a string with a unit) or the SI form (a number).
    fn seconds(&self, written: &str, v: &Value, in_file: bool) -> Result<f64, String> {
        let si = self.si_form();
        let d = Dimension::Time;
        match (written == si, v) {
            (false, Value::String(s)) => parse_quantity(s, d).map_err(|e| e.describe(in_file.then_some(si.as_str()))),
            (false, Value::Integer(_) | Value::Float(_)) => Err(format!(
                "expected a time with a unit such as \"{}\", got the plain number {}; write the unit in a string, \
                 or use {si} for a number in s",
                d.example(),
                show(v)
            )),
            (true, Value::String(s)) => Err(format!(
                "{si} takes a plain number in s, got the string \"{s}\"; for a value with a unit write {} = \"{s}\"",
                self.name
            )),
            (true, v) => {
                finite(v).ok_or_else(|| format!("expected a finite number of s such as {si} = 0.5, got {}", show(v)))
            }
            (false, v) => Err(format!("expected a time such as \"{}\", got {}", d.example(), show(v))),
        }
    }
}

/// A finite number (integer or float).
fn finite(v: &Value) -> Option<f64> {
    match v {
        Value::Integer(i) => Some(*i as f64),
        Value::Float(x) if x.is_finite() => Some(*x),
        _ => None,
    }
}

/// The keys of `keys` as a list for messages: `method, rtol, dt (or dt_s), ...`.
fn key_list(keys: &[SolverKey]) -> String {
    let forms = |k: &SolverKey| match k.forms().as_slice() {
        [one] => one.clone(),
        [bare, rest @ ..] => format!("{bare} (or {})", rest.join(", ")),
        [] => unreachable!("a key has a form"),
    };
    keys.iter().map(forms).collect::<Vec<_>>().join(", ")
}

/// Reads the table `value` with `keys` into options (the defaults where a key is absent);
/// `Err` holds the key as written ("" for the table) and the problem.
fn read_table(keys: &[SolverKey], value: &Value) -> Result<SolverOptions, (String, String)> {
    let Value::Table(table) = value else {
        let problem = format!("expected a table [solver] of {}, got {}", key_list(keys), show(value));
        return Err((String::new(), problem));
    };
    let forms: Vec<String> = keys.iter().flat_map(SolverKey::forms).collect();
    if let Some(k) = table.keys().find(|k| !forms.contains(k)) {
        let names: Vec<&str> = forms.iter().map(String::as_str).collect();
        let hint = closest(&names, k).map_or(String::new(), |c| format!("did you mean \"{c}\"? "));
        return Err((k.clone(), format!("unknown key; {hint}[solver] has {}", key_list(keys))));
    }
    let mut opts = SolverOptions::default();
    for key in keys {
        let given: Vec<(String, &Value)> =
            key.forms().into_iter().filter_map(|f| table.get(&f).map(|v| (f, v))).collect();
        match given.as_slice() {
            [] => {}
            [(written, v)] => {
                let value = key.read(written, v, true).map_err(|p| (written.clone(), p))?;
                (key.set)(&mut opts, value).map_err(|p| (written.clone(), p))?;
            }
            [(first, _), (second, _), ..] => {
                return Err((second.clone(), format!("given twice, as {first} and as {second}; keep one")));
            }
        }
    }
    Ok(opts)
}

/// Reads `[solver]` of the campaign file `path`.
pub(crate) fn read_solver(path: &Path, value: &Value) -> Result<SolverOptions, CampaignError> {
    read_table(SOLVER_KEYS, value).map_err(|(key, problem)| CampaignError::Bad {
        path: path.to_path_buf(),
        key: if key.is_empty() { "solver".into() } else { format!("solver.{key}") },
        problem,
    })
}

/// The options of the flags `given` (each key's name and the value as typed, from
/// `cli::SolverFlags`), applied in the order of [`SOLVER_KEYS`] whatever the order typed. A
/// number given for a time is in s; `Err` names the flag and its value.
pub fn solver_from_flags(given: &[(&str, String)]) -> Result<SolverOptions, String> {
    let mut opts = SolverOptions::default();
    for key in SOLVER_KEYS {
        let Some((_, text)) = given.iter().find(|(name, _)| *name == key.name) else { continue };
        // As `--set` reads a VALUE: a TOML value if it is one, else a bare string.
        let v = text.trim().parse::<Value>().unwrap_or_else(|_| Value::String(text.trim().to_string()));
        let written = match (key.kind, &v) {
            (KeyKind::Time { .. }, Value::Integer(_) | Value::Float(_)) => key.si_form(),
            _ => key.name.to_string(),
        };
        let flag = |problem: String| format!("--{} {text}: {problem}", key.flag);
        let value = key.read(&written, &v, false).map_err(flag)?;
        (key.set)(&mut opts, value).map_err(flag)?;
    }
    Ok(opts)
}

/// The options as a run records them: each key that applies (`rtol` only with `dopri5`) under
/// its record key (`max_time_s`), in the order of [`SOLVER_KEYS`].
pub fn solver_record(opts: &SolverOptions) -> Vec<(String, KeyValue)> {
    SOLVER_KEYS.iter().filter_map(|k| (k.get)(opts).map(|v| (k.record_key(), v))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> Result<SolverOptions, String> {
        let t: toml::Table = text.parse().unwrap();
        read_solver(Path::new("c.toml"), &t["solver"]).map_err(|e| e.to_string())
    }

    #[test]
    fn every_key_reads_into_its_option() {
        let o =
            read("[solver]\nmethod = \"rk4\"\ndt = \"0.02 ms\"\nmax_time = \"500 ms\"\nmax_impacts = 3\nmax_steps = 7")
                .unwrap();
        assert_eq!(o.method, Method::Rk4 { dt_s: 2e-5 });
        assert_eq!((o.max_time_s, o.max_impacts, o.max_steps), (0.5, 3, 7));
        let o = read("[solver]\nrtol = 1e-8\nmax_time_s = 1").unwrap();
        assert_eq!((o.method, o.max_time_s), (Method::Dopri5 { rtol: 1e-8 }, 1.0));
        assert_eq!(read("[solver]").unwrap(), SolverOptions::default());
    }

    #[test]
    fn mistakes_name_the_key_and_the_problem() {
        let cases = [
            (
                "rtoll = 1e-6",
                "solver.rtoll: unknown key; did you mean \"rtol\"? [solver] has method, rtol, dt (or dt_s)",
            ),
            (
                "method = \"rk5\"",
                "solver.method: unknown method \"rk5\"; did you mean \"rk4\"? use \"dopri5\" or \"rk4\"",
            ),
            ("rtol = 0", "solver.rtol: must be in (0, 1), got 0"),
            ("rtol = 1.0", "solver.rtol: must be in (0, 1), got 1.0"),
            ("rtol = nan", "solver.rtol: expected a finite number such as rtol = 1e-6, got NaN"),
            (
                "method = \"rk4\"\nrtol = 1e-6",
                "solver.rtol: is the tolerance of the dopri5 method, but the method is rk4",
            ),
            ("dt = \"1e-5 s\"", "solver.dt: is the step of the rk4 method, but the method is dopri5 (the default)"),
            ("method = \"rk4\"\ndt_s = 1", "solver.dt_s: must be below 1 s, got 1"),
            ("max_time = \"0 s\"", "solver.max_time: must be a time > 0 s, got \"0 s\""),
            ("max_time_s = -1", "solver.max_time_s: must be a time > 0 s, got -1"),
            (
                "max_time = \"2 m\"",
                "solver.max_time: expected a time such as \"0.5 s\" or max_time_s = 0.5, got \"2 m\" (a length)",
            ),
            ("max_time = 2", "solver.max_time: expected a time with a unit such as \"0.5 s\", got the plain number 2"),
            ("max_time_s = \"2 s\"", "solver.max_time_s: max_time_s takes a plain number in s, got the string \"2 s\""),
            (
                "max_time = \"1 s\"\nmax_time_s = 1",
                "solver.max_time_s: given twice, as max_time and as max_time_s; keep one",
            ),
            ("max_impacts = 2.5", "solver.max_impacts: expected a whole number such as max_impacts = 5, got 2.5"),
            ("max_impacts = \"5\"", "solver.max_impacts: expected a whole number such as max_impacts = 5, got \"5\""),
            ("max_steps = 0", "solver.max_steps: must be at least 1, got 0"),
            ("max_steps = 5_000_000_000", "solver.max_steps: must be at most 4294967295, got 5000000000"),
        ];
        for (body, expected) in cases {
            let e = read(&format!("[solver]\n{body}")).unwrap_err();
            assert!(e.starts_with("c.toml: ") && e.contains(expected), "{body}: {e}");
        }
        let e = read("solver = 3").unwrap_err();
        assert!(e.contains("c.toml: solver: expected a table [solver] of method, rtol"), "{e}");
    }

    #[test]
    fn flags_read_as_the_table_in_its_order() {
        let given = [("dt", "2e-5".to_string()), ("method", "rk4".to_string()), ("max_time", "50 ms".to_string())];
        let o = solver_from_flags(&given).unwrap();
        assert_eq!((o.method, o.max_time_s), (Method::Rk4 { dt_s: 2e-5 }, 0.05));
        let e = solver_from_flags(&[("max_time", "0".into())]).unwrap_err();
        assert_eq!(e, "--max-time 0: must be a time > 0 s, got 0");
        let e = solver_from_flags(&[("max_time", "fast".into())]).unwrap_err();
        assert!(e.starts_with("--max-time fast: expected a time such as \"0.5 s\", got \"fast\""), "{e}");
        let e = solver_from_flags(&[("dt", "1e-5".into())]).unwrap_err();
        assert!(e.starts_with("--dt 1e-5: is the step of the rk4 method"), "{e}");
        let e = solver_from_flags(&[("max_steps", "1.5".into())]).unwrap_err();
        assert!(e.starts_with("--max-steps 1.5: expected a whole number"), "{e}");
    }

    #[test]
    fn the_record_holds_the_keys_that_apply_in_si() {
        let shown =
            |o: &SolverOptions| solver_record(o).iter().map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>().join(" ");
        assert_eq!(
            shown(&SolverOptions::default()),
            "method=dopri5 rtol=1e-6 max_time_s=2.0 max_impacts=5 max_steps=100000"
        );
        let rk4 = SolverOptions { method: Method::Rk4 { dt_s: 1e-4 }, ..SolverOptions::default() };
        assert_eq!(shown(&rk4), "method=rk4 dt_s=0.0001 max_time_s=2.0 max_impacts=5 max_steps=100000");
    }

    /// The flags are the keys with dashes, and each key's default reads back as itself.
    #[test]
    fn each_key_is_its_flag_and_its_default_reads_back() {
        for key in SOLVER_KEYS {
            assert_eq!(key.flag, key.name.replace('_', "-"), "{}", key.name);
        }
        let record = solver_record(&SolverOptions::default());
        let given: Vec<(&str, String)> = SOLVER_KEYS
            .iter()
            .filter_map(|k| record.iter().find(|(r, _)| *r == k.record_key()).map(|(_, v)| (k.name, v.to_string())))
            .collect();
        assert_eq!(solver_from_flags(&given).unwrap(), SolverOptions::default());
    }

    /// A switch (the kind a future end criterion takes) reads `true` and `false`, and nothing else.
    #[test]
    fn a_switch_reads_booleans() {
        let switch = SolverKey {
            name: "exact_flights",
            flag: "exact-flights",
            kind: KeyKind::Bool,
            help: "",
            get: |o| Some(KeyValue::Bool(o.exact_flights)),
            // As a switch of `SOLVER_KEYS` would set its option.
            set: |o, v| {
                o.exact_flights = v == KeyValue::Bool(true);
                Ok(())
            },
        };
        let read = |text: &str| {
            let t: toml::Table = text.parse().unwrap();
            read_table(&[switch], &t["solver"])
        };
        assert!(!read("[solver]\nexact_flights = false").unwrap().exact_flights);
        let (key, problem) = read("[solver]\nexact_flights = 1").unwrap_err();
        assert_eq!(
            (key.as_str(), problem.as_str()),
            ("exact_flights", "expected true or false, such as exact_flights = true, got 1")
        );
    }
}
