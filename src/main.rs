//! The `cojump` command-line tool.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use cojump::cli::{self, CliError};

/// Counts live heap bytes for `cojump bench --train`'s memory per env (one relaxed atomic
/// add per allocation; see `cojump::cli::bench::alloc`).
#[global_allocator]
static ALLOC: cli::bench::alloc::CountingAlloc = cli::bench::alloc::CountingAlloc;

#[derive(Parser)]
#[command(
    name = "cojump",
    version,
    about = "Two quadrupeds learning to jump together"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Refuse URDF files with physically impossible link inertias or mimic joints (by default
    /// they load with a warning and are used as given, as Pinocchio does).
    #[arg(long, global = true)]
    strict: bool,
    /// Repair link inertias that violate the triangle inequality as MuJoCo's balanceinertia
    /// does (principal moments set to their mean), with a warning; off by default.
    #[arg(long, global = true)]
    balance_inertia: bool,
    /// Folder searched for `package://` mesh paths of URDF files (repeatable).
    #[arg(long = "package-dir", global = true, value_name = "DIR")]
    package_dirs: Vec<PathBuf>,
}

/// What drives the robots in `replay` and `trajectories`.
#[derive(clap::Args)]
struct PolicyArgs {
    /// Run directory (from `cojump train`).
    #[arg(long, conflicts_with = "policy")]
    checkpoint: Option<PathBuf>,
    /// A folder from `cojump export`, or zero, random or scripted.
    #[arg(long)]
    policy: Option<String>,
    /// Task config for --policy (default: an export's own config.toml, else the base preset).
    #[arg(long)]
    config: Option<String>,
}

impl PolicyArgs {
    fn load(&self) -> Result<cli::replay::Loaded, CliError> {
        cli::replay::load_source(
            self.checkpoint.as_deref(),
            self.policy.as_deref(),
            self.config.as_deref(),
        )
    }
}

/// What `replay` writes.
#[derive(clap::Args)]
struct ReplayOutputs {
    /// The page (HTML), written atomically.
    #[arg(long)]
    out: Option<PathBuf>,
    /// A video of the page at 30 fps (headless Chromium + ffmpeg; .mp4 is H.264).
    #[arg(long)]
    video: Option<PathBuf>,
    /// A folder for the video's frames as PNGs (frame00000.png, …).
    #[arg(long)]
    frames: Option<PathBuf>,
    /// One PNG of the page at --at.
    #[arg(long)]
    screenshot: Option<PathBuf>,
    /// Time of the screenshot, s (default: the middle of Robot J's flight).
    #[arg(long)]
    at: Option<f64>,
    /// The episode as a PNG: base heights and phases, rewards, joint torques.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Size of frames and screenshots, WIDTHxHEIGHT.
    #[arg(long, default_value = "1280x720")]
    size: String,
}

impl ReplayOutputs {
    /// The outputs, `--size` parsed.
    fn parse(self) -> Result<cli::replay::Outputs, CliError> {
        Ok(cli::replay::Outputs {
            out: self.out,
            video: self.video,
            frames: self.frames,
            screenshot: self.screenshot,
            at: self.at,
            plot: self.plot,
            size: cli::replay::parse_size(&self.size)?,
        })
    }
}

#[derive(Subcommand)]
enum Command {
    /// Describe a robot model; with --states, evaluate its dynamics at each state (JSON).
    Dynamics {
        /// URDF file of the robot (floating base; fixed when its root link is `world`).
        #[arg(long)]
        urdf: PathBuf,
        /// JSON file {"states": [{"q": [...], "v": [...], "tau": [...]}]}.
        #[arg(long)]
        states: Option<PathBuf>,
    },
    /// Simulate a scene file (see configs/scene-stack.toml) and write the trajectory as JSON.
    Sim {
        /// Scene file (TOML).
        #[arg(long)]
        scene: PathBuf,
        /// Simulated duration, s.
        #[arg(long, default_value_t = 2.0)]
        seconds: f64,
        /// Output trajectory file (JSON), written atomically.
        #[arg(long)]
        out: PathBuf,
        /// Physics backend.
        #[arg(long, default_value = "native")]
        backend: String,
        /// Contact solver: fast or clarabel.
        #[arg(long, default_value = "fast")]
        solver: String,
    },
    /// Train MAPPO on a task config (default: the Aliengo–Go1 base preset); Ctrl-C saves.
    Train(cli::train::TrainArgs),
    /// Evaluate on the full task: the paper's comparison-table columns. Either a MAPPO run
    /// (--checkpoint) or two solo baseline runs (--launcher and --jumper, from `cojump
    /// baseline`) run together without communication.
    Eval {
        /// Run directory (from `cojump train`).
        #[arg(long, conflicts_with_all = ["launcher", "jumper", "policy"])]
        checkpoint: Option<PathBuf>,
        /// Exported policy folder (from `cojump export`, e.g. policies/aliengo-go1-base).
        #[arg(long, conflicts_with_all = ["launcher", "jumper"])]
        policy: Option<PathBuf>,
        /// Baseline run of Robot L (from `cojump baseline --robot launcher`).
        #[arg(long, requires = "jumper")]
        launcher: Option<PathBuf>,
        /// Baseline run of Robot J (from `cojump baseline --robot jumper`).
        #[arg(long, requires = "launcher")]
        jumper: Option<PathBuf>,
        /// Co-jump task config for baselines (default: the launcher run's).
        #[arg(long)]
        config: Option<String>,
        /// Fix the platform height, m (the paper's table: 0.9 and 1.2).
        #[arg(long)]
        height: Option<f64>,
        /// Fix the platform direction, degrees from the launcher's heading (0 … 180).
        #[arg(long)]
        yaw: Option<f64>,
        /// Fix the settling delay, s (both ends of its range; the full task's is 1.0–1.6 s).
        #[arg(long)]
        delay: Option<f64>,
        /// Episodes per seed.
        #[arg(long, default_value_t = 32)]
        episodes: usize,
        /// Seeds (mean ± std over seeds).
        #[arg(long, default_value_t = 3)]
        seeds: u64,
        /// Index of the first seed (seeds first-seed .. first-seed + seeds).
        #[arg(long, default_value_t = 0)]
        first_seed: u64,
        /// Task parameters: final (the full task), initial (the curricula's first stages) or
        /// current (where the run's curricula are).
        #[arg(long, default_value = "final")]
        stage: String,
        /// Episode length, s (default: the run's config; the paper's episodes are 10 s). The
        /// power columns are averages over the episode.
        #[arg(long)]
        episode_length: Option<f64>,
        /// Env threads.
        #[arg(long, default_value_t = 2)]
        threads: usize,
        /// Physics backend.
        #[arg(long, default_value = "native")]
        backend: String,
        /// Print JSON instead of the table.
        #[arg(long)]
        json: bool,
        /// Write replay pages of each seed's first success and first failure into this folder.
        #[arg(long)]
        replay: Option<PathBuf>,
        /// Evaluate every snapshot of the --checkpoint run (`train --keep-every N`) on the same
        /// seeds instead: one row each, the best named (score it again on other seeds).
        #[arg(long, requires = "checkpoint", conflicts_with = "replay")]
        snapshots: bool,
        /// With --snapshots: only those from this iteration on.
        #[arg(long, requires = "snapshots", default_value_t = 0)]
        snapshots_from: u64,
    },
    /// Train one robot alone with a single-agent baseline (the paper's Table I): Atanassov
    /// et al.'s curriculum-based jumping or OmniNet. Evaluate two such runs together with
    /// `cojump eval --launcher DIR --jumper DIR`.
    Baseline(cli::baseline::BaselineArgs),
    /// Export a run's actors and normalisers for deployment (launcher.cjpol, jumper.cjpol,
    /// policy.json; with --onnx also launcher.onnx, jumper.onnx).
    Export {
        /// Run directory (from `cojump train`), or a snapshot of one (`RUN/snapshots/iter-N`).
        /// Several (snapshots of one run, one config): their actors are averaged parameter by
        /// parameter, normalisers included; the last one gives the task's stage.
        #[arg(long, num_args = 1.., required = true)]
        checkpoint: Vec<PathBuf>,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
        /// Also write launcher.onnx and jumper.onnx (observation → mean action, normaliser
        /// included, batch dimension dynamic).
        #[arg(long)]
        onnx: bool,
    },
    /// Describe a task config (sizes, layouts, reward terms and weights, curricula,
    /// randomisation) as JSON; with --toml, print the fully resolved config instead.
    Task {
        /// Config file, or the name of an embedded preset (see configs/).
        #[arg(long, default_value = cojump::config::DEFAULT_PRESET)]
        config: String,
        /// Print the resolved config as TOML (every key, `extends` applied).
        #[arg(long)]
        toml: bool,
    },
    /// Run episodes of a task config under a fixed policy; print the metrics table and each
    /// reward term's mean episode sum per robot.
    Rollout {
        /// Config file, or the name of an embedded preset (see configs/).
        #[arg(long, default_value = cojump::config::DEFAULT_PRESET)]
        config: String,
        /// Episodes to run.
        #[arg(long, default_value_t = 16)]
        episodes: usize,
        /// Seed of the env streams and the random policy.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Worker threads stepping the envs.
        #[arg(long, default_value_t = 1)]
        threads: usize,
        /// Parallel envs (at most --episodes).
        #[arg(long, default_value_t = 16)]
        envs: usize,
        /// zero, random or scripted (an open-loop crouch-and-extend jump).
        #[arg(long, default_value = "zero")]
        policy: String,
        /// Task parameters: `final` (every curriculum complete) or `initial` (first stages).
        #[arg(long, default_value = "final")]
        stage: String,
        /// Print JSON instead of tables.
        #[arg(long)]
        json: bool,
        /// Write replay pages of the first success and the first failure into this folder.
        #[arg(long)]
        replay: Option<PathBuf>,
    },
    /// Watch one episode: a self-contained HTML page (3D view, playback, phases, contact
    /// forces, time strip; `#t=SECONDS` shows that instant), and on request its video, frames,
    /// a screenshot and a plot. Episode K of seed S is that of `cojump eval`'s set.
    Replay {
        #[command(flatten)]
        source: PolicyArgs,
        /// Seed of the evaluation set.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Episode of the set (0-based).
        #[arg(long, default_value_t = 0)]
        episode: usize,
        /// Episodes per seed of the set (as `cojump eval --episodes`).
        #[arg(long, default_value_t = 32)]
        episodes: usize,
        /// Fix the platform height, m.
        #[arg(long)]
        height: Option<f64>,
        /// Fix the platform direction, degrees from Robot L's heading.
        #[arg(long)]
        yaw: Option<f64>,
        /// Task parameters: final (the full task), initial (the curricula's first stages) or
        /// current (where the run's curricula are), as `cojump eval --stage`.
        #[arg(long, default_value = "final")]
        stage: String,
        /// Physics backend.
        #[arg(long, default_value = "native")]
        backend: String,
        #[command(flatten)]
        outputs: ReplayOutputs,
    },
    /// Overlay several training runs (their train.csv) in one PNG: training success rate,
    /// curriculum stages, gravity, peak jumper height, landing error and launcher power over
    /// samples, e.g. a preset beside its ablations. Prints what was drawn of each run (JSON).
    Plot {
        /// Run directory (from `cojump train`) or a train.csv; repeat once per run.
        #[arg(long = "run", required = true)]
        runs: Vec<PathBuf>,
        /// Legend label of each --run, in order (default: the run directory's name).
        #[arg(long = "label")]
        labels: Vec<String>,
        /// Iterations in the trailing window of the success rate and the means.
        #[arg(long, default_value_t = 50)]
        window: usize,
        /// Draw each run only up to this many samples (an equal budget).
        #[arg(long)]
        max_samples: Option<f64>,
        /// Output PNG, written atomically.
        #[arg(long)]
        out: PathBuf,
    },
    /// Robot J's base trajectories towards several targets (every --yaw × --height) in one
    /// PNG, the same episode otherwise.
    Trajectories {
        #[command(flatten)]
        source: PolicyArgs,
        /// Platform directions, degrees.
        #[arg(long, value_delimiter = ',', default_value = "0,45,90")]
        yaw: Vec<f64>,
        /// Platform heights, m.
        #[arg(long, value_delimiter = ',', default_value = "0.8")]
        height: Vec<f64>,
        /// Seed of the evaluation set.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Episode of the set (its randomisation is shared by every target).
        #[arg(long, default_value_t = 0)]
        episode: usize,
        /// Task parameters: final, initial or current (as `cojump eval --stage`).
        #[arg(long, default_value = "final")]
        stage: String,
        /// Physics backend.
        #[arg(long, default_value = "native")]
        backend: String,
        /// The PNG, written atomically.
        #[arg(long)]
        out: PathBuf,
    },
    /// Time the standard scenes (µs per 5 ms substep; several backends interleaved), or with
    /// --train the whole MAPPO loop (samples/s; physics / task / inference / update).
    Bench {
        /// Physics backend, or a comma-separated list timed interleaved (with --train: the
        /// loop's one backend).
        #[arg(long, default_value = "native")]
        backend: String,
        /// Contact solver: fast or clarabel.
        #[arg(long, default_value = "fast")]
        solver: String,
        /// Substeps per repetition (with --train: of the bare-physics timing).
        #[arg(long, default_value_t = 2000)]
        substeps: usize,
        /// Timed repetitions (the median is reported).
        #[arg(long, visible_alias = "reps", default_value_t = 5)]
        repetitions: usize,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
        /// Time only the scenes whose name contains this text (e.g. `stack`, `random`).
        #[arg(long)]
        scene: Option<String>,
        /// Time the whole MAPPO training loop (writes no file).
        #[arg(long)]
        train: bool,
        /// --train: task config or preset.
        #[arg(long, default_value = cojump::config::DEFAULT_PRESET)]
        config: String,
        /// --train: network preset, paper, cpu or custom (default: the config's).
        #[arg(long)]
        network: Option<String>,
        /// --train: parallel envs (default: the config's train.envs).
        #[arg(long)]
        envs: Option<usize>,
        /// --train: threads, one count or a comma-separated list (one loop each).
        #[arg(long, default_value = "1")]
        threads: String,
        /// --train: timed iterations per loop (after one warm-up iteration).
        #[arg(long, default_value_t = 3)]
        iterations: u64,
        /// --train: seed of the envs and the trainer.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
}

fn run(command: Command) -> Result<Option<serde_json::Value>, CliError> {
    match command {
        Command::Dynamics { urdf, states } => {
            let options = cojump::robots::urdf_options();
            cli::dynamics::run(&urdf, states.as_deref(), &options).map(Some)
        }
        Command::Sim {
            scene,
            seconds,
            out,
            backend,
            solver,
        } => {
            if !(seconds.is_finite() && seconds >= 0.0) {
                return Err(CliError(format!("--seconds must be ≥ 0, got {seconds}")));
            }
            let prep = cli::sim::prepare(&scene)?;
            let make = cli::bench::backend_factory(&backend, &solver)?;
            let mut sim = make(&prep.scene)?;
            let traj = cli::sim::simulate(sim.as_mut(), &prep, seconds)?;
            cli::sim::write_atomic(&out, &traj.to_string())?;
            cli::write_stderr(format_args!(
                "wrote {} ({} samples)",
                out.display(),
                traj["time"].as_array().map_or(0, |t| t.len())
            ));
            Ok(None)
        }
        Command::Train(args) => {
            native_only(&args.backend)?;
            cli::train::train(&args).map(|_| None)
        }
        Command::Eval {
            checkpoint,
            policy,
            launcher,
            jumper,
            config,
            height,
            yaw,
            delay,
            episodes,
            seeds,
            first_seed,
            stage,
            episode_length,
            threads,
            backend,
            json,
            replay,
            snapshots,
            snapshots_from,
        } => {
            let run = cli::train::EvalRun {
                backend,
                episodes,
                seeds,
                first_seed,
                threads,
                height,
                yaw,
                delay,
                stage: stage.parse()?,
                episode_length,
                json,
                replay,
            };
            let doc =
                match (checkpoint.or(policy), launcher, jumper) {
                    (Some(dir), None, None) => {
                        if config.is_some() {
                            return Err(CliError(
                                "--config is for baselines; a run's own config.toml is used".into(),
                            ));
                        }
                        if snapshots {
                            cli::snapshots::eval_snapshots(&dir, snapshots_from, &run)?
                        } else {
                            cli::train::eval(&dir, &run)?
                        }
                    }
                    (None, Some(l), Some(j)) => {
                        cli::baseline::eval_baselines(&l, &j, config.as_deref(), &run)?
                    }
                    _ => return Err(CliError(
                        "give --checkpoint DIR, --policy DIR, or --launcher DIR and --jumper DIR"
                            .into(),
                    )),
                };
            Ok(json.then_some(doc))
        }
        Command::Baseline(args) => cli::baseline::train_baseline(&args).map(Some),
        Command::Export {
            checkpoint,
            out,
            onnx,
        } => cojump::onnx::export(&checkpoint, &out, onnx).map(Some),
        Command::Task { config, toml } => {
            let cfg = load_config(&config)?;
            if toml {
                cli::write_stdout(format_args!("{}", cfg.to_toml()), false);
                return Ok(None);
            }
            cli::task::describe(&cfg).map(Some)
        }
        Command::Rollout {
            config,
            episodes,
            seed,
            threads,
            envs,
            policy,
            stage,
            json,
            replay,
        } => {
            let cfg = load_config(&config)?;
            let policy: cli::rollout::FixedPolicy = policy.parse()?;
            let stage: cli::rollout::Stage = stage.parse()?;
            if threads == 0 {
                return Err(CliError("--threads must be ≥ 1".into()));
            }
            let started = std::time::Instant::now();
            let order = cojump::replay::SetOrder::Completion { size: episodes };
            let mut picker = cli::replay::picker_for(replay.as_deref(), order);
            let res = cli::rollout::rollout(
                &cfg,
                policy,
                stage,
                episodes,
                envs,
                seed,
                threads,
                picker.as_mut(),
            )?;
            let label = format!("{policy:?}").to_lowercase();
            cli::replay::write_replays(replay.as_deref(), picker, &cfg, "native", &label)?;
            let h = cli::rollout::stage_params(&cfg.curriculum, stage)?.target_height_max;
            let (doc, text) = cli::rollout::report(&cfg, policy, &res, h, json);
            if !json {
                cli::write_stdout(format_args!("{text}"), false);
                cli::write_stderr(format_args!(
                    "{} episodes, {} batch steps in {:.1} s",
                    res.episodes.len(),
                    res.batch_steps,
                    started.elapsed().as_secs_f64()
                ));
            }
            Ok(doc)
        }
        Command::Replay {
            source,
            seed,
            episode,
            episodes,
            height,
            yaw,
            stage,
            backend,
            outputs,
        } => {
            let outs = outputs.parse()?;
            let mut src = source.load()?;
            let spec = cli::replay::EpisodeSpec {
                seed,
                episode,
                episodes,
                height,
                yaw_deg: yaw,
                stage: stage.parse()?,
            };
            cli::replay::replay(&mut src, &spec, &backend, &outs).map(Some)
        }
        Command::Plot {
            runs,
            labels,
            window,
            max_samples,
            out,
        } => {
            if !labels.is_empty() && labels.len() != runs.len() {
                return Err(CliError(format!(
                    "{} --label for {} --run: give one per run, in order, or none",
                    labels.len(),
                    runs.len()
                )));
            }
            let mut labels = labels.into_iter();
            let runs: Vec<_> = runs
                .iter()
                .map(|p| cojump::plot::compare::Run::from_path(p, labels.next()))
                .collect();
            let options = cojump::plot::compare::CompareOptions {
                window,
                max_samples,
            };
            let drawn = cojump::plot::compare::plot_runs(&runs, &options, &out)?;
            Ok(Some(serde_json::json!({
                "out": out.display().to_string(),
                "runs": drawn,
            })))
        }
        Command::Trajectories {
            source,
            yaw,
            height,
            seed,
            episode,
            stage,
            backend,
            out,
        } => {
            let stage = stage.parse()?;
            let mut src = source.load()?;
            cli::replay::trajectories(
                &mut src, seed, episode, stage, &yaw, &height, &backend, &out,
            )
            .map(Some)
        }
        Command::Bench {
            backend,
            solver,
            substeps,
            repetitions,
            json,
            scene,
            train,
            config,
            network,
            envs,
            threads,
            iterations,
            seed,
        } => {
            if substeps == 0 || repetitions == 0 {
                return Err(CliError("--substeps and --repetitions must be ≥ 1".into()));
            }
            if !train {
                if network.is_some() || envs.is_some() {
                    return Err(CliError(
                        "--network and --envs apply to bench --train only".into(),
                    ));
                }
                let doc = cli::bench::run(
                    &backend,
                    &solver,
                    scene.as_deref(),
                    substeps,
                    repetitions,
                    json,
                )?;
                return Ok(json.then_some(doc));
            }
            if solver != "fast" {
                return Err(CliError(
                    "--solver: bench --train runs the backend's default solver".into(),
                ));
            }
            if scene.is_some() {
                return Err(CliError(
                    "--scene applies to the scene benchmark, not bench --train".into(),
                ));
            }
            let args = cli::bench::training::TrainBenchArgs {
                config,
                backend,
                network: network.as_deref().map(str::parse).transpose()?,
                envs,
                threads: cli::bench::training::parse_threads(&threads)?,
                iterations,
                substeps,
                reps: repetitions,
                seed,
            };
            let doc = cli::bench::training::run(&args, json)?;
            Ok(json.then_some(doc))
        }
    }
}

fn native_only(backend: &str) -> Result<(), CliError> {
    match backend {
        "native" => Ok(()),
        other => Err(CliError(format!(
            "--backend {other}: training and evaluation run on the native backend in this build"
        ))),
    }
}

fn load_config(spec: &str) -> Result<cojump::config::TaskConfig, CliError> {
    cojump::config::TaskConfig::load(spec).map_err(|e| CliError(e.to_string()))
}

fn main() -> ExitCode {
    cli::bench::alloc::mark_installed();
    let args = Cli::parse();
    // Every URDF path a command loads gets these (the embedded robots load cleanly anyway).
    cojump::robots::set_urdf_options(cojump::core::urdf::UrdfOptions {
        strict: args.strict,
        balance_inertia: args.balance_inertia,
        package_dirs: args.package_dirs,
    });
    match run(args.command) {
        Ok(out) => {
            if let Some(json) = out {
                cli::write_stdout(format_args!("{json}"), true);
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            cli::write_stderr(format_args!("error: {e}"));
            ExitCode::from(2)
        }
    }
}
