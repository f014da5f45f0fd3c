//! Event functions of a landing: the switches of the model, located inside a step as sign
//! changes of these functions on the dense output.
//!
//! Mode switches (breakout, sticking, top-out, spin-up) change the equations and are handled by
//! the driver's actions. Kinks (tire contact, tire regime breaks, end-stop contact) are located
//! too, so that no step straddles them; the orifice switch between compression and extension
//! C_d is smooth to first order (F_h ~ sdot^2) and coincides with the stroke-rate event.

use super::Real;

use super::G;
use super::model::active_control::{self, ControlInstant};
use super::model::band_pass;
use super::model::forces::{
    CaseConstants, Forces, bending_force_n, evaluate, fore_aft_loads, ground_contact, locked_strut_force_n,
    static_friction_n, valve_state,
};
use super::model::params::{ActiveControl, GearParams, MAX_TIRE_SEGMENTS};
use super::model::state::{Discrete, Phase, ix, opt};
use super::model::strut;

/// Number of event functions.
pub const N_EVENTS: usize = 23 + MAX_TIRE_SEGMENTS;

/// Which sign change of an event function counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// From negative to non-negative.
    Rising,
    /// From positive to non-positive.
    Falling,
    /// Either.
    Both,
}

/// The event functions.
pub mod ev {
    crate::model::named_indices! {
        /// Tire deflection (z2 + h): touchdown (rising) and lift-off (falling).
        pub const CONTACT: usize = 0;
        /// Tire deflection rate falling through 0 at or beyond the hysteresis memory: a new largest
        /// tire deflection (armed for a hysteretic tire only).
        pub const TIRE_PEAK: usize = 1;
        /// Upper-mass velocity falling through 0 for the first time: the upper mass has passed its
        /// lowest point.
        pub const UPPER_LOWEST: usize = 2;
        /// Upper-mass velocity rising through 0: top of the rebound.
        pub const UPPER_HIGHEST: usize = 3;
        /// Wheel peripheral speed reaching the forward speed: spin-up.
        pub const SPIN_UP: usize = 4;
        /// Stroke rate through 0 against the sliding direction: stick or reverse.
        pub const STROKE_REVERSAL: usize = 5;
        /// Stroke falling through 0: top-out.
        pub const TOP_OUT: usize = 6;
        /// Stroke through the maximum stroke: end stop.
        pub const END_STOP: usize = 7;
        /// Air volume ratio falling through its minimum.
        pub const AIR_EXHAUSTED: usize = 8;
        /// Locked strut: required force exceeds what air and static friction hold (compression).
        pub const BREAKOUT_COMPRESSION: usize = 9;
        /// Locked strut at a stroke: required force below air less static friction (extension).
        pub const BREAKOUT_EXTENSION: usize = 10;
        /// Tire deflection rising through the largest so far: a hysteretic tire leaves its unloading
        /// curve for the loading curve, a kink in the ground force.
        pub const TIRE_MEMORY: usize = 11;
        /// Tire kinks: the start of the first segment's force, then the regime breaks.
        pub const TIRE_KINK: usize = 12;
        /// Stroke rising through Bendix's s_b while the bumps are not yet placed: they are laid
        /// under the footprint (Bendix SN-64-1's placement).
        pub const BUMP_MET: usize = 12 + super::MAX_TIRE_SEGMENTS;
        /// Band-pass valve on its seat: the net opening force on the plunger rising through 0.
        pub const VALVE_OPEN: usize = 13 + super::MAX_TIRE_SEGMENTS;
        /// Band-pass valve lifted: the plunger's lift falling through 0, onto its seat.
        pub const VALVE_SEAT: usize = 14 + super::MAX_TIRE_SEGMENTS;
        /// Band-pass valve lifted: the lift rate falling through 0, a largest lift (the valve
        /// reverses; counted as the instability indicator).
        pub const VALVE_TURN: usize = 15 + super::MAX_TIRE_SEGMENTS;
        /// Band-pass strut: the dynamic chamber's pressure through the air pressure, where the
        /// metering orifice's flow reverses and the relief valve opens or shuts (a kink).
        pub const VALVE_RELIEF: usize = 16 + super::MAX_TIRE_SEGMENTS;
        /// F4H-1 high-pressure chamber: the tube reaching the piston, or the oil pushing it
        /// ahead of the tube (where the piston's driver changes, a kink).
        pub const HP_CONTACT: usize = 17 + super::MAX_TIRE_SEGMENTS;
        /// The dynamic pressure through the high-pressure chamber's precharge: below the tube's
        /// reach, the piston leaves or meets its stop.
        pub const HP_STOP: usize = 18 + super::MAX_TIRE_SEGMENTS;
        /// Active control, by its mode: passive, the sensed wing force rising through the limit's
        /// upper bound (the control starts); impact, the upper mass's momentum falling to the
        /// designed impulse (the ramp starts); the ramp, its time running out (the roll-out limit).
        pub const CONTROL_MODE: usize = 19 + super::MAX_TIRE_SEGMENTS;
        /// Active control: the spool through its centre, where the valve changes its port (low
        /// to high pressure, or back).
        pub const CONTROL_SIDE: usize = 20 + super::MAX_TIRE_SEGMENTS;
        /// Active control: the sensed force through an edge of the band, a kink of the spool
        /// rate (`active_control::dead_band_n`).
        pub const CONTROL_BAND: usize = 21 + super::MAX_TIRE_SEGMENTS;
        /// Active control: the spool reaching its stop at full opening, or on the stop, the
        /// command turning back from it.
        pub const SPOOL_STOP: usize = 22 + super::MAX_TIRE_SEGMENTS;
    }
}

/// Direction of each event.
pub const DIRECTIONS: [Direction; N_EVENTS] = {
    let mut d = [Direction::Both; N_EVENTS];
    d[ev::TIRE_PEAK] = Direction::Falling;
    d[ev::UPPER_LOWEST] = Direction::Falling;
    d[ev::UPPER_HIGHEST] = Direction::Rising;
    d[ev::SPIN_UP] = Direction::Rising;
    d[ev::STROKE_REVERSAL] = Direction::Falling;
    d[ev::TOP_OUT] = Direction::Falling;
    d[ev::TIRE_MEMORY] = Direction::Rising;
    d[ev::AIR_EXHAUSTED] = Direction::Falling;
    d[ev::BREAKOUT_COMPRESSION] = Direction::Rising;
    d[ev::BREAKOUT_EXTENSION] = Direction::Rising;
    d[ev::BUMP_MET] = Direction::Rising;
    d[ev::VALVE_OPEN] = Direction::Rising;
    d[ev::VALVE_SEAT] = Direction::Falling;
    d[ev::VALVE_TURN] = Direction::Falling;
    d[ev::CONTROL_MODE] = Direction::Rising;
    d[ev::CONTROL_SIDE] = Direction::Falling;
    d[ev::SPOOL_STOP] = Direction::Rising;
    d
};

/// Whether `g0 -> g1` is a crossing in direction `dir`.
pub fn crossed(dir: Direction, g0: Real, g1: Real) -> bool {
    let rising = g0 < 0.0 && g1 >= 0.0;
    let falling = g0 > 0.0 && g1 <= 0.0;
    match dir {
        Direction::Rising => rising,
        Direction::Falling => falling,
        Direction::Both => rising || falling,
    }
}

/// Values of all event functions; an inactive event reads 1 and never crosses.
pub fn event_values<const N: usize>(
    gear: &GearParams,
    c: &CaseConstants,
    d: &Discrete,
    y: &[Real; N],
    f: &Forces,
) -> [Real; N_EVENTS] {
    let p = &gear.strut;
    let mut g = [1.0; N_EVENTS];
    g[ev::CONTACT] = f.tire_deflection_m;
    // Only a peak beyond the memory changes it: below it (the unloading curve, reached back
    // through TIRE_MEMORY) a peak would cut a step for nothing.
    if f.tire_deflection_m > 0.0
        && f.tire_deflection_m >= d.tire_memory.deflection_m
        && super::model::tire::is_hysteretic(&gear.tire)
    {
        g[ev::TIRE_PEAK] = f.tire_deflection_rate_mps;
    }
    // With a wing mode the airframe's rebound is the fuselage's, not the wing mass's.
    let v_upper = if gear.wing.is_some() { opt(y, ix::VF) } else { y[ix::V1] };
    // The first lowest point is the one that counts (it arms the rebound's end).
    if !d.passed_lowest {
        g[ev::UPPER_LOWEST] = v_upper;
    }
    g[ev::UPPER_HIGHEST] = v_upper;
    if !d.spun_up && c.forward_speed_mps > 0.0 {
        // The wheel spins up to the axle's ground speed, V - x' with fore-aft compliance.
        let v_hub = c.forward_speed_mps - opt(y, ix::VX);
        g[ev::SPIN_UP] = (y[ix::OMEGA] * gear.tire.rolling_radius_m - v_hub) / c.forward_speed_mps;
    }
    match d.phase {
        Phase::Free { slip_dir } => {
            g[ev::STROKE_REVERSAL] = slip_dir * f.stroke_rate_mps;
            // Armed in either sliding direction: a reversal missed inside a step (the stroke rate
            // back through 0 within the step after the last one, as a wing mode can make it) must
            // not let the strut extend beyond top-out.
            g[ev::TOP_OUT] = f.stroke_m;
            g[ev::END_STOP] = f.stroke_m - p.max_stroke_m;
            let volume_ratio = match p.active_control {
                None => strut::air_volume_ratio(p, f.stroke_m),
                Some(_) => active_control::air_volume_ratio(p, f.stroke_m, opt(y, ix::CONTROL_VOLUME)),
            };
            g[ev::AIR_EXHAUSTED] = volume_ratio - strut::MIN_AIR_VOLUME_RATIO;
        }
        Phase::Locked { stroke_m } => {
            let scale = (c.m1 + c.m2) * G;
            let band = static_friction_n(gear, stroke_m, f.normal_force_n);
            g[ev::BREAKOUT_COMPRESSION] = (f.strut_force_n - f.air_force_n - band) / scale;
            if stroke_m > 0.0 {
                g[ev::BREAKOUT_EXTENSION] = (f.air_force_n - band - f.strut_force_n) / scale;
            }
        }
    }
    if d.tire_memory.deflection_m > 0.0 && super::model::tire::is_hysteretic(&gear.tire) {
        g[ev::TIRE_MEMORY] = f.tire_deflection_m - d.tire_memory.deflection_m;
    }
    for (i, zk) in super::model::tire::kinks_m(&gear.tire).iter().enumerate() {
        if let Some(zk) = zk {
            g[ev::TIRE_KINK + i] = f.tire_deflection_m - zk;
        }
    }
    let ground = &gear.ground;
    if let Some(s_b) = ground.met_at_stroke_m {
        if !d.bumps_placed && !ground.is_flat(c.forward_speed_mps) {
            g[ev::BUMP_MET] = f.stroke_m - s_b;
        }
    }
    if let Some(bp) = &p.band_pass {
        let x = valve_state(y);
        if d.valve_seated && !bp.locked {
            g[ev::VALVE_OPEN] = band_pass::opening_force_n(bp, &[x[0], x[1], 0.0, 0.0], f.a1_mps2 - G) / bp.preload_n;
        } else {
            g[ev::VALVE_SEAT] = x[2];
            g[ev::VALVE_TURN] = x[3];
        }
        g[ev::VALVE_RELIEF] = x[0];
    }
    if let Some(hp) = &p.hp_chamber {
        let p1_abs = f.dynamic_pressure_pa + p.atmospheric_pressure_pa;
        let x_tube = f.stroke_m - hp.contact_stroke_m;
        g[ev::HP_CONTACT] = x_tube - band_pass::hp_oil_position_m(hp, p1_abs, d.hp_pushed);
        // Armed whatever the tube does (a function armed by the continuous state would cross from
        // its idle 1 and fire where nothing happens); with the tube on the piston it only cuts a
        // step.
        if !hp.blocked {
            g[ev::HP_STOP] = (p1_abs - hp.precharge_abs_pa) / hp.precharge_abs_pa;
        }
    }
    if let Some(ac) = &p.active_control {
        control_events(gear, ac, d, y, f, &mut g);
    }
    g
}

/// The active control's event functions (`ev::CONTROL_MODE` on, in
/// `active_control::event_functions`' order), with the upper mass's momentum at the interface.
fn control_events<const N: usize>(
    gear: &GearParams,
    ac: &ActiveControl,
    d: &Discrete,
    y: &[Real; N],
    f: &Forces,
    g: &mut [Real; N_EVENTS],
) {
    let at = ControlInstant {
        sensed_n: opt(y, ix::SENSOR),
        spool: opt(y, ix::SPOOL),
        spool_command_per_s: f.spool_command_per_s,
        limit_n: f.control_limit_n,
        tolerance_n: f.control_tolerance_n,
        momentum_n_s: gear.mass.upper_kg * y[ix::V1],
        ramp_fraction: f.control_ramp_fraction,
    };
    let values = active_control::event_functions(ac, d.control, d.spool_side, d.spool_at_stop, &at);
    g[ev::CONTROL_MODE..ev::CONTROL_MODE + active_control::N_EVENTS].copy_from_slice(&values);
}

/// The forces that `event_values` reads, and only those: the kinematics and the tire's
/// deflection, and for a locked strut the lock's force, its air force and the normal force. They
/// are `forces::evaluate`'s expressions, so the event functions take the same values, bit for
/// bit; the free strut's hydraulic and air forces, its friction solve and the tire force, which
/// no event function reads, are left out of the root finder's iterations. A band-pass valve's
/// opening force reads the cylinder's acceleration, and the active control's spool command the
/// stroke's, so their gears take every force.
pub fn event_forces<const N: usize>(
    gear: &GearParams,
    c: &CaseConstants,
    d: &Discrete,
    t_s: Real,
    y: &[Real; N],
) -> Forces {
    if gear.strut.band_pass.is_some() || gear.strut.active_control.is_some() {
        return evaluate(gear, c, d, t_s, y);
    }
    let locked = matches!(d.phase, Phase::Locked { .. });
    let (delta, delta_rate, fv) = ground_contact(gear, c, d, t_s, y[ix::Z2], y[ix::V2], locked);
    let mut f = Forces {
        stroke_m: (y[ix::Z1] - y[ix::Z2]) / c.cos_phi,
        stroke_rate_mps: (y[ix::V1] - y[ix::V2]) / c.cos_phi,
        ground_force_n: fv,
        tire_deflection_m: delta,
        tire_deflection_rate_mps: delta_rate,
        ..Forces::default()
    };
    if let Phase::Locked { .. } = d.phase {
        let f_x = fore_aft_loads(gear, c, d, t_s, y, fv)[2];
        let b = fv * c.sin_phi - f_x * c.cos_phi - c.m2 * G * c.sin_phi;
        let f_b = gear.wing.map_or(0.0, |w| bending_force_n(&w, y));
        let (_, f_normal, f_req) = locked_strut_force_n(c, fv, b, f_b);
        f.air_force_n = strut::air_force_at_ratio_n(&gear.strut, y[ix::Q_AIR]);
        f.strut_force_n = f_req;
        f.normal_force_n = f_normal;
    }
    f
}

/// Whether a locked strut at the state's stroke would stay stuck: the force it must carry lies
/// within the air force plus or minus static friction (NACA Report 1154 eq. 11 generalized to any stroke).
pub fn would_stick(gear: &GearParams, c: &CaseConstants, d: &Discrete, f: &Forces) -> bool {
    let b = f.ground_force_n * c.sin_phi - f.fore_aft_force_n * c.cos_phi - c.m2 * G * c.sin_phi;
    let (_, f_normal, f_req) = locked_strut_force_n(c, f.ground_force_n, b, f.bending_force_n);
    let band = static_friction_n(gear, f.stroke_m, f_normal);
    let p = &gear.strut;
    let hp_n = p.hp_chamber.map_or(0.0, |hp| {
        let p1_abs = f.dynamic_pressure_pa + p.atmospheric_pressure_pa;
        band_pass::hp_piston(&hp, f.stroke_m, p1_abs, d.hp_pushed, d.hp_tube).tube_force_n
    });
    // With an active control the air law holds the control volume: the integrated air force.
    let air_n = if p.active_control.is_some() { f.air_force_n } else { strut::air_force_n(p, f.stroke_m) };
    band > 0.0 && (f_req - air_n - hp_n).abs() <= band
}
