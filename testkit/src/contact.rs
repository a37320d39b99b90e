//! Random well-posed contact problems (two quadrupeds' worth of cones and joint limits): the
//! generator of `core/tests/contact_solver.rs` and `core/benches/contact.rs`.

use cojump_core::contact::solver::ContactProblem;
use cojump_core::contact::RowKind;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

pub use crate::rng::Rng;

/// An owned contact problem.
#[derive(Clone, Debug)]
pub struct Owned {
    /// The Delassus matrix `A = J M⁻¹ Jᵀ`.
    pub a: DMatrix<f64>,
    /// The regularisation `r` per row.
    pub r: Vec<f64>,
    /// The free velocity `b` per row.
    pub b: Vec<f64>,
    /// Each row's kind (3 rows per cone).
    pub rows: Vec<RowKind>,
}

impl Owned {
    /// The borrowed problem the solvers take.
    pub fn problem(&self) -> ContactProblem<'_> {
        ContactProblem {
            a: &self.a,
            r: &self.r,
            b: &self.b,
            rows: &self.rows,
        }
    }
}

/// The cross-product matrix `[p]×`.
pub fn skew(p: Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -p.z, p.y, p.z, 0.0, -p.x, -p.y, p.x, 0.0)
}

/// A contact frame (rows n, t1, t2) around a normal tilted from +z by up to `tilt`.
pub fn contact_frame(rng: &mut Rng, tilt: f64) -> Matrix3<f64> {
    let n = Vector3::new(tilt * rng.sym(), tilt * rng.sym(), 1.0).normalize();
    let helper = if n.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let t1 = n.cross(&helper).normalize();
    let t2 = n.cross(&t1);
    Matrix3::from_rows(&[n.transpose(), t1.transpose(), t2.transpose()])
}

/// Random well-posed problem: two 18-dof quadrupeds (base 6 + 12 leg joints, mass matrices
/// SPD with realistic scales and random coupling), `k` point contacts spread over their feet
/// (some robot–robot), `nu` joint-limit rows, μ in [0, 1.2] (sometimes exactly 0),
/// r = eps·diag(A) + 1e-8, b = J v_free plus normal stabilisation, compressive (bases
/// falling) or separating (bases rising).
pub fn random_problem(seed: u64, k: usize, nu: usize, eps: f64, compressive: bool) -> Owned {
    random_problem_r(seed, k, nu, eps, 1e-8, compressive)
}

/// [`random_problem`] with r = eps·diag(A) + floor (the native stepper uses floor = 1e-10).
pub fn random_problem_r(
    seed: u64,
    k: usize,
    nu: usize,
    eps: f64,
    floor: f64,
    compressive: bool,
) -> Owned {
    let mut rng = Rng::new(seed);
    let nv = 36;
    // M: block diagonal per robot.
    let mut m = DMatrix::<f64>::zeros(nv, nv);
    for robot in 0..2 {
        let o = 18 * robot;
        let mut d = vec![12.0, 12.0, 12.0, 0.15, 0.35, 0.4];
        for _ in 0..12 {
            d.push(rng.range(0.02, 0.08));
        }
        let mut c = DMatrix::<f64>::zeros(18, 18);
        for i in 0..18 {
            for j in 0..18 {
                c[(i, j)] = rng.sym() * (d[i] * d[j]).sqrt().sqrt() * 0.3;
            }
        }
        let block = DMatrix::from_diagonal(&DVector::from_vec(d)) + &c * c.transpose() * 0.2;
        m.view_mut((o, o), (18, 18)).copy_from(&block);
    }
    let feet = [
        Vector3::new(0.19, 0.1, -0.3),
        Vector3::new(0.19, -0.1, -0.3),
        Vector3::new(-0.19, 0.1, -0.3),
        Vector3::new(-0.19, -0.1, -0.3),
    ];
    let rows_n = 3 * k + nu;
    let mut j = DMatrix::<f64>::zeros(rows_n, nv);
    let mut rows = Vec::new();
    for c in 0..k {
        let robot = (c / 4) % 2;
        let leg = c % 4;
        let p = feet[leg] + Vector3::new(0.03 * rng.sym(), 0.03 * rng.sym(), 0.03 * rng.sym());
        let frame = contact_frame(&mut rng, 0.3);
        let mut jp = DMatrix::<f64>::zeros(3, nv);
        let o = 18 * robot;
        jp.view_mut((0, o), (3, 3)).copy_from(&Matrix3::identity());
        jp.view_mut((0, o + 3), (3, 3)).copy_from(&(-skew(p)));
        for r in 0..3 {
            for q in 0..3 {
                jp[(r, o + 6 + 3 * leg + q)] = 0.25 * rng.sym();
            }
        }
        // Robot–robot contact: the other robot's point moves the other way.
        if rng.uniform() < 0.15 {
            let o2 = 18 * (1 - robot);
            let p2 = Vector3::new(0.2 * rng.sym(), 0.1 * rng.sym(), 0.06);
            jp.view_mut((0, o2), (3, 3))
                .copy_from(&(-Matrix3::identity()));
            jp.view_mut((0, o2 + 3), (3, 3)).copy_from(&skew(p2));
        }
        let jc = frame * jp;
        j.view_mut((3 * c, 0), (3, nv)).copy_from(&jc);
        let mu = if rng.uniform() < 0.1 {
            0.0
        } else {
            rng.range(0.0, 1.2)
        };
        rows.push(RowKind::Cone { mu });
    }
    for u in 0..nu {
        let dof = 18 * (u % 2) + 6 + (rng.uniform() * 12.0) as usize % 12;
        j[(3 * k + u, dof)] = if rng.uniform() < 0.5 { 1.0 } else { -1.0 };
        rows.push(RowKind::Unilateral);
    }
    let chol = m.clone().cholesky().expect("M SPD");
    let minv_jt = chol.solve(&j.transpose());
    let mut a = &j * minv_jt;
    a = (&a + a.transpose()) * 0.5;
    let r: Vec<f64> = (0..rows_n).map(|i| eps * a[(i, i)] + floor).collect();
    let mut v = DVector::<f64>::zeros(nv);
    for robot in 0..2 {
        let o = 18 * robot;
        let vz = if compressive {
            -rng.range(0.02, 0.6)
        } else {
            rng.range(0.05, 0.6)
        };
        v[o] = 0.2 * rng.sym();
        v[o + 1] = 0.2 * rng.sym();
        v[o + 2] = vz;
        for i in 3..6 {
            v[o + i] = 0.5 * rng.sym();
        }
        for i in 6..18 {
            v[o + i] = rng.sym();
        }
    }
    let mut b: Vec<f64> = (&j * v).iter().copied().collect();
    for c in 0..k {
        b[3 * c] -= rng.range(0.0, 0.02);
    }
    for u in 0..nu {
        b[3 * k + u] += 0.1 * rng.sym();
    }
    Owned { a, r, b, rows }
}
