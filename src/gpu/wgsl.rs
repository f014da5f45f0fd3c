//! The structs shared with the shader are declared once, in Rust (`shared_structs!`): the macro
//! defines each `#[repr(C)]` `Pod` struct and its `StructLayout`, from which `gpu::shader` writes
//! the WGSL `struct` into the prelude and `tests/it/gpu_layout.rs` checks naga's layout of it, member
//! by member. A field is added in one place.
//!
//! Field types are `f32`, `u32`, a fixed array `[T; N]` of them with `N` a constant the prelude
//! declares, or another shared struct; never a vector (WGSL aligns `vec3` to 16 bytes), so that
//! Rust and WGSL agree on every offset once each struct is padded to 16 bytes (which the macro
//! asserts at compile time).
//!
//! The same declaration gives the f64 build's structs, in the module `wide` beside it: each `f32`
//! an `f64`, each `u32` a `u64` whose first 4 bytes the shader reads and writes as a `u32`
//! (`@size(8)` in WGSL), so that every field is 8 bytes wide and Rust's `repr(C)` layout has no
//! padding (which `Pod` requires) and is WGSL's. The conversions between the two (`From` both
//! ways, f64 to f32 rounding) are generated with them: the host converts its f64 model to the wide
//! structs once and narrows them for an f32 build.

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
    /// The WGSL declaration of the struct (a wide struct's `u64` as a `u32` of 8 bytes).
    pub fn wgsl(&self) -> String {
        let mut s = format!("struct {} {{\n", self.name);
        for f in self.fields {
            let size = if f.wgsl_type == "u32" && f.size != 4 { format!("@size({}) ", f.size) } else { String::new() };
            writeln!(s, "    {size}{}: {},", f.name, f.wgsl_type).expect("writing to a String");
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

/// The WGSL spelling of a wide struct's field type: `f32` is `f64`; a `u32` stays `u32` (8 bytes).
macro_rules! wide_wgsl_type {
    ([$elem:tt; $len:ident]) => {
        concat!("array<", $crate::gpu::wgsl::wide_wgsl_type!($elem), ", ", stringify!($len), ">")
    };
    (f32) => {
        "f64"
    };
    ($ty:ident) => {
        stringify!($ty)
    };
}
pub(crate) use wide_wgsl_type;

/// The Rust type of a wide struct's field (see the module doc).
macro_rules! wide_type {
    ([$elem:tt; $len:ident]) => {
        [$crate::gpu::wgsl::wide_type!($elem); $len]
    };
    (f32) => {
        f64
    };
    (u32) => {
        u64
    };
    ($ty:ident) => {
        $ty
    };
}
pub(crate) use wide_type;

/// A field of type `$ty` of a wide struct, narrowed to the f32 build's (f64 to f32 rounding to
/// nearest; a u64 the host wrote from a u32, or the shader wrote as one, read as its u32).
macro_rules! narrow {
    ([$elem:tt; $len:ident], $e:expr) => {
        $e.map(|v| $crate::gpu::wgsl::narrow!($elem, v))
    };
    (f32, $e:expr) => {
        $e as f32
    };
    (u32, $e:expr) => {
        $e as u32
    };
    ($ty:ident, $e:expr) => {
        super::$ty::from(&$e)
    };
}
pub(crate) use narrow;

/// A field of type `$ty` of an f32 build's struct, widened (exactly) to the wide struct's.
macro_rules! widen {
    ([$elem:tt; $len:ident], $e:expr) => {
        $e.map(|v| $crate::gpu::wgsl::widen!($elem, v))
    };
    (f32, $e:expr) => {
        f64::from($e)
    };
    (u32, $e:expr) => {
        u64::from($e)
    };
    ($ty:ident, $e:expr) => {
        $ty::from(&$e)
    };
}
pub(crate) use widen;

/// A field type as written: the f32 build's structs hold their fields' declared types.
macro_rules! same_type {
    ($ty:tt) => {
        $ty
    };
}
pub(crate) use same_type;

/// One shared struct, `#[repr(C)]`, `Pod`, padded to 16 bytes, with its `LAYOUT`: each field's
/// Rust type from the macro `$rust` and its WGSL type from `$wgsl` (the f32 build's or the wide
/// one's), so that both builds' structs are declared by the same text.
macro_rules! shared_struct {
    ($rust:ident, $wgsl:ident;
        $(#[$doc:meta])*
        pub struct $name:ident {
            $($(#[$field_doc:meta])* pub $field:ident: $ty:tt,)*
        }
    ) => {
        $(#[$doc])*
        #[repr(C)]
        #[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
        pub struct $name {
            $($(#[$field_doc])* pub $field: $crate::gpu::wgsl::$rust!($ty),)*
        }

        impl $name {
            /// The layout the shader's struct must have (`gpu::wgsl`).
            pub const LAYOUT: $crate::gpu::wgsl::StructLayout = $crate::gpu::wgsl::StructLayout {
                name: stringify!($name),
                size: size_of::<$name>(),
                fields: &[$($crate::gpu::wgsl::FieldLayout {
                    name: stringify!($field),
                    wgsl_type: $crate::gpu::wgsl::$wgsl!($ty),
                    offset: std::mem::offset_of!($name, $field),
                    size: size_of::<$crate::gpu::wgsl::$rust!($ty)>(),
                }),*],
            };
        }

        // Arrays of the struct then need no padding rules of their own.
        const _: () = assert!(size_of::<$name>() % 16 == 0, concat!(stringify!($name), " is not padded to 16 bytes"));
    };
}
pub(crate) use shared_struct;

/// Defines structs shared with the shader (`shared_struct`), and `SHARED_STRUCTS`: every layout,
/// in declaration order (the prelude's); and the same in the module `wide` for the f64 build,
/// with the conversions both ways.
macro_rules! shared_structs {
    ($(
        $(#[$doc:meta])*
        pub struct $name:ident {
            $($(#[$field_doc:meta])* pub $field:ident: $ty:tt,)*
        }
    )*) => {
        $(
            $crate::gpu::wgsl::shared_struct! { same_type, wgsl_type;
                $(#[$doc])*
                pub struct $name {
                    $($(#[$field_doc])* pub $field: $ty,)*
                }
            }
        )*

        /// Every struct shared with the shader, in the order the prelude declares them.
        pub const SHARED_STRUCTS: &[$crate::gpu::wgsl::StructLayout] = &[$($name::LAYOUT),*];

        /// The structs shared with the f64 build of the shader (`gpu::wgsl`): each `f32` an `f64`,
        /// each `u32` a `u64` the shader reads as a `u32`.
        pub mod wide {
            #[allow(unused_imports)]
            use super::*;
            $(
                $crate::gpu::wgsl::shared_struct! { wide_type, wide_wgsl_type;
                    $(#[$doc])*
                    pub struct $name {
                        $($(#[$field_doc])* pub $field: $ty,)*
                    }
                }

                impl From<&super::$name> for $name {
                    fn from(x: &super::$name) -> Self {
                        $name { $($field: $crate::gpu::wgsl::widen!($ty, x.$field),)* }
                    }
                }

                impl From<&$name> for super::$name {
                    fn from(x: &$name) -> Self {
                        super::$name { $($field: $crate::gpu::wgsl::narrow!($ty, x.$field),)* }
                    }
                }
            )*

            /// Every struct shared with the f64 shader, in the order the prelude declares them.
            pub const SHARED_STRUCTS: &[$crate::gpu::wgsl::StructLayout] = &[$($name::LAYOUT),*];
        }
    };
}
pub(crate) use shared_structs;
