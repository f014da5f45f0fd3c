//! Importance sampling: a campaign that draws its sink rates from a wide proposal and weights
//! each case by target density / proposal density estimates rare exceedances that a plain Monte
//! Carlo run of ten times the cases barely sees, and agrees with it and with the exact answer.
//!
//! The exact answer: with lift = weight and a fixed gear, the peak ground force grows strictly
//! with the sink rate, so P(F > level) = P(V > v) with F(v) = level, and P(V > v) is the closed
//! form of the truncated Weibull sink-rate distribution.

use std::fs::File;

use arrow_array::Array;
use arrow_array::cast::AsArray;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

use crate::common::{TempDir, column_f64, run_cmd};
use touchdown::model::params::LandingConditions;
use touchdown::shipped;
use touchdown::solver::{SolverOptions, simulate};

/// Sink rates: Rayleigh through Silsby's 1-in-1000 value with gusts (NACA Report 1214),
/// truncated to 0.1-3.658 m/s, as the shipped Monte Carlo campaign.
const TARGET: &str = r#"{ dist = "weibull", shape = 2.0, scale = 0.545, min = 0.1, max = 3.658 }"#;
const PROPOSAL: &str = r#"proposal = { dist = "uniform", min = 0.1, max = 3.658 }"#;

fn campaign(cases: u64, sink: &str) -> String {
    format!(
        "name = \"is\"\ngear = \"GEAR\"\ncases = {cases}\nseed = 20261212\n[inputs]\n\
         lift_factor = {{ dist = \"fixed\", value = 1.0 }}\nsink_rate_mps = {sink}\n"
    )
}

/// P(V > v) of the truncated Weibull sink rate, exactly.
fn sink_exceedance(v: f64) -> f64 {
    let cdf = |x: f64| 1.0 - (-(x / 0.545f64).powi(2)).exp();
    (cdf(3.658) - cdf(v)) / (cdf(3.658) - cdf(0.1))
}

/// The peak ground force of the gear landing at `sink` m/s with lift = weight.
fn peak_force(sink: f64) -> f64 {
    let g = shipped::gear("naca1154", &[]).unwrap().gear;
    let l = LandingConditions { sink_rate_mps: sink, lift_factor: 1.0, forward_speed_mps: 0.0 };
    simulate(&g, &l, &SolverOptions::default()).peaks.peak_ground_force_n
}

/// The sink rate whose peak ground force is `level` (bisection; the force grows with it).
fn sink_for(level: f64) -> f64 {
    let (mut lo, mut hi) = (0.1, 3.658);
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        if peak_force(mid) > level { hi = mid } else { lo = mid }
    }
    0.5 * (lo + hi)
}

#[test]
fn importance_sampling_agrees_with_plain_monte_carlo_and_the_exact_tail() {
    // The premise of the exact answer.
    let forces: Vec<f64> = (1..=12).map(|k| peak_force(0.3 * f64::from(k))).collect();
    assert!(forces.windows(2).all(|w| w[1] > w[0]), "peak force not increasing with sink rate: {forces:?}");

    let dir = TempDir::new("importance");
    let is_out = dir.path("is");
    let mc_out = dir.path("mc");
    let sampled = dir.campaign("is.toml", &campaign(6_000, &TARGET.replace(" }", &format!(", {PROPOSAL} }}"))));
    let plain = dir.campaign("mc.toml", &campaign(60_000, TARGET));
    for (c, out) in [(&sampled, &is_out), (&plain, &mc_out)] {
        let o = run_cmd(c, out, &["--quiet"]).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }

    // The weights average 1 over the proposal (their expectation).
    let w = column_f64(&is_out.join("cases.parquet"), "weight");
    let mean_w = w.iter().sum::<f64>() / w.len() as f64;
    assert!((mean_w - 1.0).abs() < 0.05, "mean weight {mean_w}");

    // The fatigue cycles are weighted too: the rainflow matrices' total weight is the cases'.
    let rainflow =
        ParquetRecordBatchReaderBuilder::try_new(File::open(is_out.join("rainflow.parquet")).unwrap()).unwrap();
    let kv = rainflow.metadata().file_metadata().key_value_metadata().unwrap();
    let total: f64 = kv
        .iter()
        .find(|k| k.key == "touchdown.rainflow.total_weight")
        .unwrap()
        .value
        .as_ref()
        .unwrap()
        .parse()
        .unwrap();
    let sum_w: f64 = w.iter().sum();
    assert!((total - sum_w).abs() <= 1e-9 * sum_w, "rainflow weight {total} against {sum_w}");

    // The importance-sampled exceedance curve of the peak ground force, with its intervals.
    let exc = is_out.join("exceedance.parquet");
    let metric: Vec<String> = {
        let builder = ParquetRecordBatchReaderBuilder::try_new(File::open(&exc).unwrap()).unwrap();
        builder
            .build()
            .unwrap()
            .flat_map(|b| {
                let b = b.unwrap();
                let c = b.column_by_name("metric").unwrap().as_string::<i32>().clone();
                (0..c.len()).map(move |i| c.value(i).to_string()).collect::<Vec<_>>()
            })
            .collect()
    };
    let (level, p, lo, hi) = (
        column_f64(&exc, "level"),
        column_f64(&exc, "exceedance_probability"),
        column_f64(&exc, "exceedance_probability_lo"),
        column_f64(&exc, "exceedance_probability_hi"),
    );
    let rows: Vec<usize> = (0..metric.len()).filter(|&i| metric[i] == "peak_ground_force_n").collect();
    let closest = |target: f64| {
        *rows
            .iter()
            .filter(|&&i| p[i] > 0.0)
            .min_by(|&&a, &&b| (p[a] / target).ln().abs().total_cmp(&(p[b] / target).ln().abs()))
            .unwrap()
    };

    // At about 1e-3 per landing, the plain run of ten times the cases sees some 60 exceedances:
    // the two estimates agree within their combined 95 % interval.
    let i = closest(1e-3);
    let mc_forces: Vec<f64> = column_f64(&mc_out.join("cases.parquet"), "peak_ground_force_n");
    let n = mc_forces.len() as f64;
    let p_mc = mc_forces.iter().filter(|&&f| f > level[i]).count() as f64 / n;
    let se_is = (hi[i] - lo[i]) / (2.0 * 1.96);
    let se_mc = (p_mc * (1.0 - p_mc) / n).sqrt();
    assert!(p_mc * n >= 20.0, "the plain run sees only {} exceedances", p_mc * n);
    assert!(
        (p[i] - p_mc).abs() <= 1.96 * (se_is * se_is + se_mc * se_mc).sqrt(),
        "at {} N: importance-sampled {} [{}, {}], plain {p_mc} (+- {se_mc})",
        level[i],
        p[i],
        lo[i],
        hi[i]
    );
    // And its error is less than half the plain run's for a tenth of the cases: the plain run
    // would need some 40 times as many cases for the same precision.
    assert!(se_is < se_mc / 2.0, "IS standard error {se_is} against plain {se_mc}");

    // Both levels against the exact tail, down to 1e-6 per landing, which the plain run
    // cannot see at all: within 3.3 standard errors (99.9 %).
    for target in [1e-3, 1e-6] {
        let i = closest(target);
        let exact = sink_exceedance(sink_for(level[i]));
        let se = (hi[i] - lo[i]) / (2.0 * 1.96);
        assert!(
            (p[i] - exact).abs() <= 3.3 * se,
            "at {} N: importance-sampled {} [{}, {}], exact {exact}",
            level[i],
            p[i],
            lo[i],
            hi[i]
        );
        assert!(hi[i] / lo[i] < 1.5, "interval [{}, {}] too wide at {target}", lo[i], hi[i]);
    }
}
