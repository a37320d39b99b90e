//! The target's yaw range `[target_yaw_min, target_yaw_max]`: a pinned yaw (`cojump eval
//! --yaw`, `cojump replay --yaw`) lands the platform exactly there without moving any other
//! draw of the episode, and the training range (minimum 0) draws what it always drew.
#![cfg(feature = "native")]

use cojump::core::curriculum::TaskParams;
use cojump::core::task::env::EnvSettings;
use cojump::core::task::observation::ObsLayout;
use cojump::robots;
use cojump::vec_env::{VecEnv, VecEnvError};

const ENVS: usize = 4;

fn make() -> VecEnv {
    let l = robots::load("aliengo").unwrap();
    let j = robots::load("go1").unwrap();
    VecEnv::new(&l, &j, &EnvSettings::default(), ENVS, 5, 1).unwrap()
}

/// Each env's (yaw, platform height, Robot J's initial state) after a reset with `p`.
fn draws(p: &TaskParams) -> Vec<(f64, f64, Vec<f32>)> {
    let mut env = make();
    let out = env.reset_all(p).unwrap().clone();
    (0..ENVS)
        .map(|i| {
            let e = env.env(i);
            (
                e.target_yaw(),
                e.target().top_height(),
                out.obs_j[i].to_vec(),
            )
        })
        .collect()
}

#[test]
fn a_pinned_yaw_moves_the_platform_and_nothing_else() {
    let free = TaskParams::default();
    let yaw = 45f64.to_radians();
    let pinned = TaskParams {
        target_yaw_min: yaw,
        target_yaw_max: yaw,
        ..free
    };
    let (a, b) = (draws(&free), draws(&pinned));
    for (i, (f, p)) in a.iter().zip(&b).enumerate() {
        assert_eq!(p.0, yaw, "env {i}: yaw");
        assert_ne!(
            f.0, yaw,
            "env {i}: the free draw happened to be 45°; pick another seed"
        );
        assert_eq!(f.1.to_bits(), p.1.to_bits(), "env {i}: platform height");
        // Robot J's command and target point at the platform, so they differ; its start pose,
        // drawn from the same stream, must not.
        let q = ObsLayout::JOINT_POS;
        assert_eq!(f.2[q.clone()], p.2[q], "env {i}: joint positions");
    }
}

#[test]
fn from_zero_the_draw_scales_with_the_maximum() {
    // yaw = 0 + u · max: the same u for every maximum, as before the range had a minimum.
    let at = |max: f64| {
        draws(&TaskParams {
            target_yaw_max: max,
            ..TaskParams::default()
        })
    };
    let (one, half) = (at(1.0), at(0.5));
    for (i, (x, y)) in one.iter().zip(&half).enumerate() {
        assert!(x.0 > 0.0 && x.0 < 1.0, "env {i}: u = {}", x.0);
        assert_eq!((0.5 * x.0).to_bits(), y.0.to_bits(), "env {i}");
    }
}

#[test]
fn an_inverted_or_negative_yaw_range_is_refused_by_name() {
    for (min, max) in [(0.5, 0.4), (-0.1, 0.4), (f64::NAN, 0.4)] {
        let mut env = make();
        let p = TaskParams {
            target_yaw_min: min,
            target_yaw_max: max,
            ..TaskParams::default()
        };
        let err = env.reset_all(&p).unwrap_err();
        let msg = err.to_string();
        assert!(
            matches!(err, VecEnvError::Env { .. }) && msg.contains("task params"),
            "[{min}, {max}]: {msg}"
        );
    }
}
