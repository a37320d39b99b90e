//! The Rust side of the per-step path (state conversion, wrenches, contact reports)
//! allocates nothing: a counting global allocator watches repeated steps of the Co-jump stack
//! (resting, and the jumper dropped onto the board). MuJoCo itself steps in its own arena.
#![cfg(feature = "ffi")]

use cojump_mujoco::MujocoBackend;
use cojump_testkit::alloc::{repeated_drop_allocations, Counting};
use cojump_testkit::robots::stack;

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn stepping_allocates_nothing_after_warm_up() {
    let mut sim = MujocoBackend::new(&stack("aliengo", "go1", 0.2)).unwrap();
    let during = repeated_drop_allocations(&mut sim);
    assert_eq!(
        during, 0,
        "{during} allocations in 300 steps of a repeated drop"
    );
}
