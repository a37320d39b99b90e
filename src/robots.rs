//! The project's robot files, embedded so that the binary works from any directory.

use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, RwLock};

use cojump_core::urdf::UrdfOptions;
use cojump_core::{CoreError, Model};

/// Names of the embedded robots.
pub const NAMES: [&str; 4] = ["go1", "go2", "aliengo", "js01"];

/// The URDF text of an embedded robot.
pub fn urdf(name: &str) -> Option<&'static str> {
    Some(match name {
        "go1" => include_str!("../robots/go1.urdf"),
        "go2" => include_str!("../robots/go2.urdf"),
        "aliengo" => include_str!("../robots/aliengo.urdf"),
        "js01" => include_str!("../robots/js01.urdf"),
        _ => return None,
    })
}

/// Loads an embedded robot with the armature cojump simulates with (0.01 kg·m² per joint,
/// MuJoCo Menagerie's value for the Unitree robots; URDF has none).
pub fn load(name: &str) -> Result<Model, CoreError> {
    let text = urdf(name).ok_or_else(|| CoreError::UnknownName {
        kind: "robot",
        name: name.to_string(),
    })?;
    let mut m = Model::from_urdf_str(text)?;
    m.set_armature_all(DEFAULT_ARMATURE)?;
    Ok(m)
}

/// Armature given to every joint of the embedded robots, kg·m².
pub const DEFAULT_ARMATURE: f64 = 0.01;

/// How the commands load URDF files (`--strict`, `--balance-inertia`, `--package-dir`): set
/// once by the `cojump` tool before a command runs; the default loads what Pinocchio loads.
static URDF_OPTIONS: RwLock<Option<UrdfOptions>> = RwLock::new(None);

/// Files whose warnings were printed already (configs are loaded more than once per run).
static WARNED: Mutex<Option<HashSet<PathBuf>>> = Mutex::new(None);

/// Sets the options every URDF file loaded by the commands gets.
pub fn set_urdf_options(options: UrdfOptions) {
    *URDF_OPTIONS.write().unwrap_or_else(|e| e.into_inner()) = Some(options);
}

/// The options set by [`set_urdf_options`], else the default.
pub fn urdf_options() -> UrdfOptions {
    URDF_OPTIONS
        .read()
        .unwrap_or_else(|e| e.into_inner())
        .clone()
        .unwrap_or_default()
}

/// Loads a URDF file with [`urdf_options`] and prints its warnings on stderr, once per file
/// and process.
pub fn load_file(path: &Path) -> Result<Model, CoreError> {
    let model = Model::from_urdf_file_with(path, &urdf_options())?;
    let mut warned = WARNED.lock().unwrap_or_else(|e| e.into_inner());
    if warned
        .get_or_insert_with(HashSet::new)
        .insert(path.to_path_buf())
    {
        print_warnings(path, &model);
    }
    Ok(model)
}

/// Prints a model's load warnings on stderr, one line each.
pub fn print_warnings(path: &Path, model: &Model) {
    for w in &model.warnings {
        crate::cli::write_stderr(format_args!("warning: {}: {w}", path.display()));
    }
}
