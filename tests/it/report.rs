//! `touchdown report` end to end: a 300-case campaign on the CPU path, its report, and what the
//! report must hold: every plot as a PNG of the right size and an SVG whose text carries the
//! axis labels with units, a self-contained HTML page with the statistics and the provenance,
//! a re-run of the worst case that reproduces its stored peak, the regulatory table of a
//! compliance.json, and exit 2 with nothing written for a directory that is not an output.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::{Arc, OnceLock};

use arrow_array::cast::AsArray;
use arrow_array::types::{Float64Type, UInt64Type};
use arrow_array::{Array, RecordBatch};
use parquet::arrow::ArrowWriter;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use touchdown::output::Manifest;
use touchdown::report::{CPU_TOLERANCE, PLOTTED, SIZE, load_campaign, resimulate};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A fresh directory under cargo's scratch folder for tests (target/tmp), emptied first.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("report-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn touchdown(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_touchdown")).args(args).current_dir(root()).output().expect("touchdown runs")
}

fn ok(args: &[&str]) -> Output {
    let o = touchdown(args);
    assert!(o.status.success(), "{args:?}: exit {:?}\n{}", o.status.code(), String::from_utf8_lossy(&o.stderr));
    o
}

/// The shared campaign output (300 cases, CPU) and its default report, made once.
struct Fixture {
    out: PathBuf,
    report_stdout: String,
}

fn fixture() -> &'static Fixture {
    static F: OnceLock<Fixture> = OnceLock::new();
    F.get_or_init(|| {
        let dir = scratch("fixture");
        let campaign = dir.join("small.toml");
        let gear = root().join("campaigns/gears/naca1154.toml");
        std::fs::write(
            &campaign,
            format!(
                "name = \"report-small\"\ndescription = \"A small <test> campaign & its report\"\ngear = \"{}\"\ncases = 300\nseed = 7\n\n[inputs]\n\
                 sink_rate_mps = {{ dist = \"weibull\", shape = 2.0, scale = 1.2, min = 0.3, max = 3.6 }}\n\
                 lift_factor = {{ dist = \"uniform\", min = 0.8, max = 1.0 }}\n\
                 \"strut.polytropic_exponent\" = {{ dist = \"uniform\", min = 1.0, max = 1.3 }}\n",
                gear.display()
            ),
        )
        .unwrap();
        let out = dir.join("out");
        ok(&["run", campaign.to_str().unwrap(), "--device", "cpu", "--quiet", "--out", out.to_str().unwrap()]);
        let o = ok(&["report", out.to_str().unwrap()]);
        Fixture { out, report_stdout: String::from_utf8(o.stdout).unwrap() }
    })
}

/// Every plot of a report: the four exceedance curves and histograms and the two case plots.
fn plot_names() -> Vec<String> {
    // The fixture's landings meet no bump: the cable-crossing increment has no values, and so
    // no plots (the page's count of plots checks that too).
    let mut names: Vec<String> = PLOTTED
        .iter()
        .filter(|m| **m != "cable_crossing_load_increment_n")
        .flat_map(|m| [format!("exceedance_{m}"), format!("histogram_{m}")])
        .collect();
    names.extend(["load_stroke".to_string(), "time_history".to_string()]);
    names
}

/// The text of every `<text>` element of an SVG, which must parse as XML.
fn svg_texts(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{}: not XML: {e}", path.display()));
    assert_eq!(doc.root_element().tag_name().name(), "svg", "{}", path.display());
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(|t| t.trim().to_string()))
        .collect()
}

fn read_parquet(path: &Path) -> Vec<RecordBatch> {
    let builder = ParquetRecordBatchReaderBuilder::try_new(File::open(path).unwrap()).unwrap();
    builder.build().unwrap().map(Result::unwrap).collect()
}

#[test]
fn every_plot_is_a_png_of_the_right_size_and_an_svg_with_labelled_axes() {
    let report = fixture().out.join("report");
    for name in plot_names() {
        let png = report.join(format!("{name}.png"));
        let decoder = png::Decoder::new(std::io::BufReader::new(File::open(&png).unwrap()));
        let mut reader = decoder.read_info().unwrap_or_else(|e| panic!("{}: not a PNG: {e}", png.display()));
        let mut pixels = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut pixels).unwrap();
        assert_eq!((info.width, info.height), SIZE, "{}", png.display());
        // Text and lines were drawn: the picture is not one colour.
        assert!(pixels.chunks(3).any(|p| p != &pixels[..3]), "{} is blank", png.display());
        let texts = svg_texts(&report.join(format!("{name}.svg")));
        assert!(!texts.is_empty(), "{name}.svg has no text");
    }
    let has = |name: &str, label: &str| {
        let texts = svg_texts(&report.join(format!("{name}.svg")));
        assert!(texts.iter().any(|t| t == label), "{name}.svg has no text \"{label}\": {texts:?}");
    };
    has("exceedance_peak_ground_force_n", "peak ground force, kN");
    has("exceedance_peak_strut_force_n", "peak strut force, kN");
    has("exceedance_peak_upper_accel_g", "peak upper-mass acceleration, g");
    has("exceedance_max_stroke_m", "maximum stroke, mm");
    for m in PLOTTED.iter().filter(|m| **m != "cable_crossing_load_increment_n") {
        has(&format!("exceedance_{m}"), "exceedances per 1000 landings");
        has(&format!("exceedance_{m}"), "95 % interval (exceedance.parquet)");
        has(&format!("histogram_{m}"), "landings per bin, %");
    }
    has("histogram_max_stroke_m", "maximum stroke, mm");
    has("load_stroke", "stroke, mm");
    has("load_stroke", "axial strut force, kN");
    for label in ["time from tire contact, s", "ground force, kN", "strut force, kN", "stroke, mm"] {
        has("time_history", label);
    }
}

#[test]
fn the_page_is_self_contained_with_the_statistics_and_the_provenance() {
    let out = &fixture().out;
    let html = std::fs::read_to_string(out.join("report/report.html")).unwrap();
    for forbidden in ["<script", "<link", "src=", "href=", "<img"] {
        assert!(!html.contains(forbidden), "report.html contains {forbidden}");
    }
    assert_eq!(html.matches("<svg").count(), plot_names().len(), "every plot is inlined once");
    // The description is escaped.
    assert!(html.contains("A small &lt;test&gt; campaign &amp; its report"));

    let stats = read_parquet(&out.join("statistics.parquet"));
    let mut rows = 0;
    for batch in &stats {
        let metric = batch.column_by_name("metric").unwrap().as_string::<i32>();
        let count = batch.column_by_name("count").unwrap().as_primitive::<UInt64Type>();
        for i in 0..batch.num_rows() {
            let row = format!("<tr><td><code>{}</code></td>", metric.value(i));
            let start = html.find(&row).unwrap_or_else(|| panic!("no statistics row for {}", metric.value(i)));
            let line = &html[start..start + html[start..].find("</tr>").unwrap()];
            assert!(line.contains(&format!("<td class=\"num\">{}</td>", count.value(i))), "{line}");
            rows += 1;
        }
    }
    assert!(rows >= PLOTTED.len());

    let m = Manifest::read(out).unwrap();
    for value in [&m.campaign, &m.campaign_sha256, &m.gear_sha256, &m.touchdown_version, &m.adapter, &m.shard] {
        assert!(html.contains(&format!("<td>{value}</td>")), "the provenance lacks {value}");
    }
    assert!(html.contains(&format!("<tr><th>seed</th><td>{}</td></tr>", m.seed)));
    assert!(html.contains(&format!("<tr><th>cases (campaign)</th><td>{}</td></tr>", m.cases)));
    assert!(html.contains(&format!("<tr><th>cases recomputed on CPU</th><td>{}</td></tr>", m.cases_recomputed_on_cpu)));
    assert!(html.contains(&format!("ok {}", m.status_counts["ok"])));
    assert!(
        html.contains("<code>{ dist = &quot;weibull&quot;, max = 3.6, min = 0.3, scale = 1.2, shape = 2.0 }</code>")
    );
    assert!(html.contains("No regulatory check was configured"));
}

#[test]
fn the_worst_case_re_run_reproduces_its_stored_peak() {
    let f = fixture();
    // The worst case, found here independently of the report.
    let m = Manifest::read(&f.out).unwrap();
    let (mut worst_id, mut worst, mut inputs) = (0, f64::NEG_INFINITY, Vec::new());
    for batch in read_parquet(&f.out.join("cases.parquet")) {
        let ids = batch.column_by_name("case_id").unwrap().as_primitive::<UInt64Type>();
        let peak = batch.column_by_name("peak_ground_force_n").unwrap().as_primitive::<Float64Type>();
        for i in 0..batch.num_rows() {
            if peak.is_valid(i) && peak.value(i) > worst {
                (worst_id, worst) = (ids.value(i), peak.value(i));
                inputs = m
                    .inputs
                    .iter()
                    .map(|k| batch.column_by_name(k).unwrap().as_primitive::<Float64Type>().value(i))
                    .collect();
            }
        }
    }
    let campaign = load_campaign(&m).unwrap();
    let rerun = resimulate(&campaign, worst_id, &inputs).unwrap();
    let rel = (rerun.peaks.peak_ground_force_n - worst).abs() / worst;
    assert!(
        rel <= CPU_TOLERANCE,
        "case {worst_id}: {} re-run vs {worst} stored ({rel:e})",
        rerun.peaks.peak_ground_force_n
    );
    // The history is this case's: its largest sample lies just under the located peak.
    let sampled = rerun.history.iter().map(|h| h.ground_force_n).fold(f64::NEG_INFINITY, f64::max);
    assert!(sampled <= worst * (1.0 + 1e-9) && sampled > 0.97 * worst, "{sampled} vs {worst}");
    // The command said so too, for the same case.
    let line = f.report_stdout.lines().find(|l| l.starts_with("worst")).expect("a line for the worst case");
    assert!(line.contains(&format!("case {worst_id}:")), "{line}");
    // Other inputs are not this campaign's case.
    let mut wrong = inputs.clone();
    wrong[0] += 1e-3;
    assert!(resimulate(&campaign, worst_id, &wrong).unwrap_err().contains("cases.parquet holds"));
}

/// Copies the four result files of the fixture into a fresh directory.
fn copy_of_fixture(name: &str) -> PathBuf {
    let dir = scratch(name);
    for f in ["cases.parquet", "statistics.parquet", "exceedance.parquet", "manifest.json"] {
        std::fs::copy(fixture().out.join(f), dir.join(f)).unwrap();
    }
    dir
}

#[test]
fn a_compliance_file_renders_its_rows_escaped() {
    let dir = copy_of_fixture("compliance");
    std::fs::write(
        dir.join("compliance.json"),
        r#"{"regulation": "14 CFR 25.473(a)(2), (b)", "tag": "[V]", "kind": "limit",
            "checks": [
              {"quantity": "inertia_load_factor", "unit": "1", "worst": 2.31, "case_id": 17, "allowed": 2.5, "margin": 0.076, "result": "pass"},
              {"quantity": "max_stroke_m", "unit": "m", "worst": 0.3, "case_id": 4, "allowed": 0.28, "margin": -0.0667, "result": "fail"},
              {"quantity": "peak_ground_force_n", "unit": "N", "worst": 61000.5, "result": "report"}
            ],
            "notes": ["sink rate < 10 ft/s & lift = weight"]}"#,
    )
    .unwrap();
    let report = dir.join("elsewhere");
    ok(&["report", dir.to_str().unwrap(), "--out", report.to_str().unwrap()]);
    let html = std::fs::read_to_string(report.join("report.html")).unwrap();
    assert!(html.contains("14 CFR 25.473(a)(2), (b) [V] (limit check)"));
    assert!(html.contains(
        "<tr><td><code>inertia_load_factor</code></td><td>1</td><td class=\"num\">2.31</td><td class=\"num\">17</td>\
         <td class=\"num\">2.5</td><td class=\"num\">0.076</td><td class=\"pass\">pass</td></tr>"
    ));
    assert!(html.contains("<td class=\"fail\">fail</td>"));
    assert!(html.contains("<td class=\"num\">61000.5</td><td class=\"num\">&ndash;</td>"));
    assert!(html.contains("sink rate &lt; 10 ft/s &amp; lift = weight"));
    assert!(!dir.join("report").exists(), "--out replaces the default directory");

    std::fs::write(dir.join("compliance.json"), r#"{"regulation": "x", "kind": "limit", "checks": [{"quantity": "q", "unit": "1", "worst": 1, "result": "maybe"}]}"#).unwrap();
    let again = dir.join("again");
    let o = touchdown(&["report", dir.to_str().unwrap(), "--out", again.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("compliance.json") && err.contains("maybe"), "{err}");
    assert!(!again.exists(), "nothing is written for a bad compliance file");
}

/// The band is the file's own interval: an `exceedance.parquet` without the interval columns
/// (from an older touchdown) is refused, naming the file and the column.
#[test]
fn an_exceedance_file_without_intervals_is_exit_2() {
    let dir = copy_of_fixture("intervals");
    let path = dir.join("exceedance.parquet");
    let batches = read_parquet(&path);
    let keep: Vec<usize> = (0..batches[0].num_columns())
        .filter(|&i| !batches[0].schema().field(i).name().starts_with("exceedance_probability_"))
        .collect();
    let schema = Arc::new(batches[0].schema().project(&keep).unwrap());
    let mut writer = ArrowWriter::try_new(File::create(&path).unwrap(), schema.clone(), None).unwrap();
    for b in batches {
        writer.write(&b.project(&keep).unwrap()).unwrap();
    }
    writer.close().unwrap();
    let o = touchdown(&["report", dir.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("exceedance.parquet") && err.contains("exceedance_probability_lo"), "{err}");
    assert!(!dir.join("report").exists(), "nothing is written");
}

#[test]
fn a_directory_that_is_not_an_output_is_exit_2_and_nothing_is_written() {
    let expect_2 = |dir: &Path, names: &[&str]| {
        let report = dir.join("report");
        let o = touchdown(&["report", dir.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{}: {err}", dir.display());
        for n in names {
            assert!(err.contains(n), "the message names {n}: {err}");
        }
        assert!(!report.exists(), "{} was written", report.display());
    };
    let missing = Path::new(env!("CARGO_TARGET_TMPDIR")).join("report-none");
    expect_2(&missing, &["not a directory"]);
    let empty = scratch("empty");
    expect_2(&empty, &["manifest.json", "missing"]);
    let partial = copy_of_fixture("partial");
    std::fs::remove_file(partial.join("cases.parquet")).unwrap();
    expect_2(&partial, &["cases.parquet", "missing"]);
    let garbled = copy_of_fixture("garbled");
    std::fs::write(garbled.join("statistics.parquet"), b"not parquet").unwrap();
    expect_2(&garbled, &["statistics.parquet", "not a Parquet file"]);
    let manifest = copy_of_fixture("manifest");
    std::fs::write(manifest.join("manifest.json"), b"{\"campaign\": 3}").unwrap();
    expect_2(&manifest, &["manifest.json", "not a touchdown manifest"]);
}

/// A campaign's `[report] compare_by`: the report draws one exceedance curve per value of the
/// input, each from that value's own cases (its largest level is their largest value, its
/// probabilities their shares), and a `compare_by` that names no discrete input is exit 2.
#[test]
fn compare_by_draws_each_value_from_its_own_cases() {
    let dir = scratch("compare");
    let gear = root().join("campaigns/gears/naca1154.toml");
    let head = format!("name = \"compare\"\ngear = \"{}\"\ncases = 200\nseed = 3\n", gear.display());
    let inputs = "[inputs]\nsink_rate_mps = { dist = \"uniform\", min = 1.0, max = 3.5 }\n\
                  \"strut.discharge_coefficient\" = { dist = \"grid\", values = [0.7, 0.9] }\n";
    let campaign = dir.join("compare.toml");
    std::fs::write(&campaign, format!("{head}{inputs}\n[report]\ncompare_by = \"strut.discharge_coefficient\"\n"))
        .unwrap();
    let out = dir.join("out");
    ok(&["run", campaign.to_str().unwrap(), "--device", "cpu", "--quiet", "--out", out.to_str().unwrap()]);
    ok(&["report", out.to_str().unwrap()]);
    assert!(out.join("report/compare_peak_ground_force_n.png").is_file());
    let svg = svg_texts(&out.join("report/compare_peak_ground_force_n.svg"));
    assert!(svg.iter().any(|t| t == "strut.discharge_coefficient = 0.7"), "{svg:?}");

    let data = touchdown::report::read_run(&out).unwrap();
    let cmp = data.comparison.expect("a comparison");
    assert_eq!(cmp.values, vec![0.7, 0.9]);
    let (_, curves) = cmp.curves.iter().find(|(m, _)| m == "peak_ground_force_n").unwrap();
    let mut by_value: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    for b in read_parquet(&out.join("cases.parquet")) {
        let cd = b.column_by_name("strut.discharge_coefficient").unwrap().as_primitive::<Float64Type>();
        let f = b.column_by_name("peak_ground_force_n").unwrap().as_primitive::<Float64Type>();
        for i in 0..b.num_rows() {
            by_value[usize::from(cd.value(i) == 0.9)].push(f.value(i));
        }
    }
    for (values, curve) in by_value.iter().zip(curves) {
        let curve = curve.as_ref().unwrap();
        let largest = values.iter().copied().fold(f64::MIN, f64::max);
        assert_eq!(curve.points.last().unwrap().level, largest);
        let mid = curve.points[curve.points.len() / 2];
        let share = values.iter().filter(|v| **v > mid.level).count() as f64 / values.len() as f64;
        assert_eq!(mid.probability, share);
    }
    // A lower C_d raises the loads: its curve lies to the right.
    let top = |k: usize| curves[k].as_ref().unwrap().points.last().unwrap().level;
    assert!(top(0) > top(1));

    for (report, named) in [
        ("compare_by = \"sink_rate\"", "is not an input of this campaign"),
        ("compare_by = \"sink_rate_mps\"", "continuous distribution"),
        ("compare_by = 3", "in quotes"),
        ("bins = 3", "unknown key bins"),
    ] {
        std::fs::write(&campaign, format!("{head}{inputs}\n[report]\n{report}\n")).unwrap();
        let o = touchdown(&[
            "run",
            campaign.to_str().unwrap(),
            "--device",
            "cpu",
            "--out",
            dir.join("bad").to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{report}: {err}");
        assert!(err.contains("report") && err.contains(named), "{report}: {err}");
        assert!(!dir.join("bad").exists(), "nothing is written");
    }
}
