//! The `[solver]` table of a campaign file end to end (docs/reference.md, `[solver]`): its
//! options reach every case on both paths, the manifest and the Parquet metadata record them,
//! the report re-simulates with them, a merge refuses shards run with other options, and the
//! reference's table lists exactly the keys of `campaign::SOLVER_KEYS`. The bad values are rows
//! of the bad-input corpus (`tests/bad_input/campaigns/solver_*.toml`); a resume with other
//! options is refused in `faults`.

use std::path::Path;
use std::process::Output;

use touchdown::campaign::SOLVER_KEYS;
use touchdown::output::Manifest;
use touchdown::report::{load_campaign, resimulate};
use touchdown::run::SOLVER_METADATA_PREFIX;

use crate::common::{MC, TempDir, manifest, root, rows, touchdown};

/// `MC` with a `[solver]` table of `body`.
fn with_solver(body: &str) -> String {
    format!("{MC}\n[solver]\n{body}\n")
}

/// `touchdown run CAMPAIGN --device DEVICE --quiet --out OUT` plus `extra`; must succeed.
fn run(campaign: &Path, out: &Path, device: &str, extra: &[&str]) -> Output {
    let o = touchdown()
        .args(["run", campaign.to_str().unwrap(), "--device", device, "--quiet", "--out", out.to_str().unwrap()])
        .args(extra)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .unwrap();
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), String::from_utf8_lossy(&o.stderr));
    o
}

/// Column `name` of `cases.parquet` in `out`, one cell per row as text (`null` for none).
fn column(out: &Path, name: &str) -> Vec<String> {
    let (names, rows) = rows(&out.join("cases.parquet"));
    let j = names.iter().position(|n| n == name).unwrap_or_else(|| panic!("no column {name}"));
    rows.iter().map(|r| r.split('|').nth(j).unwrap().to_string()).collect()
}

fn end_times(out: &Path) -> Vec<f64> {
    column(out, "end_time_s").iter().map(|v| v.parse().unwrap()).collect()
}

/// The key-value metadata of `cases.parquet` in `out` under `touchdown.solver.`.
fn solver_metadata(out: &Path) -> Vec<(String, String)> {
    let file = std::fs::File::open(out.join("cases.parquet")).unwrap();
    let builder = parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(file).unwrap();
    let kv = builder.metadata().file_metadata().key_value_metadata().cloned().unwrap_or_default();
    let mut solver: Vec<(String, String)> = kv
        .into_iter()
        .filter_map(|k| Some((k.key.strip_prefix(SOLVER_METADATA_PREFIX)?.to_string(), k.value.unwrap_or_default())))
        .collect();
    solver.sort();
    solver
}

/// A time limit of 0.05 s ends every case there (without it every case runs past 0.05 s, as the
/// first run shows), and the manifest, the Parquet metadata and the report's re-run follow the
/// table; a budget of 50 steps at RK4's fixed 0.1 ms step (5 ms) leaves every case `max_steps`.
#[test]
fn the_solver_table_reaches_every_case_and_is_recorded() {
    let dir = TempDir::new("solver-table");
    let plain = dir.path("plain");
    run(&dir.campaign("plain.toml", MC), &plain, "cpu", &["--cases", "200"]);
    assert!(end_times(&plain).iter().all(|&t| t > 0.05), "the default limit ends no case by 0.05 s");

    let short = dir.path("short");
    let campaign = dir.campaign("short.toml", &with_solver("max_time = \"50 ms\"\nrtol = 1e-7\nmax_impacts = 2"));
    run(&campaign, &short, "cpu", &["--cases", "200"]);
    let ends = end_times(&short);
    assert!(ends.iter().all(|&t| (t - 0.05).abs() < 1e-12), "every case ends at the limit: {ends:?}");
    let expected = serde_json::json!({
        "method": "dopri5",
        "rtol": 1e-7,
        "max_time_s": 0.05,
        "max_impacts": 2,
        "max_steps": 100_000
    });
    assert_eq!(manifest(&short)["solver"], expected);
    let metadata =
        [("max_impacts", "2"), ("max_steps", "100000"), ("max_time_s", "0.05"), ("method", "dopri5"), ("rtol", "1e-7")];
    let written = solver_metadata(&short);
    assert_eq!(written.iter().map(|(k, v)| (k.as_str(), v.as_str())).collect::<Vec<_>>(), metadata);
    assert_eq!(manifest(&plain)["solver"]["max_time_s"], 2.0, "the defaults are recorded too");

    // The report re-simulates a case with the campaign's options: its stored peak, to rounding.
    let m = Manifest::read(&short).unwrap();
    let campaign = load_campaign(&m).unwrap();
    let stored: Vec<f64> = campaign.inputs.iter().map(|i| column(&short, &i.key)[17].parse().unwrap()).collect();
    let again = resimulate(&campaign, 17, &stored).unwrap();
    let peak: f64 = column(&short, "peak_ground_force_n")[17].parse().unwrap();
    assert_eq!((again.end_time_s, again.peaks.peak_ground_force_n), (0.05, peak));

    let budget = dir.path("budget");
    let campaign = dir.campaign("budget.toml", &with_solver("method = \"rk4\"\ndt = \"0.1 ms\"\nmax_steps = 50"));
    run(&campaign, &budget, "cpu", &["--cases", "50"]);
    assert!(column(&budget, "status").iter().all(|s| s == "max_steps"), "{:?}", column(&budget, "status"));
    let solver = &manifest(&budget)["solver"];
    assert_eq!((solver["method"].as_str(), solver["dt_s"].as_f64()), (Some("rk4"), Some(1e-4)));
    assert!(solver.get("rtol").is_none(), "rk4 has no tolerance: {solver}");
}

/// The GPU path integrates with the campaign's options too: the time limit and the step budget
/// act there as on the CPU path, and the manifest records them.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn the_gpu_path_takes_the_solver_table() {
    let dir = TempDir::new("solver-table-gpu");
    let short = dir.path("short");
    run(&dir.campaign("short.toml", &with_solver("max_time_s = 0.05")), &short, "gpu", &["--cases", "200"]);
    assert_eq!(manifest(&short)["device"], "gpu");
    assert_eq!(manifest(&short)["solver"]["max_time_s"], 0.05);
    // f32: the limit is 0.05 rounded to f32, and the time is read back as f32.
    let ends = end_times(&short);
    assert!(ends.iter().all(|&t| (t - 0.05).abs() < 1e-6), "every case ends at the limit: {ends:?}");
    let budget = dir.path("budget");
    run(&dir.campaign("budget.toml", &with_solver("max_steps = 20")), &budget, "gpu", &["--cases", "50"]);
    assert!(column(&budget, "status").iter().all(|s| s == "max_steps"), "{:?}", column(&budget, "status"));
}

/// Shards run with other solver options (the campaign's `[solver]` edited between them) are
/// not merged: exit 2 naming both sets of options, nothing written.
#[test]
fn a_merge_refuses_shards_of_other_solver_options() {
    let dir = TempDir::new("solver-table-merge");
    let (s1, s2, merged) = (dir.path("s1"), dir.path("s2"), dir.path("merged"));
    run(&dir.campaign("mc.toml", &with_solver("max_time = \"1 s\"")), &s1, "cpu", &["--cases", "40", "--shard", "1/2"]);
    run(
        &dir.campaign("mc.toml", &with_solver("max_time = \"0.5 s\"")),
        &s2,
        "cpu",
        &["--cases", "40", "--shard", "2/2"],
    );
    let o = touchdown()
        .args(["merge", s1.to_str().unwrap(), s2.to_str().unwrap(), "--out", merged.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(&format!("merge: {}: its solver options (", s2.display())), "{err}");
    assert!(err.contains("max_time_s = 0.5") && err.contains("max_time_s = 1.0"), "{err}");
    assert!(!merged.exists(), "the merge wrote {}", merged.display());
}

/// The reference's `[solver]` table has one row per key of `SOLVER_KEYS`, in its order, each
/// with its forms, and the flags of `touchdown case` have one row each: a key added to the table
/// is documented, and a documented key exists.
#[test]
fn the_reference_lists_every_solver_key() {
    let text = std::fs::read_to_string(root().join("docs/reference.md")).unwrap();
    let case = text.split("\n### `touchdown case GEAR.toml`\n").nth(1).expect("a section of touchdown case");
    let case = case.split("\n#").next().unwrap();
    for key in SOLVER_KEYS {
        let row = format!("\n| `--{} ", key.flag);
        assert!(case.contains(&row), "the flags of touchdown case have no row {row:?}");
    }
    let section = text.split("\n### `[solver]`\n").nth(1).expect("docs/reference.md has a [solver] section");
    let section = section.split("\n#").next().unwrap();
    let documented: Vec<String> = section
        .lines()
        .filter(|l| l.starts_with("| `"))
        .map(|l| l.split('|').nth(1).unwrap().trim().to_string())
        .collect();
    let keys: Vec<String> =
        SOLVER_KEYS.iter().map(|k| k.forms().iter().map(|f| format!("`{f}`")).collect::<Vec<_>>().join(", ")).collect();
    assert_eq!(documented, keys);
}
