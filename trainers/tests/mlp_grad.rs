//! Backward pass and Adam of the hand-written MLP against references.
//!
//! The MLP runs in f32; the reference is an f64 forward of the same parameters (exact `exp`)
//! differentiated by central finite differences in f64 (h = 1e-6, error ≈ 1e-10), so the only
//! error left is the f32 network's own rounding: gradients must agree to 1e-3 relative to the
//! gradient's largest entry (f32 rounding over these sizes is ≈ 1e-6).

use cojump_trainers::mlp::{Adam, AdamConfig, Mlp};
use faer::Par;
use proptest::prelude::*;
use rand_pcg::Pcg64Mcg;

fn ref_forward(sizes: &[usize], p: &[f64], x: &[f64], rows: usize) -> Vec<f64> {
    let mut cur = x.to_vec();
    let mut off = 0;
    for l in 0..sizes.len() - 1 {
        let (fi, fo) = (sizes[l], sizes[l + 1]);
        let w = &p[off..off + fi * fo];
        let b = &p[off + fi * fo..off + fi * fo + fo];
        off += fi * fo + fo;
        let mut next = vec![0.0; rows * fo];
        for j in 0..rows {
            for o in 0..fo {
                let mut s = b[o];
                for i in 0..fi {
                    s += w[i * fo + o] * cur[j * fi + i];
                }
                next[j * fo + o] = if l + 2 < sizes.len() {
                    if s > 0.0 {
                        s
                    } else {
                        s.exp_m1()
                    }
                } else {
                    s
                };
            }
        }
        cur = next;
    }
    cur
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn backward_matches_finite_differences(
        sizes in prop::collection::vec(1usize..7, 2..6),
        rows in 1usize..6,
        seed in any::<u64>(),
        xs in prop::collection::vec(-2.0f32..2.0, 36),
        cs in prop::collection::vec(-1.0f32..1.0, 36),
    ) {
        let mut rng = Pcg64Mcg::new(u128::from(seed) | 1);
        let mut mlp = Mlp::new(&sizes, &mut rng).unwrap();
        // Bigger weights than the default init, so ELU's negative side is exercised.
        for p in mlp.params_mut() { *p *= 2.0; }
        let nin = sizes[0];
        let nout = sizes[sizes.len() - 1];
        let x: Vec<f32> = (0..rows * nin).map(|k| xs[k % xs.len()] * (1.0 + k as f32 * 0.01)).collect();
        let c: Vec<f32> = (0..rows * nout).map(|k| cs[k % cs.len()]).collect();
        let mut ws = mlp.workspace(rows + 2);
        let y = mlp.forward(&mut ws, &x, Par::Seq).unwrap().to_vec();

        let p64: Vec<f64> = mlp.params().iter().map(|&v| f64::from(v)).collect();
        let x64: Vec<f64> = x.iter().map(|&v| f64::from(v)).collect();
        let y64 = ref_forward(&sizes, &p64, &x64, rows);
        for (a, b) in y.iter().zip(&y64) {
            prop_assert!((f64::from(*a) - b).abs() <= 1e-5 * (1.0 + b.abs()), "forward {a} vs {b}");
        }

        mlp.backward(&mut ws, &c, Par::Seq).unwrap();
        let g = mlp.grads().to_vec();
        let loss = |p: &[f64]| -> f64 {
            ref_forward(&sizes, p, &x64, rows).iter().zip(&c).map(|(y, &c)| y * f64::from(c)).sum()
        };
        let h = 1e-6;
        let mut fd = vec![0.0; p64.len()];
        for k in 0..p64.len() {
            let mut p = p64.clone();
            p[k] += h;
            let lp = loss(&p);
            p[k] -= 2.0 * h;
            let lm = loss(&p);
            fd[k] = (lp - lm) / (2.0 * h);
        }
        let scale = fd.iter().fold(1e-3f64, |m, v| m.max(v.abs()));
        for k in 0..fd.len() {
            prop_assert!(
                (f64::from(g[k]) - fd[k]).abs() <= 1e-3 * scale,
                "param {k}: backward {} vs finite difference {} (sizes {sizes:?}, rows {rows})", g[k], fd[k]
            );
        }
    }
}

/// Adam against torch's formula, written out in f64.
#[test]
fn adam_matches_torch_formula() {
    let mut p = vec![0.5f32, -1.0, 2.0];
    let mut adam = Adam::new(3, AdamConfig::default());
    let (mut m, mut v) = ([0.0f64; 3], [0.0f64; 3]);
    let mut p64: Vec<f64> = p.iter().map(|&x| f64::from(x)).collect();
    for t in 1..=5 {
        let g: Vec<f32> = p.iter().map(|&x| 2.0 * x + t as f32 * 0.1).collect();
        adam.step(&mut p, &g, 1e-2).unwrap();
        for k in 0..3 {
            let gk = 2.0 * p64[k] + t as f64 * 0.1;
            m[k] = 0.9 * m[k] + 0.1 * gk;
            v[k] = 0.999 * v[k] + 0.001 * gk * gk;
            let mh = m[k] / (1.0 - 0.9f64.powi(t));
            let vh = v[k] / (1.0 - 0.999f64.powi(t));
            p64[k] -= 1e-2 * mh / (vh.sqrt() + 1e-8);
        }
    }
    for k in 0..3 {
        assert!(
            (f64::from(p[k]) - p64[k]).abs() < 1e-5,
            "{} vs {}",
            p[k],
            p64[k]
        );
    }
    assert!(adam.step(&mut p, &[0.0; 2], 1e-2).is_err());
}

/// Bad sizes are refused, not panicked on.
#[test]
fn refuses_bad_shapes() {
    let mut rng = Pcg64Mcg::new(7);
    assert!(Mlp::new(&[3], &mut rng).is_err());
    assert!(Mlp::new(&[3, 0, 2], &mut rng).is_err());
    let mut mlp = Mlp::new(&[3, 4, 2], &mut rng).unwrap();
    let mut ws = mlp.workspace(2);
    assert!(mlp.forward(&mut ws, &[0.0; 4], Par::Seq).is_err());
    assert!(mlp.forward(&mut ws, &[0.0; 9], Par::Seq).is_err());
    mlp.forward(&mut ws, &[0.0; 6], Par::Seq).unwrap();
    assert!(mlp.backward(&mut ws, &[0.0; 3], Par::Seq).is_err());
    let mut other = Mlp::new(&[3, 5, 2], &mut rng).unwrap().workspace(2);
    assert!(mlp.forward(&mut other, &[0.0; 6], Par::Seq).is_err());
}

/// Two threads (the split weight-gradient GEMM) give the single thread's gradients up to f32
/// summation order.
#[test]
fn two_threads_match_one() {
    let mut rng = Pcg64Mcg::new(3);
    let sizes = [7, 33, 17, 5];
    let mut mlp = Mlp::new(&sizes, &mut rng).unwrap();
    let rows = 1500;
    let x: Vec<f32> = (0..rows * 7)
        .map(|k| ((k * 37) % 101) as f32 * 0.02 - 1.0)
        .collect();
    let dy: Vec<f32> = (0..rows * 5)
        .map(|k| ((k * 13) % 17) as f32 * 0.01 - 0.08)
        .collect();
    let mut ws = mlp.workspace(rows);
    mlp.forward(&mut ws, &x, Par::Seq).unwrap();
    mlp.backward(&mut ws, &dy, Par::Seq).unwrap();
    let g1 = mlp.grads().to_vec();
    let y1 = ws.output().to_vec();
    let par = cojump_trainers::mlp::par_for_threads(2);
    mlp.forward(&mut ws, &x, par).unwrap();
    assert_eq!(ws.output().len(), y1.len());
    mlp.backward(&mut ws, &dy, par).unwrap();
    let scale = g1.iter().fold(0.0f32, |m, v| m.max(v.abs()));
    for (a, b) in g1.iter().zip(mlp.grads()) {
        assert!((a - b).abs() <= 1e-5 * scale, "{a} vs {b}");
    }
}
