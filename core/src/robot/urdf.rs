//! URDF → [`Model`] (feature `urdf`, through `urdf-rs`).
//!
//! * The root link gets a free-flyer (Pinocchio's `JointModelFreeFlyer`), except a root link
//!   named `world`: the robot is then fixed to the world (its first joint, often a fixed one,
//!   is placed in the world frame), as in ROS and Gazebo.
//! * Links on fixed joints are merged into the parent body: mass, inertia, collision shapes;
//!   their link and joint frames stay addressable by name (e.g. `FL_foot`, `board`).
//! * Joints are visited depth first in file order, as Pinocchio does.
//! * Inertias are checked where the dynamics use them, on the merged bodies (see
//!   [`ModelBuilder::build`]); a link whose own inertia is physically impossible (triangle
//!   inequality, a negative principal moment, rotational inertia without mass) loads with a
//!   warning and is used as given, as Pinocchio does, unless [`UrdfOptions::strict`] refuses
//!   it or [`UrdfOptions::balance_inertia`] repairs it. Round-off is never a problem
//!   ([`INERTIA_TOLERANCE`](crate::model::INERTIA_TOLERANCE)).
//! * A `<mimic>` joint loads as an independent joint with a warning (Pinocchio's default);
//!   strict loading refuses it.
//! * A mesh collision whose file is found (`package://` paths are looked up, see
//!   [`UrdfOptions::package_dirs`]) and is STL or OBJ is replaced by its bounding box, with a
//!   warning; any other mesh is skipped with a warning. Dynamics never depend on them.
//! * `<visual>`, `<material>`, `<gazebo>`, `<transmission>` and other elements are ignored.
//! * A revolute joint without position limits (both 0), or any joint with effort or velocity
//!   limit 0 (urdf-rs cannot tell "absent" from 0), gets an infinite limit and a warning.
//!
//! Warnings go to [`Model::warnings`], each naming the link or joint, the problem and what
//! was done.

mod mesh;

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec;
use alloc::vec::Vec;

use crate::error::{CoreError, Result};
use crate::model::{
    balanced_inertia, check_inertia, FrameKind, InertiaIssue, JointKind, JointLimits, Model,
    ModelBuilder, RootKind, Shape,
};
use crate::spatial::{Inertia, Mat3, Se3, Vec3};

/// How a URDF is loaded. The default loads what Pinocchio loads, with warnings.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct UrdfOptions {
    /// Refuse, instead of warn about, every link inertia that is physically impossible (see
    /// [`InertiaIssue`]) and every `<mimic>` joint. Meshes and absent limits still only warn.
    pub strict: bool,
    /// Repair a link inertia that violates the triangle inequality (or has a negative principal
    /// moment) as MuJoCo's `balanceinertia` does: the three principal moments become their
    /// mean ([`balanced_inertia`]). The dynamics then differ from Pinocchio's for that file.
    /// Off by default; has no effect with `strict`.
    pub balance_inertia: bool,
    /// Folders searched for `package://PKG/...` mesh paths, before the URDF file's ancestors:
    /// each holds `PKG/`, or is itself the `PKG` folder.
    pub package_dirs: Vec<PathBuf>,
}

impl Model {
    /// Reads a URDF file with the default [`UrdfOptions`].
    pub fn from_urdf_file(path: impl AsRef<Path>) -> Result<Model> {
        Model::from_urdf_file_with(path, &UrdfOptions::default())
    }

    /// Reads a URDF file; relative and `package://` mesh paths are looked up from its folder.
    pub fn from_urdf_file_with(path: impl AsRef<Path>, options: &UrdfOptions) -> Result<Model> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| CoreError::Io {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        // Absolute, so that `package://` look-ups can climb above a relative path.
        let base = path
            .canonicalize()
            .ok()
            .and_then(|p| p.parent().map(Path::to_path_buf));
        parse(&text, options, base.as_deref().or(path.parent())).map_err(|e| match e {
            CoreError::Io { reason, .. } => CoreError::Io {
                path: path.display().to_string(),
                reason,
            },
            other => other,
        })
    }

    /// Parses a URDF document with the default [`UrdfOptions`].
    pub fn from_urdf_str(xml: &str) -> Result<Model> {
        Model::from_urdf_str_with(xml, &UrdfOptions::default())
    }

    /// Parses a URDF document; only `options.package_dirs` locate mesh files (there is no
    /// file folder to start from).
    pub fn from_urdf_str_with(xml: &str, options: &UrdfOptions) -> Result<Model> {
        parse(xml, options, None)
    }
}

fn parse(xml: &str, options: &UrdfOptions, base: Option<&Path>) -> Result<Model> {
    let malformed = |e: String| CoreError::Io {
        path: "<urdf>".to_string(),
        reason: format!("malformed URDF: {}", first_line(&e)),
    };
    let robot = urdf_rs::read_from_string(&without_appearance(xml).map_err(malformed)?)
        .map_err(|e| malformed(e.to_string()))?;
    build(&robot, options, base)
}

/// The document without `<visual>` and `<material>` elements: cojump ignores them, and
/// urdf-rs refuses some that other parsers accept (e.g. an empty `<texture/>`).
fn without_appearance(xml: &str) -> core::result::Result<String, String> {
    let mut root: xml::Element = xml.parse().map_err(|e: xml::BuilderError| e.to_string())?;
    root.children.retain(|c| !is_element(c, "material"));
    for c in root.children.iter_mut() {
        if let xml::Xml::ElementNode(link) = c {
            if link.name == "link" {
                link.children.retain(|c| !is_element(c, "visual"));
            }
        }
    }
    Ok(root.to_string())
}

fn is_element(node: &xml::Xml, name: &str) -> bool {
    matches!(node, xml::Xml::ElementNode(e) if e.name == name)
}

fn first_line(s: &str) -> &str {
    s.lines().next().unwrap_or(s)
}

fn pose(p: &urdf_rs::Pose) -> Se3 {
    Se3::from_xyz_rpy(p.xyz.0, p.rpy.0)
}

/// The inertia of `link` in its own frame, after the checks of [`UrdfOptions`]: an impossible
/// one is refused (strict), repaired (`balance_inertia`) or kept, with a warning either way.
fn link_inertia(
    b: &mut ModelBuilder,
    link: &urdf_rs::Link,
    merged_into: Option<&str>,
    body: usize,
    options: &UrdfOptions,
) -> Result<Inertia> {
    let i = &link.inertial;
    let x = pose(&i.origin);
    let t = &i.inertia;
    let local = Mat3::new(
        t.ixx, t.ixy, t.ixz, //
        t.ixy, t.iyy, t.iyz, //
        t.ixz, t.iyz, t.izz,
    );
    let inertia = Inertia::new(
        i.mass.value,
        x.translation,
        x.rotation * local * x.rotation.transpose(),
    );
    let el = format!("link \"{}\"", link.name);
    let Some(issue) = check_inertia(&el, &inertia)? else {
        return Ok(inertia);
    };
    if options.strict {
        return Err(CoreError::invalid(el, format!("{issue} (strict loading)")));
    }
    // Welded to a fixed world, a link never moves: its inertia plays no role.
    if body == 0 {
        b.warn(format!(
            "{el}: {issue}; ignored, the link is fixed to the world"
        ));
        return Ok(inertia);
    }
    let whose = match merged_into {
        Some(parent) => format!(" (merged into the body of link \"{parent}\")"),
        None => String::new(),
    };
    if options.balance_inertia && !matches!(issue, InertiaIssue::MasslessWithInertia) {
        if let Some(fixed) = balanced_inertia(&inertia) {
            b.warn(format!(
                "{el}: {issue}; balanced{whose}: the three principal moments set to their mean \
                 {:.3e} kg·m² (balance_inertia, as MuJoCo's balanceinertia)",
                fixed.inertia_com[(0, 0)]
            ));
            return Ok(fixed);
        }
    }
    let how = match issue {
        InertiaIssue::MasslessWithInertia => "its rotational inertia enters the dynamics",
        _ if options.balance_inertia => "balance_inertia cannot repair it",
        _ => "balance_inertia would set the principal moments to their mean",
    };
    b.warn(format!(
        "{el}: {issue}; used as given{whose}, as Pinocchio does ({how})"
    ));
    Ok(inertia)
}

/// Centre (in the collision frame) and half extents of a mesh file's bounding box, or why
/// there is none.
fn mesh_box(
    filename: &str,
    scale: Vec3,
    base: Option<&Path>,
    package_dirs: &[PathBuf],
) -> core::result::Result<(Vec3, Vec3), String> {
    let path = mesh::resolve(filename, base, package_dirs).ok_or("file not found")?;
    let (lo, hi) = mesh::bounds(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let (lo, hi) = (lo.component_mul(&scale), hi.component_mul(&scale));
    let half = (hi - lo).abs() * 0.5;
    if !half.iter().all(|&h| h.is_finite() && h > 0.0) {
        return Err(format!("{}: the mesh is flat", path.display()));
    }
    Ok(((hi + lo) * 0.5, half))
}

/// A link waiting to be visited: reached from `parent_joint`'s body through `via`.
struct Pending<'a> {
    link: &'a str,
    body: usize,
    x_body_parent: Se3,
    via: Option<&'a urdf_rs::Joint>,
}

fn build(robot: &urdf_rs::Robot, options: &UrdfOptions, base: Option<&Path>) -> Result<Model> {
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

    // ROS convention: a root link named `world` is the world itself.
    let root_kind = if root == "world" {
        RootKind::Fixed
    } else {
        RootKind::FreeFlyer
    };
    let mut b = ModelBuilder::new(&robot.name, root_kind, root, Inertia::ZERO);
    let mut visited: HashSet<&str> = HashSet::new();
    let mut stack = vec![Pending {
        link: root,
        body: b.root_joint(),
        x_body_parent: Se3::IDENTITY,
        via: None,
    }];
    // Link that defines each body's frame, for the warnings about links merged into it.
    let mut body_link: HashMap<usize, &str> = HashMap::new();
    body_link.insert(b.root_joint(), root);
    while let Some(p) = stack.pop() {
        if !visited.insert(p.link) {
            continue;
        }
        let link = links[p.link];
        let (body, x_body_link) = match p.via {
            None => (p.body, Se3::IDENTITY),
            Some(j) => attach(&mut b, j, p.body, &p.x_body_parent, options)?,
        };
        body_link.entry(body).or_insert(p.link);
        // Bodies made by `add_joint` (and the root) already carry their link frame.
        if matches!(p.via, Some(j) if j.joint_type == urdf_rs::JointType::Fixed) {
            b.add_frame(&link.name, body, x_body_link, FrameKind::Link);
        }
        let merged_into = (body_link[&body] != p.link).then(|| body_link[&body]);
        let inertia = link_inertia(&mut b, link, merged_into, body, options)?;
        b.merge_inertia_as_given(body, &link.name, &inertia.transformed(&x_body_link))?;
        for (k, c) in link.collision.iter().enumerate() {
            let name = c
                .name
                .clone()
                .unwrap_or_else(|| format!("{}/{k}", link.name));
            let mut placement = x_body_link.compose(&pose(&c.origin));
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
                urdf_rs::Geometry::Mesh { filename, scale } => {
                    let what = format!(
                        "collision \"{name}\" of link \"{}\" is a mesh ({filename})",
                        link.name
                    );
                    let scale = scale.map_or(Vec3::repeat(1.0), |s| Vec3::from(s.0));
                    match mesh_box(filename, scale, base, &options.package_dirs) {
                        Ok((centre, half_extents)) => {
                            b.warn(format!(
                                "{what}: replaced by its bounding box (half extents {:.4} × \
                                 {:.4} × {:.4} m), cojump collides primitive shapes only",
                                half_extents.x, half_extents.y, half_extents.z
                            ));
                            placement = placement.compose(&Se3::from_translation(centre));
                            Shape::Box { half_extents }
                        }
                        Err(why) => {
                            b.warn(format!(
                                "{what}: skipped ({why}), cojump collides primitive shapes only"
                            ));
                            continue;
                        }
                    }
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
    options: &UrdfOptions,
) -> Result<(usize, Se3)> {
    use urdf_rs::JointType as T;
    let el = format!("joint \"{}\"", j.name);
    if let Some(m) = &j.mimic {
        let what = format!(
            "mimics joint \"{}\" (multiplier {}, offset {})",
            m.joint,
            m.multiplier.unwrap_or(1.0),
            m.offset.unwrap_or(0.0)
        );
        if options.strict {
            return Err(CoreError::invalid(
                el,
                format!("{what}: cojump does not couple joints (strict loading)"),
            ));
        }
        if j.joint_type != T::Fixed {
            b.warn(format!(
                "{el}: {what}; loaded as an independent joint with its own dof, as Pinocchio \
                 does by default (cojump does not couple joints)"
            ));
        }
    }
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
