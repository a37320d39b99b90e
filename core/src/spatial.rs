//! Spatial algebra (Featherstone, RBDA ch. 2) in Pinocchio's ordering: every 6-vector is
//! `[linear; angular]`.
//!
//! * [`Motion`]: a twist `(v, ω)`; `v` is the velocity of the point at the frame origin.
//! * [`Force`]: a wrench `(f, n)`; `n` is the moment about the frame origin.
//! * [`Se3`]: a placement `x_a_b` (frame b in frame a): `p_a = R p_b + t`.
//! * [`Inertia`]: a rigid body's mass, centre of mass and rotational inertia about the centre
//!   of mass, all in the body frame (the URDF parameterisation).
//! * [`SpatialInertia`]: the same distribution expressed about another origin as
//!   `(m, h = m c, I_o)`; it is linear in the mass distribution, so composite bodies are sums.

use crate::math::{atan2, cos, sin, sin_cos, sqrt};
use core::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};
use nalgebra::{Matrix3, Matrix6, UnitQuaternion, Vector3, Vector6};

/// 3-vector of `f64`.
pub type Vec3 = Vector3<f64>;
/// 3×3 matrix of `f64`.
pub type Mat3 = Matrix3<f64>;
/// 6-vector of `f64`, `[linear; angular]`.
pub type Vec6 = Vector6<f64>;
/// 6×6 matrix of `f64`, blocks ordered `[linear; angular]`.
pub type Mat6 = Matrix6<f64>;

/// Skew-symmetric matrix `[a]×` with `[a]× b = a × b`.
#[inline]
pub fn skew(a: &Vec3) -> Mat3 {
    Mat3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// A spatial motion vector (twist): linear velocity of the frame origin and angular velocity.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Motion {
    /// Linear part (velocity of the point at the frame origin), m/s.
    pub linear: Vec3,
    /// Angular part, rad/s.
    pub angular: Vec3,
}

/// A spatial force vector (wrench): force and moment about the frame origin.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Force {
    /// Force, N.
    pub linear: Vec3,
    /// Moment about the frame origin, N·m.
    pub angular: Vec3,
}

impl Motion {
    /// Builds from a `[linear; angular]` 6-vector.
    #[inline]
    pub fn from_vector(v: &Vec6) -> Self {
        Self::new(v.fixed_rows::<3>(0).into(), v.fixed_rows::<3>(3).into())
    }

    /// Motion cross product `self × m` (RBDA eq. 2.31).
    #[inline]
    pub fn cross(&self, m: &Motion) -> Motion {
        Motion {
            linear: self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
            angular: self.angular.cross(&m.angular),
        }
    }

    /// Force cross product `self ×* f` (RBDA eq. 2.32).
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            linear: self.angular.cross(&f.linear),
            angular: self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
        }
    }

    /// Power pairing `m · f`.
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.linear.dot(&f.linear) + self.angular.dot(&f.angular)
    }

    /// The same twist referred to point `p` (axes unchanged): the velocity of the point `p`.
    #[inline]
    pub fn linear_at(&self, p: &Vec3) -> Vec3 {
        self.linear + self.angular.cross(p)
    }
}

impl Force {
    /// The wrench of a pure force `f` acting at point `p` (moment `p × f` about the origin).
    #[inline]
    pub fn at_point(f: Vec3, p: &Vec3) -> Self {
        Self {
            angular: p.cross(&f),
            linear: f,
        }
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.linear
            .iter()
            .chain(self.angular.iter())
            .all(|x| x.is_finite())
    }
}

/// What twists and wrenches share: `ZERO`, `new`, `to_vector` and the vector-space operators
/// on the `(linear, angular)` pair.
macro_rules! impl_linear_ops {
    ($t:ident, $zero_doc:literal, $new_doc:literal) => {
        impl $t {
            #[doc = $zero_doc]
            pub const ZERO: $t = $t {
                linear: Vec3::new(0.0, 0.0, 0.0),
                angular: Vec3::new(0.0, 0.0, 0.0),
            };

            #[doc = $new_doc]
            #[inline]
            pub fn new(linear: Vec3, angular: Vec3) -> Self {
                Self { linear, angular }
            }

            /// The `[linear; angular]` 6-vector.
            #[inline]
            pub fn to_vector(&self) -> Vec6 {
                Vec6::new(
                    self.linear.x,
                    self.linear.y,
                    self.linear.z,
                    self.angular.x,
                    self.angular.y,
                    self.angular.z,
                )
            }
        }
        impl Add for $t {
            type Output = $t;
            #[inline]
            fn add(self, o: $t) -> $t {
                Self::new(self.linear + o.linear, self.angular + o.angular)
            }
        }
        impl Sub for $t {
            type Output = $t;
            #[inline]
            fn sub(self, o: $t) -> $t {
                Self::new(self.linear - o.linear, self.angular - o.angular)
            }
        }
        impl AddAssign for $t {
            #[inline]
            fn add_assign(&mut self, o: $t) {
                self.linear += o.linear;
                self.angular += o.angular;
            }
        }
        impl SubAssign for $t {
            #[inline]
            fn sub_assign(&mut self, o: $t) {
                self.linear -= o.linear;
                self.angular -= o.angular;
            }
        }
        impl Neg for $t {
            type Output = $t;
            #[inline]
            fn neg(self) -> $t {
                Self::new(-self.linear, -self.angular)
            }
        }
        impl Mul<f64> for $t {
            type Output = $t;
            #[inline]
            fn mul(self, s: f64) -> $t {
                Self::new(self.linear * s, self.angular * s)
            }
        }
    };
}
impl_linear_ops!(
    Motion,
    "The zero twist.",
    "Builds a twist from its linear and angular parts."
);
impl_linear_ops!(
    Force,
    "The zero wrench.",
    "Builds a wrench from force and moment about the frame origin."
);

/// A rigid placement `x_a_b`: frame b expressed in frame a (`p_a = rotation · p_b + translation`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Se3 {
    /// Rotation matrix from b axes to a axes.
    pub rotation: Mat3,
    /// Origin of b in a.
    pub translation: Vec3,
}

impl Default for Se3 {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Se3 {
    /// The identity placement.
    pub const IDENTITY: Se3 = Se3 {
        rotation: Mat3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        translation: Vec3::new(0.0, 0.0, 0.0),
    };

    /// Builds from rotation and translation.
    #[inline]
    pub fn new(rotation: Mat3, translation: Vec3) -> Self {
        Self {
            rotation,
            translation,
        }
    }

    /// A pure translation.
    #[inline]
    pub fn from_translation(t: Vec3) -> Self {
        Self::new(Mat3::identity(), t)
    }

    /// URDF `<origin xyz rpy>`: `R = Rz(yaw) · Ry(pitch) · Rx(roll)` (fixed-axis XYZ).
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        Self::new(rpy_to_matrix(rpy), Vec3::from(xyz))
    }

    /// From a unit quaternion stored `(x, y, z, w)` (Pinocchio's order) and a translation.
    pub fn from_quaternion_xyzw(quat: [f64; 4], t: Vec3) -> Self {
        Self::new(quaternion_xyzw_to_matrix(quat), t)
    }

    /// `self * other` = `x_a_c` from `x_a_b * x_b_c`.
    #[inline]
    pub fn compose(&self, other: &Se3) -> Se3 {
        Se3 {
            rotation: self.rotation * other.rotation,
            translation: self.rotation * other.translation + self.translation,
        }
    }

    /// The inverse placement `x_b_a`.
    #[inline]
    pub fn inverse(&self) -> Se3 {
        let rt = self.rotation.transpose();
        Se3 {
            translation: -(rt * self.translation),
            rotation: rt,
        }
    }

    /// Maps a point from b to a.
    #[inline]
    pub fn act_point(&self, p: &Vec3) -> Vec3 {
        self.rotation * p + self.translation
    }

    /// `(R a + t × R b, R b)`, with `rot` applying `R`: the action on a twist (`a` = v,
    /// `b` = ω) and on a wrench (`a` = n, `b` = f) is the same map on swapped halves.
    #[inline(always)]
    fn act_pair(&self, rot: impl Fn(&Vec3) -> Vec3, a: &Vec3, b: &Vec3) -> (Vec3, Vec3) {
        let b = rot(b);
        (rot(a) + self.translation.cross(&b), b)
    }

    /// `(Rᵀ (a − t × b), Rᵀ b)`, with `rot_inv` applying `Rᵀ`: the inverse of
    /// [`Se3::act_pair`].
    #[inline(always)]
    fn act_inv_pair(&self, rot_inv: impl Fn(&Vec3) -> Vec3, a: &Vec3, b: &Vec3) -> (Vec3, Vec3) {
        (rot_inv(&(a - self.translation.cross(b))), rot_inv(b))
    }

    /// Maps a twist from b coordinates to a coordinates (RBDA's `X`).
    #[inline]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let (linear, angular) = self.act_pair(|v| self.rotation * v, &m.linear, &m.angular);
        Motion { linear, angular }
    }

    /// Maps a twist from a coordinates to b coordinates.
    #[inline]
    pub fn act_inv_motion(&self, m: &Motion) -> Motion {
        let rt = self.rotation.transpose();
        let (linear, angular) = self.act_inv_pair(|v| rt * v, &m.linear, &m.angular);
        Motion { linear, angular }
    }

    /// Maps a wrench from b coordinates to a coordinates (RBDA's `X*`).
    #[inline]
    pub fn act_force(&self, f: &Force) -> Force {
        // `rotate(General, R, v)` is `R v`.
        self.act_force_kind(RotationKind::General, f)
    }

    /// Maps a wrench from a coordinates to b coordinates.
    #[inline]
    pub fn act_inv_force(&self, f: &Force) -> Force {
        let rt = self.rotation.transpose();
        let (angular, linear) = self.act_inv_pair(|v| rt * v, &f.angular, &f.linear);
        Force { linear, angular }
    }

    /// The 6×6 motion transform (adjoint) of this placement, `[linear; angular]` blocks.
    pub fn to_motion_matrix(&self) -> Mat6 {
        let mut x = Mat6::zeros();
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rotation);
        x.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(skew(&self.translation) * self.rotation));
        x
    }

    /// True when every entry is finite.
    pub fn is_finite(&self) -> bool {
        self.rotation
            .iter()
            .chain(self.translation.iter())
            .all(|x| x.is_finite())
    }
}

/// URDF roll-pitch-yaw to a rotation matrix: `Rz(y) Ry(p) Rx(r)`.
pub fn rpy_to_matrix(rpy: [f64; 3]) -> Mat3 {
    let (sr, cr) = sin_cos(rpy[0]);
    let (sp, cp) = sin_cos(rpy[1]);
    let (sy, cy) = sin_cos(rpy[2]);
    Mat3::new(
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
        -sp,
        cp * sr,
        cp * cr,
    )
}

/// Rotation matrix of a quaternion stored `(x, y, z, w)`; the quaternion need not be unit:
/// the result is the rotation of `q / |q|`.
pub fn quaternion_xyzw_to_matrix(q: [f64; 4]) -> Mat3 {
    let (x, y, z, w) = (q[0], q[1], q[2], q[3]);
    // R(q/|q|) = E + (2/|q|²) (…): one division instead of a square root and four.
    let s = 2.0 / (x * x + y * y + z * z + w * w);
    let (xx, yy, zz) = (x * x * s, y * y * s, z * z * s);
    let (xy, xz, yz) = (x * y * s, x * z * s, y * z * s);
    let (wx, wy, wz) = (w * x * s, w * y * s, w * z * s);
    Mat3::new(
        1.0 - (yy + zz),
        xy - wz,
        xz + wy,
        xy + wz,
        1.0 - (xx + zz),
        yz - wx,
        xz - wy,
        yz + wx,
        1.0 - (xx + yy),
    )
}

/// Unit quaternion `(x, y, z, w)` of a rotation matrix.
pub fn matrix_to_quaternion_xyzw(r: &Mat3) -> [f64; 4] {
    let q = UnitQuaternion::from_matrix(r);
    [q.i, q.j, q.k, q.w]
}

/// Rotation `exp([ω]×)` (Rodrigues), accurate for small angles.
pub fn exp3(w: &Vec3) -> Mat3 {
    let t2 = w.norm_squared();
    let t = sqrt(t2);
    let (a, b) = if t < 1e-4 {
        // Taylor series of sin t / t and (1 - cos t) / t².
        (1.0 - t2 / 6.0, 0.5 - t2 / 24.0)
    } else {
        (sin(t) / t, (1.0 - cos(t)) / t2)
    };
    let k = skew(w);
    Mat3::identity() + k * a + k * k * b
}

/// Rotation about the unit `axis` by `angle` (Rodrigues with precomputed sine and cosine).
#[inline]
pub fn axis_angle_matrix(axis: &Vec3, sin: f64, cos: f64) -> Mat3 {
    let k = skew(axis);
    let c1 = 1.0 - cos;
    Mat3::identity() * cos + k * sin + axis * axis.transpose() * c1
}

/// SE(3) exponential of a twist `(v, ω)`: the placement reached by moving along the constant
/// body twist for unit time (Pinocchio's `exp6`).
pub fn exp6(m: &Motion) -> Se3 {
    let w = &m.angular;
    let t2 = w.norm_squared();
    let t = sqrt(t2);
    // V = I + (1 - cos t)/t² [ω] + (t - sin t)/t³ [ω]².
    let (b, c) = if t < 1e-4 {
        (0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0)
    } else {
        ((1.0 - cos(t)) / t2, (t - sin(t)) / (t2 * t))
    };
    let k = skew(w);
    let k2 = k * k;
    let v = Mat3::identity() + k * b + k2 * c;
    Se3::new(exp3(w), v * m.linear)
}

/// Rotation vector of a unit quaternion `(x, y, z, w)`: robust for every angle up to π.
pub fn log_quaternion_xyzw(q: [f64; 4]) -> Vec3 {
    let (mut x, mut y, mut z, mut w) = (q[0], q[1], q[2], q[3]);
    if w < 0.0 {
        // q and −q are the same rotation; take the one with the smaller angle.
        x = -x;
        y = -y;
        z = -z;
        w = -w;
    }
    let s = sqrt(x * x + y * y + z * z);
    let angle = 2.0 * atan2(s, w);
    // angle / s → 2 / w as s → 0.
    let k = if s < 1e-8 { 2.0 / w } else { angle / s };
    Vec3::new(x * k, y * k, z * k)
}

/// SE(3) logarithm: the twist `m` with `exp6(m) = x` (Pinocchio's `log6`); `x.rotation`'s angle
/// must be below π for a unique answer.
pub fn log6(x: &Se3) -> Motion {
    let w = log_quaternion_xyzw(matrix_to_quaternion_xyzw(&x.rotation));
    log6_with_rotation_vector(&w, &x.translation)
}

/// `log6` when the rotation vector is already known.
pub fn log6_with_rotation_vector(w: &Vec3, p: &Vec3) -> Motion {
    let t2 = w.norm_squared();
    let t = sqrt(t2);
    // V⁻¹ = I − ½[ω] + (1/t²)(1 − t sin t / (2 (1 − cos t))) [ω]².
    let d = if t < 1e-4 {
        1.0 / 12.0 + t2 / 720.0
    } else {
        (1.0 - t * sin(t) / (2.0 * (1.0 - cos(t)))) / t2
    };
    let k = skew(w);
    let vinv = Mat3::identity() - k * 0.5 + k * k * d;
    Motion::new(vinv * p, *w)
}

/// Rigid-body inertia in its own frame: mass, centre of mass, rotational inertia about the
/// centre of mass (axes of the frame).
///
/// `Default` is [`Inertia::ZERO`].
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Inertia {
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass, m.
    pub com: Vec3,
    /// Rotational inertia about the centre of mass, kg·m².
    pub inertia_com: Mat3,
}

impl Inertia {
    /// No mass.
    pub const ZERO: Inertia = Inertia {
        mass: 0.0,
        com: Vec3::new(0.0, 0.0, 0.0),
        inertia_com: Mat3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// Builds from mass, centre of mass and inertia about it.
    pub fn new(mass: f64, com: Vec3, inertia_com: Mat3) -> Self {
        Self {
            mass,
            com,
            inertia_com,
        }
    }

    /// A point mass at `com`.
    pub fn point(mass: f64, com: Vec3) -> Self {
        Self::new(mass, com, Mat3::zeros())
    }

    /// The same body expressed in frame a, given `x_a_b` (this inertia is in frame b).
    pub fn transformed(&self, x_a_b: &Se3) -> Inertia {
        let r = &x_a_b.rotation;
        Inertia {
            mass: self.mass,
            com: x_a_b.act_point(&self.com),
            inertia_com: r * self.inertia_com * r.transpose(),
        }
    }

    /// The union of two bodies expressed in the same frame (parallel-axis theorem).
    pub fn combined(&self, other: &Inertia) -> Inertia {
        let m = self.mass + other.mass;
        if m <= 0.0 {
            // Massless bodies may still carry rotational inertia (vendor files have them, and
            // Pinocchio keeps it); without mass it does not depend on where it is.
            return Inertia::new(0.0, Vec3::zeros(), self.inertia_com + other.inertia_com);
        }
        let c = (self.com * self.mass + other.com * other.mass) / m;
        let shift = |i: &Inertia| {
            let d = i.com - c;
            // I_c + m (|d|² E − d dᵀ)
            i.inertia_com + (Mat3::identity() * d.norm_squared() - d * d.transpose()) * i.mass
        };
        Inertia::new(m, c, shift(self) + shift(other))
    }

    /// This inertia about the origin of its frame: `(m, m c, I_o)`.
    pub fn to_spatial(&self) -> SpatialInertia {
        let h = self.com * self.mass;
        let c = &self.com;
        SpatialInertia {
            mass: self.mass,
            h,
            inertia_origin: self.inertia_com
                + (Mat3::identity() * c.norm_squared() - c * c.transpose()) * self.mass,
        }
    }
}

/// A mass distribution referred to a frame origin: `(m, h = m c, I_o)`, with `I_o` the
/// rotational inertia about the origin. Sums of these are composite bodies.
///
/// `Default` is [`SpatialInertia::ZERO`].
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SpatialInertia {
    /// Mass, kg.
    pub mass: f64,
    /// First moment of mass `m c`, kg·m.
    pub h: Vec3,
    /// Rotational inertia about the frame origin, kg·m².
    pub inertia_origin: Mat3,
}

impl SpatialInertia {
    /// No mass.
    pub const ZERO: SpatialInertia = SpatialInertia {
        mass: 0.0,
        h: Vec3::new(0.0, 0.0, 0.0),
        inertia_origin: Mat3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// Momentum `I · m`: `(m v − h × ω, I_o ω + h × v)`.
    #[inline]
    pub fn mul_motion(&self, m: &Motion) -> Force {
        Force {
            linear: m.linear * self.mass - self.h.cross(&m.angular),
            angular: self.inertia_origin * m.angular + self.h.cross(&m.linear),
        }
    }

    /// The 6×6 matrix `[[m E, −[h]×], [[h]×, I_o]]`.
    pub fn to_matrix(&self) -> Mat6 {
        let mut out = Mat6::zeros();
        let hx = skew(&self.h);
        out.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Mat3::identity() * self.mass));
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-hx));
        out.fixed_view_mut::<3, 3>(3, 0).copy_from(&hx);
        out.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&self.inertia_origin);
        out
    }

    /// Centre of mass `h / m` (zero for a massless distribution).
    pub fn com(&self) -> Vec3 {
        if self.mass > 0.0 {
            self.h / self.mass
        } else {
            Vec3::zeros()
        }
    }
}

impl AddAssign for SpatialInertia {
    #[inline]
    fn add_assign(&mut self, o: SpatialInertia) {
        self.mass += o.mass;
        self.h += o.h;
        self.inertia_origin += o.inertia_origin;
    }
}

impl Add for SpatialInertia {
    type Output = SpatialInertia;
    #[inline]
    fn add(mut self, o: SpatialInertia) -> SpatialInertia {
        self += o;
        self
    }
}

/// The shape of a rotation matrix, known ahead of time: lets placements skip the zeros of a
/// rotation about a coordinate axis. Joints classify theirs at `ModelBuilder::build`
/// (every joint of the project's robots is `Axis`: hips about x, thighs and calves about y,
/// placements without rotation).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RotationKind {
    /// Always the identity: the root, prismatic joints placed without rotation.
    Identity,
    /// A rotation about coordinate axis `k` (0 = x, 1 = y, 2 = z): row and column `k` are
    /// `e_k`. Revolute joints whose axis is `±e_k` and whose placement has no rotation.
    Axis(usize),
    /// Anything else (rotated placements, oblique axes, the free-flyer).
    General,
}

/// The dispatch on a [`RotationKind`]: `identity` for the identity, `axis::<K>(args)` for a
/// rotation about coordinate axis `K`, `general` for anything else.
macro_rules! match_kind {
    ($kind:expr, $identity:expr, $axis:ident($($arg:expr),*), $general:expr) => {
        match $kind {
            RotationKind::Identity => $identity,
            RotationKind::Axis(0) => $axis::<0>($($arg),*),
            RotationKind::Axis(1) => $axis::<1>($($arg),*),
            RotationKind::Axis(_) => $axis::<2>($($arg),*),
            RotationKind::General => $general,
        }
    };
}

/// `R v` (`Rᵀ v` when `transpose`) for `R` a rotation about coordinate axis `K` (4 products
/// instead of 9): the transpose is the rotation by the opposite angle, `s → −s`.
#[inline(always)]
fn rot_axis<const K: usize>(r: &Mat3, v: &Vec3, transpose: bool) -> Vec3 {
    let (i, j) = ((K + 1) % 3, (K + 2) % 3);
    let (c, s) = (r[(i, i)], r[(j, i)]);
    let s = if transpose { -s } else { s };
    let mut out = *v;
    out[i] = c * v[i] - s * v[j];
    out[j] = s * v[i] + c * v[j];
    out
}

/// `R v` (`Rᵀ v` when `transpose`) for a rotation of known shape.
#[inline(always)]
fn rotate_kind(kind: RotationKind, r: &Mat3, v: &Vec3, transpose: bool) -> Vec3 {
    match_kind!(
        kind,
        *v,
        rot_axis(r, v, transpose),
        if transpose { r.tr_mul(v) } else { r * v }
    )
}

/// `R v` for a rotation of known shape.
#[inline(always)]
pub fn rotate(kind: RotationKind, r: &Mat3, v: &Vec3) -> Vec3 {
    rotate_kind(kind, r, v, false)
}

/// `Rᵀ v` for a rotation of known shape.
#[inline(always)]
pub fn rotate_inv(kind: RotationKind, r: &Mat3, v: &Vec3) -> Vec3 {
    rotate_kind(kind, r, v, true)
}

/// `A R` for `R` a rotation about coordinate axis `K`: column K of A stays, the other two
/// mix (12 products instead of 27).
#[inline(always)]
fn mul_rot_axis<const K: usize>(a: &Mat3, r: &Mat3) -> Mat3 {
    let (i, j) = ((K + 1) % 3, (K + 2) % 3);
    let (c, s) = (r[(i, i)], r[(j, i)]);
    let (ai, aj) = (a.column(i).into_owned(), a.column(j).into_owned());
    let mut out = *a;
    out.set_column(i, &(ai * c + aj * s));
    out.set_column(j, &(aj * c - ai * s));
    out
}

/// `R A Rᵀ` for symmetric `A` and `R` a rotation about coordinate axis `K`.
#[inline(always)]
fn congruence_axis<const K: usize>(r: &Mat3, a: &Mat3) -> Mat3 {
    let (i, j) = ((K + 1) % 3, (K + 2) % 3);
    let (c, s) = (r[(i, i)], r[(j, i)]);
    let mut out = *a;
    // Entries coupling K with the rotated plane rotate like a vector.
    let (aki, akj) = (a[(K, i)], a[(K, j)]);
    let bki = c * aki - s * akj;
    let bkj = s * aki + c * akj;
    out[(K, i)] = bki;
    out[(i, K)] = bki;
    out[(K, j)] = bkj;
    out[(j, K)] = bkj;
    // The 2×2 block in the plane: [c −s; s c] B [c s; −s c].
    let (aii, aij, ajj) = (a[(i, i)], a[(i, j)], a[(j, j)]);
    let (cc, ss, cs) = (c * c, s * s, c * s);
    let bii = cc * aii - 2.0 * cs * aij + ss * ajj;
    let bjj = ss * aii + 2.0 * cs * aij + cc * ajj;
    let bij = cs * (aii - ajj) + (cc - ss) * aij;
    out[(i, i)] = bii;
    out[(j, j)] = bjj;
    out[(i, j)] = bij;
    out[(j, i)] = bij;
    out
}

impl Se3 {
    /// [`Se3::compose`] when `other.rotation` has shape `kind`.
    #[inline(always)]
    pub fn compose_kind(&self, kind: RotationKind, other: &Se3) -> Se3 {
        let (a, r) = (&self.rotation, &other.rotation);
        let rotation = match_kind!(kind, *a, mul_rot_axis(a, r), a * r);
        Se3 {
            rotation,
            translation: self.rotation * other.translation + self.translation,
        }
    }

    /// [`Se3::act_inv_motion`] when the rotation has shape `kind`.
    #[inline(always)]
    pub fn act_inv_motion_kind(&self, kind: RotationKind, m: &Motion) -> Motion {
        let rot_inv = |v: &Vec3| rotate_inv(kind, &self.rotation, v);
        let (linear, angular) = self.act_inv_pair(rot_inv, &m.linear, &m.angular);
        Motion { linear, angular }
    }

    /// [`Se3::act_force`] when the rotation has shape `kind`.
    #[inline(always)]
    pub fn act_force_kind(&self, kind: RotationKind, f: &Force) -> Force {
        let rot = |v: &Vec3| rotate(kind, &self.rotation, v);
        let (angular, linear) = self.act_pair(rot, &f.angular, &f.linear);
        Force { linear, angular }
    }
}

impl SpatialInertia {
    /// The same mass distribution expressed in frame a, given `x_a_b` with a rotation of
    /// shape `kind` (this inertia is in frame b): `X*ᵀ`-congruence in closed form,
    /// `h' = R h + m t`, `I' = R I Rᵀ + 2 (t·u) E − (t uᵀ + u tᵀ)` with `u = R h + m t / 2`
    /// (parallel-axis theorem written without dividing by the mass).
    #[inline(always)]
    pub fn transformed_kind(&self, kind: RotationKind, x: &Se3) -> SpatialInertia {
        let (r, i) = (&x.rotation, &self.inertia_origin);
        let rot = match_kind!(kind, *i, congruence_axis(r, i), r * i * r.transpose());
        let t = &x.translation;
        let r = rotate(kind, &x.rotation, &self.h);
        let u = r + t * (0.5 * self.mass);
        let tu2 = 2.0 * t.dot(&u);
        let mut inertia_origin = rot;
        for a in 0..3 {
            inertia_origin[(a, a)] += tu2 - 2.0 * t[a] * u[a];
        }
        let (o01, o02, o12) = (
            t[0] * u[1] + u[0] * t[1],
            t[0] * u[2] + u[0] * t[2],
            t[1] * u[2] + u[1] * t[2],
        );
        inertia_origin[(0, 1)] -= o01;
        inertia_origin[(1, 0)] -= o01;
        inertia_origin[(0, 2)] -= o02;
        inertia_origin[(2, 0)] -= o02;
        inertia_origin[(1, 2)] -= o12;
        inertia_origin[(2, 1)] -= o12;
        SpatialInertia {
            mass: self.mass,
            h: r + t * self.mass,
            inertia_origin,
        }
    }

    /// [`SpatialInertia::transformed_kind`] for an arbitrary rotation.
    pub fn transformed(&self, x: &Se3) -> SpatialInertia {
        self.transformed_kind(RotationKind::General, x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(a: [f64; 6]) -> Motion {
        Motion::new(Vec3::new(a[0], a[1], a[2]), Vec3::new(a[3], a[4], a[5]))
    }

    #[test]
    fn exp_log_roundtrip() {
        let t = m([0.3, -0.2, 0.5, 0.7, -1.1, 0.4]);
        let x = exp6(&t);
        let back = log6(&x);
        assert!((back.to_vector() - t.to_vector()).norm() < 1e-12);
        let small = m([1e-3, 2e-3, -1e-3, 1e-6, -2e-6, 3e-7]);
        let back = log6(&exp6(&small));
        assert!((back.to_vector() - small.to_vector()).norm() < 1e-15);
    }

    #[test]
    fn motion_matrix_matches_action() {
        let x = Se3::new(exp3(&Vec3::new(0.4, -0.3, 1.2)), Vec3::new(0.1, 2.0, -0.7));
        let t = m([0.3, -0.2, 0.5, 0.7, -1.1, 0.4]);
        let a = x.to_motion_matrix() * t.to_vector();
        assert!((a - x.act_motion(&t).to_vector()).norm() < 1e-13);
        let back = x.act_inv_motion(&x.act_motion(&t));
        assert!((back.to_vector() - t.to_vector()).norm() < 1e-13);
        // Power is frame invariant.
        let f = Force::new(Vec3::new(1.0, -2.0, 0.5), Vec3::new(0.3, 0.1, -0.9));
        let p1 = t.dot(&f);
        let p2 = x.act_motion(&t).dot(&x.act_force(&f));
        assert!((p1 - p2).abs() < 1e-12);
    }

    #[test]
    fn spatial_inertia_matrix_matches_product() {
        let i = Inertia::new(
            2.5,
            Vec3::new(0.1, -0.2, 0.05),
            Mat3::new(0.3, 0.01, 0.0, 0.01, 0.2, 0.02, 0.0, 0.02, 0.25),
        )
        .to_spatial();
        let t = m([0.3, -0.2, 0.5, 0.7, -1.1, 0.4]);
        let a = i.to_matrix() * t.to_vector();
        assert!((a - i.mul_motion(&t).to_vector()).norm() < 1e-13);
        assert!((i.to_matrix() - i.to_matrix().transpose()).norm() < 1e-15);
    }

    #[test]
    fn defaults_are_the_zero_constants() {
        assert_eq!(Inertia::default(), Inertia::ZERO);
        assert_eq!(SpatialInertia::default(), SpatialInertia::ZERO);
        assert_eq!(Motion::default(), Motion::ZERO);
        assert_eq!(Force::default(), Force::ZERO);
    }
}

#[cfg(test)]
mod kind_tests {
    use super::*;

    fn inertia() -> SpatialInertia {
        Inertia::new(
            2.5,
            Vec3::new(0.1, -0.2, 0.05),
            Mat3::new(0.3, 0.01, 0.0, 0.01, 0.2, 0.02, 0.0, 0.02, 0.25),
        )
        .to_spatial()
    }

    fn placements() -> Vec<(RotationKind, Se3)> {
        let t = Vec3::new(0.1, 2.0, -0.7);
        let (s, c) = sin_cos(0.83);
        let mut out = vec![
            (RotationKind::Identity, Se3::from_translation(t)),
            (
                RotationKind::General,
                Se3::new(exp3(&Vec3::new(0.4, -0.3, 1.2)), t),
            ),
        ];
        for k in 0..3 {
            let mut axis = Vec3::zeros();
            axis[k] = 1.0;
            out.push((
                RotationKind::Axis(k),
                Se3::new(axis_angle_matrix(&axis, s, c), t),
            ));
        }
        out
    }

    #[test]
    fn specialised_placements_match_general_ones() {
        let a = Se3::new(exp3(&Vec3::new(-0.2, 0.9, 0.3)), Vec3::new(0.3, -0.4, 0.5));
        let m = Motion::new(Vec3::new(0.3, -0.2, 0.5), Vec3::new(0.7, -1.1, 0.4));
        let f = Force::new(Vec3::new(1.0, -2.0, 0.5), Vec3::new(0.3, 0.1, -0.9));
        let y = inertia();
        for (kind, x) in placements() {
            let e = (a.compose_kind(kind, &x).to_motion_matrix()
                - a.compose(&x).to_motion_matrix())
            .norm();
            assert!(e < 1e-14, "{kind:?}: compose {e:e}");
            let e = (x.act_inv_motion_kind(kind, &m).to_vector()
                - x.act_inv_motion(&m).to_vector())
            .norm();
            assert!(e < 1e-14, "{kind:?}: act_inv_motion {e:e}");
            let e = (x.act_force_kind(kind, &f).to_vector() - x.act_force(&f).to_vector()).norm();
            assert!(e < 1e-14, "{kind:?}: act_force {e:e}");
            // I_a = X⁻ᵀ I_b X⁻¹ with X the motion transform b → a.
            let xm = x.to_motion_matrix();
            let xinv = xm.try_inverse().unwrap();
            let want = xinv.transpose() * y.to_matrix() * xinv;
            let e = (y.transformed_kind(kind, &x).to_matrix() - want).norm();
            assert!(e < 1e-13, "{kind:?}: inertia {e:e}");
        }
    }
}
