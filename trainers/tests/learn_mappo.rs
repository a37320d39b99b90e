//! Learning evidence (b): MAPPO solves a two-agent rendezvous that needs coordination.
//!
//! Task (`common::PointEnv` with two agents): both start uniformly in `[-1, 1]²`, each sees
//! only its own position and the time fraction, and both get the shared reward
//! `max(0, 1 − ‖p₀ − p₁‖ / 0.5)` per step (nothing unless they are within 0.5 of each other),
//! 30-step episodes ending by time-out. They must agree on a meeting point without seeing each
//! other. MAPPO's critics see both positions; IPPO's see only their own, so from an agent's
//! point of view the reward looks random. Uniformly random actions score about 1.2 (random
//! starts that happen to be close), the untrained mean actions about the same.
//!
//! The test asserts MAPPO's threshold; IPPO with the same seed and budget is run beside it and
//! only printed (see the trainers' report for the numbers).

mod common;

use cojump_trainers::{Mode, PpoConfig, Trainer};
use common::{eval_mean_return, random_mean_return, PointEnv};

const ENVS: usize = 128;
const HORIZON: u32 = 30;
/// Stated threshold on the mean deterministic return.
const THRESHOLD: f64 = 20.0;
/// Update budget.
const ITERS: usize = 40;

fn config(mode: Mode, seed: u64) -> PpoConfig {
    PpoConfig {
        mode,
        actor_hidden: vec![64, 64],
        critic_hidden: vec![64, 64],
        lr_max: 1e-3,
        seed,
        ..PpoConfig::default()
    }
}

/// Trains `mode` for `ITERS` iterations; returns (eval return every 10 iterations, final).
fn train(mode: Mode, seed: u64) -> (Vec<f64>, f64) {
    let mut env = PointEnv::new(ENVS, 2, HORIZON, 21 + seed);
    let mut trainer = Trainer::new(config(mode, seed), &env).unwrap();
    let mut curve = vec![eval_mean_return(&mut trainer, 512, 2, HORIZON, 7)];
    for it in 1..=ITERS {
        trainer.iterate(&mut env).unwrap();
        if it % 10 == 0 {
            curve.push(eval_mean_return(&mut trainer, 512, 2, HORIZON, 7));
        }
    }
    let last = *curve.last().unwrap();
    (curve, last)
}

#[test]
fn mappo_solves_rendezvous_ippo_reported() {
    let random = random_mean_return(512, 2, HORIZON, 7);
    let (mc, mappo) = train(Mode::Mappo, 3);
    let (ic, ippo) = train(Mode::Ippo, 3);
    let fmt = |c: &[f64]| {
        c.iter()
            .map(|x| format!("{x:.2}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    println!("random actions: {random:.2}");
    println!("MAPPO eval return every 10 iterations: {}", fmt(&mc));
    println!("IPPO  eval return every 10 iterations: {}", fmt(&ic));
    println!("rendezvous after {ITERS} iterations: MAPPO {mappo:.2}, IPPO {ippo:.2} (threshold {THRESHOLD}, random {random:.2})");
    assert!(random < THRESHOLD);
    assert!(
        mappo > THRESHOLD,
        "MAPPO return {mappo:.2} did not pass {THRESHOLD}"
    );
}

/// MAPPO vs IPPO over several seeds (run by hand: `cargo test -p cojump-trainers --test
/// learn_mappo -- --ignored --nocapture`).
#[test]
#[ignore]
fn rendezvous_mappo_vs_ippo_seeds() {
    let mut rows = Vec::new();
    for seed in 1..=6 {
        let (_, m) = train(Mode::Mappo, seed);
        let (_, i) = train(Mode::Ippo, seed);
        println!("seed {seed}: MAPPO {m:.2}, IPPO {i:.2}");
        rows.push((m, i));
    }
    let n = rows.len() as f64;
    let (mm, mi) = (
        rows.iter().map(|r| r.0).sum::<f64>() / n,
        rows.iter().map(|r| r.1).sum::<f64>() / n,
    );
    println!("mean over {n} seeds after {ITERS} iterations: MAPPO {mm:.2}, IPPO {mi:.2}");
}
