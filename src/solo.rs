//! A solo jump: one quadruped alone on flat ground, rewarded for jumping high — the learning
//! check of the trainers on real legged dynamics (a single-agent [`MultiAgentVecEnv`]) and the
//! starting point of the single-agent baselines.
//!
//! * **Observation** (52): [`robot_observation`] with a "stay" command and no target object
//!   (zeros), as Robot J sees the world without a platform.
//! * **Action** (12): `q* = q̃ + β u`, PD with the robot's gains, 4 × 5 ms substeps.
//! * **Reward** per policy step: `w_up · max(v_z, 0)` while all four feet are off the ground,
//!   `+ w_height · max(z − z₀, 0)` (height gained over standing), `− w_tilt · (1 + g_z)`
//!   (upright), `− w_rate · ‖u_t − u_{t−1}‖² / 12`. A fall (base below 60 % of its standing
//!   height after 0.2 s, or tilt past 60°) terminates; the episode times out after
//!   `episode_length`.
//! * **Metric**: the peak base height of each episode, [`SoloJump::take_peaks`].
//!
//! Gravity is a setting, so that reduced gravity can make the first jumps easy (the paper's
//! gravity curriculum, for one robot).

use cojump_core::actuator::PdController;
use cojump_core::backend::{BackendError, PhysicsBackend};
use cojump_core::legs::LegMap;
use cojump_core::randomization::EpisodeRng;
use cojump_core::scenes::{default_stance, hold_gains, standing};
use cojump_core::spatial::Vec3;
use cojump_core::task::observation::{
    projected_gravity, robot_observation, Command, TargetObject, ACTION_DIM, OBS_DIM,
};
use cojump_core::task::phase::feet_in_contact;
use cojump_core::Model;
use cojump_native::NativeBackend;
use cojump_trainers::MultiAgentVecEnv;
use rayon::prelude::*;

/// Settings of the solo jump.
#[derive(Debug, Clone, PartialEq)]
pub struct SoloSettings {
    /// Gravity magnitude, m/s².
    pub gravity: f64,
    /// Episode length, s.
    pub episode_length: f64,
    /// Action scale β, rad.
    pub action_scale: f64,
    /// Reward weight of upward speed in flight.
    pub w_up: f64,
    /// Reward weight of height gained over standing.
    pub w_height: f64,
    /// Penalty weight of tilt.
    pub w_tilt: f64,
    /// Penalty weight of the action rate.
    pub w_rate: f64,
    /// Uniform noise added to the standing joint angles at reset, rad.
    pub init_noise: f64,
}

impl Default for SoloSettings {
    fn default() -> Self {
        SoloSettings {
            gravity: 9.81,
            episode_length: 2.0,
            action_scale: 0.25,
            w_up: 2.0,
            w_height: 10.0,
            w_tilt: 2.0,
            w_rate: 0.01,
            init_noise: 0.05,
        }
    }
}

/// One solo-jump env.
pub struct SoloEnv {
    body: Body,
    peak: f64,
}

/// `N` solo-jump envs stepped in parallel (see the [module docs](self)).
pub type SoloJump = SoloVecEnv<SoloEnv>;

/// The solo jump's robot-level constants and metrics, shared by its envs.
pub struct Solo {
    model: Model,
    legs: Legs,
    stand_height: f64,
    settings: SoloSettings,
    seed: u64,
    peaks: Vec<f64>,
}

impl std::fmt::Debug for SoloJump {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SoloJump")
            .field("robot", &self.task.model.name)
            .field("envs", &self.envs.len())
            .finish_non_exhaustive()
    }
}

/// Why the solo env failed.
pub type SoloError = SingleRobotError;

/// Why a single-robot vec-env ([`SoloJump`], [`BaselineJump`](crate::baseline::BaselineJump))
/// failed.
#[derive(Debug, thiserror::Error)]
pub enum SingleRobotError {
    /// The physics refused.
    #[error(transparent)]
    Backend(#[from] BackendError),
    /// The robot or settings are unusable.
    #[error("{0}")]
    Setup(String),
    /// An action batch of the wrong size or with a non-finite value.
    #[error("actions: {0}")]
    Action(String),
}

const SUBSTEPS: usize = 4;
const DT: f64 = 0.005;

impl SoloJump {
    /// `num_envs` envs of `model` (a quadruped with 12 joints), seeded by `seed`, on `threads`
    /// threads.
    pub fn new(
        model: Model,
        settings: SoloSettings,
        num_envs: usize,
        seed: u64,
        threads: usize,
    ) -> Result<Self, SoloError> {
        if num_envs == 0 || threads == 0 {
            return Err(SoloError::Setup("num_envs and threads must be ≥ 1".into()));
        }
        if !(settings.gravity > 0.0 && settings.episode_length > 0.0) {
            return Err(SoloError::Setup(
                "gravity and episode_length must be > 0".into(),
            ));
        }
        let (kp, kd) = hold_gains(&model.name);
        let st = Standing::new(&model, settings.gravity, kp, kd)?;
        let mut envs = Vec::with_capacity(num_envs);
        for _ in 0..num_envs {
            envs.push(SoloEnv {
                body: Body::new(&st)?,
                peak: 0.0,
            });
        }
        let task = Solo {
            stand_height: st.q0[2],
            model,
            legs: st.legs,
            settings,
            seed,
            peaks: Vec::new(),
        };
        SoloVecEnv::from_parts(task, envs, threads).map_err(|e| SoloError::Setup(e.to_string()))
    }

    /// Peak base heights of the episodes finished since the last call, m.
    pub fn take_peaks(&mut self) -> Vec<f64> {
        std::mem::take(&mut self.task.peaks)
    }

    /// Base height standing, m.
    pub fn stand_height(&self) -> f64 {
        self.task.stand_height
    }
}

impl EpisodeSink<f64> for Solo {
    fn collect(&mut self, peak: f64) {
        self.peaks.push(peak);
    }
    fn restarted(&mut self) {
        self.peaks.clear();
    }
}

impl SingleRobotEnv for SoloEnv {
    type Task = Solo;
    type End = f64;

    fn reset(
        &mut self,
        c: &Solo,
        index: usize,
        out: &mut EnvOutputs<f64>,
    ) -> Result<(), BackendError> {
        let (q, _) = self
            .body
            .start(&c.legs, c.settings.init_noise, (c.seed, index))?;
        self.peak = q[2];
        self.observe(c, &mut out.obs);
        Ok(())
    }

    fn step(
        &mut self,
        c: &Solo,
        index: usize,
        u: &[f32],
        out: &mut EnvOutputs<f64>,
    ) -> Result<(), BackendError> {
        let b = &mut self.body;
        let prev = b.action;
        for s in 0..12 {
            b.action[s] = f64::from(u[s]).clamp(-100.0, 100.0);
        }
        b.hold_action(&c.legs, c.settings.action_scale);
        for _ in 0..SUBSTEPS {
            b.substep(DT)?;
        }
        b.steps += 1;
        let q = b.backend.q(0);
        let v = b.backend.v(0);
        let quat = [q[3], q[4], q[5], q[6]];
        let g = projected_gravity(quat);
        let rot = cojump_core::spatial::quaternion_xyzw_to_matrix(quat);
        let vz = (rot * Vec3::new(v[0], v[1], v[2])).z;
        let z = q[2];
        self.peak = self.peak.max(z);
        let airborne = !feet_in_contact(&b.backend.contacts(0).feet)
            .iter()
            .any(|&c| c);
        let rate: f64 = (0..12)
            .map(|s| (b.action[s] - prev[s]).powi(2))
            .sum::<f64>()
            / 12.0;
        out.reward = if airborne {
            c.settings.w_up * vz.max(0.0)
        } else {
            0.0
        } + c.settings.w_height * (z - c.stand_height).max(0.0)
            - c.settings.w_tilt * (1.0 + g[2])
            - c.settings.w_rate * rate;
        let t = b.steps as f64 * SUBSTEPS as f64 * DT;
        out.terminated = (t > 0.2 && z < 0.6 * c.stand_height) || g[2] > -0.5;
        out.truncated = !out.terminated && t >= c.settings.episode_length;
        out.ended = None;
        out.final_obs = None;
        if out.terminated || out.truncated {
            self.observe(c, &mut out.obs);
            out.final_obs = Some(out.obs);
            out.ended = Some(self.peak);
            self.reset(c, index, out)?;
        } else {
            self.observe(c, &mut out.obs);
        }
        Ok(())
    }
}

/// A quadruped standing on flat ground: what every single-robot env is built from.
pub(crate) struct Standing {
    /// Its legs.
    pub legs: Legs,
    /// The robot standing alone on the ground.
    pub scene: cojump_core::backend::Scene,
    /// Its standing configuration.
    pub q0: Vec<f64>,
    /// PD targets of the stance, model order.
    pub target: Vec<f64>,
    /// The PD holding the stance.
    pub pd: PdController,
}

impl Standing {
    /// `model` standing under `gravity` (m/s²), held by PD gains `kp`, `kd`.
    pub(crate) fn new(
        model: &Model,
        gravity: f64,
        kp: f64,
        kd: f64,
    ) -> Result<Self, SingleRobotError> {
        let setup = |e: cojump_core::CoreError| SingleRobotError::Setup(e.to_string());
        let map = LegMap::new(model).map_err(setup)?;
        let stance = default_stance(&model.name);
        let mut scene = standing(model.clone(), &stance).map_err(setup)?;
        scene.gravity = Vec3::new(0.0, 0.0, -gravity);
        let q0 = scene.robots[0].q.clone();
        let v0 = model.joints[model.first_joint_index()].idx_v;
        let mut target = vec![0.0; 12];
        for s in 0..12 {
            target[map.idx_v[s] - v0] = stance[s];
        }
        let pd = PdController::new(model, kp, kd, &target).map_err(setup)?;
        Ok(Standing {
            legs: Legs { map, stance, v0 },
            scene,
            q0,
            target,
            pd,
        })
    }
}

/// A quadruped's leg joints as a single-robot env drives them.
#[derive(Debug, Clone)]
pub(crate) struct Legs {
    /// Its legs.
    pub map: LegMap,
    /// Standing joint angles, canonical leg order.
    pub stance: [f64; 12],
    /// Velocity index of the first leg joint.
    pub v0: usize,
}

/// One robot's physics, its legs held by PD around the stance: what [`SoloEnv`] and
/// [`BaselineEnv`](crate::baseline::BaselineEnv) share of an env.
pub(crate) struct Body {
    /// The robot alone on the ground.
    pub backend: NativeBackend,
    q0: Vec<f64>,
    pd: PdController,
    /// The last substep's joint torques, model order from the first leg joint.
    pub tau: Vec<f64>,
    target: Vec<f64>,
    /// The action held, canonical leg order (what the observation reports).
    pub action: [f64; 12],
    /// Policy steps of the episode.
    pub steps: u64,
    /// The next episode's index.
    episode: u64,
}

impl Body {
    /// A body standing as `st`, before its first episode.
    pub(crate) fn new(st: &Standing) -> Result<Self, BackendError> {
        Ok(Body {
            backend: NativeBackend::new(&st.scene)?,
            q0: st.q0.clone(),
            pd: st.pd.clone(),
            tau: vec![0.0; 12],
            target: st.target.clone(),
            action: [0.0; 12],
            steps: 0,
            episode: 0,
        })
    }

    /// Starts the next episode of env `index` (and counts it): puts the robot back at its
    /// standing configuration with uniform noise of ±`noise` rad on every leg joint (drawn in
    /// canonical leg order from the episode's stream), at rest, with a zero action at step 0.
    /// Returns the configuration and the stream, for the episode's further draws.
    pub(crate) fn start(
        &mut self,
        legs: &Legs,
        noise: f64,
        (seed, index): (u64, usize),
    ) -> Result<(Vec<f64>, EpisodeRng), BackendError> {
        let mut rng = EpisodeRng::new(seed, index as u64, self.episode);
        self.episode += 1;
        let mut q = self.q0.to_vec();
        for s in 0..12 {
            q[legs.map.idx_q[s]] += rng.uniform(-noise, noise);
        }
        let v = vec![0.0; q.len() - 1];
        self.backend.set_state(0, &q, &v)?;
        self.action = [0.0; 12];
        self.steps = 0;
        Ok((q, rng))
    }

    /// Holds the leg joints at `q* = q̃ + scale · action` from now on.
    pub(crate) fn hold_action(&mut self, legs: &Legs, scale: f64) {
        for s in 0..12 {
            self.target[legs.map.idx_v[s] - legs.v0] = legs.stance[s] + scale * self.action[s];
        }
        self.pd.target.copy_from_slice(&self.target);
    }

    /// One substep of `dt` s: the PD's torques (kept in `tau`), then the physics.
    pub(crate) fn substep(&mut self, dt: f64) -> Result<(), BackendError> {
        self.pd
            .torques(self.backend.q(0), self.backend.v(0), &mut self.tau);
        self.backend.set_joint_torques(0, &self.tau)?;
        self.backend.step(dt)?;
        Ok(())
    }

    /// The robot's observation with command `cmd` and target object `target`
    /// ([`robot_observation`]).
    pub(crate) fn observe(
        &self,
        legs: &Legs,
        cmd: &Command,
        target: &TargetObject,
        obs: &mut [f32; OBS_DIM],
    ) {
        robot_observation(
            self.backend.q(0),
            self.backend.v(0),
            &legs.map,
            &legs.stance,
            &self.action,
            cmd,
            target,
            obs,
        );
    }
}

impl SoloEnv {
    fn observe(&self, c: &Solo, obs: &mut [f32; OBS_DIM]) {
        let cmd = Command {
            velocity_xy: [0.0; 2],
            yaw: 0.0,
            height: c.stand_height,
        };
        let target = TargetObject {
            position: [0.0; 3],
            size: [0.0; 3],
        };
        self.body.observe(&c.legs, &cmd, &target, obs);
    }
}

// ---------------------------------------------------------------------------------------------
// The single-robot vec-env
// ---------------------------------------------------------------------------------------------

/// What one env of a [`SoloVecEnv`] reports after a step; `E` is what a finished episode
/// reports (its peak height, its [`EpisodeEnd`](crate::baseline::EpisodeEnd)).
#[derive(Debug, Clone, Copy)]
pub struct EnvOutputs<E> {
    /// The observation now.
    pub obs: [f32; OBS_DIM],
    /// The last observation of the episode that ended in the last step, if one did.
    pub final_obs: Option<[f32; OBS_DIM]>,
    /// The reward of the last step.
    pub reward: f64,
    /// The episode ended in failure in the last step.
    pub terminated: bool,
    /// The episode timed out in the last step.
    pub truncated: bool,
    /// The report of the episode that ended in the last step, if one did.
    pub ended: Option<E>,
}

impl<E> EnvOutputs<E> {
    fn new() -> Self {
        EnvOutputs {
            obs: [0.0; OBS_DIM],
            final_obs: None,
            reward: 0.0,
            terminated: false,
            truncated: false,
            ended: None,
        }
    }
}

/// One env of a [`SoloVecEnv`]: a single robot's physics and episode. [`SoloEnv`] (the solo
/// jump) and [`BaselineEnv`](crate::baseline::BaselineEnv) (the single-agent baselines) are
/// the two.
pub trait SingleRobotEnv: Send {
    /// What the envs share: constants, settings, and what it keeps of finished episodes.
    type Task: EpisodeSink<Self::End> + Sync;
    /// What a finished episode reports.
    type End: Copy + Send;
    /// Starts a new episode of env `index`, writing its observation to `out`.
    fn reset(
        &mut self,
        task: &Self::Task,
        index: usize,
        out: &mut EnvOutputs<Self::End>,
    ) -> Result<(), BackendError>;
    /// One policy step of env `index` with its actions `u`, resetting it when the episode
    /// ends; writes what it reports to `out`.
    fn step(
        &mut self,
        task: &Self::Task,
        index: usize,
        u: &[f32],
        out: &mut EnvOutputs<Self::End>,
    ) -> Result<(), BackendError>;
}

/// What the task of a [`SoloVecEnv`] keeps of its finished episodes.
pub trait EpisodeSink<E> {
    /// One finished episode's report, in env order after every batch.
    fn collect(&mut self, end: E);
    /// After every env's report of a batch (e.g. a curriculum stage).
    fn collected(&mut self) {}
    /// After a reset of all envs: drops what the resets reported.
    fn restarted(&mut self);
}

/// `N` envs of one robot, each its own physics, stepped in parallel on a thread pool: a
/// single-agent [`MultiAgentVecEnv`] whose observation is also its state.
pub struct SoloVecEnv<E: SingleRobotEnv> {
    /// What the envs share (their task's constants and collected metrics).
    pub(crate) task: E::Task,
    envs: Vec<(E, EnvOutputs<E::End>)>,
    pool: rayon::ThreadPool,
    obs: Vec<f32>,
    rewards: Vec<f64>,
    terminated: Vec<bool>,
    truncated: Vec<bool>,
}

impl<E: SingleRobotEnv> SoloVecEnv<E> {
    /// `envs` of `task` on a pool of `threads` threads.
    pub(crate) fn from_parts(
        task: E::Task,
        envs: Vec<E>,
        threads: usize,
    ) -> Result<Self, rayon::ThreadPoolBuildError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()?;
        let n = envs.len();
        Ok(SoloVecEnv {
            task,
            envs: envs.into_iter().map(|e| (e, EnvOutputs::new())).collect(),
            pool,
            obs: vec![0.0; n * OBS_DIM],
            rewards: vec![0.0; n],
            terminated: vec![false; n],
            truncated: vec![false; n],
        })
    }

    fn gather(&mut self) {
        for (i, (_, out)) in self.envs.iter().enumerate() {
            self.obs[i * OBS_DIM..(i + 1) * OBS_DIM].copy_from_slice(&out.obs);
            self.rewards[i] = out.reward;
            self.terminated[i] = out.terminated;
            self.truncated[i] = out.truncated;
            if let Some(end) = out.ended {
                self.task.collect(end);
            }
        }
        self.task.collected();
    }
}

impl<E: SingleRobotEnv> MultiAgentVecEnv for SoloVecEnv<E> {
    type Error = SingleRobotError;

    fn num_envs(&self) -> usize {
        self.envs.len()
    }
    fn num_agents(&self) -> usize {
        1
    }
    fn obs_dim(&self, _: usize) -> usize {
        OBS_DIM
    }
    fn state_dim(&self) -> usize {
        OBS_DIM
    }
    fn action_dim(&self, _: usize) -> usize {
        ACTION_DIM
    }

    fn reset(&mut self) -> Result<(), SingleRobotError> {
        for (i, (e, out)) in self.envs.iter_mut().enumerate() {
            e.reset(&self.task, i, out)?;
            out.reward = 0.0;
            out.terminated = false;
            out.truncated = false;
            out.ended = None;
        }
        self.gather();
        self.task.restarted();
        Ok(())
    }

    fn step(&mut self, actions: &[&[f32]]) -> Result<(), SingleRobotError> {
        let n = self.envs.len();
        let a = actions.first().copied().unwrap_or(&[]);
        if a.len() != n * ACTION_DIM {
            return Err(SingleRobotError::Action(format!(
                "{} values, expected {}",
                a.len(),
                n * ACTION_DIM
            )));
        }
        if let Some(i) = a.iter().position(|x| !x.is_finite()) {
            return Err(SingleRobotError::Action(format!("value {i} is not finite")));
        }
        let (task, envs) = (&self.task, &mut self.envs);
        let res: Result<(), BackendError> = self.pool.install(|| {
            envs.par_iter_mut()
                .enumerate()
                .try_for_each(|(i, (e, out))| {
                    e.step(task, i, &a[i * ACTION_DIM..(i + 1) * ACTION_DIM], out)
                })
        });
        res?;
        self.gather();
        Ok(())
    }

    fn obs(&self, _: usize) -> &[f32] {
        &self.obs
    }
    fn state(&self) -> &[f32] {
        &self.obs
    }
    fn rewards(&self, _: usize) -> &[f64] {
        &self.rewards
    }
    fn terminated(&self) -> &[bool] {
        &self.terminated
    }
    fn truncated(&self) -> &[bool] {
        &self.truncated
    }
    fn final_obs(&self, _: usize, env: usize) -> Option<&[f32]> {
        self.envs
            .get(env)?
            .1
            .final_obs
            .as_ref()
            .map(|o| o.as_slice())
    }
    fn final_state(&self, env: usize) -> Option<&[f32]> {
        self.final_obs(0, env)
    }
}
