//! `cargo bench -p cojump-core`: per-call time of the rigid-body algorithms on Go1 and Aliengo.
//!
//! Prints a table (or JSON with `-- --json`): median over repetitions of the mean time per
//! call over a set of random states. Pin the process (`taskset -c 0`) on a noisy machine.

use std::hint::black_box;
use std::time::Instant;

use cojump_core::aba::aba;
use cojump_core::crba::{crba, factorize_mass_matrix};
use cojump_core::jacobian::frame_jacobian;
use cojump_core::kinematics::{forward_kinematics, forward_kinematics_velocity};
use cojump_core::rnea::rnea;
use cojump_core::{Data, Model};
use cojump_testkit::rng::Rng;
use nalgebra::Matrix6xX;

const STATES: usize = 256;
const REPETITIONS: usize = 7;

struct State {
    q: Vec<f64>,
    v: Vec<f64>,
    tau: Vec<f64>,
}

fn states(model: &Model, rng: &mut Rng) -> Vec<State> {
    (0..STATES)
        .map(|_| {
            let mut q = model.neutral();
            rng.base_pose(&mut q);
            for j in model.joints.iter().skip(2) {
                let (lo, hi) = (j.limits.lower.max(-3.0), j.limits.upper.min(3.0));
                q[j.idx_q] = lo + (hi - lo) * rng.uniform();
            }
            let v = (0..model.nv).map(|_| 2.0 * rng.sym()).collect();
            let tau = (0..model.nv).map(|_| 10.0 * rng.sym()).collect();
            State { q, v, tau }
        })
        .collect()
}

/// `name` and the median over repetitions of the mean µs per call of `f` over all states.
fn time(
    name: &'static str,
    states: &[State],
    data: &mut Data,
    mut f: impl FnMut(&State, &mut Data),
) -> (&'static str, f64) {
    // Pick an inner count that makes one repetition last ~30 ms.
    let start = Instant::now();
    for s in states {
        f(s, data);
    }
    let once = start.elapsed().as_secs_f64().max(1e-9);
    let inner = ((0.03 / once).ceil() as usize).max(1);
    let mut samples: Vec<f64> = (0..REPETITIONS)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..inner {
                for s in states {
                    f(s, data);
                }
            }
            t.elapsed().as_secs_f64() * 1e6 / (inner * states.len()) as f64
        })
        .collect();
    samples.sort_by(|a, b| a.partial_cmp(b).unwrap());
    (name, samples[REPETITIONS / 2])
}

fn main() {
    let json = std::env::args().any(|a| a == "--json");
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots");
    let mut rows = Vec::new();
    for robot in ["go1", "aliengo"] {
        let mut model = Model::from_urdf_file(format!("{root}/{robot}.urdf")).expect("robot");
        model.set_armature_all(0.01).unwrap();
        let mut data = Data::new(&model);
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let st = states(&model, &mut rng);
        let foot = model.frame_id("FL_foot").unwrap();
        let mut jac = Matrix6xX::zeros(model.nv);
        let m = &model;
        let results = [
            time("fk", &st, &mut data, |s, d| {
                forward_kinematics_velocity(m, d, &s.q, &s.v).unwrap();
                black_box(&d.v_world);
            }),
            time("rnea", &st, &mut data, |s, d| {
                black_box(rnea(m, d, &s.q, &s.v, &s.tau, None).unwrap());
            }),
            time("crba", &st, &mut data, |s, d| {
                black_box(crba(m, d, &s.q).unwrap());
            }),
            time("crba_cholesky", &st, &mut data, |s, d| {
                crba(m, d, &s.q).unwrap();
                factorize_mass_matrix(m, d);
                black_box(&d.mass_factor);
            }),
            time("aba", &st, &mut data, |s, d| {
                black_box(aba(m, d, &s.q, &s.v, &s.tau, None).unwrap());
            }),
            time("jacobian", &st, &mut data, |s, d| {
                forward_kinematics(m, d, &s.q).unwrap();
                frame_jacobian(m, d, foot, &mut jac).unwrap();
                black_box(&jac);
            }),
        ];
        rows.push((robot, results));
    }
    if json {
        let body: Vec<String> = rows
            .iter()
            .map(|(robot, r)| {
                let fields: Vec<String> =
                    r.iter().map(|(k, v)| format!("\"{k}\":{v:.4}")).collect();
                format!("\"{robot}\":{{{}}}", fields.join(","))
            })
            .collect();
        println!("{{\"tool\":\"cojump\",\"us\":{{{}}}}}", body.join(","));
    } else {
        println!(
            "cojump-core dynamics, µs per call (median of {REPETITIONS} × {STATES} random states)"
        );
        println!(
            "{:<10} {:>8} {:>8} {:>8} {:>14} {:>8} {:>9}",
            "robot", "fk", "rnea", "crba", "crba+chol", "aba", "jacobian"
        );
        for (robot, r) in &rows {
            println!(
                "{:<10} {:>8.3} {:>8.3} {:>8.3} {:>14.3} {:>8.3} {:>9.3}",
                robot, r[0].1, r[1].1, r[2].1, r[3].1, r[4].1, r[5].1
            );
        }
    }
}
