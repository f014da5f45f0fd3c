//! The structs shared with the shader are declared once, in Rust (`shared_structs!`): the macro
//! defines each `#[repr(C)]` `Pod` struct and its `StructLayout`, from which `gpu::shader` writes
//! the WGSL `struct` into the prelude and `tests/it/gpu_layout.rs` checks naga's layout of it, member
//! by member. A field is added in one place.
//!
//! Field types are `f32`, `u32`, a fixed array `[T; N]` of them with `N` a constant the prelude
//! declares, or another shared struct; never a vector (WGSL aligns `vec3` to 16 bytes), so that
//! Rust and WGSL agree on every offset once each struct is padded to 16 bytes (which the macro
//! asserts at compile time).

use std::fmt::Write;

/// One field of a shared struct.
#[derive(Clone, Copy, Debug)]
pub struct FieldLayout {
    /// Its name, the same in Rust and WGSL.
    pub name: &'static str,
    /// Its WGSL type (`f32`, `array<f32, MAX_PIN_POINTS>`, `MassParams`).
    pub wgsl_type: &'static str,
    /// Offset in the Rust struct, bytes.
    pub offset: usize,
    /// Size in the Rust struct, bytes.
    pub size: usize,
}

/// The layout of one shared struct, as Rust lays it out.
#[derive(Clone, Copy, Debug)]
pub struct StructLayout {
    /// Its name, the same in Rust and WGSL.
    pub name: &'static str,
    /// Its size, bytes.
    pub size: usize,
    /// Its fields, in order.
    pub fields: &'static [FieldLayout],
}

impl StructLayout {
    /// The WGSL declaration of the struct.
    pub fn wgsl(&self) -> String {
        let mut s = format!("struct {} {{\n", self.name);
        for f in self.fields {
            writeln!(s, "    {}: {},", f.name, f.wgsl_type).expect("writing to a String");
        }
        s.push_str("}\n");
        s
    }
}

/// The WGSL spelling of a shared struct's field type (see the module doc).
macro_rules! wgsl_type {
    ([$elem:tt; $len:ident]) => {
        concat!("array<", $crate::gpu::wgsl::wgsl_type!($elem), ", ", stringify!($len), ">")
    };
    ($ty:ident) => {
        stringify!($ty)
    };
}
pub(crate) use wgsl_type;

/// Defines structs shared with the shader, each `#[repr(C)]`, `Pod` and padded to 16 bytes, with
/// its `LAYOUT`, and `SHARED_STRUCTS`: every layout, in declaration order (the prelude's).
macro_rules! shared_structs {
    ($(
        $(#[$doc:meta])*
        pub struct $name:ident {
            $($(#[$field_doc:meta])* pub $field:ident: $ty:tt,)*
        }
    )*) => {
        $(
            $(#[$doc])*
            #[repr(C)]
            #[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
            pub struct $name {
                $($(#[$field_doc])* pub $field: $ty,)*
            }

            impl $name {
                /// The layout the shader's struct must have (`gpu::wgsl`).
                pub const LAYOUT: $crate::gpu::wgsl::StructLayout = $crate::gpu::wgsl::StructLayout {
                    name: stringify!($name),
                    size: size_of::<$name>(),
                    fields: &[$($crate::gpu::wgsl::FieldLayout {
                        name: stringify!($field),
                        wgsl_type: $crate::gpu::wgsl::wgsl_type!($ty),
                        offset: std::mem::offset_of!($name, $field),
                        size: size_of::<$ty>(),
                    }),*],
                };
            }

            // Arrays of the struct then need no padding rules of their own.
            const _: () = assert!(size_of::<$name>() % 16 == 0, concat!(stringify!($name), " is not padded to 16 bytes"));
        )*

        /// Every struct shared with the shader, in the order the prelude declares them.
        pub const SHARED_STRUCTS: &[$crate::gpu::wgsl::StructLayout] = &[$($name::LAYOUT),*];
    };
}
pub(crate) use shared_structs;
