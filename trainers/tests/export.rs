//! The exported deployment policy (core's pure-math `MlpPolicy`) reproduces the trainer's
//! deterministic actions.

mod common;

use cojump_core::policy::{MlpPolicy, Policy};
use cojump_trainers::{Mode, MultiAgentVecEnv, PpoConfig, Trainer};
use common::PointEnv;

/// A trainer on `env` (16-unit critic, 8-step rollouts) after `iterations` updates, so the
/// normaliser and weights are not at their initial values.
fn trained(
    env: &mut PointEnv,
    mode: Mode,
    actor_hidden: Vec<usize>,
    seed: u64,
    iterations: usize,
) -> Trainer {
    let config = PpoConfig {
        mode,
        actor_hidden,
        critic_hidden: vec![16],
        rollout: 8,
        seed,
        ..PpoConfig::default()
    };
    let mut t = Trainer::new(config, &*env).unwrap();
    for _ in 0..iterations {
        t.iterate(env).unwrap();
    }
    t
}

#[test]
fn exported_policy_matches_trainer_mean_actions() {
    for (mode, agents, hidden) in [
        (Mode::Mappo, 2, vec![64, 32]),
        (Mode::Ppo, 1, vec![512, 512, 256, 128]),
    ] {
        let mut env = PointEnv::new(32, agents, 10, 3);
        let mut t = trained(&mut env, mode, hidden.clone(), 5, 3);
        for a in 0..agents {
            let bytes = t.export_policy(a).unwrap().to_bytes();
            let mut p = MlpPolicy::from_bytes(&bytes).unwrap();
            let obs = env.obs(a).to_vec();
            let mut want = vec![0.0f32; 32 * 2];
            t.act_mean(a, &obs, &mut want).unwrap();
            let mut got = [0.0f32; 2];
            let mut worst = 0.0f32;
            for (row, w) in obs.chunks_exact(3).zip(want.chunks_exact(2)) {
                p.act(row, &mut got).unwrap();
                for d in 0..2 {
                    worst = worst.max((got[d] - w[d]).abs());
                }
            }
            println!("{mode:?} {hidden:?} agent {a}: max |exported − trainer| = {worst:e}");
            assert!(worst <= 1e-6, "exported policy differs by {worst}");
        }
    }
}

#[test]
fn policies_are_read_from_a_checkpoint_without_its_env() {
    let mut env = PointEnv::new(16, 2, 10, 3);
    let t = trained(&mut env, Mode::Mappo, vec![32, 16], 9, 2);
    let dir = std::env::temp_dir().join(format!("cojump-read-policies-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("ck.safetensors");
    t.save(&path, &serde_json::json!({"note": 7})).unwrap();
    let (pols, extra) = cojump_trainers::checkpoint::read_policies(&path).unwrap();
    assert_eq!(extra["note"], 7);
    assert_eq!(pols.len(), 2);
    for (a, p) in pols.iter().enumerate() {
        assert_eq!(
            p.to_bytes(),
            t.export_policy(a).unwrap().to_bytes(),
            "agent {a}"
        );
    }
    // A flipped weight byte is caught by the checksum; a truncated file is refused.
    let mut bytes = std::fs::read(&path).unwrap();
    let k = bytes.len() - 5;
    bytes[k] ^= 0x40;
    std::fs::write(&path, &bytes).unwrap();
    let err = cojump_trainers::checkpoint::read_policies(&path)
        .unwrap_err()
        .to_string();
    assert!(err.contains("checksum") || err.contains("finite"), "{err}");
    std::fs::write(&path, &bytes[..bytes.len() / 2]).unwrap();
    assert!(cojump_trainers::checkpoint::read_policies(&path).is_err());
    let _ = std::fs::remove_dir_all(&dir);
}
