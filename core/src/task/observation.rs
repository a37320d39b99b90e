//! Per-robot observation `o_t^i ∈ R^52`, the critic's state `s_t ∈ R^107` and the command
//! `s_cmd` (paper §III-A, "Observation Space").
//!
//! `robot_observation(q, v, map, …) ⇒ o`: allocation-free; every joint quantity in the
//! canonical order of [`LegMap`] (FL, FR, RL, RR × hip, thigh, calf), never the file order.
//!
//! Frames. Angular velocity and projected gravity are in the base frame (as the paper says).
//! Everything the paper leaves open — the command's horizontal velocity and yaw, the target's
//! position — is expressed in the robot's *heading frame*: origin at the base position, z up
//! (world), x the base x axis projected on the horizontal plane (yaw `ψ` of the base). The
//! observation is thereby invariant to where the episode sits in the world and to the world
//! yaw, which a proprioceptive robot cannot observe anyway.
//!
//! No observation scales: the trainer's running normaliser standardises every entry (paper,
//! Appendix, MAPPO details), so legged_gym's `obs_scales` would be redundant.

use core::ops::Range;

use crate::legs::LegMap;
use crate::math::{atan2, sin_cos, sqrt};
use crate::spatial::{quaternion_xyzw_to_matrix, Mat3, Vec3};

/// Length of one robot's observation `o_t^i`.
pub const OBS_DIM: usize = 52;
/// Length of the centralised critic state `s_t = [o^L, o^J, p^L − p^J]`.
pub const STATE_DIM: usize = 2 * OBS_DIM + 3;
/// Length of one robot's action `u_t^i` (joint-target offsets, canonical order).
pub const ACTION_DIM: usize = 12;

/// Where each block lives in `o_t^i` (ranges into `[f32; OBS_DIM]`).
#[derive(Debug, Clone, Copy)]
pub struct ObsLayout;

impl ObsLayout {
    /// Base angular velocity `ω`, base frame, rad/s (`v[3..6]` of the configuration).
    pub const BASE_ANG_VEL: Range<usize> = 0..3;
    /// Projected gravity `g = Rᵀ (0, 0, −1)`: the unit gravity direction in the base frame;
    /// `(0, 0, −1)` when upright, `g_z > 0` when inverted.
    pub const PROJECTED_GRAVITY: Range<usize> = 3..6;
    /// Joint angles *relative to the default pose*, `q − q̃`, rad (legged_gym's
    /// `dof_pos − default_dof_pos`): zero at the default pose, the same reference as the action
    /// `q* = q̃ + β u`.
    pub const JOINT_POS: Range<usize> = 6..18;
    /// Joint velocities `q̇`, rad/s.
    pub const JOINT_VEL: Range<usize> = 18..30;
    /// The previous action `u_{t−1}` (as the policy output it, unscaled by `β`).
    pub const PREV_ACTION: Range<usize> = 30..42;
    /// The command `s_cmd`: all four entries of [`ObsLayout::COMMAND`].
    pub const COMMAND: Range<usize> = 42..46;
    /// Target horizontal base velocity `v*_xy`, heading frame, m/s.
    pub const COMMAND_VEL_XY: Range<usize> = 42..44;
    /// Yaw target relative to the current heading, `wrap(θ* − ψ)` in (−π, π], rad.
    pub const COMMAND_YAW: usize = 44;
    /// Reference base height `h*_base`, world z (ground at 0), m.
    pub const COMMAND_HEIGHT: usize = 45;
    /// The target object `s_obj`: position then size.
    pub const TARGET: Range<usize> = 46..52;
    /// Target centre minus base position, heading frame, m.
    pub const TARGET_POS: Range<usize> = 46..49;
    /// Target box full extents along its own axes, m.
    pub const TARGET_SIZE: Range<usize> = 49..52;
}

/// Where each block lives in the critic state `s_t` (ranges into `[f32; STATE_DIM]`).
#[derive(Debug, Clone, Copy)]
pub struct StateLayout;

impl StateLayout {
    /// Robot L's observation.
    pub const OBS_LAUNCHER: Range<usize> = 0..OBS_DIM;
    /// Robot J's observation.
    pub const OBS_JUMPER: Range<usize> = OBS_DIM..2 * OBS_DIM;
    /// `p^L − p^J`, world frame, m.
    pub const POS_DIFF: Range<usize> = 2 * OBS_DIM..STATE_DIM;
}

/// The shared target object (the platform), world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TargetObject {
    /// Centre of the box, world, m.
    pub position: [f64; 3],
    /// Full extents of the box along its own axes, m.
    pub size: [f64; 3],
}

impl TargetObject {
    /// Height of the top face (the landing surface), world z, m.
    pub fn top_height(&self) -> f64 {
        self.position[2] + 0.5 * self.size[2]
    }
}

/// One robot's command `s_cmd`, world frame (the observation re-expresses it in the heading
/// frame, see [`ObsLayout`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Command {
    /// Target horizontal base velocity `v*_xy`, world, m/s.
    pub velocity_xy: [f64; 2],
    /// Yaw target `θ*`, world, rad.
    pub yaw: f64,
    /// Reference base height `h*_base`: the apex the base should reach in flight, world z, m.
    pub height: f64,
}

/// How [`Command::ballistic`] fixes the free parameter of the flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ballistic {
    /// Flight time from takeoff to landing, s.
    FlightTime(f64),
    /// Apex height of the base, world z, m.
    Apex(f64),
}

impl Command {
    /// The command of a point-mass ballistic flight of the base from `base_position` to a
    /// landing with the base `stand_height` above the top of `target`, centred on it.
    ///
    /// Assumptions: takeoff happens at the current base position (the crouch and push-off
    /// displacements are neglected), the base flies as a point mass under gravity `gravity`
    /// (m/s², positive) without drag, and lands at `z₁ = top + stand_height`. With the flight
    /// time `T` (given, or from the apex `H`):
    ///
    /// - `v*_xy = (p_target,xy − p_xy) / T`;
    /// - `v_z = (z₁ − z₀)/T + g T/2` (from `z₁ = z₀ + v_z T − g T²/2`), and the height command is
    ///   the apex `z₀ + v_z²/(2g)` when it is reached within `T`, else `max(z₀, z₁)`;
    /// - given the apex `H ≥ max(z₀, z₁)`: `v_z = √(2g(H − z₀))`,
    ///   `T = v_z/g + √(2(H − z₁)/g)`, and the height command is `H`.
    ///
    /// The yaw target is `yaw`, passed through: the task keeps the heading through the jump (the
    /// table's yaw-deviation penalty `1(|φ_yaw| > π/12)`), side jumps are a lateral `v*_xy`.
    /// For Robot L, pass its own landing point (a target centred under its base) to get a
    /// vertical jump. `None` when the flight is infeasible (non-positive `g` or `T`, an apex
    /// below the start or the landing, non-finite input).
    pub fn ballistic(
        base_position: &[f64; 3],
        target: &TargetObject,
        stand_height: f64,
        gravity: f64,
        spec: Ballistic,
        yaw: f64,
    ) -> Option<Command> {
        let g = gravity;
        let z0 = base_position[2];
        let z1 = target.top_height() + stand_height;
        if !(g > 0.0 && z0.is_finite() && z1.is_finite()) {
            return None;
        }
        let (t, height) = match spec {
            Ballistic::FlightTime(t) => {
                if !(t > 0.0 && t.is_finite()) {
                    return None;
                }
                let vz = (z1 - z0) / t + 0.5 * g * t;
                let t_apex = vz / g;
                let h = if vz > 0.0 && t_apex < t {
                    z0 + vz * vz / (2.0 * g)
                } else {
                    z0.max(z1)
                };
                (t, h)
            }
            Ballistic::Apex(h) => {
                if !(h.is_finite() && h >= z0 && h >= z1) {
                    return None;
                }
                let vz = sqrt(2.0 * g * (h - z0));
                (vz / g + sqrt(2.0 * (h - z1) / g), h)
            }
        };
        if t.is_nan() || t <= 0.0 {
            return None;
        }
        let v = [
            (target.position[0] - base_position[0]) / t,
            (target.position[1] - base_position[1]) / t,
        ];
        if !(v[0].is_finite() && v[1].is_finite() && yaw.is_finite()) {
            return None;
        }
        Some(Command {
            velocity_xy: v,
            yaw,
            height,
        })
    }
}

/// `x` wrapped to (−π, π].
pub fn wrap_angle(x: f64) -> f64 {
    use core::f64::consts::PI;
    let mut y = libm::fmod(x + PI, 2.0 * PI);
    if y <= 0.0 {
        y += 2.0 * PI;
    }
    y - PI
}

/// Roll, pitch, yaw of a rotation `R = Rz(yaw) Ry(pitch) Rx(roll)` (the URDF convention of
/// [`crate::spatial::rpy_to_matrix`]); pitch in [−π/2, π/2].
pub fn roll_pitch_yaw(r: &Mat3) -> [f64; 3] {
    let roll = atan2(r[(2, 1)], r[(2, 2)]);
    let pitch = atan2(
        -r[(2, 0)],
        sqrt(r[(2, 1)] * r[(2, 1)] + r[(2, 2)] * r[(2, 2)]),
    );
    let yaw = atan2(r[(1, 0)], r[(0, 0)]);
    [roll, pitch, yaw]
}

/// Unit gravity direction in the base frame, `Rᵀ (0, 0, −1)`, of a base quaternion `(x,y,z,w)`.
pub fn projected_gravity(quat_xyzw: [f64; 4]) -> [f64; 3] {
    let r = quaternion_xyzw_to_matrix(quat_xyzw);
    // Rᵀ e_z is R's third row.
    [-r[(2, 0)], -r[(2, 1)], -r[(2, 2)]]
}

/// Heading `ψ` of a base rotation: the yaw of its x axis projected on the horizontal plane
/// (well defined unless the x axis is vertical, when it is 0).
pub fn heading(r: &Mat3) -> f64 {
    atan2(r[(1, 0)], r[(0, 0)])
}

/// Rotates a world horizontal vector into the heading frame of yaw `psi`: `Rz(−ψ) v`.
fn to_heading(psi: f64, x: f64, y: f64) -> [f64; 2] {
    let (s, c) = sin_cos(psi);
    [c * x + s * y, -s * x + c * y]
}

/// Writes robot `o_t^i` (layout [`ObsLayout`]) from its free-flyer state `q = [p, quat xyzw,
/// joints]`, `v = [base lin, base ang (base frame), joints]` (model order, mapped to canonical
/// order by `map`), the default pose `q_default` and previous action `prev_action` (canonical),
/// its command and the shared target. Allocation-free; `q`, `v` must fit the model of `map`.
pub fn robot_observation(
    q: &[f64],
    v: &[f64],
    map: &LegMap,
    q_default: &[f64; 12],
    prev_action: &[f64; 12],
    command: &Command,
    target: &TargetObject,
    out: &mut [f32; OBS_DIM],
) {
    debug_assert!(q.len() >= 7 && v.len() >= 6);
    let quat = [q[3], q[4], q[5], q[6]];
    let r = quaternion_xyzw_to_matrix(quat);
    for k in 0..3 {
        out[ObsLayout::BASE_ANG_VEL.start + k] = v[3 + k] as f32;
    }
    let g = projected_gravity(quat);
    for k in 0..3 {
        out[ObsLayout::PROJECTED_GRAVITY.start + k] = g[k] as f32;
    }
    for s in 0..12 {
        out[ObsLayout::JOINT_POS.start + s] = (q[map.idx_q[s]] - q_default[s]) as f32;
        out[ObsLayout::JOINT_VEL.start + s] = v[map.idx_v[s]] as f32;
        out[ObsLayout::PREV_ACTION.start + s] = prev_action[s] as f32;
    }
    let psi = heading(&r);
    let vc = to_heading(psi, command.velocity_xy[0], command.velocity_xy[1]);
    out[ObsLayout::COMMAND_VEL_XY.start] = vc[0] as f32;
    out[ObsLayout::COMMAND_VEL_XY.start + 1] = vc[1] as f32;
    out[ObsLayout::COMMAND_YAW] = wrap_angle(command.yaw - psi) as f32;
    out[ObsLayout::COMMAND_HEIGHT] = command.height as f32;
    let d = Vec3::new(
        target.position[0] - q[0],
        target.position[1] - q[1],
        target.position[2] - q[2],
    );
    let dh = to_heading(psi, d.x, d.y);
    out[ObsLayout::TARGET_POS.start] = dh[0] as f32;
    out[ObsLayout::TARGET_POS.start + 1] = dh[1] as f32;
    out[ObsLayout::TARGET_POS.start + 2] = d.z as f32;
    for k in 0..3 {
        out[ObsLayout::TARGET_SIZE.start + k] = target.size[k] as f32;
    }
}

/// The critic state `s_t = [o^L, o^J, p^L − p^J]` (layout [`StateLayout`]); `p_l`, `p_j` are
/// the base positions, world, m.
pub fn central_state(
    o_l: &[f32; OBS_DIM],
    o_j: &[f32; OBS_DIM],
    p_l: &[f64; 3],
    p_j: &[f64; 3],
    out: &mut [f32; STATE_DIM],
) {
    out[StateLayout::OBS_LAUNCHER].copy_from_slice(o_l);
    out[StateLayout::OBS_JUMPER].copy_from_slice(o_j);
    for k in 0..3 {
        out[StateLayout::POS_DIFF.start + k] = (p_l[k] - p_j[k]) as f32;
    }
}
