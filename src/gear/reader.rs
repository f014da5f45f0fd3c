//! Typed reading of one table of a gear file, with the dotted key and the file in every error.
//!
//! A `Section` is a TOML table plus its place in the file and its schema. Its getters return
//! `Ok(None)` for an absent key, resolve the two forms of a quantity key (string with a unit, or
//! SI-suffixed number), reject NaN and infinity, and turn every problem into a `GearError` that
//! says what to write instead. Range checks go through `Bound`.

use std::fmt;
use std::path::Path;

use toml::{Table, Value};

use super::dimension::Dimension;
use super::error::GearError;
use super::quantity::parse_quantity;
use super::schema::{self, Field, Form, Kind};

/// A number read from the file, in SI, with where it came from (for messages).
#[derive(Clone, Debug)]
pub(crate) struct Val {
    /// The value in SI units.
    pub v: f64,
    /// The dotted key as written (`strut.orifice_area_m2`).
    pub key: String,
    /// The value as written: `"3 psi"` (with quotes) or `5.2e-5`.
    pub shown: String,
}

/// An admissible range.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Bound {
    /// Greater than zero.
    Positive,
    /// Zero or more.
    NonNegative,
    /// Between `lo` and `hi`; `open` ends are excluded.
    Range { lo: f64, lo_open: bool, hi: f64, hi_open: bool },
}

impl Bound {
    fn holds(self, v: f64) -> bool {
        match self {
            Bound::Positive => v > 0.0,
            Bound::NonNegative => v >= 0.0,
            Bound::Range { lo, lo_open, hi, hi_open } => {
                (if lo_open { v > lo } else { v >= lo }) && (if hi_open { v < hi } else { v <= hi })
            }
        }
    }
}

impl fmt::Display for Bound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Bound::Positive => f.write_str("> 0"),
            Bound::NonNegative => f.write_str(">= 0"),
            Bound::Range { lo, lo_open, hi, hi_open } => {
                let (l, r) = (if lo_open { "(" } else { "[" }, if hi_open { ")" } else { "]" });
                write!(f, "in {l}{lo}, {hi}{r}")
            }
        }
    }
}

/// One table of the gear file.
pub(crate) struct Section<'a> {
    /// The gear file, for messages.
    pub path: &'a Path,
    /// Dotted place of the table ("" for the top level, `tire.loading[1]`).
    pub prefix: String,
    table: &'a Table,
    fields: &'static [Field],
}

impl<'a> Section<'a> {
    /// The top level of a parsed file.
    pub fn top(path: &'a Path, table: &'a Table) -> Self {
        Section { path, prefix: String::new(), table, fields: schema::TOP }
    }

    /// The top level of a parsed file of another schema (an airplane file).
    pub fn top_of(path: &'a Path, table: &'a Table, fields: &'static [Field]) -> Self {
        Section { path, prefix: String::new(), table, fields }
    }

    /// The dotted key of `name` in this table.
    pub fn key(&self, name: &str) -> String {
        schema::join(&self.prefix, name)
    }

    /// An error about `key` (already dotted).
    pub fn bad(&self, key: impl Into<String>, problem: impl Into<String>) -> GearError {
        GearError::BadValue { path: self.path.to_path_buf(), key: key.into(), problem: problem.into() }
    }

    /// The error for a required key that is absent.
    pub fn missing(&self, name: &str, what: &str) -> GearError {
        let place = match self.prefix.as_str() {
            "" => "at the top of the file".to_string(),
            p if p.contains('[') => format!("to {p}"),
            p => format!("to [{p}]"),
        };
        GearError::Missing { path: self.path.to_path_buf(), key: self.key(name), fix: format!("add {what} {place}") }
    }

    /// Whether any form of `name` is present.
    pub fn has(&self, name: &str) -> bool {
        self.field(name).forms().iter().any(|(k, _)| self.table.contains_key(k))
    }

    /// Checks `v` against `bound`.
    pub fn check(&self, val: &Val, bound: Bound) -> Result<f64, GearError> {
        if bound.holds(val.v) {
            Ok(val.v)
        } else {
            Err(self.bad(&val.key, format!("must be {bound}, got {}", val.shown)))
        }
    }

    fn field(&self, name: &str) -> &'static Field {
        let fields: &'static [Field] = self.fields;
        fields.iter().find(|f| f.name == name).expect("every key read is in the schema")
    }

    /// The one form of `name` present, if any; two forms are a conflict.
    fn single(&self, name: &str) -> Result<Option<(String, Form, &'a Value)>, GearError> {
        let table: &'a Table = self.table;
        let mut found = self.field(name).forms().into_iter().filter_map(|(k, form)| {
            let v = table.get(&k)?;
            Some((k, form, v))
        });
        let first = found.next();
        if let (Some((a, ..)), Some((b, ..))) = (&first, found.next()) {
            return Err(GearError::Conflict {
                path: self.path.to_path_buf(),
                key: self.key(name),
                first: a.clone(),
                second: b.clone(),
            });
        }
        Ok(first)
    }

    /// A quantity: `name = "<number> <unit>"` or `name<suffix> = <number>`.
    pub fn quantity(&self, name: &str) -> Result<Option<Val>, GearError> {
        let field = self.field(name);
        let Kind::Quantity(dim) = field.kind else { panic!("{name} is not a quantity in the schema") };
        match self.single(name)? {
            None => Ok(None),
            Some((k, form, v)) => self.quantity_value(field, dim, &k, form, v).map(Some),
        }
    }

    /// A required quantity.
    pub fn require_quantity(&self, name: &str) -> Result<Val, GearError> {
        let field = self.field(name);
        let (Kind::Quantity(d) | Kind::Quantities(d)) = field.kind else { panic!("{name} is not a quantity") };
        let what = format!("{name} = \"{}\" or {} = {}", d.example(), field.si_key(), d.si_example());
        self.quantity(name)?.ok_or_else(|| self.missing(name, &what))
    }

    /// An array of quantities: `name = ["0 in", ...]` or `name<suffix> = [0.0, ...]`.
    pub fn quantities(&self, name: &str) -> Result<Option<Vec<Val>>, GearError> {
        let field = self.field(name);
        let Kind::Quantities(dim) = field.kind else { panic!("{name} is not a quantity array in the schema") };
        let Some((k, form, v)) = self.single(name)? else {
            return Ok(None);
        };
        let Value::Array(items) = v else {
            let example = match form {
                Form::Bare => format!("[\"{}\", ...]", dim.example()),
                Form::Si(_) => format!("[{}, ...]", dim.si_example()),
            };
            return Err(self.bad(self.key(&k), format!("expected an array such as {k} = {example}, got {}", show(v))));
        };
        let vals =
            items.iter().enumerate().map(|(i, item)| self.quantity_value(field, dim, &format!("{k}[{i}]"), form, item));
        vals.collect::<Result<Vec<_>, _>>().map(Some)
    }

    /// A required array of quantities.
    pub fn require_quantities(&self, name: &str) -> Result<Vec<Val>, GearError> {
        let field = self.field(name);
        let Kind::Quantities(d) = field.kind else { panic!("{name} is not a quantity array") };
        let what = format!("{name} = [\"{}\", ...] or {} = [{}, ...]", d.example(), field.si_key(), d.si_example());
        self.quantities(name)?.ok_or_else(|| self.missing(name, &what))
    }

    fn quantity_value(&self, field: &Field, dim: Dimension, k: &str, form: Form, v: &Value) -> Result<Val, GearError> {
        let key = self.key(k);
        match (form, v) {
            (Form::Bare, Value::String(s)) => match parse_quantity(s, dim) {
                Ok(x) => Ok(Val { v: x, key, shown: format!("\"{s}\"") }),
                Err(error) => Err(GearError::Quantity {
                    path: self.path.to_path_buf(),
                    key,
                    si_key: field.si_key(),
                    error: Box::new(error),
                }),
            },
            (Form::Bare, Value::Integer(_) | Value::Float(_)) => Err(self.bad(
                key,
                format!(
                    "expected {} with a unit such as \"{}\", got the plain number {}; write the unit in a \
                     string, or use {} for a number in {}",
                    dim.noun(),
                    dim.example(),
                    show(v),
                    field.si_key(),
                    dim.si_unit()
                ),
            )),
            (Form::Si(factor), Value::Integer(_) | Value::Float(_)) => {
                let x = self.finite(&key, v)?;
                Ok(Val { v: x * factor, key, shown: show(v) })
            }
            (Form::Si(_), Value::String(s)) => Err(self.bad(
                key,
                format!(
                    "{k} takes a plain number in {}, got the string \"{s}\"; for a value with a unit write {} = \"{s}\"",
                    suffix_unit(k, dim),
                    field.name
                ),
            )),
            _ => Err(self.bad(key, format!("expected {} such as \"{}\", got {}", dim.noun(), dim.example(), show(v)))),
        }
    }

    /// A plain number (integer or float, finite).
    pub fn number(&self, name: &str) -> Result<Option<Val>, GearError> {
        let Some((k, _, v)) = self.single(name)? else {
            return Ok(None);
        };
        let key = self.key(&k);
        let x = self.finite(&key, v)?;
        Ok(Some(Val { v: x, key, shown: show(v) }))
    }

    /// A required plain number; `bound` goes into the message.
    pub fn require_number(&self, name: &str, bound: Bound) -> Result<f64, GearError> {
        let val = self.number(name)?.ok_or_else(|| self.missing(name, &format!("{name} = <a number {bound}>")))?;
        self.check(&val, bound)
    }

    /// An optional plain number within `bound`.
    pub fn number_in(&self, name: &str, bound: Bound) -> Result<Option<f64>, GearError> {
        self.number(name)?.map(|v| self.check(&v, bound)).transpose()
    }

    fn finite(&self, key: &str, v: &Value) -> Result<f64, GearError> {
        let x = match v {
            Value::Integer(i) => *i as f64,
            Value::Float(x) => *x,
            other => {
                return Err(self.bad(key, format!("expected a plain number, got {}", show(other))));
            }
        };
        if x.is_finite() { Ok(x) } else { Err(self.bad(key, format!("must be a finite number, got {}", show(v)))) }
    }

    /// A string.
    pub fn text(&self, name: &str) -> Result<Option<String>, GearError> {
        match self.single(name)? {
            None => Ok(None),
            Some((_, _, Value::String(s))) => Ok(Some(s.clone())),
            Some((k, _, v)) => Err(self.bad(self.key(&k), format!("expected a string in quotes, got {}", show(v)))),
        }
    }

    /// A boolean, `true` or `false`.
    pub fn flag(&self, name: &str) -> Result<Option<bool>, GearError> {
        match self.single(name)? {
            None => Ok(None),
            Some((_, _, Value::Boolean(b))) => Ok(Some(*b)),
            Some((k, _, v)) => Err(self.bad(self.key(&k), format!("expected true or false, got {}", show(v)))),
        }
    }

    /// One of `choices`, required.
    pub fn require_choice(&self, name: &str, choices: &[&str]) -> Result<String, GearError> {
        let list = choices.iter().map(|c| format!("\"{c}\"")).collect::<Vec<_>>().join(" or ");
        let s = self.text(name)?.ok_or_else(|| self.missing(name, &format!("{name} = {list}")))?;
        if choices.contains(&s.as_str()) {
            Ok(s)
        } else {
            Err(self.bad(self.key(name), format!("expected {list}, got \"{s}\"")))
        }
    }

    /// A sub-table.
    pub fn table(&self, name: &str) -> Result<Option<Section<'a>>, GearError> {
        let field = self.field(name);
        let Kind::Table(fields) = field.kind else { panic!("{name} is not a table in the schema") };
        match self.table.get(name) {
            None => Ok(None),
            Some(Value::Table(t)) => Ok(Some(Section { path: self.path, prefix: self.key(name), table: t, fields })),
            Some(v) => {
                Err(self.bad(self.key(name), format!("expected a table ([{}]), got {}", self.key(name), show(v))))
            }
        }
    }

    /// A required sub-table.
    pub fn require_table(&self, name: &str) -> Result<Section<'a>, GearError> {
        self.table(name)?.ok_or_else(|| self.missing(name, &format!("a [{}] table", self.key(name))))
    }

    /// An array of tables (`name = [{...}, {...}]` or `[[name]]`).
    pub fn tables(&self, name: &str) -> Result<Option<Vec<Section<'a>>>, GearError> {
        let field = self.field(name);
        let Kind::Tables(fields) = field.kind else { panic!("{name} is not an array of tables in the schema") };
        let key = self.key(name);
        let items = match self.table.get(name) {
            None => return Ok(None),
            Some(Value::Array(items)) => items,
            Some(v) => {
                return Err(self.bad(key, format!("expected an array of tables [{{ ... }}, ...], got {}", show(v))));
            }
        };
        let mut out = Vec::new();
        for (i, item) in items.iter().enumerate() {
            let prefix = format!("{key}[{i}]");
            match item {
                Value::Table(t) => out.push(Section { path: self.path, prefix, table: t, fields }),
                v => {
                    return Err(self.bad(prefix, format!("expected a table {{ ... }}, got {}", show(v))));
                }
            }
        }
        Ok(Some(out))
    }
}

/// The SI unit of a suffixed key, for messages (`_deg` keys are in degrees).
fn suffix_unit(key: &str, dim: Dimension) -> &'static str {
    if key.ends_with("_deg") { "deg" } else { dim.si_unit() }
}

/// A TOML value as the user wrote it, roughly.
pub(crate) fn show(v: &Value) -> String {
    match v {
        Value::String(s) => format!("\"{s}\""),
        Value::Integer(i) => i.to_string(),
        Value::Float(x) => x.to_string(),
        Value::Boolean(b) => b.to_string(),
        Value::Datetime(d) => d.to_string(),
        Value::Array(_) => "an array".to_string(),
        Value::Table(_) => "a table".to_string(),
    }
}

/// A number with 4 significant digits, for messages.
pub(crate) fn sig4(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return v.to_string();
    }
    let exp = v.abs().log10().floor() as i32;
    if (-3..6).contains(&exp) {
        let decimals = (3 - exp).max(0) as usize;
        let s = format!("{v:.decimals$}");
        if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
    } else {
        format!("{v:.3e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_and_numbers_print_plainly() {
        let b = Bound::Range { lo: 0.0, lo_open: true, hi: 2.0, hi_open: false };
        assert_eq!(b.to_string(), "in (0, 2]");
        assert!(b.holds(2.0) && !b.holds(0.0));
        assert_eq!(sig4(1.0115625e-3), "0.001012");
        assert_eq!(sig4(101325.0), "101325");
        assert_eq!(sig4(5.189e-5), "5.189e-5");
        assert_eq!(sig4(0.5), "0.5");
    }
}
