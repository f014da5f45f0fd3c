//! Reading a finished campaign output (docs/reference.md, Outputs) for the report: the manifest, the
//! statistics and exceedance tables, one streaming pass over `cases.parquet`, and the optional
//! `compliance.json` and `fatigue.json`.
//!
//! The cases are never held in memory: the pass over `cases.parquet` bins the plotted metrics
//! (over each metric's [min, max] from `statistics.parquet`) and keeps only the rows of the
//! chosen cases, so a report on ten million cases needs a few row groups of memory.

use std::fs::File;
use std::path::Path;

use arrow_array::cast::AsArray;
use arrow_array::types::{Float64Type, Int8Type, UInt64Type};
use arrow_array::{Array, ArrayRef, Float64Array, PrimitiveArray, RecordBatch, StringArray};
use arrow_schema::DataType;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

use super::compliance::Compliance;
use super::error::ReportError;
use crate::output::Manifest;
use crate::output::cases::keys;
use crate::output::fatigue::{FILE as FATIGUE_FILE, Fatigue};
use crate::statistics::{Column, MetricStats, QUANTILES, exceedance};

/// The load metrics that get exceedance curves and histograms, where they have values: the
/// cable-crossing increment only in a campaign whose landings meet a bump.
pub const PLOTTED: [&str; 5] = [
    "peak_ground_force_n",
    "peak_strut_force_n",
    "peak_upper_accel_g",
    "max_stroke_m",
    "cable_crossing_load_increment_n",
];

/// The metrics a `[report] compare_by` campaign draws side by side, where they have values: the
/// plotted loads, the wing force (what an active gear is meant to limit) and what a design variant
/// (a band-pass valve) is meant to change.
pub const COMPARED: [&str; 8] = [
    "peak_ground_force_n",
    "peak_wing_force_n",
    "peak_strut_force_n",
    "peak_upper_accel_g",
    "max_stroke_m",
    "cable_crossing_load_increment_n",
    "cable_crossing_strut_increment_n",
    "max_pressure_rise_pa",
];

/// The metric whose worst and median cases are re-simulated.
pub const CHOICE_METRIC: &str = "peak_ground_force_n";

/// Bins of each histogram.
pub const HISTOGRAM_BINS: usize = 40;

/// Most rows of a sweep's case matrix: the first cases in case order (the governing case is
/// kept beyond them), so that a large grid still gives a page that opens.
pub const MATRIX_ROWS: usize = 1000;

/// The `dist` of the inputs that draw nothing: a campaign whose inputs are all of these is a
/// sweep (a grid, a regulatory preset), every case fixed by its inputs.
const DETERMINISTIC: [&str; 3] = ["fixed", "grid", "part23_descent"];

use crate::output::cases::WEIGHT_COLUMN;

/// The interval columns of `exceedance.parquet` (probabilities, per level).
pub const INTERVAL_COLUMNS: [&str; 2] = ["exceedance_probability_lo", "exceedance_probability_hi"];

/// The four files every campaign output holds.
const REQUIRED: [&str; 4] = ["manifest.json", "cases.parquet", "statistics.parquet", "exceedance.parquet"];

/// Everything the report shows, read from a campaign output directory.
#[derive(Clone, Debug)]
pub struct RunData {
    /// `manifest.json`.
    pub manifest: Manifest,
    /// The effective campaign file, from `cases.parquet`'s metadata (`touchdown.campaign_toml`).
    pub campaign_toml: Option<String>,
    /// `statistics.parquet`, one row per metric.
    pub statistics: Vec<MetricStats>,
    /// `exceedance.parquet`, one curve per metric, in file order.
    pub exceedance: Vec<ExceedanceCurve>,
    /// What the pass over `cases.parquet` found.
    pub cases: CaseScan,
    /// `compliance.json`, if the directory has one.
    pub compliance: Option<Compliance>,
    /// `fatigue.json`, if the directory has one.
    pub fatigue: Option<Fatigue>,
    /// The exceedance curves of each value of the campaign's `[report] compare_by` input.
    pub comparison: Option<Comparison>,
    /// Whether the campaign is a sweep: every input `fixed`, `grid` or `part23_descent`, so its
    /// cases are a matrix of chosen conditions, not a sample (shown as a case matrix).
    pub sweep: bool,
    /// `sensitivity.parquet` (of `touchdown sensitivity`), if the directory has one.
    pub sensitivity: Option<Vec<crate::sensitivity::SensitivityRow>>,
}

/// The exceedance curves of the `COMPARED` metrics for each value of one input, computed from
/// `cases.parquet` as `exceedance.parquet`'s are from all the cases (weighted where the file is).
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// The input.
    pub input: String,
    /// Its values, increasing.
    pub values: Vec<f64>,
    /// Per metric with values, its curve at each of `values` (`None` where no case of that value
    /// has one).
    pub curves: Vec<(String, Vec<Option<ExceedanceCurve>>)>,
}

impl RunData {
    /// The statistics row of `metric`.
    pub fn stats(&self, metric: &str) -> Option<&MetricStats> {
        self.statistics.iter().find(|s| s.metric == metric)
    }
}

/// One level of an exceedance curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExceedancePoint {
    /// The level, in the metric's SI unit.
    pub level: f64,
    /// Share of the cases above the level.
    pub probability: f64,
    /// The 95 % interval of the probability, from `exceedance.parquet`.
    pub interval: (f64, f64),
}

/// The exceedance curve of one metric.
#[derive(Clone, Debug, PartialEq)]
pub struct ExceedanceCurve {
    /// The metric's name.
    pub metric: String,
    /// Its levels, increasing.
    pub points: Vec<ExceedancePoint>,
}

/// A histogram of one metric over [min, max] in `HISTOGRAM_BINS` equal bins.
#[derive(Clone, Debug, PartialEq)]
pub struct Histogram {
    /// The metric's name.
    pub metric: String,
    /// Lower edge of the first bin, SI.
    pub min: f64,
    /// Upper edge of the last bin, SI.
    pub max: f64,
    /// Number (or total weight) of cases in each bin.
    pub bins: Vec<f64>,
}

/// One row of `cases.parquet`.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseRow {
    /// `case_id`.
    pub case_id: u64,
    /// `status`.
    pub status: String,
    /// The input values, in the order of the manifest's `inputs`.
    pub inputs: Vec<f64>,
    /// Every metric column, by name.
    pub metrics: Vec<(String, Option<f64>)>,
}

impl CaseRow {
    /// The value of metric `name`, if the case has one.
    pub fn metric(&self, name: &str) -> Option<f64> {
        self.metrics.iter().find(|(m, _)| m == name).and_then(|(_, v)| *v)
    }
}

/// What one pass over `cases.parquet` gathers.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseScan {
    /// Whether the file has a `weight` column (the histograms are then weighted).
    pub weighted: bool,
    /// Smallest and largest value of each input, in the order of the manifest's `inputs`.
    pub input_ranges: Vec<(f64, f64)>,
    /// Histograms of the `PLOTTED` metrics that have values.
    pub histograms: Vec<Histogram>,
    /// The case with the largest `CHOICE_METRIC` (the first in case order on a tie).
    pub worst: Option<CaseRow>,
    /// The case whose `CHOICE_METRIC` lies closest to its median (p50).
    pub median: Option<CaseRow>,
    /// For a sweep, its first `MATRIX_ROWS` cases in case order, and the case that
    /// `compliance.json`'s checks name first if it comes later; empty for a sample.
    pub rows: Vec<CaseRow>,
}

/// Reads the campaign output in `dir`.
pub fn read_run(dir: &Path) -> Result<RunData, ReportError> {
    if !dir.is_dir() {
        return Err(ReportError::input(dir, "not a directory: give the output directory of `touchdown run`"));
    }
    for name in REQUIRED {
        if !dir.join(name).is_file() {
            return Err(ReportError::input(
                dir.join(name),
                "missing: the directory is not a finished `touchdown run` output (it needs manifest.json, \
                 cases.parquet, statistics.parquet and exceedance.parquet)",
            ));
        }
    }
    let manifest = read_manifest(&dir.join("manifest.json"))?;
    let statistics = read_statistics(&dir.join("statistics.parquet"))?;
    let exceedance = read_exceedance(&dir.join("exceedance.parquet"))?;
    let cases_path = dir.join("cases.parquet");
    let campaign_toml = open(&cases_path)?
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .and_then(|kv| kv.iter().find(|k| k.key == keys::CAMPAIGN_TOML).and_then(|k| k.value.clone()));
    let compliance_path = dir.join("compliance.json");
    let compliance = compliance_path.is_file().then(|| Compliance::read(&compliance_path)).transpose()?;
    let fatigue = Fatigue::read(dir).map_err(|problem| ReportError::input(dir.join(FATIGUE_FILE), problem))?;
    let sweep = campaign_toml.as_deref().is_some_and(is_sweep);
    // The case a sweep's compliance checks name first is kept even beyond the matrix's rows.
    let keep = compliance.as_ref().and_then(|c| c.checks.iter().find_map(|k| k.case_id));
    let cases = scan_cases(&cases_path, &manifest, &statistics, sweep.then_some(keep))?;
    let compare_by = campaign_toml.as_deref().and_then(compare_by);
    let comparison = compare_by.map(|input| compare(&cases_path, &input, &COMPARED)).transpose()?;
    let sensitivity_path = dir.join(crate::sensitivity::SENSITIVITY_FILE);
    let sensitivity = sensitivity_path.is_file().then(|| crate::sensitivity::read(&sensitivity_path)).transpose()?;
    Ok(RunData {
        manifest,
        campaign_toml,
        statistics,
        exceedance,
        cases,
        compliance,
        fatigue,
        comparison,
        sweep,
        sensitivity,
    })
}

/// Whether the campaign file draws nothing: it has `[inputs]` and each is `fixed`, `grid` or
/// `part23_descent` (a bare number is fixed). A cases file may hold a sample: not a sweep.
fn is_sweep(campaign_toml: &str) -> bool {
    let Ok(table) = campaign_toml.parse::<toml::Table>() else { return false };
    let Some(inputs) = table.get("inputs").and_then(|i| i.as_table()) else { return false };
    inputs.values().all(|v| match v.get("dist") {
        Some(d) => d.as_str().is_some_and(|d| DETERMINISTIC.contains(&d)),
        None => !v.is_table(),
    })
}

/// The input that the campaign file's `[report] compare_by` names.
fn compare_by(campaign_toml: &str) -> Option<String> {
    let table: toml::Table = campaign_toml.parse().ok()?;
    table.get("report")?.get("compare_by")?.as_str().map(str::to_string)
}

/// The exceedance curves of each of `metrics` for each value of `input` (columns of
/// `cases.parquet`), from one pass.
pub(super) fn compare<M: AsRef<str>>(path: &Path, input: &str, metrics: &[M]) -> Result<Comparison, ReportError> {
    // (metric, value bits) -> (value of the metric, weight) of every case with one.
    let mut samples: Vec<Vec<(u64, f64, f64)>> = vec![Vec::new(); metrics.len()];
    let mut values: Vec<f64> = Vec::new();
    for batch in read_all(path)? {
        let by = column::<Float64Array>(&batch, input, path)?;
        let weight = match batch.column_by_name(WEIGHT_COLUMN) {
            Some(_) => Some(column::<Float64Array>(&batch, WEIGHT_COLUMN, path)?),
            None => None,
        };
        for (m, metric) in metrics.iter().enumerate() {
            let Some(col) = batch.column_by_name(metric.as_ref()) else { continue };
            let Some(col) = col.as_any().downcast_ref::<Float64Array>() else { continue };
            for i in 0..batch.num_rows() {
                if col.is_null(i) || by.is_null(i) {
                    continue;
                }
                let w = weight.map_or(1.0, |w| w.value(i));
                samples[m].push((by.value(i).to_bits(), col.value(i), w));
            }
        }
        for i in 0..batch.num_rows() {
            let v = by.value(i);
            if !values.contains(&v) {
                if values.len() == crate::campaign::MAX_COMPARED_VALUES {
                    let problem = format!(
                        "column `{input}` ([report] compare_by) has more than {} values: one curve each cannot be read",
                        crate::campaign::MAX_COMPARED_VALUES
                    );
                    return Err(ReportError::input(path, problem));
                }
                values.push(v);
            }
        }
    }
    values.sort_by(f64::total_cmp);
    let mut curves = Vec::new();
    for (m, metric) in metrics.iter().enumerate() {
        let metric = metric.as_ref();
        if samples[m].is_empty() {
            continue;
        }
        let per_value = values
            .iter()
            .map(|v| {
                let mut group: Vec<(f64, f64)> =
                    samples[m].iter().filter(|s| s.0 == v.to_bits()).map(|s| (s.1, s.2)).collect();
                if group.is_empty() {
                    return None;
                }
                group.sort_by(|a, b| a.0.total_cmp(&b.0));
                let weighted = group.iter().any(|g| g.1 != 1.0);
                let col = Column {
                    values: group.iter().map(|g| g.0).collect(),
                    weights: weighted.then(|| group.iter().map(|g| g.1).collect()),
                };
                let points = exceedance(&col)
                    .into_iter()
                    .map(|e| ExceedancePoint { level: e.level, probability: e.probability, interval: (e.lo, e.hi) })
                    .collect();
                Some(ExceedanceCurve { metric: metric.to_string(), points })
            })
            .collect();
        curves.push((metric.to_string(), per_value));
    }
    Ok(Comparison { input: input.to_string(), values, curves })
}

pub(super) fn read_manifest(path: &Path) -> Result<Manifest, ReportError> {
    let text = std::fs::read_to_string(path).map_err(|e| ReportError::input(path, format!("cannot read: {e}")))?;
    serde_json::from_str(&text).map_err(|e| ReportError::input(path, format!("not a touchdown manifest: {e}")))
}

pub(super) fn open(path: &Path) -> Result<ParquetRecordBatchReaderBuilder<File>, ReportError> {
    let file = File::open(path).map_err(|e| ReportError::input(path, format!("cannot read: {e}")))?;
    ParquetRecordBatchReaderBuilder::try_new(file)
        .map_err(|e| ReportError::input(path, format!("not a Parquet file: {e}")))
}

/// Every batch of the Parquet file at `path`.
fn read_all(path: &Path) -> Result<Vec<RecordBatch>, ReportError> {
    let reader = open(path)?.build().map_err(|e| ReportError::input(path, format!("cannot read: {e}")))?;
    reader.map(|b| b.map_err(|e| ReportError::input(path, format!("cannot read: {e}")))).collect()
}

/// Column `name` of `batch` as an array of type `T`, or an error naming the file.
fn column<'a, T: Array + 'static>(batch: &'a RecordBatch, name: &str, path: &Path) -> Result<&'a T, ReportError> {
    let col = batch
        .column_by_name(name)
        .ok_or_else(|| ReportError::input(path, format!("has no column `{name}`: not a file written by touchdown")))?;
    col.as_any().downcast_ref::<T>().ok_or_else(|| {
        ReportError::input(path, format!("column `{name}` is {}, not the type touchdown writes", col.data_type()))
    })
}

pub(super) fn read_statistics(path: &Path) -> Result<Vec<MetricStats>, ReportError> {
    let mut rows = Vec::new();
    for batch in read_all(path)? {
        let metric = column::<StringArray>(&batch, "metric", path)?;
        let count = column::<PrimitiveArray<UInt64Type>>(&batch, "count", path)?;
        let f = |name: &str| column::<Float64Array>(&batch, name, path);
        let (mean, std, min, max) = (f("mean")?, f("std")?, f("min")?, f("max")?);
        let quantiles = QUANTILES.iter().map(|(q, _)| f(q)).collect::<Result<Vec<_>, _>>()?;
        let get = |a: &Float64Array, i: usize| (!a.is_null(i)).then(|| a.value(i));
        for i in 0..batch.num_rows() {
            rows.push(MetricStats {
                metric: metric.value(i).to_string(),
                count: count.value(i),
                mean: get(mean, i),
                std: get(std, i),
                min: get(min, i),
                quantiles: std::array::from_fn(|q| get(quantiles[q], i)),
                max: get(max, i),
            });
        }
    }
    Ok(rows)
}

pub(super) fn read_exceedance(path: &Path) -> Result<Vec<ExceedanceCurve>, ReportError> {
    let mut curves: Vec<ExceedanceCurve> = Vec::new();
    for batch in read_all(path)? {
        let metric = column::<StringArray>(&batch, "metric", path)?;
        let level = column::<Float64Array>(&batch, "level", path)?;
        let p = column::<Float64Array>(&batch, "exceedance_probability", path)?;
        let lo = column::<Float64Array>(&batch, INTERVAL_COLUMNS[0], path)?;
        let hi = column::<Float64Array>(&batch, INTERVAL_COLUMNS[1], path)?;
        for i in 0..batch.num_rows() {
            let interval = (lo.value(i), hi.value(i));
            let point = ExceedancePoint { level: level.value(i), probability: p.value(i), interval };
            match curves.last_mut() {
                Some(c) if c.metric == metric.value(i) => c.points.push(point),
                _ => curves.push(ExceedanceCurve { metric: metric.value(i).to_string(), points: vec![point] }),
            }
        }
    }
    Ok(curves)
}

/// The `status` of row `i`: dictionary-encoded as touchdown writes it, or plain text.
pub(super) fn status_at(status: &ArrayRef, i: usize, path: &Path) -> Result<String, ReportError> {
    if let Some(d) = status.as_dictionary_opt::<Int8Type>() {
        if let Some(names) = d.values().as_string_opt::<i32>() {
            return Ok(names.value(d.keys().value(i) as usize).to_string());
        }
    } else if let Some(s) = status.as_string_opt::<i32>() {
        return Ok(s.value(i).to_string());
    }
    Err(ReportError::input(path, format!("column `status` is {}, not text", status.data_type())))
}

/// Where the columns of `cases.parquet` are.
struct Columns {
    case_id: usize,
    status: usize,
    inputs: Vec<usize>,
    metrics: Vec<usize>,
}

/// Row `i` of a cases batch.
fn case_row(batch: &RecordBatch, i: usize, cols: &Columns, path: &Path) -> Result<CaseRow, ReportError> {
    let f64_at = |c: usize| {
        let a = batch.column(c).as_primitive::<Float64Type>();
        (!a.is_null(i)).then(|| a.value(i))
    };
    let schema = batch.schema();
    Ok(CaseRow {
        case_id: batch.column(cols.case_id).as_primitive::<UInt64Type>().value(i),
        status: status_at(batch.column(cols.status), i, path)?,
        inputs: cols.inputs.iter().map(|&c| f64_at(c).unwrap_or(f64::NAN)).collect(),
        metrics: cols.metrics.iter().map(|&c| (schema.field(c).name().clone(), f64_at(c))).collect(),
    })
}

/// One pass over the cases; `matrix` (for a sweep) asks for its rows, with the case to keep
/// beyond `MATRIX_ROWS`.
fn scan_cases(
    path: &Path,
    manifest: &Manifest,
    stats: &[MetricStats],
    matrix: Option<Option<u64>>,
) -> Result<CaseScan, ReportError> {
    let builder = open(path)?;
    let schema = builder.schema().clone();
    let index = |name: &str, want: &str, ty: &DataType| -> Result<usize, ReportError> {
        let (i, field) = schema.column_with_name(name).ok_or_else(|| {
            ReportError::input(path, format!("has no column `{name}` ({want}): not the cases file of this manifest"))
        })?;
        if field.data_type() != ty {
            return Err(ReportError::input(path, format!("column `{name}` is {}, not {ty}", field.data_type())));
        }
        Ok(i)
    };
    let float = DataType::Float64;
    let case_id = index("case_id", "the case index", &DataType::UInt64)?;
    let status = schema
        .column_with_name("status")
        .ok_or_else(|| ReportError::input(path, "has no column `status`: not the cases file of this manifest"))?
        .0;
    let inputs =
        manifest.inputs.iter().map(|k| index(k, "an input of the manifest", &float)).collect::<Result<Vec<_>, _>>()?;
    let plotted = PLOTTED.map(|m| index(m, "a metric of cases.parquet", &float));
    let weight = match schema.column_with_name(WEIGHT_COLUMN) {
        Some(_) => Some(index(WEIGHT_COLUMN, "the case weights", &float)?),
        None => None,
    };
    // The metrics are the Float64 columns after `status` (not the fatigue lists), less the weight.
    let metrics = (status + 1..schema.fields().len())
        .filter(|&c| Some(c) != weight && schema.field(c).data_type() == &DataType::Float64)
        .collect();
    let cols = Columns { case_id, status, inputs, metrics };

    // Histograms of the plotted metrics that have values, with their column.
    let mut histograms: Vec<(usize, Histogram)> = Vec::new();
    for (m, c) in PLOTTED.iter().zip(plotted) {
        let c = c?;
        if let Some((min, max)) = stats.iter().find(|s| s.metric == *m).and_then(|s| Some((s.min?, s.max?))) {
            histograms.push((c, Histogram { metric: m.to_string(), min, max, bins: vec![0.0; HISTOGRAM_BINS] }));
        }
    }
    let choice = schema.column_with_name(CHOICE_METRIC).expect("a plotted metric, checked above").0;
    let p50_at = QUANTILES.iter().position(|q| q.0 == "p50").expect("p50 is a quantile column");
    let p50 = stats.iter().find(|s| s.metric == CHOICE_METRIC).and_then(|s| s.quantiles[p50_at]);
    let mut input_ranges = vec![(f64::INFINITY, f64::NEG_INFINITY); cols.inputs.len()];
    // (value, row) of the worst case and (distance to p50, row) of the median one.
    let mut worst: Option<(f64, CaseRow)> = None;
    let mut median: Option<(f64, CaseRow)> = None;
    let mut rows = Vec::new();

    let reader = builder.build().map_err(|e| ReportError::input(path, format!("cannot read: {e}")))?;
    for batch in reader {
        let batch = batch.map_err(|e| ReportError::input(path, format!("cannot read: {e}")))?;
        let weights = weight.map(|w| batch.column(w).as_primitive::<Float64Type>());
        let weight_at = |i: usize| weights.map_or(1.0, |w| if w.is_null(i) { 0.0 } else { w.value(i) });
        for (range, &c) in input_ranges.iter_mut().zip(&cols.inputs) {
            for v in batch.column(c).as_primitive::<Float64Type>().iter().flatten() {
                *range = (range.0.min(v), range.1.max(v));
            }
        }
        for (c, h) in &mut histograms {
            let width = h.max - h.min;
            for (i, v) in batch.column(*c).as_primitive::<Float64Type>().iter().enumerate() {
                let Some(v) = v else { continue };
                let bin = if width > 0.0 { ((v - h.min) / width * HISTOGRAM_BINS as f64) as usize } else { 0 };
                h.bins[bin.min(HISTOGRAM_BINS - 1)] += weight_at(i);
            }
        }
        if let Some(keep) = matrix {
            let ids = batch.column(cols.case_id).as_primitive::<UInt64Type>();
            for i in 0..batch.num_rows() {
                if rows.len() < MATRIX_ROWS || Some(ids.value(i)) == keep {
                    rows.push(case_row(&batch, i, &cols, path)?);
                }
            }
        }
        for (i, v) in batch.column(choice).as_primitive::<Float64Type>().iter().enumerate() {
            let Some(v) = v else { continue };
            // Strict comparisons: the first case in case order wins a tie.
            if worst.as_ref().is_none_or(|(w, _)| v > *w) {
                worst = Some((v, case_row(&batch, i, &cols, path)?));
            }
            if let Some(p50) = p50 {
                if median.as_ref().is_none_or(|(d, _)| (v - p50).abs() < *d) {
                    median = Some(((v - p50).abs(), case_row(&batch, i, &cols, path)?));
                }
            }
        }
    }
    Ok(CaseScan {
        weighted: weight.is_some(),
        input_ranges,
        histograms: histograms.into_iter().map(|(_, h)| h).collect(),
        worst: worst.map(|w| w.1),
        median: median.map(|m| m.1),
        rows,
    })
}
