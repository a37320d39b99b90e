//! The scripted open-loop Co-jump (Go1 thrown by Aliengo, as in the native backend's env
//! test) in the full task environment, on native and on MuJoCo: the jumper's peak height and
//! its touchdown step must agree.
#![cfg(feature = "ffi")]

use cojump_core::backend::PhysicsBackend;
use cojump_core::curriculum::TaskParams;
use cojump_core::scenes::JUMPER;
use cojump_core::task::env::{CojumpEnv, EnvSettings};
use cojump_core::task::phase::Phase;
use cojump_mujoco::MujocoBackend;
use cojump_native::NativeBackend;
use cojump_testkit::task::{one_jump_settings, record_jump, stack_env, standing_start, JumpRecord};

/// The scripted jump on `env`: Robot J's phase changes (takeoff: → Flight, touchdown:
/// → Landing) and its peak base height.
fn scripted_jump<B: PhysicsBackend>(mut env: CojumpEnv<B>) -> JumpRecord {
    record_jump(&mut env, &standing_start(), 250, |_, _, _, _| {})
}

#[test]
fn scripted_jump_peaks_and_lands_alike_on_native_and_mujoco() {
    // Terminations off (an open-loop jump tumbles): the comparison is about the flight.
    let native = scripted_jump(stack_env(NativeBackend::new, one_jump_settings(), 1, 0));
    let mujoco = scripted_jump(stack_env(MujocoBackend::new, one_jump_settings(), 1, 0));
    println!("scripted jump: native {native:?}, mujoco {mujoco:?}");
    let (tn, tm) = (
        native.first(Phase::Landing).unwrap(),
        mujoco.first(Phase::Landing).unwrap(),
    );
    assert!(native.peak > 1.0, "native peak {}", native.peak);
    assert!(
        (native.peak - mujoco.peak).abs() < 0.05 * native.peak,
        "peak jumper height: native {} m, MuJoCo {} m",
        native.peak,
        mujoco.peak
    );
    assert!(
        tn.abs_diff(tm) <= 2,
        "touchdown: native step {tn}, MuJoCo step {tm}"
    );
}

#[test]
fn randomized_episodes_run_on_mujoco() {
    // Domain randomisation on (friction, added mass, CoM offset, gravity, gains, lag): each
    // reset builds a MuJoCo world with the episode's parameters; zero actions keep the stack
    // standing and everything finite.
    let mut env = stack_env(MujocoBackend::new, EnvSettings::default(), 3, 0);
    for _ in 0..3 {
        let (ol, oj, s) = env.reset(&TaskParams::default()).unwrap();
        assert!(ol.iter().chain(&oj).chain(&s).all(|x| x.is_finite()));
        for _ in 0..50 {
            let o = env.step(&[0.0; 12], &[0.0; 12]).unwrap();
            assert!(o.state.iter().all(|x| x.is_finite()));
            assert!(o.reward_l.is_finite() && o.reward_j.is_finite());
        }
        assert!(env.backend().q(JUMPER)[2] > 0.5, "the jumper is still up");
    }
}
