//! The bad-input corpus of `tests/bad_input/` through the real binary (docs/reference.md, exit 2).
//!
//! Each malformed gear file goes through `touchdown case`, each campaign (and, through its
//! `cases_file`, each cases file) through `touchdown run`. Every one must exit 2 within
//! [`TIMEOUT`] with one message that names the file at fault, the key (or the CSV row, line and
//! column) and the problem, and must leave its output folder exactly as it was: the folder holds
//! a file of the user's and an earlier run's result before the run, and the same bytes after it,
//! with no checkpoint folder. The table below says, per file, which key and which problem: a
//! message that names some other key fails. Inputs that cannot live in git (a named pipe, a
//! device, a file too large to read) are made in a scratch folder by their own test.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The corpus, laid out as `gears/*.toml`, `campaigns/*.toml` and `cases/*` (the cases files,
/// each run through the campaign that names it).
const CORPUS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/bad_input");

/// Files of the table that must not exist: the missing-file cases.
const MISSING: [&str; 1] = ["gears/no_such_gear.toml"];

/// Files of the table that cannot say on a first line what is wrong with them: an empty file,
/// and one in UTF-16.
const UNCOMMENTED: [&str; 3] = ["gears/empty_file.toml", "gears/utf16.toml", "campaigns/campaign_empty_file.toml"];

/// (file run, files the message must name, the key or place it must name followed by ": "
/// ("" for a problem of the whole file), a fragment of the problem).
const CASES: &[(&str, &[&str], &str, &str)] = &[
    (
        "gears/active_control_missing_limit_force.toml",
        &["gears/active_control_missing_limit_force.toml"],
        "strut.active_control.limit_force",
        "missing required key",
    ),
    (
        "gears/active_control_accumulator_above_reservoir.toml",
        &["gears/active_control_accumulator_above_reservoir.toml"],
        "strut.active_control.reservoir_pressure",
        "not above accumulator_pressure",
    ),
    (
        "gears/active_control_enabled_half.toml",
        &["gears/active_control_enabled_half.toml"],
        "strut.active_control.enabled",
        "must be 0 (the passive strut) or 1",
    ),
    (
        "gears/hp_chamber_without_band_pass.toml",
        &["gears/hp_chamber_without_band_pass.toml"],
        "strut.hp_chamber",
        "needs the compressible dynamic chamber",
    ),
    (
        "gears/hp_chamber_blocked_half.toml",
        &["gears/hp_chamber_blocked_half.toml"],
        "strut.hp_chamber.blocked",
        "must be 0 (the oil pushes the piston) or 1",
    ),
    (
        "gears/hp_chamber_missing_contact_stroke.toml",
        &["gears/hp_chamber_missing_contact_stroke.toml"],
        "strut.hp_chamber.contact_stroke",
        "missing required key",
    ),
    (
        "gears/hp_chamber_zero_gas_volume.toml",
        &["gears/hp_chamber_zero_gas_volume.toml"],
        "strut.hp_chamber.gas_volume",
        "must be > 0",
    ),
    (
        "gears/band_pass_missing_inlet_area.toml",
        &["gears/band_pass_missing_inlet_area.toml"],
        "strut.band_pass.inlet_area",
        "missing required key",
    ),
    (
        "gears/band_pass_negative_outlet_area.toml",
        &["gears/band_pass_negative_outlet_area.toml"],
        "strut.band_pass.outlet_area",
        "must be > 0, got \"-0.001 in^2\"",
    ),
    (
        "gears/band_pass_missing_plunger_mass.toml",
        &["gears/band_pass_missing_plunger_mass.toml"],
        "strut.band_pass.plunger_mass",
        "missing required key",
    ),
    (
        "gears/band_pass_preload_without_spring.toml",
        &["gears/band_pass_preload_without_spring.toml"],
        "strut.band_pass.spring_rate",
        "but preload is given",
    ),
    (
        "gears/band_pass_no_seat.toml",
        &["gears/band_pass_no_seat.toml"],
        "strut.band_pass.preload",
        "holds the plunger on its seat",
    ),
    (
        "gears/band_pass_locked_half.toml",
        &["gears/band_pass_locked_half.toml"],
        "strut.band_pass.locked",
        "must be 0 (the valve works) or 1",
    ),
    (
        "gears/band_pass_with_wahi.toml",
        &["gears/band_pass_with_wahi.toml"],
        "strut.discharge_law",
        "cannot be used with the band-pass valve",
    ),
    (
        "campaigns/fatigue_zero_exponent.toml",
        &["campaigns/fatigue_zero_exponent.toml"],
        "fatigue.sn_exponent",
        "must be above 0",
    ),
    (
        "campaigns/fatigue_negative_coefficient.toml",
        &["campaigns/fatigue_negative_coefficient.toml"],
        "fatigue.sn_coefficient",
        "must be above 0",
    ),
    (
        "campaigns/fatigue_missing_reference_stress.toml",
        &["campaigns/fatigue_missing_reference_stress.toml"],
        "fatigue.reference_stress",
        "missing",
    ),
    (
        "campaigns/band_pass_preload_to_zero.toml",
        &["campaigns/band_pass_preload_to_zero.toml", "gears/a3j1-band-pass.toml"],
        "strut.band_pass.preload",
        "holds the plunger on its seat",
    ),
    (
        "campaigns/band_pass_locked_uniform.toml",
        &["campaigns/band_pass_locked_uniform.toml", "gears/a3j1-band-pass.toml"],
        "strut.band_pass.locked",
        "must be 0 (the valve works) or 1",
    ),
    (
        "campaigns/bad_gear_file.toml",
        &["campaigns/bad_gear_file.toml", "gears/zero_upper_mass.toml"],
        "mass.upper",
        "must be > 0, got \"0 lb\"",
    ),
    (
        "campaigns/bad_gear_pin.toml",
        &["campaigns/bad_gear_pin.toml", "gears/pin_wider_than_orifice.toml"],
        "strut.metering_pin.pin_diameter[2]",
        "the pin",
    ),
    (
        "campaigns/proposal_peaked_target.toml",
        &["campaigns/proposal_peaked_target.toml"],
        "inputs.\"sink_rate_mps\".proposal",
        "the input's density is not finite at 0.548308",
    ),
    (
        "campaigns/proposal_too_narrow.toml",
        &["campaigns/proposal_too_narrow.toml"],
        "inputs.\"sink_rate_mps\".proposal",
        "covers [1, 3.658] but the input takes values in [0.1, 3.30329354]",
    ),
    (
        "campaigns/proposal_on_choices.toml",
        &["campaigns/proposal_on_choices.toml"],
        "inputs.\"strut.polytropic_exponent\".proposal",
        "only a continuous input",
    ),
    (
        "campaigns/proposal_bad_parameter.toml",
        &["campaigns/proposal_bad_parameter.toml"],
        "inputs.\"sink_rate_mps\".proposal.maxx",
        "unknown parameter of dist = \"uniform\"; did you mean \"max\"?",
    ),
    (
        "campaigns/bad_name.toml",
        &["campaigns/bad_name.toml"],
        "name",
        "\"my runs/1\" is not a usable name: use letters, digits, '.', ",
    ),
    (
        "campaigns/cases_1e12.toml",
        &["campaigns/cases_1e12.toml"],
        "cases",
        "cases = 1000000000000 is more than one result can hold",
    ),
    (
        "campaigns/cases_9e18.toml",
        &["campaigns/cases_9e18.toml"],
        "cases",
        "cases = 9000000000000000000 is more than one result can hold",
    ),
    (
        "campaigns/cases_bad_case_id.toml",
        &["cases/bad_case_id.csv"],
        "row 1 (line 3), column \"case_id\"",
        "is 2, expected 1: case ids count rows from 0",
    ),
    (
        "campaigns/cases_duplicate_parameter.toml",
        &["cases/duplicate_parameter.csv"],
        "column \"sink_rate_mps\" of the header",
        "sets landing.sink_rate like \"sink_rate\" does: keep one of th",
    ),
    (
        "campaigns/cases_empty_header.toml",
        &["cases/empty_header.csv"],
        "column 2 has no name",
        "head each column with an input key, such as sink_rate_mps",
    ),
    (
        "campaigns/cases_invalid_gear_row.toml",
        &["cases/invalid_gear_row.csv"],
        "row 1 (line 3)",
        "strut.discharge_coefficient: must be in (0, 2], got 3",
    ),
    (
        "campaigns/cases_missing_file.toml",
        &["cases/no_such_cases.csv"],
        "",
        "cannot read the cases file: No such file or directory",
    ),
    (
        "campaigns/cases_missing_unit.toml",
        &["cases/missing_unit.csv"],
        "row 0 (line 2), column \"sink_rate\"",
        "expected a velocity such as \"8.86 ft/s\" or sink_rate_mps = 2",
    ),
    (
        "campaigns/cases_nan_cell.toml",
        &["cases/nan_cell.csv"],
        "row 1 (line 3), column \"sink_rate_mps\"",
        "expected a plain finite number, got \"NaN\"",
    ),
    (
        "campaigns/cases_negative_sink_rate.toml",
        &["cases/negative_sink_rate.csv"],
        "row 1 (line 3)",
        "landing.sink_rate_mps: must be >= 0, got -1",
    ),
    ("campaigns/cases_no_rows.toml", &["cases/no_rows.csv"], "", "has no rows: give one row per case"),
    (
        "campaigns/cases_not_a_number.toml",
        &["cases/not_a_number.csv"],
        "row 1 (line 3), column \"sink_rate_mps\"",
        "expected a plain finite number, got \"fast\"",
    ),
    (
        "campaigns/cases_not_integer.toml",
        &["campaigns/cases_not_integer.toml"],
        "cases",
        "expected a whole number of cases >= 0, such as cases = 100_0",
    ),
    (
        "campaigns/cases_only_case_id.toml",
        &["cases/only_case_id.csv"],
        "",
        "has no input columns: give one column per input key, such as",
    ),
    (
        "campaigns/cases_ragged_row.toml",
        &["cases/ragged_row.csv"],
        "line 3",
        "has 3 cells but the header has 2 columns: give one cell per ",
    ),
    (
        "campaigns/cases_unknown_column.toml",
        &["cases/unknown_column.csv"],
        "column \"sink_rat\" of the header",
        "unknown key; did you mean \"sink_rate\"?",
    ),
    (
        "campaigns/cases_wrong_dimension.toml",
        &["cases/wrong_dimension.csv"],
        "row 1 (line 3), column \"sink_rate\"",
        "expected a velocity such as \"8.86 ft/s\" or sink_rate_mps = 2",
    ),
    (
        "campaigns/cases_wrong_extension.toml",
        &["cases/wrong_extension.txt"],
        "",
        "unknown format: give a .csv or .parquet file",
    ),
    (
        "campaigns/choices_weights_mismatch.toml",
        &["campaigns/choices_weights_mismatch.toml"],
        "inputs.\"sink_rate_mps\".weights",
        "has 3 weights for 2 values: give one weight per value",
    ),
    (
        "campaigns/distribution_not_table.toml",
        &["campaigns/distribution_not_table.toml"],
        "inputs.\"sink_rate_mps\"",
        "expected a table such as { dist = \"uniform\", min = 2.7, max ",
    ),
    (
        "campaigns/duplicate_parameter.toml",
        &["campaigns/duplicate_parameter.toml"],
        "inputs.\"sink_rate_mps\"",
        "sets landing.sink_rate like \"sink_rate\" does: keep one of th",
    ),
    (
        "campaigns/empirical_not_to_one.toml",
        &["campaigns/empirical_not_to_one.toml"],
        "inputs.\"sink_rate_mps\".cumulative",
        "must start at 0 and end at 1",
    ),
    (
        "campaigns/empty_inputs.toml",
        &["campaigns/empty_inputs.toml"],
        "inputs",
        "is empty: give at least one input, such as sink_rate_mps = {",
    ),
    (
        "campaigns/grid_cases_not_multiple.toml",
        &["campaigns/grid_cases_not_multiple.toml"],
        "cases",
        "cases = 8 is not a multiple of the grid size 3: give 3 x the",
    ),
    (
        "campaigns/grid_count_too_large.toml",
        &["campaigns/grid_count_too_large.toml"],
        "inputs.\"sink_rate_mps\".count",
        "grid values are too many",
    ),
    ("campaigns/grids_overflow.toml", &["campaigns/grids_overflow.toml"], "inputs", "more cases than can be counted"),
    (
        "campaigns/inf_parameter.toml",
        &["campaigns/inf_parameter.toml"],
        "inputs.\"strut.discharge_coefficient\".mean",
        "expected a finite number such as 0.9, got inf",
    ),
    (
        "campaigns/inputs_and_cases_file.toml",
        &["campaigns/inputs_and_cases_file.toml"],
        "cases_file",
        "give either [inputs] or cases_file, not both",
    ),
    (
        "campaigns/joint_corner_air_volume.toml",
        &["campaigns/joint_corner_air_volume.toml", "gears/naca1154.toml"],
        "inputs",
        "air volume too small for the stroke",
    ),
    (
        "campaigns/lift_factor_too_high.toml",
        &["campaigns/lift_factor_too_high.toml"],
        "inputs",
        "landing.lift_factor: must be in [0, 2], got 3",
    ),
    (
        "campaigns/min_above_max.toml",
        &["campaigns/min_above_max.toml"],
        "inputs.\"sink_rate_mps\".min",
        "must be below max, got min = 3.5 and max = 1",
    ),
    (
        "campaigns/missing_gear_file.toml",
        &["campaigns/missing_gear_file.toml"],
        "gear",
        "no_such_gear.toml: No such file or directory",
    ),
    (
        "campaigns/missing_gear_key.toml",
        &["campaigns/missing_gear_key.toml"],
        "gear",
        "missing required key: add gear = \"gears/naca1154.toml\"",
    ),
    (
        "campaigns/missing_parameter.toml",
        &["campaigns/missing_parameter.toml"],
        "inputs.\"sink_rate_mps\".max",
        "missing: add max = 2.7",
    ),
    (
        "campaigns/missing_seed.toml",
        &["campaigns/missing_seed.toml"],
        "seed",
        "missing: add seed = <a whole number>, such as seed = 2026121",
    ),
    (
        "campaigns/nan_parameter.toml",
        &["campaigns/nan_parameter.toml"],
        "inputs.\"sink_rate_mps\".max",
        "expected a finite number such as 2.7, got NaN",
    ),
    (
        "campaigns/negative_cases.toml",
        &["campaigns/negative_cases.toml"],
        "cases",
        "expected a whole number of cases >= 0, such as cases = 100_0",
    ),
    (
        "campaigns/negative_sd.toml",
        &["campaigns/negative_sd.toml"],
        "inputs.\"strut.discharge_coefficient\".sd",
        "must be greater than 0, got -0.03",
    ),
    (
        "campaigns/part23_descent_no_wing_loading.toml",
        &["campaigns/part23_descent_no_wing_loading.toml", "campaigns/gears/naca1154.toml"],
        "inputs.\"sink_rate_mps\".dist",
        "has no design.wing_loading: add wing_loading = \"<W/S of the airplane> lb/ft^2\" to its [design] table",
    ),
    (
        "campaigns/part23_descent_not_sink_rate.toml",
        &["campaigns/part23_descent_not_sink_rate.toml"],
        "inputs.\"mass.upper_kg\".dist",
        "\"part23_descent\" is a sink rate, and mass.upper_kg is not one",
    ),
    (
        "campaigns/part23_descent_zero_factor.toml",
        &["campaigns/part23_descent_zero_factor.toml"],
        "inputs.\"sink_rate_mps\".factor",
        "must be greater than 0, got 0",
    ),
    (
        "campaigns/range_reaches_invalid_gear.toml",
        &["campaigns/range_reaches_invalid_gear.toml"],
        "inputs",
        "strut.discharge_coefficient: must be in (0, 2], got 2.4999",
    ),
    (
        "campaigns/regulation_bad_kind.toml",
        &["campaigns/regulation_bad_kind.toml"],
        "regulation.kind",
        "unknown kind \"reserve\"; did you mean \"reserve_energy\"?",
    ),
    (
        "campaigns/regulation_bad_tag.toml",
        &["campaigns/regulation_bad_tag.toml"],
        "regulation.tag",
        "\"verified\" is not a tag: write \"[V]\"",
    ),
    (
        "campaigns/regulation_lift_above_weight.toml",
        &["campaigns/regulation_lift_above_weight.toml"],
        "inputs.\"lift_factor\"",
        "lift / weight ranges from 0.9 to 1.2 in the input, but [regulation] kind = \"limit\" allows from 0 to 1",
    ),
    (
        "campaigns/regulation_missing_rule.toml",
        &["campaigns/regulation_missing_rule.toml"],
        "regulation.rule",
        "missing: add rule = ",
    ),
    (
        "campaigns/regulation_not_table.toml",
        &["campaigns/regulation_not_table.toml"],
        "regulation",
        "expected a table [regulation] with rule, tag and kind, got 25473",
    ),
    (
        "campaigns/regulation_part23_default_lift.toml",
        &["campaigns/regulation_part23_default_lift.toml", "campaigns/gears/naca1154.toml"],
        "regulation.kind",
        "lift / weight is 1 in the lift_factor of",
    ),
    (
        "campaigns/regulation_unknown_key.toml",
        &["campaigns/regulation_unknown_key.toml"],
        "regulation.rulle",
        "unknown key; did you mean \"rule\"?",
    ),
    (
        "campaigns/syntax_error.toml",
        &["campaigns/syntax_error.toml"],
        "line 9, column 1",
        "toml syntax error: missing comma between key-value pairs, ex",
    ),
    (
        "campaigns/tire_exponent_crosses_parallel.toml",
        &["campaigns/tire_exponent_crosses_parallel.toml", "gears/naca1154.toml"],
        "inputs",
        "never meets segment 0",
    ),
    (
        "campaigns/unit_missing_in_input.toml",
        &["campaigns/unit_missing_in_input.toml"],
        "inputs.\"strut.orifice_area\".min",
        "strut.orifice_area is an area and takes a value with a unit ",
    ),
    (
        "campaigns/unknown_distribution.toml",
        &["campaigns/unknown_distribution.toml"],
        "inputs.\"strut.discharge_coefficient\".dist",
        "unknown distribution \"gaussian\"",
    ),
    (
        "campaigns/unknown_input_key.toml",
        &["campaigns/unknown_input_key.toml"],
        "inputs.\"strut.orifce_area\"",
        "unknown key; did you mean \"strut.orifice_area\"?",
    ),
    (
        "campaigns/unknown_parameter.toml",
        &["campaigns/unknown_parameter.toml"],
        "inputs.\"strut.discharge_coefficient\".stdev",
        "unknown parameter of dist = \"normal\"",
    ),
    ("campaigns/unknown_sampling.toml", &["campaigns/unknown_sampling.toml"], "sampling", "unknown sampling \"latin\""),
    (
        "campaigns/unknown_top_key.toml",
        &["campaigns/unknown_top_key.toml"],
        "seeed",
        "unknown key; did you mean \"seed\"?",
    ),
    (
        "campaigns/untruncated_negative_sink_rate.toml",
        &["campaigns/untruncated_negative_sink_rate.toml"],
        "inputs",
        "landing.sink_rate_mps: must be >= 0, got -2.1",
    ),
    (
        "campaigns/wrong_unit_in_input.toml",
        &["campaigns/wrong_unit_in_input.toml"],
        "inputs.\"strut.orifice_area\".min",
        "expected an area such as \"0.08 in^2\" or strut.orifice_area_m",
    ),
    ("campaigns/zero_cases.toml", &["campaigns/zero_cases.toml"], "cases", "cases is 0: give at least one case"),
    (
        "gears/ground_contour_not_level.toml",
        &["gears/ground_contour_not_level.toml"],
        "ground.contour_height",
        "must be 0 at both ends (a bump rises from the deck)",
    ),
    (
        "gears/ground_cosine_with_diameter.toml",
        &["gears/ground_cosine_with_diameter.toml"],
        "ground.bumps[0].diameter",
        "is for a cable (bump_shape = \"cable\"); a cosine bump has a height",
    ),
    (
        "gears/ground_met_beyond_stroke.toml",
        &["gears/ground_met_beyond_stroke.toml"],
        "ground.met_at_stroke",
        "is not below strut.max_stroke (0.1524 m): the strut could never reach it",
    ),
    (
        "gears/ground_waves_without_roll.toml",
        &["gears/ground_waves_without_roll.toml"],
        "ground.roll_distance",
        "a runway of waves has no end of its own",
    ),
    (
        "gears/air_volume_too_small.toml",
        &["gears/air_volume_too_small.toml"],
        "strut.air_volume",
        "air volume too small for the stroke: air_volume \"0.02 ft^3\" ",
    ),
    (
        "gears/axle_below_stroke.toml",
        &["gears/axle_below_stroke.toml"],
        "strut.axle_to_lower_bearing",
        "must exceed max_stroke",
    ),
    (
        "gears/bad_pressure_reference.toml",
        &["gears/bad_pressure_reference.toml"],
        "strut.air_pressure_reference",
        "expected \"absolute\" or \"gauge\", got \"gage\"",
    ),
    (
        "gears/bad_unit_expression.toml",
        &["gears/bad_unit_expression.toml"],
        "strut.orifice_area",
        "cannot read the unit of \"0.0804 in^2/\": it ends with an oper",
    ),
    (
        "gears/bad_unit_power.toml",
        &["gears/bad_unit_power.toml"],
        "strut.hydraulic_area",
        "cannot read the unit of \"0.04708 ft^\": a power needs an inte",
    ),
    (
        "gears/conflicting_forms.toml",
        &["gears/conflicting_forms.toml"],
        "mass.upper",
        "given twice, as upper and as upper_kg",
    ),
    (
        "gears/datetime_value.toml",
        &["gears/datetime_value.toml"],
        "strut.max_stroke",
        "expected a length such as \"12 in\", got 1979-05-27",
    ),
    (
        "gears/discharge_coefficient_too_high.toml",
        &["gears/discharge_coefficient_too_high.toml"],
        "strut.discharge_coefficient",
        "must be in (0, 2], got 2.5",
    ),
    ("gears/empty_name.toml", &["gears/empty_name.toml"], "name", "must not be empty: give the gear a short name"),
    (
        "gears/empty_quantity.toml",
        &["gears/empty_quantity.toml"],
        "strut.air_volume",
        "expected a volume such as \"0.035 ft^3\" or air_volume_m3 = 1.",
    ),
    (
        "gears/inclination_too_large.toml",
        &["gears/inclination_too_large.toml"],
        "strut.inclination",
        "must be between -60 deg and 60 deg, got \"75 deg\"",
    ),
    ("gears/inf_upper_mass.toml", &["gears/inf_upper_mass.toml"], "mass.upper_kg", "must be a finite number, got inf"),
    (
        "gears/lift_factor_too_high.toml",
        &["gears/lift_factor_too_high.toml"],
        "landing.lift_factor",
        "must be in [0, 2], got 3",
    ),
    (
        "gears/loading_not_array.toml",
        &["gears/loading_not_array.toml"],
        "tire.loading",
        "expected an array of tables [{ ... }, ...], got \"78.6e3 lb\"",
    ),
    ("gears/mass_not_table.toml", &["gears/mass_not_table.toml"], "mass", "expected a table ([mass]), got \"2411 lb\""),
    ("gears/missing_orifice.toml", &["gears/missing_orifice.toml"], "strut.orifice_area", "missing required key"),
    (
        "gears/missing_required_key.toml",
        &["gears/missing_required_key.toml"],
        "strut.discharge_coefficient",
        "missing required key",
    ),
    ("gears/missing_tire_table.toml", &["gears/missing_tire_table.toml"], "tire", "missing required key"),
    (
        "gears/missing_unit.toml",
        &["gears/missing_unit.toml"],
        "strut.orifice_area",
        "expected an area such as \"0.08 in^2\" or orifice_area_m2 = 5.",
    ),
    ("gears/name_not_string.toml", &["gears/name_not_string.toml"], "name", "expected a string in quotes, got 1154"),
    (
        "gears/nan_discharge_coefficient.toml",
        &["gears/nan_discharge_coefficient.toml"],
        "strut.discharge_coefficient",
        "must be a finite number, got NaN",
    ),
    (
        "gears/nan_in_quantity_string.toml",
        &["gears/nan_in_quantity_string.toml"],
        "strut.air_volume",
        "\"NaN ft^3\" is not a finite number: give a finite value",
    ),
    (
        "gears/negative_air_pressure.toml",
        &["gears/negative_air_pressure.toml"],
        "strut.air_pressure",
        "must be >= 0, got \"-43.5 psi\"",
    ),
    (
        "gears/negative_friction.toml",
        &["gears/negative_friction.toml"],
        "strut.upper_bearing_friction",
        "must be >= 0, got -0.1",
    ),
    ("gears/negative_lower_mass.toml", &["gears/negative_lower_mass.toml"], "mass.lower_kg", "must be > 0, got -59.4"),
    (
        "gears/negative_pneumatic_area.toml",
        &["gears/negative_pneumatic_area.toml"],
        "strut.pneumatic_area",
        "must be > 0, got \"-0.05761 ft^2\"",
    ),
    (
        "gears/negative_sink_rate.toml",
        &["gears/negative_sink_rate.toml"],
        "landing.sink_rate",
        "must be >= 0, got \"-11.63 ft/s\"",
    ),
    (
        "gears/no_number.toml",
        &["gears/no_number.toml"],
        "strut.max_stroke",
        "expected a length such as \"12 in\" or max_stroke_m = 0.3, got",
    ),
    ("gears/no_such_gear.toml", &["gears/no_such_gear.toml"], "", "cannot read the gear file: No such file"),
    (
        "gears/not_utf8.toml",
        &["gears/not_utf8.toml"],
        "",
        "cannot read the gear file: is not UTF-8 text (byte 104 is not valid): save it as UTF-8",
    ),
    ("gears/orifice_and_pin.toml", &["gears/orifice_and_pin.toml"], "strut.orifice_area", "give either orifice_area"),
    (
        "gears/overflow_in_quantity_string.toml",
        &["gears/overflow_in_quantity_string.toml"],
        "strut.oil_density",
        "\"1e999 slug/ft^3\" is not a finite number: give a finite valu",
    ),
    (
        "gears/pin_as_wide_as_orifice.toml",
        &["gears/pin_as_wide_as_orifice.toml"],
        "strut.metering_pin.pin_diameter[2]",
        "the pin",
    ),
    (
        "gears/pin_both_area_forms.toml",
        &["gears/pin_both_area_forms.toml"],
        "strut.metering_pin.area",
        "give either area",
    ),
    (
        "gears/pin_first_stroke_not_zero.toml",
        &["gears/pin_first_stroke_not_zero.toml"],
        "strut.metering_pin.stroke[0]",
        "the first stroke must be 0, got \"1 in\"",
    ),
    (
        "gears/pin_length_mismatch.toml",
        &["gears/pin_length_mismatch.toml"],
        "strut.metering_pin.area",
        "has 3 points but stroke has 2: give one per stroke",
    ),
    (
        "gears/pin_negative_net_area.toml",
        &["gears/pin_negative_net_area.toml"],
        "strut.metering_pin.area[2]",
        "must be > 0, got \"-0.01 in^2\"",
    ),
    (
        "gears/pin_stroke_not_increasing.toml",
        &["gears/pin_stroke_not_increasing.toml"],
        "strut.metering_pin.stroke[2]",
        "must be strictly increasing, got \"3 in\" after \"4 in\"",
    ),
    (
        "gears/pin_wider_than_orifice.toml",
        &["gears/pin_wider_than_orifice.toml"],
        "strut.metering_pin.pin_diameter[2]",
        "the pin",
    ),
    (
        "gears/plain_number_for_unit_key.toml",
        &["gears/plain_number_for_unit_key.toml"],
        "strut.hydraulic_area",
        "expected an area with a unit such as \"0.08 in^2\", got the pl",
    ),
    (
        "gears/polytropic_exponent_too_high.toml",
        &["gears/polytropic_exponent_too_high.toml"],
        "strut.polytropic_exponent",
        "must be in [0, 2], got 2.5",
    ),
    (
        "gears/rolling_radius_too_large.toml",
        &["gears/rolling_radius_too_large.toml"],
        "tire.rolling_radius",
        "must not exceed half the tire diameter",
    ),
    (
        "gears/si_key_with_string.toml",
        &["gears/si_key_with_string.toml"],
        "strut.max_stroke_m",
        "max_stroke_m takes a plain number in m, got the string \"0.6 ",
    ),
    (
        "gears/syntax_double_equals.toml",
        &["gears/syntax_double_equals.toml"],
        "line 18, column 23",
        "toml syntax error: extra `=`, expected nothing",
    ),
    (
        "gears/syntax_duplicate_key.toml",
        &["gears/syntax_duplicate_key.toml"],
        "line 8, column 1",
        "toml syntax error: duplicate key",
    ),
    (
        "gears/syntax_unclosed_string.toml",
        &["gears/syntax_unclosed_string.toml"],
        "line 6, column 17",
        "toml syntax error: invalid basic string, expected `\"`",
    ),
    (
        "gears/syntax_unclosed_table.toml",
        &["gears/syntax_unclosed_table.toml"],
        "line 9, column 7",
        "toml syntax error: unclosed table, expected `]`",
    ),
    (
        "gears/tire_segments_never_meet.toml",
        &["gears/tire_segments_never_meet.toml"],
        "tire.loading[1]",
        "never meets segment 0 below 10 tire diameters: each segment ",
    ),
    (
        "gears/tire_table_force_decreases.toml",
        &["gears/tire_table_force_decreases.toml"],
        "tire.force[2]",
        "must not decrease, got \"4000 lbf\" after \"5000 lbf\"",
    ),
    (
        "gears/tire_table_not_from_zero.toml",
        &["gears/tire_table_not_from_zero.toml"],
        "tire.deflection",
        "the first point must be",
    ),
    (
        "gears/unknown_key_typo.toml",
        &["gears/unknown_key_typo.toml"],
        "strut.orifce_area",
        "unknown key; did you mean \"orifice_area\"?",
    ),
    ("gears/unknown_key_wrong_table.toml", &["gears/unknown_key_wrong_table.toml"], "strut.sink_rate", "unknown key"),
    ("gears/unknown_si_suffix.toml", &["gears/unknown_si_suffix.toml"], "strut.orifice_area_in2", "unknown key"),
    ("gears/unknown_table.toml", &["gears/unknown_table.toml"], "damper", "unknown key"),
    (
        "gears/unknown_tire_model.toml",
        &["gears/unknown_tire_model.toml"],
        "tire.model",
        "expected \"power_law\" or \"linear\" or \"table\", got \"radial\"",
    ),
    ("gears/unknown_unit.toml", &["gears/unknown_unit.toml"], "tire.diameter", "unknown unit \"inch\" in \"27 inch\""),
    (
        "gears/wrong_dimension.toml",
        &["gears/wrong_dimension.toml"],
        "strut.air_pressure",
        "expected a pressure such as \"90 psi\" or air_pressure_pa = 6.",
    ),
    (
        "gears/wrong_dimension_density.toml",
        &["gears/wrong_dimension_density.toml"],
        "strut.oil_density",
        "expected a density such as \"1.65 slug/ft^3\" or oil_density_k",
    ),
    (
        "gears/zero_end_stop_stiffness.toml",
        &["gears/zero_end_stop_stiffness.toml"],
        "strut.end_stop_stiffness",
        "must be > 0, got \"0 lbf/ft\"",
    ),
    (
        "gears/zero_hydraulic_area.toml",
        &["gears/zero_hydraulic_area.toml"],
        "strut.hydraulic_area_m2",
        "must be > 0, got 0",
    ),
    ("gears/zero_max_stroke.toml", &["gears/zero_max_stroke.toml"], "strut.max_stroke", "must be > 0, got \"0 ft\""),
    (
        "gears/zero_oil_density.toml",
        &["gears/zero_oil_density.toml"],
        "strut.oil_density",
        "must be > 0, got \"0 kg/m^3\"",
    ),
    (
        "gears/zero_orifice_area.toml",
        &["gears/zero_orifice_area.toml"],
        "strut.orifice_area",
        "must be > 0, got \"0 in^2\"",
    ),
    ("gears/zero_tire_diameter.toml", &["gears/zero_tire_diameter.toml"], "tire.diameter", "must be > 0, got \"0 in\""),
    (
        "gears/zero_tire_exponent.toml",
        &["gears/zero_tire_exponent.toml"],
        "tire.loading[0].exponent",
        "must be > 0, got 0",
    ),
    ("gears/zero_upper_mass.toml", &["gears/zero_upper_mass.toml"], "mass.upper", "must be > 0, got \"0 lb\""),
    (
        "gears/wahi_missing_viscosity.toml",
        &["gears/wahi_missing_viscosity.toml"],
        "strut.oil_viscosity",
        "add oil_viscosity",
    ),
    (
        "gears/wahi_with_discharge_coefficient.toml",
        &["gears/wahi_with_discharge_coefficient.toml"],
        "strut.discharge_coefficient",
        "is not used with discharge_law = \"wahi\"",
    ),
    (
        "gears/wahi_pin_by_area.toml",
        &["gears/wahi_pin_by_area.toml"],
        "strut.metering_pin.area",
        "needs the orifice's hydraulic diameter",
    ),
    (
        "gears/pin_clearance_wider_than_orifice.toml",
        &["gears/pin_clearance_wider_than_orifice.toml"],
        "strut.metering_pin.clearance[3]",
        "exceeds the orifice_diameter",
    ),
    (
        "gears/snubber_fractional_count.toml",
        &["gears/snubber_fractional_count.toml"],
        "strut.snubber.extension_orifice_count",
        "must be a whole number of holes",
    ),
    (
        "gears/snubber_holes_larger_than_annulus.toml",
        &["gears/snubber_holes_larger_than_annulus.toml"],
        "strut.snubber.annulus_area",
        "must exceed the snubber's orifice areas",
    ),
    (
        "gears/wing_mass_not_below_upper.toml",
        &["gears/wing_mass_not_below_upper.toml"],
        "wing.mass",
        "must be less than mass.upper (1094 kg)",
    ),
    ("gears/wing_zero_stiffness.toml", &["gears/wing_zero_stiffness.toml"], "wing.stiffness", "must be > 0"),
    (
        "gears/wing_stiffness_without_unit.toml",
        &["gears/wing_stiffness_without_unit.toml"],
        "wing.stiffness",
        "use stiffness_n_per_m for a number in N/m",
    ),
    ("gears/fore_aft_two_dampings.toml", &["gears/fore_aft_two_dampings.toml"], "fore_aft.damping_ratio", "not both"),
    (
        "gears/fore_aft_negative_damping_ratio.toml",
        &["gears/fore_aft_negative_damping_ratio.toml"],
        "fore_aft.damping_ratio",
        "must be >= 0, got -0.05",
    ),
    (
        "gears/fore_aft_missing_stiffness.toml",
        &["gears/fore_aft_missing_stiffness.toml"],
        "fore_aft.stiffness",
        "add stiffness",
    ),
    (
        "gears/negative_fit_force.toml",
        &["gears/negative_fit_force.toml"],
        "strut.upper_bearing_fit_force",
        "must be >= 0, got \"-500 N\"",
    ),
    // A second corpus, across every section of the gear file, every key of the campaign
    // file and the ways a cases file goes wrong.
    (
        "gears/deeply_nested_array.toml",
        &["gears/deeply_nested_array.toml"],
        "line 3, column 85",
        "toml syntax error: cannot recurse further; max recursion dep",
    ),
    (
        "gears/description_number.toml",
        &["gears/description_number.toml"],
        "description",
        "expected a string in quotes, got 5",
    ),
    (
        "gears/design_limit_load_factor_negative.toml",
        &["gears/design_limit_load_factor_negative.toml"],
        "design.limit_load_factor",
        "must be > 0, got -3",
    ),
    (
        "gears/design_ultimate_force_nan.toml",
        &["gears/design_ultimate_force_nan.toml"],
        "design.ultimate_ground_force_n",
        "must be a finite number, got NaN",
    ),
    (
        "gears/design_unknown_key.toml",
        &["gears/design_unknown_key.toml"],
        "design.limit_load",
        "unknown key; did you mean \"limit_load_factor\"?",
    ),
    (
        "gears/design_unknown_load_factor.toml",
        &["gears/design_unknown_load_factor.toml"],
        "design.load_factor",
        "\"gravity\" is not a load factor: write \"inertia\" (n_ground + ",
    ),
    (
        "gears/design_wing_loading_force.toml",
        &["gears/design_wing_loading_force.toml"],
        "design.wing_loading",
        "expected a pressure such as \"90 psi\" or wing_loading_pa = 6.",
    ),
    (
        "gears/empty_file.toml",
        &["gears/empty_file.toml"],
        "name",
        "missing required key; add name = \"<short name of the gear>\" ",
    ),
    (
        "gears/fore_aft_damping_wrong_unit.toml",
        &["gears/fore_aft_damping_wrong_unit.toml"],
        "fore_aft.damping",
        "expected a damping coefficient such as \"100 lbf*s/ft\" or dam",
    ),
    (
        "gears/fore_aft_empty_table.toml",
        &["gears/fore_aft_empty_table.toml"],
        "fore_aft.stiffness",
        "missing required key; add stiffness = \"21.3e3 lbf/ft\" or sti",
    ),
    (
        "gears/fore_aft_stiffness_negative.toml",
        &["gears/fore_aft_stiffness_negative.toml"],
        "fore_aft.stiffness",
        "must be > 0, got \"-5.28e5 N/m\"",
    ),
    (
        "gears/fore_aft_unknown_key.toml",
        &["gears/fore_aft_unknown_key.toml"],
        "fore_aft.mass",
        "unknown key; did you mean \"wing.mass\" (it belongs in [wing])",
    ),
    (
        "gears/ground_bump_without_position.toml",
        &["gears/ground_bump_without_position.toml"],
        "ground.bumps[0].position",
        "missing required key; add position = \"12 in\" or position_m =",
    ),
    (
        "gears/ground_bumps_not_array.toml",
        &["gears/ground_bumps_not_array.toml"],
        "ground.bumps",
        "expected an array of tables [{ ... }, ...], got \"cable\"",
    ),
    (
        "gears/ground_centre_share_above_one.toml",
        &["gears/ground_centre_share_above_one.toml"],
        "ground.footprint_centre_share",
        "must be in (0, 1], got 1.5",
    ),
    ("gears/ground_five_bumps.toml", &["gears/ground_five_bumps.toml"], "ground.bumps", "at most 4 bumps, got 5"),
    (
        "gears/ground_negative_roll_distance.toml",
        &["gears/ground_negative_roll_distance.toml"],
        "ground.roll_distance",
        "must be > 0, got \"-60 m\"",
    ),
    (
        "gears/ground_platform_negative_amplitude.toml",
        &["gears/ground_platform_negative_amplitude.toml"],
        "ground.platform.half_amplitude",
        "must be > 0, got \"-0.0254 m\"",
    ),
    (
        "gears/ground_platform_no_frequency.toml",
        &["gears/ground_platform_no_frequency.toml"],
        "ground.platform.frequency_hz",
        "missing required key",
    ),
    (
        "gears/ground_start_unknown.toml",
        &["gears/ground_start_unknown.toml"],
        "ground.start",
        "expected \"contact\" (first tire contact at the sink rate) or \"static\"",
    ),
    (
        "gears/ground_static_with_sink_rate.toml",
        &["gears/ground_static_with_sink_rate.toml"],
        "landing.sink_rate",
        "must be 0 with [ground] start = \"static\"",
    ),
    (
        "gears/ground_static_at_preload.toml",
        &["gears/ground_static_at_preload.toml"],
        "landing.lift_factor",
        "at or below its preload 1063 N: the strut would rest topped out",
    ),
    (
        "gears/ground_static_bottomed.toml",
        &["gears/ground_static_bottomed.toml"],
        "landing.lift_factor",
        "more than its air spring holds within strut.max_stroke (0.1829 m): the strut would rest bottomed",
    ),
    (
        "gears/ground_roughness_wavelengths_reversed.toml",
        &["gears/ground_roughness_wavelengths_reversed.toml"],
        "ground.roughness.max_wavelength",
        "must exceed min_wavelength (500 m), got \"50 m\"",
    ),
    (
        "gears/ground_roughness_zero_sinusoids.toml",
        &["gears/ground_roughness_zero_sinusoids.toml"],
        "ground.roughness.sinusoids",
        "must be in [1, 16], got 0",
    ),
    (
        "gears/ground_unknown_bump_shape.toml",
        &["gears/ground_unknown_bump_shape.toml"],
        "ground.bump_shape",
        "expected \"cable\", \"cosine\" or \"table\", got \"square\"",
    ),
    (
        "gears/ground_unknown_key.toml",
        &["gears/ground_unknown_key.toml"],
        "ground.bump",
        "unknown key; did you mean \"bumps\"?",
    ),
    (
        "gears/ground_wave_negative_wavelength.toml",
        &["gears/ground_wave_negative_wavelength.toml"],
        "ground.waves[0].wavelength",
        "must be > 0, got \"-10 m\"",
    ),
    (
        "gears/landing_forward_speed_negative.toml",
        &["gears/landing_forward_speed_negative.toml"],
        "landing.forward_speed",
        "must be >= 0, got \"-10 ft/s\"",
    ),
    (
        "gears/landing_lift_factor_negative.toml",
        &["gears/landing_lift_factor_negative.toml"],
        "landing.lift_factor",
        "must be in [0, 2], got -0.5",
    ),
    (
        "gears/landing_sink_rate_pressure.toml",
        &["gears/landing_sink_rate_pressure.toml"],
        "landing.sink_rate",
        "expected a velocity such as \"8.86 ft/s\" or sink_rate_mps = 2",
    ),
    (
        "gears/landing_unknown_key.toml",
        &["gears/landing_unknown_key.toml"],
        "landing.sinkrate",
        "unknown key; did you mean \"sink_rate\"?",
    ),
    (
        "gears/latin1_in_comment.toml",
        &["gears/latin1_in_comment.toml"],
        "",
        "cannot read the gear file: is not UTF-8 text (byte 22 is not",
    ),
    (
        "gears/mass_duplicate_table.toml",
        &["gears/mass_duplicate_table.toml"],
        "line 33, column 2",
        "toml syntax error: duplicate key `mass`: give each key once",
    ),
    (
        "gears/mass_empty_table.toml",
        &["gears/mass_empty_table.toml"],
        "mass.upper",
        "missing required key; add upper = \"2411 lb\" or upper_kg = 10",
    ),
    (
        "gears/mass_lower_nan_string.toml",
        &["gears/mass_lower_nan_string.toml"],
        "mass.lower",
        "\"nan lb\" is not a finite number: give a finite value",
    ),
    (
        "gears/mass_lower_negative_string.toml",
        &["gears/mass_lower_negative_string.toml"],
        "mass.lower",
        "must be > 0, got \"-131 lb\"",
    ),
    (
        "gears/mass_unknown_key.toml",
        &["gears/mass_unknown_key.toml"],
        "mass.middle",
        "unknown key; remove it or check its spelling and table",
    ),
    (
        "gears/mass_upper_array.toml",
        &["gears/mass_upper_array.toml"],
        "mass.upper",
        "expected a mass such as \"2411 lb\", got an array",
    ),
    (
        "gears/mass_upper_boolean.toml",
        &["gears/mass_upper_boolean.toml"],
        "mass.upper",
        "expected a mass such as \"2411 lb\", got true",
    ),
    (
        "gears/mass_upper_inf_literal.toml",
        &["gears/mass_upper_inf_literal.toml"],
        "mass.upper_kg",
        "must be a finite number, got inf",
    ),
    (
        "gears/mass_upper_integer_overflow.toml",
        &["gears/mass_upper_integer_overflow.toml"],
        "line 6, column 12",
        "toml syntax error: integer out of range: TOML integers lie b",
    ),
    (
        "gears/mass_upper_negative_inf.toml",
        &["gears/mass_upper_negative_inf.toml"],
        "mass.upper_kg",
        "must be a finite number, got -inf",
    ),
    (
        "gears/mass_upper_wrong_dimension.toml",
        &["gears/mass_upper_wrong_dimension.toml"],
        "mass.upper",
        "expected a mass such as \"2411 lb\" or upper_kg = 1094, got \"2",
    ),
    (
        "gears/nul_byte.toml",
        &["gears/nul_byte.toml"],
        "line 2, column 15",
        "toml syntax error: invalid basic string, expected non-double",
    ),
    (
        "gears/only_comments.toml",
        &["gears/only_comments.toml"],
        "name",
        "missing required key; add name = \"<short name of the gear>\" ",
    ),
    (
        "gears/pin_area_nan.toml",
        &["gears/pin_area_nan.toml"],
        "strut.metering_pin.area[1]",
        "\"nan in^2\" is not a finite number: give a finite value",
    ),
    (
        "gears/pin_area_wrong_dimension.toml",
        &["gears/pin_area_wrong_dimension.toml"],
        "strut.metering_pin.area[0]",
        "expected an area such as \"0.08 in^2\" or area_m2 = 5.2e-5, go",
    ),
    (
        "gears/pin_diameter_without_orifice.toml",
        &["gears/pin_diameter_without_orifice.toml"],
        "strut.metering_pin.orifice_diameter",
        "missing required key; add orifice_diameter = \"12 in\" or orif",
    ),
    (
        "gears/pin_empty_arrays.toml",
        &["gears/pin_empty_arrays.toml"],
        "strut.metering_pin.stroke",
        "needs 2 to 16 points, got 0",
    ),
    (
        "gears/pin_empty_table.toml",
        &["gears/pin_empty_table.toml"],
        "strut.metering_pin.stroke",
        "missing required key; add stroke = [\"12 in\", ...] or stroke_",
    ),
    (
        "gears/pin_stroke_not_array.toml",
        &["gears/pin_stroke_not_array.toml"],
        "strut.metering_pin.stroke",
        "expected an array such as stroke = [\"12 in\", ...], got \"0 in",
    ),
    (
        "gears/pin_unknown_key.toml",
        &["gears/pin_unknown_key.toml"],
        "strut.metering_pin.areas",
        "unknown key; did you mean \"area\"?",
    ),
    (
        "gears/snubber_constant_without_cd.toml",
        &["gears/snubber_constant_without_cd.toml"],
        "strut.snubber.discharge_coefficient",
        "missing required key; add discharge_coefficient = <a number ",
    ),
    (
        "gears/snubber_empty_table.toml",
        &["gears/snubber_empty_table.toml"],
        "strut.snubber.annulus_area",
        "missing required key; add annulus_area = \"0.08 in^2\" or annu",
    ),
    (
        "gears/snubber_merritt_without_viscosity.toml",
        &["gears/snubber_merritt_without_viscosity.toml"],
        "strut.oil_viscosity",
        "missing required key; add oil_viscosity = \"12 cP\" or oil_kin",
    ),
    (
        "gears/snubber_negative_annulus.toml",
        &["gears/snubber_negative_annulus.toml"],
        "strut.snubber.annulus_area",
        "must be > 0, got \"-2.0 in^2\"",
    ),
    (
        "gears/snubber_unknown_key.toml",
        &["gears/snubber_unknown_key.toml"],
        "strut.snubber.annulus",
        "unknown key; did you mean \"annulus_area\"?",
    ),
    (
        "gears/snubber_unknown_law.toml",
        &["gears/snubber_unknown_law.toml"],
        "strut.snubber.discharge_law",
        "expected \"merritt\" or \"constant\", got \"orifice\"",
    ),
    (
        "gears/strut_air_pressure_nan_literal.toml",
        &["gears/strut_air_pressure_nan_literal.toml"],
        "strut.air_pressure_pa",
        "must be a finite number, got NaN",
    ),
    (
        "gears/strut_air_volume_inf_literal.toml",
        &["gears/strut_air_volume_inf_literal.toml"],
        "strut.air_volume_m3",
        "must be a finite number, got inf",
    ),
    (
        "gears/strut_atmospheric_negative.toml",
        &["gears/strut_atmospheric_negative.toml"],
        "strut.atmospheric_pressure",
        "must be >= 0, got \"-1 psi\"",
    ),
    (
        "gears/strut_bearing_spacing_negative.toml",
        &["gears/strut_bearing_spacing_negative.toml"],
        "strut.bearing_spacing",
        "must be > 0, got \"-0.55 ft\"",
    ),
    (
        "gears/strut_both_viscosities.toml",
        &["gears/strut_both_viscosities.toml"],
        "strut.oil_viscosity",
        "give either oil_viscosity (dynamic) or oil_kinematic_viscosi",
    ),
    (
        "gears/strut_discharge_coefficient_string.toml",
        &["gears/strut_discharge_coefficient_string.toml"],
        "strut.discharge_coefficient",
        "expected a plain number, got \"0.9\"",
    ),
    (
        "gears/strut_discharge_coefficient_zero.toml",
        &["gears/strut_discharge_coefficient_zero.toml"],
        "strut.discharge_coefficient",
        "must be in (0, 2], got 0",
    ),
    (
        "gears/strut_dotted_key_redefined.toml",
        &["gears/strut_dotted_key_redefined.toml"],
        "line 10, column 2",
        "toml syntax error: duplicate key `strut`: give each key once",
    ),
    (
        "gears/strut_empty_table.toml",
        &["gears/strut_empty_table.toml"],
        "strut.hydraulic_area",
        "missing required key; add hydraulic_area = \"0.08 in^2\" or hy",
    ),
    (
        "gears/strut_end_stop_damping_force.toml",
        &["gears/strut_end_stop_damping_force.toml"],
        "strut.end_stop_damping",
        "expected a damping coefficient such as \"100 lbf*s/ft\" or end",
    ),
    (
        "gears/strut_end_stop_stiffness_nan.toml",
        &["gears/strut_end_stop_stiffness_nan.toml"],
        "strut.end_stop_stiffness",
        "\"NaN lbf/ft\" is not a finite number: give a finite value",
    ),
    (
        "gears/strut_extension_cd_too_high.toml",
        &["gears/strut_extension_cd_too_high.toml"],
        "strut.extension_discharge_coefficient",
        "must be in (0, 2], got 3",
    ),
    (
        "gears/strut_extension_orifice_zero.toml",
        &["gears/strut_extension_orifice_zero.toml"],
        "strut.extension_orifice_area",
        "must be > 0, got \"0 in^2\"",
    ),
    (
        "gears/strut_hydraulic_area_volume.toml",
        &["gears/strut_hydraulic_area_volume.toml"],
        "strut.hydraulic_area",
        "expected an area such as \"0.08 in^2\" or hydraulic_area_m2 = ",
    ),
    (
        "gears/strut_inclination_length.toml",
        &["gears/strut_inclination_length.toml"],
        "strut.inclination",
        "expected an angle such as \"3 deg\" or inclination_rad = 0.052",
    ),
    (
        "gears/strut_max_stroke_huge.toml",
        &["gears/strut_max_stroke_huge.toml"],
        "strut.air_volume",
        "air volume too small for the stroke: air_volume \"0.03545 ft^",
    ),
    (
        "gears/strut_max_stroke_negative_si.toml",
        &["gears/strut_max_stroke_negative_si.toml"],
        "strut.max_stroke_m",
        "must be > 0, got -0.18",
    ),
    ("gears/strut_not_table.toml", &["gears/strut_not_table.toml"], "strut", "expected a table ([strut]), got 5"),
    (
        "gears/strut_oil_density_negative_si.toml",
        &["gears/strut_oil_density_negative_si.toml"],
        "strut.oil_density_kg_m3",
        "must be > 0, got -850",
    ),
    (
        "gears/strut_oil_viscosity_pressure.toml",
        &["gears/strut_oil_viscosity_pressure.toml"],
        "strut.oil_viscosity",
        "expected a dynamic viscosity such as \"12 cP\" or oil_viscosit",
    ),
    (
        "gears/strut_polytropic_negative.toml",
        &["gears/strut_polytropic_negative.toml"],
        "strut.polytropic_exponent",
        "must be in [0, 2], got -1.12",
    ),
    (
        "gears/strut_polytropic_string.toml",
        &["gears/strut_polytropic_string.toml"],
        "strut.polytropic_exponent",
        "expected a plain number, got \"1.12\"",
    ),
    (
        "gears/strut_pressure_reference_number.toml",
        &["gears/strut_pressure_reference_number.toml"],
        "strut.air_pressure_reference",
        "expected a string in quotes, got 1",
    ),
    (
        "gears/strut_seal_friction_negative.toml",
        &["gears/strut_seal_friction_negative.toml"],
        "strut.seal_friction",
        "must be >= 0, got \"-10 lbf\"",
    ),
    (
        "gears/strut_static_friction_negative.toml",
        &["gears/strut_static_friction_negative.toml"],
        "strut.upper_bearing_static_friction",
        "must be >= 0, got -0.1",
    ),
    (
        "gears/strut_unknown_discharge_law.toml",
        &["gears/strut_unknown_discharge_law.toml"],
        "strut.discharge_law",
        "expected \"constant\" or \"wahi\", got \"bernoulli\"",
    ),
    (
        "gears/strut_unknown_key.toml",
        &["gears/strut_unknown_key.toml"],
        "strut.air_pressure_ref",
        "unknown key; did you mean \"air_pressure_reference\"?",
    ),
    (
        "gears/tire_coefficient_wrong_unit.toml",
        &["gears/tire_coefficient_wrong_unit.toml"],
        "tire.loading[0].coefficient",
        "expected a force such as \"1000 lbf\" or coefficient_n = 4448,",
    ),
    (
        "gears/tire_diameter_negative.toml",
        &["gears/tire_diameter_negative.toml"],
        "tire.diameter",
        "must be > 0, got \"-27 in\"",
    ),
    (
        "gears/tire_empty_loading.toml",
        &["gears/tire_empty_loading.toml"],
        "tire.loading",
        "needs 1 to 4 segments, got 0",
    ),
    (
        "gears/tire_empty_table.toml",
        &["gears/tire_empty_table.toml"],
        "tire.model",
        "missing required key; add model = \"power_law\" or \"linear\" or",
    ),
    (
        "gears/tire_exponent_string.toml",
        &["gears/tire_exponent_string.toml"],
        "tire.loading[0].exponent",
        "expected a plain number, got \"1.34\"",
    ),
    (
        "gears/tire_hysteresis_unknown_key.toml",
        &["gears/tire_hysteresis_unknown_key.toml"],
        "tire.hysteresis.first_unloading",
        "unknown key; did you mean \"first_unloading_exponent\"?",
    ),
    (
        "gears/tire_model_number.toml",
        &["gears/tire_model_number.toml"],
        "tire.model",
        "expected a string in quotes, got 3",
    ),
    (
        "gears/tire_rolling_radius_negative.toml",
        &["gears/tire_rolling_radius_negative.toml"],
        "tire.rolling_radius",
        "must be > 0, got \"-12.5 in\"",
    ),
    (
        "gears/tire_segment_not_table.toml",
        &["gears/tire_segment_not_table.toml"],
        "tire.loading[1]",
        "expected a table { ... }, got 2.8",
    ),
    (
        "gears/tire_skid_friction_negative.toml",
        &["gears/tire_skid_friction_negative.toml"],
        "tire.skid_friction",
        "must be >= 0, got -0.5",
    ),
    (
        "gears/tire_table_lengths_differ.toml",
        &["gears/tire_table_lengths_differ.toml"],
        "tire.force",
        "has 2 points but deflection has 3: give one force per deflec",
    ),
    (
        "gears/tire_table_with_loading.toml",
        &["gears/tire_table_with_loading.toml"],
        "tire.loading",
        "is for model = \"power_law\" or \"linear\"; a \"table\" tire takes",
    ),
    (
        "gears/tire_wheel_inertia_mass.toml",
        &["gears/tire_wheel_inertia_mass.toml"],
        "tire.wheel_inertia",
        "expected a moment of inertia such as \"0.5 slug*ft^2\" or whee",
    ),
    (
        "gears/top_level_unknown.toml",
        &["gears/top_level_unknown.toml"],
        "gear",
        "unknown key; remove it or check its spelling and table",
    ),
    (
        "gears/unclosed_inline_table.toml",
        &["gears/unclosed_inline_table.toml"],
        "line 27, column 1",
        "toml syntax error: invalid inline table element, expected ke",
    ),
    ("gears/utf16.toml", &["gears/utf16.toml"], "", "cannot read the gear file: is not UTF-8 text (byte 0 is not "),
    (
        "gears/wing_damping_ratio_nan.toml",
        &["gears/wing_damping_ratio_nan.toml"],
        "wing.damping_ratio",
        "must be a finite number, got NaN",
    ),
    (
        "gears/wing_empty_table.toml",
        &["gears/wing_empty_table.toml"],
        "wing.mass",
        "missing required key; add mass = \"2411 lb\" or mass_kg = 1094",
    ),
    ("gears/wing_mass_negative.toml", &["gears/wing_mass_negative.toml"], "wing.mass", "must be > 0, got \"-250 kg\""),
    (
        "gears/wing_stiffness_force.toml",
        &["gears/wing_stiffness_force.toml"],
        "wing.stiffness",
        "expected a stiffness such as \"21.3e3 lbf/ft\" or stiffness_n_",
    ),
    (
        "gears/wing_unknown_key.toml",
        &["gears/wing_unknown_key.toml"],
        "wing.frequency",
        "unknown key; remove it or check its spelling and table",
    ),
    (
        "campaigns/bom_inside_file.toml",
        &["campaigns/bom_inside_file.toml"],
        "line 2, column 1",
        "toml syntax error: invalid unquoted key, expected letters, n",
    ),
    (
        "campaigns/campaign_empty_file.toml",
        &["campaigns/campaign_empty_file.toml"],
        "name",
        "missing required key: add name = \"my-campaign\"",
    ),
    (
        "campaigns/campaign_not_utf8.toml",
        &["campaigns/campaign_not_utf8.toml"],
        "",
        "cannot read the campaign file: is not UTF-8 text (byte 20 is",
    ),
    (
        "campaigns/cases_binary_column_parquet.toml",
        &["cases/binary_column.parquet"],
        "column \"sink_rate_mps\"",
        "unsupported type Binary: give Float64, Float32, Int64, Int32",
    ),
    (
        "campaigns/cases_blank_cell.toml",
        &["cases/blank_cell.csv"],
        "row 1 (line 3), column \"sink_rate_mps\"",
        "expected a plain finite number, got \"\"",
    ),
    (
        "campaigns/cases_bom_unknown_column.toml",
        &["cases/bom_unknown_column.csv"],
        "column \"sink_rat\" of the header",
        "sink_rat: unknown key; did you mean \"sink_rate\"?",
    ),
    (
        "campaigns/cases_boolean.toml",
        &["campaigns/cases_boolean.toml"],
        "cases",
        "expected a whole number of cases >= 0, such as cases = 100_0",
    ),
    (
        "campaigns/cases_boolean_column_parquet.toml",
        &["cases/boolean_column.parquet"],
        "column \"sink_rate_mps\"",
        "unsupported type Boolean: give Float64, Float32, Int64, Int3",
    ),
    (
        "campaigns/cases_case_id_from_one.toml",
        &["cases/case_id_from_one.csv"],
        "row 0 (line 2), column \"case_id\"",
        "is 1, expected 0: case ids count rows from 0 (or drop the co",
    ),
    (
        "campaigns/cases_case_id_negative.toml",
        &["cases/case_id_negative.csv"],
        "row 0 (line 2), column \"case_id\"",
        "is -1, expected 0: case ids count rows from 0 (or drop the c",
    ),
    (
        "campaigns/cases_case_id_text.toml",
        &["cases/case_id_text.csv"],
        "row 0 (line 2), column \"case_id\"",
        "expected a plain finite number, got \"first\"",
    ),
    (
        "campaigns/cases_csv_named_parquet_parquet.toml",
        &["cases/csv_named_parquet.parquet"],
        "",
        "is not a readable Parquet file: Parquet error: Invalid Parqu",
    ),
    (
        "campaigns/cases_date_column_parquet.toml",
        &["cases/date_column.parquet"],
        "column \"sink_rate_mps\"",
        "unsupported type Date32: give Float64, Float32, Int64, Int32",
    ),
    (
        "campaigns/cases_dictionary_column_parquet.toml",
        &["cases/dictionary_column.parquet"],
        "column \"sink_rate_mps\"",
        "unsupported type Dictionary(Int32, Utf8): give Float64, Floa",
    ),
    (
        "campaigns/cases_duplicate_column.toml",
        &["cases/duplicate_column.csv"],
        "columns 1 and 2 of the header are both \"sink_rate_mps\"",
        "keep one of them",
    ),
    (
        "campaigns/cases_empty_file.toml",
        &["cases/empty_file.csv"],
        "",
        "has no columns: give a header of input keys, such as sink_ra",
    ),
    (
        "campaigns/cases_empty_parquet.toml",
        &["cases/empty.parquet"],
        "",
        "is not a readable Parquet file: EOF: Parquet file too small.",
    ),
    (
        "campaigns/cases_file_empty_string.toml",
        &["campaigns/cases_file_empty_string.toml"],
        "cases_file",
        "is empty: give the file's path, relative to the campaign fil",
    ),
    (
        "campaigns/cases_file_number.toml",
        &["campaigns/cases_file_number.toml"],
        "cases_file",
        "expected a string in quotes, got 5",
    ),
    (
        "campaigns/cases_file_rows_mismatch.toml",
        &["campaigns/cases_file_rows_mismatch.toml", "cases/ok.csv"],
        "cases",
        "is 5 but campaigns/../cases/ok.csv has 1 row: remove cases o",
    ),
    (
        "campaigns/cases_float_exponent.toml",
        &["campaigns/cases_float_exponent.toml"],
        "cases",
        "expected a whole number of cases >= 0, such as cases = 100_000, got 1000.0",
    ),
    (
        "campaigns/cases_header_only_with_case_id.toml",
        &["cases/header_only_with_case_id.csv"],
        "",
        "has no rows: give one row per case",
    ),
    (
        "campaigns/cases_hex_number.toml",
        &["cases/hex_number.csv"],
        "row 0 (line 2), column \"sink_rate_mps\"",
        "expected a plain finite number, got \"0x2\"",
    ),
    (
        "campaigns/cases_inf_cell.toml",
        &["cases/inf_cell.csv"],
        "row 1 (line 3), column \"sink_rate_mps\"",
        "expected a plain finite number, got \"inf\"",
    ),
    (
        "campaigns/cases_list_column_parquet.toml",
        &["cases/list_column.parquet"],
        "column \"sink_rate_mps\"",
        "unsupported type List(Float64, field: 'element'): give Float",
    ),
    (
        "campaigns/cases_nan_cell_parquet.toml",
        &["cases/nan_cell.parquet"],
        "row 1, column \"sink_rate_mps\"",
        "must be a finite number, got NaN",
    ),
    (
        "campaigns/cases_negative_mass_column.toml",
        &["cases/negative_mass_column.csv"],
        "row 1 (line 3)",
        "the gear reader says: campaigns/../../../campaigns/gears/nac",
    ),
    (
        "campaigns/cases_no_columns_parquet.toml",
        &["cases/no_columns.parquet"],
        "",
        "has no columns: give a header of input keys, such as sink_ra",
    ),
    ("campaigns/cases_no_rows_parquet.toml", &["cases/no_rows.parquet"], "", "has no rows: give one row per case"),
    (
        "campaigns/cases_not_utf8_cell.toml",
        &["cases/not_utf8_cell.csv"],
        "line 3",
        "is not UTF-8 text: save the cases file as UTF-8",
    ),
    (
        "campaigns/cases_nul_in_cell.toml",
        &["cases/nul_in_cell.csv"],
        "row 1 (line 3), column \"sink_rate_mps\"",
        "expected a plain finite number, got \"2\\0.5\"",
    ),
    (
        "campaigns/cases_null_cell_parquet.toml",
        &["cases/null_cell.parquet"],
        "row 1, column \"sink_rate_mps\"",
        "must be a finite number, got NaN",
    ),
    (
        "campaigns/cases_number_for_unit_column_parquet.toml",
        &["cases/number_for_unit_column.parquet"],
        "row 0, column \"sink_rate\"",
        "sink_rate is a velocity and takes a value with a unit such a",
    ),
    (
        "campaigns/cases_out_of_range.toml",
        &["campaigns/cases_out_of_range.toml"],
        "line 4, column 9",
        "toml syntax error: integer out of range: TOML integers lie b",
    ),
    (
        "campaigns/cases_semicolons.toml",
        &["cases/semicolons.csv"],
        "line 1",
        "the header is one column, \"sink_rate_mps;lift_factor\", with ",
    ),
    (
        "campaigns/cases_short_row.toml",
        &["cases/short_row.csv"],
        "line 3",
        "has 1 cells but the header has 2 columns: give one cell per ",
    ),
    (
        "campaigns/cases_string.toml",
        &["campaigns/cases_string.toml"],
        "cases",
        "expected a whole number of cases >= 0, such as cases = 100_0",
    ),
    (
        "campaigns/cases_struct_column_parquet.toml",
        &["cases/struct_column.parquet"],
        "column \"sink_rate_mps\"",
        "unsupported type Struct(\"v\": Float64): give Float64, Float32",
    ),
    (
        "campaigns/cases_table_key_column.toml",
        &["cases/table_key_column.csv"],
        "column \"strut\" of the header",
        "strut: strut does not hold one number, so a campaign cannot ",
    ),
    (
        "campaigns/cases_text_for_si_column_parquet.toml",
        &["cases/text_for_si_column.parquet"],
        "row 0, column \"sink_rate_mps\"",
        "expected a plain finite number, got \"fast\"",
    ),
    (
        "campaigns/cases_text_key_column.toml",
        &["cases/text_key_column.csv"],
        "column \"name\" of the header",
        "name: name does not hold one number, so a campaign cannot sa",
    ),
    (
        "campaigns/cases_truncated_parquet.toml",
        &["cases/truncated.parquet"],
        "",
        "is not a readable Parquet file: Parquet error: Invalid Parqu",
    ),
    (
        "campaigns/cases_uint8_negative_like_parquet.toml",
        &["cases/uint8_negative_like.parquet"],
        "column \"sink_rate_mps\"",
        "unsupported type UInt8: give Float64, Float32, Int64, Int32 ",
    ),
    (
        "campaigns/cases_unit_in_si_column.toml",
        &["cases/unit_in_si_column.csv"],
        "row 0 (line 2), column \"sink_rate_mps\"",
        "expected a plain finite number, got \"2 m/s\"",
    ),
    (
        "campaigns/cases_unknown_column_parquet.toml",
        &["cases/unknown_column.parquet"],
        "column \"sink_rat\" of the header",
        "sink_rat: unknown key; did you mean \"sink_rate\"?",
    ),
    (
        "campaigns/cases_unterminated_quote.toml",
        &["cases/unterminated_quote.csv"],
        "line 2",
        "has 1 cells but the header has 2 columns: give one cell per ",
    ),
    (
        "campaigns/cases_wrong_extension_tsv.toml",
        &["cases/wrong_extension.tsv"],
        "",
        "unknown format: give a .csv or .parquet file",
    ),
    (
        "campaigns/choices_empty.toml",
        &["campaigns/choices_empty.toml"],
        "inputs.\"sink_rate_mps\".values",
        "expected a non-empty array [...], got an empty array",
    ),
    (
        "campaigns/choices_negative_weight.toml",
        &["campaigns/choices_negative_weight.toml"],
        "inputs.\"sink_rate_mps\".weights",
        "must not be negative, got -1",
    ),
    (
        "campaigns/choices_value_string.toml",
        &["campaigns/choices_value_string.toml"],
        "inputs.\"sink_rate_mps\".values[1]",
        "sink_rate_mps takes a plain number in m/s, got the string \"f",
    ),
    (
        "campaigns/choices_values_not_array.toml",
        &["campaigns/choices_values_not_array.toml"],
        "inputs.\"sink_rate_mps\".values",
        "expected a non-empty array [...], got 2.0",
    ),
    (
        "campaigns/choices_zero_weights.toml",
        &["campaigns/choices_zero_weights.toml"],
        "inputs.\"sink_rate_mps\".weights",
        "must not all be zero",
    ),
    (
        "campaigns/description_table.toml",
        &["campaigns/description_table.toml"],
        "description",
        "expected a string in quotes, got a table",
    ),
    (
        "campaigns/dist_missing.toml",
        &["campaigns/dist_missing.toml"],
        "inputs.\"sink_rate_mps\".dist",
        "missing: add dist = one of \"fixed\", \"uniform\", \"normal\", \"lo",
    ),
    (
        "campaigns/dist_number.toml",
        &["campaigns/dist_number.toml"],
        "inputs.\"sink_rate_mps\".dist",
        "expected a string such as \"uniform\", got 3",
    ),
    (
        "campaigns/duplicate_key.toml",
        &["campaigns/duplicate_key.toml"],
        "line 6, column 1",
        "toml syntax error: duplicate key `seed`: give each key once",
    ),
    (
        "campaigns/empirical_cumulative_decreasing.toml",
        &["campaigns/empirical_cumulative_decreasing.toml"],
        "inputs.\"sink_rate_mps\".cumulative[2]",
        "must not decrease",
    ),
    (
        "campaigns/empirical_lengths_differ.toml",
        &["campaigns/empirical_lengths_differ.toml"],
        "inputs.\"sink_rate_mps\".cumulative",
        "needs one cumulative probability per value and at least 2 po",
    ),
    (
        "campaigns/empirical_not_increasing.toml",
        &["campaigns/empirical_not_increasing.toml"],
        "inputs.\"sink_rate_mps\".values[2]",
        "must be strictly increasing",
    ),
    (
        "campaigns/fixed_missing_value.toml",
        &["campaigns/fixed_missing_value.toml"],
        "inputs.\"sink_rate_mps\".value",
        "missing: add value = 2.7",
    ),
    (
        "campaigns/fixed_value_string.toml",
        &["campaigns/fixed_value_string.toml"],
        "inputs.\"sink_rate_mps\".value",
        "sink_rate_mps takes a plain number in m/s, got the string \"2",
    ),
    (
        "campaigns/fixed_with_min.toml",
        &["campaigns/fixed_with_min.toml"],
        "inputs.\"sink_rate_mps\".min",
        "unknown parameter of dist = \"fixed\"; it takes \"value\"",
    ),
    (
        "campaigns/gear_empty_file.toml",
        &["campaigns/gear_empty_file.toml", "gears/empty_file.toml"],
        "gear",
        "name: missing required key; add name = \"<short name of the g",
    ),
    (
        "campaigns/gear_empty_string.toml",
        &["campaigns/gear_empty_string.toml"],
        "gear",
        "is empty: give the file's path, relative to the campaign fil",
    ),
    (
        "campaigns/gear_is_folder.toml",
        &["campaigns/gear_is_folder.toml"],
        "gear",
        "cannot read the gear file campaigns/../gears: is a directory",
    ),
    (
        "campaigns/gear_not_utf8.toml",
        &["campaigns/gear_not_utf8.toml", "gears/not_utf8.toml"],
        "gear",
        "cannot read the gear file: is not UTF-8 text (byte 104 is no",
    ),
    ("campaigns/gear_number.toml", &["campaigns/gear_number.toml"], "gear", "expected a string in quotes, got 5"),
    (
        "campaigns/gear_syntax_error.toml",
        &["campaigns/gear_syntax_error.toml", "gears/syntax_unclosed_table.toml"],
        "gear",
        "line 9, column 7: toml syntax error: unclosed table, expecte",
    ),
    (
        "campaigns/grid_both_forms.toml",
        &["campaigns/grid_both_forms.toml"],
        "inputs.\"sink_rate_mps\".min",
        "give either values = [...] or min, max and count, not both",
    ),
    (
        "campaigns/grid_count_fractional.toml",
        &["campaigns/grid_count_fractional.toml"],
        "inputs.\"sink_rate_mps\".count",
        "expected a whole number >= 1, got 2.5",
    ),
    (
        "campaigns/grid_count_zero.toml",
        &["campaigns/grid_count_zero.toml"],
        "inputs.\"sink_rate_mps\".count",
        "expected a whole number >= 1, got 0",
    ),
    (
        "campaigns/grid_values_empty.toml",
        &["campaigns/grid_values_empty.toml"],
        "inputs.\"sink_rate_mps\".values",
        "expected a non-empty array [...], got an empty array",
    ),
    (
        "campaigns/input_bare_key_wrong_unit.toml",
        &["campaigns/input_bare_key_wrong_unit.toml"],
        "inputs.\"sink_rate\".min",
        "expected a velocity such as \"8.86 ft/s\" or sink_rate_mps = 2",
    ),
    (
        "campaigns/input_key_empty.toml",
        &["campaigns/input_key_empty.toml"],
        "inputs.\"\"",
        "is an empty key: name the input by a gear key or landing con",
    ),
    (
        "campaigns/input_key_index_out_of_range.toml",
        &["campaigns/input_key_index_out_of_range.toml"],
        "inputs.\"tire.loading.9.exponent\"",
        "tire.loading.9.exponent: tire.loading has 2 tables in the fi",
    ),
    (
        "campaigns/input_key_table.toml",
        &["campaigns/input_key_table.toml"],
        "inputs.\"tire.loading\"",
        "tire.loading: tire.loading does not hold one number, so a ca",
    ),
    (
        "campaigns/input_key_text.toml",
        &["campaigns/input_key_text.toml"],
        "inputs.\"name\"",
        "name: name does not hold one number, so a campaign cannot sa",
    ),
    (
        "campaigns/input_sets_upper_mass_twice.toml",
        &["campaigns/input_sets_upper_mass_twice.toml"],
        "inputs.\"mass.upper_kg\"",
        "sets mass.upper like \"mass.upper\" does: keep one of them",
    ),
    (
        "campaigns/inputs_not_table.toml",
        &["campaigns/inputs_not_table.toml"],
        "inputs",
        "expected a table [inputs] of key = { dist = ... }, got 5",
    ),
    (
        "campaigns/lognormal_both_forms.toml",
        &["campaigns/lognormal_both_forms.toml"],
        "inputs.\"sink_rate_mps\".median",
        "give either median and sigma_log, or mean and sd, not both",
    ),
    (
        "campaigns/lognormal_negative_median.toml",
        &["campaigns/lognormal_negative_median.toml"],
        "inputs.\"sink_rate_mps\".median",
        "must be greater than 0, got -2",
    ),
    (
        "campaigns/lognormal_negative_sigma.toml",
        &["campaigns/lognormal_negative_sigma.toml"],
        "inputs.\"sink_rate_mps\".sigma_log",
        "must be greater than 0, got -0.2",
    ),
    (
        "campaigns/name_backslash.toml",
        &["campaigns/name_backslash.toml"],
        "name",
        "\"a\\b\" is not a usable name: use letters, digits, '.', '_' an",
    ),
    (
        "campaigns/name_empty.toml",
        &["campaigns/name_empty.toml"],
        "name",
        "\"\" is not a usable name: use letters, digits, '.', '_' and '",
    ),
    (
        "campaigns/name_missing.toml",
        &["campaigns/name_missing.toml"],
        "name",
        "missing required key: add name = \"my-campaign\"",
    ),
    ("campaigns/name_number.toml", &["campaigns/name_number.toml"], "name", "expected a string in quotes, got 5"),
    (
        "campaigns/name_slash.toml",
        &["campaigns/name_slash.toml"],
        "name",
        "\"a/b\" is not a usable name: use letters, digits, '.', '_' an",
    ),
    (
        "campaigns/name_space.toml",
        &["campaigns/name_space.toml"],
        "name",
        "\"corpus campaign\" is not a usable name: use letters, digits,",
    ),
    (
        "campaigns/normal_missing_mean.toml",
        &["campaigns/normal_missing_mean.toml"],
        "inputs.\"sink_rate_mps\".mean",
        "missing: add mean = 2.7",
    ),
    (
        "campaigns/normal_sd_zero.toml",
        &["campaigns/normal_sd_zero.toml"],
        "inputs.\"sink_rate_mps\".sd",
        "must be greater than 0, got 0",
    ),
    (
        "campaigns/proposal_fixed.toml",
        &["campaigns/proposal_fixed.toml"],
        "inputs.\"sink_rate_mps\".proposal.dist",
        "a proposal must be continuous: uniform, normal, lognormal, w",
    ),
    (
        "campaigns/proposal_not_table.toml",
        &["campaigns/proposal_not_table.toml"],
        "inputs.\"sink_rate_mps\".proposal",
        "expected a table such as { dist = \"uniform\", min = 2.7, max ",
    ),
    (
        "campaigns/regulation_array.toml",
        &["campaigns/regulation_array.toml"],
        "regulation",
        "expected a table [regulation] with rule, tag and kind, got a",
    ),
    (
        "campaigns/regulation_empty_table.toml",
        &["campaigns/regulation_empty_table.toml"],
        "regulation.rule",
        "missing: add rule = \"14 CFR 25.473(a)(2), (b)\"",
    ),
    (
        "campaigns/regulation_kind_number.toml",
        &["campaigns/regulation_kind_number.toml"],
        "regulation.kind",
        "expected a string in quotes, such as kind = \"limit\", got 1",
    ),
    (
        "campaigns/regulation_note_number.toml",
        &["campaigns/regulation_note_number.toml"],
        "regulation.notes[1]",
        "expected a string in quotes, got 2",
    ),
    (
        "campaigns/regulation_notes_not_array.toml",
        &["campaigns/regulation_notes_not_array.toml"],
        "regulation.notes",
        "expected an array of strings [\"...\"], got \"one note\"",
    ),
    (
        "campaigns/regulation_reserve_with_limit_lift.toml",
        &["campaigns/regulation_reserve_with_limit_lift.toml"],
        "inputs.\"lift_factor\"",
        "lift / weight is 1.2 in the input, but [regulation] kind = \"",
    ),
    (
        "campaigns/regulation_rule_empty.toml",
        &["campaigns/regulation_rule_empty.toml"],
        "regulation.rule",
        "must not be empty: write rule = \"14 CFR 25.473(a)(2), (b)\"",
    ),
    (
        "campaigns/regulation_tag_number.toml",
        &["campaigns/regulation_tag_number.toml"],
        "regulation.tag",
        "expected a string in quotes, such as tag = \"[V]\", got 5",
    ),
    (
        "campaigns/paired_without_grid.toml",
        &["campaigns/paired_without_grid.toml"],
        "paired",
        "pairs the points of a grid, and no input is a grid",
    ),
    (
        "campaigns/paired_not_boolean.toml",
        &["campaigns/paired_not_boolean.toml"],
        "paired",
        "expected true or false, got \"yes\"",
    ),
    (
        "campaigns/paired_cases_file.toml",
        &["campaigns/paired_cases_file.toml"],
        "paired",
        "a cases file fixes every case's values: there are no draws to pair",
    ),
    (
        "campaigns/sampling_empty.toml",
        &["campaigns/sampling_empty.toml"],
        "sampling",
        "unknown sampling \"\"; use \"monte_carlo\", \"latin_hypercube\" or \"saltelli\"",
    ),
    (
        "campaigns/sampling_number.toml",
        &["campaigns/sampling_number.toml"],
        "sampling",
        "expected a string in quotes, got 1",
    ),
    (
        "campaigns/seed_float.toml",
        &["campaigns/seed_float.toml"],
        "seed",
        "expected a whole number >= 0, such as seed = 20261212, got 1.5",
    ),
    (
        "campaigns/seed_negative.toml",
        &["campaigns/seed_negative.toml"],
        "seed",
        "expected a whole number >= 0, such as seed = 20261212, got -1",
    ),
    (
        "campaigns/seed_out_of_range.toml",
        &["campaigns/seed_out_of_range.toml"],
        "line 5, column 8",
        "toml syntax error: integer out of range: TOML integers lie b",
    ),
    (
        "campaigns/seed_string.toml",
        &["campaigns/seed_string.toml"],
        "seed",
        "expected a whole number >= 0, such as seed = 20261212, got \"",
    ),
    (
        "campaigns/uniform_inf_max.toml",
        &["campaigns/uniform_inf_max.toml"],
        "inputs.\"sink_rate_mps\".max",
        "expected a finite number such as 2.7, got inf",
    ),
    (
        "campaigns/uniform_max_string.toml",
        &["campaigns/uniform_max_string.toml"],
        "inputs.\"sink_rate_mps\".max",
        "sink_rate_mps takes a plain number in m/s, got the string \"3",
    ),
    (
        "campaigns/uniform_min_equals_max.toml",
        &["campaigns/uniform_min_equals_max.toml"],
        "inputs.\"sink_rate_mps\".min",
        "must be below max, got min = 2 and max = 2; for a single val",
    ),
    (
        "campaigns/uniform_min_nan_string.toml",
        &["campaigns/uniform_min_nan_string.toml"],
        "inputs.\"sink_rate_mps\".min",
        "sink_rate_mps takes a plain number in m/s, got the string \"n",
    ),
    (
        "campaigns/weibull_nan_location.toml",
        &["campaigns/weibull_nan_location.toml"],
        "inputs.\"sink_rate_mps\".location",
        "expected a finite number such as 2.7, got NaN",
    ),
    (
        "campaigns/weibull_negative_scale.toml",
        &["campaigns/weibull_negative_scale.toml"],
        "inputs.\"sink_rate_mps\".scale",
        "must be greater than 0, got -0.545",
    ),
    (
        "campaigns/weibull_zero_shape.toml",
        &["campaigns/weibull_zero_shape.toml"],
        "inputs.\"sink_rate_mps\".shape",
        "must be greater than 0, got 0",
    ),
    (
        "campaigns/solver_key_at_top.toml",
        &["campaigns/solver_key_at_top.toml"],
        "max_time",
        "unknown key; a solver option goes in the [solver] table: [solver] max_time = ...",
    ),
    (
        "campaigns/solver_unknown_key.toml",
        &["campaigns/solver_unknown_key.toml"],
        "solver.rtoll",
        "unknown key; did you mean \"rtol\"? [solver] has method, rtol, dt (or dt_s)",
    ),
    (
        "campaigns/solver_not_table.toml",
        &["campaigns/solver_not_table.toml"],
        "solver",
        "expected a table [solver] of method, rtol, dt (or dt_s), max_time (or max_time_s), max_impacts, max_steps, got \"fast\"",
    ),
    (
        "campaigns/solver_method_unknown.toml",
        &["campaigns/solver_method_unknown.toml"],
        "solver.method",
        "unknown method \"rk5\"; did you mean \"rk4\"? use \"dopri5\" or \"rk4\"",
    ),
    (
        "campaigns/solver_method_not_string.toml",
        &["campaigns/solver_method_not_string.toml"],
        "solver.method",
        "expected a string in quotes, such as method = \"dopri5\", got 4",
    ),
    (
        "campaigns/solver_rtol_zero.toml",
        &["campaigns/solver_rtol_zero.toml"],
        "solver.rtol",
        "must be in (0, 1), got 0",
    ),
    ("campaigns/solver_rtol_one.toml", &["campaigns/solver_rtol_one.toml"], "solver.rtol", "must be in (0, 1), got 1"),
    (
        "campaigns/solver_rtol_text.toml",
        &["campaigns/solver_rtol_text.toml"],
        "solver.rtol",
        "expected a finite number such as rtol = 1e-6, got \"1e-6\"",
    ),
    (
        "campaigns/solver_rtol_with_rk4.toml",
        &["campaigns/solver_rtol_with_rk4.toml"],
        "solver.rtol",
        "is the tolerance of the dopri5 method, but the method is rk4",
    ),
    (
        "campaigns/solver_dt_with_dopri5.toml",
        &["campaigns/solver_dt_with_dopri5.toml"],
        "solver.dt",
        "is the step of the rk4 method, but the method is dopri5 (the default)",
    ),
    (
        "campaigns/solver_dt_too_large.toml",
        &["campaigns/solver_dt_too_large.toml"],
        "solver.dt",
        "must be below 1 s, got \"2 s\"",
    ),
    (
        "campaigns/solver_max_time_zero.toml",
        &["campaigns/solver_max_time_zero.toml"],
        "solver.max_time",
        "must be a time > 0 s, got \"0 s\"",
    ),
    (
        "campaigns/solver_max_time_negative.toml",
        &["campaigns/solver_max_time_negative.toml"],
        "solver.max_time_s",
        "must be a time > 0 s, got -1",
    ),
    (
        "campaigns/solver_max_time_wrong_unit.toml",
        &["campaigns/solver_max_time_wrong_unit.toml"],
        "solver.max_time",
        "expected a time such as \"0.5 s\" or max_time_s = 0.5, got \"2 m\" (a length)",
    ),
    (
        "campaigns/solver_max_time_no_unit.toml",
        &["campaigns/solver_max_time_no_unit.toml"],
        "solver.max_time",
        "expected a time with a unit such as \"0.5 s\", got the plain number 2",
    ),
    (
        "campaigns/solver_max_time_si_string.toml",
        &["campaigns/solver_max_time_si_string.toml"],
        "solver.max_time_s",
        "max_time_s takes a plain number in s, got the string \"2 s\"",
    ),
    (
        "campaigns/solver_max_time_both_forms.toml",
        &["campaigns/solver_max_time_both_forms.toml"],
        "solver.max_time_s",
        "given twice, as max_time and as max_time_s; keep one",
    ),
    (
        "campaigns/solver_max_time_inf.toml",
        &["campaigns/solver_max_time_inf.toml"],
        "solver.max_time_s",
        "expected a finite number of s such as max_time_s = 0.5, got inf",
    ),
    (
        "campaigns/solver_max_time_unknown_unit.toml",
        &["campaigns/solver_max_time_unknown_unit.toml"],
        "solver.max_time",
        "unknown unit \"secs\" in \"2 secs\"",
    ),
    (
        "campaigns/solver_max_impacts_fraction.toml",
        &["campaigns/solver_max_impacts_fraction.toml"],
        "solver.max_impacts",
        "expected a whole number such as max_impacts = 5, got 2.5",
    ),
    (
        "campaigns/solver_max_impacts_zero.toml",
        &["campaigns/solver_max_impacts_zero.toml"],
        "solver.max_impacts",
        "must be at least 1, got 0",
    ),
    (
        "campaigns/solver_max_steps_text.toml",
        &["campaigns/solver_max_steps_text.toml"],
        "solver.max_steps",
        "expected a whole number such as max_steps = 100000, got \"1000\"",
    ),
    (
        "campaigns/solver_max_steps_too_large.toml",
        &["campaigns/solver_max_steps_too_large.toml"],
        "solver.max_steps",
        "must be at most 4294967295, got 5000000000",
    ),
];

/// The longest a refusal may take: more is a hang.
const TIMEOUT: Duration = Duration::from_secs(60);

/// The most address space a refusing run may map: more is a reader that does not bound what it
/// reads (it would fill the memory of the machine instead).
const MEMORY_LIMIT: u64 = 4 << 30;

/// A file of the user's, in the output folder before each run: a refusal leaves it alone.
const USERS_FILE: (&str, &[u8]) = ("notes.txt", b"the user's own notes\n");

/// An earlier run's finished-looking result in the output folder of each `run`.
const EARLIER_RUN: [(&str, &[u8]); 3] = [
    ("cases.parquet", b"PAR1 an earlier run's cases PAR1"),
    ("statistics.parquet", b"PAR1 an earlier run's statistics PAR1"),
    ("manifest.json", b"{\"campaign\": \"an earlier run\"}\n"),
];

/// An earlier history in the output folder of each `case`, the file its `--history` names.
const EARLIER_HISTORY: (&str, &[u8]) = ("history.csv", b"t_s,ground_force_n\n0,0\n");

/// A fresh temporary directory, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> Self {
        let dir =
            std::env::temp_dir().join(format!("touchdown-bad-input-{}-{}", std::process::id(), name.replace('/', "-")));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Every file under `dir` (hidden ones too), by path relative to it, with its bytes; folders
/// with an empty value.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<PathBuf, Vec<u8>>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let path = e.unwrap().path();
            let rel = path.strip_prefix(root).unwrap().to_path_buf();
            if path.is_dir() {
                out.insert(rel, Vec::new());
                walk(root, &path, out);
            } else {
                out.insert(rel, std::fs::read(&path).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

/// Runs `cmd` with its output in files of `tmp`, in at most [`TIMEOUT`] and [`MEMORY_LIMIT`]:
/// (exit code, stdout, stderr).
fn run_bounded(mut cmd: Command, tmp: &Path) -> Result<(Option<i32>, String, String), String> {
    use std::os::unix::process::CommandExt;
    let (out_path, err_path) = (tmp.join("stdout"), tmp.join("stderr"));
    cmd.stdin(Stdio::null())
        .stdout(std::fs::File::create(&out_path).unwrap())
        .stderr(std::fs::File::create(&err_path).unwrap());
    // SAFETY: between fork and exec the closure calls only setrlimit, async-signal-safe.
    unsafe {
        cmd.pre_exec(|| {
            let limit = libc::rlimit { rlim_cur: MEMORY_LIMIT as libc::rlim_t, rlim_max: MEMORY_LIMIT as libc::rlim_t };
            if libc::setrlimit(libc::RLIMIT_AS, &limit) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    let mut child = cmd.spawn().map_err(|e| format!("cannot run touchdown: {e}"))?;
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if started.elapsed() > TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            return Err(format!("did not end within {} s", TIMEOUT.as_secs()));
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let read = |p: &Path| String::from_utf8_lossy(&std::fs::read(p).unwrap()).into_owned();
    Ok((status.code(), read(&out_path), read(&err_path)))
}

/// Runs `file` of the corpus at `root` and checks exit code, message and output folder; `Err`
/// says what is wrong.
fn check_in(root: &Path, file: &str, names: &[&str], key: &str, problem: &str) -> Result<(), String> {
    let tmp = TempDir::new(file);
    let out = tmp.0.join("out");
    std::fs::create_dir(&out).unwrap();
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_touchdown"));
    cmd.current_dir(root);
    let earlier: &[(&str, &[u8])] = if file.starts_with("gears/") {
        cmd.args(["case", file, "--history"]).arg(out.join(EARLIER_HISTORY.0));
        &[EARLIER_HISTORY]
    } else {
        cmd.args(["run", file, "--device", "cpu", "--out"]).arg(&out);
        &EARLIER_RUN
    };
    for (name, bytes) in earlier.iter().chain([&USERS_FILE]) {
        std::fs::write(out.join(name), bytes).unwrap();
    }
    let before = snapshot(&out);
    let (code, stdout, err) = run_bounded(cmd, &tmp.0)?;
    if code != Some(2) {
        return Err(format!("exit {code:?}, expected 2; stderr: {err}"));
    }
    if err.lines().count() != 1 || !err.starts_with("touchdown: ") {
        return Err(format!("expected one line \"touchdown: ...\", got: {err}"));
    }
    if let Some(n) = names.iter().find(|n| !err.contains(*n)) {
        return Err(format!("the message does not name the file {n}: {err}"));
    }
    let problem_at = err.rfind(problem).ok_or_else(|| format!("no {problem:?} in: {err}"))?;
    if !key.is_empty() {
        let key_at = err.find(&format!("{key}: ")).ok_or_else(|| format!("the key {key:?} is not named in: {err}"))?;
        if key_at > problem_at {
            return Err(format!("the key {key:?} should come before the problem {problem:?}: {err}"));
        }
    }
    if !stdout.is_empty() {
        return Err(format!("stdout is not empty: {stdout}"));
    }
    if out.join(".touchdown-work").exists() {
        return Err("left a checkpoint folder .touchdown-work".into());
    }
    let after = snapshot(&out);
    if after != before {
        let changed: Vec<_> = before
            .keys()
            .chain(after.keys())
            .filter(|k| before.get(*k) != after.get(*k))
            .map(|k| k.display().to_string())
            .collect();
        return Err(format!("changed the output folder: {changed:?}"));
    }
    Ok(())
}

/// Checks every case of `cases` at `root` on a few threads; the failures, in table order.
fn check_all(root: &Path, cases: &[(&str, &[&str], &str, &str)]) -> Vec<String> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get().min(4));
    let mut failures: Vec<(usize, String)> = std::thread::scope(|s| {
        let workers: Vec<_> = (0..threads)
            .map(|_| {
                s.spawn(|| {
                    let mut failed = Vec::new();
                    loop {
                        let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some(&(file, names, key, problem)) = cases.get(i) else { return failed };
                        if let Err(e) = check_in(root, file, names, key, problem) {
                            failed.push((i, format!("{file}: {e}")));
                        }
                    }
                })
            })
            .collect();
        workers.into_iter().flat_map(|w| w.join().unwrap()).collect()
    });
    failures.sort();
    failures.into_iter().map(|(_, f)| f).collect()
}

#[test]
fn every_bad_file_exits_2_naming_the_file_the_key_and_the_problem() {
    let failures = check_all(Path::new(CORPUS), CASES);
    assert!(failures.is_empty(), "{} of {} corpus files:\n{}", failures.len(), CASES.len(), failures.join("\n"));
}

/// Inputs that are valid one at a time but not together: 15 varying inputs, of which the air
/// volume is exhausted within the stroke only at the highest pneumatic area and maximum stroke;
/// and a tire exponent whose range passes through the other regime's, where the two never meet.
/// `touchdown run` refuses both before it creates the output folder, naming the inputs that
/// make the invalid gear with their values.
#[test]
fn inputs_invalid_only_together_or_inside_their_ranges_are_refused() {
    let cases: [(&str, &[&str]); 2] = [
        (
            "campaigns/joint_corner_air_volume.toml",
            &["at strut.max_stroke_m = 0.19, strut.pneumatic_area_m2 = 0.0056 (", "strut.air_volume_m3 = 0.001,"],
        ),
        ("campaigns/tire_exponent_crosses_parallel.toml", &["at tire.loading.1.exponent = 1.34 ("]),
    ];
    for (file, named) in cases {
        // Its own folder: the corpus test runs these files too, at the same time.
        let tmp = TempDir::new(&format!("together-{file}"));
        let out = tmp.0.join("out");
        let o = Command::new(env!("CARGO_BIN_EXE_touchdown"))
            .current_dir(CORPUS)
            .args(["run", file, "--device", "cpu", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{file}: {err}");
        for n in named {
            assert!(err.contains(n), "{file}: {n:?} not in: {err}");
        }
        assert!(!out.exists(), "{file}: the output folder was created");
    }
}

/// The files of `dir` (relative to the corpus), sorted.
fn files(dir: &str) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(Path::new(CORPUS).join(dir))
        .unwrap()
        .map(|e| format!("{dir}/{}", e.unwrap().file_name().to_string_lossy()))
        .collect();
    v.sort();
    v
}

/// The table and the directory agree, so that no corpus file goes untested, and each file says
/// at its top what is wrong with it.
#[test]
fn the_corpus_is_the_table() {
    assert!(CASES.len() >= 350, "the corpus holds {} cases", CASES.len());
    let listed: Vec<&str> = CASES.iter().map(|c| c.0).collect();
    for f in files("gears").iter().chain(&files("campaigns")) {
        assert!(listed.contains(&f.as_str()), "{f} is in the corpus but not in the table");
        let bytes = std::fs::read(Path::new(CORPUS).join(f)).unwrap();
        let first = String::from_utf8_lossy(&bytes).lines().next().unwrap_or("").to_string();
        let says = first.starts_with("# ") && first.len() > 10;
        assert!(says || UNCOMMENTED.contains(&f.as_str()), "{f}: the first line says what is wrong: {first:?}");
    }
    for f in &listed {
        assert_eq!(Path::new(CORPUS).join(f).exists(), !MISSING.contains(f), "{f}");
    }
    let campaigns: String = files("campaigns")
        .iter()
        .map(|f| String::from_utf8_lossy(&std::fs::read(Path::new(CORPUS).join(f)).unwrap()).into_owned())
        .collect();
    for f in files("cases") {
        let named = format!("cases_file = \"../{f}\"");
        assert!(campaigns.contains(&named), "{f} is run by no campaign of the corpus");
    }
}

/// Inputs that are not regular files, or are too large to read, are refused by name before a
/// byte is read: a named pipe (which would block the reader), `/dev/zero` (which never ends),
/// a folder, and files past the size limits, as the gear file, the campaign file and the cases
/// file alike.
#[test]
fn special_and_oversized_files_are_refused_unread() {
    use std::os::unix::fs::symlink;
    let tmp = TempDir::new("special-files");
    let root = &tmp.0;
    for dir in ["gears", "campaigns", "cases"] {
        std::fs::create_dir(root.join(dir)).unwrap();
    }
    let fifo = |p: &str| {
        let c = std::ffi::CString::new(root.join(p).to_str().unwrap()).unwrap();
        // SAFETY: a valid NUL-terminated path.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0, "mkfifo {p}");
    };
    let sized = |p: &str, len: u64| std::fs::File::create(root.join(p)).unwrap().set_len(len).unwrap();
    fifo("gears/special_pipe.toml");
    fifo("campaigns/special_pipe.toml");
    fifo("cases/special_pipe.csv");
    symlink("/dev/zero", root.join("gears/special_zero.toml")).unwrap();
    symlink("/dev/zero", root.join("cases/special_zero.csv")).unwrap();
    std::fs::create_dir(root.join("gears/special_folder.toml")).unwrap();
    std::fs::create_dir(root.join("cases/special_folder.parquet")).unwrap();
    // Sparse: large to the reader, nothing on the disk.
    sized("gears/special_huge.toml", (4 << 20) + 1);
    sized("campaigns/special_huge.toml", (4 << 20) + 1);
    sized("cases/special_huge.csv", (256 << 20) + 1);
    many_rows_parquet(&root.join("cases/special_many_rows.parquet"));
    let with_gear = |gear: &str| {
        format!(
            "name = \"special\"\ngear = \"../gears/{gear}\"\ncases = 4\nseed = 1\n\n[inputs]\n\
             sink_rate_mps = {{ dist = \"uniform\", min = 1.0, max = 3.5 }}\n"
        )
    };
    let gear = Path::new(env!("CARGO_MANIFEST_DIR")).join("campaigns/gears/naca1154.toml");
    let with_cases =
        |file: &str| format!("name = \"special\"\ngear = \"{}\"\ncases_file = \"../cases/{file}\"\n", gear.display());
    let campaigns = [
        ("campaigns/special_gear_pipe.toml", with_gear("special_pipe.toml")),
        ("campaigns/special_gear_zero.toml", with_gear("special_zero.toml")),
        ("campaigns/special_gear_folder.toml", with_gear("special_folder.toml")),
        ("campaigns/special_gear_huge.toml", with_gear("special_huge.toml")),
        ("campaigns/special_cases_pipe.toml", with_cases("special_pipe.csv")),
        ("campaigns/special_cases_zero.toml", with_cases("special_zero.csv")),
        ("campaigns/special_cases_folder.toml", with_cases("special_folder.parquet")),
        ("campaigns/special_cases_huge.toml", with_cases("special_huge.csv")),
        ("campaigns/special_cases_many_rows.toml", with_cases("special_many_rows.parquet")),
    ];
    for (name, text) in &campaigns {
        std::fs::write(root.join(name), text).unwrap();
    }
    let pipe = "is a named pipe (FIFO), not a regular file";
    let zero = "is a character device, not a regular file";
    let folder = "is a directory, not a regular file";
    let cases: &[(&str, &[&str], &str, &str)] = &[
        ("gears/special_pipe.toml", &["gears/special_pipe.toml"], "", pipe),
        ("gears/special_zero.toml", &["gears/special_zero.toml"], "", zero),
        ("gears/special_folder.toml", &["gears/special_folder.toml"], "", folder),
        ("gears/special_huge.toml", &["gears/special_huge.toml"], "", "larger than the 4 MiB that a gear file may be"),
        ("campaigns/special_pipe.toml", &["campaigns/special_pipe.toml"], "", pipe),
        (
            "campaigns/special_huge.toml",
            &["campaigns/special_huge.toml"],
            "",
            "larger than the 4 MiB that a campaign file may be",
        ),
        (
            "campaigns/special_gear_pipe.toml",
            &["campaigns/special_gear_pipe.toml", "gears/special_pipe.toml"],
            "gear",
            pipe,
        ),
        (
            "campaigns/special_gear_zero.toml",
            &["campaigns/special_gear_zero.toml", "gears/special_zero.toml"],
            "gear",
            zero,
        ),
        (
            "campaigns/special_gear_folder.toml",
            &["campaigns/special_gear_folder.toml", "gears/special_folder.toml"],
            "gear",
            folder,
        ),
        (
            "campaigns/special_gear_huge.toml",
            &["campaigns/special_gear_huge.toml", "gears/special_huge.toml"],
            "gear",
            "larger than the 4 MiB that a gear file may be",
        ),
        ("campaigns/special_cases_pipe.toml", &["cases/special_pipe.csv"], "", pipe),
        ("campaigns/special_cases_zero.toml", &["cases/special_zero.csv"], "", zero),
        ("campaigns/special_cases_folder.toml", &["cases/special_folder.parquet"], "", folder),
        (
            "campaigns/special_cases_huge.toml",
            &["cases/special_huge.csv"],
            "",
            "larger than the 256 MiB that a cases file may be",
        ),
        (
            "campaigns/special_cases_many_rows.toml",
            &["cases/special_many_rows.parquet"],
            "",
            "has more than 16777216 cells (16777217 rows or more of 1 columns)",
        ),
    ];
    let failures = check_all(root, cases);
    assert!(failures.is_empty(), "{} of {} special files:\n{}", failures.len(), cases.len(), failures.join("\n"));
}

/// A Parquet cases file of 2^24 + 1 rows, one past the cells a cases file may hold: a Boolean
/// column, a few kB on disk.
fn many_rows_parquet(path: &Path) {
    use arrow_array::{BooleanArray, RecordBatch};
    use std::sync::Arc;
    let column = Arc::new(BooleanArray::from(vec![true; (1 << 24) + 1]));
    let batch = RecordBatch::try_from_iter([("sink_rate_mps", column as arrow_array::ArrayRef)]).unwrap();
    let mut w =
        parquet::arrow::ArrowWriter::try_new(std::fs::File::create(path).unwrap(), batch.schema(), None).unwrap();
    w.write(&batch).unwrap();
    w.close().unwrap();
}
