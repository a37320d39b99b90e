//! The paper's curricula (core/src/task/curriculum.rs): transitions exactly at their thresholds,
//! monotone parameters, exact final values, disabled curricula, checkpoint round trips and the
//! transition log of a whole run.

use cojump_core::curriculum::*;
use cojump_core::CoreError;
use std::f64::consts::FRAC_PI_2;

fn stats(timesteps: u64, successes: u64) -> TrainingStats {
    TrainingStats {
        timesteps,
        successes,
        episodes: successes,
        samples: timesteps,
        stage_episodes: successes,
        stage_successes: successes,
    }
}

/// The paper's clocks (the code's defaults run on performance; see the tests at the end).
fn paper_target() -> TargetSettings {
    TargetSettings {
        schedule: PhaseSchedule::paper(),
        ..TargetSettings::default()
    }
}

/// The default target curriculum on the clock `schedule`.
fn target_on(schedule: PhaseSchedule) -> Result<TargetCurriculum, CoreError> {
    TargetCurriculum::new(TargetSettings {
        schedule,
        ..TargetSettings::default()
    })
}

/// Feeds one count at a time (the other counter fixed at 0) and returns the counts at which it
/// transitioned, checking each transition's bookkeeping.
fn transitions_by_count(c: &mut dyn Curriculum, counter: Counter, until: u64) -> Vec<u64> {
    let mut at = Vec::new();
    for n in 0..=until {
        let s = match counter {
            Counter::Timesteps => stats(n, 0),
            Counter::Successes => stats(0, n),
            Counter::Episodes | Counter::Samples => unreachable!("not used here"),
        };
        let before = c.stage();
        if let Some(t) = c.update(&s) {
            assert_eq!(t.curriculum, c.name());
            assert_eq!((t.from_stage, t.to_stage), (before, before + 1));
            assert_eq!(c.stage(), before + 1);
            assert_eq!((t.at_timesteps, t.at_successes), (s.timesteps, s.successes));
            assert!(t.description.starts_with(c.name()), "{}", t.description);
            at.push(n);
        } else {
            assert_eq!(c.stage(), before);
        }
    }
    at
}

fn params_of(c: &dyn Curriculum) -> TaskParams {
    let mut p = TaskParams::default();
    c.apply(&mut p);
    p
}

#[test]
fn gravity_steps_at_15k_20k_25k_timesteps() {
    let mut g = GravityCurriculum::new(GravitySettings::paper()).unwrap();
    assert_eq!(g.num_stages(), 4);
    assert_eq!(params_of(&g).gravity, 7.0);
    let mut seen = vec![g.gravity()];
    let mut at = Vec::new();
    for n in 0..=40_000 {
        if g.update(&stats(n, 0)).is_some() {
            at.push(n);
            seen.push(g.gravity());
        }
        // Successes never move it.
        assert!(g.update(&stats(n, 10 * n)).is_none());
    }
    assert_eq!(at, [15_000, 20_000, 25_000]);
    // Evenly spaced (2.81 / 3 = 0.9367) to the centimetre.
    assert_eq!(seen, [7.0, 7.94, 8.87, 9.81]);
    for (k, g) in seen.iter().enumerate() {
        assert!((g - (7.0 + 2.81 * k as f64 / 3.0)).abs() < 0.005);
    }
    assert!(seen.windows(2).all(|w| w[0] < w[1]));
    assert_eq!(params_of(&g).gravity, 9.81);
    assert!(g.is_complete());
}

#[test]
fn gravity_thresholds_count_from_its_start() {
    let mut g = GravityCurriculum::new(GravitySettings::paper()).unwrap();
    g.start(&stats(1_000, 0));
    assert!(g.update(&stats(15_999, 0)).is_none());
    assert!(g.update(&stats(16_000, 0)).is_some());
    // One stage per update even when the counter has jumped past several thresholds.
    assert!(g.update(&stats(90_000, 0)).is_some());
    assert!(g.update(&stats(90_000, 0)).is_some());
    assert!(g.update(&stats(90_000, 0)).is_none());
    assert_eq!(g.gravity(), 9.81);
}

#[test]
fn target_yaw_then_height() {
    let mut c = TargetCurriculum::new(paper_target()).unwrap();
    // 6 yaw phases of 15°, then 2 height phases of 0.1 m.
    assert_eq!(c.num_stages(), 9);
    let p = params_of(&c);
    assert_eq!(
        (p.target_yaw_max, p.target_height_min, p.target_height_max),
        (0.0, 0.8, 0.8)
    );
    let mut ranges = vec![c.ranges()];
    let mut at = Vec::new();
    for n in 0..=300_000 {
        if c.update(&stats(0, n)).is_some() {
            at.push(n);
            ranges.push(c.ranges());
        }
    }
    let expected_at: Vec<u64> = (1..=8).map(|k| 25_000 * k).collect();
    assert_eq!(at, expected_at);
    for (k, &(yaw, h)) in ranges.iter().enumerate() {
        let yaw_deg = 15.0 * k.min(6) as f64;
        assert!(
            (yaw - yaw_deg.to_radians()).abs() < 1e-12,
            "stage {k}: {yaw}"
        );
        let h_exp = 0.8 + 0.1 * k.saturating_sub(6) as f64;
        assert!((h - h_exp).abs() < 1e-12, "stage {k}: {h}");
    }
    assert!(ranges
        .windows(2)
        .all(|w| w[0].0 <= w[1].0 && w[0].1 <= w[1].1));
    let p = params_of(&c);
    assert_eq!(p.target_yaw_max, FRAC_PI_2);
    assert_eq!(p.target_height_max, 1.0);
    assert_eq!(p.target_height_min, 0.8);
}

#[test]
fn target_presets_for_js01() {
    for (s, h_max, stages) in [
        (TargetSettings::js01_setup(), 1.6, 1 + 6 + 8),
        (TargetSettings::js01_appendix(), 2.0, 1 + 6 + 12),
    ] {
        let mut c = TargetCurriculum::new(TargetSettings {
            schedule: PhaseSchedule::paper(),
            ..s
        })
        .unwrap();
        assert_eq!(c.num_stages(), stages);
        let mut n = 0;
        while !c.is_complete() {
            n += 25_000;
            assert!(c.update(&stats(0, n)).is_some());
        }
        assert_eq!(c.ranges(), (FRAC_PI_2, h_max));
    }
}

#[test]
fn target_later_phases_count_from_the_previous_transition() {
    let mut c = target_on(PhaseSchedule::successes(25_000, 10_000)).unwrap();
    // The trainer updates once per iteration: the first transition lands late, at 25 300.
    assert!(c.update(&stats(0, 24_900)).is_none());
    assert!(c.update(&stats(0, 25_300)).is_some());
    assert!(c.update(&stats(0, 35_299)).is_none());
    assert!(c.update(&stats(0, 35_300)).is_some());
}

#[test]
fn initialization_over_15_phases() {
    let paper = CurriculaSettings::paper().initialization;
    let mut c = InitializationCurriculum::new(paper).unwrap();
    assert_eq!(c.num_stages(), 16);
    assert_eq!(c.pose(), (1.0, 0.0));
    let mut poses = vec![c.pose()];
    let at = transitions_by_count(&mut c, Counter::Successes, 500_000);
    assert_eq!(at, (1..=15).map(|k| 25_000 * k).collect::<Vec<u64>>());
    // Replay to collect the poses.
    let mut r = InitializationCurriculum::new(paper).unwrap();
    for &n in &at {
        r.update(&stats(0, n)).unwrap();
        poses.push(r.pose());
    }
    for (k, &(h, o)) in poses.iter().enumerate() {
        let t = k as f64 / 15.0;
        assert!((h - (1.0 - 0.23 * t)).abs() < 1e-12, "stage {k}: {h}");
        assert!((o - t).abs() < 1e-15);
    }
    assert!(poses.windows(2).all(|w| w[1].0 < w[0].0 && w[1].1 > w[0].1));
    let p = params_of(&c);
    assert_eq!((p.init_height, p.init_orientation), (0.77, 1.0));
}

#[test]
fn delay_ramps_to_1_0_1_6() {
    let paper = CurriculaSettings::paper().delay;
    let mut c = DelayCurriculum::new(paper).unwrap();
    assert_eq!(c.range(), (0.0, 0.0));
    assert_eq!(c.num_stages(), 11);
    let at = transitions_by_count(&mut c, Counter::Successes, 400_000);
    assert_eq!(at, (1..=10).map(|k| 25_000 * k).collect::<Vec<u64>>());
    let p = params_of(&c);
    assert_eq!((p.settling_delay_min, p.settling_delay_max), (1.0, 1.6));

    let mut r = DelayCurriculum::new(paper).unwrap();
    let mut prev = r.range();
    for &n in &at {
        r.update(&stats(0, n)).unwrap();
        let now = r.range();
        assert!(now.0 > prev.0 && now.1 > prev.1 && now.0 <= now.1);
        prev = now;
    }
}

#[test]
fn flip_torque_decays_by_4_to_0() {
    let mut c = FlipCurriculum::new(FlipSettings {
        enabled: true,
        schedule: PhaseSchedule::paper(),
        ..FlipSettings::default()
    })
    .unwrap();
    assert_eq!(c.torque(), 120.0);
    assert_eq!(c.num_stages(), 31);
    let mut torques = vec![c.torque()];
    for n in 0..=1_000_000 {
        if c.update(&stats(0, n)).is_some() {
            assert_eq!(n % 25_000, 0);
            torques.push(c.torque());
        }
    }
    assert_eq!(torques.len(), 31);
    for (k, &t) in torques.iter().enumerate() {
        assert_eq!(t, 120.0 - 4.0 * k as f64);
    }
    assert_eq!(params_of(&c).flip_torque, 0.0);
}

#[test]
fn timestep_schedules_are_configurable() {
    // A user who reads the paper's numbers in another unit just changes counters and thresholds.
    let mut c = DelayCurriculum::new(DelaySettings {
        phases: 2,
        schedule: PhaseSchedule {
            counter: Counter::Timesteps,
            first: 100,
            every: 50,
            min_success_rate: 0.0,
        },
        ..DelaySettings::default()
    })
    .unwrap();
    assert_eq!(
        transitions_by_count(&mut c, Counter::Timesteps, 1_000),
        [100, 150]
    );
    let mut g = GravityCurriculum::new(GravitySettings {
        thresholds: vec![15_000 * 4096],
        values: vec![7.0, 9.81],
        ..GravitySettings::paper()
    })
    .unwrap();
    assert!(g.update(&stats(15_000 * 4096 - 1, 0)).is_none());
    assert!(g.update(&stats(15_000 * 4096, 0)).is_some());
}

#[test]
fn disabled_curricula_apply_their_final_values() {
    let mut set = CurriculumSet::new(CurriculaSettings::disabled()).unwrap();
    // Final values: the nominal task.
    assert_eq!(set.params(), TaskParams::default());
    let p = set.params();
    assert_eq!(p.gravity, 9.81);
    assert_eq!((p.target_yaw_max, p.target_height_max), (FRAC_PI_2, 1.0));
    assert_eq!((p.init_height, p.init_orientation), (0.77, 1.0));
    assert_eq!((p.settling_delay_min, p.settling_delay_max), (1.0, 1.6));
    assert_eq!(p.flip_torque, 0.0);
    for n in (0..2_000_000).step_by(1000) {
        assert!(set.update(&stats(n, n)).is_empty());
    }
    assert_eq!(set.params(), p);
    assert!(set.is_complete());
    assert_eq!(set.num_stages(), 0);

    // Switching one off leaves the others running; the flip assist is off by default (0 N·m).
    let mut s = CurriculaSettings::default();
    s.gravity.enabled = false;
    let set = CurriculumSet::new(s).unwrap();
    let p = set.params();
    assert_eq!(p.gravity, 9.81);
    assert_eq!(p.target_height_max, 0.8);
    assert_eq!(p.init_height, 1.0);
    assert_eq!(p.flip_torque, 0.0);
    // Sequential: with gravity off, the target curriculum is the one running.
    assert!(set.target().is_started());
    assert!(!set.initialization().is_started());
}

/// Why `validate` refuses the default settings spoiled by `spoil`.
fn refusal<S: Default>(spoil: fn(&mut S), validate: fn(&S) -> Result<(), CoreError>) -> CoreError {
    let mut s = S::default();
    spoil(&mut s);
    validate(&s).unwrap_err()
}

#[test]
fn invalid_settings_name_their_key() {
    let key = |e: CoreError| match e {
        CoreError::InvalidModel { element, .. } => element,
        other => panic!("{other:?}"),
    };
    let mut g = GravitySettings {
        thresholds: vec![20_000, 15_000, 25_000],
        ..GravitySettings::paper()
    };
    assert_eq!(
        key(g.validate().unwrap_err()),
        "curriculum.gravity.thresholds"
    );
    g.thresholds = vec![15_000];
    assert_eq!(key(g.validate().unwrap_err()), "curriculum.gravity.values");
    // One bad field each, on otherwise default settings.
    let target = |spoil: fn(&mut TargetSettings)| key(refusal(spoil, TargetSettings::validate));
    let init = |spoil| key(refusal(spoil, InitializationSettings::validate));
    let delay = |spoil| key(refusal(spoil, DelaySettings::validate));
    let flip = |spoil| key(refusal(spoil, FlipSettings::validate));
    for (got, want) in [
        (
            target(|t| t.height_max = 0.5),
            "curriculum.target.height_max",
        ),
        (
            target(|t| t.yaw_step_deg = 0.0),
            "curriculum.target.yaw_step_deg",
        ),
        (
            target(|t| t.yaw_max_deg = 270.0),
            "curriculum.target.yaw_max_deg",
        ),
        (init(|i| i.phases = 0), "curriculum.initialization.phases"),
        (delay(|d| d.final_min = 2.0), "curriculum.delay.final_min"),
        (
            flip(|f| f.schedule = PhaseSchedule::successes(0, 0)),
            "curriculum.flip.schedule.every",
        ),
    ] {
        assert_eq!(got, want);
    }
    let mut all = CurriculaSettings::default();
    all.delay.final_max = f64::NAN;
    assert_eq!(
        key(CurriculumSet::new(all).unwrap_err()),
        "curriculum.delay.final_max"
    );
    CurriculaSettings::default().validate().unwrap();
}

/// Successes per timestep in the simulated run: none until gravity has helped, then 10 per step
/// (a few hundred of 4096 envs finishing an episode each step, most of them successfully).
fn run_stats(t: u64) -> TrainingStats {
    stats(t, 10 * t.saturating_sub(10_000))
}

fn run(set: &mut CurriculumSet, from: u64, to: u64, step: u64) -> Vec<Transition> {
    let mut log = Vec::new();
    let mut t = from;
    while t <= to {
        log.extend(set.update(&run_stats(t)));
        t += step;
    }
    log
}

fn full_settings() -> CurriculaSettings {
    let mut s = CurriculaSettings::paper();
    s.flip.enabled = true;
    s
}

/// The expected log: gravity at 15k/20k/25k timesteps, then each success-driven curriculum in
/// turn, 25k successes (2500 timesteps at 10 per step) per phase, from the previous transition.
fn expected_log() -> Vec<(&'static str, usize, u64)> {
    let mut log = vec![
        ("gravity", 1, 15_000),
        ("gravity", 2, 20_000),
        ("gravity", 3, 25_000),
    ];
    let mut t = 25_000;
    for (name, phases) in [
        ("target", 8),
        ("initialization", 15),
        ("delay", 10),
        ("flip", 30),
    ] {
        for k in 1..=phases {
            t += 2_500;
            log.push((name, k, t));
        }
    }
    log
}

#[test]
fn full_run_to_ten_million_steps() {
    let mut set = CurriculumSet::new(full_settings()).unwrap();
    assert_eq!(set.num_stages(), 3 + 8 + 15 + 10 + 30);
    let start = set.params();
    assert_eq!(start.gravity, 7.0);
    assert_eq!((start.target_yaw_max, start.target_height_max), (0.0, 0.8));
    assert_eq!((start.init_height, start.init_orientation), (1.0, 0.0));
    assert_eq!(
        (start.settling_delay_min, start.settling_delay_max),
        (0.0, 0.0)
    );
    assert_eq!(start.flip_torque, 120.0);

    let mut log = Vec::new();
    let mut prev = set.params();
    for t in 0..=10_000_000 {
        let ts = set.update(&run_stats(t));
        assert!(ts.len() <= 1);
        if !ts.is_empty() {
            let p = set.params();
            // Every parameter moves towards the nominal task only.
            assert!(p.gravity >= prev.gravity);
            assert!(p.target_yaw_max >= prev.target_yaw_max);
            assert!(p.target_height_max >= prev.target_height_max);
            assert!(p.init_height <= prev.init_height);
            assert!(p.init_orientation >= prev.init_orientation);
            assert!(p.settling_delay_min >= prev.settling_delay_min);
            assert!(p.settling_delay_max >= prev.settling_delay_max);
            assert!(p.flip_torque <= prev.flip_torque);
            prev = p;
        }
        log.extend(ts);
    }
    let got: Vec<(&str, usize, u64)> = log
        .iter()
        .map(|t| (t.curriculum.as_str(), t.to_stage, t.at_timesteps))
        .collect();
    assert_eq!(got, expected_log());
    for t in &log {
        assert_eq!(t.at_successes, run_stats(t.at_timesteps).successes);
    }
    assert!(set.is_complete());
    assert_eq!(set.stage(), set.num_stages());
    let end = set.params();
    assert_eq!(end, TaskParams::default());
    assert!(set.describe().contains("9.81 m/s²"), "{}", set.describe());
}

#[test]
fn parallel_mode_runs_all_from_the_start() {
    let mut s = full_settings();
    s.sequential = false;
    let mut set = CurriculumSet::new(s).unwrap();
    let log = run(&mut set, 0, 12_500, 1);
    // 25k successes at t = 12 500: every success-driven curriculum advances at once.
    let names: Vec<&str> = log.iter().map(|t| t.curriculum.as_str()).collect();
    assert_eq!(names, ["target", "initialization", "delay", "flip"]);
    assert!(log.iter().all(|t| t.at_timesteps == 12_500));
}

#[test]
fn checkpoint_round_trip_resumes_identically() {
    // Stop mid-way (inside the initialization curriculum), checkpoint through JSON, resume.
    let mut a = CurriculumSet::new(full_settings()).unwrap();
    let mut log_a = run(&mut a, 0, 60_000, 16);
    let json = serde_json::to_string(&a).unwrap();
    let mut b: CurriculumSet = serde_json::from_str(&json).unwrap();
    b.validate().unwrap();
    assert_eq!(a, b);
    assert_eq!(a.params(), b.params());
    assert_eq!(a.describe(), b.describe());
    assert!(a.initialization().is_started() && !a.initialization().is_complete());
    let mut log_b = log_a.clone();
    log_a.extend(run(&mut a, 60_016, 400_000, 16));
    log_b.extend(run(&mut b, 60_016, 400_000, 16));
    assert_eq!(log_a, log_b);
    assert_eq!(a, b);
    // And the same as never having stopped.
    let mut c = CurriculumSet::new(full_settings()).unwrap();
    assert_eq!(run(&mut c, 0, 400_000, 16), log_a);
    assert!(c.is_complete());

    // Settings load from partial files and reject unknown keys.
    let s: CurriculaSettings =
        serde_json::from_str(r#"{"target": {"height_max": 1.6}, "flip": {"enabled": true}}"#)
            .unwrap();
    assert_eq!(s.target, TargetSettings::js01_setup());
    assert!(s.flip.enabled && s.gravity == GravitySettings::default());
    assert!(serde_json::from_str::<CurriculaSettings>(r#"{"gravity": {"treshold": []}}"#).is_err());
    // A single curriculum's state round-trips too.
    let mut g = GravityCurriculum::new(GravitySettings::paper()).unwrap();
    g.update(&stats(15_000, 0)).unwrap();
    let g2: GravityCurriculum = serde_json::from_str(&serde_json::to_string(&g).unwrap()).unwrap();
    assert_eq!(g, g2);
    assert_eq!(g2.stage(), 1);
}

#[test]
fn describe_for_progress_bars() {
    let set = CurriculumSet::new(CurriculaSettings::default()).unwrap();
    let d = set.describe();
    assert!(d.starts_with("gravity 0/3: 7.00 m/s²"), "{d}");
    assert!(d.contains("target: waiting"), "{d}");
    assert!(d.contains("flip: off (0.0 N·m)"), "{d}");
}

/// Statistics after `episodes` finished episodes of which `successes` succeeded, every one
/// begun at the stage it ended in.
fn ep_stats(episodes: u64, successes: u64) -> TrainingStats {
    TrainingStats {
        timesteps: episodes,
        successes,
        episodes,
        samples: 128 * episodes,
        stage_episodes: episodes,
        stage_successes: successes,
    }
}

#[test]
fn a_block_judges_only_episodes_begun_at_its_stage() {
    let mut c = target_on(PhaseSchedule::performance(100, 0.5)).unwrap();
    let mut s = TrainingStats::default();
    for _ in 0..100 {
        s.count_episode(true, true);
    }
    let t = c.update(&s).expect("a full block at 100 %");
    assert_eq!(t.to_stage, 1);
    // The episodes in flight at the transition end next, all successes: begun at stage 0,
    // they count overall but not for stage 1's block.
    for _ in 0..300 {
        s.count_episode(true, false);
    }
    assert_eq!((s.episodes, s.successes), (400, 400));
    assert_eq!((s.stage_episodes, s.stage_successes), (100, 100));
    assert!(c.update(&s).is_none(), "stale successes advanced the stage");
    // Stage 1's own episodes: 99 do not fill the block, the 100th (49 % success) fails it,
    // and a new block starts.
    for k in 0..100 {
        s.count_episode(k < 49, true);
        let moved = c.update(&s);
        assert!(moved.is_none(), "episode {k}");
    }
    assert_eq!(c.last_block_rate(), Some(0.49));
    for k in 0..100 {
        s.count_episode(k < 50, true);
        if k < 99 {
            assert!(c.update(&s).is_none());
        }
    }
    assert_eq!(c.update(&s).map(|t| t.to_stage), Some(2));
    assert_eq!(c.last_block_rate(), Some(0.5));
}

#[test]
fn count_episode_keeps_the_stage_counts_within_the_overall_ones() {
    let mut s = TrainingStats::default();
    for k in 0u64..1000 {
        s.count_episode(k % 3 == 0, k % 7 != 0);
        assert!(s.stage_episodes <= s.episodes && s.stage_successes <= s.successes);
        assert!(s.stage_successes <= s.stage_episodes && s.successes <= s.episodes);
    }
    assert_eq!(s.episodes, 1000);
    assert_eq!(s.successes, 334);
    assert_eq!(s.stage_episodes, 1000 - 143);
}

#[test]
fn performance_clock_advances_on_a_full_block_at_the_rate() {
    let mut c = target_on(PhaseSchedule::performance(100, 0.7)).unwrap();
    // A block of 100 episodes at 69 % does not advance, and starts the next block.
    assert!(c.update(&ep_stats(99, 99)).is_none(), "block not full");
    assert!(c.update(&ep_stats(100, 69)).is_none());
    assert_eq!(c.stage(), 0);
    assert_eq!(c.last_block_rate(), Some(0.69));
    // The next block counts from there: 100 more episodes, 70 of them successes.
    assert!(
        c.update(&ep_stats(199, 168)).is_none(),
        "second block not full"
    );
    let t = c
        .update(&ep_stats(200, 139))
        .expect("70 % of the second block");
    assert_eq!((t.from_stage, t.to_stage), (0, 1));
    assert_eq!(c.last_block_rate(), Some(0.7));
    // After a transition a new block starts: the good episodes before it do not count.
    assert!(c.update(&ep_stats(299, 238)).is_none());
    assert!(c.update(&ep_stats(300, 239)).is_some());
    assert!(c.clock().contains("70 % of 100 episodes"), "{}", c.clock());
}

#[test]
fn performance_clock_is_independent_of_the_env_count() {
    // The same episode outcomes (80 % successes) finished 8 or 64 per batch step: the whole
    // sequence completes after the same number of episodes, 256 per stage, although the
    // batch steps (the paper's clock) differ eightfold.
    let done_after = |batch: u64| {
        let mut set = CurriculumSet::new(CurriculaSettings::default()).unwrap();
        let (mut e, mut s, mut t) = (0u64, 0u64, 0u64);
        while !set.is_complete() {
            for _ in 0..batch {
                s += u64::from((e * 7919) % 10 < 8);
                e += 1;
            }
            t += 1;
            set.update(&TrainingStats {
                timesteps: t,
                successes: s,
                episodes: e,
                samples: t * 128,
                stage_episodes: e,
                stage_successes: s,
            });
            assert!(t < 100_000);
        }
        (e, t, set.num_stages())
    };
    let (e8, t8, n) = done_after(8);
    let (e64, t64, _) = done_after(64);
    assert_eq!(n, 3 + 8 + 15 + 10);
    assert_eq!(e8, 256 * n as u64);
    assert_eq!(e64, e8);
    assert_eq!(t8, 8 * t64);
}

#[test]
fn gravity_on_the_schedule_clock() {
    let mut g = GravityCurriculum::new(GravitySettings {
        schedule: PhaseSchedule::performance(10, 0.5),
        ..GravitySettings::default()
    })
    .unwrap();
    assert_eq!(g.settings().clock, GravityClock::Schedule);
    // A million timesteps without successes do not move it.
    assert!(g
        .update(&TrainingStats {
            timesteps: 1_000_000,
            ..ep_stats(10, 4)
        })
        .is_none());
    assert_eq!(g.gravity(), 7.0);
    assert!(g.update(&ep_stats(20, 9)).is_some());
    assert_eq!(g.gravity(), 7.94);
    assert!(g.update(&ep_stats(30, 14)).is_some());
    assert!(g.update(&ep_stats(40, 19)).is_some());
    assert_eq!(g.gravity(), 9.81);
    assert!(g.is_complete());
    assert!(g.update(&ep_stats(1000, 1000)).is_none());
}

#[test]
fn paper_clock_in_samples_does_not_depend_on_the_env_count() {
    // 61.44 M samples = 15k timesteps at the paper's 4096 envs = 480k timesteps at 128.
    let mut g = GravityCurriculum::new(GravitySettings {
        counter: Counter::Samples,
        thresholds: vec![61_440_000, 81_920_000, 102_400_000],
        ..GravitySettings::paper()
    })
    .unwrap();
    let at = |envs: u64, t: u64| TrainingStats {
        timesteps: t,
        samples: envs * t,
        ..TrainingStats::default()
    };
    assert!(g.update(&at(128, 479_999)).is_none());
    assert!(g.update(&at(128, 480_000)).is_some());
    let mut h = GravityCurriculum::new(g.settings().clone()).unwrap();
    assert!(h.update(&at(4096, 14_999)).is_none());
    assert!(h.update(&at(4096, 15_000)).is_some());
}

#[test]
fn performance_schedule_settings_are_checked() {
    let bad = |s: PhaseSchedule| target_on(s).unwrap_err().to_string();
    assert!(bad(PhaseSchedule {
        first: 0,
        ..PhaseSchedule::performance(10, 0.5)
    })
    .contains("first"));
    assert!(bad(PhaseSchedule::performance(10, 1.5)).contains("min_success_rate"));
    assert!(bad(PhaseSchedule::performance(10, f64::NAN)).contains("min_success_rate"));
}
