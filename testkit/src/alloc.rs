//! A global allocator that counts allocations, for the tests that check a hot path allocates
//! nothing (or no more as the work grows). Install it in the test binary:
//!
//! ```ignore
//! #[global_allocator]
//! static GLOBAL: cojump_testkit::alloc::Counting = cojump_testkit::alloc::Counting;
//! ```
//!
//! and read [`allocations`] before and after the code under test.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use cojump_core::actuator::PdController;
use cojump_core::backend::{BackendError, PhysicsBackend, Scene};
use cojump_core::scenes::hold_gains;

use crate::robots::stack;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

/// The system allocator, counting every `alloc` and `realloc` (frees are not counted).
pub struct Counting;

// SAFETY: every call is forwarded unchanged to the system allocator.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Allocations (and reallocations) counted so far by [`Counting`], on every thread.
pub fn allocations() -> usize {
    ALLOCATIONS.load(Ordering::Relaxed)
}

/// Allocations during the second of two identical 300-step drops of the Aliengo–Go1 stack
/// (Robot J 0.2 m up, both robots PD-holding their initial pose) on `sim`: the first drop
/// grows every buffer to its largest size, so a step path that reuses its buffers gives 0.
/// Needs [`Counting`] installed as the global allocator.
pub fn repeated_drop_allocations<B: PhysicsBackend>(sim: &mut B) -> usize {
    let init: Vec<(Vec<f64>, Vec<f64>)> = (0..2)
        .map(|r| (sim.q(r).to_vec(), sim.v(r).to_vec()))
        .collect();
    let names = ["aliengo", "go1"];
    let pds: Vec<PdController> = (0..2)
        .map(|r| {
            let (kp, kd) = hold_gains(names[r]);
            PdController::new(sim.model(r), kp, kd, &init[r].0[7..]).unwrap()
        })
        .collect();
    let mut tau = vec![0.0; 12];
    let mut run = |sim: &mut B| {
        for (r, (q, v)) in init.iter().enumerate() {
            sim.set_state(r, q, v).unwrap();
        }
        for _ in 0..300 {
            for (r, pd) in pds.iter().enumerate() {
                pd.torques(sim.q(r), sim.v(r), &mut tau);
                sim.set_joint_torques(r, &tau).unwrap();
            }
            sim.step(0.005).unwrap();
        }
    };
    run(sim);
    let before = allocations();
    run(sim);
    allocations() - before
}

/// The no-allocation check of a backend's step path: [`repeated_drop_allocations`] on the
/// stack that `new` builds (Robot J 0.2 m up) must be 0. Needs [`Counting`] installed as the
/// global allocator.
pub fn assert_repeated_drop_allocates_nothing<B: PhysicsBackend>(
    new: impl FnOnce(&Scene) -> Result<B, BackendError>,
) {
    let mut sim = new(&stack("aliengo", "go1", 0.2)).unwrap();
    let during = repeated_drop_allocations(&mut sim);
    assert_eq!(
        during, 0,
        "{during} allocations in 300 steps of a repeated drop"
    );
}
