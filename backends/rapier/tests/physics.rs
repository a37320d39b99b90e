//! The rapier backend against physical laws and against the native backend: free fall, a
//! PD-held robot swinging in the air, robots and Co-jump stacks at rest, bad input.
//!
//! Each test prints what it measured (`cargo test -p cojump-rapier -- --nocapture`).

use cojump_core::actuator::PdController;
use cojump_core::backend::{DynamicsParams, PhysicsBackend, Scene};
use cojump_core::energy::{center_of_mass, spatial_momentum};
use cojump_core::scenes::{default_stance, hold_gains, JUMPER, LAUNCHER};
use cojump_core::spatial::Vec3;
use cojump_core::{Data, Force, LegMap};
use cojump_native::NativeBackend;
use cojump_rapier::RapierBackend;
use cojump_testkit::bodies::{
    assert_carries, calf_limit_torques, pd_step, refuses_nan_q, stance_pds,
};
use cojump_testkit::robots::{stack, standing_robot};

const DT: f64 = 0.005;
const G: f64 = 9.81;

/// Steps `sim` for `seconds` with every robot PD-holding its stance.
fn hold(sim: &mut dyn PhysicsBackend, pds: &[PdController], seconds: f64) {
    let steps = (seconds / DT).round() as usize;
    let mut tau = vec![0.0; 12];
    for _ in 0..steps {
        pd_step(sim, pds, &mut tau, DT);
    }
}

/// A Go1 in its stance in empty space (no ground), with the given velocity.
fn go1_in_air(v: &[f64]) -> Scene {
    let mut scene = standing_robot("go1");
    scene.statics.clear();
    scene.robots[0].q[2] += 1.0;
    scene.robots[0].v.copy_from_slice(v);
    scene
}

#[test]
fn free_fall_follows_the_parabola() {
    // Spinning, tumbling, legs moving: the centre of mass still falls on the parabola and the
    // linear momentum grows by m g per second.
    let mut v0 = vec![0.0; 18];
    v0[0..6].copy_from_slice(&[0.4, -0.3, 1.5, 0.8, -1.1, 0.6]);
    for (k, x) in v0[6..].iter_mut().enumerate() {
        *x = 0.5 * ((k as f64) * 0.7).sin();
    }
    let scene = go1_in_air(&v0);
    let mut sim = RapierBackend::new(&scene).unwrap();
    let m = sim.model(0).clone();
    let mass = m.mass();
    let mut data = Data::new(&m);
    let c0 = center_of_mass(&m, &mut data, sim.q(0)).unwrap();
    let p0 = spatial_momentum(&m, &mut data, sim.q(0), sim.v(0))
        .unwrap()
        .linear;
    let vc0 = p0 / mass;
    let g = Vec3::new(0.0, 0.0, -G);
    // Semi-implicit Euler with rapier's internal step h: exact velocities, positions offset
    // by ½ g h t from the continuous parabola.
    let h = DT / sim.settings().solver_iterations as f64;
    let (mut worst_c, mut worst_p) = (0.0f64, 0.0f64);
    for n in 1..=200 {
        sim.step(DT).unwrap();
        let t = n as f64 * DT;
        let c = center_of_mass(&m, &mut data, sim.q(0)).unwrap();
        let want = c0 + vc0 * t + g * (0.5 * t * t) + g * (0.5 * h * t);
        worst_c = worst_c.max((c - want).norm());
        let p = spatial_momentum(&m, &mut data, sim.q(0), sim.v(0))
            .unwrap()
            .linear;
        worst_p = worst_p.max((p - (p0 + g * (mass * t))).norm() / (mass * G * t));
    }
    println!("free fall 1 s: CoM off the parabola by {worst_c:.3e} m, momentum off by {worst_p:.3e} (relative to m g t)");
    assert!(
        worst_c < 2e-4,
        "CoM {worst_c} m off the (Euler-discretised) parabola"
    );
    assert!(worst_p < 1e-4, "linear momentum off by {worst_p} of m g t");
}

/// Joint targets of the swing: the stance plus a 2 Hz sinusoid on every joint (phase by joint).
fn swing_targets(stance_v: &[f64], t: f64, out: &mut [f64]) {
    for (k, (o, s)) in out.iter_mut().zip(stance_v).enumerate() {
        *o = s + 0.3 * (2.0 * std::f64::consts::PI * 2.0 * t + 0.5 * k as f64).sin();
    }
}

/// Runs the PD swing for 1 s on `sim`, `substeps` physics steps per 5 ms control step;
/// returns the joint angles and base orientations every control step.
fn swing(sim: &mut dyn PhysicsBackend, substeps: usize) -> Vec<Vec<f64>> {
    let m = sim.model(0).clone();
    let map = LegMap::new(&m).unwrap();
    let stance = default_stance("go1");
    let mut stance_v = vec![0.0; 12];
    for s in 0..12 {
        stance_v[map.idx_v[s] - 6] = stance[s];
    }
    let (kp, kd) = hold_gains("go1");
    let mut target = vec![0.0; 12];
    let mut tau = vec![0.0; 12];
    let mut out = Vec::with_capacity(200);
    for n in 0..200 {
        swing_targets(&stance_v, n as f64 * DT, &mut target);
        let pd = PdController::new(&m, kp, kd, &target).unwrap();
        pd.torques(sim.q(0), sim.v(0), &mut tau);
        sim.set_joint_torques(0, &tau).unwrap();
        for _ in 0..substeps {
            sim.step(DT / substeps as f64).unwrap();
        }
        out.push(sim.q(0).to_vec());
    }
    out
}

/// Largest joint-angle difference (rad) and base-orientation difference (rad) between two
/// swing trajectories.
fn swing_deviation(a: &[Vec<f64>], b: &[Vec<f64>]) -> (f64, f64) {
    let (mut dj, mut dr) = (0.0f64, 0.0f64);
    for (x, y) in a.iter().zip(b) {
        for k in 7..19 {
            dj = dj.max((x[k] - y[k]).abs());
        }
        let dot: f64 = (3..7).map(|k| x[k] * y[k]).sum();
        dr = dr.max(2.0 * dot.abs().min(1.0).acos());
    }
    (dj, dr)
}

#[test]
fn pd_swing_in_the_air_agrees_with_native() {
    let mut v0 = vec![0.0; 18];
    v0[3..6].copy_from_slice(&[0.3, -0.2, 0.1]);
    let scene = go1_in_air(&v0);
    let mut rapier = RapierBackend::new(&scene).unwrap();
    let r = swing(&mut rapier, 1);
    let mut native = NativeBackend::new(&scene).unwrap();
    let n1 = swing(&mut native, 1);
    let mut native4 = NativeBackend::new(&scene).unwrap();
    let n4 = swing(&mut native4, 4);
    let mut native16 = NativeBackend::new(&scene).unwrap();
    let n16 = swing(&mut native16, 16);
    let (dj_r1, dr_r1) = swing_deviation(&r, &n1);
    let (dj, dr) = swing_deviation(&r, &n4);
    let (dj_h, dr_h) = swing_deviation(&n4, &n16);
    println!(
        "PD swing 1 s: rapier vs native, both at h = 1.25 ms: joints {dj:.2e} rad, base \
         orientation {dr:.2e} rad (vs native at 5 ms: {dj_r1:.2e} / {dr_r1:.2e}); native's own \
         O(h) error, h = 1.25 ms vs 0.3125 ms: {dj_h:.2e} / {dr_h:.2e}"
    );
    // rapier integrates with h = dt / 4 (its substeps) and treats Coriolis and gyroscopic
    // terms semi-implicitly, the native backend explicitly: both are first-order, so they may
    // differ by their O(h) discretisation error, which the native backend measures against
    // itself at h / 4.
    assert!(
        dj <= 2.0 * dj_h && dr <= 2.0 * dr_h,
        "rapier vs native beyond twice the O(h) error: joints {dj} (bound {}), base {dr} (bound {})",
        2.0 * dj_h,
        2.0 * dr_h
    );
}

/// Holds `sim` for `seconds` and returns each robot's base height averaged over the last
/// `average` seconds, and the launcher-feet (robot 0) vertical force averaged likewise.
fn rest_heights(
    sim: &mut dyn PhysicsBackend,
    names: &[&str],
    seconds: f64,
    average: f64,
) -> (Vec<f64>, f64) {
    let pds = stance_pds(sim, names);
    hold(sim, &pds, seconds - average);
    let steps = (average / DT).round() as usize;
    let mut heights = vec![0.0; sim.num_robots()];
    let mut feet = 0.0;
    let mut tau = vec![0.0; 12];
    for _ in 0..steps {
        for (r, pd) in pds.iter().enumerate() {
            pd.torques(sim.q(r), sim.v(r), &mut tau);
            sim.set_joint_torques(r, &tau).unwrap();
        }
        sim.step(DT).unwrap();
        for (r, h) in heights.iter_mut().enumerate() {
            *h += sim.q(r)[2] / steps as f64;
        }
        feet += sim.contacts(0).feet.iter().map(|f| f.z).sum::<f64>() / steps as f64;
    }
    (heights, feet)
}

#[test]
fn go1_rests_at_the_native_height_on_its_feet() {
    let scene = standing_robot("go1");
    let mut rapier = RapierBackend::new(&scene).unwrap();
    let (hr, feet) = rest_heights(&mut rapier, &["go1"], 3.0, 0.5);
    let mut native = NativeBackend::new(&scene).unwrap();
    let (hn, _) = rest_heights(&mut native, &["go1"], 3.0, 0.5);
    let w = rapier.model(0).mass() * G;
    println!(
        "Go1 rest: base height rapier {:.5} m, native {:.5} m, difference {:+.2} mm; feet carry {:.4} of the weight",
        hr[0],
        hn[0],
        (hr[0] - hn[0]) * 1e3,
        feet / w
    );
    assert_carries("feet", feet, w);
    assert!(
        (hr[0] - hn[0]).abs() < 2e-3,
        "Go1 rests {} mm from the native height",
        (hr[0] - hn[0]) * 1e3
    );
}

#[test]
fn cojump_stacks_rest_at_the_native_heights() {
    for (l, j) in [("aliengo", "go1"), ("js01", "go2")] {
        let scene = stack(l, j, 0.0);
        let mut rapier = RapierBackend::new(&scene).unwrap();
        let (hr, feet) = rest_heights(&mut rapier, &[l, j], 4.0, 1.0);
        let mut native = NativeBackend::new(&scene).unwrap();
        let (hn, feet_n) = rest_heights(&mut native, &[l, j], 4.0, 1.0);
        let w = (rapier.model(LAUNCHER).mass() + rapier.model(JUMPER).mass()) * G;
        println!(
            "{l}/{j} rest: launcher base rapier {:.5} native {:.5} ({:+.2} mm); jumper base rapier {:.5} native {:.5} ({:+.2} mm); launcher feet carry {:.4} (native {:.4}) of the total weight",
            hr[0], hn[0], (hr[0] - hn[0]) * 1e3, hr[1], hn[1], (hr[1] - hn[1]) * 1e3, feet / w, feet_n / w
        );
        assert_carries(format_args!("{l}/{j}: launcher feet"), feet, w);
        for r in [LAUNCHER, JUMPER] {
            assert!(
                (hr[r] - hn[r]).abs() < 2e-3,
                "{l}/{j}: robot {r} rests {} mm from the native height",
                (hr[r] - hn[r]) * 1e3
            );
        }
    }
}

#[test]
fn jumper_dropped_onto_the_board_settles() {
    let scene = stack("aliengo", "go1", 0.2);
    let mut sim = RapierBackend::new(&scene).unwrap();
    let pds = stance_pds(&sim, &["aliengo", "go1"]);
    let speed = |sim: &RapierBackend, r: usize| sim.v(r).iter().map(|x| x * x).sum::<f64>().sqrt();
    let mut speeds = Vec::new();
    let mut lspeeds = Vec::new();
    for _ in 0..5 {
        hold(&mut sim, &pds, 1.0);
        speeds.push(speed(&sim, JUMPER));
        lspeeds.push(speed(&sim, LAUNCHER));
    }
    println!(
        "drop 0.2 m onto the board: jumper |v| at 1..5 s {speeds:.3?}, launcher |v| {lspeeds:.3?}"
    );
    let v = speeds[4];
    let jumper_feet: Vec<f64> = sim.contacts(JUMPER).feet.iter().map(|f| f.z).collect();
    println!("jumper feet {jumper_feet:.1?} N");
    // What is left is the PD-held stack's lightly damped sway (launcher and jumper move
    // together, a few cm/s), not the drop: the jumper's speed fell from 0.24 m/s.
    assert!(
        v < 0.1 && v < 0.5 * speeds[0],
        "jumper still moving: |v| {speeds:?}"
    );
    let (ql, qj) = (sim.q(LAUNCHER), sim.q(JUMPER));
    let off = ((qj[0] - ql[0]).powi(2) + (qj[1] - ql[1]).powi(2)).sqrt();
    assert!(off < 0.1, "jumper {off} m off the board's centre");
    assert!(
        jumper_feet.iter().all(|&f| f > 1.0),
        "all four jumper feet on the board: {jumper_feet:?}"
    );
    let wj = sim.model(JUMPER).mass() * G;
    let sum: f64 = jumper_feet.iter().sum();
    assert_carries("jumper feet", sum, wj);
}

#[test]
fn added_base_mass_is_carried_by_the_feet() {
    // Per-episode dynamics parameters: 2 kg more on the base, its centre of mass moved 3 cm
    // forward; the feet then carry (m + 2 kg) g and the front feet take the larger share.
    let scene = standing_robot("go1");
    let mut sim = RapierBackend::new(&scene).unwrap();
    let m0 = sim.model(0).mass();
    let p = DynamicsParams {
        added_base_mass: 2.0,
        com_offset: Vec3::new(0.03, 0.0, 0.0),
        ..DynamicsParams::default()
    };
    let q0 = sim.q(0).to_vec();
    sim.set_dynamics_params(0, &p).unwrap();
    assert_eq!(
        sim.q(0),
        &q0[..],
        "new parameters keep the base where it was"
    );
    assert!((sim.model(0).mass() - (m0 + 2.0)).abs() < 1e-12);
    let pds = stance_pds(&sim, &["go1"]);
    hold(&mut sim, &pds, 2.0);
    let c = sim.contacts(0);
    let fz: f64 = c.feet.iter().map(|f| f.z).sum();
    let w = (m0 + 2.0) * G;
    let front = c.feet[0].z + c.feet[1].z;
    println!(
        "added 2 kg: feet carry {fz:.2} N of {w:.2} N, front share {:.3}",
        front / fz
    );
    assert_carries("feet", fz, w);
    assert!(
        front > 0.5 * fz,
        "front feet carry {front} of {fz} with the CoM moved forward"
    );
}

#[test]
fn base_wrench_and_gravity_act_as_prescribed() {
    // An upward base force of m g cancels gravity: the robot floats; run-time gravity change.
    let scene = go1_in_air(&[0.0; 18]);
    let mut sim = RapierBackend::new(&scene).unwrap();
    let m = sim.model(0).clone();
    let mut data = Data::new(&m);
    let c0 = center_of_mass(&m, &mut data, sim.q(0)).unwrap();
    let mass = m.mass();
    // Force through the whole-robot CoM; the legs swing freely (no torques), the CoM must
    // not move: the net external force is zero.
    let x = cojump_core::configuration::base_placement(sim.q(0));
    let arm = c0 - x.translation;
    let f = Vec3::new(0.0, 0.0, mass * G);
    sim.set_base_wrench(0, &Force::new(f, arm.cross(&f)))
        .unwrap();
    for _ in 0..100 {
        sim.step(DT).unwrap();
    }
    let drift = (center_of_mass(&m, &mut data, sim.q(0)).unwrap() - c0).norm();
    println!("base force m g for 0.5 s: CoM drifted {drift:.2e} m");
    // Without the force the CoM would fall ½ g t² = 1.23 m; rapier's semi-implicit Coriolis
    // solve does not conserve momentum exactly while the legs swing, so allow 0.1 % of that.
    assert!(drift < 1.2e-3, "CoM drifted {drift} m");
    sim.set_base_wrench(0, &Force::ZERO).unwrap();
    sim.set_gravity(Vec3::new(0.0, 0.0, -2.0 * G));
    let p0 = spatial_momentum(&m, &mut data, sim.q(0), sim.v(0))
        .unwrap()
        .linear;
    sim.step(DT).unwrap();
    let p1 = spatial_momentum(&m, &mut data, sim.q(0), sim.v(0))
        .unwrap()
        .linear;
    let dp = (p1 - p0).z;
    let want = -2.0 * G * mass * DT;
    println!("doubled gravity: Δp_z {dp:.6} vs −2 m g dt {want:.6}");
    assert!(
        (dp - want).abs() < 1e-3 * want.abs(),
        "Δp_z {dp} under doubled gravity, want {want}"
    );
}

#[test]
fn bad_input_is_refused_with_typed_errors() {
    let scene = standing_robot("go1");
    let mut sim = RapierBackend::new(&scene).unwrap();
    let (q, v) = refuses_nan_q(&mut sim, "go1", DT);
    let mut tau = vec![0.0; 12];
    tau[4] = f64::INFINITY;
    let e = sim.set_joint_torques(0, &tau).unwrap_err().to_string();
    assert!(e.contains("tau[4]"), "{e}");
    assert!(sim.set_joint_torques(0, &[0.0; 3]).is_err());
    assert!(sim.set_state(3, &q, &v).is_err());
    assert!(sim.step(0.0).is_err() && sim.step(f64::NAN).is_err());
    let e = sim
        .set_base_wrench(0, &Force::new(Vec3::new(0.0, f64::NAN, 0.0), Vec3::zeros()))
        .unwrap_err()
        .to_string();
    assert!(e.contains("base wrench"), "{e}");
    let p = DynamicsParams {
        added_base_mass: -100.0,
        ..DynamicsParams::default()
    };
    assert!(sim.set_dynamics_params(0, &p).is_err());
    assert_eq!(sim.q(0), &q[..]);
    assert_eq!(sim.v(0), &v[..]);
    // Scenes rapier cannot build.
    let mut s2 = scene.clone();
    s2.robot_pairs.push(cojump_core::backend::RobotPair {
        a: 0,
        b: 0,
        b_links: vec![],
    });
    assert!(RapierBackend::new(&s2).is_err());
    let mut s3 = scene.clone();
    s3.robots[0].q[3] = 2.0;
    assert!(RapierBackend::new(&s3).is_err());
    let mut s4 = scene.clone();
    s4.add_box(
        "platform",
        Vec3::new(-1.0, 1.0, 1.0),
        cojump_core::spatial::Se3::IDENTITY,
    );
    let e = RapierBackend::new(&s4).err().map(|e| e.to_string());
    assert!(
        e.as_deref().is_some_and(|e| e.contains("platform")),
        "{e:?}"
    );
}

#[test]
fn joint_limits_hold_against_large_torques() {
    // Go1 floating without gravity; its calves are driven at full effort into their limit.
    let mut scene = go1_in_air(&[0.0; 18]);
    scene.gravity = Vec3::zeros();
    let mut sim = RapierBackend::new(&scene).unwrap();
    let m = sim.model(0).clone();
    let tau = calf_limit_torques(&m);
    sim.set_joint_torques(0, &tau).unwrap();
    let mut worst = 0.0f64;
    for _ in 0..400 {
        sim.step(DT).unwrap();
        for j in m.joints.iter().skip(2) {
            let q = sim.q(0)[j.idx_q];
            worst = worst.max(q - j.limits.upper).max(j.limits.lower - q);
        }
    }
    let calf = &m.joints[m.joint_id("FL_calf_joint").unwrap()];
    let q = sim.q(0)[calf.idx_q];
    println!(
        "joint limits: worst violation {worst:.2e} rad; FL calf rests {:.2e} rad from its limit",
        calf.limits.upper - q
    );
    assert!(worst < 0.01, "a joint left its limits by {worst} rad");
    assert!((q - calf.limits.upper).abs() < 0.01, "calf rests at {q}");
}
