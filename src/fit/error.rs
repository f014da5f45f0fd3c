//! Errors of `touchdown fit` (`FitError`): a bad fit file, a bad drop-test CSV, a gear file or key
//! that the gear reader rejects (all bad input, exit 2), and a model that cannot be evaluated
//! during the fit (exit 3).

use std::path::PathBuf;

use crate::gear::GearError;

/// Anything wrong with a fit file, its drop tests, or a candidate of the fit.
#[derive(Debug, thiserror::Error)]
pub enum FitError {
    /// A fit file or a drop-test CSV that cannot be read.
    #[error("{}: cannot read the {what}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// "fit file" or "drop test".
        what: &'static str,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The fit file is not valid TOML.
    #[error("{}: line {line}, column {column}: toml syntax error: {message}", path.display())]
    Syntax {
        /// The fit file.
        path: PathBuf,
        /// Line of the error, from 1.
        line: usize,
        /// Column of the error, from 1.
        column: usize,
        /// What the TOML parser says.
        message: String,
    },
    /// A key of the fit file that is unknown, missing, or has a bad value.
    #[error("{}: {key}: {problem}", path.display())]
    Bad {
        /// The fit file.
        path: PathBuf,
        /// The dotted key (`keys.1.min`, `tests.0.csv`).
        key: String,
        /// What is wrong and how to fix it.
        problem: String,
    },
    /// The gear file, or a gear key of the fit file that the gear reader rejects.
    #[error("{}: {key}: {source}", path.display())]
    Gear {
        /// The fit file.
        path: PathBuf,
        /// The fit file's key (`gear`, `keys.0.key`, `tests.1.sink_rate`).
        key: String,
        /// What the gear reader says.
        #[source]
        source: Box<GearError>,
    },
    /// A cell or header of a drop-test CSV. Rows are the file's lines, the header being row 1.
    #[error("{}, row {row}, column \"{column}\": {problem}", path.display())]
    Data {
        /// The CSV file.
        path: PathBuf,
        /// The row: the line of the file, from 1 (the header).
        row: usize,
        /// The column's header as written.
        column: String,
        /// What is wrong and how to fix it.
        problem: String,
    },
    /// A drop-test CSV that is wrong as a whole (empty, no time column, a ragged row).
    #[error("{}: {problem}", path.display())]
    Table {
        /// The CSV file.
        path: PathBuf,
        /// What is wrong and how to fix it.
        problem: String,
    },
    /// A candidate whose landing the model cannot finish (exit 3).
    #[error("the fit cannot go on: {problem}")]
    Model {
        /// Which test, which values, and what the solver said.
        problem: String,
    },
}

impl FitError {
    /// Whether this is bad input (exit 2) rather than a failure of the fit itself (exit 3).
    pub fn is_input(&self) -> bool {
        !matches!(self, FitError::Model { .. })
    }
}
