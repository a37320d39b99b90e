//! An analytic case: the planar double pendulum with point masses at the link ends, whose
//! mass matrix, Coriolis and gravity terms have a closed form.

use cojump_core::aba::aba;
use cojump_core::crba::crba;
use cojump_core::model::{JointKind, JointLimits, ModelBuilder, RootKind};
use cojump_core::rnea::{nonlinear_effects, rnea};
use cojump_core::spatial::{Inertia, Se3, Vec3};
use cojump_core::{Data, Model};
use nalgebra::{Matrix2, Vector2};
use proptest::prelude::*;

const M1: f64 = 1.3;
const M2: f64 = 0.7;
const L1: f64 = 0.9;
const L2: f64 = 0.6;
const G: f64 = 9.81;

/// Two hinges about y; link i hangs along −z and carries a point mass at its end.
fn pendulum() -> Model {
    let mut b = ModelBuilder::new("double_pendulum", RootKind::Fixed, "base", Inertia::ZERO);
    let y = Vec3::new(0.0, 1.0, 0.0);
    let j1 = b
        .add_joint(
            0,
            "shoulder",
            JointKind::Continuous,
            Se3::IDENTITY,
            y,
            JointLimits::default(),
            "upper",
            Inertia::point(M1, Vec3::new(0.0, 0.0, -L1)),
        )
        .unwrap();
    b.add_joint(
        j1,
        "elbow",
        JointKind::Continuous,
        Se3::from_translation(Vec3::new(0.0, 0.0, -L1)),
        y,
        JointLimits::default(),
        "lower",
        Inertia::point(M2, Vec3::new(0.0, 0.0, -L2)),
    )
    .unwrap();
    b.build().unwrap()
}

/// Closed form (e.g. Spong, Robot Modeling and Control, §7.4, angles from the downward
/// vertical, q2 relative to link 1).
fn closed_form(q: [f64; 2], qd: [f64; 2]) -> (Matrix2<f64>, Vector2<f64>) {
    let c2 = q[1].cos();
    let s2 = q[1].sin();
    let m11 = M1 * L1 * L1 + M2 * (L1 * L1 + L2 * L2 + 2.0 * L1 * L2 * c2);
    let m12 = M2 * (L2 * L2 + L1 * L2 * c2);
    let m22 = M2 * L2 * L2;
    let hq = -M2 * L1 * L2 * s2;
    let coriolis = Vector2::new(
        hq * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]),
        -hq * qd[0] * qd[0],
    );
    let gravity = Vector2::new(
        (M1 + M2) * G * L1 * q[0].sin() + M2 * G * L2 * (q[0] + q[1]).sin(),
        M2 * G * L2 * (q[0] + q[1]).sin(),
    );
    (Matrix2::new(m11, m12, m12, m22), coriolis + gravity)
}

proptest! {
    #[test]
    fn double_pendulum_matches_closed_form(
        q in prop::array::uniform2(-3.0..3.0f64),
        qd in prop::array::uniform2(-4.0..4.0f64),
        tau in prop::array::uniform2(-10.0..10.0f64),
    ) {
        let model = pendulum();
        let mut data = Data::new(&model);
        let (m, bias) = closed_form(q, qd);
        let got_m = crba(&model, &mut data, &q).unwrap().clone();
        for r in 0..2 {
            for c in 0..2 {
                prop_assert!((got_m[(r, c)] - m[(r, c)]).abs() < 1e-12, "M[{r},{c}] {} vs {}", got_m[(r, c)], m[(r, c)]);
            }
        }
        let got_b = nonlinear_effects(&model, &mut data, &q, &qd).unwrap().clone();
        for r in 0..2 {
            prop_assert!((got_b[r] - bias[r]).abs() < 1e-11, "bias[{r}] {} vs {}", got_b[r], bias[r]);
        }
        let qdd_want = m.try_inverse().unwrap() * (Vector2::from(tau) - bias);
        let qdd = aba(&model, &mut data, &q, &qd, &tau, None).unwrap().clone();
        for r in 0..2 {
            prop_assert!((qdd[r] - qdd_want[r]).abs() < 1e-10 * qdd_want.amax().max(1.0), "qdd[{r}] {} vs {}", qdd[r], qdd_want[r]);
        }
        let t = rnea(&model, &mut data, &q, &qd, qdd_want.as_slice(), None).unwrap().clone();
        for r in 0..2 {
            prop_assert!((t[r] - tau[r]).abs() < 1e-10, "tau[{r}] {} vs {}", t[r], tau[r]);
        }
    }
}

#[test]
fn hanging_pendulum_at_rest_needs_no_torque() {
    let model = pendulum();
    let mut data = Data::new(&model);
    let tau = nonlinear_effects(&model, &mut data, &[0.0, 0.0], &[0.0, 0.0]).unwrap();
    assert!(tau.amax() < 1e-14);
    // Horizontal: the shoulder carries both masses' moments.
    let half_pi = std::f64::consts::FRAC_PI_2;
    let tau = nonlinear_effects(&model, &mut data, &[half_pi, 0.0], &[0.0, 0.0]).unwrap();
    let want = M1 * G * L1 + M2 * G * (L1 + L2);
    assert!((tau[0] - want).abs() < 1e-12, "{} vs {want}", tau[0]);
}
