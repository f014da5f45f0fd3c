//! The gear files shipped in `campaigns/gears/` and the quick-start campaign, embedded in the
//! binary so that `validate` and `bench` run from any directory on exactly the files a user can
//! read.

use crate::gear::{GearError, GearFile, parse_gear};
use std::path::{Path, PathBuf};

/// (path relative to the repository, contents) of every shipped gear file.
pub const GEARS: [(&str, &str); 15] = [
    ("campaigns/gears/naca1154.toml", include_str!("../campaigns/gears/naca1154.toml")),
    ("campaigns/gears/naca1154-fig3a.toml", include_str!("../campaigns/gears/naca1154-fig3a.toml")),
    ("campaigns/gears/theisen.toml", include_str!("../campaigns/gears/theisen.toml")),
    ("campaigns/gears/wahi-example.toml", include_str!("../campaigns/gears/wahi-example.toml")),
    ("campaigns/gears/acolag.toml", include_str!("../campaigns/gears/acolag.toml")),
    ("campaigns/gears/tnd8080-elastic.toml", include_str!("../campaigns/gears/tnd8080-elastic.toml")),
    ("campaigns/gears/acolag-active.toml", include_str!("../campaigns/gears/acolag-active.toml")),
    ("campaigns/gears/acolag-rollout.toml", include_str!("../campaigns/gears/acolag-rollout.toml")),
    ("campaigns/gears/a3j1.toml", include_str!("../campaigns/gears/a3j1.toml")),
    ("campaigns/gears/a3j1-simplified.toml", include_str!("../campaigns/gears/a3j1-simplified.toml")),
    ("campaigns/gears/a3j1-band-pass.toml", include_str!("../campaigns/gears/a3j1-band-pass.toml")),
    ("campaigns/gears/f4h1.toml", include_str!("../campaigns/gears/f4h1.toml")),
    ("campaigns/gears/naca1154-rollout.toml", include_str!("../campaigns/gears/naca1154-rollout.toml")),
    ("campaigns/gears/naca1154-rough-runway.toml", include_str!("../campaigns/gears/naca1154-rough-runway.toml")),
    ("campaigns/gears/tnd8080-nose.toml", include_str!("../campaigns/gears/tnd8080-nose.toml")),
];

/// (path relative to the repository, contents) of TN D-8080's airplane on its ACOLAG mains,
/// whose landings P-LAND and A-LAND `validate` lands, and the shipped gear files it names.
pub const TND8080_ACOLAG: ((&str, &str), [&str; 2]) = (
    ("campaigns/airplanes/tnd8080-acolag.toml", include_str!("../campaigns/airplanes/tnd8080-acolag.toml")),
    ["campaigns/gears/tnd8080-nose.toml", "campaigns/gears/acolag-active.toml"],
);

/// (path relative to the repository, contents) of the README's quick-start campaign, which
/// `touchdown bench` runs by default.
pub const QUICK_START: (&str, &str) =
    ("campaigns/naca1154-monte-carlo.toml", include_str!("../campaigns/naca1154-monte-carlo.toml"));

/// (path relative to the repository, contents) of TN D-8080's drop pair A-DROP and P-DROP,
/// whose ratios and fatigue lives `validate` computes as a run does.
pub const ACOLAG_DROP_PAIR: (&str, &str) =
    ("campaigns/acolag-drop-pair.toml", include_str!("../campaigns/acolag-drop-pair.toml"));

/// (path relative to the repository, contents) of TN D-8080's A-LAND-SIN and its passive twin:
/// `TND8080_ACOLAG`'s airplane on the campaign's sinusoidal runway, which `validate` lands.
pub const ACOLAG_LAND_SIN_PAIR: (&str, &str) = (
    "campaigns/airplane-tnd8080-acolag-land-sin-pair.toml",
    include_str!("../campaigns/airplane-tnd8080-acolag-land-sin-pair.toml"),
);

/// Writes the quick-start campaign and the gear file it names into `dir`, laid out as in the
/// repository, and returns the campaign's path there.
pub fn write_quick_start(dir: &Path) -> std::io::Result<PathBuf> {
    write_campaign(dir, QUICK_START, "campaigns/gears/naca1154.toml")
}

/// Writes the shipped campaign `(path, text)` and its shipped gear file `gear` into `dir`, laid
/// out as in the repository, and returns the campaign's path there.
pub fn write_campaign(dir: &Path, (campaign, text): (&str, &str), gear: &str) -> std::io::Result<PathBuf> {
    let (_, gear_text) = GEARS.iter().find(|(p, _)| *p == gear).expect("the campaign's gear is shipped");
    for (path, text) in [(gear, *gear_text), (campaign, text)] {
        let path = dir.join(path);
        std::fs::create_dir_all(path.parent().expect("a shipped file lies in a folder"))?;
        std::fs::write(path, text)?;
    }
    Ok(dir.join(campaign))
}

/// Writes the shipped airplane file `((path, text), gears)` and the shipped gear files it names
/// into `dir`, laid out as in the repository, and returns the airplane file's path there.
pub fn write_airplane(dir: &Path, ((airplane, text), gears): ((&str, &str), [&str; 2])) -> std::io::Result<PathBuf> {
    for gear in gears {
        let (_, gear_text) = GEARS.iter().find(|(p, _)| *p == gear).expect("the airplane's gears are shipped");
        let path = dir.join(gear);
        std::fs::create_dir_all(path.parent().expect("a shipped file lies in a folder"))?;
        std::fs::write(path, gear_text)?;
    }
    let path = dir.join(airplane);
    std::fs::create_dir_all(path.parent().expect("a shipped file lies in a folder"))?;
    std::fs::write(&path, text)?;
    Ok(path)
}

/// Load the shipped gear `name` (file stem, e.g. "naca1154") with overrides `KEY=VALUE`.
pub fn gear(name: &str, overrides: &[(&str, &str)]) -> Result<GearFile, GearError> {
    let (path, text) = GEARS
        .iter()
        .find(|(p, _)| Path::new(p).file_stem().and_then(|s| s.to_str()) == Some(name))
        .unwrap_or_else(|| panic!("no shipped gear named {name}"));
    let ov: Vec<(String, String)> = overrides.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
    parse_gear(text, Path::new(path), &ov)
}

#[cfg(test)]
mod tests {
    /// The quick start names the gear that `write_quick_start` writes beside it.
    #[test]
    fn the_quick_start_names_its_gear() {
        assert!(super::QUICK_START.1.contains("gear = \"gears/naca1154.toml\""));
        assert!(super::ACOLAG_DROP_PAIR.1.contains("gear = \"gears/acolag-active.toml\""));
        let ((_, airplane), gears) = super::TND8080_ACOLAG;
        for g in gears {
            let name = std::path::Path::new(g).file_name().unwrap().to_str().unwrap();
            assert!(airplane.contains(&format!("gear = \"../gears/{name}\"")), "{g}");
        }
    }

    /// Every shipped gear file parses.
    #[test]
    fn shipped_gears_parse() {
        for (path, _) in super::GEARS {
            let stem = std::path::Path::new(path).file_stem().unwrap().to_str().unwrap();
            super::gear(stem, &[]).unwrap_or_else(|e| panic!("{e}"));
        }
    }

    /// The roll-out gear is the A-DROP gear: its `[mass]` and `[strut]` (the control with them) are
    /// `acolag-active.toml`'s.
    #[test]
    fn the_rollout_gear_is_the_active_drop_gear() {
        let table = |stem: &str, key: &str| -> toml::Value {
            let (_, text) = super::GEARS.iter().find(|(p, _)| p.ends_with(&format!("/{stem}.toml"))).unwrap();
            text.parse::<toml::Table>().unwrap()[key].clone()
        };
        for key in ["mass", "strut"] {
            assert_eq!(table("acolag-rollout", key), table("acolag-active", key), "[{key}]");
        }
    }

    /// The band-pass A3J-1 gear is the A3J-1 gear with the valve: every key outside
    /// `[strut.band_pass]`, its name and its description is the same in both files.
    #[test]
    fn the_band_pass_a3j1_is_the_a3j1_with_a_valve() {
        let table = |stem: &str| -> toml::Table {
            let (_, text) = super::GEARS.iter().find(|(p, _)| p.ends_with(&format!("/{stem}.toml"))).unwrap();
            let mut t: toml::Table = text.parse().unwrap();
            t.remove("name");
            t.remove("description");
            t
        };
        let mut with_valve = table("a3j1-band-pass");
        let strut = with_valve.get_mut("strut").and_then(|s| s.as_table_mut()).unwrap();
        assert!(strut.remove("band_pass").is_some(), "the band-pass gear has a valve");
        assert_eq!(with_valve, table("a3j1"));
    }
}
