//! Fatigue cycles end to end on the CPU path: the turning points recorded during integration
//! against the time history, the ground-air-ground cycle of the NACA 1154 drop test, and the
//! rainflow matrix of `rainflow.parquet` against a count of the cases file by hand; the wing
//! fatigue estimate of `fatigue.json` (TN D-8080 §5.3) against the law evaluated on the cases
//! file, through verify, the report, merge and resume.

use std::fs::File;
use std::path::Path;

use arrow_array::cast::AsArray;
use arrow_array::types::{Float32Type, Float64Type};
use arrow_array::{Array, RecordBatch};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use touchdown::campaign::{Campaign, Overrides, Shard};
use touchdown::engine::CpuEngine;
use touchdown::fatigue::{Cycle, counting_sequence, gag_states, rainflow, static_weight_n};
use touchdown::model::params::{GearParams, LandingConditions};
use touchdown::run::{RunOptions, run_campaign};
use touchdown::shipped;
use touchdown::solver::turning::{TURNING_GATE_W, turning_points};
use touchdown::solver::{SolverOptions, simulate};
use touchdown::units::{FT, G};

fn gear(name: &str, overrides: &[(&str, &str)]) -> GearParams {
    shipped::gear(name, overrides).expect("shipped gear").gear
}

fn landing(sink_rate_mps: f64, lift_factor: f64, forward_speed_mps: f64) -> LandingConditions {
    LandingConditions { sink_rate_mps, lift_factor, forward_speed_mps }
}

/// Cases with bounces, friction and spin-up, a bottoming hard landing, and the drop test.
fn cases() -> Vec<(&'static str, GearParams, LandingConditions)> {
    let friction = [
        ("strut.inclination", "10 deg"),
        ("strut.upper_bearing_friction", "0.1"),
        ("strut.lower_bearing_friction", "0.1"),
        ("strut.seal_friction", "800 N"),
    ];
    vec![
        ("drop test 11.63 ft/s", gear("naca1154", &[]), landing(11.63 * FT, 1.0, 0.0)),
        ("bounces, lift 0.8", gear("naca1154", &[]), landing(3.0, 0.8, 0.0)),
        ("bounces, lift 0.6", gear("naca1154", &[]), landing(2.5, 0.6, 0.0)),
        ("friction and spin-up", gear("naca1154", &friction), landing(2.0, 0.85, 60.0)),
        ("bottoming", gear("naca1154", &[]), landing(5.2, 1.0, 0.0)),
        ("no air spring", gear("theisen", &[]), landing(2.0, 1.0, 0.0)),
    ]
}

fn gate_n(g: &GearParams) -> f64 {
    TURNING_GATE_W * static_weight_n(g)
}

/// The recorded turning points are exactly those of the sampled time history (every sample the
/// driver takes is a history row; the extra rows of an exact flight repeat its end values).
#[test]
fn recorded_turning_points_are_those_of_the_time_history() {
    for (name, g, l) in cases() {
        let o = simulate(&g, &l, &SolverOptions { record_history: true, ..SolverOptions::default() });
        assert!(o.status.has_values(), "{name}: {:?}", o.status);
        let ground = turning_points(o.history.iter().map(|r| r.ground_force_n), gate_n(&g));
        let strut = turning_points(o.history.iter().map(|r| r.strut_force_n), gate_n(&g));
        assert_eq!(o.ground_force_turning_points, ground, "{name}: ground force");
        assert_eq!(o.strut_force_turning_points, strut, "{name}: strut force");
        assert!(!ground.truncated && !strut.truncated, "{name}");
    }
}

/// The samples of a default run find the reversals of a run sampled 25 times more densely
/// (steps of at most 0.2 ms): the same number, at values within 2e-3 W.
#[test]
fn turning_points_match_a_dense_time_history() {
    for (name, g, l) in cases() {
        let coarse = simulate(&g, &l, &SolverOptions::default());
        let dense = simulate(&g, &l, &SolverOptions { max_step_s: 2e-4, ..SolverOptions::default() });
        let w = static_weight_n(&g);
        for (force, a, b) in [
            ("ground", &coarse.ground_force_turning_points, &dense.ground_force_turning_points),
            ("strut", &coarse.strut_force_turning_points, &dense.strut_force_turning_points),
        ] {
            assert_eq!(a.len, b.len, "{name} {force}: {:?} vs {:?}", a.as_slice(), b.as_slice());
            let worst = a.as_slice().iter().zip(b.as_slice()).map(|(x, y)| (x - y).abs() / w).fold(0.0, f64::max);
            assert!(worst < 2e-3, "{name} {force}: {worst:.2e} W");
        }
    }
}

/// The NACA 1154 drop test (campaigns/gears/naca1154.toml: 11.63 ft/s, lift = weight): one
/// impact, after which the gear leaves the ground. With the GAG points the ground force reads
/// 0 (air), P (the impact), 0 (lift-off), 1 W (static on the ground), and E1049 counts, by hand:
/// Y = 0..P contains the start when the lift-off comes, half a cycle; the residue P, 0, 1 gives
/// two more halves. So the range P is counted once in all (the GAG cycle) and 0..1 W half a
/// time. P is the case's peak ground force (its refined peak, within 1e-4). The case ends at the
/// lift-off event, where the tire's deflection is 0 within a rounding error: its force there is
/// 0 within 1e-6 W, and so are the cycles' ranges and means off the hand count.
#[test]
fn naca1154_drop_test_has_the_gag_cycle() {
    let g = gear("naca1154", &[]);
    let o = simulate(&g, &landing(11.63 * FT, 1.0, 0.0), &SolverOptions::default());
    let w = static_weight_n(&g);
    let gag = gag_states(&g);
    let ground = counting_sequence(o.ground_force_turning_points.as_slice(), gag[0], w);
    let p = o.peaks.peak_ground_force_n / w;
    assert_eq!(ground.len(), 4, "{ground:?}");
    assert_eq!((ground[0], ground[3]), (0.0, 1.0), "{ground:?}");
    assert!(ground[2].abs() < 1e-6, "{ground:?}");
    assert!((ground[1] / p - 1.0).abs() < 1e-4, "turning point {} W, peak {p} W", ground[1]);
    let cycles = rainflow(&ground);
    let (pk, half) = (ground[1], 0.5);
    let by_hand = [
        Cycle { range: pk, mean: pk / 2.0, count: half },
        Cycle { range: pk, mean: pk / 2.0, count: half },
        Cycle { range: 1.0, mean: 0.5, count: half },
    ];
    assert_eq!(cycles.len(), by_hand.len(), "{cycles:?}");
    for (c, h) in cycles.iter().zip(&by_hand) {
        assert!((c.range - h.range).abs() < 1e-6 && (c.mean - h.mean).abs() < 1e-6 && c.count == h.count, "{cycles:?}");
    }
    // The strut: from the airborne state (holding the wheel, -m2 g) to its peak, the largest
    // range, and back to its static share m1 g of W; the peak is the case's (within 1e-3).
    let strut = counting_sequence(o.strut_force_turning_points.as_slice(), gag[1], w);
    let m2_share = g.mass.lower_kg * G / w;
    assert!((strut[0] + m2_share).abs() < 1e-6, "{strut:?}");
    assert!((strut.last().unwrap() - g.mass.upper_kg * G / w).abs() < 1e-12);
    let largest = rainflow(&strut).into_iter().max_by(|a, b| a.range.total_cmp(&b.range)).unwrap();
    let expected = o.peaks.peak_strut_force_n / w + m2_share;
    assert!((largest.range / expected - 1.0).abs() < 1e-3, "{largest:?}, expected range {expected}");
    assert_eq!(largest.count, 0.5);
}

/// Columns of a Parquet file by name.
fn read(path: &Path) -> Vec<RecordBatch> {
    let builder = ParquetRecordBatchReaderBuilder::try_new(File::open(path).unwrap()).unwrap();
    builder.build().unwrap().map(|b| b.unwrap()).collect()
}

/// rainflow.parquet of a small Monte Carlo campaign holds every case's half cycles (E1049
/// counts n - 1 halves for n reversals), scaled to 1000 landings, and its ranges agree with the
/// cases' own turning points to within a bin.
#[test]
fn rainflow_file_counts_every_case() {
    let dir = std::env::temp_dir().join(format!("touchdown-fatigue-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let campaign_path = dir.join("mc.toml");
    let gear_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("campaigns/gears/naca1154.toml");
    std::fs::write(
        &campaign_path,
        format!(
            r#"
name = "fatigue"
gear = "{}"
cases = 500
seed = 3

[inputs]
sink_rate_mps = {{ dist = "uniform", min = 0.5, max = 3.5 }}
lift_factor = {{ dist = "uniform", min = 0.6, max = 1.0 }}
"#,
            gear_path.display()
        ),
    )
    .unwrap();
    let c = Campaign::load(&campaign_path, Overrides::default()).unwrap();
    let opts = RunOptions {
        out_dir: dir.join("out"),
        shard: Shard::WHOLE,
        batch_size: 128,
        device_note: "test".into(),
        engine_start_s: 0.0,
    };
    run_campaign(&c, &mut CpuEngine { opts: SolverOptions::default() }, &opts, &mut |_| {}).unwrap();

    // The cases' sequences: halves and the sum of ranges, per force.
    let (mut halves, mut range_sum, mut counted) = ([0.0; 2], [0.0; 2], 0.0);
    for b in read(&dir.join("out/cases.parquet")) {
        let schema = b.schema();
        for (k, name) in ["ground_force_turning_points_w", "strut_force_turning_points_w"].iter().enumerate() {
            let lists = b.column(schema.index_of(name).unwrap()).as_list::<i32>();
            for i in (0..b.num_rows()).filter(|&i| !lists.is_null(i)) {
                counted += 0.5; // once per force
                let seq: Vec<f64> =
                    lists.value(i).as_primitive::<Float32Type>().values().iter().map(|v| f64::from(*v)).collect();
                halves[k] += (seq.len() - 1) as f64;
                range_sum[k] += rainflow(&seq).iter().map(|c| c.range * c.count).sum::<f64>();
            }
        }
    }
    let rf = read(&dir.join("out/rainflow.parquet"));
    for (k, force) in ["ground_force", "strut_force"].iter().enumerate() {
        let (mut cycles, mut per_1000, mut low, mut high) = (0.0, 0.0, 0.0, 0.0);
        for b in &rf {
            let col = |name: &str| b.column(b.schema().index_of(name).unwrap()).clone();
            let (f, c, p) = (col("force"), col("cycles"), col("cycles_per_1000_landings"));
            let (lo, hi) = (col("range_low_w"), col("range_high_w"));
            for i in 0..b.num_rows() {
                if f.as_string::<i32>().value(i) != *force {
                    continue;
                }
                let n = c.as_primitive::<Float64Type>().value(i);
                cycles += n;
                per_1000 += p.as_primitive::<Float64Type>().value(i);
                low += n * lo.as_primitive::<Float64Type>().value(i);
                assert!(!hi.is_null(i), "no landing here reaches the overflow bin");
                high += n * hi.as_primitive::<Float64Type>().value(i);
            }
        }
        assert_eq!(cycles, halves[k] / 2.0, "{force}: every half cycle is in a bin");
        assert!(counted > 400.0, "most cases have values");
        assert!((per_1000 - cycles * 1000.0 / counted).abs() < 1e-9 * per_1000, "{force}");
        assert!(low <= range_sum[k] && range_sum[k] < high, "{force}: {low} <= {} < {high}", range_sum[k]);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The float column `name` of a cases file, row by row (`None` for a null).
fn column_of(path: &Path, name: &str) -> Vec<Option<f64>> {
    read(path)
        .iter()
        .flat_map(|b| {
            let c = b.column(b.schema().index_of(name).unwrap()).as_primitive::<Float64Type>().clone();
            (0..c.len()).map(move |i| (!c.is_null(i)).then(|| c.value(i)))
        })
        .collect()
}

fn fatigue_json(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("fatigue.json")).unwrap()).unwrap()
}

/// `fatigue.json` of the shipped drop pair against TN D-8080 §5.3's law evaluated here on the
/// cases file's peaks (sigma = 241 MPa F / 29.0 kN, N = 2.76e46 Pa^5 sigma^-5, the campaign's
/// [fatigue]); the life ratio is the ratio of the two lives, not r^-5. The file is in the
/// manifest, `verify` passes and fails once it changes, and the report shows its table and the
/// ratios; a campaign without [fatigue] writes none.
#[test]
fn fatigue_json_is_the_tn_law_at_the_peaks_of_the_cases() {
    let dir = crate::common::TempDir::new("fatigue-pair");
    let out = dir.path("pair");
    let campaign = crate::common::root().join("campaigns/acolag-drop-pair.toml");
    let o = crate::common::run_cmd(&campaign, &out, &[]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("fatigue    strut.active_control.enabled = 0: "));
    let cases = out.join("cases.parquet");
    let enabled = column_of(&cases, "strut.active_control.enabled");
    let force = column_of(&cases, "peak_wing_force_n");
    let stroke = column_of(&cases, "max_stroke_m");
    assert_eq!(enabled, [Some(0.0), Some(1.0)]);
    let life = |f: f64| 2.76e46 * (241e6 * f / 29.0e3).powi(-5);
    let f = fatigue_json(&out);
    assert_eq!(f["criteria"]["compare_by"], "strut.active_control.enabled");
    let g = f["groups"].as_array().unwrap();
    assert_eq!(g.len(), 2);
    let close = |v: &serde_json::Value, want: f64| {
        let v = v.as_f64().unwrap();
        assert!((v - want).abs() <= 1e-12 * want.abs(), "{v} against {want}");
    };
    let (fp, fa) = (force[0].unwrap(), force[1].unwrap());
    for (k, f) in [fp, fa].into_iter().enumerate() {
        assert_eq!(g[k]["value"], k as f64);
        assert_eq!(g[k]["case_id"], k as u64);
        close(&g[k]["peak_wing_force_n"], f);
        close(&g[k]["stress_pa"], 241e6 * f / 29.0e3);
        close(&g[k]["life_cycles"], life(f));
        // One landing per gear: Miner's life is the life at its peak.
        close(&g[k]["spectrum_life_landings"], life(f));
        assert_eq!(g[k]["spectrum_life_relative_error"], serde_json::Value::Null);
    }
    close(&g[1]["wing_force_ratio"], fa / fp);
    close(&g[1]["stroke_ratio"], stroke[1].unwrap() / stroke[0].unwrap());
    close(&g[1]["life_ratio"], life(fa) / life(fp));
    close(&g[0]["life_ratio"], 1.0);
    // The engine's A-DROP: the active wing force well below the passive, the stroke above.
    assert!(fa / fp < 0.85 && stroke[1].unwrap() > stroke[0].unwrap(), "{fa} {fp}");

    assert!(crate::common::manifest(&out)["files"]["fatigue.json"]["sha256"].is_string());
    let verify = |d: &Path| crate::common::touchdown().args(["verify", d.to_str().unwrap()]).output().unwrap();
    assert!(verify(&out).status.success());
    let report = dir.path("report");
    let o = crate::common::touchdown()
        .args(["report", out.to_str().unwrap(), "--out", report.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let html = std::fs::read_to_string(report.join("report.html")).unwrap();
    for want in ["<table id=\"fatigue\">", "<table id=\"ratios\">", "Wing fatigue (TN D-8080 §5.3)"] {
        assert!(html.contains(want), "report.html lacks {want}");
    }
    let text = std::fs::read_to_string(out.join("fatigue.json")).unwrap();
    std::fs::write(out.join("fatigue.json"), text.replacen("\"cases\": 2", "\"cases\": 3", 1)).unwrap();
    let o = verify(&out);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stdout).contains("FAIL  fatigue.json digest"));

    let osc = dir.path("osc");
    let campaign = crate::common::root().join("campaigns/acolag-drop-osc-pair.toml");
    assert!(crate::common::run_cmd(&campaign, &osc, &[]).output().unwrap().status.success());
    assert!(!osc.join("fatigue.json").exists(), "no [fatigue], no fatigue.json");
}

/// The ACOLAG Monte Carlo campaign's `fatigue.json` (importance-weighted, two groups) is the
/// same, number for number, after two shards are merged and after a run killed with SIGKILL is
/// resumed, as from one uninterrupted run; and its groups are the cases file's. Its draws are
/// paired: each pass drops the passive and the active gear at the same sink rate, weight and
/// importance weight, so where the control never starts the pair is one gear (its peaks within
/// the solver's tolerance) and Miner's lives agree far inside their sampling error.
#[test]
fn fatigue_json_survives_shards_merge_and_resume() {
    let dir = crate::common::TempDir::new("fatigue-mc");
    let campaign = crate::common::root().join("campaigns/acolag-monte-carlo.toml");
    let run = |out: &str, extra: &[&str]| {
        let o = crate::common::run_cmd(&campaign, &dir.path(out), extra).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    let cases = ["--cases", "4000", "--batch-size", "250"];
    run("whole", &cases);
    let whole = fatigue_json(&dir.path("whole"));
    let g = whole["groups"].as_array().unwrap();
    assert_eq!(g.len(), 2);
    assert_eq!((g[0]["cases"].as_u64(), g[1]["cases"].as_u64()), (Some(2000), Some(2000)));
    // The weights are the cases file's, group by group.
    let path = dir.path("whole/cases.parquet");
    let (enabled, weight) = (column_of(&path, "strut.active_control.enabled"), column_of(&path, "weight"));
    for (k, group) in g.iter().enumerate() {
        let sum: f64 =
            enabled.iter().zip(&weight).filter(|(e, _)| **e == Some(k as f64)).map(|(_, w)| w.unwrap()).sum();
        assert!((group["weight"].as_f64().unwrap() / sum - 1.0).abs() < 1e-12);
        assert!(group["spectrum_life_relative_error"].as_f64().unwrap() > 0.0);
    }
    let (wing, start) = (column_of(&path, "peak_wing_force_n"), column_of(&path, "time_control_start_s"));
    let paired = ["sink_rate_mps", "mass.upper_kg", "weight"].map(|c| column_of(&path, c));
    let mut idle = 0;
    for k in (0..enabled.len()).step_by(2) {
        assert_eq!((enabled[k], enabled[k + 1]), (Some(0.0), Some(1.0)));
        for column in &paired {
            assert_eq!(column[k], column[k + 1], "pass {}", k / 2);
        }
        if start[k + 1].is_none() {
            idle += 1;
            let (p, a) = (wing[k].unwrap(), wing[k + 1].unwrap());
            assert!((a / p - 1.0).abs() < 1e-4, "pass {}: an idle control, {a} N against the passive {p} N", k / 2);
        }
    }
    assert!(idle > 1000, "{idle} passes with an idle control");
    let ratio = g[1]["spectrum_life_ratio"].as_f64().unwrap();
    assert!(
        (ratio - 1.0).abs() < 1e-3,
        "Miner's life ratio {ratio}, its error {}",
        g[1]["spectrum_life_relative_error"]
    );

    // The report draws both gears' wing-force exceedance curves on one plot.
    let report = dir.path("report");
    let o = crate::common::touchdown()
        .args(["report", dir.path("whole").to_str().unwrap(), "--out", report.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read_to_string(report.join("compare_peak_wing_force_n.svg")).unwrap();
    for want in ["strut.active_control.enabled = 0", "strut.active_control.enabled = 1"] {
        assert!(svg.contains(want), "the wing-force plot lacks {want}");
    }

    for k in ["1/2", "2/2"] {
        run(&format!("shard{}", &k[..1]), &[&cases[..], &["--shard", k]].concat());
    }
    let merged = dir.path("merged");
    let o = crate::common::touchdown()
        .args(["merge", dir.path("shard1").to_str().unwrap(), dir.path("shard2").to_str().unwrap()])
        .args(["--out", merged.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(fatigue_json(&merged), whole, "merged");
    assert_eq!(fatigue_json(&dir.path("shard2"))["shard"], "2/2");
    // A shard whose fatigue.json is gone: refused (exit 2) naming it, nothing written.
    std::fs::remove_file(dir.path("shard2/fatigue.json")).unwrap();
    let refused = dir.path("refused");
    let o = crate::common::touchdown()
        .args(["merge", dir.path("shard1").to_str().unwrap(), dir.path("shard2").to_str().unwrap()])
        .args(["--out", refused.to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("shard2") && stderr.contains("fatigue.json"), "{stderr}");
    assert!(!refused.join("fatigue.json").exists() && !refused.join("manifest.json").exists());

    let killed = dir.path("killed");
    let cmd = || crate::common::run_cmd(&campaign, &killed, &cases);
    crate::faults::kill_when(crate::faults::spawn(cmd()), || crate::faults::parts(&killed) >= 1);
    assert!(!killed.join("fatigue.json").exists());
    let o = cmd().output().unwrap();
    assert!(String::from_utf8_lossy(&o.stderr).contains("resuming the interrupted run"));
    assert_eq!(fatigue_json(&killed), whole, "resumed");
}

/// `campaigns/acolag-monte-carlo.toml` on the GPU path, 2,000 of its cases: none handed back to
/// the CPU (`cases_recomputed_on_cpu` = 0, the active cases in the build with the control), the
/// statuses of the CPU path's run, and each group's `fatigue.json` numbers within 5e-3 of its
/// (the equivalence suite's bound on a peak; the lives go as the fifth power of the force).
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn the_acolag_monte_carlo_campaign_runs_on_the_gpu_with_no_case_handed_back() {
    let dir = crate::common::TempDir::new("fatigue-mc-gpu");
    let campaign = crate::common::root().join("campaigns/acolag-monte-carlo.toml");
    let run = |out: &str, device: &str| {
        let mut cmd = crate::common::touchdown();
        cmd.args(["run", campaign.to_str().unwrap(), "--cases", "2000", "--device", device]);
        let o = cmd.args(["--out", dir.path(out).to_str().unwrap()]).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        (crate::common::manifest(&dir.path(out)), fatigue_json(&dir.path(out)))
    };
    let (cpu_manifest, cpu) = run("cpu", "cpu");
    let (gpu_manifest, gpu) = run("gpu", "gpu");
    assert_eq!(gpu_manifest["device"], "gpu");
    assert_eq!(gpu_manifest["cases_recomputed_on_cpu"], 0, "{}", gpu_manifest["device_failure"]);
    assert_eq!(gpu_manifest["status_counts"], cpu_manifest["status_counts"]);
    for (c, g) in cpu["groups"].as_array().unwrap().iter().zip(gpu["groups"].as_array().unwrap()) {
        assert_eq!(c["cases"], g["cases"]);
        for key in ["peak_wing_force_n", "max_stroke_m", "wing_force_ratio", "stroke_ratio", "spectrum_life_ratio"] {
            let (c, g) = (c[key].as_f64().unwrap(), g[key].as_f64().unwrap());
            assert!((g - c).abs() <= 5e-3 * c.abs(), "{key}: GPU {g}, CPU {c}");
        }
    }
}
