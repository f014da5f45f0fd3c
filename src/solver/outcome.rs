//! What one landing produces: its status, the metrics of cases.parquet and, on request, a
//! time history.

use super::turning::TurningPoints;
use crate::model::params::{GearParams, LandingConditions};
use crate::units::G;

/// How a case ended, as the `status` column of cases.parquet. Codes are shared with the GPU path.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u32)]
pub enum Status {
    /// Completed normally.
    Ok = 0,
    /// The strut reached its maximum stroke (the end stop acted); the values are valid.
    BottomedOut = 1,
    /// The strut never broke out: the gear acted as a rigid body on its tire.
    NoBreakout = 2,
    /// The step budget ran out before the case reached its physical end; values are null.
    MaxSteps = 3,
    /// The integration failed (non-finite state or step-size underflow); values are null.
    Diverged = 4,
    /// The air volume was exhausted (compression ratio over 1000); values are null.
    AirExhausted = 5,
}

impl Status {
    /// Every status, in code order.
    pub const ALL: [Status; 6] =
        [Status::Ok, Status::BottomedOut, Status::NoBreakout, Status::MaxSteps, Status::Diverged, Status::AirExhausted];

    /// The name used in outputs.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::BottomedOut => "bottomed_out",
            Status::NoBreakout => "no_breakout",
            Status::MaxSteps => "max_steps",
            Status::Diverged => "diverged",
            Status::AirExhausted => "air_exhausted",
        }
    }

    /// Whether the case's metrics are physical results (false: they must be reported as null).
    pub fn has_values(self) -> bool {
        matches!(self, Status::Ok | Status::BottomedOut | Status::NoBreakout)
    }
}

/// Which physical criterion ended the case.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EndReason {
    /// The upper mass reached the top of its rebound with the tire on the ground.
    Rebound,
    /// The tire left the ground with the centre of mass rising and lift at least the weight: it
    /// cannot come back.
    LiftOff,
    /// The simulated time limit was reached.
    TimeLimit,
    /// The limit on the number of tire contacts (bounces) was reached.
    ImpactLimit,
    /// The case failed (see its status).
    Failure,
    /// The tire reached the end of the ground profile (`ground.roll_distance`).
    ProfileEnd,
}

impl EndReason {
    /// The name used in outputs.
    pub fn as_str(self) -> &'static str {
        match self {
            EndReason::Rebound => "rebound",
            EndReason::LiftOff => "lift_off",
            EndReason::TimeLimit => "time_limit",
            EndReason::ImpactLimit => "impact_limit",
            EndReason::Failure => "failure",
            EndReason::ProfileEnd => "profile_end",
        }
    }
}

/// The state at the instant the strut first breaks out (NACA Report 1154 eqs. 12-15).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Breakout {
    /// Time after contact, s.
    pub time_s: f64,
    /// Displacement of the (rigid) gear, m.
    pub displacement_m: f64,
    /// Velocity, m/s (down).
    pub velocity_mps: f64,
    /// Acceleration just before breakout, m/s^2 (down positive).
    pub accel_mps2: f64,
    /// Ground force, N.
    pub ground_force_n: f64,
}

/// The tire's crossings of the ground's bumps (arresting cables).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossing {
    /// Largest ground force during a crossing less the ground force at that crossing's start,
    /// N: the load increment the bump adds over the landing's own load at the moment it is met
    /// (while the landing load still rises, this includes that rise over the crossing's few ms).
    pub load_increment_n: f64,
    /// Stroke when the first bump was met (its start under the fore spring), m.
    pub stroke_m: f64,
    /// Time when the first bump was met, s.
    pub time_s: f64,
}

/// One sample of a time history.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HistoryRow {
    /// Time after contact, s.
    pub t_s: f64,
    /// Upper-mass displacement, m (down).
    pub z1_m: f64,
    /// Lower-mass displacement = tire deflection, m.
    pub z2_m: f64,
    /// Upper-mass velocity, m/s.
    pub v1_mps: f64,
    /// Lower-mass velocity, m/s.
    pub v2_mps: f64,
    /// Stroke, m.
    pub stroke_m: f64,
    /// Stroke rate, m/s.
    pub stroke_rate_mps: f64,
    /// Vertical ground force, N.
    pub ground_force_n: f64,
    /// Drag load, N.
    pub drag_force_n: f64,
    /// Axial strut force, N.
    pub strut_force_n: f64,
    /// Hydraulic force, N.
    pub hydraulic_force_n: f64,
    /// Air-spring force, N.
    pub air_force_n: f64,
    /// Friction and end-stop force (or the lock's share when locked), N.
    pub friction_force_n: f64,
    /// Force normal to the strut axis at the axle, N.
    pub normal_force_n: f64,
    /// Upward acceleration of the upper mass, g.
    pub upper_accel_g: f64,
    /// Upward acceleration of the lower mass, g.
    pub lower_accel_g: f64,
    /// 1 while the strut is locked (rigid), 0 while it telescopes.
    pub locked: f64,
    /// Fore-aft (aft) deflection of the axle, m.
    pub fore_aft_deflection_m: f64,
    /// Fore-aft (aft) load the gear carries, N.
    pub fore_aft_force_n: f64,
    /// Wing bending deflection Z_B (fuselage relative to the wing mass, down), m.
    pub wing_deflection_m: f64,
    /// Wing force, N.
    pub wing_force_n: f64,
}

/// The results of one landing.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Status of the case.
    pub status: Status,
    /// What ended it.
    pub end_reason: EndReason,
    /// Largest vertical ground force, N.
    pub peak_ground_force_n: f64,
    /// When, s.
    pub time_peak_ground_force_s: f64,
    /// Ground reaction load factor n_ground = F_v,max / W, with W the static weight on the gear
    /// (both masses): 14 CFR 23.473(e).
    pub ground_load_factor: f64,
    /// Limit inertia load factor at the centre of gravity, n_ground + L (lift / weight).
    pub inertia_load_factor: f64,
    /// Largest axial strut force, N.
    pub peak_strut_force_n: f64,
    /// When, s.
    pub time_peak_strut_force_s: f64,
    /// Largest upward acceleration of the upper mass, g.
    pub peak_upper_accel_g: f64,
    /// When, s.
    pub time_peak_upper_accel_s: f64,
    /// Largest upward acceleration of the lower mass, g.
    pub peak_lower_accel_g: f64,
    /// When, s.
    pub time_peak_lower_accel_s: f64,
    /// Largest stroke, m.
    pub max_stroke_m: f64,
    /// When, s.
    pub time_max_stroke_s: f64,
    /// Largest tire deflection, m.
    pub max_tire_deflection_m: f64,
    /// Largest compression velocity of the strut, m/s.
    pub max_stroke_rate_mps: f64,
    /// Largest downward displacement of the upper mass, m.
    pub max_upper_displacement_m: f64,
    /// Largest drag (spin-up) load, N.
    pub peak_drag_force_n: f64,
    /// Largest forward load of the gear after spin-up (spring-back), N; 0 without compliance.
    pub peak_spring_back_force_n: f64,
    /// Largest wing force, N: the bending force with a wing mode, else -m1 z1''.
    pub peak_wing_force_n: f64,
    /// Bump (cable) crossings, if the tire met one: the largest ground-force increment and the
    /// stroke at the first.
    pub crossing: Option<Crossing>,
    /// Energy absorbed by the strut in compression / (peak strut force x max stroke).
    pub strut_efficiency: f64,
    /// Relative residual of the energy balance at the end of the case.
    pub energy_error: f64,
    /// State at first breakout, if the strut broke out.
    pub breakout: Option<Breakout>,
    /// Time of wheel spin-up, s, if it happened.
    pub time_spin_up_s: Option<f64>,
    /// Number of tire contacts (1 + bounces).
    pub impacts: u32,
    /// Time at which the case ended, s.
    pub end_time_s: f64,
    /// Accepted steps.
    pub steps: u32,
    /// Rejected steps.
    pub rejected_steps: u32,
    /// Evaluations of the equations of motion.
    pub evaluations: u32,
    /// Turning points of the ground force (`solver::turning`), N.
    pub ground_force_turning_points: TurningPoints,
    /// Turning points of the strut force, N.
    pub strut_force_turning_points: TurningPoints,
    /// Time history (empty unless requested).
    pub history: Vec<HistoryRow>,
}

impl Outcome {
    /// The per-case metrics under their column names (docs/reference.md, Outputs), in output order; `None` where the
    /// status says the case could not be computed.
    pub fn metrics(&self) -> Vec<(&'static str, Option<f64>)> {
        let ok = self.status.has_values();
        let v = |x: f64| if ok && x.is_finite() { Some(x) } else { None };
        vec![
            ("peak_ground_force_n", v(self.peak_ground_force_n)),
            ("time_peak_ground_force_s", v(self.time_peak_ground_force_s)),
            ("ground_load_factor", v(self.ground_load_factor)),
            ("inertia_load_factor", v(self.inertia_load_factor)),
            ("peak_strut_force_n", v(self.peak_strut_force_n)),
            ("time_peak_strut_force_s", v(self.time_peak_strut_force_s)),
            ("peak_upper_accel_g", v(self.peak_upper_accel_g)),
            ("time_peak_upper_accel_s", v(self.time_peak_upper_accel_s)),
            ("peak_lower_accel_g", v(self.peak_lower_accel_g)),
            ("time_peak_lower_accel_s", v(self.time_peak_lower_accel_s)),
            ("max_stroke_m", v(self.max_stroke_m)),
            ("time_max_stroke_s", v(self.time_max_stroke_s)),
            ("max_tire_deflection_m", v(self.max_tire_deflection_m)),
            ("max_stroke_rate_mps", v(self.max_stroke_rate_mps)),
            ("max_upper_displacement_m", v(self.max_upper_displacement_m)),
            ("peak_drag_force_n", v(self.peak_drag_force_n)),
            ("strut_efficiency", v(self.strut_efficiency)),
            ("energy_error", v(self.energy_error)),
            ("time_breakout_s", self.breakout.and_then(|b| v(b.time_s))),
            ("time_spin_up_s", self.time_spin_up_s.and_then(v)),
            // Ground inputs: arresting cables and runway bumps.
            ("cable_crossing_load_increment_n", self.crossing.and_then(|c| v(c.load_increment_n))),
            ("cable_crossing_stroke_m", self.crossing.and_then(|c| v(c.stroke_m))),
            ("time_cable_crossing_s", self.crossing.and_then(|c| v(c.time_s))),
            ("end_time_s", Some(self.end_time_s)),
            // TN D-8080 airframe and spin-up outputs.
            ("peak_spring_back_force_n", v(self.peak_spring_back_force_n)),
            ("peak_wing_force_n", v(self.peak_wing_force_n)),
        ]
    }
}

/// The load factors of a landing whose largest ground force is `peak_ground_force_n`:
/// (n_ground, n_inertia) with n_ground = F_v,max / W and n_inertia = n_ground + L, for a rigid
/// airplane with constant lift (from 14 CFR 23.473(d), (e)).
pub fn load_factors(gear: &GearParams, landing: &LandingConditions, peak_ground_force_n: f64) -> (f64, f64) {
    let weight_n = (gear.mass.upper_kg + gear.mass.lower_kg) * G;
    let n_ground = peak_ground_force_n / weight_n;
    (n_ground, n_ground + landing.lift_factor)
}
