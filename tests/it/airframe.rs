//! The whole airplane on the CPU path (`touchdown::airframe`): the exact reduction to the single
//! gear, the energy and momentum balances, the hand statics of a settled airplane, the roll of a
//! one-gear landing, the side forces of a drift landing, and the bad airplane files.

use std::path::{Path, PathBuf};
use std::process::Command;

use touchdown::airframe::{self, AirframeOptions, AirframeOutcome, Airplane, parse_airplane};
use touchdown::gear::load_gear;
use touchdown::solver::{Method, SolverOptions, simulate};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// An airplane file on the shipped TN D-8080 airplane's geometry with the gears `main` and
/// `nose` (paths) and the extra tables `extra` appended.
fn airplane_text(main: &Path, nose: &Path, landing: &str, extra: &str) -> String {
    airplane_with_nose_at(main, nose, "1.47 m", landing, extra)
}

/// `airplane_text` with the nose gear's axle at height `nose_z` (body z).
fn airplane_with_nose_at(main: &Path, nose: &Path, nose_z: &str, landing: &str, extra: &str) -> String {
    format!(
        r#"
name = "test"
[airframe]
mass = "5000 lb"
cg = ["-2.6 m", "0 m", "0.3 m"]
ixx = "5800 kg*m^2"
iyy = "8200 kg*m^2"
izz = "13500 kg*m^2"
ixz = "300 kg*m^2"
[envelope]
cg_forward = "-2.45 m"
cg_aft = "-2.75 m"
cg_z_min = "0.1 m"
cg_z_max = "0.4 m"
[geometry]
x_forward = "0 m"
x_aft = "-8.5 m"
half_span = "6 m"
z_top = "-1 m"
z_bottom = "2 m"
[[gear]]
name = "nose"
gear = "{nose}"
position = ["-0.7 m", "0 m", "{nose_z}"]
cornering_coefficient = 6.0
[[gear]]
name = "left_main"
gear = "{main}"
position = ["-2.8 m", "-1.6 m", "1.45 m"]
cornering_coefficient = 6.0
friction = 0.8
[[gear]]
name = "right_main"
gear = "{main}"
position = ["-2.8 m", "1.6 m", "1.45 m"]
cornering_coefficient = 6.0
friction = 0.8
[landing]
{landing}
{extra}
"#,
        main = main.display(),
        nose = nose.display(),
    )
}

fn gear(name: &str) -> PathBuf {
    root().join("campaigns/gears").join(name)
}

fn parse(text: &str) -> Airplane {
    parse_airplane(text, &root().join("tests/airframe.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// The balances that every landing must close: energy to 1e-6 of the initial kinetic energy,
/// linear and angular momentum to 1e-6 of their scales.
fn assert_balances(o: &AirframeOutcome, what: &str) {
    assert!(o.energy_error.abs() < 1e-6, "{what}: energy error {:e}", o.energy_error);
    assert!(o.momentum_error < 1e-6, "{what}: momentum error {:e}", o.momentum_error);
    assert!(o.angular_momentum_error < 1e-6, "{what}: angular momentum error {:e}", o.angular_momentum_error);
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

/// The symmetric two-point level landing, pitch, roll and fore-aft speed locked (the single
/// gear's forward speed is constant), nose gear in the air: each main is the single gear of
/// NACA Report 1154 under half the airplane's sprung mass (the airplane less both mains'
/// unsprung masses, the nose gear's rigid with it at top-out). Both at rtol 1e-12; peaks to 1e-9.
fn two_point_equals_single_gear(main: &Path, landing: &str) -> AirframeOutcome {
    two_point_on_runway_equals_single_gear(main, landing, None)
}

/// `two_point_equals_single_gear` on a runway profile: `runway` holds the keys of the
/// airplane's `[runway]`, and the single gear gets them as its `[ground]` with its touchdown
/// position moved to the mains' (the airplane's is that of the point under its file's datum).
fn two_point_on_runway_equals_single_gear(main: &Path, landing: &str, runway: Option<&str>) -> AirframeOutcome {
    two_point_and_single_gear(main, landing, runway).0
}

/// `two_point_on_runway_equals_single_gear`, with the single gear's outcome beside the airframe's.
fn two_point_and_single_gear(
    main: &Path,
    landing: &str,
    runway: Option<&str>,
) -> (AirframeOutcome, touchdown::solver::Outcome) {
    let nose = gear("tnd8080-nose.toml");
    // The single gear has no lateral motion: locking it (and yaw) keeps the airframe's lateral
    // speed 0 exactly, where rounding would leave some 1e-18 m/s, which the skid's direction,
    // 0/0 as the slip vanishes at spin-up, turns into a side force of 2e-3 of the drag there.
    let locks = "[locks]\npitch = true\nroll = true\nfore_aft = true\nlateral = true\nyaw = true\n";
    let extra = match runway {
        Some(r) => {
            format!("{locks}[runway]\ntouchdown_position = \"{RUNWAY_DATUM_AT_M} m\"\n{}", r.replace("[[", "[[runway."))
        }
        None => locks.to_string(),
    };
    // The nose gear shortened to clear the runway in the level landing.
    let a = parse(&airplane_with_nose_at(main, &nose, "1.1 m", landing, &extra));
    // The mains' friction limit is the single gear's skid friction.
    let mut a = a;
    for m in &mut a.mounts {
        m.friction = m.gear.tire.skid_friction;
    }
    let opts = AirframeOptions { rtol: 1e-12, max_time_s: 1.0, end_at_rebound: true, ..AirframeOptions::default() };
    let o = airframe::land(&a, &opts).unwrap();
    assert_balances(&o, "two-point");
    let mut g = load_gear(main, &[]).unwrap().gear;
    if let Some(r) = runway {
        // The mains' axle ahead of the datum at touchdown: the file's (-2.8, 1.45) m pitched.
        let pitch = a.conditions.pitch_rad;
        let x_main = -2.8 * pitch.cos() + 1.45 * pitch.sin();
        let text = std::fs::read_to_string(main).unwrap();
        let ground = format!(
            "[ground]\ntouchdown_position = \"{} m\"\n{}",
            RUNWAY_DATUM_AT_M + x_main,
            r.replace("[[", "[[ground.")
        );
        g = touchdown::gear::parse_gear(&format!("{text}\n{ground}"), main, &[]).unwrap_or_else(|e| panic!("{e}")).gear;
    }
    // The airframe's pitch tilts the strut in earth axes: the single gear's inclination.
    g.strut.inclination_rad += a.conditions.pitch_rad;
    let m2 = g.mass.lower_kg;
    g.mass.upper_kg = 0.5 * (a.mass_kg - 2.0 * m2);
    let c = &a.conditions;
    let landing = touchdown::model::params::LandingConditions {
        sink_rate_mps: c.sink_rate_mps,
        lift_factor: a.aero.lift_factor,
        forward_speed_mps: c.forward_speed_mps,
    };
    let s = simulate(
        &g,
        &landing,
        &SolverOptions { method: Method::Dopri5 { rtol: 1e-12 }, max_steps: 2_000_000, ..SolverOptions::default() },
    );
    let p = &s.peaks;
    assert_eq!(o.gears[0].first_contact_s, None, "the nose gear stays in the air");
    for m in &o.gears[1..] {
        let pairs = [
            ("vertical force", m.peak_vertical_n, p.peak_ground_force_n),
            ("strut force", m.peak_strut_n, p.peak_strut_force_n),
            ("stroke", m.max_stroke_m, p.max_stroke_m),
            ("drag", m.peak_drag_n, p.peak_drag_force_n),
            ("c.g. acceleration", o.peak_cg_accel_up_g, p.peak_upper_accel_g),
        ];
        for (what, got, want) in pairs {
            // With a wing mode the single gear's upper acceleration is its wing mass's, not the
            // fuselage's that the airframe's c.g. has.
            if what == "c.g. acceleration" && g.wing.is_some() {
                continue;
            }
            // The skid's drag peaks at the spin-up event, whose time each path takes from its
            // own step's dense output: 1.2e-9 apart on a profile, 5e-9 with compliance.
            let tol = if what == "drag" { 1e-8 } else { 1e-9 };
            if want == 0.0 {
                assert!(got.abs() < 1e-9, "{} {what}: {got} where the single gear has 0", m.name);
            } else {
                assert!(
                    rel(got, want) < tol,
                    "{} {what}: {got} vs the single gear's {want} ({:e})",
                    m.name,
                    rel(got, want)
                );
            }
        }
        assert!((m.time_peak_vertical_s - p.time_peak_ground_force_s).abs() < 1e-6, "{} time of peak", m.name);
        assert_eq!(m.time_spin_up_s.is_some(), s.time_spin_up_s.is_some());
        if let (Some(a), Some(b)) = (m.time_spin_up_s, s.time_spin_up_s) {
            assert!((a - b).abs() < 1e-8, "{} spin-up at {a} vs {b}", m.name);
        }
        let (got, want) = (m.peak_spring_back_n, p.peak_spring_back_force_n.max(0.0));
        assert!(
            (got - want).abs() <= 1e-9 * want.max(1.0),
            "{} spring-back: {got} vs the single gear's {want}",
            m.name
        );
        assert_eq!(m.peak_wing_n.is_some(), g.wing.is_some(), "{} has a wing mode", m.name);
        if let Some(got) = m.peak_wing_n {
            let want = p.peak_wing_force_n;
            assert!(
                rel(got, want) < 1e-9,
                "{} wing force: {got} vs the single gear's {want} ({:e})",
                m.name,
                rel(got, want)
            );
        }
    }
    (o, s)
}

/// The NACA 1154 gear under TN D-8080's wing mode (the `tnd8080-elastic.toml` wing: 250 kg, 6
/// Hz, 3 % damping), written into a scratch directory named for `what`: (directory, gear file).
fn winged_main(what: &str) -> (PathBuf, PathBuf) {
    naca_with(what, "winged.toml", TND8080_WING)
}

/// TN D-8080's wing mode, the `tnd8080-elastic.toml` wing: 250 kg, 6 Hz, 3 % damping.
const TND8080_WING: &str = "[wing]\nmass = \"250 kg\"\nstiffness = \"3.55e5 N/m\"\ndamping_ratio = 0.03\n";

/// Mains with a wing mode: each strut hangs from its wing mass, which the bending spring and
/// damper join to the body; each main is the single gear's with the same `[wing]`, peaks and the
/// wing force's to 1e-9, with a spin-up at 45.7 m/s, without forward speed, and with lift below
/// weight.
#[test]
fn two_point_landing_with_a_wing_mode_equals_the_single_gear() {
    let (dir, main) = winged_main("winged");
    for landing in [
        "sink_rate = \"8.86 ft/s\"\nforward_speed = \"45.7 m/s\"",
        "sink_rate = \"8.86 ft/s\"",
        "sink_rate = \"2 m/s\"\nlift_factor = 0.7",
    ] {
        let o = two_point_equals_single_gear(&main, landing);
        assert!(o.gears[1..].iter().all(|g| g.peak_wing_n.is_some_and(|f| f > 1000.0)), "{:?}", o.gears);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A free asymmetric landing on mains with wing modes: the wing masses' motion, weight and lift
/// share and the bending springs' work enter the balances, which close.
#[test]
fn free_landing_with_wing_modes_balances_energy_and_momentum() {
    let (dir, main) = winged_main("free-winged");
    let landing = "sink_rate = \"2.7 m/s\"\nforward_speed = \"45 m/s\"\nlateral_speed = \"1 m/s\"\npitch = \"1 deg\"\n\
                   roll = \"2 deg\"\nyaw = \"3 deg\"\npitch_rate_deg_s = -4.0\nroll_rate_deg_s = 1.0";
    let a = parse(&airplane_text(&main, &gear("tnd8080-nose.toml"), landing, ""));
    let o = airframe::land(&a, &AirframeOptions { rtol: 1e-9, max_time_s: 0.8, ..AirframeOptions::default() }).unwrap();
    assert!(o.gears[1..].iter().all(|g| g.peak_wing_n.is_some_and(|f| f > 1000.0)), "{:?}", o.gears);
    assert_balances(&o, "free landing with wing modes");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn two_point_landing_equals_the_single_gear_naca1154() {
    two_point_equals_single_gear(&gear("naca1154.toml"), "sink_rate = \"8.86 ft/s\"\nforward_speed = \"45.7 m/s\"");
}

/// The NACA 1154 gear with the tables `extra` appended, written as `file` into a scratch
/// directory named for `what`: (directory, gear file).
fn naca_with(what: &str, file: &str, extra: &str) -> (PathBuf, PathBuf) {
    let text = std::fs::read_to_string(gear("naca1154.toml")).unwrap();
    let dir = std::env::temp_dir().join(format!("touchdown-airframe-{what}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let main = dir.join(file);
    std::fs::write(&main, format!("{text}\n{extra}")).unwrap();
    (dir, main)
}

/// The NACA 1154 gear with fore-aft compliance (the A3J-1's spring rate, 5 % of critical
/// damping), written into a scratch directory named for `what`: (directory, gear file).
fn compliant_main(what: &str) -> (PathBuf, PathBuf) {
    naca_with(what, "compliant.toml", "[fore_aft]\nstiffness = \"14340 lb/in\"\ndamping_ratio = 0.05\n")
}

/// With fore-aft compliance (the A3J-1's spring rate, 5 % damping, on the NACA gear): the axle
/// deflects aft in the spin-up, the wheel then rolls with it and the spring-back drives the
/// drag forward; each main is the single gear's, peaks and the spring-back's to 1e-9.
#[test]
fn two_point_landing_with_fore_aft_compliance_equals_the_single_gear() {
    let (dir, main) = compliant_main("fore-aft");
    let o = two_point_equals_single_gear(&main, "sink_rate = \"8.86 ft/s\"\nforward_speed = \"45.7 m/s\"");
    for m in &o.gears[1..] {
        assert!(
            m.peak_spring_back_n > 0.2 * m.spin_up_drag_n,
            "{}: a spring-back of {} N after {} N of spin-up drag",
            m.name,
            m.peak_spring_back_n,
            m.spin_up_drag_n
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// TN D-8080's active gear (`acolag-active.toml`) with the airplane's mass on each main gear
/// (its `mass.upper`, which the control's sensor and designed impulse take) set to half the
/// TN airplane's sprung mass, (5000 - 2 x 131) / 2 = 2369 lb, as the two-point comparison's
/// single gear has it; written into a scratch directory named for `what`: (directory, file).
fn active_main(what: &str, extra: &str) -> (PathBuf, PathBuf) {
    let text = std::fs::read_to_string(gear("acolag-active.toml")).unwrap();
    assert!(text.contains("upper = \"2411 lb\""));
    let dir = std::env::temp_dir().join(format!("touchdown-airframe-{what}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let main = dir.join("active.toml");
    std::fs::write(&main, format!("{}\n{extra}", text.replacen("upper = \"2411 lb\"", "upper = \"2369 lb\"", 1)))
        .unwrap();
    (dir, main)
}

/// ACOLAG's active control on both mains: each main is the single active gear under half the
/// airplane's sprung mass (its tire's hysteresis on, the wheel spun up from rest at 45.7 m/s),
/// peaks to 1e-9 and the control's timeline (start, low to high pressure, ramp, roll-out) and
/// its peak flows and final volume to the same tolerance as its peaks' times. The control acts:
/// it starts, transfers to injection and reaches the ramp within the landing.
#[test]
fn two_point_landing_with_active_control_equals_the_single_gear() {
    let (dir, main) = active_main("active", "");
    let (o, s) = two_point_and_single_gear(&main, "sink_rate = \"2.5 m/s\"\nforward_speed = \"45.7 m/s\"", None);
    assert_control_equals_single_gear(&main, &o, &s);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The control's timeline of each main of `o` (start, low to high pressure, ramp, roll-out) is
/// the single gear's `s` to 1e-8 s, its peak flows to the single gear's sampling and its final
/// volume to 1e-9: the control acts, transfers to injection and reaches roll-out.
fn assert_control_equals_single_gear(main: &Path, o: &AirframeOutcome, s: &touchdown::solver::Outcome) {
    let want = s.control.expect("the single gear's control record");
    let ramp_s = load_gear(main, &[]).unwrap().gear.strut.active_control.expect("a control").ramp_time_s;
    for m in &o.gears[1..] {
        let got = m.control.expect("a controlled main's record");
        let times = [
            ("control start", got.time_start_s, want.time_start_s),
            ("low to high pressure", got.time_high_pressure_s, want.time_high_pressure_s),
            ("ramp", got.time_ramp_s, want.time_ramp_s),
            ("roll-out", got.time_rollout_s, want.time_rollout_s),
            // The ramp ends at its time on both paths.
            ("the ramp's end", want.time_rollout_s, want.time_ramp_s.map(|t| t + ramp_s)),
        ];
        for (what, got, want) in times {
            let (Some(got), Some(want)) = (got, want) else {
                panic!("{} {what}: {got:?} vs the single gear's {want:?}", m.name);
            };
            assert!((got - want).abs() < 1e-8, "{} {what} at {got} s vs the single gear's {want} s", m.name);
        }
        // The single gear samples its flows at its steps' samples without refining them; the
        // airframe refines each peak: the two agree to the sampling's error.
        let flows = [
            ("bleed", got.peak_bleed_flow_m3_s, want.peak_bleed_flow_m3_s),
            ("injection", got.peak_injection_flow_m3_s, want.peak_injection_flow_m3_s),
        ];
        for (what, got, want) in flows {
            assert!(want.abs() > 1e-3, "{what}: the control moves fluid ({want} m^3/s)");
            assert!(got.abs() >= want.abs() * (1.0 - 1e-9), "{} {what}: {got} below the sampled {want}", m.name);
            assert!(rel(got, want) < 1e-4, "{} {what} flow: {got} vs the single gear's {want}", m.name);
        }
        assert!(
            (got.control_volume_m3 - want.control_volume_m3).abs() < 1e-9 * want.control_volume_m3.abs().max(1e-4),
            "{} control volume: {} vs the single gear's {}",
            m.name,
            got.control_volume_m3,
            want.control_volume_m3
        );
    }
}

/// ACOLAG's active control on mains with TN D-8080's wing mode: the sensor reads the bending
/// force F_B, the roll-out reference is the fuselage's weight less its lift, and the momentum
/// is the wing mass's. Each main is the single active gear with the same `[wing]`: peaks and
/// the wing force's to 1e-9, the control's timeline to 1e-8 s and its volume to 1e-9, at lift
/// equal to the weight (a roll-out reference of 0) and below it (0.1 of the fuselage's weight).
#[test]
fn two_point_landing_with_active_control_on_a_wing_mode_equals_the_single_gear() {
    let (dir, main) = active_main("active-winged", TND8080_WING);
    for landing in [
        "sink_rate = \"2.5 m/s\"\nforward_speed = \"45.7 m/s\"",
        "sink_rate = \"2.5 m/s\"\nforward_speed = \"45.7 m/s\"\nlift_factor = 0.9",
    ] {
        let (o, s) = two_point_and_single_gear(&main, landing, None);
        assert!(o.gears[1..].iter().all(|g| g.peak_wing_n.is_some_and(|f| f > 1000.0)), "{:?}", o.gears);
        assert_control_equals_single_gear(&main, &o, &s);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The active mains in a free landing (pitch 10.5 deg, bank and rates, a drift): the balances
/// close, and each main's control starts near A-DROP's 0.047 s, the sensed force meeting the
/// limit's upper bound.
#[test]
fn free_landing_on_active_mains_balances_energy_and_momentum() {
    let (dir, main) = active_main("active-free", "");
    let text = airplane_text(
        &main,
        &gear("tnd8080-nose.toml"),
        "sink_rate = \"2.7 m/s\"\nforward_speed = \"45.7 m/s\"\nlateral_speed = \"0.5 m/s\"\npitch = \"10.5 deg\"\n\
         roll = \"1 deg\"\nroll_rate_deg_s = 1.0",
        "",
    );
    let a = parse(&text);
    let o = airframe::land(&a, &AirframeOptions { rtol: 1e-9, max_time_s: 0.3, ..AirframeOptions::default() }).unwrap();
    assert_balances(&o, "free landing on active mains");
    for m in &o.gears[1..] {
        let c = m.control.expect("a controlled main's record");
        let start = c.time_start_s.expect("the control starts");
        assert!((0.03..0.07).contains(&start), "{} starts at {start} s", m.name);
        assert!(c.peak_bleed_flow_m3_s < 0.0 && c.time_high_pressure_s.is_some(), "{}: {c:?}", m.name);
    }
    assert!(o.gears[0].control.is_none());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The active mains on wing modes in the free landing of
/// `free_landing_on_active_mains_balances_energy_and_momentum`: the wing masses' motion and the
/// control's flows enter the balances, which close; the control starts on the bending force and
/// reaches high pressure and roll-out.
#[test]
fn free_landing_on_active_mains_with_wing_modes_balances_energy_and_momentum() {
    let (dir, main) = active_main("active-winged-free", TND8080_WING);
    let text = airplane_text(
        &main,
        &gear("tnd8080-nose.toml"),
        "sink_rate = \"2.7 m/s\"\nforward_speed = \"45.7 m/s\"\nlateral_speed = \"0.5 m/s\"\npitch = \"10.5 deg\"\n\
         roll = \"1 deg\"\nroll_rate_deg_s = 1.0\nlift_factor = 0.9",
        "",
    );
    let a = parse(&text);
    let opts = AirframeOptions { rtol: 1e-9, max_time_s: 0.3, record_history: true, ..AirframeOptions::default() };
    let o = airframe::land(&a, &opts).unwrap();
    assert_balances(&o, "free landing on active mains with wing modes");
    let columns = o.history_columns();
    let column = |name: &str| &columns.iter().find(|c| c.name == name).unwrap_or_else(|| panic!("{name}")).values;
    let t = column("t_s");
    for m in &o.gears[1..] {
        let peak = m.peak_wing_n.expect("a wing mode's peak");
        assert!(peak > 1000.0, "{}: {peak}", m.name);
        let c = m.control.expect("a controlled main's record");
        assert!(c.time_start_s.is_some(), "{}: the control starts: {c:?}", m.name);
        assert!(c.peak_bleed_flow_m3_s < 0.0 && c.time_high_pressure_s.is_some(), "{}: {c:?}", m.name);
        let rollout = c.time_rollout_s.unwrap_or_else(|| panic!("{}: the control reaches roll-out: {c:?}", m.name));
        // The history's phase codes: passive, the impact's sides, the ramp, roll-out, in that
        // order, each where the record puts it; the wing force's samples below its refined peak.
        let phase = column(&format!("{}_control_phase", m.name));
        assert_eq!((phase[0], phase[phase.len() - 1]), (0.0, 4.0), "{}", m.name);
        let rank = |p: f64| if p == 2.0 { 1.0 } else { p };
        assert!(phase.windows(2).all(|w| rank(w[1]) >= rank(w[0])), "{}: {phase:?}", m.name);
        let first = |code: f64| t[phase.iter().position(|&p| p == code).unwrap()];
        assert!(first(2.0) >= c.time_high_pressure_s.unwrap() && first(4.0) >= rollout, "{}", m.name);
        let wing = column(&format!("{}_wing_force_n", m.name));
        let largest = wing.iter().copied().fold(f64::MIN, f64::max);
        assert!(largest <= peak * (1.0 + 1e-12) && largest > 0.98 * peak, "{}: {largest} against {peak}", m.name);
        assert!(column(&format!("{}_wing_deflection_m", m.name)).iter().any(|&z| z != 0.0));
    }
    assert!(!columns.iter().any(|c| c.name.starts_with("nose_control") || c.name.starts_with("nose_wing")));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Where the runway's profile starts under the airplane file's datum in the runway tests, m.
const RUNWAY_DATUM_AT_M: f64 = 3.0;

/// On a runway of waves, and over an arresting cable met during the stroke, the same: the
/// airframe's runway is the single gear's ground under each main.
#[test]
fn two_point_landing_on_a_runway_profile_equals_the_single_gear() {
    let main = gear("naca1154.toml");
    let landing = "sink_rate = \"8.86 ft/s\"\nforward_speed = \"45.7 m/s\"";
    let waves = "roll_distance = \"60 m\"\n[[waves]]\namplitude = \"2 cm\"\nwavelength = \"9 m\"\nphase = \"0.5 rad\"\n\
                 [[waves]]\namplitude = \"0.5 cm\"\nfrequency_hz = 11.0\n";
    two_point_on_runway_equals_single_gear(&main, landing, Some(waves));
    // A cable 0.4 m ahead of the mains' axles at touchdown, met in the stroke's first 10 ms.
    let x_main = -2.8;
    let cable = format!(
        "footprint_half_length = \"3 in\"\n[[bumps]]\nposition = \"{} m\"\ndiameter = \"1.5 in\"\n",
        RUNWAY_DATUM_AT_M + x_main + 0.4
    );
    two_point_on_runway_equals_single_gear(&main, landing, Some(&cable));
}

/// On a random runway of a roughness spectrum (the shipped rough runway's ISO 8608 class B form,
/// 16 sinusoids from 0.5 to 50 m): every gear rolls over one runway, the phases of case 0 of
/// seed 0 under each, as the single gear's `[ground]` with the same spectrum has them.
#[test]
fn two_point_landing_on_a_rough_runway_equals_the_single_gear() {
    let landing = "sink_rate = \"8.86 ft/s\"\nforward_speed = \"45.7 m/s\"";
    let rough = "roll_distance = \"60 m\"\nroughness = { psd = \"64e-6 m^3\", min_wavelength = \"0.5 m\", \
                 max_wavelength = \"50 m\", sinusoids = 16 }\n";
    let o = two_point_on_runway_equals_single_gear(&gear("naca1154.toml"), landing, Some(rough));
    assert!(o.gears[1..].iter().all(|g| g.first_contact_s.is_some()));
}

/// An airplane campaign over a rough runway: each case rolls over its own runway (its phases
/// drawn from the case's stream after its inputs' words, as a gear campaign's), the same under
/// every gear, and two cases' runways differ.
#[test]
fn an_airplane_campaign_draws_one_rough_runway_per_case() {
    let dir = std::env::temp_dir().join(format!("touchdown-airframe-rough-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let runway = "[runway]\nroll_distance = \"60 m\"\n[runway.roughness]\npsd = \"64e-6 m^3\"\n\
                  min_wavelength = \"0.5 m\"\nmax_wavelength = \"50 m\"\nsinusoids = 16\n";
    let plane = dir.join("rough.toml");
    std::fs::write(
        &plane,
        airplane_text(
            &gear("naca1154.toml"),
            &gear("tnd8080-nose.toml"),
            "sink_rate = \"2 m/s\"\nforward_speed = \"45 m/s\"",
            runway,
        ),
    )
    .unwrap();
    let campaign = dir.join("campaign.toml");
    std::fs::write(
        &campaign,
        format!(
            "name = \"rough\"\nairplane = \"{}\"\ncases = 4\nseed = 7\n[inputs]\nsink_rate_mps = {{ dist = \"uniform\", min = 1.0, max = 3.0 }}\n",
            plane.display()
        ),
    )
    .unwrap();
    let c = touchdown::campaign::AirplaneCampaign::load(&campaign, None, None).unwrap_or_else(|e| panic!("{e}"));
    let phases = |k: u64| {
        let mut values = vec![0.0; c.value_columns().len()];
        c.draw(k, &mut values);
        let a = c.case_airplane(k, &values);
        let each: Vec<Vec<f64>> = a
            .mounts
            .iter()
            .map(|m| {
                let g = &m.gear.ground;
                g.waves[g.random_waves_from..g.wave_len].iter().map(|w| w.phase_rad).collect()
            })
            .collect();
        assert_eq!(each[0].len(), 16);
        assert!(each.iter().all(|p| *p == each[0]), "case {k}: the gears' runways differ");
        let mut alone = a.mounts[0].gear.ground;
        touchdown::gear::draw_phases(&mut alone, 7, k, 1);
        let want: Vec<f64> = alone.waves[alone.random_waves_from..alone.wave_len].iter().map(|w| w.phase_rad).collect();
        assert_eq!(each[0], want, "case {k}: not the case's stream");
        each[0].clone()
    };
    assert_ne!(phases(0), phases(1));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The same with an inclined strut, bearing and seal friction: the normal force at the strut
/// and its friction come from the airframe's coupled solve, and must equal the single gear's.
#[test]
fn two_point_landing_equals_the_single_gear_inclined_with_friction() {
    let text = std::fs::read_to_string(gear("naca1154.toml")).unwrap();
    let text = text
        .replace("inclination = \"0 deg\"", "inclination = \"8 deg\"\nseal_friction = \"300 N\"")
        .replace("upper_bearing_friction = 0.0", "upper_bearing_friction = 0.1")
        .replace("lower_bearing_friction = 0.0", "lower_bearing_friction = 0.1");
    let dir = std::env::temp_dir().join(format!("touchdown-airframe-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let main = dir.join("inclined.toml");
    std::fs::write(&main, text).unwrap();
    two_point_equals_single_gear(&main, "sink_rate = \"8.86 ft/s\"\npitch = \"3 deg\"");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every motion free, an asymmetric landing (roll, yaw, drift, rates): the energy balance and
/// the momentum balances close.
#[test]
fn free_landing_balances_energy_and_momentum() {
    let text = airplane_text(
        &gear("naca1154.toml"),
        &gear("tnd8080-nose.toml"),
        "sink_rate = \"2.7 m/s\"\nforward_speed = \"45 m/s\"\nlateral_speed = \"1 m/s\"\npitch = \"1 deg\"\n\
         roll = \"2 deg\"\nyaw = \"3 deg\"\npitch_rate_deg_s = -4.0\nroll_rate_deg_s = 1.0",
        "",
    );
    let a = parse(&text);
    let o = airframe::land(&a, &AirframeOptions { rtol: 1e-9, max_time_s: 0.8, ..AirframeOptions::default() }).unwrap();
    assert!(o.gears.iter().all(|g| g.first_contact_s.is_some()), "every gear touches: {:?}", o.contacts);
    assert_balances(&o, "free landing");
}

/// The same free landing over a runway of waves and across an arresting cable, on a footprint of
/// three springs (the mains meet the cable 16 ms after touchdown, in their stroke; the nose gear
/// is past it): the balances still close, and the cable raises the mains' peak vertical force
/// above the flat runway's (by 3.6 % on the left main).
#[test]
fn free_landing_over_a_cable_and_waves_balances_energy_and_momentum() {
    let landing = "sink_rate = \"2.7 m/s\"\nforward_speed = \"45 m/s\"\nlateral_speed = \"1 m/s\"\npitch = \"1 deg\"\n\
                   roll = \"2 deg\"\nyaw = \"3 deg\"\npitch_rate_deg_s = -4.0\nroll_rate_deg_s = 1.0";
    let runway = "[runway]\nfootprint_half_length = \"3 in\"\nroll_distance = \"30 m\"\n\
                  [[runway.bumps]]\nposition = \"-1.8 m\"\ndiameter = \"1.5 in\"\n\
                  [[runway.waves]]\namplitude = \"1 cm\"\nwavelength = \"7 m\"\n";
    let (main, nose) = (gear("naca1154.toml"), gear("tnd8080-nose.toml"));
    let opts = AirframeOptions { rtol: 1e-9, max_time_s: 0.8, ..AirframeOptions::default() };
    let rough = airframe::land(&parse(&airplane_text(&main, &nose, landing, runway)), &opts).unwrap();
    assert!(rough.gears.iter().all(|g| g.first_contact_s.is_some()), "every gear touches: {:?}", rough.contacts);
    assert_balances(&rough, "over a cable and waves");
    let flat = airframe::land(&parse(&airplane_text(&main, &nose, landing, "")), &opts).unwrap();
    for (r, f) in rough.gears[1..].iter().zip(&flat.gears[1..]) {
        assert!(
            r.peak_vertical_n > 1.02 * f.peak_vertical_n,
            "{}: {} against {} flat",
            r.name,
            r.peak_vertical_n,
            f.peak_vertical_n
        );
    }
}

/// The contacts of a landing alternate per gear, touchdown first: the TN D-8080 airplane's mains
/// (P-LAND's attitude) touching a rising sinusoid at its zero (the TN's 3 Hz, 0.0254 m wave, in
/// phase at touchdown) meet it once.
#[test]
fn contacts_alternate_on_a_rising_runway() {
    let dir = root().join("campaigns/airplanes");
    let text = std::fs::read_to_string(dir.join("tnd8080-acolag.toml")).unwrap();
    let runway = "[runway]\nroll_distance = \"60 m\"\n[[runway.waves]]\namplitude = \"0.0254 m\"\nfrequency_hz = 3.0\n";
    let mut a = parse_airplane(&format!("{text}\n{runway}"), &dir.join("wavy.toml")).unwrap();
    for m in &mut a.mounts {
        m.gear.strut.active_control = None;
    }
    let o = airframe::land(&a, &AirframeOptions { max_time_s: 0.3, ..AirframeOptions::default() }).unwrap();
    for g in &o.gears {
        let events: Vec<bool> = o.contacts.iter().filter(|c| c.gear == g.name).map(|c| c.touchdown).collect();
        assert!(events.iter().step_by(2).all(|&t| t), "{}: {:?}", g.name, o.contacts);
        assert!(events.iter().skip(1).step_by(2).all(|&t| !t), "{}: {:?}", g.name, o.contacts);
    }
    assert!(o.contacts.iter().filter(|c| c.touchdown).count() >= 2, "{:?}", o.contacts);
}

/// A free asymmetric landing (roll, yaw, drift, rates) on mains with fore-aft compliance: the
/// rolling wheels' constraint drag is applied where the balances count it, so they close.
#[test]
fn free_landing_on_compliant_mains_balances_energy_and_momentum() {
    let (dir, main) = compliant_main("free-fore-aft");
    let landing = "sink_rate = \"2.7 m/s\"\nforward_speed = \"45 m/s\"\nlateral_speed = \"1 m/s\"\npitch = \"1 deg\"\n\
                   roll = \"2 deg\"\nyaw = \"3 deg\"\npitch_rate_deg_s = -4.0\nroll_rate_deg_s = 1.0";
    let a = parse(&airplane_text(&main, &gear("tnd8080-nose.toml"), landing, ""));
    let o = airframe::land(&a, &AirframeOptions { rtol: 1e-9, max_time_s: 0.8, ..AirframeOptions::default() }).unwrap();
    assert!(o.gears[1..].iter().all(|g| g.time_spin_up_s.is_some() && g.peak_spring_back_n > 0.0), "{:?}", o.gears);
    assert_balances(&o, "free landing on compliant mains");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The NACA 1154 gear with a brake and its antiskid (`[brake]`, applied from first contact over
/// 50 ms, hard enough for the antiskid to act), written into a scratch directory named for
/// `what`: (directory, gear file).
fn braked_main(what: &str) -> (PathBuf, PathBuf) {
    naca_with(what, "braked.toml", "[brake]\nmax_torque = \"6000 N*m\"\napply_time = \"0 s\"\nrise_time = \"0.05 s\"\n")
}

/// Braked mains: after spin-up the wheel's slip under the brake sets the drag, on the
/// airframe's contact point as on the single gear's wheel; each main is the single gear's,
/// peaks to 1e-9, and the drag after spin-up exceeds the spin-up's.
#[test]
fn two_point_landing_with_brakes_equals_the_single_gear() {
    let (dir, main) = braked_main("braked");
    let o = two_point_equals_single_gear(&main, "sink_rate = \"8.86 ft/s\"\nforward_speed = \"45.7 m/s\"");
    for m in &o.gears[1..] {
        assert!(m.time_spin_up_s.is_some() && m.peak_drag_n > 1.05 * m.spin_up_drag_n, "{}: {m:?}", m.name);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A free asymmetric landing on braked mains: the brake's torque acts between wheel and body
/// (the momentum balances count no external moment for it) and its work is dissipated (the
/// energy balance counts it), so both close; the braked mains' drag well exceeds the free ones'.
#[test]
fn free_landing_on_braked_mains_balances_energy_and_momentum() {
    let (dir, main) = braked_main("free-braked");
    let landing = "sink_rate = \"2.7 m/s\"\nforward_speed = \"45 m/s\"\nlateral_speed = \"1 m/s\"\npitch = \"1 deg\"\n\
                   roll = \"2 deg\"\nyaw = \"3 deg\"\npitch_rate_deg_s = -4.0\nroll_rate_deg_s = 1.0";
    let opts = AirframeOptions { rtol: 1e-9, max_time_s: 0.8, ..AirframeOptions::default() };
    let braked = airframe::land(&parse(&airplane_text(&main, &gear("tnd8080-nose.toml"), landing, "")), &opts).unwrap();
    assert_balances(&braked, "free landing on braked mains");
    let free =
        airframe::land(&parse(&airplane_text(&gear("naca1154.toml"), &gear("tnd8080-nose.toml"), landing, "")), &opts)
            .unwrap();
    for (b, f) in braked.gears[1..].iter().zip(&free.gears[1..]) {
        assert!(b.peak_drag_n > 1.1 * f.peak_drag_n, "{}: {} against {}", b.name, b.peak_drag_n, f.peak_drag_n);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The airplane settled at rest on its three gears, without lift: each vertical reaction equals
/// the hand statics (force and the two moments about the c.g., the lever rule of a three-point
/// support) at the settled contact points and c.g., to 1e-6. The file's geometry gives the same
/// nose reaction to the settled attitude's small change of lever arms.
#[test]
fn settled_airplane_matches_the_hand_statics() {
    let text = airplane_text(&gear("naca1154.toml"), &gear("tnd8080-nose.toml"), "lift_factor = 0.0", "");
    let a = parse(&text);
    let s = airframe::settle(&a).unwrap();
    assert!(s.residual_g < 1e-9);
    let w = a.mass_kg * touchdown::units::G;
    // Hand statics: sum R = W, sum R (x - x_cg) = 0, sum R (y - y_cg) = 0.
    let m = nalgebra::Matrix3::from_fn(|r, c| match r {
        0 => 1.0,
        1 => s.contact_m[c][0] - s.cg_m[0],
        _ => s.contact_m[c][1] - s.cg_m[1],
    });
    let hand = m.lu().solve(&nalgebra::Vector3::new(w, 0.0, 0.0)).unwrap();
    for i in 0..3 {
        assert!(rel(s.vertical_n[i], hand[i]) < 1e-6, "gear {i}: {} vs hand {}", s.vertical_n[i], hand[i]);
    }
    // The file's geometry: the nose carries W (x_main - x_cg) / (x_main - x_nose).
    let nose_file = w * (-2.8 - -2.6f64) / (-2.8 - -0.7f64);
    assert!(rel(s.vertical_n[0], nose_file) < 5e-2, "{} vs {nose_file} from the file's geometry", s.vertical_n[0]);
    assert!(rel(s.vertical_n[1], s.vertical_n[2]) < 1e-9, "the mains share alike");
}

/// A one-gear landing: right wing down, the right main touches first and the airplane rolls
/// left (away from it); mirrored, the other way.
#[test]
fn one_gear_landing_rolls_away_from_the_gear() {
    for (roll, first, other) in [(3.0f64, 2, 1), (-3.0, 1, 2)] {
        let text = airplane_text(
            &gear("naca1154.toml"),
            &gear("tnd8080-nose.toml"),
            &format!("sink_rate = \"2.7 m/s\"\nforward_speed = \"45 m/s\"\nroll = \"{roll} deg\""),
            "",
        );
        let a = parse(&text);
        let o =
            airframe::land(&a, &AirframeOptions { rtol: 1e-9, max_time_s: 0.5, ..AirframeOptions::default() }).unwrap();
        assert_balances(&o, "one-gear landing");
        assert_eq!(o.contacts[0].gear, o.gears[first].name, "{:?}", o.contacts);
        assert_eq!(o.gears[first].first_contact_s, Some(0.0));
        let second = o.gears[other].first_contact_s.expect("the other main touches later");
        let at_second = o.gears[other].attitude_at_contact_deg.unwrap()[0];
        assert!(
            second > 0.0 && at_second.abs() < roll.abs() - 0.1,
            "roll {at_second} deg at the second contact, {second} s"
        );
        assert_eq!(at_second.signum(), roll.signum(), "it rolls level, not through");
    }
}

/// A drift landing (the airplane sliding to the right over the runway): the side forces on both
/// mains push left, inward at the right main and outward at the left main, as the 25.485 side
/// load condition has them (0.8 of the vertical reaction inward on one side, 0.6 outward on the
/// other). The dynamic ratios are printed beside those factors; the signs are the test.
#[test]
fn drift_landing_side_forces_have_the_regulation_signs() {
    let text = airplane_text(
        &gear("naca1154.toml"),
        &gear("tnd8080-nose.toml"),
        "sink_rate = \"2.7 m/s\"\nforward_speed = \"45 m/s\"\nlateral_speed = \"1.5 m/s\"",
        "",
    );
    let a = parse(&text);
    let o = airframe::land(&a, &AirframeOptions { rtol: 1e-9, max_time_s: 0.5, ..AirframeOptions::default() }).unwrap();
    assert_balances(&o, "drift landing");
    let (left, right) = (&o.gears[1], &o.gears[2]);
    println!(
        "drift landing: side/vertical at the peak vertical force: right main (inward) {:.3}, left main (outward) {:.3}; \
         25.485's static factors 0.8 inward, 0.6 outward",
        -right.side_to_vertical_at_peak, -left.side_to_vertical_at_peak
    );
    assert!(
        right.peak_side_n < 0.0 && right.side_to_vertical_at_peak < 0.0,
        "right main inward (to the left): {right:?}"
    );
    assert!(left.peak_side_n < 0.0 && left.side_to_vertical_at_peak < 0.0, "left main outward (to the left): {left:?}");
}

/// The shipped airplanes land and close their balances.
#[test]
fn shipped_airplanes_land() {
    for file in ["tnd8080.toml", "tnd8080-elastic.toml", "transport-twin.toml"] {
        let a = airframe::load_airplane(&root().join("campaigns/airplanes").join(file)).unwrap();
        let o = airframe::land(&a, &AirframeOptions { rtol: 1e-8, ..AirframeOptions::default() }).unwrap();
        assert_balances(&o, file);
        assert!(o.gears.iter().skip(1).all(|g| g.peak_vertical_n > 0.0), "{file}: the mains touch");
        // Only the elastic mains have a wing mode, and it carries load.
        let winged = file == "tnd8080-elastic.toml";
        assert!(o.gears.iter().skip(1).all(|g| g.peak_wing_n.is_some_and(|f| f > 0.0) == winged), "{file}");
    }
}

/// The bad airplane files of tests/bad_input/airplanes: exit 2, one message naming the file, the
/// key and the problem.
#[test]
fn bad_airplane_files_exit_2_naming_the_key() {
    let cases = [
        ("gear_outside_airframe.toml", "gear[2].position", "outside the airframe's box"),
        ("nose_behind_mains.toml", "gear[0].position", "is not ahead of the gear \"left_main\" at x = -2.8 m"),
        ("nose_behind_cg.toml", "gear[0].position", "is not ahead of the c.g. envelope's forward limit"),
        ("cg_outside_envelope.toml", "airframe.cg", "outside the envelope"),
        ("cg_override_outside_envelope.toml", "landing.cg_x", "outside the envelope"),
        ("singular_inertia.toml", "airframe.ixz", "not positive definite"),
        ("unknown_key.toml", "airframe.ixxx", "did you mean \"ixx\"?"),
        ("missing_gear_file.toml", "gear[0].gear", "cannot read the gear file"),
        ("gear_with_band_pass.toml", "gear[1].gear", "a band-pass valve"),
        ("gear_with_ground_profile.toml", "gear[1].gear", "a ground profile"),
        ("design_of_no_gear.toml", "design[0].gear", "\"tail\" is no gear of this airplane"),
        ("design_load_not_a_force.toml", "design[0].vertical", "expected a force"),
        ("runway_with_platform.toml", "runway.platform", "a drop platform"),
        ("runway_static_start.toml", "runway.start", "a roll-out of one gear"),
        ("runway_roughness_band_reversed.toml", "runway.roughness.max_wavelength", "must exceed min_wavelength"),
        ("runway_wave_by_frequency_at_rest.toml", "runway.waves", "needs a forward speed"),
    ];
    let dir = root().join("tests/bad_input/airplanes");
    for (file, key, problem) in cases {
        let path = dir.join(file);
        assert!(path.exists(), "{file}");
        let o = Command::new(env!("CARGO_BIN_EXE_touchdown")).arg("airplane").arg(&path).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{file}: {err}");
        assert!(err.contains(file), "{file}: the message names the file: {err}");
        assert!(err.contains(&format!("{key}: ")), "{file}: the message names {key}: {err}");
        assert!(err.contains(problem), "{file}: the message says {problem:?}: {err}");
        assert!(o.stdout.is_empty(), "{file}: nothing printed");
    }
}

/// `touchdown airplane --json`: one object with the airframe's values and an object per gear,
/// the flags overriding the file; a flag of the wrong dimension is exit 2 naming it.
#[test]
fn airplane_command_prints_json_and_refuses_bad_flags() {
    let file = root().join("campaigns/airplanes/tnd8080.toml");
    let o = Command::new(env!("CARGO_BIN_EXE_touchdown"))
        .arg("airplane")
        .arg(&file)
        .args(["--json", "--roll", "2 deg", "--sink-rate", "8 ft/s", "--max-time", "0.3 s"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["airplane"], "tnd8080");
    assert_eq!(v["contacts"][0]["gear"], "right_main", "right wing down: the right main first");
    let right = &v["gears"]["right_main"];
    assert!(right["peak_vertical_n"].as_f64().unwrap() > 0.0);
    let attitude = right["attitude_at_contact_deg"].as_array().unwrap();
    assert!((attitude[0].as_f64().unwrap() - 2.0).abs() < 1e-9, "{attitude:?}");
    assert!(v["energy_error"].as_f64().unwrap().abs() < 1e-6);
    for (flag, value, message) in [
        ("--sink-rate", "3 psi", "--sink-rate \"3 psi\": expected a velocity"),
        ("--roll", "3", "--roll \"3\": expected an angle"),
        ("--lift-factor", "3", "--lift-factor: must be in [0, 2]"),
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_touchdown"))
            .arg("airplane")
            .arg(&file)
            .args([flag, value])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}: {err}");
        assert!(err.contains(message), "{flag} {value}: {err}");
        assert!(o.stdout.is_empty());
    }
}

/// Every number of the shipped airplane file replaced in turn by an extreme or wrong one: the
/// reader answers Ok (and its landing a result) or a message naming the file, never a panic.
#[test]
fn airplane_reader_never_panics_on_mutated_numbers() {
    let path = root().join("campaigns/airplanes/transport-twin.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let numbers = ["0", "-0.5", "1e300", "-1e300", "nan", "inf", "1e-300", "\"x\"", "true"];
    let mut tried = 0;
    for (i, line) in text.lines().enumerate() {
        let Some((key, value)) = line.split_once(" = ") else { continue };
        if key.starts_with('#') {
            continue;
        }
        for n in numbers {
            // The number inside a quantity string, or the whole value.
            let value = value.split('#').next().unwrap().trim();
            let new = match value.strip_prefix('"').and_then(|v| v.split_once(' ')) {
                Some((_, unit)) => format!("\"{n} {unit}"),
                None => n.to_string(),
            };
            let mutated: Vec<String> = text
                .lines()
                .enumerate()
                .map(|(j, l)| if j == i { format!("{key} = {new}") } else { l.to_string() })
                .collect();
            match parse_airplane(&mutated.join("\n"), &path) {
                // A few steps of its landing: an answer, never a panic.
                Ok(a) => {
                    let _ = airframe::land(
                        &a,
                        &AirframeOptions { max_time_s: 1e-3, max_steps: 50, ..AirframeOptions::default() },
                    );
                }
                Err(e) => assert!(e.to_string().contains("transport-twin.toml"), "line {i} {n}: {e}"),
            }
            tried += 1;
        }
    }
    assert!(tried > 200, "{tried}");
}

/// A landing's time history (`record_history`, `touchdown airplane --history`) samples the
/// landing it belongs to and changes nothing else: every other result is the unrecorded
/// landing's, bit for bit; the samples run from first contact to the end; each gear's largest
/// sampled vertical force lies just under its located peak; and the file has a column per gear
/// and channel, with its unit. A landing stopped with its peaks at the time limit is flagged.
#[test]
fn the_time_history_samples_the_landing_without_changing_it() {
    let landing = "sink_rate = \"2.7 m/s\"\nforward_speed = \"45 m/s\"\nlateral_speed = \"1 m/s\"\npitch = \"1 deg\"\n\
                   roll = \"2 deg\"\nyaw = \"3 deg\"";
    let (main, nose) = (gear("naca1154.toml"), gear("tnd8080-nose.toml"));
    let a = parse(&airplane_text(&main, &nose, landing, ""));
    let opts = AirframeOptions { max_time_s: 0.8, ..AirframeOptions::default() };
    let plain = airframe::land(&a, &opts).unwrap();
    let recorded = airframe::land(&a, &AirframeOptions { record_history: true, ..opts }).unwrap();
    let h = &recorded.history;
    assert!(plain.history.is_empty());
    assert_eq!(AirframeOutcome { history: Vec::new(), ..recorded.clone() }, plain, "recording changed the landing");
    assert_eq!(h[0].t_s, 0.0);
    assert_eq!(h.last().unwrap().t_s, recorded.end_time_s);
    assert!(h.windows(2).all(|w| w[1].t_s > w[0].t_s), "the samples' times increase");
    assert!(h.len() > 4 * recorded.steps as usize / 2, "{} samples of {} steps", h.len(), recorded.steps);
    for (i, g) in recorded.gears.iter().enumerate() {
        let sampled = h.iter().map(|s| s.gears[i].vertical_n).fold(f64::NEG_INFINITY, f64::max);
        let peak = g.peak_vertical_n;
        assert!(sampled <= peak * (1.0 + 1e-12) && sampled > 0.97 * peak, "{}: sampled {sampled}, peak {peak}", g.name);
    }
    let up = h.iter().map(|s| s.cg_accel_up_g).fold(f64::NEG_INFINITY, f64::max);
    assert!(up <= recorded.peak_cg_accel_up_g * (1.0 + 1e-12) && up > 0.97 * recorded.peak_cg_accel_up_g);

    // The command's file, as CSV and as Parquet.
    let dir = std::env::temp_dir().join(format!("touchdown-airplane-history-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let plane = root().join("campaigns/airplanes/tnd8080.toml");
    for name in ["h.csv", "h.parquet"] {
        let path = dir.join(name);
        let o = Command::new(env!("CARGO_BIN_EXE_touchdown"))
            .args(["airplane", plane.to_str().unwrap(), "--condition", "level-three-point", "--history"])
            .arg(&path)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(!String::from_utf8_lossy(&o.stderr).contains("reached --max-time"), "it lifts off before 1 s");
        let names: Vec<String> = if name.ends_with(".csv") {
            let text = std::fs::read_to_string(&path).unwrap();
            let rows: Vec<&str> = text.lines().collect();
            assert!(rows.len() > 100, "{} rows", rows.len());
            rows[0].split(',').map(str::to_string).collect()
        } else {
            let file = std::fs::File::open(&path).unwrap();
            let reader = parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(file).unwrap();
            let schema = reader.schema().clone();
            let unit = |c: &str| schema.field_with_name(c).unwrap().metadata().get("unit").cloned();
            assert_eq!(unit("nose_vertical_force_n").as_deref(), Some("N"));
            assert_eq!(unit("right_main_stroke_m").as_deref(), Some("m"));
            assert_eq!(unit("pitch_deg").as_deref(), Some("deg"));
            schema.fields().iter().map(|f| f.name().clone()).collect()
        };
        assert_eq!(names[0], "t_s");
        for g in ["nose", "left_main", "right_main"] {
            for c in ["vertical_force_n", "drag_force_n", "side_force_n", "strut_force_n", "stroke_m"] {
                assert!(names.contains(&format!("{g}_{c}")), "{name}: no {g}_{c} in {names:?}");
            }
        }
        assert!(
            names.ends_with(
                &["cg_accel_up_g", "cg_accel_xb_g", "cg_accel_zb_g", "load_factor_z", "roll_deg", "pitch_deg"]
                    .map(String::from)
            )
        );
    }
    // Stopped at 20 ms, the gears still loading: the command says their peaks may lie beyond.
    let o = Command::new(env!("CARGO_BIN_EXE_touchdown"))
        .args(["airplane", plane.to_str().unwrap(), "--condition", "level-three-point", "--max-time", "0.02 s"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("reached --max-time (0.02 s) with the peak vertical force of nose, left_main, right_main"),
        "{stderr}"
    );
    let o = Command::new(env!("CARGO_BIN_EXE_touchdown"))
        .args(["airplane", plane.to_str().unwrap(), "--history", dir.join("h.txt").to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "an unknown history format is bad input");
    assert!(!dir.join("h.txt").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The TN D-8080 airplane on its ACOLAG mains (`tnd8080-acolag.toml`) is `tnd8080.toml` but its
/// mains' gear file, its friction and its landing: its airframe, envelope, geometry, aero, nose
/// gear and the mains' mounting are that file's, so that the placeholders are declared once in
/// effect (the files cannot include one another).
#[test]
fn the_acolag_airplane_is_the_tnd8080_airplane_on_other_mains() {
    let dir = root().join("campaigns/airplanes");
    let base = airframe::load_airplane(&dir.join("tnd8080.toml")).unwrap();
    let acolag = airframe::load_airplane(&dir.join("tnd8080-acolag.toml")).unwrap();
    assert_eq!((acolag.mass_kg, acolag.cg_m, acolag.inertia_kg_m2), (base.mass_kg, base.cg_m, base.inertia_kg_m2));
    assert_eq!((acolag.envelope, acolag.geometry, acolag.aero), (base.envelope, base.geometry, base.aero));
    assert_eq!(acolag.mounts[0], base.mounts[0], "the nose gear");
    for (a, b) in acolag.mounts.iter().zip(&base.mounts).skip(1) {
        assert_eq!((&a.name, a.position_m, a.cornering), (&b.name, b.position_m, b.cornering));
        assert_eq!(a.gear_path.file_name().unwrap(), "acolag-active.toml");
        assert!(a.gear.strut.active_control.is_some());
    }
}
