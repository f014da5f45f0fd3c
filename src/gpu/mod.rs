//! The GPU path: the landing model and its adaptive integrator in WGSL compute shaders
//! (`shaders/`), one case per invocation, run through wgpu on a hardware GPU or headless on a
//! software adapter (lavapipe), in f32, or in f64 on an adapter with `SHADER_F64` (`precision`:
//! the f64 build is generated from the same source).
//!
//! `layout` declares the structs shared with the shader (`wgsl` generates their WGSL from the
//! declarations), `shader` assembles its source (`unroll` writes its loops of fixed trip count
//! out for drivers that do not unroll them, `prune` takes out the code of the parts a build
//! lacks), `context` finds adapters and opens a device,
//! `runner` uploads, dispatches and reads back batches, and `engine` puts it behind
//! `engine::Engine` with the CPU path as the fallback.

pub mod context;
pub mod engine;
pub mod layout;
pub mod order;
pub mod precision;
mod prune;
pub mod runner;
pub mod shader;
mod unroll;
pub mod wgsl;

pub use context::GpuError;
pub use engine::GpuEngine;
pub use precision::Precision;
pub use runner::GpuRunner;
pub use shader::{Variant, resumable_source, sampled_shader_source, shader_source, shader_source_every_method, source};
