//! The fit's residuals: each candidate's landing of every test simulated on the CPU path, its
//! history interpolated onto the test's times and compared channel by channel.
//!
//! A batch of candidates is one parallel batch of landings (rayon over candidates x tests), in a
//! fixed order, so the result does not depend on the threads. The model's history is
//! interpolated linearly between its rows (the solver's steps, at most `max_step` apart); a
//! test time past the model's last row takes the last row's value (the model's landing ended
//! earlier, at the top of its rebound), and before the first row, the first.
//!
//! A channel of the model may jump (the upper mass's acceleration when the strut's friction
//! reverses at the largest stroke). A measured value next to a jump compares with one side of it
//! in one candidate and with the other side in the next, so a finite difference across it sees a
//! cliff, not a slope. Each iteration therefore leaves out the measured values within one
//! `max_step` of a jump of the model at its base values (`Mask`), for all its candidates alike.
//!
//! On an engine (`residuals_on`, `touchdown fit --device gpu`), each test's landings of every
//! candidate are one batch sampled at the test's times (`Engine::run_sampled`): the model's
//! values there are the steps' dense output, not the history's lines. The GPU path records no
//! history, so the mask stays the CPU path's, from its history at each base.

use rayon::prelude::*;

use super::spec::{FitPlan, Test};
use crate::engine::Engine;
use crate::model::CaseInput;
use crate::output::history::COLUMNS;
use crate::solver::{HistoryRow, Status, simulate};

/// The model's values of one test's fitted channels at its times, in the history columns'
/// units, channel by channel; how many of the times lie past the model's last row; and which
/// values lie next to a jump of the model.
pub struct Modelled {
    /// `values[k][i]`: fitted channel k at the test's time i.
    pub values: Vec<Vec<f64>>,
    /// Times past the end of the model's history.
    pub past_end: usize,
    /// `near_jump[k][i]`: whether time i lies within one `max_step` of a jump of channel k.
    pub near_jump: Vec<Vec<bool>>,
}

/// The measured values left out of an iteration, test by test, in the order of its residuals
/// (channel by channel): those next to a jump of the model at the iteration's base values.
pub type Mask = Vec<Vec<bool>>;

/// One test's residuals and its own mask.
type Part = (Vec<f64>, Vec<bool>);

/// A candidate's residuals and its own mask, or why its landing failed.
type Scored = Result<(Vec<f64>, Mask), String>;

/// A jump of a weighted channel smaller than this is rounding, not a jump (the weighted
/// residuals are relative errors, and the fits reach 1e-6 of them).
const JUMP_TOLERANCE: f64 = 1e-6;

impl FitPlan {
    /// The landing of `test` with the fitted keys at `x` (key units).
    pub fn model(&self, test: &Test, x: &[f64]) -> Result<Modelled, String> {
        let setters: Vec<_> = test.setters.iter().chain(self.keys.iter().map(|k| &k.setter)).cloned().collect();
        let values: Vec<f64> = test.values.iter().chain(x).copied().collect();
        let (gear, landing) = self.template.apply(&setters, &values).map_err(|e| e.to_string())?;
        let out = simulate(&gear, &landing, &self.solver);
        if matches!(out.status, Status::MaxSteps | Status::Diverged | Status::AirExhausted) {
            return Err(format!("the landing of test {} ends with status {}", test.name, out.status.as_str()));
        }
        let h = &out.history;
        let last_t = h.last().map_or(f64::NEG_INFINITY, |r| r.t_s);
        let past_end = test.data.t_s.iter().filter(|&&t| t > last_t).count();
        let t = &test.data.t_s;
        let guard = self.jump_guard_s;
        let (mut values, mut near_jump) = (Vec::new(), Vec::new());
        for (&j, w) in test.channels.iter().zip(&test.weights) {
            let get = COLUMNS[test.data.channels[j].column].2;
            values.push(t.iter().map(|&t| interpolate(h, t, get)).collect());
            let jumps: Vec<f64> = h
                .windows(2)
                .filter(|p| p[0].t_s == p[1].t_s && (w * (get(&p[1]) - get(&p[0]))).abs() > JUMP_TOLERANCE)
                .map(|p| p[0].t_s)
                .collect();
            near_jump.push(t.iter().map(|&t| jumps.iter().any(|tj| (t - tj).abs() <= guard)).collect());
        }
        Ok(Modelled { values, past_end, near_jump })
    }

    /// The weighted residuals of `test` at `x`, w (model - measured) channel by channel, 0
    /// where `mask` leaves a value out (all of them kept without one); and the mask at `x`.
    fn test_residuals(&self, test: &Test, x: &[f64], mask: Option<&[bool]>) -> Result<Part, String> {
        let m = self.model(test, x)?;
        let mut r = Vec::with_capacity(test.channels.len() * test.data.t_s.len());
        for ((&j, w), model) in test.channels.iter().zip(&test.weights).zip(&m.values) {
            r.extend(model.iter().zip(&test.data.channels[j].values).map(|(a, b)| w * (a - b)));
        }
        let own: Vec<bool> = m.near_jump.concat();
        for (v, &out) in r.iter_mut().zip(mask.unwrap_or(&own)) {
            if out {
                *v = 0.0;
            }
        }
        Ok((r, own))
    }

    /// The residuals of every test, concatenated, for each candidate of a batch, with the
    /// values that `mask` leaves out at 0.
    pub fn residuals(&self, candidates: &[Vec<f64>], mask: &Mask) -> Vec<Result<Vec<f64>, String>> {
        self.batch(candidates, Some(mask)).into_iter().map(|c| c.map(|(r, _)| r)).collect()
    }

    /// `residuals` with the landings on `engine`: each test's, of every candidate, one batch
    /// sampled at the test's times; a time past a landing's end takes its end (as the history's
    /// last row).
    pub fn residuals_on(
        &self,
        engine: &mut dyn Engine,
        candidates: &[Vec<f64>],
        mask: &Mask,
    ) -> Vec<Result<Vec<f64>, String>> {
        let mut out: Vec<Result<Vec<f64>, String>> = vec![Ok(Vec::new()); candidates.len()];
        for (test, left_out) in self.tests.iter().zip(mask) {
            let setters: Vec<_> = test.setters.iter().chain(self.keys.iter().map(|k| &k.setter)).cloned().collect();
            let (mut cases, mut which) = (Vec::new(), Vec::new());
            for (c, x) in candidates.iter().enumerate() {
                let values: Vec<f64> = test.values.iter().chain(x).copied().collect();
                match self.template.apply(&setters, &values) {
                    Ok((gear, landing)) => {
                        cases.push(CaseInput { gear, landing });
                        which.push(c);
                    }
                    Err(e) => out[c] = Err(e.to_string()),
                }
            }
            for (c, o) in which.into_iter().zip(engine.run_sampled(&cases, &test.data.t_s)) {
                let Ok(r) = &mut out[c] else { continue };
                if matches!(o.status, Status::MaxSteps | Status::Diverged | Status::AirExhausted) {
                    out[c] = Err(format!("the landing of test {} ends with status {}", test.name, o.status.as_str()));
                    continue;
                }
                let start = r.len();
                for (&j, w) in test.channels.iter().zip(&test.weights) {
                    let (get, measured) = (COLUMNS[test.data.channels[j].column].2, &test.data.channels[j].values);
                    r.extend(o.samples.iter().zip(measured).map(|(s, b)| w * (get(s) - b)));
                }
                for (v, &out) in r[start..].iter_mut().zip(left_out) {
                    if out {
                        *v = 0.0;
                    }
                }
            }
        }
        out
    }

    /// The mask of the candidate `x` (its own jumps), and its residuals under it.
    pub fn rebase(&self, x: &[f64]) -> Result<(Vec<f64>, Mask), String> {
        self.batch(&[x.to_vec()], None).remove(0)
    }

    /// Each candidate's residuals (every test's, concatenated) and its own mask, test by test.
    fn batch(&self, candidates: &[Vec<f64>], mask: Option<&Mask>) -> Vec<Scored> {
        let n = self.tests.len();
        let parts: Vec<Result<Part, String>> = (0..candidates.len() * n)
            .into_par_iter()
            .map(|k| {
                let test = k % n;
                self.test_residuals(&self.tests[test], &candidates[k / n], mask.map(|m| m[test].as_slice()))
            })
            .collect();
        parts
            .chunks(n)
            .map(|c| {
                let (mut all, mut masks) = (Vec::new(), Vec::new());
                for part in c {
                    let (r, m) = part.as_ref().map_err(Clone::clone)?;
                    all.extend_from_slice(r);
                    masks.push(m.clone());
                }
                Ok((all, masks))
            })
            .collect()
    }
}

/// `get` of the history `h` at time `t`, linear between rows; the later row where two share a
/// time (an event).
fn interpolate(h: &[HistoryRow], t: f64, get: fn(&HistoryRow) -> f64) -> f64 {
    let i = h.partition_point(|r| r.t_s <= t);
    match (i, h.len()) {
        (_, 0) => f64::NAN,
        (0, _) => get(&h[0]),
        (i, n) if i == n => get(&h[n - 1]),
        (i, _) => {
            let (a, b) = (&h[i - 1], &h[i]);
            let s = (t - a.t_s) / (b.t_s - a.t_s);
            get(a) + s * (get(b) - get(a))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_between_rows_and_at_jumps() {
        let row = |t_s: f64, v: f64| HistoryRow { t_s, stroke_m: v, ..HistoryRow::default() };
        let h = [row(0.0, 0.0), row(1.0, 2.0), row(1.0, 5.0), row(2.0, 7.0)];
        let get: fn(&HistoryRow) -> f64 = |r| r.stroke_m;
        assert_eq!(interpolate(&h, 0.5, get), 1.0);
        assert_eq!(interpolate(&h, 1.0, get), 5.0, "the later row at a jump");
        assert_eq!(interpolate(&h, 1.5, get), 6.0);
        assert_eq!(interpolate(&h, 3.0, get), 7.0, "past the end: the last row");
        assert_eq!(interpolate(&h, -1.0, get), 0.0);
    }
}
