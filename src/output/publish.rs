//! Publishing a finished result into its output directory without ever losing one.
//!
//! A result is several files (`cases.parquet`, the statistics, ..., `manifest.json` last), and
//! no file system renames several files at once. So a new result is first written whole into a
//! staging directory beside the old one (same file system), then a journal naming its files is
//! written, and only then are the files moved over the old ones: the old manifest goes first
//! (the directory no longer claims a finished result), then each data file, then stale result
//! files of the old run that the new one lacks, then the new manifest. A process killed at any
//! point of the move leaves the journal, and the next command on the directory ([`recover`],
//! under the directory's lock) finishes the move: every step can be repeated. Until the journal
//! exists nothing of the old result has been touched; once it exists, the complete new result
//! does. A finished result is thus never deleted before its replacement exists.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::OutputError;
use super::atomic::{AtomicFile, sync_dir};

/// The journal of a move in progress, inside the work directory.
const JOURNAL: &str = "publish.json";
/// The staging directory, inside the work directory.
const STAGE: &str = "result";
/// The environment variable of the fault-injection suite: `publish:K` aborts the process
/// (as a kill -9 would stop it: no cleanup) after the K-th step of a move, counted from 1.
pub const FAULT_VAR: &str = "TOUCHDOWN_FAULT";

/// What the journal records: the files of the new result in the order they are moved, the
/// manifest last, and every result file name the directory may hold (to remove stale ones).
#[derive(Debug, Serialize, Deserialize)]
struct Journal {
    files: Vec<String>,
    all_result_files: Vec<String>,
}

/// The staging directory of `work_dir`, emptied and created afresh.
pub fn stage(work_dir: &Path) -> Result<PathBuf, OutputError> {
    let path = work_dir.join(STAGE);
    remove_tree(&path)?;
    std::fs::create_dir(&path).map_err(|source| OutputError::CreateDir { path: path.clone(), source })?;
    Ok(path)
}

/// Moves the staged result `files` (committed in the staging directory of `work_dir`, the
/// manifest last) into `out_dir`, replacing any earlier result there. `all_result_files` are
/// the names a result may have: those the new result lacks are removed from `out_dir`.
pub fn publish(work_dir: &Path, out_dir: &Path, files: &[&str], all_result_files: &[&str]) -> Result<(), OutputError> {
    let journal = Journal {
        files: files.iter().map(|f| f.to_string()).collect(),
        all_result_files: all_result_files.iter().map(|f| f.to_string()).collect(),
    };
    let path = work_dir.join(JOURNAL);
    let mut file = AtomicFile::create(&path)?;
    let text = serde_json::to_string_pretty(&journal).map_err(|e| super::cases::encode(&path, &e))?;
    std::io::Write::write_all(file.file(), text.as_bytes()).map_err(|source| OutputError::Io { path, source })?;
    file.commit()?;
    fault_point(1);
    finish(work_dir, out_dir, &journal)
}

/// Finishes a move that a killed process left in `work_dir` (see the module docs). Returns
/// whether there was one.
pub fn recover(work_dir: &Path, out_dir: &Path) -> Result<bool, OutputError> {
    let path = work_dir.join(JOURNAL);
    let text = match std::fs::read_to_string(&path) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(false),
        Err(source) => return Err(OutputError::Io { path, source }),
    };
    let journal: Journal = serde_json::from_str(&text)
        .map_err(|e| super::cases::encode(&path, &format!("is not a touchdown publish journal ({e})")))?;
    finish(work_dir, out_dir, &journal)?;
    Ok(true)
}

/// Whether `work_dir` holds the journal of an unfinished move.
pub fn pending(work_dir: &Path) -> bool {
    work_dir.join(JOURNAL).is_file()
}

/// The move itself; each step may already have been done by a killed attempt.
fn finish(work_dir: &Path, out_dir: &Path, journal: &Journal) -> Result<(), OutputError> {
    let stage = work_dir.join(STAGE);
    let Some((manifest, data)) = journal.files.split_last() else {
        return Err(super::cases::encode(&work_dir.join(JOURNAL), &"names no files"));
    };
    let mut step = 1;
    let mut next = || {
        step += 1;
        fault_point(step);
    };
    // The new manifest still staged means it has not replaced the old one: retract the old.
    if stage.join(manifest).exists() {
        remove_if_present(&out_dir.join(manifest))?;
        sync_dir(out_dir)?;
        next();
    }
    for name in data {
        let from = stage.join(name);
        if from.exists() {
            let to = out_dir.join(name);
            std::fs::rename(&from, &to).map_err(|source| OutputError::Io { path: to, source })?;
            next();
        }
    }
    for name in journal.all_result_files.iter().filter(|n| !journal.files.contains(n)) {
        remove_if_present(&out_dir.join(name))?;
    }
    sync_dir(out_dir)?;
    next();
    let from = stage.join(manifest);
    if from.exists() {
        let to = out_dir.join(manifest);
        std::fs::rename(&from, &to).map_err(|source| OutputError::Io { path: to, source })?;
        sync_dir(out_dir)?;
        next();
    }
    let journal_path = work_dir.join(JOURNAL);
    remove_if_present(&journal_path)?;
    remove_tree(&stage)
}

fn remove_if_present(path: &Path) -> Result<(), OutputError> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            Err(OutputError::Io { path: path.to_path_buf(), source: e })
        }
        _ => Ok(()),
    }
}

/// Removes the directory `path` and what it holds, if it exists (links inside are removed,
/// never followed).
pub(crate) fn remove_tree(path: &Path) -> Result<(), OutputError> {
    match std::fs::remove_dir_all(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            Err(OutputError::Io { path: path.to_path_buf(), source: e })
        }
        _ => Ok(()),
    }
}

/// Aborts the process after step `step` of a move when the fault-injection variable asks for
/// it (`TOUCHDOWN_FAULT=publish:K`): the suite's way to stop a process between two renames.
fn fault_point(step: usize) {
    if let Ok(spec) = std::env::var(FAULT_VAR)
        && spec.strip_prefix("publish:").and_then(|k| k.parse::<usize>().ok()) == Some(step)
    {
        std::process::abort();
    }
}
