//! `report.html`: one self-contained page (inline CSS, SVGs inlined, no script, no link) with
//! the campaign's provenance, inputs, statistics, regulatory checks and plots.
//!
//! Built as a string; every piece of text from the files is escaped with `esc`.

use std::fmt::Write;

use super::compliance::Compliance;
use super::data::{CHOICE_METRIC, RunData};
use super::plots::Figure;
use super::rerun::Rerun;
use super::units::{sig, sig_fixed};
use crate::output::cases::metric_unit;
use crate::statistics::QUANTILES;

/// `s` with the characters that HTML gives a meaning escaped.
pub fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

const STYLE: &str = "body{font-family:'DejaVu Sans',Arial,sans-serif;margin:2em auto;max-width:1500px;padding:0 1em;color:#222}\
h1{margin-bottom:0.2em}h2{border-bottom:1px solid #ccc;padding-bottom:0.2em;margin-top:2em}\
table{border-collapse:collapse;margin:0.5em 0;font-size:0.9em}th,td{border:1px solid #ccc;padding:0.25em 0.6em;text-align:left}\
td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}\
.scroll{overflow-x:auto}.scroll table{font-size:0.8em}th{background:#f2f2f2}\
.pass{background:#d8f0d8}.fail{background:#f6d0d0;font-weight:bold}.report{background:#eee}\
.grid{display:grid;grid-template-columns:repeat(auto-fit,minmax(560px,1fr));gap:1em}\
figure{margin:0}figure svg{width:100%;height:auto;border:1px solid #ddd}figcaption{font-size:0.9em;color:#444}\
code{font-size:0.95em}.note{color:#555}";

/// What the page shows about the re-simulated cases.
pub enum Chosen<'a> {
    /// The cases were re-run; their plots are among the figures.
    Rerun(&'a [Rerun]),
    /// They could not be, for this reason.
    Skipped(&'a str),
}

/// The whole page.
pub fn page(data: &RunData, exceedance: &[Figure], histograms: &[Figure], cases: &[Figure], chosen: Chosen) -> String {
    let m = &data.manifest;
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}: touchdown report</title>\n<style>{STYLE}</style>\n</head>\n<body>\n",
        esc(&m.campaign)
    );
    let _ = writeln!(h, "<h1>{}</h1>", esc(&m.campaign));
    if let Some(d) =
        campaign_table(data).and_then(|t| t.get("description").and_then(|d| d.as_str().map(str::to_string)))
    {
        let _ = writeln!(h, "<p>{}</p>", esc(&d));
    }
    let n = m.case_range[1] - m.case_range[0];
    let _ = writeln!(h, "<p class=\"note\">{n} landings, touchdown {}.</p>", esc(&m.touchdown_version));
    provenance(&mut h, data);
    inputs(&mut h, data);
    statistics(&mut h, data);
    regulatory(&mut h, data.compliance.as_ref());
    h.push_str("<h2>Exceedance curves</h2>\n");
    h.push_str(
        "<p class=\"note\">Landings per 1000 in which the metric is strictly above the level, with a 95 % confidence \
         band. A log axis cannot show zero: each curve stops at the first level that no case exceeds, and the band's \
         upper edge continues as the bound on the rate the sample cannot rule out.</p>\n",
    );
    figures(&mut h, exceedance);
    h.push_str("<h2>Distributions of the peaks</h2>\n");
    if data.cases.weighted {
        h.push_str("<p class=\"note\">Weighted by the <code>weight</code> column of cases.parquet.</p>\n");
    }
    figures(&mut h, histograms);
    chosen_cases(&mut h, data, chosen);
    figures(&mut h, cases);
    h.push_str("</body>\n</html>\n");
    h
}

/// The campaign file the run used, as a TOML table, if `cases.parquet` recorded it.
fn campaign_table(data: &RunData) -> Option<toml::Table> {
    data.campaign_toml.as_deref()?.parse().ok()
}

fn row(h: &mut String, key: &str, value: &str) {
    let _ = writeln!(h, "<tr><th>{}</th><td>{}</td></tr>", esc(key), esc(value));
}

fn provenance(h: &mut String, data: &RunData) {
    let m = &data.manifest;
    h.push_str("<h2>Provenance</h2>\n<table>\n");
    row(h, "campaign", &m.campaign);
    row(h, "campaign file", &m.campaign_file);
    row(h, "campaign SHA-256", &m.campaign_sha256);
    row(h, "gear file", &m.gear);
    row(h, "gear SHA-256", &m.gear_sha256);
    if let Some(s) = &m.cases_file_sha256 {
        row(h, "cases file SHA-256", s);
    }
    row(h, "touchdown version", &m.touchdown_version);
    row(h, "touchdown commit", &m.touchdown_commit);
    row(h, "seed", &m.seed.to_string());
    row(h, "cases (campaign)", &m.cases.to_string());
    row(h, "shard", &m.shard);
    row(h, "case ids", &format!("{} to {}", m.case_range[0], m.case_range[1].saturating_sub(1)));
    row(h, "sampling", &m.sampling);
    row(h, "device", &m.device);
    row(h, "adapter", &m.adapter);
    row(h, "precision", &m.precision);
    row(h, "device choice", &m.device_note);
    row(h, "wall time", &format!("{} s", sig(m.wall_time_s, 4)));
    row(h, "cases per second", &format!("{:.0}", m.cases_per_second));
    let counts: Vec<String> = m.status_counts.iter().map(|(s, c)| format!("{s} {c}")).collect();
    row(h, "status counts", &counts.join(", "));
    row(h, "cases recomputed on CPU", &m.cases_recomputed_on_cpu.to_string());
    if !m.merged_from.is_empty() {
        row(h, "merged from", &m.merged_from.join(", "));
    }
    h.push_str("</table>\n");
}

/// A TOML value on one line (inline tables and arrays included); a distribution's `dist` first.
fn inline(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => format!("\"{s}\""),
        toml::Value::Array(a) => format!("[{}]", a.iter().map(inline).collect::<Vec<_>>().join(", ")),
        toml::Value::Table(t) => {
            let mut entries: Vec<(&String, &toml::Value)> = t.iter().collect();
            entries.sort_by_key(|(k, _)| *k != "dist");
            let entries: Vec<String> = entries.iter().map(|(k, v)| format!("{k} = {}", inline(v))).collect();
            format!("{{ {} }}", entries.join(", "))
        }
        toml::Value::Integer(i) => i.to_string(),
        // Debug keeps the decimal point of a whole number (2.0), as it was written.
        toml::Value::Float(f) => format!("{f:?}"),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::Datetime(d) => d.to_string(),
    }
}

fn inputs(h: &mut String, data: &RunData) {
    let m = &data.manifest;
    let table = campaign_table(data);
    let dists = table.as_ref().and_then(|t| t.get("inputs")).and_then(|i| i.as_table());
    let cases_file = table.as_ref().and_then(|t| t.get("cases_file")).and_then(|c| c.as_str().map(str::to_string));
    h.push_str("<h2>Inputs</h2>\n");
    if let Some(f) = &cases_file {
        let _ = writeln!(h, "<p>Each case is one row of the cases file <code>{}</code>.</p>", esc(f));
    }
    h.push_str(
        "<table>\n<tr><th>input</th><th>distribution (campaign file)</th><th>smallest</th><th>largest</th></tr>\n",
    );
    for (k, key) in m.inputs.iter().enumerate() {
        let dist = match (dists.and_then(|d| d.get(key)), &cases_file) {
            (Some(v), _) => inline(v),
            (None, Some(_)) => "column of the cases file".to_string(),
            (None, None) => "not recorded".to_string(),
        };
        let (lo, hi) = data.cases.input_ranges.get(k).copied().unwrap_or((f64::NAN, f64::NAN));
        let _ = writeln!(
            h,
            "<tr><td><code>{}</code></td><td><code>{}</code></td><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>",
            esc(key),
            esc(&dist),
            esc(&sig(lo, 6)),
            esc(&sig(hi, 6))
        );
    }
    h.push_str("</table>\n");
}

/// A value to 6 significant figures, trailing zeros dropped; a dash for none.
fn num(v: Option<f64>) -> String {
    v.map_or("&ndash;".to_string(), |v| esc(&sig(v, 6)))
}

/// A value to exactly 6 significant figures (statistics columns); a dash for none.
fn num_fixed(v: Option<f64>) -> String {
    v.map_or("&ndash;".to_string(), |v| esc(&sig_fixed(v, 6)))
}

fn statistics(h: &mut String, data: &RunData) {
    h.push_str("<h2>Statistics</h2>\n<p class=\"note\">From statistics.parquet, in SI units; quantiles interpolate linearly (numpy's default).</p>\n");
    // Fifteen columns: the table scrolls sideways on a narrow window rather than run off it.
    h.push_str("<div class=\"scroll\">\n<table>\n<tr><th>metric</th><th>unit</th><th>count</th><th>mean</th><th>std</th><th>min</th>");
    for (q, _) in QUANTILES {
        let _ = write!(h, "<th>{q}</th>");
    }
    h.push_str("<th>max</th></tr>\n");
    for s in &data.statistics {
        let _ = write!(
            h,
            "<tr><td><code>{}</code></td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>",
            esc(&s.metric),
            esc(metric_unit(&s.metric)),
            s.count,
            num_fixed(s.mean),
            num_fixed(s.std),
            num_fixed(s.min)
        );
        for q in s.quantiles {
            let _ = write!(h, "<td class=\"num\">{}</td>", num_fixed(q));
        }
        let _ = writeln!(h, "<td class=\"num\">{}</td></tr>", num_fixed(s.max));
    }
    h.push_str("</table>\n</div>\n");
}

fn regulatory(h: &mut String, compliance: Option<&Compliance>) {
    h.push_str("<h2>Regulatory checks</h2>\n");
    let Some(c) = compliance else {
        h.push_str(
            "<p>No regulatory check was configured for this campaign (the directory has no compliance.json).</p>\n",
        );
        return;
    };
    let _ = writeln!(h, "<p>{} {} ({} check)</p>", esc(&c.regulation), esc(&c.tag), esc(&c.kind.replace('_', " ")));
    h.push_str(
        "<table>\n<tr><th>quantity</th><th>unit</th><th>worst</th><th>case</th><th>allowed</th><th>margin</th><th>result</th></tr>\n",
    );
    for k in &c.checks {
        // The verdict names its CSS class.
        let class = k.result.as_str();
        let _ = writeln!(
            h,
            "<tr><td><code>{}</code></td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"{class}\">{}</td></tr>",
            esc(&k.quantity),
            esc(&k.unit),
            num(k.worst),
            k.case_id.map_or("&ndash;".to_string(), |c| c.to_string()),
            num(k.allowed),
            num(k.margin),
            k.result.as_str()
        );
    }
    h.push_str("</table>\n");
    for note in &c.notes {
        let _ = writeln!(h, "<p class=\"note\">{}</p>", esc(note));
    }
}

fn chosen_cases(h: &mut String, data: &RunData, chosen: Chosen) {
    h.push_str("<h2>Chosen cases</h2>\n");
    let runs = match chosen {
        Chosen::Skipped(why) => {
            let _ = writeln!(h, "<p>The worst and the median case were not re-simulated: {}.</p>", esc(why));
            return;
        }
        Chosen::Rerun(runs) => runs,
    };
    let _ = writeln!(
        h,
        "<p>The case with the largest <code>{CHOICE_METRIC}</code> and the one closest to its median, re-simulated on \
         the CPU path with their time histories from the campaign file; the re-run must reproduce the stored peak \
         within the tolerance of the device that ran the campaign.</p>"
    );
    h.push_str("<table>\n<tr><th>case</th><th>case_id</th><th>status</th>");
    for key in &data.manifest.inputs {
        let _ = write!(h, "<th><code>{}</code></th>", esc(key));
    }
    h.push_str("<th>stored peak ground force, N</th><th>re-run, N</th><th>relative difference</th><th>tolerance</th><th>reproduced</th></tr>\n");
    for r in runs {
        let _ =
            write!(h, "<tr><td>{}</td><td class=\"num\">{}</td><td>{}</td>", r.role, r.row.case_id, esc(&r.row.status));
        for v in &r.row.inputs {
            let _ = write!(h, "<td class=\"num\">{}</td>", num(Some(*v)));
        }
        let (class, word) = if r.reproduced() { ("pass", "yes") } else { ("fail", "no") };
        let _ = writeln!(
            h,
            "<td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{:.2e}</td><td class=\"num\">{:.0e}</td><td class=\"{class}\">{word}</td></tr>",
            num(Some(r.stored_peak_n)),
            num(Some(r.outcome.peaks.peak_ground_force_n)),
            r.relative_difference,
            r.tolerance
        );
    }
    h.push_str("</table>\n");
}

fn figures(h: &mut String, figs: &[Figure]) {
    h.push_str("<div class=\"grid\">\n");
    for f in figs {
        // The SVG is plotters' output: its text is already escaped.
        let _ = writeln!(
            h,
            "<figure id=\"{}\">\n{}\n<figcaption>{} ({}.png, {}.svg)</figcaption>\n</figure>",
            esc(&f.name),
            f.svg,
            esc(&f.caption),
            esc(&f.name),
            esc(&f.name)
        );
    }
    h.push_str("</div>\n");
}
