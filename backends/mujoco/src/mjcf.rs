//! MJCF generation: one MuJoCo XML document from a [`Scene`] (its robots' [`Model`]s, the
//! static geometry, the robot pairs that collide), with no hand-written per-robot XML.
//!
//! Inputs ⇒ outputs: `Scene` + [`MjcfOptions`] ⇒ [`Mjcf`] (the XML text and the index maps
//! the backend needs to find its robots, geoms and contact pairs again after loading).
//!
//! What maps to what:
//! * each joint `i` of a robot is a `<body>` placed by `joints[i].placement` in its parent's
//!   body (so MuJoCo's body frame is the project's joint frame), carrying the joint (a
//!   `<freejoint>` for the root, `hinge` for revolute/continuous, `slide` for prismatic, with
//!   axis, range, armature, damping and `frictionloss` = URDF friction), an `<inertial>` with
//!   the body's mass, centre of mass and full inertia tensor (`fullinertia`), and its
//!   collision geoms (box, sphere, capsule, cylinder);
//! * every 1-dof joint gets a `<motor>` (gear 1, unlimited): the control is the joint torque
//!   computed by `cojump_core::actuator`, never a MuJoCo position servo;
//! * static geometry (ground plane, target platform, obstacles) sits in the world body;
//! * collisions are explicit `<contact><pair>`s (every geom has `contype = conaffinity = 0`):
//!   each robot geom against each static geom, and for each [`RobotPair`](cojump_core::backend::RobotPair) the `a` robot's
//!   geoms against the listed links of `b` — no self-collision, as in the native backend.
//!   Each pair's friction is the mean of its two sides' coefficients (the native backend's
//!   combine rule; MuJoCo's own default would take the maximum). MuJoCo has one coefficient
//!   per contact: the *static* one is used ([`pair_friction`]).
//!
//! Element names are index-based (`r{robot}_b{joint}`, `r{robot}_j{joint}`,
//! `r{robot}_g{geom}`, `r{robot}_a{joint}`, `s{static}`), so no user string needs escaping
//! except the model name.

use core::fmt::Write as _;
use std::string::String;
use std::vec::Vec;

use cojump_core::backend::{Friction, Scene, SceneRobot};
use cojump_core::contact::geometry::Collider;
use cojump_core::model::{JointKind, Model};
use cojump_core::spatial::{matrix_to_quaternion_xyzw, Mat3, Se3, Vec3};

/// Why a scene cannot be written as MJCF.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MjcfError {
    /// The scene has a feature MuJoCo's model cannot express, or is inconsistent.
    #[error("scene: {0}")]
    Scene(String),
}

/// MuJoCo's integrator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Integrator {
    /// Semi-implicit Euler.
    Euler,
    /// Implicit in joint damping and actuator velocity terms, without the Coriolis
    /// derivatives (the default: stable with damping, cheap).
    #[default]
    ImplicitFast,
    /// Fourth-order Runge–Kutta.
    Rk4,
}

impl Integrator {
    /// The MJCF attribute value.
    pub fn mjcf_name(self) -> &'static str {
        match self {
            Integrator::Euler => "Euler",
            Integrator::ImplicitFast => "implicitfast",
            Integrator::Rk4 => "RK4",
        }
    }
}

/// Global options of the generated model.
#[derive(Clone, Debug, PartialEq)]
pub struct MjcfOptions {
    /// MuJoCo timestep, s (the backend sets it again from each `step(dt)`).
    pub timestep: f64,
    /// Integrator.
    pub integrator: Integrator,
    /// Elliptic friction cones (the exact Coulomb cone, like the native solver) instead of
    /// MuJoCo's default pyramidal approximation.
    pub elliptic_cones: bool,
    /// Disables every constraint (contacts, joint limits): for comparing unconstrained
    /// dynamics.
    pub disable_constraints: bool,
    /// Contact `solref` (time constant s, damping ratio); `None` keeps MuJoCo's (0.02, 1).
    pub solref: Option<[f64; 2]>,
    /// Contact `solimp` (5 values); `None` keeps MuJoCo's default (0.9, 0.95, 0.001, 0.5, 2).
    /// The default here, (0.99, 0.999, 0.001, 0.5, 2), makes contacts nearly hard: with
    /// MuJoCo's own, a standing Go1's feet sink 1.2 mm and slide apart by ~2 cm over 7 s.
    pub solimp: Option<[f64; 5]>,
    /// Ratio of frictional to normal constraint impedance (MuJoCo's `impratio`, default here
    /// 10, MuJoCo's 1): above 1, friction is harder than the normal direction, which removes
    /// most of the slow creep of soft contacts under a static load.
    pub impratio: f64,
    /// Iterations of MuJoCo's no-slip post-solver (0: off).
    pub noslip_iterations: usize,
    /// Constraint-solver iterations.
    pub iterations: usize,
    /// Constraint-solver tolerance.
    pub tolerance: f64,
}

impl Default for MjcfOptions {
    fn default() -> Self {
        MjcfOptions {
            timestep: cojump_core::backend::DEFAULT_DT,
            integrator: Integrator::ImplicitFast,
            elliptic_cones: true,
            disable_constraints: false,
            solref: None,
            solimp: Some([0.99, 0.999, 0.001, 0.5, 2.0]),
            impratio: 10.0,
            noslip_iterations: 0,
            iterations: 100,
            tolerance: 1e-10,
        }
    }
}

/// One side of a contact pair.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GeomRef {
    /// A static geometry of the scene (index into `scene.statics`).
    Static(usize),
    /// Robot (index) and its geometry (index into `model.geometries`).
    Robot(usize, usize),
}

/// One `<pair>` of the generated model, in declaration order (MuJoCo's pair id).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PairInfo {
    /// `geom1` of the pair.
    pub geom1: GeomRef,
    /// `geom2` of the pair (always a robot geometry).
    pub geom2: GeomRef,
}

/// A generated model: the XML and the names it gave to everything.
#[derive(Clone, Debug, PartialEq)]
pub struct Mjcf {
    /// The MJCF document.
    pub xml: String,
    /// The contact pairs in declaration order.
    pub pairs: Vec<PairInfo>,
    /// Number of `<body>` elements (not counting the world).
    pub bodies: usize,
    /// Number of geoms (robots and statics).
    pub geoms: usize,
    /// Number of motors.
    pub actuators: usize,
}

/// MJCF name of robot `r`'s body of joint `j`.
pub fn body_name(r: usize, j: usize) -> String {
    format!("r{r}_b{j}")
}

/// MJCF name of robot `r`'s joint `j`.
pub fn joint_name(r: usize, j: usize) -> String {
    format!("r{r}_j{j}")
}

/// MJCF name of robot `r`'s motor on joint `j`.
pub fn actuator_name(r: usize, j: usize) -> String {
    format!("r{r}_a{j}")
}

/// MJCF name of a geometry.
pub fn geom_name(g: GeomRef) -> String {
    match g {
        GeomRef::Static(s) => format!("s{s}"),
        GeomRef::Robot(r, i) => format!("r{r}_g{i}"),
    }
}

/// The friction coefficient MuJoCo uses for a contact between surfaces `a` and `b`: the mean
/// of their static coefficients.
pub fn pair_friction(a: &Friction, b: &Friction) -> f64 {
    0.5 * (a.static_mu + b.static_mu)
}

/// Writes `x` so that it parses back to the same `f64` (Rust's shortest round-trip form).
fn num(out: &mut String, x: f64) {
    // `{}` of an f64 is the shortest string that parses back exactly; MuJoCo's parser (strtod)
    // reads it exactly too. -0 prints as "-0", which strtod accepts.
    let _ = write!(out, "{x}");
}

fn nums(out: &mut String, xs: &[f64]) {
    for (i, &x) in xs.iter().enumerate() {
        if i > 0 {
            out.push(' ');
        }
        num(out, x);
    }
}

fn attr(out: &mut String, name: &str, xs: &[f64]) {
    let _ = write!(out, " {name}=\"");
    nums(out, xs);
    out.push('"');
}

/// `pos` and `quat` (w x y z) attributes of a placement (identity parts omitted).
fn placement_attrs(out: &mut String, x: &Se3) {
    let t = x.translation;
    if t != Vec3::zeros() {
        attr(out, "pos", &[t.x, t.y, t.z]);
    }
    if x.rotation != Mat3::identity() {
        let [qx, qy, qz, qw] = matrix_to_quaternion_xyzw(&x.rotation);
        attr(out, "quat", &[qw, qx, qy, qz]);
    }
}

/// Escapes text for an XML attribute value.
fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c if (c as u32) < 0x20 => o.push(' '),
            c => o.push(c),
        }
    }
    o
}

/// `type` and `size` attributes of a collider; errors on a non-finite or non-positive size.
fn shape_attrs(out: &mut String, c: &Collider, what: &str) -> Result<(), MjcfError> {
    let positive = |x: f64| x.is_finite() && x > 0.0;
    let bad = || MjcfError::Scene(format!("{what}: sizes must be finite and positive"));
    match *c {
        Collider::Plane => {
            out.push_str(" type=\"plane\" size=\"0 0 1\"");
        }
        Collider::Sphere { radius } => {
            if !positive(radius) {
                return Err(bad());
            }
            out.push_str(" type=\"sphere\"");
            attr(out, "size", &[radius]);
        }
        Collider::Capsule {
            radius,
            half_length,
        } => {
            if !(positive(radius) && half_length.is_finite() && half_length >= 0.0) {
                return Err(bad());
            }
            if half_length == 0.0 {
                // A capsule without a segment is a sphere (MuJoCo rejects zero half-lengths).
                out.push_str(" type=\"sphere\"");
                attr(out, "size", &[radius]);
            } else {
                out.push_str(" type=\"capsule\"");
                attr(out, "size", &[radius, half_length]);
            }
        }
        Collider::Cylinder {
            radius,
            half_length,
        } => {
            if !positive(radius) || !positive(half_length) {
                return Err(bad());
            }
            out.push_str(" type=\"cylinder\"");
            attr(out, "size", &[radius, half_length]);
        }
        Collider::Box { half_extents } => {
            if !half_extents.iter().all(|&x| positive(x)) {
                return Err(bad());
            }
            out.push_str(" type=\"box\"");
            attr(out, "size", half_extents.as_slice());
        }
    }
    Ok(())
}

fn indent(out: &mut String, depth: usize) {
    for _ in 0..depth {
        out.push_str("  ");
    }
}

/// Children of each joint, in index order.
fn children(model: &Model) -> Vec<Vec<usize>> {
    let mut c = vec![Vec::new(); model.njoints()];
    for i in 1..model.njoints() {
        c[model.joints[i].parent].push(i);
    }
    c
}

/// Writes robot `r`'s body of joint `j` and, recursively, its subtree.
fn write_body(
    out: &mut String,
    opts: &MjcfOptions,
    r: usize,
    robot: &SceneRobot,
    kids: &[Vec<usize>],
    j: usize,
    depth: usize,
    count: &mut usize,
) -> Result<(), MjcfError> {
    let m = &robot.model;
    let joint = &m.joints[j];
    let body = &m.bodies[j];
    *count += 1;
    indent(out, depth);
    let _ = write!(out, "<body name=\"{}\"", body_name(r, j));
    if joint.kind == JointKind::FreeFlyer {
        // The free joint's qpos0 is the body's placement: the scene's initial base pose.
        let q = &robot.q;
        let x = Se3::from_quaternion_xyzw([q[3], q[4], q[5], q[6]], Vec3::new(q[0], q[1], q[2]));
        placement_attrs(out, &x);
    } else {
        placement_attrs(out, &joint.placement);
    }
    out.push_str(">\n");
    indent(out, depth + 1);
    match joint.kind {
        JointKind::FreeFlyer => {
            let _ = writeln!(out, "<freejoint name=\"{}\"/>", joint_name(r, j));
        }
        JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic => {
            let ty = if joint.kind == JointKind::Prismatic {
                "slide"
            } else {
                "hinge"
            };
            let _ = write!(out, "<joint name=\"{}\" type=\"{ty}\"", joint_name(r, j));
            attr(out, "axis", joint.axis.as_slice());
            let l = &joint.limits;
            if joint.kind != JointKind::Continuous && l.lower.is_finite() && l.upper.is_finite() {
                out.push_str(" limited=\"true\"");
                attr(out, "range", &[l.lower, l.upper]);
                // Limits as hard as the contacts (the native backend's are hard rows).
                if let Some(si) = opts.solimp {
                    attr(out, "solimplimit", &si);
                }
                if let Some(sr) = opts.solref {
                    attr(out, "solreflimit", &sr);
                }
            } else {
                out.push_str(" limited=\"false\"");
            }
            attr(out, "armature", &[joint.armature]);
            attr(out, "damping", &[joint.damping]);
            if joint.friction > 0.0 {
                attr(out, "frictionloss", &[joint.friction]);
            }
            out.push_str("/>\n");
        }
        JointKind::Universe => {
            return Err(MjcfError::Scene(format!(
                "robot \"{}\": the universe cannot be a body",
                robot.name
            )))
        }
    }
    let inertia = &body.inertia;
    if inertia.mass > 0.0 {
        indent(out, depth + 1);
        out.push_str("<inertial");
        attr(out, "pos", inertia.com.as_slice());
        attr(out, "mass", &[inertia.mass]);
        let i = &inertia.inertia_com;
        attr(
            out,
            "fullinertia",
            &[
                i[(0, 0)],
                i[(1, 1)],
                i[(2, 2)],
                i[(0, 1)],
                i[(0, 2)],
                i[(1, 2)],
            ],
        );
        out.push_str("/>\n");
    }
    for (gi, g) in m.geometries.iter().enumerate() {
        if g.parent_joint != j {
            continue;
        }
        indent(out, depth + 1);
        let _ = write!(out, "<geom name=\"{}\"", geom_name(GeomRef::Robot(r, gi)));
        shape_attrs(
            out,
            &Collider::from(&g.shape),
            &format!(
                "robot \"{}\": collision \"{}\" of link \"{}\"",
                robot.name, g.name, g.link
            ),
        )?;
        placement_attrs(out, &g.placement);
        out.push_str(" contype=\"0\" conaffinity=\"0\"/>\n");
    }
    for &c in &kids[j] {
        write_body(out, opts, r, robot, kids, c, depth + 1, count)?;
    }
    indent(out, depth);
    out.push_str("</body>\n");
    Ok(())
}

/// Checks what MuJoCo needs of a robot that the core's own validation does not.
fn check_robot(robot: &SceneRobot) -> Result<(), MjcfError> {
    let m = &robot.model;
    if !m.is_floating() {
        return Err(MjcfError::Scene(format!(
            "robot \"{}\": needs a floating base",
            robot.name
        )));
    }
    if robot.q.len() != m.nq || robot.q.iter().any(|x| !x.is_finite()) {
        return Err(MjcfError::Scene(format!(
            "robot \"{}\": initial q must have {} finite entries",
            robot.name, m.nq
        )));
    }
    if m.geometries.iter().any(|g| g.parent_joint == 0) {
        return Err(MjcfError::Scene(format!(
            "robot \"{}\": a collision shape on the world body is not supported",
            robot.name
        )));
    }
    for j in m.joints.iter().skip(2) {
        if !matches!(
            j.kind,
            JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic
        ) {
            return Err(MjcfError::Scene(format!(
                "robot \"{}\": joint \"{}\" of kind {} is not supported",
                robot.name,
                j.name,
                j.kind.name()
            )));
        }
        for (what, x) in [
            ("armature", j.armature),
            ("damping", j.damping),
            ("friction", j.friction),
        ] {
            if !(x.is_finite() && x >= 0.0) {
                return Err(MjcfError::Scene(format!(
                    "robot \"{}\": joint \"{}\": {what} must be finite and ≥ 0, got {x}",
                    robot.name, j.name
                )));
            }
        }
    }
    Ok(())
}

/// The contact pairs of a scene, in the order [`generate`] declares them.
pub fn contact_pairs(scene: &Scene) -> Result<Vec<PairInfo>, MjcfError> {
    let mut pairs = Vec::new();
    for (r, robot) in scene.robots.iter().enumerate() {
        for g in 0..robot.model.geometries.len() {
            for s in 0..scene.statics.len() {
                pairs.push(PairInfo {
                    geom1: GeomRef::Static(s),
                    geom2: GeomRef::Robot(r, g),
                });
            }
        }
    }
    for p in &scene.robot_pairs {
        p.check(scene.robots.len()).map_err(MjcfError::Scene)?;
        let b = &scene.robots[p.b].model;
        let b_geoms: Vec<usize> = (0..b.geometries.len())
            .filter(|&i| p.b_links.is_empty() || p.b_links.contains(&b.geometries[i].link))
            .collect();
        if b_geoms.is_empty() {
            return Err(MjcfError::Scene(format!(
                "robot \"{}\" has no collision shape on links {:?}",
                scene.robots[p.b].name, p.b_links
            )));
        }
        for ga in 0..scene.robots[p.a].model.geometries.len() {
            for &gb in &b_geoms {
                pairs.push(PairInfo {
                    geom1: GeomRef::Robot(p.b, gb),
                    geom2: GeomRef::Robot(p.a, ga),
                });
            }
        }
    }
    Ok(pairs)
}

/// Friction of one side of a pair at the scene's initial parameters.
pub fn side_friction(scene: &Scene, g: GeomRef) -> Friction {
    match g {
        GeomRef::Static(s) => scene.statics[s].friction,
        GeomRef::Robot(r, _) => scene.robots[r].params.friction,
    }
}

/// Writes the MJCF document of `scene`.
pub fn generate(scene: &Scene, opts: &MjcfOptions) -> Result<Mjcf, MjcfError> {
    if !(opts.timestep.is_finite() && opts.timestep > 0.0) {
        return Err(MjcfError::Scene(format!(
            "timestep must be positive, got {}",
            opts.timestep
        )));
    }
    if !scene.gravity.iter().all(|x| x.is_finite()) {
        return Err(MjcfError::Scene("gravity is not finite".into()));
    }
    for robot in &scene.robots {
        check_robot(robot)?;
    }
    let pairs = contact_pairs(scene)?;
    let mut out = String::with_capacity(16 * 1024);
    let name = scene
        .robots
        .iter()
        .map(|r| r.model.name.as_str())
        .collect::<Vec<_>>()
        .join("+");
    let _ = writeln!(
        out,
        "<mujoco model=\"cojump {}\">",
        escape(if name.is_empty() { "empty" } else { &name })
    );
    out.push_str(
        "  <compiler angle=\"radian\" inertiafromgeom=\"false\" autolimits=\"true\" \
         balanceinertia=\"false\" boundmass=\"0\" boundinertia=\"0\"/>\n",
    );
    out.push_str("  <option");
    attr(&mut out, "timestep", &[opts.timestep]);
    let _ = write!(out, " integrator=\"{}\"", opts.integrator.mjcf_name());
    out.push_str(if opts.elliptic_cones {
        " cone=\"elliptic\""
    } else {
        " cone=\"pyramidal\""
    });
    attr(&mut out, "gravity", scene.gravity.as_slice());
    let _ = write!(out, " iterations=\"{}\"", opts.iterations.max(1));
    attr(&mut out, "tolerance", &[opts.tolerance]);
    if !(opts.impratio.is_finite() && opts.impratio > 0.0) {
        return Err(MjcfError::Scene(format!(
            "impratio must be positive, got {}",
            opts.impratio
        )));
    }
    attr(&mut out, "impratio", &[opts.impratio]);
    if opts.noslip_iterations > 0 {
        let _ = write!(out, " noslip_iterations=\"{}\"", opts.noslip_iterations);
    }
    if opts.disable_constraints {
        out.push_str(">\n    <flag constraint=\"disable\"/>\n  </option>\n");
    } else {
        out.push_str("/>\n");
    }
    out.push_str("  <worldbody>\n");
    for (s, st) in scene.statics.iter().enumerate() {
        out.push_str("    <geom");
        let _ = write!(out, " name=\"{}\"", geom_name(GeomRef::Static(s)));
        shape_attrs(
            &mut out,
            &st.collider,
            &format!("static geometry \"{}\"", st.name),
        )?;
        if !st.placement.is_finite() {
            return Err(MjcfError::Scene(format!(
                "static geometry \"{}\": placement is not finite",
                st.name
            )));
        }
        placement_attrs(&mut out, &st.placement);
        out.push_str(" contype=\"0\" conaffinity=\"0\"/>\n");
    }
    let mut bodies = 0;
    for (r, robot) in scene.robots.iter().enumerate() {
        let kids = children(&robot.model);
        write_body(&mut out, opts, r, robot, &kids, 1, 2, &mut bodies)?;
    }
    out.push_str("  </worldbody>\n");
    if !pairs.is_empty() {
        out.push_str("  <contact>\n");
        for p in &pairs {
            let mu = pair_friction(
                &side_friction(scene, p.geom1),
                &side_friction(scene, p.geom2),
            );
            if !(mu.is_finite() && mu >= 0.0) {
                return Err(MjcfError::Scene(format!(
                    "friction must be finite and ≥ 0, got {mu}"
                )));
            }
            let _ = write!(
                out,
                "    <pair geom1=\"{}\" geom2=\"{}\" condim=\"3\"",
                geom_name(p.geom1),
                geom_name(p.geom2)
            );
            attr(&mut out, "friction", &[mu, mu, 0.005, 0.0001, 0.0001]);
            if let Some(s) = opts.solref {
                attr(&mut out, "solref", &s);
            }
            if let Some(s) = opts.solimp {
                attr(&mut out, "solimp", &s);
            }
            out.push_str("/>\n");
        }
        out.push_str("  </contact>\n");
    }
    let mut actuators = 0;
    let any_joint = scene.robots.iter().any(|r| r.model.njoints() > 2);
    if any_joint {
        out.push_str("  <actuator>\n");
        for (r, robot) in scene.robots.iter().enumerate() {
            for j in robot.model.first_joint_index()..robot.model.njoints() {
                let _ = writeln!(
                    out,
                    "    <motor name=\"{}\" joint=\"{}\" gear=\"1\"/>",
                    actuator_name(r, j),
                    joint_name(r, j)
                );
                actuators += 1;
            }
        }
        out.push_str("  </actuator>\n");
    }
    out.push_str("</mujoco>\n");
    let geoms = scene.statics.len()
        + scene
            .robots
            .iter()
            .map(|r| r.model.geometries.len())
            .sum::<usize>();
    Ok(Mjcf {
        xml: out,
        pairs,
        bodies,
        geoms,
        actuators,
    })
}
