//! `cojump plot`: several runs' `train.csv` in one PNG. The trailing-window statistics (laws,
//! proptest), that each run is drawn in its own colour, the JSON summary of what was drawn, that
//! it reads what `cojump train` writes, and that bad input is refused by name with nothing
//! written.
#![cfg(feature = "native")]

use std::path::{Path, PathBuf};

mod common;

use cojump::plot::compare::{increments, trailing_mean, trailing_rate, COMPARE_SIZE};
use common::{cojump, s};
use proptest::prelude::*;

fn dir(name: &str) -> PathBuf {
    common::scratch("plot_compare", name)
}

/// The PNG's size and its pixels as RGB.
fn decode(p: &Path) -> ((u32, u32), Vec<[u8; 3]>) {
    let (w, h, rgb) = common::png_rgb(p);
    ((w, h), rgb)
}

/// Pixels of exactly `c`.
fn count(px: &[[u8; 3]], c: [u8; 3]) -> usize {
    px.iter().filter(|&&p| p == c).count()
}

/// The first two colours of the palette (tab10 blue and orange).
const FIRST: [u8; 3] = [31, 119, 180];
const SECOND: [u8; 3] = [255, 127, 14];

/// A `train.csv` with the columns the plot reads (and one it does not), `n` rows of 1024
/// samples: 16 episodes per row of which `succ(i)` succeed (`train.csv` keeps running totals of
/// both); the stage count rises at rows 10 and 20.
fn csv(n: u32, succ: impl Fn(u32) -> u32) -> String {
    let mut t = String::from(
        "iteration,samples,successes,episodes,peak_jumper_height,target_error,power_launcher,\
         curriculum_stages,gravity,agent0_std\n",
    );
    let mut total = 0;
    for i in 1..=n {
        total += succ(i);
        let stages = (i >= 10) as u32 + (i >= 20) as u32;
        let err = if succ(i) > 0 { "0.3" } else { "" };
        t.push_str(&format!(
            "{i},{},{total},{},{},{err},{},{stages},{},1.0\n",
            i * 1024,
            16 * i,
            1.0 + 0.01 * f64::from(i),
            40.0 + f64::from(i),
            (7.0 + 0.1 * f64::from(i)).min(9.81),
        ));
    }
    t
}

#[test]
fn each_run_is_drawn_in_its_colour_and_summarised() {
    let d = dir("two");
    let (a, b) = (d.join("base"), d.join("ablation"));
    cojump_testkit::cli::write(a.join("train.csv"), csv(30, |i| i / 2));
    cojump_testkit::cli::write(b.join("train.csv"), csv(30, |_| 0));
    let png = d.join("cmp.png");

    let (code, out, err) = cojump(&[
        "plot",
        "--run",
        s(&a),
        "--run",
        s(&b),
        "--window",
        "10",
        "--out",
        s(&png),
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    // Labels default to the run directories' names.
    assert_eq!(runs[0]["label"], "base");
    assert_eq!(runs[1]["label"], "ablation");
    assert_eq!(runs[0]["rows"], 30);
    assert_eq!(runs[0]["samples"], 30.0 * 1024.0);
    assert_eq!(runs[0]["curriculum_stages"], 2.0);
    let at: Vec<f64> = runs[0]["stage_samples"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(at, [10.0 * 1024.0, 20.0 * 1024.0]);
    // The last 10 rows (21..=30) hold 160 episodes and Σ ⌊i/2⌋ = 10+11+11+…+15 successes.
    let succ: u32 = (21..=30).map(|i| i / 2).sum();
    let rate = runs[0]["success_rate"].as_f64().unwrap();
    assert!((rate - f64::from(succ) / 160.0).abs() < 1e-12, "{rate}");
    assert_eq!(runs[1]["success_rate"], 0.0);

    let (size, px) = decode(&png);
    assert_eq!(size, COMPARE_SIZE);
    let (blue, orange) = (count(&px, FIRST), count(&px, SECOND));
    assert!(blue > 500 && orange > 500, "blue {blue}, orange {orange}");

    // One run alone: its colour only.
    let one = d.join("one.png");
    let (code, _, err) = cojump(&[
        "plot",
        "--run",
        s(&b),
        "--label",
        "no curriculum",
        "--out",
        s(&one),
    ]);
    assert_eq!(code, 0, "{err}");
    let (_, px) = decode(&one);
    assert!(count(&px, FIRST) > 500);
    assert_eq!(count(&px, SECOND), 0, "a second colour with one run");

    // An equal budget: rows past --max-samples are not drawn.
    let (code, out, err) = cojump(&[
        "plot",
        "--run",
        s(&a.join("train.csv")),
        "--max-samples",
        "15000",
        "--out",
        s(&one),
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["runs"][0]["rows"], 14);
    assert_eq!(v["runs"][0]["label"], "base");
    assert_eq!(v["runs"][0]["stage_samples"].as_array().unwrap().len(), 1);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn it_reads_what_train_writes() {
    let d = dir("train");
    let run = d.join("run");
    let (code, _, err) = common::train(
        &common::tiny_config(&d),
        &run,
        &["--iterations", "2", "--quiet"],
    );
    assert_eq!(code, 0, "{err}");
    let png = d.join("p.png");
    let (code, out, err) = cojump(&["plot", "--run", s(&run), "--out", s(&png)]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["runs"][0]["rows"], 2);
    assert!(v["runs"][0]["samples"].as_f64().unwrap() > 0.0);
    assert_eq!(decode(&png).0, COMPARE_SIZE);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bad_input_is_refused_by_name_and_writes_nothing() {
    let d = dir("bad");
    let a = d.join("a");
    cojump_testkit::cli::write(a.join("train.csv"), csv(5, |_| 1));
    let png = d.join("x.png");
    let fails = |args: &[&str], needle: &str| {
        let mut all = vec!["plot"];
        all.extend_from_slice(args);
        let (code, _, err) = cojump(&all);
        assert_ne!(code, 0, "{args:?} succeeded");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!png.exists(), "{args:?} wrote the PNG");
    };
    let (ra, po) = (s(&a), s(&png));
    fails(
        &["--run", ra, "--run", ra, "--label", "x", "--out", po],
        "--label",
    );
    fails(&["--run", ra, "--window", "0", "--out", po], "--window");
    fails(
        &["--run", ra, "--max-samples=-1", "--out", po],
        "--max-samples",
    );
    fails(
        &["--run", ra, "--max-samples", "1000", "--out", po],
        "at least 2",
    );
    fails(&["--run", s(&d.join("nope")), "--out", po], "nope");
    fails(
        &["--run", ra, "--out", s(&d.join("x.jpg"))],
        "must end in .png",
    );
    let eleven: Vec<&str> = (0..11).flat_map(|_| ["--run", ra]).collect();
    let mut args = eleven.clone();
    args.extend_from_slice(&["--out", po]);
    fails(&args, "at most 10");
    let b = d.join("b");
    cojump_testkit::cli::write(
        b.join("train.csv"),
        csv(5, |_| 1).replace("power_launcher", "power_l"),
    );
    fails(
        &["--run", ra, "--run", s(&b), "--out", po],
        "power_launcher",
    );
    let _ = std::fs::remove_dir_all(&d);
}

proptest! {
    /// Increments of running totals sum back to the last total.
    #[test]
    fn increments_sum_to_the_total(steps in prop::collection::vec(0u32..50, 1..60)) {
        let totals: Vec<f64> = steps
            .iter()
            .scan(0.0, |t, &d| { *t += f64::from(d); Some(*t) })
            .collect();
        let inc = increments(&totals);
        for (a, &b) in inc.iter().zip(&steps) {
            prop_assert_eq!(*a, f64::from(b));
        }
        prop_assert_eq!(inc.iter().sum::<f64>(), *totals.last().unwrap());
    }

    /// A window of one row is the row's own rate; a window as long as the log is the whole
    /// log's; the rate is always in [0, 1].
    #[test]
    fn trailing_rate_laws(rows in prop::collection::vec((0u32..20, 0u32..20), 1..60)) {
        let (succ, eps): (Vec<f64>, Vec<f64>) = rows
            .iter()
            .map(|&(a, b)| (f64::from(a.min(b)), f64::from(b)))
            .unzip();
        let one = trailing_rate(&succ, &eps, 1);
        for i in 0..succ.len() {
            if eps[i] > 0.0 {
                prop_assert_eq!(one[i], succ[i] / eps[i]);
            } else {
                prop_assert!(one[i].is_nan());
            }
        }
        let all = trailing_rate(&succ, &eps, succ.len());
        let (s, e): (f64, f64) = (succ.iter().sum(), eps.iter().sum());
        let last = *all.last().unwrap();
        if e > 0.0 {
            prop_assert!((last - s / e).abs() < 1e-12);
        } else {
            prop_assert!(last.is_nan());
        }
        for r in trailing_rate(&succ, &eps, 7) {
            prop_assert!(r.is_nan() || (0.0..=1.0).contains(&r));
        }
    }

    /// The weighted mean lies within the window's finite values; equal weights give the plain
    /// mean; a NaN value or a zero weight leaves its row out.
    #[test]
    fn trailing_mean_laws(
        vals in prop::collection::vec(-5.0f64..5.0, 1..40),
        window in 1usize..10,
    ) {
        let ones = vec![1.0; vals.len()];
        let m = trailing_mean(&vals, &ones, window);
        for i in 0..vals.len() {
            let w = &vals[(i + 1).saturating_sub(window)..=i];
            let plain = w.iter().sum::<f64>() / w.len() as f64;
            prop_assert!((m[i] - plain).abs() < 1e-9);
            let (lo, hi) = w.iter().fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
            prop_assert!(m[i] >= lo - 1e-12 && m[i] <= hi + 1e-12);
        }
        let mut holed = vals.clone();
        holed[0] = f64::NAN;
        let mut weights = ones.clone();
        if vals.len() > 1 {
            weights[1] = 0.0;
        }
        let h = trailing_mean(&holed, &weights, vals.len());
        let rest: Vec<f64> = vals.iter().skip(2).copied().collect();
        let last = *h.last().unwrap();
        if rest.is_empty() {
            prop_assert!(last.is_nan());
        } else {
            let plain = rest.iter().sum::<f64>() / rest.len() as f64;
            prop_assert!((last - plain).abs() < 1e-9);
        }
    }
}
