//! The equations of motion: every force on the two masses and their accelerations, for a
//! telescoping or a locked strut. NACA Report 1154 eqs. (4)-(17), Wahi eqs. (1)-(10).

use super::Real;

use super::G;
use super::active_control;
use super::band_pass::{self, ValveDrive, ValveState};
use super::brake;
use super::ground;
use super::params::{BandPass, Brake, ForeAft, GearParams, LandingConditions, WingMode};
use super::state::{Discrete, Phase, ix, opt, set_opt};
use super::{strut, tire};

/// Case constants derived once from the gear and the landing conditions.
#[derive(Clone, Copy, Debug)]
pub struct CaseConstants {
    /// Mass on top of the strut, kg: the upper mass, or with a wing mode its wing mass.
    pub m1: Real,
    /// Lower mass, kg.
    pub m2: Real,
    /// Lift on `m1`, N: K_L x the weight of `m1` and `m2` (the whole weight without a wing mode).
    pub lift_n: Real,
    /// Fuselage mass, kg: the upper mass less the wing mass (0 without a wing mode).
    pub m_f: Real,
    /// Lift on the fuselage, K_L m_f g, N. Lift in proportion to weight leaves the wing
    /// undeflected in the flight before contact (an engine choice: the TN's lift split is lost).
    pub lift_f_n: Real,
    /// cos(phi).
    pub cos_phi: Real,
    /// sin(phi).
    pub sin_phi: Real,
    /// 1 / m2, and 1 / (m1 + m2 sin^2 phi), the free strut's upper-mass inertia without bearing
    /// friction: the accelerations end every evaluation's chain of dependent operations, where a
    /// division takes three times a multiplication.
    pub inv_m2: Real,
    /// See `inv_m2`.
    pub inv_free_mass: Real,
    /// Forward speed, m/s.
    pub forward_speed_mps: Real,
    /// Raw ground elevation under the tire at touchdown, m (`ground::datum_m`).
    pub ground_datum_m: Real,
}

impl CaseConstants {
    /// Derive the constants of one case.
    pub fn new(gear: &GearParams, landing: &LandingConditions) -> Self {
        let m2 = gear.mass.lower_kg;
        let sin_phi = gear.strut.inclination_rad.sin();
        let (m1, m_f) = match gear.wing {
            Some(w) => (w.mass_kg, gear.mass.upper_kg - w.mass_kg),
            None => (gear.mass.upper_kg, 0.0),
        };
        CaseConstants {
            m1,
            m2,
            lift_n: landing.lift_factor * (m1 + m2) * G,
            m_f,
            lift_f_n: landing.lift_factor * m_f * G,
            cos_phi: gear.strut.inclination_rad.cos(),
            sin_phi,
            inv_m2: 1.0 / m2,
            inv_free_mass: 1.0 / (m1 + sin_phi * m2 * sin_phi),
            forward_speed_mps: landing.forward_speed_mps,
            ground_datum_m: ground::datum_m(&gear.ground, landing.forward_speed_mps),
        }
    }
}

/// Every force and acceleration at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Forces {
    /// Stroke, m.
    pub stroke_m: Real,
    /// Stroke rate, m/s (positive in compression).
    pub stroke_rate_mps: Real,
    /// Vertical ground force on the tire, N.
    pub ground_force_n: Real,
    /// Tire deflection, m: z2 + h at the most deflected footprint spring.
    pub tire_deflection_m: Real,
    /// Rate of `tire_deflection_m`, m/s.
    pub tire_deflection_rate_mps: Real,
    /// Drag (horizontal ground force, rearward), N.
    pub drag_force_n: Real,
    /// Hydraulic force, N.
    pub hydraulic_force_n: Real,
    /// Gauge pressure of the dynamic chamber, under the metering orifice, Pa: the air pressure
    /// plus the orifice's pressure drop (its force over the hydraulic area), or with a
    /// band-pass valve the chamber's own pressure P1.
    pub dynamic_pressure_pa: Real,
    /// Lift of the band-pass valve's plunger, m (0 without a valve).
    pub valve_lift_m: Real,
    /// Pneumatic force, N: the air spring's, and an F4H-1 high-pressure chamber's through the
    /// orifice-support tube.
    pub air_force_n: Real,
    /// Friction (bearings, fit and seal) plus end stop; when locked, whatever the lock carries
    /// beyond the air force, N.
    pub friction_force_n: Real,
    /// Total axial strut force, N.
    pub strut_force_n: Real,
    /// Force normal to the strut axis at the axle, F_N, N.
    pub normal_force_n: Real,
    /// Acceleration of the mass on the strut, m/s^2 (positive down).
    pub a1_mps2: Real,
    /// Acceleration of the lower mass, m/s^2 (positive down).
    pub a2_mps2: Real,
    /// Angular acceleration of the wheel, rad/s^2.
    pub omega_dot: Real,
    /// Horizontal (aft) load the gear carries from the axle to the strut, N: the drag load
    /// without fore-aft compliance, the spring and damper force with it.
    pub fore_aft_force_n: Real,
    /// Forward load of the gear after spin-up, -`fore_aft_force_n` (0 before spin-up or without
    /// compliance), N.
    pub spring_back_force_n: Real,
    /// Fore-aft acceleration of the axle, m/s^2 (aft positive).
    pub ax_mps2: Real,
    /// Wing bending force F_B (spring and damper), N, pushing the fuselage up and the wing mass
    /// down; 0 without a wing mode.
    pub bending_force_n: Real,
    /// Wing force, N: the bending force, or for a rigid airframe the upward force the strut
    /// top takes beyond weight less lift, -m1 z1'' (TN D-8080's algebraic sum at the wing-gear
    /// interface, NASA TN D-8080).
    pub wing_force_n: Real,
    /// Fuselage acceleration, m/s^2 (positive down; 0 without a wing mode).
    pub af_mps2: Real,
    /// Power dissipated by the wing damper, W.
    pub wing_damper_power_w: Real,
    /// Power dissipated by the fore-aft damper, W.
    pub fore_aft_damper_power_w: Real,
    /// Active control: the control flow into the strut, m^3/s (negative: bleed; 0 without a
    /// control or while the strut is locked). This and the next eight are the shader's
    /// `ControlForces` (`shaders/active_control.wgsl`), outside its `Forces`.
    pub control_flow_m3_s: Real,
    /// Power the control's source delivers to the strut's oil, p_s Q_c, W.
    pub control_source_power_w: Real,
    /// Power lost in the valve and the line, (p_s - p_H) Q_c, W.
    pub control_loss_power_w: Real,
    /// Power lost in the metering orifice with the control, F_h1 s'_t, W (0 without a control).
    pub orifice_power_w: Real,
    /// The spool rate the control commands, 1/s (`active_control::commanded_spool_rate`).
    pub spool_command_per_s: Real,
    /// Acceleration of the control sensor's reading, N/s^2.
    pub sensor_accel_n_s2: Real,
    /// The active control's limit of the wing force at this instant, N (`active_control::reference_n`).
    pub control_limit_n: Real,
    /// The half-width of its band, N.
    pub control_tolerance_n: Real,
    /// The time since the control's ramp started over the ramp's time
    /// (`active_control::ramp_fraction`).
    pub control_ramp_fraction: Real,
}

/// Tire drag while the wheel skids: F_H = mu F_V until spin-up. NACA Report 1154 [RECON-MED].
pub fn drag_force_n(gear: &GearParams, c: &CaseConstants, d: &Discrete, ground_force_n: Real) -> Real {
    if d.spun_up || c.forward_speed_mps <= 0.0 { 0.0 } else { gear.tire.skid_friction * ground_force_n }
}

/// The tire on the ground at time `t_s`: (deflection of the most deflected spring, its rate,
/// vertical force). Each spring deflects by delta_i = z2 + h_i (Bendix SN-64-1 eqs. 22-24) and carries
/// its weight's share of the tire law at delta_i, `sum w_i F(delta_i)` (eqs. 25-28 with one
/// law for all springs, as no spring curves survive in the source); on flat ground, or for a
/// point contact, this is F(z2 + h) itself. The hysteresis memory is shared by the springs.
/// Without `with_force` (the event functions of a free strut, which read no force) the tire law
/// is not evaluated and the force is 0.
pub fn ground_contact(
    gear: &GearParams,
    c: &CaseConstants,
    d: &Discrete,
    t_s: Real,
    z2: Real,
    v2: Real,
    with_force: bool,
) -> (Real, Real, Real) {
    let g = &gear.ground;
    let v = c.forward_speed_mps;
    // Between bumps without waves the ground is level (at the datum) under every spring.
    let flat = g.is_flat(v) || (!d.on_bump && g.wave_len == 0);
    let x = g.touchdown_position_m + v * t_s;
    let offsets = ground::spring_offsets_m(g);
    let weights = ground::spring_weights(g);
    // One spring, unweighted, on level ground or for a point contact: exactly F(z2 + h). The
    // centre spring comes first, outside the loop over the others (which the shader's loop
    // budget then never pays for one spring).
    let single = flat || g.footprint_half_length_m <= 0.0;
    let (h, slope) = if flat { (0.0, 0.0) } else { ground::elevation_m(g, v, d.bumps_placed, d.bump_shift_m, x) };
    let (h_platform, platform_rate) = ground::platform_m(g, t_s);
    let mut delta = z2 + (h - c.ground_datum_m) + h_platform;
    let mut rate = v2 + slope * v + platform_rate;
    let f_centre = if with_force { tire::tire_force_n(&gear.tire, delta, &d.tire_memory) } else { 0.0 };
    let mut force = if single { f_centre } else { weights[1] * f_centre };
    if !single {
        for i in [0, 2] {
            let (h, slope) = ground::elevation_m(g, v, d.bumps_placed, d.bump_shift_m, x + offsets[i]);
            let di = z2 + (h - c.ground_datum_m) + h_platform;
            if with_force {
                force += weights[i] * tire::tire_force_n(&gear.tire, di, &d.tire_memory);
            }
            if di > delta {
                delta = di;
                rate = v2 + slope * v + platform_rate;
            }
        }
    }
    (delta, rate, force)
}

/// Locked strut: the common acceleration and the axial force the lock must carry, with the
/// wing's bending force `bending_n` on the strut top. Wahi eq. (4) and its check A4:
/// z1'' = z2'' = g - (L + F_V - F_B)/(m1 + m2); F_req from the upper mass.
pub fn locked_strut_force_n(c: &CaseConstants, ground_force_n: Real, b_n: Real, bending_n: Real) -> (Real, Real, Real) {
    let a = G - (c.lift_n + ground_force_n - bending_n) / (c.m1 + c.m2);
    let f_normal = b_n + c.m2 * c.sin_phi * a;
    let f_req = (c.m1 * G - c.lift_n - c.m1 * a - f_normal * c.sin_phi + bending_n) / c.cos_phi;
    (a, f_normal, f_req)
}

/// Fit friction of the bearings, N: mu_1 N_fit,1 + mu_2 N_fit,2 with the coefficients given
/// (kinetic when sliding, static when locked). The bearings' binding normal forces come from
/// F_N (`strut::bearing_friction_factor`); the fit adds its own normal force to each.
pub fn fit_friction_n(gear: &GearParams, mu1: Real, mu2: Real) -> Real {
    mu1 * gear.strut.upper_bearing_fit_force_n + mu2 * gear.strut.lower_bearing_fit_force_n
}

/// The axial force of a telescoping strut besides its bearings' friction (which needs the
/// normal force): the hydraulic and air forces given, the end stop, and the seal and fit
/// friction against the sliding direction `slip_dir`. Also the airframe's gears' (`airframe::mount`).
pub fn sliding_force_n(
    gear: &GearParams,
    hydraulic_n: Real,
    air_n: Real,
    s_m: Real,
    sdot_mps: Real,
    slip_dir: Real,
) -> Real {
    let p = &gear.strut;
    let (mu1, mu2) = (p.upper_bearing_friction, p.lower_bearing_friction);
    hydraulic_n
        + air_n
        + strut::end_stop_force_n(p, s_m, sdot_mps)
        + slip_dir * (p.seal_friction_n + fit_friction_n(gear, mu1, mu2))
}

/// Static friction band of a locked strut at stroke `s_m`: what friction can hold, N.
/// NACA Report 1154 eq. (11a) with the static coefficients, plus the fit and seal friction.
pub fn static_friction_n(gear: &GearParams, s_m: Real, f_normal_n: Real) -> Real {
    let p = &gear.strut;
    let (mu1, mu2) = (p.upper_bearing_static_friction, p.lower_bearing_static_friction);
    let k = strut::bearing_friction_factor(p, s_m, mu1, mu2);
    k * f_normal_n.abs() + fit_friction_n(gear, mu1, mu2) + p.seal_friction_n
}

/// Wing bending force F_B = K_B Z_B + C_B dZ_B/dt, Z_B = z_f - z1 (NASA TN D-8080: F_B = K_B Z_Be,
/// with a damper), N: down on the wing mass, up on the fuselage.
pub fn bending_force_n<const N: usize>(w: &WingMode, y: &[Real; N]) -> Real {
    w.stiffness_n_per_m * (opt(y, ix::ZF) - y[ix::Z1]) + w.damping_n_s_per_m * (opt(y, ix::VF) - y[ix::V1])
}

/// The drag load, the wheel's angular acceleration, the gear's fore-aft load and the axle's
/// fore-aft acceleration: (F_H, omega', F_x, x''). Without compliance F_x = F_H. With it,
/// m2 x'' = F_H - F_x, F_x = k x + c x'; while the tire skids F_H = mu F_V; once spun up and
/// on the ground the wheel rolls with the axle, omega r = V - x', so that
/// (m2 + I/r^2) x'' = -F_x and F_H = -I x'' / r^2: the spring-back. A braked wheel, once spun
/// up, has no rolling constraint: its slip sets the drag (`braked_loads`).
pub fn fore_aft_loads<const N: usize>(
    gear: &GearParams,
    c: &CaseConstants,
    d: &Discrete,
    t_s: Real,
    y: &[Real; N],
    fv: Real,
) -> [Real; 4] {
    let t = &gear.tire;
    if let (Some(b), true) = (&gear.brake, d.spun_up && c.forward_speed_mps > 0.0) {
        return braked_loads(gear, b, c, t_s, y, fv);
    }
    let fh = drag_force_n(gear, c, d, fv);
    let Some(fa) = gear.fore_aft else {
        let omega_dot = if fh > 0.0 { fh * t.rolling_radius_m / t.wheel_inertia_kg_m2 } else { 0.0 };
        return [fh, omega_dot, fh, 0.0];
    };
    let f_x = fore_aft_force_n(&fa, y);
    let m2 = c.m2;
    if fh > 0.0 {
        return [fh, fh * t.rolling_radius_m / t.wheel_inertia_kg_m2, f_x, (fh - f_x) / m2];
    }
    if d.spun_up && fv > 0.0 && c.forward_speed_mps > 0.0 && t.wheel_inertia_kg_m2 > 0.0 {
        let j = t.wheel_inertia_kg_m2 / (t.rolling_radius_m * t.rolling_radius_m);
        let ax = -f_x / (m2 + j);
        return [-j * ax, -ax / t.rolling_radius_m, f_x, ax];
    }
    [0.0, 0.0, f_x, -f_x / m2]
}

/// `fore_aft_loads` of a braked wheel after spin-up: F_H = mu(xi) F_V at the slip of the wheel
/// against its axle's ground speed V - x', I omega' = F_H r - T (`brake::braked_wheel`), and
/// with compliance m2 x'' = F_H - F_x as while skidding.
fn braked_loads<const N: usize>(
    gear: &GearParams,
    b: &Brake,
    c: &CaseConstants,
    t_s: Real,
    y: &[Real; N],
    fv: Real,
) -> [Real; 4] {
    let t = &gear.tire;
    let axle_speed = c.forward_speed_mps - opt(y, ix::VX);
    let (fh, omega_dot) =
        brake::braked_wheel(b, t.rolling_radius_m, t.wheel_inertia_kg_m2, t_s, y[ix::OMEGA], axle_speed, fv);
    let Some(fa) = gear.fore_aft else { return [fh, omega_dot, fh, 0.0] };
    let f_x = fore_aft_force_n(&fa, y);
    [fh, omega_dot, f_x, (fh - f_x) / c.m2]
}

/// The fore-aft spring's and damper's load on the axle, F_x = k x + c x' (aft positive), N.
fn fore_aft_force_n<const N: usize>(fa: &ForeAft, y: &[Real; N]) -> Real {
    fa.stiffness_n_per_m * opt(y, ix::X) + fa.damping_n_s_per_m * opt(y, ix::VX)
}

/// Forces and accelerations at state `y`. The bearing friction depends on F_N, which depends on
/// the upper-mass acceleration: the implicit system is solved exactly for each sign of F_N and
/// the consistent branch is kept (NACA Report 1154 and Wahi solve the same implicit system).
#[inline(always)]
pub fn evaluate<const N: usize>(
    gear: &GearParams,
    c: &CaseConstants,
    d: &Discrete,
    t_s: Real,
    y: &[Real; N],
) -> Forces {
    let p = &gear.strut;
    let (m1, m2) = (c.m1, c.m2);
    let (z2, v1, v2) = (y[ix::Z2], y[ix::V1], y[ix::V2]);
    let s = (y[ix::Z1] - z2) / c.cos_phi;
    let sdot = (v1 - v2) / c.cos_phi;
    let (delta, delta_rate, fv) = ground_contact(gear, c, d, t_s, z2, v2, true);
    let [fh, omega_dot, f_x, ax] = fore_aft_loads(gear, c, d, t_s, y, fv);
    // Normal force at the axle less its inertia term: F_N = b + m2 sin(phi) z1'' (eq. 4c).
    let b = fv * c.sin_phi - f_x * c.cos_phi - m2 * G * c.sin_phi;
    let mut f = Forces {
        stroke_m: s,
        stroke_rate_mps: sdot,
        ground_force_n: fv,
        tire_deflection_m: delta,
        tire_deflection_rate_mps: delta_rate,
        drag_force_n: fh,
        omega_dot,
        fore_aft_force_n: f_x,
        ax_mps2: ax,
        ..Forces::default()
    };
    if let Some(fa) = gear.fore_aft {
        let vx = opt(y, ix::VX);
        f.fore_aft_damper_power_w = fa.damping_n_s_per_m * vx * vx;
        if d.spun_up {
            f.spring_back_force_n = -f_x;
        }
    }
    if let Some(w) = gear.wing {
        let dv = opt(y, ix::VF) - v1;
        f.bending_force_n = bending_force_n(&w, y);
        f.wing_damper_power_w = w.damping_n_s_per_m * dv * dv;
        f.af_mps2 = G - (c.lift_f_n + f.bending_force_n) / c.m_f;
    }
    let f_b = f.bending_force_n;
    let air_gauge_pa = p.air_pressure_abs_pa * y[ix::Q_AIR] - p.atmospheric_pressure_pa;
    // With a band-pass valve the orifice's pressure drop is the dynamic chamber's state.
    let valve_drop_pa = opt(y, ix::VALVE_DYNAMIC);
    f.valve_lift_m = opt(y, ix::VALVE_LIFT);
    // The F4H-1's high-pressure chamber, once the tube pushes its piston, adds its gas force to
    // the air spring's (the stepped static air curve).
    let hp_force_n = match &p.hp_chamber {
        Some(hp) => {
            let p1_abs = p.air_pressure_abs_pa * y[ix::Q_AIR] + valve_drop_pa;
            band_pass::hp_piston(hp, s, p1_abs, d.hp_pushed, d.hp_tube).tube_force_n
        }
        None => 0.0,
    };
    match d.phase {
        Phase::Locked { .. } => {
            let (a, f_normal, f_req) = locked_strut_force_n(c, fv, b, f_b);
            f.dynamic_pressure_pa = air_gauge_pa + valve_drop_pa;
            f.air_force_n = strut::air_force_at_ratio_n(p, y[ix::Q_AIR]) + hp_force_n;
            f.friction_force_n = f_req - f.air_force_n;
            f.strut_force_n = f_req;
            f.normal_force_n = f_normal;
            f.a1_mps2 = a;
            f.a2_mps2 = a;
        }
        Phase::Free { slip_dir } => {
            let (mu1, mu2) = (p.upper_bearing_friction, p.lower_bearing_friction);
            let f_orifice = match (&p.band_pass, &p.active_control) {
                (Some(_), _) => valve_drop_pa * p.hydraulic_area_m2,
                (None, Some(ac)) => controlled_orifice_force_n(p, ac, d, y, s, sdot, &mut f),
                (None, None) => strut::metering_force_n(p, s, sdot),
            };
            f.hydraulic_force_n = match &p.snubber {
                Some(sn) => f_orifice + strut::snubber_force_n(p, sn, sdot),
                None => f_orifice,
            };
            f.dynamic_pressure_pa = air_gauge_pa + f_orifice / p.hydraulic_area_m2;
            f.air_force_n = strut::air_force_at_ratio_n(p, y[ix::Q_AIR]) + hp_force_n;
            let f_core = sliding_force_n(gear, f.hydraulic_force_n, f.air_force_n, s, sdot, slip_dir);
            let k = strut::bearing_friction_factor(p, s, mu1, mu2);
            let drive = m1 * G - c.lift_n - f_core * c.cos_phi + f_b;
            let (mut a1, mut f_normal);
            if k == 0.0 {
                // No bearing friction: both branches are this one.
                a1 = (drive - c.sin_phi * b) * c.inv_free_mass;
                f_normal = b + m2 * c.sin_phi * a1;
            } else {
                (a1, f_normal) = (0.0, 0.0);
                for sign_n in [1.0, -1.0] {
                    let cc = slip_dir * k * sign_n * c.cos_phi + c.sin_phi;
                    a1 = (drive - cc * b) / (m1 + cc * m2 * c.sin_phi);
                    f_normal = b + m2 * c.sin_phi * a1;
                    if f_normal * sign_n >= 0.0 {
                        break;
                    }
                }
            }
            let f_friction = slip_dir * k * f_normal.abs();
            f.friction_force_n = f_core - f.hydraulic_force_n - f.air_force_n + f_friction;
            f.strut_force_n = f_core + f_friction;
            f.normal_force_n = f_normal;
            f.a1_mps2 = a1;
            f.a2_mps2 = G + (f.strut_force_n * c.cos_phi + f_normal * c.sin_phi - fv) * c.inv_m2;
        }
    }
    f.wing_force_n = if gear.wing.is_some() { f_b } else { -m1 * f.a1_mps2 };
    if let Some(ac) = &p.active_control {
        let rest_wing_n = c.m_f * G - c.lift_f_n;
        (f.control_limit_n, f.control_tolerance_n) = active_control::reference_n(ac, d.control, t_s, rest_wing_n);
        f.control_ramp_fraction = active_control::ramp_fraction(ac, d.control, t_s);
        // The spool is commanded while the strut telescopes (a locked strut passes no flow).
        if let Phase::Free { .. } = d.phase {
            let stroke_accel = (f.a1_mps2 - f.a2_mps2) / c.cos_phi;
            f.spool_command_per_s =
                active_control::commanded_spool_rate(ac, d.control, t_s, stroke_accel, opt(y, ix::SENSOR), rest_wing_n);
        }
        f.sensor_accel_n_s2 =
            active_control::sensor_accel(ac, f.wing_force_n, opt(y, ix::SENSOR), opt(y, ix::SENSOR_RATE));
    }
    f
}

/// The metering orifice's force with the active control's flow (C2: the orifice takes the
/// temporary velocity), the flow and the powers of the piston chamber written into `f`.
pub fn controlled_orifice_force_n<const N: usize>(
    p: &super::params::StrutParams,
    ac: &super::params::ActiveControl,
    d: &Discrete,
    y: &[Real; N],
    s: Real,
    sdot: Real,
    f: &mut Forces,
) -> Real {
    let air_pa = p.air_pressure_abs_pa * y[ix::Q_AIR];
    let area = active_control::port_area_m2(ac, d.spool_side, opt(y, ix::SPOOL));
    let cf = active_control::control_flow(p, ac, d.spool_side, area, s, sdot, air_pa);
    let f_h1 = strut::metering_force_n(p, s, cf.orifice_rate_mps);
    let q = cf.flow_m3_s;
    f.control_flow_m3_s = q;
    f.control_source_power_w = cf.source_pressure_pa * q;
    f.control_loss_power_w = (cf.source_pressure_pa - (air_pa + f_h1 / p.hydraulic_area_m2)) * q;
    f.orifice_power_w = f_h1 * cf.orifice_rate_mps;
    f_h1
}

/// The band-pass valve's state in `y`.
pub fn valve_state<const N: usize>(y: &[Real; N]) -> ValveState {
    [opt(y, ix::VALVE_DYNAMIC), opt(y, ix::VALVE_CONTROL), opt(y, ix::VALVE_LIFT), opt(y, ix::VALVE_LIFT_RATE)]
}

/// What the strut imposes on its valve at the forces `f`, with the air pressure ratio's rate
/// `q_rate` (`strut::air_pressure_ratio_rate`).
pub fn valve_drive(gear: &GearParams, bp: &BandPass, d: &Discrete, f: &Forces, q_rate: Real) -> ValveDrive {
    let p = &gear.strut;
    let p1_abs_pa = f.dynamic_pressure_pa + p.atmospheric_pressure_pa;
    let p2_rate = p.air_pressure_abs_pa * q_rate;
    band_pass::strut_drive(p, bp, f.stroke_m, f.stroke_rate_mps, p2_rate, f.a1_mps2, p1_abs_pa, d.hp_pushed, d.hp_tube)
}

/// The Jacobian of the valve's rates with respect to its state (`ix::VALVE_DYNAMIC` on), at
/// state `y` with forces `f`: the stiff block of a band-pass gear's implicit steps.
pub fn valve_jacobian<const N: usize>(
    gear: &GearParams,
    bp: &BandPass,
    d: &Discrete,
    y: &[Real; N],
    f: &Forces,
) -> band_pass::ValveJacobian {
    let q_rate = strut::air_pressure_ratio_rate(&gear.strut, y[ix::Q_AIR], f.stroke_m, f.stroke_rate_mps);
    let drive = valve_drive(gear, bp, d, f, q_rate);
    band_pass::valve_rates(bp, gear.strut.oil_density_kg_m3, &drive, &valve_state(y), d.valve_seated).1
}

/// Time derivative of the state from the forces (the right-hand side of the ODE). The wing and
/// fore-aft states stay 0 when their features are off (their forces and rates are 0); the air
/// pressure holds while the strut is locked (its stroke rate is 0), and the valve's chambers
/// then drain through their orifices.
pub fn derivative<const N: usize>(
    gear: &GearParams,
    c: &CaseConstants,
    d: &Discrete,
    y: &[Real; N],
    f: &Forces,
) -> [Real; N] {
    let (v1, v2) = (y[ix::V1], y[ix::V2]);
    let mut dy = [0.0; N];
    dy[ix::Z1] = v1;
    dy[ix::Z2] = v2;
    dy[ix::V1] = f.a1_mps2;
    dy[ix::V2] = f.a2_mps2;
    dy[ix::OMEGA] = f.omega_dot;
    dy[ix::W_STRUT] = (f.strut_force_n * c.cos_phi + f.normal_force_n * c.sin_phi) * (v1 - v2);
    dy[ix::W_TIRE] = f.ground_force_n * v2;
    dy[ix::W_AXIAL] = f.strut_force_n * f.stroke_rate_mps;
    dy[ix::Q_AIR] = match &gear.strut.active_control {
        None => strut::air_pressure_ratio_rate(&gear.strut, y[ix::Q_AIR], f.stroke_m, f.stroke_rate_mps),
        Some(_) => active_control::air_pressure_ratio_rate(
            &gear.strut,
            y[ix::Q_AIR],
            f.stroke_m,
            f.stroke_rate_mps,
            opt(y, ix::CONTROL_VOLUME),
            f.control_flow_m3_s,
        ),
    };
    set_opt(&mut dy, ix::ZF, opt(y, ix::VF));
    set_opt(&mut dy, ix::VF, f.af_mps2);
    set_opt(&mut dy, ix::X, opt(y, ix::VX));
    set_opt(&mut dy, ix::VX, f.ax_mps2);
    set_opt(&mut dy, ix::W_WING_DAMPER, f.wing_damper_power_w);
    set_opt(&mut dy, ix::W_FORE_AFT_DAMPER, f.fore_aft_damper_power_w);
    set_opt(&mut dy, ix::W_DRAG, f.drag_force_n * opt(y, ix::VX));
    if let Some(bp) = &gear.strut.band_pass {
        let drive = valve_drive(gear, bp, d, f, dy[ix::Q_AIR]);
        let (rate, _) =
            band_pass::valve_rates(bp, gear.strut.oil_density_kg_m3, &drive, &valve_state(y), d.valve_seated);
        for (i, r) in rate.into_iter().enumerate() {
            set_opt(&mut dy, ix::VALVE_DYNAMIC + i, r);
        }
    }
    if gear.strut.active_control.is_some() {
        set_opt(&mut dy, ix::CONTROL_VOLUME, f.control_flow_m3_s);
        set_opt(&mut dy, ix::SPOOL, if d.spool_at_stop { 0.0 } else { f.spool_command_per_s });
        set_opt(&mut dy, ix::SENSOR, opt(y, ix::SENSOR_RATE));
        set_opt(&mut dy, ix::SENSOR_RATE, f.sensor_accel_n_s2);
        set_opt(&mut dy, ix::W_SOURCE, f.control_source_power_w);
        set_opt(&mut dy, ix::W_CONTROL_LOSS, f.control_loss_power_w);
        set_opt(&mut dy, ix::W_ORIFICE, f.orifice_power_w);
    }
    dy
}
