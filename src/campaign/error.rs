//! Errors of campaign files, shards and merges (`CampaignError`).
//!
//! Every message names the file (or argument), the key and what to do, in lower case without a
//! trailing period (style guide §6). All of them are bad input (exit 2): they are found before a
//! case runs, except `Case`, a case whose sampled gear the reader rejects, which ends the run
//! with nothing written.

use std::path::PathBuf;

use crate::gear::GearError;

/// Anything wrong with a campaign file, a cases file, a `--shard` or the directories of a merge.
#[derive(Debug, thiserror::Error)]
pub enum CampaignError {
    /// The campaign file cannot be read.
    #[error("{}: cannot read the campaign file: {source}", path.display())]
    Io {
        /// The campaign file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The campaign file is not valid TOML.
    #[error("{}: line {line}, column {column}: toml syntax error: {message}", path.display())]
    Syntax {
        /// The campaign file.
        path: PathBuf,
        /// Line of the error, from 1.
        line: usize,
        /// Column of the error, from 1.
        column: usize,
        /// What the TOML parser says.
        message: String,
    },
    /// A key of the campaign file that is unknown, missing, or has a bad value.
    #[error("{}: {key}: {problem}", path.display())]
    Bad {
        /// The campaign file.
        path: PathBuf,
        /// The dotted key (`inputs."strut.discharge_coefficient".sd`).
        key: String,
        /// What is wrong and how to fix it.
        problem: String,
    },
    /// The gear file, or an input key or value that the gear file rejects.
    #[error("{}: {key}: {source}", path.display())]
    Gear {
        /// The campaign file.
        path: PathBuf,
        /// The campaign key (`gear`, `inputs."mass.upper_kg"`).
        key: String,
        /// What the gear reader says.
        #[source]
        source: Box<GearError>,
    },
    /// A table of the campaign file read by a gear or airplane file's reader (an airplane
    /// campaign's `[runway]`): the error names the campaign file and the dotted key itself.
    #[error(transparent)]
    Table(Box<GearError>),
    /// A `cases_file` that cannot be read or does not fit the campaign.
    #[error("{}: {problem}", path.display())]
    CasesFile {
        /// The cases file.
        path: PathBuf,
        /// What is wrong and how to fix it.
        problem: String,
    },
    /// A bad `--shard K/N`.
    #[error("--shard {arg}: {problem}")]
    Shard {
        /// The argument as given.
        arg: String,
        /// What is wrong.
        problem: String,
    },
    /// A shard given by a scheduler's environment (Slurm, Kubernetes) that does not make sense.
    #[error("{vars}: {problem}")]
    SchedulerShard {
        /// The environment variables read, `NAME=VALUE`.
        vars: String,
        /// What is wrong and how to fix it.
        problem: String,
    },
    /// An output directory holding the checkpoint of a run with other inputs.
    #[error(
        "{}: {problem}: rerun the command that started it to resume, or delete this directory to start over",
        dir.display()
    )]
    Resume {
        /// The checkpoint directory.
        dir: PathBuf,
        /// What differs.
        problem: String,
    },
    /// An output directory whose checkpoint folder is a link or a file: never followed.
    #[error("{}: is not a directory (a link or a file): touchdown keeps its checkpoint there and follows no link; remove it", path.display())]
    WorkDirNotDir {
        /// The checkpoint folder.
        path: PathBuf,
    },
    /// A run or merge whose output would replace one of its own input files.
    #[error(
        "{}: is an input of this command and would be overwritten by its output in {}: give another --out",
        input.display(),
        out_dir.display()
    )]
    OutputOverInput {
        /// The input file.
        input: PathBuf,
        /// The output directory.
        out_dir: PathBuf,
    },
    /// Directories given to `merge` that are not the shards of one campaign.
    #[error("merge: {}: {problem}", dir.display())]
    Merge {
        /// The directory at fault (or the first one).
        dir: PathBuf,
        /// What is wrong and how to fix it.
        problem: String,
    },
    /// A case whose sampled gear the reader rejects (found while running; nothing is written).
    #[error(
        "case {case_id}: {source}; narrow or truncate the distributions (min/max) so that every case is a valid gear"
    )]
    Case {
        /// The case.
        case_id: u64,
        /// What the gear reader says.
        #[source]
        source: Box<GearError>,
    },
}
