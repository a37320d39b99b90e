//! # cojump-mujoco
//!
//! The MuJoCo physics backend: the scene's robots are written as MJCF ([`mjcf`]) from the
//! same [`cojump_core::Model`]s every backend uses, loaded by MuJoCo 3.17 and stepped with
//! the joint torques of `cojump_core::actuator` (MuJoCo `<motor>`s, not position servos).
//!
//! * Without features the crate is pure Rust: the MJCF generator and its tests.
//! * Feature `ffi` links libmujoco through mujoco-rs and adds `MujocoBackend`, an
//!   implementation of [`cojump_core::backend::PhysicsBackend`]. Building it needs the
//!   library: `eval "$(bash scripts/setup-mujoco.sh)"` installs PyPI's `mujoco==3.17.0`
//!   wheel under `.mujoco/` and prints `MUJOCO_DYNAMIC_LINK_DIR` and `LD_LIBRARY_PATH`.
//!
//! ## Conventions at the boundary
//! The project uses Pinocchio's free-flyer convention, `q = [p, quat (x, y, z, w), joints]`
//! and `v = [linear, angular, joint rates]` with *both* base velocities in the base frame.
//! MuJoCo's free joint stores the quaternion as (w, x, y, z) and its linear velocity in the
//! *world* frame (angular in the body frame), so the backend converts:
//! `qvel_lin = R v_lin`, and for accelerations `v̇_lin = Rᵀ qacc_lin − ω × v_lin`.
//! Joint coordinates are looked up by name after loading (MuJoCo orders dofs depth-first,
//! the model by index), never assumed to line up.
//!
//! ## Linking
//! mujoco-rs links `libmujoco.so.3.17.0` dynamically. This crate's own tests and examples get
//! an rpath to `MUJOCO_DYNAMIC_LINK_DIR` from its build script; other binaries (the `cojump`
//! CLI built with `--features mujoco`) need that folder on `LD_LIBRARY_PATH` at run time, as
//! `setup-mujoco.sh` prints, or the loader stops them before `main` with
//! "libmujoco.so.3.17.0: cannot open shared object file". A different libmujoco found at run
//! time is refused by `MujocoBackend::new` with a `BackendError`.
#![warn(missing_docs)]

pub mod mjcf;

#[cfg(feature = "ffi")]
mod backend;

#[cfg(feature = "ffi")]
pub use backend::{linked_version, MujocoBackend, MujocoSettings};

pub use mjcf::{generate, Integrator, Mjcf, MjcfError, MjcfOptions};

/// The MuJoCo version this crate is built and tested against.
pub const MUJOCO_VERSION: &str = "3.17.0";
