//! Resuming a Co-jump training run is bit-for-bit: the envs' episodes in flight are replayed
//! from the checkpoint's records (every hidden env state comes back), the CLI's log rows and
//! final checkpoint equal an uninterrupted run's, and a checkpoint of another setup is refused.
#![cfg(feature = "native")]

mod common;

use std::path::{Path, PathBuf};

use cojump::config::TaskConfig;
use cojump::core::backend::PhysicsBackend;
use cojump::train::{CojumpTraining, EnvCheckpoint, TrainingEnvError};
use cojump::trainers::MultiAgentVecEnv;
use serde_json::Value;

fn config(episode_length: f64) -> TaskConfig {
    let mut c = TaskConfig::preset("aliengo-go1-base").unwrap();
    c.env.success.episode_length = episode_length;
    c
}

/// Small deterministic, env- and step-dependent actions `[Robot L, Robot J]`, flat.
fn actions(n: usize, t: usize) -> [Vec<f32>; 2] {
    let f = |i: usize, s: usize, k: f32| {
        0.4 * ((t as f32) * 0.31 + (i as f32) * 1.7 + (s as f32) * k).sin()
    };
    [0.7, 1.3].map(|k| {
        (0..n)
            .flat_map(|i| (0..12).map(move |s| f(i, s, k)))
            .collect()
    })
}

fn step(env: &mut CojumpTraining, t: usize) {
    let [l, j] = actions(env.num_envs(), t);
    env.step(&[&l, &j]).unwrap();
}

/// Everything observable of the envs (floats by their exact Debug text).
fn internals(env: &CojumpTraining) -> Vec<String> {
    let v = env.vec_env();
    (0..v.num_envs())
        .map(|i| {
            let e = v.env(i);
            let o = v.output();
            format!(
                "{:?} {:?} {:?} | {} {} {} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?}",
                o.obs_l[i],
                o.obs_j[i],
                o.state[i],
                e.step_count(),
                e.episodes(),
                e.settle_steps(),
                e.episode_reward_terms(),
                [e.phase(0), e.phase(1)],
                [e.command(0), e.command(1)],
                e.accumulated_pitch(),
                e.success(),
                e.episode_sample(),
                e.target(),
                e.target_yaw(),
                e.backend().q(1),
            )
        })
        .collect()
}

#[test]
fn replay_restores_every_env_exactly() {
    let cfg = config(1.0);
    let n = 3;
    let mut a = CojumpTraining::new(&cfg, n, 11, 1).unwrap();
    a.reset().unwrap();
    for t in 0..30 {
        step(&mut a, t);
    }
    assert!(
        (0..n).any(|i| a.steps_in_flight(i) > 0),
        "the checkpoint must fall inside episodes"
    );
    let ck = a.checkpoint_state();
    let text = serde_json::to_string(&ck).unwrap();
    let ck2: EnvCheckpoint = serde_json::from_str(&text).unwrap();
    assert_eq!(ck2, ck, "the checkpoint survives JSON");

    // Another thread count: results do not depend on it.
    let mut b = CojumpTraining::new(&cfg, n, 11, 2).unwrap();
    b.restore(ck2).unwrap();
    assert_eq!(internals(&b), internals(&a));
    for i in 0..n {
        assert_eq!(b.steps_in_flight(i), a.steps_in_flight(i));
    }
    assert_eq!(b.vec_env().task_params(), a.vec_env().task_params());

    // Both go on identically, through episode ends (metrics, final terms, summaries).
    let _ = a.take_summary();
    for t in 30..110 {
        step(&mut a, t);
        step(&mut b, t);
        assert_eq!(
            format!("{:?}", b.vec_env().output()),
            format!("{:?}", a.vec_env().output()),
            "step {t}"
        );
    }
    assert_eq!(b.stats(), a.stats());
    let (sa, sb) = (a.take_summary(), b.take_summary());
    assert!(!sa.episodes.is_empty());
    assert_eq!(format!("{sb:?}"), format!("{sa:?}"));
    assert_eq!(b.checkpoint_state(), a.checkpoint_state());
}

#[test]
fn restore_refuses_mismatched_checkpoints() {
    let cfg = config(1.0);
    let mut a = CojumpTraining::new(&cfg, 2, 5, 1).unwrap();
    a.reset().unwrap();
    for t in 0..5 {
        step(&mut a, t);
    }
    let ck = a.checkpoint_state();
    let refused = |cfg: &TaskConfig, n: usize, seed: u64, ck: EnvCheckpoint| {
        let mut b = CojumpTraining::new(cfg, n, seed, 1).unwrap();
        b.restore(ck).unwrap_err()
    };

    let e = refused(&cfg, 3, 5, ck.clone());
    assert!(
        matches!(&e, TrainingEnvError::CheckpointMismatch { field, expected, found }
            if *field == "env count" && expected == "3" && found == "2"),
        "{e}"
    );
    let e = refused(&config(2.0), 2, 5, ck.clone());
    assert!(
        matches!(
            &e,
            TrainingEnvError::CheckpointMismatch {
                field: "episode length",
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("100 steps") && e.to_string().contains("50 steps"));
    let e = refused(&cfg, 2, 6, ck.clone());
    assert!(
        matches!(
            &e,
            TrainingEnvError::CheckpointMismatch { field: "seed", .. }
        ),
        "{e}"
    );

    // The checkpoint with `edit` applied to its episodes in flight, refused.
    let corrupted = |edit: fn(&mut EnvCheckpoint)| {
        let mut bad = ck.clone();
        edit(&mut bad);
        refused(&cfg, 2, 5, bad)
    };
    let e = corrupted(|c| c.in_flight.as_mut().unwrap().envs[1].steps += 1);
    assert!(
        matches!(&e, TrainingEnvError::CheckpointCorrupt { env: 1, .. }),
        "{e}"
    );
    let e = corrupted(|c| c.in_flight.as_mut().unwrap().envs[0].actions.insert(0, '!'));
    assert!(
        matches!(&e, TrainingEnvError::CheckpointCorrupt { env: 0, .. }),
        "{e}"
    );
    // Another episode's draws do not reproduce the observations.
    let e = corrupted(|c| c.in_flight.as_mut().unwrap().envs[1].episode += 1);
    assert!(
        matches!(&e, TrainingEnvError::ReplayDiverged { env: 1, .. }),
        "{e}"
    );
    // A checkpoint from before replay (no episodes in flight) still resumes: statistics and
    // curricula restored, every episode restarted.
    let mut old = ck.clone();
    old.in_flight = None;
    old.next_params = None;
    let json = serde_json::to_value(&old).unwrap();
    let old: EnvCheckpoint = serde_json::from_value(json).unwrap();
    let mut b = CojumpTraining::new(&cfg, 2, 5, 1).unwrap();
    b.restore(old).unwrap();
    assert_eq!(b.stats(), &ck.stats);
    assert!((0..2).all(|i| b.steps_in_flight(i) == 0));
}

fn dir(name: &str) -> PathBuf {
    common::scratch("resume", name)
}

/// `common::TINY` (1 s episodes = 50 steps, 8-step rollouts: 4 iterations end inside every
/// episode, 8 go through episode ends) with the checkpoint written only at the end.
fn tiny() -> String {
    common::TINY.replace("checkpoint_every = 1\n", "checkpoint_every = 100\n")
}

const TIMING: [&str; 4] = [
    "samples_per_s",
    "time_env_s",
    "time_inference_s",
    "time_update_s",
];

/// The CSV's data rows without the wall-clock columns.
fn rows_without_timing(p: &Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(p).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for t in TIMING {
        assert!(header.contains(&t), "{t} not in the CSV header");
    }
    lines
        .map(|l| {
            l.split(',')
                .zip(&header)
                .filter(|(_, h)| !TIMING.contains(h))
                .map(|(v, h)| format!("{h}={v}"))
                .collect()
        })
        .collect()
}

/// The `extra` value of a checkpoint file's metadata.
fn checkpoint_extra(p: &Path) -> Value {
    let bytes = std::fs::read(p).unwrap();
    let n = u64::from_le_bytes(bytes[..8].try_into().unwrap()) as usize;
    let header: Value = serde_json::from_slice(&bytes[8..8 + n]).unwrap();
    let meta: Value =
        serde_json::from_str(header["__metadata__"]["cojump"].as_str().unwrap()).unwrap();
    meta["extra"].clone()
}

#[test]
fn cli_resume_continues_bit_for_bit() {
    let d = dir("cli");
    let cfg = d.join("tiny.toml");
    let tiny = tiny();
    assert!(tiny.contains("checkpoint_every = 100"));
    std::fs::write(&cfg, tiny).unwrap();
    let train = |out: &Path, iterations: &str| {
        let extra = ["--iterations", iterations, "--seed", "3", "--quiet"];
        let (code, _, err) = common::train(&cfg, out, &extra);
        assert_eq!(code, 0, "{err}");
    };
    let whole = d.join("whole");
    train(&whole, "8");
    let split = d.join("split");
    train(&split, "4");

    // The checkpoint falls inside episodes: a restart instead of a replay would differ.
    let extra = checkpoint_extra(&split.join("checkpoint.safetensors"));
    let steps: Vec<u64> = extra["in_flight"]["envs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["steps"].as_u64().unwrap())
        .collect();
    assert!(steps.iter().any(|&s| s > 0), "{steps:?}");
    // A run killed after its checkpoint logged rows the resume runs again: they go.
    let csv = split.join("train.csv");
    let mut log = std::fs::read_to_string(&csv).unwrap();
    let last = log.lines().last().unwrap().to_string();
    for it in ["5", "6"] {
        let (_, rest) = last.split_once(',').unwrap();
        log.push_str(&format!("{it},{rest}\n"));
    }
    // Every column name once; a run whose header still repeats `iteration` and `episodes`
    // (older builds) gets today's names on resume (the rows below compare name=value).
    let header = log.lines().next().unwrap().to_string();
    let names: Vec<&str> = header.split(',').collect();
    let unique: std::collections::BTreeSet<&str> = names.iter().copied().collect();
    assert_eq!(unique.len(), names.len(), "repeated names in {header}");
    let older = header
        .replace(",trainer_iteration,", ",iteration,")
        .replace(",rollout_episodes,", ",episodes,");
    assert_ne!(older, header);
    let log = log.replacen(&header, &older, 1);
    std::fs::write(&csv, log).unwrap();

    // No --seed: a resumed run keeps its own.
    let (code, _, err) = common::cojump(&[
        "train",
        "--resume",
        split.to_str().unwrap(),
        "--iterations",
        "8",
        "--threads",
        "1",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");

    let (rw, rs) = (
        rows_without_timing(&whole.join("train.csv")),
        rows_without_timing(&split.join("train.csv")),
    );
    assert_eq!(rw.len(), 8);
    assert_eq!(rs.len(), 8);
    for (k, (a, b)) in rw.iter().zip(&rs).enumerate() {
        assert_eq!(b, a, "CSV row {}", k + 1);
    }
    // Episodes ended after the resume (their metrics and reward terms are in the rows).
    let episodes = |r: &[String]| {
        r[4].strip_prefix("episodes=")
            .unwrap()
            .parse::<u64>()
            .unwrap()
    };
    assert!(episodes(&rs[7]) > episodes(&rs[3]), "{:?}", rs[7]);

    // Weights, optimiser, scalers, RNG and env side: the same file, byte for byte.
    let (cw, cs) = (
        std::fs::read(whole.join("checkpoint.safetensors")).unwrap(),
        std::fs::read(split.join("checkpoint.safetensors")).unwrap(),
    );
    assert!(
        cw == cs,
        "final checkpoints differ ({} vs {} bytes)",
        cw.len(),
        cs.len()
    );
    let _ = std::fs::remove_dir_all(&d);
}
