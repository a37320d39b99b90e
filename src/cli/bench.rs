//! `cojump bench [--backend NAME[,NAME…]] [--solver fast|clarabel] [--json]`: the standard
//! scenes — Go1 standing alone, the Co-jump stack at rest (Go1 on Aliengo's board), the jumper
//! dropped 0.2 m onto the board (reset every second) — with µs per 5 ms substep (median over
//! repetitions) and contact counts. Backends: `native` (default build), `mujoco` (feature
//! `mujoco`); a comma-separated list times each on the same scenes in one run.

use std::time::Instant;

use cojump_core::actuator::PdController;
use cojump_core::backend::{PhysicsBackend, Scene};
use cojump_core::scenes::{cojump_stack, default_stance, hold_gains, standing};
use serde_json::{json, Value};

use super::CliError;
use crate::robots;

/// Substep of every scene, s.
pub const DT: f64 = cojump_core::backend::DEFAULT_DT;

/// Builds a backend for a scene.
pub type BackendFactory = Box<dyn Fn(&Scene) -> Result<Box<dyn PhysicsBackend>, CliError>>;

/// One standard scene: name, scene, robot names (for gains), reset period in substeps.
pub struct BenchScene {
    /// Scene name.
    pub name: &'static str,
    /// The scene.
    pub scene: Scene,
    /// Robot file names, for their PD gains.
    pub robots: Vec<&'static str>,
    /// Reset to the initial state every this many substeps (0: never).
    pub reset_every: usize,
}

/// The three standard scenes.
pub fn standard_scenes() -> Result<Vec<BenchScene>, CliError> {
    let go1 = robots::load("go1")?;
    let aliengo = robots::load("aliengo")?;
    let stance = |n| default_stance(n);
    Ok(vec![
        BenchScene {
            name: "go1 standing",
            scene: standing(go1.clone(), &stance("go1"))?,
            robots: vec!["go1"],
            reset_every: 0,
        },
        BenchScene {
            name: "co-jump stack at rest",
            scene: cojump_stack(
                aliengo.clone(),
                &stance("aliengo"),
                go1.clone(),
                &stance("go1"),
                0.0,
            )?,
            robots: vec!["aliengo", "go1"],
            reset_every: 0,
        },
        BenchScene {
            name: "jumper dropped 0.2 m",
            scene: cojump_stack(aliengo, &stance("aliengo"), go1, &stance("go1"), 0.2)?,
            robots: vec!["aliengo", "go1"],
            reset_every: 200,
        },
    ])
}

/// Timing of one scene.
#[derive(Debug, Clone)]
pub struct SceneTiming {
    /// Scene name.
    pub scene: &'static str,
    /// Median µs per substep over the repetitions.
    pub us_per_substep: f64,
    /// Each repetition's µs per substep.
    pub repetitions: Vec<f64>,
    /// Mean contact points per substep.
    pub contacts_mean: f64,
    /// Most contact points in a substep.
    pub contacts_max: usize,
}

/// Runs `substeps` PD-held substeps `reps` times on a fresh backend from `make`.
pub fn time_scene(
    s: &BenchScene,
    make: &BackendFactory,
    substeps: usize,
    reps: usize,
) -> Result<SceneTiming, CliError> {
    let mut sim = make(&s.scene)?;
    let n = sim.num_robots();
    let init: Vec<(Vec<f64>, Vec<f64>)> = (0..n)
        .map(|r| (sim.q(r).to_vec(), sim.v(r).to_vec()))
        .collect();
    let pds: Vec<PdController> = (0..n)
        .map(|r| {
            let (kp, kd) = hold_gains(s.robots[r]);
            PdController::new(sim.model(r), kp, kd, &init[r].0[7..])
        })
        .collect::<Result<_, _>>()?;
    let mut tau = vec![0.0; 12];
    let (mut total_contacts, mut count, mut max_contacts) = (0usize, 0usize, 0usize);
    let mut samples = Vec::new();
    // One untimed repetition warms caches and the solver's warm starts.
    for rep in 0..=reps {
        let t = Instant::now();
        for i in 0..substeps {
            if s.reset_every > 0 && i % s.reset_every == 0 {
                for (r, (q, v)) in init.iter().enumerate() {
                    sim.set_state(r, q, v)
                        .map_err(|e| CliError(e.to_string()))?;
                }
            }
            for (r, pd) in pds.iter().enumerate() {
                pd.torques(sim.q(r), sim.v(r), &mut tau);
                sim.set_joint_torques(r, &tau)
                    .map_err(|e| CliError(e.to_string()))?;
            }
            let st = sim
                .step(DT)
                .map_err(|e| CliError(format!("{}: {e}", s.name)))?;
            if rep > 0 {
                total_contacts += st.contacts;
                count += 1;
                max_contacts = max_contacts.max(st.contacts);
            }
        }
        if rep > 0 {
            samples.push(t.elapsed().as_secs_f64() * 1e6 / substeps as f64);
        }
    }
    let mut sorted = samples.clone();
    sorted.sort_by(|a, b| a.total_cmp(b));
    Ok(SceneTiming {
        scene: s.name,
        us_per_substep: sorted[sorted.len() / 2],
        repetitions: samples,
        contacts_mean: total_contacts as f64 / count.max(1) as f64,
        contacts_max: max_contacts,
    })
}

/// Builds a backend by name and solver.
#[cfg_attr(not(feature = "native"), allow(unused_variables))]
pub fn backend_factory(backend: &str, solver: &str) -> Result<BackendFactory, CliError> {
    match backend {
        #[cfg(feature = "native")]
        "native" => {
            let choice = match solver {
                "fast" => cojump_native::SolverChoice::Fast,
                #[cfg(feature = "clarabel")]
                "clarabel" => cojump_native::SolverChoice::Clarabel,
                other => {
                    return Err(CliError(format!(
                        "--solver {other}: unknown or not built (fast{})",
                        if cfg!(feature = "clarabel") {
                            ", clarabel"
                        } else {
                            "; clarabel needs --features clarabel"
                        }
                    )))
                }
            };
            Ok(Box::new(move |scene: &Scene| {
                let settings = cojump_native::NativeSettings {
                    solver: choice,
                    ..Default::default()
                };
                let b = cojump_native::NativeBackend::with_settings(scene, settings)
                    .map_err(|e| CliError(e.to_string()))?;
                Ok(Box::new(b) as Box<dyn PhysicsBackend>)
            }))
        }
        #[cfg(feature = "mujoco")]
        "mujoco" => {
            if solver != "fast" {
                return Err(CliError(format!(
                    "--solver {solver}: applies to the native backend only (MuJoCo uses its own)"
                )));
            }
            Ok(Box::new(|scene: &Scene| {
                let b = cojump_mujoco::MujocoBackend::new(scene)
                    .map_err(|e| CliError(format!("mujoco: {e}")))?;
                Ok(Box::new(b) as Box<dyn PhysicsBackend>)
            }))
        }
        #[cfg(not(feature = "mujoco"))]
        "mujoco" => Err(CliError(
            "--backend mujoco: this binary was built without the MuJoCo backend; build it with \
             `eval \"$(bash scripts/setup-mujoco.sh)\" && cargo build --release --features mujoco`"
                .into(),
        )),
        #[cfg(feature = "rapier")]
        "rapier" => {
            if solver != "fast" {
                return Err(CliError(format!(
                    "--solver {solver}: applies to the native backend only (rapier uses its own)"
                )));
            }
            Ok(Box::new(|scene: &Scene| {
                let b = cojump_rapier::RapierBackend::new(scene)
                    .map_err(|e| CliError(format!("rapier: {e}")))?;
                Ok(Box::new(b) as Box<dyn PhysicsBackend>)
            }))
        }
        #[cfg(not(feature = "rapier"))]
        "rapier" => Err(CliError(
            "--backend rapier: this binary was built without the rapier backend; build it with              `cargo build --release --features rapier`"
                .into(),
        )),
        other => Err(CliError(format!(
            "--backend {other}: not available in this build (built: {})",
            built_backends()
        ))),
    }
}

/// The backends compiled into this binary, comma-separated.
pub fn built_backends() -> String {
    let mut b: Vec<&str> = Vec::new();
    if cfg!(feature = "native") {
        b.push("native");
    }
    if cfg!(feature = "mujoco") {
        b.push("mujoco");
    }
    if cfg!(feature = "rapier") {
        b.push("rapier");
    }
    if b.is_empty() {
        "none".into()
    } else {
        b.join(", ")
    }
}

/// Runs the benchmark and returns the JSON document (and prints a table unless `json`).
/// `backend` may list several backends separated by commas: each is timed on the same
/// scenes, and the document is `{"runs": [one document per backend]}`.
pub fn run(
    backend: &str,
    solver: &str,
    substeps: usize,
    reps: usize,
    json_out: bool,
) -> Result<Value, CliError> {
    if backend.contains(',') {
        let names: Vec<&str> = backend.split(',').map(str::trim).collect();
        // Refuse an unknown or unbuilt name before timing anything.
        for n in &names {
            let _ = backend_factory(n, solver)?;
        }
        let runs = names
            .iter()
            .map(|n| run_one(n, solver, substeps, reps, json_out))
            .collect::<Result<Vec<_>, _>>()?;
        return Ok(json!({ "runs": runs }));
    }
    run_one(backend, solver, substeps, reps, json_out)
}

/// Times one backend on the standard scenes.
fn run_one(
    backend: &str,
    solver: &str,
    substeps: usize,
    reps: usize,
    json_out: bool,
) -> Result<Value, CliError> {
    let make = backend_factory(backend, solver)?;
    let mut rows = Vec::new();
    for s in standard_scenes()? {
        rows.push(time_scene(&s, &make, substeps, reps)?);
    }
    if !json_out {
        println!("backend {backend}, solver {solver}, dt {} ms, {substeps} substeps × {reps} repetitions", DT * 1e3);
        println!(
            "{:<24} {:>10} {:>10} {:>14}",
            "scene", "contacts", "max", "µs/substep"
        );
        for r in &rows {
            println!(
                "{:<24} {:>10.1} {:>10} {:>14.1}",
                r.scene, r.contacts_mean, r.contacts_max, r.us_per_substep
            );
        }
    }
    Ok(json!({
        "backend": backend,
        "solver": solver,
        "dt": DT,
        "substeps": substeps,
        "repetitions": reps,
        "scenes": rows.iter().map(|r| json!({
            "scene": r.scene,
            "us_per_substep": r.us_per_substep,
            "us_per_substep_repetitions": r.repetitions,
            "contacts_mean": r.contacts_mean,
            "contacts_max": r.contacts_max,
        })).collect::<Vec<_>>(),
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mujoco_backend_is_built_or_named_with_its_feature() {
        let r = backend_factory("mujoco", "fast");
        if cfg!(feature = "mujoco") {
            assert!(r.is_ok());
            let e = backend_factory("mujoco", "clarabel").err().unwrap().0;
            assert!(e.contains("native backend only"), "{e}");
        } else {
            let e = r.err().unwrap().0;
            assert!(
                e.contains("--features mujoco") && e.contains("setup-mujoco.sh"),
                "{e}"
            );
        }
        assert!(built_backends().contains("native") == cfg!(feature = "native"));
    }
}
