//! Adapters and devices: lists every wgpu adapter, picks one for `--device`/`--adapter`, and
//! opens a headless device on it (no window, no surface, no display server).

use super::precision::Precision;
use wgpu::{Adapter, Backends, DeviceType, Features, Instance, InstanceDescriptor};

/// What can go wrong on the GPU path.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    /// No adapter matched the request.
    #[error("no usable GPU adapter{}{}", wanted.as_ref().map(|w| format!(" matching --adapter {w:?}")).unwrap_or_default(),
        if available.is_empty() { " (no adapter found: install a Vulkan driver, e.g. mesa-vulkan-drivers for the software adapter lavapipe)".to_string() }
        else { format!(" (available: {})", available.join(", ")) })]
    NoAdapter {
        /// The `--adapter` substring, if one was given.
        wanted: Option<String>,
        /// Names of the adapters that exist.
        available: Vec<String>,
    },
    /// The adapter refused to open a device.
    #[error("adapter {adapter}: cannot open a device: {message}")]
    RequestDevice {
        /// Adapter name.
        adapter: String,
        /// The driver's message.
        message: String,
    },
    /// `--precision f64` on an adapter without `SHADER_F64`.
    #[error(
        "--precision f64: adapter {adapter} has no 64-bit floats in shaders (SHADER_F64; `touchdown adapters` lists \
         each adapter's): give --precision f32, or --adapter with one that has them"
    )]
    NoF64 {
        /// Adapter name.
        adapter: String,
    },
    /// The device was lost or reported an error during a batch.
    #[error("GPU device lost or failed: {0}")]
    Lost(String),
}

/// One adapter as `touchdown adapters` prints it.
#[derive(Clone, Debug)]
pub struct AdapterReport {
    /// Adapter name.
    pub name: String,
    /// Backend (Vulkan, Metal, Dx12).
    pub backend: String,
    /// Device type as wgpu reports it.
    pub device_type: String,
    /// A software rasterizer (lavapipe, llvmpipe, WARP) rather than a hardware GPU.
    pub software: bool,
    /// SHADER_F64 support.
    pub f64: bool,
    /// Driver and its version.
    pub driver: String,
    /// Largest storage-buffer binding, bytes.
    pub max_storage_buffer_binding_size: u64,
    /// Largest buffer, bytes.
    pub max_buffer_size: u64,
    /// Most workgroups per dispatch dimension.
    pub max_compute_workgroups_per_dimension: u32,
    /// Most invocations per workgroup.
    pub max_compute_invocations_per_workgroup: u32,
}

/// A wgpu instance on the primary native backends, headless; `WGPU_BACKEND` still overrides.
pub fn instance() -> Instance {
    let desc = InstanceDescriptor { backends: Backends::PRIMARY, ..InstanceDescriptor::new_without_display_handle() };
    Instance::new(desc.with_env())
}

/// Whether the adapter is a software implementation.
pub fn is_software(a: &Adapter) -> bool {
    a.get_info().device_type == DeviceType::Cpu
}

/// The report of one adapter.
pub fn report(a: &Adapter) -> AdapterReport {
    let info = a.get_info();
    let limits = a.limits();
    AdapterReport {
        name: info.name.clone(),
        backend: format!("{:?}", info.backend),
        device_type: format!("{:?}", info.device_type),
        software: is_software(a),
        f64: a.features().contains(Features::SHADER_F64),
        driver: format!("{} {}", info.driver, info.driver_info).trim().to_string(),
        max_storage_buffer_binding_size: limits.max_storage_buffer_binding_size,
        max_buffer_size: limits.max_buffer_size,
        max_compute_workgroups_per_dimension: limits.max_compute_workgroups_per_dimension,
        max_compute_invocations_per_workgroup: limits.max_compute_invocations_per_workgroup,
    }
}

/// Every adapter of the instance.
pub fn adapters(instance: &Instance) -> Vec<Adapter> {
    pollster::block_on(instance.enumerate_adapters(Backends::PRIMARY))
}

/// Preference among device types: discrete, integrated, virtual, other, then software.
fn rank(t: DeviceType) -> u8 {
    match t {
        DeviceType::DiscreteGpu => 0,
        DeviceType::IntegratedGpu => 1,
        DeviceType::VirtualGpu => 2,
        DeviceType::Other => 3,
        DeviceType::Cpu => 4,
    }
}

/// The best adapter whose name contains `wanted` (case-insensitive), or the best of all:
/// hardware before software.
pub fn pick_adapter(instance: &Instance, wanted: Option<&str>) -> Result<Adapter, GpuError> {
    let all = adapters(instance);
    let names: Vec<String> = all.iter().map(|a| a.get_info().name).collect();
    let matches =
        |a: &Adapter| wanted.is_none_or(|w| a.get_info().name.to_ascii_lowercase().contains(&w.to_ascii_lowercase()));
    all.into_iter()
        .filter(matches)
        .min_by_key(|a| rank(a.get_info().device_type))
        .ok_or(GpuError::NoAdapter { wanted: wanted.map(str::to_string), available: names })
}

/// Open a device for compute on `adapter`, with the adapter's own buffer and dispatch limits
/// (the defaults cap storage buffers at 128 MiB), and `SHADER_F64` for `Precision::F64` (an
/// adapter without it is refused, `GpuError::NoF64`).
pub fn open_device(adapter: &Adapter, precision: Precision) -> Result<(wgpu::Device, wgpu::Queue), GpuError> {
    let features = match precision {
        Precision::F32 => Features::empty(),
        Precision::F64 => Features::SHADER_F64,
    };
    if !adapter.features().contains(features) {
        return Err(GpuError::NoF64 { adapter: adapter.get_info().name });
    }
    let desc = wgpu::DeviceDescriptor {
        label: Some("touchdown"),
        required_features: features,
        required_limits: adapter.limits(),
        experimental_features: wgpu::ExperimentalFeatures::disabled(),
        memory_hints: wgpu::MemoryHints::Performance,
        trace: wgpu::Trace::Off,
    };
    pollster::block_on(adapter.request_device(&desc))
        .map_err(|e| GpuError::RequestDevice { adapter: adapter.get_info().name, message: e.to_string() })
}
