//! Left–right mirror symmetry of the Co-jump task: the maps that send an observation, the
//! critic state and an action of one world to those of its mirror image across a vertical
//! plane through the robots' forward axis (the world's x–z plane), for mirror-augmented
//! training (rsl_rl's symmetry extension; Mittal et al. 2024, "Symmetry considerations for
//! learning task symmetric robot policies").
//!
//! Every map is a *signed permutation*, `out[i] = sign[i] · x[src[i]]`, and an involution
//! (mirroring twice is the identity). Under the reflection `M = diag(1, −1, 1)`:
//!
//! - polar vectors in the heading or world frame (command velocity, target offset,
//!   `p^L − p^J`) and the projected gravity (base frame of the mirrored base `M R M`) flip
//!   their y entry;
//! - the base angular velocity is axial: `−M ω`, so x and z flip;
//! - the yaw command flips; heights and the box extents stay;
//! - joints: FL ↔ FR and RL ↔ RR; each slot keeps or flips its sign as its axis, mirrored as an
//!   axial vector, meets its partner's axis ([`joint_mirror`] reads this off the model: Unitree
//!   hips flip, thighs and calves keep). Joint quantities are relative to the stance, so the
//!   stance itself must be mirror-symmetric.
//!
//! The robot files are only nearly symmetric (trunk centres of mass a few millimetres off the
//! plane, asymmetric hip limits on some), so a mirrored sample is a nearly-right sample.

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

use crate::error::{CoreError, Result};
use crate::legs::{slot_name, LegMap};
use crate::model::{JointKind, Model};
use crate::spatial::{Mat3, Vec3};
use crate::task::observation::{ObsLayout, StateLayout, ACTION_DIM, OBS_DIM, STATE_DIM};

/// The canonical slot each slot's mirror image comes from: FL ↔ FR, RL ↔ RR, parts in place.
pub const MIRROR_SLOT: [usize; 12] = [3, 4, 5, 0, 1, 2, 9, 10, 11, 6, 7, 8];

/// `out[i] = sign[i] · x[src[i]]`; built only as an involution (see [`SignedPermutation::new`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SignedPermutation {
    src: Vec<usize>,
    sign: Vec<f32>,
}

impl SignedPermutation {
    /// Checks that `src` is a permutation of `0..n`, every sign is ±1, and the map undoes
    /// itself (`src[src[i]] = i`, `sign[i] · sign[src[i]] = 1`).
    ///
    /// # Errors
    /// [`CoreError::InvalidModel`] naming the first entry at fault.
    pub fn new(src: Vec<usize>, sign: Vec<f32>) -> Result<Self> {
        let bad = |reason: String| {
            Err(CoreError::InvalidModel {
                element: "mirror map".into(),
                reason,
            })
        };
        let n = src.len();
        if sign.len() != n {
            return bad(format!("{n} sources but {} signs", sign.len()));
        }
        for i in 0..n {
            if src[i] >= n {
                return bad(format!("entry {i} reads {} of {n}", src[i]));
            }
            if sign[i] != 1.0 && sign[i] != -1.0 {
                return bad(format!("entry {i} has sign {}, not ±1", sign[i]));
            }
            if src[src[i]] != i || sign[i] * sign[src[i]] != 1.0 {
                return bad(format!("entry {i} is not undone by mirroring twice"));
            }
        }
        Ok(SignedPermutation { src, sign })
    }

    /// The identity on `n` entries.
    pub fn identity(n: usize) -> Self {
        SignedPermutation {
            src: (0..n).collect(),
            sign: alloc::vec![1.0; n],
        }
    }

    /// Width of the vectors it maps.
    pub fn len(&self) -> usize {
        self.src.len()
    }

    /// Whether it maps empty vectors.
    pub fn is_empty(&self) -> bool {
        self.src.is_empty()
    }

    /// Source index of each entry.
    pub fn sources(&self) -> &[usize] {
        &self.src
    }

    /// Sign of each entry.
    pub fn signs(&self) -> &[f32] {
        &self.sign
    }

    /// Mirrors every row of `x` (rows of [`Self::len`]) into `out`; allocation-free.
    ///
    /// # Panics
    /// When `x` and `out` differ in length or are not whole rows.
    pub fn apply_rows(&self, x: &[f32], out: &mut [f32]) {
        let n = self.src.len();
        assert!(x.len() == out.len() && (n == 0 || x.len().is_multiple_of(n)));
        for (xr, or) in x.chunks_exact(n).zip(out.chunks_exact_mut(n)) {
            for i in 0..n {
                or[i] = self.sign[i] * xr[self.src[i]];
            }
        }
    }
}

/// Joint `j`'s frame in the root body's frame at zero joint positions (the placements composed
/// up to, not including, the floating base): rotation and origin.
fn frame_in_base(model: &Model, mut j: usize) -> (Mat3, Vec3) {
    let (mut r, mut p) = (Mat3::identity(), Vec3::zeros());
    while j != 0 && model.joints[j].kind != JointKind::FreeFlyer {
        let x = &model.joints[j].placement;
        p = x.rotation * p + x.translation;
        r = x.rotation * r;
        j = model.joints[j].parent;
    }
    (r, p)
}

/// How far (m) a joint's origin may sit from its partner's mirror image: the project robots'
/// files place them to the micrometre; a millimetre still counts as the same leg.
const ORIGIN_TOLERANCE: f64 = 1e-3;

/// The joint part of the mirror for `model` (canonical order, see [`LegMap`]): slot `s` takes
/// its value from [`MIRROR_SLOT`]`[s]`, negated where the partner's axis (in the base frame,
/// at zero joint positions) is the negated mirror image `−M a` of the slot's own axis `a`.
///
/// What it checks is the kinematic tree's symmetry at zero joint positions — revolute joints,
/// axes mirrored up to sign, origins mirrored within a millimetre — and the stance's; not the
/// inertias (the project's files are a few millimetres off in their trunk centres of mass).
///
/// # Errors
/// [`CoreError::InvalidModel`] when a slot is not a revolute (or continuous) joint, a pair's
/// axes or origins are not mirror images, or `stance` is not the mirror image of itself under
/// the map (the observation holds `q − q̃`).
pub fn joint_mirror(model: &Model, map: &LegMap, stance: &[f64; 12]) -> Result<SignedPermutation> {
    let mut sign = [1.0f32; 12];
    for s in 0..12 {
        let t = MIRROR_SLOT[s];
        let asym = |reason: String| {
            Err(CoreError::InvalidModel {
                element: format!("joint \"{}\"", model.joints[map.joints[s]].name),
                reason,
            })
        };
        let joint = &model.joints[map.joints[s]];
        // A rotation's axis mirrors as an axial vector, a translation's would not.
        if !matches!(joint.kind, JointKind::Revolute | JointKind::Continuous) {
            return asym(format!(
                "a {} joint: the mirror maps revolute legs only",
                joint.kind.name()
            ));
        }
        let frame = |slot: usize| -> (Vec3, Vec3) {
            let j = map.joints[slot];
            let (r, p) = frame_in_base(model, j);
            (r * model.joints[j].axis, p)
        };
        let ((a, pa), (b, pb)) = (frame(s), frame(t));
        if (Vec3::new(pa.x, -pa.y, pa.z) - pb).norm() > ORIGIN_TOLERANCE {
            return asym(format!(
                "its origin {:?} in the base frame is not a mirror image of {}'s {:?}: the \
                 robot is not left–right symmetric",
                [pa.x, pa.y, pa.z],
                slot_name(t),
                [pb.x, pb.y, pb.z]
            ));
        }
        let m = Vec3::new(-a.x, a.y, -a.z);
        sign[s] = if (m - b).norm() < 1e-6 {
            1.0
        } else if (m + b).norm() < 1e-6 {
            -1.0
        } else {
            return asym(format!(
                "its axis {:?} is not a mirror image of {}'s {:?}: the robot is not left–right \
                 symmetric",
                [a.x, a.y, a.z],
                slot_name(t),
                [b.x, b.y, b.z]
            ));
        };
        if (stance[s] - f64::from(sign[s]) * stance[t]).abs() > 1e-9 {
            return asym(format!(
                "the stance ({} rad) is not the mirror image of {}'s ({} rad)",
                stance[s],
                slot_name(t),
                stance[t]
            ));
        }
    }
    SignedPermutation::new(MIRROR_SLOT.to_vec(), sign.to_vec())
}

/// The mirror of one robot's observation (layout [`ObsLayout`]) given its joint mirror.
///
/// # Errors
/// [`CoreError::InvalidModel`] when `joint` does not map 12 entries.
pub fn observation_mirror(joint: &SignedPermutation) -> Result<SignedPermutation> {
    if joint.len() != ACTION_DIM {
        return Err(CoreError::InvalidModel {
            element: "mirror map".into(),
            reason: format!("a joint mirror maps 12 entries, this one {}", joint.len()),
        });
    }
    let mut src: Vec<usize> = (0..OBS_DIM).collect();
    let mut sign = alloc::vec![1.0f32; OBS_DIM];
    let mut flip = |i: usize| sign[i] = -1.0;
    flip(ObsLayout::BASE_ANG_VEL.start);
    flip(ObsLayout::BASE_ANG_VEL.start + 2);
    flip(ObsLayout::PROJECTED_GRAVITY.start + 1);
    flip(ObsLayout::COMMAND_VEL_XY.start + 1);
    flip(ObsLayout::COMMAND_YAW);
    flip(ObsLayout::TARGET_POS.start + 1);
    for block in [
        ObsLayout::JOINT_POS,
        ObsLayout::JOINT_VEL,
        ObsLayout::PREV_ACTION,
    ] {
        for s in 0..12 {
            src[block.start + s] = block.start + joint.src[s];
            sign[block.start + s] = joint.sign[s];
        }
    }
    SignedPermutation::new(src, sign)
}

/// The mirror of the critic state (layout [`StateLayout`]) from the robots' observation
/// mirrors.
///
/// # Errors
/// [`CoreError::InvalidModel`] when an observation mirror is not [`OBS_DIM`] wide.
pub fn state_mirror(
    launcher: &SignedPermutation,
    jumper: &SignedPermutation,
) -> Result<SignedPermutation> {
    let mut src: Vec<usize> = (0..STATE_DIM).collect();
    let mut sign = alloc::vec![1.0f32; STATE_DIM];
    for (block, m) in [
        (StateLayout::OBS_LAUNCHER, launcher),
        (StateLayout::OBS_JUMPER, jumper),
    ] {
        if m.len() != OBS_DIM {
            return Err(CoreError::InvalidModel {
                element: "mirror map".into(),
                reason: format!(
                    "an observation mirror maps {OBS_DIM} entries, this one {}",
                    m.len()
                ),
            });
        }
        for i in 0..OBS_DIM {
            src[block.start + i] = block.start + m.src[i];
            sign[block.start + i] = m.sign[i];
        }
    }
    sign[StateLayout::POS_DIFF.start + 1] = -1.0;
    SignedPermutation::new(src, sign)
}

/// Every mirror the Co-jump task needs, per robot (`[launcher, jumper]`) and for the state.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskMirror {
    /// Each robot's observation mirror ([`OBS_DIM`]).
    pub observations: [SignedPermutation; 2],
    /// Each robot's action mirror ([`ACTION_DIM`]: its joint mirror).
    pub actions: [SignedPermutation; 2],
    /// The critic state's mirror ([`STATE_DIM`]).
    pub state: SignedPermutation,
}

impl TaskMirror {
    /// The mirrors from both robots' joint mirrors.
    ///
    /// # Errors
    /// As [`observation_mirror`].
    pub fn from_joints(launcher: SignedPermutation, jumper: SignedPermutation) -> Result<Self> {
        let ol = observation_mirror(&launcher)?;
        let oj = observation_mirror(&jumper)?;
        let state = state_mirror(&ol, &oj)?;
        Ok(TaskMirror {
            observations: [ol, oj],
            actions: [launcher, jumper],
            state,
        })
    }
}
