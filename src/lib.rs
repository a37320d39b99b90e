//! # cojump
//!
//! Two quadrupeds learning to jump together. This facade crate re-exports the workspace's
//! crates and holds the `cojump` command-line tool.
//!
//! * [`core`] — `cojump-core`: spatial algebra, robot [`core::Model`]s from URDF and
//!   Featherstone's algorithms over a preallocated [`core::Data`].

pub use cojump_core as core;

pub mod cli;
pub mod config;
pub mod robots;
#[cfg(feature = "native")]
pub mod vec_env;

#[cfg(feature = "native")]
pub use cojump_native as native;
