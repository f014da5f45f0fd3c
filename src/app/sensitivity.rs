//! `touchdown sensitivity`: the campaign drawn as a Saltelli sample, run (or resumed) into DIR as
//! `touchdown run` runs it, then the Sobol indices of its cases (`crate::sensitivity`).

use std::path::{Path, PathBuf};

use super::{RunCmd, Say, run_cmd};
use crate::campaign::{Campaign, CampaignError, Overrides, Sampling, Shard};
use crate::cli::SensitivityArgs;
use crate::error::Error;
use crate::output::Manifest;
use crate::run::{DEFAULT_BATCH_SIZE, verify};
use crate::sensitivity::{self, MAIN_METRICS, SENSITIVITY_FILE, Sensitivity};

/// Rows N of the base matrices without `--base-samples` (and without a Saltelli campaign file):
/// at k = 5 inputs, 7168 cases; on the quick start the total indices then come within about
/// +-0.06 (the first orders, noisier, within about +-0.3).
const DEFAULT_BASE_SAMPLES: u64 = 1024;

/// Runs `touchdown sensitivity`.
pub(super) fn sensitivity(args: &SensitivityArgs, say: Say) -> Result<(), Error> {
    let plain = Campaign::load(&args.campaign, Overrides { seed: args.seed, ..Overrides::default() })?;
    if plain.cases_file_sha256.is_some() {
        return Err(CampaignError::Bad {
            path: args.campaign.clone(),
            key: "cases_file".into(),
            problem: "a cases file fixes its cases, but touchdown sensitivity draws a Saltelli sample from the \
                      distributions of [inputs]: give [inputs] instead"
                .into(),
        }
        .into());
    }
    let k = plain.scattered().len() as u64;
    let n = match (args.base_samples, plain.sampling) {
        (Some(n), _) => n,
        (None, Sampling::Saltelli) => plain.cases / (k + 2),
        (None, _) => DEFAULT_BASE_SAMPLES,
    };
    let cases = n.checked_mul(k + 2).ok_or_else(|| {
        Error::Input(format!("--base-samples {n}: N (k + 2) = {n} x {} cases is more than can be counted", k + 2))
    })?;
    let campaign = if plain.sampling == Sampling::Saltelli && plain.cases == cases {
        plain
    } else {
        let overrides = Overrides { cases: Some(cases), seed: args.seed, sampling: Some(Sampling::Saltelli) };
        Campaign::load(&args.campaign, overrides)?
    };
    let out =
        args.out.clone().unwrap_or_else(|| PathBuf::from("output").join(format!("{}-sensitivity", campaign.name)));
    if holds_sample(&out, &campaign) {
        say.note(&format!("{}: the Saltelli sample is complete; computing its indices", out.display()));
    } else {
        let run = RunCmd {
            device: args.device,
            adapter: args.adapter.as_deref(),
            precision: args.precision,
            shard: Shard::WHOLE,
            out_dir: out.clone(),
            batch_size: DEFAULT_BATCH_SIZE,
            timings: false,
        };
        run_cmd(&campaign, run, say)?;
    }
    let inputs: Vec<String> = campaign.scattered().into_iter().map(|j| campaign.inputs[j].key.clone()).collect();
    let cases_path = out.join("cases.parquet");
    let s = sensitivity::compute(&cases_path, &inputs, n, args.bootstrap, campaign.seed)?;
    sensitivity::write(&out, &cases_path, &s)?;
    print_table(&s);
    println!("wrote {}", out.join(SENSITIVITY_FILE).display());
    Ok(())
}

/// Whether `dir` holds the finished, verified sample of `campaign` (of `touchdown run`, or of
/// `merge` after its shards ran elsewhere), so that it need not run again.
fn holds_sample(dir: &Path, campaign: &Campaign) -> bool {
    let Ok(m) = Manifest::read(dir) else { return false };
    let same = m.campaign_sha256 == campaign.campaign_sha256
        && m.gear_sha256 == campaign.gear_sha256
        && m.seed == campaign.seed
        && m.cases == campaign.cases
        && m.case_range == [0, campaign.cases]
        && m.sampling == Sampling::Saltelli.as_str();
    same && verify(dir).is_ok_and(|v| v.passed())
}

/// The indices of the main loads, each metric's inputs from the largest total index down.
fn print_table(s: &Sensitivity) {
    println!(
        "Sobol indices, {} rows x (k + 2) cases, {} % bootstrap intervals ({} resamples)",
        s.base_samples,
        100.0 * sensitivity::CONFIDENCE,
        s.bootstrap
    );
    println!("{:<22} {:<30} {:>26} {:>26}", "metric", "input", "first order S_i", "total ST_i");
    let shown = |lo: f64, v: f64, hi: f64| format!("{v:6.3} [{lo:6.3}, {hi:6.3}]");
    for metric in MAIN_METRICS {
        let mut rows: Vec<_> = s.rows.iter().filter(|r| r.metric == metric).collect();
        rows.sort_by(|a, b| b.indices.total.value.total_cmp(&a.indices.total.value));
        for r in rows {
            let (f, t) = (r.indices.first_order, r.indices.total);
            println!(
                "{:<22} {:<30} {:>26} {:>26}",
                r.metric,
                r.input,
                shown(f.lo, f.value, f.hi),
                shown(t.lo, t.value, t.hi)
            );
        }
    }
    if !s.skipped.is_empty() {
        println!("no variance, no indices: {}", s.skipped.join(", "));
    }
}
