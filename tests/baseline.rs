//! The single-agent baselines: their solo envs obey their reward designs, and two solo
//! policies run together in the Co-jump scene.

mod common;

use cojump::baseline::{BaselineJump, BaselineSettings, EpisodeEnd, Method, Role};
use cojump::cli::baseline::baseline_env;
use cojump::config::TaskConfig;
use cojump::trainers::MultiAgentVecEnv;
use common::cojump;

fn cfg() -> TaskConfig {
    TaskConfig::load(cojump::config::DEFAULT_PRESET).unwrap()
}

fn env(
    method: Method,
    role: Role,
    n: usize,
    f: impl FnOnce(&mut BaselineSettings),
) -> BaselineJump {
    let mut s = BaselineSettings::new(method, role);
    s.episode_length = 1.0;
    f(&mut s);
    baseline_env(&cfg(), s, n, 3, 1).unwrap()
}

/// Runs `steps` policy steps of `actions(step)`; returns the finished episodes and the
/// per-step rewards of env 0's first episode.
fn run(
    e: &mut BaselineJump,
    steps: usize,
    actions: impl Fn(usize) -> Vec<f32>,
) -> (Vec<EpisodeEnd>, Vec<f64>) {
    e.reset().unwrap();
    let mut r0 = Vec::new();
    let mut first = true;
    for t in 0..steps {
        let a = actions(t);
        e.step(&[&a]).unwrap();
        if first {
            r0.push(e.rewards(0)[0]);
            first = !(e.terminated()[0] || e.truncated()[0]);
        }
    }
    (e.take_ended(), r0)
}

#[test]
fn standing_still_never_counts_as_a_jump() {
    for method in [Method::Atanassov, Method::OmniNet] {
        for role in [Role::Launcher, Role::Jumper] {
            let mut e = env(method, role, 4, |_| {});
            let (ended, rewards) = run(&mut e, 50, |_| vec![0.0; 4 * 12]);
            assert_eq!(
                ended.len(),
                4,
                "{method:?} {role:?}: every env times out at 1 s"
            );
            for end in &ended {
                assert!(
                    !end.jumped && !end.terminated && !end.success,
                    "{method:?} {role:?}: {end:?}"
                );
                assert!(end.rise.abs() < 1e-9);
            }
            assert!(rewards.iter().all(|r| r.is_finite()));
            if method == Method::Atanassov {
                // r = r₊ · exp(r₋ / 0.2) is never negative, and without a jump the end-of-episode
                // task terms are not paid: a step earns at most the stance term 5 · dt.
                assert!(
                    rewards
                        .iter()
                        .all(|&r| (0.0..=5.0 * 0.02 + 1e-12).contains(&r)),
                    "{rewards:?}"
                );
            }
        }
    }
}

/// An open-loop crouch-and-extend jump of Robot J (the rollout's scripted jumper).
fn scripted(n: usize, t: usize) -> Vec<f32> {
    let leg = |th: f32, ca: f32| -> [f32; 12] { std::array::from_fn(|s| [0.0, th, ca][s % 3]) };
    let a = match t {
        0..25 => leg(1.6, -1.6).map(|x| x * (t + 1) as f32 / 25.0),
        25..33 => leg(-2.0, 3.0),
        _ => [0.0; 12],
    };
    a.repeat(n)
}

#[test]
fn a_real_jump_is_detected_and_paid_at_the_end() {
    // Atanassov: a jump is paid once, at the episode's end; flight shaping pays while airborne.
    let mut e = env(Method::Atanassov, Role::Jumper, 2, |s| {
        s.episode_length = 1.6;
        s.init_noise = 0.0;
    });
    let (ended, rewards) = run(&mut e, 80, |t| scripted(2, t));
    assert_eq!(ended.len(), 2);
    let end = ended[0];
    assert!(end.jump);
    assert!(end.jumped, "{end:?}");
    assert!(end.rise > 0.05, "scripted jump rise {}", end.rise);
    // (It may end early: Atanassov terminates a robot that drifts 0.1 m after landing, and
    // the end terms are paid then too.)
    let last = rewards.len() - 1;
    let live_max = rewards[..last].iter().cloned().fold(0.0, f64::max);
    assert!(
        rewards[last] > live_max,
        "the end-of-episode task terms are paid: last {} vs max before {live_max}",
        rewards[last]
    );
    // Stage 0 commands an in-place jump.
    assert_eq!(e.stage(), 0);
}

#[test]
fn omninet_pays_tracking_and_samples_walks_and_jumps() {
    let mut e = env(Method::OmniNet, Role::Jumper, 32, |s| s.jump_prob = 0.5);
    let (ended, rewards) = run(&mut e, 50, |_| vec![0.0; 32 * 12]);
    let jumps = ended.iter().filter(|x| x.jump).count();
    assert!(
        jumps > 4 && jumps < 28,
        "{jumps} of 32 episodes are jump commands at p = 0.5"
    );
    // Standing still earns the angular-velocity tracking term 0.5 · dt at least partly.
    assert!(
        rewards.iter().all(|r| r.is_finite() && *r > 0.0),
        "{rewards:?}"
    );
}

#[test]
fn the_co_jump_launcher_command_is_the_solo_in_place_jump() {
    // Robot L's command in the Co-jump scene (baseline deployment) equals what its solo env
    // showed it for an in-place jump of the same rise at the same state.
    let cfg = cfg();
    let (l, _) = cfg.models().unwrap();
    let mut e = env(Method::Atanassov, Role::Launcher, 1, |s| {
        s.rise = [1.2, 1.2];
        s.init_noise = 0.0;
    });
    e.reset().unwrap();
    let solo: Vec<f32> = e.obs(0).to_vec();
    let map = cojump::core::legs::LegMap::new(&l).unwrap();
    let stance = cojump::core::scenes::default_stance(&l.name);
    let q = cojump::core::scenes::standing_configuration(&l, &stance, 0.0, 0.0, 0.0).unwrap();
    let v = vec![0.0; q.len() - 1];
    let mut obs = [0.0f32; 52];
    let cmd = cojump::baseline::LauncherCommand::new(&q, e.stand_height(), 1.2, 9.81);
    cmd.write(&q, &v, &map, &stance, &mut obs);
    assert!(
        obs[..42].iter().all(|&x| x == 0.0),
        "only the command and target blocks are written"
    );
    for k in 42..52 {
        assert!(
            (obs[k] - solo[k]).abs() < 1e-5,
            "entry {k}: {} vs solo {}",
            obs[k],
            solo[k]
        );
    }
    assert!(
        obs[45] > e.stand_height() as f32 + 0.3,
        "a jump apex, not a stay"
    );
}

#[test]
fn bad_baseline_settings_are_named() {
    let mut s = BaselineSettings::new(Method::OmniNet, Role::Jumper);
    s.jump_prob = 1.5;
    let err = baseline_env(&cfg(), s, 1, 0, 1).unwrap_err().to_string();
    assert!(err.contains("baseline.jump_prob"), "{err}");
    let mut s = BaselineSettings::new(Method::Atanassov, Role::Jumper);
    s.rise = [1.0, 0.5];
    let err = baseline_env(&cfg(), s, 1, 0, 1).unwrap_err().to_string();
    assert!(err.contains("baseline.rise"), "{err}");
}

/// `cojump baseline` for each robot, then `cojump eval --launcher --jumper`: the two solo
/// policies run together in the Co-jump scene and give the table's columns.
#[test]
fn baseline_train_then_eval_together() {
    let root = common::scratch("baseline", "cli");
    let (l, j) = (root.join("l"), root.join("j"));
    for (robot, d, method) in [("launcher", &l, "atanassov"), ("jumper", &j, "omninet")] {
        let last = common::cojump_json(&[
            "baseline",
            "--method",
            method,
            "--robot",
            robot,
            "--iterations",
            "2",
            "--envs",
            "4",
            "--threads",
            "1",
            "--quiet",
            "--out",
            d.to_str().unwrap(),
        ]);
        assert_eq!(last["iteration"], 2);
        for f in [
            "config.toml",
            "baseline.json",
            "checkpoint.safetensors",
            "baseline.csv",
            "policy.cjpol",
        ] {
            assert!(d.join(f).is_file(), "{robot}: {f}");
        }
        assert_eq!(
            std::fs::read_to_string(d.join("baseline.csv"))
                .unwrap()
                .lines()
                .count(),
            3
        );
        // The exported policy is the checkpoint's actor.
        let (pols, _) =
            cojump::trainers::checkpoint::read_policies(d.join("checkpoint.safetensors")).unwrap();
        assert_eq!(
            pols[0].to_bytes(),
            std::fs::read(d.join("policy.cjpol")).unwrap()
        );
    }
    let (ls, js) = (l.to_str().unwrap(), j.to_str().unwrap());
    // A finished run is not overwritten.
    let (code, _, err) = cojump(&[
        "baseline",
        "--method",
        "omninet",
        "--robot",
        "jumper",
        "--iterations",
        "1",
        "--envs",
        "2",
        "--quiet",
        "--out",
        js,
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("already holds a baseline run"), "{err}");
    let doc = common::eval_small(&["--launcher", ls, "--jumper", js, "--height", "0.9"]);
    assert_eq!(doc["method"], "atanassov + omninet");
    assert_eq!(doc["target_height_max"], 0.9);
    assert_eq!(doc["per_seed"].as_array().unwrap().len(), 2);
    assert!(
        doc["over_seeds"]["success_rate"]["mean"].as_f64().is_some(),
        "{doc}"
    );
    // One episode of one seed of the runs `run` names.
    let eval_one = |run: &[&str]| {
        let mut args = vec!["eval"];
        args.extend_from_slice(run);
        args.extend_from_slice(&["--episodes", "1", "--seeds", "1"]);
        cojump(&args)
    };
    // Each run must drive the robot it trained.
    let (code, _, err) = eval_one(&["--launcher", js, "--jumper", ls]);
    assert_eq!(code, 2);
    assert!(
        err.contains("trained the jumper, not the launcher"),
        "{err}"
    );
    // A solo run is not a Co-jump MAPPO run.
    let (code, _, err) = eval_one(&["--checkpoint", ls]);
    assert_eq!(code, 2);
    assert!(err.contains("1 agents"), "{err}");
    let (code, _, err) = cojump(&["baseline", "--method", "ppo", "--robot", "jumper"]);
    assert_eq!(code, 2);
    assert!(err.contains("--method ppo"), "{err}");
    let _ = std::fs::remove_dir_all(&root);
}

/// The Atanassov baseline teaches Robot L (Aliengo) in-place jumps well enough to open its
/// forward stage (≥ 50 % success over 256 episodes: jumped, landed within 0.2 m, peak ≥ 80 % of
/// the commanded rise, nothing but feet touching) within 400 iterations of 64 envs × 24 steps.
/// Measured: iteration 97 (149 k samples, ~17 s on 2 cores), best mean rise 0.47 m.
/// `cargo test --release --test baseline -- --nocapture` prints the curve.
#[test]
fn atanassov_teaches_the_launcher_to_jump() {
    use cojump::cli::baseline::baseline_ppo;
    use cojump::trainers::Trainer;
    let s = BaselineSettings::new(Method::Atanassov, Role::Launcher);
    let mut env = baseline_env(&cfg(), s, 64, 0, 2).unwrap();
    let mut t = Trainer::new(baseline_ppo(Method::Atanassov, 0, 2), &env).unwrap();
    env.reset().unwrap();
    let started = std::time::Instant::now();
    let mut best_rise = 0.0f64;
    for it in 1..=400 {
        t.iterate(&mut env).unwrap();
        let ended = env.take_ended();
        let jumps: Vec<_> = ended.iter().filter(|e| e.jump).collect();
        if !jumps.is_empty() {
            let rise = jumps.iter().map(|e| e.rise).sum::<f64>() / jumps.len() as f64;
            best_rise = best_rise.max(rise);
        }
        if it % 20 == 0 {
            println!(
                "it {it}: stage {}, best mean rise {best_rise:.3} m, {:.0} s",
                env.stage(),
                started.elapsed().as_secs_f64()
            );
        }
        if env.stage() == 1 {
            println!("forward stage opened at iteration {it}, best mean rise {best_rise:.3} m");
            assert!(best_rise > 0.3, "{best_rise}");
            return;
        }
    }
    panic!("the forward stage never opened (best mean rise {best_rise:.3} m)");
}
