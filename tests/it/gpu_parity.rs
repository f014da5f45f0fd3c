//! Parity of the CPU/GPU mirror function by function. Every WGSL function tagged
//! `// mirrors <Rust path>` in `shaders/*.wgsl` runs in one dispatch on thousands of random
//! arguments over physically meaningful ranges (a fixed seed, 64 gears drawn around the shipped
//! ones), through test entry points appended to the assembled shader source, so the real
//! functions are tested, not copies; each result is compared with the Rust function it mirrors,
//! evaluated in f64 on the same f32-rounded arguments. A mismatch names the function, its worst
//! argument and the two values (tolerances: `Tol`).
//!
//! Two tests need no GPU: every tag names a Rust item that exists, and every tagged function
//! has a parity case here or a stated reason why not (`NOT_HERE`).
//!
//! The GPU test is ignored where `build.rs` finds no GPU driver, and runs (and fails without
//! one) under `CI=true` or `TOUCHDOWN_REQUIRE_GPU=1`.

use std::collections::BTreeSet;
use std::f64::consts::LN_2;
use std::fmt::Write;
use std::path::Path;

use crate::common::Mix;
use touchdown::gpu::context::{instance, open_device, pick_adapter};
use touchdown::gpu::layout::GearParams as GpuGear;
use touchdown::gpu::{Precision, Variant, shader_source_every_method};
use touchdown::model::CaseInput;
use touchdown::model::active_control::{self, ControlMode};
use touchdown::model::band_pass::{self, ValveState};
use touchdown::model::brake;
use touchdown::model::forces::{
    CaseConstants, Forces, bending_force_n, controlled_orifice_force_n, derivative, drag_force_n, evaluate,
    fit_friction_n, fore_aft_loads, ground_contact, locked_strut_force_n, static_friction_n, valve_drive,
    valve_jacobian, valve_state,
};
use touchdown::model::ground::{self, Bump, ContourShape};
use touchdown::model::params::{
    ActiveControl, BandPass, Brake, GearParams, HpChamber, LandingConditions, MAX_TIRE_SEGMENTS, OrificeTable, Snubber,
    SnubberPath, TireLaw, TireSegment, WahiDischarge,
};
use touchdown::model::state::{Discrete, N_CONTROL, N_CONTROL_STATE, N_STATE, Phase, active_states, ix};
use touchdown::model::strut;
use touchdown::model::tire::{self, TireMemory};
use touchdown::shipped;
use touchdown::solver::events::{Direction, N_EVENTS, crossed, event_values, would_stick};
use touchdown::solver::ode::{
    Block, BlockLu, Dense, Dopri5Step, RosenbrockStep, dopri5_step, error_norm_of, rk4_step, ros34pw2_step,
    rosenbrock_step_factor, step_factor,
};
use touchdown::solver::peaks::{N_METRICS, PeakTracker, metric, parabola_vertex};
use touchdown::solver::turning::{MAX_TURNING_POINTS, TurningRecorder};

/// Samples per function: one dispatch of 64 workgroups.
const SAMPLES: usize = 4096;
/// Gears in the pool; sample `i` uses gear `i % N_GEARS`.
const N_GEARS: usize = 64;
/// f32's unit roundoff, 2^-24: the relative error of one correctly rounded operation.
const U: f64 = 5.960_464_477_539_063e-8;

// ---- The gears -------------------------------------------------------------------------------

const SHIPPED: [&str; 9] = [
    "naca1154",
    "naca1154-fig3a",
    "theisen",
    "wahi-example",
    "acolag",
    "tnd8080-elastic",
    "a3j1",
    "naca1154-rollout",
    "naca1154-rough-runway",
];

/// The band-pass valve of the A3J-1 gear (`campaigns/gears/a3j1-band-pass.toml`).
fn a3j1_valve() -> BandPass {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("campaigns/gears/a3j1-band-pass.toml");
    let gear = touchdown::gear::load_gear(&path, &[]).expect("the band-pass gear").gear;
    gear.strut.band_pass.expect("a band-pass valve")
}

/// The high-pressure chamber of the F4H-1 gear (`campaigns/gears/f4h1.toml`) and that gear's
/// hydraulic area and stroke.
fn f4h1_chamber() -> (HpChamber, f64, f64) {
    let strut = shipped::gear("f4h1", &[]).expect("the F4H-1 gear").gear.strut;
    (strut.hp_chamber.expect("the F4H-1's chamber"), strut.hydraulic_area_m2, strut.max_stroke_m)
}

/// The gear pool: each shipped gear as it is, then with the parts the shipped gears lack or
/// have only once (a metering pin with a rebound orifice, bearing, seal and fit friction on an
/// inclined strut, a tire table, a snubber with a constant C_d, cosine and tabulated bumps under
/// a footprint, a wing mode and fore-aft compliance), each scattered a little. Every A3J-1 gear
/// and the later ACOLAG ones have the band-pass valve (11 of the 64), the A3J-1's with its own
/// chamber volumes, the ACOLAG's with them scaled to its stroke and area; a third of them locked.
/// Those of rounds 0, 2 and 4 to 6 (8 of the 11) have the F4H-1's high-pressure chamber scaled
/// to their stroke and area, 3 of them blocked.
fn gear_pool() -> Vec<GearParams> {
    let valve = a3j1_valve();
    let (chamber, chamber_area, chamber_stroke) = f4h1_chamber();
    (0..N_GEARS)
        .map(|i| {
            let mut r = Mix(0x9A81_0000 + i as u64);
            let mut g = shipped::gear(SHIPPED[i % SHIPPED.len()], &[]).expect("shipped gear").gear;
            let name = SHIPPED[i % SHIPPED.len()];
            if name == "a3j1" || (name == "acolag" && i / SHIPPED.len() >= 3) {
                let mut bp = valve;
                if name == "acolag" {
                    let (stroke, area) = (g.strut.max_stroke_m / 0.508, g.strut.hydraulic_area_m2 / 0.013_179);
                    let t = &mut bp.dynamic_volume;
                    for k in 0..t.len {
                        t.stroke_m[k] *= stroke;
                        t.volume_m3[k] *= stroke * area;
                    }
                }
                bp.bulk_modulus_pa *= r.uniform(0.8, 1.2);
                bp.valve_gain_m *= r.uniform(0.5, 1.5);
                bp.preload_n *= r.uniform(0.7, 1.3);
                bp.plunger_damping_n_s_per_m *= r.uniform(0.5, 2.0);
                bp.locked = i % 3 == 0;
                g.strut.band_pass = Some(bp);
            }
            g.mass.upper_kg *= r.uniform(0.8, 1.2);
            g.mass.lower_kg *= r.uniform(0.8, 1.2);
            let s = &mut g.strut;
            let round = i / SHIPPED.len();
            if round % 2 == 1 {
                let a0 = s.orifice.area_m2[0];
                let mut t = OrificeTable::constant(a0 * r.uniform(1.0, 1.4));
                t.len = 5;
                for k in 0..t.len {
                    t.stroke_m[k] = s.max_stroke_m * k as f64 / 4.0;
                    t.area_m2[k] = a0 * (1.4 - 0.2 * k as f64) * r.uniform(0.9, 1.1);
                }
                s.orifice = t;
                s.extension_orifice_area_m2 = Some(a0 * r.uniform(0.3, 1.0));
                s.extension_discharge_coefficient = r.uniform(0.6, 0.9);
            }
            if round >= 1 {
                s.inclination_rad = r.uniform(-0.15, 0.25);
                s.upper_bearing_friction = r.uniform(0.0, 0.15);
                s.lower_bearing_friction = r.uniform(0.0, 0.15);
                s.upper_bearing_static_friction = s.upper_bearing_friction * r.uniform(1.0, 1.5);
                s.lower_bearing_static_friction = s.lower_bearing_friction * r.uniform(1.0, 1.5);
                s.seal_friction_n = r.uniform(0.0, 1500.0);
                s.upper_bearing_fit_force_n = r.uniform(0.0, 800.0);
                s.lower_bearing_fit_force_n = r.uniform(0.0, 800.0);
            }
            if round == 2 {
                let path =
                    |r: &mut Mix, a: f64| SnubberPath { area_m2: a, count: 4.0, length_m: r.uniform(0.004, 0.01) };
                s.snubber = Some(Snubber {
                    annulus_area_m2: r.uniform(1e-3, 2e-3),
                    compression: path(&mut r, 2.5e-4),
                    extension: path(&mut r, 3e-5),
                    discharge_coefficient: Some(r.uniform(0.6, 0.9)),
                });
                s.oil_viscosity_pa_s = r.uniform(0.005, 0.02);
            }
            if round == 3 {
                // The Fig. 3(b) loading curve's shape, as a table.
                let (n, top) = (9, r.uniform(0.12, 0.2));
                let (mut d, mut f) = ([0.0; 24], [0.0; 24]);
                for k in 0..n {
                    let z = top * k as f64 / (n - 1) as f64;
                    (d[k], f[k]) = (z, 2.0e5 * z * (1.0 + 30.0 * (z / top).powi(2) * z));
                }
                g.tire.law = TireLaw::Table { len: n, deflection_m: d, force_n: f };
            }
            if round == 4 {
                // A dead zone: every loading segment offset.
                if let TireLaw::Segments { len, loading, .. } = &mut g.tire.law {
                    let z0 = r.uniform(0.002, 0.01);
                    for seg in &mut loading[..*len] {
                        *seg = TireSegment::new(seg.k, seg.z0_m + z0, seg.r);
                    }
                }
            }
            let ground = &mut g.ground;
            if round >= 2 && ground.bump_len == 0 && ground.wave_len == 0 {
                ground.shape = [ContourShape::Cosine, ContourShape::Table, ContourShape::Envelope][round % 3];
                ground.bump_len = 1 + i % 3;
                for (k, b) in ground.bumps[..ground.bump_len].iter_mut().enumerate() {
                    let height_m = if ground.shape == ContourShape::Envelope { 0.04 } else { r.uniform(-0.05, 0.08) };
                    *b = Bump { start_m: 2.0 + 3.0 * k as f64, length_m: r.uniform(0.3, 1.5), height_m };
                }
                ground.contour_len = 5;
                let heights = [0.0, 0.02, 0.05, 0.01, 0.0];
                for (k, h) in heights.iter().enumerate() {
                    ground.contour_distance_m[k] = ground.bumps[0].length_m.min(0.3) * k as f64 / 4.0;
                    ground.contour_height_m[k] = *h;
                }
                ground.footprint_half_length_m = r.uniform(0.0, 0.15);
                ground.footprint_centre_share = r.uniform(0.3, 1.0);
                if r.next() < 0.5 {
                    ground.met_at_stroke_m = Some(r.uniform(0.02, 0.2));
                }
                if r.next() < 0.5 {
                    ground.roll_distance_m = Some(r.uniform(20.0, 80.0));
                }
            }
            if round == 5 {
                g.wing = Some(touchdown::model::params::WingMode {
                    mass_kg: g.mass.upper_kg * r.uniform(0.1, 0.3),
                    stiffness_n_per_m: r.uniform(1e5, 6e5),
                    damping_n_s_per_m: r.uniform(100.0, 2000.0),
                });
                g.fore_aft = Some(touchdown::model::params::ForeAft {
                    stiffness_n_per_m: r.uniform(2e5, 8e5),
                    damping_n_s_per_m: r.uniform(100.0, 2000.0),
                });
            }
            if g.strut.band_pass.is_some() && round != 1 && round != 3 {
                // Drawn last, so that the draws above are those of the pool without chambers.
                let (stroke, area) = (g.strut.max_stroke_m / chamber_stroke, g.strut.hydraulic_area_m2 / chamber_area);
                g.strut.hp_chamber = Some(HpChamber {
                    piston_area_m2: chamber.piston_area_m2 * area,
                    gas_volume_m3: chamber.gas_volume_m3 * area * stroke * r.uniform(0.8, 1.2),
                    precharge_abs_pa: chamber.precharge_abs_pa * r.uniform(0.7, 1.3),
                    polytropic_exponent: r.uniform(1.0, 1.3),
                    contact_stroke_m: chamber.contact_stroke_m * stroke * r.uniform(0.6, 1.0),
                    blocked: round % 3 == 2,
                });
            }
            if i % 4 == 1 && g.tire.wheel_inertia_kg_m2 > 0.0 && g.strut.band_pass.is_none() {
                // A braked wheel, set without a draw, so that the draws above are those of the
                // pool without brakes.
                g.brake = Some(Brake {
                    max_torque_n_m: 1000.0 * (1 + i % 5) as f64,
                    apply_time_s: 0.02 * (i % 3) as f64,
                    rise_time_s: 0.05 + 0.05 * (i % 4) as f64,
                    peak_friction: 0.7 + 0.02 * (i % 6) as f64,
                    peak_slip: 0.1 + 0.01 * (i % 7) as f64,
                    locked_friction: 0.5,
                    antiskid_slip: 0.08,
                    antiskid_band: 0.03 + 0.01 * (i % 3) as f64,
                });
            }
            if i % 8 == 5 {
                // A drop platform (TN D-8080's A-DROP-OSC), set without a draw, so that the draws
                // above are those of the pool without platforms.
                g.ground.platform_half_amplitude_m = 0.0254 * (1 + i % 3) as f64;
                g.ground.platform_frequency_hz = 5.0 + (i % 11) as f64;
            }
            g
        })
        .collect()
}

// ---- The cases ---------------------------------------------------------------------------

/// The largest difference a comparison accepts, `rel |rust| + floor scale + abs`, with `scale` the
/// largest |rust| of that result over all samples: `rel` covers the rounding of the arguments,
/// the gear's parameters and the evaluation (each a few units of `U`, amplified by the
/// function's condition), `floor` the absolute error near a zero the function passes through
/// (a sum of terms of opposite sign, which in f32 keeps the error of its largest terms).
#[derive(Clone, Copy, Debug)]
struct Tol {
    rel: f64,
    floor: f64,
    /// An absolute floor, in the result's units (0 but for results of a known scale).
    abs: f64,
}

/// A few operations: 16 U, relative and of the result's scale (each argument's and parameter's
/// rounding and a chain of up to a dozen operations, each within U).
const TIGHT: Tol = Tol { rel: 16.0 * U, floor: 16.0 * U, abs: 0.0 };
/// A whole evaluation of the forces, an event function or a step: hundreds of operations, the
/// friction solve's division, accelerations that are differences of forces of a similar size
/// (z2'' = g + (F_s cos phi + F_N sin phi - F_v) / m2), powers of the tire's and air's laws.
const MODEL: Tol = Tol { rel: 256.0 * U, floor: 256.0 * U, abs: 0.0 };
/// Results of a large condition number: the air spring near exhaustion, where 1 - A_a s / V_0
/// keeps only the digits f32 has beyond its cancellation, raised to the polytropic power; a
/// short wave's phase k x over a long roll, some 10^3 rad, which f32 resolves to 6e-5; a
/// Rosenbrock step's state, whose stages solve I - h gamma J on the valve's stiff block (the
/// plunger's lift within 1e-4 of f64's, as the f32 twin's on the CPU: 3.4e-5).
const CONDITIONED: Tol = Tol { rel: 4096.0 * U, floor: 4096.0 * U, abs: 0.0 };
/// A peak's time, in sample steps: the vertex of a parabola through three samples lies within
/// about 1 % of a step of the true peak, and where a refined value nearly ties the best so far,
/// f32 and f64 may keep different (equally good) vertices.
const PEAK_TIME: Tol = Tol { rel: 0.0, floor: 0.0, abs: 0.01 };
/// An error estimate over h (|k1| + |k7|), the size of its terms: a difference of the stages'
/// derivatives, whose rounding in f32 is a few U of h |k| per operation, whatever the error.
const ERROR_ESTIMATE: Tol = Tol { rel: 0.0, floor: 0.0, abs: 256.0 * U };
/// A Rosenbrock step's error estimate over the size of its terms, h (|k1| + |k_end|) + |y1 - y0|:
/// its stages solve I - h gamma J on the valve's block, whose condition (h gamma |J| up to 1e4,
/// the plunger's lift coupled to pressures by 1e9) the f32 rounding of the state and of J is
/// amplified by, and the estimate is a difference of the stages. In f32 it keeps some 1e-2 of
/// the terms' size in the plunger's lift, on the CPU too: the f32 twin's estimate of the lift in
/// one such step is 1.1e-8 m where f64's is 1.5e-9 m, in an increment of 1.2e-6 m.
const STIFF_ERROR_ESTIMATE: Tol = Tol { rel: 0.0, floor: 0.0, abs: 524_288.0 * U };
/// Booleans and codes: exact.
const EXACT: Tol = Tol { rel: 0.0, floor: 0.0, abs: 0.0 };

/// One mirrored function (or a few that only make sense together) on random arguments.
struct Parity {
    /// The WGSL functions it tests, by name.
    tests: &'static [&'static str],
    /// The entry point's statements: `input(k)` reads argument k, `put(k, v)` writes result k.
    wgsl: &'static str,
    /// The results of a sample, in order: what each is and how many.
    results: &'static [(&'static str, usize)],
    /// The arguments of one sample for a gear.
    args: fn(&mut Mix, &GearParams) -> Vec<f64>,
    /// The Rust function on a gear and the (f32-rounded) arguments, in f64.
    rust: fn(&GearParams, &[f64]) -> Vec<f64>,
    /// Whether the sample's gear has what the function needs (a snubber, a bump).
    applies: fn(&GearParams) -> bool,
    /// How far the GPU's results may be from Rust's.
    tol: Tol,
}

impl Parity {
    /// The number of results per sample.
    fn n_out(&self) -> usize {
        self.results.iter().map(|(_, n)| n).sum()
    }

    /// What result `j` is.
    fn result_name(&self, j: usize) -> String {
        let mut first = 0;
        for (name, n) in self.results {
            if j < first + n {
                return if *n == 1 { name.to_string() } else { format!("{name} [{}]", j - first) };
            }
            first += n;
        }
        unreachable!("result {j} of {:?}", self.tests)
    }
}

fn any(_: &GearParams) -> bool {
    true
}

fn b(x: bool) -> f64 {
    f64::from(u8::from(x))
}

/// A stroke over the whole range, a little beyond both ends, m.
fn stroke(r: &mut Mix, g: &GearParams) -> f64 {
    r.uniform(-0.05, 1.1) * g.strut.max_stroke_m
}

/// A tire deflection, m: from a little negative to beyond the largest deflection of a hard landing.
fn deflection(r: &mut Mix) -> f64 {
    r.uniform(-0.02, 0.3)
}

/// A deck position around the gear's bumps, m.
fn deck(r: &mut Mix, g: &GearParams) -> f64 {
    let bumps = &g.ground.bumps[..g.ground.bump_len];
    let end = bumps.iter().map(|b| b.start_m + b.length_m).fold(20.0, f64::max);
    r.uniform(-1.0, end + 1.0)
}

fn has_bumps(g: &GearParams) -> bool {
    g.ground.bump_len > 0
}

/// Arguments 0-13 and the state (14-33) of a case for the force, event and step functions:
/// the landing (sink rate, lift factor, forward speed), the discrete state (locked, its stroke,
/// sliding direction, the tire memory's deflection (0: none), spun up, bumps placed, their
/// shift, on a bump, past the lowest point), the time, the valve on its seat (always without
/// a valve), and the state near the strut's and tire's ranges with the air pressure ratio near
/// its closed form and, with a valve, its chambers' pressures up to 4e7 Pa and the plunger's
/// lift and rate (0 on its seat; every valve state 0 without a valve, as in a landing).
fn case_args(r: &mut Mix, g: &GearParams) -> Vec<f64> {
    let v = if r.next() < 0.3 { 0.0 } else { r.uniform(1.0, 80.0) };
    let locked_stroke = if r.next() < 0.3 { 0.0 } else { r.uniform(0.0, g.strut.max_stroke_m) };
    let memory = if r.next() < 0.3 { 0.0 } else { r.uniform(0.01, 0.3) };
    let slip = if r.next() < 0.5 { 1.0 } else { -1.0 };
    let mut x = vec![r.uniform(0.5, 4.0), r.uniform(0.5, 1.1), v, r.flag(0.3), locked_stroke, slip, memory];
    x.extend([r.flag(0.5), r.flag(0.5), r.uniform(-0.5, 0.5), r.flag(0.5), r.flag(0.5), r.uniform(0.0, 0.5)]);
    let seated = if g.strut.band_pass.is_some() { r.flag(0.5) } else { 1.0 };
    x.push(seated);
    let s = r.uniform(-0.02, 1.05) * g.strut.max_stroke_m;
    let z2 = deflection(r);
    let mut y = [0.0; N_STATE];
    y[ix::Z2] = z2;
    y[ix::Z1] = z2 + s * g.strut.inclination_rad.cos();
    y[ix::V1] = r.uniform(-5.0, 5.0);
    y[ix::V2] = r.uniform(-5.0, 5.0);
    y[ix::OMEGA] = r.uniform(0.0, 200.0);
    for w in [ix::W_STRUT, ix::W_TIRE, ix::W_AXIAL] {
        y[w] = r.uniform(0.0, 5e4);
    }
    y[ix::Q_AIR] = strut::air_pressure_ratio(&g.strut, s.max(0.0)) * r.uniform(0.9, 1.1);
    for k in [ix::ZF, ix::X] {
        y[k] = r.uniform(-0.05, 0.05);
    }
    for k in [ix::VF, ix::VX] {
        y[k] = r.uniform(-2.0, 2.0);
    }
    if g.strut.band_pass.is_some() {
        y[ix::VALVE_DYNAMIC] = r.uniform(-2e6, 4e7);
        y[ix::VALVE_CONTROL] = y[ix::VALVE_DYNAMIC] - r.uniform(-2e6, 2e6);
        if seated == 0.0 {
            y[ix::VALVE_LIFT] = r.uniform(0.0, 4e-4);
            y[ix::VALVE_LIFT_RATE] = r.uniform(-1.0, 1.0);
        }
    }
    // The high-pressure chamber's mode as a landing holds it, the one the dynamic pressure gives
    // (`hp_args` and `valve_args` take either mode at any pressure).
    let p1_abs = g.strut.air_pressure_abs_pa * y[ix::Q_AIR] + y[ix::VALVE_DYNAMIC];
    x.push(g.strut.hp_chamber.map_or(0.0, |hp| b(band_pass::hp_pushed_at(&hp, p1_abs))));
    x.push(g.strut.hp_chamber.map_or(0.0, |hp| b(band_pass::hp_tube_at(&hp, s, p1_abs))));
    x.extend(y);
    x
}

/// The state of `case_args` begins here.
const CASE_Y: usize = 16;

/// The case of `case_args` in Rust: constants, discrete state, time, state.
fn case_of(g: &GearParams, x: &[f64]) -> (CaseConstants, Discrete, f64, [f64; N_STATE]) {
    let landing = LandingConditions { sink_rate_mps: x[0], lift_factor: x[1], forward_speed_mps: x[2] };
    let c = CaseConstants::new(g, &landing);
    let phase = if x[3] != 0.0 { Phase::Locked { stroke_m: x[4] } } else { Phase::Free { slip_dir: x[5] } };
    let tire_memory = if x[6] > 0.0 { TireMemory::at(&g.tire.law, x[6]) } else { TireMemory::NONE };
    let d = Discrete {
        phase,
        tire_memory,
        spun_up: x[7] != 0.0,
        bumps_placed: x[8] != 0.0,
        bump_shift_m: x[9],
        on_bump: x[10] != 0.0,
        passed_lowest: x[11] != 0.0,
        valve_seated: x[13] != 0.0,
        hp_pushed: x[14] != 0.0,
        hp_tube: x[15] != 0.0,
        // No parity gear has the active control (CPU only).
        control: ControlMode::Passive,
        spool_side: 1.0,
        spool_at_stop: false,
    };
    (c, d, x[12], x[CASE_Y..CASE_Y + N_STATE].try_into().expect("a state"))
}

/// The results of `evaluate`'s case: `Forces`, field by field (`forces_vec`, `put_forces`).
const EVALUATE_RESULTS: [(&str, usize); 24] = [
    ("evaluate: stroke_m", 1),
    ("evaluate: stroke_rate_mps", 1),
    ("evaluate: ground_force_n", 1),
    ("evaluate: tire_deflection_m", 1),
    ("evaluate: tire_deflection_rate_mps", 1),
    ("evaluate: drag_force_n", 1),
    ("evaluate: hydraulic_force_n", 1),
    ("evaluate: dynamic_pressure_pa", 1),
    ("evaluate: valve_lift_m", 1),
    ("evaluate: air_force_n", 1),
    ("evaluate: friction_force_n", 1),
    ("evaluate: strut_force_n", 1),
    ("evaluate: normal_force_n", 1),
    ("evaluate: a1_mps2", 1),
    ("evaluate: a2_mps2", 1),
    ("evaluate: omega_dot", 1),
    ("evaluate: fore_aft_force_n", 1),
    ("evaluate: spring_back_force_n", 1),
    ("evaluate: ax_mps2", 1),
    ("evaluate: bending_force_n", 1),
    ("evaluate: wing_force_n", 1),
    ("evaluate: af_mps2", 1),
    ("evaluate: wing_damper_power_w", 1),
    ("evaluate: fore_aft_damper_power_w", 1),
];

fn forces_vec(f: &Forces) -> Vec<f64> {
    vec![
        f.stroke_m,
        f.stroke_rate_mps,
        f.ground_force_n,
        f.tire_deflection_m,
        f.tire_deflection_rate_mps,
        f.drag_force_n,
        f.hydraulic_force_n,
        f.dynamic_pressure_pa,
        f.valve_lift_m,
        f.air_force_n,
        f.friction_force_n,
        f.strut_force_n,
        f.normal_force_n,
        f.a1_mps2,
        f.a2_mps2,
        f.omega_dot,
        f.fore_aft_force_n,
        f.spring_back_force_n,
        f.ax_mps2,
        f.bending_force_n,
        f.wing_force_n,
        f.af_mps2,
        f.wing_damper_power_w,
        f.fore_aft_damper_power_w,
    ]
}

/// The tire memory of the largest deflection `x_m`, or none (`NONE`, the tire not yet loaded).
fn memory_of(g: &GearParams, x_m: f64) -> TireMemory {
    if x_m > 0.0 { TireMemory::at(&g.tire.law, x_m) } else { TireMemory::NONE }
}

/// The shader's "none" for a time (`next_edge_s`: a huge time rather than infinity).
fn huge(t: f64) -> f64 {
    if t.is_finite() { t } else { 3.4e38 }
}

fn wahi(g: &GearParams) -> WahiDischarge {
    // An absent law is zeros behind its flag (gpu::layout).
    g.strut.wahi_discharge.unwrap_or(WahiDischarge { orifice_length_m: 0.0, compression_kinetic_heads: 0.0 })
}

fn direction(code: f64) -> Direction {
    [Direction::Rising, Direction::Falling, Direction::Both][code as usize]
}

/// `case_args` and a step that the step-size control could accept there: a random step,
/// quartered until its error norm at f32's tolerance is at most 1 (a step far beyond the
/// stability limit of a stiff strut diverges on both paths, and no landing takes it); a state
/// that accepts no step of 1 us is drawn again.
fn step_args(r: &mut Mix, g: &GearParams) -> Vec<f64> {
    loop {
        let mut x = case_args(r, g);
        let (c, d, t0, y0) = case_of(g, &x);
        let mut sys = |t: f64, y: &[f64; N_STATE]| derivative(g, &c, &d, y, &evaluate(g, &c, &d, t, y));
        let k1 = sys(t0, &y0);
        let mut h = r.uniform(1e-4, 2e-3);
        while h > 1e-6 {
            let st = dopri5_step(&mut sys, t0, &y0, &k1, h);
            if error_norm_of(&st.err, &y0, &st.y, 1e-4, &[1e-6; N_STATE], N_STATE) <= 1.0 {
                x.push(h);
                return x;
            }
            // A valve's chambers are stiff: an explicit step stays within some 1e-6 s.
            h /= 4.0;
            if h < 1e-9 {
                break;
            }
        }
    }
}

fn has_valve(g: &GearParams) -> bool {
    g.strut.band_pass.is_some()
}

fn no_valve(g: &GearParams) -> bool {
    !has_valve(g)
}

fn valve_of(g: &GearParams) -> BandPass {
    g.strut.band_pass.expect("a gear with a valve")
}

fn has_hp_chamber(g: &GearParams) -> bool {
    g.strut.hp_chamber.is_some()
}

fn hp_of(g: &GearParams) -> HpChamber {
    g.strut.hp_chamber.expect("a gear with a high-pressure chamber")
}

/// The high-pressure chamber's arguments: a piston position from a little below its stop to
/// beyond its smallest gas volume ratio (arg 0), the dynamic chamber's absolute pressure from
/// below the precharge to three times it (arg 1) and a stroke (arg 2); zeros for a gear without
/// a chamber.
fn hp_args(r: &mut Mix, g: &GearParams) -> Vec<f64> {
    let Some(hp) = g.strut.hp_chamber else { return vec![0.0; 5] };
    let full = hp.gas_volume_m3 / hp.piston_area_m2;
    vec![
        r.uniform(-0.01, 1.01) * full,
        r.uniform(0.3, 3.0) * hp.precharge_abs_pa,
        stroke(r, g),
        r.flag(0.5),
        r.flag(0.5),
    ]
}

/// `case_args` and a ROS34PW2 step that the step-size control could accept there (as
/// `step_args`, with absolute tolerances of 10 Pa on the valve's pressures); for a gear without
/// a valve, where the method does not apply, a step of 1e-4 s.
fn ros_step_args(r: &mut Mix, g: &GearParams) -> Vec<f64> {
    loop {
        let mut x = case_args(r, g);
        if !has_valve(g) {
            x.push(1e-4);
            return x;
        }
        let mut atol = [1e-6; N_STATE];
        atol[ix::VALVE_DYNAMIC] = 10.0;
        atol[ix::VALVE_CONTROL] = 10.0;
        let mut h = r.uniform(1e-5, 2e-3);
        while h > 1e-8 {
            let (_, st) = ros_case(g, &x, h);
            if error_norm_of(&st.err, &x[CASE_Y..CASE_Y + N_STATE].try_into().unwrap(), &st.y, 1e-4, &atol, N_STATE)
                <= 1.0
            {
                x.push(h);
                return x;
            }
            h /= 4.0;
        }
    }
}

/// The ROS34PW2 step of size `h` of `case_args`'s case in Rust, with its first stage; the
/// valve's Jacobian at the start, as `solver::landing::take_step` takes it.
fn ros_case(g: &GearParams, x: &[f64], h: f64) -> ([f64; N_STATE], RosenbrockStep<N_STATE>) {
    let (c, d, t0, y0) = case_of(g, x);
    let mut sys = |t: f64, y: &[f64; N_STATE]| derivative(g, &c, &d, y, &evaluate(g, &c, &d, t, y));
    let k1 = sys(t0, &y0);
    let jac = valve_jacobian(g, &valve_of(g), &d, &y0, &evaluate(g, &c, &d, t0, &y0));
    (k1, ros34pw2_step(&mut sys, ix::VALVE_DYNAMIC, t0, &y0, &k1, &jac, h))
}

/// The valve's drive at a random stroke, rate, air pressure rate and cylinder acceleration
/// (args 0-3), and its state (4-7, on its seat with arg 8).
fn valve_args(r: &mut Mix, g: &GearParams) -> Vec<f64> {
    let seated = r.flag(0.3);
    let d1 = r.uniform(-2e6, 4e7);
    let (lift, rate) = if seated != 0.0 { (0.0, 0.0) } else { (r.uniform(0.0, 4e-4), r.uniform(-1.0, 1.0)) };
    vec![
        stroke(r, g),
        r.uniform(-6.0, 6.0),
        r.uniform(-2e8, 2e8),
        r.uniform(-600.0, 300.0),
        d1,
        d1 - r.uniform(-2e6, 2e6),
        lift,
        rate,
        seated,
        if has_hp_chamber(g) { r.flag(0.5) } else { 0.0 },
        if has_hp_chamber(g) { r.flag(0.5) } else { 0.0 },
    ]
}

/// `valve_args`' rates and Jacobian in Rust.
fn valve_rates_of(g: &GearParams, x: &[f64]) -> (ValveState, band_pass::ValveJacobian) {
    let bp = valve_of(g);
    let p1 = g.strut.air_pressure_abs_pa + x[4];
    let drive = band_pass::strut_drive(&g.strut, &bp, x[0], x[1], x[2], x[3], p1, x[9] != 0.0, x[10] != 0.0);
    band_pass::valve_rates(&bp, g.strut.oil_density_kg_m3, &drive, &[x[4], x[5], x[6], x[7]], x[8] != 0.0)
}

/// The LU of a Rosenbrock step's matrix I - h gamma J of the valve's Jacobian at `valve_args`
/// and a right-hand side of its first stage, h f: the factor (arg 0), the Jacobian by rows (1-16),
/// the right-hand side (17-20); zeros for a gear without a valve.
fn block_args(r: &mut Mix, g: &GearParams) -> Vec<f64> {
    if !has_valve(g) {
        return vec![0.0; 21];
    }
    let x = valve_args(r, g);
    let (rate, jac) = valve_rates_of(g, &x);
    let h = 10f64.powf(r.uniform(-6.0, -3.0));
    let mut out = vec![h * 0.435_866_521_508_459];
    out.extend(jac.iter().flatten());
    out.extend(rate.map(|v| h * v));
    out
}

/// The Dormand-Prince step of `step_args`'s case in Rust, with its first stage.
fn dopri5_case(g: &GearParams, x: &[f64]) -> ([f64; N_STATE], Dopri5Step<N_STATE>) {
    let (c, d, t0, y0) = case_of(g, x);
    let mut sys = |t: f64, y: &[f64; N_STATE]| derivative(g, &c, &d, y, &evaluate(g, &c, &d, t, y));
    let k1 = sys(t0, &y0);
    (k1, dopri5_step(&mut sys, t0, &y0, &k1, x[CASE_Y + N_STATE]))
}

/// A sequence of 12 metrics sampled at 12 times for the peak tracker: each a sinusoid (args:
/// its amplitude, frequency, phase), so that its refinements have values on both paths.
fn peak_args(r: &mut Mix, _: &GearParams) -> Vec<f64> {
    let mut x = vec![r.uniform(0.002, 0.02)];
    for _ in 0..N_METRICS {
        x.extend([r.uniform(0.5, 2.0), r.uniform(5.0, 40.0), r.uniform(0.0, 6.3)]);
    }
    x
}

/// The best value of each metric and its time in sample steps, after `peak_args`'s samples
/// with their refinements and a break in the middle.
fn peak_rust(g: &GearParams, x: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let value = |j: usize, t: f64| x[1 + 3 * j] * (x[2 + 3 * j] * t + x[3 + 3 * j]).sin();
    let mut p = PeakTracker::default();
    for k in 0..12 {
        let t = k as f64 * x[0];
        if k == 6 {
            p.break_segment();
        }
        let want = p.push(t, &std::array::from_fn(|j| value(j, t)));
        for (j, w) in want.iter().enumerate() {
            if let Some(tr) = w {
                p.refine(j, *tr, value(j, *tr));
            }
        }
    }
    // The airframe metrics are tracked only for a gear with the optional states (the shader's
    // `peaks_push`): compared only there.
    let tracked = if touchdown::model::state::has_optional_states(g) { N_METRICS } else { metric::FIRST_OPTIONAL };
    let keep = |j: usize, v: f64| if j < tracked { v } else { 0.0 };
    (
        (0..N_METRICS).map(|j| keep(j, p.best[j])).collect(),
        (0..N_METRICS).map(|j| keep(j, p.best_t[j] / x[0])).collect(),
    )
}

fn turning_args(r: &mut Mix, _: &GearParams) -> Vec<f64> {
    let mut x = vec![r.uniform(0.2, 1.0)];
    let mut v = 0.0;
    for _ in 0..80 {
        v += r.uniform(-1.0, 1.0);
        x.push(v);
    }
    x
}

fn turning_rust(_: &GearParams, x: &[f64]) -> Vec<f64> {
    let mut rec = TurningRecorder::new(x[0]);
    x[1..].iter().for_each(|v| rec.sample(*v));
    let tp = rec.finish();
    let mut out = vec![tp.len as f64, b(tp.truncated)];
    out.extend(tp.points);
    out
}

fn parities() -> Vec<Parity> {
    vec![
        // ---- model::strut ----
        Parity {
            tests: &["net_orifice_area_m2"],
            wgsl: "put(0u, net_orifice_area_m2(input(0u), input(1u)));",
            results: &[("net_orifice_area_m2", 1)],
            args: |r, g| vec![stroke(r, g), r.uniform(-6.0, 6.0)],
            rust: |g, x| vec![strut::net_orifice_area_m2(&g.strut, x[0], x[1])],
            applies: any,
            tol: TIGHT,
        },
        Parity {
            tests: &["hydraulic_diameter_m", "metering_unit_reynolds_rate_mps"],
            wgsl: "let d = hydraulic_diameter_m(input(0u), input(1u));
                put(0u, d);
                put(1u, metering_unit_reynolds_rate_mps(input(0u), d));",
            results: &[("hydraulic_diameter_m", 1), ("metering_unit_reynolds_rate_mps", 1)],
            args: |r, g| vec![g.strut.orifice.area_m2[0] * r.uniform(0.3, 1.0), r.uniform(-6.0, 6.0)],
            rust: |g, x| {
                let d = strut::hydraulic_diameter_m(&g.strut, x[0], x[1]);
                vec![d, strut::metering_unit_reynolds_rate_mps(&g.strut, x[0], d)]
            },
            applies: any,
            tol: MODEL,
        },
        Parity {
            tests: &["recovery_fraction", "metering_heads"],
            wgsl: "put(0u, recovery_fraction(input(0u)));
                let h = metering_heads(input(0u), input(1u) != 0.0);
                put(1u, h.x);
                put(2u, h.y);",
            results: &[("recovery_fraction", 1), ("metering_heads: viscous", 1), ("metering_heads: kinetic", 1)],
            args: |r, _| vec![r.uniform(0.0, 20.0), r.flag(0.5)],
            rust: |g, x| {
                let (viscous, kinetic) = strut::metering_heads(&wahi(g), x[0], x[1] != 0.0);
                vec![strut::recovery_fraction(x[0]), viscous, kinetic]
            },
            applies: any,
            tol: TIGHT,
        },
        Parity {
            tests: &["metering_force_n", "snubber_force_n"],
            wgsl: "put(0u, metering_force_n(input(0u), input(1u)));
                var snubber = 0.0;
                if HAS_SNUBBER && gear.strut.has_snubber != 0u {
                    snubber = snubber_force_n(input(1u));
                }
                put(1u, snubber);",
            results: &[("metering_force_n", 1), ("snubber_force_n (0 without a snubber)", 1)],
            args: |r, g| vec![stroke(r, g), r.uniform(-6.0, 6.0)],
            rust: |g, x| {
                let snubber = g.strut.snubber.map_or(0.0, |sn| strut::snubber_force_n(&g.strut, &sn, x[1]));
                vec![strut::metering_force_n(&g.strut, x[0], x[1]), snubber]
            },
            applies: any,
            tol: MODEL,
        },
        Parity {
            tests: &["merritt_heads_rate_mps"],
            wgsl: "put(0u, merritt_heads_rate_mps(input(0u), input(1u)));",
            results: &[("merritt_heads_rate_mps", 1)],
            args: |r, _| vec![r.uniform(0.0, 0.1), r.uniform(0.0, 6.0)],
            rust: |_, x| vec![strut::merritt_heads_rate_mps(x[0], x[1])],
            applies: any,
            tol: TIGHT,
        },
        Parity {
            tests: &["air_volume_ratio", "air_pressure_ratio", "air_pressure_ratio_rate", "air_force_at_ratio_n", "air_force_n"],
            wgsl: "put(0u, air_volume_ratio(input(0u)));
                put(1u, air_pressure_ratio(input(0u)));
                put(2u, air_pressure_ratio_rate(input(2u), input(0u), input(1u)));
                put(3u, air_force_at_ratio_n(input(2u)));
                put(4u, air_force_n(input(0u)));",
            results: &[
                ("air_volume_ratio", 1),
                ("air_pressure_ratio", 1),
                ("air_pressure_ratio_rate", 1),
                ("air_force_at_ratio_n", 1),
                ("air_force_n", 1),
            ],
            args: |r, g| {
                let s = stroke(r, g);
                vec![s, r.uniform(-6.0, 6.0), strut::air_pressure_ratio(&g.strut, s) * r.uniform(0.9, 1.1)]
            },
            rust: |g, x| {
                let p = &g.strut;
                vec![
                    strut::air_volume_ratio(p, x[0]),
                    strut::air_pressure_ratio(p, x[0]),
                    strut::air_pressure_ratio_rate(p, x[2], x[0], x[1]),
                    strut::air_force_at_ratio_n(p, x[2]),
                    strut::air_force_n(p, x[0]),
                ]
            },
            applies: any,
            tol: CONDITIONED,
        },
        Parity {
            tests: &["bearing_friction_factor", "fit_friction_n", "static_friction_n"],
            wgsl: "put(0u, bearing_friction_factor(input(0u), input(1u), input(2u)));
                put(1u, fit_friction_n(input(1u), input(2u)));
                put(2u, static_friction_n(input(0u), input(3u)));",
            results: &[("bearing_friction_factor", 1), ("fit_friction_n", 1), ("static_friction_n", 1)],
            args: |r, g| vec![stroke(r, g), r.uniform(0.0, 0.3), r.uniform(0.0, 0.3), r.uniform(-5e4, 5e4)],
            rust: |g, x| {
                vec![
                    strut::bearing_friction_factor(&g.strut, x[0], x[1], x[2]),
                    fit_friction_n(g, x[1], x[2]),
                    static_friction_n(g, x[0], x[3]),
                ]
            },
            applies: any,
            tol: TIGHT,
        },
        Parity {
            tests: &["end_stop_force_n"],
            wgsl: "put(0u, end_stop_force_n(input(0u), input(1u)));",
            results: &[("end_stop_force_n", 1)],
            args: |r, g| vec![g.strut.max_stroke_m * r.uniform(0.95, 1.05), r.uniform(-6.0, 6.0)],
            rust: |g, x| vec![strut::end_stop_force_n(&g.strut, x[0], x[1])],
            applies: any,
            tol: MODEL,
        },
        // ---- model::tire ----
        Parity {
            tests: &["loading_force_n", "loading_force_ln", "loading_segment_at", "segment_term", "term_force_n"],
            wgsl: "put(0u, loading_force_n(input(0u)));",
            results: &[("loading_force_n", 1)],
            args: |r, _| vec![deflection(r)],
            rust: |g, x| vec![tire::loading_force_n(&g.tire.law, x[0])],
            applies: any,
            tol: TIGHT,
        },
        Parity {
            tests: &["tire_memory_at"],
            wgsl: "let m = tire_memory_at(input(0u));
                put(0u, m.deflection_m);
                put(1u, m.force_n);
                put(2u, m.log2_deflection);
                put(3u, m.log2_force);",
            results: &[("tire_memory_at: deflection, force, their base-2 logarithms", 4)],
            args: |r, _| vec![r.uniform(0.005, 0.3)],
            rust: |g, x| {
                let m = TireMemory::at(&g.tire.law, x[0]);
                vec![m.deflection_m, m.force_n, m.ln_deflection / LN_2, m.ln_force / LN_2]
            },
            applies: any,
            tol: TIGHT,
        },
        Parity {
            tests: &["tire_force_n", "steep_term", "is_hysteretic"],
            wgsl: "var m = TireMemory(0.0, 0.0, 0.0, 0.0);
                if input(1u) > 0.0 {
                    m = tire_memory_at(input(1u));
                }
                put(0u, tire_force_n(input(0u), m));
                put(1u, f32(is_hysteretic()));",
            results: &[("tire_force_n", 1), ("is_hysteretic", 1)],
            args: |r, _| {
                let x_max = if r.next() < 0.2 { 0.0 } else { r.uniform(0.01, 0.3) };
                vec![if r.next() < 0.7 { x_max * r.uniform(0.0, 1.0) } else { deflection(r) }, x_max]
            },
            rust: |g, x| vec![tire::tire_force_n(&g.tire, x[0], &memory_of(g, x[1])), b(tire::is_hysteretic(&g.tire))],
            applies: any,
            tol: MODEL,
        },
        Parity {
            tests: &["kink_m"],
            wgsl: "put(0u, kink_m(u32(input(0u))));",
            results: &[("kink_m", 1)],
            args: |r, _| vec![r.index(MAX_TIRE_SEGMENTS)],
            rust: |g, x| vec![tire::kinks_m(&g.tire)[x[0] as usize].unwrap_or(-1.0)],
            applies: any,
            tol: TIGHT,
        },
        Parity {
            tests: &["tire_has_offsets"],
            wgsl: "put(0u, f32(tire_has_offsets()));",
            results: &[("tire_has_offsets", 1)],
            args: |_, _| vec![],
            rust: |g, _| {
                let case = CaseInput { gear: *g, landing: LandingConditions::default() };
                vec![b(Variant::for_case(&case).tire_offsets)]
            },
            applies: any,
            tol: EXACT,
        },
        // ---- model::state ----
        Parity {
            tests: &["active_states"],
            wgsl: "put(0u, f32(active_states()));",
            results: &[("active_states", 1)],
            args: |_, _| vec![],
            rust: |g, _| vec![active_states(g) as f64],
            applies: any,
            tol: EXACT,
        },
        // ---- model::ground ----
        Parity {
            tests: &["has_flat_ground", "time_limit_s", "impact_limit"],
            wgsl: "put(0u, f32(has_flat_ground(input(0u))));
                put(1u, time_limit_s(input(0u), input(1u)));
                put(2u, f32(impact_limit(input(0u), u32(input(2u)))));",
            results: &[("has_flat_ground", 1), ("time_limit_s", 1), ("impact_limit", 1)],
            args: |r, _| vec![if r.next() < 0.2 { 0.0 } else { r.uniform(0.5, 80.0) }, r.uniform(0.5, 3.0), r.index(5)],
            rust: |g, x| {
                let gr = &g.ground;
                vec![b(gr.is_flat(x[0])), ground::time_limit_s(gr, x[0], x[1]), ground::impact_limit(gr, x[0], x[2] as u32) as f64]
            },
            applies: any,
            tol: TIGHT,
        },
        Parity {
            tests: &["contour_m"],
            wgsl: "let h = contour_m(u32(input(0u)), input(1u));
                put(0u, h.x);
                put(1u, h.y);",
            results: &[("contour_m: elevation, slope", 2)],
            args: |r, g| {
                let k = r.index(g.ground.bump_len.max(1));
                vec![k, g.ground.bumps[k as usize].length_m * r.uniform(-0.1, 1.1)]
            },
            rust: |g, x| {
                let (h, slope) = ground::contour_m(&g.ground, &g.ground.bumps[x[0] as usize], x[1]);
                vec![h, slope]
            },
            applies: has_bumps,
            tol: MODEL,
        },
        Parity {
            tests: &["wavelength_m"],
            wgsl: "put(0u, wavelength_m(u32(input(0u)), input(1u)));",
            results: &[("wavelength_m", 1)],
            args: |r, g| vec![r.index(g.ground.wave_len.max(1)), r.uniform(0.5, 80.0)],
            rust: |g, x| vec![ground::wavelength_m(&g.ground.waves[x[0] as usize], x[1])],
            applies: |g| g.ground.wave_len > 0,
            tol: TIGHT,
        },
        Parity {
            tests: &["elevation_m", "spring_offset_m", "spring_weight"],
            wgsl: "let h = elevation_m(input(0u), u32(input(1u)), input(2u), input(3u));
                put(0u, h.x);
                put(1u, h.y);
                put(2u, spring_offset_m(u32(input(4u))));
                put(3u, spring_weight(u32(input(4u))));",
            results: &[("elevation_m: elevation, slope", 2), ("spring_offset_m", 1), ("spring_weight", 1)],
            args: |r, g| vec![r.uniform(0.5, 80.0), r.flag(0.7), r.uniform(-0.5, 0.5), deck(r, g), r.index(3)],
            rust: |g, x| {
                let gr = &g.ground;
                let (h, slope) = ground::elevation_m(gr, x[0], x[1] != 0.0, x[2], x[3]);
                let i = x[4] as usize;
                vec![h, slope, ground::spring_offsets_m(gr)[i], ground::spring_weights(gr)[i]]
            },
            applies: any,
            tol: CONDITIONED,
        },
        Parity {
            tests: &["datum_m"],
            wgsl: "put(0u, datum_m(input(0u)));",
            results: &[("datum_m", 1)],
            args: |r, _| vec![if r.next() < 0.2 { 0.0 } else { r.uniform(0.5, 80.0) }],
            rust: |g, x| vec![ground::datum_m(&g.ground, x[0])],
            applies: any,
            tol: CONDITIONED,
        },
        Parity {
            tests: &["next_edge_s", "on_bump", "ground_ahead", "level_from_now"],
            wgsl: "let v = input(0u);
                let placed = u32(input(1u));
                put(0u, next_edge_s(v, placed, input(2u), input(3u)));
                put(1u, f32(on_bump(v, placed, input(2u), input(3u))));
                put(2u, f32(ground_ahead(v, placed, input(2u), input(3u))));
                put(3u, f32(level_from_now(v, placed, u32(input(4u)), select(input(5u), 3.4e38, input(5u) < 0.0))));",
            results: &[("next_edge_s", 1), ("on_bump", 1), ("ground_ahead", 1), ("level_from_now", 1)],
            args: |r, g| {
                let v = if r.next() < 0.1 { 0.0 } else { r.uniform(0.5, 80.0) };
                let t = (deck(r, g) - g.ground.touchdown_position_m).max(0.0) / v.max(1.0);
                vec![v, r.flag(0.7), r.uniform(-0.5, 0.5), t, r.flag(0.5), if r.next() < 0.5 { -1.0 } else { t }]
            },
            rust: |g, x| {
                let (gr, v, placed) = (&g.ground, x[0], x[1] != 0.0);
                let t_edge = if x[5] < 0.0 { f64::INFINITY } else { x[5] };
                vec![
                    huge(ground::next_edge_s(gr, v, placed, x[2], x[3])),
                    b(ground::on_bump(gr, v, placed, x[2], x[3])),
                    b(ground::ahead(gr, v, placed, x[2], x[3])),
                    b(ground::level_from_now(gr, v, placed, x[4] != 0.0, t_edge)),
                ]
            },
            applies: any,
            tol: TIGHT,
        },
        // ---- model::forces ----
        Parity {
            tests: &["case_constants"],
            wgsl: "let c = case_constants(LandingConditions(input(0u), input(1u), input(2u), 0u));
                put(0u, c.m1);
                put(1u, c.m2);
                put(2u, c.lift_n);
                put(3u, c.m_f);
                put(4u, c.lift_f_n);
                put(5u, c.cos_phi);
                put(6u, c.sin_phi);
                put(7u, c.forward_speed_mps);
                put(8u, c.ground_datum_m);",
            results: &[("case_constants: m1, m2, lift_n, m_f, lift_f_n, cos_phi, sin_phi, forward_speed_mps, ground_datum_m", 9)],
            args: case_args,
            rust: |g, x| {
                let (c, ..) = case_of(g, x);
                vec![c.m1, c.m2, c.lift_n, c.m_f, c.lift_f_n, c.cos_phi, c.sin_phi, c.forward_speed_mps, c.ground_datum_m]
            },
            applies: any,
            tol: TIGHT,
        },
        Parity {
            tests: &[
                "drag_force_n",
                "ground_contact",
                "fore_aft_loads",
                "fore_aft_force_n",
                "braked_loads",
                "bending_force_n",
                "locked_strut_force_n",
            ],
            wgsl: "input_case();
                let y = input_state(CASE_Y);
                let t = input(CASE_T);
                let with_force = input(CASE_Y + N_STATE) != 0.0;
                let g = ground_contact(cc, disc, t, y[IX_Z2], y[IX_V2], with_force);
                put(0u, g.x);
                put(1u, g.y);
                put(2u, g.z);
                put(3u, drag_force_n(cc, disc, g.z));
                let fa = fore_aft_loads(cc, disc, t, y, g.z);
                put(4u, fa.x);
                put(5u, fa.y);
                put(6u, fa.z);
                put(7u, fa.w);
                let bending = bending_force_n(y);
                put(8u, bending);
                let lk = locked_strut_force_n(cc, g.z, input(CASE_Y + N_STATE + 1u), bending);
                put(9u, lk.x);
                put(10u, lk.y);
                put(11u, lk.z);",
            results: &[
                ("ground_contact: deflection, rate, force", 3),
                ("drag_force_n", 1),
                ("fore_aft_loads: F_H, omega', F_x, x''", 4),
                ("bending_force_n", 1),
                ("locked_strut_force_n: a, F_N, F_req", 3),
            ],
            args: |r, g| {
                let mut x = case_args(r, g);
                x.extend([r.flag(0.8), r.uniform(-2e4, 2e4)]);
                x
            },
            rust: |g, x| {
                let (c, d, t, y) = case_of(g, x);
                let (delta, rate, fv) = ground_contact(g, &c, &d, t, y[ix::Z2], y[ix::V2], x[CASE_Y + N_STATE] != 0.0);
                let fa = fore_aft_loads(g, &c, &d, t, &y, fv);
                let bending = g.wing.map_or(0.0, |w| bending_force_n(&w, &y));
                let (a, f_normal, f_req) = locked_strut_force_n(&c, fv, x[CASE_Y + N_STATE + 1], bending);
                let mut out = vec![delta, rate, fv, drag_force_n(g, &c, &d, fv)];
                out.extend(fa);
                out.extend([bending, a, f_normal, f_req]);
                out
            },
            applies: any,
            tol: MODEL,
        },
        Parity {
            tests: &["evaluate"],
            wgsl: "input_case();
                put_forces(0u, evaluate(cc, disc, input(CASE_T), input_state(CASE_Y)));",
            results: &EVALUATE_RESULTS,
            args: case_args,
            rust: |g, x| {
                let (c, d, t, y) = case_of(g, x);
                forces_vec(&evaluate(g, &c, &d, t, &y))
            },
            applies: any,
            tol: MODEL,
        },
        Parity {
            tests: &["derivative"],
            wgsl: "input_case();
                let y = input_state(CASE_Y);
                put_state(0u, derivative(cc, disc, input(CASE_T), y, evaluate(cc, disc, input(CASE_T), y)));",
            results: &[("derivative: the state's rates", N_STATE)],
            args: case_args,
            rust: |g, x| {
                let (c, d, t, y) = case_of(g, x);
                derivative(g, &c, &d, &y, &evaluate(g, &c, &d, t, &y)).to_vec()
            },
            applies: any,
            tol: MODEL,
        },
        // ---- model::band_pass ----
        Parity {
            tests: &["orifice_flow", "flow_coefficient"],
            wgsl: "let c = flow_coefficient(input(0u), input(1u), input(2u));
                put(0u, c);
                let o = orifice_flow(c, input(3u), input(4u));
                put(1u, o.x);
                put(2u, o.y);",
            results: &[("flow_coefficient", 1), ("orifice_flow: flow, its slope", 2)],
            // Pressure differences in the laminar range and, of either sign, up to 5e7 Pa (f32's
            // dp^2 + p_l^2 neither overflows nor, beyond 2^12 p_l, keeps p_l^2: band_pass.wgsl).
            args: |r, _| {
                let sign = if r.next() < 0.5 { -1.0 } else { 1.0 };
                let dp = if r.next() < 0.3 { r.uniform(-3e3, 3e3) } else { sign * 10f64.powf(r.uniform(2.0, 7.7)) };
                vec![r.uniform(0.5, 0.9), 10f64.powf(r.uniform(-7.0, -3.5)), r.uniform(800.0, 900.0), dp, r.uniform(300.0, 3000.0)]
            },
            rust: |_, x| {
                let c = band_pass::flow_coefficient(x[0], x[1], x[2]);
                let (q, dq) = band_pass::orifice_flow(c, x[3], x[4]);
                vec![c, q, dq]
            },
            applies: any,
            tol: TIGHT,
        },
        Parity {
            tests: &["dynamic_volume_m3", "opening_force_n"],
            wgsl: "put(0u, dynamic_volume_m3(input(0u)));
                put(1u, opening_force_n(ValveState(input(4u), input(5u), input(6u), input(7u)), input(3u) - G));",
            results: &[("dynamic_volume_m3", 1), ("opening_force_n", 1)],
            args: valve_args,
            rust: |g, x| {
                let bp = valve_of(g);
                vec![
                    band_pass::dynamic_volume_m3(&bp.dynamic_volume, x[0]),
                    band_pass::opening_force_n(&bp, &[x[4], x[5], x[6], x[7]], x[3] - touchdown::units::G),
                ]
            },
            applies: has_valve,
            tol: MODEL,
        },
        Parity {
            tests: &["hp_gas_pressure_pa", "hp_oil_position_m", "hp_pushed_at", "hp_tube_at"],
            wgsl: "put(0u, hp_gas_pressure_pa(input(0u)));
                put(1u, hp_oil_position_m(input(1u), input(3u) != 0.0));
                put(2u, f32(hp_pushed_at(input(1u))));
                put(3u, f32(hp_tube_at(input(2u), input(1u))));",
            results: &[("hp_gas_pressure_pa", 1), ("hp_oil_position_m", 1), ("hp_pushed_at", 1), ("hp_tube_at", 1)],
            args: hp_args,
            rust: |g, x| {
                let hp = hp_of(g);
                vec![
                    band_pass::hp_gas_pressure_pa(&hp, x[0]),
                    band_pass::hp_oil_position_m(&hp, x[1], x[3] != 0.0),
                    b(band_pass::hp_pushed_at(&hp, x[1])),
                    b(band_pass::hp_tube_at(&hp, x[2], x[1])),
                ]
            },
            applies: has_hp_chamber,
            tol: MODEL,
        },
        Parity {
            tests: &["hp_piston"],
            wgsl: "let p = hp_piston(input(2u), input(1u), input(3u) != 0.0, input(4u) != 0.0);
                put(0u, p.position_m);
                put(1u, p.tube_force_n);
                put(2u, p.compliance_m3_per_pa);
                put(3u, f32(p.tube_driven));",
            results: &[("hp_piston: position, tube force, compliance, tube driven", 4)],
            args: hp_args,
            rust: |g, x| {
                let p = band_pass::hp_piston(&hp_of(g), x[2], x[1], x[3] != 0.0, x[4] != 0.0);
                vec![p.position_m, p.tube_force_n, p.compliance_m3_per_pa, b(p.tube_driven)]
            },
            applies: has_hp_chamber,
            tol: MODEL,
        },
        Parity {
            tests: &["strut_drive"],
            wgsl: "let d = strut_drive(input(0u), input(1u), input(2u), input(3u), gear.strut.air_pressure_abs_pa + input(4u),
                    input(9u) != 0.0,
                    input(10u) != 0.0);
                put(0u, d.displaced_flow_m3_s);
                put(1u, d.main_coefficient.x);
                put(2u, d.main_coefficient.y);
                put(3u, d.dynamic_volume_m3);
                put(4u, d.air_pressure_rate_pa_s);
                put(5u, d.frame_accel_mps2);
                put(6u, d.added_compliance_m3_per_pa);",
            results: &[(
                "strut_drive: displaced flow, main coefficients, volume, P2 rate, frame acceleration, added compliance",
                7,
            )],
            args: valve_args,
            rust: |g, x| {
                let p1 = g.strut.air_pressure_abs_pa + x[4];
                let d = band_pass::strut_drive(&g.strut, &valve_of(g), x[0], x[1], x[2], x[3], p1, x[9] != 0.0, x[10] != 0.0);
                vec![
                    d.displaced_flow_m3_s,
                    d.main_coefficient[0],
                    d.main_coefficient[1],
                    d.dynamic_volume_m3,
                    d.air_pressure_rate_pa_s,
                    d.frame_accel_mps2,
                    d.added_compliance_m3_per_pa,
                ]
            },
            applies: has_valve,
            tol: MODEL,
        },
        Parity {
            tests: &["valve_rates"],
            wgsl: "let d = strut_drive(input(0u), input(1u), input(2u), input(3u), gear.strut.air_pressure_abs_pa + input(4u),
                    input(9u) != 0.0,
                    input(10u) != 0.0);
                let v = valve_rates(gear.strut.oil_density_kg_m3, d, ValveState(input(4u), input(5u), input(6u), input(7u)),
                    input(8u) != 0.0);
                for (var i = 0u; i < 4u; i++) {
                    put(i, v.rate[i]);
                    for (var j = 0u; j < 4u; j++) {
                        put(4u + 4u * i + j, v.jac[i][j]);
                    }
                }",
            results: &[("valve_rates: the rates", 4), ("valve_rates: the Jacobian, by rows", 16)],
            args: valve_args,
            rust: |g, x| {
                let (rate, jac) = valve_rates_of(g, x);
                let mut out = rate.to_vec();
                out.extend(jac.iter().flatten());
                out
            },
            applies: has_valve,
            tol: MODEL,
        },
        Parity {
            tests: &["valve_state", "valve_drive", "valve_jacobian"],
            wgsl: "input_case();
                let y = input_state(CASE_Y);
                let f = evaluate(cc, disc, input(CASE_T), y);
                let x = valve_state(y);
                let d = valve_drive(disc, f, air_pressure_ratio_rate(y[IX_Q_AIR], f.stroke_m, f.stroke_rate_mps));
                let jac = valve_jacobian(disc, y, f);
                for (var i = 0u; i < 4u; i++) {
                    put(i, x[i]);
                    for (var j = 0u; j < 4u; j++) {
                        put(7u + 4u * i + j, jac[i][j]);
                    }
                }
                put(4u, d.displaced_flow_m3_s);
                put(5u, d.dynamic_volume_m3);
                put(6u, d.air_pressure_rate_pa_s);",
            results: &[
                ("valve_state", 4),
                ("valve_drive: displaced flow, volume, P2 rate", 3),
                ("valve_jacobian, by rows", 16),
            ],
            args: case_args,
            rust: |g, x| {
                let (c, d, t, y) = case_of(g, x);
                let f = evaluate(g, &c, &d, t, &y);
                let bp = valve_of(g);
                let q_rate = strut::air_pressure_ratio_rate(&g.strut, y[ix::Q_AIR], f.stroke_m, f.stroke_rate_mps);
                let dr = valve_drive(g, &bp, &d, &f, q_rate);
                let mut out = valve_state(&y).to_vec();
                out.extend([dr.displaced_flow_m3_s, dr.dynamic_volume_m3, dr.air_pressure_rate_pa_s]);
                out.extend(valve_jacobian(g, &bp, &d, &y, &f).iter().flatten());
                out
            },
            applies: has_valve,
            tol: MODEL,
        },
        // ---- solver::events ----
        Parity {
            tests: &["crossed"],
            wgsl: "let code = u32(input(0u));
                let dir = select(select(DIR_BOTH, DIR_FALLING, code == 1u), DIR_RISING, code == 0u);
                put(0u, f32(crossed(dir, input(1u), input(2u))));",
            results: &[("crossed", 1)],
            args: |r, _| {
                let g = |r: &mut Mix| if r.next() < 0.1 { 0.0 } else { r.uniform(-1.0, 1.0) };
                vec![r.index(3), g(r), g(r)]
            },
            rust: |_, x| vec![b(crossed(direction(x[0]), x[1], x[2]))],
            applies: any,
            tol: EXACT,
        },
        Parity {
            tests: &["event_values", "would_stick"],
            wgsl: "input_case();
                let y = input_state(CASE_Y);
                let f = evaluate(cc, disc, input(CASE_T), y);
                put(0u, f32(would_stick(cc, disc, f)));
                let e = event_values(cc, disc, input(CASE_T), y, f);
                for (var k = 0u; k < N_EVENTS; k++) {
                    put(1u + k, e[k]);
                }",
            results: &[("would_stick", 1), ("event_values", N_EVENTS)],
            args: case_args,
            rust: |g, x| {
                let (c, d, t, y) = case_of(g, x);
                let f = evaluate(g, &c, &d, t, &y);
                let mut out = vec![b(would_stick(g, &c, &d, &f))];
                out.extend(event_values(g, &c, &d, &y, &f));
                out
            },
            applies: any,
            tol: MODEL,
        },
        // ---- solver::ode ----
        Parity {
            tests: &["dense_hermite", "dense_eval"],
            wgsl: "var d = dense_hermite(input(0u), input(1u), input_state(3u), input_state(3u + N_STATE),
                    input_state(3u + 2u * N_STATE), input_state(3u + 3u * N_STATE));
                put_state(0u, dense_eval(&d, input(2u)));",
            results: &[("dense_eval of dense_hermite", N_STATE)],
            args: |r, _| {
                let mut x = vec![r.uniform(0.0, 1.0), r.uniform(1e-4, 1e-2), r.uniform(0.0, 1.0)];
                x.extend((0..4 * N_STATE).map(|_| r.uniform(-10.0, 10.0)));
                x
            },
            rust: |_, x| {
                let s = |k: usize| -> [f64; N_STATE] { x[3 + k * N_STATE..3 + (k + 1) * N_STATE].try_into().unwrap() };
                Dense::hermite(x[0], x[1], &s(0), &s(1), &s(2), &s(3)).eval(x[2]).to_vec()
            },
            applies: any,
            tol: TIGHT,
        },
        Parity {
            tests: &["error_norm_of", "step_factor", "rosenbrock_step_factor"],
            wgsl: "let n = error_norm_of(input_state(0u), input_state(N_STATE), input_state(2u * N_STATE),
                    input(3u * N_STATE), input_state(3u * N_STATE + 1u), u32(input(4u * N_STATE + 1u)));
                put(0u, n);
                put(1u, step_factor(n));
                put(2u, rosenbrock_step_factor(n));",
            results: &[("error_norm_of", 1), ("step_factor", 1), ("rosenbrock_step_factor", 1)],
            args: |r, _| {
                let mut x: Vec<f64> = (0..N_STATE).map(|_| r.uniform(-1e-5, 1e-5)).collect();
                x.extend((0..2 * N_STATE).map(|_| r.uniform(-1.0, 1.0)));
                x.push(r.uniform(1e-7, 1e-4));
                x.extend((0..N_STATE).map(|_| r.uniform(1e-8, 1e-5)));
                x.push(9.0 + r.index(N_STATE - 8));
                x
            },
            rust: |_, x| {
                let s = |k: usize| -> [f64; N_STATE] { x[k..k + N_STATE].try_into().unwrap() };
                let (n_at, atol_at) = (4 * N_STATE + 1, 3 * N_STATE + 1);
                let n = error_norm_of(&s(0), &s(N_STATE), &s(2 * N_STATE), x[3 * N_STATE], &s(atol_at), x[n_at] as usize);
                vec![n, step_factor(n), rosenbrock_step_factor(n)]
            },
            applies: any,
            tol: TIGHT,
        },
        Parity {
            tests: &["dopri5_finish"],
            wgsl: "var step = dopri5_case();
                put_state(0u, step.y);
                // A pointer to a whole variable: naga's SPIR-V writer takes none to a member.
                var dense = step.dense;
                put_state(N_STATE, dense_eval(&dense, 0.5));",
            results: &[("dopri5_finish: the new state", N_STATE), ("dense_eval of its dense output", N_STATE)],
            args: step_args,
            rust: |g, x| {
                let (_, st) = dopri5_case(g, x);
                let mut out = st.y.to_vec();
                out.extend(st.dense.eval(0.5));
                out
            },
            // A band-pass gear's adaptive steps are ROS34PW2's (its explicit steps are RK4's).
            applies: no_valve,
            tol: MODEL,
        },
        Parity {
            tests: &["dopri5_finish"],
            wgsl: "let step = dopri5_case();
                for (var i = 0u; i < N_STATE; i++) {
                    put(i, step.err[i] / (step.dense.h * (abs(step_k1[i]) + abs(step.f_end[i])) + 1e-30));
                }",
            results: &[("dopri5_finish: the error estimate", N_STATE)],
            args: step_args,
            rust: |g, x| {
                let (k1, st) = dopri5_case(g, x);
                (0..N_STATE).map(|i| st.err[i] / (st.dense.h * (k1[i].abs() + st.f_end[i].abs()) + 1e-30)).collect()
            },
            applies: no_valve,
            tol: ERROR_ESTIMATE,
        },
        Parity {
            // The fixed-step method's stages (no tag of its own: `rk_stages` serves both).
            tests: &[],
            wgsl: "input_case();
                let y0 = input_state(CASE_Y);
                let t0 = input(CASE_T);
                let h = input(CASE_Y + N_STATE);
                put_state(0u, rk_stages(t0, y0, landing_rhs(t0, y0), h, METHOD_RK4, false, y0, Block()).y);",
            results: &[("rk_stages: RK4's new state", N_STATE)],
            args: step_args,
            rust: |g, x| {
                let (c, d, t0, y0) = case_of(g, x);
                let mut sys = |t: f64, y: &[f64; N_STATE]| derivative(g, &c, &d, y, &evaluate(g, &c, &d, t, y));
                let k1 = sys(t0, &y0);
                rk4_step(&mut sys, t0, &y0, &k1, x[CASE_Y + N_STATE]).to_vec()
            },
            applies: any,
            tol: MODEL,
        },
        Parity {
            // The solution of a Rosenbrock stage's system in f32, against f64's: its error is the
            // matrix's condition (rows in Pa/s and m/s^2, entries from 1 to 1e10) times U, which
            // partial pivoting keeps within this tier (a ratio of the tolerance is printed).
            tests: &["block_lu_new", "block_lu_solve"],
            wgsl: "let lu = block_lu_new(input(0u), input_block(1u));
                let x = block_lu_solve(lu, vec4<f32>(input(17u), input(18u), input(19u), input(20u)));
                for (var i = 0u; i < 4u; i++) {
                    put(i, x[i]);
                }",
            results: &[("block_lu_solve of block_lu_new: (I - c J) x = b", 4)],
            args: block_args,
            rust: |_, x| {
                let jac: Block = std::array::from_fn(|i| std::array::from_fn(|j| x[1 + 4 * i + j]));
                BlockLu::new(x[0], &jac).solve(&[x[17], x[18], x[19], x[20]]).to_vec()
            },
            applies: has_valve,
            tol: CONDITIONED,
        },
        Parity {
            tests: &["ros34pw2_finish", "ros_stage", "block_lu_new", "block_lu_solve"],
            wgsl: "let step = ros34pw2_case();
                put_state(0u, step.y);
                var dense = step.dense;
                put_state(N_STATE, dense_eval(&dense, 0.5));",
            results: &[("ros34pw2_finish: the new state", N_STATE), ("dense_eval of its interpolant", N_STATE)],
            args: ros_step_args,
            rust: |g, x| {
                let (_, st) = ros_case(g, x, x[CASE_Y + N_STATE]);
                let mut out = st.y.to_vec();
                out.extend(st.dense.eval(0.5));
                out
            },
            applies: has_valve,
            tol: CONDITIONED,
        },
        Parity {
            tests: &["ros34pw2_finish"],
            wgsl: "let step = ros34pw2_case();
                let y0 = input_state(CASE_Y);
                for (var i = 0u; i < N_STATE; i++) {
                    let size = step.dense.h * (abs(step_k1[i]) + abs(step.f_end[i])) + abs(step.y[i] - y0[i]);
                    put(i, step.err[i] / (size + 1e-30));
                }",
            results: &[("ros34pw2_finish: the error estimate", N_STATE)],
            args: ros_step_args,
            rust: |g, x| {
                let h = x[CASE_Y + N_STATE];
                let (k1, st) = ros_case(g, x, h);
                let size = |i: usize| h * (k1[i].abs() + st.f_end[i].abs()) + (st.y[i] - x[CASE_Y + i]).abs();
                (0..N_STATE).map(|i| st.err[i] / (size(i) + 1e-30)).collect()
            },
            applies: has_valve,
            tol: STIFF_ERROR_ESTIMATE,
        },
        // ---- solver::peaks and solver::turning ----
        Parity {
            tests: &["parabola_vertex"],
            wgsl: "let vx = parabola_vertex(array<f32, 3>(input(0u), input(1u), input(2u)), array<f32, 3>(input(3u), input(4u), input(5u)));
                put(0u, f32(vx.found));
                put(1u, vx.t);
                put(2u, vx.v);",
            results: &[("parabola_vertex: found, t, v", 3)],
            args: |r, _| {
                let t0 = r.uniform(0.0, 0.5);
                let t1 = t0 + r.uniform(1e-4, 1e-2);
                let t2 = t1 + r.uniform(1e-4, 1e-2);
                vec![t0, t1, t2, r.uniform(0.0, 1.0), r.uniform(0.5, 1.5), r.uniform(0.0, 1.0)]
            },
            rust: |_, x| match parabola_vertex([x[0], x[1], x[2]], [x[3], x[4], x[5]]) {
                Some((t, v)) => vec![1.0, t, v],
                None => vec![0.0, 0.0, 0.0],
            },
            applies: any,
            tol: MODEL,
        },
        Parity {
            tests: &["peaks_new", "peaks_push", "peaks_refine", "peaks_break_segment"],
            wgsl: "let tracked = peak_sequence();
                for (var j = 0u; j < N_METRICS; j++) {
                    put(j, select(0.0, peaks.best[j], j < tracked));
                }",
            results: &[("peaks_push, peaks_refine: best values", N_METRICS)],
            args: peak_args,
            rust: |g, x| peak_rust(g, x).0,
            applies: any,
            tol: MODEL,
        },
        Parity {
            tests: &["peaks_new", "peaks_push", "peaks_refine", "peaks_break_segment"],
            wgsl: "let tracked = peak_sequence();
                for (var j = 0u; j < N_METRICS; j++) {
                    put(j, select(0.0, peaks.best_t[j] / input(0u), j < tracked));
                }",
            results: &[("peaks_push, peaks_refine: best times in steps", N_METRICS)],
            args: peak_args,
            rust: |g, x| peak_rust(g, x).1,
            applies: any,
            tol: PEAK_TIME,
        },
        Parity {
            tests: &["turning_new", "turning_push", "turning_sample", "turning_finish"],
            wgsl: "ground_turning = turning_new(input(0u));
                for (var k = 1u; k <= 80u; k++) {
                    turning_sample(&ground_turning, input(k));
                }
                turning_finish(&ground_turning);
                put(0u, f32(ground_turning.len));
                put(1u, f32(ground_turning.truncated));
                for (var k = 0u; k < MAX_TURNING_POINTS; k++) {
                    put(2u + k, ground_turning.points[k]);
                }",
            results: &[("turning_finish: len, truncated", 2), ("turning_sample: the points", MAX_TURNING_POINTS)],
            args: turning_args,
            rust: turning_rust,
            applies: any,
            tol: TIGHT,
        },
        // ---- model::ground, after the rest so that their samples stay the same ----
        Parity {
            tests: &["has_platform", "platform_m"],
            wgsl: "let p = platform_m(input(0u));
                put(0u, f32(has_platform()));
                put(1u, p.x);
                put(2u, p.y);",
            results: &[("has_platform", 1), ("platform_m: elevation, rate", 2)],
            args: |r, _| vec![r.uniform(0.0, 0.5)],
            rust: |g, x| {
                let (h, rate) = ground::platform_m(&g.ground, x[0]);
                vec![b(g.ground.has_platform()), h, rate]
            },
            applies: |g| g.ground.has_platform(),
            tol: CONDITIONED,
        },
        Parity {
            tests: &["slip_ratio", "brake_friction", "brake_torque_n_m", "braked_wheel"],
            wgsl: "let slip = slip_ratio(input(0u), input(1u));
                put(0u, slip);
                put(1u, brake_friction(input(2u)));
                put(2u, brake_torque_n_m(input(3u), input(2u)));
                let w = braked_wheel(input(3u), input(0u), input(1u), input(4u));
                put(3u, w.x);
                put(4u, w.y);",
            results: &[("slip_ratio", 1), ("brake_friction", 1), ("brake_torque_n_m", 1), ("braked_wheel: F_H, omega'", 2)],
            args: |r, _| {
                let v = if r.next() < 0.1 { 0.0 } else { r.uniform(1.0, 80.0) };
                let fv = if r.next() < 0.2 { 0.0 } else { r.uniform(0.0, 2e5) };
                vec![r.uniform(0.0, 300.0), v, r.uniform(-0.3, 1.2), r.uniform(0.0, 0.6), fv]
            },
            rust: |g, x| {
                let b = g.brake.expect("a braked gear");
                let t = &g.tire;
                let (fh, omega_dot) =
                    brake::braked_wheel(&b, t.rolling_radius_m, t.wheel_inertia_kg_m2, x[3], x[0], x[1], x[4]);
                vec![
                    brake::slip_ratio(g.tire.rolling_radius_m, x[0], x[1]),
                    brake::friction(&b, x[2]),
                    brake::torque_n_m(&b, x[3], x[2]),
                    fh,
                    omega_dot,
                ]
            },
            applies: |g| g.brake.is_some(),
            tol: TIGHT,
        },
    ]
}

// ---- The harness -------------------------------------------------------------------------

/// What the entry points share: the sample's arguments and results, and the case of
/// `case_args` built into the shader's private `cc` and `disc` (as `simulate` builds them).
const HARNESS: &str = "
// ---- Appended by tests/it/gpu_parity.rs ----
@group(0) @binding(4) var<storage, read> parity_args: array<f32>;
@group(0) @binding(5) var<storage, read_write> parity_out: array<f32>;
var<private> parity_in: u32;
var<private> parity_at: u32;

fn input(k: u32) -> f32 {
    return parity_args[parity_in + k];
}

fn put(k: u32, v: f32) {
    parity_out[parity_at + k] = v;
}

fn input_state(k: u32) -> State {
    var y = State();
    for (var i = 0u; i < N_STATE; i++) {
        y[i] = input(k + i);
    }
    return y;
}

fn put_state(k: u32, y: State) {
    for (var i = 0u; i < N_STATE; i++) {
        put(k + i, y[i]);
    }
}

const CASE_T: u32 = 12u;
const CASE_Y: u32 = 16u;

fn input_case() {
    cc = case_constants(LandingConditions(input(0u), input(1u), input(2u), 0u));
    var mem = TireMemory(0.0, 0.0, 0.0, 0.0);
    if input(6u) > 0.0 {
        mem = tire_memory_at(input(6u));
    }
    disc = Discrete(u32(input(3u)), input(4u), input(5u), mem, u32(input(7u)), u32(input(8u)), input(9u),
        u32(input(10u)), u32(input(11u)), u32(input(13u)), u32(input(14u)),
        u32(input(15u)));
}

fn put_forces(k: u32, f: Forces) {
    let v = array<f32, 24>(f.stroke_m, f.stroke_rate_mps, f.ground_force_n, f.tire_deflection_m,
        f.tire_deflection_rate_mps, f.drag_force_n, f.hydraulic_force_n, f.dynamic_pressure_pa, f.valve_lift_m,
        f.air_force_n, f.friction_force_n,
        f.strut_force_n, f.normal_force_n, f.a1_mps2, f.a2_mps2, f.omega_dot, f.fore_aft_force_n,
        f.spring_back_force_n, f.ax_mps2, f.bending_force_n, f.wing_force_n, f.af_mps2, f.wing_damper_power_w,
        f.fore_aft_damper_power_w);
    for (var i = 0u; i < 24u; i++) {
        put(k + i, v[i]);
    }
}

fn peak_signal(j: u32, t: f32) -> f32 {
    return input(1u + 3u * j) * sin(input(2u + 3u * j) * t + input(3u + 3u * j));
}

// The Dormand-Prince step of step_args's case, and its first stage.
var<private> step_k1: State;

fn dopri5_case() -> Dopri5Step {
    input_case();
    let y0 = input_state(CASE_Y);
    let t0 = input(CASE_T);
    let h = input(CASE_Y + N_STATE);
    step_k1 = landing_rhs(t0, y0);
    return dopri5_finish(t0, y0, h, rk_stages(t0, y0, step_k1, h, METHOD_DOPRI5, false, y0, Block()));
}

// The ROS34PW2 step of ros_step_args's case (the valve's Jacobian at its start), and its first
// stage.
fn ros34pw2_case() -> RosenbrockStep {
    input_case();
    let y0 = input_state(CASE_Y);
    let t0 = input(CASE_T);
    let h = input(CASE_Y + N_STATE);
    step_k1 = landing_rhs(t0, y0);
    let jac = valve_jacobian(disc, y0, evaluate(cc, disc, t0, y0));
    return ros34pw2_finish(t0, y0, step_k1, h, rk_stages(t0, y0, step_k1, h, METHOD_ROS34PW2, false, y0, jac), jac);
}

fn input_block(k: u32) -> Block {
    var j = Block();
    for (var i = 0u; i < STIFF_BLOCK; i++) {
        j[i] = vec4<f32>(input(k + 4u * i), input(k + 4u * i + 1u), input(k + 4u * i + 2u), input(k + 4u * i + 3u));
    }
    return j;
}

// peak_rust's sequence in the private tracker `peaks`; the number of metrics tracked.
fn peak_sequence() -> u32 {
    peaks = peaks_new();
    for (var k = 0u; k < 12u; k++) {
        let t = f32(k) * input(0u);
        if k == 6u {
            peaks_break_segment(&peaks);
        }
        var values = Metrics();
        for (var j = 0u; j < N_METRICS; j++) {
            values[j] = peak_signal(j, t);
        }
        let want = peaks_push(&peaks, t, values);
        for (var j = 0u; j < N_METRICS; j++) {
            if want[j] >= 0.0 {
                peaks_refine(&peaks, j, want[j], peak_signal(j, want[j]), peaks.win_t, peaks.win_v[j]);
            }
        }
    }
    return select(METRIC_FIRST_OPTIONAL, N_METRICS, has_optional_states());
}
";

/// The build of every part but the active control (`every_part_with_the_valve`), the last of
/// `Variant::ALL`'s with the valve.
fn every_part_with_the_valve() -> Variant {
    Variant::ALL.into_iter().rfind(|v| v.band_pass).expect("a build with the valve")
}

/// The build of every part but the valve, with the active control (`Variant::ALL`'s last).
fn every_part_with_the_control() -> Variant {
    let v = Variant::ALL[Variant::ALL.len() - 1];
    assert!(v.active_control && v.optional_states && !v.band_pass, "{v:?}");
    v
}

/// The shader of `variant` (with DOPRI5's stages, which the builds with the valve leave out) with
/// the harness and one entry point `parity_<k>` per case, each with its number of arguments and
/// results.
fn parity_source(variant: Variant, cases: &[(usize, &Parity)]) -> String {
    let mut s = shader_source_every_method(variant);
    s.push_str(HARNESS);
    for (k, (n_args, p)) in cases.iter().enumerate() {
        write!(
            s,
            "
@compute @workgroup_size(64)
fn parity_{k}(@builtin(global_invocation_id) gid: vec3<u32>) {{
    let i = gid.x;
    gear = gears[i % {N_GEARS}u];
    parity_in = i * {n_args}u;
    parity_at = i * {}u;
    {}
}}
",
            p.n_out(),
            p.wgsl
        )
        .expect("a String");
    }
    s
}

/// A device with the harness's bindings: the gears, the arguments and the results.
struct Harness {
    device: wgpu::Device,
    queue: wgpu::Queue,
    bindings: wgpu::BindGroupLayout,
    layout: wgpu::PipelineLayout,
}

impl Harness {
    fn new() -> Harness {
        let opened = pick_adapter(&instance(), None).and_then(|a| open_device(&a, Precision::F32));
        let (device, queue) = opened.unwrap_or_else(|e| panic!("no usable GPU adapter: {e}"));
        let entry = |binding, read_only| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let bindings = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("parity bindings"),
            entries: &[entry(3, true), entry(4, true), entry(5, false)],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("parity layout"),
            bind_group_layouts: &[Some(&bindings)],
            immediate_size: 0,
        });
        Harness { device, queue, bindings, layout }
    }

    fn buffer(&self, bytes: &[u8], usage: wgpu::BufferUsages) -> wgpu::Buffer {
        let buffer = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: None,
            size: bytes.len().max(16) as u64,
            usage: usage | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        self.queue.write_buffer(&buffer, 0, bytes);
        buffer
    }

    /// Run entry point `entry` of `module` on `SAMPLES` samples; its `n_out` results per sample.
    fn run(
        &self,
        module: &wgpu::ShaderModule,
        entry: &str,
        gears: &wgpu::Buffer,
        args: &[f32],
        n_out: usize,
    ) -> Vec<f32> {
        use wgpu::BufferUsages as B;
        let pipeline = self.device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(entry),
            layout: Some(&self.layout),
            module,
            entry_point: Some(entry),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            cache: None,
        });
        let args = self.buffer(bytemuck::cast_slice(args), B::STORAGE);
        let bytes = (SAMPLES * n_out * 4) as u64;
        let out = self.buffer(&vec![0; bytes as usize], B::STORAGE | B::COPY_SRC);
        let staging = self.buffer(&vec![0; bytes as usize], B::MAP_READ);
        let bind = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &self.bindings,
            entries: &[
                wgpu::BindGroupEntry { binding: 3, resource: gears.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 4, resource: args.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 5, resource: out.as_entire_binding() },
            ],
        });
        let mut enc = self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: None });
        {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: None, timestamp_writes: None });
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &bind, &[]);
            pass.dispatch_workgroups((SAMPLES / 64) as u32, 1, 1);
        }
        enc.copy_buffer_to_buffer(&out, 0, &staging, 0, bytes);
        self.queue.submit([enc.finish()]);
        staging.slice(..bytes).map_async(wgpu::MapMode::Read, |r| r.expect("results mapped"));
        self.device.poll(wgpu::PollType::wait_indefinitely()).expect("the dispatch finishes");
        let view = staging.slice(..bytes).get_mapped_range().expect("mapped");
        bytemuck::cast_slice(&view).to_vec()
    }
}

/// The worst result of one group of a case's results (`Parity::results`): its ratio to the
/// tolerance, the result's index, the sample, and the two values.
#[derive(Clone, Copy)]
struct Worst {
    ratio: f64,
    /// Samples with a result of the group beyond its tolerance.
    over: usize,
    result: usize,
    sample: usize,
    gpu: f64,
    rust: f64,
}

/// Compare a case's GPU results with Rust's: the worst of each group of results.
fn compare(p: &Parity, gears: &[GearParams], args: &[Vec<f64>], gpu: &[f32]) -> Vec<Worst> {
    let n_out = p.n_out();
    let group: Vec<usize> = p.results.iter().enumerate().flat_map(|(k, (_, n))| vec![k; *n]).collect();
    let applies: Vec<usize> = (0..SAMPLES).filter(|i| (p.applies)(&gears[i % N_GEARS])).collect();
    assert!(applies.len() * 8 >= SAMPLES, "{:?}: only {} samples have a gear it applies to", p.tests, applies.len());
    let rust: Vec<Vec<f64>> = applies.iter().map(|&i| (p.rust)(&gears[i % N_GEARS], &args[i])).collect();
    let scale: Vec<f64> = (0..n_out)
        .map(|j| rust.iter().map(|r| r[j].abs()).filter(|v| v.is_finite() && *v < 1e38).fold(0.0, f64::max))
        .collect();
    let mut worst: Vec<Worst> = (0..p.results.len())
        .map(|k| {
            let first = group.iter().position(|g| *g == k).expect("a result in each group");
            Worst { ratio: 0.0, over: 0, result: first, sample: 0, gpu: 0.0, rust: 0.0 }
        })
        .collect();
    for (r, &i) in rust.iter().zip(&applies) {
        assert_eq!(r.len(), n_out, "{:?}: Rust gives {} results", p.tests, r.len());
        let mut over = vec![false; p.results.len()];
        for j in 0..n_out {
            let g = f64::from(gpu[i * n_out + j]);
            let tol = p.tol.rel * r[j].abs() + p.tol.floor * scale[j] + p.tol.abs;
            let ratio = match (g.is_nan(), r[j].is_nan()) {
                (true, true) => 0.0,
                (false, false) if g == r[j] => 0.0,
                (false, false) if tol > 0.0 => (g - r[j]).abs() / tol,
                _ => f64::INFINITY,
            };
            let w = &mut worst[group[j]];
            over[group[j]] |= ratio > 1.0;
            if ratio > w.ratio {
                *w = Worst { ratio, result: j, sample: i, gpu: g, rust: r[j], ..*w };
            }
        }
        for (w, o) in worst.iter_mut().zip(over) {
            w.over += usize::from(o);
        }
    }
    worst
}

/// Every mirrored function agrees with its Rust original on every sample, within `Tol`, in the
/// build of every part with the valve (the active control's functions: `control_functions_match_rust`).
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn mirrored_functions_match_rust() {
    check_parities(every_part_with_the_valve(), &gear_pool(), &parities());
}

/// The active control's mirrored functions agree with their Rust originals on every sample,
/// within `Tol`, in the build of every part with the control, on the gear pool with the ACOLAG
/// control on each gear (`control_pool`).
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn control_functions_match_rust() {
    check_parities(every_part_with_the_control(), &control_pool(), &control_parities());
}

// ---- The active control -------------------------------------------------------------------

/// The gear pool with the ACOLAG active control (`campaigns/gears/acolag-active.toml`) on every
/// gear, its impact limit and its roll-out band scaled to the gear's weight and its port and line
/// areas to the gear's hydraulic area, each scattered a little; the valve, the F4H-1 chamber
/// and Wahi's discharge law taken off (a gear with the control has none of them, `gear::strut`),
/// Wahi's gears with the active gear's discharge coefficients.
fn control_pool() -> Vec<GearParams> {
    let active = shipped::gear("acolag-active", &[]).expect("the active gear").gear;
    let base = active.strut.active_control.expect("its control");
    let (weight, area) = ((active.mass.upper_kg + active.mass.lower_kg) * 9.80665, active.strut.hydraulic_area_m2);
    gear_pool()
        .into_iter()
        .enumerate()
        .map(|(i, mut g)| {
            let mut r = Mix(0xAC_0000 + i as u64);
            let (w, a) = ((g.mass.upper_kg + g.mass.lower_kg) * 9.80665 / weight, g.strut.hydraulic_area_m2 / area);
            let mut ac = base;
            for f in
                [&mut ac.limit_force_n, &mut ac.tolerance_n, &mut ac.rollout_tolerance_n, &mut ac.designed_impulse_n_s]
            {
                *f *= w * r.uniform(0.8, 1.2);
            }
            for f in [&mut ac.bleed_area_m2, &mut ac.injection_area_m2, &mut ac.line_area_m2] {
                *f *= a * r.uniform(0.7, 1.3);
            }
            ac.head_m *= r.uniform(0.0, 2.0);
            ac.line_loss_heads *= r.uniform(0.5, 2.0);
            ac.sensor_omega_rad_s *= r.uniform(0.7, 1.3);
            g.strut.band_pass = None;
            g.strut.hp_chamber = None;
            if g.strut.wahi_discharge.take().is_some() {
                // Wahi's law set C_d; without it, the strut's are the active gear's.
                g.strut.discharge_coefficient = active.strut.discharge_coefficient;
                g.strut.extension_discharge_coefficient = active.strut.extension_discharge_coefficient;
            }
            g.strut.active_control = Some(ac);
            g
        })
        .collect()
}

fn control_of(g: &GearParams) -> ActiveControl {
    g.strut.active_control.expect("a control-pool gear")
}

/// The mode of code `code` (the shader's CONTROL_*), the ramp from `start_s`.
fn mode_of(code: f64, start_s: f64) -> ControlMode {
    match code as u32 {
        0 => ControlMode::Passive,
        1 => ControlMode::Impact,
        2 => ControlMode::Ramp { start_s },
        _ => ControlMode::RollOut,
    }
}

/// A control volume, m^3: up to a fifth of the strut's swept volume either way.
fn control_volume(r: &mut Mix, g: &GearParams) -> f64 {
    r.uniform(-0.2, 0.2) * g.strut.hydraulic_area_m2 * g.strut.max_stroke_m
}

/// `case_args` and the control's: its seven state variables (`ix::CONTROL_VOLUME` on, after the
/// valve's, which are 0 without a valve), then the mode's code, the ramp's start, the spool's
/// side and whether it rests on its stop (its position then its side's stop).
fn control_case_args(r: &mut Mix, g: &GearParams) -> Vec<f64> {
    let mut x = case_args(r, g);
    let ac = control_of(g);
    let side = if r.next() < 0.5 { 1.0 } else { -1.0 };
    let at_stop = r.flag(0.2);
    let spool = if at_stop != 0.0 { side } else { r.uniform(-1.0, 1.0) };
    x.extend([control_volume(r, g), spool, ac.limit_force_n * r.uniform(0.0, 2.0), r.uniform(-1e6, 1e6)]);
    x.extend([r.uniform(-5e3, 5e3), r.uniform(0.0, 5e3), r.uniform(0.0, 5e4)]);
    let code = (r.next() * 4.0).floor().min(3.0);
    // The ramp started before the case's time (argument 12).
    x.extend([code, r.uniform(0.0, x[12]), side, at_stop]);
    x
}

/// The case of `control_case_args` in Rust.
fn control_case_of(g: &GearParams, x: &[f64]) -> (CaseConstants, Discrete, f64, [f64; N_CONTROL_STATE]) {
    let (c, mut d, t, y20) = case_of(g, x);
    let mut y = [0.0; N_CONTROL_STATE];
    y[..N_STATE].copy_from_slice(&y20);
    let k = CASE_Y + N_STATE;
    y[N_STATE..].copy_from_slice(&x[k..k + N_CONTROL]);
    let m = k + N_CONTROL;
    d.control = mode_of(x[m], x[m + 1]);
    d.spool_side = x[m + 2];
    d.spool_at_stop = x[m + 3] != 0.0;
    (c, d, t, y)
}

/// The control's fields of `Forces`, as the shader's `ControlForces`.
fn control_forces_vec(f: &Forces) -> Vec<f64> {
    vec![
        f.control_flow_m3_s,
        f.control_source_power_w,
        f.control_loss_power_w,
        f.orifice_power_w,
        f.spool_command_per_s,
        f.sensor_accel_n_s2,
        f.control_limit_n,
        f.control_tolerance_n,
    ]
}

/// The active control's functions (`shaders/active_control.wgsl`), in the build with the control
/// on `control_pool`'s gears.
fn control_parities() -> Vec<Parity> {
    vec![
        Parity {
            tests: &[
                "control_air_volume_ratio",
                "control_air_pressure_ratio",
                "control_air_pressure_ratio_rate",
                "air_energy_j",
            ],
            wgsl: "let s = input(0u);
                let v = input(1u);
                put(0u, control_air_volume_ratio(s, v));
                put(1u, control_air_pressure_ratio(s, v));
                put(2u, control_air_pressure_ratio_rate(input(2u), s, input(3u), v, input(4u)));
                put(3u, air_energy_j(s, v));",
            results: &[
                ("air_volume_ratio", 1),
                ("air_pressure_ratio", 1),
                ("air_pressure_ratio_rate", 1),
                ("air_energy_j", 1),
            ],
            // The stroke from an air volume ratio of 0.06 (near exhaustion) to 1.05 with the
            // control volume.
            args: |r, g| {
                let p = &g.strut;
                let v_c = control_volume(r, g);
                let s = ((1.0 - r.uniform(0.06, 1.05)) * p.air_volume_m3 - v_c) / p.pneumatic_area_m2;
                vec![s, v_c, r.uniform(0.5, 20.0), r.uniform(-3.0, 3.0), r.uniform(-0.02, 0.02)]
            },
            rust: |g, x| {
                let p = &g.strut;
                vec![
                    active_control::air_volume_ratio(p, x[0], x[1]),
                    active_control::air_pressure_ratio(p, x[0], x[1]),
                    active_control::air_pressure_ratio_rate(p, x[2], x[0], x[3], x[1], x[4]),
                    active_control::air_energy_j(p, x[0], x[1]),
                ]
            },
            applies: any,
            tol: CONDITIONED,
        },
        Parity {
            tests: &["orifice_resistances", "path_conductance", "port_area_m2", "source_pressure_pa"],
            wgsl: "let r = orifice_resistances(input(0u));
                put(0u, r.x);
                put(1u, r.y);
                put(2u, path_conductance(gear.strut.oil_density_kg_m3, input(1u)));
                put(3u, port_area_m2(input(2u), input(3u)));
                put(4u, source_pressure_pa(gear.strut.oil_density_kg_m3, input(2u)));",
            results: &[
                ("orifice_resistances", 2),
                ("path_conductance", 1),
                ("port_area_m2", 1),
                ("source_pressure_pa", 1),
            ],
            args: |r, g| {
                let side = if r.next() < 0.5 { 1.0 } else { -1.0 };
                vec![stroke(r, g), r.uniform(0.0, control_of(g).bleed_area_m2), side, r.uniform(-1.2, 1.2)]
            },
            rust: |g, x| {
                let (p, ac) = (&g.strut, control_of(g));
                let (r_c, r_e) = active_control::orifice_resistances(p, x[0]);
                vec![
                    r_c,
                    r_e,
                    active_control::path_conductance(&ac, p.oil_density_kg_m3, x[1]),
                    active_control::port_area_m2(&ac, x[2], x[3]),
                    active_control::source_pressure_pa(&ac, p.oil_density_kg_m3, x[2]),
                ]
            },
            applies: any,
            tol: MODEL,
        },
        Parity {
            tests: &["control_flow", "root_in"],
            wgsl: "let cf = control_flow(input(0u), input(1u), input(2u), input(3u), input(4u));
                put(0u, cf.flow_m3_s);
                put(1u, cf.orifice_rate_mps);
                put(2u, cf.source_pressure_pa);",
            results: &[
                ("control_flow: flow_m3_s", 1),
                ("control_flow: orifice_rate_mps", 1),
                ("control_flow: source_pressure_pa", 1),
            ],
            // Either port, shut in a tenth of the samples, at the strut's stroke rates and air
            // pressures (from the accumulator's to beyond the reservoir's).
            args: |r, g| {
                let ac = control_of(g);
                let side = if r.next() < 0.5 { 1.0 } else { -1.0 };
                let full = if side > 0.0 { ac.bleed_area_m2 } else { ac.injection_area_m2 };
                let area = if r.next() < 0.1 { 0.0 } else { full * r.uniform(0.0, 1.0) };
                vec![side, area, stroke(r, g), r.uniform(-3.0, 3.0), r.uniform(2e5, 2.5e7)]
            },
            rust: |g, x| {
                let cf = active_control::control_flow(&g.strut, &control_of(g), x[0], x[1], x[2], x[3], x[4]);
                vec![cf.flow_m3_s, cf.orifice_rate_mps, cf.source_pressure_pa]
            },
            applies: any,
            tol: MODEL,
        },
        Parity {
            tests: &[
                "reference_n",
                "dead_band_n",
                "commanded_spool_rate",
                "sensor_accel",
                "control_mode_code",
                "rollout_reference_n",
                "ramp_fraction",
            ],
            // The wing force at rest is the constants' m_f g - L_f: given here as -L_f alone.
            wgsl: "cc.m_f = 0.0;
                cc.lift_f_n = -input(9u);
                let mode = ControlMode(u32(input(0u)), input(1u));
                let t = input(2u);
                let r = reference_n(mode, t);
                put(0u, r.x);
                put(1u, r.y);
                put(2u, dead_band_n(input(3u), r.y));
                put(3u, commanded_spool_rate(mode, t, input(4u), input(5u)));
                put(4u, sensor_accel(input(6u), input(5u), input(7u)));
                put(5u, control_mode_code(mode, input(8u)));
                put(6u, rollout_reference_n());
                put(7u, ramp_fraction(mode, t));",
            results: &[
                ("reference_n", 2),
                ("dead_band_n", 1),
                ("commanded_spool_rate", 1),
                ("sensor_accel", 1),
                ("ControlMode::code", 1),
                ("rollout_reference_n", 1),
                ("ramp_fraction", 1),
            ],
            // Every mode, the ramp from before its start to after its end, force errors within and
            // beyond the band.
            args: |r, g| {
                let ac = control_of(g);
                let code = (r.next() * 4.0).floor().min(3.0);
                let start = r.uniform(0.0, 0.2);
                let side = if r.next() < 0.5 { 1.0 } else { -1.0 };
                vec![
                    code,
                    start,
                    start + r.uniform(-0.2, 2.0) * ac.ramp_time_s,
                    r.uniform(-3.0, 3.0) * ac.tolerance_n,
                    r.uniform(-500.0, 500.0),
                    ac.limit_force_n * r.uniform(0.0, 2.0),
                    ac.limit_force_n * r.uniform(-1.0, 3.0),
                    r.uniform(-1e6, 1e6),
                    side,
                    r.uniform(-0.5, 0.5) * ac.limit_force_n,
                ]
            },
            rust: |g, x| {
                let ac = control_of(g);
                let mode = mode_of(x[0], x[1]);
                let (limit, tol) = active_control::reference_n(&ac, mode, x[2], x[9]);
                vec![
                    limit,
                    tol,
                    active_control::dead_band_n(x[3], tol),
                    active_control::commanded_spool_rate(&ac, mode, x[2], x[4], x[5], x[9]),
                    active_control::sensor_accel(&ac, x[6], x[5], x[7]),
                    mode.code(x[8]),
                    active_control::rollout_reference_n(&ac, x[9]),
                    active_control::ramp_fraction(&ac, mode, x[2]),
                ]
            },
            applies: any,
            tol: MODEL,
        },
        Parity {
            tests: &["controlled_orifice_force_n"],
            wgsl: "var y = State();
                y[IX_Q_AIR] = input(4u);
                y[IX_SPOOL] = input(1u);
                let o = controlled_orifice_force_n(input(0u), y, input(2u), input(3u));
                put(0u, o.force_n);
                put(1u, o.flow_m3_s);
                put(2u, o.source_power_w);
                put(3u, o.loss_power_w);
                put(4u, o.orifice_power_w);",
            results: &[
                ("controlled_orifice_force_n", 1),
                ("control_flow_m3_s", 1),
                ("control_source_power_w", 1),
                ("control_loss_power_w", 1),
                ("orifice_power_w", 1),
            ],
            args: |r, g| {
                let side = if r.next() < 0.5 { 1.0 } else { -1.0 };
                let s = stroke(r, g);
                let q = strut::air_pressure_ratio(&g.strut, s.max(0.0)) * r.uniform(0.9, 1.1);
                vec![side, r.uniform(-1.1, 1.1), s, r.uniform(-3.0, 3.0), q]
            },
            rust: |g, x| {
                let mut y = [0.0; N_CONTROL_STATE];
                y[ix::Q_AIR] = x[4];
                y[ix::SPOOL] = x[1];
                let d = Discrete {
                    phase: Phase::Free { slip_dir: 1.0 },
                    tire_memory: TireMemory::NONE,
                    spun_up: false,
                    bumps_placed: true,
                    bump_shift_m: 0.0,
                    on_bump: false,
                    passed_lowest: false,
                    valve_seated: true,
                    hp_pushed: false,
                    hp_tube: false,
                    control: ControlMode::Impact,
                    spool_side: x[0],
                    spool_at_stop: false,
                };
                let mut f = Forces::default();
                let f_h1 = controlled_orifice_force_n(&g.strut, &control_of(g), &d, &y, x[2], x[3], &mut f);
                vec![f_h1, f.control_flow_m3_s, f.control_source_power_w, f.control_loss_power_w, f.orifice_power_w]
            },
            applies: any,
            tol: MODEL,
        },
        Parity {
            tests: &["control_forces", "control_derivative", "control_events"],
            wgsl: "input_case();
                let y = input_state(CASE_Y);
                let k = CASE_Y + N_STATE;
                control = ControlState(ControlMode(u32(input(k)), input(k + 1u)), input(k + 2u), u32(input(k + 3u)));
                let t = input(CASE_T);
                let f = evaluate(cc, disc, t, y);
                let cf = control_forces(disc, t, y, f);
                let v = array<f32, 8>(cf.control_flow_m3_s, cf.control_source_power_w, cf.control_loss_power_w,
                    cf.orifice_power_w, cf.spool_command_per_s, cf.sensor_accel_n_s2, cf.control_limit_n,
                    cf.control_tolerance_n);
                for (var i = 0u; i < 8u; i++) {
                    put(i, v[i]);
                }
                put_forces(8u, f);
                put_state(32u, derivative(cc, disc, t, y, f));
                let e = event_values(cc, disc, t, y, f);
                for (var i = 0u; i < N_EVENTS; i++) {
                    put(32u + N_STATE + i, e[i]);
                }",
            results: &[
                ("evaluate with the control: its fields (control_forces)", 8),
                ("evaluate with the control", 24),
                ("derivative with the control (control_derivative)", N_CONTROL_STATE),
                ("event_values with the control (control_events)", N_EVENTS),
            ],
            args: control_case_args,
            rust: |g, x| {
                let (c, d, t, y) = control_case_of(g, x);
                let f = evaluate(g, &c, &d, t, &y);
                let mut out = control_forces_vec(&f);
                out.extend(forces_vec(&f));
                out.extend(derivative(g, &c, &d, &y, &f));
                out.extend(event_values(g, &c, &d, &y, &f));
                out
            },
            applies: any,
            tol: MODEL,
        },
    ]
}

/// Run `cases` on `gears` in the build `variant` and compare each with Rust.
fn check_parities(variant: Variant, gears: &[GearParams], cases: &[Parity]) {
    let h = Harness::new();
    let gpu_gears: Vec<GpuGear> = gears.iter().map(GpuGear::from).collect();
    let gear_buffer = h.buffer(bytemuck::cast_slice(&gpu_gears), wgpu::BufferUsages::STORAGE);
    // The arguments of each case's samples, rounded to f32 for both sides.
    let args: Vec<Vec<Vec<f64>>> = cases
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let mut r = Mix(0xA5_0000 + k as u64);
            (0..SAMPLES)
                .map(|i| (p.args)(&mut r, &gears[i % N_GEARS]).iter().map(|a| f64::from(*a as f32)).collect())
                .collect()
        })
        .collect();
    let shapes: Vec<(usize, &Parity)> = cases
        .iter()
        .zip(&args)
        .map(|(p, a)| {
            assert!(a.iter().all(|s| s.len() == a[0].len()), "{:?}: samples of different lengths", p.tests);
            (a[0].len(), p)
        })
        .collect();
    let src = parity_source(variant, &shapes);
    // As the runner compiles the landing shader (gpu::runner::compile): every loop here is
    // bounded by its own counts.
    let checks = wgpu::ShaderRuntimeChecks { force_loop_bounding: false, ..wgpu::ShaderRuntimeChecks::checked() };
    // SAFETY: the one check switched off guards against unbounded loops, and every loop of the
    // shader and of the harness has a fixed or budgeted trip count.
    let module = unsafe {
        h.device.create_shader_module_trusted(
            wgpu::ShaderModuleDescriptor { label: Some("parity"), source: wgpu::ShaderSource::Wgsl(src.into()) },
            checks,
        )
    };
    let mut failures = Vec::new();
    for (k, p) in cases.iter().enumerate() {
        let flat: Vec<f32> = args[k].iter().flatten().map(|a| *a as f32).collect();
        let gpu = h.run(&module, &format!("parity_{k}"), &gear_buffer, &flat, p.n_out());
        for w in compare(p, gears, &args[k], &gpu) {
            let name = p.result_name(w.result);
            eprintln!("{name:<96} {:>9.4} of its tolerance", w.ratio);
            if w.ratio > 1.0 {
                let gear = w.sample % N_GEARS;
                failures.push(format!(
                    "{name}: {} of {SAMPLES} samples differ; the worst is {:e} on the GPU, {:e} in Rust ({:.3e} \
                     of its tolerance), for gear {gear} ({} varied) and the arguments {:?}",
                    w.over,
                    w.gpu,
                    w.rust,
                    w.ratio,
                    SHIPPED[gear % SHIPPED.len()],
                    &args[k][w.sample]
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{} mirrored results differ from Rust:\n{}", failures.len(), failures.join("\n"));
}

// ---- The tags ------------------------------------------------------------------------------

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Every `mirrors <path>` in the shaders (`model::`, `solver::` or `gpu::`): the WGSL function it
/// stands above (None for a struct or a comment inside a function) and the Rust path.
fn tags() -> Vec<(String, Option<String>, String)> {
    let mut out = Vec::new();
    let mut dir: Vec<_> =
        std::fs::read_dir(root().join("shaders")).expect("shaders/").map(|e| e.unwrap().path()).collect();
    dir.sort();
    for path in dir {
        let text = std::fs::read_to_string(&path).expect("a shader file");
        let lines: Vec<&str> = text.lines().collect();
        for (n, line) in lines.iter().enumerate() {
            for (at, _) in line.match_indices("mirrors ") {
                let rest = &line[at + "mirrors ".len()..];
                let path_len =
                    rest.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == ':')).unwrap_or(rest.len());
                let rust = rest[..path_len].trim_end_matches(':');
                if !["model::", "solver::", "gpu::"].iter().any(|r| rust.starts_with(r)) {
                    continue;
                }
                // The function this comment block stands above, if it is a top-level comment.
                let below = lines[n..].iter().find(|l| !l.starts_with("//"));
                let wgsl_fn = below
                    .filter(|_| line.starts_with("//"))
                    .and_then(|l| l.strip_prefix("fn "))
                    .map(|l| l[..l.find('(').unwrap()].to_string());
                out.push((
                    format!("{}:{}", path.file_name().unwrap().to_string_lossy(), n + 1),
                    wgsl_fn,
                    rust.to_string(),
                ));
            }
        }
    }
    out
}

/// Whether `line` declares the item `name` of `kind` (`fn`, `struct`, ...), public or not.
fn declares(line: &str, kind: &str, name: &str) -> bool {
    let l = line.trim_start().trim_start_matches("pub(crate) ").trim_start_matches("pub ");
    l.strip_prefix(kind)
        .and_then(|r| r.strip_prefix(' '))
        .and_then(|r| r.strip_prefix(name))
        .is_some_and(|r| !r.starts_with(|c: char| c.is_ascii_alphanumeric() || c == '_'))
}

/// Whether the Rust item at `path` exists: the longest prefix that is a module's file under
/// src/, then an item of that file (`fn`, `struct`, `enum`, ...) or `Type::method`, a `fn` in
/// an `impl` block of the type (from its `impl` line to the `}` that closes it at column 0).
fn resolves(path: &str) -> Result<(), String> {
    let segs: Vec<&str> = path.split("::").collect();
    let file = (1..=segs.len()).rev().find_map(|k| {
        let stem = root().join("src").join(segs[..k].join("/"));
        [stem.with_extension("rs"), stem.join("mod.rs")].into_iter().find(|f| f.is_file()).map(|f| (k, f))
    });
    let Some((k, file)) = file else { return Err(format!("no module file for {path}")) };
    let text = std::fs::read_to_string(&file).expect("a source file");
    let kinds = ["fn", "struct", "enum", "trait", "type", "const", "mod"];
    let item = |name: &str| text.lines().any(|l| kinds.iter().any(|kind| declares(l, kind, name)));
    let words =
        |l: &str| l.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).map(str::to_string).collect::<Vec<_>>();
    match &segs[k..] {
        [] => Ok(()),
        [name] if item(name) => Ok(()),
        [ty, method] if item(ty) => {
            let mut in_impl = false;
            for l in text.lines() {
                if l.starts_with("impl") {
                    in_impl = words(l).iter().any(|w| w == ty);
                } else if l == "}" {
                    in_impl = false;
                } else if in_impl && declares(l, "fn", method) {
                    return Ok(());
                }
            }
            Err(format!("{}: no fn {method} in an impl of {ty}", file.display()))
        }
        rest => Err(format!("{}: no item {}", file.display(), rest.join("::"))),
    }
}

/// Every `// mirrors` tag of the shaders names a Rust function, type or method that exists.
#[test]
fn mirror_tags_name_existing_rust_items() {
    let tags = tags();
    assert!(tags.len() > 90, "only {} mirrors tags found", tags.len());
    let broken: Vec<String> = tags
        .iter()
        .filter_map(|(at, _, rust)| resolves(rust).err().map(|e| format!("{at}: mirrors {rust}: {e}")))
        .collect();
    assert!(broken.is_empty(), "tags that name no Rust item:\n{}", broken.join("\n"));
}

/// The mirrored functions without a parity case of their own, and why.
const NOT_HERE: [(&str, &str); 21] = [
    (
        "landing_rhs",
        "private to solver::landing; the step's case runs it, and tests/it/gpu_equivalence.rs every landing",
    ),
    ("landing_forces", "private to solver::landing; tests/it/gpu_equivalence.rs runs it in every landing"),
    ("metric_values", "private to solver::landing; tests/it/gpu_equivalence.rs compares every metric"),
    ("run_sample", "private to solver::landing; tests/it/gpu_equivalence.rs compares every metric"),
    ("run_at_edge", "private to solver::landing; tests/it/gpu_equivalence.rs runs the ground profiles"),
    ("take_step", "private to solver::landing; its stages are the step's case (rk_stages, dopri5_finish)"),
    ("flight_time_s", "private to solver::landing; tests/it/gpu_equivalence.rs runs bounces"),
    ("simulate", "the whole landing: tests/it/gpu_equivalence.rs"),
    ("energy_residual", "private to solver::landing; tests/it/gpu_equivalence.rs compares the energy error"),
    ("lock_strut", "a closure of solver::landing::apply_events; tests/it/gpu_equivalence.rs"),
    ("apply_events", "private to solver::landing; tests/it/gpu_equivalence.rs compares every status"),
    ("loading_force_ln", "covered by loading_force_n's case"),
    ("loading_segment_at", "covered by loading_force_n's case"),
    ("history_row", "private to solver::landing; tests/it/gpu_samples.rs compares every column of the samples"),
    ("run_take_samples", "private to solver::landing; tests/it/gpu_samples.rs compares the samples of whole landings"),
    (
        "control_sample",
        "private to solver::landing; tests/it/gpu_equivalence.rs compares the control's peak flows in its landings",
    ),
    ("apply_control_events", "private to solver::landing; tests/it/gpu_equivalence.rs compares the control's phases"),
    ("strut_energy_residual", "private to solver::landing; the control's landings of tests/it/gpu_equivalence.rs"),
    ("start_at_rest", "private to solver::landing; the roll-out pair of tests/it/gpu_equivalence.rs"),
    ("rest_state", "private to solver::landing; the roll-out pair of tests/it/gpu_equivalence.rs"),
    ("rest_spool_side", "private to solver::landing; the roll-out pair of tests/it/gpu_equivalence.rs"),
];

/// Every mirrored WGSL function has a parity case or a reason in `NOT_HERE`, and every name a
/// case or `NOT_HERE` gives is a mirrored function.
#[test]
fn every_mirrored_function_has_a_parity_case() {
    let mirrored: BTreeSet<String> = tags().into_iter().filter_map(|(_, f, _)| f).collect();
    let cases: Vec<Parity> = parities().into_iter().chain(control_parities()).collect();
    let tested: BTreeSet<String> = cases.iter().flat_map(|p| p.tests.iter().map(|s| s.to_string())).collect();
    let exempt: BTreeSet<String> = NOT_HERE.iter().map(|(f, _)| f.to_string()).collect();
    let untested: Vec<&String> = mirrored.iter().filter(|f| !tested.contains(*f) && !exempt.contains(*f)).collect();
    assert!(untested.is_empty(), "mirrored functions without a parity case: {untested:?}");
    let unknown: Vec<&String> = tested.union(&exempt).filter(|f| !mirrored.contains(*f)).collect();
    assert!(unknown.is_empty(), "names that are no mirrored function: {unknown:?}");
}
