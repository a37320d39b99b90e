//! µs per physics step (one 5 ms substep of the paper's setup) of the rapier backend on the
//! standard scenes, PD-held at rest, next to the native backend on the same scenes.
//!
//! `taskset -c 0 cargo bench -p cojump-rapier --bench step` (pinned to one core).

use std::time::Instant;

use cojump_core::backend::{PhysicsBackend, Scene};
use cojump_native::NativeBackend;
use cojump_rapier::{RapierBackend, RapierSettings};
use cojump_testkit::bodies::{pd_step, stance_pds};
use cojump_testkit::robots::{stack, standing_robot};

const DT: f64 = 0.005;

/// Median µs per step over `reps` runs of `steps` PD-held steps (after a 1 s settle).
fn time_steps(sim: &mut dyn PhysicsBackend, names: &[&str], steps: usize, reps: usize) -> f64 {
    let pds = stance_pds(&*sim, names);
    let mut tau = vec![0.0; 12];
    let mut run = |sim: &mut dyn PhysicsBackend, n: usize| {
        for _ in 0..n {
            pd_step(sim, &pds, &mut tau, DT);
        }
    };
    run(sim, 200);
    let mut times: Vec<f64> = (0..reps)
        .map(|_| {
            let t = Instant::now();
            run(sim, steps);
            t.elapsed().as_secs_f64() * 1e6 / steps as f64
        })
        .collect();
    times.sort_by(|a, b| a.total_cmp(b));
    times[reps / 2]
}

fn main() {
    let scenes: Vec<(&str, Vec<&str>, Scene)> = vec![
        ("go1 standing", vec!["go1"], standing_robot("go1")),
        (
            "aliengo + go1 stack",
            vec!["aliengo", "go1"],
            stack("aliengo", "go1", 0.0),
        ),
        (
            "js01 + go2 stack",
            vec!["js01", "go2"],
            stack("js01", "go2", 0.0),
        ),
    ];
    println!("| scene | rapier µs/step (4 substeps, default) | rapier µs/step (1 substep) | native µs/step | rapier contacts |");
    println!("|---|---|---|---|---|");
    for (name, names, scene) in &scenes {
        let mut rapier = RapierBackend::new(scene).expect("rapier");
        let tr = time_steps(&mut rapier, names, 400, 7);
        let contacts = rapier.step(DT).expect("step").contacts;
        let one = RapierSettings {
            solver_iterations: 1,
            ..RapierSettings::default()
        };
        let mut rapier1 = RapierBackend::with_settings(scene, one).expect("rapier");
        let tr1 = time_steps(&mut rapier1, names, 400, 7);
        let mut native = NativeBackend::new(scene).expect("native");
        let tn = time_steps(&mut native, names, 400, 7);
        println!("| {name} | {tr:.1} | {tr1:.1} | {tn:.1} | {contacts} |");
    }
}
