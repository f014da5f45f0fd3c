//! Tells the test suite which optional tools this machine has (a GPU driver, python3 with pyarrow,
//! DuckDB, pandas, polars and openpyxl, a Slurm that accepts jobs, kubernetes-validate, Chromium
//! with poppler's pdftotext, the Python package of this commit), as the cfgs `touchdown_gpu`,
//! `touchdown_pyarrow`, `touchdown_slurm`, `touchdown_kubeval`, `touchdown_chromium` and
//! `touchdown_python`. A test that needs a missing
//! tool is then ignored, with the reason, in the runner's summary, never counted as passed. Under `CI=true` (and for the GPU also
//! `TOUCHDOWN_REQUIRE_GPU=1`) every tool counts as present, so a missing one fails its tests.
//! After installing a tool, `touch build.rs` makes cargo look again.

use std::path::Path;
use std::process::Command;

fn main() {
    println!("cargo::rerun-if-changed=build.rs");
    let commit = commit();
    println!("cargo::rerun-if-env-changed=CI");
    println!("cargo::rerun-if-env-changed=TOUCHDOWN_REQUIRE_GPU");
    let ci = std::env::var("CI").is_ok_and(|v| v == "true");
    let require_gpu = std::env::var("TOUCHDOWN_REQUIRE_GPU").is_ok_and(|v| v == "1");
    let tools = [
        ("touchdown_gpu", ci || require_gpu || gpu_driver()),
        ("touchdown_pyarrow", ci || succeeds("python3", &["-c", "import pyarrow, duckdb, pandas, polars, openpyxl"])),
        ("touchdown_slurm", ci || slurm()),
        ("touchdown_kubeval", ci || succeeds("kubernetes-validate", &["--version"])),
        ("touchdown_chromium", ci || (succeeds("chromium", &["--version"]) && succeeds("pdftotext", &["-v"]))),
        ("touchdown_python", ci || python_package_of(&commit)),
    ];
    for (cfg, present) in tools {
        println!("cargo::rustc-check-cfg=cfg({cfg})");
        if present {
            println!("cargo::rustc-cfg={cfg}");
        }
    }
}

/// A Vulkan driver (an installable client driver manifest, as lavapipe's), or Metal or DX12,
/// which come with the system.
fn gpu_driver() -> bool {
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    if os == "macos" || os == "windows" {
        return true;
    }
    ["/usr/share/vulkan/icd.d", "/etc/vulkan/icd.d", "/usr/local/share/vulkan/icd.d"].iter().any(|dir| {
        println!("cargo::rerun-if-changed={dir}");
        Path::new(dir).read_dir().is_ok_and(|mut entries| entries.next().is_some())
    })
}

/// The commit being built, as `TOUCHDOWN_COMMIT` (`touchdown --version`, the manifest and the
/// Parquet metadata): the full hash, with `-dirty` where tracked files differ from it, or
/// `unknown` outside a git checkout (a source archive). Looked at again when HEAD, the index or
/// a source moves.
fn commit() -> String {
    let git = |args: &[&str]| {
        Command::new("git")
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    let commit = match git(&["rev-parse", "HEAD"]) {
        Some(hash) => {
            let dirty = git(&["status", "--porcelain", "--untracked-files=no"]).is_some_and(|s| !s.is_empty());
            if dirty { format!("{hash}-dirty") } else { hash }
        }
        None => "unknown".to_string(),
    };
    println!("cargo::rustc-env=TOUCHDOWN_COMMIT={commit}");
    // HEAD names a branch, whose ref file (or packed-refs) moves with each commit; the index
    // with each `git add`. `--git-path` finds them in a worktree too.
    let branch = git(&["symbolic-ref", "-q", "HEAD"]);
    for f in ["HEAD", "index", "packed-refs"].iter().copied().chain(branch.as_deref()) {
        // A path that does not exist would make cargo run this script at every build.
        if let Some(path) =
            git(&["rev-parse", "--path-format=absolute", "--git-path", f]).filter(|p| Path::new(p).exists())
        {
            println!("cargo::rerun-if-changed={path}");
        }
    }
    for tracked in ["src", "shaders", "Cargo.toml", "Cargo.lock"] {
        println!("cargo::rerun-if-changed={tracked}");
    }
    commit
}

/// The Python package (`pip install ./python`) built from `commit`, with pytest, pandas and
/// polars: a package of another commit would test other code than this build's.
fn python_package_of(commit: &str) -> bool {
    let probe = "import touchdown, pytest, pandas, polars; print(touchdown.COMMIT)";
    Command::new("python3")
        .args(["-c", probe])
        .output()
        .is_ok_and(|o| o.status.success() && String::from_utf8_lossy(&o.stdout).trim() == commit)
}

/// A Slurm controller that answers (`sinfo` lists a node state).
fn slurm() -> bool {
    Command::new("sinfo").args(["-h", "-o", "%T"]).output().is_ok_and(|o| o.status.success() && !o.stdout.is_empty())
}

fn succeeds(program: &str, args: &[&str]) -> bool {
    Command::new(program).args(args).output().is_ok_and(|o| o.status.success())
}
