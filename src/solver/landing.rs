//! The landing driver: integrates one case from tire contact to its physical end with the
//! Dormand-Prince 5(4) method (or fixed-step RK4), locating events and peaks inside steps. A gear
//! with a band-pass valve takes the Rosenbrock-W method ROS34PW2 instead, implicit in the valve's
//! stiff block.
//!
//! Every case has a physical end (`EndReason`), so no integrator chatters on after the loads
//! are over: the upper mass at the top of its rebound with the tire on the ground, or a lift-off
//! from which it cannot come back, or the time and bounce limits. A bounce's flight, where the
//! gear is one rigid body under gravity and lift, is taken as one exact step.

use super::Real;
use super::model::reference::{FromReference, from_reference};

use super::G;
use super::events::{self, N_EVENTS, crossed, ev, event_values};
use super::model::active_control::{self, ControlMode};
use super::model::forces::{self, CaseConstants, Forces};
use super::model::params::{GearParams, LandingConditions};
use super::model::state::{
    Discrete, N_CONTROL_STATE, N_CORE_STATE, N_OPTIONAL_STATE, N_STATE, Phase, active_states, has_optional_states, ix,
    opt, set_opt,
};
use super::model::tire::TireMemory;
use super::model::{band_pass, ground, rollout, strut};
use super::ode::{self, Dense, OdeSystem};
use super::outcome::{
    Breakout, ControlRecord, Crossing, EndReason, HistoryRow, Outcome, Status, ValveRecord, load_factors,
};
use super::peaks::{self, N_METRICS, PeakTracker, Peaks, metric};
use super::turning::{TURNING_GATE_W, TurningRecorder};

/// Integration method.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// Adaptive Dormand-Prince 5(4) with relative tolerance `rtol` (absolute tolerances are
    /// `rtol` times each variable's natural scale).
    Dopri5 {
        /// Relative tolerance.
        rtol: Real,
    },
    /// Classical RK4 at a fixed step, as in the report's own Runge-Kutta runs.
    Rk4 {
        /// Step, s.
        dt_s: Real,
    },
}

/// Default relative tolerance: every validation peak within 0.1 % of a 1e-10 run (tested).
pub const DEFAULT_RTOL: Real = 1e-6;

/// Solver settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverOptions {
    /// Integration method.
    pub method: Method,
    /// Budget of attempted steps; exhausting it gives status `max_steps`.
    pub max_steps: u32,
    /// Longest simulated time, s.
    pub max_time_s: Real,
    /// Longest step, s (keeps a step from spanning a whole bounce).
    pub max_step_s: Real,
    /// Most tire contacts (the first impact and its bounces).
    pub max_impacts: u32,
    /// Record a time history.
    pub record_history: bool,
    /// Take a rigid gear's flight between bounces as one exact step (`flight_time_s`), rather
    /// than integrating it; the results agree to the tolerance (tested).
    pub exact_flights: bool,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            method: Method::Dopri5 { rtol: DEFAULT_RTOL },
            max_steps: 100_000,
            max_time_s: 2.0,
            max_step_s: 1e-2,
            max_impacts: 5,
            record_history: false,
            exact_flights: true,
        }
    }
}

// The reference's options in this solver's float type (`model::reference`).
from_reference!(crate::solver::SolverOptions => SolverOptions {
    method, max_steps, max_time_s, max_step_s, max_impacts, record_history, exact_flights,
});

impl FromReference<crate::solver::Method> for Method {
    fn from_reference(r: &crate::solver::Method) -> Self {
        match *r {
            crate::solver::Method::Dopri5 { rtol } => Method::Dopri5 { rtol: rtol as Real },
            crate::solver::Method::Rk4 { dt_s } => Method::Rk4 { dt_s: dt_s as Real },
        }
    }
}

/// The equations of motion for one case as an ODE system; remembers the forces of its last
/// evaluation (the end of a step, by FSAL).
struct LandingOde<'a> {
    gear: &'a GearParams,
    c: CaseConstants,
    d: Discrete,
    last: Forces,
    evaluations: u32,
}

impl<const N: usize> OdeSystem<N> for LandingOde<'_> {
    fn rhs(&mut self, t: Real, y: &[Real; N]) -> [Real; N] {
        self.evaluations += 1;
        self.last = forces::evaluate(self.gear, &self.c, &self.d, t, y);
        forces::derivative(self.gear, &self.c, &self.d, y, &self.last)
    }
}

impl LandingOde<'_> {
    fn forces<const N: usize>(&mut self, t: Real, y: &[Real; N]) -> Forces {
        self.evaluations += 1;
        forces::evaluate(self.gear, &self.c, &self.d, t, y)
    }
}

/// What a bump crossing's increments are taken over: the ground force, the strut force and the
/// dynamic chamber's pressure at its start (N, N, Pa).
type CrossingBase = [Real; 3];

/// The crossing base of the forces `f`.
fn crossing_base(f: &Forces) -> CrossingBase {
    [f.ground_force_n, f.strut_force_n, f.dynamic_pressure_pa]
}

/// The tracked metrics at one sample; `crossing` holds the values at the start of the bump
/// crossing under way, if one is.
fn metric_values<const N: usize>(y: &[Real; N], f: &Forces, crossing: Option<CrossingBase>) -> [Real; N_METRICS] {
    let mut m = peaks::forces_sample(f);
    m[metric::UPPER_DISPLACEMENT] = y[ix::Z1];
    if let Some(base) = crossing {
        m[metric::CROSSING_INCREMENT] = f.ground_force_n - base[0];
        m[metric::CROSSING_STRUT_INCREMENT] = f.strut_force_n - base[1];
        m[metric::CROSSING_PRESSURE_RISE] = f.dynamic_pressure_pa - base[2];
    }
    m
}

/// The band-pass valve's openings, reversals and time open so far.
#[derive(Default)]
struct ValveRecorder {
    openings: u32,
    reversals: u32,
    open_time_s: Real,
    /// When the valve last opened, while it is open.
    open_since: Option<Real>,
}

/// What the active control did so far: when its phases began and its peak flows, sampled where
/// the run samples (the steps' ends and middles; not refined between them).
#[derive(Default)]
struct ControlRecorder {
    record: ControlRecord,
}

impl ControlRecorder {
    fn sample(&mut self, t: Real, flow_m3_s: Real) {
        let r = &mut self.record;
        if flow_m3_s < r.peak_bleed_flow_m3_s {
            (r.peak_bleed_flow_m3_s, r.time_peak_bleed_flow_s) = (flow_m3_s, t);
        }
        if flow_m3_s > r.peak_injection_flow_m3_s {
            (r.peak_injection_flow_m3_s, r.time_peak_injection_flow_s) = (flow_m3_s, t);
        }
    }
}

/// Bookkeeping of one run besides the integrator state (of `N` variables).
struct Run<const N: usize> {
    peaks: PeakTracker,
    /// Turning points of the ground force and of the strut force.
    ground_turning: TurningRecorder,
    strut_turning: TurningRecorder,
    history: Vec<HistoryRow>,
    record: bool,
    /// The times samples are asked at (ascending), the next one still to take, and the rows.
    sample_times: Vec<Real>,
    next_sample: usize,
    samples: Vec<HistoryRow>,
    /// Interpolants of the last two (sub)steps, for refining peaks.
    dense: DenseWindow<N>,
    broke_out: bool,
    bottomed: bool,
    in_contact: bool,
    impacts: u32,
    breakout: Option<Breakout>,
    spin_up: Option<Real>,
    energy_lost_j: Real,
    axial_work_at_max_stroke_j: Real,
    /// Largest stroke sampled so far, m, where `axial_work_at_max_stroke_j` was taken.
    max_sampled_stroke_m: Real,
    max_impacts: u32,
    end: Option<(EndReason, Option<Status>)>,
    /// Next time a footprint spring reaches a bump's edge or the roll its end, s.
    t_edge: Real,
    /// The values at the start of the bump crossing under way.
    crossing_base: Option<CrossingBase>,
    /// The band-pass valve's record.
    valve: ValveRecorder,
    /// Stroke and time when the first bump was met.
    first_crossing: Option<(Real, Real)>,
    /// The active control's record.
    control: ControlRecorder,
}

impl<const N: usize> Run<N> {
    fn sample(&mut self, ode: &mut LandingOde, t: Real, y: &[Real; N], f: &Forces) {
        self.record_row(ode, t, y, f);
        self.control.sample(t, f.control_flow_m3_s);
        self.ground_turning.sample(f.ground_force_n);
        self.strut_turning.sample(f.strut_force_n);
        // The energy absorbed up to the largest stroke (where dW/dt = F ds/dt vanishes, so the
        // work at the largest sample is that at the peak to second order). A strut without an
        // air spring may never turn back, so this is not tied to the stroke reversal.
        if f.stroke_m > self.max_sampled_stroke_m {
            self.max_sampled_stroke_m = f.stroke_m;
            self.axial_work_at_max_stroke_j = y[ix::W_AXIAL];
        }
        let want = self.peaks.push(t, &metric_values(y, f, self.crossing_base));
        for (j, tw) in want.iter().enumerate() {
            let Some(tr) = *tw else { continue };
            let Some(dense) = self.dense.at(tr) else {
                continue;
            };
            let yr = dense.eval((tr - dense.t0) / dense.h);
            let fr = ode.forces(tr, &yr);
            self.peaks.refine(j, tr, metric_values(&yr, &fr, self.crossing_base)[j]);
        }
    }

    /// A footprint spring at a bump's edge, Bendix's placement, or the start: a crossing begins
    /// (its base force is taken) or ends, the roll may have reached its end, and the next edge
    /// is found. No parabola spans an edge: the contour's curvature jumps there.
    fn at_edge(&mut self, ode: &mut LandingOde, t: Real, f: &Forces) {
        let (g, v, d) = (&ode.gear.ground, ode.c.forward_speed_mps, &ode.d);
        let next = ground::next_edge_s(g, v, d.bumps_placed, d.bump_shift_m, t);
        // Whether a spring is on a bump just after `t` (inside the interval up to the next edge).
        let probe = t + 0.5 * (next - t).min(1e-3);
        ode.d.on_bump = ground::on_bump(g, v, d.bumps_placed, d.bump_shift_m, probe);
        if ode.d.on_bump {
            if self.crossing_base.is_none() {
                self.crossing_base = Some(crossing_base(f));
                self.first_crossing.get_or_insert((f.stroke_m, t));
            }
        } else {
            self.crossing_base = None;
        }
        if g.roll_distance_m.is_some_and(|dist| v * t >= dist * (1.0 - 1e-12)) && !g.is_flat(v) {
            self.end.get_or_insert((EndReason::ProfileEnd, None));
        }
        self.peaks.break_segment();
        self.dense.clear();
        self.t_edge = next;
    }

    /// A row of the time history, if one is recorded.
    fn record_row(&mut self, ode: &LandingOde, t: Real, y: &[Real; N], f: &Forces) {
        if self.record {
            self.history.push(history_row(ode, t, y, f));
        }
    }

    /// The samples asked for up to `t_end`, the end of a step accepted with the interpolant
    /// `dense`: each from the interpolant at its time, with the forces evaluated there (not
    /// counted among the evaluations, so that sampling leaves the outcome as it is). A time
    /// before the start takes the start (the row's time is then 0).
    fn take_samples(&mut self, ode: &LandingOde, t_end: Real, dense: &Dense<N>) {
        while let Some(&ts) = self.sample_times.get(self.next_sample) {
            if ts > t_end {
                break;
            }
            let tr = ts.max(0.0);
            let yr = dense.eval(((tr - dense.t0) / dense.h).clamp(0.0, 1.0));
            let fr = forces::evaluate(ode.gear, &ode.c, &ode.d, tr, &yr);
            self.samples.push(history_row(ode, tr, &yr, &fr));
            self.next_sample += 1;
        }
    }
}

/// The history's row at `(t, y)` with the forces `f` there.
fn history_row<const N: usize>(ode: &LandingOde, t: Real, y: &[Real; N], f: &Forces) -> HistoryRow {
    HistoryRow {
        t_s: t,
        z1_m: y[ix::Z1],
        z2_m: y[ix::Z2],
        v1_mps: y[ix::V1],
        v2_mps: y[ix::V2],
        stroke_m: f.stroke_m,
        stroke_rate_mps: f.stroke_rate_mps,
        ground_force_n: f.ground_force_n,
        drag_force_n: f.drag_force_n,
        strut_force_n: f.strut_force_n,
        hydraulic_force_n: f.hydraulic_force_n,
        air_force_n: f.air_force_n,
        friction_force_n: f.friction_force_n,
        normal_force_n: f.normal_force_n,
        upper_accel_g: -f.a1_mps2 / G,
        lower_accel_g: -f.a2_mps2 / G,
        locked: if matches!(ode.d.phase, Phase::Locked { .. }) { 1.0 } else { 0.0 },
        fore_aft_deflection_m: opt(y, ix::X),
        fore_aft_force_n: f.fore_aft_force_n,
        wing_deflection_m: opt(y, ix::ZF) - y[ix::Z1],
        wing_force_n: f.wing_force_n,
        dynamic_pressure_pa: f.dynamic_pressure_pa,
        control_pressure_pa: f.dynamic_pressure_pa - opt(y, ix::VALVE_DYNAMIC) + opt(y, ix::VALVE_CONTROL),
        valve_lift_m: f.valve_lift_m,
        control_flow_lpm: f.control_flow_m3_s * LPM_PER_M3_S,
        control_volume_l: opt(y, ix::CONTROL_VOLUME) * 1e3,
        control_phase: ode.d.control.code(ode.d.spool_side),
    }
}

/// Litres per minute in one m^3/s.
pub const LPM_PER_M3_S: Real = 6e4;

/// The interpolants of the last two (sub)steps with the end of their validity: two slots
/// written in turn, so that a step's interpolant is copied once.
struct DenseWindow<const N: usize> {
    slots: [Option<(Dense<N>, Real)>; 2],
    /// The slot of the latest.
    newest: usize,
}

impl<const N: usize> DenseWindow<N> {
    fn push(&mut self, dense: &Dense<N>, t_end: Real) {
        self.newest ^= 1;
        self.slots[self.newest] = Some((*dense, t_end));
    }

    fn clear(&mut self) {
        self.slots = [None, None];
    }

    /// The interpolant valid at `t`, the earlier one where both are (at their common end).
    fn at(&self, t: Real) -> Option<&Dense<N>> {
        [&self.slots[self.newest ^ 1], &self.slots[self.newest]]
            .into_iter()
            .flatten()
            .find(|(d, t_end)| t >= d.t0 && t <= *t_end)
            .map(|(d, _)| d)
    }
}

/// One step of the chosen method: the new state with its forces and derivative, the interpolant
/// over the step, and the local error estimate (zero for RK4, which has none).
struct Step<const N: usize> {
    y: [Real; N],
    f: Forces,
    k: [Real; N],
    dense: Dense<N>,
    err: [Real; N],
}

/// The exact motion of the rigid gear in free flight over `h` (`flight_time_s`): constant
/// acceleration, no strut, tire or wheel motion, so no work is done.
fn flight_step<const N: usize>(ode: &mut LandingOde, t: Real, y: &[Real; N], k: &[Real; N], h: Real) -> Step<N> {
    let a = G - ode.c.lift_n / (ode.c.m1 + ode.c.m2);
    let dz = y[ix::V1] * h + 0.5 * a * h * h;
    let mut y1 = *y;
    y1[ix::Z1] += dz;
    y1[ix::Z2] += dz;
    y1[ix::V1] += a * h;
    y1[ix::V2] = y1[ix::V1];
    let k1 = ode.rhs(t + h, &y1);
    // The cubic Hermite interpolant is exact for this quadratic motion.
    Step { y: y1, f: ode.last, k: k1, dense: Dense::hermite(t, h, y, k, &y1, &k1), err: [0.0; N] }
}

/// One step of `method` from `(t, y)`, where `k` and `f0` are the derivative and the forces.
fn take_step<const N: usize>(
    ode: &mut LandingOde,
    method: Method,
    t: Real,
    y: &[Real; N],
    k: &[Real; N],
    f0: &Forces,
    h: Real,
) -> Step<N> {
    match method {
        // A band-pass valve's chambers and plunger are stiff (time constants of 1e-5 to 1e-4 s
        // against a landing of tenths of a second): their block is integrated implicitly.
        Method::Dopri5 { .. } if ode.gear.strut.band_pass.is_some() => {
            let bp = ode.gear.strut.band_pass.as_ref().expect("matched above");
            let jac = forces::valve_jacobian(ode.gear, bp, &ode.d, y, f0);
            let st = ode::ros34pw2_step(ode, ix::VALVE_DYNAMIC, t, y, k, &jac, h);
            Step { y: st.y, f: ode.last, k: st.f_end, dense: st.dense, err: st.err }
        }
        Method::Dopri5 { .. } => {
            let st = ode::dopri5_step(ode, t, y, k, h);
            Step { y: st.y, f: ode.last, k: st.f_end, dense: st.dense, err: st.err }
        }
        Method::Rk4 { .. } => {
            let y1 = ode::rk4_step(ode, t, y, k, h);
            let k1 = ode.rhs(t + h, &y1);
            Step { y: y1, f: ode.last, k: k1, dense: Dense::hermite(t, h, y, k, &y1, &k1), err: [0.0; N] }
        }
    }
}

/// The time to the next tire contact when the gear is in a flight that is one rigid body:
/// airborne, the strut locked at top-out (which holds it in tension) and lift below the weight,
/// so that it falls back with the constant acceleration `a = g - L / M`. The root of
/// `z2 + v t + a t^2 / 2 = 0` is taken in the form without cancellation for either sign of `v`.
fn flight_time_s<const N: usize>(
    c: &CaseConstants,
    has_fore_aft: bool,
    landing: &LandingConditions,
    d: &Discrete,
    in_contact: bool,
    y: &[Real; N],
) -> Option<Real> {
    let rigid_at_top_out = matches!(d.phase, Phase::Locked { stroke_m } if stroke_m == 0.0);
    // A wing mode or a fore-aft compliance vibrates in the flight: it is integrated.
    if c.m_f > 0.0 || has_fore_aft || in_contact || y[ix::Z2] >= 0.0 || !rigid_at_top_out || landing.lift_factor >= 1.0
    {
        return None;
    }
    let a = G - c.lift_n / (c.m1 + c.m2);
    let (z, v) = (y[ix::Z2], y[ix::V1]);
    let root = (v * v - 2.0 * a * z).sqrt();
    Some(if v >= 0.0 { -2.0 * z / (v + root) } else { (root - v) / a })
}

/// Accept a step of length `h` from `t` that ends at an event: sample its middle and its end,
/// carry out the events that `fired`, and restart the integration there. Returns the new
/// time, state, derivative and event values.
#[allow(clippy::too_many_arguments)]
fn finish_at_event<const N: usize>(
    ode: &mut LandingOde,
    run: &mut Run<N>,
    t: Real,
    h: Real,
    step: Step<N>,
    fired: &[bool; N_EVENTS],
    rising: &[bool; N_EVENTS],
) -> (Real, [Real; N], [Real; N], Forces, [Real; N_EVENTS]) {
    let te = t + h;
    run.take_samples(ode, te, &step.dense);
    run.dense.push(&step.dense, te);
    let ym = step.dense.eval(0.5);
    let fm = ode.forces(t + 0.5 * h, &ym);
    run.sample(ode, t + 0.5 * h, &ym, &fm);
    run.sample(ode, te, &step.y, &step.f);
    let mut y = step.y;
    apply_events(ode, run, fired, rising, te, &mut y, &step.f);
    // The discrete state changed: no parabola or refinement may reach back across it.
    run.peaks.break_segment();
    run.dense.clear();
    let k = ode.rhs(te, &y);
    let f = ode.last;
    run.sample(ode, te, &y, &f);
    if fired[ev::BUMP_MET] {
        // The bumps were just laid under the footprint: the crossing starts here.
        run.at_edge(ode, te, &f);
    }
    let mut g = event_values(ode.gear, &ode.c, &ode.d, &y, &f);
    // A function that fired starts from 0, which triggers no direction: the event cannot fire
    // again before its function has left zero and crossed back.
    for e in 0..N_EVENTS {
        if fired[e] {
            g[e] = 0.0;
        }
    }
    (te, y, k, f, g)
}

/// The strut's phase at the start: locked at full extension at first contact; at rest
/// (`rest`), telescoping if nothing holds it, else locked at its static stroke (topped out, or
/// held by static friction, from which it breaks out by the usual events).
fn start_phase(gear: &GearParams, c: &CaseConstants, rest: Option<&rollout::StaticState>) -> Phase {
    let Some(st) = rest else {
        return Phase::Locked { stroke_m: 0.0 };
    };
    let normal_n = (st.ground_force_n - c.m2 * G) * c.sin_phi;
    if st.stroke_m == 0.0 || forces::static_friction_n(gear, st.stroke_m, normal_n) > 0.0 {
        Phase::Locked { stroke_m: st.stroke_m }
    } else {
        Phase::Free { slip_dir: 1.0 }
    }
}

/// A hysteretic tire at rest has been loaded to its static deflection: the memory of it.
fn rest_tire_memory(gear: &GearParams, st: &rollout::StaticState) -> TireMemory {
    if st.tire_deflection_m > 0.0 { TireMemory::at(&gear.tire.law, st.tire_deflection_m) } else { TireMemory::NONE }
}

/// The state at rest: the tire and strut deflected, the wing bent under the fuselage, the wheel
/// rolling at the forward speed and the control's sensor reading the wing force at rest.
fn set_rest_state<const N: usize>(gear: &GearParams, c: &CaseConstants, st: &rollout::StaticState, y: &mut [Real; N]) {
    y[ix::Z2] = st.tire_deflection_m;
    y[ix::Z1] = st.tire_deflection_m + st.stroke_m * c.cos_phi;
    y[ix::Q_AIR] = strut::air_pressure_ratio(&gear.strut, st.stroke_m);
    if gear.tire.rolling_radius_m > 0.0 {
        y[ix::OMEGA] = c.forward_speed_mps / gear.tire.rolling_radius_m;
    }
    if let Some(w) = gear.wing {
        set_opt(y, ix::ZF, y[ix::Z1] + st.bending_force_n / w.stiffness_n_per_m);
    }
    set_opt(y, ix::SENSOR, st.bending_force_n);
}

/// The side of the control's spool at a roll-out's start, where it sits at its centre: the way
/// the ground first moves the tire (rising into it: the stroke speeds up in compression, and the
/// spool moves to bleed), so that the spool leaves its centre on the side it opens.
fn rest_spool_side(f: &Forces) -> Real {
    if f.tire_deflection_rate_mps < 0.0 { -1.0 } else { 1.0 }
}

/// Simulate one landing from first tire contact.
pub fn simulate(gear: &GearParams, landing: &LandingConditions, opts: &SolverOptions) -> Outcome {
    simulate_sampled(gear, landing, opts, &[])
}

/// `simulate`, with the outcome's `samples` taken at `sample_times` (s from contact, ascending):
/// one row each, from the dense output of the step that spans it, with the forces evaluated
/// there; a time at an event takes the state just before it. A time past the case's end takes
/// the state at the end, at the end's time (so that its `t_s` is less than the time asked).
pub fn simulate_sampled(
    gear: &GearParams,
    landing: &LandingConditions,
    opts: &SolverOptions,
    sample_times: &[Real],
) -> Outcome {
    debug_assert!(sample_times.is_sorted(), "sample times ascending");
    // A gear without the optional state variables integrates the core ones only: their stages,
    // interpolants and copies are half the size (the shader's two variants, src/gpu/shader.rs);
    // only a band-pass valve needs the valve's four.
    if gear.strut.active_control.is_some() {
        simulate_in::<N_CONTROL_STATE>(gear, landing, opts, sample_times)
    } else if gear.strut.band_pass.is_some() {
        simulate_in::<N_STATE>(gear, landing, opts, sample_times)
    } else if has_optional_states(gear) {
        simulate_in::<N_OPTIONAL_STATE>(gear, landing, opts, sample_times)
    } else {
        simulate_in::<N_CORE_STATE>(gear, landing, opts, sample_times)
    }
}

/// `simulate` with a state of `N` variables.
fn simulate_in<const N: usize>(
    gear: &GearParams,
    landing: &LandingConditions,
    opts: &SolverOptions,
    sample_times: &[Real],
) -> Outcome {
    let c = CaseConstants::new(gear, landing);
    let no_spin_up = landing.forward_speed_mps <= 0.0 || gear.tire.wheel_inertia_kg_m2 <= 0.0;
    // A roll-out starts at rest in static equilibrium, free rolling (`model::rollout`).
    let rest = gear.ground.static_start.then(|| rollout::static_state(gear, &c));
    let start_stroke_m = rest.map_or(0.0, |st| st.stroke_m);
    let start_p1_abs_pa = gear.strut.air_pressure_abs_pa * strut::air_pressure_ratio(&gear.strut, start_stroke_m);
    let d = Discrete {
        phase: start_phase(gear, &c, rest.as_ref()),
        tire_memory: rest.map_or(TireMemory::NONE, |st| rest_tire_memory(gear, &st)),
        spun_up: no_spin_up || rest.is_some(),
        bumps_placed: gear.ground.met_at_stroke_m.is_none(),
        bump_shift_m: 0.0,
        on_bump: false,
        passed_lowest: false,
        valve_seated: true,
        // The dynamic chamber starts at the air pressure of the starting stroke: full extension
        // at contact, the static stroke at rest (no flow, so P1 is the air's).
        hp_pushed: gear.strut.hp_chamber.is_some_and(|hp| band_pass::hp_pushed_at(&hp, start_p1_abs_pa)),
        hp_tube: gear.strut.hp_chamber.is_some_and(|hp| band_pass::hp_tube_at(&hp, start_stroke_m, start_p1_abs_pa)),
        // TN D-8080 §3.6: "the control starts in ground-roll mode".
        control: if rest.is_some() { ControlMode::RollOut } else { ControlMode::Passive },
        spool_side: 1.0,
        spool_at_stop: false,
    };
    let mut ode = LandingOde { gear, c, d, last: Forces::default(), evaluations: 0 };
    let v0 = if rest.is_some() { 0.0 } else { landing.sink_rate_mps };
    let mut y = [0.0; N];
    y[ix::Q_AIR] = strut::air_pressure_ratio(&gear.strut, 0.0);
    y[ix::V1] = v0;
    y[ix::V2] = v0;
    if gear.wing.is_some() {
        set_opt(&mut y, ix::VF, v0);
    }
    if let Some(st) = &rest {
        set_rest_state(gear, &c, st, &mut y);
    }
    // The energy balances are taken from the start's positions and stored energies.
    let y0 = y;
    let m_total = c.m1 + c.m2;
    let ke0 = 0.5 * (m_total + c.m_f) * v0 * v0;

    // Natural scales of the variables, for the absolute tolerances.
    let len = gear.strut.max_stroke_m.max(0.01);
    let vel = v0.max(0.1);
    let omega = (landing.forward_speed_mps / gear.tire.rolling_radius_m).max(1.0);
    let work = ke0.max(m_total * G * len);
    // The valve's pressures on the scale of the static strut pressure, its lift on a millimetre
    // (the report's lifts are tenths of one) and its rate on 1 m/s.
    let pressure = (m_total * G / gear.strut.hydraulic_area_m2).max(gear.strut.air_pressure_abs_pa);
    // The control volume on the hydraulic area's over the stroke, the spool on its travel, the
    // sensed force on the weight and its rate on the weight over a millisecond.
    let (volume, force) = (gear.strut.hydraulic_area_m2 * len, m_total * G);
    // In `ix` order; the pressure ratio is 1 at full extension.
    #[rustfmt::skip]
    let scale = [
        len, len, vel, vel, omega, work, work, work, 1.0, len, vel, len, vel, work, work, work, pressure, pressure,
        1e-3, 1.0, volume, 1.0, force, 1e3 * force, work, work, work,
    ];

    let gate_n = TURNING_GATE_W * m_total * G;
    let mut run = Run {
        peaks: PeakTracker::default(),
        ground_turning: TurningRecorder::new(gate_n),
        strut_turning: TurningRecorder::new(gate_n),
        history: Vec::new(),
        record: opts.record_history,
        sample_times: sample_times.to_vec(),
        next_sample: 0,
        samples: Vec::with_capacity(sample_times.len()),
        dense: DenseWindow { slots: [None, None], newest: 0 },
        // A roll-out's strut at rest without friction telescopes from the start.
        broke_out: matches!(ode.d.phase, Phase::Free { .. }),
        bottomed: false,
        in_contact: true,
        impacts: 1,
        breakout: None,
        spin_up: None,
        energy_lost_j: 0.0,
        axial_work_at_max_stroke_j: 0.0,
        max_sampled_stroke_m: 0.0,
        max_impacts: ground::impact_limit(&gear.ground, c.forward_speed_mps, opts.max_impacts),
        end: None,
        t_edge: Real::INFINITY,
        crossing_base: None,
        valve: ValveRecorder::default(),
        first_crossing: None,
        control: ControlRecorder::default(),
    };

    let t_max = ground::time_limit_s(&gear.ground, c.forward_speed_mps, opts.max_time_s);
    let mut t = 0.0;
    let mut k = ode.rhs(t, &y);
    // The forces at (t, y), with `k`: the Jacobian of an implicit step reads them.
    let mut f = ode.last;
    if rest.is_some() {
        ode.d.spool_side = rest_spool_side(&f);
    }
    if run.broke_out {
        // A strut free at rest has broken out at the start.
        run.breakout = Some(Breakout {
            time_s: 0.0,
            displacement_m: y[ix::Z2],
            velocity_mps: 0.0,
            accel_mps2: f.a1_mps2,
            ground_force_n: f.ground_force_n,
        });
    }
    run.sample(&mut ode, t, &y, &f);
    run.at_edge(&mut ode, t, &f);
    let mut g = event_values(gear, &ode.c, &ode.d, &y, &f);
    let (mut h, rtol) = match opts.method {
        Method::Dopri5 { rtol } => ((1e-4 as Real).min(opts.max_step_s), rtol),
        Method::Rk4 { dt_s } => (dt_s, 0.0),
    };
    let h_start = h;
    // The implicit steps are 3rd order (embedded 2nd): their step-size law.
    let step_factor = if gear.strut.band_pass.is_some() { ode::rosenbrock_step_factor } else { ode::step_factor };
    let atol: [Real; N] = std::array::from_fn(|i| rtol * scale[i]);
    let n_active = active_states(gear);
    let (mut steps, mut rejected) = (0u32, 0u32);

    while run.end.is_none() {
        if steps + rejected >= opts.max_steps {
            run.end = Some((EndReason::Failure, Some(Status::MaxSteps)));
            break;
        }
        if t >= t_max * (1.0 - 1e-12) {
            run.end = Some((EndReason::TimeLimit, None));
            break;
        }
        let d = &ode.d;
        let level = ground::level_from_now(&gear.ground, c.forward_speed_mps, d.bumps_placed, d.on_bump, run.t_edge);
        let flight = if opts.exact_flights && level {
            flight_time_s(&c, gear.fore_aft.is_some(), landing, &ode.d, run.in_contact, &y)
        } else {
            None
        };
        if let Some(t_contact) = flight {
            // The whole flight in one step, ending at the contact event (or the time limit).
            let he = t_contact.min(t_max - t);
            let step = flight_step(&mut ode, t, &y, &k, he);
            steps += 1;
            // The recorded history gets the flight at the longest step's spacing (the motion
            // is exact; these rows are not samples of the peaks).
            let first_row = run.history.len();
            if run.record {
                let n = (he / opts.max_step_s).ceil().max(1.0) as usize;
                for i in 1..n {
                    let ys = step.dense.eval(i as Real / n as Real);
                    let ts = t + he * i as Real / n as Real;
                    run.record_row(&ode, ts, &ys, &forces::evaluate(gear, &c, &ode.d, ts, &ys));
                }
            }
            let mut fired = [false; N_EVENTS];
            fired[ev::CONTACT] = he == t_contact;
            let mut rising = [false; N_EVENTS];
            rising[ev::CONTACT] = true;
            (t, y, k, f, g) = finish_at_event(&mut ode, &mut run, t, he, step, &fired, &rising);
            run.history[first_row..].sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
            // The step in use when the gear left the ground: no ramp from h_start again.
            h = h.max(h_start);
            continue;
        }
        // Steps end at the bumps' edges (`Run::at_edge`).
        let to_edge = run.t_edge - t;
        let h_try = h.min(opts.max_step_s).min(t_max - t).min(to_edge);
        let at_edge = h_try == to_edge;
        // One step: new state, its forces and derivative, the dense output, the error norm.
        let step = take_step(&mut ode, opts.method, t, &y, &k, &f, h_try);
        let (y1, f1, k1, dense) = (&step.y, &step.f, &step.k, &step.dense);
        let err = match opts.method {
            Method::Dopri5 { .. } => ode::error_norm_of(&step.err, &y, y1, rtol, &atol, n_active),
            Method::Rk4 { .. } => 0.0,
        };
        if err.is_nan() || err > 1.0 || y1.iter().any(|v| !v.is_finite()) {
            rejected += 1;
            h = h_try * if err.is_finite() { step_factor(err) } else { 0.2 };
            if h < 1e-13 {
                run.end = Some((EndReason::Failure, Some(Status::Diverged)));
            }
            continue;
        }
        steps += 1;
        let h_next = match opts.method {
            Method::Dopri5 { .. } => h_try * step_factor(err),
            Method::Rk4 { dt_s } => dt_s,
        };
        let g1 = event_values(gear, &ode.c, &ode.d, y1, f1);
        // The earliest event inside the step.
        let mut roots = [Real::INFINITY; N_EVENTS];
        for e in 0..N_EVENTS {
            if crossed(events::DIRECTIONS[e], g[e], g1[e]) {
                roots[e] = ode::find_root(
                    |th| {
                        let ys = dense.eval(th);
                        let fs = events::event_forces(gear, &ode.c, &ode.d, t + th * h_try, &ys);
                        event_values(gear, &ode.c, &ode.d, &ys, &fs)[e]
                    },
                    g[e],
                    g1[e],
                );
            }
        }
        let theta_ev = roots.iter().copied().fold(Real::INFINITY, Real::min);
        if theta_ev.is_finite() {
            // Redo the step up to the event, so that no stage sees past the switch or kink.
            let he = theta_ev * h_try;
            let step = take_step(&mut ode, opts.method, t, &y, &k, &f, he);
            // Every event whose root is here (within the root finder's resolution).
            let fired: [bool; N_EVENTS] = std::array::from_fn(|e| roots[e] <= theta_ev + 1e-9);
            // The direction of each crossing, from the side it started on (the event state may
            // lie a hair before the root).
            let rising: [bool; N_EVENTS] = std::array::from_fn(|e| g[e] < 0.0);
            (t, y, k, f, g) = finish_at_event(&mut ode, &mut run, t, he, step, &fired, &rising);
            // An event at an edge (within next_edge_s's resolution) is the edge too.
            if t >= run.t_edge - 1e-12 * t.max(1.0) {
                run.at_edge(&mut ode, t, &f);
            }
            h = h_next;
        } else {
            run.take_samples(&ode, if at_edge { run.t_edge } else { t + h_try }, dense);
            run.dense.push(dense, t + h_try);
            let ym = dense.eval(0.5);
            let fm = ode.forces(t + 0.5 * h_try, &ym);
            run.sample(&mut ode, t + 0.5 * h_try, &ym, &fm);
            t = if at_edge { run.t_edge } else { t + h_try };
            y = *y1;
            k = *k1;
            f = *f1;
            run.sample(&mut ode, t, &y, f1);
            if at_edge {
                run.at_edge(&mut ode, t, f1);
            }
            g = g1;
            // A step cut short at an edge says nothing against the step the controller had.
            h = if at_edge { h_next.max(h) } else { h_next };
        }
        // Airborne with lift at least the weight and the centre of mass rising: it never returns.
        // Airborne is the contact state, so that a case ends at the lift-off event itself (the
        // deflection there is 0 within a rounding error of either sign).
        if run.end.is_none()
            && !run.in_contact
            && landing.lift_factor >= 1.0
            && c.m1 * y[ix::V1] + c.m2 * y[ix::V2] + c.m_f * opt(&y, ix::VF) < 0.0
        {
            run.end = Some((EndReason::LiftOff, None));
        }
    }

    let (end_reason, failure) = run.end.unwrap_or((EndReason::TimeLimit, None));
    // The times past the end: the state at the end.
    let end_row = history_row(&ode, t, &y, &f);
    run.samples.resize(sample_times.len(), end_row);
    // A stroke that grazes the end stop inside a step, out again before its end, crosses no
    // event; the peak the dense output finds still says the strut reached its maximum.
    run.bottomed |= run.peaks.best[metric::STROKE] >= gear.strut.max_stroke_m;
    let status = failure.unwrap_or(if run.bottomed {
        Status::BottomedOut
    } else if !run.broke_out {
        Status::NoBreakout
    } else {
        Status::Ok
    });
    let p = &run.peaks;
    // Energy balance: kinetic energy + strut and tire work + losses at top-out
    // = initial kinetic energy + work of gravity and lift; with a wing mode also the fuselage's
    // kinetic energy and the work of gravity and lift on it, the bending spring's energy and the
    // damper's loss; with fore-aft compliance, the axle's fore-aft kinetic energy, spring energy
    // and damper loss = the work of the drag load on the axle's fore-aft motion.
    let (residual, work_in) = energy_residual(gear, &c, &y, &y0, run.energy_lost_j, ke0);
    // A roll-out from rest has no kinetic energy to start with: its scale is the weight's work
    // over the static deflection (0 at first contact, where the positions start at 0).
    let rest_j = (c.m1 + c.m2 + c.m_f) * G * y0[ix::Z1].abs();
    let energy_ref = (ke0 + work_in.abs()).max(rest_j).max(Real::MIN_POSITIVE);
    // Without the optional states there is no spring-back, and the rigid wing force -m1 z1''
    // peaks with the upper-mass acceleration: the shader does not track them for such a gear (its
    // loop budget), so neither is read from the tracker here.
    let mut best = p.best;
    if !has_optional_states(gear) {
        best[metric::SPRING_BACK_FORCE] = 0.0;
        best[metric::WING_FORCE] = c.m1 * G * best[metric::UPPER_ACCEL];
    }
    let peaks = Peaks::from_tracked(&best, &p.best_t);
    let (peak_strut, max_stroke) = (peaks.peak_strut_force_n, peaks.max_stroke_m);
    let (ground_load_factor, inertia_load_factor) = load_factors(gear, landing, peaks.peak_ground_force_n);
    Outcome {
        status,
        end_reason,
        peaks,
        ground_load_factor,
        inertia_load_factor,
        crossing: run.first_crossing.map(|(stroke_m, time_s)| Crossing {
            load_increment_n: p.best[metric::CROSSING_INCREMENT],
            strut_increment_n: p.best[metric::CROSSING_STRUT_INCREMENT],
            pressure_rise_pa: p.best[metric::CROSSING_PRESSURE_RISE],
            stroke_m,
            time_s,
        }),
        control: gear.strut.active_control.map(|_| ControlRecord {
            control_volume_m3: opt(&y, ix::CONTROL_VOLUME),
            strut_energy_residual: strut_energy_residual(gear, &c, &y, &y0),
            ..run.control.record
        }),
        valve: gear.strut.band_pass.map(|_| ValveRecord {
            open_time_s: run.valve.open_time_s + run.valve.open_since.map_or(0.0, |since| t - since),
            openings: run.valve.openings,
            reversals: run.valve.reversals,
        }),
        strut_efficiency: if peak_strut > 0.0 && max_stroke > 0.0 {
            run.axial_work_at_max_stroke_j / (peak_strut * max_stroke)
        } else {
            0.0
        },
        energy_error: residual / energy_ref,
        breakout: run.breakout,
        time_spin_up_s: run.spin_up,
        impacts: run.impacts,
        end_time_s: t,
        steps,
        rejected_steps: rejected,
        evaluations: ode.evaluations,
        ground_force_turning_points: run.ground_turning.finish(),
        strut_force_turning_points: run.strut_turning.finish(),
        history: run.history,
        samples: run.samples,
    }
}

/// The residual of the energy balance at the end of a case and the work of gravity and lift,
/// from the start's state `y0` (at first contact its positions are 0).
fn energy_residual<const N: usize>(
    gear: &GearParams,
    c: &CaseConstants,
    y: &[Real; N],
    y0: &[Real; N],
    lost_j: Real,
    ke0: Real,
) -> (Real, Real) {
    let mut work_in = (c.m1 * G - c.lift_n) * (y[ix::Z1] - y0[ix::Z1]) + c.m2 * G * (y[ix::Z2] - y0[ix::Z2]);
    let mut ke = 0.5 * c.m1 * y[ix::V1].powi(2) + 0.5 * c.m2 * y[ix::V2].powi(2);
    let mut stored = 0.0;
    if let Some(w) = gear.wing {
        work_in += (c.m_f * G - c.lift_f_n) * (opt(y, ix::ZF) - opt(y0, ix::ZF));
        ke += 0.5 * c.m_f * opt(y, ix::VF).powi(2);
        let bent0 = opt(y0, ix::ZF) - y0[ix::Z1];
        stored += 0.5 * w.stiffness_n_per_m * ((opt(y, ix::ZF) - y[ix::Z1]).powi(2) - bent0 * bent0)
            + opt(y, ix::W_WING_DAMPER);
    }
    if let Some(fa) = gear.fore_aft {
        ke += 0.5 * c.m2 * opt(y, ix::VX).powi(2);
        stored +=
            0.5 * fa.stiffness_n_per_m * opt(y, ix::X).powi(2) + opt(y, ix::W_FORE_AFT_DAMPER) - opt(y, ix::W_DRAG);
    }
    (ke + y[ix::W_STRUT] + y[ix::W_TIRE] + stored + lost_j - ke0 - work_in, work_in)
}

/// The active-control strut's energy balance at the end (`ControlRecord::strut_energy_residual`),
/// from the start's state `y0`.
fn strut_energy_residual<const N: usize>(gear: &GearParams, c: &CaseConstants, y: &[Real; N], y0: &[Real; N]) -> Real {
    let p = &gear.strut;
    let s = (y[ix::Z1] - y[ix::Z2]) / c.cos_phi;
    let s0 = (y0[ix::Z1] - y0[ix::Z2]) / c.cos_phi;
    let air_j = active_control::air_energy_j(p, s, opt(y, ix::CONTROL_VOLUME))
        - active_control::air_energy_j(p, s0, opt(y0, ix::CONTROL_VOLUME));
    let work_in = y[ix::W_AXIAL] + p.atmospheric_pressure_pa * p.pneumatic_area_m2 * (s - s0) + opt(y, ix::W_SOURCE);
    let losses = opt(y, ix::W_ORIFICE) + opt(y, ix::W_CONTROL_LOSS);
    let size = y[ix::W_AXIAL].abs() + opt(y, ix::W_SOURCE).abs() + air_j.abs();
    (work_in - air_j - losses) / size.max(Real::MIN_POSITIVE)
}

/// Carry out the events that fired at time `t`.
fn apply_events<const N: usize>(
    ode: &mut LandingOde,
    run: &mut Run<N>,
    fired: &[bool; N_EVENTS],
    rising: &[bool; N_EVENTS],
    t: Real,
    y: &mut [Real; N],
    f: &Forces,
) {
    let gear = ode.gear;
    let c = ode.c;
    let m_total = c.m1 + c.m2;
    // Make the strut rigid at stroke `s`, with the momentum-conserving common velocity; the
    // integrated air pressure is set to the gas law's there, so that no drift carries over.
    let lock = |ode: &mut LandingOde, run: &mut Run<N>, y: &mut [Real; N], s: Real| {
        let v = (c.m1 * y[ix::V1] + c.m2 * y[ix::V2]) / m_total;
        run.energy_lost_j += 0.5 * c.m1 * c.m2 / m_total * (y[ix::V1] - y[ix::V2]).powi(2);
        y[ix::V1] = v;
        y[ix::V2] = v;
        y[ix::Z1] = y[ix::Z2] + s * c.cos_phi;
        y[ix::Q_AIR] = match gear.strut.active_control {
            None => strut::air_pressure_ratio(&gear.strut, s),
            Some(_) => active_control::air_pressure_ratio(&gear.strut, s, opt(y, ix::CONTROL_VOLUME)),
        };
        ode.d.phase = Phase::Locked { stroke_m: s };
    };
    if fired[ev::CONTACT] {
        if !rising[ev::CONTACT] {
            run.in_contact = false;
        } else {
            run.in_contact = true;
            run.impacts += 1;
            if run.impacts > run.max_impacts {
                run.end = Some((EndReason::ImpactLimit, None));
            }
        }
    }
    if fired[ev::TIRE_PEAK] && f.tire_deflection_m > ode.d.tire_memory.deflection_m {
        ode.d.tire_memory = TireMemory::at(&gear.tire.law, f.tire_deflection_m);
    }
    if fired[ev::UPPER_LOWEST] {
        ode.d.passed_lowest = true;
    }
    let g = &gear.ground;
    let ground_ahead = ground::ahead(g, c.forward_speed_mps, ode.d.bumps_placed, ode.d.bump_shift_m, t);
    // A roll-out runs to the end of its roll or the time limit.
    if fired[ev::UPPER_HIGHEST] && ode.d.passed_lowest && run.in_contact && !ground_ahead && !g.static_start {
        run.end = Some((EndReason::Rebound, None));
    }
    if fired[ev::SPIN_UP] {
        ode.d.spun_up = true;
        run.spin_up = Some(t);
    }
    if fired[ev::END_STOP] && rising[ev::END_STOP] {
        run.bottomed = true;
    }
    if fired[ev::BUMP_MET] {
        // Bendix SN-64-1's placement: the first bump's start is under the fore spring as the stroke reaches s_b.
        let x_fore = g.touchdown_position_m + c.forward_speed_mps * t + g.footprint_half_length_m;
        ode.d.bumps_placed = true;
        ode.d.bump_shift_m = x_fore - g.bumps[0].start_m;
    }
    if fired[ev::AIR_EXHAUSTED] {
        run.end = Some((EndReason::Failure, Some(Status::AirExhausted)));
    }
    if let Some(bp) = &gear.strut.band_pass {
        if fired[ev::VALVE_OPEN] && ode.d.valve_seated {
            ode.d.valve_seated = false;
            run.valve.openings += 1;
            run.valve.open_since = Some(t);
        }
        if fired[ev::VALVE_TURN] && !ode.d.valve_seated {
            run.valve.reversals += 1;
        }
        if fired[ev::VALVE_SEAT] && !ode.d.valve_seated {
            // The plunger stops on its seat (no rebound), and stays there unless the net force
            // already opens it again.
            y[ix::VALVE_LIFT] = 0.0;
            y[ix::VALVE_LIFT_RATE] = 0.0;
            let x = [y[ix::VALVE_DYNAMIC], y[ix::VALVE_CONTROL], 0.0, 0.0];
            if band_pass::opening_force_n(bp, &x, f.a1_mps2 - G) <= 0.0 {
                ode.d.valve_seated = true;
                run.valve.open_time_s += t - run.valve.open_since.take().unwrap_or(t);
            }
        }
    }
    if fired[ev::HP_STOP] {
        // The dynamic pressure crossed the precharge: the oil lifts the piston off its stop, or
        // it comes back to rest there.
        ode.d.hp_pushed = gear.strut.hp_chamber.is_some_and(|hp| !hp.blocked) && rising[ev::HP_STOP];
    }
    if fired[ev::HP_CONTACT] {
        // The tube meets the piston (beyond where the oil holds it), or leaves it.
        ode.d.hp_tube = gear.strut.hp_chamber.is_some() && rising[ev::HP_CONTACT];
    }
    if gear.strut.active_control.is_some() {
        control_events(ode, run, fired, t, y, f);
    }
    match ode.d.phase {
        Phase::Locked { .. } => {
            if fired[ev::BREAKOUT_COMPRESSION] || fired[ev::BREAKOUT_EXTENSION] {
                if !run.broke_out {
                    run.broke_out = true;
                    run.breakout = Some(Breakout {
                        time_s: t,
                        displacement_m: y[ix::Z2],
                        velocity_mps: y[ix::V2],
                        accel_mps2: f.a1_mps2,
                        ground_force_n: f.ground_force_n,
                    });
                }
                let slip_dir = if fired[ev::BREAKOUT_COMPRESSION] { 1.0 } else { -1.0 };
                ode.d.phase = Phase::Free { slip_dir };
            }
        }
        Phase::Free { slip_dir } => {
            if fired[ev::TOP_OUT] {
                lock(ode, run, y, 0.0);
            } else if fired[ev::STROKE_REVERSAL] {
                if events::would_stick(gear, &c, &ode.d, f) {
                    lock(ode, run, y, f.stroke_m.max(0.0));
                } else {
                    ode.d.phase = Phase::Free { slip_dir: -slip_dir };
                }
            }
        }
    }
    // Recycled after lift-off and full extension (`active_control::recycle`).
    if gear.strut.active_control.is_some()
        && ode.d.control != ControlMode::Passive
        && !run.in_contact
        && ode.d.phase == (Phase::Locked { stroke_m: 0.0 })
    {
        active_control::recycle(&mut ode.d.control, &mut ode.d.spool_side, &mut ode.d.spool_at_stop);
        set_opt(y, ix::SPOOL, 0.0);
    }
}

/// Carry out the active control's events that fired at time `t` (TN D-8080's phases), and
/// record when each phase began.
fn control_events<const N: usize>(
    ode: &mut LandingOde,
    run: &mut Run<N>,
    fired: &[bool; N_EVENTS],
    t: Real,
    y: &mut [Real; N],
    f: &Forces,
) {
    let d = &mut ode.d;
    let mine: [bool; active_control::N_EVENTS] = std::array::from_fn(|k| fired[ev::CONTROL_MODE + k]);
    let s = active_control::apply_events(
        &mut d.control,
        &mut d.spool_side,
        &mut d.spool_at_stop,
        mine,
        t,
        f.spool_command_per_s,
    );
    let r = &mut run.control.record;
    s.record(t, [&mut r.time_start_s, &mut r.time_high_pressure_s, &mut r.time_ramp_s, &mut r.time_rollout_s]);
    if s.spool_on_stop {
        set_opt(y, ix::SPOOL, d.spool_side);
    }
}
