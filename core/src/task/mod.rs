//! The Co-jump task (paper §III–IV), per step and per robot:
//!
//! - [`observation`]: `o_t^i ∈ R^52`, the critic state `s_t ∈ R^107`, the command and its
//!   ballistic derivation from the target;
//! - [`phase`]: Initial → Flight → Landing from foot contacts, with takeoff/touchdown events;
//! - [`success`]: standard and flip success of Robot J, termination checks;
//! - [`reward`]: every term of the reward table, weighted per robot;
//! - [`tolerance`]: dm_control's `f_tol`;
//! - [`mod@env`]: the single-scene episode (reset, step) over a physics backend;
//! - [`scenes`]: the standard scenes (a robot standing, the Co-jump stack) and their placement;
//! - [`curriculum`]: the paper's curricula behind the `Curriculum` trait;
//! - [`randomization`]: the domain-randomisation table, sampled per episode;
//! - [`scripted`]: the scripted open-loop crouch-and-extend jump, for runs without a policy;
//! - [`metrics`]: the paper's evaluation metrics, accumulated per episode;
//! - [`mirror`]: the task's left–right mirror maps, for mirror-augmented training.

pub mod curriculum;
pub mod env;
pub mod metrics;
pub mod mirror;
pub mod observation;
pub mod phase;
pub mod randomization;
pub mod reward;
pub mod scenes;
pub mod scripted;
pub mod success;
pub mod tolerance;
