//! Whole-file tests of the gear reader: forms, defaults, conversions, errors and overrides.

use std::path::Path;

use super::*;
use crate::model::params::TireLaw;
use crate::units::{FT, G, INCH, LB, LBF, SLUG};

/// The NACA 1154 drop-test gear as in the brief, with a two-regime power-law tire.
const BASE: &str = r#"
name = "naca1154"
description = "test gear"

[mass]
upper = "2411 lb"
lower = "131 lb"

[strut]
hydraulic_area = "0.04708 ft^2"
pneumatic_area = "0.05761 ft^2"
orifice_area = "0.0005585 ft^2"
discharge_coefficient = 0.9
oil_density = "1.65 slug/ft^3"
air_volume = "0.03545 ft^3"
air_pressure = "6264 lb/ft^2"
air_pressure_reference = "absolute"
atmospheric_pressure = "0 Pa"
polytropic_exponent = 1.12
max_stroke = "0.6 ft"
bearing_spacing = "0.5521 ft"
axle_to_lower_bearing = "2.2604 ft"

[tire]
model = "power_law"
diameter = "27 in"
loading = [ { coefficient = "78.6e3 lb", exponent = 1.34 }, { coefficient = "813.6e3 lb", exponent = 2.80 } ]

[tire.hysteresis]
first_unloading_exponent = 9.70
unloading = [ { coefficient = "126.1e3 lb", exponent = 1.73 }, { coefficient = "65.2e3 lb", exponent = 1.34 } ]

[landing]
sink_rate = "8.86 ft/s"
"#;

const PATH: &str = "campaigns/gears/x.toml";

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1e-300)
}

fn parse(text: &str) -> Result<GearFile, GearError> {
    parse_gear(text, Path::new(PATH), &[])
}

fn parse_set(text: &str, sets: &[(&str, &str)]) -> Result<GearFile, GearError> {
    let sets: Vec<_> = sets.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
    parse_gear(text, Path::new(PATH), &sets)
}

/// BASE with the line starting with `old` replaced by `new` ("" deletes it).
fn edit(old: &str, new: &str) -> String {
    let lines: Vec<&str> = BASE.lines().collect();
    assert!(lines.iter().any(|l| l.starts_with(old)), "no line starts with {old}");
    lines.iter().map(|l| if l.starts_with(old) { new } else { l }).collect::<Vec<_>>().join("\n")
}

fn err(text: &str) -> String {
    parse(text).expect_err("should fail").to_string()
}

#[test]
fn base_file_converts_to_si() {
    let g = parse(BASE).unwrap();
    assert_eq!(g.name, "naca1154");
    assert_eq!(g.description.as_deref(), Some("test gear"));
    let (m, s) = (g.gear.mass, g.gear.strut);
    assert!(close(m.upper_kg, 2411.0 * LB) && close(m.lower_kg, 131.0 * LB));
    assert!(close(s.hydraulic_area_m2, 0.04708 * FT * FT));
    assert_eq!(s.orifice.len, 1);
    assert!(close(s.orifice.area_m2[0], 0.0005585 * FT * FT));
    assert!(close(s.oil_density_kg_m3, 1.65 * SLUG / (FT * FT * FT)));
    assert!(close(s.air_pressure_abs_pa, 6264.0 * LBF / (FT * FT)), "lb/ft^2 is read as lbf/ft^2");
    assert_eq!(s.atmospheric_pressure_pa, 0.0);
    assert!(close(s.max_stroke_m, 0.6 * FT));
    assert!(close(s.bearing_spacing_m, 0.5521 * FT));
    // defaults
    assert_eq!(s.extension_orifice_area_m2, None);
    assert_eq!(s.extension_discharge_coefficient, 0.9);
    let k = 1000.0 * (2411.0 + 131.0) * LB * G / (0.6 * FT);
    assert!(close(s.end_stop_stiffness_n_per_m, k));
    assert!(close(s.end_stop_damping_n_s_per_m, (k * 131.0 * LB).sqrt()));
    assert_eq!((s.inclination_rad, s.seal_friction_n, s.upper_bearing_static_friction), (0.0, 0.0, 0.0));
    let t = g.gear.tire;
    assert!(close(t.diameter_m, 27.0 * INCH) && close(t.rolling_radius_m, 13.5 * INCH));
    assert_eq!((t.wheel_inertia_kg_m2, t.skid_friction), (0.0, 0.55));
    assert!(close(g.landing.sink_rate_mps.unwrap(), 8.86 * FT));
    assert_eq!(g.landing.lift_factor, None);
}

#[test]
fn tire_segments_and_break() {
    let g = parse(BASE).unwrap();
    let d = 27.0 * INCH;
    let TireLaw::Segments { len, loading, breaks_m, hysteresis } = g.gear.tire.law else { panic!("segments") };
    assert_eq!(len, 2);
    assert!(close(loading[0].k, 78.6e3 * LBF / d.powf(1.34)));
    assert_eq!((loading[0].z0_m, loading[1].r), (0.0, 2.80));
    assert_eq!(breaks_m[0], 0.0);
    let closed = d * (78.6f64 / 813.6).powf(1.0 / 1.46);
    assert!((breaks_m[1] - closed).abs() <= 1e-12 * closed, "{} vs {closed}", breaks_m[1]);
    assert!((breaks_m[1] / FT - 0.454).abs() < 1e-3);
    let h = hysteresis.expect("hysteresis");
    assert_eq!((h.first_unloading_exponent, h.len), (9.70, 2));
    assert!(close(h.unloading[0].k, 126.1e3 * LBF / d.powf(1.73)));
}

#[test]
fn suffix_and_unit_forms_agree_and_conflict() {
    let a = parse(&edit("upper =", "upper_kg = 1093.6")).unwrap();
    assert_eq!(a.gear.mass.upper_kg, 1093.6);
    let b = parse(&edit("orifice_area =", "orifice_area_m2 = 5.189e-5")).unwrap();
    assert_eq!(b.gear.strut.orifice.area_m2[0], 5.189e-5);
    let c = parse(&edit("max_stroke =", "inclination_deg = 3\nmax_stroke_m = 0.18288")).unwrap();
    assert!(close(c.gear.strut.inclination_rad, 3f64.to_radians()));
    let e = err(&edit("upper =", "upper = \"2411 lb\"\nupper_kg = 1093.6"));
    assert_eq!(e, format!("{PATH}: mass.upper: given twice, as upper and as upper_kg; keep one"));
    let e = err(&edit("upper =", "upper = 2411"));
    assert!(e.starts_with(&format!("{PATH}: mass.upper: expected a mass with a unit")), "{e}");
    let e = err(&edit("upper =", "upper_kg = \"1094 kg\""));
    assert!(e.contains("upper_kg takes a plain number in kg") && e.contains("upper = \"1094 kg\""), "{e}");
}

#[test]
fn dimension_mismatch_names_file_key_and_forms() {
    let e = err(&edit("orifice_area =", "orifice_area = \"3 psi\""));
    assert_eq!(
        e,
        format!(
            "{PATH}: strut.orifice_area: expected an area such as \"0.08 in^2\" or orifice_area_m2 = 5.2e-5, \
             got \"3 psi\" (a pressure)"
        )
    );
}

#[test]
fn unknown_keys_get_hints() {
    let e = err(&edit("orifice_area =", "orifce_area = \"0.08 in^2\""));
    assert_eq!(e, format!("{PATH}: strut.orifce_area: unknown key; did you mean \"orifice_area\"?"));
    let e = err(&format!("{BASE}\n[gaer]\nx = 1"));
    assert!(e.starts_with(&format!("{PATH}: gaer: unknown key")), "{e}");
    let e = err(&edit("description", "description = \"x\"\nsink_rate_mps = 3"));
    assert!(e.contains("did you mean \"landing.sink_rate_mps\" (it belongs in [landing])"), "{e}");
    let e = err(&edit("loading =", "loading = [ { coeficient = \"78.6e3 lb\", exponent = 1.34 } ]"));
    assert!(e.contains("tire.loading[0].coeficient: unknown key; did you mean \"coefficient\"?"), "{e}");
}

#[test]
fn missing_keys_are_named() {
    let e = err(&edit("hydraulic_area", ""));
    assert_eq!(
        e,
        format!(
            "{PATH}: strut.hydraulic_area: missing required key; add hydraulic_area = \"0.08 in^2\" or \
             hydraulic_area_m2 = 5.2e-5 to [strut]"
        )
    );
    let e = err(&edit("discharge_coefficient", ""));
    assert!(
        e.contains(
            "strut.discharge_coefficient: missing required key; add discharge_coefficient = <a number in (0, 2]>"
        ),
        "{e}"
    );
    let e = err(&edit("name =", ""));
    assert!(e.contains(": name: missing required key"), "{e}");
    let e = err(&edit("air_pressure_reference", ""));
    assert!(e.contains("add air_pressure_reference = \"absolute\" or \"gauge\" to [strut]"), "{e}");
    let e = err(&edit("orifice_area", ""));
    assert!(e.contains("strut.orifice_area: missing required key; add orifice_area = \"0.08 in^2\""), "{e}");
    let e = err("name = \"x\"");
    assert!(e.contains("mass: missing required key; add a [mass] table"), "{e}");
}

#[test]
fn nan_and_infinity_are_rejected() {
    let e = err(&edit("discharge_coefficient", "discharge_coefficient = nan"));
    assert_eq!(e, format!("{PATH}: strut.discharge_coefficient: must be a finite number, got NaN"));
    let e = err(&edit("upper =", "upper_kg = inf"));
    assert!(e.contains("mass.upper_kg: must be a finite number"), "{e}");
    let e = err(&edit("upper =", "upper = \"1e999 lb\""));
    assert!(e.contains("is not a finite number"), "{e}");
}

#[test]
fn ranges_and_consistency() {
    let e = err(&edit("discharge_coefficient", "discharge_coefficient = 2.5"));
    assert_eq!(e, format!("{PATH}: strut.discharge_coefficient: must be in (0, 2], got 2.5"));
    let e = err(&edit("lower =", "lower = \"-3 lb\""));
    assert_eq!(e, format!("{PATH}: mass.lower: must be > 0, got \"-3 lb\""));
    let e = err(&edit("air_volume", "air_volume = \"0.03 ft^3\""));
    assert!(e.contains("strut.air_volume: air volume too small for the stroke"), "{e}");
    assert!(e.contains("= 8.495e-4 m^3") && e.contains("= 9.788e-4 m^3"), "both volumes: {e}");
    let e = err(&edit("axle_to_lower_bearing", "axle_to_lower_bearing = \"0.5 ft\""));
    assert!(e.contains("strut.axle_to_lower_bearing: must exceed max_stroke"), "{e}");
    let e = err(&edit("max_stroke", "inclination = \"60 deg\"\nmax_stroke = \"0.6 ft\""));
    assert!(e.contains("strut.inclination: must be between -60 deg and 60 deg"), "{e}");
    let e = err(&edit("air_pressure_reference", "air_pressure_reference = \"abs\""));
    assert!(e.contains("expected \"absolute\" or \"gauge\", got \"abs\""), "{e}");
    let e = err(&edit("sink_rate", "lift_factor = 3"));
    assert!(e.contains("landing.lift_factor: must be in [0, 2], got 3"), "{e}");
}

#[test]
fn gauge_pressure_adds_the_atmosphere() {
    let text = edit("air_pressure_reference", "air_pressure_reference = \"gauge\"");
    let g = parse(&edit("atmospheric_pressure", "")).unwrap();
    assert!(close(g.gear.strut.air_pressure_abs_pa, 6264.0 * LBF / (FT * FT)));
    let g = parse(&text.replace("atmospheric_pressure = \"0 Pa\"\n", "")).unwrap();
    assert!(close(g.gear.strut.air_pressure_abs_pa, 6264.0 * LBF / (FT * FT) + 101325.0));
    assert_eq!(g.gear.strut.atmospheric_pressure_pa, 101325.0);
}

#[test]
fn metering_pin() {
    let pin = "metering_pin = { stroke = [\"0 in\", \"4 in\", \"8 in\"], area = [\"0.10 in^2\", \"0.08 in^2\", \"0.05 in^2\"] }";
    let g = parse(&edit("orifice_area", pin)).unwrap();
    let o = g.gear.strut.orifice;
    assert_eq!(o.len, 3);
    assert!(close(o.stroke_m[2], 8.0 * INCH) && close(o.area_m2[1], 0.08 * INCH * INCH));
    let e = err(&edit("orifice_area", "metering_pin = { stroke_m = [0, 0.1, 0.1], area_m2 = [1e-4, 1e-4, 1e-4] }"));
    assert!(e.contains("strut.metering_pin.stroke_m[2]: must be strictly increasing"), "{e}");
    let e = err(&edit("orifice_area", "metering_pin = { stroke_m = [0.01, 0.1], area_m2 = [1e-4, 1e-4] }"));
    assert!(e.contains("the first stroke must be 0"), "{e}");
    let e = err(&edit("orifice_area", "metering_pin = { stroke_m = [0, 0.1], area_m2 = [1e-4, 0] }"));
    assert!(e.contains("strut.metering_pin.area_m2[1]: must be > 0"), "{e}");
    let e = err(&edit("orifice_area", &format!("orifice_area = \"0.08 in^2\"\n{pin}")));
    assert!(e.contains("give either orifice_area"), "{e}");
}

#[test]
fn metering_pin_by_diameters() {
    let pin = |d: &str| {
        format!(
            "metering_pin = {{ stroke = [\"0 in\", \"8 in\"], orifice_diameter = \"0.5 in\", pin_diameter = [\"0.2 in\", \"{d}\"] }}"
        )
    };
    let g = parse(&edit("orifice_area", &pin("0.4 in"))).unwrap();
    let o = g.gear.strut.orifice;
    let annulus = |d_in: f64| std::f64::consts::PI / 4.0 * (0.25 - d_in * d_in) * INCH * INCH;
    assert!(close(o.area_m2[0], annulus(0.2)) && close(o.area_m2[1], annulus(0.4)), "{o:?}");
    for wide in ["0.5 in", "0.6 in"] {
        let e = err(&edit("orifice_area", &pin(wide)));
        assert!(e.contains("strut.metering_pin.pin_diameter[1]: the pin"), "{e}");
        assert!(e.contains("is not narrower than its orifice"), "{e}");
    }
    let both = pin("0.4 in").replace(" }", ", area = [\"0.1 in^2\", \"0.1 in^2\"] }");
    assert!(err(&edit("orifice_area", &both)).contains("strut.metering_pin.area: give either area"));
    let no_hole = pin("0.4 in").replace("orifice_diameter = \"0.5 in\", ", "");
    assert!(err(&edit("orifice_area", &no_hole)).contains("strut.metering_pin.orifice_diameter: missing required key"));
}

#[test]
fn linear_and_table_tires() {
    let linear = "model = \"linear\"\ndiameter = \"27 in\"\nloading = [ { slope = \"21.3e3 lbf/ft\", intercept = \"-1080 lbf\" }, { slope = \"108.0e3 lbf/ft\", intercept = \"-41.0e3 lbf\" } ]";
    let text = edit("[tire.hysteresis]", "").replace(
        "model = \"power_law\"\ndiameter = \"27 in\"\nloading = [ { coefficient = \"78.6e3 lb\", exponent = 1.34 }, { coefficient = \"813.6e3 lb\", exponent = 2.80 } ]",
        linear,
    );
    let text = text.replace("first_unloading_exponent = 9.70\n", "").replace(
        "unloading = [ { coefficient = \"126.1e3 lb\", exponent = 1.73 }, { coefficient = \"65.2e3 lb\", exponent = 1.34 } ]\n",
        "",
    );
    let g = parse(&text).unwrap();
    let TireLaw::Segments { loading, breaks_m, hysteresis, .. } = g.gear.tire.law else { panic!("segments") };
    assert!(close(loading[0].k, 21.3e3 * LBF / FT) && close(loading[0].z0_m, 1080.0 / 21.3e3 * FT));
    assert_eq!(loading[1].r, 1.0);
    assert!((breaks_m[1] - 39920.0 / 86700.0 * FT).abs() < 1e-12);
    assert_eq!(hysteresis, None);

    let table = "model = \"table\"\ndiameter = \"27 in\"\ndeflection = [\"0 in\", \"1 in\", \"3 in\"]\nforce_n = [0, 5000, 40000]";
    let base_tire = text.replace(linear, table);
    let g = parse(&base_tire).unwrap();
    let TireLaw::Table { len, deflection_m, force_n } = g.gear.tire.law else { panic!("table") };
    assert_eq!((len, force_n[2]), (3, 40000.0));
    assert!(close(deflection_m[2], 3.0 * INCH));
    let e = err(&base_tire.replace("force_n = [0, 5000, 40000]", "force_n = [10, 5000, 40000]"));
    assert!(e.contains("the first point must be (0, 0)"), "{e}");
    let e = err(&base_tire.replace("force_n = [0, 5000, 40000]", "force_n = [0, 5000, 4000]"));
    assert!(e.contains("tire.force_n[2]: must not decrease"), "{e}");
    let e = err(&edit("model =", "model = \"table\""));
    assert!(e.contains("tire.loading: is for model = \"power_law\" or \"linear\""), "{e}");
}

#[test]
fn segments_that_never_meet() {
    let e = err(&edit(
        "loading =",
        "loading = [ { coefficient = \"1e5 lb\", exponent = 1.0 }, { coefficient = \"1e5 lb\", exponent = 1.0 } ]",
    ));
    assert!(e.contains("tire.loading[1]: never meets segment 0"), "{e}");
    let e = err(&edit("loading =", "loading = [ { slope = \"1 N/m\" } ]"));
    assert!(e.contains("tire.loading[0].slope: is for model = \"linear\""), "{e}");
    let e = err(&edit("loading =", "loading = [ { coefficient = \"78.6e3 lb\", exponent = 0 } ]"));
    assert!(e.contains("tire.loading[0].exponent: must be > 0, got 0"), "{e}");
}

#[test]
fn syntax_errors_give_the_line() {
    let text = BASE.replace("polytropic_exponent = 1.12", "polytropic_exponent = = 1.12");
    let line = text.lines().position(|l| l.starts_with("polytropic_exponent")).unwrap() + 1;
    let e = parse(&text).unwrap_err();
    assert!(matches!(e, GearError::Syntax { line: l, .. } if l == line), "{e:?}");
    assert!(e.to_string().starts_with(&format!("{PATH}: line {line}, column")), "{e}");
}

#[test]
fn overrides_in_parse_gear() {
    let g = parse_set(
        BASE,
        &[
            ("strut.discharge_coefficient", "0.7"),
            ("mass.upper_kg", "1094"),
            ("strut.orifice_area", "0.08 in^2"),
            ("sink_rate_mps", "2.7"),
            ("lift_factor", "0.667"),
            ("forward_speed_mps", "40"),
        ],
    )
    .unwrap();
    assert_eq!(g.gear.strut.discharge_coefficient, 0.7);
    assert_eq!(g.gear.strut.extension_discharge_coefficient, 0.7, "extension follows unless given");
    assert_eq!(g.gear.mass.upper_kg, 1094.0);
    assert!(close(g.gear.strut.orifice.area_m2[0], 0.08 * INCH * INCH));
    assert_eq!(
        g.landing,
        LandingSpec { sink_rate_mps: Some(2.7), lift_factor: Some(0.667), forward_speed_mps: Some(40.0) }
    );
    let e = parse_set(BASE, &[("strut.orifce_area", "0.08 in^2")]).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!("{PATH}: --set strut.orifce_area: unknown key; did you mean \"strut.orifice_area\"?")
    );
    let e = parse_set(BASE, &[("strut.orifice_area", "3 psi")]).unwrap_err();
    assert!(e.to_string().contains("got \"3 psi\" (a pressure)"), "{e}");
}

/// Wahi's strut model: the clearance pin, C_d1 law, viscosity and snubber of the shipped
/// example, converted to SI, and each law's keys refused with the other law.
#[test]
fn wahi_strut_keys() {
    let text = include_str!("../../campaigns/gears/wahi-example.toml");
    let s = parse(text).unwrap().gear.strut;
    let (d0, dd) = (0.6 * INCH, 0.0924 * INCH);
    assert!(close(s.orifice.diameter_m, d0));
    assert!(close(s.orifice.area_m2[0], std::f64::consts::PI / 4.0 * dd * (2.0 * d0 - dd)), "Wahi eq. (22)");
    let w = s.wahi_discharge.unwrap();
    assert!(close(w.orifice_length_m, 0.25 * INCH) && w.compression_kinetic_heads == 1.2346);
    assert_eq!((s.discharge_coefficient, s.extension_discharge_coefficient), (0.0, 0.0));
    assert!(close(s.oil_viscosity_pa_s, 14e-6 * s.oil_density_kg_m3), "kinematic x density");
    let sn = s.snubber.unwrap();
    assert!(close(sn.annulus_area_m2, 2.0 * INCH * INCH) && sn.discharge_coefficient.is_none());
    assert_eq!((sn.compression.count, sn.extension.count), (8.0, 4.0));
    assert!(close(sn.extension.length_m, 0.2 * INCH));
    // A constant orifice is a round hole of its area; no Wahi keys by default.
    let b = parse(BASE).unwrap().gear.strut;
    assert!(close(b.orifice.diameter_m, (4.0 * 0.0005585 * FT * FT / std::f64::consts::PI).sqrt()));
    assert!(b.wahi_discharge.is_none() && b.snubber.is_none() && b.oil_viscosity_pa_s == 0.0);
    let e = err(&edit("discharge_coefficient", "discharge_coefficient = 0.9\norifice_length = \"1 in\""));
    assert!(e.contains("strut.orifice_length: is only used with discharge_law = \"wahi\""), "{e}");
    let e = parse_set(text, &[("strut.oil_viscosity", "12 cP")]).map(|g| g.gear.strut.oil_viscosity_pa_s);
    assert!(close(e.unwrap(), 12e-3), "--set of one viscosity form replaces the other");
    let e = parse_set(text, &[("strut.snubber.discharge_law", "constant")]).unwrap_err().to_string();
    assert!(e.contains("strut.snubber.compression_orifice_count: is only used with the snubber's Merritt law"), "{e}");
    let g = parse_set(
        text,
        &[
            ("strut.snubber.discharge_law", "constant"),
            ("strut.snubber.discharge_coefficient", "0.7"),
            ("strut.snubber.compression_orifice_count", "1"),
        ],
    );
    assert!(g.unwrap_err().to_string().contains("compression_orifice_count"));
}
