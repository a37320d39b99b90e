//! Checkpoint loading: any bytes are either a checkpoint for this trainer or refused with a
//! `CheckpointError` — never a panic, and a refused load leaves the trainer as it was; the
//! env-free policy reader (`read_policies_bytes`) never panics either.
#![no_main]

use std::sync::OnceLock;

use cojump_trainers::{Mode, MultiAgentVecEnv, PpoConfig, Trainer};
use libfuzzer_sys::fuzz_target;

/// A fixed two-agent env of the sizes the trainer is built for (it is never stepped).
struct Sizes;

#[derive(Debug)]
struct Never;
impl std::fmt::Display for Never {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("never")
    }
}
impl std::error::Error for Never {}

const N: usize = 2;
static ZEROS: [f32; 16] = [0.0; 16];
static REWARDS: [f64; N] = [0.0; N];
static FLAGS: [bool; N] = [false; N];

impl MultiAgentVecEnv for Sizes {
    type Error = Never;
    fn num_envs(&self) -> usize {
        N
    }
    fn num_agents(&self) -> usize {
        2
    }
    fn obs_dim(&self, _: usize) -> usize {
        3
    }
    fn state_dim(&self) -> usize {
        5
    }
    fn action_dim(&self, _: usize) -> usize {
        2
    }
    fn reset(&mut self) -> Result<(), Never> {
        Ok(())
    }
    fn step(&mut self, _: &[&[f32]]) -> Result<(), Never> {
        Ok(())
    }
    fn obs(&self, _: usize) -> &[f32] {
        &ZEROS[..N * 3]
    }
    fn state(&self) -> &[f32] {
        &ZEROS[..N * 5]
    }
    fn rewards(&self, _: usize) -> &[f64] {
        &REWARDS
    }
    fn terminated(&self) -> &[bool] {
        &FLAGS
    }
    fn truncated(&self) -> &[bool] {
        &FLAGS
    }
    fn final_obs(&self, _: usize, _: usize) -> Option<&[f32]> {
        None
    }
    fn final_state(&self, _: usize) -> Option<&[f32]> {
        None
    }
}

fn fresh() -> Trainer {
    let cfg = PpoConfig {
        mode: Mode::Mappo,
        actor_hidden: vec![4],
        critic_hidden: vec![4],
        ..PpoConfig::default()
    };
    Trainer::new(cfg, &Sizes).expect("trainer")
}

fuzz_target!(|data: &[u8]| {
    static BASE: OnceLock<Vec<f32>> = OnceLock::new();
    let mut t = fresh();
    let before = BASE.get_or_init(|| {
        let mut out = vec![0.0; 2];
        let mut t0 = fresh();
        t0.act_mean(0, &[0.1, 0.2, 0.3], &mut out).expect("act");
        out
    });
    // The env-free reader must refuse or succeed without panicking, whatever the metadata says.
    let _ = cojump_trainers::checkpoint::read_policies_bytes(data);
    if t.load_bytes(data).is_err() {
        let mut out = vec![0.0; 2];
        t.act_mean(0, &[0.1, 0.2, 0.3], &mut out).expect("act");
        assert_eq!(&out, before, "a refused checkpoint changed the trainer");
    }
});
