//! `design.json`: an airplane campaign's check of the airplane file's `[[design]]` limit loads
//! against its worst cases (computed by `run::airplane_cases::compute_design`, drawn by the
//! report), docs/reference.md, Airplane campaign outputs.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::OutputError;
use super::atomic::{AtomicFile, write_json};

/// The name of `design.json`.
pub const DESIGN_FILE: &str = "design.json";

/// One check of `design.json`: a gear's limit load against the campaign's cases.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DesignCheck {
    /// The gear's name.
    pub gear: String,
    /// `vertical`, `drag` or `side`.
    pub load: String,
    /// The column of `cases.parquet` checked (the side load's magnitude is checked).
    pub column: String,
    /// The limit load, N.
    pub limit_n: f64,
    /// The largest load over the cases with values, N (`null` when no case has one).
    pub worst_n: Option<f64>,
    /// The case of the largest load.
    pub worst_case_id: Option<u64>,
    /// Margin of safety of the worst case, limit / worst - 1 (`null` for a zero worst load).
    pub margin: Option<f64>,
    /// Cases whose load exceeds the limit.
    pub exceedances: u64,
    /// Exceedances over the cases with values (weighted by the importance-sampling weights
    /// when the campaign has them).
    pub exceedance_probability: f64,
    /// No case exceeds the limit.
    pub pass: bool,
}

/// `design.json`: every `[[design]]` limit load of the airplane file against the campaign.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Design {
    /// The airplane file.
    pub airplane: String,
    /// The preset the campaign set its base landing with, if any.
    pub condition: Option<String>,
    /// Its paragraph.
    pub rule: Option<String>,
    /// Cases in the file.
    pub cases: u64,
    /// Cases whose status has values (those checked).
    pub cases_with_values: u64,
    /// One row per gear and load given.
    pub checks: Vec<DesignCheck>,
    /// `pass` when every check passes, else `fail`.
    pub result: String,
}

impl Design {
    /// Writes `design.json` into `dir` under its temporary name.
    pub fn write(&self, dir: &Path) -> Result<AtomicFile, OutputError> {
        write_json(self, &dir.join(DESIGN_FILE))
    }
}
