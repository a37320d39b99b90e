//! Training the Co-jump task: [`CojumpTraining`] wraps a [`VecEnv`] with the curricula and the
//! training statistics they read, and presents it to the trainers as a two-agent
//! [`MultiAgentVecEnv`] (agent 0 = Robot L, agent 1 = Robot J; each sees its own 52-d
//! observation, MAPPO's critics the 107-d centralized state).
//!
//! * **Statistics.** `timesteps` counts steps of the whole batch (skrl's count, the unit of the
//!   paper's 15k/20k/25k gravity thresholds); `successes` and `episodes` count finished
//!   episodes over all envs.
//! * **Curricula** are updated after every batch step; a transition changes the task parameters
//!   of the *next* resets (episodes in flight keep theirs) and is kept for the log.
//! * **Episode summaries** (the paper's metrics and every reward term's episode sum, per robot)
//!   accumulate until [`CojumpTraining::take_summary`] drains them, once per iteration.
//! * **Resume.** [`CojumpTraining::checkpoint_state`] holds the curricula, the statistics and
//!   each env's episode counter; [`CojumpTraining::restore`] puts them back and restarts every
//!   env's episode. Trainer state (weights, optimiser, scalers, RNG) resumes exactly; the
//!   episodes in flight at the checkpoint are restarted rather than continued (their physics
//!   state is not saved), so a resumed Co-jump run is statistically, not bitwise, the
//!   uninterrupted one.

use cojump_core::backend::PhysicsBackend;
use cojump_core::curriculum::{CurriculumSet, TrainingStats, Transition};
use cojump_core::metrics::{Aggregate, EpisodeMetrics};
use cojump_core::task::observation::{ACTION_DIM, OBS_DIM, STATE_DIM};
use cojump_core::task::reward::N_TERMS;
use cojump_native::NativeBackend;
use cojump_trainers::MultiAgentVecEnv;
use serde::{Deserialize, Serialize};

use crate::config::TaskConfig;
use crate::vec_env::{VecEnv, VecEnvError};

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
        venv.set_task_params(curricula.params());
        let n = venv.num_envs();
        Ok(CojumpTraining {
            venv,
            curricula,
            stats: TrainingStats::default(),
            transitions: Vec::new(),
            actions_l: vec![[0.0; ACTION_DIM]; n],
            actions_j: vec![[0.0; ACTION_DIM]; n],
            summary: EpisodeSummary::default(),
        })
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

    /// The env side of a checkpoint.
    pub fn checkpoint_state(&self) -> EnvCheckpoint {
        EnvCheckpoint {
            curricula: self.curricula.clone(),
            stats: self.stats,
            transitions: self.transitions.clone(),
        }
    }

    /// Restores a checkpoint's env side and restarts every env's episode under the restored
    /// curricula.
    pub fn restore(&mut self, ck: EnvCheckpoint) -> Result<(), TrainingEnvError> {
        ck.curricula
            .validate()
            .map_err(|e| TrainingEnvError::Config(format!("checkpoint curricula: {e}")))?;
        self.curricula = ck.curricula;
        self.stats = ck.stats;
        self.transitions = ck.transitions;
        let p = self.curricula.params();
        self.venv.reset_all(&p)?;
        Ok(())
    }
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
        let out = self.venv.step(&self.actions_l, &self.actions_j)?;
        self.stats.timesteps += 1;
        for i in 0..n {
            if let Some(m) = out.metrics[i] {
                self.stats.episodes += 1;
                self.stats.successes += u64::from(m.success);
                self.summary.episodes.push(m);
                if let Some(t) = &out.final_terms[i] {
                    for r in 0..2 {
                        for k in 0..N_TERMS {
                            self.summary.term_sums[r][k] += t[r].values[k];
                        }
                    }
                }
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
}
