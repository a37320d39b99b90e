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

use cojump_core::contact::solver::{ContactSolver, PgsSolver, SolveStatus};
use cojump_core::contact::RowKind;
use cojump_testkit::contact::{random_problem, Owned, Rng};
use nalgebra::{DMatrix, DVector};

const PROBLEMS: usize = 64;
const REPETITIONS: usize = 7;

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
