//! Gear files through the public API: written to a temporary directory, loaded with
//! `load_gear`, with and without `--set` overrides.

use std::path::{Path, PathBuf};

use touchdown::gear::{Dimension, GearError, load_gear, parse_quantity, split_assignment};
use touchdown::model::params::TireLaw;
use touchdown::units::{FT, INCH, LB, LBF, SLUG};

const GEAR: &str = r#"
name = "naca1154"
source = "NACA Report 1154, Table III (test copy)"

[mass]
upper = "2411 lb"
lower_kg = 59.42

[strut]
hydraulic_area = "0.04708 ft^2"
pneumatic_area = "0.05761 ft^2"
orifice_area = "0.0005585 ft^2"
discharge_coefficient = 0.9
oil_density = "1.65 slug/ft^3"
air_volume = "0.03545 ft^3"
air_pressure = "6264 lb/ft^2"
air_pressure_reference = "absolute"
polytropic_exponent = 1.12
max_stroke = "0.6 ft"

[tire]
model = "power_law"
diameter = "27 in"
wheel_inertia = "0.5 slug*ft^2"
loading = [ { coefficient = "78.6e3 lb", exponent = 1.34 }, { coefficient = "813.6e3 lb", exponent = 2.80 } ]

[landing]
sink_rate = "8.86 ft/s"
lift_factor = 1.0
"#;

/// A fresh directory under the system temp dir holding `name` with `text`.
fn write_gear(test: &str, name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("touchdown-gear-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write gear file");
    path
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn sets(pairs: &[&str]) -> Vec<(String, String)> {
    pairs.iter().map(|s| split_assignment(s).expect("KEY=VALUE")).collect()
}

#[test]
fn loads_and_converts() {
    let path = write_gear("loads", "naca1154.toml", GEAR);
    let g = load_gear(&path, &[]).expect("gear loads");
    assert_eq!(g.name, "naca1154");
    assert_eq!(g.path, path);
    assert!(g.source.unwrap().contains("1154"));
    assert!(rel(g.gear.mass.upper_kg, 2411.0 * LB) < 1e-14);
    assert_eq!(g.gear.mass.lower_kg, 59.42);
    let s = g.gear.strut;
    assert!(rel(s.orifice.area_m2[0], 0.0005585 * FT * FT) < 1e-14);
    assert!(rel(s.oil_density_kg_m3, 1.65 * SLUG / FT.powi(3)) < 1e-14);
    assert!(rel(s.air_pressure_abs_pa, 6264.0 * LBF / (FT * FT)) < 1e-14);
    assert!(rel(g.gear.tire.wheel_inertia_kg_m2, 0.5 * 1.3558179483314) < 1e-12);
    let TireLaw::Segments { len, breaks_m, .. } = g.gear.tire.law else { panic!("power-law tire") };
    assert_eq!(len, 2);
    let d = 27.0 * INCH;
    assert!(rel(breaks_m[1], d * (78.6f64 / 813.6).powf(1.0 / 1.46)) < 1e-12);
    assert!(rel(g.landing.sink_rate_mps.unwrap(), 8.86 * FT) < 1e-14);
    assert_eq!(g.landing.lift_factor, Some(1.0));
    assert_eq!(g.landing.forward_speed_mps, None);
}

#[test]
fn overrides_apply() {
    let path = write_gear("overrides", "g.toml", GEAR);
    let set = sets(&[
        "mass.upper_kg=1094",
        "strut.discharge_coefficient=0.7",
        "strut.orifice_area=0.08 in^2",
        "sink_rate_mps=2.7",
        "forward_speed=80 kn",
    ]);
    let g = load_gear(&path, &set).expect("overrides apply");
    assert_eq!(g.gear.mass.upper_kg, 1094.0);
    assert_eq!(g.gear.strut.discharge_coefficient, 0.7);
    assert!(rel(g.gear.strut.orifice.area_m2[0], 0.08 * INCH * INCH) < 1e-14);
    assert_eq!(g.landing.sink_rate_mps, Some(2.7));
    assert!(rel(g.landing.forward_speed_mps.unwrap(), 80.0 * 1852.0 / 3600.0) < 1e-14);
    let c = g.landing.conditions_or(Default::default());
    assert_eq!((c.sink_rate_mps, c.lift_factor), (2.7, 1.0));
}

#[test]
fn error_messages_name_file_key_and_fix() {
    let missing = Path::new("/nonexistent/touchdown/gear.toml");
    let e = load_gear(missing, &[]).unwrap_err();
    assert!(matches!(e, GearError::Io { .. }));
    assert!(e.to_string().starts_with("/nonexistent/touchdown/gear.toml: cannot read the gear file"), "{e}");

    let path = write_gear(
        "errors",
        "bad.toml",
        &GEAR.replace("orifice_area = \"0.0005585 ft^2\"", "orifice_area = \"3 psi\""),
    );
    let e = load_gear(&path, &[]).unwrap_err().to_string();
    let want = "strut.orifice_area: expected an area such as \"0.08 in^2\" or orifice_area_m2 = 5.2e-5, got \"3 psi\" (a pressure)";
    assert_eq!(e, format!("{}: {want}", path.display()));

    let path = write_gear("errors", "typo.toml", &GEAR.replace("max_stroke =", "max_strok ="));
    let e = load_gear(&path, &[]).unwrap_err();
    assert!(matches!(&e, GearError::UnknownKey { hint: Some(h), .. } if h.contains("max_stroke")), "{e}");

    let path = write_gear("errors", "ok.toml", GEAR);
    let e = load_gear(&path, &sets(&["strut.polytropic_exponnt=1.3"])).unwrap_err().to_string();
    assert!(
        e.ends_with("--set strut.polytropic_exponnt: unknown key; did you mean \"strut.polytropic_exponent\"?"),
        "{e}"
    );

    let e = load_gear(&path, &sets(&["strut.air_volume_m3=1e-4"])).unwrap_err().to_string();
    assert!(e.contains("strut.air_volume_m3: air volume too small for the stroke"), "{e}");
}

#[test]
fn quantities_by_dimension() {
    assert_eq!(parse_quantity("1 in", Dimension::Length).unwrap(), 0.0254);
    assert_eq!(parse_quantity("78.6e3 lb", Dimension::Force).unwrap(), 78.6e3 * LBF);
    let e = parse_quantity("3 psi", Dimension::Area).unwrap_err();
    assert_eq!(e.to_string(), "expected an area such as \"0.08 in^2\", got \"3 psi\" (a pressure)");
}
