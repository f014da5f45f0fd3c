//! What is integrated (the continuous state) and what switches (the discrete state).

/// Number of continuous state variables.
pub const N_STATE: usize = 8;

/// Indices into the continuous state vector `y`.
pub mod ix {
    /// z1, upper-mass displacement, m (positive down).
    pub const Z1: usize = 0;
    /// z2, lower-mass displacement = tire deflection, m.
    pub const Z2: usize = 1;
    /// dz1/dt, m/s.
    pub const V1: usize = 2;
    /// dz2/dt, m/s.
    pub const V2: usize = 3;
    /// Wheel angular velocity, rad/s.
    pub const OMEGA: usize = 4;
    /// Work of the strut's vertical force on the relative motion, J.
    pub const W_STRUT: usize = 5;
    /// Work of the ground force on the tire, J.
    pub const W_TIRE: usize = 6;
    /// Work of the axial strut force over the stroke (integral of F_s ds), J.
    pub const W_AXIAL: usize = 7;
}

/// Whether the strut telescopes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Phase {
    /// Rigid (1 DOF): before breakout, after top-out, or stuck by static friction, at a stroke.
    Locked {
        /// The stroke at which the strut is held, m.
        stroke_m: f64,
    },
    /// Telescoping (2 DOF), sliding in the direction `slip_dir` (+1 compression, -1 extension).
    Free {
        /// Direction of relative motion that friction opposes.
        slip_dir: f64,
    },
}

/// The discrete state of one landing, changed only at events.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Discrete {
    /// Locked or telescoping.
    pub phase: Phase,
    /// Largest tire deflection reached so far (hysteresis memory), m.
    pub tire_max_deflection_m: f64,
    /// The wheel has reached rolling speed: no more spin-up drag.
    pub spun_up: bool,
    /// The ground's bumps are in place (from the start, or since Bendix's placement event).
    pub bumps_placed: bool,
    /// Shift of the bumps from their given positions along the deck, m (Bendix's placement).
    pub bump_shift_m: f64,
    /// Some footprint spring is on a bump (set at the bumps' edges, between which it holds).
    pub on_bump: bool,
}
