//! Write-then-rename: the final name appears only once the file is complete.

use super::OutputError;
use std::fs::File;
use std::path::{Path, PathBuf};

/// A file being written under a temporary name beside its final path.
pub struct AtomicFile {
    tmp: PathBuf,
    path: PathBuf,
    file: Option<File>,
}

impl AtomicFile {
    /// Create `.<name>.tmp` beside `path`.
    pub fn create(path: &Path) -> Result<Self, OutputError> {
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let tmp = path.with_file_name(format!(".{name}.tmp"));
        let file = File::create(&tmp).map_err(|source| OutputError::Io { path: tmp.clone(), source })?;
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

    /// Take the file handle (for writers that own it); `commit` still renames it.
    pub fn take(&mut self) -> File {
        self.file.take().expect("the file is open until commit")
    }

    /// Flush to disk and move the file to its final name.
    pub fn commit(mut self) -> Result<(), OutputError> {
        if let Some(f) = self.file.take() {
            f.sync_all().map_err(|source| OutputError::Io { path: self.tmp.clone(), source })?;
        }
        std::fs::rename(&self.tmp, &self.path).map_err(|source| OutputError::Io { path: self.path.clone(), source })?;
        self.tmp.clear();
        Ok(())
    }
}

impl Drop for AtomicFile {
    /// An uncommitted file is removed: nothing half-written is left behind.
    fn drop(&mut self) {
        if !self.tmp.as_os_str().is_empty() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}
