//! `cojump export --onnx`: the ONNX files sit next to the actors, encode exactly them, and
//! onnxruntime (PyPI, run by `tests/reference/onnx_ref.py`) computes the Rust forward pass
//! ([`MlpPolicy`]) to 1e-5 at any batch size.
//!
//! The Python interpreter is `$COJUMP_ONNX_PYTHON`, else `.venv-py/bin/python` (made by
//! `scripts/setup-python.sh`). Without onnxruntime there the comparison is skipped with a
//! notice — unless `COJUMP_REQUIRE_ONNX=1` (set by `.ci/run`), where it fails.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use cojump::core::policy::{MlpPolicy, Policy as _};
use cojump_testkit::cli;
use cojump_testkit::rng::Rng;
use common::{cojump, s};
use serde_json::{json, Value};

const TOL: f32 = 1e-5;

/// The tiny export config `python/tests/test_policy_onnx.py` trains too.
const TINY: &str = include_str!("fixtures/tiny-export.toml");

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The interpreter with onnx and onnxruntime, or `None` (printed) where it may be skipped.
fn python() -> Option<PathBuf> {
    cli::python_with(
        "COJUMP_ONNX_PYTHON",
        root().join(".venv-py/bin/python"),
        "onnx, onnxruntime",
        "COJUMP_REQUIRE_ONNX",
        "scripts/setup-python.sh",
    )
}

/// An actor of `sizes` with torch-like initial weights and a non-trivial normaliser.
fn random_actor(sizes: &[usize], seed: u64) -> MlpPolicy {
    let mut rng = Rng(seed);
    let (mut w, mut b) = (Vec::new(), Vec::new());
    for l in 0..sizes.len() - 1 {
        let bound = 1.0 / (sizes[l] as f32).sqrt();
        w.push(
            (0..sizes[l] * sizes[l + 1])
                .map(|_| bound * rng.sym_f32())
                .collect(),
        );
        b.push((0..sizes[l + 1]).map(|_| bound * rng.sym_f32()).collect());
    }
    let mean = (0..sizes[0]).map(|_| 2.0 * rng.sym_f32()).collect();
    let denom = (0..sizes[0])
        .map(|_| 0.2 + 3.0 * rng.uniform_f32())
        .collect();
    MlpPolicy::new(sizes.to_vec(), w, b, mean, denom, 5.0).unwrap()
}

/// `rows` observations around the normaliser's mean, wide enough that the clip acts on some.
fn observations(pol: &MlpPolicy, rows: usize, seed: u64) -> Vec<f32> {
    let mut rng = Rng(seed);
    let (mean, denom, _) = pol.normalizer();
    (0..rows)
        .flat_map(|_| {
            mean.iter()
                .zip(denom)
                .map(|(m, d)| m + d * (8.0 * rng.sym_f32()))
                .collect::<Vec<_>>()
        })
        .collect()
}

/// The Rust forward pass, row by row.
fn rust_actions(pol: &mut MlpPolicy, obs: &[f32]) -> Vec<f32> {
    let (nin, nout) = (pol.obs_dim(), pol.action_dim());
    let mut out = vec![0.0; obs.len() / nin * nout];
    for (o, a) in obs.chunks_exact(nin).zip(out.chunks_exact_mut(nout)) {
        pol.act(o, a).unwrap();
    }
    out
}

fn write_f32(path: &Path, v: &[f32]) {
    let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
    std::fs::write(path, bytes).unwrap();
}

/// Runs each `(model, obs, cols)` through onnxruntime: `(report, output)` per job.
fn onnxruntime(py: &Path, dir: &Path, jobs: &[(&Path, &[f32], usize)]) -> Vec<(Value, Vec<f32>)> {
    let mut spec = Vec::new();
    for (k, (model, obs, cols)) in jobs.iter().enumerate() {
        let (x, y) = (
            dir.join(format!("obs{k}.f32")),
            dir.join(format!("out{k}.f32")),
        );
        write_f32(&x, obs);
        spec.push(
            json!({"model": model, "obs": x, "rows": obs.len() / cols, "cols": cols, "out": y}),
        );
    }
    let job = dir.join("job.json");
    std::fs::write(&job, serde_json::to_vec(&spec).unwrap()).unwrap();
    let out = Command::new(py)
        .arg(root().join("tests/reference/onnx_ref.py"))
        .arg(&job)
        .output()
        .expect("python runs");
    assert!(
        out.status.success(),
        "onnx_ref.py failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let reports: Vec<Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(reports.len(), jobs.len());
    reports
        .into_iter()
        .enumerate()
        .map(|(k, r)| {
            let bytes = std::fs::read(dir.join(format!("out{k}.f32"))).unwrap();
            let y = bytes
                .chunks_exact(4)
                .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
                .collect();
            (r, y)
        })
        .collect()
}

/// The largest `|a − b|`, asserting equal lengths.
fn max_diff(a: &[f32], b: &[f32]) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f32::max)
}

#[test]
fn onnxruntime_computes_the_rust_forward_pass() {
    let Some(py) = python() else { return };
    let d = common::scratch("onnx", "ort");
    // The paper's actor and a one-hidden-layer one; batch sizes 1, 7 and 300 on one model
    // each (the batch dimension is symbolic).
    let mut cases = Vec::new();
    for (k, sizes) in [vec![52, 512, 512, 256, 128, 12], vec![52, 16, 12]]
        .into_iter()
        .enumerate()
    {
        let pol = random_actor(&sizes, 0x5eed + k as u64);
        let path = d.join(format!("actor{k}.onnx"));
        std::fs::write(&path, cojump::onnx::policy_to_onnx(&pol, "jumper")).unwrap();
        cases.push((pol, path));
    }
    let mut jobs_obs = Vec::new();
    for (k, (pol, path)) in cases.iter().enumerate() {
        for (b, rows) in [1usize, 7, 300].into_iter().enumerate() {
            jobs_obs.push((k, path.clone(), observations(pol, rows, 1 + b as u64)));
        }
    }
    let jobs: Vec<(&Path, &[f32], usize)> = jobs_obs
        .iter()
        .map(|(_, p, o)| (p.as_path(), o.as_slice(), 52))
        .collect();
    let results = onnxruntime(&py, &d, &jobs);
    for ((k, _, obs), (report, got)) in jobs_obs.iter().zip(results) {
        let pol = &mut cases[*k].0;
        let rows = obs.len() / 52;
        assert_eq!(report["graph"], "jumper");
        assert_eq!(report["opset"], json!([cojump::onnx::OPSET]));
        assert_eq!(report["input"], json!(["obs", ["batch", 52]]));
        assert_eq!(report["output"], json!(["action", ["batch", 12]]));
        assert_eq!(report["shape"], json!([rows, 12]));
        let want = rust_actions(pol, obs);
        let diff = max_diff(&got, &want);
        assert!(
            diff <= TOL,
            "actor {k}, {rows} rows: onnxruntime differs from the Rust forward pass by {diff:e}"
        );
        // The comparison can fail: the actions are not all (near) zero.
        assert!(
            want.iter().any(|a| a.abs() > 0.05),
            "actor {k}: trivial actions"
        );
    }
}

#[test]
fn export_onnx_writes_one_model_per_actor() {
    let d = common::scratch("onnx", "run");
    let cfg = d.join("tiny.toml");
    std::fs::write(&cfg, TINY).unwrap();
    let (run, exp) = (d.join("run"), d.join("exp"));
    let (code, _, err) = common::train(&cfg, &run, &["--iterations", "1", "--quiet"]);
    assert_eq!(code, 0, "{err}");

    // Without --onnx: no ONNX files.
    let export = |extra: &[&str]| {
        let mut args = vec!["export", "--checkpoint", s(&run), "--out", s(&exp)];
        args.extend(extra);
        cojump(&args)
    };
    let (code, _, err) = export(&[]);
    assert_eq!(code, 0, "{err}");
    assert!(!exp.join("launcher.onnx").exists());

    let (code, out, err) = export(&["--onnx"]);
    assert_eq!(code, 0, "{err}");
    let files: Value = serde_json::from_str(&out).unwrap();
    let files: Vec<&str> = files["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    let mut actors = Vec::new();
    for robot in ["launcher", "jumper"] {
        let onnx = exp.join(format!("{robot}.onnx"));
        assert!(files.contains(&onnx.to_str().unwrap()), "{files:?}");
        let pol =
            MlpPolicy::from_bytes(&std::fs::read(exp.join(format!("{robot}.cjpol"))).unwrap())
                .unwrap();
        assert_eq!(
            std::fs::read(&onnx).unwrap(),
            ::cojump::onnx::policy_to_onnx(&pol, robot),
            "{robot}"
        );
        actors.push((robot, pol, onnx));
    }
    // No temp files left behind.
    for e in std::fs::read_dir(&exp).unwrap() {
        let name = e.unwrap().file_name().into_string().unwrap();
        assert!(!name.contains(".tmp"), "{name}");
    }

    // The exported files under onnxruntime: the actors' actions.
    let Some(py) = python() else { return };
    let obs: Vec<Vec<f32>> = actors
        .iter()
        .enumerate()
        .map(|(k, (_, pol, _))| observations(pol, 64, 10 + k as u64))
        .collect();
    let jobs: Vec<(&Path, &[f32], usize)> = actors
        .iter()
        .zip(&obs)
        .map(|((_, _, p), o)| (p.as_path(), o.as_slice(), 52))
        .collect();
    let results = onnxruntime(&py, &d, &jobs);
    for (((robot, pol, _), o), (report, got)) in actors.iter_mut().zip(&obs).zip(results) {
        assert_eq!(report["graph"], *robot);
        let diff = max_diff(&got, &rust_actions(pol, o));
        assert!(diff <= TOL, "{robot}: onnxruntime differs by {diff:e}");
    }
}

#[test]
fn export_onnx_of_a_missing_run_is_a_clear_error() {
    let d = common::scratch("onnx", "missing");
    let (code, out, err) = cojump(&[
        "export",
        "--checkpoint",
        d.join("nothing").to_str().unwrap(),
        "--out",
        d.join("exp").to_str().unwrap(),
        "--onnx",
    ]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(err.starts_with("error: "), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(!d.join("exp/launcher.onnx").exists());
}
