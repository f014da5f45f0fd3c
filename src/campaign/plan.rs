//! A campaign file read and checked: everything that can be wrong with it is found here, before
//! any case runs.
//!
//! `Campaign::load` reads the TOML (`spec`), the gear file, each input's key and distribution
//! (or the cases file), settles the case count and the seed (with the `--cases` and `--seed`
//! overrides), and checks through the gear reader that every value the inputs can take makes a
//! valid gear (`GearTemplate::check_spans`), or every row of a cases file, so that no case can
//! come out as an invalid gear.
//!
//! Case counts: `cases` is required, except with a grid, whose size G is then the default (one
//! pass over the grid); with a grid, `cases` must be a multiple of G (each pass redraws the
//! random inputs). With a cases file the count is its number of rows (`--cases N` runs the
//! first N).

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::cases_file::{CasesTable, ColumnRule, RowPlaces};
use super::distributions::{Distribution, closest, show};
use super::error::CampaignError;
use super::fatigue::read_fatigue;
use super::regulation::read_regulation;
use super::sampling::{Sampler, Sampling, saltelli_place};
use super::solver::{SOLVER_KEYS, read_solver};
use super::spec::{CampaignSpec, KEYS};
use crate::fatigue::WingFatigue;
use crate::gear::{GearError, GearTemplate, MAX_READINGS, Setter, Span, SpanError, toml_problem};
use crate::input::{self, InputKind};
use crate::model::CaseInput;
use crate::model::params::GearParams;
pub use crate::output::digest::sha256_hex;
use crate::output::fatigue::FatigueCriteria;
use crate::regulation::Regulation;
use crate::regulation::compliance::{CaseValue, Criteria};
use crate::solver::SolverOptions;

/// `--cases` and `--seed` of `touchdown run`, and the sampling of `touchdown sensitivity`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Overrides {
    /// Replaces `cases`.
    pub cases: Option<u64>,
    /// Replaces `seed`.
    pub seed: Option<u64>,
    /// Replaces `sampling`.
    pub sampling: Option<Sampling>,
}

/// Most cases of one campaign. The statistics of its result sort each metric of every case in
/// memory (`output::statistics::sorted_column`, 24 bytes a case, 32 with importance weights),
/// for the whole campaign when its shards are merged: 24 to 32 GB at this limit. A larger
/// campaign could never finish, so it is refused before anything is written.
pub const MAX_CASES: u64 = 1_000_000_000;

pub use crate::output::cases::WEIGHT_COLUMN;

/// One input of the campaign (an output column of `cases.parquet`).
#[derive(Clone, Debug)]
pub struct Input {
    /// The key as written in the campaign (the column name).
    pub key: String,
    /// The unit of its values (the column's `unit` metadata): SI, `deg`, or "" for a number.
    pub unit: &'static str,
    /// Its distribution (`None` for a column of a cases file).
    pub distribution: Option<Distribution>,
    /// The distribution its values are drawn from instead, when importance-sampled.
    pub proposal: Option<Distribution>,
}

/// Where the case inputs come from.
#[derive(Clone, Debug)]
enum Source {
    Sampler(Box<Sampler>),
    /// A cases file: its path, where its rows are, and its columns (one per input).
    Table {
        path: PathBuf,
        places: RowPlaces,
        columns: Vec<Vec<f64>>,
    },
}

/// A campaign, checked and ready to run.
#[derive(Clone, Debug)]
pub struct Campaign {
    /// `name`.
    pub name: String,
    /// `description`, if given.
    pub description: Option<String>,
    /// The campaign file.
    pub path: PathBuf,
    /// The gear file (resolved against the campaign file's folder).
    pub gear_path: PathBuf,
    /// SHA-256 of the campaign file's bytes, hex.
    pub campaign_sha256: String,
    /// SHA-256 of the gear file's bytes, hex.
    pub gear_sha256: String,
    /// SHA-256 of the cases file's bytes, hex, if there is one.
    pub cases_file_sha256: Option<String>,
    /// The campaign file's text, with the overrides noted at its end.
    pub campaign_toml: String,
    /// Number of cases (after `--cases`).
    pub cases: u64,
    /// Master seed (after `--seed`; 0 for a cases file without one).
    pub seed: u64,
    /// How the uniform numbers are spread.
    pub sampling: Sampling,
    /// The inputs, in sorted key order (the order of draws and of the output columns).
    pub inputs: Vec<Input>,
    /// The `[regulation]` table, if the campaign checks a rule (then it writes `compliance.json`).
    pub regulation: Option<Regulation>,
    /// The `[fatigue]` table, if the campaign estimates the wing's fatigue life (then it writes
    /// `fatigue.json`).
    pub fatigue: Option<WingFatigue>,
    /// `[report] compare_by`, if given: the input whose values the report and `fatigue.json`
    /// compare.
    pub compare_by: Option<String>,
    /// The `[solver]` table: the options every case is integrated with (defaults for the keys
    /// it does not give).
    pub solver: SolverOptions,
    template: GearTemplate,
    setters: Vec<Setter>,
    source: Source,
}

/// Most values of the input that `[report] compare_by` names: one curve each on a plot.
pub const MAX_COMPARED_VALUES: usize = 8;

/// `[report] compare_by` must name an input of few values: a grid or choices of at most
/// `MAX_COMPARED_VALUES`, or a column of a cases file (whose values the report counts).
pub(super) fn check_compare_by(path: &Path, key: &str, inputs: &[Input]) -> Result<(), CampaignError> {
    let bad =
        |problem: String| CampaignError::Bad { path: path.to_path_buf(), key: "report.compare_by".into(), problem };
    let Some(input) = inputs.iter().find(|i| i.key == key) else {
        let names: Vec<&str> = inputs.iter().map(|i| i.key.as_str()).collect();
        return Err(bad(format!("\"{key}\" is not an input of this campaign; give one of: {}", names.join(", "))));
    };
    match &input.distribution {
        None => Ok(()),
        Some(d) => match d.discrete_values() {
            Some(values) if values.len() <= MAX_COMPARED_VALUES => Ok(()),
            Some(values) => Err(bad(format!(
                "\"{key}\" has {} values; the report draws one curve per value, at most {MAX_COMPARED_VALUES}",
                values.len()
            ))),
            None => Err(bad(format!(
                "\"{key}\" is drawn from a continuous distribution; compare by a grid or choices input (the design \
                 variants, such as a valve on and off)"
            ))),
        },
    }
}

impl Campaign {
    /// Reads and checks the campaign file at `path` with the command-line `overrides`.
    pub fn load(path: &Path, overrides: Overrides) -> Result<Campaign, CampaignError> {
        let io = |source| CampaignError::Io { path: path.to_path_buf(), source };
        let bytes = input::read(path, InputKind::Campaign).map_err(io)?;
        let campaign_sha256 = sha256_hex(&bytes);
        let text = input::text(bytes).map_err(io)?;
        let spec = read_spec(&text, path)?;
        let bad =
            |key: &str, problem: String| CampaignError::Bad { path: path.to_path_buf(), key: key.into(), problem };

        check_name(path, &spec.name)?;
        let dir = path.parent().unwrap_or(Path::new("."));
        for (key, value) in [("gear", Some(&spec.gear)), ("cases_file", spec.cases_file.as_ref())] {
            if value.is_some_and(|v| v.trim().is_empty()) {
                return Err(bad(key, "is empty: give the file's path, relative to the campaign file".into()));
            }
        }
        let gear_path = dir.join(&spec.gear);
        let gear_bytes = input::read(&gear_path, InputKind::Gear).map_err(|e| {
            let fix = if e.kind() == std::io::ErrorKind::NotFound {
                "; give its path relative to the campaign file"
            } else {
                ""
            };
            bad("gear", format!("cannot read the gear file {}: {e}{fix}", gear_path.display()))
        })?;
        // The digest is of the very bytes read, so that the manifest names what ran.
        let gear_sha256 = sha256_hex(&gear_bytes);
        let template = input::text(gear_bytes)
            .map_err(|source| GearError::Io { path: gear_path.clone(), source })
            .and_then(|text| GearTemplate::parse(&text, &gear_path))
            .map_err(|source| CampaignError::Gear {
                path: path.to_path_buf(),
                key: "gear".into(),
                source: Box::new(source),
            })?;

        let sampling = match (overrides.sampling, spec.sampling.as_deref()) {
            (Some(sampling), _) => sampling,
            (None, None) => Sampling::MonteCarlo,
            (None, Some(name)) => Sampling::parse(name).ok_or_else(|| {
                let names = ["monte_carlo", "latin_hypercube", "saltelli"];
                let hint = closest(&names, name).map_or(String::new(), |c| format!("did you mean \"{c}\"? "));
                bad(
                    "sampling",
                    format!(
                        "unknown sampling \"{name}\"; {hint}use \"monte_carlo\", \"latin_hypercube\" or \"saltelli\""
                    ),
                )
            })?,
        };

        let (setters, inputs, cases, seed, source, cases_file_sha256) = match (&spec.inputs, &spec.cases_file) {
            (Some(_), Some(_)) => {
                return Err(bad("cases_file", "give either [inputs] or cases_file, not both".into()));
            }
            (None, None) => {
                return Err(bad(
                    "inputs",
                    "missing: add an [inputs] table (key = { dist = ... }) or cases_file = \"cases.csv\"".into(),
                ));
            }
            (Some(table), None) => {
                let (setters, inputs) = read_inputs(path, &template, table)?;
                let dists: Vec<Distribution> = inputs.iter().filter_map(|i| i.distribution.clone()).collect();
                let proposals: Vec<Option<Distribution>> = inputs.iter().map(|i| i.proposal.clone()).collect();
                let grid = dists
                    .iter()
                    .filter_map(|d| d.grid_values())
                    .try_fold(1u64, |n, v| n.checked_mul(v.len() as u64))
                    .ok_or_else(|| {
                        bad("inputs", "the grids make more cases than can be counted: use fewer grid values".into())
                    })?;
                let has_grid = dists.iter().any(|d| d.grid_values().is_some());
                let cases = match overrides.cases.or(spec.cases) {
                    Some(n) => n,
                    None if has_grid => grid,
                    None => {
                        return Err(bad(
                            "cases",
                            "missing: add cases = <number of cases>, such as cases = 100_000".into(),
                        ));
                    }
                };
                let what = if overrides.cases.is_some() { "--cases" } else { "cases" };
                if cases == 0 {
                    return Err(bad("cases", format!("{what} is 0: give at least one case")));
                }
                if cases % grid != 0 {
                    return Err(bad(
                        "cases",
                        format!(
                            "{what} = {cases} is not a multiple of the grid size {grid}: give {grid} x the number of repeats, or leave cases out for one pass"
                        ),
                    ));
                }
                if cases > MAX_CASES {
                    let grid = if overrides.cases.or(spec.cases).is_none() { " (one pass over the grid)" } else { "" };
                    return Err(bad(
                        "cases",
                        format!(
                            "{what} = {cases}{grid} is more than one result can hold: its statistics sort each metric \
                             of all the cases in memory, 24 bytes a case (32 with importance weights), so a campaign \
                             has at most {MAX_CASES} cases; split a larger study into campaigns with other seeds"
                        ),
                    ));
                }
                let seed = overrides.seed.or(spec.seed).ok_or_else(|| {
                    bad("seed", "missing: add seed = <a whole number>, such as seed = 20261212".into())
                })?;
                if sampling == Sampling::Saltelli {
                    check_saltelli(path, &inputs, cases, what)?;
                }
                let paired = spec.paired == Some(true);
                if let Some(problem) = paired_problem(paired, has_grid, sampling) {
                    return Err(bad("paired", problem));
                }
                let sampler = Sampler::new(dists, proposals, seed, cases, sampling, paired);
                (setters, inputs, cases, seed, Source::Sampler(Box::new(sampler)), None)
            }
            (None, Some(file)) => {
                if spec.paired == Some(true) {
                    return Err(bad(
                        "paired",
                        "a cases file fixes every case's values: there are no draws to pair".into(),
                    ));
                }
                if sampling == Sampling::Saltelli {
                    return Err(bad(
                        "sampling",
                        "a cases file fixes its cases, but a Saltelli sample (touchdown sensitivity) draws its own \
                         from the distributions of [inputs]: give [inputs] instead of cases_file"
                            .into(),
                    ));
                }
                let file_path = dir.join(file);
                let (setters, inputs, columns, places, sha) = read_cases_file(path, &file_path, &template)?;
                let rows = columns.first().map_or(0, Vec::len) as u64;
                if let Some(n) = spec.cases.filter(|&n| n != rows) {
                    return Err(bad(
                        "cases",
                        format!(
                            "is {n} but {} has {rows} row{}: remove cases or make them agree",
                            file_path.display(),
                            if rows == 1 { "" } else { "s" }
                        ),
                    ));
                }
                let cases = match overrides.cases {
                    Some(n) if n == 0 || n > rows => {
                        return Err(bad(
                            "cases",
                            format!("--cases {n}: the cases file has {rows} rows; give 1 to {rows}"),
                        ));
                    }
                    Some(n) => n,
                    None => rows,
                };
                let seed = overrides.seed.or(spec.seed).unwrap_or(0);
                (setters, inputs, cases, seed, Source::Table { path: file_path, places, columns }, Some(sha))
            }
        };

        if let Some(key) = spec.report.as_ref().and_then(|r| r.compare_by.as_ref()) {
            check_compare_by(path, key, &inputs)?;
        }
        let regulation = spec.regulation.as_ref().map(|v| read_regulation(path, v)).transpose()?;
        let fatigue = spec.fatigue.as_ref().map(|v| read_fatigue(path, v)).transpose()?;
        let compare_by = spec.report.as_ref().and_then(|r| r.compare_by.clone());
        let solver = spec.solver.as_ref().map(|v| read_solver(path, v)).transpose()?.unwrap_or_default();
        let at_rest = template.file().gear.ground.static_start;
        if template.file().landing.sink_rate_mps.is_none() && !at_rest && !setters.iter().any(Setter::sets_sink_rate) {
            return Err(bad(
                "inputs",
                format!(
                    "no sink rate: add sink_rate_mps = {{ dist = ... }} to [inputs], or a sink rate to [landing] of {}",
                    gear_path.display()
                ),
            ));
        }

        let campaign_toml = match (overrides.cases, overrides.seed, overrides.sampling) {
            (None, None, None) => text.clone(),
            (c, s, m) => {
                let mut t = text.clone();
                t += "\n# overrides:";
                if let Some(c) = c {
                    t += &format!(" --cases {c}");
                }
                if let Some(s) = s {
                    t += &format!(" --seed {s}");
                }
                if let Some(m) = m {
                    t += &format!(" sampling = \"{}\"", m.as_str());
                }
                t += "\n";
                t
            }
        };
        let campaign = Campaign {
            name: spec.name,
            description: spec.description,
            path: path.to_path_buf(),
            gear_path,
            campaign_sha256,
            gear_sha256,
            cases_file_sha256,
            campaign_toml,
            cases,
            seed,
            sampling,
            inputs,
            regulation,
            fatigue,
            compare_by,
            solver,
            template,
            setters,
            source,
        };
        campaign.check_ranges()?;
        campaign.check_lift()?;
        Ok(campaign)
    }

    /// The indices of the scattered inputs (those not fixed), in sorted key order: the columns
    /// of a Saltelli sample's matrices (`sampling::saltelli_place`).
    pub fn scattered(&self) -> Vec<usize> {
        match &self.source {
            Source::Sampler(s) => s.scattered().to_vec(),
            Source::Table { .. } => Vec::new(),
        }
    }

    /// The input that sets gear parameter or landing condition `parameter`, if any.
    fn input_of(&self, parameter: &str) -> Option<usize> {
        self.setters.iter().position(|s| s.parameter() == parameter)
    }

    /// The lowest and highest value input `j` takes, in its unit.
    fn input_range(&self, j: usize) -> (f64, f64) {
        match (&self.source, &self.inputs[j].distribution) {
            (Source::Table { columns, .. }, _) => columns[j]
                .iter()
                .take(self.cases as usize)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x))),
            // Importance-sampled values come from the proposal.
            (_, Some(d)) => self.inputs[j].proposal.as_ref().unwrap_or(d).range(),
            (_, None) => unreachable!("a sampled input has a distribution"),
        }
    }

    /// The lift / weight of every case lies within what the `[regulation]` kind allows.
    fn check_lift(&self) -> Result<(), CampaignError> {
        let Some(reg) = &self.regulation else { return Ok(()) };
        let (lo, hi, rule) = reg.kind.lift_range();
        let kind = reg.kind.as_str();
        let (key, from, (min, max)) = match self.input_of("landing.lift_factor") {
            Some(j) if matches!(self.source, Source::Table { .. }) => (
                "cases_file".to_string(),
                format!("column \"{}\" of the cases file", self.inputs[j].key),
                self.input_range(j),
            ),
            Some(j) => (format!("inputs.\"{}\"", self.inputs[j].key), "the input".to_string(), self.input_range(j)),
            None => {
                let l = self.template.landing().lift_factor;
                let from = format!("the lift_factor of {} ([landing], or the default 1.0)", self.gear_path.display());
                ("regulation.kind".to_string(), from, (l, l))
            }
        };
        if min >= lo && max <= hi {
            return Ok(());
        }
        let shown = if min == max { format!("is {min}") } else { format!("ranges from {min} to {max}") };
        let allowed = if lo == hi { format!("exactly {hi}") } else { format!("from {lo} to {hi}") };
        let fix = if lo == hi {
            format!("lift_factor = {{ dist = \"fixed\", value = {hi} }}")
        } else {
            format!("lift_factor values within [{lo}, {hi}]")
        };
        Err(CampaignError::Bad {
            path: self.path.clone(),
            key,
            problem: format!(
                "lift / weight {shown} in {from}, but [regulation] kind = \"{kind}\" allows {allowed} ({rule}): give \
                 {fix} in [inputs]"
            ),
        })
    }

    /// What `fatigue.json` is computed with, if the campaign has a `[fatigue]` table: the table
    /// and the `[report] compare_by` input that groups the cases.
    pub fn fatigue_criteria(&self) -> Option<FatigueCriteria> {
        Some(FatigueCriteria { fatigue: self.fatigue?, compare_by: self.compare_by.clone(), columns: None })
    }

    /// What `compliance.json` is computed with, if the campaign has a `[regulation]`: the rule,
    /// the gear's design values, and where each case's landing parameters are (an input column,
    /// or the gear file's value).
    pub fn compliance_criteria(&self) -> Option<Criteria> {
        let reg = self.regulation.clone()?;
        let file = self.template.file();
        let (gear, landing) = (&file.gear, self.template.landing());
        let value = |parameter: &str, fixed: f64| match self.input_of(parameter) {
            Some(j) => CaseValue::Column { column: self.inputs[j].key.clone(), to_si: self.setters[j].to_si(1.0) },
            None => CaseValue::Fixed(fixed),
        };
        Some(Criteria {
            regulation: reg,
            gear: self.gear_path.display().to_string(),
            load_factor: file.design.load_factor.metric().to_string(),
            limit_load_factor: file.design.limit_load_factor,
            ultimate_ground_force_n: file.design.ultimate_ground_force_n,
            wing_loading_pa: file.design.wing_loading_pa,
            sink_rate_mps: value("landing.sink_rate", landing.sink_rate_mps),
            lift_factor: value("landing.lift_factor", landing.lift_factor),
            upper_mass_kg: value("mass.upper", gear.mass.upper_kg),
            lower_mass_kg: value("mass.lower", gear.mass.lower_kg),
            stroke_limit_m: value("strut.max_stroke", gear.strut.max_stroke_m),
            inclination_rad: value("strut.inclination", gear.strut.inclination_rad),
        })
    }

    /// The values each input can be drawn at (from its proposal, if it has one).
    fn spans(&self) -> Vec<Span> {
        self.inputs
            .iter()
            .filter_map(|i| i.proposal.as_ref().or(i.distribution.as_ref()))
            .map(|d| match d.discrete_values() {
                Some(values) => Span::Values(values),
                None => {
                    let (lo, hi) = d.range();
                    Span::Range(lo, hi)
                }
            })
            .collect()
    }

    /// Whether the cases carry importance-sampling weights (some input has a proposal).
    pub fn weighted(&self) -> bool {
        self.inputs.iter().any(|i| i.proposal.is_some())
    }

    /// The files this campaign reads: the campaign file, the gear file and the cases file.
    pub fn input_files(&self) -> Vec<&Path> {
        let mut files = vec![self.path.as_path(), self.gear_path.as_path()];
        if let Source::Table { path, .. } = &self.source {
            files.push(path);
        }
        files
    }

    /// The value columns of `cases.parquet` before `status`, (name, unit): the inputs, then
    /// `weight` when the cases are importance-sampled.
    pub fn value_columns(&self) -> Vec<(String, &'static str)> {
        let mut columns: Vec<(String, &str)> = self.inputs.iter().map(|i| (i.key.clone(), i.unit)).collect();
        if self.weighted() {
            columns.push((WEIGHT_COLUMN.to_string(), "1"));
        }
        columns
    }

    /// Every case is a valid gear: each row of a cases file, or every value the distributions
    /// can take (`GearTemplate::check_spans`, exact for any number of inputs).
    fn check_ranges(&self) -> Result<(), CampaignError> {
        if let Source::Table { path, places, columns } = &self.source {
            // The rows lie in the box of their columns' ranges: where every gear of the box is
            // valid (the exact check of spans), so is every row. Only where the box holds an
            // invalid gear (which need not be a row) is each row read, to name the first that is.
            let bounds = columns.iter().map(|c| {
                let (lo, hi) = c.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)));
                Span::Range(lo, hi)
            });
            if self.template.check_spans(&self.setters, &bounds.collect::<Vec<_>>()).is_ok() {
                return Ok(());
            }
            let n_in = self.inputs.len();
            return (0..self.cases).into_par_iter().try_for_each(|case| {
                let mut row = vec![0.0; n_in];
                self.draw(case, &mut row);
                self.template.apply_exact(&self.setters, &row).map(|_| ()).map_err(|e| CampaignError::CasesFile {
                    path: path.clone(),
                    problem: format!("{}: the gear reader says: {e}; correct the row", places.describe(case as usize)),
                })
            });
        }
        let spans = self.spans();
        let bad = |problem| CampaignError::Bad { path: self.path.clone(), key: "inputs".into(), problem };
        self.template.check_spans(&self.setters, &spans).map_err(|e| match e {
            SpanError::Invalid { values, error } => {
                let show = |j: usize| format!("{} = {}", self.inputs[j].key, values[j]);
                let (moved, low): (Vec<usize>, Vec<usize>) =
                    (0..values.len()).partition(|&j| values[j] != spans[j].lowest());
                let low = low.into_iter().map(show).collect::<Vec<_>>().join(", ");
                let at = match (moved.is_empty(), low.is_empty()) {
                    (true, _) => format!("every input at its lowest ({low})"),
                    (false, true) => moved.into_iter().map(show).collect::<Vec<_>>().join(", "),
                    (false, false) => format!(
                        "{} (each other input at its lowest: {low})",
                        moved.into_iter().map(show).collect::<Vec<_>>().join(", ")
                    ),
                };
                bad(format!(
                    "some cases would be invalid gears: at {at} the gear reader says: {error}; narrow the ranges or \
                     truncate them with min/max"
                ))
            }
            SpanError::TooMany { keys } => bad(format!(
                "{} make more than {MAX_READINGS} combinations of values where the tire's segments meet, each of \
                 which is checked (a choices or grid exponent or slope on both sides of a neighbouring segment's \
                 is checked value by value): give these inputs fewer values",
                keys.join(", ")
            )),
        })
    }

    /// Writes case `case`'s input values into `out` (one per input, in the inputs' units, then
    /// its weight when the cases are importance-sampled): `out` holds one value per entry of
    /// `value_columns`.
    pub fn draw(&self, case: u64, out: &mut [f64]) {
        match &self.source {
            Source::Sampler(s) => s.draw(case, out),
            Source::Table { columns, .. } => {
                for (o, c) in out.iter_mut().zip(columns) {
                    *o = c[case as usize];
                }
            }
        }
    }

    /// The case to integrate for input values `values` (from `draw`).
    pub fn case_input(&self, case: u64, values: &[f64]) -> Result<CaseInput, CampaignError> {
        let (mut gear, landing) = self
            .template
            .apply(&self.setters, values)
            .map_err(|source| CampaignError::Case { case_id: case, source: Box::new(source) })?;
        self.draw_runway(case, &mut gear);
        Ok(CaseInput { gear, landing })
    }

    /// The case through the gear reader, as `touchdown case --set KEY=VALUE` gives it.
    pub fn case_input_exact(&self, case: u64, values: &[f64]) -> Result<CaseInput, CampaignError> {
        let (mut gear, landing) = self
            .template
            .apply_exact(&self.setters, values)
            .map_err(|source| CampaignError::Case { case_id: case, source: Box::new(source) })?;
        self.draw_runway(case, &mut gear);
        Ok(CaseInput { gear, landing })
    }

    /// A random runway's phases. A case's come from its own stream, after its inputs' words. In
    /// a Saltelli sample they come from its row's stream after the inputs' two words each: A's
    /// phases for A and every AB_i, then B's for B, so that f(A) and f(AB_i) differ in the i-th
    /// input alone and the runway stays out of every input's index.
    fn draw_runway(&self, case: u64, gear: &mut GearParams) {
        let g = &mut gear.ground;
        if self.sampling != Sampling::Saltelli {
            let stream = match &self.source {
                Source::Sampler(s) => s.stream(case),
                Source::Table { .. } => case,
            };
            return crate::gear::draw_phases(g, self.seed, stream, self.inputs.len());
        }
        let (matrix, row) = saltelli_place(case, self.scattered().len());
        let a_phases = 2 * self.inputs.len();
        let skip = if matrix == 1 { a_phases + (g.wave_len - g.random_waves_from) } else { a_phases };
        crate::gear::draw_phases(g, self.seed, row, skip);
    }
}

/// A campaign's `name` names its output folder `output/<name>/`: one that starts with a letter
/// or digit cannot be "." or "..", so the folder stays inside `output/`.
pub(super) fn check_name(path: &Path, name: &str) -> Result<(), CampaignError> {
    if !name.starts_with(|c: char| c.is_ascii_alphanumeric())
        || !name.chars().all(|c| c.is_ascii_alphanumeric() || "._-".contains(c))
    {
        return Err(CampaignError::Bad {
            path: path.to_path_buf(),
            key: "name".into(),
            problem: format!(
                "\"{name}\" is not a usable name: use letters, digits, '.', '_' and '-', starting with a letter or digit (it names the output folder)"
            ),
        });
    }
    Ok(())
}

/// A TOML syntax error of the campaign file `path` (text `text`), at its line and column.
pub(crate) fn syntax_error(text: &str, path: &Path, e: &toml::de::Error) -> CampaignError {
    let mut offset = e.span().map_or(0, |s| s.start.min(text.len()));
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    CampaignError::Syntax {
        path: path.to_path_buf(),
        line: before.matches('\n').count() + 1,
        column: before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1,
        message: toml_problem(e, text),
    }
}

/// A Saltelli sample needs scattered inputs, none of them a grid or importance-sampled, and
/// `cases` (`what`: `cases` or `--cases`) a whole number of rows of k + 2 cases.
/// Why `paired = true` cannot be (None where it can, or is false): it pairs the points of a
/// grid, and a Saltelli sample's rows are paired by their own rule.
pub(super) fn paired_problem(paired: bool, has_grid: bool, sampling: Sampling) -> Option<String> {
    match (paired, has_grid, sampling) {
        (false, _, _) => None,
        (true, _, Sampling::Saltelli) => {
            Some("a Saltelli sample (touchdown sensitivity) pairs its own matrices' rows: leave paired out".into())
        }
        (true, false, _) => Some(
            "pairs the points of a grid, and no input is a grid: give the variants to compare as a grid (such as \
             \"strut.active_control.enabled\" = { dist = \"grid\", values = [0, 1] })"
                .into(),
        ),
        (true, true, _) => None,
    }
}

fn check_saltelli(path: &Path, inputs: &[Input], cases: u64, what: &str) -> Result<(), CampaignError> {
    let bad = |key: String, problem: String| CampaignError::Bad { path: path.to_path_buf(), key, problem };
    for input in inputs {
        let key = format!("inputs.\"{}\"", input.key);
        if input.distribution.as_ref().is_some_and(|d| d.grid_values().is_some()) {
            return Err(bad(
                key,
                "is a grid, but a Saltelli sample draws every input from its distribution: give it as choices \
                 (values = [...]) to scatter it, or fixed"
                    .into(),
            ));
        }
        if input.proposal.is_some() {
            return Err(bad(
                key,
                "has a proposal, but the Sobol indices are estimated from the inputs' own distributions: remove \
                 the proposal"
                    .into(),
            ));
        }
    }
    let k = inputs.iter().filter(|i| !matches!(i.distribution, Some(Distribution::Fixed(_)))).count() as u64;
    if k == 0 {
        return Err(bad("inputs".into(), "has no scattered input: a sensitivity analysis needs at least one".into()));
    }
    if cases % (k + 2) != 0 {
        return Err(bad(
            "cases".into(),
            format!(
                "{what} = {cases} is not a multiple of k + 2 = {} (the matrices A, B and one per scattered input): \
                 give {} x the number of base samples",
                k + 2,
                k + 2
            ),
        ));
    }
    Ok(())
}

/// The TOML, with unknown top-level keys reported with a hint before serde reads the rest.
fn read_spec(text: &str, path: &Path) -> Result<CampaignSpec, CampaignError> {
    let syntax = |e: toml::de::Error| syntax_error(text, path, &e);
    let table: toml::Table = text.parse().map_err(syntax)?;
    if table.contains_key("airplane") {
        let problem = if table.contains_key("gear") {
            "give either gear (a gear campaign) or airplane (an airplane campaign), not both"
        } else {
            "names an airplane: an airplane campaign runs with touchdown run (and touchdown bench), and this command \
             takes a gear campaign (gear = \"gears/...toml\")"
        };
        return Err(CampaignError::Bad { path: path.to_path_buf(), key: "airplane".into(), problem: problem.into() });
    }
    for key in table.keys() {
        if !KEYS.contains(&key.as_str()) {
            let solver_key = SOLVER_KEYS.iter().any(|k| k.forms().contains(key));
            let problem = match closest(&KEYS, key) {
                _ if solver_key => {
                    format!("unknown key; a solver option goes in the [solver] table: [solver] {key} = ...")
                }
                Some(c) => format!("unknown key; did you mean \"{c}\"?"),
                None if key.contains('.') || key.ends_with("_mps") || key.ends_with("_kg") => {
                    "unknown key; input keys go in the [inputs] table".to_string()
                }
                None => format!("unknown key; a campaign file has {}", KEYS.join(", ")),
            };
            return Err(CampaignError::Bad { path: path.to_path_buf(), key: key.clone(), problem });
        }
    }
    for (key, value) in &table {
        if let Some(problem) = type_problem(key, value) {
            return Err(CampaignError::Bad { path: path.to_path_buf(), key: key.clone(), problem });
        }
    }
    for key in ["name", "gear"] {
        if !table.contains_key(key) {
            let example = if key == "name" { "name = \"my-campaign\"" } else { "gear = \"gears/naca1154.toml\"" };
            return Err(CampaignError::Bad {
                path: path.to_path_buf(),
                key: key.into(),
                problem: format!("missing required key: add {example}"),
            });
        }
    }
    toml::from_str(text).map_err(syntax)
}

/// What is wrong with the type of top-level `value` under `key`, if anything. Checked here so
/// that serde's "invalid type" never reaches the user as a syntax error.
pub(super) fn type_problem(key: &str, value: &toml::Value) -> Option<String> {
    use toml::Value;
    let shown = show(value);
    match (key, value) {
        ("cases" | "seed", Value::Integer(i)) if *i >= 0 => None,
        ("cases", _) => Some(format!("expected a whole number of cases >= 0, such as cases = 100_000, got {shown}")),
        ("seed", _) => Some(format!("expected a whole number >= 0, such as seed = 20261212, got {shown}")),
        ("inputs", Value::Table(_)) => None,
        ("inputs", _) => Some(format!("expected a table [inputs] of key = {{ dist = ... }}, got {shown}")),
        ("regulation", Value::Table(_)) => None,
        ("regulation", _) => Some(format!("expected a table [regulation] with rule, tag and kind, got {shown}")),
        ("fatigue", Value::Table(_)) => None,
        ("fatigue", _) => Some(format!(
            "expected a table [fatigue] with reference_stress, reference_wing_force, sn_exponent and sn_coefficient, got {shown}"
        )),
        // `solver::read_solver` says what the table holds.
        ("solver", _) => None,
        ("report", Value::Table(t)) => match t.iter().find(|(k, _)| k.as_str() != "compare_by") {
            Some((k, _)) => Some(format!("unknown key {k}: [report] holds compare_by = \"<an input>\"")),
            None if t.get("compare_by").is_some_and(|v| !v.is_str()) => Some(
                "compare_by: expected the name of an input in quotes, such as compare_by = \"strut.band_pass.locked\""
                    .into(),
            ),
            None => None,
        },
        ("report", _) => Some(format!("expected a table [report] with compare_by = \"<an input>\", got {shown}")),
        ("paired", Value::Boolean(_)) => None,
        ("paired", _) => Some(format!("expected true or false, got {shown}")),
        ("runway", Value::Table(_)) => None,
        ("runway", _) => Some(format!("expected a table [runway] with an airplane file's [runway] keys, got {shown}")),
        (_, Value::String(_)) => None,
        _ => Some(format!("expected a string in quotes, got {shown}")),
    }
}

/// Setters and inputs of `[inputs]`, in sorted key order.
fn read_inputs(
    path: &Path,
    template: &GearTemplate,
    table: &BTreeMap<String, toml::Value>,
) -> Result<(Vec<Setter>, Vec<Input>), CampaignError> {
    if table.is_empty() {
        return Err(CampaignError::Bad {
            path: path.to_path_buf(),
            key: "inputs".into(),
            problem: "is empty: give at least one input, such as sink_rate_mps = { dist = \"uniform\", min = 1.0, max = 3.5 }".into(),
        });
    }
    let mut setters = Vec::new();
    let mut inputs = Vec::new();
    let mut seen: HashMap<String, String> = HashMap::new();
    for (key, value) in table {
        let setter = setter(path, template, key, &mut seen)?;
        let (distribution, proposal) = Distribution::parse(path, &setter, value, Some(template.file()))?;
        inputs.push(Input { key: key.clone(), unit: setter.unit(), distribution: Some(distribution), proposal });
        setters.push(setter);
    }
    Ok((setters, inputs))
}

/// The setter of input `key`; two keys for one parameter are an error.
fn setter(
    path: &Path,
    template: &GearTemplate,
    key: &str,
    seen: &mut HashMap<String, String>,
) -> Result<Setter, CampaignError> {
    let input_key = format!("inputs.\"{key}\"");
    if key.is_empty() {
        let problem = "is an empty key: name the input by a gear key or landing condition, such as sink_rate_mps";
        return Err(CampaignError::Bad { path: path.to_path_buf(), key: input_key, problem: problem.into() });
    }
    let s = template.setter(key).map_err(|source| CampaignError::Gear {
        path: path.to_path_buf(),
        key: input_key.clone(),
        source: Box::new(source),
    })?;
    if let Some(other) = seen.insert(s.parameter().to_string(), key.to_string()) {
        return Err(CampaignError::Bad {
            path: path.to_path_buf(),
            key: input_key,
            problem: format!("sets {} like \"{other}\" does: keep one of them", s.parameter()),
        });
    }
    Ok(s)
}

/// The setters, inputs and value columns of a cases file, where its rows are, and its SHA-256.
type CasesColumns = (Vec<Setter>, Vec<Input>, Vec<Vec<f64>>, RowPlaces, String);

/// Setters, inputs and value columns of a cases file, in sorted key order.
fn read_cases_file(path: &Path, file_path: &Path, template: &GearTemplate) -> Result<CasesColumns, CampaignError> {
    let table = CasesTable::read(file_path)?;
    let mut order: Vec<usize> = (0..table.names.len()).collect();
    order.sort_by(|&a, &b| table.names[a].cmp(&table.names[b]));
    let (mut setters, mut inputs, mut columns) = (Vec::new(), Vec::new(), Vec::new());
    let mut seen = HashMap::new();
    let in_header = |name: &str, problem: String| CampaignError::CasesFile {
        path: file_path.to_path_buf(),
        problem: format!("column \"{name}\" of the header: {problem}"),
    };
    for i in order {
        let name = &table.names[i];
        if name == "case_id" {
            table.check_case_ids(file_path, i)?;
            continue;
        }
        if name.is_empty() {
            let problem =
                format!("column {} has no name: head each column with an input key, such as sink_rate_mps", i + 1);
            return Err(CampaignError::CasesFile { path: file_path.to_path_buf(), problem });
        }
        // Name the cases file and its column, not the campaign's [inputs], which it has none of.
        let s = setter(path, template, name, &mut seen).map_err(|e| match e {
            CampaignError::Gear { source, .. } => in_header(name, source.to_string()),
            CampaignError::Bad { problem, .. } => in_header(name, problem),
            other => other,
        })?;
        let rule = ColumnRule { takes_units: s.takes_units(), dimension: s.dimension() };
        columns.push(table.column(file_path, i, &rule)?);
        inputs.push(Input { key: name.clone(), unit: s.unit(), distribution: None, proposal: None });
        setters.push(s);
    }
    if setters.is_empty() {
        return Err(CampaignError::CasesFile {
            path: file_path.to_path_buf(),
            problem: "has no input columns: give one column per input key, such as sink_rate_mps".into(),
        });
    }
    Ok((setters, inputs, columns, table.places, table.sha256))
}
