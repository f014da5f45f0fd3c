//! The structs shared with the WGSL shader, declared once (`gpu::wgsl`: the shader's structs are
//! generated from these declarations): the f32 mirrors of the model's parameter structs, the
//! solver options and the per-case result, their f64 twins in `wide` (the f64 build's), and the
//! conversions from the f64 model types to the wide structs and from them to the outcome (an f32
//! build's go through the wide structs, `gpu::wgsl`).

use super::wgsl::shared_structs;
use crate::model::CaseInput;
use crate::model::forces::CaseConstants;
use crate::model::ground::{self, ContourShape, MAX_BUMPS, MAX_CONTOUR_POINTS, MAX_WAVES};
use crate::model::params::{
    self as model, MAX_PIN_POINTS, MAX_TIRE_SEGMENTS, MAX_TIRE_TABLE, MAX_VOLUME_POINTS, TireLaw,
};
use crate::model::rollout;
use crate::solver::outcome::{ControlRecord, ValveRecord};
use crate::solver::peaks::{N_METRICS, Peaks, metric};
use crate::solver::turning::{MAX_TURNING_POINTS, TurningPoints};
use crate::solver::{Breakout, Crossing, EndReason, HistoryRow, Method, Outcome, SolverOptions, Status, load_factors};
use bytemuck::Zeroable;
use std::f64::consts::LN_2;

/// Tire law codes of `TireParams::law`.
pub const TIRE_LAW_SEGMENTS: u32 = 0;
/// A force-deflection table.
pub const TIRE_LAW_TABLE: u32 = 1;

/// Contour shape codes of `GroundParams::shape`: the cable envelope.
pub const GROUND_SHAPE_ENVELOPE: u32 = 0;
/// A 1-cosine bump or dip.
pub const GROUND_SHAPE_COSINE: u32 = 1;
/// The user's contour table.
pub const GROUND_SHAPE_TABLE: u32 = 2;

/// Integration method codes of `SolverParams::method`.
pub const METHOD_DOPRI5: u32 = 0;
/// Fixed-step RK4.
pub const METHOD_RK4: u32 = 1;

shared_structs! {
    /// Mirror of `model::params::MassParams`.
    pub struct MassParams {
        /// Upper mass, kg.
        pub upper_kg: f32,
        /// Lower mass, kg.
        pub lower_kg: f32,
        /// Padding.
        pub _pad0: u32,
        /// Padding.
        pub _pad1: u32,
    }

    /// Mirror of `model::params::StrutParams`, with the orifice table, Wahi's discharge law and the
    /// snubber flattened, and each optional part as a flag.
    pub struct StrutParams {
        /// A_h, m^2.
        pub hydraulic_area_m2: f32,
        /// A_a, m^2.
        pub pneumatic_area_m2: f32,
        /// 1 if `extension_orifice_area_m2` is given, else 0 (the compression orifice).
        pub has_extension_orifice: u32,
        /// Extension orifice area, m^2.
        pub extension_orifice_area_m2: f32,
        /// C_d in compression.
        pub discharge_coefficient: f32,
        /// C_d in extension.
        pub extension_discharge_coefficient: f32,
        /// Oil density, kg/m^3.
        pub oil_density_kg_m3: f32,
        /// Air volume at full extension, m^3.
        pub air_volume_m3: f32,
        /// Absolute air pressure at full extension, Pa.
        pub air_pressure_abs_pa: f32,
        /// Ambient pressure, Pa.
        pub atmospheric_pressure_pa: f32,
        /// Polytropic exponent.
        pub polytropic_exponent: f32,
        /// Maximum stroke, m.
        pub max_stroke_m: f32,
        /// End-stop stiffness, N/m.
        pub end_stop_stiffness_n_per_m: f32,
        /// End-stop damping, N s/m.
        pub end_stop_damping_n_s_per_m: f32,
        /// Inclination, rad.
        pub inclination_rad: f32,
        /// l1, m.
        pub bearing_spacing_m: f32,
        /// l2, m.
        pub axle_to_lower_bearing_m: f32,
        /// mu_1 (kinetic).
        pub upper_bearing_friction: f32,
        /// mu_2 (kinetic).
        pub lower_bearing_friction: f32,
        /// mu_1 (static).
        pub upper_bearing_static_friction: f32,
        /// mu_2 (static).
        pub lower_bearing_static_friction: f32,
        /// Seal friction, N.
        pub seal_friction_n: f32,
        /// Points in the orifice table.
        pub orifice_len: u32,
        /// Orifice hole diameter D_0, m (0 = not known).
        pub orifice_diameter_m: f32,
        /// 1 if C_d1 follows Wahi's law, else 0 (the constant coefficients).
        pub has_wahi_discharge: u32,
        /// Wahi: orifice length L_1, m.
        pub orifice_length_m: f32,
        /// Wahi: K of eq. (24).
        pub compression_kinetic_heads: f32,
        /// Oil dynamic viscosity, Pa s.
        pub oil_viscosity_pa_s: f32,
        /// 1 if there is a snubber, else 0.
        pub has_snubber: u32,
        /// 1 if the snubber's C_d2 is constant, 0 for Merritt's law.
        pub snubber_has_discharge_coefficient: u32,
        /// Snubber: constant C_d2.
        pub snubber_discharge_coefficient: f32,
        /// Snubber: annulus area A_2 - A_1, m^2.
        pub snubber_annulus_area_m2: f32,
        /// Snubber, compression path: total hole area, m^2.
        pub snubber_compression_area_m2: f32,
        /// Snubber, compression path: number of holes.
        pub snubber_compression_count: f32,
        /// Snubber, compression path: hole length, m.
        pub snubber_compression_length_m: f32,
        /// Snubber, extension path: total hole area, m^2.
        pub snubber_extension_area_m2: f32,
        /// Snubber, extension path: number of holes.
        pub snubber_extension_count: f32,
        /// Snubber, extension path: hole length, m.
        pub snubber_extension_length_m: f32,
        /// Fit normal force of the upper bearing, N.
        pub upper_bearing_fit_force_n: f32,
        /// Fit normal force of the lower bearing, N.
        pub lower_bearing_fit_force_n: f32,
        /// Orifice table strokes, m.
        pub orifice_stroke_m: [f32; MAX_PIN_POINTS],
        /// Orifice table areas, m^2.
        pub orifice_area_m2: [f32; MAX_PIN_POINTS],
    }

    /// Mirror of `model::params::TireParams`: both laws' fields, `law` says which is used.
    pub struct TireParams {
        /// `TIRE_LAW_SEGMENTS` or `TIRE_LAW_TABLE`.
        pub law: u32,
        /// Number of loading segments.
        pub segment_len: u32,
        /// 1 if unloading follows the hysteresis rule.
        pub has_hysteresis: u32,
        /// Number of unloading segments.
        pub unloading_len: u32,
        /// Loading segments: k, N/m^r.
        pub loading_k: [f32; MAX_TIRE_SEGMENTS],
        /// Loading segments: z0, m.
        pub loading_z0_m: [f32; MAX_TIRE_SEGMENTS],
        /// Loading segments: exponent r.
        pub loading_r: [f32; MAX_TIRE_SEGMENTS],
        /// Start of each loading segment, m.
        pub breaks_m: [f32; MAX_TIRE_SEGMENTS],
        /// Unloading segments: k.
        pub unloading_k: [f32; MAX_TIRE_SEGMENTS],
        /// Unloading segments: z0, m.
        pub unloading_z0_m: [f32; MAX_TIRE_SEGMENTS],
        /// Unloading segments: r.
        pub unloading_r: [f32; MAX_TIRE_SEGMENTS],
        /// Loading segments: log2 k (the shader's powers are exp2 and log2).
        pub loading_log2_k: [f32; MAX_TIRE_SEGMENTS],
        /// Unloading segments: log2 k.
        pub unloading_log2_k: [f32; MAX_TIRE_SEGMENTS],
        /// Exponent of the first unloading regime.
        pub first_unloading_exponent: f32,
        /// Points of the table law.
        pub table_len: u32,
        /// Rolling radius, m.
        pub rolling_radius_m: f32,
        /// Wheel polar inertia, kg m^2.
        pub wheel_inertia_kg_m2: f32,
        /// Table deflections, m.
        pub table_deflection_m: [f32; MAX_TIRE_TABLE],
        /// Table forces, N.
        pub table_force_n: [f32; MAX_TIRE_TABLE],
        /// Skid friction coefficient.
        pub skid_friction: f32,
        /// Padding.
        pub _pad0: u32,
        /// Padding.
        pub _pad1: u32,
        /// Padding.
        pub _pad2: u32,
    }

    /// Mirror of `model::params::WingMode` and `ForeAft`, each behind its flag.
    pub struct AirframeParams {
        /// 1 if there is a wing mode, else 0.
        pub has_wing: u32,
        /// Wing mass, kg.
        pub wing_mass_kg: f32,
        /// Wing bending stiffness, N/m.
        pub wing_stiffness_n_per_m: f32,
        /// Wing bending damping, N s/m.
        pub wing_damping_n_s_per_m: f32,
        /// 1 if the gear is compliant fore and aft, else 0.
        pub has_fore_aft: u32,
        /// Fore-aft stiffness, N/m.
        pub fore_aft_stiffness_n_per_m: f32,
        /// Fore-aft damping, N s/m.
        pub fore_aft_damping_n_s_per_m: f32,
        /// Padding.
        pub _pad0: u32,
    }

    /// Mirror of `model::ground::GroundParams`, the bumps and waves flattened into arrays and each
    /// option as a flag.
    pub struct GroundParams {
        /// Deck position of the footprint's centre at touchdown, m.
        pub touchdown_position_m: f32,
        /// `GROUND_SHAPE_*`.
        pub shape: u32,
        /// Number of bumps.
        pub bump_len: u32,
        /// Points of the contour table.
        pub contour_len: u32,
        /// 1 if the bumps are placed by Bendix's stroke event.
        pub has_met_at_stroke: u32,
        /// Stroke at which they are placed, m.
        pub met_at_stroke_m: f32,
        /// Footprint half length b, m.
        pub footprint_half_length_m: f32,
        /// Centre spring's share of the force.
        pub footprint_centre_share: f32,
        /// Number of sinusoids.
        pub wave_len: u32,
        /// 1 if the roll ends at `roll_distance_m`.
        pub has_roll_distance: u32,
        /// Roll distance, m.
        pub roll_distance_m: f32,
        /// Drop platform's half amplitude, m (0: none).
        pub platform_half_amplitude_m: f32,
        /// Drop platform's frequency, Hz.
        pub platform_frequency_hz: f32,
        /// 1 if the case starts at rest in static equilibrium (a roll-out).
        pub static_start: u32,
        /// Padding.
        pub _pad1: u32,
        /// Padding.
        pub _pad2: u32,
        /// Bump starts, m.
        pub bump_start_m: [f32; MAX_BUMPS],
        /// Bump lengths, m.
        pub bump_length_m: [f32; MAX_BUMPS],
        /// Bump heights, m.
        pub bump_height_m: [f32; MAX_BUMPS],
        /// Contour table distances, m.
        pub contour_distance_m: [f32; MAX_CONTOUR_POINTS],
        /// Contour table heights, m.
        pub contour_height_m: [f32; MAX_CONTOUR_POINTS],
        /// Sinusoid amplitudes, m.
        pub wave_amplitude_m: [f32; MAX_WAVES],
        /// Sinusoid wavelengths, m (0: from the frequency).
        pub wave_wavelength_m: [f32; MAX_WAVES],
        /// Sinusoid frequencies at the forward speed, Hz.
        pub wave_frequency_hz: [f32; MAX_WAVES],
        /// Sinusoid phases, rad.
        pub wave_phase_rad: [f32; MAX_WAVES],
    }

    /// Mirror of `model::params::BandPass` behind its flag, the dynamic chamber's volume table
    /// flattened.
    pub struct BandPassParams {
        /// 1 if the strut has a band-pass valve, else 0 (the incompressible orifice).
        pub has_band_pass: u32,
        /// 1 if the plunger is held on its seat (`locked = 1`), else 0.
        pub locked: u32,
        /// Bulk modulus B, Pa.
        pub bulk_modulus_pa: f32,
        /// Control-chamber volume Vp3, m^3.
        pub control_volume_m3: f32,
        /// Inlet bleed Ao3, m^2.
        pub inlet_area_m2: f32,
        /// Outlet bleed Ao2, m^2.
        pub outlet_area_m2: f32,
        /// Valve gain a_v, m^2/m.
        pub valve_gain_m: f32,
        /// Relief valve Ao5, m^2.
        pub relief_area_m2: f32,
        /// Plunger area Ap3, m^2.
        pub plunger_area_m2: f32,
        /// Plunger mass M3, kg.
        pub plunger_mass_kg: f32,
        /// Plunger spring rate ks, N/m.
        pub spring_rate_n_per_m: f32,
        /// Spring preload R, N.
        pub preload_n: f32,
        /// Plunger damping b3, N s/m.
        pub plunger_damping_n_s_per_m: f32,
        /// C_d of the bleeds, the valve and the relief valve.
        pub discharge_coefficient: f32,
        /// Laminar pressure of the regularized square-root laws, Pa.
        pub laminar_pressure_pa: f32,
        /// Points of the dynamic chamber's volume table.
        pub dynamic_volume_len: u32,
        /// Volume table strokes, m.
        pub dynamic_volume_stroke_m: [f32; MAX_VOLUME_POINTS],
        /// Volume table volumes, m^3.
        pub dynamic_volume_m3: [f32; MAX_VOLUME_POINTS],
    }

    /// Mirror of `model::params::HpChamber` behind its flag.
    pub struct HpChamberParams {
        /// 1 if the strut has the F4H-1's high-pressure chamber, else 0.
        pub has_hp_chamber: u32,
        /// 1 with the blocking valve (`blocked = 1`), else 0.
        pub blocked: u32,
        /// Piston area, m^2.
        pub piston_area_m2: f32,
        /// Gas volume with the piston on its stop, m^3.
        pub gas_volume_m3: f32,
        /// Absolute gas pressure with the piston on its stop, Pa.
        pub precharge_abs_pa: f32,
        /// Polytropic exponent of the gas.
        pub polytropic_exponent: f32,
        /// Stroke at which the orifice-support tube reaches the piston, m.
        pub contact_stroke_m: f32,
        /// Padding.
        pub _pad0: u32,
    }

    /// Mirror of `model::params::ActiveControl` behind its flag.
    pub struct ActiveControlParams {
        /// 1 if the strut has TN D-8080's active control, else 0.
        pub has_active_control: u32,
        /// Impact limit of the wing force, N.
        pub limit_force_n: f32,
        /// Half-width of the impact band, N.
        pub tolerance_n: f32,
        /// Roll-out limit, N.
        pub rollout_limit_n: f32,
        /// Half-width of the roll-out band, N.
        pub rollout_tolerance_n: f32,
        /// Ramp time, s.
        pub ramp_time_s: f32,
        /// Designed impulse, N s.
        pub designed_impulse_n_s: f32,
        /// Bleed port area at full opening, m^2.
        pub bleed_area_m2: f32,
        /// Injection port area at full opening, m^2.
        pub injection_area_m2: f32,
        /// C_d,co of the ports.
        pub discharge_coefficient: f32,
        /// Accumulator pressure, absolute, Pa.
        pub accumulator_pressure_pa: f32,
        /// Reservoir pressure, absolute, Pa.
        pub reservoir_pressure_pa: f32,
        /// Line loss K, velocity heads.
        pub line_loss_heads: f32,
        /// Line flow area A_L, m^2.
        pub line_area_m2: f32,
        /// Head of the source's fluid level h_0, m.
        pub head_m: f32,
        /// Stroke-rate span of the spool, m/s.
        pub stroke_rate_span_mps: f32,
        /// Force time of the trim, s.
        pub force_time_s: f32,
        /// Sensor natural frequency, rad/s.
        pub sensor_omega_rad_s: f32,
        /// Sensor damping ratio.
        pub sensor_damping_ratio: f32,
        /// Padding.
        pub _pad0: u32,
    }

    /// Mirror of `model::params::Brake`, behind its flag.
    pub struct BrakeParams {
        /// 1 if the wheel has a brake, else 0.
        pub has_brake: u32,
        /// The pilot's full torque, N m.
        pub max_torque_n_m: f32,
        /// When the brakes are applied, s after first contact.
        pub apply_time_s: f32,
        /// The torque's rise time, s.
        pub rise_time_s: f32,
        /// Peak friction coefficient of the slip curve.
        pub peak_friction: f32,
        /// Slip ratio of the peak.
        pub peak_slip: f32,
        /// Friction coefficient of a locked wheel.
        pub locked_friction: f32,
        /// The antiskid's target slip ratio.
        pub antiskid_slip: f32,
        /// The antiskid's release band.
        pub antiskid_band: f32,
        /// Padding.
        pub _pad0: u32,
        /// Padding.
        pub _pad1: u32,
        /// Padding.
        pub _pad2: u32,
    }

    /// Mirror of `model::params::GearParams`.
    pub struct GearParams {
        /// Masses.
        pub mass: MassParams,
        /// Strut.
        pub strut: StrutParams,
        /// Tire.
        pub tire: TireParams,
        /// Wing mode and fore-aft compliance.
        pub airframe: AirframeParams,
        /// The wheel's brake (`model::params::GearParams::brake`).
        pub brake: BrakeParams,
        /// Band-pass valve (`model::params::StrutParams::band_pass`).
        pub band_pass: BandPassParams,
        /// High-pressure chamber (`model::params::StrutParams::hp_chamber`).
        pub hp_chamber: HpChamberParams,
        /// TN D-8080's active control (`model::params::StrutParams::active_control`).
        pub active_control: ActiveControlParams,
        /// Ground profile.
        pub ground: GroundParams,
    }

    /// Mirror of `model::params::LandingConditions`.
    pub struct LandingConditions {
        /// Sink rate, m/s.
        pub sink_rate_mps: f32,
        /// Lift factor.
        pub lift_factor: f32,
        /// Forward speed, m/s.
        pub forward_speed_mps: f32,
        /// Padding.
        pub _pad0: u32,
    }

    /// Mirror of `engine::CaseInput`: one element of the input storage buffer, its gear an index
    /// into the gears' buffer (a submission uploads the gear of each run of cases that share it once).
    pub struct CaseParams {
        /// Landing.
        pub landing: LandingConditions,
        /// Index of the case's gear in the gears' buffer.
        pub gear: u32,
        /// A roll-out's static stroke, m (`model::rollout::StaticState`, solved on the host in
        /// f64 for both paths; 0 at first contact).
        pub rest_stroke_m: f32,
        /// A roll-out's static tire deflection, m.
        pub rest_tire_deflection_m: f32,
        /// Padding.
        pub _pad2: u32,
    }

    /// Mirror of `solver::SolverOptions` (the uniform buffer), with the batch's case count.
    pub struct SolverParams {
        /// `METHOD_DOPRI5` or `METHOD_RK4`.
        pub method: u32,
        /// Relative tolerance (Dopri5).
        pub rtol: f32,
        /// Step (RK4), s.
        pub dt_s: f32,
        /// Step budget.
        pub max_steps: u32,
        /// Time limit, s.
        pub max_time_s: f32,
        /// Longest step, s.
        pub max_step_s: f32,
        /// Most tire contacts.
        pub max_impacts: u32,
        /// Cases in this dispatch.
        pub case_count: u32,
        /// 1 to take a rigid gear's flight as one exact step.
        pub exact_flights: u32,
        /// Sample times of every case (`sample_times`; 0 in a build without samples).
        pub n_samples: u32,
        /// 1 in a dispatch that resumes cases (`lanes` names each invocation's case, its
        /// snapshot and its pass budget), 0 in a batch's first dispatch (invocation i runs case
        /// i to its end).
        pub resuming: u32,
        /// Passes of the shader's probe of lavapipe's loop limiter (`loop_budget_spent`): 2,
        /// from the host so that no compiler can count them.
        pub probe_passes: u32,
    }

    /// Mirror of `solver::HistoryRow` (one element of the samples' storage buffer, case by case,
    /// time by time), field for field: see its documentation for each.
    pub struct SampleRow {
        /// `HistoryRow::t_s`.
        pub t_s: f32,
        /// `HistoryRow::z1_m`.
        pub z1_m: f32,
        /// `HistoryRow::z2_m`.
        pub z2_m: f32,
        /// `HistoryRow::v1_mps`.
        pub v1_mps: f32,
        /// `HistoryRow::v2_mps`.
        pub v2_mps: f32,
        /// `HistoryRow::stroke_m`.
        pub stroke_m: f32,
        /// `HistoryRow::stroke_rate_mps`.
        pub stroke_rate_mps: f32,
        /// `HistoryRow::ground_force_n`.
        pub ground_force_n: f32,
        /// `HistoryRow::drag_force_n`.
        pub drag_force_n: f32,
        /// `HistoryRow::strut_force_n`.
        pub strut_force_n: f32,
        /// `HistoryRow::hydraulic_force_n`.
        pub hydraulic_force_n: f32,
        /// `HistoryRow::air_force_n`.
        pub air_force_n: f32,
        /// `HistoryRow::friction_force_n`.
        pub friction_force_n: f32,
        /// `HistoryRow::normal_force_n`.
        pub normal_force_n: f32,
        /// `HistoryRow::upper_accel_g`.
        pub upper_accel_g: f32,
        /// `HistoryRow::lower_accel_g`.
        pub lower_accel_g: f32,
        /// `HistoryRow::locked`.
        pub locked: f32,
        /// `HistoryRow::fore_aft_deflection_m`.
        pub fore_aft_deflection_m: f32,
        /// `HistoryRow::fore_aft_force_n`.
        pub fore_aft_force_n: f32,
        /// `HistoryRow::wing_deflection_m`.
        pub wing_deflection_m: f32,
        /// `HistoryRow::wing_force_n`.
        pub wing_force_n: f32,
        /// `HistoryRow::dynamic_pressure_pa`.
        pub dynamic_pressure_pa: f32,
        /// `HistoryRow::control_pressure_pa`.
        pub control_pressure_pa: f32,
        /// `HistoryRow::valve_lift_m`.
        pub valve_lift_m: f32,
        /// `HistoryRow::control_flow_lpm`.
        pub control_flow_lpm: f32,
        /// `HistoryRow::control_volume_l`.
        pub control_volume_l: f32,
        /// `HistoryRow::control_phase`.
        pub control_phase: f32,
        /// Padding.
        pub _pad0: u32,
    }

    /// One element of the output storage buffer: everything an `Outcome` needs but the history.
    pub struct CaseResult {
        /// `Status` code.
        pub status: u32,
        /// `EndReason` code (`END_*` constants).
        pub end_reason: u32,
        /// Tire contacts.
        pub impacts: u32,
        /// Accepted steps.
        pub steps: u32,
        /// Rejected steps.
        pub rejected_steps: u32,
        /// Evaluations of the equations of motion.
        pub evaluations: u32,
        /// 1 if the strut broke out.
        pub broke_out: u32,
        /// 1 if the wheel spun up.
        pub spun_up: u32,
        /// Best value of each tracked metric (`solver::peaks::metric`), then padding.
        pub best: [f32; TRACKED_SLOTS],
        /// Time of each best value, s, then padding.
        pub best_t: [f32; TRACKED_SLOTS],
        /// Strut efficiency.
        pub strut_efficiency: f32,
        /// Relative energy residual.
        pub energy_error: f32,
        /// Time at which the case ended, s.
        pub end_time_s: f32,
        /// Time of spin-up, s.
        pub time_spin_up_s: f32,
        /// Breakout time, s.
        pub breakout_time_s: f32,
        /// Breakout displacement, m.
        pub breakout_displacement_m: f32,
        /// Breakout velocity, m/s.
        pub breakout_velocity_mps: f32,
        /// Breakout acceleration, m/s^2.
        pub breakout_accel_mps2: f32,
        /// Breakout ground force, N.
        pub breakout_ground_force_n: f32,
        /// Valid points of `ground_turning_n`.
        pub ground_turning_len: u32,
        /// Valid points of `strut_turning_n`.
        pub strut_turning_len: u32,
        /// 1 if ground-force reversals were dropped (a full buffer).
        pub ground_turning_truncated: u32,
        /// 1 if strut-force reversals were dropped.
        pub strut_turning_truncated: u32,
        /// 1 if the tire crossed a bump.
        pub crossed: u32,
        /// Stroke when the first bump was met, m.
        pub crossing_stroke_m: f32,
        /// Time when the first bump was met, s.
        pub crossing_time_s: f32,
        /// 1 if the strut has a band-pass valve (its record follows), else 0.
        pub has_valve: u32,
        /// Time the valve was off its seat, s.
        pub valve_open_time_s: f32,
        /// Times the valve left its seat.
        pub valve_openings: u32,
        /// Largest lifts of the valve (its reversals).
        pub valve_reversals: u32,
        /// 1 if the strut has an active control (its record follows), else 0.
        pub has_control: u32,
        /// Which of the control's phase times are set (`ControlRecord`'s `Some`s): bit 0 the
        /// start, 1 the high pressure, 2 the ramp, 3 the roll-out.
        pub control_times_set: u32,
        /// `ControlRecord::time_start_s`, s.
        pub time_control_start_s: f32,
        /// `ControlRecord::time_high_pressure_s`, s.
        pub time_high_pressure_s: f32,
        /// `ControlRecord::time_ramp_s`, s.
        pub time_ramp_s: f32,
        /// `ControlRecord::time_rollout_s`, s.
        pub time_rollout_s: f32,
        /// Largest bleed flow, m^3/s (negative).
        pub peak_bleed_flow_m3_s: f32,
        /// When, s.
        pub time_peak_bleed_flow_s: f32,
        /// Largest injection flow, m^3/s.
        pub peak_injection_flow_m3_s: f32,
        /// When, s.
        pub time_peak_injection_flow_s: f32,
        /// Control volume at the end, m^3.
        pub control_volume_m3: f32,
        /// `ControlRecord::strut_energy_residual`.
        pub strut_energy_residual: f32,
        /// Turning points of the ground force, N (`solver::turning`).
        pub ground_turning_n: [f32; MAX_TURNING_POINTS],
        /// Turning points of the strut force, N.
        pub strut_turning_n: [f32; MAX_TURNING_POINTS],
    }
}

impl From<&ground::GroundParams> for wide::GroundParams {
    fn from(g: &ground::GroundParams) -> Self {
        wide::GroundParams {
            touchdown_position_m: g.touchdown_position_m,
            shape: match g.shape {
                ContourShape::Envelope => u64::from(GROUND_SHAPE_ENVELOPE),
                ContourShape::Cosine => u64::from(GROUND_SHAPE_COSINE),
                ContourShape::Table => u64::from(GROUND_SHAPE_TABLE),
            },
            bump_len: g.bump_len as u64,
            contour_len: g.contour_len as u64,
            has_met_at_stroke: u64::from(g.met_at_stroke_m.is_some()),
            met_at_stroke_m: g.met_at_stroke_m.unwrap_or(0.0),
            footprint_half_length_m: g.footprint_half_length_m,
            footprint_centre_share: g.footprint_centre_share,
            wave_len: g.wave_len as u64,
            has_roll_distance: u64::from(g.roll_distance_m.is_some()),
            roll_distance_m: g.roll_distance_m.unwrap_or(0.0),
            platform_half_amplitude_m: g.platform_half_amplitude_m,
            platform_frequency_hz: g.platform_frequency_hz,
            static_start: u64::from(g.static_start),
            _pad1: 0,
            _pad2: 0,
            bump_start_m: g.bumps.map(|b| b.start_m),
            bump_length_m: g.bumps.map(|b| b.length_m),
            bump_height_m: g.bumps.map(|b| b.height_m),
            contour_distance_m: g.contour_distance_m,
            contour_height_m: g.contour_height_m,
            wave_amplitude_m: g.waves.map(|w| w.amplitude_m),
            wave_wavelength_m: g.waves.map(|w| w.wavelength_m),
            wave_frequency_hz: g.waves.map(|w| w.frequency_hz),
            wave_phase_rad: g.waves.map(|w| w.phase_rad),
        }
    }
}

/// Status code of a case the GPU path cannot finish: its build lacks a part it needs, or it was
/// cut short by the adapter's loop limiter even at a budget of one pass a dispatch. The engine
/// computes it on the CPU path (never reported as a status).
pub const STATUS_NEEDS_CPU: u32 = 255;
/// Status code of a case that stopped at its pass budget and left its state in its snapshot, to
/// resume in the next dispatch (never leaves `gpu::runner`). Its `steps` are the passes it ran.
pub const STATUS_SUSPENDED: u32 = 254;
/// Status code of a case whose dispatch lavapipe's loop limiter cut short (65,535 loop passes
/// an invocation, its SIMD neighbours' included): its results are not to be trusted, and it
/// runs again from its last snapshot with a smaller budget (never leaves `gpu::runner`). Its
/// `steps` are the passes it ran before the cut.
pub const STATUS_CUT: u32 = 253;

/// Length of `CaseResult`'s two arrays of tracked metrics: `N_METRICS` rounded up to even, so
/// that the pair keeps the struct a multiple of 16 bytes whatever the number of metrics.
pub const TRACKED_SLOTS: usize = N_METRICS.next_multiple_of(2);

/// The turning points of a result's buffer (a length beyond the buffer is never trusted).
fn turning_points(points: &[f64; MAX_TURNING_POINTS], len: u64, truncated: u64) -> TurningPoints {
    let mut tp =
        TurningPoints { len: (len as usize).min(MAX_TURNING_POINTS), truncated: truncated != 0, ..Default::default() };
    tp.points[..tp.len].copy_from_slice(&points[..tp.len]);
    tp
}

impl From<&model::StrutParams> for wide::StrutParams {
    fn from(p: &model::StrutParams) -> Self {
        // Absent laws are zeros behind their flags (the shader never reads them).
        let wahi =
            p.wahi_discharge.unwrap_or(model::WahiDischarge { orifice_length_m: 0.0, compression_kinetic_heads: 0.0 });
        let no_path = model::SnubberPath { area_m2: 0.0, count: 0.0, length_m: 0.0 };
        let sn = p.snubber.unwrap_or(model::Snubber {
            annulus_area_m2: 0.0,
            compression: no_path,
            extension: no_path,
            discharge_coefficient: None,
        });
        wide::StrutParams {
            hydraulic_area_m2: p.hydraulic_area_m2,
            pneumatic_area_m2: p.pneumatic_area_m2,
            has_extension_orifice: u64::from(p.extension_orifice_area_m2.is_some()),
            extension_orifice_area_m2: p.extension_orifice_area_m2.unwrap_or(0.0),
            discharge_coefficient: p.discharge_coefficient,
            extension_discharge_coefficient: p.extension_discharge_coefficient,
            oil_density_kg_m3: p.oil_density_kg_m3,
            air_volume_m3: p.air_volume_m3,
            air_pressure_abs_pa: p.air_pressure_abs_pa,
            atmospheric_pressure_pa: p.atmospheric_pressure_pa,
            polytropic_exponent: p.polytropic_exponent,
            max_stroke_m: p.max_stroke_m,
            end_stop_stiffness_n_per_m: p.end_stop_stiffness_n_per_m,
            end_stop_damping_n_s_per_m: p.end_stop_damping_n_s_per_m,
            inclination_rad: p.inclination_rad,
            bearing_spacing_m: p.bearing_spacing_m,
            axle_to_lower_bearing_m: p.axle_to_lower_bearing_m,
            upper_bearing_friction: p.upper_bearing_friction,
            lower_bearing_friction: p.lower_bearing_friction,
            upper_bearing_static_friction: p.upper_bearing_static_friction,
            lower_bearing_static_friction: p.lower_bearing_static_friction,
            seal_friction_n: p.seal_friction_n,
            orifice_len: p.orifice.len as u64,
            orifice_diameter_m: p.orifice.diameter_m,
            has_wahi_discharge: u64::from(p.wahi_discharge.is_some()),
            orifice_length_m: wahi.orifice_length_m,
            compression_kinetic_heads: wahi.compression_kinetic_heads,
            oil_viscosity_pa_s: p.oil_viscosity_pa_s,
            has_snubber: u64::from(p.snubber.is_some()),
            snubber_has_discharge_coefficient: u64::from(sn.discharge_coefficient.is_some()),
            snubber_discharge_coefficient: sn.discharge_coefficient.unwrap_or(0.0),
            snubber_annulus_area_m2: sn.annulus_area_m2,
            snubber_compression_area_m2: sn.compression.area_m2,
            snubber_compression_count: sn.compression.count,
            snubber_compression_length_m: sn.compression.length_m,
            snubber_extension_area_m2: sn.extension.area_m2,
            snubber_extension_count: sn.extension.count,
            snubber_extension_length_m: sn.extension.length_m,
            upper_bearing_fit_force_n: p.upper_bearing_fit_force_n,
            lower_bearing_fit_force_n: p.lower_bearing_fit_force_n,
            orifice_stroke_m: p.orifice.stroke_m,
            orifice_area_m2: p.orifice.area_m2,
        }
    }
}

impl From<&model::TireParams> for wide::TireParams {
    fn from(t: &model::TireParams) -> Self {
        let mut g = wide::TireParams::zeroed();
        g.rolling_radius_m = t.rolling_radius_m;
        g.wheel_inertia_kg_m2 = t.wheel_inertia_kg_m2;
        g.skid_friction = t.skid_friction;
        match &t.law {
            TireLaw::Segments { len, loading, breaks_m, hysteresis } => {
                g.law = u64::from(TIRE_LAW_SEGMENTS);
                g.segment_len = *len as u64;
                g.loading_k = loading.map(|seg| seg.k);
                g.loading_z0_m = loading.map(|seg| seg.z0_m);
                g.loading_r = loading.map(|seg| seg.r);
                g.loading_log2_k = loading.map(|seg| seg.ln_k / LN_2);
                g.breaks_m = *breaks_m;
                if let Some(h) = hysteresis {
                    g.has_hysteresis = 1;
                    g.first_unloading_exponent = h.first_unloading_exponent;
                    g.unloading_len = h.len as u64;
                    g.unloading_k = h.unloading.map(|seg| seg.k);
                    g.unloading_z0_m = h.unloading.map(|seg| seg.z0_m);
                    g.unloading_r = h.unloading.map(|seg| seg.r);
                    g.unloading_log2_k = h.unloading.map(|seg| seg.ln_k / LN_2);
                }
            }
            TireLaw::Table { len, deflection_m, force_n } => {
                g.law = u64::from(TIRE_LAW_TABLE);
                g.table_len = *len as u64;
                g.table_deflection_m = *deflection_m;
                g.table_force_n = *force_n;
            }
        }
        g
    }
}

impl From<&model::GearParams> for wide::AirframeParams {
    fn from(g: &model::GearParams) -> Self {
        // An absent part is zeros behind its flag.
        let mut a = wide::AirframeParams::zeroed();
        if let Some(w) = g.wing {
            a.has_wing = 1;
            a.wing_mass_kg = w.mass_kg;
            a.wing_stiffness_n_per_m = w.stiffness_n_per_m;
            a.wing_damping_n_s_per_m = w.damping_n_s_per_m;
        }
        if let Some(fa) = g.fore_aft {
            a.has_fore_aft = 1;
            a.fore_aft_stiffness_n_per_m = fa.stiffness_n_per_m;
            a.fore_aft_damping_n_s_per_m = fa.damping_n_s_per_m;
        }
        a
    }
}

impl From<&Option<model::Brake>> for wide::BrakeParams {
    fn from(b: &Option<model::Brake>) -> Self {
        // An absent brake is zeros behind its flag.
        let Some(b) = b else { return wide::BrakeParams::zeroed() };
        wide::BrakeParams {
            has_brake: 1,
            max_torque_n_m: b.max_torque_n_m,
            apply_time_s: b.apply_time_s,
            rise_time_s: b.rise_time_s,
            peak_friction: b.peak_friction,
            peak_slip: b.peak_slip,
            locked_friction: b.locked_friction,
            antiskid_slip: b.antiskid_slip,
            antiskid_band: b.antiskid_band,
            ..wide::BrakeParams::zeroed()
        }
    }
}

impl From<&Option<model::BandPass>> for wide::BandPassParams {
    fn from(bp: &Option<model::BandPass>) -> Self {
        // An absent valve is zeros behind its flag.
        let Some(bp) = bp else { return wide::BandPassParams::zeroed() };
        let t = &bp.dynamic_volume;
        wide::BandPassParams {
            has_band_pass: 1,
            locked: u64::from(bp.locked),
            bulk_modulus_pa: bp.bulk_modulus_pa,
            control_volume_m3: bp.control_volume_m3,
            inlet_area_m2: bp.inlet_area_m2,
            outlet_area_m2: bp.outlet_area_m2,
            valve_gain_m: bp.valve_gain_m,
            relief_area_m2: bp.relief_area_m2,
            plunger_area_m2: bp.plunger_area_m2,
            plunger_mass_kg: bp.plunger_mass_kg,
            spring_rate_n_per_m: bp.spring_rate_n_per_m,
            preload_n: bp.preload_n,
            plunger_damping_n_s_per_m: bp.plunger_damping_n_s_per_m,
            discharge_coefficient: bp.discharge_coefficient,
            laminar_pressure_pa: bp.laminar_pressure_pa,
            dynamic_volume_len: t.len as u64,
            dynamic_volume_stroke_m: t.stroke_m,
            dynamic_volume_m3: t.volume_m3,
        }
    }
}

impl From<&Option<model::HpChamber>> for wide::HpChamberParams {
    fn from(hp: &Option<model::HpChamber>) -> Self {
        // An absent chamber is zeros behind its flag.
        let Some(hp) = hp else { return wide::HpChamberParams::zeroed() };
        wide::HpChamberParams {
            has_hp_chamber: 1,
            blocked: u64::from(hp.blocked),
            piston_area_m2: hp.piston_area_m2,
            gas_volume_m3: hp.gas_volume_m3,
            precharge_abs_pa: hp.precharge_abs_pa,
            polytropic_exponent: hp.polytropic_exponent,
            contact_stroke_m: hp.contact_stroke_m,
            _pad0: 0,
        }
    }
}

impl From<&Option<model::ActiveControl>> for wide::ActiveControlParams {
    fn from(ac: &Option<model::ActiveControl>) -> Self {
        // An absent control is zeros behind its flag.
        let Some(ac) = ac else { return wide::ActiveControlParams::zeroed() };
        wide::ActiveControlParams {
            has_active_control: 1,
            limit_force_n: ac.limit_force_n,
            tolerance_n: ac.tolerance_n,
            rollout_limit_n: ac.rollout_limit_n,
            rollout_tolerance_n: ac.rollout_tolerance_n,
            ramp_time_s: ac.ramp_time_s,
            designed_impulse_n_s: ac.designed_impulse_n_s,
            bleed_area_m2: ac.bleed_area_m2,
            injection_area_m2: ac.injection_area_m2,
            discharge_coefficient: ac.discharge_coefficient,
            accumulator_pressure_pa: ac.accumulator_pressure_pa,
            reservoir_pressure_pa: ac.reservoir_pressure_pa,
            line_loss_heads: ac.line_loss_heads,
            line_area_m2: ac.line_area_m2,
            head_m: ac.head_m,
            stroke_rate_span_mps: ac.stroke_rate_span_mps,
            force_time_s: ac.force_time_s,
            sensor_omega_rad_s: ac.sensor_omega_rad_s,
            sensor_damping_ratio: ac.sensor_damping_ratio,
            _pad0: 0,
        }
    }
}

impl From<&model::GearParams> for wide::GearParams {
    fn from(g: &model::GearParams) -> Self {
        let m = &g.mass;
        wide::GearParams {
            mass: wide::MassParams { upper_kg: m.upper_kg, lower_kg: m.lower_kg, _pad0: 0, _pad1: 0 },
            strut: (&g.strut).into(),
            tire: (&g.tire).into(),
            airframe: g.into(),
            brake: (&g.brake).into(),
            band_pass: (&g.strut.band_pass).into(),
            hp_chamber: (&g.strut.hp_chamber).into(),
            active_control: (&g.strut.active_control).into(),
            ground: (&g.ground).into(),
        }
    }
}

impl From<&model::GearParams> for GearParams {
    /// The f32 build's gear: the wide one, rounded.
    fn from(g: &model::GearParams) -> Self {
        (&wide::GearParams::from(g)).into()
    }
}

impl wide::CaseParams {
    /// Case `c`, its gear at index `gear` of the gears' buffer.
    pub fn new(c: &CaseInput, gear: u32) -> Self {
        let l = &c.landing;
        let rest = c.gear.ground.static_start.then(|| {
            let st = rollout::static_state(&c.gear, &CaseConstants::new(&c.gear, l));
            (st.stroke_m, st.tire_deflection_m)
        });
        let (rest_stroke_m, rest_tire_deflection_m) = rest.unwrap_or((0.0, 0.0));
        wide::CaseParams {
            landing: wide::LandingConditions {
                sink_rate_mps: l.sink_rate_mps,
                lift_factor: l.lift_factor,
                forward_speed_mps: l.forward_speed_mps,
                _pad0: 0,
            },
            gear: u64::from(gear),
            rest_stroke_m,
            rest_tire_deflection_m,
            _pad2: 0,
        }
    }
}

impl wide::SolverParams {
    /// The options for a dispatch of `case_count` cases, each sampled at `n_samples` times.
    pub fn new(opts: &SolverOptions, case_count: u32, n_samples: u32) -> Self {
        let (method, rtol, dt_s) = match opts.method {
            Method::Dopri5 { rtol } => (METHOD_DOPRI5, rtol, 0.0),
            Method::Rk4 { dt_s } => (METHOD_RK4, 0.0, dt_s),
        };
        wide::SolverParams {
            method: u64::from(method),
            rtol,
            dt_s,
            max_steps: u64::from(opts.max_steps),
            max_time_s: opts.max_time_s,
            max_step_s: opts.max_step_s,
            max_impacts: u64::from(opts.max_impacts),
            case_count: u64::from(case_count),
            exact_flights: u64::from(opts.exact_flights),
            n_samples: u64::from(n_samples),
            resuming: 0,
            probe_passes: 2,
        }
    }
}

impl wide::CaseResult {
    /// Whether the shader handed this case back to the CPU path.
    pub fn needs_cpu(&self) -> bool {
        self.status == u64::from(STATUS_NEEDS_CPU)
    }

    /// The `Outcome` of this result (no history), as `solver::simulate` builds it. A result with
    /// codes the shader never writes is reported as `diverged`, never trusted.
    pub fn to_outcome(&self, case: &CaseInput) -> Outcome {
        let known = Status::ALL.iter().find(|s| **s as u64 == self.status);
        // The shader writes an end reason as its index in `EndReason::ALL`.
        let end = EndReason::ALL.get(self.end_reason as usize);
        let (status, end_reason) = match (known, end) {
            (Some(s), Some(e)) => (*s, *e),
            _ => (Status::Diverged, EndReason::Failure),
        };
        let best: [f64; N_METRICS] = std::array::from_fn(|j| self.best[j]);
        let best_t: [f64; N_METRICS] = std::array::from_fn(|j| self.best_t[j]);
        let peaks = Peaks::from_tracked(&best, &best_t);
        let (ground_load_factor, inertia_load_factor) =
            load_factors(&case.gear, &case.landing, peaks.peak_ground_force_n);
        Outcome {
            status,
            end_reason,
            peaks,
            ground_load_factor,
            inertia_load_factor,
            crossing: (self.crossed != 0).then(|| Crossing {
                load_increment_n: best[metric::CROSSING_INCREMENT],
                strut_increment_n: best[metric::CROSSING_STRUT_INCREMENT],
                pressure_rise_pa: best[metric::CROSSING_PRESSURE_RISE],
                stroke_m: self.crossing_stroke_m,
                time_s: self.crossing_time_s,
            }),
            valve: (self.has_valve != 0).then_some(ValveRecord {
                open_time_s: self.valve_open_time_s,
                openings: self.valve_openings as u32,
                reversals: self.valve_reversals as u32,
            }),
            control: (self.has_control != 0).then(|| {
                let time = |bit: u32, t: f64| (self.control_times_set >> bit & 1 != 0).then_some(t);
                ControlRecord {
                    time_start_s: time(0, self.time_control_start_s),
                    time_high_pressure_s: time(1, self.time_high_pressure_s),
                    time_ramp_s: time(2, self.time_ramp_s),
                    time_rollout_s: time(3, self.time_rollout_s),
                    peak_bleed_flow_m3_s: self.peak_bleed_flow_m3_s,
                    time_peak_bleed_flow_s: self.time_peak_bleed_flow_s,
                    peak_injection_flow_m3_s: self.peak_injection_flow_m3_s,
                    time_peak_injection_flow_s: self.time_peak_injection_flow_s,
                    control_volume_m3: self.control_volume_m3,
                    strut_energy_residual: self.strut_energy_residual,
                }
            }),
            strut_efficiency: self.strut_efficiency,
            energy_error: self.energy_error,
            breakout: (self.broke_out != 0).then_some(Breakout {
                time_s: self.breakout_time_s,
                displacement_m: self.breakout_displacement_m,
                velocity_mps: self.breakout_velocity_mps,
                accel_mps2: self.breakout_accel_mps2,
                ground_force_n: self.breakout_ground_force_n,
            }),
            time_spin_up_s: (self.spun_up != 0).then_some(self.time_spin_up_s),
            impacts: self.impacts as u32,
            end_time_s: self.end_time_s,
            steps: self.steps as u32,
            rejected_steps: self.rejected_steps as u32,
            evaluations: self.evaluations as u32,
            ground_force_turning_points: turning_points(
                &self.ground_turning_n,
                self.ground_turning_len,
                self.ground_turning_truncated,
            ),
            strut_force_turning_points: turning_points(
                &self.strut_turning_n,
                self.strut_turning_len,
                self.strut_turning_truncated,
            ),
            history: Vec::new(),
            samples: Vec::new(),
        }
    }
}

impl wide::SampleRow {
    /// The history row this sample is.
    pub fn to_history_row(&self) -> HistoryRow {
        HistoryRow {
            t_s: self.t_s,
            z1_m: self.z1_m,
            z2_m: self.z2_m,
            v1_mps: self.v1_mps,
            v2_mps: self.v2_mps,
            stroke_m: self.stroke_m,
            stroke_rate_mps: self.stroke_rate_mps,
            ground_force_n: self.ground_force_n,
            drag_force_n: self.drag_force_n,
            strut_force_n: self.strut_force_n,
            hydraulic_force_n: self.hydraulic_force_n,
            air_force_n: self.air_force_n,
            friction_force_n: self.friction_force_n,
            normal_force_n: self.normal_force_n,
            upper_accel_g: self.upper_accel_g,
            lower_accel_g: self.lower_accel_g,
            locked: self.locked,
            fore_aft_deflection_m: self.fore_aft_deflection_m,
            fore_aft_force_n: self.fore_aft_force_n,
            wing_deflection_m: self.wing_deflection_m,
            wing_force_n: self.wing_force_n,
            dynamic_pressure_pa: self.dynamic_pressure_pa,
            control_pressure_pa: self.control_pressure_pa,
            valve_lift_m: self.valve_lift_m,
            control_flow_lpm: self.control_flow_lpm,
            control_volume_l: self.control_volume_l,
            control_phase: self.control_phase,
        }
    }
}
