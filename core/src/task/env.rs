//! The single-scene Co-jump episode: Robot L standing on the ground, Robot J above its board,
//! the target platform at the standoff; [`CojumpEnv::reset`] and [`CojumpEnv::step`] at the
//! 50 Hz policy rate (paper §III, §IV, Experimental Environment).
//!
//! `actions (u^L, u^J) ⇒ q* = q̃ + β u ⇒ substeps × (PD torques → backend step) ⇒ phases,
//! success, termination, rewards, metrics, observations`.
//!
//! Choices, where the paper leaves them open:
//! - **Rebuild per reset.** The backend is built from a [`Scene`] and the trait cannot move a
//!   static geometry, so every [`CojumpEnv::reset`] builds the scene (platform at its sampled
//!   height and yaw, the episode's dynamics parameters and gravity) and calls the factory
//!   again. That allocates and costs one backend construction per episode (a few hundred
//!   kinematics/inertia evaluations for the native backend, well below one simulated second);
//!   [`CojumpEnv::step`] allocates nothing of its own.
//! - **Target.** A static box of `platform_size` × sampled height `h ~ U[target_height_min,
//!   target_height_max]`, standing on the ground, its centre `target_standoff` from the
//!   launcher's base along the sampled direction `θ ~ U[target_yaw_min, target_yaw_max]` (world yaw; the
//!   launcher faces +x) and the box yawed by `θ` so that a face looks at the launcher.
//! - **Initial pose.** Robot L stands in its default pose at the origin, facing +x. Robot J
//!   starts above the board, offset by the sampled stack offset and yaw, in the posture
//!   `(1 − s)·q̃ + s·q_prone` with `s =` [`TaskParams::init_orientation`] (0 upright in its
//!   default pose, 1 folded flat on the board: [`prone_stance`]), its base at world height
//!   [`TaskParams::init_height`], raised if needed to the height where its lowest point
//!   touches the board in that posture (never interpenetrating). The PD targets stay `q̃ + βu`,
//!   so during the settling delay a prone jumper stands up on the board.
//! - **Commands.** Robot J: [`Command::ballistic`] from its initial base position to the target
//!   centre, landing at its standing base height above the platform's top, with the apex
//!   `apex_clearance` above the higher of start and landing; yaw target = its initial heading.
//!   With [`EnvSettings::retarget_at_takeoff`] (the default) its horizontal velocity is
//!   re-derived at each takeoff from the actual takeoff position and vertical velocity, so
//!   that tracking it lands the base on the target whatever the jump's height.
//!   Robot L: stay (zero horizontal velocity, its initial heading, its initial base height).
//!   The yaw-rate command is 0 for both.
//! - **Settling delay.** `t_delay ~ U[settling_delay_min, settling_delay_max]`, rounded to
//!   policy steps; during it both actions are replaced by zeros (the robots hold `q̃`, with
//!   each robot's stand gains [`RobotSettings::settle_kp`] / `settle_kd` where set) and the
//!   phases do not advance (a prone jumper standing up may hop; that is not the jump). The
//!   *applied* action (zeros during the delay, else the clipped action) is what the
//!   observation's previous action and the action-rate/smoothness terms see.
//! - **Randomisation.** Dynamics (friction, added mass, CoM) go into the scene; Kp/Kd gains
//!   multiply the configured gains; the actuator lag delays the PD targets by whole substeps
//!   ([`ActionDelay`]); the push wrench is applied to each base (redrawn per
//!   `push_interval_steps`). The *communication delay* `d` of each robot makes its
//!   observation that of the state `round(d / dt)` substeps (at most `substeps`) before the end
//!   of the policy step (the paper's 0–5 ms is 0 or 1 substep of 5 ms); the critic state is
//!   built from those observations and the current base positions.
//! - **Flip assist.** [`TaskParams::flip_torque`] is applied as a torque about Robot J's base
//!   y axis (positive nose-down) while Robot J is in flight.
//! - **Per-step quantities.** Foot contacts, calf/thigh forces and torques are those of the last
//!   substep; the trunk contact force used by the termination and the `BaseContact` term is the
//!   largest over the substeps (an impact must not slip between substeps). `q̈` is the finite
//!   difference of `q̇` over the policy step. Phases are updated once per policy step.
//! - **Success** is the standard touchdown success of Robot J ([`touchdown_success`]), judged
//!   from its touchdown event — on that step only ([`TouchdownJudge::FirstContact`]) or on each
//!   step of the `judge_window` after it ([`TouchdownJudge::Window`], the default) — and
//!   latched; with [`SuccessSettings::require_flip`] it is the flip success ([`flip_success`])
//!   with the pitch accumulated from takeoff ([`CojumpEnv::accumulated_pitch`]) and roll/yaw
//!   (yaw relative to the yaw target) then.
//! - **Re-arm.** With [`SuccessSettings::rearm_on_board`] (the default) a touchdown that is not
//!   a success, with Robot J's base over the board and the board carrying a contact force, puts
//!   Robot J back in its Initial phase: a hop back onto the board is not the jump, the next
//!   takeoff is.

use alloc::boxed::Box;
use alloc::string::{String, ToString};
use alloc::vec;
use alloc::vec::Vec;

use crate::actuator::PdController;
use crate::backend::{BackendError, PhysicsBackend, RobotPair, Scene};
use crate::curriculum::TaskParams;
use crate::data::Data;
use crate::error::CoreError;
use crate::kinematics::forward_kinematics;
use crate::legs::{LegMap, LEGS};
use crate::metrics::{Ending, EpisodeAccumulator, EpisodeMetrics, JointState, StepInput};
use crate::model::Model;
use crate::randomization::{
    push_due, sample, ActionDelay, EpisodeRng, EpisodeSample, RandomizationSettings,
};
use crate::scenes::{
    board_top, default_stance, hold_gains, prone_stance, standing_configuration, JUMPER, LAUNCHER,
};
use crate::spatial::{quaternion_xyzw_to_matrix, rpy_to_matrix, Force, Se3, Vec3};
use crate::task::mirror::{joint_mirror, TaskMirror};
use crate::task::observation::{
    central_state, heading, projected_gravity, robot_observation, roll_pitch_yaw, wrap_angle,
    Ballistic, Command, TargetObject, ACTION_DIM, OBS_DIM, STATE_DIM,
};
use crate::task::phase::CONTACT_FORCE_THRESHOLD;
use crate::task::phase::{feet_in_contact, Phase, PhaseEvent, PhaseTracker};
use crate::task::reward::{compute, RewardSettings, RewardTerms, SquatReference, StepContext};
use crate::task::success::{
    flip_success, termination, touchdown_success, PitchAccumulator, SuccessSettings, TouchdownJudge,
};

/// PD gains and action scale of one robot.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct RobotSettings {
    /// Stiffness of every joint, N·m/rad (before the randomised gain multiplier).
    pub kp: f64,
    /// Damping of every joint, N·m·s/rad (before the randomised gain multiplier).
    pub kd: f64,
    /// Action scale `β` of `q* = q̃ + β u`, rad per unit action.
    pub action_scale: f64,
    /// Stiffness of the stand during the settling delay, N·m/rad (before the randomised gain
    /// multiplier); `None`: `kp`. The delay holds the default pose with no policy, as a real
    /// robot's stand controller does until the policy takes over; a launcher whose policy gains
    /// let it sag and tip under the stack (Js01 at 300 N·m/rad) needs a stiffer stand here.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub settle_kp: Option<f64>,
    /// Damping of the stand during the settling delay, N·m·s/rad; `None`: `kd`.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub settle_kd: Option<f64>,
}

impl RobotSettings {
    /// Robot L's defaults: Kp/Kd of [`hold_gains`]`("aliengo")` (120 / 3) — no published
    /// Aliengo gains hold the stack (HIMLoco's 40 / 2 sags under Robot J, see
    /// [`hold_gains`]); `β = 0.5`, HIMLoco's Aliengo action scale.
    pub fn launcher() -> Self {
        let (kp, kd) = hold_gains("aliengo");
        RobotSettings {
            kp,
            kd,
            action_scale: 0.5,
            settle_kp: None,
            settle_kd: None,
        }
    }

    /// Robot J's defaults: the paper's Go2/Go1 hardware gains 40 / 1.2 and `β = 0.25`,
    /// legged_gym's Go1/Go2 action scale.
    pub fn jumper() -> Self {
        let (kp, kd) = hold_gains("go1");
        RobotSettings {
            kp,
            kd,
            action_scale: 0.25,
            settle_kp: None,
            settle_kd: None,
        }
    }

    fn validate(&self, key: &str) -> Result<(), CoreError> {
        if !(self.kp.is_finite() && self.kp >= 0.0 && self.kd.is_finite() && self.kd >= 0.0) {
            return Err(invalid(key, "kp and kd must be finite and ≥ 0"));
        }
        if !(self.action_scale.is_finite() && self.action_scale > 0.0) {
            return Err(invalid(key, "action_scale must be finite and > 0"));
        }
        for g in [self.settle_kp, self.settle_kd].into_iter().flatten() {
            if !(g.is_finite() && g >= 0.0) {
                return Err(invalid(
                    key,
                    "settle_kp and settle_kd must be finite and ≥ 0",
                ));
            }
        }
        Ok(())
    }
}

/// Everything the episode is configured by. `Default` is cojump's learning default;
/// [`EnvSettings::paper`] the paper read literally.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct EnvSettings {
    /// Robot L's gains and action scale.
    pub launcher: RobotSettings,
    /// Robot J's gains and action scale.
    pub jumper: RobotSettings,
    /// Physics substeps per policy step. Default 4 (50 Hz policy).
    pub substeps: u32,
    /// Physics substep, s. Default 0.005.
    pub dt: f64,
    /// Horizontal distance from Robot L's base to the platform centre, m. Default 1.2.
    pub target_standoff: f64,
    /// Platform footprint (x, y along its own axes), m. Default 1.0 × 1.0.
    pub platform_size: [f64; 2],
    /// Robot J's commanded apex above the higher of its start and its landing height, m.
    /// Default 0.3 (not in the paper).
    pub apex_clearance: f64,
    /// Actions are clipped to `[−action_clip, action_clip]`. Default 100 (legged_gym's
    /// `clip_actions`).
    pub action_clip: f64,
    /// At each takeoff of Robot J, re-derive its commanded horizontal velocity from the actual
    /// takeoff: the ballistic velocity that lands its base on the target centre at its
    /// standing height, for its actual position and vertical velocity. Default true: the
    /// command fixed at reset assumes the apex `apex_clearance` prescribes, so a policy that
    /// tracks it while jumping higher overshoots (at g = 7, a 1.7 m apex instead of 1.4 m
    /// lands ~0.4 m long — the whole success tolerance). False keeps the reset's command.
    pub retarget_at_takeoff: bool,
    /// Success and termination thresholds.
    pub success: SuccessSettings,
    /// Reward weights.
    pub reward: RewardSettings,
    /// Domain randomisation.
    pub randomization: RandomizationSettings,
}

impl Default for EnvSettings {
    fn default() -> Self {
        EnvSettings {
            launcher: RobotSettings::launcher(),
            jumper: RobotSettings::jumper(),
            substeps: 4,
            dt: crate::backend::DEFAULT_DT,
            target_standoff: 1.2,
            platform_size: [1.0, 1.0],
            apex_clearance: 0.3,
            action_clip: 100.0,
            retarget_at_takeoff: true,
            success: SuccessSettings::default(),
            reward: RewardSettings::default(),
            randomization: RandomizationSettings::default(),
        }
    }
}

fn invalid(key: &str, reason: &str) -> CoreError {
    CoreError::InvalidModel {
        element: key.to_string(),
        reason: reason.to_string(),
    }
}

impl EnvSettings {
    /// The paper read literally: [`RewardSettings::paper`], 10 s episodes, one jump per episode
    /// (no re-arm after a hop onto the board). Everything else is the default.
    pub fn paper() -> Self {
        EnvSettings {
            success: SuccessSettings {
                episode_length: 10.0,
                rearm_on_board: false,
                judge_at: TouchdownJudge::FirstContact,
                ..SuccessSettings::default()
            },
            reward: RewardSettings::paper(),
            retarget_at_takeoff: false,
            ..EnvSettings::default()
        }
    }

    /// Checks every field (keys `env.*`, then the nested settings' own checks).
    pub fn validate(&self) -> Result<(), CoreError> {
        self.launcher.validate("env.launcher")?;
        self.jumper.validate("env.jumper")?;
        if self.substeps == 0 {
            return Err(invalid("env.substeps", "must be ≥ 1"));
        }
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(invalid("env.dt", "must be finite and > 0"));
        }
        if !(self.platform_size.iter().all(|s| s.is_finite() && *s > 0.0)) {
            return Err(invalid("env.platform_size", "must be finite and > 0"));
        }
        if !(self.target_standoff.is_finite() && self.target_standoff > 0.0) {
            return Err(invalid("env.target_standoff", "must be finite and > 0"));
        }
        if !(self.apex_clearance.is_finite() && self.apex_clearance >= 0.0) {
            return Err(invalid("env.apex_clearance", "must be finite and ≥ 0"));
        }
        if !(self.action_clip.is_finite() && self.action_clip > 0.0) {
            return Err(invalid("env.action_clip", "must be finite and > 0"));
        }
        self.success.validate()?;
        self.reward.options.validate()?;
        self.randomization.validate()
    }

    /// The policy step, s: `substeps × dt`.
    pub fn policy_dt(&self) -> f64 {
        f64::from(self.substeps) * self.dt
    }
}

/// What [`CojumpEnv`] can refuse.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EnvError {
    /// An action entry is NaN or infinite; nothing was stepped.
    #[error("{robot} action[{index}] is not finite ({value})")]
    NonFiniteAction {
        /// `"launcher"` or `"jumper"`.
        robot: &'static str,
        /// First offending index.
        index: usize,
        /// The value.
        value: f32,
    },
    /// [`CojumpEnv::step`] before the first [`CojumpEnv::reset`] or after the episode ended.
    #[error("no episode running: call reset")]
    NotRunning,
    /// The backend refused a call.
    #[error(transparent)]
    Backend(#[from] BackendError),
    /// Invalid settings, task parameters or models.
    #[error(transparent)]
    Core(#[from] CoreError),
}

/// What [`CojumpEnv::reset`] returns: `(o^L, o^J, s)`.
pub type ResetOutput = ([f32; OBS_DIM], [f32; OBS_DIM], [f32; STATE_DIM]);

/// What one [`CojumpEnv::step`] returns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOutput {
    /// Robot L's observation `o^L_{t+1}`.
    pub obs_l: [f32; OBS_DIM],
    /// Robot J's observation `o^J_{t+1}`.
    pub obs_j: [f32; OBS_DIM],
    /// Critic state `s_{t+1}`.
    pub state: [f32; STATE_DIM],
    /// Robot L's reward.
    pub reward_l: f64,
    /// Robot J's reward.
    pub reward_j: f64,
    /// Robot L's weighted reward terms.
    pub terms_l: RewardTerms,
    /// Robot J's weighted reward terms.
    pub terms_j: RewardTerms,
    /// A failure ending (base contact, fallen jumper).
    pub terminated: bool,
    /// A time-out ending (not a failure).
    pub truncated: bool,
    /// Robot J's success (latched from its successful touchdown on).
    pub success: bool,
    /// The episode's metrics, on the step that ends it.
    pub metrics: Option<EpisodeMetrics>,
    /// The episode's per-term reward sums `[Robot L, Robot J]`, on the step that ends it.
    pub episode_terms: Option<[RewardTerms; 2]>,
}

/// One robot's fixed data and per-episode buffers.
#[derive(Debug, Clone)]
struct Agent {
    model: Model,
    map: LegMap,
    stance: [f64; 12],
    /// Foot frames: parent joint and placement, canonical leg order.
    feet: [(usize, Se3); 4],
    data: Data,
    gains: RobotSettings,
    /// This episode's randomised gain multipliers `(Kp, Kd)`.
    gain_scale: (f64, f64),
    pd: PdController,
    /// `v` index of the first actuated joint (torque/target vectors start there).
    v0: usize,
    /// Base height above the lowest point in the default pose, m.
    stand_height: f64,
    lag: ActionDelay,
    target_model: Vec<f64>,
    target_lagged: Vec<f64>,
    tau: Vec<f64>,
    /// This step's action and the two before it, newest first.
    actions: [[f64; 12]; 3],
    q_target: [f64; 12],
    qd_prev: [f64; 12],
    phase: PhaseTracker,
    command: Command,
    initial_height: f64,
    /// `initial_height` has been taken (the squat term waits for it).
    initial_height_ready: bool,
    base_force_max: f64,
    obs: [f32; OBS_DIM],
    /// Substeps by which this robot's observation lags (communication delay).
    comm_steps: u32,
    /// The state the observation is made of (a copy taken `comm_steps` before the step's end).
    obs_q: Vec<f64>,
    obs_v: Vec<f64>,
}

impl Agent {
    fn new(
        name: &'static str,
        model: Model,
        gains: RobotSettings,
        max_lag: f64,
        dt: f64,
    ) -> Result<Self, CoreError> {
        let map = LegMap::new(&model)?;
        let stance = default_stance(&model.name);
        let first = model.first_joint_index();
        let n = model.njoints() - first;
        if n != ACTION_DIM || !model.is_floating() {
            return Err(invalid(
                name,
                "the robot must have a floating base and exactly 12 actuated joints",
            ));
        }
        let v0 = model.joints[first].idx_v;
        let mut target_model = vec![0.0; n];
        for s in 0..12 {
            target_model[map.idx_v[s] - v0] = stance[s];
        }
        let pd = PdController::new(&model, gains.kp, gains.kd, &target_model)?;
        let mut feet = [(0, Se3::IDENTITY); 4];
        for (leg, code) in LEGS.iter().enumerate() {
            let want = alloc::format!("{code}_foot");
            let f = model
                .frames
                .iter()
                .find(|f| f.name.eq_ignore_ascii_case(&want))
                .ok_or_else(|| CoreError::UnknownName {
                    kind: "foot frame",
                    name: want.clone(),
                })?;
            feet[leg] = (f.parent_joint, f.placement);
        }
        let stand_height = standing_configuration(&model, &stance, 0.0, 0.0, 0.0)?[2];
        Ok(Agent {
            data: Data::new(&model),
            map,
            stance,
            feet,
            gains,
            gain_scale: (1.0, 1.0),
            pd,
            v0,
            stand_height,
            lag: ActionDelay::new(n, max_lag, dt)?,
            target_lagged: target_model.clone(),
            tau: vec![0.0; n],
            target_model,
            actions: [[0.0; 12]; 3],
            q_target: stance,
            qd_prev: [0.0; 12],
            phase: PhaseTracker::new(),
            command: Command::default(),
            initial_height: 0.0,
            initial_height_ready: false,
            base_force_max: 0.0,
            obs: [0.0; OBS_DIM],
            comm_steps: 0,
            obs_q: model.neutral(),
            obs_v: vec![0.0; model.nv],
            model,
        })
    }

    /// The PD gains of the settling delay's stand (`settle`) or of the policy, times this
    /// episode's multipliers.
    fn use_gains(&mut self, settle: bool) {
        let g = &self.gains;
        let (kp, kd) = if settle {
            (g.settle_kp.unwrap_or(g.kp), g.settle_kd.unwrap_or(g.kd))
        } else {
            (g.kp, g.kd)
        };
        let (kp, kd) = (kp * self.gain_scale.0, kd * self.gain_scale.1);
        self.pd.kp.iter_mut().for_each(|k| *k = kp);
        self.pd.kd.iter_mut().for_each(|k| *k = kd);
    }

    /// Back to the default pose's targets with the episode's gains and lag.
    fn reset(&mut self, kp_gain: f64, kd_gain: f64, lag: f64) -> Result<(), CoreError> {
        self.gain_scale = (kp_gain, kd_gain);
        self.use_gains(false);
        for s in 0..12 {
            self.target_model[self.map.idx_v[s] - self.v0] = self.stance[s];
        }
        self.pd.target.copy_from_slice(&self.target_model);
        self.target_lagged.copy_from_slice(&self.target_model);
        self.lag.set_delay(lag)?;
        self.lag.reset(&self.target_model)?;
        self.tau.iter_mut().for_each(|t| *t = 0.0);
        self.actions = [[0.0; 12]; 3];
        self.q_target = self.stance;
        self.qd_prev = [0.0; 12];
        self.phase.reset();
        self.base_force_max = 0.0;
        Ok(())
    }

    /// Shifts the action history and sets this step's PD targets `q̃ + β u`.
    fn apply_action(&mut self, u: &[f64; 12]) {
        self.actions.rotate_right(1);
        self.actions[0] = *u;
        for s in 0..12 {
            self.q_target[s] = self.stance[s] + self.gains.action_scale * u[s];
            self.target_model[self.map.idx_v[s] - self.v0] = self.q_target[s];
        }
    }

    /// Copies the state the next observation is made of.
    fn snapshot(&mut self, q: &[f64], v: &[f64]) {
        self.obs_q.copy_from_slice(q);
        self.obs_v.copy_from_slice(v);
    }

    /// Feet z relative to the base, base frame, m (runs forward kinematics on `q`).
    fn feet_z(&mut self, q: &[f64]) -> Result<[f64; 4], CoreError> {
        forward_kinematics(&self.model, &mut self.data, q)?;
        let base = &self.data.x_world_joint[self.model.first_joint_index()];
        let mut z = [0.0; 4];
        for (leg, (j, placement)) in self.feet.iter().enumerate() {
            let p = self.data.x_world_joint[*j].compose(placement).translation;
            z[leg] = (base.rotation.transpose() * (p - base.translation)).z;
        }
        Ok(z)
    }
}

/// Per-robot kinematic quantities read after a step.
#[derive(Debug, Clone, Copy, Default)]
struct Reading {
    /// Base position in the world, m.
    position: [f64; 3],
    /// Base orientation, quaternion xyzw.
    quat: [f64; 4],
    /// Base roll, pitch and yaw, rad.
    rpy: [f64; 3],
    /// Yaw of the base's forward axis projected on the ground, rad.
    heading: f64,
    /// Gravity's direction in the base frame (unit).
    gravity: [f64; 3],
    /// Joint positions in the task's order (FL, FR, RL, RR × hip, thigh, calf), rad.
    q: [f64; 12],
    /// Joint velocities, same order, rad/s.
    qd: [f64; 12],
    /// Actuator torques, same order, N·m.
    tau: [f64; 12],
    /// World horizontal velocity of the base, m/s.
    v_xy: [f64; 2],
    /// World vertical velocity of the base, m/s.
    v_z: f64,
    /// World yaw rate of the base, rad/s.
    yaw_rate: f64,
    /// Contact force magnitude on each foot, N.
    feet_force: [f64; 4],
    /// Which feet bear more than the contact threshold.
    feet_contact: [bool; 4],
    /// Summed contact force on the calves and on the thighs (contacts a fall makes), N.
    calf_force: f64,
    thigh_force: f64,
}

fn read<B: PhysicsBackend>(backend: &B, r: usize, a: &Agent) -> Reading {
    let q = backend.q(r);
    let v = backend.v(r);
    let quat = [q[3], q[4], q[5], q[6]];
    let rot = quaternion_xyzw_to_matrix(quat);
    let lin = rot * Vec3::new(v[0], v[1], v[2]);
    let ang = rot * Vec3::new(v[3], v[4], v[5]);
    let c = backend.contacts(r);
    let mut out = Reading {
        position: [q[0], q[1], q[2]],
        quat,
        rpy: roll_pitch_yaw(&rot),
        heading: heading(&rot),
        gravity: projected_gravity(quat),
        v_xy: [lin.x, lin.y],
        v_z: lin.z,
        yaw_rate: ang.z,
        feet_contact: feet_in_contact(&c.feet),
        calf_force: c.calves.norm(),
        thigh_force: c.thighs.norm(),
        ..Reading::default()
    };
    for s in 0..12 {
        out.q[s] = q[a.map.idx_q[s]];
        out.qd[s] = v[a.map.idx_v[s]];
        out.tau[s] = a.tau[a.map.idx_v[s] - a.v0];
    }
    for k in 0..4 {
        out.feet_force[k] = c.feet[k].norm();
    }
    out
}

/// The backend factory: builds a world from a scene (called once per reset).
pub type BackendFactory<B> = Box<dyn Fn(&Scene) -> Result<B, BackendError> + Send + Sync>;

/// One Co-jump environment: two robots, the platform, one backend.
pub struct CojumpEnv<B: PhysicsBackend> {
    settings: EnvSettings,
    factory: BackendFactory<B>,
    backend: B,
    agents: [Agent; 2],
    /// Robot L's initial configuration (standing at the origin).
    q_launcher: Vec<f64>,
    /// Robot J's configuration standing in contact on the board, before offsets.
    q_jumper: Vec<f64>,
    /// Height of the board's top surface with Robot L standing, m.
    board_top: f64,
    /// Horizontal reach of the board from Robot L's base (its farthest corner) plus 0.1 m: a
    /// touchdown with Robot J's base farther away is not on the board, m.
    board_reach: f64,
    seed: u64,
    env: u64,
    episode: u64,
    rng: EpisodeRng,
    sample: EpisodeSample,
    target: TargetObject,
    target_yaw: f64,
    settle_steps: u64,
    flip_torque: f64,
    /// This episode's gravity magnitude, m/s².
    gravity: f64,
    /// The step of Robot J's touchdown while its success is still to be judged.
    judge_from: Option<u64>,
    step_count: u64,
    running: bool,
    success: bool,
    pitch: PitchAccumulator,
    jumper_prev_quat: [f64; 4],
    metrics: EpisodeAccumulator,
    /// Per-term reward sums of the current episode `[L, J]`.
    term_sums: [RewardTerms; 2],
    state: [f32; STATE_DIM],
}

impl<B: PhysicsBackend> core::fmt::Debug for CojumpEnv<B> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("CojumpEnv")
            .field("backend", &self.backend.name())
            .field("env", &self.env)
            .field("episode", &self.episode)
            .field("step", &self.step_count)
            .finish_non_exhaustive()
    }
}

impl<B: PhysicsBackend> CojumpEnv<B> {
    /// An environment of `launcher` (a model with a `board` link) and `jumper`; `factory`
    /// builds the backend from a scene. Validates everything and builds a nominal world once;
    /// call [`Self::reset`] before stepping.
    pub fn new(
        launcher: Model,
        jumper: Model,
        factory: impl Fn(&Scene) -> Result<B, BackendError> + Send + Sync + 'static,
        settings: EnvSettings,
        seed: u64,
        env_index: u64,
    ) -> Result<Self, EnvError> {
        settings.validate()?;
        let xy_tolerance = settings.success.xy_tolerance;
        let max_lag = settings.randomization.actuator_lag.max.max(0.0);
        let launcher = Agent::new(
            "launcher",
            launcher,
            settings.launcher,
            max_lag,
            settings.dt,
        )?;
        let jumper = Agent::new("jumper", jumper, settings.jumper, max_lag, settings.dt)?;
        let q_launcher = standing_configuration(&launcher.model, &launcher.stance, 0.0, 0.0, 0.0)?;
        let top = board_top(&launcher.model, &q_launcher)?;
        let board_reach = board_reach(&launcher.model) + 0.1;
        let q_jumper = standing_configuration(&jumper.model, &jumper.stance, 0.0, 0.0, top)?;
        let target = TargetObject {
            position: [settings.target_standoff, 0.0, 0.4],
            size: [settings.platform_size[0], settings.platform_size[1], 0.8],
        };
        let scene = build_scene(
            [&launcher, &jumper],
            &q_launcher,
            &q_jumper,
            &EpisodeSample::nominal(),
            &target,
            0.0,
            crate::model::STANDARD_GRAVITY,
        );
        let backend = factory(&scene)?;
        Ok(CojumpEnv {
            factory: Box::new(factory),
            backend,
            settings,
            agents: [launcher, jumper],
            q_launcher,
            q_jumper,
            board_top: top,
            board_reach,
            seed,
            env: env_index,
            episode: 0,
            rng: EpisodeRng::new(seed, env_index, 0),
            sample: EpisodeSample::nominal(),
            target,
            target_yaw: 0.0,
            settle_steps: 0,
            flip_torque: 0.0,
            gravity: crate::model::STANDARD_GRAVITY,
            judge_from: None,
            step_count: 0,
            running: false,
            success: false,
            pitch: PitchAccumulator::new(),
            jumper_prev_quat: [0.0, 0.0, 0.0, 1.0],
            metrics: EpisodeAccumulator::with_tolerance(xy_tolerance),
            term_sums: [RewardTerms::default(); 2],
            state: [0.0; STATE_DIM],
        })
    }

    /// The task's left–right mirror maps for these two robots (see [`crate::task::mirror`]).
    ///
    /// # Errors
    /// [`CoreError::InvalidModel`] when a robot or its stance is not left–right symmetric.
    pub fn mirror(&self) -> Result<TaskMirror, CoreError> {
        let joints = |a: &Agent| joint_mirror(&a.model, &a.map, &a.stance);
        TaskMirror::from_joints(
            joints(&self.agents[LAUNCHER])?,
            joints(&self.agents[JUMPER])?,
        )
    }

    /// The settings.
    pub fn settings(&self) -> &EnvSettings {
        &self.settings
    }

    /// The backend of the current episode.
    pub fn backend(&self) -> &B {
        &self.backend
    }

    /// The target platform of the current episode.
    pub fn target(&self) -> &TargetObject {
        &self.target
    }

    /// The platform's yaw (direction from Robot L) of the current episode, rad.
    pub fn target_yaw(&self) -> f64 {
        self.target_yaw
    }

    /// The randomisation drawn for the current episode.
    pub fn episode_sample(&self) -> &EpisodeSample {
        &self.sample
    }

    /// Policy steps of the current episode's settling delay.
    pub fn settle_steps(&self) -> u64 {
        self.settle_steps
    }

    /// Whether the next [`Self::step`] ignores its actions: the episode is still in its
    /// settling delay (both robots hold their default pose whatever the policy outputs).
    pub fn settling(&self) -> bool {
        self.step_count < self.settle_steps
    }

    /// Policy steps taken in the current episode.
    pub fn step_count(&self) -> u64 {
        self.step_count
    }

    /// Episodes started so far (the next reset's episode index).
    pub fn episodes(&self) -> u64 {
        self.episode
    }

    /// The seed of the per-episode RNG streams (`EpisodeRng::new(seed, env_index, episode)`).
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The env index of the per-episode RNG streams.
    pub fn env_index(&self) -> u64 {
        self.env
    }

    /// Sets the next reset's episode index. A reset as episode `k` with the same task
    /// parameters, followed by the same actions, reproduces that episode bit for bit (every
    /// episode-dependent draw comes from `EpisodeRng::new(seed, env_index, k)` and the world is
    /// rebuilt at reset): this is how a training resume replays the episodes in flight.
    pub fn set_next_episode(&mut self, episode: u64) {
        self.episode = episode;
    }

    /// Phase of robot `r` ([`LAUNCHER`] or [`JUMPER`]).
    pub fn phase(&self, r: usize) -> Phase {
        self.agents[r].phase.phase()
    }

    /// Command of robot `r`.
    pub fn command(&self, r: usize) -> &Command {
        &self.agents[r].command
    }

    /// Robot `r`'s PD torques of the last substep, N·m, in model `v` order after the base
    /// (what the backend was given; for replays and plots).
    pub fn joint_torques(&self, r: usize) -> &[f64] {
        &self.agents[r].tau
    }

    /// Robot J's pitch accumulated since its takeoff, rad.
    pub fn accumulated_pitch(&self) -> f64 {
        self.pitch.total()
    }

    /// Per-term reward sums of the current episode so far, `[Robot L, Robot J]`.
    pub fn episode_reward_terms(&self) -> &[RewardTerms; 2] {
        &self.term_sums
    }

    /// Whether Robot J's success is latched.
    pub fn success(&self) -> bool {
        self.success
    }

    /// Starts the next episode under `params`: draws the randomisation, the platform and the
    /// settling delay from `EpisodeRng::new(seed, env, episode)`, rebuilds the world, and
    /// returns `(o^L, o^J, s)`.
    pub fn reset(&mut self, params: &TaskParams) -> Result<ResetOutput, EnvError> {
        check_params(params)?;
        let mut rng = EpisodeRng::new(self.seed, self.env, self.episode);
        self.episode += 1;
        let smp = sample(&self.settings.randomization, &mut rng);
        let height = rng.uniform(params.target_height_min, params.target_height_max);
        let yaw = rng.uniform(params.target_yaw_min, params.target_yaw_max);
        let delay = rng.uniform(params.settling_delay_min, params.settling_delay_max);
        let (sy, cy) = crate::math::sin_cos(yaw);
        let d = self.settings.target_standoff;
        self.target = TargetObject {
            position: [d * cy, d * sy, 0.5 * height],
            size: [
                self.settings.platform_size[0],
                self.settings.platform_size[1],
                height,
            ],
        };
        self.target_yaw = yaw;
        let mut qj = if params.init_orientation > 0.0 {
            let s = params.init_orientation.min(1.0);
            let a = &self.agents[JUMPER];
            let prone = prone_stance();
            let posture: [f64; 12] =
                core::array::from_fn(|k| (1.0 - s) * a.stance[k] + s * prone[k]);
            standing_configuration(&a.model, &posture, 0.0, 0.0, self.board_top)?
        } else {
            self.q_jumper.clone()
        };
        qj[2] = qj[2].max(params.init_height);
        let scene = build_scene(
            [&self.agents[LAUNCHER], &self.agents[JUMPER]],
            &self.q_launcher,
            &qj,
            &smp,
            &self.target,
            yaw,
            params.gravity,
        );
        self.backend = (self.factory)(&scene)?;
        self.agents[LAUNCHER].reset(
            smp.launcher.kp_gain,
            smp.launcher.kd_gain,
            smp.launcher.actuator_lag,
        )?;
        self.agents[JUMPER].reset(
            smp.jumper.kp_gain,
            smp.jumper.kd_gain,
            smp.jumper.actuator_lag,
        )?;
        let substeps = self.settings.substeps;
        let dt = self.settings.dt;
        for (r, d) in [
            (LAUNCHER, smp.launcher.communication_delay),
            (JUMPER, smp.jumper.communication_delay),
        ] {
            let a = &mut self.agents[r];
            a.comm_steps = (libm::round(d.max(0.0) / dt) as u32).min(substeps);
            a.snapshot(self.backend.q(r), self.backend.v(r));
        }
        self.sample = smp;
        self.rng = rng;
        self.settle_steps = libm::round(delay / self.settings.policy_dt()) as u64;
        self.flip_torque = params.flip_torque;
        self.step_count = 0;
        self.judge_from = None;
        self.running = true;
        self.success = false;
        self.pitch.reset();
        self.metrics.reset();
        self.term_sums = [RewardTerms::default(); 2];
        let qj = self.backend.q(JUMPER);
        self.jumper_prev_quat = [qj[3], qj[4], qj[5], qj[6]];

        let g = params.gravity;
        self.gravity = g;
        let reference_at_reset =
            self.settings.reward.options.squat_reference == SquatReference::Reset;
        for r in [LAUNCHER, JUMPER] {
            let rd = read(&self.backend, r, &self.agents[r]);
            let a = &mut self.agents[r];
            a.initial_height = rd.position[2];
            a.initial_height_ready = reference_at_reset;
            a.qd_prev = rd.qd;
            a.command = if r == JUMPER {
                let z1 = self.target.top_height() + a.stand_height;
                let apex = rd.position[2].max(z1) + self.settings.apex_clearance;
                Command::ballistic(
                    &rd.position,
                    &self.target,
                    a.stand_height,
                    g,
                    Ballistic::Apex(apex),
                    rd.heading,
                )
                .unwrap_or(Command {
                    velocity_xy: [0.0; 2],
                    yaw: rd.heading,
                    height: z1,
                })
            } else {
                Command {
                    velocity_xy: [0.0; 2],
                    yaw: rd.heading,
                    height: rd.position[2],
                }
            };
        }
        self.observe();
        Ok((
            self.agents[LAUNCHER].obs,
            self.agents[JUMPER].obs,
            self.state,
        ))
    }

    /// Robot J's horizontal velocity command for its actual takeoff `j` (see
    /// [`EnvSettings::retarget_at_takeoff`]); unchanged when that takeoff cannot reach the
    /// landing height.
    fn retarget(&mut self, j: &Reading) {
        let g = self.gravity;
        let a = &mut self.agents[JUMPER];
        let (z0, vz) = (j.position[2], j.v_z);
        let z1 = self.target.top_height() + a.stand_height;
        let disc = vz * vz - 2.0 * g * (z1 - z0);
        if !(g > 0.0 && vz > 0.0 && disc >= 0.0) {
            return;
        }
        let t = (vz + crate::math::sqrt(disc)) / g;
        let v = [
            (self.target.position[0] - j.position[0]) / t,
            (self.target.position[1] - j.position[1]) / t,
        ];
        if t > 0.0 && v.iter().all(|x| x.is_finite()) {
            a.command.velocity_xy = v;
        }
    }

    /// Writes both observations and the critic state from the backend's state.
    fn observe(&mut self) {
        for r in [LAUNCHER, JUMPER] {
            let a = &mut self.agents[r];
            robot_observation(
                &a.obs_q,
                &a.obs_v,
                &a.map,
                &a.stance,
                &a.actions[0],
                &a.command,
                &self.target,
                &mut a.obs,
            );
        }
        let ql = self.backend.q(LAUNCHER);
        let qj = self.backend.q(JUMPER);
        central_state(
            &self.agents[LAUNCHER].obs,
            &self.agents[JUMPER].obs,
            &[ql[0], ql[1], ql[2]],
            &[qj[0], qj[1], qj[2]],
            &mut self.state,
        );
    }

    /// One policy step with actions `u^L`, `u^J` (canonical order). Errs, stepping nothing, on a
    /// non-finite action (naming the robot) or when no episode runs; a backend error leaves
    /// the episode unusable (reset it).
    pub fn step(
        &mut self,
        action_l: &[f32; ACTION_DIM],
        action_j: &[f32; ACTION_DIM],
    ) -> Result<StepOutput, EnvError> {
        for (robot, u) in [("launcher", action_l), ("jumper", action_j)] {
            if let Some(index) = u.iter().position(|x| !x.is_finite()) {
                return Err(EnvError::NonFiniteAction {
                    robot,
                    index,
                    value: u[index],
                });
            }
        }
        if !self.running {
            return Err(EnvError::NotRunning);
        }
        let settling = self.settling();
        let clip = self.settings.action_clip;
        for (r, u) in [(LAUNCHER, action_l), (JUMPER, action_j)] {
            let applied: [f64; 12] = core::array::from_fn(|s| {
                if settling {
                    0.0
                } else {
                    f64::from(u[s]).clamp(-clip, clip)
                }
            });
            self.agents[r].apply_action(&applied);
            self.agents[r].use_gains(settling);
            self.agents[r].base_force_max = 0.0;
        }

        // Pushes (and the flip assist on Robot J in flight), constant over the policy step.
        if push_due(&self.settings.randomization, self.step_count) {
            self.sample
                .resample_pushes(&self.settings.randomization, &mut self.rng);
        }
        for r in [LAUNCHER, JUMPER] {
            let smp = if r == LAUNCHER {
                &self.sample.launcher
            } else {
                &self.sample.jumper
            };
            let (force, mut torque) = smp.push_wrench();
            if r == JUMPER
                && self.flip_torque != 0.0
                && self.agents[r].phase.phase() == Phase::Flight
            {
                let q = self.backend.q(r);
                let rot = quaternion_xyzw_to_matrix([q[3], q[4], q[5], q[6]]);
                torque += rot.column(1) * self.flip_torque;
            }
            self.backend
                .set_base_wrench(r, &Force::new(force, torque))?;
        }

        let dt = self.settings.dt;
        let substeps = self.settings.substeps;
        for r in [LAUNCHER, JUMPER] {
            if self.agents[r].comm_steps == substeps {
                let (q, v) = (self.backend.q(r), self.backend.v(r));
                self.agents[r].snapshot(q, v);
            }
        }
        for i in 1..=substeps {
            for r in [LAUNCHER, JUMPER] {
                let a = &mut self.agents[r];
                a.lag.push(&a.target_model, &mut a.target_lagged)?;
                a.pd.target.copy_from_slice(&a.target_lagged);
                a.pd.torques(self.backend.q(r), self.backend.v(r), &mut a.tau);
                self.backend.set_joint_torques(r, &a.tau)?;
            }
            self.backend.step(dt)?;
            for r in [LAUNCHER, JUMPER] {
                let f = self.backend.contacts(r).base.norm();
                let a = &mut self.agents[r];
                a.base_force_max = a.base_force_max.max(f);
                if substeps - i == a.comm_steps {
                    a.snapshot(self.backend.q(r), self.backend.v(r));
                }
            }
        }
        self.step_count += 1;
        let policy_dt = self.settings.policy_dt();
        let time = self.step_count as f64 * policy_dt;

        let rd = [
            read(&self.backend, LAUNCHER, &self.agents[LAUNCHER]),
            read(&self.backend, JUMPER, &self.agents[JUMPER]),
        ];
        let mut events = [PhaseEvent::None; 2];
        for r in [LAUNCHER, JUMPER] {
            if settling {
                self.agents[r].phase.hold(rd[r].feet_contact);
            } else {
                events[r] = self.agents[r].phase.update(rd[r].feet_contact);
            }
        }
        // The squat's settled reference: the first controlled step with Robot J on Robot L.
        if !settling
            && !self.agents[JUMPER].initial_height_ready
            && self.agents[JUMPER].phase.is_armed()
        {
            for r in [LAUNCHER, JUMPER] {
                self.agents[r].initial_height = rd[r].position[2];
                self.agents[r].initial_height_ready = true;
            }
        }
        let j = &rd[JUMPER];
        // Accumulated pitch of Robot J, counted from its takeoff.
        if events[JUMPER] == PhaseEvent::Takeoff {
            self.pitch.reset();
            if self.settings.retarget_at_takeoff {
                self.retarget(j);
            }
        }
        let prev_quat = self.jumper_prev_quat;
        self.pitch.add_rotation(prev_quat, j.quat);
        self.jumper_prev_quat = j.quat;

        let touchdown = events[JUMPER] == PhaseEvent::Touchdown;
        let target_xy = [self.target.position[0], self.target.position[1]];
        // A hop that came back down on the board is not the jump: re-arm. The board force
        // tells a touchdown on the board (it carries only Robot J), but not alone — a
        // tumbling launcher's board can touch the platform or the ground while Robot J lands
        // on the platform: Robot J's base must also be over the board.
        let ql = self.backend.q(LAUNCHER);
        let over_board = {
            let (dx, dy) = (j.position[0] - ql[0], j.position[1] - ql[1]);
            dx * dx + dy * dy < self.board_reach * self.board_reach
        };
        let on_board = touchdown
            && !self.success
            && self.settings.success.rearm_on_board
            && over_board
            && self.backend.contacts(LAUNCHER).board.norm() > CONTACT_FORCE_THRESHOLD;
        if on_board {
            self.agents[JUMPER].phase.rearm();
        }
        if touchdown && !on_board && !self.success {
            self.judge_from = Some(self.step_count);
        }
        // The touchdown is judged at its first contact, or on every step of the touchdown
        // window that follows it (success on the first step that meets the criterion).
        let judging = self.judge_from.is_some();
        let window_over = self.judge_from.is_some_and(|t0| {
            self.settings.success.judge_at == TouchdownJudge::FirstContact
                || (self.step_count - t0) as f64 * policy_dt >= self.settings.success.judge_window
        });
        let success_now = judging && !self.success && {
            let td = touchdown_success(
                &j.position,
                j.gravity[2],
                &target_xy,
                self.target.top_height(),
                &self.settings.success,
            );
            if self.settings.success.require_flip {
                let yaw = wrap_angle(j.heading - self.agents[JUMPER].command.yaw);
                flip_success(
                    td,
                    self.pitch.total(),
                    j.rpy[0],
                    yaw,
                    &self.settings.success,
                )
            } else {
                td
            }
        };
        if window_over || success_now {
            self.judge_from = None;
        }
        self.success |= success_now;
        let took_off = self.agents[JUMPER].phase.phase() != Phase::Initial;
        let term = termination(
            self.agents[LAUNCHER].base_force_max,
            self.agents[JUMPER].base_force_max,
            j.position[2],
            took_off,
            time,
            &self.settings.success,
        );

        let mut terms = [RewardTerms::default(); 2];
        let mut rewards = [0.0; 2];
        for r in [LAUNCHER, JUMPER] {
            let feet_z = self.agents[r].feet_z(self.backend.q(r))?;
            let a = &self.agents[r];
            let d = &rd[r];
            let qdd: [f64; 12] = core::array::from_fn(|s| (d.qd[s] - a.qd_prev[s]) / policy_dt);
            let ctx = StepContext {
                roll: d.rpy[0],
                pitch: d.rpy[1],
                yaw: wrap_angle(d.heading - a.command.yaw),
                projected_gravity: d.gravity,
                q: d.q,
                qd: d.qd,
                qdd,
                tau: d.tau,
                q_target: a.q_target,
                q_default: a.stance,
                action: a.actions[0],
                action_prev: a.actions[1],
                action_prev2: a.actions[2],
                feet_force: d.feet_force,
                calf_force: d.calf_force,
                thigh_force: d.thigh_force,
                base_force: a.base_force_max,
                phase: a.phase.phase(),
                base_height: d.position[2],
                height_command: a.command.height,
                success_height: self
                    .settings
                    .success
                    .success_height(self.target.top_height()),
                initial_height: a.initial_height,
                initial_height_ready: a.initial_height_ready,
                v_xy: d.v_xy,
                v_xy_command: a.command.velocity_xy,
                yaw_rate: d.yaw_rate,
                yaw_rate_command: 0.0,
                feet_z,
                success: self.success,
                success_now,
                jumper_height: j.position[2],
                launcher_height: rd[LAUNCHER].position[2],
                jumper_pitch: j.rpy[1],
                jumper_phase: self.agents[JUMPER].phase.phase(),
                jumper_v_xy: j.v_xy,
                jumper_v_xy_command: self.agents[JUMPER].command.velocity_xy,
                base_force_exceeded: term.base_contact,
                jumper_fallen: term.jumper_fallen,
            };
            let w = if r == LAUNCHER {
                &self.settings.reward.launcher
            } else {
                &self.settings.reward.jumper
            };
            let rw = &self.settings.reward;
            rewards[r] = compute(&ctx, w, &rw.alpha, &rw.options, &mut terms[r]);
            for (sum, v) in self.term_sums[r].values.iter_mut().zip(terms[r].values) {
                *sum += v;
            }
        }
        for r in [LAUNCHER, JUMPER] {
            self.agents[r].qd_prev = rd[r].qd;
        }

        let terminated = term.terminated();
        let truncated = term.truncated();
        let done = terminated || truncated;
        let limit = self.settings.success.base_force_limit;
        let ending = done.then(|| {
            if self.agents[LAUNCHER].base_force_max > limit {
                Ending::LauncherBaseContact
            } else if self.agents[JUMPER].base_force_max > limit {
                Ending::JumperBaseContact
            } else if term.jumper_fallen {
                Ending::JumperFallen
            } else {
                Ending::TimeOut
            }
        });
        let (dir_y, dir_x) = crate::math::sin_cos(self.target_yaw);
        self.metrics.step(&StepInput {
            jumper_height: j.position[2],
            launcher_height: rd[LAUNCHER].position[2],
            jumper_xy: [j.position[0], j.position[1]],
            target_xy,
            success: self.success,
            // A re-armed hop on the board is not the touchdown ε_xy is measured at.
            touchdown: touchdown && !on_board,
            launch_dir: [dir_x, dir_y],
            jumper_took_off: took_off,
            ending,
            jumper_came_down: done
                && !over_board
                && (term.jumper_fallen || self.agents[JUMPER].base_force_max > limit),
            launcher: JointState {
                tau: &rd[LAUNCHER].tau,
                qd: &rd[LAUNCHER].qd,
            },
            jumper: JointState {
                tau: &j.tau,
                qd: &j.qd,
            },
            dt: policy_dt,
        })?;

        if done {
            self.running = false;
        }
        self.observe();
        Ok(StepOutput {
            obs_l: self.agents[LAUNCHER].obs,
            obs_j: self.agents[JUMPER].obs,
            state: self.state,
            reward_l: rewards[LAUNCHER],
            reward_j: rewards[JUMPER],
            terms_l: terms[LAUNCHER],
            terms_j: terms[JUMPER],
            terminated,
            truncated,
            success: self.success,
            metrics: done.then(|| self.metrics.finish()),
            episode_terms: done.then_some(self.term_sums),
        })
    }
}

/// The largest horizontal distance of a corner of the `board` box from the base it is fixed to
/// (0 without a board box: then no touchdown counts as on the board).
fn board_reach(model: &Model) -> f64 {
    use crate::model::Shape;
    model
        .geometries
        .iter()
        .filter(|g| g.link == "board")
        .filter_map(|g| match g.shape {
            Shape::Box { half_extents } => Some((g, half_extents)),
            _ => None,
        })
        .map(|(g, h)| {
            let mut far: f64 = 0.0;
            for sx in [-1.0, 1.0] {
                for sy in [-1.0, 1.0] {
                    for sz in [-1.0, 1.0] {
                        let c = g.placement.rotation * Vec3::new(sx * h[0], sy * h[1], sz * h[2])
                            + g.placement.translation;
                        far = far.max(crate::math::sqrt(c.x * c.x + c.y * c.y));
                    }
                }
            }
            far
        })
        .fold(0.0, f64::max)
}

/// Finite task parameters with ordered ranges, positive gravity and platform height.
fn check_params(p: &TaskParams) -> Result<(), CoreError> {
    let finite = [
        p.gravity,
        p.target_yaw_max,
        p.target_yaw_min,
        p.target_height_min,
        p.target_height_max,
        p.init_height,
        p.init_orientation,
        p.settling_delay_min,
        p.settling_delay_max,
        p.flip_torque,
    ]
    .iter()
    .all(|x| x.is_finite());
    if !finite {
        return Err(invalid("task params", "every parameter must be finite"));
    }
    if p.gravity <= 0.0 {
        return Err(invalid("task params.gravity", "must be > 0"));
    }
    if !(p.target_height_min > 0.0 && p.target_height_min <= p.target_height_max) {
        return Err(invalid(
            "task params.target_height",
            "need 0 < target_height_min ≤ target_height_max",
        ));
    }
    if !(p.target_yaw_min >= 0.0 && p.target_yaw_min <= p.target_yaw_max) {
        return Err(invalid(
            "task params.target_yaw",
            "need 0 ≤ target_yaw_min ≤ target_yaw_max",
        ));
    }
    if !(p.settling_delay_min >= 0.0 && p.settling_delay_min <= p.settling_delay_max) {
        return Err(invalid(
            "task params.settling_delay",
            "need 0 ≤ settling_delay_min ≤ settling_delay_max",
        ));
    }
    Ok(())
}

/// The episode's world: ground, Robot L at `q_launcher`, Robot J at `q_jumper` moved by the
/// stack offset and yaw, the platform box, gravity `(0, 0, −g)`.
fn build_scene(
    agents: [&Agent; 2],
    q_launcher: &[f64],
    q_jumper: &[f64],
    smp: &EpisodeSample,
    target: &TargetObject,
    target_yaw: f64,
    g: f64,
) -> Scene {
    let mut qj = q_jumper.to_vec();
    qj[0] = q_launcher[0] + smp.stack_offset_xy[0];
    qj[1] = q_launcher[1] + smp.stack_offset_xy[1];
    let (s, c) = crate::math::sin_cos(0.5 * smp.stack_yaw);
    qj[3] = 0.0;
    qj[4] = 0.0;
    qj[5] = s;
    qj[6] = c;
    let mut scene = Scene::with_ground();
    scene.gravity = Vec3::new(0.0, 0.0, -g);
    scene.add_robot(
        "launcher",
        agents[LAUNCHER].model.clone(),
        q_launcher.to_vec(),
    );
    scene.add_robot("jumper", agents[JUMPER].model.clone(), qj);
    scene.robots[LAUNCHER].params = smp.dynamics_params(crate::randomization::Robot::Launcher);
    scene.robots[JUMPER].params = smp.dynamics_params(crate::randomization::Robot::Jumper);
    let root: String = agents[LAUNCHER].model.bodies[1].name.clone();
    scene.robot_pairs.push(RobotPair {
        a: JUMPER,
        b: LAUNCHER,
        b_links: vec!["board".to_string(), root],
    });
    scene.add_box(
        "target",
        Vec3::from(target.size),
        Se3::new(
            rpy_to_matrix([0.0, 0.0, target_yaw]),
            Vec3::from(target.position),
        ),
    );
    scene
}
