//! `fatigue.json`: the wing fatigue estimate of TN D-8080 §5.3 (`fatigue::life`) of a campaign
//! with a `[fatigue]` table, computed from its finished `cases.parquet`: per group (each value of
//! the `[report] compare_by` input, else all the cases) the largest peak wing force, the stress
//! and life there, the life by Miner's rule over the group's landings, the largest stroke, and
//! against the first group (the baseline) the wing-force, stroke and life ratios.
//!
//! The cases file is streamed one row group at a time, reading five columns at most, in case
//! order: ties go to the lowest case id and the sums run in case order, so `merge` (with the
//! `criteria` every shard's file carries) computes the unsharded run's file bit for bit.
//!
//! An airplane campaign's estimate reads the load column its `[fatigue] load` names (a gear's
//! `<gear>_peak_strut_force_n`, say: the load at that gear's wing attachment) and that gear's
//! `<gear>_max_stroke_m`; `wing_force` in the names below is then that load.
//!
//! Shape (fields may be added, never renamed): `{"criteria": {"fatigue": {"reference_stress_pa",
//! "reference_wing_force_n", "sn_coefficient", "sn_exponent"}, "compare_by", "columns": {"load",
//! "stroke"} (an airplane campaign's only)}, "shard", "cases",
//! "cases_without_value", "groups": [{"value", "cases", "weight", "peak_wing_force_n",
//! "case_id", "mean_peak_wing_force_n", "stress_pa", "life_cycles", "damage_per_landing",
//! "spectrum_life_landings", "spectrum_life_relative_error", "max_stroke_m", "wing_force_ratio", "stroke_ratio", "life_ratio",
//! "spectrum_life_ratio"}]}`. A number the group cannot give is null.

use std::fs::File;
use std::path::Path;

use arrow_array::Array;
use arrow_array::cast::AsArray;
use arrow_array::types::{Float64Type, UInt64Type};
use parquet::arrow::ProjectionMask;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use serde::{Deserialize, Serialize};

use super::OutputError;
use super::atomic::{AtomicFile, read_json, write_json};
use super::cases::{WEIGHT_COLUMN, encode};
use crate::fatigue::{GroupTally, WingFatigue};

/// The file name.
pub const FILE: &str = "fatigue.json";

/// The metric whose peaks make the cycles.
pub const WING_FORCE: &str = "peak_wing_force_n";
/// The metric of the stroke ratio.
pub const STROKE: &str = "max_stroke_m";

/// What the estimate is computed with: the `[fatigue]` table and the grouping input.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FatigueCriteria {
    /// The `[fatigue]` table, SI.
    pub fatigue: WingFatigue,
    /// The `[report] compare_by` input whose values are the groups (`None`: one group).
    pub compare_by: Option<String>,
    /// An airplane campaign's load and stroke columns (`None`: the single gear's
    /// `peak_wing_force_n` and `max_stroke_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub columns: Option<FatigueColumns>,
}

/// The columns of `cases.parquet` whose peaks make the cycles and the stroke ratio.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FatigueColumns {
    /// The load column (`left_main_peak_strut_force_n`).
    pub load: String,
    /// Its gear's stroke column (`left_main_max_stroke_m`).
    pub stroke: String,
}

impl FatigueCriteria {
    /// The load column and the stroke column the estimate reads.
    pub fn load_and_stroke(&self) -> (&str, &str) {
        self.columns.as_ref().map_or((WING_FORCE, STROKE), |c| (c.load.as_str(), c.stroke.as_str()))
    }
}

/// One group's estimate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FatigueGroup {
    /// The `compare_by` input's value (`None` for the one group of all the cases).
    pub value: Option<f64>,
    /// Landings with a peak wing force.
    pub cases: u64,
    /// Their total weight.
    pub weight: f64,
    /// The largest peak wing force, N.
    pub peak_wing_force_n: Option<f64>,
    /// Its case.
    pub case_id: Option<u64>,
    /// The weighted mean peak wing force, N.
    pub mean_peak_wing_force_n: Option<f64>,
    /// The wing stress at the largest peak, Pa.
    pub stress_pa: Option<f64>,
    /// The life at that stress, cycles: the TN's estimate.
    pub life_cycles: Option<f64>,
    /// The weighted mean damage per landing, 1 / N at each landing's peak.
    pub damage_per_landing: Option<f64>,
    /// 1 / `damage_per_landing`: the life by Miner's rule, landings.
    pub spectrum_life_landings: Option<f64>,
    /// The relative standard error of `damage_per_landing` (and, to first order, of
    /// `spectrum_life_landings`) as a sample estimate.
    pub spectrum_life_relative_error: Option<f64>,
    /// The largest stroke, m.
    pub max_stroke_m: Option<f64>,
    /// `peak_wing_force_n` over the baseline's (1 for the baseline; `None` without compare_by).
    pub wing_force_ratio: Option<f64>,
    /// `max_stroke_m` over the baseline's.
    pub stroke_ratio: Option<f64>,
    /// `life_cycles` over the baseline's: `wing_force_ratio`^-m.
    pub life_ratio: Option<f64>,
    /// `spectrum_life_landings` over the baseline's.
    pub spectrum_life_ratio: Option<f64>,
}

/// The contents of `fatigue.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Fatigue {
    /// What it was computed with (read back by `merge`).
    pub criteria: FatigueCriteria,
    /// The shard the cases are (`1/1` for a whole run).
    pub shard: String,
    /// Rows of the cases file.
    pub cases: u64,
    /// Rows without a peak wing force (their status has no values).
    pub cases_without_value: u64,
    /// The groups, by increasing value.
    pub groups: Vec<FatigueGroup>,
}

/// One landing as the estimate sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Landing {
    /// Its case.
    pub case_id: u64,
    /// The `compare_by` input's value (`None` without one).
    pub group: Option<f64>,
    /// Its peak wing force, N (`None`: no value).
    pub peak_wing_force_n: Option<f64>,
    /// Its largest stroke, m.
    pub max_stroke_m: Option<f64>,
    /// Its weight.
    pub weight: f64,
}

impl Fatigue {
    /// The estimate of `landings` (in case order) under `criteria`, for shard `shard`.
    pub fn of(criteria: &FatigueCriteria, shard: &str, landings: impl IntoIterator<Item = Landing>) -> Fatigue {
        let f = &criteria.fatigue;
        let mut tallies: Vec<(Option<f64>, GroupTally)> = Vec::new();
        let (mut cases, mut without) = (0, 0);
        for l in landings {
            cases += 1;
            let Some(force) = l.peak_wing_force_n else {
                without += 1;
                continue;
            };
            let at = match tallies.iter().position(|(v, _)| v.map(f64::to_bits) == l.group.map(f64::to_bits)) {
                Some(i) => i,
                None => {
                    tallies.push((l.group, GroupTally::default()));
                    tallies.len() - 1
                }
            };
            tallies[at].1.add(f, l.case_id, force, l.max_stroke_m, l.weight);
        }
        tallies.sort_by(|a, b| a.0.unwrap_or(0.0).total_cmp(&b.0.unwrap_or(0.0)));
        let mut groups: Vec<FatigueGroup> = tallies
            .iter()
            .map(|(value, t)| {
                let peak = t.largest.map(|l| l.0);
                let stress = peak.map(|p| f.stress_pa(p));
                FatigueGroup {
                    value: *value,
                    cases: t.cases,
                    weight: t.weight,
                    peak_wing_force_n: peak,
                    case_id: t.largest.map(|l| l.1),
                    mean_peak_wing_force_n: (t.weight > 0.0).then(|| t.wing_force_sum_n / t.weight),
                    stress_pa: stress,
                    life_cycles: stress.map(|s| f.life_cycles(s)),
                    damage_per_landing: t.damage_per_landing(),
                    spectrum_life_landings: t.spectrum_life_landings(),
                    spectrum_life_relative_error: t.damage_relative_error(),
                    max_stroke_m: t.max_stroke_m,
                    wing_force_ratio: None,
                    stroke_ratio: None,
                    life_ratio: None,
                    spectrum_life_ratio: None,
                }
            })
            .collect();
        if criteria.compare_by.is_some()
            && let Some(base) = groups.first().cloned()
        {
            let over = |a: Option<f64>, b: Option<f64>| Some(a? / b?);
            for g in &mut groups {
                g.wing_force_ratio = over(g.peak_wing_force_n, base.peak_wing_force_n);
                g.stroke_ratio = over(g.max_stroke_m, base.max_stroke_m);
                g.life_ratio = g.wing_force_ratio.map(|r| f.life_ratio(r));
                g.spectrum_life_ratio = over(g.spectrum_life_landings, base.spectrum_life_landings);
            }
        }
        Fatigue { criteria: criteria.clone(), shard: shard.to_string(), cases, cases_without_value: without, groups }
    }

    /// Writes `dir/fatigue.json` under a temporary name (renamed on commit).
    pub fn write(&self, dir: &Path) -> Result<AtomicFile, OutputError> {
        write_json(self, &dir.join(FILE))
    }

    /// Reads `dir/fatigue.json`; `Ok(None)` if there is none.
    pub fn read(dir: &Path) -> Result<Option<Fatigue>, String> {
        read_json(&dir.join(FILE), "fatigue")
    }

    /// One line for the summary of `run` and `merge`: each group's life at its largest peak,
    /// and its life ratio.
    pub fn summary(&self) -> String {
        let groups: Vec<String> = self
            .groups
            .iter()
            .map(|g| {
                let name = match (&self.criteria.compare_by, g.value) {
                    (Some(by), Some(v)) => format!("{by} = {v}: "),
                    _ => String::new(),
                };
                let life =
                    g.life_cycles.map_or("no life".to_string(), |n| format!("{n:.4e} cycles at the largest peak"));
                let ratio = g.life_ratio.map_or(String::new(), |r| format!(" (x{r:.3})"));
                format!("{name}{life}{ratio}")
            })
            .collect();
        groups.join("; ")
    }
}

/// Computes the estimate of the finished cases file `cases` (of shard `shard`).
pub fn compute(cases: &Path, criteria: &FatigueCriteria, shard: &str) -> Result<Fatigue, OutputError> {
    let io = |source| OutputError::Io { path: cases.to_path_buf(), source };
    let builder =
        ParquetRecordBatchReaderBuilder::try_new(File::open(cases).map_err(io)?).map_err(|e| encode(cases, &e))?;
    let schema = builder.schema().clone();
    let index = |name: &str| {
        schema.index_of(name).map_err(|_| OutputError::Encode {
            path: cases.to_path_buf(),
            message: format!("has no column {name}, which the fatigue estimate ([fatigue]) needs"),
        })
    };
    let (load_column, stroke_column) = criteria.load_and_stroke();
    let mut names = vec!["case_id", load_column, stroke_column];
    names.extend(criteria.compare_by.as_deref());
    let weighted = schema.index_of(WEIGHT_COLUMN).is_ok();
    if weighted {
        names.push(WEIGHT_COLUMN);
    }
    let roots = names.iter().map(|n| index(n)).collect::<Result<Vec<_>, _>>()?;
    let mask = ProjectionMask::roots(builder.parquet_schema(), roots);
    let mut landings = Vec::new();
    for batch in builder.with_projection(mask).build().map_err(|e| encode(cases, &e))? {
        let batch = batch.map_err(|e| encode(cases, &e))?;
        let col = |name: &str| batch.column_by_name(name).expect("a projected column");
        let ids = col("case_id").as_primitive::<UInt64Type>();
        let force = col(load_column).as_primitive::<Float64Type>();
        let stroke = col(stroke_column).as_primitive::<Float64Type>();
        let group = criteria.compare_by.as_deref().map(|c| col(c).as_primitive::<Float64Type>());
        let weight = weighted.then(|| col(WEIGHT_COLUMN).as_primitive::<Float64Type>());
        let at = |a: &arrow_array::Float64Array, i: usize| (!a.is_null(i)).then(|| a.value(i));
        for i in 0..batch.num_rows() {
            landings.push(Landing {
                case_id: ids.value(i),
                group: group.and_then(|g| at(g, i)),
                peak_wing_force_n: at(force, i),
                max_stroke_m: at(stroke, i),
                weight: weight.and_then(|w| at(w, i)).unwrap_or(1.0),
            });
        }
    }
    Ok(Fatigue::of(criteria, shard, landings))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn criteria(compare_by: Option<&str>) -> FatigueCriteria {
        FatigueCriteria {
            fatigue: WingFatigue {
                reference_stress_pa: 241e6,
                reference_wing_force_n: 29e3,
                sn_coefficient: 2.76e46,
                sn_exponent: 5.0,
            },
            compare_by: compare_by.map(str::to_string),
            columns: None,
        }
    }

    fn landing(case_id: u64, group: f64, force: Option<f64>, stroke: f64) -> Landing {
        Landing { case_id, group: Some(group), peak_wing_force_n: force, max_stroke_m: Some(stroke), weight: 1.0 }
    }

    /// A pair: the active gear (1) at 74 % of the passive (0), +16 % stroke: life x4.51, and
    /// each group's life is A sigma^-5 at its own peak.
    #[test]
    fn a_pair_gives_the_ratios_against_the_first_value() {
        let c = criteria(Some("strut.active_control.enabled"));
        let f = Fatigue::of(&c, "1/1", [landing(0, 0.0, Some(29e3), 0.15), landing(1, 1.0, Some(0.74 * 29e3), 0.174)]);
        assert_eq!(f.groups.len(), 2);
        let (p, a) = (&f.groups[0], &f.groups[1]);
        assert_eq!((p.value, a.value), (Some(0.0), Some(1.0)));
        assert!((p.life_cycles.unwrap() - 2.76e46 / 241e6f64.powi(5)).abs() < 1e-6);
        assert_eq!(p.wing_force_ratio, Some(1.0));
        assert!((a.wing_force_ratio.unwrap() - 0.74).abs() < 1e-15);
        assert!((a.stroke_ratio.unwrap() - 1.16).abs() < 1e-12);
        assert!((a.life_ratio.unwrap() - 4.506_521).abs() < 1e-6);
        // One landing per group: Miner's life is the life at its peak.
        assert!((a.spectrum_life_ratio.unwrap() / a.life_ratio.unwrap() - 1.0).abs() < 1e-12);
        assert!((a.life_cycles.unwrap() / p.life_cycles.unwrap() - a.life_ratio.unwrap()).abs() < 1e-9);
    }

    /// Without compare_by: one group, no ratios; a case without a value is counted apart.
    #[test]
    fn one_group_without_compare_by() {
        let c = criteria(None);
        let l =
            |id, force| Landing { case_id: id, group: None, peak_wing_force_n: force, max_stroke_m: None, weight: 1.0 };
        let f = Fatigue::of(&c, "1/1", [l(0, Some(10e3)), l(1, None), l(2, Some(20e3))]);
        assert_eq!((f.cases, f.cases_without_value, f.groups.len()), (3, 1, 1));
        let g = &f.groups[0];
        assert_eq!((g.value, g.case_id, g.peak_wing_force_n, g.wing_force_ratio), (None, Some(2), Some(20e3), None));
        assert_eq!(g.mean_peak_wing_force_n, Some(15e3));
        assert_eq!(g.max_stroke_m, None);
    }
}
