//! `--set KEY=VALUE` overrides of gear-file keys, applied to the parsed TOML before it is read.
//!
//! KEY is dotted (`strut.discharge_coefficient`, `mass.upper_kg`, `tire.loading.1.exponent` for
//! an entry of an array of tables); the landing keys (`sink_rate_mps`, `sink_rate`,
//! `lift_factor`, `forward_speed_mps`, `forward_speed`) may be written without `landing.`.
//! Setting one form of a key removes the other forms of it from the file (`mass.upper_kg`
//! replaces `upper = "2411 lb"`), and `strut.orifice_area` and `strut.metering_pin` replace each
//! other. VALUE is a TOML value if it parses as one (`0.7`, `"gauge"`, `[0, 0.1]`), else a bare
//! string, so `strut.orifice_area=0.08 in^2` works. An unknown KEY is an error with a hint.

use std::path::Path;

use toml::{Table, Value};

use super::dimension::Dimension;
use super::error::GearError;
use super::quantity::parse_quantity;
use super::schema::{self, Field, Form, Kind};

/// Splits `KEY=VALUE` at the first `=`, trimming both sides.
///
/// ```
/// use touchdown::gear::split_assignment;
/// let (k, v) = split_assignment("strut.orifice_area = 0.08 in^2").unwrap();
/// assert_eq!((k.as_str(), v.as_str()), ("strut.orifice_area", "0.08 in^2"));
/// assert!(split_assignment("lift_factor").is_err());
/// ```
pub fn split_assignment(s: &str) -> Result<(String, String), GearError> {
    let bad = || GearError::BadAssignment { arg: s.to_string() };
    let (key, value) = s.split_once('=').ok_or_else(bad)?;
    let key = key.trim();
    if key.is_empty() {
        return Err(bad());
    }
    Ok((key.to_string(), value.trim().to_string()))
}

/// The TOML value of an override's VALUE: a TOML value if it parses, else a bare string.
pub(crate) fn override_value(text: &str) -> Value {
    let text = text.trim();
    text.parse::<Value>().unwrap_or_else(|_| Value::String(text.to_string()))
}

/// Applies `overrides` in order to the parsed gear file `root`.
pub(crate) fn apply_overrides(root: &mut Table, overrides: &[(String, String)], path: &Path) -> Result<(), GearError> {
    for (key, value) in overrides {
        apply_one(root, key.trim(), override_value(value), path)?;
    }
    Ok(())
}

/// Applies typed `values` (dotted KEY, TOML value) in order to the parsed gear file `root`: the
/// campaign inputs, with the semantics of `--set`.
pub(crate) fn apply_values(root: &mut Table, values: &[(String, Value)], path: &Path) -> Result<(), GearError> {
    for (key, value) in values {
        apply_one(root, key, value.clone(), path)?;
    }
    Ok(())
}

/// Removes every form of `field` and of the fields of its group from `table`.
fn remove_forms(table: &mut Table, fields: &[Field], field: &Field) {
    let same = |f: &Field| f.name == field.name || (!field.group.is_empty() && f.group == field.group);
    for f in fields.iter().filter(|f| same(f)) {
        for (k, _) in f.forms() {
            table.remove(&k);
        }
    }
}

fn apply_one(root: &mut Table, key: &str, value: Value, path: &Path) -> Result<(), GearError> {
    let unknown = || GearError::UnknownKey {
        path: path.to_path_buf(),
        key: key.to_string(),
        hint: schema::hint_for_dotted(key),
        from_set: true,
    };
    let bad = |problem: String| GearError::BadValue { path: path.to_path_buf(), key: format!("--set {key}"), problem };
    let mut segs: Vec<&str> = key.split('.').collect();
    if segs.iter().any(|s| s.is_empty()) {
        return Err(unknown());
    }
    if segs.len() == 1 && schema::find(schema::LANDING, segs[0]).is_some() {
        segs.insert(0, "landing");
    }
    let (mut fields, mut cur, mut i) = (schema::TOP, root, 0);
    loop {
        let seg = segs[i];
        let (field, _) = schema::find(fields, seg).ok_or_else(unknown)?;
        let here = segs[..=i].join(".");
        if i + 1 == segs.len() {
            remove_forms(cur, fields, field);
            cur.insert(seg.to_string(), value);
            return Ok(());
        }
        match field.kind {
            Kind::Table(sub) => {
                if !field.group.is_empty() {
                    // setting strut.metering_pin.* replaces strut.orifice_area
                    let keep = cur.remove(seg);
                    remove_forms(cur, fields, field);
                    if let Some(v) = keep {
                        cur.insert(seg.to_string(), v);
                    }
                }
                let entry = cur.entry(seg.to_string()).or_insert_with(|| Value::Table(Table::new()));
                cur = match entry {
                    Value::Table(t) => t,
                    _ => {
                        return Err(bad(format!("{here} in the file is not a table, so it has no keys to set")));
                    }
                };
                fields = sub;
                i += 1;
            }
            Kind::Tables(sub) => {
                let example = format!("{here}.0.{}", sub[0].name);
                let index = segs.get(i + 1).and_then(|s| s.parse::<usize>().ok());
                let (Some(index), true) = (index, i + 2 < segs.len()) else {
                    return Err(bad(format!("{here} is an array of tables: set a key of one entry, as in {example}")));
                };
                let Some(Value::Array(items)) = cur.get_mut(seg) else {
                    return Err(bad(format!("the file has no {here} array to set an entry of")));
                };
                let len = items.len();
                cur = match items.get_mut(index) {
                    Some(Value::Table(t)) => t,
                    _ => {
                        return Err(bad(format!(
                            "{here} has {len} tables in the file (indices from 0), so no entry {index}"
                        )));
                    }
                };
                fields = sub;
                i += 2;
            }
            Kind::Quantities(dim) if i + 2 == segs.len() => {
                let index = segs[i + 1].parse::<usize>().map_err(|_| {
                    bad(format!("{here} is an array: set one of its numbers by index (from 0), as {here}.0"))
                })?;
                return set_element(cur, field, (seg, index), dim, value).map_err(bad);
            }
            _ => {
                return Err(bad(format!("{here} is a value, not a table, so it has no keys to set")));
            }
        }
    }
}

/// Sets number `index` of the array of quantities `field` (written as `seg`, whose form gives
/// the unit of a plain number: SI for the bare name) in whichever form `table` holds the array:
/// a string with the SI unit where the file gives values with units, a number in the unit of
/// an SI-suffixed form.
fn set_element(
    table: &mut Table,
    field: &Field,
    (seg, index): (&str, usize),
    dim: Dimension,
    value: Value,
) -> Result<(), String> {
    let factor = |form: Form| match form {
        Form::Si(f) => f,
        Form::Bare => 1.0,
    };
    let given = field.forms().into_iter().find(|(k, _)| k == seg).map_or(Form::Bare, |(_, f)| f);
    let here = format!("{}.{index}", field.name);
    let si = match &value {
        Value::Float(x) => x * factor(given),
        Value::Integer(n) => *n as f64 * factor(given),
        Value::String(s) => parse_quantity(s, dim).map_err(|e| format!("{here}: {}", e.describe(None)))?,
        _ => return Err(format!("{here}: expected a number or a quantity with its unit")),
    };
    let Some((key, form)) = field.forms().into_iter().find(|(k, _)| matches!(table.get(k), Some(Value::Array(_))))
    else {
        return Err(format!("the file has no {} array to set a number of", field.name));
    };
    let Some(Value::Array(items)) = table.get_mut(&key) else { unreachable!("found as an array above") };
    let len = items.len();
    let slot =
        items.get_mut(index).ok_or_else(|| format!("{key} has {len} values (indices from 0), so no value {index}"))?;
    *slot = match form {
        Form::Bare if dim != Dimension::Dimensionless => Value::String(format!("{si:?} {}", dim.si_unit())),
        _ => Value::Float(si / factor(form)),
    };
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn applied(file: &str, sets: &[(&str, &str)]) -> Result<Table, GearError> {
        let mut t: Table = file.parse().expect("test toml");
        let sets: Vec<(String, String)> = sets.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
        apply_overrides(&mut t, &sets, Path::new("g.toml"))?;
        Ok(t)
    }

    #[test]
    fn split_assignment_forms() {
        assert_eq!(split_assignment("lift_factor=0.667").unwrap(), ("lift_factor".into(), "0.667".into()));
        assert_eq!(split_assignment("a=b=c").unwrap(), ("a".into(), "b=c".into()));
        assert!(matches!(split_assignment("=3"), Err(GearError::BadAssignment { .. })));
        assert!(matches!(split_assignment("x"), Err(GearError::BadAssignment { .. })));
    }

    #[test]
    fn values_parse_as_toml_or_bare_strings() {
        assert_eq!(override_value("0.7"), Value::Float(0.7));
        assert_eq!(override_value("1094"), Value::Integer(1094));
        assert_eq!(override_value("\"gauge\""), Value::String("gauge".into()));
        assert_eq!(override_value("gauge"), Value::String("gauge".into()));
        assert_eq!(override_value("0.08 in^2"), Value::String("0.08 in^2".into()));
        assert!(matches!(override_value("[0, 0.1]"), Value::Array(a) if a.len() == 2));
    }

    #[test]
    fn one_form_replaces_the_others() {
        let t = applied("[mass]\nupper = \"2411 lb\"\nlower = \"131 lb\"", &[("mass.upper_kg", "1094")]).unwrap();
        let mass = t["mass"].as_table().unwrap();
        assert_eq!(mass.get("upper"), None);
        assert_eq!(mass["upper_kg"], Value::Integer(1094));
        assert_eq!(mass["lower"], Value::String("131 lb".into()));
    }

    #[test]
    fn orifice_area_and_metering_pin_replace_each_other() {
        let file = "[strut]\nmetering_pin = { stroke_m = [0, 0.1], area_m2 = [1e-4, 5e-5] }";
        let t = applied(file, &[("strut.orifice_area", "0.08 in^2")]).unwrap();
        let strut = t["strut"].as_table().unwrap();
        assert_eq!(strut.get("metering_pin"), None);
        assert_eq!(strut["orifice_area"], Value::String("0.08 in^2".into()));
        let t = applied("[strut]\norifice_area_m2 = 5e-5", &[("strut.metering_pin.stroke_m", "[0, 0.2]")]).unwrap();
        let strut = t["strut"].as_table().unwrap();
        assert_eq!(strut.get("orifice_area_m2"), None);
        assert!(strut["metering_pin"]["stroke_m"].is_array());
    }

    #[test]
    fn landing_keys_at_top_level_create_the_table() {
        let t = applied("name = \"x\"", &[("sink_rate_mps", "2.7"), ("lift_factor", "0.667")]).unwrap();
        assert_eq!(t["landing"]["sink_rate_mps"], Value::Float(2.7));
        assert_eq!(t["landing"]["lift_factor"], Value::Float(0.667));
        let t = applied("[landing]\nsink_rate = \"8.86 ft/s\"", &[("landing.sink_rate_mps", "3")]).unwrap();
        assert_eq!(t["landing"].as_table().unwrap().get("sink_rate"), None);
    }

    #[test]
    fn array_entries_by_index() {
        let file = "[tire]\nloading = [{ coefficient = \"1 lb\", exponent = 1.0 }, { coefficient = \"2 lb\", exponent = 2.0 }]";
        let t = applied(file, &[("tire.loading.1.exponent", "2.5")]).unwrap();
        assert_eq!(t["tire"]["loading"][1]["exponent"], Value::Float(2.5));
        let e = applied(file, &[("tire.loading.2.exponent", "2.5")]).unwrap_err();
        assert!(e.to_string().contains("has 2 tables"), "{e}");
        let e = applied(file, &[("tire.loading.exponent", "2.5")]).unwrap_err();
        assert!(e.to_string().contains("tire.loading.0.coefficient"), "{e}");
    }

    #[test]
    fn pin_knots_by_index_in_the_files_form() {
        let file = "[strut]\nmetering_pin = { stroke = [\"0 in\", \"1 in\"], area = [\"0.1 in^2\", \"0.2 in^2\"] }";
        let t = applied(file, &[("strut.metering_pin.area.1", "3e-5")]).unwrap();
        assert_eq!(t["strut"]["metering_pin"]["area"][1], Value::String("3e-5 m^2".into()));
        let t = applied(file, &[("strut.metering_pin.area_m2.0", "4e-5")]).unwrap();
        assert_eq!(t["strut"]["metering_pin"]["area"][0], Value::String("4e-5 m^2".into()));
        let si = "[strut]\nmetering_pin = { stroke_m = [0, 0.1], area_m2 = [1e-4, 5e-5] }";
        let t = applied(si, &[("strut.metering_pin.area.1", "0.0775 in^2")]).unwrap();
        let a = t["strut"]["metering_pin"]["area_m2"][1].as_float().unwrap();
        assert!((a - 0.0775 * 0.0254 * 0.0254).abs() < 1e-18, "{a}");
        let e = applied(file, &[("strut.metering_pin.area.2", "3e-5")]).unwrap_err();
        assert!(e.to_string().contains("area has 2 values (indices from 0), so no value 2"), "{e}");
        let e = applied(file, &[("strut.metering_pin.area.x", "3e-5")]).unwrap_err();
        assert!(e.to_string().contains("set one of its numbers by index"), "{e}");
        let e = applied("[strut]\norifice_area = \"0.1 in^2\"", &[("strut.metering_pin.area.0", "3e-5")]).unwrap_err();
        assert!(e.to_string().contains("no area array"), "{e}");
    }

    #[test]
    fn unknown_override_keys_get_a_hint() {
        let e = applied("", &[("strut.dischage_coefficient", "0.7")]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "g.toml: --set strut.dischage_coefficient: unknown key; did you mean \"strut.discharge_coefficient\"?"
        );
        let e = applied("", &[("upper_kg", "1000")]).unwrap_err();
        assert!(e.to_string().contains("did you mean \"mass.upper_kg\""), "{e}");
        let e = applied("", &[("mass.upper_kg.x", "1")]).unwrap_err();
        assert!(e.to_string().contains("is a value, not a table"), "{e}");
        assert!(matches!(applied("", &[("strut..x", "1")]), Err(GearError::UnknownKey { from_set: true, .. })));
    }
}
