//! The fast solver against clarabel on contact problems recorded from real simulation steps:
//! the Co-jump stack settling, the jumper dropped onto the board, a box tumbling onto the
//! ground. Needs the `clarabel` feature (on in the workspace's default build).
#![cfg(feature = "clarabel")]

use cojump_core::actuator::PdController;
use cojump_core::backend::PhysicsBackend;
use cojump_core::contact::clarabel::ClarabelSolver;
use cojump_core::contact::solver::{
    cone_violation, objective, ContactProblem, ContactSolver, PgsSolver,
};
use cojump_core::scenes::hold_gains;
use cojump_native::NativeBackend;
use cojump_testkit::robots::stack;
use nalgebra::DMatrix;

struct Recorded {
    a: DMatrix<f64>,
    r: Vec<f64>,
    b: Vec<f64>,
    rows: Vec<cojump_core::contact::RowKind>,
    step: usize,
}

fn record(launcher: &str, jumper: &str, drop: f64, steps: usize, every: usize) -> Vec<Recorded> {
    let scene = stack(launcher, jumper, drop);
    let mut sim = NativeBackend::new(&scene).unwrap();
    let names = [launcher, jumper];
    let pds: Vec<PdController> = (0..2)
        .map(|r| {
            let (kp, kd) = hold_gains(names[r]);
            PdController::new(sim.model(r), kp, kd, &sim.q(r)[7..]).unwrap()
        })
        .collect();
    let mut tau = vec![0.0; 12];
    let mut out = Vec::new();
    for i in 0..steps {
        for (r, pd) in pds.iter().enumerate() {
            pd.torques(sim.q(r), sim.v(r), &mut tau);
            sim.set_joint_torques(r, &tau).unwrap();
        }
        sim.step(0.005).unwrap();
        let p = sim.last_contact_problem();
        if i % every == 0 && !p.rows.is_empty() {
            out.push(Recorded {
                a: p.a.clone(),
                r: p.r.to_vec(),
                b: p.b.to_vec(),
                rows: p.rows.to_vec(),
                step: i,
            });
        }
    }
    out
}

#[test]
fn fast_solver_agrees_with_clarabel_on_recorded_steps() {
    let mut problems = record("aliengo", "go1", 0.2, 300, 7);
    problems.extend(record("js01", "go2", 0.0, 200, 9));
    assert!(problems.len() > 40, "recorded {}", problems.len());
    let mut fast = PgsSolver::new(64);
    let mut reference = ClarabelSolver::new();
    let mut worst = 0.0f64;
    for rec in &problems {
        let p = ContactProblem {
            a: &rec.a,
            r: &rec.r,
            b: &rec.b,
            rows: &rec.rows,
        };
        let m = rec.b.len();
        let mut lf = vec![0.0; m];
        let mut lc = vec![0.0; m];
        fast.solve(&p, &mut lf).unwrap();
        reference.solve(&p, &mut lc).unwrap();
        let (of, oc) = (objective(&p, &lf), objective(&p, &lc));
        let v = cone_violation(&p, &lf);
        assert!(
            v <= 1e-9,
            "step {}: fast solution leaves the cones by {v:e}",
            rec.step
        );
        let rel = (of - oc) / oc.abs().max(1e-12);
        worst = worst.max(rel);
        // clarabel is accurate to ~1e-8 absolute, so near-zero objectives get that floor.
        assert!(
            rel <= 1e-4 || (of - oc) <= 1e-9,
            "step {} ({} rows): fast objective {of:e} vs clarabel {oc:e} (rel {rel:e})",
            rec.step,
            m
        );
    }
    eprintln!(
        "{} recorded problems, worst relative objective excess {worst:e}",
        problems.len()
    );
}
