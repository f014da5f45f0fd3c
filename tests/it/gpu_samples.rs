//! Samples at given times (`solver::simulate_sampled`, `Engine::run_sampled`) on both paths: on
//! the CPU path they are the recorded history where their times are its rows' and leave the
//! rest of the outcome as it is; past a case's end they hold its end; the GPU path's leave the
//! f32 twin's (`single`) by less than f32 leaves f64, and the f64 reference's within the peak
//! metrics' tolerance.
//!
//! The GPU tests are ignored where `build.rs` finds no GPU driver, as in gpu_equivalence.rs.

use crate::common::Mix;
use touchdown::engine::{CpuEngine, Engine};
use touchdown::gpu::GpuEngine;
use touchdown::model::CaseInput;
use touchdown::model::params::{GearParams, LandingConditions, WingMode};
use touchdown::output::history::COLUMNS;
use touchdown::shipped;
use touchdown::solver::{HistoryRow, Method, Outcome, SolverOptions, simulate, simulate_sampled};

fn base(name: &str) -> GearParams {
    shipped::gear(name, &[]).expect("shipped gear").gear
}

/// Drops of NACA 1154's gear (some bouncing, so with exact flights), Theisen's, and the
/// TN D-8080 gear with a wing mode (the build with the optional states).
fn cases(n: u64) -> Vec<CaseInput> {
    (0..n)
        .map(|i| {
            let mut r = Mix(0x5A3E_0000 + i);
            let sink = r.uniform(1.0, 4.0);
            let mut landing = LandingConditions { sink_rate_mps: sink, lift_factor: 1.0, forward_speed_mps: 0.0 };
            let gear = match i % 4 {
                0 => base("naca1154"),
                1 => {
                    landing.lift_factor = r.uniform(0.6, 0.95);
                    base("naca1154")
                }
                2 => base("theisen"),
                _ => {
                    let mut g = base("tnd8080-elastic");
                    let m_w = r.uniform(150.0, 400.0);
                    let k_b = m_w * (2.0 * std::f64::consts::PI * r.uniform(4.0, 9.0)).powi(2);
                    g.wing =
                        Some(WingMode { mass_kg: m_w, stiffness_n_per_m: k_b, damping_n_s_per_m: 0.05 * k_b.sqrt() });
                    g
                }
            };
            CaseInput { gear, landing }
        })
        .collect()
}

/// Non-uniform times from before contact to past the end of most cases, s.
fn times() -> Vec<f64> {
    (0..400).map(|k| -1e-3 + 1.7e-3 * k as f64 + 3e-4 * (k % 3) as f64).collect()
}

/// The value of every history column but the time, in `COLUMNS` order.
fn channels(r: &HistoryRow) -> Vec<f64> {
    COLUMNS[1..].iter().map(|(_, _, get)| get(r)).collect()
}

/// A difference below this is no difference, in each column's unit (as gpu_equivalence.rs's
/// floors).
fn floor(unit: &str) -> f64 {
    match unit {
        "N" | "Pa" => 1.0,
        "m" => 1e-5,
        "m/s" => 1e-4,
        _ => 1e-3,
    }
}

/// `outcome` without its samples.
fn unsampled(o: &Outcome) -> Outcome {
    Outcome { samples: Vec::new(), ..o.clone() }
}

/// On the CPU path, a sample at a time of the recorded history (the steps' ends and middles,
/// the flights' rows) is that row, to the rounding of the interpolant at its ends (a middle is
/// the same evaluation, bit for bit); sampling leaves the rest of the outcome, history included,
/// as it is; a time before contact takes the start and a time past the end the end's row.
#[test]
fn cpu_samples_are_the_history_at_its_times_and_change_nothing_else() {
    let opts = SolverOptions { record_history: true, ..SolverOptions::default() };
    let (mut compared, mut flights) = (0, 0);
    for c in cases(24) {
        let full = simulate(&c.gear, &c.landing, &opts);
        let h = &full.history;
        // The rows at a time of their own (two rows share an event's time: before and after it).
        let rows: Vec<&HistoryRow> = (1..h.len())
            .filter(|&i| h[i].t_s > h[i - 1].t_s && h.get(i + 1).is_none_or(|n| n.t_s > h[i].t_s))
            .map(|i| &h[i])
            .collect();
        let mut t: Vec<f64> = vec![-0.5];
        t.extend(rows.iter().map(|r| r.t_s));
        t.extend([full.end_time_s + 0.1, full.end_time_s + 1.0]);
        let sampled = simulate_sampled(&c.gear, &c.landing, &opts, &t);
        assert_eq!(unsampled(&sampled), full, "sampling changed the outcome");
        let s = &sampled.samples;
        assert_eq!(s.len(), t.len());
        assert_eq!(s[0], HistoryRow { t_s: 0.0, ..h[0] }, "before contact: the start");
        let scale: Vec<f64> = COLUMNS[1..]
            .iter()
            .map(|(_, unit, get)| h.iter().map(|r| get(r).abs()).fold(floor(unit), f64::max))
            .collect();
        for (row, sample) in rows.iter().zip(&s[1..]) {
            assert_eq!(sample.t_s, row.t_s);
            for (k, (a, b)) in channels(sample).into_iter().zip(channels(row)).enumerate() {
                assert!(
                    (a - b).abs() <= 1e-9 * scale[k],
                    "{} at {} s: sample {a}, history {b}",
                    COLUMNS[k + 1].0,
                    row.t_s
                );
            }
            compared += 1;
        }
        flights += usize::from(full.impacts > 1);
        let end = s[s.len() - 1];
        assert_eq!(end.t_s, full.end_time_s, "past the end: the end's time");
        assert_eq!(s[s.len() - 2], end, "past the end: the end's row");
        assert_eq!(channels(&end)[..4], channels(&h[h.len() - 1])[..4], "the end's state");
    }
    assert!(compared > 1000 && flights > 0, "{compared} samples compared, {flights} cases with a bounce");
}

/// Relative differences of two outcomes' samples, channel by channel, each on the channel's
/// largest value in `reference` (a channel near zero at one time is not compared on its own
/// value there), with the times' own differences in s.
fn sample_differences(a: &[HistoryRow], reference: &[HistoryRow]) -> (Vec<f64>, f64) {
    let scale: Vec<f64> = COLUMNS[1..]
        .iter()
        .map(|(_, unit, get)| reference.iter().map(|r| get(r).abs()).fold(floor(unit), f64::max))
        .collect();
    let mut d = Vec::new();
    let mut dt: f64 = 0.0;
    for (x, y) in a.iter().zip(reference) {
        dt = dt.max((x.t_s - y.t_s).abs());
        d.extend(channels(x).iter().zip(channels(y)).zip(&scale).map(|((p, q), s)| (p - q).abs() / s));
    }
    (d, dt)
}

fn quantile(v: &mut [f64], q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q) as usize]
}

/// The GPU path's samples, at the default tolerance: the rest of its outcome is `run_batch`'s,
/// bit for bit, and they are the f64 reference's within the peak metrics' 5e-3 of each
/// channel's range (99.9 % of the values: a sample a hair from an event, such as the friction's
/// reversal, may fall on its other side in f32), with the times past the end within 1e-3 s.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn gpu_samples_match_the_f64_reference() {
    let cases = cases(400);
    let t = times();
    let opts = SolverOptions::default();
    let reference = CpuEngine { opts }.run_sampled(&cases, &t);
    let mut gpu = GpuEngine::new(None, opts).unwrap_or_else(|e| panic!("no usable GPU adapter: {e}"));
    let plain = gpu.run_batch(&cases);
    let on_gpu = gpu.run_sampled(&cases, &t);
    assert!(gpu.failure().is_none(), "the GPU device failed: {:?}", gpu.failure());
    assert_eq!(gpu.cases_recomputed_on_cpu(), 0, "cases handed back to the CPU");
    let (mut apart, mut dt_max) = (Vec::new(), 0.0f64);
    for i in 0..cases.len() {
        assert_eq!(unsampled(&on_gpu[i]), plain[i], "case {i}: sampling changed the GPU outcome");
        assert_eq!(on_gpu[i].samples.len(), t.len());
        assert_eq!(on_gpu[i].status, reference[i].status, "case {i}: status");
        let (g, dt) = sample_differences(&on_gpu[i].samples, &reference[i].samples);
        apart.extend(g);
        dt_max = dt_max.max(dt);
    }
    let (g50, g999, g_max) = (quantile(&mut apart, 0.5), quantile(&mut apart, 0.999), quantile(&mut apart, 1.0));
    eprintln!("{} cases on the GPU, {} sampled values", cases.len(), apart.len());
    eprintln!("GPU vs f64: median {g50:.2e}, 99.9 % {g999:.2e}, largest {g_max:.2e}; times apart by {dt_max:.2e} s");
    assert!(g999 <= 5e-3, "GPU samples leave the f64 reference by {g999:.2e} (99.9 %)");
    assert!(dt_max <= 1e-3, "the samples' times differ by {dt_max:.2e} s");
}

/// The GPU path's samples against the f32 twin's (`single`), at RK4's fixed step as in
/// gpu_equivalence.rs's twin test (where an adaptive step amplifies a rounding into another
/// step sequence, the port's errors and f32's are alike): the port's error (GPU vs twin) must be
/// the smaller, median and 99 %, than f32's own (twin vs f64) — were the sampling's mirror wrong,
/// the GPU would leave the twin by more than the twin leaves f64.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn gpu_samples_match_the_f32_twin() {
    use touchdown::single;
    use touchdown::single::model::reference::FromReference;
    let cases = cases(200);
    let t = times();
    let opts = SolverOptions { method: Method::Rk4 { dt_s: 1e-4 }, ..SolverOptions::default() };
    let reference = CpuEngine { opts }.run_sampled(&cases, &t);
    let mut gpu = GpuEngine::new(None, opts).unwrap_or_else(|e| panic!("no usable GPU adapter: {e}"));
    let on_gpu = gpu.run_sampled(&cases, &t);
    let twin_opts = single::solver::SolverOptions::from_reference(&opts);
    let t32: Vec<f32> = t.iter().map(|&x| x as f32).collect();
    assert_eq!(gpu.cases_recomputed_on_cpu(), 0, "cases handed back to the CPU");
    let (mut port, mut precision) = (Vec::new(), Vec::new());
    for (i, c) in cases.iter().enumerate() {
        let tc = single::model::CaseInput::from_reference(c);
        let twin = single::solver::simulate_sampled(&tc.gear, &tc.landing, &twin_opts, &t32);
        assert_eq!(twin.status as u32, on_gpu[i].status as u32, "case {i}: status");
        let twin_rows: Vec<HistoryRow> = twin.samples.iter().map(widen_row).collect();
        port.extend(sample_differences(&on_gpu[i].samples, &twin_rows).0);
        precision.extend(sample_differences(&twin_rows, &reference[i].samples).0);
    }
    let (p50, p99) = (quantile(&mut port, 0.5), quantile(&mut port, 0.99));
    let (r50, r99) = (quantile(&mut precision, 0.5), quantile(&mut precision, 0.99));
    eprintln!("{} cases on the GPU, {} sampled values", cases.len(), port.len());
    eprintln!("port (GPU vs f32 twin):      median {p50:.2e}, 99 % {p99:.2e}, largest {:.2e}", port[port.len() - 1]);
    eprintln!("precision (f32 twin vs f64): median {r50:.2e}, 99 % {r99:.2e}");
    assert!(p50 * 2.0 <= r50 && p99 <= r99, "the port's ({p50:.2e}, {p99:.2e}) beyond f32's ({r50:.2e}, {r99:.2e})");
}

/// The twin's row in f64.
fn widen_row(r: &touchdown::single::solver::HistoryRow) -> HistoryRow {
    HistoryRow {
        t_s: r.t_s.into(),
        z1_m: r.z1_m.into(),
        z2_m: r.z2_m.into(),
        v1_mps: r.v1_mps.into(),
        v2_mps: r.v2_mps.into(),
        stroke_m: r.stroke_m.into(),
        stroke_rate_mps: r.stroke_rate_mps.into(),
        ground_force_n: r.ground_force_n.into(),
        drag_force_n: r.drag_force_n.into(),
        strut_force_n: r.strut_force_n.into(),
        hydraulic_force_n: r.hydraulic_force_n.into(),
        air_force_n: r.air_force_n.into(),
        friction_force_n: r.friction_force_n.into(),
        normal_force_n: r.normal_force_n.into(),
        upper_accel_g: r.upper_accel_g.into(),
        lower_accel_g: r.lower_accel_g.into(),
        locked: r.locked.into(),
        fore_aft_deflection_m: r.fore_aft_deflection_m.into(),
        fore_aft_force_n: r.fore_aft_force_n.into(),
        wing_deflection_m: r.wing_deflection_m.into(),
        wing_force_n: r.wing_force_n.into(),
        dynamic_pressure_pa: r.dynamic_pressure_pa.into(),
        control_pressure_pa: r.control_pressure_pa.into(),
        valve_lift_m: r.valve_lift_m.into(),
        control_flow_lpm: r.control_flow_lpm.into(),
        control_volume_l: r.control_volume_l.into(),
        control_phase: r.control_phase.into(),
    }
}

/// The GPU path's samples of the ACOLAG active gear (`campaigns/gears/acolag-active.toml`, its
/// build with the control): 40 drops at 1.5-3.5 m/s, lift 0.85-1.0, every one on the GPU, the
/// statuses equal and the samples the f64 reference's within 5e-3 of each channel's range (99.9 %
/// of the values, as for the other gears), the control's flow, volume and phase among them. One
/// case may part from the reference (its own samples beyond 5e-3 in more than 1 % of the
/// values), and one does: at 2.77 m/s and lift 0.897 the spool crosses its centre late in the
/// ramp (0.178 s) and turns back at once; the f64 path injects briefly and bleeds again, while
/// on the GPU the valve stays shut from there on, and the roll-out that follows differs (its
/// peaks, before, agree within 1e-5).
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn gpu_samples_of_the_active_control_match_the_f64_reference() {
    let gear = base("acolag-active");
    let cases: Vec<CaseInput> = (0..40u64)
        .map(|i| {
            let mut r = Mix(0xAC5A_0000 + i);
            let landing = LandingConditions {
                sink_rate_mps: r.uniform(1.5, 3.5),
                lift_factor: r.uniform(0.85, 1.0),
                forward_speed_mps: 0.0,
            };
            CaseInput { gear, landing }
        })
        .collect();
    let t = times();
    let opts = SolverOptions::default();
    let reference = CpuEngine { opts }.run_sampled(&cases, &t);
    let mut gpu = GpuEngine::new(None, opts).unwrap_or_else(|e| panic!("no usable GPU adapter: {e}"));
    let on_gpu = gpu.run_sampled(&cases, &t);
    assert!(gpu.failure().is_none(), "the GPU device failed: {:?}", gpu.failure());
    assert_eq!(gpu.cases_recomputed_on_cpu(), 0, "active-control cases handed back to the CPU");
    let (mut apart, mut dt_max, mut phases, mut parted) = (Vec::new(), 0.0f64, 0, Vec::new());
    for i in 0..cases.len() {
        assert_eq!(on_gpu[i].status, reference[i].status, "case {i}: status");
        let (mut g, dt) = sample_differences(&on_gpu[i].samples, &reference[i].samples);
        dt_max = dt_max.max(dt);
        phases += on_gpu[i].samples.iter().filter(|r| r.control_phase > 0.0).count();
        if quantile(&mut g, 0.99) > 5e-3 {
            parted.push(i);
        } else {
            apart.extend(g);
        }
    }
    let (g50, g999) = (quantile(&mut apart, 0.5), quantile(&mut apart, 0.999));
    eprintln!("GPU vs f64: median {g50:.2e}, 99.9 % {g999:.2e}; {phases} samples with the control active");
    eprintln!("cases whose samples part from the reference: {parted:?}");
    assert!(parted.len() <= 1, "{} of {} cases part from the reference: {parted:?}", parted.len(), cases.len());
    assert!(phases > 0, "the control never active in the samples");
    assert!(g999 <= 5e-3, "GPU samples leave the f64 reference by {g999:.2e} (99.9 %)");
    assert!(dt_max <= 1e-3, "the samples' times differ by {dt_max:.2e} s");
}
