//! dm_control's `tolerance` (core/src/task/tolerance.rs): the defining properties of every kernel,
//! the paper's reward terms at hand-computed points, and rejected arguments.

use cojump_core::task::tolerance::{tolerance, Sigmoid, Tolerance};
use cojump_core::CoreError;
use proptest::prelude::*;

fn sigmoid() -> impl Strategy<Value = Sigmoid> {
    prop::sample::select(Sigmoid::ALL.to_vec())
}

/// A finite interval, a positive margin and a valid value at the margin for every kernel.
fn term() -> impl Strategy<Value = (f64, f64, f64, f64, Sigmoid)> {
    (
        -10.0..10.0f64,
        0.0..5.0f64,
        0.01..3.0f64,
        0.001..0.999f64,
        sigmoid(),
    )
        .prop_map(|(lower, width, margin, v, s)| (lower, lower + width, margin, v, s))
}

fn eval(x: f64, (lower, upper, margin, v, s): (f64, f64, f64, f64, Sigmoid)) -> f64 {
    let t = Tolerance::new(lower, upper, margin, v, s).unwrap();
    let y = t.eval(x);
    // The validating free function and the precomputed struct agree bit for bit.
    assert_eq!(tolerance(x, lower, upper, margin, v, s).unwrap(), y);
    y
}

proptest! {
    #[test]
    fn one_inside_the_bounds(t in term(), frac in 0.0..=1.0f64) {
        let x = t.0 + frac * (t.1 - t.0);
        prop_assert_eq!(eval(x.clamp(t.0, t.1), t), 1.0);
    }

    #[test]
    fn exactly_v_one_margin_outside(t in term()) {
        let (lower, upper, margin, v, _) = t;
        prop_assert!((eval(upper + margin, t) - v).abs() < 1e-12);
        prop_assert!((eval(lower - margin, t) - v).abs() < 1e-12);
    }

    #[test]
    fn monotone_non_increasing_outside(t in term(), a in 0.0..20.0f64, b in 0.0..20.0f64) {
        let (near, far) = if a <= b { (a, b) } else { (b, a) };
        let (lower, upper, margin, _, _) = t;
        prop_assert!(eval(upper + far * margin, t) <= eval(upper + near * margin, t));
        prop_assert!(eval(lower - far * margin, t) <= eval(lower - near * margin, t));
    }

    #[test]
    fn within_unit_interval(t in term(), x in -100.0..100.0f64) {
        let y = eval(x, t);
        prop_assert!((0.0..=1.0).contains(&y), "{y}");
    }

    #[test]
    fn symmetric_about_the_interval(t in term(), d in 0.0..20.0f64) {
        let (lower, upper, margin, _, _) = t;
        let above = eval(upper + d * margin, t);
        let below = eval(lower - d * margin, t);
        // The distances upper + dm − upper and lower − (lower − dm) round differently.
        prop_assert!((above - below).abs() < 1e-9, "{above} vs {below}");
    }

    #[test]
    fn zero_margin_is_a_step(t in term(), x in -20.0..20.0f64) {
        let (lower, upper, _, v, s) = t;
        let y = tolerance(x, lower, upper, 0.0, v, s).unwrap();
        prop_assert_eq!(y, if lower <= x && x <= upper { 1.0 } else { 0.0 });
    }

    #[test]
    fn long_tail_is_the_papers_kernel(t in term(), x in -20.0..20.0f64) {
        let (lower, upper, margin, v, _) = t;
        let t = (lower, upper, margin, v, Sigmoid::LongTail);
        let z = if x < lower { (lower - x) / margin } else if x > upper { (x - upper) / margin } else { 0.0 };
        let g = 1.0 / ((z * (1.0 / v - 1.0).sqrt()).powi(2) + 1.0);
        prop_assert!((eval(x, t) - g).abs() < 1e-14);
    }
}

#[test]
fn every_kernel_at_hand_computed_points() {
    // g(x) for v = 0.1 at x = 0.5 and 2 margins outside [0, 0], from dm_control's formulas.
    let v: f64 = 0.1;
    type Kernel = fn(f64, f64) -> f64;
    let cases: [(Sigmoid, Kernel); 8] = [
        (Sigmoid::Gaussian, |x, v| {
            (-0.5 * (x * (-2.0 * v.ln()).sqrt()).powi(2)).exp()
        }),
        (Sigmoid::Hyperbolic, |x, v| {
            1.0 / (x * (1.0 / v).acosh()).cosh()
        }),
        (Sigmoid::LongTail, |x, v| {
            1.0 / ((x * (1.0 / v - 1.0).sqrt()).powi(2) + 1.0)
        }),
        (Sigmoid::Reciprocal, |x, v| {
            1.0 / (x * (1.0 / v - 1.0) + 1.0)
        }),
        (Sigmoid::Cosine, |x, v| {
            let s = x * (2.0 * v - 1.0).acos() / std::f64::consts::PI;
            if s < 1.0 {
                (1.0 + (std::f64::consts::PI * s).cos()) / 2.0
            } else {
                0.0
            }
        }),
        (Sigmoid::Linear, |x, v| (1.0 - x * (1.0 - v)).max(0.0)),
        (Sigmoid::Quadratic, |x, v| {
            let s = x * (1.0 - v).sqrt();
            if s < 1.0 {
                1.0 - s * s
            } else {
                0.0
            }
        }),
        (Sigmoid::TanhSquared, |x, v| {
            1.0 - (x * (1.0 - v).sqrt().atanh()).tanh().powi(2)
        }),
    ];
    for (s, g) in cases {
        for x in [0.5, 2.0] {
            let got = tolerance(x, 0.0, 0.0, 1.0, v, s).unwrap();
            assert!(
                (got - g(x, v)).abs() < 1e-12,
                "{s:?} at {x}: {got} vs {}",
                g(x, v)
            );
        }
    }
    // Spot values: long-tail at 2 margins with v = 0.1 is 1 / (4·9 + 1) = 1/37.
    let lt = tolerance(2.0, 0.0, 0.0, 1.0, 0.1, Sigmoid::LongTail).unwrap();
    assert!((lt - 1.0 / 37.0).abs() < 1e-15);
    // Linear with v = 0.1 reaches 0 at 1/0.9 margins and stays there.
    assert_eq!(
        tolerance(1.2, 0.0, 0.0, 1.0, 0.1, Sigmoid::Linear).unwrap(),
        0.0
    );
}

#[test]
fn compact_kernels_accept_zero_at_the_margin() {
    for s in [Sigmoid::Cosine, Sigmoid::Linear, Sigmoid::Quadratic] {
        let t = Tolerance::new(0.0, 1.0, 0.5, 0.0, s).unwrap();
        assert_eq!(t.eval(1.5), 0.0, "{s:?}");
        assert_eq!(t.eval(10.0), 0.0, "{s:?}");
        assert!(t.eval(1.25) > 0.0, "{s:?}");
    }
}

#[test]
fn the_papers_terms() {
    let lt = Sigmoid::LongTail;
    // Command height tracking (flight): f_tol(h − h*, [0, ∞], 0.2, 0.2). s² = 1/0.2 − 1 = 4.
    let height = Tolerance::new(0.0, f64::INFINITY, 0.2, 0.2, lt).unwrap();
    assert_eq!(height.eval(0.0), 1.0);
    assert_eq!(height.eval(5.0), 1.0);
    assert!((height.eval(-0.2) - 0.2).abs() < 1e-12);
    // 0.1 m short: z = 0.5, g = 1 / (0.25·4 + 1) = 0.5.
    assert!((height.eval(-0.1) - 0.5).abs() < 1e-12);
    // 0.4 m short: z = 2, g = 1 / (4·4 + 1) = 1/17.
    assert!((height.eval(-0.4) - 1.0 / 17.0).abs() < 1e-12);
    assert_eq!(height.eval(f64::NEG_INFINITY), 0.0);

    // Yaw-rate tracking (flight): f_tol(ω − ω*, [−∞, 0.1], 0.2, 0.2).
    let yaw = Tolerance::new(f64::NEG_INFINITY, 0.1, 0.2, 0.2, lt).unwrap();
    assert_eq!(yaw.eval(-100.0), 1.0);
    assert_eq!(yaw.eval(0.1), 1.0);
    assert!((yaw.eval(0.3) - 0.2).abs() < 1e-12);
    assert!((yaw.eval(0.2) - 0.5).abs() < 1e-12);

    // Height difference: f_tol(h_J − h_L, [0.6, ∞], 0.3, 0.2). 0.3 m short: v; 0.15 m short:
    // z = 0.5, 0.5; at 0 (stacked at equal height, 0.6 short): z = 2, 1/17.
    let diff = Tolerance::new(0.6, f64::INFINITY, 0.3, 0.2, lt).unwrap();
    assert_eq!(diff.eval(0.8), 1.0);
    assert!((diff.eval(0.3) - 0.2).abs() < 1e-12);
    assert!((diff.eval(0.45) - 0.5).abs() < 1e-12);
    assert!((diff.eval(0.0) - 1.0 / 17.0).abs() < 1e-12);
}

#[test]
fn infinite_inputs() {
    let t = Tolerance::new(-1.0, 1.0, 0.5, 0.1, Sigmoid::Gaussian).unwrap();
    for s in Sigmoid::ALL {
        let t = Tolerance::new(-1.0, 1.0, 0.5, 0.1, s).unwrap();
        assert_eq!(t.eval(f64::INFINITY), 0.0, "{s:?}");
        assert_eq!(t.eval(f64::NEG_INFINITY), 0.0, "{s:?}");
    }
    assert!(t.eval(f64::NAN).is_nan());
    let all = Tolerance::new(
        f64::NEG_INFINITY,
        f64::INFINITY,
        1.0,
        0.1,
        Sigmoid::Gaussian,
    )
    .unwrap();
    assert_eq!(all.eval(f64::INFINITY), 1.0);
}

fn element(e: CoreError) -> String {
    match e {
        CoreError::InvalidModel { element, .. } => element,
        other => panic!("unexpected error {other:?}"),
    }
}

#[test]
fn invalid_arguments_are_rejected() {
    let lt = Sigmoid::LongTail;
    let err = |r: cojump_core::Result<f64>| element(r.unwrap_err());
    assert_eq!(
        err(tolerance(0.0, 1.0, 0.0, 0.1, 0.1, lt)),
        "tolerance.bounds"
    );
    assert_eq!(
        err(tolerance(0.0, f64::NAN, 1.0, 0.1, 0.1, lt)),
        "tolerance.bounds"
    );
    assert_eq!(
        err(tolerance(0.0, 0.0, f64::NAN, 0.1, 0.1, lt)),
        "tolerance.bounds"
    );
    assert_eq!(
        err(tolerance(0.0, 0.0, 1.0, -0.1, 0.1, lt)),
        "tolerance.margin"
    );
    assert_eq!(
        err(tolerance(0.0, 0.0, 1.0, f64::NAN, 0.1, lt)),
        "tolerance.margin"
    );
    assert_eq!(
        err(tolerance(0.0, 0.0, 1.0, f64::INFINITY, 0.1, lt)),
        "tolerance.margin"
    );
    assert_eq!(
        err(tolerance(f64::NAN, 0.0, 1.0, 0.1, 0.1, lt)),
        "tolerance.x"
    );
    for s in Sigmoid::ALL {
        for v in [-0.1, 1.0, 1.5, f64::NAN] {
            let e = Tolerance::new(0.0, 1.0, 0.1, v, s).unwrap_err();
            assert_eq!(element(e), "tolerance.value_at_margin", "{s:?} v = {v}");
        }
        // v = 0 only for the compact kernels, as in dm_control; checked even with margin 0.
        let zero = tolerance(2.0, 0.0, 1.0, 0.0, 0.0, s);
        assert_eq!(zero.is_ok(), s.allows_zero(), "{s:?}");
    }
}
