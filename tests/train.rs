//! `cojump train / eval / export` end to end on a tiny network: the run directory's files,
//! resuming continues the iteration count and the curricula, evaluation and export read the
//! checkpoint, and bad input is refused in one line.

use std::path::{Path, PathBuf};

mod common;

use cojump::core::policy::{MlpPolicy, Policy};
use common::{cojump, TINY};
use serde_json::Value;

fn dir(name: &str) -> PathBuf {
    common::scratch("train", name)
}

fn csv_rows(p: &Path) -> Vec<String> {
    std::fs::read_to_string(p)
        .unwrap()
        .lines()
        .map(str::to_string)
        .collect()
}

#[test]
fn train_resume_eval_export() {
    let d = dir("run");
    let cfg = common::tiny_config(&d);
    let run = d.join("run");
    let run_s = run.to_str().unwrap();
    let (code, _, err) = common::train(
        &cfg,
        &run,
        &["--iterations", "2", "--seed", "3", "--keep-every", "1"],
    );
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("it 2/2"), "{err}");
    // A snapshot per iteration; the last one is the run's checkpoint, and each one evaluates
    // as a run directory does.
    let snap = |it: u64| run.join("snapshots").join(format!("iter-{it:06}"));
    for f in ["config.toml", "checkpoint.safetensors"] {
        assert_eq!(
            std::fs::read(snap(2).join(f)).unwrap(),
            std::fs::read(run.join(f)).unwrap(),
            "{f}"
        );
    }
    assert_ne!(
        std::fs::read(snap(1).join("checkpoint.safetensors")).unwrap(),
        std::fs::read(run.join("checkpoint.safetensors")).unwrap()
    );
    let at = |d: &Path| common::eval_small(&["--checkpoint", d.to_str().unwrap()]);
    assert_eq!(at(&snap(2))["over_seeds"], at(&run)["over_seeds"]);
    // The sweep: one row per snapshot in iteration order, each the snapshot's own evaluation
    // on the same seeds, its sample count read from it, and the best row the highest rate
    // (the later of equals).
    let sweep = common::eval_small(&["--checkpoint", run_s, "--snapshots"]);
    let rows = sweep["snapshots"].as_array().unwrap();
    assert_eq!(rows.len(), 2, "{sweep}");
    for (k, r) in rows.iter().enumerate() {
        let it = k as u64 + 1;
        assert_eq!(r["iteration"], it);
        assert_eq!(r["samples"], it * 8 * 2, "2 envs × 8-step rollouts");
        assert_eq!(r["over_seeds"], at(&snap(it))["over_seeds"], "iter {it}");
    }
    let rate = |r: &Value| r["over_seeds"]["success_rate"]["mean"].as_f64().unwrap();
    let want = if rate(&rows[0]) > rate(&rows[1]) {
        0
    } else {
        1
    };
    assert_eq!(sweep["best"], rows[want]);
    let later = common::eval_small(&[
        "--checkpoint",
        run_s,
        "--snapshots",
        "--snapshots-from",
        "2",
    ]);
    assert_eq!(later["snapshots"].as_array().unwrap().len(), 1);
    assert_eq!(later["snapshots"][0]["iteration"], 2);
    // Refused, nothing on stdout: rows on each snapshot's own stage, flags that do not go
    // with a sweep.
    for args in [
        &["--snapshots", "--stage", "current"][..],
        &["--snapshots", "--replay", "rp"],
        &["--snapshots-from", "2"],
        &["--snapshots", "--policy", "policies/aliengo-go1-base"],
    ] {
        let (code, out, err) = cojump(&[&["eval", "--checkpoint", run_s], args].concat());
        assert_ne!(code, 0, "{args:?}: {out}");
        assert!(
            out.is_empty() && err.contains("--"),
            "{args:?}: {out} {err}"
        );
    }
    // No snapshot to sweep: a one-line error naming the folder, nothing printed as a result.
    for (from, d) in [("3", run.clone()), ("0", snap(1))] {
        let ds = d.to_str().unwrap();
        let (code, out, err) = cojump(&[
            "eval",
            "--checkpoint",
            ds,
            "--snapshots",
            "--snapshots-from",
            from,
            "--json",
        ]);
        assert_ne!(code, 0, "{out}");
        assert!(
            out.is_empty() && err.contains(&format!("{ds}/snapshots")),
            "{err}"
        );
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
    for f in [
        "config.toml",
        "checkpoint.safetensors",
        "train.csv",
        "progress.json",
    ] {
        assert!(run.join(f).is_file(), "{f} missing");
    }
    let rows = csv_rows(&run.join("train.csv"));
    assert_eq!(rows.len(), 3, "header + 2 iterations");
    let header: Vec<&str> = rows[0].split(',').collect();
    assert!(header.contains(&"jumper_success") && header.contains(&"launcher_height_difference"));
    assert!(header.contains(&"agent1_kl") && header.contains(&"gravity"));
    for r in &rows[1..] {
        assert_eq!(r.split(',').count(), header.len(), "{r}");
    }
    // 1 s episodes, 8-step rollouts of 2 envs: episodes end within the run.
    let p: Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("progress.json")).unwrap()).unwrap();
    assert_eq!(p["iteration"], 2);
    assert_eq!(p["samples"], 2 * 8 * 2);

    // Resume to 4 iterations: the log continues, the counters too.
    let (code, _, err) = cojump(&[
        "train",
        "--resume",
        run_s,
        "--iterations",
        "4",
        "--threads",
        "1",
    ]);
    assert_eq!(code, 0, "{err}");
    let rows = csv_rows(&run.join("train.csv"));
    assert_eq!(rows.len(), 5, "{rows:?}");
    assert!(rows[3].starts_with("3,"), "{}", rows[3]);
    let timesteps = |r: &str| r.split(',').nth(2).unwrap().parse::<u64>().unwrap();
    assert_eq!(
        timesteps(&rows[4]),
        4 * 8,
        "batch steps continue across the resume"
    );
    // The run's checkpoint, newer than its last snapshot, closes the sweep, its iteration
    // told by progress.json; the evaluation flags reach every row as they reach `eval`.
    let flags = [
        "--stage",
        "initial",
        "--height",
        "0.9",
        "--episode-length",
        "0.5",
    ];
    let sweep = common::eval_small(&[&["--checkpoint", run_s, "--snapshots"], &flags[..]].concat());
    let rows_s = sweep["snapshots"].as_array().unwrap();
    let last = rows_s.last().unwrap();
    assert_eq!(last["iteration"], 4, "{sweep}");
    assert_eq!(last["samples"], 4 * 8 * 2);
    assert_eq!(last["snapshot"], run_s);
    let own = common::eval_small(&[&["--checkpoint", run_s], &flags[..]].concat());
    for k in ["over_seeds", "task_params", "episode_length"] {
        assert_eq!(last[k], own[k], "{k}");
    }
    assert_eq!(own["task_params"]["target_height_max"], 0.9);
    assert_eq!(sweep["episode_length"], 0.5);
    let n = rows_s.len() as f64;
    let mean = rows_s
        .iter()
        .map(|r| r["over_seeds"]["success_rate"]["mean"].as_f64().unwrap())
        .sum::<f64>()
        / n;
    let got = sweep["over_snapshots"]["success_rate"]["mean"]
        .as_f64()
        .unwrap();
    assert!((got - mean).abs() < 1e-12, "{got} against {mean}");

    // The outcome columns close each row; on a row with episodes they and the success rate
    // share out the episodes.
    let header: Vec<String> = rows[0].split(',').map(String::from).collect();
    let outcome_cols = header.iter().filter(|h| h.starts_with("outcome_")).count();
    assert_eq!(outcome_cols, 6, "{header:?}");
    assert_eq!(header.last().map(String::as_str), Some("landing_across"));
    for r in &rows[1..] {
        let f: Vec<&str> = r.split(',').collect();
        let col = |name: &str| f[header.iter().position(|h| h == name).unwrap()];
        if let Ok(rate) = col("success_rate").parse::<f64>() {
            let sum: f64 = header
                .iter()
                .zip(&f)
                .filter(|(h, _)| h.starts_with("outcome_"))
                .map(|(_, v)| v.parse::<f64>().unwrap())
                .sum();
            assert!((rate + sum - 1.0).abs() < 1e-9, "{r}");
        }
    }
    // A log of an older build, which wrote no outcome columns and no `landing_height`,
    // `jumper_vel_xy_tracking` or `landed_power` term: resumed, it gets today's header and its
    // rows empty fields there, every other field under its own name; the new rows fill them.
    let added = |h: &str| {
        h.starts_with("outcome_")
            || h.starts_with("landing_")
            || h.ends_with("_landing_height")
            || h.ends_with("_jumper_vel_xy_tracking")
            || h.ends_with("_landed_power")
    };
    assert_eq!(header.iter().filter(|h| added(h)).count(), 14, "{header:?}");
    let strip = |line: &str| -> String {
        line.split(',')
            .zip(&header)
            .filter(|(_, h)| !added(h))
            .map(|(f, _)| f)
            .collect::<Vec<_>>()
            .join(",")
    };
    let older: String = rows.iter().map(|r| strip(r) + "\n").collect();
    std::fs::write(run.join("train.csv"), older).unwrap();
    let (code, _, err) = cojump(&[
        "train",
        "--resume",
        run_s,
        "--iterations",
        "5",
        "--threads",
        "1",
    ]);
    assert_eq!(code, 0, "{err}");
    let upgraded = csv_rows(&run.join("train.csv"));
    assert_eq!(upgraded.len(), 6, "{upgraded:?}");
    assert_eq!(upgraded[0], rows[0], "today's header");
    for (k, r) in upgraded.iter().enumerate().skip(1) {
        assert_eq!(r.split(',').count(), header.len(), "{r}");
        if k <= 4 {
            let want: Vec<&str> = rows[k]
                .split(',')
                .zip(&header)
                .map(|(f, h)| if added(h) { "" } else { f })
                .collect();
            assert_eq!(r, &want.join(","), "older row {k}");
        }
    }

    // Evaluate and export.
    let v = common::eval_small(&["--checkpoint", run_s]);
    assert_eq!(v["seeds"], 2);
    assert_eq!(v["over_seeds"]["episodes"], 4);
    assert!(
        v["over_seeds"]["peak_jumper_height"]["mean"]
            .as_f64()
            .unwrap()
            > 0.3
    );

    let exp = d.join("export");
    let (code, _, err) = cojump(&[
        "export",
        "--checkpoint",
        run_s,
        "--out",
        exp.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let meta: Value =
        serde_json::from_str(&std::fs::read_to_string(exp.join("policy.json")).unwrap()).unwrap();
    assert_eq!(meta["robots"]["jumper"]["model"], "go1");
    assert_eq!(meta["policy_dt"], 0.02);
    // No stand gains in the config: the delay stands on the policy's gains.
    for robot in ["launcher", "jumper"] {
        let r = &meta["robots"][robot];
        assert_eq!((&r["settle_kp"], &r["settle_kd"]), (&r["kp"], &r["kd"]));
        assert!(r["kp"].as_f64().unwrap() > 0.0);
    }
    for robot in ["launcher", "jumper"] {
        let bytes = std::fs::read(exp.join(format!("{robot}.cjpol"))).unwrap();
        let mut p = MlpPolicy::from_bytes(&bytes).unwrap();
        assert_eq!(p.sizes(), &[52, 16, 16, 12]);
        let obs = [0.1f32; 52];
        let mut a = [0.0f32; 12];
        p.act(&obs, &mut a).unwrap();
        assert!(a.iter().all(|x| x.is_finite()));
    }

    // The exported folder evaluates by itself (its config.toml and stage), like the run.
    assert!(exp.join("config.toml").is_file() && exp.join("task_params.json").is_file());
    let eval = |src: (&str, &str), extra: &[&str]| -> Value {
        let mut args = vec![
            "eval",
            src.0,
            src.1,
            "--episodes",
            "2",
            "--seeds",
            "1",
            "--threads",
            "1",
            "--json",
        ];
        args.extend_from_slice(extra);
        let (code, out, err) = cojump(&args);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str(&out).unwrap()
    };
    let exp_s = exp.to_str().unwrap();
    for stage in ["initial", "current", "final"] {
        let a = eval(
            ("--checkpoint", run_s),
            &["--stage", stage, "--first-seed", "4"],
        );
        let b = eval(
            ("--policy", exp_s),
            &["--stage", stage, "--first-seed", "4"],
        );
        assert_eq!(a["over_seeds"], b["over_seeds"], "{stage}");
        assert_eq!(a["task_params"], b["task_params"], "{stage}");
        assert_eq!(b["first_seed"], 4);
    }
    // The curricula's first stage and the full task differ (gravity 7 vs 9.81).
    let initial = eval(("--policy", exp_s), &["--stage", "initial"]);
    let full = eval(("--policy", exp_s), &[]);
    assert_eq!(initial["task_params"]["gravity"], 7.0);
    assert_eq!(full["task_params"]["gravity"], 9.81);
    // Another first seed, other episodes.
    let other = eval(("--policy", exp_s), &["--first-seed", "9"]);
    assert_ne!(other["per_seed"], full["per_seed"]);
}

#[test]
fn bad_training_input_is_refused_in_one_line() {
    let d = dir("bad");
    let cfg = d.join("bad.toml");
    std::fs::write(&cfg, "[train.ppo]\nrollot = 8\n").unwrap();
    let out = d.join("r");
    let train = || {
        cojump(&[
            "train",
            "--config",
            cfg.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
    };
    let (code, _, err) = train();
    assert_eq!(code, 2);
    assert!(
        err.contains("train.ppo.rollot") && err.contains("unknown field"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");

    std::fs::write(&cfg, "[train]\nenvs = 0\n").unwrap();
    let (code, _, err) = train();
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("train.envs"), "{err}");

    // A truncated checkpoint is refused, naming the problem.
    let run = d.join("run");
    std::fs::create_dir_all(&run).unwrap();
    std::fs::write(
        run.join("config.toml"),
        TINY.replace("extends = \"aliengo-go1-base\"\n", ""),
    )
    .unwrap();
    std::fs::write(
        run.join("checkpoint.safetensors"),
        b"\x08\x00\x00\x00\x00\x00\x00\x00{}",
    )
    .unwrap();
    let (code, _, err) = cojump(&["eval", "--checkpoint", run.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.starts_with("error: ") && err.contains("checkpoint"),
        "{err}"
    );
    let (code, _, err) = cojump(&["eval", "--checkpoint", d.join("nothing").to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("not a run directory"), "{err}");
    // An exported folder with a corrupt actor, or without its config.
    let pol = d.join("policy");
    std::fs::create_dir_all(&pol).unwrap();
    std::fs::write(pol.join("launcher.cjpol"), b"not a policy").unwrap();
    let (code, _, err) = cojump(&["eval", "--policy", pol.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("config.toml") && err.lines().count() == 1,
        "{err}"
    );
    std::fs::write(pol.join("config.toml"), "extends = \"aliengo-go1-base\"\n").unwrap();
    let (code, _, err) = cojump(&["eval", "--policy", pol.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("launcher.cjpol") && err.lines().count() == 1,
        "{err}"
    );
    let (code, _, err) = cojump(&["eval", "--policy", pol.to_str().unwrap(), "--stage", "mid"]);
    assert_eq!(code, 2);
    assert!(err.contains("--stage"), "{err}");
    let (code, _, err) = cojump(&["train", "--backend", "mujoco", "--iterations", "1"]);
    assert_eq!(code, 2);
    assert!(err.contains("--backend mujoco"), "{err}");
}

/// `train --init-from`: a new run (its own config — here another jumper and env count — its
/// own counters) starting from another run's networks and normalisers, the paper's
/// fine-tuning protocol.
#[test]
fn init_from_starts_a_new_run_from_another_runs_networks() {
    let d = dir("init-from");
    let cfg = common::tiny_config(&d);
    let go2 = d.join("tiny-go2.toml");
    std::fs::write(
        &go2,
        format!("{TINY}\n[robots]\njumper = \"go2\"\n")
            .replace("name = \"tiny\"", "name = \"tiny-go2\"")
            .replace("envs = 2", "envs = 3"),
    )
    .unwrap();
    let (base, fine, other) = (d.join("base"), d.join("fine"), d.join("other"));
    let run = |config: &Path, out: &Path, extra: &[&str]| {
        common::train(config, out, &[&["--quiet"], extra].concat())
    };
    let (code, _, err) = run(&cfg, &base, &["--iterations", "2"]);
    assert_eq!(code, 0, "{err}");
    let base_s = base.to_str().unwrap();
    let (code, _, err) = run(&go2, &fine, &["--iterations", "0", "--init-from", base_s]);
    assert_eq!(code, 0, "{err}");
    // Before any update the new run's policies are the base run's, byte for byte.
    let read = |run: &Path| {
        cojump::trainers::checkpoint::read_policies(run.join("checkpoint.safetensors"))
            .unwrap()
            .0
            .iter()
            .map(|p| p.to_bytes())
            .collect::<Vec<_>>()
    };
    assert_eq!(read(&fine), read(&base));
    let p: Value = serde_json::from_str(
        &std::fs::read_to_string(fine.join("progress.json")).unwrap_or_else(|_| "{}".into()),
    )
    .unwrap();
    assert!(p.get("iteration").is_none_or(|i| i == 0), "a new run: {p}");
    // Other network sizes are refused, naming them.
    let wide = d.join("wide.toml");
    std::fs::write(
        &wide,
        TINY.replace("actor_hidden = [16, 16]", "actor_hidden = [32]"),
    )
    .unwrap();
    let (code, _, err) = run(&wide, &other, &["--iterations", "0", "--init-from", base_s]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--init-from") && err.contains("actor"),
        "{err}"
    );
    let (code, _, err) = run(&cfg, &other, &["--resume", base_s, "--init-from", base_s]);
    assert_ne!(code, 0);
    assert!(err.contains("cannot be used with"), "{err}");
}

#[test]
fn resume_trains_under_the_runs_config() {
    let d = dir("resume-config");
    let cfg = common::tiny_config(&d);
    let run = d.join("run");
    let run_s = run.to_str().unwrap();
    let (code, _, err) = common::train(
        &cfg,
        &run,
        &["--iterations", "1", "--quiet", "--keep-every", "1"],
    );
    assert_eq!(code, 0, "{err}");
    let edit = |run: &Path, key: &str, value: toml::Value| {
        let p = run.join("config.toml");
        let mut t: toml::Table = toml::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
        t["train"]["ppo"]
            .as_table_mut()
            .unwrap()
            .insert(key.into(), value);
        std::fs::write(&p, toml::to_string(&t).unwrap()).unwrap();
    };
    let resume = |run: &Path, to: &str| {
        cojump(&[
            "train",
            "--resume",
            run.to_str().unwrap(),
            "--iterations",
            to,
            "--quiet",
        ])
    };
    // An unchanged config resumes without a word about it.
    let (code, _, err) = resume(&run, "2");
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("train.ppo"), "{err}");
    // A changed key is told once, old → new, and the checkpoint keeps it from there.
    edit(&run, "entropy_coef", toml::Value::Float(0.01));
    let (code, _, err) = resume(&run, "3");
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("train.ppo.entropy_coef: 0 → 0.01"), "{err}");
    assert_eq!(err.matches("train.ppo").count(), 1, "{err}");
    let (code, _, err) = resume(&run, "4");
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("train.ppo"), "stored at iteration 3: {err}");
    // A new learning rate takes over from the run's adapted one: with one epoch, the KL rule
    // moves it once, by lr_factor 1.5 at most, in the first iteration after the resume.
    edit(&run, "learning_rate", toml::Value::Float(0.003));
    edit(&run, "epochs", toml::Value::Integer(1));
    let (code, _, err) = resume(&run, "5");
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("learning_rate: 0.0005 → 0.003") && err.contains("epochs: 8 → 1"),
        "{err}"
    );
    let rows = csv_rows(&run.join("train.csv"));
    let header: Vec<&str> = rows[0].split(',').collect();
    let col = header.iter().position(|h| *h == "agent0_lr").unwrap();
    let lr: f64 = rows[5].split(',').nth(col).unwrap().parse().unwrap();
    assert!(
        [0.002, 0.003, 0.0045]
            .iter()
            .any(|x| ((lr - x) / x).abs() < 1e-9),
        "lr {lr} at iteration 5"
    );
    // A key that shapes the checkpoint is refused in one line naming it; nothing is written.
    let before = std::fs::read(run.join("checkpoint.safetensors")).unwrap();
    let n_rows = rows.len();
    edit(&run, "actor_hidden", toml::Value::try_from([8, 8]).unwrap());
    let (code, out, err) = resume(&run, "6");
    assert_ne!(code, 0, "{out}");
    assert!(
        err.contains("train.ppo.actor_hidden") && err.contains("[8,8]"),
        "{err}"
    );
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert_eq!(
        std::fs::read(run.join("checkpoint.safetensors")).unwrap(),
        before
    );
    assert_eq!(csv_rows(&run.join("train.csv")).len(), n_rows);
    // Seed and threads are the command line's; --envs and --network the run's own.
    for (key, v) in [("seed", 4), ("threads", 2)] {
        let c = d.join(format!("{key}.toml"));
        std::fs::write(&c, format!("{TINY}{key} = {v}\n")).unwrap();
        let (code, _, err) = common::train(&c, &d.join(key), &["--iterations", "1"]);
        assert_ne!(code, 0);
        assert!(err.contains(&format!("train.ppo.{key}")), "{err}");
    }
    for flag in [&["--envs", "3"][..], &["--network", "cpu"]] {
        let (code, _, err) = cojump(&[&["train", "--resume", run_s], flag].concat());
        assert_ne!(code, 0);
        assert!(err.contains("cannot be used with"), "{flag:?}: {err}");
    }
    // A run begun with --network over [train.ppo]'s sizes resumes (its config says them).
    let net = d.join("net");
    let (code, _, err) = common::train(&cfg, &net, &["--iterations", "1", "--network", "cpu"]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = resume(&net, "2");
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("train.ppo"), "{err}");
    // A branch: a snapshot folder copied out, edited and resumed gets a log with its header.
    let branch = d.join("branch");
    std::fs::create_dir_all(&branch).unwrap();
    for f in ["config.toml", "checkpoint.safetensors"] {
        std::fs::copy(
            run.join("snapshots").join("iter-000001").join(f),
            branch.join(f),
        )
        .unwrap();
    }
    edit(&branch, "entropy_coef", toml::Value::Float(0.02));
    let (code, _, err) = resume(&branch, "2");
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("entropy_coef: 0 → 0.02"), "{err}");
    let rows = csv_rows(&branch.join("train.csv"));
    assert_eq!(rows.len(), 2, "{rows:?}");
    assert_eq!(rows[0], csv_rows(&run.join("train.csv"))[0]);
    assert!(rows[1].starts_with("2,"), "{}", rows[1]);
}

#[test]
fn a_closed_stderr_does_not_end_a_training_run() {
    // `cojump train … 2>&1 | head` once `head` has gone: the progress lines meet a broken
    // pipe. The run goes on and finishes as it would have (`eprintln!` panicked at its first
    // line, status 101, no checkpoint).
    let d = dir("closed-stderr");
    let cfg = common::tiny_config(&d);
    let run = d.join("run");
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cojump"))
        .args(["train", "--config", cfg.to_str().unwrap()])
        .args(["--out", run.to_str().unwrap(), "--iterations", "2"])
        .args(["--threads", "1", "--seed", "3"])
        .stdout(std::process::Stdio::piped())
        .stderr(writer)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(run.join("checkpoint.safetensors").is_file());
    assert_eq!(
        csv_rows(&run.join("train.csv")).len(),
        3,
        "header and two rows"
    );
    // The run is the one a listened-to run is: the same seed, the same rows.
    let heard = d.join("heard");
    let (code, _, err) = common::train(&cfg, &heard, &["--iterations", "2", "--seed", "3"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("it 2/2"), "{err}");
    let rows = |r: &Path| -> Vec<String> {
        // The first twelve columns: the counts, success, heights, errors and powers (the
        // wall-clock columns differ by run).
        csv_rows(&r.join("train.csv"))
            .iter()
            .map(|l| l.split(',').take(12).collect::<Vec<_>>().join(","))
            .collect()
    };
    assert_eq!(rows(&run), rows(&heard));
    // `eval`'s table (`outln!`, the result on stdout) into a reader that has gone: status 0
    // and nothing on stderr (`println!` panicked there).
    let (out_r, out_w) = std::io::pipe().unwrap();
    drop(out_r);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cojump"))
        .args(["eval", "--checkpoint", run.to_str().unwrap()])
        .args(["--episodes", "2", "--seeds", "1", "--threads", "1"])
        .stdout(out_w)
        .stderr(std::process::Stdio::piped())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn export_averages_snapshots_of_one_run() {
    let d = dir("average");
    let cfg = common::tiny_config(&d);
    let run = d.join("run");
    let (code, _, err) = common::train(
        &cfg,
        &run,
        &["--iterations", "2", "--seed", "5", "--keep-every", "1"],
    );
    assert_eq!(code, 0, "{err}");
    let snap = |it: u64| run.join("snapshots").join(format!("iter-{it:06}"));
    let export = |from: &[&Path], out: &Path| {
        let mut args = vec!["export"];
        for f in from {
            args.extend(["--checkpoint", common::s(f)]);
        }
        args.extend(["--out", common::s(out)]);
        cojump(&args)
    };
    let actors = |dir: &Path| -> Vec<MlpPolicy> {
        ["launcher", "jumper"]
            .iter()
            .map(|r| {
                let b = std::fs::read(dir.join(format!("{r}.cjpol"))).unwrap();
                MlpPolicy::from_bytes(&b).unwrap()
            })
            .collect()
    };
    let (one, two, both) = (d.join("one"), d.join("two"), d.join("both"));
    for (from, out) in [(snap(1), &one), (snap(2), &two)] {
        let (code, _, err) = export(&[&from], out);
        assert_eq!(code, 0, "{err}");
    }
    let (code, _, err) = export(&[&snap(1), &snap(2)], &both);
    assert_eq!(code, 0, "{err}");
    // Each actor is the parameter-wise mean of the snapshots' own exports, unlike either.
    let (a, b, m) = (actors(&one), actors(&two), actors(&both));
    for r in 0..2 {
        let want = MlpPolicy::average(&[a[r].clone(), b[r].clone()]).unwrap();
        assert_eq!(m[r], want, "robot {r}");
        assert!(m[r] != a[r] && m[r] != b[r], "robot {r}");
    }
    // The stage is the last one's; policy.json says what was averaged; it evaluates alone.
    let read = |p: PathBuf| std::fs::read_to_string(p).unwrap();
    assert_eq!(
        read(both.join("task_params.json")),
        read(two.join("task_params.json"))
    );
    let meta: Value = serde_json::from_str(&read(both.join("policy.json"))).unwrap();
    let from: Vec<&str> = meta["averaged_from"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(from, [common::s(&snap(1)), common::s(&snap(2))]);
    let single: Value = serde_json::from_str(&read(two.join("policy.json"))).unwrap();
    assert!(single.get("averaged_from").is_none());
    let v = common::eval_small(&["--policy", common::s(&both)]);
    assert_eq!(v["over_seeds"]["episodes"], 4);

    // A snapshot of another config is refused in one line naming both, and nothing is written.
    let other = d.join("other");
    std::fs::create_dir_all(&other).unwrap();
    std::fs::copy(
        snap(1).join("checkpoint.safetensors"),
        other.join("checkpoint.safetensors"),
    )
    .unwrap();
    let text = read(snap(1).join("config.toml"));
    let mut doc: toml::Table = toml::from_str(&text).unwrap();
    doc["train"]["ppo"]["entropy_coef"] = toml::Value::Float(0.02);
    std::fs::write(other.join("config.toml"), toml::to_string(&doc).unwrap()).unwrap();
    let refused = d.join("refused");
    let (code, out, err) = export(&[&other, &snap(2)], &refused);
    assert_ne!(code, 0, "{out}");
    assert!(
        err.contains("configs differ")
            && err.contains(common::s(&other))
            && err.contains(common::s(&snap(2))),
        "{err}"
    );
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(!refused.exists());
}
