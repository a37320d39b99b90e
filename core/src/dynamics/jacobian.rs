//! Jacobians of frames and points, world-aligned (Pinocchio's `LOCAL_WORLD_ALIGNED`): the
//! linear rows give the velocity of the point in world axes, the angular rows the body's
//! angular velocity. Also the velocity-product term `J̇ v` of a point, used by contact.
//!
//! Inputs ⇒ outputs: `x_world_joint`, `s_world` (and `v_world`, `a_bias_world` for velocity
//! terms) from [`crate::kinematics`] ⇒ `J`, `J v`, `J̇ v`. Every function here reads those
//! fields, so run forward kinematics first: RNEA and CRBA do not fill them.

use nalgebra::{DMatrix, Dyn, Matrix, Storage, StorageMut, U3, U6};

use crate::data::Data;
use crate::error::{check_len, Result};
use crate::model::Model;
use crate::spatial::{Motion, Vec3};

fn check_jacobian_cols(model: &Model, cols: usize) -> Result<()> {
    check_len("jacobian columns", model.nv, cols)
}

/// 6×nv Jacobian of frame `frame` at its origin, world-aligned; needs forward kinematics.
/// Columns of dofs that do not move the frame are set to zero.
pub fn frame_jacobian<S: StorageMut<f64, U6, Dyn>>(
    model: &Model,
    data: &Data,
    frame: usize,
    jac: &mut Matrix<f64, U6, Dyn, S>,
) -> Result<()> {
    check_jacobian_cols(model, jac.ncols())?;
    let f = &model.frames[frame];
    let p = data.x_world_joint[f.parent_joint].act_point(&f.placement.translation);
    jac.fill(0.0);
    for_each_support_dof(model, f.parent_joint, |k| {
        let s = &data.s_world[k];
        let lin = s.linear_at(&p);
        for r in 0..3 {
            jac[(r, k)] = lin[r];
            jac[(r + 3, k)] = s.angular[r];
        }
    });
    Ok(())
}

/// 3×nv Jacobian of the world point `point` rigidly attached to joint `joint`'s body; needs
/// forward kinematics.
pub fn point_jacobian<S: StorageMut<f64, U3, Dyn>>(
    model: &Model,
    data: &Data,
    joint: usize,
    point: &Vec3,
    jac: &mut Matrix<f64, U3, Dyn, S>,
) -> Result<()> {
    check_jacobian_cols(model, jac.ncols())?;
    jac.fill(0.0);
    for_each_support_dof(model, joint, |k| {
        let lin = data.s_world[k].linear_at(point);
        for r in 0..3 {
            jac[(r, k)] = lin[r];
        }
    });
    Ok(())
}

/// Dense 6×nv frame Jacobian (convenience for tests and tools); needs forward kinematics.
pub fn frame_jacobian_dense(model: &Model, data: &Data, frame: usize) -> DMatrix<f64> {
    let mut j = nalgebra::Matrix6xX::zeros(model.nv);
    // Sizes match by construction.
    let _ = frame_jacobian(model, data, frame, &mut j);
    DMatrix::from_iterator(6, model.nv, j.iter().copied())
}

/// World-aligned velocity `(linear, angular)` of frame `frame`'s origin; needs
/// [`crate::kinematics::forward_kinematics_velocity`].
pub fn frame_velocity(model: &Model, data: &Data, frame: usize) -> Motion {
    let f = &model.frames[frame];
    let p = data.x_world_joint[f.parent_joint].act_point(&f.placement.translation);
    let v = &data.v_world[f.parent_joint];
    Motion::new(v.linear_at(&p), v.angular)
}

/// Classical acceleration of the world point `point` fixed on joint `joint`'s body when
/// `q̈ = 0`: the `J̇ v` term of `p̈ = J q̈ + J̇ v`; needs
/// [`crate::kinematics::forward_kinematics_velocity`].
pub fn point_acceleration_bias(model: &Model, data: &Data, joint: usize, point: &Vec3) -> Vec3 {
    let _ = model;
    let v = &data.v_world[joint];
    let a = &data.a_bias_world[joint];
    // p̈ = a_o + α × p + ω × ṗ for spatial acceleration (a_o, α) about the world origin.
    a.linear_at(point) + v.angular.cross(&v.linear_at(point))
}

/// `J̇ v` of frame `frame`'s origin (linear part only); needs
/// [`crate::kinematics::forward_kinematics_velocity`].
pub fn frame_acceleration_bias(model: &Model, data: &Data, frame: usize) -> Vec3 {
    let f = &model.frames[frame];
    let p = data.x_world_joint[f.parent_joint].act_point(&f.placement.translation);
    point_acceleration_bias(model, data, f.parent_joint, &p)
}

/// Calls `f(dof)` for every dof on the path from `joint` to the root.
#[inline]
pub fn for_each_support_dof(model: &Model, mut joint: usize, mut f: impl FnMut(usize)) {
    while joint != 0 {
        let j = &model.joints[joint];
        for k in j.idx_v..j.idx_v + j.dims().1 {
            f(k);
        }
        joint = j.parent;
    }
}

/// `J v` for a 3×nv Jacobian and a velocity slice (small helper for tests and contact).
pub fn apply_jacobian<S: Storage<f64, U3, Dyn>>(jac: &Matrix<f64, U3, Dyn, S>, v: &[f64]) -> Vec3 {
    let mut out = Vec3::zeros();
    for (k, vk) in v.iter().enumerate() {
        out += jac.column(k) * *vk;
    }
    out
}
