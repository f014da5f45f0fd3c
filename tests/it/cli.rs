//! The `touchdown` binary end to end (docs/reference.md): `case`, `validate`, `bench`, exit codes.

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
        assert!(p["divergence"].is_null() && p["ratio_to_cpu"].is_null(), "{v}");
        assert_eq!(p["cases_recomputed_on_cpu"], 0);
    }
}

// Guards the GPU figures of the bench: on every usable adapter beside the CPU path, the
// divergence of the campaign's own cases and the ratio to the CPU path of the same run.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn bench_gives_the_gpu_divergence_and_ratio() {
    let dir = TempDir::new("bench-gpu");
    let v: serde_json::Value =
        serde_json::from_str(&bench_leaving_nothing(&dir, &["--cases", "300", "--json"])).unwrap();
    let paths = v["paths"].as_array().unwrap();
    assert_eq!(paths[0]["device"], "cpu", "{v}");
    let gpus: Vec<&serde_json::Value> = paths.iter().filter(|p| p["device"] == "gpu").collect();
    assert!(!gpus.is_empty(), "no GPU path measured: {v}");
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
