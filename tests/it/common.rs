//! Helpers shared by the tests that run the binary on campaigns (`campaign`, `faults`, `slurm`,
//! ...): temporary directories, the binary, and Parquet files read back row by row.

#![allow(dead_code)] // each test binary uses its own share of these

use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::Command;

use arrow_array::Array;
use arrow_array::cast::AsArray;
use arrow_array::types::{Float32Type, Float64Type, Int8Type, UInt64Type};
use arrow_schema::DataType;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A fresh temporary directory, removed on drop.
pub struct TempDir(pub PathBuf);

impl TempDir {
    pub fn new(test: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("touchdown-{test}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }
    pub fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
    /// Writes a campaign file whose `gear` is the shipped NACA 1154 gear.
    pub fn campaign(&self, name: &str, body: &str) -> PathBuf {
        let gear = root().join("campaigns/gears/naca1154.toml");
        let path = self.path(name);
        std::fs::write(&path, body.replace("GEAR", &gear.display().to_string())).unwrap();
        path
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A Monte Carlo campaign over five scattered inputs of the NACA 1154 gear (`GEAR` is replaced).
pub const MC: &str = r#"
name = "test-mc"
gear = "GEAR"
cases = 40000
seed = 42

[inputs]
sink_rate_mps = { dist = "uniform", min = 1.5, max = 3.5 }
lift_factor = { dist = "fixed", value = 1.0 }
"mass.upper_kg" = { dist = "normal", mean = 1094, sd = 40, min = 1000, max = 1150 }
"strut.discharge_coefficient" = { dist = "normal", mean = 0.9, sd = 0.03, min = 0.8, max = 1.0 }
"strut.polytropic_exponent" = { dist = "choices", values = [1.0, 1.12, 1.3], weights = [1, 2, 1] }
"#;

/// The binary, run from the repository root.
pub fn touchdown() -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_touchdown"));
    cmd.current_dir(root());
    cmd
}

/// `touchdown run CAMPAIGN --device cpu --out OUT` plus `extra`.
pub fn run_cmd(campaign: &Path, out: &Path, extra: &[&str]) -> Command {
    let mut cmd = touchdown();
    cmd.args(["run", campaign.to_str().unwrap(), "--device", "cpu", "--out", out.to_str().unwrap()]).args(extra);
    cmd
}

/// The field names and every row of a Parquet file as text, bit-exact (f64 Debug is the
/// shortest round-trip form), whatever its row groups.
pub fn rows(path: &Path) -> (Vec<String>, Vec<String>) {
    let builder = ParquetRecordBatchReaderBuilder::try_new(File::open(path).unwrap()).unwrap();
    let names = builder.schema().fields().iter().map(|f| f.name().clone()).collect();
    let mut rows = Vec::new();
    for batch in builder.build().unwrap() {
        let batch = batch.unwrap();
        let mut out = vec![String::new(); batch.num_rows()];
        for c in batch.columns() {
            let cell = |i: usize| -> String {
                if c.is_null(i) {
                    return "null".into();
                }
                match c.data_type() {
                    DataType::Float64 => format!("{:?}", c.as_primitive::<Float64Type>().value(i)),
                    DataType::UInt64 => c.as_primitive::<UInt64Type>().value(i).to_string(),
                    DataType::Utf8 => c.as_string::<i32>().value(i).to_string(),
                    DataType::Dictionary(..) => {
                        let d = c.as_dictionary::<Int8Type>();
                        d.values().as_string::<i32>().value(d.keys().value(i) as usize).to_string()
                    }
                    DataType::Boolean => c.as_boolean().value(i).to_string(),
                    DataType::List(_) => {
                        format!("{:?}", c.as_list::<i32>().value(i).as_primitive::<Float32Type>().values())
                    }
                    t => panic!("{}: column type {t}", path.display()),
                }
            };
            for (i, r) in out.iter_mut().enumerate() {
                r.push_str(&cell(i));
                r.push('|');
            }
        }
        rows.extend(out);
    }
    (names, rows)
}

/// The result tables of `a` and `b` hold the same columns and rows.
pub fn assert_same_results(a: &Path, b: &Path) {
    for file in ["cases.parquet", "statistics.parquet", "exceedance.parquet", "spectrum.parquet", "rainflow.parquet"] {
        let (x, y) = (rows(&a.join(file)), rows(&b.join(file)));
        assert_eq!(x.0, y.0, "{file}: columns");
        assert!(!x.1.is_empty(), "{file}: no rows");
        assert!(x.1 == y.1, "{file}: rows differ between {} and {}", a.display(), b.display());
    }
}

/// A Float64 column of a Parquet file (nulls as NaN).
pub fn column_f64(path: &Path, name: &str) -> Vec<f64> {
    let builder = ParquetRecordBatchReaderBuilder::try_new(File::open(path).unwrap()).unwrap();
    let mut out = Vec::new();
    for batch in builder.build().unwrap() {
        let batch = batch.unwrap();
        let c = batch.column_by_name(name).unwrap().as_primitive::<Float64Type>();
        out.extend(c.iter().map(|v| v.unwrap_or(f64::NAN)));
    }
    out
}

/// `manifest.json` of `dir`.
pub fn manifest(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap()
}

/// SplitMix64: a small, fixed generator so the samples and case sets never change with a dependency.
pub struct Mix(pub u64);

impl Mix {
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn uniform(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
    /// 1 with probability `p`, else 0 (a flag argument).
    pub fn flag(&mut self, p: f64) -> f64 {
        f64::from(u8::from(self.next() < p))
    }
    /// An integer in [0, n) (an index argument).
    pub fn index(&mut self, n: usize) -> f64 {
        (self.next() * n as f64).floor().min(n as f64 - 1.0)
    }
}

/// The founding metric names of cases.parquet that `case --json` and every run carry.
pub const METRICS: [&str; 12] = [
    "peak_ground_force_n",
    "time_peak_ground_force_s",
    "peak_strut_force_n",
    "peak_upper_accel_g",
    "time_peak_upper_accel_s",
    "peak_lower_accel_g",
    "max_stroke_m",
    "time_max_stroke_s",
    "max_tire_deflection_m",
    "max_stroke_rate_mps",
    "strut_efficiency",
    "energy_error",
];
