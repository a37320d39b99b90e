//! Which shapes may touch, and the contact points they make this substep.
//!
//! Inputs ⇒ outputs: body placements (`x_world_joint`) of every robot, static geometry ⇒
//! [`Contact`]s (world point, normal, depth, the two sides, a key for warm starts).
//! Filtering: no self-collision; every robot shape against every static shape; robot–robot
//! only for the scene's [`cojump_core::backend::RobotPair`]s, restricted to the listed links.

use cojump_core::backend::{BackendError, BodyRole, Scene};
use cojump_core::contact::geometry::{
    axis_away_from, bounding_radius, collide, may_touch, Collider,
};
use cojump_core::contact::{ContactPoint, MAX_MANIFOLD};
use cojump_core::spatial::{Se3, Vec3};
use cojump_core::Model;

use crate::Robot;

/// A robot collision shape and what it belongs to.
#[derive(Clone, Debug)]
pub struct GeomInfo {
    /// Shape.
    pub collider: Collider,
    /// Body (joint index) carrying it.
    pub joint: usize,
    /// Placement in the joint frame.
    pub placement: Se3,
    /// Role for contact reports.
    pub role: BodyRole,
    /// URDF link it came from.
    pub link: String,
}

/// The collision shapes of a model with their roles.
pub fn geoms_of(model: &Model) -> Vec<GeomInfo> {
    let root = model.bodies[1].name.clone();
    model
        .geometries
        .iter()
        .map(|g| GeomInfo {
            collider: Collider::from(&g.shape),
            joint: g.parent_joint,
            placement: g.placement,
            role: BodyRole::of_link(&g.link, &root),
            link: g.link.clone(),
        })
        .collect()
}

/// Robot `a`'s geometries against the listed geometries of robot `b`.
#[derive(Clone, Debug)]
pub struct PairFilter {
    /// First robot.
    pub a: usize,
    /// Second robot.
    pub b: usize,
    /// Indices of `b`'s geometries that take part.
    pub b_geoms: Vec<usize>,
}

pub(crate) fn pair_filters(
    scene: &Scene,
    robots: &[Robot],
) -> Result<Vec<PairFilter>, BackendError> {
    scene
        .robot_pairs
        .iter()
        .map(|p| {
            p.check(robots.len()).map_err(BackendError::Scene)?;
            let geoms = &robots[p.b].geoms;
            let b_geoms: Vec<usize> = (0..geoms.len())
                .filter(|&i| p.b_links.is_empty() || p.b_links.iter().any(|l| *l == geoms[i].link))
                .collect();
            if b_geoms.is_empty() {
                return Err(BackendError::Scene(format!(
                    "robot \"{}\" has no collision shape on links {:?}",
                    robots[p.b].name, p.b_links
                )));
            }
            Ok(PairFilter {
                a: p.a,
                b: p.b,
                b_geoms,
            })
        })
        .collect()
}

/// The other side of a contact.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Other {
    /// A static geometry (index).
    Static(usize),
    /// Robot (index) and its geometry (index).
    Robot(usize, usize),
}

/// One contact point of this substep. The normal points from `other` towards robot `a`.
#[derive(Clone, Copy, Debug)]
pub struct Contact {
    /// Robot on the "a" side.
    pub robot: usize,
    /// Its geometry.
    pub geom: usize,
    /// The other side.
    pub other: Other,
    /// Geometry of the point.
    pub point: ContactPoint,
    /// Index within its pair's manifold (warm-start key).
    pub index: usize,
}

/// Identifies the same contact across substeps: robot, geometry, other side, manifold index.
pub type ContactKey = (usize, usize, Other, usize);

impl Contact {
    /// A key that identifies the same contact across substeps.
    pub fn key(&self) -> ContactKey {
        (self.robot, self.geom, self.other, self.index)
    }
}

fn world_placement(robot: &Robot, g: &GeomInfo) -> Se3 {
    robot.data.x_world_joint[g.joint].compose(&g.placement)
}

/// Upper bound of the speed of any point of a geometry (centre speed + |ω| · radius).
fn geom_speed(robot: &Robot, g: &GeomInfo, x: &Se3) -> f64 {
    let v = &robot.data.v_world[g.joint];
    v.linear_at(&x.translation).norm() + v.angular.norm() * bounding_radius(&g.collider)
}

/// Appends this substep's contacts to `out` (cleared first). Needs the robots' kinematics
/// and velocities. `placed` is scratch: each robot geometry's world placement and speed bound,
/// computed once and used against every static shape and every pair.
///
/// A pair becomes a (speculative) contact within `margin` plus the distance its two shapes
/// can close in `2 dt` at their current speeds: enough that nothing tunnels or bounces, few
/// enough that resting legs do not fill the problem with idle rows.
pub(crate) fn detect(
    robots: &[Robot],
    statics: &[cojump_core::backend::StaticGeom],
    pairs: &[PairFilter],
    margin: f64,
    dt: f64,
    placed: &mut Vec<(Se3, f64)>,
    out: &mut Vec<Contact>,
) {
    out.clear();
    placed.clear();
    for robot in robots {
        for g in &robot.geoms {
            let x = world_placement(robot, g);
            placed.push((x, geom_speed(robot, g, &x)));
        }
    }
    // First entry of each robot's geometries in `placed`.
    let first = |r: usize| robots[..r].iter().map(|x| x.geoms.len()).sum::<usize>();
    let mut points = [ContactPoint::default(); MAX_MANIFOLD];
    let push = |out: &mut Vec<Contact>, robot, geom, other, n: usize, points: &[ContactPoint]| {
        for (index, p) in points[..n].iter().enumerate() {
            out.push(Contact {
                robot,
                geom,
                other,
                point: *p,
                index,
            });
        }
    };
    let mut at = 0;
    for (ri, robot) in robots.iter().enumerate() {
        for (gi, g) in robot.geoms.iter().enumerate() {
            let (xa, speed) = placed[at];
            at += 1;
            let m = margin + 2.0 * dt * speed;
            for (si, s) in statics.iter().enumerate() {
                if !may_touch(&g.collider, &xa, &s.collider, &s.placement, m) {
                    continue;
                }
                let n = collide(&g.collider, &xa, &s.collider, &s.placement, m, &mut points);
                push(out, ri, gi, Other::Static(si), n, &points);
            }
        }
    }
    for p in pairs {
        let (ra, rb) = (&robots[p.a], &robots[p.b]);
        let (fa, fb) = (first(p.a), first(p.b));
        for (gi, g) in ra.geoms.iter().enumerate() {
            let (xa, speed_a) = placed[fa + gi];
            for &gj in &p.b_geoms {
                let h = &rb.geoms[gj];
                let (xb, speed_b) = placed[fb + gj];
                let m = margin + 2.0 * dt * (speed_a + speed_b);
                if !may_touch(&g.collider, &xa, &h.collider, &xb, m) {
                    continue;
                }
                let n = collide(&g.collider, &xa, &h.collider, &xb, m, &mut points);
                push(out, p.a, gi, Other::Robot(p.b, gj), n, &points);
            }
        }
    }
}

/// An orthonormal tangent pair for unit normal `n`.
pub fn tangents(n: &Vec3) -> (Vec3, Vec3) {
    // Cross with the world axis least aligned with n, for a well-conditioned t1.
    let e = axis_away_from(n, 0.57);
    let t1 = n.cross(&e).normalize();
    (t1, n.cross(&t1))
}
