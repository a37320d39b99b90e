//! Contact solvers: the fast block Gauss–Seidel against closed forms, hand-built quadruped
//! problems and (feature `clarabel`) the interior-point reference on random well-posed problems.
//!
//! `cargo test -p cojump-core --features clarabel --test contact_solver`

use cojump_core::contact::solver::{
    cone_violation, kkt_residual, objective, ContactProblem, ContactSolver, PgsSettings, PgsSolver,
    SolveStatus,
};
use cojump_core::contact::RowKind;
use cojump_core::CoreError;
use cojump_testkit::contact::{random_problem, random_problem_r, skew, Owned, Rng};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use proptest::prelude::*;

fn pgs() -> PgsSolver {
    PgsSolver::new(64)
}

/// Checks the fast solver's output: Solved, in the cones, residual below its tolerance.
fn check_fast(p: &ContactProblem, lambda: &[f64], solver: &PgsSolver) -> f64 {
    let mut s = solver.clone();
    let mut l = lambda.to_vec();
    let stats = s.solve(p, &mut l).expect("valid problem");
    assert_eq!(stats.status, SolveStatus::Solved, "{stats:?}");
    assert!(
        cone_violation(p, &l) <= 1e-9,
        "violation {}",
        cone_violation(p, &l)
    );
    let res = kkt_residual(p, &l);
    assert!(res <= solver.settings.tolerance, "residual {res}");
    objective(p, &l)
}

proptest! {
    // 400 cases unless PROPTEST_CASES says otherwise (`with_cases` alone would override it).
    #![proptest_config(ProptestConfig::with_cases(
        std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(400)
    ))]

    /// Random well-posed problems: the fast solution is feasible, optimal by its KKT residual,
    /// and (with clarabel) matches the reference objective.
    #[test]
    fn fast_solver_matches_reference(
        seed in any::<u64>(),
        k in 1usize..=20,
        nu in 0usize..=3,
        log_eps in -4.0f64..-2.0,
        tiny_floor in any::<bool>(),
        compressive in proptest::bool::weighted(0.7),
        warm in any::<bool>(),
    ) {
        let floor = if tiny_floor { 1e-10 } else { 1e-8 };
        let owned = random_problem_r(seed, k, nu, 10f64.powf(log_eps), floor, compressive);
        let p = owned.problem();
        let m = p.dim();
        let mut solver = pgs();
        let mut lambda = vec![0.0; m];
        if warm {
            // Warm start: the solution of a perturbed problem.
            let mut other = owned.clone();
            for bi in other.b.iter_mut() {
                *bi *= 1.05;
            }
            solver.solve(&other.problem(), &mut lambda).unwrap();
        }
        let stats = solver.solve(&p, &mut lambda).unwrap();
        prop_assert_eq!(stats.status, SolveStatus::Solved, "{:?}", stats);
        prop_assert!(cone_violation(&p, &lambda) <= 1e-9);
        let res = kkt_residual(&p, &lambda);
        prop_assert!(res <= solver.settings.tolerance, "residual {}", res);
        prop_assert!((res - stats.residual).abs() <= 1e-12, "{} vs {}", res, stats.residual);
        let f = objective(&p, &lambda);
        prop_assert!(f <= 1e-15, "objective {} above f(0) = 0", f);
        #[cfg(feature = "clarabel")]
        {
            use cojump_core::contact::clarabel::ClarabelSolver;
            let mut reference = ClarabelSolver::new();
            let mut lr = vec![0.0; m];
            let rs = reference.solve(&p, &mut lr).unwrap();
            // The reference itself occasionally fails (clarabel hits its 100-iteration cap on
            // ~1 in 20000 of these problems); the fast solution's KKT residual, checked above,
            // is then the criterion.
            if rs.status == SolveStatus::Solved {
                let fr = objective(&p, &lr);
                // The fast solution is feasible (checked above), so a lower objective than
                // clarabel's is clarabel's inaccuracy (it stops at an interior point; on
                // separating problems its objective is typically +1e-9..1e-8 above the exact
                // 0). It must not be worse than clarabel by more than 1e-4 relative (or 1e-9
                // absolute). clarabel itself is accurate to ~1e-8 of the objective scale
                // ½ Σ bᵢ²/Hᵢᵢ (it may sit slightly outside the cones, below the true optimum).
                let scale: f64 = (0..m)
                    .map(|i| 0.5 * owned.b[i].powi(2) / (owned.a[(i, i)] + owned.r[i]))
                    .sum();
                prop_assert!(
                    f - fr <= 1e-4 * fr.abs() + 1e-9 + 1e-7 * scale,
                    "objective {} vs clarabel {} (scale {})", f, fr, scale
                );
                if fr - f > 1e-4 * fr.abs() + 1e-9 {
                    // The other way, clarabel's point must be the worse one by a margin its
                    // own tolerance explains (its tol_gap_abs is 1e-8).
                    prop_assert!(fr - f <= 1e-7 + 1e-6 * scale, "objective {} vs clarabel {}", f, fr);
                }
            }
        }
    }
}

#[test]
fn separating_contacts_get_no_impulse() {
    for seed in 0..20 {
        let mut owned = random_problem(seed, 8, 2, 1e-3, true);
        // Every row separating strongly: b far inside the dual cone (b_n ≥ μ‖b_t‖).
        let mut kk = 0;
        for kind in owned.rows.clone() {
            match kind {
                RowKind::Cone { mu } => {
                    owned.b[kk] = 1.0 + 2.0 * mu * (owned.b[kk + 1].hypot(owned.b[kk + 2]));
                    kk += 3;
                }
                RowKind::Unilateral => {
                    owned.b[kk] = 0.5;
                    kk += 1;
                }
            }
        }
        // Make A diagonal-dominant-free of coupling effects: with A PSD and b in the interior
        // of the dual cones λ = 0 is optimal only if b ∈ K* (it is, block by block).
        let p = owned.problem();
        let mut lambda = vec![0.3; p.dim()];
        let stats = pgs().solve(&p, &mut lambda).unwrap();
        assert_eq!(stats.status, SolveStatus::Solved);
        assert!(lambda.iter().all(|&l| l == 0.0), "{lambda:?}");
    }
}

#[test]
fn single_frictionless_contact_closed_form() {
    for (a_nn, r_n, b_n) in [
        (2.0f64, 1e-3, -0.5),
        (0.3, 1e-6, -2.0),
        (5.0, 1e-2, 0.7),
        (1.0, 1e-4, 0.0),
    ] {
        let expect = (-b_n / (a_nn + r_n)).max(0.0);
        // As a unilateral row.
        let a = DMatrix::from_element(1, 1, a_nn);
        let p = ContactProblem {
            a: &a,
            r: &[r_n],
            b: &[b_n],
            rows: &[RowKind::Unilateral],
        };
        let mut l = vec![0.0];
        pgs().solve(&p, &mut l).unwrap();
        assert!(
            (l[0] - expect).abs() <= 1e-12 * expect.max(1.0),
            "{} vs {expect}",
            l[0]
        );
        // As a μ = 0 cone with coupled tangential rows.
        let a3 = DMatrix::from_row_slice(3, 3, &[a_nn, 0.3, -0.2, 0.3, 1.0, 0.1, -0.2, 0.1, 1.5]);
        let r3 = [r_n, 1e-3, 1e-3];
        let b3 = [b_n, 0.4, -0.3];
        let p = ContactProblem {
            a: &a3,
            r: &r3,
            b: &b3,
            rows: &[RowKind::Cone { mu: 0.0 }],
        };
        let mut l = vec![0.0; 3];
        pgs().solve(&p, &mut l).unwrap();
        assert!(
            (l[0] - expect).abs() <= 1e-12 * expect.max(1.0),
            "{} vs {expect}",
            l[0]
        );
        assert_eq!((l[1], l[2]), (0.0, 0.0));
    }
}

/// One contact with an isotropic decoupled Delassus block: sticking gives the unconstrained
/// solution, sliding gives `λ_t = −μ λ_n b̂_t` with
/// `λ_n = −(b_n − μ‖b_t‖)/(g_n + μ² g_t)`.
#[test]
fn one_contact_sticking_and_sliding() {
    let (an, at, r) = (2.0, 3.0, 1e-3);
    let a = DMatrix::from_diagonal(&DVector::from_vec(vec![an, at, at]));
    let rv = [r, r, r];
    let (gn, gt) = (an + r, at + r);
    let mu = 0.6;
    let rows = [RowKind::Cone { mu }];
    let problem = |b: &'static [f64]| ContactProblem {
        a: &a,
        r: &rv,
        b,
        rows: &rows,
    };
    let solve = |p: &ContactProblem| {
        let mut l = vec![0.0; 3];
        pgs().solve(p, &mut l).unwrap();
        l
    };
    // Sticking: small tangential velocity.
    let l = solve(&problem(&[-1.0, 0.3, -0.2]));
    let expect = [1.0 / gn, -0.3 / gt, 0.2 / gt];
    assert!(expect[1].hypot(expect[2]) < mu * expect[0]);
    for i in 0..3 {
        assert!((l[i] - expect[i]).abs() < 1e-12, "{l:?} vs {expect:?}");
    }
    // Sliding: large tangential velocity.
    let b: &[f64] = &[-1.0, 3.0, -4.0];
    let p = problem(b);
    let l = solve(&p);
    let bt = 5.0;
    let n = -(b[0] - mu * bt) / (gn + mu * mu * gt);
    let expect = [n, -mu * n * 3.0 / bt, mu * n * 4.0 / bt];
    for i in 0..3 {
        assert!((l[i] - expect[i]).abs() < 1e-12, "{l:?} vs {expect:?}");
    }
    check_fast(&p, &l, &pgs());
}

/// Coupled (anisotropic) single-contact blocks, the exact block solve against a brute-force
/// minimisation over the cone boundary.
#[test]
fn exact_block_solve_against_brute_force() {
    let mut rng = Rng::new(7);
    for _ in 0..300 {
        let l = Matrix3::from_fn(|_, _| rng.sym());
        let g = l * l.transpose() + Matrix3::identity() * 0.05;
        let mu = rng.range(0.05, 1.5);
        let lin = Vector3::new(rng.sym(), 3.0 * rng.sym(), 3.0 * rng.sym());
        let a = DMatrix::from_fn(3, 3, |i, j| g[(i, j)] - if i == j { 1e-9 } else { 0.0 });
        let rows = [RowKind::Cone { mu }];
        let p = ContactProblem {
            a: &a,
            r: &[1e-9; 3],
            b: lin.as_slice(),
            rows: &rows,
        };
        let mut x = vec![0.0; 3];
        pgs().solve(&p, &mut x).unwrap();
        let f = objective(&p, &x);
        // Brute force: boundary rays on a fine grid, and the interior optimum if feasible.
        let mut best: f64 = 0.0;
        let xu = -(g.cholesky().unwrap().solve(&lin));
        if xu.y.hypot(xu.z) <= mu * xu.x {
            best = best.min(0.5 * xu.dot(&(g * xu)) + lin.dot(&xu));
        }
        for i in 0..20000 {
            let th = i as f64 * std::f64::consts::TAU / 20000.0;
            let w = Vector3::new(1.0, mu * th.cos(), mu * th.sin());
            let d = lin.dot(&w);
            if d < 0.0 {
                best = best.min(-d * d / (2.0 * w.dot(&(g * w))));
            }
        }
        assert!(
            f <= best + 1e-9 * best.abs().max(1e-12),
            "{f} vs brute force {best}"
        );
        assert!(cone_violation(&p, &x) <= 1e-12);
    }
}

/// A 12 kg quadruped (rigid legs: the base's 6 dofs, four point feet of 0.05 kg at
/// (±0.19, ±0.1, −0.3) from the base), standing: `v_free = g·dt` downward, contact frames
/// (n = +z, t1 = x, t2 = y), μ = 0.8, r = 1e-4·diag(A) + 1e-8. Returns the problem, `M`, `J`.
fn quadruped(slide: Option<(usize, f64)>) -> (Owned, DMatrix<f64>, DMatrix<f64>) {
    let dt = 0.005;
    let g = 9.81;
    let feet = [
        Vector3::new(0.19, 0.1, -0.3),
        Vector3::new(0.19, -0.1, -0.3),
        Vector3::new(-0.19, 0.1, -0.3),
        Vector3::new(-0.19, -0.1, -0.3),
    ];
    let mut m = DMatrix::<f64>::zeros(6, 6);
    let inertia = Matrix3::from_diagonal(&Vector3::new(0.15, 0.35, 0.4));
    m.view_mut((0, 0), (3, 3))
        .copy_from(&(Matrix3::identity() * 11.8));
    m.view_mut((3, 3), (3, 3)).copy_from(&inertia);
    let mut j = DMatrix::<f64>::zeros(12, 6);
    for (i, p) in feet.iter().enumerate() {
        let mut jf = DMatrix::<f64>::zeros(3, 6);
        jf.view_mut((0, 0), (3, 3)).copy_from(&Matrix3::identity());
        jf.view_mut((0, 3), (3, 3)).copy_from(&(-skew(*p)));
        m += jf.transpose() * &jf * 0.05;
        // Contact rows (n = z, t1 = x, t2 = y).
        for (row, axis) in [2usize, 0, 1].iter().enumerate() {
            for c in 0..6 {
                j[(3 * i + row, c)] = jf[(*axis, c)];
            }
        }
    }
    let mut v = DVector::<f64>::zeros(6);
    v[2] = -g * dt;
    let a = &j * m.clone().cholesky().unwrap().solve(&j.transpose());
    let a = (&a + a.transpose()) * 0.5;
    let r: Vec<f64> = (0..12).map(|i| 1e-4 * a[(i, i)] + 1e-8).collect();
    let mut b: Vec<f64> = (&j * &v).iter().copied().collect();
    if let Some((foot, speed)) = slide {
        b[3 * foot + 2] += speed;
    }
    let rows = vec![RowKind::Cone { mu: 0.8 }; 4];
    (Owned { a, r, b, rows }, m, j)
}

fn normal_sum(lambda: &[f64], contacts: std::ops::Range<usize>) -> f64 {
    contacts.map(|c| lambda[3 * c]).sum()
}

#[test]
fn quadruped_standing() {
    let (owned, _, _) = quadruped(None);
    let p = owned.problem();
    let mut l = vec![0.0; 12];
    let stats = pgs().solve(&p, &mut l).unwrap();
    assert_eq!(stats.status, SolveStatus::Solved);
    let weight = 12.0 * 9.81 * 0.005;
    let total = normal_sum(&l, 0..4);
    assert!(
        (total - weight).abs() <= 0.01 * weight,
        "{total} vs {weight}"
    );
    // Symmetric stance: equal normals, no friction.
    for c in 0..4 {
        assert!((l[3 * c] - weight / 4.0).abs() <= 0.01 * weight / 4.0);
        assert!(l[3 * c + 1].hypot(l[3 * c + 2]) <= 1e-6 * weight);
    }
    check_fast(&p, &l, &pgs());
    compare_reference(&owned);
}

/// The same, foot 0 slipping sideways (+y) at 0.5 m/s. Friction on it opposes the slip and
/// saturates its cone. The vertical impulses are *not* m g dt here: in this convex (Anitescu)
/// contact model a sliding contact ends with the normal velocity `y_n = μ ‖y_t‖` (the cone
/// complementarity `λ ⟂ y ∈ K*` on the boundary), so the foot is pushed up at μ · slip and the
/// base gains upward momentum; the test checks that exact identity and the momentum balance
/// `Σ λ_n = m (v⁺_z − v_free,z)` instead.
#[test]
fn quadruped_one_foot_sliding() {
    let (owned, m, j) = quadruped(Some((0, 0.5)));
    let p = owned.problem();
    let mut l = vec![0.0; 12];
    let stats = pgs().solve(&p, &mut l).unwrap();
    assert_eq!(stats.status, SolveStatus::Solved);
    let (n, t1, t2) = (l[0], l[1], l[2]);
    assert!(t2 < 0.0, "friction must oppose the +y slip: {l:?}");
    assert!((t1.hypot(t2) - 0.8 * n).abs() <= 1e-6 * n, "{l:?}");
    // Post-impulse contact velocity y = H λ + b: still slipping +y, friction against it,
    // lifting at μ‖y_t‖.
    let y = &owned.a * DVector::from_column_slice(&l)
        + DVector::from_column_slice(&owned.b)
        + DVector::from_iterator(12, owned.r.iter().zip(&l).map(|(r, l)| r * l));
    assert!(y[2] > 0.0 && y[2] * t2 < 0.0);
    // Maximal dissipation: λ_t anti-parallel to the post-impulse slip.
    let cos = (t1 * y[1] + t2 * y[2]) / (t1.hypot(t2) * y[1].hypot(y[2]));
    assert!(cos < -1.0 + 1e-9, "{cos}");
    assert!(
        (y[0] - 0.8 * y[1].hypot(y[2])).abs() <= 1e-6 * y[2],
        "{y:?}"
    );
    // Momentum balance of the vertical impulses (the normals are vertical here).
    let dv = m
        .clone()
        .cholesky()
        .unwrap()
        .solve(&(j.transpose() * DVector::from_column_slice(&l)));
    let total = normal_sum(&l, 0..4);
    assert!(
        (total - 12.0 * dv[2]).abs() <= 1e-9 * total,
        "{total} vs {}",
        12.0 * dv[2]
    );
    // The three other feet keep sticking or separate.
    check_fast(&p, &l, &pgs());
    compare_reference(&owned);
}

/// Two quadrupeds: the jumper (12 kg) standing on a board on the launcher's back, the launcher
/// (12 kg + board 1 kg) on the ground; 8 contacts over 12 coupled dofs.
#[test]
fn two_quadrupeds_stacked() {
    let (dt, g) = (0.005, 9.81);
    let feet = [
        Vector3::new(0.19, 0.1, -0.3),
        Vector3::new(0.19, -0.1, -0.3),
        Vector3::new(-0.19, 0.1, -0.3),
        Vector3::new(-0.19, -0.1, -0.3),
    ];
    let inertia = Matrix3::from_diagonal(&Vector3::new(0.15, 0.35, 0.4));
    let mut m = DMatrix::<f64>::zeros(12, 12);
    let masses = [13.0, 12.0];
    for (k, mass) in masses.iter().enumerate() {
        m.view_mut((6 * k, 6 * k), (3, 3))
            .copy_from(&(Matrix3::identity() * *mass));
        m.view_mut((6 * k + 3, 6 * k + 3), (3, 3))
            .copy_from(&inertia);
    }
    let point = |p: Vector3<f64>| {
        let mut jf = DMatrix::<f64>::zeros(3, 6);
        jf.view_mut((0, 0), (3, 3)).copy_from(&Matrix3::identity());
        jf.view_mut((0, 3), (3, 3)).copy_from(&(-skew(p)));
        // Rows (n = z, t1 = x, t2 = y).
        let mut out = DMatrix::<f64>::zeros(3, 6);
        for (row, axis) in [2usize, 0, 1].iter().enumerate() {
            out.set_row(row, &jf.row(*axis));
        }
        out
    };
    let mut j = DMatrix::<f64>::zeros(24, 12);
    for (i, p) in feet.iter().enumerate() {
        // Launcher foot on the ground.
        j.view_mut((3 * i, 0), (3, 6)).copy_from(&point(*p));
        // Jumper foot on the board (board frame = launcher base + 0.08 m up, jumper base
        // 0.38 m above it): relative velocity jumper − launcher.
        let on_board = Vector3::new(p.x, p.y, 0.08);
        j.view_mut((12 + 3 * i, 6), (3, 6)).copy_from(&point(*p));
        j.view_mut((12 + 3 * i, 0), (3, 6))
            .copy_from(&(-point(on_board)));
    }
    let mut v = DVector::<f64>::zeros(12);
    v[2] = -g * dt;
    v[8] = -g * dt;
    let a = &j * m.clone().cholesky().unwrap().solve(&j.transpose());
    let a = (&a + a.transpose()) * 0.5;
    let r: Vec<f64> = (0..24).map(|i| 1e-4 * a[(i, i)] + 1e-8).collect();
    let b: Vec<f64> = (&j * &v).iter().copied().collect();
    let owned = Owned {
        a,
        r,
        b,
        rows: vec![RowKind::Cone { mu: 0.8 }; 8],
    };
    let p = owned.problem();
    let mut l = vec![0.0; 24];
    let stats = pgs().solve(&p, &mut l).unwrap();
    assert_eq!(stats.status, SolveStatus::Solved, "{stats:?}");
    let ground = normal_sum(&l, 0..4);
    let board = normal_sum(&l, 4..8);
    let (wg, wb) = (25.0 * g * dt, 12.0 * g * dt);
    assert!((ground - wg).abs() <= 0.01 * wg, "{ground} vs {wg}");
    assert!((board - wb).abs() <= 0.01 * wb, "{board} vs {wb}");
    check_fast(&p, &l, &pgs());
    compare_reference(&owned);
}

#[cfg(feature = "clarabel")]
fn compare_reference(owned: &Owned) {
    use cojump_core::contact::clarabel::ClarabelSolver;
    let p = owned.problem();
    let mut lf = vec![0.0; p.dim()];
    pgs().solve(&p, &mut lf).unwrap();
    let mut lr = vec![0.0; p.dim()];
    let stats = ClarabelSolver::new().solve(&p, &mut lr).unwrap();
    assert_eq!(stats.status, SolveStatus::Solved);
    let (f, fr) = (objective(&p, &lf), objective(&p, &lr));
    assert!((f - fr).abs() <= 1e-6 * fr.abs(), "{f} vs {fr}");
}

#[cfg(not(feature = "clarabel"))]
fn compare_reference(_: &Owned) {}

#[test]
fn warm_start_from_solution_needs_no_sweep() {
    let owned = random_problem(3, 8, 2, 1e-3, true);
    let p = owned.problem();
    let mut l = vec![0.0; p.dim()];
    let mut s = pgs();
    s.solve(&p, &mut l).unwrap();
    let again = s.solve(&p, &mut l).unwrap();
    assert_eq!(again.status, SolveStatus::Solved);
    assert!(again.iterations <= 1, "{again:?}");
}

#[test]
fn invalid_problems_are_refused() {
    let owned = random_problem(1, 2, 1, 1e-3, true);
    let mut l = vec![0.0; owned.b.len()];
    let mut s = pgs();
    // Sizes.
    let mut bad = owned.clone();
    bad.b.pop();
    assert!(matches!(
        s.solve(&bad.problem(), &mut l),
        Err(CoreError::DimensionMismatch { .. })
    ));
    let mut short = vec![0.0; 3];
    assert!(matches!(
        s.solve(&owned.problem(), &mut short),
        Err(CoreError::DimensionMismatch { .. })
    ));
    let mut bad = owned.clone();
    bad.rows.push(RowKind::Unilateral);
    assert!(matches!(
        s.solve(&bad.problem(), &mut l),
        Err(CoreError::DimensionMismatch { .. })
    ));
    // Finiteness.
    let mut bad = owned.clone();
    bad.b[2] = f64::NAN;
    assert!(matches!(
        s.solve(&bad.problem(), &mut l),
        Err(CoreError::NonFinite { index: 2, .. })
    ));
    let mut bad = owned.clone();
    bad.a[(1, 1)] = f64::INFINITY;
    assert!(matches!(
        s.solve(&bad.problem(), &mut l),
        Err(CoreError::NonFinite { .. })
    ));
    // μ < 0, r ≤ 0, asymmetric A.
    let mut bad = owned.clone();
    bad.rows[0] = RowKind::Cone { mu: -0.1 };
    assert!(matches!(
        s.solve(&bad.problem(), &mut l),
        Err(CoreError::InvalidModel { .. })
    ));
    let mut bad = owned.clone();
    bad.r[4] = 0.0;
    assert!(matches!(
        s.solve(&bad.problem(), &mut l),
        Err(CoreError::InvalidModel { .. })
    ));
    let mut bad = owned.clone();
    bad.a[(0, 1)] += 1.0;
    assert!(matches!(
        s.solve(&bad.problem(), &mut l),
        Err(CoreError::InvalidModel { .. })
    ));
    // A NaN warm start is a cold start.
    let mut l = vec![f64::NAN; owned.b.len()];
    let stats = s.solve(&owned.problem(), &mut l).unwrap();
    assert_eq!(stats.status, SolveStatus::Solved);
    assert!(l.iter().all(|v| v.is_finite()));
}

#[test]
fn empty_problem() {
    let a = DMatrix::<f64>::zeros(0, 0);
    let p = ContactProblem {
        a: &a,
        r: &[],
        b: &[],
        rows: &[],
    };
    let stats = pgs().solve(&p, &mut []).unwrap();
    assert_eq!(stats.status, SolveStatus::Solved);
}

/// Over-relaxation keeps convergence to the same optimum.
#[test]
fn over_relaxation_converges() {
    for omega in [0.8, 1.2, 1.5] {
        let owned = random_problem(11, 12, 2, 1e-3, true);
        let p = owned.problem();
        let mut s = PgsSolver::with_settings(
            64,
            PgsSettings {
                omega,
                ..PgsSettings::default()
            },
        );
        let mut l = vec![0.0; p.dim()];
        let stats = s.solve(&p, &mut l).unwrap();
        assert_eq!(stats.status, SolveStatus::Solved, "ω = {omega}: {stats:?}");
        assert!(cone_violation(&p, &l) <= 1e-9);
    }
}

/// Deterministic sweep over many generated problems (all sizes 1–20, both regularisations,
/// compressive and separating, cold and warm): every solve converges; prints the worst
/// iteration count. `STRESS_CASES` (default 300) problems.
#[test]
fn stress_many_problems_converge() {
    let cases: u64 = std::env::var("STRESS_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(300);
    let mut rng = Rng::new(99);
    let mut worst = (0usize, 0u64);
    let mut failures = Vec::new();
    for case in 0..cases {
        let k = 1 + (rng.uniform() * 20.0) as usize;
        let nu = (rng.uniform() * 4.0) as usize;
        let eps = 10f64.powf(rng.range(-4.0, -2.0));
        let floor = if rng.uniform() < 0.5 { 1e-10 } else { 1e-8 };
        let compressive = rng.uniform() < 0.7;
        let warm = rng.uniform() < 0.5;
        let owned = random_problem_r(case, k, nu, eps, floor, compressive);
        let p = owned.problem();
        let mut solver = pgs();
        let mut lambda = vec![0.0; p.dim()];
        if warm {
            let mut other = owned.clone();
            for bi in other.b.iter_mut() {
                *bi *= 1.05;
            }
            solver.solve(&other.problem(), &mut lambda).unwrap();
        }
        let stats = solver.solve(&p, &mut lambda).unwrap();
        if stats.iterations > worst.0 {
            worst = (stats.iterations, case);
        }
        if stats.status != SolveStatus::Solved || cone_violation(&p, &lambda) > 1e-9 {
            failures.push((case, k, nu, eps, floor, compressive, warm, stats));
        }
    }
    eprintln!("worst iterations {} (case {})", worst.0, worst.1);
    assert!(
        failures.is_empty(),
        "{} failures: {failures:?}",
        failures.len()
    );
}

/// A case that once stalled (k = 20, cold, r = 1e-4·diag + 1e-8).
#[test]
fn regression_k20_cold() {
    let owned = random_problem_r(
        9432647943692982677,
        20,
        1,
        10f64.powf(-3.986713253448375),
        1e-8,
        true,
    );
    let p = owned.problem();
    let mut lambda = vec![0.0; p.dim()];
    let stats = pgs().solve(&p, &mut lambda).unwrap();
    assert_eq!(stats.status, SolveStatus::Solved, "{stats:?}");
}
