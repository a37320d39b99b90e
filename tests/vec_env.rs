//! The vectorised env: thread-count independence, per-env streams, auto-reset, errors.
#![cfg(feature = "native")]

use cojump::core::curriculum::TaskParams;
use cojump::core::task::env::{EnvError, EnvSettings};
use cojump::robots;
use cojump::vec_env::{BatchOutput, VecEnv, VecEnvError};

fn make(n: usize, threads: usize, seed: u64, settings: &EnvSettings) -> VecEnv {
    let l = robots::load("aliengo").unwrap();
    let j = robots::load("go1").unwrap();
    VecEnv::new(&l, &j, settings, n, seed, threads).unwrap()
}

/// Small deterministic, env- and step-dependent actions.
fn actions(n: usize, t: usize) -> (Vec<[f32; 12]>, Vec<[f32; 12]>) {
    let f = |i: usize, s: usize, k: f32| {
        0.3 * ((t as f32) * 0.37 + (i as f32) * 1.3 + (s as f32) * k).sin()
    };
    (
        (0..n)
            .map(|i| std::array::from_fn(|s| f(i, s, 0.7)))
            .collect(),
        (0..n)
            .map(|i| std::array::from_fn(|s| f(i, s, 1.1)))
            .collect(),
    )
}

fn bits(b: &BatchOutput) -> Vec<u64> {
    let mut v = Vec::new();
    for i in 0..b.len() {
        v.extend(b.obs_l[i].iter().map(|x| u64::from(x.to_bits())));
        v.extend(b.obs_j[i].iter().map(|x| u64::from(x.to_bits())));
        v.extend(b.state[i].iter().map(|x| u64::from(x.to_bits())));
        v.push(b.reward_l[i].to_bits());
        v.push(b.reward_j[i].to_bits());
        v.push(
            u64::from(b.terminated[i])
                | u64::from(b.truncated[i]) << 1
                | u64::from(b.success[i]) << 2,
        );
        v.push(u64::from(b.metrics[i].is_some()));
    }
    v
}

fn run(threads: usize, settings: &EnvSettings, steps: usize) -> Vec<Vec<u64>> {
    let n = 4;
    let mut env = make(n, threads, 7, settings);
    assert_eq!(env.num_threads(), threads);
    let mut resets = 0;
    let mut trace = vec![bits(env.reset_all(&TaskParams::default()).unwrap())];
    for t in 0..steps {
        let (al, aj) = actions(n, t);
        let out = env.step(&al, &aj).unwrap();
        resets += out.metrics.iter().filter(|m| m.is_some()).count();
        trace.push(bits(out));
    }
    assert!(resets >= n, "the trace holds auto-resets ({resets})");
    trace
}

#[test]
fn bit_identical_for_one_and_two_threads() {
    // A short episode so that auto-resets are inside the compared trace too.
    let mut settings = EnvSettings::default();
    settings.success.episode_length = 0.3;
    let a = run(1, &settings, 40);
    let b = run(2, &settings, 40);
    assert_eq!(a.len(), b.len());
    for (t, (x, y)) in a.iter().zip(&b).enumerate() {
        assert!(x == y, "batch {t} differs between 1 and 2 threads");
    }
}

#[test]
fn envs_have_independent_streams() {
    let mut env = make(3, 2, 11, &EnvSettings::default());
    let out = env.reset_all(&TaskParams::default()).unwrap();
    for i in 0..3 {
        for k in (i + 1)..3 {
            assert_ne!(out.obs_j[i], out.obs_j[k], "envs {i} and {k} start alike");
            assert_ne!(out.state[i], out.state[k], "envs {i} and {k} start alike");
        }
    }
    let (al, aj) = (vec![[0.0; 12]; 3], vec![[0.0; 12]; 3]);
    let out = env.step(&al, &aj).unwrap();
    assert_ne!(out.obs_l[0], out.obs_l[1]);
    assert_ne!(out.obs_l[1], out.obs_l[2]);
}

#[test]
fn auto_reset_returns_a_fresh_episode() {
    let mut settings = EnvSettings::default();
    // 5 policy steps at 50 Hz.
    settings.success.episode_length = 0.1;
    let n = 2;
    let mut env = make(n, 2, 3, &settings);
    let first = env.reset_all(&TaskParams::default()).unwrap().clone();
    let (al, aj) = (vec![[0.0; 12]; n], vec![[0.0; 12]; n]);
    let mut done_at = None;
    for t in 0..20 {
        let before: Vec<u64> = (0..n).map(|i| env.env(i).episodes()).collect();
        let out = env.step(&al, &aj).unwrap();
        if (0..n).any(|i| out.done(i)) {
            for i in 0..n {
                assert!(out.done(i), "same length episodes end together");
                assert!(out.metrics[i].is_some(), "finished episode's metrics");
                assert!(out.final_obs_l[i].is_some() && out.final_state[i].is_some());
                assert_ne!(out.final_obs_j[i], Some(out.obs_j[i]));
            }
            for i in 0..n {
                let e = env.env(i);
                assert_eq!(e.episodes(), before[i] + 1, "env {i} was reset");
                assert_eq!(e.step_count(), 0, "env {i} is at its new episode's start");
            }
            done_at = Some(t);
            break;
        } else {
            assert!(out.metrics.iter().all(Option::is_none));
            assert!(out.final_obs_l.iter().all(Option::is_none));
        }
    }
    let t = done_at.expect("an episode of 0.1 s ended within 20 steps");
    assert!(t < 10, "ended at step {t}");
    // The returned observation is the new episode's first: a different sampled episode
    // from the first one, and the env steps on from it without NotRunning.
    let out = env.output().clone();
    assert_ne!(out.obs_j[0], first.obs_j[0]);
    let next = env.step(&al, &aj).unwrap();
    assert!(!next.done(0) && next.metrics[0].is_none());
    assert_eq!(env.env(0).step_count(), 1);
}

#[test]
fn errors_name_the_env() {
    let mut env = make(3, 2, 5, &EnvSettings::default());
    let (al, aj) = (vec![[0.0; 12]; 3], vec![[0.0; 12]; 3]);
    // Not reset yet.
    match env.step(&al, &aj) {
        Err(VecEnvError::Env {
            index: 0,
            source: EnvError::NotRunning,
        }) => {}
        other => panic!("{other:?}"),
    }
    env.reset_all(&TaskParams::default()).unwrap();
    let mut bad = aj.clone();
    bad[2][4] = f32::NAN;
    let err = env.step(&al, &bad).unwrap_err();
    assert!(
        matches!(
            err,
            VecEnvError::Env {
                index: 2,
                source: EnvError::NonFiniteAction { .. }
            }
        ),
        "{err:?}"
    );
    assert!(err.to_string().starts_with("env 2:"), "{err}");
    let short = vec![[0.0; 12]; 2];
    assert!(matches!(
        env.step(&short, &aj),
        Err(VecEnvError::BatchSize {
            expected: 3,
            got: 2,
            ..
        })
    ));
}

#[test]
fn set_task_params_applies_to_later_resets() {
    let mut env = make(1, 1, 9, &EnvSettings::default());
    env.reset_all(&TaskParams::default()).unwrap();
    let p = TaskParams {
        target_height_min: 0.5,
        target_height_max: 0.5,
        ..TaskParams::default()
    };
    env.set_task_params(p);
    assert_eq!(env.task_params(), &p);
    assert!(env.env(0).target().top_height() >= 0.8 - 1e-12);
    env.reset_all(&p).unwrap();
    assert!((env.env(0).target().top_height() - 0.5).abs() < 1e-9);
}

#[test]
fn settling_flags_exactly_the_steps_whose_actions_are_ignored() {
    let settings = EnvSettings::default();
    let params = TaskParams {
        settling_delay_min: 0.1,
        settling_delay_max: 0.1,
        ..TaskParams::default()
    };
    let steps = (0.1 / settings.policy_dt()).round() as usize;
    assert!(steps >= 2, "{steps} settling steps");
    let n = 4;
    let (mut driven, mut held) = (make(n, 1, 3, &settings), make(n, 1, 3, &settings));
    driven.reset_all(&params).unwrap();
    held.reset_all(&params).unwrap();
    let zeros = vec![[0.0_f32; 12]; n];
    for t in 0..steps + 2 {
        assert_eq!(
            driven.output().settling,
            vec![t < steps; n],
            "before step {t}"
        );
        let (al, aj) = actions(n, t);
        driven.step(&al, &aj).unwrap();
        held.step(&zeros, &zeros).unwrap();
        assert!(!(0..n).any(|i| driven.output().done(i)), "an episode ended");
        let same = bits(driven.output()) == bits(held.output());
        assert_eq!(
            same,
            t < steps,
            "step {t}: did the actions count? {}",
            !same
        );
    }
}
