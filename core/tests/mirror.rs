//! The task's left–right mirror maps: signed permutations that undo themselves, the joint
//! mirror read off each robot's axes, and the observation / state maps checked against the
//! observation of a world mirrored by hand (positions, orientation, velocities, command,
//! target), not against the maps' own construction.

use cojump_core::scenes::default_stance;
use cojump_core::spatial::{quaternion_xyzw_to_matrix, Mat3, Vec3};
use cojump_core::task::mirror::{
    joint_mirror, observation_mirror, state_mirror, SignedPermutation, TaskMirror, MIRROR_SLOT,
};
use cojump_core::task::observation::{
    central_state, robot_observation, Command, TargetObject, OBS_DIM, STATE_DIM,
};
use cojump_core::LegMap;
use cojump_testkit::robot;
use proptest::prelude::*;

#[test]
fn a_signed_permutation_must_undo_itself() {
    let ok = SignedPermutation::new(vec![1, 0, 2], vec![-1.0, -1.0, 1.0]).unwrap();
    let mut out = [0.0f32; 6];
    ok.apply_rows(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0], &mut out);
    assert_eq!(out, [-2.0, -1.0, 3.0, -5.0, -4.0, 6.0]);
    for (src, sign, says) in [
        (vec![1, 2, 0], vec![1.0, 1.0, 1.0], "not undone"),
        (vec![1, 0, 2], vec![1.0, -1.0, 1.0], "not undone"),
        (vec![0, 1, 3], vec![1.0, 1.0, 1.0], "reads 3"),
        (vec![0, 1, 2], vec![1.0, 0.5, 1.0], "sign 0.5"),
        (vec![0, 1], vec![1.0], "2 sources but 1 signs"),
    ] {
        let e = SignedPermutation::new(src, sign).unwrap_err().to_string();
        assert!(e.contains(says), "{e}");
    }
}

#[test]
fn every_project_robot_mirrors_its_hips_negated_and_its_thighs_and_calves_kept() {
    // Every project robot has Unitree's axes: hips about +x on both sides (so a mirrored
    // abduction is the partner's negated one), thighs and calves about +y.
    for name in ["aliengo", "go1", "go2", "js01"] {
        let model = robot(name);
        let map = LegMap::new(&model).unwrap();
        let m = joint_mirror(&model, &map, &default_stance(name)).unwrap();
        assert_eq!(m.sources(), &MIRROR_SLOT, "{name}");
        for s in 0..12 {
            let want = if s % 3 == 0 { -1.0 } else { 1.0 };
            assert_eq!(m.signs()[s], want, "{name} slot {s}");
        }
    }
}

#[test]
fn an_asymmetric_robot_or_stance_has_no_mirror() {
    let mut model = robot("go1");
    let map = LegMap::new(&model).unwrap();
    let stance = default_stance("go1");
    // FR's thigh turned about z: no longer the image of FL's.
    model.joints[map.joints[4]].axis = Vec3::new(0.0, 0.6, 0.8);
    let e = joint_mirror(&model, &map, &stance).unwrap_err().to_string();
    assert!(e.contains("not left–right symmetric"), "{e}");

    // FL's and RL's hips swapped in the map: the same axes, but slot 0's partner (FR's hip)
    // is no longer its mirror image.
    let model = robot("go1");
    let mut swapped = map.clone();
    swapped.joints.swap(0, 6);
    let e = joint_mirror(&model, &swapped, &stance)
        .unwrap_err()
        .to_string();
    assert!(e.contains("origin"), "{e}");

    let mut lopsided = stance;
    lopsided[3] = 0.1; // FR's hip abducted as FL's, not mirrored
    let e = joint_mirror(&model, &map, &lopsided)
        .unwrap_err()
        .to_string();
    assert!(e.contains("stance"), "{e}");
}

/// One robot's state in a world, and the same state mirrored across the world's x–z plane.
struct World {
    q: Vec<f64>,
    v: Vec<f64>,
    prev: [f64; 12],
    command: Command,
}

fn mirrored(w: &World, map: &LegMap, stance: &[f64; 12]) -> World {
    let mut q = w.q.clone();
    let mut v = w.v.clone();
    // p → M p; R → M R M, whose quaternion is (−x, y, −z, w).
    q[1] = -q[1];
    q[3] = -q[3];
    q[5] = -q[5];
    // Base-frame velocities of the mirrored base: linear M v, angular −M ω.
    v[1] = -v[1];
    v[3] = -v[3];
    v[5] = -v[5];
    let mut prev = [0.0; 12];
    for s in 0..12 {
        let t = [3, 4, 5, 0, 1, 2, 9, 10, 11, 6, 7, 8][s];
        // Unitree: abduction mirrors negated, flexion kept; about the (mirrored) stance.
        let k = if s % 3 == 0 { -1.0 } else { 1.0 };
        q[map.idx_q[s]] = stance[s] + k * (w.q[map.idx_q[t]] - stance[t]);
        v[map.idx_v[s]] = k * w.v[map.idx_v[t]];
        prev[s] = k * w.prev[t];
    }
    World {
        q,
        v,
        prev,
        command: Command {
            velocity_xy: [w.command.velocity_xy[0], -w.command.velocity_xy[1]],
            yaw: -w.command.yaw,
            height: w.command.height,
        },
    }
}

fn quat_of_rpy(r: f64, p: f64, y: f64) -> [f64; 4] {
    // Half-angle product Rz(y) Ry(p) Rx(r), (x, y, z, w).
    let (sr, cr) = (r / 2.0).sin_cos();
    let (sp, cp) = (p / 2.0).sin_cos();
    let (sy, cy) = (y / 2.0).sin_cos();
    [
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    ]
}

fn observe(w: &World, map: &LegMap, stance: &[f64; 12], target: &TargetObject) -> [f32; OBS_DIM] {
    let mut o = [0.0f32; OBS_DIM];
    robot_observation(&w.q, &w.v, map, stance, &w.prev, &w.command, target, &mut o);
    o
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn the_mirrors_are_the_observations_and_state_of_the_mirrored_world(
        base in prop::array::uniform3(-2.0f64..2.0),
        rpy in (-1.0f64..1.0, -1.0f64..1.0, -2.0f64..2.0),
        joints in prop::array::uniform12(-0.5f64..0.5),
        rates in prop::array::uniform12(-5.0f64..5.0),
        twist in prop::array::uniform6(-3.0f64..3.0),
        prev in prop::array::uniform12(-1.0f64..1.0),
        cmd in (-2.0f64..2.0, -2.0f64..2.0, -0.8f64..0.8, 0.3f64..2.0),
        tgt in prop::array::uniform3(-2.0f64..2.0),
        offset in prop::array::uniform3(-0.5f64..0.5),
    ) {
        let mut mirrors = Vec::new();
        let mut worlds = Vec::new();
        let target = TargetObject { position: tgt, size: [1.0, 0.8, 0.6] };
        let target_m = TargetObject { position: [tgt[0], -tgt[1], tgt[2]], size: target.size };
        for name in ["aliengo", "go1"] {
            let model = robot(name);
            let map = LegMap::new(&model).unwrap();
            let stance = default_stance(name);
            let mut q = vec![0.0; model.nq];
            let mut v = vec![0.0; model.nv];
            // The jumper stands `offset` from the launcher.
            let p = if name == "go1" { offset } else { [0.0; 3] };
            q[..3].copy_from_slice(&[base[0] + p[0], base[1] + p[1], base[2] + p[2]]);
            q[3..7].copy_from_slice(&quat_of_rpy(rpy.0, rpy.1, rpy.2));
            v[..6].copy_from_slice(&twist);
            for s in 0..12 {
                q[map.idx_q[s]] = stance[s] + joints[s];
                v[map.idx_v[s]] = rates[s];
            }
            // The yaw command stays away from ±π about the heading (where wrapping flips it).
            let w = World {
                q,
                v,
                prev,
                command: Command { velocity_xy: [cmd.0, cmd.1], yaw: rpy.2 + cmd.2, height: cmd.3 },
            };
            let wm = mirrored(&w, &map, &stance);
            // The hand-mirrored orientation is M R M.
            let r = quaternion_xyzw_to_matrix([w.q[3], w.q[4], w.q[5], w.q[6]]);
            let rm = quaternion_xyzw_to_matrix([wm.q[3], wm.q[4], wm.q[5], wm.q[6]]);
            let flip = Mat3::from_diagonal(&Vec3::new(1.0, -1.0, 1.0));
            prop_assert!((rm - flip * r * flip).norm() < 1e-9);

            let o = observe(&w, &map, &stance, &target);
            let om = observe(&wm, &map, &stance, &target_m);
            let jm = joint_mirror(&model, &map, &stance).unwrap();
            let m = observation_mirror(&jm).unwrap();
            let mut mo = [0.0f32; OBS_DIM];
            m.apply_rows(&o, &mut mo);
            for i in 0..OBS_DIM {
                prop_assert!((mo[i] - om[i]).abs() < 1e-4, "{name} entry {i}: {} vs {}", mo[i], om[i]);
            }
            mirrors.push(jm);
            worlds.push((w.q[..3].to_vec(), wm.q[..3].to_vec(), o, om));
        }
        let task = TaskMirror::from_joints(mirrors[0].clone(), mirrors[1].clone()).unwrap();
        prop_assert_eq!(&task.state, &state_mirror(&task.observations[0], &task.observations[1]).unwrap());
        let pos = |v: &Vec<f64>| [v[0], v[1], v[2]];
        let (l, j) = (&worlds[0], &worlds[1]);
        let mut s = [0.0f32; STATE_DIM];
        let mut sm = [0.0f32; STATE_DIM];
        central_state(&l.2, &j.2, &pos(&l.0), &pos(&j.0), &mut s);
        central_state(&l.3, &j.3, &pos(&l.1), &pos(&j.1), &mut sm);
        let mut ms = [0.0f32; STATE_DIM];
        task.state.apply_rows(&s, &mut ms);
        for i in 0..STATE_DIM {
            prop_assert!((ms[i] - sm[i]).abs() < 1e-4, "state entry {i}: {} vs {}", ms[i], sm[i]);
        }
        // Mirroring twice is the identity.
        let mut back = [0.0f32; STATE_DIM];
        task.state.apply_rows(&ms, &mut back);
        prop_assert_eq!(back, s);
    }
}
