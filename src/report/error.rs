//! What can stop `touchdown report`.

use std::path::PathBuf;

use crate::output::OutputError;

/// Failure to build a report.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A file of the campaign output is missing or is not what touchdown writes (exit 2).
    #[error("{}: {problem}", path.display())]
    Input {
        /// The file.
        path: PathBuf,
        /// What is wrong with it and what to do.
        problem: String,
    },
    /// A plot could not be drawn (exit 3).
    #[error("drawing {name}: {message}")]
    Render {
        /// The plot's file name.
        name: String,
        /// What went wrong.
        message: String,
    },
    /// Writing a report file failed (exit 3).
    #[error(transparent)]
    Output(#[from] OutputError),
}

impl ReportError {
    /// A problem with the input file `path`.
    pub(crate) fn input(path: impl Into<PathBuf>, problem: impl Into<String>) -> Self {
        ReportError::Input { path: path.into(), problem: problem.into() }
    }
}
