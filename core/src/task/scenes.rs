//! Standard scenes: a robot standing on the ground, the Co-jump stack (jumper on the
//! launcher's board), and the helpers that place a robot on a surface in a given joint pose.

use alloc::format;
use alloc::string::ToString;
use alloc::vec;
use alloc::vec::Vec;

use crate::backend::{RobotPair, Scene};
use crate::data::Data;
use crate::error::{CoreError, Result};
use crate::kinematics::forward_kinematics;
use crate::legs::LegMap;
use crate::model::{Model, Shape};

/// Default standing joint angles (canonical order FL, FR, RL, RR × hip, thigh, calf) of the
/// project's robots: legged_gym's Go1/Go2 stance, HIMLoco's Aliengo stance (also used for
/// the scaled Js01).
pub fn default_stance(robot: &str) -> [f64; 12] {
    match robot {
        "go1" | "go2" => [
            0.1, 0.8, -1.5, -0.1, 0.8, -1.5, 0.1, 1.0, -1.5, -0.1, 1.0, -1.5,
        ],
        _ => [
            0.0, 0.8, -1.5, 0.0, 0.8, -1.5, 0.0, 0.8, -1.5, 0.0, 0.8, -1.5,
        ],
    }
}

/// The folded "prone" pose (canonical order) the initialization curriculum blends towards:
/// hips neutral, thighs forward and calves folded near their limits, so the trunk rests flat on
/// the surface below (the paper's Robot J "resting flat on Robot L's back"). Inside every
/// project robot's joint limits (Go1's calf stops at −2.70 rad, Go2's at −2.72).
pub fn prone_stance() -> [f64; 12] {
    [
        0.0, 1.2, -2.6, 0.0, 1.2, -2.6, 0.0, 1.2, -2.6, 0.0, 1.2, -2.6,
    ]
}

/// PD gains `(Kp, Kd)` that hold each project robot in its stance *without a policy* (the
/// standard scenes, `cojump sim`, the physics tests). The jumpers use the paper's hardware
/// gains (Go2: 40 / 1.2; Go1 the same). The launchers carry the jumper and, with no policy
/// offsetting the sag, need more stiffness than the paper's Js01 200 / 5 (a 0.4 rad knee sag
/// under the stack) or HIMLoco's Aliengo 40 / 2; the damping stays within the explicit-PD
/// stability bound `Kd dt / I < 2` of the lightest link at dt = 5 ms.
pub fn hold_gains(robot: &str) -> (f64, f64) {
    match robot {
        "go1" | "go2" => (40.0, 1.2),
        "js01" => (600.0, 12.0),
        "aliengo" => (120.0, 3.0),
        _ => (40.0, 1.0),
    }
}

/// Lowest point of the robot's collision geometry in the world for configuration `q`.
pub fn lowest_point(model: &Model, data: &mut Data, q: &[f64]) -> Result<f64> {
    forward_kinematics(model, data, q)?;
    let mut low = f64::INFINITY;
    for g in &model.geometries {
        let x = data.x_world_joint[g.parent_joint].compose(&g.placement);
        let z = match g.shape {
            Shape::Sphere { radius } => x.translation.z - radius,
            Shape::Capsule { radius, length } => {
                let axis = x.rotation.column(2);
                x.translation.z - (0.5 * length * axis.z).abs() - radius
            }
            Shape::Box { half_extents } => {
                let r = &x.rotation;
                x.translation.z
                    - (0..3)
                        .map(|k| (r[(2, k)] * half_extents[k]).abs())
                        .sum::<f64>()
            }
            Shape::Cylinder { radius, length } => {
                let a = x.rotation.column(2);
                let radial = crate::math::sqrt((1.0 - a.z * a.z).max(0.0));
                x.translation.z - (0.5 * length * a.z).abs() - radius * radial
            }
        };
        low = low.min(z);
    }
    Ok(low)
}

/// A configuration with the given canonical joint angles, upright, its base above `(x, y)`
/// at the height that puts its lowest collision point at `surface_z`.
pub fn standing_configuration(
    model: &Model,
    joint_angles: &[f64; 12],
    x: f64,
    y: f64,
    surface_z: f64,
) -> Result<Vec<f64>> {
    let map = LegMap::new(model)?;
    let mut q = model.neutral();
    for s in 0..12 {
        q[map.idx_q[s]] = joint_angles[s];
    }
    let mut data = Data::new(model);
    let low = lowest_point(model, &mut data, &q)?;
    q[0] = x;
    q[1] = y;
    q[2] = surface_z - low;
    Ok(q)
}

/// Top surface height of the launcher's board for configuration `q` (the highest point of
/// the `board` link's box).
pub fn board_top(model: &Model, q: &[f64]) -> Result<f64> {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q)?;
    let g = model
        .geometries
        .iter()
        .find(|g| g.link == "board")
        .ok_or_else(|| CoreError::UnknownName {
            kind: "board geometry",
            name: "board".to_string(),
        })?;
    let x = data.x_world_joint[g.parent_joint].compose(&g.placement);
    match g.shape {
        Shape::Box { half_extents } => {
            let r = &x.rotation;
            Ok(x.translation.z
                + (0..3)
                    .map(|k| (r[(2, k)] * half_extents[k]).abs())
                    .sum::<f64>())
        }
        _ => Err(CoreError::invalid(
            format!("link \"{}\"", g.link),
            "the board must be a box",
        )),
    }
}

/// Index of the launcher in a Co-jump stack scene.
pub const LAUNCHER: usize = 0;
/// Index of the jumper in a Co-jump stack scene.
pub const JUMPER: usize = 1;

/// The Co-jump stack: the launcher standing on the ground in its stance, the jumper standing
/// on the board `drop_height` above it (0: touching). Jumper geometry collides with the
/// launcher's board and trunk; both collide with the ground.
pub fn cojump_stack(
    launcher: Model,
    launcher_stance: &[f64; 12],
    jumper: Model,
    jumper_stance: &[f64; 12],
    drop_height: f64,
) -> Result<Scene> {
    let ql = standing_configuration(&launcher, launcher_stance, 0.0, 0.0, 0.0)?;
    let top = board_top(&launcher, &ql)?;
    let qj = standing_configuration(&jumper, jumper_stance, ql[0], ql[1], top + drop_height)?;
    let root = launcher.bodies[1].name.clone();
    let mut scene = Scene::with_ground();
    scene.add_robot("launcher", launcher, ql);
    scene.add_robot("jumper", jumper, qj);
    scene.robot_pairs.push(RobotPair {
        a: JUMPER,
        b: LAUNCHER,
        b_links: vec!["board".to_string(), root],
    });
    Ok(scene)
}

/// One robot standing on the ground in `stance`.
pub fn standing(model: Model, stance: &[f64; 12]) -> Result<Scene> {
    let q = standing_configuration(&model, stance, 0.0, 0.0, 0.0)?;
    let mut scene = Scene::with_ground();
    let name = model.name.clone();
    scene.add_robot(&name, model, q);
    Ok(scene)
}
