//! Time history of one landing as Parquet or CSV (by the file's extension).
//!
//! Each column is named with its unit (`t_s`, `upper_accel_g`); the Parquet file also carries
//! it as field metadata `unit` and the gear file, its SHA-256 and the commit as file metadata.

use super::OutputError;
use super::atomic::AtomicFile;
use super::cases::keys;
use super::digest::file_sha256;
use super::schema::{STANDARD_GRAVITY, key_values, with_unit};
use crate::solver::outcome::HistoryRow;
use arrow_array::{ArrayRef, Float64Array, RecordBatch};
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use parquet::file::properties::WriterProperties;
use std::io::Write;
use std::path::Path;
use std::sync::Arc;

/// A history column: its name (with unit), its unit and how to read it from a row.
pub type Column = (&'static str, &'static str, fn(&HistoryRow) -> f64);

/// Column names (with units), units and accessors, in output order.
pub const COLUMNS: [Column; 27] = [
    ("t_s", "s", |r| r.t_s),
    ("z1_m", "m", |r| r.z1_m),
    ("z2_m", "m", |r| r.z2_m),
    ("v1_mps", "m/s", |r| r.v1_mps),
    ("v2_mps", "m/s", |r| r.v2_mps),
    ("stroke_m", "m", |r| r.stroke_m),
    ("stroke_rate_mps", "m/s", |r| r.stroke_rate_mps),
    ("ground_force_n", "N", |r| r.ground_force_n),
    ("drag_force_n", "N", |r| r.drag_force_n),
    ("strut_force_n", "N", |r| r.strut_force_n),
    ("hydraulic_force_n", "N", |r| r.hydraulic_force_n),
    ("air_force_n", "N", |r| r.air_force_n),
    ("friction_force_n", "N", |r| r.friction_force_n),
    ("normal_force_n", "N", |r| r.normal_force_n),
    ("upper_accel_g", STANDARD_GRAVITY, |r| r.upper_accel_g),
    ("lower_accel_g", STANDARD_GRAVITY, |r| r.lower_accel_g),
    ("locked", "1", |r| r.locked),
    ("fore_aft_deflection_m", "m", |r| r.fore_aft_deflection_m),
    ("fore_aft_force_n", "N", |r| r.fore_aft_force_n),
    ("wing_deflection_m", "m", |r| r.wing_deflection_m),
    ("wing_force_n", "N", |r| r.wing_force_n),
    ("dynamic_pressure_pa", "Pa", |r| r.dynamic_pressure_pa),
    ("control_pressure_pa", "Pa", |r| r.control_pressure_pa),
    ("valve_lift_m", "m", |r| r.valve_lift_m),
    ("control_flow_lpm", "L/min", |r| r.control_flow_lpm),
    ("control_volume_l", "L", |r| r.control_volume_l),
    ("control_phase", "1", |r| r.control_phase),
];

/// Output formats of a history.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HistoryFormat {
    /// Apache Parquet.
    Parquet,
    /// Comma-separated text with a header row.
    Csv,
}

/// The format a history path asks for by its extension (checked before any case runs).
pub fn history_format(path: &Path) -> Result<HistoryFormat, OutputError> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("parquet") => Ok(HistoryFormat::Parquet),
        Some("csv") => Ok(HistoryFormat::Csv),
        _ => Err(OutputError::UnknownFormat { path: path.to_path_buf() }),
    }
}

/// Write a history of a landing of the gear file `gear` to `path`: `.parquet` or `.csv`.
pub fn write_history(path: &Path, rows: &[HistoryRow], gear: &Path) -> Result<(), OutputError> {
    let columns: Vec<TableColumn> = COLUMNS
        .iter()
        .map(|(name, unit, get)| TableColumn { name: name.to_string(), unit, values: rows.iter().map(get).collect() })
        .collect();
    write_table(path, &columns, gear)
}

/// A column of a history table: its name (with unit), its unit and its values.
pub struct TableColumn {
    /// The column's name, its unit last (`t_s`).
    pub name: String,
    /// The unit, as the field metadata `unit` carries it.
    pub unit: &'static str,
    /// One value per instant.
    pub values: Vec<f64>,
}

/// Write the history `columns` (all of one length) of a landing computed from the input file
/// `input` (a gear or an airplane file) on the CPU path to `path`: `.parquet` or `.csv`.
pub fn write_table(path: &Path, columns: &[TableColumn], input: &Path) -> Result<(), OutputError> {
    match history_format(path)? {
        HistoryFormat::Parquet => write_parquet(path, columns, input),
        HistoryFormat::Csv => write_csv(path, columns),
    }
}

fn write_csv(path: &Path, columns: &[TableColumn]) -> Result<(), OutputError> {
    let mut out = AtomicFile::create(path)?;
    let mut text = columns.iter().map(|c| c.name.as_str()).collect::<Vec<_>>().join(",");
    text.push('\n');
    for r in 0..columns.first().map_or(0, |c| c.values.len()) {
        let line: Vec<String> = columns.iter().map(|c| format!("{:e}", c.values[r])).collect();
        text.push_str(&line.join(","));
        text.push('\n');
    }
    out.file().write_all(text.as_bytes()).map_err(|source| OutputError::Io { path: path.to_path_buf(), source })?;
    out.commit()
}

/// The schema of a single gear's history file.
pub fn history_schema() -> SchemaRef {
    table_schema(COLUMNS.iter().map(|(n, u, _)| (*n, *u)))
}

fn table_schema<'a>(columns: impl Iterator<Item = (&'a str, &'a str)>) -> SchemaRef {
    Arc::new(Schema::new(
        columns.map(|(n, u)| with_unit(Field::new(n, DataType::Float64, false), u)).collect::<Vec<_>>(),
    ))
}

fn write_parquet(path: &Path, columns: &[TableColumn], input: &Path) -> Result<(), OutputError> {
    let encode = |e: &dyn std::fmt::Display| OutputError::Encode { path: path.to_path_buf(), message: e.to_string() };
    let schema = table_schema(columns.iter().map(|c| (c.name.as_str(), c.unit)));
    let arrays: Vec<ArrayRef> =
        columns.iter().map(|c| Arc::new(Float64Array::from(c.values.clone())) as ArrayRef).collect();
    let batch = RecordBatch::try_new(schema.clone(), arrays).map_err(|e| encode(&e))?;
    let (input_sha256, _) = file_sha256(input)?;
    // `case` and `airplane` integrate on the CPU path, in f64.
    let metadata = [
        (keys::GEAR, input.display().to_string()),
        (keys::GEAR_SHA256, input_sha256),
        (keys::VERSION, env!("CARGO_PKG_VERSION").to_string()),
        (keys::COMMIT, crate::COMMIT.to_string()),
        (keys::BACKEND, "cpu".to_string()),
        (keys::PRECISION, "f64".to_string()),
    ]
    .map(|(k, v)| (k.to_string(), v));
    let props = WriterProperties::builder().set_key_value_metadata(Some(key_values(&schema, &metadata))).build();
    let mut out = AtomicFile::create(path)?;
    let mut writer = parquet::arrow::ArrowWriter::try_new(out.take(), schema, Some(props)).map_err(|e| encode(&e))?;
    writer.write(&batch).map_err(|e| encode(&e))?;
    writer.close().map_err(|e| encode(&e))?;
    out.commit()
}
