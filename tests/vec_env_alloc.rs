//! A vectorised step allocates nothing of its own: with no episode ending (an auto-reset builds
//! a new world, which does allocate), warm steps make no allocation per step. Its own binary,
//! because the counting allocator sees every thread of the process.
#![cfg(feature = "native")]

use cojump::core::curriculum::TaskParams;
use cojump::core::task::env::EnvSettings;
use cojump::core::task::observation::ACTION_DIM;
use cojump::robots;
use cojump::vec_env::VecEnv;
use cojump_testkit::alloc::{allocations, Counting};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn warm_steps_without_resets_allocate_nothing_per_step() {
    let l = robots::load("aliengo").unwrap();
    let j = robots::load("go1").unwrap();
    let envs = 8;
    for threads in [1, 2] {
        let mut venv = VecEnv::new(&l, &j, &EnvSettings::default(), envs, 0, threads).unwrap();
        venv.reset_all(&TaskParams::default()).unwrap();
        let hold = vec![[0.0_f32; ACTION_DIM]; envs];
        for _ in 0..4 {
            venv.step(&hold, &hold).unwrap();
        }
        let steps = 32;
        let before = allocations();
        for _ in 0..steps {
            let out = venv.step(&hold, &hold).unwrap();
            assert!((0..envs).all(|i| !out.done(i)), "an episode ended");
        }
        let per_run = allocations() - before;
        // The thread pool's job queues grow a block now and then; a per-step list would
        // allocate at least once a step.
        assert!(
            per_run < steps / 4,
            "{threads} threads: {per_run} allocations in {steps} steps"
        );
    }
}
