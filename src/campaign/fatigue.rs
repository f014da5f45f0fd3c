//! The `[fatigue]` table of a campaign file, read and checked: the wing fatigue estimate of
//! TN D-8080 §5.3 (`fatigue::life`).
//!
//! ```toml
//! [fatigue]
//! reference_stress = "241 MPa"        # the wing stress at reference_wing_force
//! reference_wing_force = "29.0 kN"    # the wing force at which the wing sees it
//! sn_exponent = 5                     # m of N = A sigma^-m
//! sn_coefficient = "2.76e46 Pa^5"     # A, a pressure unit to the power m
//! ```
//!
//! A campaign with this table also writes `fatigue.json` (`output::fatigue`). An airplane
//! campaign's table names its load column too (`read_airplane_fatigue`):
//!
//! ```toml
//! [fatigue]
//! load = "left_main_peak_strut_force_n"   # the load at the wing attachment, per landing
//! ```

use std::path::Path;

use toml::Value;

use super::distributions::{closest, show};
use super::error::CampaignError;
use crate::fatigue::WingFatigue;
use crate::gear::{Dimension, parse_quantity, unit_in_si};
use crate::output::fatigue::FatigueColumns;

/// The keys of `[fatigue]`.
const KEYS: [&str; 4] = ["reference_stress", "reference_wing_force", "sn_exponent", "sn_coefficient"];

/// The error about `[fatigue]`'s `key` ("" for the table) in the campaign file `path`.
fn bad(path: &Path, key: &str, problem: String) -> CampaignError {
    CampaignError::Bad {
        path: path.to_path_buf(),
        key: if key.is_empty() { "fatigue".into() } else { format!("fatigue.{key}") },
        problem,
    }
}

/// Reads `[fatigue]` of the campaign file `path`.
pub(crate) fn read_fatigue(path: &Path, value: &Value) -> Result<WingFatigue, CampaignError> {
    read_law(path, value, &KEYS)
}

/// Reads an airplane campaign's `[fatigue]` of the campaign file `path`: the law, and `load`,
/// one of `loads` (the load columns of the airplane's gears, each with its gear's stroke column).
pub(crate) fn read_airplane_fatigue(
    path: &Path,
    value: &Value,
    loads: &[FatigueColumns],
) -> Result<(WingFatigue, FatigueColumns), CampaignError> {
    let keys: Vec<&str> = std::iter::once("load").chain(KEYS).collect();
    let fatigue = read_law(path, value, &keys)?;
    let names: Vec<&str> = loads.iter().map(|c| c.load.as_str()).collect();
    let example = format!("load = \"{}\"", names.first().copied().unwrap_or("left_main_peak_strut_force_n"));
    let columns = match value.get("load") {
        Some(Value::String(load)) => loads.iter().find(|c| c.load == *load).cloned().ok_or_else(|| {
            let hint = closest(&names, load).map_or(String::new(), |c| format!("did you mean \"{c}\"? "));
            bad(
                path,
                "load",
                format!("\"{load}\" is no load column of this airplane; {hint}it has {}", names.join(", ")),
            )
        })?,
        Some(v) => {
            return Err(bad(
                path,
                "load",
                format!("expected a column's name in quotes, such as {example}, got {}", show(v)),
            ));
        }
        None => {
            return Err(bad(
                path,
                "load",
                format!("missing: add {example}, the column whose peak each landing's cycle has"),
            ));
        }
    };
    Ok((fatigue, columns))
}

/// The law of `[fatigue]` (the table `value`, whose keys are `keys`).
fn read_law(path: &Path, value: &Value, keys: &[&str]) -> Result<WingFatigue, CampaignError> {
    let bad = |key: &str, problem: String| bad(path, key, problem);
    let Value::Table(t) = value else {
        return Err(bad("", format!("expected a table [fatigue] with {}, got {}", keys.join(", "), show(value))));
    };
    if let Some(k) = t.keys().find(|k| !keys.contains(&k.as_str())) {
        let hint = closest(keys, k).map_or(String::new(), |c| format!("did you mean \"{c}\"? "));
        return Err(bad(k, format!("unknown key; {hint}[fatigue] has {}", keys.join(", "))));
    }
    let text = |key: &str, example: &str| -> Result<String, CampaignError> {
        match t.get(key) {
            Some(Value::String(s)) => Ok(s.clone()),
            Some(v) => Err(bad(
                key,
                format!("expected a value with its unit in quotes, such as {key} = {example}, got {}", show(v)),
            )),
            None => Err(bad(key, format!("missing: add {key} = {example}"))),
        }
    };
    let positive = |key: &str, v: f64, example: &str| -> Result<f64, CampaignError> {
        if v > 0.0 { Ok(v) } else { Err(bad(key, format!("must be above 0, such as {key} = {example}"))) }
    };
    let quantity = |key: &str, dim: Dimension, example: &str| -> Result<f64, CampaignError> {
        let v = parse_quantity(&text(key, example)?, dim).map_err(|e| bad(key, e.to_string()))?;
        positive(key, v, example)
    };
    let reference_stress_pa = quantity("reference_stress", Dimension::Pressure, "\"241 MPa\"")?;
    let reference_wing_force_n = quantity("reference_wing_force", Dimension::Force, "\"29.0 kN\"")?;
    let sn_exponent = match t.get("sn_exponent") {
        Some(Value::Integer(i)) => positive("sn_exponent", *i as f64, "5")?,
        Some(Value::Float(x)) if x.is_finite() => positive("sn_exponent", *x, "5")?,
        Some(v) => {
            return Err(bad(
                "sn_exponent",
                format!("expected a plain number, such as sn_exponent = 5, got {}", show(v)),
            ));
        }
        None => return Err(bad("sn_exponent", "missing: add sn_exponent = 5".into())),
    };
    let example = format!("\"2.76e46 Pa^{}\"", shown(sn_exponent));
    let coefficient = text("sn_coefficient", &example)?;
    let sn_coefficient = coefficient_in_si(&coefficient, sn_exponent).map_err(|p| bad("sn_coefficient", p))?;
    let sn_coefficient = positive("sn_coefficient", sn_coefficient, &example)?;
    Ok(WingFatigue { reference_stress_pa, reference_wing_force_n, sn_coefficient, sn_exponent })
}

/// An exponent as written (`5`, not `5.0`).
fn shown(m: f64) -> String {
    if m.fract() == 0.0 { format!("{m:.0}") } else { format!("{m}") }
}

/// The S-N coefficient `text` ("2.76e46 Pa^5", "1.79e27 psi^5") in Pa^m: its unit must be a
/// pressure unit to the power `m`, the law's exponent, since A = N sigma^m. The unit parser
/// (`gear::quantity`) knows only whole powers of the dimensions it names, so the power is read
/// here and the base unit there.
fn coefficient_in_si(text: &str, m: f64) -> Result<f64, String> {
    let example = format!("\"2.76e46 Pa^{}\"", shown(m));
    let t = text.trim();
    let split = t.find(|c: char| c.is_ascii_alphabetic() && c != 'e' && c != 'E').unwrap_or(t.len());
    // "2.76e46Pa^5": the number ends where a letter other than the exponent's e starts.
    let (number, unit) = (t[..split].trim(), t[split..].trim());
    let value: f64 = number.parse().map_err(|_| format!("\"{t}\" does not start with a number: write {example}"))?;
    if unit.is_empty() {
        return Err(format!("\"{t}\" has no unit: A is in a pressure unit to the power sn_exponent, write {example}"));
    }
    let (base, power) = unit.split_once('^').unwrap_or((unit, "1"));
    let power: f64 =
        power.trim().parse().map_err(|_| format!("\"{unit}\": the power is not a number: write {example}"))?;
    let (factor, what) = unit_in_si(base.trim()).map_err(|e| format!("\"{unit}\": {e}"))?;
    if what != Dimension::Pressure.noun() {
        return Err(format!(
            "\"{base}\" is {what}, not a pressure: A is in a pressure unit to the power sn_exponent, write {example}"
        ));
    }
    if power != m {
        return Err(format!(
            "\"{unit}\" is a pressure to the power {}, but sn_exponent = {}: A = N sigma^m is in Pa^{}",
            shown(power),
            shown(m),
            shown(m)
        ));
    }
    let v = value * factor.powf(m);
    if v.is_finite() { Ok(v) } else { Err(format!("\"{t}\" is not a finite number in Pa^{}", shown(m))) }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(body: &str) -> Result<WingFatigue, String> {
        let t: toml::Table = format!("[fatigue]\n{body}").parse().unwrap();
        read_fatigue(Path::new("c.toml"), &t["fatigue"]).map_err(|e| e.to_string())
    }

    const FULL: &str = "reference_stress = \"241 MPa\"\nreference_wing_force = \"29 kN\"\nsn_exponent = 5\nsn_coefficient = \"2.76e46 Pa^5\"\n";

    #[test]
    fn a_full_table_reads_in_si() {
        let f = read(FULL).unwrap();
        assert_eq!((f.reference_stress_pa, f.reference_wing_force_n, f.sn_exponent), (241e6, 29e3, 5.0));
        assert!((f.sn_coefficient / 2.76e46 - 1.0).abs() < 1e-15);
        // The TN's legible mantissa: 1.8e27 psi^5 (digest §5.3) is 2.8e46 Pa^5.
        let psi = read(&FULL.replace("2.76e46 Pa^5", "1.8e27 psi^5")).unwrap();
        assert!((psi.sn_coefficient / 2.805e46 - 1.0).abs() < 1e-3, "{}", psi.sn_coefficient);
        let mpa = read(&FULL.replace("2.76e46 Pa^5", "2.76e16 MPa^5")).unwrap();
        assert!((mpa.sn_coefficient / 2.76e46 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn bad_values_name_the_key() {
        for (from, to, want) in [
            ("sn_exponent = 5", "sn_exponent = 0", "fatigue.sn_exponent: must be above 0"),
            ("sn_exponent = 5", "sn_exponent = -5", "fatigue.sn_exponent: must be above 0"),
            ("2.76e46 Pa^5", "-2.76e46 Pa^5", "fatigue.sn_coefficient: must be above 0"),
            ("2.76e46 Pa^5", "0 Pa^5", "fatigue.sn_coefficient: must be above 0"),
            ("2.76e46 Pa^5", "2.76e46 Pa^4", "fatigue.sn_coefficient: \"Pa^4\" is a pressure to the power 4"),
            ("2.76e46 Pa^5", "2.76e46", "fatigue.sn_coefficient: \"2.76e46\" has no unit"),
            ("2.76e46 Pa^5", "2.76e46 m^5", "not a pressure"),
            ("reference_stress = \"241 MPa\"\n", "", "fatigue.reference_stress: missing"),
            ("reference_wing_force = \"29 kN\"\n", "", "fatigue.reference_wing_force: missing"),
            ("\"29 kN\"", "\"0 kN\"", "fatigue.reference_wing_force: must be above 0"),
            ("\"241 MPa\"", "\"241 kN\"", "fatigue.reference_stress:"),
            ("sn_exponent = 5\n", "", "fatigue.sn_exponent: missing"),
            ("sn_exponent = 5", "sn_exponent = \"5\"", "fatigue.sn_exponent: expected a plain number"),
            ("sn_exponent = 5", "sn_exponnent = 5", "fatigue.sn_exponnent: unknown key; did you mean \"sn_exponent\"?"),
        ] {
            let e = read(&FULL.replace(from, to)).unwrap_err();
            assert!(e.contains(want), "{from} -> {to}: {e}");
        }
        let t: toml::Table = "fatigue = 3".parse().unwrap();
        let e = read_fatigue(Path::new("c.toml"), &t["fatigue"]).unwrap_err().to_string();
        assert!(e.contains("fatigue: expected a table"), "{e}");
    }
}
