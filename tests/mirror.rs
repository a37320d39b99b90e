//! The Co-jump stack's dynamics commute with the task's mirror: from the nominal stack (its own
//! mirror image), a world driven by mirrored actions follows the mirror image of the world
//! driven by the actions — up to the robot files' own asymmetry (trunk centres of mass a few
//! millimetres off the plane), which is what makes the training's mirrored samples nearly,
//! not exactly, right. And the trainer builds its augmentation from the training env.

use cojump::core::curriculum::TaskParams;
use cojump::core::task::mirror::SignedPermutation;
use cojump::core::task::observation::{ObsLayout, OBS_DIM};
use cojump::train::CojumpTraining;
use cojump::trainers::{MultiAgentVecEnv, PpoConfig, Symmetry, Trainer};
use cojump_native::NativeBackend;
use cojump_testkit::task::{one_jump_settings, stack_env, standing_start};

fn mirror(m: &SignedPermutation, x: &[f32]) -> Vec<f32> {
    let mut out = vec![0.0; x.len()];
    m.apply_rows(x, &mut out);
    out
}

/// Largest entry of `a − b` over `range` of an observation.
fn gap(a: &[f32], b: &[f32], range: std::ops::Range<usize>) -> f32 {
    range.map(|i| (a[i] - b[i]).abs()).fold(0.0, f32::max)
}

#[test]
fn mirrored_actions_drive_the_stack_into_the_mirror_image() {
    let mut a = stack_env(NativeBackend::new, one_jump_settings(), 1, 0);
    let mut b = stack_env(NativeBackend::new, one_jump_settings(), 1, 0);
    let m = a.mirror().unwrap();
    // The platform straight ahead (on the mirror plane), as at the first stage.
    let params = TaskParams {
        target_yaw_min: 0.0,
        target_yaw_max: 0.0,
        ..standing_start()
    };
    let (ol, oj, _) = a.reset(&params).unwrap();
    b.reset(&params).unwrap();
    // The nominal stack stands centred on the plane: its own mirror image.
    for (o, mo) in [(&ol, &m.observations[0]), (&oj, &m.observations[1])] {
        let mo = mirror(mo, o);
        for i in 0..OBS_DIM {
            assert!(
                (o[i] - mo[i]).abs() < 1e-5,
                "entry {i}: {} against {}",
                o[i],
                mo[i]
            );
        }
    }
    // Lopsided actions (pseudo-random, ±0.4) for 0.32 s. The worlds part slowly (measured:
    // 5e-4 rad after one step, 0.007-0.010 after 16, 0.10 after 64, against the actions' own
    // lopsidedness of 0.1-0.7): the files' small asymmetries, grown by the contacts.
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 40) as f32 / (1u64 << 24) as f32 * 0.8 - 0.4
    };
    let (mut worst, mut apart) = ([0.0f32; 2], [0.0f32; 2]);
    for step in 0..16 {
        let ul: [f32; 12] = std::array::from_fn(|_| next());
        let uj: [f32; 12] = std::array::from_fn(|_| next());
        let oa = a.step(&ul, &uj).unwrap();
        let ml: [f32; 12] = mirror(&m.actions[0], &ul).try_into().unwrap();
        let mj: [f32; 12] = mirror(&m.actions[1], &uj).try_into().unwrap();
        let ob = b.step(&ml, &mj).unwrap();
        for (r, (x, y)) in [(&oa.obs_l, &ob.obs_l), (&oa.obs_j, &ob.obs_j)]
            .into_iter()
            .enumerate()
        {
            let mx = mirror(&m.observations[r], x);
            // Orientation and joint angles: the quantities a drift would show in first.
            for range in [ObsLayout::PROJECTED_GRAVITY, ObsLayout::JOINT_POS] {
                worst[r] = worst[r].max(gap(&mx, y, range.clone()));
                // How far the trajectory itself is from its own mirror image: the yardstick.
                apart[r] = apart[r].max(gap(&mx, x, range));
            }
        }
        assert!(!oa.terminated && !ob.terminated, "step {step}");
        if step == 0 {
            // One step: a wrong sign or partner would show at once, at the size of `apart`.
            for r in 0..2 {
                assert!(
                    worst[r] < 1e-3 && apart[r] > 50.0 * worst[r],
                    "step 0: {worst:?} {apart:?}"
                );
            }
        }
    }
    println!("mirrored world off the mirror image by {worst:?}; the world off its own mirror image by {apart:?}");
    for r in 0..2 {
        assert!(
            worst[r] < 0.02,
            "robot {r}: {} off the mirror image",
            worst[r]
        );
        assert!(
            apart[r] > 8.0 * worst[r],
            "robot {r}: the actions were not lopsided"
        );
    }
}

#[test]
fn the_trainer_augments_with_the_training_envs_mirror() {
    let task = cojump::config::TaskConfig::preset("aliengo-go1-initial-stage").unwrap();
    let mut env = CojumpTraining::new(&task, 4, 3, 1).unwrap();
    let m = env.mirror().unwrap();
    assert_eq!(m.observations.len(), 2);
    assert_eq!(m.state.len(), env.state_dim());
    env.reset().unwrap();
    let config = PpoConfig {
        actor_hidden: vec![16],
        critic_hidden: vec![16],
        rollout: 4,
        symmetry: Symmetry::Augment,
        ..PpoConfig::default()
    };
    let mut trainer = Trainer::new(config, &env).unwrap();
    let s = trainer.iterate(&mut env).unwrap();
    assert!(s
        .agents
        .iter()
        .all(|a| a.kl.is_finite() && a.value_loss.is_finite()));
}
