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
    success: bool,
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
    /// An empty episode.
    pub const fn new() -> Self {
        EpisodeAccumulator {
            duration: 0.0,
            steps: 0,
            height_diff_integral: 0.0,
            peak_height_diff: f64::NEG_INFINITY,
            peak_jumper_height: f64::NEG_INFINITY,
            target_error: None,
            success: false,
            energy_launcher: 0.0,
            energy_jumper: 0.0,
        }
    }

    /// Starts a new episode.
    pub fn reset(&mut self) {
        *self = Self::new();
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
            ],
        )?;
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
        if s.touchdown && self.target_error.is_none() {
            let dx = s.jumper_xy[0] - s.target_xy[0];
            let dy = s.jumper_xy[1] - s.target_xy[1];
            self.target_error = Some(libm::hypot(dx, dy));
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
        }
    }
}

/// Mean ± standard deviation of one metric.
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
            power_jumper: Stat::of(e.map(|m| m.power_jumper)),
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
            power_jumper: Stat::of(s.map(|a| a.power_jumper.mean)),
        }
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
