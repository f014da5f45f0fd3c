//! `manifest.json`: what a campaign run was and how it went (contract §5).
//!
//! Written last, after every result file is complete: a directory with a manifest holds a
//! finished result. `merge` reads the manifests of the shards to check that they belong together.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::OutputError;
use super::atomic::AtomicFile;

/// The contents of `manifest.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The campaign's name.
    pub campaign: String,
    /// The campaign file as given.
    pub campaign_file: String,
    /// SHA-256 of the campaign file.
    pub campaign_sha256: String,
    /// The gear file.
    pub gear: String,
    /// SHA-256 of the gear file.
    pub gear_sha256: String,
    /// SHA-256 of the cases file, if the campaign has one.
    pub cases_file_sha256: Option<String>,
    /// touchdown's version.
    pub touchdown_version: String,
    /// Master seed.
    pub seed: u64,
    /// Cases of the whole campaign.
    pub cases: u64,
    /// `K/N`.
    pub shard: String,
    /// First and one-past-last case id in this directory.
    pub case_range: [u64; 2],
    /// `monte_carlo` or `latin_hypercube`.
    pub sampling: String,
    /// The input keys, in column order.
    pub inputs: Vec<String>,
    /// `gpu` or `cpu`.
    pub device: String,
    /// Adapter name or CPU description.
    pub adapter: String,
    /// `f32` or `f64`.
    pub precision: String,
    /// What `--device` chose and why.
    pub device_note: String,
    /// Wall time of the run (of its last attempt, when resumed): sampling, integration, Parquet
    /// and statistics, s.
    pub wall_time_s: f64,
    /// Cases computed by the run (by its last attempt, when resumed) / wall time.
    pub cases_per_second: f64,
    /// Number of cases of each status.
    pub status_counts: BTreeMap<String, u64>,
    /// Cases that had to be recomputed on the CPU path.
    pub cases_recomputed_on_cpu: u64,
    /// Why the GPU path sent cases to the CPU (a lost device, a driver error), if it did.
    #[serde(default)]
    pub device_failure: Option<String>,
    /// The first case this run computed when it resumed an interrupted run of the same command
    /// (the cases before it came from the checkpoint); `null` for a run in one go.
    #[serde(default)]
    pub resumed_from_case: Option<u64>,
    /// The shard directories this result was merged from (empty for a run).
    #[serde(default)]
    pub merged_from: Vec<String>,
}

impl Manifest {
    /// Writes `dir/manifest.json` under a temporary name (renamed on commit).
    pub fn write(&self, dir: &Path) -> Result<AtomicFile, OutputError> {
        let path = dir.join("manifest.json");
        let mut out = AtomicFile::create(&path)?;
        let text = serde_json::to_string_pretty(self).map_err(|e| super::cases::encode(&path, &e))?;
        out.file().write_all(text.as_bytes()).map_err(|source| OutputError::Io { path: path.clone(), source })?;
        Ok(out)
    }

    /// Reads `dir/manifest.json`.
    pub fn read(dir: &Path) -> Result<Manifest, String> {
        let path = dir.join("manifest.json");
        let text = std::fs::read_to_string(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        serde_json::from_str(&text).map_err(|e| format!("{}: not a touchdown manifest: {e}", path.display()))
    }
}
