//! A campaign's fatigue spectrum: each case's turning points, closed by its ground-air-ground
//! (GAG) states, rainflow-counted and binned into a range x mean matrix per force, weighted by
//! the case's probability.
//!
//! - GAG (ground-air-ground): before counting, the airborne state (no ground load) is put
//!   before the landing's turning points and the static 1 g ground state after them, so that
//!   the once-per-flight excursion ground - air - ground closes. For the ground force these
//!   are 0 and W = (m1 + m2) g. For the strut they are the frictionless static axial force
//!   (F_v - m2 g) cos(phi) for those ground loads: -m2 g cos(phi) (the strut holds the wheel
//!   in the air) and m1 g cos(phi) (it carries the upper mass on the ground, without lift).
//! - Units: every value is divided by the case's W, so that the bins are the same for every
//!   case, batch, shard and device: 0.1 W wide, ranges from 0 to `RANGE_MAX_W` and means from
//!   `MEAN_MIN_W` to `MEAN_MAX_W`, each with open bins beyond (under- and overflow).
//! - Weights: each case counts with its weight (1 unless importance sampling gives another);
//!   `cycles_per_1000_landings` divides by the total weight of the counted cases.

use super::rainflow::{rainflow, reversals};
use crate::model::params::GearParams;
use crate::solver::turning::TURNING_GATE_W;
use crate::units::G;

/// Bins per unit of W (bins 0.1 W wide).
pub const BINS_PER_W: usize = 10;
/// Upper end of the last closed range bin, W.
pub const RANGE_MAX_W: usize = 8;
/// Lower end of the first closed mean bin, W.
pub const MEAN_MIN_W: i32 = -2;
/// Upper end of the last closed mean bin, W.
pub const MEAN_MAX_W: i32 = 6;

const RANGE_BINS: usize = RANGE_MAX_W * BINS_PER_W + 1; // + overflow
const MEAN_BINS: usize = (MEAN_MAX_W - MEAN_MIN_W) as usize * BINS_PER_W + 2; // + under and overflow

/// The counted forces, in matrix order.
pub const FORCES: [&str; 2] = ["ground_force", "strut_force"];

/// The static weight on the gear W = (m1 + m2) g, N: the unit of the bins.
pub fn static_weight_n(gear: &GearParams) -> f64 {
    (gear.mass.upper_kg + gear.mass.lower_kg) * G
}

/// The GAG states of a case's gear, N: (airborne, static on the ground) of each of `FORCES`.
pub fn gag_states(gear: &GearParams) -> [(f64, f64); 2] {
    let (m1, m2) = (gear.mass.upper_kg, gear.mass.lower_kg);
    let cos_phi = gear.strut.inclination_rad.cos();
    [(0.0, static_weight_n(gear)), (-m2 * G * cos_phi, m1 * G * cos_phi)]
}

/// Turning points within this distance of a GAG state (W) are that state: the ground force at
/// a lift-off is 0 but for the rounding of the event's location (1e-14 W on the CPU path, 0 on
/// the GPU's), which would otherwise put the lift-off-to-ground half cycle of 1 W on either side
/// of that bin edge. Far below the recorders' gate and the matrix's 0.1 W bins.
const GAG_ROUNDING_W: f64 = 1e-6;

/// The counting sequence of one force, in units of `weight_n`: the airborne state, the
/// turning points (N), the static state, as reversals. A turning point within the recorders'
/// gate of a GAG state is that state (a landing with lift = weight starts in the airborne one),
/// so that a difference in the last digit makes no extra reversal; an inner one within
/// `GAG_ROUNDING_W` of either state is that state.
pub fn counting_sequence(turning_points_n: &[f64], gag: (f64, f64), weight_n: f64) -> Vec<f64> {
    let gate = TURNING_GATE_W * weight_n;
    let mut tp = turning_points_n;
    if tp.first().is_some_and(|v| (v - gag.0).abs() < gate) {
        tp = &tp[1..];
    }
    if tp.last().is_some_and(|v| (v - gag.1).abs() < gate) {
        tp = &tp[..tp.len() - 1];
    }
    let snap = |v: f64| [gag.0, gag.1].into_iter().find(|s| (v - s).abs() < GAG_ROUNDING_W * weight_n).unwrap_or(v);
    let all = std::iter::once(gag.0).chain(tp.iter().map(|&v| snap(v))).chain([gag.1]);
    reversals(all.map(|v| v / weight_n))
}

/// One nonzero bin of the matrix: bounds in W (`None`: open) and weighted cycles.
#[derive(Clone, Debug, PartialEq)]
pub struct Bin {
    /// `ground_force` or `strut_force`.
    pub force: &'static str,
    /// Lower range bound, W.
    pub range_low_w: f64,
    /// Upper range bound, W (`None` for the overflow bin).
    pub range_high_w: Option<f64>,
    /// Lower mean bound, W (`None` for the underflow bin).
    pub mean_low_w: Option<f64>,
    /// Upper mean bound, W (`None` for the overflow bin).
    pub mean_high_w: Option<f64>,
    /// Weighted cycles (half cycles count 0.5).
    pub cycles: f64,
}

/// The weighted range x mean matrices of a campaign, summed case by case.
#[derive(Clone, Debug, PartialEq)]
pub struct RangeMeanMatrix {
    cycles: Vec<f64>,
    /// Total weight of the counted cases.
    pub weight: f64,
    /// Cases counted.
    pub cases: u64,
    /// Counted cases whose turning points were truncated (a full buffer).
    pub truncated_cases: u64,
}

impl Default for RangeMeanMatrix {
    fn default() -> Self {
        RangeMeanMatrix {
            cycles: vec![0.0; FORCES.len() * RANGE_BINS * MEAN_BINS],
            weight: 0.0,
            cases: 0,
            truncated_cases: 0,
        }
    }
}

fn range_bin(range_w: f64) -> usize {
    ((range_w * BINS_PER_W as f64).floor() as usize).min(RANGE_BINS - 1)
}

fn mean_bin(mean_w: f64) -> usize {
    let k = ((mean_w - f64::from(MEAN_MIN_W)) * BINS_PER_W as f64).floor();
    if k < 0.0 { 0 } else { (k as usize + 1).min(MEAN_BINS - 1) }
}

impl RangeMeanMatrix {
    /// Counts one case: the counting sequences (W) of each of `FORCES`, its weight, and whether
    /// its turning points were truncated.
    pub fn add_case(&mut self, sequences: [&[f64]; 2], weight: f64, truncated: bool) {
        for (f, seq) in sequences.iter().enumerate() {
            for c in rainflow(seq) {
                let i = (f * RANGE_BINS + range_bin(c.range)) * MEAN_BINS + mean_bin(c.mean);
                self.cycles[i] += weight * c.count;
            }
        }
        self.weight += weight;
        self.cases += 1;
        self.truncated_cases += u64::from(truncated);
    }

    /// The nonzero bins, force by force, by range then mean.
    pub fn bins(&self) -> Vec<Bin> {
        // Edges as integers over BINS_PER_W, so that they print exactly (0.3, not 0.30000000000000004).
        let edge = |k: usize| k as f64 / BINS_PER_W as f64;
        let mean_edge = |k: usize| (MEAN_MIN_W * BINS_PER_W as i32 + k as i32) as f64 / BINS_PER_W as f64;
        let mut out = Vec::new();
        for (i, &cycles) in self.cycles.iter().enumerate() {
            if cycles == 0.0 {
                continue;
            }
            let (f, r, m) = (i / (RANGE_BINS * MEAN_BINS), i / MEAN_BINS % RANGE_BINS, i % MEAN_BINS);
            out.push(Bin {
                force: FORCES[f],
                range_low_w: edge(r),
                range_high_w: (r + 1 < RANGE_BINS).then(|| edge(r + 1)),
                mean_low_w: (m > 0).then(|| mean_edge(m - 1)),
                mean_high_w: (m + 1 < MEAN_BINS).then(|| mean_edge(m)),
                cycles,
            });
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_are_fixed_in_units_of_w() {
        assert_eq!(range_bin(0.0), 0);
        assert_eq!(range_bin(0.15), 1);
        assert_eq!(range_bin(7.99), 79);
        assert_eq!(range_bin(8.0), 80);
        assert_eq!(range_bin(1e9), 80);
        assert_eq!(mean_bin(-2.5), 0);
        assert_eq!(mean_bin(-2.0), 1);
        assert_eq!(mean_bin(0.05), 21);
        assert_eq!(mean_bin(6.0), MEAN_BINS - 1);
    }

    /// A first or last turning point within the gate (0.02 W) of its GAG state is that state:
    /// an f32 rounding of the airborne strut force makes no reversal. An inner one is a GAG
    /// state only within a rounding (1e-6 W).
    #[test]
    fn gag_states_absorb_turning_points_within_the_gate() {
        let (w, gag) = (1000.0, (-50.0, 950.0));
        let seq = counting_sequence(&[-50.001, 3000.0, -60.0, 940.0], gag, w);
        assert_eq!(seq, vec![-0.05, 3.0, -0.06, 0.95]);
        let seq = counting_sequence(&[-80.0, 3000.0, 200.0], gag, w);
        // 0.03 W from the airborne state is beyond the gate: the record starts there.
        assert_eq!(seq, vec![-0.05, -0.08, 3.0, 0.2, 0.95]);
        // A lift-off's ground force off 0 by a rounding is the airborne state: the half cycle
        // back to the ground state is 1 W exactly.
        let (w, gag) = (1000.0, (0.0, 1000.0));
        let seq = counting_sequence(&[3000.0, 1.4e-5, 2000.0, 1e-2], gag, w);
        assert_eq!(seq, vec![0.0, 3.0, 0.0, 2.0, 1e-5, 1.0]);
    }

    /// A landing with one peak P = 3 W between the GAG points 0 and 1 W: half a cycle 0..P and
    /// half a cycle P..1 W (E1049's residue), each weighted.
    #[test]
    fn one_peak_gives_the_two_gag_half_cycles() {
        let w = 1000.0;
        let seq = counting_sequence(&[0.0, 3000.0, 200.0], (0.0, w), w);
        assert_eq!(seq, vec![0.0, 3.0, 0.2, 1.0]);
        let mut m = RangeMeanMatrix::default();
        m.add_case([&seq, &[]], 2.0, false);
        m.add_case([&[0.0, 3.0, 1.0], &[]], 1.0, true);
        let bins = m.bins();
        let at = |lo: f64, mean: f64| bins.iter().find(|b| b.range_low_w == lo && b.mean_low_w == Some(mean));
        // Range 3 (0 -> 3, mean 1.5) from both cases: 0.5 * 2 + 0.5 * 1.
        assert_eq!(at(3.0, 1.5).map(|b| b.cycles), Some(1.5));
        assert_eq!((m.weight, m.cases, m.truncated_cases), (3.0, 2, 1));
        let total: f64 = bins.iter().map(|b| b.cycles).sum();
        // Case 1: 0, 3, 0.2, 1 has three half ranges; case 2: two.
        assert_eq!(total, 2.0 * 1.5 + 1.0);
        assert!(bins.iter().all(|b| (b.range_high_w.unwrap() - b.range_low_w - 0.1).abs() < 1e-12));
    }
}
