//! What the landing regulations say, as numbers the engine can use: the kinds of regulatory
//! check a campaign can ask for, and the formulas of old Part 23 (descent velocity from wing
//! loading, the drop-rig equivalents of a landing).
//!
//! Sources: 14 CFR Part 25 and CS-25, and 14 CFR Part 23 before Amdt 23-64, with the tags of
//! docs/reference.md: `[V]` read in the cited text, `[D]` derived from it. This paraphrases the rules; a user
//! must check the official current text. Nothing here reads files or runs cases: the campaign
//! reads `[regulation]` (`campaign::regulation`), and `compliance` applies the checks to a
//! finished campaign and writes `compliance.json`.

use serde::{Deserialize, Serialize};

pub mod compliance;

use crate::units::{FT, G, INCH, LBF};

/// One pound per square foot, in pascals (a wing loading).
pub const LB_PER_FT2: f64 = LBF / (FT * FT);

/// What a campaign demonstrates, and so which checks `compliance.json` holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RegulationKind {
    /// Part 25 / CS-25 limit landing (25.473): the limit load factor, an output of the dynamic
    /// analysis, against the design value; lift not above weight.
    Limit,
    /// Part 25 / CS-25 reserve energy (25.723(b)): the gear must not fail. The engine cannot see
    /// fracture, so every check is reported, or failed, never passed.
    ReserveEnergy,
    /// Old Part 23 limit landing (23.473(d), (e); 23.725): the limit inertia load factor, lift up
    /// to 0.667 of the weight, plus the drop-rig equivalents of the worst case.
    Part23Limit,
    /// Old Part 23 reserve energy (23.723(b); 23.727): 1.2 x the limit descent velocity with lift
    /// equal to weight; the gear may yield but not fail. Reported like `ReserveEnergy`, plus the
    /// drop-rig equivalents.
    Part23Reserve,
}

impl RegulationKind {
    /// Every kind, in the order the messages list them.
    pub const ALL: [RegulationKind; 4] = [Self::Limit, Self::ReserveEnergy, Self::Part23Limit, Self::Part23Reserve];

    /// The name written in `[regulation] kind` and in `compliance.json`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Limit => "limit",
            Self::ReserveEnergy => "reserve_energy",
            Self::Part23Limit => "part23_limit",
            Self::Part23Reserve => "part23_reserve",
        }
    }

    /// The kind named `name`, if any.
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.as_str() == name)
    }

    /// Whether the rule asks that the gear not fail (reserve energy): then no check can pass.
    pub fn is_reserve(self) -> bool {
        matches!(self, Self::ReserveEnergy | Self::Part23Reserve)
    }

    /// Whether the report adds the drop-rig equivalents of 23.725.
    pub fn is_part23(self) -> bool {
        matches!(self, Self::Part23Limit | Self::Part23Reserve)
    }

    /// The lift / weight the rule allows, lowest and highest, and the paragraph that says so.
    pub fn lift_range(self) -> (f64, f64, &'static str) {
        match self {
            // 25.473(b) and 25.723(b): "not exceeding airplane weight" [V].
            Self::Limit => (0.0, 1.0, "14 CFR 25.473(b): lift not above weight"),
            Self::ReserveEnergy => (0.0, 1.0, "14 CFR 25.723(b): lift not greater than weight"),
            // 23.473(e) "up to two-thirds", 23.725(b) "not more than 0.667" [V].
            Self::Part23Limit => (0.0, 0.667, "14 CFR 23.473(e), 23.725(b): lift up to 0.667 of the weight"),
            // 23.723(b): "wing lift equal to the weight" [V].
            Self::Part23Reserve => (1.0, 1.0, "14 CFR 23.723(b): lift equal to the weight"),
        }
    }
}

/// The `[regulation]` table of a campaign: which rule its cases stand for.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Regulation {
    /// The regulation and paragraph, as text (`14 CFR 25.473(a)(2), (b)`).
    pub rule: String,
    /// How sure the citation is: `[V]`, `[D]` or `[U]` (docs/reference.md, Confidence tags).
    pub tag: String,
    /// Which checks apply.
    pub kind: RegulationKind,
    /// The campaign's own notes, copied into `compliance.json`.
    pub notes: Vec<String>,
}

/// The limit descent velocity of old Part 23, m/s, for wing loading `wing_loading_pa`:
/// V = 4.4 (W/S)^(1/4) ft/s with W/S in lb/ft^2, but not less than 7 ft/s and no more than
/// 10 ft/s needed (14 CFR 23.473(d) `[V]`).
pub fn part23_descent_velocity_mps(wing_loading_pa: f64) -> f64 {
    let v_fps = 4.4 * (wing_loading_pa / LB_PER_FT2).powf(0.25);
    v_fps.clamp(7.0, 10.0) * FT
}

/// The free-drop height that gives sink rate `sink_rate_mps`: h = V^2 / (2 g), m
/// (14 CFR 23.725(a), consistent with 23.473(d) `[D]`).
pub fn drop_height_m(sink_rate_mps: f64) -> f64 {
    sink_rate_mps * sink_rate_mps / (2.0 * G)
}

/// The drop-test equivalent of one landing (14 CFR 23.725(b), (e) `[V]`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DropRig {
    /// The case it is computed for.
    pub case_id: u64,
    /// Free drop height h = V^2 / (2 g), m.
    pub h_m: f64,
    /// The same, in inches (the unit of the rule).
    pub h_in: f64,
    /// d: largest tire deflection plus the vertical component of the largest stroke, m.
    pub d_m: f64,
    /// The same, in inches.
    pub d_in: f64,
    /// W: the static weight on the gear, (m1 + m2) g, N.
    pub weight_n: f64,
    /// L: lift / weight.
    pub lift_factor: f64,
    /// W_e = W [h + (1 - L) d] / (h + d), N: the weight to drop without lift.
    pub effective_weight_n: f64,
    /// The same, in lbf.
    pub effective_weight_lbf: f64,
    /// n_j = F_v,max / W_e: the drop mass's load factor (its acceleration in g plus 1).
    pub n_j: f64,
    /// n = n_j W_e / W + L, the limit inertia load factor of 23.725(e).
    pub n: f64,
}

impl DropRig {
    /// The drop-rig equivalents of case `case_id`: sink rate, lift / weight, weight on the gear
    /// (N), largest tire deflection and stroke (m), strut inclination (rad) and largest vertical
    /// ground force (N).
    #[allow(clippy::too_many_arguments)] // the rule's own list of quantities
    pub fn of_case(
        case_id: u64,
        sink_rate_mps: f64,
        lift_factor: f64,
        weight_n: f64,
        max_tire_deflection_m: f64,
        max_stroke_m: f64,
        inclination_rad: f64,
        peak_ground_force_n: f64,
    ) -> DropRig {
        let h_m = drop_height_m(sink_rate_mps);
        // 23.725(b): "the tire deflection ... plus the vertical component of the axle travel".
        let d_m = max_tire_deflection_m + max_stroke_m * inclination_rad.cos();
        let effective_weight_n = weight_n * (h_m + (1.0 - lift_factor) * d_m) / (h_m + d_m);
        let n_j = peak_ground_force_n / effective_weight_n;
        DropRig {
            case_id,
            h_m,
            h_in: h_m / INCH,
            d_m,
            d_in: d_m / INCH,
            weight_n,
            lift_factor,
            effective_weight_n,
            effective_weight_lbf: effective_weight_n / LBF,
            n_j,
            n: n_j * effective_weight_n / weight_n + lift_factor,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ft/s of a velocity in m/s.
    fn fps(v_mps: f64) -> f64 {
        v_mps / FT
    }

    #[test]
    fn part23_descent_velocity_and_its_clamps() {
        // A worked example [D]: W/S = 15 lb/ft^2 gives 4.4 x 15^0.25 = 8.66 ft/s.
        assert!((fps(part23_descent_velocity_mps(15.0 * LB_PER_FT2)) - 8.66).abs() < 0.005);
        // 23.473(d) [D]: the clamps bind at (7/4.4)^4 = 6.41 and (10/4.4)^4 = 26.68 lb/ft^2 (W/S
        // rounded to 2 decimals there, so V within 0.005 ft/s).
        assert!((fps(part23_descent_velocity_mps(6.41 * LB_PER_FT2)) - 7.0).abs() < 0.005);
        assert!((fps(part23_descent_velocity_mps(26.68 * LB_PER_FT2)) - 10.0).abs() < 0.005);
        // Beyond them the clamp holds (up to the round trip through m/s).
        assert!((fps(part23_descent_velocity_mps(3.0 * LB_PER_FT2)) - 7.0).abs() < 1e-12);
        assert!((fps(part23_descent_velocity_mps(60.0 * LB_PER_FT2)) - 10.0).abs() < 1e-12);
        // Just inside the clamps the formula itself acts.
        assert!(fps(part23_descent_velocity_mps(7.0 * LB_PER_FT2)) > 7.0);
        assert!(fps(part23_descent_velocity_mps(25.0 * LB_PER_FT2)) < 10.0);
    }

    #[test]
    fn drop_heights_of_the_old_rules() {
        // h = V^2 / (2 g) [D]: 18.65 in at 10 ft/s, 6.71 in at 6 ft/s, 26.85 in at 12 ft/s.
        for (v_fps, h_in) in [(10.0, 18.65), (6.0, 6.71), (12.0, 26.85)] {
            assert!((drop_height_m(v_fps * FT) / INCH - h_in).abs() < 0.005, "{v_fps} ft/s");
        }
    }

    #[test]
    fn effective_weight_of_the_worked_example() {
        // A worked example of 23.725 [D]: h = 13.94 in, d = 8 in, L = 2/3: W_e/W = 0.757.
        let (h_m, d_m) = (13.94 * INCH, 8.0 * INCH);
        let sink = (2.0 * G * h_m).sqrt();
        let rig = DropRig::of_case(0, sink, 2.0 / 3.0, 1000.0, d_m, 0.0, 0.0, 2500.0);
        assert!((rig.h_in - 13.94).abs() < 1e-9 && (rig.d_in - 8.0).abs() < 1e-9);
        assert!((rig.effective_weight_n / rig.weight_n - 0.757).abs() < 5e-4, "{}", rig.effective_weight_n);
        // 23.725(e): n = n_j W_e / W + L is F / W + L whatever W_e is.
        assert!((rig.n - (2.5 + 2.0 / 3.0)).abs() < 1e-12);
        // With L = 1 (the reserve test) W_e = W h / (h + d) [D].
        let rig = DropRig::of_case(0, sink, 1.0, 1000.0, d_m, 0.0, 0.0, 2500.0);
        assert!((rig.effective_weight_n - 1000.0 * 13.94 / 21.94).abs() < 1e-9);
    }

    #[test]
    fn axle_travel_is_the_vertical_component_of_the_stroke() {
        let rig = DropRig::of_case(0, 3.0, 0.5, 1000.0, 0.05, 0.2, 60f64.to_radians(), 3000.0);
        assert!((rig.d_m - (0.05 + 0.1)).abs() < 1e-12);
    }

    #[test]
    fn kinds_round_trip_their_names() {
        for k in RegulationKind::ALL {
            assert_eq!(RegulationKind::parse(k.as_str()), Some(k));
            assert_eq!(serde_json::to_string(&k).unwrap(), format!("\"{}\"", k.as_str()));
        }
        assert_eq!(RegulationKind::parse("reserve"), None);
    }
}
