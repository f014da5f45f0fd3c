//! `sensitivity.parquet`: the Sobol indices of every metric of a finished Saltelli sample's
//! `cases.parquet`, one row per (metric, scattered input).
//!
//! The cases file is read one metric column at a time. A row of the sample (its k + 2 cases)
//! counts for a metric only where all its cases have a finite value (a failed case has none);
//! `base_samples` says how many rows counted. A metric without variance over those rows (a
//! constant, such as a time of a fixed event) has no indices: it gets no rows, and the file
//! metadata `touchdown.sensitivity.skipped_metrics` lists it.

use std::fs::File;
use std::path::Path;
use std::sync::Arc;

use arrow_array::cast::AsArray;
use arrow_array::types::{Float64Type, UInt64Type};
use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use parquet::arrow::ProjectionMask;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::file::properties::WriterProperties;

use super::estimator::{CONFIDENCE, Estimate, Indices, SaltelliValues, sobol_indices};
use crate::campaign::saltelli_place;
use crate::gear::DIMENSIONLESS;
use crate::output::OutputError;
use crate::output::atomic::AtomicFile;
use crate::output::cases::encode;
use crate::output::schema::{UNIT_COLUMN, key_values, provenance_of, with_unit};

/// The file name.
pub const SENSITIVITY_FILE: &str = "sensitivity.parquet";

/// The metrics whose indices `touchdown sensitivity` prints and the report shows: the main loads.
pub const MAIN_METRICS: [&str; 4] = ["peak_ground_force_n", "peak_strut_force_n", "peak_upper_accel_g", "max_stroke_m"];

/// File metadata keys of `sensitivity.parquet`, beside the cases file's provenance.
pub mod keys {
    /// Rows of the Saltelli sample N (each of k + 2 cases).
    pub const BASE_SAMPLES: &str = "touchdown.sensitivity.base_samples";
    /// Bootstrap resamples.
    pub const BOOTSTRAP: &str = "touchdown.sensitivity.bootstrap";
    /// Seed of the bootstrap's resampling.
    pub const BOOTSTRAP_SEED: &str = "touchdown.sensitivity.bootstrap_seed";
    /// Two-sided level of the intervals.
    pub const CONFIDENCE: &str = "touchdown.sensitivity.confidence";
    /// The estimators, in words with their sources.
    pub const ESTIMATORS: &str = "touchdown.sensitivity.estimators";
    /// The metrics without variance (no rows), a JSON list.
    pub const SKIPPED: &str = "touchdown.sensitivity.skipped_metrics";
}

/// What `touchdown.sensitivity.estimators` says.
const ESTIMATORS: &str = "first order: Saltelli et al. (2010) mean(f(B) (f(AB_i) - f(A))) / V; total: Jansen \
     (1999) mean((f(A) - f(AB_i))^2) / (2 V); V the variance of f(A) and f(B); intervals: percentile bootstrap \
     over the sample's rows";

/// The indices of one metric with respect to one input.
#[derive(Clone, Debug, PartialEq)]
pub struct SensitivityRow {
    /// The metric (a column of `cases.parquet`).
    pub metric: String,
    /// The scattered input (its key).
    pub input: String,
    /// S_i and ST_i with their intervals.
    pub indices: Indices,
    /// The sample's rows that counted (all their cases with a value).
    pub base_samples: u64,
}

/// The indices of every metric of a Saltelli sample.
#[derive(Clone, Debug, PartialEq)]
pub struct Sensitivity {
    /// One row per metric (in the cases file's order) and scattered input (in sorted key order).
    pub rows: Vec<SensitivityRow>,
    /// Metrics without variance, which have no indices.
    pub skipped: Vec<String>,
    /// Rows of the sample N.
    pub base_samples: u64,
    /// Bootstrap resamples.
    pub bootstrap: usize,
    /// The bootstrap's seed.
    pub seed: u64,
}

/// The schema of `sensitivity.parquet`.
pub fn sensitivity_schema() -> SchemaRef {
    let ratio = |name: &str| with_unit(Field::new(name, DataType::Float64, false), DIMENSIONLESS);
    let count = |name: &str| with_unit(Field::new(name, DataType::UInt64, false), DIMENSIONLESS);
    let mut fields = vec![
        Field::new("metric", DataType::Utf8, false),
        Field::new("input", DataType::Utf8, false),
        Field::new(UNIT_COLUMN, DataType::Utf8, false),
    ];
    fields.extend(["first_order", "first_order_lo", "first_order_hi", "total", "total_lo", "total_hi"].map(ratio));
    fields.extend(["base_samples", "bootstrap"].map(count));
    Arc::new(Schema::new(fields))
}

/// The Sobol indices of every metric of the finished Saltelli sample `cases` (`base_samples`
/// rows; `inputs`, the keys of its scattered inputs in sorted order), with `bootstrap`
/// resamples from `seed`.
pub fn compute(
    cases: &Path,
    inputs: &[String],
    base_samples: u64,
    bootstrap: usize,
    seed: u64,
) -> Result<Sensitivity, OutputError> {
    let io = |source| OutputError::Io { path: cases.to_path_buf(), source };
    let builder =
        ParquetRecordBatchReaderBuilder::try_new(File::open(cases).map_err(io)?).map_err(|e| encode(cases, &e))?;
    let fields = builder.schema().fields().clone();
    let status = fields.iter().position(|f| f.name() == "status").ok_or_else(|| encode(cases, &"no status column"))?;
    let metrics: Vec<(usize, String)> = fields
        .iter()
        .enumerate()
        .skip(status + 1)
        .filter(|(_, f)| f.data_type() == &DataType::Float64)
        .map(|(i, f)| (i, f.name().clone()))
        .collect();
    let (k, n) = (inputs.len(), base_samples as usize);
    let mut rows = Vec::new();
    let mut skipped = Vec::new();
    for (column, metric) in metrics {
        let mut values = vec![f64::NAN; n * (k + 2)];
        let builder =
            ParquetRecordBatchReaderBuilder::try_new(File::open(cases).map_err(io)?).map_err(|e| encode(cases, &e))?;
        let mask = ProjectionMask::roots(builder.parquet_schema(), [0, column]);
        for batch in builder.with_projection(mask).build().map_err(|e| encode(cases, &e))? {
            let batch = batch.map_err(|e| encode(cases, &e))?;
            let ids = batch.column(0).as_primitive::<UInt64Type>();
            let v = batch.column(1).as_primitive::<Float64Type>();
            for (id, x) in ids.iter().zip(v.iter()) {
                let (Some(id), Some(x)) = (id, x) else { continue };
                let (matrix, row) = saltelli_place(id, k);
                if let Some(slot) = values.get_mut(row as usize * (k + 2) + matrix) {
                    *slot = x;
                }
            }
        }
        let complete: Vec<&[f64]> = values.chunks(k + 2).filter(|r| r.iter().all(|x| x.is_finite())).collect();
        let sample = SaltelliValues {
            a: complete.iter().map(|r| r[0]).collect(),
            b: complete.iter().map(|r| r[1]).collect(),
            ab: (0..k).map(|i| complete.iter().map(|r| r[2 + i]).collect()).collect(),
        };
        match sobol_indices(&sample, bootstrap, seed) {
            None => skipped.push(metric),
            Some(indices) => rows.extend(indices.into_iter().zip(inputs).map(|(indices, input)| SensitivityRow {
                metric: metric.clone(),
                input: input.clone(),
                indices,
                base_samples: complete.len() as u64,
            })),
        }
    }
    Ok(Sensitivity { rows, skipped, base_samples, bootstrap, seed })
}

/// Writes `s` to `dir/sensitivity.parquet` (under a temporary name until it is complete), with
/// the provenance of the cases file `cases` it was computed from.
pub fn write(dir: &Path, cases: &Path, s: &Sensitivity) -> Result<(), OutputError> {
    let path = dir.join(SENSITIVITY_FILE);
    let f64s = |f: &dyn Fn(&SensitivityRow) -> f64| -> ArrayRef {
        Arc::new(Float64Array::from_iter_values(s.rows.iter().map(f)))
    };
    let columns: Vec<ArrayRef> = vec![
        Arc::new(StringArray::from_iter_values(s.rows.iter().map(|r| r.metric.as_str()))),
        Arc::new(StringArray::from_iter_values(s.rows.iter().map(|r| r.input.as_str()))),
        Arc::new(StringArray::from_iter_values(s.rows.iter().map(|_| DIMENSIONLESS))),
        f64s(&|r| r.indices.first_order.value),
        f64s(&|r| r.indices.first_order.lo),
        f64s(&|r| r.indices.first_order.hi),
        f64s(&|r| r.indices.total.value),
        f64s(&|r| r.indices.total.lo),
        f64s(&|r| r.indices.total.hi),
        Arc::new(UInt64Array::from_iter_values(s.rows.iter().map(|r| r.base_samples))),
        Arc::new(UInt64Array::from_iter_values(s.rows.iter().map(|_| s.bootstrap as u64))),
    ];
    let batch = RecordBatch::try_new(sensitivity_schema(), columns).map_err(|e| encode(&path, &e))?;
    let mut metadata = provenance_of(cases)?;
    metadata.extend([
        (keys::BASE_SAMPLES.to_string(), s.base_samples.to_string()),
        (keys::BOOTSTRAP.to_string(), s.bootstrap.to_string()),
        (keys::BOOTSTRAP_SEED.to_string(), s.seed.to_string()),
        (keys::CONFIDENCE.to_string(), CONFIDENCE.to_string()),
        (keys::ESTIMATORS.to_string(), ESTIMATORS.to_string()),
        (keys::SKIPPED.to_string(), serde_json::to_string(&s.skipped).map_err(|e| encode(&path, &e))?),
    ]);
    let mut out = AtomicFile::create(&path)?;
    let props =
        WriterProperties::builder().set_key_value_metadata(Some(key_values(&batch.schema(), &metadata))).build();
    let mut writer =
        parquet::arrow::ArrowWriter::try_new(out.take(), batch.schema(), Some(props)).map_err(|e| encode(&path, &e))?;
    writer.write(&batch).map_err(|e| encode(&path, &e))?;
    writer.close().map_err(|e| encode(&path, &e))?;
    out.commit()
}

/// The rows of the `sensitivity.parquet` at `path` (as `write` wrote them).
pub fn read(path: &Path) -> Result<Vec<SensitivityRow>, OutputError> {
    let io = |source| OutputError::Io { path: path.to_path_buf(), source };
    let builder =
        ParquetRecordBatchReaderBuilder::try_new(File::open(path).map_err(io)?).map_err(|e| encode(path, &e))?;
    if builder.schema().fields() != sensitivity_schema().fields() {
        return Err(encode(path, &"not the columns of a sensitivity.parquet of this version"));
    }
    let mut rows = Vec::new();
    for batch in builder.build().map_err(|e| encode(path, &e))? {
        let batch = batch.map_err(|e| encode(path, &e))?;
        let text = |i: usize| batch.column(i).as_string::<i32>().clone();
        let f = |i: usize| batch.column(i).as_primitive::<Float64Type>().clone();
        let (metric, input, base) = (text(0), text(1), batch.column(9).as_primitive::<UInt64Type>().clone());
        let v: Vec<Float64Array> = (3..9).map(f).collect();
        for r in 0..batch.num_rows() {
            let estimate = |j: usize| Estimate { value: v[j].value(r), lo: v[j + 1].value(r), hi: v[j + 2].value(r) };
            rows.push(SensitivityRow {
                metric: metric.value(r).to_string(),
                input: input.value(r).to_string(),
                indices: Indices { first_order: estimate(0), total: estimate(3) },
                base_samples: base.value(r),
            });
        }
    }
    Ok(rows)
}
