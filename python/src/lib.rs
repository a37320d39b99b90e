//! `cojump._native`: the Rust side of the `cojump` Python package. The Python modules in
//! `python/cojump/` wrap it into a PettingZoo `ParallelEnv` and a gymnasium-style vector env;
//! this crate only moves arrays and errors across.
//!
//! * `VecEnv` (the Python class) holds a [`CojumpTraining`] (the facade's vectorised env with the
//!   curricula and their counters); `step` releases the GIL while the envs run on the env's own
//!   thread pool. Actions are read in place from the caller's C-contiguous float32 array; results
//!   are written once into new numpy arrays that take ownership of the Rust buffers (no second
//!   copy).
//! * Every error is a `cojump.CojumpError` subclass whose message is the one the CLI prints
//!   after `error: `.

use std::path::Path;
use std::sync::{Mutex, MutexGuard, PoisonError};

use cojump::cli::rollout::{stage_params, Stage};
use cojump::config::{TaskConfig, PRESETS};
use cojump::core::curriculum::{TaskParams, TrainingStats};
use cojump::core::metrics::{EpisodeMetrics, Outcome};
use cojump::core::policy::{MlpPolicy, Policy as _};
use cojump::core::task::observation::{ACTION_DIM, OBS_DIM, STATE_DIM};
use cojump::core::task::reward::{RewardTerms, N_TERMS};
use cojump::train::CojumpTraining;
use cojump::trainers::MultiAgentVecEnv;
use cojump::vec_env::{BatchOutput, VecEnv as RustVecEnv};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray2, PyReadonlyArray4, PyUntypedArrayMethods};
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyTuple};

create_exception!(
    cojump,
    CojumpError,
    PyException,
    "Base class of every error cojump raises; the message is the CLI's."
);
create_exception!(
    cojump,
    ConfigError,
    CojumpError,
    "A task config that cannot be found, parsed or validated."
);
create_exception!(
    cojump,
    EnvError,
    CojumpError,
    "An env that refused to be built, reset or stepped (bad actions included)."
);
create_exception!(
    cojump,
    PolicyError,
    CojumpError,
    "A policy file that cannot be read, or bad input to a policy."
);

fn config_err(e: impl std::fmt::Display) -> PyErr {
    ConfigError::new_err(e.to_string())
}

fn env_err(e: impl std::fmt::Display) -> PyErr {
    EnvError::new_err(e.to_string())
}

fn load_config(spec: &str) -> PyResult<TaskConfig> {
    TaskConfig::load(spec).map_err(config_err)
}

/// The Python package steps the native backend only (the others need optional features and,
/// for MuJoCo, a shared library at run time).
fn native_only(backend: &str) -> PyResult<()> {
    match backend {
        "native" => Ok(()),
        other => Err(ConfigError::new_err(format!(
            "backend {other:?}: the Python package is built with the native backend only"
        ))),
    }
}

/// `stage`: `"curriculum"` (the curricula advance with the counters, as in training) or
/// `"final"` (the full task, every curriculum complete, as `cojump eval`).
fn staged(mut cfg: TaskConfig, stage: &str) -> PyResult<TaskConfig> {
    match stage {
        "curriculum" => Ok(cfg),
        "final" => {
            cfg.curriculum = cfg.curriculum.finished();
            Ok(cfg)
        }
        other => Err(ConfigError::new_err(format!(
            "stage must be \"curriculum\" or \"final\", got {other:?}"
        ))),
    }
}

/// The metrics' names, in the order of the arrays [`VecEnv::step`] returns.
const METRICS: [&str; 12] = [
    "success",
    "mean_height_diff",
    "peak_height_diff",
    "target_error",
    "peak_jumper_height",
    "power_launcher",
    "power_jumper",
    "duration",
    "steps",
    "outcome",
    "landing_along",
    "landing_across",
];

fn metric(m: &EpisodeMetrics, k: usize) -> f64 {
    let offset = |i: usize| m.landing_offset.map_or(f64::NAN, |o| o[i]);
    match k {
        0 => f64::from(u8::from(m.success)),
        1 => m.mean_height_diff,
        2 => m.peak_height_diff,
        3 => m.target_error.unwrap_or(f64::NAN),
        4 => m.peak_jumper_height,
        5 => m.power_launcher,
        6 => m.power_jumper,
        7 => m.duration,
        8 => m.steps as f64,
        9 => Outcome::ALL
            .iter()
            .position(|&o| o == m.outcome)
            .map_or(f64::NAN, |i| i as f64),
        10 => offset(0),
        _ => offset(1),
    }
}

/// A batch of Co-jump envs with the curricula inside (see `cojump.VecEnv` for the Python API).
#[pyclass(module = "cojump._native", name = "VecEnv")]
struct VecEnv {
    /// A `#[pyclass]` must be `Sync` (free-threaded Python); the backend's contact solver is
    /// only `Send`. PyO3's borrow flag already gives one `&mut self` at a time, so `&mut`
    /// methods reach the env through `get_mut` (no locking) and the lock, never contended,
    /// serves the `&self` getters.
    env: Mutex<CojumpTraining>,
    cfg: TaskConfig,
    threads: usize,
    /// Robot L's and Robot J's actions, de-interleaved from the `[n, 2, 12]` batch.
    act_l: Vec<f32>,
    act_j: Vec<f32>,
    reset_done: bool,
}

impl VecEnv {
    fn build(cfg: &TaskConfig, n: usize, seed: u64, threads: usize) -> PyResult<CojumpTraining> {
        CojumpTraining::new(cfg, n, seed, threads).map_err(env_err)
    }

    /// The env, for the `&self` methods.
    fn env(&self) -> MutexGuard<'_, CojumpTraining> {
        self.env.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// The env, for the `&mut self` methods.
    fn env_mut(&mut self) -> &mut CojumpTraining {
        self.env.get_mut().unwrap_or_else(PoisonError::into_inner)
    }

    fn n(&self) -> usize {
        self.act_l.len() / ACTION_DIM
    }
}

/// `(obs [n, 2, 52], state [n, 107])` of the current batch.
fn obs_state<'py>(
    py: Python<'py>,
    out: &BatchOutput,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    Ok((obs_array(py, out, false)?, state_array(py, out, false)?))
}

/// `[n, 2, 52]` observations; with `finals`, the finished episodes' last ones (zeros for envs
/// that did not finish).
fn obs_array<'py>(py: Python<'py>, out: &BatchOutput, finals: bool) -> PyResult<Bound<'py, PyAny>> {
    let n = out.len();
    let mut v = Vec::with_capacity(n * 2 * OBS_DIM);
    for i in 0..n {
        let (l, j) = match (finals, &out.final_obs_l[i], &out.final_obs_j[i]) {
            (false, _, _) => (&out.obs_l[i], &out.obs_j[i]),
            (true, Some(l), Some(j)) => (l, j),
            (true, _, _) => (&[0.0; OBS_DIM], &[0.0; OBS_DIM]),
        };
        v.extend_from_slice(l);
        v.extend_from_slice(j);
    }
    Ok(PyArray1::from_vec(py, v)
        .reshape([n, 2, OBS_DIM])?
        .into_any())
}

/// `[n, 107]` critic states; `finals` as in [`obs_array`].
fn state_array<'py>(
    py: Python<'py>,
    out: &BatchOutput,
    finals: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let n = out.len();
    let mut v = Vec::with_capacity(n * STATE_DIM);
    for i in 0..n {
        match (finals, &out.final_state[i]) {
            (false, _) => v.extend_from_slice(&out.state[i]),
            (true, Some(s)) => v.extend_from_slice(s),
            (true, None) => v.extend_from_slice(&[0.0; STATE_DIM]),
        }
    }
    Ok(PyArray1::from_vec(py, v)
        .reshape([n, STATE_DIM])?
        .into_any())
}

/// `[n, 2, 32]` reward terms, NaN rows where `terms` gives none.
fn terms_array<'py>(
    py: Python<'py>,
    n: usize,
    terms: impl Fn(usize) -> Option<[RewardTerms; 2]>,
) -> PyResult<Bound<'py, PyAny>> {
    let mut v = Vec::with_capacity(n * 2 * N_TERMS);
    for i in 0..n {
        match terms(i) {
            Some([l, j]) => {
                v.extend_from_slice(&l.values);
                v.extend_from_slice(&j.values);
            }
            None => v.extend(std::iter::repeat_n(f64::NAN, 2 * N_TERMS)),
        }
    }
    Ok(PyArray1::from_vec(py, v)
        .reshape([n, 2, N_TERMS])?
        .into_any())
}

fn stats_dict<'py>(py: Python<'py>, s: &TrainingStats) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("timesteps", s.timesteps)?;
    d.set_item("successes", s.successes)?;
    d.set_item("episodes", s.episodes)?;
    d.set_item("samples", s.samples)?;
    d.set_item("stage_episodes", s.stage_episodes)?;
    d.set_item("stage_successes", s.stage_successes)?;
    Ok(d)
}

#[pymethods]
impl VecEnv {
    #[new]
    #[pyo3(signature = (config, num_envs, seed, threads, backend, stage))]
    fn new(
        config: &str,
        num_envs: usize,
        seed: u64,
        threads: usize,
        backend: &str,
        stage: &str,
    ) -> PyResult<Self> {
        native_only(backend)?;
        let cfg = staged(load_config(config)?, stage)?;
        let env = Self::build(&cfg, num_envs, seed, threads)?;
        Ok(VecEnv {
            env: Mutex::new(env),
            cfg,
            threads,
            act_l: vec![0.0; num_envs * ACTION_DIM],
            act_j: vec![0.0; num_envs * ACTION_DIM],
            reset_done: false,
        })
    }

    /// Resets every env (with `seed`: rebuilt from that seed first, counters and curricula
    /// restarting); returns `(obs [n, 2, 52], state [n, 107])`.
    #[pyo3(signature = (seed=None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: Option<u64>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        if let Some(s) = seed {
            self.env = Mutex::new(Self::build(&self.cfg, self.n(), s, self.threads)?);
        }
        let env = self.env_mut();
        py.detach(|| env.reset()).map_err(env_err)?;
        self.reset_done = true;
        obs_state(py, self.env_mut().vec_env().output())
    }

    /// Spreads the envs over the episode (see `CojumpTraining::stagger`); false when the task's
    /// stack does not stand still under zero actions (every env is then freshly reset).
    fn stagger(&mut self, py: Python<'_>) -> PyResult<bool> {
        if !self.reset_done {
            return Err(EnvError::new_err("stagger before reset"));
        }
        let env = self.env_mut();
        py.detach(|| env.stagger()).map_err(env_err)
    }

    /// One step of every env with `actions` (`[n, 2, 12]` C-contiguous float32). Returns
    /// `(obs, state, rewards [n, 2], terminated, truncated, success, terms [n, 2, 30], final)`
    /// where `final` is `None` when no episode ended, else `(done [n], final_obs, final_state,
    /// metrics [len(METRICS), n], final_terms [n, 2, 30])`, rows of envs that did not finish
    /// zero / NaN.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: numpy::PyReadonlyArray3<'py, f32>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let n = self.n();
        if !self.reset_done {
            return Err(EnvError::new_err("step before reset: call reset() first"));
        }
        if actions.shape() != [n, 2, ACTION_DIM] {
            return Err(EnvError::new_err(format!(
                "actions: expected shape ({n}, 2, {ACTION_DIM}), got {:?}",
                actions.shape()
            )));
        }
        let a = actions
            .as_slice()
            .map_err(|_| EnvError::new_err("actions: the array is not C-contiguous"))?;
        let env = self.env.get_mut().unwrap_or_else(PoisonError::into_inner);
        let (al, aj) = (&mut self.act_l, &mut self.act_j);
        py.detach(|| {
            for (i, row) in a.chunks_exact(2 * ACTION_DIM).enumerate() {
                al[i * ACTION_DIM..(i + 1) * ACTION_DIM].copy_from_slice(&row[..ACTION_DIM]);
                aj[i * ACTION_DIM..(i + 1) * ACTION_DIM].copy_from_slice(&row[ACTION_DIM..]);
            }
            env.step(&[al.as_slice(), aj.as_slice()])
        })
        .map_err(|e| {
            // A failed env must be reset before the batch steps again.
            self.reset_done = false;
            env_err(e)
        })?;

        let out = self.env_mut().vec_env().output();
        let mut rewards = Vec::with_capacity(2 * n);
        for i in 0..n {
            rewards.push(out.reward_l[i]);
            rewards.push(out.reward_j[i]);
        }
        let rewards = PyArray1::from_vec(py, rewards).reshape([n, 2])?;
        let terminated = PyArray1::from_slice(py, &out.terminated);
        let truncated = PyArray1::from_slice(py, &out.truncated);
        let success = PyArray1::from_slice(py, &out.success);
        let terms = terms_array(py, n, |i| Some(out.terms[i]))?;
        let done: Vec<bool> = (0..n).map(|i| out.done(i)).collect();
        let fin = if done.iter().any(|&d| d) {
            let mut m = vec![f64::NAN; METRICS.len() * n];
            for (i, em) in out.metrics.iter().enumerate() {
                if let Some(em) = em {
                    for k in 0..METRICS.len() {
                        m[k * n + i] = metric(em, k);
                    }
                }
            }
            let m = PyArray1::from_vec(py, m).reshape([METRICS.len(), n])?;
            (
                PyArray1::from_vec(py, done),
                obs_array(py, out, true)?,
                state_array(py, out, true)?,
                m,
                terms_array(py, n, |i| out.final_terms[i])?,
            )
                .into_pyobject(py)?
                .into_any()
        } else {
            py.None().into_bound(py)
        };
        let (obs, state) = obs_state(py, out)?;
        (
            obs, state, rewards, terminated, truncated, success, terms, fin,
        )
            .into_pyobject(py)
    }

    /// The number of envs.
    #[getter]
    fn num_envs(&self) -> usize {
        self.n()
    }

    /// The env thread pool's size.
    #[getter]
    fn num_threads(&self) -> usize {
        self.env().vec_env().num_threads()
    }

    /// The envs' seed.
    #[getter]
    fn seed(&self) -> u64 {
        self.env().seed()
    }

    /// The longest episode, policy steps (`None` without a time-out).
    #[getter]
    fn episode_steps(&self) -> Option<u64> {
        self.env().episode_steps()
    }

    /// The config's action clip (actions are clipped to ±this).
    #[getter]
    fn action_clip(&self) -> f64 {
        self.cfg.env.action_clip
    }

    /// Policy period, s.
    #[getter]
    fn policy_dt(&self) -> f64 {
        self.cfg.env.policy_dt()
    }

    /// The config's name.
    #[getter]
    fn config_name(&self) -> String {
        self.cfg.name.clone()
    }

    /// The counters the curricula read: `{timesteps, successes, episodes, samples,
    /// stage_episodes, stage_successes}`.
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        stats_dict(py, self.env().stats())
    }

    /// Sets counters (those given) and advances the curricula to where they now stand.
    #[pyo3(signature = (timesteps=None, successes=None, episodes=None, samples=None,
        stage_episodes=None, stage_successes=None))]
    #[allow(clippy::too_many_arguments)]
    fn set_stats(
        &mut self,
        timesteps: Option<u64>,
        successes: Option<u64>,
        episodes: Option<u64>,
        samples: Option<u64>,
        stage_episodes: Option<u64>,
        stage_successes: Option<u64>,
    ) {
        let env = self.env_mut();
        let mut s = *env.stats();
        s.timesteps = timesteps.unwrap_or(s.timesteps);
        s.successes = successes.unwrap_or(s.successes);
        s.episodes = episodes.unwrap_or(s.episodes);
        s.samples = samples.unwrap_or(s.samples);
        s.stage_episodes = stage_episodes.unwrap_or(s.stage_episodes);
        s.stage_successes = stage_successes.unwrap_or(s.stage_successes);
        env.set_stats(s);
    }

    /// The task parameters of the next resets, as JSON.
    fn task_params_json(&self) -> String {
        serde_json::to_string(self.env().vec_env().task_params()).unwrap_or_default()
    }

    /// Each curriculum: `(name, enabled, stage, num_stages, description)`.
    fn curricula(&self) -> Vec<(String, bool, usize, usize, String)> {
        self.env()
            .curricula()
            .curricula()
            .iter()
            .map(|c| {
                (
                    c.name().to_string(),
                    c.enabled(),
                    c.stage(),
                    c.num_stages(),
                    c.describe(),
                )
            })
            .collect()
    }

    /// Every curriculum transition so far, as JSON.
    fn transitions_json(&self) -> String {
        serde_json::to_string(self.env().transitions()).unwrap_or_default()
    }
}

/// An exported actor (`.cjpol`) with its normaliser: numpy observations in, actions out.
#[pyclass(module = "cojump._native", name = "Policy")]
struct Policy {
    pol: MlpPolicy,
}

#[pymethods]
impl Policy {
    /// `[input, hidden…, output]` sizes.
    #[getter]
    fn sizes(&self) -> Vec<usize> {
        self.pol.sizes().to_vec()
    }

    /// Actions `[n, out]` (float32) for observations `[n, in]` (C-contiguous float32).
    fn act_batch<'py>(
        &mut self,
        py: Python<'py>,
        obs: PyReadonlyArray2<'py, f32>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (nin, nout) = (self.pol.obs_dim(), self.pol.action_dim());
        let shape = obs.shape().to_vec();
        if shape[1] != nin {
            return Err(PolicyError::new_err(format!(
                "obs: expected shape (n, {nin}), got {shape:?}"
            )));
        }
        let x = obs
            .as_slice()
            .map_err(|_| PolicyError::new_err("obs: the array is not C-contiguous"))?;
        let n = shape[0];
        let mut y = vec![0.0f32; n * nout];
        let pol = &mut self.pol;
        py.detach(|| {
            for (row, (o, a)) in x
                .chunks_exact(nin)
                .zip(y.chunks_exact_mut(nout))
                .enumerate()
            {
                pol.act(o, a).map_err(|e| format!("row {row}: {e}"))?;
            }
            Ok::<_, String>(())
        })
        .map_err(PolicyError::new_err)?;
        Ok(PyArray1::from_vec(py, y).reshape([n, nout])?.into_any())
    }

    /// The ONNX model (`obs → action`, normaliser inside, dynamic batch) as bytes.
    #[pyo3(signature = (name="policy"))]
    fn onnx_bytes<'py>(&self, py: Python<'py>, name: &str) -> Bound<'py, PyBytes> {
        PyBytes::new(py, &cojump::onnx::policy_to_onnx(&self.pol, name))
    }
}

/// Reads a `.cjpol` actor; errors name the file, as the CLI's do.
#[pyfunction]
fn load_policy(path: &str) -> PyResult<Policy> {
    let bytes = std::fs::read(path).map_err(|e| PolicyError::new_err(format!("{path}: {e}")))?;
    let pol =
        MlpPolicy::from_bytes(&bytes).map_err(|e| PolicyError::new_err(format!("{path}: {e}")))?;
    Ok(Policy { pol })
}

/// `cojump task --config CONFIG` (JSON text) or, with `toml`, `--toml` (the resolved config).
#[pyfunction]
#[pyo3(signature = (config, toml=false))]
fn task(config: &str, toml: bool) -> PyResult<String> {
    let cfg = load_config(config)?;
    if toml {
        return Ok(cfg.to_toml());
    }
    cojump::cli::task::describe(&cfg)
        .map(|v| v.to_string())
        .map_err(config_err)
}

/// `cojump export --checkpoint DIR --out OUT [--onnx]`; returns the JSON it prints.
#[pyfunction]
#[pyo3(signature = (checkpoint, out, onnx=false))]
fn export(checkpoint: &str, out: &str, onnx: bool) -> PyResult<String> {
    cojump::onnx::export(&[Path::new(checkpoint).to_path_buf()], Path::new(out), onnx)
        .map(|doc| doc.to_string())
        .map_err(config_err)
}

/// The task parameters of `stage` (`"initial"` or `"final"`) of a config, as JSON.
#[pyfunction]
fn stage_params_json(config: &str, stage: &str) -> PyResult<String> {
    let cfg = load_config(config)?;
    let stage: Stage = match stage {
        "initial" => Stage::Initial,
        "final" => Stage::Final,
        other => {
            return Err(ConfigError::new_err(format!(
                "stage must be \"initial\" or \"final\", got {other:?}"
            )))
        }
    };
    let p: TaskParams = stage_params(&cfg.curriculum, stage).map_err(config_err)?;
    Ok(serde_json::to_string(&p).unwrap_or_default())
}

/// Times the Rust side alone on the same work as a Python loop over `cojump.VecEnv.step`:
/// `steps` batch steps cycling through `actions` (`[k, n, 2, 12]`), after a reset, for the
/// facade's `VecEnv` and for `CojumpTraining` (the curricula around it, what `cojump.VecEnv`
/// holds). Returns `(vec_env_seconds, training_seconds)`. For `python/bench`; not a test.
#[pyfunction]
fn bench_rust(
    py: Python<'_>,
    config: &str,
    seed: u64,
    threads: usize,
    actions: PyReadonlyArray4<'_, f32>,
    steps: usize,
) -> PyResult<(f64, f64)> {
    let cfg = load_config(config)?;
    let shape = actions.shape().to_vec();
    if shape[2] != 2 || shape[3] != ACTION_DIM || shape[0] == 0 {
        return Err(EnvError::new_err(format!(
            "actions: expected shape (k, n, 2, {ACTION_DIM}), got {shape:?}"
        )));
    }
    let (k, n) = (shape[0], shape[1]);
    let a = actions
        .as_slice()
        .map_err(|_| EnvError::new_err("actions: the array is not C-contiguous"))?;
    let (l, j) = cfg
        .models()
        .map_err(|(k, r)| config_err(format!("{k}: {r}")))?;
    py.detach(|| -> PyResult<(f64, f64)> {
        let batch = |b: usize, robot: usize| -> Vec<[f32; ACTION_DIM]> {
            (0..n)
                .map(|i| {
                    let o = ((b * n + i) * 2 + robot) * ACTION_DIM;
                    a[o..o + ACTION_DIM].try_into().unwrap_or([0.0; ACTION_DIM])
                })
                .collect()
        };
        let batches: Vec<[Vec<[f32; ACTION_DIM]>; 2]> =
            (0..k).map(|b| [batch(b, 0), batch(b, 1)]).collect();
        let mut venv = RustVecEnv::new(&l, &j, &cfg.env, n, seed, threads).map_err(env_err)?;
        let params = cojump::core::curriculum::CurriculumSet::new(cfg.curriculum.clone())
            .map_err(config_err)?
            .params();
        venv.reset_all(&params).map_err(env_err)?;
        let t = std::time::Instant::now();
        for s in 0..steps {
            let [al, aj] = &batches[s % k];
            venv.step(al, aj).map_err(env_err)?;
        }
        let plain = t.elapsed().as_secs_f64();

        let flat: Vec<[Vec<f32>; 2]> = batches
            .iter()
            .map(|[al, aj]| [al.as_flattened().to_vec(), aj.as_flattened().to_vec()])
            .collect();
        let mut tr = CojumpTraining::new(&cfg, n, seed, threads).map_err(env_err)?;
        tr.reset().map_err(env_err)?;
        let t = std::time::Instant::now();
        for s in 0..steps {
            let [al, aj] = &flat[s % k];
            tr.step(&[al, aj]).map_err(env_err)?;
        }
        Ok((plain, t.elapsed().as_secs_f64()))
    })
}

/// The module: classes, functions, sizes and names.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<VecEnv>()?;
    m.add_class::<Policy>()?;
    m.add_function(wrap_pyfunction!(load_policy, m)?)?;
    m.add_function(wrap_pyfunction!(task, m)?)?;
    m.add_function(wrap_pyfunction!(export, m)?)?;
    m.add_function(wrap_pyfunction!(stage_params_json, m)?)?;
    m.add_function(wrap_pyfunction!(bench_rust, m)?)?;
    m.add("CojumpError", py.get_type::<CojumpError>())?;
    m.add("ConfigError", py.get_type::<ConfigError>())?;
    m.add("EnvError", py.get_type::<EnvError>())?;
    m.add("PolicyError", py.get_type::<PolicyError>())?;
    m.add("OBS_DIM", OBS_DIM)?;
    m.add("STATE_DIM", STATE_DIM)?;
    m.add("ACTION_DIM", ACTION_DIM)?;
    m.add("REWARD_TERMS", RewardTerms::NAMES.to_vec())?;
    m.add("METRICS", METRICS.to_vec())?;
    // The `outcome` metric is an index into it.
    m.add("OUTCOMES", Outcome::ALL.map(Outcome::name).to_vec())?;
    m.add("PRESETS", PRESETS.map(|p| p.0).to_vec())?;
    m.add("DEFAULT_PRESET", cojump::config::DEFAULT_PRESET.to_string())?;
    Ok(())
}
