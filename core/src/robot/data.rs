//! The preallocated workspace of the algorithms. Every buffer is sized once from the
//! [`Model`]; no algorithm allocates.
//!
//! Naming: `_world` quantities use world axes and the world origin as reference point
//! (Plücker coordinates in the world frame, as in Featherstone's "ground-frame" ABA and
//! Pinocchio's `oYcrb`), which makes composite inertias plain sums. Unsuffixed quantities
//! (`v`, `a`, `f`, `inertia_crb`) are local: body i's joint frame, about its origin
//! (Pinocchio's `data.v`, `data.a_gf`, `data.f`, `data.Ycrb`).
//!
//! Who fills what: every algorithm that takes `q` fills `x_parent_joint`. Forward kinematics
//! and ABA fill the world position kinematics (`x_world_joint`, `s_world`); forward
//! kinematics with velocities and ABA also the velocity-level `_world` fields. RNEA and CRBA
//! work in local frames and fill only their local fields (`v`, `a`, `f`, `inertia_crb`) and
//! `x_parent_joint`, not the `_world` ones (RNEA with external forces excepted: it fills
//! `x_world_joint` and `s_world`). Jacobians, frame placements and world inertias read
//! the `_world` fields, so run forward kinematics before them.

use alloc::vec;
use alloc::vec::Vec;

use nalgebra::{DMatrix, DVector};

use crate::error::{CoreError, Result};
use crate::model::Model;
use crate::spatial::{Force, Mat6, Motion, Se3, SpatialInertia, Vec3, Vec6};

/// Algorithm workspace and results for one [`Model`].
#[derive(Clone, Debug)]
pub struct Data {
    /// Gravity used by RNEA, ABA and the potential energy, world frame, m/s². Starts as the
    /// model's default; set it at run time (e.g. for a gravity curriculum).
    pub gravity: Vec3,
    /// `x_world_joint[i]`: joint i's frame in the world (Pinocchio's `oMi`); forward
    /// kinematics and ABA fill it, RNEA and CRBA do not.
    pub x_world_joint: Vec<Se3>,
    /// `x_parent_joint[i]`: joint i's frame in its parent joint's frame at the current `q`
    /// (Pinocchio's `liMi`; for the free-flyer, the base in the world).
    pub x_parent_joint: Vec<Se3>,
    /// `x_world_frame[f]`: frame f in the world (Pinocchio's `oMf`), filled by
    /// [`crate::kinematics::update_frames`].
    pub x_world_frame: Vec<Se3>,
    /// Spatial velocity of body i (world axes, world origin).
    pub v_world: Vec<Motion>,
    /// Spatial acceleration of body i from the last ABA, including the fictitious `−g` base
    /// acceleration that accounts for gravity.
    pub a_world: Vec<Motion>,
    /// Spatial velocity of body i in its joint frame (RNEA).
    pub v: Vec<Motion>,
    /// Spatial acceleration of body i in its joint frame, including the fictitious `−g`
    /// world acceleration that accounts for gravity (RNEA; Pinocchio's `a_gf`).
    pub a: Vec<Motion>,
    /// Net spatial force transmitted by joint i to body i, in joint i's frame (RNEA).
    pub f: Vec<Force>,
    /// Spatial acceleration of body i at zero joint acceleration, without gravity: the velocity
    /// product terms that give `J̇ v`.
    pub a_bias_world: Vec<Motion>,
    /// Motion subspace column of each dof (world axes, world origin).
    pub s_world: Vec<Motion>,
    /// Bias acceleration `v_i × (S_i q̇_i)` of each joint.
    pub c_world: Vec<Motion>,
    /// Inertia of body i about the world origin.
    pub inertia_world: Vec<SpatialInertia>,
    /// Composite inertia of the subtree rooted at body i, in joint i's frame about its origin
    /// (CRBA; Pinocchio's `Ycrb`).
    pub inertia_crb: Vec<SpatialInertia>,
    /// Joint torques (RNEA result).
    pub tau: DVector<f64>,
    /// Joint accelerations (ABA result).
    pub qdd: DVector<f64>,
    /// Joint-space mass matrix including armature (CRBA result, full symmetric).
    pub mass_matrix: DMatrix<f64>,
    /// `M = Lᵀ D L` factor of the mass matrix (RBDA §6.5): the strictly lower part holds `L`
    /// (zero off the dofs' ancestor chains), the diagonal holds `D`, the strictly upper part
    /// is zero.
    pub mass_factor: DMatrix<f64>,
    pub(crate) inertia_aba: Vec<Mat6>,
    pub(crate) p_aba: Vec<Vec6>,
    pub(crate) u_aba: Vec<Vec6>,
    pub(crate) d_inv_aba: Vec<f64>,
    pub(crate) u_scalar: Vec<f64>,
}

impl Data {
    /// Allocates every buffer for `model`.
    pub fn new(model: &Model) -> Self {
        let nj = model.njoints();
        let nv = model.nv;
        Data {
            gravity: model.gravity,
            x_world_joint: vec![Se3::IDENTITY; nj],
            x_parent_joint: vec![Se3::IDENTITY; nj],
            x_world_frame: vec![Se3::IDENTITY; model.frames.len()],
            v_world: vec![Motion::ZERO; nj],
            a_world: vec![Motion::ZERO; nj],
            v: vec![Motion::ZERO; nj],
            a: vec![Motion::ZERO; nj],
            f: vec![Force::ZERO; nj],
            a_bias_world: vec![Motion::ZERO; nj],
            s_world: vec![Motion::ZERO; nv],
            c_world: vec![Motion::ZERO; nj],
            inertia_world: vec![SpatialInertia::ZERO; nj],
            inertia_crb: vec![SpatialInertia::ZERO; nj],
            tau: DVector::zeros(nv),
            qdd: DVector::zeros(nv),
            mass_matrix: DMatrix::zeros(nv, nv),
            mass_factor: DMatrix::zeros(nv, nv),
            inertia_aba: vec![Mat6::zeros(); nj],
            p_aba: vec![Vec6::zeros(); nj],
            u_aba: vec![Vec6::zeros(); nj],
            d_inv_aba: vec![0.0; nj],
            u_scalar: vec![0.0; nj],
        }
    }

    /// Checks that this workspace was built for `model` (sizes only).
    pub fn check(&self, model: &Model) -> Result<()> {
        if self.x_world_joint.len() != model.njoints() || self.tau.len() != model.nv {
            return Err(CoreError::DimensionMismatch {
                what: "Data (built for another model)",
                expected: model.njoints(),
                got: self.x_world_joint.len(),
            });
        }
        Ok(())
    }
}
