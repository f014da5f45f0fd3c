// Peak location inside steps: mirrors src/solver/peaks.rs. Metric indices (METRIC_*) are
// generated from Rust.

// mirrors solver::peaks::PeakTracker
struct PeakTracker {
    best: array<f32, N_METRICS>,
    best_t: array<f32, N_METRICS>,
    win_t: array<f32, 3>,
    win_v: array<array<f32, 3>, N_METRICS>,
    count: u32,
}

alias Metrics = array<f32, N_METRICS>;

// mirrors solver::peaks::parabola_vertex's Option<(f64, f64)>
struct Vertex {
    found: u32,
    t: f32,
    v: f32,
}

// mirrors solver::peaks::parabola_vertex
fn parabola_vertex(t: array<f32, 3>, v: array<f32, 3>) -> Vertex {
    let h1 = t[1] - t[0];
    let h2 = t[2] - t[1];
    if h1 <= 0.0 || h2 <= 0.0 {
        return Vertex(0u, 0.0, 0.0);
    }
    let d1 = (v[1] - v[0]) / h1;
    let d2 = (v[2] - v[1]) / h2;
    let a = (d2 - d1) / (t[2] - t[0]);
    if a >= 0.0 {
        return Vertex(0u, 0.0, 0.0);
    }
    let ts = clamp(0.5 * (t[0] + t[1]) - d1 / (2.0 * a), t[0], t[2]);
    return Vertex(1u, ts, v[0] + d1 * (ts - t[0]) + a * (ts - t[0]) * (ts - t[1]));
}

// mirrors solver::peaks::PeakTracker::default (f32's most negative number for -infinity)
fn peaks_new() -> PeakTracker {
    var p = PeakTracker();
    for (var j = 0u; j < N_METRICS; j++) {
        p.best[j] = -3.4028235e38;
    }
    return p;
}

// The metric loop of `peaks_push` runs as two loops of fixed trip count: the metrics below
// METRIC_FIRST_OPTIONAL, and the airframe ones (spring-back, wing force), only for a gear with
// the optional states, so that a build without them leaves their code out.

// The body of PeakTracker::push for metric j (the window of times already moved): its wanted
// refinement time, or -1.
fn peaks_push_metric(p: ptr<private, PeakTracker>, j: u32, t: f32, v: f32) -> f32 {
    var want = -1.0;
    if v > p.best[j] {
        p.best[j] = v;
        p.best_t[j] = t;
    }
    p.win_v[j][0] = p.win_v[j][1];
    p.win_v[j][1] = p.win_v[j][2];
    p.win_v[j][2] = v;
    let wv = p.win_v[j];
    let wt = p.win_t;
    if p.count >= 3u && wv[1] >= wv[0] && wv[1] >= wv[2] && (wv[1] > wv[0] || wv[1] > wv[2]) {
        let vx = parabola_vertex(wt, wv);
        if vx.found != 0u && vx.v > p.best[j] && vx.t != wt[1] {
            want = vx.t;
        }
    }
    return want;
}

// mirrors solver::peaks::PeakTracker::push: the wanted refinement time of each metric, or a
// negative number for none (times are never negative).
fn peaks_push(p: ptr<private, PeakTracker>, t: f32, values: Metrics) -> Metrics {
    var want = Metrics();
    p.count += 1u;
    p.win_t[0] = p.win_t[1];
    p.win_t[1] = p.win_t[2];
    p.win_t[2] = t;
    for (var j = 0u; j < METRIC_FIRST_OPTIONAL; j++) {
        want[j] = peaks_push_metric(p, j, t, values[j]);
    }
    // The spring-back and wing-force metrics are tracked only for a gear with the optional
    // states (see solver::landing::simulate): the others' per-step loop passes stay as they were.
    if has_optional_states() {
        for (var j = METRIC_FIRST_OPTIONAL; j < N_METRICS; j++) {
            want[j] = peaks_push_metric(p, j, t, values[j]);
        }
    } else {
        for (var j = METRIC_FIRST_OPTIONAL; j < N_METRICS; j++) {
            want[j] = -1.0;
        }
    }
    return want;
}

// mirrors solver::peaks::PeakTracker::refine, with metric j's window `wt`, `wv` as its sample
// left it (see run_evaluations: the middle sample's is no longer the tracker's). `j` may differ between lanes, so metric j's best value is read and
// written by comparing it with each metric (src/gpu/unroll.rs writes those loops out): an array
// indexed by it would be read lane by lane.
fn peaks_refine(p: ptr<private, PeakTracker>, j: u32, t: f32, v: f32, wt: array<f32, 3>, wv: array<f32, 3>) {
    var best = 0.0;
    var best_t = 0.0;
    for (var m = 0u; m < N_METRICS; m++) {
        if m == j {
            best = p.best[m];
            best_t = p.best_t[m];
        }
    }
    if v > best {
        best = v;
        best_t = t;
    }
    // The refining point lies in one of the two intervals of the window.
    var pts_t = array<f32, 3>(wt[1], t, wt[2]);
    var pts_v = array<f32, 3>(wv[1], v, wv[2]);
    if t < wt[1] {
        pts_t = array<f32, 3>(wt[0], t, wt[1]);
        pts_v = array<f32, 3>(wv[0], v, wv[1]);
    }
    var pt = pts_t;
    var pv = pts_v;
    if !(v >= pts_v[0] && v >= pts_v[2]) {
        if t < wt[1] {
            pt = array<f32, 3>(t, wt[1], wt[2]);
            pv = array<f32, 3>(v, wv[1], wv[2]);
        } else {
            pt = array<f32, 3>(wt[0], wt[1], t);
            pv = array<f32, 3>(wv[0], wv[1], v);
        }
    }
    let vx = parabola_vertex(pt, pv);
    if vx.found != 0u && vx.v > best {
        best = vx.v;
        best_t = vx.t;
    }
    for (var m = 0u; m < N_METRICS; m++) {
        if m == j {
            p.best[m] = best;
            p.best_t[m] = best_t;
        }
    }
}

// mirrors solver::peaks::PeakTracker::break_segment
fn peaks_break_segment(p: ptr<private, PeakTracker>) {
    p.count = 0u;
}
