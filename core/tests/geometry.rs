//! Narrow and broad phase: every pair against an analytic answer or a brute-force search where
//! one is cheap, and the laws every pair must satisfy (proptest): swapping the shapes flips
//! the normals, a common rigid motion moves the contacts with it, shapes farther apart than
//! the margin give nothing, and the broad phase never rejects a pair that touches.

use cojump_core::contact::geometry::{bounding_radius, collide, may_touch, Collider};
use cojump_core::contact::{ContactPoint, MAX_MANIFOLD};
use cojump_core::spatial::{quaternion_xyzw_to_matrix, Mat3, Se3, Vec3};
use proptest::prelude::*;

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 2000,
        // No regression files: failures print their minimal input.
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

fn contacts(a: &Collider, x_a: &Se3, b: &Collider, x_b: &Se3, margin: f64) -> Vec<ContactPoint> {
    let mut out = [ContactPoint::default(); MAX_MANIFOLD];
    let n = collide(a, x_a, b, x_b, margin, &mut out);
    assert!(n <= MAX_MANIFOLD);
    let pts = out[..n].to_vec();
    for p in &pts {
        assert!(
            p.position.iter().all(|x| x.is_finite()) && p.depth.is_finite(),
            "non-finite contact {p:?} for {a:?} at {x_a:?} vs {b:?} at {x_b:?}"
        );
        assert!(
            (p.normal.norm() - 1.0).abs() < 1e-9,
            "normal not unit: {p:?} for {a:?} vs {b:?}"
        );
        assert!(p.depth >= -margin - 1e-12, "depth beyond margin: {p:?}");
    }
    pts
}

/// [`contacts`] of `shape` at `x` against the plane at `x_plane`.
fn plane_contacts(shape: &Collider, x: &Se3, x_plane: &Se3, margin: f64) -> Vec<ContactPoint> {
    contacts(shape, x, &Collider::Plane, x_plane, margin)
}

fn deepest(pts: &[ContactPoint]) -> ContactPoint {
    *pts.iter()
        .max_by(|p, q| p.depth.partial_cmp(&q.depth).unwrap())
        .expect("no contact")
}

fn rotation() -> impl Strategy<Value = Mat3> {
    prop::array::uniform4(-1.0..1.0f64)
        .prop_filter("degenerate quaternion", |q| {
            q.iter().map(|x| x * x).sum::<f64>() > 1e-2
        })
        .prop_map(quaternion_xyzw_to_matrix)
}

fn vec3(lo: f64, hi: f64) -> impl Strategy<Value = Vec3> {
    prop::array::uniform3(lo..hi).prop_map(Vec3::from)
}

fn placement(spread: f64) -> impl Strategy<Value = Se3> {
    (rotation(), vec3(-spread, spread)).prop_map(|(r, t)| Se3::new(r, t))
}

/// A capsule's or cylinder's radius and half length (from `hl_min`), its placement, the
/// plane's placement and a margin.
fn on_plane(hl_min: f64) -> impl Strategy<Value = (f64, f64, Se3, Se3, f64)> {
    (
        0.01..0.4f64,
        hl_min..0.6f64,
        placement(1.0),
        placement(1.0),
        0.0..0.05f64,
    )
}

fn collider() -> impl Strategy<Value = Collider> {
    prop_oneof![
        Just(Collider::Plane),
        (0.01..0.6f64).prop_map(|radius| Collider::Sphere { radius }),
        (0.01..0.4f64, 0.0..0.6f64).prop_map(|(radius, half_length)| Collider::Capsule {
            radius,
            half_length
        }),
        vec3(0.01, 0.6).prop_map(|half_extents| Collider::Box { half_extents }),
        (0.01..0.4f64, 0.01..0.6f64).prop_map(|(radius, half_length)| Collider::Cylinder {
            radius,
            half_length
        }),
    ]
}

/// No contact where the brute-force `depth` is clearly below `−margin`; where it is clearly
/// above, contacts whose deepest point has that depth.
fn assert_deepest(pts: &[ContactPoint], depth: f64, margin: f64) -> Result<(), TestCaseError> {
    if depth < -margin - 1e-6 {
        prop_assert!(pts.is_empty());
    } else if depth > -margin + 1e-6 {
        prop_assert!(!pts.is_empty());
        prop_assert!(
            (deepest(pts).depth - depth).abs() < 1e-9,
            "{:?} vs {}",
            pts,
            depth
        );
    }
    Ok(())
}

/// Pairs `pts` and `expected` point by point (nearest position) and checks each pair with `f`.
fn assert_same_set(
    pts: &[ContactPoint],
    expected: &[ContactPoint],
    tol: f64,
) -> Result<(), TestCaseError> {
    prop_assert_eq!(pts.len(), expected.len(), "{:?} vs {:?}", pts, expected);
    for e in expected {
        let p = pts
            .iter()
            .min_by(|p, q| {
                let dp = (p.position - e.position).norm() + (p.normal - e.normal).norm();
                let dq = (q.position - e.position).norm() + (q.normal - e.normal).norm();
                dp.partial_cmp(&dq).unwrap()
            })
            .unwrap();
        prop_assert!(
            (p.position - e.position).norm() < tol
                && (p.normal - e.normal).norm() < tol
                && (p.depth - e.depth).abs() < tol,
            "{:?} has no match in {:?}",
            e,
            pts
        );
    }
    Ok(())
}

fn flipped(pts: &[ContactPoint]) -> Vec<ContactPoint> {
    pts.iter()
        .map(|p| ContactPoint {
            normal: -p.normal,
            ..*p
        })
        .collect()
}

fn moved(t: &Se3, pts: &[ContactPoint]) -> Vec<ContactPoint> {
    pts.iter()
        .map(|p| ContactPoint {
            position: t.act_point(&p.position),
            normal: t.rotation * p.normal,
            depth: p.depth,
        })
        .collect()
}

/// Distance from `p` (box frame) to the box `[−h, h]` and the closest point, by clamping.
fn clamp_to_box(p: &Vec3, h: &Vec3) -> Vec3 {
    Vec3::new(
        p.x.clamp(-h.x, h.x),
        p.y.clamp(-h.y, h.y),
        p.z.clamp(-h.z, h.z),
    )
}

/// Closest point parameter on the segment `c + t u`, `|t| ≤ h`, to `p`.
fn closest_on_segment(p: &Vec3, c: &Vec3, u: &Vec3, h: f64) -> Vec3 {
    c + u * u.dot(&(p - c)).clamp(-h, h)
}

fn z_axis(x: &Se3) -> Vec3 {
    x.rotation.column(2).into()
}

fn world(r: Mat3, t: Vec3) -> Se3 {
    Se3::new(r, t)
}

// ---------------------------------------------------------------------------------------------
// Laws for every pair type
// ---------------------------------------------------------------------------------------------

proptest! {
    #![proptest_config(config())]

    #[test]
    fn swapping_flips_normals_and_keeps_points(
        a in collider(), b in collider(), x_a in placement(1.0), x_b in placement(1.0),
        margin in 0.0..0.05f64,
    ) {
        let ab = contacts(&a, &x_a, &b, &x_b, margin);
        let ba = contacts(&b, &x_b, &a, &x_a, margin);
        assert_same_set(&ba, &flipped(&ab), 1e-9)?;
    }

    #[test]
    fn contacts_move_with_a_common_rigid_motion(
        a in collider(), b in collider(), x_a in placement(1.0), x_b in placement(1.0),
        t in placement(5.0), margin in 0.0..0.05f64,
    ) {
        let before = contacts(&a, &x_a, &b, &x_b, margin);
        let after = contacts(&a, &t.compose(&x_a), &b, &t.compose(&x_b), margin);
        let expected = moved(&t, &before);
        let boxy = |c: &Collider| matches!(c, Collider::Box { .. } | Collider::Cylinder { .. });
        if boxy(&a) && boxy(&b) && before.len() == MAX_MANIFOLD {
            // A box–box face manifold reduced from more than 4 clipped vertices: which 4 are
            // kept may flip with rounding (near-equal spreads), the deepest point may not.
            prop_assert_eq!(after.len(), MAX_MANIFOLD);
            assert_same_set(&[deepest(&after)], &[deepest(&expected)], 1e-8)?;
        } else {
            assert_same_set(&after, &expected, 1e-8)?;
        }
    }

    #[test]
    fn broad_phase_never_rejects_a_contact(
        a in collider(), b in collider(), x_a in placement(1.0), x_b in placement(1.0),
        margin in 0.0..0.05f64,
    ) {
        let pts = contacts(&a, &x_a, &b, &x_b, margin);
        if !pts.is_empty() {
            prop_assert!(may_touch(&a, &x_a, &b, &x_b, margin));
        }
        // Separated bounding spheres (or a plane below the sphere) can't touch.
        if !may_touch(&a, &x_a, &b, &x_b, margin) {
            prop_assert!(pts.is_empty());
        }
    }

    #[test]
    fn bounding_radius_contains_the_shape(c in collider(), x in placement(1.0), dir in vec3(-1.0, 1.0)) {
        let r = bounding_radius(&c);
        // A plane's support is unbounded; every other shape's support point lies inside.
        if let Collider::Plane = c {
            prop_assert!(r == f64::INFINITY);
            return Ok(());
        }
        prop_assume!(dir.norm() > 1e-3);
        let n = dir.normalize();
        // Its support point along n, found by colliding with a plane far along n: the deepest
        // point of the shape against the plane {n · p ≤ 10} flipped is the support point.
        let far = Se3::new(frame_with_z(&-n), x.translation + n * (r + 1.0));
        let pts = plane_contacts(&c, &x, &far, 10.0);
        for p in pts {
            // depth = −(gap to the plane); the gap is ≥ 1 exactly when the shape stays within r.
            prop_assert!(-p.depth >= 1.0 - 1e-9, "{c:?}: {p:?}");
        }
    }
}

/// A rotation whose z column is the unit vector `z`.
fn frame_with_z(z: &Vec3) -> Mat3 {
    let t = if z.x.abs() < 0.6 {
        Vec3::x()
    } else {
        Vec3::y()
    };
    let x = (t - z * z.dot(&t)).normalize();
    let y = z.cross(&x);
    Mat3::from_columns(&[x, y, *z])
}

// ---------------------------------------------------------------------------------------------
// Spheres
// ---------------------------------------------------------------------------------------------

proptest! {
    #![proptest_config(config())]

    #[test]
    fn sphere_sphere_matches_the_centre_distance(
        ra in 0.01..0.5f64, rb in 0.01..0.5f64, x_a in placement(0.6), x_b in placement(0.6),
        margin in 0.0..0.05f64,
    ) {
        let (a, b) = (Collider::Sphere { radius: ra }, Collider::Sphere { radius: rb });
        let pts = contacts(&a, &x_a, &b, &x_b, margin);
        let d = x_a.translation - x_b.translation;
        let depth = ra + rb - d.norm();
        if depth < -margin {
            prop_assert!(pts.is_empty());
            return Ok(());
        }
        prop_assert_eq!(pts.len(), 1);
        let n = d.normalize();
        let mid = 0.5 * (x_a.translation + x_b.translation) + n * (0.5 * (rb - ra));
        prop_assert!((pts[0].depth - depth).abs() < 1e-12);
        prop_assert!((pts[0].normal - n).norm() < 1e-12);
        prop_assert!((pts[0].position - mid).norm() < 1e-12);
    }

    #[test]
    fn sphere_plane_matches_the_signed_distance(
        r in 0.01..0.5f64, x_s in placement(1.0), x_p in placement(1.0), margin in 0.0..0.05f64,
    ) {
        let pts = plane_contacts(&Collider::Sphere { radius: r }, &x_s, &x_p, margin);
        let n = z_axis(&x_p);
        let dist = n.dot(&(x_s.translation - x_p.translation));
        let depth = r - dist;
        if depth < -margin {
            prop_assert!(pts.is_empty());
            return Ok(());
        }
        prop_assert_eq!(pts.len(), 1);
        prop_assert!((pts[0].depth - depth).abs() < 1e-12);
        prop_assert!((pts[0].normal - n).norm() < 1e-12);
        // Midway between the sphere's lowest point and its projection on the plane.
        let mid = x_s.translation - n * (0.5 * (r + dist));
        prop_assert!((pts[0].position - mid).norm() < 1e-12);
    }

    #[test]
    fn sphere_box_matches_clamping(
        r in 0.01..0.5f64, h in vec3(0.01, 0.6), x_s in placement(0.8), x_b in placement(0.8),
        margin in 0.0..0.05f64,
    ) {
        let pts = contacts(
            &Collider::Sphere { radius: r }, &x_s, &Collider::Box { half_extents: h }, &x_b, margin,
        );
        let c = x_s.translation;
        let c_box = x_b.rotation.transpose() * (c - x_b.translation);
        let q = clamp_to_box(&c_box, &h);
        let (n_box, depth) = if (c_box - q).norm() > 0.0 {
            ((c_box - q).normalize(), r - (c_box - q).norm())
        } else {
            // Inside: the nearest face.
            let gaps: Vec<f64> = (0..3).map(|i| h[i] - c_box[i].abs()).collect();
            let k = (0..3).min_by(|&i, &j| gaps[i].partial_cmp(&gaps[j]).unwrap()).unwrap();
            let mut n = Vec3::zeros();
            n[k] = c_box[k].signum();
            (n, r + gaps[k])
        };
        if depth < -margin {
            prop_assert!(pts.is_empty());
            return Ok(());
        }
        prop_assert_eq!(pts.len(), 1);
        let n = x_b.rotation * n_box;
        prop_assert!((pts[0].depth - depth).abs() < 1e-12, "{:?} vs {}", pts[0], depth);
        prop_assert!((pts[0].normal - n).norm() < 1e-9);
        let mid = c - n * r + n * (0.5 * depth);
        prop_assert!((pts[0].position - mid).norm() < 1e-9);
    }

    #[test]
    fn sphere_box_face_edge_and_corner_regions(
        r in 0.01..0.3f64, h in vec3(0.05, 0.6), x_b in placement(1.0),
        g in vec3(-0.2, 0.2), f in vec3(-0.99, 0.99), region in 0usize..3,
    ) {
        // A centre outside by g on `region + 1` axes, inside the face span on the others.
        let mut c_box = Vec3::zeros();
        let mut expected_dir = Vec3::zeros();
        for i in 0..3 {
            if i <= region {
                let gap = g[i].abs() + 1e-3;
                c_box[i] = g[i].signum() * (h[i] + gap);
                expected_dir[i] = g[i].signum() * gap;
            } else {
                c_box[i] = f[i] * h[i];
            }
        }
        let x_s = Se3::from_translation(x_b.act_point(&c_box));
        let pts = contacts(
            &Collider::Sphere { radius: r }, &x_s, &Collider::Box { half_extents: h }, &x_b, 1.0,
        );
        prop_assert_eq!(pts.len(), 1);
        let n = x_b.rotation * expected_dir.normalize();
        prop_assert!((pts[0].normal - n).norm() < 1e-9);
        prop_assert!((pts[0].depth - (r - expected_dir.norm())).abs() < 1e-12);
    }

    #[test]
    fn sphere_capsule_matches_the_closest_point_of_the_segment(
        ra in 0.01..0.5f64, rb in 0.01..0.4f64, hl in 0.0..0.6f64,
        x_a in placement(0.8), x_b in placement(0.8), margin in 0.0..0.05f64,
    ) {
        let pts = contacts(
            &Collider::Sphere { radius: ra }, &x_a,
            &Collider::Capsule { radius: rb, half_length: hl }, &x_b, margin,
        );
        // Brute force: the segment sampled finely.
        let u = z_axis(&x_b);
        let d = min_convex(|s| (x_a.translation - x_b.translation - u * s).norm(), -hl, hl);
        let depth = ra + rb - d;
        if depth < -margin - 1e-6 {
            prop_assert!(pts.is_empty());
        } else if depth > -margin + 1e-6 {
            prop_assert_eq!(pts.len(), 1);
            prop_assert!((pts[0].depth - depth).abs() < 1e-9);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Capsules
// ---------------------------------------------------------------------------------------------

/// Exact distance between two segments by sampling the first finely and projecting onto the
/// second (the distance is convex in s; 20 000 samples put the error below 1e-7).
fn segment_distance(c1: &Vec3, u1: &Vec3, h1: f64, c2: &Vec3, u2: &Vec3, h2: f64) -> f64 {
    let d = |s: f64| {
        let p = c1 + u1 * s;
        (p - closest_on_segment(&p, c2, u2, h2)).norm()
    };
    min_convex(d, -h1, h1)
}

/// Minimum of a convex function on `[lo, hi]`: a coarse grid, then a fine one around the best
/// sample (error far below 1e-9 for the distances here).
fn min_convex(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let n = 2_000;
    let step = (hi - lo) / n as f64;
    let best = (0..=n)
        .map(|i| lo + step * i as f64)
        .min_by(|&a, &b| f(a).partial_cmp(&f(b)).unwrap())
        .unwrap();
    (0..=n)
        .map(|i| (best - step + 2.0 * step * i as f64 / n as f64).clamp(lo, hi))
        .map(f)
        .fold(f64::INFINITY, f64::min)
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn capsule_capsule_matches_brute_force(
        ra in 0.01..0.4f64, ha in 0.0..0.6f64, rb in 0.01..0.4f64, hb in 0.0..0.6f64,
        x_a in placement(0.8), x_b in placement(0.8), margin in 0.0..0.05f64,
    ) {
        let a = Collider::Capsule { radius: ra, half_length: ha };
        let b = Collider::Capsule { radius: rb, half_length: hb };
        let pts = contacts(&a, &x_a, &b, &x_b, margin);
        let d = segment_distance(
            &x_a.translation, &z_axis(&x_a), ha, &x_b.translation, &z_axis(&x_b), hb,
        );
        let depth = ra + rb - d;
        assert_deepest(&pts, depth, margin)?;
    }

    #[test]
    fn capsule_plane_reports_the_end_spheres((r, hl, x_c, x_p, margin) in on_plane(0.0)) {
        let pts = plane_contacts(&Collider::Capsule { radius: r, half_length: hl }, &x_c, &x_p, margin);
        let n = z_axis(&x_p);
        let mut expected = vec![];
        for s in [-hl, hl] {
            let c = x_c.translation + z_axis(&x_c) * s;
            let depth = r - n.dot(&(c - x_p.translation));
            if depth >= -margin {
                expected.push(ContactPoint { position: c - n * r + n * (0.5 * depth), normal: n, depth });
            }
        }
        assert_same_set(&pts, &expected, 1e-12)?;
    }

    #[test]
    fn capsule_box_separated_matches_brute_force(
        r in 0.01..0.3f64, hl in 0.0..0.6f64, h in vec3(0.02, 0.6),
        x_c in placement(1.0), x_b in placement(1.0), margin in 0.0..0.05f64,
    ) {
        let pts = contacts(
            &Collider::Capsule { radius: r, half_length: hl }, &x_c,
            &Collider::Box { half_extents: h }, &x_b, margin,
        );
        let a = x_b.rotation.transpose() * (x_c.translation - x_b.translation);
        let u = x_b.rotation.transpose() * z_axis(&x_c);
        let d = min_convex(
            |s| {
                let p = a + u * s;
                (p - clamp_to_box(&p, &h)).norm()
            },
            -hl,
            hl,
        );
        // Only the separated core: the penetrating one has no cheap brute force.
        if d <= 1e-6 {
            return Ok(());
        }
        let depth = r - d;
        assert_deepest(&pts, depth, margin)?;
    }

    #[test]
    fn capsule_lying_on_a_box_gives_both_ends(
        r in 0.01..0.1f64, hl in 0.05..0.3f64, overlap in -0.005..0.01f64, yaw in -3.0..3.0f64,
        x in vec3(-0.3, 0.3), t in placement(2.0),
    ) {
        // A box 1 × 1 × 0.2 with its top at z = 0; the capsule flat on it, fully over the face.
        let h = Vec3::new(0.5, 0.5, 0.1);
        let x_b = t.compose(&Se3::from_translation(Vec3::new(0.0, 0.0, -0.1)));
        let flat = Se3::from_xyz_rpy([x.x * 0.5, x.y * 0.5, r - overlap], [std::f64::consts::FRAC_PI_2, 0.0, yaw]);
        let x_c = t.compose(&flat);
        let pts = contacts(
            &Collider::Capsule { radius: r, half_length: hl }, &x_c,
            &Collider::Box { half_extents: h }, &x_b, 0.01,
        );
        prop_assert_eq!(pts.len(), 2, "{:?}", pts);
        let up = t.rotation * Vec3::z();
        for p in &pts {
            prop_assert!((p.depth - overlap).abs() < 1e-9);
            prop_assert!((p.normal - up).norm() < 1e-9);
        }
        prop_assert!(((pts[0].position - pts[1].position).norm() - 2.0 * hl).abs() < 1e-9);
    }
}

#[test]
fn capsule_poking_into_a_box_face() {
    // Vertical capsule whose lower cap reaches 0.03 below the top face z = 0.1, off-centre.
    let h = Vec3::new(0.5, 0.4, 0.1);
    let capsule = Collider::Capsule {
        radius: 0.05,
        half_length: 0.2,
    };
    let poke = |at: Vec3| {
        let x_c = Se3::from_translation(at);
        contacts(
            &capsule,
            &x_c,
            &Collider::Box { half_extents: h },
            &Se3::IDENTITY,
            0.0,
        )
    };
    let pts = poke(Vec3::new(0.1, -0.2, 0.1 + 0.2 + 0.05 - 0.03));
    assert_eq!(pts.len(), 1, "{pts:?}");
    assert!((pts[0].depth - 0.03).abs() < 1e-12);
    assert!((pts[0].normal - Vec3::z()).norm() < 1e-12);
    assert!((pts[0].position - Vec3::new(0.1, -0.2, 0.1 - 0.015)).norm() < 1e-12);
    // Deeper than the box is thick from that side: still pushed up, through the nearest face.
    let pts = poke(Vec3::new(0.1, -0.1, 0.1));
    assert!(!pts.is_empty());
    assert!((deepest(&pts).normal - Vec3::z()).norm() < 1e-12);
    assert!((deepest(&pts).depth - 0.25).abs() < 1e-12, "{pts:?}");
}

// ---------------------------------------------------------------------------------------------
// Boxes
// ---------------------------------------------------------------------------------------------

fn corners(h: &Vec3, x: &Se3) -> Vec<Vec3> {
    (0..8)
        .map(|c| {
            let s = |i: usize| if (c >> i) & 1 == 1 { 1.0 } else { -1.0 };
            x.act_point(&Vec3::new(s(0) * h.x, s(1) * h.y, s(2) * h.z))
        })
        .collect()
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn box_plane_reports_the_deepest_corners(
        h in vec3(0.01, 0.6), x_b in placement(1.0), x_p in placement(1.0), margin in 0.0..0.05f64,
    ) {
        let pts = plane_contacts(&Collider::Box { half_extents: h }, &x_b, &x_p, margin);
        let n = z_axis(&x_p);
        let mut depths: Vec<f64> = corners(&h, &x_b)
            .iter()
            .map(|c| -n.dot(&(c - x_p.translation)))
            .filter(|&d| d >= -margin)
            .collect();
        depths.sort_by(|a, b| b.partial_cmp(a).unwrap());
        depths.truncate(4);
        prop_assert_eq!(pts.len(), depths.len());
        let mut got: Vec<f64> = pts.iter().map(|p| p.depth).collect();
        got.sort_by(|a, b| b.partial_cmp(a).unwrap());
        for (g, e) in got.iter().zip(&depths) {
            prop_assert!((g - e).abs() < 1e-12);
        }
        for p in &pts {
            prop_assert!((p.normal - n).norm() < 1e-12);
        }
    }

    #[test]
    fn box_resting_on_a_plane_gives_its_four_bottom_corners(
        h in vec3(0.01, 0.6), yaw in -3.0..3.0f64, xy in vec3(-1.0, 1.0), overlap in -0.005..0.01f64,
        t in placement(2.0),
    ) {
        let rest = Se3::from_xyz_rpy([xy.x, xy.y, h.z - overlap], [0.0, 0.0, yaw]);
        let x_b = t.compose(&rest);
        let pts = plane_contacts(&Collider::Box { half_extents: h }, &x_b, &t, 0.01);
        prop_assert_eq!(pts.len(), 4);
        let bottom: Vec<ContactPoint> = corners(&h, &x_b)
            .into_iter()
            .filter(|c| (t.inverse().act_point(c).z - (-overlap)).abs() < 1e-9)
            .map(|c| ContactPoint {
                position: c + t.rotation * Vec3::z() * (0.5 * overlap),
                normal: t.rotation * Vec3::z(),
                depth: overlap,
            })
            .collect();
        assert_same_set(&pts, &bottom, 1e-9)?;
    }

    #[test]
    fn small_box_resting_on_a_large_box_gives_four_points(
        h in vec3(0.02, 0.1), yaw in -3.0..3.0f64, xy in vec3(-0.2, 0.2), overlap in 0.0..0.01f64,
        t in placement(2.0), small_first in any::<bool>(),
    ) {
        // The large box: 1 × 1 × 0.2 (the target platform), top face at z = 0.
        let big = Vec3::new(0.5, 0.5, 0.1);
        let x_big = t.compose(&Se3::from_translation(Vec3::new(0.0, 0.0, -0.1)));
        let x_small = t.compose(&Se3::from_xyz_rpy([xy.x, xy.y, h.z - overlap], [0.0, 0.0, yaw]));
        let up = t.rotation * Vec3::z();
        let (a, x_a, b, x_b, n) = if small_first {
            (Collider::Box { half_extents: h }, x_small, Collider::Box { half_extents: big }, x_big, up)
        } else {
            (Collider::Box { half_extents: big }, x_big, Collider::Box { half_extents: h }, x_small, -up)
        };
        let pts = contacts(&a, &x_a, &b, &x_b, 0.005);
        prop_assert_eq!(pts.len(), 4, "{:?}", pts);
        let bottom: Vec<ContactPoint> = corners(&h, &x_small)
            .into_iter()
            .filter(|c| (t.inverse().act_point(c).z + overlap).abs() < 1e-9)
            .map(|c| ContactPoint { position: c + up * (0.5 * overlap), normal: n, depth: overlap })
            .collect();
        assert_same_set(&pts, &bottom, 1e-9)?;
    }

    #[test]
    fn box_corner_poking_into_a_face_gives_one_point(
        s in 0.02..0.2f64, yaw in -3.0..3.0f64, xy in vec3(-0.3, 0.3), depth in 1e-4..0.01f64,
        t in placement(2.0),
    ) {
        // A cube standing on a corner: rotate the body diagonal (1, 1, 1) onto −z.
        let diag = Vec3::new(1.0, 1.0, 1.0).normalize();
        let tilt = nalgebra::Rotation3::rotation_between(&diag, &-Vec3::z()).unwrap();
        let spin = nalgebra::Rotation3::from_axis_angle(&Vec3::z_axis(), yaw);
        let r = (spin * tilt).into_inner();
        let corner_height = s * 3f64.sqrt();
        let x_cube = t.compose(&world(r, Vec3::new(xy.x, xy.y, corner_height - depth)));
        let x_big = t.compose(&Se3::from_translation(Vec3::new(0.0, 0.0, -0.1)));
        let big = Vec3::new(0.5, 0.5, 0.1);
        let pts = contacts(
            &Collider::Box { half_extents: Vec3::repeat(s) }, &x_cube,
            &Collider::Box { half_extents: big }, &x_big, 0.0,
        );
        prop_assert_eq!(pts.len(), 1, "{:?}", pts);
        let up = t.rotation * Vec3::z();
        prop_assert!((pts[0].depth - depth).abs() < 1e-9);
        prop_assert!((pts[0].normal - up).norm() < 1e-9);
        let tip = t.act_point(&Vec3::new(xy.x, xy.y, -depth));
        prop_assert!((pts[0].position - (tip + up * (0.5 * depth))).norm() < 1e-9);
    }

    #[test]
    fn box_on_a_huge_box_matches_box_on_a_plane(
        h in vec3(0.01, 0.3), x_b in placement(0.5), t in placement(2.0),
    ) {
        // The huge box's top face is the plane z = 0 for everything within reach of x_b.
        let huge = Vec3::repeat(50.0);
        let x_huge = t.compose(&Se3::from_translation(Vec3::new(0.0, 0.0, -50.0)));
        let x_b = t.compose(&x_b);
        let on_plane = plane_contacts(&Collider::Box { half_extents: h }, &x_b, &t, 0.0);
        let on_box = contacts(
            &Collider::Box { half_extents: h }, &x_b, &Collider::Box { half_extents: huge }, &x_huge, 0.0,
        );
        prop_assert_eq!(on_plane.is_empty(), on_box.is_empty());
        if !on_plane.is_empty() {
            let (p, q) = (deepest(&on_plane), deepest(&on_box));
            prop_assert!((p.depth - q.depth).abs() < 1e-9, "{:?} vs {:?}", on_plane, on_box);
            prop_assert!((p.normal - q.normal).norm() < 1e-9);
            prop_assert!((p.position - q.position).norm() < 1e-9);
        }
    }

    #[test]
    fn boxes_with_a_separating_face_axis_give_nothing(
        ha in vec3(0.01, 0.6), hb in vec3(0.01, 0.6), x_a in placement(1.0), x_b in placement(1.0),
        margin in 0.0..0.05f64,
    ) {
        // The gap along each face normal of either box (a lower bound on the distance).
        let gap = |x_f: &Se3, h_f: &Vec3, x_o: &Se3, h_o: &Vec3| -> f64 {
            (0..3)
                .map(|i| {
                    let n: Vec3 = x_f.rotation.column(i).into();
                    let proj_o: f64 = (0..3)
                        .map(|j| h_o[j] * n.dot(&x_o.rotation.column(j)).abs())
                        .sum();
                    n.dot(&(x_o.translation - x_f.translation)).abs() - h_f[i] - proj_o
                })
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let g = gap(&x_a, &ha, &x_b, &hb).max(gap(&x_b, &hb, &x_a, &ha));
        let pts = contacts(
            &Collider::Box { half_extents: ha }, &x_a, &Collider::Box { half_extents: hb }, &x_b, margin,
        );
        if g > margin {
            prop_assert!(pts.is_empty());
        }
        // The corners of each box inside the other are contacts: some point must be found.
        let inside = |p: &Vec3, x: &Se3, h: &Vec3| {
            let l = x.inverse().act_point(p);
            (0..3).all(|i| l[i].abs() < h[i])
        };
        if corners(&ha, &x_a).iter().any(|c| inside(c, &x_b, &hb))
            || corners(&hb, &x_b).iter().any(|c| inside(c, &x_a, &ha))
        {
            prop_assert!(!pts.is_empty());
            prop_assert!(deepest(&pts).depth > 0.0);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Cylinders
// ---------------------------------------------------------------------------------------------

proptest! {
    #![proptest_config(config())]

    #[test]
    fn cylinder_plane_deepest_point_is_exact((r, hl, x_c, x_p, margin) in on_plane(0.01)) {
        let pts = plane_contacts(&Collider::Cylinder { radius: r, half_length: hl }, &x_c, &x_p, margin);
        let n = z_axis(&x_p);
        let w = z_axis(&x_c);
        let nw = n.dot(&w);
        // Support of the cylinder along −n: the axis part and the rim part.
        let depth = -n.dot(&(x_c.translation - x_p.translation)) + hl * nw.abs()
            + r * (1.0 - nw * nw).max(0.0).sqrt();
        if depth < -margin {
            prop_assert!(pts.is_empty());
        } else {
            prop_assert!((deepest(&pts).depth - depth).abs() < 1e-9);
        }
    }
}

#[test]
fn cylinder_on_a_plane_upright_and_lying() {
    let cyl = Collider::Cylinder {
        radius: 0.1,
        half_length: 0.3,
    };
    // Upright, 1 mm into the ground: 4 rim samples of the bottom cap.
    let pts = contacts(
        &cyl,
        &Se3::from_translation(Vec3::new(0.2, 0.1, 0.299)),
        &Collider::Plane,
        &Se3::IDENTITY,
        0.0,
    );
    assert_eq!(pts.len(), 4, "{pts:?}");
    for p in &pts {
        assert!((p.depth - 0.001).abs() < 1e-12);
        assert!(((p.position - Vec3::new(0.2, 0.1, -0.0005)).norm() - 0.1).abs() < 1e-12);
    }
    // Lying on its side: the two ends of the contact line.
    let x = Se3::from_xyz_rpy([0.0, 0.0, 0.099], [std::f64::consts::FRAC_PI_2, 0.0, 0.3]);
    let pts = plane_contacts(&cyl, &x, &Se3::IDENTITY, 0.0);
    assert_eq!(pts.len(), 2, "{pts:?}");
    assert!(((pts[0].position - pts[1].position).norm() - 0.6).abs() < 1e-12);
    for p in &pts {
        assert!((p.depth - 0.001).abs() < 1e-12);
    }
}

#[test]
fn cylinder_against_other_shapes_is_its_box() {
    let cyl = Collider::Cylinder {
        radius: 0.1,
        half_length: 0.3,
    };
    let as_box = Collider::Box {
        half_extents: Vec3::new(0.1, 0.1, 0.3),
    };
    let x_c = Se3::from_xyz_rpy([0.0, 0.0, 0.0], [0.3, 0.2, 0.1]);
    let x_s = Se3::from_translation(Vec3::new(0.12, 0.05, 0.2));
    let s = Collider::Sphere { radius: 0.05 };
    assert_eq!(
        contacts(&cyl, &x_c, &s, &x_s, 0.01),
        contacts(&as_box, &x_c, &s, &x_s, 0.01)
    );
}

// ---------------------------------------------------------------------------------------------
// Degenerate configurations: finite, unit normals, ≤ 4 points (checked by `contacts`)
// ---------------------------------------------------------------------------------------------

#[test]
fn degenerate_configurations_stay_finite() {
    let id = Se3::IDENTITY;
    let sphere = Collider::Sphere { radius: 0.03 };
    let capsule = Collider::Capsule {
        radius: 0.03,
        half_length: 0.1,
    };
    let cube = Collider::Box {
        half_extents: Vec3::repeat(0.1),
    };
    // Coincident centres.
    for (a, b) in [
        (sphere, sphere),
        (sphere, capsule),
        (sphere, cube),
        (capsule, capsule),
        (capsule, cube),
        (cube, cube),
    ] {
        let pts = contacts(&a, &id, &b, &id, 0.0);
        assert!(!pts.is_empty(), "{a:?} {b:?}");
        assert!(pts.iter().all(|p| p.depth > 0.0));
    }
    // Sphere centre at the box centre: out through a face, depth r + h.
    let pts = contacts(&sphere, &id, &cube, &id, 0.0);
    assert!((pts[0].depth - 0.13).abs() < 1e-12);
    // Parallel capsules side by side: two points at the ends of the overlap.
    let x = Se3::from_translation(Vec3::new(0.05, 0.0, 0.04));
    let pts = contacts(&capsule, &id, &capsule, &x, 0.0);
    assert_eq!(pts.len(), 2, "{pts:?}");
    for p in &pts {
        assert!((p.depth - 0.01).abs() < 1e-12);
        assert!((p.normal + Vec3::x()).norm() < 1e-12);
    }
    // Boxes exactly face to face: four points of depth zero.
    let x = Se3::from_translation(Vec3::new(0.0, 0.0, 0.2));
    let pts = contacts(&cube, &id, &cube, &x, 0.0);
    assert_eq!(pts.len(), 4, "{pts:?}");
    assert!(pts.iter().all(|p| p.depth.abs() < 1e-15));
    // Zero sizes.
    let dot = Collider::Sphere { radius: 0.0 };
    let flat = Collider::Box {
        half_extents: Vec3::new(0.1, 0.1, 0.0),
    };
    let stick = Collider::Capsule {
        radius: 0.0,
        half_length: 0.1,
    };
    let disc = Collider::Cylinder {
        radius: 0.1,
        half_length: 0.0,
    };
    let all = [
        Collider::Plane,
        dot,
        flat,
        stick,
        disc,
        sphere,
        capsule,
        cube,
    ];
    for a in &all {
        for b in &all {
            for x in [id, Se3::from_translation(Vec3::new(0.0, 0.0, 0.05))] {
                let _ = contacts(a, &id, b, &x, 0.01);
            }
        }
    }
}

#[test]
fn planes_never_collide_and_a_sphere_below_its_plane_is_found() {
    let id = Se3::IDENTITY;
    assert!(plane_contacts(&Collider::Plane, &id, &id, 1.0).is_empty());
    assert!(!may_touch(
        &Collider::Plane,
        &id,
        &Collider::Plane,
        &id,
        1.0
    ));
    let s = Collider::Sphere { radius: 0.1 };
    let deep = Se3::from_translation(Vec3::new(0.0, 0.0, -5.0));
    assert!(may_touch(&Collider::Plane, &id, &s, &deep, 0.0));
    let pts = contacts(&Collider::Plane, &id, &s, &deep, 0.0);
    // Normal from the sphere (b) towards the plane (a): down.
    assert!((pts[0].normal + Vec3::z()).norm() < 1e-15);
    assert!((pts[0].depth - 5.1).abs() < 1e-12);
    let high = Se3::from_translation(Vec3::new(0.0, 0.0, 0.2));
    assert!(!may_touch(&s, &high, &Collider::Plane, &id, 0.05));
    assert!(may_touch(&s, &high, &Collider::Plane, &id, 0.15));
}
