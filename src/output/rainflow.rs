//! `rainflow.parquet`: the campaign's range x mean matrices of ground-force and strut-force
//! cycles (`fatigue::spectrum`), counted from a finished `cases.parquet`.
//!
//! The cases file is read back in case order, its fatigue columns only (`FATIGUE_COLUMNS`),
//! and each case with values is rainflow-counted and added with its weight (1 unless the
//! campaign is importance-sampled: the `weight` column). The sum
//! runs case by case in case order, so the file depends on neither batches, shards nor threads.
//!
//! Columns: `force` (`ground_force` | `strut_force`), `range_low_w`, `range_high_w` (null: the
//! overflow bin), `mean_low_w` (null: underflow), `mean_high_w` (null: overflow), `cycles`
//! (weighted; half cycles count 0.5), `cycles_per_1000_landings` (1000 cycles / total weight).
//! Only nonzero bins are written. The `_w` columns have unit `1` and field metadata
//! `reference` (W, the case's static weight); the cycles are plain numbers. File metadata: the
//! cases file's provenance, then (`touchdown.rainflow.*`) the gate, the bin width, the cases
//! counted, their total weight and how many were truncated.

use std::fs::File;
use std::path::Path;
use std::sync::Arc;

use arrow_array::cast::AsArray;
use arrow_array::types::{Float32Type, Float64Type};
use arrow_array::{Array, ArrayRef, Float64Array, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::arrow::{ArrowWriter, ProjectionMask};
use parquet::file::properties::WriterProperties;

use super::OutputError;
use super::atomic::AtomicFile;
use super::cases::{FATIGUE_COLUMNS, WEIGHT_COLUMN, encode, in_static_weights};
use super::schema::{key_values, with_unit};
use crate::fatigue::RangeMeanMatrix;
use crate::fatigue::spectrum::BINS_PER_W;
use crate::gear::DIMENSIONLESS;
use crate::solver::turning::{MAX_TURNING_POINTS, TURNING_GATE_W};

/// File metadata keys of `rainflow.parquet`.
pub mod keys {
    /// The hysteresis gate, in W.
    pub const GATE_W: &str = "touchdown.rainflow.gate_w";
    /// Bin width, in W.
    pub const BIN_WIDTH_W: &str = "touchdown.rainflow.bin_width_w";
    /// Turning points kept per force and case.
    pub const MAX_TURNING_POINTS: &str = "touchdown.rainflow.max_turning_points";
    /// Cases counted (those with values).
    pub const CASES: &str = "touchdown.rainflow.cases";
    /// Their total weight.
    pub const TOTAL_WEIGHT: &str = "touchdown.rainflow.total_weight";
    /// Counted cases whose turning points were truncated.
    pub const TRUNCATED_CASES: &str = "touchdown.rainflow.truncated_cases";
}

/// The matrices of the cases file `cases`.
pub fn count_cases(cases: &Path) -> Result<RangeMeanMatrix, OutputError> {
    let io = |source| OutputError::Io { path: cases.to_path_buf(), source };
    let builder =
        ParquetRecordBatchReaderBuilder::try_new(File::open(cases).map_err(io)?).map_err(|e| encode(cases, &e))?;
    let schema = builder.schema().clone();
    let mut columns: Vec<usize> =
        FATIGUE_COLUMNS.iter().map(|c| schema.index_of(c)).collect::<Result<_, _>>().map_err(|e| encode(cases, &e))?;
    // An importance-sampled campaign weights each case (its `weight` column, before the metrics).
    let weight = schema.index_of(WEIGHT_COLUMN).ok();
    columns.extend(weight);
    let mask = ProjectionMask::roots(builder.parquet_schema(), columns);
    let mut m = RangeMeanMatrix::default();
    for batch in builder.with_projection(mask).build().map_err(|e| encode(cases, &e))? {
        let batch = batch.map_err(|e| encode(cases, &e))?;
        // The projection keeps file order: the weight column comes first when there is one.
        let at = usize::from(weight.is_some());
        let (ground, strut) = (batch.column(at).as_list::<i32>(), batch.column(at + 1).as_list::<i32>());
        let truncated = batch.column(at + 2).as_boolean();
        let weights = weight.map(|_| batch.column(0).as_primitive::<Float64Type>());
        let points = |list: ArrayRef| -> Vec<f64> {
            list.as_primitive::<Float32Type>().values().iter().map(|v| f64::from(*v)).collect()
        };
        for i in 0..batch.num_rows() {
            if ground.is_null(i) {
                continue; // a case without values (its status says why)
            }
            let (g, s) = (points(ground.value(i)), points(strut.value(i)));
            m.add_case([&g, &s], weights.map_or(1.0, |w| w.value(i)), truncated.value(i));
        }
    }
    Ok(m)
}

/// The schema of `rainflow.parquet`: the bin edges in multiples of W, the cycles plain numbers.
pub fn rainflow_schema() -> SchemaRef {
    let w = |name: &str, nullable: bool| in_static_weights(Field::new(name, DataType::Float64, nullable));
    let cycles = |name: &str| with_unit(Field::new(name, DataType::Float64, false), DIMENSIONLESS);
    Arc::new(Schema::new(vec![
        Field::new("force", DataType::Utf8, false),
        w("range_low_w", false),
        w("range_high_w", true),
        w("mean_low_w", true),
        w("mean_high_w", true),
        cycles("cycles"),
        cycles("cycles_per_1000_landings"),
    ]))
}

/// Counts the finished cases file `cases` and writes `rainflow.parquet` to `dir` with the
/// cases file's provenance `provenance` and the counting's own metadata, under its temporary
/// name until commit.
pub fn write_rainflow(cases: &Path, dir: &Path, provenance: &[(String, String)]) -> Result<AtomicFile, OutputError> {
    let m = count_cases(cases)?;
    let path = dir.join("rainflow.parquet");
    let bins = m.bins();
    let per_1000 = if m.weight > 0.0 { 1000.0 / m.weight } else { 0.0 };
    let col = |f: &dyn Fn(&crate::fatigue::spectrum::Bin) -> Option<f64>| -> ArrayRef {
        Arc::new(bins.iter().map(f).collect::<Float64Array>())
    };
    let columns: Vec<ArrayRef> = vec![
        Arc::new(StringArray::from_iter_values(bins.iter().map(|b| b.force))),
        col(&|b| Some(b.range_low_w)),
        col(&|b| b.range_high_w),
        col(&|b| b.mean_low_w),
        col(&|b| b.mean_high_w),
        col(&|b| Some(b.cycles)),
        col(&|b| Some(b.cycles * per_1000)),
    ];
    let batch = RecordBatch::try_new(rainflow_schema(), columns).map_err(|e| encode(&path, &e))?;
    let metadata = [
        (keys::GATE_W, TURNING_GATE_W.to_string()),
        (keys::BIN_WIDTH_W, (1.0 / BINS_PER_W as f64).to_string()),
        (keys::MAX_TURNING_POINTS, MAX_TURNING_POINTS.to_string()),
        (keys::CASES, m.cases.to_string()),
        (keys::TOTAL_WEIGHT, m.weight.to_string()),
        (keys::TRUNCATED_CASES, m.truncated_cases.to_string()),
    ];
    let metadata: Vec<(String, String)> =
        provenance.iter().cloned().chain(metadata.map(|(k, v)| (k.to_string(), v))).collect();
    let kv = key_values(&batch.schema(), &metadata);
    let props = WriterProperties::builder().set_key_value_metadata(Some(kv)).build();
    let mut out = AtomicFile::create(&path)?;
    let mut writer = ArrowWriter::try_new(out.take(), batch.schema(), Some(props)).map_err(|e| encode(&path, &e))?;
    writer.write(&batch).map_err(|e| encode(&path, &e))?;
    writer.close().map_err(|e| encode(&path, &e))?;
    Ok(out)
}
