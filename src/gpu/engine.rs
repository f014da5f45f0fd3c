//! The GPU path behind `engine::Engine`: batches go to the shader; a batch the device fails on
//! (a lost device, a driver error), and any case the shader hands back (a part its build lacks,
//! or a single pass past the adapter's loop budget), is computed on the CPU reference path and
//! counted.

use super::context::{self, AdapterReport, GpuError};
use super::precision::Precision;
use super::runner::GpuRunner;
use crate::engine::{CpuEngine, Engine, EngineInfo, LaneOrder};
use crate::model::CaseInput;
use crate::solver::{Outcome, SolverOptions};

/// The landing shader on one adapter, in f32 or f64, with the CPU path as its fallback.
pub struct GpuEngine {
    runner: Option<GpuRunner>,
    precision: Precision,
    adapter: AdapterReport,
    opts: SolverOptions,
    cpu: CpuEngine,
    recomputed: u64,
    failure: Option<GpuError>,
}

impl GpuEngine {
    /// Open the best adapter whose name contains `adapter` (any adapter if `None`, hardware
    /// first) and build the pipeline, in f32.
    pub fn new(adapter: Option<&str>, opts: SolverOptions) -> Result<Self, GpuError> {
        Self::with_precision(adapter, opts, Precision::F32)
    }

    /// `new` in `precision`: f64 needs an adapter with `SHADER_F64` (`GpuError::NoF64`).
    pub fn with_precision(adapter: Option<&str>, opts: SolverOptions, precision: Precision) -> Result<Self, GpuError> {
        let instance = context::instance();
        let a = context::pick_adapter(&instance, adapter)?;
        let report = context::report(&a);
        let (device, queue) = context::open_device(&a, precision)?;
        Ok(GpuEngine {
            runner: Some(GpuRunner::new(device, queue, precision)?),
            precision,
            adapter: report,
            opts,
            cpu: CpuEngine { opts },
            recomputed: 0,
            failure: None,
        })
    }

    /// The device failure that sent batches to the CPU, if any.
    pub fn failure(&self) -> Option<&GpuError> {
        self.failure.as_ref()
    }

    /// Wall time of running `cases`, s, without counting them among the run's cases (the
    /// calibration of `--device auto`): the cases it hands back are timed, not counted.
    pub fn time_uncounted(&mut self, cases: &[CaseInput]) -> f64 {
        let (recomputed, started) = (self.recomputed, std::time::Instant::now());
        self.run_batch(cases);
        self.recomputed = recomputed;
        started.elapsed().as_secs_f64()
    }

    /// Run every case of later batches in dispatches of at most `budget` driver passes, each
    /// resumed from the last (`GpuRunner::force_pass_budget`; tests of the resumption).
    pub fn force_pass_budget(&mut self, budget: Option<u32>) {
        if let Some(r) = &mut self.runner {
            r.force_pass_budget(budget);
        }
    }

    /// Simulate a device loss (for tests of the CPU fallback).
    pub fn destroy_device(&self) {
        if let Some(r) = &self.runner {
            r.destroy_device();
        }
    }
}

impl Engine for GpuEngine {
    fn info(&self) -> EngineInfo {
        let kind = if self.adapter.software { "software" } else { "hardware" };
        EngineInfo {
            device: "gpu".into(),
            adapter: format!("{} ({}, {kind})", self.adapter.name, self.adapter.backend),
            precision: self.precision.as_str().into(),
        }
    }

    fn run_batch(&mut self, cases: &[CaseInput]) -> Vec<Outcome> {
        self.run_sampled(cases, &[])
    }

    fn run_sampled(&mut self, cases: &[CaseInput], sample_times: &[f64]) -> Vec<Outcome> {
        crate::engine::assert_sample_times(sample_times);
        let n = sample_times.len();
        if let Some(runner) = &mut self.runner {
            match runner.run(cases, &self.opts, sample_times) {
                Ok(results) => {
                    // Cases the shader handed back (out of the adapter's loop budget) are
                    // computed on the CPU path, together, and counted.
                    let r = &results.cases;
                    let back: Vec<usize> = (0..r.len()).filter(|&i| r[i].needs_cpu()).collect();
                    let redo: Vec<CaseInput> = back.iter().map(|&i| cases[i]).collect();
                    let mut cpu = self.cpu.run_sampled(&redo, sample_times).into_iter();
                    self.recomputed += back.len() as u64;
                    return r
                        .iter()
                        .zip(cases)
                        .enumerate()
                        .map(|(i, (r, case))| {
                            if r.needs_cpu() {
                                cpu.next().expect("one CPU result per case handed back")
                            } else {
                                let rows = &results.samples[i * n..(i + 1) * n];
                                Outcome {
                                    samples: rows.iter().map(|s| s.to_history_row()).collect(),
                                    ..r.to_outcome(case)
                                }
                            }
                        })
                        .collect();
                }
                Err(e) => {
                    // The device is gone for good: this batch and every later one go to the CPU.
                    self.failure = Some(e);
                    self.runner = None;
                }
            }
        }
        self.recomputed += cases.len() as u64;
        self.cpu.run_sampled(cases, sample_times)
    }

    fn cases_recomputed_on_cpu(&self) -> u64 {
        self.recomputed
    }

    fn fallback_reason(&self) -> Option<String> {
        self.failure.as_ref().map(ToString::to_string)
    }

    fn set_lane_order(&mut self, order: LaneOrder) {
        if let Some(r) = &mut self.runner {
            r.set_lane_order(order);
        }
    }

    fn take_lane_divergence(&mut self) -> Option<f64> {
        self.runner.as_mut().and_then(GpuRunner::take_divergence)
    }
}
