//! The per-step and per-minibatch paths allocate nothing: the allocations of a warm iteration
//! do not grow with the rollout length or the number of minibatches/epochs.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use cojump_trainers::{Mode, PpoConfig, Trainer};
use common::PointEnv;

struct Counting;

static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocs_per_iteration(rollout: usize, epochs: usize, minibatches: usize) -> usize {
    let mut env = PointEnv::new(16, 2, 10, 1);
    let config = PpoConfig {
        mode: Mode::Mappo,
        actor_hidden: vec![32, 32],
        critic_hidden: vec![32],
        rollout,
        epochs,
        minibatches,
        ..PpoConfig::default()
    };
    let mut t = Trainer::new(config, &env).unwrap();
    t.iterate(&mut env).unwrap(); // warm
    let before = ALLOCS.load(Ordering::Relaxed);
    t.iterate(&mut env).unwrap();
    ALLOCS.load(Ordering::Relaxed) - before
}

#[test]
fn iteration_allocations_do_not_scale_with_steps_or_minibatches() {
    let base = allocs_per_iteration(8, 2, 2);
    let long = allocs_per_iteration(32, 2, 2);
    let many = allocs_per_iteration(8, 6, 8);
    println!("allocations per warm iteration: base {base}, 4× rollout {long}, 3× epochs × 4× minibatches {many}");
    assert_eq!(base, long, "allocations grow with the rollout length");
    // Per-epoch bookkeeping (one small KL vector per epoch) is allowed; per-minibatch is not.
    assert!(
        many <= base + 4 * 6,
        "allocations grow with the minibatches: {many} vs {base}"
    );
}
