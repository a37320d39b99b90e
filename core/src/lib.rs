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

// The layers, bottom-up; each imports only from the ones above it in this list.

// Foundations: the error type and scalar math with and without std.
pub mod error;
pub mod math;

// Spatial algebra: SE(3), motions, forces, spatial inertias.
pub mod spatial;

// The robot: `Model` (immutable description) and `Data` (workspace), URDF loading, leg order.
pub mod robot;

// Featherstone's algorithms over `Model` + `Data`: kinematics, RNEA, CRBA, ABA, Jacobians.
pub mod dynamics;

// What acts on the robot: PD actuators, and contact (geometry, the QP and its solvers).
pub mod actuator;
pub mod contact;

// The interface every physics engine implements (`PhysicsBackend`).
pub mod backend;

// The Co-jump task over a backend: scenes, observations, phases, rewards, success,
// curricula, domain randomisation, metrics.
pub mod task;

// Deployment inference: the `Policy` trait and the exported MLP actor with its normaliser.
pub mod policy;

// Short public paths, kept from before the layers were folders (`cojump_core::aba`,
// `cojump_core::curriculum`, ...), so users' imports do not change.
pub use dynamics::{aba, all_terms, configuration, crba, energy, jacobian, kinematics, rnea};
#[cfg(feature = "urdf")]
pub use robot::urdf;
pub use robot::{data, legs, model};
pub use task::{curriculum, metrics, randomization, scenes};

pub use data::Data;
pub use error::{CoreError, Result};
pub use legs::LegMap;
pub use model::{Joint, JointKind, Model, ModelBuilder, RootKind, Shape};
pub use spatial::{Force, Inertia, Motion, Se3, SpatialInertia};
