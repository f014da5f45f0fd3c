//! `touchdown merge DIR... --out DIR`: shard outputs joined into the result of one unsharded run.
//!
//! The shards must come from one campaign (same campaign and gear digests, seed, case count and
//! shard count N), each shard 1..N exactly once. Their `cases.parquet` rows are concatenated in
//! shard order, which is case order (shards are contiguous blocks), and the statistics, the
//! rainflow matrices (and the compliance checks, with the criteria of the shards'
//! `compliance.json`) are computed from the merged file exactly as a run computes them, so the
//! result equals the unsharded run's row for row.

use std::fs::File;
use std::path::{Path, PathBuf};

use arrow_array::RecordBatch;
use arrow_array::cast::AsArray;
use arrow_array::types::UInt64Type;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

use super::error::CampaignError;
use super::runner::{clear_results, commit_all, derived_results};
use super::shard::Shard;
use crate::error::Error;
use crate::output::cases::{CasesWriter, encode, keys};
use crate::output::compliance::{self, Compliance, Criteria};
use crate::output::{Manifest, OutputError};

/// A shard directory with its manifest.
struct Part {
    dir: PathBuf,
    manifest: Manifest,
    shard: Shard,
}

/// Checks that `dirs` are the complete shards of one campaign, in shard order.
fn check_parts(dirs: &[PathBuf]) -> Result<Vec<Part>, CampaignError> {
    let merge_err = |dir: &Path, problem: String| CampaignError::Merge { dir: dir.to_path_buf(), problem };
    let Some(first_dir) = dirs.first() else {
        return Err(merge_err(Path::new("."), "give the output directories of the shards to merge".into()));
    };
    let mut parts = Vec::new();
    for dir in dirs {
        let manifest = Manifest::read(dir).map_err(|e| {
            merge_err(dir, format!("{e}; give the output directory of a finished `touchdown run --shard`"))
        })?;
        let shard = Shard::parse(&manifest.shard).map_err(|e| merge_err(dir, format!("manifest.json: {e}")))?;
        parts.push(Part { dir: dir.clone(), manifest, shard });
    }
    parts.sort_by_key(|p| p.shard.index);
    let m0 = &parts[0].manifest;
    let n = parts[0].shard.count;
    for p in &parts[1..] {
        let m = &p.manifest;
        let differs = [
            ("campaign file (campaign_sha256)", m.campaign_sha256 != m0.campaign_sha256),
            ("gear file (gear_sha256)", m.gear_sha256 != m0.gear_sha256),
            ("cases file (cases_file_sha256)", m.cases_file_sha256 != m0.cases_file_sha256),
            ("seed", m.seed != m0.seed),
            ("case count", m.cases != m0.cases),
            ("shard count", p.shard.count != n),
        ];
        if let Some((what, _)) = differs.iter().find(|d| d.1) {
            return Err(merge_err(
                &p.dir,
                format!(
                    "its {what} differs from that of {}: merge only the shards of one run of one campaign",
                    parts[0].dir.display()
                ),
            ));
        }
    }
    for w in parts.windows(2) {
        if w[0].shard.index == w[1].shard.index {
            return Err(merge_err(
                &w[1].dir,
                format!("shard {} is also in {}: give each shard once", w[1].shard, w[0].dir.display()),
            ));
        }
    }
    let missing: Vec<String> =
        (1..=n).filter(|k| !parts.iter().any(|p| p.shard.index == *k)).map(|k| format!("{k}/{n}")).collect();
    if !missing.is_empty() {
        return Err(merge_err(
            first_dir,
            format!(
                "shards {} are missing: run `touchdown run {} --shard K/{n}` for them and merge all {n}",
                missing.join(", "),
                m0.campaign_file
            ),
        ));
    }
    for p in &parts {
        let want = p.shard.range(m0.cases);
        if p.manifest.case_range != [want.start, want.end] {
            return Err(merge_err(
                &p.dir,
                format!("holds cases {:?}, not the {:?} of shard {}", p.manifest.case_range, want, p.shard),
            ));
        }
    }
    Ok(parts)
}

/// The criteria of the shards' `compliance.json`, if they have one: all or none of them must.
fn compliance_criteria(parts: &[Part]) -> Result<Option<Criteria>, CampaignError> {
    let mut first: Option<Option<Criteria>> = None;
    for p in parts {
        let c = Compliance::read(&p.dir)
            .map_err(|problem| CampaignError::Merge { dir: p.dir.clone(), problem })?
            .map(|c| c.criteria);
        match &first {
            None => first = Some(c),
            Some(f) if *f != c => {
                let problem = format!(
                    "its compliance.json {} that of {}: re-run this shard",
                    if c.is_some() { "has other criteria than" } else { "is missing, unlike" },
                    parts[0].dir.display()
                );
                return Err(CampaignError::Merge { dir: p.dir.clone(), problem });
            }
            Some(_) => {}
        }
    }
    Ok(first.flatten())
}

/// Merges the shard outputs in `dirs` into `out`; returns the merged manifest.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<Manifest, Error> {
    let parts = check_parts(dirs)?;
    let criteria = compliance_criteria(&parts)?;
    let same = |a: &Path, b: &Path| a.canonicalize().ok().is_some_and(|a| b.canonicalize().ok() == Some(a));
    if let Some(p) = parts.iter().find(|p| same(&p.dir, out)) {
        let problem = "is also the --out directory: merge into a new directory".to_string();
        return Err(CampaignError::Merge { dir: p.dir.clone(), problem }.into());
    }
    clear_results(out)?;
    let cases_path = out.join("cases.parquet");
    let mut writer: Option<CasesWriter> = None;
    for part in &parts {
        let path = part.dir.join("cases.parquet");
        let io = |source| OutputError::Io { path: path.clone(), source };
        let builder =
            ParquetRecordBatchReaderBuilder::try_new(File::open(&path).map_err(io)?).map_err(|e| encode(&path, &e))?;
        let w = match &mut writer {
            Some(w) => w,
            None => {
                // The first shard's file metadata, as the unsharded run writes it.
                let kv = builder.metadata().file_metadata().key_value_metadata().cloned().unwrap_or_default();
                let metadata: Vec<(&str, String)> = kv
                    .iter()
                    .filter(|k| k.key != "ARROW:schema")
                    .map(|k| {
                        let v = if k.key == keys::SHARD {
                            Shard::WHOLE.to_string()
                        } else {
                            k.value.clone().unwrap_or_default()
                        };
                        (k.key.as_str(), v)
                    })
                    .collect();
                let schema = builder.schema().clone();
                writer.insert(CasesWriter::create(&cases_path, schema, &metadata)?)
            }
        };
        if builder.schema().fields() != w.schema().fields() {
            let problem =
                "its cases.parquet has other columns than the first shard's: merge only shards of one campaign";
            return Err(CampaignError::Merge { dir: part.dir.clone(), problem: problem.into() }.into());
        }
        let mut next = part.manifest.case_range[0];
        for batch in builder.build().map_err(|e| encode(&path, &e))? {
            let batch = batch.map_err(|e| encode(&path, &e))?;
            let ids = batch.column(0).as_primitive::<UInt64Type>();
            if ids.values().iter().enumerate().any(|(i, id)| *id != next + i as u64) {
                let problem = format!("cases.parquet is not the case ids {next}.. in order: re-run this shard");
                return Err(CampaignError::Merge { dir: part.dir.clone(), problem }.into());
            }
            next += batch.num_rows() as u64;
            let batch =
                RecordBatch::try_new(w.schema().clone(), batch.columns().to_vec()).map_err(|e| encode(&path, &e))?;
            w.write_batch(&batch)?;
        }
        if next != part.manifest.case_range[1] {
            let problem = format!(
                "cases.parquet ends at case {next}, its manifest at {}: re-run this shard",
                part.manifest.case_range[1]
            );
            return Err(CampaignError::Merge { dir: part.dir.clone(), problem }.into());
        }
    }
    let w = writer.ok_or_else(|| OutputError::Encode { path: cases_path.clone(), message: "no shards".into() })?;
    let schema = w.schema().clone();
    let cases_file = w.finish()?;
    let derived = derived_results(cases_file.tmp_path(), &schema, out)?;
    let compliance_file = match criteria {
        Some(c) => Some(compliance::compute(cases_file.tmp_path(), &c, &Shard::WHOLE.to_string())?.write(out)?),
        None => None,
    };

    let m0 = &parts[0].manifest;
    let mut manifest = m0.clone();
    manifest.shard = Shard::WHOLE.to_string();
    manifest.case_range = [0, m0.cases];
    manifest.wall_time_s = parts.iter().map(|p| p.manifest.wall_time_s).sum();
    manifest.cases_per_second = m0.cases as f64 / manifest.wall_time_s;
    manifest.cases_recomputed_on_cpu = parts.iter().map(|p| p.manifest.cases_recomputed_on_cpu).sum();
    manifest.device_failure = parts.iter().find_map(|p| p.manifest.device_failure.clone());
    manifest.resumed_from_case = None;
    let joined = |get: fn(&Manifest) -> &String| {
        let mut seen: Vec<&str> = Vec::new();
        for p in &parts {
            if !seen.contains(&get(&p.manifest).as_str()) {
                seen.push(get(&p.manifest));
            }
        }
        seen.join(" + ")
    };
    manifest.device = joined(|m| &m.device);
    manifest.adapter = joined(|m| &m.adapter);
    manifest.precision = joined(|m| &m.precision);
    manifest.device_note = joined(|m| &m.device_note);
    for (status, count) in manifest.status_counts.iter_mut() {
        *count = parts.iter().map(|p| p.manifest.status_counts.get(status).copied().unwrap_or(0)).sum();
    }
    manifest.merged_from = parts.iter().map(|p| p.dir.display().to_string()).collect();
    let manifest_file = manifest.write(out)?;
    commit_all(std::iter::once(cases_file).chain(derived), compliance_file, manifest_file)?;
    Ok(manifest)
}
