//! `touchdown band-pass` (Bendix SN-64-1's simplified model) on the shipped
//! `a3j1-simplified.toml`: the text and JSON results against the library, the sweep, the time
//! history, and bad input (the valve's gear keys through `band-pass` and `case`, the flags).

use std::path::{Path, PathBuf};

use serde_json::Value;
use touchdown::analytic::band_pass::{HalfSine, Simplified, TransientOptions, null_pressures, transient};
use touchdown::units::{INCH, LBF};

use crate::cli::{stderr, stdout, touchdown};
use crate::common::TempDir;

const GEAR: &str = "campaigns/gears/a3j1-simplified.toml";
const PSI: f64 = LBF / (INCH * INCH);

fn json_of(args: &[&str]) -> Value {
    let o = touchdown(args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    serde_json::from_str(&stdout(&o)).expect("one JSON object")
}

/// The shipped gear with one line replaced (`None`: removed), in a temporary folder.
fn edited(dir: &TempDir, name: &str, line_start: &str, replacement: Option<&str>) -> PathBuf {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(GEAR)).unwrap();
    assert!(text.lines().any(|l| l.starts_with(line_start)), "{line_start} is in the shipped gear");
    let out: Vec<&str> =
        text.lines().filter_map(|l| if l.starts_with(line_start) { replacement } else { Some(l) }).collect();
    let path = dir.path(name);
    std::fs::write(&path, out.join("\n")).unwrap();
    path
}

/// The lines: the null, the opening differential, eq. 12, the eigenvalues' structure and both
/// transients with their ratio.
#[test]
fn band_pass_prints_the_simplified_model() {
    let o = touchdown(&["band-pass", GEAR]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    for want in [
        "(P1-P3)0 = 35.2667 psi",
        "R/Ap3 = 127.3885 psi",
        "shut at the null",
        "eq. 12: ",
        "2 real, 1 complex pair",
        "locked",
        "band-pass",
    ] {
        assert!(out.contains(want), "{want:?} not in:\n{out}");
    }
    assert!(out.lines().any(|l| l.starts_with("ratio ")), "{out}");
    let locked = stdout(&touchdown(&["band-pass", GEAR, "--locked"]));
    assert!(!locked.lines().any(|l| l.starts_with("ratio ")), "--locked runs the locked transient only:\n{locked}");
}

/// The JSON's numbers are the library's, bit for bit, on the gear as the command reads it.
#[test]
fn band_pass_json_is_the_library() {
    let j = json_of(&["band-pass", GEAR, "--json", "--stroke-rate", "125in/s", "--duration", "4 ms"]);
    let file = touchdown::gear::load_gear(&Path::new(env!("CARGO_MANIFEST_DIR")).join(GEAR), &[]).unwrap();
    let m = Simplified::from_gear(&file.gear, 0.0).unwrap();
    let input = HalfSine { stroke_rate_mps: 125.0 * INCH, amplitude_m: 0.141 * INCH, duration_s: 4e-3 };
    let null = null_pressures(&m, input.stroke_rate_mps);
    assert_eq!(j["null_across_plunger_pa"].as_f64(), Some(null.across_plunger_pa));
    let locked = transient(&m, &TransientOptions::new(input, true));
    let active = transient(&m, &TransientOptions::new(input, false));
    assert_eq!(j["locked"]["max_rise_pa"].as_f64(), Some(locked.max_rise_pa));
    assert_eq!(j["band_pass"]["max_rise_pa"].as_f64(), Some(active.max_rise_pa));
    assert_eq!(j["band_pass"]["openings"].as_u64(), Some(active.openings as u64));
    assert_eq!(j["ratio"].as_f64(), Some(active.max_rise_pa / locked.max_rise_pa));
    assert_eq!(j["two_real_one_complex_pair"], Value::Bool(true));
    assert_eq!(j["eigenvalues"].as_array().map(Vec::len), Some(4));
    // The report's 35 psi null (p. 3-19) and 2400 psi locked rise (p. 3-25), as validate has them.
    assert!((j["null_across_plunger_pa"].as_f64().unwrap() / PSI / 35.0 - 1.0).abs() < 0.03);
    assert!((j["locked"]["max_rise_pa"].as_f64().unwrap() / PSI / 2400.0 - 1.0).abs() < 0.15);
    assert_eq!(j["band_pass"]["reached_end"], Value::Bool(true));
}

/// A sweep gives one row per value, each that of a run with the value set; a larger preload
/// raises the band-pass rise (Fig. 3-7A).
#[test]
fn band_pass_sweep_rows() {
    let j = json_of(&["band-pass", GEAR, "--json", "--sweep", "strut.band_pass.preload=50lb, 100lb"]);
    let rows = j["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    assert_eq!((rows[0]["value"].as_str(), rows[1]["value"].as_str()), (Some("50lb"), Some("100lb")));
    let single = json_of(&["band-pass", GEAR, "--json", "--set", "strut.band_pass.preload=50lb"]);
    assert_eq!(rows[0]["band_pass"], single["band_pass"]);
    let rise = |r: &Value| r["band_pass"]["max_rise_pa"].as_f64().unwrap();
    assert!(rise(&rows[0]) < rise(&rows[1]));
    let text = stdout(&touchdown(&["band-pass", GEAR, "--sweep", "strut.band_pass.spring_rate=50lb/in,250lb/in"]));
    assert_eq!(text.lines().filter(|l| l.starts_with("50lb/in") || l.starts_with("250lb/in")).count(), 2, "{text}");
}

/// The history: a header, the rows in time order from 0 to the end, the plunger seated at the
/// start and lifted somewhere.
#[test]
fn band_pass_history_csv() {
    let dir = TempDir::new("band-pass-history");
    let path = dir.path("valve.csv");
    let o = touchdown(&["band-pass", GEAR, "--history", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t_s,stroke_rate_mps,p1_minus_p2_pa,p3_minus_p2_pa,lift_m,lift_rate_mps,seated"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert!(rows.windows(2).all(|w| w[1][0] >= w[0][0]));
    assert_eq!((rows[0][0], rows[0][6]), (0.0, 1.0));
    assert!((rows.last().unwrap()[0] - 0.012).abs() < 1e-12, "three 4 ms durations");
    assert!(rows.iter().any(|r| r[6] == 0.0 && r[4] > 0.0));
    let bad = touchdown(&["band-pass", GEAR, "--history", dir.path("valve.parquet").to_str().unwrap()]);
    assert_eq!(bad.status.code(), Some(2));
}

/// The valve's gear keys: a missing preload, a negative inlet area and a preload without a
/// spring are exit 2 naming the key, through `band-pass` and `case` alike.
#[test]
fn band_pass_gear_key_errors_name_the_key() {
    let dir = TempDir::new("band-pass-keys");
    let cases = [
        (edited(&dir, "no-preload.toml", "preload =", None), "strut.band_pass.preload: missing required key"),
        (
            edited(&dir, "negative-inlet.toml", "inlet_area =", Some("inlet_area = \"-0.01 in^2\"")),
            "strut.band_pass.inlet_area: must be > 0",
        ),
        (
            edited(&dir, "no-spring.toml", "spring_rate =", None),
            "strut.band_pass.spring_rate: is missing or 0, but preload is given",
        ),
    ];
    for (path, message) in &cases {
        for command in ["band-pass", "case"] {
            let o = touchdown(&[command, path.to_str().unwrap()]);
            assert_eq!(o.status.code(), Some(2), "{command} {}: {}", path.display(), stderr(&o));
            assert!(stderr(&o).contains(message), "{command}: {message:?} not in {}", stderr(&o));
        }
    }
}

/// Bad flags and a gear without a valve: exit 2, naming the flag or the table.
#[test]
fn band_pass_bad_flags() {
    for (args, message) in [
        (vec!["band-pass", "campaigns/gears/a3j1.toml"], "has no band-pass valve: add a [strut.band_pass] table"),
        (vec!["band-pass", GEAR, "--duration", "3 psi"], "--duration 3 psi: expected a time"),
        (vec!["band-pass", GEAR, "--stroke-rate", "0 in/s"], "--stroke-rate 0 in/s: must be positive"),
        (
            vec!["band-pass", GEAR, "--sweep", "strut.band_pass.preload"],
            "--sweep strut.band_pass.preload: expected KEY=V1,V2",
        ),
        (vec!["band-pass", GEAR, "--sweep", "strut.band_pass.preload=50lb,,100lb"], "a value between every comma"),
        (vec!["band-pass", GEAR, "--sweep", "strut.band_pass.preload=50lb,-1lb"], "strut.band_pass.preload"),
    ] {
        let o = touchdown(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(message), "{args:?}: {message:?} not in {}", stderr(&o));
    }
}
