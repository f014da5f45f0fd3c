//! Running an airplane campaign: its cases drawn, landed (`airframe::batch`) and written in
//! batches as checkpoint parts, then `cases.parquet`, the statistics, `design.json` and the
//! manifest, published as a gear campaign's result is (`runner`): a killed run resumes from its
//! last completed batch, a rerun with other inputs is refused, and a finished result is replaced
//! only by a complete new one.
//!
//! The stages run one after the other on this thread (the landings on rayon's pool): an
//! airframe landing costs milliseconds, against microseconds to draw or encode a case, so
//! overlapping them as the gear runner does would gain nothing worth its threads. A shard runs
//! its block of cases as a gear campaign's does, and `merge` joins the shards.

use std::path::{Path, PathBuf};

use arrow_schema::Schema;
use std::time::{Duration, Instant};

use super::airplane_cases::{
    DesignLimit, DriftRows, END_REASONS, airplane_rows, airplane_schema, compute_design, design_limits, status_names,
};
use super::checkpoint::{RunIdentity, WorkDir};
use super::runner::{
    MAX_BATCHES, RunEvent, batches_to_do, check_inputs_apart, in_work_dir, metric_columns, publish_result,
    weight_column,
};
use crate::airframe::AirframeOutcome;
use crate::airframe::batch::{AirplaneCase, run_airplane_batch};
use crate::airframe::preset::{Preset, drift_sides, roles};
use crate::campaign::{AirplaneCampaign, Shard};
use crate::error::Error;
use crate::output::atomic::AtomicFile;
use crate::output::cases::{SCHEMA_VERSION, keys, weighting_metadata};
use crate::output::fatigue;
use crate::output::manifest::{AirplaneRecord, GearRecord, StageTimings};
use crate::output::publish;
use crate::output::schema::provenance_of;
use crate::output::statistics::write_statistics;
use crate::output::{Manifest, OutputError};

/// How to run an airplane campaign.
#[derive(Clone, Debug)]
pub struct AirplaneRunOptions {
    /// Output directory (created if needed).
    pub out_dir: PathBuf,
    /// Which block of the cases to run.
    pub shard: Shard,
    /// Cases per batch and row group.
    pub batch_size: usize,
    /// What `--device` chose and why (recorded in the manifest).
    pub device_note: String,
}

/// The CPU the landings run on, as the manifest names it.
fn adapter() -> String {
    format!("{} CPU threads (rayon)", rayon::current_num_threads())
}

/// Runs airplane campaign `c` into `opts.out_dir`, resuming the checkpoint of an interrupted run
/// of the same command if the directory holds one; `events` hears of a resume and of the
/// progress after each batch. Returns the manifest written.
pub fn run_airplane_campaign(
    c: &AirplaneCampaign,
    opts: &AirplaneRunOptions,
    events: &mut dyn FnMut(RunEvent),
) -> Result<Manifest, Error> {
    let started = Instant::now();
    let dir = &opts.out_dir;
    let batch = opts.batch_size.max(1) as u64;
    let range = opts.shard.range(c.cases);
    let n = range.end - range.start;
    let batches_n = n.div_ceil(batch);
    if batches_n > MAX_BATCHES {
        return Err(Error::Input(format!(
            "--batch-size {batch}: cuts the {n} cases into {batches_n} batches, more than the {MAX_BATCHES} a run keeps \
             as checkpoint parts: give --batch-size {} or more",
            n.div_ceil(MAX_BATCHES)
        )));
    }
    let identity = RunIdentity {
        campaign_sha256: c.campaign_sha256.clone(),
        gear_sha256: c.airframe_sha256(),
        cases_file_sha256: None,
        seed: c.seed,
        cases: c.cases,
        sampling: c.sampling.as_str().to_string(),
        shard: opts.shard.to_string(),
        case_range: [range.start, range.end],
        batch_size: batch,
        device: "cpu".into(),
        precision: "f64".into(),
        solver: c.solver_record().into_iter().map(|(k, v)| (k, v.to_string())).collect(),
        touchdown_version: env!("CARGO_PKG_VERSION").to_string(),
    };
    check_inputs_apart(dir, &c.input_files())?;
    in_work_dir(dir, &identity, |work, resumed| run_in(c, opts, &identity, work, resumed, started, events))
}

/// 25.485's rows of each drift case of `cases` (landed as `drift`): the case landed again without
/// its lateral speed, the rule's factor on half that level landing's peak vertical force.
fn level_rows(
    c: &AirplaneCampaign,
    cases: &[AirplaneCase],
    drift: &[AirframeOutcome],
) -> Result<Vec<DriftRows>, Error> {
    let level: Vec<AirplaneCase> = cases
        .iter()
        .map(|case| {
            let mut airplane = case.airplane.clone();
            airplane.conditions.lateral_speed_mps = 0.0;
            AirplaneCase { case_id: case.case_id, airplane }
        })
        .collect();
    run_airplane_batch(&level, &c.options)
        .into_iter()
        .zip(level.iter().zip(drift))
        .map(|(l, (case, d))| {
            let l = l.map_err(|e| Error::Input(format!("case {} without its drift: {e}", case.case_id)))?;
            Ok((drift_sides(&case.airplane, d, &l)?, l.status))
        })
        .collect()
}

/// The airplane file, its limit loads and the campaign's preset (name and rule) that
/// `design.json` checks and names.
pub(super) type DesignOf<'a> = (&'a str, &'a [DesignLimit], Option<(&'a str, &'a str)>);

/// What a run, or a merge, of an airplane campaign derives from its finished `cases` (of
/// `schema`) into `stage`: the statistics and `design.json`.
pub(super) fn airplane_results(
    cases: &Path,
    schema: &Schema,
    stage: &Path,
    (airplane, limits, condition): DesignOf,
) -> Result<Vec<AtomicFile>, OutputError> {
    let provenance = provenance_of(cases)?;
    let mut files = write_statistics(cases, &metric_columns(schema), weight_column(schema), stage, &provenance)?;
    files.push(compute_design(cases, airplane, limits, condition)?.write(stage)?);
    Ok(files)
}

fn run_in(
    c: &AirplaneCampaign,
    opts: &AirplaneRunOptions,
    identity: &RunIdentity,
    work: &WorkDir,
    resumed: bool,
    started: Instant,
    events: &mut dyn FnMut(RunEvent),
) -> Result<Manifest, Error> {
    let dir = &opts.out_dir;
    let batch = identity.batch_size;
    let range = opts.shard.range(c.cases);
    let total = range.end - range.start;
    let solver_keys: Vec<(String, String)> = identity
        .solver
        .iter()
        .map(|(k, v)| (format!("{}{k}", super::runner::SOLVER_METADATA_PREFIX), v.clone()))
        .collect();
    let mut metadata = vec![
        (keys::SCHEMA_VERSION, SCHEMA_VERSION.to_string()),
        (keys::VERSION, env!("CARGO_PKG_VERSION").to_string()),
        (keys::COMMIT, crate::COMMIT.to_string()),
        (keys::BACKEND, "cpu".to_string()),
        (keys::ADAPTER, adapter()),
        (keys::PRECISION, "f64".to_string()),
        (keys::MASTER_SEED, c.seed.to_string()),
        (keys::CAMPAIGN, c.name.clone()),
        (keys::CAMPAIGN_SHA256, c.campaign_sha256.clone()),
        (keys::GEAR, c.airplane_path.display().to_string()),
        (keys::GEAR_SHA256, c.airplane_sha256.clone()),
        (keys::CASES, c.cases.to_string()),
        (keys::SHARD, opts.shard.to_string()),
        (keys::CAMPAIGN_TOML, c.campaign_toml.clone()),
    ];
    metadata.extend(solver_keys.iter().map(|(k, v)| (k.as_str(), v.clone())));
    metadata.extend(weighting_metadata(c.weighted()));
    let inputs = c.value_columns();
    let names: Vec<&str> = c.base.mounts.iter().map(|m| m.name.as_str()).collect();
    // A drift campaign lands each case again without its drift, for 25.485's static side loads.
    let drift = c.condition == Some(Preset::Drift);
    let mains = match drift {
        true => {
            let r = roles(&c.base)?;
            vec![names[r.left], names[r.right]]
        }
        false => Vec::new(),
    };
    let schema = airplane_schema(&inputs, &names, &mains);
    let (batches, todo, rejected) = batches_to_do(work, range.clone(), batch, events)?;
    let from_case = todo.first().map_or(range.end, |b| b.cases.start);
    let mut done = total - todo.iter().map(|b| b.cases.end - b.cases.start).sum::<u64>();
    let computed = total - done;
    if resumed {
        events(RunEvent::Resumed { from_case, done, total });
    }
    let n_in = inputs.len();
    let (mut sampling, mut integration, mut encoding) = (Duration::ZERO, Duration::ZERO, Duration::ZERO);
    for b in todo {
        let t = Instant::now();
        let mut values = vec![0.0; (b.cases.end - b.cases.start) as usize * n_in];
        let cases: Vec<AirplaneCase> = values
            .chunks_mut(n_in)
            .zip(b.cases.clone())
            .map(|(row, case_id)| {
                c.draw(case_id, row);
                AirplaneCase { case_id, airplane: c.case_airplane(case_id, row) }
            })
            .collect();
        sampling += t.elapsed();
        let t = Instant::now();
        let outcomes = run_airplane_batch(&cases, &c.options)
            .into_iter()
            .zip(&cases)
            .map(|(o, case)| o.map_err(|e| Error::Input(format!("case {}: {e}", case.case_id))))
            .collect::<Result<Vec<_>, _>>()?;
        let drift_rows = match drift {
            true => level_rows(c, &cases, &outcomes)?,
            false => Vec::new(),
        };
        integration += t.elapsed();
        let t = Instant::now();
        let rows = airplane_rows(&schema, b.cases.start, &values, &outcomes, &drift_rows, &dir.join(super::WORK_DIR))?;
        work.write_part_rows(&b, &metadata, &rows)?;
        encoding += t.elapsed();
        done += outcomes.len() as u64;
        events(RunEvent::Progress { done, total });
    }

    let t = Instant::now();
    let stage = publish::stage(work.path())?;
    let statuses = status_names();
    let statuses: Vec<&str> = statuses.keys().map(String::as_str).collect();
    let end_reasons = END_REASONS.map(|e| e.as_str());
    let cases = work.assemble(&batches, &stage.join("cases.parquet"), &metadata, &statuses, &end_reasons)?;
    let assembly = t.elapsed();
    let t = Instant::now();
    let airplane = c.base.path.display().to_string();
    let limits = design_limits(&c.base);
    let condition = c.condition.map(|p| (p.name(), p.rule()));
    let mut files = airplane_results(cases.file.tmp_path(), &cases.schema, &stage, (&airplane, &limits, condition))?;
    if let Some(criteria) = &c.fatigue {
        files.push(fatigue::compute(cases.file.tmp_path(), criteria, &opts.shard.to_string())?.write(&stage)?);
    }
    files.insert(0, cases.file);
    let timings = StageTimings {
        sampling_s: sampling.as_secs_f64(),
        integration_s: integration.as_secs_f64(),
        encoding_s: encoding.as_secs_f64(),
        assembly_s: assembly.as_secs_f64(),
        results_s: t.elapsed().as_secs_f64(),
        start_s: 0.0,
    };
    let wall_time_s = started.elapsed().as_secs_f64();
    let airplane = AirplaneRecord {
        name: c.base.name.clone(),
        file: c.airplane_path.display().to_string(),
        condition: c.condition.map(|p| format!("{} ({})", p.name(), p.rule())),
        weight: match c.weight {
            crate::airframe::preset::Weight::Landing => "landing".into(),
            crate::airframe::preset::Weight::Takeoff => "takeoff".into(),
        },
        settings: c
            .settings
            .iter()
            .map(|s| serde_json::json!({"name": s.name, "value": s.value, "unit": s.unit, "origin": s.origin}))
            .collect(),
        gears: c
            .gear_files
            .iter()
            .map(|(name, path, sha)| GearRecord {
                name: name.clone(),
                file: path.display().to_string(),
                sha256: sha.clone(),
            })
            .collect(),
    };
    let manifest = Manifest {
        campaign: c.name.clone(),
        campaign_file: c.path.display().to_string(),
        campaign_sha256: c.campaign_sha256.clone(),
        gear: c.airplane_path.display().to_string(),
        gear_sha256: c.airplane_sha256.clone(),
        cases_file_sha256: None,
        touchdown_version: env!("CARGO_PKG_VERSION").to_string(),
        touchdown_commit: crate::COMMIT.to_string(),
        seed: c.seed,
        cases: c.cases,
        shard: opts.shard.to_string(),
        case_range: [range.start, range.end],
        sampling: c.sampling.as_str().to_string(),
        inputs: c.inputs.iter().map(|i| i.key.clone()).collect(),
        weighted: c.weighted(),
        effective_sample_size: cases.weights.map(|w| w.effective_sample_size()),
        solver: c.solver_record().into_iter().collect(),
        device: "cpu".into(),
        adapter: adapter(),
        precision: "f64".into(),
        device_note: opts.device_note.clone(),
        wall_time_s,
        cases_per_second: computed as f64 / wall_time_s,
        status_counts: cases.status_counts,
        end_reason_counts: cases.end_reason_counts,
        cases_recomputed_on_cpu: 0,
        device_failure: None,
        recomputed_on_cpu_because: None,
        resumed_from_case: resumed.then_some(from_case),
        merged_from: Vec::new(),
        airplane: Some(airplane),
        checkpoint_parts_rejected: rejected,
        timings: Some(timings),
        files: Default::default(),
        manifest_sha256: String::new(),
    };
    Ok(publish_result(work, &stage, dir, files, manifest)?)
}
