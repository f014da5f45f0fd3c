//! Analyst-safe outputs: what readers outside touchdown get from a result. The units of every
//! file and the weighted 1-in-1000 value of an importance-sampled campaign, read by pandas,
//! polars and DuckDB as docs/reference.md tells them to (`outputs.py`); and `touchdown export`,
//! whose CSV files and workbook give back every value and unit of the Parquet files.

use std::collections::{BTreeMap, BTreeSet};
use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::Command;

use arrow_array::cast::AsArray;
use arrow_array::types::Float64Type;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use touchdown::output::cases::metric_unit;

use crate::common::{TempDir, root, rows, touchdown};

const FILES: [&str; 5] = ["cases", "statistics", "exceedance", "spectrum", "rainflow"];

/// Runs the importance-sampled rare-tail campaign, 3000 cases on the CPU path, into `out`.
fn rare_tail(out: &Path) {
    let campaign = root().join("campaigns/naca1154-rare-tail.toml");
    let o = touchdown()
        .args(["run", campaign.to_str().unwrap(), "--cases", "3000", "--device", "cpu", "--quiet", "--out"])
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "run: {}", String::from_utf8_lossy(&o.stderr));
}

/// The file metadata and the schema's field metadata `unit` of a Parquet file, as Rust reads them.
fn metadata(path: &Path) -> (BTreeMap<String, String>, BTreeMap<String, String>) {
    let builder = ParquetRecordBatchReaderBuilder::try_new(File::open(path).unwrap()).unwrap();
    let kv = builder.metadata().file_metadata().key_value_metadata().cloned().unwrap_or_default();
    let kv = kv.into_iter().map(|k| (k.key, k.value.unwrap_or_default())).collect();
    let units =
        builder.schema().fields().iter().filter_map(|f| Some((f.name().clone(), f.metadata().get("unit")?.clone())));
    (kv, units.collect())
}

/// The `p999` of `metric` in `statistics.parquet`.
fn engine_p999(dir: &Path, metric: &str) -> f64 {
    let builder =
        ParquetRecordBatchReaderBuilder::try_new(File::open(dir.join("statistics.parquet")).unwrap()).unwrap();
    for batch in builder.build().unwrap() {
        let batch = batch.unwrap();
        let names = batch.column_by_name("metric").unwrap().as_string::<i32>().clone();
        let p999 = batch.column_by_name("p999").unwrap().as_primitive::<Float64Type>().clone();
        if let Some(i) = (0..batch.num_rows()).find(|&i| names.value(i) == metric) {
            return p999.value(i);
        }
    }
    panic!("no {metric} in statistics.parquet")
}

/// On an importance-sampled campaign, pandas, polars and DuckDB read every file's units (the
/// `unit` column, which survives their round trips, and `touchdown.units`, which equals the
/// field metadata), read that the files are weighted, and the reference's query gives in each
/// the engine's weighted 1-in-1000 peak ground force, about a quarter of the unweighted one.
#[cfg_attr(
    not(touchdown_pyarrow),
    ignore = "needs python3 with pyarrow, duckdb, pandas, polars and openpyxl (CI=true requires them)"
)]
#[test]
fn pandas_polars_and_duckdb_read_the_units_and_the_weighted_1_in_1000_value() {
    let dir = TempDir::new("outputs-readers");
    let out = dir.path("out");
    rare_tail(&out);
    let script = root().join("tests/it/outputs.py");
    let reference = root().join("docs/reference.md");
    let o = Command::new("python3").arg(&script).arg(&out).arg(&reference).arg(&dir.0).output().unwrap();
    assert!(o.status.success(), "outputs.py: {}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();

    let p999 = engine_p999(&out, "peak_ground_force_n");
    let manifest = crate::common::manifest(&out);
    let ess = manifest["effective_sample_size"].as_f64().unwrap();
    assert!(manifest["weighted"].as_bool().unwrap());
    assert!(ess > 100.0 && ess < 3000.0, "an importance-sampled campaign's effective sample size: {ess}");
    for reader in ["pandas", "polars", "duckdb"] {
        let r = &r[reader];
        let got = r["p999"].as_f64().unwrap();
        // The same sums in another order: a few ulps of the cumulative weights.
        assert!((got - p999).abs() <= 1e-9 * p999, "{reader}: weighted p999 {got}, the engine's {p999}");
        for file in FILES {
            let path = out.join(format!("{file}.parquet"));
            let (kv, units) = metadata(&path);
            let m = &r["metadata"][file];
            assert_eq!(m["touchdown.weighted"], "true", "{reader} {file}");
            assert!(m["touchdown.weighting"].as_str().unwrap().starts_with("importance-sampled"), "{reader} {file}");
            let file_ess: f64 = m["touchdown.effective_sample_size"].as_str().unwrap().parse().unwrap();
            assert_eq!(file_ess, ess, "{reader} {file}");
            let read: BTreeMap<String, String> = serde_json::from_str(m["touchdown.units"].as_str().unwrap()).unwrap();
            assert_eq!(read, units, "{reader} {file}: touchdown.units against the field metadata");
            assert_eq!(kv["touchdown.units"], m["touchdown.units"].as_str().unwrap());
            if ["statistics", "exceedance", "spectrum"].contains(&file) {
                for key in ["long_units", "roundtrip_units"] {
                    let pairs: BTreeSet<(String, String)> = serde_json::from_value(r[key][file].clone()).unwrap();
                    assert!(!pairs.is_empty(), "{reader} {file} {key}");
                    for (metric, unit) in pairs {
                        assert_eq!(unit, metric_unit(&metric), "{reader} {file} {key}: {metric}");
                    }
                }
            }
        }
    }
    let unweighted = r["pandas"]["unweighted_p999"].as_f64().unwrap();
    assert!(unweighted > 2.0 * p999, "the unweighted quantile {unweighted} is the proposal's, far above {p999}");
}

/// A value of the Parquet file (as `common::rows` writes it) and of its export agree: the same
/// number (to the bit), the same list of f32 (written `[a, b]`), or the same text; a null is an
/// empty cell.
fn same_cell(parquet: &str, exported: &str) -> bool {
    let f32s = |s: &str| -> Option<Vec<u32>> {
        let inner = s.strip_prefix('[')?.strip_suffix(']')?;
        inner.split(", ").filter(|v| !v.is_empty()).map(|v| v.parse::<f32>().ok().map(f32::to_bits)).collect()
    };
    if let Some(list) = parquet.strip_prefix("ScalarBuffer(").and_then(|l| l.strip_suffix(')')) {
        return f32s(list).is_some_and(|want| f32s(exported) == Some(want));
    }
    match (parquet, parquet.parse::<f64>()) {
        ("null", _) => exported.is_empty(),
        (_, Ok(x)) => exported.parse::<f64>().is_ok_and(|y| y.to_bits() == x.to_bits()),
        _ => parquet == exported,
    }
}

/// Runs `touchdown export` on `dir`; returns its output.
fn export(dir: &Path, args: &[&str]) -> std::process::Output {
    touchdown().arg("export").arg(dir).args(args).output().unwrap()
}

/// `export --format csv` writes each Parquet file as CSV: the names, the units of the field
/// metadata, then every row with the same values; `provenance.csv` holds each file's metadata
/// and the manifest's fields. A second export replaces the first.
#[test]
fn the_csv_export_gives_back_every_value_and_unit() {
    let dir = TempDir::new("export-csv");
    let out = dir.path("out");
    rare_tail(&out);
    let csv_dir = dir.path("csv");
    for _ in 0..2 {
        let o = export(&out, &["--format", "csv", "--out", csv_dir.to_str().unwrap()]);
        assert!(o.status.success(), "export: {}", String::from_utf8_lossy(&o.stderr));
    }
    let mut names: Vec<String> =
        std::fs::read_dir(&csv_dir).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    names.sort();
    assert_eq!(
        names,
        ["cases.csv", "exceedance.csv", "provenance.csv", "rainflow.csv", "spectrum.csv", "statistics.csv"]
    );
    for file in FILES {
        let parquet = out.join(format!("{file}.parquet"));
        let (columns, want) = rows(&parquet);
        let (_, units) = metadata(&parquet);
        let mut reader =
            csv::ReaderBuilder::new().has_headers(false).from_path(csv_dir.join(format!("{file}.csv"))).unwrap();
        let records: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
        assert_eq!(records[0].iter().collect::<Vec<_>>(), columns, "{file}: names");
        for (c, unit) in columns.iter().zip(&records[1]) {
            match units.get(c) {
                Some(u) => assert_eq!(unit, u, "{file} {c}"),
                None => assert!(unit.is_empty() || unit == touchdown::export::ROW_UNIT, "{file} {c}: {unit}"),
            }
        }
        assert_eq!(records.len() - 2, want.len(), "{file}: rows");
        for (i, (record, want)) in records[2..].iter().zip(&want).enumerate() {
            let want: Vec<&str> = want.trim_end_matches('|').split('|').collect();
            assert_eq!(record.len(), want.len(), "{file} row {i}");
            for (c, (got, want)) in record.iter().zip(want).enumerate() {
                assert!(same_cell(want, got), "{file} row {i} {}: csv {got:?}, parquet {want:?}", columns[c]);
            }
        }
    }
    let mut reader = csv::Reader::from_path(csv_dir.join("provenance.csv")).unwrap();
    let provenance: Vec<(String, String, String)> = reader.deserialize().map(Result::unwrap).collect();
    let has = |file: &str, key: &str, value: &str| provenance.iter().any(|p| p.0 == file && p.1 == key && p.2 == value);
    assert!(has("manifest.json", "campaign", "naca1154-rare-tail"), "{provenance:?}");
    for file in FILES {
        assert!(has(&format!("{file}.parquet"), "touchdown.weighted", "true"), "{file}");
    }
}

/// `export` refuses an output that fails `verify` (a changed byte), exit 2 naming the directory
/// and the file, and writes nothing; and a directory that is no output at all.
#[test]
fn export_refuses_an_output_that_does_not_verify() {
    let dir = TempDir::new("export-refused");
    let out = dir.path("out");
    rare_tail(&out);
    let stats = out.join("statistics.parquet");
    let mut bytes = std::fs::read(&stats).unwrap();
    bytes[100] ^= 1;
    std::fs::write(&stats, bytes).unwrap();
    for format in ["csv", "xlsx"] {
        let target: PathBuf = dir.path(&format!("export.{format}"));
        let o = export(&out, &["--format", format, "--out", target.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(out.to_str().unwrap()) && err.contains("statistics.parquet digest"), "{err}");
        assert!(!target.exists(), "{format}: nothing is written");
    }
    let o = export(&dir.0, &["--format", "csv"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no manifest.json"));
    assert!(!dir.path("export").exists());
}

/// `export --format xlsx` writes one workbook: a sheet per Parquet file with the names, the
/// units and every value (openpyxl reads the numbers back to the bit), and a provenance sheet.
#[cfg_attr(
    not(touchdown_pyarrow),
    ignore = "needs python3 with pyarrow, duckdb, pandas, polars and openpyxl (CI=true requires them)"
)]
#[test]
fn the_xlsx_export_gives_back_every_value_and_unit() {
    let dir = TempDir::new("export-xlsx");
    let out = dir.path("out");
    rare_tail(&out);
    let o = export(&out, &["--format", "xlsx"]);
    assert!(o.status.success(), "export: {}", String::from_utf8_lossy(&o.stderr));
    let book = out.join("export.xlsx");
    let script = "import json, sys, openpyxl\n\
                  wb = openpyxl.load_workbook(sys.argv[1], read_only=True)\n\
                  cell = lambda v: None if v is None else (repr(v) if isinstance(v, float) else str(v))\n\
                  print(json.dumps({s: [[cell(v) for v in r] for r in wb[s].iter_rows(values_only=True)] for s in wb.sheetnames}))";
    let o = Command::new("python3").args(["-c", script]).arg(&book).output().unwrap();
    assert!(o.status.success(), "openpyxl: {}", String::from_utf8_lossy(&o.stderr));
    let sheets: BTreeMap<String, Vec<Vec<Option<String>>>> = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(
        sheets.keys().collect::<Vec<_>>(),
        ["cases", "exceedance", "provenance", "rainflow", "spectrum", "statistics"]
    );
    for file in FILES {
        let parquet = out.join(format!("{file}.parquet"));
        let (columns, want) = rows(&parquet);
        let (_, units) = metadata(&parquet);
        let sheet = &sheets[file];
        let text = |r: &Vec<Option<String>>, c: usize| r.get(c).cloned().flatten().unwrap_or_default();
        assert_eq!((0..columns.len()).map(|c| text(&sheet[0], c)).collect::<Vec<_>>(), columns, "{file}");
        for (c, name) in columns.iter().enumerate() {
            if let Some(u) = units.get(name) {
                assert_eq!(&text(&sheet[1], c), u, "{file} {name}");
            }
        }
        assert_eq!(sheet.len() - 2, want.len(), "{file}: rows");
        for (i, (row, want)) in sheet[2..].iter().zip(&want).enumerate() {
            for (c, want) in want.trim_end_matches('|').split('|').enumerate() {
                // xlsx has no unsigned integers: a count comes back as a float.
                let got = text(row, c);
                let got = got.strip_suffix(".0").filter(|_| !want.contains('.')).map_or(got.clone(), str::to_string);
                let got = match got.as_str() {
                    "True" => "true".to_string(),
                    "False" => "false".to_string(),
                    _ => got,
                };
                // Nor a negative zero: Excel writes -0 as 0.
                let same = same_cell(want, &got) || (want == "-0.0" && got == "0");
                assert!(same, "{file} row {i} {}: xlsx {got:?}, parquet {want:?}", columns[c]);
            }
        }
    }
    let provenance = &sheets["provenance"];
    assert!(provenance.iter().any(|r| r[0].as_deref() == Some("cases.parquet")
        && r[1].as_deref() == Some("touchdown.weighted")
        && r[2].as_deref() == Some("true")));
}
