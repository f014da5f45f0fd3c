//! The crate's error type and its mapping to the exit codes of docs/reference.md.

use crate::campaign::CampaignError;
use crate::gear::GearError;
use crate::output::OutputError;
use crate::report::ReportError;

/// Everything that can end a command early.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A bad gear file or override (exit 2).
    #[error(transparent)]
    Gear(#[from] GearError),
    /// A bad airplane file, or a gear file it names (exit 2).
    #[error(transparent)]
    Airplane(#[from] crate::airframe::AirplaneError),
    /// A bad campaign file, cases file, shard or merge (exit 2).
    #[error(transparent)]
    Campaign(#[from] CampaignError),
    /// Other bad input (exit 2).
    #[error("{0}")]
    Input(String),
    /// A bad fit file or drop test (exit 2), or a fit whose model fails (exit 3).
    #[error(transparent)]
    Fit(#[from] crate::fit::FitError),
    /// Writing an output failed (exit 3).
    #[error(transparent)]
    Output(#[from] OutputError),
    /// The GPU path could not start or failed (exit 3; exit 2 for `--precision f64` on an adapter
    /// without f64).
    #[error(transparent)]
    Gpu(#[from] crate::gpu::GpuError),
    /// A run that failed at runtime with its completed batches kept in its checkpoint (the
    /// exit code of `source`).
    #[error("{source}\n  the batches completed so far are kept in {}: rerun the same command to resume", work_dir.display())]
    Interrupted {
        /// What went wrong.
        source: Box<Error>,
        /// The checkpoint directory.
        work_dir: std::path::PathBuf,
    },
    /// A report could not be made (exit 2 for a bad campaign output, else 3).
    #[error(transparent)]
    Report(#[from] ReportError),
    /// Another runtime failure, such as threads that cannot start (exit 3).
    #[error("{0}")]
    Runtime(String),
    /// A check or validation failed (exit 1).
    #[error("{0}")]
    Failed(String),
}

impl Error {
    /// The process exit code (docs/reference.md, Exit codes): 1 check failed, 2 bad input, 3 runtime.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Failed(_) => 1,
            Error::Gear(_)
            | Error::Airplane(_)
            | Error::Campaign(_)
            | Error::Input(_)
            | Error::Output(OutputError::UnknownFormat { .. })
            | Error::Report(ReportError::Input { .. })
            | Error::Gpu(crate::gpu::GpuError::NoF64 { .. }) => 2,
            Error::Output(_) | Error::Gpu(_) | Error::Report(_) | Error::Runtime(_) => 3,
            Error::Fit(e) => {
                if e.is_input() {
                    2
                } else {
                    3
                }
            }
            Error::Interrupted { source, .. } => source.exit_code(),
        }
    }
}
