//! Narrow phase (analytic primitive pairs) and broad phase (bounding spheres).
//!
//! [`collide`] dispatches a pair to one analytic function per shape pair (parry's layout);
//! each pair function takes its shapes in a fixed order (sphere < capsule < box < cylinder <
//! plane) and the dispatcher swaps the arguments and flips the normals for the other order.
//! Everything is closed-form or a fixed number of steps: no GJK/EPA, no allocation, so the
//! ~30 pairs of a substep fit the contact budget.
//!
//! Conventions ([`ContactPoint`]): every pair function returns normals pointing from its second
//! shape towards its first, `position` midway between the two surfaces, computed uniformly as
//! `surface_a + ½ depth · normal` where `surface_a` is the first shape's deepest point along
//! `−normal`.

use super::{ContactPoint, MAX_MANIFOLD};
use crate::math::sqrt;
use crate::model::Shape;
use crate::spatial::{Mat3, Se3, Vec3};

/// A collision primitive in its own frame. Capsules and cylinders lie along local z; a plane
/// is the half-space `z ≤ 0` of its frame (normal +z).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Collider {
    /// Half-space below the frame's xy-plane.
    Plane,
    /// Sphere.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
    /// Capsule along z.
    Capsule {
        /// Radius, m.
        radius: f64,
        /// Half the length of the inner segment, m.
        half_length: f64,
    },
    /// Box.
    Box {
        /// Half extents, m.
        half_extents: Vec3,
    },
    /// Cylinder along z.
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Half length, m.
        half_length: f64,
    },
}

impl From<&Shape> for Collider {
    fn from(s: &Shape) -> Self {
        match *s {
            Shape::Box { half_extents } => Collider::Box { half_extents },
            Shape::Sphere { radius } => Collider::Sphere { radius },
            Shape::Capsule { radius, length } => Collider::Capsule {
                radius,
                half_length: 0.5 * length,
            },
            Shape::Cylinder { radius, length } => Collider::Cylinder {
                radius,
                half_length: 0.5 * length,
            },
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Broad phase
// ---------------------------------------------------------------------------------------------

/// Radius of the smallest sphere about the collider's frame origin that contains it (infinite
/// for a plane).
#[inline]
pub fn bounding_radius(c: &Collider) -> f64 {
    match *c {
        Collider::Plane => f64::INFINITY,
        Collider::Sphere { radius } => radius,
        Collider::Capsule {
            radius,
            half_length,
        } => radius + half_length,
        Collider::Box { half_extents } => half_extents.norm(),
        Collider::Cylinder {
            radius,
            half_length,
        } => sqrt(radius * radius + half_length * half_length),
    }
}

/// Conservative overlap test: false only when the pair is certainly farther apart than
/// `margin`. Bounding spheres against each other; against a plane, the signed distance of the
/// sphere's centre. Two planes never touch (their contact is undefined).
#[inline]
pub fn may_touch(a: &Collider, x_a: &Se3, b: &Collider, x_b: &Se3, margin: f64) -> bool {
    match (a, b) {
        (Collider::Plane, Collider::Plane) => false,
        (Collider::Plane, other) => plane_may_touch(x_a, other, x_b, margin),
        (other, Collider::Plane) => plane_may_touch(x_b, other, x_a, margin),
        _ => {
            let reach = bounding_radius(a) + bounding_radius(b) + margin;
            reach >= 0.0 && (x_a.translation - x_b.translation).norm_squared() <= reach * reach
        }
    }
}

/// Bounding sphere of `other` against the half-space of `x_plane`.
#[inline]
fn plane_may_touch(x_plane: &Se3, other: &Collider, x_other: &Se3, margin: f64) -> bool {
    let n = plane_normal(x_plane);
    n.dot(&(x_other.translation - x_plane.translation)) <= bounding_radius(other) + margin
}

// ---------------------------------------------------------------------------------------------
// Dispatcher
// ---------------------------------------------------------------------------------------------

/// Contact points between `a` at `x_a` and `b` at `x_b` (world placements), written to `out`;
/// returns how many. Pairs closer than `margin` (gap) are reported with negative depth.
///
/// Cylinders are exact against a plane only; against every other shape a cylinder is
/// approximated by the box with half extents `(r, r, h)` that circumscribes it (slightly
/// early contact at the rim's 45° directions; the feet and links of the task are no cylinders).
pub fn collide(
    a: &Collider,
    x_a: &Se3,
    b: &Collider,
    x_b: &Se3,
    margin: f64,
    out: &mut [ContactPoint; MAX_MANIFOLD],
) -> usize {
    // The broad phase first: cheap, and it makes `collide` never report what `may_touch`
    // rejected (a separating-axis gap can underestimate the true distance).
    if !may_touch(a, x_a, b, x_b, margin) {
        return 0;
    }
    let (a, b) = (
        cylinder_as_box_unless_plane(a, b),
        cylinder_as_box_unless_plane(b, a),
    );
    let mut m = Manifold { out, n: 0, margin };
    if rank(&a) > rank(&b) {
        collide_ordered(&b, x_b, &a, x_a, &mut m);
        for p in m.out[..m.n].iter_mut() {
            p.normal = -p.normal;
        }
    } else {
        collide_ordered(&a, x_a, &b, x_b, &mut m);
    }
    m.n
}

/// Order of the arguments the pair functions take.
fn rank(c: &Collider) -> u8 {
    match c {
        Collider::Sphere { .. } => 0,
        Collider::Capsule { .. } => 1,
        Collider::Box { .. } => 2,
        Collider::Cylinder { .. } => 3,
        Collider::Plane => 4,
    }
}

/// The circumscribing box `(r, r, h)` of a cylinder unless its partner is a plane (exact).
fn cylinder_as_box_unless_plane(c: &Collider, other: &Collider) -> Collider {
    match (*c, other) {
        (Collider::Cylinder { .. }, Collider::Plane) => *c,
        (
            Collider::Cylinder {
                radius,
                half_length,
            },
            _,
        ) => Collider::Box {
            half_extents: Vec3::new(radius, radius, half_length),
        },
        _ => *c,
    }
}

/// `rank(a) ≤ rank(b)`; normals from b towards a.
fn collide_ordered(a: &Collider, x_a: &Se3, b: &Collider, x_b: &Se3, m: &mut Manifold) {
    use Collider::*;
    match (*a, *b) {
        (Sphere { radius: ra }, Sphere { radius: rb }) => {
            sphere_sphere(ra, x_a, rb, x_b, m);
        }
        (
            Sphere { radius: ra },
            Capsule {
                radius: rb,
                half_length,
            },
        ) => sphere_capsule(ra, x_a, rb, half_length, x_b, m),
        (Sphere { radius }, Box { half_extents }) => {
            sphere_box(radius, x_a, &half_extents, x_b, m);
        }
        (Sphere { radius }, Plane) => sphere_plane(radius, x_a, x_b, m),
        (
            Capsule {
                radius: ra,
                half_length: ha,
            },
            Capsule {
                radius: rb,
                half_length: hb,
            },
        ) => capsule_capsule(ra, ha, x_a, rb, hb, x_b, m),
        (
            Capsule {
                radius,
                half_length,
            },
            Box { half_extents },
        ) => capsule_box(radius, half_length, x_a, &half_extents, x_b, m),
        (
            Capsule {
                radius,
                half_length,
            },
            Plane,
        ) => capsule_plane(radius, half_length, x_a, x_b, m),
        (Box { half_extents: ha }, Box { half_extents: hb }) => {
            box_box(&ha, x_a, &hb, x_b, m);
        }
        (Box { half_extents }, Plane) => box_plane(&half_extents, x_a, x_b, m),
        (
            Cylinder {
                radius,
                half_length,
            },
            Plane,
        ) => cylinder_plane(radius, half_length, x_a, x_b, m),
        // Plane–plane, and (unreachable after the cylinder substitution) the rest.
        _ => {}
    }
}

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

/// The output buffer with its fill count; drops points beyond the margin or the capacity.
struct Manifold<'a> {
    out: &'a mut [ContactPoint; MAX_MANIFOLD],
    n: usize,
    margin: f64,
}

impl Manifold<'_> {
    /// Adds a point given a's deepest surface point along −normal (see the module doc).
    #[inline]
    fn push_from_a(&mut self, surface_a: Vec3, normal: Vec3, depth: f64) {
        if depth >= -self.margin && self.n < MAX_MANIFOLD {
            self.out[self.n] = ContactPoint {
                position: surface_a + normal * (0.5 * depth),
                normal,
                depth,
            };
            self.n += 1;
        }
    }

    /// Adds a point given its midway position directly.
    #[inline]
    fn push_mid(&mut self, position: Vec3, normal: Vec3, depth: f64) {
        if depth >= -self.margin && self.n < MAX_MANIFOLD {
            self.out[self.n] = ContactPoint {
                position,
                normal,
                depth,
            };
            self.n += 1;
        }
    }
}

/// Squared norms below this count as zero: the direction of a shorter vector is noise, and
/// its square would underflow anyway.
const TINY_NORM2: f64 = 1e-300;

#[inline]
fn sign(x: f64) -> f64 {
    if x < 0.0 {
        -1.0
    } else {
        1.0
    }
}

/// `a × b` normalised, or `None` when the two are near-parallel: the face axes of a
/// separating-axis test cover that direction, and the cross product is rounding noise.
#[inline]
fn edge_axis(a: &Vec3, b: &Vec3) -> Option<Vec3> {
    let l = a.cross(b);
    let len2 = l.norm_squared();
    if len2 < 1e-12 {
        None
    } else {
        Some(l / sqrt(len2))
    }
}

/// Half the width, along the unit `l`, of the box with half extents `h` (in its frame).
#[inline]
fn box_radius(h: &Vec3, l: &Vec3) -> f64 {
    h.x * l.x.abs() + h.y * l.y.abs() + h.z * l.z.abs()
}

/// Whether an edge axis of overlap `ov` replaces the `best` axis so far: faces are preferred
/// unless the edge is clearly better (ODE's fudge factor), so resting contacts keep a stable
/// face manifold.
#[inline]
fn edge_beats_faces(ov: f64, best: f64, face_best: f64) -> bool {
    ov < best && ov < face_best - (0.05 * face_best.abs() + 1e-9)
}

#[inline]
fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    x.max(lo).min(hi)
}

/// `(v / |v|, |v|)`, or None when `v` is too short to have a direction.
#[inline]
fn unit(v: &Vec3) -> Option<(Vec3, f64)> {
    let n2 = v.norm_squared();
    if n2 > TINY_NORM2 && n2.is_finite() {
        let n = sqrt(n2);
        Some((v / n, n))
    } else {
        None
    }
}

/// The first coordinate axis `e_i` with `|u_i| < below`, `e_z` when there is none: for
/// `below` near 1/√3, an axis well away from the unit `u` to build perpendiculars from.
#[inline]
pub fn axis_away_from(u: &Vec3, below: f64) -> Vec3 {
    if u.x.abs() < below {
        Vec3::x()
    } else if u.y.abs() < below {
        Vec3::y()
    } else {
        Vec3::z()
    }
}

/// A unit vector orthogonal to the unit vector `u`: the fallback normal when two cores coincide.
#[inline]
fn any_perpendicular(u: &Vec3) -> Vec3 {
    // Some |u_i| ≤ 1/√3 < 0.6, so |e_i − u u_i|² = 1 − u_i² ≥ 0.64.
    let e = axis_away_from(u, 0.6);
    let p = e - u * u.dot(&e);
    p / sqrt(p.norm_squared())
}

/// World normal (+z of the frame) of a plane.
#[inline]
fn plane_normal(x_plane: &Se3) -> Vec3 {
    x_plane.rotation.column(2).into()
}

#[inline]
fn axis(r: &Mat3, i: usize) -> Vec3 {
    r.column(i).into()
}

/// Parameters `(s, t)` of the closest points `c1 + s u1`, `c2 + t u2` of two segments with unit
/// directions and half lengths `h1`, `h2` (Ericson, RTCD §5.1.9, centred form; parallel
/// segments take s = 0 before clamping).
fn closest_segment_segment(
    c1: &Vec3,
    u1: &Vec3,
    h1: f64,
    c2: &Vec3,
    u2: &Vec3,
    h2: f64,
) -> (f64, f64) {
    let r = c1 - c2;
    let b = u1.dot(u2);
    let c = u1.dot(&r);
    let f = u2.dot(&r);
    let denom = 1.0 - b * b;
    let mut s = if denom > 1e-12 {
        clamp((b * f - c) / denom, -h1, h1)
    } else {
        0.0
    };
    let mut t = f + s * b;
    if t < -h2 || t > h2 {
        t = clamp(t, -h2, h2);
        s = clamp(t * b - c, -h1, h1);
    }
    (s, t)
}

/// Two spheres (centres `c_a`, `c_b`): the core of every sphere-swept pair. `fallback` is the
/// normal when the centres coincide.
#[inline]
fn spheres(c_a: &Vec3, r_a: f64, c_b: &Vec3, r_b: f64, fallback: Vec3, m: &mut Manifold) {
    let (normal, dist) = unit(&(c_a - c_b)).unwrap_or((fallback, 0.0));
    m.push_from_a(c_a - normal * r_a, normal, r_a + r_b - dist);
}

/// A sphere against the half-space with world normal `n` through `p0`.
#[inline]
fn sphere_halfspace(c: &Vec3, r: f64, n: &Vec3, p0: &Vec3, m: &mut Manifold) {
    m.push_from_a(c - n * r, *n, r - n.dot(&(c - p0)));
}

// ---------------------------------------------------------------------------------------------
// Pair functions (normals from the second shape towards the first)
// ---------------------------------------------------------------------------------------------

/// Sphere–sphere: centre distance.
fn sphere_sphere(r_a: f64, x_a: &Se3, r_b: f64, x_b: &Se3, m: &mut Manifold) {
    spheres(&x_a.translation, r_a, &x_b.translation, r_b, Vec3::z(), m);
}

/// Sphere–plane: signed distance of the centre.
fn sphere_plane(r: f64, x_sphere: &Se3, x_plane: &Se3, m: &mut Manifold) {
    let n = plane_normal(x_plane);
    sphere_halfspace(&x_sphere.translation, r, &n, &x_plane.translation, m);
}

/// Sphere–capsule: sphere–sphere against the closest point of the capsule's segment.
fn sphere_capsule(r_a: f64, x_a: &Se3, r_b: f64, h_b: f64, x_b: &Se3, m: &mut Manifold) {
    let u = axis(&x_b.rotation, 2);
    let c = &x_a.translation;
    let s = clamp(u.dot(&(c - x_b.translation)), -h_b, h_b);
    let q = x_b.translation + u * s;
    spheres(c, r_a, &q, r_b, any_perpendicular(&u), m);
}

/// Sphere–box: closest point by clamping the centre to the box in its frame; a centre inside
/// pushes out through the nearest face.
fn sphere_box(r: f64, x_sphere: &Se3, h: &Vec3, x_box: &Se3, m: &mut Manifold) {
    let c = &x_sphere.translation;
    let c_box = x_box.rotation.transpose() * (c - x_box.translation);
    let q_box = Vec3::new(
        clamp(c_box.x, -h.x, h.x),
        clamp(c_box.y, -h.y, h.y),
        clamp(c_box.z, -h.z, h.z),
    );
    if let Some((n_box, dist)) = unit(&(c_box - q_box)) {
        let normal = x_box.rotation * n_box;
        m.push_from_a(c - normal * r, normal, r - dist);
        return;
    }
    // Inside (or on the surface): the face with the least distance to the centre.
    let mut k = 0;
    let mut best = f64::INFINITY;
    for i in 0..3 {
        let d = h[i] - c_box[i].abs();
        if d < best {
            best = d;
            k = i;
        }
    }
    let normal = axis(&x_box.rotation, k) * sign(c_box[k]);
    m.push_from_a(c - normal * r, normal, r + best);
}

/// Capsule–plane: the two end spheres against the half-space (two points when lying flat).
fn capsule_plane(r: f64, h: f64, x_capsule: &Se3, x_plane: &Se3, m: &mut Manifold) {
    let n = plane_normal(x_plane);
    let u = axis(&x_capsule.rotation, 2);
    for s in [-h, h] {
        let c = x_capsule.translation + u * s;
        sphere_halfspace(&c, r, &n, &x_plane.translation, m);
    }
}

/// Capsule–capsule: closest points of the two segments; nearly parallel segments give the two
/// ends of their overlap instead, so that capsules lying side by side do not rock.
fn capsule_capsule(r_a: f64, h_a: f64, x_a: &Se3, r_b: f64, h_b: f64, x_b: &Se3, m: &mut Manifold) {
    let (c_a, c_b) = (&x_a.translation, &x_b.translation);
    let u_a = axis(&x_a.rotation, 2);
    let u_b = axis(&x_b.rotation, 2);
    let fallback = any_perpendicular(&u_a);
    let b = u_a.dot(&u_b);
    // Parallel within ~1e-5 rad.
    if 1.0 - b * b < 1e-10 {
        let r = c_a - c_b;
        let c = u_a.dot(&r);
        let f = u_b.dot(&r);
        // b's ends on a's line (s-coordinates), intersected with a's segment.
        let (e0, e1) = (-h_b * b - c, h_b * b - c);
        let lo = e0.min(e1).max(-h_a);
        let hi = e0.max(e1).min(h_a);
        if hi - lo > 1e-9 * (h_a + h_b) {
            for s in [lo, hi] {
                let t = clamp(f + s * b, -h_b, h_b);
                spheres(&(c_a + u_a * s), r_a, &(c_b + u_b * t), r_b, fallback, m);
            }
            return;
        }
    }
    let (s, t) = closest_segment_segment(c_a, &u_a, h_a, c_b, &u_b, h_b);
    spheres(&(c_a + u_a * s), r_a, &(c_b + u_b * t), r_b, fallback, m);
}

/// Squared distance from `p` to the box `[−h, h]` (box frame).
#[inline]
fn box_dist2(p: &Vec3, h: &Vec3) -> f64 {
    let mut d2 = 0.0;
    for i in 0..3 {
        let e = (p[i].abs() - h[i]).max(0.0);
        d2 += e * e;
    }
    d2
}

/// Parameter `s ∈ [−hl, hl]` of the point of the segment `a + s u` nearest the box `[−h, h]`
/// (box frame), and its squared distance. The squared distance is convex and piecewise
/// quadratic in `s`, with breaks where a coordinate crosses a face plane (≤ 6): each piece is
/// minimised in closed form.
fn segment_box_closest(a: &Vec3, u: &Vec3, hl: f64, h: &Vec3) -> (f64, f64) {
    let mut breaks = [0.0; 8];
    breaks[0] = -hl;
    breaks[1] = hl;
    let mut nb = 2;
    for i in 0..3 {
        if u[i] != 0.0 {
            for side in [-1.0, 1.0] {
                let s = (side * h[i] - a[i]) / u[i];
                if s > -hl && s < hl {
                    breaks[nb] = s;
                    nb += 1;
                }
            }
        }
    }
    // Insertion sort: at most 8 entries.
    for i in 1..nb {
        let mut j = i;
        while j > 0 && breaks[j - 1] > breaks[j] {
            breaks.swap(j - 1, j);
            j -= 1;
        }
    }
    let mut best_s = hl;
    let mut best = box_dist2(&(a + u * hl), h);
    for k in 0..nb - 1 {
        let (s0, s1) = (breaks[k], breaks[k + 1]);
        let mid = 0.5 * (s0 + s1);
        // f(s) = Σ over the coordinates outside their slab of (a_i + s u_i − σ_i h_i)².
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..3 {
            let x = a[i] + mid * u[i];
            let sigma = if x > h[i] {
                1.0
            } else if x < -h[i] {
                -1.0
            } else {
                continue;
            };
            num += u[i] * (a[i] - sigma * h[i]);
            den += u[i] * u[i];
        }
        // Inside every slab over the whole piece: its midpoint is strictly inside the box,
        // where a break point could round to just outside.
        let s = if den > 0.0 {
            clamp(-num / den, s0, s1)
        } else {
            mid
        };
        let d2 = box_dist2(&(a + u * s), h);
        if d2 < best {
            best = d2;
            best_s = s;
        }
    }
    (best_s, best)
}

/// The sub-interval of `s ∈ [−hl, hl]` where the segment `a + s u` lies within the slabs
/// `|x_j| ≤ h_j` for `j ≠ k` (over face k's rectangle), or None when empty.
fn segment_over_face(a: &Vec3, u: &Vec3, hl: f64, h: &Vec3, k: usize) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (-hl, hl);
    for j in 0..3 {
        if j == k {
            continue;
        }
        if u[j] != 0.0 {
            let s1 = (-h[j] - a[j]) / u[j];
            let s2 = (h[j] - a[j]) / u[j];
            lo = lo.max(s1.min(s2));
            hi = hi.min(s1.max(s2));
        } else if a[j].abs() > h[j] {
            return None;
        }
    }
    (lo <= hi).then_some((lo, hi))
}

/// Capsule–box, in the box frame. Separated: the exact closest point of the segment to the
/// box (piecewise-quadratic minimisation); over a face, the segment clipped to the face gives
/// up to two points. Intersecting: SAT over the 3 face normals and the 3 `u × e_i`, then the
/// clipped segment (face) or the closest points to the box edge (edge).
fn capsule_box(r: f64, hl: f64, x_capsule: &Se3, h: &Vec3, x_box: &Se3, m: &mut Manifold) {
    let rot = &x_box.rotation;
    let a = rot.transpose() * (x_capsule.translation - x_box.translation);
    let u = rot.transpose() * axis(&x_capsule.rotation, 2);
    let at = |s: f64| a + u * s;
    // World point of the segment, the contact from it along a box-frame normal.
    let mut push = |s: f64, n_box: &Vec3, depth: f64| {
        let normal = rot * n_box;
        let p = x_box.translation + rot * at(s);
        m.push_from_a(p - normal * r, normal, depth);
    };

    let (s_min, d2) = segment_box_closest(&a, &u, hl, h);
    let p = at(s_min);
    let outside: [bool; 3] = core::array::from_fn(|i| p[i].abs() > h[i]);
    // Within 1e-12 m counts as touching: the separated paths below assume the whole segment
    // lies outside the box.
    let n_outside = if d2 > 1e-24 {
        outside.iter().filter(|&&o| o).count()
    } else {
        0
    };
    if n_outside == 1 {
        // Over face k: clip the segment to the face's rectangle; each end's distance to the
        // face plane is its distance to the box.
        let k = outside.iter().position(|&o| o).unwrap_or(0);
        let sigma = sign(p[k]);
        let mut n_box = Vec3::zeros();
        n_box[k] = sigma;
        let dist_at = |s: f64| sigma * at(s)[k] - h[k];
        match segment_over_face(&a, &u, hl, h, k) {
            Some((lo, hi)) if hi - lo > 1e-12 => {
                push(lo, &n_box, r - dist_at(lo));
                push(hi, &n_box, r - dist_at(hi));
            }
            _ => push(s_min, &n_box, r - dist_at(s_min)),
        }
        return;
    }
    if n_outside >= 2 {
        let q = Vec3::new(
            clamp(p.x, -h.x, h.x),
            clamp(p.y, -h.y, h.y),
            clamp(p.z, -h.z, h.z),
        );
        if let Some((n_box, dist)) = unit(&(p - q)) {
            push(s_min, &n_box, r - dist);
            return;
        }
    }

    // The segment touches the box: least-overlap axis among the box faces and u × e_i
    // (complete for segment vs box), the capsule radius added to every overlap.
    let mut best = f64::INFINITY;
    let mut best_n = Vec3::z();
    let mut best_face: Option<usize> = None;
    for k in 0..3 {
        let ov = h[k] + hl * u[k].abs() + r - a[k].abs();
        if ov < best {
            best = ov;
            let mut n = Vec3::zeros();
            n[k] = sign(a[k]);
            best_n = n;
            best_face = Some(k);
        }
    }
    let face_best = best;
    let mut best_edge = 0;
    for i in 0..3 {
        let Some(l) = edge_axis(&u, &Vec3::ith(i, 1.0)) else {
            continue;
        };
        let ov = box_radius(h, &l) + r - a.dot(&l).abs();
        if edge_beats_faces(ov, best, face_best) {
            best = ov;
            best_n = l * sign(a.dot(&l));
            best_face = None;
            best_edge = i;
        }
    }
    match best_face {
        Some(k) => {
            let sigma = best_n[k];
            let depth_at = |s: f64| r + h[k] - sigma * at(s)[k];
            match segment_over_face(&a, &u, hl, h, k) {
                Some((lo, hi)) if hi - lo > 1e-12 => {
                    push(lo, &best_n, depth_at(lo));
                    push(hi, &best_n, depth_at(hi));
                }
                Some((lo, hi)) => push(0.5 * (lo + hi), &best_n, depth_at(0.5 * (lo + hi))),
                None => {
                    // Only rounding gets here: the deepest end along the axis.
                    let s = -sigma * sign(u[k]) * hl;
                    push(s, &best_n, depth_at(s));
                }
            }
        }
        None => {
            // The box edge along e_i that supports the box along the normal.
            let i = best_edge;
            let mut c_edge = Vec3::zeros();
            for j in 0..3 {
                if j != i {
                    c_edge[j] = sign(best_n[j]) * h[j];
                }
            }
            let mut e = Vec3::zeros();
            e[i] = 1.0;
            let (s, _) = closest_segment_segment(&a, &u, hl, &c_edge, &e, h[i]);
            push(s, &best_n, best);
        }
    }
}

/// Box–plane: the (up to 4) deepest of the 8 corners by signed distance.
fn box_plane(h: &Vec3, x_box: &Se3, x_plane: &Se3, m: &mut Manifold) {
    let n = plane_normal(x_plane);
    let d0 = n.dot(&(x_box.translation - x_plane.translation));
    let e: [f64; 3] = core::array::from_fn(|i| h[i] * n.dot(&axis(&x_box.rotation, i)));
    if d0 - e[0].abs() - e[1].abs() - e[2].abs() > m.margin {
        return;
    }
    let mut keep = Deepest::new();
    for c in 0..8 {
        let s: [f64; 3] = core::array::from_fn(|i| if (c >> i) & 1 == 1 { 1.0 } else { -1.0 });
        let depth = -(d0 + s[0] * e[0] + s[1] * e[1] + s[2] * e[2]);
        let corner_box = Vec3::new(s[0] * h.x, s[1] * h.y, s[2] * h.z);
        keep.offer(x_box.act_point(&corner_box), depth);
    }
    keep.emit(&n, m);
}

/// Cylinder–plane, exact: the deepest rim point of the lower cap, its opposite and the two at
/// ±90° (the four rim samples of a cap lying flat), and the deepest rim point of the upper
/// cap (the second end of a cylinder lying on its side); the 4 deepest are kept.
fn cylinder_plane(r: f64, hl: f64, x_cyl: &Se3, x_plane: &Se3, m: &mut Manifold) {
    let n = plane_normal(x_plane);
    let w = axis(&x_cyl.rotation, 2);
    let nw = n.dot(&w);
    let cap_low = x_cyl.translation - w * (sign(nw) * hl);
    let cap_high = x_cyl.translation + w * (sign(nw) * hl);
    // Downhill direction in the cap's plane, any when the cap is flat.
    let v = unit(&(n - w * nw)).map_or_else(|| any_perpendicular(&w), |(v, _)| v);
    let t = w.cross(&v);
    let mut keep = Deepest::new();
    for p in [
        cap_low - v * r,
        cap_low + t * r,
        cap_low - t * r,
        cap_low + v * r,
        cap_high - v * r,
    ] {
        keep.offer(p, -n.dot(&(p - x_plane.translation)));
    }
    keep.emit(&n, m);
}

/// The 4 deepest of a few candidate points of shape a against a plane (a's surface points).
struct Deepest {
    points: [(Vec3, f64); MAX_MANIFOLD],
    n: usize,
}

impl Deepest {
    fn new() -> Self {
        Self {
            points: [(Vec3::zeros(), f64::NEG_INFINITY); MAX_MANIFOLD],
            n: 0,
        }
    }

    /// Keeps `points` sorted by decreasing depth.
    fn offer(&mut self, p: Vec3, depth: f64) {
        let mut i = self.n.min(MAX_MANIFOLD - 1);
        if self.n == MAX_MANIFOLD && depth <= self.points[i].1 {
            return;
        }
        self.points[i] = (p, depth);
        while i > 0 && self.points[i - 1].1 < self.points[i].1 {
            self.points.swap(i - 1, i);
            i -= 1;
        }
        self.n = (self.n + 1).min(MAX_MANIFOLD);
    }

    fn emit(&self, normal: &Vec3, m: &mut Manifold) {
        for &(p, depth) in &self.points[..self.n] {
            m.push_from_a(p, *normal, depth);
        }
    }
}

/// Most vertices of the incident face after clipping (4 + one per clipping plane, with room
/// for rounding).
const CLIP_CAPACITY: usize = 16;

/// A polygon of at most [`CLIP_CAPACITY`] vertices.
#[derive(Clone, Copy)]
struct Polygon {
    v: [Vec3; CLIP_CAPACITY],
    n: usize,
}

impl Polygon {
    /// Sutherland–Hodgman against the half-space `sigma · x_j ≤ bound`.
    fn clip(&self, j: usize, sigma: f64, bound: f64) -> Polygon {
        let mut out = Polygon {
            v: [Vec3::zeros(); CLIP_CAPACITY],
            n: 0,
        };
        for i in 0..self.n {
            let p = self.v[i];
            let q = self.v[(i + 1) % self.n];
            let dp = sigma * p[j] - bound;
            let dq = sigma * q[j] - bound;
            if dp <= 0.0 && out.n < CLIP_CAPACITY {
                out.v[out.n] = p;
                out.n += 1;
            }
            // dp − dq ≠ 0 whenever the signs differ.
            if (dp <= 0.0) != (dq <= 0.0) && out.n < CLIP_CAPACITY {
                out.v[out.n] = p + (q - p) * (dp / (dp - dq));
                out.n += 1;
            }
        }
        out
    }
}

/// Which axis separates (or least overlaps) two boxes.
#[derive(Clone, Copy)]
enum BoxAxis {
    FaceA(usize),
    FaceB(usize),
    Edge(usize, usize),
}

/// Box–box: SAT over the 15 axes (3 + 3 face normals, 9 edge crosses) for the least-overlap
/// axis; a face axis clips the incident face against the reference face's side planes
/// (Sutherland–Hodgman) and keeps ≤ 4 points (the deepest, then maximal spread); an edge axis
/// gives one point between the closest points of the two edges.
fn box_box(h_a: &Vec3, x_a: &Se3, h_b: &Vec3, x_b: &Se3, m: &mut Manifold) {
    let margin = m.margin;
    let (ra, rb) = (&x_a.rotation, &x_b.rotation);
    // b's axes and centre in a's frame: r[(i, j)] = a_i · b_j.
    let r = ra.transpose() * rb;
    let t = ra.transpose() * (x_b.translation - x_a.translation);
    let abs_r = r.abs();

    let mut best = f64::INFINITY;
    let mut best_axis = BoxAxis::FaceA(0);
    for i in 0..3 {
        let proj_b = h_b.x * abs_r[(i, 0)] + h_b.y * abs_r[(i, 1)] + h_b.z * abs_r[(i, 2)];
        let ov = h_a[i] + proj_b - t[i].abs();
        if ov < -margin {
            return;
        }
        if ov < best {
            best = ov;
            best_axis = BoxAxis::FaceA(i);
        }
    }
    for j in 0..3 {
        let proj_a = h_a.x * abs_r[(0, j)] + h_a.y * abs_r[(1, j)] + h_a.z * abs_r[(2, j)];
        let t_j = t.dot(&r.column(j));
        let ov = proj_a + h_b[j] - t_j.abs();
        if ov < -margin {
            return;
        }
        if ov < best {
            best = ov;
            best_axis = BoxAxis::FaceB(j);
        }
    }
    let face_best = best;
    // Edge axes a_i × b_j.
    let mut best_edge_n = Vec3::zeros();
    for i in 0..3 {
        for j in 0..3 {
            let b_j: Vec3 = r.column(j).into();
            let Some(l) = edge_axis(&Vec3::ith(i, 1.0), &b_j) else {
                continue;
            };
            let proj_a = box_radius(h_a, &l);
            let proj_b = box_radius(h_b, &(r.transpose() * l));
            let t_l = t.dot(&l);
            let ov = proj_a + proj_b - t_l.abs();
            if ov < -margin {
                return;
            }
            if edge_beats_faces(ov, best, face_best) {
                best = ov;
                best_axis = BoxAxis::Edge(i, j);
                best_edge_n = l * sign(t_l);
            }
        }
    }

    match best_axis {
        BoxAxis::Edge(i, j) => {
            // n from a towards b, world.
            let n = ra * best_edge_n;
            let mut c_a = x_a.translation;
            let mut c_b = x_b.translation;
            for k in 0..3 {
                let a_k = axis(ra, k);
                let b_k = axis(rb, k);
                if k != i {
                    c_a += a_k * (sign(n.dot(&a_k)) * h_a[k]);
                }
                if k != j {
                    c_b -= b_k * (sign(n.dot(&b_k)) * h_b[k]);
                }
            }
            let (u_a, u_b) = (axis(ra, i), axis(rb, j));
            let (s, tt) = closest_segment_segment(&c_a, &u_a, h_a[i], &c_b, &u_b, h_b[j]);
            let p = 0.5 * ((c_a + u_a * s) + (c_b + u_b * tt));
            m.push_mid(p, -n, best);
        }
        BoxAxis::FaceA(k) => {
            let n_ref = axis(ra, k) * sign(t[k]);
            box_face_clip(x_a, h_a, k, &n_ref, x_b, h_b, m);
            // n_ref points from a to b; the manifold's normals from b to a.
            for p in m.out[..m.n].iter_mut() {
                p.normal = -p.normal;
            }
        }
        BoxAxis::FaceB(k) => {
            let n_ref = axis(rb, k) * -sign(t.dot(&r.column(k)));
            box_face_clip(x_b, h_b, k, &n_ref, x_a, h_a, m);
        }
    }
}

/// The face-contact manifold of box–box: the incident box's face most anti-parallel to the
/// reference face's outward normal `n_ref` (world), clipped to the reference face's rectangle
/// in the reference frame; each vertex's depth is its distance below the reference face.
/// Writes normals `n_ref` (from the reference box towards the incident one).
fn box_face_clip(
    x_ref: &Se3,
    h_ref: &Vec3,
    k: usize,
    n_ref: &Vec3,
    x_inc: &Se3,
    h_inc: &Vec3,
    m: &mut Manifold,
) {
    let rot_ref = &x_ref.rotation;
    let rot_inc = &x_inc.rotation;
    // Incident face: the incident box's face normal closest to −n_ref.
    let dots: [f64; 3] = core::array::from_fn(|j| n_ref.dot(&axis(rot_inc, j)));
    let mut f = 0;
    for j in 1..3 {
        if dots[j].abs() > dots[f].abs() {
            f = j;
        }
    }
    let (f1, f2) = ((f + 1) % 3, (f + 2) % 3);
    let face_centre = x_inc.translation - axis(rot_inc, f) * (sign(dots[f]) * h_inc[f]);
    let e1 = axis(rot_inc, f1) * h_inc[f1];
    let e2 = axis(rot_inc, f2) * h_inc[f2];
    // The face in the reference frame, vertices in order round it.
    let to_ref = |p: Vec3| rot_ref.transpose() * (p - x_ref.translation);
    let mut poly = Polygon {
        v: [Vec3::zeros(); CLIP_CAPACITY],
        n: 4,
    };
    poly.v[0] = to_ref(face_centre + e1 + e2);
    poly.v[1] = to_ref(face_centre - e1 + e2);
    poly.v[2] = to_ref(face_centre - e1 - e2);
    poly.v[3] = to_ref(face_centre + e1 - e2);
    for j in [(k + 1) % 3, (k + 2) % 3] {
        poly = poly.clip(j, 1.0, h_ref[j]);
        poly = poly.clip(j, -1.0, h_ref[j]);
    }
    // Reference-frame sign of the face: n_ref = sigma · ref axis k.
    let sigma = sign(n_ref.dot(&axis(rot_ref, k)));
    let mut cand = [(Vec3::zeros(), 0.0); CLIP_CAPACITY];
    let mut nc = 0;
    for v in &poly.v[..poly.n] {
        let depth = h_ref[k] - sigma * v[k];
        if depth >= -m.margin {
            // Midway: from the incident surface half the depth out along n_ref.
            cand[nc] = (x_ref.act_point(v) + n_ref * (0.5 * depth), depth);
            nc += 1;
        }
    }
    if nc == 0 {
        // Clipping lost everything (only at grazing configurations): the incident box's
        // deepest corner.
        let mut v = x_inc.translation;
        for j in 0..3 {
            v -= axis(rot_inc, j) * (sign(dots[j]) * h_inc[j]);
        }
        let depth = h_ref[k] - sigma * to_ref(v)[k];
        m.push_mid(v + n_ref * (0.5 * depth), *n_ref, depth);
        return;
    }
    for &i in reduce_manifold(&cand[..nc], n_ref)
        .iter()
        .take(nc.min(MAX_MANIFOLD))
    {
        m.push_mid(cand[i].0, *n_ref, cand[i].1);
    }
}

/// Indices of ≤ 4 of `cand` (position, depth): the deepest, the farthest from it, and the
/// farthest from that diagonal on each side of it (the spread of a stable support polygon;
/// Bullet's manifold reduction in spirit). Choosing by side, not by |distance|, keeps the
/// choice stable for a clipped rectangle, whose two other corners are equally far.
fn reduce_manifold(cand: &[(Vec3, f64)], n: &Vec3) -> [usize; MAX_MANIFOLD] {
    let nc = cand.len();
    if nc <= MAX_MANIFOLD {
        return [0, 1, 2, 3];
    }
    let argmax = |score: &dyn Fn(usize) -> f64, skip: &[usize]| -> usize {
        let mut best = usize::MAX;
        let mut best_v = f64::NEG_INFINITY;
        for i in 0..nc {
            if skip.contains(&i) {
                continue;
            }
            let v = score(i);
            if best == usize::MAX || v > best_v {
                best = i;
                best_v = v;
            }
        }
        best
    };
    let p = |i: usize| cand[i].0;
    // Twice the signed area of (a, b, c) seen along n.
    let area = |a: usize, b: usize, c: usize| (p(b) - p(a)).cross(&(p(c) - p(a))).dot(n);
    let i0 = argmax(&|i| cand[i].1, &[]);
    let i1 = argmax(&|i| (p(i) - p(i0)).norm_squared(), &[i0]);
    let i2 = argmax(&|i| area(i0, i1, i), &[i0, i1]);
    let i3 = argmax(&|i| -area(i0, i1, i), &[i0, i1, i2]);
    if area(i0, i1, i3) < 0.0 || area(i0, i1, i2) <= 0.0 {
        return [i0, i1, i2, i3];
    }
    // Everything on one side of the diagonal (it is a hull edge): the point that enlarges the
    // triangle most, i.e. the most negative area outside one of its (counter-clockwise) edges.
    let tri = [i0, i1, i2];
    let gain = |i: usize| {
        (0..3)
            .map(|e| -area(tri[e], tri[(e + 1) % 3], i))
            .fold(f64::NEG_INFINITY, f64::max)
    };
    [i0, i1, i2, argmax(&gain, &[i0, i1, i2])]
}
