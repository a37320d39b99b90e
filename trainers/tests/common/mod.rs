//! Small test envs for the trainers: a point mass driven to a goal (one agent) and a
//! rendezvous of two point masses that only see themselves (two agents).
#![allow(dead_code)]

use cojump_trainers::{EnvMirror, MultiAgentVecEnv};
use rand_core::RngCore;
use rand_pcg::Pcg64Mcg;
use serde::{Deserialize, Serialize};

/// The test envs never fail.
#[derive(Debug)]
pub struct Never;

impl std::fmt::Display for Never {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "never")
    }
}

impl std::error::Error for Never {}

fn uniform(rng: &mut Pcg64Mcg) -> f32 {
    (rng.next_u32() >> 8) as f32 / 16_777_216.0 * 2.0 - 1.0
}

/// `agents` point masses per env on the plane `[-1.5, 1.5]²`, each moved by its velocity
/// command (clipped to ±1, times `SPEED`) and seeing only its own position and the time
/// fraction. With one agent the reward is `-‖p‖` (reach the origin and stay); with two it is
/// shared and paid only when they are within `MEET` of each other:
/// `max(0, 1 − ‖p₀ − p₁‖ / MEET)`. Episodes end by time-out after `horizon` steps.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PointEnv {
    pub n: usize,
    pub agents: usize,
    pub horizon: u32,
    pub pos: Vec<[f32; 2]>, // env-major: pos[i * agents + a]
    pub t: Vec<u32>,
    pub rng: Pcg64Mcg,
    obs: Vec<Vec<f32>>,
    state: Vec<f32>,
    rew: Vec<Vec<f64>>,
    term: Vec<bool>,
    trunc: Vec<bool>,
    final_obs: Vec<Vec<f32>>,
    final_state: Vec<f32>,
    /// Per env, whether it ignores the actions (the points stay put) and says so through
    /// `actions_ignored`; `None`: every action moves its point.
    #[serde(default)]
    pub ignored: Option<Vec<bool>>,
    /// Starts drawn with `y ≥ 0` (`Some(true)`) or `y ≤ 0` (`Some(false)`); `None`: anywhere.
    #[serde(default)]
    pub half: Option<bool>,
    /// The mirror the env declares (`None`: it declares none).
    #[serde(skip)]
    pub mirror: Option<EnvMirror>,
}

pub const SPEED: f32 = 0.15;
pub const MEET: f32 = 0.5;

impl PointEnv {
    pub fn new(n: usize, agents: usize, horizon: u32, seed: u64) -> Self {
        let mut e = PointEnv {
            n,
            agents,
            horizon,
            pos: vec![[0.0; 2]; n * agents],
            t: vec![0; n],
            rng: Pcg64Mcg::new(u128::from(seed) * 2 + 1),
            obs: vec![vec![0.0; n * 3]; agents],
            state: vec![0.0; n * (2 * agents + 1)],
            rew: vec![vec![0.0; n]; agents],
            term: vec![false; n],
            trunc: vec![false; n],
            final_obs: vec![vec![0.0; n * 3]; agents],
            final_state: vec![0.0; n * (2 * agents + 1)],
            ignored: None,
            half: None,
            mirror: None,
        };
        for i in 0..n {
            e.reset_env(i);
        }
        e.write_obs();
        e
    }

    fn reset_env(&mut self, i: usize) {
        for a in 0..self.agents {
            let (x, y) = (uniform(&mut self.rng), uniform(&mut self.rng));
            let y = match self.half {
                Some(true) => y.abs(),
                Some(false) => -y.abs(),
                None => y,
            };
            self.pos[i * self.agents + a] = [x, y];
        }
        self.t[i] = 0;
    }

    fn write_obs_into(&self, i: usize, obs: &mut [Vec<f32>], state: &mut [f32]) {
        let tf = self.t[i] as f32 / self.horizon as f32;
        let sd = 2 * self.agents + 1;
        for a in 0..self.agents {
            let p = self.pos[i * self.agents + a];
            obs[a][i * 3..i * 3 + 3].copy_from_slice(&[p[0], p[1], tf]);
            state[i * sd + 2 * a..i * sd + 2 * a + 2].copy_from_slice(&p);
        }
        state[i * sd + sd - 1] = tf;
    }

    fn write_obs(&mut self) {
        let mut obs = std::mem::take(&mut self.obs);
        let mut state = std::mem::take(&mut self.state);
        for i in 0..self.n {
            self.write_obs_into(i, &mut obs, &mut state);
        }
        self.obs = obs;
        self.state = state;
    }

    fn reward(&self, i: usize) -> f64 {
        if self.agents == 1 {
            let p = self.pos[i];
            -f64::from((p[0] * p[0] + p[1] * p[1]).sqrt())
        } else {
            let (p, q) = (self.pos[i * 2], self.pos[i * 2 + 1]);
            let d = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
            f64::from((1.0 - d / MEET).max(0.0))
        }
    }
}

impl MultiAgentVecEnv for PointEnv {
    type Error = Never;

    fn num_envs(&self) -> usize {
        self.n
    }
    fn num_agents(&self) -> usize {
        self.agents
    }
    fn obs_dim(&self, _: usize) -> usize {
        3
    }
    fn state_dim(&self) -> usize {
        2 * self.agents + 1
    }
    fn action_dim(&self, _: usize) -> usize {
        2
    }
    fn reset(&mut self) -> Result<(), Never> {
        for i in 0..self.n {
            self.reset_env(i);
        }
        self.write_obs();
        Ok(())
    }
    fn step(&mut self, actions: &[&[f32]]) -> Result<(), Never> {
        for i in 0..self.n {
            let still = self.ignored.as_ref().is_some_and(|ig| ig[i]);
            for a in 0..self.agents {
                if still {
                    break;
                }
                let p = &mut self.pos[i * self.agents + a];
                for d in 0..2 {
                    p[d] = (p[d] + SPEED * actions[a][i * 2 + d].clamp(-1.0, 1.0)).clamp(-1.5, 1.5);
                }
            }
            self.t[i] += 1;
            let r = self.reward(i);
            for a in 0..self.agents {
                self.rew[a][i] = r;
            }
            self.term[i] = false;
            self.trunc[i] = self.t[i] >= self.horizon;
        }
        let mut obs = std::mem::take(&mut self.obs);
        let mut state = std::mem::take(&mut self.state);
        let mut fobs = std::mem::take(&mut self.final_obs);
        let mut fstate = std::mem::take(&mut self.final_state);
        for i in 0..self.n {
            if self.trunc[i] {
                self.write_obs_into(i, &mut fobs, &mut fstate);
                self.reset_env(i);
            }
            self.write_obs_into(i, &mut obs, &mut state);
        }
        self.obs = obs;
        self.state = state;
        self.final_obs = fobs;
        self.final_state = fstate;
        Ok(())
    }
    fn obs(&self, agent: usize) -> &[f32] {
        &self.obs[agent]
    }
    fn state(&self) -> &[f32] {
        &self.state
    }
    fn rewards(&self, agent: usize) -> &[f64] {
        &self.rew[agent]
    }
    fn terminated(&self) -> &[bool] {
        &self.term
    }
    fn truncated(&self) -> &[bool] {
        &self.trunc
    }
    fn final_obs(&self, agent: usize, env: usize) -> Option<&[f32]> {
        (self.trunc[env] || self.term[env]).then(|| &self.final_obs[agent][env * 3..env * 3 + 3])
    }
    fn final_state(&self, env: usize) -> Option<&[f32]> {
        let sd = 2 * self.agents + 1;
        (self.trunc[env] || self.term[env]).then(|| &self.final_state[env * sd..(env + 1) * sd])
    }
    fn actions_ignored(&self) -> Option<&[bool]> {
        self.ignored.as_deref()
    }
    fn mirror(&self) -> Result<EnvMirror, String> {
        self.mirror
            .clone()
            .ok_or_else(|| "PointEnv declares no mirror".into())
    }
}

/// Mean undiscounted episode return of the trainer's deterministic (mean) actions over one
/// episode of every env of a fresh env with `seed`.
pub fn eval_mean_return(
    trainer: &mut cojump_trainers::Trainer,
    n: usize,
    agents: usize,
    horizon: u32,
    seed: u64,
) -> f64 {
    let mut env = PointEnv::new(n, agents, horizon, seed);
    let mut acts = vec![vec![0.0f32; n * 2]; agents];
    let mut ret = 0.0;
    for _ in 0..horizon {
        for (a, act) in acts.iter_mut().enumerate() {
            trainer.act_mean(a, env.obs(a), act).unwrap();
        }
        let refs: Vec<&[f32]> = acts.iter().map(|v| v.as_slice()).collect();
        env.step(&refs).unwrap();
        ret += env.rewards(0).iter().sum::<f64>();
    }
    ret / n as f64
}

/// Mean episode return of uniformly random actions in `[-1, 1]` (the random baseline).
pub fn random_mean_return(n: usize, agents: usize, horizon: u32, seed: u64) -> f64 {
    let mut env = PointEnv::new(n, agents, horizon, seed);
    let mut rng = Pcg64Mcg::new(99);
    let mut acts = vec![vec![0.0f32; n * 2]; agents];
    let mut ret = 0.0;
    for _ in 0..horizon {
        for act in acts.iter_mut() {
            act.iter_mut().for_each(|x| *x = uniform(&mut rng));
        }
        let refs: Vec<&[f32]> = acts.iter().map(|v| v.as_slice()).collect();
        env.step(&refs).unwrap();
        ret += env.rewards(0).iter().sum::<f64>();
    }
    ret / n as f64
}
