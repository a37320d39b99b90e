//! Several training runs in one PNG (`cojump plot`): a preset beside its ablations, seeds
//! beside each other.
//!
//! Six panels share the x axis (samples), one colour per run: the training success rate and
//! the episode-weighted means of peak jumper height, landing error and launcher power over a
//! trailing window of iterations (one iteration's few episodes make a noisy curve); the
//! curriculum stages passed and gravity as logged. `train.csv`'s `successes` and `episodes` are
//! running totals, so an iteration's own counts are their increments; its means are over the
//! episodes that ended in it, so weighting them by its episode count gives the mean over the
//! window's episodes.

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use super::{
    draw_err, draw_legend, draw_mesh, quiet_position, read_named_columns, sample_label,
    write_png_atomic, y_range, Layer, TAB10,
};
use crate::cli::CliError;

/// Width and height of the comparison PNG, pixels.
pub const COMPARE_SIZE: (u32, u32) = (1400, 1050);

/// The most runs one plot draws (one distinct colour each).
pub const MAX_RUNS: usize = TAB10.len();

/// The columns read from each `train.csv`.
const COLUMNS: [&str; 8] = [
    "samples",
    "successes",
    "episodes",
    "curriculum_stages",
    "gravity",
    "peak_jumper_height",
    "target_error",
    "power_launcher",
];

/// One run to draw: its `train.csv` and its legend label.
#[derive(Clone, Debug)]
pub struct Run {
    /// The run's `train.csv`.
    pub csv: PathBuf,
    /// The legend label.
    pub label: String,
}

impl Run {
    /// A run directory (its `train.csv` is read) or a CSV file itself; without `label`, the
    /// run directory's name labels it.
    pub fn from_path(path: &Path, label: Option<String>) -> Run {
        let csv = if path.is_dir() {
            path.join("train.csv")
        } else {
            path.to_path_buf()
        };
        let label = label.unwrap_or_else(|| {
            csv.parent()
                .and_then(|p| p.file_name())
                .or_else(|| csv.file_stem())
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| csv.display().to_string())
        });
        Run { csv, label }
    }
}

/// How [`plot_runs`] draws.
#[derive(Clone, Debug)]
pub struct CompareOptions {
    /// Iterations in the trailing window of the success rate and the means (≥ 1).
    pub window: usize,
    /// Draw only the rows up to this many samples (an equal budget for every run).
    pub max_samples: Option<f64>,
}

impl Default for CompareOptions {
    fn default() -> Self {
        CompareOptions {
            window: 50,
            max_samples: None,
        }
    }
}

/// What was drawn of one run.
#[derive(Clone, Debug, serde::Serialize)]
pub struct RunSummary {
    /// The legend label.
    pub label: String,
    /// The CSV read.
    pub csv: String,
    /// Iterations (rows) drawn.
    pub rows: usize,
    /// Samples at the last row drawn.
    pub samples: f64,
    /// Curriculum stages passed at the last row drawn.
    pub curriculum_stages: f64,
    /// Gravity at the last row drawn, m/s².
    pub gravity: f64,
    /// Training success rate over the last window drawn, 0–1 (`null` without episodes).
    pub success_rate: Option<f64>,
    /// The samples at which each curriculum stage was first passed.
    pub stage_samples: Vec<f64>,
}

/// `successes / episodes` summed over a trailing window of `window` rows ending at each row:
/// NaN where the window holds no episode. Non-finite fields count as zero.
pub fn trailing_rate(successes: &[f64], episodes: &[f64], window: usize) -> Vec<f64> {
    let w = window.max(1);
    let clean = |v: f64| if v.is_finite() { v } else { 0.0 };
    (0..successes.len().min(episodes.len()))
        .map(|i| {
            let lo = (i + 1).saturating_sub(w);
            let s: f64 = successes[lo..=i].iter().map(|&v| clean(v)).sum();
            let e: f64 = episodes[lo..=i].iter().map(|&v| clean(v)).sum();
            if e > 0.0 {
                s / e
            } else {
                f64::NAN
            }
        })
        .collect()
}

/// The mean of `values` weighted by `weights` over a trailing window of `window` rows ending at
/// each row, over the rows where both are finite and the weight positive: NaN where none is.
pub fn trailing_mean(values: &[f64], weights: &[f64], window: usize) -> Vec<f64> {
    let w = window.max(1);
    (0..values.len().min(weights.len()))
        .map(|i| {
            let lo = (i + 1).saturating_sub(w);
            let (mut sum, mut total) = (0.0, 0.0);
            for (&v, &k) in values[lo..=i].iter().zip(&weights[lo..=i]) {
                if v.is_finite() && k.is_finite() && k > 0.0 {
                    sum += v * k;
                    total += k;
                }
            }
            if total > 0.0 {
                sum / total
            } else {
                f64::NAN
            }
        })
        .collect()
}

/// Each row's increment of a running total (the first row's is its total); NaN where a row or
/// the one before it is not finite, 0 where the total fell (a log that restarted counting).
pub fn increments(totals: &[f64]) -> Vec<f64> {
    (0..totals.len())
        .map(|i| {
            let prev = if i == 0 { 0.0 } else { totals[i - 1] };
            let d = totals[i] - prev;
            if d.is_finite() {
                d.max(0.0)
            } else {
                f64::NAN
            }
        })
        .collect()
}

/// A run's columns, cut to `max_samples`: rows without a finite `samples` dropped.
fn load(run: &Run, max_samples: Option<f64>) -> Result<Vec<Vec<f64>>, CliError> {
    let cols = read_named_columns(&run.csv, &COLUMNS)?;
    let keep: Vec<usize> = (0..cols[0].len())
        .filter(|&i| cols[0][i].is_finite() && max_samples.is_none_or(|m| cols[0][i] <= m))
        .collect();
    if keep.len() < 2 {
        return Err(CliError(format!(
            "{}: {} row(s) up to --max-samples; a plot needs at least 2",
            run.csv.display(),
            keep.len()
        )));
    }
    Ok(cols
        .iter()
        .map(|c| keep.iter().map(|&i| c[i]).collect())
        .collect())
}

/// The samples at which the stage count first rises past each earlier value.
fn stage_samples(samples: &[f64], stages: &[f64]) -> Vec<f64> {
    let mut out = Vec::new();
    let mut best = stages.first().copied().filter(|v| v.is_finite());
    for (&x, &s) in samples.iter().zip(stages) {
        if !s.is_finite() {
            continue;
        }
        match best {
            Some(b) if s > b => {
                // One entry per stage passed, even if one row passes several.
                for _ in 0..(s - b).round().max(1.0) as usize {
                    out.push(x);
                }
                best = Some(s);
            }
            None => best = Some(s),
            _ => {}
        }
    }
    out
}

/// Reads each run's `train.csv` and writes one PNG of their curves to `png` (1400×1050, six
/// panels over samples), one colour per run, labelled in the first panel's legend; returns
/// what was drawn of each run.
///
/// The PNG is rendered to a temporary file and renamed. No run, more than [`MAX_RUNS`], a
/// window of 0, a `max_samples` that is not a positive number, a missing file or column, or a
/// run with fewer than 2 rows is an error naming the problem, and nothing is written.
pub fn plot_runs(
    runs: &[Run],
    options: &CompareOptions,
    png: &Path,
) -> Result<Vec<RunSummary>, CliError> {
    if runs.is_empty() {
        return Err(CliError("a plot needs at least one run".into()));
    }
    if runs.len() > MAX_RUNS {
        return Err(CliError(format!(
            "{} runs given; a plot draws at most {MAX_RUNS}",
            runs.len()
        )));
    }
    if options.window == 0 {
        return Err(CliError("--window must be at least 1 iteration".into()));
    }
    if let Some(m) = options.max_samples {
        if !(m.is_finite() && m > 0.0) {
            return Err(CliError(format!(
                "--max-samples must be a positive number, got {m}"
            )));
        }
    }
    let data = runs
        .iter()
        .map(|r| load(r, options.max_samples))
        .collect::<Result<Vec<_>, _>>()?;
    let w = options.window;
    // Per run: samples and the six drawn series.
    let series: Vec<(Vec<f64>, [Vec<f64>; 6])> = data
        .iter()
        .map(|c| {
            let (succ, eps) = (increments(&c[1]), increments(&c[2]));
            (
                c[0].clone(),
                [
                    trailing_rate(&succ, &eps, w)
                        .into_iter()
                        .map(|r| 100.0 * r)
                        .collect(),
                    c[3].clone(),
                    c[4].clone(),
                    trailing_mean(&c[5], &eps, w),
                    trailing_mean(&c[6], &eps, w),
                    trailing_mean(&c[7], &eps, w),
                ],
            )
        })
        .collect();
    let summaries = runs
        .iter()
        .zip(&data)
        .zip(&series)
        .map(|((run, c), (x, s))| {
            let last = x.len() - 1;
            let rate = s[0][last] / 100.0;
            RunSummary {
                label: run.label.clone(),
                csv: run.csv.display().to_string(),
                rows: x.len(),
                samples: x[last],
                curriculum_stages: c[3][last],
                gravity: c[4][last],
                success_rate: rate.is_finite().then_some(rate),
                stage_samples: stage_samples(x, &c[3]),
            }
        })
        .collect();
    let labels: Vec<&str> = runs.iter().map(|r| r.label.as_str()).collect();
    write_png_atomic(png, |tmp| render(&series, &labels, w, tmp))?;
    Ok(summaries)
}

/// Draws the six panels into `path`.
fn render(
    series: &[(Vec<f64>, [Vec<f64>; 6])],
    labels: &[&str],
    window: usize,
    path: &Path,
) -> Result<(), CliError> {
    let de = draw_err(path);
    let x1 = series
        .iter()
        .flat_map(|(x, _)| x.iter().copied())
        .fold(0.0_f64, f64::max);
    let xr = 0.0..if x1 > 0.0 { x1 } else { 1.0 };
    let root = BitMapBackend::new(path, COMPARE_SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(&de)?;
    let root = root
        .titled("cojump training runs", ("sans-serif", 26).into_font())
        .map_err(&de)?;
    let areas = root.split_evenly((3, 2));
    let rate_caption = format!("training success rate (last {window} iterations)");
    let specs: [(&str, &str); 6] = [
        (rate_caption.as_str(), "success rate (%)"),
        ("curriculum stages passed", "stages"),
        ("gravity", "gravity (m/s²)"),
        ("peak jumper height", "height (m)"),
        ("landing error E_xy", "error (m)"),
        ("launcher power", "power (W)"),
    ];
    for (k, (area, (caption, ylabel))) in areas.iter().zip(specs).enumerate() {
        let bottom = k >= 4;
        let pts: Vec<Vec<(f64, f64)>> = series
            .iter()
            .map(|(x, s)| {
                x.iter()
                    .zip(&s[k])
                    .filter(|(a, b)| a.is_finite() && b.is_finite())
                    .map(|(&a, &b)| (a, b))
                    .collect()
            })
            .collect();
        let refs: Vec<&[(f64, f64)]> = pts.iter().map(Vec::as_slice).collect();
        let yr = if k == 0 {
            0.0..105.0
        } else {
            y_range(&refs, true)
        };
        let mut chart = ChartBuilder::on(area)
            .margin(8)
            .caption(caption, ("sans-serif", 18).into_font())
            .x_label_area_size(if bottom { 40 } else { 22 })
            .y_label_area_size(64)
            .build_cartesian_2d(xr.clone(), yr.clone())
            .map_err(&de)?;
        // Only the first panel has a legend.
        let position = (k == 0).then(|| {
            quiet_position(
                &[Layer {
                    series: &refs,
                    y: yr,
                }],
                &xr,
                chart.plotting_area().dim_in_pixel(),
                labels,
            )
        });
        let mut mesh = chart.configure_mesh();
        mesh.x_labels(7).x_label_formatter(&sample_label);
        draw_mesh(&mut mesh, ylabel, bottom.then_some("samples"), path)?;
        for (i, p) in pts.into_iter().enumerate() {
            let colour = TAB10[i % MAX_RUNS];
            let drawn = chart
                .draw_series(LineSeries::new(p, colour.stroke_width(2)))
                .map_err(&de)?;
            if k == 0 {
                drawn.label(labels[i]).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
            }
        }
        if let Some(position) = position {
            draw_legend(&mut chart, position, path)?;
        }
    }
    root.present().map_err(&de)?;
    Ok(())
}
