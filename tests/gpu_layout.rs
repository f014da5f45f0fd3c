//! The WGSL structs match the Rust `#[repr(C)]` mirrors in `gpu::layout` field by field, and the
//! shader validates; no GPU needed (naga, the shader compiler wgpu uses).

use std::mem::offset_of;
use touchdown::gpu::layout::*;

use touchdown::gpu::{Variant, shader_source};

/// Every build of the shader (the structs shared with the host are the same in each).
const VARIANTS: [Variant; 128] = Variant::ALL;

fn module(variant: Variant) -> naga::Module {
    let src = shader_source(variant);
    match naga::front::wgsl::parse_str(&src) {
        Ok(m) => m,
        Err(e) => panic!("WGSL does not parse:\n{}", e.emit_to_string(&src)),
    }
}

fn wgsl_struct(m: &naga::Module, name: &str) -> (u32, Vec<(String, u32)>) {
    let (_, ty) = m.types.iter().find(|(_, t)| t.name.as_deref() == Some(name)).unwrap_or_else(|| panic!("{name}"));
    let naga::TypeInner::Struct { members, span } = &ty.inner else { panic!("{name}: not a struct") };
    (*span, members.iter().map(|mb| (mb.name.clone().expect("named member"), mb.offset)).collect())
}

macro_rules! assert_same_layout {
    ($m:expr, $ty:ident { $($f:ident),+ $(,)? }) => {{
        let (span, wgsl) = wgsl_struct(&$m, stringify!($ty));
        let rust = vec![$((stringify!($f).to_string(), offset_of!($ty, $f) as u32)),+];
        assert_eq!((size_of::<$ty>() as u32, rust), (span, wgsl), stringify!($ty));
    }};
}

#[test]
fn shared_structs_have_the_same_layout() {
    let m = module(Variant::PLAIN);
    assert_same_layout!(m, MassParams { upper_kg, lower_kg, _pad0, _pad1 });
    assert_same_layout!(
        m,
        StrutParams {
            hydraulic_area_m2,
            pneumatic_area_m2,
            has_extension_orifice,
            extension_orifice_area_m2,
            discharge_coefficient,
            extension_discharge_coefficient,
            oil_density_kg_m3,
            air_volume_m3,
            air_pressure_abs_pa,
            atmospheric_pressure_pa,
            polytropic_exponent,
            max_stroke_m,
            end_stop_stiffness_n_per_m,
            end_stop_damping_n_s_per_m,
            inclination_rad,
            bearing_spacing_m,
            axle_to_lower_bearing_m,
            upper_bearing_friction,
            lower_bearing_friction,
            upper_bearing_static_friction,
            lower_bearing_static_friction,
            seal_friction_n,
            orifice_len,
            orifice_diameter_m,
            has_wahi_discharge,
            orifice_length_m,
            compression_kinetic_heads,
            oil_viscosity_pa_s,
            has_snubber,
            snubber_has_discharge_coefficient,
            snubber_discharge_coefficient,
            snubber_annulus_area_m2,
            snubber_compression_area_m2,
            snubber_compression_count,
            snubber_compression_length_m,
            snubber_extension_area_m2,
            snubber_extension_count,
            snubber_extension_length_m,
            upper_bearing_fit_force_n,
            lower_bearing_fit_force_n,
            orifice_stroke_m,
            orifice_area_m2,
        }
    );
    assert_same_layout!(
        m,
        TireParams {
            law,
            segment_len,
            has_hysteresis,
            unloading_len,
            loading_k,
            loading_z0_m,
            loading_r,
            breaks_m,
            unloading_k,
            unloading_z0_m,
            unloading_r,
            loading_log2_k,
            unloading_log2_k,
            first_unloading_exponent,
            table_len,
            rolling_radius_m,
            wheel_inertia_kg_m2,
            table_deflection_m,
            table_force_n,
            skid_friction,
            _pad0,
            _pad1,
            _pad2,
        }
    );
    assert_same_layout!(
        m,
        AirframeParams {
            has_wing,
            wing_mass_kg,
            wing_stiffness_n_per_m,
            wing_damping_n_s_per_m,
            has_fore_aft,
            fore_aft_stiffness_n_per_m,
            fore_aft_damping_n_s_per_m,
            _pad0,
        }
    );
    assert_same_layout!(
        m,
        GroundParams {
            touchdown_position_m,
            shape,
            bump_len,
            contour_len,
            has_met_at_stroke,
            met_at_stroke_m,
            footprint_half_length_m,
            footprint_centre_share,
            wave_len,
            has_roll_distance,
            roll_distance_m,
            _pad0,
            bump_start_m,
            bump_length_m,
            bump_height_m,
            contour_distance_m,
            contour_height_m,
            wave_amplitude_m,
            wave_wavelength_m,
            wave_frequency_hz,
            wave_phase_rad,
        }
    );
    assert_same_layout!(m, GearParams { mass, strut, tire, airframe, ground });
    assert_same_layout!(m, LandingConditions { sink_rate_mps, lift_factor, forward_speed_mps, _pad0 });
    assert_same_layout!(m, CaseParams { landing, gear, _pad0, _pad1, _pad2 });
    assert_same_layout!(
        m,
        SolverParams {
            method,
            rtol,
            dt_s,
            max_steps,
            max_time_s,
            max_step_s,
            max_impacts,
            case_count,
            exact_flights,
            _pad0,
            _pad1,
            _pad2
        }
    );
    assert_same_layout!(
        m,
        CaseResult {
            status,
            end_reason,
            impacts,
            steps,
            rejected_steps,
            evaluations,
            broke_out,
            spun_up,
            best,
            best_t,
            strut_efficiency,
            energy_error,
            end_time_s,
            time_spin_up_s,
            breakout_time_s,
            breakout_displacement_m,
            breakout_velocity_mps,
            breakout_accel_mps2,
            breakout_ground_force_n,
            ground_turning_len,
            strut_turning_len,
            ground_turning_truncated,
            strut_turning_truncated,
            crossed,
            crossing_stroke_m,
            crossing_time_s,
            _pad0,
            _pad1,
            _pad2,
            _pad3,
            ground_turning_n,
            strut_turning_n,
        }
    );
}

/// Every shared struct is a multiple of 16 bytes, so arrays of them need no padding rules.
#[test]
fn shared_structs_are_padded_to_16_bytes() {
    for (name, size) in [
        ("MassParams", size_of::<MassParams>()),
        ("StrutParams", size_of::<StrutParams>()),
        ("TireParams", size_of::<TireParams>()),
        ("AirframeParams", size_of::<AirframeParams>()),
        ("GroundParams", size_of::<GroundParams>()),
        ("LandingConditions", size_of::<LandingConditions>()),
        ("CaseParams", size_of::<CaseParams>()),
        ("SolverParams", size_of::<SolverParams>()),
        ("CaseResult", size_of::<CaseResult>()),
    ] {
        assert_eq!(size % 16, 0, "{name} is {size} bytes");
    }
}

#[test]
fn shader_validates() {
    for variant in VARIANTS {
        let m = module(variant);
        let info = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
            .validate(&m);
        if let Err(e) = info {
            panic!("WGSL ({variant:?}) does not validate:\n{}", e.emit_to_string(&shader_source(variant)));
        }
    }
}

/// The shader compiles to SPIR-V (what wgpu hands the Vulkan driver), so a backend failure shows
/// up without a GPU.
#[test]
fn shader_compiles_to_spirv() {
    for variant in VARIANTS {
        let m = module(variant);
        let info = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
            .validate(&m)
            .expect("validates");
        let words = naga::back::spv::write_vec(&m, &info, &naga::back::spv::Options::default(), None).expect("SPIR-V");
        assert!(words.len() > 1000, "{variant:?}");
    }
}
