//! Running standard scaler (skrl's `RunningStandardScaler`): f64 running mean and variance
//! merged batch by batch with Chan's parallel Welford update, a one-sample prior
//! (`count = 1, mean = 0, var = 1`), `ε = 1e-8`, output clamped to `±clip` (5).
//!
//! The normalisation itself runs in f32 on cached `mean` and `std + ε` — exactly what
//! [`cojump_core::policy::MlpPolicy`] does with the exported values, so deployment matches.

use serde::{Deserialize, Serialize};

/// Per-feature running mean/variance and the f32 constants used to normalise.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunningScaler {
    /// Running means.
    pub mean: Vec<f64>,
    /// Running (population) variances.
    pub var: Vec<f64>,
    /// Samples seen, plus the prior's one.
    pub count: f64,
    /// Clamp of the normalised value.
    pub clip: f32,
    /// When false, [`RunningScaler::normalize`] copies its input unchanged.
    pub enabled: bool,
    #[serde(skip)]
    mean32: Vec<f32>,
    #[serde(skip)]
    denom32: Vec<f32>,
}

/// Denominator epsilon (skrl's).
pub const SCALER_EPS: f64 = 1e-8;

impl RunningScaler {
    /// A scaler for `dim` features.
    pub fn new(dim: usize, clip: f32, enabled: bool) -> Self {
        let mut s = RunningScaler {
            mean: vec![0.0; dim],
            var: vec![1.0; dim],
            count: 1.0,
            clip,
            enabled,
            mean32: Vec::new(),
            denom32: Vec::new(),
        };
        s.refresh();
        s
    }

    /// Number of features.
    pub fn dim(&self) -> usize {
        self.mean.len()
    }

    /// Recomputes the f32 constants (call after deserialising).
    pub fn refresh(&mut self) {
        self.mean32 = self.mean.iter().map(|&m| m as f32).collect();
        self.denom32 = self
            .var
            .iter()
            .map(|&v| (v.max(0.0).sqrt() + SCALER_EPS) as f32)
            .collect();
    }

    /// The f32 mean used by [`RunningScaler::normalize`].
    pub fn mean_f32(&self) -> &[f32] {
        &self.mean32
    }

    /// The f32 `std + ε` used by [`RunningScaler::normalize`].
    pub fn denom_f32(&self) -> &[f32] {
        &self.denom32
    }

    /// Merges a batch (`rows × dim`, row-major) into the statistics (unbiased batch variance,
    /// as torch.var). A batch of one row only moves the mean.
    pub fn update(&mut self, x: &[f32]) {
        let d = self.dim();
        if !self.enabled || d == 0 || x.len() < d {
            return;
        }
        let n = (x.len() / d) as f64;
        for k in 0..d {
            let mut s = 0.0;
            for row in x.chunks_exact(d) {
                s += f64::from(row[k]);
            }
            let mb = s / n;
            let mut ss = 0.0;
            for row in x.chunks_exact(d) {
                let e = f64::from(row[k]) - mb;
                ss += e * e;
            }
            let vb = if n > 1.0 { ss / (n - 1.0) } else { 0.0 };
            let delta = mb - self.mean[k];
            let tot = self.count + n;
            let m2 = self.var[k] * self.count + vb * n + delta * delta * self.count * n / tot;
            self.mean[k] += delta * n / tot;
            self.var[k] = m2 / tot;
        }
        self.count += n;
        self.refresh();
    }

    /// Merges scalar samples (`dim == 1`; values/returns) into the statistics.
    pub fn update_scalar(&mut self, x: &[f64]) {
        if !self.enabled || self.dim() != 1 || x.is_empty() {
            return;
        }
        let n = x.len() as f64;
        let mb = x.iter().sum::<f64>() / n;
        let ss: f64 = x.iter().map(|v| (v - mb) * (v - mb)).sum();
        let vb = if n > 1.0 { ss / (n - 1.0) } else { 0.0 };
        let delta = mb - self.mean[0];
        let tot = self.count + n;
        let m2 = self.var[0] * self.count + vb * n + delta * delta * self.count * n / tot;
        self.mean[0] += delta * n / tot;
        self.var[0] = m2 / tot;
        self.count = tot;
        self.refresh();
    }

    /// Normalises `x` into `out` (both `rows × dim`): `clamp((x − mean) / (std + ε), ±clip)`.
    pub fn normalize(&self, x: &[f32], out: &mut [f32]) {
        let d = self.dim();
        if !self.enabled || d == 0 {
            out.copy_from_slice(x);
            return;
        }
        for (xr, or) in x.chunks_exact(d).zip(out.chunks_exact_mut(d)) {
            for k in 0..d {
                or[k] = ((xr[k] - self.mean32[k]) / self.denom32[k]).clamp(-self.clip, self.clip);
            }
        }
    }

    /// Normalises one scalar feature (`dim == 1`), in f64 (for values and returns).
    pub fn normalize_scalar(&self, x: f64) -> f64 {
        if !self.enabled {
            return x;
        }
        let c = f64::from(self.clip);
        ((x - self.mean[0]) / (self.var[0].max(0.0).sqrt() + SCALER_EPS)).clamp(-c, c)
    }

    /// Inverse of [`RunningScaler::normalize_scalar`] (skrl's `inverse=True`).
    pub fn denormalize_scalar(&self, y: f64) -> f64 {
        if !self.enabled {
            return y;
        }
        let c = f64::from(self.clip);
        self.var[0].max(0.0).sqrt() * y.clamp(-c, c) + self.mean[0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_direct_statistics() {
        let mut s = RunningScaler::new(2, 5.0, true);
        let data: Vec<f32> = (0..200).map(|i| ((i * 37) % 101) as f32 * 0.1).collect();
        for chunk in data.chunks(20) {
            s.update(chunk);
        }
        // Direct statistics of prior (mean 0, var 1, count 1) + data.
        for k in 0..2 {
            let xs: Vec<f64> = data
                .iter()
                .skip(k)
                .step_by(2)
                .map(|&x| f64::from(x))
                .collect();
            let n = xs.len() as f64;
            let mean = xs.iter().sum::<f64>() / (n + 1.0);
            assert!((s.mean[k] - mean).abs() < 1e-9, "{} vs {mean}", s.mean[k]);
        }
        assert_eq!(s.count, 101.0);
    }
}
