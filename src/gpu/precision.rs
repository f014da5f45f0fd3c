//! The float type of the GPU path: f32 (the default, every adapter), or f64 on an adapter with
//! `SHADER_F64` (`--precision f64`).
//!
//! Both builds come from the same WGSL source, written in f32: the f64 build is the f32 build's
//! text with the token `f32` read as `f64` (`widen`), the constants chosen for f32's resolution
//! taken from `RESOLUTION`, and the builtins that Vulkan has in 32 bits only replaced by the WGSL
//! functions of `F64_MATH`. The f32 build's text is what it was before f64 existed, but for the
//! place of those constants.

use std::fmt::Write;

/// The float type of the shader, its buffers and its results.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, clap::ValueEnum)]
pub enum Precision {
    /// 32-bit floats: every adapter.
    #[default]
    F32,
    /// 64-bit floats: adapters with `SHADER_F64`; agrees with the CPU path (f64) to about 1e-9.
    F64,
}

impl Precision {
    /// Its name, as `--precision` takes it and the manifest records it (`f32`, `f64`).
    pub fn as_str(self) -> &'static str {
        match self {
            Precision::F32 => "f32",
            Precision::F64 => "f64",
        }
    }
}

/// One constant of the shader chosen for its float type's resolution: its name, its value in the
/// f32 and in the f64 build, and what it is. The f64 values are the CPU path's (`solver::landing`,
/// `solver::ode`, `model::ground`), where the same tests are written with literals.
struct Resolution {
    name: &'static str,
    f32: f64,
    f64: f64,
    doc: &'static str,
}

/// The shader's constants that depend on its float type (f32 resolves about 6e-8 of a quantity;
/// where f64 uses tolerances near its precision, f32 needs its own).
const RESOLUTION: [Resolution; 6] = [
    Resolution {
        name: "ROOT_TOL",
        f32: 1e-6,
        f64: 1e-13,
        doc: "Resolution of event roots, as a fraction of the step.",
    },
    Resolution {
        name: "SAME_ROOT_TOL",
        f32: 2e-6,
        f64: 1e-9,
        doc: "Roots this close to the earliest count as simultaneous, as a fraction of the step.",
    },
    Resolution {
        name: "TIME_EPS",
        f32: 1e-6,
        f64: 1e-12,
        doc: "The time limit (and a roll's distance) counts as reached this close to it, relative.",
    },
    // In f32, steps far below the resolution of the time are taken, as f64 takes them: the time
    // then stalls (such a step rounds away in t + h) while the state moves, as through the chatter
    // of the F4H-1's high-pressure piston at its stop, where f64 steps by 3e-11 s at 0.07 s (a
    // ratio of 5e-10; a floor of 1e-6 of the time ended those cases as diverged).
    Resolution {
        name: "H_MIN_REL",
        f32: 1e-12,
        f64: 0.0,
        doc: "The step has underflowed when shorter than this fraction of the time (or H_MIN_S).",
    },
    Resolution { name: "H_MIN_S", f32: 0.0, f64: 1e-13, doc: "The step has underflowed when shorter than this, s." },
    Resolution {
        name: "EDGE_EPS",
        f32: 1e-6,
        f64: 1e-12,
        doc: "Resolution of a time, relative to the time or 1 s, for the ground's edges (next_edge_s).",
    },
];

/// The declarations of `RESOLUTION` in `precision`'s build, and (f32) the finiteness test, which
/// the f64 build has in `F64_MATH`.
pub(super) fn prelude(precision: Precision) -> String {
    let mut s = String::new();
    for r in &RESOLUTION {
        let value = match precision {
            Precision::F32 => r.f32,
            Precision::F64 => r.f64,
        };
        writeln!(s, "// {}\nconst {}: f32 = {value:?};", r.doc, r.name).expect("writing to a String");
    }
    if precision == Precision::F32 {
        s.push_str(F32_FINITE);
    }
    s
}

/// Whether an f32 is finite. WGSL lets implementations assume finite floats and drop
/// comparisons like x != x, so the exponent bits are tested instead.
const F32_FINITE: &str = "
// Whether x is a finite number. WGSL lets implementations assume finite floats and drop
// comparisons like x != x, so the exponent bits are tested instead.
fn is_finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) != 0x7f800000u;
}
";

/// Identifiers the f64 build reads as others: the float type, and the builtins that GLSL.std.450
/// (Vulkan's SPIR-V instruction set) has for 16- and 32-bit floats only.
const RENAMED: [(&str, &str); 8] = [
    ("f32", "f64"),
    ("exp", "exp_f64"),
    ("exp2", "exp2_f64"),
    ("log", "log_f64"),
    ("log2", "log2_f64"),
    ("pow", "pow_f64"),
    ("sin", "sin_f64"),
    ("cos", "cos_f64"),
];

/// The f64 build of the f32 build's source `src`: each identifier of `RENAMED` replaced (whole
/// identifiers only, never a part of one nor of a number such as `1e-6`), each f32 literal
/// (`1.0f`) an f64 literal (`1.0lf`), and each `var` or `let`
/// whose initializer is a plain float literal (`var x = 0.0;`, f32 in WGSL) declared `f64`; then
/// `F64_MATH`, which calls the f32 builtins for its first guesses.
pub(super) fn widen(src: &str) -> String {
    let mut out = String::with_capacity(src.len() + F64_MATH.len());
    let bytes = src.as_bytes();
    let ident = |b: u8| b.is_ascii_alphanumeric() || b == b'_';
    let mut i = 0;
    while i < bytes.len() {
        let b = bytes[i];
        if ident(b) {
            let start = i;
            while i < bytes.len() && ident(bytes[i]) {
                i += 1;
            }
            let word = &src[start..i];
            if b.is_ascii_digit() {
                // A number (`1e`, `0x7f800000u`), never renamed; an f32 literal's suffix (the
                // `0f` of `1.0f`, where a literal must have the float type) is f64's.
                let decimal = !word.contains(['x', 'X']);
                match word.strip_suffix('f') {
                    Some(digits) if decimal => write!(out, "{digits}lf").expect("writing to a String"),
                    _ => out.push_str(word),
                }
            } else {
                let renamed = RENAMED.iter().find(|(from, _)| *from == word);
                out.push_str(renamed.map_or(word, |(_, to)| to));
            }
        } else {
            let len = src[i..].chars().next().map_or(1, char::len_utf8);
            out.push_str(&src[i..i + len]);
            i += len;
        }
    }
    let out = typed_float_locals(&out);
    out + F64_MATH
}

/// `var x = LITERAL;` and `let x = LITERAL;` with a float literal, declared `f64`.
fn typed_float_locals(src: &str) -> String {
    let mut out = String::with_capacity(src.len());
    for line in src.split_inclusive('\n') {
        out.push_str(&typed_line(line).unwrap_or_else(|| line.to_string()));
    }
    out
}

fn typed_line(line: &str) -> Option<String> {
    let indent = &line[..line.len() - line.trim_start().len()];
    let rest = line.trim_start();
    let keyword = ["var ", "let "].into_iter().find(|k| rest.starts_with(k))?;
    let (name, value) = rest[keyword.len()..].split_once(" = ")?;
    let (literal, tail) = value.split_once(';')?;
    let is_name = !name.is_empty() && name.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_');
    let digits = literal.strip_prefix('-').unwrap_or(literal);
    let is_float = digits.starts_with(|c: char| c.is_ascii_digit())
        && (digits.contains('.') || digits.contains('e'))
        && digits.parse::<f64>().is_ok();
    (is_name && is_float).then(|| format!("{indent}{keyword}{name}: f64 = {literal};{tail}"))
}

/// The f64 forms of the builtins that Vulkan has in 32 bits only (`RENAMED`), and the
/// finiteness test, in WGSL. Each is accurate to a few ulps of f64 over the finite range: the
/// equivalence tests compare the f64 build with Rust's `f64` functions on the CPU path to 1e-9
/// (`tests/it/gpu_f64.rs` also compares the functions themselves).
///
/// - exp: x = n ln 2 + r, |r| <= ln 2 / 2, with ln 2 in two parts (fdlibm's, the first with
///   trailing zero bits so that n ln2_hi is exact), e^r by its Taylor series to r^13 (remainder
///   below 2e-17 relative), scaled by 2^n in two halves so that neither leaves f64's range;
///   beyond the range, infinity (the f32 builtin's) or 0.
/// - log: x = m 2^e with m in about [sqrt(1/2), sqrt(2)] (e from the f32 builtin's log2, 0 near
///   x = 1 so that log x there keeps its digits), log m = 2 atanh((m - 1) / (m + 1)) by its
///   series to the 23rd power (a guess refined through exp would keep only its absolute digits
///   near x = 1: 4e-13 relative at 1.0002).
/// - sin, cos: x = n pi/2 + r, |r| <= pi/4, with pi/2 in three parts (fdlibm's), r's Taylor
///   series to r^15 (sin) and r^16 (cos), by quadrant. Accurate for |x| below about 1e6 (the
///   model's arguments are phases of a few thousand radians at most).
/// - exp2, log2, pow from the same parts.
///
/// A non-finite argument, and for the logarithms a non-positive one, goes to the f32 builtin,
/// whose answer (an infinity, a NaN, 0) is f64's. None has a loop: lavapipe counts every loop pass
/// of an invocation against its budget of 65,535, and a loop in a function the model calls at
/// every evaluation sent long cases back to the CPU.
pub const F64_MATH: &str = "
// ---- f64 forms of the builtins that Vulkan has in 32 bits only (src/gpu/precision.rs) ---------

// Whether x is a finite number: the test on the exponent bits of its f32 rounding (WGSL has no
// bitcast of an f64). An f64 beyond f32's range counts as infinite, as in the f32 build.
fn is_finite(x: f64) -> bool {
    return (bitcast<u32>(f32(x)) & 0x7f800000u) != 0x7f800000u;
}

const LN2_F64: f64 = 0.6931471805599453;
const LN2_HI: f64 = 6.93147180369123816490e-01;
const LN2_LO: f64 = 1.90821492927058770002e-10;
const INV_LN2: f64 = 1.4426950408889634;
const PIO2_1: f64 = 1.57079632673412561417e+00;
const PIO2_2: f64 = 6.07710050630396597660e-11;
const PIO2_3: f64 = 2.02226624871116645580e-21;
const INV_PIO2: f64 = 0.6366197723675814;

// e^r 2^n for |r| <= ln 2 / 2 (|n| <= 1075), 2^n in two halves that are each within f64's range.
fn exp_reduced(r: f64, n: i32) -> f64 {
    var p: f64 = 1.0 / 6227020800.0;
    p = p * r + 1.0 / 479001600.0;
    p = p * r + 1.0 / 39916800.0;
    p = p * r + 1.0 / 3628800.0;
    p = p * r + 1.0 / 362880.0;
    p = p * r + 1.0 / 40320.0;
    p = p * r + 1.0 / 5040.0;
    p = p * r + 1.0 / 720.0;
    p = p * r + 1.0 / 120.0;
    p = p * r + 1.0 / 24.0;
    p = p * r + 1.0 / 6.0;
    p = p * r + 0.5;
    p = p * r + 1.0;
    p = p * r + 1.0;
    let half = n / 2;
    return ldexp(ldexp(p, half), n - half);
}

fn exp_f64(x: f64) -> f64 {
    // Beyond f64's range e^x is infinite (as the f32 builtin's, and a NaN stays one) or 0, never
    // left to ldexp, whose overflow GLSL leaves undefined.
    if !is_finite(x) || x > 709.782712893384 {
        return f64(exp(f32(x)));
    }
    if x < -745.1332191019412 {
        return 0.0;
    }
    let n = round(x * INV_LN2);
    let r = (x - n * LN2_HI) - n * LN2_LO;
    return exp_reduced(r, i32(n));
}

fn exp2_f64(x: f64) -> f64 {
    if !is_finite(x) || x >= 1024.0 {
        return f64(exp2(f32(x)));
    }
    if x < -1075.0 {
        return 0.0;
    }
    let n = round(x);
    return exp_reduced((x - n) * LN2_F64, i32(n));
}

// (e, log m) with x = m 2^e, m in about [sqrt(1/2), sqrt(2)], for a finite x > 0. x is first
// brought within f32's range by powers of two chosen by comparison (2^512 to 2^64: straight-line
// code, as lavapipe counts every loop pass against its budget), e is then the f32 builtin's log2
// rounded (0 near x = 1, so that m is x and log x keeps its digits), and log m is
// 2 atanh(s) = 2 (s + s^3/3 + ...) with s = (m - 1) / (m + 1), |s| < 0.18, to s^23 (the next
// term below 1e-17 of the sum).
fn log_parts(x: f64) -> vec2<f64> {
    var m = x;
    var e: f64 = 0.0;
    if m < 0x1p-512 { m = ldexp(m, 512); e = e - 512.0; }
    if m < 0x1p-256 { m = ldexp(m, 256); e = e - 256.0; }
    if m < 0x1p-128 { m = ldexp(m, 128); e = e - 128.0; }
    if m < 0x1p-64 { m = ldexp(m, 64); e = e - 64.0; }
    if m > 0x1p512 { m = ldexp(m, -512); e = e + 512.0; }
    if m > 0x1p256 { m = ldexp(m, -256); e = e + 256.0; }
    if m > 0x1p128 { m = ldexp(m, -128); e = e + 128.0; }
    if m > 0x1p64 { m = ldexp(m, -64); e = e + 64.0; }
    let k = round(f64(log2(f32(m))));
    m = ldexp(m, -i32(k));
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    var p: f64 = 1.0 / 23.0;
    p = p * s2 + 1.0 / 21.0;
    p = p * s2 + 1.0 / 19.0;
    p = p * s2 + 1.0 / 17.0;
    p = p * s2 + 1.0 / 15.0;
    p = p * s2 + 1.0 / 13.0;
    p = p * s2 + 1.0 / 11.0;
    p = p * s2 + 1.0 / 9.0;
    p = p * s2 + 1.0 / 7.0;
    p = p * s2 + 1.0 / 5.0;
    p = p * s2 + 1.0 / 3.0;
    p = p * s2 + 1.0;
    return vec2<f64>(e + k, 2.0 * s * p);
}

fn log_f64(x: f64) -> f64 {
    if !(x > 0.0) || !is_finite(x) {
        return f64(log(f32(x)));
    }
    let p = log_parts(x);
    return p.y + p.x * LN2_HI + p.x * LN2_LO;
}

fn log2_f64(x: f64) -> f64 {
    if !(x > 0.0) || !is_finite(x) {
        return f64(log2(f32(x)));
    }
    let p = log_parts(x);
    return p.x + p.y * INV_LN2;
}

// x^y = e^(y log x): with the logarithm's and the exponential's answers at 0, infinities,
// negative numbers and NaN, pow's (0^-0.2 = inf, inf^-0.2 = 0, NaN); but 0^0 and inf^0 are NaN
// (the shader raises to constant, non-zero powers).
fn pow_f64(x: f64, y: f64) -> f64 {
    return exp_f64(y * log_f64(x));
}

// (sin r, cos r) for |r| <= pi/4.
fn sin_cos_reduced(r: f64) -> vec2<f64> {
    let r2 = r * r;
    var s: f64 = -1.0 / 1307674368000.0;
    s = s * r2 + 1.0 / 6227020800.0;
    s = s * r2 - 1.0 / 39916800.0;
    s = s * r2 + 1.0 / 362880.0;
    s = s * r2 - 1.0 / 5040.0;
    s = s * r2 + 1.0 / 120.0;
    s = s * r2 - 1.0 / 6.0;
    s = s * r2 * r + r;
    var c: f64 = 1.0 / 20922789888000.0;
    c = c * r2 - 1.0 / 87178291200.0;
    c = c * r2 + 1.0 / 479001600.0;
    c = c * r2 - 1.0 / 3628800.0;
    c = c * r2 + 1.0 / 40320.0;
    c = c * r2 - 1.0 / 720.0;
    c = c * r2 + 1.0 / 24.0;
    c = c * r2 - 0.5;
    c = c * r2 + 1.0;
    return vec2<f64>(s, c);
}

// (sin x, cos x) of a finite x by its quadrant.
fn sin_cos(x: f64) -> vec2<f64> {
    let n = round(x * INV_PIO2);
    let r = ((x - n * PIO2_1) - n * PIO2_2) - n * PIO2_3;
    let sc = sin_cos_reduced(r);
    let q = i32(n) & 3;
    if q == 0 {
        return sc;
    }
    if q == 1 {
        return vec2<f64>(sc.y, -sc.x);
    }
    if q == 2 {
        return -sc;
    }
    return vec2<f64>(-sc.y, sc.x);
}

fn sin_f64(x: f64) -> f64 {
    if !is_finite(x) {
        return f64(sin(f32(x)));
    }
    return sin_cos(x).x;
}

fn cos_f64(x: f64) -> f64 {
    if !is_finite(x) {
        return f64(cos(f32(x)));
    }
    return sin_cos(x).y;
}
";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn widen_renames_whole_identifiers_only() {
        let src = "fn f(x: f32) -> f32 {\n    var a = 0.0;\n    let b = -1e-6;\n    var n = 0;\n    let c = log2(x) + exp(1e-3) * x.log2_k + f32(2u) + select(0.0f, 1e-3f, n == 0xff);\n    return a;\n}\n";
        let out = widen(src);
        let body = out.strip_suffix(F64_MATH).expect("the f64 functions last");
        assert_eq!(
            body,
            "fn f(x: f64) -> f64 {\n    var a: f64 = 0.0;\n    let b: f64 = -1e-6;\n    var n = 0;\n    let c = log2_f64(x) + exp_f64(1e-3) * x.log2_k + f64(2u) + select(0.0lf, 1e-3lf, n == 0xff);\n    return a;\n}\n"
        );
    }

    #[test]
    fn resolution_constants_are_declared_in_either_build() {
        for p in [Precision::F32, Precision::F64] {
            let s = prelude(p);
            for r in &RESOLUTION {
                assert_eq!(s.matches(&format!("const {}: f32 = ", r.name)).count(), 1, "{}", r.name);
            }
        }
        assert!(prelude(Precision::F64).contains("const ROOT_TOL: f32 = 1e-13;"));
        assert!(prelude(Precision::F32).contains("const ROOT_TOL: f32 = 1e-6;"));
    }
}
