//! Success and termination of a Co-jump episode (paper §III-C, eqs. success, touch_down,
//! success_flip, orientation).
//!
//! `jumper state at touchdown ⇒ success`; `both robots' state ⇒ termination`. Success is judged
//! on Robot J only, from its touchdown event ([`crate::task::phase::PhaseEvent::Touchdown`]):
//! at that step, or over a window after it ([`TouchdownJudge`]); the caller latches the result
//! for the rest of the episode.

use core::f64::consts::{FRAC_PI_6, PI};

use crate::error::{CoreError, Result};
use crate::spatial::log_quaternion_xyzw;

/// Thresholds of success and termination. `Default` = the paper's values.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct SuccessSettings {
    /// Robot J's base must be higher than the target's top by more than this at touchdown, m.
    /// The paper's `h^J_z > 1.0` is for the 0.8 m platform; `h_success = top + 0.2` generalises
    /// it to every curriculum height. Default 0.2.
    pub height_margin: f64,
    /// Largest horizontal distance of Robot J's base from the target centre at touchdown, m
    /// (strict). Default 0.4.
    pub xy_tolerance: f64,
    /// Judge success by the flip criterion ([`flip_success`]: the touchdown success *and* a
    /// full front flip) instead of the touchdown alone. Default false (the flip preset sets it).
    pub require_flip: bool,
    /// Flip: the accumulated pitch must exceed this, rad. Default 3π/2.
    pub flip_pitch: f64,
    /// Flip: `|roll|` and `|yaw|` at touchdown must stay below this, rad. Default π/6.
    pub flip_orientation: f64,
    /// A robot's base contact force above this terminates the episode, N. Default 1500.
    pub base_force_limit: f64,
    /// Robot J's base below this height after its takeoff terminates the episode, m.
    /// Default 0.4.
    pub fallen_height: f64,
    /// Episode length, s (time-out, a truncation). Not in the paper. Default 4: the settling
    /// delay (≤ 1.6 s), the jump (≈ 1 s) and ≥ 1.4 s of post-landing stabilisation, which
    /// the fall termination and the post-landing terms still judge; the `paper-literal`
    /// preset keeps 10 s. Shorter episodes spend the samples on attempts.
    pub episode_length: f64,
    /// A touchdown of Robot J back on Robot L's board that is not a success re-arms its
    /// phase machine (Initial again; the next takeoff is a new jump, judged again). Default
    /// true; false is one jump per episode (a hop ends the attempt).
    pub rearm_on_board: bool,
    /// When Robot J's touchdown is judged. Default [`TouchdownJudge::Window`].
    pub judge_at: TouchdownJudge,
    /// With [`TouchdownJudge::Window`]: the window's length after the first contact, s.
    /// Default 1.0.
    pub judge_window: f64,
}

/// When the touchdown success is judged.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum TouchdownJudge {
    /// At the first foot contact after the flight only: a jumper whose legs are still
    /// tucked, or that lands on two feet first, has its base below `top + height_margin` at
    /// that instant and fails although it lands on the platform.
    FirstContact,
    /// On each step of the touchdown window — the first contact and `judge_window` after
    /// it — the success is the first step that meets the criterion (the impact absorbed, the
    /// legs extended, still near the target).
    #[default]
    Window,
}

impl Default for SuccessSettings {
    fn default() -> Self {
        Self {
            height_margin: 0.2,
            xy_tolerance: 0.4,
            require_flip: false,
            flip_pitch: 1.5 * PI,
            flip_orientation: FRAC_PI_6,
            base_force_limit: 1500.0,
            fallen_height: 0.4,
            episode_length: 4.0,
            rearm_on_board: true,
            judge_at: TouchdownJudge::Window,
            judge_window: 1.0,
        }
    }
}

impl SuccessSettings {
    /// Every threshold finite and positive (the height margin may be 0 or negative).
    pub fn validate(&self) -> Result<()> {
        let checks = [
            ("height_margin", self.height_margin.is_finite()),
            ("xy_tolerance", self.xy_tolerance > 0.0),
            (
                "flip_pitch",
                self.flip_pitch > 0.0 && self.flip_pitch.is_finite(),
            ),
            ("flip_orientation", self.flip_orientation > 0.0),
            ("base_force_limit", self.base_force_limit > 0.0),
            ("fallen_height", self.fallen_height.is_finite()),
            (
                "episode_length",
                self.episode_length > 0.0 && self.episode_length.is_finite(),
            ),
            (
                "judge_window",
                self.judge_window >= 0.0 && self.judge_window.is_finite(),
            ),
        ];
        for (name, ok) in checks {
            if !ok {
                return Err(CoreError::InvalidModel {
                    element: alloc::format!("success.{name}"),
                    reason: alloc::string::String::from("must be finite (and positive)"),
                });
            }
        }
        Ok(())
    }

    /// Base height Robot J must exceed to succeed on a platform with top at `target_height`, m.
    pub fn success_height(&self, target_height: f64) -> f64 {
        target_height + self.height_margin
    }
}

/// `1(td)`: Robot J's base height `h > target_height + margin`, `|p_xy − p_target,xy| < 0.4`
/// and projected gravity `g_z < 0` (upright half-space). `base_position` and `target_xy`
/// world, m; `target_height` the platform's top, m.
pub fn touchdown_success(
    base_position: &[f64; 3],
    projected_gravity_z: f64,
    target_xy: &[f64; 2],
    target_height: f64,
    settings: &SuccessSettings,
) -> bool {
    let dx = base_position[0] - target_xy[0];
    let dy = base_position[1] - target_xy[1];
    base_position[2] > settings.success_height(target_height)
        && crate::math::sqrt(dx * dx + dy * dy) < settings.xy_tolerance
        && projected_gravity_z < 0.0
}

/// `1(success_flip) = 1(td) · 1(φ_acu_pitch > 3π/2) · 1(|roll| < π/6) · 1(|yaw| < π/6)`;
/// `touchdown` is [`touchdown_success`], `roll`, `yaw` at touchdown (yaw relative to the yaw
/// target), rad.
pub fn flip_success(
    touchdown: bool,
    accumulated_pitch: f64,
    roll: f64,
    yaw: f64,
    settings: &SuccessSettings,
) -> bool {
    touchdown
        && accumulated_pitch > settings.flip_pitch
        && libm::fabs(roll) < settings.flip_orientation
        && libm::fabs(yaw) < settings.flip_orientation
}

/// The accumulated pitch `φ_acu_pitch`: the integral of the base-frame pitch rate `ω_y`
/// (positive nose-down, i.e. a front flip). Integrating the rate unwraps the angle — Euler
/// pitch saturates at ±π/2 and cannot count a full turn. Two equivalent feeds:
/// [`PitchAccumulator::add_rate`] (`ω_y · dt`, forward Euler) or
/// [`PitchAccumulator::add_rotation`] (the y component of the rotation vector of the relative
/// rotation `q_prev⁻¹ ⊗ q_now`, exact for any rotation below π per step).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PitchAccumulator {
    total: f64,
}

impl PitchAccumulator {
    /// Zero.
    pub fn new() -> Self {
        Self::default()
    }
    /// Back to zero (episode reset, or takeoff to count the flight only).
    pub fn reset(&mut self) {
        self.total = 0.0;
    }
    /// The accumulated pitch, rad.
    pub fn total(&self) -> f64 {
        self.total
    }
    /// Adds `omega_y · dt` (base-frame pitch rate, rad/s; step, s).
    pub fn add_rate(&mut self, omega_y: f64, dt: f64) {
        self.total += omega_y * dt;
    }
    /// Adds the body-frame pitch of the rotation from `q_prev` to `q_now` (unit quaternions
    /// `(x, y, z, w)` of the base).
    pub fn add_rotation(&mut self, q_prev: [f64; 4], q_now: [f64; 4]) {
        // q_prev⁻¹ ⊗ q_now: the rotation in the previous base frame.
        let [ax, ay, az, aw] = [-q_prev[0], -q_prev[1], -q_prev[2], q_prev[3]];
        let [bx, by, bz, bw] = q_now;
        let rel = [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ];
        self.total += log_quaternion_xyzw(rel).y;
    }
}

/// Why an episode ends this step. `terminated` and `truncated` stay distinct (a time-out
/// bootstraps with γV, not as a death).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Termination {
    /// Either robot's base contact force exceeded the limit.
    pub base_contact: bool,
    /// Robot J's base fell below the fallen height after its takeoff.
    pub jumper_fallen: bool,
    /// The episode length was reached.
    pub time_out: bool,
}

impl Termination {
    /// A failure ending (base contact or fall).
    pub fn terminated(&self) -> bool {
        self.base_contact || self.jumper_fallen
    }
    /// A time-out ending only.
    pub fn truncated(&self) -> bool {
        self.time_out && !self.terminated()
    }
}

/// The termination checks. `base_force_l`, `base_force_j`: norm of each robot's *trunk*
/// contact force, N (`ContactReport::base`; the launcher's board is not its base — Robot J
/// rests and pushes on it). `jumper_height`: Robot J's base z, m; `jumper_took_off`: its
/// phase left Initial. `time`: episode time, s.
pub fn termination(
    base_force_l: f64,
    base_force_j: f64,
    jumper_height: f64,
    jumper_took_off: bool,
    time: f64,
    settings: &SuccessSettings,
) -> Termination {
    Termination {
        base_contact: base_force_l > settings.base_force_limit
            || base_force_j > settings.base_force_limit,
        jumper_fallen: jumper_took_off && jumper_height < settings.fallen_height,
        time_out: time >= settings.episode_length,
    }
}
