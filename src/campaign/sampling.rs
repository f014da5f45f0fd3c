//! The generator of case inputs: case i's values are a pure function of (campaign, seed, i).
//!
//! Case i owns the random stream `ChaCha8Rng::seed_from_u64(seed)` with `set_stream(i)`. Every
//! input, in sorted key order, takes exactly one 64-bit word of it, whether it uses it or not
//! (fixed and grid inputs do not), so changing one input's distribution leaves the draws of the
//! others alone. The word becomes a uniform `u = (w >> 12 + 0.5) / 2^52` in (0, 1), and the
//! value is the distribution's inverse CDF at `u`.
//!
//! Latin hypercube (`sampling = "latin_hypercube"`): over the campaign's N cases, input j puts
//! case i in stratum `pi_j(i)`, where `pi_j` is a permutation of 0..N keyed by (seed, j): a
//! 4-round Feistel network on the next power of 4 above N, cycle-walked back into 0..N. Then
//! `u = (pi_j(i) + u_i) / N`, so each stratum of each input holds exactly one case, and any
//! shard computes its cases alone.
//!
//! Saltelli (`sampling = "saltelli"`, the sample of `touchdown sensitivity`): with k scattered
//! (not fixed) inputs, case `c` is row `r = c / (k + 2)` of matrix `m = c mod (k + 2)`: m = 0 is
//! the base matrix A, m = 1 the base matrix B, m = 2 + i the matrix AB_i, A with the i-th
//! scattered input's column from B. Row r owns the stream `set_stream(r)`; every input, in sorted
//! key order, takes two words of it, A's and then B's, so a row's k + 2 cases share their draws
//! and each case still computes alone. Grid inputs and importance sampling are refused there.
//!
//! Grid inputs form a full factorial: with G the product of the grid sizes, case i takes grid
//! point `i mod G`, the last grid key (in sorted order) varying fastest; cases `k G .. (k+1) G`
//! are repeat k, with the random inputs drawn anew.

use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};

use super::distributions::{Distribution, U_MAX, U_MIN};

/// How the uniform numbers of a campaign are spread.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sampling {
    /// Independent draws (the default).
    MonteCarlo,
    /// Latin hypercube over the campaign's cases, per input.
    LatinHypercube,
    /// The base matrices A and B and the matrices AB_i of a Sobol sensitivity analysis.
    Saltelli,
}

impl Sampling {
    /// The name used in campaign files and manifests.
    pub fn as_str(self) -> &'static str {
        match self {
            Sampling::MonteCarlo => "monte_carlo",
            Sampling::LatinHypercube => "latin_hypercube",
            Sampling::Saltelli => "saltelli",
        }
    }

    /// The sampling of name `name` (as `as_str` writes it).
    pub fn parse(name: &str) -> Option<Sampling> {
        [Sampling::MonteCarlo, Sampling::LatinHypercube, Sampling::Saltelli].into_iter().find(|s| s.as_str() == name)
    }
}

/// The Saltelli matrix of case `case` with `scattered` scattered inputs, and its row: matrix 0
/// is A, 1 is B, 2 + i is AB_i.
pub fn saltelli_place(case: u64, scattered: usize) -> (usize, u64) {
    let per_row = scattered as u64 + 2;
    ((case % per_row) as usize, case / per_row)
}

/// The uniform number in (0, 1) of one 64-bit word.
pub fn unit(word: u64) -> f64 {
    ((word >> 12) as f64 + 0.5) * (1.0 / 4_503_599_627_370_496.0)
}

/// SplitMix64's finalizer: a fast, well-mixed 64-bit hash.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A permutation of 0..n keyed by `key`, evaluated one index at a time.
#[derive(Clone, Copy, Debug)]
pub struct Permutation {
    n: u64,
    half_bits: u32,
    key: u64,
}

impl Permutation {
    /// The permutation of 0..n for `key`.
    pub fn new(n: u64, key: u64) -> Self {
        let bits = 64 - n.saturating_sub(1).leading_zeros();
        Permutation { n, half_bits: bits.div_ceil(2).max(1), key }
    }

    fn feistel(&self, x: u64) -> u64 {
        let mask = (1u64 << self.half_bits) - 1;
        let (mut left, mut right) = (x >> self.half_bits, x & mask);
        for round in 0..4u64 {
            let f = mix(self.key ^ (round << 58) ^ right) & mask;
            (left, right) = (right, left ^ f);
        }
        (left << self.half_bits) | right
    }

    /// The image of `i` (< n).
    pub fn apply(&self, i: u64) -> u64 {
        let mut x = self.feistel(i);
        while x >= self.n {
            x = self.feistel(x);
        }
        x
    }
}

/// Draws the inputs of any case of a campaign.
#[derive(Clone, Debug)]
pub struct Sampler {
    root: ChaCha8Rng,
    dists: Vec<Distribution>,
    /// Per input, the importance-sampling proposal its value is drawn from, if any.
    proposals: Vec<Option<Distribution>>,
    /// Per input, its LHS permutation (Latin hypercube only; None for fixed and grid inputs).
    strata: Vec<Option<Permutation>>,
    /// The draws' streams: the cases, or with paired draws the grid's passes.
    streams: u64,
    grid_size: u64,
    /// Whether every point of a pass over the grid takes the same draws (`stream`).
    paired: bool,
    sampling: Sampling,
    /// The indices of the scattered (not fixed) inputs, in sorted key order.
    scattered: Vec<usize>,
}

impl Sampler {
    /// The sampler of a campaign: its inputs' distributions in sorted key order with their
    /// proposals, its seed, case count (a multiple of the grid's size) and sampling, and
    /// whether the grid's points are paired (`stream`).
    pub fn new(
        dists: Vec<Distribution>,
        proposals: Vec<Option<Distribution>>,
        seed: u64,
        cases: u64,
        sampling: Sampling,
        paired: bool,
    ) -> Self {
        let grid_size: u64 = dists.iter().filter_map(|d| d.grid_values()).map(|v| v.len() as u64).product();
        let streams = if paired { cases / grid_size } else { cases };
        let strata = dists
            .iter()
            .enumerate()
            .map(|(j, d)| {
                let random = !matches!(d, Distribution::Fixed(_) | Distribution::Grid(_));
                (sampling == Sampling::LatinHypercube && random)
                    .then(|| Permutation::new(streams, mix(seed ^ mix(j as u64 + 1))))
            })
            .collect();
        let scattered = (0..dists.len()).filter(|&j| !matches!(dists[j], Distribution::Fixed(_))).collect();
        Sampler {
            root: ChaCha8Rng::seed_from_u64(seed),
            dists,
            proposals,
            strata,
            streams,
            grid_size,
            paired,
            sampling,
            scattered,
        }
    }

    /// The indices of the scattered (not fixed) inputs, in sorted key order: the columns of
    /// the Saltelli matrices.
    pub fn scattered(&self) -> &[usize] {
        &self.scattered
    }

    /// Case `case` of a Saltelli sample (no grids, no proposals: `Campaign::load` refuses them).
    fn draw_saltelli(&self, case: u64, out: &mut [f64]) {
        let (matrix, row) = saltelli_place(case, self.scattered.len());
        let from_b = match matrix {
            0 => None,
            1 => Some(usize::MAX),
            m => Some(self.scattered[m - 2]),
        };
        let mut rng = self.root.clone();
        rng.set_stream(row);
        for (j, d) in self.dists.iter().enumerate() {
            let (a, b) = (unit(rng.next_u64()), unit(rng.next_u64()));
            let u = if from_b == Some(usize::MAX) || from_b == Some(j) { b } else { a };
            out[j] = d.quantile(u);
        }
    }

    /// The product of the grid sizes (1 without grid inputs).
    pub fn grid_size(&self) -> u64 {
        self.grid_size
    }

    /// The random stream of case `case`'s draws (its scattered inputs, then a random runway's
    /// phases): its own, or with paired draws its pass's over the grid, `case / grid_size`, so
    /// that every point of the grid lands the same draws (common random numbers) and the grid's
    /// values differ by themselves alone.
    pub fn stream(&self, case: u64) -> u64 {
        if self.paired { case / self.grid_size } else { case }
    }

    /// Writes the inputs of case `case` into `out` (one per input, in sorted key order), and
    /// with importance sampling its weight after them.
    pub fn draw(&self, case: u64, out: &mut [f64]) {
        if self.sampling == Sampling::Saltelli {
            return self.draw_saltelli(case, out);
        }
        let stream = self.stream(case);
        let mut rng = self.root.clone();
        rng.set_stream(stream);
        let mut point = case % self.grid_size;
        // Grid digits from the last grid input (fastest) backwards.
        for (j, d) in self.dists.iter().enumerate().rev() {
            if let Some(values) = d.grid_values() {
                let n = values.len() as u64;
                out[j] = values[(point % n) as usize];
                point /= n;
            }
        }
        let mut weight = 1.0;
        for (j, d) in self.dists.iter().enumerate() {
            let u = unit(rng.next_u64());
            if d.grid_values().is_some() {
                continue;
            }
            let u = match &self.strata[j] {
                Some(p) => ((p.apply(stream) as f64 + u) / self.streams as f64).clamp(U_MIN, U_MAX),
                None => u,
            };
            out[j] = match &self.proposals[j] {
                None => d.quantile(u),
                Some(q) => {
                    let x = q.quantile(u);
                    weight *= d.density(x).unwrap_or(0.0) / q.density(x).unwrap_or(1.0);
                    x
                }
            };
        }
        if self.proposals.iter().any(Option::is_some) {
            out[self.dists.len()] = weight;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn permutations_are_bijections() {
        for n in [1u64, 2, 3, 7, 64, 1000, 4097] {
            let p = Permutation::new(n, 12345 + n);
            let mut seen = vec![false; n as usize];
            for i in 0..n {
                let j = p.apply(i) as usize;
                assert!(!seen[j], "n = {n}: {j} twice");
                seen[j] = true;
            }
        }
    }

    #[test]
    fn units_stay_inside_the_open_interval() {
        assert_eq!(unit(0), U_MIN);
        assert_eq!(unit(u64::MAX), U_MAX);
    }

    #[test]
    fn grid_enumerates_the_full_factorial_last_key_fastest() {
        let dists = vec![
            Distribution::Grid(vec![1.0, 2.0]),
            Distribution::Uniform { min: 0.0, max: 1.0 },
            Distribution::Grid(vec![10.0, 20.0, 30.0]),
        ];
        let s = Sampler::new(dists, vec![None, None], 7, 12, Sampling::MonteCarlo, false);
        assert_eq!(s.grid_size(), 6);
        let mut out = [0.0; 3];
        let mut points = Vec::new();
        for case in 0..12 {
            s.draw(case, &mut out);
            points.push((out[0], out[2]));
        }
        let one: Vec<(f64, f64)> = [1.0, 2.0].iter().flat_map(|&a| [10.0, 20.0, 30.0].map(|b| (a, b))).collect();
        assert_eq!(points[..6], one[..]);
        assert_eq!(points[6..], one[..], "the second repeat enumerates the grid again");
    }

    /// Paired draws: each pass over the grid lands one draw of the scattered inputs at every
    /// point, the passes independent; a Latin hypercube then stratifies the passes, and without
    /// pairing the points of a pass draw apart.
    #[test]
    fn paired_points_of_a_pass_share_their_draws() {
        let dists = || {
            vec![
                Distribution::Uniform { min: 0.0, max: 1.0 },
                Distribution::Grid(vec![0.0, 1.0]),
                Distribution::Uniform { min: 10.0, max: 20.0 },
            ]
        };
        let draws = |s: &Sampler| -> Vec<[f64; 3]> {
            (0..40)
                .map(|case| {
                    let mut out = [0.0; 3];
                    s.draw(case, &mut out);
                    out
                })
                .collect()
        };
        for sampling in [Sampling::MonteCarlo, Sampling::LatinHypercube] {
            let d = draws(&Sampler::new(dists(), vec![None; 3], 7, 40, sampling, true));
            for (pass, pair) in d.chunks(2).enumerate() {
                assert_eq!((pair[0][1], pair[1][1]), (0.0, 1.0));
                assert_eq!((pair[0][0], pair[0][2]), (pair[1][0], pair[1][2]), "{sampling:?} pass {pass}");
            }
            let firsts: Vec<f64> = d.chunks(2).map(|p| p[0][0]).collect();
            assert!(firsts.windows(2).all(|w| w[0] != w[1]), "{sampling:?}: the passes draw apart");
            if sampling == Sampling::LatinHypercube {
                // One pass in each twentieth of the first input's range.
                let mut strata: Vec<usize> = firsts.iter().map(|u| (u * 20.0) as usize).collect();
                strata.sort_unstable();
                assert_eq!(strata, (0..20).collect::<Vec<_>>());
            }
            let apart = draws(&Sampler::new(dists(), vec![None; 3], 7, 40, sampling, false));
            assert!(apart.chunks(2).all(|p| p[0][0] != p[1][0]), "{sampling:?}: unpaired points draw apart");
            if sampling == Sampling::MonteCarlo {
                assert_eq!(apart[0], d[0], "the first case is the same either way");
            }
        }
    }

    #[test]
    fn saltelli_matrices_share_their_rows_and_swap_one_column() {
        let dists = vec![
            Distribution::Uniform { min: 0.0, max: 1.0 },
            Distribution::Fixed(5.0),
            Distribution::Uniform { min: 10.0, max: 20.0 },
        ];
        let rows = 3u64;
        let s = Sampler::new(dists, vec![None; 3], 9, rows * 4, Sampling::Saltelli, false);
        assert_eq!(s.scattered(), [0, 2]);
        let case = |c: u64| {
            let mut out = [0.0; 3];
            s.draw(c, &mut out);
            out
        };
        for r in 0..rows {
            let [a, b, ab0, ab2] = [0, 1, 2, 3].map(|m| case(r * 4 + m));
            assert_eq!(saltelli_place(r * 4 + 3, 2), (3, r));
            assert!(a[0] != b[0] && a[2] != b[2], "A and B are drawn apart");
            assert_eq!([a[1], b[1]], [5.0, 5.0]);
            assert_eq!(ab0, [b[0], 5.0, a[2]], "AB_0 is A with the first scattered column of B");
            assert_eq!(ab2, [a[0], 5.0, b[2]], "AB_1 is A with the second scattered column of B");
            assert_ne!(a, case((r + 1) % rows * 4), "rows are drawn apart");
        }
    }
}
