//! `touchdown fit` on synthetic drop tests that the engine itself produces (`touchdown case
//! --history`) with known keys: clean, it recovers the discharge coefficient, the polytropic
//! exponent and the upper bearing friction to 1e-4; with 1 % noise (seeded), within twice the
//! standard errors it reports; deterministic; bad drop tests and fit files refused with exit 2.
//!
//! The gear is the NACA 1154 gear with its strut inclined 12 deg, bearing friction 0.1 and seal
//! friction 400 N: the ground force's component across the inclined strut loads the bearings,
//! so the friction acts in every drop, and two sink rates (2.5 and 3.5 m/s) separate the
//! orifice's square law from the air spring's exponent. The friction fitted is the upper
//! bearing's coefficient and the seal's force.

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::common::{Mix, TempDir, root, touchdown};

/// The keys fitted, their true values and where the fit starts (the seal friction in N). The
/// lower bearing's coefficient stays at its value: from these tests it is nearly collinear with
/// the upper one's (correlation -0.99 when both are fitted), so only their combination is known.
const KEYS: [(&str, f64, f64); 4] = [
    ("strut.discharge_coefficient", 0.9, 0.8),
    ("strut.polytropic_exponent", 1.12, 1.25),
    ("strut.upper_bearing_friction", 0.1, 0.05),
    ("strut.seal_friction_n", 400.0, 200.0),
];

const SINK_RATES: [f64; 2] = [2.5, 3.5];

/// The channels of the synthetic tests, their history columns and the units they are written in
/// for the noisy test (with the factor from the history's unit).
const CHANNELS: [(&str, &str, &str, f64); 3] = [
    ("ground_force", "ground_force_n", "lbf", 1.0 / 4.4482216152605),
    ("stroke", "stroke_m", "in", 1.0 / 0.0254),
    ("upper_accel", "upper_accel_g", "gn", 1.0),
];

/// The inclined gear with friction, written into `dir`.
fn gear(dir: &TempDir) -> PathBuf {
    let text = std::fs::read_to_string(root().join("campaigns/gears/naca1154.toml")).unwrap();
    let mut out = String::new();
    for line in text.lines() {
        let line = match line.split('=').next().unwrap().trim() {
            "inclination" => "inclination = \"12 deg\"".to_string(),
            "upper_bearing_friction" => "upper_bearing_friction = 0.1".to_string(),
            "lower_bearing_friction" => "lower_bearing_friction = 0.1\nseal_friction = \"400 N\"".to_string(),
            _ => line.to_string(),
        };
        out += &line;
        out.push('\n');
    }
    let path = dir.path("gear.toml");
    std::fs::write(&path, out).unwrap();
    path
}

/// `touchdown case` histories of the gear at each sink rate: the synthetic drop tests.
fn synthetic_tests(dir: &TempDir, gear: &Path) -> Vec<PathBuf> {
    SINK_RATES
        .iter()
        .map(|s| {
            let csv = dir.path(&format!("clean-{s}.csv"));
            let out = touchdown()
                .args(["case", gear.to_str().unwrap(), "--rtol", "1e-10", "--history", csv.to_str().unwrap()])
                .arg(format!("--set=sink_rate_mps={s}"))
                .output()
                .unwrap();
            assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
            csv
        })
        .collect()
}

/// A fit file of the three keys over the tests `csvs` (channels given where `channels`).
fn fit_file(dir: &TempDir, name: &str, csvs: &[PathBuf], channels: bool) -> PathBuf {
    let mut text = "name = \"synthetic\"\ngear = \"gear.toml\"\n".to_string();
    for (key, _, start) in KEYS {
        text += &format!("\n[[keys]]\nkey = \"{key}\"\ninitial = {start}\nmin = 0.0\nmax = {}\n", 5.0 * start);
    }
    for (csv, s) in csvs.iter().zip(SINK_RATES) {
        text += &format!(
            "\n[[tests]]\ncsv = \"{}\"\nsink_rate = \"{s} m/s\"\n",
            csv.file_name().unwrap().to_str().unwrap()
        );
        if channels {
            text += "channels = [\"ground_force\", \"stroke\", \"upper_accel\"]\n";
        }
    }
    let path = dir.path(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// `touchdown fit FIT --out OUT` plus `extra`; panics unless it succeeds.
fn run_fit(fit: &Path, out: &Path, extra: &[&str]) -> Value {
    let o =
        touchdown().args(["fit", fit.to_str().unwrap(), "--out", out.to_str().unwrap()]).args(extra).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(out.join("fit.json")).unwrap()).unwrap()
}

/// (value, standard error) of each fitted key.
fn fitted(json: &Value) -> Vec<(f64, f64)> {
    json["keys"]
        .as_array()
        .unwrap()
        .iter()
        .map(|k| (k["value"].as_f64().unwrap(), k["standard_error"].as_f64().unwrap()))
        .collect()
}

#[test]
fn fit_recovers_keys_from_a_clean_synthetic_test_to_1e_4() {
    let dir = TempDir::new("fit-clean");
    let gear = gear(&dir);
    let csvs = synthetic_tests(&dir, &gear);
    let out = dir.path("out");
    let json = run_fit(&fit_file(&dir, "fit.toml", &csvs, true), &out, &[]);
    assert_eq!(json["converged"], true, "{json}");
    for ((key, truth, start), (value, _)) in KEYS.iter().zip(fitted(&json)) {
        let error = (value - truth).abs() / truth;
        assert!(error < 1e-4, "{key}: fitted {value}, true {truth} (relative error {error:.2e}, started at {start})");
    }
    let costs: Vec<f64> = json["cost_history"].as_array().unwrap().iter().map(|c| c.as_f64().unwrap()).collect();
    assert!(costs.last().unwrap() < &(costs[0] * 1e-6), "{costs:?}");

    // The fitted gear reads back with the fitted values, and is valid for `touchdown case`.
    let fitted_gear = out.join("naca1154-fitted.toml");
    let file = touchdown::gear::load_gear(&fitted_gear, &[]).unwrap();
    let s = file.gear.strut;
    let values = [s.discharge_coefficient, s.polytropic_exponent, s.upper_bearing_friction, s.seal_friction_n];
    for ((value, _), read) in fitted(&json).iter().zip(values) {
        assert_eq!(*value, read);
    }
    assert_eq!(s.lower_bearing_friction, 0.1, "keys not fitted keep their values");
    let text = std::fs::read_to_string(&fitted_gear).unwrap();
    // Each fitted key in place, the line it replaces kept as a comment above it.
    let c_d = "# was: discharge_coefficient = 0.9       # C_d used by the report (\"rounded approach orifices\")\n# fitted: standard error ";
    assert!(text.contains(c_d), "{text}");
    assert!(text.contains(&format!("\ndischarge_coefficient = {:?}\n", fitted(&json)[0].0)), "{text}");
    assert!(text.contains("# was: seal_friction = \"400 N\""), "{text}");

    // residuals.csv: a row per measured value; a plot per test and channel.
    // A row per measured value; those next to a jump of the model (none here, where the model's
    // jumps are the test's own, left out of the CSV) marked.
    let residuals = std::fs::read_to_string(out.join("residuals.csv")).unwrap();
    let left_out: u64 =
        json["tests"].as_array().unwrap().iter().map(|t| t["values_near_model_jumps_left_out"].as_u64().unwrap()).sum();
    let jumps: u64 =
        json["tests"].as_array().unwrap().iter().map(|t| t["rows_at_jumps_left_out"].as_u64().unwrap()).sum();
    assert!(jumps > 0, "case writes its events as jumps, and the fit leaves them out");
    assert_eq!(residuals.lines().filter(|l| l.ends_with(",0")).count() as u64, left_out);
    assert_eq!(residuals.lines().count() - 1, (json["points"].as_u64().unwrap() + left_out) as usize);
    for test in ["clean-2.5", "clean-3.5"] {
        for (channel, ..) in CHANNELS {
            for ext in ["svg", "png"] {
                let plot = out.join(format!("{test}-{channel}.{ext}"));
                assert!(std::fs::metadata(&plot).is_ok_and(|m| m.len() > 1000), "{}", plot.display());
            }
        }
    }
    let svg = std::fs::read_to_string(out.join("clean-2.5-stroke.svg")).unwrap();
    roxmltree::Document::parse(&svg).expect("the SVG parses");
}

/// Gaussian noise of standard deviation 1 % of each channel's range, seeded: the clean test
/// `csv` rewritten with its three channels in US units (and the time in ms).
fn noisy(csv: &Path, out: &Path, seed: u64) {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let mut mix = Mix(seed);
    let mut normal = move || {
        let (u1, u2) = (1.0 - mix.next(), mix.next());
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    };
    let ranges: Vec<f64> = CHANNELS
        .iter()
        .map(|(_, c, _, _)| {
            let j = col(c);
            let (lo, hi) = rows.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| (a.min(r[j]), b.max(r[j])));
            hi - lo
        })
        .collect();
    let mut text = "time [ms]".to_string();
    for (name, _, unit, _) in CHANNELS {
        text += &format!(",{name} [{unit}]");
    }
    text.push('\n');
    let t = col("t_s");
    for r in &rows {
        text += &format!("{:e}", r[t] * 1e3);
        for ((_, c, _, factor), range) in CHANNELS.iter().zip(&ranges) {
            text += &format!(",{:e}", (r[col(c)] + 0.01 * range * normal()) * factor);
        }
        text.push('\n');
    }
    std::fs::write(out, text).unwrap();
}

#[test]
fn fit_recovers_keys_from_noisy_tests_within_two_standard_errors_and_is_deterministic() {
    let dir = TempDir::new("fit-noisy");
    let gear = gear(&dir);
    let clean = synthetic_tests(&dir, &gear);
    let csvs: Vec<PathBuf> = clean
        .iter()
        .zip([11, 12])
        .map(|(c, seed)| {
            let path = dir.path(&format!("noisy-{seed}.csv"));
            noisy(c, &path, seed);
            path
        })
        .collect();
    let fit = fit_file(&dir, "fit.toml", &csvs, false);
    let (a, b) = (dir.path("a"), dir.path("b"));
    let json = run_fit(&fit, &a, &[]);
    assert_eq!(json["converged"], true, "{json}");
    for ((key, truth, _), (value, se)) in KEYS.iter().zip(fitted(&json)) {
        assert!((value - truth).abs() < 2.0 * se, "{key}: fitted {value} +- {se}, true {truth}");
        // 1 % noise on thousands of values: a standard error of a small fraction of the value.
        assert!(se > 0.0 && se < 0.1 * truth, "{key}: standard error {se}");
    }
    // Weighted by 1 / range, the 1 % noise is a residual of 0.01 per value: s^2 near 1e-4.
    let s2 = json["residual_variance"].as_f64().unwrap();
    assert!((0.8e-4..1.2e-4).contains(&s2), "residual variance {s2}");
    for test in json["tests"].as_array().unwrap() {
        assert_eq!(test["channels"][0]["unit"], "lbf");
        assert_eq!(test["channels"][0]["weight_from"], "range");
    }

    // The same fit on one thread gives the same bytes.
    run_fit(&fit, &b, &["--threads", "1"]);
    for file in ["fit.json", "residuals.csv", "naca1154-fitted.toml"] {
        assert!(std::fs::read(a.join(file)).unwrap() == std::fs::read(b.join(file)).unwrap(), "{file} differs");
    }
}

/// Largest relative error of the fitted keys of `json` from the true values.
fn largest_error(json: &Value) -> f64 {
    KEYS.iter().zip(fitted(json)).map(|((_, truth, _), (value, _))| (value - truth).abs() / truth).fold(0.0, f64::max)
}

/// On the GPU path (`--device gpu`, f32: the candidates' landings sampled at the tests' times,
/// rtol 1e-5, differences over 1e-3 of each key): the clean tests' keys recovered to
/// `GPU_CLEAN_TOL`, where f32's rounding of the model (some 1e-6 of a channel's range per
/// value) bounds it, not the f64 path's 1e-4; on the noisy tests each key within the CPU fit's
/// standard error of the CPU fit's value, with standard errors alike (within 10 %).
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn fit_on_the_gpu_recovers_the_clean_keys_and_agrees_with_the_cpu_within_standard_errors() {
    const GPU_CLEAN_TOL: f64 = 1e-3;
    let dir = TempDir::new("fit-gpu");
    let gear = gear(&dir);
    let clean = synthetic_tests(&dir, &gear);
    let json = run_fit(&fit_file(&dir, "clean.toml", &clean, true), &dir.path("clean"), &["--device", "gpu"]);
    assert_eq!(json["converged"], true, "{json}");
    assert_eq!((&json["device"]["device"], &json["device"]["precision"]), (&"gpu".into(), &"f32".into()), "{json}");
    assert_eq!(json["device"]["solver"]["rtol"], 1e-5);
    let error = largest_error(&json);
    eprintln!("clean tests on the GPU path: largest relative error {error:.2e}, {:?}", fitted(&json));
    assert!(error < GPU_CLEAN_TOL, "clean keys on the GPU path: {:?}", fitted(&json));

    let csvs: Vec<PathBuf> = clean
        .iter()
        .zip([11, 12])
        .map(|(c, seed)| {
            let path = dir.path(&format!("noisy-{seed}.csv"));
            noisy(c, &path, seed);
            path
        })
        .collect();
    let fit = fit_file(&dir, "noisy.toml", &csvs, false);
    let cpu = run_fit(&fit, &dir.path("cpu"), &["--device", "cpu"]);
    let gpu = run_fit(&fit, &dir.path("gpu"), &["--device", "gpu"]);
    assert_eq!(cpu["device"], serde_json::json!({ "device": "cpu", "precision": "f64" }));
    for ((key, ..), ((c, c_se), (g, g_se))) in KEYS.iter().zip(fitted(&cpu).into_iter().zip(fitted(&gpu))) {
        eprintln!("{key}: CPU {c} +- {c_se:.3e}, GPU {g} +- {g_se:.3e}, apart {:.2} SE", (g - c).abs() / c_se);
        assert!((g - c).abs() < c_se, "{key}: GPU {g} +- {g_se}, CPU {c} +- {c_se}");
        assert!((g_se / c_se - 1.0).abs() < 0.1, "{key}: standard errors {g_se} (GPU) and {c_se} (CPU)");
    }
}

/// `touchdown fit` on `fit` fails with exit 2; its message.
fn refused(fit: &Path, extra: &[&str]) -> String {
    let out = touchdown()
        .args(["fit", fit.to_str().unwrap(), "--out"])
        .arg(fit.with_extension("out"))
        .args(extra)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(!fit.with_extension("out").exists(), "nothing is written");
    stderr
}

#[test]
fn fit_refuses_bad_drop_tests_naming_file_column_and_row() {
    let dir = TempDir::new("fit-bad-csv");
    gear(&dir);
    let cases = [
        (
            "backwards",
            "time [s],stroke [in]\n0,0\n0.02,0.5\n0.01,0.9\n0.03,1.1\n",
            "row 4, column \"time [s]\"",
            "time goes back",
        ),
        ("no-unit", "time [s],stroke\n0,0\n0.01,0.5\n0.02,0.9\n", "row 1, column \"stroke\"", "no unit"),
        (
            "nan",
            "time [s],stroke [in]\n0,0\n0.01,NaN\n0.02,0.9\n",
            "row 3, column \"stroke [in]\"",
            "not a finite number",
        ),
        ("ragged", "time [s],stroke [in]\n0,0\n0.01\n0.02,0.9\n", "row 3, column \"stroke [in]\"", "no value"),
        (
            "too-long",
            "time [s],stroke [in]\n0,0\n0.01,0.5,7\n0.02,0.9\n",
            "row 3, column \"3 (past",
            "without a column",
        ),
        ("bad-number", "time [s],stroke [in]\n0,0\n0.01,0.5x\n", "row 3, column \"stroke [in]\"", "not a number"),
        ("wrong-unit", "time [s],stroke [lbf]\n0,0\n0.01,0.5\n", "row 1, column \"stroke [lbf]\"", "a length"),
    ];
    for (name, csv, place, problem) in cases {
        std::fs::write(dir.path(&format!("{name}.csv")), csv).unwrap();
        let fit = dir.path(&format!("{name}.toml"));
        let text = format!(
            "gear = \"gear.toml\"\n[[keys]]\nkey = \"strut.discharge_coefficient\"\n[[tests]]\ncsv = \"{name}.csv\"\nsink_rate_mps = 2.5\n"
        );
        std::fs::write(&fit, text).unwrap();
        let message = refused(&fit, &[]);
        assert!(message.contains(&format!("{name}.csv, {place}")), "{name}: {message}");
        assert!(message.contains(problem), "{name}: {message}");
    }
}

#[test]
fn fit_refuses_unknown_keys_and_an_adapter_it_would_ignore() {
    let dir = TempDir::new("fit-bad-key");
    gear(&dir);
    std::fs::write(dir.path("t.csv"), "time [s],stroke [in]\n0,0\n0.01,0.5\n0.02,0.9\n0.03,1.1\n").unwrap();
    let write = |name: &str, keys: &str, extra: &str| {
        let path = dir.path(name);
        std::fs::write(
            &path,
            format!("gear = \"gear.toml\"\n{extra}\n{keys}\n[[tests]]\ncsv = \"t.csv\"\nsink_rate_mps = 2.5\n"),
        )
        .unwrap();
        path
    };
    let key = "[[keys]]\nkey = \"strut.dischage_coefficient\"\n";
    let m = refused(&write("unknown.toml", key, ""), &[]);
    assert!(
        m.contains("unknown.toml: keys.0.key") && m.contains("did you mean \"strut.discharge_coefficient\""),
        "{m}"
    );
    let good = "[[keys]]\nkey = \"strut.discharge_coefficient\"\n";
    let m = refused(&write("top.toml", good, "iterations = 3"), &[]);
    assert!(m.contains("top.toml: iterations: unknown key"), "{m}");
    let m = refused(&write("landing.toml", "[[keys]]\nkey = \"sink_rate_mps\"\n", ""), &[]);
    assert!(m.contains("a landing condition"), "{m}");
    let path = dir.path("channel.toml");
    std::fs::write(
        &path,
        format!(
            "gear = \"gear.toml\"\n{good}\n[[tests]]\ncsv = \"t.csv\"\nsink_rate_mps = 2.5\nchannels = [\"strok\"]\n"
        ),
    )
    .unwrap();
    let m = refused(&path, &[]);
    assert!(m.contains("tests.0.channels.0") && m.contains("not a channel"), "{m}");
    let bounds = "[[keys]]\nkey = \"strut.discharge_coefficient\"\ninitial = 0.9\nmin = 1.0\n";
    let m = refused(&write("bounds.toml", bounds, ""), &[]);
    assert!(m.contains("bounds.toml: keys.0: needs min < max with initial between them"), "{m}");
    let path = dir.path("sets.toml");
    let test = "[[tests]]\ncsv = \"t.csv\"\nsink_rate_mps = 2.5\n";
    std::fs::write(
        &path,
        format!("gear = \"gear.toml\"\n{good}{test}set = {{ \"strut.discharge_coefficient\" = 0.7 }}\n"),
    )
    .unwrap();
    let m = refused(&path, &[]);
    assert!(m.contains("tests.0.set.\"strut.discharge_coefficient\": a fitted key"), "{m}");
    std::fs::write(&path, format!("gear = \"gear.toml\"\n{good}{test}noise = {{ stroke = \"1 lbf\" }}\n")).unwrap();
    let m = refused(&path, &[]);
    assert!(m.contains("tests.0.noise.stroke: lbf is a force, but the channel is a length"), "{m}");
    std::fs::write(dir.path("flat.csv"), "time [s],stroke [in],ground_force [N]\n0,0,5\n0.01,0.5,5\n").unwrap();
    std::fs::write(&path, format!("gear = \"gear.toml\"\n{good}[[tests]]\ncsv = \"flat.csv\"\nsink_rate_mps = 2.5\n"))
        .unwrap();
    let m = refused(&path, &[]);
    assert!(m.contains("flat.csv, row 1, column \"ground_force [N]\": constant"), "{m}");
    let m = refused(&write("adapter.toml", good, ""), &["--adapter", "llvmpipe"]);
    assert!(m.contains("--adapter \"llvmpipe\"") && m.contains("--device gpu"), "{m}");
    std::fs::copy(root().join("campaigns/gears/wahi-example.toml"), dir.path("pin.toml")).unwrap();
    let knot = "[[keys]]\nkey = \"strut.metering_pin.clearance.1\"\n";
    std::fs::write(&path, format!("gear = \"pin.toml\"\n{knot}{test}")).unwrap();
    let m = refused(&path, &[]);
    assert!(m.contains("sets.toml: keys.0.key") && m.contains("one number of an array"), "{m}");
}

// A tire regime's coefficient has no setter of its own (the reader derives the regimes' breaks
// from it): the fit sets it through the gear reader, starts from the file's value ("78.6e3 lb")
// and writes the fitted value into its entry of `loading`.
#[test]
fn fit_recovers_a_tire_regime_coefficient_through_the_gear_reader() {
    let dir = TempDir::new("fit-tire");
    let gear = gear(&dir);
    let csv = dir.path("tire.csv");
    let truth_lb = 80.0e3;
    let o = touchdown()
        .args(["case", gear.to_str().unwrap(), "--rtol", "1e-10", "--history", csv.to_str().unwrap()])
        .arg(format!("--set=tire.loading.0.coefficient={truth_lb} lb"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let keys = "[[keys]]\nkey = \"tire.loading.0.coefficient\"\n[[keys]]\nkey = \"strut.discharge_coefficient\"\ninitial = 0.8\n";
    let test = "[[tests]]\ncsv = \"tire.csv\"\nsink_rate = \"11.63 ft/s\"\nchannels = [\"ground_force\", \"stroke\"]\n";
    let fit = dir.path("tire.toml");
    std::fs::write(&fit, format!("name = \"tire\"\ngear = \"gear.toml\"\n{keys}{test}")).unwrap();
    let out = dir.path("out");
    let json = run_fit(&fit, &out, &[]);
    let initial = json["keys"][0]["initial"].as_f64().unwrap();
    assert!((initial / (78.6e3 * 4.4482216152605) - 1.0).abs() < 1e-12, "started at {initial} N, not the file's");
    let truth = [truth_lb * 4.4482216152605, 0.9];
    for ((value, _), truth) in fitted(&json).into_iter().zip(truth) {
        assert!((value / truth - 1.0).abs() < 1e-4, "fitted {value}, true {truth}");
    }
    let file = touchdown::gear::load_gear(&out.join("naca1154-fitted.toml"), &[]).unwrap();
    let text = std::fs::read_to_string(out.join("naca1154-fitted.toml")).unwrap();
    assert!(text.contains(&format!("{{ coefficient_n = {:?}, exponent = 1.34 }}", fitted(&json)[0].0)), "{text}");
    assert_eq!(file.gear.strut.discharge_coefficient, fitted(&json)[1].0);
}
