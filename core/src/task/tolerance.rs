//! dm_control's `tolerance` reward (`dm_control/utils/rewards.py`, Tassa et al. 2018).
//!
//! The paper's reward table writes it `f_tol(x, [b_l, b_u], m, v)` with the long-tail kernel
//! ([`Sigmoid::LongTail`]): 1 inside the interval, `g(d / m)` at distance `d` outside it, where
//! the kernel `g` is scaled so that `g(1) = v` — one margin outside, the reward has decayed to
//! exactly `v`. E.g. the flight height-tracking term is
//! `f_tol(h − h*, [0, ∞], 0.2, 0.2)`:
//!
//! ```
//! use cojump_core::task::tolerance::{tolerance, Sigmoid, Tolerance};
//! let height = Tolerance::new(0.0, f64::INFINITY, 0.2, 0.2, Sigmoid::LongTail).unwrap();
//! assert_eq!(height.eval(0.3), 1.0); // above the command: inside [0, ∞]
//! assert!((height.eval(-0.2) - 0.2).abs() < 1e-12); // one margin below: exactly v
//! assert_eq!(tolerance(-0.2, 0.0, f64::INFINITY, 0.2, 0.2, Sigmoid::LongTail).unwrap(), height.eval(-0.2));
//! ```
//!
//! [`tolerance`] validates its arguments on every call, like dm_control; [`Tolerance`] validates
//! them once and precomputes the kernel's scale, for the per-step reward.

use crate::error::{CoreError, Result};
use crate::math::sqrt;
use alloc::format;

/// The kernels of dm_control's `_sigmoids`, each scaled so that `g(0) = 1` and `g(1) = v`
/// (`v` = `value_at_margin`). `x` below is the distance outside the bounds in margins.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Sigmoid {
    /// `exp(−½ (x s)²)`, `s = √(−2 ln v)`.
    Gaussian,
    /// `1 / cosh(x s)`, `s = acosh(1 / v)`.
    Hyperbolic,
    /// `1 / ((x s)² + 1)`, `s = √(1/v − 1)` — the paper's kernel.
    LongTail,
    /// `1 / (|x| s + 1)`, `s = 1/v − 1`.
    Reciprocal,
    /// `(1 + cos(π x s)) / 2` for `|x s| < 1`, else 0; `s = acos(2v − 1) / π`.
    Cosine,
    /// `1 − x s` for `|x s| < 1`, else 0; `s = 1 − v`.
    Linear,
    /// `1 − (x s)²` for `|x s| < 1`, else 0; `s = √(1 − v)`.
    Quadratic,
    /// `1 − tanh(x s)²`, `s = atanh(√(1 − v))`.
    TanhSquared,
}

impl Sigmoid {
    /// Every kernel, for tests and sweeps.
    pub const ALL: [Sigmoid; 8] = [
        Sigmoid::Gaussian,
        Sigmoid::Hyperbolic,
        Sigmoid::LongTail,
        Sigmoid::Reciprocal,
        Sigmoid::Cosine,
        Sigmoid::Linear,
        Sigmoid::Quadratic,
        Sigmoid::TanhSquared,
    ];

    /// dm_control's name of the kernel (`"long_tail"`, …).
    pub fn name(self) -> &'static str {
        match self {
            Sigmoid::Gaussian => "gaussian",
            Sigmoid::Hyperbolic => "hyperbolic",
            Sigmoid::LongTail => "long_tail",
            Sigmoid::Reciprocal => "reciprocal",
            Sigmoid::Cosine => "cosine",
            Sigmoid::Linear => "linear",
            Sigmoid::Quadratic => "quadratic",
            Sigmoid::TanhSquared => "tanh_squared",
        }
    }

    /// Whether `v = 0` is allowed: the compact kernels reach 0 at a finite distance, so dm_control
    /// accepts `v ∈ [0, 1)` for them; the others only approach 0, so `v ∈ (0, 1)`.
    pub fn allows_zero(self) -> bool {
        matches!(self, Sigmoid::Cosine | Sigmoid::Linear | Sigmoid::Quadratic)
    }

    /// The scale `s` that makes `g(1) = v`; `v` must be in range (see [`Sigmoid::allows_zero`]).
    fn scale(self, v: f64) -> f64 {
        match self {
            Sigmoid::Gaussian => sqrt(-2.0 * libm::log(v)),
            Sigmoid::Hyperbolic => libm::acosh(1.0 / v),
            Sigmoid::LongTail => sqrt(1.0 / v - 1.0),
            Sigmoid::Reciprocal => 1.0 / v - 1.0,
            Sigmoid::Cosine => libm::acos(2.0 * v - 1.0) / core::f64::consts::PI,
            Sigmoid::Linear => 1.0 - v,
            Sigmoid::Quadratic => sqrt(1.0 - v),
            Sigmoid::TanhSquared => libm::atanh(sqrt(1.0 - v)),
        }
    }

    /// `g(x)` with a precomputed scale; `x ≥ 0` (may be +∞, giving 0).
    #[inline]
    fn eval(self, x: f64, scale: f64) -> f64 {
        let xs = x * scale;
        match self {
            Sigmoid::Gaussian => libm::exp(-0.5 * xs * xs),
            Sigmoid::Hyperbolic => 1.0 / libm::cosh(xs),
            Sigmoid::LongTail => 1.0 / (xs * xs + 1.0),
            Sigmoid::Reciprocal => 1.0 / (libm::fabs(xs) + 1.0),
            // The compact kernels are evaluated only inside their support: cos(π·∞) is NaN, and
            // dm_control's np.where discards the same values.
            Sigmoid::Cosine if libm::fabs(xs) < 1.0 => {
                (1.0 + libm::cos(core::f64::consts::PI * xs)) / 2.0
            }
            Sigmoid::Linear if libm::fabs(xs) < 1.0 => 1.0 - xs,
            Sigmoid::Quadratic if libm::fabs(xs) < 1.0 => 1.0 - xs * xs,
            Sigmoid::Cosine | Sigmoid::Linear | Sigmoid::Quadratic => 0.0,
            Sigmoid::TanhSquared => {
                let t = libm::tanh(xs);
                1.0 - t * t
            }
        }
    }
}

/// A validated tolerance term: bounds, margin, value at the margin and kernel, with the kernel's
/// scale computed once. [`Tolerance::eval`] is the per-step hot path (no checks, no allocation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    lower: f64,
    upper: f64,
    margin: f64,
    value_at_margin: f64,
    sigmoid: Sigmoid,
    /// The kernel's `s` for `value_at_margin`.
    scale: f64,
}

impl Tolerance {
    /// Validates the arguments (see [`tolerance`]) and precomputes the kernel's scale.
    pub fn new(
        lower: f64,
        upper: f64,
        margin: f64,
        value_at_margin: f64,
        sigmoid: Sigmoid,
    ) -> Result<Self> {
        check_args(lower, upper, margin, value_at_margin, sigmoid)?;
        Ok(Self {
            lower,
            upper,
            margin,
            value_at_margin,
            sigmoid,
            scale: sigmoid.scale(value_at_margin),
        })
    }

    /// The reward at `x`, in [0, 1]. A NaN `x` gives NaN (it is the caller's state that is bad;
    /// the step counts such warnings rather than failing here).
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        if self.lower <= x && x <= self.upper {
            return 1.0;
        }
        if x.is_nan() {
            return f64::NAN;
        }
        if self.margin == 0.0 {
            return 0.0;
        }
        let d = if x < self.lower {
            self.lower - x
        } else {
            x - self.upper
        };
        self.sigmoid.eval(d / self.margin, self.scale)
    }

    /// Lower bound `b_l` (may be −∞).
    pub fn lower(&self) -> f64 {
        self.lower
    }
    /// Upper bound `b_u` (may be +∞).
    pub fn upper(&self) -> f64 {
        self.upper
    }
    /// Margin `m`, in the unit of `x`.
    pub fn margin(&self) -> f64 {
        self.margin
    }
    /// Value `v` one margin outside the bounds.
    pub fn value_at_margin(&self) -> f64 {
        self.value_at_margin
    }
    /// The kernel.
    pub fn sigmoid(&self) -> Sigmoid {
        self.sigmoid
    }
}

/// dm_control's `tolerance(x, bounds=(lower, upper), margin, sigmoid, value_at_margin)`:
/// 1 for `x ∈ [lower, upper]`; outside, 0 when `margin = 0`, else `g(d / margin)` with `d` the
/// distance to the nearer bound and `g(1) = value_at_margin`.
///
/// Errors (`CoreError::InvalidModel`, element `"tolerance"`): NaN `x` or bounds, `lower > upper`,
/// a negative or non-finite margin, `value_at_margin` outside (0, 1) — [0, 1) for the cosine,
/// linear and quadratic kernels. Unlike dm_control, `value_at_margin` is checked even when
/// `margin = 0`, where it is unused: a bad value is a bug either way. Bounds may be ±∞.
pub fn tolerance(
    x: f64,
    lower: f64,
    upper: f64,
    margin: f64,
    value_at_margin: f64,
    sigmoid: Sigmoid,
) -> Result<f64> {
    if x.is_nan() {
        return Err(CoreError::invalid("tolerance.x", "x is NaN"));
    }
    Ok(Tolerance::new(lower, upper, margin, value_at_margin, sigmoid)?.eval(x))
}

fn check_args(lower: f64, upper: f64, margin: f64, v: f64, sigmoid: Sigmoid) -> Result<()> {
    if lower.is_nan() || upper.is_nan() {
        return Err(CoreError::invalid(
            "tolerance.bounds",
            format!("bounds [{lower}, {upper}] contain NaN"),
        ));
    }
    if lower > upper {
        return Err(CoreError::invalid(
            "tolerance.bounds",
            format!("lower bound {lower} > upper bound {upper}"),
        ));
    }
    // An infinite margin would make the term a constant 1: surely a mistake.
    if !(margin.is_finite() && margin >= 0.0) {
        return Err(CoreError::invalid(
            "tolerance.margin",
            format!("margin must be finite and ≥ 0, got {margin}"),
        ));
    }
    let ok = if sigmoid.allows_zero() {
        (0.0..1.0).contains(&v)
    } else {
        v > 0.0 && v < 1.0
    };
    if !ok {
        let range = if sigmoid.allows_zero() {
            "[0, 1)"
        } else {
            "(0, 1)"
        };
        return Err(CoreError::invalid(
            "tolerance.value_at_margin",
            format!(
                "value_at_margin must be in {range} for the {} kernel, got {v}",
                sigmoid.name()
            ),
        ));
    }
    Ok(())
}
