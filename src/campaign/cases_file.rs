//! `cases_file`: a table of exactly the cases to run, CSV (with a header row) or Parquet.
//!
//! One row per case, one column per input key (the header names it as `[inputs]` would). An
//! optional `case_id` column must count 0, 1, 2, ... Cells follow the gear-file unit rules: a
//! bare quantity name takes a value with a unit (`"34.0e3 lb"`; a Utf8 column in Parquet), an
//! SI-suffixed key or a plain-number key takes a number. The table is read whole, once, through
//! `input::read` (a regular file of at most 256 MiB), and holds at most [`MAX_CELLS`] cells, so
//! that no cases file can exhaust the memory.

use std::path::Path;

use arrow_array::cast::AsArray;
use arrow_array::types::{Float32Type, Float64Type, Int32Type, Int64Type};
use arrow_array::{Array, ArrayRef};
use arrow_schema::DataType;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

use super::error::CampaignError;
use super::plan::sha256_hex;
use crate::gear::{Dimension, parse_quantity};
use crate::input::{self, InputKind};

/// The most cells (rows x columns) a cases file may hold: a million cases of 16 inputs. A cell
/// is held as read until its column is checked, a few tens of bytes each.
pub const MAX_CELLS: u64 = 1 << 24;

/// A cell as read: a number, or text (a value with a unit).
enum Cell {
    Number(f64),
    Text(String),
}

/// The columns of a cases file: header names, then columns of cells, as read.
pub struct CasesTable {
    /// Column names, in file order.
    pub names: Vec<String>,
    columns: Vec<Vec<Cell>>,
    /// Number of rows.
    pub rows: usize,
    /// Where each row is in the file, for messages.
    pub places: RowPlaces,
    /// SHA-256 of the bytes read, lower-case hex.
    pub sha256: String,
}

/// Where the rows of a cases file are, for messages: "row 1 (line 3)" in a CSV file, whose
/// header and quoted line breaks shift the lines, or "row 1" in a Parquet file.
#[derive(Clone, Debug)]
pub struct RowPlaces {
    /// The line (from 1) on which each CSV row starts; `None` for Parquet.
    csv_lines: Option<Vec<u64>>,
}

impl RowPlaces {
    /// Row `row` (from 0, the `case_id`) for a message.
    pub fn describe(&self, row: usize) -> String {
        match self.csv_lines.as_ref().and_then(|l| l.get(row)) {
            Some(line) => format!("row {row} (line {line})"),
            None => format!("row {row}"),
        }
    }
}

/// How one column's cells are read.
pub struct ColumnRule {
    /// Values carry units (a bare quantity name).
    pub takes_units: bool,
    /// What the key measures.
    pub dimension: Dimension,
}

impl CasesTable {
    /// Reads `path` by its extension (`.csv` or `.parquet`).
    pub fn read(path: &Path) -> Result<CasesTable, CampaignError> {
        let bad = |problem: String| CampaignError::CasesFile { path: path.to_path_buf(), problem };
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        let parse = match ext.as_deref() {
            Some("csv") => read_csv,
            Some("parquet") => read_parquet,
            _ => return Err(bad("unknown format: give a .csv or .parquet file".into())),
        };
        let bytes = input::read(path, InputKind::CasesFile).map_err(|e| {
            let fix = if e.kind() == std::io::ErrorKind::NotFound {
                "; give its path relative to the campaign file"
            } else {
                ""
            };
            bad(format!("cannot read the cases file: {e}{fix}"))
        })?;
        let sha256 = sha256_hex(&bytes);
        let (names, columns, places) = parse(bytes).map_err(bad)?;
        let rows = columns.first().map_or(0, Vec::len);
        let table = CasesTable { names, columns, rows, places, sha256 };
        if table.names.is_empty() {
            return Err(bad(
                "has no columns: give a header of input keys, such as sink_rate_mps, and a row per case".into()
            ));
        }
        if table.rows == 0 {
            return Err(bad("has no rows: give one row per case".into()));
        }
        for (j, name) in table.names.iter().enumerate() {
            if let Some(i) = table.names[..j].iter().position(|n| n == name) {
                let (i, j) = (i + 1, j + 1);
                return Err(bad(format!("columns {i} and {j} of the header are both \"{name}\": keep one of them")));
            }
        }
        Ok(table)
    }

    /// Column `name`'s values in its key's unit (SI for a bare quantity name).
    pub fn column(&self, path: &Path, index: usize, rule: &ColumnRule) -> Result<Vec<f64>, CampaignError> {
        let name = &self.names[index];
        let bad = |row: usize, problem: String| CampaignError::CasesFile {
            path: path.to_path_buf(),
            problem: format!("{}, column \"{name}\": {problem}", self.places.describe(row)),
        };
        let d = rule.dimension;
        self.columns[index]
            .iter()
            .enumerate()
            .map(|(row, cell)| match (rule.takes_units, cell) {
                (false, Cell::Number(x)) if x.is_finite() => Ok(*x),
                (false, Cell::Text(t)) => match t.trim().parse::<f64>() {
                    Ok(x) if x.is_finite() => Ok(x),
                    _ => Err(bad(row, format!("expected a plain finite number, got \"{}\"", t.escape_debug()))),
                },
                (true, Cell::Text(t)) => {
                    parse_quantity(t, d).map_err(|e| bad(row, e.describe(Some(&format!("{name}{}", d.si_suffix())))))
                }
                (true, Cell::Number(x)) => Err(bad(
                    row,
                    format!(
                        "{name} is {} and takes a value with a unit such as \"{}\", got the number {x}; write the \
                         unit, or name the column \"{name}{}\" for numbers in {}",
                        d.noun(),
                        d.example(),
                        d.si_suffix(),
                        d.si_unit()
                    ),
                )),
                (false, Cell::Number(x)) => Err(bad(row, format!("must be a finite number, got {x}"))),
            })
            .collect()
    }

    /// Checks the optional `case_id` column: 0, 1, 2, ... in order.
    pub fn check_case_ids(&self, path: &Path, index: usize) -> Result<(), CampaignError> {
        let rule = ColumnRule { takes_units: false, dimension: Dimension::Dimensionless };
        let ids = self.column(path, index, &rule)?;
        match ids.iter().enumerate().find(|(i, id)| **id != *i as f64) {
            None => Ok(()),
            Some((i, id)) => Err(CampaignError::CasesFile {
                path: path.to_path_buf(),
                problem: format!(
                    "{}, column \"case_id\": is {id}, expected {i}: case ids count rows from 0 (or drop the column)",
                    self.places.describe(i)
                ),
            }),
        }
    }
}

/// The error of a table with more than [`MAX_CELLS`] cells.
fn too_many_cells(rows: u64, columns: usize) -> String {
    format!(
        "has more than {MAX_CELLS} cells ({rows} rows or more of {columns} columns): split it into several \
         campaigns, or sample the inputs with [inputs]"
    )
}

/// A cases file as read: header names, columns of cells, where the rows are.
type Parsed = (Vec<String>, Vec<Vec<Cell>>, RowPlaces);

fn read_csv(bytes: Vec<u8>) -> Result<Parsed, String> {
    let mut reader = csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(bytes.as_slice());
    let names: Vec<String> = reader.headers().map_err(csv_problem)?.iter().map(str::to_string).collect();
    if let [only] = names.as_slice() {
        if let Some(sep) = [';', '\t'].into_iter().find(|&c| only.contains(c)) {
            return Err(format!(
                "line 1: the header is one column, {:?}, with {sep:?} between keys: separate the cells with commas",
                only
            ));
        }
    }
    let mut columns: Vec<Vec<Cell>> = names.iter().map(|_| Vec::new()).collect();
    let mut lines = Vec::new();
    let width = names.len().max(1) as u64;
    for record in reader.records() {
        let record = record.map_err(csv_problem)?;
        if (lines.len() as u64 + 1) * width > MAX_CELLS {
            return Err(too_many_cells(lines.len() as u64 + 1, names.len()));
        }
        lines.push(record.position().map_or(0, csv::Position::line));
        for (col, cell) in record.iter().enumerate() {
            columns[col].push(Cell::Text(cell.to_string()));
        }
    }
    Ok((names, columns, RowPlaces { csv_lines: Some(lines) }))
}

/// A CSV reading error, with its line and what to do.
fn csv_problem(e: csv::Error) -> String {
    match e.kind() {
        csv::ErrorKind::UnequalLengths { pos, expected_len, len } => format!(
            "line {}: has {len} cells but the header has {expected_len} columns: give one cell per column",
            pos.as_ref().map_or(0, csv::Position::line)
        ),
        csv::ErrorKind::Utf8 { pos, .. } => format!(
            "line {}: is not UTF-8 text: save the cases file as UTF-8",
            pos.as_ref().map_or(0, csv::Position::line)
        ),
        _ => e.to_string(),
    }
}

fn read_parquet(bytes: Vec<u8>) -> Result<Parsed, String> {
    let builder = ParquetRecordBatchReaderBuilder::try_new(bytes::Bytes::from(bytes))
        .map_err(|e| format!("is not a readable Parquet file: {e}"))?;
    let names: Vec<String> = builder.schema().fields().iter().map(|f| f.name().clone()).collect();
    // Compressed pages may decode to far more than the file: bound what the footer declares
    // before decoding, and what is decoded as it comes (the footer may lie).
    let meta = builder.metadata();
    let width = names.len().max(1) as u64;
    let rows = u64::try_from(meta.file_metadata().num_rows()).unwrap_or(u64::MAX);
    if rows.saturating_mul(width) > MAX_CELLS {
        return Err(too_many_cells(rows, names.len()));
    }
    let limit = InputKind::CasesFile.max_bytes();
    let too_large = || format!("decodes to more than {} MiB: split it into several campaigns", limit >> 20);
    let declared: i64 = meta.row_groups().iter().map(|g| g.total_byte_size().max(0)).fold(0, i64::saturating_add);
    if declared as u64 > limit {
        return Err(too_large());
    }
    let mut columns: Vec<Vec<Cell>> = names.iter().map(|_| Vec::new()).collect();
    let (mut read_rows, mut text_bytes) = (0u64, 0u64);
    for batch in builder.build().map_err(|e| e.to_string())? {
        let batch = batch.map_err(|e| e.to_string())?;
        read_rows += batch.num_rows() as u64;
        if read_rows * width > MAX_CELLS {
            return Err(too_many_cells(read_rows, names.len()));
        }
        for (col, array) in batch.columns().iter().enumerate() {
            text_bytes += push_cells(&mut columns[col], array).map_err(|t| {
                format!(
                    "column \"{}\": unsupported type {t}: give Float64, Float32, Int64, Int32 or UInt64 numbers, \
                         or Utf8 text (a value with a unit)",
                    names[col]
                )
            })?;
        }
        if text_bytes > limit {
            return Err(too_large());
        }
    }
    Ok((names, columns, RowPlaces { csv_lines: None }))
}

/// Appends the cells of one Parquet column chunk, and says how many bytes of text they hold; a
/// null is an error later (as NaN).
fn push_cells(out: &mut Vec<Cell>, a: &ArrayRef) -> Result<u64, DataType> {
    let num = |v: Option<f64>| Cell::Number(v.unwrap_or(f64::NAN));
    let mut text_bytes = 0u64;
    let mut text = |v: Option<&str>| {
        let t = v.unwrap_or("");
        text_bytes += t.len() as u64;
        Cell::Text(t.to_string())
    };
    match a.data_type() {
        DataType::Float64 => out.extend(a.as_primitive::<Float64Type>().iter().map(num)),
        DataType::Float32 => out.extend(a.as_primitive::<Float32Type>().iter().map(|v| num(v.map(f64::from)))),
        DataType::Int64 => out.extend(a.as_primitive::<Int64Type>().iter().map(|v| num(v.map(|x| x as f64)))),
        DataType::Int32 => out.extend(a.as_primitive::<Int32Type>().iter().map(|v| num(v.map(f64::from)))),
        DataType::UInt64 => {
            out.extend(a.as_primitive::<arrow_array::types::UInt64Type>().iter().map(|v| num(v.map(|x| x as f64))))
        }
        DataType::Utf8 => out.extend(a.as_string::<i32>().iter().map(&mut text)),
        DataType::LargeUtf8 => out.extend(a.as_string::<i64>().iter().map(&mut text)),
        t => return Err(t.clone()),
    }
    Ok(text_bytes)
}
