//! Faults: a run killed with SIGKILL at any moment resumes from its last completed
//! batch and ends with the uninterrupted result; a rerun with other inputs is refused; an
//! unwritable output directory and a full disk end the run with exit 3 and no file that could be
//! mistaken for a result; a GPU device lost mid-campaign sends its batches to the CPU path and
//! the manifest records it.
//!
//! The binary runs on the CPU path (`--device cpu`). The disk fills through a file-size limit
//! on the child (RLIMIT_FSIZE: writes beyond it fail with EFBIG), which works unprivileged and
//! as root alike. The GPU tests are ignored where `build.rs` finds no GPU driver, and run (and
//! fail without one) under `CI=true` or `TOUCHDOWN_REQUIRE_GPU=1`.

use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use crate::common::{MC, TempDir, assert_same_results, manifest, rows, run_cmd};
use touchdown::campaign::{Campaign, Overrides, Shard};
use touchdown::engine::{CpuEngine, Engine, EngineInfo};
use touchdown::gpu::GpuEngine;
use touchdown::model::CaseInput;
use touchdown::run::{RESULT_FILES, RunOptions, WORK_DIR, run_campaign};
use touchdown::solver::{Outcome, SolverOptions};

/// Completed checkpoint parts in `out`: those whose digest is written.
pub(crate) fn parts(out: &Path) -> usize {
    let Ok(dir) = std::fs::read_dir(out.join(WORK_DIR)) else { return 0 };
    dir.filter(|e| {
        let name = e.as_ref().unwrap().file_name();
        let name = name.to_string_lossy();
        name.starts_with("part-") && name.ends_with(".sha256")
    })
    .count()
}

pub(crate) fn spawn(mut cmd: Command) -> Child {
    cmd.stdout(Stdio::null()).stderr(Stdio::piped()).spawn().expect("the touchdown binary starts")
}

/// Waits until `ready` holds, then kills `child` with SIGKILL; returns its stderr.
pub(crate) fn kill_when(mut child: Child, ready: impl Fn() -> bool) -> String {
    let started = Instant::now();
    while !ready() {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before the moment to kill it: enlarge the campaign"
        );
        assert!(started.elapsed() < Duration::from_secs(60), "the moment to kill never came");
        std::thread::sleep(Duration::from_millis(2));
    }
    assert!(child.try_wait().unwrap().is_none(), "the run ended before it was killed: enlarge the campaign");
    child.kill().unwrap(); // SIGKILL
    let out = child.wait_with_output().unwrap();
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn finish(mut cmd: Command) -> Output {
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), String::from_utf8_lossy(&o.stderr));
    o
}

/// No result file, and no temporary one, in `out`: nothing a reader could take for a result.
fn assert_no_result(out: &Path) {
    for name in RESULT_FILES {
        assert!(!out.join(name).exists(), "{name} left in {}", out.display());
    }
    if let Ok(entries) = std::fs::read_dir(out) {
        for e in entries {
            let name = e.unwrap().file_name().to_string_lossy().into_owned();
            assert!(!name.ends_with(".tmp"), "{name} left in {}", out.display());
        }
    }
}

/// A campaign killed with SIGKILL three times (very early, after its first checkpoint, in the
/// middle) and rerun with the same command each time: every rerun resumes where the last one
/// stopped and the end result equals an uninterrupted run's, row for row.
#[test]
fn killed_runs_resume_and_end_with_the_uninterrupted_result() {
    let dir = TempDir::new("faults-kill");
    let campaign = dir.campaign("mc.toml", MC);
    let (whole, out) = (dir.path("whole"), dir.path("killed"));
    let args = ["--batch-size", "2000"]; // 20 batches of the 40,000 cases
    finish(run_cmd(&campaign, &whole, &args));

    kill_when(spawn(run_cmd(&campaign, &out, &args)), || true);
    std::thread::sleep(Duration::from_millis(20));
    assert_no_result(&out);
    kill_when(spawn(run_cmd(&campaign, &out, &args)), || parts(&out) >= 1);
    assert_no_result(&out);
    let first = parts(&out);
    let resumed = format!("resuming the interrupted run in {} from case {}", out.display(), first * 2000);
    let stderr = kill_when(spawn(run_cmd(&campaign, &out, &args)), || parts(&out) >= first + 8);
    assert!(stderr.contains(&resumed), "{stderr}");
    assert_no_result(&out);
    let second = parts(&out);
    assert!(second >= first + 8 && second < 20, "{second} parts");

    let o = finish(run_cmd(&campaign, &out, &args));
    let stderr = String::from_utf8_lossy(&o.stderr);
    let done = second * 2000;
    assert!(stderr.contains(&format!("from case {done} ({done} of 40000 cases done)")), "{stderr}");
    assert!(!out.join(WORK_DIR).exists(), "the checkpoint is removed once the result is committed");
    assert_same_results(&whole, &out);
    let (mut a, mut b) = (manifest(&whole), manifest(&out));
    assert_eq!(a["resumed_from_case"], serde_json::Value::Null);
    assert_eq!(b["resumed_from_case"], done as u64);
    for key in ["wall_time_s", "cases_per_second", "timings", "resumed_from_case", "manifest_sha256"] {
        a.as_object_mut().unwrap().remove(key);
        b.as_object_mut().unwrap().remove(key);
    }
    assert_eq!(a, b, "the manifests differ beyond timing and the resume");
}

/// A rerun with other inputs than the interrupted run's is refused (exit 2) and leaves its
/// checkpoint alone; the same command then resumes it.
#[test]
fn a_rerun_with_other_inputs_is_refused() {
    let dir = TempDir::new("faults-other");
    let campaign = dir.campaign("mc.toml", MC);
    let out = dir.path("out");
    let args = ["--cases", "8000", "--batch-size", "500"];
    kill_when(spawn(run_cmd(&campaign, &out, &args)), || parts(&out) >= 1);
    let kept = parts(&out);
    let other_seed = ["--cases", "8000", "--batch-size", "500", "--seed", "7"];
    let other_cases = ["--cases", "9000", "--batch-size", "500"];
    for (other, differs) in
        [(&other_seed[..], "seed 42 there, 7 now"), (&other_cases[..], "cases 8000 there, 9000 now")]
    {
        let o = run_cmd(&campaign, &out, other).output().unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(differs) && stderr.contains("delete this directory to start over"), "{stderr}");
        assert_eq!(parts(&out), kept, "the checkpoint is left alone");
        assert_no_result(&out);
    }
    // Other solver options in the campaign's [solver]: refused, naming the option.
    let text = std::fs::read_to_string(&campaign).unwrap();
    std::fs::write(&campaign, format!("{text}\n[solver]\nmax_time = \"0.5 s\"\n")).unwrap();
    let o = run_cmd(&campaign, &out, &args).output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("solver.max_time_s \"2.0\" there, \"0.5\" now"), "{stderr}");
    assert_eq!(parts(&out), kept, "the checkpoint is left alone");
    std::fs::write(&campaign, text).unwrap();
    finish(run_cmd(&campaign, &out, &args));
    assert_eq!(manifest(&out)["resumed_from_case"], (kept * 500) as u64);
}

/// An output directory that cannot be created (its parent is a file, as root too; or it is a
/// file itself): exit 3, the message names the directory and the OS error, nothing is written.
#[test]
fn an_unwritable_output_directory_exits_3() {
    let dir = TempDir::new("faults-unwritable");
    let campaign = dir.campaign("mc.toml", MC);
    let file = dir.path("a-file");
    std::fs::write(&file, "not a directory").unwrap();
    for (out, os_error) in
        [(file.join("out"), "Not a directory (os error 20)"), (file.clone(), "File exists (os error 17)")]
    {
        let o = run_cmd(&campaign, &out, &["--cases", "100"]).output().unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(3), "{stderr}");
        assert!(stderr.contains(&format!("cannot create the output directory {}", out.display())), "{stderr}");
        assert!(stderr.contains(os_error), "{stderr}");
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "not a directory");
    assert_eq!(std::fs::read_dir(&dir.0).unwrap().count(), 2, "only the campaign and the file");
}

/// `cmd` with its files limited to `bytes` (RLIMIT_FSIZE), SIGXFSZ ignored so that a write
/// beyond the limit fails with EFBIG, as on a full disk.
fn with_file_size_limit(mut cmd: Command, bytes: u64) -> Command {
    // SAFETY: between fork and exec the closure calls only async-signal-safe functions.
    unsafe {
        cmd.pre_exec(move || {
            libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
            let limit = libc::rlimit { rlim_cur: bytes as libc::rlim_t, rlim_max: bytes as libc::rlim_t };
            if libc::setrlimit(libc::RLIMIT_FSIZE, &limit) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    cmd
}

/// The disk fills while a checkpoint part is written, then while `cases.parquet` is assembled:
/// each time exit 3, a message naming the file and the OS error, and no result file; the same
/// command with room to write resumes and ends with the uninterrupted result.
#[test]
fn a_full_disk_exits_3_leaves_no_result_and_the_rerun_resumes() {
    let dir = TempDir::new("faults-full");
    let campaign = dir.campaign("mc.toml", MC);
    let (whole, out) = (dir.path("whole"), dir.path("out"));
    // 16 parts of about 90 kB each, a cases file of about 1.5 MB.
    let args = ["--cases", "8000", "--batch-size", "500", "--quiet"];
    finish(run_cmd(&campaign, &whole, &args));
    for (limit, file) in
        [(10_000, format!("{WORK_DIR}/part-000000.parquet")), (200_000, format!("{WORK_DIR}/result/cases.parquet"))]
    {
        let o = with_file_size_limit(run_cmd(&campaign, &out, &args), limit).output().unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(3), "{stderr}");
        assert!(stderr.contains(&out.join(&file).display().to_string()), "{stderr}");
        assert!(
            stderr.contains("File too large (os error 27)") && stderr.contains("rerun the same command"),
            "{stderr}"
        );
        assert_no_result(&out);
        let left: Vec<String> =
            std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        assert_eq!(left, [WORK_DIR], "only the checkpoint is left");
    }
    assert_eq!(parts(&out), 16, "every batch was kept before the cases file filled the disk");
    let o = finish(run_cmd(&campaign, &out, &args[..4]));
    assert!(String::from_utf8_lossy(&o.stderr).contains("from case 8000 (8000 of 8000 cases done)"));
    assert_same_results(&whole, &out);
    // The disk fills while the rerun of the finished command assembles its result: exit 3,
    // and the finished result is still there, whole.
    let finished = snapshot(&out);
    let o = with_file_size_limit(run_cmd(&campaign, &out, &args), 200_000).output().unwrap();
    assert_eq!(o.status.code(), Some(3), "{}", String::from_utf8_lossy(&o.stderr));
    for (name, bytes) in &finished {
        assert_eq!(std::fs::read(out.join(name)).ok().as_ref(), Some(bytes), "{name} changed");
    }
    assert!(verify(&out).status.success());
}

/// The GPU path, whose device is lost before batch `lose_before`.
struct LosesDevice {
    gpu: GpuEngine,
    lose_before: usize,
}

impl Engine for LosesDevice {
    fn info(&self) -> EngineInfo {
        self.gpu.info()
    }
    fn run_batch(&mut self, cases: &[CaseInput]) -> Vec<Outcome> {
        if self.lose_before == 0 {
            self.gpu.destroy_device();
        }
        self.lose_before = self.lose_before.wrapping_sub(1);
        self.gpu.run_batch(cases)
    }
    fn run_sampled(&mut self, cases: &[CaseInput], sample_times: &[f64]) -> Vec<Outcome> {
        self.gpu.run_sampled(cases, sample_times)
    }
    fn cases_recomputed_on_cpu(&self) -> u64 {
        self.gpu.cases_recomputed_on_cpu()
    }
    fn fallback_reason(&self) -> Option<String> {
        self.gpu.fallback_reason()
    }
}

/// A campaign on the GPU path whose device is lost after its first batch: the later batches
/// are computed on the CPU path, equal to a CPU run's rows, and the manifest records it.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn a_lost_gpu_device_sends_its_batches_to_the_cpu_and_the_manifest_says_so() {
    let gpu = GpuEngine::new(None, SolverOptions::default()).unwrap_or_else(|e| panic!("no usable GPU adapter: {e}"));
    let dir = TempDir::new("faults-gpu");
    let path = dir.campaign("mc.toml", MC);
    let campaign = Campaign::load(&path, Overrides { cases: Some(600), seed: None, sampling: None }).unwrap();
    let opts = |out: &str| RunOptions {
        out_dir: dir.path(out),
        shard: Shard::WHOLE,
        batch_size: 200,
        device_note: "test".into(),
        engine_start_s: 0.0,
    };
    let mut lost = LosesDevice { gpu, lose_before: 1 };
    let m = run_campaign(&campaign, &mut lost, &opts("gpu"), &mut |_| {}).unwrap();
    let mut cpu = CpuEngine { opts: SolverOptions::default() };
    run_campaign(&campaign, &mut cpu, &opts("cpu"), &mut |_| {}).unwrap();

    let written = manifest(&dir.path("gpu"));
    assert_eq!(written["device"], "gpu");
    assert!(m.cases_recomputed_on_cpu >= 400, "{}", m.cases_recomputed_on_cpu);
    assert_eq!(written["cases_recomputed_on_cpu"], m.cases_recomputed_on_cpu);
    let failure = written["device_failure"].as_str().expect("the manifest says why");
    assert!(failure.contains("lost"), "{failure}");
    let (gpu_rows, cpu_rows) = (rows(&dir.path("gpu/cases.parquet")).1, rows(&dir.path("cpu/cases.parquet")).1);
    assert!(gpu_rows[200..] == cpu_rows[200..], "the batches after the loss are the CPU path's");
    // The first batch ran on the GPU (f32): the same inputs and statuses as the CPU path's.
    let head = |r: &String| r.split('|').take(7).collect::<Vec<_>>().join("|");
    assert_eq!(
        gpu_rows[..200].iter().map(head).collect::<Vec<_>>(),
        cpu_rows[..200].iter().map(head).collect::<Vec<_>>()
    );
}

// --- Nothing lost, nothing silently wrong. ---

/// `touchdown verify DIR`.
fn verify(dir: &Path) -> Output {
    crate::common::touchdown().args(["verify", dir.to_str().unwrap()]).output().unwrap()
}

/// Flips bit `bit` of byte `at` of `path`.
fn flip_bit(path: &Path, at: usize, bit: u8) {
    let mut bytes = std::fs::read(path).unwrap();
    bytes[at] ^= 1 << bit;
    std::fs::write(path, bytes).unwrap();
}

/// Every file under `dir` (recursively, links as their targets' names) with its bytes.
fn snapshot(dir: &Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    let mut out = std::collections::BTreeMap::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let path = e.unwrap().path();
            let name = path.strip_prefix(dir).unwrap().display().to_string();
            let meta = std::fs::symlink_metadata(&path).unwrap();
            if meta.is_symlink() {
                out.insert(name, std::fs::read_link(&path).unwrap().display().to_string().into_bytes());
            } else if meta.is_dir() {
                out.insert(name + "/", Vec::new());
                todo.push(path);
            } else {
                out.insert(name, std::fs::read(&path).unwrap());
            }
        }
    }
    out
}

/// A checkpoint of 8 parts of 500 cases each, left by a run whose disk filled while it
/// assembled `cases.parquet` (deterministic, unlike a kill): exit 3.
fn checkpoint_of_8_parts(campaign: &Path, out: &Path) {
    let args = ["--cases", "4000", "--batch-size", "500", "--quiet"];
    let o = with_file_size_limit(run_cmd(campaign, out, &args), 200_000).output().unwrap();
    assert_eq!(o.status.code(), Some(3), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(parts(out), 8);
}

/// A checkpoint part with one flipped bit, a truncated one and one replaced by a link
/// are never used: the rerun says so, computes them again and ends with the uninterrupted
/// result, and the manifest counts them.
#[test]
fn a_corrupt_checkpoint_part_is_computed_again() {
    let dir = TempDir::new("faults-corrupt-part");
    let campaign = dir.campaign("mc.toml", MC);
    let (whole, out) = (dir.path("whole"), dir.path("out"));
    let args = ["--cases", "4000", "--batch-size", "500"];
    finish(run_cmd(&campaign, &whole, &args));
    checkpoint_of_8_parts(&campaign, &out);
    let part = |k: usize| out.join(WORK_DIR).join(format!("part-{k:06}.parquet"));
    let len = std::fs::metadata(part(1)).unwrap().len() as usize;
    flip_bit(&part(1), len / 2, 3);
    let bytes = std::fs::read(part(4)).unwrap();
    std::fs::write(part(4), &bytes[..bytes.len() - 100]).unwrap();
    let outside = dir.path("outside.parquet");
    std::fs::write(&outside, std::fs::read(part(6)).unwrap()).unwrap();
    std::fs::remove_file(part(6)).unwrap();
    std::os::unix::fs::symlink(&outside, part(6)).unwrap();
    let before = std::fs::read(&outside).unwrap();

    let o = finish(run_cmd(&campaign, &out, &args));
    let stderr = String::from_utf8_lossy(&o.stderr);
    for k in [1, 4, 6] {
        assert!(stderr.contains(&format!("checkpoint part {k} is not used")), "{stderr}");
    }
    assert!(!stderr.contains("checkpoint part 0 "), "{stderr}");
    assert_same_results(&whole, &out);
    assert_eq!(manifest(&out)["checkpoint_parts_rejected"], 3);
    assert_eq!(std::fs::read(&outside).unwrap(), before, "the link's target is left alone");
    assert!(verify(&out).status.success());
}

/// `touchdown verify` passes a finished result and finds one flipped bit in any of its files
/// (exit 1, naming the file); a directory that is no result is bad input (exit 2).
#[test]
fn verify_finds_a_flipped_bit_in_any_result_file() {
    let dir = TempDir::new("faults-verify");
    let campaign = dir.campaign("mc.toml", MC);
    let out = dir.path("out");
    finish(run_cmd(&campaign, &out, &["--cases", "1000", "--quiet"]));
    let o = verify(&out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stdout));
    let files: Vec<&str> = RESULT_FILES.iter().copied().filter(|f| out.join(f).exists()).collect();
    assert_eq!(files.len(), 6, "{files:?}");
    for file in files {
        let path = out.join(file);
        let clean = std::fs::read(&path).unwrap();
        for at in [0, clean.len() / 3, clean.len() - 1] {
            flip_bit(&path, at, (at % 8) as u8);
            let o = verify(&out);
            let stdout = String::from_utf8_lossy(&o.stdout);
            assert_eq!(o.status.code(), Some(1), "{file} byte {at}: {stdout}");
            assert!(stdout.contains(&format!("FAIL  {file}")), "{file} byte {at}: {stdout}");
            std::fs::write(&path, &clean).unwrap();
        }
    }
    assert!(verify(&out).status.success());
    let o = verify(&dir.0);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no manifest.json"));
}

/// A rerun of a finished command keeps the finished result until the new one is
/// complete: killed in the middle, it leaves the old result whole (verified); killed between
/// any two steps of the final move, the next run finishes the move and ends with the new
/// result.
#[test]
fn a_finished_result_survives_a_rerun_killed_at_any_moment() {
    let dir = TempDir::new("faults-rerun");
    let campaign = dir.campaign("mc.toml", MC);
    let (out, fresh) = (dir.path("out"), dir.path("fresh"));
    let old = ["--cases", "4000", "--batch-size", "500", "--seed", "1", "--quiet"];
    let new = ["--cases", "4000", "--batch-size", "500", "--seed", "2", "--quiet"];
    finish(run_cmd(&campaign, &fresh, &new));
    finish(run_cmd(&campaign, &out, &old));
    let finished = snapshot(&out);

    kill_when(spawn(run_cmd(&campaign, &out, &new)), || parts(&out) >= 2);
    for (name, bytes) in &finished {
        assert_eq!(std::fs::read(out.join(name)).ok().as_ref(), Some(bytes), "{name} changed");
    }
    assert!(verify(&out).status.success(), "the old result is whole");
    std::fs::remove_dir_all(out.join(WORK_DIR)).unwrap();

    // Steps of the move: the journal, the old manifest out, five data files, stale files,
    // the new manifest in; then the journal is gone.
    for step in 1..=9 {
        let o = run_cmd(&campaign, &out, &new).env("TOUCHDOWN_FAULT", format!("publish:{step}")).output().unwrap();
        assert!(!o.status.success(), "step {step}: the fault point was reached");
        assert!(out.join(WORK_DIR).join("publish.json").exists(), "step {step}: the journal is kept");
        let v = verify(&out);
        assert_eq!(v.status.code(), Some(1), "step {step}: an unfinished move does not verify");
        finish(run_cmd(&campaign, &out, &new));
        assert_same_results(&fresh, &out);
        assert_eq!(manifest(&out)["seed"], 2, "step {step}");
        assert!(verify(&out).status.success(), "step {step}: {}", String::from_utf8_lossy(&v.stdout));
        assert!(!out.join(WORK_DIR).exists(), "step {step}");
        // Back to the old result for the next step.
        std::fs::remove_dir_all(&out).unwrap();
        finish(run_cmd(&campaign, &out, &old));
    }
}

/// kill -9 at random moments of a rerun over a finished result (the same pseudo-random
/// moments each time, spread over a whole run's length): after every kill the directory holds
/// a whole result that verifies, or a move that the next run finishes; the last run ends with
/// the new result.
#[test]
fn kills_at_random_moments_never_lose_the_result() {
    let dir = TempDir::new("faults-random-kill");
    let campaign = dir.campaign("mc.toml", MC);
    let (out, fresh) = (dir.path("out"), dir.path("fresh"));
    let old = ["--cases", "4000", "--batch-size", "500", "--seed", "1", "--quiet"];
    let new = ["--cases", "4000", "--batch-size", "500", "--seed", "2", "--quiet"];
    let started = Instant::now();
    finish(run_cmd(&campaign, &fresh, &new));
    let whole_run = started.elapsed();
    finish(run_cmd(&campaign, &out, &old));
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    for k in 0..12 {
        state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        let at = whole_run.mul_f64((state >> 11) as f64 / (1u64 << 53) as f64 * 1.2);
        let child = spawn(run_cmd(&campaign, &out, &new));
        let moment = Instant::now();
        kill_at(child, moment + at);
        let v = verify(&out);
        let stdout = String::from_utf8_lossy(&v.stdout);
        let pending = out.join(WORK_DIR).join("publish.json").exists();
        assert!(v.status.success() || pending, "kill {k} after {at:?}: {stdout}");
    }
    finish(run_cmd(&campaign, &out, &new));
    assert_same_results(&fresh, &out);
    assert!(verify(&out).status.success());
}

/// Kills `child` with SIGKILL at `when`, or lets it end before.
fn kill_at(mut child: Child, when: Instant) {
    while Instant::now() < when {
        if child.try_wait().unwrap().is_some() {
            return;
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    let _ = child.kill();
    let _ = child.wait();
}

/// A cases file in the output folder under a result's name is an input, never
/// overwritten: the run is refused (exit 2) and the folder left as it was.
#[test]
fn an_input_in_the_output_folder_is_never_overwritten() {
    let dir = TempDir::new("faults-input-out");
    let out = dir.path("out");
    std::fs::create_dir_all(&out).unwrap();
    let column = std::sync::Arc::new(arrow_array::Float64Array::from(vec![2.0, 2.5]));
    let batch = arrow_array::RecordBatch::try_from_iter([("sink_rate_mps", column as arrow_array::ArrayRef)]).unwrap();
    let file = std::fs::File::create(out.join("cases.parquet")).unwrap();
    let mut w = parquet::arrow::ArrowWriter::try_new(file, batch.schema(), None).unwrap();
    w.write(&batch).unwrap();
    w.close().unwrap();
    let campaign =
        dir.campaign("table.toml", "name = \"table\"\ngear = \"GEAR\"\ncases_file = \"out/cases.parquet\"\n");
    let before = snapshot(&out);
    let o = run_cmd(&campaign, &out, &[]).output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("is an input of this command and would be overwritten"), "{stderr}");
    assert_eq!(snapshot(&out), before);
}

/// A campaign named ".." or "." cannot write outside `output/`: refused, and the
/// working directory's own files are left alone.
#[test]
fn a_name_cannot_escape_the_output_folder() {
    let dir = TempDir::new("faults-name");
    std::fs::write(dir.path("cases.parquet"), "mine").unwrap();
    std::fs::write(dir.path("manifest.json"), "mine").unwrap();
    for name in ["..", ".", ".hidden"] {
        let campaign = dir.campaign("c.toml", &MC.replace("name = \"test-mc\"", &format!("name = \"{name}\"")));
        let before = snapshot(&dir.0);
        let o = crate::common::touchdown()
            .current_dir(dir.path("."))
            .args(["run", campaign.to_str().unwrap(), "--device", "cpu", "--cases", "10"])
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{name}: {stderr}");
        assert!(stderr.contains("name") && stderr.contains("not a usable name"), "{stderr}");
        assert_eq!(snapshot(&dir.0), before, "{name}");
    }
}

/// Shards of `MC` (4000 cases) in `dir/s1`, `dir/s2`, on the path `devices[k]`.
fn two_shards(dir: &TempDir, campaign: &Path, devices: [&str; 2]) -> [std::path::PathBuf; 2] {
    [1, 2].map(|k| {
        let out = dir.path(&format!("s{k}"));
        let mut cmd = crate::common::touchdown();
        cmd.args(["run", campaign.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"])
            .args(["--cases", "4000", "--batch-size", "1000", "--shard", &format!("{k}/2")])
            .args(["--device", devices[k - 1]]);
        finish(cmd);
        out
    })
}

fn merge_cmd(shards: &[std::path::PathBuf], out: &Path, extra: &[&str]) -> Command {
    let mut cmd = crate::common::touchdown();
    cmd.arg("merge").args(shards).args(["--out", out.to_str().unwrap()]).args(extra);
    cmd
}

/// A refused merge leaves a finished result in its --out as it was; an accepted one keeps the
/// shards' row groups (not one per 1,024 rows) and verifies.
#[test]
fn a_refused_merge_changes_nothing_and_a_merge_keeps_row_groups() {
    let dir = TempDir::new("faults-merge");
    let campaign = dir.campaign("mc.toml", MC);
    let shards = two_shards(&dir, &campaign, ["cpu", "cpu"]);
    let out = dir.path("merged");
    finish(merge_cmd(&shards, &out, &[]));
    assert!(verify(&out).status.success());
    let meta =
        parquet::file::reader::SerializedFileReader::new(std::fs::File::open(out.join("cases.parquet")).unwrap())
            .unwrap();
    use parquet::file::reader::FileReader;
    assert_eq!(meta.metadata().num_row_groups(), 4, "the shards' four batches of 1000");
    let before = snapshot(&out);
    let o = merge_cmd(&shards[..1], &out, &[]).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(snapshot(&out), before, "a refused merge leaves --out alone");
    // A shard with a flipped bit is refused too.
    let cases = shards[1].join("cases.parquet");
    let clean = std::fs::read(&cases).unwrap();
    flip_bit(&cases, clean.len() / 2, 0);
    let o = merge_cmd(&shards, &out, &[]).output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("fails verification") && stderr.contains("cases.parquet"), "{stderr}");
    assert_eq!(snapshot(&out), before);
}

/// Two merges into one folder at once, and a merge while a run writes it: the lock
/// lets one writer in at a time (the other exits 3 saying so) and the result verifies.
#[test]
fn concurrent_merges_and_runs_take_turns() {
    let dir = TempDir::new("faults-concurrent");
    let campaign = dir.campaign("mc.toml", MC);
    let shards = two_shards(&dir, &campaign, ["cpu", "cpu"]);
    let out = dir.path("merged");
    for _ in 0..5 {
        let children: Vec<Child> = (0..2)
            .map(|_| merge_cmd(&shards, &out, &[]).stdout(Stdio::null()).stderr(Stdio::piped()).spawn().unwrap())
            .collect();
        for child in children {
            let o = child.wait_with_output().unwrap();
            let stderr = String::from_utf8_lossy(&o.stderr);
            assert!(
                o.status.success() || (o.status.code() == Some(3) && stderr.contains("another touchdown run or merge")),
                "{stderr}"
            );
        }
        assert!(verify(&out).status.success());
    }
    let run_out = dir.path("run");
    let run = spawn(run_cmd(&campaign, &run_out, &["--cases", "8000", "--batch-size", "500"]));
    let started = Instant::now();
    while parts(&run_out) < 1 {
        assert!(started.elapsed() < Duration::from_secs(60));
        std::thread::sleep(Duration::from_millis(2));
    }
    let o = merge_cmd(&shards, &run_out, &[]).output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.code() == Some(3) && stderr.contains("another touchdown run or merge"), "{stderr}");
    let o = run.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(verify(&run_out).status.success());
}

/// Shards of the CPU (f64) and GPU (f32) paths are not merged unasked; with
/// `--allow-mixed` every row records its backend and precision, and the metadata says both.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn mixed_shards_are_merged_only_when_asked_and_then_say_so_per_row() {
    let dir = TempDir::new("faults-mixed");
    let campaign = dir.campaign("mc.toml", MC);
    let shards = two_shards(&dir, &campaign, ["cpu", "gpu"]);
    let out = dir.path("merged");
    let o = merge_cmd(&shards, &out, &[]).output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("--allow-mixed") && stderr.contains("gpu (f32)"), "{stderr}");
    assert!(!out.exists(), "a refused merge creates nothing");
    finish(merge_cmd(&shards, &out, &["--allow-mixed"]));
    assert!(verify(&out).status.success());
    let (names, rows) = rows(&out.join("cases.parquet"));
    assert_eq!(names[names.len() - 2..], ["backend", "precision"]);
    assert!(rows[0].ends_with("|cpu|f64|") && rows[3999].ends_with("|gpu|f32|"), "{} {}", rows[0], rows[3999]);
    let m = manifest(&out);
    assert_eq!((m["device"].as_str(), m["precision"].as_str()), (Some("cpu + gpu"), Some("f64 + f32")));
}

/// Links planted in the work folder are never followed: a `lock` that links to a file outside
/// leaves that file as it was, and the run ends with the uninterrupted result.
#[test]
fn links_in_the_work_folder_are_not_followed() {
    let dir = TempDir::new("faults-links");
    let campaign = dir.campaign("mc.toml", MC);
    let (whole, out) = (dir.path("whole"), dir.path("out"));
    let args = ["--cases", "4000", "--batch-size", "500", "--quiet"];
    finish(run_cmd(&campaign, &whole, &args));
    checkpoint_of_8_parts(&campaign, &out);
    let outside = dir.path("precious");
    std::fs::write(&outside, "precious").unwrap();
    let lock = out.join(WORK_DIR).join("lock");
    std::fs::remove_file(&lock).unwrap();
    std::os::unix::fs::symlink(&outside, &lock).unwrap();
    let digest = out.join(WORK_DIR).join("part-000002.sha256");
    std::fs::remove_file(&digest).unwrap();
    std::os::unix::fs::symlink(&outside, &digest).unwrap();
    finish(run_cmd(&campaign, &out, &args));
    assert_eq!(std::fs::read_to_string(&outside).unwrap(), "precious");
    assert_same_results(&whole, &out);
    // A work folder that is itself a link is refused.
    let elsewhere = dir.path("elsewhere");
    std::fs::create_dir_all(&elsewhere).unwrap();
    let linked = dir.path("linked");
    std::fs::create_dir_all(&linked).unwrap();
    std::os::unix::fs::symlink(&elsewhere, linked.join(WORK_DIR)).unwrap();
    let o = run_cmd(&campaign, &linked, &args).output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("follows no link"), "{stderr}");
    assert_eq!(std::fs::read_dir(&elsewhere).unwrap().count(), 0);
}

/// A batch size that would cut a run into more checkpoint parts than a run keeps is refused
/// before anything is written (it used to spend memory and file entries before the first case).
#[test]
fn too_many_batches_are_refused_before_anything_is_written() {
    let dir = TempDir::new("faults-batches");
    let campaign = dir.campaign("mc.toml", MC);
    let out = dir.path("out");
    let o = run_cmd(&campaign, &out, &["--cases", "200001", "--batch-size", "2"]).output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("--batch-size 2") && stderr.contains("100001 batches"), "{stderr}");
    assert!(!out.exists());
}

/// A merge whose move fails half-way (a folder stands where a result file goes) keeps the
/// journal and the staged result (exit 3), rather than dropping the new result after part of the
/// old one was replaced; once the folder is gone, the next merge finishes the move and verifies.
#[test]
fn a_move_that_fails_half_way_is_kept_for_the_next_command() {
    let dir = TempDir::new("faults-half-move");
    let campaign = dir.campaign("mc.toml", MC);
    let shards = two_shards(&dir, &campaign, ["cpu", "cpu"]);
    let out = dir.path("merged");
    finish(merge_cmd(&shards, &out, &[]));
    std::fs::remove_file(out.join("statistics.parquet")).unwrap();
    std::fs::create_dir_all(out.join("statistics.parquet").join("blocker")).unwrap();
    let o = merge_cmd(&shards, &out, &[]).output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{stderr}");
    assert!(out.join(WORK_DIR).join("publish.json").exists(), "the journal is kept: {stderr}");
    assert_eq!(verify(&out).status.code(), Some(1), "a pending move does not verify");
    std::fs::remove_dir_all(out.join("statistics.parquet")).unwrap();
    finish(merge_cmd(&shards, &out, &[]));
    assert!(verify(&out).status.success());
    assert!(!out.join(WORK_DIR).exists());
}
