//! Variance-based sensitivity analysis (`touchdown sensitivity`): the first-order and total
//! Sobol indices of every metric of a campaign with respect to each of its scattered inputs.
//!
//! The sample is a campaign run with `sampling = "saltelli"` (`campaign::Sampler`), so it is
//! sharded, resumed and verified like any other; `estimator` turns its metric columns into
//! indices and knows nothing of files; `output` reads the sample's `cases.parquet` and writes
//! `sensitivity.parquet`.

mod estimator;
mod output;

pub use estimator::{CONFIDENCE, Estimate, Indices, SaltelliValues, sobol_indices};
pub use output::{
    MAIN_METRICS, SENSITIVITY_FILE, Sensitivity, SensitivityRow, compute, keys, read, sensitivity_schema, write,
};
