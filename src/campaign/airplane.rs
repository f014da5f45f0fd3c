//! An airplane campaign file read and checked (docs/reference.md, Airplane campaigns): it names
//! an airplane file instead of a gear file, optionally a certification preset that sets the base
//! landing, and scatters the landing's inputs (`airframe::inputs`) with the distributions of a
//! gear campaign.
//!
//! Everything that can be wrong is found here, before any case runs: every value an input can
//! take lies within what the airplane file and `touchdown airplane` accept, and the airframe
//! can be built at the corners of the mass and c.g. ranges.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use toml::Value;

use super::distributions::{Distribution, InputKey, closest, show};
use super::error::CampaignError;
use super::fatigue::read_airplane_fatigue;
use super::plan::{
    Input, MAX_CASES, WEIGHT_COLUMN, check_compare_by, check_name, paired_problem, syntax_error, type_problem,
};
use super::sampling::{Sampler, Sampling};
use super::solver::read_solver;
use crate::airframe::inputs::{self, Landing, LandingInput};
use crate::airframe::preset::{self, PRESETS, Preset, Setting, Weight};
use crate::airframe::{AirframeOptions, Airplane, load_airplane, replace_runway};
use crate::input::{self as file_input, InputKind};
use crate::output::digest::sha256_hex;
use crate::output::fatigue::{FatigueColumns, FatigueCriteria};

/// Top-level keys of an airplane campaign.
pub const AIRPLANE_KEYS: [&str; 14] = [
    "name",
    "description",
    "airplane",
    "condition",
    "weight",
    "runway",
    "cases",
    "seed",
    "sampling",
    "paired",
    "inputs",
    "solver",
    "report",
    "fatigue",
];

/// Keys of `[solver]` that the airframe's landing takes (its `AirframeOptions`).
const SOLVER_FORMS: [&str; 4] = ["rtol", "max_time", "max_time_s", "max_steps"];

/// Whether the campaign file `text` names an airplane (then `touchdown run` runs it as an
/// airplane campaign). Text that is no TOML table is left to the campaign reader to refuse.
pub fn names_airplane(text: &str) -> bool {
    text.parse::<toml::Table>().is_ok_and(|t| t.contains_key("airplane"))
}

/// The loads an airplane campaign's `[fatigue]` may take, each with its gear's stroke column:
/// each gear's peak strut and vertical forces, and a wing mode's bending force.
fn fatigue_loads(a: &Airplane) -> Vec<FatigueColumns> {
    let mut loads = Vec::new();
    for m in &a.mounts {
        let stroke = format!("{}_max_stroke_m", m.name);
        let mut suffixes = vec!["peak_strut_force_n", "peak_vertical_force_n"];
        if m.gear.wing.is_some() {
            suffixes.push("peak_wing_force_n");
        }
        for suffix in suffixes {
            loads.push(FatigueColumns { load: format!("{}_{suffix}", m.name), stroke: stroke.clone() });
        }
    }
    loads
}

/// An airplane campaign, checked and ready to run.
#[derive(Clone, Debug)]
pub struct AirplaneCampaign {
    /// `name`.
    pub name: String,
    /// `description`, if given.
    pub description: Option<String>,
    /// The campaign file.
    pub path: PathBuf,
    /// The airplane file (resolved against the campaign file's folder).
    pub airplane_path: PathBuf,
    /// SHA-256 of the campaign file's bytes, hex.
    pub campaign_sha256: String,
    /// SHA-256 of the airplane file's bytes, hex.
    pub airplane_sha256: String,
    /// Each gear's name, gear file and the SHA-256 of its bytes, in the airplane file's order.
    pub gear_files: Vec<(String, PathBuf, String)>,
    /// The campaign file's text, with the overrides noted at its end.
    pub campaign_toml: String,
    /// Number of cases (after `--cases`).
    pub cases: u64,
    /// Master seed (after `--seed`).
    pub seed: u64,
    /// How the uniform numbers are spread.
    pub sampling: Sampling,
    /// The inputs, in sorted key order (the order of draws and of the output columns).
    pub inputs: Vec<Input>,
    /// `condition`, if given: the preset that set the base landing.
    pub condition: Option<Preset>,
    /// The design weight of the preset (`weight`).
    pub weight: Weight,
    /// The values the preset set, with their origins (empty without a condition).
    pub settings: Vec<Setting>,
    /// The options every landing is integrated with.
    pub options: AirframeOptions,
    /// The airplane with the preset applied: every case starts from it.
    pub base: Airplane,
    /// What `fatigue.json` is computed with, if the campaign has a `[fatigue]`.
    pub fatigue: Option<FatigueCriteria>,
    landing: Vec<LandingInput>,
    sampler: Sampler,
}

impl AirplaneCampaign {
    /// Reads and checks the airplane campaign file at `path`, with `--cases` and `--seed`.
    pub fn load(path: &Path, cases: Option<u64>, seed: Option<u64>) -> Result<AirplaneCampaign, CampaignError> {
        let io = |source| CampaignError::Io { path: path.to_path_buf(), source };
        let bytes = file_input::read(path, InputKind::Campaign).map_err(io)?;
        let campaign_sha256 = sha256_hex(&bytes);
        let text = file_input::text(bytes).map_err(io)?;
        let bad =
            |key: &str, problem: String| CampaignError::Bad { path: path.to_path_buf(), key: key.into(), problem };
        let table: toml::Table = text.parse().map_err(|e| syntax_error(&text, path, &e))?;
        for (key, value) in &table {
            if !AIRPLANE_KEYS.contains(&key.as_str()) {
                let problem = match key.as_str() {
                    "gear" => "give either gear (a gear campaign) or airplane (an airplane campaign), not both".into(),
                    "cases_file" | "regulation" => format!(
                        "is a key of a gear campaign, which an airplane campaign does not take (its compliance is \
                         the airplane file's [[design]], written to design.json); an airplane campaign has {}",
                        AIRPLANE_KEYS.join(", ")
                    ),
                    _ => match closest(&AIRPLANE_KEYS, key) {
                        Some(c) => format!("unknown key; did you mean \"{c}\"?"),
                        None => format!("unknown key; an airplane campaign has {}", AIRPLANE_KEYS.join(", ")),
                    },
                };
                return Err(bad(key, problem));
            }
            let problem = match (key.as_str(), value) {
                ("airplane" | "condition" | "weight", Value::String(_)) => None,
                ("airplane" | "condition" | "weight", v) => {
                    Some(format!("expected a string in quotes, got {}", show(v)))
                }
                ("fatigue", v) if !v.is_table() => Some(format!(
                    "expected a table [fatigue] with load, reference_stress, reference_wing_force, sn_exponent and \
                     sn_coefficient, got {}",
                    show(v)
                )),
                _ => type_problem(key, value),
            };
            if let Some(problem) = problem {
                return Err(bad(key, problem));
            }
        }
        let text_of = |key: &str| table.get(key).and_then(Value::as_str).map(str::to_string);
        let name =
            text_of("name").ok_or_else(|| bad("name", "missing required key: add name = \"my-campaign\"".into()))?;
        check_name(path, &name)?;
        let file = text_of("airplane").expect("checked by names_airplane and the type check");
        if file.trim().is_empty() {
            return Err(bad(
                "airplane",
                "is empty: give the airplane file's path, relative to the campaign file".into(),
            ));
        }
        let airplane_path = path.parent().unwrap_or(Path::new(".")).join(&file);
        let airplane_bytes = file_input::read(&airplane_path, InputKind::Gear)
            .map_err(|e| bad("airplane", format!("cannot read the airplane file {}: {e}", airplane_path.display())))?;
        let airplane_sha256 = sha256_hex(&airplane_bytes);
        let mut base = load_airplane(&airplane_path).map_err(|e| bad("airplane", e.to_string()))?;
        // The campaign's runway replaces the airplane file's before anything reads the profile.
        if let Some(Value::Table(runway)) = table.get("runway") {
            replace_runway(&mut base, path, runway).map_err(|e| CampaignError::Table(Box::new(e)))?;
        }
        let mut gear_files = Vec::new();
        for m in &base.mounts {
            let bytes = std::fs::read(&m.gear_path)
                .map_err(|e| bad("airplane", format!("cannot read the gear file {}: {e}", m.gear_path.display())))?;
            gear_files.push((m.name.clone(), m.gear_path.clone(), sha256_hex(&bytes)));
        }

        let condition = text_of("condition")
            .map(|c| {
                Preset::parse(&c).map_err(|_| {
                    let names: Vec<&str> = PRESETS.iter().map(|p| p.1).collect();
                    let hint = closest(&names, &c).map_or(String::new(), |n| format!("did you mean \"{n}\"? "));
                    bad("condition", format!("no preset \"{c}\"; {hint}the presets are {}", names.join(", ")))
                })
            })
            .transpose()?;
        let weight = match (text_of("weight").as_deref(), condition) {
            (None, _) => Weight::Landing,
            (Some(_), None) => {
                return Err(bad("weight", "only with condition (it picks the preset's design weight)".into()));
            }
            (Some("landing"), Some(_)) => Weight::Landing,
            (Some("takeoff"), Some(_)) => Weight::Takeoff,
            (Some(w), Some(_)) => {
                return Err(bad("weight", format!("unknown weight \"{w}\"; use \"landing\" or \"takeoff\"")));
            }
        };
        let settings = match condition {
            Some(p) => preset::apply(&mut base, p, weight).map_err(|source| CampaignError::Gear {
                path: path.to_path_buf(),
                key: "condition".into(),
                source: Box::new(source),
            })?,
            None => Vec::new(),
        };

        let sampling = match text_of("sampling").as_deref() {
            None => Sampling::MonteCarlo,
            Some("saltelli") => {
                return Err(bad(
                    "sampling",
                    "a Saltelli sample is touchdown sensitivity's, which takes gear campaigns: use \"monte_carlo\" or \
                     \"latin_hypercube\""
                        .into(),
                ));
            }
            Some(s) => Sampling::parse(s).ok_or_else(|| {
                bad("sampling", format!("unknown sampling \"{s}\"; use \"monte_carlo\" or \"latin_hypercube\""))
            })?,
        };
        let Some(Value::Table(entries)) = table.get("inputs") else {
            return Err(bad(
                "inputs",
                "missing: add an [inputs] table of landing inputs, such as sink_rate_mps = { dist = \"uniform\", min = 1.5, max = 3.05 }"
                    .into(),
            ));
        };
        if entries.is_empty() {
            return Err(bad("inputs", "is empty: give at least one landing input, such as sink_rate_mps".into()));
        }
        let (mut landing, mut ins) = (Vec::new(), Vec::new());
        let mut seen: BTreeMap<&str, String> = BTreeMap::new();
        let mut sorted: Vec<(&String, &Value)> = entries.iter().collect();
        sorted.sort_by(|a, b| a.0.cmp(b.0));
        for (key, value) in sorted {
            let input_key = format!("inputs.\"{key}\"");
            let li = LandingInput::of(key).ok_or_else(|| {
                let names = inputs::keys();
                let hint = closest(&names, key).map_or(String::new(), |c| format!("did you mean \"{c}\"? "));
                let what = if key.contains('.') || key.starts_with("mass.") {
                    "is a gear file's key, which an airplane campaign cannot scatter (its gears are the airplane \
                     file's): scatter the landing"
                        .to_string()
                } else {
                    "is no landing input of the airframe".to_string()
                };
                CampaignError::Bad {
                    path: path.to_path_buf(),
                    key: input_key.clone(),
                    problem: format!("{what}; {hint}an airplane campaign scatters {}", names.join(", ")),
                }
            })?;
            if let Some(other) = seen.insert(li.parameter(), key.clone()) {
                return Err(bad(
                    &input_key,
                    format!("sets {} like \"{other}\" does: keep one of them", li.parameter()),
                ));
            }
            let (distribution, proposal) = Distribution::parse(path, &li, value, None)?;
            let (lo, hi) = proposal.as_ref().unwrap_or(&distribution).range();
            // The extreme draws: every distribution is monotone in its uniform number, and the
            // rules are intervals, but a switch's, whose every value is checked.
            let draws = match (li.is_switch(), distribution.discrete_values()) {
                (false, _) => vec![lo, hi],
                (true, Some(values)) if proposal.is_none() => values,
                (true, _) => {
                    return Err(bad(
                        &input_key,
                        format!("switches {}: give it as a grid, choices or a fixed value of 0 and 1", li.parameter()),
                    ));
                }
            };
            for v in draws {
                if let Err(rule) = li.allows(&base, li.to_si(v)) {
                    return Err(bad(
                        &input_key,
                        format!(
                            "takes values from {lo} to {hi} {}, but the {} {rule}: narrow or truncate it",
                            li.unit(),
                            li.parameter()
                        ),
                    ));
                }
            }
            ins.push(Input { key: key.clone(), unit: li.unit(), distribution: Some(distribution), proposal });
            landing.push(li);
        }
        let compare_by = table.get("report").and_then(|r| r.get("compare_by")).and_then(Value::as_str);
        if let Some(key) = compare_by {
            check_compare_by(path, key, &ins)?;
        }
        let fatigue = match table.get("fatigue") {
            Some(v) => {
                let (fatigue, columns) = read_airplane_fatigue(path, v, &fatigue_loads(&base))?;
                let compare_by = compare_by.map(str::to_string);
                Some(FatigueCriteria { fatigue, compare_by, columns: Some(columns) })
            }
            None => None,
        };

        let cases = match cases.or(table.get("cases").and_then(Value::as_integer).map(|c| c as u64)) {
            Some(0) => return Err(bad("cases", "is 0: give at least one case".into())),
            Some(n) if n > MAX_CASES => {
                return Err(bad("cases", format!("{n} is more than a campaign holds ({})", MAX_CASES)));
            }
            Some(n) => n,
            None => return Err(bad("cases", "missing: add cases = <number of cases>, such as cases = 10_000".into())),
        };
        let seed = seed
            .or(table.get("seed").and_then(Value::as_integer).map(|s| s as u64))
            .ok_or_else(|| bad("seed", "missing: add seed = <a whole number>, such as seed = 20261224".into()))?;
        let mut options =
            AirframeOptions { end_at_top_out: condition == Some(Preset::Rebound), ..AirframeOptions::default() };
        if let Some(v) = table.get("solver") {
            let read = read_solver(path, v)?;
            let t = v.as_table().expect("read_solver refuses a solver that is no table");
            for key in t.keys() {
                if !SOLVER_FORMS.contains(&key.as_str()) {
                    return Err(bad(
                        &format!("solver.{key}"),
                        "is no option of the airframe's landing, which integrates with dopri5 to lift-off (or the \
                         top-out of the rebound preset) or max_time: it takes rtol, max_time and max_steps"
                            .into(),
                    ));
                }
            }
            if t.contains_key("rtol")
                && let crate::solver::Method::Dopri5 { rtol } = read.method
            {
                options.rtol = rtol;
            }
            if t.contains_key("max_time") || t.contains_key("max_time_s") {
                options.max_time_s = read.max_time_s;
            }
            if t.contains_key("max_steps") {
                options.max_steps = read.max_steps;
            }
        }
        let dists: Vec<Distribution> = ins.iter().filter_map(|i| i.distribution.clone()).collect();
        let grid = dists.iter().filter_map(|d| d.grid_values()).map(|v| v.len() as u64).product::<u64>();
        if cases % grid != 0 {
            return Err(bad("cases", format!("{cases} is not a multiple of the grid size {grid}")));
        }
        let paired = table.get("paired").and_then(Value::as_bool) == Some(true);
        let has_grid = dists.iter().any(|d| d.grid_values().is_some());
        if let Some(problem) = paired_problem(paired, has_grid, sampling) {
            return Err(bad("paired", problem));
        }
        let proposals = ins.iter().map(|i| i.proposal.clone()).collect();
        let sampler = Sampler::new(dists, proposals, seed, cases, sampling, paired);
        let campaign_toml = match (cases_override(&table, cases), seed_override(&table, seed)) {
            (false, false) => text.clone(),
            (c, s) => {
                let mut t = text.clone() + "\n# overrides:";
                if c {
                    t += &format!(" --cases {cases}");
                }
                if s {
                    t += &format!(" --seed {seed}");
                }
                t + "\n"
            }
        };
        let c = AirplaneCampaign {
            name,
            description: text_of("description"),
            path: path.to_path_buf(),
            airplane_path,
            campaign_sha256,
            airplane_sha256,
            gear_files,
            campaign_toml,
            cases,
            seed,
            sampling,
            inputs: ins,
            condition,
            weight,
            settings,
            options,
            base,
            fatigue,
            landing,
            sampler,
        };
        c.check_corners()?;
        Ok(c)
    }

    /// The airframe can be built at every corner of the mass and c.g. ranges (the inertia less
    /// the unsprung masses stays positive definite), so no case fails for its mass or c.g.
    fn check_corners(&self) -> Result<(), CampaignError> {
        let span = |which: Landing| -> Option<(usize, [f64; 2])> {
            let j = self.landing.iter().position(|l| l.landing == which)?;
            let d = self.inputs[j].proposal.as_ref().or(self.inputs[j].distribution.as_ref())?;
            let (lo, hi) = d.range();
            Some((j, [lo, hi]))
        };
        let (mass, cg) = (span(Landing::Mass), span(Landing::CgX));
        for m in mass.map_or(vec![None], |(j, r)| r.iter().map(|&v| Some((j, v))).collect()) {
            for x in cg.map_or(vec![None], |(j, r)| r.iter().map(|&v| Some((j, v))).collect()) {
                let mut a = self.base.clone();
                for (j, v) in [m, x].into_iter().flatten() {
                    self.landing[j].apply(&mut a, v);
                }
                if let Err(problem) = crate::airframe::body::Body::new(&a) {
                    let j = m.or(x).map_or(0, |p| p.0);
                    return Err(CampaignError::Bad {
                        path: self.path.clone(),
                        key: format!("inputs.\"{}\"", self.inputs[j].key),
                        problem: format!("at mass {} kg and c.g. x {} m: {problem}", a.mass_kg, a.cg_m[0]),
                    });
                }
            }
        }
        Ok(())
    }

    /// Whether the cases carry importance-sampling weights.
    pub fn weighted(&self) -> bool {
        self.inputs.iter().any(|i| i.proposal.is_some())
    }

    /// The value columns of `cases.parquet` before `status`, (name, unit): the inputs, then
    /// `weight` when importance-sampled.
    pub fn value_columns(&self) -> Vec<(String, &'static str)> {
        let mut columns: Vec<(String, &str)> = self.inputs.iter().map(|i| (i.key.clone(), i.unit)).collect();
        if self.weighted() {
            columns.push((WEIGHT_COLUMN.to_string(), "1"));
        }
        columns
    }

    /// Writes case `case`'s input values into `out` (one per value column).
    pub fn draw(&self, case: u64, out: &mut [f64]) {
        self.sampler.draw(case, out);
    }

    /// The airplane of case `case` with input values `values` (from `draw`): the base airplane
    /// with each input set, as `touchdown airplane` sets its flags after the preset, on its own
    /// random runway where the runway has a roughness spectrum: the phases from the case's stream
    /// after its inputs' words (its pass's with paired draws), as a gear campaign's
    /// (`gear::draw_phases`), the same under every gear.
    pub fn case_airplane(&self, case: u64, values: &[f64]) -> Airplane {
        let mut a = self.base.clone();
        for (li, &v) in self.landing.iter().zip(values) {
            li.apply(&mut a, v);
        }
        for m in &mut a.mounts {
            let g = &mut m.gear.ground;
            if g.random_waves_from < g.wave_len {
                crate::gear::draw_phases(g, self.seed, self.sampler.stream(case), self.inputs.len());
            }
        }
        a
    }

    /// The files this campaign reads: the campaign file, the airplane file and its gear files.
    pub fn input_files(&self) -> Vec<&Path> {
        let mut files = vec![self.path.as_path(), self.airplane_path.as_path()];
        files.extend(self.gear_files.iter().map(|g| g.1.as_path()));
        files
    }

    /// The options as a run records them (the manifest's `solver`, the checkpoint's identity).
    pub fn solver_record(&self) -> Vec<(String, serde_json::Value)> {
        let o = &self.options;
        vec![
            ("method".into(), "dopri5".into()),
            ("rtol".into(), o.rtol.into()),
            ("max_time_s".into(), o.max_time_s.into()),
            ("max_step_s".into(), o.max_step_s.into()),
            ("max_steps".into(), o.max_steps.into()),
            ("end_at_top_out".into(), o.end_at_top_out.into()),
        ]
    }

    /// One digest of the airplane file and every gear file it names, in order: what decides the
    /// airframe of every case (the checkpoint's `gear_sha256`).
    pub fn airframe_sha256(&self) -> String {
        let mut all = format!("{}\n", self.airplane_sha256);
        for (name, _, sha) in &self.gear_files {
            all += &format!("{name} {sha}\n");
        }
        sha256_hex(all.as_bytes())
    }
}

/// Whether `--cases` changed the file's `cases`.
fn cases_override(table: &toml::Table, cases: u64) -> bool {
    table.get("cases").and_then(Value::as_integer) != Some(cases as i64)
}

/// Whether `--seed` changed the file's `seed`.
fn seed_override(table: &toml::Table, seed: u64) -> bool {
    table.get("seed").and_then(Value::as_integer) != Some(seed as i64)
}

impl InputKey for LandingInput {
    fn key(&self) -> &str {
        LandingInput::key(self)
    }
    fn dimension(&self) -> crate::gear::Dimension {
        LandingInput::dimension(self)
    }
    fn takes_units(&self) -> bool {
        LandingInput::takes_units(self)
    }
    fn si_key(&self) -> String {
        LandingInput::si_key(self)
    }
    fn unit(&self) -> &'static str {
        LandingInput::unit(self)
    }
    fn to_si(&self, v: f64) -> f64 {
        LandingInput::to_si(self, v)
    }
    fn sets_sink_rate(&self) -> bool {
        LandingInput::sets_sink_rate(self)
    }
}
