//! The paper's curricula (§IV "Curriculum Learning Design"): gravity, target, initialization,
//! delay and the flip torque assist, each behind the [`Curriculum`] trait, and a
//! [`CurriculumSet`] that runs them in the paper's order.
//!
//! A curriculum reads cumulative [`TrainingStats`], advances its stage when a threshold is met,
//! reports every advance as a [`Transition`] for the trainer's log, and writes the
//! [`TaskParams`] it owns. Its whole state (settings included) is serde-serialisable, so a
//! checkpoint resumes it exactly.
//!
//! # Units and thresholds
//!
//! * **Timesteps** ([`TrainingStats::timesteps`]) are counted as skrl's trainer counts them (the
//!   paper's MAPPO is built on skrl): one per policy step of the *vectorised* environment, i.e.
//!   per-env policy steps at 50 Hz, whatever the number of parallel envs. The paper's "timesteps
//!   15k, 20k and 25k" are read in this unit: with its 4096 envs and 16-step rollouts, 15k is
//!   ≈ 940 PPO iterations (61 M env transitions, 300 s of simulated time per env), which fits
//!   its ~0.5 h per curriculum stage; 15k *env transitions* would be a quarter of a single
//!   iteration. Every threshold is configurable, with its counter ([`Counter`]), so a user can
//!   reinterpret them (e.g. multiply by the number of envs).
//! * **Successes** ([`TrainingStats::successes`]) are successful episodes summed over all
//!   parallel envs ("25k successful jumps across all parallel environments").
//!
//! # Order and gating
//!
//! The paper trains the curricula as sequential stages ("our training procedure is structured
//! sequentially"; the flip assist comes "after the base jumping policy has been successfully
//! acquired"). In a [`CurriculumSet`] with `sequential = true` (the default) a curriculum starts
//! counting when the previous enabled one completes, and its thresholds are measured from that
//! moment: gravity's timestep thresholds from the start of training, target's first 25k
//! successes from the end of the gravity curriculum, and so on. A curriculum that has not started
//! applies its stage-0 values (0.8 m / 0° target, 1.0 m upright start, no delay, full flip
//! assist). With `sequential = false` all start together at the first update.
//!
//! Success-driven phases after the first are counted from the previous transition ("another N
//! successes per phase"), so each phase sees at least N successes. The paper gives N only for the
//! target's first phase (25k); we use 25k for every phase of every success-driven curriculum.
//! A curriculum advances at most one stage per [`Curriculum::update`], so every stage is applied
//! for at least one update; call it once per PPO iteration.
//!
//! # Disabled curricula
//!
//! A disabled curriculum (`enabled = false`) never transitions and applies its **final** values
//! (9.81 m/s², the full target range, the stacked prone start at 0.77 m, the [1.0, 1.6] s delay,
//! no flip torque): that is what the paper's ablations do ("w/o gravity curriculum" trains under
//! full Earth gravity; "w/o initialization curriculum" starts Robot J in contact, prone on Robot
//! L), and what the task is once training is over.

use crate::error::{CoreError, Result};
use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec;
use alloc::vec::Vec;
use core::f64::consts::{FRAC_PI_2, PI};

/// Degrees per radian, for descriptions.
const DEG: f64 = 180.0 / PI;

/// Slack when counting how many fixed steps cover a range: (1.0 − 0.8) / 0.1 is
/// 2.0000000000000004 in floating point, which must count as 2 phases, not 3.
const PHASE_EPS: f64 = 1e-9;

// ---------------------------------------------------------------------------------------------
// Statistics, parameters, transitions
// ---------------------------------------------------------------------------------------------

/// Cumulative training statistics the trainer hands to the curricula.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct TrainingStats {
    /// Policy steps of the vectorised env since training began (one per `step` of the whole
    /// batch of parallel envs, skrl's count; see the module docs).
    pub timesteps: u64,
    /// Successful episodes (paper eq. "1(success)") summed over all parallel envs.
    pub successes: u64,
    /// Finished episodes summed over all parallel envs (for custom curricula and logs).
    pub episodes: u64,
    /// Env transitions since training began: `timesteps × envs` (the paper's clock counted in
    /// samples, independent of the number of envs).
    pub samples: u64,
    /// Finished episodes that began under the task parameters in force when they ended: an
    /// episode in flight across a curriculum transition is not one. A success-rate gate judges
    /// a stage on these alone, so that its first block is not made of episodes begun under
    /// the stage before (absent from older files: 0).
    pub stage_episodes: u64,
    /// The successful episodes among [`stage_episodes`](TrainingStats::stage_episodes).
    pub stage_successes: u64,
}

impl TrainingStats {
    /// The value of one counter.
    pub fn count(&self, counter: Counter) -> u64 {
        match counter {
            Counter::Timesteps => self.timesteps,
            Counter::Successes => self.successes,
            Counter::Episodes => self.episodes,
            Counter::Samples => self.samples,
        }
    }

    /// The value of one counter as a success-rate gate counts it: episodes and successes
    /// begun under the current task parameters ([`stage_episodes`], [`stage_successes`]);
    /// timesteps and samples as [`count`](Self::count).
    ///
    /// [`stage_episodes`]: TrainingStats::stage_episodes
    /// [`stage_successes`]: TrainingStats::stage_successes
    pub fn stage_count(&self, counter: Counter) -> u64 {
        match counter {
            Counter::Successes => self.stage_successes,
            Counter::Episodes => self.stage_episodes,
            Counter::Timesteps | Counter::Samples => self.count(counter),
        }
    }

    /// Counts one finished episode; `on_stage`: it began under the task parameters in force
    /// now.
    pub fn count_episode(&mut self, success: bool, on_stage: bool) {
        self.episodes += 1;
        self.successes += u64::from(success);
        if on_stage {
            self.stage_episodes += 1;
            self.stage_successes += u64::from(success);
        }
    }
}

/// Which cumulative statistic a threshold counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Counter {
    /// [`TrainingStats::timesteps`].
    Timesteps,
    /// [`TrainingStats::successes`].
    Successes,
    /// [`TrainingStats::episodes`] (with a success-rate gate: performance blocks).
    Episodes,
    /// [`TrainingStats::samples`].
    Samples,
}

/// The task parameters the curricula own; the environment reads them at each reset.
///
/// `Default` is the nominal task — every curriculum finished (or disabled).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct TaskParams {
    /// Gravitational acceleration magnitude, m/s² (gravity curriculum).
    pub gravity: f64,
    /// Target yaw is sampled in [`target_yaw_min`, `target_yaw_max`], rad; the target
    /// curriculum owns the maximum.
    ///
    /// [`target_yaw_min`]: TaskParams::target_yaw_min
    /// [`target_yaw_max`]: TaskParams::target_yaw_max
    pub target_yaw_max: f64,
    /// Lower end of the sampled target yaw range, rad: 0 in training; `cojump eval --yaw`
    /// pins the yaw by setting both ends (absent from older files: 0).
    pub target_yaw_min: f64,
    /// Lower end of the sampled target height range, m (target curriculum).
    pub target_height_min: f64,
    /// Upper end of the sampled target height range, m (target curriculum).
    pub target_height_max: f64,
    /// Robot J's initial base height above Robot L, m (initialization curriculum).
    pub init_height: f64,
    /// Robot J's initial orientation, interpolated from upright (0) to prone on Robot L's back
    /// (1); dimensionless (initialization curriculum).
    pub init_orientation: f64,
    /// Settling delay sampled in [`settling_delay_min`, `settling_delay_max`], s, during which
    /// actions are clamped to zero (delay curriculum).
    ///
    /// [`settling_delay_min`]: TaskParams::settling_delay_min
    /// [`settling_delay_max`]: TaskParams::settling_delay_max
    pub settling_delay_min: f64,
    /// Upper end of the settling delay range, s (delay curriculum).
    pub settling_delay_max: f64,
    /// Assistive pitching torque applied to Robot J during forward jumps, N·m (flip curriculum).
    pub flip_torque: f64,
}

impl Default for TaskParams {
    fn default() -> Self {
        Self {
            gravity: 9.81,
            target_yaw_max: FRAC_PI_2,
            target_yaw_min: 0.0,
            target_height_min: 0.8,
            target_height_max: 1.0,
            init_height: 0.77,
            init_orientation: 1.0,
            settling_delay_min: 1.0,
            settling_delay_max: 1.6,
            flip_torque: 0.0,
        }
    }
}

/// One stage advance, for the trainer's log.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Transition {
    /// [`Curriculum::name`] of the curriculum that advanced.
    pub curriculum: String,
    /// Stage before.
    pub from_stage: usize,
    /// Stage after.
    pub to_stage: usize,
    /// [`TrainingStats::timesteps`] at the update that advanced it.
    pub at_timesteps: u64,
    /// [`TrainingStats::successes`] at the update that advanced it.
    pub at_successes: u64,
    /// Human-readable change, e.g. `"gravity 7.00 → 7.94 m/s²"`.
    pub description: String,
}

// ---------------------------------------------------------------------------------------------
// The trait
// ---------------------------------------------------------------------------------------------

/// A curriculum: reads training statistics, advances its stage, writes the task parameters it
/// owns.
pub trait Curriculum {
    /// Short name (`"gravity"`, `"target"`, …), also the settings key.
    fn name(&self) -> &'static str;
    /// Whether it is switched on; a disabled curriculum applies its final values.
    fn enabled(&self) -> bool;
    /// Current stage, `0..num_stages()`; stage 0 is the easiest task.
    fn stage(&self) -> usize;
    /// Number of stages, the initial one included.
    fn num_stages(&self) -> usize;
    /// Disabled, or at its last stage.
    fn is_complete(&self) -> bool {
        !self.enabled() || self.stage() + 1 >= self.num_stages()
    }
    /// Whether it has started counting (a curriculum waiting for the previous one has not).
    fn is_started(&self) -> bool;
    /// (Re)starts it at stage 0, measuring its thresholds from `at`.
    fn start(&mut self, at: &TrainingStats);
    /// Advances at most one stage if its next threshold is met; `None` when disabled, not
    /// started, complete, or the threshold is not reached.
    fn update(&mut self, stats: &TrainingStats) -> Option<Transition>;
    /// Writes the parameters it owns for its current stage (its final values when disabled).
    fn apply(&self, params: &mut TaskParams);
    /// One line for progress bars, e.g. `"gravity 1/3: 7.94 m/s²"`.
    fn describe(&self) -> String;
    /// What advances it, e.g. `"≥ 70 % of 256 episodes"` or `"20000 timesteps"`.
    fn clock(&self) -> String;
    /// The success rate of its last full performance block, if it runs on one.
    fn last_block_rate(&self) -> Option<f64> {
        None
    }
}

// ---------------------------------------------------------------------------------------------
// Shared pieces
// ---------------------------------------------------------------------------------------------

/// When a phased curriculum advances: the first phase after `first` counts from its start, each
/// later one after `every` more counts from the previous transition.
///
/// With `min_success_rate` the counts form **blocks** (a performance clock): when a block is
/// full, the success rate of the episodes finished in it decides — at or above the rate the
/// curriculum advances, below it a new block starts. A block counts only the episodes that
/// began under the task parameters in force when they ended
/// ([`TrainingStats::stage_episodes`]): the episodes in flight at a transition were begun at
/// the stage before and say nothing of the new one. `counter = "episodes"`, `first = every =
/// 256`, `min_success_rate = 0.7` reads "advance once 70 % of a block of 256 episodes
/// succeed", whatever the number of envs.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct PhaseSchedule {
    /// What is counted.
    pub counter: Counter,
    /// Counts from the curriculum's start to its first transition (the first block).
    pub first: u64,
    /// Counts from each transition to the next (each later block).
    pub every: u64,
    /// Success rate a full block needs to advance, in [0, 1]; 0: the count alone (a plain
    /// number rather than an option, so that a preset can switch the gate off over a base
    /// that has it).
    pub min_success_rate: f64,
}

impl Default for PhaseSchedule {
    /// The performance clock: blocks of 256 episodes, advance at ≥ 50 % success of the
    /// training (stochastic) policy (see [`PhaseSchedule::paper`] for the paper's 25k
    /// successes). The exploration noise costs ~20 points: a policy whose blocks stalled at
    /// 46–51 % (yaw ≤ 45°) succeeded in 67 % of its deterministic episodes.
    fn default() -> Self {
        Self::performance(256, 0.5)
    }
}

impl PhaseSchedule {
    /// A success-driven schedule.
    pub const fn successes(first: u64, every: u64) -> Self {
        Self {
            counter: Counter::Successes,
            first,
            every,
            min_success_rate: 0.0,
        }
    }

    /// 25k successes for every phase: the paper's number for the target's first phase, the
    /// only one it gives (≥ 12.5 M samples per phase even at 100 % success).
    pub const fn paper() -> Self {
        Self::successes(25_000, 25_000)
    }

    /// The performance clock: blocks of `episodes` finished episodes, advancing when a block's
    /// success rate reaches `rate`.
    pub const fn performance(episodes: u64, rate: f64) -> Self {
        Self {
            counter: Counter::Episodes,
            first: episodes,
            every: episodes,
            min_success_rate: rate,
        }
    }

    /// Checks it; `key` names it in the error (e.g. `"curriculum.target.schedule"`).
    pub fn validate(&self, key: &str) -> Result<()> {
        if self.every == 0 {
            return Err(CoreError::invalid(
                format!("{key}.every"),
                "must be ≥ 1 (0 would run every phase at once)",
            ));
        }
        let r = self.min_success_rate;
        if !(0.0..=1.0).contains(&r) {
            return Err(CoreError::invalid(
                format!("{key}.min_success_rate"),
                format!("must be in [0, 1], got {r}"),
            ));
        }
        if r > 0.0 && self.first == 0 {
            return Err(CoreError::invalid(
                format!("{key}.first"),
                "must be ≥ 1 with min_success_rate (a block needs episodes)",
            ));
        }
        Ok(())
    }

    /// One line for logs, e.g. `"≥ 70 % of 256 episodes"` or `"25000 successes"`.
    pub fn describe(&self) -> String {
        let what = match self.counter {
            Counter::Timesteps => "timesteps",
            Counter::Successes => "successes",
            Counter::Episodes => "episodes",
            Counter::Samples => "samples",
        };
        if self.min_success_rate > 0.0 {
            format!(
                "≥ {:.0} % of {} {what}",
                100.0 * self.min_success_rate,
                self.every
            )
        } else {
            format!("{} {what}", self.every)
        }
    }
}

/// Progress state shared by all curricula.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
struct Progress {
    stage: usize,
    /// Statistics when it started; `None` while waiting for the previous curriculum.
    origin: Option<TrainingStats>,
    /// Statistics at the last transition (or the start), or at the start of the current
    /// performance block.
    phase_start: TrainingStats,
    /// Success rate of the last full performance block (for logs).
    #[cfg_attr(feature = "serde", serde(default))]
    last_block_rate: Option<f64>,
}

impl Progress {
    fn started_at_zero() -> Self {
        Self {
            stage: 0,
            origin: Some(TrainingStats::default()),
            phase_start: TrainingStats::default(),
            last_block_rate: None,
        }
    }

    fn waiting() -> Self {
        Self {
            stage: 0,
            origin: None,
            phase_start: TrainingStats::default(),
            last_block_rate: None,
        }
    }

    fn start(&mut self, at: &TrainingStats) {
        *self = Self {
            stage: 0,
            origin: Some(*at),
            phase_start: *at,
            last_block_rate: None,
        };
    }

    /// Whether a phased curriculum with `last_stage` is due to advance; a full performance
    /// block below its rate starts the next block.
    fn phase_due(
        &mut self,
        schedule: &PhaseSchedule,
        last_stage: usize,
        stats: &TrainingStats,
    ) -> bool {
        if self.origin.is_none() || self.stage >= last_stage {
            return false;
        }
        self.block_due(schedule, self.stage == 0, stats)
    }

    /// Whether the block since `phase_start` is full (and, with a rate, good enough).
    fn block_due(&mut self, schedule: &PhaseSchedule, first: bool, stats: &TrainingStats) -> bool {
        let need = if first {
            schedule.first
        } else {
            schedule.every
        };
        let rate = schedule.min_success_rate;
        // A rated block counts only episodes begun at the stage it judges.
        let count = |s: &TrainingStats| {
            if rate > 0.0 {
                s.stage_count(schedule.counter)
            } else {
                s.count(schedule.counter)
            }
        };
        let done = count(stats).saturating_sub(count(&self.phase_start));
        if done < need {
            return false;
        }
        if rate <= 0.0 {
            return true;
        }
        let episodes = stats
            .stage_episodes
            .saturating_sub(self.phase_start.stage_episodes);
        let successes = stats
            .stage_successes
            .saturating_sub(self.phase_start.stage_successes);
        let got = if episodes == 0 {
            0.0
        } else {
            successes as f64 / episodes as f64
        };
        self.last_block_rate = Some(got);
        if got >= rate {
            true
        } else {
            self.phase_start = *stats;
            false
        }
    }

    fn advance(
        &mut self,
        curriculum: &'static str,
        stats: &TrainingStats,
        change: String,
    ) -> Transition {
        let from_stage = self.stage;
        self.stage += 1;
        self.phase_start = *stats;
        Transition {
            curriculum: curriculum.to_string(),
            from_stage,
            to_stage: self.stage,
            at_timesteps: stats.timesteps,
            at_successes: stats.successes,
            description: format!("{curriculum} {from_stage} → {}: {change}", self.stage),
        }
    }
}

/// What a phased curriculum's settings say about its stages; [`PhasedCurriculum`] writes the
/// rest of [`Curriculum`] (progress, gating, transitions, descriptions) once for all five.
///
/// Hooks take the stage to show: the current one when enabled, the last one when disabled.
pub trait CurriculumStages {
    /// Short name, also the settings key ([`Curriculum::name`]).
    const NAME: &'static str;
    /// Checks the settings (the inherent `validate` of each settings type).
    fn check(&self) -> Result<()>;
    /// Switched on.
    fn is_enabled(&self) -> bool;
    /// Number of stages, the initial one included.
    fn stages(&self) -> usize;
    /// When phases advance.
    fn schedule(&self) -> &PhaseSchedule;
    /// An absolute threshold `(counter, count from the curriculum's start)` for leaving
    /// `stage`, in place of [`schedule`](Self::schedule); only gravity's paper clock has one.
    fn threshold(&self, _stage: usize) -> Option<(Counter, u64)> {
        None
    }
    /// What advances it out of `stage` ([`Curriculum::clock`]).
    fn clock_at(&self, _stage: usize) -> String {
        self.schedule().describe()
    }
    /// The change from `stage` to `stage + 1`, for the transition's description.
    fn change(&self, stage: usize) -> String;
    /// Writes the parameters it owns at `stage`.
    fn apply_at(&self, stage: usize, params: &mut TaskParams);
    /// Its values at `stage`, for [`Curriculum::describe`].
    fn show(&self, stage: usize) -> String;
}

/// The part of [`CurriculumStages`] every settings type writes alike: its name, its
/// inherent `validate`, its `enabled` and `schedule` fields.
macro_rules! common_stages {
    ($name:literal) => {
        const NAME: &'static str = $name;
        fn check(&self) -> Result<()> {
            self.validate()
        }
        fn is_enabled(&self) -> bool {
            self.enabled
        }
        fn schedule(&self) -> &PhaseSchedule {
            &self.schedule
        }
    };
}

/// A curriculum made of its settings and its progress through their stages: the five
/// curricula are this with their settings ([`GravityCurriculum`] is
/// `PhasedCurriculum<GravitySettings>`, …).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct PhasedCurriculum<S> {
    settings: S,
    progress: Progress,
}

impl<S: CurriculumStages> PhasedCurriculum<S> {
    /// Validates the settings; started at zero statistics.
    pub fn new(settings: S) -> Result<Self> {
        settings.check()?;
        Ok(Self {
            settings,
            progress: Progress::started_at_zero(),
        })
    }

    /// Its settings.
    pub fn settings(&self) -> &S {
        &self.settings
    }

    /// The stage whose values apply: the current one, the last one when disabled.
    fn applied_stage(&self) -> usize {
        if self.settings.is_enabled() {
            self.progress.stage
        } else {
            self.settings.stages() - 1
        }
    }
}

impl<S: CurriculumStages> Curriculum for PhasedCurriculum<S> {
    fn clock(&self) -> String {
        self.settings.clock_at(self.progress.stage)
    }
    fn last_block_rate(&self) -> Option<f64> {
        self.progress.last_block_rate
    }
    fn name(&self) -> &'static str {
        S::NAME
    }
    fn enabled(&self) -> bool {
        self.settings.is_enabled()
    }
    fn stage(&self) -> usize {
        self.progress.stage
    }
    fn num_stages(&self) -> usize {
        self.settings.stages()
    }
    fn is_started(&self) -> bool {
        self.progress.origin.is_some()
    }
    fn start(&mut self, at: &TrainingStats) {
        self.progress.start(at);
    }
    fn update(&mut self, stats: &TrainingStats) -> Option<Transition> {
        let s = &self.settings;
        let origin = self.progress.origin?;
        let stage = self.progress.stage;
        let last = s.stages() - 1;
        if !s.is_enabled() || stage >= last {
            return None;
        }
        let due = match s.threshold(stage) {
            // Thresholds count from the start, not from the previous step: the paper gives
            // them as absolute timesteps.
            Some((counter, need)) => {
                stats.count(counter).saturating_sub(origin.count(counter)) >= need
            }
            None => self.progress.phase_due(s.schedule(), last, stats),
        };
        if !due {
            return None;
        }
        let change = s.change(stage);
        Some(self.progress.advance(S::NAME, stats, change))
    }
    fn apply(&self, params: &mut TaskParams) {
        self.settings.apply_at(self.applied_stage(), params);
    }
    fn describe(&self) -> String {
        describe_line(self, self.settings.show(self.applied_stage()))
    }
}

/// Number of `step`-sized phases from `start` to `end` (the last may be shorter).
fn phases_between(start: f64, end: f64, step: f64) -> usize {
    if end <= start {
        0
    } else {
        libm::ceil((end - start) / step - PHASE_EPS) as usize
    }
}

/// The value after `k` of `n` fixed steps from `start` towards `end`; exactly `end` at `k ≥ n`.
fn stepped(start: f64, end: f64, step: f64, k: usize, n: usize) -> f64 {
    if k >= n {
        end
    } else if end >= start {
        start + k as f64 * step
    } else {
        start - k as f64 * step
    }
}

/// Linear interpolation, exact at both ends (`t = 0` gives `a`, `t = 1` gives `b`).
fn lerp(a: f64, b: f64, t: f64) -> f64 {
    a * (1.0 - t) + b * t
}

fn check_finite_pos(key: &str, what: &str, x: f64) -> Result<()> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(CoreError::invalid(
            format!("{key}.{what}"),
            format!("must be finite and > 0, got {x}"),
        ))
    }
}

/// A ramp needs at least one phase.
fn check_phases(key: &str, phases: usize) -> Result<()> {
    if phases == 0 {
        return Err(CoreError::invalid(format!("{key}.phases"), "must be ≥ 1"));
    }
    Ok(())
}

fn check_finite_nonneg(key: &str, what: &str, x: f64) -> Result<()> {
    if x.is_finite() && x >= 0.0 {
        Ok(())
    } else {
        Err(CoreError::invalid(
            format!("{key}.{what}"),
            format!("must be finite and ≥ 0, got {x}"),
        ))
    }
}

// ---------------------------------------------------------------------------------------------
// Gravity
// ---------------------------------------------------------------------------------------------

/// What advances the gravity curriculum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum GravityClock {
    /// The paper's: absolute `thresholds` of `counter`, counted from the curriculum's start.
    Thresholds,
    /// Phased like the other curricula, by `schedule` (default: the performance clock).
    #[default]
    Schedule,
}

/// Settings of the gravity curriculum (§IV-A): 7.0 → 9.81 m/s² in three steps — in the paper at
/// timesteps 15k, 20k, 25k (`clock = "thresholds"`), by default on performance.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct GravitySettings {
    /// Switched on. Off: 9.81 m/s² (the last of `values`) throughout.
    pub enabled: bool,
    /// Which of `thresholds` or `schedule` advances it. Default [`GravityClock::Schedule`].
    pub clock: GravityClock,
    /// What `thresholds` count.
    pub counter: Counter,
    /// With [`GravityClock::Thresholds`]: strictly increasing counts, from the curriculum's
    /// start, at which stage k+1 begins (the paper's 15k / 20k / 25k timesteps).
    pub thresholds: Vec<u64>,
    /// With [`GravityClock::Schedule`]: when each stage advances.
    pub schedule: PhaseSchedule,
    /// Gravity magnitude of each stage, m/s² (with thresholds, one more than them). The paper
    /// gives only
    /// the ends (7.0, 9.81) and three steps; the default spaces them evenly, rounded to
    /// 0.01 m/s²: 7.0, 7.94, 8.87, 9.81 (short decimals also survive a JSON checkpoint
    /// bit-exactly).
    pub values: Vec<f64>,
}

impl Default for GravitySettings {
    fn default() -> Self {
        Self {
            enabled: true,
            clock: GravityClock::Schedule,
            counter: Counter::Timesteps,
            thresholds: vec![15_000, 20_000, 25_000],
            schedule: PhaseSchedule::default(),
            values: vec![7.0, 7.94, 8.87, 9.81],
        }
    }
}

impl GravitySettings {
    /// The paper's clock: 15k / 20k / 25k skrl timesteps (at its 4096 envs, 61 / 82 / 102 M
    /// samples).
    pub fn paper() -> Self {
        Self {
            clock: GravityClock::Thresholds,
            ..Self::default()
        }
    }

    /// Checks it (keys `curriculum.gravity.*`).
    pub fn validate(&self) -> Result<()> {
        let key = "curriculum.gravity";
        self.schedule.validate("curriculum.gravity.schedule")?;
        if self.values.is_empty() {
            return Err(CoreError::invalid(
                format!("{key}.values"),
                "needs at least one value",
            ));
        }
        if self.clock == GravityClock::Thresholds && self.values.len() != self.thresholds.len() + 1
        {
            return Err(CoreError::invalid(
                format!("{key}.values"),
                format!(
                    "needs one value per stage, {} for {} thresholds, got {}",
                    self.thresholds.len() + 1,
                    self.thresholds.len(),
                    self.values.len()
                ),
            ));
        }
        if self.thresholds.windows(2).any(|w| w[0] >= w[1]) {
            return Err(CoreError::invalid(
                format!("{key}.thresholds"),
                format!("must be strictly increasing, got {:?}", self.thresholds),
            ));
        }
        for &g in &self.values {
            check_finite_pos(key, "values", g)?;
        }
        Ok(())
    }
}

/// The gravity curriculum: owns [`TaskParams::gravity`].
pub type GravityCurriculum = PhasedCurriculum<GravitySettings>;

impl GravityCurriculum {
    /// Gravity magnitude now, m/s².
    pub fn gravity(&self) -> f64 {
        self.settings.values[self.applied_stage()]
    }
}

impl CurriculumStages for GravitySettings {
    common_stages!("gravity");
    fn stages(&self) -> usize {
        self.values.len()
    }
    fn threshold(&self, stage: usize) -> Option<(Counter, u64)> {
        (self.clock == GravityClock::Thresholds).then(|| (self.counter, self.thresholds[stage]))
    }
    fn clock_at(&self, stage: usize) -> String {
        match self.clock {
            GravityClock::Schedule => self.schedule.describe(),
            GravityClock::Thresholds => {
                let what = PhaseSchedule {
                    counter: self.counter,
                    first: 0,
                    every: self.thresholds.get(stage).copied().unwrap_or(0),
                    min_success_rate: 0.0,
                }
                .describe();
                format!("{what} from the start")
            }
        }
    }
    fn change(&self, stage: usize) -> String {
        let v = &self.values;
        format!("{:.2} → {:.2} m/s²", v[stage], v[stage + 1])
    }
    fn apply_at(&self, stage: usize, params: &mut TaskParams) {
        params.gravity = self.values[stage];
    }
    fn show(&self, stage: usize) -> String {
        format!("{:.2} m/s²", self.values[stage])
    }
}

fn describe_line(c: &dyn Curriculum, now: String) -> String {
    if !c.enabled() {
        format!("{}: off ({now})", c.name())
    } else if !c.is_started() {
        format!("{}: waiting ({now})", c.name())
    } else if c.is_complete() {
        format!("{} {}/{}: {now}", c.name(), c.stage(), c.num_stages() - 1)
    } else {
        let last = c
            .last_block_rate()
            .map(|r| format!(", last block {:.0} %", 100.0 * r))
            .unwrap_or_default();
        format!(
            "{} {}/{}: {now} [next: {}{last}]",
            c.name(),
            c.stage(),
            c.num_stages() - 1,
            c.clock()
        )
    }
}

// ---------------------------------------------------------------------------------------------
// Target
// ---------------------------------------------------------------------------------------------

/// Settings of the target curriculum (§IV-B): a fixed 0.8 m / 0° target until 25k successes, then
/// the yaw range grows by 15° per phase to 90°, then the height range by 0.1 m per phase to
/// `height_max`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct TargetSettings {
    /// Switched on. Off: the full range (yaw ≤ `yaw_max`, height in [`initial_height`,
    /// `height_max`]) throughout.
    ///
    /// [`initial_height`]: TargetSettings::initial_height
    pub enabled: bool,
    /// The fixed initial target height and the lower end of the height range, m.
    pub initial_height: f64,
    /// Yaw range increment per phase, degrees (15°; degrees because the paper and config files
    /// speak them, and they stay exact decimals).
    pub yaw_step_deg: f64,
    /// Final yaw range maximum, degrees (90°); [`TaskParams::target_yaw_max`] gets it in rad.
    pub yaw_max_deg: f64,
    /// Height range increment per phase, m (0.1 m).
    pub height_step: f64,
    /// Final height range maximum, m. 1.0 m for the paper's Aliengo–Go1 base policy; the Js01
    /// fine-tune uses 1.6 m (Simulation Setup) or 2.0 m (Appendix) — the paper says both, see
    /// [`TargetSettings::js01_setup`] and [`TargetSettings::js01_appendix`].
    pub height_max: f64,
    /// When phases advance; default 25k successes for the first (the paper) and 25k more per
    /// later phase (our choice: the paper is silent).
    pub schedule: PhaseSchedule,
}

impl Default for TargetSettings {
    fn default() -> Self {
        Self {
            enabled: true,
            initial_height: 0.8,
            yaw_step_deg: 15.0,
            yaw_max_deg: 90.0,
            height_step: 0.1,
            height_max: 1.0,
            schedule: PhaseSchedule::default(),
        }
    }
}

impl TargetSettings {
    /// The paper's Js01–Go2 fine-tune per "Simulation Setup": `h_max` = 1.6 m.
    pub fn js01_setup() -> Self {
        Self {
            height_max: 1.6,
            ..Self::default()
        }
    }

    /// The paper's Js01–Go2 fine-tune per the Appendix: `h_max` = 2.0 m.
    pub fn js01_appendix() -> Self {
        Self {
            height_max: 2.0,
            ..Self::default()
        }
    }

    /// Checks it (keys `curriculum.target.*`).
    pub fn validate(&self) -> Result<()> {
        let key = "curriculum.target";
        check_finite_pos(key, "initial_height", self.initial_height)?;
        check_finite_pos(key, "yaw_step_deg", self.yaw_step_deg)?;
        check_finite_pos(key, "height_step", self.height_step)?;
        if !(0.0..=180.0).contains(&self.yaw_max_deg) {
            return Err(CoreError::invalid(
                format!("{key}.yaw_max_deg"),
                format!("must be in [0, 180]°, got {}", self.yaw_max_deg),
            ));
        }
        if !(self.height_max.is_finite() && self.height_max >= self.initial_height) {
            return Err(CoreError::invalid(
                format!("{key}.height_max"),
                format!(
                    "must be finite and ≥ initial_height {}, got {}",
                    self.initial_height, self.height_max
                ),
            ));
        }
        self.schedule.validate("curriculum.target.schedule")
    }

    fn yaw_phases(&self) -> usize {
        phases_between(0.0, self.yaw_max_deg, self.yaw_step_deg)
    }

    /// (yaw range max, rad; height range max, m) at `stage`: yaw phases first, then height.
    fn ranges_at(&self, stage: usize) -> (f64, f64) {
        let (ny, nh) = (self.yaw_phases(), self.height_phases());
        let yaw_deg = stepped(0.0, self.yaw_max_deg, self.yaw_step_deg, stage.min(ny), ny);
        // deg / 180 first: 90° gives exactly 0.5 · π = FRAC_PI_2.
        let yaw = yaw_deg / 180.0 * PI;
        let height = stepped(
            self.initial_height,
            self.height_max,
            self.height_step,
            stage.saturating_sub(ny),
            nh,
        );
        (yaw, height)
    }

    fn height_phases(&self) -> usize {
        phases_between(self.initial_height, self.height_max, self.height_step)
    }
}

/// The target curriculum: owns [`TaskParams::target_yaw_max`],
/// [`TaskParams::target_height_min`] and [`TaskParams::target_height_max`].
pub type TargetCurriculum = PhasedCurriculum<TargetSettings>;

impl TargetCurriculum {
    /// (yaw range max, rad; height range max, m) now.
    pub fn ranges(&self) -> (f64, f64) {
        self.settings.ranges_at(self.applied_stage())
    }
}

impl CurriculumStages for TargetSettings {
    common_stages!("target");
    fn stages(&self) -> usize {
        1 + self.yaw_phases() + self.height_phases()
    }
    fn change(&self, stage: usize) -> String {
        let (y0, h0) = self.ranges_at(stage);
        let (y1, h1) = self.ranges_at(stage + 1);
        if y1 != y0 {
            format!("yaw max {:.0}° → {:.0}°", y0 * DEG, y1 * DEG)
        } else {
            format!("height max {h0:.2} → {h1:.2} m")
        }
    }
    fn apply_at(&self, stage: usize, params: &mut TaskParams) {
        let (yaw, height) = self.ranges_at(stage);
        params.target_yaw_max = yaw;
        params.target_height_min = self.initial_height;
        params.target_height_max = height;
    }
    fn show(&self, stage: usize) -> String {
        let (yaw, height) = self.ranges_at(stage);
        format!(
            "yaw ≤ {:.0}°, h ∈ [{:.2}, {height:.2}] m",
            yaw * DEG,
            self.initial_height
        )
    }
}

// ---------------------------------------------------------------------------------------------
// Initialization
// ---------------------------------------------------------------------------------------------

/// Settings of the initialization curriculum (§IV-C): Robot J's initial height 1.0 → 0.77 m and
/// orientation upright → prone over 15 linear phases.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct InitializationSettings {
    /// Switched on. Off: the stacked start (0.77 m, prone) throughout, as in the paper's
    /// "w/o initialization curriculum" ablation.
    pub enabled: bool,
    /// Initial height at stage 0, m (a free-fall gap above Robot L).
    pub height_start: f64,
    /// Initial height at the last stage, m (resting on Robot L).
    pub height_end: f64,
    /// Number of linear interpolation phases (15).
    pub phases: usize,
    /// When phases advance. The paper is silent; default 25k successes per phase, the target
    /// curriculum's number.
    pub schedule: PhaseSchedule,
}

impl Default for InitializationSettings {
    fn default() -> Self {
        Self {
            enabled: true,
            height_start: 1.0,
            height_end: 0.77,
            phases: 15,
            schedule: PhaseSchedule::default(),
        }
    }
}

impl InitializationSettings {
    /// Checks it (keys `curriculum.initialization.*`).
    pub fn validate(&self) -> Result<()> {
        let key = "curriculum.initialization";
        check_finite_pos(key, "height_start", self.height_start)?;
        check_finite_pos(key, "height_end", self.height_end)?;
        check_phases(key, self.phases)?;
        self.schedule.validate("curriculum.initialization.schedule")
    }
}

/// The initialization curriculum: owns [`TaskParams::init_height`] and
/// [`TaskParams::init_orientation`].
pub type InitializationCurriculum = PhasedCurriculum<InitializationSettings>;

impl InitializationCurriculum {
    /// (initial height, m; orientation interpolation, 0 upright … 1 prone) now.
    pub fn pose(&self) -> (f64, f64) {
        self.settings.pose_at(self.applied_stage())
    }
}

impl InitializationSettings {
    /// (initial height, m; orientation interpolation) after `k` phases.
    fn pose_at(&self, k: usize) -> (f64, f64) {
        let t = k as f64 / self.phases as f64;
        (lerp(self.height_start, self.height_end, t), t)
    }
}

impl CurriculumStages for InitializationSettings {
    common_stages!("initialization");
    fn stages(&self) -> usize {
        self.phases + 1
    }
    fn change(&self, stage: usize) -> String {
        let (h0, o0) = self.pose_at(stage);
        let (h1, t1) = self.pose_at(stage + 1);
        format!("height {h0:.3} → {h1:.3} m, orientation {o0:.3} → {t1:.3}")
    }
    fn apply_at(&self, stage: usize, params: &mut TaskParams) {
        let (h, o) = self.pose_at(stage);
        params.init_height = h;
        params.init_orientation = o;
    }
    fn show(&self, stage: usize) -> String {
        let (h, o) = self.pose_at(stage);
        format!("h₀ {h:.3} m, prone {:.0}%", o * 100.0)
    }
}

// ---------------------------------------------------------------------------------------------
// Delay
// ---------------------------------------------------------------------------------------------

/// Settings of the delay curriculum (§IV-D): the settling delay grows from 0 s to U[1.0, 1.6] s.
/// The range is ramped linearly, both ends at once: after phase k of n it is
/// [k/n · 1.0, k/n · 1.6] s.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct DelaySettings {
    /// Switched on. Off: the final range throughout.
    pub enabled: bool,
    /// Final lower end of the delay range, s.
    pub final_min: f64,
    /// Final upper end of the delay range, s.
    pub final_max: f64,
    /// Number of ramp phases. The paper is silent; default 10 (0.1 s / 0.16 s per phase).
    pub phases: usize,
    /// When phases advance; default 25k successes per phase (the paper is silent).
    pub schedule: PhaseSchedule,
}

impl Default for DelaySettings {
    fn default() -> Self {
        Self {
            enabled: true,
            final_min: 1.0,
            final_max: 1.6,
            phases: 10,
            schedule: PhaseSchedule::default(),
        }
    }
}

impl DelaySettings {
    /// Checks it (keys `curriculum.delay.*`).
    pub fn validate(&self) -> Result<()> {
        let key = "curriculum.delay";
        check_finite_nonneg(key, "final_min", self.final_min)?;
        check_finite_nonneg(key, "final_max", self.final_max)?;
        if self.final_min > self.final_max {
            return Err(CoreError::invalid(
                format!("{key}.final_min"),
                format!(
                    "must be ≤ final_max {}, got {}",
                    self.final_max, self.final_min
                ),
            ));
        }
        check_phases(key, self.phases)?;
        self.schedule.validate("curriculum.delay.schedule")
    }
}

/// The delay curriculum: owns [`TaskParams::settling_delay_min`] and
/// [`TaskParams::settling_delay_max`]; the environment samples the delay and clamps actions to
/// zero meanwhile.
pub type DelayCurriculum = PhasedCurriculum<DelaySettings>;

impl DelayCurriculum {
    /// The delay range now, s.
    pub fn range(&self) -> (f64, f64) {
        self.settings.range_at(self.applied_stage())
    }
}

impl DelaySettings {
    fn range_at(&self, k: usize) -> (f64, f64) {
        if k >= self.phases {
            return (self.final_min, self.final_max);
        }
        let t = k as f64 / self.phases as f64;
        (t * self.final_min, t * self.final_max)
    }
}

impl CurriculumStages for DelaySettings {
    common_stages!("delay");
    fn stages(&self) -> usize {
        self.phases + 1
    }
    fn change(&self, stage: usize) -> String {
        let (a0, b0) = self.range_at(stage);
        let (a1, b1) = self.range_at(stage + 1);
        format!("delay [{a0:.2}, {b0:.2}] → [{a1:.2}, {b1:.2}] s")
    }
    fn apply_at(&self, stage: usize, params: &mut TaskParams) {
        let (a, b) = self.range_at(stage);
        params.settling_delay_min = a;
        params.settling_delay_max = b;
    }
    fn show(&self, stage: usize) -> String {
        let (a, b) = self.range_at(stage);
        format!("delay [{a:.2}, {b:.2}] s")
    }
}

// ---------------------------------------------------------------------------------------------
// Flip torque assist
// ---------------------------------------------------------------------------------------------

/// Settings of the flip torque-assist curriculum (§IV-D): a 120 N·m pitching torque on Robot J,
/// decayed by 4 N·m per phase to 0.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct FlipSettings {
    /// Switched on. Default off: the paper uses it only to learn the front flip, after the base
    /// jump; see [`CurriculaSettings::flip_finetune`]. Off: 0 N·m.
    pub enabled: bool,
    /// Torque at stage 0, N·m.
    pub initial_torque: f64,
    /// Decrease per phase, N·m.
    pub step: f64,
    /// When phases advance; default 25k successes per phase (the paper is silent).
    pub schedule: PhaseSchedule,
}

impl Default for FlipSettings {
    fn default() -> Self {
        Self {
            enabled: false,
            initial_torque: 120.0,
            step: 4.0,
            schedule: PhaseSchedule::default(),
        }
    }
}

impl FlipSettings {
    /// Checks it (keys `curriculum.flip.*`).
    pub fn validate(&self) -> Result<()> {
        let key = "curriculum.flip";
        check_finite_nonneg(key, "initial_torque", self.initial_torque)?;
        check_finite_pos(key, "step", self.step)?;
        self.schedule.validate("curriculum.flip.schedule")
    }

    fn phases(&self) -> usize {
        phases_between(0.0, self.initial_torque, self.step)
    }

    fn torque_at(&self, k: usize) -> f64 {
        stepped(self.initial_torque, 0.0, self.step, k, self.phases())
    }
}

/// The flip torque-assist curriculum: owns [`TaskParams::flip_torque`].
pub type FlipCurriculum = PhasedCurriculum<FlipSettings>;

impl FlipCurriculum {
    /// Assist torque now, N·m (0 when disabled: the last stage's).
    pub fn torque(&self) -> f64 {
        self.settings.torque_at(self.applied_stage())
    }
}

impl CurriculumStages for FlipSettings {
    common_stages!("flip");
    fn stages(&self) -> usize {
        self.phases() + 1
    }
    fn change(&self, stage: usize) -> String {
        let (t0, t1) = (self.torque_at(stage), self.torque_at(stage + 1));
        format!("flip torque {t0:.1} → {t1:.1} N·m")
    }
    fn apply_at(&self, stage: usize, params: &mut TaskParams) {
        params.flip_torque = self.torque_at(stage);
    }
    fn show(&self, stage: usize) -> String {
        format!("{:.1} N·m", self.torque_at(stage))
    }
}

// ---------------------------------------------------------------------------------------------
// The set
// ---------------------------------------------------------------------------------------------

/// Settings of all five curricula (`[curriculum]` in a config file).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct CurriculaSettings {
    /// Run them one after another in the paper's order (gravity, target, initialization, delay,
    /// flip), each starting when the previous enabled one completes; `false` runs them all from
    /// the first update.
    pub sequential: bool,
    /// Gravity curriculum.
    pub gravity: GravitySettings,
    /// Target curriculum.
    pub target: TargetSettings,
    /// Initialization curriculum.
    pub initialization: InitializationSettings,
    /// Delay curriculum.
    pub delay: DelaySettings,
    /// Flip torque-assist curriculum (off by default).
    pub flip: FlipSettings,
}

impl Default for CurriculaSettings {
    fn default() -> Self {
        Self {
            sequential: true,
            gravity: GravitySettings::default(),
            target: TargetSettings::default(),
            initialization: InitializationSettings::default(),
            delay: DelaySettings::default(),
            flip: FlipSettings::default(),
        }
    }
}

impl CurriculaSettings {
    /// The paper's clocks: gravity at 15k / 20k / 25k skrl timesteps, 25k successes for every
    /// other phase.
    pub fn paper() -> Self {
        let mut s = Self {
            gravity: GravitySettings::paper(),
            ..Self::default()
        };
        s.target.schedule = PhaseSchedule::paper();
        s.initialization.schedule = PhaseSchedule::paper();
        s.delay.schedule = PhaseSchedule::paper();
        s.flip.schedule = PhaseSchedule::paper();
        s
    }

    /// The front-flip fine-tune: the base curricula finished (disabled, so at their final
    /// values) and only the torque assist running.
    pub fn flip_finetune() -> Self {
        let mut s = Self::default();
        s.gravity.enabled = false;
        s.target.enabled = false;
        s.initialization.enabled = false;
        s.delay.enabled = false;
        s.flip.enabled = true;
        s
    }

    /// These settings with every curriculum switched off, so that each applies its final
    /// values (keeping this config's `height_max`, delay range, …): the full task, for
    /// evaluation.
    pub fn finished(&self) -> Self {
        let mut s = self.clone();
        s.gravity.enabled = false;
        s.target.enabled = false;
        s.initialization.enabled = false;
        s.delay.enabled = false;
        s.flip.enabled = false;
        s
    }

    /// Every curriculum off: the nominal task ([`TaskParams::default`]) from the start.
    pub fn disabled() -> Self {
        Self::default().finished()
    }

    /// Checks every curriculum's settings.
    pub fn validate(&self) -> Result<()> {
        self.gravity.validate()?;
        self.target.validate()?;
        self.initialization.validate()?;
        self.delay.validate()?;
        self.flip.validate()
    }
}

/// The five curricula, updated together. Serialise it into checkpoints.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct CurriculumSet {
    sequential: bool,
    gravity: GravityCurriculum,
    target: TargetCurriculum,
    initialization: InitializationCurriculum,
    delay: DelayCurriculum,
    flip: FlipCurriculum,
}

impl CurriculumSet {
    /// Validates the settings. Sequential: the first enabled curriculum starts at zero
    /// statistics, the others wait; otherwise all start at zero.
    pub fn new(settings: CurriculaSettings) -> Result<Self> {
        settings.validate()?;
        let mut set = Self {
            sequential: settings.sequential,
            gravity: GravityCurriculum::new(settings.gravity)?,
            target: TargetCurriculum::new(settings.target)?,
            initialization: InitializationCurriculum::new(settings.initialization)?,
            delay: DelayCurriculum::new(settings.delay)?,
            flip: FlipCurriculum::new(settings.flip)?,
        };
        if set.sequential {
            let mut first = true;
            for c in set.progresses_mut() {
                if c.0 && first {
                    first = false;
                } else {
                    *c.1 = Progress::waiting();
                }
            }
        }
        Ok(set)
    }

    fn progresses_mut(&mut self) -> [(bool, &mut Progress); 5] {
        [
            (self.gravity.settings.enabled, &mut self.gravity.progress),
            (self.target.settings.enabled, &mut self.target.progress),
            (
                self.initialization.settings.enabled,
                &mut self.initialization.progress,
            ),
            (self.delay.settings.enabled, &mut self.delay.progress),
            (self.flip.settings.enabled, &mut self.flip.progress),
        ]
    }

    /// Re-checks the settings inside, e.g. after loading a checkpoint (deserialising does not
    /// validate).
    pub fn validate(&self) -> Result<()> {
        self.gravity.settings.validate()?;
        self.target.settings.validate()?;
        self.initialization.settings.validate()?;
        self.delay.settings.validate()?;
        self.flip.settings.validate()
    }

    /// The curricula in order.
    pub fn curricula(&self) -> [&dyn Curriculum; 5] {
        [
            &self.gravity,
            &self.target,
            &self.initialization,
            &self.delay,
            &self.flip,
        ]
    }

    fn curricula_mut(&mut self) -> [&mut dyn Curriculum; 5] {
        [
            &mut self.gravity,
            &mut self.target,
            &mut self.initialization,
            &mut self.delay,
            &mut self.flip,
        ]
    }

    /// Gravity curriculum.
    pub fn gravity(&self) -> &GravityCurriculum {
        &self.gravity
    }
    /// Target curriculum.
    pub fn target(&self) -> &TargetCurriculum {
        &self.target
    }
    /// Initialization curriculum.
    pub fn initialization(&self) -> &InitializationCurriculum {
        &self.initialization
    }
    /// Delay curriculum.
    pub fn delay(&self) -> &DelayCurriculum {
        &self.delay
    }
    /// Flip torque-assist curriculum.
    pub fn flip(&self) -> &FlipCurriculum {
        &self.flip
    }

    /// Updates the curricula in order and returns their transitions (at most one each; in
    /// sequential mode at most one in all, except where a curriculum completes and the next
    /// one's first threshold is 0). In sequential mode a curriculum starts, with thresholds
    /// measured from `stats`, in the update where the previous enabled one completes.
    pub fn update(&mut self, stats: &TrainingStats) -> Vec<Transition> {
        let sequential = self.sequential;
        let mut out = Vec::new();
        for c in self.curricula_mut() {
            if !c.enabled() {
                continue;
            }
            if !c.is_started() {
                c.start(stats);
            }
            if let Some(t) = c.update(stats) {
                out.push(t);
            }
            if sequential && !c.is_complete() {
                break;
            }
        }
        out
    }

    /// Writes every curriculum's parameters.
    pub fn apply(&self, params: &mut TaskParams) {
        for c in self.curricula() {
            c.apply(params);
        }
    }

    /// The task parameters now.
    pub fn params(&self) -> TaskParams {
        let mut p = TaskParams::default();
        self.apply(&mut p);
        p
    }

    /// The curriculum now counting towards its next stage (in sequential mode the first
    /// enabled one not complete; `None` when all are complete).
    pub fn active(&self) -> Option<&dyn Curriculum> {
        self.curricula()
            .into_iter()
            .find(|c| c.enabled() && !c.is_complete())
    }

    /// Whether every curriculum is complete (or disabled).
    pub fn is_complete(&self) -> bool {
        self.curricula().iter().all(|c| c.is_complete())
    }

    /// Stages passed over all enabled curricula, for one progress bar.
    pub fn stage(&self) -> usize {
        self.curricula()
            .iter()
            .filter(|c| c.enabled())
            .map(|c| c.stage())
            .sum()
    }

    /// Stage advances over all enabled curricula until complete (the bar's length).
    pub fn num_stages(&self) -> usize {
        self.curricula()
            .iter()
            .filter(|c| c.enabled())
            .map(|c| c.num_stages() - 1)
            .sum()
    }

    /// One line per curriculum, joined by `"; "`.
    pub fn describe(&self) -> String {
        let parts: Vec<String> = self.curricula().iter().map(|c| c.describe()).collect();
        parts.join("; ")
    }
}
