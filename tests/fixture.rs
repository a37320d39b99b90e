//! A recorded successful Co-jump episode of a trained policy (`tests/fixtures/success-episode.json`,
//! made by `examples/record_fixture.rs`), replayed action for action on the native backend.
//!
//! - Replayed, it still succeeds: the physics, the phases, the commands and the success logic
//!   reproduce the episode the policy was trained on (a regression in any of them breaks it).
//! - Under the default preset the reward ranks the goal first, for each robot: the episode earns
//!   more than standing still (zero actions, the same episode) and more than the same jump with
//!   the platform moved away (identical actions, so a jump as high, that misses).
//! - Under `paper-literal` standing still earns more than the successful jump: the lock the
//!   default preset's reading removes.

use cojump::config::TaskConfig;
use cojump_core::curriculum::TaskParams;
use cojump_core::metrics::{Ending, Outcome as Jump};
use cojump_core::task::env::{CojumpEnv, EnvSettings};
use cojump_native::NativeBackend;
use serde::Deserialize;

#[derive(Deserialize)]
struct Fixture {
    config: String,
    seed: u64,
    env_index: u64,
    episode: u64,
    params: TaskParams,
    actions: Vec<Vec<f32>>,
}

fn fixture() -> Fixture {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/success-episode.json"
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// What one replay gives.
#[derive(Debug)]
struct Outcome {
    returns: [f64; 2],
    success: bool,
    peak: f64,
    steps: usize,
    jump: Jump,
    ending: Option<Ending>,
    landing_offset: Option<[f64; 2]>,
}

/// Replays `actions` (zero actions after they run out, until the episode ends) on `settings`.
fn replay(fx: &Fixture, settings: EnvSettings, actions: &[Vec<f32>]) -> Outcome {
    let cfg = TaskConfig::preset(&fx.config).unwrap();
    let (l, j) = cfg.models().unwrap();
    let mut env =
        CojumpEnv::new(l, j, NativeBackend::new, settings, fx.seed, fx.env_index).unwrap();
    env.set_next_episode(fx.episode);
    env.reset(&fx.params).unwrap();
    let mut returns = [0.0; 2];
    for k in 0.. {
        let row = actions.get(k).cloned().unwrap_or_else(|| vec![0.0; 24]);
        let al: [f32; 12] = row[..12].try_into().unwrap();
        let aj: [f32; 12] = row[12..].try_into().unwrap();
        let out = env.step(&al, &aj).unwrap();
        returns[0] += out.reward_l;
        returns[1] += out.reward_j;
        if out.terminated || out.truncated {
            let m = out.metrics.unwrap();
            return Outcome {
                returns,
                success: m.success,
                peak: m.peak_jumper_height,
                steps: k + 1,
                jump: m.outcome,
                ending: m.ending,
                landing_offset: m.landing_offset,
            };
        }
    }
    unreachable!()
}

#[test]
fn the_recorded_episode_still_succeeds() {
    let fx = fixture();
    let cfg = TaskConfig::preset(&fx.config).unwrap();
    let got = replay(&fx, cfg.env.clone(), &fx.actions);
    assert!(got.success, "{got:?}");
    assert_eq!(
        got.steps,
        fx.actions.len(),
        "the episode ends where it ended"
    );
    assert_eq!(got.jump, Jump::Success);
    assert_eq!(got.ending, Some(Ending::TimeOut), "{got:?}");
    let [along, across] = got.landing_offset.expect("a touchdown");
    assert!(
        along.hypot(across) < cfg.env.success.xy_tolerance,
        "{got:?}"
    );
}

/// The failure breakdown on real episodes: standing still is no jump; the same jump with the
/// platform 1.5 m farther lands short of it, and straight.
#[test]
fn failed_episodes_say_how_they_failed() {
    let fx = fixture();
    let cfg = TaskConfig::preset(&fx.config).unwrap();
    let hit = replay(&fx, cfg.env.clone(), &fx.actions);
    let stand = replay(&fx, cfg.env.clone(), &[]);
    assert_eq!(stand.jump, Jump::NoJump, "{stand:?}");
    assert_eq!(stand.landing_offset, None);
    assert!(stand.ending.is_some());
    let mut far = cfg.env.clone();
    far.target_standoff += 1.5;
    let miss = replay(&fx, far, &fx.actions);
    assert_eq!(miss.jump, Jump::MissedShort, "{miss:?}");
    let [hit_along, hit_across] = hit.landing_offset.unwrap();
    let [along, across] = miss.landing_offset.unwrap();
    // The miss comes down on the ground, the platform's height below where the hit met its
    // top: it travels on as it falls, so it is short by less than the 1.5 m the platform moved.
    let short_by = hit_along - along;
    assert!((0.3..1.5).contains(&short_by), "short by {short_by} m");
    assert!(
        (across - hit_across).abs() < 0.2,
        "{across} against {hit_across}"
    );
}

#[test]
fn the_default_reward_ranks_the_successful_jump_first() {
    let fx = fixture();
    let cfg = TaskConfig::preset(&fx.config).unwrap();
    let success = replay(&fx, cfg.env.clone(), &fx.actions);
    let stand = replay(&fx, cfg.env.clone(), &[]);
    let mut far = cfg.env.clone();
    far.target_standoff += 1.5;
    let miss = replay(&fx, far, &fx.actions);
    assert!(success.success && !stand.success && !miss.success);
    assert!(
        (miss.peak - success.peak).abs() < 0.02,
        "the miss is the same jump: peaks {} and {}",
        miss.peak,
        success.peak
    );
    for (r, name) in ["launcher", "jumper"].iter().enumerate() {
        assert!(
            success.returns[r] > stand.returns[r] && success.returns[r] > miss.returns[r],
            "{name}: success {:.1}, standing {:.1}, miss {:.1}",
            success.returns[r],
            stand.returns[r],
            miss.returns[r]
        );
    }
}

#[test]
fn the_paper_read_literally_pays_more_for_standing_still() {
    let fx = fixture();
    let paper = TaskConfig::preset("paper-literal").unwrap();
    // The same episode under the literal table (its 10 s episodes: zeros after the actions).
    let success = replay(&fx, paper.env.clone(), &fx.actions);
    let stand = replay(&fx, paper.env.clone(), &[]);
    assert!(
        stand
            .returns
            .iter()
            .zip(&success.returns)
            .any(|(s, j)| s > j),
        "standing {:?}, jump {:?}",
        stand.returns,
        success.returns
    );
}
