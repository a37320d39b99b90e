//! Helpers shared by the tests that drive the `cojump` binary.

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
