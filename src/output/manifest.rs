//! `manifest.json`: what a campaign run was and how it went (docs/reference.md, Outputs).
//!
//! Written last, after every result file is complete: a directory with a manifest holds a
//! finished result. `merge` reads the manifests of the shards to check that they belong together.
//! The manifest holds the SHA-256 of every other result file and, in `manifest_sha256`, of
//! itself (its bytes with that digest's 64 characters as zeros), so that `touchdown verify`
//! finds a flipped bit in any file of a result.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::OutputError;
use super::atomic::AtomicFile;
use super::digest::sha256_hex;

/// The busy time of each stage of a run, s (`touchdown run --timings`). Sampling, integration and
/// encoding run side by side on their own threads (`run::runner`); assembling and the results
/// follow them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StageTimings {
    /// Drawing the cases' inputs and building their gears.
    pub sampling_s: f64,
    /// The engine on the batches (the CPU or GPU path, with any cases handed back).
    pub integration_s: f64,
    /// Encoding and writing the checkpoint parts.
    pub encoding_s: f64,
    /// Assembling `cases.parquet` from the parts.
    pub assembly_s: f64,
    /// The statistics, exceedance, spectrum, rainflow and compliance files.
    pub results_s: f64,
    /// Before the run: choosing the device and starting the engine (`--device auto`'s
    /// measurement, a GPU's shader compiled into its pipeline); not part of `wall_time_s`.
    #[serde(default)]
    pub start_s: f64,
}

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
    /// The commit touchdown was built from (`crate::COMMIT`); empty in a manifest written
    /// before it was recorded.
    #[serde(default)]
    pub touchdown_commit: String,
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
    /// Whether the campaign is importance-sampled: every case carries a `weight`, and every
    /// statistic of the cases must weight by it.
    #[serde(default)]
    pub weighted: bool,
    /// Kish's effective sample size of the weights, (sum w)^2 / sum w^2, over the cases of this
    /// directory; `null` for an unweighted campaign.
    #[serde(default)]
    pub effective_sample_size: Option<f64>,
    /// The solver's options every case was integrated with (`campaign::solver_record`: the
    /// campaign's `[solver]` and the defaults of the keys it does not give), by key.
    #[serde(default)]
    pub solver: BTreeMap<String, serde_json::Value>,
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
    /// Number of cases of each end reason (`time_limit`: still in motion when the time limit
    /// came; empty in the manifest of a version before this count).
    #[serde(default)]
    pub end_reason_counts: BTreeMap<String, u64>,
    /// Cases that had to be recomputed on the CPU path.
    pub cases_recomputed_on_cpu: u64,
    /// Why the GPU path sent cases to the CPU (a lost device, a driver error), if it did.
    #[serde(default)]
    pub device_failure: Option<String>,
    /// Why `cases_recomputed_on_cpu` is not 0, in words (`recompute_reason`); absent when it is.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub recomputed_on_cpu_because: Option<String>,
    /// The first case this run computed when it resumed an interrupted run of the same command
    /// (the cases before it came from the checkpoint); `null` for a run in one go.
    #[serde(default)]
    pub resumed_from_case: Option<u64>,
    /// The shard directories this result was merged from (empty for a run).
    #[serde(default)]
    pub merged_from: Vec<String>,
    /// An airplane campaign's airplane, preset and gear files (absent for a gear campaign, whose
    /// `gear` is its gear file; an airplane campaign's `gear` is its airplane file).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub airplane: Option<AirplaneRecord>,
    /// Checkpoint parts of an interrupted attempt that failed verification on resume (a
    /// changed digest, a truncated or missing file, a link) and were computed again.
    #[serde(default)]
    pub checkpoint_parts_rejected: u64,
    /// How long each stage of the run was busy, s; the stages overlap, so their sum may exceed
    /// `wall_time_s`. `null` for a merge (each shard's manifest holds its own).
    #[serde(default)]
    pub timings: Option<StageTimings>,
    /// Every other file of the result, by name: its SHA-256 and length.
    #[serde(default)]
    pub files: BTreeMap<String, FileDigest>,
    /// SHA-256 of this file with these 64 characters as zeros; set by `write`.
    #[serde(default)]
    pub manifest_sha256: String,
}

/// What an airplane campaign landed (`manifest.json`, `airplane`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AirplaneRecord {
    /// The airplane's name.
    pub name: String,
    /// The airplane file and its SHA-256 (also the manifest's `gear` and `gear_sha256`).
    pub file: String,
    /// The preset that set the base landing, if any, and its paragraph.
    pub condition: Option<String>,
    /// The design weight of the preset (`landing` or `takeoff`).
    pub weight: String,
    /// The values the preset set (name, SI value, unit, origin).
    pub settings: Vec<serde_json::Value>,
    /// Each gear's name, gear file and its SHA-256.
    pub gears: Vec<GearRecord>,
}

/// One gear of an airplane campaign's airplane.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct GearRecord {
    /// The gear's name.
    pub name: String,
    /// Its gear file.
    pub file: String,
    /// SHA-256 of the gear file.
    pub sha256: String,
}

/// The digest of one result file.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct FileDigest {
    /// SHA-256, lowercase hex.
    pub sha256: String,
    /// Length in bytes.
    pub bytes: u64,
}

/// The key of the manifest's own digest, as it appears in the file.
const SELF_DIGEST_KEY: &str = "\"manifest_sha256\": \"";
/// The self digest's placeholder while it is computed.
const ZEROS: &str = "0000000000000000000000000000000000000000000000000000000000000000";

/// Where the 64 characters of the self digest lie in a manifest's text (its last field; JSON
/// escapes the quotes of any string value, so the key cannot appear inside one).
fn self_digest_span(text: &str) -> Option<std::ops::Range<usize>> {
    let start = text.rfind(SELF_DIGEST_KEY)? + SELF_DIGEST_KEY.len();
    let end = start + ZEROS.len();
    (text.get(start..end)?.bytes().all(|b| b.is_ascii_hexdigit()) && text[end..].starts_with('"')).then_some(start..end)
}

impl Manifest {
    /// Writes `dir/manifest.json` under a temporary name (renamed on commit).
    pub fn write(&self, dir: &Path) -> Result<AtomicFile, OutputError> {
        let path = dir.join("manifest.json");
        let mut out = AtomicFile::create(&path)?;
        let unsigned = Manifest { manifest_sha256: ZEROS.into(), ..self.clone() };
        let mut text = serde_json::to_string_pretty(&unsigned).map_err(|e| super::cases::encode(&path, &e))?;
        let span = self_digest_span(&text).ok_or_else(|| super::cases::encode(&path, &"no place for the digest"))?;
        let digest = sha256_hex(text.as_bytes());
        text.replace_range(span, &digest);
        out.file().write_all(text.as_bytes()).map_err(|source| OutputError::Io { path: path.clone(), source })?;
        Ok(out)
    }

    /// Checks the manifest text `text` against its own digest: `Err` says what differs.
    pub fn check_self_digest(text: &str) -> Result<(), String> {
        let Some(span) = self_digest_span(text) else {
            return Err("has no manifest_sha256 (written by an older touchdown, or damaged)".into());
        };
        let recorded = &text[span.clone()];
        let mut unsigned = text.to_string();
        unsigned.replace_range(span, ZEROS);
        let computed = sha256_hex(unsigned.as_bytes());
        if computed == recorded {
            Ok(())
        } else {
            Err(format!("its digest is {computed}, its manifest_sha256 says {recorded}: the file has changed"))
        }
    }

    /// Reads `dir/manifest.json`.
    pub fn read(dir: &Path) -> Result<Manifest, String> {
        let path = dir.join("manifest.json");
        let text = std::fs::read_to_string(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        serde_json::from_str(&text).map_err(|e| format!("{}: not a touchdown manifest: {e}", path.display()))
    }
}

/// Why a run's `recomputed` cases went to the CPU path, given its device failure if any: a lost
/// device sends every later batch there; otherwise each was handed back by the shader, having
/// outlasted the adapter's loop budget (`gpu` ends such an invocation and returns the case
/// unfinished). `None` when no case was recomputed.
pub fn recompute_reason(recomputed: u64, device_failure: Option<&str>) -> Option<String> {
    if recomputed == 0 {
        return None;
    }
    Some(match device_failure {
        Some(f) => format!(
            "the GPU device failed ({f}): its batches from then on, and any case the shader handed back before, \
             were computed on the CPU path"
        ),
        None => "the shader handed these cases back unfinished: the adapter's loop limiter cut each short even in \
                 a dispatch of a single loop pass (lavapipe ends an invocation's loops after 65,535 passes, its SIMD \
                 neighbours' included), so each was computed on the CPU path, its results the f64 reference's"
            .to_string(),
    })
}
