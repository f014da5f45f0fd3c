//! `compliance.json`: the regulatory checks of a campaign, written beside its results by the
//! compliance step and rendered by the report as a table.
//!
//! Format: `{"regulation": "14 CFR 25.473(a)(2), (b)", "tag": "[V]", "kind": "limit",
//! "checks": [{"quantity": "inertia_load_factor", "unit": "1", "worst": 2.31, "case_id": 17,
//! "allowed": 2.5, "margin": 0.076, "result": "pass"}], "notes": ["..."]}`. Fields the report
//! does not show are accepted, so the format can grow.

use std::path::Path;

use serde::Deserialize;

use super::error::ReportError;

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

/// One checked quantity.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct Check {
    /// The quantity's name.
    pub quantity: String,
    /// Its unit ("1" for a ratio).
    pub unit: String,
    /// The worst value over the campaign (null when no case has one).
    pub worst: Option<f64>,
    /// The case that gave it.
    pub case_id: Option<u64>,
    /// The allowed value.
    pub allowed: Option<f64>,
    /// The margin (allowed / worst - 1, or as the check defines it).
    pub margin: Option<f64>,
    /// The verdict.
    pub result: Verdict,
}

/// The verdict of one check.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    /// Within the allowed value.
    Pass,
    /// Beyond it.
    Fail,
    /// Reported without an allowed value.
    Report,
}

impl Verdict {
    /// The word shown in the table.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Pass => "pass",
            Verdict::Fail => "fail",
            Verdict::Report => "report",
        }
    }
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
