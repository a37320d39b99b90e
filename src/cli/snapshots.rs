//! `cojump eval --checkpoint RUN --snapshots`: every snapshot a run kept (`train --keep-every
//! N`, `RUN/snapshots/iter-NNNNNN/`) and the run's own checkpoint when it is newer, evaluated on
//! the same seeds and task, one table row each, their mean, and the best one named.
//!
//! One checkpoint's score is one draw: over a long run at the full task the deterministic
//! policy's success moves by up to ~15 points between snapshots 1 M samples apart
//! (docs/learning.md), so the run's last checkpoint is not necessarily the one to ship.
//! Choosing the best of N scores biases that score upward, so the table says to score the
//! chosen snapshot again on seeds it was not chosen on (`--first-seed`).

use std::path::{Path, PathBuf};

use cojump_core::curriculum::TaskParams;
use cojump_core::metrics::{Aggregate, Stat};
use cojump_core::policy::MlpPolicy;
use serde_json::{json, Value};

use super::rollout::Stage;
use super::train::{
    eval_params, eval_report, evaluate, load_run_checkpoint, EvalPolicies, EvalRun, CHECKPOINT,
};
use super::CliError;
use crate::config::TaskConfig;

/// The snapshots of run `dir` from iteration `from` on: `(iteration, folder)`, in iteration
/// order. A folder `iter-N` (N decimal digits) without a checkpoint is being written, or was
/// cut short (a snapshot is written config first, checkpoint last): it is skipped, with a
/// note on stderr.
///
/// # Errors
/// No `snapshots/` folder; two folders of one iteration; none at or after `from` with a
/// checkpoint.
pub fn list(dir: &Path, from: u64) -> Result<Vec<(u64, PathBuf)>, CliError> {
    let root = dir.join("snapshots");
    let entries = std::fs::read_dir(&root).map_err(|e| {
        CliError(format!(
            "{}: {e} (a run keeps snapshots with `train --keep-every N`)",
            root.display()
        ))
    })?;
    let mut found: Vec<(u64, PathBuf)> = Vec::new();
    let mut all = Vec::new();
    for entry in entries {
        let entry = entry.map_err(|e| CliError(format!("{}: {e}", root.display())))?;
        let name = entry.file_name();
        let Some(it) = name
            .to_str()
            .and_then(|n| n.strip_prefix("iter-"))
            .filter(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
            .and_then(|n| n.parse::<u64>().ok())
        else {
            continue;
        };
        all.push(it);
        if it < from {
            continue;
        }
        if !entry.path().join(CHECKPOINT).is_file() {
            errln!(
                "note: {}: no {CHECKPOINT} (being written, or cut short), skipped",
                entry.path().display()
            );
            continue;
        }
        if let Some((_, other)) = found.iter().find(|(i, _)| *i == it) {
            return Err(CliError(format!(
                "{} and {}: two snapshots of iteration {it}",
                other.display(),
                entry.path().display()
            )));
        }
        found.push((it, entry.path()));
    }
    if found.is_empty() {
        let range = match (all.iter().min(), all.iter().max()) {
            (Some(a), Some(b)) => format!(" (it has iterations {a}–{b})"),
            _ => String::new(),
        };
        return Err(CliError(format!(
            "{}: no snapshot with a checkpoint at or after iteration {from}{range}",
            root.display()
        )));
    }
    found.sort_unstable_by_key(|&(it, _)| it);
    Ok(found)
}

/// The row to ship: the highest success rate, a tie going to the later snapshot (as good on
/// these seeds and trained longer). `None` when no rate is finite.
pub fn best(rates: &[f64]) -> Option<usize> {
    let mut pick: Option<usize> = None;
    for (i, &r) in rates.iter().enumerate() {
        if r.is_finite() && pick.is_none_or(|p| r >= rates[p]) {
            pick = Some(i);
        }
    }
    pick
}

/// One source to evaluate, loaded before any evaluation runs (a corrupt last snapshot is
/// refused before hours of evaluations, not after them).
struct Source {
    iteration: Option<u64>,
    dir: PathBuf,
    cfg: TaskConfig,
    pols: [MlpPolicy; 2],
    samples: u64,
    params: TaskParams,
}

/// The run's own checkpoint, when it is newer than its last snapshot: its iteration is its
/// samples over the samples per iteration of `progress.json` (a run's batch never changes;
/// `None` without a readable `progress.json`).
fn iteration_of(dir: &Path, samples: u64) -> Option<u64> {
    let text = std::fs::read_to_string(dir.join("progress.json")).ok()?;
    let p: Value = serde_json::from_str(&text).ok()?;
    let (it, s) = (p["iteration"].as_u64()?, p["samples"].as_u64()?);
    let per = s.checked_div(it)?;
    (per > 0 && samples.is_multiple_of(per)).then(|| samples / per)
}

/// `cojump eval --checkpoint DIR --snapshots`: [`evaluate`] under `run` of every snapshot of
/// run `dir` from iteration `from` on, and of the run's checkpoint when it is newer than the
/// last one. Prints one row per source (unless `run.json`), the mean success over them and the
/// best one; returns `{ run, stage, backend, config, episodes_per_seed, seeds, first_seed,
/// episode_length, snapshots: [ eval's document of each + iteration, samples, snapshot ],
/// over_snapshots: { success_rate, target_error, power_launcher, power_jumper }, best }`.
///
/// `--stage current` is refused: it scores each snapshot at its own curricula's stage, and
/// rows on different tasks have no best.
///
/// # Errors
/// See [`list`]; `--stage current` or `--replay`; an unreadable snapshot (named, before any
/// evaluation); an evaluation's errors.
pub fn eval_snapshots(dir: &Path, from: u64, run: &EvalRun) -> Result<Value, CliError> {
    if run.replay.is_some() {
        return Err(CliError(
            "--replay writes one evaluation's episodes; evaluate one snapshot for it".into(),
        ));
    }
    if run.stage == Stage::Current {
        return Err(CliError(
            "--snapshots --stage current would score each snapshot on its own stage's task: \
             the rows would not compare; use --stage final or initial"
                .into(),
        ));
    }
    let mut sources = Vec::new();
    for (it, snap) in list(dir, from)? {
        sources.push(load(Some(it), snap, run)?);
    }
    let newest = sources.last().map_or(0, |s| s.samples);
    if dir.join(CHECKPOINT).is_file() {
        let mut own = load(None, dir.to_path_buf(), run)?;
        if own.samples > newest {
            own.iteration = iteration_of(dir, own.samples);
            sources.push(own);
        }
    }
    let one = |n: u64| if n == 1 { "" } else { "s" };
    let seeds = match run.seeds {
        1 => format!("seed {}", run.first_seed),
        n => format!(
            "seeds {}–{}",
            run.first_seed,
            run.first_seed.saturating_add(n - 1)
        ),
    };
    let n = sources.len() as u64;
    let quiet = EvalRun {
        json: true,
        ..run.clone()
    };
    let mut rows = Vec::with_capacity(sources.len());
    let mut aggs = Vec::with_capacity(sources.len());
    for (k, src) in sources.into_iter().enumerate() {
        let mut pols = EvalPolicies {
            policies: src.pols,
            launcher_jump: None,
            filters: [None, None],
        };
        let (over, per_seed) = evaluate(&src.cfg, &mut pols, &src.params, run, None)?;
        if !run.json {
            // After the first evaluation: a flag the evaluation refuses prints nothing.
            if k == 0 {
                let (lo, hi) = (src.params.target_height_min, src.params.target_height_max);
                outln!(
                    "{} (MAPPO, {}), h_tgt {}, {} episodes on {}{seeds}, \
                     deterministic, {} source{}:",
                    src.cfg.name,
                    run.backend,
                    if lo == hi {
                        format!("{hi:.2} m")
                    } else {
                        format!("{lo:.2}–{hi:.2} m")
                    },
                    run.episodes,
                    if run.seeds == 1 { "" } else { "each of " },
                    n,
                    one(n)
                );
                outln!(
                    "| iteration | samples (M) | E_success (%) | E_eps_xy (m) | E_power L (W) | \
                     E_power J (W) |"
                );
                outln!("|---:|---:|---:|---:|---:|---:|");
            }
            outln!("{}", row(src.iteration, src.samples, &over));
        }
        let doc = eval_report(
            json!({
                "iteration": src.iteration,
                "samples": src.samples,
                "snapshot": src.dir.display().to_string(),
                "stage": format!("{:?}", run.stage).to_lowercase(),
            }),
            &src.cfg,
            "mappo",
            "",
            &quiet,
            &src.params,
            (&over, &per_seed),
        );
        rows.push(doc);
        aggs.push(over);
    }
    let rates: Vec<f64> = aggs.iter().map(|a| a.success_rate.mean).collect();
    let over = |f: fn(&Aggregate) -> f64| Stat::of(aggs.iter().map(f));
    let over_snapshots = json!({
        "success_rate": over(|a| a.success_rate.mean),
        "target_error": over(|a| a.target_error.mean),
        "power_launcher": over(|a| a.power_launcher.mean),
        "power_jumper": over(|a| a.power_jumper.mean),
    });
    let pick = best(&rates);
    if !run.json {
        let s = over(|a| a.success_rate.mean);
        outln!(
            "mean over the {} row{}: success {}",
            aggs.len(),
            one(aggs.len() as u64),
            s.format(1, 100.0)
        );
        if let Some(i) = pick {
            outln!(
                "best on {seeds}: {} ({:.1} %) — the best of {} scores is biased upward; score \
                 it again on other seeds (--first-seed) before quoting it",
                rows[i]["snapshot"].as_str().unwrap_or_default(),
                rates[i] * 100.0,
                aggs.len()
            );
        }
    }
    let first = rows.first().cloned().unwrap_or(Value::Null);
    Ok(json!({
        "run": dir.display().to_string(),
        "stage": format!("{:?}", run.stage).to_lowercase(),
        "backend": run.backend,
        "config": first["config"],
        "episodes_per_seed": run.episodes,
        "seeds": run.seeds,
        "first_seed": run.first_seed,
        "episode_length": first["episode_length"],
        "over_snapshots": over_snapshots,
        "best": pick.map(|i| rows[i].clone()).unwrap_or(Value::Null),
        "snapshots": rows,
    }))
}

/// A run directory or snapshot, its task parameters under `run`.
fn load(iteration: Option<u64>, dir: PathBuf, run: &EvalRun) -> Result<Source, CliError> {
    let (cfg, pols, ck) = load_run_checkpoint(&dir)?;
    let params = eval_params(&cfg, run, Some(ck.current_params()))?;
    Ok(Source {
        iteration,
        samples: ck.stats.samples,
        dir,
        cfg,
        pols,
        params,
    })
}

/// One source's table row (`latest`: the run's checkpoint of unknown iteration).
fn row(iteration: Option<u64>, samples: u64, a: &Aggregate) -> String {
    format!(
        "| {} | {:.2} | {} | {} | {} | {} |",
        iteration.map_or_else(|| "latest".to_string(), |i| i.to_string()),
        samples as f64 / 1e6,
        a.success_rate.format(1, 100.0),
        a.target_error.format(2, 1.0),
        a.power_launcher.format(1, 1.0),
        a.power_jumper.format(1, 1.0),
    )
}

#[cfg(test)]
mod tests {
    use super::best;

    #[test]
    fn best_is_the_highest_rate_and_the_later_of_equals() {
        assert_eq!(best(&[0.2, 0.7, 0.5]), Some(1));
        assert_eq!(best(&[0.7, 0.2, 0.7, 0.1]), Some(2));
        assert_eq!(best(&[f64::NAN, 0.0, f64::NAN]), Some(1));
        assert_eq!(best(&[f64::NAN]), None);
        assert_eq!(best(&[]), None);
    }
}
