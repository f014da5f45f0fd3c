//! Peak location inside steps. Each metric keeps its best value and a window of its last three
//! samples; when the middle sample is a local maximum, a parabola through the three estimates
//! the true peak between samples, and the driver refines it with one more evaluation at the
//! vertex (dense output). Sampling only at accepted steps was found to be off by about 1e-3.

/// Number of tracked metrics.
pub const N_METRICS: usize = 12;

/// Indices of the tracked metrics.
pub mod metric {
    crate::model::named_indices! {
        /// Vertical ground force, N.
        pub const GROUND_FORCE: usize = 0;
        /// Axial strut force, N.
        pub const STRUT_FORCE: usize = 1;
        /// Upward acceleration of the upper mass, g.
        pub const UPPER_ACCEL: usize = 2;
        /// Upward acceleration of the lower mass, g.
        pub const LOWER_ACCEL: usize = 3;
        /// Stroke, m.
        pub const STROKE: usize = 4;
        /// Tire deflection, m.
        pub const TIRE_DEFLECTION: usize = 5;
        /// Stroke rate, m/s.
        pub const STROKE_RATE: usize = 6;
        /// Drag load, N.
        pub const DRAG_FORCE: usize = 7;
        /// Upper-mass displacement, m.
        pub const UPPER_DISPLACEMENT: usize = 8;
        /// Ground force over its value at the start of the bump crossing under way, N (0 off a bump).
        pub const CROSSING_INCREMENT: usize = 9;
        /// Forward load of the gear after spin-up (spring-back), N.
        pub const SPRING_BACK_FORCE: usize = 10;
        /// Wing force, N.
        pub const WING_FORCE: usize = 11;
    }
}

/// Best value and a three-sample window of each metric (every metric is sampled at the same
/// times: one window of times).
#[derive(Clone, Debug)]
pub struct PeakTracker {
    /// Largest value of each metric so far.
    pub best: [f64; N_METRICS],
    /// Time of each largest value, s.
    pub best_t: [f64; N_METRICS],
    win_t: [f64; 3],
    win_v: [[f64; 3]; N_METRICS],
    count: usize,
}

/// Vertex of the parabola through three points, if it opens downward; clamped to their span.
pub fn parabola_vertex(t: [f64; 3], v: [f64; 3]) -> Option<(f64, f64)> {
    let (h1, h2) = (t[1] - t[0], t[2] - t[1]);
    if h1 <= 0.0 || h2 <= 0.0 {
        return None;
    }
    let d1 = (v[1] - v[0]) / h1;
    let d2 = (v[2] - v[1]) / h2;
    let a = (d2 - d1) / (t[2] - t[0]);
    if a >= 0.0 {
        return None;
    }
    // v(t) = v0 + d1 (t - t0) + a (t - t0)(t - t1); v'(t*) = 0.
    let ts = (0.5 * (t[0] + t[1]) - d1 / (2.0 * a)).clamp(t[0], t[2]);
    Some((ts, v[0] + d1 * (ts - t[0]) + a * (ts - t[0]) * (ts - t[1])))
}

impl Default for PeakTracker {
    fn default() -> Self {
        PeakTracker {
            best: [f64::NEG_INFINITY; N_METRICS],
            best_t: [0.0; N_METRICS],
            win_t: [0.0; 3],
            win_v: [[0.0; 3]; N_METRICS],
            count: 0,
        }
    }
}

impl PeakTracker {
    /// Add a sample at time `t`. Returns, per metric, the time at which a refining evaluation
    /// is wanted (a parabola vertex that would beat the best value so far).
    pub fn push(&mut self, t: f64, values: &[f64; N_METRICS]) -> [Option<f64>; N_METRICS] {
        let mut want = [None; N_METRICS];
        self.count += 1;
        // The windows move by one (written out: `rotate_left` on three elements calls memmove).
        let wt = &mut self.win_t;
        *wt = [wt[1], wt[2], t];
        let wt = *wt;
        for j in 0..N_METRICS {
            let v = values[j];
            if v > self.best[j] {
                self.best[j] = v;
                self.best_t[j] = t;
            }
            let wv = &mut self.win_v[j];
            *wv = [wv[1], wv[2], v];
            if self.count >= 3 && wv[1] >= wv[0] && wv[1] >= wv[2] && (wv[1] > wv[0] || wv[1] > wv[2]) {
                if let Some((ts, vs)) = parabola_vertex(wt, *wv) {
                    if vs > self.best[j] && ts != wt[1] {
                        want[j] = Some(ts);
                    }
                }
            }
        }
        want
    }

    /// Use a refining sample `v` at `t` for metric `j`: the parabola through it and its two
    /// nearest window neighbours gives the final estimate.
    pub fn refine(&mut self, j: usize, t: f64, v: f64) {
        if v > self.best[j] {
            self.best[j] = v;
            self.best_t[j] = t;
        }
        let (wt, wv) = (self.win_t, self.win_v[j]);
        // The refining point lies in one of the two intervals of the window.
        let pts =
            if t < wt[1] { ([wt[0], t, wt[1]], [wv[0], v, wv[1]]) } else { ([wt[1], t, wt[2]], [wv[1], v, wv[2]]) };
        let (pt, pv) = if v >= pts.1[0] && v >= pts.1[2] {
            pts
        } else if t < wt[1] {
            ([t, wt[1], wt[2]], [v, wv[1], wv[2]])
        } else {
            ([wt[0], wt[1], t], [wv[0], wv[1], v])
        };
        if let Some((ts, vs)) = parabola_vertex(pt, pv) {
            if vs > self.best[j] {
                self.best[j] = vs;
                self.best_t[j] = ts;
            }
        }
    }

    /// Forget the windows at a discontinuity of the accelerations (phase change, spin-up): a
    /// parabola must not span it.
    pub fn break_segment(&mut self) {
        self.count = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vertex_of_exact_parabola() {
        let f = |t: f64| 3.0 - 2.0 * (t - 0.37) * (t - 0.37);
        let (ts, vs) = parabola_vertex([0.0, 0.5, 1.0], [f(0.0), f(0.5), f(1.0)]).unwrap();
        assert!((ts - 0.37).abs() < 1e-12 && (vs - 3.0).abs() < 1e-12);
    }

    /// A sine sampled coarsely: push + refine recovers its peak far better than the samples.
    #[test]
    fn refined_peak_of_sine() {
        let mut p = PeakTracker::default();
        let f = |t: f64| (t * 1.3).sin();
        let mut t = 0.0;
        while t < 3.0 {
            let want = p.push(t, &[f(t); N_METRICS]);
            if let Some(tr) = want[0] {
                p.refine(0, tr, f(tr));
            }
            t += 0.15;
        }
        assert!((p.best[0] - 1.0).abs() < 1e-6, "{}", p.best[0]);
        assert!((p.best_t[0] - std::f64::consts::FRAC_PI_2 / 1.3).abs() < 2e-3);
    }
}
