//! Errors of the gear module: a bad quantity string (`QuantityError`), and anything wrong with a
//! gear file or a `--set` override (`GearError`).
//!
//! Every `GearError` message names the file, the dotted key, what is wrong and how to fix it,
//! in lower case without a trailing period (style guide §6).

use std::fmt;
use std::path::PathBuf;

use super::dimension::Dimension;

/// A value string such as `"0.0804 in^2"` that cannot be read as the expected quantity.
#[derive(Clone, Debug, PartialEq)]
pub enum QuantityError {
    /// The string is empty.
    Empty {
        /// What was expected.
        expected: Dimension,
    },
    /// The string does not start with a number.
    NoNumber {
        /// The string as given.
        text: String,
        /// What was expected.
        expected: Dimension,
    },
    /// The number is NaN or infinite (or overflows).
    NotFinite {
        /// The string as given.
        text: String,
    },
    /// A number without a unit where a unit is needed.
    MissingUnit {
        /// The string as given.
        text: String,
        /// What was expected.
        expected: Dimension,
    },
    /// A unit name that is not known.
    UnknownUnit {
        /// The string as given.
        text: String,
        /// The unknown unit name.
        unit: String,
        /// A known unit of similar spelling.
        hint: Option<&'static str>,
    },
    /// The unit expression cannot be read (dangling operator, bad power, stray character).
    BadExpression {
        /// The string as given.
        text: String,
        /// What is wrong with it.
        detail: String,
    },
    /// The unit is of another dimension.
    WrongDimension {
        /// The string as given.
        text: String,
        /// What was expected.
        expected: Dimension,
        /// What the unit measures, as a phrase ("a pressure").
        found: String,
    },
}

impl QuantityError {
    /// The message, with `si_key` (such as `orifice_area_m2`) offered as the numeric alternative.
    pub fn describe(&self, si_key: Option<&str>) -> String {
        let expected = |d: Dimension| {
            let mut s = format!("expected {} such as \"{}\"", d.noun(), d.example());
            if let Some(k) = si_key.filter(|_| d != Dimension::Dimensionless) {
                s += &format!(" or {k} = {}", d.si_example());
            }
            s
        };
        match self {
            QuantityError::Empty { expected: d } => {
                format!("{}, got an empty string", expected(*d))
            }
            QuantityError::NoNumber { text, expected: d } => {
                format!("{}, got \"{text}\" (it does not start with a number)", expected(*d))
            }
            QuantityError::NotFinite { text } => {
                format!("\"{text}\" is not a finite number: give a finite value")
            }
            QuantityError::MissingUnit { text, expected: d } => {
                format!("{}, got \"{text}\" (no unit)", expected(*d))
            }
            QuantityError::UnknownUnit { text, unit, hint } => {
                let mut s = format!("unknown unit \"{unit}\" in \"{text}\"");
                match hint {
                    Some(h) => s += &format!(" (did you mean \"{h}\"?)"),
                    None => s += " (known units include m, mm, in, ft, kg, lb, slug, N, lbf, Pa, psi, deg, kn)",
                }
                s
            }
            QuantityError::BadExpression { text, detail } => {
                format!("cannot read the unit of \"{text}\": {detail}")
            }
            QuantityError::WrongDimension { text, expected: d, found } => {
                format!("{}, got \"{text}\" ({found})", expected(*d))
            }
        }
    }
}

impl fmt::Display for QuantityError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.describe(None))
    }
}

impl std::error::Error for QuantityError {}

/// Anything wrong with a gear file or a `--set` override. Every variant is bad input (exit 2).
#[derive(Debug, thiserror::Error)]
pub enum GearError {
    /// The file cannot be read.
    #[error("{}: cannot read the gear file: {source}", path.display())]
    Io {
        /// The gear file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not valid TOML.
    #[error("{}: line {line}, column {column}: toml syntax error: {message}", path.display())]
    Syntax {
        /// The gear file.
        path: PathBuf,
        /// Line of the error, from 1.
        line: usize,
        /// Column of the error, from 1.
        column: usize,
        /// What the TOML parser says.
        message: String,
    },
    /// A key that the gear file format does not have, in the file or in a `--set`.
    #[error("{}: {}{key}: unknown key{}", path.display(), if *from_set { "--set " } else { "" }, hint_text(hint))]
    UnknownKey {
        /// The gear file.
        path: PathBuf,
        /// The dotted key, as written.
        key: String,
        /// A known key of similar spelling, or where the key belongs.
        hint: Option<String>,
        /// Whether the key came from a `--set` override.
        from_set: bool,
    },
    /// A required key is absent.
    #[error("{}: {key}: missing required key; {fix}", path.display())]
    Missing {
        /// The gear file.
        path: PathBuf,
        /// The dotted key.
        key: String,
        /// What to add.
        fix: String,
    },
    /// Two forms of one key (or two exclusive keys) are both given.
    #[error("{}: {key}: given twice, as {first} and as {second}; keep one", path.display())]
    Conflict {
        /// The gear file.
        path: PathBuf,
        /// The dotted key (its first form).
        key: String,
        /// The first form found.
        first: String,
        /// The second form found.
        second: String,
    },
    /// A quantity string that cannot be read as the key's dimension.
    #[error("{}: {key}: {}", path.display(), error.describe(Some(si_key)))]
    Quantity {
        /// The gear file.
        path: PathBuf,
        /// The dotted key.
        key: String,
        /// The SI-suffixed form of the key, offered as the alternative.
        si_key: String,
        /// What is wrong with the string.
        error: Box<QuantityError>,
    },
    /// A value of the wrong type, out of range, or inconsistent with other values.
    #[error("{}: {key}: {problem}", path.display())]
    BadValue {
        /// The gear file.
        path: PathBuf,
        /// The dotted key.
        key: String,
        /// What is wrong and what to do.
        problem: String,
    },
    /// A `--set` argument without `=` or without a key.
    #[error("--set \"{arg}\": expected KEY=VALUE, such as strut.discharge_coefficient=0.7")]
    BadAssignment {
        /// The argument as given.
        arg: String,
    },
}

fn hint_text(hint: &Option<String>) -> String {
    match hint {
        Some(h) => format!("; did you mean {h}?"),
        None => "; remove it or check its spelling and table".to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_are_lower_case_without_period() {
        let e = GearError::UnknownKey {
            path: "g.toml".into(),
            key: "strut.orifce_area".into(),
            hint: Some("\"orifice_area\"".into()),
            from_set: true,
        };
        assert_eq!(e.to_string(), "g.toml: --set strut.orifce_area: unknown key; did you mean \"orifice_area\"?");
        let q = QuantityError::WrongDimension {
            text: "3 psi".into(),
            expected: Dimension::Area,
            found: "a pressure".into(),
        };
        assert_eq!(q.to_string(), "expected an area such as \"0.08 in^2\", got \"3 psi\" (a pressure)");
        let e = GearError::Quantity {
            path: "campaigns/gears/x.toml".into(),
            key: "strut.orifice_area".into(),
            si_key: "orifice_area_m2".into(),
            error: Box::new(q),
        };
        assert_eq!(
            e.to_string(),
            "campaigns/gears/x.toml: strut.orifice_area: expected an area such as \"0.08 in^2\" or \
             orifice_area_m2 = 5.2e-5, got \"3 psi\" (a pressure)"
        );
    }
}
