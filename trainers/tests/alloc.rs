//! The per-step and per-minibatch paths allocate nothing: the allocations of a warm iteration
//! do not grow with the rollout length or the number of minibatches/epochs.

mod common;

use cojump_core::task::mirror::SignedPermutation;
use cojump_testkit::alloc::{allocations, Counting};
use cojump_trainers::{EnvMirror, Mode, PpoConfig, Symmetry, Trainer};
use common::PointEnv;

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocs_per_iteration(
    rollout: usize,
    epochs: usize,
    minibatches: usize,
    symmetry: Symmetry,
) -> usize {
    let mut env = PointEnv::new(16, 2, 10, 1);
    let flip_y = SignedPermutation::new(vec![0, 1, 2], vec![1.0, -1.0, 1.0]).unwrap();
    env.mirror = Some(EnvMirror {
        observations: vec![flip_y.clone(); 2],
        actions: vec![SignedPermutation::new(vec![0, 1], vec![1.0, -1.0]).unwrap(); 2],
        state: SignedPermutation::new(vec![0, 1, 2, 3, 4], vec![1.0, -1.0, 1.0, -1.0, 1.0])
            .unwrap(),
    });
    let config = PpoConfig {
        mode: Mode::Mappo,
        actor_hidden: vec![32, 32],
        critic_hidden: vec![32],
        rollout,
        epochs,
        minibatches,
        symmetry,
        ..PpoConfig::default()
    };
    let mut t = Trainer::new(config, &env).unwrap();
    t.iterate(&mut env).unwrap(); // warm
    let before = allocations();
    t.iterate(&mut env).unwrap();
    allocations() - before
}

#[test]
fn iteration_allocations_do_not_scale_with_steps_or_minibatches() {
    // Mirror augmentation included: its buffers are sized at construction too.
    for symmetry in [Symmetry::None, Symmetry::Augment] {
        let base = allocs_per_iteration(8, 2, 2, symmetry);
        let long = allocs_per_iteration(32, 2, 2, symmetry);
        let many = allocs_per_iteration(8, 6, 8, symmetry);
        println!("{symmetry:?}: allocations per warm iteration: base {base}, 4× rollout {long}, 3× epochs × 4× minibatches {many}");
        assert_eq!(base, long, "allocations grow with the rollout length");
        // Per-epoch bookkeeping (one small KL vector per epoch) is allowed; per-minibatch is not.
        assert!(
            many <= base + 4 * 6,
            "allocations grow with the minibatches: {many} vs {base}"
        );
    }
}
