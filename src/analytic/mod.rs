//! Closed-form and dimensionless solutions from the source reports, used to validate the engine.
