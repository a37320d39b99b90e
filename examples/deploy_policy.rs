//! A 50 Hz deployment loop as on hardware: each robot's controller feeds only its own
//! proprioceptive observation into its exported policy and sends joint targets
//! `q* = q̃ + β·u` to its PD loop. Here the "robots" are a simulated Co-jump episode.
//!
//! ```text
//! cargo run --release -- export --checkpoint runs/aliengo-go1-base-seed0 --out policy
//! cargo run --release --example deploy_policy -- policy
//! ```
//!
//! Without a folder it runs with freshly initialised (untrained) policies, so the loop itself
//! can be tried right away.

use cojump::config::TaskConfig;
use cojump::core::curriculum::TaskParams;
use cojump::core::policy::{MlpPolicy, Policy};
use cojump::core::task::env::CojumpEnv;
use cojump::core::task::observation::ACTION_DIM;
use cojump::native::NativeBackend;

fn load(dir: Option<&str>, robot: &str) -> Result<MlpPolicy, Box<dyn std::error::Error>> {
    match dir {
        Some(d) => Ok(MlpPolicy::from_bytes(&std::fs::read(format!(
            "{d}/{robot}.cjpol"
        ))?)?),
        // An untrained actor of the paper's size, for trying the loop.
        None => {
            let sizes = vec![52, 512, 512, 256, 128, 12];
            let small = |n: usize| -> Vec<f32> {
                (0..n)
                    .map(|i| ((i * 7919 % 1000) as f32 - 500.0) * 1e-5)
                    .collect()
            };
            let weights = sizes.windows(2).map(|w| small(w[0] * w[1])).collect();
            let biases = sizes[1..].iter().map(|&n| vec![0.0; n]).collect();
            Ok(MlpPolicy::new(
                sizes,
                weights,
                biases,
                vec![0.0; 52],
                vec![1.0; 52],
                5.0,
            )?)
        }
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args().nth(1);
    let mut launcher = load(dir.as_deref(), "launcher")?;
    let mut jumper = load(dir.as_deref(), "jumper")?;
    let task = TaskConfig::preset("aliengo-go1-base")?;
    let (l, j) = task.models().map_err(|(k, r)| format!("{k}: {r}"))?;
    let mut world = CojumpEnv::new(l, j, NativeBackend::new, task.env.clone(), 1, 0)?;
    let (mut obs_l, mut obs_j, _) = world.reset(&TaskParams::default())?;
    let (mut u_l, mut u_j) = ([0.0f32; ACTION_DIM], [0.0f32; ACTION_DIM]);
    for tick in 0..500 {
        // Each controller sees only its own robot: no communication between them.
        launcher.act(&obs_l, &mut u_l)?;
        jumper.act(&obs_j, &mut u_j)?;
        let out = world.step(&u_l, &u_j)?;
        obs_l = out.obs_l;
        obs_j = out.obs_j;
        if tick % 50 == 0 || out.terminated || out.truncated {
            println!(
                "t = {:.2} s  jumper phase {:?}",
                (tick + 1) as f64 * 0.02,
                world.phase(1)
            );
        }
        if let Some(m) = out.metrics {
            println!(
                "episode over: success {}, peak jumper height {:.2} m",
                m.success, m.peak_jumper_height
            );
            break;
        }
    }
    Ok(())
}
