//! `cojump replay` and `cojump trajectories`: one episode of a policy recorded and shown —
//! the replay page, its frames, video and screenshot, the per-episode plot — and Robot J's
//! trajectories towards several targets in one plot.
//!
//! **Which episode.** `--seed S --episode K` is episode `K` of seed `S` of `cojump eval`'s set
//! of `--episodes N` (default 32, as eval's): the same env seed, env index `K mod n` and
//! env episode `K div n` (`n = min(N, 64)` envs), the same task parameters (`--stage`: the
//! full task by default, `--height` fixing the platform height) and deterministic actions, so
//! a checkpoint's replay is that eval episode (`eval --first-seed S` starts its seeds at `S`). `--yaw DEG` additionally pins the platform's direction (both ends of
//! the yaw range set to it, as `cojump eval --yaw` does: the episode's other draws are
//! unchanged, so it is that eval episode too).
//!
//! **Sources.** `--checkpoint DIR` (a `cojump train` run, its own config), `--policy DIR` (a
//! `cojump export` folder: its own `config.toml`, or `--config`, which its `policy.json` is
//! checked against), or `--policy zero|random|scripted` (as `cojump rollout`; `random` draws
//! from a stream of its own per episode).
//!
//! Everything is simulated and checked before anything is written; each file is written
//! atomically.

use std::path::{Path, PathBuf};

use cojump_core::backend::{BackendError, PhysicsBackend, Scene};
use cojump_core::curriculum::TaskParams;
use cojump_core::policy::{MlpPolicy, Policy};
use cojump_core::randomization::EpisodeRng;
use cojump_core::task::observation::ACTION_DIM;
use serde_json::{json, Value};

use super::rollout::{scripted_action, FixedPolicy, Stage};
use super::sim::{write_atomic, write_atomic_bytes};
use super::CliError;
use crate::config::TaskConfig;
use crate::replay::browser::{self, FrameDir, FPS};
use crate::replay::{
    build_env, env_err, page, plot, resimulate, ContactPoints, EpisodePicker, Recorder, Replay,
    SetOrder, Source,
};

/// What drives the robots.
#[derive(Debug)]
pub enum Driver {
    /// `[launcher, jumper]` deployment policies, each on its own observation.
    Policies(Box<[MlpPolicy; 2]>),
    /// A fixed policy of `cojump rollout`.
    Fixed(FixedPolicy),
}

/// A policy source with its task config.
#[derive(Debug)]
pub struct Loaded {
    /// The task config.
    pub cfg: TaskConfig,
    /// The policies.
    pub driver: Driver,
    /// How the page names them (`checkpoint runs/x`, `export policy/`, `scripted`).
    pub label: String,
    /// The task parameters where a run's curricula are (`--stage current`), when the source
    /// records them.
    pub current: Option<TaskParams>,
}

/// The policies of a `cojump export` folder, checked against `cfg`: both `.cjpol` files, and
/// `policy.json`'s robots, action scales and policy step.
pub fn load_exported(dir: &Path, cfg: &TaskConfig) -> Result<[MlpPolicy; 2], CliError> {
    let meta_path = dir.join("policy.json");
    let text = std::fs::read_to_string(&meta_path).map_err(|e| {
        CliError(format!(
            "{}: {e} (not a folder from `cojump export`?)",
            meta_path.display()
        ))
    })?;
    let meta: Value = serde_json::from_str(&text)
        .map_err(|e| CliError(format!("{}: {e}", meta_path.display())))?;
    let (l, j) = cfg
        .models()
        .map_err(|(k, r)| CliError(format!("{k}: {r}")))?;
    let mismatch = |what: String| {
        CliError(format!(
            "{}: {what} (export of another config than {}? give its --config)",
            meta_path.display(),
            cfg.name
        ))
    };
    let dt = meta["policy_dt"].as_f64();
    if dt.is_none_or(|d| (d - cfg.env.policy_dt()).abs() > 1e-12) {
        return Err(mismatch(format!(
            "policy_dt {dt:?}, the config's is {}",
            cfg.env.policy_dt()
        )));
    }
    let mut pols = Vec::with_capacity(2);
    for (role, model, settings) in [
        ("launcher", &l.name, &cfg.env.launcher),
        ("jumper", &j.name, &cfg.env.jumper),
    ] {
        let r = &meta["robots"][role];
        if r["model"].as_str() != Some(model.as_str()) {
            return Err(mismatch(format!(
                "{role} model {}, the config's is {model}",
                r["model"]
            )));
        }
        let scale = r["action_scale"].as_f64();
        if scale != Some(settings.action_scale) {
            return Err(mismatch(format!(
                "{role} action_scale {scale:?}, the config's is {}",
                settings.action_scale
            )));
        }
        let file = dir.join(r["policy"].as_str().unwrap_or(&format!("{role}.cjpol")));
        let bytes =
            std::fs::read(&file).map_err(|e| CliError(format!("{}: {e}", file.display())))?;
        pols.push(
            MlpPolicy::from_bytes(&bytes)
                .map_err(|e| CliError(format!("{}: {e}", file.display())))?,
        );
    }
    let pols: [MlpPolicy; 2] = pols
        .try_into()
        .map_err(|_| CliError("two policies expected".into()))?;
    super::train::check_sizes(dir, &pols)?;
    Ok(pols)
}

/// Reads the policy source of `--checkpoint` / `--policy` (with `--config` where it applies).
pub fn load_source(
    checkpoint: Option<&Path>,
    policy: Option<&str>,
    config: Option<&str>,
) -> Result<Loaded, CliError> {
    let load_cfg = || {
        TaskConfig::load(config.unwrap_or(crate::config::DEFAULT_PRESET))
            .map_err(|e| CliError(e.to_string()))
    };
    match (checkpoint, policy) {
        (Some(dir), None) => {
            if config.is_some() {
                return Err(CliError(
                    "--config is for --policy; a run's own config.toml is used".into(),
                ));
            }
            let (cfg, pols, current) = super::train::load_run_source(dir)?;
            Ok(Loaded {
                cfg,
                driver: Driver::Policies(Box::new(pols)),
                label: format!("checkpoint {}", dir.display()),
                current: Some(current),
            })
        }
        (None, Some(p)) => match p.parse::<FixedPolicy>() {
            Ok(fixed) => Ok(Loaded {
                cfg: load_cfg()?,
                driver: Driver::Fixed(fixed),
                label: p.to_string(),
                current: None,
            }),
            Err(_) => {
                let dir = Path::new(p);
                if !dir.is_dir() {
                    return Err(CliError(format!(
                        "--policy {p}: neither zero, random, scripted nor a folder from \
                         `cojump export`"
                    )));
                }
                let label = format!("export {}", dir.display());
                if config.is_none() && dir.join("config.toml").is_file() {
                    // The export's own config (and curricula stage), as `cojump eval --policy`.
                    let (cfg, pols, current) = super::train::load_source(dir)?;
                    return Ok(Loaded {
                        cfg,
                        driver: Driver::Policies(Box::new(pols)),
                        label,
                        current,
                    });
                }
                let cfg = load_cfg()?;
                let pols = load_exported(dir, &cfg)?;
                Ok(Loaded {
                    cfg,
                    driver: Driver::Policies(Box::new(pols)),
                    label,
                    current: None,
                })
            }
        },
        _ => Err(CliError(
            "give --checkpoint DIR, or --policy DIR|zero|random|scripted".into(),
        )),
    }
}

/// Which episode to run (see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EpisodeSpec {
    /// Seed label, as `cojump eval`'s seeds.
    pub seed: u64,
    /// Index in the set.
    pub episode: usize,
    /// Episodes in the set (eval's `--episodes`).
    pub episodes: usize,
    /// Fixed platform height, m.
    pub height: Option<f64>,
    /// Fixed platform yaw, degrees.
    pub yaw_deg: Option<f64>,
    /// Which task parameters (as `cojump eval --stage`).
    pub stage: Stage,
}

/// Runs the episode `spec` of `src` on the backend `factory` builds, recording it.
pub fn run_episode<B, F>(
    src: &mut Loaded,
    spec: &EpisodeSpec,
    factory: F,
) -> Result<Replay, CliError>
where
    B: PhysicsBackend + ContactPoints,
    F: Fn(&Scene) -> Result<B, BackendError> + Send + Sync + 'static,
{
    if spec.episodes == 0 {
        return Err(CliError("--episodes must be ≥ 1".into()));
    }
    if spec.episode >= spec.episodes {
        return Err(CliError(format!(
            "--episode {} is out of range: the set has {} episodes per seed (0 … {}; \
             --episodes sets its size)",
            spec.episode,
            spec.episodes,
            spec.episodes - 1
        )));
    }
    let cfg = &src.cfg;
    let run = super::train::EvalRun {
        height: spec.height,
        yaw: spec.yaw_deg,
        stage: spec.stage,
        ..Default::default()
    };
    let params = super::train::eval_params(cfg, &run, src.current)?;
    let n = super::train::eval_envs(spec.episodes);
    let (env_index, env_episode) = ((spec.episode % n) as u64, (spec.episode / n) as u64);
    let env_seed = super::train::eval_env_seed(spec.seed);
    let mut env = build_env(cfg, factory, env_seed, env_index)?;
    env.set_next_episode(env_episode);
    let (mut obs_l, mut obs_j, _) = env.reset(&params).map_err(env_err)?;
    if let Some(deg) = spec.yaw_deg {
        let got = env.target_yaw().to_degrees();
        if (got - deg).abs() > 1e-6 {
            return Err(CliError(format!(
                "--yaw {deg}: the platform came out at {got}°"
            )));
        }
    }
    let mut rec = Recorder::new(
        &env,
        Source {
            config: cfg.name.clone(),
            policy: src.label.clone(),
            seed: spec.seed,
            episode: spec.episode as u64,
            gravity: params.gravity,
        },
    )?;
    let mut rng = EpisodeRng::new(spec.seed ^ 0x5eed_fac7_10e5_0001, spec.episode as u64, 0);
    let max_steps = (cfg.env.success.episode_length / cfg.env.policy_dt()).ceil() as usize + 2;
    let (mut al, mut aj) = ([0.0f32; ACTION_DIM], [0.0f32; ACTION_DIM]);
    for _ in 0..max_steps {
        match &mut src.driver {
            Driver::Policies(p) => {
                p[0].act(&obs_l, &mut al)
                    .map_err(|e| CliError(format!("launcher policy: {e}")))?;
                p[1].act(&obs_j, &mut aj)
                    .map_err(|e| CliError(format!("jumper policy: {e}")))?;
            }
            Driver::Fixed(FixedPolicy::Zero) => {}
            Driver::Fixed(FixedPolicy::Random) => {
                al = std::array::from_fn(|_| rng.uniform(-1.0, 1.0) as f32);
                aj = std::array::from_fn(|_| rng.uniform(-1.0, 1.0) as f32);
            }
            Driver::Fixed(FixedPolicy::Scripted) => {
                let k = env.step_count().saturating_sub(env.settle_steps());
                al = scripted_action(k, true);
                aj = scripted_action(k, false);
            }
        }
        let out = env.step(&al, &aj).map_err(env_err)?;
        rec.step(&env, &out)?;
        if rec.done() {
            return Ok(rec.finish());
        }
        (obs_l, obs_j) = (out.obs_l, out.obs_j);
    }
    Err(CliError(format!(
        "the episode did not end within {max_steps} steps"
    )))
}

/// Runs episode `spec` of `src` on the backend named `backend`.
pub fn record(src: &mut Loaded, spec: &EpisodeSpec, backend: &str) -> Result<Replay, CliError> {
    with_backend!(backend, |f| run_episode(src, spec, f))
}

/// The picker of `--replay DIR` (none without it), numbering episodes by `order`.
pub fn picker_for(dir: Option<&Path>, order: SetOrder) -> Option<EpisodePicker> {
    dir.map(|_| EpisodePicker::new(order))
}

/// `--replay DIR` of `eval` and `rollout`: re-runs the episodes `picker` kept on `backend` and
/// writes their pages into `dir` as `seed<S>-episode<K>-<success|failure>.html`, naming each
/// on stderr. Nothing without a `dir` and a `picker`.
pub fn write_replays(
    dir: Option<&Path>,
    picker: Option<EpisodePicker>,
    cfg: &TaskConfig,
    backend: &str,
    policy: &str,
) -> Result<(), CliError> {
    let (Some(dir), Some(picker)) = (dir, picker) else {
        return Ok(());
    };
    let picked = picker.finish();
    let mut pages = Vec::with_capacity(picked.len());
    for p in &picked {
        let replay = with_backend!(backend, |f| resimulate(cfg, f, p, policy))?;
        pages.push((p, page::html(&replay)?));
    }
    std::fs::create_dir_all(dir).map_err(|e| CliError(format!("{}: {e}", dir.display())))?;
    for (p, html) in pages {
        let path = dir.join(format!(
            "seed{}-episode{}-{}.html",
            p.seed,
            p.index,
            if p.success { "success" } else { "failure" }
        ));
        write_atomic(&path, &html)?;
        errln!("wrote {}", path.display());
    }
    Ok(())
}

/// What `cojump replay` writes besides (or instead of) the page.
#[derive(Debug, Clone, Default)]
pub struct Outputs {
    /// The page.
    pub out: Option<PathBuf>,
    /// A video (`.mp4`: H.264).
    pub video: Option<PathBuf>,
    /// A folder for `frame00000.png`, … at 30 fps.
    pub frames: Option<PathBuf>,
    /// One PNG of the page at `at`.
    pub screenshot: Option<PathBuf>,
    /// The screenshot's time, s (default: the middle of Robot J's flight, else of the episode).
    pub at: Option<f64>,
    /// The per-episode PNG.
    pub plot: Option<PathBuf>,
    /// Frame size, pixels.
    pub size: (u32, u32),
}

/// Parses `WxH` (each 64 … 4096, even: H.264 needs even sizes).
pub fn parse_size(s: &str) -> Result<(u32, u32), CliError> {
    let bad = || {
        CliError(format!(
            "--size must be WIDTHxHEIGHT (even, 64 … 4096), got {s:?}"
        ))
    };
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let (w, h): (u32, u32) = (w.parse().map_err(|_| bad())?, h.parse().map_err(|_| bad())?);
    if !(64..=4096).contains(&w) || !(64..=4096).contains(&h) || w % 2 == 1 || h % 2 == 1 {
        return Err(bad());
    }
    Ok((w, h))
}

/// Refuses a `path` whose extension is not one of `exts` (the encoders pick the format from it).
fn ends_with(flag: &str, path: &Path, exts: &[&str]) -> Result<(), CliError> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    if exts.contains(&ext.as_str()) {
        Ok(())
    } else {
        Err(CliError(format!(
            "{flag} {}: the file must end in .{}",
            path.display(),
            exts.join(", .")
        )))
    }
}

/// The default screenshot time: mid-flight of Robot J, else the middle of the episode.
pub fn default_time(replay: &Replay) -> f64 {
    let end = replay.frames.last().map_or(0.0, |f| f.t);
    match (replay.meta.takeoff, replay.meta.touchdown) {
        (Some(a), Some(b)) => 0.5 * (a + b),
        (Some(a), None) => 0.5 * (a + end),
        _ => 0.5 * end,
    }
}

/// `cojump replay`: records the episode and writes what `outs` asks for; returns a summary.
pub fn replay(
    src: &mut Loaded,
    spec: &EpisodeSpec,
    backend: &str,
    outs: &Outputs,
) -> Result<Value, CliError> {
    if outs.out.is_none()
        && outs.video.is_none()
        && outs.frames.is_none()
        && outs.screenshot.is_none()
        && outs.plot.is_none()
    {
        return Err(CliError(
            "nothing to write: give --out PAGE.html (and/or --video, --frames, --screenshot, \
             --plot)"
                .into(),
        ));
    }
    if let Some(at) = outs.at {
        if !(at.is_finite() && at >= 0.0) {
            return Err(CliError(format!("--at must be finite and ≥ 0, got {at}")));
        }
    }
    for (flag, path) in [("--plot", &outs.plot), ("--screenshot", &outs.screenshot)] {
        if let Some(p) = path {
            ends_with(flag, p, &["png"])?;
        }
    }
    if let Some(v) = &outs.video {
        ends_with("--video", v, &["mp4", "mkv", "mov", "webm", "gif"])?;
    }
    // Missing programs are reported before any simulation or file.
    let needs_browser = outs.video.is_some() || outs.frames.is_some() || outs.screenshot.is_some();
    let chromium = if needs_browser {
        Some(browser::chromium()?)
    } else {
        None
    };
    let ffmpeg = match &outs.video {
        Some(_) => Some(browser::ffmpeg()?),
        None => None,
    };

    let replay = record(src, spec, backend)?;
    let html = page::html(&replay)?;
    let end = replay.frames.last().map_or(0.0, |f| f.t);
    let at = outs.at.unwrap_or_else(|| default_time(&replay));
    if at > end + 1e-9 {
        return Err(CliError(format!(
            "--at {at} s is past the episode's end ({end:.2} s)"
        )));
    }
    let mut summary = json!({
        "config": replay.meta.config,
        "policy": replay.meta.policy,
        "seed": spec.seed,
        "episode": spec.episode,
        "frames": replay.frames.len(),
        "duration": end,
        "success": replay.meta.success,
        "end": replay.meta.end,
        "takeoff": replay.meta.takeoff,
        "touchdown": replay.meta.touchdown,
        "peak_jumper_height": replay.meta.peak_jumper_height,
        "page_bytes": html.len(),
    });
    let s = summary.as_object_mut().expect("an object");
    if let Some(p) = &outs.out {
        write_atomic(p, &html)?;
        s.insert("out".into(), json!(p.display().to_string()));
    }
    if let Some(p) = &outs.plot {
        plot::episode_png(&replay, p)?;
        s.insert("plot".into(), json!(p.display().to_string()));
    }
    if let Some(chromium) = chromium {
        // Chromium opens a file: the page itself, or a scratch copy when --out is not given.
        let scratch = FrameDir::new()?;
        let page_path = match &outs.out {
            Some(p) => p.clone(),
            None => {
                let p = scratch.path().join("replay.html");
                write_atomic(&p, &html)?;
                p
            }
        };
        if let Some(shot) = &outs.screenshot {
            let png = browser::render_frames(&chromium, &page_path, &[at], outs.size)?;
            write_atomic_bytes(shot, &png[0])?;
            s.insert("screenshot".into(), json!(shot.display().to_string()));
            s.insert("at".into(), json!(at));
        }
        if outs.video.is_some() || outs.frames.is_some() {
            let n = (end * f64::from(FPS) + 1e-9).floor() as usize + 1;
            let times: Vec<f64> = (0..n).map(|k| k as f64 / f64::from(FPS)).collect();
            let pngs = browser::render_frames(&chromium, &page_path, &times, outs.size)?;
            let dir = match &outs.frames {
                Some(d) => {
                    std::fs::create_dir_all(d)
                        .map_err(|e| CliError(format!("{}: {e}", d.display())))?;
                    s.insert("frames_dir".into(), json!(d.display().to_string()));
                    d.clone()
                }
                None => scratch.path().to_path_buf(),
            };
            for (k, png) in pngs.iter().enumerate() {
                write_atomic_bytes(&dir.join(format!("frame{k:05}.png")), png)?;
            }
            if let (Some(v), Some(ffmpeg)) = (&outs.video, &ffmpeg) {
                browser::encode_video(ffmpeg, &dir, v)?;
                s.insert("video".into(), json!(v.display().to_string()));
                s.insert("video_frames".into(), json!(n));
            }
        }
    }
    Ok(summary)
}

/// `cojump trajectories`: one episode per (yaw, height) target — the same episode `seed`,
/// `episode` at `stage` otherwise — and Robot J's base trajectories in one PNG.
#[allow(clippy::too_many_arguments)]
pub fn trajectories(
    src: &mut Loaded,
    seed: u64,
    episode: usize,
    stage: Stage,
    yaws_deg: &[f64],
    heights: &[f64],
    backend: &str,
    out: &Path,
) -> Result<Value, CliError> {
    if yaws_deg.is_empty() || heights.is_empty() {
        return Err(CliError(
            "--yaw and --height need at least one value each".into(),
        ));
    }
    let mut replays = Vec::new();
    let mut rows = Vec::new();
    for &h in heights {
        for &yaw in yaws_deg {
            let spec = EpisodeSpec {
                seed,
                episode,
                episodes: (episode + 1).max(32),
                height: Some(h),
                yaw_deg: Some(yaw),
                stage,
            };
            let r = record(src, &spec, backend)?;
            rows.push(json!({
                "yaw_deg": yaw,
                "height": h,
                "platform_yaw_deg": r.scene.platform_yaw.to_degrees(),
                "platform_height": r.scene.platform_size[2],
                "success": r.meta.success,
                "end": r.meta.end,
                "peak_jumper_height": r.meta.peak_jumper_height,
            }));
            replays.push((format!("yaw {yaw:.0}°, h {h:.2} m"), r));
        }
    }
    let runs: Vec<plot::Trajectory<'_>> = replays
        .iter()
        .map(|(label, r)| plot::Trajectory {
            label: format!(
                "{label}: {}",
                if r.meta.success { "success" } else { "fail" }
            ),
            replay: r,
        })
        .collect();
    let title = format!(
        "{} · {} · Robot J's base towards each target (seed {seed}, episode {episode})",
        src.cfg.name, src.label
    );
    plot::trajectories_png(&runs, &title, out)?;
    Ok(json!({ "out": out.display().to_string(), "targets": rows }))
}
