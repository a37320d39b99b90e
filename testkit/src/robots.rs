//! The project's robot files (`robots/*.urdf`) and a generator of minimal quadruped URDFs.

use cojump_core::backend::Scene;
use cojump_core::scenes::{cojump_stack, default_stance, standing};
use cojump_core::Model;

/// The project's robot files.
pub const ROBOTS: [&str; 4] = ["go1", "go2", "aliengo", "js01"];

/// Path of `robots/<name>.urdf` in the workspace.
pub fn robot_path(name: &str) -> String {
    format!("{}/../robots/{name}.urdf", env!("CARGO_MANIFEST_DIR"))
}

/// Loads `robots/<name>.urdf` with an armature of 0.01 on every joint (what the env and the
/// backends' tests simulate).
pub fn robot(name: &str) -> Model {
    let mut m = Model::from_urdf_file(robot_path(name)).expect("robot file");
    m.set_armature_all(0.01).unwrap();
    m
}

/// A minimal quadruped URDF: a 5 kg base and, per `(leg, x, y)` in the given order, a
/// hip–thigh–calf chain hanging from `(x, y, 0)`; `joint_name(leg, part)` names each joint
/// (`part` is `hip`, `thigh` or `calf`), so that leg maps can be tested against any naming.
pub fn quadruped(legs: &[(&str, f64, f64)], joint_name: impl Fn(&str, &str) -> String) -> String {
    let mut s = String::from(
        r#"<robot name="q"><link name="base"><inertial><mass value="5"/><inertia ixx="0.1" iyy="0.2" izz="0.2" ixy="0" ixz="0" iyz="0"/></inertial></link>"#,
    );
    for (leg, x, y) in legs {
        let mut parent = "base".to_string();
        for (k, part) in ["hip", "thigh", "calf"].iter().enumerate() {
            let link = format!("{leg}_{part}_link");
            let origin = if k == 0 {
                format!("{x} {y} 0")
            } else {
                "0 0 -0.2".to_string()
            };
            let axis = if k == 0 { "1 0 0" } else { "0 1 0" };
            s += &format!(
                r#"<link name="{link}"><inertial><origin xyz="0 0 -0.1"/><mass value="0.5"/><inertia ixx="0.001" iyy="0.001" izz="0.0005" ixy="0" ixz="0" iyz="0"/></inertial></link>
                <joint name="{}" type="revolute"><parent link="{parent}"/><child link="{link}"/><origin xyz="{origin}"/><axis xyz="{axis}"/><limit lower="-2" upper="2" effort="30" velocity="20"/></joint>"#,
                joint_name(leg, part)
            );
            parent = link;
        }
    }
    s + "</robot>"
}

/// The Co-jump stack of robot files `launcher` and `jumper` in their default stances, Robot J
/// `drop` metres above its resting height ([`cojump_stack`]).
pub fn stack(launcher: &str, jumper: &str, drop: f64) -> Scene {
    cojump_stack(
        robot(launcher),
        &default_stance(launcher),
        robot(jumper),
        &default_stance(jumper),
        drop,
    )
    .unwrap()
}

/// Robot file `name` standing in its default stance on the ground ([`standing`]).
pub fn standing_robot(name: &str) -> Scene {
    standing(robot(name), &default_stance(name)).unwrap()
}
