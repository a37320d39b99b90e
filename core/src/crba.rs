//! Composite-rigid-body algorithm (RBDA Table 6.2) in world coordinates, and the sparse
//! `M = Lᵀ D L` factorisation that exploits the tree (RBDA §6.5, MuJoCo's `mj_factorM`): no
//! fill-in, cost O(n d²) for tree depth d.
//!
//! Inputs ⇒ outputs: `q` ⇒ `mass_matrix` (with armature on the diagonal);
//! `mass_matrix` ⇒ `mass_factor`.

use nalgebra::DMatrix;

use crate::data::Data;
use crate::error::{check_len, Result};
use crate::kinematics::{positions, update_inertias};
use crate::model::{Model, NO_DOF};

/// Joint-space mass matrix `M(q)` (full symmetric, armature included).
pub fn crba<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> Result<&'d DMatrix<f64>> {
    check_len("q", model.nq, q.len())?;
    data.check(model)?;
    positions(model, data, q);
    update_inertias(model, data);
    for i in 0..model.njoints() {
        data.inertia_composite[i] = data.inertia_world[i];
    }
    for i in (1..model.njoints()).rev() {
        let p = model.joints[i].parent;
        let c = data.inertia_composite[i];
        data.inertia_composite[p] += c;
    }
    let m = &mut data.mass_matrix;
    for k in 0..model.nv {
        let joint = model.dof_joint[k];
        // Force needed to accelerate the whole subtree along dof k.
        let f = data.inertia_composite[joint].mul_motion(&data.s_world[k]);
        let mut j = k;
        while j != NO_DOF {
            let mjk = data.s_world[j].dot(&f);
            m[(j, k)] = mjk;
            m[(k, j)] = mjk;
            j = model.dof_parent[j];
        }
        m[(k, k)] += model.joints[joint].armature;
    }
    Ok(&data.mass_matrix)
}

/// Factorises `data.mass_matrix` into `data.mass_factor = Lᵀ D L` (call after [`crba`]).
///
/// Only entries on a dof's ancestor chain are touched: the tree gives no fill-in.
pub fn factorize_mass_matrix(model: &Model, data: &mut Data) {
    let h = &mut data.mass_factor;
    h.copy_from(&data.mass_matrix);
    for k in (0..model.nv).rev() {
        let mut i = model.dof_parent[k];
        let hkk = h[(k, k)];
        while i != NO_DOF {
            let a = h[(k, i)] / hkk;
            let mut j = i;
            while j != NO_DOF {
                h[(i, j)] -= a * h[(k, j)];
                j = model.dof_parent[j];
            }
            h[(k, i)] = a;
            i = model.dof_parent[i];
        }
    }
}

/// Solves `M x = b` in place with the factor from [`factorize_mass_matrix`].
pub fn solve_mass_matrix(model: &Model, data: &Data, x: &mut [f64]) -> Result<()> {
    check_len("x", model.nv, x.len())?;
    let h = &data.mass_factor;
    // Lᵀ y = b, leaves to root.
    for k in (0..model.nv).rev() {
        let mut i = model.dof_parent[k];
        while i != NO_DOF {
            x[i] -= h[(k, i)] * x[k];
            i = model.dof_parent[i];
        }
    }
    for k in 0..model.nv {
        x[k] /= h[(k, k)];
    }
    // L x = z, root to leaves.
    for k in 0..model.nv {
        let mut i = model.dof_parent[k];
        while i != NO_DOF {
            x[k] -= h[(k, i)] * x[i];
            i = model.dof_parent[i];
        }
    }
    Ok(())
}
