//! Learning, end to end, in CI: MAPPO on the default preset learns the first-stage Co-jump
//! (gravity 7 m/s², the 0.8 m platform straight ahead, Robot J dropped upright from 1.0 m,
//! every randomisation row on) from scratch within a small budget.
//!
//! The default preset's trainer (`[train]`: 256 envs × 16 steps, the `cpu` network, the PPO
//! settings of `[train.ppo]`) for 300 iterations, 1.23 M samples; the success rate of the
//! episodes of the last 50 iterations must reach 5 %. Measured on the 2-core machine (seed 0):
//! the first successes at 0.53 M samples, 33 % over iterations 250–300 (the earlier default,
//! with an entropy bonus and 5 epochs: 0.6 M and 24 % over 200–325); the paper's literal
//! reading stays at 0 % after 2.6 M (README, "Learning"). About 7 minutes on 2 cores with the earlier
//! default, longer with 8 epochs (the update costs 1.6× per iteration); `cargo test --release
//! --test learn_cojump -- --nocapture` prints the curve.

use cojump::cli::train::TrainSettings;
use cojump::config::TaskConfig;
use cojump::train::CojumpTraining;
use cojump::trainers::{MultiAgentVecEnv, Trainer};

#[test]
fn mappo_learns_the_first_stage_co_jump_within_1_25_million_samples() {
    let task = TaskConfig::preset("aliengo-go1-base").unwrap();
    let (settings, mut config) = TrainSettings::from_config(&task).unwrap();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get().min(2));
    config.seed = 0;
    config.threads = threads;
    let mut env = CojumpTraining::new(&task, settings.envs, 0, threads).unwrap();
    let mut trainer = Trainer::new(config, &env).unwrap();
    env.reset().unwrap();
    assert!(env.stagger().unwrap());
    let (iterations, window) = (300, 50);
    let (mut episodes, mut successes) = (0usize, 0usize);
    for it in 1..=iterations {
        let st = trainer.iterate(&mut env).unwrap();
        let summary = env.take_summary();
        if it > iterations - window {
            episodes += summary.episodes.len();
            successes += summary.episodes.iter().filter(|m| m.success).count();
        }
        if it % 25 == 0 {
            eprintln!(
                "it {it}: {} samples, {:.0} samples/s, {} successes so far, {}",
                st.total_samples,
                st.samples_per_s,
                env.stats().successes,
                env.curriculum_line()
            );
        }
    }
    let rate = successes as f64 / episodes.max(1) as f64;
    eprintln!("success over the last {window} iterations: {successes}/{episodes} = {rate:.3}");
    assert!(episodes > 500, "{episodes} episodes");
    assert!(rate >= 0.05, "success rate {rate:.3} after 1.23 M samples");
}
