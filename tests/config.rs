//! Task presets: every file in configs/ is embedded and valid, the base preset spells out every
//! key and equals the code's defaults (the paper), derived presets change only what they say,
//! and bad configs are refused naming the file, the key path and the reason.

use std::path::PathBuf;

use cojump_testkit::cli::write;

use cojump::config::{key_paths, ConfigError, TaskConfig, DEFAULT_PRESET, PRESETS};
use cojump::core::curriculum::CurriculaSettings;
use cojump::core::task::env::EnvSettings;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn tmp_dir(name: &str) -> PathBuf {
    cojump_testkit::cli::scratch("config", name)
}

#[test]
fn every_task_config_file_is_an_embedded_valid_preset() {
    let mut files: Vec<String> = std::fs::read_dir(root().join("configs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with("scene-"))
        .collect();
    files.sort();
    let mut names: Vec<String> = PRESETS.iter().map(|p| p.0.to_string()).collect();
    names.sort();
    assert_eq!(files, names, "configs/ and the embedded presets differ");
    for (name, text) in PRESETS {
        let on_disk = std::fs::read_to_string(root().join(format!("configs/{name}.toml"))).unwrap();
        assert_eq!(on_disk, text);
        let cfg = TaskConfig::preset(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(cfg.name, name, "a preset's name is its file name");
        assert!(!cfg.description.is_empty(), "{name} has no description");
    }
    assert!(PRESETS.iter().any(|p| p.0 == DEFAULT_PRESET));
}

/// The embedded preset `name`, checked to hold `env` and `curriculum` on the default robots.
fn preset_with(name: &str, env: EnvSettings, curriculum: CurriculaSettings) -> TaskConfig {
    let cfg = TaskConfig::preset(name).unwrap();
    assert_eq!(cfg.env, env, "{name}: env");
    assert_eq!(cfg.curriculum, curriculum, "{name}: curriculum");
    assert_eq!(
        cfg.robots,
        cojump::config::RobotsConfig::default(),
        "{name}: robots"
    );
    cfg
}

#[test]
fn the_base_preset_spells_out_every_key_and_equals_the_defaults() {
    preset_with(
        "aliengo-go1-base",
        EnvSettings::default(),
        CurriculaSettings::default(),
    );
    let text = PRESETS
        .iter()
        .find(|p| p.0 == "aliengo-go1-base")
        .unwrap()
        .1;
    let file: toml::Table = toml::from_str(text).unwrap();
    let all: toml::Table = toml::from_str(&TaskConfig::default().to_toml()).unwrap();
    let missing: Vec<_> = key_paths(&all)
        .difference(&key_paths(&file))
        .cloned()
        .collect();
    assert!(
        missing.is_empty(),
        "keys the base preset leaves out: {missing:?}"
    );
}

#[test]
fn the_paper_literal_preset_is_the_papers_reading() {
    let paper = preset_with(
        "paper-literal",
        EnvSettings::paper(),
        CurriculaSettings::paper(),
    );
    // Its trainer is the paper's: the hyper-parameter table, the paper's networks.
    let (s, ppo) = cojump::cli::train::TrainSettings::from_config(&paper).unwrap();
    let want = cojump::trainers::PpoConfig {
        seed: ppo.seed,
        threads: ppo.threads,
        ..Default::default()
    };
    assert_eq!(ppo, want);
    assert!(!s.stagger);
}

/// Every key path where two configs differ.
fn differences(a: &TaskConfig, b: &TaskConfig) -> Vec<String> {
    let ta: toml::Table = toml::from_str(&a.to_toml()).unwrap();
    let tb: toml::Table = toml::from_str(&b.to_toml()).unwrap();
    let mut keys = key_paths(&ta);
    keys.extend(key_paths(&tb));
    let get = |t: &toml::Table, k: &str| -> Option<toml::Value> {
        let mut v = toml::Value::Table(t.clone());
        for part in k.split('.') {
            v = v.as_table()?.get(part)?.clone();
        }
        Some(v)
    };
    keys.into_iter()
        .filter(|k| get(&ta, k) != get(&tb, k))
        .filter(|k| k != "name" && k != "description")
        .collect()
}

#[test]
fn derived_presets_change_only_what_they_state() {
    let load = |n: &str| TaskConfig::preset(n).unwrap();
    let cases: [(&str, &str, &[&str]); 8] = [
        (
            "aliengo-go1-initial-stage",
            "aliengo-go1-base",
            &["curriculum.gravity.schedule.first"],
        ),
        (
            "ablation-no-gravity-curriculum",
            "aliengo-go1-base",
            &["curriculum.gravity.enabled"],
        ),
        (
            "ablation-no-init-curriculum",
            "aliengo-go1-base",
            &["curriculum.initialization.enabled"],
        ),
        (
            "aliengo-go2-finetune",
            "aliengo-go1-base",
            &[
                "robots.jumper",
                "curriculum.gravity.enabled",
                "curriculum.target.enabled",
                "curriculum.initialization.enabled",
                "curriculum.delay.enabled",
            ],
        ),
        (
            "js01-go2-finetune",
            "aliengo-go2-finetune",
            &[
                "robots.launcher",
                "env.launcher.kp",
                "env.launcher.kd",
                "env.launcher.settle_kp",
                "env.launcher.settle_kd",
                "curriculum.target.enabled",
                "curriculum.target.height_max",
            ],
        ),
        (
            "js01-go2-finetune-2m",
            "js01-go2-finetune",
            &["curriculum.target.height_max"],
        ),
        (
            "js01-go2-base",
            "aliengo-go1-base",
            &[
                "robots.launcher",
                "robots.jumper",
                "env.launcher.kp",
                "env.launcher.kd",
                "env.launcher.settle_kp",
                "env.launcher.settle_kd",
                "curriculum.target.height_max",
            ],
        ),
        (
            "flip",
            "js01-go2-finetune",
            &[
                "env.success.require_flip",
                "env.reward.launcher.jumper_pitch",
                "env.reward.jumper.jumper_pitch",
                "curriculum.target.enabled",
                "curriculum.flip.enabled",
            ],
        ),
    ];
    for (name, base, want) in cases {
        let mut got = differences(&load(name), &load(base));
        got.sort();
        let mut want: Vec<String> = want.iter().map(|s| s.to_string()).collect();
        want.sort();
        assert_eq!(got, want, "{name} vs {base}");
    }
    let js = load("js01-go2-finetune");
    assert_eq!((js.env.launcher.kp, js.env.launcher.kd), (200.0, 5.0));
    assert_eq!(js.curriculum.target.height_max, 1.6);
    assert_eq!(
        load("js01-go2-finetune-2m").curriculum.target.height_max,
        2.0
    );
}

fn refused(text: &str) -> String {
    let dir = tmp_dir("bad");
    let p = dir.join("bad.toml");
    write(&p, text);
    match TaskConfig::load(p.to_str().unwrap()) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => {
            let msg = e.to_string();
            assert!(
                msg.starts_with(&p.display().to_string()) || matches!(e, ConfigError::Cycle { .. }),
                "{msg}"
            );
            msg
        }
    }
}

/// `tests/fixtures/bad-configs.toml`.
#[derive(serde::Deserialize)]
struct Cases {
    case: Vec<Case>,
}

/// A config text that must be refused, the key path and the reason its error must name.
#[derive(serde::Deserialize)]
struct Case {
    text: String,
    key: String,
    reason: String,
}

#[test]
fn bad_configs_are_refused_with_the_key_path_and_reason() {
    let cases: Cases = toml::from_str(include_str!("fixtures/bad-configs.toml")).unwrap();
    assert_eq!(cases.case.len(), 16);
    for Case { text, key, reason } in &cases.case {
        let msg = refused(text);
        assert!(
            msg.contains(&format!(": {key}: ")) && msg.contains(reason.as_str()),
            "{text:?} gave {msg:?}, want key {key} and {reason:?}"
        );
    }
    let msg = refused("[robots\n");
    assert!(
        msg.contains("invalid TOML") && msg.contains("line 1"),
        "{msg}"
    );
    let msg = refused("extends = 3\n");
    assert!(msg.contains("extends"), "{msg}");
    assert!(matches!(
        TaskConfig::load("no-such-preset-or-file"),
        Err(ConfigError::NotFound { .. })
    ));
}

#[test]
fn extends_and_robot_paths_resolve_against_the_files_folder() {
    let dir = tmp_dir("layers");
    std::fs::create_dir_all(dir.join("robots")).unwrap();
    std::fs::copy(
        root().join("robots/go2.urdf"),
        dir.join("robots/my-go2.urdf"),
    )
    .unwrap();
    write(
        dir.join("mid.toml"),
        "extends = \"aliengo-go1-base\"\n[robots]\njumper = \"robots/my-go2.urdf\"\n[env.jumper]\nkp = 35.0\n",
    );
    write(
        dir.join("top.toml"),
        "name = \"top\"\nextends = \"mid.toml\"\n[env.jumper]\nkd = 1.0\n[env.reward.jumper]\nsuccess = 99.0\n",
    );
    let cfg = TaskConfig::load(dir.join("top.toml").to_str().unwrap()).unwrap();
    assert_eq!(cfg.name, "top");
    assert_eq!((cfg.env.jumper.kp, cfg.env.jumper.kd), (35.0, 1.0));
    assert_eq!(cfg.env.reward.jumper.success, 99.0);
    // Untouched keys of a partly overridden table keep the base's values.
    assert_eq!(
        cfg.env.jumper.action_scale,
        EnvSettings::default().jumper.action_scale
    );
    assert_eq!(
        cfg.env.reward.launcher,
        EnvSettings::default().reward.launcher
    );
    let (_, jumper) = cfg.models().unwrap();
    assert_eq!(jumper.name, "go2");

    write(dir.join("a.toml"), "extends = \"b.toml\"\n");
    write(dir.join("b.toml"), "extends = \"a.toml\"\n");
    match TaskConfig::load(dir.join("a.toml").to_str().unwrap()) {
        Err(ConfigError::Cycle { chain }) => assert_eq!(chain.len(), 3, "{chain:?}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_resolved_toml_round_trips() {
    for (name, _) in PRESETS {
        let cfg = TaskConfig::preset(name).unwrap();
        let again = TaskConfig::parse(&cfg.to_toml(), name, None).unwrap();
        assert_eq!(again.env, cfg.env, "{name}");
        assert_eq!(again.curriculum, cfg.curriculum, "{name}");
        assert_eq!(again.robots, cfg.robots, "{name}");
    }
}
