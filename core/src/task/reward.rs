//! The per-step reward of one robot (paper §III-B, Table "reward_function"):
//! `r = α_task r_task + α_regu r_regu + α_coop r_coop`.
//!
//! `StepContext (one robot, this step) ⇒ RewardTerms (each term weighted), r`. Every quantity is
//! SI and canonical-order (FL, FR, RL, RR × hip, thigh, calf). The weights are per robot
//! ([`RewardWeights::launcher`], [`RewardWeights::jumper`]); a "−" in the table is weight 0.
//! The cooperation terms read the shared quantities (Robot J's height, pitch, the shared
//! success and termination flags), so they are identical for both robots when both contexts
//! are filled from the same step.
//!
//! Choices where the table is ambiguous are documented on each term in [`Term`].

use core::f64::consts::{FRAC_PI_4, PI};
use core::ops::Range;

use crate::task::phase::{Phase, CONTACT_FORCE_THRESHOLD};
use crate::task::tolerance::{tolerance, Sigmoid};

/// Number of reward terms.
pub const N_TERMS: usize = 32;

/// The reward terms, in [`RewardTerms::NAMES`] order. Each doc gives the table's equation and
/// any choice made.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(usize)]
pub enum Term {
    /// `1(|φ_roll| > π/12)`.
    Roll,
    /// `1(|φ_yaw| > π/12)`, `φ_yaw` = the yaw *error* to the yaw target, wrapped to (−π, π].
    Yaw,
    /// `‖q̈‖²`.
    JointAcc,
    /// `‖q̇‖²`.
    JointVel,
    /// `‖τ‖²` (actuator torques, after clipping).
    JointTorque,
    /// `‖q − q_target‖²`, `q_target` the PD target `q̃ + β u` the step ran with.
    JointTracking,
    /// `‖u_t − 2u_{t−1} + u_{t−2}‖²`.
    ActionSmoothness,
    /// `‖u_t − u_{t−1}‖²`.
    ActionRate,
    /// `‖q_hip − q̃_hip‖²`, summed over the four legs.
    HipDeviation,
    /// `‖q_thigh − q̃_thigh‖²`, summed over the four legs.
    ThighDeviation,
    /// `‖q_calf − q̃_calf‖²`, summed over the four legs.
    CalfDeviation,
    /// `1(C_calf > 1)`: the norm of the summed contact force on *this robot's* calves
    /// (`ContactReport::calves`), N — contact with anything (ground, the other robot).
    CalfContact,
    /// `1(C_thigh > 1)`: as [`Term::CalfContact`] for this robot's thighs.
    ThighContact,
    /// `1(C_base > 1)`: as [`Term::CalfContact`] for this robot's trunk
    /// (`ContactReport::base`, the launcher's board excluded: Robot J stands on it by design).
    BaseContact,
    /// `‖g_xy‖²`, `g` the projected gravity (table's `q_xy`). Robot L only.
    Upright,
    /// `‖g_xy‖² · 1(success)`, success latched after Robot J's successful touchdown. Robot J
    /// only.
    UprightAfterSuccess,
    /// `f_tol(h_base − h*_base, [0, ∞], 0.2, 0.2) · 1(flight)`.
    HeightTracking,
    /// `f_tol(‖v_xy − v*_xy‖, [−∞, 0.2], 0.5, 0.2) · 1(flight)`: the tolerance is taken on the
    /// *norm* of the world-frame velocity error (a signed vector error has no order; the bound
    /// `[−∞, 0.2]` reads as "within 0.2 m/s"; [`RewardOptions::vel_xy_band`] sets the 0.2).
    VelXyTracking,
    /// `f_tol(|ω_yaw − ω*_yaw|, [−∞, 0.1], 0.2, 0.2) · 1(flight)`: on the *absolute* error,
    /// for the same reason (a signed error would reward turning the wrong way at any rate).
    YawRateTracking,
    /// `‖p_z^feet + 0.15‖² · 1(flight)`: `p_z^feet` the four feet's z *relative to the base*
    /// (base frame), m, so the term pulls the feet to 0.15 m below the base — retracted (the
    /// standing foot is ~0.3 m below). Summed over the four feet.
    FeetRetraction,
    /// `1(C_feet) · 1(initial ∨ landing)`: `1(C_feet)` = *all four* feet in contact
    /// (`‖f‖ > 1 N` each), matching the paper's phase definitions ("all four legs in contact").
    FeetContact,
    /// `f_tol(h_base − h_initial, [−∞, 0], 0.1, 0.5) · 1(initial)`. `h_initial` is the base
    /// height at reset ([`SquatReference::Reset`], the table read literally) or, by default,
    /// once the stack has settled ([`SquatReference::Settled`]: the first policy step after the
    /// settling delay with Robot J resting on Robot L); until then the term pays nothing.
    Squat,
    /// `1(C_FL ≠ C_FR ∨ C_RL ≠ C_RR)`, on the contact booleans (`‖f‖ > 1 N`), in every phase.
    AsymmetricContact,
    /// `1(landing) · 1(success)` (success latched).
    PostLanding,
    /// `f_tol(h_base − h_success, [0, ∞], 0.2, 0.1) · 1(landing)`, `h_success` the success
    /// height (the platform's top + `height_margin`). Not in the paper's table (weight 0 there):
    /// the success asks Robot J to rise above `h_success` within the judging window after its
    /// touchdown, and nothing else pays for standing up from a crouched landing — this gives
    /// that step of the task a gradient (the long tail is ~0 for a landing on the ground).
    LandingHeight,
    /// `f_tol(h^J − h^L, [0.6, ∞], 0.3, 0.2)`, base heights. The text says "during aerial
    /// phases", the table has no phase indicator: by default it is paid once Robot J has left
    /// its Initial phase ([`RewardOptions::height_difference_after_takeoff`]), else every step.
    HeightDifference,
    /// `1(θ_pitch^J < −d ∨ θ_pitch^J > π/4)`, Robot J's Euler pitch (positive nose-down),
    /// `d` = [`RewardOptions::pitch_deadband`] (0 in the table; Go1's own rest pose sits ~1.5°
    /// nose-up, which the literal reading penalises on every step).
    JumperPitch,
    /// `1(success)`: by default the latched flag, paid on every step from Robot J's successful
    /// touchdown on, as the table's two other `1(success)` terms read it
    /// ([`RewardOptions::success_latched`]); else a one-shot bonus on the step of the
    /// touchdown ([`StepContext::success_now`]).
    Success,
    /// `1(‖f_base‖ > 1500)`: either robot's trunk contact force (the termination check,
    /// [`StepContext::base_force_exceeded`]).
    Termination,
    /// `1(h^J_base < 0.4)`: the fallen-jumper termination flag ([`StepContext::jumper_fallen`],
    /// after takeoff; Robot J starts on Robot L's back, above 0.4 m, so it is the same test).
    JumperFall,
    /// `f_tol(‖v^J_xy − v*^J_xy‖, [−∞, b], 0.5, 0.2) · 1(flight^J)`: Robot J's
    /// [`Term::VelXyTracking`] read as a cooperation term, so that it can pay Robot L. Not in
    /// the paper's table (weight 0 there and, by default, here): Robot L's own task terms pay
    /// only in *its* flight, so nothing but the success pays the launcher for the throw's
    /// horizontal speed, and a replay of the default's short landings shows Robot J leaving the
    /// board 0.3–0.4 m/s slower than its command (Robot J's horizontal speed in its flight is
    /// the throw's: its legs move its base, not its centre of mass).
    JumperVelXyTracking,
    /// `(1/M) Σᵢ |τᵢ q̇ᵢ| · 1(landing^J)`, W: this robot's mean absolute joint power (the
    /// integrand of `E_power`) once Robot J's touchdown has been judged (its Landing phase).
    /// Not in the paper's table (weight 0 there and, by default, here): the paper's `E_power`
    /// averages over 10 s episodes, most of them after the landing, and nothing in the table
    /// asks either robot to go still once the jump is done.
    LandedPower,
}

/// Which of `α_regu`, `α_task`, `α_coop` scales a term.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// Regularisation.
    Regu,
    /// Task.
    Task,
    /// Cooperation.
    Coop,
}

/// The terms of each group, as index ranges into [`RewardTerms::values`].
pub const REGU_TERMS: Range<usize> = 0..16;
/// Task terms.
pub const TASK_TERMS: Range<usize> = 16..25;
/// Cooperation terms.
pub const COOP_TERMS: Range<usize> = 25..N_TERMS;

impl Term {
    /// The group of term index `i`.
    pub fn group_of(i: usize) -> Group {
        if REGU_TERMS.contains(&i) {
            Group::Regu
        } else if TASK_TERMS.contains(&i) {
            Group::Task
        } else {
            Group::Coop
        }
    }
}

/// Which robot a weight column is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Robot {
    /// Robot L, the launcher (Js01/Aliengo).
    Launcher,
    /// Robot J, the jumper (Go1/Go2).
    Jumper,
}

/// One robot's weights, one per term (the table's column for that robot; "−" = 0).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[allow(missing_docs)]
pub struct RewardWeights {
    pub roll: f64,
    pub yaw: f64,
    pub joint_acc: f64,
    pub joint_vel: f64,
    pub joint_torque: f64,
    pub joint_tracking: f64,
    pub action_smoothness: f64,
    pub action_rate: f64,
    pub hip_deviation: f64,
    pub thigh_deviation: f64,
    pub calf_deviation: f64,
    pub calf_contact: f64,
    pub thigh_contact: f64,
    pub base_contact: f64,
    pub upright: f64,
    pub upright_after_success: f64,
    pub height_tracking: f64,
    pub vel_xy_tracking: f64,
    pub yaw_rate_tracking: f64,
    pub feet_retraction: f64,
    pub feet_contact: f64,
    pub squat: f64,
    pub asymmetric_contact: f64,
    pub post_landing: f64,
    /// Not in the paper's table; absent from a file, 0 (files written before it existed).
    #[cfg_attr(feature = "serde", serde(default))]
    pub landing_height: f64,
    pub height_difference: f64,
    pub jumper_pitch: f64,
    pub success: f64,
    pub termination: f64,
    pub jumper_fall: f64,
    /// Not in the paper's table; absent from a file, 0.
    #[cfg_attr(feature = "serde", serde(default))]
    pub jumper_vel_xy_tracking: f64,
    /// Not in the paper's table; absent from a file, 0.
    #[cfg_attr(feature = "serde", serde(default))]
    pub landed_power: f64,
}

impl RewardWeights {
    /// The table's column for `robot`.
    pub fn for_robot(robot: Robot) -> Self {
        let launcher = robot == Robot::Launcher;
        Self {
            roll: -6.0,
            yaw: -6.0,
            joint_acc: -2.5e-7,
            joint_vel: -1.0e-4,
            joint_torque: if launcher { -2.5e-6 } else { -2.5e-5 },
            joint_tracking: -0.5,
            action_smoothness: -0.1,
            action_rate: -0.1,
            hip_deviation: -0.5,
            thigh_deviation: -0.2,
            calf_deviation: -0.2,
            calf_contact: -0.8,
            thigh_contact: -0.8,
            base_contact: -0.8,
            upright: if launcher { -5.0 } else { 0.0 },
            upright_after_success: if launcher { 0.0 } else { -2.0 },
            height_tracking: 8.0,
            vel_xy_tracking: 10.0,
            yaw_rate_tracking: 2.0,
            feet_retraction: -2.0,
            feet_contact: 3.0,
            squat: 2.0,
            asymmetric_contact: -0.1,
            post_landing: 2.0,
            landing_height: 0.0,
            height_difference: 6.0,
            jumper_pitch: -2.0,
            success: 40.0,
            termination: -2.0,
            jumper_fall: -2.0,
            jumper_vel_xy_tracking: 0.0,
            landed_power: 0.0,
        }
    }

    /// Robot L's column.
    pub fn launcher() -> Self {
        Self::for_robot(Robot::Launcher)
    }

    /// Robot J's column.
    pub fn jumper() -> Self {
        Self::for_robot(Robot::Jumper)
    }

    /// The weights in [`RewardTerms::NAMES`] order.
    pub fn to_array(&self) -> [f64; N_TERMS] {
        [
            self.roll,
            self.yaw,
            self.joint_acc,
            self.joint_vel,
            self.joint_torque,
            self.joint_tracking,
            self.action_smoothness,
            self.action_rate,
            self.hip_deviation,
            self.thigh_deviation,
            self.calf_deviation,
            self.calf_contact,
            self.thigh_contact,
            self.base_contact,
            self.upright,
            self.upright_after_success,
            self.height_tracking,
            self.vel_xy_tracking,
            self.yaw_rate_tracking,
            self.feet_retraction,
            self.feet_contact,
            self.squat,
            self.asymmetric_contact,
            self.post_landing,
            self.landing_height,
            self.height_difference,
            self.jumper_pitch,
            self.success,
            self.termination,
            self.jumper_fall,
            self.jumper_vel_xy_tracking,
            self.landed_power,
        ]
    }
}

/// The group coefficients of eq. reward_total (all 1 in the paper).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct Alpha {
    /// `α_task`, default 1.
    pub task: f64,
    /// `α_regu`, default 1.
    pub regu: f64,
    /// `α_coop`, default 1.
    pub coop: f64,
}

impl Default for Alpha {
    fn default() -> Self {
        Self {
            task: 1.0,
            regu: 1.0,
            coop: 1.0,
        }
    }
}

impl Alpha {
    fn of(&self, g: Group) -> f64 {
        match g {
            Group::Regu => self.regu,
            Group::Task => self.task,
            Group::Coop => self.coop,
        }
    }
}

/// The table's band of `vel_xy_tracking`, `[−∞, 0.2]` m/s.
pub const VEL_XY_BAND_TABLE: f64 = 0.2;

/// Where `h_initial` of the squat term is taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum SquatReference {
    /// At reset — before Robot J, dropped from the initialization gap, has landed, so any
    /// pose on the board counts as a squat (the table read literally).
    Reset,
    /// On the first policy step after the settling delay on which Robot J has touched Robot L
    /// (both robots' references are taken then); the term pays nothing before.
    #[default]
    Settled,
}

/// How the table's ambiguous terms are read. `Default` is cojump's reading, chosen so that
/// standing still is not the best policy ([`RewardOptions::paper`] is the literal one; the
/// `paper-literal` preset uses it).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct RewardOptions {
    /// Where the squat's `h_initial` is taken. Default [`SquatReference::Settled`].
    pub squat_reference: SquatReference,
    /// Dead-band of the jumper-pitch penalty below 0, rad: `θ < −deadband` is penalised.
    /// Default 0.05 (2.9°, above Go1's rest pitch on the board); the table: 0.
    pub pitch_deadband: f64,
    /// Pay `height_difference` only while Robot J is out of its Initial phase (the text's
    /// "during aerial phases"). Default true; the table: false (every step).
    pub height_difference_after_takeoff: bool,
    /// Pay `success` on every step while the success is latched (default true), not once.
    pub success_latched: bool,
    /// The band of `vel_xy_tracking`, m/s: the velocity error within which it pays in full
    /// (the table's `[−∞, 0.2]`; its 0.5 m/s margin stays). Default 0.2, the table's. At 0.2 a
    /// take-off 0.3 m/s slow still earns 86 % of the term, so a landing 0.2–0.3 m short
    /// costs little of it; a narrower band makes the aim's gradient steeper where the
    /// 0.4 m success radius is decided.
    pub vel_xy_band: f64,
}

impl Default for RewardOptions {
    fn default() -> Self {
        Self {
            squat_reference: SquatReference::Settled,
            pitch_deadband: 0.05,
            height_difference_after_takeoff: true,
            success_latched: true,
            vel_xy_band: VEL_XY_BAND_TABLE,
        }
    }
}

impl RewardOptions {
    /// The table read literally: squat from the reset height, no pitch dead-band,
    /// `height_difference` on every step, a one-shot success bonus.
    pub fn paper() -> Self {
        Self {
            squat_reference: SquatReference::Reset,
            pitch_deadband: 0.0,
            height_difference_after_takeoff: false,
            success_latched: false,
            vel_xy_band: VEL_XY_BAND_TABLE,
        }
    }

    /// Finite, non-negative dead-band and velocity band.
    pub fn validate(&self) -> Result<(), crate::error::CoreError> {
        if !(self.pitch_deadband.is_finite() && self.pitch_deadband >= 0.0) {
            return Err(crate::error::CoreError::invalid(
                "env.reward.options.pitch_deadband",
                "must be finite and ≥ 0",
            ));
        }
        if !(self.vel_xy_band.is_finite() && self.vel_xy_band >= 0.0) {
            return Err(crate::error::CoreError::invalid(
                "env.reward.options.vel_xy_band",
                "must be finite and ≥ 0",
            ));
        }
        Ok(())
    }
}

/// The whole reward configuration: both weight columns, the α's and the reading of the
/// ambiguous terms. `Default` is cojump's learning default ([`RewardSettings::paper`] is the
/// table read literally).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct RewardSettings {
    /// Robot L's weights (a column is given whole in a file).
    pub launcher: RewardWeights,
    /// Robot J's weights.
    pub jumper: RewardWeights,
    /// Group coefficients.
    pub alpha: Alpha,
    /// How the ambiguous terms are read.
    pub options: RewardOptions,
}

impl Default for RewardSettings {
    /// cojump's default: the table's weights but aiming paid over height (`vel_xy_tracking`
    /// 30, `height_tracking` 4: the success test asks for 0.4 m of landing precision but only
    /// clears a height, and the table's 10 / 8 taught a purely vertical lift), the
    /// regularisation scaled by `α_regu` 0.3 (at exploration noise σ ≈ 1 the action-rate and
    /// smoothness terms alone cost ~10 per step, twice what standing earns) and
    /// [`RewardOptions::default`].
    fn default() -> Self {
        let aim = |mut w: RewardWeights| {
            w.vel_xy_tracking = 30.0;
            w.height_tracking = 4.0;
            w
        };
        Self {
            launcher: aim(RewardWeights::launcher()),
            jumper: aim(RewardWeights::jumper()),
            alpha: Alpha {
                regu: 0.3,
                ..Alpha::default()
            },
            options: RewardOptions::default(),
        }
    }
}

impl RewardSettings {
    /// The paper's table read literally: its weights, all α = 1, [`RewardOptions::paper`].
    pub fn paper() -> Self {
        Self {
            launcher: RewardWeights::launcher(),
            jumper: RewardWeights::jumper(),
            alpha: Alpha::default(),
            options: RewardOptions::paper(),
        }
    }
}

/// Everything one robot's reward needs at one step. Angles in rad, forces are norms in N,
/// heights world z in m, joint arrays canonical.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepContext {
    /// Euler roll of the base, rad.
    pub roll: f64,
    /// Euler pitch of the base, rad.
    pub pitch: f64,
    /// Yaw error to the yaw target, wrapped to (−π, π], rad.
    pub yaw: f64,
    /// Projected gravity (base frame, unit).
    pub projected_gravity: [f64; 3],
    /// Joint angles, rad.
    pub q: [f64; 12],
    /// Joint velocities, rad/s.
    pub qd: [f64; 12],
    /// Joint accelerations (finite difference of `qd` over the policy step), rad/s².
    pub qdd: [f64; 12],
    /// Joint torques, N·m.
    pub tau: [f64; 12],
    /// PD targets `q̃ + β u_t`, rad.
    pub q_target: [f64; 12],
    /// Default pose `q̃`, rad.
    pub q_default: [f64; 12],
    /// Action `u_t`.
    pub action: [f64; 12],
    /// `u_{t−1}`.
    pub action_prev: [f64; 12],
    /// `u_{t−2}`.
    pub action_prev2: [f64; 12],
    /// Contact force norm on each foot (FL, FR, RL, RR), N.
    pub feet_force: [f64; 4],
    /// Contact force norm on all calves together, N.
    pub calf_force: f64,
    /// Contact force norm on all thighs together, N.
    pub thigh_force: f64,
    /// Contact force norm on the trunk (board excluded), N.
    pub base_force: f64,
    /// This robot's phase.
    pub phase: Phase,
    /// This robot's base height, m.
    pub base_height: f64,
    /// Reference base height `h*_base` (the command's), m.
    pub height_command: f64,
    /// The success height: the target platform's top + the success's `height_margin`, m.
    pub success_height: f64,
    /// The squat's reference height `h_initial`, m (see [`Term::Squat`]).
    pub initial_height: f64,
    /// Whether `initial_height` has been taken (the squat pays nothing before).
    pub initial_height_ready: bool,
    /// Base horizontal velocity, world, m/s.
    pub v_xy: [f64; 2],
    /// Commanded horizontal velocity, world, m/s.
    pub v_xy_command: [f64; 2],
    /// Base yaw rate (world z), rad/s.
    pub yaw_rate: f64,
    /// Commanded yaw rate, rad/s.
    pub yaw_rate_command: f64,
    /// Feet z relative to the base, base frame, m.
    pub feet_z: [f64; 4],
    /// Robot J's touchdown was a success (latched for the rest of the episode).
    pub success: bool,
    /// This is the step of Robot J's successful touchdown.
    pub success_now: bool,
    /// Robot J's base height, m.
    pub jumper_height: f64,
    /// Robot L's base height, m.
    pub launcher_height: f64,
    /// Robot J's Euler pitch, rad.
    pub jumper_pitch: f64,
    /// Robot J's phase (the shared `height_difference` and `jumper_vel_xy_tracking` terms read
    /// it).
    pub jumper_phase: Phase,
    /// Robot J's base horizontal velocity, world, m/s.
    pub jumper_v_xy: [f64; 2],
    /// Robot J's commanded horizontal velocity, world, m/s.
    pub jumper_v_xy_command: [f64; 2],
    /// Either robot's trunk contact force exceeded the termination limit.
    pub base_force_exceeded: bool,
    /// Robot J fell (termination check).
    pub jumper_fallen: bool,
}

/// Each term's value this step, weighted: `α_group · w · raw`, so that the sum of `values` is
/// the reward and per-term episode sums can be logged.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RewardTerms {
    /// Weighted values, [`RewardTerms::NAMES`] order.
    pub values: [f64; N_TERMS],
}

impl RewardTerms {
    /// Term names, for logs (`Term as usize` indexes them).
    pub const NAMES: [&'static str; N_TERMS] = [
        "roll",
        "yaw",
        "joint_acc",
        "joint_vel",
        "joint_torque",
        "joint_tracking",
        "action_smoothness",
        "action_rate",
        "hip_deviation",
        "thigh_deviation",
        "calf_deviation",
        "calf_contact",
        "thigh_contact",
        "base_contact",
        "upright",
        "upright_after_success",
        "height_tracking",
        "vel_xy_tracking",
        "yaw_rate_tracking",
        "feet_retraction",
        "feet_contact",
        "squat",
        "asymmetric_contact",
        "post_landing",
        "landing_height",
        "height_difference",
        "jumper_pitch",
        "success",
        "termination",
        "jumper_fall",
        "jumper_vel_xy_tracking",
        "landed_power",
    ];

    /// The weighted value of `term`.
    pub fn get(&self, term: Term) -> f64 {
        self.values[term as usize]
    }

    /// Sum of a group's weighted terms.
    pub fn group_sum(&self, g: Group) -> f64 {
        let r = match g {
            Group::Regu => REGU_TERMS,
            Group::Task => TASK_TERMS,
            Group::Coop => COOP_TERMS,
        };
        self.values[r].iter().sum()
    }

    /// The reward: the sum of every weighted term.
    pub fn total(&self) -> f64 {
        self.values.iter().sum()
    }
}

fn ind(b: bool) -> f64 {
    if b {
        1.0
    } else {
        0.0
    }
}

fn sq_norm(a: &[f64]) -> f64 {
    a.iter().map(|x| x * x).sum()
}

/// `Σ_legs (q − q̃)²` of joint role `part` (0 hip, 1 thigh, 2 calf).
fn part_deviation(q: &[f64; 12], q0: &[f64; 12], part: usize) -> f64 {
    (0..4)
        .map(|leg| {
            let d = q[3 * leg + part] - q0[3 * leg + part];
            d * d
        })
        .sum()
}

/// The long-tail `f_tol`; the arguments are the table's constants or options that
/// [`RewardOptions::validate`] has checked, always valid (NaN would only flag a bug, and the step
/// counts NaN rewards as warnings).
fn ftol(x: f64, lower: f64, upper: f64, margin: f64, value: f64) -> f64 {
    tolerance(x, lower, upper, margin, value, Sigmoid::LongTail).unwrap_or(f64::NAN)
}

/// The raw (unweighted) value of every term under the reading `opt`, [`RewardTerms::NAMES`]
/// order.
pub fn raw_terms(ctx: &StepContext, opt: &RewardOptions) -> [f64; N_TERMS] {
    let c = ctx;
    let hd_active = !opt.height_difference_after_takeoff || c.jumper_phase != Phase::Initial;
    let success_paid = if opt.success_latched {
        c.success
    } else {
        c.success_now
    };
    let angle = PI / 12.0;
    let flight = ind(c.phase == Phase::Flight);
    let initial = c.phase == Phase::Initial;
    let landing = c.phase == Phase::Landing;
    let contact: [bool; 4] = core::array::from_fn(|i| c.feet_force[i] > CONTACT_FORCE_THRESHOLD);
    let mut d2 = [0.0; 12];
    let mut d1 = [0.0; 12];
    let mut track = [0.0; 12];
    for s in 0..12 {
        d2[s] = c.action[s] - 2.0 * c.action_prev[s] + c.action_prev2[s];
        d1[s] = c.action[s] - c.action_prev[s];
        track[s] = c.q[s] - c.q_target[s];
    }
    let g_xy = c.projected_gravity[0] * c.projected_gravity[0]
        + c.projected_gravity[1] * c.projected_gravity[1];
    // One law for `vel_xy_tracking` and its cooperation twin `jumper_vel_xy_tracking`.
    let vel_xy_score = |v: [f64; 2], command: [f64; 2]| {
        let d = [v[0] - command[0], v[1] - command[1]];
        let norm = crate::math::sqrt(d[0] * d[0] + d[1] * d[1]);
        ftol(norm, f64::NEG_INFINITY, opt.vel_xy_band, 0.5, 0.2)
    };
    let feet_retract: f64 = c.feet_z.iter().map(|z| (z + 0.15) * (z + 0.15)).sum();
    let inf = f64::INFINITY;
    [
        ind(libm::fabs(c.roll) > angle),
        ind(libm::fabs(c.yaw) > angle),
        sq_norm(&c.qdd),
        sq_norm(&c.qd),
        sq_norm(&c.tau),
        sq_norm(&track),
        sq_norm(&d2),
        sq_norm(&d1),
        part_deviation(&c.q, &c.q_default, 0),
        part_deviation(&c.q, &c.q_default, 1),
        part_deviation(&c.q, &c.q_default, 2),
        ind(c.calf_force > CONTACT_FORCE_THRESHOLD),
        ind(c.thigh_force > CONTACT_FORCE_THRESHOLD),
        ind(c.base_force > CONTACT_FORCE_THRESHOLD),
        g_xy,
        g_xy * ind(c.success),
        ftol(c.base_height - c.height_command, 0.0, inf, 0.2, 0.2) * flight,
        vel_xy_score(c.v_xy, c.v_xy_command) * flight,
        ftol(
            libm::fabs(c.yaw_rate - c.yaw_rate_command),
            -inf,
            0.1,
            0.2,
            0.2,
        ) * flight,
        feet_retract * flight,
        ind(contact.iter().all(|&x| x) && (initial || landing)),
        if initial && c.initial_height_ready {
            ftol(c.base_height - c.initial_height, -inf, 0.0, 0.1, 0.5)
        } else {
            0.0
        },
        ind(contact[0] != contact[1] || contact[2] != contact[3]),
        ind(landing && c.success),
        ftol(c.base_height - c.success_height, 0.0, inf, 0.2, 0.1) * ind(landing),
        ftol(c.jumper_height - c.launcher_height, 0.6, inf, 0.3, 0.2) * ind(hd_active),
        ind(c.jumper_pitch < -opt.pitch_deadband || c.jumper_pitch > FRAC_PI_4),
        ind(success_paid),
        ind(c.base_force_exceeded),
        ind(c.jumper_fallen),
        vel_xy_score(c.jumper_v_xy, c.jumper_v_xy_command) * ind(c.jumper_phase == Phase::Flight),
        crate::task::metrics::mean_abs_power(&c.tau, &c.qd) * ind(c.jumper_phase == Phase::Landing),
    ]
}

/// One robot's reward: fills `out` with every weighted term (`α_group · w · raw`) and returns
/// their sum `α_task r_task + α_regu r_regu + α_coop r_coop`. Allocation-free.
pub fn compute(
    ctx: &StepContext,
    weights: &RewardWeights,
    alpha: &Alpha,
    options: &RewardOptions,
    out: &mut RewardTerms,
) -> f64 {
    let raw = raw_terms(ctx, options);
    let w = weights.to_array();
    for i in 0..N_TERMS {
        // A zero weight switches a term off even where its raw value is not finite.
        out.values[i] = if w[i] == 0.0 {
            0.0
        } else {
            alpha.of(Term::group_of(i)) * w[i] * raw[i]
        };
    }
    out.total()
}
