//! The replay page in a real browser: headless Chromium opens it at `#t=0` and mid-flight,
//! with no console message and no script error, both robots are on the screenshots, and the
//! two differ; `--frames` and `--video` render it offscreen at 30 fps.
//!
//! Without Chromium (or ffmpeg, for the video) this prints SKIPPED, unless
//! `COJUMP_REQUIRE_BROWSER=1` (CI) makes it fail.

use std::path::{Path, PathBuf};
use std::time::Duration;

mod common;

use cojump::replay::browser;

fn required() -> bool {
    std::env::var("COJUMP_REQUIRE_BROWSER").is_ok_and(|v| v == "1")
}

/// Chromium, or `None` after printing SKIPPED (a panic when required).
fn chromium_or_skip(test: &str) -> Option<PathBuf> {
    match browser::chromium() {
        Ok(p) => Some(p),
        Err(e) if required() => panic!("COJUMP_REQUIRE_BROWSER=1: {e}"),
        Err(e) => {
            eprintln!("SKIPPED {test}: {e}");
            None
        }
    }
}

struct Shot {
    width: u32,
    height: u32,
    rgb: Vec<[u8; 3]>,
}

fn decode(p: &Path) -> Shot {
    let (width, height, rgb) = common::png_rgb(p);
    Shot { width, height, rgb }
}

/// Pixels of Robot L's blue and Robot J's orange-red (every shade the lighting gives them).
fn robot_pixels(s: &Shot) -> (usize, usize) {
    let (mut l, mut j) = (0, 0);
    for &[r, g, b] in &s.rgb {
        let (r, g, b) = (i32::from(r), i32::from(g), i32::from(b));
        if b > 60 && b > r + 50 && b > g + 25 {
            l += 1;
        }
        if r > 80 && r > g + 45 && r > b + 60 {
            j += 1;
        }
    }
    (l, j)
}

/// Opens `page#fragment` headless: screenshot to `png`, the DOM returned; fails on any console
/// message or script error, or a page that did not get ready.
fn open(chromium: &Path, page: &Path, fragment: &str, png: &Path) -> String {
    let url = browser::file_url(page, fragment).unwrap();
    let out = browser::run_chromium(
        chromium,
        &url,
        &[
            "--window-size=1280,800".into(),
            "--virtual-time-budget=3000".into(),
            format!("--screenshot={}", png.display()),
            "--dump-dom".into(),
        ],
        Duration::from_secs(120),
    )
    .unwrap();
    let console = browser::console_messages(&out.stderr);
    assert!(console.is_empty(), "#{fragment}: console: {console:#?}");
    let errors = browser::pre_text(&out.stdout, "cojump-errors").expect("the page's DOM");
    assert!(errors.trim().is_empty(), "#{fragment}: {errors}");
    assert!(
        out.stdout.contains("data-state=\"ready\""),
        "#{fragment}: page not ready"
    );
    out.stdout
}

#[test]
fn the_page_shows_both_robots_at_rest_and_in_flight() {
    let Some(chromium) = chromium_or_skip("the_page_shows_both_robots_at_rest_and_in_flight")
    else {
        return;
    };
    let d = common::scratch("replay-browser", "page");
    let page = d.join("jump.html");
    let v = common::replay_json(&["--policy", "scripted", "--out", common::s(&page)]);
    let takeoff = v["takeoff"].as_f64().expect("the scripted jump takes off");
    let mid = match v["touchdown"].as_f64() {
        Some(td) => 0.5 * (takeoff + td),
        None => takeoff + 0.1,
    };
    let started = std::time::Instant::now();
    let (a, b) = (d.join("t0.png"), d.join("mid.png"));
    let dom0 = open(&chromium, &page, "t=0", &a);
    let dom1 = open(&chromium, &page, &format!("t={mid:.3}"), &b);
    eprintln!(
        "two headless page loads: {:.1} s",
        started.elapsed().as_secs_f64()
    );
    // The page read its fragment: paused at that instant.
    assert!(dom0.contains("data-t=\"0.000\""), "t=0 not shown");
    assert!(
        dom1.contains(&format!("data-t=\"{mid:.3}\"")),
        "t={mid:.3} not shown"
    );
    let (s0, s1) = (decode(&a), decode(&b));
    assert_eq!((s0.width, s0.height), (1280, 800));
    for (name, s) in [("t=0", &s0), ("mid-flight", &s1)] {
        let (l, j) = robot_pixels(s);
        assert!(l > 2000, "{name}: {l} pixels of Robot L");
        assert!(j > 500, "{name}: {j} pixels of Robot J");
    }
    let differ = s0
        .rgb
        .iter()
        .zip(&s1.rgb)
        .filter(|(p, q)| p.iter().zip(q.iter()).any(|(x, y)| x.abs_diff(*y) > 24))
        .count();
    assert!(
        differ > s0.rgb.len() / 100,
        "only {differ} pixels differ between t=0 and mid-flight"
    );
}

#[test]
fn frames_and_video_render_at_30_fps() {
    let Some(_) = chromium_or_skip("frames_and_video_render_at_30_fps") else {
        return;
    };
    if let Err(e) = browser::ffmpeg() {
        if required() {
            panic!("COJUMP_REQUIRE_BROWSER=1: {e}");
        }
        eprintln!("SKIPPED frames_and_video_render_at_30_fps: {e}");
        return;
    }
    let d = common::scratch("replay-browser", "video");
    let cfg = d.join("short.toml");
    std::fs::write(
        &cfg,
        "name = \"short\"\nextends = \"aliengo-go1-base\"\n[env.success]\nepisode_length = 0.5\n",
    )
    .unwrap();
    let frames = d.join("frames");
    let video = d.join("jump.mp4");
    let shot = d.join("shot.png");
    let v = common::replay_json(&[
        "--policy",
        "zero",
        "--config",
        cfg.to_str().unwrap(),
        "--video",
        video.to_str().unwrap(),
        "--frames",
        frames.to_str().unwrap(),
        "--screenshot",
        shot.to_str().unwrap(),
        "--at",
        "0.25",
        "--size",
        "640x360",
    ]);
    let end = v["duration"].as_f64().unwrap();
    let n = (end * 30.0 + 1e-9).floor() as usize + 1;
    assert_eq!(v["video_frames"].as_u64(), Some(n as u64));
    let mut names: Vec<String> = std::fs::read_dir(&frames)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let want: Vec<String> = (0..n).map(|k| format!("frame{k:05}.png")).collect();
    assert_eq!(names, want);
    let (f0, f_last) = (
        decode(&frames.join(&want[0])),
        decode(&frames.join(&want[n - 1])),
    );
    assert_eq!((f0.width, f0.height), (640, 360));
    let (l, j) = robot_pixels(&f0);
    assert!(l > 300 && j > 80, "frame 0: robots {l} / {j} pixels");
    // The time strip's cursor moves: first and last frames differ.
    assert_ne!(f0.rgb, f_last.rgb);
    assert_eq!((decode(&shot).width, decode(&shot).height), (640, 360));
    let bytes = std::fs::read(&video).unwrap();
    assert!(bytes.len() > 1000 && &bytes[4..8] == b"ftyp", "not an MP4");
}
