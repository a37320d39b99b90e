//! Checkpoints: bit-exact resume, and refusals of truncated, corrupt and mismatched files; a
//! run's numbers do not depend on its thread count.

mod common;

use cojump_trainers::{CheckpointError, Mode, PpoConfig, TrainError, Trainer};
use common::PointEnv;

fn config(mode: Mode) -> PpoConfig {
    PpoConfig {
        mode,
        actor_hidden: vec![16, 8],
        critic_hidden: vec![16],
        rollout: 8,
        seed: 9,
        ..PpoConfig::default()
    }
}

fn tmpdir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("cojump-trainers-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn params(t: &Trainer) -> Vec<Vec<f32>> {
    t.agents()
        .iter()
        .flat_map(|a| {
            [
                a.actor.params().to_vec(),
                a.critic.params().to_vec(),
                a.log_std.clone(),
            ]
        })
        .collect()
}

/// Drops the wall-clock fields, which differ run to run.
fn learned(s: &cojump_trainers::IterStats) -> String {
    let mut s = s.clone();
    s.samples_per_s = 0.0;
    s.time_env_s = 0.0;
    s.time_inference_s = 0.0;
    s.time_update_s = 0.0;
    serde_json::to_string(&s).unwrap()
}

#[test]
fn resume_is_bit_exact() {
    let dir = tmpdir("resume");
    let path = dir.join("ckpt.safetensors");
    for mode in [Mode::Mappo, Mode::Ippo] {
        // Uninterrupted: 6 iterations.
        let mut env = PointEnv::new(8, 2, 12, 4);
        let mut a = Trainer::new(config(mode), &env).unwrap();
        let full: Vec<String> = (0..6)
            .map(|_| learned(&a.iterate(&mut env).unwrap()))
            .collect();

        // 3 + save + load into a fresh trainer (and a fresh env restored from `extra`) + 3.
        let mut env = PointEnv::new(8, 2, 12, 4);
        let mut b = Trainer::new(config(mode), &env).unwrap();
        let mut split: Vec<String> = (0..3)
            .map(|_| learned(&b.iterate(&mut env).unwrap()))
            .collect();
        // The env (with its u128 RNG) travels as a JSON string in `extra`.
        let env_json = serde_json::to_string(&env).unwrap();
        b.save(&path, &serde_json::json!({ "env": env_json }))
            .unwrap();
        drop(b);
        let mut env2 = PointEnv::new(8, 2, 12, 1234);
        let mut c = Trainer::new(
            PpoConfig {
                seed: 77,
                ..config(mode)
            },
            &env2,
        )
        .unwrap();
        let extra = c.load(&path).unwrap();
        env2 = serde_json::from_str(extra["env"].as_str().unwrap()).unwrap();
        assert_eq!(c.iteration(), 3);
        split.extend((0..3).map(|_| learned(&c.iterate(&mut env2).unwrap())));
        assert_eq!(full, split, "{mode:?}: stats differ after resume");
        assert_eq!(
            params(&a),
            params(&c),
            "{mode:?}: parameters differ after resume"
        );

        // The stored-config constructor gives the same trainer.
        let (d, _) = Trainer::from_checkpoint(&path, &env, 1).unwrap();
        assert_eq!(d.iteration(), 3);
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_trainer_of_other_settings_continues_under_its_own() {
    let dir = tmpdir("other-settings");
    let path = dir.join("ckpt.safetensors");
    let mut env = PointEnv::new(8, 2, 12, 4);
    let mut a = Trainer::new(config(Mode::Mappo), &env).unwrap();
    for _ in 0..3 {
        a.iterate(&mut env).unwrap();
    }
    a.save(&path, &serde_json::json!({})).unwrap();
    let lr = a.agents().iter().map(|g| g.lr).fold(0.0, f64::max);
    // Bounds above every stored rate: each is clamped into them; the scalers keep their
    // statistics under this trainer's clamps.
    let (lo, hi) = (lr * 2.0, lr * 4.0);
    let other = PpoConfig {
        scaler_clip: 3.0,
        value_scaler_clip: 7.0,
        lr_min: lo,
        lr_max: hi,
        learning_rate: lo,
        ..config(Mode::Mappo)
    };
    let mut b = Trainer::new(other, &env).unwrap();
    b.load(&path).unwrap();
    for (x, y) in a.agents().iter().zip(b.agents()) {
        assert_eq!(y.lr, lo);
        assert_eq!((y.obs_scaler.clip, y.value_scaler.clip), (3.0, 7.0));
        assert_eq!(x.obs_scaler.mean, y.obs_scaler.mean);
        assert_eq!(x.value_scaler.var, y.value_scaler.var);
    }
    assert_eq!(b.state_scaler().clip, 3.0);
    assert_eq!(b.state_scaler().mean, a.state_scaler().mean);
    b.set_learning_rate(hi * 10.0);
    assert!(b.agents().iter().all(|g| g.lr == hi));
    // The same settings: everything as saved.
    let mut c = Trainer::new(config(Mode::Mappo), &env).unwrap();
    c.load(&path).unwrap();
    for (x, y) in a.agents().iter().zip(c.agents()) {
        assert_eq!(x.lr, y.lr);
        assert_eq!(x.obs_scaler.clip, y.obs_scaler.clip);
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn two_threads_give_the_one_thread_run() {
    // 64 envs × 32 steps in 2 minibatches: 1 024-row minibatches, where a weight-gradient GEMM
    // split over two threads would round differently.
    for mode in [Mode::Mappo, Mode::Ippo] {
        let run = |threads: usize| {
            let mut env = PointEnv::new(64, 2, 12, 4);
            let cfg = PpoConfig {
                rollout: 32,
                minibatches: 2,
                threads,
                ..config(mode)
            };
            let mut t = Trainer::new(cfg, &env).unwrap();
            let stats: Vec<String> = (0..3)
                .map(|_| learned(&t.iterate(&mut env).unwrap()))
                .collect();
            (stats, params(&t))
        };
        let one = run(1);
        let two = run(2);
        assert_eq!(
            one.0, two.0,
            "{mode:?}: stats differ between 1 and 2 threads"
        );
        assert_eq!(
            one.1, two.1,
            "{mode:?}: parameters differ between 1 and 2 threads"
        );
    }
}

fn expect_err(r: Result<serde_json::Value, TrainError>) -> CheckpointError {
    match r {
        Err(TrainError::Checkpoint(e)) => e,
        other => panic!("expected a checkpoint error, got {other:?}"),
    }
}

#[test]
fn refuses_bad_checkpoints() {
    let dir = tmpdir("refuse");
    let path = dir.join("ckpt.safetensors");
    let mut env = PointEnv::new(8, 2, 12, 4);
    let mut t = Trainer::new(config(Mode::Mappo), &env).unwrap();
    t.iterate(&mut env).unwrap();
    t.save(&path, &serde_json::json!({"stage": 2})).unwrap();
    let good = std::fs::read(&path).unwrap();
    let before = params(&t);

    // Truncated.
    let p = dir.join("truncated.safetensors");
    std::fs::write(&p, &good[..good.len() / 2]).unwrap();
    let e = expect_err(t.load(&p));
    assert!(
        matches!(
            e,
            CheckpointError::Truncated(_) | CheckpointError::Corrupt(_)
        ),
        "{e}"
    );
    println!("truncated: {e}");
    std::fs::write(&p, &good[..5]).unwrap();
    let e = expect_err(t.load(&p));
    assert!(matches!(e, CheckpointError::Truncated(_)), "{e}");

    // A flipped byte in the tensor data: checksum.
    let p = dir.join("corrupt.safetensors");
    let mut bad = good.clone();
    let k = bad.len() - 10;
    bad[k] ^= 0x40;
    std::fs::write(&p, &bad).unwrap();
    let e = expect_err(t.load(&p));
    assert!(
        matches!(&e, CheckpointError::Corrupt(m) if m.contains("checksum")),
        "{e}"
    );
    println!("corrupt: {e}");
    // Garbage.
    std::fs::write(&p, b"this is not a checkpoint at all, not even close").unwrap();
    let e = expect_err(t.load(&p));
    assert!(
        matches!(
            e,
            CheckpointError::Corrupt(_) | CheckpointError::Truncated(_)
        ),
        "{e}"
    );
    // Missing file.
    let e = expect_err(t.load(dir.join("missing.safetensors")));
    assert!(matches!(e, CheckpointError::Io { .. }), "{e}");

    // Mismatches, each naming its field.
    let cases: Vec<(PpoConfig, PointEnv, &str)> = vec![
        (config(Mode::Ippo), PointEnv::new(8, 2, 12, 4), "mode"),
        (
            PpoConfig {
                actor_hidden: vec![16, 9],
                ..config(Mode::Mappo)
            },
            PointEnv::new(8, 2, 12, 4),
            "agent 0 actor sizes",
        ),
        (
            PpoConfig {
                critic_hidden: vec![8],
                ..config(Mode::Mappo)
            },
            PointEnv::new(8, 2, 12, 4),
            "agent 0 critic sizes",
        ),
        (config(Mode::Mappo), PointEnv::new(4, 2, 12, 4), "num_envs"),
        (config(Mode::Ppo), PointEnv::new(8, 1, 12, 4), "mode"),
    ];
    for (cfg, env, field) in cases {
        let mut other = Trainer::new(cfg, &env).unwrap();
        let e = expect_err(other.load(&path));
        match &e {
            CheckpointError::Mismatch { field: f, .. } => assert_eq!(f, field, "{e}"),
            _ => panic!("expected a mismatch on {field}, got {e}"),
        }
        println!("mismatch: {e}");
    }
    let mut one = Trainer::new(config(Mode::Ippo), &PointEnv::new(8, 1, 12, 4)).unwrap();
    let e = expect_err(one.load(&path));
    assert!(matches!(e, CheckpointError::Mismatch { .. }), "{e}");

    // Nothing changed by the refusals; the good file still loads.
    assert_eq!(params(&t), before);
    assert_eq!(t.load(&path).unwrap(), serde_json::json!({"stage": 2}));
    // No temp files left behind by the atomic write.
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
        .collect();
    assert!(left.is_empty());
    std::fs::remove_dir_all(&dir).ok();
}
