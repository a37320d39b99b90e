//! Checkpoints: one safetensors file holding every tensor (per agent: actor and critic
//! parameters, log-std, and the three Adam moment pairs) with the JSON metadata embedded in
//! its header under the key `cojump` (config, env sizes, network sizes, scaler statistics,
//! Adam step counts, learning rates, RNG state, counters, per-env episode trackers, a
//! checksum of the tensor bytes, and the caller's opaque `extra` value — curriculum / env
//! state). One file means one atomic write: a temp file in the same directory, `fsync`,
//! `rename`, `fsync` of the directory.
//!
//! Tensors are named `agent{a}.actor`, `agent{a}.critic`, `agent{a}.log_std`,
//! `agent{a}.adam.{actor,critic,log_std}.{m,v}` (all F32, 1-D; the actor/critic layout is
//! [`crate::mlp`]'s flat one). `safetensors`' own readers (Python included) open it.
//!
//! [`Trainer::load`] continues a run bit-for-bit: same seed, same config, same env state →
//! the same parameters and statistics as an uninterrupted run (a trainer built with other
//! hyper-parameters continues under those). It refuses a truncated file,
//! a corrupt one (parse failure or checksum mismatch), and one made for another mode,
//! network or env size, naming the field.

use std::collections::HashMap;
use std::fs;
use std::io::Write;
use std::path::Path;

use rand_pcg::Pcg64Mcg;
use safetensors::tensor::{Dtype, SafeTensorError, SafeTensors, TensorView};
use serde::{Deserialize, Serialize};

use crate::env::MultiAgentVecEnv;
use crate::error::{CheckpointError, Result};
use crate::ppo::{Mode, PpoConfig};
use crate::scaler::RunningScaler;
use crate::trainer::{EnvDims, Trainer};

/// Metadata format version.
pub const FORMAT_VERSION: u32 = 1;
/// Header key of the JSON metadata.
pub const META_KEY: &str = "cojump";

#[derive(Debug, Clone, Serialize, Deserialize)]
struct AgentMeta {
    actor_sizes: Vec<usize>,
    critic_sizes: Vec<usize>,
    lr: f64,
    adam_t: [u64; 3],
    obs_scaler: RunningScaler,
    value_scaler: RunningScaler,
    ep_ret: Vec<f64>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
struct Meta {
    format: u32,
    config: PpoConfig,
    dims: EnvDims,
    agents: Vec<AgentMeta>,
    state_scaler: RunningScaler,
    /// The RNG as its own JSON (a u128 does not survive `serde_json::Value`).
    rng: String,
    iteration: u64,
    total_samples: u64,
    ep_len: Vec<u64>,
    checksum: String,
    extra: serde_json::Value,
}

fn tensor_names(a: usize) -> [String; 9] {
    [
        format!("agent{a}.actor"),
        format!("agent{a}.critic"),
        format!("agent{a}.log_std"),
        format!("agent{a}.adam.actor.m"),
        format!("agent{a}.adam.actor.v"),
        format!("agent{a}.adam.critic.m"),
        format!("agent{a}.adam.critic.v"),
        format!("agent{a}.adam.log_std.m"),
        format!("agent{a}.adam.log_std.v"),
    ]
}

fn to_bytes(v: &[f32]) -> Vec<u8> {
    let mut out = Vec::with_capacity(v.len() * 4);
    for x in v {
        out.extend_from_slice(&x.to_le_bytes());
    }
    out
}

/// FNV-1a over the tensors in name order, as hex.
fn checksum<'a>(mut items: Vec<(&'a str, &'a [u8])>) -> String {
    items.sort_by(|a, b| a.0.cmp(b.0));
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for (name, data) in items {
        for &b in name.as_bytes().iter().chain(data) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    format!("{h:016x}")
}

fn mismatch(
    field: impl Into<String>,
    expected: impl std::fmt::Debug,
    found: impl std::fmt::Debug,
) -> CheckpointError {
    CheckpointError::Mismatch {
        field: field.into(),
        expected: format!("{expected:?}"),
        found: format!("{found:?}"),
    }
}

fn map_st(e: SafeTensorError) -> CheckpointError {
    match e {
        SafeTensorError::HeaderTooSmall
        | SafeTensorError::MetadataIncompleteBuffer
        | SafeTensorError::InvalidHeaderLength => CheckpointError::Truncated(e.to_string()),
        e => CheckpointError::Corrupt(e.to_string()),
    }
}

impl Trainer {
    /// Writes a checkpoint to `path` atomically (temp file in the same directory, fsync,
    /// rename). `extra` is stored as-is (curriculum / env state) and returned by
    /// [`Trainer::load`].
    ///
    /// # Errors
    /// [`CheckpointError::Io`] when the file cannot be written.
    pub fn save(&self, path: impl AsRef<Path>, extra: &serde_json::Value) -> Result<()> {
        let path = path.as_ref();
        let io = |source| CheckpointError::Io {
            path: path.to_path_buf(),
            source,
        };
        let mut blobs: Vec<(String, Vec<u8>)> = Vec::new();
        for (a, ag) in self.agents.iter().enumerate() {
            let names = tensor_names(a);
            let data: [&[f32]; 9] = [
                ag.actor.params(),
                ag.critic.params(),
                &ag.log_std,
                &ag.adam_actor.m,
                &ag.adam_actor.v,
                &ag.adam_critic.m,
                &ag.adam_critic.v,
                &ag.adam_log_std.m,
                &ag.adam_log_std.v,
            ];
            for (n, d) in names.into_iter().zip(data) {
                blobs.push((n, to_bytes(d)));
            }
        }
        let sum = checksum(
            blobs
                .iter()
                .map(|(n, d)| (n.as_str(), d.as_slice()))
                .collect(),
        );
        let meta = Meta {
            format: FORMAT_VERSION,
            config: self.config.clone(),
            dims: self.dims.clone(),
            agents: self
                .agents
                .iter()
                .map(|ag| AgentMeta {
                    actor_sizes: ag.actor.sizes().to_vec(),
                    critic_sizes: ag.critic.sizes().to_vec(),
                    lr: ag.lr,
                    adam_t: [ag.adam_actor.t, ag.adam_critic.t, ag.adam_log_std.t],
                    obs_scaler: ag.obs_scaler.clone(),
                    value_scaler: ag.value_scaler.clone(),
                    ep_ret: ag.ep_ret.clone(),
                })
                .collect(),
            state_scaler: self.state_scaler.clone(),
            rng: serde_json::to_string(&self.rng)
                .map_err(|e| CheckpointError::Corrupt(format!("rng does not serialise: {e}")))?,
            iteration: self.iteration,
            total_samples: self.total_samples,
            ep_len: self.ep_len.clone(),
            checksum: sum,
            extra: extra.clone(),
        };
        let json = serde_json::to_string(&meta)
            .map_err(|e| CheckpointError::Corrupt(format!("metadata does not serialise: {e}")))?;
        let mut views = Vec::with_capacity(blobs.len());
        for (n, d) in &blobs {
            let view = TensorView::new(Dtype::F32, vec![d.len() / 4], d)
                .map_err(|e| CheckpointError::Corrupt(e.to_string()))?;
            views.push((n.as_str(), view));
        }
        let mut info = HashMap::new();
        info.insert(META_KEY.to_string(), json);
        let bytes = safetensors::serialize(views, Some(info))
            .map_err(|e| CheckpointError::Corrupt(e.to_string()))?;

        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => std::path::PathBuf::from("."),
        };
        let file_name = path
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_else(|| "checkpoint".into());
        let tmp = dir.join(format!(".{file_name}.tmp{}", std::process::id()));
        {
            let mut f = fs::File::create(&tmp).map_err(io)?;
            f.write_all(&bytes).map_err(io)?;
            f.sync_all().map_err(io)?;
        }
        if let Err(e) = fs::rename(&tmp, path) {
            let _ = fs::remove_file(&tmp);
            return Err(io(e).into());
        }
        // Persist the rename itself (best effort: not every platform opens directories).
        if let Ok(d) = fs::File::open(&dir) {
            let _ = d.sync_all();
        }
        Ok(())
    }

    /// Loads a checkpoint into this trainer (built with the same mode, network sizes and env
    /// sizes) and returns its `extra` value. Hyper-parameters of this trainer's config (lr
    /// schedule, epochs, the scalers' clamps, …) stay as constructed; the learned state, the
    /// scalers' statistics, optimiser, learning rates (clamped to this config's
    /// `[lr_min, lr_max]`), RNG and counters come from the file. Nothing is changed on error.
    ///
    /// # Errors
    /// [`CheckpointError::Truncated`], [`CheckpointError::Corrupt`] (parse failure, missing
    /// tensor, checksum mismatch), [`CheckpointError::Mismatch`] naming the field that
    /// differs, [`CheckpointError::Io`].
    pub fn load(&mut self, path: impl AsRef<Path>) -> Result<serde_json::Value> {
        let path = path.as_ref();
        let bytes = fs::read(path).map_err(|source| CheckpointError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Ok(self.load_bytes(&bytes)?)
    }

    /// Builds a trainer from a checkpoint alone (its stored config), for `env`, with
    /// `threads` matmul threads; returns it with the `extra` value.
    ///
    /// # Errors
    /// As [`Trainer::load`]; [`CheckpointError::Mismatch`] when `env`'s sizes differ.
    pub fn from_checkpoint<E: MultiAgentVecEnv>(
        path: impl AsRef<Path>,
        env: &E,
        threads: usize,
    ) -> Result<(Trainer, serde_json::Value)> {
        let path = path.as_ref();
        let bytes = fs::read(path).map_err(|source| CheckpointError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let meta = read_meta(&bytes)?.1;
        let mut config = meta.config;
        config.threads = threads.max(1);
        let mut t = Trainer::new(config, env)?;
        let extra = t.load_bytes(&bytes)?;
        Ok((t, extra))
    }

    /// [`Trainer::load`] from an in-memory image.
    ///
    /// # Errors
    /// As [`Trainer::load`].
    pub fn load_bytes(&mut self, bytes: &[u8]) -> Result<serde_json::Value, CheckpointError> {
        self.load_image(bytes, false)
    }

    /// Starts this (fresh) trainer from another run's networks — the paper's fine-tuning
    /// protocol (a new robot, the same observation and action sizes): actors, critics, log-stds
    /// and the observation, state and value scalers' statistics come from the checkpoint (their
    /// clamps are this trainer's config's); the optimiser
    /// state, learning rates, counters and RNG stay this trainer's own (a new run). The
    /// checkpoint's env count may differ.
    ///
    /// # Errors
    /// As [`Trainer::load`] (mode, sizes, corruption); nothing changes on error.
    pub fn init_from(&mut self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        let bytes = fs::read(path).map_err(|source| CheckpointError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let keep_rng = self.rng.clone();
        let (keep_it, keep_samples) = (self.iteration, self.total_samples);
        self.load_image(&bytes, true)?;
        self.rng = keep_rng;
        self.iteration = keep_it;
        self.total_samples = keep_samples;
        let lr = self.config.learning_rate;
        for ag in &mut self.agents {
            for adam in [
                &mut ag.adam_actor,
                &mut ag.adam_critic,
                &mut ag.adam_log_std,
            ] {
                adam.t = 0;
                adam.m.iter_mut().for_each(|x| *x = 0.0);
                adam.v.iter_mut().for_each(|x| *x = 0.0);
            }
            ag.lr = lr;
        }
        Ok(())
    }

    /// [`Trainer::load_bytes`]; with `policy_only`, the env count and the per-env episode
    /// trackers are neither checked nor loaded (a trainer built only to read the networks).
    fn load_image(
        &mut self,
        bytes: &[u8],
        policy_only: bool,
    ) -> Result<serde_json::Value, CheckpointError> {
        let (st, meta) = read_meta(bytes)?;
        if meta.config.mode != self.config.mode {
            return Err(mismatch("mode", self.config.mode, meta.config.mode));
        }
        let d = &self.dims;
        if meta.dims.num_agents() != d.num_agents() {
            return Err(mismatch(
                "num_agents",
                d.num_agents(),
                meta.dims.num_agents(),
            ));
        }
        if meta.dims.obs_dims != d.obs_dims {
            return Err(mismatch("obs_dims", &d.obs_dims, &meta.dims.obs_dims));
        }
        if meta.dims.action_dims != d.action_dims {
            return Err(mismatch(
                "action_dims",
                &d.action_dims,
                &meta.dims.action_dims,
            ));
        }
        if self.config.mode == Mode::Mappo && meta.dims.state_dim != d.state_dim {
            return Err(mismatch("state_dim", d.state_dim, meta.dims.state_dim));
        }
        if !policy_only && meta.dims.num_envs != d.num_envs {
            return Err(mismatch("num_envs", d.num_envs, meta.dims.num_envs));
        }
        if meta.agents.len() != self.agents.len() {
            return Err(mismatch(
                "agents in metadata",
                self.agents.len(),
                meta.agents.len(),
            ));
        }
        let mut loaded = Vec::new();
        let mut sums: Vec<(String, &[u8])> = Vec::new();
        for (a, (ag, am)) in self.agents.iter().zip(&meta.agents).enumerate() {
            if am.actor_sizes != ag.actor.sizes() {
                return Err(mismatch(
                    format!("agent {a} actor sizes"),
                    ag.actor.sizes(),
                    &am.actor_sizes,
                ));
            }
            if am.critic_sizes != ag.critic.sizes() {
                return Err(mismatch(
                    format!("agent {a} critic sizes"),
                    ag.critic.sizes(),
                    &am.critic_sizes,
                ));
            }
            let want = [
                ag.actor.params().len(),
                ag.critic.params().len(),
                ag.log_std.len(),
            ];
            let mut tensors: Vec<Vec<f32>> = Vec::with_capacity(9);
            for (q, name) in tensor_names(a).into_iter().enumerate() {
                let view = st
                    .tensor(&name)
                    .map_err(|e| CheckpointError::Corrupt(format!("tensor {name}: {e}")))?;
                let len = want[if q < 3 { q } else { (q - 3) / 2 }];
                if view.dtype() != Dtype::F32 || view.shape() != [len] {
                    return Err(mismatch(
                        format!("tensor {name} dtype/shape"),
                        (Dtype::F32, [len]),
                        (view.dtype(), view.shape().to_vec()),
                    ));
                }
                let data = view.data();
                let v: Vec<f32> = data
                    .chunks_exact(4)
                    .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
                    .collect();
                if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                    return Err(CheckpointError::Corrupt(format!(
                        "tensor {name}[{i}] is not finite"
                    )));
                }
                tensors.push(v);
                sums.push((name, data));
            }
            for s in [&am.obs_scaler, &am.value_scaler] {
                if s.mean.len() != s.var.len() {
                    return Err(CheckpointError::Corrupt(format!(
                        "agent {a} scaler mean/var lengths differ"
                    )));
                }
            }
            if am.obs_scaler.dim() != ag.obs_scaler.dim() {
                return Err(mismatch(
                    format!("agent {a} obs scaler dim"),
                    ag.obs_scaler.dim(),
                    am.obs_scaler.dim(),
                ));
            }
            if am.value_scaler.dim() != 1 {
                return Err(mismatch(
                    format!("agent {a} value scaler dim"),
                    1,
                    am.value_scaler.dim(),
                ));
            }
            if !policy_only && am.ep_ret.len() != d.num_envs {
                return Err(mismatch(
                    format!("agent {a} episode trackers"),
                    d.num_envs,
                    am.ep_ret.len(),
                ));
            }
            loaded.push(tensors);
        }
        if meta.state_scaler.dim() != self.state_scaler.dim()
            || meta.state_scaler.mean.len() != meta.state_scaler.var.len()
        {
            return Err(mismatch(
                "state scaler dim",
                self.state_scaler.dim(),
                meta.state_scaler.dim(),
            ));
        }
        if !policy_only && meta.ep_len.len() != d.num_envs {
            return Err(mismatch(
                "episode length trackers",
                d.num_envs,
                meta.ep_len.len(),
            ));
        }
        let rng: Pcg64Mcg = serde_json::from_str(&meta.rng)
            .map_err(|e| CheckpointError::Corrupt(format!("rng state: {e}")))?;
        let sum = checksum(sums.iter().map(|(n, d)| (n.as_str(), *d)).collect());
        if sum != meta.checksum {
            return Err(CheckpointError::Corrupt(format!(
                "tensor checksum {sum} differs from the stored {}",
                meta.checksum
            )));
        }

        // All checks passed: commit.
        for ((ag, am), t) in self.agents.iter_mut().zip(meta.agents).zip(loaded) {
            let [actor, critic, log_std, am_, av, cm, cv, lm, lv]: [Vec<f32>; 9] = t
                .try_into()
                .map_err(|_| CheckpointError::Corrupt("tensor count".into()))?;
            ag.actor.params_mut().copy_from_slice(&actor);
            ag.critic.params_mut().copy_from_slice(&critic);
            ag.log_std = log_std;
            ag.adam_actor.m = am_;
            ag.adam_actor.v = av;
            ag.adam_critic.m = cm;
            ag.adam_critic.v = cv;
            ag.adam_log_std.m = lm;
            ag.adam_log_std.v = lv;
            [ag.adam_actor.t, ag.adam_critic.t, ag.adam_log_std.t] = am.adam_t;
            // The clamps and the rate's bounds are this trainer's config's (equal to the
            // file's on a plain resume): a run resumed under new settings runs under them.
            ag.lr = am.lr.clamp(self.config.lr_min, self.config.lr_max);
            ag.obs_scaler = am.obs_scaler;
            ag.obs_scaler.clip = self.config.scaler_clip;
            ag.obs_scaler.refresh();
            ag.value_scaler = am.value_scaler;
            ag.value_scaler.clip = self.config.value_scaler_clip;
            ag.value_scaler.refresh();
            if !policy_only {
                ag.ep_ret = am.ep_ret;
            }
        }
        self.state_scaler = meta.state_scaler;
        self.state_scaler.clip = self.config.scaler_clip;
        self.state_scaler.refresh();
        self.rng = rng;
        self.iteration = meta.iteration;
        self.total_samples = meta.total_samples;
        if !policy_only {
            self.ep_len = meta.ep_len;
        }
        Ok(meta.extra)
    }
}

fn read_meta(bytes: &[u8]) -> Result<(SafeTensors<'_>, Meta), CheckpointError> {
    let st = SafeTensors::deserialize(bytes).map_err(map_st)?;
    let (_, md) = SafeTensors::read_metadata(bytes).map_err(map_st)?;
    let json = md
        .metadata()
        .as_ref()
        .and_then(|m| m.get(META_KEY))
        .ok_or_else(|| {
            CheckpointError::Corrupt(format!("no `{META_KEY}` metadata in the header"))
        })?;
    let format: serde_json::Value = serde_json::from_str(json)
        .map_err(|e| CheckpointError::Corrupt(format!("metadata is not JSON: {e}")))?;
    let version = format.get("format").and_then(|v| v.as_u64());
    if version != Some(u64::from(FORMAT_VERSION)) {
        return Err(mismatch("format version", FORMAT_VERSION, version));
    }
    let meta: Meta = serde_json::from_value(format)
        .map_err(|e| CheckpointError::Corrupt(format!("metadata: {e}")))?;
    Ok((st, meta))
}

/// An env that only reports the sizes a checkpoint was made for: enough to rebuild its
/// trainer without the physics (it is never stepped).
pub(crate) struct ShapeOnly(pub(crate) EnvDims);

#[derive(Debug, thiserror::Error)]
#[error("a checkpoint's shape-only env cannot be stepped")]
pub(crate) struct NotAnEnv;

impl MultiAgentVecEnv for ShapeOnly {
    type Error = NotAnEnv;
    fn num_envs(&self) -> usize {
        self.0.num_envs
    }
    fn num_agents(&self) -> usize {
        self.0.num_agents()
    }
    fn obs_dim(&self, agent: usize) -> usize {
        self.0.obs_dims[agent]
    }
    fn state_dim(&self) -> usize {
        self.0.state_dim
    }
    fn action_dim(&self, agent: usize) -> usize {
        self.0.action_dims[agent]
    }
    fn reset(&mut self) -> std::result::Result<(), NotAnEnv> {
        Err(NotAnEnv)
    }
    fn step(&mut self, _: &[&[f32]]) -> std::result::Result<(), NotAnEnv> {
        Err(NotAnEnv)
    }
    fn obs(&self, _: usize) -> &[f32] {
        &[]
    }
    fn state(&self) -> &[f32] {
        &[]
    }
    fn rewards(&self, _: usize) -> &[f64] {
        &[]
    }
    fn terminated(&self) -> &[bool] {
        &[]
    }
    fn truncated(&self) -> &[bool] {
        &[]
    }
    fn final_obs(&self, _: usize, _: usize) -> Option<&[f32]> {
        None
    }
    fn final_state(&self, _: usize) -> Option<&[f32]> {
        None
    }
}

/// The deployment policies of every agent of a checkpoint file (each actor with its
/// observation normaliser, as [`Trainer::export_policy`] makes them) and its `extra` value,
/// without the env it was trained on: the sizes come from the file's own metadata, and every
/// check of [`Trainer::load`] (truncation, checksum, shapes) still applies.
///
/// # Errors
/// As [`Trainer::load`].
pub fn read_policies(
    path: impl AsRef<Path>,
) -> Result<(Vec<cojump_core::policy::MlpPolicy>, serde_json::Value)> {
    let path = path.as_ref();
    let bytes = fs::read(path).map_err(|source| CheckpointError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    read_policies_bytes(&bytes)
}

/// [`read_policies`] from an in-memory image.
///
/// # Errors
/// As [`Trainer::load`].
pub fn read_policies_bytes(
    bytes: &[u8],
) -> Result<(Vec<cojump_core::policy::MlpPolicy>, serde_json::Value)> {
    let (st, meta) = read_meta(bytes)?;
    if meta.dims.num_agents() == 0
        || meta.dims.num_agents() > crate::trainer::MAX_AGENTS
        || meta.dims.action_dims.len() != meta.dims.num_agents()
    {
        return Err(CheckpointError::Corrupt(format!(
            "metadata dims: {} agents with {} action widths",
            meta.dims.num_agents(),
            meta.dims.action_dims.len()
        ))
        .into());
    }
    // The metadata is not covered by the tensor checksum: before building anything, its
    // network sizes must match the tensors actually in the file (which bounds them by the
    // file's size), and the rollout buffers of a one-env trainer must be modest.
    let d = &meta.dims;
    let count = |sizes: &[usize]| -> u128 {
        sizes
            .windows(2)
            .map(|w| w[0] as u128 * w[1] as u128 + w[1] as u128)
            .sum()
    };
    for a in 0..d.num_agents() {
        let mut actor = vec![d.obs_dims[a]];
        actor.extend_from_slice(&meta.config.actor_hidden);
        actor.push(d.action_dims[a]);
        let critic_in = if meta.config.mode == Mode::Mappo {
            d.state_dim
        } else {
            d.obs_dims[a]
        };
        let mut critic = vec![critic_in];
        critic.extend_from_slice(&meta.config.critic_hidden);
        critic.push(1);
        for (name, sizes) in [("actor", &actor), ("critic", &critic)] {
            let t = format!("agent{a}.{name}");
            let view = st
                .tensor(&t)
                .map_err(|e| CheckpointError::Corrupt(format!("tensor {t}: {e}")))?;
            if view.shape().iter().map(|&x| x as u128).product::<u128>() != count(sizes) {
                return Err(mismatch(
                    format!("tensor {t} length for sizes {sizes:?}"),
                    count(sizes),
                    view.shape().to_vec(),
                )
                .into());
            }
        }
    }
    let width: u128 = d.obs_dims.iter().map(|&x| x as u128).sum::<u128>()
        + d.action_dims.iter().map(|&x| x as u128).sum::<u128>()
        + d.state_dim as u128;
    if (meta.config.rollout as u128) * (width + 8) > 1 << 28 {
        return Err(CheckpointError::Corrupt(format!(
            "metadata: rollout {} × width {width} is not a real run",
            meta.config.rollout
        ))
        .into());
    }
    let mut config = meta.config;
    config.threads = 1;
    // The actors do not depend on how they were updated, and a shape has no mirror.
    config.symmetry = crate::ppo::Symmetry::None;
    let mut dims = meta.dims;
    dims.num_envs = 1;
    let env = ShapeOnly(dims);
    let mut t = Trainer::new(config, &env)?;
    let extra = t.load_image(bytes, true)?;
    let pols = (0..env.num_agents())
        .map(|a| t.export_policy(a))
        .collect::<Result<Vec<_>>>()?;
    Ok((pols, extra))
}
