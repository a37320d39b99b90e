//! # cojump-native
//!
//! The default physics backend: core's rigid-body algorithms and a velocity-level,
//! convex Coulomb-cone contact problem per substep (DESIGN.md, "native time-stepper").
//!
//! One [`NativeBackend::step`] of `dt`:
//! 1. kinematics, mass matrix `M` (+ armature) and its tree-sparse `Lᵀ D L` factor, bias `c`
//!    per robot;
//! 2. free velocity `v_free = v + dt M⁻¹ (τ − c)`;
//! 3. narrow phase → contact points (robot vs static geometry, robot vs robot as the scene's
//!    pairs allow) and joint-limit rows ([`collision`]);
//! 4. contact rows `J` (normal + two tangents, both robots' columns for robot–robot contacts),
//!    Delassus `A = J M⁻¹ Jᵀ`, and `b = J v_free + stabilisation`;
//! 5. impulses `λ` = argmin `½ λᵀ (A + R) λ + bᵀ λ` over the cones (the fast solver, or
//!    clarabel as reference);
//! 6. `v⁺ = v_free + M⁻¹ Jᵀ λ`, `q⁺ = q ⊕ v⁺ dt`.
//!
//! ## Modelling choices
//! * **Speculative contacts**: pairs closer than [`NativeSettings::margin`] (plus what their
//!   speeds can close in two steps) enter the problem
//!   with the gap as allowed approach (`b_n += gap / dt`), so fast feet neither tunnel nor
//!   bounce, and the "gliding" of the convex relaxation (post-impulse normal velocity
//!   `μ ‖v_t‖` while sliding) is absorbed by a gap of `dt μ ‖v_t‖` instead of lifting the body.
//! * **Penetration** is removed at [`NativeSettings::stabilization`] of its depth per step,
//!   never faster than [`NativeSettings::max_correction_velocity`] (deep initial overlaps
//!   resolve without explosions).
//! * **Softness** `R = softness · diag(A)` keeps `A + R` positive definite when contacts
//!   outnumber dofs.
//! * **Static vs dynamic friction**: a contact whose tangential speed before the step is below
//!   [`NativeSettings::stick_velocity`] uses the static coefficient, else the dynamic one; the
//!   coefficients of the two surfaces are averaged (PhysX's default combine rule, which the
//!   paper's IsaacSim used).
//! * **Joint limits** are unilateral rows with the same speculative/stabilised treatment.
//! * URDF joint damping is applied explicitly; joint Coulomb friction is not modelled yet.

pub mod collision;
mod step;

use cojump_core::backend::{
    base_inertia_with, check_base_wrench, check_dt, check_initial_state, check_joint_torques,
    check_set_state, BackendError, ContactReport, DynamicsParams, PhysicsBackend, Scene,
    StaticGeom, StepStats,
};
use cojump_core::contact::solver::ContactSolver;
use cojump_core::spatial::{Force, Inertia, Vec3};
use cojump_core::{Data, Model};

pub use collision::GeomInfo;

/// Which contact solver a [`NativeBackend`] uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SolverChoice {
    /// Core's fast no_std solver (default).
    #[default]
    Fast,
    /// clarabel's interior-point method (feature `clarabel`): the reference, ~10–100× slower.
    #[cfg(feature = "clarabel")]
    Clarabel,
}

/// Tunables of the native time-stepper; defaults are what the tests validate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NativeSettings {
    /// Distance below which a pair becomes a (speculative) contact, m, on top of the
    /// distance the pair can close in two steps at its current speed.
    pub margin: f64,
    /// Fraction of the penetration depth removed per step.
    pub stabilization: f64,
    /// Penetration allowed before stabilisation acts, m.
    pub slop: f64,
    /// Cap on the velocity of penetration recovery, m/s.
    pub max_correction_velocity: f64,
    /// Regularisation `R = softness · diag(A) + 1e-10`.
    pub softness: f64,
    /// Tangential speed below which static friction applies, m/s.
    pub stick_velocity: f64,
    /// Joint angle distance from a limit at which a limit row is added, rad.
    pub limit_margin: f64,
    /// Solver.
    pub solver: SolverChoice,
}

impl Default for NativeSettings {
    fn default() -> Self {
        NativeSettings {
            margin: 0.002,
            stabilization: 0.2,
            slop: 2e-4,
            max_correction_velocity: 0.5,
            softness: 1e-4,
            stick_velocity: 0.01,
            limit_margin: 0.05,
            solver: SolverChoice::Fast,
        }
    }
}

/// One robot's state and workspace.
pub(crate) struct Robot {
    pub name: String,
    pub model: Model,
    /// Base inertia as loaded, before dynamics parameters.
    pub base_inertia: Inertia,
    pub data: Data,
    pub q: Vec<f64>,
    pub v: Vec<f64>,
    pub tau: Vec<f64>,
    pub wrench: Force,
    pub params: DynamicsParams,
    pub report: ContactReport,
    pub geoms: Vec<GeomInfo>,
    pub v_free: Vec<f64>,
    /// Offset of this robot's dofs in the stacked velocity vector.
    pub offset: usize,
    /// `shared_tail[a nv + b]`: how many dofs the support chains of dofs `a` and `b` (each
    /// dof with its ancestors) have in common — the length of their common tail.
    /// (`u16`: a chain is never longer than that, and the table is small per env).
    pub shared_tail: Vec<u16>,
}

/// [`Robot::shared_tail`] of a model.
fn shared_tails(m: &Model) -> Vec<u16> {
    let nv = m.nv;
    let s = &m.dof_ancestor_start;
    let chain =
        |d: usize| core::iter::once(d).chain(m.dof_ancestors[s[d]..s[d + 1]].iter().copied());
    let mut out = vec![0; nv * nv];
    for a in 0..nv {
        for b in 0..nv {
            let n = chain(a).filter(|x| chain(b).any(|y| y == *x)).count();
            out[a * nv + b] = u16::try_from(n).unwrap_or(u16::MAX);
        }
    }
    out
}

/// The native backend.
pub struct NativeBackend {
    pub(crate) robots: Vec<Robot>,
    pub(crate) statics: Vec<StaticGeom>,
    pub(crate) pairs: Vec<collision::PairFilter>,
    pub(crate) gravity: Vec3,
    pub(crate) settings: NativeSettings,
    pub(crate) solver: Box<dyn ContactSolver + Send>,
    pub(crate) work: step::Workspace,
    pub(crate) time: f64,
}

impl NativeBackend {
    /// Builds the world of `scene` with default settings.
    pub fn new(scene: &Scene) -> Result<Self, BackendError> {
        Self::with_settings(scene, NativeSettings::default())
    }

    /// Builds the world of `scene`.
    pub fn with_settings(scene: &Scene, settings: NativeSettings) -> Result<Self, BackendError> {
        let mut robots = Vec::with_capacity(scene.robots.len());
        let mut offset = 0;
        for r in &scene.robots {
            let m = &r.model;
            if !m.is_floating() {
                return Err(BackendError::Scene(format!(
                    "robot \"{}\": needs a floating base",
                    r.name
                )));
            }
            check_initial_state(r)?;
            let geoms = collision::geoms_of(m);
            robots.push(Robot {
                name: r.name.clone(),
                base_inertia: m.bodies[1].inertia,
                data: Data::new(m),
                q: r.q.clone(),
                v: r.v.clone(),
                tau: vec![0.0; m.nv - 6],
                wrench: Force::ZERO,
                params: DynamicsParams::default(),
                report: ContactReport::new(m.njoints()),
                geoms,
                v_free: vec![0.0; m.nv],
                offset,
                shared_tail: shared_tails(m),
                model: m.clone(),
            });
            offset += m.nv;
        }
        let pairs = collision::pair_filters(scene, &robots)?;
        let solver = step::make_solver(settings.solver);
        let geoms = robots.iter().map(|r| r.geoms.len()).sum();
        let mut b = NativeBackend {
            robots,
            statics: scene.statics.clone(),
            pairs,
            gravity: scene.gravity,
            settings,
            solver,
            work: step::Workspace::new(offset, geoms),
            time: 0.0,
        };
        for (i, r) in scene.robots.iter().enumerate() {
            b.set_dynamics_params(i, &r.params)?;
        }
        b.set_gravity(scene.gravity);
        Ok(b)
    }

    /// The settings in use.
    pub fn settings(&self) -> &NativeSettings {
        &self.settings
    }

    /// Name of the contact solver in use.
    pub fn solver_name(&self) -> &'static str {
        self.solver.name()
    }

    fn robot(&self, r: usize) -> Result<&Robot, BackendError> {
        self.robots.get(r).ok_or(BackendError::UnknownRobot(r))
    }

    fn robot_mut(&mut self, r: usize) -> Result<&mut Robot, BackendError> {
        self.robots.get_mut(r).ok_or(BackendError::UnknownRobot(r))
    }
}

impl PhysicsBackend for NativeBackend {
    cojump_core::robot_accessors!("native");

    fn set_state(&mut self, r: usize, q: &[f64], v: &[f64]) -> Result<(), BackendError> {
        let robot = self.robot_mut(r)?;
        check_set_state(&robot.name, &robot.model, q, v)?;
        robot.q.copy_from_slice(q);
        robot.v.copy_from_slice(v);
        Ok(())
    }

    fn set_gravity(&mut self, g: Vec3) {
        self.gravity = g;
        for r in &mut self.robots {
            r.data.gravity = g;
        }
    }

    fn set_dynamics_params(&mut self, r: usize, p: &DynamicsParams) -> Result<(), BackendError> {
        let robot = self.robot_mut(r)?;
        let base = base_inertia_with(&robot.name, &robot.base_inertia, p)?;
        robot.model.set_body_inertia(1, base)?;
        robot.params = *p;
        Ok(())
    }

    fn set_joint_torques(&mut self, r: usize, tau: &[f64]) -> Result<(), BackendError> {
        let robot = self.robot_mut(r)?;
        check_joint_torques(&robot.name, robot.tau.len(), tau)?;
        robot.tau.copy_from_slice(tau);
        Ok(())
    }

    fn set_base_wrench(&mut self, r: usize, wrench: &Force) -> Result<(), BackendError> {
        let robot = self.robot_mut(r)?;
        check_base_wrench(&robot.name, wrench)?;
        robot.wrench = *wrench;
        Ok(())
    }

    fn step(&mut self, dt: f64) -> Result<StepStats, BackendError> {
        check_dt(dt)?;
        step::step(self, dt)
    }

    fn contacts(&self, r: usize) -> &ContactReport {
        &self.robots[r].report
    }

    fn time(&self) -> f64 {
        self.time
    }
}

impl NativeBackend {
    /// Robot `r`'s model, checked.
    pub fn try_model(&self, r: usize) -> Result<&Model, BackendError> {
        Ok(&self.robot(r)?.model)
    }
}

impl NativeBackend {
    /// The contact problem of the last step (empty before the first): for recording
    /// problems, comparing solvers, and debugging.
    pub fn last_contact_problem(&self) -> cojump_core::contact::solver::ContactProblem<'_> {
        self.work.problem()
    }

    /// The impulses the solver returned for the last step, in row order.
    pub fn last_impulses(&self) -> &[f64] {
        self.work.impulses()
    }

    /// Every contact point of the last step (empty before the first) with its force: where
    /// the per-role sums of [`PhysicsBackend::contacts`] come from, for drawing them.
    pub fn last_contact_forces(&self) -> Vec<ContactForce> {
        self.work.contact_forces()
    }
}

/// One contact point of a step and the force on robot `robot` there (the other robot, if
/// any, gets its opposite).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactForce {
    /// The robot the force acts on.
    pub robot: usize,
    /// The other side when it is a robot (`None`: static geometry).
    pub other_robot: Option<usize>,
    /// The contact point, world frame, m.
    pub position: Vec3,
    /// The force on `robot`, world frame, N (impulse / dt).
    pub force: Vec3,
}
