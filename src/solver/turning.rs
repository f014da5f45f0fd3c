//! Turning points of a force, recorded while the case is integrated, for rainflow counting
//! (`fatigue`). `Run::sample` feeds every sample (step middles and ends, event points) to one
//! recorder per force; no history is stored.
//!
//! A hysteresis gate drops reversals smaller than `gate` (`TURNING_GATE_W` of the static weight
//! W): the running extreme becomes a turning point only once the force has come back from it by
//! the gate. The first sample is the first point; at the end the last running extreme is the
//! last (the final sample lies within the gate of it). The buffer holds `MAX_TURNING_POINTS`; a
//! case with more reversals keeps its first ones and is flagged `truncated`, so that the
//! campaign can say how many were (`rainflow.parquet`'s metadata).
//!
//! Mirrored by `shaders/turning.wgsl`.

use super::Real;

/// Turning points kept per force and case.
pub const MAX_TURNING_POINTS: usize = 32;

/// The hysteresis gate as a fraction of the static weight W = (m1 + m2) g. 2 % of W lies far
/// above the integration noise (rtol 1e-6 of forces of a few W; f32 resolves 1e-7), so the CPU
/// and GPU paths see the same reversals, and far below the 0.1 W bins of the range-mean matrix:
/// a cycle it drops would land in the first range bin, and its damage, of order
/// (0.02 / 3)^3 of the ground-air-ground cycle's for a Basquin exponent of 3, is negligible.
pub const TURNING_GATE_W: Real = 0.02;

/// The turning points of one force in one case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TurningPoints {
    /// The points, N; `len` of them are valid.
    pub points: [Real; MAX_TURNING_POINTS],
    /// Valid points.
    pub len: usize,
    /// Whether reversals were dropped because the buffer was full.
    pub truncated: bool,
}

impl Default for TurningPoints {
    fn default() -> Self {
        TurningPoints { points: [0.0; MAX_TURNING_POINTS], len: 0, truncated: false }
    }
}

impl TurningPoints {
    /// The valid points.
    pub fn as_slice(&self) -> &[Real] {
        &self.points[..self.len]
    }

    /// Appends `v`, or flags the points as truncated when the buffer is full.
    fn push(&mut self, v: Real) {
        if self.len < MAX_TURNING_POINTS {
            self.points[self.len] = v;
            self.len += 1;
        } else {
            self.truncated = true;
        }
    }
}

/// The recorder of one force.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TurningRecorder {
    tp: TurningPoints,
    /// Smallest reversal kept, N.
    gate: Real,
    /// The running extreme since the last turning point.
    candidate: Real,
    /// 1 while the force rises from the last turning point, -1 while it falls, 0 while it has
    /// not yet left the first point by the gate.
    direction: Real,
}

impl TurningRecorder {
    /// A recorder that keeps reversals of at least `gate` (N).
    pub fn new(gate: Real) -> Self {
        TurningRecorder { tp: TurningPoints::default(), gate, candidate: 0.0, direction: 0.0 }
    }

    /// Takes one sample `v`.
    pub fn sample(&mut self, v: Real) {
        // The point to append, if any: one append, as in the shader (drivers inline each call).
        let mut point = None;
        if self.tp.len == 0 {
            point = Some(v);
            self.candidate = v;
        } else if self.direction == 0.0 {
            let first = self.tp.points[0];
            if (v - first).abs() >= self.gate {
                self.direction = if v > first { 1.0 } else { -1.0 };
                self.candidate = v;
            }
        } else if (v - self.candidate) * self.direction > 0.0 {
            self.candidate = v;
        } else if (self.candidate - v) * self.direction >= self.gate {
            point = Some(self.candidate);
            self.direction = -self.direction;
            self.candidate = v;
        }
        if let Some(p) = point {
            self.tp.push(p);
        }
    }

    /// The turning points at the end of the case: the last running extreme is the last point.
    pub fn finish(mut self) -> TurningPoints {
        if self.direction != 0.0 {
            self.tp.push(self.candidate);
        }
        self.tp
    }
}

/// The turning points of a sampled history `values` with gate `gate`, as a recorder finds them.
pub fn turning_points(values: impl IntoIterator<Item = Real>, gate: Real) -> TurningPoints {
    let mut r = TurningRecorder::new(gate);
    values.into_iter().for_each(|v| r.sample(v));
    r.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gate_drops_small_reversals_and_keeps_the_extremes() {
        let tp = turning_points([0.0, 1.0, 3.0, 2.95, 3.2, 1.0, 1.04, 0.5, 2.0, 1.95], 0.1);
        assert_eq!(tp.as_slice(), [0.0, 3.2, 0.5, 2.0]);
        assert!(!tp.truncated);
    }

    #[test]
    fn a_history_within_the_gate_is_its_first_point() {
        assert_eq!(turning_points([1.0, 1.05, 0.97, 1.02], 0.1).as_slice(), [1.0]);
    }

    /// The points alternate and every reversal is at least the gate.
    #[test]
    fn points_alternate_by_at_least_the_gate() {
        let values = (0..400).map(|i| (i as f64 * 0.07).sin() * (1.0 + 0.3 * (i as f64 * 0.9).cos()));
        let tp = turning_points(values, 0.2);
        let p = tp.as_slice();
        assert!(p.len() > 4);
        for w in p.windows(3) {
            assert!((w[1] - w[0]) * (w[2] - w[1]) < 0.0, "{p:?}");
        }
        assert!(p[1..].windows(2).all(|w| (w[1] - w[0]).abs() >= 0.2), "{p:?}");
    }

    #[test]
    fn a_full_buffer_keeps_the_first_points_and_says_so() {
        let values = (0..200).map(|i| if i % 2 == 0 { 0.0 } else { 1.0 });
        let tp = turning_points(values, 0.5);
        assert_eq!(tp.len, MAX_TURNING_POINTS);
        assert!(tp.truncated);
        assert_eq!(tp.as_slice()[..4], [0.0, 1.0, 0.0, 1.0]);
    }
}
