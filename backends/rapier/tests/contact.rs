//! rapier's contact and friction as the backend maps them, against the laws of Coulomb
//! contact on single boxes: rest, stacking, sliding to a stop, inclines.
//!
//! Sticking friction is exact. Sliding friction is not: rapier's per-point Coulomb friction
//! (the model of every multibody contact, and the one the backend selects for plain bodies
//! so that per-point friction is reported) caps each point's friction impulse at μ times the
//! normal impulse of the solve it runs in, and a sliding box then feels 0.936 μ N (measured,
//! independent of substeps and contact stiffness; rapier's `Simplified` model gets within
//! 0.3 % but reports no per-point friction). The sliding laws are asserted within 8 %.

use cojump_core::backend::PhysicsBackend;
use cojump_core::spatial::{Se3, Vec3};
use cojump_rapier::RapierBackend;
// `box_scene(z, mu)`: one 2 kg, 20 cm box on the ground, friction `mu` everywhere (rapier
// uses one coefficient, the static one).
use cojump_testkit::bodies::{box_scene, box_tower, box_tower_drift, slide_distance};

const DT: f64 = 0.005;
const G: f64 = 9.81;

#[test]
fn box_at_rest_carries_its_weight_on_four_points() {
    let mut sim = RapierBackend::new(&box_scene(0.1, 0.8)).unwrap();
    for _ in 0..400 {
        sim.step(DT).unwrap();
    }
    let c = sim.contacts(0);
    let f = c.total();
    let z = sim.q(0)[2];
    println!(
        "box at rest: contact force {:?} N (m g = {}), {} points, penetration {:.2e} m",
        f.as_slice(),
        2.0 * G,
        c.points,
        0.1 - z
    );
    assert!(
        (f.z - 2.0 * G).abs() < 0.01 * 2.0 * G,
        "normal force {}",
        f.z
    );
    assert!(
        f.x.abs() < 1e-6 && f.y.abs() < 1e-6,
        "no friction at rest: {f:?}"
    );
    assert_eq!(c.points, 4, "a box face rests on 4 points");
    assert!((0.1 - z).abs() < 1e-3, "rests at z {z}");
}

#[test]
fn sliding_box_stops_after_v0_squared_over_2_mu_g() {
    for (mu, v0) in [(0.5, 2.0), (0.3, 1.5)] {
        let mut sim = RapierBackend::new(&box_scene(0.1, mu)).unwrap();
        for _ in 0..40 {
            sim.step(DT).unwrap();
        }
        let d = slide_distance(&mut sim, v0, DT);
        let want = v0 * v0 / (2.0 * mu * G);
        println!("μ {mu}, v0 {v0}: slid {d:.4} m, law {want:.4} m");
        assert!(
            (d - want).abs() < 0.08 * want,
            "μ {mu}, v0 {v0}: stopped after {d} m, law says {want}"
        );
    }
}

/// Gravity tilted by θ about y: a box on a plane inclined by θ. Returns (displacement over
/// 2 s, acceleration over the second second, contact force at the end).
fn incline(theta: f64, mu: f64) -> (f64, f64, Vec3) {
    let mut scene = box_scene(0.1, mu);
    scene.gravity = Vec3::new(G * theta.sin(), 0.0, -G * theta.cos());
    let mut sim = RapierBackend::new(&scene).unwrap();
    sim.step(DT).unwrap();
    let x0 = sim.q(0)[0];
    let mut v_half = 0.0;
    for n in 1..=400 {
        sim.step(DT).unwrap();
        if n == 200 {
            v_half = sim.v(0)[0];
        }
    }
    (
        sim.q(0)[0] - x0,
        sim.v(0)[0] - v_half,
        sim.contacts(0).total(),
    )
}

#[test]
fn incline_sticks_below_the_friction_angle_and_slides_above() {
    for deg in [10.0f64, 20.0] {
        let th = deg.to_radians();
        let (dx, _, f) = incline(th, 0.5);
        // Sticking: the contact force cancels gravity, friction included.
        let w = Vec3::new(-G * th.sin(), 0.0, G * th.cos()) * 2.0;
        println!(
            "θ {deg}°: moved {dx:.2e} m, contact force {:?} vs {:?}",
            f.as_slice(),
            w.as_slice()
        );
        assert!(dx.abs() < 2e-3, "θ {deg}°, tan θ < μ: moved {dx} m");
        assert!(
            (f - w).norm() < 0.02 * 2.0 * G,
            "contact force {f:?} vs −m g {w:?}"
        );
    }
    for deg in [35.0f64, 45.0] {
        let th = deg.to_radians();
        let (_, a, f) = incline(th, 0.5);
        let want = G * (th.sin() - 0.5 * th.cos());
        println!(
            "θ {deg}°: accel {a:.4} vs law {want:.4}; reported friction / normal {:.4}",
            -f.x / f.z
        );
        // Effective sliding coefficient from the measured acceleration.
        let mu_eff = (th.sin() - a / G) / th.cos();
        assert!(
            (mu_eff - 0.5).abs() < 0.08 * 0.5,
            "θ {deg}°: accel {a} vs {want}: sliding μ {mu_eff}"
        );
        assert!(
            ((-f.x / f.z) - mu_eff).abs() < 0.01 * mu_eff,
            "reported friction / normal {} vs the μ the motion shows, {mu_eff}",
            -f.x / f.z
        );
    }
}

#[test]
fn three_stacked_boxes_stay_put_and_pass_the_load_down() {
    let mut sim = RapierBackend::new(&box_tower()).unwrap();
    let worst = box_tower_drift(&mut sim, 1000, DT)
        .into_iter()
        .fold(0.0f64, f64::max);
    // Net vertical contact force on each box is its own weight.
    let net: Vec<f64> = (0..3).map(|r| sim.contacts(r).total().z).collect();
    println!("three boxes, 5 s: moved at most {worst:.2e} m; net contact force per box {net:.3?} N (m g = {})", 3.0 * G);
    assert!(worst < 2e-3, "a box moved {worst} m");
    for (r, f) in net.iter().enumerate() {
        assert!(
            (f - 3.0 * G).abs() < 0.02 * 3.0 * G,
            "box {r}: net contact force {f}"
        );
    }
    // The bottom box touches the ground and the box above; the top box only the middle one.
    assert!(sim.contacts(0).points >= 8 && sim.contacts(2).points >= 4);
}

#[test]
fn box_lands_on_a_static_platform() {
    // The target platform of the task: a static 1 × 1 × 0.9 m box; a box dropped on it from
    // 0.3 m rests on its top.
    let mut scene = box_scene(1.3, 0.8);
    scene.add_box(
        "platform",
        Vec3::new(1.0, 1.0, 0.9),
        Se3::from_translation(Vec3::new(0.0, 0.0, 0.45)),
    );
    let mut sim = RapierBackend::new(&scene).unwrap();
    for _ in 0..400 {
        sim.step(DT).unwrap();
    }
    let z = sim.q(0)[2];
    let f = sim.contacts(0).total().z;
    println!("box on the platform: rests at z {z:.5} (top + half height 1.0), carries {f:.3} N");
    assert!((z - 1.0).abs() < 1e-3, "rests at {z}");
    assert!((f - 2.0 * G).abs() < 0.01 * 2.0 * G, "normal force {f}");
}
