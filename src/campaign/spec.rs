//! The campaign file as written (serde mirror of docs/reference.md, Campaign files), before any check.
//!
//! `plan` turns it into a checked `Campaign`; this module only knows the keys.

use std::collections::BTreeMap;

use serde::Deserialize;

/// Top-level keys of a campaign file, for the unknown-key check and its hint.
pub const KEYS: [&str; 13] = [
    "name",
    "description",
    "gear",
    "cases",
    "seed",
    "sampling",
    "paired",
    "inputs",
    "cases_file",
    "regulation",
    "fatigue",
    "solver",
    "report",
];

/// A campaign file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignSpec {
    /// Short name; the default output directory is `output/<name>/`.
    pub name: String,
    /// What the campaign is for.
    pub description: Option<String>,
    /// The gear file, relative to the campaign file.
    pub gear: String,
    /// Number of cases (optional with a grid, whose size is then the default, or a cases file).
    pub cases: Option<u64>,
    /// Master seed of the case streams (optional with a cases file).
    pub seed: Option<u64>,
    /// `monte_carlo` (default) or `latin_hypercube`.
    pub sampling: Option<String>,
    /// Whether every point of the grid takes the same draws of the other inputs.
    pub paired: Option<bool>,
    /// Input key -> distribution table, in sorted key order.
    pub inputs: Option<BTreeMap<String, toml::Value>>,
    /// A CSV or Parquet table of cases, instead of `inputs`, relative to the campaign file.
    pub cases_file: Option<String>,
    /// The `[regulation]` table, read by `regulation::read_regulation`.
    pub regulation: Option<toml::Value>,
    /// The `[fatigue]` table, read by `fatigue::read_fatigue`.
    pub fatigue: Option<toml::Value>,
    /// The `[solver]` table, read by `solver::read_solver`.
    pub solver: Option<toml::Value>,
    /// The `[report]` table: what the report compares.
    pub report: Option<ReportSpec>,
}

/// The `[report]` table of a campaign.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReportSpec {
    /// An input of few values (a grid or choices: a design variant such as a valve on and off)
    /// whose values the report draws the exceedance curves of, side by side.
    pub compare_by: Option<String>,
}
