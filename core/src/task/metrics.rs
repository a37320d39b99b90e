//! The paper's evaluation metrics (§"Evaluation Metrics", Table "Quantitative comparison").
//!
//! Inputs ⇒ outputs: per-step [`StepInput`]s ⇒ [`EpisodeAccumulator`] ⇒ one [`EpisodeMetrics`]
//! per episode ⇒ [`Aggregate::from_episodes`] (mean ± std over episodes, one seed) ⇒
//! [`Aggregate::over_seeds`] (mean ± std of the per-seed means; the paper uses 10 seeds) ⇒
//! [`Aggregate::table_row`].
//!
//! Definitions (all heights are world-frame base-origin z, m; time averages weight each step
//! by its `dt`):
//! - **Success** `E_success`: true when the task's success flag was raised at any step of the
//!   episode (the task raises it once the composite criterion — clearance, landing precision,
//!   upright — holds). Rates are over *all* episodes.
//! - **Relative height** `E_h_diff = h_J − h_L`: the paper calls it instantaneous, so both are
//!   reported: [`EpisodeMetrics::mean_height_diff`] = `Σ dt (h_J − h_L) / Σ dt`, the time
//!   average of the instantaneous value, and [`EpisodeMetrics::peak_height_diff`] =
//!   `max_t (h_J − h_L)`.
//! - **Target error** `ε_xy = |p_J,xy − p_target,xy|` at the jumper's *first* touchdown event
//!   (on the platform or the ground; later bounces are ignored). An episode without touchdown
//!   has `None` (JSON `null`); aggregates skip it for ε_xy but count it everywhere else.
//! - **Peak jump height** `E_h_max = max_t h_J` (absolute base height, not a displacement from
//!   the start).
//! - **Power** `E_power = Σ dt P / Σ dt` with `P = (1/M) Σᵢ |τᵢ q̇ᵢ|`, per robot, W; `M` is the
//!   number of joints given (12 on the paper's quadrupeds).
//!
//! - **Outcome** ([`Outcome`], not in the paper): what became of the jump — the success, or
//!   which way it failed (no takeoff, no landing off the board, a miss long / short / wide of
//!   the target, a landing on target that failed the rest of the criterion) — and how the
//!   episode ended ([`Ending`]). A policy's failures are read from these, not guessed.
//! - **Landing offset** ([`EpisodeMetrics::landing_offset`]): the first touchdown's
//!   `p_J,xy − p_target,xy` in the launch frame — along the direction from Robot L to the
//!   target (positive: long) and across it (positive: to the left); where Robot J went down,
//!   for a fall or a trunk contact away from the board that ended the episode before any
//!   touchdown (a jump that comes down on the ground beside the platform is below the fallen
//!   height before its feet report the contact; one that lands on its trunk reports none).
//!
//! Standard deviations are population deviations (divide by n, numpy's default); [`Stat`]
//! keeps `n` so [`Stat::sample_std`] gives the n − 1 version.

use alloc::format;
use alloc::string::String;

use crate::error::{check_len, CoreError, Result};

/// Joints per robot in the paper's setup (the `M` of `E_power`).
pub const JOINTS_PER_ROBOT: usize = 12;

/// One robot's joint torques (N·m) and velocities (rad/s) at one step, same joint order.
#[derive(Clone, Copy, Debug)]
pub struct JointState<'a> {
    /// Joint torques, N·m.
    pub tau: &'a [f64],
    /// Joint velocities, rad/s.
    pub qd: &'a [f64],
}

/// What the accumulator reads at one policy (or physics) step.
#[derive(Clone, Copy, Debug)]
pub struct StepInput<'a> {
    /// Robot J's base height, world z, m.
    pub jumper_height: f64,
    /// Robot L's base height, world z, m.
    pub launcher_height: f64,
    /// Robot J's base position, world x and y, m.
    pub jumper_xy: [f64; 2],
    /// The target landing point, world x and y, m.
    pub target_xy: [f64; 2],
    /// The task's success flag at this step.
    pub success: bool,
    /// True at the step Robot J touches down (platform or ground) after flight.
    pub touchdown: bool,
    /// Unit vector of the launch direction, from Robot L to the target, world x and y.
    pub launch_dir: [f64; 2],
    /// Robot J has left its initial phase (it is airborne or has landed) at this step.
    pub jumper_took_off: bool,
    /// How the episode ended, on its last step; `None` before.
    pub ending: Option<Ending>,
    /// The episode ends this step with Robot J down away from Robot L's board — fallen, or on
    /// its trunk — where it came down if no touchdown came first.
    pub jumper_came_down: bool,
    /// Robot L's joints.
    pub launcher: JointState<'a>,
    /// Robot J's joints.
    pub jumper: JointState<'a>,
    /// Length of this step, s (> 0).
    pub dt: f64,
}

/// `(1/M) Σᵢ |τᵢ q̇ᵢ|`, W (0 for no joints). Lengths must match.
pub fn mean_abs_power(tau: &[f64], qd: &[f64]) -> f64 {
    debug_assert_eq!(tau.len(), qd.len());
    if tau.is_empty() {
        return 0.0;
    }
    let sum: f64 = tau.iter().zip(qd).map(|(t, w)| (t * w).abs()).sum();
    sum / tau.len() as f64
}

/// The default success tolerance `xy_tolerance`, m (`SuccessSettings::default`): a first
/// touchdown nearer than this to the target is on target.
pub const DEFAULT_XY_TOLERANCE: f64 = 0.4;

/// What became of Robot J's jump in one episode: the first variant that applies, in order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Outcome {
    /// The success flag was raised.
    Success,
    /// Robot J never left its initial phase: no takeoff.
    #[default]
    NoJump,
    /// It took off but never touched down off the board: hops back onto the board, or still
    /// in the air when the episode ended.
    NoLanding,
    /// The first touchdown off the board missed the target (at least the tolerance away),
    /// more along the launch direction than across it, beyond the target.
    MissedLong,
    /// Missed, more along the launch direction than across it, short of the target.
    MissedShort,
    /// Missed, more across the launch direction than along it.
    MissedWide,
    /// The first touchdown was within the tolerance, but the rest of the criterion failed
    /// (too low through the judging window, not upright).
    LandedFailed,
}

impl Outcome {
    /// Every outcome, in classification order.
    pub const ALL: [Outcome; 7] = [
        Outcome::Success,
        Outcome::NoJump,
        Outcome::NoLanding,
        Outcome::MissedLong,
        Outcome::MissedShort,
        Outcome::MissedWide,
        Outcome::LandedFailed,
    ];

    /// The outcome of an episode: `success`, whether Robot J ever took off, and the first
    /// off-board touchdown's offset `[along, across]` (m), judged against `xy_tolerance`.
    pub fn classify(
        success: bool,
        took_off: bool,
        landing_offset: Option<[f64; 2]>,
        xy_tolerance: f64,
    ) -> Outcome {
        if success {
            return Outcome::Success;
        }
        if !took_off {
            return Outcome::NoJump;
        }
        let Some([along, across]) = landing_offset else {
            return Outcome::NoLanding;
        };
        if libm::hypot(along, across) < xy_tolerance {
            Outcome::LandedFailed
        } else if across.abs() > along.abs() {
            Outcome::MissedWide
        } else if along > 0.0 {
            Outcome::MissedLong
        } else {
            Outcome::MissedShort
        }
    }

    /// The snake_case name (`missed_long`, …), as serde writes it and as
    /// [`OutcomeRates`] names its fields.
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Success => "success",
            Outcome::NoJump => "no_jump",
            Outcome::NoLanding => "no_landing",
            Outcome::MissedLong => "missed_long",
            Outcome::MissedShort => "missed_short",
            Outcome::MissedWide => "missed_wide",
            Outcome::LandedFailed => "landed_failed",
        }
    }

    /// A short label (`missed long`, …).
    pub fn label(self) -> &'static str {
        match self {
            Outcome::Success => "success",
            Outcome::NoJump => "no jump",
            Outcome::NoLanding => "no landing",
            Outcome::MissedLong => "missed long",
            Outcome::MissedShort => "missed short",
            Outcome::MissedWide => "missed wide",
            Outcome::LandedFailed => "on target, failed",
        }
    }
}

/// How an episode ended (the first that applies, in order).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Ending {
    /// Robot L's trunk contact force exceeded the limit (a termination).
    LauncherBaseContact,
    /// Robot J's trunk contact force exceeded the limit (a termination).
    JumperBaseContact,
    /// Robot J fell below the fallen height after its takeoff (a termination).
    JumperFallen,
    /// The episode length was reached (a truncation, not a failure in itself).
    TimeOut,
}

impl Ending {
    /// Every ending, in order.
    pub const ALL: [Ending; 4] = [
        Ending::LauncherBaseContact,
        Ending::JumperBaseContact,
        Ending::JumperFallen,
        Ending::TimeOut,
    ];

    /// A short label.
    pub fn label(self) -> &'static str {
        match self {
            Ending::LauncherBaseContact => "L base contact",
            Ending::JumperBaseContact => "J base contact",
            Ending::JumperFallen => "J fell",
            Ending::TimeOut => "time-out",
        }
    }
}

/// The metrics of one episode.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct EpisodeMetrics {
    /// Whether the success flag was raised at any step.
    pub success: bool,
    /// Time average of `h_J − h_L`, m.
    #[cfg_attr(feature = "serde", serde(deserialize_with = "nan_if_null"))]
    pub mean_height_diff: f64,
    /// Maximum of `h_J − h_L` over the episode, m.
    #[cfg_attr(feature = "serde", serde(deserialize_with = "nan_if_null"))]
    pub peak_height_diff: f64,
    /// `|p_J,xy − p_target,xy|` at the first touchdown, m; `None` without touchdown.
    pub target_error: Option<f64>,
    /// Maximum of Robot J's base height, m.
    #[cfg_attr(feature = "serde", serde(deserialize_with = "nan_if_null"))]
    pub peak_jumper_height: f64,
    /// Robot L's time-averaged mean absolute joint power, W.
    #[cfg_attr(feature = "serde", serde(deserialize_with = "nan_if_null"))]
    pub power_launcher: f64,
    /// Robot J's time-averaged mean absolute joint power, W.
    #[cfg_attr(feature = "serde", serde(deserialize_with = "nan_if_null"))]
    pub power_jumper: f64,
    /// Episode length, s.
    pub duration: f64,
    /// Number of steps.
    pub steps: u64,
    /// The first off-board touchdown's offset from the target, `[along, across]` the launch
    /// direction, m (along > 0: long; across > 0: to the left) — or, for an episode that
    /// ended with Robot J down away from the board (fallen, or on its trunk) before any
    /// touchdown, where it went down; `None` otherwise.
    /// (`target_error`, the paper's ε_xy, stays the touchdown's only.)
    #[cfg_attr(feature = "serde", serde(default))]
    pub landing_offset: Option<[f64; 2]>,
    /// What became of the jump.
    #[cfg_attr(feature = "serde", serde(default))]
    pub outcome: Outcome,
    /// How the episode ended; `None` for an episode still running.
    #[cfg_attr(feature = "serde", serde(default))]
    pub ending: Option<Ending>,
}

/// Accumulates one episode's metrics step by step.
///
/// It holds only running sums, maxima and flags — no heap buffer — so [`Self::step`] cannot
/// allocate (the type is `Copy`); [`Self::reset`] reuses it for the next episode.
/// An episode with no steps finishes with NaN heights and powers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EpisodeAccumulator {
    duration: f64,
    steps: u64,
    /// `∫ (h_J − h_L) dt`, m·s.
    height_diff_integral: f64,
    peak_height_diff: f64,
    peak_jumper_height: f64,
    target_error: Option<f64>,
    landing_offset: Option<[f64; 2]>,
    success: bool,
    took_off: bool,
    ending: Option<Ending>,
    xy_tolerance: f64,
    /// `∫ P_L dt`, J.
    energy_launcher: f64,
    /// `∫ P_J dt`, J.
    energy_jumper: f64,
}

impl Default for EpisodeAccumulator {
    fn default() -> Self {
        Self::new()
    }
}

impl EpisodeAccumulator {
    /// An empty episode whose landings are judged on [`DEFAULT_XY_TOLERANCE`].
    pub const fn new() -> Self {
        Self::with_tolerance(DEFAULT_XY_TOLERANCE)
    }

    /// An empty episode whose landings are on target within `xy_tolerance` m (the task's
    /// success tolerance), for [`EpisodeMetrics::outcome`].
    pub const fn with_tolerance(xy_tolerance: f64) -> Self {
        EpisodeAccumulator {
            duration: 0.0,
            steps: 0,
            height_diff_integral: 0.0,
            peak_height_diff: f64::NEG_INFINITY,
            peak_jumper_height: f64::NEG_INFINITY,
            target_error: None,
            landing_offset: None,
            success: false,
            took_off: false,
            ending: None,
            xy_tolerance,
            energy_launcher: 0.0,
            energy_jumper: 0.0,
        }
    }

    /// Starts a new episode (same tolerance).
    pub fn reset(&mut self) {
        *self = Self::with_tolerance(self.xy_tolerance);
    }

    /// Steps accumulated so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Adds one step. Errs (and adds nothing) on a `dt` that is not finite and > 0, a torque /
    /// velocity length mismatch, or a non-finite input.
    pub fn step(&mut self, s: &StepInput<'_>) -> Result<()> {
        if !(s.dt.is_finite() && s.dt > 0.0) {
            return Err(CoreError::invalid(
                "metrics step dt",
                format!("must be finite and > 0 s, got {}", s.dt),
            ));
        }
        check_len(
            "metrics launcher qd",
            s.launcher.tau.len(),
            s.launcher.qd.len(),
        )?;
        check_len("metrics jumper qd", s.jumper.tau.len(), s.jumper.qd.len())?;
        crate::error::check_finite(
            "metrics step [h_J, h_L, x_J, y_J, x_tgt, y_tgt]",
            &[
                s.jumper_height,
                s.launcher_height,
                s.jumper_xy[0],
                s.jumper_xy[1],
                s.target_xy[0],
                s.target_xy[1],
                s.launch_dir[0],
                s.launch_dir[1],
            ],
        )?;
        let dir_norm = libm::hypot(s.launch_dir[0], s.launch_dir[1]);
        if dir_norm < 1e-9 {
            return Err(CoreError::invalid(
                "metrics step launch_dir",
                String::from("must be a nonzero direction"),
            ));
        }
        crate::error::check_finite("metrics launcher tau", s.launcher.tau)?;
        crate::error::check_finite("metrics launcher qd", s.launcher.qd)?;
        crate::error::check_finite("metrics jumper tau", s.jumper.tau)?;
        crate::error::check_finite("metrics jumper qd", s.jumper.qd)?;

        let diff = s.jumper_height - s.launcher_height;
        self.duration += s.dt;
        self.steps += 1;
        self.height_diff_integral += diff * s.dt;
        self.peak_height_diff = self.peak_height_diff.max(diff);
        self.peak_jumper_height = self.peak_jumper_height.max(s.jumper_height);
        self.success |= s.success;
        self.took_off |= s.jumper_took_off;
        if s.ending.is_some() {
            self.ending = s.ending;
        }
        let (dx, dy) = (
            s.jumper_xy[0] - s.target_xy[0],
            s.jumper_xy[1] - s.target_xy[1],
        );
        let (ux, uy) = (s.launch_dir[0] / dir_norm, s.launch_dir[1] / dir_norm);
        let offset = [ux * dx + uy * dy, ux * dy - uy * dx];
        if s.touchdown && self.target_error.is_none() {
            self.target_error = Some(libm::hypot(dx, dy));
            self.landing_offset = Some(offset);
        }
        // A jumper that falls to the ground beside the platform can be below the fallen
        // height before its feet report a touchdown, one that lands on its trunk has none:
        // where it went down is where it came down.
        if s.jumper_came_down && self.landing_offset.is_none() {
            self.landing_offset = Some(offset);
        }
        self.energy_launcher += mean_abs_power(s.launcher.tau, s.launcher.qd) * s.dt;
        self.energy_jumper += mean_abs_power(s.jumper.tau, s.jumper.qd) * s.dt;
        Ok(())
    }

    /// The episode's metrics so far.
    pub fn finish(&self) -> EpisodeMetrics {
        let (mean, peak_diff, peak_h, p_l, p_j) = if self.steps == 0 {
            (f64::NAN, f64::NAN, f64::NAN, f64::NAN, f64::NAN)
        } else {
            (
                self.height_diff_integral / self.duration,
                self.peak_height_diff,
                self.peak_jumper_height,
                self.energy_launcher / self.duration,
                self.energy_jumper / self.duration,
            )
        };
        EpisodeMetrics {
            success: self.success,
            mean_height_diff: mean,
            peak_height_diff: peak_diff,
            target_error: self.target_error,
            peak_jumper_height: peak_h,
            power_launcher: p_l,
            power_jumper: p_j,
            duration: self.duration,
            steps: self.steps,
            landing_offset: self.landing_offset,
            outcome: Outcome::classify(
                self.success,
                self.took_off,
                self.landing_offset,
                self.xy_tolerance,
            ),
            ending: self.ending,
        }
    }
}

/// Mean ± standard deviation of one metric. `Default` is the empty one (`n = 0`, NaN).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Stat {
    /// Mean (NaN when `n == 0`; JSON `null`).
    #[cfg_attr(feature = "serde", serde(deserialize_with = "nan_if_null"))]
    pub mean: f64,
    /// Population standard deviation, `√(Σ (x − mean)² / n)` (NaN when `n == 0`).
    #[cfg_attr(feature = "serde", serde(deserialize_with = "nan_if_null"))]
    pub std: f64,
    /// Number of values used (non-finite values are skipped).
    pub n: usize,
}

impl Default for Stat {
    fn default() -> Self {
        Stat {
            mean: f64::NAN,
            std: f64::NAN,
            n: 0,
        }
    }
}

impl Stat {
    /// Mean and population std of the finite values of `xs` (two passes, no allocation).
    pub fn of<I>(xs: I) -> Stat
    where
        I: IntoIterator<Item = f64>,
        I::IntoIter: Clone,
    {
        let it = xs.into_iter().filter(|x| x.is_finite());
        let (n, sum) = it.clone().fold((0usize, 0.0), |(n, s), x| (n + 1, s + x));
        if n == 0 {
            return Stat {
                mean: f64::NAN,
                std: f64::NAN,
                n,
            };
        }
        let mean = sum / n as f64;
        let var = it.map(|x| (x - mean) * (x - mean)).sum::<f64>() / n as f64;
        Stat {
            mean,
            std: crate::math::sqrt(var),
            n,
        }
    }

    /// The n − 1 (Bessel-corrected) standard deviation; NaN for `n < 2`.
    pub fn sample_std(&self) -> f64 {
        if self.n < 2 {
            f64::NAN
        } else {
            self.std * crate::math::sqrt(self.n as f64 / (self.n - 1) as f64)
        }
    }

    /// `"mean ± std"` with `decimals` decimals, both scaled by `scale`; `"n/a"` when empty.
    pub fn format(&self, decimals: usize, scale: f64) -> String {
        if self.n == 0 {
            String::from("n/a")
        } else {
            format!(
                "{:.*} ± {:.*}",
                decimals,
                self.mean * scale,
                decimals,
                self.std * scale
            )
        }
    }
}

/// Mean ± std of every metric, over the episodes of one seed or over seeds.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Aggregate {
    /// Episodes behind this aggregate (summed over seeds).
    pub episodes: usize,
    /// Success rate as a fraction in [0, 1] (over episodes: mean and std of the 0/1 outcome).
    pub success_rate: Stat,
    /// [`EpisodeMetrics::mean_height_diff`], m.
    pub mean_height_diff: Stat,
    /// [`EpisodeMetrics::peak_height_diff`], m.
    pub peak_height_diff: Stat,
    /// [`EpisodeMetrics::target_error`] over the episodes with a touchdown, m.
    pub target_error: Stat,
    /// [`EpisodeMetrics::peak_jumper_height`], m.
    pub peak_jumper_height: Stat,
    /// [`EpisodeMetrics::power_launcher`], W.
    pub power_launcher: Stat,
    /// [`EpisodeMetrics::power_jumper`], W.
    pub power_jumper: Stat,
    /// The along-track component of [`EpisodeMetrics::landing_offset`] over the episodes
    /// with a touchdown, m (> 0: long).
    #[cfg_attr(feature = "serde", serde(default))]
    pub landing_along: Stat,
    /// The across-track component (> 0: left), m.
    #[cfg_attr(feature = "serde", serde(default))]
    pub landing_across: Stat,
    /// The share of each outcome and ending.
    #[cfg_attr(feature = "serde", serde(default))]
    pub outcomes: OutcomeRates,
}

/// The share of episodes (a fraction in [0, 1]) of each failed [`Outcome`] — the success's is
/// [`Aggregate::success_rate`] — and of each [`Ending`]. The outcomes' shares and the success
/// rate sum to 1, as do the endings' (over episodes that ended).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default))]
pub struct OutcomeRates {
    /// [`Outcome::NoJump`].
    pub no_jump: Stat,
    /// [`Outcome::NoLanding`].
    pub no_landing: Stat,
    /// [`Outcome::MissedLong`].
    pub missed_long: Stat,
    /// [`Outcome::MissedShort`].
    pub missed_short: Stat,
    /// [`Outcome::MissedWide`].
    pub missed_wide: Stat,
    /// [`Outcome::LandedFailed`].
    pub landed_failed: Stat,
    /// [`Ending::LauncherBaseContact`].
    pub launcher_base_contact: Stat,
    /// [`Ending::JumperBaseContact`].
    pub jumper_base_contact: Stat,
    /// [`Ending::JumperFallen`].
    pub jumper_fallen: Stat,
    /// [`Ending::TimeOut`].
    pub time_out: Stat,
}

impl OutcomeRates {
    /// The failed outcomes' shares, in [`Outcome::ALL`] order (the success left out).
    pub fn outcome_shares(&self) -> [(Outcome, Stat); 6] {
        [
            (Outcome::NoJump, self.no_jump),
            (Outcome::NoLanding, self.no_landing),
            (Outcome::MissedLong, self.missed_long),
            (Outcome::MissedShort, self.missed_short),
            (Outcome::MissedWide, self.missed_wide),
            (Outcome::LandedFailed, self.landed_failed),
        ]
    }

    /// The endings' shares, in [`Ending::ALL`] order.
    pub fn ending_shares(&self) -> [(Ending, Stat); 4] {
        [
            (Ending::LauncherBaseContact, self.launcher_base_contact),
            (Ending::JumperBaseContact, self.jumper_base_contact),
            (Ending::JumperFallen, self.jumper_fallen),
            (Ending::TimeOut, self.time_out),
        ]
    }

    /// Shares over the episodes (of one seed); the endings' over the episodes that ended.
    pub fn from_episodes(episodes: &[EpisodeMetrics]) -> OutcomeRates {
        let o = |k: Outcome| {
            Stat::of(
                episodes
                    .iter()
                    .map(move |m| f64::from(u8::from(m.outcome == k))),
            )
        };
        let e = |k: Ending| {
            Stat::of(
                episodes
                    .iter()
                    .filter_map(move |m| m.ending.map(|x| f64::from(u8::from(x == k)))),
            )
        };
        OutcomeRates {
            no_jump: o(Outcome::NoJump),
            no_landing: o(Outcome::NoLanding),
            missed_long: o(Outcome::MissedLong),
            missed_short: o(Outcome::MissedShort),
            missed_wide: o(Outcome::MissedWide),
            landed_failed: o(Outcome::LandedFailed),
            launcher_base_contact: e(Ending::LauncherBaseContact),
            jumper_base_contact: e(Ending::JumperBaseContact),
            jumper_fallen: e(Ending::JumperFallen),
            time_out: e(Ending::TimeOut),
        }
    }

    /// Mean ± std of the per-seed shares.
    pub fn over_seeds<'a, I>(per_seed: I) -> OutcomeRates
    where
        I: IntoIterator<Item = &'a OutcomeRates>,
        I::IntoIter: Clone,
    {
        let it = per_seed.into_iter();
        let m = |f: fn(&OutcomeRates) -> Stat| Stat::of(it.clone().map(move |r| f(r).mean));
        OutcomeRates {
            no_jump: m(|r| r.no_jump),
            no_landing: m(|r| r.no_landing),
            missed_long: m(|r| r.missed_long),
            missed_short: m(|r| r.missed_short),
            missed_wide: m(|r| r.missed_wide),
            landed_failed: m(|r| r.landed_failed),
            launcher_base_contact: m(|r| r.launcher_base_contact),
            jumper_base_contact: m(|r| r.jumper_base_contact),
            jumper_fallen: m(|r| r.jumper_fallen),
            time_out: m(|r| r.time_out),
        }
    }
}

impl Aggregate {
    /// Mean ± std over the episodes (of one seed). ε_xy uses only the episodes with a
    /// touchdown; the success rate uses all of them.
    pub fn from_episodes(episodes: &[EpisodeMetrics]) -> Aggregate {
        let e = episodes.iter();
        Aggregate {
            episodes: episodes.len(),
            success_rate: Stat::of(e.clone().map(|m| if m.success { 1.0 } else { 0.0 })),
            mean_height_diff: Stat::of(e.clone().map(|m| m.mean_height_diff)),
            peak_height_diff: Stat::of(e.clone().map(|m| m.peak_height_diff)),
            target_error: Stat::of(e.clone().filter_map(|m| m.target_error)),
            peak_jumper_height: Stat::of(e.clone().map(|m| m.peak_jumper_height)),
            power_launcher: Stat::of(e.clone().map(|m| m.power_launcher)),
            power_jumper: Stat::of(e.clone().map(|m| m.power_jumper)),
            landing_along: Stat::of(e.clone().filter_map(|m| m.landing_offset.map(|o| o[0]))),
            landing_across: Stat::of(e.filter_map(|m| m.landing_offset.map(|o| o[1]))),
            outcomes: OutcomeRates::from_episodes(episodes),
        }
    }

    /// Mean ± std of the per-seed means (`per_seed[k]` = [`Aggregate::from_episodes`] of seed
    /// `k`). A seed whose metric is empty (e.g. no touchdown at all) is skipped for that metric.
    pub fn over_seeds(per_seed: &[Aggregate]) -> Aggregate {
        let s = per_seed.iter();
        Aggregate {
            episodes: s.clone().map(|a| a.episodes).sum(),
            success_rate: Stat::of(s.clone().map(|a| a.success_rate.mean)),
            mean_height_diff: Stat::of(s.clone().map(|a| a.mean_height_diff.mean)),
            peak_height_diff: Stat::of(s.clone().map(|a| a.peak_height_diff.mean)),
            target_error: Stat::of(s.clone().map(|a| a.target_error.mean)),
            peak_jumper_height: Stat::of(s.clone().map(|a| a.peak_jumper_height.mean)),
            power_launcher: Stat::of(s.clone().map(|a| a.power_launcher.mean)),
            power_jumper: Stat::of(s.clone().map(|a| a.power_jumper.mean)),
            landing_along: Stat::of(s.clone().map(|a| a.landing_along.mean)),
            landing_across: Stat::of(s.map(|a| a.landing_across.mean)),
            outcomes: OutcomeRates::over_seeds(per_seed.iter().map(|a| &a.outcomes)),
        }
    }

    /// The outcomes in one line: each failed outcome's and ending's share (%), those above
    /// zero, and the landing offset's mean ± std, m (from the per-seed means over seeds).
    pub fn outcome_line(&self) -> String {
        let mut line = format!("outcomes: success {:.1} %", self.success_rate.mean * 100.0);
        for (k, st) in self.outcomes.outcome_shares() {
            if st.n > 0 && st.mean > 0.0 {
                line.push_str(&format!(", {} {:.1} %", k.label(), st.mean * 100.0));
            }
        }
        line.push_str(" | endings:");
        let mut first = true;
        for (k, st) in self.outcomes.ending_shares() {
            if st.n > 0 && st.mean > 0.0 {
                let sep = if first { " " } else { ", " };
                first = false;
                line.push_str(&format!("{sep}{} {:.1} %", k.label(), st.mean * 100.0));
            }
        }
        if first {
            line.push_str(" none");
        }
        line.push_str(&format!(
            " | landing offset along {} m (> 0: long), across {} m (> 0: left)",
            self.landing_along.format(2, 1.0),
            self.landing_across.format(2, 1.0),
        ));
        line
    }

    /// Header matching [`Aggregate::table_row`] (Markdown).
    pub fn table_header() -> String {
        String::from(
            "| Method | h_tgt (m) | E_success (%) | E_h_diff (m) | E_eps_xy (m) | E_h_max (m) \
             | E_power L (W) | E_power J (W) |",
        )
    }

    /// One row of the paper's comparison table as a Markdown row: method, target height (m),
    /// success rate (%), relative height (the time-averaged `mean_height_diff`, m), ε_xy (m),
    /// peak jumper height (m), power of Robot L and Robot J (W), each `mean ± std` with two
    /// decimals. The paper's S2R column is a hardware verdict and is not printed.
    pub fn table_row(&self, method: &str, target_height: f64) -> String {
        format!(
            "| {} | {:.2} | {} | {} | {} | {} | {} | {} |",
            method,
            target_height,
            self.success_rate.format(2, 100.0),
            self.mean_height_diff.format(2, 1.0),
            self.target_error.format(2, 1.0),
            self.peak_jumper_height.format(2, 1.0),
            self.power_launcher.format(2, 1.0),
            self.power_jumper.format(2, 1.0),
        )
    }
}

/// serde_json writes NaN as `null`; read it back as NaN so metrics round-trip.
#[cfg(feature = "serde")]
fn nan_if_null<'de, D: serde::Deserializer<'de>>(d: D) -> core::result::Result<f64, D::Error> {
    let v: Option<f64> = serde::Deserialize::deserialize(d)?;
    Ok(v.unwrap_or(f64::NAN))
}
