// The ground under the tire: mirrors src/model/ground.rs function by function. The profile is
// the invocation's private `gear.ground` (landing.wgsl). Loops run to their counts: lavapipe
// counts every pass against its budget, and the evaluations between bumps (`Discrete::on_bump`)
// and on flat ground take none.
//
// A build with the band-pass valve (HAS_BAND_PASS) loops over the bumps, the springs and a
// contour's points a fixed number of times instead (written out by src/gpu/unroll.rs, beyond the
// counts masked off): a band-pass case takes some ten times the steps of another, most of them
// while the valve works on the bump, and its loops' passes took it past lavapipe's budget of
// 65,535 (at about 600 of its 2,600 steps). A pass beyond the count is a branch that no lane
// takes, which lavapipe skips.

// mirrors model::ground::GroundParams::is_flat
fn has_flat_ground(v_mps: f32) -> bool {
    return (gear.ground.bump_len == 0u && gear.ground.wave_len == 0u) || v_mps <= 0.0;
}

// mirrors model::ground::GroundParams::has_platform
fn has_platform() -> bool {
    return gear.ground.platform_half_amplitude_m != 0.0;
}

// mirrors model::ground::platform_m: (elevation, rate)
fn platform_m(t_s: f32) -> vec2<f32> {
    if !HAS_GROUND_PROFILE || !has_platform() {
        return vec2<f32>(0.0, 0.0);
    }
    let w = 2.0 * PI * gear.ground.platform_frequency_hz;
    let a = gear.ground.platform_half_amplitude_m;
    return vec2<f32>(a * sin(w * t_s), a * w * cos(w * t_s));
}

// `has_flat_ground`, known at compile time in a build without the ground profile: every ground
// is flat there (simulate_cases hands back a case whose ground is not), and the compiler leaves
// the profile's code out.
fn ground_is_flat(v_mps: f32) -> bool {
    return !HAS_GROUND_PROFILE || has_flat_ground(v_mps);
}

// mirrors model::ground::contour_m for bump k: (elevation, slope)
fn contour_m(k: u32, u_m: f32) -> vec2<f32> {
    let length = gear.ground.bump_length_m[k];
    let height = gear.ground.bump_height_m[k];
    if u_m <= 0.0 || u_m >= length {
        return vec2<f32>(0.0, 0.0);
    }
    if gear.ground.shape == GROUND_SHAPE_ENVELOPE {
        let r = 0.5 * height;
        let big_r = length * length / (8.0 * height);
        let w = u_m - 0.5 * length;
        let root = sqrt((big_r + r) * (big_r + r) - w * w);
        // r - R + root without the cancellation.
        return vec2<f32>((4.0 * big_r * r - w * w) / (root + big_r - r), -w / root);
    }
    if gear.ground.shape == GROUND_SHAPE_COSINE {
        let kw = 2.0 * PI / length;
        return vec2<f32>(0.5 * height * (1.0 - cos(kw * u_m)), 0.5 * height * kw * sin(kw * u_m));
    }
    // The table: the first point at or beyond u, at least 1 and at most n - 1 (a loop that runs
    // only here, on a table bump, and ends by its condition).
    let n = gear.ground.contour_len;
    var i = 1u;
    if HAS_BAND_PASS {
        for (var m = 1u; m < MAX_CONTOUR_POINTS; m++) {
            if i == m && m + 1u < n && u_m > gear.ground.contour_distance_m[m] {
                i = m + 1u;
            }
        }
    } else {
        for (; i + 1u < n && u_m > gear.ground.contour_distance_m[i]; i++) {
        }
    }
    let dx = gear.ground.contour_distance_m[i] - gear.ground.contour_distance_m[i - 1u];
    let slope = (gear.ground.contour_height_m[i] - gear.ground.contour_height_m[i - 1u]) / dx;
    return vec2<f32>(gear.ground.contour_height_m[i - 1u] + slope * (u_m - gear.ground.contour_distance_m[i - 1u]), slope);
}

// mirrors model::ground::wavelength_m for wave j
fn wavelength_m(j: u32, v_mps: f32) -> f32 {
    if gear.ground.wave_wavelength_m[j] > 0.0 {
        return gear.ground.wave_wavelength_m[j];
    }
    return v_mps / gear.ground.wave_frequency_hz[j];
}

// mirrors model::ground::elevation_m: (raw elevation, slope)
fn elevation_m(v_mps: f32, placed: u32, shift_m: f32, x_m: f32) -> vec2<f32> {
    var h = vec2<f32>(0.0, 0.0);
    if placed != 0u {
        if HAS_BAND_PASS {
            for (var k = 0u; k < MAX_BUMPS; k++) {
                if k < gear.ground.bump_len {
                    h += contour_m(k, x_m - gear.ground.bump_start_m[k] - shift_m);
                }
            }
        } else {
            for (var k = 0u; k < gear.ground.bump_len; k++) {
                h += contour_m(k, x_m - gear.ground.bump_start_m[k] - shift_m);
            }
        }
    }
    if HAS_BAND_PASS {
        for (var j = 0u; j < MAX_WAVES; j++) {
            if j < gear.ground.wave_len {
                let kw = 2.0 * PI / wavelength_m(j, v_mps);
                let a = gear.ground.wave_amplitude_m[j];
                let arg = kw * x_m + gear.ground.wave_phase_rad[j];
                h += vec2<f32>(a * sin(arg), a * kw * cos(arg));
            }
        }
        return h;
    }
    for (var j = 0u; j < gear.ground.wave_len; j++) {
        let kw = 2.0 * PI / wavelength_m(j, v_mps);
        let a = gear.ground.wave_amplitude_m[j];
        let arg = kw * x_m + gear.ground.wave_phase_rad[j];
        h += vec2<f32>(a * sin(arg), a * kw * cos(arg));
    }
    return h;
}

// mirrors model::ground::spring_offsets_m, for spring i (fore, centre, aft)
fn spring_offset_m(i: u32) -> f32 {
    let b = gear.ground.footprint_half_length_m;
    return select(select(-b, 0.0, i == 1u), b, i == 0u);
}

// mirrors model::ground::spring_weights, for spring i
fn spring_weight(i: u32) -> f32 {
    let side = 0.5 * (1.0 - gear.ground.footprint_centre_share);
    return select(side, gear.ground.footprint_centre_share, i == 1u);
}

// mirrors model::ground::datum_m
fn datum_m(v_mps: f32) -> f32 {
    if ground_is_flat(v_mps) {
        return 0.0;
    }
    let placed = u32(gear.ground.has_met_at_stroke == 0u);
    var d = -3.4e38;
    for (var i = 0u; i < N_SPRINGS; i++) {
        d = max(d, elevation_m(v_mps, placed, 0.0, gear.ground.touchdown_position_m + spring_offset_m(i)).x);
    }
    return d;
}

// mirrors model::ground::next_edge_s; a huge time for none.
fn next_edge_s(v_mps: f32, placed: u32, shift_m: f32, t_s: f32) -> f32 {
    var next = 3.4e38;
    if ground_is_flat(v_mps) {
        return next;
    }
    let after = t_s + EDGE_EPS * max(t_s, 1.0);
    if gear.ground.has_roll_distance != 0u {
        let te = gear.ground.roll_distance_m / v_mps;
        if te > after {
            next = te;
        }
    }
    if placed != 0u {
        let table = gear.ground.shape == GROUND_SHAPE_TABLE;
        let n_edges = select(2u, gear.ground.contour_len, table);
        if HAS_BAND_PASS {
            for (var k = 0u; k < MAX_BUMPS; k++) {
                for (var i = 0u; i < N_SPRINGS; i++) {
                    for (var e = 0u; e < MAX_CONTOUR_POINTS; e++) {
                        if k < gear.ground.bump_len && e < n_edges {
                            next = edge_time_s(k, i, e, table, shift_m, after, next, v_mps);
                        }
                    }
                }
            }
        } else {
            for (var k = 0u; k < gear.ground.bump_len; k++) {
                for (var i = 0u; i < N_SPRINGS; i++) {
                    for (var e = 0u; e < n_edges; e++) {
                        next = edge_time_s(k, i, e, table, shift_m, after, next, v_mps);
                    }
                }
            }
        }
    }
    return next;
}

// The body of next_edge_s's loops: the next edge so far, `next`, or spring i's time at edge e of
// bump k if that is sooner and after `after`.
fn edge_time_s(k: u32, i: u32, e: u32, table: bool, shift_m: f32, after: f32, next: f32, v_mps: f32) -> f32 {
    let u = select(f32(e) * gear.ground.bump_length_m[k], gear.ground.contour_distance_m[e], table);
    let te = (gear.ground.bump_start_m[k] + u + shift_m - spring_offset_m(i) - gear.ground.touchdown_position_m) / v_mps;
    if te > after && te < next {
        return te;
    }
    return next;
}

// mirrors model::ground::time_limit_s
fn time_limit_s(v_mps: f32, max_time_s: f32) -> f32 {
    if gear.ground.has_roll_distance != 0u && !ground_is_flat(v_mps) {
        return max(max_time_s, gear.ground.roll_distance_m / v_mps);
    }
    return max_time_s;
}

// mirrors model::ground::impact_limit
fn impact_limit(v_mps: f32, max_impacts: u32) -> u32 {
    if gear.ground.has_roll_distance != 0u && !ground_is_flat(v_mps) {
        return 0xffffffffu;
    }
    return max_impacts;
}

// mirrors model::ground::level_from_now (no edge ahead: next_edge_s's huge time)
fn level_from_now(v_mps: f32, placed: u32, on_bump_now: u32, t_edge_s: f32) -> bool {
    let level = ground_is_flat(v_mps) || (gear.ground.wave_len == 0u && placed != 0u && on_bump_now == 0u && t_edge_s >= 3.4e38);
    return !(HAS_GROUND_PROFILE && has_platform()) && level;
}

// mirrors model::ground::on_bump
fn on_bump(v_mps: f32, placed: u32, shift_m: f32, t_s: f32) -> bool {
    if ground_is_flat(v_mps) || placed == 0u {
        return false;
    }
    let x = gear.ground.touchdown_position_m + v_mps * t_s;
    var on = false;
    if HAS_BAND_PASS {
        for (var k = 0u; k < MAX_BUMPS; k++) {
            for (var i = 0u; i < N_SPRINGS; i++) {
                let u = x + spring_offset_m(i) - gear.ground.bump_start_m[k] - shift_m;
                on = on || (k < gear.ground.bump_len && u > 0.0 && u < gear.ground.bump_length_m[k]);
            }
        }
        return on;
    }
    for (var k = 0u; k < gear.ground.bump_len; k++) {
        for (var i = 0u; i < N_SPRINGS; i++) {
            let u = x + spring_offset_m(i) - gear.ground.bump_start_m[k] - shift_m;
            on = on || (u > 0.0 && u < gear.ground.bump_length_m[k]);
        }
    }
    return on;
}

// mirrors model::ground::ahead
fn ground_ahead(v_mps: f32, placed: u32, shift_m: f32, t_s: f32) -> bool {
    let platform = HAS_GROUND_PROFILE && has_platform();
    if ground_is_flat(v_mps) {
        return platform;
    }
    let x_aft = gear.ground.touchdown_position_m + v_mps * t_s - gear.ground.footprint_half_length_m;
    var more = platform || (gear.ground.wave_len > 0u && gear.ground.has_roll_distance != 0u && v_mps * t_s < gear.ground.roll_distance_m);
    if placed != 0u {
        if HAS_BAND_PASS {
            for (var k = 0u; k < MAX_BUMPS; k++) {
                more = more || (k < gear.ground.bump_len && x_aft < gear.ground.bump_start_m[k] + shift_m + gear.ground.bump_length_m[k]);
            }
        } else {
            for (var k = 0u; k < gear.ground.bump_len; k++) {
                more = more || x_aft < gear.ground.bump_start_m[k] + shift_m + gear.ground.bump_length_m[k];
            }
        }
    }
    return more;
}
