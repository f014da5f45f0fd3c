//! Rainflow cycle counting of a sequence of turning points, ASTM E1049-85 (reapproved 2017)
//! §5.4.4, the three-point method, with residual ranges counted as half cycles (§5.4.4 step 6).
//!
//! This is the counting alone: the turning points come from the integration
//! (`solver::turning`), and the ground-air-ground points are added by `fatigue::gag`.

/// One counted cycle: its range (max - min), mean ((max + min) / 2) and count (1 for a closed
/// cycle, 0.5 for a residual half cycle).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cycle {
    /// Range, in the unit of the points.
    pub range: f64,
    /// Mean, in the unit of the points.
    pub mean: f64,
    /// 1.0 (a closed cycle) or 0.5 (a half cycle of the residue).
    pub count: f64,
}

fn cycle(a: f64, b: f64, count: f64) -> Cycle {
    Cycle { range: (a - b).abs(), mean: 0.5 * (a + b), count }
}

/// The peaks and valleys of `points`: repeated values are dropped and each monotone run is
/// replaced by its end, so that the result alternates strictly. The first and last points are
/// kept (the ends of the record count as turning points in E1049).
pub fn reversals(points: impl IntoIterator<Item = f64>) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::new();
    for v in points {
        match out.as_slice() {
            [] => out.push(v),
            [.., b] if v == *b => {}
            [.., a, b] if (b - a) * (v - b) > 0.0 => *out.last_mut().expect("two points") = v,
            _ => out.push(v),
        }
    }
    out
}

/// The rainflow count of `points` (any sequence: it is reduced to its reversals first), in
/// the order E1049 counts them: closed cycles as they close, then the residue's half cycles
/// from its start.
pub fn rainflow(points: &[f64]) -> Vec<Cycle> {
    let mut cycles = Vec::new();
    // The points read and not yet discarded; its first point is the starting point S.
    let mut stack: Vec<f64> = Vec::new();
    for p in reversals(points.iter().copied()) {
        stack.push(p);
        // Step 2: X is the most recent range, Y the one before it.
        while stack.len() >= 3 {
            let n = stack.len();
            let x = (stack[n - 1] - stack[n - 2]).abs();
            let y = (stack[n - 2] - stack[n - 3]).abs();
            // Step 3: X < Y, read the next point.
            if x < y {
                break;
            }
            if n == 3 {
                // Step 5: Y contains S: half a cycle, and S moves to Y's second point.
                cycles.push(cycle(stack[0], stack[1], 0.5));
                stack.remove(0);
            } else {
                // Step 4: one cycle; Y's peak and valley are discarded.
                cycles.push(cycle(stack[n - 3], stack[n - 2], 1.0));
                stack.drain(n - 3..n - 1);
            }
        }
    }
    // Step 6: every range not counted is half a cycle.
    cycles.extend(stack.windows(2).map(|w| cycle(w[0], w[1], 0.5)));
    cycles
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sum of counts by range, ranges in ascending order.
    fn by_range(cycles: &[Cycle]) -> Vec<(f64, f64)> {
        let mut out: Vec<(f64, f64)> = Vec::new();
        let mut sorted = cycles.to_vec();
        sorted.sort_by(|a, b| a.range.total_cmp(&b.range));
        for c in sorted {
            match out.last_mut() {
                Some((r, n)) if *r == c.range => *n += c.count,
                _ => out.push((c.range, c.count)),
            }
        }
        out
    }

    /// ASTM E1049-85 Fig. 6 / X1: the load history -2, 1, -3, 5, -1, 3, -4, 4, -2. Expected
    /// counts from the standard's rainflow table (Fig. 6(f)) as reproduced by public
    /// implementations' tests (the Python `rainflow` package, iamlikeme/rainflow tests):
    /// range 3: 0.5, 4: 1.5, 6: 0.5, 8: 1.0, 9: 0.5. The means (qats.rainflow's docstring, same
    /// history): the closed cycle -1..3 has mean 1.
    #[test]
    fn astm_e1049_example() {
        let history = [-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0];
        let cycles = rainflow(&history);
        assert_eq!(by_range(&cycles), vec![(3.0, 0.5), (4.0, 1.5), (6.0, 0.5), (8.0, 1.0), (9.0, 0.5)]);
        let full: Vec<&Cycle> = cycles.iter().filter(|c| c.count == 1.0).collect();
        assert_eq!(full, vec![&Cycle { range: 4.0, mean: 1.0, count: 1.0 }]);
        let mut half_means: Vec<(f64, f64)> =
            cycles.iter().filter(|c| c.count == 0.5).map(|c| (c.range, c.mean)).collect();
        half_means.sort_by(|a, b| a.partial_cmp(b).unwrap());
        assert_eq!(half_means, vec![(3.0, -0.5), (4.0, -1.0), (6.0, 1.0), (8.0, 0.0), (8.0, 1.0), (9.0, 0.5)]);
    }

    #[test]
    fn reversals_merge_runs_and_repeats() {
        assert_eq!(reversals([0.0, 0.0, 1.0, 2.0, 2.0, 1.5, 3.0, 3.0]), vec![0.0, 2.0, 1.5, 3.0]);
        assert_eq!(reversals([5.0]), vec![5.0]);
        assert!(reversals([]).is_empty());
        assert!(rainflow(&[1.0, 1.0]).is_empty());
    }

    /// A small deterministic generator for the invariants below.
    fn series(seed: u64, n: usize) -> Vec<f64> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                ((s >> 33) as f64 / (1u64 << 31) as f64) * 10.0 - 5.0
            })
            .collect()
    }

    /// Invariants of any rainflow count: every reversal pair is counted once (the half-cycle
    /// count is half the number of ranges between reversals), the largest range is the total
    /// excursion max - min, and every cycle lies within [min, max].
    #[test]
    fn invariants_over_random_histories() {
        for seed in 0..200 {
            let h = series(seed, 1 + (seed as usize % 40));
            let r = reversals(h.iter().copied());
            let cycles = rainflow(&h);
            let halves: f64 = cycles.iter().map(|c| 2.0 * c.count).sum();
            assert_eq!(halves, r.len().saturating_sub(1) as f64, "seed {seed}");
            let (lo, hi) = h.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
            let largest = cycles.iter().map(|c| c.range).fold(0.0, f64::max);
            if r.len() > 1 {
                assert_eq!(largest, hi - lo, "seed {seed}");
            }
            for c in &cycles {
                assert!(c.mean - c.range / 2.0 >= lo - 1e-12 && c.mean + c.range / 2.0 <= hi + 1e-12);
            }
        }
    }

    /// A closed cycle inserted into a history is counted once more and leaves the rest alone.
    #[test]
    fn an_inserted_small_cycle_is_one_more_full_cycle() {
        let base = [0.0, 10.0, 2.0];
        let with = [0.0, 6.0, 5.0, 10.0, 2.0];
        let (a, b) = (rainflow(&base), rainflow(&with));
        let mut extra = b.clone();
        for c in &a {
            let k = extra.iter().position(|x| x == c).expect("the base cycles are still counted");
            extra.remove(k);
        }
        assert_eq!(extra, vec![Cycle { range: 1.0, mean: 5.5, count: 1.0 }]);
    }
}
