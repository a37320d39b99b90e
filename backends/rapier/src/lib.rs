//! # cojump-rapier
//!
//! A [`PhysicsBackend`] on rapier3d 0.36 (the `rapier3d-f64` build: `Real = f64`, like our
//! models): every robot of a [`Scene`] becomes one reduced-coordinate rapier **multibody**
//! built from the same [`Model`], so the three backends step the same bodies, joints, shapes
//! and torques.
//!
//! ## Mapping
//! * **Bodies.** One rapier rigid body per model body (links on fixed joints are already
//!   merged by the model, so the board is part of the trunk), with the model's mass, centre of
//!   mass and full inertia tensor (`additional_mass_properties`; colliders have zero density).
//! * **Root.** The floating base is the multibody root (rapier's 6-dof free root). rapier
//!   treats the root's generalized linear velocity as the velocity of the root body's *centre
//!   of mass* but integrates it into the root frame's *origin*; the two disagree as soon as the
//!   root turns unless they coincide. So the rapier root frame is the base frame shifted to the
//!   base's centre of mass (same orientation), and [`PhysicsBackend::q`]/[`PhysicsBackend::v`]
//!   convert back to Pinocchio's convention (`q = [p, quat xyzw, joints]`, base velocities in
//!   the base frame at the base origin).
//! * **Joints.** A revolute joint with placement `P` and axis `a` becomes a rapier joint with
//!   `local_frame1 = P·B`, `local_frame2 = B` where `B` turns `e_x` onto `a`, leaving only the
//!   angular x axis free: the child body frame is then exactly the model's joint frame and
//!   rapier's coordinate is the joint angle. Continuous joints are revolute joints without
//!   limits; prismatic joints free the linear x axis the same way. Position limits are rapier
//!   joint-limit constraints.
//! * **Torques** are applied *exactly* as generalized joint forces: joint `k`'s torque `τ`
//!   is a pure couple `+τ a_w` on the child body and `−τ a_w` on the parent body (`a_w` the
//!   joint axis in the world at the start of the step). rapier projects body wrenches through
//!   the multibody Jacobian, `Q = Σ Jᵢᵀ wᵢ`; the angular Jacobian columns of every ancestor dof
//!   are equal for parent and child, so the couple contributes `τ` to dof `k` and nothing to any
//!   other dof. No joint motor is involved (a rapier motor is a velocity constraint whose
//!   force depends on the solver, not a prescribed torque). Prismatic forces are the
//!   corresponding pair of opposite forces along the axis, applied at the child's centre of mass.
//! * **Armature** maps one to one onto rapier's per-dof `Multibody::armature` (added to the
//!   mass-matrix diagonal, as in MuJoCo and in the native backend). URDF joint damping maps to
//!   `Multibody::damping` (rapier integrates it implicitly; rapier's default 0.1 on angular
//!   dofs, the free root's included, is overwritten). Joint Coulomb friction is left at zero,
//!   as in the native backend.
//! * **Contacts.** Primitive colliders (box, sphere, capsule, cylinder; rapier's cylinders lie
//!   along y and are turned onto z). Each robot collides with the static geometry and, through
//!   collision groups, with exactly the links the scene's [`RobotPair`]s list; self-contacts
//!   are off. Friction: rapier has one Coulomb coefficient per collider; we give it the
//!   **static** coefficient of [`DynamicsParams::friction`] (resp. the static geometry's) and
//!   combine the two surfaces by averaging, like the native backend; the dynamic coefficient
//!   is not used (documented gap). Restitution 0. Friction is rapier's per-point Coulomb
//!   model (`FrictionModel::Coulomb`, the model every multibody contact uses anyway); it
//!   holds sticking contacts exactly but a sliding contact feels 0.936 μ N (measured in
//!   tests/contact.rs, independent of substeps and contact stiffness).
//! * **Contact stiffness**: rapier's contacts are soft springs (natural frequency, damping
//!   ratio). At rapier's defaults (30 Hz between bodies, 60 Hz against static geometry) a
//!   loaded contact sinks: a Co-jump jumper rests 2–3 mm below the native backend's. The
//!   backend's defaults are 120 Hz for both ([`RapierSettings`]), which brings every rest
//!   height within 0.4 mm of the native backend.
//! * **Sleeping off** (`can_sleep(false)` on every body): a sleeping island skips its step.
//! * **Contact reports** read each solver contact's normal and tangent impulses (summed by
//!   rapier over its internal substeps) and divide by `dt`.
//!
//! [`RobotPair`]: cojump_core::backend::RobotPair

use cojump_core::backend::{
    base_inertia_with, check_base_wrench, check_dt, check_finite, check_initial_state,
    check_joint_torques, check_set_state, BackendError, BodyRole, ContactReport, DynamicsParams,
    PhysicsBackend, Scene, StepStats,
};
use cojump_core::configuration::base_placement;
use cojump_core::contact::geometry::Collider as CoreCollider;
use cojump_core::kinematics::forward_kinematics;
use cojump_core::model::{JointKind, Shape};
use cojump_core::spatial::{matrix_to_quaternion_xyzw, Force, Inertia, Mat3, Se3, Vec3};
use cojump_core::{Data, Model};

use rapier3d_f64::geometry::NEW_CONTACT_BIT;
use rapier3d_f64::math::{Matrix, Pose, Rotation, Vector};
use rapier3d_f64::prelude as rp;
use rapier3d_f64::utils::OrthonormalBasis;

/// Tunables of the rapier world; the defaults are what the tests validate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RapierSettings {
    /// rapier's solver substeps per [`PhysicsBackend::step`] (its `num_solver_iterations`;
    /// each recomputes the multibody mass matrix and free accelerations).
    pub solver_iterations: usize,
    /// Natural frequency of contacts between two dynamic bodies, Hz. rapier's default (30 Hz)
    /// lets a loaded contact sink: the jumper of a Co-jump stack rests 2–3 mm below the native
    /// backend's on its two soft contact layers (ground, board); 120 Hz brings it within
    /// 0.4 mm (tests/physics.rs) and stays stable at our 5 ms step.
    pub contact_frequency: f64,
    /// Natural frequency of contacts against static geometry, Hz (rapier's default 60; see
    /// [`RapierSettings::contact_frequency`]).
    pub static_contact_frequency: f64,
    /// Damping ratio of both kinds of contact (rapier's default 10).
    pub contact_damping_ratio: f64,
    /// Distance below which a pair makes (speculative) contacts, m (rapier's default 0.02).
    pub prediction_distance: f64,
    /// Cap on the penetration-recovery velocity, m/s (rapier's default 3).
    pub max_corrective_velocity: f64,
}

impl Default for RapierSettings {
    fn default() -> Self {
        RapierSettings {
            solver_iterations: 4,
            contact_frequency: 120.0,
            static_contact_frequency: 120.0,
            contact_damping_ratio: 10.0,
            prediction_distance: 0.02,
            max_corrective_velocity: 3.0,
        }
    }
}

/// Collision-group bit of static geometry.
const GROUP_STATIC: u32 = 1;
/// Collision-group bit shared by every robot collider (they all touch static geometry).
const GROUP_ROBOT: u32 = 2;
/// First collision-group bit handed to a robot pair.
const FIRST_PAIR_BIT: u32 = 2;

/// How a model joint sits in the rapier multibody.
#[derive(Clone, Copy, Debug)]
struct JointMap {
    /// The rapier body moved by the joint.
    body: rp::RigidBodyHandle,
    /// Its link index in the robot's multibody.
    link: usize,
    /// Index of the joint's coordinate in rapier's `coords` (3 = angular x, 0 = linear x).
    axis: usize,
    /// Index of the dof in rapier's generalized velocity.
    dof: usize,
    /// Whether the joint is prismatic (forces instead of torques).
    prismatic: bool,
}

/// A robot collider and where it came from.
#[derive(Clone, Copy, Debug)]
struct GeomMap {
    handle: rp::ColliderHandle,
    /// Body (joint index) carrying it.
    joint: usize,
    role: BodyRole,
}

/// One robot: its model, its rapier handles and the cached state in our conventions.
struct Robot {
    name: String,
    model: Model,
    /// Base inertia as loaded, before dynamics parameters.
    base_inertia: Inertia,
    params: DynamicsParams,
    root: rp::RigidBodyHandle,
    /// Indexed by model joint; `None` for the universe and the free-flyer.
    joints: Vec<Option<JointMap>>,
    /// A lone floating body (no joints): a plain rapier rigid body, no multibody.
    single: bool,
    geoms: Vec<GeomMap>,
    /// Offset of the rapier root frame from the base frame, in the base frame (the base's
    /// centre of mass).
    com: Vec3,
    q: Vec<f64>,
    v: Vec<f64>,
    tau: Vec<f64>,
    wrench: Force,
    report: ContactReport,
    /// Scratch: rapier generalized displacement / velocity, `nv` long.
    scratch: Vec<f64>,
}

/// The rapier backend.
pub struct RapierBackend {
    world: rp::PhysicsWorld,
    robots: Vec<Robot>,
    settings: RapierSettings,
    time: f64,
    /// Scratch copies of every robot's state, for restoring after a failed step.
    saved: Vec<(Vec<f64>, Vec<f64>)>,
}

// ---------------------------------------------------------------------------------------------
// Conversions between core's nalgebra types and rapier's glam types
// ---------------------------------------------------------------------------------------------

fn gv(v: &Vec3) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

fn nv(v: Vector) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
}

fn grot(m: &Mat3) -> Rotation {
    let q = matrix_to_quaternion_xyzw(m);
    Rotation::from_xyzw(q[0], q[1], q[2], q[3]).normalize()
}

fn gpose(x: &Se3) -> Pose {
    Pose::from_parts(gv(&x.translation), grot(&x.rotation))
}

fn gmat(m: &Mat3) -> Matrix {
    Matrix::from_cols(
        Vector::new(m[(0, 0)], m[(1, 0)], m[(2, 0)]),
        Vector::new(m[(0, 1)], m[(1, 1)], m[(2, 1)]),
        Vector::new(m[(0, 2)], m[(1, 2)], m[(2, 2)]),
    )
}

fn scene_error(robot: &str, what: impl core::fmt::Display) -> BackendError {
    BackendError::Scene(format!("robot \"{robot}\": {what}"))
}

/// A rapier shape for one of the model's primitives, with the local rotation that puts
/// rapier's y-axis cylinders onto our z axis.
fn shape_builder(shape: &Shape) -> (rp::ColliderBuilder, Pose) {
    match *shape {
        Shape::Box { half_extents } => (
            rp::ColliderBuilder::cuboid(half_extents.x, half_extents.y, half_extents.z),
            Pose::IDENTITY,
        ),
        Shape::Sphere { radius } => (rp::ColliderBuilder::ball(radius), Pose::IDENTITY),
        Shape::Capsule { radius, length } => (
            rp::ColliderBuilder::capsule_z(0.5 * length, radius),
            Pose::IDENTITY,
        ),
        Shape::Cylinder { radius, length } => (
            rp::ColliderBuilder::cylinder(0.5 * length, radius),
            Pose::from_rotation(Rotation::from_rotation_x(core::f64::consts::FRAC_PI_2)),
        ),
    }
}

fn groups(memberships: u32, filter: u32) -> rp::InteractionGroups {
    rp::InteractionGroups::new(
        rp::Group::from_bits_truncate(memberships),
        rp::Group::from_bits_truncate(filter),
        rp::InteractionTestMode::And,
    )
}

impl RapierBackend {
    /// Builds the world of `scene` with default settings.
    pub fn new(scene: &Scene) -> Result<Self, BackendError> {
        Self::with_settings(scene, RapierSettings::default())
    }

    /// Builds the world of `scene`.
    pub fn with_settings(scene: &Scene, settings: RapierSettings) -> Result<Self, BackendError> {
        let s = &settings;
        let positive = |x: f64| x.is_finite() && x > 0.0;
        let non_negative = |x: f64| x.is_finite() && x >= 0.0;
        let valid = s.solver_iterations > 0
            && positive(s.contact_frequency)
            && positive(s.static_contact_frequency)
            && non_negative(s.contact_damping_ratio)
            && non_negative(s.prediction_distance)
            && positive(s.max_corrective_velocity);
        if !valid {
            return Err(BackendError::Scene(format!(
                "rapier settings out of range: {settings:?}"
            )));
        }
        let g = &scene.gravity;
        if !g.iter().all(|x| x.is_finite()) {
            return Err(BackendError::Scene(format!("gravity is not finite: {g:?}")));
        }
        let mut world = rp::PhysicsWorld::new();
        world.gravity = gv(g);
        let ip = &mut world.integration_parameters;
        ip.num_solver_iterations = s.solver_iterations;
        ip.contact_softness =
            rp::SpringCoefficients::new(s.contact_frequency, s.contact_damping_ratio);
        ip.static_contact_softness =
            rp::SpringCoefficients::new(s.static_contact_frequency, s.contact_damping_ratio);
        ip.normalized_prediction_distance = s.prediction_distance;
        ip.normalized_max_corrective_velocity = s.max_corrective_velocity;
        // Recycling keeps contact points up to 5 cm stale for quasi-static pairs: off, every
        // step recomputes its contacts, like the other backends.
        ip.contact_recycling = false;
        // One Coulomb friction constraint per contact point (rapier's default, `Simplified`,
        // solves one per manifold plus a twist row and reports no per-point friction). Contacts
        // on multibody links always use the per-point model.
        ip.friction_model = rp::FrictionModel::Coulomb;

        // Collision groups: bit 0 static geometry, bit 1 every robot, one bit per robot pair
        // (robot a's colliders and the listed colliders of robot b).
        let npairs = scene.robot_pairs.len();
        if npairs > (32 - FIRST_PAIR_BIT) as usize {
            return Err(BackendError::Scene(format!(
                "{npairs} robot pairs: the rapier backend supports at most {}",
                32 - FIRST_PAIR_BIT
            )));
        }
        for p in &scene.robot_pairs {
            p.check(scene.robots.len()).map_err(BackendError::Scene)?;
        }

        for st in &scene.statics {
            let f = &st.friction;
            let sizes_ok = match st.collider {
                CoreCollider::Plane => true,
                CoreCollider::Sphere { radius } => positive(radius),
                CoreCollider::Box { half_extents } => half_extents.iter().all(|&x| positive(x)),
                CoreCollider::Capsule {
                    radius,
                    half_length,
                }
                | CoreCollider::Cylinder {
                    radius,
                    half_length,
                } => positive(radius) && non_negative(half_length),
            };
            let valid = sizes_ok
                && f.static_mu.is_finite()
                && f.static_mu >= 0.0
                && st.placement.is_finite();
            if !valid {
                return Err(BackendError::Scene(format!(
                    "static geometry \"{}\": sizes must be positive, placement and friction finite, friction ≥ 0",
                    st.name
                )));
            }
            let (builder, local) = match st.collider {
                CoreCollider::Plane => (
                    rp::ColliderBuilder::halfspace(rapier3d_f64::na::Unit::new_unchecked(
                        Vector::Z,
                    )),
                    Pose::IDENTITY,
                ),
                CoreCollider::Sphere { radius } => {
                    (rp::ColliderBuilder::ball(radius), Pose::IDENTITY)
                }
                CoreCollider::Box { half_extents } => (
                    rp::ColliderBuilder::cuboid(half_extents.x, half_extents.y, half_extents.z),
                    Pose::IDENTITY,
                ),
                CoreCollider::Capsule {
                    radius,
                    half_length,
                } => (
                    rp::ColliderBuilder::capsule_z(half_length, radius),
                    Pose::IDENTITY,
                ),
                CoreCollider::Cylinder {
                    radius,
                    half_length,
                } => (
                    rp::ColliderBuilder::cylinder(half_length, radius),
                    Pose::from_rotation(Rotation::from_rotation_x(core::f64::consts::FRAC_PI_2)),
                ),
            };
            let c = builder
                .position(gpose(&st.placement) * local)
                .friction(f.static_mu)
                .friction_combine_rule(rp::CoefficientCombineRule::Average)
                .restitution(0.0)
                .collision_groups(groups(GROUP_STATIC, GROUP_ROBOT))
                .user_data(0)
                .build();
            world.colliders.insert(c);
        }

        let mut robots = Vec::with_capacity(scene.robots.len());
        for (ri, sr) in scene.robots.iter().enumerate() {
            // Pair bits this robot's colliders carry: all of them for pairs where it is `a`,
            // the listed links' for pairs where it is `b`.
            let mut as_a = 0u32;
            let mut as_b: Vec<(u32, &[String])> = Vec::new();
            for (k, p) in scene.robot_pairs.iter().enumerate() {
                let bit = 1u32 << (FIRST_PAIR_BIT as usize + k);
                if p.a == ri {
                    as_a |= bit;
                }
                if p.b == ri {
                    as_b.push((bit, &p.b_links));
                }
            }
            for (_, links) in &as_b {
                if !links.is_empty() && !sr.model.geometries.iter().any(|g| links.contains(&g.link))
                {
                    return Err(scene_error(
                        &sr.name,
                        format!("has no collision shape on links {links:?}"),
                    ));
                }
            }
            let robot = build_robot(&mut world, sr, ri, as_a, &as_b)?;
            robots.push(robot);
        }

        let saved = robots.iter().map(|r| (r.q.clone(), r.v.clone())).collect();
        let mut b = RapierBackend {
            world,
            robots,
            settings,
            time: 0.0,
            saved,
        };
        for (i, sr) in scene.robots.iter().enumerate() {
            b.set_state(i, &sr.q, &sr.v)?;
        }
        Ok(b)
    }

    /// The settings in use.
    pub fn settings(&self) -> &RapierSettings {
        &self.settings
    }

    /// Robot `r`'s model, checked.
    pub fn try_model(&self, r: usize) -> Result<&Model, BackendError> {
        Ok(&self.robot(r)?.model)
    }

    /// Robot `r`'s current dynamics parameters.
    pub fn dynamics_params(&self, r: usize) -> Result<&DynamicsParams, BackendError> {
        Ok(&self.robot(r)?.params)
    }

    fn robot(&self, r: usize) -> Result<&Robot, BackendError> {
        self.robots.get(r).ok_or(BackendError::UnknownRobot(r))
    }

    /// Writes robot `r`'s cached `q`, `v` into its rapier multibody.
    fn push_state(&mut self, r: usize) -> Result<(), BackendError> {
        let robot = &mut self.robots[r];
        let world = &mut self.world;
        let x = base_placement(&robot.q[0..7]);
        let rot = x.rotation;
        // Root frame at the base centre of mass.
        let root_pose = Pose::from_parts(gv(&(x.translation + rot * robot.com)), grot(&rot));
        // The root's velocity: its centre of mass (= rapier root origin) and the world angular
        // velocity.
        let w = rot * Vec3::new(robot.v[3], robot.v[4], robot.v[5]);
        let v_origin = rot * Vec3::new(robot.v[0], robot.v[1], robot.v[2]);
        let v_com = v_origin + w.cross(&(rot * robot.com));
        if robot.single {
            let b = &mut world.bodies[robot.root];
            b.set_position(root_pose, true);
            b.set_linvel(gv(&v_com), true);
            b.set_angvel(gv(&w), true);
            return Ok(());
        }
        let link = *world
            .multibody_joints
            .rigid_body_link(robot.root)
            .ok_or_else(|| scene_error(&robot.name, "multibody lost its root"))?;
        world.bodies[robot.root].set_position(root_pose, true);
        let mb = world
            .multibody_joints
            .get_multibody_mut(link.multibody)
            .ok_or_else(|| scene_error(&robot.name, "multibody lost"))?;
        // Joint coordinates: rapier only offers displacements, so displace by the difference.
        let disp = &mut robot.scratch;
        disp.iter_mut().for_each(|d| *d = 0.0);
        for (j, jm) in robot.joints.iter().enumerate() {
            if let Some(jm) = jm {
                let Some(l) = mb.link(jm.link) else {
                    return Err(scene_error(&robot.name, "multibody link lost"));
                };
                let current = l.joint.coords()[jm.axis];
                disp[jm.dof] = robot.q[robot.model.joints[j].idx_q] - current;
            }
        }
        if mb.ndofs() != disp.len() {
            return Err(scene_error(
                &robot.name,
                format!(
                    "rapier multibody has {} dofs, model {}",
                    mb.ndofs(),
                    disp.len()
                ),
            ));
        }
        mb.apply_displacements(disp);
        let mut gvel = mb.generalized_velocity_mut();
        for k in 0..3 {
            gvel[k] = v_com[k];
            gvel[3 + k] = w[k];
        }
        for (j, jm) in robot.joints.iter().enumerate() {
            if let Some(jm) = jm {
                gvel[jm.dof] = robot.v[robot.model.joints[j].idx_v];
            }
        }
        mb.forward_kinematics(&world.bodies, true);
        mb.update_rigid_bodies(&mut world.bodies, true);
        Ok(())
    }

    /// Reads robot `r`'s state from rapier into the cached `q`, `v`.
    fn pull_state(&mut self, r: usize) {
        let robot = &mut self.robots[r];
        let world = &self.world;
        let pose = *world.bodies[robot.root].position();
        let rot = pose.rotation;
        let rmat = {
            let m = Matrix::from_quat(rot);
            Mat3::new(
                m.x_axis.x, m.y_axis.x, m.z_axis.x, m.x_axis.y, m.y_axis.y, m.z_axis.y, m.x_axis.z,
                m.y_axis.z, m.z_axis.z,
            )
        };
        let p = nv(pose.translation) - rmat * robot.com;
        robot.q[0..3].copy_from_slice(p.as_slice());
        // Keep the quaternion's sign continuous with the previous one.
        let mut quat = [rot.x, rot.y, rot.z, rot.w];
        let dot: f64 = (0..4).map(|k| quat[k] * robot.q[3 + k]).sum();
        if dot < 0.0 {
            quat.iter_mut().for_each(|c| *c = -*c);
        }
        robot.q[3..7].copy_from_slice(&quat);
        let mb = match world.multibody_joints.rigid_body_link(robot.root) {
            Some(link) if !robot.single => world.multibody_joints.get_multibody(link.multibody),
            _ => None,
        };
        let (v_com, w) = match mb {
            Some(mb) => {
                let g = mb.generalized_velocity();
                (Vec3::new(g[0], g[1], g[2]), Vec3::new(g[3], g[4], g[5]))
            }
            None => {
                let b = &world.bodies[robot.root];
                (nv(b.linvel()), nv(b.angvel()))
            }
        };
        let v_origin = v_com - w.cross(&(rmat * robot.com));
        let vb = rmat.transpose() * v_origin;
        let wb = rmat.transpose() * w;
        robot.v[0..3].copy_from_slice(vb.as_slice());
        robot.v[3..6].copy_from_slice(wb.as_slice());
        let Some(mb) = mb else { return };
        let gvel = mb.generalized_velocity();
        for (j, jm) in robot.joints.iter().enumerate() {
            if let Some(jm) = jm {
                let joint = &robot.model.joints[j];
                robot.v[joint.idx_v] = gvel[jm.dof];
                if let Some(l) = mb.link(jm.link) {
                    robot.q[joint.idx_q] = l.joint.coords()[jm.axis];
                }
            }
        }
    }

    /// Applies the stored torques and base wrenches as rapier body forces for the next step.
    fn apply_forces(&mut self) {
        let world = &mut self.world;
        // rapier keeps user forces and torques until cleared (and `reset_forces` leaves the
        // torques).
        for robot in &self.robots {
            for jm in robot.joints.iter().flatten() {
                let b = &mut world.bodies[jm.body];
                b.reset_forces(true);
                b.reset_torques(true);
            }
            let b = &mut world.bodies[robot.root];
            b.reset_forces(true);
            b.reset_torques(true);
        }
        for robot in &self.robots {
            let m = &robot.model;
            for (j, jm) in robot.joints.iter().enumerate() {
                let Some(jm) = jm else { continue };
                let joint = &m.joints[j];
                let tau = robot.tau[joint.idx_v - 6];
                if tau == 0.0 {
                    continue;
                }
                let child = &world.bodies[jm.body];
                // The joint axis is fixed in the child body frame (= the joint frame).
                let axis_w = child.position().rotation * gv(&joint.axis);
                let parent = if joint.parent == 1 {
                    robot.root
                } else {
                    match robot.joints[joint.parent] {
                        Some(p) => p.body,
                        None => robot.root,
                    }
                };
                if jm.prismatic {
                    let f = axis_w * tau;
                    world.bodies[jm.body].add_force(f, true);
                    // The reaction at the same world point keeps the pair a pure joint force.
                    let point = world.bodies[jm.body].center_of_mass();
                    world.bodies[parent].add_force_at_point(-f, point, true);
                } else {
                    let t = axis_w * tau;
                    world.bodies[jm.body].add_torque(t, true);
                    world.bodies[parent].add_torque(-t, true);
                }
            }
            let w = &robot.wrench;
            if w.linear != Vec3::zeros() || w.angular != Vec3::zeros() {
                let x = base_placement(&robot.q[0..7]);
                let root = &mut world.bodies[robot.root];
                root.add_force_at_point(gv(&w.linear), gv(&x.translation), true);
                root.add_torque(gv(&w.angular), true);
            }
        }
    }

    /// Sums the contact impulses of the last step into the per-robot reports.
    fn collect_contacts(&mut self, dt: f64) -> usize {
        for r in &mut self.robots {
            r.report.clear();
        }
        let mut count = 0;
        let world = &self.world;
        for pair in world.narrow_phase.contact_pairs() {
            let side = |h: rp::ColliderHandle| -> Option<(usize, usize)> {
                let ud = world.colliders.get(h)?.user_data;
                if ud == 0 {
                    return None;
                }
                let robot = ((ud >> 64) as usize).checked_sub(1)?;
                let geom = (ud & 0xffff_ffff) as usize;
                Some((robot, geom))
            };
            let (s1, s2) = (side(pair.collider1), side(pair.collider2));
            if s1.is_none() && s2.is_none() {
                continue;
            }
            for manifold in pair.solver_manifolds() {
                // rapier's generic (multibody) contact constraint: force direction on body 1
                // is −normal, tangents from the same deterministic basis.
                let dir1 = -manifold.data.normal;
                let t1 = dir1.orthonormal_vector();
                let t2 = dir1.cross(t1);
                for sc in manifold.data.solver_contacts.iter() {
                    let cid = (sc.contact_id[0] & !NEW_CONTACT_BIT) as usize;
                    let Some(pt) = manifold.points.get(cid) else {
                        continue;
                    };
                    let d = &pt.data;
                    if d.impulse <= 0.0 {
                        continue;
                    }
                    count += 1;
                    let f1 =
                        (dir1 * d.impulse + t1 * d.tangent_impulse.x + t2 * d.tangent_impulse.y)
                            / dt;
                    let f1 = nv(f1);
                    for (s, f) in [(s1, f1), (s2, -f1)] {
                        if let Some((r, g)) = s {
                            if let Some(robot) = self.robots.get_mut(r) {
                                if let Some(gm) = robot.geoms.get(g) {
                                    let (joint, role) = (gm.joint, gm.role);
                                    robot.report.add(joint, role, f);
                                }
                            }
                        }
                    }
                }
            }
        }
        count
    }
}

/// Builds one robot's multibody and colliders in `world`.
fn build_robot(
    world: &mut rp::PhysicsWorld,
    sr: &cojump_core::backend::SceneRobot,
    index: usize,
    pair_bits_all: u32,
    pair_bits_links: &[(u32, &[String])],
) -> Result<Robot, BackendError> {
    let m0 = &sr.model;
    let name = &sr.name;
    if !m0.is_floating() {
        return Err(scene_error(name, "needs a floating base"));
    }
    check_initial_state(sr)?;
    if m0.geometries.len() >= 1 << 32 {
        return Err(scene_error(name, "too many collision shapes"));
    }
    let mut model = m0.clone();
    let base_inertia = m0.bodies[1].inertia;
    let base = base_inertia_with(name, &base_inertia, &sr.params)?;
    model.set_body_inertia(1, base)?;
    let com = base.com;
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &sr.q)?;

    let root_shift = Se3::from_translation(-com);
    let body_builder = |pose: Pose, inertia: &Inertia, com: Vec3| {
        rp::RigidBodyBuilder::dynamic()
            .pose(pose)
            .can_sleep(false)
            .linear_damping(0.0)
            .angular_damping(0.0)
            .additional_mass_properties(rp::MassProperties::with_inertia_matrix(
                gv(&com),
                inertia.mass,
                gmat(&inertia.inertia_com),
            ))
    };
    // Root: the base frame moved to the base's centre of mass.
    let x_root = data.x_world_joint[1].compose(&Se3::from_translation(com));
    let root = world
        .bodies
        .insert(body_builder(gpose(&x_root), &base, Vec3::zeros()));
    let mut joints: Vec<Option<JointMap>> = vec![None; model.njoints()];
    let mut bodies: Vec<rp::RigidBodyHandle> = vec![root; model.njoints()];
    for j in 2..model.njoints() {
        let joint = &model.joints[j];
        let (locked, axis) = match joint.kind {
            JointKind::Revolute | JointKind::Continuous => {
                (rp::JointAxesMask::LOCKED_REVOLUTE_AXES, 3)
            }
            JointKind::Prismatic => (rp::JointAxesMask::LOCKED_PRISMATIC_AXES, 0),
            other => {
                return Err(scene_error(
                    name,
                    format!(
                        "joint \"{}\": a {} joint below the root",
                        joint.name,
                        other.name()
                    ),
                ))
            }
        };
        let body = &model.bodies[j];
        let h = world.bodies.insert(body_builder(
            gpose(&data.x_world_joint[j]),
            &body.inertia,
            body.inertia.com,
        ));
        bodies[j] = h;
        let b = Rotation::from_rotation_arc(Vector::X, gv(&joint.axis).normalize());
        let placement = if joint.parent == 1 {
            root_shift.compose(&joint.placement)
        } else {
            joint.placement
        };
        let mut builder = rp::GenericJointBuilder::new(locked)
            .local_frame1(gpose(&placement) * Pose::from_rotation(b))
            .local_frame2(Pose::from_rotation(b))
            .contacts_enabled(false);
        let lim = &joint.limits;
        if joint.kind != JointKind::Continuous && lim.lower.is_finite() && lim.upper.is_finite() {
            let ax = if axis == 3 {
                rp::JointAxis::AngX
            } else {
                rp::JointAxis::LinX
            };
            builder = builder.limits(ax, [lim.lower, lim.upper]);
        }
        let parent = bodies[joint.parent];
        world
            .multibody_joints
            .insert(parent, h, builder.build(), true)
            .ok_or_else(|| scene_error(name, format!("rapier refused joint \"{}\"", joint.name)))?;
        joints[j] = Some(JointMap {
            body: h,
            link: 0,
            axis,
            dof: 0,
            prismatic: joint.kind == JointKind::Prismatic,
        });
    }

    // Colliders, tagged with (robot + 1, geometry index).
    let mut geoms = Vec::with_capacity(model.geometries.len());
    let root_link = model.bodies[1].name.clone();
    for (gi, g) in model.geometries.iter().enumerate() {
        let (builder, local) = shape_builder(&g.shape);
        let placement = if g.parent_joint == 1 {
            root_shift.compose(&g.placement)
        } else {
            g.placement
        };
        let mut member = GROUP_ROBOT | pair_bits_all;
        let mut filter = GROUP_STATIC | pair_bits_all;
        for (bit, links) in pair_bits_links {
            if links.is_empty() || links.contains(&g.link) {
                member |= bit;
                filter |= bit;
            }
        }
        let c = builder
            .position(gpose(&placement) * local)
            .density(0.0)
            .friction(sr.params.friction.static_mu)
            .friction_combine_rule(rp::CoefficientCombineRule::Average)
            .restitution(0.0)
            .collision_groups(groups(member, filter))
            .user_data(((index as u128 + 1) << 64) | gi as u128)
            .build();
        let parent = bodies[g.parent_joint.max(1)];
        let handle = world
            .colliders
            .insert_with_parent(c, parent, &mut world.bodies);
        geoms.push(GeomMap {
            handle,
            joint: g.parent_joint,
            role: BodyRole::of_link(&g.link, &root_link),
        });
    }

    // The multibody: no self-contacts, our damping and armature, dof indices.
    for jm in joints.iter_mut().flatten() {
        jm.link = world
            .multibody_joints
            .rigid_body_link(jm.body)
            .map(|l| l.id)
            .ok_or_else(|| scene_error(name, "multibody link lost"))?;
    }
    let nv = model.nv;
    let njoints = model.njoints();
    let single = njoints == 2;
    let mut robot = Robot {
        name: name.clone(),
        base_inertia,
        params: sr.params,
        root,
        joints,
        single,
        geoms,
        com,
        q: sr.q.clone(),
        v: sr.v.clone(),
        tau: vec![0.0; nv - 6],
        wrench: Force::ZERO,
        report: ContactReport::new(njoints),
        scratch: vec![0.0; nv],
        model,
    };
    if single {
        return Ok(robot);
    }
    let Robot {
        ref model,
        ref mut joints,
        ..
    } = robot;
    let link = *world
        .multibody_joints
        .rigid_body_link(root)
        .ok_or_else(|| scene_error(name, "rapier built no multibody"))?;
    let mb = world
        .multibody_joints
        .get_multibody_mut(link.multibody)
        .ok_or_else(|| scene_error(name, "rapier built no multibody"))?;
    mb.set_self_contacts_enabled(false);
    if mb.ndofs() != model.nv {
        return Err(scene_error(
            name,
            format!(
                "rapier multibody has {} dofs, model {}",
                mb.ndofs(),
                model.nv
            ),
        ));
    }
    mb.damping_mut().fill(0.0);
    mb.armature_mut().fill(0.0);
    mb.frictions_mut().fill(0.0);
    for j in 2..model.njoints() {
        if let Some(jm) = joints[j].as_mut() {
            let l = mb
                .link(jm.link)
                .ok_or_else(|| scene_error(name, "multibody link lost"))?;
            jm.dof = l.assembly_id();
            if jm.dof >= model.nv {
                return Err(scene_error(name, "multibody dof out of range"));
            }
            mb.damping_mut()[jm.dof] = model.joints[j].damping;
            mb.armature_mut()[jm.dof] = model.joints[j].armature;
        }
    }
    Ok(robot)
}

impl PhysicsBackend for RapierBackend {
    cojump_core::robot_accessors!("rapier");

    fn set_state(&mut self, r: usize, q: &[f64], v: &[f64]) -> Result<(), BackendError> {
        let robot = self
            .robots
            .get_mut(r)
            .ok_or(BackendError::UnknownRobot(r))?;
        check_set_state(&robot.name, &robot.model, q, v)?;
        robot.q.copy_from_slice(q);
        robot.v.copy_from_slice(v);
        // Unit quaternion exactly (check_state allows 1e-6).
        let n = robot.q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
        robot.q[3..7].iter_mut().for_each(|x| *x /= n);
        self.push_state(r)?;
        self.pull_state(r);
        Ok(())
    }

    fn set_gravity(&mut self, g: Vec3) {
        self.world.gravity = gv(&g);
    }

    fn set_dynamics_params(&mut self, r: usize, p: &DynamicsParams) -> Result<(), BackendError> {
        let robot = self
            .robots
            .get_mut(r)
            .ok_or(BackendError::UnknownRobot(r))?;
        let base = base_inertia_with(&robot.name, &robot.base_inertia, p)?;
        robot.model.set_body_inertia(1, base)?;
        let world = &mut self.world;
        robot.com = base.com;
        world.bodies[robot.root].set_additional_mass_properties(
            rp::MassProperties::with_inertia_matrix(
                Vector::ZERO,
                base.mass,
                gmat(&base.inertia_com),
            ),
            true,
        );
        let root_shift = Se3::from_translation(-base.com);
        // Colliders of the base and joints below it follow the moved root frame.
        for (gi, gm) in robot.geoms.iter().enumerate() {
            let g = &robot.model.geometries[gi];
            let Some(c) = world.colliders.get_mut(gm.handle) else {
                continue;
            };
            c.set_friction(p.friction.static_mu);
            if gm.joint == 1 {
                let (_, local) = shape_builder(&g.shape);
                c.set_position_wrt_parent(gpose(&root_shift.compose(&g.placement)) * local);
            }
        }
        for j in 2..robot.model.njoints() {
            let joint = &robot.model.joints[j];
            if joint.parent != 1 {
                continue;
            }
            let Some(jm) = robot.joints[j] else { continue };
            let lid = jm.link;
            let link = *world
                .multibody_joints
                .rigid_body_link(robot.root)
                .ok_or_else(|| scene_error(&robot.name, "multibody lost its root"))?;
            let mb = world
                .multibody_joints
                .get_multibody_mut(link.multibody)
                .ok_or_else(|| scene_error(&robot.name, "multibody lost"))?;
            let l = mb
                .link_mut(lid)
                .ok_or_else(|| scene_error(&robot.name, "multibody link lost"))?;
            let b = l.joint.data.local_frame2.rotation;
            l.joint.data.local_frame1 =
                gpose(&root_shift.compose(&joint.placement)) * Pose::from_rotation(b);
        }
        robot.params = *p;
        // Keep the base where it was: re-place the moved root frame.
        self.push_state(r)?;
        Ok(())
    }

    fn set_joint_torques(&mut self, r: usize, tau: &[f64]) -> Result<(), BackendError> {
        let robot = self
            .robots
            .get_mut(r)
            .ok_or(BackendError::UnknownRobot(r))?;
        check_joint_torques(&robot.name, robot.tau.len(), tau)?;
        robot.tau.copy_from_slice(tau);
        Ok(())
    }

    fn set_base_wrench(&mut self, r: usize, wrench: &Force) -> Result<(), BackendError> {
        let robot = self
            .robots
            .get_mut(r)
            .ok_or(BackendError::UnknownRobot(r))?;
        check_base_wrench(&robot.name, wrench)?;
        robot.wrench = *wrench;
        Ok(())
    }

    fn step(&mut self, dt: f64) -> Result<StepStats, BackendError> {
        check_dt(dt)?;
        for (r, (q, v)) in self.robots.iter().zip(self.saved.iter_mut()) {
            q.copy_from_slice(&r.q);
            v.copy_from_slice(&r.v);
        }
        self.world.integration_parameters.dt = dt;
        self.apply_forces();
        self.world.step();
        for r in 0..self.robots.len() {
            self.pull_state(r);
        }
        let bad = self.robots.iter().find_map(|r| {
            check_finite(&r.name, "q", &r.q)
                .and_then(|_| check_finite(&r.name, "v", &r.v))
                .err()
        });
        if let Some(e) = bad {
            for r in 0..self.robots.len() {
                let (q, v) = &self.saved[r];
                self.robots[r].q.copy_from_slice(q);
                self.robots[r].v.copy_from_slice(v);
                // Best effort: the state was valid before the step.
                let _ = self.push_state(r);
            }
            return Err(e);
        }
        self.time += dt;
        let contacts = self.collect_contacts(dt);
        Ok(StepStats {
            contacts,
            rows: 3 * contacts,
            solver_iterations: self.settings.solver_iterations,
            // rapier reports no residual.
            solver_residual: 0.0,
        })
    }

    fn contacts(&self, r: usize) -> &ContactReport {
        &self.robots[r].report
    }

    fn time(&self) -> f64 {
        self.time
    }
}
