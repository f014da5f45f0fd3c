// Structs shared with the host: mirrors of src/gpu/layout.rs, field for field and in order
// (tests/gpu_layout.rs checks every offset). The constants above this file are generated from
// Rust by src/gpu/shader.rs.

struct MassParams {
    upper_kg: f32,
    lower_kg: f32,
    _pad0: u32,
    _pad1: u32,
}

struct StrutParams {
    hydraulic_area_m2: f32,
    pneumatic_area_m2: f32,
    has_extension_orifice: u32,
    extension_orifice_area_m2: f32,
    discharge_coefficient: f32,
    extension_discharge_coefficient: f32,
    oil_density_kg_m3: f32,
    air_volume_m3: f32,
    air_pressure_abs_pa: f32,
    atmospheric_pressure_pa: f32,
    polytropic_exponent: f32,
    max_stroke_m: f32,
    end_stop_stiffness_n_per_m: f32,
    end_stop_damping_n_s_per_m: f32,
    inclination_rad: f32,
    bearing_spacing_m: f32,
    axle_to_lower_bearing_m: f32,
    upper_bearing_friction: f32,
    lower_bearing_friction: f32,
    upper_bearing_static_friction: f32,
    lower_bearing_static_friction: f32,
    seal_friction_n: f32,
    orifice_len: u32,
    orifice_diameter_m: f32,
    has_wahi_discharge: u32,
    orifice_length_m: f32,
    compression_kinetic_heads: f32,
    oil_viscosity_pa_s: f32,
    has_snubber: u32,
    snubber_has_discharge_coefficient: u32,
    snubber_discharge_coefficient: f32,
    snubber_annulus_area_m2: f32,
    snubber_compression_area_m2: f32,
    snubber_compression_count: f32,
    snubber_compression_length_m: f32,
    snubber_extension_area_m2: f32,
    snubber_extension_count: f32,
    snubber_extension_length_m: f32,
    upper_bearing_fit_force_n: f32,
    lower_bearing_fit_force_n: f32,
    orifice_stroke_m: array<f32, MAX_PIN_POINTS>,
    orifice_area_m2: array<f32, MAX_PIN_POINTS>,
}

struct TireParams {
    law: u32,
    segment_len: u32,
    has_hysteresis: u32,
    unloading_len: u32,
    loading_k: array<f32, MAX_TIRE_SEGMENTS>,
    loading_z0_m: array<f32, MAX_TIRE_SEGMENTS>,
    loading_r: array<f32, MAX_TIRE_SEGMENTS>,
    breaks_m: array<f32, MAX_TIRE_SEGMENTS>,
    unloading_k: array<f32, MAX_TIRE_SEGMENTS>,
    unloading_z0_m: array<f32, MAX_TIRE_SEGMENTS>,
    unloading_r: array<f32, MAX_TIRE_SEGMENTS>,
    loading_log2_k: array<f32, MAX_TIRE_SEGMENTS>,
    unloading_log2_k: array<f32, MAX_TIRE_SEGMENTS>,
    first_unloading_exponent: f32,
    table_len: u32,
    rolling_radius_m: f32,
    wheel_inertia_kg_m2: f32,
    table_deflection_m: array<f32, MAX_TIRE_TABLE>,
    table_force_n: array<f32, MAX_TIRE_TABLE>,
    skid_friction: f32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

struct AirframeParams {
    has_wing: u32,
    wing_mass_kg: f32,
    wing_stiffness_n_per_m: f32,
    wing_damping_n_s_per_m: f32,
    has_fore_aft: u32,
    fore_aft_stiffness_n_per_m: f32,
    fore_aft_damping_n_s_per_m: f32,
    _pad0: u32,
}

struct GroundParams {
    touchdown_position_m: f32,
    shape: u32,
    bump_len: u32,
    contour_len: u32,
    has_met_at_stroke: u32,
    met_at_stroke_m: f32,
    footprint_half_length_m: f32,
    footprint_centre_share: f32,
    wave_len: u32,
    has_roll_distance: u32,
    roll_distance_m: f32,
    _pad0: u32,
    bump_start_m: array<f32, MAX_BUMPS>,
    bump_length_m: array<f32, MAX_BUMPS>,
    bump_height_m: array<f32, MAX_BUMPS>,
    contour_distance_m: array<f32, MAX_CONTOUR_POINTS>,
    contour_height_m: array<f32, MAX_CONTOUR_POINTS>,
    wave_amplitude_m: array<f32, MAX_WAVES>,
    wave_wavelength_m: array<f32, MAX_WAVES>,
    wave_frequency_hz: array<f32, MAX_WAVES>,
    wave_phase_rad: array<f32, MAX_WAVES>,
}

struct GearParams {
    mass: MassParams,
    strut: StrutParams,
    tire: TireParams,
    airframe: AirframeParams,
    ground: GroundParams,
}

struct LandingConditions {
    sink_rate_mps: f32,
    lift_factor: f32,
    forward_speed_mps: f32,
    _pad0: u32,
}

struct CaseParams {
    landing: LandingConditions,
    gear: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

struct SolverParams {
    method: u32,
    rtol: f32,
    dt_s: f32,
    max_steps: u32,
    max_time_s: f32,
    max_step_s: f32,
    max_impacts: u32,
    case_count: u32,
    exact_flights: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

struct CaseResult {
    status: u32,
    end_reason: u32,
    impacts: u32,
    steps: u32,
    rejected_steps: u32,
    evaluations: u32,
    broke_out: u32,
    spun_up: u32,
    best: array<f32, N_METRICS>,
    best_t: array<f32, N_METRICS>,
    strut_efficiency: f32,
    energy_error: f32,
    end_time_s: f32,
    time_spin_up_s: f32,
    breakout_time_s: f32,
    breakout_displacement_m: f32,
    breakout_velocity_mps: f32,
    breakout_accel_mps2: f32,
    breakout_ground_force_n: f32,
    ground_turning_len: u32,
    strut_turning_len: u32,
    ground_turning_truncated: u32,
    strut_turning_truncated: u32,
    crossed: u32,
    crossing_stroke_m: f32,
    crossing_time_s: f32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
    _pad3: u32,
    ground_turning_n: array<f32, MAX_TURNING_POINTS>,
    strut_turning_n: array<f32, MAX_TURNING_POINTS>,
}

// The continuous state (model::state::ix). The shader's builds (src/gpu/shader.rs) for gears
// without a wing mode or fore-aft compliance hold only the first N_CORE_STATE variables, which
// keeps the stages and the dense output small; the others hold all of them.
// HAS_OPTIONAL_STATES says which.
alias State = array<f32, N_STATE>;

// An optional state variable (index N_CORE_STATE or more): 0 in a build without them. A function
// with the index as its argument, because a constant index past the array's end does not compile.
fn opt_state(y: State, i: u32) -> f32 {
    if i < N_STATE {
        return y[i];
    }
    return 0.0;
}

// Set an optional state variable; a build without them drops the value.
fn set_opt_state(y: ptr<function, State>, i: u32, v: f32) {
    if i < N_STATE {
        (*y)[i] = v;
    }
}

// Whether x is a finite number. WGSL lets implementations assume finite floats and drop
// comparisons like x != x, so the exponent bits are tested instead.
fn is_finite_f32(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) != 0x7f800000u;
}
