//! The PPO core shared by MAPPO, IPPO and single-agent PPO: configuration (defaults = the
//! Co-jump paper's hyper-parameter table, the rest from Isaac Lab's skrl MAPPO config the paper
//! most likely started from), the diagonal Gaussian, GAE, the clipped losses and the
//! KL-adaptive learning rate.
//!
//! # Time-outs and terminations
//! An episode that **terminates** (failure) has no future: its last step's GAE target is the
//! reward alone. An episode that is **truncated** (time-out) would have gone on, so its last
//! reward is bootstrapped with the value of the *final* state of that episode — the
//! observation/state the env reports in `final_obs` / `final_state` before the auto-reset —
//! `r ← r + γ·V(s_final)`, and the GAE trace is cut there (the next row belongs to a new
//! episode). This is the exact bootstrap; skrl's `time_limit_bootstrap` and rsl_rl use
//! `V(s_t)` of the *current* state instead (skrl #449, rsl_rl #20/#151). An env step that is
//! both terminated and truncated counts as terminated.
//!
//! # Losses (per minibatch, per agent)
//! * Policy: `−mean(min(A·ρ, A·clip(ρ, 1 ± ratio_clip)))`, `ρ = exp(log π − log π_old)`,
//!   `A` normalised over the whole rollout (`(A − mean)/(std + 1e-8)`).
//! * Value, in the value scaler's normalised units, `value_loss_scale ×` one of
//!   [`ValueClip`]: the default [`ValueClip::Skrl`] is skrl's form (the paper's trainer):
//!   `MSE(R, v_old + clip(v − v_old, ±value_clip))` — no `max`, so no gradient once the
//!   prediction leaves the band; [`ValueClip::Max`] is rsl_rl's / PPO2's
//!   `max((v − R)², (v_clip − R)²)`.
//! * Entropy: `−entropy_coef · mean(entropy)` (0 in the paper's config).
//! * One global grad-norm clip over actor, log-std and critic (torch's `clip_grad_norm_`),
//!   one Adam step for the three.
//!
//! # KL-adaptive learning rate (skrl `KLAdaptiveLR`)
//! Once per epoch with the mean approximate KL `mean((ρ − 1) − log ρ)` of its minibatches:
//! `lr ← max(lr / lr_factor, lr_min)` if `KL > kl_factor · threshold`, `lr ←
//! min(lr · lr_factor, lr_max)` if `KL < threshold / kl_factor`. Defaults: threshold 0.016,
//! factors 2 and 1.5, bounds `[1e-6, 1e-2]` (skrl's).
//!
//! An optional `kl_threshold_final` anneals the target itself: it moves geometrically from
//! `kl_threshold` at the first iteration to `kl_threshold_final` at the last one of the
//! horizon set by [`Trainer::set_horizon`](crate::Trainer::set_horizon) (the run's
//! iteration budget), so the rule lowers the learning rate as the budget ends — the
//! KL-adaptive counterpart of CleanRL's linear `anneal_lr` (annealing the rate itself would
//! be undone by the rule, which raises it whenever the KL falls under the target).
//!
//! # Mirror augmentation
//! With [`Symmetry::Augment`] every minibatch also holds the mirror image of each of its
//! samples (rsl_rl's symmetry augmentation, Mittal et al. 2024): observation, state and action
//! mirrored by the env's signed permutations, with the sample's advantage, return, old value
//! and old log-probability. The raw inputs are mirrored before the rollout's frozen
//! normalisers. The policy and value losses average over both halves; the KL that drives the
//! adaptive learning rate is the originals' alone (the mirrored samples' ratio also measures
//! how far the policy is from symmetric, which is not a step size). Reusing the original's
//! old log-probability and value for its image (rsl_rl's choice) treats the image as drawn by
//! the old policy's mirror image, which is exact for a symmetric policy; the ratio clip bounds
//! the rest. Twice the samples per gradient step: about twice the update's time, none of the
//! rollout's (at the Co-jump's first stage about 1.2× per iteration, the update then being
//! about half of it).
//!
//! # Normalisers
//! Observations and the centralized state are normalised with the statistics frozen at the
//! start of a rollout; the rollout's raw data is merged into them after it (so the stored
//! inputs and `log π_old` stay consistent; skrl instead updates during epoch 0). The value
//! scaler is updated once per rollout with the returns (skrl updates it with the values and
//! the returns); values and returns are then trained in its normalised units.

use serde::{Deserialize, Serialize};

use crate::error::{Result, TrainError};
use crate::mlp::{AdamConfig, PAPER_HIDDEN};

/// Which algorithm a trainer runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    /// Per-agent actor on its own observation, per-agent critic on the centralized state.
    Mappo,
    /// Per-agent actor and critic, both on the agent's own observation.
    Ippo,
    /// One agent, actor and critic on its observation.
    Ppo,
}

/// How the value loss is clipped (see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ValueClip {
    /// skrl: `MSE(R, v_old + clip(v − v_old, ±c))`.
    Skrl,
    /// rsl_rl / PPO2: `max((v − R)², (v_clip − R)²)`.
    Max,
    /// Plain `MSE(R, v)`.
    None,
}

/// Whether the update also learns from the mirror images of the rollout's samples (see the
/// [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Symmetry {
    /// The rollout's samples only (the paper's, skrl's).
    #[default]
    None,
    /// Every minibatch twice: as collected and mirrored by the env's
    /// [`MultiAgentVecEnv::mirror`](crate::MultiAgentVecEnv::mirror) (rsl_rl's symmetry
    /// augmentation).
    Augment,
}

/// Every hyper-parameter of a trainer. `Default` is the paper's table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PpoConfig {
    /// Algorithm.
    pub mode: Mode,
    /// Actor hidden sizes.
    pub actor_hidden: Vec<usize>,
    /// Critic hidden sizes.
    pub critic_hidden: Vec<usize>,
    /// Env steps per rollout (16).
    pub rollout: usize,
    /// Passes over a rollout per update (5).
    pub epochs: usize,
    /// Minibatches per epoch (4).
    pub minibatches: usize,
    /// Discount γ (0.99).
    pub gamma: f64,
    /// GAE λ (0.95).
    pub lambda: f64,
    /// Initial learning rate (5e-4).
    pub learning_rate: f64,
    /// KL-adaptive threshold (0.016); `None` keeps the learning rate fixed.
    pub kl_threshold: Option<f64>,
    /// KL target at the end of the horizon (see the [module docs](self)); `None` (the
    /// default, skrl's) keeps `kl_threshold` throughout. Needs `kl_threshold`.
    #[serde(default)]
    pub kl_threshold_final: Option<f64>,
    /// KL band factor (2).
    pub kl_factor: f64,
    /// Learning-rate factor (1.5).
    pub lr_factor: f64,
    /// Lower learning-rate bound (1e-6).
    pub lr_min: f64,
    /// Upper learning-rate bound (1e-2).
    pub lr_max: f64,
    /// PPO ratio clip (0.2).
    pub ratio_clip: f32,
    /// Value clip in normalised units (0.2).
    pub value_clip: f32,
    /// Value-clip form.
    pub value_clip_mode: ValueClip,
    /// Value-loss weight (2.0, Isaac Lab's skrl MAPPO config).
    pub value_loss_scale: f32,
    /// Entropy bonus weight (0).
    pub entropy_coef: f32,
    /// Global grad-norm clip (1.0); 0 disables it.
    pub grad_norm_clip: f32,
    /// Initial log-std (0).
    pub initial_log_std: f32,
    /// Log-std lower clamp (−20).
    pub log_std_min: f32,
    /// Log-std upper clamp (2).
    pub log_std_max: f32,
    /// Normalise observations and the centralized state (true).
    pub normalize_inputs: bool,
    /// Normalise values/returns (true).
    pub normalize_values: bool,
    /// Clamp of normalised inputs (5; skrl's, which also clamps values with it).
    pub scaler_clip: f32,
    /// Clamp of normalised values and returns (5, skrl's shared clamp). A wider one keeps rare
    /// large returns — the first successes — representable instead of clipped to 5 σ.
    #[serde(default = "default_value_scaler_clip")]
    pub value_scaler_clip: f32,
    /// Leave the samples whose actions the env ignored
    /// ([`MultiAgentVecEnv::actions_ignored`](crate::MultiAgentVecEnv::actions_ignored), e.g.
    /// the settling delay) out of the policy loss, the KL and the advantage normalisation
    /// (the value loss keeps them). Their reward and next state do not depend on the action,
    /// so they add only variance to the policy gradient. Off: skrl's behaviour.
    #[serde(default)]
    pub mask_ignored_actions: bool,
    /// Mirror augmentation of the update ([`Symmetry::None`]: off, the paper's).
    #[serde(default)]
    pub symmetry: Symmetry,
    /// Adam constants.
    pub adam: AdamConfig,
    /// Seed of network initialisation, action noise and minibatch shuffles.
    pub seed: u64,
    /// Matmul threads (1 = sequential).
    pub threads: usize,
}

fn default_value_scaler_clip() -> f32 {
    5.0
}

impl Default for PpoConfig {
    fn default() -> Self {
        PpoConfig {
            mode: Mode::Mappo,
            actor_hidden: PAPER_HIDDEN.to_vec(),
            critic_hidden: PAPER_HIDDEN.to_vec(),
            rollout: 16,
            epochs: 5,
            minibatches: 4,
            gamma: 0.99,
            lambda: 0.95,
            learning_rate: 5e-4,
            kl_threshold: Some(0.016),
            kl_threshold_final: None,
            kl_factor: 2.0,
            lr_factor: 1.5,
            lr_min: 1e-6,
            lr_max: 1e-2,
            ratio_clip: 0.2,
            value_clip: 0.2,
            value_clip_mode: ValueClip::Skrl,
            value_loss_scale: 2.0,
            entropy_coef: 0.0,
            grad_norm_clip: 1.0,
            initial_log_std: 0.0,
            log_std_min: -20.0,
            log_std_max: 2.0,
            normalize_inputs: true,
            normalize_values: true,
            scaler_clip: 5.0,
            value_scaler_clip: default_value_scaler_clip(),
            mask_ignored_actions: false,
            symmetry: Symmetry::None,
            adam: AdamConfig::default(),
            seed: 0,
            threads: 1,
        }
    }
}

impl PpoConfig {
    /// The KL target at `progress` ∈ [0, 1] through the horizon (clamped): `kl_threshold`,
    /// moved geometrically towards `kl_threshold_final` when that is set.
    pub fn kl_threshold_at(&self, progress: f64) -> Option<f64> {
        let th = self.kl_threshold?;
        Some(match self.kl_threshold_final {
            None => th,
            Some(end) => th * (end / th).powf(progress.clamp(0.0, 1.0)),
        })
    }

    /// Refuses out-of-range values.
    ///
    /// # Errors
    /// [`TrainError::Config`] naming the field.
    pub fn validate(&self) -> Result<()> {
        let bad = |field: &'static str, reason: &str| {
            Err(TrainError::Config {
                field,
                reason: reason.to_string(),
            })
        };
        let pos = |x: f64| x.is_finite() && x > 0.0;
        if self.rollout == 0 {
            return bad("rollout", "must be ≥ 1");
        }
        if self.epochs == 0 {
            return bad("epochs", "must be ≥ 1");
        }
        if self.minibatches == 0 {
            return bad("minibatches", "must be ≥ 1");
        }
        if !(0.0..=1.0).contains(&self.gamma) {
            return bad("gamma", "must be in [0, 1]");
        }
        if !(0.0..=1.0).contains(&self.lambda) {
            return bad("lambda", "must be in [0, 1]");
        }
        if !pos(self.learning_rate) {
            return bad("learning_rate", "must be finite and > 0");
        }
        if !(pos(self.lr_min) && pos(self.lr_max) && self.lr_min <= self.lr_max) {
            return bad("lr_min/lr_max", "need 0 < lr_min ≤ lr_max");
        }
        if let Some(k) = self.kl_threshold {
            if !pos(k) {
                return bad("kl_threshold", "must be finite and > 0");
            }
            if !(self.kl_factor > 1.0 && self.lr_factor > 1.0) {
                return bad("kl_factor/lr_factor", "must be > 1");
            }
        }
        match (self.kl_threshold, self.kl_threshold_final) {
            (_, Some(k)) if !pos(k) => return bad("kl_threshold_final", "must be finite and > 0"),
            (None, Some(_)) => {
                return bad(
                    "kl_threshold_final",
                    "needs kl_threshold (the KL-adaptive rule)",
                )
            }
            _ => {}
        }
        for (f, v) in [
            ("ratio_clip", self.ratio_clip),
            ("value_clip", self.value_clip),
            ("scaler_clip", self.scaler_clip),
            ("value_scaler_clip", self.value_scaler_clip),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(f, "must be finite and > 0");
            }
        }
        for (f, v) in [
            ("value_loss_scale", self.value_loss_scale),
            ("entropy_coef", self.entropy_coef),
            ("grad_norm_clip", self.grad_norm_clip),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(f, "must be finite and ≥ 0");
            }
        }
        if !(self.log_std_min.is_finite()
            && self.log_std_max.is_finite()
            && self.log_std_min <= self.log_std_max
            && self.initial_log_std.is_finite())
        {
            return bad("log_std", "need finite log_std_min ≤ log_std_max");
        }
        if self.actor_hidden.contains(&0) || self.critic_hidden.contains(&0) {
            return bad("hidden sizes", "a layer has size 0");
        }
        // Bounds of core's policy format; they also keep a forged checkpoint config from
        // asking for absurd allocations.
        let max_w = cojump_core::policy::MAX_WIDTH;
        if self.actor_hidden.len() > 62 || self.critic_hidden.len() > 62 {
            return bad("hidden sizes", "more than 62 hidden layers");
        }
        if self
            .actor_hidden
            .iter()
            .chain(&self.critic_hidden)
            .any(|&w| w > max_w)
        {
            return bad("hidden sizes", "a layer is wider than 65 536");
        }
        if self.rollout > 1 << 20 || self.epochs > 1 << 16 || self.minibatches > 1 << 24 {
            return bad("rollout/epochs/minibatches", "out of range");
        }
        if self.threads == 0 {
            return bad("threads", "must be ≥ 1");
        }
        Ok(())
    }
}

/// `½·ln(2π)`.
pub const HALF_LN_2PI: f64 = 0.918_938_533_204_672_8;

/// Log-density of `a` under `N(mean, exp(log_std)²)` summed over dims (f64).
pub fn gaussian_log_prob(a: &[f32], mean: &[f32], log_std: &[f32]) -> f64 {
    let mut s = 0.0;
    for d in 0..a.len() {
        let ls = f64::from(log_std[d]);
        let z = (f64::from(a[d]) - f64::from(mean[d])) * (-ls).exp();
        s += -0.5 * z * z - ls - HALF_LN_2PI;
    }
    s
}

/// Generalised advantage estimation over a time-major rollout (`T × N`): writes advantages
/// and returns (`adv + value`). `rewards` already hold the time-out bootstrap; `done[t·N+i]`
/// cuts the trace after step `t` (terminated or truncated); `last_values` are the values of
/// the observations after the last step.
///
/// # Errors
/// [`TrainError::Shape`] when the lengths disagree.
pub fn gae(
    rewards: &[f64],
    values: &[f64],
    done: &[bool],
    last_values: &[f64],
    gamma: f64,
    lambda: f64,
    adv: &mut [f64],
    ret: &mut [f64],
) -> Result<()> {
    let n = last_values.len();
    let len = rewards.len();
    for (what, got) in [
        ("gae values", values.len()),
        ("gae done", done.len()),
        ("gae advantages", adv.len()),
        ("gae returns", ret.len()),
    ] {
        if got != len {
            return Err(crate::error::shape(what, len, got));
        }
    }
    if n == 0 || !len.is_multiple_of(n) {
        return Err(crate::error::shape("gae rows (multiple of envs)", n, len));
    }
    let t_len = len / n;
    for i in 0..n {
        let mut next_adv = 0.0;
        let mut next_v = last_values[i];
        for t in (0..t_len).rev() {
            let k = t * n + i;
            let nd = if done[k] { 0.0 } else { 1.0 };
            let delta = rewards[k] + gamma * nd * next_v - values[k];
            next_adv = delta + gamma * lambda * nd * next_adv;
            adv[k] = next_adv;
            ret[k] = next_adv + values[k];
            next_v = values[k];
        }
    }
    Ok(())
}

/// skrl's KL-adaptive rule (see the [module docs](self)) with the target at `progress`
/// through the horizon ([`PpoConfig::kl_threshold_at`]); returns the new learning rate.
pub fn kl_adaptive_lr(config: &PpoConfig, lr: f64, kl: f64, progress: f64) -> f64 {
    match config.kl_threshold_at(progress) {
        None => lr,
        Some(th) => {
            if kl > th * config.kl_factor {
                (lr / config.lr_factor).max(config.lr_min)
            } else if kl < th / config.kl_factor {
                (lr * config.lr_factor).min(config.lr_max)
            } else {
                lr
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gae_matches_hand_computation() {
        // One env, three steps, episode cut after step 1.
        let r = [1.0, 2.0, 3.0];
        let v = [0.5, 0.25, 1.0];
        let d = [false, true, false];
        let mut adv = [0.0; 3];
        let mut ret = [0.0; 3];
        gae(&r, &v, &d, &[2.0], 0.9, 0.8, &mut adv, &mut ret).unwrap();
        let a2 = 3.0 + 0.9 * 2.0 - 1.0;
        let a1 = 2.0 - 0.25;
        let a0 = 1.0 + 0.9 * 0.25 - 0.5 + 0.9 * 0.8 * a1;
        for (x, y) in adv.iter().zip([a0, a1, a2]) {
            assert!((x - y).abs() < 1e-12);
        }
        assert!((ret[0] - (a0 + 0.5)).abs() < 1e-12);
    }

    #[test]
    fn kl_rule() {
        let c = PpoConfig::default();
        assert!((kl_adaptive_lr(&c, 1e-3, 0.05, 0.0) - 1e-3 / 1.5).abs() < 1e-15);
        assert!((kl_adaptive_lr(&c, 1e-3, 0.001, 0.0) - 1.5e-3).abs() < 1e-15);
        assert_eq!(kl_adaptive_lr(&c, 1e-3, 0.016, 0.0), 1e-3);
        assert_eq!(kl_adaptive_lr(&c, 1e-2, 0.0, 0.0), 1e-2);
        assert_eq!(kl_adaptive_lr(&c, 1e-6, 1.0, 0.0), 1e-6);
        // Without a final target the progress changes nothing.
        assert_eq!(kl_adaptive_lr(&c, 1e-3, 0.016, 1.0), 1e-3);
    }

    #[test]
    fn kl_target_anneals_geometrically_over_the_horizon() {
        let c = PpoConfig {
            kl_threshold_final: Some(0.004),
            ..PpoConfig::default()
        };
        c.validate().unwrap();
        let at = |p: f64| c.kl_threshold_at(p).unwrap();
        assert!((at(0.0) - 0.016).abs() < 1e-15);
        assert!((at(1.0) - 0.004).abs() < 1e-15);
        assert!((at(0.5) - 0.008).abs() < 1e-15);
        assert_eq!(at(2.0), at(1.0));
        assert_eq!(at(-1.0), at(0.0));
        // A KL on target at the start is over the band at the end: the rate falls.
        assert_eq!(kl_adaptive_lr(&c, 1e-3, 0.016, 0.0), 1e-3);
        assert!((kl_adaptive_lr(&c, 1e-3, 0.016, 1.0) - 1e-3 / 1.5).abs() < 1e-15);
        // Bad values are named.
        for bad in [
            PpoConfig {
                kl_threshold_final: Some(0.0),
                ..PpoConfig::default()
            },
            PpoConfig {
                kl_threshold: None,
                kl_threshold_final: Some(0.004),
                ..PpoConfig::default()
            },
        ] {
            let e = bad.validate().unwrap_err().to_string();
            assert!(e.contains("kl_threshold_final"), "{e}");
        }
    }
}
