//! The wing fatigue estimate of NASA TN D-8080 §5.3 (seed 002 §5.3 \[S\], its form \[D\]): the wing
//! stress in proportion to the wing force, sigma = sigma_ref F / F_ref, and the S-N law
//! N = A sigma^-m (m = 5 in the TN, A in Pa^m), each landing's peak wing force taken as one fully
//! reversed cycle, as the TN takes the passive gear's.
//!
//! Over a group of landings (a campaign, or each value of its `[report] compare_by` input) two
//! lives follow: the life at the group's largest peak (the TN's estimate, every cycle at the
//! worst landing's stress), and the life by Miner's rule over the group's landings, 1 / the
//! weighted mean damage per landing, sum w_i / N_i over sum w_i, with N_i at landing i's own
//! peak. Against the group of the first value (the baseline: the passive gear of a pair, whose
//! `enabled` is 0) the wing-force ratio r gives the life ratio r^-m: (1/0.74)^5 = 4.51 in the TN.
//!
//! Pure arithmetic: `output::fatigue` streams `cases.parquet` through `GroupTally` and writes
//! `fatigue.json`; `validate::acolag` holds V8 with these same functions.

use serde::{Deserialize, Serialize};

/// The `[fatigue]` table of a campaign, in SI.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WingFatigue {
    /// sigma_ref: the wing stress at `reference_wing_force_n`, Pa (TN: 241 MPa at the passive
    /// gear's peak).
    pub reference_stress_pa: f64,
    /// F_ref: the wing force at which the wing sees `reference_stress_pa`, N.
    pub reference_wing_force_n: f64,
    /// A of N = A sigma^-m, Pa^m (TN: 2.76e46 Pa^5, from 241 MPa -> 34,000 cycles). Raising it
    /// lengthens every life in proportion.
    pub sn_coefficient: f64,
    /// m of N = A sigma^-m (TN: 5). Raising it makes the life more sensitive to the force.
    pub sn_exponent: f64,
}

impl WingFatigue {
    /// The wing stress at wing force `wing_force_n`, Pa: linear through (F_ref, sigma_ref).
    pub fn stress_pa(&self, wing_force_n: f64) -> f64 {
        self.reference_stress_pa * wing_force_n / self.reference_wing_force_n
    }

    /// Cycles to failure at fully reversed stress `stress_pa`: N = A sigma^-m.
    pub fn life_cycles(&self, stress_pa: f64) -> f64 {
        self.sn_coefficient * stress_pa.powf(-self.sn_exponent)
    }

    /// The damage of one cycle at wing force `wing_force_n`, 1 / N (0 at no force, where the
    /// life is infinite).
    pub fn damage(&self, wing_force_n: f64) -> f64 {
        self.stress_pa(wing_force_n.max(0.0)).powf(self.sn_exponent) / self.sn_coefficient
    }

    /// The life ratio of a wing force ratio r (a force over the baseline's): r^-m.
    pub fn life_ratio(&self, wing_force_ratio: f64) -> f64 {
        wing_force_ratio.powf(-self.sn_exponent)
    }
}

/// The landings of one group, summed in case order (the file's order: a merged file gives the
/// unsharded run's sums bit for bit).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GroupTally {
    /// Landings with a peak wing force.
    pub cases: u64,
    /// Their total weight (1 each without importance sampling).
    pub weight: f64,
    /// The weighted sum of their damages, 1 / N at each peak.
    pub damage: f64,
    /// Sums of w^2, w^2 d and w^2 d^2 over the landings (d the damage): the standard error.
    pub squares: [f64; 3],
    /// The weighted sum of their peak wing forces, N.
    pub wing_force_sum_n: f64,
    /// The largest peak wing force, N, and its case (the first in case order on a tie).
    pub largest: Option<(f64, u64)>,
    /// The largest stroke of the group's landings, m.
    pub max_stroke_m: Option<f64>,
}

impl GroupTally {
    /// Adds landing `case_id` with peak wing force `wing_force_n`, largest stroke `stroke_m` and
    /// weight `weight`.
    pub fn add(&mut self, f: &WingFatigue, case_id: u64, wing_force_n: f64, stroke_m: Option<f64>, weight: f64) {
        self.cases += 1;
        self.weight += weight;
        let d = f.damage(wing_force_n);
        self.damage += weight * d;
        let w2 = weight * weight;
        self.squares[0] += w2;
        self.squares[1] += w2 * d;
        self.squares[2] += w2 * d * d;
        self.wing_force_sum_n += weight * wing_force_n;
        if self.largest.is_none_or(|(v, _)| wing_force_n > v) {
            self.largest = Some((wing_force_n, case_id));
        }
        if let Some(s) = stroke_m {
            self.max_stroke_m = Some(self.max_stroke_m.map_or(s, |m| m.max(s)));
        }
    }

    /// The weighted mean damage per landing (`None` without landings).
    pub fn damage_per_landing(&self) -> Option<f64> {
        (self.weight > 0.0).then(|| self.damage / self.weight)
    }

    /// The relative standard error of `damage_per_landing`, the weighted (self-normalized)
    /// mean's: sqrt(sum w^2 (d - mean)^2) / sum w over the mean; the same for the life, to first
    /// order. `None` below two landings or without damage.
    pub fn damage_relative_error(&self) -> Option<f64> {
        let mean = self.damage_per_landing()?;
        if self.cases < 2 || mean <= 0.0 {
            return None;
        }
        let [w2, w2d, w2d2] = self.squares;
        let sum = (w2d2 - 2.0 * mean * w2d + mean * mean * w2).max(0.0);
        Some(sum.sqrt() / self.weight / mean)
    }

    /// The life by Miner's rule, landings: 1 / the mean damage per landing.
    pub fn spectrum_life_landings(&self) -> Option<f64> {
        self.damage_per_landing().map(|d| 1.0 / d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The TN's numbers: A = 34,000 x (241 MPa)^5, and the reference at the passive peak.
    fn tn() -> WingFatigue {
        WingFatigue {
            reference_stress_pa: 241e6,
            reference_wing_force_n: 29e3,
            sn_coefficient: 34_000.0 * 241e6f64.powi(5),
            sn_exponent: 5.0,
        }
    }

    #[test]
    fn the_law_and_its_ratio() {
        let f = tn();
        assert!((f.stress_pa(29e3) - 241e6).abs() < 1e-6);
        assert!((f.stress_pa(14.5e3) - 120.5e6).abs() < 1e-6);
        assert!((f.life_cycles(241e6) - 34_000.0).abs() < 1e-8);
        // Half the stress: 2^5 the life.
        assert!((f.life_cycles(120.5e6) / 34_000.0 - 32.0).abs() < 1e-12);
        assert!((f.life_ratio(0.74) - 4.506_521).abs() < 1e-6);
        assert!((f.damage(29e3) - 1.0 / 34_000.0).abs() < 1e-18);
        assert_eq!(f.damage(0.0), 0.0);
        assert_eq!(f.damage(-5.0), 0.0);
    }

    /// Miner's rule: one landing at 29 kN and three at half of it, weights 1 and 2 each.
    #[test]
    fn a_tally_weights_its_landings() {
        let f = tn();
        let mut t = GroupTally::default();
        t.add(&f, 7, 14.5e3, Some(0.1), 2.0);
        t.add(&f, 8, 29e3, Some(0.2), 1.0);
        t.add(&f, 9, 29e3, None, 1.0);
        assert_eq!(t.largest, Some((29e3, 8)), "a tie goes to the first case");
        assert_eq!((t.cases, t.weight, t.max_stroke_m), (3, 4.0, Some(0.2)));
        let d = (2.0 / 32.0 + 2.0) / 34_000.0 / 4.0;
        assert!((t.damage_per_landing().unwrap() - d).abs() < 1e-18);
        assert!((t.spectrum_life_landings().unwrap() - 1.0 / d).abs() < 1e-6);
        assert_eq!(GroupTally::default().spectrum_life_landings(), None);
        // Standard error: sqrt(sum w^2 (d - mean)^2) / sum w / mean, written out.
        let ds = [(2.0, 1.0 / 32.0 / 34_000.0), (1.0, 1.0 / 34_000.0), (1.0, 1.0 / 34_000.0)];
        let se = ds.iter().map(|(w, x)| w * w * (x - d) * (x - d)).sum::<f64>().sqrt() / 4.0 / d;
        assert!((t.damage_relative_error().unwrap() - se).abs() < 1e-12);
        let mut one = GroupTally::default();
        one.add(&f, 0, 29e3, None, 1.0);
        assert_eq!(one.damage_relative_error(), None);
    }
}
