//! Everything a time step needs at `(q, v)` from one position pass (Pinocchio's
//! `computeAllTerms`): the joint placements and their sin/cos are computed once and shared by
//! the bias forces, the mass matrix and the world kinematics, instead of once by each of
//! [`crate::rnea::nonlinear_effects`], [`crate::crba::crba`] and
//! [`crate::kinematics::forward_kinematics_velocity`].
//!
//! Inputs ⇒ outputs: `q, v, gravity` ⇒ `tau = C(q, v) v + g(q)` (the bias), `mass_matrix`
//! (with armature), `mass_factor` (its `Lᵀ D L`), `x_parent_joint`, `x_world_joint`,
//! `s_world`, `v_world`, `c_world`, `a_bias_world`; and RNEA's and CRBA's local fields.

use crate::crba::{crba_pass, factorize_mass_matrix};
use crate::data::Data;
use crate::error::{check_len, Result};
use crate::kinematics::{positions, velocities};
use crate::model::Model;
use crate::rnea::rnea_pass;

/// Bias forces (into `data.tau`), mass matrix and its factor, and the world kinematics with
/// velocities at `(q, v)`, from one position pass. The results equal those of
/// `nonlinear_effects`, `crba` + `factorize_mass_matrix` and `forward_kinematics_velocity`.
pub fn all_terms(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Result<()> {
    check_len("q", model.nq, q.len())?;
    check_len("v", model.nv, v.len())?;
    data.check(model)?;
    // Fills `x_parent_joint` too, which is all RNEA and CRBA read.
    positions(model, data, q);
    rnea_pass(model, data, v, None, None);
    crba_pass(model, data);
    factorize_mass_matrix(model, data);
    velocities(model, data, v);
    Ok(())
}
