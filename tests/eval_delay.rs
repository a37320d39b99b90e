//! `cojump eval --delay T`: the settling delay pinned at `T` s (both ends of its range) holds
//! each episode's actions at zero for `round(T / dt)` policy steps and moves no other draw of the
//! episode; a negative or non-finite delay is refused by name.
#![cfg(feature = "native")]

use cojump::cli::train::{eval_params, EvalRun};
use cojump::config::TaskConfig;
use cojump::core::task::observation::ObsLayout;
use cojump::robots;
use cojump::vec_env::VecEnv;

const ENVS: usize = 4;

#[test]
fn a_pinned_delay_sets_the_hold_and_moves_nothing_else() {
    let cfg = TaskConfig::preset("aliengo-go1-base").unwrap();
    let free = eval_params(&cfg, &EvalRun::default(), None).unwrap();
    let (l, j) = (
        robots::load("aliengo").unwrap(),
        robots::load("go1").unwrap(),
    );
    let dt = cfg.env.policy_dt();
    for t in [0.0, 0.35, 1.3] {
        let run = EvalRun {
            delay: Some(t),
            ..EvalRun::default()
        };
        let pinned = eval_params(&cfg, &run, None).unwrap();
        assert_eq!(
            (pinned.settling_delay_min, pinned.settling_delay_max),
            (t, t)
        );
        let mut a = VecEnv::new(&l, &j, &cfg.env, ENVS, 5, 1).unwrap();
        let mut b = VecEnv::new(&l, &j, &cfg.env, ENVS, 5, 1).unwrap();
        let oa = a.reset_all(&free).unwrap().clone();
        let ob = b.reset_all(&pinned).unwrap().clone();
        for i in 0..ENVS {
            let want = (t / dt).round() as u64;
            assert_eq!(b.env(i).settle_steps(), want, "t {t}, env {i}");
            let free_steps = a.env(i).settle_steps() as f64 * dt;
            assert!(
                (free.settling_delay_min - dt..=free.settling_delay_max + dt).contains(&free_steps),
                "env {i}: the free draw {free_steps} s is outside the full task's range"
            );
            assert_eq!(
                a.env(i).target().top_height().to_bits(),
                b.env(i).target().top_height().to_bits(),
                "t {t}, env {i}: platform height"
            );
            assert_eq!(a.env(i).target_yaw(), b.env(i).target_yaw(), "env {i}: yaw");
            let q = ObsLayout::JOINT_POS;
            assert_eq!(
                oa.obs_j[i][q.clone()],
                ob.obs_j[i][q],
                "env {i}: start pose"
            );
        }
    }
}

#[test]
fn a_negative_or_non_finite_delay_is_refused_by_name() {
    let cfg = TaskConfig::preset("aliengo-go1-base").unwrap();
    for t in [-0.1, f64::NAN, f64::INFINITY] {
        let run = EvalRun {
            delay: Some(t),
            ..EvalRun::default()
        };
        let err = eval_params(&cfg, &run, None).unwrap_err().to_string();
        assert!(err.contains("--delay"), "{t}: {err}");
    }
}
