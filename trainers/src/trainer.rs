//! The on-policy trainer for MAPPO, IPPO and single-agent PPO over a [`MultiAgentVecEnv`].
//!
//! One [`Trainer::iterate`] = one rollout of `config.rollout` env steps for every env, then
//! `epochs × minibatches` gradient steps per agent (see [`crate::ppo`] for the maths). Each
//! agent owns its actor, its state-independent log-std, its critic, its observation and value
//! scalers, its Adam state and its learning rate (as in skrl: nothing is shared between
//! agents); MAPPO's critics read the centralized state through one shared state scaler.
//!
//! Every buffer is sized at construction; the per-step path (normalisation, forward passes,
//! sampling, env step, bootstrap) and the per-minibatch path allocate nothing. An iteration
//! allocates only a few agent-sized vectors for its [`IterStats`].

use std::time::Instant;

use cojump_core::policy::MlpPolicy;
use faer::Par;
use rand_core::RngCore;
use rand_pcg::Pcg64Mcg;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::env::{EnvMirror, MultiAgentVecEnv};
use crate::error::{check_finite, check_finite_with, shape, Result, TrainError};
use crate::mlp::{par_for_threads, Adam, Mlp, MlpWorkspace};
use crate::ppo::{
    gae, gaussian_log_prob, kl_adaptive_lr, Mode, PpoConfig, Symmetry, ValueClip, HALF_LN_2PI,
};
use crate::scaler::RunningScaler;

/// Most agents an env may have (the action references live in a stack array).
pub const MAX_AGENTS: usize = 8;

/// The sizes a trainer was built for (checked against checkpoints).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct EnvDims {
    /// Parallel envs.
    pub num_envs: usize,
    /// Observation width per agent.
    pub obs_dims: Vec<usize>,
    /// Action width per agent.
    pub action_dims: Vec<usize>,
    /// Centralized state width.
    pub state_dim: usize,
}

impl EnvDims {
    /// Reads the sizes off an env.
    pub fn of<E: MultiAgentVecEnv>(env: &E) -> Self {
        let n = env.num_agents();
        EnvDims {
            num_envs: env.num_envs(),
            obs_dims: (0..n).map(|a| env.obs_dim(a)).collect(),
            action_dims: (0..n).map(|a| env.action_dim(a)).collect(),
            state_dim: env.state_dim(),
        }
    }

    /// Number of agents.
    pub fn num_agents(&self) -> usize {
        self.obs_dims.len()
    }
}

/// One agent's learned state and its buffers.
#[derive(Debug, Clone)]
pub struct Agent {
    /// Actor: observation → action mean.
    pub actor: Mlp,
    /// Critic: state (MAPPO) or observation → value (normalised units).
    pub critic: Mlp,
    /// State-independent log-std parameter (clamped when used).
    pub log_std: Vec<f32>,
    /// Observation normaliser.
    pub obs_scaler: RunningScaler,
    /// Value/return normaliser.
    pub value_scaler: RunningScaler,
    /// Adam state of the actor.
    pub adam_actor: Adam,
    /// Adam state of the critic.
    pub adam_critic: Adam,
    /// Adam state of the log-std.
    pub adam_log_std: Adam,
    /// Current learning rate.
    pub lr: f64,
    /// Running return of the current episode per env.
    pub(crate) ep_ret: Vec<f64>,
    buf: Buffers,
}

#[derive(Debug, Clone)]
struct Buffers {
    log_std_grad: Vec<f32>,
    ls_eff: Vec<f32>,
    dls: Vec<f64>,
    obs_raw: Vec<f32>,
    obs: Vec<f32>,
    act: Vec<f32>,
    logp: Vec<f64>,
    val: Vec<f64>,
    rew: Vec<f64>,
    done: Vec<bool>,
    adv: Vec<f64>,
    ret: Vec<f64>,
    last_val: Vec<f64>,
    adv32: Vec<f32>,
    ret32: Vec<f32>,
    val32: Vec<f32>,
    actor_ws: MlpWorkspace,
    critic_ws: MlpWorkspace,
    actor_mb_ws: MlpWorkspace,
    critic_mb_ws: MlpWorkspace,
    mb_obs: Vec<f32>,
    mb_cin: Vec<f32>,
    dmean: Vec<f32>,
    dval: Vec<f32>,
    tmp_in: Vec<f32>,
    tmp_idx: Vec<usize>,
    /// The rollout's observations and actions mirrored (observations normalised); empty
    /// unless the update augments.
    obs_m: Vec<f32>,
    act_m: Vec<f32>,
}

/// One agent's numbers for one iteration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AgentStats {
    /// Mean env reward per step over the rollout (without the time-out bootstrap).
    pub mean_reward: f64,
    /// Mean return of the episodes that ended during the rollout (`None` if none did).
    pub mean_episode_return: Option<f64>,
    /// Mean policy (surrogate) loss over the minibatches.
    pub policy_loss: f64,
    /// Mean value loss over the minibatches.
    pub value_loss: f64,
    /// Mean per-dimension entropy of the policy.
    pub entropy: f64,
    /// Mean approximate KL over the minibatches.
    pub kl: f64,
    /// Learning rate after this iteration's adaptation.
    pub lr: f64,
    /// Mean action standard deviation.
    pub std: f64,
    /// Mean pre-clip global gradient norm.
    pub grad_norm: f64,
}

/// What one [`Trainer::iterate`] did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IterStats {
    /// Iterations done, this one included.
    pub iteration: u64,
    /// Env steps (rows: steps × envs) collected so far.
    pub total_samples: u64,
    /// Episodes that ended during this rollout.
    pub episodes: usize,
    /// Mean length (steps) of those episodes (`None` if none ended).
    pub mean_episode_length: Option<f64>,
    /// Per-agent numbers.
    pub agents: Vec<AgentStats>,
    /// Samples (env rows) per wall second for the whole iteration.
    pub samples_per_s: f64,
    /// Seconds in `env.step`.
    pub time_env_s: f64,
    /// Seconds in normalisation, forward passes and sampling during the rollout.
    pub time_inference_s: f64,
    /// Seconds in GAE, scalers and gradient steps.
    pub time_update_s: f64,
}

impl IterStats {
    /// Column names of [`IterStats::csv_row`] for `num_agents` agents.
    pub fn csv_header(num_agents: usize) -> String {
        let mut h = String::from(
            "iteration,total_samples,rollout_episodes,mean_episode_length,samples_per_s,time_env_s,time_inference_s,time_update_s",
        );
        for a in 0..num_agents {
            for f in [
                "mean_reward",
                "mean_episode_return",
                "policy_loss",
                "value_loss",
                "entropy",
                "kl",
                "lr",
                "std",
                "grad_norm",
            ] {
                h.push_str(&format!(",agent{a}_{f}"));
            }
        }
        h
    }

    /// One CSV line (no newline); empty fields for `None`.
    pub fn csv_row(&self) -> String {
        let opt = |x: Option<f64>| x.map(|v| v.to_string()).unwrap_or_default();
        let mut s = format!(
            "{},{},{},{},{},{},{},{}",
            self.iteration,
            self.total_samples,
            self.episodes,
            opt(self.mean_episode_length),
            self.samples_per_s,
            self.time_env_s,
            self.time_inference_s,
            self.time_update_s
        );
        for a in &self.agents {
            s.push_str(&format!(
                ",{},{},{},{},{},{},{},{},{}",
                a.mean_reward,
                opt(a.mean_episode_return),
                a.policy_loss,
                a.value_loss,
                a.entropy,
                a.kl,
                a.lr,
                a.std,
                a.grad_norm
            ));
        }
        s
    }
}

/// MAPPO / IPPO / PPO trainer (see the [module docs](self)).
#[derive(Debug, Clone)]
pub struct Trainer {
    pub(crate) config: PpoConfig,
    pub(crate) dims: EnvDims,
    pub(crate) agents: Vec<Agent>,
    /// Centralized-state normaliser (MAPPO's critics).
    pub(crate) state_scaler: RunningScaler,
    pub(crate) rng: Pcg64Mcg,
    pub(crate) iteration: u64,
    /// Iterations the schedules (the annealed KL target) run over; `None`: no schedule.
    horizon: Option<u64>,
    pub(crate) total_samples: u64,
    pub(crate) ep_len: Vec<u64>,
    state_raw: Vec<f32>,
    state: Vec<f32>,
    /// Per rollout sample (`t · num_envs + i`): whether its action counts in the policy loss
    /// (false where the env ignored it and `mask_ignored_actions` is on).
    live: Vec<bool>,
    perm: Vec<u32>,
    par: Par,
    /// The env's mirror, kept when the update augments ([`Symmetry::Augment`]).
    mirror: Option<EnvMirror>,
    /// The rollout's centralized states mirrored and normalised (MAPPO with augmentation).
    state_m: Vec<f32>,
}

fn seed_rng(seed: u64) -> Pcg64Mcg {
    // Spread the seed over 128 bits (splitmix64 twice) so nearby seeds differ everywhere.
    let mut z = seed;
    let mut next = || {
        z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut x = z;
        x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        x ^ (x >> 31)
    };
    let hi = next();
    let lo = next();
    Pcg64Mcg::new((u128::from(hi) << 64) | u128::from(lo) | 1)
}

/// A standard normal pair by Box–Muller.
fn normal_pair(rng: &mut Pcg64Mcg) -> (f64, f64) {
    let u1 = ((rng.next_u64() >> 11) as f64 + 1.0) * (1.0 / 9_007_199_254_740_993.0);
    let u2 = (rng.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0);
    let r = (-2.0 * u1.ln()).sqrt();
    let th = std::f64::consts::TAU * u2;
    (r * th.cos(), r * th.sin())
}

impl Trainer {
    /// Builds a trainer for `env`'s sizes with freshly initialised networks.
    ///
    /// # Errors
    /// [`TrainError::Config`] for an invalid config or a mode that does not fit the env (PPO
    /// needs exactly one agent, MAPPO/IPPO at least one, at most [`MAX_AGENTS`]).
    pub fn new<E: MultiAgentVecEnv>(config: PpoConfig, env: &E) -> Result<Self> {
        config.validate()?;
        let dims = EnvDims::of(env);
        let na = dims.num_agents();
        let bad = |field: &'static str, reason: String| Err(TrainError::Config { field, reason });
        if na == 0 || na > MAX_AGENTS {
            return bad("num_agents", format!("{na} agents, need 1..={MAX_AGENTS}"));
        }
        if config.mode == Mode::Ppo && na != 1 {
            return bad(
                "mode",
                format!("single-agent PPO needs 1 agent, the env has {na}"),
            );
        }
        let n = dims.num_envs;
        if n == 0 {
            return bad("num_envs", "must be ≥ 1".into());
        }
        if dims.obs_dims.contains(&0) || dims.action_dims.contains(&0) {
            return bad("env dims", "an observation or action width is 0".into());
        }
        if config.mode == Mode::Mappo && dims.state_dim == 0 {
            return bad("state_dim", "MAPPO needs a centralized state".into());
        }
        let total = config.rollout * n;
        if total < config.minibatches {
            return bad(
                "minibatches",
                format!("{} minibatches for {total} samples", config.minibatches),
            );
        }
        if total > u32::MAX as usize {
            return bad("rollout", "rollout × envs exceeds 2³²".into());
        }
        let mirror = match config.symmetry {
            Symmetry::None => None,
            Symmetry::Augment => Some(checked_mirror(env, &dims, config.mode == Mode::Mappo)?),
        };
        let aug = mirror.is_some();
        let mb_cap = total.div_ceil(config.minibatches);
        // Rows of one minibatch's forward passes: its samples, then their mirror images.
        let mb_rows = if aug { 2 * mb_cap } else { mb_cap };
        let mut rng = seed_rng(config.seed);
        let mut agents = Vec::with_capacity(na);
        for a in 0..na {
            let (od, ad) = (dims.obs_dims[a], dims.action_dims[a]);
            let cd = if config.mode == Mode::Mappo {
                dims.state_dim
            } else {
                od
            };
            let mut asizes = vec![od];
            asizes.extend_from_slice(&config.actor_hidden);
            asizes.push(ad);
            let mut csizes = vec![cd];
            csizes.extend_from_slice(&config.critic_hidden);
            csizes.push(1);
            let actor = Mlp::new(&asizes, &mut rng)?;
            let critic = Mlp::new(&csizes, &mut rng)?;
            let buf = Buffers {
                log_std_grad: vec![0.0; ad],
                ls_eff: vec![0.0; ad],
                dls: vec![0.0; ad],
                obs_raw: vec![0.0; total * od],
                obs: vec![0.0; total * od],
                act: vec![0.0; total * ad],
                logp: vec![0.0; total],
                val: vec![0.0; total],
                rew: vec![0.0; total],
                done: vec![false; total],
                adv: vec![0.0; total],
                ret: vec![0.0; total],
                last_val: vec![0.0; n],
                adv32: vec![0.0; total],
                ret32: vec![0.0; total],
                val32: vec![0.0; total],
                actor_ws: actor.workspace(n),
                critic_ws: critic.workspace(n),
                actor_mb_ws: actor.workspace(mb_rows),
                critic_mb_ws: critic.workspace(mb_rows),
                mb_obs: vec![0.0; mb_rows * od],
                mb_cin: vec![0.0; mb_rows * cd],
                dmean: vec![0.0; mb_rows * ad],
                dval: vec![0.0; mb_rows],
                tmp_in: vec![0.0; n * cd.max(od)],
                tmp_idx: vec![0; n],
                obs_m: vec![0.0; if aug { total * od } else { 0 }],
                act_m: vec![0.0; if aug { total * ad } else { 0 }],
            };
            agents.push(Agent {
                adam_actor: Adam::new(actor.params().len(), config.adam),
                adam_critic: Adam::new(critic.params().len(), config.adam),
                adam_log_std: Adam::new(ad, config.adam),
                actor,
                critic,
                log_std: vec![config.initial_log_std; ad],
                obs_scaler: RunningScaler::new(od, config.scaler_clip, config.normalize_inputs),
                value_scaler: RunningScaler::new(
                    1,
                    config.value_scaler_clip,
                    config.normalize_values,
                ),
                lr: config.learning_rate,
                ep_ret: vec![0.0; n],
                buf,
            });
        }
        let sd = if config.mode == Mode::Mappo {
            dims.state_dim
        } else {
            0
        };
        Ok(Trainer {
            par: par_for_threads(config.threads),
            state_scaler: RunningScaler::new(sd, config.scaler_clip, config.normalize_inputs),
            state_raw: vec![0.0; total * sd],
            state: vec![0.0; total * sd],
            live: vec![true; total],
            perm: (0..total as u32).collect(),
            state_m: vec![
                0.0;
                if aug && config.mode == Mode::Mappo {
                    total * sd
                } else {
                    0
                }
            ],
            mirror,
            ep_len: vec![0; n],
            rng,
            iteration: 0,
            horizon: None,
            total_samples: 0,
            agents,
            dims,
            config,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &PpoConfig {
        &self.config
    }

    /// Sets every agent's learning rate to `lr`, clamped to `[lr_min, lr_max]` (a run resumed
    /// under a new `learning_rate`: the KL rule adapts from there; without it, it stays).
    pub fn set_learning_rate(&mut self, lr: f64) {
        let lr = lr.clamp(self.config.lr_min, self.config.lr_max);
        for ag in &mut self.agents {
            ag.lr = lr;
        }
    }

    /// The sizes the trainer was built for.
    pub fn dims(&self) -> &EnvDims {
        &self.dims
    }

    /// Iterations done.
    pub fn iteration(&self) -> u64 {
        self.iteration
    }

    /// Sets the iteration count the schedules run over (the run's budget: `cojump train` sets
    /// it to `--iterations`): the annealed KL target
    /// ([`PpoConfig::kl_threshold_final`]) reaches its final value at the horizon's last
    /// iteration and stays there after it. Unset, the target stays at its start (progress
    /// 0). A resumed run given a larger budget stretches the schedule: the target moves back
    /// up to where the new budget puts it.
    pub fn set_horizon(&mut self, iterations: u64) {
        self.horizon = Some(iterations.max(1));
    }

    /// Where the next update stands in the horizon, in [0, 1]: 0 at the first iteration, 1
    /// at the horizon's last and after it (0 with no horizon).
    pub fn progress(&self) -> f64 {
        self.horizon.map_or(0.0, |h| {
            (self.iteration as f64 / (h.saturating_sub(1)).max(1) as f64).min(1.0)
        })
    }

    /// Samples (steps × envs) collected so far.
    pub fn total_samples(&self) -> u64 {
        self.total_samples
    }

    /// The agents (networks, scalers, optimiser state).
    pub fn agents(&self) -> &[Agent] {
        &self.agents
    }

    /// The centralized-state scaler (dimension 0 unless MAPPO).
    pub fn state_scaler(&self) -> &RunningScaler {
        &self.state_scaler
    }

    /// Sets the matmul thread count (not part of the learned state; a resumed run may use
    /// another count, at the price of bit-exactness).
    pub fn set_threads(&mut self, threads: usize) {
        self.config.threads = threads.max(1);
        self.par = par_for_threads(self.config.threads);
    }

    fn check_env<E: MultiAgentVecEnv>(&self, env: &E) -> Result<()> {
        let d = EnvDims::of(env);
        if d != self.dims {
            return Err(TrainError::Config {
                field: "env",
                reason: format!("env sizes {d:?} differ from the trainer's {:?}", self.dims),
            });
        }
        Ok(())
    }

    /// Deterministic (mean) actions of `agent` for raw observations `obs` (`rows × obs_dim`,
    /// any number of rows: processed in chunks of `num_envs`) into `out` (`rows ×
    /// action_dim`).
    ///
    /// # Errors
    /// [`TrainError::Shape`] / [`TrainError::NonFinite`] for bad input.
    pub fn act_mean(&mut self, agent: usize, obs: &[f32], out: &mut [f32]) -> Result<()> {
        let par = self.par;
        let ag = self
            .agents
            .get_mut(agent)
            .ok_or_else(|| shape("agent index (agents)", self.dims.num_agents(), agent))?;
        let (od, ad) = (ag.actor.input_dim(), ag.actor.output_dim());
        if !obs.len().is_multiple_of(od) {
            return Err(shape("act_mean obs (multiple of obs_dim)", od, obs.len()));
        }
        let rows = obs.len() / od;
        if out.len() != rows * ad {
            return Err(shape("act_mean out", rows * ad, out.len()));
        }
        check_finite("act_mean obs", obs)?;
        let cap = ag.buf.actor_ws.capacity();
        for (oc, ac) in obs.chunks(cap * od).zip(out.chunks_mut(cap * ad)) {
            let tmp = &mut ag.buf.obs[..oc.len()];
            ag.obs_scaler.normalize(oc, tmp);
            let mean = ag.actor.forward(&mut ag.buf.actor_ws, tmp, par)?;
            ac.copy_from_slice(mean);
        }
        Ok(())
    }

    /// The deployment policy of `agent`: its actor with its observation normaliser, for
    /// [`cojump_core::policy`] (save it with [`MlpPolicy::to_bytes`]).
    ///
    /// # Errors
    /// [`TrainError::Shape`] for a bad agent index; [`TrainError::NonFinite`] if a weight is
    /// not finite.
    pub fn export_policy(&self, agent: usize) -> Result<MlpPolicy> {
        let ag = self
            .agents
            .get(agent)
            .ok_or_else(|| shape("agent index (agents)", self.dims.num_agents(), agent))?;
        let sizes = ag.actor.sizes().to_vec();
        let mut weights = Vec::new();
        let mut biases = Vec::new();
        for l in 0..ag.actor.num_layers() {
            let (fi, fo) = (sizes[l], sizes[l + 1]);
            let w = ag.actor.weight(l);
            // Column-major (out × in) → row by output.
            let mut t = vec![0.0f32; fi * fo];
            for i in 0..fi {
                for o in 0..fo {
                    t[o * fi + i] = w[i * fo + o];
                }
            }
            weights.push(t);
            biases.push(ag.actor.bias(l).to_vec());
        }
        let (mean, denom) = if ag.obs_scaler.enabled {
            (
                ag.obs_scaler.mean_f32().to_vec(),
                ag.obs_scaler.denom_f32().to_vec(),
            )
        } else {
            (vec![0.0; sizes[0]], vec![1.0; sizes[0]])
        };
        // A disabled scaler must not clamp: use the largest finite clip.
        let clip = if ag.obs_scaler.enabled {
            ag.obs_scaler.clip
        } else {
            f32::MAX
        };
        MlpPolicy::new(sizes, weights, biases, mean, denom, clip).map_err(|e| {
            TrainError::NonFinite {
                what: format!("agent {agent} exported policy: {e}"),
                index: 0,
            }
        })
    }

    /// One rollout + update. The env must have been [`MultiAgentVecEnv::reset`] once before
    /// the first call.
    ///
    /// # Errors
    /// [`TrainError::Env`] when the env fails, [`TrainError::Shape`] when its buffers have the
    /// wrong lengths, [`TrainError::NonFinite`] for NaN/∞ observations, rewards or losses.
    /// An error during the rollout leaves the networks untouched (the rollout is dropped; the
    /// RNG and episode trackers have moved on); a non-finite loss during the update may leave
    /// some agents' networks stepped: reload the last checkpoint.
    pub fn iterate<E: MultiAgentVecEnv>(&mut self, env: &mut E) -> Result<IterStats> {
        self.check_env(env)?;
        let t_start = Instant::now();
        let mut time_env = 0.0;
        let mut time_inf = 0.0;
        let n = self.dims.num_envs;
        let na = self.dims.num_agents();
        let t_len = self.config.rollout;
        let mappo = self.config.mode == Mode::Mappo;
        let sd = self.dims.state_dim;
        let gamma = self.config.gamma;
        let par = self.par;
        let mut rew_sum = vec![0.0f64; na];
        let mut ep_sum = vec![0.0f64; na];
        let mut episodes = 0usize;
        let mut ep_len_sum = 0u64;

        for t in 0..t_len {
            let t0 = Instant::now();
            if mappo {
                let s = env.state();
                if s.len() != n * sd {
                    return Err(shape("env state", n * sd, s.len()));
                }
                check_finite("env state", s)?;
                let r = t * n * sd..(t + 1) * n * sd;
                self.state_raw[r.clone()].copy_from_slice(s);
                self.state_scaler.normalize(s, &mut self.state[r]);
            }
            for (a, ag) in self.agents.iter_mut().enumerate() {
                let (od, ad) = (self.dims.obs_dims[a], self.dims.action_dims[a]);
                let o = env.obs(a);
                if o.len() != n * od {
                    return Err(shape(format!("env obs of agent {a}"), n * od, o.len()));
                }
                check_finite_with(o, || format!("env obs of agent {a}"))?;
                let ro = t * n * od..(t + 1) * n * od;
                ag.buf.obs_raw[ro.clone()].copy_from_slice(o);
                ag.obs_scaler.normalize(o, &mut ag.buf.obs[ro.clone()]);
                let mean = ag
                    .actor
                    .forward(&mut ag.buf.actor_ws, &ag.buf.obs[ro.clone()], par)?;
                // A diverged actor must not reach the env.
                check_finite_with(mean, || format!("agent {a} action means"))?;
                clamp_log_std_into(&ag.log_std, &self.config, &mut ag.buf.ls_eff);
                let ls = &ag.buf.ls_eff;
                let act = &mut ag.buf.act[t * n * ad..(t + 1) * n * ad];
                let mut spare: Option<f64> = None;
                for (k, (arow, mrow)) in act
                    .chunks_exact_mut(ad)
                    .zip(mean.chunks_exact(ad))
                    .enumerate()
                {
                    for d in 0..ad {
                        let e = match spare.take() {
                            Some(x) => x,
                            None => {
                                let (x, y) = normal_pair(&mut self.rng);
                                spare = Some(y);
                                x
                            }
                        };
                        arow[d] = mrow[d] + (f64::from(ls[d]).exp() * e) as f32;
                    }
                    ag.buf.logp[t * n + k] = gaussian_log_prob(arow, mrow, ls);
                }
                let cin: &[f32] = if mappo {
                    &self.state[t * n * sd..(t + 1) * n * sd]
                } else {
                    &ag.buf.obs[ro]
                };
                let v = ag.critic.forward(&mut ag.buf.critic_ws, cin, par)?;
                for (k, &vk) in v.iter().enumerate() {
                    ag.buf.val[t * n + k] = ag.value_scaler.denormalize_scalar(f64::from(vk));
                }
            }
            let t1 = Instant::now();
            time_inf += (t1 - t0).as_secs_f64();

            let live = &mut self.live[t * n..(t + 1) * n];
            match env.actions_ignored() {
                Some(ig) if self.config.mask_ignored_actions => {
                    if ig.len() != n {
                        return Err(shape("env actions_ignored", n, ig.len()));
                    }
                    live.iter_mut().zip(ig).for_each(|(l, &i)| *l = !i);
                }
                _ => live.fill(true),
            }
            {
                let mut refs: [&[f32]; MAX_AGENTS] = [&[]; MAX_AGENTS];
                for (a, ag) in self.agents.iter().enumerate() {
                    let ad = self.dims.action_dims[a];
                    refs[a] = &ag.buf.act[t * n * ad..(t + 1) * n * ad];
                }
                env.step(&refs[..na])
                    .map_err(|e| TrainError::Env(Box::new(e)))?;
            }
            let t2 = Instant::now();
            time_env += (t2 - t1).as_secs_f64();

            let term = env.terminated();
            let trunc = env.truncated();
            if term.len() != n {
                return Err(shape("env terminated", n, term.len()));
            }
            if trunc.len() != n {
                return Err(shape("env truncated", n, trunc.len()));
            }
            for i in 0..n {
                self.ep_len[i] += 1;
                if term[i] || trunc[i] {
                    episodes += 1;
                    ep_len_sum += self.ep_len[i];
                    self.ep_len[i] = 0;
                }
            }
            for (a, ag) in self.agents.iter_mut().enumerate() {
                let r = env.rewards(a);
                if r.len() != n {
                    return Err(shape(format!("env rewards of agent {a}"), n, r.len()));
                }
                if let Some(index) = r.iter().position(|x| !x.is_finite()) {
                    return Err(TrainError::NonFinite {
                        what: format!("env rewards of agent {a}"),
                        index,
                    });
                }
                let mut nb = 0;
                let cd = ag.critic.input_dim();
                for i in 0..n {
                    let k = t * n + i;
                    ag.buf.rew[k] = r[i];
                    ag.buf.done[k] = term[i] || trunc[i];
                    rew_sum[a] += r[i];
                    ag.ep_ret[i] += r[i];
                    if term[i] || trunc[i] {
                        ep_sum[a] += ag.ep_ret[i];
                        ag.ep_ret[i] = 0.0;
                    }
                    if trunc[i] && !term[i] {
                        let src = if mappo {
                            env.final_state(i)
                        } else {
                            env.final_obs(a, i)
                        };
                        let src = src.ok_or_else(|| {
                            TrainError::Env(
                                format!(
                                    "env {i} was truncated but gives no final observation/state"
                                )
                                .into(),
                            )
                        })?;
                        if src.len() != cd {
                            return Err(shape(
                                format!("final obs/state of env {i}"),
                                cd,
                                src.len(),
                            ));
                        }
                        check_finite_with(src, || format!("final obs/state of env {i}"))?;
                        let dst = &mut ag.buf.tmp_in[nb * cd..(nb + 1) * cd];
                        if mappo {
                            self.state_scaler.normalize(src, dst);
                        } else {
                            ag.obs_scaler.normalize(src, dst);
                        }
                        ag.buf.tmp_idx[nb] = i;
                        nb += 1;
                    }
                }
                if nb > 0 {
                    let v =
                        ag.critic
                            .forward(&mut ag.buf.critic_ws, &ag.buf.tmp_in[..nb * cd], par)?;
                    for (j, &vj) in v.iter().enumerate() {
                        let i = ag.buf.tmp_idx[j];
                        ag.buf.rew[t * n + i] +=
                            gamma * ag.value_scaler.denormalize_scalar(f64::from(vj));
                    }
                }
            }
            time_inf += t2.elapsed().as_secs_f64();
        }

        // Values after the last step.
        let t0 = Instant::now();
        for (a, ag) in self.agents.iter_mut().enumerate() {
            let cd = ag.critic.input_dim();
            let src = if mappo { env.state() } else { env.obs(a) };
            if src.len() != n * cd {
                return Err(shape("env obs/state after the rollout", n * cd, src.len()));
            }
            check_finite("env obs/state after the rollout", src)?;
            let dst = &mut ag.buf.tmp_in[..n * cd];
            if mappo {
                self.state_scaler.normalize(src, dst);
            } else {
                ag.obs_scaler.normalize(src, dst);
            }
            let v = ag
                .critic
                .forward(&mut ag.buf.critic_ws, &ag.buf.tmp_in[..n * cd], par)?;
            for (i, &vi) in v.iter().enumerate() {
                ag.buf.last_val[i] = ag.value_scaler.denormalize_scalar(f64::from(vi));
            }
        }
        time_inf += t0.elapsed().as_secs_f64();

        let t_upd = Instant::now();
        let agent_stats = self.update()?;
        let time_update = t_upd.elapsed().as_secs_f64();

        self.iteration += 1;
        self.total_samples += (t_len * n) as u64;
        let total = (t_len * n) as f64;
        let agents = agent_stats
            .into_iter()
            .enumerate()
            .map(|(a, mut s)| {
                s.mean_reward = rew_sum[a] / total;
                s.mean_episode_return = (episodes > 0).then(|| ep_sum[a] / episodes as f64);
                s
            })
            .collect();
        let wall = t_start.elapsed().as_secs_f64();
        Ok(IterStats {
            iteration: self.iteration,
            total_samples: self.total_samples,
            episodes,
            mean_episode_length: (episodes > 0).then(|| ep_len_sum as f64 / episodes as f64),
            agents,
            samples_per_s: total / wall.max(1e-12),
            time_env_s: time_env,
            time_inference_s: time_inf,
            time_update_s: time_update,
        })
    }

    fn update(&mut self) -> Result<Vec<AgentStats>> {
        // Taken out for the call and put back: no allocation.
        if let Some(mirror) = self.mirror.take() {
            self.mirror_rollout(&mirror);
            self.mirror = Some(mirror);
        }

        let progress = self.progress();
        let cfg = &self.config;
        let n = self.dims.num_envs;
        let total = cfg.rollout * n;
        let mappo = cfg.mode == Mode::Mappo;
        let sd = self.dims.state_dim;
        let par = self.par;

        for ag in &mut self.agents {
            let b = &mut ag.buf;
            gae(
                &b.rew,
                &b.val,
                &b.done,
                &b.last_val,
                cfg.gamma,
                cfg.lambda,
                &mut b.adv,
                &mut b.ret,
            )?;
            ag.value_scaler.update_scalar(&b.ret);
            for k in 0..total {
                b.ret32[k] = ag.value_scaler.normalize_scalar(b.ret[k]) as f32;
                b.val32[k] = ag.value_scaler.normalize_scalar(b.val[k]) as f32;
            }
            // Over the samples whose actions count (all of them unless masked; none left:
            // all, the policy loss being empty then anyway).
            let live = &self.live;
            let n_live = live.iter().filter(|&&l| l).count();
            let counted = |k: &usize| n_live == 0 || live[*k];
            let n_adv = if n_live == 0 { total } else { n_live };
            let mean = (0..total).filter(counted).map(|k| b.adv[k]).sum::<f64>() / n_adv as f64;
            let var = if n_adv > 1 {
                (0..total)
                    .filter(counted)
                    .map(|k| (b.adv[k] - mean) * (b.adv[k] - mean))
                    .sum::<f64>()
                    / (n_adv - 1) as f64
            } else {
                0.0
            };
            let inv = 1.0 / (var.sqrt() + 1e-8);
            for k in 0..total {
                b.adv32[k] = ((b.adv[k] - mean) * inv) as f32;
            }
        }

        let na = self.agents.len();
        // Per agent: policy, value, entropy, kl, grad norm, count.
        let mut acc = vec![[0.0f64; 6]; na];
        // The agents' networks and buffers are disjoint, so with a thread per agent each
        // agent's minibatch runs on its own thread with sequential matmuls: small GEMMs split
        // across threads scale poorly, and the result then equals the one-thread update
        // bit for bit (a run's numbers do not depend on its thread count).
        let by_agent = na > 1 && cfg.threads >= na;
        let agent_par = if by_agent {
            par_for_threads(cfg.threads / na)
        } else {
            par
        };
        let state = mappo.then_some((&self.state[..], &self.state_m[..], sd));
        // Start from the identity so the shuffles depend on the RNG alone (resume-exact).
        for (k, p) in self.perm.iter_mut().enumerate() {
            *p = k as u32;
        }
        for _epoch in 0..cfg.epochs {
            // Fisher–Yates with a multiply-shift bounded draw.
            for i in (1..total).rev() {
                let j = ((u128::from(self.rng.next_u64()) * (i as u128 + 1)) >> 64) as usize;
                self.perm.swap(i, j);
            }
            let mut kl_epoch = vec![0.0f64; na];
            for mb in 0..cfg.minibatches {
                let (s, e) = (
                    mb * total / cfg.minibatches,
                    (mb + 1) * total / cfg.minibatches,
                );
                let idx = &self.perm[s..e];
                let step = |((ag, acc), kl): ((&mut Agent, &mut [f64; 6]), &mut f64)| {
                    let [policy_loss, value_loss, entropy, k] =
                        minibatch_grads(ag, cfg, idx, &self.live, state, agent_par)?;
                    let st = [policy_loss, value_loss, entropy, k, clipped_step(ag, cfg)?];
                    *kl += st[3];
                    for q in 0..5 {
                        acc[q] += st[q];
                    }
                    acc[5] += 1.0;
                    Ok::<(), TrainError>(())
                };
                if by_agent {
                    self.agents
                        .par_iter_mut()
                        .zip(acc.par_iter_mut())
                        .zip(kl_epoch.par_iter_mut())
                        .try_for_each(step)?;
                } else {
                    self.agents
                        .iter_mut()
                        .zip(acc.iter_mut())
                        .zip(kl_epoch.iter_mut())
                        .try_for_each(step)?;
                }
            }
            for (a, ag) in self.agents.iter_mut().enumerate() {
                ag.lr = kl_adaptive_lr(cfg, ag.lr, kl_epoch[a] / cfg.minibatches as f64, progress);
            }
        }

        // Fold this rollout's raw inputs into the scalers, for the next rollout.
        for ag in &mut self.agents {
            ag.obs_scaler.update(&ag.buf.obs_raw);
        }
        if mappo {
            self.state_scaler.update(&self.state_raw);
        }

        Ok(self
            .agents
            .iter()
            .zip(&acc)
            .map(|(ag, s)| {
                let c = s[5].max(1.0);
                let ls = &ag.buf.ls_eff;
                AgentStats {
                    mean_reward: 0.0,
                    mean_episode_return: None,
                    policy_loss: s[0] / c,
                    value_loss: s[1] / c,
                    entropy: s[2] / c,
                    kl: s[3] / c,
                    lr: ag.lr,
                    std: ls.iter().map(|&l| f64::from(l).exp()).sum::<f64>() / ls.len() as f64,
                    grad_norm: s[4] / c,
                }
            })
            .collect())
    }
}

impl Trainer {
    /// Mirrors the rollout's raw observations and states (normalised after, with the
    /// rollout's frozen statistics) and its actions into the augmentation buffers.
    fn mirror_rollout(&mut self, mirror: &EnvMirror) {
        for (a, ag) in self.agents.iter_mut().enumerate() {
            let b = &mut ag.buf;
            let (om, am) = (&mirror.observations[a], &mirror.actions[a]);
            let (od, ad) = (om.len(), am.len());
            let row = &mut b.tmp_in[..od];
            for (raw, out) in b.obs_raw.chunks_exact(od).zip(b.obs_m.chunks_exact_mut(od)) {
                om.apply_rows(raw, row);
                ag.obs_scaler.normalize(row, out);
            }
            am.apply_rows(&b.act, &mut b.act_m[..b.act.len()]);
            debug_assert_eq!(b.act.len() % ad, 0);
        }
        if !self.state_m.is_empty() {
            let sm = &mirror.state;
            let sd = sm.len();
            // The first agent's row buffer is as wide as the state under MAPPO.
            let row = &mut self.agents[0].buf.tmp_in[..sd];
            for (raw, out) in self
                .state_raw
                .chunks_exact(sd)
                .zip(self.state_m.chunks_exact_mut(sd))
            {
                sm.apply_rows(raw, row);
                self.state_scaler.normalize(row, out);
            }
        }
    }
}

/// The env's mirror, checked against its sizes; the state map only where a critic reads the
/// state (MAPPO), since PPO and IPPO never mirror it.
fn checked_mirror<E: MultiAgentVecEnv>(
    env: &E,
    dims: &EnvDims,
    reads_state: bool,
) -> Result<EnvMirror> {
    let bad = |reason: String| {
        Err(TrainError::Config {
            field: "symmetry",
            reason,
        })
    };
    let m = match env.mirror() {
        Ok(m) => m,
        Err(why) => return bad(format!("cannot augment: {why}")),
    };
    let na = dims.num_agents();
    if m.observations.len() != na || m.actions.len() != na {
        return bad(format!(
            "the env's mirror has {} observation and {} action maps for {na} agents",
            m.observations.len(),
            m.actions.len()
        ));
    }
    for a in 0..na {
        if m.observations[a].len() != dims.obs_dims[a] || m.actions[a].len() != dims.action_dims[a]
        {
            return bad(format!(
                "agent {a}'s mirror maps {} / {} entries for observation / action widths {} / {}",
                m.observations[a].len(),
                m.actions[a].len(),
                dims.obs_dims[a],
                dims.action_dims[a]
            ));
        }
    }
    if reads_state && m.state.len() != dims.state_dim {
        return bad(format!(
            "the env's state mirror maps {} entries for a state of {}",
            m.state.len(),
            dims.state_dim
        ));
    }
    Ok(m)
}

/// Writes the log-std clamped to the config's range into `out`.
fn clamp_log_std_into(ls: &[f32], cfg: &PpoConfig, out: &mut [f32]) {
    for (o, &l) in out.iter_mut().zip(ls) {
        *o = l.clamp(cfg.log_std_min, cfg.log_std_max);
    }
}

/// Losses of one agent on one minibatch and their gradients (in the networks' and the
/// log-std's gradient buffers); returns `[policy loss, value loss, entropy, kl]`.
fn minibatch_grads(
    ag: &mut Agent,
    cfg: &PpoConfig,
    idx: &[u32],
    live: &[bool],
    state: Option<(&[f32], &[f32], usize)>,
    par: Par,
) -> Result<[f64; 4]> {
    let m = idx.len();
    // The mirrored rollout is there exactly when the trainer was built to augment.
    let aug = !ag.buf.obs_m.is_empty();
    // Rows `0..m` are the samples, `m..2m` (augmenting) their mirror images.
    let rows = if aug { 2 * m } else { m };
    let copies = if aug { 2.0 } else { 1.0 };
    // The policy terms average over the samples whose actions count; the KL over the
    // originals alone.
    let m_live = idx.iter().filter(|&&k| live[k as usize]).count();
    let inv_live = if m_live > 0 { 1.0 / m_live as f64 } else { 0.0 };
    let inv_live_rows = inv_live / copies;
    let od = ag.actor.input_dim();
    let ad = ag.actor.output_dim();
    let b = &mut ag.buf;
    for (j, &k) in idx.iter().enumerate() {
        let k = k as usize;
        b.mb_obs[j * od..(j + 1) * od].copy_from_slice(&b.obs[k * od..(k + 1) * od]);
        if aug {
            b.mb_obs[(m + j) * od..(m + j + 1) * od]
                .copy_from_slice(&b.obs_m[k * od..(k + 1) * od]);
        }
    }
    if let Some((s, s_m, sd)) = state {
        for (j, &k) in idx.iter().enumerate() {
            let k = k as usize;
            b.mb_cin[j * sd..(j + 1) * sd].copy_from_slice(&s[k * sd..(k + 1) * sd]);
            if aug {
                b.mb_cin[(m + j) * sd..(m + j + 1) * sd]
                    .copy_from_slice(&s_m[k * sd..(k + 1) * sd]);
            }
        }
    }
    clamp_log_std_into(&ag.log_std, cfg, &mut b.ls_eff);
    let ls = &b.ls_eff;
    let mean = ag
        .actor
        .forward(&mut b.actor_mb_ws, &b.mb_obs[..rows * od], par)?;
    let inv_m = 1.0 / rows as f64;
    let (lo, hi) = (
        1.0 - f64::from(cfg.ratio_clip),
        1.0 + f64::from(cfg.ratio_clip),
    );
    let mut policy_loss = 0.0;
    let mut kl = 0.0;
    b.dls.fill(0.0);
    for j in 0..rows {
        let original = j < m;
        let k = idx[if original { j } else { j - m }] as usize;
        if !live[k] {
            b.dmean[j * ad..(j + 1) * ad].fill(0.0);
            continue;
        }
        let a = if original {
            &b.act[k * ad..(k + 1) * ad]
        } else {
            &b.act_m[k * ad..(k + 1) * ad]
        };
        let mu = &mean[j * ad..(j + 1) * ad];
        let logp = gaussian_log_prob(a, mu, ls);
        let r = logp - b.logp[k];
        let ratio = r.exp();
        if original {
            kl += (ratio - 1.0) - r;
        }
        let adv = f64::from(b.adv32[k]);
        let s1 = adv * ratio;
        let s2 = adv * ratio.clamp(lo, hi);
        policy_loss -= s1.min(s2) * inv_live_rows;
        let g = if s1 <= s2 {
            -adv * ratio * inv_live_rows
        } else {
            0.0
        };
        let dm = &mut b.dmean[j * ad..(j + 1) * ad];
        for d in 0..ad {
            let inv_sigma = (-f64::from(ls[d])).exp();
            let z = (f64::from(a[d]) - f64::from(mu[d])) * inv_sigma;
            dm[d] = (g * z * inv_sigma) as f32;
            b.dls[d] += g * (z * z - 1.0);
        }
    }
    let entropy = ls
        .iter()
        .map(|&l| 0.5 + HALF_LN_2PI + f64::from(l))
        .sum::<f64>()
        / ad as f64;
    // The entropy bonus is a mean over the counted samples too (none: no bonus).
    let ent_coef = if m_live > 0 {
        f64::from(cfg.entropy_coef)
    } else {
        0.0
    };
    for d in 0..ad {
        let g = b.dls[d] - ent_coef / ad as f64;
        let p = ag.log_std[d];
        let inside = p >= cfg.log_std_min && p <= cfg.log_std_max;
        b.log_std_grad[d] = if inside { g as f32 } else { 0.0 };
    }
    if !policy_loss.is_finite() {
        return Err(TrainError::NonFinite {
            what: "policy loss".into(),
            index: 0,
        });
    }
    ag.actor
        .backward(&mut b.actor_mb_ws, &b.dmean[..rows * ad], par)?;

    let cin: &[f32] = match state {
        Some((_, _, sd)) => &b.mb_cin[..rows * sd],
        None => &b.mb_obs[..rows * od],
    };
    let pred = ag.critic.forward(&mut b.critic_mb_ws, cin, par)?;
    let scale = f64::from(cfg.value_loss_scale);
    let vc = f64::from(cfg.value_clip);
    let mut value_loss = 0.0;
    for j in 0..rows {
        let k = idx[if j < m { j } else { j - m }] as usize;
        let p = f64::from(pred[j]);
        let vo = f64::from(b.val32[k]);
        let ret = f64::from(b.ret32[k]);
        let diff = p - vo;
        let inside = diff.abs() <= vc;
        let pc = vo + diff.clamp(-vc, vc);
        let (l, g) = match cfg.value_clip_mode {
            ValueClip::Skrl => (
                (pc - ret).powi(2),
                if inside { 2.0 * (pc - ret) } else { 0.0 },
            ),
            ValueClip::Max => {
                let (lu, lc) = ((p - ret).powi(2), (pc - ret).powi(2));
                if lu >= lc {
                    (lu, 2.0 * (p - ret))
                } else {
                    (lc, if inside { 2.0 * (pc - ret) } else { 0.0 })
                }
            }
            ValueClip::None => ((p - ret).powi(2), 2.0 * (p - ret)),
        };
        value_loss += scale * l * inv_m;
        b.dval[j] = (scale * g * inv_m) as f32;
    }
    if !value_loss.is_finite() {
        return Err(TrainError::NonFinite {
            what: "value loss".into(),
            index: 0,
        });
    }
    ag.critic
        .backward(&mut b.critic_mb_ws, &b.dval[..rows], par)?;
    Ok([policy_loss, value_loss, entropy, kl * inv_live])
}

/// One gradient step of one agent on the gradients [`minibatch_grads`] left (global grad-norm
/// clip, Adam); returns the pre-clip grad norm.
fn clipped_step(ag: &mut Agent, cfg: &PpoConfig) -> Result<f64> {
    let b = &mut ag.buf;
    let sq = |v: &[f32]| v.iter().map(|&x| f64::from(x) * f64::from(x)).sum::<f64>();
    let norm = (sq(ag.actor.grads()) + sq(&b.log_std_grad) + sq(ag.critic.grads())).sqrt();
    if !norm.is_finite() {
        return Err(TrainError::NonFinite {
            what: "gradient norm".into(),
            index: 0,
        });
    }
    let clip = f64::from(cfg.grad_norm_clip);
    if clip > 0.0 {
        let coef = clip / (norm + 1e-6);
        if coef < 1.0 {
            let c = coef as f32;
            let (_, g) = ag.actor.params_and_grads();
            g.iter_mut().for_each(|x| *x *= c);
            let (_, g) = ag.critic.params_and_grads();
            g.iter_mut().for_each(|x| *x *= c);
            b.log_std_grad.iter_mut().for_each(|x| *x *= c);
        }
    }
    let lr = ag.lr as f32;
    let (p, g) = ag.actor.params_and_grads();
    ag.adam_actor.step(p, g, lr)?;
    let (p, g) = ag.critic.params_and_grads();
    ag.adam_critic.step(p, g, lr)?;
    ag.adam_log_std.step(&mut ag.log_std, &b.log_std_grad, lr)?;
    Ok(norm)
}

#[cfg(test)]
mod tests {
    use super::*;
    use cojump_core::task::mirror::SignedPermutation;

    /// Sizes only: the loss test never steps it.
    fn dims() -> crate::checkpoint::ShapeOnly {
        crate::checkpoint::ShapeOnly(EnvDims {
            num_envs: 16,
            obs_dims: vec![4, 4],
            action_dims: vec![2, 3],
            state_dim: 6,
        })
    }

    /// [`dims`] with a mirror (signed involutions of every width), so a trainer augments.
    struct Mirrored(crate::checkpoint::ShapeOnly);

    impl MultiAgentVecEnv for Mirrored {
        type Error = crate::checkpoint::NotAnEnv;
        fn num_envs(&self) -> usize {
            self.0.num_envs()
        }
        fn num_agents(&self) -> usize {
            self.0.num_agents()
        }
        fn obs_dim(&self, agent: usize) -> usize {
            self.0.obs_dim(agent)
        }
        fn state_dim(&self) -> usize {
            self.0.state_dim()
        }
        fn action_dim(&self, agent: usize) -> usize {
            self.0.action_dim(agent)
        }
        fn reset(&mut self) -> std::result::Result<(), Self::Error> {
            self.0.reset()
        }
        fn step(&mut self, a: &[&[f32]]) -> std::result::Result<(), Self::Error> {
            self.0.step(a)
        }
        fn obs(&self, agent: usize) -> &[f32] {
            self.0.obs(agent)
        }
        fn state(&self) -> &[f32] {
            self.0.state()
        }
        fn rewards(&self, agent: usize) -> &[f64] {
            self.0.rewards(agent)
        }
        fn terminated(&self) -> &[bool] {
            self.0.terminated()
        }
        fn truncated(&self) -> &[bool] {
            self.0.truncated()
        }
        fn final_obs(&self, agent: usize, env: usize) -> Option<&[f32]> {
            self.0.final_obs(agent, env)
        }
        fn final_state(&self, env: usize) -> Option<&[f32]> {
            self.0.final_state(env)
        }
        fn mirror(&self) -> std::result::Result<EnvMirror, String> {
            let p = |src: &[usize], sign: &[f32]| {
                SignedPermutation::new(src.to_vec(), sign.to_vec()).unwrap()
            };
            let obs = p(&[1, 0, 2, 3], &[1.0, 1.0, -1.0, 1.0]);
            Ok(EnvMirror {
                observations: vec![obs.clone(), obs],
                actions: vec![p(&[1, 0], &[-1.0, -1.0]), p(&[0, 2, 1], &[-1.0, 1.0, 1.0])],
                state: p(&[3, 4, 5, 0, 1, 2], &[1.0; 6]),
            })
        }
    }

    fn u(rng: &mut Pcg64Mcg) -> f32 {
        crate::mlp::uniform01(rng) * 2.0 - 1.0
    }

    /// The hand-derived PPO gradients (surrogate through the Gaussian log-density, value loss
    /// in each clip form, entropy through the log-std) against central differences of the
    /// loss along the gradient of each parameter group. Ratios and value predictions are
    /// kept strictly inside their clip bands so no kink lies within ±h. Augmented, the
    /// minibatch's image rows get observations (and states) of their own and actions as far
    /// from their own means as the originals', so they share the originals' ratio band. Their
    /// value predictions are not held in the clip band (their inputs are free), so the step is
    /// 2e-4: at 1e-3 one image crossed a clip edge and the critic's difference was 6 % off.
    #[test]
    fn ppo_loss_gradients_match_finite_differences() {
        for mode in [Mode::Mappo, Mode::Ippo] {
            for clip in [ValueClip::Skrl, ValueClip::Max, ValueClip::None] {
                for symmetry in [Symmetry::None, Symmetry::Augment] {
                    let cfg = PpoConfig {
                        mode,
                        actor_hidden: vec![8, 8],
                        critic_hidden: vec![8],
                        rollout: 4,
                        minibatches: 2,
                        value_clip_mode: clip,
                        entropy_coef: 0.01,
                        initial_log_std: -0.3,
                        symmetry,
                        ..PpoConfig::default()
                    };
                    let mut t = match symmetry {
                        Symmetry::None => Trainer::new(cfg.clone(), &dims()).unwrap(),
                        Symmetry::Augment => Trainer::new(cfg.clone(), &Mirrored(dims())).unwrap(),
                    };
                    let aug = symmetry == Symmetry::Augment;
                    let mut rng = Pcg64Mcg::new(17);
                    let total = 4 * 16;
                    for v in t.state.iter_mut().chain(t.state_m.iter_mut()) {
                        *v = u(&mut rng);
                    }
                    assert_eq!(
                        t.state_m.len(),
                        if aug && mode == Mode::Mappo {
                            t.state.len()
                        } else {
                            0
                        }
                    );
                    let idx: Vec<u32> = (0..32).map(|k| (k * 2) as u32).collect();
                    let sd = t.dims.state_dim;
                    let state = if mode == Mode::Mappo {
                        Some((&t.state[..], &t.state_m[..], sd))
                    } else {
                        None
                    };
                    for ag in t.agents.iter_mut() {
                        let (od, ad) = (ag.actor.input_dim(), ag.actor.output_dim());
                        for v in ag.buf.obs.iter_mut().chain(ag.buf.obs_m.iter_mut()) {
                            *v = u(&mut rng);
                        }
                        assert_eq!(ag.buf.obs_m.len(), if aug { ag.buf.obs.len() } else { 0 });
                        for v in ag.log_std.iter_mut() {
                            *v += 0.2 * u(&mut rng);
                        }
                        let ls: Vec<f32> = ag.log_std.clone();
                        let mut ws = ag.actor.workspace(total);
                        let mean = ag
                            .actor
                            .forward(&mut ws, &ag.buf.obs, Par::Seq)
                            .unwrap()
                            .to_vec();
                        let mean_m = if aug {
                            ag.actor
                                .forward(&mut ws, &ag.buf.obs_m, Par::Seq)
                                .unwrap()
                                .to_vec()
                        } else {
                            Vec::new()
                        };
                        let cin: Vec<f32> = match state {
                            Some((s, _, _)) => s.to_vec(),
                            None => ag.buf.obs.clone(),
                        };
                        let mut cws = ag.critic.workspace(total);
                        let v = ag
                            .critic
                            .forward(&mut cws, &cin, Par::Seq)
                            .unwrap()
                            .to_vec();
                        for k in 0..total {
                            for d in 0..ad {
                                let r = 0.7 * u(&mut rng);
                                ag.buf.act[k * ad + d] = mean[k * ad + d] + r;
                                // The same residual: the image's log-density is the original's.
                                if aug {
                                    ag.buf.act_m[k * ad + d] = mean_m[k * ad + d] + r;
                                }
                            }
                            let lp = gaussian_log_prob(
                                &ag.buf.act[k * ad..(k + 1) * ad],
                                &mean[k * ad..(k + 1) * ad],
                                &ls,
                            );
                            // ρ = e^{±0.1} stays inside [0.8, 1.2].
                            ag.buf.logp[k] = lp + 0.1 * f64::from(u(&mut rng));
                            ag.buf.adv32[k] = u(&mut rng);
                            ag.buf.val32[k] = v[k] + 0.1 * u(&mut rng);
                            ag.buf.ret32[k] = v[k] + 2.0 * u(&mut rng);
                        }
                        let _ = od;
                        // Every third sample's action ignored: the masked loss's gradients.
                        let live: Vec<bool> = (0..total).map(|k| k % 3 != 0).collect();
                        let loss = |ag: &mut Agent| {
                            let l =
                                minibatch_grads(ag, &cfg, &idx, &live, state, Par::Seq).unwrap();
                            l[0] + l[1] - f64::from(cfg.entropy_coef) * l[2]
                        };
                        loss(ag);
                        let groups = [
                            ag.actor.grads().to_vec(),
                            ag.buf.log_std_grad.clone(),
                            ag.critic.grads().to_vec(),
                        ];
                        for (gi, g) in groups.iter().enumerate() {
                            let norm = g.iter().map(|&x| f64::from(x).powi(2)).sum::<f64>().sqrt();
                            assert!(norm > 1e-6, "group {gi} has no gradient");
                            let h = 2e-4;
                            let shift = |ag: &mut Agent, s: f64| {
                                let p: &mut [f32] = match gi {
                                    0 => ag.actor.params_mut(),
                                    1 => &mut ag.log_std,
                                    _ => ag.critic.params_mut(),
                                };
                                for (x, &gk) in p.iter_mut().zip(g) {
                                    *x += (s * f64::from(gk) / norm) as f32;
                                }
                            };
                            shift(ag, h);
                            let lp = loss(ag);
                            shift(ag, -2.0 * h);
                            let lm = loss(ag);
                            shift(ag, h);
                            let fd = (lp - lm) / (2.0 * h);
                            assert!(
                            (fd - norm).abs() <= 2e-2 * norm,
                            "{mode:?} {clip:?} {symmetry:?} group {gi}: directional derivative {fd} vs |g| {norm}"
                        );
                        }
                    }
                }
            }
        }
    }
}
