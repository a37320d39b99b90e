//! xorshift64*: reproducible random numbers from a seed in a failure message, without a
//! dependency.

/// The xorshift64* stream; `Rng(seed)` starts from a non-zero `seed` as it is, [`Rng::new`]
/// from any seed.
pub struct Rng(pub u64);

impl Rng {
    /// A stream from `seed` (any seed, zero included: it is mixed and made odd first).
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1)
    }

    fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    /// Uniform in `[0, 1)` (53 bits).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// Uniform in `[-1, 1)`.
    pub fn sym(&mut self) -> f64 {
        self.range(-1.0, 1.0)
    }

    /// Uniform in `[0, 1)` as an `f32` (24 bits).
    pub fn uniform_f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u32 << 24) as f32
    }

    /// Uniform in `[-1, 1)` as an `f32`.
    pub fn sym_f32(&mut self) -> f32 {
        2.0 * self.uniform_f32() - 1.0
    }

    /// Puts a random free-flyer base pose into `q[0..7]`: position in `[-1, 1)³`, a uniformly
    /// drawn quaternion normalised.
    pub fn base_pose(&mut self, q: &mut [f64]) {
        for x in &mut q[0..3] {
            *x = self.sym();
        }
        let quat: Vec<f64> = (0..4).map(|_| self.sym()).collect();
        let n = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
        for k in 0..4 {
            q[3 + k] = quat[k] / n;
        }
    }
}
