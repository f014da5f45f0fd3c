//! Fatigue cycles (docs/user-guide.md, Fatigue cycles): rainflow counting of each case's ground-force and
//! strut-force turning points, closed by the ground-air-ground states, aggregated over a
//! campaign into range x mean matrices (`rainflow.parquet`).
//!
//! `rainflow` is the ASTM E1049 count; `spectrum` the GAG states, the bins and the weighted
//! sum. The turning points themselves are recorded by the solver (`solver::turning`). `life` is
//! the wing fatigue estimate of TN D-8080 §5.3 (`fatigue.json`, written by `output::fatigue`).
pub mod life;
pub mod rainflow;
pub mod spectrum;

pub use life::{GroupTally, WingFatigue};

pub use rainflow::{Cycle, rainflow, reversals};
pub use spectrum::{FORCES, RangeMeanMatrix, counting_sequence, gag_states, static_weight_n};
