//! The Rust side of the per-step path (state conversion, wrenches, contact reports)
//! allocates nothing: a counting global allocator watches repeated steps of the Co-jump stack
//! (resting, and the jumper dropped onto the board). MuJoCo itself steps in its own arena.
#![cfg(feature = "ffi")]

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use cojump_core::actuator::PdController;
use cojump_core::backend::PhysicsBackend;
use cojump_core::scenes::{cojump_stack, default_stance, hold_gains};
use cojump_core::Model;
use cojump_mujoco::MujocoBackend;

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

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

#[global_allocator]
static GLOBAL: Counting = Counting;

fn robot(name: &str) -> Model {
    let mut m = Model::from_urdf_file(format!(
        "{}/../../robots/{name}.urdf",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    m.set_armature_all(0.01).unwrap();
    m
}

#[test]
fn stepping_allocates_nothing_after_warm_up() {
    let scene = cojump_stack(
        robot("aliengo"),
        &default_stance("aliengo"),
        robot("go1"),
        &default_stance("go1"),
        0.2,
    )
    .unwrap();
    let mut sim = MujocoBackend::new(&scene).unwrap();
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
    let mut run = |sim: &mut MujocoBackend| {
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
    // The first drop grows every buffer to its largest size.
    run(&mut sim);
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    run(&mut sim);
    let during = ALLOCATIONS.load(Ordering::Relaxed) - before;
    assert_eq!(
        during, 0,
        "{during} allocations in 300 steps of a repeated drop"
    );
}
