//! [`MujocoBackend`]: the generated MJCF loaded by libmujoco and stepped through mujoco-rs's
//! raw C bindings (feature `ffi`).
//!
//! Per [`PhysicsBackend::step`] of `dt`: MuJoCo's timestep is set to `dt` (split into equal
//! substeps no longer than [`MujocoSettings::max_substep`]); before each substep the base
//! wrenches are moved from the base origin to each base's centre of mass (`xfrc_applied`);
//! after it the state is read back in the project's convention and the contact forces of
//! that substep (`mj_contactForce`) are summed by role, averaged over the substeps.

use std::ffi::{c_char, c_int, CStr, CString};
use std::mem::MaybeUninit;

use cojump_core::backend::{
    base_inertia_with, check_base_wrench, check_dt, check_initial_state, check_joint_torques,
    check_set_state, BackendError, BodyRole, ContactReport, DynamicsParams, Friction,
    PhysicsBackend, Scene, StepStats,
};
use cojump_core::model::JointKind;
use cojump_core::spatial::{quaternion_xyzw_to_matrix, Force, Inertia, Mat3, Vec3};
use cojump_core::{CoreError, Model};
use mujoco_rs::mujoco_c as ffi;

use crate::mjcf::{self, GeomRef, MjcfOptions, PairInfo};

/// Settings of a [`MujocoBackend`].
#[derive(Clone, Debug, PartialEq)]
pub struct MujocoSettings {
    /// How the scene is written as MJCF (integrator, cones, contact softness).
    pub mjcf: MjcfOptions,
    /// Longest MuJoCo timestep, s: a `step(dt)` with a larger `dt` runs
    /// `ceil(dt / max_substep)` equal substeps.
    pub max_substep: f64,
}

impl Default for MujocoSettings {
    fn default() -> Self {
        MujocoSettings {
            mjcf: MjcfOptions::default(),
            max_substep: cojump_core::backend::DEFAULT_DT,
        }
    }
}

/// Owns a model and its data; frees both on drop.
struct Raw {
    m: *mut ffi::mjModel,
    d: *mut ffi::mjData,
}

impl Drop for Raw {
    fn drop(&mut self) {
        // SAFETY: both pointers came from mj_loadXML / mj_makeData, are non-null and are
        // freed exactly once, data first.
        unsafe {
            ffi::mj_deleteData(self.d);
            ffi::mj_deleteModel(self.m);
        }
    }
}

/// What a MuJoCo geom belongs to.
#[derive(Clone, Copy, Debug)]
enum Owner {
    Static,
    Robot {
        robot: usize,
        joint: usize,
        role: BodyRole,
    },
}

/// One robot's addresses in the MuJoCo model and its state in the project's convention.
struct RobotMap {
    name: String,
    model: Model,
    base_inertia: Inertia,
    params: DynamicsParams,
    q: Vec<f64>,
    v: Vec<f64>,
    tau: Vec<f64>,
    wrench: Force,
    report: ContactReport,
    /// `report.points` before the current substep's contacts.
    points_before: usize,
    /// qpos / qvel address of the free joint.
    free_q: usize,
    free_v: usize,
    /// Per 1-dof joint in model `v` order: qpos address, dof address, actuator id.
    joint_q: Vec<usize>,
    joint_v: Vec<usize>,
    ctrl: Vec<usize>,
    /// MuJoCo id of the base body and its loaded mass, centre of mass, principal inertia.
    root_body: usize,
    mass0: f64,
    ipos0: [f64; 3],
    inertia0: [f64; 3],
}

/// The MuJoCo backend.
///
/// ```no_run
/// use cojump_core::backend::PhysicsBackend;
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let go1 = cojump_core::Model::from_urdf_file("robots/go1.urdf")?;
/// let stance = cojump_core::scenes::default_stance("go1");
/// let scene = cojump_core::scenes::standing(go1, &stance)?;
/// let mut sim = cojump_mujoco::MujocoBackend::new(&scene)?;
/// sim.step(0.005)?;
/// # Ok(()) }
/// ```
pub struct MujocoBackend {
    raw: Raw,
    robots: Vec<RobotMap>,
    owners: Vec<Owner>,
    pairs: Vec<PairInfo>,
    static_friction: Vec<Friction>,
    settings: MujocoSettings,
    xml: String,
    qpos_backup: Vec<f64>,
    qvel_backup: Vec<f64>,
    warm_backup: Vec<f64>,
    /// Scratch of `nv` for accelerations.
    qacc: Vec<f64>,
}

// SAFETY: the model and data are owned exclusively by this value and MuJoCo keeps no
// thread-local state tied to them; moving them to another thread is sound.
unsafe impl Send for MujocoBackend {}

/// The linked library's version string.
pub fn linked_version() -> String {
    // SAFETY: mj_versionString returns a static NUL-terminated string.
    unsafe { CStr::from_ptr(ffi::mj_versionString()) }
        .to_string_lossy()
        .into_owned()
}

/// MuJoCo's default log handler writes every warning to `MUJOCO_LOG.TXT` in the working
/// directory as well as to the console; keep the console only (once per process).
fn quiet_log_file() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        use mujoco_rs::wrappers::mj_logging::{log_config, set_log_config};
        let mut config = log_config();
        config.set_logto_file(false);
        // SAFETY: runs once, before this crate has made any MuJoCo model (the only MuJoCo
        // items of the process unless the caller uses mujoco-rs directly).
        unsafe { set_log_config(config) };
    });
}

fn scene_err(msg: impl Into<String>) -> BackendError {
    BackendError::Scene(msg.into())
}

/// `y = R x` for a 3×3 matrix.
fn rot(r: &Mat3, x: [f64; 3]) -> Vec3 {
    r * Vec3::new(x[0], x[1], x[2])
}

impl MujocoBackend {
    /// Builds the world of `scene` with default settings.
    pub fn new(scene: &Scene) -> Result<Self, BackendError> {
        Self::with_settings(scene, MujocoSettings::default())
    }

    /// Builds the world of `scene`: generates its MJCF, loads it, maps every robot's
    /// coordinates, geoms and motors by name, and sets the initial state and parameters.
    pub fn with_settings(scene: &Scene, settings: MujocoSettings) -> Result<Self, BackendError> {
        if !(settings.max_substep.is_finite() && settings.max_substep > 0.0) {
            return Err(scene_err(format!(
                "max_substep must be positive, got {}",
                settings.max_substep
            )));
        }
        quiet_log_file();
        let version = linked_version();
        if version != crate::MUJOCO_VERSION {
            return Err(scene_err(format!(
                "libmujoco {version} is loaded but cojump-mujoco needs {}: run \
                 scripts/setup-mujoco.sh and put its lib folder first on LD_LIBRARY_PATH",
                crate::MUJOCO_VERSION
            )));
        }
        for r in &scene.robots {
            check_initial_state(r)?;
        }
        let doc = mjcf::generate(scene, &settings.mjcf).map_err(|e| scene_err(e.to_string()))?;
        let raw = load(&doc.xml)?;
        // SAFETY: `raw.m` is a valid model for the life of `raw`.
        let m = unsafe { &*raw.m };
        let id = |ty: ffi::mjtObj, name: &str| -> Result<usize, BackendError> {
            let c = CString::new(name).map_err(|_| scene_err("MJCF name with a NUL"))?;
            // SAFETY: valid model pointer and NUL-terminated name.
            let i = unsafe { ffi::mj_name2id(raw.m, ty as c_int, c.as_ptr()) };
            usize::try_from(i).map_err(|_| {
                scene_err(format!(
                    "MuJoCo lost element \"{name}\" of the generated MJCF"
                ))
            })
        };
        let ngeom = m.ngeom as usize;
        let mut owners = vec![Owner::Static; ngeom];
        let mut robots = Vec::with_capacity(scene.robots.len());
        for (ri, r) in scene.robots.iter().enumerate() {
            let model = &r.model;
            let free = id(ffi::mjtObj::mjOBJ_JOINT, &mjcf::joint_name(ri, 1))?;
            // SAFETY: `free` < njnt (returned by mj_name2id); address arrays have njnt entries.
            let (free_q, free_v) = unsafe {
                (
                    *m.jnt_qposadr.add(free) as usize,
                    *m.jnt_dofadr.add(free) as usize,
                )
            };
            let n1 = model.nv - 6;
            let (mut joint_q, mut joint_v, mut ctrl) = (vec![0; n1], vec![0; n1], vec![0; n1]);
            for j in model.first_joint_index()..model.njoints() {
                let joint = &model.joints[j];
                if joint.kind == JointKind::FreeFlyer {
                    continue;
                }
                let k = joint.idx_v - 6;
                let jid = id(ffi::mjtObj::mjOBJ_JOINT, &mjcf::joint_name(ri, j))?;
                // SAFETY: as above.
                unsafe {
                    joint_q[k] = *m.jnt_qposadr.add(jid) as usize;
                    joint_v[k] = *m.jnt_dofadr.add(jid) as usize;
                }
                ctrl[k] = id(ffi::mjtObj::mjOBJ_ACTUATOR, &mjcf::actuator_name(ri, j))?;
            }
            let root = model.bodies[1].name.clone();
            for (gi, g) in model.geometries.iter().enumerate() {
                let gid = id(
                    ffi::mjtObj::mjOBJ_GEOM,
                    &mjcf::geom_name(GeomRef::Robot(ri, gi)),
                )?;
                owners[gid] = Owner::Robot {
                    robot: ri,
                    joint: g.parent_joint,
                    role: BodyRole::of_link(&g.link, &root),
                };
            }
            let root_body = id(ffi::mjtObj::mjOBJ_BODY, &mjcf::body_name(ri, 1))?;
            // SAFETY: body arrays have nbody (×3) entries and root_body < nbody.
            let (mass0, ipos0, inertia0) = unsafe {
                let ip = m.body_ipos.add(3 * root_body);
                let it = m.body_inertia.add(3 * root_body);
                (
                    *m.body_mass.add(root_body),
                    [*ip, *ip.add(1), *ip.add(2)],
                    [*it, *it.add(1), *it.add(2)],
                )
            };
            robots.push(RobotMap {
                name: r.name.clone(),
                base_inertia: model.bodies[1].inertia,
                params: DynamicsParams::default(),
                q: r.q.clone(),
                v: r.v.clone(),
                tau: vec![0.0; n1],
                wrench: Force::ZERO,
                report: ContactReport::new(model.njoints()),
                points_before: 0,
                free_q,
                free_v,
                joint_q,
                joint_v,
                ctrl,
                root_body,
                mass0,
                ipos0,
                inertia0,
                model: model.clone(),
            });
        }
        for s in 0..scene.statics.len() {
            id(
                ffi::mjtObj::mjOBJ_GEOM,
                &mjcf::geom_name(GeomRef::Static(s)),
            )?;
        }
        if m.npair as usize != doc.pairs.len() {
            return Err(scene_err(format!(
                "MuJoCo made {} contact pairs of the {} generated",
                m.npair,
                doc.pairs.len()
            )));
        }
        let (nq, nv) = (m.nq as usize, m.nv as usize);
        let mut b = MujocoBackend {
            raw,
            robots,
            owners,
            pairs: doc.pairs,
            static_friction: scene.statics.iter().map(|s| s.friction).collect(),
            settings,
            xml: doc.xml,
            qpos_backup: vec![0.0; nq],
            qvel_backup: vec![0.0; nv],
            warm_backup: vec![0.0; nv],
            qacc: vec![0.0; nv],
        };
        for (i, r) in scene.robots.iter().enumerate() {
            b.apply_params(i, &r.params, false)?;
        }
        b.refresh_constants();
        for (i, r) in scene.robots.iter().enumerate() {
            b.set_state(i, &r.q, &r.v)?;
        }
        Ok(b)
    }

    /// The MJCF document MuJoCo loaded.
    pub fn mjcf(&self) -> &str {
        &self.xml
    }

    /// The settings in use.
    pub fn settings(&self) -> &MujocoSettings {
        &self.settings
    }

    fn robot(&self, r: usize) -> Result<&RobotMap, BackendError> {
        self.robots.get(r).ok_or(BackendError::UnknownRobot(r))
    }

    fn m(&self) -> &ffi::mjModel {
        // SAFETY: valid for the life of self.
        unsafe { &*self.raw.m }
    }

    fn d(&self) -> &ffi::mjData {
        // SAFETY: valid for the life of self.
        unsafe { &*self.raw.d }
    }

    /// A mutable slice over an `mjData` array of `len` numbers.
    ///
    /// # Safety
    /// `ptr` must be an `mjData`/`mjModel` array of at least `len` entries owned by `self`.
    unsafe fn arr<'a>(ptr: *mut f64, len: usize) -> &'a mut [f64] {
        // SAFETY: guaranteed by the caller.
        unsafe { std::slice::from_raw_parts_mut(ptr, len) }
    }

    /// Writes robot `r`'s cached `(q, v)` into `qpos` / `qvel` (MuJoCo convention).
    fn write_state(&mut self, r: usize) {
        let (nq, nv) = (self.m().nq as usize, self.m().nv as usize);
        let d = self.d();
        // SAFETY: qpos has nq and qvel nv entries.
        let (qpos, qvel) = unsafe { (Self::arr(d.qpos, nq), Self::arr(d.qvel, nv)) };
        let rb = &self.robots[r];
        let (q, v) = (&rb.q, &rb.v);
        let (a, b) = (rb.free_q, rb.free_v);
        qpos[a..a + 3].copy_from_slice(&q[0..3]);
        // (x, y, z, w) → (w, x, y, z)
        qpos[a + 3] = q[6];
        qpos[a + 4] = q[3];
        qpos[a + 5] = q[4];
        qpos[a + 6] = q[5];
        let rm = quaternion_xyzw_to_matrix([q[3], q[4], q[5], q[6]]);
        let lin = rot(&rm, [v[0], v[1], v[2]]);
        qvel[b..b + 3].copy_from_slice(lin.as_slice());
        qvel[b + 3..b + 6].copy_from_slice(&v[3..6]);
        for k in 0..rb.joint_q.len() {
            qpos[rb.joint_q[k]] = q[7 + k];
            qvel[rb.joint_v[k]] = v[6 + k];
        }
    }

    /// Reads every robot's `(q, v)` from `qpos` / `qvel` into the caches.
    fn read_states(&mut self) {
        let (nq, nv) = (self.m().nq as usize, self.m().nv as usize);
        let d = self.d();
        // SAFETY: qpos has nq and qvel nv entries.
        let (qpos, qvel) = unsafe { (Self::arr(d.qpos, nq), Self::arr(d.qvel, nv)) };
        for rb in &mut self.robots {
            let (a, b) = (rb.free_q, rb.free_v);
            rb.q[0..3].copy_from_slice(&qpos[a..a + 3]);
            let (w, x, y, z) = (qpos[a + 3], qpos[a + 4], qpos[a + 5], qpos[a + 6]);
            let n = (w * w + x * x + y * y + z * z).sqrt();
            rb.q[3] = x / n;
            rb.q[4] = y / n;
            rb.q[5] = z / n;
            rb.q[6] = w / n;
            let rm = quaternion_xyzw_to_matrix([rb.q[3], rb.q[4], rb.q[5], rb.q[6]]);
            let lin = rm.transpose() * Vec3::new(qvel[b], qvel[b + 1], qvel[b + 2]);
            rb.v[0..3].copy_from_slice(lin.as_slice());
            rb.v[3..6].copy_from_slice(&qvel[b + 3..b + 6]);
            for k in 0..rb.joint_q.len() {
                rb.q[7 + k] = qpos[rb.joint_q[k]];
                rb.v[6 + k] = qvel[rb.joint_v[k]];
            }
        }
    }

    /// Writes robot `r`'s base wrench (world frame, about the base origin) as
    /// `xfrc_applied` (about the base's centre of mass) for the current `q`.
    fn write_wrench(&mut self, r: usize) {
        let nbody = self.m().nbody as usize;
        let rb = &self.robots[r];
        let q = &rb.q;
        // SAFETY: body_ipos has 3·nbody entries and root_body < nbody.
        let ipos = unsafe { Self::arr(self.m().body_ipos, 3 * nbody) };
        let i = 3 * rb.root_body;
        let rm = quaternion_xyzw_to_matrix([q[3], q[4], q[5], q[6]]);
        // Base origin p, centre of mass c = p + R ipos: torque about c = τ + (p − c) × f.
        let offset = rot(&rm, [ipos[i], ipos[i + 1], ipos[i + 2]]);
        let f = rb.wrench.linear;
        let tau = rb.wrench.angular - offset.cross(&f);
        // SAFETY: xfrc_applied has 6·nbody entries.
        let xfrc = unsafe { Self::arr(self.d().xfrc_applied, 6 * nbody) };
        let o = 6 * rb.root_body;
        xfrc[o..o + 3].copy_from_slice(f.as_slice());
        xfrc[o + 3..o + 6].copy_from_slice(tau.as_slice());
    }

    /// Sets the dynamics parameters of robot `r` on the MuJoCo model (without recomputing
    /// the derived constants when `refresh` is false).
    fn apply_params(
        &mut self,
        r: usize,
        p: &DynamicsParams,
        refresh: bool,
    ) -> Result<(), BackendError> {
        let rb = self.robots.get(r).ok_or(BackendError::UnknownRobot(r))?;
        let base = rb.base_inertia;
        let inertia = base_inertia_with(&rb.name, &base, p)?;
        let mass = inertia.mass;
        let ratio = mass / base.mass.max(1e-12);
        let (mass0, ipos0, inertia0, body) = (rb.mass0, rb.ipos0, rb.inertia0, rb.root_body);
        // The same change as the native backend: the added mass sits at the shifted centre
        // of mass and the rotational inertia scales with the mass (principal axes kept).
        let rb = &mut self.robots[r];
        rb.model.set_body_inertia(1, inertia)?;
        rb.params = *p;
        let nbody = self.m().nbody as usize;
        let m = self.m();
        // SAFETY: body arrays have nbody (×3) entries; body < nbody.
        unsafe {
            Self::arr(m.body_mass, nbody)[body] = mass0 * ratio;
            let ipos = Self::arr(m.body_ipos, 3 * nbody);
            let inertia = Self::arr(m.body_inertia, 3 * nbody);
            for k in 0..3 {
                ipos[3 * body + k] = ipos0[k] + p.com_offset[k];
                inertia[3 * body + k] = inertia0[k] * ratio;
            }
        }
        self.update_pair_friction();
        if refresh {
            self.refresh_constants();
        }
        Ok(())
    }

    /// Writes every pair's friction from the robots' and statics' current coefficients.
    fn update_pair_friction(&mut self) {
        let npair = self.m().npair as usize;
        // SAFETY: pair_friction has 5·npair entries.
        let fr = unsafe { Self::arr(self.m().pair_friction, 5 * npair) };
        for (i, p) in self.pairs.iter().enumerate() {
            let side = |g: GeomRef| match g {
                GeomRef::Static(s) => self.static_friction[s],
                GeomRef::Robot(r, _) => self.robots[r].params.friction,
            };
            let mu = mjcf::pair_friction(&side(p.geom1), &side(p.geom2));
            fr[5 * i] = mu;
            fr[5 * i + 1] = mu;
        }
    }

    /// Recomputes the model's derived constants (subtree masses, inverse weights) after a
    /// mass change, keeping the state.
    fn refresh_constants(&mut self) {
        // SAFETY: valid pointers; mj_setConst overwrites qpos/qvel, which are restored from
        // the caches below.
        unsafe { ffi::mj_setConst(self.raw.m, self.raw.d) };
        for r in 0..self.robots.len() {
            self.write_state(r);
        }
    }

    /// Runs `mj_forward` at the current state, torques and wrenches, and writes robot `r`'s
    /// generalized acceleration in the project's convention (`v̇`, base part in the base
    /// frame) into `out` (length `nv`). With constraints disabled
    /// ([`MjcfOptions::disable_constraints`]) this is MuJoCo's unconstrained forward
    /// dynamics, comparable with ABA.
    pub fn forward_acceleration(&mut self, r: usize, out: &mut [f64]) -> Result<(), BackendError> {
        let nv_r = self.robot(r)?.model.nv;
        if out.len() != nv_r {
            return Err(BackendError::Core(CoreError::DimensionMismatch {
                what: "acceleration",
                expected: nv_r,
                got: out.len(),
            }));
        }
        for i in 0..self.robots.len() {
            self.write_wrench(i);
        }
        // SAFETY: valid pointers.
        unsafe { ffi::mj_forward(self.raw.m, self.raw.d) };
        let nv = self.m().nv as usize;
        // SAFETY: qacc has nv entries.
        let qacc = unsafe { Self::arr(self.d().qacc, nv) };
        self.qacc.copy_from_slice(qacc);
        let rb = &self.robots[r];
        let (q, v) = (&rb.q, &rb.v);
        let b = rb.free_v;
        let rm = quaternion_xyzw_to_matrix([q[3], q[4], q[5], q[6]]);
        let lin_v = Vec3::new(v[0], v[1], v[2]);
        let w = Vec3::new(v[3], v[4], v[5]);
        // qvel_lin = R v  ⇒  qacc_lin = R (v̇ + ω × v).
        let a = rm.transpose() * Vec3::new(self.qacc[b], self.qacc[b + 1], self.qacc[b + 2])
            - w.cross(&lin_v);
        out[0..3].copy_from_slice(a.as_slice());
        out[3..6].copy_from_slice(&self.qacc[b + 3..b + 6]);
        for k in 0..rb.joint_v.len() {
            out[6 + k] = self.qacc[rb.joint_v[k]];
        }
        Ok(())
    }

    /// Number of MuJoCo contacts of the last substep.
    pub fn num_contacts(&self) -> usize {
        self.d().ncon.max(0) as usize
    }

    /// Sums the contact forces of the substep just taken into the reports, scaled by `w`;
    /// each report's point count becomes this substep's.
    fn accumulate_contacts(&mut self, w: f64) {
        let ncon = self.num_contacts();
        for rb in &mut self.robots {
            rb.points_before = rb.report.points;
        }
        let mut f6 = [0.0f64; 6];
        for i in 0..ncon {
            // SAFETY: contact has ncon valid entries after mj_step.
            let c = unsafe { &*self.d().contact.add(i) };
            if c.efc_address < 0 || c.exclude != 0 {
                continue;
            }
            // SAFETY: valid pointers, i < ncon, f6 has 6 entries.
            unsafe { ffi::mj_contactForce(self.raw.m, self.raw.d, i as c_int, &mut f6) };
            let fr = &c.frame;
            // Contact frame rows: normal (geom1 → geom2), tangent 1, tangent 2. The force is
            // the one geom1 exerts on geom2.
            let f = Vec3::new(
                fr[0] * f6[0] + fr[3] * f6[1] + fr[6] * f6[2],
                fr[1] * f6[0] + fr[4] * f6[1] + fr[7] * f6[2],
                fr[2] * f6[0] + fr[5] * f6[1] + fr[8] * f6[2],
            ) * w;
            for (g, sign) in [(c.geom[0], -1.0), (c.geom[1], 1.0)] {
                if let Some(Owner::Robot { robot, joint, role }) = usize::try_from(g)
                    .ok()
                    .and_then(|g| self.owners.get(g))
                    .copied()
                {
                    self.robots[robot].report.add(joint, role, f * sign);
                }
            }
        }
        for rb in &mut self.robots {
            rb.report.points -= rb.points_before;
        }
    }
}

/// Loads an MJCF document from memory.
fn load(xml: &str) -> Result<Raw, BackendError> {
    let name = c"cojump.xml";
    let mut err = [0 as c_char; 1000];
    let mut vfs = MaybeUninit::<ffi::mjVFS>::uninit();
    // SAFETY: mj_defaultVFS initialises the VFS; the buffer outlives the load; the VFS is
    // deleted once, after the load.
    let m = unsafe {
        ffi::mj_defaultVFS(vfs.as_mut_ptr());
        let len = c_int::try_from(xml.len()).map_err(|_| scene_err("MJCF document too large"))?;
        let added = ffi::mj_addBufferVFS(vfs.as_mut_ptr(), name.as_ptr(), xml.as_ptr().cast(), len);
        if added != 0 {
            ffi::mj_deleteVFS(vfs.as_mut_ptr());
            return Err(scene_err(format!(
                "MuJoCo's virtual file system refused the model ({added})"
            )));
        }
        let m = ffi::mj_loadXML(
            name.as_ptr(),
            vfs.as_ptr(),
            err.as_mut_ptr(),
            err.len() as c_int,
        );
        ffi::mj_deleteVFS(vfs.as_mut_ptr());
        m
    };
    if m.is_null() {
        // SAFETY: MuJoCo NUL-terminates the error buffer.
        let msg = unsafe { CStr::from_ptr(err.as_ptr()) }.to_string_lossy();
        return Err(scene_err(format!(
            "MuJoCo rejected the generated MJCF: {msg}"
        )));
    }
    // SAFETY: valid model.
    let d = unsafe { ffi::mj_makeData(m) };
    if d.is_null() {
        // SAFETY: m is valid and not used after.
        unsafe { ffi::mj_deleteModel(m) };
        return Err(scene_err("MuJoCo could not allocate mjData for the scene"));
    }
    Ok(Raw { m, d })
}

impl PhysicsBackend for MujocoBackend {
    cojump_core::robot_accessors!("mujoco");

    fn set_state(&mut self, r: usize, q: &[f64], v: &[f64]) -> Result<(), BackendError> {
        let rb = self.robot(r)?;
        check_set_state(&rb.name, &rb.model, q, v)?;
        let rb = &mut self.robots[r];
        rb.q.copy_from_slice(q);
        rb.v.copy_from_slice(v);
        self.write_state(r);
        Ok(())
    }

    fn set_gravity(&mut self, g: Vec3) {
        // SAFETY: valid model; opt is plain data.
        unsafe { (*self.raw.m).opt.gravity = [g.x, g.y, g.z] };
    }

    fn set_dynamics_params(&mut self, r: usize, p: &DynamicsParams) -> Result<(), BackendError> {
        self.apply_params(r, p, true)
    }

    fn set_joint_torques(&mut self, r: usize, tau: &[f64]) -> Result<(), BackendError> {
        let rb = self.robot(r)?;
        check_joint_torques(&rb.name, rb.tau.len(), tau)?;
        let nu = self.m().nu as usize;
        // SAFETY: ctrl has nu entries; actuator ids < nu.
        let ctrl = unsafe { Self::arr(self.d().ctrl, nu) };
        let rb = &mut self.robots[r];
        rb.tau.copy_from_slice(tau);
        for (k, &a) in rb.ctrl.iter().enumerate() {
            ctrl[a] = tau[k];
        }
        Ok(())
    }

    fn set_base_wrench(&mut self, r: usize, wrench: &Force) -> Result<(), BackendError> {
        let rb = self.robot(r)?;
        check_base_wrench(&rb.name, wrench)?;
        self.robots[r].wrench = *wrench;
        Ok(())
    }

    fn step(&mut self, dt: f64) -> Result<StepStats, BackendError> {
        check_dt(dt)?;
        let n = (dt / self.settings.max_substep - 1e-9).ceil().max(1.0) as usize;
        let h = dt / n as f64;
        let (nq, nv) = (self.m().nq as usize, self.m().nv as usize);
        let time0 = self.d().time;
        // SAFETY: array sizes as in mjData; the model's timestep is plain data.
        unsafe {
            let d = &*self.raw.d;
            self.qpos_backup.copy_from_slice(Self::arr(d.qpos, nq));
            self.qvel_backup.copy_from_slice(Self::arr(d.qvel, nv));
            self.warm_backup
                .copy_from_slice(Self::arr(d.qacc_warmstart, nv));
            (*self.raw.m).opt.timestep = h;
        }
        let bad0 = self.bad_warnings();
        for rb in &mut self.robots {
            rb.report.clear();
        }
        let mut failed: Option<(String, &'static str, usize, f64)> = None;
        for _ in 0..n {
            for r in 0..self.robots.len() {
                self.write_wrench(r);
            }
            // SAFETY: valid pointers.
            unsafe { ffi::mj_step(self.raw.m, self.raw.d) };
            if let Some(what) = self.bad_warnings().changed(&bad0) {
                // MuJoCo found a non-finite or huge (> 1e10, its mjMAXVAL) value, and zeroed
                // the controls or reset its data. Name the torque when it was one.
                let huge = self.robots.iter().find_map(|rb| {
                    let k = rb.tau.iter().position(|t| t.abs() > 1e10)?;
                    Some((rb.name.clone(), "tau", k, rb.tau[k]))
                });
                failed = Some(match huge {
                    Some(h) if what == "tau" => h,
                    _ => (self.robots[0].name.clone(), what, 0, f64::NAN),
                });
                break;
            }
            self.accumulate_contacts(1.0 / n as f64);
            self.read_states();
            if let Some((r, what, i, x)) = self.first_non_finite() {
                failed = Some((self.robots[r].name.clone(), what, i, x));
                break;
            }
        }
        if let Some((robot, what, index, value)) = failed {
            // Restore the state before the step.
            // SAFETY: array sizes as in mjData.
            unsafe {
                Self::arr(self.d().qpos, nq).copy_from_slice(&self.qpos_backup);
                Self::arr(self.d().qvel, nv).copy_from_slice(&self.qvel_backup);
                Self::arr(self.d().qacc_warmstart, nv).copy_from_slice(&self.warm_backup);
                (*self.raw.d).time = time0;
            }
            self.read_states();
            for rb in &mut self.robots {
                rb.report.clear();
            }
            // MuJoCo zeroes bad controls; the torques stay what the caller set.
            let nu = self.m().nu as usize;
            // SAFETY: ctrl has nu entries; actuator ids < nu.
            let ctrl = unsafe { Self::arr(self.d().ctrl, nu) };
            for rb in &self.robots {
                for (k, &a) in rb.ctrl.iter().enumerate() {
                    ctrl[a] = rb.tau[k];
                }
            }
            return Err(BackendError::NonFinite {
                robot,
                what,
                index,
                value,
            });
        }
        let d = self.d();
        let niter = d.solver_niter[0].max(0) as usize;
        let residual = if niter > 0 {
            d.solver[niter.min(d.solver.len()) - 1].gradient
        } else {
            0.0
        };
        Ok(StepStats {
            contacts: d.ncon.max(0) as usize,
            rows: d.nefc.max(0) as usize,
            solver_iterations: niter,
            solver_residual: residual,
        })
    }

    fn contacts(&self, r: usize) -> &ContactReport {
        &self.robots[r].report
    }

    fn time(&self) -> f64 {
        self.d().time
    }
}

/// Counts of MuJoCo's "bad value" warnings (qpos, qvel, qacc, ctrl).
#[derive(Clone, Copy, PartialEq, Eq)]
struct BadWarnings([c_int; 4]);

impl BadWarnings {
    /// Which quantity MuJoCo newly complained about since `before`.
    fn changed(&self, before: &BadWarnings) -> Option<&'static str> {
        let names = ["q", "v", "qacc", "tau"];
        (0..4).find(|&i| self.0[i] != before.0[i]).map(|i| names[i])
    }
}

impl MujocoBackend {
    fn bad_warnings(&self) -> BadWarnings {
        let w = &self.d().warning;
        BadWarnings(
            [
                ffi::mjtWarning::mjWARN_BADQPOS,
                ffi::mjtWarning::mjWARN_BADQVEL,
                ffi::mjtWarning::mjWARN_BADQACC,
                ffi::mjtWarning::mjWARN_BADCTRL,
            ]
            .map(|k| w[k as usize].number),
        )
    }

    /// First non-finite entry of any robot's cached `q` or `v`.
    fn first_non_finite(&self) -> Option<(usize, &'static str, usize, f64)> {
        for (r, rb) in self.robots.iter().enumerate() {
            if let Some(i) = rb.q.iter().position(|x| !x.is_finite()) {
                return Some((r, "q", i, rb.q[i]));
            }
            if let Some(i) = rb.v.iter().position(|x| !x.is_finite()) {
                return Some((r, "v", i, rb.v[i]));
            }
        }
        None
    }
}
