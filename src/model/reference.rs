//! The reference model's values (f64) in this model's float type: how the f32 twin (`single`)
//! takes the cases that the gear reader and the campaign build for the reference. In the
//! reference's own mount each conversion is the identity.

use super::Real;

/// A value built from its counterpart `T` of the reference model (`crate::model`), in `Real`.
pub trait FromReference<T> {
    /// The value of `r` in this model's float type (rounded to nearest where it is narrower).
    fn from_reference(r: &T) -> Self;
}

impl FromReference<f64> for Real {
    fn from_reference(r: &f64) -> Self {
        *r as Real
    }
}

/// Counts, codes and flags are the same in both mounts.
macro_rules! same_in_both {
    ($($t:ty),*) => {
        $(impl FromReference<$t> for $t {
            fn from_reference(r: &$t) -> Self {
                *r
            }
        })*
    };
}
same_in_both!(usize, u32, bool);

impl<T, R: FromReference<T>> FromReference<Option<T>> for Option<R> {
    fn from_reference(r: &Option<T>) -> Self {
        r.as_ref().map(R::from_reference)
    }
}

impl<T, R: FromReference<T>, const N: usize> FromReference<[T; N]> for [R; N] {
    fn from_reference(r: &[T; N]) -> Self {
        std::array::from_fn(|i| R::from_reference(&r[i]))
    }
}

/// `FromReference` for a struct from its counterpart at `$path` in the reference model, field
/// by field (the struct literal makes the compiler name any field left out). The caller imports
/// `FromReference`: its own mount's.
macro_rules! from_reference {
    ($path:path => $name:ident { $($field:ident),* $(,)? }) => {
        impl FromReference<$path> for $name {
            fn from_reference(r: &$path) -> Self {
                $name { $($field: FromReference::from_reference(&r.$field)),* }
            }
        }
    };
}
pub(crate) use from_reference;
