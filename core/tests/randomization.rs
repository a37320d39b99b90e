//! Domain randomisation: ranges, nominal values, reproducibility, statistics, delays, settings.

use cojump_core::randomization::{
    push_due, sample, ActionDelay, EpisodeRng, EpisodeSample, RandomizationSettings, Range, Robot,
    RobotSample, NOMINAL_DYNAMIC_FRICTION, NOMINAL_STATIC_FRICTION,
};
use cojump_core::CoreError;
use proptest::prelude::*;

fn in_range(x: f64, r: &Range) -> bool {
    x >= r.min && x <= r.max
}

fn check_robot(r: &RobotSample, s: &RandomizationSettings, mass: &Range) {
    assert!(in_range(r.static_friction, &s.static_friction));
    // min(μ_d, μ_s) stays in the dynamic range: μ_s ≥ 0.6 ≥ the dynamic minimum 0.5.
    assert!(in_range(r.dynamic_friction, &s.dynamic_friction));
    assert!(r.dynamic_friction <= r.static_friction);
    assert!(in_range(r.added_base_mass, mass));
    for c in r.com_offset {
        assert!(in_range(c, &s.com_offset));
    }
    assert!(in_range(r.kp_gain, &s.kp_gain));
    assert!(in_range(r.kd_gain, &s.kd_gain));
    assert!(in_range(r.actuator_lag, &s.actuator_lag));
    assert!(in_range(r.communication_delay, &s.communication_delay));
    for f in r.push_force {
        assert!(in_range(f, &s.push_force));
    }
    for t in r.push_torque {
        assert!(in_range(t, &s.push_torque));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn samples_always_in_range(seed in any::<u64>(), env in any::<u64>(), ep in any::<u64>()) {
        let s = RandomizationSettings::default();
        let e = sample(&s, &mut EpisodeRng::new(seed, env, ep));
        check_robot(&e.launcher, &s, &s.added_mass_launcher);
        check_robot(&e.jumper, &s, &s.added_mass_jumper);
        for x in e.stack_offset_xy {
            prop_assert!(in_range(x, &s.relative_position_offset));
        }
        prop_assert!(in_range(e.stack_yaw, &s.relative_yaw_offset));
    }

    #[test]
    fn dynamic_friction_never_exceeds_static(
        seed in any::<u64>(),
        smin in 0.0f64..1.5, sw in 0.0f64..1.0,
        dmin in 0.0f64..1.5, dw in 0.0f64..1.0,
        s_on in any::<bool>(), d_on in any::<bool>(),
    ) {
        let s = RandomizationSettings {
            static_friction: Range { min: smin, max: smin + sw, enabled: s_on },
            dynamic_friction: Range { min: dmin, max: dmin + dw, enabled: d_on },
            ..Default::default()
        };
        prop_assert!(s.validate().is_ok());
        let mut rng = EpisodeRng::new(seed, 0, 0);
        for _ in 0..8 {
            let e = sample(&s, &mut rng);
            for r in [e.launcher, e.jumper] {
                prop_assert!(r.dynamic_friction <= r.static_friction);
                prop_assert!(r.dynamic_friction >= 0.0);
            }
        }
    }

    #[test]
    fn uniform_stays_in_bounds(seed in any::<u64>(), a in -1e3f64..1e3, w in 0.0f64..1e3) {
        let mut rng = EpisodeRng::new(seed, 1, 2);
        for _ in 0..64 {
            let x = rng.uniform(a, a + w);
            prop_assert!(x >= a && x <= a + w);
        }
    }
}

#[test]
fn defaults_are_the_paper_table() {
    let s = RandomizationSettings::default();
    let r = |x: Range| (x.min, x.max, x.enabled);
    assert_eq!(r(s.static_friction), (0.6, 1.0, true));
    assert_eq!(r(s.dynamic_friction), (0.5, 0.9, true));
    assert_eq!(r(s.push_force), (-5.0, 5.0, true));
    assert_eq!(r(s.push_torque), (-0.5, 0.5, true));
    assert_eq!(s.push_interval_steps, 0);
    assert_eq!(r(s.actuator_lag), (0.0, 0.010, true));
    assert_eq!(r(s.com_offset), (-0.02, 0.02, true));
    assert_eq!(r(s.kp_gain), (0.9, 1.1, true));
    assert_eq!(r(s.kd_gain), (0.9, 1.1, true));
    assert_eq!(r(s.added_mass_jumper), (-2.0, 2.0, true));
    assert_eq!(r(s.added_mass_launcher), (-1.0, 1.0, true));
    assert_eq!(r(s.communication_delay), (0.0, 0.005, true));
    assert_eq!(r(s.relative_position_offset), (-0.02, 0.02, true));
    assert_eq!(r(s.relative_yaw_offset), (-0.08, 0.08, true));
    s.validate().unwrap();
}

#[test]
fn disabled_rows_give_nominal_values() {
    let s = RandomizationSettings::disabled();
    for ep in 0..50 {
        let e = sample(&s, &mut EpisodeRng::new(7, 3, ep));
        assert_eq!(e, EpisodeSample::nominal());
    }
    let n = RobotSample::nominal();
    assert_eq!(n.static_friction, NOMINAL_STATIC_FRICTION);
    assert_eq!(n.dynamic_friction, NOMINAL_DYNAMIC_FRICTION);
    assert_eq!(n.kp_gain, 1.0);
    assert_eq!(n.kd_gain, 1.0);
    let d = EpisodeSample::nominal().dynamics_params(Robot::Jumper);
    assert_eq!(d.friction, cojump_core::backend::Friction::default());
    assert_eq!(d.added_base_mass, 0.0);
    assert_eq!(d.com_offset, cojump_core::spatial::Vec3::zeros());
}

#[test]
fn disabling_one_row_leaves_the_others_unchanged() {
    let full = RandomizationSettings::default();
    let mut part = full.clone();
    part.kp_gain.enabled = false;
    let a = sample(&full, &mut EpisodeRng::new(1, 2, 3));
    let b = sample(&part, &mut EpisodeRng::new(1, 2, 3));
    assert_eq!(b.launcher.kp_gain, 1.0);
    assert_eq!(b.jumper.kp_gain, 1.0);
    assert_eq!(a.launcher.kd_gain, b.launcher.kd_gain);
    assert_eq!(a.jumper.push_torque, b.jumper.push_torque);
    assert_eq!(a.stack_yaw, b.stack_yaw);
}

#[test]
fn same_triple_same_sample_different_env_different_sample() {
    let s = RandomizationSettings::default();
    let a = sample(&s, &mut EpisodeRng::new(42, 5, 9));
    let b = sample(&s, &mut EpisodeRng::new(42, 5, 9));
    assert_eq!(a, b);
    let others = [
        EpisodeRng::new(42, 6, 9),
        EpisodeRng::new(42, 5, 10),
        EpisodeRng::new(43, 5, 9),
        // (env, episode) swapped must not alias.
        EpisodeRng::new(42, 9, 5),
    ];
    for mut rng in others {
        let c = sample(&s, &mut rng);
        assert_ne!(a, c);
        assert_ne!(a.jumper.static_friction, c.jumper.static_friction);
    }
    // Streams of many envs never collide on their first draw.
    let mut firsts: Vec<u64> = (0..4096)
        .map(|env| {
            use rand_core::RngCore;
            EpisodeRng::new(0, env, 0).next_u64()
        })
        .collect();
    firsts.sort_unstable();
    firsts.dedup();
    assert_eq!(firsts.len(), 4096);
}

#[test]
fn per_env_streams_are_independent_of_thread_count() {
    // Drawing env after env in one thread or interleaved gives the same per-env samples.
    let s = RandomizationSettings::default();
    let serial: Vec<EpisodeSample> = (0..16)
        .map(|env| sample(&s, &mut EpisodeRng::new(3, env, 0)))
        .collect();
    let threaded: Vec<EpisodeSample> = std::thread::scope(|sc| {
        let hs: Vec<_> = (0..16u64)
            .map(|env| {
                let s = &s;
                sc.spawn(move || sample(s, &mut EpisodeRng::new(3, env, 0)))
            })
            .collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(serial, threaded);
}

/// Checks mean and variance of `xs` against U(min, max) within 3σ of their estimators.
fn check_uniform(name: &str, xs: &[f64], r: &Range) {
    let n = xs.len() as f64;
    let w = r.max - r.min;
    let mean = xs.iter().sum::<f64>() / n;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    let mu = 0.5 * (r.min + r.max);
    let sigma2 = w * w / 12.0;
    // Var(sample mean) = σ²/n; Var(sample variance) ≈ (μ₄ − σ⁴)/n with μ₄ = w⁴/80.
    let se_mean = (sigma2 / n).sqrt();
    let se_var = ((w.powi(4) / 80.0 - sigma2 * sigma2) / n).sqrt();
    assert!(
        (mean - mu).abs() < 3.0 * se_mean,
        "{name}: mean {mean} vs {mu} (3σ = {})",
        3.0 * se_mean
    );
    assert!(
        (var - sigma2).abs() < 3.0 * se_var,
        "{name}: variance {var} vs {sigma2} (3σ = {})",
        3.0 * se_var
    );
}

#[test]
fn empirical_moments_match_the_uniform() {
    let mut s = RandomizationSettings::default();
    // A constant static coefficient above the dynamic range, so the clamp never binds and the
    // dynamic coefficient is tested unclamped; the static one is tested with the defaults.
    let defaults = RandomizationSettings::default();
    s.static_friction = Range::new(1.0, 1.0);
    const N: u64 = 20_000;
    let def: Vec<EpisodeSample> = (0..N)
        .map(|i| sample(&defaults, &mut EpisodeRng::new(11, i, 0)))
        .collect();
    let unc: Vec<EpisodeSample> = (0..N)
        .map(|i| sample(&s, &mut EpisodeRng::new(12, i, 0)))
        .collect();
    let d = &defaults;
    /// One sampled quantity of an episode.
    type Column = fn(&EpisodeSample) -> f64;
    let column = |v: &[EpisodeSample], f: Column| -> Vec<f64> { v.iter().map(f).collect() };
    check_uniform(
        "dynamic",
        &column(&unc, |e| e.jumper.dynamic_friction),
        &d.dynamic_friction,
    );
    let with_defaults: [(&str, Column, &Range); 13] = [
        ("static", |e| e.launcher.static_friction, &d.static_friction),
        ("push force x", |e| e.jumper.push_force[0], &d.push_force),
        ("push force z", |e| e.launcher.push_force[2], &d.push_force),
        ("push torque y", |e| e.jumper.push_torque[1], &d.push_torque),
        ("lag", |e| e.jumper.actuator_lag, &d.actuator_lag),
        ("com z", |e| e.launcher.com_offset[2], &d.com_offset),
        ("kp", |e| e.jumper.kp_gain, &d.kp_gain),
        ("kd", |e| e.launcher.kd_gain, &d.kd_gain),
        ("mass J", |e| e.jumper.added_base_mass, &d.added_mass_jumper),
        (
            "mass L",
            |e| e.launcher.added_base_mass,
            &d.added_mass_launcher,
        ),
        (
            "comm delay",
            |e| e.launcher.communication_delay,
            &d.communication_delay,
        ),
        (
            "stack y",
            |e| e.stack_offset_xy[1],
            &d.relative_position_offset,
        ),
        ("stack yaw", |e| e.stack_yaw, &d.relative_yaw_offset),
    ];
    for (name, f, range) in with_defaults {
        check_uniform(name, &column(&def, f), range);
    }
    // With the paper's ranges the clamp binds with probability 0.045 / 0.16 = 0.28125.
    let clamped = def
        .iter()
        .filter(|e| e.launcher.dynamic_friction == e.launcher.static_friction)
        .count() as f64
        / N as f64;
    let se = (0.28125f64 * (1.0 - 0.28125) / N as f64).sqrt();
    assert!((clamped - 0.28125).abs() < 3.0 * se, "clamp rate {clamped}");
}

#[test]
fn dynamics_params_carry_the_sample() {
    let s = RandomizationSettings::default();
    let e = sample(&s, &mut EpisodeRng::new(5, 0, 0));
    for (robot, r) in [(Robot::Launcher, e.launcher), (Robot::Jumper, e.jumper)] {
        let d = e.dynamics_params(robot);
        assert_eq!(d.friction.static_mu, r.static_friction);
        assert_eq!(d.friction.dynamic_mu, r.dynamic_friction);
        assert_eq!(d.added_base_mass, r.added_base_mass);
        assert_eq!(d.com_offset.as_slice(), &r.com_offset);
    }
}

#[test]
fn pushes_constant_by_default_resampled_every_k() {
    let mut s = RandomizationSettings::default();
    assert!((0..1000).all(|t| !push_due(&s, t)));
    s.push_interval_steps = 50;
    let due: Vec<u64> = (0..200).filter(|&t| push_due(&s, t)).collect();
    assert_eq!(due, vec![50, 100, 150]);
    let mut rng = EpisodeRng::new(1, 1, 1);
    let mut e = sample(&s, &mut rng);
    let before = e;
    e.resample_pushes(&s, &mut rng);
    assert_ne!(before.jumper.push_force, e.jumper.push_force);
    assert_eq!(before.jumper.kp_gain, e.jumper.kp_gain);
    for r in [e.launcher, e.jumper] {
        assert!(r.push_force.iter().all(|f| in_range(*f, &s.push_force)));
        assert!(r.push_torque.iter().all(|t| in_range(*t, &s.push_torque)));
    }
}

#[test]
fn action_delay_delays_by_exactly_n_substeps() {
    let dt = 0.005;
    // Rounding: nearest, ties away from zero.
    assert_eq!(ActionDelay::steps_for(0.0, dt).unwrap(), 0);
    assert_eq!(ActionDelay::steps_for(0.0024, dt).unwrap(), 0);
    assert_eq!(ActionDelay::steps_for(0.0025, dt).unwrap(), 1);
    assert_eq!(ActionDelay::steps_for(0.005, dt).unwrap(), 1);
    assert_eq!(ActionDelay::steps_for(0.0074, dt).unwrap(), 1);
    assert_eq!(ActionDelay::steps_for(0.010, dt).unwrap(), 2);
    assert_eq!(ActionDelay::steps_for(0.015, dt).unwrap(), 3);
    assert!(ActionDelay::steps_for(-0.001, dt).is_err());
    assert!(ActionDelay::steps_for(f64::NAN, dt).is_err());

    let mut d = ActionDelay::new(2, 0.010, dt).unwrap();
    assert_eq!(d.max_delay_steps(), 2);
    let cap = d.capacity();
    let mut out = [0.0; 2];
    for n in 0..=2usize {
        d.set_delay_steps(n).unwrap();
        d.reset(&[-1.0, -2.0]).unwrap();
        for t in 0..20usize {
            let x = [t as f64, 10.0 * t as f64];
            d.push(&x, &mut out).unwrap();
            if t >= n {
                assert_eq!(out, [(t - n) as f64, 10.0 * (t - n) as f64], "n={n} t={t}");
            } else {
                assert_eq!(out, [-1.0, -2.0], "n={n} t={t}: reset value until filled");
            }
        }
    }
    assert_eq!(d.set_delay(0.0074).unwrap(), 1);
    assert_eq!(d.delay_steps(), 1);
    assert!(d.set_delay(0.015).is_err());
    assert!(d.set_delay_steps(3).is_err());
    assert!(d.push(&[1.0], &mut out).is_err());
    assert!(ActionDelay::new(1, 0.01, 0.0).is_err());
    assert_eq!(d.capacity(), cap, "no reallocation");
}

#[test]
fn action_delay_with_sampled_lag() {
    let s = RandomizationSettings::default();
    let dt = 0.005;
    let mut d = ActionDelay::new(12, s.actuator_lag.max, dt).unwrap();
    for ep in 0..20 {
        let e = sample(&s, &mut EpisodeRng::new(0, 0, ep));
        let n = d.set_delay(e.jumper.actuator_lag).unwrap();
        assert_eq!(n, (e.jumper.actuator_lag / dt).round() as usize);
        assert!(n <= 2);
    }
}

fn err_key(s: &RandomizationSettings) -> String {
    match s.validate() {
        Err(CoreError::InvalidModel { element, .. }) => element,
        other => panic!("expected InvalidModel, got {other:?}"),
    }
}

#[test]
fn invalid_settings_are_rejected_naming_the_key() {
    type Breaker = fn(&mut RandomizationSettings);
    let cases: [(&str, Breaker); 8] = [
        ("push_force", |s| s.push_force = Range::new(5.0, -5.0)),
        ("kp_gain", |s| s.kp_gain.max = f64::NAN),
        ("relative_yaw_offset", |s| {
            s.relative_yaw_offset.min = f64::NEG_INFINITY
        }),
        ("actuator_lag", |s| {
            s.actuator_lag = Range::new(-0.001, 0.01)
        }),
        // Disabled rows are validated too.
        ("communication_delay", |s| {
            s.communication_delay = Range::new(-0.001, 0.0).disabled()
        }),
        ("static_friction", |s| {
            s.static_friction = Range::new(-0.1, 1.0)
        }),
        ("dynamic_friction", |s| {
            s.dynamic_friction = Range::new(-0.5, 0.9)
        }),
        ("kd_gain", |s| s.kd_gain = Range::new(-1.0, 1.0)),
    ];
    for (key, break_it) in cases {
        let mut s = RandomizationSettings::default();
        break_it(&mut s);
        assert_eq!(err_key(&s), format!("randomization.{key}"));
    }

    let s = RandomizationSettings {
        added_mass_jumper: Range::new(2.0, -2.0),
        ..Default::default()
    };
    let msg = err_key_msg(&s);
    assert!(msg.contains("randomization.added_mass_jumper"), "{msg}");
    assert!(msg.contains("min 2 > max -2"), "{msg}");
}

fn err_key_msg(s: &RandomizationSettings) -> String {
    s.validate().unwrap_err().to_string()
}

#[test]
fn settings_serde_round_trip_partial_and_unknown() {
    let s = RandomizationSettings {
        push_interval_steps: 25,
        kd_gain: Range::new(0.9, 1.1).disabled(),
        ..Default::default()
    };
    let json = serde_json::to_string(&s).unwrap();
    let back: RandomizationSettings = serde_json::from_str(&json).unwrap();
    assert_eq!(back, s);

    let partial: RandomizationSettings = serde_json::from_str(
        r#"{ "static_friction": { "min": 0.7, "max": 0.9 }, "push_interval_steps": 10 }"#,
    )
    .unwrap();
    let expect = RandomizationSettings {
        static_friction: Range::new(0.7, 0.9),
        push_interval_steps: 10,
        ..Default::default()
    };
    assert_eq!(partial, expect);

    let off: RandomizationSettings =
        serde_json::from_str(r#"{ "com_offset": { "min": 0, "max": 0.01, "enabled": false } }"#)
            .unwrap();
    assert!(!off.com_offset.enabled);

    let empty: RandomizationSettings = serde_json::from_str("{}").unwrap();
    assert_eq!(empty, RandomizationSettings::default());

    assert!(serde_json::from_str::<RandomizationSettings>(r#"{ "frictoin": 1 }"#).is_err());
    assert!(serde_json::from_str::<RandomizationSettings>(
        r#"{ "kp_gain": { "min": 1, "max": 1, "mean": 1 } }"#
    )
    .is_err());
}

#[test]
fn rng_and_sample_serde_round_trip() {
    let mut rng = EpisodeRng::new(9, 8, 7);
    let _ = rng.uniform(0.0, 1.0);
    let json = serde_json::to_string(&rng).unwrap();
    let mut back: EpisodeRng = serde_json::from_str(&json).unwrap();
    assert_eq!(back, rng);
    assert_eq!(back.uniform(0.0, 1.0), rng.uniform(0.0, 1.0));

    let e = sample(&RandomizationSettings::default(), &mut rng);
    let back: EpisodeSample = serde_json::from_str(&serde_json::to_string(&e).unwrap()).unwrap();
    // serde_json without its `float_roundtrip` feature may be off by an ulp.
    let (a, b) = (flatten(&e), flatten(&back));
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() <= 4.0 * f64::EPSILON * x.abs(), "{x} vs {y}");
    }
}

fn flatten(e: &EpisodeSample) -> Vec<f64> {
    let mut v = Vec::new();
    for r in [e.launcher, e.jumper] {
        v.extend([
            r.static_friction,
            r.dynamic_friction,
            r.added_base_mass,
            r.kp_gain,
            r.kd_gain,
            r.actuator_lag,
            r.communication_delay,
        ]);
        v.extend(r.com_offset);
        v.extend(r.push_force);
        v.extend(r.push_torque);
    }
    v.extend(e.stack_offset_xy);
    v.push(e.stack_yaw);
    v
}
