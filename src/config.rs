//! Task presets: one TOML file configures a whole Co-jump experiment — the robot pair, the
//! episode ([`EnvSettings`]: gains, geometry, success, rewards, randomisation) and the
//! curricula ([`CurriculaSettings`]).
//!
//! ```toml
//! name = "my-experiment"
//! extends = "aliengo-go1-base"   # an embedded preset or a path relative to this file
//!
//! [robots]
//! jumper = "go2"                 # an embedded robot or a URDF path relative to this file
//!
//! [env.reward.jumper]
//! co_jump = 300.0                # one weight changed, everything else inherited
//! ```
//!
//! - **Layering.** `extends` merges this file over its base table by table (a key given here
//!   replaces the base's, tables merge recursively, arrays are replaced whole); chains are
//!   followed, cycles refused. Keys a file leaves out take the base's value, and keys no file
//!   gives take the code's defaults, which are the paper's (`aliengo-go1-base` spells all of
//!   them out, and a test checks it equals the defaults).
//! - **Errors** name the file, the key path and the reason
//!   (`configs/x.toml: env.jumper.kp: must be finite and ≥ 0`): unknown keys, wrong types,
//!   out-of-range values (every section's `validate`), unknown robots, a launcher without a
//!   `board` link.
//! - **Presets** in `configs/` are embedded in the binary, so `--config aliengo-go1-base`
//!   works from any directory; a path that exists on disk wins over a preset name.

use std::collections::BTreeSet;
use std::fmt;
use std::path::{Path, PathBuf};

use cojump_core::curriculum::CurriculaSettings;
use cojump_core::task::env::EnvSettings;
use cojump_core::{CoreError, Model};
use serde::{Deserialize, Serialize};

/// The embedded presets: `(name, TOML text)`.
pub const PRESETS: [(&str, &str); 10] = [
    (
        "aliengo-go1-base",
        include_str!("../configs/aliengo-go1-base.toml"),
    ),
    (
        "aliengo-go1-initial-stage",
        include_str!("../configs/aliengo-go1-initial-stage.toml"),
    ),
    (
        "paper-literal",
        include_str!("../configs/paper-literal.toml"),
    ),
    (
        "ablation-no-gravity-curriculum",
        include_str!("../configs/ablation-no-gravity-curriculum.toml"),
    ),
    (
        "ablation-no-init-curriculum",
        include_str!("../configs/ablation-no-init-curriculum.toml"),
    ),
    (
        "aliengo-go2-finetune",
        include_str!("../configs/aliengo-go2-finetune.toml"),
    ),
    (
        "js01-go2-finetune",
        include_str!("../configs/js01-go2-finetune.toml"),
    ),
    (
        "js01-go2-finetune-2m",
        include_str!("../configs/js01-go2-finetune-2m.toml"),
    ),
    (
        "js01-go2-base",
        include_str!("../configs/js01-go2-base.toml"),
    ),
    ("flip", include_str!("../configs/flip.toml")),
];

/// The preset `cojump train` and `cojump rollout` use when no config is given.
pub const DEFAULT_PRESET: &str = "aliengo-go1-base";

/// The robot pair (`[robots]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RobotsConfig {
    /// Robot L: an embedded robot (`aliengo`, `js01`) or a URDF path (relative to the config
    /// file); it must have a `board` link.
    pub launcher: String,
    /// Robot J: an embedded robot (`go1`, `go2`) or a URDF path.
    pub jumper: String,
    /// Armature given to every joint, kg·m² (URDF has none).
    pub armature: f64,
}

impl Default for RobotsConfig {
    fn default() -> Self {
        RobotsConfig {
            launcher: "aliengo".into(),
            jumper: "go1".into(),
            armature: crate::robots::DEFAULT_ARMATURE,
        }
    }
}

/// A whole experiment's task configuration (one TOML file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TaskConfig {
    /// Short name, for logs and checkpoints.
    pub name: String,
    /// One line on what the preset is for.
    pub description: String,
    /// The preset or file this one is layered over (resolved at load; kept for the record).
    pub extends: Option<String>,
    /// The robot pair.
    pub robots: RobotsConfig,
    /// The episode.
    pub env: EnvSettings,
    /// The curricula.
    pub curriculum: CurriculaSettings,
    /// The trainer's settings, read by `cojump train` (kept as a table here so that a task
    /// config and a training config can share one file).
    pub train: toml::Table,
}

impl Default for TaskConfig {
    fn default() -> Self {
        TaskConfig {
            name: "default".into(),
            description: String::new(),
            extends: None,
            robots: RobotsConfig::default(),
            env: EnvSettings::default(),
            curriculum: CurriculaSettings::default(),
            train: toml::Table::new(),
        }
    }
}

/// Why a config was refused.
#[derive(Debug)]
pub enum ConfigError {
    /// The file could not be read.
    Io {
        /// The file.
        path: PathBuf,
        /// What the OS said.
        source: std::io::Error,
    },
    /// Neither a file nor an embedded preset of that name.
    NotFound {
        /// What was asked for.
        spec: String,
    },
    /// Not valid TOML.
    Syntax {
        /// File or preset.
        origin: String,
        /// The parser's message (with line and column).
        message: String,
    },
    /// A key with a wrong type, an unknown key, or a value out of range.
    Key {
        /// File or preset.
        origin: String,
        /// Dotted key path, e.g. `env.jumper.kp`.
        key: String,
        /// What is wrong.
        reason: String,
    },
    /// `extends` chains back to a file already being loaded.
    Cycle {
        /// The chain, outermost first.
        chain: Vec<String>,
    },
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ConfigError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            ConfigError::NotFound { spec } => write!(
                f,
                "no config file or preset named {spec:?} (presets: {})",
                PRESETS.map(|p| p.0).join(", ")
            ),
            ConfigError::Syntax { origin, message } => {
                write!(f, "{origin}: invalid TOML: {}", message.trim_end())
            }
            ConfigError::Key {
                origin,
                key,
                reason,
            } => write!(f, "{origin}: {key}: {reason}"),
            ConfigError::Cycle { chain } => {
                write!(f, "config `extends` cycle: {}", chain.join(" → "))
            }
        }
    }
}

impl std::error::Error for ConfigError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ConfigError::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// Where a config's text came from: the name used in errors and the folder relative paths
/// (robots, `extends`) resolve against (`None` for embedded presets: relative paths resolve
/// against the working directory).
#[derive(Debug, Clone)]
struct Origin {
    name: String,
    dir: Option<PathBuf>,
}

fn preset_text(name: &str) -> Option<&'static str> {
    PRESETS.iter().find(|p| p.0 == name).map(|p| p.1)
}

/// Resolves `spec` (a path or a preset name) to its text and origin.
fn open(spec: &str, base: Option<&Path>) -> Result<(String, Origin), ConfigError> {
    let path = match base {
        Some(dir) if Path::new(spec).is_relative() => dir.join(spec),
        _ => PathBuf::from(spec),
    };
    if path.is_file() {
        let text = std::fs::read_to_string(&path).map_err(|source| ConfigError::Io {
            path: path.clone(),
            source,
        })?;
        let dir = path.parent().map(Path::to_path_buf);
        return Ok((
            text,
            Origin {
                name: path.display().to_string(),
                dir,
            },
        ));
    }
    if let Some(text) = preset_text(spec) {
        return Ok((
            text.to_string(),
            Origin {
                name: format!("preset {spec}"),
                dir: None,
            },
        ));
    }
    Err(ConfigError::NotFound {
        spec: spec.to_string(),
    })
}

/// `over` merged into `base`: tables recursively, anything else replaced.
pub fn merge(base: &mut toml::Table, over: toml::Table) {
    for (k, v) in over {
        match (base.get_mut(&k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge(b, o),
            (_, v) => {
                base.insert(k, v);
            }
        }
    }
}

/// Parses `text` and everything it extends into one table.
fn layered(
    text: &str,
    origin: &Origin,
    chain: &mut Vec<String>,
) -> Result<(toml::Table, Origin), ConfigError> {
    if chain.contains(&origin.name) {
        chain.push(origin.name.clone());
        return Err(ConfigError::Cycle {
            chain: chain.clone(),
        });
    }
    chain.push(origin.name.clone());
    let table: toml::Table = toml::from_str(text).map_err(|e| ConfigError::Syntax {
        origin: origin.name.clone(),
        message: e.to_string(),
    })?;
    let Some(ext) = table.get("extends") else {
        return Ok((table, origin.clone()));
    };
    let Some(ext) = ext.as_str() else {
        return Err(ConfigError::Key {
            origin: origin.name.clone(),
            key: "extends".into(),
            reason: "must be a string (a preset name or a path)".into(),
        });
    };
    let (base_text, base_origin) = open(ext, origin.dir.as_deref())?;
    let (mut base, _) = layered(&base_text, &base_origin, chain)?;
    merge(&mut base, table);
    Ok((base, origin.clone()))
}

/// Core's validation keys (`success.x`, `randomization.x`) are relative to the env section.
fn full_key(element: &str) -> String {
    let top = element.split('.').next().unwrap_or("");
    match top {
        "env" | "curriculum" | "robots" | "train" => element.to_string(),
        _ => format!("env.{element}"),
    }
}

impl TaskConfig {
    /// Loads `spec`: a TOML file if one exists at that path, else the embedded preset of that
    /// name. Follows `extends`, deserialises, validates.
    pub fn load(spec: &str) -> Result<Self, ConfigError> {
        let (text, origin) = open(spec, None)?;
        Self::parse(&text, &origin.name, origin.dir.as_deref())
    }

    /// The embedded preset `name`.
    pub fn preset(name: &str) -> Result<Self, ConfigError> {
        let text = preset_text(name).ok_or_else(|| ConfigError::NotFound {
            spec: name.to_string(),
        })?;
        Self::parse(text, &format!("preset {name}"), None)
    }

    /// Parses a config's text; `origin` names it in errors, `dir` is where its relative paths
    /// resolve (the working directory when `None`).
    pub fn parse(text: &str, origin: &str, dir: Option<&Path>) -> Result<Self, ConfigError> {
        let origin = Origin {
            name: origin.to_string(),
            dir: dir.map(Path::to_path_buf),
        };
        let (table, origin) = layered(text, &origin, &mut Vec::new())?;
        // Everything is layered over the code's defaults, so that a partly given table (say
        // `[env.jumper] kp = 35`) keeps the other defaults of its own robot.
        let mut full: toml::Table =
            toml::from_str(&TaskConfig::default().to_toml()).map_err(|e| ConfigError::Syntax {
                origin: "the built-in defaults".into(),
                message: e.to_string(),
            })?;
        merge(&mut full, table);
        let value = toml::Value::Table(full);
        let mut cfg: TaskConfig =
            serde_path_to_error::deserialize(value).map_err(|e| ConfigError::Key {
                origin: origin.name.clone(),
                key: match e.path().to_string() {
                    p if p == "." => "(top level)".to_string(),
                    p => p,
                },
                // toml's Display appends "in `key`"; the key is already in front.
                reason: e.inner().message().to_string(),
            })?;
        cfg.resolve_robot_paths(&origin);
        cfg.validate().map_err(|(key, reason)| ConfigError::Key {
            origin: origin.name.clone(),
            key,
            reason,
        })?;
        Ok(cfg)
    }

    /// A robot given as a relative URDF path resolves against its file's folder.
    fn resolve_robot_paths(&mut self, origin: &Origin) {
        let Some(dir) = &origin.dir else { return };
        for r in [&mut self.robots.launcher, &mut self.robots.jumper] {
            if crate::robots::urdf(r).is_none() && Path::new(r.as_str()).is_relative() {
                *r = dir.join(&*r).display().to_string();
            }
        }
    }

    /// Checks every section; `Err((key path, reason))`.
    pub fn validate(&self) -> Result<(), (String, String)> {
        let core = |e: CoreError| match e {
            CoreError::InvalidModel { element, reason } => (full_key(&element), reason),
            other => ("(config)".to_string(), other.to_string()),
        };
        self.env.validate().map_err(core)?;
        self.curriculum.validate().map_err(core)?;
        if !(self.robots.armature.is_finite() && self.robots.armature >= 0.0) {
            return Err((
                "robots.armature".into(),
                format!("must be finite and ≥ 0, got {}", self.robots.armature),
            ));
        }
        let (l, _) = self.models()?;
        if !l.frames.iter().any(|f| f.name == "board") {
            return Err((
                "robots.launcher".into(),
                format!(
                    "{} has no `board` link to carry Robot J",
                    self.robots.launcher
                ),
            ));
        }
        Ok(())
    }

    /// Loads both robots (`(launcher, jumper)`) with the configured armature.
    pub fn models(&self) -> Result<(Model, Model), (String, String)> {
        let load = |key: &str, spec: &str| -> Result<Model, (String, String)> {
            let mut m = match crate::robots::urdf(spec) {
                Some(text) => Model::from_urdf_str(text),
                None if Path::new(spec).is_file() => crate::robots::load_file(Path::new(spec)),
                None => {
                    return Err((
                        key.to_string(),
                        format!(
                            "{spec:?} is neither an embedded robot ({}) nor a URDF file",
                            crate::robots::NAMES.join(", ")
                        ),
                    ))
                }
            }
            .map_err(|e| (key.to_string(), e.to_string()))?;
            m.set_armature_all(self.robots.armature)
                .map_err(|e| (key.to_string(), e.to_string()))?;
            Ok(m)
        };
        Ok((
            load("robots.launcher", &self.robots.launcher)?,
            load("robots.jumper", &self.robots.jumper)?,
        ))
    }

    /// The config as TOML (every key, `extends` resolved away).
    pub fn to_toml(&self) -> String {
        let mut c = self.clone();
        c.extends = None;
        toml::to_string(&c).unwrap_or_else(|e| format!("# not representable as TOML: {e}\n"))
    }
}

/// Every key path of a TOML table (`a.b.c`), for tests that compare presets.
pub fn key_paths(table: &toml::Table) -> BTreeSet<String> {
    fn walk(prefix: &str, t: &toml::Table, out: &mut BTreeSet<String>) {
        for (k, v) in t {
            let p = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            match v {
                toml::Value::Table(sub) => walk(&p, sub, out),
                _ => {
                    out.insert(p);
                }
            }
        }
    }
    let mut out = BTreeSet::new();
    walk("", table, &mut out);
    out
}
