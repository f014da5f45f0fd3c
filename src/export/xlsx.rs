//! xlsx export: one workbook, a sheet per Parquet file (named after it: `cases`,
//! `statistics`, ...) with a row of column names, a row of units, then the rows; and a
//! `provenance` sheet (`file`, `key`, `value`). Numbers are number cells, nulls empty cells.

use std::io::Write;
use std::path::Path;

use rust_xlsxwriter::{Format, Workbook, Worksheet, XlsxError};

use super::source::{Cell, Output, row};
use crate::error::Error;
use crate::output::OutputError;
use crate::output::atomic::AtomicFile;
use crate::output::cases::encode;

/// Rows of an xlsx sheet.
pub const MAX_ROWS: u64 = 1_048_576;
/// Characters of an xlsx cell.
const MAX_CELL: usize = 32_767;

/// Writes `output` as the workbook `out`, under a temporary name until it is complete. A file
/// with more rows than a sheet holds is refused (exit 2) before anything is written.
pub fn write(output: &Output, out: &Path) -> Result<(), Error> {
    for t in &output.tables {
        let rows = t.rows()? + 2;
        if rows > MAX_ROWS {
            return Err(Error::Input(format!(
                "{}: {} rows with its names and units, more than the {MAX_ROWS} of an xlsx sheet: export it with --format csv",
                t.file, rows
            )));
        }
    }
    let fail = |e: XlsxError| encode(out, &e);
    let mut book = Workbook::new();
    let bold = Format::new().set_bold();
    for t in &output.tables {
        let sheet = book.add_worksheet();
        sheet.set_name(t.file.trim_end_matches(".parquet")).map_err(fail)?;
        header(sheet, &t.columns(), &bold).map_err(fail)?;
        for (c, unit) in t.units().iter().enumerate() {
            sheet.write_string(1, c as u16, *unit).map_err(fail)?;
        }
        sheet.set_freeze_panes(2, 0).map_err(fail)?;
        let mut r = 2u32;
        for batch in t.batches()? {
            let batch = batch.map_err(|e| encode(out, &e))?;
            for i in 0..batch.num_rows() {
                for (c, cell) in row(&batch, i).into_iter().enumerate() {
                    let c = c as u16;
                    match cell {
                        Cell::Empty => {}
                        Cell::Number(x) => drop(sheet.write_number(r, c, x).map_err(fail)?),
                        Cell::Integer(n) => drop(sheet.write_number(r, c, n as f64).map_err(fail)?),
                        Cell::Bool(b) => drop(sheet.write_boolean(r, c, b).map_err(fail)?),
                        Cell::Text(s) => drop(sheet.write_string(r, c, fit(&s, &t.file)).map_err(fail)?),
                    }
                }
                r += 1;
            }
        }
    }
    let sheet = book.add_worksheet();
    sheet.set_name("provenance").map_err(fail)?;
    header(sheet, &["file", "key", "value"], &bold).map_err(fail)?;
    for (r, [file, key, value]) in output.provenance().iter().enumerate() {
        let r = r as u32 + 1;
        sheet.write_string(r, 0, file).map_err(fail)?;
        sheet.write_string(r, 1, key).map_err(fail)?;
        sheet.write_string(r, 2, fit(value, file)).map_err(fail)?;
    }
    let bytes = book.save_to_buffer().map_err(fail)?;
    let mut file = AtomicFile::create(out)?;
    file.file().write_all(&bytes).map_err(|source| OutputError::Io { path: out.to_path_buf(), source })?;
    Ok(file.commit()?)
}

/// Writes the column names in bold on the first row.
fn header(sheet: &mut Worksheet, names: &[&str], bold: &Format) -> Result<(), XlsxError> {
    for (c, name) in names.iter().enumerate() {
        sheet.write_string_with_format(0, c as u16, *name, bold)?;
    }
    Ok(())
}

/// `text` cut to what a cell holds, saying so and where the whole text is (a long
/// `touchdown.campaign_toml`, say).
fn fit(text: &str, file: &str) -> String {
    if text.chars().count() <= MAX_CELL {
        return text.to_string();
    }
    let note = format!(" ... (cut to fit a cell: the whole text is in {file})");
    text.chars().take(MAX_CELL - note.chars().count()).chain(note.chars()).collect()
}
