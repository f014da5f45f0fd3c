//! Assembles the WGSL source: a prelude generated from Rust (sizes, indices, codes, the build's
//! parts, physical constants, and the structs shared with the host, `gpu::wgsl`), then the shader
//! files in dependency order. WGSL has no `#include`, and generating the prelude keeps one source
//! of truth: each of these is declared once, in Rust.

use super::layout::{
    GROUND_SHAPE_COSINE, GROUND_SHAPE_ENVELOPE, GROUND_SHAPE_TABLE, METHOD_DOPRI5, METHOD_RK4, SHARED_STRUCTS,
    STATUS_CUT, STATUS_NEEDS_CPU, STATUS_SUSPENDED, TIRE_LAW_SEGMENTS, TIRE_LAW_TABLE, TRACKED_SLOTS, wide,
};
use super::precision::{self, Precision};
use crate::model::band_pass::{MIN_HP_VOLUME_RATIO, N_VALVE};
use crate::model::ground::{MAX_BUMPS, MAX_CONTOUR_POINTS, MAX_WAVES, N_SPRINGS};
use crate::model::params::{MAX_PIN_POINTS, MAX_TIRE_SEGMENTS, MAX_TIRE_TABLE, MAX_VOLUME_POINTS, TireLaw};
use crate::model::state::{
    N_CONTROL, N_CONTROL_STATE, N_CORE_STATE, N_OPTIONAL_STATE, N_STATE, has_optional_states, ix,
};
use crate::model::strut::{END_STOP_DAMPING_RAMP, LAMINAR_FANNING_RE, MERRITT_SWITCH, MIN_AIR_VOLUME_RATIO};
use crate::solver::events::{DIRECTIONS, Direction, N_EVENTS, ev};
use crate::solver::landing::LPM_PER_M3_S;
use crate::solver::ode::STIFF_BLOCK;
use crate::solver::peaks::{FORCES_SAMPLE_WGSL, N_METRICS, metric};
use crate::solver::turning::{MAX_TURNING_POINTS, TURNING_GATE_W};
use crate::solver::{EndReason, Status};
use crate::units::G;
use std::fmt::Write;

/// Invocations per workgroup (one case each). 64 fills the SIMD width of every adapter we know
/// (8 on lavapipe, 32 or 64 on hardware).
pub const WORKGROUP_SIZE: u32 = 64;

/// The shader files, in the order they are concatenated.
const PARTS: [&str; 10] = [
    include_str!("../../shaders/common.wgsl"),
    include_str!("../../shaders/ground.wgsl"),
    include_str!("../../shaders/model.wgsl"),
    include_str!("../../shaders/band_pass.wgsl"),
    include_str!("../../shaders/active_control.wgsl"),
    include_str!("../../shaders/ode.wgsl"),
    include_str!("../../shaders/events.wgsl"),
    include_str!("../../shaders/peaks.wgsl"),
    include_str!("../../shaders/turning.wgsl"),
    include_str!("../../shaders/landing.wgsl"),
];

/// Declares `Variant`, one `bool` per part a build may have or leave out, each the shader's
/// `HAS_<PART>` constant, with `N_PARTS`, `ALL`, `PLAIN`, `index` and `parts`: a part is written
/// once (and tested in `Variant::for_case` and the shader's `simulate_cases`).
macro_rules! variant_parts {
    ($(#[$doc:meta])* pub struct Variant { $($(#[$part_doc:meta])* pub $part:ident: bool,)* }) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub struct Variant {
            $($(#[$part_doc])* pub $part: bool,)*
        }

        /// Names of the parts, in the order of `Variant::index`'s bits.
        const PART_NAMES: &[&str] = &[$(stringify!($part)),*];

        /// Number of parts a build may have or leave out (the fields of `Variant`).
        const N_PARTS: usize = PART_NAMES.len();

        impl Variant {
            /// The build with part `k` where bit `k` of `index` is set.
            const fn from_index(index: usize) -> Variant {
                let mut bits = [false; N_PARTS];
                let mut k = 0;
                while k < N_PARTS {
                    bits[k] = index >> k & 1 != 0;
                    k += 1;
                }
                let [$($part),*] = bits;
                Variant { $($part),* }
            }

            /// Whether it has each part, in the order of `PART_NAMES`.
            fn parts(self) -> [bool; N_PARTS] {
                [$(self.$part),*]
            }
        }
    };
}

variant_parts! {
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
    ///   gear's time);
    /// - a band-pass valve: its four state variables, its rates and Jacobian, the LU of its block
    ///   and the Rosenbrock stages. It comes with the optional states (the valve's follow them in
    ///   the state): a build with the valve but not them does not exist (`Variant::ALL`);
    /// - TN D-8080's active control: its seven state variables after the valve's, its flow's
    ///   exact solve, its sensor and its four events. It too comes with the optional states, and
    ///   never with the valve (a gear has one or the other, `gear::strut`).
    ///
    /// A build without a part hands back a case that needs it (`STATUS_NEEDS_CPU`) rather than
    /// computing it without; the host sends each case to the build that has its parts
    /// (`Variant::for_case`).
    pub struct Variant {
        /// The `N_OPTIONAL_STATE` state variables, rather than the first `N_CORE_STATE`.
        pub optional_states: bool,
        /// The ground may have a profile under the tire, or be a moving drop platform.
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
        /// The strut may have a band-pass valve: all `N_STATE` state variables, and ROS34PW2 steps
        /// for the adaptive method.
        pub band_pass: bool,
        /// The strut may have TN D-8080's active control: all `N_CONTROL_STATE` state variables.
        pub active_control: bool,
    }
}

/// Number of builds (`Variant::ALL`).
const N_BUILDS: usize = {
    let mut n = 0;
    let mut i = 0;
    while i < Variant::SLOTS {
        n += Variant::from_index(i).exists() as usize;
        i += 1;
    }
    n
};

impl Variant {
    /// Every build, in the order of `index`; the last has every part.
    pub const ALL: [Variant; N_BUILDS] = {
        let mut all = [Variant::PLAIN; N_BUILDS];
        let (mut i, mut n) = (0, 0);
        while i < Variant::SLOTS {
            if Variant::from_index(i).exists() {
                all[n] = Variant::from_index(i);
                n += 1;
            }
            i += 1;
        }
        all
    };

    /// Length of a table by `index` (one slot for each combination of the parts, whether or not
    /// it is a build).
    pub const SLOTS: usize = 1 << N_PARTS;

    /// Whether this combination of parts is a build: a band-pass valve and an active control
    /// each need the optional states before their own (a gear with either uses them all,
    /// `Variant::for_case`), and no gear has both.
    const fn exists(self) -> bool {
        (!self.band_pass || self.optional_states) && (!self.active_control || (self.optional_states && !self.band_pass))
    }

    /// The build without any of the parts: a landing on level ground of a gear with a constant
    /// orifice and power-law tire segments, as the NACA 1154 gear's.
    pub const PLAIN: Variant = Variant::from_index(0);

    /// The variant that computes `case`.
    pub fn for_case(case: &crate::model::CaseInput) -> Self {
        let g = &case.gear;
        Variant {
            optional_states: has_optional_states(g),
            ground_profile: !g.ground.is_flat(case.landing.forward_speed_mps) || g.ground.has_platform(),
            metering_pin: g.strut.orifice.len > 1,
            wahi_discharge: g.strut.wahi_discharge.is_some(),
            snubber: g.strut.snubber.is_some(),
            tire_table: matches!(g.tire.law, TireLaw::Table { .. }),
            tire_offsets: tire_has_offsets(&g.tire.law),
            band_pass: g.strut.band_pass.is_some(),
            active_control: g.strut.active_control.is_some(),
        }
    }

    /// Its slot in a table of `SLOTS` (the bits of its parts).
    pub fn index(self) -> usize {
        self.parts().iter().enumerate().map(|(bit, &on)| usize::from(on) << bit).sum()
    }

    /// Number of state variables in this variant's `State`.
    pub fn n_state(self) -> usize {
        if self.active_control {
            N_CONTROL_STATE
        } else if self.band_pass {
            N_STATE
        } else if self.optional_states {
            N_OPTIONAL_STATE
        } else {
            N_CORE_STATE
        }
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

/// `const NAME: u32 = VALUE;` for each Rust constant `NAME` (any unsigned integer type).
macro_rules! u32_consts {
    ($s:expr; $($name:ident),* $(,)?) => {
        $(writeln!($s, "const {}: u32 = {}u;", stringify!($name), $name as u32).expect("writing to a String");)*
    };
}

/// `const NAME: f32 = VALUE;` for each Rust `f64` constant `NAME`.
macro_rules! f32_consts {
    ($s:expr; $($name:ident),* $(,)?) => {
        $(writeln!($s, "const {}: f32 = {:?};", stringify!($name), $name).expect("writing to a String");)*
    };
}

/// The complete WGSL source of one variant of the landing shader, in f32.
pub fn shader_source(variant: Variant) -> String {
    source(variant, false, Precision::F32)
}

/// `shader_source` that also writes each case's samples at the batch's times
/// (`Engine::run_sampled`). A build of its own, so that a build without them has none of
/// their code: lavapipe would run it at every step, taken or not.
pub fn sampled_shader_source(variant: Variant) -> String {
    source(variant, true, Precision::F32)
}

/// The source of `variant` in `precision`, with the samples (`sampled_shader_source`) or
/// without (`shader_source`), as the driver gets it: without the code of the parts the build
/// lacks (`prune`).
pub fn source(variant: Variant, samples: bool, precision: Precision) -> String {
    build_source(variant, samples, false, precision)
}

/// `source` that can also suspend a case at a budget of driver passes into a snapshot and
/// resume it from one (`gpu::runner`'s resumed cases). A build of its own: the snapshot's save
/// and restore cost a case in a batch's first dispatch, which needs neither, an eighth of its
/// time on lavapipe.
pub fn resumable_source(variant: Variant, samples: bool, precision: Precision) -> String {
    build_source(variant, samples, true, precision)
}

fn build_source(variant: Variant, samples: bool, resumable: bool, precision: Precision) -> String {
    let s = assemble(variant, if variant.band_pass { 5 } else { 7 }, samples, resumable, precision);
    super::prune::prune_dead_code(&s, ENTRY_POINT)
}

/// Bytes between two snapshots in the shader's `snapshots` array (its `Snapshot` struct, which
/// the host never reads), from naga's layout of `variant`'s source in `precision`.
pub fn snapshot_stride(variant: Variant, precision: Precision) -> u64 {
    use wgpu::naga;
    let module = naga::front::wgsl::parse_str(&resumable_source(variant, false, precision)).expect("the shader parses");
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).expect("the shader's types have a layout");
    let (handle, _) = module
        .types
        .iter()
        .find(|(_, ty)| ty.name.as_deref() == Some("Snapshot"))
        .expect("the shader declares Snapshot");
    u64::from(layouter[handle].to_stride())
}

/// `shader_source` with the stage loop of every method, DOPRI5's six passes included, which a
/// build with the valve leaves out (its other stages are the same): the parity tests run every
/// mirrored function, DOPRI5's step too, in the build of every part; every function is kept,
/// called or not (no `prune`).
pub fn shader_source_every_method(variant: Variant) -> String {
    assemble(variant, 7, false, false, Precision::F32)
}

/// The source of `variant` in `precision` whose stage loop's passes end before
/// `stage_passes_end`, with the samples or not, resumable or not: the f32 source, read in f64
/// for an f64 build (`precision::widen`).
fn assemble(variant: Variant, stage_passes_end: u32, samples: bool, resumable: bool, precision: Precision) -> String {
    let mut s = String::from("// Generated by src/gpu/shader.rs: constants shared with Rust.\n");
    u32_consts!(s; WORKGROUP_SIZE);
    writeln!(s, "const N_STATE: u32 = {}u;", variant.n_state()).expect("writing to a String");
    u32_consts!(s; N_CORE_STATE, N_EVENTS, N_METRICS, TRACKED_SLOTS, MAX_PIN_POINTS, MAX_TIRE_SEGMENTS, MAX_TIRE_TABLE);
    u32_consts!(s; MAX_VOLUME_POINTS, N_VALVE, N_CONTROL, STIFF_BLOCK);
    // The passes of a step's stage loop (`rk_stages`) end here: DOPRI5's six stages after the
    // first; a build with the valve takes no DOPRI5 step (a band-pass gear's adaptive steps are
    // ROS34PW2's), and ROS34PW2's three stages and new point, RK4's and a flight's take four.
    writeln!(s, "const STAGE_PASSES_END: u32 = {stage_passes_end}u;").expect("String");
    // Halvings that take a binary search over a table's points down to one.
    let passes = [("PIN_SEARCH_PASSES", MAX_PIN_POINTS), ("TIRE_TABLE_SEARCH_PASSES", MAX_TIRE_TABLE)];
    for (name, n) in passes {
        writeln!(s, "const {name}: u32 = {}u;", ceil_log2(n)).expect("writing to a String");
    }
    u32_consts!(s; MAX_TURNING_POINTS, METHOD_DOPRI5, METHOD_RK4, TIRE_LAW_SEGMENTS, TIRE_LAW_TABLE);
    u32_consts!(s; MAX_BUMPS, MAX_CONTOUR_POINTS, MAX_WAVES, N_SPRINGS);
    u32_consts!(s; GROUND_SHAPE_ENVELOPE, GROUND_SHAPE_COSINE, GROUND_SHAPE_TABLE);
    for (prefix, named) in [("IX", ix::NAMED), ("EV", ev::NAMED)] {
        for (name, i) in named {
            writeln!(s, "const {prefix}_{name}: u32 = {i}u;").expect("writing to a String");
        }
    }
    for (name, d) in [("RISING", Direction::Rising), ("FALLING", Direction::Falling), ("BOTH", Direction::Both)] {
        writeln!(s, "const DIR_{name}: u32 = {}u;", direction_code(d)).expect("writing to a String");
    }
    for (name, i) in metric::NAMED {
        writeln!(s, "const METRIC_{name}: u32 = {i}u;").expect("writing to a String");
    }
    writeln!(s, "const METRIC_FIRST_OPTIONAL: u32 = {}u;", metric::FIRST_OPTIONAL).expect("writing to a String");
    s.push_str(FORCES_SAMPLE_WGSL);
    for st in Status::ALL {
        writeln!(s, "const STATUS_{}: u32 = {}u;", upper(st.as_str()), st as u32).expect("writing to a String");
    }
    u32_consts!(s; STATUS_NEEDS_CPU, STATUS_SUSPENDED, STATUS_CUT);
    for (i, e) in EndReason::ALL.iter().enumerate() {
        writeln!(s, "const END_{}: u32 = {i}u;", upper(e.as_str())).expect("writing to a String");
    }
    let dirs: Vec<String> = DIRECTIONS.iter().map(|d| format!("{}u", direction_code(*d))).collect();
    writeln!(s, "const EVENT_DIRECTIONS = array<u32, {N_EVENTS}>({});", dirs.join(", ")).expect("String");
    // Every event function inactive (1): where `event_values` starts, as a constant rather than
    // a loop of N_EVENTS passes.
    writeln!(s, "const INACTIVE_EVENTS = array<f32, {N_EVENTS}>({});", vec!["1.0"; N_EVENTS].join(", "))
        .expect("String");
    for (name, on) in PART_NAMES.iter().zip(variant.parts()) {
        writeln!(s, "const HAS_{}: bool = {on};", upper(name)).expect("String");
    }
    writeln!(s, "const HAS_SAMPLES: bool = {samples};").expect("String");
    writeln!(s, "const RESUMABLE: bool = {resumable};").expect("String");
    f32_consts!(s; G, MIN_AIR_VOLUME_RATIO, MIN_HP_VOLUME_RATIO, TURNING_GATE_W, END_STOP_DAMPING_RAMP);
    // pi in the build's float type, printed as such (f32's rounding in an f32 build).
    match precision {
        Precision::F32 => writeln!(s, "const PI: f32 = {:?};", std::f64::consts::PI as f32),
        Precision::F64 => writeln!(s, "const PI: f32 = {:?};", std::f64::consts::PI),
    }
    .expect("String");
    f32_consts!(s; LPM_PER_M3_S);
    f32_consts!(s; LAMINAR_FANNING_RE, MERRITT_SWITCH);
    s.push_str(&precision::prelude(precision));
    s.push_str("\n// The structs shared with the host, generated from their declarations in src/gpu/layout.rs.\n");
    let structs = match precision {
        Precision::F32 => SHARED_STRUCTS,
        Precision::F64 => wide::SHARED_STRUCTS,
    };
    for st in structs {
        s.push('\n');
        s.push_str(&st.wgsl());
    }
    for part in PARTS {
        s.push('\n');
        s.push_str(part);
    }
    let s = super::unroll::unroll_fixed_loops(&s);
    match precision {
        Precision::F32 => s,
        Precision::F64 => precision::widen(&s),
    }
}
