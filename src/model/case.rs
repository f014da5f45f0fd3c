//! The unit of work of both engines: one case, its gear and its landing.

use super::params::{GearParams, LandingConditions};
use super::reference::{FromReference, from_reference};

/// One case to integrate: its own gear (campaign inputs may change any gear key) and landing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CaseInput {
    /// Gear parameters of this case.
    pub gear: GearParams,
    /// Landing conditions of this case.
    pub landing: LandingConditions,
}

// A reference case in this model's float type (`reference`).
from_reference!(crate::model::CaseInput => CaseInput { gear, landing });
