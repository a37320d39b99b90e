//! Evaluation metrics: hand-built episodes with known answers, aggregates, table, JSON.

use cojump_core::metrics::{
    mean_abs_power, Aggregate, Ending, EpisodeAccumulator, EpisodeMetrics, JointState, Outcome,
    Stat, StepInput, JOINTS_PER_ROBOT,
};

const M: usize = JOINTS_PER_ROBOT;

/// A step with both robots' joints at the given torques and velocities.
fn step<'a>(
    h_j: f64,
    h_l: f64,
    xy: [f64; 2],
    (tau_l, qd_l): (&'a [f64], &'a [f64]),
    (tau_j, qd_j): (&'a [f64], &'a [f64]),
    dt: f64,
) -> StepInput<'a> {
    StepInput {
        jumper_height: h_j,
        launcher_height: h_l,
        jumper_xy: xy,
        target_xy: [1.0, 0.5],
        success: false,
        touchdown: false,
        launch_dir: [1.0, 0.0],
        jumper_took_off: false,
        ending: None,
        jumper_came_down: false,
        launcher: JointState {
            tau: tau_l,
            qd: qd_l,
        },
        jumper: JointState {
            tau: tau_j,
            qd: qd_j,
        },
        dt,
    }
}

#[test]
fn power_formula() {
    let tau = [1.0, -2.0, 3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let qd = [2.0, 2.0, -1.0, 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    // |2| + |−4| + |−3| = 9 over 12 joints.
    assert_eq!(mean_abs_power(&tau, &qd), 0.75);
    assert_eq!(mean_abs_power(&[], &[]), 0.0);
}

#[test]
fn constant_power_episode_gives_that_power() {
    let tau_l = [2.0; M];
    let qd_l = [-3.0; M]; // |τ q̇| = 6 W on every joint
    let tau_j: Vec<f64> = (0..M)
        .map(|i| if i % 2 == 0 { 0.5 } else { -0.5 })
        .collect();
    let qd_j = [4.0; M]; // 2 W
    for dt in [1.0 / 64.0, 0.02, 0.005] {
        let mut acc = EpisodeAccumulator::new();
        for _ in 0..250 {
            acc.step(&step(
                0.6,
                0.4,
                [0.0; 2],
                (&tau_l, &qd_l),
                (&tau_j, &qd_j),
                dt,
            ))
            .unwrap();
        }
        let m = acc.finish();
        if dt == 1.0 / 64.0 {
            // Power-of-two steps: every sum is exact.
            assert_eq!(m.power_launcher, 6.0);
            assert_eq!(m.power_jumper, 2.0);
        }
        assert!((m.power_launcher - 6.0).abs() < 1e-12);
        assert!((m.power_jumper - 2.0).abs() < 1e-12);
        assert!((m.mean_height_diff - 0.2).abs() < 1e-12);
        assert_eq!(m.steps, 250);
        assert!((m.duration - 250.0 * dt).abs() < 1e-12);
    }
}

#[test]
fn power_is_time_weighted() {
    let z = [0.0; M];
    let one = [1.0; M];
    let two = [2.0; M];
    let mut acc = EpisodeAccumulator::new();
    // 1 W for 0.25 s, then 4 W for 0.75 s → 3.25 W.
    acc.step(&step(0.0, 0.0, [0.0; 2], (&one, &one), (&z, &z), 0.25))
        .unwrap();
    acc.step(&step(0.0, 0.0, [0.0; 2], (&two, &two), (&z, &z), 0.75))
        .unwrap();
    let m = acc.finish();
    assert_eq!(m.power_launcher, 3.25);
    assert_eq!(m.power_jumper, 0.0);
}

#[test]
fn parabola_jump_gives_the_right_peaks() {
    // h_J(t) = h0 + v t − g t²/2 sampled at dt = 1/500 s; the peak t* = v/g = 0.5 s lies on a
    // sample (step 250), so the sampled maximum is exact: h0 + v²/(2g).
    let (h0, v, g, dt) = (0.55, 4.905, 9.81, 1.0 / 500.0);
    let h_l = 0.30;
    let z = [0.0; M];
    let mut acc = EpisodeAccumulator::new();
    let n = 501;
    let mut direct_max = f64::NEG_INFINITY;
    let mut direct_mean = 0.0;
    for k in 0..n {
        let t = k as f64 * dt;
        let h = h0 + v * t - 0.5 * g * t * t;
        direct_max = f64::max(direct_max, h);
        direct_mean += (h - h_l) / n as f64;
        acc.step(&step(h, h_l, [0.0; 2], (&z, &z), (&z, &z), dt))
            .unwrap();
    }
    let m = acc.finish();
    let peak = h0 + v * v / (2.0 * g);
    assert!(
        (m.peak_jumper_height - peak).abs() < 1e-12,
        "{}",
        m.peak_jumper_height
    );
    assert_eq!(m.peak_jumper_height, direct_max);
    assert!((m.peak_height_diff - (peak - h_l)).abs() < 1e-12);
    // Mean of the instantaneous difference (equal dt: the arithmetic mean of samples).
    assert!((m.mean_height_diff - direct_mean).abs() < 1e-12);
    // ≈ the continuous time average h0 + v T/2 − g T²/6 − h_L over T = 1 s.
    assert!((m.mean_height_diff - (h0 + v / 2.0 - g / 6.0 - h_l)).abs() < 5e-3);
}

#[test]
fn touchdown_error_exact_and_first_touchdown_counts() {
    let z = [0.0; M];
    let mut acc = EpisodeAccumulator::new();
    acc.step(&step(1.0, 0.3, [9.0, 9.0], (&z, &z), (&z, &z), 0.02))
        .unwrap();
    // Target (1, 0.5); touchdown at (4, 4.5): a 3-4-5 triangle.
    let mut s = step(0.8, 0.3, [4.0, 4.5], (&z, &z), (&z, &z), 0.02);
    s.touchdown = true;
    acc.step(&s).unwrap();
    // A bounce later does not overwrite the first touchdown.
    let mut s2 = step(0.8, 0.3, [1.0, 0.5], (&z, &z), (&z, &z), 0.02);
    s2.touchdown = true;
    s2.success = true;
    acc.step(&s2).unwrap();
    acc.step(&step(0.8, 0.3, [1.0, 0.5], (&z, &z), (&z, &z), 0.02))
        .unwrap();
    let m = acc.finish();
    assert_eq!(m.target_error, Some(5.0));
    assert!(m.success, "success latches");

    acc.reset();
    acc.step(&step(0.8, 0.3, [1.0, 0.5], (&z, &z), (&z, &z), 0.02))
        .unwrap();
    let m = acc.finish();
    assert_eq!(m.target_error, None);
    assert!(!m.success);
}

#[test]
fn bad_steps_are_rejected_and_add_nothing() {
    let z = [0.0; M];
    let short = [0.0; 11];
    let mut acc = EpisodeAccumulator::new();
    assert!(acc
        .step(&step(0.5, 0.3, [0.0; 2], (&z, &short), (&z, &z), 0.02))
        .is_err());
    assert!(acc
        .step(&step(f64::NAN, 0.3, [0.0; 2], (&z, &z), (&z, &z), 0.02))
        .is_err());
    assert!(acc
        .step(&step(0.5, 0.3, [0.0; 2], (&z, &z), (&z, &z), 0.0))
        .is_err());
    let mut nan = [0.0; M];
    nan[3] = f64::INFINITY;
    assert!(acc
        .step(&step(0.5, 0.3, [0.0; 2], (&z, &z), (&nan, &z), 0.02))
        .is_err());
    assert_eq!(acc.steps(), 0);
    let m = acc.finish();
    assert!(m.mean_height_diff.is_nan() && m.power_jumper.is_nan());
}

#[test]
fn accumulator_allocates_nothing() {
    // The accumulator is plain data (no heap buffer): being `Copy` proves it owns no
    // allocation, so `step` cannot allocate or grow anything.
    fn assert_copy<T: Copy>() {}
    assert_copy::<EpisodeAccumulator>();
    assert_copy::<StepInput<'static>>();
    assert!(std::mem::size_of::<EpisodeAccumulator>() <= 128);
    // The caller's buffers are only read: their capacities are unchanged by a long episode.
    let tau = vec![1.0; M];
    let qd = vec![1.0; M];
    let (ct, cq) = (tau.capacity(), qd.capacity());
    let mut acc = EpisodeAccumulator::new();
    for _ in 0..10_000 {
        acc.step(&step(0.5, 0.3, [0.0; 2], (&tau, &qd), (&tau, &qd), 0.02))
            .unwrap();
    }
    assert_eq!((tau.capacity(), qd.capacity()), (ct, cq));
}

fn episode(success: bool, h: f64, eps: Option<f64>, p: f64) -> EpisodeMetrics {
    EpisodeMetrics {
        success,
        mean_height_diff: h,
        peak_height_diff: h + 0.1,
        target_error: eps,
        peak_jumper_height: h + 0.5,
        power_launcher: p,
        power_jumper: p / 10.0,
        duration: 5.0,
        steps: 250,
        landing_offset: eps.map(|e| [e, 0.0]),
        outcome: if success {
            Outcome::Success
        } else {
            Outcome::NoJump
        },
        ending: Some(Ending::TimeOut),
    }
}

fn direct_mean_std(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n;
    (mean, var.sqrt())
}

#[test]
fn episodes_without_touchdown_skip_eps_but_count_for_success() {
    let eps = [
        episode(true, 0.5, Some(0.2), 50.0),
        episode(false, 0.1, None, 80.0),
        episode(true, 0.7, Some(0.4), 60.0),
        episode(false, 0.2, None, 10.0),
    ];
    let a = Aggregate::from_episodes(&eps);
    assert_eq!(a.episodes, 4);
    assert_eq!(a.success_rate.n, 4);
    assert_eq!(a.success_rate.mean, 0.5);
    assert_eq!(a.success_rate.std, 0.5); // √(p (1 − p))
    assert_eq!(a.target_error.n, 2);
    assert!((a.target_error.mean - 0.3).abs() < 1e-15);
    assert!((a.target_error.std - 0.1).abs() < 1e-15);
    let (m, s) = direct_mean_std(&[50.0, 80.0, 60.0, 10.0]);
    assert!((a.power_launcher.mean - m).abs() < 1e-12);
    assert!((a.power_launcher.std - s).abs() < 1e-12);
    assert_eq!(a.mean_height_diff.n, 4);

    // No touchdown at all: ε_xy empty, printed n/a; the rest is fine.
    let none = Aggregate::from_episodes(&[episode(false, 0.1, None, 1.0)]);
    assert_eq!(none.target_error.n, 0);
    assert!(none.target_error.mean.is_nan());
    assert!(none.table_row("x", 0.9).contains("n/a"));
}

#[test]
fn std_over_seeds_matches_a_direct_computation() {
    // 10 seeds with different episode counts, success rates and errors.
    let mut per_seed = Vec::new();
    let mut seed_success = Vec::new();
    let mut seed_eps = Vec::new();
    let mut seed_power = Vec::new();
    for k in 0..10 {
        let n = 5 + k;
        let eps: Vec<EpisodeMetrics> = (0..n)
            .map(|i| {
                let td = if (i + k) % 3 == 0 {
                    None
                } else {
                    Some(0.1 * (i as f64) + 0.01 * k as f64)
                };
                episode(
                    i % (k + 2) != 0,
                    0.3 + 0.05 * i as f64,
                    td,
                    10.0 * k as f64 + i as f64,
                )
            })
            .collect();
        let succ = eps.iter().filter(|e| e.success).count() as f64 / n as f64;
        let tds: Vec<f64> = eps.iter().filter_map(|e| e.target_error).collect();
        let pw: Vec<f64> = eps.iter().map(|e| e.power_launcher).collect();
        seed_success.push(succ);
        seed_eps.push(direct_mean_std(&tds).0);
        seed_power.push(direct_mean_std(&pw).0);
        per_seed.push(Aggregate::from_episodes(&eps));
    }
    let all = Aggregate::over_seeds(&per_seed);
    assert_eq!(all.episodes, (5..15).sum::<usize>());
    for (stat, direct) in [
        (all.success_rate, direct_mean_std(&seed_success)),
        (all.target_error, direct_mean_std(&seed_eps)),
        (all.power_launcher, direct_mean_std(&seed_power)),
    ] {
        assert_eq!(stat.n, 10);
        assert!(
            (stat.mean - direct.0).abs() < 1e-12,
            "{stat:?} vs {direct:?}"
        );
        assert!(
            (stat.std - direct.1).abs() < 1e-12,
            "{stat:?} vs {direct:?}"
        );
    }
    // Bessel version.
    let s = all.power_launcher;
    assert!((s.sample_std() - s.std * (10.0f64 / 9.0).sqrt()).abs() < 1e-12);

    // A seed without any touchdown is skipped for ε_xy only.
    per_seed.push(Aggregate::from_episodes(&[episode(true, 0.5, None, 5.0)]));
    let all = Aggregate::over_seeds(&per_seed);
    assert_eq!(all.target_error.n, 10);
    assert_eq!(all.success_rate.n, 11);
}

#[test]
fn stat_of_known_values() {
    let s = Stat::of([2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
    assert_eq!((s.mean, s.std, s.n), (5.0, 2.0, 8));
    let s = Stat::of([1.0, f64::NAN, 3.0]);
    assert_eq!((s.mean, s.std, s.n), (2.0, 1.0, 2));
    assert_eq!(Stat::of([]).n, 0);
    assert!(Stat::of([1.0]).sample_std().is_nan());
}

#[test]
fn table_row_prints_the_paper_columns() {
    let eps = [
        episode(true, 0.5, Some(0.2), 50.0),
        episode(false, 0.7, Some(0.4), 70.0),
    ];
    let a = Aggregate::from_episodes(&eps);
    let row = a.table_row("Ours", 0.9);
    assert_eq!(
        row,
        "| Ours | 0.90 | 50.00 ± 50.00 | 0.60 ± 0.10 | 0.30 ± 0.10 | 1.10 ± 0.10 \
         | 60.00 ± 10.00 | 6.00 ± 1.00 |"
    );
    let header = Aggregate::table_header();
    assert_eq!(header.matches('|').count(), row.matches('|').count());
}

#[test]
fn metrics_serde_json() {
    let eps = [
        episode(true, 0.5, Some(0.25), 50.0),
        episode(false, 0.75, None, 70.0),
    ];
    let json = serde_json::to_string(&eps[1]).unwrap();
    assert!(json.contains("\"target_error\":null"), "{json}");
    let back: EpisodeMetrics = serde_json::from_str(&json).unwrap();
    assert_eq!(back, eps[1]);

    let a = Aggregate::from_episodes(&eps);
    let back: Aggregate = serde_json::from_str(&serde_json::to_string(&a).unwrap()).unwrap();
    assert_eq!(back, a);

    // Empty stats (NaN) are written as null and read back as NaN.
    let none = Aggregate::from_episodes(&[episode(false, 0.5, None, 1.0)]);
    let json = serde_json::to_string(&none).unwrap();
    let back: Aggregate = serde_json::from_str(&json).unwrap();
    assert!(back.target_error.mean.is_nan() && back.target_error.std.is_nan());
    assert_eq!(back.target_error.n, 0);
    assert_eq!(back.power_launcher, none.power_launcher);

    // The outcome is written by its name; a record of an older build, without the outcome
    // fields, reads with none (no jump, no ending, no offset).
    for o in Outcome::ALL {
        assert_eq!(
            serde_json::to_string(&o).unwrap(),
            format!("\"{}\"", o.name())
        );
    }
    let mut v: serde_json::Value = serde_json::to_value(eps[0]).unwrap();
    assert_eq!(v["outcome"], "success");
    for k in ["outcome", "ending", "landing_offset"] {
        v.as_object_mut().unwrap().remove(k);
    }
    let older: EpisodeMetrics = serde_json::from_value(v).unwrap();
    assert_eq!(
        (older.outcome, older.ending, older.landing_offset),
        (Outcome::NoJump, None, None)
    );
    let mut v: serde_json::Value = serde_json::to_value(a).unwrap();
    for k in ["outcomes", "landing_along", "landing_across"] {
        v.as_object_mut().unwrap().remove(k);
    }
    let older: Aggregate = serde_json::from_value(v).unwrap();
    assert_eq!(older.outcomes.missed_long.n, 0);

    // An empty episode (no steps) round-trips too.
    let empty = EpisodeAccumulator::new().finish();
    let back: EpisodeMetrics =
        serde_json::from_str(&serde_json::to_string(&empty).unwrap()).unwrap();
    assert!(back.power_jumper.is_nan() && back.steps == 0);
}

/// A step at `xy` with the target at `target` and the launch direction `dir`.
fn aimed<'a>(xy: [f64; 2], target: [f64; 2], dir: [f64; 2], z: &'a [f64]) -> StepInput<'a> {
    let mut s = step(0.8, 0.3, xy, (z, z), (z, z), 0.02);
    s.target_xy = target;
    s.launch_dir = dir;
    s
}

proptest::proptest! {
    /// The landing offset is the first touchdown's point in the launch frame, whatever the
    /// direction's length, and the outcome follows from it.
    #[test]
    fn landing_offset_is_the_touchdown_in_the_launch_frame(
        theta in -std::f64::consts::PI..std::f64::consts::PI,
        along in -2.0..2.0f64,
        across in -2.0..2.0f64,
        tx in -3.0..3.0f64,
        ty in -3.0..3.0f64,
        scale in 0.1..10.0f64,
        tol in 0.05..1.0f64,
    ) {
        let z = [0.0; M];
        let u = [theta.cos(), theta.sin()];
        let p = [tx + along * u[0] - across * u[1], ty + along * u[1] + across * u[0]];
        let dir = [scale * u[0], scale * u[1]];
        let mut acc = EpisodeAccumulator::with_tolerance(tol);
        acc.step(&aimed([0.0, 0.0], [tx, ty], dir, &z)).unwrap();
        let mut takeoff = aimed([0.5, 0.0], [tx, ty], dir, &z);
        takeoff.jumper_took_off = true;
        acc.step(&takeoff).unwrap();
        let mut td = aimed(p, [tx, ty], dir, &z);
        td.touchdown = true;
        td.jumper_took_off = true;
        acc.step(&td).unwrap();
        let m = acc.finish();
        let [a, c] = m.landing_offset.unwrap();
        proptest::prop_assert!((a - along).abs() < 1e-9 && (c - across).abs() < 1e-9);
        proptest::prop_assert!((m.target_error.unwrap() - along.hypot(across)).abs() < 1e-9);
        let want = if along.hypot(across) < tol {
            Outcome::LandedFailed
        } else if across.abs() > along.abs() {
            Outcome::MissedWide
        } else if along > 0.0 {
            Outcome::MissedLong
        } else {
            Outcome::MissedShort
        };
        proptest::prop_assert_eq!(m.outcome, want);
    }

    /// Over any mix of episodes, the success rate and the failed outcomes' shares sum to 1,
    /// and so do the endings' (over the episodes that ended); over seeds, each share is the
    /// mean of the per-seed shares.
    #[test]
    fn outcome_shares_partition_the_episodes(
        seeds in proptest::collection::vec(
            proptest::collection::vec((0usize..7, proptest::option::of(0usize..4)), 1..40),
            1..5,
        ),
    ) {
        let mut per_seed = Vec::new();
        for eps in &seeds {
            let episodes: Vec<EpisodeMetrics> = eps
                .iter()
                .map(|&(o, e)| {
                    let mut m = episode(o == 0, 0.2, None, 10.0);
                    m.outcome = Outcome::ALL[o];
                    m.ending = e.map(|k| Ending::ALL[k]);
                    m
                })
                .collect();
            let a = Aggregate::from_episodes(&episodes);
            let r = a.outcomes;
            let sum: f64 = a.success_rate.mean
                + r.outcome_shares().iter().map(|(_, s)| s.mean).sum::<f64>();
            proptest::prop_assert!((sum - 1.0).abs() < 1e-12, "outcomes sum to {}", sum);
            let ended = eps.iter().filter(|(_, e)| e.is_some()).count();
            if ended > 0 {
                let sum: f64 = r.ending_shares().iter().map(|(_, s)| s.mean).sum();
                proptest::prop_assert!((sum - 1.0).abs() < 1e-12, "endings sum to {}", sum);
            }
            let long = eps.iter().filter(|(o, _)| *o == 3).count() as f64 / eps.len() as f64;
            proptest::prop_assert!((r.missed_long.mean - long).abs() < 1e-12);
            per_seed.push(a);
        }
        let over = Aggregate::over_seeds(&per_seed);
        let mean = per_seed.iter().map(|a| a.outcomes.no_jump.mean).sum::<f64>()
            / per_seed.len() as f64;
        proptest::prop_assert!((over.outcomes.no_jump.mean - mean).abs() < 1e-12);
        proptest::prop_assert_eq!(over.outcomes.no_jump.n, per_seed.len());
    }
}

#[test]
fn outcomes_are_classified_in_order() {
    let c = Outcome::classify;
    // Success first, whatever the rest says; then no takeoff; then no landing.
    assert_eq!(c(true, true, Some([3.0, 0.0]), 0.4), Outcome::Success);
    assert_eq!(c(false, false, Some([0.0, 0.0]), 0.4), Outcome::NoJump);
    assert_eq!(c(false, true, None, 0.4), Outcome::NoLanding);
    assert_eq!(c(false, true, Some([0.2, 0.2]), 0.4), Outcome::LandedFailed);
    // hypot(0.2, 0.2) = 0.28: a miss under a tighter tolerance.
    assert_eq!(c(false, true, Some([0.2, 0.19]), 0.25), Outcome::MissedLong);
    assert_eq!(c(false, true, Some([-0.5, 0.1]), 0.4), Outcome::MissedShort);
    assert_eq!(c(false, true, Some([0.1, -0.6]), 0.4), Outcome::MissedWide);
    // The tolerance is strict, as the success criterion's.
    assert_eq!(c(false, true, Some([0.4, 0.0]), 0.4), Outcome::MissedLong);
}

#[test]
fn the_accumulator_latches_takeoff_and_ending_and_keeps_its_tolerance() {
    let z = [0.0; M];
    let mut acc = EpisodeAccumulator::with_tolerance(0.1);
    let m = acc.finish();
    assert_eq!(
        (m.outcome, m.ending, m.landing_offset),
        (Outcome::NoJump, None, None)
    );
    let mut s = aimed([0.0, 0.0], [1.0, 0.0], [1.0, 0.0], &z);
    s.jumper_took_off = true;
    acc.step(&s).unwrap();
    // Back on the board (re-armed): still a jump that took off, with no landing.
    acc.step(&aimed([0.0, 0.0], [1.0, 0.0], [1.0, 0.0], &z))
        .unwrap();
    let mut last = aimed([0.0, 0.0], [1.0, 0.0], [1.0, 0.0], &z);
    last.ending = Some(Ending::JumperBaseContact);
    acc.step(&last).unwrap();
    let m = acc.finish();
    assert_eq!(m.outcome, Outcome::NoLanding);
    assert_eq!(m.ending, Some(Ending::JumperBaseContact));
    // A landing 0.2 m long misses at 0.1 m, also after a reset.
    acc.reset();
    let mut td = aimed([1.2, 0.0], [1.0, 0.0], [1.0, 0.0], &z);
    td.jumper_took_off = true;
    td.touchdown = true;
    acc.step(&td).unwrap();
    assert_eq!(acc.finish().outcome, Outcome::MissedLong);
    assert_eq!(acc.finish().ending, None);
    // The default tolerance is the success criterion's default.
    let mut acc = EpisodeAccumulator::new();
    acc.step(&td).unwrap();
    assert_eq!(acc.finish().outcome, Outcome::LandedFailed);
    assert_eq!(
        cojump_core::metrics::DEFAULT_XY_TOLERANCE,
        cojump_core::task::success::SuccessSettings::default().xy_tolerance
    );
    // No launch direction, no step.
    let mut acc = EpisodeAccumulator::new();
    assert!(acc
        .step(&aimed([0.0; 2], [1.0, 0.0], [0.0, 0.0], &z))
        .is_err());
    assert_eq!(acc.steps(), 0);
}

#[test]
fn the_outcome_line_names_the_failures() {
    let mut eps = vec![episode(true, 0.2, Some(0.1), 10.0); 3];
    let mut miss = episode(false, 0.2, Some(0.9), 10.0);
    miss.outcome = Outcome::MissedLong;
    miss.ending = Some(Ending::JumperFallen);
    eps.push(miss);
    let line = Aggregate::from_episodes(&eps).outcome_line();
    assert!(line.contains("success 75.0 %"), "{line}");
    assert!(line.contains("missed long 25.0 %"), "{line}");
    assert!(!line.contains("missed short"), "{line}");
    assert!(
        line.contains("endings: J fell 25.0 %, time-out 75.0 %"),
        "{line}"
    );
}

#[test]
fn a_fall_before_any_touchdown_is_where_the_jump_came_down() {
    let z = [0.0; M];
    let mut acc = EpisodeAccumulator::new();
    let mut s = aimed([0.5, 0.0], [1.2, 0.0], [1.0, 0.0], &z);
    s.jumper_took_off = true;
    acc.step(&s).unwrap();
    let mut fell = aimed([0.6, 0.1], [1.2, 0.0], [1.0, 0.0], &z);
    fell.jumper_took_off = true;
    fell.ending = Some(Ending::JumperFallen);
    fell.jumper_came_down = true;
    acc.step(&fell).unwrap();
    let m = acc.finish();
    let [a, c] = m.landing_offset.unwrap();
    assert!(
        (a + 0.6).abs() < 1e-12 && (c - 0.1).abs() < 1e-12,
        "{a} {c}"
    );
    assert_eq!(m.outcome, Outcome::MissedShort);
    assert_eq!(m.target_error, None, "ε_xy stays the touchdown's");
    // A touchdown before the fall keeps the touchdown's point.
    acc.reset();
    let mut td = aimed([1.3, 0.0], [1.2, 0.0], [1.0, 0.0], &z);
    td.jumper_took_off = true;
    td.touchdown = true;
    acc.step(&td).unwrap();
    acc.step(&fell).unwrap();
    let m = acc.finish();
    assert!((m.landing_offset.unwrap()[0] - 0.1).abs() < 1e-12);
    assert_eq!(m.outcome, Outcome::LandedFailed);
    // An ending that is not a coming-down (a trunk hit on the board, say) gives no point.
    acc.reset();
    acc.step(&s).unwrap();
    let mut hit = aimed([0.0, 0.0], [1.2, 0.0], [1.0, 0.0], &z);
    hit.ending = Some(Ending::JumperBaseContact);
    acc.step(&hit).unwrap();
    let m = acc.finish();
    assert_eq!((m.landing_offset, m.outcome), (None, Outcome::NoLanding));
}
