//! Composite-rigid-body algorithm (RBDA Table 6.2) in local joint frames, as Pinocchio does,
//! and the sparse `M = Lᵀ D L` factorisation that exploits the tree (RBDA §6.5, MuJoCo's
//! `mj_factorM`): no fill-in, cost O(n d²) for tree depth d.
//!
//! Local frames: each composite inertia is accumulated in its joint's frame (one transform
//! to the parent per body, cheap for a rotation about a coordinate axis); the force column
//! `F = I_c S` of a dof is carried up its ancestor chain, and each ancestor's entry
//! `M[λ, k] = S_λᵀ F` just reads a component of it.
//!
//! Inputs ⇒ outputs: `q` ⇒ `mass_matrix` (with armature on the diagonal), `inertia_crb` and
//! `x_parent_joint`; `mass_matrix` ⇒ `mass_factor`. No world quantity (`x_world_joint`,
//! `s_world`, …) is updated: run [`crate::kinematics::forward_kinematics`] for them (the
//! native stepper runs `forward_kinematics_velocity` after CRBA).

use nalgebra::DMatrix;

use crate::data::Data;
use crate::error::{check_len, Result};
use crate::kinematics::local_positions;
use crate::model::{Joint, JointKind, Model};
use crate::rnea::{local_subspace, subspace_dot};
use crate::spatial::{Force, SpatialInertia, Vec3};

/// Joint-space mass matrix `M(q)` (full symmetric, armature included).
pub fn crba<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> Result<&'d DMatrix<f64>> {
    check_len("q", model.nq, q.len())?;
    data.check(model)?;
    local_positions(model, data, q);
    crba_pass(model, data);
    Ok(&data.mass_matrix)
}

/// CRBA's sweep on placements already in `data.x_parent_joint`.
pub(crate) fn crba_pass(model: &Model, data: &mut Data) {
    let nj = model.njoints();
    let nv = model.nv;
    // In the order the sweep below reads them: the first read was stored longest ago.
    for i in (1..nj).rev() {
        data.inertia_crb[i] = model.bodies[i].inertia_joint;
    }
    // Column-major nv × nv; entries off the ancestor chains stay zero from `Data::new`.
    let m = data.mass_matrix.as_mut_slice();
    let mut set = |r: usize, c: usize, x: f64| {
        m[r + c * nv] = x;
        m[c + r * nv] = x;
    };
    // Children come after parents, so a reverse sweep finds each composite complete. A
    // child's contribution to parent `i − 1` (the next body visited; most of a limb chain)
    // stays in registers: adding it into `inertia_crb` and loading it straight back stalls
    // (scalar stores, vector loads: no store forwarding).
    let mut carry = SpatialInertia::ZERO;
    for i in (1..nj).rev() {
        let j = &model.joints[i];
        let y = data.inertia_crb[i] + carry;
        data.inertia_crb[i] = y;
        carry = SpatialInertia::ZERO;
        if j.kind == JointKind::FreeFlyer {
            // The free-flyer's S is the identity in the base frame: its block is I_c itself.
            let block = y.to_matrix();
            for c in 0..6 {
                for r in c..6 {
                    set(j.idx_v + r, j.idx_v + c, block[(r, c)]);
                }
            }
        } else {
            let col = j.idx_v;
            let mut f = inertia_column(j, &y);
            set(col, col, subspace_dot(j, &f) + j.armature);
            let mut child = i;
            loop {
                let cj = &model.joints[child];
                let p = cj.parent;
                if p == 0 {
                    break;
                }
                f = data.x_parent_joint[child].act_force_kind(cj.rotation_kind, &f);
                let pj = &model.joints[p];
                if pj.kind == JointKind::FreeFlyer {
                    // S_base = identity: the column's base rows are the force itself.
                    for r in 0..3 {
                        set(pj.idx_v + r, col, f.linear[r]);
                        set(pj.idx_v + 3 + r, col, f.angular[r]);
                    }
                } else {
                    set(pj.idx_v, col, subspace_dot(pj, &f));
                }
                child = p;
            }
        }
        if j.parent != 0 {
            let yp = y.transformed_kind(j.rotation_kind, &data.x_parent_joint[i]);
            if j.parent == i - 1 {
                carry = yp;
            } else {
                data.inertia_crb[j.parent] += yp;
            }
        }
    }
}

/// `F = I S` for a 1-dof joint: for `S = σ (0, e_k)` it is `σ (e_k × h, I_o e_k)`, a
/// column read with no products (the general `mul_motion` costs 24).
#[inline(always)]
fn inertia_column(j: &Joint, y: &SpatialInertia) -> Force {
    #[inline(always)]
    fn axis<const K: usize>(y: &SpatialInertia, sign: f64) -> Force {
        let (i, l) = ((K + 1) % 3, (K + 2) % 3);
        // e_K × h: component i is −h_l, component l is h_i.
        let mut linear = Vec3::zeros();
        linear[i] = -sign * y.h[l];
        linear[l] = sign * y.h[i];
        let c = y.inertia_origin.column(K);
        Force::new(linear, Vec3::new(sign * c[0], sign * c[1], sign * c[2]))
    }
    match (j.kind, j.axis_coordinate) {
        (JointKind::Revolute | JointKind::Continuous, Some((0, sign))) => axis::<0>(y, sign),
        (JointKind::Revolute | JointKind::Continuous, Some((1, sign))) => axis::<1>(y, sign),
        (JointKind::Revolute | JointKind::Continuous, Some((_, sign))) => axis::<2>(y, sign),
        _ => y.mul_motion(&local_subspace(j)),
    }
}

/// Factorises `data.mass_matrix` into `data.mass_factor = Lᵀ D L` (call after [`crba`]).
///
/// Only entries on a dof's ancestor chain are touched: the tree gives no fill-in. The chains
/// come precomputed ([`Model::dof_ancestors`]): the ancestors of ancestor `i` of `k` are
/// the tail of `k`'s list, so the inner loops read independent indices instead of chasing
/// `dof_parent` links one dependent load at a time.
///
/// A floating base takes a fixed-size path for its dense 6×6 block (`factorize_floating`).
///
/// Writes only the diagonal and the chains' entries: the rest of `mass_factor` (the strictly
/// upper part and the lower entries off the chains) is never written and stays zero from
/// [`Data::new`].
pub fn factorize_mass_matrix(model: &Model, data: &mut Data) {
    let nv = model.nv;
    let start = &model.dof_ancestor_start;
    let anc = &model.dof_ancestors;
    // Column-major: entry (r, c) at r + c nv. Ancestors have smaller indices, so every entry
    // used is on or below the diagonal.
    let h = data.mass_factor.as_mut_slice();
    let m = data.mass_matrix.as_slice();
    // What makes the unchecked accesses below sound: h and m are nv × nv, and every dof
    // index in `dof_ancestors` is below nv (built so by `ModelBuilder::build`).
    assert!(
        h.len() == nv * nv && m.len() == nv * nv,
        "mass matrices are nv × nv"
    );
    assert!(
        start.len() == nv + 1,
        "dof_ancestor_start has nv + 1 entries"
    );
    debug_assert!(anc.iter().all(|&j| j < nv));
    // Copy only the entries the factor uses (diagonal and ancestor chains, about a third of
    // the matrix); the others are never written and stay zero from `Data::new`.
    for k in 0..nv {
        // SAFETY: k, i < nv, so every index is below nv².
        unsafe {
            *h.get_unchecked_mut(k + k * nv) = *m.get_unchecked(k + k * nv);
            for &i in anc.get_unchecked(start[k]..start[k + 1]) {
                *h.get_unchecked_mut(k + i * nv) = *m.get_unchecked(k + i * nv);
            }
        }
    }
    if model.is_floating() {
        factorize_floating(nv, start, anc, h);
        return;
    }
    for k in (0..nv).rev() {
        let chain = &anc[start[k]..start[k + 1]];
        let inv_hkk = 1.0 / h[k + k * nv];
        for (ii, &i) in chain.iter().enumerate() {
            // SAFETY: i, j, k < nv (asserted above), so every index is below nv².
            unsafe {
                // Row k's entries at i's ancestors are still unscaled here (scaled later,
                // nearest ancestor first).
                let hki = *h.get_unchecked(k + i * nv);
                let a = hki * inv_hkk;
                *h.get_unchecked_mut(i + i * nv) -= a * hki;
                for &j in chain.get_unchecked(ii + 1..) {
                    *h.get_unchecked_mut(i + j * nv) -= a * *h.get_unchecked(k + j * nv);
                }
                *h.get_unchecked_mut(k + i * nv) = a;
            }
        }
    }
}

/// [`factorize_mass_matrix`] for a floating base (dofs 0–5): every other dof's chain ends
/// with the base dofs 5, 4, …, 0, so its row splits into a short "local" part (its ancestors
/// above the base) and six base entries, handled with fixed-size code.
///
/// About two thirds of the updates are rank-1 updates `B −= u uᵀ / d_k` of the dense 6×6
/// base block `B` by the base part `u` of row k. Nothing reads `B` before the base dofs are
/// eliminated (a non-base dof only reads its own row), so these are summed in a local block
/// and applied once; the base block is then factorised in registers.
///
/// Preconditions (checked by the caller): `h` is `nv × nv`, `start`/`anc` are the model's
/// chains with every index below `nv`, and `nv ≥ 6`.
fn factorize_floating(nv: usize, start: &[usize], anc: &[usize], h: &mut [f64]) {
    // Σ u uᵀ / d_k over the non-base dofs k, lower triangle.
    let mut acc = [[0.0f64; 6]; 6];
    for k in (6..nv).rev() {
        let chain = &anc[start[k]..start[k + 1]];
        let local = &chain[..chain.len() - 6];
        debug_assert!(chain[local.len()..].iter().rev().copied().eq(0..6));
        // SAFETY (all unchecked accesses of this loop): i, j, k < nv and b < 6 ≤ nv, so every
        // index is below nv² = h.len().
        let mut u = [0.0f64; 6];
        for (b, ub) in u.iter_mut().enumerate() {
            *ub = unsafe { *h.get_unchecked(k + b * nv) };
        }
        let inv_hkk = 1.0 / unsafe { *h.get_unchecked(k + k * nv) };
        for (ii, &i) in local.iter().enumerate() {
            unsafe {
                // Row k's entries at i's ancestors are still unscaled here (scaled later,
                // nearest ancestor first).
                let hki = *h.get_unchecked(k + i * nv);
                let a = hki * inv_hkk;
                *h.get_unchecked_mut(i + i * nv) -= a * hki;
                for &j in local.get_unchecked(ii + 1..) {
                    *h.get_unchecked_mut(i + j * nv) -= a * *h.get_unchecked(k + j * nv);
                }
                for (b, ub) in u.iter().enumerate() {
                    *h.get_unchecked_mut(i + b * nv) -= a * ub;
                }
                *h.get_unchecked_mut(k + i * nv) = a;
            }
        }
        // The full square (not the triangle): 18 packed products instead of 21 scalar.
        let mut a = [0.0f64; 6];
        for b in 0..6 {
            a[b] = u[b] * inv_hkk;
        }
        for (row, ab) in acc.iter_mut().zip(a) {
            for (x, uc) in row.iter_mut().zip(u) {
                *x += ab * uc;
            }
        }
        for (b, ab) in a.iter().enumerate() {
            unsafe { *h.get_unchecked_mut(k + b * nv) = *ab };
        }
    }
    // The base block: B − acc, then its own Lᵀ D L (dof k's ancestors are k − 1, …, 0).
    let mut blk = [[0.0f64; 6]; 6];
    for r in 0..6 {
        for c in 0..=r {
            blk[r][c] = h[r + c * nv] - acc[r][c];
        }
    }
    for k in (0..6).rev() {
        let inv = 1.0 / blk[k][k];
        for i in (0..k).rev() {
            let a = blk[k][i] * inv;
            for j in 0..=i {
                blk[i][j] -= a * blk[k][j];
            }
            blk[k][i] = a;
        }
    }
    for r in 0..6 {
        for c in 0..=r {
            h[r + c * nv] = blk[r][c];
        }
    }
}

/// Solves `M x = b` in place with the factor from [`factorize_mass_matrix`].
pub fn solve_mass_matrix(model: &Model, data: &Data, x: &mut [f64]) -> Result<()> {
    check_len("x", model.nv, x.len())?;
    let nv = model.nv;
    let h = data.mass_factor.as_slice();
    let start = &model.dof_ancestor_start;
    let anc = &model.dof_ancestors;
    // As in `factorize_mass_matrix`: the precomputed chains (nearest ancestor first, the order
    // of the `dof_parent` walk) give independent indices instead of a chain of dependent
    // loads. What makes the unchecked accesses sound: h is nv × nv, x has nv entries and every
    // index in `dof_ancestors` is below nv.
    assert!(h.len() == nv * nv && start.len() == nv + 1);
    debug_assert!(anc.iter().all(|&i| i < nv));
    // Lᵀ y = b, leaves to root.
    for k in (0..nv).rev() {
        let xk = x[k];
        // SAFETY: see above.
        unsafe {
            for &i in anc.get_unchecked(start[k]..start[k + 1]) {
                *x.get_unchecked_mut(i) -= *h.get_unchecked(k + i * nv) * xk;
            }
        }
    }
    for k in 0..nv {
        x[k] /= h[k + k * nv];
    }
    // L x = z, root to leaves.
    for k in 0..nv {
        let mut xk = x[k];
        // SAFETY: see above.
        unsafe {
            for &i in anc.get_unchecked(start[k]..start[k + 1]) {
                xk -= *h.get_unchecked(k + i * nv) * *x.get_unchecked(i);
            }
        }
        x[k] = xk;
    }
    Ok(())
}
