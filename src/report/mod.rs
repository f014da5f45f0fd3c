//! `touchdown report DIR`: plots and a self-contained HTML summary of a finished campaign.
//!
//! `data` reads the campaign output (docs/reference.md, Outputs) and `compliance` its optional
//! `compliance.json`; `rerun` re-simulates the worst and the median case with their time
//! histories; `plots` draws the figures (SVG and PNG) and `html` the page; `generate` ties them
//! together and writes the report directory atomically. The report reads results and never
//! changes them.

mod airplane;
mod compliance;
mod data;
mod error;
mod generate;
mod html;
mod key;
mod plots;
mod rerun;
mod supersample;
mod units;

pub use airplane::{AirplaneReportSummary, AirplaneRerun, write_airplane_report};
pub use compliance::{Check, Compliance, Verdict};
pub use data::{CHOICE_METRIC, CaseRow, CaseScan, PLOTTED, RunData, read_run};
pub use error::ReportError;
pub use generate::{ReportSummary, default_report_dir, write_report};
pub(crate) use html::{STYLE, esc, figures};
pub use plots::{Figure, LinePlot, Plot, SIZE, render};
pub use rerun::{CPU_TOLERANCE, GPU_TOLERANCE, Rerun, load_campaign, resimulate};
