"""Exported actors: cojump.load_policy (the Rust forward pass) against numpy, and the ONNX
model (Policy.to_onnx, `cojump export --onnx`) against it with onnxruntime, to 1e-5."""

from __future__ import annotations

import struct

import numpy as np
import onnx
import onnxruntime as ort
import pytest

import cojump
from conftest import REPO, run_cli

PAPER = [52, 512, 512, 256, 128, 12]


def fnv1a64(data: bytes) -> int:
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


def write_cjpol(path, sizes, weights, mean, denom, clip):
    """The `.cjpol` format of cojump_core::policy, written from its documentation."""
    out = bytearray(b"CJPOLv01")
    out += struct.pack("<I", len(sizes) - 1)
    out += struct.pack(f"<{len(sizes)}I", *sizes)
    out += struct.pack("<f", clip)
    out += np.asarray(mean, "<f4").tobytes() + np.asarray(denom, "<f4").tobytes()
    for w, b in weights:
        out += np.asarray(w, "<f4").tobytes() + np.asarray(b, "<f4").tobytes()
    out += struct.pack("<Q", fnv1a64(bytes(out)))
    path.write_bytes(bytes(out))


def random_actor(sizes, seed):
    rng = np.random.default_rng(seed)
    weights = []
    for fi, fo in zip(sizes[:-1], sizes[1:]):
        bound = 1.0 / np.sqrt(fi)
        weights.append((rng.uniform(-bound, bound, (fo, fi)).astype(np.float32),
                        rng.uniform(-bound, bound, fo).astype(np.float32)))
    mean = rng.normal(0, 1, sizes[0]).astype(np.float32)
    denom = rng.uniform(0.2, 3.0, sizes[0]).astype(np.float32)
    return weights, mean, denom


def numpy_forward(x, weights, mean, denom, clip):
    h = np.clip((x - mean) / denom, -clip, clip).astype(np.float64)
    for k, (w, b) in enumerate(weights):
        h = h @ w.T.astype(np.float64) + b
        if k + 1 < len(weights):
            h = np.where(h > 0, h, np.expm1(np.minimum(h, 0)))
    return h


def onnx_run(model_bytes_or_path, x):
    sess = ort.InferenceSession(model_bytes_or_path, providers=["CPUExecutionProvider"])
    assert [i.name for i in sess.get_inputs()] == ["obs"]
    assert sess.get_inputs()[0].shape[0] == "batch"
    return sess.run(["action"], {"obs": x})[0]


@pytest.mark.parametrize("sizes", [PAPER, [52, 16, 12]])
def test_rust_forward_pass_onnx_and_numpy_agree(tmp_path, sizes):
    weights, mean, denom = random_actor(sizes, seed=len(sizes))
    clip = 5.0
    path = tmp_path / "actor.cjpol"
    write_cjpol(path, sizes, weights, mean, denom, clip)
    pol = cojump.load_policy(path)
    assert pol.sizes == sizes
    rng = np.random.default_rng(1)
    # Observations far enough out that the clip is active on some inputs.
    x = (mean + denom * 4.0 * rng.standard_normal((300, 52))).astype(np.float32)
    rust = pol.act(x)
    assert rust.shape == (300, 12) and rust.dtype == np.float32
    np.testing.assert_allclose(rust, numpy_forward(x, weights, mean, denom, clip), atol=1e-5, rtol=0)
    np.testing.assert_array_equal(pol.act(x[7]), rust[7])

    model = pol.onnx_bytes("launcher")
    m = onnx.load_from_string(model)
    onnx.checker.check_model(m, full_check=True)
    assert m.graph.name == "launcher"
    for n in (1, 5, 300):  # the batch dimension is dynamic
        got = onnx_run(model, x[:n])
        assert got.shape == (n, 12)
        np.testing.assert_allclose(got, rust[:n], atol=1e-5, rtol=0)
    pol.to_onnx(tmp_path / "a.onnx")
    assert (tmp_path / "a.onnx").read_bytes() == pol.onnx_bytes()


def test_bad_policy_files_raise_policy_error_naming_the_file(tmp_path):
    missing = tmp_path / "nope.cjpol"
    with pytest.raises(cojump.PolicyError, match=f"^{missing}: "):
        cojump.load_policy(missing)
    weights, mean, denom = random_actor([52, 8, 12], 0)
    p = tmp_path / "a.cjpol"
    write_cjpol(p, [52, 8, 12], weights, mean, denom, 5.0)
    data = bytearray(p.read_bytes())
    data[60] ^= 1
    p.write_bytes(bytes(data))
    with pytest.raises(cojump.PolicyError, match=f"^{p}: policy file corrupt: checksum"):
        cojump.load_policy(p)
    write_cjpol(p, [52, 8, 12], weights, mean, denom, 5.0)
    pol = cojump.load_policy(p)
    with pytest.raises(cojump.PolicyError, match=r"expected shape \(n, 52\)"):
        pol.act(np.zeros((3, 51), np.float32))
    bad = np.zeros((2, 52), np.float32)
    bad[1, 3] = np.inf
    with pytest.raises(cojump.PolicyError, match=r"row 1: obs\[3\] is not finite"):
        pol.act(bad)


# The tiny export config tests/onnx.rs trains too.
TINY = (REPO / "tests" / "fixtures" / "tiny-export.toml").read_text()


def test_cli_export_onnx_matches_the_exported_actors(tmp_path):
    cfg = tmp_path / "tiny.toml"
    cfg.write_text(TINY)
    run, exp = tmp_path / "run", tmp_path / "exp"
    r = run_cli("train", "--config", str(cfg), "--iterations", "1", "--out", str(run),
                "--threads", "1", "--quiet")
    assert r.returncode == 0, r.stderr
    r = run_cli("export", "--checkpoint", str(run), "--out", str(exp), "--onnx")
    assert r.returncode == 0, r.stderr
    files = [p.split("/")[-1] for p in __import__("json").loads(r.stdout)["files"]]
    assert "launcher.onnx" in files and "jumper.onnx" in files
    rng = np.random.default_rng(2)
    for robot in cojump.AGENTS:
        pol = cojump.load_policy(exp / f"{robot}.cjpol")
        assert pol.sizes == [52, 32, 16, 12]
        x = (3.0 * rng.standard_normal((64, 52))).astype(np.float32)
        onnx.checker.check_model(onnx.load(str(exp / f"{robot}.onnx")), full_check=True)
        np.testing.assert_allclose(onnx_run(str(exp / f"{robot}.onnx"), x), pol.act(x), atol=1e-5, rtol=0)
    # cojump.export writes the same files.
    doc = cojump.export(run, tmp_path / "exp2", onnx=True)
    assert len(doc["files"]) == len(files)
    for name in ("launcher.onnx", "jumper.onnx", "launcher.cjpol"):
        assert (tmp_path / "exp2" / name).read_bytes() == (exp / name).read_bytes()
    with pytest.raises(cojump.ConfigError, match="not a run directory|checkpoint"):
        cojump.export(tmp_path / "nothing", tmp_path / "exp3")
