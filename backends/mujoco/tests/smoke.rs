//! The MuJoCo backend on its own: every robot loads, a box rests with its weight on the
//! ground (force signs and roles), torques and wrenches act, bad input is refused.
#![cfg(feature = "ffi")]

use cojump_core::backend::{PhysicsBackend, Scene};
use cojump_core::model::{ModelBuilder, RootKind, Shape};
use cojump_core::spatial::{Inertia, Se3, Vec3};
use cojump_core::Force;
use cojump_mujoco::MujocoBackend;
use cojump_testkit::bodies::{
    assert_carries, box_on_ground, refuses_infinite_wrench, refuses_nan_q, refuses_nan_tau,
};
use cojump_testkit::robot;
use cojump_testkit::robots::{stack, standing_robot};

const DT: f64 = 0.005;
const G: f64 = 9.81;

#[test]
fn every_robot_and_stack_loads() {
    for name in ["go1", "go2", "aliengo", "js01"] {
        let sim =
            MujocoBackend::new(&standing_robot(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(sim.q(0).len(), sim.model(0).nq);
    }
    for (l, j) in [("aliengo", "go1"), ("js01", "go2")] {
        let scene = stack(l, j, 0.0);
        let sim = MujocoBackend::new(&scene).unwrap_or_else(|e| panic!("{l}/{j}: {e}"));
        assert_eq!(sim.num_robots(), 2);
        assert_eq!(
            sim.q(1),
            &scene.robots[1].q[..],
            "state round-trips exactly"
        );
    }
}

#[test]
fn box_rests_with_its_weight_upward_on_it() {
    let mut sim = MujocoBackend::new(&box_on_ground(0.1)).unwrap();
    for _ in 0..400 {
        sim.step(DT).unwrap();
    }
    let f = sim.contacts(0).total();
    assert!(
        (f.z - 2.0 * G).abs() < 0.01 * 2.0 * G,
        "contact force {f:?}"
    );
    assert!(f.x.abs() < 1e-6 && f.y.abs() < 1e-6);
    assert_eq!(sim.contacts(0).base, f, "the box is the base");
    let z = sim.q(0)[2];
    assert!((z - 0.1).abs() < 1e-3, "rests at {z}");
    assert!((sim.time() - 2.0).abs() < 1e-9);
}

#[test]
fn base_wrench_and_torques_act_in_the_project_convention() {
    // No gravity, no ground: a pure force along world x accelerates the box at F / m, a
    // torque about z spins it at τ / I, whatever the base orientation.
    let mut scene = box_on_ground(1.0);
    scene.statics.clear();
    scene.gravity = Vec3::zeros();
    let rot = cojump_core::spatial::exp3(&Vec3::new(0.0, 0.0, 0.7));
    scene.robots[0].q[3..7].copy_from_slice(&cojump_core::spatial::matrix_to_quaternion_xyzw(&rot));
    let mut sim = MujocoBackend::new(&scene).unwrap();
    sim.set_base_wrench(0, &Force::new(Vec3::new(4.0, 0.0, 0.0), Vec3::zeros()))
        .unwrap();
    let mut a = vec![0.0; 6];
    sim.forward_acceleration(0, &mut a).unwrap();
    // Base-frame linear acceleration: Rᵀ (2, 0, 0).
    let want = rot.transpose() * Vec3::new(2.0, 0.0, 0.0);
    for k in 0..3 {
        assert!((a[k] - want[k]).abs() < 1e-9, "{a:?} vs {want:?}");
    }
    for _ in 0..200 {
        sim.step(DT).unwrap();
    }
    let x = sim.q(0)[0];
    assert!((x - 0.5 * 2.0 * 1.0).abs() < 0.02, "x after 1 s: {x}");
    let v_world = rot * Vec3::new(sim.v(0)[0], sim.v(0)[1], sim.v(0)[2]);
    assert!((v_world.x - 2.0).abs() < 1e-9, "v {v_world:?}");
}

#[test]
fn bad_input_is_refused_and_leaves_the_state() {
    let mut sim = MujocoBackend::new(&box_on_ground(0.1)).unwrap();
    let (q, v) = refuses_nan_q(&mut sim, "box", DT);
    refuses_infinite_wrench(&mut sim);
    assert!(sim.step(-1.0).is_err() && sim.step(f64::NAN).is_err());
    assert!(sim.set_state(3, &q, &v).is_err());
    assert_eq!(sim.q(0), &q[..]);
    assert_eq!(sim.v(0), &v[..]);
    let mut go1 = MujocoBackend::new(&standing_robot("go1")).unwrap();
    refuses_nan_tau(&mut go1, "go1");
    assert!(go1.set_joint_torques(0, &[0.0; 3]).is_err());
    let p = cojump_core::backend::DynamicsParams {
        added_base_mass: -1e3,
        ..Default::default()
    };
    assert!(go1.set_dynamics_params(0, &p).is_err());
}

#[test]
fn a_scene_mujoco_rejects_is_a_scene_error() {
    // A body whose inertia MuJoCo refuses (a point mass with no rotational inertia on a
    // moving body) passes core's checks but not MuJoCo's compiler.
    let mut b = ModelBuilder::new(
        "point",
        RootKind::FreeFlyer,
        "point",
        Inertia::new(1.0, Vec3::zeros(), cojump_core::spatial::Mat3::zeros()),
    );
    b.add_geometry(
        "s",
        "point",
        1,
        Se3::IDENTITY,
        Shape::Sphere { radius: 0.1 },
    )
    .unwrap();
    let mut s = Scene::with_ground();
    s.add_robot(
        "point",
        b.build().unwrap(),
        vec![0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
    );
    match MujocoBackend::new(&s) {
        Err(cojump_core::backend::BackendError::Scene(msg)) => {
            assert!(msg.contains("MuJoCo rejected"), "{msg}")
        }
        Err(e) => panic!("wrong error {e}"),
        Ok(_) => panic!("MuJoCo accepted a massless-inertia body"),
    }
}

#[test]
fn dynamics_params_change_the_load_on_the_feet() {
    let scene = standing_robot("go1");
    let mut sim = MujocoBackend::new(&scene).unwrap();
    let p = cojump_core::backend::DynamicsParams {
        added_base_mass: 2.0,
        com_offset: Vec3::new(0.02, 0.0, 0.0),
        ..Default::default()
    };
    sim.set_dynamics_params(0, &p).unwrap();
    assert!((sim.model(0).mass() - (robot("go1").mass() + 2.0)).abs() < 1e-12);
    let pd =
        cojump_core::actuator::PdController::new(sim.model(0), 40.0, 1.2, &scene.robots[0].q[7..])
            .unwrap();
    let mut tau = vec![0.0; 12];
    let mut fz = 0.0;
    for i in 0..600 {
        pd.torques(sim.q(0), sim.v(0), &mut tau);
        sim.set_joint_torques(0, &tau).unwrap();
        sim.step(DT).unwrap();
        if i >= 400 {
            fz += sim.contacts(0).feet.iter().map(|f| f.z).sum::<f64>() / 200.0;
        }
    }
    let w = sim.model(0).mass() * G;
    assert_carries("feet", fz, w);
}

#[test]
fn a_diverging_step_is_an_error_and_leaves_the_state() {
    let mut sim = MujocoBackend::new(&standing_robot("go1")).unwrap();
    for _ in 0..10 {
        sim.step(DT).unwrap();
    }
    let (q, v, t) = (sim.q(0).to_vec(), sim.v(0).to_vec(), sim.time());
    // Finite torques, but far beyond what the dynamics can integrate.
    sim.set_joint_torques(0, &[1e300; 12]).unwrap();
    let e = sim.step(DT).unwrap_err();
    assert!(
        matches!(e, cojump_core::backend::BackendError::NonFinite { .. }),
        "{e}"
    );
    assert_eq!(sim.q(0), &q[..]);
    assert_eq!(sim.v(0), &v[..]);
    assert_eq!(sim.time(), t);
    // Sane torques step again from there.
    sim.set_joint_torques(0, &[0.0; 12]).unwrap();
    sim.step(DT).unwrap();
}

#[test]
fn a_long_step_runs_substeps_and_averages_the_contact_forces() {
    let mut sim = MujocoBackend::new(&box_on_ground(0.1)).unwrap();
    for _ in 0..100 {
        sim.step(0.02).unwrap();
    }
    assert!((sim.time() - 2.0).abs() < 1e-9, "time {}", sim.time());
    let f = sim.contacts(0).total();
    assert!(
        (f.z - 2.0 * G).abs() < 0.01 * 2.0 * G,
        "contact force {f:?}"
    );
    // The points of the last substep: the 4 corners.
    assert_eq!(sim.contacts(0).points, 4);
}

#[test]
fn friction_set_at_run_time_gives_the_coulomb_stopping_distance() {
    for mu_box in [0.2, 0.6] {
        let mut sim = MujocoBackend::new(&box_on_ground(0.1)).unwrap();
        sim.set_dynamics_params(
            0,
            &cojump_core::backend::DynamicsParams {
                friction: cojump_core::backend::Friction {
                    static_mu: mu_box,
                    dynamic_mu: mu_box,
                },
                ..Default::default()
            },
        )
        .unwrap();
        for _ in 0..20 {
            sim.step(DT).unwrap();
        }
        let q = sim.q(0).to_vec();
        let v0 = 2.0;
        sim.set_state(0, &q, &[v0, 0.0, 0.0, 0.0, 0.0, 0.0])
            .unwrap();
        let mut t = 0.0;
        while sim.v(0)[0].abs() > 1e-4 && t < 5.0 {
            sim.step(DT).unwrap();
            t += DT;
        }
        // The ground keeps the default static coefficient 0.8; pairs take the mean.
        let mu = 0.5 * (mu_box + 0.8);
        let want = v0 * v0 / (2.0 * mu * G);
        let d = sim.q(0)[0] - q[0];
        assert!(
            (d - want).abs() < 0.03 * want,
            "μ {mu}: stopped after {d} m, Coulomb says {want}"
        );
    }
}
