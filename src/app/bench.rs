//! `touchdown bench`: the main job measured. A campaign (the quick start, built in, unless one is
//! given) runs end to end as `touchdown run` runs it (`run::run_campaign`: sampling,
//! integration, the checkpoint parts, `cases.parquet`, the statistics and the manifest) into a
//! temporary folder that is removed afterwards, once on each path; `--sweep` measures the
//! integration alone on a sweep of sink rates, as the bench did before it ran campaigns. An
//! airplane campaign runs on the CPU path (the airframe has none other yet), beside the quick
//! start on the same path: its gear landings/s against the single gear's cases/s of the run.

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::campaign::{AirplaneCampaign, Campaign, Overrides, Shard, names_airplane};
use crate::cli::{BenchDevice, DeviceArg, LaneOrderArg};
use crate::engine::LaneOrder;
use crate::engine::{Engine, EngineInfo};
use crate::error::Error;
use crate::gpu::order::LANES;
use crate::gpu::{self, GpuEngine};
use crate::model::CaseInput;
use crate::model::params::LandingConditions;
use crate::output::OutputError;
use crate::run::{
    AirplaneRunOptions, DEFAULT_BATCH_SIZE, RunOptions, run_airplane_campaign, run_campaign, sample_batch,
};
use crate::solver::{Outcome, SolverOptions};
use crate::{device, shipped};

/// Cases of the quick start unless `--cases` says otherwise: a few seconds a path on two cores.
pub const QUICK_START_CASES: u64 = 20_000;

/// Cases of the sweep unless `--cases` says otherwise.
pub const SWEEP_CASES: u64 = 100_000;

/// Cases a GPU path integrates before it is timed: its first batch compiles the pipeline on
/// some drivers.
const WARM_UP_CASES: u64 = 64;

/// The flags of `touchdown bench`.
pub struct BenchArgs {
    /// The campaign file, or `None` for the quick start.
    pub campaign: Option<PathBuf>,
    /// `--cases`.
    pub cases: Option<u64>,
    /// `--sweep`.
    pub sweep: bool,
    /// `--device`.
    pub device: BenchDevice,
    /// `--adapter`.
    pub adapter: Option<String>,
    /// `--lane-order`.
    pub lane_order: LaneOrderArg,
    /// `--precision`.
    pub precision: crate::gpu::Precision,
    /// `--json`.
    pub json: bool,
}

/// `-v`: the threads, the adapters probed and their drivers' messages on stderr.
pub struct BenchSay {
    /// Whether to print them.
    pub verbose: bool,
}

/// One path measured.
struct Measured {
    info: EngineInfo,
    cases: u64,
    wall_s: f64,
    steps: u64,
    evaluations: u64,
    /// Only on a GPU, whose lanes wait for each other: the order its cases were dispatched
    /// in, and the divergence of its lanes as dispatched and as it would be in case order.
    lanes: Option<(LaneOrder, f64, f64)>,
    recomputed_on_cpu: u64,
}

impl Measured {
    fn cases_per_s(&self) -> f64 {
        self.cases as f64 / self.wall_s
    }
}

/// What the bench ran, for the header line and the JSON.
struct Job {
    /// `campaign` or `sweep`.
    mode: &'static str,
    /// The campaign's name, its file as given and whether it is the built-in quick start
    /// (`None` for the sweep).
    campaign: Option<(String, String, bool)>,
    cases: u64,
}

/// `touchdown bench`.
pub fn bench(args: &BenchArgs, say: BenchSay) -> Result<(), Error> {
    if args.cases == Some(0) {
        return Err(Error::Input("--cases 0: give at least one case".into()));
    }
    if let (true, Some(c)) = (args.sweep, &args.campaign) {
        return Err(Error::Input(format!(
            "{}: --sweep measures its own cases of the NACA 1154 gear, not a campaign's: give the campaign or \
             --sweep, not both",
            c.display()
        )));
    }
    if let Some(path) = args.campaign.as_deref().filter(|p| is_airplane_campaign(p)) {
        return airplane_bench(path, args, &say);
    }
    let scratch = Scratch::create()?;
    let (job, measured, unusable) = if args.sweep {
        let cases = args.cases.unwrap_or(SWEEP_CASES);
        let (engines, unusable) = engines(args, SolverOptions::default(), &say)?;
        let job = Job { mode: "sweep", campaign: None, cases };
        (job, sweep(engines, cases, args.lane_order)?, unusable)
    } else {
        let (path, shown, built_in) = match &args.campaign {
            Some(p) => (p.clone(), p.display().to_string(), false),
            None => {
                let written = shipped::write_quick_start(&scratch.0)
                    .map_err(|source| OutputError::Io { path: scratch.0.clone(), source })?;
                (written, shipped::QUICK_START.0.to_string(), true)
            }
        };
        let default_cases = built_in.then_some(QUICK_START_CASES);
        let campaign =
            Campaign::load(&path, Overrides { cases: args.cases.or(default_cases), seed: None, sampling: None })?;
        let (engines, unusable) = engines(args, campaign.solver, &say)?;
        let job =
            Job { mode: "campaign", campaign: Some((campaign.name.clone(), shown, built_in)), cases: campaign.cases };
        (job, runs(&campaign, engines, args.lane_order, &scratch.0)?, unusable)
    };
    if args.json {
        println!("{}", json(&job, &measured, &unusable));
    } else {
        print_lines(&job, &measured, &unusable);
    }
    Ok(())
}

/// Whether the campaign file at `path` names an airplane (unreadable files are left to the gear
/// campaign's reader to refuse).
fn is_airplane_campaign(path: &Path) -> bool {
    crate::input::read(path, crate::input::InputKind::Campaign)
        .ok()
        .and_then(|b| crate::input::text(b).ok())
        .is_some_and(|t| names_airplane(&t))
}

/// `touchdown bench` of the airplane campaign at `path`: its landings end to end on the CPU
/// path, as `touchdown run` runs them, then the built-in quick start on the same path, so that
/// the airframe's gear landings/s (landings/s times its gears) stand beside the single gear's
/// cases/s measured in the same run.
fn airplane_bench(path: &Path, args: &BenchArgs, say: &BenchSay) -> Result<(), Error> {
    let refuse = |flag: &str, why: &str| Err(Error::Input(format!("{}: {flag}: {why}", path.display())));
    if args.device == BenchDevice::Gpu {
        return refuse("--device gpu", "the airframe has no GPU path yet: use --device cpu, auto or all");
    }
    if args.adapter.is_some() {
        return refuse("--adapter", "the airframe has no GPU path yet, so no adapter to pick: remove it");
    }
    let c = AirplaneCampaign::load(path, args.cases, None)?;
    let gears = c.base.mounts.len();
    let scratch = Scratch::create()?;
    let out_dir = scratch.0.join("airplane");
    let opts = AirplaneRunOptions {
        out_dir: out_dir.clone(),
        shard: Shard::WHOLE,
        batch_size: DEFAULT_BATCH_SIZE,
        device_note: "touchdown bench".into(),
    };
    let started = Instant::now();
    run_airplane_campaign(&c, &opts, &mut |_| {})?;
    let wall_s = started.elapsed().as_secs_f64();
    std::fs::remove_dir_all(&out_dir).map_err(|source| OutputError::Io { path: out_dir, source })?;
    let written =
        shipped::write_quick_start(&scratch.0).map_err(|source| OutputError::Io { path: scratch.0.clone(), source })?;
    let quick = Campaign::load(&written, Overrides { cases: Some(QUICK_START_CASES), seed: None, sampling: None })?;
    let cpu_args = BenchArgs { campaign: None, device: BenchDevice::Cpu, adapter: None, ..*args };
    let (mut engines, _) = engines(&cpu_args, quick.solver, say)?;
    let single = run_once(&quick, engines[0].as_mut(), None, scratch.0.join("quick-start"))?;
    let landings_per_s = c.cases as f64 / wall_s;
    let per_gear = landings_per_s * gears as f64;
    let ratio = per_gear / single.cases_per_s();
    let threads = rayon::current_num_threads();
    if args.json {
        let v = serde_json::json!({
            "mode": "airplane",
            "campaign": c.name,
            "campaign_file": path.display().to_string(),
            "cases": c.cases,
            "gears": gears,
            "paths": [{
                "device": "cpu",
                "adapter": format!("{threads} CPU threads (rayon)"),
                "precision": "f64",
                "cases": c.cases,
                "wall_time_s": wall_s,
                "cases_per_second": landings_per_s,
                "gear_landings_per_second": per_gear,
            }],
            "single_gear": {
                "campaign": quick.name,
                "cases": single.cases,
                "wall_time_s": single.wall_s,
                "cases_per_second": single.cases_per_s(),
            },
            "gear_landings_over_single_gear": ratio,
        });
        println!("{v}");
    } else {
        println!(
            "bench  {} ({}): {} airplane landings on {gears} gears, end to end as `touchdown run` runs them (output \
             removed), on the CPU path: the airframe has no GPU path yet",
            c.name,
            path.display(),
            c.cases
        );
        println!(
            "cpu  {threads} CPU threads (rayon) (f64)  {} landings in {wall_s:.3} s  {landings_per_s:.0} landings/s  \
             {per_gear:.0} gear landings/s",
            c.cases
        );
        println!(
            "     single gear: the quick start (built in), {} cases on the same path in {:.3} s: {:.0} cases/s",
            single.cases,
            single.wall_s,
            single.cases_per_s()
        );
        println!("     gear landings/s over the single gear's cases/s: {ratio:.3} (measured in this run)");
    }
    Ok(())
}

/// The engines `--device` and `--adapter` ask for, with `opts`, and the adapters of `--device
/// all` that cannot be used, with why.
#[allow(clippy::type_complexity)]
fn engines(
    args: &BenchArgs,
    opts: SolverOptions,
    say: &BenchSay,
) -> Result<(Vec<Box<dyn Engine>>, Vec<(String, String)>), Error> {
    let adapter = args.adapter.as_deref();
    let mut details = Vec::new();
    let chosen = match args.device {
        BenchDevice::Cpu => Some(DeviceArg::Cpu),
        BenchDevice::Auto => Some(DeviceArg::Auto),
        BenchDevice::Gpu => Some(DeviceArg::Gpu),
        BenchDevice::All => None,
    };
    let result = match chosen {
        Some(d) => device::select(d, adapter, opts, args.precision, device::Workload::default(), &mut details)
            .map(|s| (vec![s.engine], Vec::new())),
        None => {
            if let Some(a) = adapter {
                return Err(Error::Input(format!(
                    "--adapter {a:?}: --device all measures the CPU path and every adapter: give --device gpu to \
                     measure only the adapter named"
                )));
            }
            let cpu =
                device::select(DeviceArg::Cpu, None, opts, args.precision, device::Workload::default(), &mut details)?;
            let mut engines = vec![cpu.engine];
            let mut unusable = Vec::new();
            let ((), driver) = device::captured_stderr(|| {
                for a in gpu::context::adapters(&gpu::context::instance()) {
                    let name = a.get_info().name;
                    match GpuEngine::with_precision(Some(&name), opts, args.precision) {
                        Ok(e) => engines.push(Box::new(e)),
                        Err(e) => unusable.push((name, e.to_string())),
                    }
                }
            });
            details.extend(device::driver_lines(&driver));
            Ok((engines, unusable))
        }
    };
    if say.verbose {
        for line in &details {
            eprintln!("touchdown: {line}");
        }
    }
    result
}

/// The lane orders to measure `engine` in: none on the CPU path.
fn lane_orders(engine: &dyn Engine, arg: LaneOrderArg) -> Vec<Option<LaneOrder>> {
    if engine.info().device != "gpu" {
        return vec![None];
    }
    match arg {
        LaneOrderArg::Cost => vec![Some(LaneOrder::Cost)],
        LaneOrderArg::Case => vec![Some(LaneOrder::Case)],
        LaneOrderArg::Both => vec![Some(LaneOrder::Cost), Some(LaneOrder::Case)],
    }
}

/// The campaign run end to end on each engine, each into its own folder of `scratch`, removed
/// once measured.
fn runs(
    campaign: &Campaign,
    engines: Vec<Box<dyn Engine>>,
    lane_order: LaneOrderArg,
    scratch: &Path,
) -> Result<Vec<Measured>, Error> {
    let mut measured = Vec::new();
    for mut engine in engines {
        for order in lane_orders(engine.as_ref(), lane_order) {
            let out_dir = scratch.join(format!("out-{}", measured.len()));
            measured.push(run_once(campaign, engine.as_mut(), order, out_dir)?);
        }
    }
    Ok(measured)
}

/// The campaign on `engine` into `out_dir`, removed once measured; its lanes in `order` on a
/// GPU path.
fn run_once(
    campaign: &Campaign,
    engine: &mut dyn Engine,
    order: Option<LaneOrder>,
    out_dir: PathBuf,
) -> Result<Measured, Error> {
    let info = engine.info();
    if let Some(order) = order {
        let (_, cases) = sample_batch(campaign, 0..WARM_UP_CASES.min(campaign.cases))?;
        engine.run_batch(&cases);
        engine.set_lane_order(order);
        engine.take_lane_divergence();
    }
    let opts = RunOptions {
        out_dir: out_dir.clone(),
        shard: Shard::WHOLE,
        batch_size: DEFAULT_BATCH_SIZE,
        device_note: "touchdown bench".into(),
        engine_start_s: 0.0,
    };
    let mut counted = Counted { engine, steps: 0, evaluations: 0, lanes: Lanes::default() };
    let started = Instant::now();
    let manifest = run_campaign(campaign, &mut counted, &opts, &mut |_| {})?;
    let wall_s = started.elapsed().as_secs_f64();
    let Counted { engine, steps, evaluations, lanes } = counted;
    let dispatched = engine.take_lane_divergence();
    std::fs::remove_dir_all(&out_dir).map_err(|source| OutputError::Io { path: out_dir, source })?;
    Ok(Measured {
        lanes: order.zip(dispatched).map(|(o, d)| (o, d, lanes.divergence())),
        info,
        cases: campaign.cases,
        wall_s,
        steps,
        evaluations,
        recomputed_on_cpu: manifest.cases_recomputed_on_cpu,
    })
}

/// The sweep on each engine: the NACA 1154 gear, sink rates spread evenly over 1 to 4 m/s (the
/// range of the regulations' limit and reserve-energy sink rates), lift equal to weight, as one
/// batch: upload, integration and readback, without sampling or output.
fn sweep(engines: Vec<Box<dyn Engine>>, cases: u64, lane_order: LaneOrderArg) -> Result<Vec<Measured>, Error> {
    let gear = shipped::gear("naca1154", &[])?.gear;
    let inputs: Vec<CaseInput> = (0..cases)
        .map(|i| CaseInput {
            gear,
            landing: LandingConditions {
                sink_rate_mps: 1.0 + 3.0 * (i as f64 + 0.5) / cases as f64,
                lift_factor: 1.0,
                forward_speed_mps: 0.0,
            },
        })
        .collect();
    let mut measured = Vec::new();
    for mut engine in engines {
        for order in lane_orders(engine.as_ref(), lane_order) {
            measured.push(sweep_once(engine.as_mut(), order, &inputs)?);
        }
    }
    Ok(measured)
}

/// The sweep's `inputs` on `engine`, its lanes in `order` on a GPU path.
fn sweep_once(engine: &mut dyn Engine, order: Option<LaneOrder>, inputs: &[CaseInput]) -> Result<Measured, Error> {
    let info = engine.info();
    let cases = inputs.len() as u64;
    if let Some(order) = order {
        engine.run_batch(&inputs[..inputs.len().min(WARM_UP_CASES as usize)]);
        engine.set_lane_order(order);
        engine.take_lane_divergence();
    }
    let before = engine.cases_recomputed_on_cpu();
    let started = Instant::now();
    let outs = engine.run_batch(inputs);
    let wall_s = started.elapsed().as_secs_f64();
    let mut lanes = Lanes::default();
    lanes.add(&outs);
    let dispatched = engine.take_lane_divergence();
    Ok(Measured {
        lanes: order.zip(dispatched).map(|(o, d)| (o, d, lanes.divergence())),
        info,
        cases,
        wall_s,
        steps: outs.iter().map(|o| u64::from(o.steps)).sum(),
        evaluations: outs.iter().map(|o| u64::from(o.evaluations)).sum(),
        recomputed_on_cpu: engine.cases_recomputed_on_cpu() - before,
    })
}

/// An engine that counts the steps and evaluations of what it integrates, and how its
/// neighbouring cases differ in length.
struct Counted<'a> {
    engine: &'a mut dyn Engine,
    steps: u64,
    evaluations: u64,
    lanes: Lanes,
}

impl Engine for Counted<'_> {
    fn info(&self) -> EngineInfo {
        self.engine.info()
    }

    fn run_batch(&mut self, cases: &[CaseInput]) -> Vec<Outcome> {
        let outs = self.engine.run_batch(cases);
        self.steps += outs.iter().map(|o| u64::from(o.steps)).sum::<u64>();
        self.evaluations += outs.iter().map(|o| u64::from(o.evaluations)).sum::<u64>();
        self.lanes.add(&outs);
        outs
    }

    fn run_sampled(&mut self, cases: &[CaseInput], sample_times: &[f64]) -> Vec<Outcome> {
        self.engine.run_sampled(cases, sample_times)
    }

    fn cases_recomputed_on_cpu(&self) -> u64 {
        self.engine.cases_recomputed_on_cpu()
    }

    fn fallback_reason(&self) -> Option<String> {
        self.engine.fallback_reason()
    }
}

/// How much lanes that run together wait for their slowest, over groups of [`LANES`]
/// neighbouring cases in case order, fed batch by batch: the sum of each group's largest
/// evaluation count over the sum of its mean (1 = no waiting).
#[derive(Default)]
struct Lanes {
    slowest: f64,
    mean: f64,
    /// The evaluations of the group being filled.
    group: Vec<u32>,
}

impl Lanes {
    fn add(&mut self, outs: &[Outcome]) {
        for o in outs {
            self.group.push(o.evaluations);
            if self.group.len() == LANES {
                self.close_group();
            }
        }
    }

    fn close_group(&mut self) {
        if let Some(&max) = self.group.iter().max() {
            self.slowest += f64::from(max);
            self.mean += self.group.iter().map(|&e| f64::from(e)).sum::<f64>() / self.group.len() as f64;
            self.group.clear();
        }
    }

    fn divergence(mut self) -> f64 {
        self.close_group();
        if self.mean > 0.0 { self.slowest / self.mean } else { 1.0 }
    }
}

/// The GPU's cases/s over the CPU path's, when both were measured in this run.
fn ratio_to_cpu(m: &Measured, all: &[Measured]) -> Option<f64> {
    let cpu = all.iter().find(|c| c.info.device == "cpu")?;
    (m.info.device != "cpu").then(|| m.cases_per_s() / cpu.cases_per_s())
}

/// The cost-ordered run's cases/s over this case-ordered run's, for the same adapter in this run.
fn ratio_to_cost_order(m: &Measured, all: &[Measured]) -> Option<f64> {
    let (LaneOrder::Case, ..) = m.lanes? else { return None };
    let cost = all.iter().find(|c| c.info == m.info && matches!(c.lanes, Some((LaneOrder::Cost, ..))))?;
    Some(cost.cases_per_s() / m.cases_per_s())
}

fn print_lines(job: &Job, measured: &[Measured], unusable: &[(String, String)]) {
    match &job.campaign {
        Some((name, file, built_in)) => println!(
            "bench  {name} ({file}{}): {} cases, end to end as `touchdown run` runs them (output removed)",
            if *built_in { ", built in" } else { "" },
            job.cases
        ),
        None => println!(
            "bench  sweep: {} cases of the NACA 1154 gear, sink rates 1 to 4 m/s, lift = weight: the integration \
             alone (upload, integration, readback)",
            job.cases
        ),
    }
    for (name, problem) in unusable {
        println!("gpu  {name}: not usable: {problem}");
    }
    for m in measured {
        println!(
            "{:<4} {} ({})  {} cases in {:.3} s  {:.0} cases/s  ({:.1} steps, {:.1} evaluations per case)",
            m.info.device,
            m.info.adapter,
            m.info.precision,
            m.cases,
            m.wall_s,
            m.cases_per_s(),
            m.steps as f64 / m.cases as f64,
            m.evaluations as f64 / m.cases as f64
        );
        if let Some((order, dispatched, case_order)) = m.lanes {
            let how = match order {
                LaneOrder::Cost => format!("dispatched by predicted cost; {case_order:.2} in case order"),
                LaneOrder::Case => "dispatched in case order".to_string(),
            };
            println!(
                "     divergence: {dispatched:.2} ({how}) (evaluations of the slowest of each {LANES} neighbouring \
                 lanes / their mean; lavapipe runs {LANES} lanes together)"
            );
        }
        if let Some(r) = ratio_to_cost_order(m, measured) {
            println!("     cost order/case order: {r:.2} (cases/s, measured in this run)");
        }
        if let Some(r) = ratio_to_cpu(m, measured) {
            println!("     {}/cpu: {r:.2} (its cases/s over the CPU path's, measured in this run)", m.info.device);
        }
        if m.recomputed_on_cpu > 0 {
            println!("     {} cases were recomputed on the CPU path", m.recomputed_on_cpu);
        }
    }
}

fn json(job: &Job, measured: &[Measured], unusable: &[(String, String)]) -> serde_json::Value {
    let paths: Vec<serde_json::Value> = measured
        .iter()
        .map(|m| {
            serde_json::json!({
                "device": m.info.device,
                "adapter": m.info.adapter,
                "precision": m.info.precision,
                "cases": m.cases,
                "wall_time_s": m.wall_s,
                "cases_per_second": m.cases_per_s(),
                "steps_per_case": m.steps as f64 / m.cases as f64,
                "evaluations_per_case": m.evaluations as f64 / m.cases as f64,
                "lane_order": m.lanes.map(|l| match l.0 { LaneOrder::Cost => "cost", LaneOrder::Case => "case" }),
                "divergence": m.lanes.map(|l| l.1),
                "case_order_divergence": m.lanes.map(|l| l.2),
                "ratio_to_cpu": ratio_to_cpu(m, measured),
                "cases_recomputed_on_cpu": m.recomputed_on_cpu,
            })
        })
        .collect();
    let unusable: Vec<serde_json::Value> =
        unusable.iter().map(|(a, p)| serde_json::json!({ "adapter": a, "problem": p })).collect();
    serde_json::json!({
        "mode": job.mode,
        "campaign": job.campaign.as_ref().map(|c| &c.0),
        "campaign_file": job.campaign.as_ref().map(|c| &c.1),
        "built_in": job.campaign.as_ref().map(|c| c.2),
        "cases": job.cases,
        "paths": paths,
        "unusable_adapters": unusable,
    })
}

/// A folder of the system's temporary directory for the bench's files, removed with all it
/// holds when dropped, whether the bench finished or failed.
struct Scratch(PathBuf);

impl Scratch {
    fn create() -> Result<Scratch, OutputError> {
        let base = std::env::temp_dir();
        let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.subsec_nanos());
        let path = base.join(format!("touchdown-bench-{}-{nanos}", std::process::id()));
        std::fs::create_dir(&path).map_err(|source| OutputError::CreateDir { path: path.clone(), source })?;
        Ok(Scratch(path))
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}
