//! The solo jump env, and PPO teaching a Go1 to jump in reduced gravity (about 10 s here, so it
//! runs in CI: learning evidence on the real legged dynamics, not only on toy tasks).

use cojump::solo::{SoloJump, SoloSettings};
use cojump::trainers::{Mode, MultiAgentVecEnv, PpoConfig, Trainer};

fn go1() -> cojump::core::Model {
    cojump::robots::load("go1").unwrap()
}

#[test]
fn standing_still_earns_nothing_and_times_out() {
    let s = SoloSettings {
        episode_length: 0.5,
        init_noise: 0.0,
        ..SoloSettings::default()
    };
    let mut env = SoloJump::new(go1(), s, 3, 1, 1).unwrap();
    env.reset().unwrap();
    let zero = vec![0.0f32; 3 * 12];
    let mut ended = 0;
    for _ in 0..25 {
        env.step(&[&zero]).unwrap();
        for i in 0..3 {
            assert!(env.rewards(0)[i].abs() < 0.05, "{}", env.rewards(0)[i]);
            assert!(!env.terminated()[i], "standing robot fell");
            if env.truncated()[i] {
                ended += 1;
                assert!(env.final_obs(0, i).is_some());
            }
        }
    }
    assert_eq!(ended, 3, "every env times out once at 0.5 s");
    let peaks = env.take_peaks();
    assert_eq!(peaks.len(), 3);
    for p in peaks {
        assert!(
            (p - env.stand_height()).abs() < 0.02,
            "peak {p} vs standing {}",
            env.stand_height()
        );
    }
    assert!(env.step(&[&zero[..5]]).is_err());
    let mut nan = zero.clone();
    nan[4] = f32::NAN;
    assert!(env.step(&[&nan]).is_err());
}

/// PPO from scratch: a Go1 alone at g = 4 m/s² learns to jump its base at least 0.4 m above
/// standing (mean episode peak) within 400 iterations of 64 envs × 16 steps (~400 k samples;
/// measured: 0.42 m at iteration 116, 8 s on 2 cores). Deterministic for a given build.
/// `cargo test --release --test solo_jump -- --nocapture` prints the curve.
#[test]
fn ppo_teaches_a_go1_to_jump_in_reduced_gravity() {
    let s = SoloSettings {
        gravity: 4.0,
        ..SoloSettings::default()
    };
    let mut env = SoloJump::new(go1(), s, 64, 5, 2).unwrap();
    let stand = env.stand_height();
    let cfg = PpoConfig {
        mode: Mode::Ppo,
        actor_hidden: vec![128, 128],
        critic_hidden: vec![128, 128],
        seed: 5,
        threads: 2,
        ..PpoConfig::default()
    };
    let mut trainer = Trainer::new(cfg, &env).unwrap();
    env.reset().unwrap();
    let started = std::time::Instant::now();
    let mut best = 0.0f64;
    let mut first = None;
    for it in 1..=400 {
        let st = trainer.iterate(&mut env).unwrap();
        let peaks = env.take_peaks();
        if peaks.is_empty() {
            continue;
        }
        let mean = peaks.iter().sum::<f64>() / peaks.len() as f64 - stand;
        first.get_or_insert(mean);
        best = best.max(mean);
        if it % 20 == 0 {
            println!(
                "it {it}: mean peak {:.3} m above standing ({} episodes), reward {:.3}, {:.0} samples/s, {:.0} s",
                mean,
                peaks.len(),
                st.agents[0].mean_reward,
                st.samples_per_s,
                started.elapsed().as_secs_f64()
            );
        }
        if mean > 0.4 {
            println!(
                "reached {mean:.3} m at iteration {it} after {:.0} s",
                started.elapsed().as_secs_f64()
            );
            return;
        }
    }
    panic!("best mean peak {best:.3} m above standing (first {first:?}), want > 0.4 m");
}
