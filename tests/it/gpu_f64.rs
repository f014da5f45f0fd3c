//! The f64 build's own exp, exp2, log, log2, pow, sin and cos (`gpu::precision::F64_MATH`,
//! written in WGSL because Vulkan's GLSL.std.450 has them for 32-bit floats only) against Rust's
//! `f64` functions, on the adapter, over the ranges the model gives them and beyond; and their
//! answers at infinities, zero and NaN. The f64 build's equivalence with the CPU path is
//! `gpu_equivalence::gpu_f64_matches_cpu_reference_within_1e9`.
//!
//! Ignored where `build.rs` finds no GPU driver, as the other GPU tests; they fail on an adapter
//! without SHADER_F64.

use touchdown::gpu::Precision;
use touchdown::gpu::context::{instance, open_device, pick_adapter};
use touchdown::gpu::precision::F64_MATH;

/// The functions, in the order of each argument's results.
const FUNCTIONS: [&str; 7] = ["exp", "exp2", "log", "log2", "pow", "sin", "cos"];

/// The entry point: each argument `x` gives `exp(x)`, `exp2(x)`, `log(x)`, `log2(x)`,
/// `pow(x, -0.2)` (the step-size controller's), `sin(x)`, `cos(x)`.
const ENTRY: &str = "
@group(0) @binding(0) var<storage, read> args: array<f64>;
@group(0) @binding(1) var<storage, read_write> results: array<f64>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= arrayLength(&args) {
        return;
    }
    let x = args[i];
    results[7u * i] = exp_f64(x);
    results[7u * i + 1u] = exp2_f64(x);
    results[7u * i + 2u] = log_f64(x);
    results[7u * i + 3u] = log2_f64(x);
    results[7u * i + 4u] = pow_f64(x, -0.2);
    results[7u * i + 5u] = sin_f64(x);
    results[7u * i + 6u] = cos_f64(x);
}
";

/// Each of `args` through the shader's functions, on the first adapter.
fn on_gpu(args: &[f64]) -> Vec<[f64; 7]> {
    let adapter = pick_adapter(&instance(), None).unwrap_or_else(|e| panic!("no usable GPU adapter: {e}"));
    let (device, queue) = open_device(&adapter, Precision::F64).unwrap_or_else(|e| panic!("{e}"));
    let source = format!("{F64_MATH}{ENTRY}");
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("f64 functions"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("f64 functions"),
        layout: None,
        module: &module,
        entry_point: Some("main"),
        compilation_options: wgpu::PipelineCompilationOptions::default(),
        cache: None,
    });
    use wgpu::BufferUsages as B;
    let buffer = |size: usize, usage| {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: None,
            size: size as u64,
            usage,
            mapped_at_creation: false,
        })
    };
    let bytes = args.len() * 7 * 8;
    let input = buffer(args.len() * 8, B::STORAGE | B::COPY_DST);
    queue.write_buffer(&input, 0, bytemuck::cast_slice(args));
    let output = buffer(bytes, B::STORAGE | B::COPY_SRC);
    let staging = buffer(bytes, B::MAP_READ | B::COPY_DST);
    let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: input.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: output.as_entire_binding() },
        ],
    });
    let mut enc = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: None });
    {
        let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: None, timestamp_writes: None });
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind, &[]);
        pass.dispatch_workgroups(args.len().div_ceil(64) as u32, 1, 1);
    }
    enc.copy_buffer_to_buffer(&output, 0, &staging, 0, bytes as u64);
    queue.submit([enc.finish()]);
    staging.slice(..).map_async(wgpu::MapMode::Read, |r| r.expect("results mapped"));
    device.poll(wgpu::PollType::wait_indefinitely()).expect("the dispatch finishes");
    let view = staging.slice(..).get_mapped_range().expect("mapped");
    bytemuck::pod_collect_to_vec::<u8, f64>(&view).chunks(7).map(|c| c.try_into().expect("7 results")).collect()
}

/// Rust's answers for `x`, in the order of `FUNCTIONS`.
fn in_rust(x: f64) -> [f64; 7] {
    [x.exp(), x.exp2(), x.ln(), x.log2(), x.powf(-0.2), x.sin(), x.cos()]
}

/// `n` points spread geometrically from `lo` to `hi` (both > 0).
fn geometric(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |k| lo * (hi / lo).powf(k as f64 / (n - 1) as f64))
}

/// Over the ranges the model gives them and beyond, each function is within a few ulps of Rust's
/// (1e-15 relative): exp and exp2 of -700..700 (pressure and force laws take e^(n ln ratio),
/// 2^(r log2 z)); the logarithms and x^-0.2 of 1e-300..1e300 (deflections, ratios, error norms;
/// the power relative to its exponent's size too); sine and cosine of -3000..3000 rad (runway
/// phases up to a few thousand rad), to 4e-15 of 1 (their values near a zero keep the absolute
/// error of the argument's reduction). Measured on lavapipe: 2.2e-16 (exp, exp2), 4.2e-16
/// (log, log2), 1.1e-16 (sin, cos).
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn f64_functions_agree_with_rusts() {
    let n = 4096;
    let uniform = |lo: f64, hi: f64| (0..n).map(move |k| lo + (hi - lo) * (k as f64 + 0.37) / n as f64);
    let positive: Vec<f64> = geometric(1e-300, 1e300, n).chain(geometric(0.5, 2.0, n)).collect();
    let signed: Vec<f64> = uniform(-700.0, 700.0).chain(uniform(-1.0, 1.0)).chain(uniform(-3000.0, 3000.0)).collect();
    let args: Vec<f64> = positive.iter().chain(&signed).copied().collect();
    let gpu = on_gpu(&args);
    let mut worst = [(0.0f64, 0.0f64); 7];
    for (x, g) in args.iter().zip(&gpu) {
        let r = in_rust(*x);
        for k in 0..7 {
            let applies = match FUNCTIONS[k] {
                "exp" | "exp2" => x.abs() <= 700.0,
                "log" | "log2" | "pow" => *x > 0.0,
                _ => x.abs() <= 3000.0,
            };
            if !applies {
                continue;
            }
            // sin and cos: relative to 1; the others relative to the value, pow's also to its
            // exponent y ln x, whose rounding e^(y ln x) carries (as any pow without a logarithm
            // in extra precision).
            let scale = match k {
                4 => r[k].abs() * (0.2 * x.ln()).abs().max(1.0),
                5 | 6 => 1.0,
                _ => r[k].abs().max(f64::MIN_POSITIVE),
            };
            let err = (g[k] - r[k]).abs() / scale;
            if err > worst[k].0 {
                worst[k] = (err, *x);
            }
        }
    }
    for (k, (err, x)) in worst.iter().enumerate() {
        eprintln!("{}: worst {err:.2e} at {x:e}", FUNCTIONS[k]);
    }
    // A few ulps (2.2e-16 each).
    let tol = [1e-15, 1e-15, 1e-15, 1e-15, 1e-15, 4e-15, 4e-15];
    for k in 0..7 {
        assert!(worst[k].0 <= tol[k], "{}: {:.2e} at {:e}", FUNCTIONS[k], worst[k].0, worst[k].1);
    }
}

/// At infinities, zero, NaN, beyond f64's range and below f32's the functions answer as IEEE
/// (and the f32 builtins) do: e^-inf = 0, e^inf = inf, e^-1000 = 0, e^1000 = inf, log 0 = -inf, log inf = inf,
/// the logarithm of a negative number and everything of NaN is NaN; 0^-0.2 = inf.
#[cfg_attr(not(touchdown_gpu), ignore = "needs a GPU adapter (a Vulkan driver such as lavapipe; CI=true requires one)")]
#[test]
fn f64_functions_answer_as_ieee_at_the_edges() {
    let args = [f64::NEG_INFINITY, f64::INFINITY, -1000.0, 1000.0, 0.0, -1.0, f64::NAN, 1e-300];
    let gpu = on_gpu(&args);
    let (exp, log) = (|i: usize| gpu[i][0], |i: usize| gpu[i][2]);
    assert_eq!((exp(0), exp(1), exp(2), exp(3)), (0.0, f64::INFINITY, 0.0, f64::INFINITY));
    assert_eq!((log(4), log(1)), (f64::NEG_INFINITY, f64::INFINITY));
    assert!(log(5).is_nan() && gpu[5][3].is_nan(), "log of -1: {:?}", gpu[5]);
    assert!(gpu[6].iter().all(|v| v.is_nan()), "of NaN: {:?}", gpu[6]);
    assert_eq!(gpu[4][4], f64::INFINITY, "0^-0.2");
    assert_eq!((gpu[4][5], gpu[4][6]), (0.0, 1.0), "sin 0, cos 0");
    // Below f32's range: the logarithm of the scaled argument.
    assert!((log(7) - 1e-300f64.ln()).abs() < 1e-12, "log 1e-300 = {}", log(7));
}
