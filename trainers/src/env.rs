//! The batched multi-agent environment the trainers drive.
//!
//! It mirrors the Co-jump `VecEnv`'s `BatchOutput` (`obs_l/obs_j`, `state`, `reward_l/j`,
//! `terminated`, `truncated`, `final_obs_*`, `final_state`) with agents addressed by index,
//! flat row-major buffers (`num_envs × dim`) and gymnasium's *same-step* auto-reset:
//!
//! * after [`MultiAgentVecEnv::step`], an env whose episode ended (`terminated[i] ||
//!   truncated[i]`) has already been reset: [`MultiAgentVecEnv::obs`] and
//!   [`MultiAgentVecEnv::state`] hold the **new** episode's first observation/state, while
//!   [`MultiAgentVecEnv::rewards`], `terminated` and `truncated` are those of the **finished**
//!   episode's last step;
//! * [`MultiAgentVecEnv::final_obs`] / [`MultiAgentVecEnv::final_state`] return the finished
//!   episode's last observation/state for such an env (`None` where the episode did not end).
//!   The trainer reads them only for truncated envs, to bootstrap the time-out (see
//!   [`crate::ppo`]).

pub use cojump_core::task::mirror::SignedPermutation;

/// An env's left–right mirror symmetry: the signed permutations that send each agent's
/// observation and action, and the centralized state, to those of the mirror-image world.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvMirror {
    /// Per agent, its observation's mirror (`obs_dim(agent)` wide).
    pub observations: Vec<SignedPermutation>,
    /// Per agent, its action's mirror (`action_dim(agent)` wide).
    pub actions: Vec<SignedPermutation>,
    /// The centralized state's mirror (`state_dim()` wide).
    pub state: SignedPermutation,
}

/// A vector of `num_envs` independent episodes with `num_agents` agents each.
pub trait MultiAgentVecEnv {
    /// The env's error type.
    type Error: std::error::Error + Send + Sync + 'static;

    /// Number of parallel envs (rows of every buffer).
    fn num_envs(&self) -> usize;
    /// Number of agents (1 for single-agent PPO).
    fn num_agents(&self) -> usize;
    /// Observation width of `agent`.
    fn obs_dim(&self, agent: usize) -> usize;
    /// Width of the centralized (critic) state.
    fn state_dim(&self) -> usize;
    /// Action width of `agent`.
    fn action_dim(&self, agent: usize) -> usize;

    /// Starts every env's episode anew (observations and state readable afterwards). The
    /// trainer never calls it: call it once before the first iteration (and after a resume
    /// unless the env's own state was restored from the checkpoint's `extra` slot).
    ///
    /// # Errors
    /// Whatever the env refuses.
    fn reset(&mut self) -> Result<(), Self::Error>;

    /// Advances every env by one step; `actions[a]` is agent `a`'s `num_envs × action_dim(a)`
    /// batch. Ended episodes are auto-reset in the same call (see the [module docs](self)).
    ///
    /// # Errors
    /// Whatever the env refuses.
    fn step(&mut self, actions: &[&[f32]]) -> Result<(), Self::Error>;

    /// Agent `agent`'s current observations (`num_envs × obs_dim(agent)`).
    fn obs(&self, agent: usize) -> &[f32];
    /// The current centralized states (`num_envs × state_dim()`).
    fn state(&self) -> &[f32];
    /// Agent `agent`'s rewards of the last step (`num_envs`).
    fn rewards(&self, agent: usize) -> &[f64];
    /// Failure endings of the last step (`num_envs`).
    fn terminated(&self) -> &[bool];
    /// Time-out endings of the last step (`num_envs`).
    fn truncated(&self) -> &[bool];
    /// The finished episode's last observation of `agent` in env `env`, where it ended in the
    /// last step.
    fn final_obs(&self, agent: usize, env: usize) -> Option<&[f32]>;
    /// The finished episode's last centralized state in env `env`, where it ended in the last
    /// step.
    fn final_state(&self, env: usize) -> Option<&[f32]>;

    /// Per env (`num_envs`), whether the next [`Self::step`] ignores the actions it is given
    /// (e.g. a settling delay that holds the robots still): the reward and the next state then
    /// do not depend on the action, so its policy gradient is pure noise, and with
    /// `PpoConfig::mask_ignored_actions` the trainer leaves such samples out of the policy
    /// loss. `None` (the default): every action counts.
    fn actions_ignored(&self) -> Option<&[bool]> {
        None
    }

    /// The env's left–right mirror symmetry, for [`Symmetry::Augment`](crate::Symmetry).
    ///
    /// # Errors
    /// Why the env has none (the default: it defines none); a trainer asked to augment then
    /// refuses it with this reason.
    fn mirror(&self) -> Result<EnvMirror, String> {
        Err("this env defines no mirror symmetry".into())
    }
}
