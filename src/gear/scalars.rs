//! The plain scalar keys of a gear file, declared once: one number in one field, with a bound
//! of its own and a constant default.
//!
//! Each row gives the schema its field (placed after the key named by `after`), the reader
//! its bound and default (`read_strut`, `read_tire`), the campaign its fast setter, and the
//! range check its placement: a bound of one key needs no rule of its own. Keys with special
//! reading (unit alternatives, defaults from other keys, checks against other keys) are not
//! here.

use super::dimension::Dimension as D;
use super::error::GearError;
use super::reader::{Bound, Section};
use super::schema::{Field, Kind};
use super::strut::DEFAULT_BEARING_LENGTH_M;
use crate::model::params::{GearParams, StrutParams, TireParams};

use Kind::{Number, Quantity};

/// The field a plain key writes.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Place {
    /// A field of `[strut]`.
    Strut(fn(&mut StrutParams) -> &mut f64),
    /// A field of `[tire]`.
    Tire(fn(&mut TireParams) -> &mut f64),
}

/// One plain scalar key.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Scalar {
    /// The key without an SI suffix.
    pub name: &'static str,
    /// A `Quantity` or a `Number`.
    pub kind: Kind,
    /// What the reader admits.
    pub bound: Bound,
    /// The value when the key is absent, SI.
    pub default: f64,
    /// The key of its table that it follows in the schema (for messages and hints); entries
    /// that follow the same key keep the order of this table.
    pub after: &'static str,
    /// Where the value goes.
    pub place: Place,
}

/// The `Place` of a field of `[strut]` or `[tire]`.
macro_rules! place {
    (strut, $field:ident) => {
        Place::Strut({
            fn at(s: &mut StrutParams) -> &mut f64 {
                &mut s.$field
            }
            at
        })
    };
    (tire, $field:ident) => {
        Place::Tire({
            fn at(t: &mut TireParams) -> &mut f64 {
                &mut t.$field
            }
            at
        })
    };
}

/// `SCALARS`, one row a key: `table.key: kind, bound, default, after key => field;`.
macro_rules! plain_scalars {
    ($($table:ident . $name:ident : $kind:expr, $bound:expr, $default:expr, after $after:ident => $field:ident;)*) => {
        /// Every plain scalar key.
        pub(crate) const SCALARS: &[Scalar] = &[$(Scalar {
            name: stringify!($name),
            kind: $kind,
            bound: $bound,
            default: $default,
            after: stringify!($after),
            place: place!($table, $field),
        }),*];
    };
}

use Bound::{NonNegative, Positive};

plain_scalars! {
    strut.bearing_spacing: Quantity(D::Length), Positive, DEFAULT_BEARING_LENGTH_M, after inclination => bearing_spacing_m;
    strut.upper_bearing_friction: Number, NonNegative, 0.0, after axle_to_lower_bearing => upper_bearing_friction;
    strut.lower_bearing_friction: Number, NonNegative, 0.0, after axle_to_lower_bearing => lower_bearing_friction;
    strut.seal_friction: Quantity(D::Force), NonNegative, 0.0, after lower_bearing_static_friction => seal_friction_n;
    strut.upper_bearing_fit_force: Quantity(D::Force), NonNegative, 0.0, after lower_bearing_static_friction => upper_bearing_fit_force_n;
    strut.lower_bearing_fit_force: Quantity(D::Force), NonNegative, 0.0, after lower_bearing_static_friction => lower_bearing_fit_force_n;
    tire.wheel_inertia: Quantity(D::Inertia), NonNegative, 0.0, after rolling_radius => wheel_inertia_kg_m2;
    tire.skid_friction: Number, NonNegative, 0.55, after rolling_radius => skid_friction;
}

impl Place {
    /// The table of the field.
    pub const fn table(self) -> &'static str {
        match self {
            Place::Strut(_) => "strut",
            Place::Tire(_) => "tire",
        }
    }
}

impl Scalar {
    /// The key's field in the schema.
    pub const fn schema_field(&self) -> Field {
        Field { name: self.name, kind: self.kind, group: "" }
    }

    /// The schema place, `table.name`.
    pub fn place(&self) -> String {
        format!("{}.{}", self.place.table(), self.name)
    }

    /// The field of `gear` that this key writes.
    pub fn field<'a>(&self, gear: &'a mut GearParams) -> &'a mut f64 {
        match self.place {
            Place::Strut(at) => at(&mut gear.strut),
            Place::Tire(at) => at(&mut gear.tire),
        }
    }

    /// The key's value in `sec`, checked against its bound, or its default.
    fn read(&self, sec: &Section) -> Result<f64, GearError> {
        let v = match self.kind {
            Number => sec.number_in(self.name, self.bound)?,
            _ => sec.quantity(self.name)?.map(|v| sec.check(&v, self.bound)).transpose()?,
        };
        Ok(v.unwrap_or(self.default))
    }
}

/// Reads the plain keys of `[strut]` into `s`.
pub(crate) fn read_strut(sec: &Section, s: &mut StrutParams) -> Result<(), GearError> {
    for sc in SCALARS {
        if let Place::Strut(at) = sc.place {
            *at(s) = sc.read(sec)?;
        }
    }
    Ok(())
}

/// Reads the plain keys of `[tire]` into `t`.
pub(crate) fn read_tire(sec: &Section, t: &mut TireParams) -> Result<(), GearError> {
    for sc in SCALARS {
        if let Place::Tire(at) = sc.place {
            *at(t) = sc.read(sec)?;
        }
    }
    Ok(())
}

/// The index in `SCALARS` of the plain key at the schema place `table.name`.
pub(crate) fn index_of(place: &str) -> Option<usize> {
    SCALARS.iter().position(|s| s.place() == place)
}

/// The SI form of every plain key, dotted (`strut.bearing_spacing_m`, `tire.skid_friction`): the
/// keys a campaign can set straight into the parameters without a rule of their own.
pub fn plain_keys() -> Vec<String> {
    SCALARS.iter().map(|s| format!("{}.{}", s.place.table(), s.schema_field().si_key())).collect()
}

const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// How many plain keys `table` has.
pub(crate) const fn count(table: &str) -> usize {
    let (mut n, mut i) = (0, 0);
    while i < SCALARS.len() {
        if same(SCALARS[i].place.table(), table) {
            n += 1;
        }
        i += 1;
    }
    n
}

/// The schema of `table`: its `special` fields with the plain keys of the table placed after
/// the keys they follow. A plain key whose `after` is not a special field fails the build.
pub(crate) const fn with_scalars<const N: usize>(special: &[Field], table: &str) -> [Field; N] {
    let mut out = [Field { name: "", kind: Number, group: "" }; N];
    let (mut n, mut i) = (0, 0);
    while i < special.len() {
        out[n] = special[i];
        n += 1;
        let mut j = 0;
        while j < SCALARS.len() {
            let s = &SCALARS[j];
            if same(s.place.table(), table) && same(s.after, special[i].name) {
                out[n] = s.schema_field();
                n += 1;
            }
            j += 1;
        }
        i += 1;
    }
    assert!(n == N, "a plain key follows a key that its table does not have");
    out
}
