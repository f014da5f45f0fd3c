//! Differential evolution (Storn & Price, 1997), DE/rand/1/bin, with Deb's feasibility rules
//! (2000) for the constraints: a generation of trial vectors is proposed at once, so that the
//! caller can evaluate it as one batch, then each trial replaces its parent if it is no worse.
//!
//! Written here rather than taken from a crate: the loop is some sixty lines, the crates on
//! offer (`cmaes` with `nalgebra`) would add minutes of compilation on two cores, and a method
//! that needs no covariance matrix keeps each generation's cases independent of the ones before.
//! Vectors live in the unit cube; the caller maps them onto its variables' bounds.

use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};

use crate::campaign::unit;

/// DE's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Vectors in the population, at least 4 (DE/rand/1 draws three others).
    pub population: usize,
    /// Differential weight F, in (0, 2].
    pub differential_weight: f64,
    /// Crossover probability CR, in [0, 1].
    pub crossover: f64,
    /// Seed of the random stream.
    pub seed: u64,
}

/// A vector's score: the objective to minimise and the constraint violation (0 = feasible).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Score {
    /// The objective, to minimise (NaN where it could not be computed: then infeasible).
    pub objective: f64,
    /// The sum of the constraint violations, >= 0.
    pub violation: f64,
}

impl Score {
    /// Whether every constraint holds.
    pub fn feasible(&self) -> bool {
        self.violation == 0.0 && self.objective.is_finite()
    }

    /// Deb's rules: a feasible vector beats an infeasible one, two feasible ones compare by
    /// their objective, two infeasible ones by their violation. True if `self` is at least as
    /// good as `other`.
    pub fn no_worse_than(&self, other: &Score) -> bool {
        match (self.feasible(), other.feasible()) {
            (true, false) => true,
            (false, true) => false,
            (true, true) => self.objective <= other.objective,
            (false, false) => self.violation <= other.violation,
        }
    }
}

/// The population and the random stream between generations.
pub struct Evolution {
    settings: Settings,
    rng: ChaCha8Rng,
    /// The population, each vector in [0, 1]^d.
    pub members: Vec<Vec<f64>>,
    /// The score of each member.
    pub scores: Vec<Score>,
}

impl Evolution {
    /// The first population: `start` (vectors the caller wants in it, such as the design as it
    /// is) and then uniform draws, `settings.population` in all, of dimension `dim`.
    pub fn initial(settings: Settings, dim: usize, start: &[Vec<f64>]) -> (Self, Vec<Vec<f64>>) {
        let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
        let mut members: Vec<Vec<f64>> = start.iter().take(settings.population).cloned().collect();
        while members.len() < settings.population {
            members.push((0..dim).map(|_| unit(rng.next_u64())).collect());
        }
        let proposed = members.clone();
        (Evolution { settings, rng, members, scores: Vec::new() }, proposed)
    }

    /// One trial vector per member: the mutant x_r1 + F (x_r2 - x_r3) of three other members
    /// crossed with the member (each coordinate with probability CR, one always); a coordinate
    /// that leaves [0, 1] goes half way from the member to the bound instead.
    pub fn trials(&mut self) -> Vec<Vec<f64>> {
        let n = self.members.len();
        let Settings { differential_weight: f, crossover: cr, .. } = self.settings;
        let mut out = Vec::with_capacity(n);
        for i in 0..n {
            let mut pick = |taken: &[usize]| loop {
                let r = (self.rng.next_u64() % n as u64) as usize;
                if r != i && !taken.contains(&r) {
                    break r;
                }
            };
            let r1 = pick(&[]);
            let r2 = pick(&[r1]);
            let r3 = pick(&[r1, r2]);
            let x = &self.members[i];
            let dim = x.len();
            let always = (self.rng.next_u64() % dim as u64) as usize;
            let trial: Vec<f64> = (0..dim)
                .map(|j| {
                    let cross = unit(self.rng.next_u64()) < cr || j == always;
                    if !cross {
                        return x[j];
                    }
                    let v = self.members[r1][j] + f * (self.members[r2][j] - self.members[r3][j]);
                    if v < 0.0 {
                        0.5 * x[j]
                    } else if v > 1.0 {
                        0.5 * (x[j] + 1.0)
                    } else {
                        v
                    }
                })
                .collect();
            out.push(trial);
        }
        out
    }

    /// Keeps each trial whose score is no worse than its parent's.
    pub fn select(&mut self, trials: Vec<Vec<f64>>, scores: &[Score]) {
        for (i, (t, s)) in trials.into_iter().zip(scores).enumerate() {
            if s.no_worse_than(&self.scores[i]) {
                self.members[i] = t;
                self.scores[i] = *s;
            }
        }
    }

    /// The index of the best member by Deb's rules (the first of equals).
    pub fn best(&self) -> usize {
        (1..self.scores.len()).fold(0, |b, i| if self.scores[b].no_worse_than(&self.scores[i]) { b } else { i })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sphere(x: &[f64]) -> Score {
        Score { objective: x.iter().map(|v| (v - 0.3).powi(2)).sum(), violation: 0.0 }
    }

    /// DE finds the minimum of a shifted sphere, and the same seed gives the same search.
    #[test]
    fn minimises_a_sphere_deterministically() {
        let settings = Settings { population: 20, differential_weight: 0.7, crossover: 0.9, seed: 7 };
        let run = || {
            let (mut e, first) = Evolution::initial(settings, 4, &[]);
            e.scores = first.iter().map(|x| sphere(x)).collect();
            for _ in 0..150 {
                let t = e.trials();
                let s: Vec<Score> = t.iter().map(|x| sphere(x)).collect();
                e.select(t, &s);
            }
            e.members[e.best()].clone()
        };
        let best = run();
        assert!(best.iter().all(|v| (v - 0.3).abs() < 1e-3), "{best:?}");
        assert_eq!(best, run());
    }

    #[test]
    fn feasibility_rules() {
        let ok = |o| Score { objective: o, violation: 0.0 };
        let bad = |v| Score { objective: 0.0, violation: v };
        assert!(ok(5.0).no_worse_than(&bad(0.1)) && !bad(0.1).no_worse_than(&ok(5.0)));
        assert!(ok(1.0).no_worse_than(&ok(2.0)) && !ok(2.0).no_worse_than(&ok(1.0)));
        assert!(bad(1.0).no_worse_than(&bad(2.0)));
        assert!(!Score { objective: f64::NAN, violation: 0.0 }.feasible());
    }
}
