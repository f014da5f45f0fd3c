//! CSV export: `DIR/export/<file>.csv` for each Parquet file, a row of column names, a row of
//! units, then the rows; and `provenance.csv` (`file,key,value`). A CSV reader keeps no
//! metadata, so the units travel as that second row (`pandas.read_csv(f, header=[0, 1])`).

use std::path::Path;

use super::source::{Output, row};
use crate::output::OutputError;
use crate::output::atomic::AtomicFile;
use crate::output::cases::encode;

/// Writes `output` as CSV files into the directory `out` (created if needed); no file of the
/// export takes its name before all of them are complete.
pub fn write(output: &Output, out: &Path) -> Result<(), OutputError> {
    std::fs::create_dir_all(out).map_err(|source| OutputError::CreateDir { path: out.to_path_buf(), source })?;
    let mut files = Vec::new();
    for t in &output.tables {
        let path = out.join(t.file.replace(".parquet", ".csv"));
        let mut file = AtomicFile::create(&path)?;
        let mut w = csv::Writer::from_writer(std::io::BufWriter::new(file.file()));
        let fail = |e: &dyn std::fmt::Display| encode(&path, e);
        w.write_record(t.columns()).map_err(|e| fail(&e))?;
        w.write_record(t.units()).map_err(|e| fail(&e))?;
        for batch in t.batches()? {
            let batch = batch.map_err(|e| fail(&e))?;
            for i in 0..batch.num_rows() {
                w.write_record(row(&batch, i).iter().map(|c| c.text())).map_err(|e| fail(&e))?;
            }
        }
        w.flush().map_err(|source| OutputError::Io { path: path.clone(), source })?;
        drop(w);
        files.push(file);
    }
    let path = out.join("provenance.csv");
    let mut file = AtomicFile::create(&path)?;
    let mut w = csv::Writer::from_writer(file.file());
    let fail = |e: &dyn std::fmt::Display| encode(&path, e);
    w.write_record(["file", "key", "value"]).map_err(|e| fail(&e))?;
    for r in output.provenance() {
        w.write_record(&r).map_err(|e| fail(&e))?;
    }
    w.flush().map_err(|source| OutputError::Io { path: path.clone(), source })?;
    drop(w);
    files.push(file);
    files.into_iter().try_for_each(AtomicFile::commit)
}
