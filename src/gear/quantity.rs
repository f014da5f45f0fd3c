//! Reading a value with a unit, such as `"0.0804 in^2"` or `"-1080 lbf"`, into SI.
//!
//! A value string is a number (decimal, optional e-notation) followed, with or without a space,
//! by a unit expression: unit names joined by `*` (or a space) and `/`, each with an optional
//! integer power (`in^2`, `m^-1`, `in2`, `ft²`). Operators apply left to right, so `N*s/m` is
//! N s m^-1 and `kg/m/s` is kg m^-1 s^-1; there are no parentheses.
//!
//! `lb` is the pound-mass. Where the key expects some other dimension and reading every `lb` as
//! the pound-force gives that dimension, the pound-force is taken: `"78.6e3 lb"` is a force where
//! a force is expected and `"6264 lb/ft^2"` a pressure. `lbm` is always a mass, `lbf` always a
//! force. The factors come from `crate::units` (exact definitions); g is never written here.
//!
//! `g` is the gram; standard gravity, as an acceleration, is `gn` (the SI brochure's g_n), the
//! spelling the output files use too (`peak_upper_accel_g` is in `gn`). `1` alone is the unit of
//! a plain number. Every unit string an output file writes reads back here (`unit_in_si`).

use super::dimension::{Dimension, Dims};
use super::error::QuantityError;
use crate::units::{FT, G, INCH, LB, LBF, SLUG};

/// A known unit: its name, its size in SI and its dimensions.
struct Unit {
    name: &'static str,
    factor: f64,
    dims: Dims,
}

const fn unit(name: &'static str, factor: f64, dims: Dims) -> Unit {
    Unit { name, factor, dims }
}

const LEN: Dims = Dims::mlt(0, 1, 0);
const TIME: Dims = Dims::mlt(0, 0, 1);
const MASS: Dims = Dims::mlt(1, 0, 0);
const FORCE: Dims = Dims::mlt(1, 1, -2);
const PRESSURE: Dims = Dims::mlt(1, -1, -2);
const VOLUME: Dims = Dims::mlt(0, 3, 0);
const VELOCITY: Dims = Dims::mlt(0, 1, -1);
const ACCELERATION: Dims = Dims::mlt(0, 1, -2);
/// The international mile, m (exact: 5280 ft).
const MILE: f64 = 5280.0 * FT;
/// The pound-force per square inch, Pa.
const PSI: f64 = LBF / (INCH * INCH);

/// Every unit name accepted, case-sensitive (`lb` is handled apart from this table).
const UNITS: &[Unit] = &[
    unit("m", 1.0, LEN),
    unit("mm", 1e-3, LEN),
    unit("cm", 1e-2, LEN),
    unit("km", 1e3, LEN),
    unit("in", INCH, LEN),
    unit("ft", FT, LEN),
    unit("mi", MILE, LEN),
    unit("s", 1.0, TIME),
    unit("ms", 1e-3, TIME),
    unit("min", 60.0, TIME),
    unit("h", 3600.0, TIME),
    unit("kg", 1.0, MASS),
    unit("g", 1e-3, MASS),
    unit("lbm", LB, MASS),
    unit("slug", SLUG, MASS),
    unit("N", 1.0, FORCE),
    unit("kN", 1e3, FORCE),
    unit("MN", 1e6, FORCE),
    unit("lbf", LBF, FORCE),
    unit("kip", 1e3 * LBF, FORCE),
    unit("kgf", G, FORCE),
    unit("Pa", 1.0, PRESSURE),
    unit("kPa", 1e3, PRESSURE),
    unit("MPa", 1e6, PRESSURE),
    unit("GPa", 1e9, PRESSURE),
    unit("bar", 1e5, PRESSURE),
    unit("psi", PSI, PRESSURE),
    unit("ksi", 1e3 * PSI, PRESSURE),
    unit("psf", LBF / (FT * FT), PRESSURE),
    unit("L", 1e-3, VOLUME),
    unit("cP", 1e-3, Dims::mlt(1, -1, -1)),
    unit("cSt", 1e-6, Dims::mlt(0, 2, -1)),
    unit("deg", std::f64::consts::PI / 180.0, Dims::ANGLE),
    unit("rad", 1.0, Dims::ANGLE),
    unit("kn", 1852.0 / 3600.0, VELOCITY),
    unit("kt", 1852.0 / 3600.0, VELOCITY),
    unit("fps", FT, VELOCITY),
    unit("mph", MILE / 3600.0, VELOCITY),
    unit("gn", G, ACCELERATION),
];

/// Common spellings that are not unit names here, and what to write instead.
const ALIASES: &[(&str, &str)] = &[
    ("inch", "in"),
    ("inches", "in"),
    ("foot", "ft"),
    ("feet", "ft"),
    ("lbs", "lb"),
    ("sec", "s"),
    ("knot", "kn"),
    ("knots", "kn"),
    ("kts", "kn"),
    ("kph", "km/h"),
    ("degree", "deg"),
    ("degrees", "deg"),
    ("meter", "m"),
    ("metre", "m"),
    ("liter", "L"),
    ("litre", "L"),
    ("newton", "N"),
];

/// How a bare `lb` is read.
#[derive(Clone, Copy, PartialEq)]
enum Lb {
    Mass,
    Force,
}

/// Reads `text` as a quantity of dimension `dim` and returns it in SI units (see the module doc
/// for the syntax). A `Dimensionless` quantity is a bare number.
///
/// ```
/// use touchdown::gear::{parse_quantity, Dimension};
/// let a = parse_quantity("0.0804 in^2", Dimension::Area).unwrap();
/// assert!((a - 0.0804 * 0.0254 * 0.0254).abs() < 1e-18);
/// assert!(parse_quantity("3 psi", Dimension::Area).is_err());
/// ```
pub fn parse_quantity(text: &str, dim: Dimension) -> Result<f64, QuantityError> {
    let t = text.trim();
    if t.is_empty() {
        return Err(QuantityError::Empty { expected: dim });
    }
    let split = number_end(t);
    let no_number = || QuantityError::NoNumber { text: t.to_string(), expected: dim };
    if split == 0 {
        return Err(if names_non_finite(t) { QuantityError::NotFinite { text: t.to_string() } } else { no_number() });
    }
    let number: f64 = t[..split].parse().map_err(|_| no_number())?;
    let unit_text = t[split..].trim();
    if unit_text.is_empty() {
        if dim != Dimension::Dimensionless {
            return Err(QuantityError::MissingUnit { text: t.to_string(), expected: dim });
        }
        return finite(number, t);
    }
    let (mut factor, dims, uses_lb) = parse_unit(unit_text, Lb::Mass, t)?;
    if dims != dim.dims() {
        let as_force = if uses_lb { Some(parse_unit(unit_text, Lb::Force, t)?) } else { None };
        match as_force {
            Some((f, d, _)) if d == dim.dims() => factor = f,
            _ => {
                return Err(QuantityError::WrongDimension {
                    text: t.to_string(),
                    expected: dim,
                    found: dims.describe(),
                });
            }
        }
    }
    finite(number * factor, t)
}

/// The unit of a plain number, as the output files write it.
pub const DIMENSIONLESS: &str = "1";

/// The size in SI of the unit expression `unit` (`"kN"`, `"L/min"`, `"gn"`, `"1"`) and a
/// phrase naming its dimension (`"a force"`, `"an acceleration"`, `"a plain number"`): how a
/// reader of an output file's `unit` takes its values to SI.
///
/// ```
/// use touchdown::gear::unit_in_si;
/// assert_eq!(unit_in_si("gn").unwrap(), (9.80665, "an acceleration".to_string()));
/// assert_eq!(unit_in_si("g").unwrap().1, "a mass");
/// ```
pub fn unit_in_si(unit: &str) -> Result<(f64, String), QuantityError> {
    let (factor, dims, _) = parse_unit(unit.trim(), Lb::Mass, unit)?;
    Ok((factor, dims.describe()))
}

/// Whether `t` starts with NaN or infinity spelled as a word (`NaN ft^3`, `-inf psi`), which
/// deserves "not finite" rather than "no number".
fn names_non_finite(t: &str) -> bool {
    let word: String = t.trim_start_matches(['+', '-']).chars().take_while(char::is_ascii_alphabetic).collect();
    ["nan", "inf", "infinity"].iter().any(|w| word.eq_ignore_ascii_case(w))
}

fn finite(v: f64, text: &str) -> Result<f64, QuantityError> {
    if v.is_finite() { Ok(v) } else { Err(QuantityError::NotFinite { text: text.to_string() }) }
}

/// Byte length of the leading number: `[+-]digits[.digits][(e|E)[+-]digits]`, 0 if none.
fn number_end(t: &str) -> usize {
    let b = t.as_bytes();
    let digits = |mut i: usize| {
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        i
    };
    let mut i = if matches!(b.first(), Some(b'+' | b'-')) { 1 } else { 0 };
    let int_end = digits(i);
    let mut any = int_end > i;
    i = int_end;
    if i < b.len() && b[i] == b'.' {
        let frac_end = digits(i + 1);
        any |= frac_end > i + 1;
        i = frac_end;
    }
    if !any {
        return 0;
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        let exp_end = digits(j);
        if exp_end > j {
            i = exp_end;
        }
    }
    i
}

/// Reads a unit expression: (SI factor, dimensions, whether it contains a bare `lb`).
fn parse_unit(expr: &str, lb: Lb, text: &str) -> Result<(f64, Dims, bool), QuantityError> {
    if expr == DIMENSIONLESS {
        return Ok((1.0, Dims::default(), false));
    }
    let bad = |detail: String| QuantityError::BadExpression { text: text.to_string(), detail };
    let chars: Vec<char> = expr.chars().collect();
    let (mut factor, mut dims, mut uses_lb) = (1.0_f64, Dims::default(), false);
    let mut sign = 1; // +1 multiply, -1 divide the next unit
    let mut after_op = true; // at the start, or just after `*` or `/`
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_whitespace() {
            i += 1;
        } else if c == '*' || c == '·' || c == '/' {
            if after_op {
                return Err(bad(format!("\"{c}\" must stand between two units")));
            }
            sign = if c == '/' { -1 } else { 1 };
            after_op = true;
            i += 1;
        } else if c.is_ascii_alphabetic() {
            let start = i;
            while i < chars.len() && chars[i].is_ascii_alphabetic() {
                i += 1;
            }
            let name: String = chars[start..i].iter().collect();
            let (power, next) = read_power(&chars, i).map_err(bad)?;
            i = next;
            let (f, d) = if name == "lb" {
                uses_lb = true;
                if lb == Lb::Mass { (LB, MASS) } else { (LBF, FORCE) }
            } else {
                let u = UNITS.iter().find(|u| u.name == name).ok_or_else(|| QuantityError::UnknownUnit {
                    text: text.to_string(),
                    hint: unit_hint(&name),
                    unit: name.clone(),
                })?;
                (u.factor, u.dims)
            };
            factor *= f.powi(sign * power);
            dims = dims.mul_pow(d, sign * power);
            sign = 1;
            after_op = false;
        } else if c == '(' || c == ')' {
            return Err(bad("parentheses are not supported: write kg/m^3 or kg*m^-3".to_string()));
        } else {
            return Err(bad(format!("unexpected character \"{c}\"")));
        }
    }
    if after_op {
        return Err(bad("it ends with an operator".to_string()));
    }
    Ok((factor, dims, uses_lb))
}

/// Reads an optional power after a unit name at `i`: `^2`, `^-1`, `2`, `²`, `³`.
fn read_power(chars: &[char], mut i: usize) -> Result<(i32, usize), String> {
    match chars.get(i) {
        Some('²') => return Ok((2, i + 1)),
        Some('³') => return Ok((3, i + 1)),
        Some('^') => i += 1,
        Some(c) if c.is_ascii_digit() => {}
        _ => return Ok((1, i)),
    }
    let start = i;
    if matches!(chars.get(i), Some('-' | '+')) {
        i += 1;
    }
    let digits_start = i;
    while chars.get(i).is_some_and(|c| c.is_ascii_digit()) {
        i += 1;
    }
    if i == digits_start {
        return Err("a power needs an integer after \"^\", as in in^2 or m^-1".to_string());
    }
    let s: String = chars[start..i].iter().collect();
    let p: i32 = s.parse().map_err(|_| format!("power {s} is too large"))?;
    Ok((p, i))
}

/// A known unit spelled like `name`: an alias, a different case, or one letter off.
fn unit_hint(name: &str) -> Option<&'static str> {
    if let Some((_, to)) = ALIASES.iter().find(|(a, _)| a.eq_ignore_ascii_case(name)) {
        return Some(to);
    }
    let names = UNITS.iter().map(|u| u.name).chain(["lb"]);
    if let Some(n) = names.clone().find(|n| n.eq_ignore_ascii_case(name)) {
        return Some(n);
    }
    if name.len() >= 3 {
        return names.filter(|n| n.len() >= 2).find(|n| strsim::levenshtein(n, name) == 1);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use Dimension::*;

    /// Same value to within a few ulps (the factors are products of exact definitions).
    fn close(got: f64, want: f64) -> bool {
        (got - want).abs() <= 4.0 * f64::EPSILON * want.abs()
    }

    fn q(text: &str, dim: Dimension) -> f64 {
        parse_quantity(text, dim).unwrap_or_else(|e| panic!("{text}: {e}"))
    }

    #[test]
    fn each_unit_family_converts_exactly() {
        let cases: &[(&str, Dimension, f64)] = &[
            ("1 m", Length, 1.0),
            ("1 mm", Length, 1e-3),
            ("1 cm", Length, 1e-2),
            ("1 in", Length, 0.0254),
            ("1 ft", Length, 0.3048),
            ("1 kg", Mass, 1.0),
            ("1 g", Mass, 1e-3),
            ("1 lb", Mass, 0.45359237),
            ("1 slug", Mass, 14.593902937206364),
            ("1 N", Force, 1.0),
            ("1 kN", Force, 1e3),
            ("1 MN", Force, 1e6),
            ("1 lbf", Force, 4.4482216152605),
            ("1 kip", Force, 4448.2216152605),
            ("1 kgf", Force, 9.80665),
            ("1 Pa", Pressure, 1.0),
            ("1 kPa", Pressure, 1e3),
            ("1 MPa", Pressure, 1e6),
            ("1 bar", Pressure, 1e5),
            ("1 psi", Pressure, 6894.757293168361),
            ("1 psf", Pressure, 47.88025898033584),
            ("1 lb/ft^2", Pressure, 47.88025898033584),
            ("1 in^2", Area, 0.00064516),
            ("1 ft^2", Area, 0.09290304),
            ("1 L", Volume, 1e-3),
            ("1 in^3", Volume, 1.6387064e-5),
            ("1 ft^3", Volume, 0.028316846592),
            ("1 kg/m^3", Density, 1.0),
            ("1 slug/ft^3", Density, 14.593902937206364 / 0.028316846592),
            ("1 m/s", Velocity, 1.0),
            ("1 ft/s", Velocity, 0.3048),
            ("1 fps", Velocity, 0.3048),
            ("1 kn", Velocity, 1852.0 / 3600.0),
            ("1 mph", Velocity, 1609.344 / 3600.0),
            ("0.5 1", Dimensionless, 0.5),
            ("1 km/h", Velocity, 1.0 / 3.6),
            ("1 kg*m^2", Inertia, 1.0),
            ("1 slug*ft^2", Inertia, 1.3558179483314),
            ("1 N/m", Stiffness, 1.0),
            ("1 lbf/ft", Stiffness, 4.4482216152605 / 0.3048),
            ("1 N*s/m", Damping, 1.0),
            ("1 rad", Angle, 1.0),
            ("180 deg", Angle, std::f64::consts::PI),
            ("0.9", Dimensionless, 0.9),
        ];
        for &(text, dim, want) in cases {
            let got = q(text, dim);
            assert!(close(got, want), "{text}: got {got:e}, want {want:e}");
        }
    }

    /// `gn` is standard gravity and `g` stays the gram: a gram where an acceleration is meant
    /// is refused by its dimension, never read as 9.8 m/s^2.
    #[test]
    fn standard_gravity_is_gn_and_g_is_the_gram() {
        assert_eq!(unit_in_si("gn").unwrap(), (9.80665, "an acceleration".to_string()));
        assert_eq!(unit_in_si("g").unwrap(), (1e-3, "a mass".to_string()));
        assert_eq!(unit_in_si("1").unwrap(), (1.0, "a plain number".to_string()));
        let e = parse_quantity("3 gn", Mass).unwrap_err();
        assert!(e.to_string().ends_with("(an acceleration)"), "{e}");
        assert!(unit_in_si("1/s*1").is_err(), "1 is a unit only on its own");
    }

    #[test]
    fn number_forms() {
        assert!(close(q("0.0804 in^2", Area), 0.0804 * 0.00064516));
        assert!(close(q("8.86 ft/s", Velocity), 8.86 * 0.3048));
        assert!(close(q("-1080 lbf", Force), -1080.0 * 4.4482216152605));
        assert!(close(q("5.189e-5 m^2", Area), 5.189e-5));
        assert!(close(q("78.6E3lb", Force), 78.6e3 * 4.4482216152605));
        assert!(close(q("+.5 ft", Length), 0.1524));
        assert!(close(q("2 in2", Area), 2.0 * 0.00064516));
        assert!(close(q("2 ft²", Area), 2.0 * 0.09290304));
        assert!(close(q("3 N s / m", Damping), 3.0));
    }

    #[test]
    fn left_to_right_division() {
        let (_, d, _) = parse_unit("kg/m/s", Lb::Mass, "").unwrap();
        assert_eq!(d, Dims::mlt(1, -1, -1));
        let (f, d, _) = parse_unit("lbf*s/ft", Lb::Mass, "").unwrap();
        assert_eq!(d, Dimension::Damping.dims());
        assert!(close(f, LBF / FT));
    }

    #[test]
    fn lb_falls_back_to_pound_force() {
        assert!(close(q("2411 lb", Mass), 2411.0 * LB));
        assert!(close(q("78.6e3 lb", Force), 78.6e3 * LBF));
        assert!(close(q("6264 lb/ft^2", Pressure), 6264.0 * LBF / (FT * FT)));
        assert!(close(q("21.3e3 lb/ft", Stiffness), 21.3e3 * LBF / FT));
        // lbm never becomes a force
        let e = parse_quantity("3 lbm", Force).unwrap_err();
        assert!(matches!(e, QuantityError::WrongDimension { .. }), "{e}");
        // neither reading fits: the mass reading is reported
        let e = parse_quantity("3 lb", Length).unwrap_err();
        assert_eq!(e.to_string(), "expected a length such as \"12 in\", got \"3 lb\" (a mass)");
    }

    #[test]
    fn dimension_mismatch_says_expected_and_found() {
        let e = parse_quantity("3 psi", Area).unwrap_err();
        assert_eq!(e.to_string(), "expected an area such as \"0.08 in^2\", got \"3 psi\" (a pressure)");
        let e = parse_quantity("3 ft/s^2", Velocity).unwrap_err();
        assert!(e.to_string().ends_with("(an acceleration)"), "{e}");
        let e = parse_quantity("3 deg", Dimensionless).unwrap_err();
        assert!(e.to_string().contains("(an angle)"), "{e}");
        let e = parse_quantity("3 kg/m^2", Density).unwrap_err();
        assert!(e.to_string().contains("(a mass per area)"), "{e}");
    }

    #[test]
    fn malformed_strings() {
        assert!(matches!(parse_quantity("", Length), Err(QuantityError::Empty { .. })));
        assert!(matches!(parse_quantity("in 3", Length), Err(QuantityError::NoNumber { .. })));
        assert!(matches!(parse_quantity("nan m", Length), Err(QuantityError::NotFinite { .. })));
        assert!(matches!(parse_quantity("-Infinity psi", Pressure), Err(QuantityError::NotFinite { .. })));
        assert!(matches!(parse_quantity("info 3", Length), Err(QuantityError::NoNumber { .. })));
        assert!(matches!(parse_quantity("1e999 m", Length), Err(QuantityError::NotFinite { .. })));
        assert!(matches!(parse_quantity("0.08", Area), Err(QuantityError::MissingUnit { .. })));
        assert!(matches!(parse_quantity("3 in^", Length), Err(QuantityError::BadExpression { .. })));
        assert!(matches!(parse_quantity("3 /in", Length), Err(QuantityError::BadExpression { .. })));
        assert!(matches!(parse_quantity("3 N/", Force), Err(QuantityError::BadExpression { .. })));
        assert!(matches!(parse_quantity("3 kg/(m)", Density), Err(QuantityError::BadExpression { .. })));
        assert!(matches!(parse_quantity("3 m%", Length), Err(QuantityError::BadExpression { .. })));
    }

    #[test]
    fn unknown_units_get_a_hint() {
        let hint = |t: &str| match parse_quantity(t, Length) {
            Err(QuantityError::UnknownUnit { hint, .. }) => hint,
            other => panic!("{t}: {other:?}"),
        };
        assert_eq!(hint("3 inches"), Some("in"));
        assert_eq!(hint("3 FT"), Some("ft"));
        assert_eq!(hint("3 lbs"), Some("lb"));
        assert_eq!(hint("3 slg"), Some("slug"));
        assert_eq!(hint("3 qq"), None);
        let e = parse_quantity("3 inch", Length).unwrap_err();
        assert_eq!(e.to_string(), "unknown unit \"inch\" in \"3 inch\" (did you mean \"in\"?)");
    }
}
