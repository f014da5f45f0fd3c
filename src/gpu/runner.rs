//! Upload, dispatch and readback: runs any number of cases through the landing shader in
//! submissions sized to the adapter, two in flight, so that the device computes one while the
//! host converts the next and reads back the previous.
//!
//! The shader comes in builds specialized to the parts of the model a case uses
//! (`shader::Variant`): each case runs in the build for its parts, compiled when first needed
//! (the plain one, for level ground without the optional state variables, at the start).
//!
//! Each submission is timed, and the next is sized to take about `TARGET_SUBMISSION_S`: long
//! enough to amortize the overhead, far below the 1-2 s after which a desktop driver's watchdog
//! resets the GPU.
//!
//! lavapipe ends every loop of an invocation after 65,535 passes in all (for its SIMD group of 8
//! lanes together), which a long case passes (a roll-out over a rough runway, a chattering
//! valve). Such a case comes back cut (`STATUS_CUT`) and runs again, alone with the others cut,
//! in dispatches of a budget of driver passes each, in the build's resumable pipeline
//! (`shader::resumable_source`): at its budget it saves its state in a snapshot and stops
//! (`STATUS_SUSPENDED`), and the next dispatch resumes it there. A case cut
//! again goes back to its last snapshot with half the budget (`finish_cut_cases`). The split
//! changes no result: a case resumed is bit for bit the case run straight through.

use super::context::GpuError;
use super::layout::{self, wide};
use super::layout::{STATUS_CUT, STATUS_NEEDS_CPU, STATUS_SUSPENDED};
use super::order::{CostModel, Divergence, INPUT_WORDS, input_word};
use super::precision::Precision;
use super::shader::{ENTRY_POINT, Variant, WORKGROUP_SIZE, resumable_source, snapshot_stride, source};
use crate::engine::LaneOrder;
use crate::model::CaseInput;
use crate::solver::SolverOptions;
use bytemuck::{Pod, Zeroable};
use std::collections::VecDeque;
use std::sync::mpsc;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Wall time a submission should take, s.
pub const TARGET_SUBMISSION_S: f64 = 0.1;
/// Cases in the first submission, before any timing is known.
const FIRST_CHUNK: usize = 8192;
/// Cases in the first submission of a build whose cases are ordered by a cost model not yet
/// fitted: enough for the fit, few enough that the rest of the batch is sorted by it.
const PILOT_CHUNK: usize = 2048;
/// Fewest cases in a submission.
const MIN_CHUNK: usize = 1024;
/// Most cases in a submission, whatever the limits allow (bounds host and device memory).
const MAX_CHUNK: usize = 1 << 20;
/// Longest wait for one submission before the device counts as lost.
const SUBMISSION_TIMEOUT: Duration = Duration::from_secs(900);
/// Bytes of one lane of a resuming dispatch (the shader's `Lane`: case, snapshot, budget, pad).
const LANE_BYTES: usize = 16;
/// Bytes of the buffer bound as the snapshots of a batch's first dispatch, which writes none:
/// at least one snapshot of the largest build (a test holds it).
pub const SNAPSHOT_PLACEHOLDER_BYTES: u64 = 1 << 16;

/// Buffers of one submission in flight.
struct Slot {
    params: wgpu::Buffer,
    cases: wgpu::Buffer,
    gears: wgpu::Buffer,
    results: wgpu::Buffer,
    staging: wgpu::Buffer,
    /// The sample times, the samples and their readback (a row's size each while none are
    /// asked for).
    sample_times: wgpu::Buffer,
    samples: wgpu::Buffer,
    samples_staging: wgpu::Buffer,
    /// The lanes of a dispatch that resumes cases of this slot.
    lanes: wgpu::Buffer,
    bind: wgpu::BindGroup,
    capacity: usize,
    /// Sample rows the slot holds per case.
    sample_capacity: usize,
}

/// A submission waiting for its results.
struct InFlight {
    slot: usize,
    count: usize,
    submission: wgpu::SubmissionIndex,
    submitted: Instant,
    mapped: mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>,
    /// Sample rows per case, and their readback's mapping, if there are any.
    n_samples: usize,
    samples_mapped: Option<mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>>,
}

/// What a batch gives back: each case's result and its samples, case by case, in the wide
/// structs whatever the build's precision.
#[derive(Default)]
pub struct Results {
    /// One per case, in input order.
    pub cases: Vec<wide::CaseResult>,
    /// `n_samples` rows per case, in input order (empty without sample times).
    pub samples: Vec<wide::SampleRow>,
}

/// The size of one `W` (a wide struct) in `precision`'s buffers: its own, or its f32 build's `N`.
fn size_in<W, N>(precision: Precision) -> usize {
    match precision {
        Precision::F32 => size_of::<N>(),
        Precision::F64 => size_of::<W>(),
    }
}

/// `items` as the bytes of `precision`'s buffers: as they are in f64, narrowed to `N` in f32.
fn encode<W: Pod, N: Pod + for<'a> From<&'a W>>(precision: Precision, items: &[W]) -> Vec<u8> {
    match precision {
        Precision::F32 => bytemuck::cast_slice(&items.iter().map(N::from).collect::<Vec<N>>()).to_vec(),
        Precision::F64 => bytemuck::cast_slice(items).to_vec(),
    }
}

/// The wide structs that the bytes of `precision`'s buffers hold (`N`s widened in f32).
fn decode<W: Pod + for<'a> From<&'a N>, N: Pod>(precision: Precision, bytes: &[u8]) -> Vec<W> {
    match precision {
        Precision::F32 => bytemuck::pod_collect_to_vec::<u8, N>(bytes).iter().map(W::from).collect(),
        Precision::F64 => bytemuck::pod_collect_to_vec(bytes),
    }
}

/// The landing shader on one device.
pub struct GpuRunner {
    precision: Precision,
    device: wgpu::Device,
    queue: wgpu::Queue,
    bindings: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    /// The pipeline of each `Variant`, by `Variant::index`, once compiled, by `flavour`: without
    /// samples and with them, each straight (a batch's first dispatch) and resumable.
    pipelines: [[Option<wgpu::ComputePipeline>; Variant::SLOTS]; 4],
    slots: [Option<Slot>; 2],
    max_chunk: usize,
    /// Largest storage buffer binding, bytes (the samples' buffer bounds a sampled submission).
    max_binding: u64,
    max_groups_per_dim: u32,
    chunk: usize,
    /// The first error the device reported outside a scope, or its loss.
    failure: Arc<Mutex<Option<String>>>,
    /// How cases are ordered for dispatch.
    order: LaneOrder,
    divergence: Divergence,
    /// What a batch's first dispatch binds as lanes and snapshots, which it does not read.
    no_lanes: wgpu::Buffer,
    no_snapshots: wgpu::Buffer,
    /// The snapshot stride of each build, once a case of it was resumed, by `Variant::index`.
    snapshot_strides: [Option<u64>; Variant::SLOTS],
    /// Every case run again in dispatches of this many driver passes (tests of the resumption).
    forced_budget: Option<u32>,
}

impl GpuRunner {
    /// Compile the shader in `precision` and build the pipeline on `device` (opened with
    /// `SHADER_F64` for f64).
    pub fn new(device: wgpu::Device, queue: wgpu::Queue, precision: Precision) -> Result<Self, GpuError> {
        let failure = Arc::new(Mutex::new(None::<String>));
        let f = failure.clone();
        device.on_uncaptured_error(Arc::new(move |e| {
            f.lock().expect("error slot").get_or_insert(e.to_string());
        }));
        let f = failure.clone();
        device.set_device_lost_callback(move |reason, msg| {
            f.lock().expect("error slot").get_or_insert(format!("device lost ({reason:?}): {msg}"));
        });
        let bindings = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("landing bindings"),
            entries: &[
                binding_entry(0, wgpu::BufferBindingType::Uniform),
                binding_entry(1, wgpu::BufferBindingType::Storage { read_only: true }),
                binding_entry(2, wgpu::BufferBindingType::Storage { read_only: false }),
                binding_entry(3, wgpu::BufferBindingType::Storage { read_only: true }),
                binding_entry(6, wgpu::BufferBindingType::Storage { read_only: true }),
                binding_entry(7, wgpu::BufferBindingType::Storage { read_only: false }),
                binding_entry(8, wgpu::BufferBindingType::Storage { read_only: true }),
                binding_entry(9, wgpu::BufferBindingType::Storage { read_only: false }),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("landing pipeline layout"),
            bind_group_layouts: &[Some(&bindings)],
            immediate_size: 0,
        });
        let mut pipelines = [const { [const { None }; Variant::SLOTS] }; 4];
        pipelines[flavour(false, false)][Variant::PLAIN.index()] =
            Some(compile(&device, &pipeline_layout, Variant::PLAIN, false, false, precision)?);
        let limits = device.limits();
        let per_case = size_in::<wide::GearParams, layout::GearParams>(precision)
            .max(size_in::<wide::CaseParams, layout::CaseParams>(precision))
            .max(size_in::<wide::CaseResult, layout::CaseResult>(precision)) as u64;
        let by_memory = (limits.max_storage_buffer_binding_size.min(limits.max_buffer_size) / per_case) as usize;
        let groups = u64::from(limits.max_compute_workgroups_per_dimension);
        let by_dispatch = (groups * groups * u64::from(WORKGROUP_SIZE)).min(usize::MAX as u64) as usize;
        let max_chunk = MAX_CHUNK.min(by_memory).min(by_dispatch).max(1);
        let placeholder = |label, size| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: wgpu::BufferUsages::STORAGE,
                mapped_at_creation: false,
            })
        };
        let no_lanes = placeholder("no lanes", LANE_BYTES as u64);
        let no_snapshots = placeholder("no snapshots", SNAPSHOT_PLACEHOLDER_BYTES);
        Ok(GpuRunner {
            precision,
            device,
            queue,
            bindings,
            pipeline_layout,
            pipelines,
            slots: [None, None],
            max_chunk,
            max_binding: limits.max_storage_buffer_binding_size.min(limits.max_buffer_size),
            max_groups_per_dim: limits.max_compute_workgroups_per_dimension,
            chunk: FIRST_CHUNK.min(max_chunk),
            failure,
            order: LaneOrder::default(),
            divergence: Divergence::default(),
            no_lanes,
            no_snapshots,
            snapshot_strides: [None; Variant::SLOTS],
            forced_budget: None,
        })
    }

    /// Simulate a device loss (for tests of the CPU fallback).
    pub fn destroy_device(&self) {
        self.device.destroy();
    }

    fn check(&self) -> Result<(), GpuError> {
        match self.failure.lock().expect("error slot").clone() {
            Some(e) => Err(GpuError::Lost(e)),
            None => Ok(()),
        }
    }

    /// Make sure slot `i` holds at least `count` cases of `n_samples` samples each.
    fn reserve(&mut self, i: usize, count: usize, n_samples: usize) {
        if self.slots[i].as_ref().is_none_or(|s| s.capacity < count || s.sample_capacity < n_samples) {
            // Room for a full submission, so that a slot is made once.
            let capacity = count.max(self.chunk.min(self.sampled_chunk(n_samples)));
            self.slots[i] = Some(self.make_slot(capacity, n_samples));
        }
    }

    /// Most cases of `n_samples` samples each whose samples fit one buffer.
    fn sampled_chunk(&self, n_samples: usize) -> usize {
        let row = (n_samples * self.sample_size()).max(1) as u64;
        (self.max_binding / row).max(1) as usize
    }

    /// Bytes of one sample row in this precision's buffers.
    fn sample_size(&self) -> usize {
        size_in::<wide::SampleRow, layout::SampleRow>(self.precision)
    }

    /// Bytes of one case's result in this precision's buffers.
    fn result_size(&self) -> usize {
        size_in::<wide::CaseResult, layout::CaseResult>(self.precision)
    }

    fn make_slot(&self, capacity: usize, n_samples: usize) -> Slot {
        let p = self.precision;
        let d = &self.device;
        let buffer = |label, size: usize, usage| {
            d.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: size as u64,
                usage,
                mapped_at_creation: false,
            })
        };
        use wgpu::BufferUsages as U;
        let solver_size = size_in::<wide::SolverParams, layout::SolverParams>(p);
        let params = buffer("solver params", solver_size, U::UNIFORM | U::COPY_DST);
        let case_size = size_in::<wide::CaseParams, layout::CaseParams>(p);
        let cases = buffer("cases", capacity * case_size, U::STORAGE | U::COPY_DST);
        // Room for a gear per case, as a campaign may vary the gear from case to case.
        let gear_size = size_in::<wide::GearParams, layout::GearParams>(p);
        let gears = buffer("gears", capacity * gear_size, U::STORAGE | U::COPY_DST);
        let results = buffer("results", capacity * self.result_size(), U::STORAGE | U::COPY_SRC);
        let staging = buffer("results readback", capacity * self.result_size(), U::MAP_READ | U::COPY_DST);
        let rows = self.sample_size() * (capacity * n_samples).max(1);
        let time_size = size_in::<f64, f32>(p);
        let sample_times = buffer("sample times", time_size * n_samples.max(4), U::STORAGE | U::COPY_DST);
        let samples = buffer("samples", rows, U::STORAGE | U::COPY_SRC);
        let samples_staging = buffer("samples readback", rows, U::MAP_READ | U::COPY_DST);
        let lanes = buffer("lanes", capacity * LANE_BYTES, U::STORAGE | U::COPY_DST);
        let bind = self.bind_group(
            [&params, &cases, &results, &gears, &sample_times, &samples],
            &self.no_lanes,
            &self.no_snapshots,
        );
        Slot {
            params,
            cases,
            gears,
            results,
            staging,
            sample_times,
            samples,
            samples_staging,
            lanes,
            bind,
            capacity,
            sample_capacity: n_samples,
        }
    }

    /// The bindings of a dispatch: a slot's buffers of bindings 0-3, 6 and 7, in that order, then
    /// its `lanes` and `snapshots`.
    fn bind_group(&self, slot: [&wgpu::Buffer; 6], lanes: &wgpu::Buffer, snapshots: &wgpu::Buffer) -> wgpu::BindGroup {
        let entries: Vec<wgpu::BindGroupEntry> = [0, 1, 2, 3, 6, 7, 8, 9]
            .into_iter()
            .zip(slot.into_iter().chain([lanes, snapshots]))
            .map(|(binding, buffer)| wgpu::BindGroupEntry { binding, resource: buffer.as_entire_binding() })
            .collect();
        self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("landing bindings"),
            layout: &self.bindings,
            entries: &entries,
        })
    }

    /// Submit the cases `order` of `batch`, in that order.
    fn submit(
        &mut self,
        variant: Variant,
        slot: usize,
        batch: &Converted,
        order: &[u32],
        opts: &SolverOptions,
        sample_times: &[f64],
    ) -> InFlight {
        let count = order.len();
        let p = self.precision;
        // A run of cases with the same gear (a sweep of landing conditions) uploads it once.
        let mut gears: Vec<wide::GearParams> = Vec::new();
        let mut last = None;
        let params: Vec<wide::CaseParams> = order
            .iter()
            .map(|&i| {
                let c = batch.cases[i as usize];
                if last != Some(c.gear) {
                    gears.push(batch.gears[c.gear as usize]);
                    last = Some(c.gear);
                }
                wide::CaseParams { gear: (gears.len() - 1) as u64, ..c }
            })
            .collect();
        let groups = (count as u32).div_ceil(WORKGROUP_SIZE);
        let gx = groups.min(self.max_groups_per_dim);
        let gy = groups.div_ceil(gx);
        let n_samples = sample_times.len();
        self.reserve(slot, count, n_samples);
        let s = self.slots[slot].as_ref().expect("slot reserved");
        self.queue.write_buffer(&s.cases, 0, &encode::<_, layout::CaseParams>(p, &params));
        self.queue.write_buffer(&s.gears, 0, &encode::<_, layout::GearParams>(p, &gears));
        let solver = wide::SolverParams::new(opts, count as u32, n_samples as u32);
        self.queue.write_buffer(&s.params, 0, &encode::<_, layout::SolverParams>(p, &[solver]));
        if n_samples > 0 {
            let times = match p {
                Precision::F32 => {
                    bytemuck::cast_slice(&sample_times.iter().map(|&t| t as f32).collect::<Vec<f32>>()).to_vec()
                }
                Precision::F64 => bytemuck::cast_slice(sample_times).to_vec(),
            };
            self.queue.write_buffer(&s.sample_times, 0, &times);
        }
        let mut enc =
            self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("landing batch") });
        {
            let mut pass =
                enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("landing"), timestamp_writes: None });
            let pipeline = self.pipelines[flavour(n_samples > 0, false)][variant.index()]
                .as_ref()
                .expect("pipeline compiled before its cases");
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &s.bind, &[]);
            pass.dispatch_workgroups(gx, gy, 1);
        }
        let bytes = (count * self.result_size()) as u64;
        enc.copy_buffer_to_buffer(&s.results, 0, &s.staging, 0, bytes);
        let sample_bytes = (count * n_samples * self.sample_size()) as u64;
        if n_samples > 0 {
            enc.copy_buffer_to_buffer(&s.samples, 0, &s.samples_staging, 0, sample_bytes);
        }
        let submission = self.queue.submit([enc.finish()]);
        let map = |buffer: &wgpu::Buffer, bytes: u64| {
            let (tx, mapped) = mpsc::channel();
            buffer.slice(..bytes).map_async(wgpu::MapMode::Read, move |r| {
                // The receiver waits for exactly this message; it cannot be gone before it arrives.
                let _ = tx.send(r);
            });
            mapped
        };
        let mapped = map(&s.staging, bytes);
        let samples_mapped = (n_samples > 0).then(|| map(&s.samples_staging, sample_bytes));
        InFlight { slot, count, submission, submitted: Instant::now(), mapped, n_samples, samples_mapped }
    }

    fn collect(&mut self, f: InFlight, out: &mut Results) -> Result<(), GpuError> {
        self.device
            .poll(wgpu::PollType::Wait { submission_index: Some(f.submission), timeout: Some(SUBMISSION_TIMEOUT) })
            .map_err(|e| GpuError::Lost(e.to_string()))?;
        self.check()?;
        let s = self.slots[f.slot].as_ref().expect("slot in flight");
        let p = self.precision;
        let bytes = (f.count * self.result_size()) as u64;
        let results = read_back(&f.mapped, &s.staging, bytes)?;
        out.cases.extend(decode::<wide::CaseResult, layout::CaseResult>(p, &results));
        if let Some(mapped) = &f.samples_mapped {
            let bytes = (f.count * f.n_samples * self.sample_size()) as u64;
            let samples = read_back(mapped, &s.samples_staging, bytes)?;
            out.samples.extend(decode::<wide::SampleRow, layout::SampleRow>(p, &samples));
        }
        Ok(())
    }

    /// Run again the cases of the submission just collected from `slot` (`part`) that the loop
    /// limiter cut short, each from its start with half the driver passes it had run, in
    /// dispatches that resume each from its snapshot until it ends. A case cut again goes back to
    /// its snapshot with half the passes it ran; one cut in a single pass is handed back to the
    /// CPU path (`STATUS_NEEDS_CPU`). Their results and samples replace those in `part`.
    fn finish_cut_cases(
        &mut self,
        variant: Variant,
        slot: usize,
        opts: &SolverOptions,
        n_samples: usize,
        part: &mut Results,
    ) -> Result<(), GpuError> {
        let pending: Vec<(u32, u32)> = match self.forced_budget {
            Some(budget) => {
                (0..part.cases.len()).filter(|&k| !part.cases[k].needs_cpu()).map(|k| (k as u32, budget)).collect()
            }
            None => (0..part.cases.len())
                .filter(|&k| part.cases[k].status == u64::from(STATUS_CUT))
                .map(|k| (k as u32, halved(part.cases[k].steps)))
                .collect(),
        };
        if pending.is_empty() {
            return Ok(());
        }
        let stride = match self.snapshot_strides[variant.index()] {
            Some(stride) => stride,
            None => *self.snapshot_strides[variant.index()].insert(snapshot_stride(variant, self.precision)),
        };
        let resumable = flavour(n_samples > 0, true);
        if self.pipelines[resumable][variant.index()].is_none() {
            let pipeline = compile(&self.device, &self.pipeline_layout, variant, n_samples > 0, true, self.precision)?;
            self.pipelines[resumable][variant.index()] = Some(pipeline);
        }
        let piece = (self.max_binding / stride).max(1) as usize;
        for cases in pending.chunks(piece) {
            self.resume_piece(variant, slot, opts, n_samples, stride, cases, part)?;
        }
        Ok(())
    }

    /// `finish_cut_cases` for `cases` (case in the submission, first budget), each with the
    /// snapshot of its place in `cases`.
    #[allow(clippy::too_many_arguments)]
    fn resume_piece(
        &mut self,
        variant: Variant,
        slot: usize,
        opts: &SolverOptions,
        n_samples: usize,
        stride: u64,
        cases: &[(u32, u32)],
        part: &mut Results,
    ) -> Result<(), GpuError> {
        let p = self.precision;
        // Zeroed: no snapshot is valid, so each case starts from its start.
        let snapshots = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("snapshots"),
            size: stride * cases.len() as u64,
            usage: wgpu::BufferUsages::STORAGE,
            mapped_at_creation: false,
        });
        let s = self.slots[slot].as_ref().expect("slot collected");
        let bind = self.bind_group(
            [&s.params, &s.cases, &s.results, &s.gears, &s.sample_times, &s.samples],
            &s.lanes,
            &snapshots,
        );
        let pipeline = self.pipelines[flavour(n_samples > 0, true)][variant.index()].as_ref().expect("compiled");
        // (case, snapshot, budget) of each lane still running.
        let mut live: Vec<[u32; 3]> = cases.iter().enumerate().map(|(j, &(k, budget))| [k, j as u32, budget]).collect();
        while !live.is_empty() {
            let lanes: Vec<u32> = live.iter().flat_map(|&[k, j, budget]| [k, j, budget, 0]).collect();
            self.queue.write_buffer(&s.lanes, 0, bytemuck::cast_slice(&lanes));
            let solver = wide::SolverParams {
                resuming: 1,
                ..wide::SolverParams::new(opts, live.len() as u32, n_samples as u32)
            };
            self.queue.write_buffer(&s.params, 0, &encode::<_, layout::SolverParams>(p, &[solver]));
            let mut enc =
                self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("resumed cases") });
            {
                let mut pass = enc
                    .begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("resume"), timestamp_writes: None });
                pass.set_pipeline(pipeline);
                pass.set_bind_group(0, &bind, &[]);
                let groups = (live.len() as u32).div_ceil(WORKGROUP_SIZE);
                let gx = groups.min(self.max_groups_per_dim);
                pass.dispatch_workgroups(gx, groups.div_ceil(gx), 1);
            }
            let bytes = (live.len() * self.result_size()) as u64;
            enc.copy_buffer_to_buffer(&s.results, 0, &s.staging, 0, bytes);
            let submission = self.queue.submit([enc.finish()]);
            let results = self.wait_and_read(submission, &s.staging, bytes)?;
            let mut next = Vec::new();
            for (&[k, j, budget], r) in live.iter().zip(decode::<wide::CaseResult, layout::CaseResult>(p, &results)) {
                let status = r.status as u32;
                if status == STATUS_SUSPENDED {
                    next.push([k, j, budget]);
                } else if status == STATUS_CUT && budget > 1 {
                    next.push([k, j, halved(r.steps).min(budget / 2)]);
                } else if status == STATUS_CUT {
                    part.cases[k as usize] = wide::CaseResult { status: u64::from(STATUS_NEEDS_CPU), ..r };
                } else {
                    part.cases[k as usize] = r;
                }
            }
            live = next;
        }
        if n_samples > 0 {
            // Each case's rows, which every dispatch of it wrote in turn, read back in a row.
            let row = (n_samples * self.sample_size()) as u64;
            let mut enc =
                self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("resumed samples") });
            for (j, &(k, _)) in cases.iter().enumerate() {
                enc.copy_buffer_to_buffer(&s.samples, u64::from(k) * row, &s.samples_staging, j as u64 * row, row);
            }
            let submission = self.queue.submit([enc.finish()]);
            let rows = decode::<wide::SampleRow, layout::SampleRow>(
                p,
                &self.wait_and_read(submission, &s.samples_staging, row * cases.len() as u64)?,
            );
            for (j, &(k, _)) in cases.iter().enumerate() {
                let k = k as usize;
                part.samples[k * n_samples..(k + 1) * n_samples]
                    .copy_from_slice(&rows[j * n_samples..(j + 1) * n_samples]);
            }
        }
        Ok(())
    }

    /// Wait for `submission`, then read the first `bytes` of `staging` back.
    fn wait_and_read(
        &self,
        submission: wgpu::SubmissionIndex,
        staging: &wgpu::Buffer,
        bytes: u64,
    ) -> Result<Vec<u8>, GpuError> {
        let (tx, mapped) = mpsc::channel();
        staging.slice(..bytes).map_async(wgpu::MapMode::Read, move |r| {
            // The receiver waits for exactly this message; it cannot be gone before it arrives.
            let _ = tx.send(r);
        });
        self.device
            .poll(wgpu::PollType::Wait { submission_index: Some(submission), timeout: Some(SUBMISSION_TIMEOUT) })
            .map_err(|e| GpuError::Lost(e.to_string()))?;
        self.check()?;
        read_back(&mapped, staging, bytes)
    }

    /// Size the next submission from the rate of the one just finished.
    fn adapt(&mut self, count: usize, busy_s: f64) {
        if busy_s > 0.0 {
            let want = (count as f64 / busy_s * TARGET_SUBMISSION_S) as usize;
            let want = want.clamp(MIN_CHUNK, self.max_chunk);
            self.chunk = want.div_ceil(WORKGROUP_SIZE as usize) * WORKGROUP_SIZE as usize;
            self.chunk = self.chunk.min(self.max_chunk);
        }
    }

    /// Integrate every case; results in input order, with the samples at `sample_times` (s,
    /// ascending; none if empty).
    pub fn run(
        &mut self,
        cases: &[CaseInput],
        opts: &SolverOptions,
        sample_times: &[f64],
    ) -> Result<Results, GpuError> {
        // Deliver any pending loss or error callback before trusting the device.
        self.device.poll(wgpu::PollType::Poll).map_err(|e| GpuError::Lost(e.to_string()))?;
        self.check()?;
        // The cases of each build, in input order.
        let mut groups: [Vec<usize>; Variant::SLOTS] = std::array::from_fn(|_| Vec::new());
        let n_samples = sample_times.len();
        let sampled = flavour(n_samples > 0, false);
        let mut out = Results {
            cases: vec![wide::CaseResult::zeroed(); cases.len()],
            samples: vec![wide::SampleRow::zeroed(); cases.len() * n_samples],
        };
        for (i, case) in cases.iter().enumerate() {
            groups[Variant::for_case(case).index()].push(i);
        }
        let used: Vec<Variant> = Variant::ALL.into_iter().filter(|v| !groups[v.index()].is_empty()).collect();
        for v in &used {
            if self.pipelines[sampled][v.index()].is_none() {
                let pipeline = compile(&self.device, &self.pipeline_layout, *v, n_samples > 0, false, self.precision)?;
                self.pipelines[sampled][v.index()] = Some(pipeline);
            }
        }
        if let [v] = used.as_slice() {
            let all: Vec<&CaseInput> = cases.iter().collect();
            return self.run_variant(*v, &all, opts, sample_times);
        }
        for v in used {
            let index = std::mem::take(&mut groups[v.index()]);
            let subset: Vec<&CaseInput> = index.iter().map(|&i| &cases[i]).collect();
            let part = self.run_variant(v, &subset, opts, sample_times)?;
            for (k, i) in index.into_iter().enumerate() {
                out.cases[i] = part.cases[k];
                out.samples[i * n_samples..(i + 1) * n_samples]
                    .copy_from_slice(&part.samples[k * n_samples..(k + 1) * n_samples]);
            }
        }
        Ok(out)
    }

    /// Integrate `cases` in one variant of the shader; results in input order.
    fn run_variant(
        &mut self,
        variant: Variant,
        cases: &[&CaseInput],
        opts: &SolverOptions,
        sample_times: &[f64],
    ) -> Result<Results, GpuError> {
        let batch = Converted::new(cases);
        let n_samples = sample_times.len();
        let mut order: Vec<u32> = (0..cases.len() as u32).collect();
        // The model is the batch's own, fitted to the pilot submission (the batch's first cases,
        // run alone) and the rest sorted by it once: so the order, and so which cases reach the
        // adapter's loop budget (which counts the inner loops of a lane's neighbours too), is a
        // function of the batch alone, whatever sizes the later submissions take: the same batch
        // gives the same bytes. Refitting after every submission and sorting the rest again
        // took a tenth of the run's time on two cores, for an order no better.
        let mut model = match self.order {
            LaneOrder::Case => None,
            LaneOrder::Cost => batch.cost_model(),
        };
        let mut sorted = false;
        let mut dispatched: Vec<wide::CaseResult> = Vec::with_capacity(cases.len());
        let mut samples: Vec<wide::SampleRow> = Vec::with_capacity(cases.len() * n_samples);
        let mut inflight: VecDeque<(InFlight, usize)> = VecDeque::new();
        let mut pos = 0;
        let mut last_done = Instant::now();
        while pos < cases.len() || !inflight.is_empty() {
            // A model not yet fitted learns from a small first submission alone.
            let learning = model.as_ref().is_some_and(|m| !m.is_fitted());
            if pos < cases.len() && inflight.len() < if learning { 1 } else { 2 } {
                if let Some(m) = model.as_ref().filter(|m| m.is_fitted() && !sorted) {
                    batch.sort_longest_first(m, &mut order[pos..]);
                    sorted = true;
                }
                let most = if learning { PILOT_CHUNK } else { self.chunk };
                let n = most.min(self.sampled_chunk(n_samples)).min(cases.len() - pos);
                let slot = inflight.front().map_or(0, |(f, _)| 1 - f.slot);
                let f = self.submit(variant, slot, &batch, &order[pos..pos + n], opts, sample_times);
                inflight.push_back((f, pos));
                pos += n;
                continue;
            }
            let (f, start) = inflight.pop_front().expect("a submission in flight");
            let (count, started, slot) = (f.count, f.submitted.max(last_done), f.slot);
            let mut part = Results::default();
            self.collect(f, &mut part)?;
            self.finish_cut_cases(variant, slot, opts, n_samples, &mut part)?;
            self.divergence.add(part.cases.iter().map(|r| r.evaluations));
            if let Some(m) = model.as_mut().filter(|m| !m.is_fitted()) {
                for (k, r) in part.cases.iter().enumerate() {
                    m.add(|w| batch.word(order[start + k] as usize, w), r.evaluations);
                }
                m.refit();
            }
            dispatched.extend(part.cases);
            samples.extend(part.samples);
            let now = Instant::now();
            self.adapt(count, (now - started).as_secs_f64());
            last_done = now;
        }
        // Back into input order.
        let mut out = Results {
            cases: vec![wide::CaseResult::zeroed(); cases.len()],
            samples: vec![wide::SampleRow::zeroed(); cases.len() * n_samples],
        };
        for (k, &i) in order.iter().enumerate() {
            let i = i as usize;
            out.cases[i] = dispatched[k];
            out.samples[i * n_samples..(i + 1) * n_samples]
                .copy_from_slice(&samples[k * n_samples..(k + 1) * n_samples]);
        }
        Ok(out)
    }

    /// How long lanes waited for the slowest of their group, over every case run since the
    /// last call.
    pub fn take_divergence(&mut self) -> Option<f64> {
        std::mem::take(&mut self.divergence).ratio()
    }

    /// Order the cases of later batches by `order`.
    pub fn set_lane_order(&mut self, order: LaneOrder) {
        self.order = order;
    }

    /// Run every case of later batches again in dispatches of at most `budget` driver passes,
    /// each resumed from the last one's snapshot (`None`: only the cases the loop limiter cut).
    /// For tests of the resumption, which must change no result.
    pub fn force_pass_budget(&mut self, budget: Option<u32>) {
        self.forced_budget = budget;
    }
}

/// Half the driver passes a case ran before the loop limiter cut it, at least one: its next
/// budget.
fn halved(passes: u64) -> u32 {
    u32::try_from(passes / 2).unwrap_or(u32::MAX).max(1)
}

/// A batch in the shader's structs: each case, its gear an index into `gears`, which holds each
/// run of cases with the same gear once.
struct Converted {
    cases: Vec<wide::CaseParams>,
    gears: Vec<wide::GearParams>,
}

impl Converted {
    fn new(cases: &[&CaseInput]) -> Self {
        let mut gears: Vec<wide::GearParams> = Vec::new();
        let cases = cases
            .iter()
            .enumerate()
            .map(|(i, c)| {
                if i == 0 || c.gear != cases[i - 1].gear {
                    gears.push((&c.gear).into());
                }
                wide::CaseParams::new(c, (gears.len() - 1) as u32)
            })
            .collect();
        Converted { cases, gears }
    }

    /// Word `w` of case `i`'s input words.
    fn word(&self, i: usize, w: usize) -> u64 {
        let c = &self.cases[i];
        input_word(c, &self.gears[c.gear as usize], w)
    }

    fn cost_model(&self) -> Option<CostModel> {
        CostModel::for_batch(|i, w| self.word(i, w), self.cases.len(), INPUT_WORDS)
    }

    /// Sort `order` by the cost `model` predicts, longest first (so that the batch ends on its
    /// shortest cases, which wait least for each other).
    fn sort_longest_first(&self, model: &CostModel, order: &mut [u32]) {
        let mut keyed: Vec<(f64, u32)> =
            order.iter().map(|&i| (model.predict(|w| self.word(i as usize, w)).unwrap_or(0.0), i)).collect();
        keyed.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        for (o, (_, i)) in order.iter_mut().zip(keyed) {
            *o = i;
        }
    }
}

/// Wait for the mapping `mapped` of `staging`, copy its first `bytes` and unmap it.
fn read_back(
    mapped: &mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>,
    staging: &wgpu::Buffer,
    bytes: u64,
) -> Result<Vec<u8>, GpuError> {
    match mapped.recv_timeout(SUBMISSION_TIMEOUT) {
        Ok(Ok(())) => {}
        Ok(Err(e)) => return Err(GpuError::Lost(format!("reading results back: {e}"))),
        Err(_) => return Err(GpuError::Lost("results never came back".into())),
    }
    let out = {
        let view = staging.slice(..bytes).get_mapped_range().map_err(|e| GpuError::Lost(e.to_string()))?;
        view.to_vec()
    };
    staging.unmap();
    Ok(out)
}

/// A compute shader's buffer binding at `binding`.
fn binding_entry(binding: u32, ty: wgpu::BufferBindingType) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer { ty, has_dynamic_offset: false, min_binding_size: None },
        count: None,
    }
}

/// The slot in `GpuRunner::pipelines` of the builds with samples or not, resumable or not.
fn flavour(samples: bool, resumable: bool) -> usize {
    usize::from(samples) + 2 * usize::from(resumable)
}

/// Compile one variant of the landing shader into a pipeline: with samples or not, resumable
/// (`shader::resumable_source`) or not.
fn compile(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    variant: Variant,
    samples: bool,
    resumable: bool,
    precision: Precision,
) -> Result<wgpu::ComputePipeline, GpuError> {
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    // naga's forced loop bound (a 64-bit counter in every loop, against infinite loops) ended
    // the driver loop after some 60 passes on lavapipe (Mesa 22.3): every loop of this shader
    // is bounded by its own limits (the step budget, fixed counts), so the guard is switched
    // off. Index bounds checks stay on.
    let checks = wgpu::ShaderRuntimeChecks { force_loop_bounding: false, ..wgpu::ShaderRuntimeChecks::checked() };
    // SAFETY: the one check switched off guards against unbounded loops, and every loop in
    // the shader has a fixed or budgeted trip count (`SolverParams::max_steps`).
    let module = unsafe {
        device.create_shader_module_trusted(
            wgpu::ShaderModuleDescriptor {
                label: Some("landing shader"),
                source: wgpu::ShaderSource::Wgsl(
                    if resumable {
                        resumable_source(variant, samples, precision)
                    } else {
                        source(variant, samples, precision)
                    }
                    .into(),
                ),
            },
            checks,
        )
    };
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("landing pipeline"),
        layout: Some(layout),
        module: &module,
        entry_point: Some(ENTRY_POINT),
        compilation_options: wgpu::PipelineCompilationOptions::default(),
        cache: None,
    });
    match pollster::block_on(scope.pop()) {
        Some(e) => Err(GpuError::Lost(format!(
            "the landing shader ({variant:?}, {}) does not compile: {e}",
            precision.as_str()
        ))),
        None => Ok(pipeline),
    }
}
