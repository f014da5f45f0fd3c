//! Assembles the WGSL source: a prelude of constants generated from Rust (sizes, indices, codes,
//! physical constants), then the shader files in dependency order. WGSL has no `#include`, and
//! generating the constants keeps one source of truth.

use super::layout::{
    GROUND_SHAPE_COSINE, GROUND_SHAPE_ENVELOPE, GROUND_SHAPE_TABLE, METHOD_DOPRI5, METHOD_RK4, TIRE_LAW_SEGMENTS,
    TIRE_LAW_TABLE,
};
use crate::model::ground::{MAX_BUMPS, MAX_CONTOUR_POINTS, MAX_WAVES, N_SPRINGS};
use crate::model::params::{MAX_PIN_POINTS, MAX_TIRE_SEGMENTS, MAX_TIRE_TABLE, TireLaw};
use crate::model::state::{N_CORE_STATE, N_STATE, has_optional_states, ix};
use crate::model::strut::{END_STOP_DAMPING_RAMP, LAMINAR_FANNING_RE, MERRITT_SWITCH, MIN_AIR_VOLUME_RATIO};
use crate::solver::Status;
use crate::solver::events::{DIRECTIONS, Direction, N_EVENTS, ev};
use crate::solver::peaks::{N_METRICS, metric};
use crate::solver::turning::{MAX_TURNING_POINTS, TURNING_GATE_W};
use crate::units::G;
use std::fmt::Write;

/// Invocations per workgroup (one case each). 64 fills the SIMD width of every adapter we know
/// (8 on lavapipe, 32 or 64 on hardware).
pub const WORKGROUP_SIZE: u32 = 64;

/// The shader files, in the order they are concatenated.
const PARTS: [&str; 8] = [
    include_str!("../../shaders/common.wgsl"),
    include_str!("../../shaders/ground.wgsl"),
    include_str!("../../shaders/model.wgsl"),
    include_str!("../../shaders/ode.wgsl"),
    include_str!("../../shaders/events.wgsl"),
    include_str!("../../shaders/peaks.wgsl"),
    include_str!("../../shaders/turning.wgsl"),
    include_str!("../../shaders/landing.wgsl"),
];

// shaders/peaks.wgsl tracks the metrics from METRIC_LOOP_SPLIT = 10 on only for the optional states.
const _: () = assert!(metric::SPRING_BACK_FORCE == 10 && metric::WING_FORCE == 11 && N_METRICS == 12);

/// The builds of the landing shader, each specialized to the parts of the model its cases use.
///
/// lavapipe (and any SIMD-style driver) runs both sides of a branch its lanes disagree on, and
/// on lavapipe every branch: code a case never needs still costs it time unless the build
/// leaves it out. The parts worth a build of their own:
/// - the optional state variables (a wing mode, fore-aft compliance) nearly double the state, and
///   every stage of a step, the dense output and the error norm carry it: with them every case
///   ran 3 times slower;
/// - a ground profile (bumps, cables, waves under a rolling tire): its elevation, edges and
///   footprint springs cost a flat-ground case about a quarter of its time;
/// - the strut's and the tire's laws beyond the simplest (a metering pin's table, Wahi's
///   discharge coefficient, a snubber, a tabulated tire): left out together, the NACA 1154
///   gear's cases (a constant orifice and power-law tire segments) ran 25 % faster;
/// - tire segments that start beyond zero deflection: each takes a logarithm of its own at every
///   evaluation, where segments from zero share the deflection's (about a tenth of the NACA 1154
///   gear's time).
///
/// A build without a part hands back a case that needs it (`STATUS_NEEDS_CPU`) rather than
/// computing it without; the host sends each case to the build that has its parts
/// (`Variant::for_case`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Variant {
    /// All `N_STATE` state variables, rather than the first `N_CORE_STATE`.
    pub optional_states: bool,
    /// The ground may have a profile under the tire.
    pub ground_profile: bool,
    /// The net orifice area may be a metering pin's table over the stroke.
    pub metering_pin: bool,
    /// The metering orifice may have Wahi's discharge coefficient.
    pub wahi_discharge: bool,
    /// The strut may have a snubber.
    pub snubber: bool,
    /// The tire's loading curve may be a table.
    pub tire_table: bool,
    /// The tire's segments may start beyond zero deflection (a dead zone, as Theisen's tire's).
    pub tire_offsets: bool,
}

/// Number of parts a build may have or leave out (the fields of `Variant`).
const N_PARTS: usize = 7;

impl Variant {
    /// Every build, by `index`.
    pub const ALL: [Variant; 1 << N_PARTS] = {
        let mut all = [Variant::PLAIN; 1 << N_PARTS];
        let mut i = 0;
        while i < all.len() {
            all[i] = Variant {
                optional_states: i & 1 != 0,
                ground_profile: i & 2 != 0,
                metering_pin: i & 4 != 0,
                wahi_discharge: i & 8 != 0,
                snubber: i & 16 != 0,
                tire_table: i & 32 != 0,
                tire_offsets: i & 64 != 0,
            };
            i += 1;
        }
        all
    };

    /// The build without any of the parts: a landing on level ground of a gear with a constant
    /// orifice and power-law tire segments, as the NACA 1154 gear's.
    pub const PLAIN: Variant = Variant {
        optional_states: false,
        ground_profile: false,
        metering_pin: false,
        wahi_discharge: false,
        snubber: false,
        tire_table: false,
        tire_offsets: false,
    };

    /// The variant that computes `case`.
    pub fn for_case(case: &crate::model::CaseInput) -> Self {
        let g = &case.gear;
        Variant {
            optional_states: has_optional_states(g),
            ground_profile: !g.ground.is_flat(case.landing.forward_speed_mps),
            metering_pin: g.strut.orifice.len > 1,
            wahi_discharge: g.strut.wahi_discharge.is_some(),
            snubber: g.strut.snubber.is_some(),
            tire_table: matches!(g.tire.law, TireLaw::Table { .. }),
            tire_offsets: tire_has_offsets(&g.tire.law),
        }
    }

    /// Its place in `ALL`.
    pub fn index(self) -> usize {
        [
            self.optional_states,
            self.ground_profile,
            self.metering_pin,
            self.wahi_discharge,
            self.snubber,
            self.tire_table,
            self.tire_offsets,
        ]
        .iter()
        .enumerate()
        .map(|(bit, &on)| usize::from(on) << bit)
        .sum()
    }

    /// Number of state variables in this variant's `State`.
    pub fn n_state(self) -> usize {
        if self.optional_states { N_STATE } else { N_CORE_STATE }
    }
}

/// Whether a segment of the tire's loading curve or unloading rule in use starts beyond zero
/// deflection (mirrored by the shader's `tire_has_offsets`).
fn tire_has_offsets(law: &TireLaw) -> bool {
    let TireLaw::Segments { len, loading, hysteresis, .. } = law else { return false };
    let unloading = hysteresis.as_ref().map_or(&[][..], |h| &h.unloading[..h.len]);
    loading[..*len].iter().chain(unloading).any(|seg| seg.z0_m != 0.0)
}

/// Name of the compute entry point.
pub const ENTRY_POINT: &str = "simulate_cases";

fn upper(s: &str) -> String {
    s.to_ascii_uppercase()
}

fn direction_code(d: Direction) -> u32 {
    match d {
        Direction::Rising => 0,
        Direction::Falling => 1,
        Direction::Both => 2,
    }
}

/// The smallest k with 2^k >= n.
fn ceil_log2(n: usize) -> u32 {
    usize::BITS - (n - 1).leading_zeros()
}

/// The complete WGSL source of one variant of the landing shader.
pub fn shader_source(variant: Variant) -> String {
    let mut s = String::from("// Generated by src/gpu/shader.rs: constants shared with Rust.\n");
    let mut u = |name: &str, v: u32| writeln!(s, "const {name}: u32 = {v}u;").expect("writing to a String");
    u("WORKGROUP_SIZE", WORKGROUP_SIZE);
    u("N_STATE", variant.n_state() as u32);
    u("N_CORE_STATE", N_CORE_STATE as u32);
    u("N_EVENTS", N_EVENTS as u32);
    u("N_METRICS", N_METRICS as u32);
    u("MAX_PIN_POINTS", MAX_PIN_POINTS as u32);
    u("MAX_TIRE_SEGMENTS", MAX_TIRE_SEGMENTS as u32);
    u("MAX_TIRE_TABLE", MAX_TIRE_TABLE as u32);
    // Halvings that take a binary search over a table's points down to one.
    u("PIN_SEARCH_PASSES", ceil_log2(MAX_PIN_POINTS));
    u("TIRE_TABLE_SEARCH_PASSES", ceil_log2(MAX_TIRE_TABLE));
    u("MAX_TURNING_POINTS", MAX_TURNING_POINTS as u32);
    u("METHOD_DOPRI5", METHOD_DOPRI5);
    u("METHOD_RK4", METHOD_RK4);
    u("TIRE_LAW_SEGMENTS", TIRE_LAW_SEGMENTS);
    u("TIRE_LAW_TABLE", TIRE_LAW_TABLE);
    u("MAX_BUMPS", MAX_BUMPS as u32);
    u("MAX_CONTOUR_POINTS", MAX_CONTOUR_POINTS as u32);
    u("MAX_WAVES", MAX_WAVES as u32);
    u("N_SPRINGS", N_SPRINGS as u32);
    u("GROUND_SHAPE_ENVELOPE", GROUND_SHAPE_ENVELOPE);
    u("GROUND_SHAPE_COSINE", GROUND_SHAPE_COSINE);
    u("GROUND_SHAPE_TABLE", GROUND_SHAPE_TABLE);
    for (name, i) in [
        ("Z1", ix::Z1),
        ("Z2", ix::Z2),
        ("V1", ix::V1),
        ("V2", ix::V2),
        ("OMEGA", ix::OMEGA),
        ("W_STRUT", ix::W_STRUT),
        ("W_TIRE", ix::W_TIRE),
        ("W_AXIAL", ix::W_AXIAL),
        ("Q_AIR", ix::Q_AIR),
        ("ZF", ix::ZF),
        ("VF", ix::VF),
        ("X", ix::X),
        ("VX", ix::VX),
        ("W_WING_DAMPER", ix::W_WING_DAMPER),
        ("W_FORE_AFT_DAMPER", ix::W_FORE_AFT_DAMPER),
        ("W_DRAG", ix::W_DRAG),
    ] {
        u(&format!("IX_{name}"), i as u32);
    }
    for (name, i) in [
        ("CONTACT", ev::CONTACT),
        ("TIRE_PEAK", ev::TIRE_PEAK),
        ("UPPER_LOWEST", ev::UPPER_LOWEST),
        ("UPPER_HIGHEST", ev::UPPER_HIGHEST),
        ("SPIN_UP", ev::SPIN_UP),
        ("STROKE_REVERSAL", ev::STROKE_REVERSAL),
        ("TOP_OUT", ev::TOP_OUT),
        ("END_STOP", ev::END_STOP),
        ("AIR_EXHAUSTED", ev::AIR_EXHAUSTED),
        ("BREAKOUT_COMPRESSION", ev::BREAKOUT_COMPRESSION),
        ("BREAKOUT_EXTENSION", ev::BREAKOUT_EXTENSION),
        ("TIRE_MEMORY", ev::TIRE_MEMORY),
        ("TIRE_KINK", ev::TIRE_KINK),
        ("BUMP_MET", ev::BUMP_MET),
    ] {
        u(&format!("EV_{name}"), i as u32);
    }
    for (name, d) in [("RISING", Direction::Rising), ("FALLING", Direction::Falling), ("BOTH", Direction::Both)] {
        u(&format!("DIR_{name}"), direction_code(d));
    }
    for (name, i) in [
        ("GROUND_FORCE", metric::GROUND_FORCE),
        ("STRUT_FORCE", metric::STRUT_FORCE),
        ("UPPER_ACCEL", metric::UPPER_ACCEL),
        ("LOWER_ACCEL", metric::LOWER_ACCEL),
        ("STROKE", metric::STROKE),
        ("TIRE_DEFLECTION", metric::TIRE_DEFLECTION),
        ("STROKE_RATE", metric::STROKE_RATE),
        ("DRAG_FORCE", metric::DRAG_FORCE),
        ("UPPER_DISPLACEMENT", metric::UPPER_DISPLACEMENT),
        ("SPRING_BACK_FORCE", metric::SPRING_BACK_FORCE),
        ("WING_FORCE", metric::WING_FORCE),
        ("CROSSING_INCREMENT", metric::CROSSING_INCREMENT),
    ] {
        u(&format!("METRIC_{name}"), i as u32);
    }
    for st in Status::ALL {
        u(&format!("STATUS_{}", upper(st.as_str())), st as u32);
    }
    u("STATUS_NEEDS_CPU", super::layout::STATUS_NEEDS_CPU);
    for (i, e) in super::layout::END_REASONS.iter().enumerate() {
        u(&format!("END_{}", upper(e.as_str())), i as u32);
    }
    let dirs: Vec<String> = DIRECTIONS.iter().map(|d| format!("{}u", direction_code(*d))).collect();
    writeln!(s, "const EVENT_DIRECTIONS = array<u32, {N_EVENTS}>({});", dirs.join(", ")).expect("String");
    // Every event function inactive (1): where `event_values` starts, as a constant rather than
    // a loop of N_EVENTS passes.
    writeln!(s, "const INACTIVE_EVENTS = array<f32, {N_EVENTS}>({});", vec!["1.0"; N_EVENTS].join(", "))
        .expect("String");
    writeln!(s, "const HAS_OPTIONAL_STATES: bool = {};", variant.optional_states).expect("String");
    writeln!(s, "const HAS_GROUND_PROFILE: bool = {};", variant.ground_profile).expect("String");
    writeln!(s, "const HAS_METERING_PIN: bool = {};", variant.metering_pin).expect("String");
    writeln!(s, "const HAS_WAHI_DISCHARGE: bool = {};", variant.wahi_discharge).expect("String");
    writeln!(s, "const HAS_SNUBBER: bool = {};", variant.snubber).expect("String");
    writeln!(s, "const HAS_TIRE_TABLE: bool = {};", variant.tire_table).expect("String");
    writeln!(s, "const HAS_TIRE_OFFSETS: bool = {};", variant.tire_offsets).expect("String");
    writeln!(s, "const G: f32 = {G:?};").expect("String");
    writeln!(s, "const MIN_AIR_VOLUME_RATIO: f32 = {MIN_AIR_VOLUME_RATIO:?};").expect("String");
    writeln!(s, "const TURNING_GATE_W: f32 = {TURNING_GATE_W:?};").expect("String");
    writeln!(s, "const END_STOP_DAMPING_RAMP: f32 = {END_STOP_DAMPING_RAMP:?};").expect("String");
    writeln!(s, "const PI: f32 = {:?};", std::f64::consts::PI as f32).expect("String");
    writeln!(s, "const LAMINAR_FANNING_RE: f32 = {LAMINAR_FANNING_RE:?};").expect("String");
    writeln!(s, "const MERRITT_SWITCH: f32 = {MERRITT_SWITCH:?};").expect("String");
    for part in PARTS {
        s.push('\n');
        s.push_str(part);
    }
    super::unroll::unroll_fixed_loops(&s)
}
