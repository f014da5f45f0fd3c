//! Choosing the computing path of a command: the CPU reference path or the GPU path on an
//! adapter, from `--device` and `--adapter`, with a line that says which and why.

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::cli::DeviceArg;
use crate::engine::{CpuEngine, Engine};
use crate::error::Error;
use crate::gpu::{GpuEngine, Precision};
use crate::model::CaseInput;
use crate::output::atomic::AtomicFile;
use crate::solver::SolverOptions;

/// Fewest cases for which `auto` measures a software adapter against the CPU path: below it the
/// first compilation of the shader (seconds, once per machine and build; then cached by the
/// driver) could not be repaid.
pub const CALIBRATION_MIN_CASES: u64 = 20_000;

/// How many of the campaign's own cases `auto` times on each path.
pub const CALIBRATION_CASES: usize = 2_048;

/// What `auto` may measure: the number of cases to run and some of them (none: nothing to
/// measure on, as for `case` and `bench`).
#[derive(Clone, Copy, Default)]
pub struct Workload<'a> {
    /// Cases the run will compute.
    pub cases: u64,
    /// Some of them, to time each path on (`CALIBRATION_CASES` at most is used).
    pub sample: &'a [CaseInput],
    /// The campaign's name, for the record of a calibration.
    pub name: &'a str,
}

/// The engine chosen for a run, with a line saying which and why (printed unless `-q`).
pub struct Selected {
    /// The computing path.
    pub engine: Box<dyn Engine>,
    /// What was chosen and why, e.g. that `auto` fell back to the CPU path.
    pub note: String,
}

/// Choose the computing path for `--device`, `--adapter` and `--precision` (docs/reference.md,
/// Commands): `cpu` the reference path; `gpu` the best adapter (or the one matching `adapter`)
/// in `precision`, an error if there is none (or, for f64, if it has no `SHADER_F64`); `auto` a
/// hardware GPU (or the adapter named); failing both, in f32 a software adapter where it runs
/// `workload`'s own cases faster than the CPU path, timed on both, else the CPU path, and in f64
/// the CPU path (f64 too, and the reference); the note says which and why, with the figures. An
/// adapter named with `cpu` is bad input: the run would not use what was asked for.
///
/// The drivers' own messages while the adapters are probed and started do not reach stderr:
/// they go to `details` (see [`captured_stderr`]), with a line per adapter `auto` found, for
/// `-v`; also when the choice fails.
pub fn select(
    device: DeviceArg,
    adapter: Option<&str>,
    opts: SolverOptions,
    precision: Precision,
    workload: Workload,
    details: &mut Vec<String>,
) -> Result<Selected, Error> {
    if device == DeviceArg::Cpu {
        // No adapter is probed for the CPU path.
        return select_path(device, adapter, opts, precision, workload, details);
    }
    let (selected, driver) = captured_stderr(|| select_path(device, adapter, opts, precision, workload, details));
    details.extend(driver_lines(&driver));
    selected
}

/// [`select`] without capturing the drivers' messages.
fn select_path(
    device: DeviceArg,
    adapter: Option<&str>,
    opts: SolverOptions,
    precision: Precision,
    workload: Workload,
    details: &mut Vec<String>,
) -> Result<Selected, Error> {
    let described = |e: &GpuEngine| format!("device gpu: {}, {}", e.info().adapter, precision.as_str());
    match device {
        DeviceArg::Cpu => match adapter {
            Some(a) => Err(Error::Input(format!(
                "--adapter {a:?}: --device cpu runs the CPU reference path, which uses no GPU adapter: drop \
                 --adapter, or give --device gpu to run on that adapter"
            ))),
            None => {
                Ok(Selected { engine: Box::new(CpuEngine { opts }), note: "device cpu: f64 reference path".into() })
            }
        },
        DeviceArg::Gpu => {
            let e = GpuEngine::with_precision(adapter, opts, precision)?;
            Ok(Selected { note: described(&e), engine: Box::new(e) })
        }
        // A hardware GPU if there is one; else a software adapter only where it measures faster.
        DeviceArg::Auto => {
            let found = crate::gpu::context::adapters(&crate::gpu::context::instance());
            for a in &found {
                let r = crate::gpu::context::report(a);
                let kind = if r.software { "software" } else { "hardware" };
                details.push(format!("adapter found: {} ({}, {kind}, {})", r.name, r.backend, r.driver));
            }
            if found.is_empty() && adapter.is_none() {
                return Ok(Selected {
                    engine: Box::new(CpuEngine { opts }),
                    note: "device auto: no GPU adapter found; using the CPU reference path (f64)".into(),
                });
            }
            let hardware = found.into_iter().find(|a| !crate::gpu::context::is_software(a)).map(|a| a.get_info().name);
            let wanted = adapter.map(str::to_string).or(hardware);
            match wanted.map(|name| GpuEngine::with_precision(Some(&name), opts, precision)) {
                Some(Ok(e)) => Ok(Selected { note: format!("device auto: {}", described(&e)), engine: Box::new(e) }),
                Some(Err(err)) => Ok(Selected {
                    engine: Box::new(CpuEngine { opts }),
                    note: format!("device auto: {err}; using the CPU reference path (f64)"),
                }),
                None if precision == Precision::F64 => Ok(Selected {
                    engine: Box::new(CpuEngine { opts }),
                    note: "device auto: no hardware GPU; using the CPU reference path (f64, as asked)".into(),
                }),
                None => Ok(calibrated(opts, workload)),
            }
        }
    }
}

/// The lines of what a driver wrote, without blank ones, each marked as the driver's.
pub fn driver_lines(text: &str) -> impl Iterator<Item = String> + '_ {
    text.lines().filter(|l| !l.trim().is_empty()).map(|l| format!("driver: {l}"))
}

/// Runs `f` with the process's standard error (descriptor 2, which C code writes to as well)
/// redirected to an unlinked temporary file, and returns `f`'s value and what was written
/// there. GPU drivers and Vulkan layers print to it from C whatever the outcome: Mesa's
/// device-selection layer, for one, prints "error: XDG_RUNTIME_DIR is invalid or not set in the
/// environment." on each adapter enumeration on a node without a login session, though nothing
/// is wrong for a headless run. Where the file cannot be made, nothing is captured. A panic in
/// `f` puts the captured text back on stderr, with the panic's message.
pub fn captured_stderr<T>(f: impl FnOnce() -> T) -> (T, String) {
    match Redirect::start() {
        Some(mut redirect) => {
            let value = f();
            redirect.restore();
            (value, redirect.captured())
        }
        None => (f(), String::new()),
    }
}

/// Descriptor 2 redirected to `file`, and its original kept in `saved` (-1 once restored).
struct Redirect {
    file: std::fs::File,
    #[cfg(unix)]
    saved: libc::c_int,
}

impl Redirect {
    #[cfg(unix)]
    fn start() -> Option<Redirect> {
        use std::os::fd::AsRawFd;
        let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.subsec_nanos());
        let path = std::env::temp_dir().join(format!(".touchdown-stderr-{}-{nanos}", std::process::id()));
        let file = std::fs::OpenOptions::new().read(true).write(true).create_new(true).open(&path).ok()?;
        // Unlinked at once: nothing is left behind, whatever happens to the process.
        std::fs::remove_file(&path).ok()?;
        // SAFETY: dup and dup2 on descriptor 2, which the process holds, and on `file`'s own.
        let saved = unsafe { libc::dup(2) };
        if saved < 0 {
            return None;
        }
        // SAFETY: as above.
        if unsafe { libc::dup2(file.as_raw_fd(), 2) } < 0 {
            // SAFETY: `saved` is the descriptor just made.
            unsafe { libc::close(saved) };
            return None;
        }
        Some(Redirect { file, saved })
    }

    #[cfg(not(unix))]
    fn start() -> Option<Redirect> {
        None
    }

    /// Descriptor 2 back to what it was.
    fn restore(&mut self) {
        #[cfg(unix)]
        if self.saved >= 0 {
            // SAFETY: `saved` is the original descriptor 2, duplicated in `start` and not closed.
            unsafe {
                libc::dup2(self.saved, 2);
                libc::close(self.saved);
            }
            self.saved = -1;
        }
    }

    /// What was written to the file.
    fn captured(&mut self) -> String {
        use std::io::{Read, Seek, SeekFrom};
        let mut bytes = Vec::new();
        let _ = self.file.seek(SeekFrom::Start(0)).and_then(|_| self.file.read_to_end(&mut bytes));
        String::from_utf8_lossy(&bytes).into_owned()
    }
}

impl Drop for Redirect {
    fn drop(&mut self) {
        self.restore();
        if std::thread::panicking() {
            eprint!("{}", self.captured());
        }
    }
}

/// A software adapter's figures from one calibration, kept between runs in the user's cache
/// folder (`calibration_path`), so that `auto` knows without starting the adapter (its shader
/// takes seconds to prepare on every start) whether it would pay for a run.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Figures {
    /// The adapter and its driver, as measured.
    pub adapter: String,
    /// The build of touchdown that measured them: its version and commit (`build_id`).
    pub version: String,
    /// The campaign whose cases were timed.
    pub measured_on: String,
    /// Cases per second on the adapter, after its start.
    pub gpu_cases_per_s: f64,
    /// Cases per second on the CPU path, the same cases.
    pub cpu_cases_per_s: f64,
    /// Starting the adapter and preparing its shader, s.
    pub startup_s: f64,
}

impl Figures {
    /// Whether the adapter, started now, would finish `cases` before the CPU path.
    pub fn gpu_pays(&self, cases: u64) -> bool {
        let n = cases as f64;
        self.startup_s + n / self.gpu_cases_per_s < n / self.cpu_cases_per_s
    }

    fn describe(&self) -> String {
        format!(
            "{} {:.0} cases/s after a {:.1} s start, the CPU reference path {:.0} cases/s, measured on {}",
            self.adapter, self.gpu_cases_per_s, self.startup_s, self.cpu_cases_per_s, self.measured_on
        )
    }
}

/// Where the calibrations are kept: `$XDG_CACHE_HOME/touchdown/calibration.json`, else
/// `$HOME/.cache/touchdown/calibration.json`; none without either.
pub fn calibration_path() -> Option<PathBuf> {
    let base = std::env::var_os("XDG_CACHE_HOME")
        .filter(|v| !v.is_empty())
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").filter(|v| !v.is_empty()).map(|h| PathBuf::from(h).join(".cache")))?;
    Some(base.join("touchdown").join("calibration.json"))
}

/// The kept figures of `adapter` (name and driver) for this version of touchdown.
fn kept_figures(path: &Path, adapter: &str) -> Option<Figures> {
    let bytes = std::fs::read(path).ok()?;
    let all: Vec<Figures> = serde_json::from_slice(&bytes).ok()?;
    all.into_iter().find(|f| f.adapter == adapter && f.version == build_id())
}

/// The build whose figures a run may take: another commit integrates at another speed.
fn build_id() -> String {
    format!("{} ({})", env!("CARGO_PKG_VERSION"), crate::COMMIT)
}

/// Keeps `figures` in `path`, replacing those of the same adapter; a cache that cannot be written
/// costs the next run a calibration, nothing more.
fn keep_figures(path: &Path, figures: &Figures) {
    let mut all: Vec<Figures> =
        std::fs::read(path).ok().and_then(|b| serde_json::from_slice(&b).ok()).unwrap_or_default();
    all.retain(|f| f.adapter != figures.adapter);
    all.push(figures.clone());
    let write = || -> Option<()> {
        std::fs::create_dir_all(path.parent()?).ok()?;
        let mut file = AtomicFile::create(path).ok()?;
        serde_json::to_writer_pretty(file.file(), &all).ok()?;
        file.commit().ok()
    };
    let _ = write();
}

/// `auto` without a hardware GPU: a software adapter (lavapipe), which shares the cores with the
/// run's own work, only where its measured figures say it finishes first. The figures come from
/// the cache, or else from timing some of the campaign's cases on both paths (kept where they
/// were `CALIBRATION_CASES`).
/// Campaigns under `CALIBRATION_MIN_CASES` run on the CPU path: a start could not be repaid.
fn calibrated(opts: SolverOptions, workload: Workload) -> Selected {
    let cpu = |note: String| Selected { engine: Box::new(CpuEngine { opts }), note };
    let n = workload.cases;
    if n < CALIBRATION_MIN_CASES {
        return cpu(format!(
            "device auto: no hardware GPU, and {n} cases are too few to repay a software adapter's start \
             (measured from {CALIBRATION_MIN_CASES}); using the CPU reference path (f64)"
        ));
    }
    let software = crate::gpu::context::adapters(&crate::gpu::context::instance())
        .first()
        .map(crate::gpu::context::report)
        .map(|r| format!("{} ({})", r.name, r.driver));
    let Some(adapter) = software else {
        return cpu("device auto: no GPU adapter; using the CPU reference path (f64)".into());
    };
    let path = calibration_path();
    if let Some(kept) = path.as_deref().and_then(|p| kept_figures(p, &adapter)) {
        let why = kept.describe();
        if !kept.gpu_pays(n) {
            return cpu(format!("device auto: cpu, f64 ({n} cases; kept figures: {why})"));
        }
        return match GpuEngine::new(None, opts) {
            Ok(e) => Selected {
                note: format!("device auto: gpu, f32 ({n} cases; kept figures: {why})"),
                engine: Box::new(e),
            },
            Err(e) => cpu(format!("device auto: {e}; using the CPU reference path (f64)")),
        };
    }
    if workload.sample.is_empty() {
        return cpu("device auto: no cases to measure a software adapter on; using the CPU reference path (f64)".into());
    }
    let sample = &workload.sample[..workload.sample.len().min(CALIBRATION_CASES)];
    // A start: the adapter, and the builds that the first cases need. The first start on a
    // machine also compiles the shader into the driver's cache; the second is every later one's.
    let start = || -> Result<(GpuEngine, f64), String> {
        let started = Instant::now();
        let mut gpu = GpuEngine::new(None, opts).map_err(|e| e.to_string())?;
        gpu.time_uncounted(&sample[..sample.len().min(64)]);
        Ok((gpu, started.elapsed().as_secs_f64()))
    };
    let (mut gpu, startup_s) = match start().and_then(|_| start()) {
        Ok(started) => started,
        Err(e) => return cpu(format!("device auto: {e}; using the CPU reference path (f64)")),
    };
    let gpu_s = gpu.time_uncounted(sample);
    let timer = Instant::now();
    CpuEngine { opts }.run_batch(sample);
    let cpu_s = timer.elapsed().as_secs_f64();
    let rate = |s: f64| sample.len() as f64 / s.max(f64::MIN_POSITIVE);
    let figures = Figures {
        adapter,
        version: build_id(),
        measured_on: format!("{} cases of {}", sample.len(), workload.name),
        gpu_cases_per_s: rate(gpu_s),
        cpu_cases_per_s: rate(cpu_s),
        startup_s,
    };
    // Figures of fewer cases (the first generation of `touchdown optimize`) decide for their own
    // run only: a later campaign would take them for its own.
    let kept = match &path {
        Some(p) if sample.len() == CALIBRATION_CASES => {
            keep_figures(p, &figures);
            format!("; kept in {}", p.display())
        }
        _ => String::new(),
    };
    let why = format!("{}{kept}", figures.describe());
    // The start is spent: the adapter is kept where it runs the cases faster.
    if gpu_s < cpu_s {
        Selected { note: format!("device auto: gpu, f32 ({n} cases; measured now: {why})"), engine: Box::new(gpu) }
    } else {
        cpu(format!("device auto: cpu, f64 ({n} cases; measured now: {why})"))
    }
}

#[cfg(test)]
mod tests {
    use super::Figures;

    fn figures(gpu: f64, cpu: f64, startup_s: f64) -> Figures {
        Figures {
            adapter: "a".into(),
            version: "v".into(),
            measured_on: "m".into(),
            gpu_cases_per_s: gpu,
            cpu_cases_per_s: cpu,
            startup_s,
        }
    }

    /// The adapter pays where its start is repaid by its faster cases.
    #[test]
    fn the_adapter_pays_only_where_its_start_is_repaid() {
        let f = figures(18_000.0, 16_000.0, 1.5);
        // Each case saves 1/16000 - 1/18000 s: 1.5 s is repaid after 216,000 cases.
        assert!(!f.gpu_pays(100_000));
        assert!(f.gpu_pays(1_000_000));
        assert!(!figures(10_000.0, 16_000.0, 0.0).gpu_pays(10_000_000));
    }
}
