//! `cojump eval --checkpoint RUN --snapshots`: every snapshot a run kept (`train --keep-every
//! N`, `RUN/snapshots/iter-NNNNNN/`) evaluated on the same seeds, one table row each, and the
//! best one named.
//!
//! One checkpoint's score is one draw: over a long run at the full task the deterministic
//! policy's success moves by 10–20 points between snapshots 1 M samples apart (docs/learning.md),
//! so the run's last checkpoint is not necessarily the one to ship. Choosing the best of N
//! scores biases that score upward, so the table says to score the chosen snapshot again on
//! seeds it was not chosen on (`--first-seed`).

use std::path::{Path, PathBuf};

use cojump_core::metrics::Aggregate;
use serde_json::{json, Value};

use super::train::{eval_params, evaluate, load_run, EvalPolicies, EvalRun};
use super::CliError;
use crate::train::EnvCheckpoint;

/// The snapshots of run `dir` from iteration `from` on: `(iteration, folder)`, in iteration
/// order.
///
/// # Errors
/// No `snapshots/` folder, or none of its `iter-NNNNNN` folders at or after `from` holds a
/// checkpoint.
pub fn list(dir: &Path, from: u64) -> Result<Vec<(u64, PathBuf)>, CliError> {
    let root = dir.join("snapshots");
    let entries = std::fs::read_dir(&root).map_err(|e| {
        CliError(format!(
            "{}: {e} (a run keeps snapshots with `train --keep-every N`)",
            root.display()
        ))
    })?;
    let mut found = Vec::new();
    for entry in entries {
        let entry = entry.map_err(|e| CliError(format!("{}: {e}", root.display())))?;
        let name = entry.file_name();
        let Some(it) = name
            .to_str()
            .and_then(|n| n.strip_prefix("iter-"))
            .and_then(|n| n.parse::<u64>().ok())
        else {
            continue;
        };
        // A snapshot is written config first, checkpoint last: one without its checkpoint is
        // being written (or was cut short) and is not a snapshot yet.
        if it >= from && entry.path().join("checkpoint.safetensors").is_file() {
            found.push((it, entry.path()));
        }
    }
    if found.is_empty() {
        return Err(CliError(format!(
            "{}: no snapshot with a checkpoint at or after iteration {from}",
            root.display()
        )));
    }
    found.sort_unstable_by_key(|&(it, _)| it);
    Ok(found)
}

/// The row to ship: the highest success rate over seeds, a tie going to the later snapshot
/// (as good on these seeds and trained longer). `None` when no row has a finite rate.
pub fn best(rates: &[f64]) -> Option<usize> {
    let mut pick: Option<usize> = None;
    for (i, &r) in rates.iter().enumerate() {
        if r.is_finite() && pick.is_none_or(|p| r >= rates[p]) {
            pick = Some(i);
        }
    }
    pick
}

/// `cojump eval --checkpoint DIR --snapshots`: [`evaluate`] of every snapshot of run `dir` from
/// iteration `from` on under `run` (each at its own curricula's stage with `--stage current`).
/// Prints one row per snapshot (unless `run.json`) and returns `{ run, snapshots: [ { iteration,
/// samples, over_seeds, per_seed } ], best: { iteration, … } }`.
///
/// # Errors
/// See [`list`]; an unreadable snapshot (named); an evaluation's errors.
pub fn eval_snapshots(dir: &Path, from: u64, run: &EvalRun) -> Result<Value, CliError> {
    if run.replay.is_some() {
        return Err(CliError(
            "--replay writes one evaluation's episodes; evaluate one snapshot for it".into(),
        ));
    }
    let snaps = list(dir, from)?;
    let seeds = format!(
        "{}–{}",
        run.first_seed,
        run.first_seed.saturating_add(run.seeds.saturating_sub(1))
    );
    if !run.json {
        println!(
            "{} snapshots of {}, {} episodes on each of seeds {seeds}, deterministic:",
            snaps.len(),
            dir.display(),
            run.episodes
        );
        println!(
            "| iteration | samples (M) | E_success (%) | E_eps_xy (m) | E_power L (W) | E_power J (W) |"
        );
        println!("|---:|---:|---:|---:|---:|---:|");
    }
    let mut rows = Vec::with_capacity(snaps.len());
    let mut rates = Vec::with_capacity(snaps.len());
    for (it, snap) in &snaps {
        let (cfg, pols, extra) = load_run(snap)?;
        let ck: EnvCheckpoint = serde_json::from_value(extra).map_err(|e| {
            CliError(format!(
                "{}: env state: {e}",
                snap.join("checkpoint.safetensors").display()
            ))
        })?;
        let current = ck.next_params.unwrap_or_else(|| ck.curricula.params());
        let params = eval_params(&cfg, run, Some(current))?;
        let mut pols = EvalPolicies {
            policies: pols,
            launcher_jump: None,
            filters: [None, None],
        };
        let (over, per_seed) = evaluate(&cfg, &mut pols, &params, run, None)?;
        if !run.json {
            println!("{}", row(*it, ck.stats.samples, &over));
        }
        rates.push(over.success_rate.mean);
        rows.push(json!({
            "iteration": it,
            "samples": ck.stats.samples,
            "snapshot": snap.display().to_string(),
            "task_params": serde_json::to_value(params).unwrap_or(Value::Null),
            "over_seeds": serde_json::to_value(over).unwrap_or(Value::Null),
            "per_seed": serde_json::to_value(&per_seed).unwrap_or(Value::Null),
        }));
    }
    let pick = best(&rates);
    if !run.json {
        match pick {
            Some(i) => println!(
                "best on seeds {seeds}: {} ({:.1} %) — the best of {} scores is biased upward; \
                 score it again on other seeds (--first-seed) before quoting it",
                snaps[i].1.display(),
                rates[i] * 100.0,
                snaps.len()
            ),
            None => println!("no snapshot finished an episode"),
        }
    }
    Ok(json!({
        "run": dir.display().to_string(),
        "stage": format!("{:?}", run.stage).to_lowercase(),
        "episodes_per_seed": run.episodes,
        "seeds": run.seeds,
        "first_seed": run.first_seed,
        "snapshots": rows,
        "best": pick.map(|i| rows[i].clone()).unwrap_or(Value::Null),
    }))
}

/// One snapshot's table row.
fn row(iteration: u64, samples: u64, a: &Aggregate) -> String {
    format!(
        "| {iteration} | {:.2} | {} | {} | {} | {} |",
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
