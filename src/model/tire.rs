//! Vertical tire force against deflection: NACA 1154 power-law regimes or linear segments with
//! bottoming and hysteresis, or a table. Seed 000 §1.4.

use super::params::{MAX_TIRE_SEGMENTS, TireLaw, TireParams, TireSegment};

/// Force of one segment, k (z - z0)^r above z0, else 0, given `ln_z` = ln z_m. A segment from
/// zero deflection takes its power as exp(r ln z), so that the segments of one evaluation share
/// one logarithm: a power costs about three times a logarithm or an exponential.
pub fn segment_force_n(seg: &TireSegment, z_m: f64, ln_z: f64) -> f64 {
    let x = z_m - seg.z0_m;
    if x <= 0.0 {
        0.0
    } else if seg.r == 1.0 {
        seg.k * x
    } else if seg.z0_m == 0.0 {
        seg.k * (seg.r * ln_z).exp()
    } else {
        seg.k * x.powf(seg.r)
    }
}

/// Force on the loading (virgin) curve at deflection `z_m`. Seed 000 eq. (5) [RECON-HIGH].
pub fn loading_force_n(law: &TireLaw, z_m: f64) -> f64 {
    if z_m <= 0.0 {
        return 0.0;
    }
    loading_force_ln(law, z_m, z_m.ln())
}

/// `loading_force_n` at `z_m > 0` with ln z_m given.
fn loading_force_ln(law: &TireLaw, z_m: f64, ln_z: f64) -> f64 {
    match law {
        TireLaw::Segments { len, loading, breaks_m, .. } => {
            let mut i = 0;
            while i + 1 < *len && z_m >= breaks_m[i + 1] {
                i += 1;
            }
            segment_force_n(&loading[i], z_m, ln_z)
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

/// Vertical ground force at deflection `z_m` when the largest deflection so far is `x_max_m`,
/// whose loading force is `f_max_n` (`loading_force_n(&tire.law, x_max_m)`; unread when
/// `z_m >= x_max_m`, where the tire is on its loading curve).
///
/// Below `x_max_m` a hysteretic tire follows its unloading curve, the digest author's rule
/// (seed 000 §4.4): F = min(F_load, max(F_max (z/x_max)^r3, unloading regimes)). The curve is
/// continuous and increasing in z, so a tire that reloads retraces it up to the loading curve.
pub fn tire_force_n(tire: &TireParams, z_m: f64, x_max_m: f64, f_max_n: f64) -> f64 {
    if z_m <= 0.0 {
        return 0.0;
    }
    let ln_z = z_m.ln();
    let f_load = loading_force_ln(&tire.law, z_m, ln_z);
    if z_m >= x_max_m {
        return f_load;
    }
    let TireLaw::Segments { hysteresis: Some(h), .. } = &tire.law else {
        return f_load;
    };
    let mut f_unload = f_max_n * (h.first_unloading_exponent * (z_m / x_max_m).ln()).exp();
    for seg in &h.unloading[..h.len] {
        f_unload = f_unload.max(segment_force_n(seg, z_m, ln_z));
    }
    f_load.min(f_unload)
}

/// Whether the tire unloads along its own hysteresis curve.
pub fn is_hysteretic(tire: &TireParams) -> bool {
    matches!(tire.law, TireLaw::Segments { hysteresis: Some(_), .. })
}

/// Deflections where the loading law has a kink, which the solver treats as events: where the
/// first segment's force starts (a dead zone, as Theisen's tire) and each regime break.
pub fn kinks_m(tire: &TireParams) -> [Option<f64>; MAX_TIRE_SEGMENTS] {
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
