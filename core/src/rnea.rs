//! Recursive Newton–Euler inverse dynamics (RBDA Table 5.1) in world coordinates: the
//! backward pass is a plain sum because every force is already about the world origin.
//!
//! Inputs ⇒ outputs: `q, v, a, f_ext, gravity` ⇒ `tau = M(q) a + C(q, v) v + g(q) − Σ Jᵀ f_ext`
//! (with `M` including armature), also `a_world`, `f_world`.

use nalgebra::DVector;

use crate::data::Data;
use crate::error::{check_len, Result};
use crate::kinematics::{positions, update_inertias, velocities};
use crate::model::Model;
use crate::spatial::{Force, Motion, Vec3};

/// Joint torques that produce acceleration `a` at state `(q, v)`.
///
/// `f_ext`, when given, holds one external wrench per joint body (index 0 ignored), in world
/// coordinates about the world origin (build one with [`Force::at_point`]).
pub fn rnea<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    f_ext: Option<&[Force]>,
) -> Result<&'d DVector<f64>> {
    check_len("a", model.nv, a.len())?;
    rnea_impl(model, data, q, v, Some(a), f_ext)
}

/// Bias forces `C(q, v) v + g(q)` = `rnea(q, v, 0)`.
pub fn nonlinear_effects<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<&'d DVector<f64>> {
    rnea_impl(model, data, q, v, None, None)
}

/// `a = None` means zero acceleration (no buffer needed).
fn rnea_impl<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    a: Option<&[f64]>,
    f_ext: Option<&[Force]>,
) -> Result<&'d DVector<f64>> {
    check_len("q", model.nq, q.len())?;
    check_len("v", model.nv, v.len())?;
    if let Some(f) = f_ext {
        check_len("f_ext", model.njoints(), f.len())?;
    }
    data.check(model)?;
    positions(model, data, q);
    velocities(model, data, v);
    update_inertias(model, data);
    // Gravity enters as a fictitious upward acceleration of the world (RBDA §5.3).
    data.a_world[0] = Motion::new(-data.gravity, Vec3::zeros());
    for i in 1..model.njoints() {
        let j = &model.joints[i];
        let (_, nv) = j.dims();
        let mut ai = data.a_world[j.parent] + data.c_world[i];
        if let Some(a) = a {
            for k in j.idx_v..j.idx_v + nv {
                ai += data.s_world[k] * a[k];
            }
        }
        let inertia = &data.inertia_world[i];
        let vi = &data.v_world[i];
        let mut f = inertia.mul_motion(&ai) + vi.cross_force(&inertia.mul_motion(vi));
        if let Some(fe) = f_ext {
            f -= fe[i];
        }
        data.a_world[i] = ai;
        data.f_world[i] = f;
    }
    for i in (1..model.njoints()).rev() {
        let j = &model.joints[i];
        let (_, nv) = j.dims();
        let f = data.f_world[i];
        for k in j.idx_v..j.idx_v + nv {
            let armature = a.map_or(0.0, |a| j.armature * a[k]);
            data.tau[k] = data.s_world[k].dot(&f) + armature;
        }
        if j.parent != 0 {
            data.f_world[j.parent] += f;
        }
    }
    Ok(&data.tau)
}
