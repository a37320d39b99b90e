//! Joint actuators: the PD law of legged_gym / Isaac Lab,
//! `τ = Kp (q* − q) − Kd q̇`, clipped to each joint's effort limit.
//!
//! Inputs ⇒ outputs: targets, `q`, `v` ⇒ joint torques in model order (length `nv − 6` for a
//! floating base), ready for [`crate::backend::PhysicsBackend::set_joint_torques`].

use alloc::vec::Vec;

use crate::error::{check_len, CoreError, Result};
use crate::model::Model;

/// PD gains and targets of every actuated joint of one robot, model order.
#[derive(Clone, Debug, PartialEq)]
pub struct PdController {
    /// Stiffness per joint, N·m/rad.
    pub kp: Vec<f64>,
    /// Damping per joint, N·m·s/rad.
    pub kd: Vec<f64>,
    /// Target positions per joint, rad.
    pub target: Vec<f64>,
    /// Torque limits per joint, N·m (from the model's effort limits).
    pub effort: Vec<f64>,
    first_v: usize,
    first_q: usize,
}

impl PdController {
    /// Uniform gains, targets at the given joint positions (model order).
    pub fn new(model: &Model, kp: f64, kd: f64, target: &[f64]) -> Result<Self> {
        let first = model.first_joint_index();
        let n = model.njoints() - first;
        check_len("PD target", n, target.len())?;
        if !(kp.is_finite() && kp >= 0.0 && kd.is_finite() && kd >= 0.0) {
            return Err(CoreError::invalid(
                "PD gains",
                "Kp and Kd must be finite and ≥ 0",
            ));
        }
        let joints = &model.joints[first..];
        Ok(PdController {
            kp: alloc::vec![kp; n],
            kd: alloc::vec![kd; n],
            target: target.to_vec(),
            effort: joints.iter().map(|j| j.limits.effort).collect(),
            first_v: joints.first().map_or(0, |j| j.idx_v),
            first_q: joints.first().map_or(0, |j| j.idx_q),
        })
    }

    /// Number of actuated joints.
    pub fn len(&self) -> usize {
        self.kp.len()
    }

    /// True when there is no actuated joint.
    pub fn is_empty(&self) -> bool {
        self.kp.is_empty()
    }

    /// Torques for state `(q, v)` into `out` (length [`Self::len`]).
    pub fn torques(&self, q: &[f64], v: &[f64], out: &mut [f64]) {
        for i in 0..self.kp.len() {
            let e = self.target[i] - q[self.first_q + i];
            let t = self.kp[i] * e - self.kd[i] * v[self.first_v + i];
            out[i] = t.clamp(-self.effort[i], self.effort[i]);
        }
    }
}
