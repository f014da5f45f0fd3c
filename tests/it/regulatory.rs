//! Regulatory presets and `compliance.json` (docs/user-guide.md, Regulatory presets): the
//! verdicts and worst cases of the limit checks against `cases.parquet`, reserve energy never
//! passing, the Part 23 descent velocity and its clamps, the 23.725(e) identity, merge, and
//! every shipped preset. CPU path, a few dozen cases per run.

use std::path::{Path, PathBuf};

use crate::common::{TempDir, root, rows, run_cmd, touchdown};
use serde_json::Value;
use touchdown::campaign::{Campaign, Overrides};
use touchdown::regulation::DropRig;
use touchdown::units::{FT, G, LB};

/// The presets of `campaigns/`, with the kind of check each declares.
const PRESETS: [(&str, &str); 6] = [
    ("part25-473-limit-landing", "limit"),
    ("part25-473-limit-takeoff-weight", "limit"),
    ("part25-723-reserve-energy", "reserve_energy"),
    ("part23-473-limit", "part23_limit"),
    ("part23-727-reserve", "part23_reserve"),
    ("carrier-like-sink-sweep", "limit"),
];

/// The masses of `campaigns/gears/naca1154.toml` (NACA Rep. 1154 Table III: 2411 lb and 131 lb).
const NACA_WEIGHT_N: f64 = (2411.0 + 131.0) * LB * G;

/// A column of a Parquet file by name, as text cells ("null" for a null).
fn column(path: &Path, name: &str) -> Vec<String> {
    let (names, rows) = rows(path);
    let i = names.iter().position(|n| n == name).unwrap_or_else(|| panic!("no column {name}"));
    rows.iter().map(|r| r.split('|').nth(i).unwrap().to_string()).collect()
}

/// A Float64 column (None for null).
fn f64s(path: &Path, name: &str) -> Vec<Option<f64>> {
    column(path, name).iter().map(|c| (c != "null").then(|| c.parse().unwrap())).collect()
}

/// The largest value of a column and the first case that has it.
fn worst(path: &Path, name: &str) -> (f64, u64) {
    let ids = column(path, "case_id");
    let mut best: Option<(f64, u64)> = None;
    for (v, id) in f64s(path, name).into_iter().zip(ids) {
        if let Some(v) = v.filter(|v| best.is_none_or(|b| *v > b.0)) {
            best = Some((v, id.parse().unwrap()));
        }
    }
    best.expect("a case with a value")
}

fn compliance(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("compliance.json")).unwrap()).unwrap()
}

/// The check of `quantity` in a compliance file.
fn check<'a>(c: &'a Value, quantity: &str) -> &'a Value {
    c["checks"].as_array().unwrap().iter().find(|k| k["quantity"] == quantity).unwrap_or_else(|| panic!("{quantity}"))
}

/// `touchdown run` on the CPU; its stdout.
fn run_ok(campaign: &Path, out: &Path, extra: &[&str]) -> String {
    let o = run_cmd(campaign, out, extra).output().unwrap();
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap()
}

/// Writes the NACA 1154 gear file with `design` appended as its `[design]` table.
fn gear_with_design(dir: &TempDir, name: &str, design: &str) -> PathBuf {
    let text = std::fs::read_to_string(root().join("campaigns/gears/naca1154.toml")).unwrap();
    let path = dir.path(name);
    std::fs::write(&path, format!("{text}\n[design]\n{design}\n")).unwrap();
    path
}

/// A limit campaign of 6 cases (three sink rates, two lifts) on `gear`, plus `extra` inputs.
fn limit_campaign(dir: &TempDir, name: &str, gear: &Path, extra: &str) -> PathBuf {
    let text = format!(
        r#"name = "{name}"
gear = "{}"
seed = 7

[regulation]
rule = "14 CFR 25.473(a)(2), (b)"
tag = "[V]"
kind = "limit"

[inputs]
sink_rate_mps = {{ dist = "grid", values = [2.0, 2.5, 3.048] }}
lift_factor = {{ dist = "grid", values = [0.9, 1.0] }}
{extra}
"#,
        gear.display()
    );
    let path = dir.path(&format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

/// A design value above the worst load factor passes, one below fails; both name the case of
/// the worst load factor in cases.parquet, and the margin is (allowed - worst) / allowed.
#[test]
fn limit_load_factor_passes_or_fails_at_the_worst_case_of_cases_parquet() {
    let dir = TempDir::new("regulatory-limit");
    // Find the worst case first, with a gear without design values: the check only reports.
    let plain = limit_campaign(&dir, "plain", &root().join("campaigns/gears/naca1154.toml"), "");
    let out = dir.path("plain-out");
    let summary = run_ok(&plain, &out, &["--quiet"]);
    assert!(summary.is_empty(), "--quiet prints nothing: {summary}");
    let cases = out.join("cases.parquet");
    let (n_worst, id_worst) = worst(&cases, "inertia_load_factor");
    let c = compliance(&out);
    assert_eq!(
        (c["result"].as_str(), c["kind"].as_str(), c["cases"].as_u64()),
        (Some("report"), Some("limit"), Some(6))
    );
    let lf = check(&c, "inertia_load_factor");
    assert_eq!((lf["worst"].as_f64(), lf["case_id"].as_u64()), (Some(n_worst), Some(id_worst)));
    assert!(lf["allowed"].is_null() && lf["result"] == "report");
    assert!(c["notes"].as_array().unwrap().iter().any(|n| n.as_str().unwrap().contains("no design.limit_load_factor")));

    for (allowed, verdict) in [(n_worst * 1.05, "pass"), (n_worst * 0.95, "fail")] {
        let gear = gear_with_design(&dir, &format!("gear-{verdict}.toml"), &format!("limit_load_factor = {allowed}"));
        let campaign = limit_campaign(&dir, verdict, &gear, "");
        let out = dir.path(&format!("{verdict}-out"));
        let summary = run_ok(&campaign, &out, &[]);
        assert!(summary.contains("compliance 14 CFR 25.473(a)(2), (b) [V] (limit):"), "{summary}");
        let c = compliance(&out);
        let lf = check(&c, "inertia_load_factor");
        assert_eq!(lf["case_id"].as_u64(), Some(id_worst), "{verdict}");
        assert_eq!(lf["worst"].as_f64(), Some(n_worst), "{verdict}: same cases, same worst");
        assert_eq!(lf["allowed"].as_f64(), Some(allowed));
        assert!((lf["margin"].as_f64().unwrap() - (allowed - n_worst) / allowed).abs() < 1e-12);
        assert_eq!((lf["result"].as_str(), c["result"].as_str()), (Some(verdict), Some(verdict)));
    }

    // The ground reaction load factor, when the design value says it is one.
    let gear = gear_with_design(&dir, "gear-ground.toml", "limit_load_factor = 100.0\nload_factor = \"ground\"");
    let out = dir.path("ground-out");
    run_ok(&limit_campaign(&dir, "ground", &gear, ""), &out, &["--quiet"]);
    let (g_worst, g_id) = worst(&out.join("cases.parquet"), "ground_load_factor");
    let c = compliance(&out);
    let lf = check(&c, "ground_load_factor");
    assert_eq!(
        (lf["worst"].as_f64(), lf["case_id"].as_u64(), lf["result"].as_str()),
        (Some(g_worst), Some(g_id), Some("pass"))
    );
}

/// A limit landing whose strut bottoms out fails, even with the load factor within its design
/// value, and names the first bottomed case; the stroke allowed comes from the case's input.
#[test]
fn bottoming_at_limit_conditions_fails() {
    let dir = TempDir::new("regulatory-bottom");
    let gear = gear_with_design(&dir, "gear.toml", "limit_load_factor = 100.0");
    // A 0.4 ft (0.122 m) strut instead of 0.6 ft: the 10 ft/s landings stroke 0.16-0.17 m on
    // the 0.6 ft strut (part25-473-limit-landing), so at least they bottom out.
    let campaign = limit_campaign(&dir, "short", &gear, r#""strut.max_stroke" = { dist = "fixed", value = "0.4 ft" }"#);
    let out = dir.path("out");
    run_ok(&campaign, &out, &["--quiet"]);
    let status = column(&out.join("cases.parquet"), "status");
    let bottomed: Vec<usize> = (0..status.len()).filter(|&i| status[i] == "bottomed_out").collect();
    assert!(!bottomed.is_empty(), "a 0.4 ft strut bottoms at 10 ft/s: {status:?}");
    let c = compliance(&out);
    let b = check(&c, "bottomed_out_cases");
    assert_eq!(b["worst"].as_f64(), Some(bottomed.len() as f64));
    assert_eq!(b["case_id"].as_u64(), Some(bottomed[0] as u64));
    assert_eq!((b["allowed"].as_f64(), b["result"].as_str()), (Some(0.0), Some("fail")));
    assert_eq!(check(&c, "inertia_load_factor")["result"], "pass");
    assert_eq!(c["result"], "fail");
    assert_eq!(c["criteria"]["stroke_limit_m"]["column"]["column"], "strut.max_stroke");
}

/// Reserve energy says "report" or "fail", never "pass" (the engine cannot see fracture): with or without an
/// ultimate ground force, below or above it.
#[test]
fn reserve_energy_never_passes() {
    let dir = TempDir::new("regulatory-reserve");
    let preset = root().join("campaigns/part25-723-reserve-energy.toml");
    let out = dir.path("preset");
    run_ok(&preset, &out, &["--quiet"]);
    let cases = out.join("cases.parquet");
    let (f_worst, f_id) = worst(&cases, "peak_ground_force_n");
    for (ultimate, verdict) in [(None, "report"), (Some(f_worst * 2.0), "report"), (Some(f_worst * 0.5), "fail")] {
        let design = ultimate.map_or("limit_load_factor = 100.0".into(), |u| format!("ultimate_ground_force_n = {u}"));
        let gear = gear_with_design(&dir, &format!("gear-{verdict}.toml"), &design);
        let text =
            std::fs::read_to_string(&preset).unwrap().replace("gears/naca1154.toml", &gear.display().to_string());
        let campaign = dir.path(&format!("reserve-{verdict}.toml"));
        std::fs::write(&campaign, text).unwrap();
        let out = dir.path(&format!("out-{verdict}-{}", ultimate.is_some()));
        run_ok(&campaign, &out, &["--quiet"]);
        let c = compliance(&out);
        let results: Vec<&str> =
            c["checks"].as_array().unwrap().iter().map(|k| k["result"].as_str().unwrap()).collect();
        assert!(!results.contains(&"pass"), "reserve energy passed something: {results:?}");
        assert_ne!(c["result"], "pass");
        let f = check(&c, "peak_ground_force_n");
        assert_eq!((f["worst"].as_f64(), f["case_id"].as_u64()), (Some(f_worst), Some(f_id)));
        assert_eq!((f["result"].as_str(), c["result"].as_str()), (Some(verdict), Some(verdict)), "{ultimate:?}");
        // The stroke margin: the gear's 0.6 ft maximum stroke minus the largest stroke, m.
        let s = check(&c, "max_stroke_m");
        let max_stroke = f64s(&cases, "max_stroke_m").into_iter().flatten().fold(0.0, f64::max);
        assert_eq!(s["allowed"].as_f64(), Some(0.6 * FT));
        assert!((s["margin_abs"].as_f64().unwrap() - (0.6 * FT - max_stroke)).abs() < 1e-15);
    }
}

/// A campaign on a gear of wing loading `lb_ft2` with a `part23_descent` sink rate of `factor`:
/// its (only) sink rate, ft/s.
fn part23_sink_rate_fps(dir: &TempDir, lb_ft2: f64, factor: f64) -> f64 {
    let gear = gear_with_design(dir, &format!("ws-{lb_ft2}.toml"), &format!("wing_loading = \"{lb_ft2} lb/ft^2\""));
    let path = dir.path(&format!("ws-{lb_ft2}-{factor}.toml"));
    let text = format!(
        "name = \"ws\"\ngear = \"{}\"\ncases = 1\nseed = 1\n[inputs]\nsink_rate_mps = {{ dist = \"part23_descent\", factor = {factor} }}\n",
        gear.display()
    );
    std::fs::write(&path, text).unwrap();
    let c = Campaign::load(&path, Overrides::default()).unwrap();
    let mut row = [0.0];
    c.draw(0, &mut row);
    row[0] / FT
}

/// V = 4.4 (W/S)^(1/4) ft/s clamped to 7-10 ft/s, through the campaign's distribution.
#[test]
fn part23_descent_velocity_from_the_wing_loading() {
    let dir = TempDir::new("regulatory-part23-v");
    // 23.473(d) [D]: the clamps bind at 6.41 and 26.68 lb/ft^2 (2 decimals there).
    assert!((part23_sink_rate_fps(&dir, 6.41, 1.0) - 7.0).abs() < 0.005);
    assert!((part23_sink_rate_fps(&dir, 26.68, 1.0) - 10.0).abs() < 0.005);
    // Beyond them the clamp holds exactly (up to the round trip through m/s).
    assert!((part23_sink_rate_fps(&dir, 4.0, 1.0) - 7.0).abs() < 1e-12);
    assert!((part23_sink_rate_fps(&dir, 40.0, 1.0) - 10.0).abs() < 1e-12);
    // A worked example [D]: 15 lb/ft^2 gives 8.66 ft/s; 23.723(b): 1.2 V.
    let v = part23_sink_rate_fps(&dir, 15.0, 1.0);
    assert!((v - 8.66).abs() < 0.005, "{v}");
    assert!((part23_sink_rate_fps(&dir, 15.0, 1.2) - 1.2 * v).abs() < 1e-12);
}

/// 23.725(e): the drop-rig inertia load factor n = n_j W_e / W + L equals the solver's
/// n_inertia = n_ground + L for the rigid model, in every case and in compliance.json.
#[test]
fn drop_rig_load_factor_is_the_inertia_load_factor() {
    let dir = TempDir::new("regulatory-part23-rig");
    let out = dir.path("out");
    run_ok(&root().join("campaigns/part23-473-limit.toml"), &out, &["--quiet"]);
    let cases = out.join("cases.parquet");
    let col = |name: &str| -> Vec<f64> { f64s(&cases, name).into_iter().map(Option::unwrap).collect() };
    let (sink, lift, tire, stroke, force, n_inertia) = (
        col("sink_rate_mps"),
        col("lift_factor"),
        col("max_tire_deflection_m"),
        col("max_stroke_m"),
        col("peak_ground_force_n"),
        col("inertia_load_factor"),
    );
    for i in 0..sink.len() {
        // The example gear is naca1154.toml with a [design] table: same masses, vertical strut.
        let rig = DropRig::of_case(i as u64, sink[i], lift[i], NACA_WEIGHT_N, tire[i], stroke[i], 0.0, force[i]);
        assert!((rig.n - n_inertia[i]).abs() < 1e-12 * n_inertia[i], "case {i}: {} vs {}", rig.n, n_inertia[i]);
        // W_e = W [h + (1 - L) d] / (h + d) lies between W (L = 0) and W h / (h + d) (L = 1).
        assert!(rig.effective_weight_n <= NACA_WEIGHT_N * (1.0 + 1e-15));
    }
    let c = compliance(&out);
    let (n_worst, id) = worst(&cases, "inertia_load_factor");
    let rig = &c["drop_rig"];
    assert_eq!(rig["case_id"].as_u64(), Some(id));
    assert!((rig["n"].as_f64().unwrap() - n_worst).abs() < 1e-12 * n_worst);
    // h = V^2 / (2 g) at 8.66 ft/s is 13.98 in ([D]: 3.610 (W/S)^(1/2)).
    assert!((rig["h_in"].as_f64().unwrap() - 13.98).abs() < 0.01, "{rig}");
    let (h, d, l) = (rig["h_m"].as_f64().unwrap(), rig["d_m"].as_f64().unwrap(), rig["lift_factor"].as_f64().unwrap());
    let we = NACA_WEIGHT_N * (h + (1.0 - l) * d) / (h + d);
    assert!((rig["effective_weight_n"].as_f64().unwrap() - we).abs() < 1e-9 * we);
    assert!((rig["n_j"].as_f64().unwrap() - force[id as usize] / we).abs() < 1e-12 * force[id as usize] / we);
}

/// Shards write their own compliance.json, and merging them gives the unsharded run's file.
#[test]
fn merged_shards_give_the_unsharded_compliance_file() {
    let dir = TempDir::new("regulatory-merge");
    let gear = gear_with_design(&dir, "gear.toml", "limit_load_factor = 4.0");
    let campaign = limit_campaign(&dir, "merge", &gear, "");
    let whole = dir.path("whole");
    run_ok(&campaign, &whole, &["--quiet"]);
    let mut shards = Vec::new();
    for k in 1..=3 {
        let out = dir.path(&format!("shard-{k}"));
        run_ok(&campaign, &out, &["--quiet", "--shard", &format!("{k}/3"), "--batch-size", "1"]);
        let c = compliance(&out);
        assert_eq!((c["shard"].as_str(), c["cases"].as_u64()), (Some(format!("{k}/3").as_str()), Some(2)));
        shards.push(out.to_str().unwrap().to_string());
    }
    let merged = dir.path("merged");
    let mut args = vec!["merge"];
    args.extend(shards.iter().map(String::as_str));
    args.extend(["--out", merged.to_str().unwrap()]);
    let o = touchdown().args(&args).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("compliance 14 CFR 25.473"));
    let (a, b) =
        (std::fs::read(whole.join("compliance.json")).unwrap(), std::fs::read(merged.join("compliance.json")).unwrap());
    assert!(a == b, "merged:\n{}\nunsharded:\n{}", String::from_utf8_lossy(&b), String::from_utf8_lossy(&a));
}

/// Every preset loads, cites its rule and tag, and runs; its compliance file is of its kind.
#[test]
fn every_preset_loads_and_runs() {
    let dir = TempDir::new("regulatory-presets");
    for (name, kind) in PRESETS {
        let path = root().join(format!("campaigns/{name}.toml"));
        let text = std::fs::read_to_string(&path).unwrap();
        let c = Campaign::load(&path, Overrides::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
        let reg = c.regulation.as_ref().unwrap_or_else(|| panic!("{name}: no [regulation]"));
        assert_eq!(reg.kind.as_str(), kind, "{name}");
        assert!(text.contains(&reg.tag), "{name}: the tag");
        assert!(text.contains("14 CFR") || name.starts_with("carrier"), "{name}: the regulation");
        if name.starts_with("part23") {
            assert!(text.contains("pre-Amdt 23-64 Part 23"), "{name}");
        }
        if name.starts_with("carrier") {
            assert!(text.contains("carrier-like, not MIL-A-8863 compliant") && text.contains("cable"), "{name}");
        }
        let out = dir.path(name);
        let summary = run_ok(&path, &out, &[]);
        assert!(summary.contains("compliance "), "{name}: {summary}");
        let comp = compliance(&out);
        assert_eq!(comp["kind"], kind, "{name}");
        assert_eq!(comp["cases"].as_u64(), Some(c.cases), "{name}");
        assert_eq!(comp["drop_rig"].is_object(), name.starts_with("part23"), "{name}");
        assert!(check(&comp, "cases_without_values")["worst"] == 0.0, "{name}: every case computed");
    }
}
