//! Property tests (proptest): the solver on random valid gears and landings, and the unit parser
//! on arbitrary strings.
//!
//! A random gear is a shipped gear file (`campaigns/gears/`) with its masses, areas, C_d, n, air
//! pressure and volume, tire and bearing friction perturbed within physically valid ranges,
//! applied as `--set` overrides so that the gear reader builds it exactly as `touchdown case`
//! would. The solver must then finish every landing with a physical status and finite values,
//! and the statuses must agree with the metrics (a bottomed-out strut reached its maximum stroke).

use std::path::Path;

use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use touchdown::gear::{Dimension, GearFile, load_gear, parse_quantity};
use touchdown::model::params::{LandingConditions, TireLaw};
use touchdown::solver::{Outcome, SolverOptions, Status, simulate};
use touchdown::units::{FT, INCH, LB, LBF, SLUG};

/// The shipped gears the random gears are made from.
const GEARS: [&str; 4] = ["naca1154", "naca1154-fig3a", "naca1154-regime1", "theisen"];

/// Relative energy residual allowed for an `ok` case at the default tolerance.
const ENERGY_TOLERANCE: f64 = 1e-3;

/// How one random gear departs from its shipped file: a factor per quantity, or a value.
#[derive(Clone, Debug)]
struct Perturbation {
    gear: usize,
    upper_mass: f64,
    lower_mass: f64,
    hydraulic_area: f64,
    pneumatic_area: f64,
    orifice_area: f64,
    discharge_coefficient: f64,
    polytropic_exponent: f64,
    air_pressure: f64,
    air_volume: f64,
    tire_stiffness: f64,
    tire_diameter: f64,
    bearing_friction: f64,
}

fn perturbation() -> impl Strategy<Value = Perturbation> {
    (
        (0..GEARS.len(), 0.5..1.5f64, 0.5..2.0f64, 0.7..1.3f64, 0.8..1.25f64, 0.5..2.0f64),
        (0.6..1.0f64, 1.0..1.4f64, 0.5..1.5f64, 1.0..1.6f64, 0.7..1.4f64, 0.85..1.15f64, 0.0..0.1f64),
    )
        .prop_map(|((gear, um, lm, ha, pa, oa), (cd, n, p, v, k, d, mu))| Perturbation {
            gear,
            upper_mass: um,
            lower_mass: lm,
            hydraulic_area: ha,
            pneumatic_area: pa,
            orifice_area: oa,
            discharge_coefficient: cd,
            polytropic_exponent: n,
            air_pressure: p,
            air_volume: v,
            tire_stiffness: k,
            tire_diameter: d,
            bearing_friction: mu,
        })
}

fn landing() -> impl Strategy<Value = LandingConditions> {
    (0.3..4.5f64, 0.0..1.2f64, prop_oneof![Just(0.0), 0.0..70.0f64]).prop_map(|(v, l, u)| LandingConditions {
        sink_rate_mps: v,
        lift_factor: l,
        forward_speed_mps: u,
    })
}

fn shipped(name: &str) -> GearFile {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("campaigns/gears").join(format!("{name}.toml"));
    load_gear(&path, &[]).unwrap_or_else(|e| panic!("{e}"))
}

/// The perturbed gear, read by the gear reader from its file and SI `--set` overrides.
fn perturbed(p: &Perturbation) -> GearFile {
    let base = shipped(GEARS[p.gear]);
    let (m, s, t) = (&base.gear.mass, &base.gear.strut, &base.gear.tire);
    let pneumatic = s.pneumatic_area_m2 * p.pneumatic_area;
    // Keep the air volume above what the full stroke sweeps (the reader's rule), with margin.
    let air_volume = (s.air_volume_m3 * p.air_volume).max(1.1 * pneumatic * s.max_stroke_m);
    let diameter = t.diameter_m * p.tire_diameter;
    let mut sets = vec![
        ("mass.upper_kg", m.upper_kg * p.upper_mass),
        ("mass.lower_kg", m.lower_kg * p.lower_mass),
        ("strut.hydraulic_area_m2", s.hydraulic_area_m2 * p.hydraulic_area),
        ("strut.pneumatic_area_m2", pneumatic),
        ("strut.orifice_area_m2", s.orifice.area_m2[0] * p.orifice_area),
        ("strut.discharge_coefficient", p.discharge_coefficient),
        ("strut.polytropic_exponent", p.polytropic_exponent),
        ("strut.air_volume_m3", air_volume),
        ("strut.upper_bearing_friction", p.bearing_friction),
        ("strut.lower_bearing_friction", p.bearing_friction),
        ("tire.diameter_m", diameter),
        ("tire.rolling_radius_m", 0.45 * diameter),
    ];
    if s.air_pressure_abs_pa > 0.0 {
        sets.push(("strut.air_pressure_pa", s.air_pressure_abs_pa * p.air_pressure));
    }
    if let TireLaw::Segments { loading, .. } = &t.law {
        // The first segment's stiffness: a linear slope, or a power-law coefficient (the shipped
        // power-law tires have exponents other than 1).
        let (key, value) = if loading[0].r == 1.0 {
            ("tire.loading.0.slope_n_per_m", loading[0].k)
        } else {
            ("tire.loading.0.coefficient_n", loading[0].k * t.diameter_m.powf(loading[0].r))
        };
        sets.push((key, value * p.tire_stiffness));
    }
    let sets: Vec<(String, String)> = sets.into_iter().map(|(k, v)| (k.to_string(), format!("{v:e}"))).collect();
    load_gear(&base.path, &sets).unwrap_or_else(|e| panic!("a valid perturbation was rejected: {e}"))
}

/// Every metric of the outcome that cases.parquet reports, by name, as computed (unmasked).
fn raw_metrics(o: &Outcome) -> [(&'static str, f64); 17] {
    [
        ("peak_ground_force_n", o.peaks.peak_ground_force_n),
        ("time_peak_ground_force_s", o.peaks.time_peak_ground_force_s),
        ("peak_strut_force_n", o.peaks.peak_strut_force_n),
        ("time_peak_strut_force_s", o.peaks.time_peak_strut_force_s),
        ("peak_upper_accel_g", o.peaks.peak_upper_accel_g),
        ("time_peak_upper_accel_s", o.peaks.time_peak_upper_accel_s),
        ("peak_lower_accel_g", o.peaks.peak_lower_accel_g),
        ("time_peak_lower_accel_s", o.peaks.time_peak_lower_accel_s),
        ("max_stroke_m", o.peaks.max_stroke_m),
        ("time_max_stroke_s", o.peaks.time_max_stroke_s),
        ("max_tire_deflection_m", o.peaks.max_tire_deflection_m),
        ("max_stroke_rate_mps", o.peaks.max_stroke_rate_mps),
        ("max_upper_displacement_m", o.peaks.max_upper_displacement_m),
        ("peak_drag_force_n", o.peaks.peak_drag_force_n),
        ("strut_efficiency", o.strut_efficiency),
        ("energy_error", o.energy_error),
        ("end_time_s", o.end_time_s),
    ]
}

proptest! {
    // A fixed seed, so that CI runs the same 256 cases every time; TOUCHDOWN_PROPTEST_SEED=N
    // explores others.
    #![proptest_config(ProptestConfig {
        cases: 256,
        rng_seed: RngSeed::Fixed(
            std::env::var("TOUCHDOWN_PROPTEST_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(20261212)
        ),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// Random valid gears and landings: no panic, a physical status, finite values, and
    /// statuses consistent with the metrics.
    #[test]
    fn landings_of_valid_gears_are_physical(p in perturbation(), l in landing()) {
        let file = perturbed(&p);
        let o = simulate(&file.gear, &l, &SolverOptions::default());
        let max_stroke = file.gear.strut.max_stroke_m;
        // A valid gear in these ranges is always computable: no failure status.
        prop_assert!(matches!(o.status, Status::Ok | Status::BottomedOut | Status::NoBreakout),
            "status {} ({})", o.status.as_str(), o.end_reason.as_str());
        for (name, v) in raw_metrics(&o) {
            prop_assert!(v.is_finite(), "{name} = {v} with status {}", o.status.as_str());
        }
        prop_assert!(o.metrics().iter().all(|(_, v)| v.is_none_or(f64::is_finite)));
        for (name, t) in [("ground force", o.peaks.time_peak_ground_force_s), ("stroke", o.peaks.time_max_stroke_s)] {
            prop_assert!((0.0..=o.end_time_s).contains(&t), "time of peak {name} {t} outside [0, {}]", o.end_time_s);
        }
        prop_assert!(o.peaks.peak_ground_force_n > 0.0 && o.peaks.max_tire_deflection_m > 0.0);
        prop_assert!(o.peaks.max_stroke_m >= 0.0 && o.peaks.max_stroke_rate_mps >= 0.0);
        match o.status {
            Status::BottomedOut => prop_assert!(o.peaks.max_stroke_m >= max_stroke * (1.0 - 1e-9),
                "bottomed out at a stroke of {} m, below the maximum {max_stroke} m", o.peaks.max_stroke_m),
            Status::NoBreakout => prop_assert!(o.breakout.is_none() && o.peaks.max_stroke_m == 0.0,
                "no breakout but a stroke of {} m", o.peaks.max_stroke_m),
            _ => {
                prop_assert!(o.breakout.is_some() && o.peaks.max_stroke_m > 0.0);
                prop_assert!(o.peaks.max_stroke_m < max_stroke, "ok at {} m, the maximum stroke is {max_stroke} m", o.peaks.max_stroke_m);
                prop_assert!(o.energy_error.abs() < ENERGY_TOLERANCE, "energy error {}", o.energy_error);
            }
        }
    }

    /// Any string, read as any dimension: an error or a finite value, never a panic, and every
    /// error has a message.
    #[test]
    fn quantity_parser_takes_any_string(s in any::<String>()) {
        for d in Dimension::ALL {
            match parse_quantity(&s, d) {
                Ok(v) => prop_assert!(v.is_finite(), "{s:?} as {d}: {v}"),
                Err(e) => prop_assert!(!e.to_string().is_empty()),
            }
        }
    }

    /// Strings near valid ones (a number, an optional space, unit characters): never a panic.
    #[test]
    fn quantity_parser_takes_near_valid_strings(s in "[-+]?[0-9.eE]{0,8} ?[a-zA-Z0-9^*/·²³ ()-]{0,12}") {
        for d in Dimension::ALL {
            if let Ok(v) = parse_quantity(&s, d) {
                prop_assert!(v.is_finite(), "{s:?} as {d}: {v}");
            }
        }
    }

    /// "number unit" round-trips: the value in SI is the number times the unit's size, whatever
    /// the spacing and number format.
    #[test]
    fn quantity_round_trips(x in -1e9..1e9f64, unit in 0..UNITS.len(), form in 0..3usize) {
        let (name, d, factor) = UNITS[unit];
        let text = match form {
            0 => format!("{x} {name}"),
            1 => format!("{x:e}{name}"),
            _ => format!("  {x:+}   {name} "),
        };
        let v = parse_quantity(&text, d).unwrap_or_else(|e| panic!("{text:?}: {e}"));
        let want = x * factor;
        prop_assert!((v - want).abs() <= 1e-14 * want.abs(), "{text:?}: {v} vs {want}");
    }
}

/// (unit, what it measures, its size in SI) for the round trip, from the exact definitions.
const UNITS: [(&str, Dimension, f64); 22] = [
    ("m", Dimension::Length, 1.0),
    ("mm", Dimension::Length, 1e-3),
    ("in", Dimension::Length, INCH),
    ("ft", Dimension::Length, FT),
    ("kg", Dimension::Mass, 1.0),
    ("lb", Dimension::Mass, LB),
    ("slug", Dimension::Mass, SLUG),
    ("N", Dimension::Force, 1.0),
    ("kN", Dimension::Force, 1e3),
    ("lbf", Dimension::Force, LBF),
    ("lb", Dimension::Force, LBF),
    ("psi", Dimension::Pressure, LBF / (INCH * INCH)),
    ("bar", Dimension::Pressure, 1e5),
    ("lb/ft^2", Dimension::Pressure, LBF / (FT * FT)),
    ("in^2", Dimension::Area, INCH * INCH),
    ("ft^3", Dimension::Volume, FT * FT * FT),
    ("L", Dimension::Volume, 1e-3),
    ("ft/s", Dimension::Velocity, FT),
    ("kn", Dimension::Velocity, 1852.0 / 3600.0),
    ("slug/ft^3", Dimension::Density, SLUG / (FT * FT * FT)),
    ("slug*ft^2", Dimension::Inertia, SLUG * FT * FT),
    ("deg", Dimension::Angle, std::f64::consts::PI / 180.0),
];

/// A counterexample the property test found (in CI, before its seed was fixed): the stroke
/// grazed the end stop inside one step, 6 um past the maximum stroke, and out again before the
/// step's end, so no end-stop event fired and the case said `ok`. It is `bottomed_out`.
#[test]
fn a_stroke_grazing_the_end_stop_is_bottomed_out() {
    let p = Perturbation {
        gear: 0,
        upper_mass: 1.33182431529884,
        lower_mass: 1.2083551470044624,
        hydraulic_area: 1.1820246339894134,
        pneumatic_area: 1.1329593773183817,
        orifice_area: 1.2982634693344501,
        discharge_coefficient: 0.7733156217173042,
        polytropic_exponent: 1.3862631102161513,
        air_pressure: 0.5443423494809523,
        air_volume: 1.0,
        tire_stiffness: 1.2291256311690202,
        tire_diameter: 1.1252159315469623,
        bearing_friction: 0.0032313831665338687,
    };
    let l = LandingConditions {
        sink_rate_mps: 3.4576650939489513,
        lift_factor: 0.8345705893815125,
        forward_speed_mps: 33.71259236953164,
    };
    let file = perturbed(&p);
    let o = simulate(&file.gear, &l, &SolverOptions::default());
    assert!(o.peaks.max_stroke_m >= file.gear.strut.max_stroke_m, "stroke {} m", o.peaks.max_stroke_m);
    assert_eq!(o.status, Status::BottomedOut);
}
