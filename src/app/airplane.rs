//! `touchdown airplane`: one landing of a whole airplane, its per-gear table and the airframe's
//! peaks.

use crate::airframe::{AirframeOptions, AirframeOutcome, load_airplane};
use crate::cli::AirplaneArgs;
use crate::error::Error;
use crate::gear::{Dimension, parse_quantity};

/// A flag's quantity in SI, or exit 2 naming the flag.
fn flag(name: &str, text: &Option<String>, dim: Dimension) -> Result<Option<f64>, Error> {
    text.as_deref()
        .map(|t| parse_quantity(t, dim).map_err(|e| Error::Input(format!("--{name} \"{t}\": {}", e.describe(None)))))
        .transpose()
}

/// Run `touchdown airplane`.
pub fn airplane(args: &AirplaneArgs) -> Result<(), Error> {
    let mut a = load_airplane(&args.airplane)?;
    let c = &mut a.conditions;
    let speed = |n, t| flag(n, t, Dimension::Velocity);
    let angle = |n, t| flag(n, t, Dimension::Angle);
    if let Some(v) = speed("sink-rate", &args.sink_rate)? {
        if v < 0.0 {
            return Err(Error::Input(format!("--sink-rate: must be >= 0, got {v} m/s")));
        }
        c.sink_rate_mps = v;
    }
    if let Some(v) = speed("forward-speed", &args.forward_speed)? {
        if v < 0.0 {
            return Err(Error::Input(format!("--forward-speed: must be >= 0, got {v} m/s")));
        }
        c.forward_speed_mps = v;
    }
    if let Some(v) = speed("lateral-speed", &args.lateral_speed)? {
        c.lateral_speed_mps = v;
    }
    if let Some(v) = angle("pitch", &args.pitch)? {
        c.pitch_rad = v;
    }
    if let Some(v) = angle("roll", &args.roll)? {
        c.roll_rad = v;
    }
    if let Some(v) = angle("yaw", &args.yaw)? {
        c.yaw_rad = v;
    }
    if let Some(k) = args.lift_factor {
        if !(0.0..=2.0).contains(&k) {
            return Err(Error::Input(format!("--lift-factor: must be in [0, 2], got {k}")));
        }
        a.aero.lift_factor = k;
    }
    let mut opts = AirframeOptions::default();
    if let Some(t) = flag("max-time", &args.max_time, Dimension::Time)? {
        if t <= 0.0 {
            return Err(Error::Input(format!("--max-time: must be > 0, got {t} s")));
        }
        opts.max_time_s = t;
    }
    let out = crate::airframe::land(&a, &opts).map_err(Error::Input)?;
    if args.json {
        println!("{}", out.to_json());
    } else {
        print_table(&args.airplane, &a, &out);
    }
    Ok(())
}

fn print_table(path: &std::path::Path, a: &crate::airframe::Airplane, o: &AirframeOutcome) {
    let c = &a.conditions;
    println!("airplane   {} ({})", path.display(), a.name);
    println!(
        "landing    sink {:.3} m/s, forward {:.2} m/s, lateral {:.3} m/s; pitch {:.2}, roll {:.2}, yaw {:.2} deg; lift factor {}",
        c.sink_rate_mps,
        c.forward_speed_mps,
        c.lateral_speed_mps,
        c.pitch_rad.to_degrees(),
        c.roll_rad.to_degrees(),
        c.yaw_rad.to_degrees(),
        a.aero.lift_factor
    );
    println!(
        "status     {} (ended by {} at {:.4} s; {} steps, {} rejected)",
        o.status.as_str(),
        o.end_reason.as_str(),
        o.end_time_s,
        o.steps,
        o.rejected_steps
    );
    println!();
    println!(
        "{:<12} {:>9} {:>12} {:>9} {:>12} {:>10} {:>9} {:>12} {:>10} {:>10}",
        "gear", "contact_s", "vertical_n", "at_s", "drag_n", "side_n", "side/vert", "strut_n", "stroke_m", "spin_up_s"
    );
    for g in &o.gears {
        let t = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.4}"));
        println!(
            "{:<12} {:>9} {:>12.1} {:>9.4} {:>12.1} {:>10.1} {:>9.3} {:>12.1} {:>10.4} {:>10}",
            g.name,
            t(g.first_contact_s),
            g.peak_vertical_n.max(0.0),
            g.time_peak_vertical_s,
            g.peak_drag_n,
            g.peak_side_n,
            g.side_to_vertical_at_peak,
            g.peak_strut_n,
            g.max_stroke_m,
            t(g.time_spin_up_s)
        );
    }
    println!();
    println!("c.g. peak upward acceleration {:.4} g at {:.4} s", o.peak_cg_accel_up_g, o.time_peak_cg_accel_up_s);
    println!(
        "load factors  n_x {:.4} .. {:.4}, n_y {:.4} .. {:.4}, n_z peak {:.4}",
        o.load_factor_x[0], o.load_factor_x[1], o.load_factor_y[0], o.load_factor_y[1], o.peak_load_factor_z
    );
    println!("peak rates    roll {:.3} deg/s, pitch {:.3} deg/s", o.peak_roll_rate_deg_s, o.peak_pitch_rate_deg_s);
    let seq: Vec<String> = o
        .contacts
        .iter()
        .map(|c| format!("{} {} {:.4} s", c.gear, if c.touchdown { "down" } else { "up" }, c.time_s))
        .collect();
    println!("contacts      {}", seq.join(", "));
    println!(
        "balances      energy {:.2e} of the initial kinetic energy, momentum {:.2e}, angular momentum {:.2e}",
        o.energy_error, o.momentum_error, o.angular_momentum_error
    );
}
