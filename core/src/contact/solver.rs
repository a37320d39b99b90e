//! Contact solvers: the problem ([`ContactProblem`]), the [`ContactSolver`] trait, the fast
//! no_std block Gauss–Seidel solver ([`PgsSolver`]) and the optimality measures shared with the
//! reference solver (`clarabel`, feature `clarabel`): [`objective`], [`cone_violation`],
//! [`kkt_residual`].
//!
//! # Optimality measure (the stopping rule of every solver here)
//!
//! With `H = A + diag(r)` and `y = H λ + b` (the post-impulse contact velocity, the gradient),
//! `λ` is optimal iff for every block `λᵢ = Π_Kᵢ(λᵢ − ρᵢ yᵢ)` for any `ρᵢ > 0` (natural map of
//! the conic complementarity problem `Kᵢ ∋ λᵢ ⟂ yᵢ ∈ Kᵢ*`). [`kkt_residual`] takes
//! `ρᵢ = rowsᵢ / trace(Hᵢᵢ)` (an impulse per velocity of the block) and returns
//!
//! `max_i ‖λᵢ − Π_Kᵢ(λᵢ − ρᵢ yᵢ)‖₂ / max(‖λ‖_∞, max_i ρᵢ ‖bᵢ‖_∞)`,
//!
//! dimensionless: the impulse error of a Euclidean projected-gradient step relative to the
//! problem's impulse scale (the largest of the solution and the impulse that would cancel `b`
//! block by block). It is 0 exactly at the optimum; the residual in the directions where `H`
//! is only `r` (the null space of a rank-deficient `A`) is damped by `rᵢ/Hᵢᵢ`, which is why the
//! objective converges much faster than `λ` there.
//!
//! # The fast solver: block Gauss–Seidel + active-set Newton on the slip manifold
//!
//! [`PgsSolver`] alternates two monotone steps on the strongly convex objective:
//!
//! 1. **Newton phase** (up to [`PgsSettings::newton_steps`] steps). Each block is classified
//!    from the current λ: *off* (λ = 0, held), *free* (sticking contact or unilateral row
//!    with λ > 0: its rows are free variables), *sliding* (on the cone boundary
//!    `λ = n (1, μ u)`, `‖u‖ = 1`, with the friction multiplier of the right sign,
//!    `y_t·u ≤ 0`; otherwise it is released as free): two variables, the magnitude `n` along
//!    the ray and the slip angle, moved along `(1, μu)` and `(0, u⊥)`. The reduced Hessian is
//!    `Eᵀ H E` plus, for each sliding block, the curvature of the cone surface
//!    `κ = −y_t·u / (μ n) ≥ 0` on its angle variable (the second-order term of the
//!    parametrisation; the n–angle cross term `y_t·u⊥ / n` vanishes at a solution and is
//!    dropped). One dense Cholesky gives the step; the candidate rotates `u` by it
//!    (normalising `u + φ u⊥`, a second-order retraction) and is projected onto the cones;
//!    backtracking halves the step until the objective decreases (or, within rounding of the
//!    objective, until the natural-map residual decreases). With the active set right this is
//!    Newton's method on the KKT system of the whole problem, magnitudes *and* slip
//!    directions, so it converges quadratically, including in the directions where `H` is only
//!    the regularisation `r` (rank-deficient `A`) where Gauss–Seidel crawls. (Ending the
//!    phase after a cut step saved ~10 % cold at k = 16 but stalled one of 20 000 problems.)
//! 2. **One block Gauss–Seidel sweep**: each 3×3 block subproblem solved *exactly* in its
//!    Coulomb cone ([`cone_block`]). It never increases the objective and is what changes the
//!    active set (contacts that activate, release, start or stop sliding). A cold start runs
//!    two sweeps before the first Newton phase.
//!
//! Both steps decrease the objective, and the sweeps alone converge (block coordinate descent
//! on a strongly convex function over a product of closed convex sets), so the method converges
//! from any start; Newton makes the end game quadratic. Deterministic; no allocation once the
//! workspace has grown to the largest problem seen. The stopping rule is [`kkt_residual`] ≤
//! [`PgsSettings::tolerance`] (1e-8), confirmed on an exactly recomputed gradient; after
//! [`PgsSettings::max_iterations`] (200) iterations the last iterate (the best in objective) is
//! returned with [`SolveStatus::MaxIterations`]. Over 50 000 generated problems of the test
//! suite (1–20 contacts, 0–3 unilateral rows, μ ∈ [0, 1.2], r = 1e-4…1e-2 · diag(A) + 1e-10
//! or 1e-8, compressive and separating, cold and warm) none needs more than 61 iterations.
//!
//! Why this and not the other options (bench: `taskset -c 0 cargo bench -p cojump-core
//! --features clarabel --bench contact`, one pinned core, µs per solve, cold / warm):
//!
//! | k  | before: PGS + frozen-direction polish | this solver | clarabel (reused) |
//! |----|---------------------------------------|-------------|-------------------|
//! | 4  | 11.0 / 7.5                            | 4.6 / 2.2   | 42                |
//! | 8  | 30.7 / 21.2                           | 13.1 / 6.2  | 109               |
//! | 16 | 520 / 373 (some never converge)       | 79 / 23     | 418               |
//! | 20 | –                                     | 176 / 47    | 673               |
//!
//! The previous polish froze each sliding contact's direction (one magnitude variable), so the
//! slip angles were left to Gauss–Seidel: at 16 contacts it stalled at residual ~1e-7 and hit
//! the 1000-sweep cap in about half of 400 random cases. A dense interior-point method
//! (option "IPM fallback") needs 9–11 iterations (clarabel's counts), each one factorisation
//! of all m rows (this file's Cholesky: 1.6 µs at m = 24, 7 µs at m = 48, 12 µs at m = 60) and
//! cannot use the warm start: ≥ 70 µs at k = 16 warm, where the Newton phase needs ~3
//! factorisations of the (smaller) active set. A semismooth Newton on the natural map needs an
//! unsymmetric LU of the same size and a merit function that is not the objective; the
//! active-set Newton above keeps the symmetric positive definite system and the objective as
//! its merit, and has not needed a fallback on any generated problem.

use alloc::format;
use alloc::vec::Vec;

use nalgebra::DMatrix;

use super::RowKind;
use crate::error::{check_finite, check_len, CoreError};
use crate::math::sqrt;

/// One step's contact problem: minimise `½ λᵀ (A + diag(r)) λ + bᵀ λ` over the constraint
/// cones listed in `rows` (in row order).
#[derive(Clone, Copy, Debug)]
pub struct ContactProblem<'a> {
    /// Delassus matrix `J M⁻¹ Jᵀ` (m × m, symmetric positive semi-definite).
    pub a: &'a DMatrix<f64>,
    /// Diagonal regularisation (m), > 0.
    pub r: &'a [f64],
    /// Linear term (m): contact-frame velocity before impulses plus stabilisation.
    pub b: &'a [f64],
    /// Constraint blocks in row order; their rows add up to m.
    pub rows: &'a [RowKind],
}

impl ContactProblem<'_> {
    /// Number of rows m.
    pub fn dim(&self) -> usize {
        self.b.len()
    }

    /// The O(m) part of [`ContactProblem::validate`]: sizes, and finite `r` and `b` (a finite
    /// `A` built as `W Wᵀ` has a finite diagonal, hence finite `r = softness · diag + ε`).
    /// Returns m.
    pub fn validate_sizes(&self) -> Result<usize, CoreError> {
        let m = self.a.nrows();
        check_len("contact problem A (columns)", m, self.a.ncols())?;
        check_len("contact problem r", m, self.r.len())?;
        check_len("contact problem b", m, self.b.len())?;
        let rows: usize = self.rows.iter().map(RowKind::rows).sum();
        check_len("contact problem rows (sum of RowKind::rows)", m, rows)?;
        check_finite("contact problem r", self.r)?;
        check_finite("contact problem b", self.b)?;
        Ok(m)
    }

    /// Checks sizes (A m × m, r, b and the rows' sum all m), finiteness, symmetry of A (to
    /// 1e-9 of its largest entry), μ ≥ 0 and r > 0. Returns m.
    pub fn validate(&self) -> Result<usize, CoreError> {
        let m = self.validate_sizes()?;
        check_finite("contact problem A", self.a.as_slice())?;
        for (i, &ri) in self.r.iter().enumerate() {
            if ri <= 0.0 {
                return Err(CoreError::invalid(
                    format!("contact problem r[{i}]"),
                    format!("regularisation must be > 0, got {ri}"),
                ));
            }
        }
        for (i, kind) in self.rows.iter().enumerate() {
            if let RowKind::Cone { mu } = *kind {
                if !(mu.is_finite() && mu >= 0.0) {
                    return Err(CoreError::invalid(
                        format!("contact problem block {i}"),
                        format!("friction coefficient must be finite and >= 0, got {mu}"),
                    ));
                }
            }
        }
        let a = self.a.as_slice();
        let scale = a.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        for j in 0..m {
            for i in 0..j {
                let (aij, aji) = (a[i + j * m], a[j + i * m]);
                if (aij - aji).abs() > 1e-9 * scale {
                    return Err(CoreError::invalid(
                        "contact problem A",
                        format!("not symmetric: A[{i},{j}] = {aij}, A[{j},{i}] = {aji}"),
                    ));
                }
            }
        }
        Ok(m)
    }
}

/// How a solve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SolveStatus {
    /// The stopping rule was met: the residual is below the solver's tolerance.
    Solved,
    /// The iteration cap was reached first; the returned `λ` is the last (feasible) iterate.
    MaxIterations,
    /// The iteration produced non-finite numbers (an indefinite `A`, overflow); `λ` is reset to
    /// zero.
    NumericalError,
}

/// What a solve did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveStats {
    /// Iterations taken (sweeps for Gauss–Seidel, interior-point iterations for clarabel).
    pub iterations: usize,
    /// [`kkt_residual`] of the returned `λ`.
    pub residual: f64,
    /// How it ended.
    pub status: SolveStatus,
}

/// A contact solver.
pub trait ContactSolver {
    /// Short name for tables and logs.
    fn name(&self) -> &'static str;

    /// Solves `p`. `lambda` (length m) holds the warm start on entry (zeros for none) and the
    /// solution on exit. Errors only for an invalid problem (see [`ContactProblem::validate`]).
    fn solve(&mut self, p: &ContactProblem, lambda: &mut [f64]) -> Result<SolveStats, CoreError>;

    /// [`ContactSolver::solve`] for a problem whose builder guarantees what
    /// [`ContactProblem::validate`] checks (a backend's own assembly: `A = W Wᵀ` is symmetric
    /// by construction). Solvers whose validation matters for their cost skip its O(m²) part
    /// outside debug builds; the default validates fully.
    fn solve_trusted(
        &mut self,
        p: &ContactProblem,
        lambda: &mut [f64],
    ) -> Result<SolveStats, CoreError> {
        self.solve(p, lambda)
    }
}

/// `½ λᵀ (A + diag(r)) λ + bᵀ λ`. Sizes must agree (panics otherwise).
pub fn objective(p: &ContactProblem, lambda: &[f64]) -> f64 {
    let m = p.dim();
    let a = p.a.as_slice();
    let mut f = 0.0;
    for j in 0..m {
        let col = &a[j * m..(j + 1) * m];
        let mut hl = p.r[j] * lambda[j];
        for i in 0..m {
            hl += col[i] * lambda[i];
        }
        f += lambda[j] * (0.5 * hl + p.b[j]);
    }
    f
}

/// Largest violation of the constraints: `max(‖λ_t‖ − μ λ_n, −λ_n)` over cones (for μ = 0,
/// `‖λ_t‖` and `−λ_n`), `−λ` over unilateral rows; 0 when feasible. Sizes must agree.
pub fn cone_violation(p: &ContactProblem, lambda: &[f64]) -> f64 {
    let mut v = 0.0f64;
    let mut k = 0;
    for kind in p.rows {
        match *kind {
            RowKind::Cone { mu } => {
                let (n, t1, t2) = (lambda[k], lambda[k + 1], lambda[k + 2]);
                v = v.max(hypot(t1, t2) - mu * n).max(-n);
                k += 3;
            }
            RowKind::Unilateral => {
                v = v.max(-lambda[k]);
                k += 1;
            }
        }
    }
    v
}

/// The solvers' optimality measure (module docs): the relative natural-map residual. Sizes
/// must agree.
pub fn kkt_residual(p: &ContactProblem, lambda: &[f64]) -> f64 {
    let m = p.dim();
    let mut y = Vec::from(p.b);
    let a = p.a.as_slice();
    for j in 0..m {
        let l = lambda[j];
        y[j] += p.r[j] * l;
        for i in 0..m {
            y[i] += a[i + j * m] * l;
        }
    }
    let diag = |i: usize| a[i + i * m] + p.r[i];
    natural_residual(p.rows, lambda, &y, p.b, diag)
}

/// The residual from `y = Hλ + b`, with `diag(i) = Hᵢᵢ`.
fn natural_residual(
    rows: &[RowKind],
    lambda: &[f64],
    y: &[f64],
    b: &[f64],
    diag: impl Fn(usize) -> f64,
) -> f64 {
    let mut res = 0.0f64;
    let mut scale = 0.0f64;
    let mut k = 0;
    for kind in rows {
        match *kind {
            RowKind::Cone { mu } => {
                let rho = 3.0 / (diag(k) + diag(k + 1) + diag(k + 2));
                let l = [lambda[k], lambda[k + 1], lambda[k + 2]];
                let z = [
                    l[0] - rho * y[k],
                    l[1] - rho * y[k + 1],
                    l[2] - rho * y[k + 2],
                ];
                let pz = project_cone(z, mu);
                let d = [l[0] - pz[0], l[1] - pz[1], l[2] - pz[2]];
                res = res.max(sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
                scale = scale.max(l[0].abs()).max(l[1].abs()).max(l[2].abs());
                for bi in &b[k..k + 3] {
                    scale = scale.max(rho * bi.abs());
                }
                k += 3;
            }
            RowKind::Unilateral => {
                let rho = 1.0 / diag(k);
                let l = lambda[k];
                res = res.max((l - (l - rho * y[k]).max(0.0)).abs());
                scale = scale.max(l.abs()).max(rho * b[k].abs());
                k += 1;
            }
        }
    }
    if res == 0.0 {
        0.0
    } else {
        res / scale.max(f64::MIN_POSITIVE)
    }
}

#[inline]
fn hypot(x: f64, y: f64) -> f64 {
    sqrt(x * x + y * y)
}

/// Euclidean projection onto `{‖t‖ ≤ μ n}`.
#[inline]
fn project_cone(z: [f64; 3], mu: f64) -> [f64; 3] {
    let s = hypot(z[1], z[2]);
    if s <= mu * z[0] {
        z
    } else if mu * s <= -z[0] {
        [0.0; 3]
    } else {
        let n = (z[0] + mu * s) / (1.0 + mu * mu);
        let f = mu * n / s;
        [n, f * z[1], f * z[2]]
    }
}

/// Settings of [`PgsSolver`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PgsSettings {
    /// Cap on outer iterations (one iteration: a Newton phase, then one Gauss–Seidel sweep).
    pub max_iterations: usize,
    /// Stop when [`kkt_residual`] ≤ this.
    pub tolerance: f64,
    /// Over-relaxation factor in (0, 2) of the sweeps: a block moves `ω` times its exact step
    /// when that stays in its cone (otherwise the exact step).
    pub omega: f64,
    /// A Newton phase (module docs, [`PgsSolver`]) runs before the sweep of every this many
    /// iterations; 0 disables it (plain block Gauss–Seidel).
    pub polish_every: usize,
    /// Most Newton steps of one phase (each one dense Cholesky of the active rows).
    pub newton_steps: usize,
}

impl Default for PgsSettings {
    fn default() -> Self {
        PgsSettings {
            max_iterations: 200,
            tolerance: 1e-8,
            omega: 1.0,
            polish_every: 1,
            newton_steps: 4,
        }
    }
}

/// Sweeps before the first Newton phase of a cold start.
const COLD_SWEEPS: usize = 2;

/// How a block enters the Newton step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
enum Mode {
    /// λ = 0, held there.
    #[default]
    Off,
    /// All rows free (a sticking contact, or a released sliding one): 3 variables.
    Free3,
    /// On the cone boundary: the normal magnitude along the ray and the slip angle, 2 variables.
    Slide,
    /// One free row (a unilateral row or a frictionless contact's normal).
    Free1,
}

/// Per-block data, computed once per solve (the Newton fields once per step).
#[derive(Clone, Copy, Debug, Default)]
struct Block {
    /// First row.
    start: usize,
    /// 0: unilateral; 1: cone.
    cone: bool,
    mu: f64,
    /// `Hᵢᵢ` (3×3 row-major; `[0]` alone for unilateral).
    g: [f64; 9],
    /// `Hᵢᵢ⁻¹`.
    gi: [f64; 9],
    /// Newton: the block's role, its first variable, the unit direction of `λ_t` (Slide) and
    /// the curvature term of the slip angle (Slide).
    mode: Mode,
    var: usize,
    u: [f64; 2],
    kappa: f64,
}

/// Block projected Gauss–Seidel with exact per-block cone solves, accelerated by Newton steps
/// on the active set including the slip directions (module docs). `no_std`, deterministic; its
/// workspace grows only when a problem has more rows than any before.
#[derive(Clone, Debug)]
pub struct PgsSolver {
    /// Stopping rule, relaxation, Newton schedule.
    pub settings: PgsSettings,
    y: Vec<f64>,
    blocks: Vec<Block>,
    /// Newton variables: (first row, rows, weights): the variable moves λ[k..k+l] by w[..l].
    vars: Vec<(usize, usize, [f64; 3])>,
    /// `H E` (m × p, column-major).
    he: Vec<f64>,
    /// Reduced Hessian (p × p, column-major, lower triangle), then its Cholesky factor.
    hred: Vec<f64>,
    /// Reduced right-hand side, then the Newton step.
    zred: Vec<f64>,
    /// Line-search candidate λ, its difference to λ and `H` times that, its gradient.
    cand: Vec<f64>,
    delta: Vec<f64>,
    hd: Vec<f64>,
    ycand: Vec<f64>,
}

impl PgsSolver {
    /// A solver with workspace for `max_rows` rows.
    pub fn new(max_rows: usize) -> Self {
        Self::with_settings(max_rows, PgsSettings::default())
    }

    /// A solver with the given settings.
    pub fn with_settings(max_rows: usize, settings: PgsSettings) -> Self {
        PgsSolver {
            settings,
            y: Vec::with_capacity(max_rows),
            blocks: Vec::with_capacity(max_rows),
            vars: Vec::with_capacity(max_rows),
            he: Vec::with_capacity(max_rows * max_rows),
            hred: Vec::with_capacity(max_rows * max_rows),
            zred: Vec::with_capacity(max_rows),
            cand: Vec::with_capacity(max_rows),
            delta: Vec::with_capacity(max_rows),
            hd: Vec::with_capacity(max_rows),
            ycand: Vec::with_capacity(max_rows),
        }
    }

    fn setup(&mut self, p: &ContactProblem) -> Result<(), CoreError> {
        let m = p.dim();
        let a = p.a.as_slice();
        let h = |i: usize, j: usize| a[i + j * m] + if i == j { p.r[i] } else { 0.0 };
        self.blocks.clear();
        let mut k = 0;
        for (bi, kind) in p.rows.iter().enumerate() {
            let mut blk = Block {
                start: k,
                ..Block::default()
            };
            match *kind {
                RowKind::Cone { mu } => {
                    blk.cone = true;
                    blk.mu = mu;
                    for i in 0..3 {
                        for j in 0..3 {
                            blk.g[3 * i + j] = h(k + i, k + j);
                        }
                    }
                    blk.gi = inverse3(&blk.g).ok_or_else(|| {
                        CoreError::invalid(
                            format!("contact problem block {bi}"),
                            "diagonal block of A + diag(r) is not positive definite",
                        )
                    })?;
                    k += 3;
                }
                RowKind::Unilateral => {
                    blk.g[0] = h(k, k);
                    if blk.g[0] <= 0.0 {
                        return Err(CoreError::invalid(
                            format!("contact problem block {bi}"),
                            "diagonal of A + diag(r) is not positive",
                        ));
                    }
                    blk.gi[0] = 1.0 / blk.g[0];
                    k += 1;
                }
            }
            self.blocks.push(blk);
        }
        Ok(())
    }

    /// `y = H λ + b`.
    fn gradient(&mut self, p: &ContactProblem, lambda: &[f64]) {
        let m = p.dim();
        let a = p.a.as_slice();
        self.y.clear();
        self.y.extend_from_slice(p.b);
        for j in 0..m {
            let l = lambda[j];
            if l != 0.0 {
                self.y[j] += p.r[j] * l;
                let col = &a[j * m..(j + 1) * m];
                for (yi, ai) in self.y.iter_mut().zip(col) {
                    *yi += ai * l;
                }
            }
        }
    }

    fn residual(&self, p: &ContactProblem, lambda: &[f64]) -> f64 {
        let m = p.dim();
        let a = p.a.as_slice();
        natural_residual(p.rows, lambda, &self.y, p.b, |i| a[i + i * m] + p.r[i])
    }

    /// One block Gauss–Seidel sweep (exact block minimisation, then over-relaxation); keeps
    /// `y` current.
    fn sweep(&mut self, p: &ContactProblem, lambda: &mut [f64]) {
        let m = p.dim();
        let a = p.a.as_slice();
        let omega = self.settings.omega;
        for blk in &self.blocks {
            let k = blk.start;
            let g = &blk.g;
            let mut delta = [0.0; 3];
            if blk.cone {
                let l = [lambda[k], lambda[k + 1], lambda[k + 2]];
                let gl = mul3(g, l);
                let lin = [
                    self.y[k] - gl[0],
                    self.y[k + 1] - gl[1],
                    self.y[k + 2] - gl[2],
                ];
                let x = cone_block(g, &blk.gi, lin, blk.mu, l);
                let mut new = x;
                if omega != 1.0 {
                    let e = [
                        l[0] + omega * (x[0] - l[0]),
                        l[1] + omega * (x[1] - l[1]),
                        l[2] + omega * (x[2] - l[2]),
                    ];
                    if hypot(e[1], e[2]) <= blk.mu * e[0] {
                        new = e;
                    }
                }
                delta = [new[0] - l[0], new[1] - l[1], new[2] - l[2]];
                lambda[k..k + 3].copy_from_slice(&new);
            } else {
                let l = lambda[k];
                let x = (l - self.y[k] * blk.gi[0]).max(0.0);
                let new = (l + omega * (x - l)).max(0.0);
                delta[0] = new - l;
                lambda[k] = new;
            }
            let rows = if blk.cone { 3 } else { 1 };
            for (c, &d) in delta.iter().enumerate().take(rows) {
                if d != 0.0 {
                    let j = k + c;
                    self.y[j] += p.r[j] * d;
                    let col = &a[j * m..(j + 1) * m];
                    for (yi, ai) in self.y.iter_mut().zip(col) {
                        *yi += ai * d;
                    }
                }
            }
        }
    }

    /// One Newton step on the current active set with a projected backtracking line search
    /// (module docs). `residual` is the current one; returns the new one when a step was
    /// taken (`y` kept current), `None` when no step decreased the objective (λ, y unchanged).
    fn newton(&mut self, p: &ContactProblem, lambda: &mut [f64], residual: f64) -> Option<f64> {
        let m = p.dim();
        let a = p.a.as_slice();
        // Classify.
        self.vars.clear();
        for blk in self.blocks.iter_mut() {
            let k = blk.start;
            blk.var = self.vars.len();
            blk.mode = Mode::Off;
            if !blk.cone {
                if lambda[k] > 0.0 {
                    blk.mode = Mode::Free1;
                    self.vars.push((k, 1, [1.0, 0.0, 0.0]));
                }
                continue;
            }
            let (n, t1, t2) = (lambda[k], lambda[k + 1], lambda[k + 2]);
            if n <= 0.0 {
                continue;
            }
            if blk.mu == 0.0 {
                blk.mode = Mode::Free1;
                self.vars.push((k, 1, [1.0, 0.0, 0.0]));
                continue;
            }
            let s = hypot(t1, t2);
            if s >= blk.mu * n * (1.0 - 1e-10) {
                let u = [t1 / s, t2 / s];
                // y_t = −σ u with σ ≥ 0 at a sliding optimum; σ < 0 releases the block.
                let yu = self.y[k + 1] * u[0] + self.y[k + 2] * u[1];
                if yu <= 0.0 {
                    blk.mode = Mode::Slide;
                    blk.u = u;
                    blk.kappa = -yu / (blk.mu * n);
                    self.vars.push((k, 3, [1.0, blk.mu * u[0], blk.mu * u[1]]));
                    self.vars.push((k + 1, 2, [-u[1], u[0], 0.0]));
                    continue;
                }
            }
            blk.mode = Mode::Free3;
            for c in 0..3 {
                self.vars.push((k + c, 1, [1.0, 0.0, 0.0]));
            }
        }
        let nv = self.vars.len();
        if nv == 0 {
            return None;
        }
        // H E, Eᵀ H E + curvature, −Eᵀ y.
        // Every column is written in full by its first row (l ≥ 1), so the buffer only grows
        // and is never zeroed.
        if self.he.len() < m * nv {
            self.he.resize(m * nv, 0.0);
        }
        for (q, &(k, l, w)) in self.vars.iter().enumerate() {
            let col = &mut self.he[q * m..(q + 1) * m];
            for c in 0..l {
                let j = k + c;
                let wc = w[c];
                let aj = &a[j * m..(j + 1) * m];
                if c == 0 {
                    for (hi, ai) in col.iter_mut().zip(aj) {
                        *hi = wc * ai;
                    }
                } else {
                    for (hi, ai) in col.iter_mut().zip(aj) {
                        *hi += wc * ai;
                    }
                }
                col[j] += wc * p.r[j];
            }
        }
        self.hred.clear();
        self.hred.resize(nv * nv, 0.0);
        self.zred.clear();
        for (q, &(kq, lq, wq)) in self.vars.iter().enumerate() {
            let mut rhs = 0.0;
            for c in 0..lq {
                rhs -= wq[c] * self.y[kq + c];
            }
            self.zred.push(rhs);
            let col = &self.he[q * m..(q + 1) * m];
            for (pp, &(kp, lp, wp)) in self.vars.iter().enumerate().take(q + 1) {
                let mut h = 0.0;
                for c in 0..lp {
                    h += wp[c] * col[kp + c];
                }
                self.hred[q + pp * nv] = h;
            }
        }
        for blk in &self.blocks {
            if blk.mode == Mode::Slide {
                let v = blk.var + 1;
                self.hred[v + v * nv] += blk.kappa;
            }
        }
        if !cholesky_solve(&mut self.hred, &mut self.zred, nv) {
            return None;
        }
        // Projected backtracking on the objective.
        let noise = {
            let mut s = 0.0;
            for i in 0..m {
                s += lambda[i].abs() * (self.y[i].abs() + p.b[i].abs());
            }
            1e-13 * s
        };
        self.cand.clear();
        self.cand.resize(m, 0.0);
        self.delta.clear();
        self.delta.resize(m, 0.0);
        self.hd.clear();
        self.hd.resize(m, 0.0);
        self.ycand.clear();
        self.ycand.resize(m, 0.0);
        let mut alpha = 1.0;
        for _ in 0..12 {
            self.candidate(lambda, alpha);
            self.hd.fill(0.0);
            let mut dec = 0.0;
            for j in 0..m {
                let d = self.cand[j] - lambda[j];
                self.delta[j] = d;
                if d != 0.0 {
                    dec += self.y[j] * d;
                    self.hd[j] += p.r[j] * d;
                    for (hi, ai) in self.hd.iter_mut().zip(&a[j * m..(j + 1) * m]) {
                        *hi += ai * d;
                    }
                }
            }
            for j in 0..m {
                dec += 0.5 * self.delta[j] * self.hd[j];
                self.ycand[j] = self.y[j] + self.hd[j];
            }
            let accept = if dec < -noise {
                true
            } else if dec <= noise {
                natural_residual(p.rows, &self.cand, &self.ycand, p.b, |i| {
                    a[i + i * m] + p.r[i]
                }) < residual
            } else {
                false
            };
            if accept {
                lambda.copy_from_slice(&self.cand);
                core::mem::swap(&mut self.y, &mut self.ycand);
                return Some(self.residual(p, lambda));
            }
            alpha *= 0.5;
        }
        None
    }

    /// `cand` = λ moved by `alpha` times the Newton step along each block's parametrisation,
    /// then projected onto the cones.
    fn candidate(&mut self, lambda: &[f64], alpha: f64) {
        let z = &self.zred;
        for blk in &self.blocks {
            let (k, v) = (blk.start, blk.var);
            match blk.mode {
                Mode::Off => {
                    let l = if blk.cone { 3 } else { 1 };
                    self.cand[k..k + l].copy_from_slice(&lambda[k..k + l]);
                }
                Mode::Free1 => {
                    self.cand[k] = (lambda[k] + alpha * z[v]).max(0.0);
                    if blk.cone {
                        self.cand[k + 1] = 0.0;
                        self.cand[k + 2] = 0.0;
                    }
                }
                Mode::Free3 => {
                    let x = [
                        lambda[k] + alpha * z[v],
                        lambda[k + 1] + alpha * z[v + 1],
                        lambda[k + 2] + alpha * z[v + 2],
                    ];
                    self.cand[k..k + 3].copy_from_slice(&project_cone(x, blk.mu));
                }
                Mode::Slide => {
                    let n0 = lambda[k];
                    let n = n0 + alpha * z[v];
                    if n <= 0.0 {
                        self.cand[k..k + 3].fill(0.0);
                    } else {
                        // Rotate the slip direction by the angle step (a second-order
                        // retraction: normalise u + φ u⊥).
                        let phi = alpha * z[v + 1] / (blk.mu * n0);
                        let (u0, u1) = (blk.u[0] - phi * blk.u[1], blk.u[1] + phi * blk.u[0]);
                        let f = blk.mu * n / hypot(u0, u1);
                        self.cand[k] = n;
                        self.cand[k + 1] = f * u0;
                        self.cand[k + 2] = f * u1;
                    }
                }
            }
        }
    }
}

/// In-place Cholesky `H = L Lᵀ` of the lower triangle of the n × n column-major `h`
/// (right-looking: the trailing columns are updated by contiguous axpys, ~2× faster than the
/// dot-product form at n = 48; two columns at a time, so each trailing column is read and
/// written once per pair — the same operations in the same order as one at a time), then
/// solves `h z = rhs` into `rhs`. `false` if `h` is not positive definite.
fn cholesky_solve(h: &mut [f64], rhs: &mut [f64], n: usize) -> bool {
    // Takes the square root of column j's pivot and scales the column below it.
    let finish = |h: &mut [f64], j: usize| -> bool {
        let d = h[j + j * n];
        if d.partial_cmp(&0.0) != Some(core::cmp::Ordering::Greater) {
            return false;
        }
        let d = sqrt(d);
        let inv = 1.0 / d;
        h[j + j * n] = d;
        for v in &mut h[j * n + j + 1..(j + 1) * n] {
            *v *= inv;
        }
        true
    };
    let mut j = 0;
    while j < n {
        if !finish(h, j) {
            return false;
        }
        if j + 1 == n {
            break;
        }
        // Column j + 1 by column j, then it is final too.
        let (done, rest) = h.split_at_mut((j + 1) * n);
        let f = done[j * n + j + 1];
        if f != 0.0 {
            let col = &mut rest[j + 1..n];
            for (c, l) in col.iter_mut().zip(&done[j * n + j + 1..(j + 1) * n]) {
                *c -= f * l;
            }
        }
        if !finish(h, j + 1) {
            return false;
        }
        // Every later column by columns j and j + 1 in one pass.
        let (done, rest) = h.split_at_mut((j + 2) * n);
        let (la, lb) = (&done[j * n..(j + 1) * n], &done[(j + 1) * n..(j + 2) * n]);
        for k in j + 2..n {
            let (fa, fb) = (la[k], lb[k]);
            let col = &mut rest[(k - j - 2) * n + k..(k - j - 1) * n];
            match (fa != 0.0, fb != 0.0) {
                (true, true) => {
                    for ((c, a), b) in col.iter_mut().zip(&la[k..n]).zip(&lb[k..n]) {
                        *c = (*c - fa * a) - fb * b;
                    }
                }
                (true, false) => {
                    for (c, a) in col.iter_mut().zip(&la[k..n]) {
                        *c -= fa * a;
                    }
                }
                (false, true) => {
                    for (c, b) in col.iter_mut().zip(&lb[k..n]) {
                        *c -= fb * b;
                    }
                }
                (false, false) => {}
            }
        }
        j += 2;
    }
    // L w = rhs, then Lᵀ z = w.
    for j in 0..n {
        let w = rhs[j] / h[j + j * n];
        rhs[j] = w;
        for i in j + 1..n {
            rhs[i] -= h[i + j * n] * w;
        }
    }
    for j in (0..n).rev() {
        let mut s = rhs[j];
        for i in j + 1..n {
            s -= h[i + j * n] * rhs[i];
        }
        rhs[j] = s / h[j + j * n];
    }
    true
}

impl ContactSolver for PgsSolver {
    fn name(&self) -> &'static str {
        "pgs"
    }

    fn solve(&mut self, p: &ContactProblem, lambda: &mut [f64]) -> Result<SolveStats, CoreError> {
        p.validate()?;
        self.solve_valid(p, lambda)
    }

    fn solve_trusted(
        &mut self,
        p: &ContactProblem,
        lambda: &mut [f64],
    ) -> Result<SolveStats, CoreError> {
        // Sizes and finiteness always (O(m)); symmetry, signs and the rest in debug builds.
        p.validate_sizes()?;
        #[cfg(debug_assertions)]
        p.validate()?;
        self.solve_valid(p, lambda)
    }
}

impl PgsSolver {
    /// The solve proper, on a problem that passed (at least) [`ContactProblem::validate_sizes`].
    fn solve_valid(
        &mut self,
        p: &ContactProblem,
        lambda: &mut [f64],
    ) -> Result<SolveStats, CoreError> {
        let m = p.dim();
        check_len("lambda", m, lambda.len())?;
        self.setup(p)?;
        let tol = self.settings.tolerance;

        // Warm start: non-finite → cold; project onto the cones; then the best multiple
        // α ≥ 0 of it (α λ stays feasible; f(αλ) ≤ f(0)).
        if lambda.iter().any(|l| !l.is_finite()) {
            lambda.fill(0.0);
        }
        for blk in &self.blocks {
            let k = blk.start;
            if blk.cone {
                let z = project_cone([lambda[k], lambda[k + 1], lambda[k + 2]], blk.mu);
                lambda[k..k + 3].copy_from_slice(&z);
            } else {
                lambda[k] = lambda[k].max(0.0);
            }
        }
        self.gradient(p, lambda);
        let (mut lhl, mut bl) = (0.0, 0.0);
        for i in 0..m {
            lhl += lambda[i] * (self.y[i] - p.b[i]);
            bl += lambda[i] * p.b[i];
        }
        if lhl > 0.0 {
            let alpha = (-bl / lhl).max(0.0);
            if alpha != 1.0 {
                for l in lambda.iter_mut() {
                    *l *= alpha;
                }
                self.gradient(p, lambda);
            }
        }

        // A cold start has no active set for Newton yet: plain sweeps first.
        let cold = lambda.iter().all(|&l| l == 0.0);
        let first_newton = if cold { COLD_SWEEPS + 1 } else { 1 };
        let mut residual = self.residual(p, lambda);
        let mut iterations = 0;
        let mut status = SolveStatus::MaxIterations;
        if residual <= tol {
            status = SolveStatus::Solved;
        }
        while status != SolveStatus::Solved && iterations < self.settings.max_iterations {
            iterations += 1;
            let every = self.settings.polish_every;
            if every > 0 && iterations >= first_newton && (iterations - first_newton) % every == 0 {
                for _ in 0..self.settings.newton_steps {
                    match self.newton(p, lambda, residual) {
                        Some(r) => residual = r,
                        None => break,
                    }
                    if residual <= tol {
                        break;
                    }
                }
                if residual <= tol && self.confirm(p, lambda, &mut residual) {
                    status = SolveStatus::Solved;
                    break;
                }
            }
            self.sweep(p, lambda);
            residual = self.residual(p, lambda);
            if !residual.is_finite() {
                lambda.fill(0.0);
                self.gradient(p, lambda);
                return Ok(SolveStats {
                    iterations,
                    residual: self.residual(p, lambda),
                    status: SolveStatus::NumericalError,
                });
            }
            if residual <= tol && self.confirm(p, lambda, &mut residual) {
                status = SolveStatus::Solved;
            }
        }
        if status == SolveStatus::MaxIterations {
            self.gradient(p, lambda);
            residual = self.residual(p, lambda);
        }
        Ok(SolveStats {
            iterations,
            residual,
            status,
        })
    }
}

impl PgsSolver {
    /// Recomputes `y` exactly (the running one drifts by rounding) and the residual; whether it
    /// is still within tolerance.
    fn confirm(&mut self, p: &ContactProblem, lambda: &[f64], residual: &mut f64) -> bool {
        self.gradient(p, lambda);
        *residual = self.residual(p, lambda);
        *residual <= self.settings.tolerance
    }
}

#[inline]
fn mul3(g: &[f64; 9], x: [f64; 3]) -> [f64; 3] {
    [
        g[0] * x[0] + g[1] * x[1] + g[2] * x[2],
        g[3] * x[0] + g[4] * x[1] + g[5] * x[2],
        g[6] * x[0] + g[7] * x[1] + g[8] * x[2],
    ]
}

/// Inverse of a symmetric positive definite 3×3 (row-major), `None` if it is not.
fn inverse3(g: &[f64; 9]) -> Option<[f64; 9]> {
    let c00 = g[4] * g[8] - g[5] * g[7];
    let c01 = g[5] * g[6] - g[3] * g[8];
    let c02 = g[3] * g[7] - g[4] * g[6];
    let det = g[0] * c00 + g[1] * c01 + g[2] * c02;
    let m2 = g[0] * g[4] - g[1] * g[3];
    // Sylvester's criterion.
    if !(g[0] > 0.0 && m2 > 0.0 && det > 0.0 && det.is_finite()) {
        return None;
    }
    let d = 1.0 / det;
    Some([
        c00 * d,
        (g[2] * g[7] - g[1] * g[8]) * d,
        (g[1] * g[5] - g[2] * g[4]) * d,
        c01 * d,
        (g[0] * g[8] - g[2] * g[6]) * d,
        (g[2] * g[3] - g[0] * g[5]) * d,
        c02 * d,
        (g[1] * g[6] - g[0] * g[7]) * d,
        (g[0] * g[4] - g[1] * g[3]) * d,
    ])
}

/// The rays of the cone boundary `w(θ) = (1, μ cos θ, μ sin θ)` and, along them,
/// `F(θ) = gᵀw / √(wᵀGw)`: on the ray, `min_ρ≥0 ½ρ²wᵀGw + ρ gᵀw = −F²/2` when `F < 0`, so
/// the best boundary point lies on the ray minimising `F`.
struct Rays {
    g: [f64; 3],
    mu: f64,
    // wᵀGw = c0 + c1 cos + c2 sin + c3 cos² + c4 cos sin + c5 sin².
    c: [f64; 6],
}

impl Rays {
    fn new(gm: &[f64; 9], g: [f64; 3], mu: f64) -> Self {
        let m2 = mu * mu;
        Rays {
            g,
            mu,
            c: [
                gm[0],
                2.0 * mu * gm[1],
                2.0 * mu * gm[2],
                m2 * gm[4],
                2.0 * m2 * gm[5],
                m2 * gm[8],
            ],
        }
    }

    /// `(F, F', F'', gᵀw, wᵀGw)` at θ.
    #[inline]
    fn eval(&self, th: f64) -> (f64, f64, f64, f64, f64) {
        let (s, c) = crate::math::sin_cos(th);
        let (g, mu, k) = (&self.g, self.mu, &self.c);
        let d = g[0] + mu * (g[1] * c + g[2] * s);
        let d1 = mu * (g[2] * c - g[1] * s);
        let d2 = g[0] - d;
        let (cc, ss, cs) = (c * c, s * s, c * s);
        let q = k[0] + k[1] * c + k[2] * s + k[3] * cc + k[4] * cs + k[5] * ss;
        let q1 = -k[1] * s + k[2] * c + 2.0 * (k[5] - k[3]) * cs + k[4] * (cc - ss);
        let q2 = -k[1] * c - k[2] * s + 2.0 * (k[5] - k[3]) * (cc - ss) - 4.0 * k[4] * cs;
        let iq = 1.0 / q;
        let sq = sqrt(iq);
        let f = d * sq;
        let f1 = (d1 - 0.5 * d * q1 * iq) * sq;
        let f2 = (d2 - d1 * q1 * iq - 0.5 * d * q2 * iq + 0.75 * d * q1 * q1 * iq * iq) * sq;
        (f, f1, f2, d, q)
    }

    /// Safeguarded Newton on F from θ₀: `(θ, F, converged)`.
    fn newton(&self, mut th: f64) -> (f64, f64, bool) {
        let (mut f, mut f1, mut f2, _, _) = self.eval(th);
        for _ in 0..40 {
            let mut step = if f2 > 0.0 {
                -f1 / f2
            } else {
                -0.25 * f1.signum()
            };
            step = step.clamp(-0.5, 0.5);
            if step.abs() < 1e-14 || f1 == 0.0 {
                return (th, f, true);
            }
            // Backtrack until F does not increase.
            let mut accepted = false;
            for _ in 0..30 {
                let (nf, nf1, nf2, _, _) = self.eval(th + step);
                if nf <= f + 1e-15 * f.abs() {
                    th += step;
                    f = nf;
                    f1 = nf1;
                    f2 = nf2;
                    accepted = true;
                    break;
                }
                step *= 0.5;
            }
            if !accepted || step.abs() < 1e-13 {
                return (th, f, true);
            }
        }
        (th, f, false)
    }

    /// The boundary point on the ray θ (ρ = −gᵀw / wᵀGw ≥ 0).
    fn point(&self, th: f64) -> [f64; 3] {
        let (_, _, _, d, q) = self.eval(th);
        let rho = (-d / q).max(0.0);
        let (s, c) = crate::math::sin_cos(th);
        [rho, rho * self.mu * c, rho * self.mu * s]
    }
}

/// The exact minimiser of `½ xᵀ G x + gᵀ x` over `{‖x_t‖ ≤ μ x_n}` (G 3×3 SPD, row-major,
/// `gi = G⁻¹`; `prev` the block's previous value, a hint for the boundary angle).
///
/// Interior (the unconstrained minimiser `−G⁻¹g` is in the cone), apex (`g` in the dual cone
/// `μ‖g_t‖ ≤ g_n`), or else on the boundary: there the solution is `ρ w(θ)` with θ minimising
/// the smooth periodic `F(θ)` of `Rays`. Newton from the hint; the result is accepted when
/// it satisfies the KKT conditions (the gradient `y = Gx + g` points into the cone at x, a
/// certificate of global optimality of this convex problem). Otherwise `F` is sampled at 48
/// angles and Newton runs from each sampled local minimum; the lowest `F` wins (the global
/// minimum over the boundary is the constrained optimum).
pub fn cone_block(g: &[f64; 9], gi: &[f64; 9], lin: [f64; 3], mu: f64, prev: [f64; 3]) -> [f64; 3] {
    if mu == 0.0 {
        return [(-lin[0] / g[0]).max(0.0), 0.0, 0.0];
    }
    let x = mul3(gi, lin);
    let x = [-x[0], -x[1], -x[2]];
    if hypot(x[1], x[2]) <= mu * x[0] {
        return x;
    }
    if mu * hypot(lin[1], lin[2]) <= lin[0] {
        return [0.0; 3];
    }
    let rays = Rays::new(g, lin, mu);
    let th0 = if prev[1] != 0.0 || prev[2] != 0.0 {
        crate::math::atan2(prev[2], prev[1])
    } else if x[1] != 0.0 || x[2] != 0.0 {
        crate::math::atan2(x[2], x[1])
    } else {
        crate::math::atan2(-lin[2], -lin[1])
    };
    let (th, f, ok) = rays.newton(th0);
    if ok && f < 0.0 {
        let p = rays.point(th);
        let y = mul3(g, p);
        let y = [y[0] + lin[0], y[1] + lin[1], y[2] + lin[2]];
        let (s, c) = crate::math::sin_cos(th);
        let beta = mu * y[0] - (c * y[1] + s * y[2]);
        let ynorm = sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
        if beta >= -1e-9 * ynorm {
            return p;
        }
    }
    // Global search.
    const N: usize = 48;
    let mut fs = [0.0; N];
    for (i, fi) in fs.iter_mut().enumerate() {
        *fi = rays.eval(i as f64 * (core::f64::consts::TAU / N as f64)).0;
    }
    let mut best = (th0, f64::INFINITY);
    for i in 0..N {
        let (fp, fn_) = (fs[(i + N - 1) % N], fs[(i + 1) % N]);
        if fs[i] <= fp && fs[i] <= fn_ {
            let (t, fv, _) = rays.newton(i as f64 * (core::f64::consts::TAU / N as f64));
            if fv < best.1 {
                best = (t, fv);
            }
        }
    }
    if best.1 < 0.0 {
        rays.point(best.0)
    } else {
        [0.0; 3]
    }
}

#[cfg(test)]
mod tests {
    use super::cholesky_solve;
    use nalgebra::{DMatrix, DVector};

    /// A reproducible SPD matrix `B Bᵀ + n I` with some exact zeros (the skipped updates).
    fn spd(n: usize, seed: u64) -> DMatrix<f64> {
        let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let x = (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            if x.abs() < 0.1 {
                0.0
            } else {
                x
            }
        };
        let b = DMatrix::from_fn(n, n, |_, _| next());
        &b * b.transpose() + DMatrix::identity(n, n) * n as f64 * 0.1
    }

    #[test]
    fn cholesky_solve_matches_nalgebra_for_odd_and_even_sizes() {
        for n in 1..=27 {
            let h = spd(n, n as u64);
            let rhs = DVector::from_fn(n, |i, _| (i as f64 * 0.7).sin());
            let want = h.clone().cholesky().expect("SPD").solve(&rhs);
            let mut hv: Vec<f64> = h.as_slice().to_vec();
            let mut z: Vec<f64> = rhs.as_slice().to_vec();
            assert!(cholesky_solve(&mut hv, &mut z, n), "n = {n}");
            for i in 0..n {
                let tol = 1e-10 * (1.0 + want[i].abs());
                assert!(
                    (z[i] - want[i]).abs() < tol,
                    "n = {n}, z[{i}] {} vs {}",
                    z[i],
                    want[i]
                );
            }
        }
    }

    #[test]
    fn cholesky_solve_refuses_an_indefinite_matrix_at_either_column_of_a_pair() {
        for (n, bad) in [(4, 0), (4, 1), (5, 3), (5, 4)] {
            let mut h = spd(n, 3);
            h[(bad, bad)] = -1.0;
            let mut hv: Vec<f64> = h.as_slice().to_vec();
            let mut z = vec![1.0; n];
            assert!(
                !cholesky_solve(&mut hv, &mut z, n),
                "n = {n}, bad pivot {bad}"
            );
        }
    }
}
