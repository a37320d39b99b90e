//! The Co-jump task as the tests run it: standard task parameters and env settings, the
//! Aliengo–Go1 env on any backend, and the scripted jump recorded step by step.

use cojump_core::backend::{BackendError, PhysicsBackend, Scene};
use cojump_core::curriculum::TaskParams;
use cojump_core::randomization::RandomizationSettings;
use cojump_core::scenes::{JUMPER, LAUNCHER};
use cojump_core::task::env::{CojumpEnv, EnvSettings, StepOutput};
use cojump_core::task::observation::ObsLayout;
use cojump_core::task::phase::Phase;
use cojump_core::task::scripted::scripted_actions;
use cojump_core::task::success::SuccessSettings;

use crate::robot;

/// Policy steps the scripted jump of the tests stands still before it crouches (0.5 s).
pub const HOLD_STEPS: usize = 25;

/// The default task with no settling delay: the episode starts at once.
pub fn no_settling() -> TaskParams {
    TaskParams {
        settling_delay_min: 0.0,
        settling_delay_max: 0.0,
        ..TaskParams::default()
    }
}

/// [`no_settling`] from the upright posture (the initialization curriculum's first).
pub fn upright_start() -> TaskParams {
    TaskParams {
        init_orientation: 0.0,
        ..no_settling()
    }
}

/// [`upright_start`] with Robot J standing on the board (no drop): where the scripted jump
/// starts.
pub fn standing_start() -> TaskParams {
    TaskParams {
        init_height: 0.0,
        ..upright_start()
    }
}

/// Env settings for one open-loop jump: no randomisation, terminations off (an open-loop jump
/// tumbles), one jump per episode (no re-arm on the board) and 10 s episodes.
pub fn one_jump_settings() -> EnvSettings {
    EnvSettings {
        randomization: RandomizationSettings::disabled(),
        success: SuccessSettings {
            base_force_limit: 1e9,
            fallen_height: -10.0,
            rearm_on_board: false,
            episode_length: 10.0,
            ..Default::default()
        },
        ..EnvSettings::default()
    }
}

/// The Co-jump env of the tests: Aliengo launching Go1 on the backend `factory` builds.
pub fn stack_env<B: PhysicsBackend + 'static>(
    factory: fn(&Scene) -> Result<B, BackendError>,
    settings: EnvSettings,
    seed: u64,
    env_index: u64,
) -> CojumpEnv<B> {
    CojumpEnv::new(
        robot("aliengo"),
        robot("go1"),
        factory,
        settings,
        seed,
        env_index,
    )
    .unwrap()
}

/// Both robots' actions `(launcher, jumper)` at policy step `k` of the tests' scripted jump:
/// [`HOLD_STEPS`] of zero actions, then [`cojump_core::task::scripted`].
pub fn scripted_jump(k: usize) -> ([f32; 12], [f32; 12]) {
    scripted_actions(k as u64, HOLD_STEPS as u64)
}

/// What a scripted jump did: Robot J's phase changes and its peak base height.
#[derive(Debug, Clone, PartialEq)]
pub struct JumpRecord {
    /// The phases Robot J went through, starting with Initial.
    pub phases: Vec<Phase>,
    /// Each phase change: `(control step, new phase)`.
    pub changes: Vec<(usize, Phase)>,
    /// The highest base height of Robot J after any step.
    pub peak: f64,
}

impl JumpRecord {
    /// The control step of the first change into `phase`.
    pub fn first(&self, phase: Phase) -> Option<usize> {
        self.changes.iter().find(|c| c.1 == phase).map(|c| c.0)
    }

    /// The control step of the last change into `phase`.
    pub fn last(&self, phase: Phase) -> Option<usize> {
        self.changes
            .iter()
            .rev()
            .find(|c| c.1 == phase)
            .map(|c| c.0)
    }
}

/// Resets `env` under `params` and runs up to `steps` control steps of [`scripted_jump`]
/// (until the episode ends), calling `each(k, env, output, record so far)` after every step.
pub fn record_jump<B: PhysicsBackend>(
    env: &mut CojumpEnv<B>,
    params: &TaskParams,
    steps: usize,
    mut each: impl FnMut(usize, &CojumpEnv<B>, &StepOutput, &JumpRecord),
) -> JumpRecord {
    env.reset(params).unwrap();
    let mut rec = JumpRecord {
        phases: vec![Phase::Initial],
        changes: Vec::new(),
        peak: 0.0,
    };
    for k in 0..steps {
        let (al, aj) = scripted_jump(k);
        let o = env.step(&al, &aj).unwrap();
        rec.peak = rec.peak.max(env.backend().q(JUMPER)[2]);
        let p = env.phase(JUMPER);
        if *rec.phases.last().unwrap() != p {
            rec.phases.push(p);
            rec.changes.push((k, p));
        }
        each(k, env, &o, &rec);
        if o.terminated || o.truncated {
            break;
        }
    }
    rec
}

/// Steps `env` 100 times with zero actions (2 s), checking that no step ends the episode and
/// handing each step's output to `each`: Robot L's base height before the first step and the
/// last step's output (what [`assert_stack_still_standing`] takes).
pub fn zero_action_steps<B: PhysicsBackend>(
    env: &mut CojumpEnv<B>,
    mut each: impl FnMut(&StepOutput),
) -> (f64, StepOutput) {
    let zero = [0.0f32; 12];
    let ql0 = env.backend().q(LAUNCHER)[2];
    let mut last = None;
    for i in 0..100 {
        let o = env.step(&zero, &zero).unwrap();
        assert!(!o.terminated && !o.truncated, "step {i} ended the episode");
        each(&o);
        last = Some(o);
    }
    (ql0, last.unwrap())
}

/// After a stretch of zero actions ending in `o`: Robot J's base is still on Robot L's (less
/// than 10 cm off its centre horizontally, more than 0.3 m above it), the launcher's base
/// sagged less than 8 cm from its height `ql0` at reset, both robots are upright (projected
/// gravity z < −0.98) and every foot of Robot J carries more than 5 N. Returns Robot J's
/// horizontal offset, m.
pub fn assert_stack_still_standing<B: PhysicsBackend>(
    env: &CojumpEnv<B>,
    o: &StepOutput,
    ql0: f64,
) -> f64 {
    let b = env.backend();
    let (ql, qj) = (b.q(LAUNCHER), b.q(JUMPER));
    let dxy = ((qj[0] - ql[0]).powi(2) + (qj[1] - ql[1]).powi(2)).sqrt();
    assert!(dxy < 0.1, "jumper {dxy} m off the launcher's centre");
    assert!(
        qj[2] - ql[2] > 0.3,
        "jumper base {} above launcher's",
        qj[2] - ql[2]
    );
    assert!(
        (ql[2] - ql0).abs() < 0.08,
        "launcher sagged {} m",
        ql0 - ql[2]
    );
    for obs in [&o.obs_l, &o.obs_j] {
        let g = &obs[ObsLayout::PROJECTED_GRAVITY];
        assert!(g[2] < -0.98, "tilted: {g:?}");
    }
    let feet = b.contacts(JUMPER).feet;
    assert!(feet.iter().all(|f| f.z > 5.0), "jumper feet loads {feet:?}");
    dxy
}

/// The scripted jump went up once and came down: Robot J's phases are Initial → Flight →
/// Landing, it took off no earlier than the extension (step 50) and its base peaked above
/// 1 m.
pub fn assert_one_jump(rec: &JumpRecord) {
    assert_eq!(rec.phases, [Phase::Initial, Phase::Flight, Phase::Landing]);
    let takeoff = rec.last(Phase::Flight);
    assert!(
        takeoff.unwrap() >= 50,
        "took off at step {takeoff:?}, before the extension"
    );
    assert!(rec.peak > 1.0, "peak jumper height {} m", rec.peak);
}
