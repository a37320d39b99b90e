//! Learning evidence (a): single-agent PPO drives a point mass to the origin.
//!
//! Task (`common::PointEnv` with one agent): position uniform in `[-1, 1]²`, velocity command
//! clipped to ±1 × 0.15 per step, reward `−‖p‖` per step, 30-step episodes ending by time-out
//! (bootstrapped). A policy that heads straight for the origin and stops there scores about
//! about −1.6; uniformly random actions score about −25, the untrained policy's mean action −21.
//! Config: the paper's defaults except [64, 64] networks and `lr_max` 1e-3.

mod common;

use cojump_trainers::{Mode, PpoConfig, Trainer};
use common::{eval_mean_return, random_mean_return, PointEnv};

const ENVS: usize = 64;
const HORIZON: u32 = 30;
/// Stated threshold on the mean deterministic return (random: ≈ −24).
const THRESHOLD: f64 = -4.0;
/// Bound on the updates allowed.
const MAX_ITERS: usize = 60;

#[test]
fn ppo_learns_point_mass_to_goal() {
    let config = PpoConfig {
        mode: Mode::Ppo,
        actor_hidden: vec![64, 64],
        critic_hidden: vec![64, 64],
        seed: 1,
        // skrl's upper bound 1e-2 lets the KL rule climb 20× on 1k-sample updates, where
        // Adam at 1e-2 diverges; the paper's runs use 65k-sample updates.
        lr_max: 1e-3,
        ..PpoConfig::default()
    };
    let mut env = PointEnv::new(ENVS, 1, HORIZON, 11);
    let mut trainer = Trainer::new(config, &env).unwrap();
    let random = random_mean_return(256, 1, HORIZON, 5);
    let before = eval_mean_return(&mut trainer, 256, 1, HORIZON, 5);
    println!("random policy return {random:.2}, untrained mean-action return {before:.2}");
    let mut reached = None;
    let mut last = before;
    for it in 1..=MAX_ITERS {
        let s = trainer.iterate(&mut env).unwrap();
        if it % 5 == 0 {
            last = eval_mean_return(&mut trainer, 256, 1, HORIZON, 5);
            println!(
                "iter {it}: eval return {last:.2}, train episode return {:?}, lr {:.2e}, std {:.3}, kl {:.4}",
                s.agents[0].mean_episode_return, s.agents[0].lr, s.agents[0].std, s.agents[0].kl
            );
            if last > THRESHOLD {
                reached = Some(it);
                break;
            }
        }
    }
    println!("PPO point mass: return {last:.2} (threshold {THRESHOLD}) after {reached:?} iterations; random {random:.2}");
    assert!(
        random < THRESHOLD,
        "the random baseline must not reach the threshold"
    );
    assert!(
        reached.is_some(),
        "PPO did not reach {THRESHOLD} within {MAX_ITERS} iterations (last {last:.2})"
    );
}
