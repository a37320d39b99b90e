//! The `cojump` binary: output shape, agreement with the library, one-line errors.

use cojump::core::aba::aba;
use cojump::core::{Data, Model};
use serde_json::Value;

fn root() -> String {
    env!("CARGO_MANIFEST_DIR").to_string()
}

fn cojump(args: &[&str]) -> (i32, String, String) {
    cojump_testkit::cli::run(env!("CARGO_BIN_EXE_cojump"), root(), args)
}

fn tmp(name: &str, contents: &str) -> String {
    let dir = std::env::temp_dir().join(format!("cojump-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, contents).unwrap();
    p.display().to_string()
}

#[test]
fn describes_the_model() {
    let (code, out, err) = cojump(&["dynamics", "--urdf", "robots/go1.urdf"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let m = &v["model"];
    assert_eq!(m["name"], "go1");
    assert_eq!(m["nq"], 19);
    assert_eq!(m["nv"], 18);
    assert_eq!(m["joints"].as_array().unwrap().len(), 12);
    assert_eq!(m["joints"][0], "FL_hip_joint");
    assert_eq!(m["bodies"][0], "trunk");
    let mass = m["mass"].as_f64().unwrap();
    assert!(
        (mass
            - Model::from_urdf_file(format!("{}/robots/go1.urdf", root()))
                .unwrap()
                .mass())
        .abs()
            < 1e-12
    );
    assert!(v.get("results").is_none());
}

#[test]
fn evaluates_states_like_the_library() {
    let model = Model::from_urdf_file(format!("{}/robots/aliengo.urdf", root())).unwrap();
    let mut q = model.neutral();
    q[2] = 0.5;
    q[3..7].copy_from_slice(&[0.1, -0.2, 0.05, (1.0f64 - 0.01 - 0.04 - 0.0025).sqrt()]);
    for (k, x) in q.iter_mut().enumerate().skip(7) {
        *x = 0.1 * (k as f64).sin() - 1.0 * ((k - 7) % 3 == 2) as i32 as f64;
    }
    let v: Vec<f64> = (0..model.nv).map(|k| 0.3 * (k as f64).cos()).collect();
    let tau: Vec<f64> = (0..model.nv)
        .map(|k| 2.0 * (k as f64 * 0.7).sin())
        .collect();
    let states = serde_json::json!({"states": [{"q": q, "v": v, "tau": tau}, {"q": model.neutral(), "v": vec![0.0; 18], "tau": vec![0.0; 18]}]});
    let path = tmp("states.json", &states.to_string());
    let (code, out, err) = cojump(&[
        "dynamics",
        "--urdf",
        "robots/aliengo.urdf",
        "--states",
        &path,
    ]);
    assert_eq!(code, 0, "{err}");
    let doc: Value = serde_json::from_str(&out).unwrap();
    let results = doc["results"].as_array().unwrap();
    assert_eq!(results.len(), 2);
    let mut data = Data::new(&model);
    let want = aba(&model, &mut data, &q, &v, &tau, None).unwrap();
    for k in 0..model.nv {
        let got = results[0]["qdd"][k].as_f64().unwrap();
        assert!(
            (got - want[k]).abs() <= 1e-12 * want[k].abs().max(1.0),
            "qdd[{k}]"
        );
    }
    let mm = results[0]["mass_matrix"].as_array().unwrap();
    assert_eq!(mm.len(), 18);
    assert_eq!(mm[0].as_array().unwrap().len(), 18);
    // At rest in the neutral pose the bias is pure gravity: the base's vertical force equals
    // the weight (expressed in the base frame, identity orientation).
    let bias_z = results[1]["bias"][2].as_f64().unwrap();
    assert!((bias_z - model.mass() * 9.81).abs() < 1e-9, "{bias_z}");
    assert_eq!(results[1]["com"].as_array().unwrap().len(), 3);
}

const CORPUS: &str = "robots/corpus/example-robot-data/robots";

#[test]
fn real_files_load_with_warnings_on_stderr_and_strict_refuses_them() {
    let anymal = format!("{CORPUS}/anymal_c_simple_description/urdf/anymal.urdf");
    let (code, out, err) = cojump(&["dynamics", "--urdf", &anymal]);
    assert_eq!(code, 0, "{err}");
    // stdout is the JSON document alone; every warning is a stderr line naming the file.
    let v: Value = serde_json::from_str(&out).unwrap();
    let warnings = v["model"]["warnings"].as_array().unwrap();
    assert_eq!(err.lines().count(), warnings.len());
    assert!(err
        .lines()
        .all(|l| l.starts_with(&format!("warning: {anymal}: "))));
    assert!(
        err.contains(
            "link \"depth_camera_front_camera\": inertia violates the triangle inequality"
        ),
        "{err}"
    );
    assert!(err.contains("used as given"), "{err}");

    let (code, out, err) = cojump(&["dynamics", "--strict", "--urdf", &anymal]);
    assert_eq!(code, 2);
    assert!(out.is_empty());
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.starts_with("error: link \"") && err.contains("(strict loading)"),
        "{err}"
    );

    let (code, _, err) = cojump(&["dynamics", "--balance-inertia", "--urdf", &anymal]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("balanced") && !err.contains("used as given"),
        "{err}"
    );
}

#[test]
fn a_fixed_base_arm_evaluates_like_the_library() {
    // Not a quadruped: a `world` root link makes a fixed base, q = v = the 6 joints.
    let ur5 = format!("{CORPUS}/ur_description/urdf/ur5_robot.urdf");
    let model = Model::from_urdf_file(format!("{}/{ur5}", root())).unwrap();
    assert_eq!((model.nq, model.nv), (6, 6));
    let q: Vec<f64> = (0..6).map(|k| 0.3 * k as f64 - 0.7).collect();
    let v: Vec<f64> = (0..6).map(|k| (k as f64).cos()).collect();
    let tau = vec![1.0; 6];
    let states = serde_json::json!({"states": [{"q": q, "v": v, "tau": tau}]});
    let path = tmp("ur5-states.json", &states.to_string());
    let (code, out, err) = cojump(&["dynamics", "--urdf", &ur5, "--states", &path]);
    assert_eq!(code, 0, "{err}");
    let doc: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(doc["model"]["base"], "fixed");
    let mut data = Data::new(&model);
    let want = aba(&model, &mut data, &q, &v, &tau, None).unwrap().clone();
    for k in 0..6 {
        let got = doc["results"][0]["qdd"][k].as_f64().unwrap();
        assert!(
            (got - want[k]).abs() <= 1e-12 * want[k].abs().max(1.0),
            "qdd[{k}]"
        );
    }
}

fn assert_one_line_error(args: &[&str], needle: &str) {
    let (code, out, err) = cojump(args);
    assert_ne!(code, 0, "should fail: {args:?}");
    assert!(out.is_empty(), "nothing on stdout: {out}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "one line: {err}");
    assert!(lines[0].contains(needle), "expected '{needle}' in: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn bad_inputs_fail_with_one_line() {
    assert_one_line_error(
        &["dynamics", "--urdf", "robots/missing.urdf"],
        "robots/missing.urdf",
    );
    let malformed = tmp("bad.urdf", "<robot name=\"x\"><link name=\"a\">");
    assert_one_line_error(&["dynamics", "--urdf", &malformed], "malformed URDF");
    let negative = tmp(
        "neg.urdf",
        r#"<robot name="x"><link name="a"><inertial><mass value="-2"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link></robot>"#,
    );
    assert_one_line_error(&["dynamics", "--urdf", &negative], "link \"a\": mass");
    let short = tmp(
        "short.json",
        r#"{"states": [{"q": [0, 0, 0, 0, 0, 0, 1], "v": [], "tau": []}]}"#,
    );
    assert_one_line_error(
        &["dynamics", "--urdf", "robots/go1.urdf", "--states", &short],
        "states[0].q: expected length 19, got 7",
    );
    let zeros = |n: usize| vec!["0"; n].join(",");
    // A base quaternion entry q[6] and a first torque: an overflowing torque is not JSON's
    // number, a quaternion of norm 2 is not a rotation.
    for (name, quat_w, tau0, needle) in [
        ("nan.json", "1", "1e999", "malformed states file"),
        ("quat.json", "2", "0", "states[0].q[3..7]: base quaternion"),
    ] {
        let states = tmp(
            name,
            &format!(
                r#"{{"states": [{{"q": [0,0,0,0,0,0,{quat_w},{}], "v": [{}], "tau": [{tau0},{}]}}]}}"#,
                zeros(12),
                zeros(18),
                zeros(17)
            ),
        );
        assert_one_line_error(
            &["dynamics", "--urdf", "robots/go1.urdf", "--states", &states],
            needle,
        );
    }
    let unknown = tmp("unknown.json", r#"{"states": [], "extra": 1}"#);
    assert_one_line_error(
        &[
            "dynamics",
            "--urdf",
            "robots/go1.urdf",
            "--states",
            &unknown,
        ],
        "unknown field",
    );
}

#[test]
fn sim_writes_a_trajectory_of_the_example_scene() {
    let out = std::env::temp_dir().join(format!("cojump-traj-{}.json", std::process::id()));
    let out_s = out.display().to_string();
    let (code, _, err) = cojump(&[
        "sim",
        "--scene",
        "configs/scene-stack.toml",
        "--seconds",
        "0.5",
        "--out",
        &out_s,
    ]);
    assert_eq!(code, 0, "{err}");
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(doc["backend"], "native");
    let times = doc["time"].as_array().unwrap();
    assert_eq!(times.len(), 26, "0.5 s at 50 Hz plus the start");
    let robots = doc["robots"].as_array().unwrap();
    assert_eq!(robots.len(), 2);
    let jumper = &robots[1];
    assert_eq!(jumper["name"], "jumper");
    let last = jumper["samples"].as_array().unwrap().last().unwrap();
    assert_eq!(last["joints"].as_array().unwrap().len(), 12);
    // The jumper stands on the board: its feet carry (about) its weight after 0.5 s.
    let fz: f64 = (0..4)
        .map(|k| last["contact"]["feet"][k][2].as_f64().unwrap())
        .sum();
    assert!(fz > 50.0, "jumper feet carry {fz} N");
    assert!(
        !std::fs::read_dir(out.parent().unwrap()).unwrap().any(|e| {
            e.unwrap()
                .file_name()
                .to_string_lossy()
                .starts_with(".cojump-traj")
        }),
        "no temporary file left behind"
    );
}

#[test]
fn bad_scenes_fail_with_one_line() {
    let out = std::env::temp_dir()
        .join("cojump-never-written.json")
        .display()
        .to_string();
    for (name, scene, needle) in [
        (
            "unknown.toml",
            "[[robot]]\nname = \"a\"\nurdf = \"go1\"\nwheels = 4\n",
            "unknown field `wheels`",
        ),
        (
            "missing.toml",
            "[[robot]]\nname = \"a\"\nurdf = \"nope.urdf\"\n",
            "nope.urdf",
        ),
        (
            "stand.toml",
            "[[robot]]\nname = \"a\"\nurdf = \"go1\"\nstand_on = \"b\"\n",
            "stand_on: no earlier robot \"b\"",
        ),
        (
            "dt.toml",
            "dt = -1.0\n[[robot]]\nname = \"a\"\nurdf = \"go1\"\n",
            "dt: must be in",
        ),
    ] {
        let scene = tmp(name, scene);
        assert_one_line_error(&["sim", "--scene", &scene, "--out", &out], needle);
    }
    assert!(!std::path::Path::new(&out).exists());
    assert_one_line_error(&["bench", "--backend", "warp"], "--backend warp");
}

#[test]
fn bench_reports_every_standard_scene() {
    let (code, out, err) = cojump(&["bench", "--json", "--substeps", "20", "--repetitions", "1"]);
    assert_eq!(code, 0, "{err}");
    let doc: Value = serde_json::from_str(&out).unwrap();
    let scenes = doc["scenes"].as_array().unwrap();
    assert_eq!(scenes.len(), 4);
    for s in scenes {
        assert!(s["us_per_substep"].as_f64().unwrap() > 0.0);
        assert!(s["contacts_max"].as_u64().unwrap() >= 4, "{s}");
    }
}

#[test]
fn task_describes_sizes_layouts_terms_curricula_and_randomization() {
    let (code, out, err) = cojump(&["task", "--config", "js01-go2-finetune"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["observation"]["dim"], 52);
    assert_eq!(v["state"]["dim"], 107);
    assert_eq!(v["action"]["dim"], 12);
    assert_eq!(v["action"]["joint_order"][0], "FL_hip");
    assert_eq!(v["action"]["joint_order"][11], "RR_calf");
    // The layouts tile their vectors exactly, in order.
    for (key, dim) in [("observation", 52), ("state", 107)] {
        let mut at = 0;
        for block in v[key]["layout"].as_array().unwrap() {
            assert_eq!(block["start"], at, "{key} {block}");
            at = block["end"].as_u64().unwrap();
        }
        assert_eq!(at, dim, "{key}");
    }
    let cfg = cojump::config::TaskConfig::preset("js01-go2-finetune").unwrap();
    let terms = v["rewards"]["terms"].as_array().unwrap();
    assert_eq!(terms.len(), cojump::core::task::reward::N_TERMS);
    let wl = cfg.env.reward.launcher.to_array();
    let wj = cfg.env.reward.jumper.to_array();
    for (i, t) in terms.iter().enumerate() {
        assert_eq!(t["launcher"].as_f64().unwrap(), wl[i], "{t}");
        assert_eq!(t["jumper"].as_f64().unwrap(), wj[i], "{t}");
    }
    // The reading of the ambiguous terms is listed with the weights.
    let opt = &v["rewards"]["options"];
    assert_eq!(opt["squat_reference"], "settled");
    assert_eq!(
        opt["vel_xy_band"].as_f64(),
        Some(cfg.env.reward.options.vel_xy_band)
    );
    assert_eq!(
        opt["pitch_deadband"].as_f64(),
        Some(cfg.env.reward.options.pitch_deadband)
    );
    assert_eq!(v["robots"]["launcher"], "js01");
    assert_eq!(v["action"]["launcher"]["kp"], 200.0);
    assert_eq!(v["curriculum"]["final_params"]["target_height_max"], 1.6);
    let names: Vec<&str> = v["curriculum"]["curricula"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        ["gravity", "target", "initialization", "delay", "flip"]
    );
    assert_eq!(
        v["randomization"]["communication_delay"]["max"].as_f64(),
        Some(0.005)
    );

    let (code, _, err) = cojump(&["task", "--config", "no-such-preset"]);
    assert_eq!(code, 2);
    assert!(err.starts_with("error: no config file or preset"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
}

#[test]
fn rollout_is_the_same_at_any_thread_count_and_reports_every_term() {
    let run = |threads: &str, policy: &str| -> Value {
        let (code, out, err) = cojump(&[
            "rollout",
            "--episodes",
            "3",
            "--envs",
            "3",
            "--seed",
            "4",
            "--threads",
            threads,
            "--policy",
            policy,
            "--json",
        ]);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str(&out).unwrap()
    };
    let one = run("1", "random");
    let two = run("2", "random");
    assert_eq!(one, two, "thread count changed the result");
    assert_eq!(one["episodes"], 3);
    assert_eq!(one["per_episode"].as_array().unwrap().len(), 3);
    let terms = one["reward_terms_mean_episode_sum"].as_object().unwrap();
    assert_eq!(terms.len(), cojump::core::task::reward::N_TERMS);
    // Random actions are penalised by the action-rate term of both robots.
    for robot in ["launcher", "jumper"] {
        assert!(
            terms["action_rate"][robot].as_f64().unwrap() < 0.0,
            "{robot}"
        );
    }
    // The scripted jump lifts Robot J far above where zero actions leave it.
    let peak = |v: &Value| v["metrics"]["peak_jumper_height"]["mean"].as_f64().unwrap();
    let scripted = run("2", "scripted");
    let zero = run("2", "zero");
    assert!(
        peak(&scripted) > peak(&zero) + 0.3,
        "scripted {} vs zero {}",
        peak(&scripted),
        peak(&zero)
    );
    let (code, _, err) = cojump(&["rollout", "--policy", "clever"]);
    assert_eq!(code, 2);
    assert!(err.contains("--policy"), "{err}");
}

/// Runs the binary with `stdout` as its standard output: its status and stderr.
fn cojump_to(args: &[&str], stdout: std::process::Stdio) -> (Option<i32>, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cojump"))
        .args(args)
        .current_dir(root())
        .stdout(stdout)
        .stderr(std::process::Stdio::piped())
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

#[test]
fn a_reader_gone_ends_the_command_quietly_and_a_failed_write_in_one_line() {
    // The pipe's reader is closed before the command starts, so its first write meets a
    // broken pipe (`cojump task --toml | head -0`): status 0, nothing on stderr — no panic.
    for args in [
        &["task", "--toml"][..],
        &["dynamics", "--urdf", "robots/go1.urdf"],
    ] {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let (code, err) = cojump_to(args, writer.into());
        assert_eq!(code, Some(0), "{args:?}: {err}");
        assert!(err.is_empty(), "{args:?}: {err}");
    }
    // Any other write error is a one-line error with status 2.
    #[cfg(target_os = "linux")]
    {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let (code, err) = cojump_to(&["task", "--toml"], full.into());
        assert_eq!(code, Some(2), "{err}");
        assert!(err.starts_with("error: stdout:"), "{err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
}
