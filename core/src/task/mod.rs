//! The Co-jump task (paper §III–IV), per step and per robot:
//!
//! - [`observation`]: `o_t^i ∈ R^52`, the critic state `s_t ∈ R^107`, the command and its
//!   ballistic derivation from the target;
//! - [`phase`]: Initial → Flight → Landing from foot contacts, with takeoff/touchdown events;
//! - [`success`]: standard and flip success of Robot J, termination checks;
//! - [`reward`]: every term of the reward table, weighted per robot;
//! - [`tolerance`]: dm_control's `f_tol`;
//! - [`env`]: the single-scene episode (reset, step) over a physics backend.

pub mod env;
pub mod observation;
pub mod phase;
pub mod reward;
pub mod success;
pub mod tolerance;
