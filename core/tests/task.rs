//! The per-step Co-jump task: observation layout, critic state, phases, success, termination
//! and every reward term at hand-built states.

mod common;

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use cojump_core::spatial::{rpy_to_matrix, Vec3};
use cojump_core::task::observation::{
    central_state, projected_gravity, robot_observation, roll_pitch_yaw, wrap_angle, Ballistic,
    Command, ObsLayout, StateLayout, TargetObject, ACTION_DIM, OBS_DIM, STATE_DIM,
};
use cojump_core::task::phase::{feet_in_contact, Phase, PhaseEvent, PhaseTracker};
use cojump_core::task::reward::{
    compute, raw_terms, Alpha, Group, RewardOptions, RewardSettings, RewardTerms, RewardWeights,
    SquatReference, StepContext, Term, N_TERMS,
};
use cojump_core::task::success::{
    flip_success, termination, touchdown_success, PitchAccumulator, SuccessSettings,
};
use cojump_core::task::tolerance::{Sigmoid, Tolerance};
use cojump_core::{LegMap, Model};

/// The quadruped with legs in file order RR, FL, FR, RL: canonical order is a permutation.
fn permuted() -> (Model, LegMap) {
    let legs = [
        ("RR", -0.2, -0.1),
        ("FL", 0.2, 0.1),
        ("FR", 0.2, -0.1),
        ("RL", -0.2, 0.1),
    ];
    let m =
        Model::from_urdf_str(&common::quadruped(&legs, |l, p| format!("{l}_{p}_joint"))).unwrap();
    let map = LegMap::new(&m).unwrap();
    assert_ne!(map.idx_v[0], 6, "FL is not first in the file");
    (m, map)
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

fn quat_about(axis: Vec3, angle: f64) -> [f64; 4] {
    let a = axis.normalize() * (0.5 * angle).sin();
    [a.x, a.y, a.z, (0.5 * angle).cos()]
}

#[test]
fn dims() {
    assert_eq!((OBS_DIM, STATE_DIM, ACTION_DIM), (52, 107, 12));
    assert_eq!(ObsLayout::TARGET.end, OBS_DIM);
    assert_eq!(StateLayout::POS_DIFF.end, STATE_DIM);
}

#[test]
fn observation_layout_at_a_hand_built_state() {
    let (m, map) = permuted();
    let mut q = vec![0.0; m.nq];
    let mut v = vec![0.0; m.nv];
    // Base at (0.5, 0.5, 0.3), rolled 90° about x: the heading stays 0.
    q[..3].copy_from_slice(&[0.5, 0.5, 0.3]);
    q[3..7].copy_from_slice(&quat_about(Vec3::x(), FRAC_PI_2));
    v[3..6].copy_from_slice(&[0.1, 0.2, 0.3]);
    v[0..3].copy_from_slice(&[9.0, 9.0, 9.0]); // linear velocity is not observed
    let q_default: [f64; 12] = std::array::from_fn(|s| 0.01 * s as f64);
    let prev_action: [f64; 12] = std::array::from_fn(|s| -(s as f64));
    for s in 0..12 {
        q[map.idx_q[s]] = q_default[s] + 0.1 * s as f64;
        v[map.idx_v[s]] = 10.0 + s as f64;
    }
    let cmd = Command {
        velocity_xy: [1.0, 2.0],
        yaw: 0.3,
        height: 1.2,
    };
    let target = TargetObject {
        position: [2.0, 1.0, 0.4],
        size: [1.0, 0.8, 0.8],
    };
    let mut o = [0f32; OBS_DIM];
    let observe = |q: &[f64], cmd: &Command, o: &mut [f32; OBS_DIM]| {
        robot_observation(q, &v, &map, &q_default, &prev_action, cmd, &target, o)
    };
    observe(&q, &cmd, &mut o);
    let f = |o: &[f32; OBS_DIM], r: std::ops::Range<usize>| {
        o[r].iter().map(|&x| x as f64).collect::<Vec<_>>()
    };
    let near = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| close(*x, *y, 1e-6));
    assert!(near(&f(&o, ObsLayout::BASE_ANG_VEL), &[0.1, 0.2, 0.3]));
    assert!(near(
        &f(&o, ObsLayout::PROJECTED_GRAVITY),
        &[0.0, -1.0, 0.0]
    ));
    for s in 0..12 {
        assert!(close(o[6 + s] as f64, 0.1 * s as f64, 1e-6), "slot {s}");
        assert_eq!(o[18 + s], 10.0 + s as f32, "slot {s}");
        assert_eq!(o[30 + s], -(s as f32));
    }
    assert!(near(&f(&o, ObsLayout::COMMAND), &[1.0, 2.0, 0.3, 1.2]));
    assert!(near(
        &f(&o, ObsLayout::TARGET),
        &[1.5, 0.5, 0.1, 1.0, 0.8, 0.8]
    ));

    // Upright and yawed 90°: world x is the heading frame's −y.
    q[3..7].copy_from_slice(&quat_about(Vec3::z(), FRAC_PI_2));
    let cmd = Command {
        velocity_xy: [1.0, 0.0],
        yaw: FRAC_PI_2,
        height: 1.0,
    };
    observe(&q, &cmd, &mut o);
    assert!(near(
        &f(&o, ObsLayout::PROJECTED_GRAVITY),
        &[0.0, 0.0, -1.0]
    ));
    assert!(near(&f(&o, ObsLayout::COMMAND), &[0.0, -1.0, 0.0, 1.0]));
    assert!(near(&f(&o, ObsLayout::TARGET_POS), &[0.5, -1.5, 0.1]));
}

#[test]
fn projected_gravity_and_euler_angles() {
    let g = projected_gravity(quat_about(Vec3::x(), PI));
    assert!(close(g[2], 1.0, 1e-12), "inverted: g_z = +1");
    let rpy = [0.2, -0.4, 2.5];
    let back = roll_pitch_yaw(&rpy_to_matrix(rpy));
    for k in 0..3 {
        assert!(close(back[k], rpy[k], 1e-12));
    }
    assert!(close(wrap_angle(3.0 * PI / 2.0), -FRAC_PI_2, 1e-12));
    assert!(close(wrap_angle(PI), PI, 1e-12));
    assert!(close(wrap_angle(-PI), PI, 1e-12));
}

#[test]
fn central_state_concatenates_and_appends_position_difference() {
    let o_l: [f32; OBS_DIM] = std::array::from_fn(|i| i as f32);
    let o_j: [f32; OBS_DIM] = std::array::from_fn(|i| -(i as f32));
    let mut s = [0f32; STATE_DIM];
    central_state(&o_l, &o_j, &[1.0, 2.0, 0.5], &[0.5, 2.5, 1.0], &mut s);
    assert_eq!(&s[..52], &o_l[..]);
    assert_eq!(&s[52..104], &o_j[..]);
    assert_eq!(&s[104..], &[0.5, -0.5, -0.5]);
}

#[test]
fn ballistic_command_lands_on_the_target() {
    let target = TargetObject {
        position: [1.0, 0.5, 0.4],
        size: [1.0, 1.0, 0.8],
    };
    let base = [0.0, 0.0, 0.6];
    let (g, stand) = (9.81, 0.3);
    let cmd =
        Command::ballistic(&base, &target, stand, g, Ballistic::FlightTime(0.5), 0.0).unwrap();
    assert!(close(cmd.velocity_xy[0], 2.0, 1e-12) && close(cmd.velocity_xy[1], 1.0, 1e-12));
    // z₁ = 1.1: v_z = 0.5/0.5 + g/4; apex z₀ + v_z²/2g.
    let vz = 1.0 + g * 0.25;
    assert!(close(cmd.height, 0.6 + vz * vz / (2.0 * g), 1e-12));
    // The apex form reproduces the same flight.
    let again =
        Command::ballistic(&base, &target, stand, g, Ballistic::Apex(cmd.height), 0.0).unwrap();
    assert!(close(again.velocity_xy[0], 2.0, 1e-9));
    assert!(Command::ballistic(&base, &target, stand, g, Ballistic::Apex(1.0), 0.0).is_none());
    assert!(
        Command::ballistic(&base, &target, stand, 0.0, Ballistic::FlightTime(0.5), 0.0).is_none()
    );
}

#[test]
fn phases_and_events() {
    let on = [true; 4];
    let off = [false; 4];
    let mut p = PhaseTracker::new();
    assert_eq!(p.phase(), Phase::Initial);
    assert_eq!(p.update(on), PhaseEvent::None);
    assert_eq!(p.update([true, false, false, false]), PhaseEvent::None);
    assert_eq!(p.phase(), Phase::Initial);
    assert_eq!(p.update(off), PhaseEvent::Takeoff);
    assert_eq!(p.phase(), Phase::Flight);
    assert_eq!(p.update(off), PhaseEvent::None);
    assert_eq!(p.update([false, false, true, false]), PhaseEvent::Touchdown);
    assert_eq!(p.phase(), Phase::Landing);
    assert_eq!(p.update(off), PhaseEvent::None, "a bounce stays Landing");
    assert_eq!(p.phase(), Phase::Landing);
    p.reset();
    assert_eq!(p.phase(), Phase::Initial);
    // Falling from the initial gap (no foot has touched yet) is not a takeoff.
    assert_eq!(p.update(off), PhaseEvent::None);
    assert_eq!(p.update(off), PhaseEvent::None);
    assert_eq!(p.phase(), Phase::Initial);
    assert_eq!(p.update([false, true, false, false]), PhaseEvent::None);
    assert_eq!(p.update(off), PhaseEvent::Takeoff);

    let f = [
        Vec3::new(0.0, 0.0, 1.01),
        Vec3::new(0.0, 0.0, 0.99),
        Vec3::new(0.8, 0.8, 0.0),
        Vec3::zeros(),
    ];
    assert_eq!(feet_in_contact(&f), [true, false, true, false]);
}

#[test]
fn standard_success_at_its_boundaries() {
    let s = SuccessSettings::default();
    let target = [2.0, 0.0];
    let h = 0.8; // platform top: success height 1.0 as in the paper
    assert!(close(s.success_height(h), 1.0, 1e-12));
    let ok = |p: [f64; 3], gz: f64| touchdown_success(&p, gz, &target, h, &s);
    assert!(ok([2.39, 0.0, 1.05], -1.0));
    assert!(!ok([2.41, 0.0, 1.05], -1.0), "0.41 m off");
    assert!(ok([2.0, 0.39, 1.05], -0.1));
    assert!(!ok([2.0, 0.0, 1.05], 0.5), "inverted");
    assert!(!ok([2.0, 0.0, 0.99], -1.0), "too low");
    assert!(ok([2.0, 0.0, 1.01], -1.0));
    // Generalised to a 1.0 m platform: needs > 1.2 m.
    assert!(!touchdown_success(&[2.0, 0.0, 1.1], -1.0, &target, 1.0, &s));
}

#[test]
fn flip_success_from_a_full_rotation() {
    let s = SuccessSettings::default();
    let n = 100;
    let mut acc = PitchAccumulator::new();
    let mut acc_rate = PitchAccumulator::new();
    let dt = 0.01;
    let omega = 2.0 * PI / (n as f64 * dt);
    let mut prev = [0.0, 0.0, 0.0, 1.0];
    for k in 1..=n {
        let now = quat_about(Vec3::y(), 2.0 * PI * k as f64 / n as f64);
        acc.add_rotation(prev, now);
        acc_rate.add_rate(omega, dt);
        prev = now;
    }
    assert!(close(acc.total(), 2.0 * PI, 1e-9), "{}", acc.total());
    assert!(close(acc_rate.total(), 2.0 * PI, 1e-9));
    assert!(flip_success(true, acc.total(), 0.1, -0.1, &s));
    assert!(!flip_success(false, acc.total(), 0.1, -0.1, &s));
    assert!(!flip_success(true, acc.total(), 0.6, 0.0, &s), "roll > π/6");
    assert!(!flip_success(true, acc.total(), 0.0, -0.6, &s), "yaw > π/6");
    // Half a turn is not a flip.
    let mut half = PitchAccumulator::new();
    half.add_rate(omega, dt * n as f64 / 2.0);
    assert!(!flip_success(true, half.total(), 0.0, 0.0, &s));
    acc.reset();
    assert_eq!(acc.total(), 0.0);
}

#[test]
fn termination_checks() {
    let s = SuccessSettings::default();
    let t = termination(1501.0, 0.0, 1.0, true, 0.0, &s);
    assert!(t.base_contact && t.terminated() && !t.truncated());
    let t = termination(0.0, 1499.0, 1.0, true, 0.0, &s);
    assert!(!t.terminated());
    assert!(termination(0.0, 1600.0, 1.0, true, 0.0, &s).base_contact);
    assert!(termination(0.0, 0.0, 0.39, true, 0.0, &s).jumper_fallen);
    assert!(
        !termination(0.0, 0.0, 0.39, false, 0.0, &s).jumper_fallen,
        "before takeoff"
    );
    let t = termination(0.0, 0.0, 1.0, true, s.episode_length, &s);
    assert!(t.time_out && t.truncated() && !t.terminated());
}

#[test]
fn paper_weights_match_the_table_and_the_default_departs_only_where_documented() {
    let l = RewardWeights::launcher();
    let j = RewardWeights::jumper();
    let rs = RewardSettings::paper();
    assert_eq!((rs.launcher, rs.jumper), (l, j));
    assert_eq!(rs.options, RewardOptions::paper());
    // The default: aiming over height for both robots, α_regu 0.3, nothing else.
    let d = RewardSettings::default();
    for (ours, table) in [(d.launcher, l), (d.jumper, j)] {
        let (a, b) = (ours.to_array(), table.to_array());
        for k in 0..N_TERMS {
            let t = RewardTerms::NAMES[k];
            match t {
                "vel_xy_tracking" => assert_eq!((a[k], b[k]), (30.0, 10.0)),
                "height_tracking" => assert_eq!((a[k], b[k]), (4.0, 8.0)),
                _ => assert_eq!(a[k], b[k], "{t}"),
            }
        }
    }
    assert_eq!(
        d.alpha,
        Alpha {
            regu: 0.3,
            ..Alpha::default()
        }
    );
    assert_eq!(
        rs.alpha,
        Alpha {
            task: 1.0,
            regu: 1.0,
            coop: 1.0
        }
    );
    let table_l = [
        -6.0, -6.0, -2.5e-7, -1.0e-4, -2.5e-6, -0.5, -0.1, -0.1, -0.5, -0.2, -0.2, -0.8, -0.8,
        -0.8, -5.0, 0.0, 8.0, 10.0, 2.0, -2.0, 3.0, 2.0, -0.1, 2.0, 0.0, 6.0, -2.0, 40.0, -2.0,
        -2.0, 0.0, 0.0,
    ];
    let mut table_j = table_l;
    table_j[Term::JointTorque as usize] = -2.5e-5;
    table_j[Term::Upright as usize] = 0.0;
    table_j[Term::UprightAfterSuccess as usize] = -2.0;
    assert_eq!(l.to_array(), table_l);
    assert_eq!(j.to_array(), table_j);
    assert_eq!(RewardTerms::NAMES.len(), N_TERMS);
    assert_eq!(RewardTerms::NAMES[Term::JumperFall as usize], "jumper_fall");
    assert_eq!(RewardTerms::NAMES[Term::Success as usize], "success");
}

/// A quiet standing state: every term off except the always-on tolerance terms.
fn standing() -> StepContext {
    StepContext {
        projected_gravity: [0.0, 0.0, -1.0],
        feet_force: [50.0; 4],
        phase: Phase::Initial,
        base_height: 0.3,
        initial_height: 0.3,
        initial_height_ready: true,
        height_command: 1.2,
        jumper_height: 1.5,
        launcher_height: 0.5,
        jumper_pitch: 0.1,
        feet_z: [-0.15; 4],
        ..StepContext::default()
    }
}

fn weighted(ctx: &StepContext, w: &RewardWeights, term: Term) -> f64 {
    let mut out = RewardTerms::default();
    // The table read literally; the default reading is tested on its own below.
    let total = compute(ctx, w, &Alpha::default(), &RewardOptions::paper(), &mut out);
    assert!(close(total, out.values.iter().sum(), 1e-12));
    out.get(term)
}

#[test]
fn regularisation_terms_on_and_off() {
    let (l, j) = (RewardWeights::launcher(), RewardWeights::jumper());
    let base = standing();
    for t in [
        Term::Roll,
        Term::Yaw,
        Term::JointTorque,
        Term::CalfContact,
        Term::BaseContact,
    ] {
        assert_eq!(weighted(&base, &l, t), 0.0, "{t:?} off");
    }
    let mut c = base;
    c.roll = PI / 12.0 + 0.01;
    assert_eq!(weighted(&c, &l, Term::Roll), -6.0);
    c.roll = -(PI / 12.0 + 0.01);
    assert_eq!(weighted(&c, &j, Term::Roll), -6.0);
    c.roll = PI / 12.0 - 0.01;
    assert_eq!(weighted(&c, &j, Term::Roll), 0.0);

    let mut c = base;
    c.tau = [10.0; 12]; // ‖τ‖² = 1200
    assert!(close(
        weighted(&c, &l, Term::JointTorque),
        -2.5e-6 * 1200.0,
        1e-15
    ));
    assert!(close(
        weighted(&c, &j, Term::JointTorque),
        -2.5e-5 * 1200.0,
        1e-15
    ));

    let mut c = base;
    c.action = [1.0; 12];
    c.action_prev = [0.5; 12];
    c.action_prev2 = [0.5; 12];
    assert!(close(
        weighted(&c, &l, Term::ActionRate),
        -0.1 * 12.0 * 0.25,
        1e-12
    ));
    assert!(close(
        weighted(&c, &l, Term::ActionSmoothness),
        -0.1 * 12.0 * 0.25,
        1e-12
    ));

    let mut c = base;
    c.q[0] = 0.1; // FL hip
    c.q[4] = 0.2; // FR thigh
    c.q[11] = 0.3; // RR calf
    assert!(close(
        weighted(&c, &l, Term::HipDeviation),
        -0.5 * 0.01,
        1e-12
    ));
    assert!(close(
        weighted(&c, &l, Term::ThighDeviation),
        -0.2 * 0.04,
        1e-12
    ));
    assert!(close(
        weighted(&c, &l, Term::CalfDeviation),
        -0.2 * 0.09,
        1e-12
    ));

    let mut c = base;
    c.calf_force = 1.5;
    c.base_force = 0.5;
    assert_eq!(weighted(&c, &l, Term::CalfContact), -0.8);
    assert_eq!(weighted(&c, &l, Term::BaseContact), 0.0);

    // Upright: Robot L always, Robot J only after success.
    let mut c = base;
    c.projected_gravity = [0.6, 0.0, -0.8];
    assert!(close(weighted(&c, &l, Term::Upright), -5.0 * 0.36, 1e-12));
    assert_eq!(weighted(&c, &j, Term::Upright), 0.0);
    assert_eq!(weighted(&c, &j, Term::UprightAfterSuccess), 0.0);
    c.success = true;
    assert!(close(
        weighted(&c, &j, Term::UprightAfterSuccess),
        -2.0 * 0.36,
        1e-12
    ));
}

#[test]
fn task_terms_on_and_off() {
    let w = RewardWeights::jumper();
    let base = standing();
    // Feet contact maintenance: all four feet, in Initial or Landing only.
    assert_eq!(weighted(&base, &w, Term::FeetContact), 3.0);
    let mut c = base;
    c.feet_force[2] = 0.5;
    assert_eq!(weighted(&c, &w, Term::FeetContact), 0.0);
    assert_eq!(weighted(&c, &w, Term::AsymmetricContact), -0.1);
    c.feet_force = [50.0; 4];
    c.phase = Phase::Landing;
    assert_eq!(weighted(&c, &w, Term::FeetContact), 3.0);
    c.phase = Phase::Flight;
    assert_eq!(weighted(&c, &w, Term::FeetContact), 0.0);
    assert_eq!(weighted(&base, &w, Term::AsymmetricContact), 0.0);

    // Post-landing stabilisation: landing and success.
    let mut c = base;
    c.phase = Phase::Landing;
    assert_eq!(weighted(&c, &w, Term::PostLanding), 0.0);
    c.success = true;
    assert_eq!(weighted(&c, &w, Term::PostLanding), 2.0);
    c.phase = Phase::Initial;
    assert_eq!(weighted(&c, &w, Term::PostLanding), 0.0);

    // Landing height: off in the table's column; with a weight, paid in Landing only, whole
    // above the success height, a long tail below it, next to nothing on the ground.
    let mut lw = w;
    assert_eq!(lw.landing_height, 0.0);
    lw.landing_height = 4.0;
    let mut c = base;
    c.success_height = 1.0;
    c.base_height = 1.1;
    assert_eq!(weighted(&c, &lw, Term::LandingHeight), 0.0);
    c.phase = Phase::Landing;
    assert_eq!(weighted(&c, &w, Term::LandingHeight), 0.0);
    assert_eq!(weighted(&c, &lw, Term::LandingHeight), 4.0);
    c.base_height = 0.8; // one margin below
    assert!(close(
        weighted(&c, &lw, Term::LandingHeight),
        4.0 * 0.1,
        1e-12
    ));
    let crouched = {
        c.base_height = 0.93;
        weighted(&c, &lw, Term::LandingHeight)
    };
    c.base_height = 0.3; // beside the platform
    let ground = weighted(&c, &lw, Term::LandingHeight);
    assert!(0.4 < crouched && crouched < 4.0, "{crouched}");
    assert!(0.0 < ground && ground < 0.05, "{ground}");
    c.phase = Phase::Flight;
    c.base_height = 1.1;
    assert_eq!(weighted(&c, &lw, Term::LandingHeight), 0.0);

    // Flight tracking terms: only in flight.
    let mut c = base;
    c.base_height = 1.3;
    assert_eq!(weighted(&c, &w, Term::HeightTracking), 0.0);
    c.phase = Phase::Flight;
    assert_eq!(weighted(&c, &w, Term::HeightTracking), 8.0);
    c.base_height = 1.0; // one margin below h*
    assert!(close(
        weighted(&c, &w, Term::HeightTracking),
        8.0 * 0.2,
        1e-12
    ));
    c.v_xy = [1.0, 0.0];
    c.v_xy_command = [1.0, 0.7]; // ‖Δv‖ = 0.7 = bound + margin
    assert!(close(
        weighted(&c, &w, Term::VelXyTracking),
        10.0 * 0.2,
        1e-12
    ));
    c.v_xy_command = [1.0, 0.1];
    assert_eq!(weighted(&c, &w, Term::VelXyTracking), 10.0);
    c.yaw_rate = -0.3; // |Δω| = 0.3 = bound + margin
    assert!(close(
        weighted(&c, &w, Term::YawRateTracking),
        2.0 * 0.2,
        1e-12
    ));
    c.feet_z = [-0.25; 4];
    assert!(close(
        weighted(&c, &w, Term::FeetRetraction),
        -2.0 * 4.0 * 0.01,
        1e-12
    ));
    c.phase = Phase::Landing;
    assert_eq!(weighted(&c, &w, Term::FeetRetraction), 0.0);

    // Squat: base below its initial height in Initial.
    let mut c = base;
    c.base_height = 0.25;
    assert_eq!(weighted(&c, &w, Term::Squat), 2.0);
    c.base_height = 0.4; // one margin above
    assert!(close(weighted(&c, &w, Term::Squat), 2.0 * 0.5, 1e-12));
    c.phase = Phase::Flight;
    assert_eq!(weighted(&c, &w, Term::Squat), 0.0);
}

#[test]
fn cooperation_terms_on_and_off() {
    let (l, j) = (RewardWeights::launcher(), RewardWeights::jumper());
    let base = standing();
    // Height difference 1.0 ≥ 0.6: full reward, identical for both robots.
    assert_eq!(weighted(&base, &l, Term::HeightDifference), 6.0);
    assert_eq!(weighted(&base, &j, Term::HeightDifference), 6.0);
    let mut c = base;
    c.jumper_height = 0.8; // 0.3 difference: one margin below 0.6
    let f = Tolerance::new(0.6, f64::INFINITY, 0.3, 0.2, Sigmoid::LongTail).unwrap();
    assert!(close(
        weighted(&c, &j, Term::HeightDifference),
        6.0 * f.eval(0.3),
        1e-12
    ));
    assert!(close(f.eval(0.3), 0.2, 1e-12));

    assert_eq!(weighted(&base, &j, Term::Success), 0.0);
    let mut c = base;
    c.success = true;
    assert_eq!(
        weighted(&c, &j, Term::Success),
        0.0,
        "one-shot, not latched"
    );
    c.success_now = true;
    assert_eq!(weighted(&c, &l, Term::Success), 40.0);
    assert_eq!(weighted(&c, &j, Term::Success), 40.0);

    assert_eq!(weighted(&base, &l, Term::Termination), 0.0);
    let mut c = base;
    c.base_force_exceeded = true;
    assert_eq!(weighted(&c, &l, Term::Termination), -2.0);
    assert_eq!(weighted(&c, &j, Term::Termination), -2.0);
    let mut c = base;
    c.jumper_fallen = true;
    assert_eq!(weighted(&c, &l, Term::JumperFall), -2.0);

    assert_eq!(weighted(&base, &j, Term::JumperPitch), 0.0);
    let mut c = base;
    c.jumper_pitch = -0.01;
    assert_eq!(weighted(&c, &j, Term::JumperPitch), -2.0);
    c.jumper_pitch = FRAC_PI_4 + 0.01;
    assert_eq!(weighted(&c, &l, Term::JumperPitch), -2.0);
}

#[test]
fn alphas_scale_their_groups_and_terms_sum_to_the_reward() {
    let mut c = standing();
    c.roll = 1.0;
    c.success_now = true;
    let w = RewardWeights::jumper();
    let alpha = Alpha {
        task: 2.0,
        regu: 0.5,
        coop: 0.25,
    };
    let mut out = RewardTerms::default();
    let r = compute(&c, &w, &alpha, &RewardOptions::paper(), &mut out);
    assert!(close(out.get(Term::Roll), -3.0, 1e-12));
    assert!(close(out.get(Term::FeetContact), 6.0, 1e-12));
    assert!(close(out.get(Term::Success), 10.0, 1e-12));
    assert!(close(r, out.values.iter().sum(), 1e-12));
    let raw = raw_terms(&c, &RewardOptions::paper());
    assert_eq!(raw[Term::Roll as usize], 1.0);
}

#[cfg(feature = "serde")]
#[test]
fn settings_load_partially_and_reject_unknown_fields() {
    let rs: RewardSettings = serde_json::from_str(r#"{"alpha": {"coop": 2.0}}"#).unwrap();
    assert_eq!(rs.alpha.coop, 2.0);
    assert_eq!(rs.alpha.task, 1.0);
    assert_eq!(rs.jumper, RewardSettings::default().jumper);
    assert_eq!(rs.options, RewardOptions::default());
    assert!(serde_json::from_str::<RewardSettings>(r#"{"alhpa": {}}"#).is_err());
    let s: SuccessSettings = serde_json::from_str(r#"{"xy_tolerance": 0.3}"#).unwrap();
    assert_eq!(s.xy_tolerance, 0.3);
    assert_eq!(s.base_force_limit, 1500.0);
    s.validate().unwrap();
    let bad = SuccessSettings {
        xy_tolerance: 0.0,
        ..SuccessSettings::default()
    };
    assert!(bad.validate().is_err());
}

/// The weighted `term` under the reading `opt` (table weights, all α = 1).
fn read_as(ctx: &StepContext, opt: &RewardOptions, term: Term) -> f64 {
    let mut out = RewardTerms::default();
    compute(
        ctx,
        &RewardWeights::jumper(),
        &Alpha::default(),
        opt,
        &mut out,
    );
    out.get(term)
}

#[test]
fn default_reading_removes_the_standing_dividends() {
    let (paper, ours) = (RewardOptions::paper(), RewardOptions::default());
    assert_eq!(ours.squat_reference, SquatReference::Settled);
    // Stacked, before Robot J has taken off: height_difference pays in the table's reading
    // only (h_J − h_L = 1.0 m ≥ 0.6).
    let c = standing();
    assert_eq!(read_as(&c, &paper, Term::HeightDifference), 6.0);
    assert_eq!(read_as(&c, &ours, Term::HeightDifference), 0.0);
    let mut flying = c;
    flying.jumper_phase = Phase::Flight;
    assert_eq!(read_as(&flying, &ours, Term::HeightDifference), 6.0);
    let mut landed = c;
    landed.jumper_phase = Phase::Landing;
    assert_eq!(read_as(&landed, &ours, Term::HeightDifference), 6.0);

    // The rest pose's small nose-up pitch is inside the dead-band; a real pitch-up is not.
    let mut p = c;
    p.jumper_pitch = -0.026; // Go1 on the board, ~1.5° nose-up
    assert_eq!(read_as(&p, &paper, Term::JumperPitch), -2.0);
    assert_eq!(read_as(&p, &ours, Term::JumperPitch), 0.0);
    p.jumper_pitch = -0.06;
    assert_eq!(read_as(&p, &ours, Term::JumperPitch), -2.0);
    p.jumper_pitch = 0.9; // > π/4 nose-down: both readings
    assert_eq!(read_as(&p, &ours, Term::JumperPitch), -2.0);

    // The squat pays nothing until its settled reference is taken.
    let mut q = c;
    q.base_height = 0.2;
    assert_eq!(read_as(&q, &ours, Term::Squat), 2.0);
    q.initial_height_ready = false;
    assert_eq!(read_as(&q, &ours, Term::Squat), 0.0);
}

#[test]
fn success_is_latched_by_default_and_one_shot_in_the_table_reading() {
    let (paper, ours) = (RewardOptions::paper(), RewardOptions::default());
    let mut c = standing();
    c.phase = Phase::Landing;
    c.success = true;
    c.success_now = true;
    assert_eq!(read_as(&c, &paper, Term::Success), 40.0);
    assert_eq!(read_as(&c, &ours, Term::Success), 40.0);
    // Every later step of the episode:
    c.success_now = false;
    assert_eq!(read_as(&c, &paper, Term::Success), 0.0);
    assert_eq!(read_as(&c, &ours, Term::Success), 40.0);
    // The table's other 1(success) terms are latched in both readings.
    assert_eq!(read_as(&c, &paper, Term::PostLanding), 2.0);
    c.success = false;
    assert_eq!(read_as(&c, &ours, Term::Success), 0.0);
    assert!(RewardOptions {
        pitch_deadband: -0.1,
        ..ours
    }
    .validate()
    .is_err());
}

#[test]
fn the_velocity_band_sets_where_the_aim_pays_in_full() {
    let table = RewardOptions::default();
    assert_eq!(table.vel_xy_band, 0.2, "the default is the table's band");
    let tight = RewardOptions {
        vel_xy_band: 0.0,
        ..table
    };
    let mut c = StepContext {
        phase: Phase::Flight,
        v_xy_command: [1.8, 0.0],
        ..StepContext::default()
    };
    let w = RewardWeights::jumper().vel_xy_tracking;
    let at = |c: &StepContext, o: &RewardOptions| read_as(c, o, Term::VelXyTracking) / w;
    // On the command both pay in full.
    c.v_xy = [1.8, 0.0];
    assert!((at(&c, &table) - 1.0).abs() < 1e-12 && (at(&c, &tight) - 1.0).abs() < 1e-12);
    // 0.15 m/s slow: inside the table's band, a quarter of the margin outside the tight one.
    c.v_xy = [1.65, 0.0];
    assert!((at(&c, &table) - 1.0).abs() < 1e-12);
    assert!(at(&c, &tight) < 0.95);
    // The long tail at the margin is the table's value 0.2 (a distance of 0.5 past the band).
    c.v_xy = [1.3, 0.0];
    assert!((at(&c, &tight) - 0.2).abs() < 1e-9, "{}", at(&c, &tight));
    // Both fall monotonically with the error, the tight one below the table's.
    let mut last = (2.0, 2.0);
    for k in 0..40 {
        c.v_xy = [1.8 - 0.05 * k as f64, 0.0];
        let now = (at(&c, &table), at(&c, &tight));
        assert!(now.0 <= last.0 && now.1 <= last.1 && now.1 <= now.0 + 1e-12);
        last = now;
    }
    for bad in [-0.1, f64::NAN, f64::INFINITY] {
        let e = RewardOptions {
            vel_xy_band: bad,
            ..table
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains("vel_xy_band"), "{e}");
    }
}

#[test]
fn the_throw_term_pays_either_robot_for_robot_js_flight_velocity() {
    let opt = RewardOptions::default();
    let w = RewardWeights {
        jumper_vel_xy_tracking: 30.0,
        ..RewardWeights::launcher()
    };
    assert_eq!(
        RewardWeights::launcher().jumper_vel_xy_tracking,
        0.0,
        "not in the table"
    );
    assert_eq!(
        Term::group_of(Term::JumperVelXyTracking as usize),
        Group::Coop
    );
    let read = |c: &StepContext| {
        let mut out = RewardTerms::default();
        compute(c, &w, &Alpha::default(), &opt, &mut out);
        out.get(Term::JumperVelXyTracking)
    };
    // Robot L on the ground (its own phase Initial, its own velocity zero) while Robot J flies
    // on its command: paid in full, whatever Robot L's own velocity.
    let mut c = StepContext {
        phase: Phase::Initial,
        jumper_phase: Phase::Flight,
        jumper_v_xy: [1.6, 0.1],
        jumper_v_xy_command: [1.6, 0.1],
        ..StepContext::default()
    };
    assert!((read(&c) - 30.0).abs() < 1e-12, "{}", read(&c));
    c.v_xy = [3.0, -2.0];
    assert!((read(&c) - 30.0).abs() < 1e-12);
    // Robot J's error lowers it: 0.7 m/s short is the band (0.2) plus the margin (0.5), where
    // f_tol is the table's 0.2.
    let mut slow = c;
    slow.jumper_v_xy = [0.9, 0.1];
    assert!((read(&slow) - 0.2 * 30.0).abs() < 1e-9, "{}", read(&slow));
    // Only during Robot J's flight: stacked, or after its touchdown, nothing.
    for p in [Phase::Initial, Phase::Landing] {
        let mut off = c;
        off.jumper_phase = p;
        assert_eq!(read(&off), 0.0);
    }
    // Monotone in the throw's shortfall, and the same law as Robot J's own tracking term.
    let mut last = f64::INFINITY;
    for k in 0..30 {
        let mut s = c;
        s.jumper_v_xy = [1.6 - 0.05 * k as f64, 0.1];
        let now = read(&s);
        assert!(now <= last + 1e-12);
        last = now;
        let own = StepContext {
            phase: Phase::Flight,
            v_xy: s.jumper_v_xy,
            v_xy_command: s.jumper_v_xy_command,
            ..StepContext::default()
        };
        let mut out = RewardTerms::default();
        let jw = RewardWeights {
            vel_xy_tracking: 30.0,
            ..RewardWeights::jumper()
        };
        compute(&own, &jw, &Alpha::default(), &opt, &mut out);
        assert!((out.get(Term::VelXyTracking) - now).abs() < 1e-12);
    }
}

#[test]
fn the_landed_power_term_charges_each_robot_its_own_power_after_robot_js_touchdown() {
    use cojump_core::task::metrics::mean_abs_power;
    let opt = RewardOptions::default();
    for base in [RewardWeights::launcher(), RewardWeights::jumper()] {
        assert_eq!(base.landed_power, 0.0, "not in the table");
        let w = RewardWeights {
            landed_power: -0.05,
            ..base
        };
        let read = |c: &StepContext| {
            let mut out = RewardTerms::default();
            compute(c, &w, &Alpha::default(), &opt, &mut out);
            out.get(Term::LandedPower)
        };
        // Opposite signs of torque and velocity (braking) count as much as driving.
        let mut tau = [0.0; 12];
        let mut qd = [0.0; 12];
        for k in 0..12 {
            tau[k] = if k % 2 == 0 { 10.0 } else { -4.0 } * (1.0 + k as f64);
            qd[k] = 0.5 - 0.1 * k as f64;
        }
        let landed = StepContext {
            phase: Phase::Initial,
            jumper_phase: Phase::Landing,
            tau,
            qd,
            ..StepContext::default()
        };
        let p = mean_abs_power(&tau, &qd);
        let by_hand: f64 = tau.iter().zip(&qd).map(|(t, v)| (t * v).abs()).sum::<f64>() / 12.0;
        assert!((p - by_hand).abs() < 1e-12 && p > 1.0);
        assert!(
            (read(&landed) - (-0.05 * p)).abs() < 1e-12,
            "{}",
            read(&landed)
        );
        // Robot J's phase decides, not this robot's own: stacked or in flight, nothing.
        for ph in [Phase::Initial, Phase::Flight] {
            let c = StepContext {
                jumper_phase: ph,
                phase: Phase::Landing,
                ..landed
            };
            assert_eq!(read(&c), 0.0);
        }
        // Still joints (or no torque) cost nothing; the charge is linear in the power.
        let still = StepContext {
            qd: [0.0; 12],
            ..landed
        };
        assert_eq!(read(&still), 0.0);
        let double = StepContext {
            tau: tau.map(|t| 2.0 * t),
            ..landed
        };
        assert!((read(&double) - 2.0 * read(&landed)).abs() < 1e-9);
        assert_eq!(Term::group_of(Term::LandedPower as usize), Group::Coop);
    }
}

#[test]
fn a_rearmed_tracker_judges_the_next_jump() {
    let mut t = PhaseTracker::new();
    let (on, off) = ([true; 4], [false; 4]);
    assert_eq!(t.update(on), PhaseEvent::None);
    assert!(t.is_armed());
    assert_eq!(t.update(off), PhaseEvent::Takeoff);
    assert_eq!(t.update(on), PhaseEvent::Touchdown);
    // Without a re-arm a second hop is not a jump.
    assert_eq!(t.update(off), PhaseEvent::None);
    assert_eq!(t.phase(), Phase::Landing);
    t.rearm();
    assert_eq!(t.phase(), Phase::Initial);
    assert!(t.is_armed());
    // Armed: leaving contact at once is a takeoff, and the touchdown an event again.
    assert_eq!(t.update(off), PhaseEvent::Takeoff);
    assert_eq!(t.update(on), PhaseEvent::Touchdown);
    t.reset();
    assert!(!t.is_armed());
    assert_eq!(t.update(off), PhaseEvent::None);
}
