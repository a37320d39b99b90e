//! The paper's two single-agent baselines (§IV-B, Table I): each robot is trained **alone** to
//! jump with a published single-robot jumping framework, then both policies are run together
//! in the Co-jump scene, each on its own observation, with no communication.
//!
//! * [`Method::Atanassov`] — Atanassov et al., "Curriculum-Based Reinforcement Learning for
//!   Quadrupedal Jumping: A Reference-free Design": in-place vertical jumps first, then
//!   forward/diagonal ones; the task is paid at the end of the episode (landing position,
//!   landing yaw, peak height, a "jumped" bonus), shaped by flight height and a squat before
//!   takeoff, and combined as `r = r₊ · exp(r₋ / 0.2)` (their "ji22" form).
//! * [`Method::OmniNet`] — Han et al., "OmniNet": one policy for walking and jumping, the
//!   jump chosen by a height command (`jump_prob` of the episodes); `jumping` pays a peak
//!   within ±0.04 m of the command, `task_max_height` its Gaussian, plus legged_gym's velocity
//!   tracking, air-time and regularisers, summed (`only_positive_rewards = false`).
//!
//! Both reward tables are transcribed from `shared/notes/rl-references.md` §4 (their code's
//! config files); each term below names its source scale. Scales multiply the policy step
//! `dt` as legged_gym does. What this re-implementation leaves out, on purpose: Atanassov's
//! 20-step observation history, feet-distance tuck and early-contact terms (they need foot
//! positions our 52-d observation does not carry); OmniNet's history encoder, state
//! estimator and actuator net; both methods' domain randomisation. See the module's issue note.
//!
//! **Interface = the Co-jump robot's.** The solo robot observes the same 52-d
//! [`robot_observation`] (proprioception, command, target object) and acts through the same
//! `q* = q̃ + β u` PD of its `env.launcher` / `env.jumper` settings at the same policy rate, so
//! its exported policy runs in the Co-jump scene with no change of interface — together with
//! its action filter, recorded in the run's `baseline.json` (`action_filter_hz`), which
//! deployment applies. A jump command is [`Command::ballistic`] to a flat landing pad (the
//! target object) with a commanded apex: the form in which the Co-jump env commands Robot J
//! towards the platform. The values are not the same: a solo robot only ever sees flat pads
//! at ground level and apexes of 1.8–2.5 × its standing height, while Co-jump shows Robot J a
//! 0.9–1.2 m box and an apex above its top — outside the training range, which is the point
//! of the comparison. Heights are stated as multiples of the robot's standing height so one
//! setting serves Go1, Go2, Aliengo and Js01. Atanassov's forward stage keeps the upwards
//! task's scales and 3 s episodes (their forward task raises task_pos to 1500,
//! task_max_height to 5000 and jumping to 200, over 4 s).
//!
//! **Deployment in Co-jump** ([`LauncherCommand`]): Robot J keeps the Co-jump env's own
//! command (a ballistic jump onto the platform); Robot L, whose Co-jump command is "stay", is
//! commanded its solo in-place jump at the top of its trained range, so that both robots run
//! their baseline jump (the paper's baselines draw hundreds of watts from Robot L, which a
//! standing launcher would not).

use std::collections::VecDeque;

use cojump_core::backend::{BackendError, PhysicsBackend};
use cojump_core::legs::LegMap;
use cojump_core::spatial::{quaternion_xyzw_to_matrix, Vec3};
use cojump_core::task::env::RobotSettings;
use cojump_core::task::observation::{
    heading, projected_gravity, robot_observation, roll_pitch_yaw, wrap_angle, Ballistic, Command,
    ObsLayout, TargetObject, OBS_DIM,
};
use cojump_core::task::phase::feet_in_contact;
use cojump_core::Model;

use crate::solo::{
    Body, EnvOutputs, EpisodeSink, Legs, SingleRobotEnv, SingleRobotError, SoloVecEnv, Standing,
};
use cojump_trainers::MultiAgentVecEnv;
use serde::{Deserialize, Serialize};

/// Which single-robot framework.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Atanassov et al., curriculum-based reference-free jumping.
    Atanassov,
    /// Han et al., OmniNet (height-aware omnidirectional jumping).
    #[serde(rename = "omninet")]
    OmniNet,
}

impl Method {
    /// Parses `atanassov` or `omninet`.
    pub fn parse(s: &str) -> Option<Method> {
        match s {
            "atanassov" => Some(Method::Atanassov),
            "omninet" => Some(Method::OmniNet),
            _ => None,
        }
    }

    /// The name used on the command line and in tables.
    pub fn name(self) -> &'static str {
        match self {
            Method::Atanassov => "atanassov",
            Method::OmniNet => "omninet",
        }
    }

    /// The method's network (actor and critic hidden sizes): Atanassov's config
    /// `[256, 128, 64]`, OmniNet's rsl_rl default `[512, 256, 128]`.
    pub fn hidden(self) -> Vec<usize> {
        match self {
            Method::Atanassov => vec![256, 128, 64],
            Method::OmniNet => vec![512, 256, 128],
        }
    }
}

/// Which Co-jump robot is trained alone.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Role {
    /// Robot L (its model, gains and action scale from `robots.launcher` / `env.launcher`).
    Launcher,
    /// Robot J.
    Jumper,
}

impl Role {
    /// Parses `launcher` or `jumper`.
    pub fn parse(s: &str) -> Option<Role> {
        match s {
            "launcher" => Some(Role::Launcher),
            "jumper" => Some(Role::Jumper),
            _ => None,
        }
    }

    /// `launcher` or `jumper`.
    pub fn name(self) -> &'static str {
        match self {
            Role::Launcher => "launcher",
            Role::Jumper => "jumper",
        }
    }
}

/// Settings of a baseline's solo training.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaselineSettings {
    /// The framework.
    pub method: Method,
    /// The robot.
    pub role: Role,
    /// Episode length, s (Atanassov's upwards task: 3 s).
    pub episode_length: f64,
    /// Commanded apex rise of the base above standing, as multiples of the standing height
    /// (`[0.8, 1.5]`: 0.24–0.45 m for a Go1, whose record solo jump the paper puts at 0.45 m).
    pub rise: [f64; 2],
    /// Forward landing offset of the second curriculum stage (Atanassov) or of jump commands
    /// (OmniNet), m.
    pub forward: [f64; 2],
    /// Largest lateral landing offset, m.
    pub lateral: f64,
    /// OmniNet: share of episodes with a jump (the rest walk); `jump_prob` 0.3 in their code.
    pub jump_prob: f64,
    /// OmniNet walking speed range along x, m/s (`lin_vel_x` [−0.2, 1.0]).
    pub walk_x: [f64; 2],
    /// OmniNet largest walking speed along y, m/s (`lin_vel_y` ±0.5).
    pub walk_y: f64,
    /// Atanassov: success rate (over the last `stage_window` episodes) that opens the forward
    /// stage.
    pub stage_threshold: f64,
    /// Atanassov: episodes the success rate is taken over.
    pub stage_window: usize,
    /// Uniform noise on the standing joint angles at reset, rad.
    pub init_noise: f64,
    /// Cut-off of the first-order low-pass (EMA) filter on the actions, Hz (Atanassov: 5 Hz;
    /// OmniNet: none). Deployment applies the same filter ([`ActionFilter`]).
    pub action_filter_hz: Option<f64>,
    /// Gravity, m/s².
    pub gravity: f64,
}

impl BaselineSettings {
    /// The method's defaults for `role`.
    pub fn new(method: Method, role: Role) -> Self {
        BaselineSettings {
            method,
            role,
            episode_length: 3.0,
            rise: [0.8, 1.5],
            forward: [0.0, 0.6],
            lateral: 0.3,
            jump_prob: 0.3,
            walk_x: [-0.2, 1.0],
            walk_y: 0.5,
            stage_threshold: 0.5,
            stage_window: 256,
            init_noise: 0.05,
            action_filter_hz: match method {
                Method::Atanassov => Some(5.0),
                Method::OmniNet => None,
            },
            gravity: 9.81,
        }
    }

    /// Checks every field; the error names it.
    pub fn validate(&self) -> Result<(), String> {
        let range = |k: &str, r: [f64; 2], lo: f64| {
            if r.iter().all(|x| x.is_finite()) && r[0] >= lo && r[0] <= r[1] {
                Ok(())
            } else {
                Err(format!("baseline.{k}: need {lo} ≤ min ≤ max, finite"))
            }
        };
        range("rise", self.rise, 0.0)?;
        range("forward", self.forward, -10.0)?;
        range("walk_x", self.walk_x, -10.0)?;
        let pos = |k: &str, x: f64| {
            if x.is_finite() && x > 0.0 {
                Ok(())
            } else {
                Err(format!("baseline.{k}: must be finite and > 0"))
            }
        };
        pos("episode_length", self.episode_length)?;
        pos("gravity", self.gravity)?;
        for (k, x) in [
            ("lateral", self.lateral),
            ("walk_y", self.walk_y),
            ("init_noise", self.init_noise),
        ] {
            if !(x.is_finite() && x >= 0.0) {
                return Err(format!("baseline.{k}: must be finite and ≥ 0"));
            }
        }
        for (k, x) in [
            ("jump_prob", self.jump_prob),
            ("stage_threshold", self.stage_threshold),
        ] {
            if !(0.0..=1.0).contains(&x) {
                return Err(format!("baseline.{k}: must be in [0, 1]"));
            }
        }
        if let Some(f) = self.action_filter_hz {
            if !(f.is_finite() && f > 0.0) {
                return Err("baseline.action_filter_hz: must be finite and > 0".into());
            }
        }
        if self.stage_window == 0 {
            return Err("baseline.stage_window: must be ≥ 1".into());
        }
        Ok(())
    }
}

/// The first-order low-pass filter `a ← a + α (u − a)`, `α = 1 − exp(−2π f dt)`, on a
/// robot's actions: part of the Atanassov controller, in training and in deployment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActionFilter {
    alpha: f64,
}

impl ActionFilter {
    /// A filter with cut-off `hz` for a policy step `dt`.
    pub fn new(hz: f64, dt: f64) -> Self {
        ActionFilter {
            alpha: 1.0 - (-2.0 * std::f64::consts::PI * hz * dt).exp(),
        }
    }

    /// Filters `u` into the state `a` (the previous filtered action).
    pub fn apply(&self, a: &mut [f64; 12], u: &[f64; 12]) {
        for (x, &y) in a.iter_mut().zip(u) {
            *x += self.alpha * (y - *x);
        }
    }
}

/// How one solo episode ended.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EpisodeEnd {
    /// It had a jump command.
    pub jump: bool,
    /// It took off after settling and landed again (Atanassov's `has_jumped`).
    pub jumped: bool,
    /// Peak base height of the first flight above standing, m (0 without one).
    pub rise: f64,
    /// Commanded apex above standing, m (0 for walking).
    pub commanded_rise: f64,
    /// Horizontal distance of the landing from the commanded landing point, m (∞ without one).
    pub landing_error: f64,
    /// A jump command met: jumped, landed within 0.2 m, peak at ≥ 80 % of the commanded rise,
    /// not fallen.
    pub success: bool,
    /// Ended by a failure.
    pub terminated: bool,
}

/// The jump phases of Atanassov's `check_jump` (shared by OmniNet's code).
#[derive(Debug, Clone, Copy, Default)]
struct JumpState {
    settled: bool,
    was_in_flight: bool,
    has_jumped: bool,
    max_z: f64,
    landing: [f64; 2],
    landing_yaw: f64,
}

#[derive(Debug, Clone, Copy)]
struct Cmd {
    jump: bool,
    /// World landing point (jumps) or world walking velocity (walks).
    xy: [f64; 2],
    apex: f64,
    yaw: f64,
    obs: Command,
    pad: TargetObject,
}

/// One baseline env.
pub struct BaselineEnv {
    body: Body,
    q_prev: [f64; 12],
    cmd: Cmd,
    js: JumpState,
    air_time: [f64; 4],
    last_contact: [bool; 4],
}

/// The robot-level constants every env reads.
struct Consts {
    legs: Legs,
    limits: [(f64, f64); 12],
    stand: f64,
    weight: f64,
    robot: RobotSettings,
    substeps: u32,
    dt: f64,
    action_clip: f64,
}

impl Consts {
    fn policy_dt(&self) -> f64 {
        f64::from(self.substeps) * self.dt
    }
}

/// Why a baseline env failed.
pub type BaselineError = SingleRobotError;

/// `N` solo envs of one robot trained with one baseline's rewards (see the [module
/// docs](self)); a single-agent [`MultiAgentVecEnv`].
pub type BaselineJump = SoloVecEnv<BaselineEnv>;

/// A baseline's robot-level constants, settings, curriculum stage and finished episodes,
/// shared by its envs.
pub struct Baseline {
    model: Model,
    k: Consts,
    s: BaselineSettings,
    seed: u64,
    stage: usize,
    window: VecDeque<bool>,
    ended: Vec<EpisodeEnd>,
}

impl std::fmt::Debug for BaselineJump {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BaselineJump")
            .field("robot", &self.task.model.name)
            .field("method", &self.task.s.method)
            .field("envs", &self.num_envs())
            .finish_non_exhaustive()
    }
}

impl BaselineJump {
    /// `num_envs` envs of `model` with the Co-jump actuator settings `robot` (gains, action
    /// scale), `substeps × dt` per policy step and actions clipped to `±action_clip`.
    ///
    /// # Errors
    /// [`BaselineError::Setup`] for bad sizes or settings or a robot that is not a quadruped.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        model: Model,
        robot: RobotSettings,
        substeps: u32,
        dt: f64,
        action_clip: f64,
        settings: BaselineSettings,
        num_envs: usize,
        seed: u64,
        threads: usize,
    ) -> Result<Self, BaselineError> {
        if num_envs == 0 || threads == 0 || substeps == 0 {
            return Err(BaselineError::Setup(
                "num_envs, threads and substeps must be ≥ 1".into(),
            ));
        }
        if !(dt.is_finite() && dt > 0.0 && action_clip.is_finite() && action_clip > 0.0) {
            return Err(BaselineError::Setup(
                "dt and action_clip must be finite and > 0".into(),
            ));
        }
        settings.validate().map_err(BaselineError::Setup)?;
        let st = Standing::new(&model, settings.gravity, robot.kp, robot.kd)?;
        let limits: [(f64, f64); 12] = core::array::from_fn(|s| {
            let l = &model.joints[st.legs.map.joints[s]].limits;
            (l.lower, l.upper)
        });
        let idle = Cmd {
            jump: false,
            xy: [0.0; 2],
            apex: st.q0[2],
            yaw: 0.0,
            obs: Command {
                velocity_xy: [0.0; 2],
                yaw: 0.0,
                height: st.q0[2],
            },
            pad: no_target(),
        };
        let mut envs = Vec::with_capacity(num_envs);
        for _ in 0..num_envs {
            envs.push(BaselineEnv {
                body: Body::new(&st)?,
                q_prev: [0.0; 12],
                cmd: idle,
                js: JumpState::default(),
                air_time: [0.0; 4],
                last_contact: [true; 4],
            });
        }
        let task = Baseline {
            k: Consts {
                stand: st.q0[2],
                weight: model.mass() * settings.gravity,
                legs: st.legs,
                limits,
                robot,
                substeps,
                dt,
                action_clip,
            },
            model,
            s: settings,
            seed,
            stage: 0,
            window: VecDeque::new(),
            ended: Vec::new(),
        };
        SoloVecEnv::from_parts(task, envs, threads).map_err(|e| BaselineError::Setup(e.to_string()))
    }

    /// The episodes finished since the last call.
    pub fn take_ended(&mut self) -> Vec<EpisodeEnd> {
        std::mem::take(&mut self.task.ended)
    }

    /// Base height standing, m.
    pub fn stand_height(&self) -> f64 {
        self.task.k.stand
    }

    /// Curriculum stage: 0 = in-place jumps, 1 = forward/diagonal jumps (Atanassov; OmniNet
    /// has a single stage and samples forward jumps from the start).
    pub fn stage(&self) -> usize {
        self.task.stage
    }

    /// The settings.
    pub fn settings(&self) -> &BaselineSettings {
        &self.task.s
    }
}

impl EpisodeSink<EpisodeEnd> for Baseline {
    fn collect(&mut self, end: EpisodeEnd) {
        self.ended.push(end);
        if end.jump {
            self.window.push_back(end.success);
            if self.window.len() > self.s.stage_window {
                self.window.pop_front();
            }
        }
    }
    fn collected(&mut self) {
        if self.s.method == Method::Atanassov
            && self.stage == 0
            && self.window.len() == self.s.stage_window
        {
            let rate =
                self.window.iter().filter(|&&s| s).count() as f64 / self.s.stage_window as f64;
            if rate >= self.s.stage_threshold {
                self.stage = 1;
                self.window.clear();
            }
        }
    }
    fn restarted(&mut self) {
        self.ended.clear();
    }
}

/// The "no target" of a walking command (zeros, as a robot with nothing to jump onto).
fn no_target() -> TargetObject {
    TargetObject {
        position: [0.0; 3],
        size: [0.0; 3],
    }
}

/// The jump command of `method`'s solo training: land at `landing` (world xy) with the base
/// peaking at `apex` (world z), as [`Command::ballistic`] to a flat 1 m × 1 m pad there.
fn jump_command(
    base: &[f64; 3],
    landing: [f64; 2],
    apex: f64,
    stand: f64,
    g: f64,
    yaw: f64,
) -> Cmd {
    let pad = TargetObject {
        position: [landing[0], landing[1], 0.0],
        size: [1.0, 1.0, 0.0],
    };
    let obs =
        Command::ballistic(base, &pad, stand, g, Ballistic::Apex(apex), yaw).unwrap_or(Command {
            velocity_xy: [0.0; 2],
            yaw,
            height: apex,
        });
    Cmd {
        jump: true,
        xy: landing,
        apex,
        yaw,
        obs,
        pad,
    }
}

/// Robot L's baseline command in one Co-jump episode (see the [module docs](self)): an
/// in-place jump to `rise` × its standing height above standing, fixed at the episode's start
/// as the solo env fixes its command at reset (so drift and yaw error show in the target and
/// yaw blocks as they did in training).
#[derive(Debug, Clone, Copy)]
pub struct LauncherCommand {
    cmd: Command,
    pad: TargetObject,
}

impl LauncherCommand {
    /// The command from the launcher's pose `q` at the episode's start.
    pub fn new(q: &[f64], stand: f64, rise: f64, gravity: f64) -> Self {
        let base = [q[0], q[1], q[2]];
        let yaw = heading(&quaternion_xyzw_to_matrix([q[3], q[4], q[5], q[6]]));
        let c = jump_command(
            &base,
            [q[0], q[1]],
            stand * (1.0 + rise),
            stand,
            gravity,
            yaw,
        );
        LauncherCommand {
            cmd: c.obs,
            pad: c.pad,
        }
    }

    /// Writes the command and target blocks of the launcher's observation `obs` for its
    /// current state `q`, `v`, as the solo env's observation would have them.
    pub fn write(
        &self,
        q: &[f64],
        v: &[f64],
        map: &LegMap,
        stance: &[f64; 12],
        obs: &mut [f32; OBS_DIM],
    ) {
        let mut own = [0.0f32; OBS_DIM];
        robot_observation(
            q, v, map, stance, &[0.0; 12], &self.cmd, &self.pad, &mut own,
        );
        let r = ObsLayout::COMMAND.start..ObsLayout::TARGET.end;
        obs[r.clone()].copy_from_slice(&own[r]);
    }
}

fn gauss(err2: f64, sigma: f64) -> f64 {
    (-err2 / sigma).exp()
}

impl SingleRobotEnv for BaselineEnv {
    type Task = Baseline;
    type End = EpisodeEnd;

    fn reset(
        &mut self,
        c: &Baseline,
        index: usize,
        out: &mut EnvOutputs<EpisodeEnd>,
    ) -> Result<(), BackendError> {
        let (q, mut rng) = self
            .body
            .start(&c.k.legs, c.s.init_noise, (c.seed, index))?;
        let base = [q[0], q[1], q[2]];
        let rot = quaternion_xyzw_to_matrix([q[3], q[4], q[5], q[6]]);
        let yaw = heading(&rot);
        let (cs, sn) = (yaw.cos(), yaw.sin());
        let rise = c.k.stand * rng.uniform(c.s.rise[0], c.s.rise[1]);
        let lateral = rng.uniform(-c.s.lateral, c.s.lateral);
        let fwd = rng.uniform(c.s.forward[0], c.s.forward[1]);
        let jump = match c.s.method {
            Method::Atanassov => true,
            Method::OmniNet => rng.uniform(0.0, 1.0) < c.s.jump_prob,
        };
        self.cmd = if jump {
            let (dx, dy) = match (c.s.method, c.stage) {
                (Method::Atanassov, 0) => (0.0, 0.0),
                _ => (fwd, lateral),
            };
            let landing = [base[0] + cs * dx - sn * dy, base[1] + sn * dx + cs * dy];
            jump_command(
                &base,
                landing,
                c.k.stand + rise,
                c.k.stand,
                c.s.gravity,
                yaw,
            )
        } else {
            let hx = rng.uniform(c.s.walk_x[0], c.s.walk_x[1]);
            let hy = rng.uniform(-c.s.walk_y, c.s.walk_y);
            // Sampled in the heading frame, stored in the world frame as `Command` wants.
            let (vx, vy) = (cs * hx - sn * hy, sn * hx + cs * hy);
            Cmd {
                jump: false,
                xy: [vx, vy],
                apex: c.k.stand,
                yaw,
                obs: Command {
                    velocity_xy: [vx, vy],
                    yaw,
                    height: c.k.stand,
                },
                pad: no_target(),
            }
        };
        for s in 0..12 {
            self.q_prev[s] = q[c.k.legs.map.idx_q[s]];
        }
        self.js = JumpState {
            max_z: q[2],
            ..JumpState::default()
        };
        self.air_time = [0.0; 4];
        self.last_contact = [true; 4];
        self.observe(c, &mut out.obs);
        Ok(())
    }

    fn step(
        &mut self,
        c: &Baseline,
        index: usize,
        u: &[f32],
        out: &mut EnvOutputs<EpisodeEnd>,
    ) -> Result<(), BackendError> {
        let b = &mut self.body;
        let prev = b.action;
        let raw: [f64; 12] =
            core::array::from_fn(|s| f64::from(u[s]).clamp(-c.k.action_clip, c.k.action_clip));
        match c.s.action_filter_hz {
            Some(hz) => ActionFilter::new(hz, c.k.policy_dt()).apply(&mut b.action, &raw),
            None => b.action = raw,
        }
        b.hold_action(&c.k.legs, c.k.robot.action_scale);
        let (mut energy, mut torque2) = (0.0, 0.0);
        // Largest non-foot contact force over the substeps (an impact must not slip between
        // policy steps): trunk, hips and thighs (OmniNet's set); plus calves and board
        // (Atanassov's).
        let (mut hit_upper, mut hit_all) = (0.0f64, 0.0f64);
        for _ in 0..c.k.substeps {
            b.substep(c.k.dt)?;
            let v = b.backend.v(0);
            for (k, t) in b.tau.iter().enumerate() {
                energy += (t * v[c.k.legs.v0 + k]).abs();
                torque2 += t * t;
            }
            let r = b.backend.contacts(0);
            let upper = r.base.norm() + r.hips.norm() + r.thighs.norm();
            hit_upper = hit_upper.max(upper);
            hit_all = hit_all.max(upper + r.calves.norm() + r.board.norm());
        }
        energy /= f64::from(c.k.substeps);
        torque2 /= f64::from(c.k.substeps);
        b.steps += 1;
        let pdt = c.k.policy_dt();
        let q = b.backend.q(0);
        let v = b.backend.v(0);
        let quat = [q[3], q[4], q[5], q[6]];
        let g = projected_gravity(quat);
        let rot = quaternion_xyzw_to_matrix(quat);
        let yaw = heading(&rot);
        let vw = rot * Vec3::new(v[0], v[1], v[2]);
        let wz = (rot * Vec3::new(v[3], v[4], v[5])).z;
        let (z, xy) = (q[2], [q[0], q[1]]);
        let rep = b.backend.contacts(0);
        let raw = feet_in_contact(&rep.feet);
        // Atanassov's filter: in contact now or at the last step, so a one-step lift of a
        // foot is no flight.
        let feet: [bool; 4] = core::array::from_fn(|f| raw[f] || self.last_contact[f]);
        self.last_contact = raw;
        let collisions = [rep.base, rep.hips, rep.thighs, rep.calves]
            .iter()
            .filter(|f| f.norm() > 0.1)
            .count() as f64;
        let foot_excess: f64 = rep
            .feet
            .iter()
            .map(|f| (f.norm() - c.k.weight).max(0.0))
            .sum();
        let mut jq = [0.0; 12];
        for s in 0..12 {
            jq[s] = q[c.k.legs.map.idx_q[s]];
        }
        let rate: f64 = (0..12).map(|s| (b.action[s] - prev[s]).powi(2)).sum();
        let motion: f64 = (0..12).map(|s| (jq[s] - self.q_prev[s]).powi(2)).sum();
        let limit_excess: f64 = (0..12)
            .map(|s| (jq[s] - c.k.limits[s].1).max(0.0) + (c.k.limits[s].0 - jq[s]).max(0.0))
            .sum();
        self.q_prev = jq;

        // Atanassov's check_jump.
        let any = feet.iter().any(|&f| f);
        let first_flight_before = self.js.was_in_flight && !self.js.has_jumped;
        if !self.js.settled && feet.iter().all(|&f| f) {
            self.js.settled = true;
        }
        // Our one addition to check_jump: a flight needs the base above its standing height,
        // or a shuffle out of a crouch counts as "the jump" and its post-landing terms are
        // farmed without ever jumping (measured: rise 0.000 m at 100 % "flights").
        if self.js.settled && !any && !self.js.has_jumped && z > c.k.stand {
            self.js.was_in_flight = true;
        }
        let in_first_flight = self.js.was_in_flight && !self.js.has_jumped;
        if in_first_flight {
            self.js.max_z = self.js.max_z.max(z);
        }
        let landed_now = first_flight_before && any;
        if landed_now {
            self.js.has_jumped = true;
            self.js.landing = xy;
            self.js.landing_yaw = yaw;
        }
        let js = self.js;
        let cmd = self.cmd;
        let land_err2 = (js.landing[0] - cmd.xy[0]).powi(2) + (js.landing[1] - cmd.xy[1]).powi(2);
        let yaw_err = wrap_angle(js.landing_yaw - cmd.yaw);
        let yaw_now_err = wrap_angle(yaw - cmd.yaw);
        let rpy = roll_pitch_yaw(&rot);
        let t = b.steps as f64 * pdt;
        let tilt = (-g[2]).clamp(-1.0, 1.0).acos();

        let (terminated, reward_live) = match c.s.method {
            Method::Atanassov => {
                let moved2 = (xy[0] - js.landing[0]).powi(2) + (xy[1] - js.landing[1]).powi(2);
                let term = hit_all > 1.0
                    || z < 0.5 * c.k.stand
                    || tilt > 0.8
                    || (js.has_jumped && (land_err2 > 0.04 || yaw_now_err.abs() > 0.5))
                    || (js.has_jumped && !landed_now && moved2 > 0.01);
                let mut pos = 0.0;
                if in_first_flight {
                    pos += 80.0 * gauss((z - cmd.apex).powi(2), 0.1);
                }
                if !js.was_in_flight {
                    pos += 5.0 * gauss((z - 0.67 * c.k.stand).powi(2), 0.001);
                } else if js.has_jumped {
                    pos += 5.0 * gauss((z - c.k.stand).powi(2), 0.005);
                    pos += 3.0
                        * gauss(
                            (xy[0] - cmd.xy[0]).powi(2) + (xy[1] - cmd.xy[1]).powi(2),
                            0.001,
                        );
                    pos += 3.0 * gauss(yaw_now_err * yaw_now_err, 0.05);
                }
                let neg = -0.2 * rate
                    - 10.0 * limit_excess
                    - 5.0 * foot_excess / c.k.weight
                    - 1e-2 * energy
                    - if term { 20.0 } else { 0.0 };
                (term, (pos * pdt, neg * pdt))
            }
            Method::OmniNet => {
                let term = hit_upper > 0.2 || rpy[0].abs() > 2.4;
                let mut r = 0.0;
                if cmd.jump && js.has_jumped {
                    if (js.max_z - cmd.apex).abs() <= 0.04 {
                        r += 40.0;
                    }
                    r += 2.0 * gauss((js.max_z - cmd.apex).powi(2), 0.05);
                }
                let (sy, cy) = yaw.sin_cos();
                let vh = [vw.x * cy + vw.y * sy, -vw.x * sy + vw.y * cy];
                // The command's velocity is world-frame; a jump's is its flight's, tracked in
                // flight only (standing still before and after).
                let cw = if cmd.jump && !in_first_flight {
                    [0.0; 2]
                } else {
                    cmd.obs.velocity_xy
                };
                let vc = [cw[0] * cy + cw[1] * sy, -cw[0] * sy + cw[1] * cy];
                r += 1.0 * gauss((vh[0] - vc[0]).powi(2) + (vh[1] - vc[1]).powi(2), 0.25);
                r += 0.5 * gauss(wz * wz, 0.25);
                r -= 0.4 * (g[0] * g[0] + g[1] * g[1]);
                let mut air = 0.0;
                for (f, &contact) in feet.iter().enumerate() {
                    if contact {
                        if self.air_time[f] > 0.0 {
                            air += self.air_time[f] - 0.5;
                        }
                        self.air_time[f] = 0.0;
                    } else {
                        self.air_time[f] += pdt;
                    }
                }
                let moving = vc[0].hypot(vc[1]) > 0.1;
                r += if moving { 1.0 * air } else { 0.0 };
                r -= collisions;
                r -= 0.001 * rate + 0.02 * motion + 1e-6 * torque2;
                (term, (r * pdt, 0.0))
            }
        };
        out.terminated = terminated;
        out.truncated = !terminated && t >= c.s.episode_length - 1e-9;
        let done = out.terminated || out.truncated;
        let mut pos = reward_live.0;
        if done && c.s.method == Method::Atanassov && js.has_jumped {
            // Paid once, at the end, only for robots that really jumped.
            pos += pdt
                * (200.0 * gauss(land_err2, 0.05)
                    + 200.0 * gauss(yaw_err * yaw_err, 0.05)
                    + 2000.0 * gauss((js.max_z - cmd.apex).powi(2), 0.05)
                    + if js.max_z - c.k.stand > 0.5 * (cmd.apex - c.k.stand) {
                        50.0
                    } else {
                        0.0
                    });
        }
        out.reward = match c.s.method {
            Method::Atanassov => pos * (reward_live.1 / 0.2).exp(),
            Method::OmniNet => pos,
        };
        out.ended = None;
        out.final_obs = None;
        self.observe(c, &mut out.obs);
        if done {
            let rise = if js.was_in_flight {
                js.max_z - c.k.stand
            } else {
                0.0
            };
            let commanded = if cmd.jump { cmd.apex - c.k.stand } else { 0.0 };
            let err = if js.has_jumped {
                land_err2.sqrt()
            } else {
                f64::INFINITY
            };
            out.ended = Some(EpisodeEnd {
                jump: cmd.jump,
                jumped: js.has_jumped,
                rise,
                commanded_rise: commanded,
                landing_error: err,
                success: cmd.jump
                    && js.has_jumped
                    && err <= 0.2
                    && rise >= 0.8 * commanded
                    && z >= 0.5 * c.k.stand
                    && tilt <= 0.8
                    && hit_all <= 1.0,
                terminated: out.terminated,
            });
            out.final_obs = Some(out.obs);
            self.reset(c, index, out)?;
        }
        Ok(())
    }
}

impl BaselineEnv {
    fn observe(&self, c: &Baseline, obs: &mut [f32; OBS_DIM]) {
        self.body
            .observe(&c.k.legs, &self.cmd.obs, &self.cmd.pad, obs);
    }
}
