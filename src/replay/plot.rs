//! PNGs of replays, drawn with plotters and the bundled font (as `train.png`):
//!
//! * [`episode_png`]: one episode over time — both base heights with Robot J's phases shaded,
//!   the reward per step of each robot, and the twelve joint torques of each robot;
//! * [`trajectories_png`]: Robot J's base trajectories of several episodes (one per target
//!   yaw and height, as the paper's figure) in 3D and seen from above, with the platforms.

use std::path::Path;

use plotters::prelude::*;

use super::Replay;
use crate::cli::CliError;
use crate::plot::{
    draw_err, draw_legend, draw_mesh, quiet_position, write_png_atomic, y_range, Layer, TAB10,
};

const LAUNCHER: RGBColor = TAB10[0];
const JUMPER: RGBColor = TAB10[3];

/// Size of [`episode_png`], pixels.
pub const EPISODE_SIZE: (u32, u32) = (1200, 1000);
/// Size of [`trajectories_png`], pixels.
pub const TRAJECTORIES_SIZE: (u32, u32) = (1500, 760);

/// A line of a panel: points, legend name, style.
type Series = (Vec<(f64, f64)>, String, ShapeStyle);

/// `[start, end)` times of each run of frames where `f` holds.
fn spans(replay: &Replay, f: impl Fn(usize) -> bool) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut start = None;
    let frames = &replay.frames;
    let dt = replay.meta.policy_dt;
    for (k, fr) in frames.iter().enumerate() {
        match (f(k), start) {
            (true, None) => start = Some(fr.t),
            (false, Some(s)) => {
                out.push((s, fr.t));
                start = None;
            }
            _ => {}
        }
    }
    if let (Some(s), Some(last)) = (start, frames.last()) {
        out.push((s, last.t + dt));
    }
    out
}

fn outcome(replay: &Replay) -> String {
    let m = &replay.meta;
    format!(
        "{}, ended: {}",
        if m.success { "success" } else { "no success" },
        m.end
    )
}

/// Writes the per-episode PNG of `replay` to `png` (atomically).
///
/// # Errors
/// A replay without frames, or drawing and writing errors.
pub fn episode_png(replay: &Replay, png: &Path) -> Result<(), CliError> {
    if replay.frames.len() < 2 {
        return Err(CliError(
            "replay: an episode plot needs at least 2 frames".into(),
        ));
    }
    write_png_atomic(png, |tmp| draw_episode(replay, tmp))
}

fn draw_episode(replay: &Replay, path: &Path) -> Result<(), CliError> {
    let de = draw_err(path);
    let m = &replay.meta;
    let frames = &replay.frames;
    let t_end = frames.last().map_or(1.0, |f| f.t).max(m.policy_dt);
    let root = BitMapBackend::new(path, EPISODE_SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(&de)?;
    let title = format!(
        "{} · {} · seed {} episode {}: {}",
        m.config,
        m.policy,
        m.seed,
        m.episode,
        outcome(replay)
    );
    let root = root
        .titled(&title, ("sans-serif", 22).into_font())
        .map_err(&de)?;
    let panels = root.split_evenly((4, 1));
    let series = |f: &dyn Fn(&super::Frame) -> f64| -> Vec<(f64, f64)> {
        frames.iter().map(|fr| (fr.t, f(fr))).collect()
    };
    // Base height = z of each robot's first body (its base).
    let nl = replay.robots[0].bodies.len();
    let hl = series(&|f| f.poses[2]);
    let hj = series(&|f| f.poses[7 * nl + 2]);
    let rl = series(&|f| f.reward[0]);
    let rj = series(&|f| f.reward[1]);
    let settle = m.settle_steps as f64 * m.policy_dt;
    let flight = spans(replay, |k| frames[k].phase[1] == 1);
    let landing = spans(replay, |k| frames[k].phase[1] == 2);

    let leg_colours = [TAB10[0], TAB10[1], TAB10[2], TAB10[4]];
    let joint_names = ["hip", "thigh", "calf"];
    for (i, area) in panels.iter().enumerate() {
        let last = i == 3;
        let (caption, ylabel, lines): (String, &str, Vec<Series>) = match i {
            0 => (
                "base heights (shaded: settling grey, Robot J in flight orange, landed green)"
                    .into(),
                "height (m)",
                vec![
                    (hl.clone(), "Robot L base".into(), LAUNCHER.stroke_width(2)),
                    (hj.clone(), "Robot J base".into(), JUMPER.stroke_width(2)),
                    (
                        vec![
                            (0.0, replay.scene.success_height),
                            (t_end, replay.scene.success_height),
                        ],
                        "success height".into(),
                        BLACK.mix(0.5).stroke_width(1),
                    ),
                ],
            ),
            1 => (
                "reward per step".into(),
                "reward",
                vec![
                    (rl.clone(), "Robot L".into(), LAUNCHER.stroke_width(2)),
                    (rj.clone(), "Robot J".into(), JUMPER.stroke_width(2)),
                ],
            ),
            _ => {
                let r = i - 2;
                let who = if r == 0 { "Robot L" } else { "Robot J" };
                let lines = (0..12)
                    .map(|s| {
                        let pts = series(&|f| f.tau[12 * r + s]);
                        let style = leg_colours[s / 3]
                            .mix([1.0, 0.7, 0.45][s % 3])
                            .stroke_width(1);
                        let name =
                            format!("{} {}", ["FL", "FR", "RL", "RR"][s / 3], joint_names[s % 3]);
                        (pts, name, style)
                    })
                    .collect();
                (
                    format!(
                        "{who} ({}) joint torques: FL blue, FR orange, RL green, RR purple; \
                             hip dark, thigh, calf light",
                        replay.robots[r].model
                    ),
                    "torque (N·m)",
                    lines,
                )
            }
        };
        let ys: Vec<&[(f64, f64)]> = lines.iter().map(|l| l.0.as_slice()).collect();
        let yr = y_range(&ys, i != 0);
        let mut chart = ChartBuilder::on(area)
            .margin(6)
            .caption(caption, ("sans-serif", 16).into_font())
            .x_label_area_size(if last { 40 } else { 22 })
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..t_end, yr.clone())
            .map_err(&de)?;
        // Shading first, under the grid and the lines.
        let shade = |a: f64, b: f64, c: RGBColor| {
            Rectangle::new([(a, yr.start), (b, yr.end)], c.mix(0.18).filled())
        };
        let mut bands = vec![shade(0.0, settle, RGBColor(120, 120, 120))];
        bands.extend(flight.iter().map(|&(a, b)| shade(a, b, TAB10[1])));
        bands.extend(landing.iter().map(|&(a, b)| shade(a, b, TAB10[2])));
        chart.draw_series(bands).map_err(&de)?;
        // Panels of more than four lines (the joint torques) say in their caption which is which.
        let position = (lines.len() <= 4).then(|| {
            let labels: Vec<&str> = lines.iter().map(|l| l.1.as_str()).collect();
            quiet_position(
                &[Layer {
                    series: &ys,
                    y: yr.clone(),
                }],
                &(0.0..t_end),
                chart.plotting_area().dim_in_pixel(),
                &labels,
            )
        });
        let mut mesh = chart.configure_mesh();
        mesh.x_labels(10);
        draw_mesh(&mut mesh, ylabel, last.then_some("time (s)"), path)?;
        let legend = position.is_some();
        for (pts, name, style) in lines {
            let series = chart
                .draw_series(LineSeries::new(pts, style))
                .map_err(&de)?;
            if legend {
                series
                    .label(name)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], style));
            }
        }
        if let Some(position) = position {
            draw_legend(&mut chart, position, path)?;
        }
    }
    root.present().map_err(&de)?;
    Ok(())
}

/// One trajectory of [`trajectories_png`]: a legend label and its replay.
pub struct Trajectory<'a> {
    /// Legend text.
    pub label: String,
    /// The episode.
    pub replay: &'a Replay,
}

/// Robot J's base positions of a replay.
fn jumper_path(replay: &Replay) -> Vec<(f64, f64, f64)> {
    let nl = replay.robots[0].bodies.len();
    replay
        .frames
        .iter()
        .map(|f| {
            let p = &f.poses[7 * nl..7 * nl + 3];
            (p[0], p[1], p[2])
        })
        .collect()
}

/// The platform's top outline (closed), world.
fn platform_outline(replay: &Replay) -> Vec<(f64, f64, f64)> {
    let s = &replay.scene;
    let (c, sz) = (s.platform_center, s.platform_size);
    let (sy, cy) = s.platform_yaw.sin_cos();
    let top = c[2] + 0.5 * sz[2];
    [
        (-1.0, -1.0),
        (1.0, -1.0),
        (1.0, 1.0),
        (-1.0, 1.0),
        (-1.0, -1.0),
    ]
    .iter()
    .map(|&(a, b)| {
        let (x, y) = (0.5 * sz[0] * a, 0.5 * sz[1] * b);
        (c[0] + cy * x - sy * y, c[1] + sy * x + cy * y, top)
    })
    .collect()
}

/// Writes Robot J's base trajectories of `runs` (3D, and from above) with their platforms to
/// `png` (atomically).
///
/// # Errors
/// No runs, or drawing and writing errors.
pub fn trajectories_png(runs: &[Trajectory<'_>], title: &str, png: &Path) -> Result<(), CliError> {
    if runs.is_empty() {
        return Err(CliError("trajectories: no episodes to draw".into()));
    }
    write_png_atomic(png, |tmp| draw_trajectories(runs, title, tmp))
}

fn draw_trajectories(runs: &[Trajectory<'_>], title: &str, path: &Path) -> Result<(), CliError> {
    let de = draw_err(path);
    let paths: Vec<Vec<(f64, f64, f64)>> = runs.iter().map(|r| jumper_path(r.replay)).collect();
    let outlines: Vec<Vec<(f64, f64, f64)>> =
        runs.iter().map(|r| platform_outline(r.replay)).collect();
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in paths.iter().chain(&outlines).flatten() {
        for (k, v) in [p.0, p.1, p.2].into_iter().enumerate() {
            if v.is_finite() {
                lo[k] = lo[k].min(v);
                hi[k] = hi[k].max(v);
            }
        }
    }
    lo[2] = 0.0;
    let pad = |k: usize| 0.05 * (hi[k] - lo[k]).max(0.5);
    let r = |k: usize| (lo[k] - pad(k))..(hi[k] + pad(k));
    let palette = [3, 0, 2, 4, 1, 5, 6, 9].map(|k| TAB10[k]);
    let root = BitMapBackend::new(path, TRAJECTORIES_SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(&de)?;
    let root = root
        .titled(title, ("sans-serif", 22).into_font())
        .map_err(&de)?;
    let (legend, root) = root.split_vertically(26 * runs.len().div_ceil(4) as u32 + 8);
    // One legend for both views, in rows of four under the title.
    for (k, run) in runs.iter().enumerate() {
        let c = palette[k % palette.len()];
        let (x, y) = (
            20 + (TRAJECTORIES_SIZE.0 as i32 - 40) / 4 * (k % 4) as i32,
            14 + 26 * (k / 4) as i32,
        );
        legend
            .draw(&PathElement::new(
                vec![(x, y), (x + 24, y)],
                c.stroke_width(3),
            ))
            .map_err(&de)?;
        legend
            .draw(&Text::new(
                run.label.clone(),
                (x + 32, y - 8),
                ("sans-serif", 15).into_font(),
            ))
            .map_err(&de)?;
    }
    let (left, right) = root.split_horizontally(TRAJECTORIES_SIZE.0 * 11 / 20);

    // 3D: plotters' y axis is up, so world (x, y, z) is drawn as (x, z, y).
    let mut chart = ChartBuilder::on(&left)
        .margin(10)
        .caption(
            "Robot J's base in 3D (x forward, z up; m)",
            ("sans-serif", 16).into_font(),
        )
        .build_cartesian_3d(r(0), r(2), r(1))
        .map_err(&de)?;
    chart.with_projection(|mut p| {
        p.yaw = 0.75;
        p.pitch = 0.35;
        p.scale = 0.85;
        p.into_matrix()
    });
    chart
        .configure_axes()
        .label_style(("sans-serif", 12).into_font())
        .light_grid_style(BLACK.mix(0.1))
        .max_light_lines(4)
        .draw()
        .map_err(&de)?;
    for (k, (pts, outline)) in paths.iter().zip(&outlines).enumerate() {
        let c = palette[k % palette.len()];
        chart
            .draw_series(LineSeries::new(
                outline.iter().map(|&(x, y, z)| (x, z, y)),
                c.mix(0.6).stroke_width(1),
            ))
            .map_err(&de)?;
        chart
            .draw_series(LineSeries::new(
                pts.iter().map(|&(x, y, z)| (x, z, y)),
                c.stroke_width(2),
            ))
            .map_err(&de)?;
    }

    // From above, equal scales.
    let span = (hi[0] - lo[0]).max(hi[1] - lo[1]) * 0.5 + 0.2;
    let (cx, cy) = (0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]));
    let mut top = ChartBuilder::on(&right)
        .margin(10)
        .caption(
            "from above (platform outlines; m)",
            ("sans-serif", 16).into_font(),
        )
        .x_label_area_size(36)
        .y_label_area_size(50)
        .build_cartesian_2d((cx - span)..(cx + span), (cy - span)..(cy + span))
        .map_err(&de)?;
    top.configure_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .label_style(("sans-serif", 12).into_font())
        .draw()
        .map_err(&de)?;
    for (k, (pts, outline)) in paths.iter().zip(&outlines).enumerate() {
        let c = palette[k % palette.len()];
        top.draw_series(LineSeries::new(
            outline.iter().map(|&(x, y, _)| (x, y)),
            c.mix(0.6).stroke_width(1),
        ))
        .map_err(&de)?;
        top.draw_series(LineSeries::new(
            pts.iter().map(|&(x, y, _)| (x, y)),
            c.stroke_width(2),
        ))
        .map_err(&de)?;
        if let Some(&(x, y, _)) = pts.last() {
            top.draw_series([Circle::new((x, y), 4, c.filled())])
                .map_err(&de)?;
        }
    }
    root.present().map_err(&de)?;
    Ok(())
}
