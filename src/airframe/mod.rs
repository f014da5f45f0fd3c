//! The whole airplane on the CPU path: a rigid airframe in six degrees of freedom on N gears.
//!
//! Data flow: `file` reads the airplane file (and each gear file it names) into `Airplane`;
//! `body` derives the sprung body and holds the state and the equations of motion; `mount`
//! places each gear's strut and tire laws (the single gear's, `model`) in body axes; `landing`
//! integrates a landing with events and peaks; `outcome` holds its results; `inputs` are the
//! landing values an airplane campaign scatters, and `batch` runs a campaign's cases. f64
//! throughout; the GPU path does not carry the airframe yet.

pub mod batch;
pub mod body;
pub mod file;
pub mod inputs;
pub mod landing;
pub mod mount;
pub mod outcome;
pub mod preset;

pub use file::{
    Airplane, AirplaneError, DesignLoads, MAX_GEARS, PresetKeys, load_airplane, parse_airplane, replace_runway,
};
pub use landing::{AirframeOptions, Settled, land, settle};
pub use outcome::{AirframeOutcome, AirframeSample, GearControl, GearOutcome, GearSample};
