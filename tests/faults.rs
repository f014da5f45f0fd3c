//! Faults (issue 7): a run killed with SIGKILL at any moment resumes from its last completed
//! batch and ends with the uninterrupted result; a rerun with other inputs is refused; an
//! unwritable output directory and a full disk end the run with exit 3 and no file that could be
//! mistaken for a result; a GPU device lost mid-campaign sends its batches to the CPU path and
//! the manifest records it.
//!
//! The binary runs on the CPU path (`--device cpu`). The disk fills through a file-size limit
//! on the child (RLIMIT_FSIZE: writes beyond it fail with EFBIG), which works unprivileged and
//! as root alike. The GPU test skips without an adapter and fails instead under `CI=true` or
//! `TOUCHDOWN_REQUIRE_GPU=1`.

mod common;

use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::{MC, TempDir, assert_same_results, manifest, rows, run_cmd};
use touchdown::campaign::{Campaign, Overrides, RESULT_FILES, RunOptions, Shard, WORK_DIR, run_campaign};
use touchdown::engine::{CaseInput, CpuEngine, Engine, EngineInfo};
use touchdown::gpu::GpuEngine;
use touchdown::solver::{Outcome, SolverOptions};

/// Completed checkpoint parts in `out`: those whose digest is written.
fn parts(out: &Path) -> usize {
    let Ok(dir) = std::fs::read_dir(out.join(WORK_DIR)) else { return 0 };
    dir.filter(|e| {
        let name = e.as_ref().unwrap().file_name();
        let name = name.to_string_lossy();
        name.starts_with("part-") && name.ends_with(".sha256")
    })
    .count()
}

fn spawn(mut cmd: Command) -> Child {
    cmd.stdout(Stdio::null()).stderr(Stdio::piped()).spawn().expect("the touchdown binary starts")
}

/// Waits until `ready` holds, then kills `child` with SIGKILL; returns its stderr.
fn kill_when(mut child: Child, ready: impl Fn() -> bool) -> String {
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
    for key in ["wall_time_s", "cases_per_second", "resumed_from_case", "manifest_sha256"] {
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
    for (limit, file) in [(10_000, format!("{WORK_DIR}/part-000000.parquet")), (200_000, format!("{WORK_DIR}/result/cases.parquet"))] {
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
}

fn gpu_required() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true") || std::env::var("TOUCHDOWN_REQUIRE_GPU").is_ok_and(|v| v == "1")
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
    fn cases_recomputed_on_cpu(&self) -> u64 {
        self.gpu.cases_recomputed_on_cpu()
    }
    fn fallback_reason(&self) -> Option<String> {
        self.gpu.fallback_reason()
    }
}

/// A campaign on the GPU path whose device is lost after its first batch: the later batches
/// are computed on the CPU path, equal to a CPU run's rows, and the manifest records it.
#[test]
fn a_lost_gpu_device_sends_its_batches_to_the_cpu_and_the_manifest_says_so() {
    let gpu = match GpuEngine::new(None, SolverOptions::default()) {
        Ok(g) => g,
        Err(e) if !gpu_required() => return eprintln!("skip: {e}"),
        Err(e) => panic!("a GPU adapter is required here (CI or TOUCHDOWN_REQUIRE_GPU): {e}"),
    };
    let dir = TempDir::new("faults-gpu");
    let path = dir.campaign("mc.toml", MC);
    let campaign = Campaign::load(&path, Overrides { cases: Some(600), seed: None }).unwrap();
    let opts = |out: &str| RunOptions {
        out_dir: dir.path(out),
        shard: Shard::WHOLE,
        batch_size: 200,
        device_note: "test".into(),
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
