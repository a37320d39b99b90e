//! `cojump replay`, `eval --replay`, `rollout --replay` and `cojump trajectories` without a
//! browser: what the page embeds (geometry, poses, contacts that carry the robots' weight),
//! that it loads nothing, that a checkpoint's replay is its eval episode, the plots, and that
//! bad input writes nothing. The page in a real browser is `tests/replay_browser.rs`.

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;

use cojump::replay::{page, Replay};
use common::{cojump, s};
use serde_json::Value;

fn dir(name: &str) -> PathBuf {
    common::scratch("replay", name)
}

fn read_replay(p: &Path) -> Replay {
    page::extract(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// Files in `d` (names), sorted.
fn listing(d: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn png_size(p: &Path) -> (u32, u32) {
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(p).unwrap()));
    let r = dec.read_info().unwrap();
    (r.info().width, r.info().height)
}

/// A one-iteration run of the tiny config in `d/run`.
fn tiny_run(d: &Path) -> PathBuf {
    let run = d.join("run");
    let (code, _, err) = common::train(
        &common::tiny_config(d),
        &run,
        &["--iterations", "1", "--quiet"],
    );
    assert_eq!(code, 0, "{err}");
    run
}

#[test]
fn the_scripted_jump_page_embeds_the_episode_and_nothing_else() {
    let d = dir("scripted");
    let html = d.join("jump.html");
    let png = d.join("jump.png");
    let v = common::replay_json(&["--policy", "scripted", "--out", s(&html), "--plot", s(&png)]);
    let text = std::fs::read_to_string(&html).unwrap();
    assert_eq!(v["page_bytes"].as_u64().unwrap() as usize, text.len());
    // Self-contained: no URL, no external script, style or image.
    for needle in ["http://", "https://", "src=", "<link", "@import", "url("] {
        assert!(!text.contains(needle), "page references {needle}");
    }
    let r = read_replay(&html);
    let end = v["duration"].as_f64().unwrap();
    assert_eq!(r.frames.len(), v["frames"].as_u64().unwrap() as usize);
    assert!((r.frames.last().unwrap().t - end).abs() < 1e-9);
    // Every policy step, evenly spaced.
    for (k, f) in r.frames.iter().enumerate() {
        assert!(
            (f.t - k as f64 * r.meta.policy_dt).abs() < 1e-6,
            "frame {k}"
        );
    }
    // The default episode runs to its 10 s time-out (or ends in a failure) and stays small.
    if r.meta.end == "time-out" {
        assert!(end > 9.9, "{end}");
        assert!(text.len() < 1_500_000, "{} bytes for {end} s", text.len());
    }
    assert_eq!(r.robots.len(), 2);
    assert_eq!(r.robots[0].model, "aliengo");
    assert_eq!(r.robots[1].model, "go1");
    let nb: Vec<usize> = r.robots.iter().map(|x| x.bodies.len()).collect();
    assert!(nb[0] >= 13 && nb[1] >= 13, "{nb:?}");
    assert!(r.robots[0]
        .bodies
        .iter()
        .flat_map(|b| &b.geoms)
        .any(|g| g.board));
    assert!(!r.robots[1]
        .bodies
        .iter()
        .flat_map(|b| &b.geoms)
        .any(|g| g.board));
    let z_base = |f: &cojump::replay::Frame, robot: usize| f.poses[7 * nb[0] * robot + 2];
    for f in &r.frames {
        assert_eq!(f.poses.len(), 7 * (nb[0] + nb[1]));
        assert_eq!((f.q.len(), f.tau.len()), (24, 24));
        assert_eq!(f.contacts.len() % 7, 0);
        for k in 0..nb[0] + nb[1] {
            let q = &f.poses[7 * k + 3..7 * k + 7];
            let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
            assert!(
                (n - 1.0).abs() < 3e-3,
                "unit quaternions (to their rounding)"
            );
        }
    }
    // Robot J stands on the board, above Robot L's base, then the scripted jump lifts it.
    let f0 = &r.frames[0];
    assert!(z_base(f0, 1) > z_base(f0, 0) + 0.1);
    let takeoff = r.meta.takeoff.expect("the scripted jump takes off");
    assert_eq!(v["takeoff"].as_f64(), Some(takeoff));
    assert!(takeoff > r.meta.settle_steps as f64 * r.meta.policy_dt);
    assert!(r.meta.peak_jumper_height > z_base(f0, 1) + 0.1);
    // Standing still before the jump: the ground carries both robots (the forces on Robot L)
    // and the board Robot J (the forces on Robot J).
    let k = (r.meta.settle_steps as usize).clamp(1, 25);
    let mut up = [0.0; 2];
    for p in r.frames[k].contacts.chunks(7) {
        up[p[0] as usize] += p[6];
    }
    let (wl, wj) = (27.94 * 9.81, 11.31 * 9.81);
    assert!(
        (up[0] - wl - wj).abs() < 0.15 * (wl + wj),
        "frame {k}: {up:?}"
    );
    assert!((up[1] - wj).abs() < 0.15 * wj, "frame {k}: {up:?}");
    // Phases: Robot J in flight between takeoff and touchdown.
    let fly: Vec<&cojump::replay::Frame> = r.frames.iter().filter(|f| f.phase[1] == 1).collect();
    assert!(!fly.is_empty());
    assert!((fly[0].t - takeoff).abs() < 1e-9);
    assert_eq!(png_size(&png), (1200, 1000));

    // The same command gives the same page.
    let again = d.join("again.html");
    let (code, _, err) = cojump(&["replay", "--policy", "scripted", "--out", s(&again)]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(std::fs::read(&again).unwrap(), text.as_bytes());
    // Only what was asked for is left in the folder.
    assert_eq!(listing(&d), ["again.html", "jump.html", "jump.png"]);
}

#[test]
fn a_checkpoints_replay_is_its_eval_episode() {
    let d = dir("eval");
    let run = tiny_run(&d);
    // `eval ARGS… --episodes 3 --threads 1 --replay REPS --json`: the pages it wrote.
    let eval_pages = |args: &[&str], reps: &Path| {
        let mut all = vec!["eval", "--episodes", "3", "--threads", "1", "--json"];
        all.extend_from_slice(args);
        all.extend_from_slice(&["--replay", s(reps)]);
        let (code, _, err) = cojump(&all);
        assert_eq!(code, 0, "{err}");
        listing(reps)
    };
    // `replay --checkpoint RUN --seed SEED --episode EP --episodes 3 EXTRA… --out OUT`: its
    // episode.
    let replay_of = |seed: &str, ep: &str, out: &Path, extra: &[&str]| {
        let mut all = vec![
            "replay",
            "--checkpoint",
            s(&run),
            "--seed",
            seed,
            "--episode",
            ep,
        ];
        all.extend_from_slice(&["--episodes", "3", "--out", s(out)]);
        all.extend_from_slice(extra);
        let (code, _, err) = cojump(&all);
        assert_eq!(code, 0, "{err}");
        read_replay(out)
    };
    let reps = d.join("replays");
    let files = eval_pages(&["--checkpoint", s(&run), "--seeds", "2"], &reps);
    assert!(!files.is_empty() && files.len() <= 4, "{files:?}");
    // Each seed's first failure (or success) is its lowest-index one of that kind.
    for seed in 0..2 {
        let mine: Vec<&String> = files
            .iter()
            .filter(|f| f.starts_with(&format!("seed{seed}-")))
            .collect();
        assert!(!mine.is_empty(), "seed {seed}: {files:?}");
        if mine.len() == 1 {
            assert!(
                mine[0].starts_with(&format!("seed{seed}-episode0-")),
                "{mine:?}"
            );
        }
    }
    for f in &files {
        let parts: Vec<&str> = f.trim_end_matches(".html").split('-').collect();
        let (seed, ep) = (&parts[0][4..], &parts[1][7..]);
        let logged = read_replay(&reps.join(f));
        assert_eq!(logged.meta.success, parts[2] == "success");
        let again = replay_of(seed, ep, &d.join(format!("r-{f}")), &[]);
        assert_eq!(again.frames, logged.frames, "{f}");
        assert_eq!(again.scene, logged.scene, "{f}");
        assert_eq!(again.meta.end, logged.meta.end, "{f}");
    }

    // An exported policy replays the same episode too.
    let exp = d.join("export");
    let (code, _, err) = cojump(&["export", "--checkpoint", s(&run), "--out", s(&exp)]);
    assert_eq!(code, 0, "{err}");
    let (a, b) = (d.join("a.html"), d.join("b.html"));
    let (code, _, err) = cojump(&["replay", "--checkpoint", s(&run), "--out", s(&a)]);
    assert_eq!(code, 0, "{err}");
    let cfg = d.join("tiny.toml");
    let (code, _, err) = cojump(&[
        "replay",
        "--policy",
        s(&exp),
        "--config",
        s(&cfg),
        "--out",
        s(&b),
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(read_replay(&a).frames, read_replay(&b).frames);
    // Without --config an export replays under its own config.toml, as `eval --policy`.
    let c = d.join("c.html");
    let (code, _, err) = cojump(&["replay", "--policy", s(&exp), "--out", s(&c)]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(read_replay(&a).frames, read_replay(&c).frames);

    // Seeds from --first-seed and --stage current: eval's pages are still replay's episodes.
    let reps2 = d.join("replays-seed3");
    let current = ["--stage", "current"];
    let files = eval_pages(
        &[
            &["--policy", s(&exp), "--seeds", "1", "--first-seed", "3"],
            &current[..],
        ]
        .concat(),
        &reps2,
    );
    assert!(!files.is_empty() && files.len() <= 2, "{files:?}");
    for f in &files {
        assert!(f.starts_with("seed3-episode"), "{f}");
        let ep = f.split('-').nth(1).unwrap().trim_start_matches("episode");
        let again = replay_of("3", ep, &d.join(format!("r3-{f}")), &current);
        let logged = read_replay(&reps2.join(f));
        assert_eq!(again.frames, logged.frames, "{f}");
        assert_eq!(again.scene, logged.scene, "{f}");
    }

    // Bad input: one line, no page, nothing half-written.
    let bad = d.join("bad");
    std::fs::create_dir_all(&bad).unwrap();
    let page = bad.join("p.html");
    let fails = |args: &[&str], needle: &str| {
        let mut all = vec!["replay"];
        all.extend_from_slice(args);
        all.extend_from_slice(&["--out", s(&page)]);
        let (code, out, err) = cojump(&all);
        assert_eq!(code, 2, "{args:?}: {out}{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(
            listing(&bad).is_empty(),
            "{args:?} left {:?}",
            listing(&bad)
        );
    };
    fails(&["--checkpoint", s(&d.join("nope"))], "not a run directory");
    fails(
        &["--checkpoint", s(&run), "--episode", "40"],
        "--episode 40 is out of range",
    );
    fails(
        &["--policy", "scripted", "--at", "30"],
        "past the episode's end",
    );
    fails(&["--policy", "wobbly"], "neither zero, random, scripted");
    fails(
        &["--policy", "scripted", "--stage", "current"],
        "records no curriculum state",
    );
    fails(&["--policy", "zero", "--stage", "later"], "--stage must be");
    let jpg = bad.join("x.jpg");
    fails(&["--policy", "zero", "--plot", s(&jpg)], "must end in .png");
    fails(
        &["--checkpoint", s(&run), "--config", "flip"],
        "--config is for --policy",
    );
    // A corrupt checkpoint.
    let broken = d.join("broken");
    std::fs::create_dir_all(&broken).unwrap();
    std::fs::copy(run.join("config.toml"), broken.join("config.toml")).unwrap();
    std::fs::write(
        broken.join("checkpoint.safetensors"),
        b"\x08\0\0\0\0\0\0\0{}",
    )
    .unwrap();
    fails(&["--checkpoint", s(&broken)], "checkpoint.safetensors");
    // An export of another robot pair, a corrupt policy file.
    let meta = std::fs::read_to_string(exp.join("policy.json")).unwrap();
    std::fs::write(exp.join("policy.json"), meta.replace("\"go1\"", "\"go2\"")).unwrap();
    fails(
        &["--policy", s(&exp), "--config", s(&cfg)],
        "jumper model \"go2\"",
    );
    std::fs::write(exp.join("policy.json"), &meta).unwrap();
    let bytes = std::fs::read(exp.join("jumper.cjpol")).unwrap();
    std::fs::write(exp.join("jumper.cjpol"), &bytes[..bytes.len() / 2]).unwrap();
    fails(&["--policy", s(&exp), "--config", s(&cfg)], "jumper.cjpol");
}

#[test]
fn rollout_replays_are_its_episodes() {
    let d = dir("rollout");
    let reps = d.join("replays");
    let (code, out, err) = cojump(&[
        "rollout",
        "--policy",
        "random",
        "--episodes",
        "3",
        "--envs",
        "2",
        "--seed",
        "5",
        "--replay",
        s(&reps),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let eps = v["per_episode"].as_array().unwrap();
    let files = listing(&reps);
    assert!(!files.is_empty(), "{err}");
    for f in &files {
        let k: usize = f.split('-').nth(1).unwrap()[7..].parse().unwrap();
        let r = read_replay(&reps.join(f));
        assert_eq!(
            r.frames.len() as u64,
            eps[k]["steps"].as_u64().unwrap() + 1,
            "{f}"
        );
        assert_eq!(r.meta.success, eps[k]["success"].as_bool().unwrap());
        let peak = eps[k]["peak_jumper_height"].as_f64().unwrap();
        assert!((r.meta.peak_jumper_height - peak).abs() < 1e-9, "{f}");
    }
}

#[test]
fn trajectories_pin_each_target_and_plot_them() {
    let d = dir("traj");
    let png = d.join("t.png");
    let v = common::cojump_json(&[
        "trajectories",
        "--policy",
        "scripted",
        "--yaw",
        "0,45,90",
        "--height",
        "0.8,1.0",
        "--out",
        s(&png),
    ]);
    let rows = v["targets"].as_array().unwrap();
    assert_eq!(rows.len(), 6);
    for r in rows {
        let (want, got) = (
            r["yaw_deg"].as_f64().unwrap(),
            r["platform_yaw_deg"].as_f64().unwrap(),
        );
        assert!((want - got).abs() < 1e-6, "{r}");
        let (h, got) = (
            r["height"].as_f64().unwrap(),
            r["platform_height"].as_f64().unwrap(),
        );
        assert!((h - got).abs() < 1e-9, "{r}");
    }
    assert_eq!(png_size(&png), (1500, 760));
}

#[test]
fn a_missing_browser_or_encoder_is_named_before_anything_runs() {
    let d = dir("programs");
    let bin = d.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    let out = d.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let run = |path: &Path, args: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_cojump"))
            .args(["replay", "--policy", "zero"])
            .args(args)
            .env("PATH", path)
            .env_remove("COJUMP_CHROMIUM")
            .output()
            .unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let video = out.join("v.mp4");
    let page = out.join("p.html");
    let (code, err) = run(&bin, &["--video", s(&video), "--out", s(&page)]);
    assert_eq!(code, Some(2));
    assert!(err.contains("chromium not found"), "{err}");
    let (code, err) = run(&bin, &["--screenshot", s(&out.join("s.png"))]);
    assert_eq!(code, Some(2));
    assert!(err.contains("chromium not found"), "{err}");
    // With a browser but no ffmpeg, the video names ffmpeg.
    std::fs::write(bin.join("chromium"), "#!/bin/sh\nexit 1\n").unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(bin.join("chromium"), std::fs::Permissions::from_mode(0o755))
            .unwrap();
    }
    let (code, err) = run(&bin, &["--video", s(&video), "--out", s(&page)]);
    assert_eq!(code, Some(2));
    assert!(err.contains("ffmpeg not found"), "{err}");
    assert!(listing(&out).is_empty(), "{:?}", listing(&out));
}
