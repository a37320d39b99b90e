//! The fast contact solver must never panic on a valid problem: A = L Lᵀ from the bytes (sizes
//! clamped), any μ ≥ 0, r > 0, b; the output is finite and, when Solved, in the cones.
#![no_main]

use cojump_core::contact::solver::{
    cone_violation, kkt_residual, ContactProblem, ContactSolver, PgsSolver, SolveStatus,
};
use cojump_core::contact::RowKind;
use cojump_core::{Data, Model};
use libfuzzer_sys::fuzz_target;

/// Reads the bytes as a stream of small numbers (zero once exhausted).
struct Bytes<'a>(&'a [u8]);
impl Bytes<'_> {
    fn byte(&mut self) -> u8 {
        match self.0.split_first() {
            Some((b, rest)) => {
                self.0 = rest;
                *b
            }
            None => 0,
        }
    }
    /// A value in [-1, 1] times 10^(e) with e in [-3, 3].
    fn value(&mut self) -> f64 {
        let m = (self.byte() as f64 - 127.5) / 127.5;
        let e = (self.byte() % 7) as i32 - 3;
        m * 10f64.powi(e)
    }
}

fuzz_target!(|bytes: &[u8]| {
    let mut s = Bytes(bytes);
    let cones = (s.byte() % 9) as usize;
    let unilateral = (s.byte() % 4) as usize;
    let mut rows = Vec::new();
    for _ in 0..cones {
        let b = s.byte();
        let mu = if b < 32 {
            0.0
        } else {
            (b as f64 - 32.0) / 100.0
        };
        rows.push(RowKind::Cone { mu });
    }
    for _ in 0..unilateral {
        rows.push(RowKind::Unilateral);
    }
    let m = 3 * cones + unilateral;
    let rank = (s.byte() as usize % (m + 1)).max(1);
    let l: Vec<f64> = (0..m * rank).map(|_| s.value()).collect();
    // The fuzz crate does not depend on nalgebra: take a `DMatrix<f64>` from a one-link
    // model's workspace and resize it (inherent methods and indexing need no import).
    let model = Model::from_urdf_str(r#"<robot name="r"><link name="base"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link></robot>"#)
        .expect("one-link URDF");
    let mut a = Data::new(&model).mass_matrix.clone().resize(m, m, 0.0);
    for i in 0..m {
        for j in 0..=i {
            let v: f64 = (0..rank).map(|c| l[i * rank + c] * l[j * rank + c]).sum();
            a[(i, j)] = v;
            a[(j, i)] = v;
        }
    }
    let r: Vec<f64> = (0..m)
        .map(|i| (a[(i, i)] * 10f64.powi(-((s.byte() % 7) as i32) - 1)).max(0.0) + 1e-8)
        .collect();
    let b: Vec<f64> = (0..m).map(|_| s.value()).collect();
    let mut lambda: Vec<f64> = (0..m).map(|_| s.value()).collect();
    let p = ContactProblem {
        a: &a,
        r: &r,
        b: &b,
        rows: &rows,
    };
    let mut solver = PgsSolver::new(4);
    solver.settings.max_iterations = 200;
    let stats = solver
        .solve(&p, &mut lambda)
        .expect("a well-formed problem is accepted");
    assert!(lambda.iter().all(|v| v.is_finite()), "{stats:?} {lambda:?}");
    if stats.status == SolveStatus::Solved {
        let scale = lambda.iter().fold(1e-300f64, |s, v| s.max(v.abs()));
        assert!(cone_violation(&p, &lambda) <= 1e-9 * scale, "{stats:?}");
        // Solved means the stopping rule held: the residual is within the solver's tolerance.
        let res = kkt_residual(&p, &lambda);
        assert!(res <= solver.settings.tolerance * (1.0 + 1e-9), "{stats:?}: residual {res:e}");
    }
});
