//! The fit's residuals: each candidate's landing of every test simulated on the CPU path, its
//! history interpolated onto the test's times and compared channel by channel.
//!
//! A batch of candidates is one parallel batch of landings (rayon over candidates x tests), in a
//! fixed order, so the result does not depend on the threads. The model's history is
//! interpolated linearly between its rows (the solver's steps, at most `max_step` apart); a
//! test time past the model's last row takes the last row's value (the model's landing ended
//! earlier, at the top of its rebound), and before the first row, the first.

use rayon::prelude::*;

use super::spec::{FitPlan, Test};
use crate::output::history::COLUMNS;
use crate::solver::{HistoryRow, Status, simulate};

/// The model's values of one test's fitted channels at its times, in the history columns'
/// units, channel by channel; and how many of the times lie past the model's last row.
pub struct Modelled {
    /// `values[k][i]`: fitted channel k at the test's time i.
    pub values: Vec<Vec<f64>>,
    /// Times past the end of the model's history.
    pub past_end: usize,
}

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
        let values = test
            .channels
            .iter()
            .map(|&j| {
                let get = COLUMNS[test.data.channels[j].column].2;
                test.data.t_s.iter().map(|&t| interpolate(h, t, get)).collect()
            })
            .collect();
        Ok(Modelled { values, past_end })
    }

    /// The weighted residuals of `test` at `x`: w (model - measured), channel by channel.
    fn test_residuals(&self, test: &Test, x: &[f64]) -> Result<Vec<f64>, String> {
        let m = self.model(test, x)?;
        let mut r = Vec::with_capacity(test.channels.len() * test.data.t_s.len());
        for ((&j, w), model) in test.channels.iter().zip(&test.weights).zip(&m.values) {
            r.extend(model.iter().zip(&test.data.channels[j].values).map(|(a, b)| w * (a - b)));
        }
        Ok(r)
    }

    /// The residuals of every test, concatenated, for each candidate of a batch.
    pub fn residuals(&self, candidates: &[Vec<f64>]) -> Vec<Result<Vec<f64>, String>> {
        let n = self.tests.len();
        let parts: Vec<Result<Vec<f64>, String>> = (0..candidates.len() * n)
            .into_par_iter()
            .map(|k| self.test_residuals(&self.tests[k % n], &candidates[k / n]))
            .collect();
        parts
            .chunks(n)
            .map(|c| {
                let mut all = Vec::new();
                for part in c {
                    all.extend_from_slice(part.as_ref().map_err(Clone::clone)?);
                }
                Ok(all)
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
