//! Forward / forward+backward+Adam of the paper's actor (52→512→512→256→128→12) and critic
//! (107→…→1), and of the smaller [256, 128, 64] stack, at batch 16384. GFLOP/s counts
//! 2·MACs·batch for a forward and 3× that for a training step (forward, dX and dW), as in
//! `notes/crate-measurements.md`. A reference line times faer's own GEMM first, to show what
//! the (shared) machine gives at that moment.
//!
//! `cargo bench -p cojump-trainers --bench mlp`; threads from `MLP_BENCH_THREADS` (default
//! `1,2`), batch from `MLP_BENCH_BATCH` (16384), repetitions from `MLP_BENCH_REPS` (5). Pin it
//! for clean numbers: `taskset -c 0` for 1 thread, `taskset -c 0,1` for 2.

use std::time::Instant;

use cojump_trainers::mlp::{par_for_threads, Adam, AdamConfig, Mlp, PAPER_HIDDEN};
use faer::prelude::ReborrowMut;
use rand_pcg::Pcg64Mcg;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// Times faer's GEMM `out = a · b` on `t` threads (median of `reps`, at least 3) and prints it
/// as the reference GEMM `label`.
fn reference_gemm(
    label: &str,
    t: usize,
    reps: usize,
    mut out: faer::MatMut<f32>,
    a: faer::MatRef<f32>,
    b: faer::MatRef<f32>,
) {
    let par = par_for_threads(t);
    let mut times = Vec::new();
    for _ in 0..reps.max(3) {
        let t0 = Instant::now();
        faer::linalg::matmul::matmul(out.rb_mut(), faer::Accum::Replace, a, b, 1.0f32, par);
        times.push(t0.elapsed().as_secs_f64());
    }
    let s = median(times);
    let flop = 2.0 * (out.nrows() * out.ncols() * a.ncols()) as f64;
    println!(
        "reference faer GEMM {label}, {t} thread(s): {:.1} ms = {:.1} GFLOP/s",
        s * 1e3,
        flop / s * 1e-9
    );
}

fn main() {
    let threads: Vec<usize> = std::env::var("MLP_BENCH_THREADS")
        .unwrap_or_else(|_| "1,2".into())
        .split(',')
        .filter_map(|s| s.trim().parse().ok())
        .collect();
    let batch: usize = std::env::var("MLP_BENCH_BATCH")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(16_384);
    let reps: usize = std::env::var("MLP_BENCH_REPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    // Reference: faer's own GEMM at the paper's widest layer, to show what the machine gives
    // now, then the backward's weight-gradient GEMM: dW (512×512) = D (512×batch) · Xᵀ.
    let (m, k) = (512usize, 512usize);
    let (a, b) = (vec![0.5f32; m * k], vec![0.25f32; k * batch]);
    let (d, x) = (vec![0.5f32; m * batch], vec![0.25f32; k * batch]);
    let mut c = vec![0.0f32; m * batch];
    let mut w = vec![0.0f32; m * k];
    for &t in &threads {
        let a = faer::MatRef::from_column_major_slice(&a, m, k);
        let b = faer::MatRef::from_column_major_slice(&b, k, batch);
        let c = faer::MatMut::from_column_major_slice_mut(&mut c, m, batch);
        reference_gemm(&format!("512×512 · 512×{batch}"), t, reps, c, a, b);
    }
    for &t in &threads {
        let d = faer::MatRef::from_column_major_slice(&d, m, batch);
        let xt = faer::MatRef::from_column_major_slice(&x, k, batch).transpose();
        let w = faer::MatMut::from_column_major_slice_mut(&mut w, m, k);
        reference_gemm(&format!("dW 512×{batch} · {batch}×512"), t, reps, w, d, xt);
    }
    println!();
    println!(
        "| net | threads | batch | forward ms | forward GFLOP/s | train step ms | train GFLOP/s |"
    );
    println!("|---|---|---|---|---|---|---|");
    let small: &[usize] = &[256, 128, 64];
    for (name, input, hidden, output) in [
        (
            "actor 52→[512,512,256,128]→12",
            52usize,
            &PAPER_HIDDEN[..],
            12usize,
        ),
        ("critic 107→[512,512,256,128]→1", 107, &PAPER_HIDDEN[..], 1),
        ("actor 52→[256,128,64]→12", 52, small, 12),
        ("critic 107→[256,128,64]→1", 107, small, 1),
    ] {
        let mut sizes = vec![input];
        sizes.extend_from_slice(hidden);
        sizes.push(output);
        let mut rng = Pcg64Mcg::new(42);
        let mut mlp = Mlp::new(&sizes, &mut rng).unwrap();
        let mut adam = Adam::new(mlp.params().len(), AdamConfig::default());
        let mut ws = mlp.workspace(batch);
        let x: Vec<f32> = (0..batch * input)
            .map(|k| ((k * 7919) % 1000) as f32 * 0.002 - 1.0)
            .collect();
        let dy: Vec<f32> = (0..batch * output)
            .map(|k| ((k * 31) % 100) as f32 * 1e-4 - 5e-3)
            .collect();
        let fwd_flop = 2.0 * mlp.macs_per_row() as f64 * batch as f64;
        for &t in &threads {
            let par = par_for_threads(t);
            // Warm-up (page-faults the workspace).
            mlp.forward(&mut ws, &x, par).unwrap();
            mlp.backward(&mut ws, &dy, par).unwrap();
            let mut f = Vec::new();
            let mut s = Vec::new();
            for _ in 0..reps {
                let t0 = Instant::now();
                mlp.forward(&mut ws, &x, par).unwrap();
                f.push(t0.elapsed().as_secs_f64());
                let t0 = Instant::now();
                mlp.forward(&mut ws, &x, par).unwrap();
                mlp.backward(&mut ws, &dy, par).unwrap();
                let (p, g) = mlp.params_and_grads();
                adam.step(p, g, 1e-6).unwrap();
                s.push(t0.elapsed().as_secs_f64());
            }
            let (f, s) = (median(f), median(s));
            println!(
                "| {name} | {t} | {batch} | {:.1} | {:.1} | {:.1} | {:.1} |",
                f * 1e3,
                fwd_flop / f * 1e-9,
                s * 1e3,
                3.0 * fwd_flop / s * 1e-9
            );
        }
    }
}
