//! Deployment inference: a [`Policy`] maps one robot's observation to its action, and
//! [`MlpPolicy`] is the trained actor (a Linear + ELU stack, f32) with its observation
//! normaliser folded in. Pure math, `no_std` + `alloc`, no autodiff, no allocation per call.
//!
//! The trainers (`cojump-trainers`) export to this module's byte format; this crate never
//! depends on them, so a robot's controller links only `cojump-core`.
//!
//! # The `.cjpol` byte format (version 1, all little-endian)
//!
//! | field | type | meaning |
//! |---|---|---|
//! | magic | 8 bytes | `b"CJPOLv01"` |
//! | `L` | u32 | number of Linear layers (≥ 1); ELU after every layer but the last |
//! | sizes | `L + 1` × u32 | input size, hidden sizes…, output size (each 1 ..= 65 536) |
//! | clip | f32 | the normalised observation is clamped to `[-clip, clip]` (finite, > 0) |
//! | mean | `sizes[0]` × f32 | the normaliser's mean |
//! | denom | `sizes[0]` × f32 | the normaliser's `std + ε` (finite, > 0) |
//! | per layer `l` | `out·in` × f32, then `out` × f32 | weights row by output (`w[o·in + i]`), then biases |
//! | checksum | u64 | FNV-1a 64 of every byte before it |
//!
//! The normalised input is `clamp((x − mean) / denom, −clip, clip)`, computed in f32 exactly as
//! the trainer computes it, and ELU uses [`elu`] (a branch-free polynomial exponential) on both
//! sides, so exported actions equal the trainer's deterministic (mean) actions up to matmul
//! summation order.

use alloc::vec;
use alloc::vec::Vec;

/// A deterministic controller for one agent.
pub trait Policy {
    /// Length of the observation [`Policy::act`] reads.
    fn obs_dim(&self) -> usize;
    /// Length of the action [`Policy::act`] writes.
    fn action_dim(&self) -> usize;
    /// Writes the action for `obs` into `action`. Allocates nothing.
    ///
    /// # Errors
    /// [`PolicyError::Dimension`] when a slice has the wrong length,
    /// [`PolicyError::NonFinite`] when the observation holds NaN or ±∞.
    fn act(&mut self, obs: &[f32], action: &mut [f32]) -> Result<(), PolicyError>;
}

/// Why a policy refused its input or a byte image.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PolicyError {
    /// The image does not start with `CJPOLv01`.
    #[error("not a cojump policy file (bad magic)")]
    BadMagic,
    /// The image ends before a field.
    #[error("policy file truncated: {what} needs byte {needed}, the file has {got}")]
    Truncated {
        /// The field being read.
        what: &'static str,
        /// Bytes needed up to the end of that field.
        needed: usize,
        /// Bytes present.
        got: usize,
    },
    /// The checksum at the end does not match the content.
    #[error("policy file corrupt: checksum {found:#018x}, content hashes to {expected:#018x}")]
    Checksum {
        /// Hash of the content.
        expected: u64,
        /// Hash stored in the file.
        found: u64,
    },
    /// Bytes follow the checksum.
    #[error("policy file has {0} unexpected bytes after its checksum")]
    TrailingBytes(usize),
    /// A size or constant is out of range.
    #[error("policy {what} is invalid: {value}")]
    Invalid {
        /// The field.
        what: &'static str,
        /// Its value, for the message.
        value: f64,
    },
    /// A slice has the wrong length.
    #[error("{what}: expected length {expected}, got {got}")]
    Dimension {
        /// What was given.
        what: &'static str,
        /// Length needed.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// A policy of a set that must share one architecture differs from the first.
    #[error("policy {index} differs from the first in its {what}")]
    Mismatch {
        /// What differs (`layer sizes`, `clip`).
        what: &'static str,
        /// Its position in the set.
        index: usize,
    },
    /// A value is NaN or infinite.
    #[error("{what}[{index}] is not finite")]
    NonFinite {
        /// What was given.
        what: &'static str,
        /// First offending index.
        index: usize,
    },
}

/// The file magic of format version 1.
pub const MAGIC: &[u8; 8] = b"CJPOLv01";
/// Largest layer width the loader accepts (guards against absurd allocations).
pub const MAX_WIDTH: usize = 65_536;

/// `exp(x)` for `x ≤ 0` (larger inputs are treated as 0), branch-free so loops over it
/// vectorise: range reduction by `ln 2` (rounding by the 1.5·2²³ trick, whose float bits also
/// hold the integer `n`), degree-7 Taylor polynomial on `|r| ≤ ln2 / 2` (relative error
/// ≈ 1e-7), scaling by building `2ⁿ`'s bits. Inputs below −87 give ≈ 1.6e-38.
#[inline(always)]
pub fn exp_nonpositive(x: f32) -> f32 {
    let x = x.clamp(-87.0, 0.0);
    let big = x * core::f32::consts::LOG2_E + 12_582_912.0;
    let n = big - 12_582_912.0;
    let r = (x - n * 0.693_145_75) - n * 1.428_606_8e-6;
    let p = 1.0
        + r * (1.0
            + r * (0.5
                + r * (1.0 / 6.0
                    + r * (1.0 / 24.0
                        + r * (1.0 / 120.0 + r * (1.0 / 720.0 + r * (1.0 / 5040.0)))))));
    // The low mantissa bits of `big` are n (two's complement); 2ⁿ = (n + 127) << 23.
    let bits = big.to_bits().wrapping_sub(0x4B40_0000).wrapping_add(127) << 23;
    p * f32::from_bits(bits)
}

/// ELU with α = 1: `x` for `x > 0`, `exp(x) − 1` otherwise (via [`exp_nonpositive`]); NaN
/// stays NaN.
#[inline(always)]
pub fn elu(x: f32) -> f32 {
    let neg = exp_nonpositive(x) - 1.0;
    if x > 0.0 || x.is_nan() {
        x
    } else {
        neg
    }
}

/// FNV-1a 64-bit hash (the format's checksum).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// A Linear + ELU stack with its observation normaliser (see the [module docs](self)).
#[derive(Debug, Clone, PartialEq)]
pub struct MlpPolicy {
    sizes: Vec<usize>,
    clip: f32,
    mean: Vec<f32>,
    denom: Vec<f32>,
    /// Per layer: weights row by output (`out × in`).
    weights: Vec<Vec<f32>>,
    biases: Vec<Vec<f32>>,
    // Two ping-pong buffers of the widest layer: `act` allocates nothing.
    buf_a: Vec<f32>,
    buf_b: Vec<f32>,
}

impl MlpPolicy {
    /// Builds a policy from its parts: `sizes = [input, hidden…, output]`, per layer weights
    /// (`out·in`, row by output) and biases (`out`), and the normaliser (`mean`, `denom`,
    /// `clip`).
    ///
    /// # Errors
    /// [`PolicyError::Invalid`] / [`PolicyError::Dimension`] / [`PolicyError::NonFinite`]
    /// when sizes, lengths or values are inconsistent.
    pub fn new(
        sizes: Vec<usize>,
        weights: Vec<Vec<f32>>,
        biases: Vec<Vec<f32>>,
        mean: Vec<f32>,
        denom: Vec<f32>,
        clip: f32,
    ) -> Result<Self, PolicyError> {
        if sizes.len() < 2 {
            return Err(PolicyError::Invalid {
                what: "layer count",
                value: sizes.len().saturating_sub(1) as f64,
            });
        }
        for &s in &sizes {
            if s == 0 || s > MAX_WIDTH {
                return Err(PolicyError::Invalid {
                    what: "layer size",
                    value: s as f64,
                });
            }
        }
        if !(clip.is_finite() && clip > 0.0) {
            return Err(PolicyError::Invalid {
                what: "clip",
                value: f64::from(clip),
            });
        }
        let n = sizes.len() - 1;
        if weights.len() != n || biases.len() != n {
            return Err(PolicyError::Dimension {
                what: "layers",
                expected: n,
                got: weights.len().min(biases.len()),
            });
        }
        check_vec("mean", &mean, sizes[0])?;
        check_vec("denom", &denom, sizes[0])?;
        if let Some(i) = denom.iter().position(|&d| d <= 0.0) {
            return Err(PolicyError::Invalid {
                what: "denom",
                value: f64::from(denom[i]),
            });
        }
        for l in 0..n {
            check_vec("weights", &weights[l], sizes[l] * sizes[l + 1])?;
            check_vec("biases", &biases[l], sizes[l + 1])?;
        }
        let width = sizes.iter().copied().max().unwrap_or(1);
        Ok(MlpPolicy {
            sizes,
            clip,
            mean,
            denom,
            weights,
            biases,
            buf_a: vec![0.0; width],
            buf_b: vec![0.0; width],
        })
    }

    /// `[input, hidden…, output]`.
    pub fn sizes(&self) -> &[usize] {
        &self.sizes
    }

    /// The observation normaliser: `(mean, denom, clip)` (see the [module docs](self)).
    pub fn normalizer(&self) -> (&[f32], &[f32], f32) {
        (&self.mean, &self.denom, self.clip)
    }

    /// Layer `l`'s weights (`out × in`, row by output) and biases; `l < sizes().len() − 1`.
    pub fn layer(&self, l: usize) -> (&[f32], &[f32]) {
        (&self.weights[l], &self.biases[l])
    }

    /// The parameter-wise mean of `policies`, which share one architecture and clip: every
    /// weight and bias, and the normaliser's mean and denom, averaged in f64 and rounded once
    /// (so the mean of copies of one policy is that policy, bit for bit).
    ///
    /// Meant for snapshots of one run taken on one task, a few hundred iterations apart
    /// (checkpoint averaging: the deterministic score of a single snapshot moves by up to
    /// ~15 points between neighbours, and their mean sits nearer the middle of the basin
    /// they wander in). Policies from different runs have no reason to share a basin, and
    /// their mean is no policy at all. The normalisers of snapshots of one run move slowly,
    /// so averaging their mean and denom term by term stands in for averaging the affine map
    /// they define.
    ///
    /// # Errors
    /// [`PolicyError::Invalid`] for an empty set, [`PolicyError::Mismatch`] for a policy
    /// whose layer sizes or clip differ from the first's.
    pub fn average(policies: &[MlpPolicy]) -> Result<Self, PolicyError> {
        let Some(first) = policies.first() else {
            return Err(PolicyError::Invalid {
                what: "policy count",
                value: 0.0,
            });
        };
        for (index, p) in policies.iter().enumerate().skip(1) {
            if p.sizes != first.sizes {
                return Err(PolicyError::Mismatch {
                    what: "layer sizes",
                    index,
                });
            }
            if p.clip.to_bits() != first.clip.to_bits() {
                return Err(PolicyError::Mismatch {
                    what: "clip",
                    index,
                });
            }
        }
        let k = policies.len() as f64;
        let mean_of = |get: &dyn Fn(&MlpPolicy) -> &[f32]| -> Vec<f32> {
            (0..get(first).len())
                .map(|i| (policies.iter().map(|p| f64::from(get(p)[i])).sum::<f64>() / k) as f32)
                .collect()
        };
        let layers = first.weights.len();
        MlpPolicy::new(
            first.sizes.clone(),
            (0..layers).map(|l| mean_of(&|p| &p.weights[l])).collect(),
            (0..layers).map(|l| mean_of(&|p| &p.biases[l])).collect(),
            mean_of(&|p| &p.mean),
            mean_of(&|p| &p.denom),
            first.clip,
        )
    }

    /// Serialises to the `.cjpol` format.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::new();
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&((self.sizes.len() - 1) as u32).to_le_bytes());
        for &s in &self.sizes {
            out.extend_from_slice(&(s as u32).to_le_bytes());
        }
        out.extend_from_slice(&self.clip.to_le_bytes());
        let put = |out: &mut Vec<u8>, v: &[f32]| {
            for x in v {
                out.extend_from_slice(&x.to_le_bytes());
            }
        };
        put(&mut out, &self.mean);
        put(&mut out, &self.denom);
        for l in 0..self.weights.len() {
            put(&mut out, &self.weights[l]);
            put(&mut out, &self.biases[l]);
        }
        let h = fnv1a64(&out);
        out.extend_from_slice(&h.to_le_bytes());
        out
    }

    /// Parses the `.cjpol` format, checking magic, sizes, checksum and finiteness.
    ///
    /// # Errors
    /// Every [`PolicyError`] variant but `Dimension` names what is wrong with the image.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, PolicyError> {
        let mut r = Reader { bytes, pos: 0 };
        if r.take("magic", 8)? != MAGIC {
            return Err(PolicyError::BadMagic);
        }
        let n = r.u32("layer count")? as usize;
        if n == 0 || n > 64 {
            return Err(PolicyError::Invalid {
                what: "layer count",
                value: n as f64,
            });
        }
        let mut sizes = Vec::with_capacity(n + 1);
        for _ in 0..=n {
            let s = r.u32("sizes")? as usize;
            if s == 0 || s > MAX_WIDTH {
                return Err(PolicyError::Invalid {
                    what: "layer size",
                    value: s as f64,
                });
            }
            sizes.push(s);
        }
        // Check the full length before allocating, so a forged header cannot ask for GBs.
        let mut floats = 1 + 2 * sizes[0];
        for l in 0..n {
            floats += sizes[l] * sizes[l + 1] + sizes[l + 1];
        }
        let needed = r.pos + 4 * floats + 8;
        if bytes.len() < needed {
            return Err(PolicyError::Truncated {
                what: "parameters",
                needed,
                got: bytes.len(),
            });
        }
        if bytes.len() > needed {
            return Err(PolicyError::TrailingBytes(bytes.len() - needed));
        }
        let expected = fnv1a64(&bytes[..needed - 8]);
        let found = u64::from_le_bytes(bytes[needed - 8..].try_into().unwrap_or([0; 8]));
        if expected != found {
            return Err(PolicyError::Checksum { expected, found });
        }
        let clip = r.f32s("clip", 1)?[0];
        let mean = r.f32s("mean", sizes[0])?;
        let denom = r.f32s("denom", sizes[0])?;
        let mut weights = Vec::with_capacity(n);
        let mut biases = Vec::with_capacity(n);
        for l in 0..n {
            weights.push(r.f32s("weights", sizes[l] * sizes[l + 1])?);
            biases.push(r.f32s("biases", sizes[l + 1])?);
        }
        MlpPolicy::new(sizes, weights, biases, mean, denom, clip)
    }
}

fn check_vec(what: &'static str, v: &[f32], len: usize) -> Result<(), PolicyError> {
    if v.len() != len {
        return Err(PolicyError::Dimension {
            what,
            expected: len,
            got: v.len(),
        });
    }
    if let Some(index) = v.iter().position(|x| !x.is_finite()) {
        return Err(PolicyError::NonFinite { what, index });
    }
    Ok(())
}

struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, what: &'static str, n: usize) -> Result<&'a [u8], PolicyError> {
        let end = self.pos + n;
        if end > self.bytes.len() {
            return Err(PolicyError::Truncated {
                what,
                needed: end,
                got: self.bytes.len(),
            });
        }
        let s = &self.bytes[self.pos..end];
        self.pos = end;
        Ok(s)
    }

    fn u32(&mut self, what: &'static str) -> Result<u32, PolicyError> {
        let b = self.take(what, 4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }

    fn f32s(&mut self, what: &'static str, n: usize) -> Result<Vec<f32>, PolicyError> {
        let b = self.take(what, 4 * n)?;
        Ok(b.chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect())
    }
}

/// `Σ a[i]·b[i]` with 8 independent f32 accumulators (vectorises).
#[inline]
fn dot(a: &[f32], b: &[f32]) -> f32 {
    let mut acc = [0.0f32; 8];
    let ca = a.chunks_exact(8);
    let cb = b.chunks_exact(8);
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..8 {
            acc[k] += x[k] * y[k];
        }
    }
    let mut s = 0.0;
    for (x, y) in ra.iter().zip(rb) {
        s += x * y;
    }
    s + ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7]))
}

impl Policy for MlpPolicy {
    fn obs_dim(&self) -> usize {
        self.sizes[0]
    }

    fn action_dim(&self) -> usize {
        self.sizes[self.sizes.len() - 1]
    }

    fn act(&mut self, obs: &[f32], action: &mut [f32]) -> Result<(), PolicyError> {
        let (nin, nout) = (self.obs_dim(), self.action_dim());
        if obs.len() != nin {
            return Err(PolicyError::Dimension {
                what: "obs",
                expected: nin,
                got: obs.len(),
            });
        }
        if action.len() != nout {
            return Err(PolicyError::Dimension {
                what: "action",
                expected: nout,
                got: action.len(),
            });
        }
        if let Some(index) = obs.iter().position(|x| !x.is_finite()) {
            return Err(PolicyError::NonFinite { what: "obs", index });
        }
        for i in 0..nin {
            self.buf_a[i] = ((obs[i] - self.mean[i]) / self.denom[i]).clamp(-self.clip, self.clip);
        }
        let n = self.weights.len();
        for l in 0..n {
            let (fi, fo) = (self.sizes[l], self.sizes[l + 1]);
            let (src, dst) = if l % 2 == 0 {
                (&self.buf_a, &mut self.buf_b)
            } else {
                (&self.buf_b, &mut self.buf_a)
            };
            let w = &self.weights[l];
            let b = &self.biases[l];
            for o in 0..fo {
                let y = dot(&w[o * fi..(o + 1) * fi], &src[..fi]) + b[o];
                dst[o] = if l + 1 < n { elu(y) } else { y };
            }
        }
        let last = if n % 2 == 1 { &self.buf_b } else { &self.buf_a };
        action.copy_from_slice(&last[..nout]);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_matches_libm() {
        let mut x = -90.0f32;
        while x <= 0.0 {
            let e = libm::expf(x);
            let got = exp_nonpositive(x);
            assert!((got - e).abs() <= 2e-7 * e + 1e-37, "x {x}: {got} vs {e}");
            x += 0.0137;
        }
        assert_eq!(elu(1.5), 1.5);
        assert!(elu(f32::NAN).is_nan());
        assert_eq!(exp_nonpositive(0.0), 1.0);
        assert!((elu(-1.0) - (libm::expf(-1.0) - 1.0)).abs() < 1e-7);
    }

    use proptest::prelude::*;

    /// A policy of `sizes` whose parameters are drawn from `seed` (a small LCG), normaliser
    /// `mean` / `denom` given.
    fn policy_from(sizes: &[usize], seed: u64, mean: Vec<f32>, denom: Vec<f32>) -> MlpPolicy {
        let mut x = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
        let mut next = move || {
            x = x
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((x >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
        };
        let n = sizes.len() - 1;
        let weights = (0..n)
            .map(|l| (0..sizes[l] * sizes[l + 1]).map(|_| next()).collect())
            .collect();
        let biases = (0..n)
            .map(|l| (0..sizes[l + 1]).map(|_| next()).collect())
            .collect();
        MlpPolicy::new(sizes.to_vec(), weights, biases, mean, denom, 5.0).unwrap()
    }

    proptest! {
        /// The mean of copies of one policy is that policy, bit for bit.
        #[test]
        fn average_of_copies_is_the_policy(seed in any::<u64>(), k in 1usize..6) {
            let p = policy_from(&[3, 5, 2], seed, vec![0.5, -1.0, 2.0], vec![1.0, 0.25, 3.0]);
            let copies = vec![p.clone(); k];
            prop_assert_eq!(MlpPolicy::average(&copies).unwrap(), p);
        }

        /// With one Linear layer and one normaliser, the averaged policy's action is the mean
        /// of the policies' actions (the map is affine in the parameters).
        #[test]
        fn average_of_linear_policies_averages_actions(
            seeds in proptest::collection::vec(any::<u64>(), 1..5),
            obs in proptest::array::uniform3(-10.0f32..10.0),
        ) {
            let (mean, denom) = (vec![0.5, -1.0, 2.0], vec![1.0, 0.25, 3.0]);
            let mut pols: Vec<MlpPolicy> = seeds
                .iter()
                .map(|&s| policy_from(&[3, 2], s, mean.clone(), denom.clone()))
                .collect();
            let mut avg = MlpPolicy::average(&pols).unwrap();
            let mut want = [0.0f64; 2];
            for p in &mut pols {
                let mut a = [0.0f32; 2];
                p.act(&obs, &mut a).unwrap();
                for (w, x) in want.iter_mut().zip(a) {
                    *w += f64::from(x) / seeds.len() as f64;
                }
            }
            let mut got = [0.0f32; 2];
            avg.act(&obs, &mut got).unwrap();
            for (g, w) in got.iter().zip(want) {
                prop_assert!((f64::from(*g) - w).abs() <= 1e-5 * (1.0 + w.abs()), "{got:?} vs {want:?}");
            }
        }
    }

    #[test]
    fn average_refuses_an_empty_set_and_other_architectures() {
        let n = || (vec![0.0; 3], vec![1.0; 3]);
        let a = policy_from(&[3, 4, 2], 1, n().0, n().1);
        let b = policy_from(&[3, 5, 2], 2, n().0, n().1);
        assert_eq!(
            MlpPolicy::average(&[]),
            Err(PolicyError::Invalid {
                what: "policy count",
                value: 0.0
            })
        );
        assert_eq!(
            MlpPolicy::average(&[a.clone(), a.clone(), b]),
            Err(PolicyError::Mismatch {
                what: "layer sizes",
                index: 2
            })
        );
        let c = MlpPolicy::from_bytes(&a.to_bytes()).unwrap();
        let (w, bias) = (0..2).map(|l| c.layer(l)).fold(
            (Vec::new(), Vec::new()),
            |(mut w, mut b), (lw, lb)| {
                w.push(lw.to_vec());
                b.push(lb.to_vec());
                (w, b)
            },
        );
        let c = MlpPolicy::new(vec![3, 4, 2], w, bias, n().0, n().1, 4.0).unwrap();
        let e = MlpPolicy::average(&[a, c]).unwrap_err();
        assert_eq!(
            e,
            PolicyError::Mismatch {
                what: "clip",
                index: 1
            }
        );
        assert_eq!(e.to_string(), "policy 1 differs from the first in its clip");
    }

    #[test]
    fn roundtrip_and_refusals() {
        let p = MlpPolicy::new(
            vec![3, 4, 2],
            vec![
                (0..12).map(|i| i as f32 * 0.1 - 0.5).collect(),
                vec![0.3; 8],
            ],
            vec![vec![0.1; 4], vec![-0.2; 2]],
            vec![0.0, 1.0, 2.0],
            vec![1.0, 2.0, 0.5],
            5.0,
        )
        .unwrap();
        let bytes = p.to_bytes();
        let mut q = MlpPolicy::from_bytes(&bytes).unwrap();
        assert_eq!(p, q);
        let mut a = [0.0; 2];
        q.act(&[0.5, -1.0, 3.0], &mut a).unwrap();
        assert!(a.iter().all(|x| x.is_finite()));
        assert!(matches!(
            MlpPolicy::from_bytes(&bytes[..bytes.len() - 3]),
            Err(PolicyError::Truncated { .. })
        ));
        let mut bad = bytes.clone();
        bad[40] ^= 1;
        assert!(matches!(
            MlpPolicy::from_bytes(&bad),
            Err(PolicyError::Checksum { .. })
        ));
        assert_eq!(
            MlpPolicy::from_bytes(b"nope"),
            Err(PolicyError::Truncated {
                what: "magic",
                needed: 8,
                got: 4
            })
        );
        assert!(matches!(
            q.act(&[f32::NAN, 0.0, 0.0], &mut a),
            Err(PolicyError::NonFinite { .. })
        ));
        assert!(matches!(
            q.act(&[0.0; 2], &mut a),
            Err(PolicyError::Dimension { .. })
        ));
    }
}
