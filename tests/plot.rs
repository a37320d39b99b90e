//! `cojump::plot::plot_training_csv`: a synthetic `train.csv` becomes a 1200×900 PNG; a CSV
//! without the needed columns is refused with the column's name.
#![cfg(feature = "native")]

use std::path::PathBuf;

use cojump::plot::{plot_training_csv, PLOT_SIZE};

/// The `train.csv` columns the plot reads, in `cojump train`'s order (`csv_header()` in
/// src/cli/train.rs; the trainer's own columns follow), and an older file's repeated
/// `iteration` (the plot reads the first column of a name).
const HEADER: &str = "iteration,samples,timesteps,successes,episodes,success_rate,\
peak_jumper_height,target_error,curriculum_stages,gravity,target_height_max,iteration,\
total_samples,agent0_mean_reward,agent0_mean_episode_return,agent0_kl,agent0_std,\
agent1_mean_reward,agent1_mean_episode_return,agent1_kl,agent1_std";

fn tmp_dir(name: &str) -> PathBuf {
    cojump_testkit::cli::scratch("plot", name)
}

fn synthetic_csv() -> String {
    let mut s = format!("{HEADER}\n");
    for i in 1..=40u32 {
        let t = f64::from(i);
        // Success rate and peak height are empty early on (no finished episodes yet).
        let (succ, peak) = if i < 5 {
            (String::new(), String::new())
        } else {
            (format!("{}", t / 40.0), format!("{}", 0.3 + 0.01 * t))
        };
        let stages = i / 10;
        let gravity = 7.0 + 0.07 * t;
        s.push_str(&format!(
            "{i},{},{},0,0,{succ},{peak},,{stages},{gravity},0.8,{i},{},{},{},{},{},{},{},{},{}\n",
            i * 1024,
            i * 16,
            i * 1024,
            -8.0 + 0.1 * t,
            -50.0 + t,
            0.01 / t,
            1.0 - 0.005 * t,
            -5.0 + 0.08 * t,
            -30.0 + t,
            if i % 7 == 0 {
                "NaN".to_string()
            } else {
                format!("{}", 0.012 / t)
            },
            1.0 - 0.004 * t,
        ));
    }
    s
}

#[test]
fn renders_png_of_the_right_size() {
    let dir = tmp_dir("ok");
    let csv = dir.join("train.csv");
    std::fs::write(&csv, synthetic_csv()).unwrap();
    let png = dir.join("train.png");
    plot_training_csv(&csv, &png).unwrap();
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR");
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    assert_eq!((w, h), PLOT_SIZE);
    assert_eq!(PLOT_SIZE, (1200, 900));
    // Redrawing replaces the file; no temporary file is left behind.
    plot_training_csv(&csv, &png).unwrap();
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_csv_is_refused_with_the_reason() {
    let dir = tmp_dir("bad");
    let png = dir.join("train.png");

    let csv = dir.join("missing-column.csv");
    let no_std = HEADER.replace(",agent1_std", "");
    std::fs::write(&csv, format!("{no_std}\n1,1024\n2,2048\n")).unwrap();
    let e = plot_training_csv(&csv, &png).unwrap_err();
    assert!(e.0.contains("agent1_std"), "{e}");

    let csv = dir.join("one-row.csv");
    let one = synthetic_csv()
        .lines()
        .take(2)
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(&csv, one).unwrap();
    let e = plot_training_csv(&csv, &png).unwrap_err();
    assert!(e.0.contains("at least 2"), "{e}");

    let e = plot_training_csv(&dir.join("nope.csv"), &png).unwrap_err();
    assert!(e.0.contains("nope.csv"), "{e}");

    assert!(!png.exists());
    let _ = std::fs::remove_dir_all(&dir);
}
