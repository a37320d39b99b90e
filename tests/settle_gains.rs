//! The settling delay's stand gains (`[env.launcher] settle_kp` / `settle_kd`): during the delay
//! the robots hold their default pose on those gains, after it on the policy gains; and the
//! Js01–Go2 preset's stand holds the stack still through the full task's longest delay, which
//! Js01's policy gains (300 / 7.5) do not.
#![cfg(feature = "native")]

use cojump::cli::rollout::{stage_params, Stage};
use cojump::config::TaskConfig;
use cojump::core::curriculum::TaskParams;
use cojump::core::task::env::EnvSettings;
use cojump::core::task::observation::{ObsLayout, ACTION_DIM, OBS_DIM};
use cojump::robots;
use cojump::vec_env::VecEnv;

const ENVS: usize = 4;

fn js01_go2() -> TaskConfig {
    TaskConfig::preset("js01-go2-base").unwrap()
}

fn params(cfg: &TaskConfig, delay: f64) -> TaskParams {
    let mut p = stage_params(&cfg.curriculum, Stage::Final).unwrap();
    p.settling_delay_min = delay;
    p.settling_delay_max = delay;
    p
}

fn make(env: &EnvSettings) -> VecEnv {
    let l = robots::load("js01").unwrap();
    let j = robots::load("go2").unwrap();
    VecEnv::new(&l, &j, env, ENVS, 7, 1).unwrap()
}

/// Every env's two observations after `steps` steps of the constant action `u`.
fn run(env: &mut VecEnv, p: &TaskParams, zero_steps: usize, u: f32, steps: usize) -> Vec<Vec<f32>> {
    env.reset_all(p).unwrap();
    let z = vec![[0.0f32; ACTION_DIM]; ENVS];
    let a = vec![[u; ACTION_DIM]; ENVS];
    for k in 0..zero_steps + steps {
        let act = if k < zero_steps { &z } else { &a };
        env.step(act, act).unwrap();
    }
    let out = env.output();
    (0..ENVS)
        .map(|i| [out.obs_l[i].to_vec(), out.obs_j[i].to_vec()].concat())
        .collect()
}

#[test]
fn the_delay_stands_on_the_settle_gains_and_the_policy_on_its_own() {
    let cfg = js01_go2();
    let mut policy_gains = cfg.env.clone();
    policy_gains.launcher.kp = 300.0;
    policy_gains.launcher.kd = 7.5;
    policy_gains.launcher.settle_kp = None;
    policy_gains.launcher.settle_kd = None;
    let mut settle = policy_gains.clone();
    settle.launcher.settle_kp = Some(600.0);
    settle.launcher.settle_kd = Some(12.0);
    let mut stiff = policy_gains.clone();
    stiff.launcher.kp = 600.0;
    stiff.launcher.kd = 12.0;

    let delay = 0.5;
    let p = params(&cfg, delay);
    let hold = (delay / cfg.env.policy_dt()).round() as usize;
    let (mut a, mut b, mut c) = (make(&settle), make(&stiff), make(&policy_gains));
    // Through the delay (actions ignored, whatever they are) the stand is the stiff one.
    let (oa, ob, oc) = (
        run(&mut a, &p, 0, 0.7, hold),
        run(&mut b, &p, 0, 0.7, hold),
        run(&mut c, &p, 0, 0.7, hold),
    );
    assert_eq!(a.env(0).settle_steps() as usize, hold);
    for i in 0..ENVS {
        assert_eq!(
            oa[i], ob[i],
            "env {i}: the delay's stand is not on the settle gains"
        );
        assert_ne!(oa[i], oc[i], "env {i}: the settle gains changed nothing");
    }
    // After it, the policy's action acts through the policy gains.
    let (oa, ob) = (run(&mut a, &p, hold, 0.7, 3), run(&mut b, &p, hold, 0.7, 3));
    for i in 0..ENVS {
        let q = ObsLayout::JOINT_POS;
        assert_ne!(
            oa[i][q.clone()],
            ob[i][q],
            "env {i}: the policy runs on the settle gains"
        );
    }
}

#[test]
fn the_js01_preset_holds_the_stack_through_the_longest_delay() {
    let cfg = js01_go2();
    assert!(
        cfg.env.launcher.settle_kp.is_some(),
        "the preset sets no stand gains"
    );
    let p = params(&cfg, cfg.curriculum.delay.final_max);
    let hold = (cfg.curriculum.delay.final_max / cfg.env.policy_dt()).round() as usize;
    let g = ObsLayout::PROJECTED_GRAVITY;
    // cos of the largest base tilt reached at the delay's end, over the envs, per robot.
    let tilt = |env: &EnvSettings| {
        let mut e = make(env);
        let o = run(&mut e, &p, 0, 0.0, hold);
        let z = |x: &Vec<f32>, off: usize| -x[off + g.start + 2];
        let l = o.iter().map(|x| z(x, 0)).fold(1.0f32, f32::min);
        let j = o.iter().map(|x| z(x, OBS_DIM)).fold(1.0f32, f32::min);
        (l, j)
    };
    let (l, j) = tilt(&cfg.env);
    // 8° for the launcher, 15° for the jumper (it stands up from prone during the delay).
    assert!(
        l > 8f32.to_radians().cos(),
        "Js01 tilts on its stand: cos {l}"
    );
    assert!(
        j > 15f32.to_radians().cos(),
        "Go2 tilts on the board: cos {j}"
    );
    let mut bare = cfg.env.clone();
    bare.launcher.settle_kp = None;
    bare.launcher.settle_kd = None;
    let (_, j_bare) = tilt(&bare);
    assert!(
        j_bare < 15f32.to_radians().cos(),
        "on its policy gains the stack held too (cos {j_bare}): the stand gains are not needed"
    );
}

#[test]
fn negative_or_non_finite_settle_gains_are_refused_by_name() {
    for g in [-1.0, f64::NAN] {
        let mut env = js01_go2().env;
        env.launcher.settle_kp = Some(g);
        let msg = env.validate().unwrap_err().to_string();
        assert!(msg.contains("settle_kp"), "{g}: {msg}");
    }
    let bad = "name = \"x\"\ndescription = \"x\"\nextends = \"js01-go2-base\"\n[env.launcher]\nsettle_kp = -3.0\n";
    let path = std::env::temp_dir().join(format!("cojump-settle-{}.toml", std::process::id()));
    std::fs::write(&path, bad).unwrap();
    let err = TaskConfig::load(path.to_str().unwrap())
        .unwrap_err()
        .to_string();
    std::fs::remove_file(&path).ok();
    assert!(err.contains("settle_kp"), "{err}");
}
