//! URDF → [`Model`] (feature `urdf`, through `urdf-rs`).
//!
//! * The root link gets a free-flyer (Pinocchio's `JointModelFreeFlyer`).
//! * Links on fixed joints are merged into the parent body: mass, inertia, collision shapes;
//!   their link and joint frames stay addressable by name (e.g. `FL_foot`, `board`).
//! * Joints are visited depth first in file order, as Pinocchio does.
//! * Mesh collisions cannot be sized without reading the mesh file: they are skipped with a
//!   warning in [`Model::warnings`]; dynamics never depends on them.
//! * `<gazebo>`, `<transmission>`, `<visual>`, `<material>` and other elements are ignored.
//! * A revolute joint without position limits (both 0), or any joint with effort or velocity
//!   limit 0 (urdf-rs cannot tell "absent" from 0), gets an infinite limit and a warning.

use std::collections::{HashMap, HashSet};
use std::path::Path;

use alloc::format;
use alloc::string::ToString;
use alloc::vec;
use alloc::vec::Vec;

use crate::error::{CoreError, Result};
use crate::model::{FrameKind, JointKind, JointLimits, Model, ModelBuilder, RootKind, Shape};
use crate::spatial::{Inertia, Mat3, Se3, Vec3};

impl Model {
    /// Reads a URDF file.
    pub fn from_urdf_file(path: impl AsRef<Path>) -> Result<Model> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| CoreError::Io {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        Model::from_urdf_str(&text).map_err(|e| match e {
            CoreError::Io { reason, .. } => CoreError::Io {
                path: path.display().to_string(),
                reason,
            },
            other => other,
        })
    }

    /// Parses a URDF document.
    pub fn from_urdf_str(xml: &str) -> Result<Model> {
        let robot = urdf_rs::read_from_string(xml).map_err(|e| CoreError::Io {
            path: "<urdf>".to_string(),
            reason: format!("malformed URDF: {}", first_line(&e.to_string())),
        })?;
        build(&robot)
    }
}

fn first_line(s: &str) -> &str {
    s.lines().next().unwrap_or(s)
}

fn pose(p: &urdf_rs::Pose) -> Se3 {
    Se3::from_xyz_rpy(p.xyz.0, p.rpy.0)
}

fn link_inertia(link: &urdf_rs::Link) -> Inertia {
    let i = &link.inertial;
    let x = pose(&i.origin);
    let t = &i.inertia;
    let local = Mat3::new(
        t.ixx, t.ixy, t.ixz, //
        t.ixy, t.iyy, t.iyz, //
        t.ixz, t.iyz, t.izz,
    );
    Inertia::new(
        i.mass.value,
        x.translation,
        x.rotation * local * x.rotation.transpose(),
    )
}

/// A link waiting to be visited: reached from `parent_joint`'s body through `via`.
struct Pending<'a> {
    link: &'a str,
    body: usize,
    x_body_parent: Se3,
    via: Option<&'a urdf_rs::Joint>,
}

fn build(robot: &urdf_rs::Robot) -> Result<Model> {
    let mut links: HashMap<&str, &urdf_rs::Link> = HashMap::new();
    for l in &robot.links {
        if links.insert(l.name.as_str(), l).is_some() {
            return Err(CoreError::invalid(
                format!("link \"{}\"", l.name),
                "defined twice",
            ));
        }
    }
    if links.is_empty() {
        return Err(CoreError::invalid("robot", "has no <link>"));
    }
    let mut children: HashMap<&str, Vec<&urdf_rs::Joint>> = HashMap::new();
    let mut parent_of: HashMap<&str, &str> = HashMap::new();
    let mut joint_names: HashMap<&str, ()> = HashMap::new();
    for j in &robot.joints {
        let el = format!("joint \"{}\"", j.name);
        if joint_names.insert(j.name.as_str(), ()).is_some() {
            return Err(CoreError::invalid(el, "defined twice"));
        }
        for end in [&j.parent.link, &j.child.link] {
            if !links.contains_key(end.as_str()) {
                return Err(CoreError::invalid(
                    el,
                    format!("refers to unknown link \"{end}\""),
                ));
            }
        }
        if let Some(prev) = parent_of.insert(j.child.link.as_str(), j.name.as_str()) {
            return Err(CoreError::invalid(
                el,
                format!(
                    "link \"{}\" is already the child of joint \"{prev}\" (a link has one parent)",
                    j.child.link
                ),
            ));
        }
        children.entry(j.parent.link.as_str()).or_default().push(j);
    }
    let roots: Vec<&str> = robot
        .links
        .iter()
        .map(|l| l.name.as_str())
        .filter(|n| !parent_of.contains_key(n))
        .collect();
    let root = match roots.as_slice() {
        [r] => *r,
        [] => {
            return Err(CoreError::invalid(
                "robot",
                "no root link: the joints form a cycle",
            ))
        }
        many => {
            return Err(CoreError::invalid(
                "robot",
                format!(
                    "several root links ({}): the tree is not connected",
                    many.join(", ")
                ),
            ))
        }
    };

    let mut b = ModelBuilder::new(&robot.name, RootKind::FreeFlyer, root, Inertia::ZERO);
    let mut visited: HashSet<&str> = HashSet::new();
    let mut stack = vec![Pending {
        link: root,
        body: b.root_joint(),
        x_body_parent: Se3::IDENTITY,
        via: None,
    }];
    while let Some(p) = stack.pop() {
        if !visited.insert(p.link) {
            continue;
        }
        let link = links[p.link];
        let (body, x_body_link) = match p.via {
            None => (p.body, Se3::IDENTITY),
            Some(j) => attach(&mut b, j, p.body, &p.x_body_parent)?,
        };
        // Bodies made by `add_joint` (and the root) already carry their link frame.
        if matches!(p.via, Some(j) if j.joint_type == urdf_rs::JointType::Fixed) {
            b.add_frame(&link.name, body, x_body_link, FrameKind::Link);
        }
        let inertia = link_inertia(link);
        crate::model::validate_inertia(&format!("link \"{}\"", link.name), &inertia)?;
        b.merge_inertia(body, &link.name, &inertia.transformed(&x_body_link))?;
        for (k, c) in link.collision.iter().enumerate() {
            let name = c
                .name
                .clone()
                .unwrap_or_else(|| format!("{}/{k}", link.name));
            let placement = x_body_link.compose(&pose(&c.origin));
            let shape = match &c.geometry {
                urdf_rs::Geometry::Box { size } => Shape::Box {
                    half_extents: Vec3::from(size.0) * 0.5,
                },
                urdf_rs::Geometry::Sphere { radius } => Shape::Sphere { radius: *radius },
                urdf_rs::Geometry::Cylinder { radius, length } => Shape::Cylinder {
                    radius: *radius,
                    length: *length,
                },
                urdf_rs::Geometry::Capsule { radius, length } => Shape::Capsule {
                    radius: *radius,
                    length: *length,
                },
                urdf_rs::Geometry::Mesh { filename, .. } => {
                    b.warn(format!(
                        "collision \"{name}\" of link \"{}\" is a mesh ({filename}): skipped, \
                         cojump collides primitive shapes only",
                        link.name
                    ));
                    continue;
                }
            };
            b.add_geometry(&name, &link.name, body, placement, shape)?;
        }
        if let Some(kids) = children.get(link.name.as_str()) {
            // Reverse so that the first child in the file is visited first.
            for j in kids.iter().rev() {
                stack.push(Pending {
                    link: j.child.link.as_str(),
                    body,
                    x_body_parent: x_body_link.compose(&pose(&j.origin)),
                    via: Some(j),
                });
            }
        }
    }
    if visited.len() != robot.links.len() {
        let lost = robot
            .joints
            .iter()
            .find(|j| !visited.contains(j.child.link.as_str()))
            .map(|j| j.name.as_str())
            .unwrap_or("?");
        return Err(CoreError::invalid(
            format!("joint \"{lost}\""),
            format!("is part of a cycle not connected to the root link \"{root}\""),
        ));
    }
    b.build()
}

/// Creates the joint `j` (or records a fixed one) under `body`; returns the body that carries
/// the child link and the link's placement in that body's frame.
fn attach(
    b: &mut ModelBuilder,
    j: &urdf_rs::Joint,
    body: usize,
    x_body_joint: &Se3,
) -> Result<(usize, Se3)> {
    use urdf_rs::JointType as T;
    let el = format!("joint \"{}\"", j.name);
    let kind = match j.joint_type {
        T::Fixed => {
            b.add_frame(&j.name, body, *x_body_joint, FrameKind::FixedJoint);
            return Ok((body, *x_body_joint));
        }
        T::Revolute => JointKind::Revolute,
        T::Continuous => JointKind::Continuous,
        T::Prismatic => JointKind::Prismatic,
        T::Floating | T::Planar | T::Spherical => {
            return Err(CoreError::invalid(
                el,
                format!(
                    "joint type {:?} is not supported (only the root floats)",
                    j.joint_type
                )
                .to_lowercase(),
            ))
        }
    };
    let l = &j.limit;
    let mut limits = JointLimits {
        lower: l.lower,
        upper: l.upper,
        velocity: l.velocity,
        effort: l.effort,
    };
    if kind == JointKind::Continuous || (l.lower == 0.0 && l.upper == 0.0) {
        if kind == JointKind::Revolute {
            b.warn(format!(
                "{el}: revolute without position limits, treated as unlimited"
            ));
        }
        limits.lower = f64::NEG_INFINITY;
        limits.upper = f64::INFINITY;
    }
    if l.effort == 0.0 {
        b.warn(format!(
            "{el}: effort limit 0 or absent, treated as unlimited"
        ));
        limits.effort = f64::INFINITY;
    }
    if l.velocity == 0.0 {
        b.warn(format!(
            "{el}: velocity limit 0 or absent, treated as unlimited"
        ));
        limits.velocity = f64::INFINITY;
    }
    let id = b.add_joint(
        body,
        &j.name,
        kind,
        *x_body_joint,
        Vec3::from(j.axis.xyz.0),
        limits,
        &j.child.link,
        Inertia::ZERO,
    )?;
    if let Some(d) = &j.dynamics {
        b.set_dynamics(id, d.damping, d.friction)?;
    }
    Ok((id, Se3::IDENTITY))
}
