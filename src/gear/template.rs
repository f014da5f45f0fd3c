//! A gear file read once, and the per-case setters of campaign inputs.
//!
//! A campaign changes a few keys of one gear file in every case. Reading the TOML again per case
//! costs more than the landing itself, so each input key is resolved once, to a `Setter` that
//! writes an SI number straight into `GearParams` or `LandingConditions`. Derived values follow
//! the reader's rules exactly: the extension discharge coefficient follows the compression one,
//! the static bearing friction the kinetic one, the end stop the masses and the stroke, and a
//! gauge air pressure the atmosphere, unless the gear file gives them. Keys without a setter of
//! their own (the tire curve, the diameter a power-law tire is scaled by) go through the reader
//! per case: exact, and slower.
//!
//! A campaign value is applied with the semantics of `touchdown case --set KEY=VALUE`
//! (`apply_exact` is that path; a test holds the fast path to it).

use std::path::Path;

use toml::{Table, Value};

use super::dimension::Dimension;
use super::error::GearError;
use super::file::{GearFile, parse_table, read_file};
use super::overrides::apply_values;
use super::reader::Section;
use super::scalars;
use super::schema::{self, Form, Kind};
use super::strut::{default_end_stop_damping, default_end_stop_stiffness};
use crate::input::InputKind;
use crate::model::params::{GearParams, LandingConditions, OrificeTable};

/// Landing conditions where neither the gear file nor the campaign gives them: level lift,
/// no forward speed (the defaults of `touchdown case`).
const LANDING_DEFAULTS: LandingConditions =
    LandingConditions { sink_rate_mps: 0.0, lift_factor: 1.0, forward_speed_mps: 0.0 };

/// Keys written straight into the parameters, by their place in the schema.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Fast {
    /// A plain key of `scalars`, by its index there.
    Plain(usize),
    SinkRate,
    LiftFactor,
    ForwardSpeed,
    UpperMass,
    LowerMass,
    HydraulicArea,
    PneumaticArea,
    OrificeArea,
    ExtensionOrificeArea,
    DischargeCoefficient,
    ExtensionDischargeCoefficient,
    OilDensity,
    OilViscosity,
    OilKinematicViscosity,
    OrificeLength,
    CompressionKineticHeads,
    AirVolume,
    AirPressure,
    AtmosphericPressure,
    PolytropicExponent,
    MaxStroke,
    EndStopStiffness,
    EndStopDamping,
    Inclination,
    AxleToLowerBearing,
    UpperBearingStaticFriction,
    LowerBearingStaticFriction,
    RollingRadius,
    /// `strut.active_control.enabled`: the file's control (read with the file) or none; only
    /// for a file whose control is on, so that its parameters were read.
    ActiveControlEnabled,
}

impl Fast {
    /// The fast setter of the schema place `table.name`, if it has one.
    fn of(place: &str) -> Option<Fast> {
        use Fast::*;
        if let Some(i) = scalars::index_of(place) {
            return Some(Plain(i));
        }
        Some(match place {
            "landing.sink_rate" => SinkRate,
            "strut.active_control.enabled" => ActiveControlEnabled,
            "landing.lift_factor" => LiftFactor,
            "landing.forward_speed" => ForwardSpeed,
            "mass.upper" => UpperMass,
            "mass.lower" => LowerMass,
            "strut.hydraulic_area" => HydraulicArea,
            "strut.pneumatic_area" => PneumaticArea,
            "strut.orifice_area" => OrificeArea,
            "strut.extension_orifice_area" => ExtensionOrificeArea,
            "strut.discharge_coefficient" => DischargeCoefficient,
            "strut.extension_discharge_coefficient" => ExtensionDischargeCoefficient,
            "strut.oil_density" => OilDensity,
            "strut.oil_viscosity" => OilViscosity,
            "strut.oil_kinematic_viscosity" => OilKinematicViscosity,
            "strut.orifice_length" => OrificeLength,
            "strut.compression_kinetic_heads" => CompressionKineticHeads,
            "strut.air_volume" => AirVolume,
            "strut.air_pressure" => AirPressure,
            "strut.atmospheric_pressure" => AtmosphericPressure,
            "strut.polytropic_exponent" => PolytropicExponent,
            "strut.max_stroke" => MaxStroke,
            "strut.end_stop_stiffness" => EndStopStiffness,
            "strut.end_stop_damping" => EndStopDamping,
            "strut.inclination" => Inclination,
            "strut.axle_to_lower_bearing" => AxleToLowerBearing,
            "strut.upper_bearing_static_friction" => UpperBearingStaticFriction,
            "strut.lower_bearing_static_friction" => LowerBearingStaticFriction,
            "tire.rolling_radius" => RollingRadius,
            _ => return None,
        })
    }
}

/// One campaign input key, resolved against the gear-file schema.
#[derive(Clone, Debug)]
pub struct Setter {
    key: String,
    dimension: Dimension,
    /// Factor from the key's own unit to SI; `None` for the bare name of a quantity, whose
    /// values carry units and are kept in SI.
    factor: Option<f64>,
    /// The key as a `--set` in the key's own unit (bare quantity names become their SI form).
    override_key: String,
    /// The parameter set, by its schema place (`landing.sink_rate`, `tire.loading.#.exponent`
    /// with the index), whatever the key's form.
    parameter: String,
    fast: Option<Fast>,
    /// Every form of the key's field, as the gear file may give it (`upper`, `upper_kg`).
    forms: Vec<String>,
}

impl Setter {
    /// The key as written in the campaign.
    pub fn key(&self) -> &str {
        &self.key
    }

    /// What the key measures.
    pub fn dimension(&self) -> Dimension {
        self.dimension
    }

    /// Whether values of this key are strings with a unit (`strut.orifice_area = "0.08 in^2"`)
    /// rather than plain numbers (`strut.orifice_area_m2`, `strut.discharge_coefficient`).
    pub fn takes_units(&self) -> bool {
        self.factor.is_none() && self.dimension != Dimension::Dimensionless
    }

    /// The unit in which this key's values are sampled and written: the SI unit, or degrees for
    /// a `_deg` key; "" for a plain number.
    pub fn unit(&self) -> &'static str {
        match self.factor {
            Some(f) if f != 1.0 => "deg",
            _ => self.dimension.si_unit(),
        }
    }

    /// A value in the key's unit, in SI.
    pub fn to_si(&self, v: f64) -> f64 {
        self.factor.map_or(v, |f| v * f)
    }

    /// The gear parameter or landing condition set, whatever the key's form (`sink_rate` and
    /// `sink_rate_mps` both give `landing.sink_rate`).
    pub fn parameter(&self) -> &str {
        &self.parameter
    }

    /// Whether this input sets the sink rate.
    pub fn sets_sink_rate(&self) -> bool {
        self.fast == Some(Fast::SinkRate)
    }

    /// Whether this input has a setter of its own (else each case goes through the reader).
    pub fn is_fast(&self) -> bool {
        self.fast.is_some()
    }

    /// The key in its SI form, for numbers in SI (`strut.orifice_area_m2`; an array element's
    /// index stays last, `strut.metering_pin.area_m2.3`).
    pub fn si_key(&self) -> String {
        let suffix = self.dimension.si_suffix();
        match self.key.rsplit_once('.') {
            Some((head, i)) if i.parse::<usize>().is_ok() => format!("{head}{suffix}.{i}"),
            _ => format!("{}{suffix}", self.key),
        }
    }

    /// Where a value of this key goes in the gear file: the path of its table (array entries
    /// by index), the key written (the SI form for a bare quantity name, whose values are SI)
    /// and every form of the field, which it replaces. For a key of one value, not an element
    /// of an array (`strut.metering_pin.area.3`).
    pub fn place_in_file(&self) -> (Vec<String>, String, Vec<String>) {
        let (table, leaf) = self.override_key.rsplit_once('.').unwrap_or(("", &self.override_key));
        let table = table.split('.').filter(|s| !s.is_empty()).map(str::to_string).collect();
        (table, leaf.to_string(), self.forms.clone())
    }
}

/// Which derived values the gear file leaves to their defaults.
#[derive(Clone, Copy, Debug)]
struct Derived {
    extension_discharge_coefficient: bool,
    upper_bearing_static_friction: bool,
    lower_bearing_static_friction: bool,
    end_stop_stiffness: bool,
    end_stop_damping: bool,
    /// `air_pressure_reference = "gauge"`.
    gauge: bool,
    /// `oil_kinematic_viscosity`, m^2/s, when the file gives the viscosity that way: the dynamic
    /// viscosity then follows the density.
    kinematic_viscosity_m2_s: Option<f64>,
}

/// A gear file, read and checked once, ready for per-case inputs.
#[derive(Clone, Debug)]
pub struct GearTemplate {
    file: GearFile,
    table: Table,
    derived: Derived,
    /// `strut.air_pressure` as the file gives it (gauge or absolute), Pa.
    air_pressure_pa: f64,
}

impl GearTemplate {
    /// Reads the gear file at `path`.
    pub fn load(path: &Path) -> Result<Self, GearError> {
        let text = crate::input::read(path, InputKind::Gear)
            .and_then(crate::input::text)
            .map_err(|source| GearError::Io { path: path.to_path_buf(), source })?;
        Self::parse(&text, path)
    }

    /// Reads a gear file from `text`; `path` names it in messages.
    pub fn parse(text: &str, path: &Path) -> Result<Self, GearError> {
        let table = parse_table(text, path)?;
        let file = read_file(&table, path)?;
        let top = Section::top(path, &table);
        let strut = top.require_table("strut")?;
        let absent = |name: &str| !strut.has(name);
        let derived = Derived {
            extension_discharge_coefficient: absent("extension_discharge_coefficient"),
            upper_bearing_static_friction: absent("upper_bearing_static_friction"),
            lower_bearing_static_friction: absent("lower_bearing_static_friction"),
            end_stop_stiffness: absent("end_stop_stiffness"),
            end_stop_damping: absent("end_stop_damping"),
            gauge: strut.text("air_pressure_reference")?.as_deref() == Some("gauge"),
            kinematic_viscosity_m2_s: strut.quantity("oil_kinematic_viscosity")?.map(|v| v.v),
        };
        let air_pressure_pa = strut.require_quantity("air_pressure")?.v;
        Ok(GearTemplate { file, table, derived, air_pressure_pa })
    }

    /// The gear file as read, without inputs.
    pub fn file(&self) -> &GearFile {
        &self.file
    }

    /// The landing of a case without inputs: the gear file's `[landing]`, else the defaults
    /// (lift / weight 1, no forward speed).
    pub fn landing(&self) -> LandingConditions {
        self.file.landing.conditions_or(LANDING_DEFAULTS)
    }

    /// Resolves a campaign input key: a landing condition (`sink_rate_mps`, `lift_factor`,
    /// `forward_speed_mps`) or a dotted gear key that holds one number (`mass.upper_kg`,
    /// `strut.orifice_area`, `tire.loading.1.exponent`).
    pub fn setter(&self, key: &str) -> Result<Setter, GearError> {
        let path = &self.file.path;
        let unknown = || GearError::UnknownKey {
            path: path.clone(),
            key: key.to_string(),
            hint: schema::hint_for_dotted(key),
            from_set: false,
        };
        let bad = |problem: String| GearError::BadValue { path: path.clone(), key: key.to_string(), problem };
        let mut segs: Vec<&str> = key.split('.').collect();
        if segs.iter().any(|s| s.is_empty()) {
            return Err(unknown());
        }
        if segs.len() == 1 && schema::find(schema::LANDING, segs[0]).is_some() {
            segs.insert(0, "landing");
        }
        let (mut fields, mut i) = (schema::TOP, 0);
        let (mut place, mut written) = (Vec::new(), Vec::new());
        loop {
            let seg = segs[i];
            let (field, form) = schema::find(fields, seg).ok_or_else(unknown)?;
            let here = segs[..=i].join(".");
            if i + 1 == segs.len() {
                let (dimension, factor, leaf) = match (field.kind, form) {
                    (Kind::Number, _) => (Dimension::Dimensionless, Some(1.0), seg.to_string()),
                    (Kind::Quantity(d), Form::Si(f)) => (d, Some(f), seg.to_string()),
                    (Kind::Quantity(d), Form::Bare) => (d, None, field.si_key()),
                    _ => {
                        return Err(bad(format!(
                            "{here} does not hold one number, so a campaign cannot sample it; give an input \
                             key that holds a number or a quantity"
                        )));
                    }
                };
                place.push(field.name);
                written.push(leaf);
                let fast = Fast::of(&place.join("."))
                    .filter(|f| *f != Fast::ActiveControlEnabled || self.file.gear.strut.active_control.is_some());
                let parameter = place
                    .iter()
                    .zip(&written)
                    .map(|(p, w)| if *p == "#" { w.as_str() } else { p })
                    .collect::<Vec<_>>()
                    .join(".");
                // An entry that the file's array lacks is refused here, by its key, rather than as
                // an invalid gear in every case.
                if place.contains(&"#") {
                    let probe = [(written.join("."), Value::Float(0.0))];
                    if let Err(GearError::BadValue { problem, .. }) =
                        apply_values(&mut self.table.clone(), &probe, path)
                    {
                        return Err(bad(problem));
                    }
                }
                return Ok(Setter {
                    key: key.to_string(),
                    dimension,
                    factor,
                    override_key: written.join("."),
                    parameter,
                    fast,
                    forms: field.forms().into_iter().map(|(k, _)| k).collect(),
                });
            }
            // One number of an array of quantities (a metering pin's knot): `area.3`.
            if let (Kind::Quantities(dimension), Some(index)) = (field.kind, segs.get(i + 1)) {
                let index = index.parse::<usize>().ok().filter(|_| i + 2 == segs.len()).ok_or_else(|| {
                    bad(format!("{here} is an array: give one of its numbers by index (from 0), as {here}.0"))
                })?;
                let factor = match form {
                    Form::Si(f) => Some(f),
                    Form::Bare => None,
                };
                place.push(field.name);
                let parameter = format!("{}.{index}", place.join("."));
                let mut written = written;
                written.push(format!("{seg}.{index}"));
                let override_key = written.join(".");
                let probe = [(override_key.clone(), Value::Float(0.0))];
                if let Err(GearError::BadValue { problem, .. }) = apply_values(&mut self.table.clone(), &probe, path) {
                    return Err(bad(problem));
                }
                return Ok(Setter {
                    key: key.to_string(),
                    dimension,
                    factor,
                    override_key,
                    parameter,
                    fast: None,
                    forms: Vec::new(),
                });
            }
            place.push(field.name);
            written.push(seg.to_string());
            match field.kind {
                Kind::Table(sub) => {
                    fields = sub;
                    i += 1;
                }
                Kind::Tables(sub) => {
                    let example = format!("{here}.0.{}", sub[0].name);
                    let Some(index) = segs.get(i + 1).filter(|_| i + 2 < segs.len()) else {
                        return Err(bad(format!(
                            "{here} is an array of tables: give a key of one entry, as {example}"
                        )));
                    };
                    if index.parse::<usize>().is_err() {
                        return Err(bad(format!(
                            "{here} is an array of tables: give a key of one entry, as {example}"
                        )));
                    }
                    place.push("#");
                    written.push(index.to_string());
                    fields = sub;
                    i += 2;
                }
                _ => return Err(bad(format!("{here} is a value, not a table, so it has no keys"))),
            }
        }
    }

    /// The value that the gear file (with its defaults) gives the key, in the key's unit; for a
    /// key without a fast setter, the value the file writes (`written_value`). `None` for a key
    /// of a law the gear does not use, or that the file does not give.
    pub fn value(&self, s: &Setter) -> Option<f64> {
        let (gear, landing) = (&self.file.gear, self.landing());
        let (m, st, t) = (&gear.mass, &gear.strut, &gear.tire);
        let Some(fast) = s.fast else { return self.written_value(s) };
        let si = match fast {
            Fast::Plain(i) => *scalars::SCALARS[i].field(&mut gear.clone()),
            Fast::SinkRate => landing.sink_rate_mps,
            Fast::LiftFactor => landing.lift_factor,
            Fast::ForwardSpeed => landing.forward_speed_mps,
            Fast::UpperMass => m.upper_kg,
            Fast::LowerMass => m.lower_kg,
            Fast::HydraulicArea => st.hydraulic_area_m2,
            Fast::PneumaticArea => st.pneumatic_area_m2,
            Fast::OrificeArea if st.orifice.len == 1 => st.orifice.area_m2[0],
            Fast::OrificeArea => return None,
            Fast::ExtensionOrificeArea => st.extension_orifice_area_m2?,
            Fast::DischargeCoefficient => st.discharge_coefficient,
            Fast::ExtensionDischargeCoefficient => st.extension_discharge_coefficient,
            Fast::OilDensity => st.oil_density_kg_m3,
            Fast::OilViscosity => st.oil_viscosity_pa_s,
            Fast::OilKinematicViscosity => st.oil_viscosity_pa_s / st.oil_density_kg_m3,
            Fast::OrificeLength => st.wahi_discharge.as_ref()?.orifice_length_m,
            Fast::CompressionKineticHeads => st.wahi_discharge.as_ref()?.compression_kinetic_heads,
            Fast::AirVolume => st.air_volume_m3,
            Fast::AirPressure => self.air_pressure_pa,
            Fast::AtmosphericPressure => st.atmospheric_pressure_pa,
            Fast::PolytropicExponent => st.polytropic_exponent,
            Fast::MaxStroke => st.max_stroke_m,
            Fast::EndStopStiffness => st.end_stop_stiffness_n_per_m,
            Fast::EndStopDamping => st.end_stop_damping_n_s_per_m,
            Fast::Inclination => st.inclination_rad,
            Fast::AxleToLowerBearing => st.axle_to_lower_bearing_m,
            Fast::UpperBearingStaticFriction => st.upper_bearing_static_friction,
            Fast::LowerBearingStaticFriction => st.lower_bearing_static_friction,
            Fast::RollingRadius => t.rolling_radius_m,
            Fast::ActiveControlEnabled => f64::from(u8::from(st.active_control.is_some())),
        };
        Some(si / s.to_si(1.0))
    }

    /// The value the gear file writes for a key without a fast setter (a tire regime's
    /// `tire.loading.0.coefficient`), in the key's unit: the number of the key's own form, or the
    /// quantity of its bare form; `None` where the file writes neither.
    fn written_value(&self, s: &Setter) -> Option<f64> {
        let (path, own, forms) = s.place_in_file();
        let mut table = &self.table;
        let mut items: Option<&Vec<Value>> = None;
        for seg in &path {
            let next = match items {
                Some(a) => a.get(seg.parse::<usize>().ok()?)?,
                None => table.get(seg)?,
            };
            match next {
                Value::Table(t) => (table, items) = (t, None),
                Value::Array(a) => items = Some(a),
                _ => return None,
            }
        }
        if items.is_some() {
            return None;
        }
        forms.iter().find_map(|form| match table.get(form)? {
            Value::Float(x) if *form == own => Some(*x),
            Value::Integer(i) if *form == own => Some(*i as f64),
            Value::String(q) => Some(super::parse_quantity(q, s.dimension).ok()? / s.to_si(1.0)),
            _ => None,
        })
    }

    /// The gear and landing of one case: `values[j]` (in `setters[j]`'s unit) applied in order.
    /// Cheap when every setter is fast; otherwise exactly `apply_exact`.
    pub fn apply(&self, setters: &[Setter], values: &[f64]) -> Result<(GearParams, LandingConditions), GearError> {
        let mut gear = self.file.gear;
        let mut landing = self.file.landing.conditions_or(LANDING_DEFAULTS);
        let mut air_pressure_pa = self.air_pressure_pa;
        let mut kinematic_viscosity = self.derived.kinematic_viscosity_m2_s;
        for (s, &v) in setters.iter().zip(values) {
            let Some(fast) = s.fast else {
                return self.apply_exact(setters, values);
            };
            let x = s.to_si(v);
            let (m, st, t) = (&mut gear.mass, &mut gear.strut, &mut gear.tire);
            match fast {
                Fast::Plain(i) => *scalars::SCALARS[i].field(&mut gear) = x,
                Fast::SinkRate => landing.sink_rate_mps = x,
                Fast::LiftFactor => landing.lift_factor = x,
                Fast::ForwardSpeed => landing.forward_speed_mps = x,
                Fast::UpperMass => m.upper_kg = x,
                Fast::LowerMass => m.lower_kg = x,
                Fast::HydraulicArea => st.hydraulic_area_m2 = x,
                Fast::PneumaticArea => st.pneumatic_area_m2 = x,
                Fast::OrificeArea => st.orifice = OrificeTable::constant(x),
                Fast::ExtensionOrificeArea => st.extension_orifice_area_m2 = Some(x),
                Fast::DischargeCoefficient => st.discharge_coefficient = x,
                Fast::ExtensionDischargeCoefficient => st.extension_discharge_coefficient = x,
                Fast::OilDensity => st.oil_density_kg_m3 = x,
                // Setting one form of the viscosity replaces the other (schema group).
                Fast::OilViscosity => {
                    st.oil_viscosity_pa_s = x;
                    kinematic_viscosity = None;
                }
                Fast::OilKinematicViscosity => kinematic_viscosity = Some(x),
                // A key of a law the gear does not use is an error of the reader, which
                // `check_spans` reports before any case runs.
                Fast::OrificeLength => {
                    if let Some(w) = &mut st.wahi_discharge {
                        w.orifice_length_m = x;
                    }
                }
                Fast::CompressionKineticHeads => {
                    if let Some(w) = &mut st.wahi_discharge {
                        w.compression_kinetic_heads = x;
                    }
                }
                Fast::AirVolume => st.air_volume_m3 = x,
                Fast::AirPressure => air_pressure_pa = x,
                Fast::AtmosphericPressure => st.atmospheric_pressure_pa = x,
                Fast::PolytropicExponent => st.polytropic_exponent = x,
                Fast::MaxStroke => st.max_stroke_m = x,
                Fast::EndStopStiffness => st.end_stop_stiffness_n_per_m = x,
                Fast::EndStopDamping => st.end_stop_damping_n_s_per_m = x,
                Fast::Inclination => st.inclination_rad = x,
                Fast::AxleToLowerBearing => st.axle_to_lower_bearing_m = x,
                Fast::UpperBearingStaticFriction => st.upper_bearing_static_friction = x,
                Fast::LowerBearingStaticFriction => st.lower_bearing_static_friction = x,
                Fast::RollingRadius => t.rolling_radius_m = x,
                // 0 or 1; anything else is the reader's error to give.
                Fast::ActiveControlEnabled if x == 0.0 => st.active_control = None,
                Fast::ActiveControlEnabled if x == 1.0 => st.active_control = self.file.gear.strut.active_control,
                Fast::ActiveControlEnabled => return self.apply_exact(setters, values),
            }
        }
        // The defaults of the reader (strut.rs), recomputed from the values of this case.
        let d = self.derived;
        let st = &mut gear.strut;
        if d.extension_discharge_coefficient {
            st.extension_discharge_coefficient = st.discharge_coefficient;
        }
        if d.upper_bearing_static_friction {
            st.upper_bearing_static_friction = st.upper_bearing_friction;
        }
        if d.lower_bearing_static_friction {
            st.lower_bearing_static_friction = st.lower_bearing_friction;
        }
        if d.end_stop_stiffness {
            st.end_stop_stiffness_n_per_m = default_end_stop_stiffness(&gear.mass, st.max_stroke_m);
        }
        if d.end_stop_damping {
            st.end_stop_damping_n_s_per_m = default_end_stop_damping(st.end_stop_stiffness_n_per_m, gear.mass.lower_kg);
        }
        if let Some(nu) = kinematic_viscosity {
            st.oil_viscosity_pa_s = nu * st.oil_density_kg_m3;
        }
        st.air_pressure_abs_pa = if d.gauge { air_pressure_pa + st.atmospheric_pressure_pa } else { air_pressure_pa };
        Ok((gear, landing))
    }

    /// The gear and landing of one case through the reader, as `touchdown case --set` would
    /// give them: every check of the gear file applies.
    pub fn apply_exact(
        &self,
        setters: &[Setter],
        values: &[f64],
    ) -> Result<(GearParams, LandingConditions), GearError> {
        let mut table = self.table.clone();
        // Values are in each key's unit, and a bare quantity name is set through its SI form.
        let sets: Vec<(String, Value)> =
            setters.iter().zip(values).map(|(s, &v)| (s.override_key.clone(), Value::Float(v))).collect();
        apply_values(&mut table, &sets, &self.file.path)?;
        let file = read_file(&table, &self.file.path)?;
        Ok((file.gear, file.landing.conditions_or(LANDING_DEFAULTS)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::params::TireLaw;

    const GEAR: &str = r#"
name = "t"
[mass]
upper = "2411 lb"
lower_kg = 59.4
[strut]
hydraulic_area = "0.04708 ft^2"
pneumatic_area = "0.05761 ft^2"
orifice_area = "0.0005585 ft^2"
discharge_coefficient = 0.9
oil_density = "1.65 slug/ft^3"
air_volume = "0.03545 ft^3"
air_pressure = "43.5 psi"
air_pressure_reference = "gauge"
polytropic_exponent = 1.12
max_stroke = "0.6 ft"
upper_bearing_friction = 0.05
[tire]
model = "power_law"
diameter = "27 in"
loading = [{ coefficient = "78.6e3 lb", exponent = 1.34 }]
"#;

    fn template(extra: &str) -> GearTemplate {
        let text = GEAR.replace("[tire]", &format!("{extra}\n[tire]"));
        GearTemplate::parse(&text, Path::new("t.toml")).unwrap()
    }

    /// The fast path gives the reader's gear, whether the file leaves the derived values to
    /// their defaults or gives them.
    #[test]
    fn fast_setters_follow_the_readers_defaults() {
        let keys = [
            "sink_rate_mps",
            "mass.upper_kg",
            "mass.lower",
            "strut.discharge_coefficient",
            "strut.max_stroke_m",
            "strut.air_pressure",
            "strut.atmospheric_pressure_pa",
            "strut.upper_bearing_friction",
        ];
        let values = [2.5, 1000.0, 50.0, 0.7, 0.18, 3.1e5, 9.0e4, 0.08];
        for extra in [
            "",
            "extension_discharge_coefficient = 0.5\nend_stop_stiffness = \"1e7 N/m\"\nupper_bearing_static_friction = 0.2",
        ] {
            let t = template(extra);
            let setters: Vec<Setter> = keys.iter().map(|k| t.setter(k).unwrap()).collect();
            assert!(setters.iter().all(Setter::is_fast));
            let fast = t.apply(&setters, &values).unwrap();
            assert_eq!(fast, t.apply_exact(&setters, &values).unwrap(), "extra: {extra:?}");
            let s = fast.0.strut;
            if extra.is_empty() {
                assert_eq!(s.extension_discharge_coefficient, 0.7);
                assert_eq!(s.upper_bearing_static_friction, 0.08);
            } else {
                assert_eq!(s.extension_discharge_coefficient, 0.5);
                assert_eq!(s.upper_bearing_static_friction, 0.2);
            }
            assert_eq!(s.air_pressure_abs_pa, 3.1e5 + 9.0e4, "a gauge pressure plus the atmosphere");
        }
    }

    /// ACOLAG's switch takes the fast path and gives the reader's gear, passive and active, with
    /// another fast key beside it; a value other than 0 or 1 is the reader's error.
    #[test]
    fn the_control_switch_is_fast_and_gives_the_readers_gear() {
        let path = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/campaigns/gears/acolag-active.toml"));
        let t = GearTemplate::parse(&std::fs::read_to_string(path).unwrap(), path).unwrap();
        let setters: Vec<Setter> =
            ["strut.active_control.enabled", "mass.upper_kg"].iter().map(|k| t.setter(k).unwrap()).collect();
        assert!(setters.iter().all(Setter::is_fast));
        for enabled in [0.0, 1.0] {
            let values = [enabled, 1000.0];
            let fast = t.apply(&setters, &values).unwrap();
            assert_eq!(fast, t.apply_exact(&setters, &values).unwrap(), "enabled = {enabled}");
            assert_eq!(fast.0.strut.active_control.is_some(), enabled == 1.0);
        }
        assert!(t.apply(&setters, &[0.5, 1000.0]).is_err());
    }

    /// The viscosity keys of Wahi's law: the fast path gives the reader's gear, and a kinematic
    /// viscosity follows the case's density.
    #[test]
    fn viscosity_setters_follow_the_reader() {
        let wahi = "discharge_law = \"wahi\"\norifice_length = \"0.25 in\"\ncompression_kinetic_heads = 1.2\n";
        let text = GEAR
            .replace("discharge_coefficient = 0.9\n", wahi)
            .replace("[tire]", "oil_kinematic_viscosity = \"14 cSt\"\n[tire]");
        let t = GearTemplate::parse(&text, Path::new("t.toml")).unwrap();
        for keys in [
            &["strut.oil_density_kg_m3", "strut.oil_kinematic_viscosity_m2_s"][..],
            &["strut.oil_density_kg_m3"],
            &["strut.oil_viscosity", "strut.orifice_length_m", "strut.compression_kinetic_heads"],
        ] {
            let setters: Vec<Setter> = keys.iter().map(|k| t.setter(k).unwrap()).collect();
            assert!(setters.iter().all(Setter::is_fast));
            let values = if keys[0] == "strut.oil_viscosity" { vec![0.02, 0.01, 1.4] } else { vec![900.0, 5e-5] };
            let values = &values[..keys.len()];
            let fast = t.apply(&setters, values).unwrap();
            assert_eq!(fast, t.apply_exact(&setters, values).unwrap(), "{keys:?}");
        }
        let s = t.apply(&[t.setter("strut.oil_density_kg_m3").unwrap()], &[900.0]).unwrap().0.strut;
        assert!((s.oil_viscosity_pa_s - 14e-6 * 900.0).abs() < 1e-15, "nu rho with the case's density");
    }

    /// Every plain key of the table has a setter of its own, whichever form it is given in.
    #[test]
    fn plain_keys_are_fast() {
        let t = template("");
        for s in scalars::SCALARS {
            for (form, _) in s.schema_field().forms() {
                let key = format!("{}.{form}", s.place.table());
                assert!(t.setter(&key).unwrap().is_fast(), "{key}");
            }
        }
    }

    /// Keys without a setter of their own go through the reader, and so do its checks.
    #[test]
    fn other_keys_go_through_the_reader() {
        let t = template("");
        let s = t.setter("tire.loading.0.exponent").unwrap();
        assert!(!s.is_fast());
        let (gear, _) = t.apply(std::slice::from_ref(&s), &[1.5]).unwrap();
        let TireLaw::Segments { loading, .. } = gear.tire.law else { panic!("a segment tire") };
        assert_eq!(loading[0].r, 1.5);
        let cd = t.setter("strut.discharge_coefficient").unwrap();
        assert!(t.apply_exact(&[cd], &[2.5]).unwrap_err().to_string().contains("must be in (0, 2]"));
    }

    /// The file's value of a key, in the key's unit: what a fit starts from.
    #[test]
    fn values_of_the_file_in_the_keys_units() {
        let t = template("");
        let value = |key: &str| t.value(&t.setter(key).unwrap());
        assert_eq!(value("strut.discharge_coefficient"), Some(0.9));
        assert_eq!(value("mass.upper_kg"), Some(2411.0 * crate::units::LB));
        assert_eq!(value("strut.max_stroke"), Some(0.6 * crate::units::FT));
        assert_eq!(value("strut.upper_bearing_static_friction"), Some(0.05), "the default: the kinetic value");
        assert_eq!(value("strut.lower_bearing_fit_force_n"), Some(0.0));
        assert!((value("strut.inclination_deg").unwrap()).abs() < 1e-15);
        // Keys without a setter of their own: the number or the quantity the file writes.
        assert_eq!(value("tire.loading.0.exponent"), Some(1.34));
        assert!((value("tire.loading.0.coefficient").unwrap() / (78.6e3 * crate::units::LBF) - 1.0).abs() < 1e-15);
        let bleed = t.setter("strut.extension_orifice_area").unwrap();
        assert_eq!(t.value(&bleed), None, "a value the file does not give");
        let s = t.setter("strut.polytropic_exponent").unwrap();
        let (gear, _) = t.apply(std::slice::from_ref(&s), &[t.value(&s).unwrap()]).unwrap();
        assert_eq!(gear, t.file().gear, "the file's value applied gives the file's gear");
    }

    #[test]
    fn keys_resolve_with_their_units() {
        let t = template("");
        let a = t.setter("strut.orifice_area").unwrap();
        assert!(a.takes_units() && a.unit() == "m^2" && a.parameter() == "strut.orifice_area");
        let d = t.setter("strut.inclination_deg").unwrap();
        assert!(!d.takes_units() && d.unit() == "deg" && (d.to_si(180.0) - std::f64::consts::PI).abs() < 1e-15);
        assert_eq!(t.setter("sink_rate").unwrap().parameter(), t.setter("sink_rate_mps").unwrap().parameter());
        let e = t.setter("strut.dischage_coefficient").unwrap_err().to_string();
        assert!(e.contains("did you mean \"strut.discharge_coefficient\""), "{e}");
        assert!(t.setter("tire.model").unwrap_err().to_string().contains("does not hold one number"));
        assert!(t.setter("tire.loading.exponent").unwrap_err().to_string().contains("tire.loading.0.coefficient"));
    }
}
