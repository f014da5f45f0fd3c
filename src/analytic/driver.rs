//! Step loops around the steppers of `solver::ode` for the dimensionless systems of this module:
//! adaptive Dormand-Prince 5(4) and fixed-step RK4, each handing every accepted step (with its
//! interpolant) to an observer that locates events and may stop the run. No new integrator:
//! the stages, error norm, step factor and dense output are those of `solver::ode`.

use crate::solver::ode::{Dense, OdeSystem, dopri5_step, error_norm, find_root, rk4_step, step_factor};

/// One accepted step, as seen by an observer.
pub struct StepView<'a, const N: usize> {
    /// State at the start of the step.
    pub y0: &'a [f64; N],
    /// State at the end of the step.
    pub y1: &'a [f64; N],
    /// Interpolant over the step (time `dense.t0 + s dense.h`, `s` in [0, 1]).
    pub dense: &'a Dense<N>,
}

impl<const N: usize> StepView<'_, N> {
    /// Locate the first crossing of `g` from `> 0` to `<= 0` inside the step, if any:
    /// returns the time and the interpolated state there (Illinois search `find_root`).
    pub fn falling_root(&self, g: impl Fn(&[f64; N]) -> f64) -> Option<(f64, [f64; N])> {
        let (g0, g1) = (g(self.y0), g(self.y1));
        if !(g0 > 0.0 && g1 <= 0.0) {
            return None;
        }
        let s = if g1 == 0.0 { 1.0 } else { find_root(|s| g(&self.dense.eval(s)), g0, g1) };
        Some((self.dense.t0 + s * self.dense.h, self.dense.eval(s)))
    }

    /// Time at the end of the step.
    pub fn t1(&self) -> f64 {
        self.dense.t0 + self.dense.h
    }
}

/// Counts from one run.
#[derive(Clone, Copy, Debug, Default)]
pub struct RunStats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps (adaptive only).
    pub rejected: usize,
    /// Whether the observer stopped the run (otherwise `t_end` or the step limit did).
    pub stopped: bool,
    /// Time reached.
    pub t: f64,
}

/// Adaptive Dormand-Prince from `(t0, y0)` with first step `h0`, tolerances `rtol`/`atol`, up to
/// `t_end` or `max_steps` accepted steps; `observe` returns `true` to stop.
#[allow(clippy::too_many_arguments)]
pub fn run_dopri5<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    t0: f64,
    y0: [f64; N],
    h0: f64,
    rtol: f64,
    atol: [f64; N],
    t_end: f64,
    max_steps: usize,
    mut observe: impl FnMut(&StepView<N>) -> bool,
) -> RunStats {
    let (mut t, mut y, mut h) = (t0, y0, h0);
    let mut k = sys.rhs(t, &y);
    let mut stats = RunStats::default();
    let mut last_rejected = false;
    while t < t_end && stats.accepted < max_steps {
        h = h.min(t_end - t);
        let st = dopri5_step(sys, t, &y, &k, h);
        let err = error_norm(&st.err, &y, &st.y, rtol, &atol);
        if err.is_nan() || err > 1.0 {
            stats.rejected += 1;
            let f = if err.is_finite() { step_factor(err).min(1.0) } else { 0.2 };
            h *= f;
            last_rejected = true;
            assert!(h > 1e-300, "step size underflow at t = {t}");
            continue;
        }
        stats.accepted += 1;
        let view = StepView { y0: &y, y1: &st.y, dense: &st.dense };
        let stop = observe(&view);
        t += h;
        y = st.y;
        k = st.f_end;
        if stop {
            stats.stopped = true;
            break;
        }
        let f = step_factor(err);
        h *= if last_rejected { f.min(1.0) } else { f };
        last_rejected = false;
    }
    stats.t = t;
    stats
}

/// Fixed-step classical RK4 from `(t0, y0)` with step `h` up to `t_end` (a whole number of
/// steps, the last one possibly past it), with the cubic Hermite interpolant for events.
pub fn run_rk4<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    t0: f64,
    y0: [f64; N],
    h: f64,
    t_end: f64,
    mut observe: impl FnMut(&StepView<N>) -> bool,
) -> RunStats {
    let (mut y, mut k) = (y0, sys.rhs(t0, &y0));
    let mut stats = RunStats { t: t0, ..RunStats::default() };
    let n = ((t_end - t0) / h).ceil() as usize;
    for i in 0..n {
        let t = t0 + i as f64 * h;
        let y1 = rk4_step(sys, t, &y, &k, h);
        let k1 = sys.rhs(t + h, &y1);
        let dense = Dense::hermite(t, h, &y, &k, &y1, &k1);
        stats.accepted += 1;
        let stop = observe(&StepView { y0: &y, y1: &y1, dense: &dense });
        y = y1;
        k = k1;
        stats.t = t + h;
        if stop {
            stats.stopped = true;
            break;
        }
    }
    stats
}
