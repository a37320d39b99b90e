//! Laws every rigid-body algorithm must satisfy, checked on random states of all four
//! robot files (proptest).

mod common;

use cojump_core::aba::aba;
use cojump_core::configuration::difference;
use cojump_core::crba::{crba, factorize_mass_matrix, solve_mass_matrix};
use cojump_core::energy::{kinetic_energy, potential_energy, spatial_momentum};
use cojump_core::jacobian::{
    frame_acceleration_bias, frame_jacobian_dense, frame_velocity, point_jacobian,
};
use cojump_core::kinematics::{forward_kinematics, forward_kinematics_velocity, update_frames};
use cojump_core::rnea::{nonlinear_effects, rnea};
use cojump_core::spatial::{log_quaternion_xyzw, matrix_to_quaternion_xyzw, Vec3};
use cojump_core::{Data, Force, Model};
use common::{integrated, raw_state, rel_err, robots, RawState, State};
use nalgebra::{DMatrix, DVector, Matrix3xX};
use proptest::prelude::*;
use std::ops::{Div, Sub};
use std::sync::OnceLock;

fn models() -> &'static Vec<(&'static str, Model)> {
    static M: OnceLock<Vec<(&'static str, Model)>> = OnceLock::new();
    M.get_or_init(robots)
}

const N_JOINTS: usize = 12;

/// Runs `check` on every robot with the state `raw` gives it and a fresh `Data`.
fn on_every_robot(
    raw: &RawState,
    mut check: impl FnMut(&str, &Model, &State, &mut Data) -> Result<(), TestCaseError>,
) -> Result<(), TestCaseError> {
    for (name, model) in models() {
        let s = State::for_model(model, raw);
        let mut data = Data::new(model);
        check(name, model, &s, &mut data)?;
    }
    Ok(())
}

/// Fails the case unless `rel_err(got, want, 1.0) < tol`; `what` names the comparison.
fn check_close(
    got: &[f64],
    want: &[f64],
    tol: f64,
    what: std::fmt::Arguments,
) -> Result<(), TestCaseError> {
    let e = rel_err(got, want, 1.0);
    prop_assert!(e < tol, "{what} rel err {e:e}");
    Ok(())
}

/// The central difference `(f(h) − f(−h)) / 2h`.
fn central<T: Sub<Output = T> + Div<f64, Output = T>>(h: f64, mut f: impl FnMut(f64) -> T) -> T {
    let plus = f(h);
    let minus = f(-h);
    (plus - minus) / (2.0 * h)
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 64,
        ..ProptestConfig::default()
    }
}

/// The frames whose kinematics the tests probe: trunk and the four feet.
const PROBE_FRAMES: [&str; 5] = ["trunk", "FL_foot", "FR_foot", "RL_foot", "RR_foot"];

proptest! {
    #![proptest_config(config())]

    #[test]
    fn aba_equals_mass_matrix_solve(raw in raw_state(N_JOINTS)) {
        on_every_robot(&raw, |name, model, s, data| {
            let nle = nonlinear_effects(model, data, &s.q, &s.v).unwrap().clone();
            let m = crba(model, data, &s.q).unwrap().clone();
            let rhs = DVector::from_vec(s.tau.clone()) - &nle;
            let dense = m.clone().cholesky().expect("M is SPD").solve(&rhs);
            let qdd = aba(model, data, &s.q, &s.v, &s.tau, None).unwrap().clone();
            check_close(qdd.as_slice(), dense.as_slice(), 1e-9, format_args!("{name}: ABA vs M⁻¹(τ−c)"))?;
            // The tree-sparse factorisation gives the same solution.
            crba(model, data, &s.q).unwrap();
            factorize_mass_matrix(model, data);
            let mut x = rhs.as_slice().to_vec();
            solve_mass_matrix(model, data, &mut x).unwrap();
            check_close(&x, dense.as_slice(), 1e-9, format_args!("{name}: LᵀDL solve vs dense Cholesky"))?;
            Ok(())
        })?;
    }

    #[test]
    fn rnea_inverts_aba(raw in raw_state(N_JOINTS)) {
        on_every_robot(&raw, |name, model, s, data| {
            let qdd = aba(model, data, &s.q, &s.v, &s.tau, None).unwrap().clone();
            let tau = rnea(model, data, &s.q, &s.v, qdd.as_slice(), None).unwrap().clone();
            check_close(tau.as_slice(), &s.tau, 1e-9, format_args!("{name}: RNEA(ABA(τ)) vs τ"))?;
            Ok(())
        })?;
    }

    #[test]
    fn external_forces_enter_through_the_jacobian_transpose(raw in raw_state(N_JOINTS), f in prop::array::uniform3(-50.0..50.0f64)) {
        on_every_robot(&raw, |name, model, s, data| {
            forward_kinematics(model, data, &s.q).unwrap();
            update_frames(model, data);
            let foot = model.frame_id("RL_foot").unwrap();
            let joint = model.frames[foot].parent_joint;
            let p = data.x_world_frame[foot].translation;
            let mut jac = Matrix3xX::zeros(model.nv);
            point_jacobian(model, data, joint, &p, &mut jac).unwrap();
            let f = Vec3::from(f);
            let mut fext = vec![Force::ZERO; model.njoints()];
            fext[joint] = Force::at_point(f, &p);
            let a: Vec<f64> = s.tau.iter().map(|x| x * 0.1).collect();
            let with = rnea(model, data, &s.q, &s.v, &a, Some(&fext)).unwrap().clone();
            let without = rnea(model, data, &s.q, &s.v, &a, None).unwrap().clone();
            let expected = without - jac.transpose() * f;
            check_close(with.as_slice(), expected.as_slice(), 1e-10, format_args!("{name}: RNEA with f_ext vs τ − Jᵀf"))?;
            // ABA sees the same force.
            let qdd = aba(model, data, &s.q, &s.v, with.as_slice(), Some(&fext)).unwrap().clone();
            check_close(qdd.as_slice(), &a, 1e-8, format_args!("{name}: ABA with f_ext"))?;
            Ok(())
        })?;
    }

    #[test]
    fn mass_matrix_is_symmetric_positive_definite(raw in raw_state(N_JOINTS)) {
        on_every_robot(&raw, |name, model, s, data| {
            let m = crba(model, data, &s.q).unwrap().clone();
            let asym = (&m - m.transpose()).abs().max();
            prop_assert!(asym <= 1e-12 * m.abs().max(), "{name}: M not symmetric ({asym:e})");
            let eig = m.clone().symmetric_eigen().eigenvalues;
            let min = eig.min();
            prop_assert!(min > 0.0, "{name}: M has eigenvalue {min:e}");
            // ½ vᵀ M v is the kinetic energy computed body by body.
            let ke = kinetic_energy(model, data, &s.q, &s.v).unwrap();
            let v = DVector::from_vec(s.v.clone());
            let quad = 0.5 * v.dot(&(&m * &v));
            prop_assert!((ke - quad).abs() <= 1e-10 * quad.abs().max(1.0), "{name}: KE {ke} vs ½vᵀMv {quad}");
            Ok(())
        })?;
    }

    #[test]
    fn jacobians_match_finite_differences(raw in raw_state(N_JOINTS)) {
        let h = 1e-6;
        on_every_robot(&raw, |name, model, s, data| {
            let qp = integrated(model, &s.q, &s.v, h);
            let qm = integrated(model, &s.q, &s.v, -h);
            let poses = |q: &[f64], data: &mut Data| {
                forward_kinematics(model, data, q).unwrap();
                update_frames(model, data);
                data.x_world_frame.clone()
            };
            let xp = poses(&qp, data);
            let xm = poses(&qm, data);
            forward_kinematics_velocity(model, data, &s.q, &s.v).unwrap();
            update_frames(model, data);
            for frame_name in PROBE_FRAMES {
                let f = model.frame_id(frame_name).unwrap();
                let jac = frame_jacobian_dense(model, data, f);
                let jv = &jac * DVector::from_vec(s.v.clone());
                let lin_fd = (xp[f].translation - xm[f].translation) / (2.0 * h);
                // Angular velocity (world) from the relative rotation over the step.
                let rel = xp[f].rotation * xm[f].rotation.transpose();
                let w_fd = log_quaternion_xyzw(matrix_to_quaternion_xyzw(&rel)) / (2.0 * h);
                let fd = [lin_fd.x, lin_fd.y, lin_fd.z, w_fd.x, w_fd.y, w_fd.z];
                check_close(jv.as_slice(), &fd, 1e-6, format_args!("{name}/{frame_name}: J v vs finite difference"))?;
                let fv = frame_velocity(model, data, f).to_vector();
                check_close(fv.as_slice(), jv.as_slice(), 1e-12, format_args!("{name}/{frame_name}: frame velocity vs J v"))?;
            }
            Ok(())
        })?;
    }

    #[test]
    fn jdot_v_matches_finite_differences(raw in raw_state(N_JOINTS)) {
        // Along q(t) = q ⊕ v t with constant v, d/dt (J v) = J̇ v.
        on_every_robot(&raw, |name, model, s, data| {
            for frame_name in PROBE_FRAMES {
                let f = model.frame_id(frame_name).unwrap();
                let fd = central(1e-5, |dt| {
                    let q = integrated(model, &s.q, &s.v, dt);
                    forward_kinematics_velocity(model, data, &q, &s.v).unwrap();
                    frame_velocity(model, data, f).linear
                });
                forward_kinematics_velocity(model, data, &s.q, &s.v).unwrap();
                let bias = frame_acceleration_bias(model, data, f);
                check_close(bias.as_slice(), fd.as_slice(), 1e-6, format_args!("{name}/{frame_name}: J̇v vs finite difference"))?;
            }
            Ok(())
        })?;
    }

    #[test]
    fn power_balance_without_gravity(raw in raw_state(N_JOINTS)) {
        // dE/dt = vᵀ τ when gravity is off and nothing dissipates.
        on_every_robot(&raw, |name, model, s, data| {
            data.gravity = Vec3::zeros();
            let qdd = aba(model, data, &s.q, &s.v, &s.tau, None).unwrap().clone();
            let energy_at = |dt: f64, data: &mut Data| {
                let q = integrated(model, &s.q, &s.v, dt);
                let v: Vec<f64> = s.v.iter().zip(qdd.iter()).map(|(v, a)| v + a * dt).collect();
                kinetic_energy(model, data, &q, &v).unwrap()
            };
            let de = central(1e-5, |dt| energy_at(dt, data));
            let power: f64 = s.v.iter().zip(&s.tau).map(|(v, t)| v * t).sum();
            let scale = s.v.iter().zip(&s.tau).map(|(v, t)| (v * t).abs()).sum::<f64>().max(1.0);
            prop_assert!((de - power).abs() < 1e-6 * scale, "{name}: dE/dt {de} vs vᵀτ {power}");
            Ok(())
        })?;
    }

    #[test]
    fn gravity_torque_is_the_potential_gradient(raw in raw_state(N_JOINTS)) {
        on_every_robot(&raw, |name, model, s, data| {
            let zero = vec![0.0; model.nv];
            let g = nonlinear_effects(model, data, &s.q, &zero).unwrap().clone();
            let dv = central(1e-6, |dt| {
                potential_energy(model, data, &integrated(model, &s.q, &s.v, dt)).unwrap()
            });
            let gv: f64 = g.iter().zip(&s.v).map(|(a, b)| a * b).sum();
            prop_assert!((dv - gv).abs() < 1e-6 * gv.abs().max(1.0), "{name}: dV/dt {dv} vs g(q)ᵀv {gv}");
            Ok(())
        })?;
    }

    #[test]
    fn integrate_then_difference_is_identity(raw in raw_state(N_JOINTS)) {
        on_every_robot(&raw, |name, model, s, _data| {
            let q1 = integrated(model, &s.q, &s.v, 0.5);
            let mut d = vec![0.0; model.nv];
            difference(model, &s.q, &q1, &mut d).unwrap();
            let want: Vec<f64> = s.v.iter().map(|x| x * 0.5).collect();
            check_close(&d, &want, 1e-12, format_args!("{name}: (q ⊕ v) ⊖ q vs v"))?;
            Ok(())
        })?;
    }
}

/// RK4 in the tangent space: stage configurations are `q ⊕ c·h·k`.
fn rk4_step(model: &Model, data: &mut Data, q: &mut Vec<f64>, v: &mut Vec<f64>, h: f64) {
    let zero = vec![0.0; model.nv];
    let acc = |q: &[f64], v: &[f64], data: &mut Data| -> Vec<f64> {
        aba(model, data, q, v, &zero, None)
            .unwrap()
            .as_slice()
            .to_vec()
    };
    let add = |a: &[f64], b: &[f64], s: f64| -> Vec<f64> {
        a.iter().zip(b).map(|(x, y)| x + s * y).collect()
    };
    let k1v = v.clone();
    let k1a = acc(q, v, data);
    let k2v = add(v, &k1a, h / 2.0);
    let k2a = acc(&integrated(model, q, &k1v, h / 2.0), &k2v, data);
    let k3v = add(v, &k2a, h / 2.0);
    let k3a = acc(&integrated(model, q, &k2v, h / 2.0), &k3v, data);
    let k4v = add(v, &k3a, h);
    let k4a = acc(&integrated(model, q, &k3v, h), &k4v, data);
    let comb = |a: &[f64], b: &[f64], c: &[f64], d: &[f64]| -> Vec<f64> {
        (0..a.len())
            .map(|i| (a[i] + 2.0 * b[i] + 2.0 * c[i] + d[i]) / 6.0)
            .collect()
    };
    let dq = comb(&k1v, &k2v, &k3v, &k4v);
    let dv = comb(&k1a, &k2a, &k3a, &k4a);
    *q = integrated(model, q, &dq, h);
    *v = add(v, &dv, h);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]

    #[test]
    fn momentum_is_conserved_in_free_flight(raw in raw_state(N_JOINTS)) {
        let h = 1e-3;
        on_every_robot(&raw, |name, model, s, data| {
            data.gravity = Vec3::zeros();
            let (mut q, mut v) = (s.q.clone(), s.v.clone());
            let h0 = spatial_momentum(model, data, &q, &v).unwrap().to_vector();
            let e0 = kinetic_energy(model, data, &q, &v).unwrap();
            for _ in 0..200 {
                rk4_step(model, data, &mut q, &mut v, h);
            }
            let h1 = spatial_momentum(model, data, &q, &v).unwrap().to_vector();
            let e1 = kinetic_energy(model, data, &q, &v).unwrap();
            let drift = (h1 - h0).norm() / h0.norm().max(1e-3);
            // RK4 without the dexp correction is second order on the group: ~1e-6 at h = 1 ms.
            prop_assert!(drift < 1e-5, "{name}: momentum drift {drift:e} over 0.2 s");
            prop_assert!((e1 - e0).abs() < 1e-6 * e0.max(1e-3), "{name}: energy {e0} -> {e1}");
            Ok(())
        })?;
    }
}

#[test]
fn mass_matrix_factor_matches_dense_on_neutral_pose() {
    for (name, model) in models() {
        let mut data = Data::new(model);
        let q = model.neutral();
        let m: DMatrix<f64> = crba(model, &mut data, &q).unwrap().clone();
        factorize_mass_matrix(model, &mut data);
        for col in 0..model.nv {
            let mut x = vec![0.0; model.nv];
            x[col] = 1.0;
            solve_mass_matrix(model, &data, &mut x).unwrap();
            let back = &m * DVector::from_vec(x);
            for r in 0..model.nv {
                let want = if r == col { 1.0 } else { 0.0 };
                assert!(
                    (back[r] - want).abs() < 1e-10,
                    "{name}: M·M⁻¹ ≠ I at ({r},{col})"
                );
            }
        }
    }
}
