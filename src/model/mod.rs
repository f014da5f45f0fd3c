//! The physics of an oleo-pneumatic landing gear during impact: pure functions, no I/O.
pub mod params;
