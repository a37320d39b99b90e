//! Domain randomisation (paper Table "Domain Randomization Parameters").
//!
//! Inputs ⇒ outputs: [`RandomizationSettings`] + an [`EpisodeRng`] seeded from
//! `(seed, env index, episode index)` ⇒ one [`EpisodeSample`] per episode, holding each robot's
//! dynamics ([`EpisodeSample::dynamics_params`] for the backend), PD gain multipliers, actuator
//! lag, communication delay and push wrench, plus the stack's relative pose offset.
//! [`ActionDelay`] turns a lag or delay in seconds into a whole number of substeps.
//!
//! Every row of the table is a uniform [`Range`] that can be switched off; a disabled row yields
//! its nominal value: friction static 0.8 / dynamic 0.7 (the ranges' midpoints, as
//! [`Friction::default`]), gains 1, everything else 0.
//!
//! Decisions:
//! - **Units** are SI: the table's milliseconds are stored in seconds (`[0, 0.010]` s lag,
//!   `[0, 0.005]` s delay).
//! - **Per-axis rows** (push force, push torque, CoM offset, stack xy offset) draw each axis
//!   independently from the same range.
//! - **Friction ordering**: static and dynamic coefficients are drawn independently and the
//!   dynamic one is then clamped to the static one, `μ_d ← min(μ_d, μ_s)`, so `μ_d ≤ μ_s`
//!   always holds (the ranges overlap on [0.6, 0.9]). With the paper's ranges the clamp binds
//!   in 28 % of episodes (P(μ_d > μ_s) = 0.045 / 0.16); the static coefficient's distribution is untouched.
//! - **Pushes** are an external wrench on the base (world frame, force at the base origin, as
//!   [`crate::backend::PhysicsBackend::set_base_wrench`] takes it). By default
//!   ([`RandomizationSettings::push_interval_steps`] = 0) one wrench is drawn per episode and
//!   held constant; with `k > 0` the caller redraws it every `k` policy steps
//!   ([`push_due`], [`EpisodeSample::resample_pushes`]) from the same episode stream, so the
//!   sequence stays reproducible.
//! - **Sampling order** is fixed (launcher, then jumper, then the stack; inside a robot the
//!   field order of [`RobotSample`]), and a disabled row still consumes its draws, so switching
//!   one row off never changes the values drawn for the others.

use alloc::format;

use rand_core::RngCore;
use rand_pcg::Pcg64Mcg;

use crate::backend::{DynamicsParams, Friction};
use crate::error::{CoreError, Result};
use crate::spatial::Vec3;

/// Nominal static friction coefficient of a disabled row (midpoint of [0.6, 1.0]).
pub const NOMINAL_STATIC_FRICTION: f64 = 0.8;
/// Nominal dynamic friction coefficient of a disabled row (midpoint of [0.5, 0.9]).
pub const NOMINAL_DYNAMIC_FRICTION: f64 = 0.7;

/// The two robots of the stack.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Robot {
    /// Robot L, the lower robot that launches (Js01 / Aliengo in the paper).
    Launcher,
    /// Robot J, the upper robot that jumps (Go2 / Go1 in the paper).
    Jumper,
}

/// One row of the table: a uniform distribution on `[min, max]`, or — when `enabled` is false —
/// the row's nominal value.
///
/// In a settings file a range is given whole (`min` and `max`); `enabled` may be left out and
/// defaults to `true`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Range {
    /// Lower bound, in the row's unit.
    pub min: f64,
    /// Upper bound, in the row's unit (≥ `min`; `min == max` is a constant).
    pub max: f64,
    /// Whether the row is randomised; a disabled row yields its nominal value.
    #[cfg_attr(feature = "serde", serde(default = "enabled_default"))]
    pub enabled: bool,
}

#[cfg(feature = "serde")]
fn enabled_default() -> bool {
    true
}

impl Range {
    /// An enabled uniform range.
    pub const fn new(min: f64, max: f64) -> Self {
        Range {
            min,
            max,
            enabled: true,
        }
    }

    /// The same bounds, switched off.
    pub const fn disabled(self) -> Self {
        Range {
            enabled: false,
            ..self
        }
    }

    /// One draw: uniform on `[min, max)` when enabled, else `nominal`. Always consumes one
    /// draw of `rng`, enabled or not.
    pub fn sample(&self, rng: &mut EpisodeRng, nominal: f64) -> f64 {
        let x = rng.uniform(self.min, self.max);
        if self.enabled {
            x
        } else {
            nominal
        }
    }

    /// Three independent draws (per-axis rows).
    pub fn sample3(&self, rng: &mut EpisodeRng, nominal: f64) -> [f64; 3] {
        let x = self.sample(rng, nominal);
        let y = self.sample(rng, nominal);
        let z = self.sample(rng, nominal);
        [x, y, z]
    }

    /// Mean of the distribution (the nominal value when disabled).
    pub fn mean(&self, nominal: f64) -> f64 {
        if self.enabled {
            0.5 * (self.min + self.max)
        } else {
            nominal
        }
    }

    /// Checks finite bounds, `min ≤ max`, and `min ≥ lower` when given. `key` names the row in
    /// the error (`"randomization.static_friction"`).
    pub fn validate(&self, key: &str, lower: Option<f64>) -> Result<()> {
        if !(self.min.is_finite() && self.max.is_finite()) {
            return Err(CoreError::invalid(
                key,
                format!("bounds must be finite, got [{}, {}]", self.min, self.max),
            ));
        }
        if self.min > self.max {
            return Err(CoreError::invalid(
                key,
                format!("min {} > max {}", self.min, self.max),
            ));
        }
        if let Some(lo) = lower {
            if self.min < lo {
                return Err(CoreError::invalid(
                    key,
                    format!("min must be ≥ {lo}, got {}", self.min),
                ));
            }
        }
        Ok(())
    }
}

/// The paper's domain randomisation, one [`Range`] per table row. `Default` is the table.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct RandomizationSettings {
    /// Static friction coefficient of each robot's surfaces, dimensionless. Default [0.6, 1.0];
    /// nominal 0.8.
    pub static_friction: Range,
    /// Dynamic (sliding) friction coefficient, dimensionless, clamped to the static one.
    /// Default [0.5, 0.9]; nominal 0.7.
    pub dynamic_friction: Range,
    /// Push force on the base, N, each world axis. Default [−5, 5]; nominal 0.
    pub push_force: Range,
    /// Push torque on the base, N·m, each world axis. Default [−0.5, 0.5]; nominal 0.
    pub push_torque: Range,
    /// When pushes change, policy steps: 0 (default) holds one wrench for the whole episode;
    /// `k > 0` redraws it every `k` policy steps (see [`push_due`]).
    pub push_interval_steps: u32,
    /// Actuator time lag on joint targets, s. Default [0, 0.010]; nominal 0.
    pub actuator_lag: Range,
    /// Offset of the base's centre of mass, m, each base-frame axis. Default [−0.02, 0.02];
    /// nominal 0.
    pub com_offset: Range,
    /// Motor stiffness gain, a multiplier of every Kp, dimensionless. Default [0.9, 1.1];
    /// nominal 1.
    pub kp_gain: Range,
    /// Motor damping gain, a multiplier of every Kd, dimensionless. Default [0.9, 1.1];
    /// nominal 1.
    pub kd_gain: Range,
    /// Mass added to Robot J's base, kg (negative removes). Default [−2, 2]; nominal 0.
    pub added_mass_jumper: Range,
    /// Mass added to Robot L's base, kg. Default [−1, 1]; nominal 0.
    pub added_mass_launcher: Range,
    /// Communication delay of each robot's observations, s, drawn per robot. Default
    /// [0, 0.005]; nominal 0.
    pub communication_delay: Range,
    /// Offset of Robot J's initial position on Robot L, m, each of x and y. Default
    /// [−0.02, 0.02]; nominal 0.
    pub relative_position_offset: Range,
    /// Offset of Robot J's initial yaw relative to Robot L, rad. Default [−0.08, 0.08];
    /// nominal 0.
    pub relative_yaw_offset: Range,
}

impl Default for RandomizationSettings {
    fn default() -> Self {
        RandomizationSettings {
            static_friction: Range::new(0.6, 1.0),
            dynamic_friction: Range::new(0.5, 0.9),
            push_force: Range::new(-5.0, 5.0),
            push_torque: Range::new(-0.5, 0.5),
            push_interval_steps: 0,
            actuator_lag: Range::new(0.0, 0.010),
            com_offset: Range::new(-0.02, 0.02),
            kp_gain: Range::new(0.9, 1.1),
            kd_gain: Range::new(0.9, 1.1),
            added_mass_jumper: Range::new(-2.0, 2.0),
            added_mass_launcher: Range::new(-1.0, 1.0),
            communication_delay: Range::new(0.0, 0.005),
            relative_position_offset: Range::new(-0.02, 0.02),
            relative_yaw_offset: Range::new(-0.08, 0.08),
        }
    }
}

impl RandomizationSettings {
    /// The paper's ranges with every row switched off: every sample is nominal.
    pub fn disabled() -> Self {
        let mut s = RandomizationSettings::default();
        for r in s.ranges_mut() {
            r.enabled = false;
        }
        s
    }

    fn ranges_mut(&mut self) -> [&mut Range; 13] {
        [
            &mut self.static_friction,
            &mut self.dynamic_friction,
            &mut self.push_force,
            &mut self.push_torque,
            &mut self.actuator_lag,
            &mut self.com_offset,
            &mut self.kp_gain,
            &mut self.kd_gain,
            &mut self.added_mass_jumper,
            &mut self.added_mass_launcher,
            &mut self.communication_delay,
            &mut self.relative_position_offset,
            &mut self.relative_yaw_offset,
        ]
    }

    /// Checks every row, enabled or not: finite bounds, `min ≤ max`; friction, lag, delay and
    /// gains `≥ 0`. The error names the row, e.g. `randomization.static_friction`.
    pub fn validate(&self) -> Result<()> {
        let rows: [(&str, &Range, Option<f64>); 13] = [
            ("static_friction", &self.static_friction, Some(0.0)),
            ("dynamic_friction", &self.dynamic_friction, Some(0.0)),
            ("push_force", &self.push_force, None),
            ("push_torque", &self.push_torque, None),
            ("actuator_lag", &self.actuator_lag, Some(0.0)),
            ("com_offset", &self.com_offset, None),
            ("kp_gain", &self.kp_gain, Some(0.0)),
            ("kd_gain", &self.kd_gain, Some(0.0)),
            ("added_mass_jumper", &self.added_mass_jumper, None),
            ("added_mass_launcher", &self.added_mass_launcher, None),
            ("communication_delay", &self.communication_delay, Some(0.0)),
            (
                "relative_position_offset",
                &self.relative_position_offset,
                None,
            ),
            ("relative_yaw_offset", &self.relative_yaw_offset, None),
        ];
        for (name, range, lower) in rows {
            range.validate(&format!("randomization.{name}"), lower)?;
        }
        Ok(())
    }
}

/// The randomised quantities of one robot for one episode.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RobotSample {
    /// Static friction coefficient, dimensionless.
    pub static_friction: f64,
    /// Dynamic friction coefficient, dimensionless, ≤ `static_friction`.
    pub dynamic_friction: f64,
    /// Mass added to the base at its centre of mass, kg.
    pub added_base_mass: f64,
    /// Offset of the base's centre of mass, base frame, m.
    pub com_offset: [f64; 3],
    /// Multiplier of every joint's Kp, dimensionless.
    pub kp_gain: f64,
    /// Multiplier of every joint's Kd, dimensionless.
    pub kd_gain: f64,
    /// Actuator time lag on joint targets, s (see [`ActionDelay`]).
    pub actuator_lag: f64,
    /// Delay of this robot's observations, s (whole substeps, see `task::env`).
    pub communication_delay: f64,
    /// Push force on the base, world frame, N.
    pub push_force: [f64; 3],
    /// Push torque on the base, world frame, N·m.
    pub push_torque: [f64; 3],
}

impl RobotSample {
    /// The nominal (un-randomised) robot.
    pub fn nominal() -> Self {
        RobotSample {
            static_friction: NOMINAL_STATIC_FRICTION,
            dynamic_friction: NOMINAL_DYNAMIC_FRICTION,
            added_base_mass: 0.0,
            com_offset: [0.0; 3],
            kp_gain: 1.0,
            kd_gain: 1.0,
            actuator_lag: 0.0,
            communication_delay: 0.0,
            push_force: [0.0; 3],
            push_torque: [0.0; 3],
        }
    }

    /// The friction coefficients as the backend takes them.
    pub fn friction(&self) -> Friction {
        Friction {
            static_mu: self.static_friction,
            dynamic_mu: self.dynamic_friction,
        }
    }

    /// The per-episode dynamics as the backend takes them.
    pub fn dynamics_params(&self) -> DynamicsParams {
        DynamicsParams {
            friction: self.friction(),
            added_base_mass: self.added_base_mass,
            com_offset: Vec3::from(self.com_offset),
        }
    }

    /// The push wrench as `(force N, torque N·m)`, world frame.
    pub fn push_wrench(&self) -> (Vec3, Vec3) {
        (Vec3::from(self.push_force), Vec3::from(self.push_torque))
    }

    fn draw(s: &RandomizationSettings, added_mass: &Range, rng: &mut EpisodeRng) -> Self {
        let static_friction = s.static_friction.sample(rng, NOMINAL_STATIC_FRICTION);
        let dynamic_friction = s
            .dynamic_friction
            .sample(rng, NOMINAL_DYNAMIC_FRICTION)
            .min(static_friction);
        RobotSample {
            static_friction,
            dynamic_friction,
            added_base_mass: added_mass.sample(rng, 0.0),
            com_offset: s.com_offset.sample3(rng, 0.0),
            kp_gain: s.kp_gain.sample(rng, 1.0),
            kd_gain: s.kd_gain.sample(rng, 1.0),
            actuator_lag: s.actuator_lag.sample(rng, 0.0),
            communication_delay: s.communication_delay.sample(rng, 0.0),
            push_force: s.push_force.sample3(rng, 0.0),
            push_torque: s.push_torque.sample3(rng, 0.0),
        }
    }
}

/// Everything randomised for one episode.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct EpisodeSample {
    /// Robot L.
    pub launcher: RobotSample,
    /// Robot J.
    pub jumper: RobotSample,
    /// Offset of Robot J's initial base position on Robot L, launcher base frame x and y, m.
    pub stack_offset_xy: [f64; 2],
    /// Offset of Robot J's initial yaw relative to Robot L, rad.
    pub stack_yaw: f64,
}

impl EpisodeSample {
    /// The nominal episode (every row disabled).
    pub fn nominal() -> Self {
        EpisodeSample {
            launcher: RobotSample::nominal(),
            jumper: RobotSample::nominal(),
            stack_offset_xy: [0.0; 2],
            stack_yaw: 0.0,
        }
    }

    /// One robot's sample.
    pub fn robot(&self, robot: Robot) -> &RobotSample {
        match robot {
            Robot::Launcher => &self.launcher,
            Robot::Jumper => &self.jumper,
        }
    }

    /// One robot's per-episode dynamics for [`crate::backend::PhysicsBackend`].
    pub fn dynamics_params(&self, robot: Robot) -> DynamicsParams {
        self.robot(robot).dynamics_params()
    }

    /// Redraws both robots' push wrenches (launcher force, torque, then jumper force, torque)
    /// for a push interval of `k > 0` steps; see [`push_due`].
    pub fn resample_pushes(&mut self, settings: &RandomizationSettings, rng: &mut EpisodeRng) {
        for r in [&mut self.launcher, &mut self.jumper] {
            r.push_force = settings.push_force.sample3(rng, 0.0);
            r.push_torque = settings.push_torque.sample3(rng, 0.0);
        }
    }
}

/// Whether the push wrench is redrawn before policy step `step` (0-based within the episode):
/// never for an interval of 0, else at every positive multiple of the interval (step 0 uses
/// the wrench drawn by [`sample`]).
pub fn push_due(settings: &RandomizationSettings, step: u64) -> bool {
    let k = u64::from(settings.push_interval_steps);
    k > 0 && step > 0 && step.is_multiple_of(k)
}

/// Draws one episode: launcher, then jumper, then the stack offset (x, y) and yaw. The settings
/// are assumed valid ([`RandomizationSettings::validate`]).
pub fn sample(settings: &RandomizationSettings, rng: &mut EpisodeRng) -> EpisodeSample {
    let launcher = RobotSample::draw(settings, &settings.added_mass_launcher, rng);
    let jumper = RobotSample::draw(settings, &settings.added_mass_jumper, rng);
    let x = settings.relative_position_offset.sample(rng, 0.0);
    let y = settings.relative_position_offset.sample(rng, 0.0);
    let stack_yaw = settings.relative_yaw_offset.sample(rng, 0.0);
    EpisodeSample {
        launcher,
        jumper,
        stack_offset_xy: [x, y],
        stack_yaw,
    }
}

/// SplitMix64's increment (2⁶⁴/φ).
const SPLITMIX_GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// SplitMix64's output function (Steele, Lea & Flood 2014; Stafford's "Mix13").
#[inline]
pub fn splitmix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The random stream of one episode of one environment: PCG64 MCG (`Mcg128Xsl64`).
///
/// Seeding, exactly: with `m(x) = splitmix64(x + γ)` (γ = 0x9E3779B97F4A7C15, wrapping add),
/// `k = m(m(m(seed) ^ env) ^ episode)`, then the 128-bit state is
/// `m(k) << 64 | m(k + γ)` (forced odd by PCG). The stream depends on nothing but the three
/// numbers, so each environment's episodes are the same at any thread count or env ordering,
/// and the nested mixing keeps `(env, episode)` pairs apart (no `env + episode` aliasing).
#[derive(Clone, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct EpisodeRng {
    pcg: Pcg64Mcg,
}

impl EpisodeRng {
    /// The stream of episode `episode` of environment `env` under run seed `seed`.
    pub fn new(seed: u64, env: u64, episode: u64) -> Self {
        let m = |x: u64| splitmix64(x.wrapping_add(SPLITMIX_GAMMA));
        let k = m(m(m(seed) ^ env) ^ episode);
        let hi = m(k);
        let lo = m(k.wrapping_add(SPLITMIX_GAMMA));
        EpisodeRng {
            pcg: Pcg64Mcg::new((u128::from(hi) << 64) | u128::from(lo)),
        }
    }

    /// A uniform draw on `[0, 1)` with 53 random bits.
    #[inline]
    pub fn next_f64(&mut self) -> f64 {
        (self.pcg.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform draw on `[min, max)` (exactly `min` when `min == max`).
    #[inline]
    pub fn uniform(&mut self, min: f64, max: f64) -> f64 {
        let u = self.next_f64();
        // min + u (max − min) can round up to max for u close to 1; keep the draw in range.
        let x = min + u * (max - min);
        if x > max {
            max
        } else {
            x
        }
    }
}

impl RngCore for EpisodeRng {
    fn next_u32(&mut self) -> u32 {
        self.pcg.next_u32()
    }

    fn next_u64(&mut self) -> u64 {
        self.pcg.next_u64()
    }

    fn fill_bytes(&mut self, dst: &mut [u8]) {
        self.pcg.fill_bytes(dst)
    }
}

/// A fixed delay line of `width` values, one slot per substep, preallocated for a largest
/// delay: actuator lag on joint targets, communication delay on observations.
///
/// A delay of `d` seconds at substep `dt` becomes `n = round(d / dt)` substeps, rounded to the
/// nearest integer with ties away from zero (5 ms lag at 5 ms → 1; 7.4 ms → 1; 7.5 ms → 2);
/// [`ActionDelay::push`] at substep `t` returns the value pushed at `t − n` (`n = 0` passes
/// through), and the value given to [`ActionDelay::reset`] until `n` values have been pushed.
/// No call after [`ActionDelay::new`] allocates.
#[derive(Clone, Debug, PartialEq)]
pub struct ActionDelay {
    /// `slots × width` values, slot-major; slot `head` is written next.
    buf: alloc::vec::Vec<f64>,
    width: usize,
    slots: usize,
    head: usize,
    delay_steps: usize,
    dt: f64,
}

impl ActionDelay {
    /// A delay line of `width` values for delays up to `max_delay` seconds at substep `dt`
    /// seconds, holding zeros, with no delay set.
    pub fn new(width: usize, max_delay: f64, dt: f64) -> Result<Self> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(CoreError::invalid(
                "delay dt",
                format!("substep must be finite and > 0, got {dt}"),
            ));
        }
        let max_steps = Self::steps_for(max_delay, dt)?;
        let slots = max_steps + 1;
        Ok(ActionDelay {
            buf: alloc::vec![0.0; slots * width],
            width,
            slots,
            head: 0,
            delay_steps: 0,
            dt,
        })
    }

    /// `round(delay / dt)` substeps (nearest, ties away from zero); `delay` must be finite and
    /// ≥ 0.
    pub fn steps_for(delay: f64, dt: f64) -> Result<usize> {
        if !(delay.is_finite() && delay >= 0.0) {
            return Err(CoreError::invalid(
                "delay",
                format!("must be finite and ≥ 0 s, got {delay}"),
            ));
        }
        Ok(libm::round(delay / dt) as usize)
    }

    /// Number of values per slot.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Largest delay this line holds, substeps.
    pub fn max_delay_steps(&self) -> usize {
        self.slots - 1
    }

    /// Current delay, substeps.
    pub fn delay_steps(&self) -> usize {
        self.delay_steps
    }

    /// The substep this line was built for, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Capacity of the internal buffer (constant after [`ActionDelay::new`]).
    pub fn capacity(&self) -> usize {
        self.buf.capacity()
    }

    /// Sets the delay in seconds (rounded as in [`ActionDelay::steps_for`]); returns it in
    /// substeps. Errs if it exceeds [`ActionDelay::max_delay_steps`]. Call [`Self::reset`] after
    /// (an episode start), or the new delay reads older history.
    pub fn set_delay(&mut self, delay: f64) -> Result<usize> {
        let n = Self::steps_for(delay, self.dt)?;
        self.set_delay_steps(n)?;
        Ok(n)
    }

    /// Sets the delay in substeps. Errs if it exceeds [`ActionDelay::max_delay_steps`].
    pub fn set_delay_steps(&mut self, n: usize) -> Result<()> {
        if n >= self.slots {
            return Err(CoreError::invalid(
                "delay",
                format!("{n} substeps exceed the preallocated {}", self.slots - 1),
            ));
        }
        self.delay_steps = n;
        Ok(())
    }

    /// Fills the whole history with `value` (length [`Self::width`]): what `push` returns
    /// until the line has filled.
    pub fn reset(&mut self, value: &[f64]) -> Result<()> {
        crate::error::check_len("delay reset value", self.width, value.len())?;
        for slot in self.buf.chunks_exact_mut(self.width.max(1)) {
            slot.copy_from_slice(value);
        }
        self.head = 0;
        Ok(())
    }

    /// Records this substep's `input` and writes the value from [`Self::delay_steps`] substeps
    /// ago into `out` (both length [`Self::width`]).
    pub fn push(&mut self, input: &[f64], out: &mut [f64]) -> Result<()> {
        crate::error::check_len("delay input", self.width, input.len())?;
        crate::error::check_len("delay output", self.width, out.len())?;
        let w = self.width;
        self.buf[self.head * w..(self.head + 1) * w].copy_from_slice(input);
        let read = (self.head + self.slots - self.delay_steps) % self.slots;
        out.copy_from_slice(&self.buf[read * w..(read + 1) * w]);
        self.head = (self.head + 1) % self.slots;
        Ok(())
    }
}
