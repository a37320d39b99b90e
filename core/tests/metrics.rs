//! Evaluation metrics: hand-built episodes with known answers, aggregates, table, JSON.

use cojump_core::metrics::{
    mean_abs_power, Aggregate, EpisodeAccumulator, EpisodeMetrics, JointState, Stat, StepInput,
    JOINTS_PER_ROBOT,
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

    // An empty episode (no steps) round-trips too.
    let empty = EpisodeAccumulator::new().finish();
    let back: EpisodeMetrics =
        serde_json::from_str(&serde_json::to_string(&empty).unwrap()).unwrap();
    assert!(back.power_jumper.is_nan() && back.steps == 0);
}
