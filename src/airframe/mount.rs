//! One gear on the airframe: where its axle is, how its strut and wheel are oriented, and the
//! forces of its strut and tire at one instant. The force laws are the single gear's own
//! (`model::strut`, `model::tire`, `model::forces`); this file only places them in body axes.

use nalgebra::Vector3;

use super::file::{Cornering, Mount};
use crate::model::active_control::{self, ControlMode};
use crate::model::brake;
use crate::model::forces::{sliding_force_n, static_friction_n};
use crate::model::ground::{self, GroundParams};
use crate::model::params::GearParams;
use crate::model::state::Phase;
use crate::model::strut;
use crate::model::tire::{self, TireMemory};

/// A gear's constants in the body's axes (from the body's c.g.).
#[derive(Clone, Debug)]
pub struct GearMount {
    /// The gear's name.
    pub name: String,
    /// The gear file's parameters.
    pub gear: GearParams,
    /// Axle at full extension from the body's c.g., body axes, m.
    pub axle_b: Vector3<f64>,
    /// Unit vector along the strut from its top to the axle, body axes. The gear file's
    /// `strut.inclination` tilts it in the x-z plane, positive with the axle ahead of the top
    /// (the single gear's sign, so that its normal force is the same).
    pub axis_b: Vector3<f64>,
    /// Unit vector across the strut in the body's x-z plane, forward: a compliant gear's axle
    /// deflects along minus it (aft), body axes.
    pub forward_b: Vector3<f64>,
    /// The wheel's axle (spin axis), pointing to the wheel's left, body axes: forward rolling is
    /// a positive spin.
    pub spin_axis_b: Vector3<f64>,
    /// The wheel's heading, body axes.
    pub heading_b: Vector3<f64>,
    /// Unsprung mass, kg.
    pub m2: f64,
    /// The side-force law.
    pub cornering: Cornering,
    /// Friction limit on the runway.
    pub friction: f64,
}

impl GearMount {
    /// The mount of `m`, whose axle is at `axle_b` from the body's c.g.
    pub fn new(m: &Mount, axle_b: Vector3<f64>) -> Self {
        let phi = m.gear.strut.inclination_rad;
        let (toe, camber) = (m.toe_rad, m.camber_rad);
        let heading_b = Vector3::new(toe.cos(), toe.sin(), 0.0);
        let left = Vector3::new(toe.sin(), -toe.cos(), 0.0);
        // Camber turns the axle about the heading: the top of the wheel to the right for a
        // positive angle tilts the left-pointing axle downwards.
        let spin_axis_b = left * camber.cos() + heading_b.cross(&left) * camber.sin();
        GearMount {
            name: m.name.clone(),
            gear: m.gear,
            axle_b,
            axis_b: Vector3::new(phi.sin(), 0.0, phi.cos()),
            forward_b: Vector3::new(phi.cos(), 0.0, -phi.sin()),
            spin_axis_b,
            heading_b,
            m2: m.gear.mass.lower_kg,
            cornering: m.cornering,
            friction: m.friction,
        }
    }

    /// Free radius of the tire (half its diameter), m: the tire touches when the axle is this high.
    pub fn free_radius_m(&self) -> f64 {
        0.5 * self.gear.tire.diameter_m
    }

    /// The axle at stroke `s`, from the body's c.g., body axes.
    pub fn axle_at(&self, s_m: f64) -> Vector3<f64> {
        self.axle_b - s_m * self.axis_b
    }

    /// The strut's force without the bearings' friction (`model::forces::sliding_force_n`), with
    /// the air force of the gas law at the stroke (the single gear integrates its pressure ratio
    /// instead; the two agree to the tolerance).
    pub fn core_force_n(&self, s_m: f64, sdot_mps: f64, slip_dir: f64) -> f64 {
        let p = &self.gear.strut;
        let (hydraulic, air) = (strut::hydraulic_force_n(p, s_m, sdot_mps), strut::air_force_n(p, s_m));
        sliding_force_n(&self.gear, hydraulic, air, s_m, sdot_mps, slip_dir)
    }

    /// The strut's force without the bearings' friction with its active control
    /// (`model::active_control`), at the air pressure ratio `q_air` that the control volume
    /// gives (`controlled_air_ratio`, C1): the metering orifice at the temporary velocity that
    /// the control's flow makes (C2), the port of the control's side open at its spool; and the
    /// control flow into the strut, m^3/s. The single gear's `forces::controlled_orifice_force_n`
    /// and its snubber.
    pub fn controlled_core_force_n(
        &self,
        s_m: f64,
        sdot_mps: f64,
        slip_dir: f64,
        control: &ControlState,
        q_air: f64,
    ) -> (f64, f64) {
        let p = &self.gear.strut;
        let ac = self.gear.strut.active_control.as_ref().expect("a controlled strut");
        let area = active_control::port_area_m2(ac, control.side, control.spool);
        let air_pa = p.air_pressure_abs_pa * q_air;
        let cf = active_control::control_flow(p, ac, control.side, area, s_m, sdot_mps, air_pa);
        let orifice_n = strut::metering_force_n(p, s_m, cf.orifice_rate_mps);
        let hydraulic_n = match &p.snubber {
            Some(sn) => orifice_n + strut::snubber_force_n(p, sn, sdot_mps),
            None => orifice_n,
        };
        let air_n = strut::air_force_at_ratio_n(p, q_air);
        (sliding_force_n(&self.gear, hydraulic_n, air_n, s_m, sdot_mps, slip_dir), cf.flow_m3_s)
    }

    /// The air pressure ratio at stroke `s` with the control volume `v_c_m3` in the strut (C1).
    pub fn controlled_air_ratio(&self, s_m: f64, v_c_m3: f64) -> f64 {
        active_control::air_pressure_ratio(&self.gear.strut, s_m, v_c_m3)
    }

    /// The bearings' friction factor k(s): friction = k |F_N| (NACA Report 1154 eq. 4).
    pub fn bearing_factor(&self, s_m: f64) -> f64 {
        let p = &self.gear.strut;
        strut::bearing_friction_factor(p, s_m, p.upper_bearing_friction, p.lower_bearing_friction)
    }

    /// What static friction holds at stroke `s` with the normal force `n` (the single gear's band).
    pub fn static_band_n(&self, s_m: f64, normal_n: f64) -> f64 {
        static_friction_n(&self.gear, s_m, normal_n)
    }

    /// Air force at stroke `s`, N.
    pub fn air_force_n(&self, s_m: f64) -> f64 {
        strut::air_force_n(&self.gear.strut, s_m)
    }

    /// The vertical tire force at deflection `delta`, with the tire's memory.
    pub fn tire_force_n(&self, delta_m: f64, memory: &TireMemory) -> f64 {
        tire::tire_force_n(&self.gear.tire, delta_m, memory)
    }

    /// The tire on the runway (the airplane file's `[runway]`, read with this gear's tire into
    /// its `ground`): the deflection under the axle at `axle_e` (earth axes) and its rate at
    /// `axle_vel_e`, and the vertical force. As the single gear's `forces::ground_contact`: the
    /// elevation adds to the deflection, a footprint's deflection is its deepest spring's and its
    /// force the springs' weighted sum, and the force stays vertical. `deck_x_m` is the axle's
    /// runway position; `v_mps` the touchdown speed that gives a wave its wavelength.
    pub fn tire_on_runway(
        &self,
        axle_e: &Vector3<f64>,
        axle_vel_e: &Vector3<f64>,
        deck_x_m: f64,
        v_mps: f64,
        memory: &TireMemory,
    ) -> (f64, f64, f64) {
        let g = &self.gear.ground;
        let base = axle_e.z + self.free_radius_m();
        if !has_profile(g) {
            return (base, axle_vel_e.z, self.tire_force_n(base, memory));
        }
        let (h, slope) = ground::elevation_m(g, v_mps, true, 0.0, deck_x_m);
        let mut delta = base + h;
        let mut rate = axle_vel_e.z + slope * axle_vel_e.x;
        let f_centre = self.tire_force_n(delta, memory);
        if g.footprint_half_length_m <= 0.0 {
            return (delta, rate, f_centre);
        }
        let (offsets, weights) = (ground::spring_offsets_m(g), ground::spring_weights(g));
        let mut force = weights[1] * f_centre;
        for i in [0, 2] {
            let (h, slope) = ground::elevation_m(g, v_mps, true, 0.0, deck_x_m + offsets[i]);
            let di = base + h;
            force += weights[i] * self.tire_force_n(di, memory);
            if di > delta {
                delta = di;
                rate = axle_vel_e.z + slope * axle_vel_e.x;
            }
        }
        (delta, rate, force)
    }

    /// The distance the axle at runway position `deck_x_m` rolls forward before a footprint
    /// spring reaches the start or end of a bump or a point of its contour table (infinite if
    /// none): steps end there, as the single gear's do, so that none skips a cable.
    pub fn distance_to_edge_m(&self, deck_x_m: f64, v_mps: f64) -> f64 {
        let g = GroundParams { roll_distance_m: None, ..self.gear.ground };
        if g.bump_len == 0 || v_mps <= 0.0 {
            return f64::INFINITY;
        }
        let tau = (deck_x_m - g.touchdown_position_m) / v_mps;
        (ground::next_edge_s(&g, v_mps, true, 0.0, tau) - tau) * v_mps
    }
}

/// Whether the runway under a gear has a profile (bumps or waves).
pub fn has_profile(g: &GroundParams) -> bool {
    g.bump_len > 0 || g.wave_len > 0
}

/// What an active control's strut holds at an instant: its state variables and the spool's
/// side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlState {
    /// The cumulative control volume V_c, m^3 (negative: bled out).
    pub volume_m3: f64,
    /// The spool's position (+1 the bleed port fully open, -1 the injection port).
    pub spool: f64,
    /// The spool's side: +1 the accumulator's port, -1 the reservoir's.
    pub side: f64,
}

/// The discrete state of one gear, changed only at events.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GearDiscrete {
    /// Locked or telescoping (the single gear's phases).
    pub phase: Phase,
    /// The tire's hysteresis memory.
    pub tire_memory: TireMemory,
    /// The wheel has reached rolling speed.
    pub spun_up: bool,
    /// The tire is on the ground.
    pub in_contact: bool,
    /// What the active control does (passive without one; the single gear's
    /// `state::Discrete::control`).
    pub control: ControlMode,
    /// The side of the control's spool: +1 bleed, -1 inject; switched where the spool crosses
    /// its centre.
    pub spool_side: f64,
    /// The spool rests on its stop at full opening of its side's port.
    pub spool_at_stop: bool,
}

impl GearDiscrete {
    /// A gear locked at full extension with the tire's memory empty, its control passive.
    pub fn extended(spun_up: bool, in_contact: bool) -> Self {
        GearDiscrete {
            phase: Phase::Locked { stroke_m: 0.0 },
            tire_memory: TireMemory::NONE,
            spun_up,
            in_contact,
            control: ControlMode::Passive,
            spool_side: 1.0,
            spool_at_stop: false,
        }
    }
}

/// The horizontal ground force of a tire on the runway, in its heading and lateral directions
/// (drag rearward positive, side force to the right positive), N.
///
/// Before spin-up the tire skids: friction x the vertical force against the contact point's
/// sliding velocity (the single gear's skid drag, now with a lateral part). The skid ends at the
/// spin-up event, before the longitudinal slip reaches 0; a trial step past it meets the drag
/// continued with its rearward sense, as the single gear's, not a jump (a step that cannot cross
/// a jump is never accepted). After it the wheel
/// rolls free (no drag, as the single gear's without fore-aft compliance) and the side force is
/// the cornering stiffness times the slip angle, limited by friction x the vertical force. A
/// braked wheel's drag after spin-up is its slip curve's, mu(xi) F_V at the slip ratio xi of
/// `slip_ratio` (`model::brake`), and the side force has what friction leaves beside it.
pub fn horizontal_force_n(
    m: &GearMount,
    spun_up: bool,
    fv: f64,
    slip_long_mps: f64,
    slip_lat_mps: f64,
    rolling_speed_mps: f64,
) -> (f64, f64) {
    if fv <= 0.0 {
        return (0.0, 0.0);
    }
    let mut limit = m.friction * fv;
    let mut drag = 0.0;
    if let (Some(b), true) = (&m.gear.brake, spun_up) {
        drag = brake::friction(b, slip_ratio(slip_long_mps, rolling_speed_mps)) * fv;
        limit = (limit * limit - drag * drag).max(0.0).sqrt();
    }
    if !spun_up {
        let speed = slip_long_mps.hypot(slip_lat_mps);
        if speed == 0.0 {
            return (0.0, 0.0);
        }
        return (limit * slip_long_mps.abs() / speed, -limit * slip_lat_mps / speed);
    }
    // The slip angle from the lateral velocity over the rolling speed (held above 1 mm/s, where
    // a wheel at rest has no angle to speak of).
    let alpha = slip_lat_mps.atan2(rolling_speed_mps.abs().max(1e-3));
    let c = match m.cornering {
        Cornering::PerLoad(k) => k * fv,
        Cornering::Absolute(k) => k,
    };
    (drag, (-c * alpha).clamp(-limit, limit))
}

/// A wheel's slip ratio from its contact point's forward sliding speed and its axle's forward
/// speed, 1 - omega r / V (`model::brake::slip_ratio`): 0 for an axle at rest.
pub fn slip_ratio(slip_long_mps: f64, rolling_speed_mps: f64) -> f64 {
    if rolling_speed_mps > 0.0 { slip_long_mps / rolling_speed_mps } else { 0.0 }
}

/// The brake torque on a gear's wheel at time `t_s` (`model::brake::torque_n_m`), N m: none
/// without a brake, before spin-up (touchdown protection) or without a forward speed.
pub fn brake_torque_n_m(m: &GearMount, spun_up: bool, t_s: f64, slip_long_mps: f64, rolling_speed_mps: f64) -> f64 {
    match (&m.gear.brake, spun_up && rolling_speed_mps > 0.0) {
        (Some(b), true) => brake::torque_n_m(b, t_s, slip_ratio(slip_long_mps, rolling_speed_mps)),
        _ => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn skid_opposes_the_slip_and_cornering_is_limited() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("campaigns/airplanes/tnd8080.toml");
        let a = super::super::load_airplane(&path).unwrap();
        let m = GearMount::new(&a.mounts[1], Vector3::zeros());
        // Skidding forward and to the right: friction x load back and to the left.
        let (drag, side) = horizontal_force_n(&m, false, 1000.0, 3.0, 4.0, 45.0);
        assert!((drag - 0.8 * 1000.0 * 0.6).abs() < 1e-9 && (side + 0.8 * 1000.0 * 0.8).abs() < 1e-9);
        // Rolling with a small slip angle: cornering stiffness x angle, against the slip.
        let (drag, side) = horizontal_force_n(&m, true, 1000.0, 0.0, 0.45, 45.0);
        assert_eq!(drag, 0.0);
        assert!((side + 6.0 * 1000.0 * (0.01f64).atan()).abs() < 1e-9);
        // A large one: the friction limit.
        assert_eq!(horizontal_force_n(&m, true, 1000.0, 0.0, 45.0, 45.0).1, -800.0);
        assert_eq!(horizontal_force_n(&m, true, 0.0, 0.0, 45.0, 45.0), (0.0, 0.0));
    }

    #[test]
    fn camber_tilts_the_axle_about_the_heading() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("campaigns/airplanes/tnd8080.toml");
        let a = super::super::load_airplane(&path).unwrap();
        let mut mount = a.mounts[2].clone();
        mount.camber_rad = 0.1;
        let m = GearMount::new(&mount, Vector3::zeros());
        assert!((m.spin_axis_b - Vector3::new(0.0, -(0.1f64).cos(), -(0.1f64).sin())).norm() < 1e-15);
        assert!(m.spin_axis_b.dot(&m.heading_b).abs() < 1e-15);
    }
}
