//! `touchdown export DIR --format csv|xlsx`: the Parquet files of a finished, verified campaign
//! output for people who work in spreadsheets (docs/reference.md, `touchdown export`).
//!
//! `source` checks the directory (as `touchdown verify` does) and reads each result file from
//! the bytes whose digest it checked; `csv` writes one CSV per file, `xlsx` one workbook with a
//! sheet per file. Both write a units row under the column names and the files' provenance
//! (their Parquet file metadata and the manifest). Every file is written under a temporary name
//! and renamed only when all of them are complete.

mod csv;
mod source;
mod xlsx;

use std::path::{Path, PathBuf};

pub use source::{Cell, Output, ROW_UNIT, Table, read_output, row};

use crate::error::Error;

/// The export formats (`--format`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ExportFormat {
    /// One CSV file per Parquet file, and `provenance.csv`.
    Csv,
    /// One xlsx workbook: a sheet per Parquet file, and a `provenance` sheet.
    Xlsx,
}

impl ExportFormat {
    /// Where the export goes when `--out` is not given: `DIR/export/` or `DIR/export.xlsx`.
    pub fn default_out(self, dir: &Path) -> PathBuf {
        match self {
            ExportFormat::Csv => dir.join("export"),
            ExportFormat::Xlsx => dir.join("export.xlsx"),
        }
    }
}

/// Exports the finished output `dir` as `format` to `out` (or the format's default); returns
/// the path written. A directory that is not a finished output, or fails a check of `verify`,
/// is refused (exit 2) before anything is written.
pub fn export(dir: &Path, format: ExportFormat, out: Option<&Path>) -> Result<PathBuf, Error> {
    let output = read_output(dir)?;
    let out = out.map_or_else(|| format.default_out(dir), Path::to_path_buf);
    match format {
        ExportFormat::Csv => csv::write(&output, &out)?,
        ExportFormat::Xlsx => xlsx::write(&output, &out)?,
    }
    Ok(out)
}
