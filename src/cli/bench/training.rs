//! `cojump bench --train [--config PRESET] [--backend NAME] [--network paper|cpu|custom]
//! [--envs N] [--threads N[,N…]] [--iterations K] [--json]`: times the whole MAPPO loop
//! (rollout + update, exactly what `cojump train` runs, on the task config's envs, networks
//! and PPO settings) and writes no file.
//!
//! * **Samples/s** over `K` timed iterations, after one untimed warm-up iteration (and the
//!   task's start spread, [`CojumpTraining::stagger`], untimed too).
//! * **The split.** The trainer times its env steps, its inference and its update
//!   ([`IterStats`](cojump_trainers::trainer::IterStats)'s `time_env_s`, `time_inference_s`,
//!   `time_update_s`, the columns of `train.csv`). The env time is split by stepping every
//!   world through a [`Timed`](super::timed::Timed) backend, which adds the time spent in
//!   `step` (and in building the world at each episode reset) to a shared clock. That clock
//!   sums over the env threads, so **physics** is its total divided by the thread count
//!   (capped at the env time): exact on one thread, the ideally parallel share on more (the
//!   threads' waiting for each other then lands in task). **Task** is the rest of the env
//!   time (actuators, phases, rewards, metrics, observations, curricula, replay records);
//!   **other** is the wall time outside the three timers (the trainer's bookkeeping). The
//!   five fractions sum to 1.
//! * **Bare physics**: the random-action scene ([`super::random_scene`]) on the loop's
//!   backend and, where built, on MuJoCo, in env steps per second of the task's substeps
//!   (4 × 5 ms), one world on one thread, timed interleaved; each loop's samples/s is
//!   divided by those rates (issue 12's "loop ≥ 0.5 × MuJoCo's bare physics").
//! * **Memory per env**: live heap bytes counted by the `cojump` binary's global allocator
//!   ([`super::alloc`]) across building the envs (with their first worlds), wrapping them
//!   for training and resetting them, divided by the env count; the trainer (networks,
//!   optimiser, rollout buffers) is reported apart. `null` where the allocator is not the
//!   counting one.

use std::time::Instant;

use cojump_core::backend::{BackendError, PhysicsBackend, Scene};
use cojump_trainers::{MultiAgentVecEnv, PpoConfig, Trainer};
use serde_json::{json, Value};

use super::super::train::{Network, TrainSettings};
use super::super::CliError;
use super::timed::{timed_factory, PhysicsClock};
use super::{alloc, median, random_scene, run_interleaved};
use crate::config::TaskConfig;
use crate::train::CojumpTraining;
use crate::vec_env::VecEnv;

/// Options of `cojump bench --train`.
#[derive(Debug, Clone)]
pub struct TrainBenchArgs {
    /// Task config file or preset.
    pub config: String,
    /// The loop's physics backend (one name).
    pub backend: String,
    /// Network preset (default: the config's `train.network`).
    pub network: Option<Network>,
    /// Env count (default: the config's `train.envs`).
    pub envs: Option<usize>,
    /// Thread counts, one timed loop each, in this order.
    pub threads: Vec<usize>,
    /// Timed iterations per loop (after one warm-up iteration).
    pub iterations: u64,
    /// Substeps per repetition of the bare-physics timing.
    pub substeps: usize,
    /// Repetitions of the bare-physics timing.
    pub reps: usize,
    /// Seed of the envs and the trainer.
    pub seed: u64,
}

/// Parses `--threads`: one count or a comma-separated list, each ≥ 1.
pub fn parse_threads(s: &str) -> Result<Vec<usize>, CliError> {
    let bad = || {
        CliError(format!(
            "--threads {s:?}: expected counts ≥ 1, e.g. 1 or 1,2"
        ))
    };
    let v: Vec<usize> = s
        .split(',')
        .map(|x| x.trim().parse::<usize>().map_err(|_| bad()))
        .collect::<Result<_, _>>()?;
    if v.is_empty() || v.contains(&0) {
        return Err(bad());
    }
    Ok(v)
}

/// Where one timed loop's wall time went, s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopTiming {
    /// Env and trainer threads.
    pub threads: usize,
    /// Samples (env steps × envs) timed.
    pub samples: u64,
    /// Wall time of the timed iterations.
    pub wall_s: f64,
    /// The trainer's `time_env_s` summed.
    pub env_s: f64,
    /// The trainer's `time_inference_s` summed.
    pub inference_s: f64,
    /// The trainer's `time_update_s` summed.
    pub update_s: f64,
    /// Seconds in backend `step` calls, summed over threads.
    pub physics_step_cpu_s: f64,
    /// Seconds building worlds at resets, summed over threads.
    pub physics_build_cpu_s: f64,
}

impl LoopTiming {
    /// Samples per wall second.
    pub fn samples_per_s(&self) -> f64 {
        self.samples as f64 / self.wall_s.max(1e-12)
    }

    /// Physics wall seconds: the clock's total over the thread count, at most the env time.
    pub fn physics_s(&self) -> f64 {
        ((self.physics_step_cpu_s + self.physics_build_cpu_s) / self.threads as f64).min(self.env_s)
    }

    /// The split `[physics, task, inference, update, other]`, s; its sum is the wall time
    /// (or the timers' sum, should it exceed the wall time by rounding).
    pub fn split_s(&self) -> [f64; 5] {
        let physics = self.physics_s();
        let task = (self.env_s - physics).max(0.0);
        let other = (self.wall_s - self.env_s - self.inference_s - self.update_s).max(0.0);
        [physics, task, self.inference_s, self.update_s, other]
    }

    /// [`Self::split_s`] as fractions (summing to 1).
    pub fn fractions(&self) -> [f64; 5] {
        let s = self.split_s();
        let total: f64 = s.iter().sum::<f64>().max(1e-12);
        s.map(|x| x / total)
    }
}

/// Names of [`LoopTiming::split_s`]'s entries.
pub const SPLIT: [&str; 5] = ["physics", "task", "inference", "update", "other"];

/// Live heap bytes of one loop's setup.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Memory {
    /// Envs.
    pub envs: usize,
    /// The `VecEnv` (envs with their first worlds).
    pub vec_env: usize,
    /// Wrapping it for training (curricula, replay logs) and resetting it.
    pub training_env: usize,
    /// The trainer: networks, optimiser state, rollout buffers.
    pub trainer: usize,
}

impl Memory {
    /// Env-side bytes per env (`vec_env + training_env`, over the env count).
    pub fn bytes_per_env(&self) -> f64 {
        (self.vec_env + self.training_env) as f64 / self.envs.max(1) as f64
    }
}

/// Builds the envs and the trainer of `cfg` on `make`'s backend and times `iterations`
/// iterations on `threads` threads.
fn time_loop<B, F>(
    cfg: &TaskConfig,
    settings: &TrainSettings,
    ppo: &PpoConfig,
    threads: usize,
    iterations: u64,
    seed: u64,
    make: F,
) -> Result<(LoopTiming, Option<Memory>), CliError>
where
    B: PhysicsBackend + Send + 'static,
    F: Fn(&Scene) -> Result<B, BackendError> + Clone + Send + Sync + 'static,
{
    let err = |e: &dyn std::fmt::Display| CliError(e.to_string());
    let (l, j) = cfg
        .models()
        .map_err(|(k, r)| CliError(format!("{k}: {r}")))?;
    let clock = PhysicsClock::new();
    let m0 = alloc::live_bytes();
    let venv = VecEnv::with_factory(
        &l,
        &j,
        &cfg.env,
        settings.envs,
        seed,
        threads,
        timed_factory(make, clock.clone()),
    )
    .map_err(|e| err(&e))?;
    let m1 = alloc::live_bytes();
    let mut env = CojumpTraining::from_vec_env(venv, cfg).map_err(|e| err(&e))?;
    env.reset().map_err(|e| err(&e))?;
    let m2 = alloc::live_bytes();
    let mut ppo = ppo.clone();
    ppo.seed = seed;
    ppo.threads = threads;
    let mut trainer = Trainer::new(ppo, &env).map_err(|e| err(&e))?;
    let m3 = alloc::live_bytes();
    let memory = match (m0, m1, m2, m3) {
        (Some(a), Some(b), Some(c), Some(d)) => Some(Memory {
            envs: settings.envs,
            vec_env: b.saturating_sub(a),
            training_env: c.saturating_sub(b),
            trainer: d.saturating_sub(c),
        }),
        _ => None,
    };
    if settings.stagger && !env.stagger().map_err(|e| err(&e))? {
        errln!(
            "note: an episode ended during the zero-action start spread; the envs start in \
             lock-step"
        );
    }
    trainer.iterate(&mut env).map_err(|e| err(&e))?;
    clock.reset();
    let mut t = LoopTiming {
        threads,
        samples: 0,
        wall_s: 0.0,
        env_s: 0.0,
        inference_s: 0.0,
        update_s: 0.0,
        physics_step_cpu_s: 0.0,
        physics_build_cpu_s: 0.0,
    };
    let rows = (env.num_envs() * trainer.config().rollout) as u64;
    let start = Instant::now();
    for _ in 0..iterations {
        let st = trainer.iterate(&mut env).map_err(|e| err(&e))?;
        t.env_s += st.time_env_s;
        t.inference_s += st.time_inference_s;
        t.update_s += st.time_update_s;
        t.samples += rows;
    }
    t.wall_s = start.elapsed().as_secs_f64();
    t.physics_step_cpu_s = clock.step_s();
    t.physics_build_cpu_s = clock.build_s();
    Ok((t, memory))
}

/// Runs `cojump bench --train` and returns its JSON document (and prints tables unless
/// `json_out`). Keys: `config`, `backend`, `network`, `hidden`, `envs`, `rollout`,
/// `iterations`, `samples_per_iteration`; `loops` (one per thread count: `threads`,
/// `samples_per_s`, `seconds` and `fractions` of physics / task / inference / update /
/// other, `physics_step_cpu_s`, `physics_build_cpu_s`, `ratio_to_first_threads`,
/// `over_bare_physics` per backend); `samples_per_s` and `fractions` (the first loop's);
/// `bare_physics` (`scene`, `substeps_per_env_step`, per backend `us_per_substep` and
/// `env_steps_per_s`); `memory` (`bytes_per_env`, `vec_env_bytes_per_env`,
/// `training_env_bytes_per_env`, `trainer_bytes`, `method`; numbers `null` without the
/// counting allocator).
pub fn run(args: &TrainBenchArgs, json_out: bool) -> Result<Value, CliError> {
    if args.backend.contains(',') {
        return Err(CliError(format!(
            "--backend {}: --train times one backend's loop; give one name",
            args.backend
        )));
    }
    if args.threads.is_empty() || args.threads.contains(&0) {
        return Err(CliError("--threads must be ≥ 1".into()));
    }
    if args.iterations == 0 || args.substeps == 0 || args.reps == 0 {
        return Err(CliError(
            "--iterations, --substeps and --repetitions must be ≥ 1".into(),
        ));
    }
    // Refuse an unbuilt backend before building anything.
    let _ = super::backend_factory(&args.backend, "fast")?;
    let cfg = TaskConfig::load(&args.config).map_err(|e| CliError(e.to_string()))?;
    let (mut settings, mut ppo) = TrainSettings::from_config(&cfg)?;
    if args.envs == Some(0) {
        return Err(CliError("--envs must be ≥ 1".into()));
    }
    settings.override_with(&mut ppo, args.envs, args.network);
    if settings.envs * ppo.rollout < ppo.minibatches {
        return Err(CliError(format!(
            "--envs {}: {} samples per iteration for {} minibatches",
            settings.envs,
            settings.envs * ppo.rollout,
            ppo.minibatches
        )));
    }

    // Bare physics first (one world, one thread), interleaved with MuJoCo where built.
    let mut bare_names: Vec<&str> = vec![args.backend.as_str()];
    if cfg!(feature = "mujoco") && args.backend != "mujoco" {
        bare_names.push("mujoco");
    }
    let scene = [random_scene()?];
    let bare = run_interleaved(&bare_names, "fast", &scene, args.substeps, args.reps)?;
    let per_env_step = f64::from(cfg.env.substeps);
    let bare_rates: Vec<(String, f64)> = bare
        .backends
        .iter()
        .zip(&bare.timings)
        .map(|(n, t)| (n.clone(), 1e6 / (per_env_step * t[0].us_per_substep)))
        .collect();

    let mut loops = Vec::new();
    let mut memory = None;
    for &th in &args.threads {
        let (t, m) = with_backend!(args.backend.as_str(), |new| time_loop(
            &cfg,
            &settings,
            &ppo,
            th,
            args.iterations,
            args.seed,
            new
        ))?;
        memory = memory.or(m);
        loops.push(t);
    }
    let first_sps = loops[0].samples_per_s();

    if !json_out {
        print_tables(args, &settings, &ppo, &loops, &bare, &bare_rates, memory);
    }

    let loop_docs: Vec<Value> = loops
        .iter()
        .map(|t| {
            let s = t.split_s();
            let f = t.fractions();
            let obj = |x: [f64; 5]| {
                SPLIT
                    .iter()
                    .zip(x)
                    .map(|(k, v)| (k.to_string(), json!(v)))
                    .collect::<serde_json::Map<_, _>>()
            };
            let mut seconds = obj(s);
            seconds.insert("env".into(), json!(t.env_s));
            seconds.insert("wall".into(), json!(t.wall_s));
            json!({
                "threads": t.threads,
                "samples": t.samples,
                "samples_per_s": t.samples_per_s(),
                "seconds": seconds,
                "fractions": obj(f),
                "physics_step_cpu_s": t.physics_step_cpu_s,
                "physics_build_cpu_s": t.physics_build_cpu_s,
                "ratio_to_first_threads": t.samples_per_s() / first_sps,
                "over_bare_physics": bare_rates.iter()
                    .map(|(n, r)| (n.clone(), json!(t.samples_per_s() / r)))
                    .collect::<serde_json::Map<_, _>>(),
            })
        })
        .collect();
    let mem = memory.map_or_else(
        || {
            json!({
                "bytes_per_env": null,
                "vec_env_bytes_per_env": null,
                "training_env_bytes_per_env": null,
                "trainer_bytes": null,
                "method": "unavailable: this process does not count its allocations",
            })
        },
        |m| {
            json!({
                "bytes_per_env": m.bytes_per_env(),
                "vec_env_bytes_per_env": m.vec_env as f64 / m.envs as f64,
                "training_env_bytes_per_env": m.training_env as f64 / m.envs as f64,
                "trainer_bytes": m.trainer,
                "envs": m.envs,
                "method": "live heap bytes (counting global allocator) of building the envs, \
                           wrapping them for training and resetting them, over the env count; \
                           the trainer apart",
            })
        },
    );
    Ok(json!({
        "mode": "train",
        "config": cfg.name,
        "backend": args.backend,
        "network": network_name(settings.network),
        "hidden": ppo.actor_hidden,
        "critic_hidden": ppo.critic_hidden,
        "envs": settings.envs,
        "rollout": ppo.rollout,
        "iterations": args.iterations,
        "warmup_iterations": 1,
        "samples_per_iteration": settings.envs * ppo.rollout,
        "samples_per_s": first_sps,
        "fractions": loop_docs[0]["fractions"].clone(),
        "loops": loop_docs,
        "bare_physics": {
            "scene": super::RANDOM_SCENE,
            "substeps_per_env_step": cfg.env.substeps,
            "substeps": args.substeps,
            "repetitions": args.reps,
            "backends": bare.backends.iter().enumerate().map(|(b, n)| {
                let t = &bare.timings[b][0];
                json!({
                    "backend": n,
                    "us_per_substep": t.us_per_substep,
                    "us_per_substep_min": t.min(),
                    "us_per_substep_max": t.max(),
                    "env_steps_per_s": bare_rates[b].1,
                    "contacts_mean": t.contacts_mean,
                    "contacts_max": t.contacts_max,
                    "ratio_to_first": median(&bare.ratios[b][0]),
                })
            }).collect::<Vec<_>>(),
        },
        "memory": mem,
    }))
}

/// A network preset's name on the command line.
fn network_name(n: Network) -> &'static str {
    match n {
        Network::Paper => "paper",
        Network::Cpu => "cpu",
        Network::Custom => "custom",
    }
}

fn print_tables(
    args: &TrainBenchArgs,
    settings: &TrainSettings,
    ppo: &PpoConfig,
    loops: &[LoopTiming],
    bare: &super::Interleaved,
    bare_rates: &[(String, f64)],
    memory: Option<Memory>,
) {
    outln!(
        "MAPPO loop: {}, backend {}, network {} {:?}, {} envs × rollout {}, {} timed iterations \
         (+1 warm-up)",
        args.config,
        args.backend,
        network_name(settings.network),
        ppo.actor_hidden,
        settings.envs,
        ppo.rollout,
        args.iterations
    );
    outln!(
        "{:>7} {:>10} {:>15} {:>15} {:>15} {:>15} {:>13} {:>8}",
        "threads",
        "samples/s",
        "physics",
        "task",
        "inference",
        "update",
        "other",
        "× first"
    );
    let first = loops[0].samples_per_s();
    for t in loops {
        let s = t.split_s();
        let f = t.fractions();
        let cell = |i: usize| format!("{:.0} % ({:.2} s)", 100.0 * f[i], s[i]);
        outln!(
            "{:>7} {:>10.0} {:>15} {:>15} {:>15} {:>15} {:>13} {:>8.2}",
            t.threads,
            t.samples_per_s(),
            cell(0),
            cell(1),
            cell(2),
            cell(3),
            cell(4),
            t.samples_per_s() / first
        );
    }
    outln!(
        "bare physics, {} ({} substeps × {} reps, 4 substeps per env step, one world, one \
         thread):",
        super::RANDOM_SCENE,
        args.substeps,
        args.reps
    );
    for (b, (name, rate)) in bare_rates.iter().enumerate() {
        let t = &bare.timings[b][0];
        outln!(
            "  {name:<8} {:.1} µs/substep ({:.1}–{:.1}), {:.1} contacts (max {}), {:.0} env \
             steps/s; loop ÷ this: {}",
            t.us_per_substep,
            t.min(),
            t.max(),
            t.contacts_mean,
            t.contacts_max,
            rate,
            loops
                .iter()
                .map(|l| format!("{:.2} ({} thr)", l.samples_per_s() / rate, l.threads))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    match memory {
        Some(m) => outln!(
            "memory: {:.1} KiB per env ({:.1} KiB VecEnv + {:.1} KiB training wrapper and reset; \
             live heap, counting allocator); trainer {:.1} MiB",
            m.bytes_per_env() / 1024.0,
            m.vec_env as f64 / m.envs as f64 / 1024.0,
            m.training_env as f64 / m.envs as f64 / 1024.0,
            m.trainer as f64 / (1024.0 * 1024.0)
        ),
        None => outln!("memory: not measured (no counting allocator in this process)"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn threads_lists_parse_and_bad_ones_are_refused() {
        assert_eq!(parse_threads("1").unwrap(), vec![1]);
        assert_eq!(parse_threads("1, 2").unwrap(), vec![1, 2]);
        for bad in ["0", "", "1,", "a", "1,0", "-1"] {
            let e = parse_threads(bad).unwrap_err().0;
            assert!(e.contains("--threads"), "{bad}: {e}");
        }
    }

    #[test]
    fn fractions_sum_to_one_and_physics_is_per_thread() {
        let t = LoopTiming {
            threads: 2,
            samples: 1000,
            wall_s: 1.0,
            env_s: 0.6,
            inference_s: 0.1,
            update_s: 0.25,
            physics_step_cpu_s: 0.9,
            physics_build_cpu_s: 0.1,
        };
        let s = t.split_s();
        assert!((s[0] - 0.5).abs() < 1e-12);
        assert!((s[1] - 0.1).abs() < 1e-12);
        assert!((s[4] - 0.05).abs() < 1e-12);
        assert!((t.fractions().iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert!((t.samples_per_s() - 1000.0).abs() < 1e-9);
    }
}
