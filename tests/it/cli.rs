//! The `touchdown` binary end to end (docs/reference.md): `case`, `validate`, `bench`, `adapters`,
//! `completions`, the global flags (`-q`, `-v`, `--threads`), the choice of `--device auto`
//! without a driver, suggestions, exit codes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use crate::common::METRICS;

const GEAR: &str = "campaigns/gears/naca1154.toml";
const FT: f64 = 0.3048;

/// The binary run with `args` in the repository's folder.
pub(crate) fn touchdown(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_touchdown"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the touchdown binary runs")
}

/// Its standard output as text.
pub(crate) fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Its standard error as text.
pub(crate) fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh temporary directory, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(test: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("touchdown-cli-{}-{test}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }
    fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
    fn entries(&self) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(&self.0)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Run `case GEAR ... --json`, require exit 0, and parse the single JSON object.
fn case_json(gear: &str, extra: &[&str]) -> serde_json::Map<String, serde_json::Value> {
    let mut args = vec!["case", gear];
    args.extend_from_slice(extra);
    args.push("--json");
    let o = touchdown(&args);
    assert!(o.status.success(), "{args:?}: exit {:?}\nstderr: {}", o.status.code(), stderr(&o));
    let text = stdout(&o);
    let lines: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "--json must print exactly one JSON object, got:\n{text}");
    match serde_json::from_str::<serde_json::Value>(lines[0]).expect("stdout is valid JSON") {
        serde_json::Value::Object(m) => m,
        v => panic!("expected a JSON object, got {v}"),
    }
}

fn num(m: &serde_json::Map<String, serde_json::Value>, key: &str) -> f64 {
    m.get(key).and_then(serde_json::Value::as_f64).unwrap_or_else(|| panic!("{key} is not a number: {:?}", m.get(key)))
}

/// Assert a bad-input exit: code 2, stderr containing every `needles`, and nothing written.
fn assert_bad_input(args: &[&str], needles: &[&str], dir: &TempDir) {
    let o = touchdown(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: expected exit 2\nstderr: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: stderr should mention {n:?}, got: {err}");
    }
    assert!(o.stdout.is_empty() || !stdout(&o).contains("peak_ground_force_n"), "{args:?}: printed results");
    let left: Vec<String> = dir.entries().into_iter().filter(|n| n.starts_with("h.") || n.starts_with('.')).collect();
    assert!(left.is_empty(), "{args:?}: wrote {left:?} despite bad input");
}

// Guards the JSON shape of `case`: every §5 metric, status ok, finite values, the gear's sink rate.
#[test]
fn case_json_has_contract_metrics_and_gear_sink_rate() {
    let m = case_json(GEAR, &[]);
    assert_eq!(m.get("status").and_then(|v| v.as_str()), Some("ok"), "status: {:?}", m.get("status"));
    for key in METRICS {
        let v = num(&m, key);
        assert!(v.is_finite(), "{key} = {v} is not finite");
    }
    let sink = num(&m, "sink_rate_mps");
    assert!((sink - 11.63 * FT).abs() < 1e-9, "sink_rate_mps = {sink}, expected 11.63 ft/s = {}", 11.63 * FT);
    assert!(num(&m, "peak_ground_force_n") > 0.0 && num(&m, "max_stroke_m") > 0.0);
}

// Guards that --set reaches the simulation: sink rate override and the C_d trend of NACA 1154.
#[test]
fn case_set_overrides_change_results() {
    let base = case_json(GEAR, &[]);
    let slow = case_json(GEAR, &["--set", "sink_rate_mps=2.7", "--set", "lift_factor=1"]);
    assert!((num(&slow, "sink_rate_mps") - 2.7).abs() < 1e-12, "sink_rate_mps = {}", num(&slow, "sink_rate_mps"));
    assert!(
        num(&slow, "peak_ground_force_n") < num(&base, "peak_ground_force_n"),
        "a slower sink must lower the peak ground force: {} vs {}",
        num(&slow, "peak_ground_force_n"),
        num(&base, "peak_ground_force_n")
    );
    let at = |cd: &str| {
        let set = format!("strut.discharge_coefficient={cd}");
        num(
            &case_json(GEAR, &["--set", "sink_rate_mps=2.7", "--set", "lift_factor=1", "--set", &set]),
            "peak_upper_accel_g",
        )
    };
    let (low_cd, high_cd) = (at("0.7"), at("0.9"));
    assert!(low_cd > high_cd, "C_d 0.7 must raise peak_upper_accel_g over C_d 0.9: {low_cd} vs {high_cd}");
}

// Guards the human-readable table of `case`.
#[test]
fn case_table_output() {
    let o = touchdown(&["case", GEAR]);
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("status"), "no status in:\n{out}");
    assert!(out.contains("peak_ground_force_n"), "no peak_ground_force_n in:\n{out}");
}

// Guards --history: readable Parquet with the expected columns and time order, CSV header, no temp leftovers.
#[test]
fn case_history_parquet_and_csv() {
    use arrow_array::{Array, Float64Array};
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

    let dir = TempDir::new("history");
    let pq = dir.path("h.parquet");
    let o = touchdown(&["case", GEAR, "--history", pq.to_str().unwrap()]);
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), stderr(&o));
    let reader = ParquetRecordBatchReaderBuilder::try_new(std::fs::File::open(&pq).unwrap()).unwrap().build().unwrap();
    let (mut rows, mut t) = (0usize, Vec::new());
    for batch in reader {
        let batch = batch.unwrap();
        for col in ["t_s", "ground_force_n", "strut_force_n"] {
            assert!(batch.schema().index_of(col).is_ok(), "no column {col} in {:?}", batch.schema());
        }
        rows += batch.num_rows();
        let ts = batch.column_by_name("t_s").unwrap().as_any().downcast_ref::<Float64Array>().expect("t_s is f64");
        assert_eq!(ts.null_count(), 0);
        t.extend(ts.values().iter().copied());
    }
    assert!(rows > 50, "only {rows} history rows");
    assert!(t.windows(2).all(|w| w[1] >= w[0]), "t_s is not non-decreasing");
    assert!(t.iter().all(|x| x.is_finite()));

    let csv = dir.path("h.csv");
    let o = touchdown(&["case", GEAR, "--history", csv.to_str().unwrap()]);
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("t_s,"), "CSV header: {:?}", text.lines().next());
    assert!(text.lines().count() > 51, "CSV has {} lines", text.lines().count());

    let hidden: Vec<String> = dir.entries().into_iter().filter(|n| n.starts_with('.')).collect();
    assert!(hidden.is_empty(), "temporary files left behind: {hidden:?}");
    assert_eq!(dir.entries(), vec!["h.csv".to_string(), "h.parquet".to_string()]);
}

// Guards exit code 2 with a useful message and no history file on each kind of bad input.
#[test]
fn case_bad_input_exits_2_and_writes_nothing() {
    let dir = TempDir::new("badinput");
    let h = dir.path("h.parquet");
    let h = h.to_str().unwrap();

    // Misspelled gear key via --set.
    assert_bad_input(
        &["case", GEAR, "--set", "strut.orifce_area=1", "--history", h],
        &["strut.orifce_area", "did you mean"],
        &dir,
    );
    // Missing gear file.
    let missing = dir.path("no_such_gear.toml");
    let missing = missing.to_str().unwrap();
    assert_bad_input(&["case", missing, "--history", h], &["no_such_gear.toml"], &dir);
    // Malformed --set.
    assert_bad_input(&["case", GEAR, "--set", "strut.discharge_coefficient", "--history", h], &[], &dir);

    // A wrong unit in a gear file.
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(GEAR)).unwrap();
    assert!(text.contains(r#"air_volume = "0.03545 ft^3""#), "the shipped gear changed; update this test");
    let bad_unit = dir.path("bad_unit.toml");
    std::fs::write(&bad_unit, text.replace(r#"air_volume = "0.03545 ft^3""#, r#"air_volume = "3 psi""#)).unwrap();
    assert_bad_input(
        &["case", bad_unit.to_str().unwrap(), "--history", h],
        &["strut.air_volume", "bad_unit.toml"],
        &dir,
    );

    // A TOML syntax error on line 3.
    let syntax = dir.path("syntax.toml");
    std::fs::write(&syntax, "name = \"x\"\n\n[mass\nupper = \"2411 lb\"\n").unwrap();
    assert_bad_input(&["case", syntax.to_str().unwrap(), "--history", h], &["syntax.toml", "line 3"], &dir);

    // Unknown history extension: bad input (exit 2), and neither the file nor a temporary is left.
    let txt = dir.path("h.txt");
    let o = touchdown(&["case", GEAR, "--history", txt.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "--history h.txt is bad input");
    assert!(stderr(&o).contains("h.txt"), "stderr should name the file: {}", stderr(&o));
    let left: Vec<String> = dir.entries().into_iter().filter(|n| n.contains("h.")).collect();
    assert!(left.is_empty(), "unknown extension left {left:?}");
}

// Guards the validation suite: exit 0 and an all-pass summary line.
#[test]
fn validate_passes() {
    let o = touchdown(&["validate"]);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(0), "validate failed:\n{out}\n{}", stderr(&o));
    let last = out.lines().rev().find(|l| !l.trim().is_empty()).expect("validate printed nothing");
    let mut words = last.split_whitespace();
    let passed: usize = words.next().and_then(|w| w.parse().ok()).unwrap_or_else(|| panic!("summary: {last:?}"));
    assert!(passed > 0, "summary: {last:?}");
    assert_eq!(words.next(), Some("passed,"), "summary: {last:?}");
    assert_eq!(words.next(), Some("0"), "summary: {last:?}");
    assert!(words.next().is_some_and(|w| w.starts_with("failed")), "summary: {last:?}");
}

/// `touchdown bench ARGS` run from the empty folder `dir/cwd` with `dir/tmp` as its temporary
/// directory; requires exit 0 and that both folders are empty again afterwards.
fn bench_leaving_nothing(dir: &TempDir, args: &[&str]) -> String {
    let (cwd, tmp) = (dir.path("cwd"), dir.path("tmp"));
    for d in [&cwd, &tmp] {
        std::fs::create_dir_all(d).unwrap();
    }
    let o = Command::new(env!("CARGO_BIN_EXE_touchdown"))
        .arg("bench")
        .args(args)
        .current_dir(&cwd)
        .env("TMPDIR", &tmp)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "bench {args:?}: {}", stderr(&o));
    for d in [&cwd, &tmp] {
        let left: Vec<_> = std::fs::read_dir(d).unwrap().map(|e| e.unwrap().path()).collect();
        assert!(left.is_empty(), "bench {args:?} left {left:?}");
    }
    stdout(&o)
}

// Guards the bench of the main job: from any folder, the built-in quick start end to end on
// the CPU path, one line with its figures, and nothing left behind.
#[test]
fn bench_runs_the_quick_start_and_leaves_nothing() {
    let dir = TempDir::new("bench-quick-start");
    let out = bench_leaving_nothing(&dir, &["--cases", "200", "--device", "cpu"]);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 2, "{out}");
    assert!(
        lines[0].starts_with("bench  naca1154-monte-carlo (campaigns/naca1154-monte-carlo.toml, built in): 200 cases"),
        "{out}"
    );
    assert!(lines[1].starts_with("cpu  cpu reference path") && lines[1].contains(" 200 cases in "), "{out}");
    assert!(lines[1].contains(" cases/s  (") && lines[1].ends_with(" evaluations per case)"), "{out}");
}

// Guards `bench --json` on a campaign file (its own case count) and on the sweep: every
// figure of each path, and the ratio only beside a CPU path.
#[test]
fn bench_json_gives_each_figure_of_a_campaign_and_of_the_sweep() {
    let dir = TempDir::new("bench-json");
    let campaign = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("campaigns/naca1154-cd-study.toml");
    for (args, mode, cases) in [
        (vec![campaign.to_str().unwrap(), "--device", "cpu", "--json"], "campaign", 4),
        (vec!["--sweep", "--cases", "300", "--device", "cpu", "--json"], "sweep", 300),
    ] {
        let v: serde_json::Value = serde_json::from_str(&bench_leaving_nothing(&dir, &args)).unwrap();
        assert_eq!((v["mode"].as_str(), v["cases"].as_u64()), (Some(mode), Some(cases)), "{v}");
        let paths = v["paths"].as_array().unwrap();
        assert_eq!(paths.len(), 1, "{v}");
        let p = &paths[0];
        assert_eq!(
            (p["device"].as_str(), p["precision"].as_str(), p["cases"].as_u64()),
            (Some("cpu"), Some("f64"), Some(cases))
        );
        for key in ["wall_time_s", "cases_per_second", "steps_per_case", "evaluations_per_case"] {
            assert!(p[key].as_f64().is_some_and(|x| x > 0.0), "{key}: {v}");
        }
        let rate = cases as f64 / p["wall_time_s"].as_f64().unwrap();
        assert!((p["cases_per_second"].as_f64().unwrap() - rate).abs() <= 1e-9 * rate, "cases / wall_time_s: {v}");
        assert!(p["divergence"].is_null() && p["ratio_to_cpu"].is_null(), "{v}");
        assert_eq!(p["cases_recomputed_on_cpu"], 0);
    }
}

// Guards the bench of an airplane campaign: its landings on the CPU path beside the quick start
// on the same path, the gear landings/s its landings/s times its gears, and their ratio to the
// single gear's cases/s of the run; nothing left behind; no GPU path to ask for.
#[test]
fn bench_of_an_airplane_campaign_sets_its_gear_landings_beside_the_single_gear() {
    let dir = TempDir::new("bench-airplane");
    let campaign = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("campaigns/airplane-tnd8080-three-point-monte-carlo.toml");
    let campaign = campaign.to_str().unwrap();
    let v: serde_json::Value =
        serde_json::from_str(&bench_leaving_nothing(&dir, &[campaign, "--cases", "20", "--json"])).unwrap();
    assert_eq!((v["mode"].as_str(), v["cases"].as_u64(), v["gears"].as_u64()), (Some("airplane"), Some(20), Some(3)));
    let p = &v["paths"].as_array().unwrap()[0];
    assert_eq!((p["device"].as_str(), p["cases"].as_u64()), (Some("cpu"), Some(20)), "{v}");
    let rate = 20.0 / p["wall_time_s"].as_f64().unwrap();
    assert!((p["cases_per_second"].as_f64().unwrap() - rate).abs() <= 1e-9 * rate, "{v}");
    let per_gear = p["gear_landings_per_second"].as_f64().unwrap();
    assert!((per_gear - 3.0 * rate).abs() <= 1e-9 * rate, "{v}");
    let single = &v["single_gear"];
    assert_eq!((single["campaign"].as_str(), single["cases"].as_u64()), (Some("naca1154-monte-carlo"), Some(20_000)));
    let ratio = per_gear / single["cases_per_second"].as_f64().unwrap();
    assert!((v["gear_landings_over_single_gear"].as_f64().unwrap() - ratio).abs() <= 1e-12 * ratio, "{v}");
    let text = bench_leaving_nothing(&dir, &[campaign, "--cases", "10", "--device", "cpu"]);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 4, "{text}");
    assert!(lines[0].contains(": 10 airplane landings on 3 gears"), "{text}");
    assert!(lines[1].contains(" landings/s ") && lines[1].ends_with(" gear landings/s"), "{text}");
    assert!(lines[3].starts_with("     gear landings/s over the single gear's cases/s: "), "{text}");
    assert_bad_input(&["bench", campaign, "--device", "gpu"], &[campaign, "--device gpu", "no GPU path"], &dir);
}

// Guards the GPU figures of the bench: on every usable adapter beside the CPU path, measured in
// both lane orders, the divergence of the campaign's own cases as dispatched and in case order
// (the same in both runs, and the dispatched one in the case-ordered run) and the ratio to the
// CPU path of the same run.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn bench_gives_the_gpu_divergence_and_ratio() {
    let dir = TempDir::new("bench-gpu");
    let v: serde_json::Value =
        serde_json::from_str(&bench_leaving_nothing(&dir, &["--cases", "300", "--lane-order", "both", "--json"]))
            .unwrap();
    let paths = v["paths"].as_array().unwrap();
    assert_eq!(paths[0]["device"], "cpu", "{v}");
    let gpus: Vec<&serde_json::Value> = paths.iter().filter(|p| p["device"] == "gpu").collect();
    assert!(!gpus.is_empty() && gpus.len() % 2 == 0, "no GPU path measured in both orders: {v}");
    for pair in gpus.chunks(2) {
        assert_eq!((&pair[0]["lane_order"], &pair[1]["lane_order"]), (&"cost".into(), &"case".into()), "{v}");
        assert_eq!(pair[0]["case_order_divergence"], pair[1]["case_order_divergence"], "{v}");
        assert_eq!(pair[1]["divergence"], pair[1]["case_order_divergence"], "{v}");
    }
    for p in gpus {
        assert!(p["divergence"].as_f64().is_some_and(|d| d >= 1.0), "{v}");
        let ratio = p["ratio_to_cpu"].as_f64().unwrap();
        let expected = p["cases_per_second"].as_f64().unwrap() / paths[0]["cases_per_second"].as_f64().unwrap();
        assert!((ratio - expected).abs() <= 1e-12 * expected, "{v}");
    }
}

// Guards the bench's refusals: no cases, and a campaign with the sweep, which would ignore it.
#[test]
fn bench_refuses_what_it_would_ignore() {
    let dir = TempDir::new("bench-refused");
    assert_bad_input(&["bench", "--cases", "0", "--device", "cpu"], &["--cases 0"], &dir);
    assert_bad_input(&["bench", CAMPAIGN, "--sweep", "--device", "cpu"], &[CAMPAIGN, "--sweep"], &dir);
}

// Guards the solver flags of `case`, the keys of a campaign's [solver]: each reaches the
// landing, a time takes a unit, and a value the table refuses is exit 2 naming the flag.
#[test]
fn case_solver_flags_reach_the_landing() {
    for max_time in ["0.05", "50 ms"] {
        let out = case_json(GEAR, &["--max-time", max_time]);
        assert_eq!((num(&out, "end_time_s"), out["end_reason"].as_str()), (0.05, Some("time_limit")), "{max_time}");
    }
    assert_eq!(case_json(GEAR, &["--max-steps", "10"])["status"], "max_steps");
    // Without lift at 3.5 m/s the gear bounces once and ends on its second rebound; a limit of
    // one contact ends it when the tire comes down again.
    let bounce = ["--set", "sink_rate_mps=3.5", "--set", "lift_factor=0"];
    let end = |extra: &[&str]| case_json(GEAR, &[&bounce[..], extra].concat())["end_reason"].clone();
    assert_eq!(end(&[]), "rebound");
    assert_eq!(end(&["--max-impacts", "1"]), "impact_limit");
    let dir = TempDir::new("solver-flags");
    for (args, needles) in [
        (&["--rtol", "0"][..], &["--rtol 0: must be in (0, 1), got 0"][..]),
        (&["--dt", "1e-5"], &["--dt 1e-5: is the step of the rk4 method, but the method is dopri5"]),
        (&["--method", "rk5"], &["--method rk5: unknown method \"rk5\"; did you mean \"rk4\"?"]),
        (&["--max-time", "-1"], &["--max-time -1: must be a time > 0 s, got -1"]),
        (&["--max-impacts", "2.5"], &["--max-impacts 2.5: expected a whole number"]),
    ] {
        assert_bad_input(&[&["case", GEAR], args].concat(), needles, &dir);
    }
}

// Guards the fixed-step RK4 mode against the adaptive default (same peak within 0.1 %).
#[test]
fn case_rk4_matches_adaptive() {
    let adaptive = num(&case_json(GEAR, &[]), "peak_upper_accel_g");
    let rk4 = num(&case_json(GEAR, &["--method", "rk4", "--dt", "1e-5"]), "peak_upper_accel_g");
    let rel = (rk4 - adaptive).abs() / adaptive.abs();
    assert!(rel < 1e-3, "RK4 {rk4} vs adaptive {adaptive}: {:.3} % apart", rel * 100.0);
}

/// The campaign that the refused options below are given with.
const CAMPAIGN: &str = "campaigns/naca1154-cd-study.toml";

// Guards `--batch-size 0`, which meant 1 without a word: exit 2 naming the option.
#[test]
fn batch_size_0_is_refused() {
    let dir = TempDir::new("batch-size-0");
    let out = dir.path("out");
    let args = ["run", CAMPAIGN, "--device", "cpu", "--out", out.to_str().unwrap(), "--batch-size", "0"];
    assert_bad_input(&args, &["'0'", "--batch-size"], &dir);
    assert!(dir.entries().is_empty(), "wrote {:?}", dir.entries());
}

// Guards `--adapter` with the CPU path, which ignored it without a word: exit 2 for
// `run` and `bench` alike, and for `bench --device all`, which measures every adapter.
#[test]
fn an_adapter_the_run_would_not_use_is_refused() {
    let dir = TempDir::new("adapter-cpu");
    let out = dir.path("out");
    let out = out.to_str().unwrap();
    let cases: [(&[&str], &[&str]); 3] = [
        (
            &["run", CAMPAIGN, "--device", "cpu", "--adapter", "llvmpipe", "--out", out],
            &["--adapter \"llvmpipe\"", "--device cpu"],
        ),
        (
            &["bench", "--cases", "10", "--device", "cpu", "--adapter", "llvmpipe"],
            &["--adapter \"llvmpipe\"", "--device cpu"],
        ),
        (&["bench", "--cases", "10", "--adapter", "llvmpipe"], &["--adapter \"llvmpipe\"", "--device all"]),
    ];
    for (args, needles) in cases {
        assert_bad_input(args, needles, &dir);
        assert!(dir.entries().is_empty(), "{args:?} wrote {:?}", dir.entries());
    }
}

// Guards a scheduler's task index of u64::MAX, which wrapped to shard 0/4: exit 2
// naming the variable and its value, nothing written.
#[test]
fn a_scheduler_index_past_the_last_shard_is_refused() {
    let dir = TempDir::new("index-overflow");
    let out = dir.path("out");
    for var in ["JOB_COMPLETION_INDEX", "SLURM_ARRAY_TASK_ID"] {
        let value = u64::MAX.to_string();
        let o = Command::new(env!("CARGO_BIN_EXE_touchdown"))
            .args(["run", CAMPAIGN, "--device", "cpu", "--out"])
            .arg(&out)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .env_remove("SLURM_ARRAY_TASK_ID")
            .env_remove("JOB_COMPLETION_INDEX")
            .env(var, &value)
            .env("SLURM_ARRAY_TASK_MIN", "0")
            .env("SLURM_ARRAY_TASK_COUNT", "4")
            .env("TOUCHDOWN_SHARD_COUNT", "4")
            .output()
            .unwrap();
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{var}={value}: {err}");
        assert!(err.contains(&format!("{var}={value} is too large to number a shard")), "{err}");
        assert!(dir.entries().is_empty(), "{var}={value} wrote {:?}", dir.entries());
    }
}

// A reader that stops early (`touchdown validate | head -1`) ends the process as a closed pipe
// ends any Unix tool (SIGPIPE), never with a panic (exit 101) of the next line printed. The
// pipe is closed before `validate` has computed its first line.
#[test]
fn a_closed_pipe_on_stdout_is_not_a_panic() {
    use std::os::unix::process::ExitStatusExt;
    let mut child = crate::common::touchdown()
        .arg("validate")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(out.status.signal(), Some(libc::SIGPIPE), "{:?}: {stderr}", out.status);
}

/// `--device auto` without a hardware GPU times the campaign's own cases on the software adapter
/// and on the CPU path, keeps the figures in the cache folder, and runs where they say: on the
/// first run, the faster path (the adapter is started by then); on the next, the adapter only
/// where its start is repaid (`device::Figures::gpu_pays`), without starting it otherwise.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn auto_chooses_a_software_adapter_by_its_measured_figures() {
    let dir = TempDir::new("auto-calibration");
    let cases = touchdown::device::CALIBRATION_MIN_CASES;
    let campaign = dir.path("c.toml");
    let gear = Path::new(env!("CARGO_MANIFEST_DIR")).join(GEAR);
    std::fs::write(
        &campaign,
        format!(
            "name = \"auto\"\ngear = \"{}\"\ncases = {cases}\nseed = 3\n\n[inputs]\n\
             sink_rate_mps = {{ dist = \"uniform\", min = 1.0, max = 4.0 }}\nlift_factor = {{ dist = \"fixed\", value = 1.0 }}\n",
            gear.display()
        ),
    )
    .unwrap();
    let cache = dir.path("cache");
    let run = |out: &str| {
        let o = Command::new(env!("CARGO_BIN_EXE_touchdown"))
            .args(["run", campaign.to_str().unwrap(), "--out", dir.path(out).to_str().unwrap()])
            .env("XDG_CACHE_HOME", &cache)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
        let note = stderr(&o).lines().find(|l| l.starts_with("device auto:")).expect("the choice is said").to_string();
        let manifest: serde_json::Value =
            serde_json::from_slice(&std::fs::read(dir.path(out).join("manifest.json")).unwrap()).unwrap();
        (note, manifest["device"].as_str().unwrap().to_string(), manifest["device_note"].as_str().unwrap().to_string())
    };
    let (note, device, recorded) = run("first");
    assert!(note.contains("measured now") && note.contains("cases/s"), "{note}");
    assert_eq!(recorded, note, "the manifest records the choice and its figures");
    let kept: Vec<touchdown::device::Figures> =
        serde_json::from_slice(&std::fs::read(cache.join("touchdown/calibration.json")).unwrap()).unwrap();
    let [f] = kept.as_slice() else { panic!("one adapter's figures: {kept:?}") };
    assert!(f.gpu_cases_per_s > 0.0 && f.cpu_cases_per_s > 0.0 && f.startup_s > 0.0, "{f:?}");
    let faster = if f.gpu_cases_per_s > f.cpu_cases_per_s { "gpu" } else { "cpu" };
    assert_eq!(device, faster, "{note}");
    let (note, device, _) = run("second");
    assert!(note.contains("kept figures"), "{note}");
    assert_eq!(device, if f.gpu_pays(cases) { "gpu" } else { "cpu" }, "{note}");
}

/// `touchdown --version` names the commit the binary was built from, the checkout's HEAD (with
/// `-dirty` only where tracked files differ from it), and a run's manifest records the same.
#[test]
fn version_and_manifest_carry_the_commit() {
    let o = touchdown(&["--version"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let line = stdout(&o);
    assert_eq!(line.trim(), format!("touchdown {} (commit {})", env!("CARGO_PKG_VERSION"), touchdown::COMMIT));
    let head = Command::new("git").args(["rev-parse", "HEAD"]).current_dir(env!("CARGO_MANIFEST_DIR")).output();
    if let Some(head) = head.ok().filter(|h| h.status.success()) {
        let head = String::from_utf8_lossy(&head.stdout).trim().to_string();
        assert!(touchdown::COMMIT.starts_with(&head), "built from {} but HEAD is {head}", touchdown::COMMIT);
    }
    let dir = TempDir::new("commit");
    let out = dir.path("out");
    let o = touchdown(&[
        "run",
        "campaigns/naca1154-monte-carlo.toml",
        "--cases",
        "50",
        "--device",
        "cpu",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(crate::common::manifest(&out)["touchdown_commit"], touchdown::COMMIT);
}

/// The binary run with `args` from the repository, with `unset` removed from its environment and
/// then `set` added.
fn touchdown_with(args: &[&str], set: &[(&str, &str)], unset: &[&str]) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_touchdown"));
    cmd.args(args).current_dir(env!("CARGO_MANIFEST_DIR"));
    for k in unset {
        cmd.env_remove(k);
    }
    for (k, v) in set {
        cmd.env(k, v);
    }
    cmd.output().expect("the touchdown binary runs")
}

/// What hides every Vulkan driver from the loader: a node without a GPU driver.
const NO_DRIVER: [(&str, &str); 2] = [("VK_ICD_FILENAMES", "/nonexistent"), ("VK_DRIVER_FILES", "/nonexistent")];

/// The subcommands, as clap declares them.
fn subcommands() -> Vec<String> {
    let cmd = <touchdown::cli::Cli as clap::CommandFactory>::command();
    cmd.get_subcommands().map(|c| c.get_name().to_string()).collect()
}

// Guards `completions`: a script for each shell on stdout that names every subcommand, and a
// bash script that bash parses.
#[test]
fn completions_name_every_subcommand_and_bash_parses_its_script() {
    let names = subcommands();
    assert!(names.len() >= 10 && names.iter().any(|n| n == "completions"), "{names:?}");
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let o = touchdown(&["completions", shell]);
        assert!(o.status.success(), "{shell}: {}", stderr(&o));
        assert!(o.stderr.is_empty(), "{shell}: {}", stderr(&o));
        let script = stdout(&o);
        for name in &names {
            assert!(script.contains(name.as_str()), "the {shell} script does not name {name}");
        }
    }
    let script = stdout(&touchdown(&["completions", "bash"]));
    let path = std::env::temp_dir().join(format!("touchdown-completions-{}.bash", std::process::id()));
    std::fs::write(&path, &script).unwrap();
    let parsed = Command::new("bash").arg("-n").arg(&path).output().expect("bash runs");
    let _ = std::fs::remove_file(&path);
    assert!(parsed.status.success(), "bash -n: {}", String::from_utf8_lossy(&parsed.stderr));
    assert!(script.contains("complete -F _touchdown"), "not a bash completion: {}", &script[..200.min(script.len())]);
    assert_eq!(touchdown(&["completions", "tcsh"]).status.code(), Some(2), "an unknown shell is a usage error");
}

// Guards `validate --json`: one object whose checks are the table's rows in order, each check's
// `passed` as its tolerance says, the counts those of the rows, and the exit code of the table.
#[test]
fn validate_json_is_the_table_as_data() {
    let (table, json) = (touchdown(&["validate"]), touchdown(&["validate", "--json"]));
    assert_eq!(json.status.code(), table.status.code(), "{}", stderr(&json));
    let v: serde_json::Value = serde_json::from_str(&stdout(&json)).expect("one JSON document");
    let checks = v["checks"].as_array().unwrap();
    let rows: Vec<String> =
        stdout(&table).lines().skip(1).take_while(|l| !l.trim().is_empty()).map(String::from).collect();
    assert_eq!(checks.len(), rows.len(), "a check per row of the table");
    let mut failed = 0;
    for (c, row) in checks.iter().zip(&rows) {
        let text = |k: &str| c[k].as_str().unwrap_or_else(|| panic!("{k}: {c}")).to_string();
        for k in ["case", "quantity", "source"] {
            assert!(row.contains(&text(k)), "row {row:?} lacks the {k} of {c}");
        }
        let (expected, computed) = (c["expected"].as_f64(), c["computed"].as_f64());
        let passed = match (text("tolerance_kind").as_str(), c["tolerance"].as_f64(), expected, computed) {
            ("relative", Some(t), Some(e), Some(x)) => (x - e).abs() <= t * e.abs(),
            ("absolute", Some(t), Some(e), Some(x)) => (x - e).abs() <= t,
            ("holds", None, Some(e), Some(x)) => e == 1.0 && x == 1.0,
            _ if computed.is_none() => false,
            _ => panic!("a malformed check: {c}"),
        };
        assert_eq!(c["passed"].as_bool(), Some(passed), "{c}");
        assert_eq!(row.contains(" pass "), passed, "{row} against {c}");
        failed += usize::from(!passed);
    }
    assert_eq!((v["failed"].as_u64(), v["passed"].as_u64()), (Some(failed as u64), Some((rows.len() - failed) as u64)));
    assert_eq!(v["checks_run"].as_u64(), Some(rows.len() as u64));
    assert!(v["wall_time_s"].as_f64().is_some_and(|s| s > 0.0), "{}", v["wall_time_s"]);
    let summary = stdout(&table).lines().last().unwrap().to_string();
    assert!(summary.starts_with(&format!("{} passed, {failed} failed ({} checks", rows.len() - failed, rows.len())));
    let only: serde_json::Value =
        serde_json::from_str(&stdout(&touchdown(&["validate", "--json", "--failures-only"]))).unwrap();
    assert_eq!(only["checks"].as_array().unwrap().len(), failed, "--failures-only keeps the failed checks");
    assert_eq!(only["checks_run"], v["checks_run"]);
}

// Guards `adapters --json` where no driver is installed: an empty list, and the line that says so.
#[test]
fn adapters_json_without_a_driver_is_an_empty_list() {
    let json = touchdown_with(&["adapters", "--json"], &NO_DRIVER, &[]);
    assert!(json.status.success(), "{}", stderr(&json));
    let v: serde_json::Value = serde_json::from_str(&stdout(&json)).expect("one JSON document");
    assert_eq!(v, serde_json::json!({ "adapters": [] }));
    let lines = touchdown_with(&["adapters"], &NO_DRIVER, &[]);
    assert!(stdout(&lines).starts_with("no GPU adapter found"), "{}", stdout(&lines));
}

// Guards `adapters --json` against the lines: the same adapters, each with its figures.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn adapters_json_gives_what_the_lines_give() {
    let v: serde_json::Value = serde_json::from_str(&stdout(&touchdown(&["adapters", "--json"]))).unwrap();
    let lines = stdout(&touchdown(&["adapters"]));
    let adapters = v["adapters"].as_array().unwrap();
    assert!(!adapters.is_empty(), "{v}");
    let names: Vec<&str> = lines.lines().filter(|l| !l.starts_with(' ')).collect();
    assert_eq!(names, adapters.iter().map(|a| a["name"].as_str().unwrap()).collect::<Vec<_>>());
    for a in adapters {
        let bytes = a["max_storage_buffer_binding_size_bytes"].as_u64().unwrap();
        assert!(lines.contains(&format!("max storage buffer binding  {bytes} bytes")), "{a}\n{lines}");
        assert!(lines.contains(&format!("backend      {}", a["backend"].as_str().unwrap())), "{a}");
        assert!(a["f64"].is_boolean() && a["software"].is_boolean(), "{a}");
    }
}

// Guards the verbosity levels on `run`: the default says the path and the progress on stderr and
// the summary on stdout; `-q` prints nothing; `-v` adds the threads and a line per batch and
// changes nothing on stdout; `-q` keeps what `case` prints, its own output; `-q -v` is refused.
#[test]
fn quiet_and_verbose_levels() {
    let dir = TempDir::new("verbosity");
    let out = dir.path("out");
    let run = |extra: &[&str]| {
        let args = [&["run", CAMPAIGN, "--device", "cpu", "--out", out.to_str().unwrap(), "--batch-size", "2"], extra];
        let o = touchdown(&args.concat());
        assert!(o.status.success(), "{extra:?}: {}", stderr(&o));
        std::fs::remove_dir_all(&out).unwrap();
        (stdout(&o), stderr(&o))
    };
    let summary_keys =
        |s: &str| s.lines().map(|l| l.split_whitespace().next().unwrap_or("").to_string()).collect::<Vec<_>>();
    let (normal_out, normal_err) = run(&[]);
    assert_eq!(normal_err.lines().next(), Some("device cpu: f64 reference path"), "{normal_err}");
    assert!(normal_err.contains("touchdown: 4/4 cases (100.0 %)"), "{normal_err}");
    assert_eq!(summary_keys(&normal_out), ["campaign", "statuses", "ends", "wall", "device", "output"], "{normal_out}");
    for q in ["-q", "--quiet"] {
        assert_eq!(run(&[q]), (String::new(), String::new()), "{q} prints nothing on a run that goes well");
    }
    let (verbose_out, verbose_err) = run(&["-v", "--threads", "1"]);
    assert_eq!(summary_keys(&verbose_out), summary_keys(&normal_out));
    assert!(verbose_err.contains("touchdown: cpu path: 1 thread (--threads)\n"), "{verbose_err}");
    let batches: Vec<&str> = verbose_err.lines().filter(|l| l.starts_with("touchdown: batch of 2 cases in ")).collect();
    assert_eq!(batches.len(), 2, "a line per batch of 2 of the 4 cases: {verbose_err}");
    assert!(batches[1].ends_with("cases/s), 4/4 done"), "{verbose_err}");
    for line in normal_err.lines() {
        assert!(verbose_err.contains(line) || line.contains("cases/s"), "-v lost {line:?}: {verbose_err}");
    }
    let case = |extra: &[&str]| touchdown(&[&["case", GEAR], extra].concat());
    let (plain, quiet) = (case(&[]), case(&["-q"]));
    assert!(!plain.stdout.is_empty() && plain.stdout == quiet.stdout, "-q keeps the case's table");
    let o = touchdown(&["-q", "-v", "case", GEAR]);
    assert_eq!(o.status.code(), Some(2), "-q with -v");
    assert!(stderr(&o).contains("'--quiet' cannot be used with '--verbose"), "{}", stderr(&o));
}

// Guards `--threads`: the CPU path's pool has the count asked for, as the manifest records it
// (and `-v` says), over RAYON_NUM_THREADS, which is honoured without the flag; a count of 0, a
// non-number and a RAYON_NUM_THREADS that rayon would ignore are exit 2, with nothing written.
#[test]
fn threads_size_the_cpu_path_and_the_manifest_records_them() {
    let dir = TempDir::new("threads");
    let out = dir.path("out");
    let recorded = |args: &[&str], env: &[(&str, &str)]| {
        let run = [&["run", CAMPAIGN, "--device", "cpu", "-v", "--out", out.to_str().unwrap()], args].concat();
        let o = touchdown_with(&run, env, &["RAYON_NUM_THREADS"]);
        assert!(o.status.success(), "{args:?} {env:?}: {}", stderr(&o));
        let adapter = crate::common::manifest(&out)["adapter"].as_str().unwrap().to_string();
        std::fs::remove_dir_all(&out).unwrap();
        let said = stderr(&o).lines().find(|l| l.starts_with("touchdown: cpu path: ")).unwrap().to_string();
        (adapter, said)
    };
    // More threads than this machine's cores, so that the count cannot be the default's.
    assert_eq!(
        recorded(&["--threads", "7"], &[]),
        ("cpu reference path, 7 threads".into(), "touchdown: cpu path: 7 threads (--threads)".into())
    );
    assert_eq!(recorded(&[], &[("RAYON_NUM_THREADS", "5")]).0, "cpu reference path, 5 threads");
    assert_eq!(recorded(&["--threads", "3"], &[("RAYON_NUM_THREADS", "5")]).0, "cpu reference path, 3 threads");
    let cores = std::thread::available_parallelism().unwrap().get();
    assert_eq!(
        recorded(&[], &[]),
        (
            format!("cpu reference path, {cores} threads"),
            format!("touchdown: cpu path: {cores} thread{} (every core)", if cores == 1 { "" } else { "s" })
        )
    );
    for (args, env, needle) in [
        (&["--threads", "0"][..], &[][..], "give at least 1 thread"),
        (&["--threads", "two"], &[], "expected a whole number of threads"),
        (&[], &[("RAYON_NUM_THREADS", "two")], "RAYON_NUM_THREADS=\"two\": expected a whole number"),
    ] {
        let run = [&["run", CAMPAIGN, "--device", "cpu", "--out", out.to_str().unwrap()], args].concat();
        let o = touchdown_with(&run, env, &["RAYON_NUM_THREADS"]);
        assert_eq!(o.status.code(), Some(2), "{args:?} {env:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?} {env:?}: {}", stderr(&o));
        assert!(dir.entries().is_empty(), "{args:?} {env:?} wrote {:?}", dir.entries());
    }
}

// Guards `--device auto` on a node without a GPU driver: one note that says so, the run on the
// CPU path, and no "error:" on stderr; `--device gpu` there is the clear error of exit 3.
#[test]
fn auto_without_a_driver_says_so_in_one_note() {
    let dir = TempDir::new("no-driver");
    let out = dir.path("out");
    let run = |device: &str| {
        let args = ["run", CAMPAIGN, "--device", device, "--out", out.to_str().unwrap()];
        touchdown_with(&args, &NO_DRIVER, &["XDG_RUNTIME_DIR"])
    };
    let auto = run("auto");
    let err = stderr(&auto);
    assert!(auto.status.success(), "{err}");
    assert!(!err.contains("error"), "{err}");
    let notes: Vec<&str> = err.lines().filter(|l| l.starts_with("device ")).collect();
    assert_eq!(notes, ["device auto: no GPU adapter found; using the CPU reference path (f64)"], "{err}");
    assert_eq!(crate::common::manifest(&out)["device"], "cpu");
    std::fs::remove_dir_all(&out).unwrap();
    let gpu = run("gpu");
    assert_eq!(gpu.status.code(), Some(3), "{}", stderr(&gpu));
    assert_eq!(
        stderr(&gpu).trim(),
        "touchdown: no usable GPU adapter (no adapter found: install a Vulkan driver, e.g. mesa-vulkan-drivers for the software adapter lavapipe)"
    );
    assert!(dir.entries().is_empty(), "{:?}", dir.entries());
}

// Guards `--device auto` and `adapters` where a driver is installed but the node has no login
// session (no XDG_RUNTIME_DIR): Mesa's device-selection layer prints "error: XDG_RUNTIME_DIR is
// invalid or not set" on each probe; none of it reaches stderr but with `-v`, marked as the
// driver's.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn the_drivers_messages_stay_off_stderr_on_a_headless_node() {
    let dir = TempDir::new("headless");
    let out = dir.path("out");
    let run = ["run", CAMPAIGN, "--out", out.to_str().unwrap()];
    for args in [&run[..], &["adapters"], &["adapters", "--json"]] {
        let o = touchdown_with(args, &[], &["XDG_RUNTIME_DIR"]);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("error"), "{args:?}: {}", stderr(&o));
        let _ = std::fs::remove_dir_all(&out);
        let o = touchdown_with(&[&["-v"], args].concat(), &[], &["XDG_RUNTIME_DIR"]);
        for line in stderr(&o).lines().filter(|l| l.contains("error")) {
            assert!(line.starts_with("touchdown: driver: "), "{args:?} -v: {line:?} is not marked as the driver's");
        }
        let _ = std::fs::remove_dir_all(&out);
    }
    let o = touchdown_with(&["run", CAMPAIGN, "-v", "--out", out.to_str().unwrap()], &[], &["XDG_RUNTIME_DIR"]);
    assert!(stderr(&o).contains("touchdown: adapter found: "), "-v names the adapters probed: {}", stderr(&o));
}

// Guards the suggestions for a mistyped subcommand (also a short slip clap's own measure misses)
// and a mistyped flag, and none for a word like no subcommand.
#[test]
fn mistyped_subcommands_and_flags_get_a_suggestion() {
    for (args, tip) in [
        (&["rn"][..], "tip: a similar subcommand exists: 'run'"),
        (&["vrify", "x"], "tip: a similar subcommand exists: 'verify'"),
        (&["benhc"], "'bench'"),
        (&["run", CAMPAIGN, "--devce", "cpu"], "tip: a similar argument exists: '--device'"),
        (&["case", GEAR, "--jsn"], "tip: a similar argument exists: '--json'"),
    ] {
        let o = touchdown(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains(tip), "{args:?}: {}", stderr(&o));
    }
    let o = touchdown(&["zzzz"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("unrecognized subcommand 'zzzz'") && !stderr(&o).contains("tip:"), "{}", stderr(&o));
}

/// `--precision f64` runs the GPU path in f64 and records it: `run --device gpu --precision f64`
/// in the manifest's `precision` and the Parquet metadata's `touchdown.precision`, the note
/// `device gpu: ADAPTER, f64`; `bench --device gpu --precision f64` in its JSON; the default is
/// f32; and a precision that does not exist is a usage error (exit 2).
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn precision_f64_runs_the_gpu_path_in_f64_and_records_it() {
    let dir = TempDir::new("precision-f64");
    for (precision, out) in [(Some("f64"), "f64"), (None, "f32")] {
        let mut args = vec!["run", CAMPAIGN, "--cases", "64", "--device", "gpu", "--out"];
        let out_dir = dir.path(out);
        args.push(out_dir.to_str().unwrap());
        if let Some(p) = precision {
            args.extend(["--precision", p]);
        }
        let o = Command::new(env!("CARGO_BIN_EXE_touchdown")).args(&args).output().unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
        let note = stderr(&o).lines().find(|l| l.starts_with("device gpu:")).expect("the choice is said").to_string();
        assert!(note.ends_with(&format!(", {out}")), "{note}");
        let manifest: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out_dir.join("manifest.json")).unwrap()).unwrap();
        assert_eq!((manifest["device"].as_str(), manifest["precision"].as_str()), (Some("gpu"), Some(out)));
        let file = std::fs::File::open(out_dir.join("cases.parquet")).unwrap();
        let meta = parquet::file::reader::SerializedFileReader::new(file).unwrap();
        let kv = parquet::file::reader::FileReader::metadata(&meta).file_metadata().key_value_metadata().cloned();
        let recorded =
            kv.unwrap_or_default().into_iter().find(|e| e.key == "touchdown.precision").and_then(|e| e.value);
        assert_eq!(recorded.as_deref(), Some(out));
    }
    let v: serde_json::Value = serde_json::from_str(&bench_leaving_nothing(
        &dir,
        &["--sweep", "--cases", "128", "--device", "gpu", "--precision", "f64", "--json"],
    ))
    .unwrap();
    let paths = v["paths"].as_array().unwrap();
    assert_eq!((paths.len(), paths[0]["precision"].as_str()), (1, Some("f64")), "{v}");
    let o =
        Command::new(env!("CARGO_BIN_EXE_touchdown")).args(["run", CAMPAIGN, "--precision", "f16"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}
