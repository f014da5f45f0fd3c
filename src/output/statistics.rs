//! `statistics.parquet`, `exceedance.parquet` and `spectrum.parquet`, computed exactly from a
//! finished `cases.parquet` (the statistics themselves are `crate::statistics`').
//!
//! The cases file is read back one metric column at a time (10 million cases = 80 MB, twice that
//! with weights), the values of the cases that have them are sorted, and the tables follow from
//! the sorted column.
//!
//! The three are long-format (a row per metric, level or bin): each has a `unit` column, the
//! row's metric's unit, which the columns in that unit point to (`schema::with_row_unit`).
//! Their file metadata is the cases file's provenance (`schema::provenance_of`).

use std::fs::File;
use std::path::Path;
use std::sync::Arc;

use arrow_array::cast::AsArray;
use arrow_array::types::Float64Type;
use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use parquet::arrow::ProjectionMask;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::file::properties::WriterProperties;

use super::OutputError;
use super::atomic::AtomicFile;
use super::cases::{encode, metric_unit};
use super::schema::{UNIT_COLUMN, key_values, with_row_unit, with_unit};
use crate::gear::DIMENSIONLESS;
use crate::statistics::{Bin, Column, Exceedance, MetricStats, QUANTILES, exceedance, spectrum, summarize};

/// The non-null values of column `column` of a Parquet file, sorted, with the values of the
/// weight column `weight` of the same rows if given.
pub fn sorted_column(path: &Path, column: usize, weight: Option<usize>) -> Result<Column, OutputError> {
    let io = |source| OutputError::Io { path: path.to_path_buf(), source };
    let builder =
        ParquetRecordBatchReaderBuilder::try_new(File::open(path).map_err(io)?).map_err(|e| encode(path, &e))?;
    let roots: Vec<usize> = std::iter::once(column).chain(weight).collect();
    let mask = ProjectionMask::roots(builder.parquet_schema(), roots);
    let rows = builder.metadata().file_metadata().num_rows().max(0) as usize;
    let mut pairs: Vec<(f64, f64)> = Vec::with_capacity(rows);
    for batch in builder.with_projection(mask).build().map_err(|e| encode(path, &e))? {
        let batch = batch.map_err(|e| encode(path, &e))?;
        // The projection keeps file order: the metric before or after the weight.
        let (vi, wi) = if weight.is_some_and(|w| w < column) { (1, 0) } else { (0, 1) };
        let v = batch.column(vi).as_primitive::<Float64Type>();
        match weight {
            None => pairs.extend(v.iter().flatten().map(|x| (x, 1.0))),
            Some(_) => {
                let w = batch.column(wi).as_primitive::<Float64Type>();
                pairs.extend(v.iter().zip(w.iter()).filter_map(|(x, w)| Some((x?, w?))));
            }
        }
    }
    pairs.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let values = pairs.iter().map(|p| p.0).collect();
    let weights = weight.map(|_| pairs.iter().map(|p| p.1).collect());
    Ok(Column { values, weights })
}

/// The first two columns of a long-format file: the metric and its unit.
fn metric_and_unit() -> [Field; 2] {
    [Field::new("metric", DataType::Utf8, false), Field::new(UNIT_COLUMN, DataType::Utf8, false)]
}

/// A plain number's Float64 column.
fn ratio(name: &str, nullable: bool) -> Field {
    with_unit(Field::new(name, DataType::Float64, nullable), DIMENSIONLESS)
}

/// The schema of `statistics.parquet`.
pub fn statistics_schema() -> SchemaRef {
    let mut fields = metric_and_unit().to_vec();
    fields.push(with_unit(Field::new("count", DataType::UInt64, false), DIMENSIONLESS));
    for name in ["mean", "std", "min"].into_iter().chain(QUANTILES.map(|q| q.0)).chain(["max"]) {
        fields.push(with_row_unit(Field::new(name, DataType::Float64, true)));
    }
    Arc::new(Schema::new(fields))
}

/// The schema of `exceedance.parquet`.
pub fn exceedance_schema() -> SchemaRef {
    let mut fields = metric_and_unit().to_vec();
    fields.extend([
        with_row_unit(Field::new("level", DataType::Float64, false)),
        ratio("exceedance_probability", false),
        ratio("exceedances_per_1000_landings", false),
        ratio("exceedance_probability_lo", false),
        ratio("exceedance_probability_hi", false),
    ]);
    Arc::new(Schema::new(fields))
}

/// The schema of `spectrum.parquet`.
pub fn spectrum_schema() -> SchemaRef {
    let mut fields = metric_and_unit().to_vec();
    fields.extend([
        with_row_unit(Field::new("bin_low", DataType::Float64, false)),
        with_row_unit(Field::new("bin_high", DataType::Float64, false)),
        with_unit(Field::new("cases", DataType::UInt64, false), DIMENSIONLESS),
        ratio("probability", false),
        ratio("per_1000_landings", false),
    ]);
    Arc::new(Schema::new(fields))
}

/// The `metric` and `unit` columns of the rows of `metrics`.
fn metric_columns<'a>(metrics: impl Iterator<Item = &'a str> + Clone) -> [ArrayRef; 2] {
    [
        Arc::new(StringArray::from_iter_values(metrics.clone())),
        Arc::new(StringArray::from_iter_values(metrics.map(metric_unit))),
    ]
}

fn write_table(path: &Path, batch: &RecordBatch, metadata: &[(String, String)]) -> Result<AtomicFile, OutputError> {
    let mut out = AtomicFile::create(path)?;
    let props = WriterProperties::builder().set_key_value_metadata(Some(key_values(&batch.schema(), metadata))).build();
    let mut writer =
        parquet::arrow::ArrowWriter::try_new(out.take(), batch.schema(), Some(props)).map_err(|e| encode(path, &e))?;
    writer.write(batch).map_err(|e| encode(path, &e))?;
    writer.close().map_err(|e| encode(path, &e))?;
    Ok(out)
}

/// The files `write_statistics` writes, in their commit order.
pub const STATISTICS_FILES: [&str; 3] = ["statistics.parquet", "exceedance.parquet", "spectrum.parquet"];

/// Computes the statistics, exceedance and spectrum tables of the finished cases file `cases`
/// (columns `metrics`, by index and name; `weight`, the index of the weight column of an
/// importance-sampled campaign) and writes them to `dir` with the file metadata `metadata`,
/// under temporary names until commit. Returns the files in the order of `STATISTICS_FILES`.
pub fn write_statistics(
    cases: &Path,
    metrics: &[(usize, String)],
    weight: Option<usize>,
    dir: &Path,
    metadata: &[(String, String)],
) -> Result<Vec<AtomicFile>, OutputError> {
    let mut stats = Vec::new();
    let mut exc: Vec<(String, Exceedance)> = Vec::new();
    let mut bins: Vec<(String, Bin)> = Vec::new();
    for (column, name) in metrics {
        let col = sorted_column(cases, *column, weight)?;
        stats.push(summarize(name, &col));
        if !col.values.is_empty() {
            exc.extend(exceedance(&col).into_iter().map(|e| (name.clone(), e)));
            bins.extend(spectrum(&col).into_iter().map(|b| (name.clone(), b)));
        }
    }
    let stats_path = dir.join(STATISTICS_FILES[0]);
    let opt = |f: &dyn Fn(&MetricStats) -> Option<f64>| -> ArrayRef {
        Arc::new(stats.iter().map(f).collect::<Float64Array>())
    };
    let mut columns: Vec<ArrayRef> = metric_columns(stats.iter().map(|s| s.metric.as_str())).to_vec();
    columns.extend([
        Arc::new(UInt64Array::from_iter_values(stats.iter().map(|s| s.count))) as ArrayRef,
        opt(&|s| s.mean),
        opt(&|s| s.std),
        opt(&|s| s.min),
    ]);
    for q in 0..QUANTILES.len() {
        columns.push(opt(&|s| s.quantiles[q]));
    }
    columns.push(opt(&|s| s.max));
    let batch = RecordBatch::try_new(statistics_schema(), columns).map_err(|e| encode(&stats_path, &e))?;
    let stats_file = write_table(&stats_path, &batch, metadata)?;

    let exc_path = dir.join(STATISTICS_FILES[1]);
    let f64s = |f: &dyn Fn(&Exceedance) -> f64| -> ArrayRef {
        Arc::new(Float64Array::from_iter_values(exc.iter().map(|(_, e)| f(e))))
    };
    let mut columns: Vec<ArrayRef> = metric_columns(exc.iter().map(|(m, _)| m.as_str())).to_vec();
    columns.extend([
        f64s(&|e| e.level),
        f64s(&|e| e.probability),
        f64s(&|e| 1000.0 * e.probability),
        f64s(&|e| e.lo),
        f64s(&|e| e.hi),
    ]);
    let batch = RecordBatch::try_new(exceedance_schema(), columns).map_err(|e| encode(&exc_path, &e))?;
    let exc_file = write_table(&exc_path, &batch, metadata)?;

    let spectrum_path = dir.join(STATISTICS_FILES[2]);
    let f64s = |f: &dyn Fn(&Bin) -> f64| -> ArrayRef {
        Arc::new(Float64Array::from_iter_values(bins.iter().map(|(_, b)| f(b))))
    };
    let mut columns: Vec<ArrayRef> = metric_columns(bins.iter().map(|(m, _)| m.as_str())).to_vec();
    columns.extend([
        f64s(&|b| b.low),
        f64s(&|b| b.high),
        Arc::new(UInt64Array::from_iter_values(bins.iter().map(|(_, b)| b.cases))),
        f64s(&|b| b.probability),
        f64s(&|b| 1000.0 * b.probability),
    ]);
    let batch = RecordBatch::try_new(spectrum_schema(), columns).map_err(|e| encode(&spectrum_path, &e))?;
    let spectrum_file = write_table(&spectrum_path, &batch, metadata)?;
    Ok(vec![stats_file, exc_file, spectrum_file])
}
