//! The validation suite: the engine against the numbers and findings of the source reports.
pub mod check;
