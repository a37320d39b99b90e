//! Independent reference: FK, frame velocities, Jacobians, J̇v, RNEA, CRBA, ABA, centre of
//! mass, energies and momentum of every robot file agree with Pinocchio (PyPI `pin`, run by
//! `tests/reference/pinocchio_ref.py`) to 1e-8 relative on 100 random states each.
//!
//! The Python interpreter is `$COJUMP_REF_PYTHON`, else `.venv-ref/bin/python` (made by
//! `scripts/setup-reference.sh`). Without it the test is skipped with a notice — unless
//! `COJUMP_REQUIRE_REFERENCE=1` (set by `.ci/run`), where a missing reference fails.

use std::path::PathBuf;
use std::process::Command;

use cojump::core::aba::aba;
use cojump::core::crba::crba;
use cojump::core::energy::{center_of_mass, kinetic_energy, potential_energy, spatial_momentum};
use cojump::core::jacobian::{frame_acceleration_bias, frame_jacobian_dense, frame_velocity};
use cojump::core::kinematics::{forward_kinematics_velocity, update_frames};
use cojump::core::model::{FrameKind, JointKind};
use cojump::core::rnea::{nonlinear_effects, rnea};
use cojump::core::{Data, Model};
use cojump_testkit::cli;
use cojump_testkit::rng::Rng;
use serde_json::{json, Value};

const STATES: usize = 100;
const TOL: f64 = 1e-8;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn python() -> Option<PathBuf> {
    cli::python_with(
        "COJUMP_REF_PYTHON",
        root().join(".venv-ref/bin/python"),
        "pinocchio",
        "COJUMP_REQUIRE_REFERENCE",
        "scripts/setup-reference.sh",
    )
}

struct State {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau: Vec<f64>,
}

fn random_state(model: &Model, rng: &mut Rng) -> State {
    let mut q = model.neutral();
    if model.is_floating() {
        rng.base_pose(&mut q);
    }
    for j in model.joints.iter().skip(model.first_joint_index()) {
        let (lo, hi) = match j.kind {
            JointKind::Revolute | JointKind::Prismatic
                if j.limits.lower.is_finite() && j.limits.upper.is_finite() =>
            {
                (j.limits.lower, j.limits.upper)
            }
            _ => (-3.0, 3.0),
        };
        q[j.idx_q] = lo + (hi - lo) * rng.uniform();
    }
    let v = (0..model.nv).map(|_| 3.0 * rng.sym()).collect();
    let a = (0..model.nv).map(|_| 10.0 * rng.sym()).collect();
    let tau = (0..model.nv).map(|_| 20.0 * rng.sym()).collect();
    State { q, v, a, tau }
}

/// Runs the reference script on `states` of `model` (loaded from `urdf`); its JSON output.
fn reference(
    py: &PathBuf,
    robot: &str,
    urdf: &std::path::Path,
    model: &Model,
    states: &[State],
    frames: &[&str],
) -> Value {
    let nb = model.first_joint_index();
    let input = json!({
        "urdf": urdf,
        "root": if model.is_floating() { "free-flyer" } else { "fixed" },
        "gravity": [0.0, 0.0, -9.81],
        "joint_order": model.actuated_joint_names(),
        "armature": model.joints[nb..].iter().map(|j| j.armature).collect::<Vec<_>>(),
        "frames": frames,
        "states": states.iter().map(|s| json!({"q": s.q, "v": s.v, "a": s.a, "tau": s.tau})).collect::<Vec<_>>(),
    });
    let dir = std::env::temp_dir().join(format!(
        "cojump-pin-{}-{}",
        std::process::id(),
        robot.replace('/', "_")
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let (inp, outp) = (dir.join("in.json"), dir.join("out.json"));
    std::fs::write(&inp, input.to_string()).unwrap();
    let run = Command::new(py)
        .arg(root().join("tests/reference/pinocchio_ref.py"))
        .arg(&inp)
        .arg(&outp)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        run.status.success(),
        "{robot}: reference script failed: {stderr}"
    );
    assert!(
        !stderr.contains("WARNING"),
        "{robot}: reference self-check: {stderr}"
    );
    let out: Value = serde_json::from_str(&std::fs::read_to_string(&outp).unwrap()).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(out["nv"], model.nv, "{robot}: nv");
    assert!(
        (out["mass"].as_f64().unwrap() - model.mass()).abs() < 1e-10 * model.mass().max(1.0),
        "{robot}: total mass {} vs Pinocchio's {}",
        model.mass(),
        out["mass"]
    );
    out
}

fn floats(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(a) => a.iter().flat_map(floats).collect(),
        Value::Number(n) => vec![n.as_f64().unwrap()],
        other => panic!("not a number: {other}"),
    }
}

fn rel_err(ours: &[f64], theirs: &[f64]) -> f64 {
    rel_err_floor(ours, theirs, 1.0)
}

/// Largest absolute difference over the reference's largest magnitude, or over `floor` if
/// that is larger.
fn rel_err_floor(ours: &[f64], theirs: &[f64], floor: f64) -> f64 {
    assert_eq!(ours.len(), theirs.len());
    let num = ours
        .iter()
        .zip(theirs)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    num / theirs.iter().map(|x| x.abs()).fold(floor, f64::max)
}

fn compare_robot(py: &PathBuf, robot: &str) {
    let urdf = root().join(format!("robots/{robot}.urdf"));
    let mut model = Model::from_urdf_file(&urdf).unwrap();
    for j in 2..model.njoints() {
        model.set_armature(j, 0.001 * j as f64).unwrap();
    }
    let seed = 0x5eed_0000 + robot.len() as u64;
    let mut rng = Rng(seed);
    let states: Vec<State> = (0..STATES)
        .map(|_| random_state(&model, &mut rng))
        .collect();
    let frames: Vec<&str> = model
        .frames
        .iter()
        .filter(|f| f.kind == FrameKind::Link)
        .map(|f| f.name.as_str())
        .collect();
    let out = reference(py, robot, &urdf, &model, &states, &frames);

    let mut data = Data::new(&model);
    let mut failures = Vec::new();
    let mut worst = 0.0f64;
    for (i, (s, r)) in states
        .iter()
        .zip(out["states"].as_array().unwrap())
        .enumerate()
    {
        let mut check = |what: String, ours: Vec<f64>, theirs: Vec<f64>| {
            let e = rel_err(&ours, &theirs);
            worst = worst.max(e);
            if e.is_nan() || e > TOL {
                failures.push(format!(
                    "robot {robot}, state {i} (seed {seed:#x}, q = {:?}): {what} rel err {e:.2e}",
                    s.q
                ));
            }
        };
        forward_kinematics_velocity(&model, &mut data, &s.q, &s.v).unwrap();
        update_frames(&model, &mut data);
        for name in &frames {
            let f = model.frame_id(name).unwrap();
            let rf = &r["frames"][*name];
            let x = &data.x_world_frame[f];
            let rot: Vec<f64> = (0..3)
                .flat_map(|row| (0..3).map(move |c| (row, c)))
                .map(|(row, c)| x.rotation[(row, c)])
                .collect();
            check(format!("FK rotation of {name}"), rot, floats(&rf["R"]));
            check(
                format!("FK position of {name}"),
                x.translation.as_slice().to_vec(),
                floats(&rf["p"]),
            );
            check(
                format!("velocity of {name}"),
                frame_velocity(&model, &data, f)
                    .to_vector()
                    .as_slice()
                    .to_vec(),
                floats(&rf["v"]),
            );
            let jac = frame_jacobian_dense(&model, &data, f);
            let rows: Vec<f64> = (0..6)
                .flat_map(|row| (0..model.nv).map(move |c| (row, c)))
                .map(|(row, c)| jac[(row, c)])
                .collect();
            check(format!("Jacobian of {name}"), rows, floats(&rf["J"]));
            let ab = frame_acceleration_bias(&model, &data, f);
            check(
                format!("J̇v of {name}"),
                ab.as_slice().to_vec(),
                floats(&rf["a_bias"])[..3].to_vec(),
            );
        }
        let tau = rnea(&model, &mut data, &s.q, &s.v, &s.a, None)
            .unwrap()
            .as_slice()
            .to_vec();
        check("RNEA".into(), tau, floats(&r["rnea"]));
        let nle = nonlinear_effects(&model, &mut data, &s.q, &s.v)
            .unwrap()
            .as_slice()
            .to_vec();
        check("nonlinear effects".into(), nle, floats(&r["nle"]));
        let m = crba(&model, &mut data, &s.q).unwrap();
        let rows: Vec<f64> = (0..model.nv)
            .flat_map(|row| (0..model.nv).map(move |c| (row, c)))
            .map(|(row, c)| m[(row, c)])
            .collect();
        check("CRBA mass matrix".into(), rows, floats(&r["crba"]));
        let qdd = aba(&model, &mut data, &s.q, &s.v, &s.tau, None)
            .unwrap()
            .as_slice()
            .to_vec();
        check("ABA".into(), qdd, floats(&r["aba"]));
        let com = center_of_mass(&model, &mut data, &s.q).unwrap();
        check(
            "centre of mass".into(),
            com.as_slice().to_vec(),
            floats(&r["com"]),
        );
        let ke = kinetic_energy(&model, &mut data, &s.q, &s.v).unwrap();
        check("kinetic energy".into(), vec![ke], floats(&r["kinetic"]));
        let pe = potential_energy(&model, &mut data, &s.q).unwrap();
        check("potential energy".into(), vec![pe], floats(&r["potential"]));
        let h = spatial_momentum(&model, &mut data, &s.q, &s.v).unwrap();
        check(
            "spatial momentum".into(),
            h.to_vector().as_slice().to_vec(),
            floats(&r["momentum"]),
        );
    }
    eprintln!(
        "{robot}: {STATES} states, {} link frames, worst rel err {worst:.2e} (Pinocchio {})",
        frames.len(),
        out["pinocchio_version"]
    );
    assert!(
        failures.is_empty(),
        "{} mismatches, first: {}",
        failures.len(),
        failures[..failures.len().min(5)].join("\n")
    );
}

#[test]
fn agrees_with_pinocchio_on_every_robot_file() {
    let Some(py) = python() else { return };
    for robot in ["go1", "go2", "aliengo", "js01"] {
        compare_robot(&py, robot);
    }
}

/// A real robot file of `robots/corpus/` (see its README), what it exercises and the warnings
/// it must load with (substrings, each naming the link or joint).
struct CorpusRobot {
    path: &'static str,
    fixed_base: bool,
    warnings: &'static [&'static str],
}

const CORPUS_DIR: &str = "robots/corpus/example-robot-data/robots";

const CORPUS: &[CorpusRobot] = &[
    // A dummy root link (mass 1e-6, rank-1 inertia) fixed to the trunk.
    CorpusRobot {
        path: "anymal_b_simple_description/robots/anymal.urdf",
        fixed_base: false,
        warnings: &["link \"base\": inertia violates the triangle inequality"],
    },
    // Camera links whose inertia no body has, on fixed joints.
    CorpusRobot {
        path: "anymal_c_simple_description/urdf/anymal.urdf",
        fixed_base: false,
        warnings: &[
            "link \"depth_camera_front_camera\": inertia violates the triangle inequality",
            "merged into the body of link \"base\"",
        ],
    },
    // Massless feet with rotational inertia; mesh collisions whose files are absent.
    CorpusRobot {
        path: "bolt_description/robots/bolt.urdf",
        fixed_base: false,
        warnings: &[
            "link \"FL_FOOT\": massless body with non-zero inertia",
            "bolt_foot.stl): skipped (file not found)",
        ],
    },
    // `package://` meshes: the foot's is shipped (its bounding box), the others are not.
    CorpusRobot {
        path: "solo_description/robots/solo12.urdf",
        fixed_base: false,
        warnings: &[
            "collision \"FL_FOOT/0\" of link \"FL_FOOT\" is a mesh (package://example-robot-data/robots/solo_description/meshes/stl/with_foot/solo_foot.stl): replaced by its bounding box",
            "solo_12_base.stl): skipped (file not found)",
        ],
    },
    CorpusRobot {
        path: "hyq_description/robots/hyq_no_sensors.urdf",
        fixed_base: false,
        warnings: &["link \"lf_foot\": inertia violates the triangle inequality"],
    },
    // A humanoid whose moving links violate the triangle inequality themselves.
    CorpusRobot {
        path: "romeo_description/urdf/romeo_small.urdf",
        fixed_base: false,
        warnings: &["link \"RShoulderYawLink\": inertia violates the triangle inequality"],
    },
    CorpusRobot {
        path: "allegro_hand_description/urdf/allegro_right_hand.urdf",
        fixed_base: false,
        warnings: &["link \"link_3.0\": inertia violates the triangle inequality"],
    },
    // Continuous wheels and casters, mimic grippers, dozens of fixed sensor chains.
    CorpusRobot {
        path: "pr2_description/urdf/pr2.urdf",
        fixed_base: false,
        warnings: &[
            "joint \"r_gripper_r_finger_joint\": mimics joint \"r_gripper_l_finger_joint\"",
            "link \"sensor_mount_link\": inertia violates the triangle inequality",
        ],
    },
    CorpusRobot {
        path: "panda_description/urdf/panda.urdf",
        fixed_base: false,
        warnings: &["joint \"panda_finger_joint2\": mimics joint \"panda_finger_joint1\""],
    },
    CorpusRobot {
        path: "baxter_description/urdf/baxter.urdf",
        fixed_base: false,
        warnings: &["mimics joint"],
    },
    CorpusRobot {
        path: "double_pendulum_description/urdf/double_pendulum_continuous.urdf",
        fixed_base: false,
        warnings: &[],
    },
    // Arms whose root link is `world`, with a fixed joint to their base: fixed bases.
    CorpusRobot {
        path: "ur_description/urdf/ur5_robot.urdf",
        fixed_base: true,
        warnings: &[],
    },
    CorpusRobot {
        path: "z1_description/urdf/z1.urdf",
        fixed_base: true,
        warnings: &[],
    },
    CorpusRobot {
        path: "xarm_description/urdf/xarm7.urdf",
        fixed_base: true,
        warnings: &[],
    },
    CorpusRobot {
        path: "asr_twodof_description/urdf/TwoDofs.urdf",
        fixed_base: true,
        warnings: &[],
    },
];

const CORPUS_STATES: usize = 20;

/// Forward dynamics, bias forces, mass matrix and centre of mass of every corpus robot, loaded
/// with the default options (impossible inertias used as given, mimic joints independent),
/// agree with Pinocchio's for the same file on random states.
#[test]
fn agrees_with_pinocchio_on_the_real_robot_corpus() {
    let Some(py) = python() else { return };
    let mut failures = Vec::new();
    for (r, robot) in CORPUS.iter().enumerate() {
        let urdf = root().join(CORPUS_DIR).join(robot.path);
        let model = Model::from_urdf_file(&urdf)
            .unwrap_or_else(|e| panic!("{}: does not load: {e}", robot.path));
        assert_eq!(
            !model.is_floating(),
            robot.fixed_base,
            "{}: base kind",
            robot.path
        );
        for want in robot.warnings {
            assert!(
                model.warnings.iter().any(|w| w.contains(want)),
                "{}: no warning containing {want:?} in {:#?}",
                robot.path,
                model.warnings
            );
        }
        let seed = 0xc0_0000 + r as u64;
        let mut rng = Rng(seed);
        let states: Vec<State> = (0..CORPUS_STATES)
            .map(|_| random_state(&model, &mut rng))
            .collect();
        let out = reference(&py, robot.path, &urdf, &model, &states, &[]);
        let mut data = Data::new(&model);
        let mut worst = [0.0f64; 4];
        for (i, (s, r)) in states
            .iter()
            .zip(out["states"].as_array().unwrap())
            .enumerate()
        {
            let qdd = aba(&model, &mut data, &s.q, &s.v, &s.tau, None)
                .unwrap()
                .as_slice()
                .to_vec();
            let nle = nonlinear_effects(&model, &mut data, &s.q, &s.v)
                .unwrap()
                .as_slice()
                .to_vec();
            let m = crba(&model, &mut data, &s.q).unwrap();
            let m: Vec<f64> = (0..model.nv)
                .flat_map(|row| (0..model.nv).map(move |c| (row, c)))
                .map(|(row, c)| m[(row, c)])
                .collect();
            let com = center_of_mass(&model, &mut data, &s.q).unwrap();
            let checks = [
                ("qdd", qdd, floats(&r["aba"])),
                ("bias", nle, floats(&r["nle"])),
                ("M", m, floats(&r["crba"])),
                ("com", com.as_slice().to_vec(), floats(&r["com"])),
            ];
            for (k, (what, ours, theirs)) in checks.into_iter().enumerate() {
                // No floor at 1: the corpus has hands whose mass-matrix entries are 1e-6.
                let e = rel_err_floor(&ours, &theirs, f64::MIN_POSITIVE);
                worst[k] = worst[k].max(e);
                if e.is_nan() || e > TOL {
                    failures.push(format!(
                        "{}, state {i} (seed {seed:#x}): {what} rel err {e:.2e}",
                        robot.path
                    ));
                }
            }
        }
        eprintln!(
            "{:<60} nv {:>3} {:>8}  max rel err qdd {:.1e}  bias {:.1e}  M {:.1e}  com {:.1e}",
            robot.path,
            model.nv,
            if model.is_floating() {
                "floating"
            } else {
                "fixed"
            },
            worst[0],
            worst[1],
            worst[2],
            worst[3]
        );
    }
    assert!(
        failures.is_empty(),
        "{} mismatches, first: {}",
        failures.len(),
        failures[..failures.len().min(5)].join("\n")
    );
}
