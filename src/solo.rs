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

struct One {
    backend: NativeBackend,
    q0: Vec<f64>,
    pd: PdController,
    tau: Vec<f64>,
    target: Vec<f64>,
    action: [f64; 12],
    obs: [f32; OBS_DIM],
    final_obs: Option<[f32; OBS_DIM]>,
    steps: u64,
    episode: u64,
    peak: f64,
    reward: f64,
    terminated: bool,
    truncated: bool,
    finished_peak: Option<f64>,
}

/// `N` solo-jump envs stepped in parallel (see the [module docs](self)).
pub struct SoloJump {
    model: Model,
    map: LegMap,
    stance: [f64; 12],
    stand_height: f64,
    v0: usize,
    settings: SoloSettings,
    seed: u64,
    envs: Vec<One>,
    pool: rayon::ThreadPool,
    obs: Vec<f32>,
    rewards: Vec<f64>,
    terminated: Vec<bool>,
    truncated: Vec<bool>,
    peaks: Vec<f64>,
}

impl std::fmt::Debug for SoloJump {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SoloJump")
            .field("robot", &self.model.name)
            .field("envs", &self.envs.len())
            .finish_non_exhaustive()
    }
}

/// Why the solo env failed.
#[derive(Debug, thiserror::Error)]
pub enum SoloError {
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
        let map = LegMap::new(&model).map_err(|e| SoloError::Setup(e.to_string()))?;
        let stance = default_stance(&model.name);
        let (kp, kd) = hold_gains(&model.name);
        let mut scene =
            standing(model.clone(), &stance).map_err(|e| SoloError::Setup(e.to_string()))?;
        scene.gravity = Vec3::new(0.0, 0.0, -settings.gravity);
        let q0 = scene.robots[0].q.clone();
        let first = model.first_joint_index();
        let v0 = model.joints[first].idx_v;
        let mut target = vec![0.0; 12];
        for s in 0..12 {
            target[map.idx_v[s] - v0] = stance[s];
        }
        let pd = PdController::new(&model, kp, kd, &target)
            .map_err(|e| SoloError::Setup(e.to_string()))?;
        let mut envs = Vec::with_capacity(num_envs);
        for _ in 0..num_envs {
            envs.push(One {
                backend: NativeBackend::new(&scene)?,
                q0: q0.clone(),
                pd: pd.clone(),
                tau: vec![0.0; 12],
                target: target.clone(),
                action: [0.0; 12],
                obs: [0.0; OBS_DIM],
                final_obs: None,
                steps: 0,
                episode: 0,
                peak: 0.0,
                reward: 0.0,
                terminated: false,
                truncated: false,
                finished_peak: None,
            });
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| SoloError::Setup(e.to_string()))?;
        Ok(SoloJump {
            stand_height: q0[2],
            model,
            map,
            stance,
            v0,
            settings,
            seed,
            envs,
            pool,
            obs: vec![0.0; num_envs * OBS_DIM],
            rewards: vec![0.0; num_envs],
            terminated: vec![false; num_envs],
            truncated: vec![false; num_envs],
            peaks: Vec::new(),
        })
    }

    /// Peak base heights of the episodes finished since the last call, m.
    pub fn take_peaks(&mut self) -> Vec<f64> {
        std::mem::take(&mut self.peaks)
    }

    /// Base height standing, m.
    pub fn stand_height(&self) -> f64 {
        self.stand_height
    }

    fn gather(&mut self) {
        for (i, e) in self.envs.iter().enumerate() {
            self.obs[i * OBS_DIM..(i + 1) * OBS_DIM].copy_from_slice(&e.obs);
            self.rewards[i] = e.reward;
            self.terminated[i] = e.terminated;
            self.truncated[i] = e.truncated;
            if let Some(p) = e.finished_peak {
                self.peaks.push(p);
            }
        }
    }
}

struct Ctx<'a> {
    map: &'a LegMap,
    stance: &'a [f64; 12],
    stand_height: f64,
    v0: usize,
    s: &'a SoloSettings,
    seed: u64,
}

impl One {
    fn reset(&mut self, c: &Ctx<'_>, index: usize) -> Result<(), BackendError> {
        let mut rng = EpisodeRng::new(c.seed, index as u64, self.episode);
        self.episode += 1;
        let mut q = self.q0.clone();
        for s in 0..12 {
            q[c.map.idx_q[s]] += rng.uniform(-c.s.init_noise, c.s.init_noise);
        }
        let v = vec![0.0; q.len() - 1];
        self.backend.set_state(0, &q, &v)?;
        self.action = [0.0; 12];
        self.steps = 0;
        self.peak = q[2];
        self.observe(c);
        Ok(())
    }

    fn observe(&mut self, c: &Ctx<'_>) {
        let cmd = Command {
            velocity_xy: [0.0; 2],
            yaw: 0.0,
            height: c.stand_height,
        };
        let target = TargetObject {
            position: [0.0; 3],
            size: [0.0; 3],
        };
        robot_observation(
            self.backend.q(0),
            self.backend.v(0),
            c.map,
            c.stance,
            &self.action,
            &cmd,
            &target,
            &mut self.obs,
        );
    }

    fn step(&mut self, c: &Ctx<'_>, index: usize, u: &[f32]) -> Result<(), BackendError> {
        let prev = self.action;
        for s in 0..12 {
            self.action[s] = f64::from(u[s]).clamp(-100.0, 100.0);
            self.target[c.map.idx_v[s] - c.v0] = c.stance[s] + c.s.action_scale * self.action[s];
        }
        self.pd.target.copy_from_slice(&self.target);
        for _ in 0..SUBSTEPS {
            self.pd
                .torques(self.backend.q(0), self.backend.v(0), &mut self.tau);
            self.backend.set_joint_torques(0, &self.tau)?;
            self.backend.step(DT)?;
        }
        self.steps += 1;
        let q = self.backend.q(0);
        let v = self.backend.v(0);
        let quat = [q[3], q[4], q[5], q[6]];
        let g = projected_gravity(quat);
        let rot = cojump_core::spatial::quaternion_xyzw_to_matrix(quat);
        let vz = (rot * Vec3::new(v[0], v[1], v[2])).z;
        let z = q[2];
        self.peak = self.peak.max(z);
        let airborne = !feet_in_contact(&self.backend.contacts(0).feet)
            .iter()
            .any(|&c| c);
        let rate: f64 = (0..12)
            .map(|s| (self.action[s] - prev[s]).powi(2))
            .sum::<f64>()
            / 12.0;
        self.reward = if airborne {
            c.s.w_up * vz.max(0.0)
        } else {
            0.0
        } + c.s.w_height * (z - c.stand_height).max(0.0)
            - c.s.w_tilt * (1.0 + g[2])
            - c.s.w_rate * rate;
        let t = self.steps as f64 * SUBSTEPS as f64 * DT;
        self.terminated = (t > 0.2 && z < 0.6 * c.stand_height) || g[2] > -0.5;
        self.truncated = !self.terminated && t >= c.s.episode_length;
        self.finished_peak = None;
        self.final_obs = None;
        if self.terminated || self.truncated {
            self.observe(c);
            self.final_obs = Some(self.obs);
            self.finished_peak = Some(self.peak);
            self.reset(c, index)?;
        } else {
            self.observe(c);
        }
        Ok(())
    }
}

impl MultiAgentVecEnv for SoloJump {
    type Error = SoloError;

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

    fn reset(&mut self) -> Result<(), SoloError> {
        let c = Ctx {
            map: &self.map,
            stance: &self.stance,
            stand_height: self.stand_height,
            v0: self.v0,
            s: &self.settings,
            seed: self.seed,
        };
        for (i, e) in self.envs.iter_mut().enumerate() {
            e.reset(&c, i)?;
            e.reward = 0.0;
            e.terminated = false;
            e.truncated = false;
            e.finished_peak = None;
        }
        self.gather();
        self.peaks.clear();
        Ok(())
    }

    fn step(&mut self, actions: &[&[f32]]) -> Result<(), SoloError> {
        let n = self.envs.len();
        let a = actions.first().copied().unwrap_or(&[]);
        if a.len() != n * ACTION_DIM {
            return Err(SoloError::Action(format!(
                "{} values, expected {}",
                a.len(),
                n * ACTION_DIM
            )));
        }
        if let Some(i) = a.iter().position(|x| !x.is_finite()) {
            return Err(SoloError::Action(format!("value {i} is not finite")));
        }
        let c = Ctx {
            map: &self.map,
            stance: &self.stance,
            stand_height: self.stand_height,
            v0: self.v0,
            s: &self.settings,
            seed: self.seed,
        };
        let res: Result<(), BackendError> = self.pool.install(|| {
            self.envs
                .par_iter_mut()
                .enumerate()
                .try_for_each(|(i, e)| e.step(&c, i, &a[i * ACTION_DIM..(i + 1) * ACTION_DIM]))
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
        self.envs.get(env)?.final_obs.as_ref().map(|o| o.as_slice())
    }
    fn final_state(&self, env: usize) -> Option<&[f32]> {
        self.final_obs(0, env)
    }
}
