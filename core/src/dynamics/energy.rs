//! Centre of mass, energies and spatial momentum.
//!
//! Inputs ⇒ outputs: `q` (and `v`) ⇒ scalars; each function runs the kinematics it needs.

use crate::data::Data;
use crate::error::Result;
use crate::kinematics::{forward_kinematics, forward_kinematics_velocity, update_inertias};
use crate::model::Model;
use crate::spatial::{Force, SpatialInertia, Vec3};

fn total_inertia(model: &Model, data: &Data) -> SpatialInertia {
    let mut total = SpatialInertia::ZERO;
    for i in 1..model.njoints() {
        total += data.inertia_world[i];
    }
    total
}

/// Centre of mass of the whole robot, world frame.
pub fn center_of_mass(model: &Model, data: &mut Data, q: &[f64]) -> Result<Vec3> {
    forward_kinematics(model, data, q)?;
    update_inertias(model, data);
    Ok(total_inertia(model, data).com())
}

/// Kinetic energy `½ vᵀ M v` (armature included), J.
pub fn kinetic_energy(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Result<f64> {
    forward_kinematics_velocity(model, data, q, v)?;
    update_inertias(model, data);
    let mut e = 0.0;
    for i in 1..model.njoints() {
        let vi = &data.v_world[i];
        e += vi.dot(&data.inertia_world[i].mul_motion(vi));
        let j = &model.joints[i];
        if j.dims().1 == 1 {
            e += j.armature * v[j.idx_v] * v[j.idx_v];
        }
    }
    Ok(0.5 * e)
}

/// Gravitational potential energy `−m gᵀ c` with `data.gravity`, J (zero at the world
/// origin).
pub fn potential_energy(model: &Model, data: &mut Data, q: &[f64]) -> Result<f64> {
    forward_kinematics(model, data, q)?;
    update_inertias(model, data);
    Ok(-data.gravity.dot(&total_inertia(model, data).h))
}

/// Total spatial momentum `Σ I_i v_i` about the world origin, world axes: `(linear,
/// angular)`. Armature adds no momentum (it models rotor spin, not body motion).
pub fn spatial_momentum(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Result<Force> {
    forward_kinematics_velocity(model, data, q, v)?;
    update_inertias(model, data);
    let mut h = Force::ZERO;
    for i in 1..model.njoints() {
        h += data.inertia_world[i].mul_motion(&data.v_world[i]);
    }
    Ok(h)
}
