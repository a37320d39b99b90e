//! `taskset -c 0 cargo bench -p cojump-core --features clarabel --bench contact`: µs per contact
//! solve, fast block Gauss–Seidel + active-set Newton (cold and warm-started; "sweeps" are its
//! outer iterations, see `contact::solver`) against clarabel (new + solve and a
//! reused solver), on random two-quadruped problems (the generator of
//! `tests/contact_solver.rs`, μ = 0.8, r = 1e-3·diag(A) + 1e-8, compressive b). Also the dense
//! Cholesky that one interior-point iteration would need, for the choice of algorithm.
//! Environment knobs for exploring the fast solver: `TOL` (tolerance), `POL` (polish_every),
//! `OMEGA` (over-relaxation). Unsolved solves are reported on stderr.

use std::hint::black_box;
use std::time::Instant;

use cojump_core::contact::solver::{ContactProblem, ContactSolver, PgsSolver, SolveStatus};
use cojump_core::contact::RowKind;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

const PROBLEMS: usize = 64;
const REPETITIONS: usize = 7;

/// An owned contact problem.
#[derive(Clone, Debug)]
struct Owned {
    a: DMatrix<f64>,
    r: Vec<f64>,
    b: Vec<f64>,
    rows: Vec<RowKind>,
}

impl Owned {
    fn problem(&self) -> ContactProblem<'_> {
        ContactProblem {
            a: &self.a,
            r: &self.r,
            b: &self.b,
            rows: &self.rows,
        }
    }
}

/// xorshift64*.
struct Rng(u64);
impl Rng {
    fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1)
    }
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
    fn sym(&mut self) -> f64 {
        self.range(-1.0, 1.0)
    }
}

fn skew(p: Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -p.z, p.y, p.z, 0.0, -p.x, -p.y, p.x, 0.0)
}

/// A contact frame (rows n, t1, t2) around a normal tilted from +z by up to `tilt`.
fn contact_frame(rng: &mut Rng, tilt: f64) -> Matrix3<f64> {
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
fn random_problem(seed: u64, k: usize, nu: usize, eps: f64, compressive: bool) -> Owned {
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
    let r: Vec<f64> = (0..rows_n).map(|i| eps * a[(i, i)] + 1e-8).collect();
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

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// Median over repetitions of the mean µs per call of `f` over all problems.
fn time(mut f: impl FnMut(usize)) -> f64 {
    let mut reps = Vec::new();
    for _ in 0..REPETITIONS {
        let t = Instant::now();
        for i in 0..PROBLEMS {
            f(i);
        }
        reps.push(t.elapsed().as_secs_f64() * 1e6 / PROBLEMS as f64);
    }
    median(reps)
}

fn main() {
    println!(
        "| k | rows | pgs cold µs | sweeps | pgs warm µs | sweeps | clarabel new+solve µs | clarabel reused µs | iters | Cholesky m×m µs |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for k in [4usize, 8, 16, 20] {
        let problems: Vec<Owned> = (0..PROBLEMS)
            .map(|i| {
                let mut o = random_problem(1000 * k as u64 + i as u64, k, 0, 1e-3, true);
                o.rows = vec![RowKind::Cone { mu: 0.8 }; k];
                o
            })
            .collect();
        let m = 3 * k;
        // Warm starts: solutions of slightly perturbed problems (b scaled by 1.03, plus noise).
        let mut rng = Rng::new(k as u64);
        let mut pgs = PgsSolver::new(m);
        if let Ok(t) = std::env::var("TOL") {
            pgs.settings.tolerance = t.parse().unwrap();
        }
        if let Ok(t) = std::env::var("POL") {
            pgs.settings.polish_every = t.parse().unwrap();
        }
        if let Ok(t) = std::env::var("OMEGA") {
            pgs.settings.omega = t.parse().unwrap();
        }
        let warm: Vec<Vec<f64>> = problems
            .iter()
            .map(|o| {
                let mut other = o.clone();
                for bi in other.b.iter_mut() {
                    *bi = *bi * 1.03 + 0.002 * rng.sym();
                }
                let mut l = vec![0.0; m];
                pgs.solve(&other.problem(), &mut l).unwrap();
                l
            })
            .collect();
        let mut lambda = vec![0.0; m];
        let (mut cold_sweeps, mut warm_sweeps) = (Vec::new(), Vec::new());
        for (o, w) in problems.iter().zip(&warm) {
            lambda.fill(0.0);
            let s = pgs.solve(&o.problem(), &mut lambda).unwrap();
            if s.status != SolveStatus::Solved {
                eprintln!("cold {s:?}");
            }
            cold_sweeps.push(s.iterations as f64);
            lambda.copy_from_slice(w);
            let s = pgs.solve(&o.problem(), &mut lambda).unwrap();
            if s.status != SolveStatus::Solved {
                eprintln!("warm {s:?}");
            }
            warm_sweeps.push(s.iterations as f64);
        }
        let cold = time(|i| {
            lambda.fill(0.0);
            black_box(
                pgs.solve(black_box(&problems[i].problem()), &mut lambda)
                    .unwrap(),
            );
        });
        let warm_t = time(|i| {
            lambda.copy_from_slice(&warm[i]);
            black_box(
                pgs.solve(black_box(&problems[i].problem()), &mut lambda)
                    .unwrap(),
            );
        });
        let (cl_new, cl_reuse, cl_iters) = clarabel(&problems, m);
        let chol = {
            let h = &problems[0].a
                + DMatrix::from_diagonal(&DVector::from_column_slice(&problems[0].r));
            let rhs = DVector::from_column_slice(&problems[0].b);
            time(|_| {
                let c = black_box(h.clone()).cholesky().unwrap();
                black_box(c.solve(&rhs));
            })
        };
        println!(
            "| {k} | {m} | {cold:.2} | {:.0} | {warm_t:.2} | {:.0} | {cl_new} | {cl_reuse} | {cl_iters} | {chol:.2} |",
            median(cold_sweeps),
            median(warm_sweeps)
        );
    }
}

#[cfg(feature = "clarabel")]
fn clarabel(problems: &[Owned], m: usize) -> (String, String, String) {
    use cojump_core::contact::clarabel::ClarabelSolver;
    let mut lambda = vec![0.0; m];
    let mut iters = Vec::new();
    let new = time(|i| {
        let mut s = ClarabelSolver::new();
        s.reuse = false;
        let st = black_box(s.solve(&problems[i].problem(), &mut lambda).unwrap());
        if iters.len() < PROBLEMS {
            iters.push(st.iterations as f64);
        }
    });
    let mut s = ClarabelSolver::new();
    let reused = time(|i| {
        black_box(s.solve(&problems[i].problem(), &mut lambda).unwrap());
    });
    (
        format!("{new:.1}"),
        format!("{reused:.1}"),
        format!("{:.0}", median(iters)),
    )
}

#[cfg(not(feature = "clarabel"))]
fn clarabel(_: &[Owned], _: usize) -> (String, String, String) {
    ("-".into(), "-".into(), "-".into())
}
