//! `cojump bench [--backend NAME[,NAME…]] [--solver fast|clarabel] [--scene TEXT] [--reps N] [--json]`:
//! the standard scenes — Go1 standing alone, the Co-jump stack at rest (Go1 on Aliengo's
//! board), the jumper dropped 0.2 m onto the board (reset every second), and the Co-jump
//! stack **under random actions** (the training load, see [`RandomDrive`]) — with µs per 5 ms
//! substep (median and range over repetitions) and contact counts (mean, max).
//!
//! Backends: `native` (default build), `mujoco` (feature `mujoco`), `rapier` (feature
//! `rapier`). A comma-separated list times every backend on the same scenes in one run,
//! **interleaved**: each repetition times every scene on every backend, the backends in the
//! listed order on odd repetitions and in the reverse order on even ones, so that a machine
//! whose speed drifts during the run biases none of them. Each backend's **ratio to the
//! first** is the median (and range) over repetitions of its time divided by the first
//! backend's time in the same repetition.
//!
//! `cojump bench --train` times the whole MAPPO loop instead ([`training`]).

pub mod alloc;
pub mod timed;
#[cfg(feature = "native")]
pub mod training;

use std::time::Instant;

use cojump_core::actuator::PdController;
use cojump_core::backend::{PhysicsBackend, Scene};
use cojump_core::randomization::EpisodeRng;
use cojump_core::scenes::{cojump_stack, default_stance, hold_gains, standing};
use serde_json::{json, Value};

use super::CliError;
use crate::robots;

/// Substep of every scene, s.
pub const DT: f64 = cojump_core::backend::DEFAULT_DT;

/// The policy rate of the random-action scene (the task's 50 Hz), Hz.
pub const ACTION_RATE_HZ: f64 = 50.0;

/// Builds a backend for a scene.
pub type BackendFactory = Box<dyn Fn(&Scene) -> Result<Box<dyn PhysicsBackend>, CliError>>;

/// Random PD targets: every `period` substeps each joint's target is redrawn uniformly in
/// `default stance ± amplitude` (seeded, the same sequence on every backend); the world is
/// reset to its initial state when a robot **falls** — its base drops more than
/// `fall_drop` m below its initial height, or tilts more than 60° (the base's z axis below
/// cos 60° of the world's) — and at the latest every `episode` substeps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RandomDrive {
    /// Half-width of the target draw around the default stance, rad.
    pub amplitude: f64,
    /// Substeps between two draws.
    pub period: usize,
    /// Base-height drop that counts as a fall, m.
    pub fall_drop: f64,
    /// Longest episode, substeps.
    pub episode: usize,
    /// The draws' seed.
    pub seed: u64,
}

impl RandomDrive {
    /// The standard drive: ±0.5 rad (a unit policy action at the preset's action scale of
    /// 0.5), redrawn at [`ACTION_RATE_HZ`] (every 4 substeps of 5 ms), a fall at 0.25 m of
    /// drop, 10 s episodes, seed 1.
    pub fn standard() -> Self {
        RandomDrive {
            amplitude: 0.5,
            period: ((1.0 / ACTION_RATE_HZ) / DT).round().max(1.0) as usize,
            fall_drop: 0.25,
            episode: (10.0 / DT).round() as usize,
            seed: 1,
        }
    }
}

/// One standard scene: name, scene, robot names (for gains), reset period in substeps, how
/// its PD targets move.
pub struct BenchScene {
    /// Scene name.
    pub name: &'static str,
    /// The scene.
    pub scene: Scene,
    /// Robot file names, for their PD gains.
    pub robots: Vec<&'static str>,
    /// Reset to the initial state every this many substeps (0: never).
    pub reset_every: usize,
    /// `None`: the targets hold the initial stance; `Some`: random targets, reset on a fall.
    pub random: Option<RandomDrive>,
}

/// The name of the random-action scene.
pub const RANDOM_SCENE: &str = "co-jump random actions";

/// The four standard scenes.
pub fn standard_scenes() -> Result<Vec<BenchScene>, CliError> {
    let go1 = robots::load("go1")?;
    let aliengo = robots::load("aliengo")?;
    let stance = |n| default_stance(n);
    Ok(vec![
        BenchScene {
            name: "go1 standing",
            scene: standing(go1.clone(), &stance("go1"))?,
            robots: vec!["go1"],
            reset_every: 0,
            random: None,
        },
        BenchScene {
            name: "co-jump stack at rest",
            scene: cojump_stack(
                aliengo.clone(),
                &stance("aliengo"),
                go1.clone(),
                &stance("go1"),
                0.0,
            )?,
            robots: vec!["aliengo", "go1"],
            reset_every: 0,
            random: None,
        },
        BenchScene {
            name: "jumper dropped 0.2 m",
            scene: cojump_stack(
                aliengo.clone(),
                &stance("aliengo"),
                go1.clone(),
                &stance("go1"),
                0.2,
            )?,
            robots: vec!["aliengo", "go1"],
            reset_every: 200,
            random: None,
        },
        random_scene()?,
    ])
}

/// The Co-jump stack (Go1 on Aliengo's board) under [`RandomDrive::standard`].
pub fn random_scene() -> Result<BenchScene, CliError> {
    let go1 = robots::load("go1")?;
    let aliengo = robots::load("aliengo")?;
    Ok(BenchScene {
        name: RANDOM_SCENE,
        scene: cojump_stack(
            aliengo,
            &default_stance("aliengo"),
            go1,
            &default_stance("go1"),
            0.0,
        )?,
        robots: vec!["aliengo", "go1"],
        reset_every: 0,
        random: Some(RandomDrive::standard()),
    })
}

/// Timing of one scene on one backend.
#[derive(Debug, Clone)]
pub struct SceneTiming {
    /// Scene name.
    pub scene: &'static str,
    /// Median µs per substep over the repetitions.
    pub us_per_substep: f64,
    /// Each repetition's µs per substep.
    pub repetitions: Vec<f64>,
    /// Mean contact points per substep.
    pub contacts_mean: f64,
    /// Most contact points in a substep.
    pub contacts_max: usize,
    /// Mean contact-solver iterations per substep (as the backend counts them).
    pub solver_iterations_mean: f64,
    /// Resets on a fall (random-action scene; 0 elsewhere).
    pub falls: usize,
}

impl SceneTiming {
    /// Fastest repetition, µs per substep.
    pub fn min(&self) -> f64 {
        self.repetitions
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
    }

    /// Slowest repetition, µs per substep.
    pub fn max(&self) -> f64 {
        self.repetitions
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

/// The median of `x` (the mean of the middle two of an even count; NaN when empty).
pub fn median(x: &[f64]) -> f64 {
    if x.is_empty() {
        return f64::NAN;
    }
    let mut s = x.to_vec();
    s.sort_by(|a, b| a.total_cmp(b));
    let m = s.len() / 2;
    if s.len() % 2 == 1 {
        s[m]
    } else {
        0.5 * (s[m - 1] + s[m])
    }
}

/// A scene's world on one backend with everything its substeps need, allocated once:
/// [`SceneRunner::run`] allocates nothing.
pub struct SceneRunner<'a> {
    s: &'a BenchScene,
    sim: Box<dyn PhysicsBackend>,
    init: Vec<(Vec<f64>, Vec<f64>)>,
    stances: Vec<Vec<f64>>,
    pds: Vec<PdController>,
    tau: Vec<f64>,
    rng: EpisodeRng,
    since_reset: usize,
    total_contacts: usize,
    total_iterations: usize,
    count: usize,
    max_contacts: usize,
    falls: usize,
    samples: Vec<f64>,
}

impl<'a> SceneRunner<'a> {
    /// A fresh world of `s` from `make`, able to record `reps` repetitions.
    pub fn new(s: &'a BenchScene, make: &BackendFactory, reps: usize) -> Result<Self, CliError> {
        let sim = make(&s.scene)?;
        let n = sim.num_robots();
        let init: Vec<(Vec<f64>, Vec<f64>)> = (0..n)
            .map(|r| (sim.q(r).to_vec(), sim.v(r).to_vec()))
            .collect();
        let pds: Vec<PdController> = (0..n)
            .map(|r| {
                let (kp, kd) = hold_gains(s.robots[r]);
                PdController::new(sim.model(r), kp, kd, &init[r].0[7..])
            })
            .collect::<Result<_, _>>()?;
        let stances = pds.iter().map(|p| p.target.clone()).collect();
        let nu = pds.iter().map(PdController::len).max().unwrap_or(0);
        let seed = s.random.map_or(0, |d| d.seed);
        Ok(SceneRunner {
            s,
            sim,
            init,
            stances,
            pds,
            tau: vec![0.0; nu],
            rng: EpisodeRng::new(seed, 0, 0),
            since_reset: 0,
            total_contacts: 0,
            total_iterations: 0,
            count: 0,
            max_contacts: 0,
            falls: 0,
            samples: Vec::with_capacity(reps),
        })
    }

    fn reset(&mut self) -> Result<(), CliError> {
        for (r, (q, v)) in self.init.iter().enumerate() {
            self.sim
                .set_state(r, q, v)
                .map_err(|e| CliError(e.to_string()))?;
        }
        for (pd, st) in self.pds.iter_mut().zip(&self.stances) {
            pd.target.copy_from_slice(st);
        }
        self.since_reset = 0;
        Ok(())
    }

    /// Whether a robot fell (see [`RandomDrive`]).
    fn fallen(&self, drive: &RandomDrive) -> bool {
        (0..self.init.len()).any(|r| {
            let q = self.sim.q(r);
            // Quaternion (x, y, z, w) at q[3..7]: the base z axis' world z component.
            let up = 1.0 - 2.0 * (q[3] * q[3] + q[4] * q[4]);
            q[2] < self.init[r].0[2] - drive.fall_drop || up < 0.5
        })
    }

    /// Runs `substeps` substeps; with `record`, adds them to the statistics and returns the
    /// µs per substep (also kept as a repetition).
    pub fn run(&mut self, substeps: usize, record: bool) -> Result<f64, CliError> {
        let t = Instant::now();
        for _ in 0..substeps {
            let (fell, reset_due) = match &self.s.random {
                Some(d) => {
                    let fell = self.since_reset > 0 && self.fallen(d);
                    (fell, fell || self.since_reset >= d.episode)
                }
                None => (
                    false,
                    self.s.reset_every > 0 && self.since_reset >= self.s.reset_every,
                ),
            };
            if reset_due {
                if fell && record {
                    self.falls += 1;
                }
                self.reset()?;
            }
            if let Some(d) = &self.s.random {
                if self.since_reset.is_multiple_of(d.period) {
                    for (pd, st) in self.pds.iter_mut().zip(&self.stances) {
                        for (t, &s0) in pd.target.iter_mut().zip(st) {
                            *t = s0 + self.rng.uniform(-d.amplitude, d.amplitude);
                        }
                    }
                }
            }
            for (r, pd) in self.pds.iter().enumerate() {
                let tau = &mut self.tau[..pd.len()];
                pd.torques(self.sim.q(r), self.sim.v(r), tau);
                self.sim
                    .set_joint_torques(r, tau)
                    .map_err(|e| CliError(e.to_string()))?;
            }
            let st = self
                .sim
                .step(DT)
                .map_err(|e| CliError(format!("{}: {e}", self.s.name)))?;
            self.since_reset += 1;
            if record {
                self.total_contacts += st.contacts;
                self.total_iterations += st.solver_iterations;
                self.count += 1;
                self.max_contacts = self.max_contacts.max(st.contacts);
            }
        }
        let us = t.elapsed().as_secs_f64() * 1e6 / substeps.max(1) as f64;
        if record {
            self.samples.push(us);
        }
        Ok(us)
    }

    /// The statistics of the recorded repetitions.
    pub fn timing(&self) -> SceneTiming {
        SceneTiming {
            scene: self.s.name,
            us_per_substep: median(&self.samples),
            repetitions: self.samples.clone(),
            contacts_mean: self.total_contacts as f64 / self.count.max(1) as f64,
            contacts_max: self.max_contacts,
            solver_iterations_mean: self.total_iterations as f64 / self.count.max(1) as f64,
            falls: self.falls,
        }
    }
}

/// Runs `substeps` substeps `reps` times on a fresh backend from `make` (after one untimed
/// repetition that warms caches and the solver's warm starts).
pub fn time_scene(
    s: &BenchScene,
    make: &BackendFactory,
    substeps: usize,
    reps: usize,
) -> Result<SceneTiming, CliError> {
    let mut r = SceneRunner::new(s, make, reps)?;
    r.run(substeps, false)?;
    for _ in 0..reps {
        r.run(substeps, true)?;
    }
    Ok(r.timing())
}

/// The order in which repetition `rep` (0-based) times `n` backends: the listed order on
/// even `rep`, reversed on odd ones.
pub fn interleaved_order(rep: usize, n: usize) -> Vec<usize> {
    if rep.is_multiple_of(2) {
        (0..n).collect()
    } else {
        (0..n).rev().collect()
    }
}

/// The result of an interleaved run: per backend and scene, the timings; the order of every
/// repetition; per backend and scene, the ratios to the first backend.
#[derive(Debug, Clone)]
pub struct Interleaved {
    /// Backend names, as listed.
    pub backends: Vec<String>,
    /// `timings[b][s]`: backend `b` on scene `s`.
    pub timings: Vec<Vec<SceneTiming>>,
    /// `order[rep]`: the backend indices in the order repetition `rep` timed them.
    pub order: Vec<Vec<usize>>,
    /// `ratios[b][s]`: per repetition, backend `b`'s µs per substep over the first backend's
    /// in the same repetition (all 1 for `b = 0`).
    pub ratios: Vec<Vec<Vec<f64>>>,
}

/// Times every scene on every backend, interleaved (see the [module docs](self)).
pub fn run_interleaved(
    names: &[&str],
    solver: &str,
    scenes: &[BenchScene],
    substeps: usize,
    reps: usize,
) -> Result<Interleaved, CliError> {
    let makes = names
        .iter()
        .map(|n| backend_factory(n, solver))
        .collect::<Result<Vec<_>, _>>()?;
    let mut runners: Vec<Vec<SceneRunner<'_>>> = makes
        .iter()
        .map(|m| {
            scenes
                .iter()
                .map(|s| SceneRunner::new(s, m, reps))
                .collect::<Result<Vec<_>, _>>()
        })
        .collect::<Result<_, _>>()?;
    // Warm-up, untimed.
    for row in &mut runners {
        for r in row.iter_mut() {
            r.run(substeps, false)?;
        }
    }
    let nb = names.len();
    let mut order = Vec::with_capacity(reps);
    for rep in 0..reps {
        let o = interleaved_order(rep, nb);
        for si in 0..scenes.len() {
            for &b in &o {
                runners[b][si].run(substeps, true)?;
            }
        }
        order.push(o);
    }
    let timings: Vec<Vec<SceneTiming>> = runners
        .iter()
        .map(|row| row.iter().map(SceneRunner::timing).collect())
        .collect();
    let ratios = timings
        .iter()
        .map(|row| {
            row.iter()
                .zip(&timings[0])
                .map(|(t, first)| {
                    t.repetitions
                        .iter()
                        .zip(&first.repetitions)
                        .map(|(a, b)| a / b)
                        .collect()
                })
                .collect()
        })
        .collect();
    Ok(Interleaved {
        backends: names.iter().map(|s| s.to_string()).collect(),
        timings,
        order,
        ratios,
    })
}

fn range(x: &[f64]) -> (f64, f64) {
    x.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        })
}

/// Splits `--backend`'s comma-separated list, refusing an empty name.
pub fn backend_list(backend: &str) -> Result<Vec<&str>, CliError> {
    let names: Vec<&str> = backend.split(',').map(str::trim).collect();
    if names.iter().any(|n| n.is_empty()) {
        return Err(CliError(format!(
            "--backend {backend:?}: an empty name in the list"
        )));
    }
    Ok(names)
}

/// Builds a backend by name and solver.
#[cfg_attr(not(feature = "native"), allow(unused_variables))]
pub fn backend_factory(backend: &str, solver: &str) -> Result<BackendFactory, CliError> {
    match backend {
        #[cfg(feature = "native")]
        "native" => {
            let choice = match solver {
                "fast" => cojump_native::SolverChoice::Fast,
                #[cfg(feature = "clarabel")]
                "clarabel" => cojump_native::SolverChoice::Clarabel,
                other => {
                    return Err(CliError(format!(
                        "--solver {other}: unknown or not built (fast{})",
                        if cfg!(feature = "clarabel") {
                            ", clarabel"
                        } else {
                            "; clarabel needs --features clarabel"
                        }
                    )))
                }
            };
            Ok(Box::new(move |scene: &Scene| {
                let settings = cojump_native::NativeSettings {
                    solver: choice,
                    ..Default::default()
                };
                let b = cojump_native::NativeBackend::with_settings(scene, settings)
                    .map_err(|e| CliError(e.to_string()))?;
                Ok(Box::new(b) as Box<dyn PhysicsBackend>)
            }))
        }
        #[cfg(feature = "mujoco")]
        "mujoco" => own_solver("mujoco", solver, cojump_mujoco::MujocoBackend::new),
        #[cfg(feature = "rapier")]
        "rapier" => own_solver("rapier", solver, cojump_rapier::RapierBackend::new),
        other => Err(match OPTIONAL.iter().find(|b| b.0 == other) {
            // An optional backend this binary was built without (a built one matched above).
            Some((name, label, build)) => CliError(format!(
                "--backend {name}: this binary was built without the {label} backend; build it \
                 with `{build}`"
            )),
            None => super::unbuilt_backend(other, ""),
        }),
    }
}

/// The backends behind a cargo feature: name, name in messages, how to build them in.
const OPTIONAL: [(&str, &str, &str); 2] = [
    (
        "mujoco",
        "MuJoCo",
        "eval \"$(bash scripts/setup-mujoco.sh)\" && cargo build --release --features mujoco",
    ),
    (
        "rapier",
        "rapier",
        "cargo build --release --features rapier",
    ),
];

/// The factory of the optional backend `name` (see [`OPTIONAL`]), which brings its own contact
/// solver: any `--solver` but the default `fast` is refused, and its construction errors are
/// prefixed with `name`.
#[cfg(any(feature = "mujoco", feature = "rapier"))]
fn own_solver<B, F>(name: &'static str, solver: &str, new: F) -> Result<BackendFactory, CliError>
where
    B: PhysicsBackend + 'static,
    F: Fn(&Scene) -> Result<B, cojump_core::backend::BackendError> + 'static,
{
    let label = OPTIONAL.iter().find(|b| b.0 == name).map_or(name, |b| b.1);
    if solver != "fast" {
        return Err(CliError(format!(
            "--solver {solver}: applies to the native backend only ({label} uses its own)"
        )));
    }
    Ok(Box::new(move |scene: &Scene| {
        let b = new(scene).map_err(|e| CliError(format!("{name}: {e}")))?;
        Ok(Box::new(b) as Box<dyn PhysicsBackend>)
    }))
}

/// The backends compiled into this binary, comma-separated.
pub fn built_backends() -> String {
    let mut b: Vec<&str> = Vec::new();
    if cfg!(feature = "native") {
        b.push("native");
    }
    if cfg!(feature = "mujoco") {
        b.push("mujoco");
    }
    if cfg!(feature = "rapier") {
        b.push("rapier");
    }
    if b.is_empty() {
        "none".into()
    } else {
        b.join(", ")
    }
}

/// Runs the benchmark and returns the JSON document (and prints a table unless `json`).
///
/// `backend` may list several backends separated by commas; they are timed interleaved
/// (see the [module docs](self)). The document of one backend is
/// `{backend, solver, dt, substeps, repetitions, scenes: [{scene, us_per_substep,
/// us_per_substep_repetitions, us_per_substep_min, us_per_substep_max, contacts_mean,
/// contacts_max, solver_iterations_mean, falls, ratio_to_first, ratio_to_first_min, ratio_to_first_max,
/// ratio_to_first_repetitions}]}`; with several backends it is `{"runs": [one such document
/// per backend], "backends", "order": [per repetition, the backend indices in timing order],
/// "order_names", "ratios": [per scene {scene, first, ratio_to_first: [per backend as listed, the median]}]}`.
pub fn run(
    backend: &str,
    solver: &str,
    scene: Option<&str>,
    substeps: usize,
    reps: usize,
    json_out: bool,
) -> Result<Value, CliError> {
    let names = backend_list(backend)?;
    // Refuse an unknown or unbuilt name before timing anything.
    for n in &names {
        let _ = backend_factory(n, solver)?;
    }
    let mut scenes = standard_scenes()?;
    if let Some(filter) = scene {
        let all = scenes.iter().map(|s| s.name).collect::<Vec<_>>().join(", ");
        scenes.retain(|s| s.name.contains(filter));
        if scenes.is_empty() {
            return Err(CliError(format!(
                "--scene {filter:?} matches none of the scenes: {all}"
            )));
        }
    }
    let res = run_interleaved(&names, solver, &scenes, substeps, reps)?;
    if !json_out {
        print_table(&res, solver, substeps, reps);
    }
    let runs: Vec<Value> = res
        .backends
        .iter()
        .enumerate()
        .map(|(b, name)| {
            json!({
                "backend": name,
                "solver": solver,
                "dt": DT,
                "substeps": substeps,
                "repetitions": reps,
                "scenes": res.timings[b].iter().zip(&res.ratios[b]).map(|(r, ratio)| {
                    let (lo, hi) = range(ratio);
                    json!({
                        "scene": r.scene,
                        "us_per_substep": r.us_per_substep,
                        "us_per_substep_repetitions": r.repetitions,
                        "us_per_substep_min": r.min(),
                        "us_per_substep_max": r.max(),
                        "contacts_mean": r.contacts_mean,
                        "contacts_max": r.contacts_max,
                        "solver_iterations_mean": r.solver_iterations_mean,
                        "falls": r.falls,
                        "ratio_to_first": median(ratio),
                        "ratio_to_first_min": lo,
                        "ratio_to_first_max": hi,
                        "ratio_to_first_repetitions": ratio,
                    })
                }).collect::<Vec<_>>(),
            })
        })
        .collect();
    if names.len() == 1 {
        return Ok(runs.into_iter().next().unwrap_or(Value::Null));
    }
    let ratios: Vec<Value> = scenes
        .iter()
        .enumerate()
        .map(|(si, s)| {
            let per: Vec<f64> = (0..res.backends.len())
                .map(|b| median(&res.ratios[b][si]))
                .collect();
            json!({ "scene": s.name, "first": res.backends[0], "ratio_to_first": per })
        })
        .collect();
    Ok(json!({
        "runs": runs,
        "backends": res.backends,
        "order": res.order,
        "order_names": res.order.iter().map(|o| o.iter().map(|&b| res.backends[b].clone()).collect::<Vec<_>>()).collect::<Vec<_>>(),
        "ratios": ratios,
    }))
}

fn print_table(res: &Interleaved, solver: &str, substeps: usize, reps: usize) {
    let order = |o: &[usize]| {
        o.iter()
            .map(|&b| res.backends[b].as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    outln!(
        "solver {solver}, dt {} ms, {substeps} substeps × {reps} repetitions{}",
        DT * 1e3,
        if res.backends.len() > 1 {
            format!(
                ", interleaved (rep 1: {}; rep 2: {}; …)",
                order(&interleaved_order(0, res.backends.len())),
                order(&interleaved_order(1, res.backends.len()))
            )
        } else {
            String::new()
        }
    );
    outln!(
        "{:<24} {:<8} {:>9} {:>5} {:>6} {:>11} {:>17} {:>7} {:>14}",
        "scene",
        "backend",
        "contacts",
        "max",
        "iters",
        "µs/substep",
        "(min–max)",
        "ratio",
        "(min–max)"
    );
    for si in 0..res.timings[0].len() {
        for (b, name) in res.backends.iter().enumerate() {
            let r = &res.timings[b][si];
            let ratio = &res.ratios[b][si];
            let (lo, hi) = range(ratio);
            outln!(
                "{:<24} {:<8} {:>9.1} {:>5} {:>6.1} {:>11.1} {:>17} {:>7.2} {:>14}",
                if b == 0 { r.scene } else { "" },
                name,
                r.contacts_mean,
                r.contacts_max,
                r.solver_iterations_mean,
                r.us_per_substep,
                format!("({:.1}–{:.1})", r.min(), r.max()),
                median(ratio),
                format!("({lo:.2}–{hi:.2})"),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mujoco_backend_is_built_or_named_with_its_feature() {
        let r = backend_factory("mujoco", "fast");
        if cfg!(feature = "mujoco") {
            assert!(r.is_ok());
            let e = backend_factory("mujoco", "clarabel").err().unwrap().0;
            assert!(e.contains("native backend only"), "{e}");
        } else {
            let e = r.err().unwrap().0;
            assert!(
                e.contains("--features mujoco") && e.contains("setup-mujoco.sh"),
                "{e}"
            );
        }
        assert!(built_backends().contains("native") == cfg!(feature = "native"));
    }

    #[test]
    fn the_order_alternates_repetition_by_repetition() {
        assert_eq!(interleaved_order(0, 3), vec![0, 1, 2]);
        assert_eq!(interleaved_order(1, 3), vec![2, 1, 0]);
        assert_eq!(interleaved_order(2, 3), vec![0, 1, 2]);
        assert_eq!(interleaved_order(5, 1), vec![0]);
    }

    #[test]
    fn medians_and_backend_lists() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
        assert!(median(&[]).is_nan());
        assert_eq!(
            backend_list("native, mujoco").unwrap(),
            ["native", "mujoco"]
        );
        assert!(backend_list("native,,mujoco")
            .unwrap_err()
            .0
            .contains("empty"));
    }

    #[cfg(feature = "native")]
    #[test]
    fn random_drive_redraws_targets_at_50_hz_and_resets_on_a_fall() {
        let d = RandomDrive::standard();
        assert_eq!(d.period, 4);
        let s = random_scene().unwrap();
        let make = backend_factory("native", "fast").unwrap();
        let mut r = SceneRunner::new(&s, &make, 1).unwrap();
        r.run(1, false).unwrap();
        let first = r.pds[1].target.clone();
        assert_ne!(first, r.stances[1], "targets drawn at the first substep");
        r.run(3, false).unwrap();
        assert_eq!(r.pds[1].target, first, "held for 4 substeps");
        r.run(1, false).unwrap();
        assert_ne!(r.pds[1].target, first, "redrawn at the fifth");
        for (t, s0) in r.pds[1].target.iter().zip(&r.stances[1]) {
            assert!((t - s0).abs() <= d.amplitude);
        }
        // Knock the jumper over: the next substep counts a fall and resets the world.
        let (mut q, v) = r.init[1].clone();
        q[3] = 1.0;
        q[6] = 0.0;
        r.sim.set_state(1, &q, &v).unwrap();
        r.run(1, true).unwrap();
        let t = r.timing();
        assert_eq!(t.falls, 1);
        assert_eq!(r.since_reset, 1);
    }
}
