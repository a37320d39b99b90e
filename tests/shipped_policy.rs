//! The policies shipped in `policies/aliengo-go1-base/` and `policies/js01-go2/` (README,
//! "Learning"). The Aliengo–Go1 one: it loads as an
//! exported folder, it was exported at the end of the curriculum, and it still does the
//! Co-jump on the full task — a regression in the physics, the task or the policy format that
//! breaks a trained policy shows here. Deterministic actions: the result is the same on every
//! machine and at any thread count; 3 × 64 episodes measured 84.9 % at 0.8 m
//! (the policy shipped before 25 December 2026: 84.4 %).

#[allow(dead_code)] // only the binary runner, not the scratch dirs
mod common;

use serde_json::Value;

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/policies/aliengo-go1-base");
const JS01_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/policies/js01-go2");

/// `dir`'s task parameters are `preset`'s final stage: it was exported at the full task.
fn exported_at_the_full_task(dir: &str, preset: &str) {
    let text = std::fs::read_to_string(format!("{dir}/task_params.json")).unwrap();
    let shipped: Value = serde_json::from_str(&text).unwrap();
    let (code, out, err) = common::cojump(&["task", "--config", preset]);
    assert_eq!(code, 0, "{err}");
    let task: Value = serde_json::from_str(&out).unwrap();
    let full = &task["curriculum"]["final_params"];
    for key in [
        "gravity",
        "target_yaw_max",
        "target_height_min",
        "target_height_max",
        "init_height",
        "init_orientation",
        "settling_delay_min",
        "settling_delay_max",
    ] {
        let (a, b) = (shipped[key].as_f64().unwrap(), full[key].as_f64().unwrap());
        assert!(
            (a - b).abs() < 1e-9,
            "{dir}: {key}: shipped {a}, {preset}'s final stage {b}"
        );
    }
}

/// Deterministic success of `dir` over 16 episodes of seed 0 at platform height `h`.
fn success_at(dir: &str, h: &str) -> (f64, Value) {
    let doc = common::cojump_json(&[
        "eval",
        "--policy",
        dir,
        "--episodes",
        "16",
        "--seeds",
        "1",
        "--height",
        h,
        "--json",
    ]);
    let rate = doc["over_seeds"]["success_rate"]["mean"].as_f64().unwrap();
    (rate, doc)
}

#[test]
fn the_shipped_policy_was_exported_at_the_full_task() {
    exported_at_the_full_task(DIR, "aliengo-go1-base");
}

#[test]
fn the_js01_go2_policy_was_exported_at_the_full_task() {
    exported_at_the_full_task(JS01_DIR, "js01-go2-base");
}

/// `dir` co-jumps on the full task at platform height `h`: ≥ 50 % over 16 episodes, evaluated
/// with the full task's settling delay and prone start.
fn co_jumps_on_the_full_task(dir: &str, h: &str) {
    let (rate, doc) = success_at(dir, h);
    assert!(
        rate >= 0.5,
        "{dir}: success {rate} over 16 episodes at {h} m"
    );
    // The failures are broken down: with the success, the outcomes' shares cover every
    // episode, and the endings' too.
    let o = &doc["per_seed"][0]["outcomes"];
    let share = |k: &str| o[k]["mean"].as_f64().unwrap_or_else(|| panic!("{k}: {o}"));
    let failed: f64 = [
        "no_jump",
        "no_landing",
        "missed_long",
        "missed_short",
        "missed_wide",
        "landed_failed",
    ]
    .iter()
    .map(|k| share(k))
    .sum();
    assert!(
        (rate + failed - 1.0).abs() < 1e-9,
        "{dir}: {rate} + {failed}"
    );
    let ended: f64 = [
        "launcher_base_contact",
        "jumper_base_contact",
        "jumper_fallen",
        "time_out",
    ]
    .iter()
    .map(|k| share(k))
    .sum();
    assert!((ended - 1.0).abs() < 1e-9, "{dir}: endings {ended}");
    let p = &doc["task_params"];
    assert_eq!(p["settling_delay_min"].as_f64(), Some(1.0));
    assert_eq!(p["settling_delay_max"].as_f64(), Some(1.6));
    assert_eq!(p["init_orientation"].as_f64(), Some(1.0));
}

/// `dir/policy.json`'s PD gains are those of its `config.toml`: the policy's, and the stand
/// gains of the settling delay (the policy's where the config sets none; `policy.json` files
/// exported before the stand gains existed leave them out, which means the same).
fn policy_json_gains_are_the_configs(dir: &str) {
    let meta: Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{dir}/policy.json")).unwrap())
            .unwrap();
    let task = common::cojump_json(&["task", "--config", &format!("{dir}/config.toml")]);
    for robot in ["launcher", "jumper"] {
        let (m, a) = (&meta["robots"][robot], &task["action"][robot]);
        assert_eq!(m["kp"], a["kp"], "{dir}: {robot} kp");
        assert_eq!(m["kd"], a["kd"], "{dir}: {robot} kd");
        for (settle, own) in [("settle_kp", "kp"), ("settle_kd", "kd")] {
            let want = a.get(settle).unwrap_or(&a[own]);
            match m.get(settle) {
                Some(v) => assert_eq!(v, want, "{dir}: {robot} {settle}"),
                None => assert!(a.get(settle).is_none(), "{dir}: {robot} {settle} missing"),
            }
        }
    }
}

#[test]
fn the_shipped_policies_list_their_configs_gains() {
    policy_json_gains_are_the_configs(DIR);
    policy_json_gains_are_the_configs(JS01_DIR);
    // The Js01 stack stands on its stand gains through the delay (tests/settle_gains.rs): a
    // deployment must be told.
    let meta: Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{JS01_DIR}/policy.json")).unwrap())
            .unwrap();
    let l = &meta["robots"]["launcher"];
    assert!(l["settle_kp"].as_f64().unwrap() > l["kp"].as_f64().unwrap());
    assert!(meta["settle"].as_str().unwrap().contains("settle_kp"));
}

#[test]
fn the_js01_go2_policy_co_jumps_at_1_2_m() {
    // 3 × 64 episodes measured at the exported checkpoint: see policies/js01-go2/README.md.
    co_jumps_on_the_full_task(JS01_DIR, "1.2");
}

#[test]
fn the_shipped_policy_co_jumps_on_the_full_task() {
    co_jumps_on_the_full_task(DIR, "0.8");
}

#[test]
fn eval_episode_length_replaces_the_configs() {
    // Half a second is inside the 1.0–1.6 s settling delay, when no action applies: no episode
    // can succeed, where the config's 4 s episodes succeed (the test above).
    let doc = common::cojump_json(&[
        "eval",
        "--policy",
        DIR,
        "--episodes",
        "8",
        "--seeds",
        "1",
        "--height",
        "0.8",
        "--episode-length",
        "0.5",
        "--json",
    ]);
    assert_eq!(doc["episode_length"].as_f64(), Some(0.5));
    let rate = doc["over_seeds"]["success_rate"]["mean"].as_f64().unwrap();
    assert_eq!(rate, 0.0, "success within 0.5 s episodes");
    for bad in ["0", "-4", "NaN", "inf"] {
        let (code, _, err) = common::cojump(&[
            "eval",
            "--policy",
            DIR,
            "--episodes",
            "1",
            "--seeds",
            "1",
            &format!("--episode-length={bad}"),
        ]);
        assert_eq!(code, 2, "--episode-length {bad} accepted");
        assert!(
            err.contains("--episode-length") && err.lines().count() == 1,
            "{err}"
        );
    }
}
