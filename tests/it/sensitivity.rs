//! `touchdown sensitivity` on the quick-start campaign: the indices add up, rank the inputs as
//! the physics says, and come out the same bytes for the same seed, on both paths.

use std::collections::HashMap;
use std::path::Path;
use std::process::Output;

use crate::common::{TempDir, root, rows, touchdown};

/// (S_i, S_lo, S_hi, ST_i, ST_lo, ST_hi) by (metric, input) of `dir/sensitivity.parquet`.
fn indices(dir: &Path) -> HashMap<(String, String), [f64; 6]> {
    let (names, rows) = rows(&dir.join("sensitivity.parquet"));
    let want = ["first_order", "first_order_lo", "first_order_hi", "total", "total_lo", "total_hi"];
    let at: Vec<usize> = want.iter().map(|w| names.iter().position(|n| n == w).unwrap()).collect();
    rows.iter()
        .map(|r| {
            let cells: Vec<&str> = r.split('|').collect();
            let v = at.iter().map(|&i| cells[i].parse().unwrap()).collect::<Vec<f64>>();
            ((cells[0].to_string(), cells[1].to_string()), v.try_into().unwrap())
        })
        .collect()
}

/// The file metadata of a Parquet file.
fn file_metadata(path: &Path) -> HashMap<String, String> {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    let reader = SerializedFileReader::new(std::fs::File::open(path).unwrap()).unwrap();
    let kv = reader.metadata().file_metadata().key_value_metadata().cloned().unwrap_or_default();
    kv.into_iter().filter_map(|k| Some((k.key, k.value?))).collect()
}

/// `touchdown sensitivity` of the quick start with N = 512 into `out`, on `device`.
fn sensitivity(out: &Path, device: &str) -> Output {
    let quick = root().join("campaigns/naca1154-monte-carlo.toml");
    let args = ["--base-samples", "512", "--bootstrap", "300", "--device", device, "--out", out.to_str().unwrap()];
    let o = touchdown().arg("sensitivity").arg(&quick).args(args).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    o
}

/// The mean and standard deviation of `metric` in `dir/statistics.parquet`.
fn mean_and_sd(dir: &Path, metric: &str) -> (f64, f64) {
    let (names, rows) = rows(&dir.join("statistics.parquet"));
    let row: Vec<&str> = rows.iter().find(|r| r.starts_with(&format!("{metric}|"))).unwrap().split('|').collect();
    let col = |name: &str| row[names.iter().position(|n| n == name).unwrap()].parse::<f64>().unwrap();
    (col("mean"), col("std"))
}

/// -d ln F / d ln C_d of the peak ground force of the quick start's gear, by `touchdown case`.
fn elasticity_of_peak_load_to_cd() -> f64 {
    let peak = |cd: f64| {
        let gear = root().join("campaigns/gears/naca1154.toml");
        let sink = format!("sink_rate_mps={}", 0.545 * (2.0 * 2f64.ln()).sqrt());
        let cd = format!("strut.discharge_coefficient={cd}");
        let sets = [sink.as_str(), &cd, "lift_factor=0.95", "mass.upper_kg=1040"];
        let mut cmd = touchdown();
        cmd.arg("case").arg(gear).arg("--json");
        for set in sets {
            cmd.args(["--set", set]);
        }
        let o = cmd.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        v["peak_ground_force_n"].as_f64().unwrap()
    };
    (peak(0.87) / peak(0.93)).ln() / (0.93f64 / 0.87).ln()
}

/// Checks the indices of the peak ground force in `dir`: they add up, rank the sink rate first,
/// and give C_d the share its elasticity predicts.
fn check_peak_load(dir: &Path) {
    let all = indices(dir);
    let metric = "peak_ground_force_n";
    let of = |input: &str| all[&(metric.to_string(), input.to_string())];
    let inputs =
        ["lift_factor", "mass.upper_kg", "sink_rate_mps", "strut.discharge_coefficient", "strut.polytropic_exponent"];
    for input in inputs {
        let [s, s_lo, s_hi, st, st_lo, st_hi] = of(input);
        assert!(s_lo <= s && s <= s_hi && st_lo <= st && st <= st_hi, "{input}: {:?}", of(input));
        assert!(s_lo <= st_hi, "{input}: first order above total beyond the intervals: {:?}", of(input));
    }
    let sum_lo: f64 = inputs.iter().map(|i| of(i)[1]).sum();
    assert!(sum_lo <= 1.0, "the first-order indices add up to more than 1: lower ends sum to {sum_lo}");
    // The sink rate drives the load: its total index is above every other's interval.
    let sink = of("sink_rate_mps");
    for input in inputs.iter().filter(|i| **i != "sink_rate_mps") {
        assert!(sink[4] > of(input)[5], "sink rate {sink:?} not above {input} {:?}", of(input));
    }
    // To first order C_d alone explains Var(E[F | C_d]) = (e mean(F) sd / mean of C_d)^2, e the
    // elasticity d ln F / d ln C_d, here taken from two single cases at the median sink rate
    // (0.545 sqrt(2 ln 2) m/s) and the other inputs' means. (NACA Rep. 1154's C_d study.)
    let (mean, sd) = mean_and_sd(dir, metric);
    let e = elasticity_of_peak_load_to_cd();
    let predicted = (e * mean * 0.03 / 0.9).powi(2) / (sd * sd);
    let cd = of("strut.discharge_coefficient");
    assert!(cd[3] > predicted / 2.0 && cd[3] < 2.0 * predicted, "C_d total {cd:?}, predicted {predicted} (e = {e})");
    // And C_d outranks the inputs the study finds of no consequence to the peak load.
    for input in ["mass.upper_kg", "strut.polytropic_exponent"] {
        assert!(cd[4] > of(input)[5], "C_d {cd:?} not above {input} {:?}", of(input));
    }
}

#[test]
fn sensitivity_of_the_quick_start_adds_up_and_ranks_the_sink_rate_first() {
    let dir = TempDir::new("sensitivity-cpu");
    let (one, two) = (dir.path("one"), dir.path("two"));
    let printed = String::from_utf8(sensitivity(&one, "cpu").stdout).unwrap();
    assert!(printed.contains("peak_ground_force_n") && printed.contains("sensitivity.parquet"), "{printed}");
    check_peak_load(&one);
    let manifest = crate::common::manifest(&one);
    assert_eq!(manifest["sampling"], "saltelli");
    assert_eq!(manifest["cases"], 512 * 7);
    let kv = file_metadata(&one.join("sensitivity.parquet"));
    assert_eq!(kv["touchdown.campaign_sha256"], manifest["campaign_sha256"].as_str().unwrap());
    assert_eq!(kv["touchdown.sensitivity.base_samples"], "512");
    assert_eq!(kv["touchdown.sensitivity.bootstrap"], "300");
    let units: HashMap<String, String> = serde_json::from_str(&kv["touchdown.units"]).unwrap();
    assert_eq!(units["first_order"], "1");
    assert_eq!(units["total_hi"], "1");
    // The metrics of the features this gear lacks have no variance: no indices.
    let skipped: Vec<String> = serde_json::from_str(&kv["touchdown.sensitivity.skipped_metrics"]).unwrap();
    assert!(skipped.contains(&"max_valve_lift_m".to_string()) && !skipped.contains(&"max_stroke_m".to_string()));

    sensitivity(&two, "cpu");
    let bytes = |d: &Path| std::fs::read(d.join("sensitivity.parquet")).unwrap();
    assert!(bytes(&one) == bytes(&two), "two runs of one seed differ");
    // A second call on a finished sample computes the indices again without running it.
    let again = sensitivity(&one, "cpu");
    assert!(String::from_utf8_lossy(&again.stderr).contains("sample is complete"));
    assert!(bytes(&one) == bytes(&two));

    // The report of the sample shows the indices, and re-simulates its chosen cases from the
    // Saltelli draws (the manifest's sampling, not the campaign file's).
    let o = touchdown().arg("report").arg(&one).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let html = std::fs::read_to_string(one.join("report/report.html")).unwrap();
    let section = &html[html.find("<table id=\"sensitivity\">").expect("a sensitivity table")..];
    let section = &section[..section.find("</table>").unwrap()];
    let first = section.split("<tr><td>").nth(1).expect("a row of indices");
    assert!(first.contains("peak_ground_force_n") && first.contains("sink_rate_mps"), "{section}");
    let printed = String::from_utf8_lossy(&o.stdout);
    assert!(printed.matches("re-run (relative difference 0.0e0").count() == 2, "{printed}");
}

#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn sensitivity_on_the_gpu_path_ranks_as_on_the_cpu() {
    let dir = TempDir::new("sensitivity-gpu");
    let (one, two) = (dir.path("one"), dir.path("two"));
    sensitivity(&one, "gpu");
    assert_eq!(crate::common::manifest(&one)["device"], "gpu");
    check_peak_load(&one);
    sensitivity(&two, "gpu");
    let bytes = |d: &Path| std::fs::read(d.join("sensitivity.parquet")).unwrap();
    assert!(bytes(&one) == bytes(&two), "two GPU runs of one seed differ");
}

#[test]
fn sensitivity_refuses_what_it_cannot_sample() {
    let dir = TempDir::new("sensitivity-bad");
    let grid = dir.campaign(
        "grid.toml",
        r#"name = "g"
gear = "GEAR"
seed = 1
[inputs]
sink_rate_mps = { dist = "grid", min = 1.0, max = 3.0, count = 3 }
"#,
    );
    let cases = dir.path("cases.csv");
    std::fs::write(&cases, "sink_rate_mps\n2.0\n3.0\n").unwrap();
    let table = dir.campaign("table.toml", "name = \"t\"\ngear = \"GEAR\"\ncases_file = \"cases.csv\"\n");
    let odd = dir.campaign(
        "odd.toml",
        r#"name = "o"
gear = "GEAR"
seed = 1
cases = 10
sampling = "saltelli"
[inputs]
sink_rate_mps = { dist = "uniform", min = 1.0, max = 3.0 }
lift_factor = { dist = "uniform", min = 0.9, max = 1.0 }
"#,
    );
    for (campaign, key) in [(&grid, "inputs.\"sink_rate_mps\""), (&table, "cases_file"), (&odd, "cases")] {
        let out = dir.path("out");
        let o =
            touchdown().arg("sensitivity").arg(campaign).args(["--device", "cpu", "--out"]).arg(&out).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{}: {err}", campaign.display());
        assert!(err.contains(&campaign.display().to_string()) && err.contains(key), "{err}");
        assert!(!out.exists(), "{}: wrote {}", campaign.display(), out.display());
    }
}

// A Saltelli campaign file runs in shards like any campaign; `sensitivity` on their merge takes
// the sample as it is and gives the indices of one unsharded sample.
#[test]
fn a_sharded_saltelli_sample_gives_the_indices_of_one_run() {
    let dir = TempDir::new("sensitivity-shards");
    let body = crate::common::MC.replace("cases = 40000", "cases = 384\nsampling = \"saltelli\"");
    let campaign = dir.campaign("saltelli.toml", &body);
    let shard = |k: &str| {
        let out = dir.path(&format!("shard-{k}"));
        let o = crate::common::run_cmd(&campaign, &out, &["--shard", &format!("{k}/2"), "-q"]).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        out
    };
    let (one, two, merged) = (shard("1"), shard("2"), dir.path("merged"));
    let o = touchdown().arg("merge").args([&one, &two]).arg("--out").arg(&merged).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let run = |out: &Path, extra: &[&str]| {
        let o = touchdown()
            .arg("sensitivity")
            .arg(&campaign)
            .args(["--device", "cpu", "--bootstrap", "50", "--out"])
            .arg(out)
            .args(extra)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    assert!(run(&merged, &[]).contains("sample is complete"), "the merged sample ran again");
    let whole = dir.path("whole");
    // 384 cases = 64 rows of k + 2 = 6 (four scattered inputs, lift_factor fixed).
    assert!(!run(&whole, &["--base-samples", "64"]).contains("sample is complete"));
    let table = |d: &Path| rows(&d.join("sensitivity.parquet"));
    assert_eq!(table(&merged), table(&whole));
    assert_eq!(table(&whole).1.len() % 4, 0, "one row per metric and scattered input");
}

// On a random runway the phases are a hidden input: f(A) and f(AB_i) must meet the same runway
// (B another), or the runway's variance would be counted in every input's index.
#[test]
fn a_saltelli_sample_keeps_the_runway_of_a_for_every_ab_matrix() {
    use touchdown::campaign::{Campaign, Overrides, Sampling};
    let path = root().join("campaigns/naca1154-rough-runway.toml");
    let overrides = Overrides { cases: Some(30), seed: None, sampling: Some(Sampling::Saltelli) };
    let campaign = Campaign::load(&path, overrides).unwrap();
    let per_row = campaign.scattered().len() as u64 + 2;
    let phases = |case: u64| {
        let mut row = vec![0.0; campaign.value_columns().len()];
        campaign.draw(case, &mut row);
        let g = campaign.case_input(case, &row).unwrap().gear.ground;
        let random: Vec<f64> = g.waves[g.random_waves_from..g.wave_len].iter().map(|w| w.phase_rad).collect();
        assert_eq!(random.len(), 16);
        random
    };
    for r in 0..30 / per_row {
        let a = phases(r * per_row);
        assert_ne!(a, phases(r * per_row + 1), "row {r}: B drew A's runway");
        for m in 2..per_row {
            assert_eq!(a, phases(r * per_row + m), "row {r}: AB_{} met another runway than A", m - 2);
        }
        if r > 0 {
            assert_ne!(a, phases((r - 1) * per_row), "rows {r} and {} share a runway", r - 1);
        }
    }
}

// NACA Rep. 1154's C_d study (Fig. 8) varies C_d from 0.7 to 1.0. Scattered over that range
// instead of the quick start's +-0.03, C_d ranks second to the sink rate for the peak loads:
// its total index above every other input's, and for the peak ground force above the others'
// intervals.
#[test]
fn over_the_reports_cd_range_the_sink_rate_and_cd_rank_first() {
    let dir = TempDir::new("sensitivity-cd-range");
    let quick = std::fs::read_to_string(root().join("campaigns/naca1154-monte-carlo.toml")).unwrap();
    let gear = root().join("campaigns/gears/naca1154.toml");
    let body: String = quick
        .lines()
        .map(|l| match l.split('=').next().unwrap().trim() {
            "gear" => format!("gear = {:?}", gear.display().to_string()),
            "\"strut.discharge_coefficient\"" => {
                "\"strut.discharge_coefficient\" = { dist = \"uniform\", min = 0.7, max = 1.0 }".into()
            }
            _ => l.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n");
    assert!(body.contains("min = 0.7, max = 1.0"), "the quick start's C_d line moved");
    let campaign = dir.path("cd-range.toml");
    std::fs::write(&campaign, body).unwrap();
    let out = dir.path("out");
    let args = ["--base-samples", "512", "--bootstrap", "300", "--device", "cpu", "--out", out.to_str().unwrap()];
    let o = touchdown().arg("sensitivity").arg(&campaign).args(args).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let all = indices(&out);
    let others = ["lift_factor", "mass.upper_kg", "strut.polytropic_exponent"];
    for metric in ["peak_ground_force_n", "peak_strut_force_n", "peak_upper_accel_g"] {
        let of = |input: &str| all[&(metric.to_string(), input.to_string())];
        let (sink, cd) = (of("sink_rate_mps"), of("strut.discharge_coefficient"));
        assert!(sink[4] > cd[5], "{metric}: sink rate {sink:?} not above C_d {cd:?}");
        for input in others {
            assert!(cd[3] > of(input)[3], "{metric}: C_d {cd:?} not above {input} {:?}", of(input));
        }
    }
    let of = |input: &str| all[&("peak_ground_force_n".to_string(), input.to_string())];
    for input in others {
        assert!(of("strut.discharge_coefficient")[4] > of(input)[5], "{input}: {:?}", of(input));
    }
}
