//! Free boxes and the scenes the contact tests drop them into, and PD controllers that hold
//! robots in their stance.

use cojump_core::actuator::PdController;
use cojump_core::backend::{Friction, PhysicsBackend, RobotPair, Scene};
use cojump_core::model::{box_inertia, ModelBuilder, RootKind, Shape};
use cojump_core::scenes::{default_stance, hold_gains};
use cojump_core::spatial::{Inertia, Se3, Vec3};
use cojump_core::{Force, LegMap, Model};

/// A free-floating box of `mass` kg and full size `size`.
pub fn box_model(mass: f64, size: Vec3) -> Model {
    let mut b = ModelBuilder::new(
        "box",
        RootKind::FreeFlyer,
        "box",
        Inertia::new(mass, Vec3::zeros(), box_inertia(mass, size)),
    );
    b.add_geometry(
        "box",
        "box",
        1,
        Se3::IDENTITY,
        Shape::Box {
            half_extents: size * 0.5,
        },
    )
    .unwrap();
    b.build().unwrap()
}

/// A free body's configuration: upright at height `z` above the origin.
pub fn box_q(z: f64) -> Vec<f64> {
    vec![0.0, 0.0, z, 0.0, 0.0, 0.0, 1.0]
}

/// Sets the static and dynamic friction of every static and every robot of `scene`.
pub fn with_friction(scene: &mut Scene, mu_static: f64, mu_dynamic: f64) {
    let f = Friction {
        static_mu: mu_static,
        dynamic_mu: mu_dynamic,
    };
    for s in &mut scene.statics {
        s.friction = f;
    }
    for r in &mut scene.robots {
        r.params.friction = f;
    }
}

/// One 2 kg, 20 cm box (robot `"box"`) at height `z` over the ground, default friction.
pub fn box_on_ground(z: f64) -> Scene {
    let mut s = Scene::with_ground();
    s.add_robot("box", box_model(2.0, Vec3::new(0.2, 0.2, 0.2)), box_q(z));
    s
}

/// [`box_on_ground`] with friction `mu` (static and dynamic) everywhere.
pub fn box_scene(z: f64, mu: f64) -> Scene {
    let mut s = box_on_ground(z);
    with_friction(&mut s, mu, mu);
    s
}

/// PD controllers holding each robot `r` of `sim` in the stance of `names[r]` with its hold
/// gains (targets in model `v` order: the stance itself, not the sagged current pose).
pub fn stance_pds(sim: &dyn PhysicsBackend, names: &[&str]) -> Vec<PdController> {
    (0..sim.num_robots())
        .map(|r| {
            let m = sim.model(r);
            let (kp, kd) = hold_gains(names[r]);
            let map = LegMap::new(m).expect("leg map");
            let stance = default_stance(names[r]);
            let mut target = vec![0.0; 12];
            for s in 0..12 {
                target[map.idx_v[s] - 6] = stance[s];
            }
            PdController::new(m, kp, kd, &target).expect("pd")
        })
        .collect()
}

/// One step of `dt` with robot `r` driven by `pds[r]` (`tau`: a 12-long scratch buffer).
pub fn pd_step<B: PhysicsBackend + ?Sized>(
    sim: &mut B,
    pds: &[PdController],
    tau: &mut [f64],
    dt: f64,
) {
    for (r, pd) in pds.iter().enumerate() {
        pd.torques(sim.q(r), sim.v(r), tau);
        sim.set_joint_torques(r, tau).expect("torques");
    }
    sim.step(dt).expect("step");
}

/// Three 3 kg boxes (30 × 30 × 20 cm) stacked on the ground, each resting on the one below
/// (robot pairs 1–0 and 2–1).
pub fn box_tower() -> Scene {
    let mut scene = Scene::with_ground();
    let size = Vec3::new(0.3, 0.3, 0.2);
    for k in 0..3 {
        scene.add_robot(
            &format!("box{k}"),
            box_model(3.0, size),
            box_q(0.1 + 0.2 * k as f64),
        );
    }
    for (a, b) in [(1, 0), (2, 1)] {
        scene.robot_pairs.push(RobotPair {
            a,
            b,
            b_links: vec![],
        });
    }
    scene
}

/// Asserts that `what` (the feet, one robot's feet, …) carry `f` N, within 2 % of `weight` N.
pub fn assert_carries(what: impl std::fmt::Display, f: f64, weight: f64) {
    assert!(
        (f - weight).abs() < 0.02 * weight,
        "{what} carry {f} N of {weight} N"
    );
}

/// Steps `sim` (a world built from [`box_tower`]) `steps` times by `dt`: how far each box's
/// base moved from where it started, m.
pub fn box_tower_drift<B: PhysicsBackend + ?Sized>(sim: &mut B, steps: usize, dt: f64) -> [f64; 3] {
    let q0: Vec<Vec<f64>> = (0..3).map(|r| sim.q(r).to_vec()).collect();
    for _ in 0..steps {
        sim.step(dt).unwrap();
    }
    core::array::from_fn(|r| {
        let q = sim.q(r);
        ((q[0] - q0[r][0]).powi(2) + (q[1] - q0[r][1]).powi(2) + (q[2] - q0[r][2]).powi(2)).sqrt()
    })
}

/// Joint torques (model `v` order, base excluded) that drive every calf of `m` at full effort
/// towards its upper limit.
pub fn calf_limit_torques(m: &Model) -> Vec<f64> {
    let mut tau = vec![0.0; 12];
    for j in m.joints.iter().skip(2) {
        if j.name.contains("calf") {
            tau[j.idx_v - 6] = j.limits.effort;
        }
    }
    tau
}

/// Steps `sim` once by `dt`, then checks that a NaN in `q[1]` of robot 0 (`name`) is refused
/// with an error naming the robot and the entry; returns the state before the refusal.
pub fn refuses_nan_q<B: PhysicsBackend + ?Sized>(
    sim: &mut B,
    name: &str,
    dt: f64,
) -> (Vec<f64>, Vec<f64>) {
    sim.step(dt).unwrap();
    let (q, v) = (sim.q(0).to_vec(), sim.v(0).to_vec());
    let mut bad = q.clone();
    bad[1] = f64::NAN;
    let e = sim.set_state(0, &bad, &v).unwrap_err().to_string();
    assert!(
        e.contains(&format!("\"{name}\"")) && e.contains("q[1]"),
        "{e}"
    );
    (q, v)
}

/// Checks that an infinite base wrench on robot 0 of `sim` is refused as such.
pub fn refuses_infinite_wrench<B: PhysicsBackend + ?Sized>(sim: &mut B) {
    let e = sim
        .set_base_wrench(
            0,
            &Force::new(Vec3::new(0.0, f64::INFINITY, 0.0), Vec3::zeros()),
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("base wrench"), "{e}");
}

/// Gives robot 0 of `sim` (a free box at rest) the forward speed `v0` where it stands and
/// steps it by `dt` until it stops (|v_x| ≤ 1e-4, at most 5 s): the distance slid along x.
pub fn slide_distance<B: PhysicsBackend + ?Sized>(sim: &mut B, v0: f64, dt: f64) -> f64 {
    let q = sim.q(0).to_vec();
    let mut v = vec![0.0; 6];
    v[0] = v0;
    sim.set_state(0, &q, &v).unwrap();
    let mut t = 0.0;
    while sim.v(0)[0].abs() > 1e-4 && t < 5.0 {
        sim.step(dt).unwrap();
        t += dt;
    }
    sim.q(0)[0] - q[0]
}

/// Checks that a NaN joint torque of robot 0 of `sim` (`name`) is refused with an error
/// naming the robot and the entry.
pub fn refuses_nan_tau<B: PhysicsBackend + ?Sized>(sim: &mut B, name: &str) {
    let mut tau = vec![0.0; 12];
    tau[4] = f64::NAN;
    let e = sim.set_joint_torques(0, &tau).unwrap_err().to_string();
    assert!(
        e.contains(&format!("\"{name}\"")) && e.contains("tau[4]"),
        "{e}"
    );
}
