//! # cojump-trainers
//!
//! On-policy multi-agent training for cojump, on a hand-written MLP:
//!
//! * [`mlp`]: Linear + ELU stacks on faer matmul, manual backward, Adam;
//! * [`scaler`]: running standard scalers (observations, centralized state, values);
//! * [`ppo`]: the PPO core (config = the paper's table, Gaussian policy, GAE, clipped losses,
//!   KL-adaptive learning rate, time-out bootstrapping);
//! * [`env`](mod@env): the [`MultiAgentVecEnv`] trait the trainers drive;
//! * [`trainer`]: the [`Trainer`] for MAPPO, IPPO and single-agent PPO, with per-iteration
//!   [`IterStats`];
//! * [`checkpoint`]: atomic safetensors checkpoints with JSON metadata, bit-exact resume;
//!   export of the deployment policy to [`cojump_core::policy::MlpPolicy`].
//!
//! ```no_run
//! # use cojump_trainers::*;
//! # fn run<E: MultiAgentVecEnv>(mut env: E) -> Result<()> {
//! let config = PpoConfig { mode: Mode::Mappo, seed: 1, ..PpoConfig::default() };
//! let mut trainer = Trainer::new(config, &env)?;
//! env.reset().map_err(|e| TrainError::Env(Box::new(e)))?;
//! for _ in 0..100 {
//!     let stats = trainer.iterate(&mut env)?;
//!     println!("{}", stats.csv_row());
//! }
//! trainer.save("run/checkpoint.safetensors", &serde_json::json!({"stage": 3}))?;
//! std::fs::write("run/jumper.cjpol", trainer.export_policy(1)?.to_bytes()).ok();
//! # Ok(()) }
//! ```

#![warn(missing_docs)]

pub mod checkpoint;
pub mod env;
pub mod error;
pub mod mlp;
pub mod ppo;
pub mod scaler;
pub mod trainer;

pub use env::{EnvMirror, MultiAgentVecEnv};
pub use error::{CheckpointError, Result, TrainError};
pub use mlp::{Adam, AdamConfig, Mlp, MlpWorkspace, PAPER_HIDDEN};
pub use ppo::{Mode, PpoConfig, Symmetry, ValueClip};
pub use scaler::RunningScaler;
pub use trainer::{Agent, AgentStats, EnvDims, IterStats, Trainer, MAX_AGENTS};
