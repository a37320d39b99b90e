//! The reference contact solver: clarabel (interior point), feature `clarabel` (std).
//!
//! Variables `x = λ`; `P = A + diag(r)` (dense upper triangle, CSC, zeros kept so the pattern
//! never changes), `q = b`. Constraints `s = −C λ ∈ K` with one cone per block:
//! a `Cone { mu > 0 }` block becomes `SecondOrderConeT(3)` on `(μ λ_n, λ_t1, λ_t2)` (clarabel's
//! `(t, x)`, `‖x‖ ≤ t`; scaling the normal by μ rather than the tangents by 1/μ keeps small μ
//! well conditioned); a `Cone { mu: 0 }` block becomes `λ_n ≥ 0` plus `λ_t = 0` (a
//! `ZeroConeT(2)`); a `Unilateral` row `λ ≥ 0`. Consecutive nonnegative rows share one cone.
//!
//! With [`ClarabelSolver::reuse`] (default), a solver whose block structure matches the previous
//! call's (same rows, same μ = 0 pattern) is kept and updated (`update_P`, `update_q`,
//! `update_A` for changed μ) instead of rebuilt; this needs `presolve_enable = false`.
//! Equilibration is off so that updates do not inherit the first problem's scaling.

use alloc::string::ToString;
use alloc::vec::Vec;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

use super::solver::{kkt_residual, ContactProblem, ContactSolver, SolveStats, SolveStatus};
use super::RowKind;
use crate::error::{check_len, CoreError};

/// Shape of the constraint rows: per block, unilateral / frictionless cone / friction cone.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Shape {
    Unilateral,
    Frictionless,
    Friction,
}

fn shape(kind: &RowKind) -> Shape {
    match *kind {
        RowKind::Unilateral => Shape::Unilateral,
        RowKind::Cone { mu: 0.0 } => Shape::Frictionless,
        RowKind::Cone { .. } => Shape::Friction,
    }
}

/// clarabel behind [`ContactSolver`].
pub struct ClarabelSolver {
    /// Reuse the solver object across calls with the same structure.
    pub reuse: bool,
    /// Tolerance for `tol_gap_abs`, `tol_gap_rel` and `tol_feas` (default 1e-8).
    pub tolerance: f64,
    solver: Option<DefaultSolver<f64>>,
    shapes: Vec<Shape>,
    m: usize,
    p_values: Vec<f64>,
    a_values: Vec<f64>,
}

impl Default for ClarabelSolver {
    fn default() -> Self {
        Self::new()
    }
}

impl ClarabelSolver {
    /// Tolerance 1e-8, reuse on.
    pub fn new() -> Self {
        ClarabelSolver {
            reuse: true,
            tolerance: 1e-8,
            solver: None,
            shapes: Vec::new(),
            m: 0,
            p_values: Vec::new(),
            a_values: Vec::new(),
        }
    }

    fn settings(&self) -> DefaultSettings<f64> {
        DefaultSettingsBuilder::default()
            .verbose(false)
            .presolve_enable(false)
            .equilibrate_enable(false)
            .input_sparse_dropzeros(false)
            .iterative_refinement_enable(false)
            .tol_gap_abs(self.tolerance)
            .tol_gap_rel(self.tolerance)
            .tol_feas(self.tolerance)
            .tol_ktratio(self.tolerance.sqrt().min(1e-6))
            .max_iter(100)
            .build()
            .expect("valid clarabel settings")
    }

    /// Fills `p_values` (upper triangle, column by column) and `a_values` (the constraint
    /// matrix, one entry per variable in column order).
    fn values(&mut self, p: &ContactProblem) {
        let m = p.dim();
        self.p_values.clear();
        for j in 0..m {
            for i in 0..=j {
                let d = if i == j { p.r[i] } else { 0.0 };
                self.p_values.push(p.a[(i, j)] + d);
            }
        }
        self.a_values.clear();
        for kind in p.rows {
            match *kind {
                RowKind::Unilateral => self.a_values.push(-1.0),
                RowKind::Cone { mu: 0.0 } => self.a_values.extend_from_slice(&[-1.0, 1.0, 1.0]),
                RowKind::Cone { mu } => self.a_values.extend_from_slice(&[-mu, -1.0, -1.0]),
            }
        }
    }

    fn build(&mut self, p: &ContactProblem) -> Result<(), CoreError> {
        let m = p.dim();
        let mut colptr = Vec::with_capacity(m + 1);
        let mut rowval = Vec::with_capacity(m * (m + 1) / 2);
        colptr.push(0);
        for j in 0..m {
            rowval.extend(0..=j);
            colptr.push(rowval.len());
        }
        let pm = CscMatrix::new(m, m, colptr, rowval, self.p_values.clone());
        // One entry per column: row i of the constraints is variable i.
        let am = CscMatrix::new(
            m,
            m,
            (0..=m).collect(),
            (0..m).collect(),
            self.a_values.clone(),
        );
        let mut cones: Vec<SupportedConeT<f64>> = Vec::new();
        let mut nonneg = 0;
        let flush = |cones: &mut Vec<SupportedConeT<f64>>, nonneg: &mut usize| {
            if *nonneg > 0 {
                cones.push(SupportedConeT::NonnegativeConeT(*nonneg));
                *nonneg = 0;
            }
        };
        for kind in p.rows {
            match shape(kind) {
                Shape::Unilateral => nonneg += 1,
                Shape::Frictionless => {
                    nonneg += 1;
                    flush(&mut cones, &mut nonneg);
                    cones.push(SupportedConeT::ZeroConeT(2));
                }
                Shape::Friction => {
                    flush(&mut cones, &mut nonneg);
                    cones.push(SupportedConeT::SecondOrderConeT(3));
                }
            }
        }
        flush(&mut cones, &mut nonneg);
        let zeros = alloc::vec![0.0; m];
        let solver = DefaultSolver::new(&pm, p.b, &am, &zeros, &cones, self.settings())
            .map_err(|e| CoreError::invalid("clarabel", e.to_string()))?;
        self.solver = Some(solver);
        self.shapes.clear();
        self.shapes.extend(p.rows.iter().map(shape));
        self.m = m;
        Ok(())
    }
}

impl ContactSolver for ClarabelSolver {
    fn name(&self) -> &'static str {
        "clarabel"
    }

    fn solve(&mut self, p: &ContactProblem, lambda: &mut [f64]) -> Result<SolveStats, CoreError> {
        let m = p.validate()?;
        check_len("lambda", m, lambda.len())?;
        if m == 0 {
            return Ok(SolveStats {
                iterations: 0,
                residual: 0.0,
                status: SolveStatus::Solved,
            });
        }
        self.values(p);
        let same = self.reuse
            && self.solver.is_some()
            && self.m == m
            && self.shapes.len() == p.rows.len()
            && self.shapes.iter().zip(p.rows).all(|(s, k)| *s == shape(k));
        if same {
            let solver = self.solver.as_mut().expect("checked");
            let upd = solver
                .update_P(&self.p_values)
                .and_then(|_| solver.update_q(&p.b.to_vec()))
                .and_then(|_| solver.update_A(&self.a_values));
            if upd.is_err() {
                self.build(p)?;
            }
        } else {
            self.build(p)?;
        }
        let solver = self.solver.as_mut().expect("built");
        solver.solve();
        let status = match solver.solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => SolveStatus::Solved,
            SolverStatus::MaxIterations | SolverStatus::MaxTime => SolveStatus::MaxIterations,
            _ => SolveStatus::NumericalError,
        };
        let iterations = solver.info.iterations as usize;
        if status == SolveStatus::NumericalError || solver.solution.x.iter().any(|v| !v.is_finite())
        {
            lambda.fill(0.0);
            return Ok(SolveStats {
                iterations,
                residual: kkt_residual(p, lambda),
                status: SolveStatus::NumericalError,
            });
        }
        lambda.copy_from_slice(&solver.solution.x);
        Ok(SolveStats {
            iterations,
            residual: kkt_residual(p, lambda),
            status,
        })
    }
}
