//! The project's robot files, embedded so that the binary works from any directory.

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
