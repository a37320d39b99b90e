//! Training the Co-jump task: [`CojumpTraining`] wraps a [`VecEnv`] with the curricula and the
//! training statistics they read, and presents it to the trainers as a two-agent
//! [`MultiAgentVecEnv`] (agent 0 = Robot L, agent 1 = Robot J; each sees its own 52-d
//! observation, MAPPO's critics the 107-d centralized state).
//!
//! * **Statistics.** `timesteps` counts steps of the whole batch (skrl's count, the unit of the
//!   paper's 15k/20k/25k gravity thresholds); `successes` and `episodes` count finished
//!   episodes over all envs, `stage_successes` and `stage_episodes` those among them that
//!   began under the task parameters in force when they ended (what the success-rate gates
//!   judge: an episode reset before a transition is not counted for the new stage).
//! * **Curricula** are updated after every batch step; a transition changes the task parameters
//!   of the *next* resets (episodes in flight keep theirs) and is kept for the log.
//! * **Episode summaries** (the paper's metrics and every reward term's episode sum, per robot)
//!   accumulate until [`CojumpTraining::take_summary`] drains them, once per iteration.
//! * **Resume** is bit-for-bit: same seed → the same log rows and weights as an uninterrupted
//!   run. The trainer restores its own state (weights, optimiser, scalers, RNG, counters, its
//!   per-env episode trackers); [`CojumpTraining::checkpoint_state`] holds the curricula, the
//!   statistics, the task parameters of the next resets and, per env, a **replay record** of
//!   the episode in flight: its episode index, the [`TaskParams`] it was reset with and the
//!   f32 actions (both robots) applied since. The physics and every per-episode draw are
//!   deterministic, so [`CojumpTraining::restore`] resets each env as that episode and re-steps
//!   it with those actions ([`VecEnv::replay`]), which rebuilds everything the env carries —
//!   physics, push RNG, actuator-lag and communication-delay buffers, phases, pitch, reward-term
//!   sums, metric accumulators — without saving any of it. Each record also carries a hash of
//!   the env's observations at the checkpoint; a replay that does not reproduce them (config,
//!   robots or code changed) is refused, as is a checkpoint of another env count, episode length
//!   or seed. After the replay the observations and states (all the trainer reads before its
//!   next step) are the checkpoint's; the previous step's rewards and flags are not kept (an
//!   env whose log is empty shows its reset's). Checkpoints are taken between iterations,
//!   after [`CojumpTraining::take_summary`] (an undrained summary is not saved). The log is
//!   preallocated at the episode length and filled by copies: stepping allocates nothing for
//!   it. In the JSON the actions are base64 of their little-endian bytes, 128 characters per
//!   step and env: with the default 10 s episodes at most ~62 KiB per env, ~4.1 MB for 64
//!   envs (~2 MB mid-episode), next to the ~22 MB of weights and optimiser state.

use cojump_core::backend::PhysicsBackend;
use cojump_core::curriculum::{CurriculumSet, TaskParams, TrainingStats, Transition};
use cojump_core::metrics::{Aggregate, EpisodeMetrics};
use cojump_core::task::env::EnvSettings;
use cojump_core::task::observation::{ACTION_DIM, OBS_DIM, STATE_DIM};
use cojump_core::task::reward::N_TERMS;
use cojump_native::NativeBackend;
use cojump_trainers::{EnvMirror, MultiAgentVecEnv};
use serde::{Deserialize, Serialize};

use crate::config::TaskConfig;
use crate::vec_env::{Replay, VecEnv, VecEnvError};

/// Episodes finished since the last [`CojumpTraining::take_summary`].
#[derive(Debug, Clone, Default)]
pub struct EpisodeSummary {
    /// Their metrics.
    pub episodes: Vec<EpisodeMetrics>,
    /// Per-term reward sums over those episodes, `[Robot L, Robot J]` (divide by the episode
    /// count for the mean episode sum).
    pub term_sums: [[f64; N_TERMS]; 2],
}

impl EpisodeSummary {
    /// Mean ± std of the metrics.
    pub fn aggregate(&self) -> Aggregate {
        Aggregate::from_episodes(&self.episodes)
    }

    /// Mean episode sum of each term, `[Robot L, Robot J]` (zeros without episodes).
    pub fn mean_terms(&self) -> [[f64; N_TERMS]; 2] {
        let n = self.episodes.len().max(1) as f64;
        self.term_sums.map(|r| r.map(|x| x / n))
    }
}

/// What a checkpoint keeps of the env side.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnvCheckpoint {
    /// The curricula (stages and counters).
    pub curricula: CurriculumSet,
    /// The statistics the curricula read.
    pub stats: TrainingStats,
    /// Every curriculum transition so far.
    pub transitions: Vec<Transition>,
    /// The task parameters of the next resets (`None` in checkpoints from before replay).
    #[serde(default)]
    pub next_params: Option<TaskParams>,
    /// The episodes in flight (`None` in checkpoints from before replay: they are restarted).
    #[serde(default)]
    pub in_flight: Option<InFlight>,
}

impl EnvCheckpoint {
    /// The task parameters of the next resets: those recorded, or (older checkpoints) the
    /// curricula's.
    pub fn current_params(&self) -> TaskParams {
        self.next_params.unwrap_or_else(|| self.curricula.params())
    }
}

/// The episodes in flight at a checkpoint, replayed by [`CojumpTraining::restore`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InFlight {
    /// The envs' seed (every episode's RNG stream derives from it).
    pub seed: u64,
    /// The longest episode, policy steps (`None`: no finite time-out).
    pub episode_steps: Option<u64>,
    /// One record per env.
    pub envs: Vec<EnvReplay>,
}

/// One env's episode in flight.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnvReplay {
    /// The episode's index (the env's episode counter before its reset).
    pub episode: u64,
    /// The task parameters it was reset with.
    pub params: TaskParams,
    /// Policy steps taken since its reset.
    pub steps: u64,
    /// The actions of those steps: base64 (standard, padded) of the f32s' little-endian
    /// bytes, per step Robot L's 12 then Robot J's 12.
    pub actions: String,
    /// FNV-1a (hex) of the bits of the env's observations and critic state at the
    /// checkpoint; the replay must reproduce them.
    pub check: String,
}

/// One env's replay record while training (see the [module docs](self)).
#[derive(Debug, Clone)]
struct EpisodeLog {
    episode: u64,
    params: TaskParams,
    /// Two rows per step: Robot L's action, Robot J's action.
    actions: Vec<[f32; ACTION_DIM]>,
}

/// Steps preallocated per env log at most (a longer episode grows its log).
const MAX_PREALLOCATED_STEPS: u64 = 1 << 16;

/// The policy step on which `settings`' time-out ends an episode (`None` without a finite
/// one), computed as the env's termination does (`steps × policy_dt ≥ episode_length`).
pub fn episode_steps(settings: &EnvSettings) -> Option<u64> {
    let dt = settings.policy_dt();
    let len = settings.success.episode_length;
    let guess = (len / dt).ceil();
    if !(guess.is_finite() && guess < 1e15) {
        return None;
    }
    let mut n = (guess as u64).max(1);
    while n > 1 && (n - 1) as f64 * dt >= len {
        n -= 1;
    }
    while (n as f64) * dt < len {
        n += 1;
    }
    Some(n)
}

/// The Co-jump task as a two-agent batched env with curricula.
pub struct CojumpTraining<B: PhysicsBackend = NativeBackend> {
    venv: VecEnv<B>,
    curricula: CurriculumSet,
    stats: TrainingStats,
    transitions: Vec<Transition>,
    actions_l: Vec<[f32; ACTION_DIM]>,
    actions_j: Vec<[f32; ACTION_DIM]>,
    summary: EpisodeSummary,
    logs: Vec<EpisodeLog>,
    episode_steps: Option<u64>,
}

impl<B: PhysicsBackend> std::fmt::Debug for CojumpTraining<B> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CojumpTraining")
            .field("venv", &self.venv)
            .field("stats", &self.stats)
            .finish_non_exhaustive()
    }
}

/// Why the Co-jump training env refused.
#[derive(Debug, thiserror::Error)]
pub enum TrainingEnvError {
    /// The config's robots or curricula are invalid.
    #[error("{0}")]
    Config(String),
    /// The vectorised env failed.
    #[error(transparent)]
    Env(#[from] VecEnvError),
    /// A checkpoint made for another setup: `field` differs.
    #[error("checkpoint: {field} is {found}, this run has {expected}")]
    CheckpointMismatch {
        /// What differs.
        field: &'static str,
        /// This run's value.
        expected: String,
        /// The checkpoint's value.
        found: String,
    },
    /// A checkpoint's replay record of env `env` cannot be read.
    #[error("checkpoint: env {env}'s episode in flight: {reason}")]
    CheckpointCorrupt {
        /// The env.
        env: usize,
        /// What is wrong.
        reason: String,
    },
    /// Replaying env `env`'s episode in flight did not reproduce it.
    #[error(
        "checkpoint: replaying env {env}'s episode in flight did not reproduce it ({what}): the \
         config, the robots or the code changed since it was written"
    )]
    ReplayDiverged {
        /// The env.
        env: usize,
        /// How it differs.
        what: String,
    },
    /// An action batch of the wrong size.
    #[error("agent {agent}: action batch of {got} values, expected {expected}")]
    ActionSize {
        /// Agent index.
        agent: usize,
        /// Values expected.
        expected: usize,
        /// Values given.
        got: usize,
    },
}

impl CojumpTraining<NativeBackend> {
    /// `num_envs` envs of `cfg` on the native backend, seeded by `seed`, stepped on `threads`
    /// threads, at the curricula's first stages.
    pub fn new(
        cfg: &TaskConfig,
        num_envs: usize,
        seed: u64,
        threads: usize,
    ) -> Result<Self, TrainingEnvError> {
        let (l, j) = cfg
            .models()
            .map_err(|(k, r)| TrainingEnvError::Config(format!("{k}: {r}")))?;
        let venv = VecEnv::new(&l, &j, &cfg.env, num_envs, seed, threads)?;
        Self::from_vec_env(venv, cfg)
    }
}

impl<B: PhysicsBackend + Send> CojumpTraining<B> {
    /// Wraps an existing vectorised env (any backend) with `cfg`'s curricula.
    pub fn from_vec_env(mut venv: VecEnv<B>, cfg: &TaskConfig) -> Result<Self, TrainingEnvError> {
        let curricula = CurriculumSet::new(cfg.curriculum.clone())
            .map_err(|e| TrainingEnvError::Config(e.to_string()))?;
        let params = curricula.params();
        venv.set_task_params(params);
        let n = venv.num_envs();
        let episode_steps = episode_steps(venv.env(0).settings());
        let rows = 2 * episode_steps.unwrap_or(0).min(MAX_PREALLOCATED_STEPS) as usize;
        let logs = (0..n)
            .map(|i| EpisodeLog {
                episode: venv.env(i).episodes().saturating_sub(1),
                params,
                actions: Vec::with_capacity(rows),
            })
            .collect();
        Ok(CojumpTraining {
            venv,
            curricula,
            stats: TrainingStats::default(),
            transitions: Vec::new(),
            actions_l: vec![[0.0; ACTION_DIM]; n],
            actions_j: vec![[0.0; ACTION_DIM]; n],
            summary: EpisodeSummary::default(),
            logs,
            episode_steps,
        })
    }

    /// The envs' seed.
    pub fn seed(&self) -> u64 {
        self.venv.env(0).seed()
    }

    /// The longest episode in policy steps (`None` without a finite time-out).
    pub fn episode_steps(&self) -> Option<u64> {
        self.episode_steps
    }

    /// Policy steps env `i`'s episode in flight has taken (the length of its replay record).
    pub fn steps_in_flight(&self, i: usize) -> u64 {
        (self.logs[i].actions.len() / 2) as u64
    }

    /// Takes the envs out of lock-step after a reset (rsl_rl's `init_at_random_ep_len`, done by
    /// stepping): env `i`'s first episode is advanced by `k_i` zero-action steps, `k_i`
    /// uniform in `[0, episode_steps)` from the seed, so the jump windows of the envs are spread
    /// over the rollouts instead of all falling in the same one. The steps are recorded in the
    /// replay records (a resume reproduces them) but are not training samples: the statistics
    /// do not count them. Returns false, leaving every env freshly reset, when an episode would
    /// end during its zero-action steps (a task whose stack does not stand still).
    ///
    /// # Errors
    /// An env's error.
    pub fn stagger(&mut self) -> Result<bool, TrainingEnvError> {
        let Some(len) = self.episode_steps else {
            return Ok(true);
        };
        let n = self.venv.num_envs();
        let seed = self.seed();
        let zeros: Vec<Vec<[f32; ACTION_DIM]>> = (0..n)
            .map(|i| {
                let k = splitmix64(seed ^ splitmix64(i as u64)) % len;
                vec![[0.0; ACTION_DIM]; 2 * k as usize]
            })
            .collect();
        let params = *self.venv.task_params();
        let replays = replay_batch(self.logs.iter().map(|l| (l.episode, l.params)), &zeros);
        match self.venv.replay(&replays) {
            Ok(_) => {}
            Err(VecEnvError::ReplayEnded { .. }) => {
                self.venv.reset_all(&params)?;
                self.restart_logs(&params);
                return Ok(false);
            }
            Err(e) => return Err(e.into()),
        }
        self.venv.set_task_params(params);
        for (log, a) in self.logs.iter_mut().zip(&zeros) {
            log.actions.clear();
            log.actions.extend_from_slice(a);
        }
        Ok(true)
    }

    /// Starts every log afresh after [`VecEnv::reset_all`] with `params`.
    fn restart_logs(&mut self, params: &TaskParams) {
        for (i, log) in self.logs.iter_mut().enumerate() {
            log.episode = self.venv.env(i).episodes() - 1;
            log.params = *params;
            log.actions.clear();
        }
    }

    /// The vectorised env.
    pub fn vec_env(&self) -> &VecEnv<B> {
        &self.venv
    }

    /// The curricula.
    pub fn curricula(&self) -> &CurriculumSet {
        &self.curricula
    }

    /// The statistics so far.
    pub fn stats(&self) -> &TrainingStats {
        &self.stats
    }

    /// Every curriculum transition so far.
    pub fn transitions(&self) -> &[Transition] {
        &self.transitions
    }

    /// Replaces the statistics the curricula read (to carry a run's counters over, or to jump
    /// the curricula ahead) and updates the curricula until no threshold is met (a step moves
    /// each at most one stage): the transitions change the task parameters of the next
    /// resets. Curricula never go back, so lowering a counter moves no stage back.
    pub fn set_stats(&mut self, stats: TrainingStats) {
        self.stats = stats;
        // Every stage passed costs one update; no preset has more than a few dozen.
        for _ in 0..10_000 {
            let tr = self.curricula.update(&self.stats);
            if tr.is_empty() {
                break;
            }
            self.transitions.extend(tr);
        }
        self.venv.set_task_params(self.curricula.params());
    }

    /// One line of the curricula's current stages (`gravity 1/3: 7.94 m/s² | …`).
    pub fn curriculum_line(&self) -> String {
        self.curricula
            .curricula()
            .iter()
            .filter(|c| c.enabled())
            .map(|c| c.describe())
            .collect::<Vec<_>>()
            .join(" | ")
    }

    /// The episodes finished since the last call, and resets the accumulator.
    pub fn take_summary(&mut self) -> EpisodeSummary {
        std::mem::take(&mut self.summary)
    }

    /// The env side of a checkpoint (take it between iterations, after
    /// [`Self::take_summary`]: the summary is not part of it).
    pub fn checkpoint_state(&self) -> EnvCheckpoint {
        let out = self.venv.output();
        let envs = self
            .logs
            .iter()
            .enumerate()
            .map(|(i, log)| {
                let mut bytes = Vec::with_capacity(log.actions.len() * ACTION_DIM * 4);
                for x in log.actions.iter().flatten() {
                    bytes.extend_from_slice(&x.to_le_bytes());
                }
                EnvReplay {
                    episode: log.episode,
                    params: log.params,
                    steps: (log.actions.len() / 2) as u64,
                    actions: base64_encode(&bytes),
                    check: obs_hash(out, i),
                }
            })
            .collect();
        EnvCheckpoint {
            curricula: self.curricula.clone(),
            stats: self.stats,
            transitions: self.transitions.clone(),
            next_params: Some(*self.venv.task_params()),
            in_flight: Some(InFlight {
                seed: self.seed(),
                episode_steps: self.episode_steps,
                envs,
            }),
        }
    }

    /// Restores a checkpoint's env side: the curricula, statistics and next task parameters,
    /// and every env's episode in flight, replayed (see the [module docs](self)).
    ///
    /// # Errors
    /// [`TrainingEnvError::CheckpointMismatch`] (env count, episode length, seed),
    /// [`TrainingEnvError::CheckpointCorrupt`], [`TrainingEnvError::Config`] (curricula),
    /// checked before anything changes; [`TrainingEnvError::ReplayDiverged`] or an env error
    /// during the replay (the envs then need [`MultiAgentVecEnv::reset`]).
    ///
    /// A checkpoint without episodes in flight (written before replay existed) restores the
    /// curricula and statistics and restarts every episode: the resume is then statistical.
    pub fn restore(&mut self, ck: EnvCheckpoint) -> Result<(), TrainingEnvError> {
        let n = self.venv.num_envs();
        let Some(fl) = &ck.in_flight else {
            ck.curricula
                .validate()
                .map_err(|e| TrainingEnvError::Config(format!("checkpoint curricula: {e}")))?;
            self.curricula = ck.curricula;
            self.stats = ck.stats;
            self.transitions = ck.transitions;
            self.summary = EpisodeSummary::default();
            let p = ck.next_params.unwrap_or_else(|| self.curricula.params());
            self.venv.reset_all(&p)?;
            self.restart_logs(&p);
            return Ok(());
        };
        let mismatch = |field, expected: String, found: String| {
            Err(TrainingEnvError::CheckpointMismatch {
                field,
                expected,
                found,
            })
        };
        if fl.envs.len() != n {
            return mismatch("env count", n.to_string(), fl.envs.len().to_string());
        }
        if fl.episode_steps != self.episode_steps {
            let f = |s: Option<u64>| s.map_or("no time-out".into(), |k| format!("{k} steps"));
            return mismatch("episode length", f(self.episode_steps), f(fl.episode_steps));
        }
        if fl.seed != self.seed() {
            return mismatch("seed", self.seed().to_string(), fl.seed.to_string());
        }
        ck.curricula
            .validate()
            .map_err(|e| TrainingEnvError::Config(format!("checkpoint curricula: {e}")))?;
        let mut logs: Vec<Vec<[f32; ACTION_DIM]>> = Vec::with_capacity(n);
        for (env, r) in fl.envs.iter().enumerate() {
            let corrupt = |reason: String| TrainingEnvError::CheckpointCorrupt { env, reason };
            let bytes = base64_decode(&r.actions).map_err(|e| corrupt(format!("actions: {e}")))?;
            let row = ACTION_DIM * 4;
            if bytes.len() as u64 != r.steps * 2 * row as u64 {
                return Err(corrupt(format!(
                    "{} action bytes for {} steps, expected {} per step",
                    bytes.len(),
                    r.steps,
                    2 * row
                )));
            }
            if self.episode_steps.is_some_and(|max| r.steps >= max) {
                return Err(corrupt(format!(
                    "{} steps, but episodes end after {}",
                    r.steps,
                    self.episode_steps.unwrap_or(0)
                )));
            }
            let actions: Vec<[f32; ACTION_DIM]> = bytes
                .chunks_exact(row)
                .map(|c| {
                    core::array::from_fn(|k| {
                        f32::from_le_bytes([c[4 * k], c[4 * k + 1], c[4 * k + 2], c[4 * k + 3]])
                    })
                })
                .collect();
            if let Some(k) = actions.iter().flatten().position(|x| !x.is_finite()) {
                return Err(corrupt(format!("action value {k} is not finite")));
            }
            logs.push(actions);
        }

        let replays = replay_batch(fl.envs.iter().map(|r| (r.episode, r.params)), &logs);
        match self.venv.replay(&replays) {
            Ok(_) => {}
            Err(VecEnvError::ReplayEnded { index, step }) => {
                return Err(TrainingEnvError::ReplayDiverged {
                    env: index,
                    what: format!(
                        "its episode ended at step {step} of {}",
                        fl.envs[index].steps
                    ),
                })
            }
            Err(e) => return Err(e.into()),
        }
        let out = self.venv.output();
        if let Some(env) = (0..n).find(|&i| obs_hash(out, i) != fl.envs[i].check) {
            return Err(TrainingEnvError::ReplayDiverged {
                env,
                what: "its observations differ".into(),
            });
        }

        for ((log, r), actions) in self.logs.iter_mut().zip(&fl.envs).zip(&logs) {
            log.episode = r.episode;
            log.params = r.params;
            log.actions.clear();
            log.actions.extend_from_slice(actions);
        }
        self.venv
            .set_task_params(ck.next_params.unwrap_or_else(|| self.curricula.params()));
        self.curricula = ck.curricula;
        self.stats = ck.stats;
        self.transitions = ck.transitions;
        self.summary = EpisodeSummary::default();
        Ok(())
    }
}

/// One [`Replay`] per env: its episode and task parameters from `starts`, its actions from
/// `actions`.
fn replay_batch<'a>(
    starts: impl Iterator<Item = (u64, TaskParams)>,
    actions: &'a [Vec<[f32; ACTION_DIM]>],
) -> Vec<Replay<'a>> {
    starts
        .zip(actions)
        .map(|((episode, params), a)| Replay {
            episode,
            params,
            actions: a,
        })
        .collect()
}

/// SplitMix64's finaliser: a well-mixed 64-bit hash of `x`.
fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// FNV-1a over the bits of env `i`'s observations and critic state, as hex.
fn obs_hash(out: &crate::vec_env::BatchOutput, i: usize) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let it = out.obs_l[i]
        .iter()
        .chain(&out.obs_j[i])
        .chain(&out.state[i]);
    for x in it {
        for b in x.to_bits().to_le_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    format!("{h:016x}")
}

const B64: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// Standard base64 with padding (no dependency for one checkpoint field).
fn base64_encode(bytes: &[u8]) -> String {
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let v = (u32::from(c[0]) << 16)
            | (u32::from(*c.get(1).unwrap_or(&0)) << 8)
            | u32::from(*c.get(2).unwrap_or(&0));
        for k in 0..4 {
            if k <= c.len() {
                s.push(char::from(B64[((v >> (18 - 6 * k)) & 63) as usize]));
            } else {
                s.push('=');
            }
        }
    }
    s
}

/// Inverse of [`base64_encode`].
fn base64_decode(s: &str) -> Result<Vec<u8>, String> {
    let b = s.as_bytes();
    if !b.len().is_multiple_of(4) {
        return Err(format!("base64 length {} is not a multiple of 4", b.len()));
    }
    let mut out = Vec::with_capacity(b.len() / 4 * 3);
    for (q, c) in b.chunks_exact(4).enumerate() {
        let last = q + 1 == b.len() / 4;
        let pad = c.iter().rev().take_while(|&&x| x == b'=').count();
        if pad > 2 || (pad > 0 && !last) {
            return Err("misplaced base64 padding".into());
        }
        let mut v = 0u32;
        for &x in &c[..4 - pad] {
            let d = B64
                .iter()
                .position(|&y| y == x)
                .ok_or_else(|| format!("invalid base64 character {:?}", char::from(x)))?;
            v = (v << 6) | d as u32;
        }
        v <<= 6 * pad as u32;
        let bytes = [(v >> 16) as u8, (v >> 8) as u8, v as u8];
        out.extend_from_slice(&bytes[..3 - pad]);
    }
    Ok(out)
}

impl<B: PhysicsBackend + Send> MultiAgentVecEnv for CojumpTraining<B> {
    type Error = TrainingEnvError;

    fn num_envs(&self) -> usize {
        self.venv.num_envs()
    }

    fn num_agents(&self) -> usize {
        2
    }

    fn obs_dim(&self, _agent: usize) -> usize {
        OBS_DIM
    }

    fn state_dim(&self) -> usize {
        STATE_DIM
    }

    fn action_dim(&self, _agent: usize) -> usize {
        ACTION_DIM
    }

    fn reset(&mut self) -> Result<(), TrainingEnvError> {
        let p = self.curricula.params();
        self.venv.reset_all(&p)?;
        self.restart_logs(&p);
        Ok(())
    }

    fn step(&mut self, actions: &[&[f32]]) -> Result<(), TrainingEnvError> {
        let n = self.venv.num_envs();
        for (agent, buf) in [&mut self.actions_l, &mut self.actions_j]
            .into_iter()
            .enumerate()
        {
            let a = actions.get(agent).copied().unwrap_or(&[]);
            if a.len() != n * ACTION_DIM {
                return Err(TrainingEnvError::ActionSize {
                    agent,
                    expected: n * ACTION_DIM,
                    got: a.len(),
                });
            }
            for (dst, src) in buf.iter_mut().zip(a.chunks_exact(ACTION_DIM)) {
                dst.copy_from_slice(src);
            }
        }
        self.venv.step(&self.actions_l, &self.actions_j)?;
        let out = self.venv.output();
        // The replay records: an auto-reset env starts a new one (with the parameters its
        // reset used, those before this step's curriculum update); the others log the step.
        // A finished episode counts for the stage when its record's parameters (its reset's)
        // are those in force now.
        let reset_params = *self.venv.task_params();
        self.stats.timesteps += 1;
        self.stats.samples += n as u64;
        for (i, log) in self.logs.iter_mut().enumerate() {
            if let Some(m) = out.metrics[i] {
                self.stats
                    .count_episode(m.success, log.params == reset_params);
                self.summary.episodes.push(m);
                if let Some(t) = &out.final_terms[i] {
                    for r in 0..2 {
                        for k in 0..N_TERMS {
                            self.summary.term_sums[r][k] += t[r].values[k];
                        }
                    }
                }
            }
            if out.done(i) {
                log.episode = self.venv.env(i).episodes() - 1;
                log.params = reset_params;
                log.actions.clear();
            } else {
                log.actions.push(self.actions_l[i]);
                log.actions.push(self.actions_j[i]);
            }
        }
        let tr = self.curricula.update(&self.stats);
        if !tr.is_empty() {
            self.venv.set_task_params(self.curricula.params());
            self.transitions.extend(tr);
        }
        Ok(())
    }

    fn obs(&self, agent: usize) -> &[f32] {
        let o = self.venv.output();
        if agent == 0 {
            o.obs_l.as_flattened()
        } else {
            o.obs_j.as_flattened()
        }
    }

    fn state(&self) -> &[f32] {
        self.venv.output().state.as_flattened()
    }

    fn rewards(&self, agent: usize) -> &[f64] {
        let o = self.venv.output();
        if agent == 0 {
            &o.reward_l
        } else {
            &o.reward_j
        }
    }

    fn terminated(&self) -> &[bool] {
        &self.venv.output().terminated
    }

    fn truncated(&self) -> &[bool] {
        &self.venv.output().truncated
    }

    fn mirror(&self) -> Result<EnvMirror, String> {
        let m = self.venv.env(0).mirror().map_err(|e| e.to_string())?;
        let [ol, oj] = m.observations;
        let [al, aj] = m.actions;
        Ok(EnvMirror {
            observations: vec![ol, oj],
            actions: vec![al, aj],
            state: m.state,
        })
    }

    fn final_obs(&self, agent: usize, env: usize) -> Option<&[f32]> {
        let o = self.venv.output();
        let f = if agent == 0 {
            &o.final_obs_l
        } else {
            &o.final_obs_j
        };
        f.get(env)?.as_ref().map(|x| x.as_slice())
    }

    fn final_state(&self, env: usize) -> Option<&[f32]> {
        self.venv
            .output()
            .final_state
            .get(env)?
            .as_ref()
            .map(|x| x.as_slice())
    }

    fn actions_ignored(&self) -> Option<&[bool]> {
        Some(&self.venv.output().settling)
    }
}
