//! Recursive Newton–Euler inverse dynamics (RBDA Table 5.1) in local joint frames, as
//! Pinocchio does: each body's velocity, acceleration and force live in its own joint frame,
//! where its inertia is a model constant (no per-call world inertia, ~100 flops a body) and
//! the motion subspace of a joint about `±e_k` has one non-zero entry. The forward pass maps
//! the parent's motion through `x_parent_joint⁻¹`, the backward pass the child's force
//! through `x_parent_joint`; both use the joints' known rotation shapes.
//!
//! Inputs ⇒ outputs: `q, v, a, f_ext, gravity` ⇒ `tau = M(q) a + C(q, v) v + g(q) − Σ Jᵀ f_ext`
//! (with `M` including armature), also `v`, `a`, `f` (local) and `x_parent_joint`. No world
//! quantity is updated (`x_world_joint`, `s_world`, `v_world`, …; filling them cost about a
//! fifth of the call): run [`crate::kinematics::forward_kinematics`] or
//! [`crate::kinematics::forward_kinematics_velocity`] for them. The one exception: with
//! `f_ext`, which is given in world coordinates, the position kinematics (`x_world_joint`,
//! `s_world`) are filled too.

use nalgebra::DVector;

use crate::data::Data;
use crate::error::{check_len, Result};
use crate::kinematics::{local_positions, positions};
use crate::model::{Joint, JointKind, Model};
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

/// `a × (w e_K)`: the cross product with a scaled coordinate axis (two products).
#[inline(always)]
fn cross_axis<const K: usize>(a: &Vec3, w: f64) -> Vec3 {
    let (i, j) = ((K + 1) % 3, (K + 2) % 3);
    let mut out = Vec3::zeros();
    out[i] = a[j] * w;
    out[j] = -a[i] * w;
    out
}

/// A revolute joint about `σ e_K` with `w = σ q̇`, `wd = σ q̈`: `v += S q̇`,
/// `a += v × (S q̇) + S q̈`.
#[inline(always)]
fn revolute_axis<const K: usize>(vi: &mut Motion, ai: &mut Motion, w: f64, wd: f64) {
    vi.angular[K] += w;
    ai.linear += cross_axis::<K>(&vi.linear, w);
    ai.angular += cross_axis::<K>(&vi.angular, w);
    ai.angular[K] += wd;
}

/// The local motion subspace column of a 1-dof joint.
#[inline]
pub(crate) fn local_subspace(j: &Joint) -> Motion {
    match j.kind {
        JointKind::Prismatic => Motion::new(j.axis, Vec3::zeros()),
        _ => Motion::new(Vec3::zeros(), j.axis),
    }
}

/// `Sᵀ f` of a 1-dof joint.
#[inline(always)]
pub(crate) fn subspace_dot(j: &Joint, f: &Force) -> f64 {
    // Constant indices (a runtime index would make a register-held `f` go through memory).
    let pick = |x: &Vec3, k: usize| match k {
        0 => x[0],
        1 => x[1],
        _ => x[2],
    };
    match (j.kind, j.axis_coordinate) {
        (JointKind::Revolute | JointKind::Continuous, Some((k, sign))) => {
            sign * pick(&f.angular, k)
        }
        (JointKind::Prismatic, Some((k, sign))) => sign * pick(&f.linear, k),
        _ => local_subspace(j).dot(f),
    }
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
    if f_ext.is_some() {
        // The external wrenches are given in world coordinates.
        positions(model, data, q);
    } else {
        local_positions(model, data, q);
    }
    rnea_pass(model, data, v, a, f_ext);
    Ok(&data.tau)
}

/// RNEA's two sweeps on placements already in `data.x_parent_joint` (and `x_world_joint`
/// with `f_ext`). Sizes are the caller's to check.
pub(crate) fn rnea_pass(
    model: &Model,
    data: &mut Data,
    v: &[f64],
    a: Option<&[f64]>,
    f_ext: Option<&[Force]>,
) {
    let nj = model.njoints();
    // Gravity enters as a fictitious upward acceleration of the world (RBDA §5.3).
    data.v[0] = Motion::ZERO;
    data.a[0] = Motion::new(-data.gravity, Vec3::zeros());
    let first = model.first_joint_index();
    // The root body (the base, or the universe for a fixed base) stays in registers: every
    // limb's first joint reads its motion and adds its force to it.
    let root = first - 1;
    let (mut v_root, mut a_root, mut f_root) = (
        Motion::ZERO,
        Motion::new(-data.gravity, Vec3::zeros()),
        Force::ZERO,
    );
    if model.is_floating() {
        // The base's local twist basis is the identity (v is in the base frame) and moves
        // with the base, so its bias v × (S v) = v × v vanishes.
        let x = data.x_parent_joint[1];
        let vi = Motion::new(Vec3::new(v[0], v[1], v[2]), Vec3::new(v[3], v[4], v[5]));
        let mut ai = Motion::new(x.rotation.tr_mul(&data.a[0].linear), Vec3::zeros());
        if let Some(a) = a {
            ai += Motion::new(Vec3::new(a[0], a[1], a[2]), Vec3::new(a[3], a[4], a[5]));
        }
        let inertia = &model.bodies[1].inertia_joint;
        let mut f = inertia.mul_motion(&ai) + vi.cross_force(&inertia.mul_motion(&vi));
        if let Some(fe) = f_ext {
            f -= x.act_inv_force(&fe[1]);
        }
        data.v[1] = vi;
        data.a[1] = ai;
        (v_root, a_root, f_root) = (vi, ai, f);
    }
    // The previous body's (v, a) stays in registers for its child `i` when `λ(i) = i − 1`
    // (most joints of a limb chain): reading it back from `data.v` right after storing it
    // stalls (the stores are scalar, the loads vector: no store forwarding).
    let (mut v_prev, mut a_prev) = (v_root, a_root);
    for i in first..nj {
        let j = &model.joints[i];
        let kind = j.rotation_kind;
        let k = j.idx_v;
        let x = data.x_parent_joint[i];
        let (vp, ap) = if j.parent == i - 1 {
            (v_prev, a_prev)
        } else if j.parent == root {
            (v_root, a_root)
        } else {
            (data.v[j.parent], data.a[j.parent])
        };
        let mut vi = x.act_inv_motion_kind(kind, &vp);
        let mut ai = x.act_inv_motion_kind(kind, &ap);
        let qdd = a.map_or(0.0, |a| a[k]);
        match (j.kind, j.axis_coordinate) {
            (JointKind::Revolute | JointKind::Continuous, Some((axis, sign))) => {
                // Compile-time axis indices: a runtime `vi.angular[axis] += w` goes through
                // the stack and stalls the following vector load (failed store forwarding).
                let w = sign * v[k];
                let wd = sign * qdd;
                match axis {
                    0 => revolute_axis::<0>(&mut vi, &mut ai, w, wd),
                    1 => revolute_axis::<1>(&mut vi, &mut ai, w, wd),
                    _ => revolute_axis::<2>(&mut vi, &mut ai, w, wd),
                }
            }
            _ => {
                let s = local_subspace(j);
                let sq = s * v[k];
                vi += sq;
                ai += vi.cross(&sq) + s * qdd;
            }
        }
        let inertia = &model.bodies[i].inertia_joint;
        let mut f = inertia.mul_motion(&ai) + vi.cross_force(&inertia.mul_motion(&vi));
        if let Some(fe) = f_ext {
            f -= data.x_world_joint[i].act_inv_force(&fe[i]);
        }
        data.v[i] = vi;
        data.a[i] = ai;
        data.f[i] = f;
        (v_prev, a_prev) = (vi, ai);
    }
    // As above, the force for parent `i − 1` (the next body visited) stays in registers.
    let mut f_carry = Force::ZERO;
    for i in (first..nj).rev() {
        let j = &model.joints[i];
        let f = data.f[i] + f_carry;
        data.f[i] = f;
        f_carry = Force::ZERO;
        let armature = a.map_or(0.0, |a| j.armature * a[j.idx_v]);
        data.tau[j.idx_v] = subspace_dot(j, &f) + armature;
        if j.parent != 0 {
            let fp = data.x_parent_joint[i].act_force_kind(j.rotation_kind, &f);
            if j.parent == root {
                f_root += fp;
            } else if j.parent == i - 1 {
                f_carry = fp;
            } else {
                data.f[j.parent] += fp;
            }
        }
    }
    if model.is_floating() {
        // S of the free-flyer is the identity in the base frame: τ_base = f_base.
        data.f[1] = f_root;
        let f = &f_root;
        for r in 0..3 {
            data.tau[r] = f.linear[r];
            data.tau[r + 3] = f.angular[r];
        }
    }
}
