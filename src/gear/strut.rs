//! The `[strut]` table, read into `StrutParams`: areas, orifice (constant or metering pin) and its
//! discharge law (constant or Wahi's), oil, snubber, air spring, end stop, geometry and friction,
//! with the defaults of docs/reference.md, Gear files.
//!
//! Defaults derived from other values: the end-stop stiffness is 1000 x the gear weight per
//! unit of maximum stroke, the end-stop damping sqrt(stiffness x lower mass); a gauge air
//! pressure is made absolute by adding the atmospheric pressure.

use std::f64::consts::PI;

use super::error::GearError;
use super::reader::{Bound, Section, Val, sig4};
use super::scalars;
use crate::model::params::{
    ActiveControl, BandPass, HpChamber, MAX_PIN_POINTS, MAX_VOLUME_POINTS, MassParams, OrificeTable, Snubber,
    SnubberPath, StrutParams, VolumeTable, WahiDischarge,
};
use crate::units::G;

/// Standard atmosphere, Pa: the default `atmospheric_pressure`.
const STANDARD_ATMOSPHERE_PA: f64 = 101_325.0;
/// Largest admissible strut inclination from the vertical, rad (exclusive).
const MAX_INCLINATION_RAD: f64 = PI / 3.0;
/// Default bearing geometry l1 and l2, m.
pub(crate) const DEFAULT_BEARING_LENGTH_M: f64 = 1.0;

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
    let wahi_discharge = read_discharge_law(sec, &orifice)?;
    let (discharge_coefficient, extension_discharge_coefficient) = if wahi_discharge.is_some() {
        (0.0, 0.0)
    } else {
        let cd_c = sec.require_number("discharge_coefficient", cd)?;
        (cd_c, sec.number_in("extension_discharge_coefficient", cd)?.unwrap_or(cd_c))
    };
    let oil_density_kg_m3 = required("oil_density", Bound::Positive)?;
    let oil_viscosity_pa_s = read_viscosity(sec, oil_density_kg_m3)?;
    let snubber = sec.table("snubber")?.map(|t| read_snubber(&t)).transpose()?;
    let band_pass = sec.table("band_pass")?.map(|t| read_band_pass(&t)).transpose()?;
    if band_pass.is_some() && wahi_discharge.is_some() {
        let problem = "cannot be used with the band-pass valve, whose metering orifice has a constant C_d: \
                       remove one of them";
        return Err(sec.bad(sec.key("discharge_law"), problem));
    }
    let merritt = snubber.is_some_and(|sn| sn.discharge_coefficient.is_none());
    if (wahi_discharge.is_some() || merritt) && oil_viscosity_pa_s == 0.0 {
        let law = if wahi_discharge.is_some() { "discharge_law = \"wahi\"" } else { "the snubber's Merritt law" };
        return Err(sec.missing(
            "oil_viscosity",
            &format!(
                "oil_viscosity = \"12 cP\" or oil_kinematic_viscosity = \"14 cSt\" ({law} needs the Reynolds number)"
            ),
        ));
    }

    let air_volume = sec.require_quantity("air_volume")?;
    let air_volume_m3 = sec.check(&air_volume, Bound::Positive)?;
    let air_pressure_pa = required("air_pressure", Bound::NonNegative)?;
    let reference = sec.require_choice("air_pressure_reference", &["absolute", "gauge"])?;
    let atmospheric_pressure_pa =
        optional("atmospheric_pressure", Bound::NonNegative)?.unwrap_or(STANDARD_ATMOSPHERE_PA);
    let air_pressure_abs_pa =
        if reference == "gauge" { air_pressure_pa + atmospheric_pressure_pa } else { air_pressure_pa };
    let hp_chamber = sec.table("hp_chamber")?.map(|t| read_hp_chamber(&t, atmospheric_pressure_pa)).transpose()?;
    if hp_chamber.is_some() && band_pass.is_none() {
        let problem = "needs the compressible dynamic chamber of a [strut.band_pass] table, whose pressure pushes \
                       its piston (give the valve with locked = 1 for a strut without one)";
        return Err(sec.bad(sec.key("hp_chamber"), problem));
    }
    let active_control = sec.table("active_control")?.map(|t| read_active_control(&t)).transpose()?.flatten();
    if active_control.is_some() && (band_pass.is_some() || wahi_discharge.is_some()) {
        let problem = "cannot be used with a band-pass valve or Wahi's discharge law: the control's flow meets the \
                       metering orifice's square-root law of constant C_d in the piston chamber";
        return Err(sec.bad(sec.key("active_control"), problem));
    }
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
    let axle_to_lower_bearing_m = read_axle_to_lower_bearing(sec, max_stroke_m)?;

    let mut strut = StrutParams {
        hydraulic_area_m2,
        pneumatic_area_m2,
        orifice,
        extension_orifice_area_m2,
        discharge_coefficient,
        extension_discharge_coefficient,
        wahi_discharge,
        oil_density_kg_m3,
        oil_viscosity_pa_s,
        snubber,
        band_pass,
        hp_chamber,
        active_control,
        air_volume_m3,
        air_pressure_abs_pa,
        atmospheric_pressure_pa,
        polytropic_exponent,
        max_stroke_m,
        end_stop_stiffness_n_per_m,
        end_stop_damping_n_s_per_m,
        inclination_rad,
        axle_to_lower_bearing_m,
        // The plain keys, read next from their declaration.
        ..StrutParams::default()
    };
    scalars::read_strut(sec, &mut strut)?;
    // The static bearing frictions default to the kinetic ones.
    strut.upper_bearing_static_friction =
        sec.number_in("upper_bearing_static_friction", fraction)?.unwrap_or(strut.upper_bearing_friction);
    strut.lower_bearing_static_friction =
        sec.number_in("lower_bearing_static_friction", fraction)?.unwrap_or(strut.lower_bearing_friction);
    Ok(strut)
}

/// `discharge_law`: "constant" (the default: `discharge_coefficient` and
/// `extension_discharge_coefficient`) or "wahi" (C_d1 from Re, Z and the direction, Wahi
/// eqs. (24)-(30), which needs `orifice_length`, `compression_kinetic_heads` and the orifice's
/// hydraulic diameter). Keys of the other law are errors, not silently ignored.
fn read_discharge_law(sec: &Section, orifice: &OrificeTable) -> Result<Option<WahiDischarge>, GearError> {
    let law = if sec.has("discharge_law") {
        sec.require_choice("discharge_law", &["constant", "wahi"])?
    } else {
        "constant".to_string()
    };
    if law == "constant" {
        for name in ["orifice_length", "compression_kinetic_heads"] {
            if sec.has(name) {
                let problem = "is only used with discharge_law = \"wahi\": add that, or remove this key";
                return Err(sec.bad(sec.key(name), problem));
            }
        }
        return Ok(None);
    }
    for name in ["discharge_coefficient", "extension_discharge_coefficient"] {
        if sec.has(name) {
            let problem = "is not used with discharge_law = \"wahi\" (C_d1 follows from the Reynolds number, the \
                           orifice's length/width and the flow direction): remove it";
            return Err(sec.bad(sec.key(name), problem));
        }
    }
    if orifice.diameter_m == 0.0 {
        let problem = "discharge_law = \"wahi\" needs the orifice's hydraulic diameter: give the pin as \
                       orifice_diameter with pin_diameter or clearance instead of area";
        return Err(sec.bad(sec.key("metering_pin.area"), problem));
    }
    let orifice_length = sec.require_quantity("orifice_length")?;
    let orifice_length_m = sec.check(&orifice_length, Bound::Positive)?;
    // Wahi's K = f3(Re/Z) is not tabulated: a constant with no default.
    let compression_kinetic_heads = sec.require_number("compression_kinetic_heads", Bound::Positive)?;
    Ok(Some(WahiDischarge { orifice_length_m, compression_kinetic_heads }))
}

/// `oil_viscosity` (dynamic) or `oil_kinematic_viscosity` (times the density), Pa s; 0 when
/// neither is given.
fn read_viscosity(sec: &Section, oil_density_kg_m3: f64) -> Result<f64, GearError> {
    if let Some(v) = sec.quantity("oil_viscosity")? {
        if sec.has("oil_kinematic_viscosity") {
            let problem = "give either oil_viscosity (dynamic) or oil_kinematic_viscosity, not both";
            return Err(sec.bad(&v.key, problem));
        }
        return sec.check(&v, Bound::Positive);
    }
    match sec.quantity("oil_kinematic_viscosity")? {
        Some(v) => Ok(sec.check(&v, Bound::Positive)? * oil_density_kg_m3),
        None => Ok(0.0),
    }
}

/// Default laminar pressure of the valve's square-root laws, Pa: below 1 % of the smallest
/// pressure difference the report works with (its 35 psi null), where the regularized law is
/// within 3e-5 of the exact one.
const DEFAULT_LAMINAR_PRESSURE_PA: f64 = 1.0e3;

/// `[strut.band_pass]`: the valve's chambers, bleeds, plunger and spring. Every area, volume
/// and the plunger's mass must be positive; the preload is what holds the plunger on its seat,
/// so it must be positive, and a preload needs a spring to set it.
fn read_band_pass(bp: &Section) -> Result<BandPass, GearError> {
    let positive = |name: &str| -> Result<f64, GearError> { bp.check(&bp.require_quantity(name)?, Bound::Positive) };
    let bulk_modulus_pa = positive("bulk_modulus")?;
    let dynamic_volume = read_dynamic_volume(bp)?;
    let control_volume_m3 = positive("control_volume")?;
    let inlet_area_m2 = positive("inlet_area")?;
    let outlet_area_m2 = positive("outlet_area")?;
    let valve_gain_m = positive("valve_gain")?;
    let relief_area_m2 = match bp.quantity("relief_area")? {
        Some(v) => bp.check(&v, Bound::NonNegative)?,
        None => 0.0,
    };
    let plunger_area_m2 = positive("plunger_area")?;
    let plunger_mass_kg = positive("plunger_mass")?;
    let spring_rate_n_per_m = match bp.quantity("spring_rate")? {
        Some(v) => bp.check(&v, Bound::NonNegative)?,
        None => 0.0,
    };
    let preload_n = match bp.quantity("preload")? {
        Some(v) => bp.check(&v, Bound::NonNegative)?,
        None => {
            return Err(
                bp.missing("preload", "preload = \"100 lb\" (the spring force that holds the plunger on its seat)")
            );
        }
    };
    if preload_n == 0.0 {
        let problem = "must be positive: the preload holds the plunger on its seat, and without it the valve has no \
                       closed position (it floats open at any P1 > P3)";
        return Err(bp.bad(bp.key("preload"), problem));
    }
    if spring_rate_n_per_m == 0.0 {
        let problem = "is missing or 0, but preload is given: a preload is the force of a compressed spring, so give \
                       its rate (spring_rate = \"100 lb/in\")";
        return Err(bp.bad(bp.key("spring_rate"), problem));
    }
    let cd = Bound::Range { lo: 0.0, lo_open: true, hi: 2.0, hi_open: false };
    let discharge_coefficient = bp.require_number("discharge_coefficient", cd)?;
    let laminar_pressure_pa = match bp.quantity("laminar_pressure")? {
        Some(v) => bp.check(&v, Bound::Positive)?,
        None => DEFAULT_LAMINAR_PRESSURE_PA,
    };
    let locked = read_switch(bp, "locked", "the valve works", "the plunger held on its seat")?;
    // Eq. (12): the plunger's mode on the control chamber's oil spring and its own.
    let stiffness = bulk_modulus_pa * plunger_area_m2 * plunger_area_m2 / control_volume_m3 + spring_rate_n_per_m;
    let critical = 2.0 * (stiffness * plunger_mass_kg).sqrt();
    let plunger_damping_n_s_per_m = match (bp.quantity("damping")?, bp.number("damping_ratio")?) {
        (Some(_), Some(_)) => {
            return Err(bp.bad(bp.key("damping"), "give either damping or damping_ratio, not both"));
        }
        (Some(v), None) => bp.check(&v, Bound::NonNegative)?,
        (None, Some(_)) => critical * bp.require_number("damping_ratio", Bound::NonNegative)?,
        (None, None) => {
            return Err(bp.missing(
                "damping_ratio",
                "damping_ratio = 0.1 (of critical on the plunger's mode, eq. 12; the report's 10 %) or damping = \"1 lb*s/in\"",
            ));
        }
    };
    Ok(BandPass {
        bulk_modulus_pa,
        dynamic_volume,
        control_volume_m3,
        inlet_area_m2,
        outlet_area_m2,
        valve_gain_m,
        relief_area_m2,
        plunger_area_m2,
        plunger_mass_kg,
        spring_rate_n_per_m,
        preload_n,
        plunger_damping_n_s_per_m,
        discharge_coefficient,
        laminar_pressure_pa,
        locked,
    })
}

/// `[strut.hp_chamber]`: a piston area, a gas volume and a gauge precharge (over
/// `atmospheric_pa`), all positive, the polytropic exponent in [1, 2] (default 1, the report's
/// isothermal gas), and the stroke at which the tube reaches the piston.
fn read_hp_chamber(hp: &Section, atmospheric_pa: f64) -> Result<HpChamber, GearError> {
    let positive = |name: &str| -> Result<f64, GearError> { hp.check(&hp.require_quantity(name)?, Bound::Positive) };
    let piston_area_m2 = positive("piston_area")?;
    let gas_volume_m3 = positive("gas_volume")?;
    let precharge_abs_pa = positive("precharge")? + atmospheric_pa;
    let polytropic_exponent = hp
        .number_in("polytropic_exponent", Bound::Range { lo: 1.0, lo_open: false, hi: 2.0, hi_open: false })?
        .unwrap_or(1.0);
    let contact_stroke_m = positive("contact_stroke")?;
    let blocked = read_switch(hp, "blocked", "the oil pushes the piston", "the blocking valve: only the tube does")?;
    Ok(HpChamber { piston_area_m2, gas_volume_m3, precharge_abs_pa, polytropic_exponent, contact_stroke_m, blocked })
}

/// `[strut.active_control]` (NASA TN D-8080 §3.6), or `None` with `enabled = 0` (every key is
/// still read and checked, so that a campaign's switch finds a mistake in either state). The
/// limit force is required (the control holds the wing force to it), the pressures are
/// absolute and the accumulator's must be below the reservoir's, the sensor's period and the
/// spool's gains positive. The designed impulse is 1/2 limit x ramp time: the momentum the ramp
/// takes out of the upper mass, so that it comes to rest as the limit reaches roll-out.
fn read_active_control(ac: &Section) -> Result<Option<ActiveControl>, GearError> {
    let positive = |name: &str| -> Result<f64, GearError> { ac.check(&ac.require_quantity(name)?, Bound::Positive) };
    let non_negative = |name: &str, default: f64| -> Result<f64, GearError> {
        ac.quantity(name)?.map_or(Ok(default), |v| ac.check(&v, Bound::NonNegative))
    };
    let enabled = match ac.number_in("enabled", Bound::Range { lo: 0.0, lo_open: false, hi: 1.0, hi_open: false })? {
        None => true,
        Some(v) if v == 0.0 || v == 1.0 => v == 1.0,
        Some(v) => {
            return Err(ac.bad(ac.key("enabled"), format!("must be 0 (the passive strut) or 1 (the control), got {v}")));
        }
    };
    if !ac.has("limit_force") {
        return Err(ac.missing(
            "limit_force",
            "limit_force = \"4825 lbf\" (the wing force the control holds: TN D-8080's m z0'^2 / (2 s_avail))",
        ));
    }
    let limit_force_n = positive("limit_force")?;
    let tolerance_n = non_negative("tolerance", 0.0)?;
    let rollout_limit_n = match ac.quantity("rollout_limit")? {
        Some(v) => v.v,
        None => 0.0,
    };
    let rollout_tolerance_n = non_negative("rollout_tolerance", tolerance_n)?;
    let ramp_time_s = positive("ramp_time")?;
    let bleed_area_m2 = positive("bleed_area")?;
    let injection_area_m2 = positive("injection_area")?;
    let cd = Bound::Range { lo: 0.0, lo_open: true, hi: 2.0, hi_open: false };
    let discharge_coefficient = ac.require_number("discharge_coefficient", cd)?;
    let accumulator_pressure_pa = positive("accumulator_pressure")?;
    let reservoir_pressure = ac.require_quantity("reservoir_pressure")?;
    let reservoir_pressure_pa = ac.check(&reservoir_pressure, Bound::Positive)?;
    if accumulator_pressure_pa >= reservoir_pressure_pa {
        let problem = format!(
            "is {}, not above accumulator_pressure ({} Pa): the high-pressure reservoir injects and the low-pressure \
             accumulator takes the bleed",
            reservoir_pressure.shown,
            sig4(accumulator_pressure_pa)
        );
        return Err(ac.bad(&reservoir_pressure.key, problem));
    }
    let line_loss_heads = ac.number_in("line_loss_heads", Bound::NonNegative)?.unwrap_or(0.0);
    let line_area_m2 = match ac.quantity("line_area")? {
        Some(v) => ac.check(&v, Bound::Positive)?,
        None => bleed_area_m2.max(injection_area_m2),
    };
    let head_m = ac.quantity("head")?.map_or(0.0, |v| v.v);
    let stroke_rate_span_mps = positive("stroke_rate_span")?;
    let force_time_s = positive("force_time")?;
    let sensor_omega_rad_s = 2.0 * PI / positive("sensor_period")?;
    let sensor_damping_ratio = ac.require_number("sensor_damping_ratio", Bound::Positive)?;
    Ok(enabled.then_some(ActiveControl {
        limit_force_n,
        tolerance_n,
        rollout_limit_n,
        rollout_tolerance_n,
        ramp_time_s,
        designed_impulse_n_s: 0.5 * (limit_force_n - rollout_limit_n) * ramp_time_s,
        bleed_area_m2,
        injection_area_m2,
        discharge_coefficient,
        accumulator_pressure_pa,
        reservoir_pressure_pa,
        line_loss_heads,
        line_area_m2,
        head_m,
        stroke_rate_span_mps,
        force_time_s,
        sensor_omega_rad_s,
        sensor_damping_ratio,
    }))
}

/// An optional switch `name`: 0 (`off`, the default) or 1 (`on`), a number rather than a
/// boolean so that a campaign can scatter it.
fn read_switch(sec: &Section, name: &str, off: &str, on: &str) -> Result<bool, GearError> {
    match sec.number_in(name, Bound::Range { lo: 0.0, lo_open: false, hi: 1.0, hi_open: false })? {
        None => Ok(false),
        Some(v) if v == 0.0 || v == 1.0 => Ok(v == 1.0),
        Some(v) => Err(sec.bad(sec.key(name), format!("must be 0 ({off}) or 1 ({on}), got {v}"))),
    }
}

/// The dynamic chamber's volume: a constant (`dynamic_volume`) or a table against stroke
/// (`dynamic_volume_table`, from stroke 0, at most `MAX_VOLUME_POINTS` points).
fn read_dynamic_volume(bp: &Section) -> Result<VolumeTable, GearError> {
    let mut t = VolumeTable { len: 1, stroke_m: [0.0; MAX_VOLUME_POINTS], volume_m3: [0.0; MAX_VOLUME_POINTS] };
    match (bp.has("dynamic_volume"), bp.has("dynamic_volume_table")) {
        (true, true) => Err(bp.bad(bp.key("dynamic_volume"), "give either dynamic_volume or dynamic_volume_table, not both")),
        (false, false) => Err(bp.missing(
            "dynamic_volume",
            "dynamic_volume = \"200 in^3\" or dynamic_volume_table = { stroke = [\"0 in\", ...], volume = [\"385 in^3\", ...] }",
        )),
        (true, false) => {
            t.volume_m3[0] = bp.check(&bp.require_quantity("dynamic_volume")?, Bound::Positive)?;
            Ok(t)
        }
        (false, true) => {
            let table = bp.require_table("dynamic_volume_table")?;
            let stroke = table.require_quantities("stroke")?;
            let volume = table.require_quantities("volume")?;
            if stroke.len() != volume.len() {
                let problem = format!("has {} points but stroke has {}: give one per stroke", volume.len(), stroke.len());
                return Err(table.bad(table.key("volume"), problem));
            }
            if !(2..=MAX_VOLUME_POINTS).contains(&stroke.len()) {
                let problem = format!("needs 2 to {MAX_VOLUME_POINTS} points, got {}", stroke.len());
                return Err(table.bad(table.key("stroke"), problem));
            }
            if stroke[0].v != 0.0 {
                return Err(table.bad(&stroke[0].key, format!("the first stroke must be 0, got {}", stroke[0].shown)));
            }
            t.len = stroke.len();
            for i in 0..stroke.len() {
                if i > 0 && stroke[i].v <= stroke[i - 1].v {
                    return Err(table.bad(&stroke[i].key, "must be larger than the stroke before it"));
                }
                t.stroke_m[i] = stroke[i].v;
                t.volume_m3[i] = table.check(&volume[i], Bound::Positive)?;
            }
            Ok(t)
        }
    }
}

/// `[strut.snubber]`: the annulus area and, for each direction, the holes' total area, count and
/// length; `discharge_law` "merritt" (the default, Wahi eq. (32)) or "constant" with
/// `discharge_coefficient`.
fn read_snubber(sn: &Section) -> Result<Snubber, GearError> {
    let area = |name: &str| -> Result<f64, GearError> { sn.check(&sn.require_quantity(name)?, Bound::Positive) };
    let annulus_area_m2 = area("annulus_area")?;
    let law = if sn.has("discharge_law") {
        sn.require_choice("discharge_law", &["merritt", "constant"])?
    } else {
        "merritt".to_string()
    };
    let merritt = law == "merritt";
    let path = |dir: &str| -> Result<SnubberPath, GearError> {
        let area_m2 = area(&format!("{dir}_orifice_area"))?;
        let (count_key, length_key) = (format!("{dir}_orifice_count"), format!("{dir}_orifice_length"));
        if !merritt {
            if let Some(k) = [&count_key, &length_key].into_iter().find(|k| sn.has(k)) {
                let problem = "is only used with the snubber's Merritt law: remove it, or the discharge_law";
                return Err(sn.bad(sn.key(k), problem));
            }
            return Ok(SnubberPath { area_m2, count: 1.0, length_m: 0.0 });
        }
        let count = sn.require_number(&count_key, Bound::Positive)?;
        if count.fract() != 0.0 {
            return Err(sn.bad(sn.key(&count_key), format!("must be a whole number of holes, got {count}")));
        }
        let length_m = sn.check(&sn.require_quantity(&length_key)?, Bound::Positive)?;
        Ok(SnubberPath { area_m2, count, length_m })
    };
    let (compression, extension) = (path("compression")?, path("extension")?);
    let discharge_coefficient = if merritt {
        if sn.has("discharge_coefficient") {
            let problem = "is not used with the snubber's Merritt law (C_d2 follows from the Reynolds number): \
                           remove it, or set discharge_law = \"constant\"";
            return Err(sn.bad(sn.key("discharge_coefficient"), problem));
        }
        None
    } else {
        let cd = Bound::Range { lo: 0.0, lo_open: true, hi: 2.0, hi_open: false };
        Some(sn.require_number("discharge_coefficient", cd)?)
    };
    if annulus_area_m2 <= compression.area_m2.max(extension.area_m2) {
        let problem = format!(
            "must exceed the snubber's orifice areas ({} and {} m^2): the holes drain the annulus, so they \
             must be smaller than it",
            sig4(compression.area_m2),
            sig4(extension.area_m2)
        );
        return Err(sn.bad(sn.key("annulus_area"), problem));
    }
    Ok(Snubber { annulus_area_m2, compression, extension, discharge_coefficient })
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
    let mut table = OrificeTable {
        len: stroke.len(),
        stroke_m: [0.0; MAX_PIN_POINTS],
        area_m2: [0.0; MAX_PIN_POINTS],
        diameter_m: area.orifice_diameter_m,
    };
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
    /// The hole's diameter D_0, m (0 when the pin is given by its areas).
    orifice_diameter_m: f64,
}

impl PinAreas {
    fn len(&self) -> usize {
        self.values.len()
    }
}

/// `area = [...]`, or the annulus `pi/4 (orifice_diameter^2 - pin_diameter^2)` at each point,
/// the pin given by its diameter or by the diametral clearance (d = D_0 - clearance); exactly
/// one of the forms. A pin as wide as its orifice would close it: an error here, not a division
/// by zero in the hydraulic force.
fn pin_areas(pin: &Section) -> Result<PinAreas, GearError> {
    let diameters = pin.has("orifice_diameter") || pin.has("pin_diameter") || pin.has("clearance");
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
            Ok(PinAreas { key: pin.key("area"), values, orifice_diameter_m: 0.0 })
        }
        (false, true) => {
            let hole = pin.require_quantity("orifice_diameter")?;
            let d_hole = pin.check(&hole, Bound::Positive)?;
            if pin.has("pin_diameter") && pin.has("clearance") {
                let problem = "give either pin_diameter or clearance (orifice_diameter - pin_diameter), not both";
                return Err(pin.bad(pin.key("clearance"), problem));
            }
            if pin.has("clearance") {
                return pin_clearances(pin, &hole, d_hole);
            }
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
                values.push(finite_area(pin, &hole, PI / 4.0 * (d_hole * d_hole - d_pin * d_pin))?);
            }
            Ok(PinAreas { key: pin.key("pin_diameter"), values, orifice_diameter_m: d_hole })
        }
    }
}

/// The annulus of each diametral clearance Delta D in (0, D_0]: A_n = pi/4 Delta D (2 D_0 -
/// Delta D), Wahi eq. (22) [S].
fn pin_clearances(pin: &Section, hole: &Val, d_hole: f64) -> Result<PinAreas, GearError> {
    let clearances = pin.require_quantities("clearance")?;
    let mut values = Vec::with_capacity(clearances.len());
    for c in &clearances {
        let dd = pin.check(c, Bound::Positive)?;
        if dd > d_hole {
            let problem = format!(
                "the clearance ({}) exceeds the orifice_diameter ({hole_shown}): the clearance is orifice_diameter \
                 - pin_diameter, at most the hole itself",
                c.shown,
                hole_shown = hole.shown
            );
            return Err(pin.bad(&c.key, problem));
        }
        values.push(finite_area(pin, hole, PI / 4.0 * dd * (2.0 * d_hole - dd))?);
    }
    Ok(PinAreas { key: pin.key("clearance"), values, orifice_diameter_m: d_hole })
}

/// A net area from the hole's diameter, if it is a finite number (a hole of 1e300 in is not).
fn finite_area(pin: &Section, hole: &Val, area_m2: f64) -> Result<f64, GearError> {
    if area_m2.is_finite() {
        Ok(area_m2)
    } else {
        Err(pin.bad(&hole.key, format!("{} gives a net orifice area beyond any number: give a real hole", hole.shown)))
    }
}
