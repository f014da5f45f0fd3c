//! `compliance.json`: the regulatory checks of a campaign, written beside its results by
//! `regulation::compliance` and rendered by the report as a table. The report reads the rows as the
//! writer's `Check`, and of the rest only what it shows.
//!
//! Format: `{"regulation": "14 CFR 25.473(a)(2), (b)", "tag": "[V]", "kind": "limit",
//! "checks": [{"quantity": "inertia_load_factor", "unit": "1", "worst": 2.31, "case_id": 17,
//! "allowed": 2.5, "margin": 0.076, "result": "pass"}], "notes": ["..."]}`. Fields the report
//! does not show are accepted, so the format can grow.

use std::path::Path;

use serde::Deserialize;

use super::error::ReportError;
pub use crate::regulation::compliance::{Check, Verdict};

/// The contents of `compliance.json`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct Compliance {
    /// The regulation checked, e.g. `14 CFR 25.473(a)(2), (b)`.
    pub regulation: String,
    /// The confidence tag of the requirement's reading, e.g. `[V]`.
    #[serde(default)]
    pub tag: String,
    /// `limit` or `reserve_energy`.
    pub kind: String,
    /// One row per checked quantity.
    pub checks: Vec<Check>,
    /// Remarks shown under the table.
    #[serde(default)]
    pub notes: Vec<String>,
}

impl Compliance {
    /// Reads `compliance.json` at `path`.
    pub fn read(path: &Path) -> Result<Compliance, ReportError> {
        let text = std::fs::read_to_string(path).map_err(|e| ReportError::input(path, format!("cannot read: {e}")))?;
        serde_json::from_str(&text).map_err(|e| {
            ReportError::input(
                path,
                format!("not a compliance file: {e} (expected regulation, kind, checks: [{{quantity, unit, worst, result}}])"),
            )
        })
    }
}
