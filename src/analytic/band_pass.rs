//! Bendix SN-64-1's simplified band-pass model (§III, eqs. 4-12) and its closed forms, and the
//! time-lag formulas of its F4H-1 study (§II).
//!
//! The simplified model isolates the valve: a prescribed stroke `Z2(t)` drives oil from the
//! dynamic chamber (volume Vp1, constant) through the main orifice Ao1 (constant) into the air
//! chamber at constant pressure P2, and through the valve's bleeds and plunger; the main mass
//! does not move (eqs. 4-6). Its physics is the landing model's, `model::band_pass::valve_rates`,
//! with a drive of constant orifice and volume; this module adds
//!
//! - the null pressures, eqs. (7)-(8): the steady state at a constant stroke rate, valve shut;
//! - the plunger's natural frequency, eq. (12), full and without the spring;
//! - the linearised system about the null (the Jacobian of `valve_rates`, the plunger free)
//!   and its eigenvalues, which the report finds to be two real roots and one complex pair;
//! - the transient under the report's bump, a half-sine stroke on the steady rate, integrated
//!   by ROS34PW2 with the seat as an event, the valve active or locked shut;
//! - the lags of §II: `dt1 = lambda/2v`, `dt2` as printed and in its consistent form, the
//!   compressibility test and the fluid spring of a conventional strut.

use num_complex::Complex64;
use std::f64::consts::PI;

use crate::model::band_pass::{N_VALVE, ValveDrive, ValveState, dynamic_volume_m3, flow_coefficient, valve_rates};
use crate::model::params::{BandPass, GearParams};
use crate::model::strut::net_orifice_area_m2;
use crate::solver::ode::{Block, error_norm, find_root, ros34pw2_step, rosenbrock_step_factor};

/// The simplified model's data: the valve and what the strut gives it, held constant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Simplified {
    /// The valve.
    pub valve: BandPass,
    /// Oil mass density rho, kg/m^3.
    pub oil_density_kg_m3: f64,
    /// Hydraulic area Ap1, m^2: oil displaced per unit stroke.
    pub hydraulic_area_m2: f64,
    /// Main (metering) orifice Ao1, m^2.
    pub main_area_m2: f64,
    /// Discharge coefficient of the main orifice.
    pub main_discharge_coefficient: f64,
    /// Dynamic-chamber volume Vp1, m^3.
    pub dynamic_volume_m3: f64,
}

impl Simplified {
    /// The model of a gear with a band-pass valve, its main orifice and dynamic volume taken at
    /// stroke `stroke_m` (in compression); `None` without a valve.
    pub fn from_gear(g: &GearParams, stroke_m: f64) -> Option<Self> {
        let valve = g.strut.band_pass?;
        Some(Simplified {
            valve,
            oil_density_kg_m3: g.strut.oil_density_kg_m3,
            hydraulic_area_m2: g.strut.hydraulic_area_m2,
            main_area_m2: net_orifice_area_m2(&g.strut, stroke_m, 1.0),
            main_discharge_coefficient: g.strut.discharge_coefficient,
            dynamic_volume_m3: dynamic_volume_m3(&valve.dynamic_volume, stroke_m),
        })
    }

    /// Flow coefficient `C_d A sqrt(2/rho)` of the main orifice.
    fn main_coefficient(&self) -> f64 {
        flow_coefficient(self.main_discharge_coefficient, self.main_area_m2, self.oil_density_kg_m3)
    }

    /// The drive at stroke rate `sdot_mps`: constant orifice and volume, constant P2, no frame
    /// acceleration (eqs. 4-6). The relief term is zero (P1 > P2 throughout, the report's
    /// "during bump-plus-landing impact"), so the main orifice serves both directions.
    pub fn drive(&self, sdot_mps: f64) -> ValveDrive {
        let c = self.main_coefficient();
        ValveDrive {
            displaced_flow_m3_s: self.hydraulic_area_m2 * sdot_mps,
            main_coefficient: [c, c],
            dynamic_volume_m3: self.dynamic_volume_m3,
            added_compliance_m3_per_pa: 0.0,
            air_pressure_rate_pa_s: 0.0,
            frame_accel_mps2: 0.0,
        }
    }

    /// The valve-opening pressure difference R/Ap3, Pa: (P1 - P3) at which the preload is
    /// overcome on the seat.
    pub fn opening_pressure_pa(&self) -> f64 {
        self.valve.preload_n / self.valve.plunger_area_m2
    }
}

/// The null pressures (eqs. 7-8): the steady state at a constant stroke rate, plunger on its
/// seat, over the air pressure P2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NullPressures {
    /// (P1 - P2)0, Pa: across the main orifice.
    pub dynamic_pa: f64,
    /// (P3 - P2)0, Pa: across the outlet bleed.
    pub control_pa: f64,
    /// (P1 - P3)0, Pa: across the inlet bleed and the plunger, what the preload must hold.
    pub across_plunger_pa: f64,
}

impl NullPressures {
    /// The valve's state at the null: `[P1 - P2, P3 - P2, 0, 0]`.
    pub fn state(&self) -> ValveState {
        [self.dynamic_pa, self.control_pa, 0.0, 0.0]
    }
}

/// Eqs. (7)-(8), the exact square-root law (no laminar region), at stroke rate `sdot_mps`.
///
/// With the flow coefficients `c_i = C_d Ao_i sqrt(2/rho)`, continuity of the control chamber
/// `c3 sqrt(P1 - P3) = c2 sqrt(P3 - P2)` and of the dynamic chamber
/// `Ap1 sdot = c1 sqrt(P1 - P2) + c3 sqrt(P1 - P3)` give
/// `(P1 - P3)0 = (Ap1 sdot / (c1 sqrt(1 + (c3/c2)^2) + c3))^2` and
/// `(P1 - P2)0 = (1 + (c3/c2)^2) (P1 - P3)0`; with one C_d for every orifice this is the
/// report's `(rho/2) [Ap1 sdot Ao2 / (C_d (Ao1 sqrt(Ao2^2 + Ao3^2) + Ao2 Ao3))]^2`. A negative
/// rate gives the same pressures negative.
pub fn null_pressures(m: &Simplified, sdot_mps: f64) -> NullPressures {
    let bp = &m.valve;
    let rho = m.oil_density_kg_m3;
    let c1 = m.main_coefficient();
    let c2 = flow_coefficient(bp.discharge_coefficient, bp.outlet_area_m2, rho);
    let c3 = flow_coefficient(bp.discharge_coefficient, bp.inlet_area_m2, rho);
    let r2 = (c3 / c2).powi(2);
    let root = m.hydraulic_area_m2 * sdot_mps / (c1 * (1.0 + r2).sqrt() + c3);
    let across = root * root.abs();
    NullPressures { dynamic_pa: (1.0 + r2) * across, control_pa: r2 * across, across_plunger_pa: across }
}

/// The plunger's natural frequency, eq. (12), rad/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlungerFrequency {
    /// `sqrt((ks Vp3 + B Ap3^2) / (Vp3 M3))`: the spring and the control chamber's oil spring.
    pub full_rad_s: f64,
    /// `sqrt(B Ap3^2 / (Vp3 M3))`: the oil spring alone (ks Vp3 << B Ap3^2).
    pub approximate_rad_s: f64,
}

/// Eq. (12) for valve `bp`.
pub fn plunger_natural_frequency(bp: &BandPass) -> PlungerFrequency {
    let fluid = bp.bulk_modulus_pa * bp.plunger_area_m2 * bp.plunger_area_m2 / bp.control_volume_m3;
    PlungerFrequency {
        full_rad_s: ((fluid + bp.spring_rate_n_per_m) / bp.plunger_mass_kg).sqrt(),
        approximate_rad_s: (fluid / bp.plunger_mass_kg).sqrt(),
    }
}

/// The linearised system about the null at stroke rate `sdot_mps`: `d(dx)/dt = A dx` with
/// `dx` the deviation of `[P1 - P2, P3 - P2, y, y']`. It is `valve_rates`'s Jacobian at the null
/// with the plunger free (not seated): the preload is balanced, as in the report's linear
/// analysis (§1.3.6 of the digest: conductances `g_i`, the valve's flow per unit lift `kv`).
pub fn linearised(m: &Simplified, sdot_mps: f64) -> Block {
    let x = null_pressures(m, sdot_mps).state();
    valve_rates(&m.valve, m.oil_density_kg_m3, &m.drive(sdot_mps), &x, false).1
}

/// The eigenvalues of a 4 x 4 system and their structure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spectrum {
    /// The eigenvalues, 1/s: the real ones first (most negative first), then the complex ones
    /// in conjugate pairs (positive imaginary part first).
    pub values: [Complex64; N_VALVE],
    /// How many are real (imaginary part below 1e-9 of the modulus).
    pub real: usize,
}

impl Spectrum {
    /// The report's structure: two real roots and one pair of complex conjugates.
    pub fn is_two_real_one_pair(&self) -> bool {
        self.real == 2 && self.values[2].im > 0.0 && (self.values[3] - self.values[2].conj()).norm() == 0.0
    }

    /// The first complex eigenvalue with a positive imaginary part, if any.
    pub fn complex_pair(&self) -> Option<Complex64> {
        self.values[self.real..].first().copied()
    }

    /// "two real, one complex pair" and the like.
    pub fn describe(&self) -> String {
        let pairs = (N_VALVE - self.real) / 2;
        let pl = |n: usize, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
        format!("{}, {}", pl(self.real, "real", "real"), pl(pairs, "complex pair", "complex pairs"))
    }
}

/// The eigenvalues of `a`: the roots of its characteristic polynomial.
///
/// The valve's matrix mixes pascals, metres and seconds (entries from 1e-3 to 1e13), so it is
/// first balanced (a diagonal similarity that equalizes each row's and column's norm, which
/// keeps the eigenvalues) and its time scaled by its norm; the polynomial of the balanced
/// matrix (Faddeev-LeVerrier, exact for 4 x 4) is then solved by Aberth's simultaneous
/// iteration and each root polished by Newton's method.
pub fn eigenvalues(a: &Block) -> Spectrum {
    let mut b = *a;
    balance(&mut b);
    let scale = b.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs())).max(f64::MIN_POSITIVE);
    for v in b.iter_mut().flatten() {
        *v /= scale;
    }
    let poly = characteristic_polynomial(&b);
    let mut roots = aberth(&poly);
    for r in roots.iter_mut() {
        *r = newton_polish(&poly, *r) * scale;
    }
    // A real matrix has real roots or conjugate pairs: make them exactly so.
    let tiny = |z: &Complex64| z.im.abs() <= 1e-9 * z.norm();
    let mut real: Vec<Complex64> = roots.iter().filter(|z| tiny(z)).map(|z| Complex64::new(z.re, 0.0)).collect();
    real.sort_by(|x, y| x.re.total_cmp(&y.re));
    let mut upper: Vec<Complex64> = roots.iter().filter(|z| !tiny(z) && z.im > 0.0).copied().collect();
    upper.sort_by(|x, y| x.re.total_cmp(&y.re));
    let mut values = [Complex64::new(f64::NAN, f64::NAN); N_VALVE];
    let n_real = real.len();
    for (slot, z) in values.iter_mut().zip(real.iter().copied().chain(upper.iter().flat_map(|z| [*z, z.conj()]))) {
        *slot = z;
    }
    Spectrum { values, real: n_real }
}

/// Osborne's balancing: `D^-1 A D` with `D` diagonal, by powers of 2 (exact), until every row
/// and column of the off-diagonal part have comparable norms.
#[allow(clippy::needless_range_loop)] // each step scales row i and column i together
fn balance(a: &mut Block) {
    for _ in 0..100 {
        let mut changed = false;
        for i in 0..N_VALVE {
            let (mut r, mut c) = (0.0, 0.0);
            for j in (0..N_VALVE).filter(|&j| j != i) {
                r += a[i][j].abs();
                c += a[j][i].abs();
            }
            if r == 0.0 || c == 0.0 {
                continue;
            }
            let mut f = 1.0;
            let s = r + c;
            let (mut r2, mut c2) = (r, c);
            while c2 < r2 / 2.0 {
                f *= 2.0;
                c2 *= 2.0;
                r2 /= 2.0;
            }
            while c2 > r2 * 2.0 {
                f /= 2.0;
                c2 /= 2.0;
                r2 *= 2.0;
            }
            if (c2 + r2) < 0.95 * s {
                changed = true;
                for j in 0..N_VALVE {
                    a[i][j] /= f;
                    a[j][i] *= f;
                }
            }
        }
        if !changed {
            break;
        }
    }
}

/// Coefficients `p[k]` of `det(lambda I - A) = sum p[k] lambda^k` (`p[4] = 1`), by
/// Faddeev-LeVerrier.
fn characteristic_polynomial(a: &Block) -> [f64; N_VALVE + 1] {
    let n = N_VALVE;
    let mut p = [0.0; N_VALVE + 1];
    p[n] = 1.0;
    let mut m = [[0.0; N_VALVE]; N_VALVE];
    for k in 1..=n {
        // M_k = A M_{k-1} + p[n-k+1] I, p[n-k] = -tr(A M_k) / k.
        let mut next = [[0.0; N_VALVE]; N_VALVE];
        for i in 0..n {
            for j in 0..n {
                next[i][j] = (0..n).map(|l| a[i][l] * m[l][j]).sum::<f64>() + if i == j { p[n - k + 1] } else { 0.0 };
            }
        }
        m = next;
        let trace: f64 = (0..n).map(|i| (0..n).map(|l| a[i][l] * m[l][i]).sum::<f64>()).sum();
        p[n - k] = -trace / k as f64;
    }
    p
}

/// The polynomial and its derivative at `z`.
fn eval_poly(p: &[f64; N_VALVE + 1], z: Complex64) -> (Complex64, Complex64) {
    let (mut v, mut d) = (Complex64::new(p[N_VALVE], 0.0), Complex64::new(0.0, 0.0));
    for k in (0..N_VALVE).rev() {
        d = d * z + v;
        v = v * z + p[k];
    }
    (v, d)
}

/// The four roots of the monic quartic `p`, by Aberth-Ehrlich from points on a circle of the
/// roots' bound.
fn aberth(p: &[f64; N_VALVE + 1]) -> [Complex64; N_VALVE] {
    let bound = 1.0 + p[..N_VALVE].iter().fold(0.0_f64, |m, c| m.max(c.abs()));
    let mut z: [Complex64; N_VALVE] =
        std::array::from_fn(|k| Complex64::from_polar(0.5 * bound, 0.4 + 2.0 * PI * k as f64 / N_VALVE as f64));
    for _ in 0..500 {
        let mut moved = 0.0_f64;
        for k in 0..N_VALVE {
            let (v, d) = eval_poly(p, z[k]);
            if v.norm() == 0.0 {
                continue;
            }
            let ratio = v / d;
            let repulsion: Complex64 = (0..N_VALVE).filter(|&j| j != k).map(|j| (z[k] - z[j]).inv()).sum();
            let w = ratio / (Complex64::new(1.0, 0.0) - ratio * repulsion);
            z[k] -= w;
            moved = moved.max(w.norm() / z[k].norm().max(f64::MIN_POSITIVE));
        }
        if moved < 1e-15 {
            break;
        }
    }
    z
}

/// A few Newton steps on `p` from `z`, kept only while they reduce |p|.
fn newton_polish(p: &[f64; N_VALVE + 1], mut z: Complex64) -> Complex64 {
    for _ in 0..5 {
        let (v, d) = eval_poly(p, z);
        if d.norm() == 0.0 {
            break;
        }
        let next = z - v / d;
        if eval_poly(p, next).0.norm() >= v.norm() {
            break;
        }
        z = next;
    }
    z
}

/// The report's input: the steady stroke rate V0 and a half sine of stroke amplitude dZ2 and
/// duration T = pi/w, `Z2(t) = V0 t + dZ2 sin(w t)` for `0 <= t <= T`, `V0 t` after.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfSine {
    /// Steady stroke rate V0, m/s (the report's 125 in/s).
    pub stroke_rate_mps: f64,
    /// Amplitude dZ2 of the bump's extra stroke, m (the report's 0.141 in).
    pub amplitude_m: f64,
    /// Duration T = pi/w of the half sine, s (not legible in the report; about 3-4 ms).
    pub duration_s: f64,
}

impl HalfSine {
    /// The stroke rate at `t`, during the half sine (`pulse`) or after it: the rate jumps at T
    /// from `V0 - dZ2 w` back to `V0` (the stroke itself is continuous), so the transient is
    /// integrated in two pieces.
    pub fn rate_mps(&self, t: f64, pulse: bool) -> f64 {
        let w = PI / self.duration_s;
        if pulse { self.stroke_rate_mps + self.amplitude_m * w * (w * t).cos() } else { self.stroke_rate_mps }
    }

    /// The largest stroke rate, V0 + dZ2 w (at t = 0), m/s.
    pub fn peak_rate_mps(&self) -> f64 {
        self.stroke_rate_mps + self.amplitude_m * PI / self.duration_s
    }
}

/// Settings of a transient.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransientOptions {
    /// The input.
    pub input: HalfSine,
    /// The valve locked shut: the strut without band-pass (its bleeds still flow).
    pub locked: bool,
    /// End of the run, s.
    pub end_time_s: f64,
    /// Relative tolerance of the step control.
    pub rtol: f64,
    /// Keep every accepted step (and event) in `Transient::history`.
    pub record_history: bool,
}

/// The default end of a transient, in half-sine durations: the pressure has settled back to
/// the null by then, and a valve that keeps oscillating shows it.
pub const END_IN_DURATIONS: f64 = 3.0;

impl TransientOptions {
    /// The report's input with the valve active or `locked`, to `END_IN_DURATIONS` T, rtol
    /// 1e-6, no history.
    pub fn new(input: HalfSine, locked: bool) -> Self {
        TransientOptions {
            input,
            locked,
            end_time_s: END_IN_DURATIONS * input.duration_s,
            rtol: 1e-6,
            record_history: false,
        }
    }
}

/// One point of a transient's time history.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransientRow {
    /// Time, s.
    pub t_s: f64,
    /// Prescribed stroke rate, m/s.
    pub stroke_rate_mps: f64,
    /// The valve's state `[P1 - P2, P3 - P2, y, y']`.
    pub state: ValveState,
    /// The plunger is on its seat.
    pub seated: bool,
}

/// What a transient gives.
#[derive(Clone, Debug, PartialEq)]
pub struct Transient {
    /// The null it starts from.
    pub null: NullPressures,
    /// Largest rise of P1 over its null value, dP1, Pa.
    pub max_rise_pa: f64,
    /// When it is reached, s.
    pub time_max_rise_s: f64,
    /// Largest plunger lift, m.
    pub max_lift_m: f64,
    /// Times the plunger left its seat.
    pub openings: usize,
    /// Times it came back onto it.
    pub closures: usize,
    /// Reversals of the lifted plunger's motion (y' changing sign): one per turning point, a
    /// count of its oscillations (the report's instability shows as many).
    pub reversals: usize,
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejected_steps: usize,
    /// Whether the run reached its end time (else the step limit or a step size underflow
    /// stopped it).
    pub reached_end: bool,
    /// The history, if asked for: every accepted step and both sides of every event.
    pub history: Vec<TransientRow>,
}

/// The most steps a transient takes.
const MAX_STEPS: usize = 2_000_000;

/// The transient of eqs. (4)-(6) under `o.input`, from the null at the steady rate, the seat
/// an event: a lifted plunger reaching y = 0 lands (y = y' = 0, the impact inelastic), a seated
/// one whose opening force `(P1 - P3) Ap3 - R` rises through 0 lifts off. Steps are ROS34PW2
/// (L-stable: the valve's mode and the control chamber are stiff) with error control at
/// `o.rtol`; events are located on each step's Hermite interpolant.
pub fn transient(m: &Simplified, o: &TransientOptions) -> Transient {
    let bp = m.valve;
    let rho = m.oil_density_kg_m3;
    let input = o.input;
    let null = null_pressures(m, input.stroke_rate_mps);
    let rates = |t: f64, x: &ValveState, seated: bool, pulse: bool| {
        valve_rates(&bp, rho, &m.drive(input.rate_mps(t, pulse)), x, seated)
    };
    // The opening force on the seat: no spring force at y = 0, no damping at rest.
    let seat_force = |x: &ValveState| bp.plunger_area_m2 * (x[0] - x[1]) - bp.preload_n;
    let scale_p = null.dynamic_pa.abs().max(1.0);
    let scale_y = scale_p * bp.control_volume_m3 / (bp.bulk_modulus_pa * bp.plunger_area_m2);
    let omega = plunger_natural_frequency(&bp).full_rad_s;
    let atol = [o.rtol * scale_p, o.rtol * scale_p, o.rtol * scale_y, o.rtol * scale_y * omega];
    let h_max = input.duration_s / 50.0;

    let mut r = Transient {
        null,
        max_rise_pa: 0.0,
        time_max_rise_s: 0.0,
        max_lift_m: 0.0,
        openings: 0,
        closures: 0,
        reversals: 0,
        steps: 0,
        rejected_steps: 0,
        reached_end: false,
        history: Vec::new(),
    };
    let mut x = null.state();
    let mut seated = true;
    // A preload below the null's (P1 - P3) Ap3 floats the plunger open from the start.
    if !o.locked && seat_force(&x) >= 0.0 {
        seated = false;
        r.openings += 1;
    }
    let mut t = 0.0;
    let mut h = 1e-3 * h_max;
    let record = |r: &mut Transient, t: f64, x: &ValveState, seated: bool, pulse: bool| {
        if o.record_history {
            r.history.push(TransientRow { t_s: t, stroke_rate_mps: input.rate_mps(t, pulse), state: *x, seated });
        }
    };
    record(&mut r, t, &x, seated, true);
    let pieces = [(input.duration_s.min(o.end_time_s), true), (o.end_time_s, false)];
    'pieces: for (t_end, pulse) in pieces {
        while t < t_end {
            if r.steps + r.rejected_steps >= MAX_STEPS || h < 1e-14 * t_end {
                break 'pieces;
            }
            let last = t + h >= t_end;
            let h_step = if last { t_end - t } else { h };
            let (k1, jac) = rates(t, &x, seated, pulse);
            let mut sys = |ts: f64, xs: &ValveState| rates(ts, xs, seated, pulse).0;
            let step = ros34pw2_step(&mut sys, 0, t, &x, &k1, &jac, h_step);
            let err = error_norm(&step.err, &x, &step.y, o.rtol, &atol);
            if err.is_nan() || err > 1.0 {
                r.rejected_steps += 1;
                h = h_step * if err.is_finite() { rosenbrock_step_factor(err) } else { 0.2 };
                continue;
            }
            // The seat's event on this step, if any: its fraction of the step.
            let event = if o.locked {
                None
            } else if seated {
                let (g0, g1) = (seat_force(&x), seat_force(&step.y));
                (g0 < 0.0 && g1 >= 0.0).then(|| find_root(|s| seat_force(&step.dense.eval(s)), g0, g1))
            } else {
                let (g0, g1) = (x[2], step.y[2]);
                if g1 < 0.0 && g0 <= 0.0 {
                    // Back below the seat within the first step after lift-off: the opening
                    // force was marginal; a shorter step resolves it.
                    r.rejected_steps += 1;
                    h = 0.25 * h_step;
                    continue;
                }
                (g1 < 0.0).then(|| find_root(|s| step.dense.eval(s)[2], g0, g1))
            };
            r.steps += 1;
            let theta = event.unwrap_or(1.0);
            let t1 = t + theta * h_step;
            let x1 = if event.is_some() { step.dense.eval(theta) } else { step.y };
            let f1 = if event.is_some() { rates(t1, &x1, seated, pulse).0 } else { step.f_end };
            // The maxima of P1 and y inside the step, where their rates turn from + to -.
            let peak = |value: usize, rate: &dyn Fn(f64) -> f64, r0: f64, r1: f64| -> (f64, f64) {
                if r0 > 0.0 && r1 <= 0.0 && theta > 0.0 {
                    let s = find_root(|s| rate(s * theta), r0, r1) * theta;
                    (t + s * h_step, step.dense.eval(s)[value])
                } else {
                    (t1, x1[value])
                }
            };
            let p1_rate = |s: f64| rates(t + s * h_step, &step.dense.eval(s), seated, pulse).0[0];
            let (tp, p1) = peak(0, &p1_rate, k1[0], f1[0]);
            if p1 - null.dynamic_pa > r.max_rise_pa {
                r.max_rise_pa = p1 - null.dynamic_pa;
                r.time_max_rise_s = tp;
            }
            if !seated {
                let (_, lift) = peak(2, &|s: f64| step.dense.eval(s)[3], x[3], x1[3]);
                r.max_lift_m = r.max_lift_m.max(lift);
                // A turning point of the lifted plunger; a landing ends its motion instead.
                if event.is_none() && x[3] != 0.0 && x[3].signum() != x1[3].signum() {
                    r.reversals += 1;
                }
            }
            x = x1;
            t = if event.is_none() && last { t_end } else { t1 };
            record(&mut r, t, &x, seated, pulse);
            if event.is_some() {
                if seated {
                    seated = false;
                    r.openings += 1;
                } else {
                    (x[2], x[3]) = (0.0, 0.0);
                    seated = true;
                    r.closures += 1;
                    // Pushed open at once: landed on the seat with the force already opening.
                    if seat_force(&x) >= 0.0 {
                        seated = false;
                        r.openings += 1;
                    }
                }
                record(&mut r, t, &x, seated, pulse);
            }
            h = (h_step * rosenbrock_step_factor(err)).min(h_max);
        }
    }
    r.reached_end = t >= o.end_time_s;
    r
}

/// Bendix SN-64-1 §II's F4H-1 lag, compressibility dominant: half a wavelength, `lambda/(2 v)`
/// (any consistent units: `lambda` a length, `v` a speed).
pub fn lag_compressible_s(lambda: f64, v: f64) -> f64 {
    lambda / (2.0 * v)
}

/// The argument of the conventional gear's arctan, `c lambda / (2 pi m v)` (dimensionless:
/// `c/(m w)` with `w = 2 pi v / lambda`).
pub fn lag_arctan_argument(lambda: f64, v: f64, m: f64, c: f64) -> f64 {
    c * lambda / (2.0 * PI * m * v)
}

/// The conventional gear's lag as printed (p. 2-8): `(lambda/4v) [1 - 2 arctan(c lambda/(2 pi
/// m v))]`, arctan in radians. It gives the printed 0.000212 s but is dimensionally a slip: see
/// `lag_conventional_s`.
pub fn lag_conventional_printed_s(lambda: f64, v: f64, m: f64, c: f64) -> f64 {
    lambda / (4.0 * v) * (1.0 - 2.0 * lag_arctan_argument(lambda, v, m, c).atan())
}

/// The conventional gear's lag in its consistent form, `(lambda/4v) [1 - (2/pi) arctan(c
/// lambda/(2 pi m v))]`: a mass driven through a damper, whose velocity lags the force by
/// `pi/2 - arctan(c/(m w))`, that phase over `w = 2 pi v / lambda`.
pub fn lag_conventional_s(lambda: f64, v: f64, m: f64, c: f64) -> f64 {
    lambda / (4.0 * v) * (1.0 - 2.0 / PI * lag_arctan_argument(lambda, v, m, c).atan())
}

/// The inertia term of the compressibility test, `(2 pi v / lambda)^2 m`: compressibility
/// dominates (the `lag_compressible_s` regime) where it is much larger than the strut's
/// stiffness k, and is insignificant where it is much smaller.
pub fn inertia_rate(lambda: f64, v: f64, m: f64) -> f64 {
    (2.0 * PI * v / lambda).powi(2) * m
}

/// The fluid spring of a conventional strut, `Ap^2 B / V0`.
pub fn fluid_spring_rate(area: f64, bulk_modulus: f64, volume: f64) -> f64 {
    area * area * bulk_modulus / volume
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::params::VolumeTable;
    use crate::units::{INCH, LBF};

    const PSI: f64 = LBF / (INCH * INCH);
    const IN2: f64 = INCH * INCH;

    /// The report's nominal data (§3.2), built here so that the test does not depend on a file.
    fn nominal() -> Simplified {
        let mut dynamic_volume = VolumeTable { len: 1, ..VolumeTable::default() };
        dynamic_volume.volume_m3[0] = 200.0 * IN2 * INCH;
        let mass = 0.00035 * LBF / INCH;
        let (b, a3, v3) = (250_000.0 * PSI, 0.785 * IN2, 3.0 * IN2 * INCH);
        let stiffness = b * a3 * a3 / v3 + 100.0 * LBF / INCH;
        let valve = BandPass {
            bulk_modulus_pa: b,
            dynamic_volume,
            control_volume_m3: v3,
            inlet_area_m2: 0.010 * IN2,
            outlet_area_m2: 0.001 * IN2,
            valve_gain_m: 10.0 * INCH,
            relief_area_m2: 0.0,
            plunger_area_m2: a3,
            plunger_mass_kg: mass,
            spring_rate_n_per_m: 100.0 * LBF / INCH,
            preload_n: 100.0 * LBF,
            plunger_damping_n_s_per_m: 0.2 * (stiffness * mass).sqrt(),
            discharge_coefficient: 0.6,
            laminar_pressure_pa: 1e3,
            locked: false,
        };
        Simplified {
            valve,
            oil_density_kg_m3: 8e-5 * LBF / (IN2 * IN2),
            hydraulic_area_m2: 20.428 * IN2,
            main_area_m2: 0.45 * IN2,
            main_discharge_coefficient: 0.6,
            dynamic_volume_m3: 200.0 * IN2 * INCH,
        }
    }

    /// The steady state of `valve_rates` (plunger seated), by Newton's method on its own
    /// Jacobian from a rough start.
    fn steady_state(m: &Simplified, sdot: f64) -> ValveState {
        let drive = m.drive(sdot);
        let mut x = [1e6, 0.5e6, 0.0, 0.0];
        for _ in 0..200 {
            let (f, j) = valve_rates(&m.valve, m.oil_density_kg_m3, &drive, &x, true);
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            let dx0 = (f[0] * j[1][1] - f[1] * j[0][1]) / det;
            let dx1 = (j[0][0] * f[1] - j[1][0] * f[0]) / det;
            // Damped: the square-root law's Newton steps overshoot far from the root.
            let lam = if dx0.abs() > 0.5 * x[0].abs() || dx1.abs() > 0.5 * x[1].abs() { 0.5 } else { 1.0 };
            x[0] -= lam * dx0;
            x[1] -= lam * dx1;
        }
        x
    }

    /// Eqs. (7)-(8) in closed form are the steady state of the valve's rates: the regularized
    /// law is within (p_l/dp)^2/4 = 4e-6 of the exact one at the 35 psi across the inlet.
    #[test]
    fn null_pressures_are_the_steady_state_of_valve_rates() {
        let m = nominal();
        let sdot = 125.0 * INCH;
        let n = null_pressures(&m, sdot);
        let x = steady_state(&m, sdot);
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        assert!(rel(x[0], n.dynamic_pa) < 1e-6, "{} vs {}", x[0], n.dynamic_pa);
        assert!(rel(x[1], n.control_pa) < 1e-6, "{} vs {}", x[1], n.control_pa);
        assert!(rel(x[0] - x[1], n.across_plunger_pa) < 1e-5);
        let (f, _) = valve_rates(&m.valve, m.oil_density_kg_m3, &m.drive(sdot), &n.state(), true);
        // Rates of the null against the chambers' scale, B/V times the displaced flow.
        let scale = m.valve.bulk_modulus_pa / m.dynamic_volume_m3 * m.hydraulic_area_m2 * sdot;
        assert!(f[0].abs() < 1e-5 * scale && f[1].abs() < 1e-5 * scale, "{f:?} vs {scale}");
        assert_eq!((f[2], f[3]), (0.0, 0.0));
    }

    /// The report's form of eq. (7), with one C_d, and eq. (8)'s ratio 1/(1 + (Ao3/Ao2)^2).
    #[test]
    fn null_pressures_in_the_reports_form() {
        let m = nominal();
        let (a1, a2, a3) = (m.main_area_m2, m.valve.outlet_area_m2, m.valve.inlet_area_m2);
        let v = 125.0 * INCH;
        let k = m.hydraulic_area_m2 * v / (0.6 * (a1 * (a2 * a2 + a3 * a3).sqrt() + a2 * a3));
        let report = m.oil_density_kg_m3 / 2.0 * (k * a2).powi(2);
        let n = null_pressures(&m, v);
        assert!((n.across_plunger_pa - report).abs() < 1e-12 * report);
        let ratio = n.across_plunger_pa / n.dynamic_pa;
        assert!((ratio - 1.0 / 101.0).abs() < 1e-14);
        // The report's 35 psi (p. 3-19).
        assert!((n.across_plunger_pa / PSI - 35.0).abs() < 0.03 * 35.0, "{}", n.across_plunger_pa / PSI);
        // Reversed flow: the same pressures, negative.
        assert_eq!(null_pressures(&m, -v).dynamic_pa, -n.dynamic_pa);
    }

    /// Eq. (12), and the linearised system: two real roots and one complex pair whose modulus is
    /// eq. (12)'s frequency; the eigenvalues are those of the Jacobian (det(A - lambda I) = 0).
    #[test]
    fn linearised_spectrum() {
        let m = nominal();
        let f = plunger_natural_frequency(&m.valve);
        assert!(f.full_rad_s > f.approximate_rad_s && f.full_rad_s < 1.002 * f.approximate_rad_s);
        let a = linearised(&m, 125.0 * INCH);
        let s = eigenvalues(&a);
        assert!(s.is_two_real_one_pair(), "{:?}", s.values);
        assert!(s.values.iter().all(|z| z.re < 0.0), "stable about the null: {:?}", s.values);
        let pair = s.complex_pair().unwrap();
        assert!((pair.norm() / f.full_rad_s - 1.0).abs() < 0.1, "{pair} vs {}", f.full_rad_s);
        for z in s.values {
            assert!(det_shifted(&a, z).norm() < 1e-8 * det_scale(&a, z), "{z}");
        }
    }

    /// det(A - z I) by cofactor expansion, complex.
    fn det_shifted(a: &Block, z: Complex64) -> Complex64 {
        let m: Vec<Vec<Complex64>> = (0..4)
            .map(|i| {
                (0..4)
                    .map(|j| Complex64::new(a[i][j], 0.0) - if i == j { z } else { Complex64::new(0.0, 0.0) })
                    .collect()
            })
            .collect();
        fn det(m: &[Vec<Complex64>]) -> Complex64 {
            if m.len() == 1 {
                return m[0][0];
            }
            (0..m.len())
                .map(|c| {
                    let minor: Vec<Vec<Complex64>> = m[1..]
                        .iter()
                        .map(|row| row.iter().enumerate().filter(|(j, _)| *j != c).map(|(_, v)| *v).collect())
                        .collect();
                    let sign = if c % 2 == 0 { 1.0 } else { -1.0 };
                    m[0][c] * det(&minor) * sign
                })
                .sum()
        }
        det(&m)
    }

    /// The size of the terms of det(A - z I): the product of the rows' norms.
    fn det_scale(a: &Block, z: Complex64) -> f64 {
        (0..4).map(|i| (0..4).map(|j| if i == j { (a[i][j] - z).norm() } else { a[i][j].abs() }).sum::<f64>()).product()
    }

    /// Eigenvalues of a matrix of known spectrum, badly scaled as the valve's is.
    #[test]
    #[allow(clippy::needless_range_loop)] // matrix products and a substitution, by index
    fn eigenvalues_of_a_known_matrix() {
        // Blocks [-3], [-500] and the pair -100 +- 12000 i, under diag(1e7, 1e7, 1e-4, 1).
        let base =
            [[-3.0, 0.0, 0.0, 0.0], [0.0, -500.0, 0.0, 0.0], [0.0, 0.0, -100.0, 12000.0], [0.0, 0.0, -12000.0, -100.0]];
        let d = [1e7, 1e7, 1e-4, 1.0];
        let mut a = [[0.0; 4]; 4];
        // Mix the blocks by a unit lower-triangular similarity, then scale.
        let l = [[1.0, 0.0, 0.0, 0.0], [0.5, 1.0, 0.0, 0.0], [0.2, -0.3, 1.0, 0.0], [0.1, 0.4, 0.7, 1.0]];
        let mut la = [[0.0; 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                la[i][j] = (0..4).map(|k| l[i][k] * base[k][j]).sum();
            }
        }
        // L^-1 by forward substitution on the identity.
        let mut li = [[0.0; 4]; 4];
        for c in 0..4 {
            for i in 0..4 {
                let mut s = if i == c { 1.0 } else { 0.0 };
                for k in 0..i {
                    s -= l[i][k] * li[k][c];
                }
                li[i][c] = s;
            }
        }
        for i in 0..4 {
            for j in 0..4 {
                a[i][j] = (0..4).map(|k| la[i][k] * li[k][j]).sum::<f64>() * d[i] / d[j];
            }
        }
        let s = eigenvalues(&a);
        let want = [
            Complex64::new(-500.0, 0.0),
            Complex64::new(-3.0, 0.0),
            Complex64::new(-100.0, 12000.0),
            Complex64::new(-100.0, -12000.0),
        ];
        for (z, w) in s.values.iter().zip(want) {
            assert!((z - w).norm() < 1e-9 * w.norm(), "{z} vs {w}");
        }
        assert_eq!(s.describe(), "2 real, 1 complex pair");
    }

    /// Locked shut, the plunger never moves; on the report's data the valve opens, lifts and
    /// cuts the rise; a run with the default end time reaches it.
    #[test]
    fn transient_locked_and_active() {
        let m = nominal();
        let input = HalfSine { stroke_rate_mps: 125.0 * INCH, amplitude_m: 0.141 * INCH, duration_s: 4e-3 };
        let locked = transient(&m, &TransientOptions { record_history: true, ..TransientOptions::new(input, true) });
        assert!(locked.reached_end);
        assert_eq!((locked.openings, locked.max_lift_m), (0, 0.0));
        assert!(locked.history.iter().all(|r| r.seated && r.state[2] == 0.0));
        assert!(locked.max_rise_pa > 0.0 && locked.time_max_rise_s < input.duration_s);
        let active = transient(&m, &TransientOptions::new(input, false));
        assert!(active.reached_end && active.openings >= 1 && active.max_lift_m > 0.0);
        assert!(active.max_rise_pa < locked.max_rise_pa);
    }

    /// Halving the tolerance changes the peaks by far less than the validation's tolerances.
    #[test]
    fn transient_converges() {
        let m = nominal();
        let input = HalfSine { stroke_rate_mps: 125.0 * INCH, amplitude_m: 0.141 * INCH, duration_s: 4e-3 };
        for locked in [true, false] {
            let a = transient(&m, &TransientOptions::new(input, locked));
            let b = transient(&m, &TransientOptions { rtol: 1e-8, ..TransientOptions::new(input, locked) });
            assert!((a.max_rise_pa / b.max_rise_pa - 1.0).abs() < 1e-4, "{} vs {}", a.max_rise_pa, b.max_rise_pa);
            assert!((a.max_lift_m - b.max_lift_m).abs() <= 1e-4 * b.max_lift_m.max(1e-12));
        }
    }

    /// The printed lags (pp. 2-8, 2-9) and the phase argument behind the consistent form.
    #[test]
    fn lags() {
        assert!((lag_compressible_s(9.0, 2460.0) / 0.00183 - 1.0).abs() < 0.01);
        assert!((lag_conventional_printed_s(9.0, 2460.0, 0.720, 500.0) / 0.000212 - 1.0).abs() < 0.01);
        let w = 2.0 * PI * 2460.0 / 9.0;
        let phase = PI / 2.0 - (500.0 / (0.720 * w)).atan();
        assert!((lag_conventional_s(9.0, 2460.0, 0.720, 500.0) - phase / w).abs() < 1e-15);
        assert!((fluid_spring_rate(15.0, 300_000.0, 50.0) - 1.35e6).abs() < 1e-6);
    }
}
