//! The Co-jump episode environment on the native backend: reset layout, standing still under
//! zero actions, determinism, a scripted open-loop jump through the phases, bad actions.

use cojump_core::curriculum::TaskParams;
use cojump_core::scenes::{JUMPER, LAUNCHER};
use cojump_core::task::env::{CojumpEnv, EnvError, EnvSettings, StepOutput};
use cojump_core::task::observation::{ObsLayout, StateLayout, OBS_DIM};
use cojump_core::task::phase::Phase;
use cojump_native::NativeBackend;
use cojump_testkit::task::{
    assert_one_jump, assert_stack_still_standing, one_jump_settings, record_jump, scripted_jump,
    stack_env, standing_start, upright_start, zero_action_steps,
};

fn make_env(settings: EnvSettings, seed: u64, env: u64) -> CojumpEnv<NativeBackend> {
    stack_env(NativeBackend::new, settings, seed, env)
}

fn finite(x: &[f32]) -> bool {
    x.iter().all(|v| v.is_finite())
}

fn check_obs_layout(o: &[f32; OBS_DIM]) {
    assert!(finite(o), "non-finite observation {o:?}");
    let g = &o[ObsLayout::PROJECTED_GRAVITY];
    assert!(
        g[0].abs() < 0.02 && g[1].abs() < 0.02 && (g[2] + 1.0).abs() < 1e-3,
        "projected gravity {g:?}"
    );
    let size = &o[ObsLayout::TARGET_SIZE];
    assert_eq!(&size[0..2], &[1.0, 1.0]);
    assert!(
        (0.8..=1.0).contains(&size[2]),
        "platform height {}",
        size[2]
    );
    let prev = &o[ObsLayout::PREV_ACTION];
    assert!(prev.iter().all(|&a| a == 0.0));
}

#[test]
fn reset_gives_finite_observations_of_the_right_layout() {
    let mut env = make_env(EnvSettings::default(), 7, 0);
    let (ol, oj, s) = env.reset(&TaskParams::default()).unwrap();
    check_obs_layout(&ol);
    check_obs_layout(&oj);
    assert!(finite(&s));
    assert_eq!(&s[StateLayout::OBS_LAUNCHER], &ol[..]);
    assert_eq!(&s[StateLayout::OBS_JUMPER], &oj[..]);
    // Robot J is above Robot L.
    assert!(
        s[StateLayout::POS_DIFF][2] < -0.2,
        "p_L − p_J {:?}",
        &s[StateLayout::POS_DIFF]
    );
    // Platform 1.2 m from the launcher.
    let t = env.target();
    assert!(((t.position[0].powi(2) + t.position[1].powi(2)).sqrt() - 1.2).abs() < 1e-12);
    let jc = env.command(JUMPER);
    assert!(jc.height > t.top_height(), "apex command {jc:?}");
    assert!(env.settle_steps() >= 50 && env.settle_steps() <= 80);
}

#[test]
fn zero_actions_for_two_seconds_keep_both_robots_standing() {
    let mut env = make_env(EnvSettings::default(), 3, 1);
    // Upright start (the initialization curriculum's first posture); the prone start has its
    // own test.
    let params = upright_start();
    env.reset(&params).unwrap();
    let (ql0, o) = zero_action_steps(&mut env, |o| {
        assert!(finite(&o.state) && o.reward_l.is_finite() && o.reward_j.is_finite());
    });
    assert_eq!(
        env.phase(JUMPER),
        Phase::Initial,
        "the jumper never took off"
    );
    assert_stack_still_standing(&env, &o, ql0);
}

/// The reset observation and 100 steps' observations, states and rewards, as bits.
fn rollout(seed: u64, env_index: u64) -> Vec<Vec<u64>> {
    let mut env = make_env(EnvSettings::default(), seed, env_index);
    let params = TaskParams {
        settling_delay_min: 0.1,
        settling_delay_max: 0.3,
        ..TaskParams::default()
    };
    let (ol, oj, s) = env.reset(&params).unwrap();
    let mut out = vec![ol
        .iter()
        .chain(&oj)
        .chain(&s)
        .map(|x| u64::from(x.to_bits()))
        .collect()];
    for k in 0..100 {
        let a: [f32; 12] = std::array::from_fn(|s| 0.3 * ((k * 12 + s) as f32 * 0.37).sin());
        out.push(bits(&env.step(&a, &a).unwrap()));
    }
    out
}

fn bits(o: &StepOutput) -> Vec<u64> {
    o.obs_l
        .iter()
        .chain(&o.obs_j)
        .chain(&o.state)
        .map(|x| u64::from(x.to_bits()))
        .chain([o.reward_l.to_bits(), o.reward_j.to_bits()])
        .collect()
}

#[test]
fn same_seed_is_bit_identical_and_env_index_changes_it() {
    let a = rollout(11, 4);
    let b = rollout(11, 4);
    for (k, (x, y)) in a.iter().zip(&b).enumerate() {
        assert_eq!(x, y, "step {k} differs");
    }
    let c = rollout(11, 5);
    assert!(
        a.iter().zip(&c).any(|(x, y)| x != y),
        "another env index gave the same episode"
    );
}

#[test]
fn scripted_crouch_and_extend_jump_goes_through_the_phases() {
    // Terminations off (an open-loop jump tumbles): the test is about the phases.
    let mut env = make_env(one_jump_settings(), 1, 0);
    let rec = record_jump(&mut env, &standing_start(), 250, |_, _, o, _| {
        assert!(finite(&o.state) && o.reward_l.is_finite() && o.reward_j.is_finite());
        if o.terminated || o.truncated {
            let m = o.metrics.as_ref().expect("metrics on the last step");
            assert!(m.peak_jumper_height.is_finite());
        }
    });
    eprintln!(
        "phases {:?}, takeoff at step {:?}, peak jumper height {:.3} m",
        rec.phases,
        rec.last(Phase::Flight),
        rec.peak
    );
    assert_one_jump(&rec);
}

#[test]
fn non_finite_actions_are_rejected_naming_the_robot() {
    let mut env = make_env(EnvSettings::default(), 0, 0);
    let zero = [0.0f32; 12];
    assert!(matches!(env.step(&zero, &zero), Err(EnvError::NotRunning)));
    env.reset(&TaskParams::default()).unwrap();
    let mut bad = zero;
    bad[5] = f32::NAN;
    match env.step(&zero, &bad) {
        Err(
            e @ EnvError::NonFiniteAction {
                robot: "jumper",
                index: 5,
                ..
            },
        ) => {
            assert!(e.to_string().contains("jumper"));
        }
        other => panic!("expected a jumper NaN error, got {other:?}"),
    }
    bad[5] = f32::INFINITY;
    assert!(matches!(
        env.step(&bad, &zero),
        Err(EnvError::NonFiniteAction {
            robot: "launcher",
            ..
        })
    ));
    assert_eq!(env.step_count(), 0, "nothing was stepped");
    assert!(env.step(&zero, &zero).is_ok());
}

#[test]
fn default_settings_validate_and_bad_ones_do_not() {
    let s = EnvSettings::default();
    s.validate().unwrap();
    assert_eq!(s.substeps, 4);
    assert_eq!(s.policy_dt(), 0.02);
    let bad = EnvSettings {
        substeps: 0,
        ..EnvSettings::default()
    };
    assert!(bad.validate().is_err());
}

#[test]
fn prone_start_rests_on_the_board_and_stands_up_under_zero_actions() {
    use cojump_core::backend::PhysicsBackend;
    use cojump_core::scenes::prone_stance;
    let mut env = make_env(EnvSettings::default(), 5, 0);
    let upright = standing_start();
    env.reset(&upright).unwrap();
    let z_upright = env.backend().q(JUMPER)[2];
    // A 1 s settling delay: the jumper stands up from the prone posture under zero actions
    // (its PD targets are the default pose) and may hop doing so; phases do not advance then.
    let prone = TaskParams {
        init_orientation: 1.0,
        settling_delay_min: 1.0,
        settling_delay_max: 1.0,
        ..upright
    };
    let (_, oj, _) = env.reset(&prone).unwrap();
    let z_prone = env.backend().q(JUMPER)[2];
    // The observation's joint angles are relative to the default pose: q − q̃ = q_prone − q̃.
    let stance = cojump_core::scenes::default_stance("go1");
    let target = prone_stance();
    for s in 0..12 {
        let rel = f64::from(oj[ObsLayout::JOINT_POS][s]);
        assert!(
            (rel - (target[s] - stance[s])).abs() < 1e-5,
            "joint {s}: {rel} vs {}",
            target[s] - stance[s]
        );
    }
    assert!(
        z_upright - z_prone > 0.1,
        "prone base {z_prone} m is not below the upright {z_upright} m"
    );
    let zero = [0.0f32; 12];
    let mut phases = vec![env.phase(JUMPER)];
    for i in 0..100 {
        let o = env.step(&zero, &zero).unwrap();
        assert!(!o.terminated && !o.truncated, "step {i} ended the episode");
        assert!(finite(&o.state));
        if *phases.last().unwrap() != env.phase(JUMPER) {
            phases.push(env.phase(JUMPER));
        }
    }
    let b = env.backend();
    let (ql, qj) = (b.q(LAUNCHER), b.q(JUMPER));
    eprintln!(
        "prone start: base {z_prone:.3} m (upright {z_upright:.3} m), after 2 s {:.3} m above the launcher's base, phases {phases:?}",
        qj[2] - ql[2]
    );
    assert!(qj[2] - ql[2] > 0.3, "the jumper did not stand up");
    assert_eq!(phases, [Phase::Initial], "standing up is not a jump");
    let feet = b.contacts(JUMPER).feet;
    assert!(feet.iter().all(|f| f.z > 5.0), "jumper feet loads {feet:?}");
}

#[test]
fn communication_delay_of_a_whole_policy_step_shows_the_previous_state() {
    use cojump_core::randomization::{RandomizationSettings, Range};
    let mut settings = EnvSettings {
        randomization: RandomizationSettings::disabled(),
        ..EnvSettings::default()
    };
    let mut delayed = settings.clone();
    // Four substeps of 5 ms: a 20 ms delay is exactly one policy step.
    delayed.randomization.communication_delay = Range::new(0.02, 0.02);
    settings.randomization.communication_delay = Range::new(0.0, 0.0);
    let mut a = make_env(settings, 11, 0);
    let mut b = make_env(delayed, 11, 0);
    let params = upright_start();
    a.reset(&params).unwrap();
    b.reset(&params).unwrap();
    let mut prev: Option<StepOutput> = None;
    for k in 0..20 {
        let u: [f32; 12] = std::array::from_fn(|s| 0.3 * ((k + s) as f32 * 0.7).sin());
        let oa = a.step(&u, &u).unwrap();
        let ob = b.step(&u, &u).unwrap();
        // The delay changes what the robots see, not the physics.
        assert_eq!(oa.reward_j, ob.reward_j, "step {k}");
        if let Some(p) = &prev {
            // Proprioception (angular velocity .. joint velocities) lags one step; the
            // previous action and the command are current.
            for (obs_now, obs_prev) in [(&ob.obs_l, &p.obs_l), (&ob.obs_j, &p.obs_j)] {
                assert_eq!(
                    &obs_now[ObsLayout::BASE_ANG_VEL.start..ObsLayout::JOINT_VEL.end],
                    &obs_prev[ObsLayout::BASE_ANG_VEL.start..ObsLayout::JOINT_VEL.end],
                    "step {k}"
                );
            }
            assert_eq!(
                &ob.obs_j[ObsLayout::PREV_ACTION],
                &oa.obs_j[ObsLayout::PREV_ACTION]
            );
        }
        assert_ne!(oa.obs_j, ob.obs_j, "step {k}: the delay had no effect");
        prev = Some(oa);
    }
}

/// The task without randomisation, terminations or delay at 7 m/s², Robot J dropped from
/// 1.0 m (`drop`, the curricula's first stage) or standing on the board at 9.81 m/s².
fn stage0(settings: EnvSettings, drop: bool) -> (CojumpEnv<NativeBackend>, TaskParams) {
    let settings = EnvSettings {
        randomization: cojump_core::randomization::RandomizationSettings::disabled(),
        success: cojump_core::task::success::SuccessSettings {
            base_force_limit: 1e9,
            fallen_height: -10.0,
            ..settings.success
        },
        ..settings
    };
    let params = TaskParams {
        gravity: if drop { 7.0 } else { 9.81 },
        target_yaw_max: 0.0,
        target_height_max: 0.8,
        init_height: if drop { 1.0 } else { 0.0 },
        init_orientation: 0.0,
        settling_delay_min: 0.0,
        settling_delay_max: 0.0,
        ..TaskParams::default()
    };
    (make_env(settings, 1, 0), params)
}

#[test]
fn a_hop_back_onto_the_board_rearms_the_jumper() {
    // The scripted jump goes up and comes down on the board: by default a new attempt (Initial
    // again, while Robot J is over the board), one jump per episode without the re-arm.
    for rearm in [true, false] {
        let mut s = EnvSettings::default();
        s.success.rearm_on_board = rearm;
        let (mut env, params) = stage0(s, false);
        env.reset(&params).unwrap();
        let mut phases = vec![Phase::Initial];
        for k in 0..150 {
            let (al, aj) = scripted_jump(k);
            env.step(&al, &aj).unwrap();
            let p = env.phase(JUMPER);
            if *phases.last().unwrap() != p {
                phases.push(p);
                if p == Phase::Initial {
                    use cojump_core::backend::PhysicsBackend;
                    let (qj, ql) = (env.backend().q(JUMPER), env.backend().q(LAUNCHER));
                    let d = ((qj[0] - ql[0]).powi(2) + (qj[1] - ql[1]).powi(2)).sqrt();
                    assert!(d < 0.6, "re-armed {d:.2} m from the launcher");
                }
            }
        }
        if rearm {
            assert_eq!(phases[..3], [Phase::Initial, Phase::Flight, Phase::Initial]);
        } else {
            assert_eq!(phases, [Phase::Initial, Phase::Flight, Phase::Landing]);
        }
    }
}

#[test]
fn the_command_retargeted_at_takeoff_is_the_ballistic_velocity_onto_the_target() {
    use cojump_core::backend::PhysicsBackend;
    let (mut env, params) = stage0(EnvSettings::default(), true);
    env.reset(&params).unwrap();
    let before = *env.command(JUMPER);
    let mut checked = false;
    for k in 0..80 {
        let (al, aj) = scripted_jump(k);
        let was = env.phase(JUMPER);
        env.step(&al, &aj).unwrap();
        if was == Phase::Initial && env.phase(JUMPER) == Phase::Flight {
            // A point mass launched from the base with (v*_xy, v_z) reaches the landing
            // height (platform top + standing height) at the target centre: integrate the
            // parabola in small time steps, independently of the closed form.
            let (q, v) = (env.backend().q(JUMPER), env.backend().v(JUMPER));
            let rot = cojump_core::spatial::quaternion_xyzw_to_matrix([q[3], q[4], q[5], q[6]]);
            let vw = rot * cojump_core::spatial::Vec3::new(v[0], v[1], v[2]);
            let cmd = env.command(JUMPER);
            assert_ne!(cmd.velocity_xy, before.velocity_xy);
            let target = env.target();
            // The landing height (platform top + Go1's standing height) is above the 1.0 m
            // start, so the reset's apex command is it plus the apex clearance.
            let stand = before.height - env.settings().apex_clearance;
            assert!(stand > target.top_height() + 0.2 && stand < target.top_height() + 0.4);
            let (mut p, mut vz, dt) = ([q[0], q[1], q[2]], vw.z, 1e-6);
            let g = params.gravity;
            let mut t = 0.0;
            while !(vz < 0.0 && p[2] <= stand) && t < 3.0 {
                p[0] += cmd.velocity_xy[0] * dt;
                p[1] += cmd.velocity_xy[1] * dt;
                p[2] += vz * dt - 0.5 * g * dt * dt;
                vz -= g * dt;
                t += dt;
            }
            let miss =
                ((p[0] - target.position[0]).powi(2) + (p[1] - target.position[1]).powi(2)).sqrt();
            assert!(miss < 0.05, "lands {miss:.3} m from the target");
            checked = true;
            break;
        }
    }
    assert!(checked, "no takeoff");
}

#[test]
fn the_settled_squat_reference_waits_for_the_jumper_to_land() {
    use cojump_core::task::reward::{RewardOptions, Term};
    // Zero actions: Robot J falls 0.2 m onto the board. In the literal reading the squat pays
    // from the first step (any pose below the 1.0 m start counts); by default nothing until
    // Robot J touches the board.
    let first_paid = |options: RewardOptions| {
        let mut s = EnvSettings::default();
        s.reward.options = options;
        let (mut env, params) = stage0(s, true);
        env.reset(&params).unwrap();
        let z = [0.0f32; 12];
        let mut contact_step = None;
        for k in 0..50 {
            let o = env.step(&z, &z).unwrap();
            let touching = {
                use cojump_core::backend::PhysicsBackend;
                env.backend().contacts(LAUNCHER).board.norm() > 1.0
            };
            if touching && contact_step.is_none() {
                contact_step = Some(k);
            }
            if o.terms_j.get(Term::Squat) > 0.0 {
                return (k, contact_step);
            }
        }
        panic!("the squat never paid")
    };
    let (paper, _) = first_paid(RewardOptions::paper());
    assert_eq!(paper, 0);
    let (ours, contact) = first_paid(RewardOptions::default());
    let contact = contact.expect("Robot J lands on the board");
    assert!(
        ours >= contact && ours > 2,
        "paid at {ours}, landed at {contact}"
    );
}
