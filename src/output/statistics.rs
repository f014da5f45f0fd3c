//! `statistics.parquet` and `exceedance.parquet`, computed exactly from a finished
//! `cases.parquet`.
//!
//! The cases file is read back one metric column at a time (10 million cases = 80 MB), the
//! values of the cases that have them are sorted, and everything follows from the sorted
//! column, so the results do not depend on row groups, shards or threads.
//!
//! - `mean` is the sum in sorted order over `count`; `std` the sample standard deviation (n - 1;
//!   null below 2 values); `pXX` the linear-interpolation quantile of the sorted values at
//!   h = (n - 1) p (numpy's default, Hyndman-Fan type 7).
//! - Exceedance: for each metric, 200 levels evenly spaced from its minimum to its maximum (one
//!   level if they are equal); `exceedance_probability` is the share of the cases with values
//!   whose value is strictly above the level, and `exceedances_per_1000_landings` is 1000 times it.

use std::fs::File;
use std::path::Path;
use std::sync::Arc;

use arrow_array::cast::AsArray;
use arrow_array::types::Float64Type;
use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use parquet::arrow::ProjectionMask;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

use super::OutputError;
use super::atomic::AtomicFile;
use super::cases::encode;

/// The quantile columns and their probabilities.
pub const QUANTILES: [(&str, f64); 8] = [
    ("p01", 0.01),
    ("p05", 0.05),
    ("p10", 0.10),
    ("p50", 0.50),
    ("p90", 0.90),
    ("p95", 0.95),
    ("p99", 0.99),
    ("p999", 0.999),
];

/// Number of exceedance levels per metric.
pub const EXCEEDANCE_LEVELS: usize = 200;

/// The statistics of one metric.
#[derive(Clone, Debug, PartialEq)]
pub struct MetricStats {
    /// The metric's name.
    pub metric: String,
    /// Cases with a value.
    pub count: u64,
    /// Mean.
    pub mean: Option<f64>,
    /// Sample standard deviation.
    pub std: Option<f64>,
    /// Smallest value.
    pub min: Option<f64>,
    /// The quantiles of `QUANTILES`, in order.
    pub quantiles: [Option<f64>; 8],
    /// Largest value.
    pub max: Option<f64>,
}

/// The type-7 quantile of sorted, non-empty `x` at probability `p`.
pub fn quantile(x: &[f64], p: f64) -> f64 {
    let h = (x.len() - 1) as f64 * p;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(x.len() - 1);
    x[lo] + (h - lo as f64) * (x[hi] - x[lo])
}

/// The statistics of metric `metric` from its sorted values.
pub fn summarize(metric: &str, sorted: &[f64]) -> MetricStats {
    let n = sorted.len();
    if n == 0 {
        return MetricStats {
            metric: metric.to_string(),
            count: 0,
            mean: None,
            std: None,
            min: None,
            quantiles: [None; 8],
            max: None,
        };
    }
    let mean = sorted.iter().sum::<f64>() / n as f64;
    let std = (n > 1).then(|| (sorted.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1) as f64).sqrt());
    MetricStats {
        metric: metric.to_string(),
        count: n as u64,
        mean: Some(mean),
        std,
        min: Some(sorted[0]),
        quantiles: QUANTILES.map(|(_, p)| Some(quantile(sorted, p))),
        max: Some(sorted[n - 1]),
    }
}

/// (level, exceedance probability) of a sorted, non-empty column.
pub fn exceedance(sorted: &[f64]) -> Vec<(f64, f64)> {
    let (min, max) = (sorted[0], sorted[sorted.len() - 1]);
    let levels = if min == max { 1 } else { EXCEEDANCE_LEVELS };
    let n = sorted.len() as f64;
    (0..levels)
        .map(|k| {
            let level =
                if k + 1 == levels { max } else { min + (max - min) * k as f64 / (EXCEEDANCE_LEVELS - 1) as f64 };
            let above = sorted.len() - sorted.partition_point(|&x| x <= level);
            (level, above as f64 / n)
        })
        .collect()
}

/// The non-null values of column `column` of a Parquet file, sorted.
pub fn sorted_column(path: &Path, column: usize) -> Result<Vec<f64>, OutputError> {
    let io = |source| OutputError::Io { path: path.to_path_buf(), source };
    let builder =
        ParquetRecordBatchReaderBuilder::try_new(File::open(path).map_err(io)?).map_err(|e| encode(path, &e))?;
    let mask = ProjectionMask::roots(builder.parquet_schema(), [column]);
    let rows = builder.metadata().file_metadata().num_rows().max(0) as usize;
    let mut values = Vec::with_capacity(rows);
    for batch in builder.with_projection(mask).build().map_err(|e| encode(path, &e))? {
        let batch = batch.map_err(|e| encode(path, &e))?;
        values.extend(batch.column(0).as_primitive::<Float64Type>().iter().flatten());
    }
    values.sort_unstable_by(f64::total_cmp);
    Ok(values)
}

fn statistics_schema() -> SchemaRef {
    let mut fields = vec![Field::new("metric", DataType::Utf8, false), Field::new("count", DataType::UInt64, false)];
    for name in ["mean", "std", "min"].into_iter().chain(QUANTILES.map(|q| q.0)).chain(["max"]) {
        fields.push(Field::new(name, DataType::Float64, true));
    }
    Arc::new(Schema::new(fields))
}

fn exceedance_schema() -> SchemaRef {
    Arc::new(Schema::new(vec![
        Field::new("metric", DataType::Utf8, false),
        Field::new("level", DataType::Float64, false),
        Field::new("exceedance_probability", DataType::Float64, false),
        Field::new("exceedances_per_1000_landings", DataType::Float64, false),
    ]))
}

fn write_table(path: &Path, batch: &RecordBatch) -> Result<AtomicFile, OutputError> {
    let mut out = AtomicFile::create(path)?;
    let mut writer =
        parquet::arrow::ArrowWriter::try_new(out.take(), batch.schema(), None).map_err(|e| encode(path, &e))?;
    writer.write(batch).map_err(|e| encode(path, &e))?;
    writer.close().map_err(|e| encode(path, &e))?;
    Ok(out)
}

/// Computes the statistics and exceedance tables of the finished cases file `cases` (columns
/// `metrics`, by index and name) and writes them to `dir`, under temporary names until commit.
pub fn write_statistics(
    cases: &Path,
    metrics: &[(usize, String)],
    dir: &Path,
) -> Result<(AtomicFile, AtomicFile), OutputError> {
    let mut stats = Vec::new();
    let (mut exc_metric, mut exc_level, mut exc_p) = (Vec::new(), Vec::new(), Vec::new());
    for (column, name) in metrics {
        let sorted = sorted_column(cases, *column)?;
        stats.push(summarize(name, &sorted));
        if !sorted.is_empty() {
            for (level, p) in exceedance(&sorted) {
                exc_metric.push(name.clone());
                exc_level.push(level);
                exc_p.push(p);
            }
        }
    }
    let stats_path = dir.join("statistics.parquet");
    let opt = |f: &dyn Fn(&MetricStats) -> Option<f64>| -> ArrayRef {
        Arc::new(stats.iter().map(f).collect::<Float64Array>())
    };
    let mut columns: Vec<ArrayRef> = vec![
        Arc::new(StringArray::from_iter_values(stats.iter().map(|s| s.metric.as_str()))),
        Arc::new(UInt64Array::from_iter_values(stats.iter().map(|s| s.count))),
        opt(&|s| s.mean),
        opt(&|s| s.std),
        opt(&|s| s.min),
    ];
    for q in 0..QUANTILES.len() {
        columns.push(opt(&|s| s.quantiles[q]));
    }
    columns.push(opt(&|s| s.max));
    let batch = RecordBatch::try_new(statistics_schema(), columns).map_err(|e| encode(&stats_path, &e))?;
    let stats_file = write_table(&stats_path, &batch)?;

    let exc_path = dir.join("exceedance.parquet");
    let columns: Vec<ArrayRef> = vec![
        Arc::new(StringArray::from_iter_values(exc_metric.iter())),
        Arc::new(Float64Array::from(exc_level)),
        Arc::new(Float64Array::from_iter_values(exc_p.iter().copied())),
        Arc::new(Float64Array::from_iter_values(exc_p.iter().map(|p| 1000.0 * p))),
    ];
    let batch = RecordBatch::try_new(exceedance_schema(), columns).map_err(|e| encode(&exc_path, &e))?;
    let exc_file = write_table(&exc_path, &batch)?;
    Ok((stats_file, exc_file))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn type7_quantiles() {
        let x = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(quantile(&x, 0.0), 1.0);
        assert_eq!(quantile(&x, 1.0), 4.0);
        assert_eq!(quantile(&x, 0.5), 2.5);
        assert!((quantile(&x, 0.1) - 1.3).abs() < 1e-12);
        assert_eq!(quantile(&[7.0], 0.999), 7.0);
    }

    #[test]
    fn exceedance_counts_strictly_above() {
        let x: Vec<f64> = (0..100).map(f64::from).collect();
        let e = exceedance(&x);
        assert_eq!(e.len(), EXCEEDANCE_LEVELS);
        assert_eq!(e[0], (0.0, 0.99));
        assert_eq!(*e.last().unwrap(), (99.0, 0.0));
        assert!(e.windows(2).all(|w| w[1].0 > w[0].0 && w[1].1 <= w[0].1));
        assert_eq!(exceedance(&[2.0, 2.0]), vec![(2.0, 0.0)]);
    }

    #[test]
    fn summary_of_a_small_sample() {
        let s = summarize("m", &[1.0, 2.0, 3.0]);
        assert_eq!((s.count, s.mean, s.min, s.max), (3, Some(2.0), Some(1.0), Some(3.0)));
        assert_eq!(s.std, Some(1.0));
        assert_eq!(summarize("m", &[]).mean, None);
        assert_eq!(summarize("m", &[5.0]).std, None);
    }
}
