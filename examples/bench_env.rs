//! Benchmark of the Co-jump environment with random actions — policy steps per second at 64 and
//! 1024 envs on 1 and 2 threads, memory per env, where one thread's time goes (physics
//! substeps, the per-episode world rebuild, task code) — and of the whole MAPPO loop (rollout +
//! update) at the paper's network and at [256, 128, 64], 1 and 2 threads, split into physics,
//! task code, inference and update.
//!
//! ```text
//! taskset -c 0,1 cargo run --release --example bench_env       # everything
//! cargo run --release --example bench_env -- --quick           # a short smoke run
//! ```
//!
//! The split wraps the native backend in a [`PhysicsBackend`] that times its `step` calls and
//! times the factory (the world rebuilt at every reset); the task share is the rest of
//! `CojumpEnv::step` (actuators, phases, rewards, metrics, observations).

use std::time::Instant;

use cojump::cli::bench::alloc::{live_bytes, mark_installed, CountingAlloc};
use cojump::cli::bench::timed::{timed_factory, PhysicsClock, Timed};
use cojump::config::TaskConfig;
use cojump::core::backend::Scene;
use cojump::core::curriculum::TaskParams;
use cojump::core::randomization::EpisodeRng;
use cojump::core::task::env::CojumpEnv;
use cojump::core::task::observation::ACTION_DIM;
use cojump::core::Model;
use cojump::native::NativeBackend;
use cojump::train::CojumpTraining;
use cojump::trainers::{Mode, MultiAgentVecEnv, PpoConfig, Trainer};
use cojump::vec_env::VecEnv;

// The binary's counting allocator and timed backend (`cojump bench` uses the same ones).
#[global_allocator]
static ALLOC: CountingAlloc = CountingAlloc;

fn random_actions(rngs: &mut [EpisodeRng], out: &mut [[f32; ACTION_DIM]]) {
    for (r, a) in rngs.iter_mut().zip(out.iter_mut()) {
        *a = std::array::from_fn(|_| r.uniform(-1.0, 1.0) as f32);
    }
}

/// Policy steps per second of a `VecEnv` of `n` envs on `threads` threads.
fn throughput(
    cfg: &TaskConfig,
    l: &Model,
    j: &Model,
    n: usize,
    threads: usize,
    steps: usize,
) -> f64 {
    let mut venv = VecEnv::new(l, j, &cfg.env, n, 1, threads).expect("vec env");
    let params = TaskParams::default();
    venv.reset_all(&params).expect("reset");
    let mut rngs: Vec<EpisodeRng> = (0..n).map(|i| EpisodeRng::new(9, i as u64, 0)).collect();
    let mut al = vec![[0.0f32; ACTION_DIM]; n];
    let mut aj = vec![[0.0f32; ACTION_DIM]; n];
    // Warm-up: past the first episode starts.
    for _ in 0..5 {
        random_actions(&mut rngs, &mut al);
        random_actions(&mut rngs, &mut aj);
        venv.step(&al, &aj).expect("step");
    }
    let t = Instant::now();
    for _ in 0..steps {
        random_actions(&mut rngs, &mut al);
        random_actions(&mut rngs, &mut aj);
        venv.step(&al, &aj).expect("step");
    }
    (n * steps) as f64 / t.elapsed().as_secs_f64()
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let cfg = TaskConfig::preset("aliengo-go1-base").expect("preset");
    let (l, j) = cfg.models().expect("models");
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());

    // Memory per env: live heap bytes of a VecEnv of 256 envs (after its first reset, so that
    // the per-episode world is built), divided by 256.
    mark_installed();
    let live = || live_bytes().expect("counting allocator installed");
    let before = live();
    let mut venv = VecEnv::new(&l, &j, &cfg.env, 256, 1, 1).expect("vec env");
    venv.reset_all(&TaskParams::default()).expect("reset");
    let per_env = (live() - before) as f64 / 256.0;
    drop(venv);

    // One thread's split, on 16 envs stepped one after another.
    let clock = PhysicsClock::new();
    let factory = timed_factory(|s: &Scene| NativeBackend::new(s), clock.clone());
    let mut envs: Vec<CojumpEnv<Timed<NativeBackend>>> = (0..16)
        .map(|i| {
            CojumpEnv::new(l.clone(), j.clone(), factory.clone(), cfg.env.clone(), 1, i)
                .expect("env")
        })
        .collect();
    let params = TaskParams::default();
    for e in &mut envs {
        e.reset(&params).expect("reset");
    }
    let mut rng = EpisodeRng::new(3, 0, 0);
    let split_steps = if quick { 100 } else { 1500 };
    clock.reset();
    let mut reset_total = 0u64;
    let mut resets = 0u64;
    let t = Instant::now();
    for _ in 0..split_steps {
        for e in &mut envs {
            let al: [f32; 12] = std::array::from_fn(|_| rng.uniform(-1.0, 1.0) as f32);
            let aj: [f32; 12] = std::array::from_fn(|_| rng.uniform(-1.0, 1.0) as f32);
            let o = e.step(&al, &aj).expect("step");
            if o.terminated || o.truncated {
                let r = Instant::now();
                e.reset(&params).expect("reset");
                reset_total += r.elapsed().as_nanos() as u64;
                resets += 1;
            }
        }
    }
    let total = t.elapsed().as_nanos() as f64;
    let steps = (split_steps * envs.len()) as f64;
    let physics = clock.step_s() * 1e9;
    let rebuild = clock.build_s() * 1e9;
    let reset_other = reset_total as f64 - rebuild;
    let task = total - physics - reset_total as f64;

    println!("# Co-jump env, Aliengo–Go1, random actions in [-1, 1], native backend ({cores} cores seen)");
    println!();
    println!("| envs | threads | policy steps/s | µs per env step |");
    println!("|---:|---:|---:|---:|");
    let sizes: &[usize] = if quick { &[64] } else { &[64, 1024] };
    for &n in sizes {
        for threads in [1, 2] {
            if threads > cores {
                println!("| {n} | {threads} | (only {cores} core) | |");
                continue;
            }
            let steps = if quick { 20 } else { (64_000 / n).max(60) };
            let sps = throughput(&cfg, &l, &j, n, threads, steps);
            println!(
                "| {n} | {threads} | {sps:.0} | {:.1} |",
                1e6 / sps * threads as f64
            );
        }
    }
    println!();
    println!(
        "memory per env: {:.1} KiB (live heap of 256 envs after reset / 256)",
        per_env / 1024.0
    );
    println!();
    println!(
        "one thread, {} env steps ({} episode resets): {:.1} µs per env step",
        steps as u64,
        resets,
        total / steps / 1e3
    );
    println!("| share | µs per env step | % |");
    println!("|---|---:|---:|");
    for (name, ns) in [
        ("physics (4 substeps: dynamics, contacts, solver)", physics),
        (
            "episode reset: world rebuild (backend construction)",
            rebuild,
        ),
        (
            "episode reset: randomisation, placement, commands",
            reset_other,
        ),
        (
            "task code (PD, phases, rewards, metrics, observations)",
            task,
        ),
    ] {
        println!(
            "| {name} | {:.2} | {:.1} |",
            ns / steps / 1e3,
            100.0 * ns / total
        );
    }

    println!();
    println!("# MAPPO loop (rollout 16 × envs, 5 epochs × 4 minibatches), Aliengo–Go1");
    println!();
    println!(
        "| network | envs | threads | samples/s | physics % | task % | inference % | update % |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|");
    let nets: [(&str, Vec<usize>); 2] = [
        ("[512, 512, 256, 128]", vec![512, 512, 256, 128]),
        ("[256, 128, 64]", vec![256, 128, 64]),
    ];
    let envs_n = if quick { 16 } else { 64 };
    let iters = if quick { 1 } else { 4 };
    for (name, hidden) in &nets {
        for threads in [1usize, 2] {
            if threads > cores {
                continue;
            }
            let phys = PhysicsClock::new();
            let p2 = phys.clone();
            let venv =
                VecEnv::with_factory(&l, &j, &cfg.env, envs_n, 1, threads, move |s: &Scene| {
                    Ok(Timed::new(NativeBackend::new(s)?, p2.clone()))
                })
                .expect("vec env");
            let mut env = CojumpTraining::from_vec_env(venv, &cfg).expect("training env");
            let ppo = PpoConfig {
                mode: Mode::Mappo,
                actor_hidden: hidden.clone(),
                critic_hidden: hidden.clone(),
                threads,
                ..PpoConfig::default()
            };
            let mut trainer = Trainer::new(ppo, &env).expect("trainer");
            env.reset().expect("reset");
            trainer.iterate(&mut env).expect("warm-up iteration");
            phys.reset();
            let (mut t_env, mut t_inf, mut t_upd, mut samples) = (0.0, 0.0, 0.0, 0u64);
            let t = Instant::now();
            for _ in 0..iters {
                let st = trainer.iterate(&mut env).expect("iteration");
                t_env += st.time_env_s;
                t_inf += st.time_inference_s;
                t_upd += st.time_update_s;
                samples += (envs_n * 16) as u64;
            }
            let wall = t.elapsed().as_secs_f64();
            // Physics is timed inside the env threads: per thread, so divide by the count.
            let t_phys = (phys.step_s() / threads as f64).min(t_env);
            let pct = |x: f64| 100.0 * x / wall;
            println!(
                "| {name} | {envs_n} | {threads} | {:.0} | {:.0} | {:.0} | {:.0} | {:.0} |",
                samples as f64 / wall,
                pct(t_phys),
                pct(t_env - t_phys),
                pct(t_inf),
                pct(t_upd)
            );
        }
    }
}
