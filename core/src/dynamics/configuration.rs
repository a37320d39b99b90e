//! Configuration-space operations on the joint manifolds: `q ⊕ v dt` (SE(3) exponential for
//! the free-flyer, Pinocchio's `integrate`) and its inverse `q₁ ⊖ q₀` (`difference`).

use core::f64::consts::PI;

use crate::error::{check_finite, check_len, CoreError, Result};
use crate::model::{JointKind, Model};
use crate::spatial::{
    exp6, log6_with_rotation_vector, log_quaternion_xyzw, matrix_to_quaternion_xyzw,
    quaternion_xyzw_to_matrix, Motion, Se3, Vec3,
};

/// `out = q ⊕ v·dt`: the base moves along the constant body twist `v·dt`; joints add.
pub fn integrate(model: &Model, q: &[f64], v: &[f64], dt: f64, out: &mut [f64]) -> Result<()> {
    check_len("q", model.nq, q.len())?;
    check_len("v", model.nv, v.len())?;
    check_len("out", model.nq, out.len())?;
    for j in model.joints.iter().skip(1) {
        let (iq, iv) = (j.idx_q, j.idx_v);
        match j.kind {
            JointKind::FreeFlyer => {
                let x0 = base_placement(&q[iq..iq + 7]);
                let twist = Motion::new(
                    Vec3::new(v[iv], v[iv + 1], v[iv + 2]) * dt,
                    Vec3::new(v[iv + 3], v[iv + 4], v[iv + 5]) * dt,
                );
                let x1 = x0.compose(&exp6(&twist));
                // Rotate the quaternion directly, q1 = q0 ⊗ exp(ω dt / 2): no matrix-to-
                // quaternion conversion, and the sign stays continuous with the input's.
                let quat = quaternion_times_exp(&q[iq + 3..iq + 7], &twist.angular);
                out[iq..iq + 3].copy_from_slice(x1.translation.as_slice());
                out[iq + 3..iq + 7].copy_from_slice(&quat);
            }
            JointKind::Universe => {}
            _ => out[iq] = q[iq] + v[iv] * dt,
        }
    }
    Ok(())
}

/// `out = q1 ⊖ q0`: the velocity that [`integrate`] turns `q0` into `q1` over unit time.
/// Continuous joints give the shortest angle in (−π, π].
pub fn difference(model: &Model, q0: &[f64], q1: &[f64], out: &mut [f64]) -> Result<()> {
    check_len("q0", model.nq, q0.len())?;
    check_len("q1", model.nq, q1.len())?;
    check_len("out", model.nv, out.len())?;
    for j in model.joints.iter().skip(1) {
        let (iq, iv) = (j.idx_q, j.idx_v);
        match j.kind {
            JointKind::FreeFlyer => {
                let x0 = base_placement(&q0[iq..iq + 7]);
                let x1 = base_placement(&q1[iq..iq + 7]);
                let rel = x0.inverse().compose(&x1);
                let w = log_quaternion_xyzw(matrix_to_quaternion_xyzw(&rel.rotation));
                let m = log6_with_rotation_vector(&w, &rel.translation);
                out[iv..iv + 3].copy_from_slice(m.linear.as_slice());
                out[iv + 3..iv + 6].copy_from_slice(m.angular.as_slice());
            }
            JointKind::Continuous => {
                let mut d = (q1[iq] - q0[iq]) % (2.0 * PI);
                if d > PI {
                    d -= 2.0 * PI;
                } else if d <= -PI {
                    d += 2.0 * PI;
                }
                out[iv] = d;
            }
            JointKind::Universe => {}
            _ => out[iv] = q1[iq] - q0[iq],
        }
    }
    Ok(())
}

/// The base placement of a free-flyer's 7 coordinates `[p, quat xyzw]`.
pub fn base_placement(q: &[f64]) -> Se3 {
    Se3::from_quaternion_xyzw([q[3], q[4], q[5], q[6]], Vec3::new(q[0], q[1], q[2]))
}

/// Validates a state at the API boundary: lengths, finiteness, unit base quaternion
/// (within 1e-6). `v` and `tau` are optional.
pub fn check_state(model: &Model, q: &[f64], v: Option<&[f64]>, tau: Option<&[f64]>) -> Result<()> {
    check_len("q", model.nq, q.len())?;
    check_finite("q", q)?;
    if let Some(v) = v {
        check_len("v", model.nv, v.len())?;
        check_finite("v", v)?;
    }
    if let Some(t) = tau {
        check_len("tau", model.nv, t.len())?;
        check_finite("tau", t)?;
    }
    if model.is_floating() {
        let n = crate::math::sqrt(q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6]);
        if (n - 1.0).abs() > 1e-6 {
            return Err(CoreError::BadQuaternion { norm: n });
        }
    }
    Ok(())
}

/// Rotation matrix of a free-flyer configuration (convenience).
pub fn base_rotation(q: &[f64]) -> crate::spatial::Mat3 {
    quaternion_xyzw_to_matrix([q[3], q[4], q[5], q[6]])
}

/// `q ⊗ exp(w / 2)` for a quaternion `q = (x, y, z, w)` (normalised first) and a rotation
/// vector `w` in the body frame: the orientation after rotating by `w` about body axes.
fn quaternion_times_exp(q: &[f64], w: &Vec3) -> [f64; 4] {
    let n = crate::math::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    let (ax, ay, az, aw) = (q[0] / n, q[1] / n, q[2] / n, q[3] / n);
    let t2 = w.norm_squared();
    let t = crate::math::sqrt(t2);
    // exp(w/2) = (sin(t/2) w/t, cos(t/2)), with the Taylor series of sin(t/2)/t near 0.
    let (k, c) = if t < 1e-4 {
        (0.5 - t2 / 48.0, 1.0 - t2 / 8.0)
    } else {
        let (s, c) = crate::math::sin_cos(0.5 * t);
        (s / t, c)
    };
    let (bx, by, bz, bw) = (w.x * k, w.y * k, w.z * k, c);
    let out = [
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    ];
    // Renormalise against round-off drift over many steps.
    let m = crate::math::sqrt(out.iter().map(|x| x * x).sum::<f64>());
    [out[0] / m, out[1] / m, out[2] / m, out[3] / m]
}
