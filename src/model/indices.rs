//! Index constants shared with the shader, written once: `named_indices!` declares them as
//! ordinary constants and lists them with their names, from which `gpu::shader` generates the
//! shader's constants (the state's `IX_*`, the events' `EV_*`, the metrics' `METRIC_*`).

/// Declares `usize` index constants, written as ordinary `pub const NAME: usize = ...;` items,
/// and `NAMED`: each index with its name, in declaration order. Invoked as
/// `crate::model::named_indices!`, also by the f32 twin (`single`), whose own copy is unused.
#[allow(unused_macros)]
macro_rules! named_indices {
    ($($(#[$doc:meta])* pub const $name:ident: usize = $value:expr;)*) => {
        $($(#[$doc])* pub const $name: usize = $value;)*

        /// Every index with its name, in declaration order (the shader's constants).
        pub const NAMED: &[(&str, usize)] = &[$((stringify!($name), $name)),*];
    };
}
#[allow(unused_imports)]
pub(crate) use named_indices;
