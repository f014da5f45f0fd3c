//! Peak location inside steps. Each metric keeps its best value and a window of its last three
//! samples; when the middle sample is a local maximum, a parabola through the three estimates
//! the true peak between samples, and the driver refines it with one more evaluation at the
//! vertex (dense output). Sampling only at accepted steps was found to be off by about 1e-3.

use super::Real;

use super::G;
use super::model::forces::Forces;

/// Declares the tracked metrics once, in index order: the indices (`metric`, and the shader's
/// `METRIC_*` from `metric::NAMED`), `N_METRICS`, the sample of the metrics that are values of
/// `Forces` in Rust (`forces_sample`) and in WGSL (`FORCES_SAMPLE_WGSL`, the same expression
/// tokens), and `Peaks`, the outcome's named peaks and their times.
///
/// A row `NAME = sample => field [at time_field][, at least floor];` is a metric sampled from the
/// forces `f` (the expression is valid Rust and WGSL); `field` is the `Peaks` field of its largest
/// value, `time_field` that of when, and `floor` a least reported value. A row of `set_by_driver`
/// is sampled by the driver from what it alone knows (`solver::landing::metric_values` and its
/// mirror). The `optional` rows come last: the shader tracks them only for gears with the
/// optional states (`metric::FIRST_OPTIONAL`).
macro_rules! tracked_metrics {
    (
        sampled($f:ident) {
            $($(#[$sdoc:meta])* $sname:ident = $se:expr => $sfield:ident $(at $stime:ident)? $(, at least $slo:expr)?;)*
        }
        set_by_driver {
            $($(#[$ddoc:meta])* $dname:ident $(=> $dfield:ident)?;)*
        }
        optional {
            $($(#[$odoc:meta])* $oname:ident = $oe:expr => $ofield:ident;)*
        }
    ) => {
        /// Indices of the tracked metrics.
        pub mod metric {
            #[allow(non_camel_case_types, clippy::upper_case_acronyms)]
            enum Position { $($sname,)* $($dname,)* $($oname,)* }
            $($(#[$sdoc])* pub const $sname: usize = Position::$sname as usize;)*
            $($(#[$ddoc])* pub const $dname: usize = Position::$dname as usize;)*
            $($(#[$odoc])* pub const $oname: usize = Position::$oname as usize;)*

            /// The first metric tracked only for gears with the optional states.
            pub const FIRST_OPTIONAL: usize = [$(stringify!($sname),)* $(stringify!($dname),)*].len();

            /// Every index with its name, in index order (the shader's constants).
            pub const NAMED: &[(&str, usize)] =
                &[$((stringify!($sname), $sname),)* $((stringify!($dname), $dname),)* $((stringify!($oname), $oname),)*];
        }

        /// Number of tracked metrics.
        pub const N_METRICS: usize = metric::NAMED.len();

        /// The tracked metrics that are values of the forces, at one sample (0 for the others,
        /// which the driver sets).
        pub fn forces_sample($f: &Forces) -> [Real; N_METRICS] {
            let mut m = [0.0; N_METRICS];
            $(m[metric::$sname] = $se;)*
            $(m[metric::$oname] = $oe;)*
            m
        }

        /// `forces_sample` in WGSL, from the same expressions.
        pub const FORCES_SAMPLE_WGSL: &str = concat!(
            "// mirrors solver::peaks::forces_sample\n",
            "fn forces_sample(", stringify!($f), ": Forces) -> Metrics {\n",
            "    var m = Metrics();\n",
            $("    m[METRIC_", stringify!($sname), "] = ", stringify!($se), ";\n",)*
            $("    m[METRIC_", stringify!($oname), "] = ", stringify!($oe), ";\n",)*
            "    return m;\n",
            "}\n",
        );

        /// The largest value of each tracked metric of a case, and when it was reached.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Peaks {
            $(
                #[doc = "Largest value of:"]
                $(#[$sdoc])*
                pub $sfield: Real,
                $(
                    #[doc = concat!("When `", stringify!($sfield), "` was reached, s.")]
                    pub $stime: Real,
                )?
            )*
            $($(
                #[doc = concat!("Largest value of `metric::", stringify!($dname), "`.")]
                pub $dfield: Real,
            )?)*
            $(
                #[doc = "Largest value of:"]
                $(#[$odoc])*
                pub $ofield: Real,
            )*
        }

        impl Peaks {
            /// The peaks of the best values `best` reached at times `best_t`.
            pub fn from_tracked(best: &[Real; N_METRICS], best_t: &[Real; N_METRICS]) -> Peaks {
                Peaks {
                    $(
                        $sfield: best[metric::$sname] $(.max($slo))?,
                        $($stime: best_t[metric::$sname],)?
                    )*
                    $($($dfield: best[metric::$dname],)?)*
                    $($ofield: best[metric::$oname],)*
                }
            }
        }
    };
}

tracked_metrics! {
    sampled(f) {
        /// Vertical ground force, N.
        GROUND_FORCE = f.ground_force_n => peak_ground_force_n at time_peak_ground_force_s;
        /// Axial strut force, N.
        STRUT_FORCE = f.strut_force_n => peak_strut_force_n at time_peak_strut_force_s;
        /// Upward acceleration of the upper mass, g.
        UPPER_ACCEL = -f.a1_mps2 / G => peak_upper_accel_g at time_peak_upper_accel_s;
        /// Upward acceleration of the lower mass, g.
        LOWER_ACCEL = -f.a2_mps2 / G => peak_lower_accel_g at time_peak_lower_accel_s;
        /// Stroke, m.
        STROKE = f.stroke_m => max_stroke_m at time_max_stroke_s, at least 0.0;
        /// Tire deflection, m.
        TIRE_DEFLECTION = f.tire_deflection_m => max_tire_deflection_m;
        /// Compression velocity of the strut, m/s.
        STROKE_RATE = f.stroke_rate_mps => max_stroke_rate_mps, at least 0.0;
        /// Drag (spin-up) load, N.
        DRAG_FORCE = f.drag_force_n => peak_drag_force_n;
        /// Gauge pressure of the dynamic chamber, Pa.
        DYNAMIC_PRESSURE = f.dynamic_pressure_pa => max_dynamic_pressure_pa at time_max_dynamic_pressure_s;
    }
    set_by_driver {
        /// Downward displacement of the upper mass, m.
        UPPER_DISPLACEMENT => max_upper_displacement_m;
        /// Ground force over its value at the start of the bump crossing under way, N (0 off a bump).
        CROSSING_INCREMENT;
        /// Strut force over its value at the start of the bump crossing under way, N (0 off a bump).
        CROSSING_STRUT_INCREMENT;
        /// Dynamic-chamber pressure over its value at the start of the crossing under way, Pa.
        CROSSING_PRESSURE_RISE;
    }
    optional {
        /// Forward load of the gear after spin-up (spring-back), N; 0 without compliance.
        SPRING_BACK_FORCE = f.spring_back_force_n => peak_spring_back_force_n;
        /// Wing force, N: the bending force with a wing mode, else -m1 z1''.
        WING_FORCE = f.wing_force_n => peak_wing_force_n;
        /// Lift of the band-pass valve's plunger, m; 0 without a valve.
        VALVE_LIFT = f.valve_lift_m => max_valve_lift_m;
    }
}

/// Best value and a three-sample window of each metric (every metric is sampled at the same
/// times: one window of times).
#[derive(Clone, Debug)]
pub struct PeakTracker {
    /// Largest value of each metric so far.
    pub best: [Real; N_METRICS],
    /// Time of each largest value, s.
    pub best_t: [Real; N_METRICS],
    win_t: [Real; 3],
    win_v: [[Real; 3]; N_METRICS],
    count: usize,
}

/// Vertex of the parabola through three points, if it opens downward; clamped to their span.
pub fn parabola_vertex(t: [Real; 3], v: [Real; 3]) -> Option<(Real, Real)> {
    let (h1, h2) = (t[1] - t[0], t[2] - t[1]);
    if h1 <= 0.0 || h2 <= 0.0 {
        return None;
    }
    let d1 = (v[1] - v[0]) / h1;
    let d2 = (v[2] - v[1]) / h2;
    let a = (d2 - d1) / (t[2] - t[0]);
    if a >= 0.0 {
        return None;
    }
    // v(t) = v0 + d1 (t - t0) + a (t - t0)(t - t1); v'(t*) = 0.
    let ts = (0.5 * (t[0] + t[1]) - d1 / (2.0 * a)).clamp(t[0], t[2]);
    Some((ts, v[0] + d1 * (ts - t[0]) + a * (ts - t[0]) * (ts - t[1])))
}

impl Default for PeakTracker {
    fn default() -> Self {
        PeakTracker {
            best: [Real::NEG_INFINITY; N_METRICS],
            best_t: [0.0; N_METRICS],
            win_t: [0.0; 3],
            win_v: [[0.0; 3]; N_METRICS],
            count: 0,
        }
    }
}

impl PeakTracker {
    /// Add a sample at time `t`. Returns, per metric, the time at which a refining evaluation
    /// is wanted (a parabola vertex that would beat the best value so far).
    pub fn push(&mut self, t: Real, values: &[Real; N_METRICS]) -> [Option<Real>; N_METRICS] {
        let mut want = [None; N_METRICS];
        self.count += 1;
        // The windows move by one (written out: `rotate_left` on three elements calls memmove).
        let wt = &mut self.win_t;
        *wt = [wt[1], wt[2], t];
        let wt = *wt;
        for j in 0..N_METRICS {
            let v = values[j];
            if v > self.best[j] {
                self.best[j] = v;
                self.best_t[j] = t;
            }
            let wv = &mut self.win_v[j];
            *wv = [wv[1], wv[2], v];
            if self.count >= 3 && wv[1] >= wv[0] && wv[1] >= wv[2] && (wv[1] > wv[0] || wv[1] > wv[2]) {
                if let Some((ts, vs)) = parabola_vertex(wt, *wv) {
                    if vs > self.best[j] && ts != wt[1] {
                        want[j] = Some(ts);
                    }
                }
            }
        }
        want
    }

    /// Use a refining sample `v` at `t` for metric `j`: the parabola through it and its two
    /// nearest window neighbours gives the final estimate.
    pub fn refine(&mut self, j: usize, t: Real, v: Real) {
        if v > self.best[j] {
            self.best[j] = v;
            self.best_t[j] = t;
        }
        let (wt, wv) = (self.win_t, self.win_v[j]);
        // The refining point lies in one of the two intervals of the window.
        let pts =
            if t < wt[1] { ([wt[0], t, wt[1]], [wv[0], v, wv[1]]) } else { ([wt[1], t, wt[2]], [wv[1], v, wv[2]]) };
        let (pt, pv) = if v >= pts.1[0] && v >= pts.1[2] {
            pts
        } else if t < wt[1] {
            ([t, wt[1], wt[2]], [v, wv[1], wv[2]])
        } else {
            ([wt[0], wt[1], t], [wv[0], wv[1], v])
        };
        if let Some((ts, vs)) = parabola_vertex(pt, pv) {
            if vs > self.best[j] {
                self.best[j] = vs;
                self.best_t[j] = ts;
            }
        }
    }

    /// Forget the windows at a discontinuity of the accelerations (phase change, spin-up): a
    /// parabola must not span it.
    pub fn break_segment(&mut self) {
        self.count = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vertex_of_exact_parabola() {
        let f = |t: f64| 3.0 - 2.0 * (t - 0.37) * (t - 0.37);
        let (ts, vs) = parabola_vertex([0.0, 0.5, 1.0], [f(0.0), f(0.5), f(1.0)]).unwrap();
        assert!((ts - 0.37).abs() < 1e-12 && (vs - 3.0).abs() < 1e-12);
    }

    /// A sine sampled coarsely: push + refine recovers its peak far better than the samples.
    #[test]
    fn refined_peak_of_sine() {
        let mut p = PeakTracker::default();
        let f = |t: f64| (t * 1.3).sin();
        let mut t = 0.0;
        while t < 3.0 {
            let want = p.push(t, &[f(t); N_METRICS]);
            if let Some(tr) = want[0] {
                p.refine(0, tr, f(tr));
            }
            t += 0.15;
        }
        assert!((p.best[0] - 1.0).abs() < 1e-6, "{}", p.best[0]);
        assert!((p.best_t[0] - std::f64::consts::FRAC_PI_2 / 1.3).abs() < 2e-3);
    }
}
