//! Scale-out on a real Slurm: the shipped `deploy/slurm/touchdown-array.sbatch`
//! submitted as a 4-task job array (numbered from 5, to show that the array's start does not
//! matter), its shards merged with `touchdown merge`, equal row for row to the unsharded run.
//!
//! Needs a Slurm that accepts jobs on this machine (`.ci/start-slurm` starts one): ignored where
//! `build.rs` finds none, and run (failing without one) under `CI=true`, where `.ci/run` starts
//! Slurm.

use std::process::Command;

use crate::common::{MC, TempDir, assert_same_results, manifest, root, run_cmd, touchdown};

#[cfg_attr(not(touchdown_slurm), ignore = "needs a Slurm that accepts jobs (.ci/start-slurm; CI=true requires one)")]
#[test]
fn a_slurm_job_array_merged_equals_the_unsharded_run() {
    let sinfo = Command::new("sinfo").args(["-h", "-o", "%T"]).output();
    assert!(
        sinfo.as_ref().is_ok_and(|o| o.status.success() && !o.stdout.is_empty()),
        "no Slurm accepts jobs here (sinfo: {sinfo:?}); .ci/start-slurm starts one"
    );
    let dir = TempDir::new("slurm");
    let campaign = dir.campaign("mc.toml", MC);
    let whole = dir.path("whole");
    let o = run_cmd(&campaign, &whole, &["--cases", "4000", "--quiet"]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    let sharded = dir.path("sharded");
    let o = Command::new("sbatch")
        .args(["--wait", "--array=5-8", "--cpus-per-task=1", "--time=10"])
        .arg(format!("--output={}/task-%a.log", dir.0.display()))
        .arg(format!("--chdir={}", dir.0.display()))
        .arg(root().join("deploy/slurm/touchdown-array.sbatch"))
        .args([campaign.to_str().unwrap(), sharded.to_str().unwrap(), "--device", "cpu", "--cases", "4000"])
        .env("TOUCHDOWN", env!("CARGO_BIN_EXE_touchdown"))
        .output()
        .expect("sbatch runs");
    let logs: String =
        (5..=8).map(|t| std::fs::read_to_string(dir.path(&format!("task-{t}.log"))).unwrap_or_default()).collect();
    assert!(o.status.success(), "sbatch: {}\n{}\ntask logs:\n{logs}", String::from_utf8_lossy(&o.stderr), o.status);
    let log = std::fs::read_to_string(dir.path("task-6.log")).unwrap();
    assert!(log.contains("shard 2/4 from SLURM_ARRAY_TASK_ID=6 SLURM_ARRAY_TASK_MIN=5"), "{log}");

    let shards: Vec<String> = (1..=4).map(|k| sharded.join(format!("shard-{k}-of-4")).display().to_string()).collect();
    for (k, s) in shards.iter().enumerate() {
        assert_eq!(manifest(s.as_ref())["shard"], format!("{}/4", k + 1));
    }
    let merged = dir.path("merged");
    let o = touchdown().arg("merge").args(&shards).arg("--out").arg(&merged).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_same_results(&whole, &merged);
}

/// The shipped `deploy/slurm/submit.sh`: the array and the merge job chained after it with
/// `--dependency=afterok`, waited for; its `OUT/merged` equals the unsharded run row for row.
/// A chain whose tasks fail cancels the merge: the script exits 1 and nothing is merged.
#[cfg_attr(not(touchdown_slurm), ignore = "needs a Slurm that accepts jobs (.ci/start-slurm; CI=true requires one)")]
#[test]
fn the_submit_script_merges_after_the_array_and_only_after_its_success() {
    let dir = TempDir::new("slurm-chain");
    let campaign = dir.campaign("mc.toml", MC);
    let whole = dir.path("whole");
    let o = run_cmd(&campaign, &whole, &["--cases", "3000", "--quiet"]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    let submit = |campaign: &str, out: &std::path::Path| {
        Command::new(root().join("deploy/slurm/submit.sh"))
            .args(["--shards", "3", "--cpus-per-task", "1", "--wait", campaign, out.to_str().unwrap()])
            .args(["--device", "cpu", "--cases", "3000"])
            .current_dir(&dir.0)
            .env("TOUCHDOWN", env!("CARGO_BIN_EXE_touchdown"))
            .env("SBATCH_TIMELIMIT", "10")
            .output()
            .expect("submit.sh runs")
    };
    let chained = dir.path("chained");
    let o = submit(campaign.to_str().unwrap(), &chained);
    assert!(
        o.status.success(),
        "submit.sh: {}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    assert_same_results(&whole, &chained.join("merged"));

    let failed = dir.path("failed");
    let o = submit(dir.path("missing.toml").to_str().unwrap(), &failed);
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("did not complete (JobState=CANCELLED)"));
    assert!(!failed.join("merged").exists(), "a merge ran after failed tasks");
}
