//! Helpers shared by the tests that drive the `cojump` binary.

use std::path::{Path, PathBuf};

#[allow(unused_imports)] // not every test binary needs a scratch folder
pub use cojump_testkit::cli::scratch;

/// Runs the `cojump` binary from the crate root: `(exit code, stdout, stderr)`.
pub fn cojump(args: &[&str]) -> (i32, String, String) {
    cojump_testkit::cli::run(
        env!("CARGO_BIN_EXE_cojump"),
        env!("CARGO_MANIFEST_DIR"),
        args,
    )
}

/// A task config that trains in well under a second: 1 s episodes, 2 envs, 8-step rollouts,
/// [16, 16] networks, a checkpoint every iteration.
#[allow(dead_code)] // not every test binary trains
pub const TINY: &str = r#"
name = "tiny"
extends = "aliengo-go1-base"

[env.success]
episode_length = 1.0

[train]
envs = 2
checkpoint_every = 1

[train.ppo]
actor_hidden = [16, 16]
critic_hidden = [16, 16]
rollout = 8
"#;

/// Runs the `cojump` binary, asserts it succeeded (showing its stderr) and parses its stdout
/// as JSON.
#[allow(dead_code)] // not every test binary reads JSON
pub fn cojump_json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = cojump(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: {e}: {out}"))
}

/// `cojump eval ARGS… --json` over two seeds of two episodes on one thread: its document.
#[allow(dead_code)] // not every test binary evaluates
pub fn eval_small(args: &[&str]) -> serde_json::Value {
    let mut all = vec![
        "eval",
        "--episodes",
        "2",
        "--seeds",
        "2",
        "--threads",
        "1",
        "--json",
    ];
    all.extend_from_slice(args);
    cojump_json(&all)
}

/// `cojump replay ARGS…`'s JSON summary (asserting success).
#[allow(dead_code)] // not every test binary replays
pub fn replay_json(args: &[&str]) -> serde_json::Value {
    cojump_json(&[&["replay"], args].concat())
}

/// A path as the `&str` an argument list takes.
#[allow(dead_code)] // not every test binary passes paths
pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Runs `cojump train --config CONFIG --out OUT --threads 1 EXTRA…`: `(exit code, stdout,
/// stderr)`.
#[allow(dead_code)] // not every test binary trains
pub fn train(config: &Path, out: &Path, extra: &[&str]) -> (i32, String, String) {
    let args = ["train", "--config", s(config), "--out", s(out)];
    cojump(&[&args[..], &["--threads", "1"], extra].concat())
}

/// [`TINY`] written to `dir/tiny.toml`: its path.
#[allow(dead_code)] // not every test binary trains
pub fn tiny_config(dir: &Path) -> PathBuf {
    let p = dir.join("tiny.toml");
    std::fs::write(&p, TINY).unwrap();
    p
}

/// A PNG's width, height and pixels as RGB (alpha dropped); 8-bit RGB or RGBA only.
#[allow(dead_code)] // not every test binary reads images
pub fn png_rgb(p: &Path) -> (u32, u32, Vec<[u8; 3]>) {
    let file = std::fs::File::open(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    let mut r = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap();
    let mut buf = vec![0; r.output_buffer_size()];
    let info = r.next_frame(&mut buf).unwrap();
    let ch = match info.color_type {
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        c => panic!("unexpected PNG colour type {c:?}"),
    };
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    let rgb = buf[..info.buffer_size()]
        .chunks(ch)
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    (info.width, info.height, rgb)
}
