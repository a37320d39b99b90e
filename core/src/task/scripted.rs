//! The scripted open-loop crouch-and-extend jump: a fixed action sequence that makes the
//! Co-jump stack jump without a policy. `cojump rollout --policy scripted` and `cojump replay`
//! run it after each robot's settling delay; the backend tests run it to compare backends and
//! to drive the phases (Initial → Flight → Landing).
//!
//! Both robots crouch for [`CROUCH_STEPS`] policy steps (ramped, so that neither drops away
//! from the other), extend at full effort for [`EXTEND_STEPS`] — the jumper's thighs and calves
//! straighten while the launcher pushes up — and then return to the default pose (zero action)
//! for the landing.

use super::observation::ACTION_DIM;

/// Policy steps of the ramped crouch (0.5 s at the default 20 ms policy step).
pub const CROUCH_STEPS: u64 = 25;

/// Policy steps of the full extension after the crouch (0.2 s at the default policy step).
pub const EXTEND_STEPS: u64 = 10;

/// The scripted action of one robot (`launcher`: Robot L, else Robot J) `k` policy steps after
/// its settling delay ended.
pub fn scripted_action(k: u64, launcher: bool) -> [f32; ACTION_DIM] {
    let leg =
        |t: f32, c: f32| -> [f32; ACTION_DIM] { core::array::from_fn(|s| [0.0, t, c][s % 3]) };
    // Thigh and calf offsets per leg (hip 0): the jumper crouches deeper and kicks harder.
    let (crouch, extend) = if launcher {
        (leg(0.8, -0.8), leg(-0.6, 0.8))
    } else {
        (leg(2.4, -2.4), leg(-4.0, 6.0))
    };
    const END: u64 = CROUCH_STEPS + EXTEND_STEPS;
    match k {
        0..CROUCH_STEPS => crouch.map(|x| x * (k + 1) as f32 / CROUCH_STEPS as f32),
        CROUCH_STEPS..END => extend,
        _ => [0.0; ACTION_DIM],
    }
}

/// Both robots' scripted actions `(launcher, jumper)` at policy step `k` of an episode whose
/// first `hold` steps are a still stand (zero actions) before the jump starts.
pub fn scripted_actions(k: u64, hold: u64) -> ([f32; ACTION_DIM], [f32; ACTION_DIM]) {
    match k.checked_sub(hold) {
        Some(k) => (scripted_action(k, true), scripted_action(k, false)),
        None => ([0.0; ACTION_DIM], [0.0; ACTION_DIM]),
    }
}
