//! `touchdown optimize` on the shipped optimisation files: the NACA 1154 pin of Wahi's §6 at
//! the 11.63 ft/s design drop, checked by re-running the written gear file through
//! `touchdown case`; the trade-off between the pin of one design point and the pin of a weight
//! x sink-rate grid; determinism for a seed; the GPU path; bad files; pin knots scattered by a
//! campaign.
//!
//! The GPU test is ignored where `build.rs` finds no GPU driver, and runs (and fails without
//! one) under `CI=true` or `TOUCHDOWN_REQUIRE_GPU=1`.

use std::path::{Path, PathBuf};
use std::process::Output;

use crate::common::{TempDir, root, rows, touchdown};

const SINGLE: &str = "campaigns/naca1154-pin-optimize.toml";
const GRID: &str = "campaigns/naca1154-pin-grid-optimize.toml";
/// The NACA 1154 gear's strut.max_stroke, 0.6 ft.
const MAX_STROKE_M: f64 = 0.6 * 0.3048;

fn optimize(file: &str, out: &Path, extra: &[&str]) -> Output {
    let o = touchdown()
        .args(["-q", "optimize", file, "--out", out.to_str().unwrap()])
        .args(extra)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{file}: {}\n{}",
        String::from_utf8_lossy(&o.stderr),
        String::from_utf8_lossy(&o.stdout)
    );
    o
}

fn summary(out: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap()
}

/// `touchdown case GEAR --json` with `sets`.
fn case(gear: &Path, sets: &[String]) -> serde_json::Value {
    let mut cmd = touchdown();
    cmd.args(["case", gear.to_str().unwrap(), "--json"]);
    for s in sets {
        cmd.args(["--set", s]);
    }
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// The shipped pin reaches a strut efficiency of at least 0.85 at the design drop from the
/// orifice plate's 0.705, and the written gear file gives it, without bottoming, through
/// `touchdown case`; the page shows the load-stroke curves before and after.
#[test]
fn naca_pin_reaches_085_without_bottoming() {
    let dir = TempDir::new("opt-naca");
    let out = dir.path("out");
    optimize(SINGLE, &out, &["--device", "cpu"]);
    let s = summary(&out);
    let base = s["baseline"]["objective"].as_f64().unwrap();
    let best = s["optimum"]["objective"].as_f64().unwrap();
    assert!((base - 0.705).abs() < 0.001, "today's orifice: {base}");
    assert!(best >= 0.85 && s["optimum"]["feasible"] == true, "{best}");
    let gear = out.join("gear.toml");
    let run = case(&gear, &[]);
    assert_eq!(run["status"], "ok", "no bottoming");
    assert_eq!(run["strut_efficiency"].as_f64(), Some(best), "the file gives the optimum, bit for bit");
    assert!(run["max_stroke_m"].as_f64().unwrap() <= MAX_STROKE_M);
    assert_eq!(run["sink_rate_mps"].as_f64(), Some(11.63 * 0.3048));
    let text = std::fs::read_to_string(&gear).unwrap();
    assert!(text.contains("# was: orifice_area = \"0.0005585 ft^2\"") && text.contains("\nmetering_pin = {"), "{text}");
    assert!(text.starts_with("# Optimised by touchdown optimize"), "{text}");
    // The load-stroke plot holds both curves, and the page inlines it.
    let svg = std::fs::read_to_string(out.join("load_stroke.svg")).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let lines = doc.descendants().filter(|n| n.has_tag_name("polyline")).count();
    assert!(lines >= 2, "{lines} polylines");
    assert!(svg.contains("the gear file (strut_efficiency 0.7051)") && svg.contains("optimised (strut_efficiency"));
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("<figure id=\"load_stroke\">") && html.contains("<figure id=\"objective\">"));
    let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
    assert_eq!(history.lines().count(), 2 + 61, "header, units, generations 0 to 60");
}

/// The grid conditions of the grid file, as `--set` arguments, with their weights.
fn grid_conditions() -> Vec<(Vec<String>, f64)> {
    let sinks = [("6 ft/s", 0.4), ("8 ft/s", 0.3), ("10 ft/s", 0.2), ("11.63 ft/s", 0.1)];
    let masses = [("1900 lb", 0.3), ("2150 lb", 0.4), ("2411 lb", 0.3)];
    let mut out = Vec::new();
    for (s, ws) in sinks {
        for (m, wm) in masses {
            out.push((vec![format!("sink_rate={s}"), format!("mass.upper={m}"), "lift_factor=1".into()], ws * wm));
        }
    }
    out
}

/// The weighted strut efficiency of `gear` over the grid, landing by landing through `case`.
fn on_grid(gear: &Path) -> f64 {
    let (mut sum, mut weights) = (0.0, 0.0);
    for (sets, w) in grid_conditions() {
        let run = case(gear, &sets);
        assert_eq!(run["status"], "ok", "{sets:?}");
        sum += w * run["strut_efficiency"].as_f64().unwrap();
        weights += w;
    }
    sum / weights
}

/// Wahi's trade-off: the pin optimised over the weight x sink-rate grid beats the pin of the
/// single design point on the grid's weighted efficiency, and loses to it at that point.
#[test]
fn grid_pin_trades_design_point_for_the_grid() {
    let dir = TempDir::new("opt-grid");
    let (single, grid) = (dir.path("single"), dir.path("grid"));
    optimize(SINGLE, &single, &["--device", "cpu"]);
    optimize(GRID, &grid, &["--device", "cpu"]);
    let (single_gear, grid_gear) = (single.join("gear.toml"), grid.join("gear.toml"));
    let (single_on_grid, grid_on_grid) = (on_grid(&single_gear), on_grid(&grid_gear));
    let reported = summary(&grid)["optimum"]["objective"].as_f64().unwrap();
    assert!((grid_on_grid - reported).abs() < 1e-12, "{grid_on_grid} against summary.json's {reported}");
    assert!(grid_on_grid > single_on_grid + 0.01, "on the grid: {grid_on_grid} against {single_on_grid}");
    let at_design = |g: &PathBuf| case(g, &[])["strut_efficiency"].as_f64().unwrap();
    let (single_there, grid_there) = (at_design(&single_gear), at_design(&grid_gear));
    assert!(single_there > grid_there + 0.01, "at 11.63 ft/s: {single_there} against {grid_there}");
}

/// A monotone pin given by its diametral clearance, with a minimum pin diameter, and a gear key
/// beside it, for the least peak ground force: the file holds both within their bounds and
/// gives the optimum through `touchdown case`.
#[test]
fn a_clearance_pin_and_a_gear_key_minimise_the_peak_load() {
    let dir = TempDir::new("opt-keys");
    let gear = root().join("campaigns/gears/naca1154.toml");
    let file = dir.path("keys.toml");
    let body = format!(
        r#"name = "keys"
gear = "{}"
objective = "peak_ground_force_n"
[pin]
knots = 6
variable = "clearance"
orifice_diameter = "0.5 in"
min_pin_diameter = "0.1 in"
min_clearance = "0.02 in"
shape = "monotone"
[[variables]]
key = "strut.air_pressure"
min = "5000 lb/ft^2"
max = "8000 lb/ft^2"
[[conditions]]
sink_rate = "11.63 ft/s"
[search]
population = 20
generations = 25
"#,
        gear.display()
    );
    std::fs::write(&file, body).unwrap();
    let out = dir.path("out");
    optimize(file.to_str().unwrap(), &out, &["--device", "cpu"]);
    let s = summary(&out);
    let (best, base) = (s["optimum"]["objective"].as_f64().unwrap(), s["baseline"]["objective"].as_f64().unwrap());
    assert!(best < 0.9 * base, "{best} N against {base} N");
    let run = case(&out.join("gear.toml"), &[]);
    assert_eq!(run["peak_ground_force_n"].as_f64(), Some(best));
    assert_eq!(run["status"], "ok");
    let floats = |v: &serde_json::Value| v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect::<Vec<_>>();
    let (areas, clearances) = (floats(&s["pin"]["area_m2"]), floats(&s["pin"]["clearance_m"]));
    assert!(areas.windows(2).all(|w| w[1] <= w[0]), "monotone: {areas:?}");
    let inch = 0.0254;
    assert!(clearances.iter().all(|c| (0.02 * inch..=0.4 * inch).contains(c)), "{clearances:?}");
    let pressure = s["variables"][0]["value"].as_f64().unwrap();
    let psf = 4.4482216152605 / (0.3048 * 0.3048);
    assert!((5000.0 * psf..=8000.0 * psf).contains(&pressure), "{pressure} Pa");
    let text = std::fs::read_to_string(out.join("gear.toml")).unwrap();
    assert!(text.contains(&format!("\nair_pressure_pa = {pressure:?}\n")), "{text}");
    assert!(text.contains("# was: air_pressure = \"6264 lb/ft^2\""), "{text}");
}

/// The same seed gives the same search and the same gear file; another seed another search.
#[test]
fn a_seed_fixes_the_result() {
    let dir = TempDir::new("opt-seed");
    let run = |name: &str, seed: &str| {
        let out = dir.path(name);
        optimize(SINGLE, &out, &["--device", "cpu", "--seed", seed, "--generations", "15"]);
        let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
        // Every column but the elapsed time.
        let kept: Vec<String> = history.lines().map(|l| l.rsplit_once(',').map_or(l, |(a, _)| a).to_string()).collect();
        (std::fs::read_to_string(out.join("gear.toml")).unwrap(), kept)
    };
    let (a, b, c) = (run("a", "7"), run("b", "7"), run("c", "8"));
    assert_eq!(a, b);
    assert_ne!(a.1, c.1);
}

/// The GPU path runs the search (f32), the same for a seed, and the gear file it writes holds
/// up on the CPU path.
#[test]
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
fn the_gpu_path_optimises_too() {
    let dir = TempDir::new("opt-gpu");
    let (out, again) = (dir.path("out"), dir.path("again"));
    optimize(SINGLE, &out, &["--device", "gpu"]);
    optimize(SINGLE, &again, &["--device", "gpu"]);
    let gear = |d: &Path| std::fs::read_to_string(d.join("gear.toml")).unwrap();
    assert_eq!(gear(&out), gear(&again), "the same seed on the GPU path");
    let s = summary(&out);
    assert_eq!(s["device"], "gpu");
    assert_eq!(s["precision"], "f32");
    let best = s["optimum"]["objective"].as_f64().unwrap();
    let run = case(&out.join("gear.toml"), &[]);
    let cpu = run["strut_efficiency"].as_f64().unwrap();
    assert!(best >= 0.85 && cpu >= 0.85, "gpu {best}, cpu {cpu}");
    assert!((best - cpu).abs() < 0.01, "gpu {best}, cpu {cpu}");
    assert_eq!(run["status"], "ok");
}

/// `--device auto` measures the paths on the first generation (480 landings of the grid), and
/// that decides for the search alone: fewer cases than a calibration's are not kept for later
/// runs, which would take them for their own campaign's.
#[test]
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
fn auto_keeps_no_figures_measured_on_one_generation() {
    let dir = TempDir::new("opt-auto");
    let cache = dir.path("cache");
    let o = touchdown()
        .args(["optimize", GRID, "--out", dir.path("out").to_str().unwrap(), "--generations", "41"])
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .env("XDG_CACHE_HOME", &cache)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("device auto:") && err.contains("measured now") && err.contains("480 cases"), "{err}");
    assert!(!err.contains("kept in"), "{err}");
    assert!(!cache.join("touchdown/calibration.json").exists(), "one generation's figures were kept");
}

/// A bad optimisation file is refused with exit 2, a message naming the file and the key, and
/// nothing written.
#[test]
fn bad_files_name_the_key() {
    let dir = TempDir::new("opt-bad");
    let good = std::fs::read_to_string(root().join(SINGLE)).unwrap();
    let gear = root().join("campaigns/gears/naca1154.toml");
    let good = good.replace("gear = \"gears/naca1154.toml\"", &format!("gear = \"{}\"", gear.display()));
    let cases: [(&str, &str, &str); 9] = [
        ("knots = 8", "knot = 8", "pin.knot: unknown key; did you mean \"knots\"?"),
        ("knots = 8", "knots = 40", "pin.knots: expected a whole number from 2 to 16, got 40"),
        ("objective = \"strut_efficiency\"", "objective = \"efficiency\"", "objective: unknown metric \"efficiency\""),
        ("max_area = \"0.5 in^2\"", "max_area = \"0.01 in^2\"", "pin.max_area: must exceed the lower bound"),
        ("min_area = \"0.02 in^2\"", "min_area = 0.02", "pin.min_area: expected an area with its unit"),
        ("sink_rate = \"11.63 ft/s\"", "sink_rat = \"11.63 ft/s\"", "conditions.0.sink_rat: "),
        ("max_stroke = \"0.6 ft\"", "max_stroke = \"0.7 ft\"", "constraints.max_stroke: must be positive and at most"),
        ("population = 40", "population = 2", "search.population: expected a whole number from 4"),
        ("variable = \"area\"", "variable = \"clearance\"", "pin.min_area: is not used with variable = \"clearance\""),
    ];
    for (from, to, expected) in cases {
        assert!(good.contains(from), "{from}");
        let path = dir.path("bad.toml");
        std::fs::write(&path, good.replace(from, to)).unwrap();
        let out = dir.path("out");
        let o = touchdown()
            .args(["optimize", path.to_str().unwrap(), "--device", "cpu", "--out", out.to_str().unwrap()])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{to}: {err}");
        assert!(err.contains(&format!("{}: {expected}", path.display())), "{to}: {err}");
        assert!(!out.exists(), "{to}: nothing written");
    }
}

/// A campaign scatters one knot of a metering pin (`strut.metering_pin.area.3`, with units,
/// and its SI form `area_m2.3`), and each case is the landing that `touchdown case --set` of
/// that knot gives.
#[test]
fn campaigns_scatter_pin_knots() {
    let dir = TempDir::new("opt-knots");
    let naca = std::fs::read_to_string(root().join("campaigns/gears/naca1154.toml")).unwrap();
    let pin = "metering_pin = { stroke = [\"0 in\", \"2 in\", \"4 in\", \"7.2 in\"], area = [\"0.06 in^2\", \"0.15 in^2\", \"0.12 in^2\", \"0.08 in^2\"] }";
    let line = naca.lines().find(|l| l.starts_with("orifice_area =")).unwrap();
    let gear = dir.path("pin.toml");
    std::fs::write(&gear, naca.replace(line, pin)).unwrap();
    for (key, span) in [
        ("strut.metering_pin.area.3", "min = \"0.05 in^2\", max = \"0.12 in^2\""),
        ("strut.metering_pin.area_m2.3", "min = 3e-5, max = 8e-5"),
    ] {
        let campaign = dir.path("knot.toml");
        let body = format!(
            "name = \"knot\"\ngear = \"{}\"\ncases = 8\nseed = 3\n[inputs]\nsink_rate = {{ dist = \"fixed\", value = \"11.63 ft/s\" }}\n\"{key}\" = {{ dist = \"uniform\", {span} }}\n",
            gear.display()
        );
        std::fs::write(&campaign, body).unwrap();
        let out = dir.path(&format!("out-{key}"));
        let o = touchdown()
            .args(["-q", "run", campaign.to_str().unwrap(), "--device", "cpu", "--out", out.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(o.status.success(), "{key}: {}", String::from_utf8_lossy(&o.stderr));
        let (names, table) = rows(&out.join("cases.parquet"));
        let col = |name: &str| names.iter().position(|n| n == name).unwrap_or_else(|| panic!("{name} in {names:?}"));
        let (k, f) = (col(key), col("peak_ground_force_n"));
        let mut forces = Vec::new();
        for row in table.iter().take(3) {
            let cells: Vec<&str> = row.split('|').collect();
            // The sampled value in the key's unit: m^2 either way (a bare quantity is SI).
            let set = format!("strut.metering_pin.area_m2.3={}", cells[k]);
            let run = case(&gear, &["sink_rate=11.63 ft/s".to_string(), set]);
            assert_eq!(format!("{:?}", run["peak_ground_force_n"].as_f64().unwrap()), cells[f], "{key}");
            forces.push(cells[f].to_string());
        }
        forces.dedup();
        assert!(forces.len() > 1, "the knot changes the landing: {forces:?}");
    }
}
