//! Monte Carlo campaigns (docs/reference.md, Campaign files): a campaign file, its inputs and how they are drawn,
//! and the run that streams the cases through an engine into Parquet (docs/reference.md, Outputs).
//!
//! `spec` mirrors the TOML; `plan` checks it into a `Campaign`; `distributions`, `normal` and
//! `sampling` draw case i's inputs as a pure function of (seed, i); `cases_file` reads a table
//! of explicit cases; `shard` slices a campaign (or takes the slice a scheduler gives); `runner` runs it,
//! `checkpoint` keeps its completed batches so that a killed run resumes; `merge` joins shard outputs;
//! `verify` checks a finished output against its manifest's digests.

mod cases_file;
mod checkpoint;
mod distributions;
mod error;
mod merge;
mod normal;
mod plan;
mod regulation;
mod runner;
mod sampling;
mod shard;
mod spec;
mod verify;

pub use checkpoint::{WORK_DIR, checkpoint_in};
pub use distributions::{Distribution, Law, U_MAX, U_MIN};
pub use error::CampaignError;
pub use merge::{ROW_PROVENANCE, merge};
pub use normal::{cdf as normal_cdf, quantile as normal_quantile};
pub use plan::{Campaign, Input, Overrides, WEIGHT_COLUMN, sha256_hex};
pub use runner::{DEFAULT_BATCH_SIZE, RESULT_FILES, RunEvent, RunOptions, run_campaign, sample_batch};
pub use sampling::{Permutation, Sampler, Sampling, unit};
pub use shard::{SHARD_COUNT_VAR, SchedulerShard, Shard, scheduler_shard};
pub use spec::CampaignSpec;
pub use verify::{NotAnOutput, Verification, verify};
