//! Gear files: TOML with units, read into `model::params`.
