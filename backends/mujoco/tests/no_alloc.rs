//! The Rust side of the per-step path (state conversion, wrenches, contact reports)
//! allocates nothing: a counting global allocator watches repeated steps of the Co-jump stack
//! (resting, and the jumper dropped onto the board). MuJoCo itself steps in its own arena.
#![cfg(feature = "ffi")]

use cojump_mujoco::MujocoBackend;
use cojump_testkit::alloc::{assert_repeated_drop_allocates_nothing, Counting};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn stepping_allocates_nothing_after_warm_up() {
    assert_repeated_drop_allocates_nothing(MujocoBackend::new);
}
