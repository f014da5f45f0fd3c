//! Vertical tire force against deflection: NACA 1154 power-law regimes or linear segments with
//! bottoming and hysteresis, or a table. NACA Report 1154, Fig. 3.

use super::Real;

use super::params::{MAX_TIRE_SEGMENTS, TireHysteresis, TireLaw, TireParams, TireSegment};

/// A force k e^e, kept as its coefficient k and exponent e with its logarithm ln k + e: the
/// tire's terms (segments, the steep regime) are compared by their logarithms and only the one
/// that gives the force is raised, one exponential rather than a power per term (a power costs
/// about three times a logarithm or an exponential; the terms took a third of an evaluation's
/// time). The shader's `TireTerm`.
#[derive(Clone, Copy, Debug)]
struct Term {
    coefficient: Real,
    exponent: Real,
    ln_force: Real,
}

impl Term {
    /// No force: below every other.
    const NONE: Term = Term { coefficient: 0.0, exponent: 0.0, ln_force: Real::NEG_INFINITY };

    fn force_n(self) -> Real {
        self.coefficient * self.exponent.exp()
    }
}

/// Force of one segment, k (z - z0)^r above z0, else none, as a term, given `ln_z` = ln z_m: the
/// segments from zero deflection share it, one logarithm per evaluation. A linear segment is
/// r = 1.
fn segment_term(seg: &TireSegment, z_m: Real, ln_z: Real) -> Term {
    let x = z_m - seg.z0_m;
    if x <= 0.0 {
        return Term::NONE;
    }
    let ln_x = if seg.z0_m == 0.0 { ln_z } else { x.ln() };
    let e = seg.r * ln_x;
    Term { coefficient: seg.k, exponent: e, ln_force: seg.ln_k + e }
}

/// Force on the loading (virgin) curve at deflection `z_m`. NACA Report 1154 eq. (5) [RECON-HIGH].
pub fn loading_force_n(law: &TireLaw, z_m: Real) -> Real {
    if z_m <= 0.0 {
        return 0.0;
    }
    loading_force_ln(law, z_m, z_m.ln())
}

/// The loading segment in force at `z_m`: the last whose break lies at or below it.
fn segment_at(len: usize, breaks_m: &[Real; MAX_TIRE_SEGMENTS], z_m: Real) -> usize {
    let mut i = 0;
    while i + 1 < len && z_m >= breaks_m[i + 1] {
        i += 1;
    }
    i
}

/// `loading_force_n` at `z_m > 0` with ln z_m given.
fn loading_force_ln(law: &TireLaw, z_m: Real, ln_z: Real) -> Real {
    match law {
        TireLaw::Segments { len, loading, breaks_m, .. } => {
            segment_term(&loading[segment_at(*len, breaks_m, z_m)], z_m, ln_z).force_n()
        }
        TireLaw::Table { len, deflection_m, force_n } => {
            let n = *len;
            let mut i = 1;
            while i + 1 < n && z_m > deflection_m[i] {
                i += 1;
            }
            // Linear between points; the last segment is extended beyond the table.
            let f = (z_m - deflection_m[i - 1]) / (deflection_m[i] - deflection_m[i - 1]);
            force_n[i - 1] + f * (force_n[i] - force_n[i - 1])
        }
    }
}

/// The hysteresis memory: the largest deflection reached so far and its loading-curve force,
/// kept with their logarithms for `tire_force_n`'s comparisons.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TireMemory {
    /// Largest deflection so far, m (0 before any).
    pub deflection_m: Real,
    /// Loading-curve force there, N.
    pub force_n: Real,
    /// ln of the deflection.
    pub ln_deflection: Real,
    /// ln of the force.
    pub ln_force: Real,
}

impl TireMemory {
    /// No deflection yet (its logarithms are unread: every deflection is at or beyond it).
    pub const NONE: TireMemory = TireMemory { deflection_m: 0.0, force_n: 0.0, ln_deflection: 0.0, ln_force: 0.0 };

    /// The memory of a largest deflection `x_m > 0`.
    pub fn at(law: &TireLaw, x_m: Real) -> Self {
        let force_n = loading_force_n(law, x_m);
        TireMemory { deflection_m: x_m, force_n, ln_deflection: x_m.ln(), ln_force: force_n.ln() }
    }
}

/// The steep first unloading regime through the largest deflection, F_max (z/x_max)^r3, as a
/// term, given `ln_z` = ln z_m.
fn steep_term(h: &TireHysteresis, ln_z: Real, mem: &TireMemory) -> Term {
    let e = h.first_unloading_exponent * (ln_z - mem.ln_deflection);
    Term { coefficient: mem.force_n, exponent: e, ln_force: mem.ln_force + e }
}

/// Vertical ground force at deflection `z_m`, with the memory `mem` of the largest deflection
/// (the loading curve at and beyond it, where the memory is unread).
///
/// Below the largest deflection x_max a hysteretic tire follows its unloading curve, a rule
/// rebuilt from NACA Report 1154's regimes: F = min(F_load, max(F_max (z/x_max)^r3, unloading regimes)).
/// The curve is continuous and increasing in z, so a tire that reloads retraces it up to the
/// loading curve. The terms are compared by their logarithms, ln k + r ln(z - z0), and only the
/// one that gives the force is raised to its power (`Term`).
pub fn tire_force_n(tire: &TireParams, z_m: Real, mem: &TireMemory) -> Real {
    if z_m <= 0.0 {
        return 0.0;
    }
    let ln_z = z_m.ln();
    let TireLaw::Segments { len, loading, breaks_m, hysteresis: Some(h) } = &tire.law else {
        return loading_force_ln(&tire.law, z_m, ln_z);
    };
    let load = segment_term(&loading[segment_at(*len, breaks_m, z_m)], z_m, ln_z);
    if z_m >= mem.deflection_m {
        return load.force_n();
    }
    // The unloading term with the largest logarithm (the steep regime first), then the smaller
    // of it and the loading curve.
    let unload = h.unloading[..h.len]
        .iter()
        .map(|seg| segment_term(seg, z_m, ln_z))
        .fold(steep_term(h, ln_z, mem), |u, seg| if seg.ln_force > u.ln_force { seg } else { u });
    if unload.ln_force < load.ln_force { unload } else { load }.force_n()
}

/// Whether the tire unloads along its own hysteresis curve.
pub fn is_hysteretic(tire: &TireParams) -> bool {
    matches!(tire.law, TireLaw::Segments { hysteresis: Some(_), .. })
}

/// Deflections where the loading law has a kink, which the solver treats as events: where the
/// first segment's force starts (a dead zone, as Theisen's tire) and each regime break.
pub fn kinks_m(tire: &TireParams) -> [Option<Real>; MAX_TIRE_SEGMENTS] {
    let mut k = [None; MAX_TIRE_SEGMENTS];
    if let TireLaw::Segments { len, loading, breaks_m, .. } = &tire.law {
        if loading[0].z0_m > 0.0 {
            k[0] = Some(loading[0].z0_m);
        }
        for i in 1..*len {
            k[i] = Some(breaks_m[i]);
        }
    }
    k
}
