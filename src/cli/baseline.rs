//! `cojump baseline`: train one robot alone with a single-agent baseline's rewards
//! ([`crate::baseline`]); `cojump eval --launcher DIR --jumper DIR`: run two such solo
//! policies together in the Co-jump scene (the paper's Table I baseline rows).
//!
//! A baseline run directory holds `config.toml` (the resolved task config whose robot and
//! actuator settings it trained with), `baseline.json` (the [`BaselineSettings`]),
//! `checkpoint.safetensors`, `baseline.csv` (one line per iteration) and `policy.cjpol` (the
//! deployment policy). Every file is written atomically.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

use cojump_core::legs::LegMap;
use cojump_core::policy::MlpPolicy;
use cojump_core::scenes::{default_stance, standing_configuration};
use cojump_trainers::{Mode, MultiAgentVecEnv, PpoConfig, Trainer, ValueClip};
use serde_json::{json, Value};

use super::sim::{write_atomic, write_atomic_bytes};
use super::train::{eval_params, eval_report, evaluate, EvalPolicies, EvalRun, LauncherJump};
use super::CliError;
use crate::baseline::{ActionFilter, BaselineJump, BaselineSettings, EpisodeEnd, Method, Role};
use crate::config::TaskConfig;

const CHECKPOINT: &str = "checkpoint.safetensors";
const SETTINGS: &str = "baseline.json";
const POLICY: &str = "policy.cjpol";

/// What `cojump baseline` was asked (its command-line flags).
#[derive(Debug, Clone, clap::Args)]
pub struct BaselineArgs {
    /// atanassov or omninet.
    #[arg(long)]
    pub method: String,
    /// launcher or jumper.
    #[arg(long)]
    pub robot: String,
    /// Task config whose robot, gains and action scale it trains with.
    #[arg(long, default_value = crate::config::DEFAULT_PRESET)]
    pub config: String,
    /// Parallel envs.
    #[arg(long, default_value_t = 64)]
    pub envs: usize,
    /// Threads.
    #[arg(long, default_value_t = 2)]
    pub threads: usize,
    /// Iterations (24 steps per env each).
    #[arg(long, default_value_t = 500)]
    pub iterations: u64,
    /// Run directory (default runs/baseline-METHOD-ROBOT-seedS).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// No per-iteration progress lines.
    #[arg(long)]
    pub quiet: bool,
}

/// The PPO both baselines trained with: rsl_rl's defaults, which both codes use (24 steps
/// per env, lr 1e-3, entropy 0.01, desired KL 0.01, value loss 1.0 with `max` clipping),
/// on the method's network.
pub fn baseline_ppo(method: Method, seed: u64, threads: usize) -> PpoConfig {
    PpoConfig {
        mode: Mode::Ppo,
        actor_hidden: method.hidden(),
        critic_hidden: method.hidden(),
        rollout: 24,
        learning_rate: 1e-3,
        kl_threshold: Some(0.01),
        entropy_coef: 0.01,
        value_loss_scale: 1.0,
        value_clip_mode: ValueClip::Max,
        seed,
        threads,
        ..PpoConfig::default()
    }
}

/// The solo env of `settings.role` with `cfg`'s robot model and actuator settings.
///
/// # Errors
/// A robot that does not load, bad settings.
pub fn baseline_env(
    cfg: &TaskConfig,
    settings: BaselineSettings,
    envs: usize,
    seed: u64,
    threads: usize,
) -> Result<BaselineJump, CliError> {
    let (l, j) = cfg
        .models()
        .map_err(|(k, r)| CliError(format!("{k}: {r}")))?;
    let (model, robot) = match settings.role {
        Role::Launcher => (l, cfg.env.launcher),
        Role::Jumper => (j, cfg.env.jumper),
    };
    BaselineJump::new(
        model,
        robot,
        cfg.env.substeps,
        cfg.env.dt,
        cfg.env.action_clip,
        settings,
        envs,
        seed,
        threads,
    )
    .map_err(|e| CliError(e.to_string()))
}

/// Means of a batch of finished solo episodes: `(episodes, jump share with a flight,
/// success rate of jump commands, mean rise of jump commands)`.
fn summarize(ended: &[EpisodeEnd]) -> (usize, f64, f64, f64) {
    let jumps: Vec<&EpisodeEnd> = ended.iter().filter(|e| e.jump).collect();
    if jumps.is_empty() {
        return (ended.len(), f64::NAN, f64::NAN, f64::NAN);
    }
    let k = jumps.len() as f64;
    (
        ended.len(),
        jumps.iter().filter(|e| e.jumped).count() as f64 / k,
        jumps.iter().filter(|e| e.success).count() as f64 / k,
        jumps.iter().map(|e| e.rise).sum::<f64>() / k,
    )
}

/// Runs `cojump baseline`; returns the last progress record.
pub fn train_baseline(args: &BaselineArgs) -> Result<Value, CliError> {
    let method = Method::parse(&args.method).ok_or_else(|| {
        CliError(format!(
            "--method {}: expected atanassov or omninet",
            args.method
        ))
    })?;
    let role = Role::parse(&args.robot).ok_or_else(|| {
        CliError(format!(
            "--robot {}: expected launcher or jumper",
            args.robot
        ))
    })?;
    if args.envs == 0 || args.threads == 0 {
        return Err(CliError("--envs and --threads must be ≥ 1".into()));
    }
    let cfg = TaskConfig::load(&args.config).map_err(|e| CliError(e.to_string()))?;
    let settings = BaselineSettings::new(method, role);
    let dir = args.out.clone().unwrap_or_else(|| {
        PathBuf::from(format!(
            "runs/baseline-{}-{}-seed{}",
            method.name(),
            role.name(),
            args.seed
        ))
    });
    if dir.join(CHECKPOINT).exists() {
        return Err(CliError(format!(
            "{}: already holds a baseline run; choose another --out",
            dir.display()
        )));
    }
    let mut env = baseline_env(&cfg, settings.clone(), args.envs, args.seed, args.threads)?;
    std::fs::create_dir_all(&dir).map_err(|e| CliError(format!("{}: {e}", dir.display())))?;
    write_atomic(&dir.join("config.toml"), &cfg.to_toml())?;
    write_atomic(
        &dir.join(SETTINGS),
        &serde_json::to_string_pretty(&settings).unwrap_or_default(),
    )?;
    let csv_path = dir.join("baseline.csv");
    let header = "iteration,samples,stage,episodes,flight_share,success_rate,mean_rise,\
                  mean_reward,lr,kl,std,samples_per_s";
    write_atomic(&csv_path, &format!("{header}\n"))?;
    let mut trainer = Trainer::new(baseline_ppo(method, args.seed, args.threads), &env)
        .map_err(|e| CliError(e.to_string()))?;
    env.reset().map_err(|e| CliError(e.to_string()))?;
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        let _ = ctrlc::set_handler(move || stop.store(true, Ordering::SeqCst));
    }
    let mut csv = std::fs::OpenOptions::new()
        .append(true)
        .open(&csv_path)
        .map_err(|e| CliError(format!("{}: {e}", csv_path.display())))?;
    let started = Instant::now();
    let mut last = json!({});
    let save = |trainer: &Trainer, stage: usize| -> Result<(), CliError> {
        trainer
            .save(
                dir.join(CHECKPOINT),
                &json!({ "baseline": settings, "stage": stage }),
            )
            .map_err(|e| CliError(e.to_string()))?;
        let pol = trainer
            .export_policy(0)
            .map_err(|e| CliError(e.to_string()))?;
        write_atomic_bytes(&dir.join(POLICY), &pol.to_bytes())
    };
    while trainer.iteration() < args.iterations && !stop.load(Ordering::SeqCst) {
        let st = trainer
            .iterate(&mut env)
            .map_err(|e| CliError(e.to_string()))?;
        let (eps, flight, success, rise) = summarize(&env.take_ended());
        let a = &st.agents[0];
        let sps = st.total_samples as f64 / started.elapsed().as_secs_f64();
        let row = format!(
            "{},{},{},{eps},{flight},{success},{rise},{},{},{},{},{sps:.0}",
            st.iteration,
            st.total_samples,
            env.stage(),
            a.mean_reward,
            a.lr,
            a.kl,
            a.std,
        );
        writeln!(csv, "{row}").map_err(|e| CliError(format!("{}: {e}", csv_path.display())))?;
        if !args.quiet {
            errln!(
                "[{} {}] it {:>5}/{}  {:>6.0} samples/s  stage {}  success {:.2}  rise {:.3} m  \
                 flights {:.2}",
                method.name(),
                role.name(),
                st.iteration,
                args.iterations,
                sps,
                env.stage(),
                success,
                rise,
                flight
            );
        }
        last = json!({
            "iteration": st.iteration, "samples": st.total_samples, "stage": env.stage(),
            "success_rate": success, "mean_rise": rise, "flight_share": flight,
        });
        if st.iteration % 50 == 0 {
            save(&trainer, env.stage())?;
        }
    }
    save(&trainer, env.stage())?;
    errln!(
        "saved {} and {} ({:.0} s)",
        dir.join(CHECKPOINT).display(),
        dir.join(POLICY).display(),
        started.elapsed().as_secs_f64()
    );
    Ok(last)
}

/// A baseline run's policy and settings.
pub fn load_baseline(dir: &Path) -> Result<(TaskConfig, BaselineSettings, MlpPolicy), CliError> {
    let sp = dir.join(SETTINGS);
    let text = std::fs::read_to_string(&sp).map_err(|e| {
        CliError(format!(
            "{}: {e} (not a baseline run directory from `cojump baseline`?)",
            sp.display()
        ))
    })?;
    let settings: BaselineSettings =
        serde_json::from_str(&text).map_err(|e| CliError(format!("{}: {e}", sp.display())))?;
    settings
        .validate()
        .map_err(|e| CliError(format!("{}: {e}", sp.display())))?;
    let cp = dir.join("config.toml");
    let cfg =
        TaskConfig::load(cp.to_str().unwrap_or_default()).map_err(|e| CliError(e.to_string()))?;
    let path = dir.join(CHECKPOINT);
    let (mut pols, _) =
        cojump_trainers::checkpoint::read_policies(&path).map_err(|e| CliError(e.to_string()))?;
    if pols.len() != 1 {
        return Err(CliError(format!(
            "{}: {} agents, a baseline run has 1",
            path.display(),
            pols.len()
        )));
    }
    Ok((cfg, settings, pols.remove(0)))
}

/// `cojump eval --launcher DIR --jumper DIR`: the two solo baseline policies together in the
/// Co-jump task of `config` (default: the launcher run's), without communication. With
/// `run.replay`, the first success and the first failure of each seed are written there as
/// replay pages.
pub fn eval_baselines(
    launcher: &Path,
    jumper: &Path,
    config: Option<&str>,
    run: &EvalRun,
) -> Result<Value, CliError> {
    let (cfg_l, set_l, pol_l) = load_baseline(launcher)?;
    let (cfg_j, set_j, pol_j) = load_baseline(jumper)?;
    for (dir, s, want) in [
        (launcher, &set_l, Role::Launcher),
        (jumper, &set_j, Role::Jumper),
    ] {
        if s.role != want {
            return Err(CliError(format!(
                "{}: trained the {}, not the {}",
                dir.display(),
                s.role.name(),
                want.name()
            )));
        }
    }
    let cfg = match config {
        Some(c) => TaskConfig::load(c).map_err(|e| CliError(e.to_string()))?,
        None => cfg_l.clone(),
    };
    // The solo policies only fit the robots and actuators they trained on.
    for (dir, c, role) in [
        (launcher, &cfg_l, Role::Launcher),
        (jumper, &cfg_j, Role::Jumper),
    ] {
        let (spec, mine, theirs) = match role {
            Role::Launcher => (
                (&cfg.robots.launcher, &c.robots.launcher),
                cfg.env.launcher,
                c.env.launcher,
            ),
            Role::Jumper => (
                (&cfg.robots.jumper, &c.robots.jumper),
                cfg.env.jumper,
                c.env.jumper,
            ),
        };
        if spec.0 != spec.1
            || mine != theirs
            || cfg.env.policy_dt() != c.env.policy_dt()
            || cfg.env.action_clip != c.env.action_clip
        {
            return Err(CliError(format!(
                "{}: trained the {} as {} with {:?} at {} s per step (action clip {}); the Co-jump \
                 config has {} with {:?} at {} s (clip {})",
                dir.display(),
                role.name(),
                spec.1,
                theirs,
                c.env.policy_dt(),
                c.env.action_clip,
                spec.0,
                mine,
                cfg.env.policy_dt(),
                cfg.env.action_clip
            )));
        }
    }
    let (l, _) = cfg
        .models()
        .map_err(|(k, r)| CliError(format!("{k}: {r}")))?;
    let map = LegMap::new(&l).map_err(|e| CliError(e.to_string()))?;
    let stance = default_stance(&l.name);
    let stand = standing_configuration(&l, &stance, 0.0, 0.0, 0.0)?[2];
    let mut pols = EvalPolicies {
        policies: [pol_l, pol_j],
        launcher_jump: Some(LauncherJump {
            map,
            stance,
            stand,
            rise: set_l.rise[1],
        }),
        filters: [&set_l, &set_j].map(|s| {
            s.action_filter_hz
                .map(|hz| ActionFilter::new(hz, cfg.env.policy_dt()))
        }),
    };
    let params = eval_params(&cfg, run, None)?;
    let replay = run.replay.as_deref();
    let order = crate::replay::SetOrder::Interleaved { size: run.episodes };
    let mut picker = super::replay::picker_for(replay, order);
    let (over, per_seed) = evaluate(&cfg, &mut pols, &params, run, picker.as_mut())?;
    let label = if set_l.method == set_j.method {
        set_l.method.name().to_string()
    } else {
        format!("{} + {}", set_l.method.name(), set_j.method.name())
    };
    super::replay::write_replays(
        replay,
        picker,
        &cfg,
        &run.backend,
        &format!("baseline {label}"),
    )?;
    Ok(eval_report(
        json!({
            "launcher": launcher.display().to_string(),
            "jumper": jumper.display().to_string(),
        }),
        &cfg,
        &label,
        &format!("{} (baseline {label}, {})", cfg.name, run.backend),
        run,
        &params,
        (&over, &per_seed),
    ))
}
