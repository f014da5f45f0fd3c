//! `touchdown optimize`: a gear's metering pin (Wahi §6: the net area or the diametral
//! clearance at N knots along the stroke) and any gear keys, chosen by differential evolution
//! to maximise or minimise a landing metric, weighted over design conditions, subject to the
//! largest stroke allowed and to no bottoming.
//!
//! `spec` reads the optimisation file, `de` proposes each generation, `search` decodes the
//! candidates into cases and runs each generation (every candidate at every condition) through
//! `Engine::run_batch` as one batch, `gear::edit` writes the optimum into the gear file's own text,
//! and `output` writes that file, the history, the plots, a page and the summary.

pub mod de;
mod output;
mod search;
pub mod spec;

pub use output::{FILES, write_outputs};
pub use search::{ConditionResult, Design, Evaluation, GenerationRecord, Optimum, optimise};
pub use spec::{Condition, Objective, PinSpec, PinVariable, Problem, SearchOverrides, Variable, load};
