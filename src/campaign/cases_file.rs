//! `cases_file`: a table of exactly the cases to run, CSV (with a header row) or Parquet.
//!
//! One row per case, one column per input key (the header names it as `[inputs]` would). An
//! optional `case_id` column must count 0, 1, 2, ... Cells follow the gear-file unit rules: a
//! bare quantity name takes a value with a unit (`"34.0e3 lb"`; a Utf8 column in Parquet), an
//! SI-suffixed key or a plain-number key takes a number. The table is read whole, once.

use std::fs::File;
use std::path::Path;

use arrow_array::cast::AsArray;
use arrow_array::types::{Float32Type, Float64Type, Int32Type, Int64Type};
use arrow_array::{Array, ArrayRef};
use arrow_schema::DataType;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

use super::error::CampaignError;
use crate::gear::{Dimension, parse_quantity};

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
        let table = match ext.as_deref() {
            Some("csv") => read_csv(path).map_err(bad)?,
            Some("parquet") => read_parquet(path).map_err(bad)?,
            _ => return Err(bad("unknown format: give a .csv or .parquet file".into())),
        };
        if table.rows == 0 {
            return Err(bad("has no rows: give one row per case".into()));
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
                    _ => Err(bad(row, format!("expected a plain finite number, got \"{t}\""))),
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

fn read_csv(path: &Path) -> Result<CasesTable, String> {
    let mut reader = csv::ReaderBuilder::new().trim(csv::Trim::All).from_path(path).map_err(csv_problem)?;
    let names: Vec<String> = reader.headers().map_err(csv_problem)?.iter().map(str::to_string).collect();
    let mut columns: Vec<Vec<Cell>> = names.iter().map(|_| Vec::new()).collect();
    let mut lines = Vec::new();
    for record in reader.records() {
        let record = record.map_err(csv_problem)?;
        lines.push(record.position().map_or(0, csv::Position::line));
        for (col, cell) in record.iter().enumerate() {
            columns[col].push(Cell::Text(cell.to_string()));
        }
    }
    let rows = columns.first().map_or(0, Vec::len);
    Ok(CasesTable { names, columns, rows, places: RowPlaces { csv_lines: Some(lines) } })
}

/// A CSV reading error, with its line and what to do.
fn csv_problem(e: csv::Error) -> String {
    match e.kind() {
        csv::ErrorKind::Io(io) => {
            format!("cannot read the cases file: {io}; give its path relative to the campaign file")
        }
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

fn read_parquet(path: &Path) -> Result<CasesTable, String> {
    let file = File::open(path)
        .map_err(|e| format!("cannot read the cases file: {e}; give its path relative to the campaign file"))?;
    let builder = ParquetRecordBatchReaderBuilder::try_new(file).map_err(|e| e.to_string())?;
    let names: Vec<String> = builder.schema().fields().iter().map(|f| f.name().clone()).collect();
    let mut columns: Vec<Vec<Cell>> = names.iter().map(|_| Vec::new()).collect();
    for batch in builder.build().map_err(|e| e.to_string())? {
        let batch = batch.map_err(|e| e.to_string())?;
        for (col, array) in batch.columns().iter().enumerate() {
            push_cells(&mut columns[col], array)
                .map_err(|t| format!("column \"{}\": unsupported type {t}", names[col]))?;
        }
    }
    let rows = columns.first().map_or(0, Vec::len);
    Ok(CasesTable { names, columns, rows, places: RowPlaces { csv_lines: None } })
}

/// Appends the cells of one Parquet column chunk; a null is an error later (as NaN).
fn push_cells(out: &mut Vec<Cell>, a: &ArrayRef) -> Result<(), DataType> {
    let num = |v: Option<f64>| Cell::Number(v.unwrap_or(f64::NAN));
    match a.data_type() {
        DataType::Float64 => out.extend(a.as_primitive::<Float64Type>().iter().map(num)),
        DataType::Float32 => out.extend(a.as_primitive::<Float32Type>().iter().map(|v| num(v.map(f64::from)))),
        DataType::Int64 => out.extend(a.as_primitive::<Int64Type>().iter().map(|v| num(v.map(|x| x as f64)))),
        DataType::Int32 => out.extend(a.as_primitive::<Int32Type>().iter().map(|v| num(v.map(f64::from)))),
        DataType::UInt64 => {
            out.extend(a.as_primitive::<arrow_array::types::UInt64Type>().iter().map(|v| num(v.map(|x| x as f64))))
        }
        DataType::Utf8 => out.extend(a.as_string::<i32>().iter().map(|v| Cell::Text(v.unwrap_or("").to_string()))),
        DataType::LargeUtf8 => out.extend(a.as_string::<i64>().iter().map(|v| Cell::Text(v.unwrap_or("").to_string()))),
        t => return Err(t.clone()),
    }
    Ok(())
}
