//! Parameters of one landing: the gear (fixed for a gear file) and the landing conditions.
//!
//! All fields are SI. Fixed-capacity arrays (no `Vec`) keep the layout copyable into GPU buffers.

/// Most points in a metering-pin table (net orifice area versus stroke).
pub const MAX_PIN_POINTS: usize = 16;
/// Most segments of a tire loading curve, and of its unloading (hysteresis) curve.
pub const MAX_TIRE_SEGMENTS: usize = 4;
/// Most points of a tire force-deflection table.
pub const MAX_TIRE_TABLE: usize = 24;

/// The two masses of the NACA 1154 model (seed 000 §1.1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassParams {
    /// Upper (sprung) mass carried by this gear, kg. Raising it raises loads and stroke.
    pub upper_kg: f64,
    /// Lower (unsprung) mass: wheel, tire, axle, inner cylinder, kg.
    pub lower_kg: f64,
}

/// Net orifice area: constant, or a metering-pin table against stroke (linear between points,
/// held constant beyond the ends).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrificeTable {
    /// Number of valid points (1 = constant area).
    pub len: usize,
    /// Stroke at each point, m, strictly increasing.
    pub stroke_m: [f64; MAX_PIN_POINTS],
    /// Net orifice area at each point, m^2, positive.
    pub area_m2: [f64; MAX_PIN_POINTS],
}

impl OrificeTable {
    /// A constant net orifice area.
    pub fn constant(area_m2: f64) -> Self {
        let mut t = OrificeTable { len: 1, stroke_m: [0.0; MAX_PIN_POINTS], area_m2: [0.0; MAX_PIN_POINTS] };
        t.area_m2[0] = area_m2;
        t
    }
}

/// The oleo-pneumatic shock strut (seed 000 §1.3, seed 004 §3.4-3.5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StrutParams {
    /// Hydraulic area A_h, m^2: oil displaced through the orifice per unit stroke.
    pub hydraulic_area_m2: f64,
    /// Pneumatic area A_a, m^2: air compressed per unit stroke.
    pub pneumatic_area_m2: f64,
    /// Net orifice area in compression (constant or metering pin).
    pub orifice: OrificeTable,
    /// Net orifice area in extension (rebound orifice / snubber), m^2; `None` = the compression
    /// orifice.
    pub extension_orifice_area_m2: Option<f64>,
    /// Discharge coefficient in compression, C_d. Lowering it raises the hydraulic force.
    pub discharge_coefficient: f64,
    /// Discharge coefficient in extension (defaults to the compression value).
    pub extension_discharge_coefficient: f64,
    /// Oil mass density, kg/m^3.
    pub oil_density_kg_m3: f64,
    /// Air volume with the strut fully extended, m^3.
    pub air_volume_m3: f64,
    /// Absolute air pressure with the strut fully extended, Pa (converted from gauge on input).
    pub air_pressure_abs_pa: f64,
    /// Ambient pressure acting on the outside of the pneumatic area, Pa.
    pub atmospheric_pressure_pa: f64,
    /// Polytropic exponent n (1.0 isothermal .. 1.4 adiabatic; 0 = constant pressure).
    pub polytropic_exponent: f64,
    /// Maximum stroke, m: beyond it the stiff end stop acts and the case is `bottomed_out`.
    pub max_stroke_m: f64,
    /// End-stop stiffness, N/m.
    pub end_stop_stiffness_n_per_m: f64,
    /// End-stop damping, N s/m (acts only while the stop is compressed).
    pub end_stop_damping_n_s_per_m: f64,
    /// Inclination of the strut axis from the vertical, rad.
    pub inclination_rad: f64,
    /// l1: axial distance between the upper and lower bearings at full extension, m.
    pub bearing_spacing_m: f64,
    /// l2: axial distance from the axle to the lower bearing at full extension, m.
    pub axle_to_lower_bearing_m: f64,
    /// Kinetic friction coefficient of the upper bearing, mu_1.
    pub upper_bearing_friction: f64,
    /// Kinetic friction coefficient of the lower bearing, mu_2.
    pub lower_bearing_friction: f64,
    /// Static friction coefficient of the upper bearing (breakout and sticking).
    pub upper_bearing_static_friction: f64,
    /// Static friction coefficient of the lower bearing.
    pub lower_bearing_static_friction: f64,
    /// Seal (packing) friction, N: a constant Coulomb force opposing the stroke rate.
    pub seal_friction_n: f64,
}

/// One segment of a tire curve: `F = k (z - z0)^r` for `z > z0`, else 0.
///
/// The NACA 1154 power law `F = m (z/d)^r` is `k = m / d^r`, `z0 = 0`; a linear segment
/// `F = a z + b` is `k = a`, `z0 = -b/a`, `r = 1` (seed 000 §1.4).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct TireSegment {
    /// Coefficient k, N/m^r.
    pub k: f64,
    /// Deflection at which the segment's force is zero, m.
    pub z0_m: f64,
    /// Exponent r.
    pub r: f64,
}

/// The tire force-deflection law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TireLaw {
    /// Piecewise segments (power-law regimes or straight lines). Segment `i > 0` takes over from
    /// segment `i - 1` at their intersection, `breaks_m[i]`, so the curve is continuous; an
    /// optional hysteresis rule gives the unloading path.
    Segments {
        /// Number of loading segments.
        len: usize,
        /// Loading segments in order of deflection.
        loading: [TireSegment; MAX_TIRE_SEGMENTS],
        /// Deflection where each loading segment starts (`breaks_m[0] = 0`), m.
        breaks_m: [f64; MAX_TIRE_SEGMENTS],
        /// Unloading rule; `None` = unload along the loading curve (no hysteresis).
        hysteresis: Option<TireHysteresis>,
    },
    /// A force-versus-deflection table, linear between points, elastic (no hysteresis).
    Table {
        /// Number of points.
        len: usize,
        /// Deflection at each point, m, strictly increasing, first 0.
        deflection_m: [f64; MAX_TIRE_TABLE],
        /// Force at each point, N, non-decreasing, first 0.
        force_n: [f64; MAX_TIRE_TABLE],
    },
}

/// NACA 1154 hysteresis (seed 000 §4.4, the digest author's rule): on unloading from the largest
/// deflection reached so far, `x_max` with force `F_max`,
/// `F = min(F_load(z), max(F_max (z/x_max)^r_first, unloading segments...))`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TireHysteresis {
    /// Exponent of the steep first unloading regime through (x_max, F_max) (regime 3: 9.70).
    pub first_unloading_exponent: f64,
    /// Number of further unloading segments.
    pub len: usize,
    /// Unloading segments (regimes 4 and 5), taken as the largest of them.
    pub unloading: [TireSegment; MAX_TIRE_SEGMENTS],
}

/// Tire and wheel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TireParams {
    /// Vertical force-deflection law.
    pub law: TireLaw,
    /// Overall diameter, m.
    pub diameter_m: f64,
    /// Rolling radius, m: moment arm of the drag load about the axle and the radius at which the
    /// wheel's peripheral speed is reckoned.
    pub rolling_radius_m: f64,
    /// Polar moment of inertia of the wheel assembly about the axle, kg m^2.
    pub wheel_inertia_kg_m2: f64,
    /// Tire-runway friction coefficient while the tire skids (spin-up), mu.
    pub skid_friction: f64,
}

/// A complete gear.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GearParams {
    /// Upper and lower masses.
    pub mass: MassParams,
    /// Shock strut.
    pub strut: StrutParams,
    /// Tire and wheel.
    pub tire: TireParams,
}

/// The conditions of one landing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LandingConditions {
    /// Vertical velocity at first tire contact, m/s (positive down).
    pub sink_rate_mps: f64,
    /// Wing lift / total weight, constant during the impact (K_L).
    pub lift_factor: f64,
    /// Forward (horizontal) speed, m/s; 0 = non-rotating wheel, no spin-up drag.
    pub forward_speed_mps: f64,
}

impl Default for LandingConditions {
    fn default() -> Self {
        LandingConditions { sink_rate_mps: 3.0, lift_factor: 1.0, forward_speed_mps: 0.0 }
    }
}
