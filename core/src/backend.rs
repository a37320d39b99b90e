//! The physics-backend interface: every simulator (native, rapier, MuJoCo) steps the same
//! [`Scene`] and reports the same per-role contact forces, so the task code above it never
//! knows which one runs.
//!
//! PD control is not in the backend: `actuator` turns joint targets into torques, so every
//! backend sees the same torques.

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;

use crate::contact::geometry::Collider;
use crate::error::CoreError;
use crate::model::Model;
use crate::spatial::{Force, Inertia, Se3, Vec3};

/// The physics substep of the paper's setup (legged_gym's sim dt): 5 ms, 4 substeps per
/// 50 Hz policy step.
pub const DEFAULT_DT: f64 = 0.005;

/// What a backend call can refuse.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BackendError {
    /// An input or the resulting state is NaN or infinite; the state is left as it was.
    #[error("robot \"{robot}\": {what}[{index}] is not finite ({value})")]
    NonFinite {
        /// Robot name.
        robot: String,
        /// Which quantity (`"tau"`, `"q"`, `"v"`, `"base wrench"`, …).
        what: &'static str,
        /// First offending index.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A robot index out of range.
    #[error("no robot #{0} in the scene")]
    UnknownRobot(usize),
    /// A scene or parameter that cannot be simulated.
    #[error("scene: {0}")]
    Scene(String),
    /// An error of the core algorithms (sizes, model problems).
    #[error(transparent)]
    Core(#[from] CoreError),
}

/// Which part of the robot a contact acts on (read off the URDF link name of the geometry).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BodyRole {
    /// A foot, by canonical leg index (0 FL, 1 FR, 2 RL, 3 RR).
    Foot(usize),
    /// Any calf (shank).
    Calf,
    /// Any thigh.
    Thigh,
    /// Any hip link.
    Hip,
    /// The trunk (root body), except the board.
    Base,
    /// The launcher's board.
    Board,
    /// Anything else.
    Other,
}

impl BodyRole {
    /// Classifies a link name: `FL_foot` → `Foot(0)`, `*_calf*` → `Calf`, `board` → `Board`,
    /// the root link → `Base`.
    pub fn of_link(link: &str, root_link: &str) -> BodyRole {
        let l = link.to_ascii_lowercase();
        if l == "board" || l.starts_with("board_") {
            return BodyRole::Board;
        }
        if link == root_link || l == "trunk" || l == "base" || l == "base_link" {
            return BodyRole::Base;
        }
        if l.contains("foot") {
            let leg = crate::legs::LEGS
                .iter()
                .position(|c| l.starts_with(&c.to_ascii_lowercase()));
            return leg.map_or(BodyRole::Other, BodyRole::Foot);
        }
        if l.contains("calf") || l.contains("shank") {
            BodyRole::Calf
        } else if l.contains("thigh") {
            BodyRole::Thigh
        } else if l.contains("hip") {
            BodyRole::Hip
        } else {
            BodyRole::Other
        }
    }
}

/// Contact forces on one robot over the last step, world frame, N (impulse / dt), summed by
/// role. `per_body[i]` sums the forces on the body of joint `i`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ContactReport {
    /// Each foot, canonical leg order FL, FR, RL, RR.
    pub feet: [Vec3; 4],
    /// All calves together.
    pub calves: Vec3,
    /// All thighs together.
    pub thighs: Vec3,
    /// All hips together.
    pub hips: Vec3,
    /// The trunk (without the board).
    pub base: Vec3,
    /// The board (launchers).
    pub board: Vec3,
    /// Anything else.
    pub other: Vec3,
    /// Per body (joint index), including every role.
    pub per_body: Vec<Vec3>,
    /// Number of contact points on this robot.
    pub points: usize,
}

impl ContactReport {
    /// A zero report for a model with `njoints` joints.
    pub fn new(njoints: usize) -> Self {
        ContactReport {
            per_body: alloc::vec![Vec3::zeros(); njoints],
            ..ContactReport::default()
        }
    }

    /// Clears every sum.
    pub fn clear(&mut self) {
        self.feet = [Vec3::zeros(); 4];
        self.calves = Vec3::zeros();
        self.thighs = Vec3::zeros();
        self.hips = Vec3::zeros();
        self.base = Vec3::zeros();
        self.board = Vec3::zeros();
        self.other = Vec3::zeros();
        self.per_body.iter_mut().for_each(|f| *f = Vec3::zeros());
        self.points = 0;
    }

    /// Adds force `f` acting on `body` with `role`.
    pub fn add(&mut self, body: usize, role: BodyRole, f: Vec3) {
        match role {
            BodyRole::Foot(i) => self.feet[i] += f,
            BodyRole::Calf => self.calves += f,
            BodyRole::Thigh => self.thighs += f,
            BodyRole::Hip => self.hips += f,
            BodyRole::Base => self.base += f,
            BodyRole::Board => self.board += f,
            BodyRole::Other => self.other += f,
        }
        if let Some(b) = self.per_body.get_mut(body) {
            *b += f;
        }
        self.points += 1;
    }

    /// Sum of all forces on the robot.
    pub fn total(&self) -> Vec3 {
        self.per_body.iter().fold(Vec3::zeros(), |a, b| a + b)
    }
}

/// Friction coefficients of a robot's (or a static geometry's) surfaces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Friction {
    /// Coefficient while the contact point does not slide.
    pub static_mu: f64,
    /// Coefficient while it slides.
    pub dynamic_mu: f64,
}

impl Default for Friction {
    /// The paper's domain-randomisation midpoints: static 0.8, dynamic 0.7.
    fn default() -> Self {
        Friction {
            static_mu: 0.8,
            dynamic_mu: 0.7,
        }
    }
}

/// Per-episode dynamics of one robot (domain randomisation).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct DynamicsParams {
    /// Friction of the robot's surfaces.
    pub friction: Friction,
    /// Mass added to (or, negative, removed from) the base at its centre of mass, kg.
    pub added_base_mass: f64,
    /// Offset of the base's centre of mass in the base frame, m.
    pub com_offset: Vec3,
}

/// One robot of a scene.
#[derive(Clone, Debug)]
pub struct SceneRobot {
    /// Name used in reports and errors (e.g. `"launcher"`).
    pub name: String,
    /// Its model.
    pub model: Model,
    /// Initial configuration (Pinocchio convention).
    pub q: Vec<f64>,
    /// Initial velocity.
    pub v: Vec<f64>,
    /// Dynamics parameters.
    pub params: DynamicsParams,
}

/// A static collision shape of the world (ground, target platform, obstacles).
#[derive(Clone, Debug)]
pub struct StaticGeom {
    /// Name.
    pub name: String,
    /// Shape (a [`Collider::Plane`] is the half-space below its frame's xy-plane).
    pub collider: Collider,
    /// Placement in the world.
    pub placement: Se3,
    /// Friction of its surface (combined with the robot's by averaging).
    pub friction: Friction,
}

/// Which geometries of robot `b` the geometries of robot `a` collide with.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotPair {
    /// First robot (e.g. the jumper).
    pub a: usize,
    /// Second robot (e.g. the launcher).
    pub b: usize,
    /// Links of `b` that `a` touches (empty: all of them), e.g. `["board", "trunk"]`.
    pub b_links: Vec<String>,
}

impl RobotPair {
    /// Refuses a pair that does not name two distinct robots of a scene with `num_robots`
    /// robots; the message is the one every backend refuses such a scene with.
    pub fn check(&self, num_robots: usize) -> Result<(), String> {
        if self.a >= num_robots || self.b >= num_robots || self.a == self.b {
            Err(format!(
                "robot pair ({}, {}) does not name two robots of the scene",
                self.a, self.b
            ))
        } else {
            Ok(())
        }
    }
}

/// Everything a backend needs to build a world.
#[derive(Clone, Debug)]
pub struct Scene {
    /// Robots.
    pub robots: Vec<SceneRobot>,
    /// Static geometry.
    pub statics: Vec<StaticGeom>,
    /// Robot pairs that collide with each other (no self-collision).
    pub robot_pairs: Vec<RobotPair>,
    /// Gravity, m/s², world frame.
    pub gravity: Vec3,
}

impl Scene {
    /// An empty world with gravity (0, 0, −9.81) and a ground plane at z = 0.
    pub fn with_ground() -> Self {
        Scene {
            robots: Vec::new(),
            statics: alloc::vec![StaticGeom {
                name: "ground".to_string(),
                collider: Collider::Plane,
                placement: Se3::IDENTITY,
                friction: Friction::default(),
            }],
            robot_pairs: Vec::new(),
            gravity: Vec3::new(0.0, 0.0, -crate::model::STANDARD_GRAVITY),
        }
    }

    /// Adds a robot; returns its index.
    pub fn add_robot(&mut self, name: &str, model: Model, q: Vec<f64>) -> usize {
        let nv = model.nv;
        self.robots.push(SceneRobot {
            name: name.to_string(),
            model,
            q,
            v: alloc::vec![0.0; nv],
            params: DynamicsParams::default(),
        });
        self.robots.len() - 1
    }

    /// Adds a static box with full side lengths `size` at `placement`.
    pub fn add_box(&mut self, name: &str, size: Vec3, placement: Se3) {
        self.statics.push(StaticGeom {
            name: name.to_string(),
            collider: Collider::Box {
                half_extents: size * 0.5,
            },
            placement,
            friction: Friction::default(),
        });
    }
}

/// Statistics of the last step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepStats {
    /// Contact points in the last substep.
    pub contacts: usize,
    /// Constraint rows (contacts × 3 + joint limits).
    pub rows: usize,
    /// Solver iterations.
    pub solver_iterations: usize,
    /// Solver residual at exit.
    pub solver_residual: f64,
}

/// Writes the [`PhysicsBackend`] accessors that every backend answers alike (`name`, the given
/// string, and from its robot records `num_robots`, `model`, `robot_name`, `q`, `v`), inside
/// an `impl PhysicsBackend for …` block. The backend keeps its robots in a field `robots` (a
/// `Vec` or slice) of records with fields `name: String`, `model: Model`, `q: Vec<f64>` and
/// `v: Vec<f64>`; an out-of-range `r` panics, as the trait allows.
#[macro_export]
macro_rules! robot_accessors {
    ($name:literal) => {
        fn name(&self) -> &'static str {
            $name
        }
        fn num_robots(&self) -> usize {
            self.robots.len()
        }
        fn model(&self, r: usize) -> &$crate::Model {
            &self.robots[r].model
        }
        fn robot_name(&self, r: usize) -> &str {
            &self.robots[r].name
        }
        fn q(&self, r: usize) -> &[f64] {
            &self.robots[r].q
        }
        fn v(&self, r: usize) -> &[f64] {
            &self.robots[r].v
        }
    };
}

/// A physics engine stepping a [`Scene`].
pub trait PhysicsBackend {
    /// Short name (`"native"`, `"mujoco"`, `"rapier"`).
    fn name(&self) -> &'static str;
    /// Number of robots.
    fn num_robots(&self) -> usize;
    /// Model of robot `r` (with its current dynamics parameters applied).
    fn model(&self, r: usize) -> &Model;
    /// Name of robot `r`.
    fn robot_name(&self, r: usize) -> &str;
    /// Configuration of robot `r`.
    fn q(&self, r: usize) -> &[f64];
    /// Velocity of robot `r`.
    fn v(&self, r: usize) -> &[f64];
    /// Sets the state of robot `r` (checked: sizes, finite, unit quaternion).
    fn set_state(&mut self, r: usize, q: &[f64], v: &[f64]) -> Result<(), BackendError>;
    /// Sets gravity, m/s².
    fn set_gravity(&mut self, g: Vec3);
    /// Sets per-episode dynamics parameters of robot `r`.
    fn set_dynamics_params(&mut self, r: usize, p: &DynamicsParams) -> Result<(), BackendError>;
    /// Sets the joint torques (model `v` order after the base; length `nv − 6`) applied
    /// during the following steps.
    fn set_joint_torques(&mut self, r: usize, tau: &[f64]) -> Result<(), BackendError>;
    /// Sets an external wrench on robot `r`'s base (world frame; force at the base origin,
    /// torque about it), applied during the following steps.
    fn set_base_wrench(&mut self, r: usize, wrench: &Force) -> Result<(), BackendError>;
    /// Advances the world by `dt` seconds. On error the state is left as it was.
    fn step(&mut self, dt: f64) -> Result<StepStats, BackendError>;
    /// Contact forces on robot `r` over the last step.
    fn contacts(&self, r: usize) -> &ContactReport;
    /// Simulated time, s.
    fn time(&self) -> f64;
}

/// The first non-finite entry of `x`, as a [`BackendError::NonFinite`].
pub fn check_finite(robot: &str, what: &'static str, x: &[f64]) -> Result<(), BackendError> {
    match x.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(BackendError::NonFinite {
            robot: robot.to_string(),
            what,
            index,
            value: x[index],
        }),
    }
}

/// The checks of [`PhysicsBackend::set_state`], in the order every backend applies them:
/// `q` finite, `v` finite, then sizes and unit quaternion
/// ([`check_state`](crate::configuration::check_state)).
pub fn check_set_state(
    robot: &str,
    model: &Model,
    q: &[f64],
    v: &[f64],
) -> Result<(), BackendError> {
    check_finite(robot, "q", q)?;
    check_finite(robot, "v", v)?;
    crate::configuration::check_state(model, q, Some(v), None)?;
    Ok(())
}

/// The checks of [`PhysicsBackend::set_joint_torques`]: `tau` has `expected` entries (a
/// [`CoreError::DimensionMismatch`] on `"joint torques"`) and is finite.
pub fn check_joint_torques(robot: &str, expected: usize, tau: &[f64]) -> Result<(), BackendError> {
    if tau.len() != expected {
        return Err(BackendError::Core(CoreError::DimensionMismatch {
            what: "joint torques",
            expected,
            got: tau.len(),
        }));
    }
    check_finite(robot, "tau", tau)
}

/// The check of [`PhysicsBackend::set_base_wrench`]: all six components finite.
pub fn check_base_wrench(robot: &str, wrench: &Force) -> Result<(), BackendError> {
    check_finite(robot, "base wrench", wrench.to_vector().as_slice())
}

/// The check of [`PhysicsBackend::step`]: `dt` finite and positive.
pub fn check_dt(dt: f64) -> Result<(), BackendError> {
    if dt.is_finite() && dt > 0.0 {
        Ok(())
    } else {
        Err(BackendError::Scene(format!(
            "dt must be positive, got {dt}"
        )))
    }
}

/// The check of a scene robot's initial state when a backend builds its world: sizes and
/// unit quaternion, refused as a [`BackendError::Scene`] naming the robot.
pub fn check_initial_state(robot: &SceneRobot) -> Result<(), BackendError> {
    crate::configuration::check_state(&robot.model, &robot.q, Some(&robot.v), None)
        .map_err(|e| BackendError::Scene(format!("robot \"{}\": initial state: {e}", robot.name)))
}

/// The base inertia with dynamics parameters `p` applied, after checking them (finite,
/// friction ≥ 0, a base that keeps some mass). Every backend uses this rule: the added mass
/// sits at the shifted centre of mass and the rotational inertia scales with the mass, as a
/// uniformly heavier trunk would.
pub fn base_inertia_with(
    robot: &str,
    base: &Inertia,
    p: &DynamicsParams,
) -> Result<Inertia, BackendError> {
    let f = &p.friction;
    let finite = [f.static_mu, f.dynamic_mu, p.added_base_mass]
        .iter()
        .chain(p.com_offset.iter())
        .all(|x| x.is_finite());
    if !finite || f.static_mu < 0.0 || f.dynamic_mu < 0.0 {
        return Err(BackendError::Scene(format!(
            "robot \"{robot}\": dynamics parameters must be finite, friction ≥ 0"
        )));
    }
    let mass = base.mass + p.added_base_mass;
    if mass <= 0.0 {
        return Err(BackendError::Scene(format!(
            "robot \"{robot}\": added mass {} leaves the base with no mass",
            p.added_base_mass
        )));
    }
    Ok(Inertia::new(
        mass,
        base.com + p.com_offset,
        base.inertia_com * (mass / base.mass.max(1e-12)),
    ))
}
