//! `cojump bench`: the scene benchmark (random-action scene, interleaved backends, ratios to
//! the first) and `bench --train` (the MAPPO loop's split, memory per env) emit well-formed
//! output. Tiny sizes; no timed assertion (speed is measured by the benchmarks only).

use std::path::PathBuf;
use std::process::Command;

use serde_json::Value;

/// Runs the binary in a fresh empty folder (so that a file written by mistake shows).
fn cojump(args: &[&str]) -> (i32, String, String, PathBuf) {
    let dir = std::env::temp_dir().join(format!(
        "cojump-bench-{}-{}",
        std::process::id(),
        args.join("_").replace(['/', ','], "-")
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_cojump"))
        .args(args)
        .current_dir(&dir)
        .output()
        .expect("binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
        dir,
    )
}

fn json(args: &[&str]) -> Value {
    let (code, out, err, dir) = cojump(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    let _ = std::fs::remove_dir_all(dir);
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: {e}: {out}"))
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

const SCENES: [&str; 4] = [
    "go1 standing",
    "co-jump stack at rest",
    "jumper dropped 0.2 m",
    "co-jump random actions",
];

#[test]
fn one_backend_keeps_its_keys_and_has_the_random_action_scene() {
    let doc = json(&["bench", "--json", "--substeps", "12", "--reps", "2"]);
    for k in [
        "backend",
        "solver",
        "dt",
        "substeps",
        "repetitions",
        "scenes",
    ] {
        assert!(doc.get(k).is_some(), "{k}: {doc}");
    }
    let scenes = doc["scenes"].as_array().unwrap();
    let names: Vec<&str> = scenes
        .iter()
        .map(|s| s["scene"].as_str().unwrap())
        .collect();
    assert_eq!(names, SCENES);
    for s in scenes {
        let us = num(&s["us_per_substep"]);
        assert!(num(&s["us_per_substep_min"]) <= us && us <= num(&s["us_per_substep_max"]));
        assert_eq!(s["us_per_substep_repetitions"].as_array().unwrap().len(), 2);
        assert!(num(&s["contacts_mean"]) > 0.0, "{s}");
        let iters = num(&s["solver_iterations_mean"]);
        // Flailing legs make and break contacts: the solver cannot always stop at its warm start.
        if s["scene"] == "co-jump random actions" {
            assert!(iters > 0.0, "{s}");
        }
        assert!(iters.is_finite() && iters >= 0.0, "{s}");
        assert!(s["contacts_max"].as_u64().unwrap() >= 4, "{s}");
        assert!(s["falls"].as_u64().is_some());
        assert_eq!(num(&s["ratio_to_first"]), 1.0);
    }
}

#[test]
fn random_actions_fall_and_reset() {
    // 10 s of random targets: the jumper comes off the board (a fall) at least once.
    let doc = json(&["bench", "--json", "--substeps", "2000", "--reps", "1"]);
    let r = &doc["scenes"][3];
    assert_eq!(r["scene"], "co-jump random actions");
    assert!(r["falls"].as_u64().unwrap() >= 1, "{r}");
}

#[test]
fn scene_filter_times_only_the_matching_scenes() {
    let doc = json(&[
        "bench",
        "--json",
        "--substeps",
        "8",
        "--reps",
        "1",
        "--scene",
        "stack",
    ]);
    let names: Vec<&str> = doc["scenes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["scene"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["co-jump stack at rest"]);
}

/// The backends to interleave: native twice (always built) and the others where built.
fn backends() -> Vec<&'static str> {
    let mut b = vec!["native", "native"];
    if cfg!(feature = "mujoco") {
        b.push("mujoco");
    }
    if cfg!(feature = "rapier") {
        b.push("rapier");
    }
    b
}

#[test]
fn several_backends_interleave_alternating_with_ratios_to_the_first() {
    let list = backends().join(",");
    let doc = json(&[
        "bench",
        "--json",
        "--backend",
        &list,
        "--substeps",
        "4",
        "--reps",
        "4",
    ]);
    let n = backends().len();
    let runs = doc["runs"].as_array().unwrap();
    assert_eq!(runs.len(), n);
    let order: Vec<Vec<u64>> = doc["order"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| {
            o.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_u64().unwrap())
                .collect()
        })
        .collect();
    let fwd: Vec<u64> = (0..n as u64).collect();
    let rev: Vec<u64> = fwd.iter().rev().copied().collect();
    assert_eq!(order, vec![fwd.clone(), rev.clone(), fwd, rev]);
    assert_eq!(doc["order_names"][1][0], backends()[n - 1]);
    for (b, run) in runs.iter().enumerate() {
        assert_eq!(run["backend"], backends()[b]);
        let scenes = run["scenes"].as_array().unwrap();
        assert_eq!(scenes.len(), 4);
        for s in scenes {
            let r = num(&s["ratio_to_first"]);
            if b == 0 {
                assert_eq!(r, 1.0);
                assert_eq!(num(&s["ratio_to_first_min"]), 1.0);
                assert_eq!(num(&s["ratio_to_first_max"]), 1.0);
            } else {
                assert!(r > 0.0 && r.is_finite(), "{s}");
                assert!(num(&s["ratio_to_first_min"]) <= r && r <= num(&s["ratio_to_first_max"]));
            }
            assert_eq!(s["ratio_to_first_repetitions"].as_array().unwrap().len(), 4);
        }
    }
    let ratios = doc["ratios"].as_array().unwrap();
    assert_eq!(ratios.len(), 4);
    for r in ratios {
        assert_eq!(r["first"], "native");
        let per = r["ratio_to_first"].as_array().unwrap();
        assert_eq!(per.len(), n);
        assert_eq!(num(&per[0]), 1.0);
    }
}

#[test]
fn the_table_names_every_scene_and_the_order() {
    let (code, out, err, dir) = cojump(&[
        "bench",
        "--backend",
        "native,native",
        "--substeps",
        "4",
        "--reps",
        "2",
    ]);
    let _ = std::fs::remove_dir_all(dir);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("interleaved (rep 1: native, native; rep 2: native, native"),
        "{out}"
    );
    for s in SCENES {
        assert!(out.contains(s), "{s}: {out}");
    }
    assert!(out.contains("ratio"), "{out}");
}

#[test]
fn train_loop_splits_its_time_and_reports_memory_per_env() {
    let (code, out, err, dir) = cojump(&[
        "bench",
        "--train",
        "--json",
        "--network",
        "cpu",
        "--envs",
        "2",
        "--threads",
        "1,2",
        "--iterations",
        "1",
        "--substeps",
        "8",
        "--reps",
        "1",
    ]);
    assert_eq!(code, 0, "{err}");
    // No file written.
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
    let _ = std::fs::remove_dir_all(dir);
    let doc: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(doc["network"], "cpu");
    assert_eq!(doc["hidden"], serde_json::json!([256, 128, 64]));
    assert_eq!(doc["envs"], 2);
    assert!(num(&doc["samples_per_s"]) > 0.0);
    let loops = doc["loops"].as_array().unwrap();
    assert_eq!(loops.len(), 2);
    for (i, l) in loops.iter().enumerate() {
        assert_eq!(l["threads"], i as u64 + 1);
        let f = &l["fractions"];
        let sum: f64 = ["physics", "task", "inference", "update", "other"]
            .iter()
            .map(|k| {
                let x = num(&f[*k]);
                assert!((0.0..=1.0).contains(&x), "{k}: {f}");
                x
            })
            .sum();
        assert!((sum - 1.0).abs() < 1e-9, "{f}");
        assert!(num(&f["physics"]) > 0.0 && num(&f["update"]) > 0.0, "{f}");
        for k in ["physics", "task", "inference", "update", "env", "wall"] {
            assert!(num(&l["seconds"][k]) >= 0.0, "{k}");
        }
        assert!(num(&l["over_bare_physics"]["native"]) > 0.0);
        if cfg!(feature = "mujoco") {
            assert!(num(&l["over_bare_physics"]["mujoco"]) > 0.0);
        }
    }
    assert_eq!(num(&loops[0]["ratio_to_first_threads"]), 1.0);
    assert!(num(&loops[1]["ratio_to_first_threads"]) > 0.0);
    let bare = &doc["bare_physics"];
    assert_eq!(bare["scene"], "co-jump random actions");
    assert_eq!(bare["substeps_per_env_step"], 4);
    assert!(num(&bare["backends"][0]["env_steps_per_s"]) > 0.0);
    assert_eq!(num(&bare["backends"][0]["ratio_to_first"]), 1.0);
    let m = &doc["memory"];
    let per_env = num(&m["bytes_per_env"]);
    // The binary counts its allocations: an env holds tens of KiB at least.
    assert!(per_env > 10_000.0, "{m}");
    let parts = num(&m["vec_env_bytes_per_env"]) + num(&m["training_env_bytes_per_env"]);
    assert!((parts - per_env).abs() < 1e-6, "{m}");
    assert!(num(&m["trainer_bytes"]) > 0.0);
    assert!(m["method"].as_str().unwrap().contains("allocator"));
}

#[test]
fn bad_flags_are_one_line_errors() {
    for (args, want) in [
        (&["bench", "--train", "--network", "huge"][..], "--network"),
        (&["bench", "--train", "--threads", "0"][..], "--threads"),
        (&["bench", "--train", "--threads", "1,x"][..], "--threads"),
        (&["bench", "--train", "--envs", "0"][..], "--envs"),
        (
            &["bench", "--train", "--iterations", "0"][..],
            "--iterations",
        ),
        (
            &["bench", "--train", "--backend", "native,native"][..],
            "one name",
        ),
        (
            &["bench", "--train", "--backend", "warp"][..],
            "--backend warp",
        ),
        (&["bench", "--envs", "4"][..], "--train only"),
        (&["bench", "--backend", "native,"][..], "empty name"),
        (&["bench", "--reps", "0"][..], "--repetitions"),
        (&["bench", "--scene", "nowhere"][..], "matches none"),
        (&["bench", "--train", "--scene", "stack"][..], "--scene"),
    ] {
        let (code, out, err, dir) = cojump(args);
        let _ = std::fs::remove_dir_all(dir);
        assert_eq!(code, 2, "{args:?}: {out} {err}");
        assert!(err.contains(want), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}
