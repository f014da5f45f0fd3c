//! The validation suite: the engine against the numbers and findings of the source reports,
//! exact analytic solutions, invariants and converged reference runs. Each check names its
//! source. `touchdown validate` prints them; the tests assert that they pass.
pub mod acolag;
pub mod acolag_airplane;
pub mod analytic;
pub mod bendix;
pub mod check;
pub mod convergence;
pub mod ground;
pub mod naca1154;
pub mod rollout;
pub mod runs;
pub mod theisen;
pub mod tnd8080;
pub mod wahi;

pub use check::{Check, Tolerance};

/// `load(dir)` on a scratch folder of this process (the shipped files written there are read as
/// a run reads them), the folder removed whatever it returns.
fn in_scratch<T>(what: &str, load: impl FnOnce(&std::path::Path) -> Result<T, String>) -> Result<T, String> {
    let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.subsec_nanos());
    let dir = std::env::temp_dir().join(format!("touchdown-validate-{what}-{}-{nanos}", std::process::id()));
    let loaded = load(&dir);
    let _ = std::fs::remove_dir_all(&dir);
    loaded
}

/// Every check of the suite.
pub fn all() -> Vec<Check> {
    let mut checks = naca1154::checks();
    checks.extend(analytic::checks());
    checks.extend(theisen::checks());
    checks.extend(wahi::checks());
    checks.extend(tnd8080::checks());
    checks.extend(acolag::checks());
    checks.extend(acolag_airplane::checks());
    checks.extend(rollout::checks());
    checks.extend(ground::checks());
    checks.extend(bendix::checks());
    checks.extend(convergence::checks());
    checks
}

/// The checks as a text table: case, quantity, expected (source), computed, tolerance, result.
pub fn table(checks: &[Check], failures_only: bool) -> String {
    let mut s = format!(
        "{:<22} {:<58} {:>14} {:>14} {:>11} {:<4}  {}\n",
        "case", "quantity", "expected", "computed", "tolerance", "", "source"
    );
    for c in checks.iter().filter(|c| !failures_only || !c.passed()) {
        let tol = match c.tolerance {
            Tolerance::Relative(t) => format!("{t:.0e} rel"),
            Tolerance::Absolute(t) => format!("{t:.1e} abs"),
            Tolerance::Holds => "holds".to_string(),
        };
        let (exp, comp) = match c.tolerance {
            Tolerance::Holds => ("true".to_string(), if c.passed() { "true" } else { "false" }.to_string()),
            _ => (format!("{:.6e}", c.expected), format!("{:.6e}", c.computed)),
        };
        s += &format!(
            "{:<22} {:<58} {:>14} {:>14} {:>11} {:<4}  {}\n",
            c.case,
            c.quantity,
            exp,
            comp,
            tol,
            if c.passed() { "pass" } else { "FAIL" },
            c.source
        );
    }
    s
}

/// The checks as one JSON object (docs/reference.md, `touchdown validate`): `checks` (only the
/// failed ones with `failures_only`), each with `case`, `quantity`, `expected`, `computed`,
/// `tolerance_kind`, `tolerance`, `passed` and `source`; then `passed`, `failed` and `checks_run`
/// over the whole suite, and `wall_time_s`. A number that is not finite is `null`.
pub fn json(checks: &[Check], failures_only: bool, wall_time_s: f64) -> serde_json::Value {
    let rows: Vec<serde_json::Value> = checks
        .iter()
        .filter(|c| !failures_only || !c.passed())
        .map(|c| {
            let (kind, tol) = match c.tolerance {
                Tolerance::Relative(t) => ("relative", Some(t)),
                Tolerance::Absolute(t) => ("absolute", Some(t)),
                Tolerance::Holds => ("holds", None),
            };
            serde_json::json!({
                "case": c.case,
                "quantity": c.quantity,
                "expected": c.expected,
                "computed": c.computed,
                "tolerance_kind": kind,
                "tolerance": tol,
                "passed": c.passed(),
                "source": c.source,
            })
        })
        .collect();
    let failed = checks.iter().filter(|c| !c.passed()).count();
    serde_json::json!({
        "checks": rows,
        "passed": checks.len() - failed,
        "failed": failed,
        "checks_run": checks.len(),
        "wall_time_s": wall_time_s,
    })
}
