//! The training env's stage counters: an episode counts for a success-rate gate only when it
//! began under the task parameters in force when it ended, so a stage's first block is not
//! made of episodes begun at the stage before.
#![cfg(feature = "native")]

use cojump::config::TaskConfig;
use cojump::core::curriculum::TrainingStats;
use cojump::train::CojumpTraining;
use cojump::trainers::MultiAgentVecEnv;

/// Small deterministic, env- and step-dependent actions `[Robot L, Robot J]`, flat.
fn actions(n: usize, t: usize) -> [Vec<f32>; 2] {
    [0.9, 1.4].map(|k| {
        (0..n)
            .flat_map(|i| {
                (0..12)
                    .map(move |s| 0.5 * ((t as f32) * 0.23 + (i as f32) * 1.3 + s as f32 * k).sin())
            })
            .collect()
    })
}

/// One more block of on-stage episodes, all successes: the gate's next stage is due.
fn force_transition(env: &mut CojumpTraining) {
    let s = *env.stats();
    let before = env.transitions().len();
    env.set_stats(TrainingStats {
        stage_episodes: s.stage_episodes + 10_000,
        stage_successes: s.stage_successes + 10_000,
        ..s
    });
    assert_eq!(env.transitions().len(), before + 1, "one stage per block");
}

#[test]
fn episodes_in_flight_at_a_transition_do_not_count_for_the_new_stage() {
    let mut cfg = TaskConfig::preset("aliengo-go1-base").unwrap();
    // Short episodes: several end between the transitions.
    cfg.env.success.episode_length = 0.3;
    let rate = cfg.curriculum.gravity.schedule.min_success_rate;
    assert!(
        rate > 0.0,
        "the base preset's gravity runs on a success-rate gate"
    );
    let n = 4;
    let mut env = CojumpTraining::new(&cfg, n, 3, 1).unwrap();
    env.reset().unwrap();
    // The number of transitions when each env's episode in flight was reset.
    let mut began = vec![0usize; n];
    let (mut stale, mut fresh) = (0u64, 0u64);
    for t in 0..80 {
        if t == 20 || t == 47 {
            force_transition(&mut env);
        }
        let now = env.transitions().len();
        let before = *env.stats();
        let [l, j] = actions(n, t);
        env.step(&[&l, &j]).unwrap();
        assert_eq!(env.transitions().len(), now, "no success, no transition");
        let s = *env.stats();
        let mut expect = (0u64, 0u64);
        for i in 0..n {
            if env.terminated()[i] || env.truncated()[i] {
                expect.0 += 1;
                if began[i] == now {
                    expect.1 += 1;
                    fresh += 1;
                } else {
                    stale += 1;
                }
                began[i] = now;
            }
        }
        assert_eq!(s.episodes - before.episodes, expect.0, "step {t}");
        assert_eq!(
            s.stage_episodes - before.stage_episodes,
            expect.1,
            "step {t}"
        );
        assert!(s.stage_successes - before.stage_successes <= expect.1);
    }
    // Each transition left at most one stale episode per env, and the envs went on.
    assert!((1..=2 * n as u64).contains(&stale), "stale {stale}");
    assert!(fresh > stale, "fresh {fresh}, stale {stale}");
}
