//! The `[strut]` table, read into `StrutParams`: areas, orifice (constant or metering pin), oil,
//! air spring, end stop, geometry and friction, with the defaults of contract §3.
//!
//! Defaults derived from other values: the end-stop stiffness is 1000 x the gear weight per
//! unit of maximum stroke, the end-stop damping sqrt(stiffness x lower mass); a gauge air
//! pressure is made absolute by adding the atmospheric pressure.

use std::f64::consts::PI;

use super::error::GearError;
use super::reader::{Bound, Section, Val, sig4};
use crate::model::params::{MAX_PIN_POINTS, MassParams, OrificeTable, StrutParams};
use crate::units::G;

/// Standard atmosphere, Pa: the default `atmospheric_pressure`.
const STANDARD_ATMOSPHERE_PA: f64 = 101_325.0;
/// Largest admissible strut inclination from the vertical, rad (exclusive).
const MAX_INCLINATION_RAD: f64 = PI / 3.0;
/// Default bearing geometry l1 and l2, m.
const DEFAULT_BEARING_LENGTH_M: f64 = 1.0;

/// Reads `[strut]`; `mass` feeds the end-stop defaults.
pub(crate) fn read_strut(sec: &Section, mass: &MassParams) -> Result<StrutParams, GearError> {
    let required =
        |name: &str, bound: Bound| -> Result<f64, GearError> { sec.check(&sec.require_quantity(name)?, bound) };
    let optional = |name: &str, bound: Bound| -> Result<Option<f64>, GearError> {
        sec.quantity(name)?.map(|v| sec.check(&v, bound)).transpose()
    };
    let cd = Bound::Range { lo: 0.0, lo_open: true, hi: 2.0, hi_open: false };
    let fraction = Bound::NonNegative;

    let hydraulic_area_m2 = required("hydraulic_area", Bound::Positive)?;
    let pneumatic_area_m2 = required("pneumatic_area", Bound::Positive)?;
    let orifice = read_orifice(sec)?;
    let extension_orifice_area_m2 = optional("extension_orifice_area", Bound::Positive)?;
    let discharge_coefficient = sec.require_number("discharge_coefficient", cd)?;
    let extension_discharge_coefficient =
        sec.number_in("extension_discharge_coefficient", cd)?.unwrap_or(discharge_coefficient);
    let oil_density_kg_m3 = required("oil_density", Bound::Positive)?;

    let air_volume = sec.require_quantity("air_volume")?;
    let air_volume_m3 = sec.check(&air_volume, Bound::Positive)?;
    let air_pressure_pa = required("air_pressure", Bound::NonNegative)?;
    let reference = sec.require_choice("air_pressure_reference", &["absolute", "gauge"])?;
    let atmospheric_pressure_pa =
        optional("atmospheric_pressure", Bound::NonNegative)?.unwrap_or(STANDARD_ATMOSPHERE_PA);
    let air_pressure_abs_pa =
        if reference == "gauge" { air_pressure_pa + atmospheric_pressure_pa } else { air_pressure_pa };
    let polytropic_exponent =
        sec.require_number("polytropic_exponent", Bound::Range { lo: 0.0, lo_open: false, hi: 2.0, hi_open: false })?;
    let max_stroke_m = required("max_stroke", Bound::Positive)?;
    check_air_volume(sec, &air_volume, pneumatic_area_m2, max_stroke_m)?;

    let end_stop_stiffness_n_per_m =
        optional("end_stop_stiffness", Bound::Positive)?.unwrap_or(default_end_stop_stiffness(mass, max_stroke_m));
    let end_stop_damping_n_s_per_m = optional("end_stop_damping", Bound::NonNegative)?
        .unwrap_or(default_end_stop_damping(end_stop_stiffness_n_per_m, mass.lower_kg));

    let inclination_rad = match sec.quantity("inclination")? {
        None => 0.0,
        Some(v) if v.v.abs() < MAX_INCLINATION_RAD => v.v,
        Some(v) => {
            let problem =
                format!("must be between -60 deg and 60 deg, got {} ({} deg)", v.shown, sig4(v.v.to_degrees()));
            return Err(sec.bad(&v.key, problem));
        }
    };
    let bearing_spacing_m = optional("bearing_spacing", Bound::Positive)?.unwrap_or(DEFAULT_BEARING_LENGTH_M);
    let axle_to_lower_bearing_m = read_axle_to_lower_bearing(sec, max_stroke_m)?;

    let upper_bearing_friction = sec.number_in("upper_bearing_friction", fraction)?.unwrap_or(0.0);
    let lower_bearing_friction = sec.number_in("lower_bearing_friction", fraction)?.unwrap_or(0.0);
    let upper_bearing_static_friction =
        sec.number_in("upper_bearing_static_friction", fraction)?.unwrap_or(upper_bearing_friction);
    let lower_bearing_static_friction =
        sec.number_in("lower_bearing_static_friction", fraction)?.unwrap_or(lower_bearing_friction);
    let seal_friction_n = optional("seal_friction", Bound::NonNegative)?.unwrap_or(0.0);

    Ok(StrutParams {
        hydraulic_area_m2,
        pneumatic_area_m2,
        orifice,
        extension_orifice_area_m2,
        discharge_coefficient,
        extension_discharge_coefficient,
        oil_density_kg_m3,
        air_volume_m3,
        air_pressure_abs_pa,
        atmospheric_pressure_pa,
        polytropic_exponent,
        max_stroke_m,
        end_stop_stiffness_n_per_m,
        end_stop_damping_n_s_per_m,
        inclination_rad,
        bearing_spacing_m,
        axle_to_lower_bearing_m,
        upper_bearing_friction,
        lower_bearing_friction,
        upper_bearing_static_friction,
        lower_bearing_static_friction,
        seal_friction_n,
    })
}

/// The default end-stop stiffness, N/m: 1000 x the gear weight per unit of maximum stroke.
pub(crate) fn default_end_stop_stiffness(mass: &MassParams, max_stroke_m: f64) -> f64 {
    1000.0 * (mass.upper_kg + mass.lower_kg) * G / max_stroke_m
}

/// The default end-stop damping, N s/m: sqrt(stiffness x lower mass).
pub(crate) fn default_end_stop_damping(stiffness_n_per_m: f64, lower_kg: f64) -> f64 {
    (stiffness_n_per_m * lower_kg).sqrt()
}

/// The air must not be compressed to nothing within the stroke.
fn check_air_volume(sec: &Section, air: &Val, pneumatic_area_m2: f64, max_stroke_m: f64) -> Result<(), GearError> {
    let swept = pneumatic_area_m2 * max_stroke_m;
    if air.v > swept {
        return Ok(());
    }
    let problem = format!(
        "air volume too small for the stroke: air_volume {} = {} m^3 must exceed pneumatic_area x max_stroke \
         = {} m^2 x {} m = {} m^3; raise air_volume or lower max_stroke",
        air.shown,
        sig4(air.v),
        sig4(pneumatic_area_m2),
        sig4(max_stroke_m),
        sig4(swept)
    );
    Err(sec.bad(&air.key, problem))
}

/// l2, which must exceed the maximum stroke (the axle stays below the lower bearing).
fn read_axle_to_lower_bearing(sec: &Section, max_stroke_m: f64) -> Result<f64, GearError> {
    let (l2, key, shown) = match sec.quantity("axle_to_lower_bearing")? {
        Some(v) => (sec.check(&v, Bound::Positive)?, v.key, v.shown),
        None => (DEFAULT_BEARING_LENGTH_M, sec.key("axle_to_lower_bearing"), "the default 1 m".to_string()),
    };
    if l2 > max_stroke_m {
        return Ok(l2);
    }
    let problem = format!(
        "must exceed max_stroke ({} m), got {shown} ({} m); give the axle-to-lower-bearing distance at full extension",
        sig4(max_stroke_m),
        sig4(l2)
    );
    Err(sec.bad(key, problem))
}

/// Exactly one of `orifice_area` (constant) and `metering_pin` (table).
fn read_orifice(sec: &Section) -> Result<OrificeTable, GearError> {
    match (sec.has("orifice_area"), sec.has("metering_pin")) {
        (true, true) => Err(sec.bad(
            sec.key("orifice_area"),
            "give either orifice_area (a constant net area) or metering_pin (area against stroke), not both",
        )),
        (false, false) => Err(sec.missing(
            "orifice_area",
            "orifice_area = \"0.08 in^2\" (a constant net area) or metering_pin = { stroke = [\"0 in\", ...], \
             area = [\"0.08 in^2\", ...] }",
        )),
        (true, false) => {
            let a = sec.check(&sec.require_quantity("orifice_area")?, Bound::Positive)?;
            Ok(OrificeTable::constant(a))
        }
        (false, true) => read_metering_pin(&sec.require_table("metering_pin")?),
    }
}

fn read_metering_pin(pin: &Section) -> Result<OrificeTable, GearError> {
    let stroke = pin.require_quantities("stroke")?;
    let area = pin_areas(pin)?;
    if stroke.len() != area.len() {
        let problem = format!("has {} points but stroke has {}: give one per stroke", area.len(), stroke.len());
        return Err(pin.bad(&area.key, problem));
    }
    if !(2..=MAX_PIN_POINTS).contains(&stroke.len()) {
        let problem = format!("needs 2 to {MAX_PIN_POINTS} points, got {}", stroke.len());
        return Err(pin.bad(pin.key("stroke"), problem));
    }
    if stroke[0].v != 0.0 {
        return Err(pin.bad(&stroke[0].key, format!("the first stroke must be 0, got {}", stroke[0].shown)));
    }
    let mut table = OrificeTable { len: stroke.len(), stroke_m: [0.0; MAX_PIN_POINTS], area_m2: [0.0; MAX_PIN_POINTS] };
    for i in 0..stroke.len() {
        if i > 0 && stroke[i].v <= stroke[i - 1].v {
            let problem = format!("must be strictly increasing, got {} after {}", stroke[i].shown, stroke[i - 1].shown);
            return Err(pin.bad(&stroke[i].key, problem));
        }
        table.stroke_m[i] = stroke[i].v;
        table.area_m2[i] = area.values[i];
    }
    Ok(table)
}

/// The net areas of a metering pin, each checked to be > 0, with the key they came from.
struct PinAreas {
    /// The key of the array (`strut.metering_pin.area` or `.pin_diameter`), for messages.
    key: String,
    /// Net orifice area at each point, m^2.
    values: Vec<f64>,
}

impl PinAreas {
    fn len(&self) -> usize {
        self.values.len()
    }
}

/// `area = [...]`, or the annulus `pi/4 (orifice_diameter^2 - pin_diameter^2)` at each point;
/// exactly one of the two forms. A pin as wide as its orifice would close it: an error here,
/// not a division by zero in the hydraulic force.
fn pin_areas(pin: &Section) -> Result<PinAreas, GearError> {
    let diameters = pin.has("orifice_diameter") || pin.has("pin_diameter");
    match (pin.has("area"), diameters) {
        (true, true) => Err(pin.bad(
            pin.key("area"),
            "give either area (the net orifice area) or orifice_diameter and pin_diameter, not both",
        )),
        (true, false) | (false, false) => {
            let area = pin.quantities("area")?.ok_or_else(|| {
                pin.missing(
                    "area",
                    "area = [\"0.08 in^2\", ...] (net orifice area), or orifice_diameter = \"0.5 in\" and \
                     pin_diameter = [\"0.2 in\", ...],",
                )
            })?;
            let values = area.iter().map(|a| pin.check(a, Bound::Positive)).collect::<Result<_, _>>()?;
            Ok(PinAreas { key: pin.key("area"), values })
        }
        (false, true) => {
            let hole = pin.require_quantity("orifice_diameter")?;
            let d_hole = pin.check(&hole, Bound::Positive)?;
            let pins = pin.require_quantities("pin_diameter")?;
            let mut values = Vec::with_capacity(pins.len());
            for p in &pins {
                let d_pin = pin.check(p, Bound::NonNegative)?;
                if d_pin >= d_hole {
                    let problem = format!(
                        "the pin ({}) is not narrower than its orifice (orifice_diameter {}), so no oil could \
                         pass: make the pin narrower than the orifice",
                        p.shown, hole.shown
                    );
                    return Err(pin.bad(&p.key, problem));
                }
                values.push(PI / 4.0 * (d_hole * d_hole - d_pin * d_pin));
            }
            Ok(PinAreas { key: pin.key("pin_diameter"), values })
        }
    }
}
