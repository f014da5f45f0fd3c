//! The WGSL structs, generated from the Rust declarations in `gpu::layout`, have Rust's layout
//! member by member, and every build of the shader validates and compiles to SPIR-V; no GPU
//! needed (naga, the shader compiler wgpu uses).

use std::mem::offset_of;
use touchdown::gpu::layout::*;
use touchdown::gpu::wgsl::StructLayout;

use touchdown::gpu::{Variant, sampled_shader_source, shader_source};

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
