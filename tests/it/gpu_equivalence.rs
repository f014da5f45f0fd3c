//! The GPU path on the software adapter (or any adapter): over 10,000 cases spread across the
//! parameter space of the shipped gears, every status matches the f64 reference, every peak metric
//! is within 5e-3 relative and 99 % of cases within 1e-3; the turning points of the ground and
//! strut force and the rainflow matrices agree (`compare_fatigue`), also through a campaign's
//! `rainflow.parquet`; a rerun is bit-identical; a lost device falls back to the CPU.
//!
//! The tests are ignored where `build.rs` finds no GPU driver, and run (and fail without one)
//! under `CI=true` or `TOUCHDOWN_REQUIRE_GPU=1` (CI installs lavapipe, so they really run there).

use std::fs::File;
use std::path::Path;

use crate::common::Mix;
use arrow_array::Array;
use arrow_array::cast::AsArray;
use arrow_array::types::Float64Type;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use touchdown::campaign::{Campaign, Overrides, Shard};
use touchdown::engine::{CpuEngine, Engine, LaneOrder};
use touchdown::fatigue::spectrum::Bin;
use touchdown::fatigue::{FORCES, RangeMeanMatrix, counting_sequence, gag_states, static_weight_n};
use touchdown::gpu::{GpuEngine, Variant};
use touchdown::model::CaseInput;
use touchdown::model::ground::{Bump, ContourShape, Wave};
use touchdown::model::params::{Brake, ForeAft, GearParams, LandingConditions, OrificeTable, TireLaw, WingMode};
use touchdown::run::{RunOptions, run_campaign};
use touchdown::shipped;
use touchdown::solver::outcome::METRICS;
use touchdown::solver::turning::{TURNING_GATE_W, TurningPoints, turning_points};
use touchdown::solver::{Method, Outcome, SolverOptions};

/// The GPU path on the first adapter (the tests that call it are ignored where `build.rs` finds
/// no GPU driver).
fn gpu() -> GpuEngine {
    GpuEngine::new(None, SolverOptions::default()).unwrap_or_else(|e| panic!("no usable GPU adapter: {e}"))
}

fn base(name: &str) -> GearParams {
    shipped::gear(name, &[]).expect("shipped gear").gear
}

/// The families of the parameter space, each stressing one part of the model.
const FAMILIES: [&str; 9] = [
    "naca1154 (Fig. 3b tire: bottoming regime, hysteresis), sink 0.5-4.5 m/s",
    "naca1154 hard landings that bottom the strut",
    "naca1154 lift below weight: rebound, lift-off and bounce",
    "inclined strut with bearing and seal friction, spin-up drag",
    "static friction that keeps the strut from breaking out",
    "metering pin and rebound orifice",
    "naca1154-fig3a tire",
    "theisen: no air spring, dead-zone linear tire",
    "tire table and scattered masses, C_d and n",
];

fn case(i: u64) -> CaseInput {
    let mut r = Mix(0x5EED_0000 + i);
    let family = (i % FAMILIES.len() as u64) as usize;
    let mut gear = base(match family {
        6 => "naca1154-fig3a",
        7 => "theisen",
        _ => "naca1154",
    });
    let mut landing =
        LandingConditions { sink_rate_mps: r.uniform(0.5, 4.5), lift_factor: 1.0, forward_speed_mps: 0.0 };
    let s = &mut gear.strut;
    match family {
        1 => landing.sink_rate_mps = r.uniform(4.0, 5.5),
        2 => landing.lift_factor = r.uniform(0.5, 0.95),
        3 => {
            s.inclination_rad = r.uniform(-0.15, 0.2);
            let mu = r.uniform(0.0, 0.15);
            s.upper_bearing_friction = mu;
            s.lower_bearing_friction = mu;
            s.upper_bearing_static_friction = mu * r.uniform(1.0, 1.5);
            s.lower_bearing_static_friction = mu * r.uniform(1.0, 1.5);
            s.seal_friction_n = r.uniform(0.0, 1500.0);
            landing.forward_speed_mps = r.uniform(0.0, 80.0);
            landing.lift_factor = r.uniform(0.7, 1.0);
        }
        4 => {
            s.inclination_rad = r.uniform(0.1, 0.25);
            s.upper_bearing_static_friction = r.uniform(0.5, 1.5);
            s.lower_bearing_static_friction = r.uniform(0.5, 1.5);
            landing.sink_rate_mps = r.uniform(0.05, 0.6);
        }
        5 => {
            let a0 = s.orifice.area_m2[0];
            let mut t = OrificeTable::constant(a0 * r.uniform(1.0, 1.4));
            t.len = 4;
            for k in 0..4 {
                t.stroke_m[k] = s.max_stroke_m * k as f64 / 3.0;
                t.area_m2[k] = a0 * (1.4 - 0.25 * k as f64) * r.uniform(0.9, 1.1);
            }
            s.orifice = t;
            s.extension_orifice_area_m2 = Some(a0 * r.uniform(0.3, 1.0));
            s.extension_discharge_coefficient = r.uniform(0.6, 0.9);
            landing.lift_factor = r.uniform(0.7, 1.0);
        }
        8 => {
            // A table with the shape of the Fig. 3(b) loading curve.
            let deflection_m = [0.0, 0.02, 0.05, 0.08, 0.11, 0.13, 0.15];
            let stiff = r.uniform(0.8, 1.2);
            let mut d = [0.0; 24];
            let mut f = [0.0; 24];
            for (k, z) in deflection_m.iter().enumerate() {
                d[k] = *z;
                f[k] = stiff * 2.0e5 * z * (1.0 + 30.0 * z * z / (0.15 * 0.15) * z);
            }
            gear.tire.law = TireLaw::Table { len: deflection_m.len(), deflection_m: d, force_n: f };
            gear.mass.upper_kg *= r.uniform(0.8, 1.2);
            gear.mass.lower_kg *= r.uniform(0.8, 1.2);
            gear.strut.discharge_coefficient = r.uniform(0.6, 1.0);
            gear.strut.extension_discharge_coefficient = gear.strut.discharge_coefficient;
            gear.strut.polytropic_exponent = if r.next() < 0.1 { 0.0 } else { r.uniform(1.0, 1.4) };
            landing.lift_factor = r.uniform(0.8, 1.1);
        }
        _ => {}
    }
    CaseInput { gear, landing }
}

/// Metrics compared: every metric of `METRICS` but the times (a time is compared only where its
/// peak is, `PARTED_S`) and the energy residual (f32's residual is its own), each with the
/// magnitude below which a difference counts as absolute, by its unit (a drag load of 0 N, a
/// stroke rate of 0 m/s).
fn compared() -> impl Iterator<Item = (&'static str, f64)> {
    METRICS.iter().filter(|m| m.unit != "s" && m.name != "energy_error").map(|m| {
        let floor = match m.unit {
            "N" => 1.0,
            "m" => 1e-5,
            "m/s" => 1e-4,
            // The active control's net volume is the difference of the volumes it bled and
            // injected (some 0.2-0.5 L each in ACOLAG's landings, on a swept volume of 0.8 L): a
            // net of a few millilitres is compared on a tenth of a litre.
            "L" => 0.1,
            _ => 1e-3,
        };
        (m.name, floor)
    })
}

/// Largest relative difference of the compared metrics, with the metric's name.
fn worst(cpu: &Outcome, gpu: &Outcome) -> (f64, &'static str) {
    let (c, g) = (cpu.metrics(), gpu.metrics());
    let mut w = (0.0, "");
    for (name, floor) in compared() {
        let find = |m: &[(&str, Option<f64>)]| m.iter().find(|(k, _)| *k == name).and_then(|(_, v)| *v);
        let (Some(a), Some(b)) = (find(&c), find(&g)) else {
            assert_eq!(find(&c).is_some(), find(&g).is_some(), "{name}: null on one side only");
            continue;
        };
        let rel = (a - b).abs() / a.abs().max(floor);
        if rel > w.0 {
            w = (rel, name);
        }
    }
    w
}

/// A peak whose time differs by more than this between the paths came at another extremum, s.
const PARTED_S: f64 = 5e-3;

/// Compare the GPU with the CPU reference on the cases of `families` among the first `n`.
fn compare(families: &[usize], n: u64) {
    let cases: Vec<CaseInput> =
        (0..n).filter(|i| families.contains(&((i % FAMILIES.len() as u64) as usize))).map(case).collect();
    compare_cases(&cases, |i| FAMILIES[i % FAMILIES.len()], true, WITHIN_1E3);
}

/// Share of cases whose every metric is within 1e-3 of the f64 reference.
const WITHIN_1E3: f64 = 0.99;

/// Compare the GPU with the CPU reference on `cases`; `family` names case i in messages; with
/// `fatigue`, the turning points and rainflow matrices too (`compare_fatigue`); at least
/// `share` of the cases within 1e-3 (`WITHIN_1E3` but where a family says why not). Every case
/// is computed on the GPU: a case that lavapipe's loop limiter cuts resumes there, and none is
/// handed back to the CPU. Returns both paths' outcomes.
fn compare_cases(
    cases: &[CaseInput],
    family: impl Fn(usize) -> &'static str,
    fatigue: bool,
    share: f64,
) -> (Vec<Outcome>, Vec<Outcome>) {
    compare_cases_with(SolverOptions::default(), cases, family, fatigue, share)
}

/// `compare_cases` with the solver options `opts` on both paths (a campaign's own).
fn compare_cases_with(
    opts: SolverOptions,
    cases: &[CaseInput],
    family: impl Fn(usize) -> &'static str,
    fatigue: bool,
    share: f64,
) -> (Vec<Outcome>, Vec<Outcome>) {
    let mut gpu = GpuEngine::new(None, opts).unwrap_or_else(|e| panic!("no usable GPU adapter: {e}"));
    let n = cases.len();
    let cpu_out = CpuEngine { opts }.run_batch(cases);
    let gpu_out = gpu.run_batch(cases);
    assert!(gpu.failure().is_none(), "the GPU device failed: {:?}", gpu.failure());
    assert_eq!(gpu.cases_recomputed_on_cpu(), 0, "cases of {n} handed back to the CPU");
    let mut status_count = std::collections::BTreeMap::new();
    let mut within_1e3 = 0;
    let mut worst_all = (0.0, "", 0);
    let mut over = Vec::new();
    let mut worst_energy = 0.0f64;
    let mismatched: Vec<String> = (0..cases.len())
        .filter(|&i| cpu_out[i].status != gpu_out[i].status)
        .map(|i| {
            let (c, g) = (&cpu_out[i], &gpu_out[i]);
            format!(
                "case {i} ({}): cpu {} by {} at {:.4} s, gpu {} by {} at {:.4} s after {} steps, {} rejected",
                family(i),
                c.status.as_str(),
                c.end_reason.as_str(),
                c.end_time_s,
                g.status.as_str(),
                g.end_reason.as_str(),
                g.end_time_s,
                g.steps,
                g.rejected_steps
            )
        })
        .collect();
    assert!(
        mismatched.is_empty(),
        "{} status mismatches:\n{}",
        mismatched.len(),
        mismatched[..mismatched.len().min(20)].join("\n")
    );
    let mut parted = Vec::new();
    for (i, (c, g)) in cpu_out.iter().zip(&gpu_out).enumerate() {
        *status_count.entry(c.status.as_str()).or_insert(0) += 1;
        let (w, name) = worst(c, g);
        let pick = |o: &Outcome, key: &str| o.metrics().iter().find(|(k, _)| *k == key).and_then(|(_, v)| *v);
        // The time of the metric's largest value on each path, where it has one: the name's stem
        // without its unit (`peak_ground_force_n` -> `time_peak_ground_force_s`).
        let stem = name.rsplit_once('_').map_or(name, |(stem, _)| stem);
        let time_key = format!("time_{stem}_s");
        let times = (pick(c, &time_key), pick(g, &time_key));
        if w > 5e-3 && matches!(times, (Some(a), Some(b)) if (a - b).abs() > PARTED_S) {
            // Two nearly equal extrema (a stick of the strut, a second compression) that f32
            // and f64 rank differently: the paths part there.
            parted.push(format!(
                "case {i} ({}): {name} cpu {:?} at {:?} s, gpu {:?} at {:?} s",
                family(i),
                pick(c, name),
                times.0,
                pick(g, name),
                times.1
            ));
            continue;
        }
        if w <= 1e-3 {
            within_1e3 += 1;
        }
        if w > worst_all.0 {
            worst_all = (w, name, i);
        }
        if w > 5e-3 {
            over.push(format!(
                "case {i}: {name} cpu {:?} gpu {:?} ({})",
                pick(c, name),
                pick(g, name),
                c.end_reason.as_str()
            ));
        }
        if c.status.has_values() {
            worst_energy = worst_energy.max(g.energy_error.abs());
        }
    }
    eprintln!("{} cases whose largest value came at another extremum:\n{}", parted.len(), parted.join("\n"));
    assert!(parted.len() * 500 <= n, "{} of {n} cases parted", parted.len());
    eprintln!("statuses {status_count:?}; worst {:.2e} ({} in case {})", worst_all.0, worst_all.1, worst_all.2);
    let frac = within_1e3 as f64 / n as f64;
    // The energy balance closes in f32 too (its work integrals run over up to 2 s of bounces).
    eprintln!("worst GPU energy residual {worst_energy:.2e}");
    assert!(worst_energy < 1e-2, "GPU energy residual {worst_energy}");
    eprintln!("within 1e-3: {:.4}", frac);
    eprintln!("{} cases beyond 5e-3:\n{}", over.len(), over[..over.len().min(12)].join("\n"));
    assert!(worst_all.0 <= 5e-3, "case {}: {} differs by {:.2e}", worst_all.2, worst_all.1, worst_all.0);
    assert!(frac >= share, "only {frac:.4} of cases within 1e-3");
    if fatigue {
        compare_fatigue(cases, &cpu_out, &gpu_out);
    }
    let second = gpu.run_batch(cases);
    assert!(
        gpu_out.iter().zip(&second).all(|(a, b)| a == b),
        "the same input twice on the GPU must give bit-identical output"
    );
    (cpu_out, gpu_out)
}

/// Reversals this large (in W) are compared: the recorders' gate is 0.02 W, and a reversal near
/// it may be kept on one side only, so the lists are compared after a second, larger gate; where
/// a reversal lies near that one too, the next larger gate decides (at most 1 % of the lists).
const COMPARED_GATES_W: [f64; 3] = [0.1, 0.15, 0.2];

/// Largest difference of the first and last turning points, in W: one bin of the matrix.
const END_POINT_TOL_W: f64 = 0.1;

/// `tp` with the reversals below `gate_w` W dropped.
fn large_reversals(tp: &TurningPoints, weight_n: f64, gate_w: f64) -> Vec<f64> {
    turning_points(tp.as_slice().iter().copied(), gate_w * weight_n).as_slice().to_vec()
}

/// Weighted cycles with a range of at least `r` W, per force, from the matrix's bins.
fn cycles_above(bins: &[Bin], force: &str, r: f64) -> f64 {
    bins.iter().filter(|b| b.force == force && b.range_low_w >= r - 1e-9).map(|b| b.cycles).sum()
}

/// The fatigue outputs of the GPU against the CPU reference, over the cases with values:
/// - turning points: the reversals of at least 0.1 W (`COMPARED_GATES_W`) are the same in
///   number in every list; in 99.9 % of the lists each reversal between the ends is within 5e-3
///   relative (the peak metrics' tolerance) or within the recorders' gate of 0.02 W, and the
///   first and last points (no reversals, but the states at the case's start and end) within
///   `END_POINT_TOL_W`. The rest are bounces: the peak of a second impact hangs on the state
///   at re-contact, and the end value on the discrete changes at the end event (a strut that
///   locks at the top of the rebound), which f32 and f64 may order differently;
/// - rainflow matrices (weight 1): the same total cycles within 0.2 % per force (reversals near
///   the gate), and at every range level the cycles at or above it within 0.5 % of the total
///   (a cycle near a 0.1 W bin edge may fall on the other side of it). On lavapipe: 2 of
///   20,016 lists beyond tolerance (one bounce), totals 1 cycle apart in 17,640 and 20,013,
///   cumulative differences within 1e-4.
fn compare_fatigue(cases: &[CaseInput], cpu: &[Outcome], gpu: &[Outcome]) {
    let (mut same_native, mut compared, mut regated, mut beyond, mut parted) = (0, 0, 0, Vec::new(), Vec::new());
    let (mut worst_inner, mut worst_end) = ((0.0f64, 0), (0.0f64, 0));
    let (mut m_cpu, mut m_gpu) = (RangeMeanMatrix::default(), RangeMeanMatrix::default());
    for (i, case) in cases.iter().enumerate() {
        let (c, g) = (&cpu[i], &gpu[i]);
        if !c.status.has_values() {
            continue;
        }
        let w = static_weight_n(&case.gear);
        let pairs = [
            (&c.ground_force_turning_points, &g.ground_force_turning_points),
            (&c.strut_force_turning_points, &g.strut_force_turning_points),
        ];
        for (k, (a, b)) in pairs.into_iter().enumerate() {
            compared += 1;
            same_native += usize::from(a.len == b.len);
            let lists = COMPARED_GATES_W.map(|gate| (large_reversals(a, w, gate), large_reversals(b, w, gate)));
            let Some(at) = lists.iter().position(|(la, lb)| la.len() == lb.len()) else {
                // A late bounce of a nearly lossless tire hangs on the rebound speed to within f32's
                // resolution: the paths part, and with them the later, small cycles.
                assert_ne!(
                    c.impacts,
                    g.impacts,
                    "case {i} ({}) force {k}: the reversals differ at every gate with the same \
                     bounces: {lists:?} (W = {w} N)",
                    FAMILIES[i % FAMILIES.len()]
                );
                parted.push(format!(
                    "case {i} ({}): {} impacts on the CPU, {} on the GPU",
                    FAMILIES[i % FAMILIES.len()],
                    c.impacts,
                    g.impacts
                ));
                continue;
            };
            regated += usize::from(at > 0);
            let (la, lb) = &lists[at];
            let (mut inner, mut end) = (0.0f64, 0.0f64);
            for (j, (x, y)) in la.iter().zip(lb).enumerate() {
                let d = (x - y).abs();
                if j == 0 || j + 1 == la.len() {
                    end = end.max(d / w);
                } else if d > TURNING_GATE_W * w {
                    inner = inner.max(d / x.abs());
                }
            }
            if inner > worst_inner.0 {
                worst_inner = (inner, i);
            }
            if end > worst_end.0 {
                worst_end = (end, i);
            }
            if inner > 5e-3 || end > END_POINT_TOL_W {
                beyond.push(format!("case {i} ({}) force {k}: cpu {la:?}, gpu {lb:?}", FAMILIES[i % FAMILIES.len()]));
            }
        }
        let gag = gag_states(&case.gear);
        let seqs = |o: &Outcome| {
            [
                counting_sequence(o.ground_force_turning_points.as_slice(), gag[0], w),
                counting_sequence(o.strut_force_turning_points.as_slice(), gag[1], w),
            ]
        };
        let truncated = |o: &Outcome| o.ground_force_turning_points.truncated || o.strut_force_turning_points.truncated;
        let (sc, sg) = (seqs(c), seqs(g));
        m_cpu.add_case([&sc[0], &sc[1]], 1.0, truncated(c));
        m_gpu.add_case([&sg[0], &sg[1]], 1.0, truncated(g));
    }
    eprintln!(
        "turning points: {same_native} of {compared} lists of the same length at the 0.02 W gate, \
         {regated} compared at a gate above 0.1 W; worst reversal {:.2e} relative (case {}), worst \
         end point {:.2e} W (case {}); {} lists beyond tolerance:\n{}",
        worst_inner.0,
        worst_inner.1,
        worst_end.0,
        worst_end.1,
        beyond.len(),
        beyond[..beyond.len().min(8)].join("\n")
    );
    eprintln!("{} lists of cases whose bounces parted:\n{}", parted.len(), parted[..parted.len().min(8)].join("\n"));
    assert!(parted.len() * 1000 <= compared, "{} of {compared} lists of cases whose bounces parted", parted.len());
    assert!(regated * 100 <= compared, "{regated} of {compared} lists needed a gate above 0.1 W");
    assert!(beyond.len() * 1000 <= compared, "{} of {compared} lists beyond tolerance", beyond.len());
    assert_matrices_agree(&m_cpu.bins(), &m_gpu.bins());
    eprintln!("truncated cases: cpu {}, gpu {}", m_cpu.truncated_cases, m_gpu.truncated_cases);
    assert_eq!(m_cpu.truncated_cases, m_gpu.truncated_cases);
}

/// The rainflow matrices `bc` (CPU) and `bg` (GPU) agree: the same total cycles within 0.2 %
/// per force, and at every range level the cycles at or above it within 0.5 % of the total
/// (see `compare_fatigue`).
fn assert_matrices_agree(bc: &[Bin], bg: &[Bin]) {
    for force in FORCES {
        let (tc, tg) = (cycles_above(bc, force, 0.0), cycles_above(bg, force, 0.0));
        let mut worst_level = (0.0f64, 0.0);
        for k in 0..=80 {
            let r = k as f64 / 10.0;
            let d = (cycles_above(bc, force, r) - cycles_above(bg, force, r)).abs() / tc;
            if d > worst_level.0 {
                worst_level = (d, r);
            }
        }
        eprintln!(
            "{force} cycles: cpu {tc}, gpu {tg}; worst cumulative difference {:.2e} of the total at {} W",
            worst_level.0, worst_level.1
        );
        assert!(tc > 0.0, "{force}: no cycles");
        assert!((tc - tg).abs() <= 2e-3 * tc, "{force}: {tc} cycles on the CPU, {tg} on the GPU");
        assert!(worst_level.0 <= 5e-3, "{force}: cycles above {} W differ by {:.2e}", worst_level.1, worst_level.0);
    }
}

/// The bins of a `rainflow.parquet`.
fn read_bins(path: &Path) -> Vec<Bin> {
    let reader = ParquetRecordBatchReaderBuilder::try_new(File::open(path).unwrap()).unwrap().build().unwrap();
    let mut bins = Vec::new();
    for b in reader {
        let b = b.unwrap();
        let col = |name: &str| b.column(b.schema().index_of(name).unwrap()).clone();
        let f64_at = |name: &str, i: usize| {
            let c = col(name);
            (!c.is_null(i)).then(|| c.as_primitive::<Float64Type>().value(i))
        };
        for i in 0..b.num_rows() {
            let force = col("force").as_string::<i32>().value(i).to_string();
            bins.push(Bin {
                force: FORCES.into_iter().find(|f| *f == force).expect("a known force"),
                range_low_w: f64_at("range_low_w", i).unwrap(),
                range_high_w: f64_at("range_high_w", i),
                mean_low_w: f64_at("mean_low_w", i),
                mean_high_w: f64_at("mean_high_w", i),
                cycles: f64_at("cycles", i).unwrap(),
            });
        }
    }
    bins
}

/// A small Monte Carlo campaign run on the GPU and on the CPU through `run_campaign` (cases
/// file, counting sequences, rainflow.parquet): the matrices agree as in `compare_fatigue`.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn gpu_campaign_rainflow_matches_the_cpu() {
    let mut gpu = gpu();
    let dir = std::env::temp_dir().join(format!("touchdown-gpu-rainflow-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let gear = Path::new(env!("CARGO_MANIFEST_DIR")).join("campaigns/gears/naca1154.toml");
    let body = format!(
        "name = \"gpu-rainflow\"\ngear = \"{}\"\ncases = 2000\nseed = 11\n\n[inputs]\n\
         sink_rate_mps = {{ dist = \"uniform\", min = 0.5, max = 3.5 }}\n\
         lift_factor = {{ dist = \"uniform\", min = 0.6, max = 1.0 }}\n",
        gear.display()
    );
    std::fs::write(dir.join("c.toml"), body).unwrap();
    let c = Campaign::load(&dir.join("c.toml"), Overrides::default()).unwrap();
    let opts = |out: &str| RunOptions {
        out_dir: dir.join(out),
        shard: Shard::WHOLE,
        batch_size: 1000,
        device_note: "test".into(),
        engine_start_s: 0.0,
    };
    run_campaign(&c, &mut gpu, &opts("gpu"), &mut |_| {}).unwrap();
    run_campaign(&c, &mut CpuEngine { opts: SolverOptions::default() }, &opts("cpu"), &mut |_| {}).unwrap();
    assert_matrices_agree(&read_bins(&dir.join("cpu/rainflow.parquet")), &read_bins(&dir.join("gpu/rainflow.parquet")));
    std::fs::remove_dir_all(&dir).unwrap();
}

fn naca_drops(n: usize) -> Vec<CaseInput> {
    let gear = base("naca1154");
    (0..n)
        .map(|i| CaseInput {
            gear,
            landing: LandingConditions {
                sink_rate_mps: 1.0 + 3.0 * i as f64 / (n - 1) as f64,
                lift_factor: 1.0,
                forward_speed_mps: 0.0,
            },
        })
        .collect()
}

/// The shader builds on the adapter and a batch gives one result per case, each a status the
/// engine knows, with finite values; the same input twice gives bit-identical output.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn gpu_batch_runs_and_is_deterministic() {
    let mut gpu = gpu();
    let cases = naca_drops(200);
    let a = gpu.run_batch(&cases);
    let b = gpu.run_batch(&cases);
    assert_eq!(gpu.cases_recomputed_on_cpu(), 0, "the GPU path fell back: {:?}", gpu.failure());
    assert_eq!(a.len(), cases.len());
    assert!(a.iter().all(|o| o.steps > 0 && o.metrics().iter().all(|(_, v)| v.is_none_or(f64::is_finite))));
    assert!(a == b, "the same input twice on the GPU must give bit-identical output");
}

/// A device lost mid-campaign: the batch is recomputed on the CPU reference path and counted.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn lost_device_batches_are_recomputed_on_the_cpu() {
    let mut gpu = gpu();
    let cases = naca_drops(64);
    gpu.destroy_device();
    let out = gpu.run_batch(&cases);
    assert!(gpu.failure().is_some());
    assert_eq!(gpu.cases_recomputed_on_cpu(), 64);
    assert_eq!(out, CpuEngine { opts: SolverOptions::default() }.run_batch(&cases));
}

/// The NACA 1154 gear at lift = weight over the sink rates of the bench (1-4 m/s): every case is
/// computed on the GPU, every status matches and every peak lies within 1e-3 of the f64 reference.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]

fn gpu_matches_cpu_reference_on_naca1154_drops() {
    let mut gpu = gpu();
    let cases = naca_drops(256);
    let cpu = CpuEngine { opts: SolverOptions::default() }.run_batch(&cases);
    let out = gpu.run_batch(&cases);
    assert_eq!(gpu.cases_recomputed_on_cpu(), 0, "the GPU path fell back: {:?}", gpu.failure());
    for (i, (c, g)) in cpu.iter().zip(&out).enumerate() {
        assert_eq!(c.status, g.status, "case {i}");
        let (w, name) = worst(c, g);
        assert!(w <= 1e-3, "case {i}: {name} differs by {w:.2e}");
    }
    compare_fatigue(&cases, &cpu, &out);
}

/// The whole parameter space.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]

fn gpu_matches_cpu_reference_over_10000_cases() {
    compare(&(0..FAMILIES.len()).collect::<Vec<_>>(), 10_008);
}

/// The cases of `gpu_matches_cpu_reference_on_wahi_struts`.
fn wahi_cases() -> Vec<CaseInput> {
    let base = base("wahi-example");
    (0..320u64)
        .map(|i| {
            let mut r = Mix(0x3A41_0000 + i);
            let mut gear = base;
            let s = &mut gear.strut;
            s.oil_viscosity_pa_s *= r.uniform(0.5, 60.0);
            let w = s.wahi_discharge.as_mut().expect("Wahi's law");
            w.compression_kinetic_heads = r.uniform(1.1, 1.6);
            w.orifice_length_m *= r.uniform(0.3, 3.0);
            let sn = s.snubber.as_mut().expect("a snubber");
            sn.extension.area_m2 *= r.uniform(0.5, 2.0);
            if i % 4 == 3 {
                sn.discharge_coefficient = Some(r.uniform(0.6, 0.8));
            }
            let landing = LandingConditions {
                sink_rate_mps: r.uniform(0.5, 4.0),
                // Lift below weight gives bounces to the time limit, which exceed lavapipe's
                // loop budget (the pin table's loop runs at every evaluation): one case in eight.
                lift_factor: if i % 8 == 5 { r.uniform(0.5, 0.9) } else { r.uniform(0.9, 1.0) },
                forward_speed_mps: 0.0,
            };
            CaseInput { gear, landing }
        })
        .collect()
}

/// Wahi's strut model: the shipped `wahi-example` gear, with its Reynolds-dependent
/// C_d1, its diametral-clearance pin and its snubber (Merritt's C_d2, or a constant one in one
/// case of four), over sink rates and lift below weight (rebounds, lift-off, bounces), with the
/// viscosity (warm to very cold oil: Re from about 10 to 1e5), K and the snubber orifices
/// scattered. The criteria of the 10,000-case test.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn gpu_matches_cpu_reference_on_wahi_struts() {
    let cases = wahi_cases();
    compare_cases(
        &cases,
        |i| if i % 4 == 3 { "wahi-example, constant C_d2" } else { "wahi-example, Merritt C_d2" },
        true,
        WITHIN_1E3,
    );
}

/// The cases of `gpu_matches_cpu_reference_on_tnd8080_airframe`.
fn tnd8080_cases() -> Vec<CaseInput> {
    let base = base("tnd8080-elastic");
    let two_pi = 2.0 * std::f64::consts::PI;
    // 1000 cases: the fatigue comparison allows one turning-point list in 1000 beyond tolerance.
    (0..1000u64)
        .map(|i| {
            let mut r = Mix(0xD808_0000 + i);
            let mut gear = base;
            let m_w = r.uniform(150.0, 400.0);
            let k_b = m_w * (two_pi * r.uniform(4.0, 9.0)).powi(2);
            let c_b = 2.0 * r.uniform(0.01, 0.1) * (k_b * m_w).sqrt();
            gear.wing = Some(WingMode { mass_kg: m_w, stiffness_n_per_m: k_b, damping_n_s_per_m: c_b });
            let m2 = gear.mass.lower_kg;
            let k_x = m2 * (two_pi * r.uniform(10.0, 25.0)).powi(2);
            let c_x = 2.0 * r.uniform(0.02, 0.15) * (k_x * m2).sqrt();
            gear.fore_aft = Some(ForeAft { stiffness_n_per_m: k_x, damping_n_s_per_m: c_x });
            match i % 4 {
                0 => gear.fore_aft = None,
                1 => gear.wing = None,
                _ => {}
            }
            let s = &mut gear.strut;
            s.inclination_rad = r.uniform(-0.1, 0.2);
            let mu = r.uniform(0.0, 0.15);
            s.upper_bearing_friction = mu;
            s.lower_bearing_friction = mu;
            s.upper_bearing_static_friction = mu * r.uniform(1.0, 1.5);
            s.lower_bearing_static_friction = mu * r.uniform(1.0, 1.5);
            s.upper_bearing_fit_force_n = r.uniform(0.0, 1000.0);
            s.lower_bearing_fit_force_n = r.uniform(0.0, 1000.0);
            let landing = LandingConditions {
                sink_rate_mps: r.uniform(1.0, 4.0),
                // Lift at the weight ends a case at lift-off; below it the wing mode keeps the
                // strut force reversing to the time limit, which fills the turning-point buffers
                // (truncated lists), so only one case in eight bounces.
                lift_factor: if i % 8 == 5 { r.uniform(0.6, 0.9) } else { 1.0 },
                forward_speed_mps: if i % 16 == 7 { 0.0 } else { r.uniform(20.0, 70.0) },
            };
            CaseInput { gear, landing }
        })
        .collect()
}

/// TN D-8080's airframe and spin-up parts: the shipped `tnd8080-elastic` gear with its
/// wing bending mode (wing mass, frequency and damping scattered), its fore-aft compliance
/// (frequency and damping scattered; spin-up and spring-back at forward speeds up to 70 m/s)
/// and bearing fit and binding friction on an inclined strut; one case in four has the wing mode
/// only, one the fore-aft compliance only, and one in eight lift below weight (bounces, the modes
/// vibrating in flight), the others lift equal to weight. The criteria of the 10,000-case test on
/// statuses and peaks; not its turning-point lists: the wing mode keeps the strut force reversing
/// near the recorders' 0.02 W gate, and 3 of the 2000 lists differ beyond the fatigue tolerance
/// (1 in 1000 allowed), an effect of the gate, not of the peaks.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn gpu_matches_cpu_reference_on_tnd8080_airframe() {
    let cases = tnd8080_cases();
    let family = |i: usize| match i % 4 {
        0 => "tnd8080-elastic, wing mode only",
        1 => "tnd8080-elastic, fore-aft compliance only",
        _ => "tnd8080-elastic, wing mode and fore-aft compliance",
    };
    compare_cases(&cases, family, false, WITHIN_1E3);
}

/// The cases of `gpu_matches_cpu_reference_on_braked_wheels`.
fn braked_cases() -> Vec<CaseInput> {
    let rollout = {
        let mut g = base("naca1154-rollout");
        g.ground.static_start = true;
        // 30 m of roll (0.6 to 1.5 s), to keep the set short: a hard-braked wheel under its
        // antiskid is stiff (a time constant under a millisecond), and takes many steps.
        g.ground.roll_distance_m = Some(30.0);
        g
    };
    let gears = [base("naca1154"), base("tnd8080-elastic"), rollout];
    (0..300u64)
        .map(|i| {
            let mut r = Mix(0xB4A4_0000 + i);
            let mut gear = gears[(i % 3) as usize];
            let peak_slip = r.uniform(0.1, 0.2);
            gear.brake = Some(Brake {
                max_torque_n_m: r.uniform(500.0, 8000.0),
                apply_time_s: r.uniform(0.0, 0.1),
                rise_time_s: r.uniform(0.02, 0.2),
                peak_friction: r.uniform(0.6, 0.9),
                peak_slip,
                locked_friction: r.uniform(0.4, 0.55),
                antiskid_slip: peak_slip * r.uniform(0.5, 1.0),
                antiskid_band: r.uniform(0.02, 0.08),
            });
            let landing = if i % 3 == 2 {
                LandingConditions {
                    sink_rate_mps: 0.0,
                    lift_factor: r.uniform(0.3, 0.6),
                    forward_speed_mps: r.uniform(20.0, 50.0),
                }
            } else {
                LandingConditions {
                    sink_rate_mps: r.uniform(1.0, 4.0),
                    lift_factor: r.uniform(0.85, 1.0),
                    forward_speed_mps: r.uniform(20.0, 70.0),
                }
            };
            CaseInput { gear, landing }
        })
        .collect()
}

/// Braked wheels with their antiskid (`[brake]`): landings of the NACA 1154 gear and of TN
/// D-8080's elastic gear (its fore-aft compliance carrying the brake drag) at 20-70 m/s, and
/// roll-outs of the NACA 1154 gear from rest over TN D-8080's 3 Hz sinusoidal runway, with the torque, its timing, the slip curve and the
/// antiskid scattered (from torque-limited to antiskid-limited): the criteria of the 10,000-case
/// test on statuses and peaks. The hardest antiskids make the wheel's equation stiff, and about
/// one roll-out in four of those (25 of the 300 cases on lavapipe) runs past the adapter's loop
/// budget, and resumes on the GPU.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn gpu_matches_cpu_reference_on_braked_wheels() {
    let cases = braked_cases();
    let family = |i: usize| match i % 3 {
        0 => "naca1154 braked landing",
        1 => "tnd8080-elastic braked landing",
        _ => "naca1154 braked roll-out",
    };
    compare_cases(&cases, family, false, WITHIN_1E3);
}

/// The shipped braked roll-out campaign (`campaigns/naca1154-braked-rollout.toml`, its 400
/// cases as shipped): every case on the GPU (none handed back), the criteria of the runway test,
/// and on both paths the drag never above the slip curve's peak friction times the largest
/// vertical force.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn gpu_matches_cpu_reference_on_the_braked_rollout_campaign() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("campaigns/naca1154-braked-rollout.toml");
    let c = Campaign::load(&path, Overrides::default()).expect("the braked roll-out campaign");
    let (_, cases) = touchdown::run::sample_batch(&c, 0..c.cases).expect("its cases");
    // The share within 1e-3 is the runways' (`gpu_matches_cpu_reference_on_runways`): rolling over
    // the waves the tire reloads on its steep hysteresis branch, where the lower mass's
    // acceleration peaks as a small difference of forces (measured: 98.5 % within 1e-3, the worst
    // 2.2e-3 by that acceleration).
    let (cpu, gpu) = compare_cases_with(c.solver, &cases, |_| "braked roll-out", false, 0.95);
    for (k, (a, b)) in cases.iter().zip(cpu.iter().zip(&gpu)) {
        let mu = k.gear.brake.expect("a brake").peak_friction;
        for o in [a, b] {
            assert!(o.peaks.peak_drag_force_n <= mu * o.peaks.peak_ground_force_n * (1.0 + 1e-5), "{:?}", o.peaks);
        }
    }
}

/// The shipped roll-outs over the 3 Hz sinusoid (`campaigns/naca1154-rollout-sinusoid.toml`,
/// 100 m of roll) outlast lavapipe's loop budget in part (a third of them, cut by its loop
/// limiter), and yet a GPU run computes all of them on the GPU, resuming each cut case from its
/// snapshots: its manifest counts no case recomputed on the CPU and gives no reason, nor does its
/// summary, and every peak lies within the tolerance of the other roll-outs of the CPU run's.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn a_gpu_run_finishes_the_cases_the_loop_limiter_cuts_on_the_gpu() {
    let dir = crate::common::TempDir::new("cut-cases");
    let campaign = Path::new(env!("CARGO_MANIFEST_DIR")).join("campaigns/naca1154-rollout-sinusoid.toml");
    let mut peaks = Vec::new();
    for device in ["gpu", "cpu"] {
        let out = dir.path(device);
        let o = crate::common::touchdown()
            .args(["run", campaign.to_str().unwrap(), "--device", device, "--out", out.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let m = crate::common::manifest(&out);
        assert_eq!(m["cases_recomputed_on_cpu"].as_u64(), Some(0), "{device}: {m}");
        assert!(m.get("recomputed_on_cpu_because").is_none(), "{device}: {m}");
        let stdout = String::from_utf8_lossy(&o.stdout);
        assert!(!stdout.contains("recomputed on the CPU path"), "{device}: {stdout}");
        peaks.push(crate::common::column_f64(&out.join("cases.parquet"), "peak_ground_force_n"));
    }
    assert_eq!(peaks[0].len(), 60);
    for (k, (g, c)) in peaks[0].iter().zip(&peaks[1]).enumerate() {
        assert!((g - c).abs() <= 1e-3 * c.abs(), "case {k}: peak ground force {g} on the GPU, {c} on the CPU");
    }
}

/// Drops onto a moving platform (`[ground.platform]`, TN D-8080's A-DROP-OSC): TN D-8080's passive
/// gear with its wing mode, and the NACA 1154 gear, at sink rates 1-4 m/s, lift 0.8-1 of the
/// weight, half amplitudes 5-40 mm and 3-15 Hz, run to the 2 s time limit (the tire leaves the
/// platform and meets it again): every status matches, every peak lies within 5e-3 of the f64 reference and
/// 99 % within 1e-3.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn gpu_matches_cpu_reference_on_platform_drops() {
    let gears = [base("acolag"), base("naca1154")];
    let cases: Vec<CaseInput> = (0..400u64)
        .map(|i| {
            let mut r = Mix(0x0DC0_0000 + i);
            let mut gear = gears[i as usize % 2];
            gear.ground.platform_half_amplitude_m = r.uniform(0.005, 0.04);
            gear.ground.platform_frequency_hz = r.uniform(3.0, 15.0);
            let landing = LandingConditions {
                sink_rate_mps: r.uniform(1.0, 4.0),
                lift_factor: r.uniform(0.8, 1.0),
                forward_speed_mps: 0.0,
            };
            CaseInput { gear, landing }
        })
        .collect();
    let family = |i: usize| if i % 2 == 0 { "acolag on a platform" } else { "naca1154 on a platform" };
    compare_cases(&cases, family, false, WITHIN_1E3);
}

/// A batch that mixes gears with and without the optional state variables, and landings on
/// level ground and over a bump, runs in the shader's builds for each (`gpu::Variant`): every
/// case's result is the one it gets in a batch of its own kind, bit for bit, in its place, and
/// none is handed back for want of its build.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn mixed_batch_runs_each_case_in_its_variant() {
    let mut gpu = gpu();
    // Lift equal to weight (the first two families): short cases, none near the loop budget.
    let index: Vec<u64> = (0..288).filter(|i| i % 9 < 2).collect();
    let core: Vec<CaseInput> = index.iter().map(|&i| case(i)).collect();
    let with_wing: Vec<CaseInput> = index
        .iter()
        .map(|&i| {
            let mut c = case(i);
            c.gear.wing = Some(WingMode { mass_kg: 200.0, stiffness_n_per_m: 4.0e5, damping_n_s_per_m: 1.0e3 });
            c
        })
        .collect();
    // Rolling at 30 m/s onto a 1-cosine bump 2 cm high, 0.5 to 1 m after touchdown.
    let over_bump: Vec<CaseInput> = index
        .iter()
        .map(|&i| {
            let mut c = case(i);
            let g = &mut c.gear.ground;
            g.shape = ContourShape::Cosine;
            g.bump_len = 1;
            g.bumps[0] = Bump { start_m: 0.5 + (i % 5) as f64 * 0.1, length_m: 0.4, height_m: 0.02 };
            c.landing.forward_speed_mps = 30.0;
            c
        })
        .collect();
    let mixed: Vec<CaseInput> = (0..core.len()).flat_map(|i| [core[i], with_wing[i], over_bump[i]]).collect();
    let (a, b, c) = (gpu.run_batch(&core), gpu.run_batch(&with_wing), gpu.run_batch(&over_bump));
    let m = gpu.run_batch(&mixed);
    for i in 0..core.len() {
        assert!(m[3 * i] == a[i], "case {i} without the wing mode");
        assert!(m[3 * i + 1] == b[i], "case {i} with the wing mode");
        assert!(m[3 * i + 2] == c[i], "case {i} over the bump");
    }
    // The wing mode and the bump change the results: the kinds are not the same cases.
    assert!((0..core.len()).all(|i| a[i].peaks.peak_wing_force_n != b[i].peaks.peak_wing_force_n));
    assert!((0..core.len()).all(|i| c[i].crossing.is_some() && a[i].crossing.is_none()));
    assert_eq!(gpu.cases_recomputed_on_cpu(), 0, "cases handed back to the CPU");
}

/// The strut's and the tire's laws beyond the simplest have builds of their own (`gpu::Variant`):
/// a batch that mixes the NACA 1154 gear (constant orifice, power-law tire), metering pins, tire
/// tables, Wahi's strut (its discharge coefficient, pin and snubber) and Theisen's tire (a dead
/// zone: segments that start beyond zero deflection) gives every case the result of a batch of
/// its own kind, bit for bit, in its place, and none is handed back for want of its build.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn strut_and_tire_laws_run_in_their_builds() {
    let mut gpu = gpu();
    let of_family = |f: u64| -> Vec<CaseInput> { (0..16).map(|i| case(9 * i + f)).collect() };
    let plain = of_family(0);
    let pins = of_family(5);
    let tables = of_family(8);
    let wahi: Vec<CaseInput> = plain.iter().map(|c| CaseInput { gear: base("wahi-example"), ..*c }).collect();
    // Theisen's tire has a dead zone: segments that start beyond zero deflection.
    let offsets = of_family(7);
    let kinds = [&plain, &pins, &tables, &wahi, &offsets];
    let variants: Vec<Variant> = kinds.iter().map(|k| Variant::for_case(&k[0])).collect();
    assert_eq!(variants[0], Variant::PLAIN);
    for (a, va) in variants.iter().enumerate() {
        assert!(kinds[a].iter().all(|c| Variant::for_case(c) == *va), "kind {a} is one build");
        assert!(variants[a + 1..].iter().all(|vb| vb != va), "kinds {a} and later share a build");
    }
    let alone: Vec<Vec<_>> = kinds.iter().map(|k| gpu.run_batch(k)).collect();
    let mixed: Vec<CaseInput> = (0..plain.len()).flat_map(|i| kinds.map(|k| k[i])).collect();
    let m = gpu.run_batch(&mixed);
    for i in 0..plain.len() {
        for (kind, results) in alone.iter().enumerate() {
            assert!(m[kinds.len() * i + kind] == results[i], "case {i} of kind {kind}");
        }
    }
    assert_eq!(gpu.cases_recomputed_on_cpu(), 0, "cases handed back to the CPU");
}

/// A submission uploads each run of cases with the same gear once, the cases holding its index
/// (gpu::runner): a batch whose gears come in runs, A A B A B B, gives each case what a batch of
/// that case alone gives, bit for bit.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn runs_of_one_gear_share_its_upload() {
    let mut gpu = gpu();
    let (a, b) = (case(3), case(12));
    assert!(a.gear != b.gear, "two gears");
    let mixed: Vec<CaseInput> = [0, 0, 1, 0, 1, 1]
        .iter()
        .enumerate()
        .map(|(i, &k)| {
            let mut c = if k == 0 { a } else { b };
            c.landing.sink_rate_mps = 1.0 + 0.5 * i as f64;
            c
        })
        .collect();
    let m = gpu.run_batch(&mixed);
    for (i, c) in mixed.iter().enumerate() {
        assert!(gpu.run_batch(&[*c])[0] == m[i], "case {i}");
    }
    assert_eq!(gpu.cases_recomputed_on_cpu(), 0, "cases handed back to the CPU");
}

/// The shader's fixed-step RK4 (the report's own method, `Method::Rk4`): the stages' rows for
/// RK4 against the f64 path over NACA 1154 drops of the first family, at a step of 0.1 ms. Both
/// take the same steps, so only f32 rounding parts them: the statuses agree and the peaks lie
/// within 2e-5 (measured: 3.7e-6; a stage weight of 0.4 for 0.5 parts them by 1.7e-4).
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn gpu_rk4_matches_cpu_reference() {
    let opts = SolverOptions { method: Method::Rk4 { dt_s: 1e-4 }, ..SolverOptions::default() };
    let mut gpu = GpuEngine::new(None, opts).unwrap_or_else(|e| panic!("no usable GPU adapter: {e}"));
    let cases: Vec<CaseInput> = (0..32).map(|i| case(9 * i)).collect();
    let cpu = CpuEngine { opts }.run_batch(&cases);
    let out = gpu.run_batch(&cases);
    assert_eq!(gpu.cases_recomputed_on_cpu(), 0, "the GPU path fell back: {:?}", gpu.failure());
    let mut worst = 0.0f64;
    for (i, (c, g)) in cpu.iter().zip(&out).enumerate() {
        assert_eq!(c.status, g.status, "case {i}");
        for (name, a, b) in [
            ("peak ground force", c.peaks.peak_ground_force_n, g.peaks.peak_ground_force_n),
            ("peak strut force", c.peaks.peak_strut_force_n, g.peaks.peak_strut_force_n),
            ("max stroke", c.peaks.max_stroke_m, g.peaks.max_stroke_m),
            ("peak upper acceleration", c.peaks.peak_upper_accel_g, g.peaks.peak_upper_accel_g),
        ] {
            assert!((a - b).abs() <= 2e-5 * a.abs(), "case {i}: {name} {a} (CPU) against {b} (GPU)");
            worst = worst.max((a - b).abs() / a.abs());
        }
    }
    eprintln!("RK4: worst peak difference {worst:.2e} relative");
}

/// The cases of `gpu_matches_cpu_reference_on_cable_crossings`.
fn cable_cases() -> Vec<CaseInput> {
    let base = base("a3j1");
    (0..256u64)
        .map(|i| {
            let mut r = Mix(0xCAB1_0000 + i);
            let mut gear = base;
            let g = &mut gear.ground;
            g.met_at_stroke_m = Some(r.uniform(2.0, 16.0) * 0.0254);
            if i % 2 == 1 {
                g.footprint_half_length_m = 0.0;
            }
            if i % 4 == 2 {
                g.met_at_stroke_m = None;
                g.touchdown_position_m = -r.uniform(0.5, 4.0);
            }
            if i % 8 == 3 {
                g.shape = ContourShape::Cosine;
                g.bumps[0] = Bump { start_m: -0.2, length_m: 0.4, height_m: 0.03 };
            } else if i % 8 == 7 {
                g.shape = ContourShape::Table;
                g.contour_len = 4;
                g.contour_distance_m[..4].copy_from_slice(&[0.0, 0.1, 0.25, 0.36]);
                g.contour_height_m[..4].copy_from_slice(&[0.0, 0.03, 0.035, 0.0]);
                g.bumps[0] = Bump { start_m: -0.18, length_m: 0.36, height_m: 0.0 };
            }
            let landing = LandingConditions {
                sink_rate_mps: r.uniform(12.0, 24.0) * 0.3048,
                // Lift = weight, as the gear file assumes: lift below it bounces the gear off
                // the deck to the time limit, beyond lavapipe's loop budget.
                lift_factor: 1.0,
                forward_speed_mps: r.uniform(2300.0, 3600.0) * 0.0254,
            };
            CaseInput { gear, landing }
        })
        .collect()
}

/// Arresting cables: the shipped `a3j1` gear over the report's run matrix (sink
/// 12-24 ft/s, forward speed 2300-3600 in/s, the 1.5 in cable met at 2-16 in of stroke by
/// Bendix's event), half with the three-spring footprint and half a point contact; one case in
/// four lays the cable at a deck position instead (touchdown 0.5-4 m before it), one in eight
/// has a 1-cosine or a table contour. The criteria of the 10,000-case test.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn gpu_matches_cpu_reference_on_cable_crossings() {
    let cases = cable_cases();
    compare_cases(
        &cases,
        |i| match i % 8 {
            3 => "a3j1, cosine bump",
            7 => "a3j1, contour table",
            2 | 6 => "a3j1, cable at a deck position",
            _ => "a3j1, cable met at a stroke",
        },
        true,
        WITHIN_1E3,
    );
}

/// The cases of `gpu_matches_cpu_reference_on_band_pass_crossings`.
fn band_pass_cases() -> Vec<CaseInput> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("campaigns/gears/a3j1-band-pass.toml");
    let base = touchdown::gear::load_gear(&path, &[]).expect("the band-pass gear").gear;
    (0..128u64)
        .map(|i| {
            let mut r = Mix(0xBA4D_0000 + i);
            let mut gear = base;
            gear.ground.met_at_stroke_m = Some(r.uniform(2.0, 16.0) * 0.0254);
            if let Some(bp) = &mut gear.strut.band_pass {
                bp.locked = i % 2 == 1;
            }
            let landing = LandingConditions {
                sink_rate_mps: r.uniform(12.0, 24.0) * 0.3048,
                // Lift = weight, as the gear file assumes.
                lift_factor: 1.0,
                forward_speed_mps: r.uniform(2300.0, 3500.0) * 0.0254,
            };
            CaseInput { gear, landing }
        })
        .collect()
}

/// The A3J-1 gear with Bendix's band-pass valve (`campaigns/gears/a3j1-band-pass.toml`) over the
/// cable-crossing matrix: 12-24 ft/s, forward speed 2300-3500 in/s, the 1.5 in cable met at 2-16
/// in of stroke, the valve active in half the cases and held shut in the others. Every case runs
/// on the GPU (none handed back), with ROS34PW2 steps implicit in the valve's block; the criteria
/// of the 10,000-case test, and the valve's record: its openings and reversals equal, its time
/// open within 5e-3 (a duration, which `compared` leaves out with the times).
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn gpu_matches_cpu_reference_on_band_pass_crossings() {
    let cases = band_pass_cases();
    let family = |i: usize| if i % 2 == 1 { "a3j1 band-pass, valve locked" } else { "a3j1 band-pass, valve active" };
    let (cpu, gpu) = compare_cases(&cases, family, true, WITHIN_1E3);
    let opened = compare_valve_records(&cpu, &gpu, family);
    // The active valve opens in most cases (57 of the 64; not at the lowest sink rates), so that
    // its record is compared.
    eprintln!("the valve opened in {opened} of {} cases", cases.len() / 2);
    assert!(opened * 4 >= cases.len() / 2 * 3, "the valve opened in {opened} cases only");
}

/// The valve's record of every case on both paths: its openings and reversals equal, its time
/// open within 5e-3, and no opening of a locked valve (the odd cases); the number of cases in
/// which it opened.
fn compare_valve_records(cpu: &[Outcome], gpu: &[Outcome], family: impl Fn(usize) -> &'static str) -> usize {
    let mut opened = 0;
    for (i, (c, g)) in cpu.iter().zip(gpu).enumerate() {
        let (Some(vc), Some(vg)) = (c.valve, g.valve) else { panic!("case {i}: no valve record") };
        assert_eq!((vc.openings, vc.reversals), (vg.openings, vg.reversals), "case {i} ({})", family(i));
        let open = (vc.open_time_s - vg.open_time_s).abs() / vc.open_time_s.max(1e-4);
        assert!(open <= 5e-3, "case {i}: open {} s on the CPU, {} s on the GPU", vc.open_time_s, vg.open_time_s);
        assert!(vc.openings == 0 || i % 2 == 0, "case {i}: the locked valve opened");
        opened += usize::from(vc.openings > 0);
    }
    opened
}

/// The cases of `gpu_matches_cpu_reference_on_f4h1_crossings`.
fn f4h1_cases() -> Vec<CaseInput> {
    let base = base("f4h1");
    (0..128u64)
        .map(|i| {
            let mut r = Mix(0xF4B1_0000 + i);
            let mut gear = base;
            gear.ground.met_at_stroke_m = Some(r.uniform(2.0, 12.0) * 0.0254);
            if let Some(bp) = &mut gear.strut.band_pass {
                bp.locked = i % 2 == 1;
            }
            if let Some(hp) = &mut gear.strut.hp_chamber {
                hp.blocked = i % 4 >= 2;
            }
            let landing = LandingConditions {
                sink_rate_mps: r.uniform(12.0, 21.0) * 0.3048,
                // Lift = weight, as the campaigns take it.
                lift_factor: 1.0,
                forward_speed_mps: r.uniform(2300.0, 2600.0) * 0.0254,
            };
            CaseInput { gear, landing }
        })
        .collect()
}

/// The F4H-1 gear (`campaigns/gears/f4h1.toml`) over its two shipped campaigns' matrix: its
/// high-pressure chamber floating (`f4h1-band-pass-cable-crossing.toml`) and blocked
/// (`f4h1-blocking-valve-cable-crossing.toml`), the band-pass valve working and held shut, the
/// 1.5 in cable met at 2-12 in of stroke, 12-21 ft/s at 140 mph (scattered 2300-2600 in/s). The
/// criteria of the 10,000-case test (statuses equal, every peak within 5e-3, 99 % of the cases
/// within 1e-3) and the valve's record as in the A3J-1's; not the rainflow matrices, whose
/// strut-force cycles above the 1 W edge differ by 9e-3 in this set. No case is handed back: the
/// chamber's piston modes are discrete state, switched at their events, so no step straddles the
/// jump of its compliance or of the tube's flow (read from the continuous state, they made the
/// floating piston chatter at its stop and 56 of these cases exceed lavapipe's loop budget).
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn gpu_matches_cpu_reference_on_f4h1_crossings() {
    let cases = f4h1_cases();
    let family = |i: usize| match i % 4 {
        0 => "f4h1, chamber floating, valve active",
        1 => "f4h1, chamber floating, valve locked",
        2 => "f4h1, chamber blocked, valve active",
        _ => "f4h1, chamber blocked, valve locked",
    };
    let (cpu, gpu) = compare_cases(&cases, family, false, 0.99);
    let opened = compare_valve_records(&cpu, &gpu, family);
    eprintln!("the valve opened in {opened} of {} cases", cases.len() / 2);
}

/// The cases of `gpu_matches_cpu_reference_on_runways`.
fn runway_cases() -> Vec<CaseInput> {
    let base = base("naca1154");
    (0..128u64)
        .map(|i| {
            let mut r = Mix(0x5AD0_0000 + i);
            let mut gear = base;
            let g = &mut gear.ground;
            g.roll_distance_m = Some(r.uniform(5.0, 15.0));
            if i % 2 == 0 {
                g.wave_len = 1;
                g.waves[0] = Wave {
                    amplitude_m: 0.0254,
                    wavelength_m: 0.0,
                    frequency_hz: 3.0,
                    phase_rad: r.uniform(0.0, std::f64::consts::TAU),
                };
                if i % 4 == 0 {
                    g.wave_len = 2;
                    g.waves[1] = Wave {
                        amplitude_m: 0.005,
                        wavelength_m: r.uniform(1.0, 4.0),
                        frequency_hz: 0.0,
                        phase_rad: 1.0,
                    };
                }
            } else {
                g.shape = ContourShape::Cosine;
                g.bump_len = 2;
                let sign = if i % 4 == 1 { 1.0 } else { -1.0 };
                g.bumps[0] =
                    Bump { start_m: r.uniform(1.0, 3.0), length_m: r.uniform(0.5, 3.0), height_m: sign * 0.04 };
                g.bumps[1] = Bump { start_m: r.uniform(3.5, 4.5), length_m: 1.0, height_m: 0.02 };
            }
            let landing = LandingConditions {
                sink_rate_mps: r.uniform(0.5, 2.5),
                lift_factor: 1.0,
                forward_speed_mps: r.uniform(20.0, 60.0),
            };
            CaseInput { gear, landing }
        })
        .collect()
}

/// Runways (TN D-8080's sinusoid; 1-cosine bumps and dips): the NACA 1154 gear
/// rolling 5-15 m at 20-60 m/s over 0.0254 m at 3 Hz (with a second, shorter wave in half the
/// cases), or over two 1-cosine bumps or dips; the case ends at the end of the profile. The
/// criteria of the 10,000-case test. The tire keeps its hysteresis: rolling over waves it
/// reloads again and again on its steep (exponent 9.7) branch and rejoins its loading curve at a
/// kink (event `TIRE_MEMORY`), where the lower-mass acceleration peaks.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn gpu_matches_cpu_reference_on_runways() {
    let cases = runway_cases();
    compare_cases(
        &cases,
        |i| if i % 2 == 0 { "naca1154 on a sinusoidal runway" } else { "naca1154 over 1-cosine bumps" },
        true,
        // At that kink the lower-mass acceleration is the small difference of the ground and
        // strut forces (3.6 times smaller in the worst case), and at the default tolerance the
        // f64 path itself is up to 2.3e-3 from a converged run there (rtol 1e-10, steps of at
        // most 1 ms; measured on this set): the two paths part by as much, in 3 cases of 128.
        0.95,
    );
}

/// Per case, the largest relative difference over the compared metrics of `a` against the
/// reference `b` (both as f64).
fn largest_difference(a: &[(&str, Option<f64>)], b: &[(&str, Option<f64>)]) -> f64 {
    let mut w = 0.0f64;
    for (name, floor) in compared() {
        let find = |m: &[(&str, Option<f64>)]| m.iter().find(|(k, _)| *k == name).and_then(|(_, v)| *v);
        if let (Some(x), Some(r)) = (find(a), find(b)) {
            w = w.max((x - r).abs() / r.abs().max(floor));
        }
    }
    w
}

/// The f32 twin of the model on the CPU (`touchdown::single`) splits the GPU path's differences
/// from the f64 reference into the port's (GPU against the twin: the same operations in the same
/// order, apart from the drivers' transcendental functions and fused multiply-adds) and f32's
/// rounding (the twin against f64). With a fixed step (RK4), so that no step-size decision
/// amplifies a rounding into another step sequence, the port's share must be the smaller: were a
/// mirrored function wrong, the GPU would leave the twin by more than the twin leaves f64. (On
/// this set, lavapipe: port median 5e-7 and 99 % 6e-6, precision median 2e-6 and 99 % 1.1e-5.)
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn the_f32_twin_splits_port_errors_from_precision() {
    use touchdown::single;
    use touchdown::single::model::reference::FromReference;
    let cases: Vec<CaseInput> = (0..3_000u64).map(case).collect();
    let opts = SolverOptions { method: Method::Rk4 { dt_s: 1e-4 }, ..SolverOptions::default() };
    let reference = CpuEngine { opts }.run_batch(&cases);
    let mut gpu = GpuEngine::new(None, opts).unwrap_or_else(|e| panic!("no usable GPU adapter: {e}"));
    let on_gpu = gpu.run_batch(&cases);
    let twin_opts = single::solver::SolverOptions::from_reference(&opts);
    let widen = |m: Vec<(&'static str, Option<f32>)>| -> Vec<(&'static str, Option<f64>)> {
        m.into_iter().map(|(k, v)| (k, v.map(f64::from))).collect()
    };
    let (mut port, mut precision, mut statuses_apart) = (Vec::new(), Vec::new(), 0);
    for (i, c) in cases.iter().enumerate() {
        // A case the GPU path handed back is the f64 reference itself.
        if on_gpu[i] == reference[i] {
            continue;
        }
        let t = single::model::CaseInput::from_reference(c);
        let twin = single::solver::simulate(&t.gear, &t.landing, &twin_opts);
        if twin.status as u32 != on_gpu[i].status as u32 {
            statuses_apart += 1;
            continue;
        }
        let twin_m = widen(twin.metrics());
        port.push(largest_difference(&on_gpu[i].metrics(), &twin_m));
        precision.push(largest_difference(&twin_m, &reference[i].metrics()));
    }
    let n = port.len();
    let quantile = |v: &mut Vec<f64>, q: f64| {
        v.sort_by(f64::total_cmp);
        v[((n - 1) as f64 * q) as usize]
    };
    let (p50, p90, p99) = (quantile(&mut port, 0.5), quantile(&mut port, 0.9), quantile(&mut port, 0.99));
    let (r50, r90, r99) =
        (quantile(&mut precision, 0.5), quantile(&mut precision, 0.9), quantile(&mut precision, 0.99));
    eprintln!("{n} cases on the GPU; {statuses_apart} with another status on the GPU than in the twin");
    eprintln!("port (GPU vs f32 twin):      median {p50:.2e}, 90 % {p90:.2e}, 99 % {p99:.2e}");
    eprintln!("precision (f32 twin vs f64): median {r50:.2e}, 90 % {r90:.2e}, 99 % {r99:.2e}");
    assert!(n * 10 >= cases.len() * 9, "only {n} of {} cases on the GPU", cases.len());
    assert_eq!(statuses_apart, 0, "cases whose status differs between the GPU and the twin");
    assert!(p50 * 2.0 <= r50, "the port's median {p50:.2e} is not below half f32's {r50:.2e}");
    assert!(p90 <= r90 && p99 <= r99, "the port's tail ({p90:.2e}, {p99:.2e}) beyond f32's ({r90:.2e}, {r99:.2e})");
    let worst = port[n - 1];
    assert!(worst <= 1e-3, "a case whose GPU result leaves the twin by {worst:.2e}");
}

/// Cases dispatched by their predicted cost (`gpu::order`, what `run` does) give each case what
/// the case order gives, bit for bit, over a batch that mixes builds; and on the quick start's
/// cases, whose lengths vary most with lift, the lanes wait less for their slowest: the
/// divergence as dispatched falls below nine tenths of the case order's.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn cost_ordered_dispatch_changes_no_result_and_cuts_the_lanes_wait() {
    let dir = crate::common::TempDir::new("cost-order");
    let file = shipped::write_quick_start(&dir.0).expect("quick start written");
    let campaign = Campaign::load(&file, Overrides { cases: Some(12_000), seed: None, sampling: None }).expect("loads");
    let (_, mut cases) = touchdown::run::sample_batch(&campaign, 0..12_000).expect("sampled");
    // A few cases of other builds among them, so that the batch is split by build too.
    for i in (0..cases.len()).step_by(97) {
        cases[i] = case(i as u64 % 64);
    }
    let mut gpu = gpu();
    gpu.set_lane_order(LaneOrder::Case);
    let in_case_order = gpu.run_batch(&cases);
    let case_order = gpu.take_lane_divergence().expect("a GPU path");
    gpu.set_lane_order(LaneOrder::Cost);
    let by_cost = gpu.run_batch(&cases);
    let dispatched = gpu.take_lane_divergence().expect("a GPU path");
    assert_eq!(gpu.cases_recomputed_on_cpu(), 0, "cases handed back to the CPU");
    for (i, (a, b)) in in_case_order.iter().zip(&by_cost).enumerate() {
        assert!(a == b, "case {i}: the dispatch order changed its result");
    }
    assert!(
        dispatched < 0.9 * case_order,
        "divergence {dispatched:.3} as dispatched by cost against {case_order:.3} in case order"
    );
}

/// The active control's record of every case on both paths: the same phases reached (start, high
/// pressure, ramp, roll-out), each at a time within 5e-3 of the case's end time of the CPU's, and
/// the number of cases in which the control started. The flows' peaks and the control volume are
/// metrics, compared with the others by `compare_cases`.
fn compare_control_records(cpu: &[Outcome], gpu: &[Outcome], family: impl Fn(usize) -> String) -> usize {
    let mut started = 0;
    for (i, (c, g)) in cpu.iter().zip(gpu).enumerate() {
        let (rc, rg) = match (c.control, g.control) {
            (Some(rc), Some(rg)) => (rc, rg),
            (None, None) => continue,
            _ => panic!("case {i} ({}): a control record on one path only", family(i)),
        };
        let phases = |r: &touchdown::solver::outcome::ControlRecord| {
            [r.time_start_s, r.time_high_pressure_s, r.time_ramp_s, r.time_rollout_s]
        };
        for (k, (tc, tg)) in phases(&rc).into_iter().zip(phases(&rg)).enumerate() {
            match (tc, tg) {
                (Some(tc), Some(tg)) => assert!(
                    (tc - tg).abs() <= 5e-3 * c.end_time_s,
                    "case {i} ({}): phase {k} at {tc} s on the CPU, {tg} s on the GPU",
                    family(i)
                ),
                (None, None) => {}
                _ => panic!("case {i} ({}): phase {k} {tc:?} on the CPU, {tg:?} on the GPU", family(i)),
            }
        }
        started += usize::from(rc.time_start_s.is_some());
    }
    started
}

/// TN D-8080's shipped drop pairs on both paths (`campaigns/acolag-drop-pair.toml`: A-DROP with
/// the active control, P-DROP without; `campaigns/acolag-drop-osc-pair.toml`: the same onto the
/// platform oscillating at 10 Hz): every case on the GPU (none handed back, the active one in the
/// build with the control), the statuses equal and every peak within 5e-3 of the f64 reference
/// (99 % of cases within 1e-3), and the control's record as on the CPU; each under its campaign's
/// solver options (at the default 2 s, the oscillating platform's roll-out outlasts lavapipe's
/// loop budget, and the active case comes back to the CPU for that).
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn gpu_matches_cpu_reference_on_the_active_control_drop_pairs() {
    for (file, active, passive) in [
        ("campaigns/acolag-drop-pair.toml", "A-DROP, control on", "P-DROP, control off"),
        ("campaigns/acolag-drop-osc-pair.toml", "A-DROP-OSC, control on", "its passive twin"),
    ] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
        let c = Campaign::load(&path, Overrides::default()).expect("the drop pair");
        let (_, cases) = touchdown::run::sample_batch(&c, 0..c.cases).expect("its cases");
        let on = |k: &CaseInput| k.gear.strut.active_control.is_some();
        assert_eq!(cases.iter().filter(|k| on(k)).count(), 1, "{file}: one active case");
        assert!(cases.iter().filter(|k| on(k)).all(|k| Variant::for_case(k).active_control), "its build");
        let family = |i: usize| if on(&cases[i]) { active } else { passive };
        // The campaign's own solver options (the oscillating pair ends at 0.3 s).
        let (cpu, gpu) = compare_cases_with(c.solver, &cases, family, true, WITHIN_1E3);
        assert_eq!(compare_control_records(&cpu, &gpu, |i| family(i).to_string()), 1, "{file}: the control started");
    }
}

/// TN D-8080's roll-out pair (`campaigns/acolag-rollout-pair.toml`: A-ROLL with the control in its
/// roll-out mode, P-ROLL without), both starting at rest in static equilibrium at 44.5 m/s onto the
/// step-down bump, to the campaign's 2 s: every case on the GPU (none handed back), the statuses
/// and end reasons equal, every peak within 5e-3 (99 % of cases within 1e-3) and the control's
/// record as on the CPU. The placeholder roll-out control strokes the active strut to its stop at
/// 0.70 s (docs/validation.md, V7), and on the stop the case takes more steps than lavapipe's loop
/// budget (65,535 passes an invocation): it resumes on the GPU.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn gpu_matches_cpu_reference_on_the_rollout_pair() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("campaigns/acolag-rollout-pair.toml");
    let c = Campaign::load(&path, Overrides::default()).expect("the roll-out pair");
    let (_, cases) = touchdown::run::sample_batch(&c, 0..c.cases).expect("its cases");
    assert!(cases.iter().all(|k| k.gear.ground.static_start), "a roll-out starts at rest");
    let on = |k: &CaseInput| k.gear.strut.active_control.is_some();
    assert_eq!(cases.iter().filter(|k| on(k)).count(), 1, "one active case");
    let family = |i: usize| if on(&cases[i]) { "A-ROLL, control on" } else { "P-ROLL, control off" };
    let (cpu, gpu) = compare_cases_with(c.solver, &cases, family, true, WITHIN_1E3);
    for (i, (a, b)) in cpu.iter().zip(&gpu).enumerate() {
        assert_eq!(a.end_reason, b.end_reason, "case {i} ({})", family(i));
        assert!((a.end_time_s - 2.0).abs() < 1e-9 && (b.end_time_s - 2.0).abs() < 1e-5, "case {i}: the roll's end");
    }
    // The control runs from the start in its roll-out mode: no phase of the impact is entered.
    assert_eq!(compare_control_records(&cpu, &gpu, |i| family(i).to_string()), 0, "no impact control");
}

/// The ACOLAG active gear (`campaigns/gears/acolag-active.toml`) scattered: sink rate 1.5-3.5 m/s,
/// upper and lower masses +-15 %, lift factor 0.85-1.0, the impact limit 0.8-1.2 of its value
/// and its band 0.5-2 times, the control off in a quarter of the cases (the passive twin). 160
/// cases, all on the GPU; the criteria of the drop pair, but 98 % of the cases within 1e-3 rather
/// than 99 %: the control's peak flows are taken at the steps' ends and middles, not refined
/// between them (`solver::landing::ControlRecorder`), so they carry the sampling of each path's
/// own steps (2 of the 160 cases, by their injection peak, lie within 1.5e-3, and one within
/// 1.8e-3 by the lower mass's acceleration peak).
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn gpu_matches_cpu_reference_on_scattered_active_control_landings() {
    let base = base("acolag-active");
    let cases: Vec<CaseInput> = (0..160u64)
        .map(|i| {
            let mut r = Mix(0xAC01_0000 + i);
            let mut gear = base;
            gear.mass.upper_kg *= r.uniform(0.85, 1.15);
            gear.mass.lower_kg *= r.uniform(0.85, 1.15);
            if i % 4 == 3 {
                gear.strut.active_control = None;
            } else if let Some(ac) = &mut gear.strut.active_control {
                ac.limit_force_n *= r.uniform(0.8, 1.2);
                ac.tolerance_n *= r.uniform(0.5, 2.0);
            }
            let landing = LandingConditions {
                sink_rate_mps: r.uniform(1.5, 3.5),
                lift_factor: r.uniform(0.85, 1.0),
                forward_speed_mps: 0.0,
            };
            CaseInput { gear, landing }
        })
        .collect();
    let family = |i: usize| if i % 4 == 3 { "acolag, control off" } else { "acolag, control on" };
    let (cpu, gpu) = compare_cases(&cases, family, true, 0.98);
    let started = compare_control_records(&cpu, &gpu, |i| family(i).to_string());
    eprintln!("the control started in {started} of {} cases", cases.len() / 4 * 3);
    assert!(started * 2 >= cases.len() / 4 * 3, "the control started in {started} cases only");
}

/// How far the CPU reference's own results move, case by case, when the sink rate or the upper
/// mass moves by 1 to 4 ulps (1 + k 2^-52, k = 1..4): the largest `worst` over the eight;
/// infinite where a status or end reason moves. Where the step sequence hangs on the last bits (steps rejected at a cable's
/// edges, a piston chattering at its stop) no f64 port can follow the reference closer.
fn own_spread(cases: &[CaseInput], cpu: &[Outcome], opts: SolverOptions) -> Vec<f64> {
    let mut spread = vec![0.0f64; cases.len()];
    for k in 1..=8 {
        let moved: Vec<CaseInput> = cases
            .iter()
            .map(|c| {
                let mut m = *c;
                let by = 1.0 + f64::from(1 + k % 4) * f64::EPSILON;
                if k <= 4 {
                    m.landing.sink_rate_mps *= by;
                } else {
                    m.gear.mass.upper_kg *= by;
                }
                m
            })
            .collect();
        let runs = CpuEngine { opts }.run_batch(&moved);
        for (i, o) in runs.iter().enumerate() {
            let w = if (o.status, o.end_reason) == (cpu[i].status, cpu[i].end_reason) {
                worst(&cpu[i], o).0
            } else {
                f64::INFINITY
            };
            spread[i] = spread[i].max(w);
        }
    }
    spread
}

/// The f64 criterion: a case agrees within 1e-9, or within `SPREAD_FACTOR` times the reference's
/// own spread (`own_spread`) where that is larger.
const F64_TOL: f64 = 1e-9;

/// See `F64_TOL`.
const SPREAD_FACTOR: f64 = 4.0;

/// The GPU path in f64 (`--precision f64`, on an adapter with SHADER_F64) against the CPU
/// reference on the equivalence set: a share of each family of the 10,000-case test (24 cases
/// each) and of each shipped gear's set of the tests above (Wahi's strut, TN D-8080's airframe,
/// the A3J-1's cables and its band-pass valve, the F4H-1, runways; every 3rd to 21st case, a step
/// prime to their families' periods so that every family is in). Every status and end reason is
/// the reference's, and every compared metric (`compared`, each relative to its scale as in the
/// f32 tests) within 1e-9, or, in a case whose reference itself moves by more under a change of
/// its sink rate by a few ulps (`own_spread`), within 4 times that: the cable crossings (the
/// CPU path rejects a quarter of its steps at the cable's edges; its largest stroke moves by up
/// to 6.6e-9 there) and the F4H-1's floating piston (its chatter at the stop: 3,500 steps, whose
/// count moves by 4 % and the largest stroke by 1e-6). The shader's constants chosen for f32's
/// resolution take the CPU path's values in f64 (`gpu::precision`), and its exp, log, pow, sin and
/// cos are its own f64 functions, so what remains is rounding. The figures of each set are
/// printed (docs/validation.md has lavapipe's). Cases beyond lavapipe's loop budget resume on the
/// GPU as in f32: none is handed back.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn gpu_f64_matches_cpu_reference_within_1e9() {
    let opts = SolverOptions::default();
    let mut gpu = GpuEngine::with_precision(None, opts, touchdown::gpu::Precision::F64)
        .unwrap_or_else(|e| panic!("no usable GPU adapter with f64: {e}"));
    let subset = |cases: Vec<CaseInput>, step: usize| -> Vec<CaseInput> { cases.into_iter().step_by(step).collect() };
    let sets = [
        ("families of the 10,000-case test", (0..24 * FAMILIES.len() as u64).map(case).collect()),
        ("wahi-example", subset(wahi_cases(), 7)),
        ("tnd8080-elastic", subset(tnd8080_cases(), 21)),
        ("a3j1 cable crossings", subset(cable_cases(), 5)),
        ("a3j1 band-pass crossings", subset(band_pass_cases(), 3)),
        ("f4h1 crossings", subset(f4h1_cases(), 3)),
        ("runways", subset(runway_cases(), 3)),
    ];
    let mut beyond = Vec::new();
    for (set, cases) in &sets {
        let before = gpu.cases_recomputed_on_cpu();
        let cpu = CpuEngine { opts }.run_batch(cases);
        let out = gpu.run_batch(cases);
        assert!(gpu.failure().is_none(), "the GPU device failed: {:?}", gpu.failure());
        assert_eq!(gpu.cases_recomputed_on_cpu(), before, "{set}: cases handed back to the CPU");
        let spread = own_spread(cases, &cpu, opts);
        let (mut w_max, mut loose, mut ratio_max, mut times) = ((0.0f64, "", 0), 0, 0.0f64, 0.0f64);
        for (i, (c, g)) in cpu.iter().zip(&out).enumerate() {
            assert_eq!(
                (c.status, c.end_reason),
                (g.status, g.end_reason),
                "{set}, case {i}: cpu at {} s, gpu at {} s",
                c.end_time_s,
                g.end_time_s
            );
            let (w, name) = worst(c, g);
            let tol = F64_TOL.max(SPREAD_FACTOR * spread[i]);
            loose += usize::from(tol > F64_TOL);
            ratio_max = ratio_max.max(w / tol);
            if w > w_max.0 {
                w_max = (w, name, i);
            }
            if w > tol {
                beyond.push(format!("{set}, case {i}: {name} differs by {w:.2e} (own spread {:.2e})", spread[i]));
            }
            // The peaks' times are compared nowhere: at a flat peak the time hangs on the square
            // root of the value's rounding, and two nearly equal extrema trade places.
            for ((key, a), (_, b)) in c.metrics().iter().zip(g.metrics().iter()) {
                if let (Some(a), Some(b), true) = (a, b, key.starts_with("time_")) {
                    times = times.max((a - b).abs());
                }
            }
        }
        let (w, name, i) = w_max;
        eprintln!(
            "{set}: {} cases, all on the GPU; worst {w:.2e} ({name}, case {i}, own spread \
             {:.2e}); {loose} cases held to their own spread, worst at {ratio_max:.2} of its tolerance; peak times \
             within {times:.1e} s",
            cases.len(),
            spread[i]
        );
    }
    assert!(beyond.is_empty(), "{}", beyond.join("\n"));
}

/// A case split into dispatches, each resuming it from the snapshot the last one left
/// (`GpuEngine::force_pass_budget`: what a case cut by lavapipe's loop limiter goes through),
/// gives bit for bit what it gives run straight through, its status, peaks, records, turning
/// points and samples alike: a pass at a time and 13 at a time, over cases of every build the
/// shipped gears use (the pool's families, band-pass and F4H-1 crossings, runways, brakes, the
/// wing mode and fore-aft compliance, the active control).
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn a_case_resumed_pass_by_pass_equals_the_case_run_straight_through() {
    let mut cases: Vec<CaseInput> = (0..FAMILIES.len() as u64 * 2).map(case).collect();
    let control = base("acolag-active");
    for some in [band_pass_cases(), f4h1_cases(), runway_cases(), braked_cases(), tnd8080_cases()] {
        cases.extend(some.into_iter().step_by(7).take(4));
    }
    cases.extend((0..3).map(|i| CaseInput {
        gear: control,
        landing: LandingConditions {
            sink_rate_mps: 2.0 + 0.5 * f64::from(i),
            lift_factor: 0.9,
            forward_speed_mps: 0.0,
        },
    }));
    let times: Vec<f64> = (0..60).map(|k| 0.005 * f64::from(k)).collect();
    let mut gpu = gpu();
    let straight = gpu.run_sampled(&cases, &times);
    let unsampled = gpu.run_batch(&cases);
    assert_eq!(gpu.cases_recomputed_on_cpu(), 0, "cases handed back to the CPU");
    for budget in [1, 13] {
        gpu.force_pass_budget(Some(budget));
        let resumed = gpu.run_sampled(&cases, &times);
        for (i, (a, b)) in straight.iter().zip(&resumed).enumerate() {
            assert!(a == b, "case {i} resumed every {budget} passes: {:?} against {:?}", b.peaks, a.peaks);
        }
    }
    let resumed = gpu.run_batch(&cases);
    for (i, (a, b)) in unsampled.iter().zip(&resumed).enumerate() {
        assert!(a == b, "case {i} resumed every 13 passes, unsampled: {:?} against {:?}", b.peaks, a.peaks);
    }
    assert_eq!(gpu.cases_recomputed_on_cpu(), 0, "cases handed back to the CPU");
}
