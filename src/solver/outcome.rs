//! What one landing produces: its status, the metrics of cases.parquet and, on request, a
//! time history.

use super::Real;

use super::G;
use super::model::params::{GearParams, LandingConditions};
use super::peaks::Peaks;
use super::turning::TurningPoints;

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
    /// Every end reason, in code order (the order of `cases.parquet`'s `end_reason` dictionary).
    pub const ALL: [EndReason; 6] = [
        EndReason::Rebound,
        EndReason::LiftOff,
        EndReason::TimeLimit,
        EndReason::ImpactLimit,
        EndReason::Failure,
        EndReason::ProfileEnd,
    ];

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
    pub time_s: Real,
    /// Displacement of the (rigid) gear, m.
    pub displacement_m: Real,
    /// Velocity, m/s (down).
    pub velocity_mps: Real,
    /// Acceleration just before breakout, m/s^2 (down positive).
    pub accel_mps2: Real,
    /// Ground force, N.
    pub ground_force_n: Real,
}

/// The tire's crossings of the ground's bumps (arresting cables).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossing {
    /// Largest ground force during a crossing less the ground force at that crossing's start,
    /// N: the load increment the bump adds over the landing's own load at the moment it is met
    /// (while the landing load still rises, this includes that rise over the crossing's few ms).
    pub load_increment_n: Real,
    /// Largest strut force during a crossing less the strut force at its start, N: the
    /// airframe side's load increment (what a band-pass valve is meant to cut).
    pub strut_increment_n: Real,
    /// Largest dynamic-chamber pressure during a crossing less its value at the crossing's
    /// start, Pa.
    pub pressure_rise_pa: Real,
    /// Stroke when the first bump was met (its start under the fore spring), m.
    pub stroke_m: Real,
    /// Time when the first bump was met, s.
    pub time_s: Real,
}

/// What a band-pass valve did in a landing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ValveRecord {
    /// Time the valve was off its seat, s.
    pub open_time_s: Real,
    /// Number of times it left its seat.
    pub openings: u32,
    /// Number of largest lifts (the plunger turning back to close): 1 for each clean opening, more
    /// when it oscillates. The report's "unstable" valve as a number.
    pub reversals: u32,
}

/// What an active control did in a landing (TN D-8080's phases and flows). Flows are positive
/// into the strut (injection), negative out of it (bleed), as the TN prints them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ControlRecord {
    /// When the control started (the sensed wing force over the band), s.
    pub time_start_s: Option<Real>,
    /// When the valve first went from low to high pressure in the impact, s.
    pub time_high_pressure_s: Option<Real>,
    /// When the ramp to the roll-out limit started (the designed impulse), s.
    pub time_ramp_s: Option<Real>,
    /// When the roll-out limit was reached, s.
    pub time_rollout_s: Option<Real>,
    /// Largest bleed flow, m^3/s (negative; 0 if it never bled).
    pub peak_bleed_flow_m3_s: Real,
    /// When, s.
    pub time_peak_bleed_flow_s: Real,
    /// Largest injection flow, m^3/s (0 if it never injected).
    pub peak_injection_flow_m3_s: Real,
    /// When, s.
    pub time_peak_injection_flow_s: Real,
    /// The net volume the control moved into the strut by the end, m^3 (negative: removed).
    pub control_volume_m3: Real,
    /// Residual of the strut's own energy balance at the end, relative to its terms: the axial
    /// work, the atmosphere's on the pneumatic area and the source's (p_s Q_c) less the air's
    /// compression energy and the orifice's, valve's and line's losses. Closed for a strut
    /// without friction, snubber or end stop, whose work is outside these terms.
    pub strut_energy_residual: Real,
}

/// One sample of a time history.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HistoryRow {
    /// Time after contact, s.
    pub t_s: Real,
    /// Upper-mass displacement, m (down).
    pub z1_m: Real,
    /// Lower-mass displacement = tire deflection, m.
    pub z2_m: Real,
    /// Upper-mass velocity, m/s.
    pub v1_mps: Real,
    /// Lower-mass velocity, m/s.
    pub v2_mps: Real,
    /// Stroke, m.
    pub stroke_m: Real,
    /// Stroke rate, m/s.
    pub stroke_rate_mps: Real,
    /// Vertical ground force, N.
    pub ground_force_n: Real,
    /// Drag load, N.
    pub drag_force_n: Real,
    /// Axial strut force, N.
    pub strut_force_n: Real,
    /// Hydraulic force, N.
    pub hydraulic_force_n: Real,
    /// Air-spring force, N.
    pub air_force_n: Real,
    /// Friction and end-stop force (or the lock's share when locked), N.
    pub friction_force_n: Real,
    /// Force normal to the strut axis at the axle, N.
    pub normal_force_n: Real,
    /// Upward acceleration of the upper mass, g.
    pub upper_accel_g: Real,
    /// Upward acceleration of the lower mass, g.
    pub lower_accel_g: Real,
    /// 1 while the strut is locked (rigid), 0 while it telescopes.
    pub locked: Real,
    /// Fore-aft (aft) deflection of the axle, m.
    pub fore_aft_deflection_m: Real,
    /// Fore-aft (aft) load the gear carries, N.
    pub fore_aft_force_n: Real,
    /// Wing bending deflection Z_B (fuselage relative to the wing mass, down), m.
    pub wing_deflection_m: Real,
    /// Wing force, N.
    pub wing_force_n: Real,
    /// Gauge pressure of the dynamic chamber, Pa.
    pub dynamic_pressure_pa: Real,
    /// Gauge pressure of the band-pass valve's control chamber, Pa (the dynamic pressure
    /// without a valve).
    pub control_pressure_pa: Real,
    /// Lift of the band-pass valve's plunger, m.
    pub valve_lift_m: Real,
    /// Active control's flow into the strut, L/min (negative: bleed).
    pub control_flow_lpm: Real,
    /// Cumulative control volume, the net volume moved into the strut, L.
    pub control_volume_l: Real,
    /// Control phase: 0 passive, 1 active low pressure, 2 active high pressure, 3 the ramp to
    /// roll-out, 4 roll-out (`model::active_control::ControlMode::code`).
    pub control_phase: Real,
}

/// The results of one landing.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Status of the case.
    pub status: Status,
    /// What ended it.
    pub end_reason: EndReason,
    /// The largest value of each tracked metric, and when.
    pub peaks: Peaks,
    /// Ground reaction load factor n_ground = F_v,max / W, with W the static weight on the gear
    /// (both masses): 14 CFR 23.473(e).
    pub ground_load_factor: Real,
    /// Limit inertia load factor at the centre of gravity, n_ground + L (lift / weight).
    pub inertia_load_factor: Real,
    /// Bump (cable) crossings, if the tire met one: the largest ground-force increment and the
    /// stroke at the first.
    pub crossing: Option<Crossing>,
    /// The band-pass valve's record, for a gear with one.
    pub valve: Option<ValveRecord>,
    /// The active control's record, for a gear with one.
    pub control: Option<ControlRecord>,
    /// Energy absorbed by the strut in compression / (peak strut force x max stroke).
    pub strut_efficiency: Real,
    /// Relative residual of the energy balance at the end of the case.
    pub energy_error: Real,
    /// State at first breakout, if the strut broke out.
    pub breakout: Option<Breakout>,
    /// Time of wheel spin-up, s, if it happened.
    pub time_spin_up_s: Option<Real>,
    /// Number of tire contacts (1 + bounces).
    pub impacts: u32,
    /// Time at which the case ended, s.
    pub end_time_s: Real,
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
    /// The history at the times asked for (`solver::simulate_sampled`, `Engine::run_sampled`),
    /// one row per time; empty unless asked for.
    pub samples: Vec<HistoryRow>,
}

/// One per-case metric (docs/reference.md, Outputs), declared once: its name (the column of
/// `cases.parquet`, the key of `case --json`), its unit and how an `Outcome` gives it.
#[derive(Clone, Copy, Debug)]
pub struct Metric {
    /// Name.
    pub name: &'static str,
    /// Unit, in the vocabulary of the gear files' values (`gear::unit_in_si` reads it): "1"
    /// for a ratio or a count, "gn" for standard gravity.
    pub unit: &'static str,
    /// Its value, where the case has one.
    value: fn(&Outcome) -> Option<Real>,
    /// Whether it is null where the status has no values or it is not finite (all but the end
    /// time, which every case has).
    gated: bool,
}

const fn metric(name: &'static str, unit: &'static str, value: fn(&Outcome) -> Option<Real>) -> Metric {
    Metric { name, unit, value, gated: true }
}

/// The per-case metrics, in output order.
pub const METRICS: [Metric; 40] = [
    metric("peak_ground_force_n", "N", |o| Some(o.peaks.peak_ground_force_n)),
    metric("time_peak_ground_force_s", "s", |o| Some(o.peaks.time_peak_ground_force_s)),
    metric("ground_load_factor", "1", |o| Some(o.ground_load_factor)),
    metric("inertia_load_factor", "1", |o| Some(o.inertia_load_factor)),
    metric("peak_strut_force_n", "N", |o| Some(o.peaks.peak_strut_force_n)),
    metric("time_peak_strut_force_s", "s", |o| Some(o.peaks.time_peak_strut_force_s)),
    metric("peak_upper_accel_g", "gn", |o| Some(o.peaks.peak_upper_accel_g)),
    metric("time_peak_upper_accel_s", "s", |o| Some(o.peaks.time_peak_upper_accel_s)),
    metric("peak_lower_accel_g", "gn", |o| Some(o.peaks.peak_lower_accel_g)),
    metric("time_peak_lower_accel_s", "s", |o| Some(o.peaks.time_peak_lower_accel_s)),
    metric("max_stroke_m", "m", |o| Some(o.peaks.max_stroke_m)),
    metric("time_max_stroke_s", "s", |o| Some(o.peaks.time_max_stroke_s)),
    metric("max_tire_deflection_m", "m", |o| Some(o.peaks.max_tire_deflection_m)),
    metric("max_stroke_rate_mps", "m/s", |o| Some(o.peaks.max_stroke_rate_mps)),
    metric("max_upper_displacement_m", "m", |o| Some(o.peaks.max_upper_displacement_m)),
    metric("peak_drag_force_n", "N", |o| Some(o.peaks.peak_drag_force_n)),
    metric("strut_efficiency", "1", |o| Some(o.strut_efficiency)),
    metric("energy_error", "1", |o| Some(o.energy_error)),
    metric("time_breakout_s", "s", |o| o.breakout.map(|b| b.time_s)),
    metric("time_spin_up_s", "s", |o| o.time_spin_up_s),
    // Ground inputs: arresting cables and runway bumps.
    metric("cable_crossing_load_increment_n", "N", |o| o.crossing.map(|c| c.load_increment_n)),
    metric("cable_crossing_stroke_m", "m", |o| o.crossing.map(|c| c.stroke_m)),
    metric("time_cable_crossing_s", "s", |o| o.crossing.map(|c| c.time_s)),
    Metric { gated: false, ..metric("end_time_s", "s", |o| Some(o.end_time_s)) },
    // TN D-8080 airframe and spin-up outputs.
    metric("peak_spring_back_force_n", "N", |o| Some(o.peaks.peak_spring_back_force_n)),
    metric("peak_wing_force_n", "N", |o| Some(o.peaks.peak_wing_force_n)),
    // The dynamic chamber, the airframe side of a crossing, and Bendix's band-pass valve.
    metric("max_dynamic_pressure_pa", "Pa", |o| Some(o.peaks.max_dynamic_pressure_pa)),
    metric("time_max_dynamic_pressure_s", "s", |o| Some(o.peaks.time_max_dynamic_pressure_s)),
    metric("cable_crossing_strut_increment_n", "N", |o| o.crossing.map(|c| c.strut_increment_n)),
    metric("max_pressure_rise_pa", "Pa", |o| o.crossing.map(|c| c.pressure_rise_pa)),
    metric("max_valve_lift_m", "m", |o| o.valve.map(|_| o.peaks.max_valve_lift_m)),
    metric("valve_open_time_s", "s", |o| o.valve.map(|v| v.open_time_s)),
    metric("valve_openings", "1", |o| o.valve.map(|v| v.openings as Real)),
    metric("valve_reversals", "1", |o| o.valve.map(|v| v.reversals as Real)),
    // TN D-8080's active control: flows as the TN prints them (bleed negative), in L/min.
    metric("time_control_start_s", "s", |o| o.control.and_then(|c| c.time_start_s)),
    metric("peak_bleed_flow_lpm", "L/min", |o| {
        o.control.map(|c| c.peak_bleed_flow_m3_s * super::landing::LPM_PER_M3_S)
    }),
    metric("time_peak_bleed_flow_s", "s", |o| o.control.map(|c| c.time_peak_bleed_flow_s)),
    metric("peak_injection_flow_lpm", "L/min", |o| {
        o.control.map(|c| c.peak_injection_flow_m3_s * super::landing::LPM_PER_M3_S)
    }),
    metric("time_peak_injection_flow_s", "s", |o| o.control.map(|c| c.time_peak_injection_flow_s)),
    metric("control_volume_l", "L", |o| o.control.map(|c| c.control_volume_m3 * 1e3)),
];

/// The unit of the metric `name`, if it is one of `METRICS`.
pub fn metric_unit(name: &str) -> Option<&'static str> {
    METRICS.iter().find(|m| m.name == name).map(|m| m.unit)
}

impl Outcome {
    /// The per-case metrics (`METRICS`), in output order; `None` where the case has no value, or
    /// the status says the case could not be computed.
    pub fn metrics(&self) -> Vec<(&'static str, Option<Real>)> {
        let ok = self.status.has_values();
        METRICS
            .iter()
            .map(|m| {
                let v = (m.value)(self);
                (m.name, if m.gated { v.filter(|x| ok && x.is_finite()) } else { v })
            })
            .collect()
    }
}

/// The load factors of a landing whose largest ground force is `peak_ground_force_n`:
/// (n_ground, n_inertia) with n_ground = F_v,max / W and n_inertia = n_ground + L, for a rigid
/// airplane with constant lift (from 14 CFR 23.473(d), (e)).
pub fn load_factors(gear: &GearParams, landing: &LandingConditions, peak_ground_force_n: Real) -> (Real, Real) {
    let weight_n = (gear.mass.upper_kg + gear.mass.lower_kg) * G;
    let n_ground = peak_ground_force_n / weight_n;
    (n_ground, n_ground + landing.lift_factor)
}

#[cfg(test)]
mod tests {
    use super::METRICS;

    /// Every metric's unit is the one its name ends in (the naming rule of docs/reference.md: `_n` N, `_s`
    /// s, `_mps` m/s, `_g` gn (standard gravity), `_m` m, `_pa` Pa, `_lpm` L/min, `_l` L, else a ratio or a count), and no name is declared twice.
    #[test]
    fn metric_names_end_in_their_units() {
        let suffixes = [
            ("_mps", "m/s"),
            ("_n", "N"),
            ("_s", "s"),
            ("_g", "gn"),
            ("_m", "m"),
            ("_pa", "Pa"),
            ("_lpm", "L/min"),
            ("_l", "L"),
        ];
        for (i, m) in METRICS.iter().enumerate() {
            let by_name = suffixes.iter().find(|(s, _)| m.name.ends_with(s)).map_or("1", |(_, u)| u);
            assert_eq!(m.unit, by_name, "{}", m.name);
            assert!(METRICS[..i].iter().all(|o| o.name != m.name), "{} twice", m.name);
        }
    }
}
