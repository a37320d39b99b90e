//! A hand-written multilayer perceptron: Linear layers with ELU between them (none after the
//! last), f32, batch-major, manual backward, Adam. Matmuls go through faer.
//!
//! Layout: a batch of `n` rows of width `f` is one contiguous `n·f` slice, row `j` at
//! `j·f..(j+1)·f` — to faer that is a column-major `f × n` matrix, so a layer is
//! `Y (out × n) = W (out × in) · X (in × n) + b`. `W` is stored column-major (`W[o, i]` at
//! `i·out + o`). All parameters live in one flat vector (weights then bias per layer) and the
//! gradients in another of the same layout, which makes Adam, grad-norm clipping and
//! checkpointing one loop each.
//!
//! Every buffer a forward/backward pass needs is in an [`MlpWorkspace`] sized once for a
//! maximum batch; passes on up to that many rows allocate nothing.

use cojump_core::policy::elu;
use faer::{Accum, MatMut, MatRef, Par};
use rand_core::RngCore;
use serde::{Deserialize, Serialize};

use crate::error::{shape, Result, TrainError};

/// The paper's hidden sizes (actor and critic).
pub const PAPER_HIDDEN: [usize; 4] = [512, 512, 256, 128];

/// `dst = a · b` (or `+=`) by faer, then a clean SIMD state on this thread.
///
/// faer's AVX-512 kernels return with the upper halves of the vector registers dirty. Until a
/// `vzeroupper`, every legacy-SSE instruction on that thread — all the elementwise loops of
/// the default x86-64 build: bias + ELU, ELU′, bias gradients, Adam — pays a merge penalty:
/// the forward's bias + ELU pass ran 4× slower after a GEMM than before it (5.8 against
/// 1.4 ns per element on this project's machine), a third of the paper actor's forward.
fn matmul(dst: MatMut<f32>, accum: Accum, a: MatRef<f32>, b: MatRef<f32>, alpha: f32, par: Par) {
    faer::linalg::matmul::matmul(dst, accum, a, b, alpha, par);
    clear_upper_simd_state();
}

/// `vzeroupper` where the CPU has AVX (see [`matmul`]); nothing elsewhere.
#[inline]
fn clear_upper_simd_state() {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: the CPU supports AVX (checked just above). The instruction only zeroes the
        // upper halves of the vector registers, which code compiled without AVX (this
        // function and its callers) never keeps a value in.
        unsafe { std::arch::x86_64::_mm256_zeroupper() }
    }
}

/// faer parallelism for a thread count: 1 → sequential, `n` → `n` tasks on rayon's global pool.
pub fn par_for_threads(threads: usize) -> Par {
    if threads <= 1 {
        Par::Seq
    } else {
        Par::rayon(threads)
    }
}

/// A uniform f32 in `[0, 1)` from 24 random bits.
pub(crate) fn uniform01(rng: &mut impl RngCore) -> f32 {
    (rng.next_u32() >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// A Linear + ELU stack.
#[derive(Debug, Clone, PartialEq)]
pub struct Mlp {
    sizes: Vec<usize>,
    params: Vec<f32>,
    grads: Vec<f32>,
    w_off: Vec<usize>,
    b_off: Vec<usize>,
}

impl Mlp {
    /// A network `sizes[0] → sizes[1] → … → sizes[last]`, initialised like torch's
    /// `nn.Linear` (weights and biases uniform in `±1/√fan_in`).
    ///
    /// # Errors
    /// [`TrainError::Config`] when there are fewer than two sizes or a size is 0.
    pub fn new(sizes: &[usize], rng: &mut impl RngCore) -> Result<Self> {
        let mut mlp = Mlp::zeros(sizes)?;
        for l in 0..mlp.num_layers() {
            let bound = 1.0 / (sizes[l] as f32).sqrt();
            let (w0, b0) = (mlp.w_off[l], mlp.b_off[l]);
            let end = b0 + sizes[l + 1];
            for p in &mut mlp.params[w0..end] {
                *p = (2.0 * uniform01(rng) - 1.0) * bound;
            }
        }
        Ok(mlp)
    }

    /// A network of the given sizes with all parameters 0 (to be filled by a checkpoint).
    ///
    /// # Errors
    /// As [`Mlp::new`].
    pub fn zeros(sizes: &[usize]) -> Result<Self> {
        if sizes.len() < 2 {
            return Err(TrainError::Config {
                field: "network sizes",
                reason: format!("need input and output sizes, got {sizes:?}"),
            });
        }
        if sizes.contains(&0) {
            return Err(TrainError::Config {
                field: "network sizes",
                reason: format!("a layer has size 0: {sizes:?}"),
            });
        }
        let mut w_off = Vec::new();
        let mut b_off = Vec::new();
        let mut n = 0;
        for l in 0..sizes.len() - 1 {
            w_off.push(n);
            n += sizes[l] * sizes[l + 1];
            b_off.push(n);
            n += sizes[l + 1];
        }
        Ok(Mlp {
            sizes: sizes.to_vec(),
            params: vec![0.0; n],
            grads: vec![0.0; n],
            w_off,
            b_off,
        })
    }

    /// `[input, hidden…, output]`.
    pub fn sizes(&self) -> &[usize] {
        &self.sizes
    }

    /// Number of Linear layers.
    pub fn num_layers(&self) -> usize {
        self.sizes.len() - 1
    }

    /// Input width.
    pub fn input_dim(&self) -> usize {
        self.sizes[0]
    }

    /// Output width.
    pub fn output_dim(&self) -> usize {
        self.sizes[self.sizes.len() - 1]
    }

    /// All parameters (per layer: weights column-major `out × in`, then bias).
    pub fn params(&self) -> &[f32] {
        &self.params
    }

    /// All parameters, mutable.
    pub fn params_mut(&mut self) -> &mut [f32] {
        &mut self.params
    }

    /// Gradients of the last [`Mlp::backward`], same layout as [`Mlp::params`].
    pub fn grads(&self) -> &[f32] {
        &self.grads
    }

    /// Parameters and gradients together (for an optimiser step).
    pub fn params_and_grads(&mut self) -> (&mut [f32], &mut [f32]) {
        (&mut self.params, &mut self.grads)
    }

    /// Layer `l`'s weights (column-major `out × in`).
    pub fn weight(&self, l: usize) -> &[f32] {
        &self.params[self.w_off[l]..self.b_off[l]]
    }

    /// Layer `l`'s bias.
    pub fn bias(&self, l: usize) -> &[f32] {
        &self.params[self.b_off[l]..self.b_off[l] + self.sizes[l + 1]]
    }

    /// Multiply-accumulates of one forward pass per row.
    pub fn macs_per_row(&self) -> usize {
        (0..self.num_layers())
            .map(|l| self.sizes[l] * self.sizes[l + 1])
            .sum()
    }

    /// A workspace for batches of up to `capacity` rows.
    pub fn workspace(&self, capacity: usize) -> MlpWorkspace {
        let widest = self.sizes.iter().copied().max().unwrap_or(1);
        MlpWorkspace {
            capacity,
            rows: 0,
            acts: self
                .sizes
                .iter()
                .map(|&s| vec![0.0; s * capacity])
                .collect(),
            delta: vec![0.0; widest * capacity],
            delta2: vec![0.0; widest * capacity],
            dw_scratch: vec![
                0.0;
                self.w_off
                    .iter()
                    .zip(&self.b_off)
                    .map(|(w, b)| b - w)
                    .max()
                    .unwrap_or(0)
            ],
        }
    }

    fn check_ws(&self, ws: &MlpWorkspace, rows: usize) -> Result<()> {
        if ws.acts.len() != self.sizes.len()
            || ws
                .acts
                .iter()
                .zip(&self.sizes)
                .any(|(a, &s)| a.len() != s * ws.capacity)
        {
            return Err(TrainError::Config {
                field: "workspace",
                reason: "built for another network".into(),
            });
        }
        if rows > ws.capacity {
            return Err(shape("batch rows (workspace capacity)", ws.capacity, rows));
        }
        Ok(())
    }

    /// Forward pass on `x` (`rows × input`), caching every activation in `ws` for
    /// [`Mlp::backward`]. Returns the output (`rows × output`).
    ///
    /// # Errors
    /// [`TrainError::Shape`] when `x` is not a whole number of rows or exceeds the capacity.
    pub fn forward<'w>(&self, ws: &'w mut MlpWorkspace, x: &[f32], par: Par) -> Result<&'w [f32]> {
        let nin = self.input_dim();
        if !x.len().is_multiple_of(nin) {
            return Err(shape("mlp input (multiple of input width)", nin, x.len()));
        }
        let rows = x.len() / nin;
        self.check_ws(ws, rows)?;
        ws.rows = rows;
        ws.acts[0][..x.len()].copy_from_slice(x);
        let last = self.num_layers() - 1;
        for l in 0..=last {
            let (fi, fo) = (self.sizes[l], self.sizes[l + 1]);
            let (lo, hi) = ws.acts.split_at_mut(l + 1);
            let src = &lo[l][..rows * fi];
            let dst = &mut hi[0][..rows * fo];
            let w = MatRef::from_column_major_slice(self.weight(l), fo, fi);
            let xs = MatRef::from_column_major_slice(src, fi, rows);
            matmul(
                MatMut::from_column_major_slice_mut(dst, fo, rows),
                Accum::Replace,
                w,
                xs,
                1.0f32,
                par,
            );
            let b = self.bias(l);
            if l < last {
                for row in dst.chunks_exact_mut(fo) {
                    for (y, &bo) in row.iter_mut().zip(b) {
                        *y = elu(*y + bo);
                    }
                }
            } else {
                for row in dst.chunks_exact_mut(fo) {
                    for (y, &bo) in row.iter_mut().zip(b) {
                        *y += bo;
                    }
                }
            }
        }
        Ok(&ws.acts[last + 1][..rows * self.output_dim()])
    }

    /// Backward pass of the last [`Mlp::forward`] on `ws`: `dy` is ∂loss/∂output
    /// (`rows × output`); the parameter gradients **replace** [`Mlp::grads`].
    ///
    /// # Errors
    /// [`TrainError::Shape`] when `dy` does not match the forward's output.
    pub fn backward(&mut self, ws: &mut MlpWorkspace, dy: &[f32], par: Par) -> Result<()> {
        let rows = ws.rows;
        self.check_ws(ws, rows)?;
        if dy.len() != rows * self.output_dim() {
            return Err(shape(
                "mlp output gradient",
                rows * self.output_dim(),
                dy.len(),
            ));
        }
        ws.delta[..dy.len()].copy_from_slice(dy);
        for l in (0..self.num_layers()).rev() {
            let (fi, fo) = (self.sizes[l], self.sizes[l + 1]);
            let d = &ws.delta[..rows * fo];
            let x = &ws.acts[l][..rows * fi];
            let dmat = MatRef::from_column_major_slice(d, fo, rows);
            let (gw, gb) = self.grads[self.w_off[l]..self.b_off[l] + fo].split_at_mut(fo * fi);
            // dW (out × in) = D (out × n) · Xᵀ (n × in)
            weight_grad(gw, d, x, fo, fi, rows, par, &mut ws.dw_scratch);
            gb.fill(0.0);
            for row in d.chunks_exact(fo) {
                for (g, &v) in gb.iter_mut().zip(row) {
                    *g += v;
                }
            }
            if l > 0 {
                let w = &self.params[self.w_off[l]..self.b_off[l]];
                let d2 = &mut ws.delta2[..rows * fi];
                // dX (in × n) = Wᵀ (in × out) · D (out × n)
                matmul(
                    MatMut::from_column_major_slice_mut(d2, fi, rows),
                    Accum::Replace,
                    MatRef::from_column_major_slice(w, fo, fi).transpose(),
                    dmat,
                    1.0f32,
                    par,
                );
                // ELU'(z) from its output y: 1 where y > 0, y + 1 = eᶻ elsewhere.
                for (g, &y) in d2.iter_mut().zip(x) {
                    *g *= if y > 0.0 { 1.0 } else { y + 1.0 };
                }
                std::mem::swap(&mut ws.delta, &mut ws.delta2);
            }
        }
        Ok(())
    }
}

/// `gw (fo × fi) = D (fo × rows) · Xᵀ (rows × fi)`. faer parallelises this long-`k` product
/// poorly (measured here: 78 GFLOP/s on one thread, 32 on two), so with two or more threads
/// the batch is split in halves, each half multiplied on its own thread and the partial
/// products summed.
fn weight_grad(
    gw: &mut [f32],
    d: &[f32],
    x: &[f32],
    fo: usize,
    fi: usize,
    rows: usize,
    par: Par,
    scratch: &mut [f32],
) {
    let gemm = |out: &mut [f32], d: &[f32], x: &[f32], rows: usize, par: Par| {
        matmul(
            MatMut::from_column_major_slice_mut(out, fo, fi),
            Accum::Replace,
            MatRef::from_column_major_slice(d, fo, rows),
            MatRef::from_column_major_slice(x, fi, rows).transpose(),
            1.0f32,
            par,
        );
    };
    let threads = par.degree();
    if threads < 2 || rows < 512 {
        gemm(gw, d, x, rows, par);
        return;
    }
    let sub = par_for_threads(threads / 2);
    let half = rows / 2;
    let (d0, d1) = d.split_at(half * fo);
    let (x0, x1) = x.split_at(half * fi);
    let part = &mut scratch[..fo * fi];
    rayon::join(
        || gemm(gw, d0, x0, half, sub),
        || gemm(part, d1, x1, rows - half, sub),
    );
    for (g, &p) in gw.iter_mut().zip(part.iter()) {
        *g += p;
    }
}

/// Activation and gradient buffers of an [`Mlp`] for batches of up to `capacity` rows.
#[derive(Debug, Clone)]
pub struct MlpWorkspace {
    capacity: usize,
    rows: usize,
    acts: Vec<Vec<f32>>,
    delta: Vec<f32>,
    delta2: Vec<f32>,
    dw_scratch: Vec<f32>,
}

impl MlpWorkspace {
    /// The largest batch this workspace takes.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// The output of the last forward pass (`rows × output`).
    pub fn output(&self) -> &[f32] {
        let last = self.acts.len() - 1;
        let w = self.acts[last].len() / self.capacity.max(1);
        &self.acts[last][..self.rows * w]
    }
}

/// Adam's constants (torch defaults).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AdamConfig {
    /// First-moment decay.
    pub beta1: f32,
    /// Second-moment decay.
    pub beta2: f32,
    /// Denominator epsilon.
    pub eps: f32,
}

impl Default for AdamConfig {
    fn default() -> Self {
        AdamConfig {
            beta1: 0.9,
            beta2: 0.999,
            eps: 1e-8,
        }
    }
}

/// Adam state for one parameter vector (torch's update rule, bias-corrected).
#[derive(Debug, Clone, PartialEq)]
pub struct Adam {
    /// Constants.
    pub config: AdamConfig,
    /// Steps taken.
    pub t: u64,
    /// First moments.
    pub m: Vec<f32>,
    /// Second moments.
    pub v: Vec<f32>,
}

impl Adam {
    /// Fresh state for `n` parameters.
    pub fn new(n: usize, config: AdamConfig) -> Self {
        Adam {
            config,
            t: 0,
            m: vec![0.0; n],
            v: vec![0.0; n],
        }
    }

    /// One step with learning rate `lr`.
    ///
    /// # Errors
    /// [`TrainError::Shape`] when `params`, `grads` and the state differ in length.
    pub fn step(&mut self, params: &mut [f32], grads: &[f32], lr: f32) -> Result<()> {
        if params.len() != self.m.len() || grads.len() != self.m.len() {
            return Err(shape(
                "adam parameters",
                self.m.len(),
                params.len().min(grads.len()),
            ));
        }
        self.t += 1;
        let AdamConfig { beta1, beta2, eps } = self.config;
        let bc1 = 1.0 - beta1.powi(self.t.min(i32::MAX as u64) as i32);
        let bc2 = 1.0 - beta2.powi(self.t.min(i32::MAX as u64) as i32);
        let step = lr / bc1;
        let inv_sqrt_bc2 = 1.0 / bc2.sqrt();
        for (((p, &g), m), v) in params
            .iter_mut()
            .zip(grads)
            .zip(self.m.iter_mut())
            .zip(self.v.iter_mut())
        {
            *m = beta1 * *m + (1.0 - beta1) * g;
            *v = beta2 * *v + (1.0 - beta2) * g * g;
            *p -= step * *m / (v.sqrt() * inv_sqrt_bc2 + eps);
        }
        Ok(())
    }
}
