//! The GPU path on the software adapter (or any adapter): over 10,000 cases spread across the
//! parameter space of the shipped gears, every status matches the f64 reference, every peak metric
//! is within 5e-3 relative and 99 % of cases within 1e-3; a rerun is bit-identical; a lost device
//! falls back to the CPU.
//!
//! The GPU tests skip when no adapter opens, and fail instead when `CI=true` or
//! `TOUCHDOWN_REQUIRE_GPU=1` (CI installs lavapipe, so they really run there).

use touchdown::engine::{CaseInput, CpuEngine, Engine};
use touchdown::gpu::GpuEngine;
use touchdown::model::params::{GearParams, LandingConditions, OrificeTable, TireLaw};
use touchdown::shipped;
use touchdown::solver::{Outcome, SolverOptions};

fn gpu_required() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true") || std::env::var("TOUCHDOWN_REQUIRE_GPU").is_ok_and(|v| v == "1")
}

fn gpu_or_skip() -> Option<GpuEngine> {
    match GpuEngine::new(None, SolverOptions::default()) {
        Ok(g) => Some(g),
        Err(e) if !gpu_required() => {
            eprintln!("skip: {e}");
            None
        }
        Err(e) => panic!("a GPU adapter is required here (CI or TOUCHDOWN_REQUIRE_GPU): {e}"),
    }
}

/// SplitMix64: a small, fixed generator so the case set never changes with a dependency.
struct Mix(u64);

impl Mix {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn uniform(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

fn base(name: &str) -> GearParams {
    shipped::gear(name, &[]).expect("shipped gear").gear
}

/// The families of the parameter space, each stressing one part of the model.
const FAMILIES: [&str; 9] = [
    "naca1154 (Fig. 3b tire: bottoming regime, hysteresis), sink 0.5-4.5 m/s",
    "naca1154 hard landings that bottom the strut",
    "naca1154 lift below weight: rebound, lift-off and bounce",
    "inclined strut with bearing and seal friction, spin-up drag",
    "static friction that keeps the strut from breaking out",
    "metering pin and rebound orifice",
    "naca1154-fig3a tire",
    "theisen: no air spring, dead-zone linear tire",
    "tire table and scattered masses, C_d and n",
];

fn case(i: u64) -> CaseInput {
    let mut r = Mix(0x5EED_0000 + i);
    let family = (i % FAMILIES.len() as u64) as usize;
    let mut gear = base(match family {
        6 => "naca1154-fig3a",
        7 => "theisen",
        _ => "naca1154",
    });
    let mut landing =
        LandingConditions { sink_rate_mps: r.uniform(0.5, 4.5), lift_factor: 1.0, forward_speed_mps: 0.0 };
    let s = &mut gear.strut;
    match family {
        1 => landing.sink_rate_mps = r.uniform(4.0, 5.5),
        2 => landing.lift_factor = r.uniform(0.5, 0.95),
        3 => {
            s.inclination_rad = r.uniform(-0.15, 0.2);
            let mu = r.uniform(0.0, 0.15);
            s.upper_bearing_friction = mu;
            s.lower_bearing_friction = mu;
            s.upper_bearing_static_friction = mu * r.uniform(1.0, 1.5);
            s.lower_bearing_static_friction = mu * r.uniform(1.0, 1.5);
            s.seal_friction_n = r.uniform(0.0, 1500.0);
            landing.forward_speed_mps = r.uniform(0.0, 80.0);
            landing.lift_factor = r.uniform(0.7, 1.0);
        }
        4 => {
            s.inclination_rad = r.uniform(0.1, 0.25);
            s.upper_bearing_static_friction = r.uniform(0.5, 1.5);
            s.lower_bearing_static_friction = r.uniform(0.5, 1.5);
            landing.sink_rate_mps = r.uniform(0.05, 0.6);
        }
        5 => {
            let a0 = s.orifice.area_m2[0];
            let mut t = OrificeTable::constant(a0 * r.uniform(1.0, 1.4));
            t.len = 4;
            for k in 0..4 {
                t.stroke_m[k] = s.max_stroke_m * k as f64 / 3.0;
                t.area_m2[k] = a0 * (1.4 - 0.25 * k as f64) * r.uniform(0.9, 1.1);
            }
            s.orifice = t;
            s.extension_orifice_area_m2 = Some(a0 * r.uniform(0.3, 1.0));
            s.extension_discharge_coefficient = r.uniform(0.6, 0.9);
            landing.lift_factor = r.uniform(0.7, 1.0);
        }
        8 => {
            // A table with the shape of the Fig. 3(b) loading curve.
            let deflection_m = [0.0, 0.02, 0.05, 0.08, 0.11, 0.13, 0.15];
            let stiff = r.uniform(0.8, 1.2);
            let mut d = [0.0; 24];
            let mut f = [0.0; 24];
            for (k, z) in deflection_m.iter().enumerate() {
                d[k] = *z;
                f[k] = stiff * 2.0e5 * z * (1.0 + 30.0 * z * z / (0.15 * 0.15) * z);
            }
            gear.tire.law = TireLaw::Table { len: deflection_m.len(), deflection_m: d, force_n: f };
            gear.mass.upper_kg *= r.uniform(0.8, 1.2);
            gear.mass.lower_kg *= r.uniform(0.8, 1.2);
            gear.strut.discharge_coefficient = r.uniform(0.6, 1.0);
            gear.strut.extension_discharge_coefficient = gear.strut.discharge_coefficient;
            gear.strut.polytropic_exponent = if r.next() < 0.1 { 0.0 } else { r.uniform(1.0, 1.4) };
            landing.lift_factor = r.uniform(0.8, 1.1);
        }
        _ => {}
    }
    CaseInput { gear, landing }
}

/// Metrics compared, with the magnitude below which a difference counts as absolute (a drag load
/// of 0 N, a stroke rate of 0 m/s).
const COMPARED: [(&str, f64); 10] = [
    ("peak_ground_force_n", 1.0),
    ("peak_strut_force_n", 1.0),
    ("peak_upper_accel_g", 1e-3),
    ("peak_lower_accel_g", 1e-3),
    ("max_stroke_m", 1e-5),
    ("max_tire_deflection_m", 1e-5),
    ("max_stroke_rate_mps", 1e-4),
    ("max_upper_displacement_m", 1e-5),
    ("peak_drag_force_n", 1.0),
    ("strut_efficiency", 1e-3),
];

/// Largest relative difference of the compared metrics, with the metric's name.
fn worst(cpu: &Outcome, gpu: &Outcome) -> (f64, &'static str) {
    let (c, g) = (cpu.metrics(), gpu.metrics());
    let mut w = (0.0, "");
    for (name, floor) in COMPARED {
        let find = |m: &[(&str, Option<f64>)]| m.iter().find(|(k, _)| *k == name).and_then(|(_, v)| *v);
        let (Some(a), Some(b)) = (find(&c), find(&g)) else {
            assert_eq!(find(&c).is_some(), find(&g).is_some(), "{name}: null on one side only");
            continue;
        };
        let rel = (a - b).abs() / a.abs().max(floor);
        if rel > w.0 {
            w = (rel, name);
        }
    }
    w
}

/// Compare the GPU with the CPU reference on the cases of `families` among the first `n`.
fn compare(families: &[usize], n: u64) {
    let cases: Vec<CaseInput> =
        (0..n).filter(|i| families.contains(&((i % FAMILIES.len() as u64) as usize))).map(case).collect();
    compare_cases(&cases, |i| FAMILIES[i % FAMILIES.len()]);
}

/// Compare the GPU with the CPU reference on `cases`; `family` names case i in messages.
fn compare_cases(cases: &[CaseInput], family: impl Fn(usize) -> &'static str) {
    let Some(mut gpu) = gpu_or_skip() else { return };
    let n = cases.len();
    let cpu_out = CpuEngine { opts: SolverOptions::default() }.run_batch(cases);
    let gpu_out = gpu.run_batch(cases);
    assert!(gpu.failure().is_none(), "the GPU device failed: {:?}", gpu.failure());
    // Long cases (bounces to the 2 s limit) exceed lavapipe's loop budget and come back to the
    // CPU (about 10 % of this set); they must stay a minority, or the GPU path is not doing the
    // work. Issue 3 wants them on the GPU too.
    let handed_back = gpu.cases_recomputed_on_cpu();
    eprintln!("{handed_back} of {n} cases computed on the CPU (beyond the adapter's loop budget)");
    assert!(handed_back * 8 <= n as u64, "{handed_back} of {n} cases handed back to the CPU");
    let mut status_count = std::collections::BTreeMap::new();
    let mut within_1e3 = 0;
    let mut worst_all = (0.0, "", 0);
    let mut over = Vec::new();
    let mut worst_energy = 0.0f64;
    let mismatched: Vec<String> = (0..cases.len())
        .filter(|&i| cpu_out[i].status != gpu_out[i].status)
        .map(|i| {
            let (c, g) = (&cpu_out[i], &gpu_out[i]);
            format!(
                "case {i} ({}): cpu {} by {} at {:.4} s, gpu {} by {} at {:.4} s after {} steps, {} rejected",
                family(i),
                c.status.as_str(),
                c.end_reason.as_str(),
                c.end_time_s,
                g.status.as_str(),
                g.end_reason.as_str(),
                g.end_time_s,
                g.steps,
                g.rejected_steps
            )
        })
        .collect();
    assert!(
        mismatched.is_empty(),
        "{} status mismatches:\n{}",
        mismatched.len(),
        mismatched[..mismatched.len().min(20)].join("\n")
    );
    for (i, (c, g)) in cpu_out.iter().zip(&gpu_out).enumerate() {
        *status_count.entry(c.status.as_str()).or_insert(0) += 1;
        let (w, name) = worst(c, g);

        if w <= 1e-3 {
            within_1e3 += 1;
        }
        if w > worst_all.0 {
            worst_all = (w, name, i);
        }
        if w > 5e-3 {
            let pick = |o: &Outcome| o.metrics().iter().find(|(k, _)| *k == name).and_then(|(_, v)| *v);
            over.push(format!("case {i}: {name} cpu {:?} gpu {:?} ({})", pick(c), pick(g), c.end_reason.as_str()));
        }
        if c.status.has_values() {
            worst_energy = worst_energy.max(g.energy_error.abs());
        }
    }
    eprintln!("statuses {status_count:?}; worst {:.2e} ({} in case {})", worst_all.0, worst_all.1, worst_all.2);
    let frac = within_1e3 as f64 / n as f64;
    // The energy balance closes in f32 too (its work integrals run over up to 2 s of bounces).
    eprintln!("worst GPU energy residual {worst_energy:.2e}");
    assert!(worst_energy < 1e-2, "GPU energy residual {worst_energy}");
    eprintln!("within 1e-3: {:.4}", frac);
    eprintln!("{} cases beyond 5e-3:\n{}", over.len(), over[..over.len().min(12)].join("\n"));
    assert!(worst_all.0 <= 5e-3, "case {}: {} differs by {:.2e}", worst_all.2, worst_all.1, worst_all.0);
    assert!(frac >= 0.99, "only {frac:.4} of cases within 1e-3");
    let second = gpu.run_batch(cases);
    assert!(
        gpu_out.iter().zip(&second).all(|(a, b)| a == b),
        "the same input twice on the GPU must give bit-identical output"
    );
}

fn naca_drops(n: usize) -> Vec<CaseInput> {
    let gear = base("naca1154");
    (0..n)
        .map(|i| CaseInput {
            gear,
            landing: LandingConditions {
                sink_rate_mps: 1.0 + 3.0 * i as f64 / (n - 1) as f64,
                lift_factor: 1.0,
                forward_speed_mps: 0.0,
            },
        })
        .collect()
}

/// The shader builds on the adapter and a batch gives one result per case, each a status the
/// engine knows, with finite values; the same input twice gives bit-identical output.
#[test]
fn gpu_batch_runs_and_is_deterministic() {
    let Some(mut gpu) = gpu_or_skip() else { return };
    let cases = naca_drops(200);
    let a = gpu.run_batch(&cases);
    let b = gpu.run_batch(&cases);
    assert_eq!(gpu.cases_recomputed_on_cpu(), 0, "the GPU path fell back: {:?}", gpu.failure());
    assert_eq!(a.len(), cases.len());
    assert!(a.iter().all(|o| o.steps > 0 && o.metrics().iter().all(|(_, v)| v.is_none_or(f64::is_finite))));
    assert!(a == b, "the same input twice on the GPU must give bit-identical output");
}

/// A device lost mid-campaign: the batch is recomputed on the CPU reference path and counted.
#[test]
fn lost_device_batches_are_recomputed_on_the_cpu() {
    let Some(mut gpu) = gpu_or_skip() else { return };
    let cases = naca_drops(64);
    gpu.destroy_device();
    let out = gpu.run_batch(&cases);
    assert!(gpu.failure().is_some());
    assert_eq!(gpu.cases_recomputed_on_cpu(), 64);
    assert_eq!(out, CpuEngine { opts: SolverOptions::default() }.run_batch(&cases));
}

/// The NACA 1154 gear at lift = weight over the sink rates of the bench (1-4 m/s): every case is
/// computed on the GPU, every status matches and every peak lies within 1e-3 of the f64 reference.
#[test]

fn gpu_matches_cpu_reference_on_naca1154_drops() {
    let Some(mut gpu) = gpu_or_skip() else { return };
    let cases = naca_drops(256);
    let cpu = CpuEngine { opts: SolverOptions::default() }.run_batch(&cases);
    let out = gpu.run_batch(&cases);
    assert_eq!(gpu.cases_recomputed_on_cpu(), 0, "the GPU path fell back: {:?}", gpu.failure());
    for (i, (c, g)) in cpu.iter().zip(&out).enumerate() {
        assert_eq!(c.status, g.status, "case {i}");
        let (w, name) = worst(c, g);
        assert!(w <= 1e-3, "case {i}: {name} differs by {w:.2e}");
    }
}

/// The whole parameter space, as issue 3 asks.
#[test]

fn gpu_matches_cpu_reference_over_10000_cases() {
    compare(&(0..FAMILIES.len()).collect::<Vec<_>>(), 10_008);
}

/// Wahi's strut model (seed 004): the shipped `wahi-example` gear, with its Reynolds-dependent
/// C_d1, its diametral-clearance pin and its snubber (Merritt's C_d2, or a constant one in one
/// case of four), over sink rates and lift below weight (rebounds, lift-off, bounces), with the
/// viscosity (warm to very cold oil: Re from about 10 to 1e5), K and the snubber orifices
/// scattered. The criteria of the 10,000-case test.
#[test]
fn gpu_matches_cpu_reference_on_wahi_struts() {
    let base = base("wahi-example");
    let cases: Vec<CaseInput> = (0..320u64)
        .map(|i| {
            let mut r = Mix(0x3A41_0000 + i);
            let mut gear = base;
            let s = &mut gear.strut;
            s.oil_viscosity_pa_s *= r.uniform(0.5, 60.0);
            let w = s.wahi_discharge.as_mut().expect("Wahi's law");
            w.compression_kinetic_heads = r.uniform(1.1, 1.6);
            w.orifice_length_m *= r.uniform(0.3, 3.0);
            let sn = s.snubber.as_mut().expect("a snubber");
            sn.extension.area_m2 *= r.uniform(0.5, 2.0);
            if i % 4 == 3 {
                sn.discharge_coefficient = Some(r.uniform(0.6, 0.8));
            }
            let landing = LandingConditions {
                sink_rate_mps: r.uniform(0.5, 4.0),
                // Lift below weight gives bounces to the time limit, which exceed lavapipe's
                // loop budget (the pin table's loop runs at every evaluation): one case in eight.
                lift_factor: if i % 8 == 5 { r.uniform(0.5, 0.9) } else { r.uniform(0.9, 1.0) },
                forward_speed_mps: 0.0,
            };
            CaseInput { gear, landing }
        })
        .collect();
    compare_cases(&cases, |i| if i % 4 == 3 { "wahi-example, constant C_d2" } else { "wahi-example, Merritt C_d2" });
}
