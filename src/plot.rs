//! Training curves: `train.csv` (written by `cojump train`) drawn as a PNG.
//!
//! Five panels share the x axis (samples): mean reward per step of both robots, success rate
//! and peak jumper height, the gravity curriculum and its stage count, the policy std and KL of
//! both agents, and how the episodes failed (the outcome shares and the landing offset along
//! the jump, episode-weighted over a trailing window; a log without those columns leaves the
//! panel empty). From 100 iterations on, the reward, the success rate and the KL are drawn
//! as trailing means over a fiftieth of the log (at most 50 iterations; the success rate's
//! weighted by `rollout_episodes`, unweighted in a log without it), the reward and the
//! success rate over their faint per-iteration values. Text is drawn with a bundled DejaVu
//! Sans (`assets/`), so no system font libraries are needed. Empty or non-finite CSV fields
//! are skipped.

use std::path::Path;
use std::sync::OnceLock;

use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

use crate::cli::CliError;

pub mod compare;

use compare::trailing_mean;

/// Width and height of the PNG, pixels.
pub const PLOT_SIZE: (u32, u32) = (1200, 1100);

/// matplotlib's `tab10` colours (blue, orange, green, red, purple, brown, pink, grey, olive,
/// cyan), the one palette of every plot.
pub(crate) const TAB10: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// DejaVu Sans (Bitstream Vera license, `assets/DejaVuSans-LICENSE.txt`).
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// The columns the plot reads.
const COLUMNS: [&str; 11] = [
    "samples",
    "agent0_mean_reward",
    "agent1_mean_reward",
    "success_rate",
    "peak_jumper_height",
    "gravity",
    "curriculum_stages",
    "agent0_std",
    "agent1_std",
    "agent0_kl",
    "agent1_kl",
];

/// The outcome columns of the last panel (logs written before them lack them) and their
/// labels; `rollout_episodes` weights them.
const OUTCOMES: [(&str, &str); 6] = [
    ("outcome_missed_short", "missed short"),
    ("outcome_missed_long", "missed long"),
    ("outcome_missed_wide", "missed wide"),
    ("outcome_landed_failed", "on target, failed"),
    ("outcome_no_landing", "no landing"),
    ("outcome_no_jump", "no jump"),
];

/// A CSV column's values, `None` where the header lacks it.
type Column = Option<Vec<f64>>;

/// Iterations in the outcome panel's trailing window (one iteration finishes ~20–60 episodes).
const OUTCOME_WINDOW: usize = 50;

/// Iterations in the trailing means drawn over the per-iteration reward, success and KL: a
/// fiftieth of the log, 1 to [`OUTCOME_WINDOW`]. One iteration's success rate is a share of
/// its ~20–60 episodes (±10 points of binomial noise), so over thousands of iterations the raw
/// line is a band that hides its own trend; a short log is drawn as it is.
fn smoothing_window(rows: usize) -> usize {
    (rows / 50).clamp(1, OUTCOME_WINDOW)
}

fn register() -> Result<(), CliError> {
    static DONE: OnceLock<Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        register_font("sans-serif", FontStyle::Normal, FONT)
            .map_err(|_| "bundled font DejaVuSans.ttf: invalid font".to_string())
    })
    .clone()
    .map_err(CliError)
}

/// The CSV's needed columns, one `Vec` per entry of [`COLUMNS`] (NaN marks an empty field),
/// and the outcome panel's optional ones: `rollout_episodes`, `landing_along`, then
/// [`OUTCOMES`]' (`None` where the log lacks one).
fn read_columns(csv: &Path) -> Result<(Vec<Vec<f64>>, Vec<Column>), CliError> {
    let text =
        std::fs::read_to_string(csv).map_err(|e| CliError(format!("{}: {e}", csv.display())))?;
    let names: Vec<&str> = COLUMNS
        .iter()
        .copied()
        .chain(["rollout_episodes", "landing_along"])
        .chain(OUTCOMES.iter().map(|o| o.0))
        .collect();
    let mut cols = parse_columns(&text, &names, csv)?;
    let optional = cols.split_off(COLUMNS.len());
    Ok((required(cols, &COLUMNS, csv)?, optional))
}

/// The CSV's columns named `columns` (the first must be `samples`), one `Vec` each; NaN marks
/// an empty field. A missing file or column, or fewer than 2 rows with `samples`, is an error
/// naming the file.
pub(crate) fn read_named_columns(csv: &Path, columns: &[&str]) -> Result<Vec<Vec<f64>>, CliError> {
    let text =
        std::fs::read_to_string(csv).map_err(|e| CliError(format!("{}: {e}", csv.display())))?;
    required(parse_columns(&text, columns, csv)?, columns, csv)
}

/// `cols` (named `names`, the first `samples`) all present and at least 2 rows with a finite
/// `samples`, or an error naming the file and the first missing column.
fn required(cols: Vec<Column>, names: &[&str], csv: &Path) -> Result<Vec<Vec<f64>>, CliError> {
    let cols = cols
        .into_iter()
        .zip(names)
        .map(|(c, name)| {
            c.ok_or_else(|| CliError(format!("{}: missing column `{name}`", csv.display())))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let rows = cols[0].iter().filter(|x| x.is_finite()).count();
    if rows < 2 {
        return Err(CliError(format!(
            "{}: {rows} data row(s) with `samples`; a plot needs at least 2",
            csv.display()
        )));
    }
    Ok(cols)
}

/// `text`'s columns named `columns`, `None` for one the header lacks; NaN marks an empty
/// field. Only an empty file is an error.
fn parse_columns(text: &str, columns: &[&str], csv: &Path) -> Result<Vec<Column>, CliError> {
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<&str> = lines
        .next()
        .ok_or_else(|| CliError(format!("{}: empty CSV (no header)", csv.display())))?
        .split(',')
        .map(str::trim)
        .collect();
    // The first column of a name wins (older `train.csv` files repeat `iteration`).
    let idx: Vec<Option<usize>> = columns
        .iter()
        .map(|c| header.iter().position(|h| h == c))
        .collect();
    let mut cols: Vec<Column> = idx.iter().map(|i| i.map(|_| Vec::new())).collect();
    for line in lines {
        let fields: Vec<&str> = line.split(',').collect();
        for (col, i) in cols.iter_mut().zip(&idx) {
            if let (Some(col), Some(i)) = (col, i) {
                let v = fields
                    .get(*i)
                    .and_then(|f| f.trim().parse::<f64>().ok())
                    .unwrap_or(f64::NAN);
                col.push(v);
            }
        }
    }
    Ok(cols)
}

/// `(x, y)` points where both are finite, `y` scaled by `scale`.
fn points(x: &[f64], y: &[f64], scale: f64) -> Vec<(f64, f64)> {
    x.iter()
        .zip(y)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(&a, &b)| (a, b * scale))
        .collect()
}

/// A padded `min..max` over the series' y values (`0..1` when there are none).
pub(crate) fn y_range(series: &[&[(f64, f64)]], include_zero: bool) -> std::ops::Range<f64> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in series {
        for &(_, y) in s.iter() {
            lo = lo.min(y);
            hi = hi.max(y);
        }
    }
    if !lo.is_finite() {
        return 0.0..1.0;
    }
    if include_zero {
        lo = lo.min(0.0);
        hi = hi.max(0.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1.0)
    };
    (lo - pad)..(hi + pad)
}

/// A sample count as an axis label: `1.5M`, `250k`, `2.0G`.
pub(crate) fn sample_label(v: &f64) -> String {
    let a = v.abs();
    if a >= 1e9 {
        format!("{:.1}G", v / 1e9)
    } else if a >= 1e6 {
        format!("{:.1}M", v / 1e6)
    } else if a >= 1e3 {
        format!("{:.0}k", v / 1e3)
    } else {
        format!("{v:.0}")
    }
}

pub(crate) fn draw_err<E: std::fmt::Display>(png: &Path) -> impl Fn(E) -> CliError + '_ {
    move |e| CliError(format!("{}: drawing: {e}", png.display()))
}

/// A panel's axis: `f64` values.
type F64 = plotters::coord::types::RangedCoordf64;

/// Draws a panel's grid and axes: five y labels, `ylabel`, and `xlabel` (the bottom panel's)
/// under the x axis, in the plots' fonts; the caller has set the x labels.
pub(crate) fn draw_mesh<DB: DrawingBackend>(
    mesh: &mut plotters::chart::MeshStyle<'_, '_, F64, F64, DB>,
    ylabel: &str,
    xlabel: Option<&str>,
    png: &Path,
) -> Result<(), CliError> {
    mesh.y_labels(5)
        .y_desc(ylabel)
        .label_style(("sans-serif", 13).into_font())
        .axis_desc_style(("sans-serif", 14).into_font());
    if let Some(x) = xlabel {
        mesh.x_desc(x);
    }
    mesh.draw().map_err(draw_err(png))
}

/// The series of one y axis and that axis' range: what a legend box could hide.
pub(crate) struct Layer<'a> {
    /// Every line drawn against this axis.
    pub series: &'a [&'a [(f64, f64)]],
    /// The axis' range (data units).
    pub y: std::ops::Range<f64>,
}

/// The legend position, of plotters' nine, whose box hides the fewest data points of `layers`
/// over the x range `x`, in a plotting area of `plot_px` pixels, for a legend of `labels`.
/// Ties go to the corners first (upper left, upper right, lower left, lower right), so a
/// panel with room everywhere keeps the upper left of every plot.
pub(crate) fn quiet_position(
    layers: &[Layer],
    x: &std::ops::Range<f64>,
    plot_px: (u32, u32),
    labels: &[&str],
) -> SeriesLabelPosition {
    use SeriesLabelPosition::*;
    // The legend box at 13 px text: ~18 px a row, ~6 px a character beside a 40 px marker
    // column (measured on the PNGs this module draws).
    let chars = labels.iter().map(|l| l.chars().count()).max().unwrap_or(0);
    let w = ((40.0 + 6.2 * chars as f64) / f64::from(plot_px.0.max(1))).min(1.0);
    let h = ((8.0 + 18.0 * labels.len() as f64) / f64::from(plot_px.1.max(1))).min(1.0);
    let span = |r: &std::ops::Range<f64>| {
        if r.end > r.start {
            r.end - r.start
        } else {
            1.0
        }
    };
    let (x0, xs) = (x.start, span(x));
    // Box extents in [0, 1] of the plotting area, y upwards.
    let along = |k: usize, size: f64| match k {
        0 => (0.0, size),
        1 => (0.5 - size / 2.0, 0.5 + size / 2.0),
        _ => (1.0 - size, 1.0),
    };
    // (position, column 0/1/2 left to right, row 0/1/2 bottom to top), in tie-break order.
    let candidates = [
        (UpperLeft, 0, 2),
        (UpperRight, 2, 2),
        (LowerLeft, 0, 0),
        (LowerRight, 2, 0),
        (UpperMiddle, 1, 2),
        (LowerMiddle, 1, 0),
        (MiddleLeft, 0, 1),
        (MiddleRight, 2, 1),
        (MiddleMiddle, 1, 1),
    ];
    let mut best = (UpperLeft, usize::MAX);
    for (pos, col, row) in candidates {
        let ((bx0, bx1), (by0, by1)) = (along(col, w), along(row, h));
        let mut hidden = 0;
        for layer in layers {
            let (y0, ys) = (layer.y.start, span(&layer.y));
            for s in layer.series {
                hidden += s
                    .iter()
                    .filter(|&&(px, py)| {
                        let (u, v) = ((px - x0) / xs, (py - y0) / ys);
                        (bx0..=bx1).contains(&u) && (by0..=by1).contains(&v)
                    })
                    .count();
            }
        }
        if hidden < best.1 {
            best = (pos, hidden);
        }
    }
    best.0
}

/// Draws `chart`'s series legend at `position` in the one style of every plot (on a light
/// box; [`quiet_position`] chooses where it hides least).
pub(crate) fn draw_legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
    png: &Path,
) -> Result<(), CliError> {
    chart
        .configure_series_labels()
        .position(position)
        .label_font(("sans-serif", 13).into_font())
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(draw_err(png))
}

/// Reads `csv` (a `cojump train` log) and writes a training-curve PNG to `png` ([`PLOT_SIZE`],
/// 5 panels over samples: mean reward per step, success rate & peak jumper height, gravity &
/// curriculum stages, policy std & KL, the failed episodes' outcomes & landing offset).
///
/// The PNG is rendered to a temporary file in the same folder and renamed, so a reader never
/// sees a half-written image. A missing file, a missing column or fewer than 2 data rows is an
/// error naming the problem.
pub fn plot_training_csv(csv: &Path, png: &Path) -> Result<(), CliError> {
    let (cols, optional) = read_columns(csv)?;
    let x = &cols[0];
    let title = format!(
        "cojump training: {}",
        csv.parent()
            .and_then(|p| p.file_name())
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| csv.display().to_string())
    );

    write_png_atomic(png, |tmp| render(x, &cols, &optional, &title, tmp))
}

/// Runs `draw` on a temporary `.png` path next to `png`, then renames it to `png` (removing
/// it on failure), so that a reader never sees a half-written image.
pub(crate) fn write_png_atomic(
    png: &Path,
    draw: impl FnOnce(&Path) -> Result<(), CliError>,
) -> Result<(), CliError> {
    register()?;
    if png
        .extension()
        .is_none_or(|e| !e.eq_ignore_ascii_case("png"))
    {
        return Err(CliError(format!(
            "{}: a PNG must end in .png",
            png.display()
        )));
    }
    crate::cli::sim::produce_atomic(png, draw)
}

/// Draws the five panels into `path`.
fn render(
    x: &[f64],
    cols: &[Vec<f64>],
    optional: &[Column],
    title: &str,
    path: &Path,
) -> Result<(), CliError> {
    let de = draw_err(path);
    let (x0, x1) = x
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let xr = if x1 > x0 { x0..x1 } else { x0..x0 + 1.0 };
    let xlabel = sample_label;

    let root = BitMapBackend::new(path, PLOT_SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(&de)?;
    let root = root
        .titled(title, ("sans-serif", 26).into_font())
        .map_err(&de)?;
    let panels = root.split_evenly((5, 1));

    let [launcher, orange, green, jumper, purple, brown, pink, grey, olive, cyan] = TAB10;
    type Series = (Vec<(f64, f64)>, &'static str, RGBColor);
    // (caption, left y label, left series, right y label, right series, the left series'
    // per-iteration values drawn faint beneath them)
    type Panel = (
        String,
        &'static str,
        Vec<Series>,
        &'static str,
        Vec<Series>,
        Vec<(Vec<(f64, f64)>, RGBColor)>,
    );
    // Outcome shares of the window's episodes (%), and the landing offset along the jump.
    let (episodes, along, shares) = (&optional[0], &optional[1], &optional[2..]);
    let windowed =
        |y: &[f64], w: &[f64], scale: f64| points(x, &trailing_mean(y, w, OUTCOME_WINDOW), scale);
    // The per-iteration curves' trailing means: the success rate weighted by the iteration's
    // episodes (the share of the window's episodes), the rest by iteration.
    let n = smoothing_window(x.len());
    let ones = vec![1.0; x.len()];
    let smooth = |y: &[f64], w: &[f64], scale: f64| points(x, &trailing_mean(y, w, n), scale);
    let success_w = episodes.as_deref().unwrap_or(&ones);
    let faint = |y: &[f64], scale: f64, colour: RGBColor| {
        if n > 1 {
            vec![(points(x, y, scale), colour)]
        } else {
            vec![]
        }
    };
    let note = |what: &str| {
        if n > 1 {
            format!(" ({what}: faint each iteration, bold the trailing mean of {n})")
        } else {
            String::new()
        }
    };
    let mut outcome_series: Vec<Series> = Vec::new();
    let mut offset_series: Vec<Series> = Vec::new();
    if let Some(w) = episodes {
        let colours = [jumper, orange, pink, purple, grey, olive];
        for ((col, (_, label)), colour) in shares.iter().zip(OUTCOMES).zip(colours) {
            if let Some(y) = col {
                outcome_series.push((windowed(y, w, 100.0), label, colour));
            }
        }
        if let Some(y) = along {
            offset_series.push((
                windowed(y, w, 1.0),
                "landing offset along, m (> 0: long; right axis)",
                cyan,
            ));
        }
    }
    let outcome_caption = if outcome_series.is_empty() {
        "how episodes failed (this log has no outcome columns)".to_string()
    } else {
        format!(
            "how episodes failed (share of the episodes of the last {OUTCOME_WINDOW} iterations)"
        )
    };
    let panels_spec: [Panel; 5] = [
        (
            format!("mean reward per step{}", note("reward")),
            "reward / step",
            vec![
                (smooth(&cols[1], &ones, 1.0), "launcher (agent0)", launcher),
                (smooth(&cols[2], &ones, 1.0), "jumper (agent1)", jumper),
            ],
            "",
            vec![],
            [faint(&cols[1], 1.0, launcher), faint(&cols[2], 1.0, jumper)].concat(),
        ),
        (
            format!("success rate and peak jumper height{}", note("success")),
            "success rate (%)",
            vec![(
                smooth(&cols[3], success_w, 100.0),
                "success rate (%)",
                green,
            )],
            "peak jumper height (m)",
            vec![(points(x, &cols[4], 1.0), "peak jumper height (m)", purple)],
            faint(&cols[3], 100.0, green),
        ),
        (
            "curriculum".to_string(),
            "gravity (m/s²)",
            vec![(points(x, &cols[5], 1.0), "gravity (m/s²)", orange)],
            "curriculum stages",
            vec![(points(x, &cols[6], 1.0), "curriculum stages", brown)],
            vec![],
        ),
        (
            if n > 1 {
                format!("policy std and KL (KL: the trailing mean of {n} iterations)")
            } else {
                "policy std and KL".to_string()
            },
            "policy std",
            vec![
                (points(x, &cols[7], 1.0), "std launcher", launcher),
                (points(x, &cols[8], 1.0), "std jumper", jumper),
            ],
            "KL",
            vec![
                (
                    smooth(&cols[9], &ones, 1.0),
                    "KL launcher (thin, right axis)",
                    launcher,
                ),
                (
                    smooth(&cols[10], &ones, 1.0),
                    "KL jumper (thin, right axis)",
                    jumper,
                ),
            ],
            vec![],
        ),
        (
            outcome_caption,
            "episodes (%)",
            outcome_series,
            "landing offset (m)",
            offset_series,
            vec![],
        ),
    ];

    for (i, (area, (caption, ylabel, prim, ylabel2, sec, raw))) in
        panels.iter().zip(panels_spec).enumerate()
    {
        let last = i == panels.len() - 1;
        let pr: Vec<&[(f64, f64)]> = prim.iter().map(|s| s.0.as_slice()).collect();
        let sr: Vec<&[(f64, f64)]> = sec.iter().map(|s| s.0.as_slice()).collect();
        // The faint values set the range too (drawn, they must fit); the legend avoids only
        // the bold lines, which a faint band under it would otherwise leave nowhere to go.
        let pr_all: Vec<&[(f64, f64)]> = pr
            .iter()
            .copied()
            .chain(raw.iter().map(|r| r.0.as_slice()))
            .collect();
        let yr = if i == 1 {
            0.0..105.0
        } else {
            y_range(&pr_all, i == 2 || last)
        };
        let yr2 = y_range(&sr, true);
        let mut chart = ChartBuilder::on(area)
            .margin(6)
            .caption(caption, ("sans-serif", 18).into_font())
            .x_label_area_size(if last { 40 } else { 22 })
            .y_label_area_size(70)
            .right_y_label_area_size(if sec.is_empty() { 10 } else { 70 })
            .build_cartesian_2d(xr.clone(), yr.clone())
            .map_err(&de)?
            .set_secondary_coord(xr.clone(), yr2.clone());
        let labels: Vec<&str> = prim.iter().chain(&sec).map(|s| s.1).collect();
        let position = quiet_position(
            &[
                Layer {
                    series: &pr,
                    y: yr.clone(),
                },
                Layer {
                    series: &sr,
                    y: yr2.clone(),
                },
            ],
            &xr,
            chart.plotting_area().dim_in_pixel(),
            &labels,
        );
        let mut mesh = chart.configure_mesh();
        mesh.x_labels(8).x_label_formatter(&xlabel);
        draw_mesh(&mut mesh, ylabel, last.then_some("samples"), path)?;
        if !sec.is_empty() {
            chart
                .configure_secondary_axes()
                .y_labels(5)
                .y_desc(ylabel2)
                .label_style(("sans-serif", 13).into_font())
                .axis_desc_style(("sans-serif", 14).into_font())
                .draw()
                .map_err(&de)?;
        }
        for (pts, colour) in raw {
            chart
                .draw_series(LineSeries::new(pts, colour.mix(0.25).stroke_width(1)))
                .map_err(&de)?;
        }
        for (pts, name, colour) in prim {
            chart
                .draw_series(LineSeries::new(pts, colour.stroke_width(2)))
                .map_err(&de)?
                .label(name)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
        }
        for (pts, name, colour) in sec {
            // Right-axis series: thin and lighter than the left-axis ones, but for the landing
            // offset, the outcome panel's one line of its kind.
            let style = colour
                .mix(if i == 3 { 0.55 } else { 1.0 })
                .stroke_width(if last { 2 } else { 1 });
            chart
                .draw_secondary_series(LineSeries::new(pts, style))
                .map_err(&de)?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        }
        draw_legend(&mut chart, position, path)?;
    }
    root.present().map_err(&de)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{quiet_position, trailing_mean, Layer};
    use plotters::prelude::SeriesLabelPosition as P;

    fn line(from: f64, to: f64) -> Vec<(f64, f64)> {
        (0..=100)
            .map(|k| {
                let t = f64::from(k) / 100.0;
                (t, from + (to - from) * t)
            })
            .collect()
    }

    #[test]
    fn the_legend_goes_where_it_hides_the_fewest_points() {
        let px = (1000, 200);
        let labels = ["a series", "another"];
        let at = |series: &[&[(f64, f64)]], other: &[&[(f64, f64)]]| {
            quiet_position(
                &[
                    Layer {
                        series,
                        y: 0.0..1.0,
                    },
                    Layer {
                        series: other,
                        y: -1.0..1.0,
                    },
                ],
                &(0.0..1.0),
                px,
                &labels,
            )
        };
        // A rising line leaves the upper left empty, the first choice.
        assert!(matches!(at(&[&line(0.0, 1.0)], &[]), P::UpperLeft));
        // A falling one crosses it; the upper right is empty.
        assert!(matches!(at(&[&line(1.0, 0.0)], &[]), P::UpperRight));
        // A line along the top leaves the lower corners; one along the bottom of the second
        // axis (its range −1..1, so −0.95 is at the bottom) then leaves the middle.
        let top = line(0.95, 0.95);
        assert!(matches!(at(&[&top], &[]), P::LowerLeft));
        assert!(matches!(at(&[&top], &[&line(-0.95, -0.95)]), P::MiddleLeft));
        // Points outside the x range hide nothing.
        let shifted: Vec<(f64, f64)> = line(1.0, 0.0).iter().map(|&(x, y)| (x + 5.0, y)).collect();
        assert!(matches!(at(&[&shifted], &[]), P::UpperLeft));
    }

    #[test]
    fn trailing_mean_is_the_share_of_the_window_s_episodes() {
        // Shares 0.5 of 10 episodes, 0 of 30, 1.0 of 10: the window of two rows ending at row 1
        // holds 5 of 40 episodes; the one ending at row 2, 10 of 40.
        let y = [0.5, 0.0, 1.0, f64::NAN, 0.2];
        let w = [10.0, 30.0, 10.0, 0.0, 5.0];
        let m = trailing_mean(&y, &w, 2);
        assert_eq!(m[0], 0.5);
        assert!((m[1] - 5.0 / 40.0).abs() < 1e-12);
        assert!((m[2] - 10.0 / 40.0).abs() < 1e-12);
        // A row without episodes adds nothing; the window ending at row 3 holds row 2 alone.
        assert!((m[3] - 1.0).abs() < 1e-12);
        assert!((m[4] - 0.2).abs() < 1e-12);
        // No row with episodes in the window: no value.
        let m = trailing_mean(&[0.3, f64::NAN, f64::NAN], &[4.0, 0.0, f64::NAN], 1);
        assert_eq!(m[0], 0.3);
        assert!(m[1].is_nan() && m[2].is_nan());
        // A window longer than the log is the running share.
        let m = trailing_mean(&[1.0, 0.0, 0.0], &[1.0, 1.0, 2.0], 100);
        assert!((m[2] - 0.25).abs() < 1e-12);
    }
}
