//! Units and sign conventions. Everything inside touchdown is SI.
//!
//! Sign conventions (docs/user-guide.md, "Units and sign conventions"):
//! - vertical displacements `z1` (upper mass) and `z2` (lower mass, = tire deflection) are
//!   positive **downward**, measured from the instant of first tire contact;
//! - strut stroke `s` is positive in compression, `s = (z1 - z2) / cos(phi)`;
//! - strut forces are positive when they resist compression;
//! - horizontal `x` is positive rearward; the drag load on the tire is positive rearward;
//! - `phi` is the angle of the strut axis from the vertical, positive when the axle is forward
//!   of the top of the strut (compression moves the axle rearward).
//!
//! This module is the only place where the value of g is written.

/// Standard gravity, m/s^2 (CGPM 1901). The reports' 32.2 ft/s^2 differs by 0.08 %.
pub const G: f64 = 9.80665;

/// One foot, in metres (exact).
pub const FT: f64 = 0.3048;
/// One inch, in metres (exact).
pub const INCH: f64 = 0.0254;
/// One pound-mass, in kilograms (exact).
pub const LB: f64 = 0.45359237;
/// One pound-force, in newtons (exact: lb x standard g).
pub const LBF: f64 = LB * G;
/// One slug, in kilograms.
pub const SLUG: f64 = LBF / FT;
