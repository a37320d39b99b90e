//! Contact: narrow and broad phase ([`geometry`]), the convex contact problem and its solvers
//! ([`solver`]; `clarabel` as the std-side reference, feature `clarabel`).
//!
//! The contact problem of one time step (DESIGN.md, "native time-stepper"): impulses `λ`
//! minimise `½ λᵀ (A + diag(r)) λ + bᵀ λ` subject to each contact's `λ` lying in its Coulomb
//! cone `‖(λ_t1, λ_t2)‖ ≤ μ λ_n` (and unilateral rows `λ ≥ 0`), where `A = J M⁻¹ Jᵀ` is the
//! Delassus matrix, `r` a regularisation (softness), and `b = J v_free + stabilisation`.

pub mod geometry;
pub mod solver;

#[cfg(feature = "clarabel")]
pub mod clarabel;

use crate::spatial::Vec3;

/// Most points one shape pair yields (a box face on a plane or on another box).
pub const MAX_MANIFOLD: usize = 4;

/// One contact point between shapes a and b, world frame.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ContactPoint {
    /// Point midway between the two surfaces, world frame, m.
    pub position: Vec3,
    /// Unit normal, world frame, pointing from b towards a: the direction in which a contact
    /// impulse pushes a.
    pub normal: Vec3,
    /// Penetration depth, m: positive when the shapes overlap, negative for a gap (reported
    /// only within the collision margin).
    pub depth: f64,
}

/// The rows of one constraint in a [`solver::ContactProblem`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RowKind {
    /// Three rows `(n, t1, t2)` constrained to the Coulomb cone `‖λ_t‖ ≤ μ λ_n`.
    Cone {
        /// Friction coefficient, ≥ 0.
        mu: f64,
    },
    /// One row constrained to `λ ≥ 0` (a joint limit, a frictionless contact).
    Unilateral,
}

impl RowKind {
    /// Rows taken by this constraint.
    pub fn rows(&self) -> usize {
        match self {
            RowKind::Cone { .. } => 3,
            RowKind::Unilateral => 1,
        }
    }
}
