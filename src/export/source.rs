//! The result files of a finished output, checked before they are read: the directory passes
//! `touchdown verify`, and each file is decoded from the very bytes whose SHA-256 is checked
//! against the manifest, so that a file replaced between the check and the read is refused.

use std::path::Path;

use arrow_array::cast::AsArray;
use arrow_array::types::{Float32Type, Float64Type, Int8Type, UInt64Type};
use arrow_array::{Array, ArrayRef, RecordBatch};
use arrow_schema::{DataType, SchemaRef};
use bytes::Bytes;
use parquet::arrow::arrow_reader::{ParquetRecordBatchReader, ParquetRecordBatchReaderBuilder};

use crate::error::Error;
use crate::output::cases::encode;
use crate::output::digest::sha256_hex;
use crate::output::schema::{UNIT_COLUMN_KEY, UNIT_KEY};
use crate::output::{Manifest, OutputError};
use crate::run::{RESULT_FILES, verify};

/// What the units row says under a column whose unit is its row's (`unit` column).
pub const ROW_UNIT: &str = "(unit column)";

/// One result file, ready to be written out.
pub struct Table {
    /// The file's name, `cases.parquet`.
    pub file: String,
    /// Its schema.
    pub schema: SchemaRef,
    /// Its file metadata, without the encoded Arrow schema.
    pub metadata: Vec<(String, String)>,
    data: Bytes,
}

/// One value as a spreadsheet holds it.
#[derive(Clone, Debug, PartialEq)]
pub enum Cell {
    /// A null.
    Empty,
    /// A floating-point number.
    Number(f64),
    /// An unsigned integer (case ids, counts).
    Integer(u64),
    /// Text (a status, a metric's name); also a list of numbers, as `[a, b, c]`.
    Text(String),
    /// A flag.
    Bool(bool),
}

impl Cell {
    /// The cell as CSV text: the shortest form that reads back to the same number, empty for a
    /// null.
    pub fn text(&self) -> String {
        match self {
            Cell::Empty => String::new(),
            Cell::Number(x) => format!("{x:?}"),
            Cell::Integer(n) => n.to_string(),
            Cell::Text(s) => s.clone(),
            Cell::Bool(b) => b.to_string(),
        }
    }
}

impl Table {
    /// The column names.
    pub fn columns(&self) -> Vec<&str> {
        self.schema.fields().iter().map(|f| f.name().as_str()).collect()
    }

    /// Each column's unit (`ROW_UNIT` where it is the row's, empty for text and flags).
    pub fn units(&self) -> Vec<&str> {
        self.schema.fields().iter().map(|f| unit_of(f)).collect()
    }

    /// The rows, a record batch at a time.
    pub fn batches(&self) -> Result<ParquetRecordBatchReader, OutputError> {
        let path = Path::new(&self.file);
        let builder = ParquetRecordBatchReaderBuilder::try_new(self.data.clone()).map_err(|e| encode(path, &e))?;
        builder.build().map_err(|e| encode(path, &e))
    }

    /// The row count.
    pub fn rows(&self) -> Result<u64, OutputError> {
        let builder = ParquetRecordBatchReaderBuilder::try_new(self.data.clone())
            .map_err(|e| encode(Path::new(&self.file), &e))?;
        Ok(builder.metadata().file_metadata().num_rows().max(0) as u64)
    }
}

/// The unit the export writes for the column `f`.
fn unit_of(f: &arrow_schema::Field) -> &str {
    match (f.metadata().get(UNIT_KEY), f.metadata().get(UNIT_COLUMN_KEY)) {
        (Some(u), _) => u.as_str(),
        (None, Some(_)) => ROW_UNIT,
        (None, None) => "",
    }
}

/// Row `i` of `batch`, cell by cell.
pub fn row(batch: &RecordBatch, i: usize) -> Vec<Cell> {
    batch.columns().iter().map(|c| cell(c, i)).collect()
}

/// The value at `i` of `column`, of one of the types touchdown writes.
fn cell(column: &ArrayRef, i: usize) -> Cell {
    if column.is_null(i) {
        return Cell::Empty;
    }
    match column.data_type() {
        DataType::Float64 => Cell::Number(column.as_primitive::<Float64Type>().value(i)),
        DataType::UInt64 => Cell::Integer(column.as_primitive::<UInt64Type>().value(i)),
        DataType::Utf8 => Cell::Text(column.as_string::<i32>().value(i).to_string()),
        DataType::Boolean => Cell::Bool(column.as_boolean().value(i)),
        DataType::Dictionary(..) => {
            let d = column.as_dictionary::<Int8Type>();
            Cell::Text(d.values().as_string::<i32>().value(d.keys().value(i) as usize).to_string())
        }
        DataType::List(_) => {
            let list = column.as_list::<i32>().value(i);
            let values: Vec<String> =
                list.as_primitive::<Float32Type>().values().iter().map(|v| format!("{v:?}")).collect();
            Cell::Text(format!("[{}]", values.join(", ")))
        }
        other => Cell::Text(format!("({other})")),
    }
}

/// A finished output: its manifest and its Parquet files.
pub struct Output {
    /// `manifest.json`.
    pub manifest: Manifest,
    /// The Parquet files, in result order.
    pub tables: Vec<Table>,
}

/// The finished output `dir`, after `verify` passes (exit 2 naming `dir` and the failed checks
/// otherwise).
pub fn read_output(dir: &Path) -> Result<Output, Error> {
    let refuse = |problem: String| {
        Error::Input(format!("{}: not a finished, verified touchdown output: {problem}", dir.display()))
    };
    let v = verify(dir).map_err(|e| Error::Input(e.to_string()))?;
    if !v.passed() {
        return Err(refuse(format!("{} (see touchdown verify)", v.failures().join("; "))));
    }
    let manifest = Manifest::read(dir).map_err(refuse)?;
    let mut tables = Vec::new();
    for name in RESULT_FILES.iter().filter(|n| n.ends_with(".parquet")) {
        let Some(want) = manifest.files.get(*name) else { continue };
        let path = dir.join(name);
        let data = Bytes::from(std::fs::read(&path).map_err(|source| OutputError::Io { path: path.clone(), source })?);
        if sha256_hex(&data) != want.sha256 {
            return Err(refuse(format!("{name} changed after it was verified")));
        }
        let builder = ParquetRecordBatchReaderBuilder::try_new(data.clone()).map_err(|e| encode(&path, &e))?;
        let kv = builder.metadata().file_metadata().key_value_metadata().cloned().unwrap_or_default();
        let metadata = kv
            .into_iter()
            .filter(|k| k.key != parquet::arrow::ARROW_SCHEMA_META_KEY)
            .map(|k| (k.key, k.value.unwrap_or_default()))
            .collect();
        tables.push(Table { file: name.to_string(), schema: builder.schema().clone(), metadata, data });
    }
    Ok(Output { manifest, tables })
}

impl Output {
    /// The provenance rows of an export: (file, key, value) for the manifest's fields (their
    /// JSON text where not a string), then each file's metadata.
    pub fn provenance(&self) -> Vec<[String; 3]> {
        let mut rows: Vec<[String; 3]> = Vec::new();
        if let Ok(serde_json::Value::Object(m)) = serde_json::to_value(&self.manifest) {
            for (k, v) in m {
                let v = match v {
                    serde_json::Value::String(s) => s,
                    other => other.to_string(),
                };
                rows.push(["manifest.json".into(), k, v]);
            }
        }
        for t in &self.tables {
            rows.extend(t.metadata.iter().map(|(k, v)| [t.file.clone(), k.clone(), v.clone()]));
        }
        rows
    }
}
