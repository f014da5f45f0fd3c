// Turning points of a force for fatigue counting: mirrors src/solver/turning.rs. The buffer is
// written only when a point is appended (at a reversal), from one place.

// mirrors solver::turning::TurningRecorder, with its TurningPoints (`points`, `len`,
// `truncated`) inline
struct TurningRecorder {
    points: array<f32, MAX_TURNING_POINTS>,
    len: u32,
    truncated: u32,
    gate: f32,
    candidate: f32,
    direction: f32,
}

// mirrors solver::turning::TurningRecorder::new
fn turning_new(gate: f32) -> TurningRecorder {
    var r = TurningRecorder();
    r.gate = gate;
    return r;
}

// mirrors solver::turning::TurningPoints::push
fn turning_push(r: ptr<private, TurningRecorder>, v: f32) {
    if r.len < MAX_TURNING_POINTS {
        r.points[r.len] = v;
        r.len += 1u;
    } else {
        r.truncated = 1u;
    }
}

// mirrors solver::turning::TurningRecorder::sample
fn turning_sample(r: ptr<private, TurningRecorder>, v: f32) {
    var push = false;
    var point = 0.0;
    if r.len == 0u {
        push = true;
        point = v;
        r.candidate = v;
    } else if r.direction == 0.0 {
        let first = r.points[0];
        if abs(v - first) >= r.gate {
            r.direction = select(-1.0f, 1.0f, v > first);
            r.candidate = v;
        }
    } else if (v - r.candidate) * r.direction > 0.0 {
        r.candidate = v;
    } else if (r.candidate - v) * r.direction >= r.gate {
        push = true;
        point = r.candidate;
        r.direction = -r.direction;
        r.candidate = v;
    }
    if push {
        turning_push(r, point);
    }
}

// mirrors solver::turning::TurningRecorder::finish
fn turning_finish(r: ptr<private, TurningRecorder>) {
    if r.direction != 0.0 {
        turning_push(r, r.candidate);
    }
}
