//! Re-simulating chosen cases with their time histories, exactly as the campaign ran them.
//!
//! Case i is rebuilt the way `campaign::run_campaign` builds it: the campaign file named in the
//! manifest is loaded with the run's case count and seed, `Campaign::draw` gives case i's input
//! values (which must equal the row of `cases.parquet` bit for bit), `Campaign::case_input`
//! turns them into a gear and landing, and `solver::simulate` runs it with the campaign's
//! `[solver]` options and a recorded history. On the CPU path the peak then agrees with the
//! stored one to rounding; a campaign run on the GPU (f32) agrees to the tolerance of the GPU
//! path.

use crate::campaign::{Campaign, Overrides};
use crate::output::Manifest;
use crate::solver::{Outcome, SolverOptions, simulate};

use super::data::{CHOICE_METRIC, CaseRow, CaseScan};

/// Relative agreement of a re-run with a campaign computed on the CPU path (f64).
pub const CPU_TOLERANCE: f64 = 1e-9;

/// Relative agreement of a re-run with a campaign computed on the GPU path (f32): the bound
/// of the equivalence test (docs/validation.md, the CPU-GPU equivalence suites).
pub const GPU_TOLERANCE: f64 = 5e-3;

/// One chosen case, re-simulated.
#[derive(Clone, Debug)]
pub struct Rerun {
    /// Why it was chosen: `worst` or `median`.
    pub role: &'static str,
    /// Its row of `cases.parquet`.
    pub row: CaseRow,
    /// The re-run, with its time history.
    pub outcome: Outcome,
    /// The stored `CHOICE_METRIC`, N.
    pub stored_peak_n: f64,
    /// |re-run - stored| / |stored|.
    pub relative_difference: f64,
    /// The agreement required of this run's device.
    pub tolerance: f64,
}

impl Rerun {
    /// Whether the re-run reproduces the stored peak within `tolerance`.
    pub fn reproduced(&self) -> bool {
        self.relative_difference <= self.tolerance
    }
}

/// The agreement to expect of a re-run of a campaign computed as `manifest` says.
pub fn tolerance(manifest: &Manifest) -> f64 {
    if manifest.device == "cpu" && manifest.precision == "f64" { CPU_TOLERANCE } else { GPU_TOLERANCE }
}

/// The campaign of `manifest`, loaded with its case count and seed, provided its campaign and
/// gear files are unchanged since the run. `Err` says why it cannot be.
pub fn load_campaign(manifest: &Manifest) -> Result<Campaign, String> {
    // A Saltelli sample of `touchdown sensitivity` may have been drawn from a campaign of another sampling.
    let sampling = crate::campaign::Sampling::parse(&manifest.sampling);
    let overrides = Overrides { cases: Some(manifest.cases), seed: Some(manifest.seed), sampling };
    let campaign = Campaign::load(std::path::Path::new(&manifest.campaign_file), overrides)
        .map_err(|e| {
            format!("the campaign file of the manifest cannot be loaded ({e}); run the report from the folder the campaign ran in")
        })?;
    if campaign.campaign_sha256 != manifest.campaign_sha256 {
        return Err(format!("{} has changed since the run (its SHA-256 differs)", manifest.campaign_file));
    }
    if campaign.gear_sha256 != manifest.gear_sha256 {
        return Err(format!("{} has changed since the run (its SHA-256 differs)", campaign.gear_path.display()));
    }
    Ok(campaign)
}

/// Re-simulates case `case_id` of `campaign` with a time history. `stored` are its input values
/// from `cases.parquet`; `Err` if the campaign draws other values (it is not the same run).
pub fn resimulate(campaign: &Campaign, case_id: u64, stored: &[f64]) -> Result<Outcome, String> {
    let mut values = vec![0.0; campaign.value_columns().len()];
    campaign.draw(case_id, &mut values);
    for ((input, drawn), kept) in campaign.inputs.iter().zip(&values).zip(stored) {
        if drawn.to_bits() != kept.to_bits() {
            return Err(format!(
                "case {case_id}: the campaign draws {} = {drawn} but cases.parquet holds {kept}",
                input.key
            ));
        }
    }
    let case = campaign.case_input(case_id, &values).map_err(|e| e.to_string())?;
    let opts = SolverOptions { record_history: true, ..campaign.solver };
    Ok(simulate(&case.gear, &case.landing, &opts))
}

/// Re-simulates the worst and the median case of `scan` (the median only if it is another case).
pub fn rerun_chosen(manifest: &Manifest, scan: &CaseScan) -> Result<Vec<Rerun>, String> {
    let campaign = load_campaign(manifest)?;
    let chosen = [("worst", &scan.worst), ("median", &scan.median)];
    let mut reruns: Vec<Rerun> = Vec::new();
    for (role, row) in chosen {
        let Some(row) = row else { continue };
        if reruns.iter().any(|r| r.row.case_id == row.case_id) {
            continue;
        }
        let stored_peak_n = row.metric(CHOICE_METRIC).expect("chosen cases have a value");
        let outcome = resimulate(&campaign, row.case_id, &row.inputs)?;
        let relative_difference = (outcome.peaks.peak_ground_force_n - stored_peak_n).abs() / stored_peak_n.abs();
        reruns.push(Rerun {
            role,
            row: row.clone(),
            outcome,
            stored_peak_n,
            relative_difference,
            tolerance: tolerance(manifest),
        });
    }
    Ok(reruns)
}
