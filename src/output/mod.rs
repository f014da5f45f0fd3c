//! Files the engine writes. Every file is written under a temporary name and renamed when
//! complete, so that a reader never sees half a result.
pub mod atomic;
pub mod cases;
pub mod design;
pub mod digest;
pub mod fatigue;
pub mod history;
pub mod manifest;
pub mod publish;
pub mod rainflow;
pub mod schema;
pub mod statistics;

pub use history::write_history;
pub use manifest::Manifest;

/// Failure to write an output file.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// An I/O error on a named file.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: std::path::PathBuf,
        /// The error.
        #[source]
        source: std::io::Error,
    },
    /// The output directory (or the checkpoint inside it) cannot be created.
    #[error("cannot create the output directory {}: {source}", path.display())]
    CreateDir {
        /// The directory.
        path: std::path::PathBuf,
        /// The error.
        #[source]
        source: std::io::Error,
    },
    /// Another run or merge is writing the output directory.
    #[error("{}: another touchdown run or merge is writing this directory; wait for it or give another --out", path.display())]
    Busy {
        /// The output directory.
        path: std::path::PathBuf,
    },
    /// The output directory's lock cannot be taken for another reason than a holder.
    #[error("{}: cannot lock the output directory ({source}); touchdown needs a file system with file locks", path.display())]
    Lock {
        /// The lock file.
        path: std::path::PathBuf,
        /// The error.
        #[source]
        source: std::io::Error,
    },
    /// A Parquet or Arrow encoding error.
    #[error("{}: {message}", path.display())]
    Encode {
        /// The file.
        path: std::path::PathBuf,
        /// What went wrong.
        message: String,
    },
    /// An output format that the extension does not name.
    #[error("{}: unknown output format: use a .parquet or .csv extension", path.display())]
    UnknownFormat {
        /// The file.
        path: std::path::PathBuf,
    },
}
