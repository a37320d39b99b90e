//! # cojump
//!
//! Two quadrupeds learning to jump together. This facade crate re-exports the workspace's
//! crates and holds the `cojump` command-line tool.
//!
//! * [`core`] — `cojump-core`: spatial algebra, robot [`core::Model`]s from URDF,
//!   Featherstone's algorithms over a preallocated [`core::Data`], contact, the Co-jump task,
//!   deployment inference ([`core::policy`]);
//! * [`trainers`] — `cojump-trainers`: MLP, PPO, MAPPO / IPPO, checkpoints;
//! * [`native`] — the default physics backend;
//! * [`config`] (task presets), [`vec_env`] (N envs in parallel), [`train`] (the Co-jump task
//!   as a trainer env with curricula), [`replay`] (recorded episodes: page, video, plots),
//!   [`onnx`] (actors as ONNX models), [`cli`] (the `cojump` tool).

pub use cojump_core as core;
pub use cojump_trainers as trainers;

// Each module's docs are its own `//!` (an outer `///` here would make rustdoc resolve the
// module's links from this file).
#[cfg(feature = "native")]
pub mod baseline;
pub mod cli;
pub mod config;
pub mod onnx;
#[cfg(feature = "native")]
pub mod plot;
#[cfg(feature = "native")]
pub mod replay;
pub mod robots;
#[cfg(feature = "native")]
pub mod solo;
#[cfg(feature = "native")]
pub mod train;
#[cfg(feature = "native")]
pub mod vec_env;

#[cfg(feature = "mujoco")]
pub use cojump_mujoco as mujoco;
#[cfg(feature = "native")]
pub use cojump_native as native;
