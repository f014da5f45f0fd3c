//! The checkpoint of a run in progress, `DIR/.touchdown-work/`: a run killed at any moment
//! (kill -9, a full disk, a lost node) and started again with the same command resumes from its
//! last completed batch and ends with the result of an uninterrupted run.
//!
//! - `checkpoint.json`: the run's identity ([`RunIdentity`]). A rerun whose identity differs is
//!   refused (bad input, exit 2) rather than mixing the results of two runs.
//! - `part-NNNNNN.parquet`: batch N's rows exactly as they go into `cases.parquet` (with each
//!   case's turning points, from which `rainflow.parquet` is counted at the end), written
//!   under a temporary name, synced and renamed, so that a part that exists is complete. Its
//!   file metadata also says how many of its cases ran on the CPU after a GPU failure.
//! - `lock`: locked while a run writes the directory, so that two runs cannot share it.
//!
//! Batches are fixed slices of the case range (`--batch-size`), never sized by timing, so a
//! rerun cuts the same batches. Every run, interrupted or not, assembles `cases.parquet` from
//! the parts, so both give the same file. The directory is removed once the result is committed.

use std::collections::BTreeMap;
use std::fs::File;
use std::path::{Path, PathBuf};

use arrow_array::cast::AsArray;
use arrow_array::types::{Int8Type, UInt64Type};
use arrow_schema::SchemaRef;
use bytes::Bytes;
use parquet::arrow::ProjectionMask;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::file::reader::{FileReader, SerializedFileReader};
use serde::{Deserialize, Serialize};

use super::error::CampaignError;
use crate::engine::CaseInput;
use crate::error::Error;
use crate::output::OutputError;
use crate::output::atomic::AtomicFile;
use crate::output::cases::{CasesConcat, CasesWriter, encode};
use crate::solver::{Outcome, Status};

/// The checkpoint directory's name inside the output directory.
pub const WORK_DIR: &str = ".touchdown-work";

const IDENTITY_FILE: &str = "checkpoint.json";
const LOCK_FILE: &str = "lock";
/// Part metadata: cases of the batch computed on the CPU path instead of the GPU.
const PART_RECOMPUTED: &str = "touchdown.part.cases_recomputed_on_cpu";
/// Part metadata: why the GPU path sent cases to the CPU, if it did.
const PART_DEVICE_FAILURE: &str = "touchdown.part.device_failure";

/// Everything that decides a run's rows: a checkpoint is resumed only by a run with the same.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunIdentity {
    /// SHA-256 of the campaign file.
    pub campaign_sha256: String,
    /// SHA-256 of the gear file.
    pub gear_sha256: String,
    /// SHA-256 of the cases file, if any.
    pub cases_file_sha256: Option<String>,
    /// Master seed (after `--seed`).
    pub seed: u64,
    /// Cases of the campaign (after `--cases`).
    pub cases: u64,
    /// `K/N`.
    pub shard: String,
    /// The shard's case ids.
    pub case_range: [u64; 2],
    /// Cases per batch (the parts' boundaries).
    pub batch_size: u64,
    /// `gpu` or `cpu`: the two paths agree to 5e-3, not bit for bit.
    pub device: String,
    /// `f32` or `f64`.
    pub precision: String,
    /// touchdown's version.
    pub touchdown_version: String,
}

impl RunIdentity {
    /// The fields in which this recorded identity differs from the identity of the run `now`,
    /// as `name RECORDED there, NOW now`.
    fn differences(&self, now: &RunIdentity) -> Vec<String> {
        let (there, now) = (serde_json::json!(self), serde_json::json!(now));
        let (Some(there), Some(now)) = (there.as_object(), now.as_object()) else { return vec!["format".into()] };
        there
            .iter()
            .filter(|(k, v)| now.get(*k) != Some(v))
            .map(|(k, v)| format!("{k} {v} there, {} now", now[k]))
            .collect()
    }
}

/// Cases that the GPU path sent to the CPU path (a lost device, cases the shader handed back),
/// and why, if the device failed.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct CpuFallback {
    /// Cases computed on the CPU path.
    pub cases: u64,
    /// The device failure, if there was one.
    pub reason: Option<String>,
}

/// One batch of a run: its index (the part's number) and its case ids.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Batch {
    /// Index from 0.
    pub index: usize,
    /// Case ids.
    pub cases: std::ops::Range<u64>,
}

/// An open checkpoint directory, locked by this run.
pub struct WorkDir {
    path: PathBuf,
    /// Held for the life of the run: the lock is released when the file closes (kill -9 too).
    _lock: File,
}

/// `cases.parquet` assembled from the parts (under its temporary name) and what the parts say.
pub struct Assembled {
    /// The finished file, not yet renamed into place.
    pub file: AtomicFile,
    /// Its schema.
    pub schema: SchemaRef,
    /// Cases of each status.
    pub status_counts: BTreeMap<String, u64>,
    /// Cases computed on the CPU path instead of the GPU, over all parts.
    pub cpu_fallback: CpuFallback,
}

/// The checkpoint folder in `out_dir`, if it holds an unfinished run.
pub fn checkpoint_in(out_dir: &Path) -> Option<PathBuf> {
    let path = out_dir.join(WORK_DIR);
    path.join(IDENTITY_FILE).is_file().then_some(path)
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io { path: path.to_path_buf(), source }
}

impl WorkDir {
    /// Opens the checkpoint of the run `identity` in `out_dir`, creating both if needed, and
    /// locks it. Returns it and whether it holds an earlier attempt of the same run (a resume).
    /// A checkpoint of another run is refused; a directory without a checkpoint file (killed
    /// before it was written) is emptied and started afresh.
    pub fn open(out_dir: &Path, identity: &RunIdentity) -> Result<(WorkDir, bool), Error> {
        std::fs::create_dir_all(out_dir)
            .map_err(|source| OutputError::CreateDir { path: out_dir.to_path_buf(), source })?;
        let path = out_dir.join(WORK_DIR);
        std::fs::create_dir_all(&path).map_err(|source| OutputError::CreateDir { path: path.clone(), source })?;
        let lock_path = path.join(LOCK_FILE);
        let lock = File::create(&lock_path).map_err(io(&lock_path))?;
        // File::try_lock is Rust 1.89, above the declared rust-version 1.85; parquet 60 already
        // needs 1.88, so the declared version is due for a raise with the project's lints.
        #[allow(clippy::incompatible_msrv)]
        lock.try_lock().map_err(|_| OutputError::Busy { path: out_dir.to_path_buf() })?;
        let id_path = path.join(IDENTITY_FILE);
        let recorded = match std::fs::read_to_string(&id_path) {
            Ok(text) => Some(serde_json::from_str::<RunIdentity>(&text).map_err(|e| CampaignError::Resume {
                dir: path.clone(),
                problem: format!("{IDENTITY_FILE} is not a touchdown checkpoint ({e})"),
            })?),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
            Err(e) => return Err(OutputError::Io { path: id_path, source: e }.into()),
        };
        let work = WorkDir { path, _lock: lock };
        match recorded {
            Some(r) if r == *identity => Ok((work, true)),
            Some(r) => Err(CampaignError::Resume {
                dir: work.path.clone(),
                problem: format!("holds an unfinished run with other inputs ({})", r.differences(identity).join("; ")),
            }
            .into()),
            None => {
                work.clear()?;
                let mut file = AtomicFile::create(&id_path)?;
                let text = serde_json::to_string_pretty(identity).map_err(|e| encode(&id_path, &e))?;
                std::io::Write::write_all(file.file(), text.as_bytes()).map_err(io(&id_path))?;
                file.commit()?;
                Ok((work, false))
            }
        }
    }

    /// Removes everything but the lock (the leftovers of an attempt killed before its
    /// checkpoint file was written).
    fn clear(&self) -> Result<(), OutputError> {
        for entry in std::fs::read_dir(&self.path).map_err(io(&self.path))? {
            let entry = entry.map_err(io(&self.path))?;
            if entry.file_name() != LOCK_FILE {
                std::fs::remove_file(entry.path()).map_err(io(&entry.path()))?;
            }
        }
        Ok(())
    }

    fn part_path(&self, batch: &Batch) -> PathBuf {
        self.path.join(format!("part-{:06}.parquet", batch.index))
    }

    /// Whether `batch` is done: its part exists and its footer holds the batch's rows. A part
    /// that does not read back is computed again.
    pub fn is_done(&self, batch: &Batch) -> bool {
        let rows = File::open(self.part_path(batch))
            .ok()
            .and_then(|f| SerializedFileReader::new(f).ok())
            .map(|r| r.metadata().file_metadata().num_rows());
        rows == Some((batch.cases.end - batch.cases.start) as i64)
    }

    /// Writes `batch`'s part: its input values (row-major), cases and outcomes in `schema`, with
    /// the run's file `metadata` and which of its cases went to the CPU path (`cpu`).
    #[allow(clippy::too_many_arguments)]
    pub fn write_part(
        &self,
        batch: &Batch,
        schema: SchemaRef,
        metadata: &[(&str, String)],
        values: &[f64],
        cases: &[CaseInput],
        outcomes: &[Outcome],
        cpu: &CpuFallback,
    ) -> Result<(), OutputError> {
        let mut metadata = metadata.to_vec();
        metadata.push((PART_RECOMPUTED, cpu.cases.to_string()));
        if let Some(reason) = &cpu.reason {
            metadata.push((PART_DEVICE_FAILURE, reason.clone()));
        }
        let mut w = CasesWriter::create(&self.part_path(batch), schema, &metadata)?;
        w.write_cases(batch.cases.start, values, cases, outcomes)?;
        w.finish()?.commit()
    }

    /// Joins the parts of `batches` (all done) into `cases_path`, one row group each, with the
    /// run's file `metadata`; counts statuses and CPU recomputations as it goes.
    pub fn assemble(
        &self,
        batches: &[Batch],
        cases_path: &Path,
        metadata: &[(&str, String)],
    ) -> Result<Assembled, OutputError> {
        let mut out: Option<(CasesConcat, SchemaRef)> = None;
        let mut status_counts: BTreeMap<String, u64> = Status::ALL.iter().map(|s| (s.as_str().into(), 0)).collect();
        let mut cpu = CpuFallback::default();
        for batch in batches {
            let path = self.part_path(batch);
            let data = Bytes::from(std::fs::read(&path).map_err(io(&path))?);
            let builder = ParquetRecordBatchReaderBuilder::try_new(data.clone()).map_err(|e| encode(&path, &e))?;
            let kv = builder.metadata().file_metadata().key_value_metadata().cloned().unwrap_or_default();
            let value = |key: &str| kv.iter().find(|k| k.key == key).and_then(|k| k.value.clone());
            cpu.cases += value(PART_RECOMPUTED).and_then(|v| v.parse::<u64>().ok()).unwrap_or(0);
            cpu.reason = cpu.reason.or_else(|| value(PART_DEVICE_FAILURE));
            let rows = (batch.cases.end - batch.cases.start) as usize;
            let meta = builder.metadata().clone();
            let (concat, schema) = match &mut out {
                Some(o) => o,
                None => {
                    let schema = builder.schema().clone();
                    out.insert((CasesConcat::create(cases_path, &meta, &schema, metadata)?, schema))
                }
            };
            // Only the case ids and the statuses are decoded: the ids to check the part, the
            // statuses to count them. The part is then copied as it is (one row group).
            let status_col = schema.index_of("status").map_err(|e| encode(&path, &e))?;
            let mask = ProjectionMask::roots(builder.parquet_schema(), [0, status_col]);
            let reader = builder.with_projection(mask).with_batch_size(rows.max(1)).build();
            let mut read = 0;
            for rb in reader.map_err(|e| encode(&path, &e))? {
                let rb = rb.map_err(|e| encode(&path, &e))?;
                let ids = rb.column(0).as_primitive::<UInt64Type>();
                if ids.values().first() != Some(&batch.cases.start) || rb.num_rows() != rows {
                    return Err(encode(&path, &format!("is not the cases {:?}", batch.cases)));
                }
                let status = rb.column(1).as_dictionary::<Int8Type>();
                let names = status.values().as_string::<i32>();
                for key in status.keys().values() {
                    *status_counts.entry(names.value(*key as usize).to_string()).or_default() += 1;
                }
                read += rb.num_rows();
            }
            if read != rows || meta.num_row_groups() != 1 {
                return Err(encode(&path, &format!("is not the cases {:?} in one row group", batch.cases)));
            }
            concat.append(&path, &data, &meta)?;
        }
        let (concat, schema) = out.ok_or_else(|| encode(cases_path, &"no cases"))?;
        Ok(Assembled { file: concat.finish()?, schema, status_counts, cpu_fallback: cpu })
    }

    /// Removes the checkpoint once the result is committed.
    pub fn remove(self) -> Result<(), OutputError> {
        std::fs::remove_dir_all(&self.path).map_err(io(&self.path))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn identity() -> RunIdentity {
        RunIdentity {
            campaign_sha256: "c".into(),
            gear_sha256: "g".into(),
            cases_file_sha256: None,
            seed: 1,
            cases: 10,
            shard: "1/1".into(),
            case_range: [0, 10],
            batch_size: 4,
            device: "cpu".into(),
            precision: "f64".into(),
            touchdown_version: "0".into(),
        }
    }

    #[test]
    fn differences_name_the_field_and_both_values() {
        let mut other = identity();
        other.seed = 7;
        assert_eq!(identity().differences(&other), vec!["seed 1 there, 7 now"]);
        assert!(identity().differences(&identity()).is_empty());
    }

    #[test]
    fn a_checkpoint_of_other_inputs_is_refused_and_a_second_run_cannot_share_it() {
        let dir = std::env::temp_dir().join(format!("touchdown-checkpoint-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let (work, resumed) = WorkDir::open(&dir, &identity()).unwrap();
        assert!(!resumed);
        let busy = WorkDir::open(&dir, &identity()).err().unwrap();
        assert!(matches!(busy, Error::Output(OutputError::Busy { .. })), "{busy}");
        drop(work);
        assert!(WorkDir::open(&dir, &identity()).unwrap().1, "the same run resumes");
        let mut other = identity();
        other.batch_size = 5;
        let e = WorkDir::open(&dir, &other).err().unwrap();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains("batch_size 4 there, 5 now"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
