//! The bad-input corpus of `tests/bad_input/` through the real binary (contract §2, exit 2).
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

/// (file run, files the message must name, the key or place it must name followed by ": "
/// ("" for a problem of the whole file), a fragment of the problem).
const CASES: &[(&str, &[&str], &str, &str)] = &[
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
    assert!(CASES.len() >= 50, "the corpus holds {} cases", CASES.len());
    let listed: Vec<&str> = CASES.iter().map(|c| c.0).collect();
    for f in files("gears").iter().chain(&files("campaigns")) {
        assert!(listed.contains(&f.as_str()), "{f} is in the corpus but not in the table");
        let bytes = std::fs::read(Path::new(CORPUS).join(f)).unwrap();
        let first = String::from_utf8_lossy(&bytes).lines().next().unwrap_or("").to_string();
        assert!(first.starts_with("# ") && first.len() > 10, "{f}: the first line says what is wrong: {first:?}");
    }
    for f in &listed {
        assert_eq!(Path::new(CORPUS).join(f).exists(), !MISSING.contains(f), "{f}");
    }
    let campaigns: String =
        files("campaigns").iter().map(|f| std::fs::read_to_string(Path::new(CORPUS).join(f)).unwrap()).collect();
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
