//! The Co-jump episode environment on the rapier backend: standing under zero actions with
//! domain randomisation (per-episode dynamics parameters), and the scripted open-loop jump of
//! both robots next to the native backend (issue 6: rapier's differences reported).

use cojump_core::backend::{BackendError, PhysicsBackend, Scene};
use cojump_core::scenes::{JUMPER, LAUNCHER};
use cojump_core::task::env::EnvSettings;
use cojump_core::task::phase::Phase;
use cojump_native::NativeBackend;
use cojump_rapier::RapierBackend;
use cojump_testkit::task::{
    assert_one_jump, assert_stack_still_standing, no_settling, one_jump_settings, record_jump,
    stack_env, standing_start, zero_action_steps, JumpRecord,
};

#[test]
fn zero_actions_keep_both_robots_standing_with_randomised_dynamics() {
    let mut env = stack_env(RapierBackend::new, EnvSettings::default(), 3, 0);
    env.reset(&no_settling()).unwrap();
    let (ql0, o) = zero_action_steps(&mut env, |_| {});
    assert_eq!(env.phase(JUMPER), Phase::Initial);
    let dxy = assert_stack_still_standing(&env, &o, ql0);
    println!(
        "rapier, 2 s of zero actions: jumper {dxy:.3} m off the launcher centre, launcher sag {:.3} m",
        ql0 - env.backend().q(LAUNCHER)[2]
    );
}

/// The native env test's scripted crouch-and-extend jump on the backend `factory` builds.
fn scripted_jump<B: PhysicsBackend + 'static>(
    factory: fn(&Scene) -> Result<B, BackendError>,
) -> JumpRecord {
    let mut env = stack_env(factory, one_jump_settings(), 1, 0);
    record_jump(&mut env, &standing_start(), 250, |k, env, o, rec| {
        assert!(o.reward_l.is_finite() && o.reward_j.is_finite());
        let name = env.backend().name();
        if k == 90 {
            let q = env.backend().q(JUMPER);
            println!("{name}: jumper base at step 90 {:.3?}", &q[0..3]);
        }
        if rec.changes.last() == Some(&(k, Phase::Landing)) {
            let q = env.backend().q(JUMPER);
            println!(
                "{name}: touch-down at step {k}, jumper base at {:.3?}",
                &q[0..3]
            );
        }
    })
}

#[test]
fn scripted_jump_goes_through_the_phases_like_native() {
    let (rapier, native) = (
        scripted_jump(RapierBackend::new),
        scripted_jump(NativeBackend::new),
    );
    let [(pr, tr, dr, hr), (pn, tn, dn, hn)] = [&rapier, &native].map(|r| {
        let (takeoff, touchdown) = (r.last(Phase::Flight), r.last(Phase::Landing));
        (&r.phases, takeoff, touchdown, r.peak)
    });
    println!(
        "scripted jump: rapier phases {pr:?}, take-off step {tr:?}, touch-down {dr:?}, peak \
         jumper height {hr:.3} m; native {pn:?}, {tn:?}, {dn:?}, {hn:.3} m; peak difference \
         {:+.1} %",
        (hr - hn) / hn * 100.0
    );
    // The vertical launch agrees (same take-off step, peak within 1 %); the horizontal drift
    // does not: rapier's jumper leaves with ~16 % less forward speed, misses the board edge
    // the native jumper lands on and touches down on the ground, 13 control steps later.
    // The feet slip on the board during the push: with μ = 2 on both backends (instead of
    // 0.8) both jumpers go further and the gap at step 90 shrinks from 11 to 7 cm, so the
    // two friction solvers differ under the push's impulsive loads (rapier's per-point
    // sliding friction is 0.936 μ, tests/contact.rs; the rest of the gap is not explained
    // yet). Reported, not asserted.
    assert_one_jump(&rapier);
    assert_eq!(tr, tn, "take-off steps differ");
    assert!(
        (hr - hn).abs() < 0.01 * hn,
        "peak jumper heights {hr} vs {hn}"
    );
}

#[test]
fn the_backend_can_move_between_threads() {
    fn send<T: Send>() {}
    send::<RapierBackend>();
}
