//! `touchdown report DIR`: read the campaign output, re-simulate the chosen cases, draw every
//! plot and write the report directory.
//!
//! Everything is read, checked and drawn in memory first, so a bad DIR stops the command before
//! anything is written. Each file is then written under a temporary name and all are renamed
//! at the end, `report.html` last: a report directory never holds half a file.

use std::io::Write;
use std::path::{Path, PathBuf};

use super::data::{ExceedanceCurve, PLOTTED, RunData, read_run};
use super::error::ReportError;
use super::html::{Chosen, page};
use super::key::rare;
use super::plots::{ComparisonPlot, ExceedancePlot, Figure, HistogramPlot, LoadStrokePlot, TimeHistoryPlot, render};
use super::rerun::{Rerun, rerun_chosen};
use super::units::display;
use crate::output::OutputError;
use crate::output::atomic::AtomicFile;
use crate::statistics::QUANTILES;

/// What `write_report` did.
#[derive(Debug)]
pub struct ReportSummary {
    /// The files written, in the report directory.
    pub files: Vec<PathBuf>,
    /// The re-simulated cases.
    pub reruns: Vec<Rerun>,
    /// Why the chosen cases were not re-simulated, if they were not.
    pub skipped: Option<String>,
}

impl ReportSummary {
    /// The re-runs that did not reproduce their stored peak.
    pub fn mismatches(&self) -> impl Iterator<Item = &Rerun> {
        self.reruns.iter().filter(|r| !r.reproduced())
    }
}

/// The report directory of `dir` when `--out` is not given: `DIR/report/`.
pub fn default_report_dir(dir: &Path) -> PathBuf {
    dir.join("report")
}

/// Writes the report on the campaign output `dir` into `out`: `report.html` and every plot as
/// PNG and SVG.
pub fn write_report(dir: &Path, out: &Path) -> Result<ReportSummary, ReportError> {
    let data = read_run(dir)?;
    let (reruns, skipped) = match rerun_chosen(&data.manifest, &data.cases) {
        Ok(r) => (r, None),
        Err(why) => (Vec::new(), Some(why)),
    };
    // A sweep's cases are no sample: its case matrix replaces the Monte Carlo plots.
    let (exceedance, histograms) =
        if data.sweep { (Vec::new(), Vec::new()) } else { (exceedance_figures(&data)?, histogram_figures(&data)?) };
    let cases = if reruns.is_empty() {
        Vec::new()
    } else {
        vec![
            render(
                "load_stroke",
                "Axial strut force against stroke of the worst and the median case".into(),
                &LoadStrokePlot { runs: &reruns },
            )?,
            render(
                "time_history",
                "Ground force, strut force and stroke against time from tire contact".into(),
                &TimeHistoryPlot { runs: &reruns },
            )?,
        ]
    };
    let chosen = match &skipped {
        Some(why) => Chosen::Skipped(why),
        None if reruns.is_empty() => Chosen::Skipped("no case has a peak ground force"),
        None => Chosen::Rerun(&reruns),
    };
    let html = page(&data, &exceedance, &histograms, &cases, chosen);
    let files = write_files(out, exceedance.iter().chain(&histograms).chain(&cases), &html)?;
    Ok(ReportSummary { files, reruns, skipped })
}

/// Writes every figure of `figs` (SVG and PNG) and then `report.html` into `out`, each under a
/// temporary name renamed once all are written; the files, in that order.
pub(super) fn write_files<'a>(
    out: &Path,
    figs: impl Iterator<Item = &'a Figure>,
    html: &str,
) -> Result<Vec<PathBuf>, ReportError> {
    std::fs::create_dir_all(out).map_err(|source| OutputError::Io { path: out.to_path_buf(), source })?;
    let mut pending: Vec<(AtomicFile, PathBuf)> = Vec::new();
    for f in figs {
        pending.push(write(&out.join(format!("{}.svg", f.name)), f.svg.as_bytes())?);
        pending.push(write(&out.join(format!("{}.png", f.name)), &f.png)?);
    }
    pending.push(write(&out.join("report.html"), html.as_bytes())?);
    let mut files = Vec::new();
    for (file, path) in pending {
        file.commit()?;
        files.push(path);
    }
    Ok(files)
}

/// `bytes` written to a temporary file that becomes `path` on commit.
fn write(path: &Path, bytes: &[u8]) -> Result<(AtomicFile, PathBuf), ReportError> {
    let mut file = AtomicFile::create(path)?;
    file.file().write_all(bytes).map_err(|source| OutputError::Io { path: path.to_path_buf(), source })?;
    Ok((file, path.to_path_buf()))
}

fn exceedance_figures(data: &RunData) -> Result<Vec<Figure>, ReportError> {
    let mut figs = Vec::new();
    for metric in PLOTTED {
        let Some(curve) = data.exceedance.iter().find(|c| c.metric == metric) else {
            continue;
        };
        let plot = ExceedancePlot { curve, one_in_1000: rare(data, metric, 1e-3).map(|r| r.value) };
        let caption = format!(
            "Exceedances per 1000 landings of {}, with the 95 % interval of exceedance.parquet and the 1-in-1000 value",
            display(metric).0
        );
        figs.push(render(&format!("exceedance_{metric}"), caption, &plot)?);
    }
    if let Some(cmp) = &data.comparison {
        for (metric, per_value) in &cmp.curves {
            let curves: Vec<(String, &ExceedanceCurve)> = cmp
                .values
                .iter()
                .zip(per_value)
                .filter_map(|(v, c)| c.as_ref().map(|c| (format!("{} = {v}", cmp.input), c)))
                .collect();
            let caption = format!(
                "Exceedances per 1000 landings of {} for each value of {} (the campaign's [report] compare_by), each \
                 from its own cases",
                display(metric).0,
                cmp.input
            );
            let plot = ComparisonPlot { input: &cmp.input, curves };
            figs.push(render(&format!("compare_{metric}"), caption, &plot)?);
        }
    }
    Ok(figs)
}

fn histogram_figures(data: &RunData) -> Result<Vec<Figure>, ReportError> {
    let mut figs = Vec::new();
    for h in &data.cases.histograms {
        let q = |name: &str| {
            let k = QUANTILES.iter().position(|q| q.0 == name).expect("a quantile column");
            data.stats(&h.metric).and_then(|s| s.quantiles[k])
        };
        let plot = HistogramPlot {
            histogram: h,
            marks: [("p50", q("p50")), ("p99", q("p99"))],
            weighted: data.cases.weighted,
        };
        let caption = format!("Histogram of {} in {} bins", display(&h.metric).0, h.bins.len());
        figs.push(render(&format!("histogram_{}", h.metric), caption, &plot)?);
    }
    Ok(figs)
}
