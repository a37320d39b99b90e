//! Native backend against MuJoCo on the same `Model`s and scenes: unconstrained forward
//! dynamics (ABA vs `mj_forward`), free flight and PD-driven swinging in the air over 1 s,
//! robots and Co-jump stacks at rest. Each test prints its measured numbers
//! (`cargo test -p cojump-mujoco --features ffi -- --nocapture`).
#![cfg(feature = "ffi")]

use cojump_core::aba::aba;
use cojump_core::actuator::PdController;
use cojump_core::backend::{PhysicsBackend, Scene};
use cojump_core::scenes::{default_stance, hold_gains, standing, JUMPER, LAUNCHER};
use cojump_core::spatial::Vec3;
use cojump_core::{Data, LegMap, Model};
use cojump_mujoco::{MjcfOptions, MujocoBackend, MujocoSettings};
use cojump_native::NativeBackend;
use cojump_testkit::bodies::assert_carries;
use cojump_testkit::rng::Rng;
use cojump_testkit::robot;
use cojump_testkit::robots::{stack, standing_robot};

const DT: f64 = 0.005;
const G: f64 = 9.81;
const ROBOTS: [&str; 4] = ["go1", "go2", "aliengo", "js01"];

fn random_state(m: &Model, rng: &mut Rng) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut q = m.neutral();
    rng.base_pose(&mut q);
    for x in q.iter_mut().skip(7) {
        *x = 2.0 * rng.sym();
    }
    let v: Vec<f64> = (0..m.nv).map(|_| 3.0 * rng.sym()).collect();
    let tau: Vec<f64> = (0..m.nv - 6).map(|_| 20.0 * rng.sym()).collect();
    (q, v, tau)
}

fn unconstrained() -> MujocoSettings {
    MujocoSettings {
        mjcf: MjcfOptions {
            disable_constraints: true,
            ..Default::default()
        },
        ..Default::default()
    }
}

#[test]
fn aba_matches_mj_forward_without_contact() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    for name in ROBOTS {
        let mut m = robot(name);
        // Distinct armature and damping per joint, so a mismatch in either shows.
        for (k, j) in (m.first_joint_index()..m.njoints()).enumerate() {
            m.joints[j].armature = 0.005 + 0.001 * k as f64;
            m.joints[j].damping = 0.05 + 0.01 * k as f64;
        }
        let scene = standing(m.clone(), &default_stance(name)).unwrap();
        let mut mj = MujocoBackend::with_settings(&scene, unconstrained()).unwrap();
        let mut data = Data::new(&m);
        let (mut worst, mut worst_abs) = (0.0f64, 0.0f64);
        let mut a_mj = vec![0.0; m.nv];
        for _ in 0..100 {
            let (q, v, tau) = random_state(&m, &mut rng);
            mj.set_state(0, &q, &v).unwrap();
            mj.set_joint_torques(0, &tau).unwrap();
            mj.forward_acceleration(0, &mut a_mj).unwrap();
            // Native: the rigid-body algorithms leave joint damping to the caller.
            let mut tau_full = vec![0.0; m.nv];
            for k in 0..m.nv - 6 {
                tau_full[6 + k] = tau[k] - m.joints[m.dof_joint[6 + k]].damping * v[6 + k];
            }
            let a = aba(&m, &mut data, &q, &v, &tau_full, None).unwrap().clone();
            let scale = a.amax().max(1.0);
            let err = a
                .iter()
                .zip(&a_mj)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            worst = worst.max(err / scale);
            worst_abs = worst_abs.max(err);
            assert!(
                err <= 1e-6 * scale,
                "{name}: |ABA − mj_forward| {err:e} (scale {scale})\nq {q:?}\nv {v:?}\nABA {:?}\nmj {a_mj:?}",
                a.as_slice()
            );
        }
        println!("ABA vs mj_forward {name}: 100 states, worst relative error {worst:.2e} (absolute {worst_abs:.2e})");
    }
}

/// Largest difference over a trajectory: base position (m), base orientation (rad), joint
/// angles (rad).
#[derive(Default, Debug)]
struct Deviation {
    position: f64,
    orientation: f64,
    joints: f64,
    /// Largest joint excursion from the start (native), rad: how much actually moved.
    excursion: f64,
}

fn deviation(a: &[f64], b: &[f64], d: &mut Deviation) {
    let dp = (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt();
    let dot: f64 = (3..7).map(|k| a[k] * b[k]).sum::<f64>().abs().min(1.0);
    let dj = a[7..]
        .iter()
        .zip(&b[7..])
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    d.position = d.position.max(dp);
    d.orientation = d.orientation.max(2.0 * dot.acos());
    d.joints = d.joints.max(dj);
}

/// Runs both backends for 1 s in the air (no statics) with torques from `control(t, q, v)`.
fn fly(
    name: &str,
    dt: f64,
    v0: &[f64],
    wrench: cojump_core::Force,
    mut control: impl FnMut(f64, &[f64], &[f64], &mut [f64]),
) -> Deviation {
    let mut scene = standing_robot(name);
    scene.statics.clear();
    scene.robots[0].q[2] = 10.0;
    scene.robots[0].v.copy_from_slice(v0);
    let mut nat = NativeBackend::new(&scene).unwrap();
    let mut mj = MujocoBackend::new(&scene).unwrap();
    nat.set_base_wrench(0, &wrench).unwrap();
    mj.set_base_wrench(0, &wrench).unwrap();
    let mut tau = vec![0.0; 12];
    let mut d = Deviation::default();
    let q0 = scene.robots[0].q.clone();
    for i in 0..(1.0 / dt).round() as usize {
        let t = i as f64 * dt;
        control(t, nat.q(0), nat.v(0), &mut tau);
        nat.set_joint_torques(0, &tau).unwrap();
        control(t, mj.q(0), mj.v(0), &mut tau);
        mj.set_joint_torques(0, &tau).unwrap();
        nat.step(dt).unwrap();
        mj.step(dt).unwrap();
        deviation(nat.q(0), mj.q(0), &mut d);
        for k in 7..q0.len() {
            d.excursion = d.excursion.max((nat.q(0)[k] - q0[k]).abs());
        }
    }
    d
}

/// Free fall (tumbling, no torques) and PD swinging (legs paddling at 2 Hz around the
/// stance with the robot's hold gains) under a constant base wrench (world force and torque
/// about the base origin, which is not the base's centre of mass), both 1 s in the air, at
/// substep `dt`.
fn flights(name: &str, dt: f64) -> (Deviation, Deviation) {
    let m = robot(name);
    let mut v0 = vec![0.0; m.nv];
    v0[..6].copy_from_slice(&[0.5, -0.3, 1.0, 0.8, -0.5, 0.3]);
    for k in 6..m.nv {
        // Slow enough that no joint reaches a limit within the second (limits are modelled
        // differently: native hard rows, MuJoCo soft constraints).
        v0[k] = if k % 2 == 0 { 0.25 } else { -0.25 };
    }
    let fall = fly(name, dt, &v0, cojump_core::Force::ZERO, |_, _, _, tau| {
        tau.fill(0.0)
    });
    let push = cojump_core::Force::new(Vec3::new(5.0, -3.0, 20.0), Vec3::new(0.3, 0.5, -0.2));
    let map = LegMap::new(&m).unwrap();
    let stance = default_stance(name);
    let (kp, kd) = hold_gains(name);
    let mut pd = PdController::new(&m, kp, kd, &[0.0; 12]).unwrap();
    let swing = fly(name, dt, &vec![0.0; m.nv], push, |t, q, v, tau| {
        for s in 0..12 {
            let phase = if (s / 3) % 2 == 0 {
                0.0
            } else {
                std::f64::consts::PI
            };
            let amp = if s % 3 == 0 { 0.1 } else { 0.4 };
            pd.target[map.idx_v[s] - 6] =
                stance[s] + amp * (2.0 * std::f64::consts::PI * 2.0 * t + phase).sin();
        }
        pd.torques(q, v, tau);
    });
    (fall, swing)
}

#[test]
fn free_flight_and_pd_swinging_agree_over_one_second() {
    // The two backends discretise free flight differently (native: semi-implicit Euler on
    // the body-frame twist and the SE(3) exponential; MuJoCo: Euler on the world-frame
    // linear velocity and body-rate quaternion), so at dt = 5 ms they part by a first-order
    // discretisation error. It must shrink in proportion to dt: at dt / 10 the same
    // trajectories agree ~10× closer, which rules out a modelling difference.
    for name in ["go1", "aliengo"] {
        let (fall, swing) = flights(name, DT);
        let (fall_fine, swing_fine) = flights(name, DT / 10.0);
        println!("free fall {name}, 1 s: dt 5 ms {fall:?}; dt 0.5 ms {fall_fine:?}");
        println!("PD swinging {name}, 1 s: dt 5 ms {swing:?}; dt 0.5 ms {swing_fine:?}");
        for (what, coarse, fine) in [
            ("free fall", &fall, &fall_fine),
            ("PD swinging", &swing, &swing_fine),
        ] {
            // Joint angles and base orientation follow the same discrete recursion on both
            // backends: round-off apart (the orientation floor is acos's √ε).
            for d in [coarse, fine] {
                assert!(
                    d.excursion > 0.3,
                    "{name} {what}: the legs must move: {d:?}"
                );
                assert!(
                    d.joints < 1e-9 && d.orientation < 1e-6,
                    "{name} {what}: {d:?}"
                );
            }
            // Base position: first order in dt, ≤ 2 cm at 5 ms and 10× less at 0.5 ms.
            assert!(coarse.position < 2e-2, "{name} {what} at 5 ms: {coarse:?}");
            assert!(
                fine.position < 2e-3 && fine.position < 0.15 * coarse.position.max(1e-4),
                "{name} {what}: {coarse:?} at 5 ms, {fine:?} at 0.5 ms"
            );
        }
    }
}

/// PD-holds every robot in its stance for `seconds`; returns the mean over the last second
/// of each robot's base height and of the launcher's (robot 0's) vertical foot force.
fn hold(sim: &mut dyn PhysicsBackend, names: &[&str], seconds: f64) -> (Vec<f64>, f64) {
    let pds: Vec<PdController> = (0..sim.num_robots())
        .map(|r| {
            let m = sim.model(r);
            let (kp, kd) = hold_gains(names[r]);
            let map = LegMap::new(m).unwrap();
            let stance = default_stance(names[r]);
            let mut target = vec![0.0; 12];
            for s in 0..12 {
                target[map.idx_v[s] - 6] = stance[s];
            }
            PdController::new(m, kp, kd, &target).unwrap()
        })
        .collect();
    let steps = (seconds / DT).round() as usize;
    let last = (1.0 / DT).round() as usize;
    let mut tau = vec![0.0; 12];
    let mut heights = vec![0.0; sim.num_robots()];
    let mut feet = 0.0;
    for i in 0..steps {
        for (r, pd) in pds.iter().enumerate() {
            pd.torques(sim.q(r), sim.v(r), &mut tau);
            sim.set_joint_torques(r, &tau).unwrap();
        }
        sim.step(DT).unwrap();
        if i + last >= steps {
            for (r, h) in heights.iter_mut().enumerate() {
                *h += sim.q(r)[2] / last as f64;
            }
            feet += sim.contacts(0).feet.iter().map(|f| f.z).sum::<f64>() / last as f64;
        }
    }
    (heights, feet)
}

fn compare_rest(scene: &Scene, names: &[&str], seconds: f64) {
    let mut nat = NativeBackend::new(scene).unwrap();
    let mut mj = MujocoBackend::new(scene).unwrap();
    let (hn, fn_) = hold(&mut nat, names, seconds);
    let (hm, fm) = hold(&mut mj, names, seconds);
    let weight: f64 = (0..scene.robots.len())
        .map(|r| scene.robots[r].model.mass())
        .sum::<f64>()
        * G;
    let label = names.join("/");
    println!(
        "rest {label}: base heights native {hn:.4?} mujoco {hm:.4?} (Δ {:.2?} mm); \
         launcher feet carry native {:.2} %, mujoco {:.2} % of {weight:.1} N",
        hn.iter()
            .zip(&hm)
            .map(|(a, b)| 1e3 * (a - b))
            .collect::<Vec<_>>(),
        100.0 * fn_ / weight,
        100.0 * fm / weight
    );
    for r in 0..hn.len() {
        assert!(
            (hn[r] - hm[r]).abs() < 2e-3,
            "{label}: robot {r} rests at {} (native) vs {} (MuJoCo)",
            hn[r],
            hm[r]
        );
    }
    for (what, f) in [("native", fn_), ("mujoco", fm)] {
        assert_carries(format_args!("{label} {what}: feet"), f, weight);
    }
}

#[test]
fn go1_rests_at_the_same_height_on_both_backends() {
    let scene = standing_robot("go1");
    compare_rest(&scene, &["go1"], 4.0);
}

#[test]
fn cojump_stacks_rest_at_the_same_heights_on_both_backends() {
    for (l, j) in [("aliengo", "go1"), ("js01", "go2")] {
        let scene = stack(l, j, 0.0);
        assert_eq!((LAUNCHER, JUMPER), (0, 1));
        compare_rest(&scene, &[l, j], 6.0);
    }
}

#[test]
fn gravity_set_at_run_time_is_used() {
    let mut scene = standing_robot("go1");
    scene.statics.clear();
    let mut mj = MujocoBackend::new(&scene).unwrap();
    mj.set_gravity(Vec3::new(0.0, 0.0, -1.62));
    for _ in 0..200 {
        mj.step(DT).unwrap();
    }
    let dz = scene.robots[0].q[2] - mj.q(0)[2];
    assert!(
        (dz - 0.5 * 1.62).abs() < 0.02,
        "fell {dz} m in 1 s at lunar gravity"
    );
}
