//! Typed errors of the trainers. Every variant names what is wrong.

use std::path::PathBuf;

/// Everything a trainer, network or checkpoint call can refuse.
#[derive(Debug, thiserror::Error)]
pub enum TrainError {
    /// A slice or batch has the wrong length.
    #[error("{what}: expected length {expected}, got {got}")]
    Shape {
        /// What was given.
        what: String,
        /// Length needed.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// A configuration value is out of range.
    #[error("config {field}: {reason}")]
    Config {
        /// The field.
        field: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// A value from the env (observation, state, reward) or a loss is NaN or infinite.
    #[error("{what} is not finite (first at index {index})")]
    NonFinite {
        /// What holds the value.
        what: String,
        /// First offending index.
        index: usize,
    },
    /// The environment refused a call.
    #[error("env: {0}")]
    Env(Box<dyn std::error::Error + Send + Sync>),
    /// A checkpoint could not be written or read.
    #[error(transparent)]
    Checkpoint(#[from] CheckpointError),
}

/// Why a checkpoint was refused.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    /// Reading or writing the file failed.
    #[error("checkpoint {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// The file ends early (e.g. a crash while copying it).
    #[error("checkpoint truncated: {0}")]
    Truncated(String),
    /// The file does not parse or its content does not hash to the stored checksum.
    #[error("checkpoint corrupt: {0}")]
    Corrupt(String),
    /// The checkpoint was made for another configuration or env.
    #[error("checkpoint does not match: {field} is {found} in the checkpoint, {expected} here")]
    Mismatch {
        /// What differs (e.g. `agent 1 actor sizes`, `mode`, `num_envs`).
        field: String,
        /// The value this trainer has.
        expected: String,
        /// The value in the checkpoint.
        found: String,
    },
}

/// Shorthand for results of this crate.
pub type Result<T, E = TrainError> = std::result::Result<T, E>;

pub(crate) fn shape(what: impl Into<String>, expected: usize, got: usize) -> TrainError {
    TrainError::Shape {
        what: what.into(),
        expected,
        got,
    }
}

/// Fails with [`TrainError::NonFinite`] at the first NaN/∞ of `v`.
pub(crate) fn check_finite(what: &str, v: &[f32]) -> Result<()> {
    check_finite_with(v, || what.to_string())
}

/// [`check_finite`] with a lazily built name (no allocation unless it fails).
pub(crate) fn check_finite_with(v: &[f32], what: impl FnOnce() -> String) -> Result<()> {
    match v.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(index) => Err(TrainError::NonFinite {
            what: what(),
            index,
        }),
    }
}
