//! NACA Report 1154 (Milwitzky & Cook, 1953): the breakout algebra, the printed
//! initial-velocity parameters, the drop tests and the report's parameter studies.

use super::check::{Check, Tolerance};
use super::runs::{damping_coefficient, default_opts, gear, landing_fps, linear_tire, regime1_only, run, tight_opts};
use crate::model::params::GearParams;
use crate::model::tire::loading_force_n;
use crate::units::{FT, G, LBF};

const SRC: &str = "NACA Rep. 1154";

/// All NACA 1154 checks.
pub fn checks() -> Vec<Check> {
    let mut c = Vec::new();
    breakout(&mut c);
    initial_velocity_parameter(&mut c);
    drop_tests(&mut c);
    tire_laws(&mut c);
    discharge_coefficient(&mut c);
    polytropic_exponent(&mut c);
    simplified_systems(&mut c);
    c
}

/// V1: phase 1 ends when the strut force reaches the preload (eqs. 12-15a), at 8.86 and 11.63
/// ft/s with the regime-1 power-law tire; and eq. (12) with an inclined strut and static friction.
fn breakout(c: &mut Vec<Check>) {
    let g = gear("naca1154", &[]);
    let (w1, w) = (g.mass.upper_kg * G, (g.mass.upper_kg + g.mass.lower_kg) * G);
    let f_a0 = g.strut.air_pressure_abs_pa * g.strut.pneumatic_area_m2;
    let k_l = 1.0;
    // Eq. (12) with phi = 0, F_H = 0: z''_s = -g (F_a0 + K_L W - W1) / W1.
    let acc = -G * (f_a0 + k_l * w - w1) / w1;
    let d = g.tire.diameter_m;
    let m_prime = 78.6e3 * LBF / d.powf(1.34);
    let r = 1.34;
    for v_fps in [8.86, 11.63] {
        let case = format!("NACA 1154 V1 {v_fps} ft/s");
        let o = run(&g, &landing_fps(v_fps, k_l), &tight_opts());
        let b = o.breakout.expect("the NACA gear breaks out");
        let v0 = v_fps * FT;
        // Eq. (13): z_s from the tire force at breakout; eq. (14): velocity; eq. (15a): time.
        let z_s = ((w / m_prime) * ((1.0 - k_l) - acc / G)).powf(1.0 / r);
        let zd_s =
            (v0 * v0 - 2.0 * G * m_prime / (w * (r + 1.0)) * z_s.powf(r + 1.0) + 2.0 * G * (1.0 - k_l) * z_s).sqrt();
        let t_s = 2.0 * z_s / (v0 + zd_s);
        c.push(Check::value(
            &case,
            "breakout acceleration z''_s, m/s^2",
            acc,
            &format!("{SRC} eq. (12)"),
            b.accel_mps2,
            Tolerance::Relative(2e-3),
        ));
        c.push(Check::value(
            &case,
            "breakout displacement z_s, m",
            z_s,
            &format!("{SRC} eq. (13)"),
            b.displacement_m,
            Tolerance::Relative(2e-3),
        ));
        c.push(Check::value(
            &case,
            "breakout velocity z'_s, m/s",
            zd_s,
            &format!("{SRC} eq. (14)"),
            b.velocity_mps,
            Tolerance::Relative(2e-3),
        ));
        // (15a) takes the velocity as linear in time: an approximation, hence 1 %.
        c.push(Check::value(
            &case,
            "breakout time t_s, s (eq. 15a approximation)",
            t_s,
            &format!("{SRC} eq. (15a)"),
            b.time_s,
            Tolerance::Relative(1e-2),
        ));
    }
    // Eq. (12) with phi = 10 deg and static friction (F_N > 0: upper sign), against the engine's
    // locked phase and breakout event, which solve eqs. (9), (11), (11a), (11b) directly.
    let phi = 10f64.to_radians();
    let gi = gear(
        "naca1154",
        &[
            ("strut.inclination_rad", "0.17453292519943295"),
            ("strut.upper_bearing_static_friction", "0.15"),
            ("strut.lower_bearing_static_friction", "0.1"),
            ("strut.upper_bearing_friction", "0.1"),
            ("strut.lower_bearing_friction", "0.08"),
        ],
    );
    let (l1, l2) = (gi.strut.bearing_spacing_m, gi.strut.axle_to_lower_bearing_m);
    let k_mu = 0.15 * l2 / l1 + 0.1 * (l2 / l1 + 1.0);
    let q = k_mu * phi.sin() - phi.cos();
    let acc_i = (f_a0 - q * (k_l * w - w1)) / ((w1 / G) * q);
    let o = run(&gi, &landing_fps(8.86, k_l), &tight_opts());
    let b = o.breakout.expect("the inclined gear breaks out");
    c.push(Check::value(
        "NACA 1154 V1 inclined",
        "breakout acceleration, phi 10 deg, K_mu 1.03, m/s^2",
        acc_i,
        &format!("{SRC} eqs. (11)-(12)"),
        b.accel_mps2,
        Tolerance::Relative(1e-6),
    ));
}

/// V2: the initial-velocity parameter u0' = z'0 A sqrt(g/(W1 a)) printed for approximations I
/// (a = 18.5e3 lb/ft) and II (a = 21.3e3 lb/ft), and the report's Delta-theta = 0.08 ~ 0.005 s.
fn initial_velocity_parameter(c: &mut Vec<Check>) {
    let g = gear("naca1154", &[]);
    let damping = damping_coefficient(&g);
    let w1 = g.mass.upper_kg * G;
    let v0 = 8.86 * FT;
    for (a_lb_ft, printed) in [(18.5e3, 2.57), (21.3e3, 2.39)] {
        let a = a_lb_ft * LBF / FT;
        let u0 = crate::analytic::initial_velocity_parameter(damping, w1, a, v0, G);
        c.push(Check::value(
            "NACA 1154 V2",
            &format!("u0' at 8.86 ft/s, a = {a_lb_ft} lb/ft"),
            printed,
            &format!("{SRC} text, Table III"),
            u0,
            Tolerance::Absolute(0.01),
        ));
    }
    let beta = (18.5e3 * LBF / FT * G / w1).sqrt();
    c.push(Check::value(
        "NACA 1154 V2",
        "time step of Delta-theta = 0.08, s",
        0.005,
        &format!("{SRC} App. A (\"about 0.005 s\")"),
        0.08 / beta,
        Tolerance::Absolute(5e-4),
    ));
}

/// V4/V5: the two drop tests. The report prints no peak values; its figures' axes bound them,
/// and its text says which force dominates when.
fn drop_tests(c: &mut Vec<Check>) {
    for (name, v_fps, force_axis_lb, a1_axis_g, a2_axis_g) in
        [("naca1154-fig3a", 8.86, 7e3, 3.0, 10.0), ("naca1154", 11.63, 12e3, 4.5, 12.0)]
    {
        let case = format!("NACA 1154 V{} {v_fps} ft/s", if v_fps < 10.0 { 4 } else { 5 });
        let g = gear(name, &[]);
        let o =
            run(&g, &landing_fps(v_fps, 1.0), &crate::solver::SolverOptions { record_history: true, ..default_opts() });
        let upper_force_lb = o.peaks.peak_upper_accel_g * g.mass.upper_kg * G / LBF;
        c.push(Check::finding(
            &case,
            &format!("peak force on upper mass within Fig. axis ({force_axis_lb} lb)"),
            &format!("{SRC} Figs. 4-5"),
            upper_force_lb < force_axis_lb && upper_force_lb > 0.3 * force_axis_lb,
        ));
        c.push(Check::finding(
            &case,
            &format!("peak upper-mass accel within Fig. axis ({a1_axis_g} g)"),
            &format!("{SRC} Figs. 6-7"),
            o.peaks.peak_upper_accel_g < a1_axis_g,
        ));
        c.push(Check::finding(
            &case,
            &format!("peak lower-mass accel within Fig. axis ({a2_axis_g} g)"),
            &format!("{SRC} Figs. 6-7"),
            o.peaks.peak_lower_accel_g < a2_axis_g,
        ));
        c.push(Check::finding(
            &case,
            "max stroke within Fig. axis (0.6 ft)",
            &format!("{SRC} Figs. 4(b), 5(b)"),
            o.peaks.max_stroke_m < 0.6 * FT,
        ));
        // "Through most of the impact the strut force is mainly hydraulic ... late in the stroke
        // the air force exceeds the hydraulic force."
        let at =
            |t: f64| o.history.iter().min_by(|a, b| (a.t_s - t).abs().total_cmp(&(b.t_s - t).abs())).expect("history");
        let peak = at(o.peaks.time_peak_strut_force_s);
        let late = at(o.peaks.time_max_stroke_s);
        c.push(Check::finding(
            &case,
            "hydraulic force dominates at the peak strut force",
            &format!("{SRC} discussion"),
            peak.hydraulic_force_n > peak.air_force_n,
        ));
        c.push(Check::finding(
            &case,
            "air force dominates at the maximum stroke",
            &format!("{SRC} discussion"),
            late.air_force_n > late.hydraulic_force_n,
        ));
        c.push(Check::finding(
            &case,
            "case ends through rebound (lift-off, K_L = 1)",
            "touchdown end criteria",
            o.end_reason == crate::solver::EndReason::LiftOff && o.status == crate::solver::Status::Ok,
        ));
    }
    // Bottoming (Fig. 5, 7): the bottoming regime raises the peak over the regime-1-only tire.
    let g = gear("naca1154", &[]);
    let with = run(&g, &landing_fps(11.63, 1.0), &default_opts());
    let mut g1 = g;
    g1.tire.law = regime1_only(&g);
    let without = run(&g1, &landing_fps(11.63, 1.0), &default_opts());
    c.push(Check::finding(
        "NACA 1154 V5 11.63 ft/s",
        "tire bottoming raises the peak upper-mass accel",
        &format!("{SRC} discussion, Fig. 7"),
        with.peaks.peak_upper_accel_g > without.peaks.peak_upper_accel_g,
    ));
    let z_b = crate::model::tire::kinks_m(&g.tire)[1].expect("bottoming break");
    c.push(Check::finding(
        "NACA 1154 V5 11.63 ft/s",
        "tire reaches its bottoming regime",
        &format!("{SRC} Fig. 5"),
        with.peaks.max_tire_deflection_m > z_b,
    ));
}

/// V6: tire representation at 8.86 ft/s.
fn tire_laws(c: &mut Vec<Check>) {
    let exact = gear("naca1154-fig3a", &[]);
    let l = landing_fps(8.86, 1.0);
    let mut r1 = exact;
    r1.tire.law = regime1_only(&exact);
    let mut lin = exact;
    lin.tire.law = linear_tire(47.9e3 / 2.25, -10.8e2);
    let (oe, o1, ol) =
        (run(&exact, &l, &default_opts()), run(&r1, &l, &default_opts()), run(&lin, &l, &default_opts()));
    let case = "NACA 1154 V6 8.86 ft/s";
    c.push(Check::finding(
        case,
        "regime-1-only tire gives a higher peak upper accel than exact",
        &format!("{SRC} discussion (ignoring regime 2)"),
        o1.peaks.peak_upper_accel_g > oe.peaks.peak_upper_accel_g,
    ));
    c.push(Check::finding(
        case,
        "linear-segment tire: higher peak lower-mass accel",
        &format!("{SRC} discussion"),
        ol.peaks.peak_lower_accel_g > oe.peaks.peak_lower_accel_g,
    ));
    c.push(Check::finding(
        case,
        "linear and exponential laws agree fairly well (upper peak within 5 %)",
        &format!("{SRC} discussion"),
        (ol.peaks.peak_upper_accel_g / oe.peaks.peak_upper_accel_g - 1.0).abs() < 0.05,
    ));
    // The rigid strut (no breakout) shows the largest possible rate of rise.
    let rigid = gear("naca1154-fig3a", &[("strut.air_pressure", "1e9 Pa")]);
    let hist = crate::solver::SolverOptions { record_history: true, ..default_opts() };
    let (or, oe) = (run(&rigid, &l, &hist), run(&exact, &l, &hist));
    c.push(Check::finding(
        case,
        "rigid strut: never breaks out",
        &format!("{SRC} Fig. 6 (dotted)"),
        or.status == crate::solver::Status::NoBreakout,
    ));
    // The rate of rise: the ground force at half the elastic gear's time to peak.
    let force_at =
        |o: &crate::solver::Outcome, t: f64| o.history.iter().find(|r| r.t_s >= t).map_or(0.0, |r| r.ground_force_n);
    let t_half = 0.5 * oe.peaks.time_peak_ground_force_s;
    c.push(Check::finding(
        case,
        "rigid strut: faster rise and higher ground-force peak",
        &format!("{SRC} discussion"),
        force_at(&or, t_half) > force_at(&oe, t_half) && or.peaks.peak_ground_force_n > oe.peaks.peak_ground_force_n,
    ));
    // Linear segment check of the report's tire laws: regime 1 and approximation II agree closely at z2 = 0.3 ft.
    let f_exp = loading_force_n(&r1.tire.law, 0.3 * FT);
    let f_lin = loading_force_n(&lin.tire.law, 0.3 * FT);
    c.push(Check::value(
        "NACA 1154 tire",
        "regime-1 force at z2 = 0.3 ft vs approx. II, lb",
        f_lin / LBF,
        "NACA Rep. 1154 Fig. 3 (z2/d is the variable)",
        f_exp / LBF,
        Tolerance::Relative(0.05),
    ));
}

fn with_tire_r1(g: GearParams) -> GearParams {
    let mut g1 = g;
    g1.tire.law = regime1_only(&g);
    g1
}

/// V7 / Conclusion 3: lower C_d means a higher peak upper-mass acceleration, lower peak
/// lower-mass acceleration, less stroke and telescoping velocity, more tire deflection; and only
/// the product C_d A_n matters.
fn discharge_coefficient(c: &mut Vec<Check>) {
    let l = landing_fps(8.86, 1.0);
    let outs: Vec<_> = ["1.0", "0.9", "0.8", "0.7"]
        .iter()
        .map(|cd| {
            run(&with_tire_r1(gear("naca1154-fig3a", &[("strut.discharge_coefficient", cd)])), &l, &default_opts())
        })
        .collect();
    let down = |f: &dyn Fn(&crate::solver::Outcome) -> f64| outs.windows(2).all(|w| f(&w[1]) < f(&w[0]));
    let up = |f: &dyn Fn(&crate::solver::Outcome) -> f64| outs.windows(2).all(|w| f(&w[1]) > f(&w[0]));
    let case = "NACA 1154 V7 C_d 1.0-0.7";
    let src = format!("{SRC} Fig. 8, Conclusion 3");
    c.push(Check::finding(case, "peak upper accel rises as C_d falls", &src, up(&|o| o.peaks.peak_upper_accel_g)));
    c.push(Check::finding(case, "peak lower accel falls as C_d falls", &src, down(&|o| o.peaks.peak_lower_accel_g)));
    c.push(Check::finding(case, "max stroke falls as C_d falls", &src, down(&|o| o.peaks.max_stroke_m)));
    c.push(Check::finding(case, "max stroke rate falls as C_d falls", &src, down(&|o| o.peaks.max_stroke_rate_mps)));
    c.push(Check::finding(
        case,
        "max tire deflection rises as C_d falls",
        &src,
        up(&|o| o.peaks.max_tire_deflection_m),
    ));
    // "Approximately proportional increase": 1.0 -> 0.7 raises the peak by a large fraction.
    let ratio = outs[3].peaks.peak_upper_accel_g / outs[0].peaks.peak_upper_accel_g;
    c.push(Check::finding(
        case,
        "peak upper accel C_d 0.7 / C_d 1.0 between 1.1 and 1/0.7",
        &src,
        ratio > 1.1 && ratio < 1.0 / 0.7,
    ));
    let base = gear("naca1154-fig3a", &[]);
    let mut scaled = base;
    scaled.strut.discharge_coefficient *= 0.5;
    scaled.strut.extension_discharge_coefficient *= 0.5;
    scaled.strut.orifice.area_m2[0] *= 2.0;
    let (ob, os) = (run(&base, &l, &default_opts()), run(&scaled, &l, &default_opts()));
    c.push(Check::value(
        "NACA 1154 V7",
        "peak upper accel, C_d/2 with 2 A_n vs C_d, g",
        ob.peaks.peak_upper_accel_g,
        &format!("{SRC} eq. (2): only C_d A_n enters"),
        os.peaks.peak_upper_accel_g,
        Tolerance::Relative(1e-12),
    ));
}

/// V8 / Conclusion 4: n between 1.0 and 1.3 barely changes the peak; n = 0 (constant pressure)
/// gives excessive stroke and time to maximum stroke with a similar force history.
fn polytropic_exponent(c: &mut Vec<Check>) {
    let l = landing_fps(8.86, 1.0);
    let o =
        |n: &str| run(&with_tire_r1(gear("naca1154-fig3a", &[("strut.polytropic_exponent", n)])), &l, &default_opts());
    let (o13, o112, o10, o0) = (o("1.3"), o("1.12"), o("1.0"), o("0"));
    let case = "NACA 1154 V8 n study";
    let src = format!("{SRC} Fig. 9, Conclusion 4");
    let spread = [&o13, &o10]
        .iter()
        .map(|x| (x.peaks.peak_upper_accel_g / o112.peaks.peak_upper_accel_g - 1.0).abs())
        .fold(0.0, f64::max);
    c.push(Check::value(
        case,
        "peak upper accel spread over n = 1.0..1.3 (within 3 %)",
        0.0,
        &src,
        spread,
        Tolerance::Absolute(0.03),
    ));
    c.push(Check::finding(
        case,
        "n = 0 enlarges the maximum stroke",
        &src,
        o0.peaks.max_stroke_m > 1.05 * o112.peaks.max_stroke_m,
    ));
    c.push(Check::finding(
        case,
        "n = 0 lengthens the time to maximum stroke",
        &src,
        o0.peaks.time_max_stroke_s > o112.peaks.time_max_stroke_s,
    ));
    c.push(Check::finding(
        case,
        "n = 0: peak strut force in good agreement (within 5 %)",
        &src,
        (o0.peaks.peak_strut_force_n / o112.peaks.peak_strut_force_n - 1.0).abs() < 0.05,
    ));
}

/// V9 / Fig. 10: the simplified system (no air, linear tire) against the exact solution, and the
/// lower mass W2 = 131 lb against W2 -> 0.
fn simplified_systems(c: &mut Vec<Check>) {
    let l = landing_fps(8.86, 1.0);
    let exact = run(&gear("naca1154-fig3a", &[]), &l, &default_opts());
    let simple = |w2: &str| {
        // No air spring: the report's simplified system has no stroke limit either.
        let mut g = gear(
            "naca1154-fig3a",
            &[
                ("strut.air_pressure", "0 Pa"),
                ("strut.air_volume", "1 ft^3"),
                ("strut.max_stroke", "1.5 ft"),
                ("mass.lower", w2),
            ],
        );
        g.tire.law = linear_tire(21.3e3, -1080.0);
        g
    };
    let s131 = run(&simple("131 lb"), &l, &default_opts());
    let s0 = run(&simple("0.5 lb"), &l, &default_opts());
    let case = "NACA 1154 V9 simplified";
    let src = format!("{SRC} Fig. 10 and its discussion");
    c.push(Check::finding(
        case,
        "no air, linear tire: peak upper accel slightly lower (0-10 %)",
        &src,
        s131.peaks.peak_upper_accel_g < exact.peaks.peak_upper_accel_g
            && s131.peaks.peak_upper_accel_g > 0.9 * exact.peaks.peak_upper_accel_g,
    ));
    c.push(Check::finding(
        case,
        "no air, linear tire: peak stroke somewhat higher",
        &src,
        s131.peaks.max_stroke_m > exact.peaks.max_stroke_m,
    ));
    c.push(Check::finding(
        case,
        "W2 -> 0 mainly reduces the tire deflection",
        &src,
        s0.peaks.max_tire_deflection_m < s131.peaks.max_tire_deflection_m,
    ));
    c.push(Check::finding(
        case,
        "W2 = 131 lb and W2 -> 0 agree closely (peak within 3 %)",
        &src,
        (s0.peaks.peak_upper_accel_g / s131.peaks.peak_upper_accel_g - 1.0).abs() < 0.03,
    ));
    // W2 -> 0 with approximation II is the generalized solution (eq. 21) at u0' = 2.39, converted
    // with the generalized solution's scale factors: peak acceleration = u2_max a / A.
    let g = simple("0.5 lb");
    let damping = damping_coefficient(&g);
    let a = 21.3e3 * LBF / FT;
    let u0 = crate::analytic::initial_velocity_parameter(damping, g.mass.upper_kg * G, a, l.sink_rate_mps, G);
    let generalized = crate::analytic::generalized::generalized_solution(u0);
    let peak_g = generalized.u2_max * a / damping / G;
    c.push(Check::value(
        "NACA 1154 V9 W2 -> 0",
        "peak upper accel vs generalized solution, g",
        peak_g,
        &format!("{SRC} eq. (21) and its scale factors"),
        s0.peaks.peak_upper_accel_g,
        Tolerance::Relative(5e-3),
    ));
}
