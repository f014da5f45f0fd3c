//! Write-then-rename: the final name appears only once the file is complete.

use super::OutputError;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Temporary files made by this process so far, so that each gets a name of its own.
static TEMPORARIES: AtomicU64 = AtomicU64::new(0);

/// A file being written under a temporary name beside its final path.
pub struct AtomicFile {
    tmp: PathBuf,
    path: PathBuf,
    file: Option<File>,
}

impl AtomicFile {
    /// Creates `.<name>.<pid>-<n>.tmp` beside `path`: a name no other process or writer uses,
    /// created exclusively, so that two writers never share a temporary file and a link planted
    /// under that name is never followed.
    pub fn create(path: &Path) -> Result<Self, OutputError> {
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let n = TEMPORARIES.fetch_add(1, Ordering::Relaxed);
        let tmp = path.with_file_name(format!(".{name}.{}-{n}.tmp", std::process::id()));
        let file = File::options()
            .write(true)
            .create_new(true)
            .open(&tmp)
            .map_err(|source| OutputError::Io { path: tmp.clone(), source })?;
        Ok(AtomicFile { tmp, path: path.to_path_buf(), file: Some(file) })
    }

    /// The open temporary file.
    pub fn file(&mut self) -> &mut File {
        self.file.as_mut().expect("the file is open until commit")
    }

    /// The temporary path being written (to read a finished file back before `commit`).
    pub fn tmp_path(&self) -> &Path {
        &self.tmp
    }

    /// The final path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Take the file handle (for writers that own it); `commit` still renames it.
    pub fn take(&mut self) -> File {
        self.file.take().expect("the file is open until commit")
    }

    /// Flush to disk and move the file to its final name.
    pub fn commit(mut self) -> Result<(), OutputError> {
        match self.file.take() {
            Some(f) => f.sync_all(),
            // A writer that took the handle has closed it: sync through a new one.
            None => File::open(&self.tmp).and_then(|f| f.sync_all()),
        }
        .map_err(|source| OutputError::Io { path: self.tmp.clone(), source })?;
        std::fs::rename(&self.tmp, &self.path).map_err(|source| OutputError::Io { path: self.path.clone(), source })?;
        self.tmp.clear();
        sync_dir(self.path.parent().unwrap_or(Path::new(".")))
    }
}

/// Makes the renames and removals in `dir` durable (a crash after a rename can otherwise
/// bring back the old name).
pub fn sync_dir(dir: &Path) -> Result<(), OutputError> {
    let dir = if dir.as_os_str().is_empty() { Path::new(".") } else { dir };
    File::open(dir).and_then(|d| d.sync_all()).map_err(|source| OutputError::Io { path: dir.to_path_buf(), source })
}

impl Drop for AtomicFile {
    /// An uncommitted file is removed: nothing half-written is left behind.
    fn drop(&mut self) {
        if !self.tmp.as_os_str().is_empty() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Writes `value` as pretty JSON to `path` under a temporary name (renamed on commit): the JSON
/// result files beside the Parquet ones (`compliance.json`, `fatigue.json`).
pub fn write_json<T: serde::Serialize>(value: &T, path: &Path) -> Result<AtomicFile, OutputError> {
    use std::io::Write;
    let mut out = AtomicFile::create(path)?;
    let text = serde_json::to_string_pretty(value).map_err(|e| super::cases::encode(path, &e))?;
    out.file().write_all(text.as_bytes()).map_err(|source| OutputError::Io { path: path.to_path_buf(), source })?;
    Ok(out)
}

/// Reads the JSON result file `path`, a touchdown `kind` file ("compliance"); `Ok(None)` if there
/// is none.
pub fn read_json<T: serde::de::DeserializeOwned>(path: &Path, kind: &str) -> Result<Option<T>, String> {
    match std::fs::read_to_string(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(format!("cannot read {}: {e}", path.display())),
        Ok(text) => serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| format!("{}: not a touchdown {kind} file: {e}", path.display())),
    }
}
