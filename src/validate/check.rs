//! One row of the validation table: a computed quantity against an expected value with its source.

/// How a computed value is compared with the expected one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Tolerance {
    /// |computed - expected| <= tol * |expected|.
    Relative(f64),
    /// |computed - expected| <= tol.
    Absolute(f64),
    /// A true/false finding (expected 1 = true); passes when computed is 1.
    Holds,
}

/// A validation check.
#[derive(Clone, Debug)]
pub struct Check {
    /// Validation case, e.g. "NACA 1154 V2".
    pub case: String,
    /// What is compared, with its unit.
    pub quantity: String,
    /// Expected value.
    pub expected: f64,
    /// Where the expected value comes from (report, equation, analytic solution).
    pub source: String,
    /// Value computed by the engine.
    pub computed: f64,
    /// Comparison rule.
    pub tolerance: Tolerance,
}

impl Check {
    /// A numeric comparison.
    pub fn value(case: &str, quantity: &str, expected: f64, source: &str, computed: f64, tolerance: Tolerance) -> Self {
        Check { case: case.into(), quantity: quantity.into(), expected, source: source.into(), computed, tolerance }
    }

    /// A finding that must hold (for example "lower C_d raises the peak acceleration").
    pub fn finding(case: &str, quantity: &str, source: &str, holds: bool) -> Self {
        Check::value(case, quantity, 1.0, source, if holds { 1.0 } else { 0.0 }, Tolerance::Holds)
    }

    /// Whether the computed value satisfies the tolerance (NaN never passes).
    pub fn passed(&self) -> bool {
        let d = (self.computed - self.expected).abs();
        match self.tolerance {
            Tolerance::Relative(tol) => d <= tol * self.expected.abs(),
            Tolerance::Absolute(tol) => d <= tol,
            Tolerance::Holds => self.computed == 1.0,
        }
    }
}
