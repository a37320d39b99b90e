//! Bad input is refused with typed errors, never a panic.

mod common;

use cojump_trainers::{Mode, MultiAgentVecEnv, PpoConfig, TrainError, Trainer};
use common::{Never, PointEnv};

fn small(mode: Mode) -> PpoConfig {
    PpoConfig {
        mode,
        actor_hidden: vec![8],
        critic_hidden: vec![8],
        rollout: 4,
        ..PpoConfig::default()
    }
}

/// Wraps a `PointEnv` and corrupts one of its outputs.
struct Broken {
    inner: PointEnv,
    nan_obs: bool,
    short_state: bool,
    nan_reward: bool,
}

/// `bad` in place of `good` when `spoil` is set.
fn spoiled<'a, T>(spoil: bool, bad: &'a [T], good: &'a [T]) -> &'a [T] {
    if spoil {
        bad
    } else {
        good
    }
}

impl MultiAgentVecEnv for Broken {
    type Error = Never;
    fn num_envs(&self) -> usize {
        self.inner.num_envs()
    }
    fn num_agents(&self) -> usize {
        self.inner.num_agents()
    }
    fn obs_dim(&self, a: usize) -> usize {
        self.inner.obs_dim(a)
    }
    fn state_dim(&self) -> usize {
        self.inner.state_dim()
    }
    fn action_dim(&self, a: usize) -> usize {
        self.inner.action_dim(a)
    }
    fn reset(&mut self) -> Result<(), Never> {
        self.inner.reset()
    }
    fn step(&mut self, actions: &[&[f32]]) -> Result<(), Never> {
        self.inner.step(actions)
    }
    fn obs(&self, a: usize) -> &[f32] {
        spoiled(self.nan_obs, &[f32::NAN; 24], self.inner.obs(a))
    }
    fn state(&self) -> &[f32] {
        let s = self.inner.state();
        if self.short_state {
            &s[..s.len() - 1]
        } else {
            s
        }
    }
    fn rewards(&self, a: usize) -> &[f64] {
        spoiled(self.nan_reward, &[f64::NAN; 8], self.inner.rewards(a))
    }
    fn terminated(&self) -> &[bool] {
        self.inner.terminated()
    }
    fn truncated(&self) -> &[bool] {
        self.inner.truncated()
    }
    fn final_obs(&self, a: usize, e: usize) -> Option<&[f32]> {
        self.inner.final_obs(a, e)
    }
    fn final_state(&self, e: usize) -> Option<&[f32]> {
        self.inner.final_state(e)
    }
}

#[test]
fn refuses_bad_configs_and_envs() {
    let env = PointEnv::new(8, 2, 10, 1);
    let e = Trainer::new(small(Mode::Ppo), &env).unwrap_err();
    assert!(matches!(e, TrainError::Config { field: "mode", .. }), "{e}");
    // One bad field each, on an otherwise valid config.
    let bad: [fn(&mut PpoConfig); 8] = [
        |c| c.gamma = 2.0,
        |c| c.learning_rate = f64::NAN,
        |c| c.rollout = 0,
        |c| c.minibatches = 1000,
        |c| c.actor_hidden = vec![0],
        |c| c.ratio_clip = -1.0,
        |c| c.log_std_min = 3.0,
        |c| c.threads = 0,
    ];
    for spoil in bad {
        let mut cfg = small(Mode::Mappo);
        spoil(&mut cfg);
        let e = Trainer::new(cfg, &env).unwrap_err();
        assert!(matches!(e, TrainError::Config { .. }), "{e}");
        println!("{e}");
    }

    let mut t = Trainer::new(small(Mode::Mappo), &env).unwrap();
    let mut out = vec![0.0; 4];
    assert!(matches!(
        t.act_mean(0, &[0.0; 5], &mut out),
        Err(TrainError::Shape { .. })
    ));
    assert!(matches!(
        t.act_mean(0, &[0.0; 6], &mut out[..3]),
        Err(TrainError::Shape { .. })
    ));
    assert!(matches!(
        t.act_mean(0, &[f32::NAN; 6], &mut out),
        Err(TrainError::NonFinite { .. })
    ));
    assert!(matches!(
        t.act_mean(5, &[0.0; 6], &mut out),
        Err(TrainError::Shape { .. })
    ));
    assert!(t.export_policy(9).is_err());

    let mk = |nan_obs, short_state, nan_reward| Broken {
        inner: PointEnv::new(8, 2, 10, 1),
        nan_obs,
        short_state,
        nan_reward,
    };
    let mut b = mk(true, false, false);
    let e = t.iterate(&mut b).unwrap_err();
    assert!(matches!(e, TrainError::NonFinite { .. }), "{e}");
    let mut b = mk(false, true, false);
    let e = t.iterate(&mut b).unwrap_err();
    assert!(matches!(e, TrainError::Shape { .. }), "{e}");
    let mut b = mk(false, false, true);
    let e = t.iterate(&mut b).unwrap_err();
    assert!(matches!(e, TrainError::NonFinite { .. }), "{e}");
    // Another env size is refused before anything runs.
    let mut other = PointEnv::new(4, 2, 10, 1);
    assert!(matches!(
        t.iterate(&mut other),
        Err(TrainError::Config { .. })
    ));
    // And the trainer still works on a good env.
    let mut good = PointEnv::new(8, 2, 10, 1);
    t.iterate(&mut good).unwrap();
}
