//! `compliance.json`: the regulatory checks of a campaign with a `[regulation]` table, computed
//! from its finished `cases.parquet`.
//!
//! The cases file is streamed one row group at a time, reading only the columns the checks
//! need, so memory does not grow with the case count. Ties go to the lowest case id, so the file
//! does not depend on batches or shards: `merge` computes it again from the merged cases (with
//! the `criteria` that every shard's file carries) and gets the unsharded run's file.
//!
//! Shape (an HTML report renders it; fields may be added, never renamed):
//! `{"regulation", "tag", "kind", "result", "cases", "shard", "checks": [{"quantity", "unit",
//! "worst", "case_id", "allowed", "margin", "result", "margin_abs", "description"}], "drop_rig",
//! "notes", "criteria"}`. `margin` is (allowed - worst) / allowed; `margin_abs` is allowed - worst
//! in the check's unit. A result is `pass`, `fail` or `report` (the engine shows the value but
//! cannot judge it). What each kind checks is in `checks`; reserve-energy kinds never pass
//! (the engine cannot see fracture).

use std::fs::File;
use std::path::Path;

use arrow_array::cast::AsArray;
use arrow_array::types::{Float64Type, Int8Type, UInt64Type};
use arrow_array::{Array, RecordBatch};
use arrow_schema::DataType;
use parquet::arrow::ProjectionMask;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use serde::{Deserialize, Serialize};

use super::{DropRig, LB_PER_FT2, Regulation, RegulationKind, drop_height_m, part23_descent_velocity_mps};
use crate::output::OutputError;
use crate::output::atomic::{AtomicFile, read_json, write_json};
use crate::output::cases::encode;
use crate::solver::Status;
use crate::units::{FT, G, INCH};

/// The file name.
pub const FILE: &str = "compliance.json";

/// The outcome of one check, or of all of them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Within the allowed value.
    Pass,
    /// Beyond the allowed value.
    Fail,
    /// Shown for the engineer to judge: no allowed value, or a criterion the engine cannot see.
    Report,
}

impl Verdict {
    /// The word written in `compliance.json`.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Pass => "pass",
            Verdict::Fail => "fail",
            Verdict::Report => "report",
        }
    }
}

/// Where a per-case quantity comes from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CaseValue {
    /// The same SI value in every case (the gear file's, or the landing default).
    Fixed(f64),
    /// An input column of `cases.parquet`, in the input's unit: times `to_si` gives SI.
    Column {
        /// The column (the input key).
        column: String,
        /// Factor from the column's unit to SI.
        to_si: f64,
    },
}

/// What the checks need to know besides the cases: the rule, the gear's design values, and
/// where each case's landing parameters are. Written into `compliance.json` for `merge`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Criteria {
    /// The campaign's `[regulation]`.
    pub regulation: Regulation,
    /// The gear file (named in the notes).
    pub gear: String,
    /// The metric compared with `limit_load_factor`: `inertia_load_factor` or `ground_load_factor`.
    pub load_factor: String,
    /// `design.limit_load_factor` of the gear, if given.
    pub limit_load_factor: Option<f64>,
    /// `design.ultimate_ground_force` of the gear, N, if given.
    pub ultimate_ground_force_n: Option<f64>,
    /// `design.wing_loading` of the gear, Pa, if given.
    pub wing_loading_pa: Option<f64>,
    /// Sink rate, m/s.
    pub sink_rate_mps: CaseValue,
    /// Lift / weight.
    pub lift_factor: CaseValue,
    /// Upper (sprung) mass, kg.
    pub upper_mass_kg: CaseValue,
    /// Lower (unsprung) mass, kg.
    pub lower_mass_kg: CaseValue,
    /// The strut's maximum stroke (the stroke allowed), m.
    pub stroke_limit_m: CaseValue,
    /// Strut inclination from the vertical, rad.
    pub inclination_rad: CaseValue,
}

/// One check.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Check {
    /// The quantity: a metric of `cases.parquet`, or a count of cases.
    pub quantity: String,
    /// Its unit ("1" for a ratio, "cases" for a count).
    pub unit: String,
    /// Its worst value over the cases (null when no case has one).
    pub worst: Option<f64>,
    /// The case that gave it (the first, for a count).
    pub case_id: Option<u64>,
    /// The allowed value, if there is one.
    pub allowed: Option<f64>,
    /// (allowed - worst) / allowed.
    pub margin: Option<f64>,
    /// The verdict.
    pub result: Verdict,
    /// allowed - worst, in `unit`.
    pub margin_abs: Option<f64>,
    /// What is checked, and against what.
    #[serde(default)]
    pub description: String,
}

/// The contents of `compliance.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Compliance {
    /// The regulation and paragraph.
    pub regulation: String,
    /// `[V]`, `[D]` or `[U]`.
    pub tag: String,
    /// The kind of check.
    pub kind: RegulationKind,
    /// `fail` if any check fails; else `pass` for a limit kind whose load factor passes, and
    /// `report` otherwise (always, for reserve energy).
    pub result: Verdict,
    /// Cases in the cases file.
    pub cases: u64,
    /// The shard they are (`1/1` for a whole or merged run).
    pub shard: String,
    /// The checks.
    pub checks: Vec<Check>,
    /// Part 23 kinds: the 23.725 drop-rig equivalents of the case of the worst load factor.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drop_rig: Option<DropRig>,
    /// What the checks mean and how to complete them.
    pub notes: Vec<String>,
    /// What they were computed with.
    pub criteria: Criteria,
}

/// The landing parameters and results of one case, as the drop-rig equivalents need them.
#[derive(Clone, Copy, Debug)]
struct Row {
    case_id: u64,
    sink_rate_mps: f64,
    lift_factor: f64,
    weight_n: f64,
    max_stroke_m: f64,
    max_tire_deflection_m: f64,
    inclination_rad: f64,
    peak_ground_force_n: f64,
}

/// A count of cases and the first of them.
#[derive(Clone, Copy, Debug, Default)]
struct Count {
    n: u64,
    first: Option<u64>,
}

impl Count {
    fn add(&mut self, case_id: u64) {
        self.n += 1;
        self.first.get_or_insert(case_id);
    }
}

/// The largest value seen and its case; the first case wins a tie.
#[derive(Clone, Copy, Debug)]
struct Worst<T> {
    best: Option<(f64, u64, T)>,
}

impl<T> Default for Worst<T> {
    fn default() -> Self {
        Worst { best: None }
    }
}

impl<T: Copy> Worst<T> {
    fn offer(&mut self, value: f64, case_id: u64, extra: T) {
        if self.best.is_none_or(|(v, _, _)| value > v) {
            self.best = Some((value, case_id, extra));
        }
    }
}

/// Everything the checks need, gathered in one pass over the cases.
#[derive(Default)]
struct Scan {
    cases: u64,
    load_factor: Worst<Row>,
    bottomed: Count,
    without_values: Count,
    /// The case with the least stroke left: (-(allowed - stroke), case, (stroke, allowed)).
    stroke: Worst<(f64, f64)>,
    ground_force: Worst<()>,
    energy_error: Worst<()>,
}

/// A column of a record batch, found by name.
fn column<'a>(batch: &'a RecordBatch, name: &str, path: &Path) -> Result<&'a dyn Array, OutputError> {
    let i = batch.schema().index_of(name).map_err(|e| encode(path, &e))?;
    Ok(batch.column(i).as_ref())
}

/// The per-row values of a `CaseValue` in one batch.
enum Values<'a> {
    Fixed(f64),
    Column(&'a arrow_array::Float64Array, f64),
}

impl Values<'_> {
    fn at(&self, row: usize) -> f64 {
        match self {
            Values::Fixed(v) => *v,
            Values::Column(a, to_si) => a.value(row) * to_si,
        }
    }
}

/// Which statuses have values, by the name written in `status`.
fn has_values(status: &str) -> bool {
    Status::ALL.iter().any(|s| s.as_str() == status && s.has_values())
}

/// The columns the checks read.
const METRICS: [&str; 5] =
    ["inertia_load_factor", "max_stroke_m", "max_tire_deflection_m", "peak_ground_force_n", "energy_error"];

impl Criteria {
    fn values(&self) -> [&CaseValue; 6] {
        [
            &self.sink_rate_mps,
            &self.lift_factor,
            &self.upper_mass_kg,
            &self.lower_mass_kg,
            &self.stroke_limit_m,
            &self.inclination_rad,
        ]
    }

    /// Reads the cases file `cases` once and gathers what the checks need.
    fn scan(&self, cases: &Path) -> Result<Scan, OutputError> {
        let io = |source| OutputError::Io { path: cases.to_path_buf(), source };
        let builder =
            ParquetRecordBatchReaderBuilder::try_new(File::open(cases).map_err(io)?).map_err(|e| encode(cases, &e))?;
        let mut names: Vec<&str> = vec!["case_id", "status", self.load_factor.as_str()];
        names.extend(METRICS);
        names.extend(self.values().into_iter().filter_map(|v| match v {
            CaseValue::Column { column, .. } => Some(column.as_str()),
            CaseValue::Fixed(_) => None,
        }));
        let schema = builder.schema().clone();
        let mut roots = Vec::new();
        for name in names {
            let i = schema.index_of(name).map_err(|_| OutputError::Encode {
                path: cases.to_path_buf(),
                message: format!("has no column {name}, which the regulatory checks need"),
            })?;
            roots.push(i);
        }
        let mask = ProjectionMask::roots(builder.parquet_schema(), roots);
        let mut scan = Scan::default();
        for batch in builder.with_projection(mask).build().map_err(|e| encode(cases, &e))? {
            let batch = batch.map_err(|e| encode(cases, &e))?;
            self.scan_batch(&batch, cases, &mut scan)?;
        }
        Ok(scan)
    }

    fn scan_batch(&self, batch: &RecordBatch, path: &Path, scan: &mut Scan) -> Result<(), OutputError> {
        let f64s = |name: &str| -> Result<&arrow_array::Float64Array, OutputError> {
            Ok(column(batch, name, path)?.as_primitive::<Float64Type>())
        };
        let values = |v: &CaseValue| -> Result<Values, OutputError> {
            Ok(match v {
                CaseValue::Fixed(x) => Values::Fixed(*x),
                CaseValue::Column { column, to_si } => Values::Column(f64s(column)?, *to_si),
            })
        };
        let ids = column(batch, "case_id", path)?.as_primitive::<UInt64Type>();
        let status_column = column(batch, "status", path)?;
        let statuses: Vec<&str> = match status_column.data_type() {
            DataType::Dictionary(..) => {
                let d = status_column.as_dictionary::<Int8Type>();
                let names = d.values().as_string::<i32>();
                d.keys().values().iter().map(|&k| names.value(k as usize)).collect()
            }
            _ => status_column.as_string::<i32>().iter().map(|s| s.unwrap_or("")).collect(),
        };
        let load_factor = f64s(&self.load_factor)?;
        let [stroke, tire, force, energy] =
            ["max_stroke_m", "max_tire_deflection_m", "peak_ground_force_n", "energy_error"].map(f64s);
        let (stroke, tire, force, energy) = (stroke?, tire?, force?, energy?);
        let [sink, lift, m1, m2, limit, incl] = self.values().map(values);
        let (sink, lift, m1, m2, limit, incl) = (sink?, lift?, m1?, m2?, limit?, incl?);
        for (row, status) in statuses.into_iter().enumerate() {
            let id = ids.value(row);
            scan.cases += 1;
            if status == Status::BottomedOut.as_str() {
                scan.bottomed.add(id);
            }
            if !has_values(status) || load_factor.is_null(row) {
                scan.without_values.add(id);
                continue;
            }
            let case = Row {
                case_id: id,
                sink_rate_mps: sink.at(row),
                lift_factor: lift.at(row),
                weight_n: (m1.at(row) + m2.at(row)) * G,
                max_stroke_m: stroke.value(row),
                max_tire_deflection_m: tire.value(row),
                inclination_rad: incl.at(row),
                peak_ground_force_n: force.value(row),
            };
            scan.load_factor.offer(load_factor.value(row), id, case);
            let allowed = limit.at(row);
            scan.stroke.offer(-(allowed - case.max_stroke_m), id, (case.max_stroke_m, allowed));
            scan.ground_force.offer(case.peak_ground_force_n, id, ());
            if !energy.is_null(row) {
                scan.energy_error.offer(energy.value(row).abs(), id, ());
            }
        }
        Ok(())
    }
}

/// A check of `worst` against `allowed`, judged by `judge` where there is an allowed value.
fn check(
    quantity: &str,
    unit: &str,
    worst: Option<(f64, u64)>,
    allowed: Option<f64>,
    judge: impl Fn(f64, f64) -> Verdict,
    description: String,
) -> Check {
    let result = match (worst, allowed) {
        (Some((w, _)), Some(a)) => judge(w, a),
        // An allowed value and no case that shows it is met: not shown.
        (None, Some(_)) => Verdict::Fail,
        (_, None) => Verdict::Report,
    };
    let margin_abs = worst.zip(allowed).map(|((w, _), a)| a - w);
    Check {
        quantity: quantity.into(),
        unit: unit.into(),
        worst: worst.map(|w| w.0),
        case_id: worst.map(|w| w.1),
        allowed,
        margin: margin_abs.zip(allowed).and_then(|(m, a)| (a != 0.0).then(|| m / a)),
        result,
        margin_abs,
        description,
    }
}

/// Pass when within the allowed value, else fail (a limit check).
fn at_most(worst: f64, allowed: f64) -> Verdict {
    if worst <= allowed { Verdict::Pass } else { Verdict::Fail }
}

/// Report when within the allowed value, else fail (a reserve-energy check: never pass).
fn fail_or_report(worst: f64, allowed: f64) -> Verdict {
    if worst <= allowed { Verdict::Report } else { Verdict::Fail }
}

/// The check of a count of cases: the count, and the first case counted (null if none).
fn count_check(quantity: &str, n: Count, allowed: Option<f64>, judge: fn(f64, f64) -> Verdict, what: String) -> Check {
    let mut c = check(quantity, "cases", Some((n.n as f64, 0)), allowed, judge, what);
    c.case_id = n.first;
    c
}

/// Computes the compliance of the finished cases file `cases` (of shard `shard`).
pub fn compute(cases: &Path, criteria: &Criteria, shard: &str) -> Result<Compliance, OutputError> {
    let scan = criteria.scan(cases)?;
    let reg = &criteria.regulation;
    let kind = reg.kind;
    let lf = criteria.load_factor.as_str();
    let gear = &criteria.gear;
    let worst_lf = scan.load_factor.best.map(|(v, id, _)| (v, id));
    let mut notes = reg.notes.clone();
    notes.push(format!(
        "{} ({}) paraphrased by touchdown: check the official current text before certifying anything",
        reg.rule, reg.tag
    ));
    notes.push(match lf {
        "ground_load_factor" => "load factor compared: the ground reaction load factor F_v,max / W (design.load_factor = \"ground\"), W = (m1 + m2) g".into(),
        _ => "load factor compared: the limit inertia load factor n_ground + L = F_v,max / W + lift / weight (design.load_factor = \"inertia\", 23.473(e)), W = (m1 + m2) g".to_string(),
    });
    let mut checks = Vec::new();
    if kind.is_reserve() {
        notes.push(
            "reserve energy: the rule asks that the gear not fail (it may yield); the engine cannot see yield or \
             fracture, so these checks are reported, or failed where a computed load exceeds a design value, never \
             passed"
                .into(),
        );
        let (stroke, limit) = scan.stroke.best.map_or((None, None), |(_, id, (s, a))| (Some((s, id)), Some(a)));
        checks.push(check(
            "max_stroke_m",
            "m",
            stroke,
            limit,
            |_, _| Verdict::Report,
            "largest stroke of the case with the least stroke left, against the strut's maximum stroke; margin_abs \
             is the stroke margin, m"
                .into(),
        ));
        checks.push(count_check(
            "bottomed_out_cases",
            scan.bottomed,
            None,
            fail_or_report,
            "cases whose strut reached its maximum stroke (the end stop acted): whether the gear survives that \
             is for the engineer to judge"
                .into(),
        ));
        let force = scan.ground_force.best.map(|(v, id, _)| (v, id));
        checks.push(check(
            "peak_ground_force_n",
            "N",
            force,
            criteria.ultimate_ground_force_n,
            fail_or_report,
            "largest vertical ground force, against design.ultimate_ground_force of the gear".into(),
        ));
        if criteria.ultimate_ground_force_n.is_none() {
            notes.push(format!(
                "{gear} has no design.ultimate_ground_force: add ultimate_ground_force = \"<force> lbf\" to its \
                 [design] table to compare the peak ground force with it"
            ));
        }
        checks.push(check(
            lf,
            "1",
            worst_lf,
            None,
            at_most,
            "largest load factor of the reserve-energy landings, for information (a limit load factor is not a \
             reserve-energy criterion)"
                .into(),
        ));
    } else {
        checks.push(check(
            lf,
            "1",
            worst_lf,
            criteria.limit_load_factor,
            at_most,
            "largest load factor over the cases, against design.limit_load_factor of the gear".into(),
        ));
        if criteria.limit_load_factor.is_none() {
            notes.push(format!(
                "{gear} has no design.limit_load_factor: add limit_load_factor = <n> (and load_factor = \"inertia\" \
                 or \"ground\") to its [design] table to get pass or fail"
            ));
        }
        checks.push(count_check(
            "bottomed_out_cases",
            scan.bottomed,
            Some(0.0),
            at_most,
            "cases whose strut reached its maximum stroke at limit conditions".into(),
        ));
    }
    let judge = if kind.is_reserve() { fail_or_report } else { at_most };
    checks.push(count_check(
        "cases_without_values",
        scan.without_values,
        Some(0.0),
        judge,
        "cases the engine could not compute (status max_steps, diverged or air_exhausted): they show nothing".into(),
    ));
    checks.push(check(
        "energy_error",
        "1",
        scan.energy_error.best.map(|(v, id, _)| (v, id)),
        None,
        at_most,
        "largest relative residual of the energy balance (absolute value): how far the integration can be trusted"
            .into(),
    ));

    let drop_rig = scan.load_factor.best.filter(|_| kind.is_part23()).map(|(_, _, r)| {
        DropRig::of_case(
            r.case_id,
            r.sink_rate_mps,
            r.lift_factor,
            r.weight_n,
            r.max_tire_deflection_m,
            r.max_stroke_m,
            r.inclination_rad,
            r.peak_ground_force_n,
        )
    });
    if kind.is_part23() {
        notes.push(
            "drop_rig: the 23.725 drop-test equivalents of the case of the worst load factor: h = V^2 / (2 g); d = \
             largest tire deflection + largest stroke x cos(inclination), which need not occur at the same instant; \
             W_e = W [h + (1 - L) d] / (h + d); n_j = F_v,max / W_e; n = n_j W_e / W + L (23.725(e))"
                .into(),
        );
        if let Some(ws) = criteria.wing_loading_pa {
            let ws_lb = ws / LB_PER_FT2;
            let v = part23_descent_velocity_mps(ws);
            let h725_in = (3.6 * ws_lb.sqrt()).clamp(9.2, 18.7);
            notes.push(format!(
                "W/S = {ws_lb:.2} lb/ft^2 gives the limit descent velocity V = 4.4 (W/S)^(1/4) = {:.2} ft/s \
                 (clamped to 7-10 ft/s, 23.473(d)), free-fall height {:.2} in; the 23.725(a) drop height 3.6 \
                 (W/S)^(1/2) (clamped to 9.2-18.7 in) is {h725_in:.2} in",
                v / FT,
                drop_height_m(v) / INCH
            ));
        }
    }
    let failed = checks.iter().any(|c| c.result == Verdict::Fail);
    let result = match (failed, kind.is_reserve()) {
        (true, _) => Verdict::Fail,
        (false, true) => Verdict::Report,
        (false, false) => checks[0].result,
    };
    Ok(Compliance {
        regulation: reg.rule.clone(),
        tag: reg.tag.clone(),
        kind,
        result,
        cases: scan.cases,
        shard: shard.to_string(),
        checks,
        drop_rig,
        notes,
        criteria: criteria.clone(),
    })
}

impl Compliance {
    /// Writes `dir/compliance.json` under a temporary name (renamed on commit).
    pub fn write(&self, dir: &Path) -> Result<AtomicFile, OutputError> {
        write_json(self, &dir.join(FILE))
    }

    /// Reads `dir/compliance.json`; `Ok(None)` if there is none.
    pub fn read(dir: &Path) -> Result<Option<Compliance>, String> {
        read_json(&dir.join(FILE), "compliance")
    }

    /// Two lines for the summary of `run` and `merge`.
    pub fn summary(&self) -> [String; 2] {
        let verdict = |v: Verdict| match v {
            Verdict::Pass => "pass",
            Verdict::Fail => "FAIL",
            Verdict::Report => "report",
        };
        let judge = if self.result == Verdict::Report { " (the engine shows, the engineer judges)" } else { "" };
        let first =
            format!("{} {} ({}): {}{judge}", self.regulation, self.tag, self.kind.as_str(), verdict(self.result));
        let checks: Vec<String> = self
            .checks
            .iter()
            .filter(|c| c.quantity != "energy_error")
            .map(|c| {
                let worst = match c.worst {
                    None => "none".to_string(),
                    Some(w) if c.unit == "cases" => format!("{w}"),
                    Some(w) => format!("{w:.4}"),
                };
                let at = c.case_id.map_or(String::new(), |id| format!(" (case {id})"));
                let allowed = c.allowed.map_or(String::new(), |a| format!(" vs {a}"));
                format!("{} {worst}{at}{allowed} {}", c.quantity, verdict(c.result))
            })
            .collect();
        [first, checks.join("; ")]
    }
}
