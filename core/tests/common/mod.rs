//! Shared helpers of the core's integration tests: robot files and random states.
#![allow(dead_code)]

use cojump_core::configuration::integrate;
use cojump_core::model::JointKind;
use cojump_core::Model;
use proptest::prelude::*;

// The robot files and the quadruped generator live in the test kit.
#[allow(unused_imports)] // not every test binary generates URDFs
pub use cojump_testkit::robots::{quadruped, robot_path, ROBOTS};

/// Loads a robot with a small non-zero armature on every joint, so that every test also
/// covers the armature terms.
pub fn load(name: &str) -> Model {
    let mut m = Model::from_urdf_file(robot_path(name)).expect("robot file loads");
    for j in m.first_joint_index()..m.njoints() {
        m.set_armature(j, 0.002 + 0.001 * (j as f64)).unwrap();
    }
    m
}

/// All four robots, loaded once per test.
pub fn robots() -> Vec<(&'static str, Model)> {
    ROBOTS.iter().map(|&n| (n, load(n))).collect()
}

/// A random state: base anywhere in a 2 m cube with any orientation, joints inside their
/// limits (±π where unlimited), velocities and torques of realistic size.
#[derive(Clone, Debug)]
pub struct State {
    pub q: Vec<f64>,
    pub v: Vec<f64>,
    pub tau: Vec<f64>,
}

/// Raw random numbers, turned into a state for a given model by [`State::for_model`].
#[derive(Clone, Debug)]
pub struct RawState {
    pub pos: [f64; 3],
    pub quat: [f64; 4],
    pub unit: Vec<f64>,
    pub v: Vec<f64>,
    pub tau: Vec<f64>,
}

/// Strategy for a state of a model with `n` 1-dof joints.
pub fn raw_state(n: usize) -> impl Strategy<Value = RawState> {
    (
        prop::array::uniform3(-1.0..1.0f64),
        prop::array::uniform4(-1.0..1.0f64),
        prop::collection::vec(0.0..1.0f64, n),
        prop::collection::vec(-1.0..1.0f64, n + 6),
        prop::collection::vec(-1.0..1.0f64, n + 6),
    )
        .prop_filter("quaternion away from zero", |(_, qt, _, _, _)| {
            qt.iter().map(|x| x * x).sum::<f64>() > 0.05
        })
        .prop_map(|(pos, quat, unit, v, tau)| RawState {
            pos,
            quat,
            unit,
            v,
            tau,
        })
}

impl State {
    /// Scales raw numbers into a valid state of `model` (velocities up to 3 rad/s or m/s,
    /// base torques up to 20, joint torques up to 60 % of the effort limit).
    pub fn for_model(model: &Model, raw: &RawState) -> State {
        let mut q = model.neutral();
        let n2: f64 = raw.quat.iter().map(|x| x * x).sum::<f64>().sqrt();
        q[0..3].copy_from_slice(&raw.pos);
        for k in 0..4 {
            q[3 + k] = raw.quat[k] / n2;
        }
        let mut tau = vec![0.0; model.nv];
        let mut v = vec![0.0; model.nv];
        for k in 0..6 {
            v[k] = 3.0 * raw.v[k];
            tau[k] = 20.0 * raw.tau[k];
        }
        for (n, j) in model
            .joints
            .iter()
            .skip(model.first_joint_index())
            .enumerate()
        {
            let (lo, hi) = match j.kind {
                JointKind::Revolute | JointKind::Prismatic
                    if j.limits.lower.is_finite() && j.limits.upper.is_finite() =>
                {
                    (j.limits.lower, j.limits.upper)
                }
                _ => (-std::f64::consts::PI, std::f64::consts::PI),
            };
            q[j.idx_q] = lo + (hi - lo) * raw.unit[n];
            v[j.idx_v] = 3.0 * raw.v[6 + n];
            let effort = if j.limits.effort.is_finite() {
                j.limits.effort
            } else {
                30.0
            };
            tau[j.idx_v] = 0.6 * effort * raw.tau[6 + n];
        }
        State { q, v, tau }
    }
}

/// `q ⊕ v·dt` into a new vector.
pub fn integrated(model: &Model, q: &[f64], v: &[f64], dt: f64) -> Vec<f64> {
    let mut out = vec![0.0; model.nq];
    integrate(model, q, v, dt, &mut out).unwrap();
    out
}

/// Max-norm relative error `‖a − b‖∞ / max(‖b‖∞, floor)`.
pub fn rel_err(a: &[f64], b: &[f64], floor: f64) -> f64 {
    let num = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    let den = b.iter().map(|x| x.abs()).fold(floor, f64::max);
    num / den
}
