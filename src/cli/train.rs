//! `cojump train`, `cojump eval`, `cojump export`: MAPPO (or IPPO) on the Co-jump task.
//!
//! A run directory holds `config.toml` (the fully resolved task config, `[train]` included),
//! `checkpoint.safetensors` (weights, optimiser, scalers, RNG, counters and — in the metadata's
//! `extra` — the curricula, training statistics and every env's episode in flight, replayed on
//! resume), `train.csv` (one line per iteration) and
//! `progress.json` (the latest line, for scripts). Every file is written atomically.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

use cojump_core::metrics::{Aggregate, EpisodeMetrics};
use cojump_core::policy::{MlpPolicy, Policy};
use cojump_core::task::observation::ACTION_DIM;
use cojump_core::task::reward::RewardTerms;
use cojump_trainers::{MultiAgentVecEnv, PpoConfig, Trainer};
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

use super::rollout::{stage_params, Stage};
use super::sim::{write_atomic, write_atomic_bytes};
use super::CliError;
use crate::config::TaskConfig;
use crate::replay::{EpisodePicker, SetOrder};
use crate::train::{CojumpTraining, EnvCheckpoint};
use crate::vec_env::VecEnv;

/// The `[train]` section of a task config.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrainSettings {
    /// Parallel envs (the batch: `envs × ppo.rollout` samples per iteration).
    pub envs: usize,
    /// Iterations (rollout + update) to run.
    pub iterations: u64,
    /// Write a checkpoint every this many iterations (and at the end, and on Ctrl-C).
    pub checkpoint_every: u64,
    /// Also keep the checkpoint every this many iterations, as `snapshots/iter-NNNNNN/` (a
    /// copy of `config.toml` and `checkpoint.safetensors`, which `eval`, `export`, `replay`
    /// and `--init-from` read as they read the run); 0 keeps none. Each is the size of the
    /// checkpoint (~6 MB with the `cpu` network).
    pub keep_every: u64,
    /// The actor and critic sizes: a [`Network`] preset (`train.ppo.actor_hidden` /
    /// `critic_hidden`, where given, win over it).
    pub network: Network,
    /// Spread the envs over the episode at the start ([`CojumpTraining::stagger`]) instead of
    /// starting them all in lock-step.
    pub stagger: bool,
    /// The PPO hyper-parameters (`[train.ppo]`; every key optional, defaults = the paper).
    pub ppo: toml::Table,
}

/// Network size presets (`train.network`, `--network`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Network {
    /// The paper's `[512, 512, 256, 128]` actor and critic (~0.94 M MAC per sample and agent).
    Paper,
    /// `[256, 128, 64]` actor and critic, ~7× cheaper, for CPUs: the update then costs about
    /// what the physics does.
    Cpu,
    /// `train.ppo.actor_hidden` and `critic_hidden` (the paper's where not given).
    Custom,
}

impl Network {
    /// The hidden sizes of a preset (`None` for [`Network::Custom`]).
    pub fn hidden(self) -> Option<Vec<usize>> {
        match self {
            Network::Paper => Some(cojump_trainers::mlp::PAPER_HIDDEN.to_vec()),
            Network::Cpu => Some(vec![256, 128, 64]),
            Network::Custom => None,
        }
    }
}

flag_values!(Network, "network", "paper" => Paper, "cpu" => Cpu, "custom" => Custom);

impl Default for TrainSettings {
    fn default() -> Self {
        TrainSettings {
            envs: 256,
            iterations: 3000,
            checkpoint_every: 50,
            keep_every: 0,
            network: Network::Paper,
            stagger: true,
            ppo: toml::Table::new(),
        }
    }
}

impl TrainSettings {
    /// The command line's `--envs` and `--network`, where given, over the config's (a network
    /// preset also sets both PPO networks' hidden layers).
    pub fn override_with(
        &mut self,
        ppo: &mut PpoConfig,
        envs: Option<usize>,
        network: Option<Network>,
    ) {
        if let Some(n) = envs {
            self.envs = n;
        }
        if let Some(net) = network {
            self.network = net;
            if let Some(h) = net.hidden() {
                ppo.actor_hidden = h.clone();
                ppo.critic_hidden = h;
            }
        }
    }

    /// Reads `cfg.train`, checking every key.
    pub fn from_config(cfg: &TaskConfig) -> Result<(Self, PpoConfig), CliError> {
        Self::from_config_over(cfg, &PpoConfig::default())
    }

    /// [`TrainSettings::from_config`] with the PPO keys that `[train.ppo]` leaves out taken from
    /// `base` instead of the defaults: a resumed run's stored config, so that a later build's
    /// change of a default does not reach a run begun before it.
    pub fn from_config_over(
        cfg: &TaskConfig,
        base: &PpoConfig,
    ) -> Result<(Self, PpoConfig), CliError> {
        let s: TrainSettings =
            serde_path_to_error::deserialize(toml::Value::Table(cfg.train.clone()))
                .map_err(|e| CliError(format!("train.{}: {}", e.path(), e.inner().message())))?;
        if s.envs == 0 || s.iterations == 0 || s.checkpoint_every == 0 {
            return Err(CliError(
                "train.envs, train.iterations and train.checkpoint_every must be ≥ 1".into(),
            ));
        }
        let mut base: toml::Table = toml::from_str(
            &toml::to_string(base).map_err(|e| CliError(format!("PPO base config: {e}")))?,
        )
        .map_err(|e| CliError(format!("PPO base config: {e}")))?;
        // PpoConfig itself accepts unknown keys; a typo must not silently train defaults. The
        // known keys are the struct's own fields (a field whose default is `None` is absent
        // from the serialised defaults).
        let fields = struct_fields::<PpoConfig>();
        if let Some(k) = s.ppo.keys().find(|k| !fields.contains(&k.as_str())) {
            let mut known = fields.to_vec();
            known.sort_unstable();
            return Err(CliError(format!(
                "train.ppo.{k}: unknown field `{k}`, expected one of {}",
                known.join(", ")
            )));
        }
        // Chosen on the command line, not in a file: a config's value would be overwritten.
        for (k, flag) in [("seed", "--seed"), ("threads", "--threads")] {
            if s.ppo.contains_key(k) {
                return Err(CliError(format!(
                    "train.ppo.{k}: set by `cojump train {flag}`, not by the config"
                )));
            }
        }
        crate::config::merge(&mut base, s.ppo.clone());
        let mut ppo: PpoConfig = serde_path_to_error::deserialize(toml::Value::Table(base))
            .map_err(|e| CliError(format!("train.ppo.{}: {}", e.path(), e.inner().message())))?;
        // Sizes given in [train.ppo] win over the preset (a file layered over a base with a
        // network preset can still set its own).
        if let Some(h) = s.network.hidden() {
            if !s.ppo.contains_key("actor_hidden") {
                ppo.actor_hidden = h.clone();
            }
            if !s.ppo.contains_key("critic_hidden") {
                ppo.critic_hidden = h;
            }
        }
        ppo.validate()
            .map_err(|e| CliError(format!("train.ppo: {e}")))?;
        Ok((s, ppo))
    }
}

/// The field names serde derives for the struct `T`: the list its `Deserialize` hands to
/// `deserialize_struct`, caught by a deserializer that reads nothing.
fn struct_fields<T: serde::de::DeserializeOwned>() -> &'static [&'static str] {
    use serde::de::{self, Visitor};
    struct Fields<'a>(&'a mut &'static [&'static str]);
    impl<'de> de::Deserializer<'de> for Fields<'_> {
        type Error = de::value::Error;
        fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Self::Error> {
            Err(de::Error::custom("field names only"))
        }
        fn deserialize_struct<V: Visitor<'de>>(
            self,
            _: &'static str,
            fields: &'static [&'static str],
            _: V,
        ) -> Result<V::Value, Self::Error> {
            *self.0 = fields;
            Err(de::Error::custom("field names only"))
        }
        serde::forward_to_deserialize_any! {
            bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes
            byte_buf option unit unit_struct newtype_struct seq tuple tuple_struct map enum
            identifier ignored_any
        }
    }
    let mut fields: &'static [&'static str] = &[];
    let _ = T::deserialize(Fields(&mut fields));
    fields
}

/// Options of `cojump train` (its command-line flags).
#[derive(Debug, Clone, clap::Args)]
pub struct TrainArgs {
    /// Config file, or the name of an embedded preset (see configs/).
    #[arg(long, default_value = crate::config::DEFAULT_PRESET)]
    pub config: String,
    /// Physics backend.
    #[arg(long, default_value = "native")]
    pub backend: String,
    /// Parallel envs (overrides train.envs; a resumed run keeps its own).
    #[arg(long, conflicts_with = "resume")]
    pub envs: Option<usize>,
    /// Network sizes: paper ([512, 512, 256, 128]), cpu ([256, 128, 64]) or custom
    /// (train.ppo.*_hidden); overrides train.network (a resumed run keeps its own).
    #[arg(long, conflicts_with = "resume")]
    pub network: Option<Network>,
    /// Threads for the envs and the matmuls.
    #[arg(long, default_value_t = 2)]
    pub threads: usize,
    /// Run directory (default runs/CONFIG-seedS).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Total iterations (overrides train.iterations).
    #[arg(long)]
    pub iterations: Option<u64>,
    /// Keep a snapshot of the checkpoint every N iterations (overrides train.keep_every;
    /// 0: none).
    #[arg(long)]
    pub keep_every: Option<u64>,
    /// Continue the run in this directory, under its config.toml (a [train.ppo] key changed
    /// there is told and holds from here; the algorithm, network sizes and normalisers cannot
    /// change).
    #[arg(long, conflicts_with = "init_from")]
    pub resume: Option<PathBuf>,
    /// Start a new run from another run's networks and normalisers (the paper's
    /// fine-tuning: e.g. --config aliengo-go2-finetune --init-from runs/<base run>).
    #[arg(long)]
    pub init_from: Option<PathBuf>,
    /// Seed of envs, networks and sampling.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// No per-iteration progress lines.
    #[arg(long)]
    pub quiet: bool,
}

pub(crate) const CHECKPOINT: &str = "checkpoint.safetensors";

fn csv_header() -> String {
    let mut h = String::from(
        "iteration,samples,timesteps,successes,episodes,success_rate,peak_jumper_height,target_error,mean_height_diff,power_launcher,power_jumper,curriculum_stages,gravity,target_height_max,target_yaw_max,init_height,init_orientation,settling_delay_max,curriculum_clock,last_block_rate",
    );
    for robot in ["launcher", "jumper"] {
        for t in RewardTerms::NAMES {
            h.push_str(&format!(",{robot}_{t}"));
        }
    }
    h.push(',');
    // Every name once (pandas would read a repeated one as `iteration.1`): the trainer's own
    // iteration column, equal to the first, is `trainer_iteration` here.
    h.push_str("trainer_");
    h.push_str(&cojump_trainers::IterStats::csv_header(2));
    h.push_str(OUTCOME_COLUMNS);
    h
}

/// The last columns of `train.csv`: the share of the iteration's episodes of each failed
/// outcome (`metrics::Outcome`; the success's is `success_rate`) and the mean landing offset
/// along / across the launch direction, m. Logs of older builds end before them.
const OUTCOME_COLUMNS: &str = ",outcome_no_jump,outcome_no_landing,outcome_missed_long,\
outcome_missed_short,outcome_missed_wide,outcome_landed_failed,landing_along,landing_across";

/// How an older build's `train.csv` rows map onto today's columns: for each of today's
/// columns, the older column it is read from (`None`: empty). `None` for today's header, and
/// for one that has a column today's lacks (not a log cojump wrote; left as it is). Older
/// builds lacked the outcome columns and reward terms added since (`landing_height`,
/// `jumper_vel_xy_tracking`, `landed_power`), and before every column name was unique, wrote
/// `iteration` and `episodes` twice (the second: `trainer_iteration`, `rollout_episodes`).
fn older_csv_layout(header: &str) -> Option<Vec<Option<usize>>> {
    let now = csv_header();
    if header == now {
        return None;
    }
    let mut seen = std::collections::HashSet::new();
    let older: Vec<String> = header
        .split(',')
        .map(|h| {
            let name = match h {
                "iteration" if seen.contains(h) => "trainer_iteration",
                "episodes" if seen.contains(h) => "rollout_episodes",
                _ => h,
            };
            seen.insert(h);
            name.to_string()
        })
        .collect();
    let today: Vec<&str> = now.split(',').collect();
    if older.iter().any(|h| !today.contains(&h.as_str())) {
        return None;
    }
    Some(
        today
            .iter()
            .map(|t| older.iter().position(|h| h == t))
            .collect(),
    )
}

fn fmt_opt(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        String::new()
    }
}

/// Appends `line` to `path` (the CSV log grows by whole lines).
fn append_line(path: &Path, line: &str) -> Result<(), CliError> {
    let mut f = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .map_err(|e| CliError(format!("{}: {e}", path.display())))?;
    writeln!(f, "{line}").map_err(|e| CliError(format!("{}: {e}", path.display())))
}

/// Drops the rows of iterations after `iteration` (a run killed between checkpoints logged
/// them; the resume runs them again), so the log has one row per iteration; an older build's
/// log gets today's header, its rows laid out by column name (empty where it had no column).
fn truncate_csv(path: &Path, iteration: u64) -> Result<(), CliError> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        // A run branched from a snapshot folder (config and checkpoint only): a new log.
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return write_atomic(path, &format!("{}\n", csv_header()));
        }
        Err(e) => return Err(CliError(format!("{}: {e}", path.display()))),
    };
    let mut lines = text.lines();
    let mut kept = String::with_capacity(text.len());
    let csv_header_owned = csv_header();
    let mut layout = None;
    if let Some(header) = lines.next() {
        layout = older_csv_layout(header);
        kept.push_str(if layout.is_some() {
            csv_header_owned.as_str()
        } else {
            header
        });
        kept.push('\n');
    }
    let renamed = layout.is_some();
    let mut dropped = 0usize;
    for line in lines {
        let it = line.split(',').next().and_then(|f| f.parse::<u64>().ok());
        if it.is_some_and(|it| it <= iteration) {
            match &layout {
                Some(map) => {
                    let f: Vec<&str> = line.split(',').collect();
                    let row: Vec<&str> = map
                        .iter()
                        .map(|k| k.and_then(|k| f.get(k).copied()).unwrap_or(""))
                        .collect();
                    kept.push_str(&row.join(","));
                }
                None => kept.push_str(line),
            }
            kept.push('\n');
        } else {
            dropped += 1;
        }
    }
    if dropped > 0 {
        errln!(
            "note: {}: {dropped} rows after the checkpoint's iteration {iteration} dropped",
            path.display()
        );
    }
    if dropped > 0 || renamed {
        write_atomic(path, &kept)?;
    }
    Ok(())
}

/// Copies the run's `config.toml` and checkpoint to `snapshots/iter-NNNNNN/` (each file
/// written whole, then renamed).
fn snapshot(dir: &Path, iteration: u64) -> Result<(), CliError> {
    let snap = dir.join("snapshots").join(format!("iter-{iteration:06}"));
    std::fs::create_dir_all(&snap).map_err(|e| CliError(format!("{}: {e}", snap.display())))?;
    // The checkpoint last: a snapshot holding one has its config.
    for f in ["config.toml", CHECKPOINT] {
        let from = dir.join(f);
        let bytes =
            std::fs::read(&from).map_err(|e| CliError(format!("{}: {e}", from.display())))?;
        write_atomic_bytes(&snap.join(f), &bytes)?;
    }
    Ok(())
}

fn save(trainer: &Trainer, env: &CojumpTraining, dir: &Path) -> Result<(), CliError> {
    let extra = serde_json::to_value(env.checkpoint_state())
        .map_err(|e| CliError(format!("checkpoint state: {e}")))?;
    trainer
        .save(dir.join(CHECKPOINT), &extra)
        .map_err(|e| CliError(e.to_string()))
}

/// The [train.ppo] keys that differ between a checkpoint's stored config and the run's
/// config.toml, each with its line `train.ppo.KEY: OLD → NEW`; seed and threads are the run's
/// own. A key that shapes what the checkpoint holds (the algorithm, the network sizes, the
/// normalisers) cannot change within a run: an error naming it.
fn ppo_changes(stored: &PpoConfig, want: &PpoConfig) -> Result<Vec<(String, String)>, CliError> {
    const FROZEN: [&str; 5] = [
        "mode",
        "actor_hidden",
        "critic_hidden",
        "normalize_inputs",
        "normalize_values",
    ];
    // Nested tables (adam) as dotted keys, so a change names its leaf.
    fn flatten(prefix: &str, v: &Value, out: &mut std::collections::BTreeMap<String, Value>) {
        match v {
            Value::Object(m) => {
                for (k, x) in m {
                    let key = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    flatten(&key, x, out);
                }
            }
            _ => {
                out.insert(prefix.to_string(), v.clone());
            }
        }
    }
    // An f32 field goes through JSON as the f64 nearest it; shown as the f32 it was (0.01,
    // not 0.009999999776482582).
    fn show(v: &Value) -> String {
        match v.as_f64() {
            Some(x) if v.is_f64() && f64::from(x as f32) == x => format!("{}", x as f32),
            _ => v.to_string(),
        }
    }
    let as_map = |c: &PpoConfig| {
        let v = serde_json::to_value(c).map_err(|e| CliError(format!("PPO config: {e}")))?;
        let mut m = std::collections::BTreeMap::new();
        flatten("", &v, &mut m);
        Ok::<_, CliError>(m)
    };
    let (old, new) = (as_map(stored)?, as_map(want)?);
    let mut keys: Vec<&String> = old.keys().chain(new.keys()).collect();
    keys.sort_unstable();
    keys.dedup();
    let mut out = Vec::new();
    for k in keys {
        if k == "seed" || k == "threads" {
            continue;
        }
        let (a, b) = (
            old.get(k).unwrap_or(&Value::Null),
            new.get(k).unwrap_or(&Value::Null),
        );
        if a == b {
            continue;
        }
        if FROZEN.contains(&k.as_str()) {
            return Err(CliError(format!(
                "train.ppo.{k}: {} in the run's config.toml, {} in its checkpoint; it cannot \
                 change within a run",
                show(b),
                show(a)
            )));
        }
        // The log-stds are the run's own after its start.
        let inert = if k == "initial_log_std" {
            " (no effect: the log-stds are the checkpoint's)"
        } else {
            ""
        };
        out.push((
            k.clone(),
            format!("train.ppo.{k}: {} → {}{inert}", show(a), show(b)),
        ));
    }
    Ok(out)
}

/// Runs `cojump train`; returns the final progress record.
pub fn train(args: &TrainArgs) -> Result<Value, CliError> {
    let (cfg, dir) = match &args.resume {
        Some(dir) => {
            let p = dir.join("config.toml");
            let cfg = TaskConfig::load(p.to_str().unwrap_or_default())
                .map_err(|e| CliError(e.to_string()))?;
            (cfg, dir.clone())
        }
        None => {
            let cfg = TaskConfig::load(&args.config).map_err(|e| CliError(e.to_string()))?;
            let dir = args
                .out
                .clone()
                .unwrap_or_else(|| PathBuf::from(format!("runs/{}-seed{}", cfg.name, args.seed)));
            (cfg, dir)
        }
    };
    let (mut settings, mut ppo) = TrainSettings::from_config(&cfg)?;
    settings.override_with(&mut ppo, args.envs, args.network);
    if let Some(n) = args.keep_every {
        settings.keep_every = n;
    }
    if let Some(n) = args.iterations {
        settings.iterations = n;
    }
    if args.threads == 0 {
        return Err(CliError("--threads must be ≥ 1".into()));
    }
    ppo.seed = args.seed;
    ppo.threads = args.threads;
    std::fs::create_dir_all(&dir).map_err(|e| CliError(format!("{}: {e}", dir.display())))?;

    let mut env = CojumpTraining::new(&cfg, settings.envs, args.seed, args.threads)
        .map_err(|e| CliError(e.to_string()))?;
    let csv = dir.join("train.csv");
    let mut trainer = if args.resume.is_some() {
        let ck_path = dir.join(CHECKPOINT);
        let (mut t, mut extra) = Trainer::from_checkpoint(&ck_path, &env, args.threads)
            .map_err(|e| CliError(e.to_string()))?;
        // The run's config.toml holds on a resume — its env and reward keys always did; the
        // keys its [train.ppo] writes out now too (the others stay the checkpoint's), as
        // rsl_rl and skrl resume under the config of the day. Unchanged, the resume stays bit
        // for bit; a changed key is told and stored from here on.
        let mut want = TrainSettings::from_config_over(&cfg, t.config())?.1;
        want.seed = t.config().seed;
        want.threads = t.config().threads;
        let changed = ppo_changes(t.config(), &want)?;
        if !changed.is_empty() {
            let mut fresh =
                Trainer::new(want.clone(), &env).map_err(|e| CliError(e.to_string()))?;
            extra = fresh
                .load(&ck_path)
                .map_err(|e| CliError(format!("{}: {e}", ck_path.display())))?;
            // A new starting rate is asked for: the run's adapted rate gives way to it. (A
            // key left out keeps the checkpoint's value, so TOML cannot unset kl_threshold.)
            if changed.iter().any(|(k, _)| k == "learning_rate") {
                fresh.set_learning_rate(want.learning_rate);
            }
            for (_, line) in &changed {
                errln!("note: {line} (the run's config.toml over its checkpoint)");
            }
            t = fresh;
        }
        let ck: EnvCheckpoint = serde_json::from_value(extra).map_err(|e| {
            CliError(format!(
                "{}: env state: {e}",
                dir.join(CHECKPOINT).display()
            ))
        })?;
        // A resumed run keeps its seed (the trainer's comes from the checkpoint too), so
        // the replayed episodes and every later one draw from the original streams.
        let seed = match &ck.in_flight {
            Some(fl) => fl.seed,
            None => {
                errln!(
                    "note: {} predates episode replay: its episodes in flight restart, so this \
                     resume is statistical, not bit for bit",
                    dir.join(CHECKPOINT).display()
                );
                t.config().seed
            }
        };
        if seed != args.seed {
            env = CojumpTraining::new(&cfg, settings.envs, seed, args.threads)
                .map_err(|e| CliError(e.to_string()))?;
        }
        env.restore(ck)
            .map_err(|e| CliError(format!("{}: {e}", dir.join(CHECKPOINT).display())))?;
        truncate_csv(&csv, t.iteration())?;
        t
    } else {
        let mut resolved = cfg.clone();
        resolved
            .train
            .insert("envs".into(), toml::Value::Integer(settings.envs as i64));
        if args.network.is_some() {
            resolved.train.insert(
                "network".into(),
                toml::Value::try_from(settings.network)
                    .map_err(|e| CliError(format!("train.network: {e}")))?,
            );
            // The flag won over [train.ppo]'s sizes; the file says so, for a resume to read.
            let sizes = |h: &[usize]| {
                toml::Value::Array(h.iter().map(|&n| toml::Value::Integer(n as i64)).collect())
            };
            let ppo_table = resolved
                .train
                .entry("ppo")
                .or_insert(toml::Value::Table(toml::Table::new()));
            if let Some(t) = ppo_table.as_table_mut() {
                t.insert("actor_hidden".into(), sizes(&ppo.actor_hidden));
                t.insert("critic_hidden".into(), sizes(&ppo.critic_hidden));
            }
        }
        write_atomic(&dir.join("config.toml"), &resolved.to_toml())?;
        write_atomic(&csv, &format!("{}\n", csv_header()))?;
        env.reset().map_err(|e| CliError(e.to_string()))?;
        if settings.stagger && !env.stagger().map_err(|e| CliError(e.to_string()))? {
            errln!(
                "note: an episode ended during the zero-action start spread; the envs start in \
                 lock-step"
            );
        }
        let mut t = Trainer::new(ppo, &env).map_err(|e| CliError(e.to_string()))?;
        if let Some(src) = &args.init_from {
            let p = src.join(CHECKPOINT);
            t.init_from(&p)
                .map_err(|e| CliError(format!("--init-from {}: {e}", p.display())))?;
        }
        t
    };

    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        // A second Ctrl-C while saving is ignored; the handler only raises the flag.
        let _ = ctrlc::set_handler(move || stop.store(true, Ordering::SeqCst));
    }
    // The run's budget is the horizon of the annealed KL target (`kl_threshold_final`).
    trainer.set_horizon(settings.iterations);
    let started = Instant::now();
    let first = trainer.iteration();
    let mut last = json!({});
    while trainer.iteration() < settings.iterations && !stop.load(Ordering::SeqCst) {
        let st = trainer
            .iterate(&mut env)
            .map_err(|e| CliError(e.to_string()))?;
        let summary = env.take_summary();
        let agg = summary.aggregate();
        let terms = summary.mean_terms();
        let stats = *env.stats();
        let params = env.curricula().params();
        let stages = env.curricula().stage();
        let (clock, block) = match env.curricula().active() {
            Some(c) => (
                format!("{}: {}", c.name(), c.clock()),
                c.last_block_rate().map_or(String::new(), |r| r.to_string()),
            ),
            None => ("complete".to_string(), String::new()),
        };
        let mut row = format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            st.iteration,
            st.total_samples,
            stats.timesteps,
            stats.successes,
            stats.episodes,
            fmt_opt(agg.success_rate.mean),
            fmt_opt(agg.peak_jumper_height.mean),
            fmt_opt(agg.target_error.mean),
            fmt_opt(agg.mean_height_diff.mean),
            fmt_opt(agg.power_launcher.mean),
            fmt_opt(agg.power_jumper.mean),
            stages,
            params.gravity,
            params.target_height_max,
            params.target_yaw_max,
            params.init_height,
            params.init_orientation,
            params.settling_delay_max,
            clock,
            block,
        );
        for r in terms {
            for v in r {
                row.push_str(&format!(
                    ",{}",
                    if summary.episodes.is_empty() {
                        String::new()
                    } else {
                        v.to_string()
                    }
                ));
            }
        }
        row.push(',');
        row.push_str(&st.csv_row());
        let o = &agg.outcomes;
        for x in [
            o.no_jump,
            o.no_landing,
            o.missed_long,
            o.missed_short,
            o.missed_wide,
            o.landed_failed,
            agg.landing_along,
            agg.landing_across,
        ] {
            row.push(',');
            row.push_str(&fmt_opt(x.mean));
        }
        append_line(&csv, &row)?;
        if st.iteration % 10 == 0 {
            // A plot failure is only a warning: training goes on.
            if let Err(e) = crate::plot::plot_training_csv(&csv, &dir.join("train.png")) {
                errln!("warning: train.png: {e}");
            }
        }
        let done = st.iteration - first;
        let elapsed = started.elapsed().as_secs_f64();
        let eta = elapsed / done as f64 * (settings.iterations - st.iteration) as f64;
        last = json!({
            "iteration": st.iteration,
            "iterations": settings.iterations,
            "samples": st.total_samples,
            "samples_per_s": st.samples_per_s,
            "success_rate": agg.success_rate.mean,
            "episodes": summary.episodes.len(),
            "mean_reward": [st.agents[0].mean_reward, st.agents[1].mean_reward],
            "curriculum": env.curriculum_line(),
            "eta_s": eta,
        });
        write_atomic(&dir.join("progress.json"), &last.to_string())?;
        if !args.quiet {
            errln!(
                "it {}/{} | {:.0} samples/s | success {} | reward L {:.3} J {:.3} | {} | ETA {}",
                st.iteration,
                settings.iterations,
                st.samples_per_s,
                if agg.success_rate.mean.is_finite() {
                    format!("{:.1}%", 100.0 * agg.success_rate.mean)
                } else {
                    "–".into()
                },
                st.agents[0].mean_reward,
                st.agents[1].mean_reward,
                env.curriculum_line(),
                hms(eta)
            );
        }
        let keep = settings.keep_every > 0 && st.iteration % settings.keep_every == 0;
        if keep || st.iteration % settings.checkpoint_every == 0 {
            save(&trainer, &env, &dir)?;
        }
        if keep {
            snapshot(&dir, st.iteration)?;
        }
    }
    save(&trainer, &env, &dir)?;
    if let Err(e) = crate::plot::plot_training_csv(&csv, &dir.join("train.png")) {
        errln!("warning: train.png: {e}");
    }
    if !args.quiet {
        errln!(
            "{} at iteration {}: {}",
            if stop.load(Ordering::SeqCst) {
                "interrupted, saved"
            } else {
                "done, saved"
            },
            trainer.iteration(),
            dir.join(CHECKPOINT).display()
        );
    }
    Ok(last)
}

fn hms(s: f64) -> String {
    if !s.is_finite() {
        return "–".into();
    }
    let s = s as u64;
    format!("{}h{:02}m{:02}s", s / 3600, s / 60 % 60, s % 60)
}

/// The two deployment policies `[launcher, jumper]` of a run directory, with its config.
/// Read from the checkpoint alone ([`cojump_trainers::checkpoint::read_policies`]): no env is
/// built.
pub fn load_policies(dir: &Path) -> Result<(TaskConfig, [MlpPolicy; 2]), CliError> {
    load_run(dir).map(|(cfg, pols, _)| (cfg, pols))
}

/// `dir/config.toml`, or `dir: missing` when there is none.
fn load_config(dir: &Path, missing: &str) -> Result<TaskConfig, CliError> {
    let path = dir.join("config.toml");
    if !path.is_file() {
        return Err(CliError(format!("{}: {missing}", dir.display())));
    }
    TaskConfig::load(path.to_str().unwrap_or_default()).map_err(|e| CliError(e.to_string()))
}

/// [`load_policies`] and the checkpoint's `extra` value (the env side: curricula, statistics).
fn load_run(dir: &Path) -> Result<(TaskConfig, [MlpPolicy; 2], Value), CliError> {
    let cfg = load_config(dir, "not a run directory (no config.toml)")?;
    let path = dir.join(CHECKPOINT);
    let (pols, extra) = cojump_trainers::checkpoint::read_policies(&path).map_err(|e| {
        // Name the file, unless the error already does (I/O errors).
        let (m, p) = (e.to_string(), path.display().to_string());
        CliError(if m.contains(&p) {
            m
        } else {
            format!("{p}: {m}")
        })
    })?;
    let pols: [MlpPolicy; 2] = pols.try_into().map_err(|p: Vec<MlpPolicy>| {
        CliError(format!(
            "{}: {} agents, a Co-jump run has 2 (a solo baseline run? evaluate it with \
             --launcher/--jumper)",
            path.display(),
            p.len()
        ))
    })?;
    check_sizes(&path, &pols)?;
    Ok((cfg, pols, extra))
}

/// Refuses a policy `what` (a file, a robot) that does not map an observation to an action:
/// `WHAT maps [sizes], expected 52 → … → 12`.
fn check_policy_sizes(what: std::fmt::Arguments<'_>, p: &MlpPolicy) -> Result<(), CliError> {
    use cojump_core::task::observation::OBS_DIM;
    if p.sizes().first() != Some(&OBS_DIM) || p.sizes().last() != Some(&ACTION_DIM) {
        return Err(CliError(format!(
            "{what} maps {:?}, expected {OBS_DIM} → … → {ACTION_DIM}",
            p.sizes()
        )));
    }
    Ok(())
}

/// [`check_policy_sizes`] of the launcher and jumper policies read from `path`.
pub(crate) fn check_sizes(path: &Path, pols: &[MlpPolicy; 2]) -> Result<(), CliError> {
    for (name, p) in ["launcher", "jumper"].iter().zip(pols) {
        check_policy_sizes(format_args!("{}: {name} policy", path.display()), p)?;
    }
    Ok(())
}

/// A baseline's Robot L command in the Co-jump scene: its solo in-place jump (see
/// [`crate::baseline::LauncherCommand`]).
#[derive(Debug, Clone)]
pub struct LauncherJump {
    /// Robot L's joint map.
    pub map: cojump_core::legs::LegMap,
    /// Its default posture.
    pub stance: [f64; 12],
    /// Its standing base height, m.
    pub stand: f64,
    /// Commanded apex rise, multiples of `stand`.
    pub rise: f64,
}

/// What drives the two robots in an evaluation: one policy each, fed only its own
/// observation, and optionally a baseline's launcher command.
#[derive(Debug)]
pub struct EvalPolicies {
    /// `[launcher, jumper]`.
    pub policies: [MlpPolicy; 2],
    /// Replace Robot L's "stay" command with its solo jump.
    pub launcher_jump: Option<LauncherJump>,
    /// Low-pass filters on `[launcher, jumper]` actions, part of a baseline's controller.
    pub filters: [Option<crate::baseline::ActionFilter>; 2],
}

/// Runs `episodes` episodes on `venv` with the deterministic actions of `pols`: env `i`'s
/// episodes `i, i + n, i + 2n, …` of the set (independent of which episodes end first).
fn eval_episodes<B: cojump_core::backend::PhysicsBackend + Send>(
    venv: &mut VecEnv<B>,
    pols: &mut EvalPolicies,
    episodes: usize,
    max_steps: usize,
    (mut picker, seed): (Option<&mut EpisodePicker>, u64),
) -> Result<Vec<EpisodeMetrics>, CliError> {
    if let Some(p) = picker.as_deref_mut() {
        p.begin(venv, seed);
    }
    let n = venv.num_envs();
    let mut al = vec![[0.0f32; ACTION_DIM]; n];
    let mut aj = vec![[0.0f32; ACTION_DIM]; n];
    let mut got: Vec<EpisodeMetrics> = Vec::new();
    let mut steps = 0;
    let gravity = venv.task_params().gravity;
    // Per env: the filter states of both robots and Robot L's baseline command, restarted
    // with each episode.
    let mut filt = vec![[[0.0f64; ACTION_DIM]; 2]; n];
    let mut lcmd: Vec<Option<crate::baseline::LauncherCommand>> = vec![None; n];
    let mut finished = vec![0usize; n];
    const L: usize = cojump_core::scenes::LAUNCHER;
    while got.len() < episodes {
        steps += 1;
        if steps > max_steps {
            return Err(CliError("episodes do not end (time-out disabled?)".into()));
        }
        let out = venv.output();
        for i in 0..n {
            let e = venv.env(i);
            let mut ol = out.obs_l[i];
            if let Some(lj) = &pols.launcher_jump {
                let b = e.backend();
                let c = lcmd[i].get_or_insert_with(|| {
                    crate::baseline::LauncherCommand::new(b.q(L), lj.stand, lj.rise, gravity)
                });
                c.write(b.q(L), b.v(L), &lj.map, &lj.stance, &mut ol);
            }
            pols.policies[0]
                .act(&ol, &mut al[i])
                .map_err(|e| CliError(format!("launcher policy: {e}")))?;
            pols.policies[1]
                .act(&out.obs_j[i], &mut aj[i])
                .map_err(|e| CliError(format!("jumper policy: {e}")))?;
            // The env applies zeros while settling; the filter starts when the robot may act,
            // from rest, as in its solo training.
            if e.step_count() < e.settle_steps() {
                continue;
            }
            let clip = e.settings().action_clip;
            for (r, a) in [&mut al[i], &mut aj[i]].into_iter().enumerate() {
                if let Some(f) = &pols.filters[r] {
                    let u: [f64; ACTION_DIM] =
                        std::array::from_fn(|k| f64::from(a[k]).clamp(-clip, clip));
                    f.apply(&mut filt[i][r], &u);
                    for k in 0..ACTION_DIM {
                        a[k] = filt[i][r][k] as f32;
                    }
                }
            }
        }
        if let Some(p) = picker.as_deref_mut() {
            p.actions(&al, &aj);
        }
        venv.step(&al, &aj).map_err(|e| CliError(e.to_string()))?;
        if let Some(p) = picker.as_deref_mut() {
            p.stepped(venv);
        }
        let out = venv.output();
        for i in 0..n {
            if out.done(i) {
                filt[i] = [[0.0; ACTION_DIM]; 2];
                lcmd[i] = None;
            }
        }
        // Env i contributes its k-th episode only where k·n + i < episodes: a fixed set of
        // episodes, not the first to finish (which over-samples short, failed ones).
        for (i, m) in out.metrics.iter().enumerate() {
            if let Some(m) = m {
                if finished[i] * n + i < episodes {
                    got.push(*m);
                }
                finished[i] += 1;
            }
        }
    }
    Ok(got)
}

/// What an evaluation runs: `seeds` seeds from `first_seed` (env seed `1_000_003 · (k + 1)`
/// for seed `k`), `episodes` episodes each, on `backend`, at `stage` (the platform height
/// fixed at `height` when given).
#[derive(Debug, Clone)]
pub struct EvalRun {
    /// `native`, or `mujoco` / `rapier` where built.
    pub backend: String,
    /// Episodes per seed.
    pub episodes: usize,
    /// Number of seeds.
    pub seeds: u64,
    /// The first seed's index.
    pub first_seed: u64,
    /// Env threads.
    pub threads: usize,
    /// Fixed platform height, m.
    pub height: Option<f64>,
    /// Fixed platform direction, degrees from the launcher's heading.
    pub yaw: Option<f64>,
    /// Fixed settling delay, s (both ends of the delay range).
    pub delay: Option<f64>,
    /// Episode length, s, instead of the config's (the paper's episodes are 10 s): the
    /// time-averaged power is taken over the episode, so it depends on it.
    pub episode_length: Option<f64>,
    /// Which task parameters: the full task by default.
    pub stage: Stage,
    /// Print nothing (the caller prints JSON).
    pub json: bool,
    /// Write the first success and the first failure of each seed there as replay pages.
    pub replay: Option<PathBuf>,
}

impl Default for EvalRun {
    fn default() -> Self {
        EvalRun {
            backend: "native".into(),
            episodes: 32,
            seeds: 3,
            first_seed: 0,
            threads: 2,
            height: None,
            yaw: None,
            delay: None,
            stage: Stage::Final,
            episode_length: None,
            json: false,
            replay: None,
        }
    }
}

/// One seed of [`evaluate`]: its envs, built on whichever backend, and what runs on them.
struct EvalSeed<'a> {
    models: (&'a cojump_core::Model, &'a cojump_core::Model),
    cfg: &'a TaskConfig,
    num_envs: usize,
    threads: usize,
    params: &'a cojump_core::curriculum::TaskParams,
    pols: &'a mut EvalPolicies,
    episodes: usize,
    max_steps: usize,
    picker: Option<&'a mut EpisodePicker>,
    seed: u64,
}

impl EvalSeed<'_> {
    /// The seed's episodes on the backend `factory` builds.
    fn run<B, F>(&mut self, factory: F) -> Result<Vec<EpisodeMetrics>, CliError>
    where
        B: cojump_core::backend::PhysicsBackend + Send,
        F: Fn(&cojump_core::backend::Scene) -> Result<B, cojump_core::backend::BackendError>
            + Clone
            + Send
            + Sync
            + 'static,
    {
        let venv_err = |e: crate::vec_env::VecEnvError| CliError(e.to_string());
        let (l, j) = self.models;
        let mut v = VecEnv::with_factory(
            l,
            j,
            &self.cfg.env,
            self.num_envs,
            eval_env_seed(self.seed),
            self.threads,
            factory,
        )
        .map_err(venv_err)?;
        v.reset_all(self.params).map_err(venv_err)?;
        eval_episodes(
            &mut v,
            self.pols,
            self.episodes,
            self.max_steps,
            (self.picker.as_deref_mut(), self.seed),
        )
    }
}

/// The paper's comparison-table columns of `pols` on `cfg`'s Co-jump task at `params`:
/// `(over seeds, per seed)`, each seed `run.episodes` episodes with the deterministic (mean)
/// actions, on `run.backend` (`native`, or `mujoco` / `rapier` where built: sim-to-sim).
///
/// With a `picker`, every seed's episodes are also handed to it (`cojump eval --replay`).
///
/// # Errors
/// Zero episodes or seeds, an unbuilt backend, a policy or env failure.
pub fn evaluate(
    cfg: &TaskConfig,
    pols: &mut EvalPolicies,
    params: &cojump_core::curriculum::TaskParams,
    run: &EvalRun,
    mut picker: Option<&mut EpisodePicker>,
) -> Result<(Aggregate, Vec<Aggregate>), CliError> {
    let (backend, episodes, seeds, threads) =
        (run.backend.as_str(), run.episodes, run.seeds, run.threads);
    let longer;
    let cfg = match run.episode_length {
        Some(t) => {
            let mut c = cfg.clone();
            c.env.success.episode_length = t;
            // The config's own check of the key.
            c.env.success.validate().map_err(|_| {
                CliError(format!(
                    "--episode-length {t}: must be a positive number of seconds"
                ))
            })?;
            longer = c;
            &longer
        }
        None => cfg,
    };
    if episodes == 0 || seeds == 0 {
        return Err(CliError("--episodes and --seeds must be ≥ 1".into()));
    }
    if threads == 0 {
        return Err(CliError("--threads must be ≥ 1".into()));
    }
    let (l, j) = cfg
        .models()
        .map_err(|(k, r)| CliError(format!("{k}: {r}")))?;
    let n = eval_envs(episodes);
    let steps_per_episode =
        (cfg.env.success.episode_length / cfg.env.policy_dt()).ceil() as usize + 2;
    let max_steps = steps_per_episode * (episodes.div_ceil(n) + 1);
    let mut per_seed = Vec::new();
    for seed in run.first_seed..run.first_seed.saturating_add(seeds) {
        let mut on = EvalSeed {
            models: (&l, &j),
            cfg,
            num_envs: n,
            threads,
            params,
            pols: &mut *pols,
            episodes,
            max_steps,
            picker: picker.as_deref_mut(),
            seed,
        };
        let got = with_backend!(
            backend,
            "; MuJoCo needs --features mujoco, rapier --features rapier",
            |new| on.run(new)
        )?;
        per_seed.push(Aggregate::from_episodes(&got));
    }
    Ok((Aggregate::over_seeds(&per_seed), per_seed))
}

/// Parallel envs of an evaluation of `episodes` episodes per seed.
pub fn eval_envs(episodes: usize) -> usize {
    episodes.clamp(1, 64)
}

/// The env seed of evaluation seed `seed` (env `i` of it draws from `(this, i, episode)`).
pub fn eval_env_seed(seed: u64) -> u64 {
    1_000_003 * (seed + 1)
}

/// The task parameters of `run.stage` (`current`: `current`, a run's curricula now), with the
/// platform height fixed at `run.height` when given (the paper's Table I rows, 0.9 and 1.2 m)
/// and its direction at `run.yaw` degrees, and the settling delay at `run.delay` s.
pub fn eval_params(
    cfg: &TaskConfig,
    run: &EvalRun,
    current: Option<cojump_core::curriculum::TaskParams>,
) -> Result<cojump_core::curriculum::TaskParams, CliError> {
    let mut params = match (run.stage, current) {
        (Stage::Current, Some(p)) => p,
        (Stage::Current, None) => {
            return Err(CliError(
                "--stage current: this source records no curriculum state".into(),
            ))
        }
        (stage, _) => stage_params(&cfg.curriculum, stage)?,
    };
    if let Some(h) = run.height {
        if !(h.is_finite() && h > 0.0) {
            return Err(CliError(format!(
                "--height must be finite and > 0, got {h}"
            )));
        }
        params.target_height_min = h;
        params.target_height_max = h;
    }
    if let Some(deg) = run.yaw {
        if !(deg.is_finite() && (0.0..=180.0).contains(&deg)) {
            return Err(CliError(format!(
                "--yaw must be finite and in [0, 180]°, got {deg}"
            )));
        }
        params.target_yaw_min = deg.to_radians();
        params.target_yaw_max = deg.to_radians();
    }
    if let Some(t) = run.delay {
        if !(t.is_finite() && t >= 0.0) {
            return Err(CliError(format!(
                "--delay must be finite and ≥ 0 s, got {t}"
            )));
        }
        params.settling_delay_min = t;
        params.settling_delay_max = t;
    }
    Ok(params)
}

/// `cojump eval`: the paper's comparison-table columns of a MAPPO run directory or an exported
/// policy folder (see [`evaluate`], [`load_source`]).
///
/// With `run.replay`, the first success and the first failure of each seed are written there
/// as replay pages.
pub fn eval(dir: &Path, run: &EvalRun) -> Result<Value, CliError> {
    let (cfg, pols, current) = load_source(dir)?;
    let params = eval_params(&cfg, run, current)?;
    let mut pols = EvalPolicies {
        policies: pols,
        launcher_jump: None,
        filters: [None, None],
    };
    let replay = run.replay.as_deref();
    let mut picker =
        super::replay::picker_for(replay, SetOrder::Interleaved { size: run.episodes });
    let (over, per_seed) = evaluate(&cfg, &mut pols, &params, run, picker.as_mut())?;
    let kind = if dir.join(CHECKPOINT).is_file() {
        "checkpoint"
    } else {
        "export"
    };
    let label = format!("{kind} {}", dir.display());
    super::replay::write_replays(replay, picker, &cfg, &run.backend, &label)?;
    Ok(eval_report(
        json!({ "run": dir.display().to_string(), "stage": format!("{:?}", run.stage).to_lowercase() }),
        &cfg,
        "mappo",
        &format!("{} (MAPPO, {})", cfg.name, run.backend),
        run,
        &params,
        (&over, &per_seed),
    ))
}

/// The config, both actors and the curricula's task parameters now of a run directory
/// (`config.toml` + checkpoint).
pub fn load_run_source(
    dir: &Path,
) -> Result<
    (
        TaskConfig,
        [MlpPolicy; 2],
        cojump_core::curriculum::TaskParams,
    ),
    CliError,
> {
    let (cfg, pols, ck) = load_run_checkpoint(dir)?;
    Ok((cfg, pols, ck.current_params()))
}

/// The config, both actors and the env state (curricula, training statistics) of a run
/// directory (`config.toml` + checkpoint).
pub(crate) fn load_run_checkpoint(
    dir: &Path,
) -> Result<(TaskConfig, [MlpPolicy; 2], EnvCheckpoint), CliError> {
    let (cfg, pols, extra) = load_run(dir)?;
    let path = dir.join(CHECKPOINT);
    let ck: EnvCheckpoint = serde_json::from_value(extra)
        .map_err(|e| CliError(format!("{}: env state: {e}", path.display())))?;
    Ok((cfg, pols, ck))
}

/// The config, both actors and the curricula's task parameters at the time (when recorded) of
/// a run directory (`config.toml` + checkpoint) or of an exported policy folder (`config.toml`,
/// `launcher.cjpol`, `jumper.cjpol`, optionally `task_params.json`), told apart by their files.
pub fn load_source(
    dir: &Path,
) -> Result<
    (
        TaskConfig,
        [MlpPolicy; 2],
        Option<cojump_core::curriculum::TaskParams>,
    ),
    CliError,
> {
    if dir.join(CHECKPOINT).is_file() {
        let (cfg, pols, current) = load_run_source(dir)?;
        return Ok((cfg, pols, Some(current)));
    }
    if !dir.join("launcher.cjpol").is_file() {
        return Err(CliError(format!(
            "{}: not a run directory (no {CHECKPOINT}) or an exported policy (no launcher.cjpol)",
            dir.display()
        )));
    }
    let cfg = load_config(
        dir,
        "an exported policy needs its run's config.toml (`cojump export` writes it)",
    )?;
    let read = |name: &str| -> Result<MlpPolicy, CliError> {
        let p = dir.join(format!("{name}.cjpol"));
        let bytes = std::fs::read(&p).map_err(|e| CliError(format!("{}: {e}", p.display())))?;
        let pol =
            MlpPolicy::from_bytes(&bytes).map_err(|e| CliError(format!("{}: {e}", p.display())))?;
        check_policy_sizes(format_args!("{}:", p.display()), &pol)?;
        Ok(pol)
    };
    let pols = [read("launcher")?, read("jumper")?];
    let tp = dir.join("task_params.json");
    let current = if tp.is_file() {
        let text =
            std::fs::read_to_string(&tp).map_err(|e| CliError(format!("{}: {e}", tp.display())))?;
        Some(serde_json::from_str(&text).map_err(|e| CliError(format!("{}: {e}", tp.display())))?)
    } else {
        None
    };
    Ok((cfg, pols, current))
}

/// The JSON document of an evaluation (`sources` — the run directories — plus the config,
/// method, backend, sizes, platform height and the aggregates), and, unless `as_json`, the
/// paper's table row printed under `row`.
pub fn eval_report(
    sources: Value,
    cfg: &TaskConfig,
    method: &str,
    row: &str,
    run: &EvalRun,
    params: &cojump_core::curriculum::TaskParams,
    (over, per_seed): (&Aggregate, &[Aggregate]),
) -> Value {
    let as_json = run.json;
    let mut doc = json!({
        "config": cfg.name,
        "method": method,
        "backend": run.backend,
        "episodes_per_seed": run.episodes,
        "seeds": run.seeds,
        "first_seed": run.first_seed,
        "episode_length": run.episode_length.unwrap_or(cfg.env.success.episode_length),
        "task_params": serde_json::to_value(params).unwrap_or(Value::Null),
        "target_height_max": params.target_height_max,
        "over_seeds": serde_json::to_value(over).unwrap_or(Value::Null),
        "per_seed": serde_json::to_value(per_seed).unwrap_or(Value::Null),
    });
    if let (Some(d), Value::Object(src)) = (doc.as_object_mut(), sources) {
        d.extend(src);
    }
    if !as_json {
        outln!("{}", Aggregate::table_header());
        outln!("{}", over.table_row(row, params.target_height_max));
        outln!("{}", over.outcome_line());
    }
    doc
}

/// `cojump export`: writes `launcher.cjpol`, `jumper.cjpol` and `policy.json` (what a robot's
/// controller needs besides the weights) into `out`. Several `dirs` (snapshots of one run)
/// export the parameter-wise mean of their actors ([`MlpPolicy::average`]); they must hold
/// one config, and the last one's curricula give `task_params.json`.
///
/// # Errors
/// A run that cannot be read, configs that differ, or a file that cannot be written.
pub fn export(dirs: &[PathBuf], out: &Path) -> Result<Value, CliError> {
    let Some(last) = dirs.last() else {
        return Err(CliError("export: no checkpoint given".into()));
    };
    let (cfg, mut pols, extra) = load_run(last)?;
    if dirs.len() > 1 {
        let mut sets: [Vec<MlpPolicy>; 2] = [Vec::new(), Vec::new()];
        for dir in dirs {
            let (c, p, _) = load_run(dir)?;
            if c != cfg {
                return Err(CliError(format!(
                    "{} and {}: the configs differ; averaging needs snapshots of one run on \
                     one config",
                    dir.display(),
                    last.display()
                )));
            }
            for (set, p) in sets.iter_mut().zip(p) {
                set.push(p);
            }
        }
        for (i, set) in sets.iter().enumerate() {
            pols[i] = MlpPolicy::average(set).map_err(|e| {
                CliError(format!(
                    "averaging the {} actors: {e}",
                    ["launcher", "jumper"][i]
                ))
            })?;
        }
    }
    std::fs::create_dir_all(out).map_err(|e| CliError(format!("{}: {e}", out.display())))?;
    let mut files = Vec::new();
    // The run's config and the curricula's stage: `cojump eval --policy` rebuilds the task
    // from them (no checkpoint needed; `--stage current` reads the stage).
    let cpath = out.join("config.toml");
    write_atomic(&cpath, &cfg.to_toml())?;
    files.push(cpath.display().to_string());
    if let Ok(ck) = serde_json::from_value::<EnvCheckpoint>(extra) {
        let p = ck.current_params();
        let tpath = out.join("task_params.json");
        write_atomic(
            &tpath,
            &serde_json::to_string_pretty(&p).unwrap_or_default(),
        )?;
        files.push(tpath.display().to_string());
    }
    for (name, p) in ["launcher", "jumper"].iter().zip(&pols) {
        let path = out.join(format!("{name}.cjpol"));
        crate::cli::sim::write_atomic_bytes(&path, &p.to_bytes())?;
        files.push(path.display().to_string());
    }
    let (l, j) = cfg
        .models()
        .map_err(|(k, r)| CliError(format!("{k}: {r}")))?;
    let mut meta = json!({
        "format": "cjpol v1 (see cojump_core::policy)",
        "policy_dt": cfg.env.policy_dt(),
        "observation": super::task::observation_layout(),
        "robots": {
            "launcher": {
                "model": l.name,
                "policy": "launcher.cjpol",
                "default_joint_pos": cojump_core::scenes::default_stance(&l.name),
                "action_scale": cfg.env.launcher.action_scale,
                "kp": cfg.env.launcher.kp, "kd": cfg.env.launcher.kd,
                "settle_kp": cfg.env.launcher.settle_kp.unwrap_or(cfg.env.launcher.kp),
                "settle_kd": cfg.env.launcher.settle_kd.unwrap_or(cfg.env.launcher.kd),
            },
            "jumper": {
                "model": j.name,
                "policy": "jumper.cjpol",
                "default_joint_pos": cojump_core::scenes::default_stance(&j.name),
                "action_scale": cfg.env.jumper.action_scale,
                "kp": cfg.env.jumper.kp, "kd": cfg.env.jumper.kd,
                "settle_kp": cfg.env.jumper.settle_kp.unwrap_or(cfg.env.jumper.kp),
                "settle_kd": cfg.env.jumper.settle_kd.unwrap_or(cfg.env.jumper.kd),
            },
        },
        "action": "q* = default_joint_pos + action_scale * clip(policy(obs), ±action_clip)",
        "action_clip": cfg.env.action_clip,
        "joint_order": "FL, FR, RL, RR × hip, thigh, calf",
        // A deployment stands the robots the way training did before the policy took over.
        "settle": "before the policy runs: hold default_joint_pos on settle_kp / settle_kd \
                   through the settling delay (the full task's is settling_delay_min … \
                   settling_delay_max s of task_params.json); then the policy, on kp / kd",
    });
    if dirs.len() > 1 {
        meta["averaged_from"] = dirs.iter().map(|d| d.display().to_string()).collect();
    }
    let mpath = out.join("policy.json");
    write_atomic(
        &mpath,
        &serde_json::to_string_pretty(&meta).unwrap_or_default(),
    )?;
    files.push(mpath.display().to_string());
    Ok(json!({ "files": files }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::TaskConfig;

    fn ppo_of(text: &str) -> Result<PpoConfig, CliError> {
        let cfg = TaskConfig::parse(text, "test", None).map_err(|e| CliError(e.to_string()))?;
        TrainSettings::from_config(&cfg).map(|(_, p)| p)
    }

    #[test]
    fn keys_unset_by_default_are_known_and_checked() {
        let base = "extends = \"aliengo-go1-base\"\n[train.ppo]\n";
        assert_eq!(ppo_of(base).unwrap().kl_threshold_final, None);
        let p = ppo_of(&format!("{base}kl_threshold_final = 0.002\n")).unwrap();
        assert_eq!(p.kl_threshold_final, Some(0.002));
        let e = ppo_of(&format!("{base}kl_threshold_final = -1.0\n")).unwrap_err();
        assert!(e.to_string().contains("kl_threshold_final"), "{e}");
        let e = ppo_of(&format!("{base}kl_treshold_final = 0.002\n")).unwrap_err();
        assert!(e.to_string().contains("unknown field"), "{e}");
        assert!(e.to_string().contains("kl_threshold_final"), "{e}");
        // The field list holds every key of the serialised defaults, and the unset one.
        let fields = struct_fields::<PpoConfig>();
        let defaults: toml::Table =
            toml::from_str(&toml::to_string(&PpoConfig::default()).unwrap()).unwrap();
        assert!(
            defaults.keys().all(|k| fields.contains(&k.as_str())),
            "{fields:?}"
        );
        assert_eq!(fields.len(), defaults.len() + 1, "{fields:?}");
    }
}
