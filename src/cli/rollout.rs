//! `cojump rollout`: runs episodes of a task config under a fixed policy (zero, random, or the
//! scripted open-loop crouch-and-extend jump) on the vectorised env and reports the paper's
//! metrics and every reward term's episode sum per robot.
//!
//! Deterministic: env `i` is seeded by `(seed, i)`, random actions are drawn on the main thread
//! from one stream per env, and the first `episodes` episodes to finish *in env order within a
//! step* are kept, so the result is the same at any thread count.

use cojump_core::curriculum::{CurriculaSettings, CurriculumSet, TaskParams};
use cojump_core::metrics::{Aggregate, EpisodeMetrics};
use cojump_core::randomization::EpisodeRng;
use cojump_core::task::observation::ACTION_DIM;
use cojump_core::task::reward::{RewardTerms, N_TERMS};
use serde_json::{json, Value};

use super::CliError;
use crate::config::TaskConfig;
use crate::vec_env::VecEnv;

/// The fixed policies `rollout` can run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FixedPolicy {
    /// All-zero actions: both robots hold their default pose.
    Zero,
    /// Uniform actions in `[−1, 1]`.
    Random,
    /// After the settling delay: a 0.5 s ramped crouch of both robots, a 0.2 s full
    /// extension, then the default pose ([`cojump_core::task::scripted`]).
    Scripted,
}

flag_values!(FixedPolicy, "policy", "zero" => Zero, "random" => Random, "scripted" => Scripted);

/// Which task parameters the episodes run under.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Every curriculum at its first stage (what training starts with).
    Initial,
    /// Every curriculum complete: the full task (the paper's evaluation).
    Final,
    /// Where a run's curricula are now (`eval` of a run or an exported policy only).
    Current,
}

flag_values!(Stage, "stage", "initial" => Initial, "final" => Final, "current" => Current);

/// The task parameters of `stage` under `curricula` ([`Stage::Current`] needs a run: an error
/// here).
pub fn stage_params(curricula: &CurriculaSettings, stage: Stage) -> Result<TaskParams, CliError> {
    let s = match stage {
        Stage::Initial => curricula.clone(),
        Stage::Final => curricula.finished(),
        Stage::Current => {
            return Err(CliError(
                "--stage current needs a run (eval --checkpoint or --policy)".into(),
            ))
        }
    };
    Ok(CurriculumSet::new(s)?.params())
}

// `cojump replay` drives the same jump through this path.
pub use cojump_core::task::scripted::scripted_action;

/// What a rollout measured.
#[derive(Debug, Clone)]
pub struct RolloutResult {
    /// The finished episodes, in completion order.
    pub episodes: Vec<EpisodeMetrics>,
    /// Per-term reward sums of each episode: `[launcher, jumper]`.
    pub terms: Vec<[RewardTerms; 2]>,
    /// Policy steps of the whole batch taken.
    pub batch_steps: u64,
}

/// Runs `episodes` episodes of `cfg` on `envs` parallel envs (handing them to `picker`, if
/// any: `cojump rollout --replay`).
#[allow(clippy::too_many_arguments)]
pub fn rollout(
    cfg: &TaskConfig,
    policy: FixedPolicy,
    stage: Stage,
    episodes: usize,
    envs: usize,
    seed: u64,
    threads: usize,
    mut picker: Option<&mut crate::replay::EpisodePicker>,
) -> Result<RolloutResult, CliError> {
    if episodes == 0 {
        return Err(CliError("--episodes must be ≥ 1".into()));
    }
    let (launcher, jumper) = cfg
        .models()
        .map_err(|(k, r)| CliError(format!("{k}: {r}")))?;
    let envs = envs.clamp(1, episodes);
    let mut venv = VecEnv::new(&launcher, &jumper, &cfg.env, envs, seed, threads)
        .map_err(|e| CliError(e.to_string()))?;
    let params = stage_params(&cfg.curriculum, stage)?;
    venv.reset_all(&params)
        .map_err(|e| CliError(e.to_string()))?;
    if let Some(p) = picker.as_deref_mut() {
        p.begin(&venv, seed);
    }
    let mut rngs: Vec<EpisodeRng> = (0..envs)
        .map(|i| EpisodeRng::new(seed ^ 0x5eed_fac7_10e5_0001, i as u64, 0))
        .collect();
    let mut al = vec![[0.0f32; ACTION_DIM]; envs];
    let mut aj = vec![[0.0f32; ACTION_DIM]; envs];
    let mut out = RolloutResult {
        episodes: Vec::with_capacity(episodes),
        terms: Vec::with_capacity(episodes),
        batch_steps: 0,
    };
    // A time-out bounds every episode; this bounds the loop should an env never end one.
    let max_steps = (cfg.env.success.episode_length / cfg.env.policy_dt()).ceil() as u64 + 2;
    let max_batch_steps = max_steps * (episodes.div_ceil(envs) as u64 + 1);
    while out.episodes.len() < episodes {
        if out.batch_steps > max_batch_steps {
            return Err(CliError(format!(
                "no episode ended within {max_batch_steps} steps"
            )));
        }
        for i in 0..envs {
            match policy {
                FixedPolicy::Zero => {
                    al[i] = [0.0; ACTION_DIM];
                    aj[i] = [0.0; ACTION_DIM];
                }
                FixedPolicy::Random => {
                    let r = &mut rngs[i];
                    al[i] = std::array::from_fn(|_| r.uniform(-1.0, 1.0) as f32);
                    aj[i] = std::array::from_fn(|_| r.uniform(-1.0, 1.0) as f32);
                }
                FixedPolicy::Scripted => {
                    let e = venv.env(i);
                    let k = e.step_count().saturating_sub(e.settle_steps());
                    al[i] = scripted_action(k, true);
                    aj[i] = scripted_action(k, false);
                }
            }
        }
        if let Some(p) = picker.as_deref_mut() {
            p.actions(&al, &aj);
        }
        venv.step(&al, &aj).map_err(|e| CliError(e.to_string()))?;
        if let Some(p) = picker.as_deref_mut() {
            p.stepped(&venv);
        }
        let b = venv.output();
        out.batch_steps += 1;
        for i in 0..envs {
            if let (Some(m), Some(t)) = (b.metrics[i], b.final_terms[i]) {
                if out.episodes.len() < episodes {
                    out.episodes.push(m);
                    out.terms.push(t);
                }
            }
        }
    }
    Ok(out)
}

/// Mean per-term episode sums `[launcher, jumper]` as JSON `{term: {launcher, jumper}}` and
/// as table lines.
pub fn term_summary(terms: &[[RewardTerms; 2]]) -> (Value, Vec<String>) {
    let n = terms.len().max(1) as f64;
    let mut map = serde_json::Map::new();
    let mut lines = vec![format!(
        "{:<24} {:>12} {:>12}",
        "reward term (episode sum)", "launcher", "jumper"
    )];
    let mut totals = [0.0; 2];
    for k in 0..N_TERMS {
        let l = terms.iter().map(|t| t[0].values[k]).sum::<f64>() / n;
        let j = terms.iter().map(|t| t[1].values[k]).sum::<f64>() / n;
        totals[0] += l;
        totals[1] += j;
        map.insert(
            RewardTerms::NAMES[k].to_string(),
            json!({ "launcher": l, "jumper": j }),
        );
        lines.push(format!("{:<24} {l:>12.4} {j:>12.4}", RewardTerms::NAMES[k]));
    }
    lines.push(format!(
        "{:<24} {:>12.4} {:>12.4}",
        "total", totals[0], totals[1]
    ));
    (Value::Object(map), lines)
}

/// The report of a rollout: the metrics table (or JSON) and the per-term sums.
pub fn report(
    cfg: &TaskConfig,
    policy: FixedPolicy,
    res: &RolloutResult,
    target_height: f64,
    as_json: bool,
) -> (Option<Value>, String) {
    let agg = Aggregate::from_episodes(&res.episodes);
    let (terms_json, lines) = term_summary(&res.terms);
    if as_json {
        let doc = json!({
            "config": cfg.name,
            "policy": format!("{policy:?}").to_lowercase(),
            "episodes": res.episodes.len(),
            "batch_steps": res.batch_steps,
            "metrics": serde_json::to_value(agg).unwrap_or(Value::Null),
            "reward_terms_mean_episode_sum": terms_json,
            "per_episode": serde_json::to_value(&res.episodes).unwrap_or(Value::Null),
        });
        (Some(doc), String::new())
    } else {
        let mut text = String::new();
        text.push_str(&Aggregate::table_header());
        text.push('\n');
        text.push_str(&agg.table_row(
            &format!("{} ({policy:?})", cfg.name).to_lowercase(),
            target_height,
        ));
        text.push_str("\n\n");
        text.push_str(&lines.join("\n"));
        text.push('\n');
        (None, text)
    }
}
