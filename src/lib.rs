//! touchdown: Monte Carlo simulation of oleo-pneumatic landing-gear impacts.
//!
//! The physics (`model`) follows NACA Report 1154 (Milwitzky & Cook, 1953) with the extensions of
//! the other seed reports; `solver` integrates one landing in f64 with an adaptive Dormand-Prince
//! method and events; `gear` reads gear files with units; `analytic` holds the closed-form and
//! dimensionless solutions of the reports used by `validate`; `output` writes result files;
//! `campaign` runs Monte Carlo campaigns through an `engine`; `fatigue` counts the load cycles;
//! `regulation` holds what the landing regulations ask (the kinds of regulatory check, the Part
//! 23 formulas) for `compliance.json`; `report` turns a campaign's results into plots and an HTML
//! summary.
#![warn(missing_docs)]
// `single` compiles `model` and `solver` a second time, in f32, on purpose.
#![allow(clippy::duplicate_mod)]

/// The commit this binary was built from (`-dirty` with uncommitted changes to tracked files;
/// `unknown` outside a git checkout), set by `build.rs`.
pub const COMMIT: &str = env!("TOUCHDOWN_COMMIT");

/// `touchdown --version`: the crate's version and the commit.
pub const LONG_VERSION: &str = concat!(env!("CARGO_PKG_VERSION"), " (commit ", env!("TOUCHDOWN_COMMIT"), ")");

pub mod airframe;
pub mod analytic;
pub mod api;
pub mod app;
pub mod campaign;
pub mod cli;
pub mod device;
pub mod engine;
pub mod error;
pub mod export;
pub mod fatigue;
pub mod fit;
pub mod gear;
pub mod gpu;
pub mod input;
pub mod model;
pub mod optimize;
pub mod output;
pub mod regulation;
pub mod report;
pub mod run;
pub mod sensitivity;
pub mod shipped;
pub mod solver;
pub mod statistics;
pub mod units;
pub mod validate;

/// The float type of the reference model and solver (`model`, `solver`).
pub type Real = f64;
use std::f64::consts as real_consts;

#[cfg(not(test))]
pub mod single;
