//! Measured drop tests: CSV time histories with the unit of each column in its header.
//!
//! A header is `name [unit]` (`time [s]`, `ground_force [lbf]`, `stroke [in]`,
//! `upper_accel [gn]`) or a column name of `touchdown case --history` (`t_s`, `ground_force_n`,
//! `upper_accel_g`), whose unit its suffix gives: a history that `case` writes is a drop test
//! that `fit` reads back. The channels are the history's columns (`output::history::COLUMNS`),
//! named without their unit suffix; the time is `time` or `t`. Units are read by the gear files'
//! parser (`gear::unit_in_si`) and converted once, here, to the history's units (SI, and gn for
//! the accelerations). Time is measured from the first tire contact and must not decrease. A
//! time given on two rows is a jump (an event of the model's history, such as the friction's
//! reversal at the largest stroke): both rows are left out of the fit, since a candidate's jump
//! falls a little earlier or later and a value at the jump itself would compare a cliff's edge.
//!
//! Nothing here simulates: `fit::problem` compares these values with the model's.

use std::path::{Path, PathBuf};

use super::error::FitError;
use crate::gear::unit_in_si;
use crate::input::InputKind;
use crate::output::history::COLUMNS;

/// One measured channel of a drop test, in the unit of its history column.
#[derive(Clone, Debug)]
pub struct Channel {
    /// The channel's name: the history column without its unit suffix (`ground_force`).
    pub name: String,
    /// The header as written in the CSV.
    pub header: String,
    /// Its column in `output::history::COLUMNS`.
    pub column: usize,
    /// The unit of the CSV (`lbf`), which the outputs report the channel in.
    pub unit: String,
    /// One value of the CSV's unit in the history column's unit.
    pub factor: f64,
    /// The measured values, in the history column's unit, one per time.
    pub values: Vec<f64>,
}

impl Channel {
    /// The history column's own unit (`N`, `m`, `gn`).
    pub fn column_unit(&self) -> &'static str {
        COLUMNS[self.column].1
    }

    /// Peak-to-peak range of the measured values, in the history column's unit.
    pub fn range(&self) -> f64 {
        let (lo, hi) = self.values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        hi - lo
    }
}

/// A drop test as read: its times and its channels.
#[derive(Clone, Debug)]
pub struct DropTestData {
    /// The CSV file.
    pub path: PathBuf,
    /// Times from the first tire contact, s, strictly increasing (the rows at jumps are left out).
    pub t_s: Vec<f64>,
    /// Rows left out because their time is given twice (a jump).
    pub rows_at_jumps: usize,
    /// Every channel of the file, in its order.
    pub channels: Vec<Channel>,
}

/// The channel name of history column `name` with unit `unit`: the name without its unit
/// suffix (`ground_force_n` is `ground_force`); a plain number's column keeps its name.
pub fn channel_name(name: &str, unit: &str) -> &'static str {
    let column = COLUMNS.iter().find(|c| c.0 == name).map_or("", |c| c.0);
    if unit == "1" { column } else { column.rsplit_once('_').map_or(column, |(base, _)| base) }
}

/// Every channel name a drop test may have, in history order.
pub fn channel_names() -> Vec<&'static str> {
    COLUMNS[1..].iter().map(|(n, u, _)| channel_name(n, u)).collect()
}

/// The column of `COLUMNS` of channel `name` (`t` and `time` are the time, column 0).
fn column_of(name: &str) -> Option<usize> {
    if name == "time" {
        return Some(0);
    }
    COLUMNS.iter().position(|(n, u, _)| channel_name(n, u) == name)
}

/// The dimension phrase of a unit ("a force"), or the parser's complaint.
fn dimension_of(unit: &str) -> Result<(f64, String), String> {
    unit_in_si(unit).map_err(|e| e.to_string())
}

/// A header's column, unit and its factor to the column's unit.
fn read_header(header: &str) -> Result<(usize, String, f64), String> {
    let h = header.trim();
    let known = || {
        format!(
            "the channels are time, {} (each as `name [unit]`, e.g. `ground_force [lbf]`)",
            channel_names().join(", ")
        )
    };
    if let Some(column) = COLUMNS.iter().position(|(n, _, _)| *n == h) {
        return Ok((column, COLUMNS[column].1.to_string(), 1.0));
    }
    let Some((name, rest)) = h.split_once('[') else {
        return Err(match column_of(h) {
            Some(c) => format!(
                "no unit: write it in brackets after the name, as `{h} [{}]`",
                if c == 0 { "s" } else { COLUMNS[c].1 }
            ),
            None => format!("unknown channel with no unit; {}", known()),
        });
    };
    let Some(unit) = rest.trim().strip_suffix(']') else {
        return Err(format!("the unit is not closed: write `{} [UNIT]`", name.trim()));
    };
    let (name, unit) = (name.trim(), unit.trim());
    let column = column_of(name).ok_or_else(|| format!("unknown channel {name:?}; {}", known()))?;
    if unit.is_empty() {
        return Err(format!("no unit between the brackets: write `{name} [{}]`", COLUMNS[column].1));
    }
    let (factor, dims) = dimension_of(unit)?;
    let (column_factor, column_dims) = dimension_of(COLUMNS[column].1).expect("every history unit parses");
    if dims != column_dims {
        let hint = if unit == "g" { " (g is the gram; standard gravity is gn)" } else { "" };
        return Err(format!("{unit} is {dims}, but {name} is {column_dims}{hint}"));
    }
    Ok((column, unit.to_string(), factor / column_factor))
}

/// Reads the drop test at `path`.
pub fn read_drop_test(path: &Path) -> Result<DropTestData, FitError> {
    let io = |source| FitError::Io { path: path.to_path_buf(), what: "drop test", source };
    let bytes = crate::input::read(path, InputKind::DropTest).map_err(io)?;
    let table = |problem: String| FitError::Table { path: path.to_path_buf(), problem };
    let mut reader = csv::ReaderBuilder::new().has_headers(false).flexible(true).from_reader(&bytes[..]);
    let mut records = reader.records();
    let header = match records.next() {
        Some(Ok(r)) => r,
        Some(Err(e)) => return Err(table(e.to_string())),
        None => return Err(table("empty: a drop test needs a header and rows of values".into())),
    };
    let headers: Vec<String> = header.iter().map(|s| s.trim().to_string()).collect();
    let header_row = header.position().map_or(1, |p| p.line() as usize);
    let mut columns = Vec::new();
    for h in &headers {
        let data = |problem| FitError::Data { path: path.to_path_buf(), row: header_row, column: h.clone(), problem };
        let (column, unit, factor) = read_header(h).map_err(data)?;
        if let Some(j) = columns.iter().position(|(c, _, _)| *c == column) {
            return Err(data(format!("the same channel as column \"{}\": give each channel once", headers[j])));
        }
        columns.push((column, unit, factor));
    }
    let Some(time) = columns.iter().position(|(c, _, _)| *c == 0) else {
        return Err(table("no time column: add `time [s]` (from the first tire contact)".into()));
    };
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); columns.len()];
    for record in records {
        let record = record.map_err(|e| table(e.to_string()))?;
        let row = record.position().map_or(0, |p| p.line() as usize);
        if record.len() != headers.len() {
            // The first column without a value, or the first value without a column.
            let (column, what) = match headers.get(record.len()) {
                Some(h) => (h.clone(), "no value"),
                None => (format!("{} (past the header's last)", headers.len() + 1), "a value without a column"),
            };
            return Err(FitError::Data {
                path: path.to_path_buf(),
                row,
                column,
                problem: format!(
                    "{what}: the row has {} fields and the header {}; give every row a value in each column",
                    record.len(),
                    headers.len()
                ),
            });
        }
        for (j, cell) in record.iter().enumerate() {
            let data = |problem| FitError::Data { path: path.to_path_buf(), row, column: headers[j].clone(), problem };
            let cell = cell.trim();
            if cell.is_empty() {
                return Err(data("empty: every row needs a value in each column".into()));
            }
            let v: f64 = cell.parse().map_err(|_| data(format!("{cell:?} is not a number")))?;
            if !v.is_finite() {
                return Err(data(format!("{cell} is not a finite number")));
            }
            values[j].push(v * columns[j].2);
        }
        if let [.., before, now] = values[time][..] {
            if now < before {
                return Err(FitError::Data {
                    path: path.to_path_buf(),
                    row,
                    column: headers[time].clone(),
                    problem: format!("time goes back ({now} s after {before} s): give the rows in time order"),
                });
            }
        }
    }
    if values[time].len() < 2 {
        return Err(table("fewer than two rows of values: a drop test is a time history".into()));
    }
    // The rows at jumps: a time equal to the row's before or after.
    let t = &values[time];
    let keep: Vec<bool> =
        (0..t.len()).map(|i| (i == 0 || t[i - 1] != t[i]) && t.get(i + 1).is_none_or(|n| *n != t[i])).collect();
    let rows_at_jumps = keep.iter().filter(|k| !**k).count();
    for v in &mut values {
        let mut k = keep.iter();
        v.retain(|_| *k.next().expect("a flag per row"));
    }
    if values[time].len() < 2 {
        return Err(table("fewer than two rows of values outside jumps: a drop test is a time history".into()));
    }
    let t_s = std::mem::take(&mut values[time]);
    let channels = columns
        .into_iter()
        .zip(headers)
        .zip(values)
        .filter(|(((c, _, _), _), _)| *c != 0)
        .map(|(((column, unit, factor), header), values)| Channel {
            name: channel_name(COLUMNS[column].0, COLUMNS[column].1).to_string(),
            header,
            column,
            unit,
            factor,
            values,
        })
        .collect();
    Ok(DropTestData { path: path.to_path_buf(), t_s, rows_at_jumps, channels })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn headers_with_units_and_history_names() {
        let (c, u, f) = read_header("ground_force [lbf]").unwrap();
        assert_eq!((COLUMNS[c].0, u.as_str()), ("ground_force_n", "lbf"));
        assert!((f - crate::units::LBF).abs() < 1e-12);
        let (c, _, f) = read_header("upper_accel_g").unwrap();
        assert_eq!((COLUMNS[c].0, f), ("upper_accel_g", 1.0));
        let (c, _, f) = read_header("time [ms]").unwrap();
        assert_eq!((c, f), (0, 1e-3));
        let (c, _, _) = read_header("t_s").unwrap();
        assert_eq!(c, 0);
        assert!(read_header("stroke").unwrap_err().contains("no unit"));
        assert!(read_header("upper_accel [g]").unwrap_err().contains("gn"));
        assert!(read_header("stroke [lbf]").unwrap_err().contains("a length"));
        assert!(read_header("strok [in]").unwrap_err().contains("unknown channel"));
        assert_eq!(channel_name("locked", "1"), "locked");
    }
}
