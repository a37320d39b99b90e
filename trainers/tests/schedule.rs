//! The annealed KL target: with a horizon the KL-adaptive rule lowers the learning rate as
//! the budget ends; without one (or without a final target) nothing changes.

mod common;

use cojump_trainers::{Mode, PpoConfig, Trainer};
use common::PointEnv;

fn config(final_target: Option<f64>) -> PpoConfig {
    PpoConfig {
        mode: Mode::Mappo,
        actor_hidden: vec![16, 8],
        critic_hidden: vec![16],
        rollout: 8,
        seed: 3,
        kl_threshold_final: final_target,
        ..PpoConfig::default()
    }
}

/// Learning rates of agent 0 after each of `n` iterations.
fn rates(cfg: PpoConfig, horizon: Option<u64>, n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut env = PointEnv::new(8, 2, 12, 4);
    let mut t = Trainer::new(cfg, &env).unwrap();
    if let Some(h) = horizon {
        t.set_horizon(h);
    }
    let mut lr = Vec::new();
    let mut progress = Vec::new();
    for _ in 0..n {
        progress.push(t.progress());
        lr.push(t.iterate(&mut env).unwrap().agents[0].lr);
    }
    (lr, progress)
}

#[test]
fn an_annealed_kl_target_lowers_the_rate_towards_the_horizon() {
    let n = 8;
    let (plain, p0) = rates(config(None), Some(n as u64), n);
    let (no_horizon, _) = rates(config(Some(1e-7)), None, n);
    let (annealed, p) = rates(config(Some(1e-7)), Some(n as u64), n);
    // No final target, or no horizon: the skrl rule, the same run.
    assert_eq!(plain, no_horizon);
    assert!(p0[0] == 0.0 && (p[n - 1] - 1.0).abs() < 1e-12, "{p:?}");
    assert!(p.windows(2).all(|w| w[1] > w[0]), "{p:?}");
    // The first update sees the start target, so it matches the plain run's.
    assert_eq!(annealed[0], plain[0]);
    // A target 1e-7 at the end is under any real KL: the rate only falls once the target
    // has moved far enough, and it ends below the plain run's.
    assert!(
        annealed[n - 1] < plain[n - 1],
        "annealed {annealed:?} against plain {plain:?}"
    );
    assert!(
        annealed.windows(2).skip(n / 2).all(|w| w[1] <= w[0]),
        "{annealed:?}"
    );
}
