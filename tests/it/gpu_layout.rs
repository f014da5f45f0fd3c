//! The WGSL structs, generated from the Rust declarations in `gpu::layout`, have Rust's layout
//! member by member, and every build of the shader validates and compiles to SPIR-V; no GPU
//! needed (naga, the shader compiler wgpu uses).

use std::mem::offset_of;
use touchdown::gpu::layout::*;
use touchdown::gpu::wgsl::StructLayout;

use touchdown::gpu::{Precision, Variant, sampled_shader_source, shader_source, source};

/// Every build of the shader (the structs shared with the host are the same in each): 9 parts
/// (512 combinations), less the 192 with a band-pass valve or the active control but not the
/// optional states and the 64 with both the valve and the control.
const VARIANTS: [Variant; 256] = Variant::ALL;

fn module(variant: Variant) -> naga::Module {
    let src = shader_source(variant);
    match naga::front::wgsl::parse_str(&src) {
        Ok(m) => m,
        Err(e) => panic!("WGSL does not parse:\n{}", e.emit_to_string(&src)),
    }
}

/// The f64 build of `variant`, parsed and validated with 64-bit floats (`SHADER_F64`) and nothing
/// else, with naga's record of it.
fn f64_module(variant: Variant, samples: bool) -> (naga::Module, naga::valid::ModuleInfo) {
    let src = source(variant, samples, Precision::F64);
    let m = naga::front::wgsl::parse_str(&src).unwrap_or_else(|e| panic!("{}", e.emit_to_string(&src)));
    let info = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::FLOAT64)
        .validate(&m)
        .unwrap_or_else(|e| panic!("f64 WGSL ({variant:?}) does not validate:\n{}", e.emit_to_string(&src)));
    (m, info)
}

/// naga's layout of the WGSL struct `name`: its span and each member's (name, offset, size).
fn wgsl_struct(m: &naga::Module, name: &str) -> (u32, Vec<(String, u32, u32)>) {
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(m.to_ctx()).expect("layouts");
    let (_, ty) = m.types.iter().find(|(_, t)| t.name.as_deref() == Some(name)).unwrap_or_else(|| panic!("{name}"));
    let naga::TypeInner::Struct { members, span } = &ty.inner else { panic!("{name}: not a struct") };
    let member = |mb: &naga::StructMember| (mb.name.clone().expect("named member"), mb.offset, layouter[mb.ty].size);
    (*span, members.iter().map(member).collect())
}

/// Every struct shared with the host has, in every build of the shader, the layout Rust gives it:
/// the same size and, member by member, the same name, offset and size. The list of structs and
/// their fields is the declaration's (`gpu::wgsl`), so a struct or field is never left out.
#[test]
fn shared_structs_have_the_same_layout() {
    assert!(SHARED_STRUCTS.len() >= 10, "{} shared structs", SHARED_STRUCTS.len());
    for variant in [Variant::PLAIN, Variant::ALL[Variant::ALL.len() - 1]] {
        let m = module(variant);
        for st in SHARED_STRUCTS {
            let rust: Vec<(String, u32, u32)> =
                st.fields.iter().map(|f| (f.name.to_string(), f.offset as u32, f.size as u32)).collect();
            assert_eq!((st.size as u32, rust), wgsl_struct(&m, st.name), "{} ({variant:?})", st.name);
        }
    }
}

/// The wide structs have, in the f64 builds, the layout Rust gives them: the same size and, member
/// by member, the same name, offset and room up to the next member (each `u64` a `u32` of 8 bytes,
/// `@size(8)`, `gpu::wgsl`).
#[test]
fn wide_structs_have_the_same_layout_in_f64() {
    assert_eq!(wide::SHARED_STRUCTS.len(), SHARED_STRUCTS.len());
    for (variant, samples) in [(Variant::PLAIN, false), (Variant::ALL[Variant::ALL.len() - 1], true)] {
        let (m, _) = f64_module(variant, samples);
        for st in wide::SHARED_STRUCTS {
            let rust: Vec<(String, u32, u32)> =
                st.fields.iter().map(|f| (f.name.to_string(), f.offset as u32, f.size as u32)).collect();
            let (span, members) = wgsl_struct(&m, st.name);
            let ends: Vec<u32> = members.iter().skip(1).map(|(_, offset, _)| *offset).chain([span]).collect();
            let slots: Vec<(String, u32, u32)> =
                members.into_iter().zip(ends).map(|((name, offset, _), end)| (name, offset, end - offset)).collect();
            assert_eq!((st.size as u32, rust), (span, slots), "{} ({variant:?})", st.name);
        }
    }
}

/// Every f64 build validates with `SHADER_F64` alone, compiles to SPIR-V, and calls none of the
/// GLSL.std.450 functions that Vulkan has for 16- and 32-bit floats only (exp, log, pow, the
/// trigonometric and hyperbolic ones) on a 64-bit float: those go through the shader's own f64
/// functions (`gpu::precision`).
#[test]
fn f64_builds_validate_and_call_no_32_bit_builtin_on_f64() {
    use naga::MathFunction as M;
    let narrow_only = [
        M::Exp,
        M::Exp2,
        M::Log,
        M::Log2,
        M::Pow,
        M::Sin,
        M::Cos,
        M::Tan,
        M::Asin,
        M::Acos,
        M::Atan,
        M::Atan2,
        M::Sinh,
        M::Cosh,
        M::Tanh,
        M::Asinh,
        M::Acosh,
        M::Atanh,
    ];
    let builds = VARIANTS.iter().map(|v| (*v, false)).chain([(VARIANTS[VARIANTS.len() - 1], true)]);
    for (variant, samples) in builds {
        let (m, info) = f64_module(variant, samples);
        let functions = m.functions.iter().map(|(h, f)| (f, &info[h]));
        let entries = m.entry_points.iter().enumerate().map(|(i, e)| (&e.function, info.get_entry_point(i)));
        let mut narrow_calls = 0;
        for (f, fi) in functions.chain(entries) {
            for (_, e) in f.expressions.iter() {
                if let naga::Expression::Math { fun, arg, .. } = e {
                    let width = fi[*arg].ty.inner_with(&m.types).scalar().map(|s| s.width);
                    if narrow_only.contains(fun) {
                        assert_eq!(width, Some(4), "{fun:?} on a {width:?}-byte float ({variant:?})");
                        narrow_calls += 1;
                    }
                }
            }
        }
        // The f64 functions' first guesses (and their non-finite cases) are the f32 builtins'.
        assert!(narrow_calls > 0, "{variant:?}");
        let words = naga::back::spv::write_vec(&m, &info, &naga::back::spv::Options::default(), None)
            .unwrap_or_else(|e| panic!("f64 WGSL ({variant:?}) does not compile to SPIR-V: {e}"));
        assert!(words.len() > 1000, "{variant:?}");
    }
}

/// The declaration's own record of a field is Rust's: `LAYOUT` is built with `offset_of!` and
/// `size_of`, which this checks against hand-picked fields of every kind (scalar, array, struct).
#[test]
fn declared_layouts_are_rusts() {
    let field = |st: &StructLayout, name: &str| *st.fields.iter().find(|f| f.name == name).expect(name);
    let f = field(&StrutParams::LAYOUT, "orifice_area_m2");
    assert_eq!((f.offset, f.size), (offset_of!(StrutParams, orifice_area_m2), size_of::<[f32; 16]>()));
    assert_eq!(f.wgsl_type, "array<f32, MAX_PIN_POINTS>");
    let f = field(&GearParams::LAYOUT, "tire");
    assert_eq!((f.offset, f.size, f.wgsl_type), (offset_of!(GearParams, tire), size_of::<TireParams>(), "TireParams"));
    assert_eq!(CaseResult::LAYOUT.size, size_of::<CaseResult>());
}

#[test]
fn shader_validates() {
    for variant in VARIANTS {
        let m = module(variant);
        let info = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
            .validate(&m);
        if let Err(e) = info {
            panic!("WGSL ({variant:?}) does not validate:\n{}", e.emit_to_string(&shader_source(variant)));
        }
    }
}

/// Every build that writes samples validates and compiles to SPIR-V too.
#[test]
fn sampled_builds_validate_and_compile() {
    for variant in VARIANTS {
        let src = sampled_shader_source(variant);
        let m = naga::front::wgsl::parse_str(&src).unwrap_or_else(|e| panic!("{}", e.emit_to_string(&src)));
        let info = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
            .validate(&m)
            .unwrap_or_else(|e| panic!("sampled WGSL ({variant:?}) does not validate:\n{}", e.emit_to_string(&src)));
        let opts = naga::back::spv::Options::default();
        naga::back::spv::write_vec(&m, &info, &opts, None)
            .unwrap_or_else(|e| panic!("sampled WGSL ({variant:?}) does not compile to SPIR-V: {e}"));
    }
}

/// A sample row is a history row: the same fields, in the order of the history's columns.
#[test]
fn sample_rows_are_history_rows() {
    let fields: Vec<&str> = SampleRow::LAYOUT.fields.iter().map(|f| f.name).filter(|n| !n.starts_with('_')).collect();
    let columns: Vec<&str> = touchdown::output::history::COLUMNS.iter().map(|c| c.0).collect();
    assert_eq!(fields, columns);
}

/// The shader compiles to SPIR-V (what wgpu hands the Vulkan driver), so a backend failure shows
/// up without a GPU.
#[test]
fn shader_compiles_to_spirv() {
    for variant in VARIANTS {
        let m = module(variant);
        let info = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
            .validate(&m)
            .expect("validates");
        let words = naga::back::spv::write_vec(&m, &info, &naga::back::spv::Options::default(), None).expect("SPIR-V");
        assert!(words.len() > 1000, "{variant:?}");
    }
}

/// A build's source holds no code of the parts it lacks (`gpu::prune`): the plain build has none
/// of the band-pass valve's, the active control's, the snubber's or the samples' functions, each
/// of which a build with its part has.
#[test]
fn builds_hold_no_code_of_the_parts_they_lack() {
    let plain = shader_source(Variant::PLAIN);
    let every = touchdown::gpu::shader_source_every_method(Variant::PLAIN);
    let with = |f: fn(&Variant) -> bool| shader_source(*VARIANTS.iter().find(|v| f(v)).expect("such a build"));
    let parts: [(&str, String); 4] = [
        ("fn block_lu_new(", with(|v| v.band_pass)),
        ("fn control_forces(", with(|v| v.active_control)),
        ("fn snubber_force_n(", with(|v| v.snubber)),
        ("fn history_row(", sampled_shader_source(Variant::PLAIN)),
    ];
    for (f, build_with_it) in &parts {
        assert!(!plain.contains(f), "the plain build holds {f}");
        assert!(every.contains(f), "the unpruned source lacks {f}");
        assert!(build_with_it.contains(f), "a build with its part lacks {f}");
    }
    assert!(plain.len() * 10 < every.len() * 7, "{} of {} bytes", plain.len(), every.len());
}

/// The resumable builds of the largest (every part, with the valve or with the active control)
/// validate in f64, with samples and without, and a snapshot of each fits the buffer a batch's
/// first dispatch binds as its snapshots, which naga's layout of the shader sizes and the runner
/// cannot check before it binds it.
#[test]
fn the_placeholder_snapshots_hold_a_snapshot_of_every_build() {
    let control = Variant::ALL[Variant::ALL.len() - 1];
    let valve = Variant { band_pass: true, active_control: false, ..control };
    for variant in [control, valve] {
        for samples in [false, true] {
            let src = touchdown::gpu::resumable_source(variant, samples, Precision::F64);
            let m = naga::front::wgsl::parse_str(&src).unwrap_or_else(|e| panic!("{}", e.emit_to_string(&src)));
            naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::FLOAT64)
                .validate(&m)
                .unwrap_or_else(|e| panic!("resumable {variant:?} does not validate:\n{}", e.emit_to_string(&src)));
        }
        let stride = touchdown::gpu::shader::snapshot_stride(variant, Precision::F64);
        assert!(stride <= touchdown::gpu::runner::SNAPSHOT_PLACEHOLDER_BYTES, "{variant:?}: {stride} bytes");
        assert!(stride > 1000, "{variant:?}: {stride} bytes, less than its state and stages");
    }
}
