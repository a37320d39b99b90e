//! Articulated-body algorithm (RBDA Table 7.1) in world coordinates: forward dynamics in
//! O(n) without forming the mass matrix. Articulated inertias of parent and child share the
//! world frame, so the backward pass adds 6×6 blocks without transforming them.
//!
//! Inputs ⇒ outputs: `q, v, tau, f_ext, gravity` ⇒ `qdd = M⁻¹ (tau − C v − g + Σ Jᵀ f_ext)`.

use nalgebra::DVector;

use crate::data::Data;
use crate::error::{check_len, Result};
use crate::kinematics::{positions, update_inertias, velocities};
use crate::model::Model;
use crate::spatial::{Force, Mat6, Motion, Vec3, Vec6};

/// Joint accelerations produced by torques `tau` at state `(q, v)`; `f_ext` as in
/// [`crate::rnea::rnea`].
pub fn aba<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    f_ext: Option<&[Force]>,
) -> Result<&'d DVector<f64>> {
    check_len("q", model.nq, q.len())?;
    check_len("v", model.nv, v.len())?;
    check_len("tau", model.nv, tau.len())?;
    if let Some(f) = f_ext {
        check_len("f_ext", model.njoints(), f.len())?;
    }
    data.check(model)?;
    positions(model, data, q);
    velocities(model, data, v);
    update_inertias(model, data);
    let nj = model.njoints();
    data.inertia_aba[0] = Mat6::zeros();
    data.p_aba[0] = Vec6::zeros();
    for i in 1..nj {
        let inertia = &data.inertia_world[i];
        let vi = &data.v_world[i];
        let mut p = vi.cross_force(&inertia.mul_motion(vi));
        if let Some(fe) = f_ext {
            p -= fe[i];
        }
        data.inertia_aba[i] = inertia.to_matrix();
        data.p_aba[i] = p.to_vector();
    }
    let first = model.first_joint_index();
    for i in (first..nj).rev() {
        let j = &model.joints[i];
        let s = data.s_world[j.idx_v].to_vector();
        let ia = data.inertia_aba[i];
        let u = ia * s;
        let d_inv = 1.0 / (s.dot(&u) + j.armature);
        let u_scalar = tau[j.idx_v] - s.dot(&data.p_aba[i]);
        data.u_aba[i] = u;
        data.d_inv_aba[i] = d_inv;
        data.u_scalar[i] = u_scalar;
        // Articulated inertia and bias force this body passes to its parent.
        let ia_a: Mat6 = ia - u * u.transpose() * d_inv;
        let c = data.c_world[i].to_vector();
        let pa: Vec6 = data.p_aba[i] + ia_a * c + u * (u_scalar * d_inv);
        data.inertia_aba[j.parent] += ia_a;
        data.p_aba[j.parent] += pa;
    }
    let a0 = Motion::new(-data.gravity, Vec3::zeros()).to_vector();
    data.a_world[0] = Motion::from_vector(&a0);
    if model.is_floating() {
        // Root: solve (Sᵀ Iᴬ S) a_base = tau_base − Sᵀ (pᴬ + Iᴬ a₀); Sᵀ Iᴬ S is the base's
        // articulated inertia in its own frame, symmetric positive definite.
        let x = data.x_world_joint[1].to_motion_matrix();
        let ia = data.inertia_aba[1];
        let rhs_world = data.p_aba[1] + ia * a0;
        let tau_b = Vec6::from_column_slice(&tau[0..6]);
        let rhs = tau_b - x.transpose() * rhs_world;
        let d = x.transpose() * ia * x;
        let acc = match d.cholesky() {
            Some(ch) => ch.solve(&rhs),
            // Not positive definite only for degenerate (massless) models: report NaN.
            None => Vec6::repeat(f64::NAN),
        };
        data.qdd.fixed_rows_mut::<6>(0).copy_from(&acc);
        data.a_world[1] = Motion::from_vector(&(a0 + x * acc));
    }
    for i in first..nj {
        let j = &model.joints[i];
        let s = data.s_world[j.idx_v].to_vector();
        let a_in = data.a_world[j.parent].to_vector() + data.c_world[i].to_vector();
        let qdd = (data.u_scalar[i] - data.u_aba[i].dot(&a_in)) * data.d_inv_aba[i];
        data.qdd[j.idx_v] = qdd;
        data.a_world[i] = Motion::from_vector(&(a_in + s * qdd));
    }
    Ok(&data.qdd)
}
