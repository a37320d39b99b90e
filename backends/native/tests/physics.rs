//! The native backend against the laws of contact mechanics: resting, sliding, inclines,
//! drops, stacks, standing robots, the Co-jump stack, joint limits, the per-point contact
//! forces, and bad input.

use cojump_core::backend::PhysicsBackend;
use cojump_core::energy::{kinetic_energy, potential_energy};
use cojump_core::scenes::{cojump_stack, default_stance, JUMPER, LAUNCHER};
use cojump_core::spatial::Vec3;
use cojump_core::Data;
use cojump_native::NativeBackend;
use cojump_testkit::bodies::{
    assert_carries, box_scene, box_tower, box_tower_drift, calf_limit_torques, pd_step,
    refuses_infinite_wrench, refuses_nan_q, refuses_nan_tau, slide_distance, stance_pds,
    with_friction,
};
use cojump_testkit::robot;
use cojump_testkit::robots::{stack, standing_robot};

const DT: f64 = 0.005;
const G: f64 = 9.81;

#[test]
fn box_at_rest_carries_its_weight_and_does_not_drift() {
    let mut sim = NativeBackend::new(&box_scene(0.1, 0.8)).unwrap();
    let q0 = sim.q(0).to_vec();
    for i in 0..2000 {
        sim.step(DT).unwrap();
        if i > 10 {
            let fz = sim.contacts(0).total().z;
            assert!(
                (fz - 2.0 * G).abs() < 0.01 * 2.0 * G,
                "step {i}: normal force {fz} vs mg {}",
                2.0 * G
            );
        }
    }
    let q = sim.q(0);
    let drift = ((q[0] - q0[0]).powi(2) + (q[1] - q0[1]).powi(2) + (q[2] - q0[2]).powi(2)).sqrt();
    assert!(drift < 1e-3, "drift {drift} m in 10 s");
    assert_eq!(sim.contacts(0).points, 4, "a box face rests on 4 points");
}

#[test]
fn sliding_box_stops_after_v0_squared_over_2_mu_g() {
    for (mu, v0) in [(0.5, 2.0), (0.3, 1.5), (0.8, 3.0)] {
        let mut sim = NativeBackend::new(&box_scene(0.1, mu)).unwrap();
        for _ in 0..20 {
            sim.step(DT).unwrap();
        }
        let d = slide_distance(&mut sim, v0, DT);
        let want = v0 * v0 / (2.0 * mu * G);
        assert!(
            (d - want).abs() < 0.03 * want,
            "μ {mu}, v0 {v0}: stopped after {d} m, law says {want}"
        );
        assert!(
            sim.q(0)[2] > 0.095 && sim.q(0)[2] < 0.105,
            "stays on the ground: z {}",
            sim.q(0)[2]
        );
    }
}

/// Gravity tilted by θ about y is the same physics as a plane inclined by θ.
fn incline(theta: f64, mu_static: f64, mu_dynamic: f64) -> (f64, f64) {
    let mut scene = box_scene(0.1, mu_static);
    with_friction(&mut scene, mu_static, mu_dynamic);
    scene.gravity = Vec3::new(G * theta.sin(), 0.0, -G * theta.cos());
    let mut sim = NativeBackend::new(&scene).unwrap();
    sim.step(DT).unwrap();
    let x0 = sim.q(0)[0];
    let (mut t, mut v_half) = (0.0, 0.0);
    while t < 2.0 - 1e-9 {
        sim.step(DT).unwrap();
        t += DT;
        if (t - 1.0).abs() < 1e-9 {
            v_half = sim.v(0)[0];
        }
    }
    // Acceleration from the velocity gain over the second second (base frame = world here,
    // the box does not rotate).
    let accel = sim.v(0)[0] - v_half;
    (sim.q(0)[0] - x0, accel)
}

#[test]
fn incline_sticks_below_the_friction_angle_and_slides_above() {
    for deg in [10.0f64, 20.0, 25.0] {
        let (dx, _) = incline(deg.to_radians(), 0.5, 0.5);
        assert!(dx.abs() < 1e-3, "θ {deg}°, tan θ < μ: moved {dx} m");
    }
    // Static friction holds where only the dynamic coefficient would not.
    let (dx, _) = incline(30f64.to_radians(), 0.8, 0.5);
    assert!(dx.abs() < 1e-3, "θ 30°, μs 0.8: moved {dx} m");
    for deg in [35.0f64, 45.0] {
        let th = deg.to_radians();
        let (_, a) = incline(th, 0.5, 0.5);
        let want = G * (th.sin() - 0.5 * th.cos());
        assert!(
            (a - want).abs() < 0.03 * want,
            "θ {deg}°: accel {a} vs {want}"
        );
    }
}

fn energy(sim: &NativeBackend, data: &mut Data) -> f64 {
    let m = sim.model(0);
    kinetic_energy(m, data, sim.q(0), sim.v(0)).unwrap()
        + potential_energy(m, data, sim.q(0)).unwrap()
}

#[test]
fn dropped_box_never_gains_energy_and_rests_shallow() {
    let mut scene = box_scene(0.6, 0.8);
    // Tumbling drop: start tilted so edges and corners hit first.
    let tilt = cojump_core::spatial::matrix_to_quaternion_xyzw(&cojump_core::spatial::exp3(
        &Vec3::new(0.3, 0.2, 0.0),
    ));
    scene.robots[0].q[3..7].copy_from_slice(&tilt);
    let mut sim = NativeBackend::new(&scene).unwrap();
    let mut data = Data::new(sim.model(0));
    let mut e_prev = energy(&sim, &mut data);
    for i in 0..1000 {
        sim.step(DT).unwrap();
        let e = energy(&sim, &mut data);
        assert!(
            e <= e_prev + 1e-6 * e_prev.abs().max(1.0),
            "step {i}: energy rose {e_prev} → {e}"
        );
        e_prev = e;
    }
    let z = sim.q(0)[2];
    assert!(z > 0.1 - 2e-3, "rests at z {z}: penetration {} m", 0.1 - z);
    assert!(
        sim.v(0).iter().all(|v| v.abs() < 1e-3),
        "at rest: {:?}",
        sim.v(0)
    );
}

#[test]
fn three_stacked_boxes_stay_put() {
    let mut sim = NativeBackend::new(&box_tower()).unwrap();
    for (r, d) in box_tower_drift(&mut sim, 2000, DT).into_iter().enumerate() {
        assert!(d < 2e-3, "box {r} moved {d} m in 10 s");
    }
    let f0 = sim.contacts(0).total().z;
    // The bottom box's net vertical contact force is its own weight (ground pushes 3 m g up,
    // the box above pushes 2 m g down).
    assert!(
        (f0 - 3.0 * G).abs() < 0.02 * 3.0 * G,
        "bottom box net contact force {f0}"
    );
}

/// Runs `sim` for `seconds` with every robot PD-holding its stance.
fn hold(
    sim: &mut NativeBackend,
    names: &[&str],
    seconds: f64,
    mut each: impl FnMut(&NativeBackend, usize),
) {
    let pds = stance_pds(&*sim, names);
    let steps = (seconds / DT).round() as usize;
    let mut tau = vec![0.0; 12];
    for i in 0..steps {
        pd_step(sim, &pds, &mut tau, DT);
        each(sim, i);
    }
}

#[test]
fn go1_holds_its_standing_height() {
    let mut sim = NativeBackend::new(&standing_robot("go1")).unwrap();
    let mut settled = None;
    hold(&mut sim, &["go1"], 11.0, |s, i| {
        let z = s.q(0)[2];
        if i == 200 {
            settled = Some(z);
        }
        if let Some(z0) = settled {
            assert!(
                (z - z0).abs() < 0.01,
                "step {i}: height {z} vs settled {z0}"
            );
        }
    });
    let fz: f64 = sim.contacts(0).feet.iter().map(|f| f.z).sum();
    let w = sim.model(0).mass() * G;
    assert_carries("feet", fz, w);
}

#[test]
fn jumpers_stand_on_launcher_boards() {
    for (l, j) in [
        ("aliengo", "go1"),
        ("js01", "go2"),
        ("aliengo", "go2"),
        ("js01", "go1"),
    ] {
        let scene = stack(l, j, 0.0);
        let mut sim = NativeBackend::new(&scene).unwrap();
        let offset0 = [
            sim.q(JUMPER)[0] - sim.q(LAUNCHER)[0],
            sim.q(JUMPER)[1] - sim.q(LAUNCHER)[1],
        ];
        // Settle 5 s (the PD launcher sags under the load and rocks on its lightly damped
        // pitch mode — a tall stack on PD legs; Js01–Go2 rocks ±2 cm at 0.2 Hz, decaying),
        // then neither robot may wander more than 3 cm for 5 s, and all feet keep their load.
        hold(&mut sim, &[l, j], 5.0, |_, _| {});
        let settled: Vec<Vec<f64>> = (0..2).map(|r| sim.q(r)[0..3].to_vec()).collect();
        let mut wander = 0.0f64;
        hold(&mut sim, &[l, j], 5.0, |s, _| {
            for r in 0..2 {
                let d: f64 = (0..3)
                    .map(|k| (s.q(r)[k] - settled[r][k]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                wander = wander.max(d);
            }
        });
        assert!(wander < 3e-2, "{l}/{j}: wandered {wander} m after settling");
        let weight = (sim.model(LAUNCHER).mass() + sim.model(JUMPER).mass()) * G;
        let feet: f64 = sim.contacts(LAUNCHER).feet.iter().map(|f| f.z).sum();
        assert!(
            (feet - weight).abs() < 0.02 * weight,
            "{l}/{j}: launcher feet carry {feet} N of {weight} N; launcher {:?}; jumper {:?}",
            sim.contacts(LAUNCHER),
            sim.contacts(JUMPER)
        );
        let offset = [
            sim.q(JUMPER)[0] - sim.q(LAUNCHER)[0],
            sim.q(JUMPER)[1] - sim.q(LAUNCHER)[1],
        ];
        let slide = ((offset[0] - offset0[0]).powi(2) + (offset[1] - offset0[1]).powi(2)).sqrt();
        // Includes the launcher's pitch sway at the jumper's height; the board is 0.8 × 0.6 m.
        assert!(
            slide < 0.05,
            "{l}/{j}: jumper moved {slide} m relative to the launcher"
        );
        let jumper_feet: f64 = sim.contacts(JUMPER).feet.iter().map(|f| f.z).sum();
        let wj = sim.model(JUMPER).mass() * G;
        assert_carries(format_args!("{l}/{j}: jumper feet"), jumper_feet, wj);
    }
}

#[test]
fn jumper_dropped_onto_the_board_settles() {
    let scene = stack("aliengo", "go1", 0.2);
    let mut sim = NativeBackend::new(&scene).unwrap();
    hold(&mut sim, &["aliengo", "go1"], 3.0, |s, i| {
        for r in 0..2 {
            assert!(
                s.q(r).iter().chain(s.v(r)).all(|x| x.is_finite()),
                "step {i}: non-finite state"
            );
        }
    });
    let v: f64 = sim.v(JUMPER).iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!(v < 0.05, "jumper still moving: |v| {v}");
    assert!(
        sim.contacts(JUMPER).feet.iter().all(|f| f.z > 1.0),
        "all four jumper feet on the board"
    );
}

#[test]
fn joint_limits_hold_against_large_torques() {
    // Go1 floating without gravity; its calves are driven hard into their upper limit.
    let mut scene = standing_robot("go1");
    scene.gravity = Vec3::zeros();
    scene.robots[0].q[2] += 1.0;
    let mut sim = NativeBackend::new(&scene).unwrap();
    let m = sim.model(0).clone();
    let tau = calf_limit_torques(&m);
    sim.set_joint_torques(0, &tau).unwrap();
    for _ in 0..400 {
        sim.step(DT).unwrap();
        for j in m.joints.iter().skip(2) {
            let q = sim.q(0)[j.idx_q];
            assert!(
                q <= j.limits.upper + 0.01 && q >= j.limits.lower - 0.01,
                "{}: {q} outside [{}, {}]",
                j.name,
                j.limits.lower,
                j.limits.upper
            );
        }
    }
    let calf = m.joint_id("FL_calf_joint").unwrap();
    assert!(
        (sim.q(0)[m.joints[calf].idx_q] - m.joints[calf].limits.upper).abs() < 0.01,
        "calf rests at its limit"
    );
}

#[test]
fn non_finite_inputs_are_refused_and_leave_the_state() {
    let mut sim = NativeBackend::new(&box_scene(0.1, 0.8)).unwrap();
    let (q, v) = refuses_nan_q(&mut sim, "box", DT);
    refuses_infinite_wrench(&mut sim);
    assert_eq!(sim.q(0), &q[..]);
    assert_eq!(sim.v(0), &v[..]);
    let mut go1 = NativeBackend::new(&standing_robot("go1")).unwrap();
    refuses_nan_tau(&mut go1, "go1");
}

#[test]
fn deep_initial_penetration_resolves_without_explosion() {
    // Box starting 6 cm into the ground.
    let mut sim = NativeBackend::new(&box_scene(0.04, 0.8)).unwrap();
    let cap = sim.settings().max_correction_velocity;
    for _ in 0..400 {
        sim.step(DT).unwrap();
        let vz = sim.v(0)[2];
        assert!(vz < cap + 0.05, "pop-out velocity {vz} above the cap {cap}");
    }
    assert!(
        (sim.q(0)[2] - 0.1).abs() < 2e-3,
        "resolved to z {}",
        sim.q(0)[2]
    );
}

#[test]
fn contact_points_sum_to_the_reports_and_hold_the_stack() {
    // `last_contact_forces`: the per-point forces the replay draws add up to the per-robot
    // reports, sit where the robots touch, and carry the stack's weight.
    let (l, j) = (robot("aliengo"), robot("go1"));
    let mass = l.mass() + j.mass();
    let scene = cojump_stack(
        l,
        &default_stance("aliengo"),
        j,
        &default_stance("go1"),
        0.0,
    )
    .unwrap();
    let mut b = NativeBackend::new(&scene).unwrap();
    assert!(b.last_contact_forces().is_empty(), "no step yet");
    hold(&mut b, &["aliengo", "go1"], 2.0, |_, _| {});
    let points = b.last_contact_forces();
    let mut sums = [Vec3::zeros(); 2];
    let mut ground = Vec3::zeros();
    for p in &points {
        sums[p.robot] += p.force;
        // Speculative contacts (a gap that may close) carry no force; where they sit is free.
        let loaded = p.force.norm() > 1.0;
        if let Some(o) = p.other_robot {
            sums[o] -= p.force;
            assert_eq!(
                (p.robot, o),
                (JUMPER, LAUNCHER),
                "the pair the scene allows"
            );
            assert!(
                !loaded || p.position.z > 0.3,
                "jumper–launcher contacts are on the board: {p:?}"
            );
        } else {
            ground += p.force;
            assert!(
                !loaded || p.position.z.abs() < 0.01,
                "ground contacts at z≈0: {p:?}"
            );
        }
    }
    for r in [LAUNCHER, JUMPER] {
        let report = b.contacts(r).total();
        assert!(
            (sums[r] - report).norm() < 1e-9 * (1.0 + report.norm()),
            "robot {r}: points {:?} vs report {:?}",
            sums[r],
            report
        );
    }
    // Standing on PD legs: the ground carries the weight of both robots (within the rocking).
    let weight = mass * G;
    assert!(
        (ground.z - weight).abs() < 0.05 * weight,
        "ground {ground:?} vs weight {weight}"
    );
    assert!(points.iter().any(|p| p.other_robot.is_some()));
}
