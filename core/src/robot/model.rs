//! The immutable robot description: a kinematic tree of joints, one rigid body per joint,
//! frames and collision geometry. Index 0 is the universe (Pinocchio's convention), so every
//! joint has a parent index and `parent < child` holds for all joints (checked at build).

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec;
use alloc::vec::Vec;

use crate::error::{CoreError, Result};
pub use crate::spatial::RotationKind;
use crate::spatial::{Inertia, Mat3, Se3, SpatialInertia, Vec3};

/// Standard gravity, m/s².
pub const STANDARD_GRAVITY: f64 = 9.81;

/// Marker for "no parent dof" in [`Model::dof_parent`].
pub const NO_DOF: usize = usize::MAX;

/// The kind of a joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// The world (index 0): no dofs.
    Universe,
    /// A 6-dof floating base (root only): `q = [p (3), quat x y z w (4)]`,
    /// `v = [linear (3), angular (3)]` in the base frame.
    FreeFlyer,
    /// Rotation about `axis` within `[lower, upper]`.
    Revolute,
    /// Rotation about `axis` without position limits (one angle in `q`).
    Continuous,
    /// Translation along `axis`.
    Prismatic,
}

impl JointKind {
    /// `(nq, nv)` of this kind.
    pub fn dims(self) -> (usize, usize) {
        match self {
            JointKind::Universe => (0, 0),
            JointKind::FreeFlyer => (7, 6),
            JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic => (1, 1),
        }
    }

    /// Short lowercase name.
    pub fn name(self) -> &'static str {
        match self {
            JointKind::Universe => "universe",
            JointKind::FreeFlyer => "free-flyer",
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
            JointKind::Prismatic => "prismatic",
        }
    }
}

/// Position, velocity and effort limits of a 1-dof joint (SI units; infinite when absent).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// Lower position limit (rad or m).
    pub lower: f64,
    /// Upper position limit (rad or m).
    pub upper: f64,
    /// Velocity limit (rad/s or m/s).
    pub velocity: f64,
    /// Effort limit (N·m or N).
    pub effort: f64,
}

impl Default for JointLimits {
    fn default() -> Self {
        Self {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            velocity: f64::INFINITY,
            effort: f64::INFINITY,
        }
    }
}

/// One joint of the tree and the constants the algorithms need.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Name (URDF joint name; `"root_joint"` for the floating base, `"universe"` for index 0).
    pub name: String,
    /// Kind.
    pub kind: JointKind,
    /// Parent joint index (0 = universe; the universe is its own parent).
    pub parent: usize,
    /// `x_parent_joint` at zero joint position: this joint's frame in its parent joint's frame.
    pub placement: Se3,
    /// Unit axis in the joint frame (1-dof joints; zero otherwise).
    pub axis: Vec3,
    /// First index in `q`.
    pub idx_q: usize,
    /// First index in `v`.
    pub idx_v: usize,
    /// Position and effort limits.
    pub limits: JointLimits,
    /// Viscous damping coefficient (URDF `<dynamics damping>`), N·m·s/rad. Stored for
    /// backends; the rigid-body algorithms do not apply it (as in Pinocchio).
    pub damping: f64,
    /// Coulomb friction (URDF `<dynamics friction>`), N·m. Stored for backends.
    pub friction: f64,
    /// Reflected rotor inertia added to the mass-matrix diagonal, kg·m².
    pub armature: f64,
    /// `Some((k, σ))` when `axis = σ e_k` exactly (σ = ±1), set at build: the local motion
    /// subspace then has a single non-zero entry and the joint rotation touches two axes.
    pub axis_coordinate: Option<(usize, f64)>,
    /// Shape of `x_parent_joint(q).rotation`, set at build.
    pub rotation_kind: RotationKind,
}

impl Joint {
    /// `(nq, nv)` of this joint.
    pub fn dims(&self) -> (usize, usize) {
        self.kind.dims()
    }

    /// A joint as [`ModelBuilder`] records it: no damping, friction or armature, and
    /// placeholders for what [`ModelBuilder::build`] sets (`idx_q`, `idx_v`,
    /// `axis_coordinate`, `rotation_kind`).
    fn unbuilt(
        name: &str,
        kind: JointKind,
        parent: usize,
        placement: Se3,
        axis: Vec3,
        limits: JointLimits,
    ) -> Self {
        Joint {
            name: name.to_string(),
            kind,
            parent,
            placement,
            axis,
            idx_q: 0,
            idx_v: 0,
            limits,
            damping: 0.0,
            friction: 0.0,
            armature: 0.0,
            axis_coordinate: None,
            rotation_kind: if kind == JointKind::Universe {
                RotationKind::Identity
            } else {
                RotationKind::General
            },
        }
    }
}

/// The rigid body moved by a joint (fixed children already merged into it).
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Name of the link that defines the body frame.
    pub name: String,
    /// Inertia in the joint frame.
    pub inertia: Inertia,
    /// The same inertia about the joint origin, `(m, m c, I_o)` (set at build): the constant
    /// local inertia of the local-frame algorithms (Pinocchio's `model.inertias`).
    pub inertia_joint: SpatialInertia,
}

impl Body {
    /// A body as [`ModelBuilder`] records it (`inertia_joint` is set at build).
    fn unbuilt(name: &str, inertia: Inertia) -> Self {
        Body {
            name: name.to_string(),
            inertia,
            inertia_joint: SpatialInertia::ZERO,
        }
    }
}

/// What a frame marks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameKind {
    /// A link frame (including links merged through fixed joints).
    Link,
    /// A movable joint's frame.
    Joint,
    /// A fixed joint's frame.
    FixedJoint,
}

/// A named frame rigidly attached to a joint's body.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Name.
    pub name: String,
    /// The joint whose body carries the frame.
    pub parent_joint: usize,
    /// Placement in the joint frame.
    pub placement: Se3,
    /// What it marks.
    pub kind: FrameKind,
}

/// A primitive collision shape centred on its frame. Cylinders and capsules lie along z.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// Box with half extents along x, y, z.
    Box {
        /// Half extents, m.
        half_extents: Vec3,
    },
    /// Sphere.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
    /// Cylinder along z.
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Full length, m.
        length: f64,
    },
    /// Capsule along z: a segment of `length` swept by a sphere of `radius`.
    Capsule {
        /// Radius, m.
        radius: f64,
        /// Length of the inner segment, m.
        length: f64,
    },
}

/// A collision shape attached to a body.
#[derive(Clone, Debug, PartialEq)]
pub struct Geometry {
    /// Name (`<link>/<index>` unless the URDF names it).
    pub name: String,
    /// The URDF link it came from (stays the merged link's name, e.g. `"board"`).
    pub link: String,
    /// The joint whose body carries it.
    pub parent_joint: usize,
    /// Placement in the joint frame.
    pub placement: Se3,
    /// Shape.
    pub shape: Shape,
}

/// The immutable robot description. Build it with [`ModelBuilder`] or from a URDF
/// (`Model::from_urdf_str`, feature `urdf`).
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// Robot name.
    pub name: String,
    /// Joints, index 0 = universe; parents come before children.
    pub joints: Vec<Joint>,
    /// `bodies[i]` is moved by `joints[i]` (`bodies[0]` is the world).
    pub bodies: Vec<Body>,
    /// Named frames.
    pub frames: Vec<Frame>,
    /// Collision geometry.
    pub geometries: Vec<Geometry>,
    /// Configuration size.
    pub nq: usize,
    /// Velocity size.
    pub nv: usize,
    /// Parent of each dof in the tree of dofs (λ in RBDA §6.5), or [`NO_DOF`].
    pub dof_parent: Vec<usize>,
    /// Joint of each dof.
    pub dof_joint: Vec<usize>,
    /// Every dof's ancestor chain, nearest first, flattened: dof k's ancestors are
    /// `dof_ancestors[dof_ancestor_start[k]..dof_ancestor_start[k + 1]]` (set at build). An
    /// ancestor's own chain is the tail of its descendant's, which makes the tree-sparse
    /// factorisation a set of contiguous row updates.
    pub dof_ancestors: Vec<usize>,
    /// Start of each dof's chain in [`Model::dof_ancestors`] (`nv + 1` entries).
    pub dof_ancestor_start: Vec<usize>,
    /// Default gravity, m/s², world frame.
    pub gravity: Vec3,
    /// Non-fatal remarks made while building (e.g. a mesh collision that was skipped).
    pub warnings: Vec<String>,
}

impl Model {
    /// Number of joints including the universe.
    pub fn njoints(&self) -> usize {
        self.joints.len()
    }

    /// True when joint 1 is a free-flyer.
    pub fn is_floating(&self) -> bool {
        self.joints.len() > 1 && self.joints[1].kind == JointKind::FreeFlyer
    }

    /// Index of the first 1-dof joint (2 for a floating base, 1 for a fixed one).
    pub fn first_joint_index(&self) -> usize {
        if self.is_floating() {
            2
        } else {
            1
        }
    }

    /// Total mass, kg.
    pub fn mass(&self) -> f64 {
        self.bodies.iter().skip(1).map(|b| b.inertia.mass).sum()
    }

    /// Joint index by name.
    pub fn joint_id(&self, name: &str) -> Result<usize> {
        index_by_name(self.joints.iter().map(|j| j.name.as_str()), "joint", name)
    }

    /// Frame index by name.
    pub fn frame_id(&self, name: &str) -> Result<usize> {
        index_by_name(self.frames.iter().map(|f| f.name.as_str()), "frame", name)
    }

    /// Names of the 1-dof joints in velocity order (after the base dofs).
    pub fn actuated_joint_names(&self) -> Vec<&str> {
        self.joints
            .iter()
            .skip(self.first_joint_index())
            .map(|j| j.name.as_str())
            .collect()
    }

    /// Sets the armature of one joint (URDF has none).
    pub fn set_armature(&mut self, joint: usize, armature: f64) -> Result<()> {
        let j = self
            .joints
            .get_mut(joint)
            .ok_or_else(|| unknown_index("joint", joint))?;
        if !(armature.is_finite() && armature >= 0.0) {
            return Err(CoreError::invalid(
                format!("joint \"{}\"", j.name),
                format!("armature must be finite and non-negative, got {armature}"),
            ));
        }
        if j.dims().1 != 1 {
            return Err(CoreError::invalid(
                format!("joint \"{}\"", j.name),
                "armature applies to 1-dof joints only",
            ));
        }
        j.armature = armature;
        Ok(())
    }

    /// Replaces the inertia of joint `joint`'s body (e.g. domain randomisation of the base's
    /// mass and centre of mass), keeping the algorithms' cached forms in step. Use this rather
    /// than writing `bodies[i].inertia`.
    pub fn set_body_inertia(&mut self, joint: usize, inertia: Inertia) -> Result<()> {
        let name = match self.bodies.get(joint) {
            Some(b) if joint > 0 => b.name.clone(),
            _ => return Err(unknown_index("body", joint)),
        };
        validate_inertia(&format!("link \"{name}\""), &inertia)?;
        let b = &mut self.bodies[joint];
        b.inertia = inertia;
        b.inertia_joint = inertia.to_spatial();
        Ok(())
    }

    /// Sets the same armature on every 1-dof joint.
    pub fn set_armature_all(&mut self, armature: f64) -> Result<()> {
        for j in self.first_joint_index()..self.njoints() {
            self.set_armature(j, armature)?;
        }
        Ok(())
    }

    /// The neutral configuration: base at the origin, identity orientation, joints at 0
    /// (clamped into their limits).
    pub fn neutral(&self) -> Vec<f64> {
        let mut q = vec![0.0; self.nq];
        for j in &self.joints {
            match j.kind {
                JointKind::FreeFlyer => q[j.idx_q + 6] = 1.0,
                JointKind::Revolute | JointKind::Prismatic => {
                    q[j.idx_q] = 0.0f64.clamp(j.limits.lower, j.limits.upper)
                }
                _ => {}
            }
        }
        q
    }

    /// True when `ancestor` is `joint` or lies on its path to the universe.
    pub fn is_ancestor(&self, ancestor: usize, mut joint: usize) -> bool {
        loop {
            if joint == ancestor {
                return true;
            }
            if joint == 0 {
                return false;
            }
            joint = self.joints[joint].parent;
        }
    }
}

/// Relative tolerance of the inertia checks: a principal moment or a triangle-inequality gap
/// within this fraction of the inertia's magnitude is round-off (of the arithmetic, or of the
/// 5–7 digits a URDF exporter prints), never a problem. The magnitude is that of the rotational
/// inertia about the frame's origin, which is what the dynamics use: the sum of the principal
/// moments plus `m |c|²` (so a point mass off the origin written with inertia −5e-20 is fine).
pub const INERTIA_TOLERANCE: f64 = 1e-6;

/// Round-off bound of an inertia's principal moments ([`INERTIA_TOLERANCE`]).
fn inertia_round_off(i: &Inertia, moments: &[f64; 3]) -> f64 {
    let [a, b, c] = moments;
    INERTIA_TOLERANCE * (a.abs() + b.abs() + c.abs() + i.mass * i.com.norm_squared())
}

/// What is physically wrong with a finite inertia of non-negative mass. Pinocchio uses such
/// inertias as given; [`validate_inertia`] refuses them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InertiaIssue {
    /// A principal moment is negative: the body's kinetic energy can be negative, and so can
    /// the mass matrix's eigenvalues unless other bodies make up for it.
    NotPositiveSemiDefinite {
        /// Principal moments, largest first, kg·m².
        moments: [f64; 3],
    },
    /// Principal moments `a ≥ b ≥ c ≥ 0` with `a > b + c`: positive semi-definite (the
    /// dynamics are well posed) but no mass distribution has it.
    TriangleInequality {
        /// Principal moments, largest first, kg·m².
        moments: [f64; 3],
    },
    /// Zero mass with a non-zero rotational inertia (it still enters the dynamics).
    MasslessWithInertia,
}

impl core::fmt::Display for InertiaIssue {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            InertiaIssue::NotPositiveSemiDefinite { moments: [a, b, c] } => write!(
                f,
                "inertia is not positive semi-definite (principal moments {a:.3e}, {b:.3e}, {c:.3e})"
            ),
            InertiaIssue::TriangleInequality { moments: [a, b, c] } => write!(
                f,
                "inertia violates the triangle inequality (principal moments {a:.3e}, {b:.3e}, \
                 {c:.3e}: {a:.3e} > {b:.3e} + {c:.3e}), which no mass distribution has"
            ),
            InertiaIssue::MasslessWithInertia => f.write_str("massless body with non-zero inertia"),
        }
    }
}

/// Principal moments of a symmetric 3×3 inertia, largest first.
pub fn principal_moments(m: &Mat3) -> [f64; 3] {
    let e = m.symmetric_eigenvalues();
    let mut p = [e[0], e[1], e[2]];
    p.sort_by(|x, y| y.total_cmp(x));
    p
}

/// Checks an inertia: non-finite values, a negative mass or an asymmetric rotational inertia
/// are errors (nothing can be computed from them); otherwise the physical problem beyond
/// round-off ([`INERTIA_TOLERANCE`], relative to the inertia's own magnitude), if any.
pub fn check_inertia(element: &str, i: &Inertia) -> Result<Option<InertiaIssue>> {
    let bad = |reason: String| Err(CoreError::invalid(element, reason));
    if !i.mass.is_finite() || i.mass < 0.0 {
        return bad(format!(
            "mass must be finite and non-negative, got {}",
            i.mass
        ));
    }
    if !i.com.iter().all(|x| x.is_finite()) {
        return bad("centre of mass is not finite".to_string());
    }
    let m = &i.inertia_com;
    if !m.iter().all(|x| x.is_finite()) {
        return bad("inertia is not finite".to_string());
    }
    let largest = m.abs().max();
    if largest == 0.0 {
        return Ok(None);
    }
    if (m - m.transpose()).abs().max() > 1e-9 * largest {
        return bad("inertia is not symmetric".to_string());
    }
    let moments = principal_moments(m);
    let [a, b, c] = moments;
    let tol = inertia_round_off(i, &moments);
    if c < -tol {
        return Ok(Some(InertiaIssue::NotPositiveSemiDefinite { moments }));
    }
    if a > b + c + tol {
        return Ok(Some(InertiaIssue::TriangleInequality { moments }));
    }
    if i.mass == 0.0 {
        return Ok(Some(InertiaIssue::MasslessWithInertia));
    }
    Ok(None)
}

/// Validates an inertia strictly: finite, non-negative mass, symmetric positive semi-definite
/// rotational inertia satisfying the triangle inequalities of its principal moments, and no
/// rotational inertia without mass (round-off within [`INERTIA_TOLERANCE`] is accepted).
pub fn validate_inertia(element: &str, i: &Inertia) -> Result<()> {
    match check_inertia(element, i)? {
        None => Ok(()),
        Some(issue) => Err(CoreError::invalid(element, issue.to_string())),
    }
}

/// The repair of MuJoCo's `balanceinertia`: when the principal moments violate the triangle
/// inequality (a negative moment does too), all three are set to their mean, which keeps the
/// trace and the mass and makes the rotational inertia isotropic. `None` when there is
/// nothing to repair or the mean is not positive (nothing physical is near).
pub fn balanced_inertia(i: &Inertia) -> Option<Inertia> {
    let m = &i.inertia_com;
    if !m.iter().all(|x| x.is_finite()) || m.abs().max() == 0.0 {
        return None;
    }
    let moments = principal_moments(m);
    let [a, b, c] = moments;
    let tol = inertia_round_off(i, &moments);
    let mean = (a + b + c) / 3.0;
    (a > b + c + tol && mean > 0.0).then(|| Inertia::new(i.mass, i.com, Mat3::identity() * mean))
}

/// Position of `name` among `names`, or the [`CoreError::UnknownName`] of a `kind`.
fn index_by_name<'a>(
    mut names: impl Iterator<Item = &'a str>,
    kind: &'static str,
    name: &str,
) -> Result<usize> {
    names
        .position(|n| n == name)
        .ok_or_else(|| CoreError::UnknownName {
            kind,
            name: name.to_string(),
        })
}

/// The [`CoreError::UnknownName`] of an index (`"#3"`) that a `kind` does not have.
fn unknown_index(kind: &'static str, index: usize) -> CoreError {
    CoreError::UnknownName {
        kind,
        name: format!("#{index}"),
    }
}

/// How the root of the tree attaches to the world.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RootKind {
    /// The root body is welded to the world (its inertia plays no role).
    Fixed,
    /// A 6-dof free-flyer (Pinocchio convention).
    FreeFlyer,
}

/// Builds a [`Model`] joint by joint; [`ModelBuilder::build`] validates and freezes it.
#[derive(Clone, Debug)]
pub struct ModelBuilder {
    model: Model,
    /// Links merged into each body (by joint index), for the body check's message.
    merged: Vec<Vec<String>>,
}

impl ModelBuilder {
    /// Starts a tree whose root body (link `root_link`) is attached to the world by `root`.
    pub fn new(name: &str, root: RootKind, root_link: &str, root_inertia: Inertia) -> Self {
        // A joint at the origin, with no axis and no limits.
        let unplaced = |name, kind| {
            Joint::unbuilt(
                name,
                kind,
                0,
                Se3::IDENTITY,
                Vec3::zeros(),
                JointLimits::default(),
            )
        };
        let mut model = Model {
            name: name.to_string(),
            joints: vec![unplaced("universe", JointKind::Universe)],
            bodies: vec![Body::unbuilt("universe", Inertia::ZERO)],
            frames: Vec::new(),
            geometries: Vec::new(),
            nq: 0,
            nv: 0,
            dof_parent: Vec::new(),
            dof_joint: Vec::new(),
            dof_ancestors: Vec::new(),
            dof_ancestor_start: Vec::new(),
            gravity: Vec3::new(0.0, 0.0, -STANDARD_GRAVITY),
            warnings: Vec::new(),
        };
        let root_joint = match root {
            RootKind::Fixed => 0,
            RootKind::FreeFlyer => {
                model
                    .joints
                    .push(unplaced("root_joint", JointKind::FreeFlyer));
                model.bodies.push(Body::unbuilt(root_link, root_inertia));
                1
            }
        };
        let mut builder = Self {
            model,
            merged: Vec::new(),
        };
        builder.add_frame(root_link, root_joint, Se3::IDENTITY, FrameKind::Link);
        builder
    }

    /// Joint index of the root body (0 for a fixed root, 1 for a free-flyer).
    pub fn root_joint(&self) -> usize {
        if self.model.is_floating() {
            1
        } else {
            0
        }
    }

    /// Adds a 1-dof joint under `parent` moving a new body (link `link`) with `inertia` given
    /// in the new joint's frame. Returns the new joint's index.
    #[allow(clippy::too_many_arguments)]
    pub fn add_joint(
        &mut self,
        parent: usize,
        name: &str,
        kind: JointKind,
        placement: Se3,
        axis: Vec3,
        limits: JointLimits,
        link: &str,
        inertia: Inertia,
    ) -> Result<usize> {
        let element = format!("joint \"{name}\"");
        if parent >= self.model.joints.len() {
            return Err(CoreError::invalid(
                element,
                format!("parent #{parent} does not exist"),
            ));
        }
        if !matches!(
            kind,
            JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic
        ) {
            return Err(CoreError::invalid(
                element,
                format!("a {} joint can only be the root", kind.name()),
            ));
        }
        if self.model.joints.iter().any(|j| j.name == name) {
            return Err(CoreError::invalid(element, "duplicate joint name"));
        }
        let n = axis.norm();
        if !n.is_finite() || n < 1e-9 {
            return Err(CoreError::invalid(
                element,
                "axis must be a non-zero finite vector",
            ));
        }
        if !placement.is_finite() {
            return Err(CoreError::invalid(element, "origin is not finite"));
        }
        if limits.lower.is_nan() || limits.upper.is_nan() || limits.lower > limits.upper {
            return Err(CoreError::invalid(
                element,
                format!("limit lower {} above upper {}", limits.lower, limits.upper),
            ));
        }
        if limits.velocity.is_nan() || limits.velocity < 0.0 {
            return Err(CoreError::invalid(
                element,
                "velocity limit must be non-negative",
            ));
        }
        if limits.effort.is_nan() || limits.effort < 0.0 {
            return Err(CoreError::invalid(
                element,
                "effort limit must be non-negative",
            ));
        }
        validate_inertia(&format!("link \"{link}\""), &inertia)?;
        self.model.joints.push(Joint::unbuilt(
            name,
            kind,
            parent,
            placement,
            axis / n,
            limits,
        ));
        self.model.bodies.push(Body::unbuilt(link, inertia));
        let id = self.model.joints.len() - 1;
        self.add_frame(name, id, Se3::IDENTITY, FrameKind::Joint);
        self.add_frame(link, id, Se3::IDENTITY, FrameKind::Link);
        Ok(id)
    }

    /// Sets damping and friction of a joint (URDF `<dynamics>`).
    pub fn set_dynamics(&mut self, joint: usize, damping: f64, friction: f64) -> Result<()> {
        let j = &mut self.model.joints[joint];
        for (what, x) in [("damping", damping), ("friction", friction)] {
            if !x.is_finite() || x < 0.0 {
                return Err(CoreError::invalid(
                    format!("joint \"{}\"", j.name),
                    format!("{what} must be finite and non-negative, got {x}"),
                ));
            }
        }
        j.damping = damping;
        j.friction = friction;
        Ok(())
    }

    /// Adds mass rigidly to a joint's body (a link merged through a fixed joint); `inertia`
    /// is expressed in the joint frame.
    pub fn merge_inertia(&mut self, joint: usize, link: &str, inertia: &Inertia) -> Result<()> {
        validate_inertia(&format!("link \"{link}\""), inertia)?;
        self.merge_inertia_as_given(joint, link, inertia)
    }

    /// [`ModelBuilder::merge_inertia`] that refuses only what nothing can be computed from
    /// (see [`check_inertia`]) and takes a physically impossible inertia as given, as
    /// Pinocchio does; [`ModelBuilder::build`] then checks the merged body, which is what the
    /// dynamics use. The caller reports the link's [`InertiaIssue`].
    pub fn merge_inertia_as_given(
        &mut self,
        joint: usize,
        link: &str,
        inertia: &Inertia,
    ) -> Result<()> {
        check_inertia(&format!("link \"{link}\""), inertia)?;
        let b = self
            .model
            .bodies
            .get_mut(joint)
            .ok_or_else(|| unknown_index("body", joint))?;
        b.inertia = b.inertia.combined(inertia);
        if self.merged.len() <= joint {
            self.merged.resize(joint + 1, Vec::new());
        }
        self.merged[joint].push(link.to_string());
        Ok(())
    }

    /// Adds a named frame on a joint's body.
    pub fn add_frame(&mut self, name: &str, joint: usize, placement: Se3, kind: FrameKind) {
        self.model.frames.push(Frame {
            name: name.to_string(),
            parent_joint: joint,
            placement,
            kind,
        });
    }

    /// Adds a collision shape on a joint's body.
    pub fn add_geometry(
        &mut self,
        name: &str,
        link: &str,
        joint: usize,
        placement: Se3,
        shape: Shape,
    ) -> Result<()> {
        let element = format!("collision \"{name}\" of link \"{link}\"");
        let positive = |x: f64| x.is_finite() && x > 0.0;
        let ok = match shape {
            Shape::Box { half_extents } => half_extents.iter().all(|&x| positive(x)),
            Shape::Sphere { radius } => positive(radius),
            Shape::Cylinder { radius, length } | Shape::Capsule { radius, length } => {
                positive(radius) && length.is_finite() && length >= 0.0
            }
        };
        if !ok {
            return Err(CoreError::invalid(
                element,
                "sizes must be finite and positive",
            ));
        }
        if !placement.is_finite() {
            return Err(CoreError::invalid(element, "origin is not finite"));
        }
        self.model.geometries.push(Geometry {
            name: name.to_string(),
            link: link.to_string(),
            parent_joint: joint,
            placement,
            shape,
        });
        Ok(())
    }

    /// Records a non-fatal remark.
    pub fn warn(&mut self, message: String) {
        self.model.warnings.push(message);
    }

    /// Gives the model the default gravity vector.
    pub fn set_gravity(&mut self, g: Vec3) {
        self.model.gravity = g;
    }

    /// Validates the tree and computes the index tables.
    pub fn build(mut self) -> Result<Model> {
        let m = &mut self.model;
        let (mut nq, mut nv) = (0, 0);
        m.dof_parent.clear();
        m.dof_joint.clear();
        // Last dof of each joint, for the dof tree.
        let mut last_dof = vec![NO_DOF; m.joints.len()];
        for i in 1..m.joints.len() {
            let parent = m.joints[i].parent;
            if parent >= i {
                return Err(CoreError::invalid(
                    format!("joint \"{}\"", m.joints[i].name),
                    "parent must come before child",
                ));
            }
            let (jq, jv) = m.joints[i].dims();
            m.joints[i].idx_q = nq;
            m.joints[i].idx_v = nv;
            let mut p = last_dof[parent];
            for k in 0..jv {
                m.dof_parent.push(p);
                m.dof_joint.push(i);
                p = nv + k;
            }
            last_dof[i] = p;
            nq += jq;
            nv += jv;
        }
        m.nq = nq;
        m.nv = nv;
        m.dof_ancestors.clear();
        m.dof_ancestor_start.clear();
        for k in 0..nv {
            m.dof_ancestor_start.push(m.dof_ancestors.len());
            let mut i = m.dof_parent[k];
            while i != NO_DOF {
                m.dof_ancestors.push(i);
                i = m.dof_parent[i];
            }
        }
        m.dof_ancestor_start.push(m.dof_ancestors.len());
        for b in m.bodies.iter_mut() {
            b.inertia_joint = b.inertia.to_spatial();
        }
        for j in m.joints.iter_mut() {
            classify_joint(j);
        }
        // What the dynamics use is the merged body: it must be positive semi-definite (one
        // impossible link merged into a heavier body may be fine). The world's is unused.
        for i in 1..m.bodies.len() {
            let b = &m.bodies[i];
            let element = format!("link \"{}\"", b.name);
            if let Some(issue @ InertiaIssue::NotPositiveSemiDefinite { .. }) =
                check_inertia(&element, &b.inertia)?
            {
                let links = self
                    .merged
                    .get(i)
                    .map(|l| l.join(" + "))
                    .unwrap_or_default();
                return Err(CoreError::invalid(
                    element,
                    format!(
                        "{issue} in the body moved by joint \"{}\" (links {links}), so the mass \
                         matrix can be indefinite (balance_inertia repairs the links' inertias)",
                        m.joints[i].name
                    ),
                ));
            }
        }
        // A 1-dof joint whose subtree has no mass gives a singular mass matrix.
        let mut subtree_mass: Vec<f64> = m.bodies.iter().map(|b| b.inertia.mass).collect();
        for i in (1..m.joints.len()).rev() {
            let p = m.joints[i].parent;
            subtree_mass[p] += subtree_mass[i];
        }
        for i in 1..m.joints.len() {
            if subtree_mass[i] <= 0.0 {
                return Err(CoreError::invalid(
                    format!("joint \"{}\"", m.joints[i].name),
                    "moves no mass (its subtree is massless), so the mass matrix is singular",
                ));
            }
        }
        Ok(self.model)
    }
}

/// Sets `axis_coordinate` and `rotation_kind` from the axis, kind and placement.
fn classify_joint(j: &mut Joint) {
    let a = j.axis;
    j.axis_coordinate = (0..3).find_map(|k| {
        let (u, w) = (a[(k + 1) % 3], a[(k + 2) % 3]);
        // Exact: a URDF axis "0 1 0" normalises to exactly e_y; anything else is general.
        (u == 0.0 && w == 0.0 && a[k].abs() == 1.0).then_some((k, a[k]))
    });
    let unrotated = j.placement.rotation == Mat3::identity();
    j.rotation_kind = match j.kind {
        JointKind::Universe => RotationKind::Identity,
        JointKind::FreeFlyer => RotationKind::General,
        JointKind::Prismatic if unrotated => RotationKind::Identity,
        JointKind::Revolute | JointKind::Continuous if unrotated => match j.axis_coordinate {
            Some((k, _)) => RotationKind::Axis(k),
            None => RotationKind::General,
        },
        _ => RotationKind::General,
    };
}

/// Rotation by angle θ (given as sin θ, cos θ) about coordinate axis `k`.
#[inline]
pub fn coordinate_rotation(k: usize, s: f64, c: f64) -> Mat3 {
    match k {
        0 => Mat3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c),
        1 => Mat3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c),
        _ => Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
    }
}

/// `x_parent_joint(q)` of a 1-dof joint: its placement followed by the joint motion.
/// Always inlined: returned through memory, the placement costs a store-to-load stall on
/// the callers' critical path.
#[inline(always)]
pub fn joint_transform(joint: &Joint, qi: f64) -> Se3 {
    match joint.kind {
        JointKind::Revolute | JointKind::Continuous => {
            let (s, c) = crate::math::sin_cos(qi);
            let r = match joint.axis_coordinate {
                // Rotation about −e_k by θ is rotation about e_k by −θ.
                Some((k, sign)) => coordinate_rotation(k, sign * s, c),
                None => crate::spatial::axis_angle_matrix(&joint.axis, s, c),
            };
            let rotation = match joint.rotation_kind {
                RotationKind::Axis(_) => r,
                _ => joint.placement.rotation * r,
            };
            Se3::new(rotation, joint.placement.translation)
        }
        JointKind::Prismatic => Se3::new(
            joint.placement.rotation,
            joint.placement.translation + joint.placement.rotation * (joint.axis * qi),
        ),
        _ => joint.placement,
    }
}

/// Rotational inertia of a solid box with full side lengths `size` and mass `mass`.
pub fn box_inertia(mass: f64, size: Vec3) -> Mat3 {
    let (x2, y2, z2) = (size.x * size.x, size.y * size.y, size.z * size.z);
    Mat3::from_diagonal(&Vec3::new(y2 + z2, x2 + z2, x2 + y2)) * (mass / 12.0)
}
