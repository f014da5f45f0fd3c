//! Convergence of the default settings: every peak metric of every validation case within
//! 0.1 % of the same model run at a relative tolerance of 1e-10 (physics-core issue), and the
//! energy balance closed to 1e-6 at the tight tolerance.

use super::check::{Check, Tolerance};
use super::runs::{default_opts, gear, landing_fps, linear_tire, regime1_only, run, tight_opts};
use crate::model::params::{GearParams, LandingConditions};
use crate::solver::Outcome;

/// The validation cases: (name, gear, landing).
pub fn cases() -> Vec<(String, GearParams, LandingConditions)> {
    let fig3a = gear("naca1154-fig3a", &[]);
    let mut r1 = fig3a;
    r1.tire.law = regime1_only(&fig3a);
    let mut lin = fig3a;
    lin.tire.law = linear_tire(47.9e3 / 2.25, -10.8e2);
    let mut simple = gear(
        "naca1154-fig3a",
        &[("strut.air_pressure", "0 Pa"), ("strut.air_volume", "1 ft^3"), ("strut.max_stroke", "1.5 ft")],
    );
    simple.tire.law = linear_tire(21.3e3, -1080.0);
    let inclined = gear(
        "naca1154",
        &[
            ("strut.inclination", "8 deg"),
            ("strut.upper_bearing_friction", "0.08"),
            ("strut.lower_bearing_friction", "0.06"),
            ("strut.upper_bearing_static_friction", "0.12"),
            ("strut.lower_bearing_static_friction", "0.09"),
            ("strut.seal_friction", "150 lbf"),
        ],
    );
    let spin = LandingConditions { sink_rate_mps: 3.0, lift_factor: 1.0, forward_speed_mps: 40.0 };
    vec![
        ("V4 8.86 ft/s exact tire".into(), fig3a, landing_fps(8.86, 1.0)),
        ("V5 11.63 ft/s bottoming".into(), gear("naca1154", &[]), landing_fps(11.63, 1.0)),
        ("V6 regime-1 tire".into(), r1, landing_fps(8.86, 1.0)),
        ("V6 linear tire".into(), lin, landing_fps(8.86, 1.0)),
        ("V6 rigid strut".into(), gear("naca1154-fig3a", &[("strut.air_pressure", "1e9 Pa")]), landing_fps(8.86, 1.0)),
        (
            "V7 C_d 0.7".into(),
            gear("naca1154-fig3a", &[("strut.discharge_coefficient", "0.7")]),
            landing_fps(8.86, 1.0),
        ),
        ("V8 n = 0".into(), gear("naca1154-fig3a", &[("strut.polytropic_exponent", "0")]), landing_fps(8.86, 1.0)),
        ("V9 simplified".into(), simple, landing_fps(8.86, 1.0)),
        ("inclined, friction, spin-up".into(), inclined, spin),
        ("bottomed out 14 ft/s".into(), gear("naca1154", &[]), landing_fps(14.0, 1.0)),
        ("bottomed out, no air".into(), gear("theisen", &[("strut.max_stroke", "0.6 ft")]), landing_fps(8.86, 1.0)),
        ("rebound, K_L 0.667".into(), gear("naca1154", &[]), landing_fps(8.0, 0.667)),
        ("Theisen gear".into(), gear("theisen", &[]), landing_fps(8.86, 1.0)),
    ]
}

/// The peak metrics compared.
pub fn peaks(o: &Outcome) -> [(&'static str, f64); 7] {
    [
        ("peak_ground_force_n", o.peaks.peak_ground_force_n),
        ("peak_strut_force_n", o.peaks.peak_strut_force_n),
        ("peak_upper_accel_g", o.peaks.peak_upper_accel_g),
        ("peak_lower_accel_g", o.peaks.peak_lower_accel_g),
        ("max_stroke_m", o.peaks.max_stroke_m),
        ("max_tire_deflection_m", o.peaks.max_tire_deflection_m),
        ("max_stroke_rate_mps", o.peaks.max_stroke_rate_mps),
    ]
}

/// The convergence checks.
pub fn checks() -> Vec<Check> {
    let mut c = Vec::new();
    for (name, gear, landing) in cases() {
        let (d, t) = (run(&gear, &landing, &default_opts()), run(&gear, &landing, &tight_opts()));
        let case = format!("convergence: {name}");
        c.push(Check::finding(
            &case,
            &format!("status {} equals the reference's", d.status.as_str()),
            "rtol 1e-10 reference run",
            d.status == t.status,
        ));
        for ((m, dv), (_, tv)) in peaks(&d).iter().zip(peaks(&t).iter()) {
            if *tv != 0.0 {
                c.push(Check::value(&case, m, *tv, "rtol 1e-10 reference run", *dv, Tolerance::Relative(1e-3)));
            }
        }
        c.push(Check::value(
            &case,
            "energy balance residual at rtol 1e-10",
            0.0,
            "energy balance of the NACA Rep. 1154 model",
            t.energy_error,
            Tolerance::Absolute(1e-6),
        ));
    }
    c
}
