//! Errors of the core crate. Every variant names what is wrong, so a one-line report is enough.

use alloc::string::String;

/// Everything that can go wrong in `cojump-core`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CoreError {
    /// A vector or matrix given to an algorithm has the wrong size.
    #[error("{what}: expected length {expected}, got {got}")]
    DimensionMismatch {
        /// What was given (e.g. `"q"`).
        what: &'static str,
        /// Length the model needs.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// A value given to an algorithm is NaN or infinite.
    #[error("{what}[{index}] is not finite ({value})")]
    NonFinite {
        /// What was given (e.g. `"tau"`).
        what: &'static str,
        /// First offending index.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// The base quaternion of a configuration is far from unit length.
    #[error("q[3..7]: base quaternion has norm {norm}, expected 1")]
    BadQuaternion {
        /// Its norm.
        norm: f64,
    },
    /// A robot description is inconsistent.
    #[error("{element}: {reason}")]
    InvalidModel {
        /// The element at fault, e.g. `link "FL_calf"` or `joint "FL_hip_joint"`.
        element: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A robot file could not be read or parsed.
    #[error("{path}: {reason}")]
    Io {
        /// The file.
        path: String,
        /// Why it failed.
        reason: String,
    },
    /// The canonical leg order (FL, FR, RL, RR × hip, thigh, calf) cannot be read off the joint
    /// names.
    #[error("cannot map joint {slot} of the canonical leg order: {reason}")]
    LegMapping {
        /// The canonical slot, e.g. `FL_thigh`.
        slot: String,
        /// Why.
        reason: String,
    },
    /// A name that the model does not have.
    #[error("no {kind} named \"{name}\" in the model")]
    UnknownName {
        /// `"frame"`, `"joint"` or `"body"`.
        kind: &'static str,
        /// The name asked for.
        name: String,
    },
}

/// Result alias of the core crate.
pub type Result<T> = core::result::Result<T, CoreError>;

impl CoreError {
    pub(crate) fn invalid(element: impl Into<String>, reason: impl Into<String>) -> Self {
        CoreError::InvalidModel {
            element: element.into(),
            reason: reason.into(),
        }
    }
}

/// Checks a length at the API boundary.
#[inline]
pub(crate) fn check_len(what: &'static str, expected: usize, got: usize) -> Result<()> {
    if expected == got {
        Ok(())
    } else {
        Err(CoreError::DimensionMismatch {
            what,
            expected,
            got,
        })
    }
}

/// Checks that every value is finite.
pub fn check_finite(what: &'static str, x: &[f64]) -> Result<()> {
    match x.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(CoreError::NonFinite {
            what,
            index,
            value: x[index],
        }),
    }
}
