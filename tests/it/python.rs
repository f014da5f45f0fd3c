//! The Python package (`python/`): its pytest suite, which compares `touchdown.case`, `run` and
//! `validate` with this build's CLI, and runs the user guide's example. It runs against the
//! package installed in python3 (`pip install ./python`), which `build.rs` requires to be built
//! from this commit; elsewhere the test is ignored (under CI=true it must run).

use std::process::Command;

#[test]
#[cfg_attr(
    not(touchdown_python),
    ignore = "needs the Python package of this commit, pytest, pandas and polars (pip install ./python pytest pandas polars; CI=true requires them)"
)]
fn the_python_package_gives_the_clis_numbers() {
    let out = Command::new("python3")
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider", "-rs", "python/tests"])
        .env("TOUCHDOWN_BIN", env!("CARGO_BIN_EXE_touchdown"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("python3 runs");
    let report = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "pytest failed:\n{report}");
    // A skipped Python test would pass unseen inside this one.
    assert!(!report.contains("skipped"), "pytest skipped tests:\n{report}");
    assert!(report.contains(" passed"), "{report}");
}
