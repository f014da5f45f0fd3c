//! The CPU reference solver: integrates one landing in f64.
pub mod ode;
