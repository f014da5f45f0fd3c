//! The fuzz target of touchdown's input parsers: one function that feeds the same bytes to the
//! unit parser, the gear-file reader, the campaign reader, the cases-file reader and the
//! optimisation-file reader, and checks what each one promises when it accepts an input.
//!
//! It is the body of the cargo-fuzz target `parsers` (`fuzz_targets/parsers.rs`) and of the
//! bounded mutation run in `cargo test` (`tests/it/fuzz_parsers.rs`, which includes this file as a
//! module). A panic, or a broken promise (an assertion here), is a bug; an error is the right
//! answer to most inputs. Files of `tests/bad_input/` and `campaigns/` are good seeds as they
//! are: the campaign reader runs in a scratch folder laid out so that their gear paths resolve.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use touchdown::campaign::{Campaign, Overrides};
use touchdown::gear::{Dimension, parse_gear, parse_quantity};
use touchdown::model::params::GearParams;
use touchdown::optimize::SearchOverrides;
use touchdown::shipped::GEARS;

/// Feeds `data` (as text, invalid UTF-8 replaced) to every parser and checks their promises.
pub fn parse_everything(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    quantities(&text);
    if let Ok(g) = parse_gear(&text, Path::new("fuzz.toml"), &[]) {
        check_gear(&g.gear);
    }
    let dir = scratch();
    write(&dir.campaign, data);
    campaign(&dir.campaign);
    optimisation(&dir.campaign);
    write(&dir.cases_file, data);
    campaign(&dir.cases_campaign);
}

/// The whole text and the value of each `key = value` line, as every dimension: a finite value
/// or an error.
fn quantities(text: &str) {
    let values = text.lines().filter_map(|l| l.split_once('=')).map(|(_, v)| v.trim().trim_matches('"'));
    for s in std::iter::once(text).chain(values) {
        for d in Dimension::ALL {
            if let Ok(v) = parse_quantity(s, d) {
                assert!(v.is_finite(), "{s:?} read as {d} gave {v}");
            }
        }
    }
}

/// What the gear reader promises of a gear it accepts (docs/reference.md, Gear files, and the reader's checks).
fn check_gear(g: &GearParams) {
    let (m, s, t) = (&g.mass, &g.strut, &g.tire);
    for (name, v) in [
        ("mass.upper_kg", m.upper_kg),
        ("mass.lower_kg", m.lower_kg),
        ("strut.hydraulic_area_m2", s.hydraulic_area_m2),
        ("strut.pneumatic_area_m2", s.pneumatic_area_m2),
        ("strut.oil_density_kg_m3", s.oil_density_kg_m3),
        ("strut.air_volume_m3", s.air_volume_m3),
        ("strut.max_stroke_m", s.max_stroke_m),
        ("tire.diameter_m", t.diameter_m),
        ("tire.rolling_radius_m", t.rolling_radius_m),
    ] {
        assert!(v.is_finite() && v > 0.0, "accepted a gear with {name} = {v}");
    }
    assert!(s.orifice.area_m2[..s.orifice.len].iter().all(|a| a.is_finite() && *a > 0.0), "orifice {:?}", s.orifice);
    // A constant C_d > 0, or Wahi's law with everything its Reynolds number needs.
    match s.wahi_discharge {
        None => assert!(s.discharge_coefficient > 0.0, "accepted C_d = {}", s.discharge_coefficient),
        Some(w) => assert!(
            s.orifice.diameter_m > 0.0
                && s.oil_viscosity_pa_s > 0.0
                && w.orifice_length_m > 0.0
                && w.compression_kinetic_heads > 0.0,
            "accepted an incomplete Wahi law {w:?}"
        ),
    }
    if let Some(sn) = s.snubber {
        let paths = [sn.compression, sn.extension];
        assert!(paths.iter().all(|p| p.area_m2 > 0.0 && p.area_m2 < sn.annulus_area_m2), "snubber {sn:?}");
        assert!(sn.discharge_coefficient.is_some() || s.oil_viscosity_pa_s > 0.0, "Merritt without viscosity");
    }
    assert!(s.air_volume_m3 > s.pneumatic_area_m2 * s.max_stroke_m, "accepted an air volume the stroke exhausts");
    assert!(s.air_pressure_abs_pa.is_finite() && s.air_pressure_abs_pa >= 0.0);
}

/// Loads the campaign at `path`; if it is accepted, its first and last cases must be valid
/// gears with finite inputs (the campaign reader checks this before any case runs).
fn campaign(path: &Path) {
    let Ok(c) = Campaign::load(path, Overrides::default()) else { return };
    assert!(c.cases >= 1, "accepted a campaign of 0 cases");
    let mut row = vec![0.0; c.value_columns().len()];
    for case in [0, c.cases - 1] {
        c.draw(case, &mut row);
        assert!(row.iter().all(|v| v.is_finite()), "case {case} drew {row:?}");
        if let Err(e) = c.case_input(case, &row) {
            panic!("accepted a campaign whose case {case} is not a valid gear: {e}");
        }
    }
}

/// Loads the optimisation file at `path`; if it is accepted, it has something to optimise,
/// conditions of finite weights not all 0 and pin bounds in order, and the corners of its box
/// decode into gears or into an error, never a panic.
fn optimisation(path: &Path) {
    let Ok(p) = touchdown::optimize::load(path, SearchOverrides::default()) else { return };
    assert!(p.dimension() >= 1, "accepted an optimisation with nothing to optimise");
    let weights = p.conditions.iter().map(|c| c.weight);
    assert!(weights.clone().all(|w| w.is_finite() && w >= 0.0) && weights.clone().any(|w| w > 0.0), "weights");
    if let Some(pin) = &p.pin {
        assert!(pin.lo > 0.0 && pin.lo < pin.hi && pin.hi.is_finite(), "pin bounds {} and {}", pin.lo, pin.hi);
    }
    for x in [0.0, 1.0] {
        let _ = p.cases(Some(&p.decode(&vec![x; p.dimension()])));
    }
}

/// The scratch folder of this process: a campaign file `a/b/c/campaign.toml` whose folder has
/// the shipped gear as `gears/naca1154.toml` (the path of the shipped campaigns) and at
/// `../../../campaigns/gears/naca1154.toml` (the path of the bad-input corpus), and a fixed
/// campaign that reads its cases from `a/b/c/cases.csv`.
struct Scratch {
    campaign: PathBuf,
    cases_file: PathBuf,
    cases_campaign: PathBuf,
}

/// The scratch folder of this process (made by the first `parse_everything`).
pub fn scratch_root() -> PathBuf {
    std::env::temp_dir().join(format!("touchdown-fuzz-{}", std::process::id()))
}

fn scratch() -> &'static Scratch {
    static SCRATCH: OnceLock<Scratch> = OnceLock::new();
    SCRATCH.get_or_init(|| {
        let root = scratch_root();
        let dir = root.join("a/b/c");
        let gear = GEARS.iter().find(|(p, _)| p.ends_with("/naca1154.toml")).expect("the shipped NACA 1154 gear").1;
        for at in [dir.join("gears"), root.join("campaigns/gears")] {
            std::fs::create_dir_all(&at).expect("scratch folder");
            write(&at.join("naca1154.toml"), gear.as_bytes());
        }
        let cases_campaign = dir.join("cases-campaign.toml");
        write(&cases_campaign, b"name = \"fuzz\"\ngear = \"gears/naca1154.toml\"\ncases_file = \"cases.csv\"\n");
        Scratch { campaign: dir.join("campaign.toml"), cases_file: dir.join("cases.csv"), cases_campaign }
    })
}

fn write(path: &Path, bytes: &[u8]) {
    std::fs::write(path, bytes).unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
}
