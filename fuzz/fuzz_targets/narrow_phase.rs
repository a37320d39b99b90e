//! The narrow phase must never panic, and whatever it reports must be usable by the solver:
//! finite positions and depths, unit normals, at most `MAX_MANIFOLD` points, for any pair of
//! primitives (sizes in [1e-3, 10] m) at any placements (translations in [−10, 10] m).
#![no_main]

use cojump_core::contact::geometry::{collide, may_touch, Collider};
use cojump_core::contact::{ContactPoint, MAX_MANIFOLD};
use cojump_core::spatial::{Se3, Vec3};
use libfuzzer_sys::fuzz_target;

/// Reads the input as little-endian u16s mapped onto ranges (missing bytes read as zero).
/// A 16-bit grid on purpose: it hits exactly equal values (coincident centres, axis-aligned
/// rotations, zero components) far more often than random doubles would.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn byte(&mut self) -> u8 {
        let b = self.bytes.get(self.at).copied().unwrap_or(0);
        self.at += 1;
        b
    }

    /// A value in [lo, hi], both ends included.
    fn float(&mut self, lo: f64, hi: f64) -> f64 {
        let u = u16::from_le_bytes([self.byte(), self.byte()]);
        lo + (hi - lo) * (u as f64 / u16::MAX as f64)
    }

    fn size(&mut self) -> f64 {
        self.float(1e-3, 10.0)
    }

    fn collider(&mut self) -> Collider {
        let kind = self.byte() % 5;
        let (s0, s1, s2) = (self.size(), self.size(), self.size());
        match kind {
            0 => Collider::Plane,
            1 => Collider::Sphere { radius: s0 },
            2 => Collider::Capsule {
                radius: s0,
                half_length: s1,
            },
            3 => Collider::Box {
                half_extents: Vec3::new(s0, s1, s2),
            },
            _ => Collider::Cylinder {
                radius: s0,
                half_length: s1,
            },
        }
    }

    fn placement(&mut self) -> Se3 {
        let mut q = [0.0; 4];
        for c in q.iter_mut() {
            *c = self.float(-1.0, 1.0);
        }
        if q.iter().map(|c| c * c).sum::<f64>() < 1e-12 {
            q = [0.0, 0.0, 0.0, 1.0];
        }
        let t = Vec3::new(
            self.float(-10.0, 10.0),
            self.float(-10.0, 10.0),
            self.float(-10.0, 10.0),
        );
        Se3::from_quaternion_xyzw(q, t)
    }
}

fuzz_target!(|bytes: &[u8]| {
    let mut r = Reader { bytes, at: 0 };
    let a = r.collider();
    let b = r.collider();
    let x_a = r.placement();
    let x_b = r.placement();
    let margin = r.float(0.0, 0.1);
    let mut out = [ContactPoint::default(); MAX_MANIFOLD];
    let n = collide(&a, &x_a, &b, &x_b, margin, &mut out);
    assert!(n <= MAX_MANIFOLD);
    for p in &out[..n] {
        assert!(
            p.position.iter().all(|x| x.is_finite()),
            "{a:?} {b:?} {p:?}"
        );
        assert!(
            p.depth.is_finite() && p.depth >= -margin,
            "{a:?} {b:?} {p:?}"
        );
        assert!((p.normal.norm() - 1.0).abs() < 1e-9, "{a:?} {b:?} {p:?}");
    }
    if n > 0 {
        assert!(may_touch(&a, &x_a, &b, &x_b, margin));
    }
});
