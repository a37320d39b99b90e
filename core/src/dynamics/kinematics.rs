//! Forward kinematics: placements, motion subspaces, velocities and velocity-product
//! accelerations of every body, in world Plücker coordinates; and the local placements
//! `x_parent_joint` that the local-frame algorithms (RNEA, CRBA) need (they compute only
//! those, so run forward kinematics after them for anything `_world`).
//!
//! Inputs ⇒ outputs: `q` ⇒ `x_parent_joint`, `x_world_joint`, `s_world`; `v` ⇒ `v_world`,
//! `c_world`, `a_bias_world`; [`update_frames`] ⇒ `x_world_frame`; [`update_inertias`] ⇒
//! `inertia_world`.

use crate::data::Data;
use crate::error::{check_len, Result};
use crate::model::{joint_transform, JointKind, Model};
use crate::spatial::{quaternion_xyzw_to_matrix, Motion, Se3, Vec3};

/// Placements (in the parent and in the world) and world motion subspaces of every joint for
/// configuration `q`.
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) -> Result<()> {
    check_len("q", model.nq, q.len())?;
    data.check(model)?;
    positions(model, data, q);
    Ok(())
}

/// [`forward_kinematics`] plus body velocities and the velocity-product accelerations.
pub fn forward_kinematics_velocity(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<()> {
    check_len("q", model.nq, q.len())?;
    check_len("v", model.nv, v.len())?;
    data.check(model)?;
    positions(model, data, q);
    velocities(model, data, v);
    Ok(())
}

/// Placements of every named frame; call after [`forward_kinematics`].
pub fn update_frames(model: &Model, data: &mut Data) {
    for (x, f) in data.x_world_frame.iter_mut().zip(&model.frames) {
        *x = data.x_world_joint[f.parent_joint].compose(&f.placement);
    }
}

/// World inertias of every body; call after [`forward_kinematics`].
pub fn update_inertias(model: &Model, data: &mut Data) {
    for i in 1..model.njoints() {
        data.inertia_world[i] = model.bodies[i]
            .inertia
            .transformed(&data.x_world_joint[i])
            .to_spatial();
    }
}

/// The free-flyer's placement in the world, `(R(quat), p)`.
#[inline]
pub(crate) fn base_placement(q: &[f64]) -> Se3 {
    Se3::new(
        quaternion_xyzw_to_matrix([q[3], q[4], q[5], q[6]]),
        Vec3::new(q[0], q[1], q[2]),
    )
}

/// Position pass: `x_parent_joint`, `x_world_joint` and `s_world`.
pub(crate) fn positions(model: &Model, data: &mut Data, q: &[f64]) {
    data.x_world_joint[0] = Se3::IDENTITY;
    data.x_parent_joint[0] = Se3::IDENTITY;
    let first = model.first_joint_index();
    if model.is_floating() {
        let x = base_placement(q);
        let (r, p) = (x.rotation, x.translation);
        data.x_world_joint[1] = x;
        data.x_parent_joint[1] = x;
        // Columns of the base's local twist basis mapped to world coordinates.
        for k in 0..3 {
            let e: Vec3 = r.column(k).into();
            data.s_world[k] = Motion::new(e, Vec3::zeros());
            data.s_world[k + 3] = Motion::new(p.cross(&e), e);
        }
    }
    for i in first..model.njoints() {
        let j = &model.joints[i];
        let local = joint_transform(j, q[j.idx_q]);
        let x = data.x_world_joint[j.parent].compose_kind(j.rotation_kind, &local);
        let axis = match j.axis_coordinate {
            // x.rotation · (σ e_k) is column k of x.rotation, up to sign.
            Some((k, sign)) => x.rotation.column(k) * sign,
            None => x.rotation * j.axis,
        };
        data.s_world[j.idx_v] = match j.kind {
            JointKind::Prismatic => Motion::new(axis, Vec3::zeros()),
            _ => Motion::new(x.translation.cross(&axis), axis),
        };
        data.x_world_joint[i] = x;
        data.x_parent_joint[i] = local;
    }
}

/// Local position pass: `x_parent_joint` only (what RNEA and CRBA need). Leaves the world
/// placements and subspaces untouched.
pub(crate) fn local_positions(model: &Model, data: &mut Data, q: &[f64]) {
    data.x_parent_joint[0] = Se3::IDENTITY;
    let first = model.first_joint_index();
    if model.is_floating() {
        data.x_parent_joint[1] = base_placement(q);
    }
    for i in first..model.njoints() {
        let j = &model.joints[i];
        data.x_parent_joint[i] = joint_transform(j, q[j.idx_q]);
    }
}

/// Velocity pass: `v_world`, `c_world`, `a_bias_world` (needs `positions`).
pub(crate) fn velocities(model: &Model, data: &mut Data, v: &[f64]) {
    data.v_world[0] = Motion::ZERO;
    data.a_bias_world[0] = Motion::ZERO;
    let first = model.first_joint_index();
    if model.is_floating() {
        let mut vb = Motion::ZERO;
        for k in 0..6 {
            vb += data.s_world[k] * v[k];
        }
        data.v_world[1] = vb;
        // The free-flyer's motion subspace moves with the base: v × (S v) = v × v = 0.
        data.c_world[1] = Motion::ZERO;
        data.a_bias_world[1] = Motion::ZERO;
    }
    for i in first..model.njoints() {
        let j = &model.joints[i];
        let sq = data.s_world[j.idx_v] * v[j.idx_v];
        let vi = data.v_world[j.parent] + sq;
        let c = vi.cross(&sq);
        data.v_world[i] = vi;
        data.c_world[i] = c;
        data.a_bias_world[i] = data.a_bias_world[j.parent] + c;
    }
}
