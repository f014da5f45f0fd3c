//! The model and its solver compiled a second time, from the same source, in f32: the GPU
//! path's precision on the CPU, so that a comparison can tell the port's errors (this against
//! the shader) from f32's rounding (this against the f64 reference, `model` and `solver`).
//!
//! The source is written in `Real`, the float type of its mount, as rapier builds its f32 and
//! f64 crates from one source. The twin is left out of the library's own unit-test build
//! (`lib.rs`), where the model's unit tests, written for f64, would run a second time.

/// The twin's float type.
pub type Real = f32;
use std::f32::consts as real_consts;

#[path = "model/mod.rs"]
pub mod model;
#[path = "solver/mod.rs"]
pub mod solver;
