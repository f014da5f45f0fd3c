//! The CPU reference solver: integrates one landing in f64 (and, in `single`, in f32).
//!
//! `ode` holds the generic steppers, `events` the switches of the model, `peaks` the location of
//! maxima inside steps, `turning` the turning points for fatigue counting, `landing` the driver,
//! `outcome` what a case returns.
use super::model::{self, G, Real};

pub mod events;
pub mod landing;
pub mod ode;
pub mod outcome;
pub mod peaks;
pub mod turning;

pub use landing::{DEFAULT_RTOL, Method, SolverOptions, simulate, simulate_sampled};
pub use outcome::{Breakout, Crossing, EndReason, HistoryRow, Outcome, Status, load_factors};
