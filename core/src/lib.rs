//! # cojump-core
//!
//! The no_std core of cojump: spatial algebra, an immutable robot [`Model`] with a
//! preallocated [`Data`] workspace, and Featherstone's algorithms over them — forward
//! kinematics, RNEA, CRBA (+ tree-sparse factorisation), ABA, Jacobians, energies and
//! configuration integration on SE(3).
//!
//! Conventions are Pinocchio's free-flyer convention exactly:
//! `q = [p (3), quat x y z w (4), joints]`, `v = [base linear (3), base angular (3), joints]`,
//! base velocities in the base frame; spatial vectors are `[linear; angular]`.
//!
//! Features: `std` (default) links std; `urdf` (default, needs `std`) loads URDF files through
//! urdf-rs. Without default features the crate is `#![no_std]` + `alloc`.
#![cfg_attr(not(feature = "std"), no_std)]
#![warn(missing_docs)]

extern crate alloc;

pub mod aba;
pub mod actuator;
pub mod backend;
pub mod configuration;
pub mod contact;
pub mod crba;
pub mod curriculum;
pub mod data;
pub mod energy;
pub mod error;
pub mod jacobian;
pub mod kinematics;
pub mod legs;
pub mod math;
pub mod metrics;
pub mod model;
/// Deployment inference: the `Policy` trait and the exported MLP actor with its normaliser.
pub mod policy;
pub mod randomization;
pub mod rnea;
pub mod scenes;
pub mod spatial;
pub mod task;
#[cfg(feature = "urdf")]
pub mod urdf;

pub use data::Data;
pub use error::{CoreError, Result};
pub use legs::LegMap;
pub use model::{Joint, JointKind, Model, ModelBuilder, RootKind, Shape};
pub use spatial::{Force, Inertia, Motion, Se3, SpatialInertia};
