//! Entry points for programs that embed touchdown, such as the Python package (`python/`): one
//! landing from a gear file, a campaign into its output directory, the validation suite. The
//! commands `case` and `run` go through the same functions, so an embedding program gets the
//! CLI's numbers and the CLI's error messages.

use crate::campaign::{Campaign, Overrides, Shard};
use crate::cli::DeviceArg;
use crate::device;
use crate::error::Error;
use crate::gear::{load_gear, split_assignment};
use crate::model::CaseInput;
use crate::model::params::LandingConditions;
use crate::output::Manifest;
use crate::run::{RunEvent, RunOptions, run_campaign};
use crate::solver::{Outcome, SolverOptions, simulate};
use std::path::{Path, PathBuf};

/// One simulated landing: the gear's name, the landing it was given and what came of it.
pub struct CaseRun {
    /// The gear file's `name`.
    pub gear_name: String,
    /// The landing conditions, from the gear file's `[landing]` and the overrides.
    pub landing: LandingConditions,
    /// Metrics, status and (when asked for) the time history.
    pub outcome: Outcome,
}

/// Simulate one landing of the gear file at `path` with `overrides` (`KEY=VALUE`, as `--set`
/// takes them); `record_history` keeps the time history.
pub fn simulate_gear_file(
    path: &Path,
    overrides: &[String],
    opts: SolverOptions,
    record_history: bool,
) -> Result<CaseRun, Error> {
    let overrides = overrides.iter().map(|s| split_assignment(s)).collect::<Result<Vec<_>, _>>()?;
    let file = load_gear(path, &overrides)?;
    let sink_rate_mps = file.landing.sink_rate_mps.ok_or_else(|| {
        Error::Input(format!(
            "{}: no sink rate: add --set sink_rate_mps=VALUE or `sink_rate = \"...\"` under [landing]",
            path.display()
        ))
    })?;
    let landing = LandingConditions {
        sink_rate_mps,
        lift_factor: file.landing.lift_factor.unwrap_or(1.0),
        forward_speed_mps: file.landing.forward_speed_mps.unwrap_or(0.0),
    };
    let outcome = simulate(&file.gear, &landing, &SolverOptions { record_history, ..opts });
    Ok(CaseRun { gear_name: file.name, landing, outcome })
}

/// A landing's record as `touchdown case --json` prints it: the gear, the landing, the status,
/// every metric (null where a metric does not apply), impacts and steps.
pub fn case_record(run: &CaseRun) -> serde_json::Map<String, serde_json::Value> {
    let (landing, out) = (&run.landing, &run.outcome);
    let mut m = serde_json::Map::new();
    m.insert("gear".into(), run.gear_name.clone().into());
    m.insert("sink_rate_mps".into(), landing.sink_rate_mps.into());
    m.insert("lift_factor".into(), landing.lift_factor.into());
    m.insert("forward_speed_mps".into(), landing.forward_speed_mps.into());
    m.insert("status".into(), out.status.as_str().into());
    m.insert("end_reason".into(), out.end_reason.as_str().into());
    for (k, v) in out.metrics() {
        m.insert(k.into(), v.map_or(serde_json::Value::Null, Into::into));
    }
    m.insert("impacts".into(), out.impacts.into());
    m.insert("steps".into(), out.steps.into());
    m
}

/// The engine for `--device` and `--adapter` on the cases `range` of `campaign`, with its note;
/// what `-v` would add goes to `details`. `auto` times the first `device::CALIBRATION_CASES` of
/// the range on each path when the run is long enough for the timing to pay.
pub fn select_engine(
    campaign: &Campaign,
    device: DeviceArg,
    adapter: Option<&str>,
    range: std::ops::Range<u64>,
    details: &mut Vec<String>,
) -> Result<device::Selected, Error> {
    let cases = range.end - range.start;
    let sample: Vec<CaseInput> = if device == DeviceArg::Auto && cases >= device::CALIBRATION_MIN_CASES {
        let mut row = vec![0.0; campaign.value_columns().len()];
        (range.start..range.start + device::CALIBRATION_CASES as u64)
            .filter_map(|case| {
                campaign.draw(case, &mut row);
                campaign.case_input(case, &row).ok()
            })
            .collect()
    } else {
        Vec::new()
    };
    let workload = device::Workload { cases, sample: &sample, name: &campaign.name };
    device::select(device, adapter, campaign.solver, workload, details)
}

/// What a whole campaign run is given from outside its file.
pub struct CampaignRun<'a> {
    /// The campaign file.
    pub campaign: &'a Path,
    /// Replaces the campaign's `cases`.
    pub cases: Option<u64>,
    /// Replaces the campaign's `seed`.
    pub seed: Option<u64>,
    /// The computing path.
    pub device: DeviceArg,
    /// A substring of the GPU adapter's name.
    pub adapter: Option<&'a str>,
    /// The output directory; `output/<campaign name>` when absent, as for `touchdown run`.
    pub out: Option<PathBuf>,
}

/// Run a whole campaign (no shard) without progress output, resuming an interrupted run as
/// `touchdown run` does; returns the output directory and its manifest.
pub fn run_campaign_quietly(run: &CampaignRun) -> Result<(PathBuf, Manifest), Error> {
    let campaign = Campaign::load(run.campaign, Overrides { cases: run.cases, seed: run.seed, sampling: None })?;
    let out_dir = run.out.clone().unwrap_or_else(|| PathBuf::from("output").join(&campaign.name));
    let selected = select_engine(&campaign, run.device, run.adapter, 0..campaign.cases, &mut Vec::new())?;
    let mut engine = selected.engine;
    let opts = RunOptions {
        out_dir: out_dir.clone(),
        shard: Shard::WHOLE,
        batch_size: crate::run::DEFAULT_BATCH_SIZE,
        device_note: selected.note,
    };
    let manifest = run_campaign(&campaign, engine.as_mut(), &opts, &mut |_: RunEvent| {})?;
    Ok((out_dir, manifest))
}
