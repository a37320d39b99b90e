//! The per-step path allocates nothing once its buffers have grown: a counting global
//! allocator watches repeated steps of the Co-jump stack (resting, and the jumper dropped onto
//! the board, where the contact count changes every few steps).

use cojump_native::NativeBackend;
use cojump_testkit::alloc::{assert_repeated_drop_allocates_nothing, Counting};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn stepping_allocates_nothing_after_warm_up() {
    assert_repeated_drop_allocates_nothing(NativeBackend::new);
}
