//! `cojump::plot::plot_training_csv`: a synthetic `train.csv` becomes a 1200×1100 PNG whose
//! last panel draws the outcome columns where the log has them; a CSV without the needed
//! columns is refused with the column's name.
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
    assert_eq!(PLOT_SIZE, (1200, 1100));
    // Redrawing replaces the file; no temporary file is left behind.
    plot_training_csv(&csv, &png).unwrap();
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The RGB pixels of a decoded PNG, row-major, and its width.
fn pixels(png: &std::path::Path) -> (Vec<u8>, usize) {
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(png).unwrap()));
    let mut r = dec.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size()];
    let info = r.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (buf, info.width as usize)
}

/// Pixels of exactly `rgb` in the bottom panel (the last fifth of the image).
fn bottom_panel_count(png: &std::path::Path, rgb: [u8; 3]) -> usize {
    let (px, w) = pixels(png);
    let rows = px.len() / (3 * w);
    px[3 * w * (rows * 4 / 5)..]
        .chunks_exact(3)
        .filter(|p| *p == rgb)
        .count()
}

#[test]
fn the_last_panel_draws_the_outcomes_where_the_log_has_them() {
    let dir = tmp_dir("outcomes");
    let plain = synthetic_csv();
    let mut with = String::new();
    for (i, line) in plain.lines().enumerate() {
        with.push_str(line);
        with.push_str(&if i == 0 {
            ",rollout_episodes,landing_along,outcome_missed_short,outcome_missed_long,\
             outcome_missed_wide,outcome_landed_failed,outcome_no_landing,outcome_no_jump\n"
                .to_string()
        } else {
            let t = i as f64;
            format!(
                ",{},{},{},0.05,0.02,0.1,0.03,0\n",
                20 + i % 3,
                -0.3 + 0.005 * t,
                0.4 - 0.008 * t
            )
        });
    }
    let (a, b) = (dir.join("plain.csv"), dir.join("with.csv"));
    std::fs::write(&a, plain).unwrap();
    std::fs::write(&b, with).unwrap();
    let (pa, pb) = (dir.join("plain.png"), dir.join("with.png"));
    plot_training_csv(&a, &pa).unwrap();
    plot_training_csv(&b, &pb).unwrap();
    // "missed short" is drawn in tab10 red, the landing offset in tab10 cyan; neither colour is
    // in the bottom panel of a log without the columns.
    let (red, cyan) = ([214, 39, 40], [23, 190, 207]);
    assert_eq!(bottom_panel_count(&pa, red), 0);
    assert_eq!(bottom_panel_count(&pa, cyan), 0);
    assert!(bottom_panel_count(&pb, red) > 200, "missed short drawn");
    assert!(bottom_panel_count(&pb, cyan) > 200, "landing offset drawn");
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

/// A log of 400 iterations whose iteration `i` has the success rate `rate(i)` over
/// `episodes(i)` episodes.
fn success_log(rate: impl Fn(u32) -> f64, episodes: impl Fn(u32) -> u32) -> String {
    let mut s = format!("{HEADER},rollout_episodes\n");
    for i in 1..=400u32 {
        let t = f64::from(i);
        s.push_str(&format!(
            "{i},{},{},0,0,{},1.2,,0,7,0.8,{i},{},1,-1,{},0.9,1,-1,{},0.9,{}\n",
            i * 4096,
            i * 16,
            rate(i),
            i * 4096,
            0.01 + 0.001 * (t % 3.0),
            0.01 + 0.001 * (t % 5.0),
            episodes(i),
        ));
    }
    s
}

/// The image rows of the tab10 green pixels in the second of the five panels (the success
/// rate's; green is drawn nowhere else there), one entry per pixel.
fn green_rows(png: &std::path::Path) -> Vec<usize> {
    let (px, w) = pixels(png);
    let h = px.len() / (3 * w);
    let green = [44, 160, 44];
    (h / 5..h * 43 / 100)
        .flat_map(|r| {
            let row = &px[3 * w * r..3 * w * (r + 1)];
            row.chunks_exact(3)
                .filter(move |p| *p == green)
                .map(move |_| r)
        })
        .collect()
}

fn median(rows: &[usize]) -> usize {
    let mut sorted = rows.to_vec();
    sorted.sort_unstable();
    sorted[sorted.len() / 2]
}

#[test]
fn the_success_rate_is_drawn_as_the_windows_share_over_its_noise() {
    // Iterations alternately all failed (10 episodes) and all succeeded (30): each iteration's
    // rate is 0 or 100 %, every window's share of the episodes 75 % (the mean of the rates,
    // 50 %). The bold green line is that share — a flat line where a log at a steady 75 %
    // draws its own — where the per-iteration rate alone would draw strokes from 0 to 100 %
    // over the whole panel.
    let dir = tmp_dir("smoothed");
    let (noisy, steady) = (dir.join("noisy.csv"), dir.join("steady.csv"));
    let alternate = |i: u32| i % 2;
    std::fs::write(
        &noisy,
        success_log(|i| f64::from(alternate(i)), |i| 10 + 20 * alternate(i)),
    )
    .unwrap();
    std::fs::write(&steady, success_log(|_| 0.75, |_| 20)).unwrap();
    let (a, b) = (dir.join("noisy.png"), dir.join("steady.png"));
    plot_training_csv(&noisy, &a).unwrap();
    plot_training_csv(&steady, &b).unwrap();
    let (rows, reference) = (green_rows(&a), green_rows(&b));
    assert!(
        rows.len() > 1000,
        "the success line drawn: {} px",
        rows.len()
    );
    let (m, at) = (median(&rows), median(&reference));
    assert!(m.abs_diff(at) <= 2, "drawn at row {m}, 75 % at row {at}");
    let near = rows.iter().filter(|&&r| r.abs_diff(at) <= 4).count();
    assert!(
        near * 10 >= rows.len() * 9,
        "{near} of {} green pixels within 4 rows of row {at}",
        rows.len()
    );
    let _ = std::fs::remove_dir_all(&dir);
}
