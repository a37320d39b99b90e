//! A vectorised Co-jump environment: `N` independent [`CojumpEnv`]s on any physics backend
//! (the native one by default, [`VecEnv::new`]; any other with [`VecEnv::with_factory`]),
//! stepped in parallel on a rayon thread pool owned by the [`VecEnv`].
//!
//! * **Seeding.** Env `i` is built with the caller's seed and `env_index = i`, so every env has
//!   its own per-episode RNG stream (`EpisodeRng::new(seed, i, episode)`). Each env only ever
//!   touches its own state, so the results do not depend on the thread count or on the
//!   scheduling: the same seed gives bit-identical batches for 1, 2 or any number of threads.
//! * **Auto-reset** (gymnasium's "same-step" autoreset, as in skrl / SB3 `VecEnv`). When the
//!   step of env `i` ends its episode (`terminated[i] || truncated[i]`), env `i` is reset with
//!   the current [`TaskParams`] right after that step, inside the same [`VecEnv::step`] call.
//!   For such an env the [`BatchOutput`] holds:
//!   - `obs_l[i]`, `obs_j[i]`, `state[i]`: the **new** episode's first observations (what
//!     [`CojumpEnv::reset`] returned), i.e. what the policy acts on next;
//!   - `reward_l[i]`, `reward_j[i]`, `terminated[i]`, `truncated[i]`, `success[i]`,
//!     `metrics[i]` (`Some`): those of the **finished** episode's last step;
//!   - `final_obs_l[i]`, `final_obs_j[i]`, `final_state[i]`: the finished episode's last
//!     observations (for bootstrapping a truncated episode's value), `None` when not done.
//!
//!   An env whose episode did not end has `metrics[i] = None` and `final_*[i] = None`.
//! * **Errors** name the env ([`VecEnvError::Env`]). All envs are stepped even when one fails;
//!   the lowest failing index is reported and the batch's entries for failing envs are stale.
//!   A failed env is unusable until [`VecEnv::reset_all`].
//! * **Replay.** An episode is a function of `(seed, env_index, episode)`, the task parameters
//!   at its reset and the actions applied since, so [`VecEnv::replay`] rebuilds an env's
//!   state exactly from that record (what a training resume does instead of saving physics).

use std::fmt;

use cojump_core::backend::{BackendError, PhysicsBackend, Scene};
use cojump_core::curriculum::TaskParams;
use cojump_core::metrics::EpisodeMetrics;
use cojump_core::task::env::{CojumpEnv, EnvError, EnvSettings};
use cojump_core::task::observation::{ACTION_DIM, OBS_DIM, STATE_DIM};
use cojump_core::task::reward::RewardTerms;
use cojump_core::Model;
use cojump_native::NativeBackend;
use rayon::prelude::*;

/// What [`VecEnv`] can refuse.
#[derive(Debug)]
pub enum VecEnvError {
    /// Env `index` refused a call (construction, reset or step).
    Env {
        /// The env's index in the batch.
        index: usize,
        /// Its error.
        source: EnvError,
    },
    /// An action batch's length is not the number of envs.
    BatchSize {
        /// `"launcher"` or `"jumper"`.
        robot: &'static str,
        /// The number of envs.
        expected: usize,
        /// The batch's length.
        got: usize,
    },
    /// `num_envs` or `num_threads` is 0.
    Empty(&'static str),
    /// The thread pool could not be built.
    ThreadPool(String),
    /// [`VecEnv::replay`] got `got` episodes for `expected` envs.
    ReplayCount {
        /// The number of envs.
        expected: usize,
        /// The number of episodes given.
        got: usize,
    },
    /// [`VecEnv::replay`]: env `index`'s action log has an odd number of rows (it holds
    /// Robot L's and Robot J's action of every step).
    ReplayLog {
        /// The env's index in the batch.
        index: usize,
        /// The log's rows.
        rows: usize,
    },
    /// [`VecEnv::replay`]: env `index`'s episode ended at replayed step `step` (0-based),
    /// before its log did: the replay did not reproduce the logged episode.
    ReplayEnded {
        /// The env's index in the batch.
        index: usize,
        /// The step that ended it.
        step: usize,
    },
}

impl fmt::Display for VecEnvError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            VecEnvError::Env { index, source } => write!(f, "env {index}: {source}"),
            VecEnvError::BatchSize {
                robot,
                expected,
                got,
            } => write!(
                f,
                "{robot} action batch has {got} rows, expected {expected}"
            ),
            VecEnvError::Empty(what) => write!(f, "{what} must be ≥ 1"),
            VecEnvError::ThreadPool(e) => write!(f, "thread pool: {e}"),
            VecEnvError::ReplayCount { expected, got } => {
                write!(f, "replay of {got} episodes for {expected} envs")
            }
            VecEnvError::ReplayLog { index, rows } => write!(
                f,
                "env {index}: replay log of {rows} action rows, expected two per step"
            ),
            VecEnvError::ReplayEnded { index, step } => write!(
                f,
                "env {index}: the replayed episode ended at step {step}, before its action log"
            ),
        }
    }
}

impl std::error::Error for VecEnvError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            VecEnvError::Env { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// `a.zip(b).zip(c)…`: rayon's pairwise zip over any number of indexed iterators.
macro_rules! zip_fields {
    ($first:expr $(, $rest:expr)*) => { $first $(.zip($rest))* };
}

/// The pattern of the nested pairs [`zip_fields!`] yields: `((a, b), c)…`.
macro_rules! nested_pattern {
    (@acc $acc:tt ;) => { $acc };
    (@acc $acc:tt ; $next:ident $(, $rest:ident)*) => {
        nested_pattern!(@acc ($acc, $next) ; $($rest),*)
    };
    ($first:ident $(, $rest:ident)*) => { nested_pattern!(@acc $first ; $($rest),*) };
}

/// Declares [`BatchOutput`] (a `Vec` per field, one entry per env) and `Slot` (one env's
/// `&mut` to each entry, for the parallel loop) from one list of fields, each with its value
/// in a fresh batch: the two structs, the batch's construction and `Slot::clear` then cannot
/// drift apart when a field is added.
macro_rules! batch_output {
    (
        $(#[$meta:meta])*
        pub struct BatchOutput {
            $($(#[$doc:meta])* $field:ident: $ty:ty = $fresh:expr,)*
        }
    ) => {
        $(#[$meta])*
        pub struct BatchOutput {
            $($(#[$doc])* pub $field: Vec<$ty>,)*
        }

        /// Mutable references to one env's entries of a [`BatchOutput`].
        struct Slot<'a> {
            $($field: &'a mut $ty,)*
        }

        impl BatchOutput {
            fn new(n: usize) -> Self {
                BatchOutput {
                    $($field: vec![$fresh; n],)*
                }
            }

            /// Every env's view, for the parallel loop: the fields' iterators zipped, so that
            /// a step allocates no list of views.
            fn par_slots(&mut self) -> impl IndexedParallelIterator<Item = Slot<'_>> {
                zip_fields!($(self.$field.par_iter_mut()),*)
                    .map(|nested_pattern!($($field),*)| Slot { $($field,)* })
            }
        }

        impl Slot<'_> {
            /// Sets every entry to its value in a fresh batch.
            fn clear(&mut self) {
                $(*self.$field = $fresh;)*
            }
        }
    };
}

batch_output! {
    /// The per-env results of one [`VecEnv::step`] or [`VecEnv::reset_all`], preallocated once
    /// (every vector has one entry per env). See the [module docs](self) for what an
    /// auto-reset env's entries hold.
    #[derive(Debug, Clone, PartialEq)]
    pub struct BatchOutput {
        /// Robot L's observations (after an auto-reset: the new episode's first).
        obs_l: [f32; OBS_DIM] = [0.0; OBS_DIM],
        /// Robot J's observations (after an auto-reset: the new episode's first).
        obs_j: [f32; OBS_DIM] = [0.0; OBS_DIM],
        /// Critic states (after an auto-reset: the new episode's first).
        state: [f32; STATE_DIM] = [0.0; STATE_DIM],
        /// Robot L's rewards of this step (0 after [`VecEnv::reset_all`]).
        reward_l: f64 = 0.0,
        /// Robot J's rewards of this step (0 after [`VecEnv::reset_all`]).
        reward_j: f64 = 0.0,
        /// Failure endings of this step.
        terminated: bool = false,
        /// Time-out endings of this step.
        truncated: bool = false,
        /// This step's weighted reward terms `[Robot L, Robot J]` (zeros after a reset), whose
        /// sums are `reward_l` and `reward_j`.
        terms: [RewardTerms; 2] = [RewardTerms::default(); 2],
        /// Robot J's (latched) success of the episode this step belonged to.
        success: bool = false,
        /// Whether the env ignores the *next* step's actions (its episode — after an
        /// auto-reset, the new one — is in its settling delay): a trainer may leave those
        /// steps out of the policy loss.
        settling: bool = false,
        /// The finished episode's metrics, `Some` exactly where the episode ended this step.
        metrics: Option<EpisodeMetrics> = None,
        /// The finished episode's last Robot L observation, `Some` where it ended this step.
        final_obs_l: Option<[f32; OBS_DIM]> = None,
        /// The finished episode's last Robot J observation, `Some` where it ended this step.
        final_obs_j: Option<[f32; OBS_DIM]> = None,
        /// The finished episode's last critic state, `Some` where it ended this step.
        final_state: Option<[f32; STATE_DIM]> = None,
        /// The finished episode's per-term reward sums `[Robot L, Robot J]`, `Some` where it
        /// ended this step.
        final_terms: Option<[RewardTerms; 2]> = None,
    }
}

impl BatchOutput {
    /// The number of envs.
    pub fn len(&self) -> usize {
        self.obs_l.len()
    }

    /// Whether the batch has no env (never, for a built [`VecEnv`]).
    pub fn is_empty(&self) -> bool {
        self.obs_l.is_empty()
    }

    /// Whether env `i`'s episode ended this step (and it was auto-reset).
    pub fn done(&self, i: usize) -> bool {
        self.terminated[i] || self.truncated[i]
    }
}

/// An env's observations `(Robot L, Robot J, critic state)`, as [`CojumpEnv::reset`] gives them.
type Observations = ([f32; OBS_DIM], [f32; OBS_DIM], [f32; STATE_DIM]);

impl Slot<'_> {
    fn write_obs<B: PhysicsBackend>(
        &mut self,
        env: &CojumpEnv<B>,
        (obs_l, obs_j, state): Observations,
    ) {
        *self.obs_l = obs_l;
        *self.obs_j = obs_j;
        *self.state = state;
        *self.settling = env.settling();
    }

    fn write_reset<B: PhysicsBackend>(
        &mut self,
        env: &mut CojumpEnv<B>,
        params: &TaskParams,
    ) -> Result<(), EnvError> {
        let obs = env.reset(params)?;
        self.clear();
        self.write_obs(env, obs);
        Ok(())
    }

    fn write_step<B: PhysicsBackend>(
        &mut self,
        env: &mut CojumpEnv<B>,
        params: &TaskParams,
        action_l: &[f32; ACTION_DIM],
        action_j: &[f32; ACTION_DIM],
    ) -> Result<(), EnvError> {
        let out = env.step(action_l, action_j)?;
        *self.reward_l = out.reward_l;
        *self.reward_j = out.reward_j;
        *self.terminated = out.terminated;
        *self.truncated = out.truncated;
        *self.terms = [out.terms_l, out.terms_j];
        *self.success = out.success;
        *self.metrics = out.metrics;
        let done = out.terminated || out.truncated;
        *self.final_obs_l = done.then_some(out.obs_l);
        *self.final_obs_j = done.then_some(out.obs_j);
        *self.final_state = done.then_some(out.state);
        *self.final_terms = if done { out.episode_terms } else { None };
        let obs = if done {
            env.reset(params)?
        } else {
            (out.obs_l, out.obs_j, out.state)
        };
        self.write_obs(env, obs);
        Ok(())
    }
}

/// One env's episode for [`VecEnv::replay`]: how it was started and the actions applied since.
#[derive(Debug, Clone, Copy)]
pub struct Replay<'a> {
    /// The episode's index (what [`CojumpEnv::episodes`] was before its reset).
    pub episode: u64,
    /// The task parameters it was reset with.
    pub params: TaskParams,
    /// The actions applied since its reset, two rows per step: Robot L's, then Robot J's.
    pub actions: &'a [[f32; ACTION_DIM]],
}

/// `N` Co-jump envs on backend `B` (native by default), stepped in parallel with auto-reset.
pub struct VecEnv<B: PhysicsBackend = NativeBackend> {
    envs: Vec<CojumpEnv<B>>,
    params: TaskParams,
    pool: rayon::ThreadPool,
    output: BatchOutput,
    errors: Vec<Option<EnvError>>,
}

impl<B: PhysicsBackend> fmt::Debug for VecEnv<B> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("VecEnv")
            .field("num_envs", &self.envs.len())
            .field("num_threads", &self.pool.current_num_threads())
            .field("params", &self.params)
            .finish_non_exhaustive()
    }
}

fn native_factory(scene: &Scene) -> Result<NativeBackend, BackendError> {
    NativeBackend::new(scene)
}

impl VecEnv<NativeBackend> {
    /// `num_envs` envs of `launcher` and `jumper` with `settings` on the native backend, env
    /// `i` seeded by `(seed, env_index = i)`, stepped on a pool of `num_threads` threads. Task
    /// parameters start at [`TaskParams::default`]; call [`Self::reset_all`] before
    /// [`Self::step`].
    pub fn new(
        launcher: &Model,
        jumper: &Model,
        settings: &EnvSettings,
        num_envs: usize,
        seed: u64,
        num_threads: usize,
    ) -> Result<Self, VecEnvError> {
        Self::with_factory(
            launcher,
            jumper,
            settings,
            num_envs,
            seed,
            num_threads,
            native_factory,
        )
    }
}

impl<B: PhysicsBackend + Send> VecEnv<B> {
    /// As [`VecEnv::new`], on the backend `factory` builds (called at every env's reset).
    pub fn with_factory<F>(
        launcher: &Model,
        jumper: &Model,
        settings: &EnvSettings,
        num_envs: usize,
        seed: u64,
        num_threads: usize,
        factory: F,
    ) -> Result<Self, VecEnvError>
    where
        F: Fn(&Scene) -> Result<B, BackendError> + Clone + Send + Sync + 'static,
    {
        if num_envs == 0 {
            return Err(VecEnvError::Empty("num_envs"));
        }
        if num_threads == 0 {
            return Err(VecEnvError::Empty("num_threads"));
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(num_threads)
            .build()
            .map_err(|e| VecEnvError::ThreadPool(e.to_string()))?;
        let envs = (0..num_envs)
            .map(|i| {
                CojumpEnv::new(
                    launcher.clone(),
                    jumper.clone(),
                    factory.clone(),
                    settings.clone(),
                    seed,
                    i as u64,
                )
                .map_err(|source| VecEnvError::Env { index: i, source })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(VecEnv {
            envs,
            params: TaskParams::default(),
            pool,
            output: BatchOutput::new(num_envs),
            errors: (0..num_envs).map(|_| None).collect(),
        })
    }

    /// The number of envs.
    pub fn num_envs(&self) -> usize {
        self.envs.len()
    }

    /// The pool's thread count.
    pub fn num_threads(&self) -> usize {
        self.pool.current_num_threads()
    }

    /// The task parameters used by the next reset (explicit or automatic).
    pub fn task_params(&self) -> &TaskParams {
        &self.params
    }

    /// Sets the task parameters for every later reset (curricula). Running episodes keep
    /// theirs; [`Self::reset_all`] takes its own and also stores them here.
    pub fn set_task_params(&mut self, params: TaskParams) {
        self.params = params;
    }

    /// Env `i`.
    pub fn env(&self, i: usize) -> &CojumpEnv<B> {
        &self.envs[i]
    }

    /// The last batch.
    pub fn output(&self) -> &BatchOutput {
        &self.output
    }

    /// Runs `f` on every env with its slot of the batch and its item of `per_env`, in
    /// parallel on the pool, then reports the lowest-index error.
    fn for_each_env<I, F>(&mut self, per_env: I, f: F) -> Result<(), VecEnvError>
    where
        I: IndexedParallelIterator,
        F: Fn(&mut CojumpEnv<B>, &mut Slot<'_>, I::Item) -> Result<(), EnvError> + Sync + Send,
    {
        let slots = self.output.par_slots();
        self.pool.install(|| {
            self.envs
                .par_iter_mut()
                .zip(slots)
                .zip(self.errors.par_iter_mut())
                .zip(per_env)
                .for_each(|(((env, mut slot), err), item)| {
                    *err = f(env, &mut slot, item).err();
                });
        });
        self.first_error()
    }

    /// Stores `params` as the current task parameters and resets every env with them.
    /// Observations are the new episodes' first; rewards 0, flags false, metrics `None`.
    pub fn reset_all(&mut self, params: &TaskParams) -> Result<&BatchOutput, VecEnvError> {
        self.params = *params;
        let n = self.envs.len();
        self.for_each_env(rayon::iter::repeat_n(params, n), |env, slot, params| {
            slot.write_reset(env, params)
        })?;
        Ok(&self.output)
    }

    /// Steps env `i` with `actions_l[i]`, `actions_j[i]`, in parallel, auto-resetting every env
    /// whose episode ends (see the [module docs](self)).
    pub fn step(
        &mut self,
        actions_l: &[[f32; ACTION_DIM]],
        actions_j: &[[f32; ACTION_DIM]],
    ) -> Result<&BatchOutput, VecEnvError> {
        let n = self.envs.len();
        for (robot, a) in [("launcher", actions_l), ("jumper", actions_j)] {
            if a.len() != n {
                return Err(VecEnvError::BatchSize {
                    robot,
                    expected: n,
                    got: a.len(),
                });
            }
        }
        let params = self.params;
        self.for_each_env(
            actions_l.par_iter().zip(actions_j.par_iter()),
            |env, slot, (ul, uj)| slot.write_step(env, &params, ul, uj),
        )?;
        Ok(&self.output)
    }

    /// Re-runs one episode per env: resets env `i` as episode `episodes[i].episode` with its
    /// parameters and steps it with its logged actions, in parallel. Physics and every
    /// per-episode draw are deterministic, so each env ends in the state it had after those
    /// actions (observations, RNG, accumulators, lag and delay buffers), and the batch holds
    /// the last replayed step's entries (the reset's for an empty log). The task parameters
    /// of later resets ([`Self::task_params`]) are not changed.
    ///
    /// # Errors
    /// [`VecEnvError::ReplayCount`], [`VecEnvError::ReplayLog`] (nothing is stepped), an env's
    /// error, or [`VecEnvError::ReplayEnded`] when an episode ends before its log does
    /// (the lowest index of each kind; the envs then need [`Self::reset_all`]).
    pub fn replay(&mut self, episodes: &[Replay<'_>]) -> Result<&BatchOutput, VecEnvError> {
        if episodes.len() != self.envs.len() {
            return Err(VecEnvError::ReplayCount {
                expected: self.envs.len(),
                got: episodes.len(),
            });
        }
        if let Some(index) = episodes
            .iter()
            .position(|r| !r.actions.len().is_multiple_of(2))
        {
            return Err(VecEnvError::ReplayLog {
                index,
                rows: episodes[index].actions.len(),
            });
        }
        let mut ended: Vec<Option<usize>> = vec![None; episodes.len()];
        self.for_each_env(
            episodes.par_iter().zip(ended.par_iter_mut()),
            |env, slot, (r, end)| {
                env.set_next_episode(r.episode);
                slot.write_reset(env, &r.params)?;
                for (k, step) in r.actions.chunks_exact(2).enumerate() {
                    slot.write_step(env, &r.params, &step[0], &step[1])?;
                    if *slot.terminated || *slot.truncated {
                        *end = Some(k);
                        break;
                    }
                }
                Ok(())
            },
        )?;
        if let Some((index, step)) = ended
            .iter()
            .enumerate()
            .find_map(|(i, e)| e.map(|k| (i, k)))
        {
            return Err(VecEnvError::ReplayEnded { index, step });
        }
        Ok(&self.output)
    }

    /// The lowest-index error of the last batch call, taken out.
    fn first_error(&mut self) -> Result<(), VecEnvError> {
        let mut first = None;
        for (index, e) in self.errors.iter_mut().enumerate() {
            if let Some(source) = e.take() {
                if first.is_none() {
                    first = Some(VecEnvError::Env { index, source });
                }
            }
        }
        first.map_or(Ok(()), Err)
    }
}
