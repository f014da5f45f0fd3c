//! What every output Parquet file says about itself, declared once for all of them: the unit
//! of each column and where the file came from.
//!
//! A column with one unit carries it as field metadata `unit`. In a long-format file (one row
//! per metric and level: statistics, exceedance, spectrum) a column's unit is the row's metric's,
//! so the file has a `unit` column beside `metric`, and those columns carry field metadata
//! `unit_column = unit` instead: pandas, polars and DuckDB drop Arrow field metadata, but they
//! keep a column. Every unit string is one the gear files' parser reads (`gear::unit_in_si`):
//! `gn` for standard gravity (`g` is the gram), `1` for a plain number.
//!
//! Every file computed from `cases.parquet` repeats its provenance (`PROVENANCE`): the campaign
//! and the gear with their SHA-256, the commit, the device and precision, and for an
//! importance-sampled campaign that it is weighted, how, and its effective sample size.

use std::collections::HashMap;
use std::fs::File;
use std::path::Path;

use arrow_schema::Field;
use parquet::file::metadata::KeyValue;
use parquet::file::reader::{FileReader, SerializedFileReader};

use super::OutputError;
use super::cases::{encode, keys};
use crate::gear::DIMENSIONLESS;

/// The field metadata key of a column's unit.
pub const UNIT_KEY: &str = "unit";
/// The column of a long-format file that holds each row's unit.
pub const UNIT_COLUMN: &str = "unit";
/// The field metadata key of a column whose unit is that of its row (`unit_column = unit`).
pub const UNIT_COLUMN_KEY: &str = "unit_column";
/// Standard gravity, the unit of the accelerations (`peak_upper_accel_g`); `g` is the gram.
pub const STANDARD_GRAVITY: &str = "gn";

/// `field` with its unit as field metadata (`1` for an empty unit: a plain number).
pub fn with_unit(field: Field, unit: &str) -> Field {
    let unit = if unit.is_empty() { DIMENSIONLESS } else { unit };
    field.with_metadata(HashMap::from([(UNIT_KEY.to_string(), unit.to_string())]))
}

/// `field` of a long-format file whose unit is its row's, in the `unit` column.
pub fn with_row_unit(field: Field) -> Field {
    field.with_metadata(HashMap::from([(UNIT_COLUMN_KEY.to_string(), UNIT_COLUMN.to_string())]))
}

/// The file metadata keys of `cases.parquet` that every file computed from it repeats, in
/// this order (those the cases file has).
pub const PROVENANCE: [&str; 16] = [
    keys::CAMPAIGN,
    keys::CAMPAIGN_SHA256,
    keys::GEAR,
    keys::GEAR_SHA256,
    keys::VERSION,
    keys::COMMIT,
    keys::BACKEND,
    keys::ADAPTER,
    keys::PRECISION,
    keys::MASTER_SEED,
    keys::CASES,
    keys::SHARD,
    keys::WEIGHTED,
    keys::WEIGHT_COLUMN,
    keys::WEIGHTING,
    keys::EFFECTIVE_SAMPLE_SIZE,
];

/// What `touchdown.weighting` says in a weighted `cases.parquet`.
pub const WEIGHTING_CASES: &str = "importance-sampled: each row stands for `weight` landings of the campaign's \
     distributions; weight every count, mean, quantile and exceedance by the column `weight` (the reference's \
     query gives the engine's weighted 1-in-1000 value); an unweighted statistic of these rows describes the \
     proposal, not the landings";
/// What `touchdown.weighting` says in a file computed from a weighted `cases.parquet`.
pub const WEIGHTING_RESULTS: &str =
    "importance-sampled: every value of this file is already weighted by the cases' `weight`";

/// The provenance (`PROVENANCE`) of the finished cases file `cases`, as files computed from it
/// write it: the same keys, `touchdown.weighting` saying that their values are weighted.
pub fn provenance_of(cases: &Path) -> Result<Vec<(String, String)>, OutputError> {
    let io = |source| OutputError::Io { path: cases.to_path_buf(), source };
    let reader = SerializedFileReader::new(File::open(cases).map_err(io)?).map_err(|e| encode(cases, &e))?;
    let kv = reader.metadata().file_metadata().key_value_metadata().cloned().unwrap_or_default();
    let value = |key: &str| kv.iter().find(|k| k.key == key).and_then(|k| k.value.clone());
    Ok(PROVENANCE
        .iter()
        .filter_map(|key| {
            let v = value(key)?;
            Some((key.to_string(), if *key == keys::WEIGHTING { WEIGHTING_RESULTS.to_string() } else { v }))
        })
        .collect())
}

/// File metadata as Parquet writes it.
pub fn key_values(metadata: &[(String, String)]) -> Vec<KeyValue> {
    metadata.iter().map(|(k, v)| KeyValue::new(k.clone(), v.clone())).collect()
}
