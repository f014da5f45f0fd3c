//! How the report shows numbers: the units of the metrics (SI, as `cases.parquet` records
//! them, and the display units of the plots and the key results) and significant figures.
//! Every unit string the report prints comes from here.

/// The SI unit of a metric column, as `cases.parquet` records it (`1` for a ratio).
pub fn si_unit(metric: &str) -> &'static str {
    crate::output::cases::metric_unit(metric)
}

/// Human name, display unit and factor from SI of a metric, from its name's suffix (docs/reference.md,
/// Outputs): forces in kN, lengths in mm, accelerations in standard gravities (`gn`, the unit
/// the outputs and the gear files spell so), times in s.
pub fn display(metric: &str) -> (String, &'static str, f64) {
    let (stem, unit, scale) = [
        ("_n", "kN", 1e-3),
        ("_m", "mm", 1e3),
        ("_mps", "m/s", 1.0),
        ("_g", crate::output::schema::STANDARD_GRAVITY, 1.0),
        ("_s", "s", 1.0),
        ("_pa", "MPa", 1e-6),
    ]
    .iter()
    .find_map(|(suffix, unit, scale)| metric.strip_suffix(suffix).map(|stem| (stem, *unit, *scale)))
    .unwrap_or((metric, "1", 1.0));
    let name = match stem {
        "peak_upper_accel" => "peak upper-mass acceleration".to_string(),
        "peak_lower_accel" => "peak lower-mass acceleration".to_string(),
        "max_stroke" => "maximum stroke".to_string(),
        other => other.replace('_', " "),
    };
    (name, unit, scale)
}

/// `v` to `digits` significant figures without trailing zeros (tables); in plain notation
/// between 1e-3 and 1e7.
pub fn sig(v: f64, digits: i32) -> String {
    let s = sig_fixed(v, digits);
    if s.contains('.') && !s.contains('e') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
}

/// `v` to exactly `digits` significant figures (plot labels, which then line up).
pub fn sig_fixed(v: f64, digits: i32) -> String {
    if !v.is_finite() {
        return v.to_string();
    }
    if v == 0.0 {
        return "0".to_string();
    }
    let magnitude = v.abs().log10().floor() as i32;
    if (-3..7).contains(&magnitude) {
        format!("{v:.*}", (digits - 1 - magnitude).max(0) as usize)
    } else {
        format!("{v:.*e}", (digits - 1).max(0) as usize)
    }
}

/// Tick label of a log axis of exceedances per 1000: decades only (1000, 10, 0.1, ...), so the
/// light lines between them stay unlabelled; beyond 0.001 and 10^4 as powers of ten (1e-6), which
/// an importance-sampled tail reaches and plain decimals would not fit beside the axis.
pub fn per_1000_label(v: f64) -> String {
    let decade = v.log10();
    if (decade - decade.round()).abs() > 1e-6 {
        return String::new();
    }
    match decade.round() as i32 {
        d @ 0..=4 => format!("{}", 10f64.powi(d)),
        d @ -3..=-1 => format!("{:.*}", (-d) as usize, 10f64.powi(d)),
        d => format!("1e{d}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_units_follow_the_suffix() {
        assert_eq!(display("peak_ground_force_n"), ("peak ground force".into(), "kN", 1e-3));
        assert_eq!(display("max_stroke_m"), ("maximum stroke".into(), "mm", 1e3));
        assert_eq!(display("max_stroke_rate_mps").1, "m/s");
        assert_eq!(display("peak_upper_accel_g").1, "gn");
        assert_eq!(display("strut_efficiency").1, "1");
    }

    #[test]
    fn labels() {
        assert_eq!(sig(12345.678, 4), "12346");
        assert_eq!(sig(1.23456, 4), "1.235");
        assert_eq!(sig(0.000123456, 3), "1.23e-4");
        assert_eq!(sig(2.31, 6), "2.31");
        assert_eq!(sig(0.5, 6), "0.5");
        assert_eq!(sig(1200.0, 3), "1200");
        assert_eq!(sig_fixed(31.99515, 4), "32.00");
        assert_eq!(per_1000_label(1000.0), "1000");
        assert_eq!(per_1000_label(0.01), "0.01");
        assert_eq!(per_1000_label(300.0), "");
        assert_eq!(per_1000_label(1e-9), "1e-9");
        assert_eq!(per_1000_label(1e5), "1e5");
    }
}
