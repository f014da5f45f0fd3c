//! The search: candidates decoded into cases, each generation (every candidate at every
//! condition) one `Engine::run_batch`, the landings scored into an objective and a violation,
//! and `de` choosing what survives.

use std::time::Instant;

use super::de::{Evolution, Score};
use super::spec::{Condition, Problem};
use crate::engine::Engine;
use crate::gear::GearError;
use crate::model::CaseInput;
use crate::model::params::GearParams;
use crate::model::strut::net_orifice_area_m2;
use crate::solver::{Outcome, Status};

/// The violation of a candidate that the gear reader refuses (a bound that makes an invalid
/// gear): worse than any landing's.
const INVALID_GEAR_VIOLATION: f64 = 1e6;

/// A candidate in the variables' own terms.
#[derive(Clone, Debug, PartialEq)]
pub struct Design {
    /// The pin's knot values (m^2 or m), if the pin is optimised.
    pub pin: Option<Vec<f64>>,
    /// The gear keys' values, each in its key's unit.
    pub values: Vec<f64>,
}

/// A candidate's landing at one condition.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConditionResult {
    /// How the landing ended.
    pub status: Status,
    /// The objective's metric, where the landing has it.
    pub value: Option<f64>,
    /// The largest stroke, m, where the landing has it.
    pub max_stroke_m: Option<f64>,
    /// This condition's share of the violation.
    pub violation: f64,
}

/// A candidate's landings and its score.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// The weighted objective, in the objective's sense and unit (NaN where a weighted
    /// condition has no value).
    pub objective: f64,
    /// DE's score: the objective to minimise and the violation.
    pub score: Score,
    /// One per condition (empty where the gear reader refused the candidate).
    pub conditions: Vec<ConditionResult>,
}

/// One generation's line of the history.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GenerationRecord {
    /// 0 for the first population.
    pub generation: usize,
    /// Candidate landings computed so far.
    pub landings: u64,
    /// The best member's weighted objective (NaN while no member is feasible).
    pub best_objective: f64,
    /// The mean weighted objective of the feasible members (NaN if none).
    pub mean_objective: f64,
    /// Members that meet every constraint.
    pub feasible: usize,
    /// Members that violate a constraint.
    pub infeasible: usize,
    /// The best member's violation (0 once one is feasible).
    pub best_violation: f64,
    /// Seconds since the start.
    pub elapsed_s: f64,
}

/// What an optimisation found.
#[derive(Clone, Debug)]
pub struct Optimum {
    /// The best candidate.
    pub design: Design,
    /// Its landings.
    pub evaluation: Evaluation,
    /// The gear as the gear file gives it, at the same conditions.
    pub baseline: Evaluation,
    /// One record per generation.
    pub history: Vec<GenerationRecord>,
    /// Candidate landings computed (the baseline's not counted).
    pub landings: u64,
    /// Evaluations of the equations of motion in those landings.
    pub evaluations: u64,
    /// Seconds spent in `Engine::run_batch`.
    pub integration_s: f64,
    /// Seconds of the whole search.
    pub wall_s: f64,
}

impl Problem {
    /// The candidate of the unit vector `u`.
    pub fn decode(&self, u: &[f64]) -> Design {
        let n = self.pin.as_ref().map_or(0, |p| p.stroke_m.len());
        let pin = self.pin.as_ref().map(|p| p.values(&u[..n]));
        let values = self.variables.iter().zip(&u[n..]).map(|(v, x)| v.lo + x * (v.hi - v.lo)).collect();
        Design { pin, values }
    }

    /// The unit vector of the gear as it is: the pin's knots at the file's net areas (within
    /// the bounds), the gear keys at the middle of their bounds.
    pub fn start(&self) -> Vec<f64> {
        let strut = &self.template.file().gear.strut;
        let mut u = Vec::with_capacity(self.dimension());
        if let Some(p) = &self.pin {
            for &s in &p.stroke_m {
                let v = p.value_of_area(net_orifice_area_m2(strut, s, 1.0));
                u.push(((v - p.lo) / (p.hi - p.lo)).clamp(0.0, 1.0));
            }
        }
        u.extend(self.variables.iter().map(|_| 0.5));
        u
    }

    /// The gear of `design` alone, as its gear file gives it (no condition applied).
    pub fn gear(&self, design: &Design) -> Result<GearParams, GearError> {
        let (setters, values) = self.assignments(design, None);
        let (mut gear, _) = self.template.apply(&setters, &values)?;
        if let (Some(p), Some(knots)) = (&self.pin, &design.pin) {
            gear.strut.orifice = p.table(knots);
        }
        Ok(gear)
    }

    /// The cases of `design` (the gear file as it is for `None`), one per condition.
    pub fn cases(&self, design: Option<&Design>) -> Result<Vec<CaseInput>, GearError> {
        self.conditions
            .iter()
            .map(|c| {
                let (setters, values) = match design {
                    Some(d) => self.assignments(d, Some(c)),
                    None => (c.setters.clone(), c.values.clone()),
                };
                let (mut gear, landing) = self.template.apply(&setters, &values)?;
                if let (Some(p), Some(Some(knots))) = (&self.pin, design.map(|d| &d.pin)) {
                    gear.strut.orifice = p.table(knots);
                }
                Ok(CaseInput { gear, landing })
            })
            .collect()
    }

    /// The cases of the first population (the same for a seed), for `--device auto` to time
    /// each path on; candidates that the gear reader refuses are left out.
    pub fn first_cases(&self) -> Vec<CaseInput> {
        let (_, first) = Evolution::initial(self.settings, self.dimension(), &[self.start()]);
        first.iter().filter_map(|u| self.cases(Some(&self.decode(u))).ok()).flatten().collect()
    }

    /// The variables' setters and values, then the condition's.
    fn assignments(&self, design: &Design, condition: Option<&Condition>) -> (Vec<crate::gear::Setter>, Vec<f64>) {
        let mut setters: Vec<_> = self.variables.iter().map(|v| v.setter.clone()).collect();
        let mut values = design.values.clone();
        if let Some(c) = condition {
            setters.extend(c.setters.iter().cloned());
            values.extend(&c.values);
        }
        (setters, values)
    }

    /// A candidate's score from its landings, one per condition.
    fn score(&self, outcomes: &[Outcome]) -> Evaluation {
        let (mut sum, mut weights, mut violation) = (0.0, 0.0, 0.0);
        let mut conditions = Vec::with_capacity(outcomes.len());
        for (c, o) in self.conditions.iter().zip(outcomes) {
            let metrics = o.metrics();
            let get = |name: &str| metrics.iter().find(|(k, _)| *k == name).and_then(|(_, v)| *v);
            let value = get(self.objective.metric);
            let stroke = get("max_stroke_m");
            let mut v = 0.0;
            if !o.status.has_values() {
                v += 1.0;
            }
            if o.status == Status::BottomedOut {
                v += 1.0;
            }
            if let Some(s) = stroke {
                v += ((s - self.max_stroke_m) / self.max_stroke_m).max(0.0);
            }
            if c.weight > 0.0 {
                sum += c.weight * value.unwrap_or(f64::NAN);
                weights += c.weight;
            }
            violation += v;
            conditions.push(ConditionResult { status: o.status, value, max_stroke_m: stroke, violation: v });
        }
        let objective = sum / weights;
        let minimised = if self.objective.maximise { -objective } else { objective };
        Evaluation { objective, score: Score { objective: minimised, violation }, conditions }
    }

    /// Every candidate of `designs` at every condition, as one batch; the seconds in the engine
    /// and the evaluations of the equations of motion.
    fn evaluate(&self, engine: &mut dyn Engine, designs: &[Option<Design>]) -> (Vec<Evaluation>, (f64, u64)) {
        let per = self.conditions.len();
        let mut cases = Vec::with_capacity(designs.len() * per);
        let mut valid = Vec::with_capacity(designs.len());
        for d in designs {
            match self.cases(d.as_ref()) {
                Ok(c) => {
                    cases.extend(c);
                    valid.push(true);
                }
                Err(_) => valid.push(false),
            }
        }
        // Condition by condition, so that neighbouring lanes of a GPU run the same landing of
        // candidates that grow alike as the population converges.
        let n = cases.len() / per.max(1);
        let order: Vec<usize> = (0..per).flat_map(|k| (0..n).map(move |c| c * per + k)).collect();
        let sorted: Vec<CaseInput> = order.iter().map(|&i| cases[i]).collect();
        let started = Instant::now();
        let computed = engine.run_batch(&sorted);
        let seconds = started.elapsed().as_secs_f64();
        let mut outcomes = vec![None; cases.len()];
        for (i, o) in order.into_iter().zip(computed) {
            outcomes[i] = Some(o);
        }
        let outcomes: Vec<Outcome> = outcomes.into_iter().map(|o| o.expect("one outcome per case")).collect();
        let work = outcomes.iter().map(|o| u64::from(o.evaluations)).sum();
        let mut chunks = outcomes.chunks(per);
        let evaluations = valid
            .iter()
            .map(|&ok| match ok {
                true => self.score(chunks.next().expect("one chunk per valid candidate")),
                false => Evaluation {
                    objective: f64::NAN,
                    score: Score { objective: f64::NAN, violation: INVALID_GEAR_VIOLATION },
                    conditions: Vec::new(),
                },
            })
            .collect();
        (evaluations, (seconds, work))
    }
}

/// Runs the search on `engine`: the first population (with the gear as it is among it), then
/// `problem.generations` generations, each one batch; `progress` sees each generation's record.
pub fn optimise(problem: &Problem, engine: &mut dyn Engine, progress: &mut dyn FnMut(&GenerationRecord)) -> Optimum {
    let started = Instant::now();
    let (mut landings, mut integration_s, mut work) = (0u64, 0.0, 0u64);
    let per = problem.conditions.len() as u64;
    let start = problem.start();
    // The gear as it is, and the first candidate: a batch not counted in the figures, which
    // also builds the GPU's shader variants (seconds on a software adapter, once).
    let (warm, _) = problem.evaluate(engine, &[None, Some(problem.decode(&start))]);
    let baseline = warm.into_iter().next().expect("the baseline's evaluation");
    let (mut evo, first) = Evolution::initial(problem.settings, problem.dimension(), &[start]);
    let designs: Vec<Option<Design>> = first.iter().map(|u| Some(problem.decode(u))).collect();
    let (mut evaluations, (seconds, evals)) = problem.evaluate(engine, &designs);
    integration_s += seconds;
    work += evals;
    landings += per * designs.len() as u64;
    evo.scores = evaluations.iter().map(|e| e.score).collect();
    let mut history = Vec::with_capacity(problem.generations + 1);
    let mut record = |generation: usize, evo: &Evolution, evaluations: &[Evaluation], landings: u64| {
        let best = evo.best();
        let feasible: Vec<f64> = evaluations.iter().filter(|e| e.score.feasible()).map(|e| e.objective).collect();
        let r = GenerationRecord {
            generation,
            landings,
            best_objective: if evo.scores[best].feasible() { evaluations[best].objective } else { f64::NAN },
            mean_objective: if feasible.is_empty() {
                f64::NAN
            } else {
                feasible.iter().sum::<f64>() / feasible.len() as f64
            },
            feasible: feasible.len(),
            infeasible: evaluations.len() - feasible.len(),
            best_violation: evo.scores[best].violation,
            elapsed_s: started.elapsed().as_secs_f64(),
        };
        progress(&r);
        history.push(r);
    };
    record(0, &evo, &evaluations, landings);
    for generation in 1..=problem.generations {
        let trials = evo.trials();
        let designs: Vec<Option<Design>> = trials.iter().map(|u| Some(problem.decode(u))).collect();
        let (trial_evaluations, (seconds, evals)) = problem.evaluate(engine, &designs);
        integration_s += seconds;
        work += evals;
        landings += per * designs.len() as u64;
        let scores: Vec<Score> = trial_evaluations.iter().map(|e| e.score).collect();
        for (i, e) in trial_evaluations.into_iter().enumerate() {
            if e.score.no_worse_than(&evo.scores[i]) {
                evaluations[i] = e;
            }
        }
        evo.select(trials, &scores);
        record(generation, &evo, &evaluations, landings);
    }
    let best = evo.best();
    Optimum {
        design: problem.decode(&evo.members[best]),
        evaluation: evaluations[best].clone(),
        baseline,
        history,
        landings,
        evaluations: work,
        integration_s,
        wall_s: started.elapsed().as_secs_f64(),
    }
}
