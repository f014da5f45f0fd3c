//! `report.html`: one self-contained page (inline CSS, SVGs inlined, no script, no link) with
//! the campaign's provenance, inputs, statistics, regulatory checks and plots.
//!
//! Built as a string; every piece of text from the files is escaped with `esc`.

use std::fmt::Write;

use super::compliance::Compliance;
use super::data::{CHOICE_METRIC, MATRIX_ROWS, PLOTTED, RunData};
use super::key::{MAX_INTERVAL_RATIO, RARE, governing, rare};
use super::plots::Figure;
use super::rerun::Rerun;
use super::units::{display, si_unit, sig, sig_fixed};
use crate::output::fatigue::Fatigue;
use crate::output::manifest::Manifest;
use crate::statistics::{MetricStats, QUANTILES};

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

/// The page's style. Wide tables (statistics, case matrix) are `.wide`: small type, headers
/// that wrap, metric names that break anywhere and no fixed widths, so that their every column
/// stays in a 1024 px window and on a landscape A4 or Letter page. Printed, the page is
/// landscape, the key results come first, and no row or figure is split across pages.
pub(crate) const STYLE: &str = "body{font-family:'DejaVu Sans',Arial,sans-serif;margin:2em auto;max-width:1500px;padding:0 1em;color:#222}\
h1{margin-bottom:0.2em}h2{border-bottom:1px solid #ccc;padding-bottom:0.2em;margin-top:2em}\
table{border-collapse:collapse;margin:0.5em 0;font-size:0.9em}th,td{border:1px solid #ccc;padding:0.25em 0.6em;text-align:left}\
td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}th{background:#f2f2f2}\
table.wide{font-size:0.66em}.wide th,.wide td{padding:0.15em 0.25em}.wide th{vertical-align:bottom}.wide code{overflow-wrap:anywhere}\
.pass{background:#d8f0d8}.fail{background:#f6d0d0;font-weight:bold}.report{background:#eee}\
tr.governing td{background:#fff1c2;font-weight:bold}\
.key{border:2px solid #336;background:#f7f8fc;padding:0.2em 1em 0.6em;margin:1em 0}.key h2{margin-top:0.5em}\
.grid{display:grid;grid-template-columns:repeat(auto-fit,minmax(560px,1fr));gap:1em}\
figure{margin:0}figure svg{width:100%;height:auto;border:1px solid #ddd}figcaption{font-size:0.9em;color:#444}\
code{font-size:0.95em}.note{color:#555}\
@page{size:landscape;margin:10mm}\
@media print{body{margin:0;max-width:none;padding:0;font-size:9pt}h2{break-after:avoid;margin-top:1.2em}\
table.wide{font-size:7.5pt}tr,figure,.key{break-inside:avoid}.grid{display:block}figure{margin-bottom:1em}figure svg{width:auto;max-width:100%;max-height:160mm}}";

/// What the page shows about the re-simulated cases.
pub enum Chosen<'a> {
    /// The cases were re-run; their plots are among the figures.
    Rerun(&'a [Rerun]),
    /// They could not be, for this reason.
    Skipped(&'a str),
}

/// The whole page: the key results first; then the provenance and the inputs; for a sample
/// the statistics, the checks and the exceedance and distribution plots, for a sweep the case
/// matrix and the checks; last the chosen cases.
pub fn page(data: &RunData, exceedance: &[Figure], histograms: &[Figure], cases: &[Figure], chosen: Chosen) -> String {
    let m = &data.manifest;
    let mut h = String::new();
    let table = campaign_table(data);
    page_head(&mut h, &m.campaign, table.as_ref());
    let n = m.case_range[1] - m.case_range[0];
    let _ = writeln!(h, "<p class=\"note\">{n} landings, touchdown {}.</p>", esc(&m.touchdown_version));
    key_results(&mut h, data);
    provenance(&mut h, &data.manifest);
    inputs(&mut h, &data.manifest, campaign_table(data).as_ref(), &data.cases.input_ranges);
    if data.sweep {
        case_matrix(&mut h, data);
        regulatory(&mut h, data.compliance.as_ref());
        wing_fatigue(&mut h, data);
    } else {
        statistics(&mut h, &data.statistics);
        sensitivity(&mut h, data);
        regulatory(&mut h, data.compliance.as_ref());
        wing_fatigue(&mut h, data);
        h.push_str("<h2>Exceedance curves</h2>\n");
        h.push_str(
            "<p class=\"note\">Landings per 1000 in which the metric is strictly above the level, with a 95 % confidence \
             band, down to the smallest probability the run can show (about 1 / N for N plain Monte Carlo cases). A log \
             axis cannot show zero: each curve stops at the first level that no case exceeds, and the band's upper edge \
             continues as the bound on the rate the sample cannot rule out. A red dot marks the 1-in-1000 value where \
             the run can estimate it.</p>\n",
        );
        figures(&mut h, exceedance);
        h.push_str("<h2>Distributions of the peaks</h2>\n");
        if data.cases.weighted {
            h.push_str("<p class=\"note\">Weighted by the <code>weight</code> column of cases.parquet.</p>\n");
        }
        figures(&mut h, histograms);
    }
    chosen_cases(&mut h, data, chosen);
    figures(&mut h, cases);
    h.push_str("</body>\n</html>\n");
    h
}

/// The page's head and title, the campaign's name and the description of its file `table`.
pub(super) fn page_head(h: &mut String, campaign: &str, table: Option<&toml::Table>) {
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}: touchdown report</title>\n<style>{STYLE}</style>\n</head>\n<body>\n",
        esc(campaign)
    );
    let _ = writeln!(h, "<h1>{}</h1>", esc(campaign));
    if let Some(d) = table.and_then(|t| t.get("description")).and_then(|d| d.as_str()) {
        let _ = writeln!(h, "<p>{}</p>", esc(d));
    }
}

/// A value in a metric's display unit, to 4 significant figures.
fn shown(metric: &str, v: f64) -> String {
    sig(v * display(metric).2, 4)
}

/// The box at the top: for a sample each plotted metric's 1-in-1000 and 1-in-a-million values
/// with their intervals (or why not), for a sweep its governing case; and the verdicts.
fn key_results(h: &mut String, data: &RunData) {
    h.push_str("<section class=\"key\" id=\"key-results\">\n<h2>Key results</h2>\n");
    if data.sweep {
        match governing(data) {
            Some(g) => {
                let (name, unit, _) = display(&g.metric);
                let mut value = g.row.metric(&g.metric).map_or("&ndash;".to_string(), |v| esc(&shown(&g.metric, v)));
                // A ratio has no unit to print.
                if unit != "1" {
                    value = format!("{value} {}", esc(unit));
                }
                let inputs: Vec<String> = data
                    .manifest
                    .inputs
                    .iter()
                    .zip(&g.row.inputs)
                    .map(|(k, v)| format!("<code>{}</code> = {}", esc(k), esc(&sig(*v, 6))))
                    .collect();
                let _ = writeln!(
                    h,
                    "<p>Governing case <b>{}</b> of {} (highlighted in the case matrix): {} <b>{value}</b> \
                     (<code>{}</code>), at {}.</p>",
                    g.row.case_id,
                    data.manifest.case_range[1] - data.manifest.case_range[0],
                    esc(&name),
                    esc(&g.metric),
                    inputs.join(", ")
                );
            }
            None => h.push_str("<p>No case has a value of the governing metric.</p>\n"),
        }
        h.push_str(
            "<p class=\"note\">A sweep's cases are chosen conditions, not a sample of landings: it has no \
             probabilities, so no 1-in-1000 value.</p>\n",
        );
    } else {
        rare_values(h, data);
    }
    verdicts(h, data.compliance.as_ref());
    h.push_str("</section>\n");
}

fn rare_values(h: &mut String, data: &RunData) {
    h.push_str("<table class=\"wide\">\n<tr><th>metric</th><th>unit</th>");
    for (_, name) in RARE {
        let _ = write!(h, "<th>{name} landings [95 % interval]</th>");
    }
    h.push_str("<th>largest in the run</th></tr>\n");
    for metric in PLOTTED {
        let Some(stats) = data.stats(metric).filter(|s| s.count > 0) else { continue };
        let (name, unit, _) = display(metric);
        let _ = write!(h, "<tr><td>{} (<code>{metric}</code>)</td><td>{}</td>", esc(&name), esc(unit));
        for (p, _) in RARE {
            match rare(data, metric, p) {
                Some(r) => {
                    let _ = write!(
                        h,
                        "<td class=\"num\"><b>{}</b> [{}, {}]</td>",
                        esc(&shown(metric, r.value)),
                        esc(&shown(metric, r.interval.0)),
                        esc(&shown(metric, r.interval.1))
                    );
                }
                None => {
                    let _ = write!(h, "<td>not estimable from {} cases</td>", stats.count);
                }
            }
        }
        let _ = writeln!(
            h,
            "<td class=\"num\">{}</td></tr>",
            stats.max.map_or("&ndash;".into(), |v| esc(&shown(metric, v)))
        );
    }
    h.push_str("</table>\n");
    let _ = writeln!(
        h,
        "<p class=\"note\">The 1-in-1000 value is the p999 of the statistics table; the 1-in-a-million value is read \
         off the exceedance curve. The interval runs between the levels where the 95 % band of exceedance.parquet \
         crosses the probability. A value is quoted only where the run estimates it: some case lies beyond it and the \
         band there spans at most a factor {MAX_INTERVAL_RATIO} in probability, which for plain Monte Carlo takes about \
         ten cases beyond the value (10,000 cases for 1 in 1000, ten million for 1 in a million); importance sampling \
         reaches further with fewer.</p>"
    );
}

/// The verdicts of `compliance.json` in one line each.
fn verdicts(h: &mut String, compliance: Option<&Compliance>) {
    let Some(c) = compliance else {
        h.push_str("<p>No regulatory check was configured for this campaign.</p>\n");
        return;
    };
    let _ = writeln!(h, "<p>{} {}: compliance verdicts</p>\n<ul>", esc(&c.regulation), esc(&c.tag));
    for k in &c.checks {
        let case = k.case_id.map_or(String::new(), |c| format!(", case {c}"));
        let allowed = k.allowed.map_or(String::new(), |a| format!(", allowed {}", sig(a, 6)));
        let _ = writeln!(
            h,
            "<li><span class=\"{}\">{}</span> <code>{}</code>: {} {}{}{}</li>",
            k.result.as_str(),
            k.result.as_str(),
            esc(&k.quantity),
            num(k.worst),
            esc(&k.unit),
            esc(&allowed),
            case
        );
    }
    h.push_str("</ul>\n");
}

/// A sweep's cases, one row each: the inputs that vary, the status and the main results, the
/// governing case highlighted.
fn case_matrix(h: &mut String, data: &RunData) {
    let rows = &data.cases.rows;
    h.push_str("<h2>Case matrix</h2>\n");
    let Some(first) = rows.first() else {
        h.push_str("<p>The run has no cases.</p>\n");
        return;
    };
    let inputs = &data.manifest.inputs;
    let varies: Vec<usize> =
        (0..inputs.len()).filter(|&k| rows.iter().any(|r| r.inputs[k] != first.inputs[k])).collect();
    let fixed: Vec<String> = (0..inputs.len())
        .filter(|k| !varies.contains(k))
        .map(|k| format!("<code>{}</code> = {}", esc(&inputs[k]), esc(&sig(first.inputs[k], 6))))
        .collect();
    let governing = governing(data);
    // The quantities the checks name, then the plotted loads, each where some case has a value.
    let mut metrics: Vec<String> = Vec::new();
    let checked = data.compliance.iter().flat_map(|c| c.checks.iter().map(|k| k.quantity.clone()));
    for m in checked.chain(PLOTTED.iter().map(|m| m.to_string())) {
        if !metrics.contains(&m) && rows.iter().any(|r| r.metric(&m).is_some()) {
            metrics.push(m);
        }
    }
    let total = data.manifest.case_range[1] - data.manifest.case_range[0];
    let _ = write!(h, "<p>Every case of the sweep, in case order, with its inputs and results (SI units)");
    if let Some(g) = &governing {
        let _ = write!(
            h,
            "; the governing case, which gives the <code>{}</code> of the key results, is highlighted",
            esc(&g.metric)
        );
    }
    h.push_str(".</p>\n");
    if rows.len() < total as usize {
        let _ = writeln!(
            h,
            "<p class=\"note\">The first {MATRIX_ROWS} of the {total} cases (and the governing case); cases.parquet holds them all.</p>"
        );
    }
    if !fixed.is_empty() {
        let _ = writeln!(h, "<p>In every case: {}.</p>", fixed.join(", "));
    }
    h.push_str("<table class=\"wide\" id=\"case-matrix\">\n<tr><th>case_id</th>");
    for &k in &varies {
        let _ = write!(h, "<th><code>{}</code></th>", breakable(&inputs[k]));
    }
    h.push_str("<th>status</th>");
    for m in &metrics {
        let _ = write!(h, "<th><code>{}</code>, {}</th>", breakable(m), esc(si_unit(m)));
    }
    h.push_str("</tr>\n");
    for r in rows {
        let is_governing = governing.as_ref().is_some_and(|g| g.row.case_id == r.case_id);
        let class = if is_governing { " class=\"governing\"" } else { "" };
        let _ = write!(h, "<tr{class}><td class=\"num\">{}</td>", r.case_id);
        for &k in &varies {
            let _ = write!(h, "<td class=\"num\">{}</td>", num(Some(r.inputs[k])));
        }
        let _ = write!(h, "<td>{}</td>", esc(&r.status));
        for m in &metrics {
            let _ = write!(h, "<td class=\"num\">{}</td>", num(r.metric(m)));
        }
        h.push_str("</tr>\n");
    }
    h.push_str(
        "</table>\n<p class=\"note\">statistics.parquet and exceedance.parquet summarize these cases too, but \
                a sweep's shares of cases are not probabilities of landings: the report draws no exceedance curve or \
                histogram for it.</p>\n",
    );
}

/// The campaign file the run used, as a TOML table, if `cases.parquet` recorded it.
fn campaign_table(data: &RunData) -> Option<toml::Table> {
    data.campaign_toml.as_deref()?.parse().ok()
}

pub(super) fn row(h: &mut String, key: &str, value: &str) {
    let _ = writeln!(h, "<tr><th>{}</th><td>{}</td></tr>", esc(key), esc(value));
}

/// The provenance table: the files, versions, seed, device and counts of the run (`</table>`
/// left to the caller, who may add rows).
pub(super) fn provenance_rows(h: &mut String, m: &Manifest) {
    h.push_str("<h2>Provenance</h2>\n<table>\n");
    row(h, "campaign", &m.campaign);
    row(h, "campaign file", &m.campaign_file);
    row(h, "campaign SHA-256", &m.campaign_sha256);
    // An airplane campaign's manifest holds its airplane file where a gear campaign's holds the gear file.
    let input = if m.airplane.is_some() { "airplane" } else { "gear" };
    row(h, &format!("{input} file"), &m.gear);
    row(h, &format!("{input} SHA-256"), &m.gear_sha256);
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
    if !m.end_reason_counts.is_empty() {
        let ends: Vec<String> = m.end_reason_counts.iter().map(|(e, c)| format!("{e} {c}")).collect();
        row(h, "end reasons (time_limit: still in motion at the time limit)", &ends.join(", "));
    }
    row(h, "cases recomputed on CPU", &m.cases_recomputed_on_cpu.to_string());
    if !m.merged_from.is_empty() {
        row(h, "merged from", &m.merged_from.join(", "));
    }
}

fn provenance(h: &mut String, m: &Manifest) {
    provenance_rows(h, m);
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

/// The inputs table: each input's distribution in the campaign file `table` and the range of
/// its values in the cases (`ranges`, in the manifest's order).
pub(super) fn inputs(h: &mut String, m: &Manifest, table: Option<&toml::Table>, ranges: &[(f64, f64)]) {
    let dists = table.and_then(|t| t.get("inputs")).and_then(|i| i.as_table());
    let cases_file = table.and_then(|t| t.get("cases_file")).and_then(|c| c.as_str().map(str::to_string));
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
        let (lo, hi) = ranges.get(k).copied().unwrap_or((f64::NAN, f64::NAN));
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

/// A column name, escaped, that may wrap after each `_` and `.` (a narrow table's header).
pub(super) fn breakable(name: &str) -> String {
    esc(name).replace('_', "_<wbr>").replace('.', ".<wbr>")
}

/// A value to 6 significant figures, trailing zeros dropped; a dash for none.
pub(super) fn num(v: Option<f64>) -> String {
    v.map_or("&ndash;".to_string(), |v| esc(&sig(v, 6)))
}

/// A value to exactly 6 significant figures (statistics columns); a dash for none.
fn num_fixed(v: Option<f64>) -> String {
    v.map_or("&ndash;".to_string(), |v| esc(&sig_fixed(v, 6)))
}

/// The statistics table, one row per metric of statistics.parquet.
pub(super) fn statistics(h: &mut String, stats: &[MetricStats]) {
    h.push_str("<h2>Statistics</h2>\n<p class=\"note\">From statistics.parquet, in SI units; quantiles interpolate linearly (numpy's default).</p>\n");
    h.push_str("<table class=\"wide\" id=\"statistics\">\n<tr><th>metric</th><th>unit</th><th>count</th><th>mean</th><th>std</th><th>min</th>");
    for (q, _) in QUANTILES {
        let _ = write!(h, "<th>{q}</th>");
    }
    h.push_str("<th>max</th></tr>\n");
    for s in stats {
        let _ = write!(
            h,
            "<tr><td><code>{}</code></td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>",
            esc(&s.metric),
            esc(si_unit(&s.metric)),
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
    h.push_str("</table>\n");
}

/// The Sobol indices of the main loads (sensitivity.parquet), each with a bar of its total index.
fn sensitivity(h: &mut String, data: &RunData) {
    let Some(rows) = &data.sensitivity else { return };
    h.push_str(
        "<h2>Sensitivity</h2>\n<p class=\"note\">From sensitivity.parquet: the share of each load's variance that \
        an input explains alone (first order S<sub>i</sub>) and together with its interactions (total ST<sub>i</sub>), \
        with 95 % bootstrap intervals; an index within its interval of 0 is no evidence of influence. The bar is \
        ST<sub>i</sub>.</p>\n",
    );
    h.push_str(
        "<table id=\"sensitivity\">\n<tr><th>metric</th><th>input</th><th>S<sub>i</sub></th><th>95 %</th>\
        <th>ST<sub>i</sub></th><th>95 %</th><th></th></tr>\n",
    );
    for metric in crate::sensitivity::MAIN_METRICS {
        let mut of: Vec<_> = rows.iter().filter(|r| r.metric == metric).collect();
        of.sort_by(|a, b| b.indices.total.value.total_cmp(&a.indices.total.value));
        for r in of {
            let (f, t) = (r.indices.first_order, r.indices.total);
            let width = (100.0 * t.value).clamp(0.0, 100.0);
            let _ = writeln!(
                h,
                "<tr><td><code>{}</code></td><td><code>{}</code></td><td class=\"num\">{}</td><td class=\"num\">{} to {}</td>\
                 <td class=\"num\">{}</td><td class=\"num\">{} to {}</td><td><div style=\"background:#4a78b0;height:0.8em;\
                 width:{width:.1}px\"></div></td></tr>",
                esc(&r.metric),
                esc(&r.input),
                sig(f.value, 3),
                sig(f.lo, 3),
                sig(f.hi, 3),
                sig(t.value, 3),
                sig(t.lo, 3),
                sig(t.hi, 3)
            );
        }
    }
    h.push_str("</table>\n");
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

/// The largest value of `metric` among the cases of each compared value (the top level of its
/// exceedance curve), in the comparison's order.
fn largest_per_value(data: &RunData, metric: &str) -> Option<Vec<Option<f64>>> {
    let cmp = data.comparison.as_ref()?;
    let (_, curves) = cmp.curves.iter().find(|(m, _)| m == metric)?;
    Some(curves.iter().map(|c| c.as_ref().and_then(|c| c.points.iter().map(|p| p.level).reduce(f64::max))).collect())
}

/// A `[report] compare_by` campaign's wing-force and stroke ratios against its first value (from
/// the cases), and `fatigue.json`'s estimate where the campaign has a `[fatigue]` table.
fn wing_fatigue(h: &mut String, data: &RunData) {
    let ratio = |v: Option<f64>, base: Option<f64>| Some(v? / base?);
    if let Some(cmp) = &data.comparison {
        let wing = largest_per_value(data, "peak_wing_force_n");
        let stroke = largest_per_value(data, "max_stroke_m");
        h.push_str("<h2>Active against baseline</h2>\n");
        let _ = writeln!(
            h,
            "<p class=\"note\">The largest peak wing force and stroke of each value of <code>{}</code> ([report] \
             compare_by), over those of its first value, {} (for an active gear's pair: the passive one).</p>",
            esc(&cmp.input),
            esc(&sig(cmp.values[0], 6))
        );
        h.push_str("<table id=\"ratios\">
<tr><th>value</th><th>largest peak wing force, N</th><th><code>wing_force_ratio</code></th><th>largest stroke, m</th><th><code>stroke_ratio</code></th></tr>\n");
        let at = |v: &Option<Vec<Option<f64>>>, i: usize| v.as_ref().and_then(|v| v[i]);
        for (i, value) in cmp.values.iter().enumerate() {
            let _ = writeln!(
                h,
                "<tr><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>",
                esc(&sig(*value, 6)),
                num(at(&wing, i)),
                num(ratio(at(&wing, i), at(&wing, 0))),
                num(at(&stroke, i)),
                num(ratio(at(&stroke, i), at(&stroke, 0)))
            );
        }
        h.push_str("</table>\n");
    }
    if let Some(f) = &data.fatigue {
        fatigue_table(h, f);
    }
}

/// `fatigue.json`'s estimate: the law, and each group's largest peak, its life, Miner's life and
/// the ratios against the first group (a gear campaign's or an airplane campaign's).
pub(super) fn fatigue_table(h: &mut String, f: &Fatigue) {
    let w = &f.criteria.fatigue;
    let load = match &f.criteria.columns {
        Some(c) => format!("<code>{}</code>", esc(&c.load)),
        None => "wing force".to_string(),
    };
    h.push_str("<h2>Wing fatigue (TN D-8080 §5.3)</h2>\n");
    let _ = writeln!(
        h,
        "<p class=\"note\">From fatigue.json: each landing's peak {load} F is one fully reversed cycle at the wing \
             stress &sigma; = {} MPa &times; F / {} kN, and N = A &sigma;<sup>&minus;{}</sup> with A = {} Pa<sup>{}</sup>. \
             The life at the largest peak is the TN's estimate; Miner's life is 1 / the weighted mean damage per landing \
             (with its relative standard error as a sample estimate). Ratios are against the first group.</p>",
        esc(&sig(w.reference_stress_pa * 1e-6, 6)),
        esc(&sig(w.reference_wing_force_n * 1e-3, 6)),
        esc(&sig(w.sn_exponent, 6)),
        esc(&sig(w.sn_coefficient, 4)),
        esc(&sig(w.sn_exponent, 6))
    );
    let _ = write!(
        h,
        "<table id=\"fatigue\">
<tr><th>group</th><th>landings</th><th>largest peak {load}, N</th><th>case</th><th>stress, MPa</th><th>life at it, cycles</th><th><code>life_ratio</code></th><th>Miner's life, landings</th><th>rel. std. error</th><th><code>spectrum_life_ratio</code></th></tr>\n"
    );
    for g in &f.groups {
        let group = match (&f.criteria.compare_by, g.value) {
            (Some(by), Some(v)) => format!("<code>{}</code> = {}", esc(by), esc(&sig(v, 6))),
            _ => "all landings".to_string(),
        };
        let _ = writeln!(
            h,
            "<tr><td>{group}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>",
            g.cases,
            num(g.peak_wing_force_n),
            g.case_id.map_or("&ndash;".to_string(), |c| c.to_string()),
            num(g.stress_pa.map(|s| s * 1e-6)),
            num(g.life_cycles),
            num(g.life_ratio),
            num(g.spectrum_life_landings),
            num(g.spectrum_life_relative_error),
            num(g.spectrum_life_ratio)
        );
    }
    h.push_str("</table>\n");
    if f.cases_without_value > 0 {
        let _ = writeln!(
            h,
            "<p class=\"note\">{} landings without a peak {load} (their status has no values) are not counted.</p>",
            f.cases_without_value
        );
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
    h.push_str("<table class=\"wide\">\n<tr><th>case</th><th>case_id</th><th>status</th>");
    for key in &data.manifest.inputs {
        let _ = write!(h, "<th><code>{}</code></th>", breakable(key));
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

/// The figures in a grid, each SVG inlined with its caption.
pub(crate) fn figures(h: &mut String, figs: &[Figure]) {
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
