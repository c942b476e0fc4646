//! Figures, as SVG: the paper's Fig. 2 (the gait) and Fig. 3 (RK4 convergence), and the gait's
//! angles, rates, ground reaction and swing-foot height over one step.
//!
//! Only plotters' SVG backend is used, with its built-in text layout (no font files): the SVG
//! holds `<text>` elements that the viewer renders. Approximate (f64) data only.

use crate::flow::taylor::WalkerSeries;
use crate::models::gomes_ruina::{self as model, Params, State};
use crate::studies::convergence::ConvergenceStudy;
use crate::studies::search::{self, SearchError, TaylorControl, Trajectory};
use plotters::prelude::*;
use std::path::Path;
use thiserror::Error;

pub use crate::pictures::branch_plot::branch_figure;

/// A figure could not be drawn or written.
#[derive(Debug, Error)]
#[error("cannot draw {path}: {message}")]
pub struct PlotError {
    pub path: String,
    pub message: String,
}

pub(crate) type DrawResult = Result<(), Box<dyn std::error::Error>>;

pub(crate) fn finish(path: &Path, r: DrawResult) -> Result<(), PlotError> {
    r.map_err(|e| PlotError {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

pub(crate) const STANCE: RGBColor = RGBColor(31, 90, 180);
pub(crate) const SWING: RGBColor = RGBColor(220, 100, 20);
pub(crate) const TORSO: RGBColor = RGBColor(30, 140, 60);
pub(crate) const PULL: RGBColor = RGBColor(230, 60, 60);
pub(crate) const GREY: RGBColor = RGBColor(120, 120, 120);
pub(crate) const FONT: &str = "sans-serif";

/// The gait sampled evenly in time over one full step `[0, 2 t*]`.
#[derive(Clone, Debug)]
pub struct GaitSamples {
    pub params: Params<f64>,
    /// The root `(half_phi, torso_rate)`.
    pub root: [f64; 2],
    /// `t*`, the time of midstance.
    pub half_period: f64,
    pub t: Vec<f64>,
    /// States `(θ1, θ2, ψ, θ̇1, θ̇2, ψ̇)`, `ψ = θ3 − π`.
    pub x: Vec<State<f64>>,
    /// Ground reaction `(F_x, F_y)` on the stance foot.
    pub force: Vec<[f64; 2]>,
    /// Swing-foot height.
    pub foot_height: Vec<f64>,
    /// Time intervals in which the normal force `F_y` is negative (edges interpolated).
    pub pull_intervals: Vec<[f64; 2]>,
    /// The dense trajectory the samples come from.
    pub trajectory: Trajectory,
}

impl GaitSamples {
    /// Integrate the full step from the symmetric state of `root` (f64 Taylor) and sample it at
    /// `n ≥ 2` evenly spaced times.
    pub fn compute(
        ws: &WalkerSeries,
        p: &Params<f64>,
        root: [f64; 2],
        half_period: f64,
        n: usize,
    ) -> Result<Self, SearchError> {
        let n = n.max(2);
        let period = 2.0 * half_period;
        let x0 = model::symmetric_initial_state(root[0], root[1]);
        let traj = search::integrate_for(ws, p, &x0, period, &TaylorControl::default())?;
        let t: Vec<f64> = (0..n).map(|i| period * i as f64 / (n - 1) as f64).collect();
        let x: Vec<State<f64>> = t.iter().map(|&s| traj.state_at(s)).collect();
        let force: Vec<[f64; 2]> = x.iter().map(|s| model::ground_reaction(p, s)).collect();
        let foot_height = x.iter().map(|s| model::swing_foot_height(p, s)).collect();
        let fy: Vec<f64> = force.iter().map(|f| f[1]).collect();
        let pull_intervals = negative_stretches(&t, &fy);
        Ok(GaitSamples {
            params: p.clone(),
            root,
            half_period,
            t,
            x,
            force,
            foot_height,
            pull_intervals,
            trajectory: traj,
        })
    }

    /// The state at any time of the step.
    pub fn state_at(&self, t: f64) -> State<f64> {
        self.trajectory.state_at(t)
    }

    /// The period `2 t*`.
    pub fn period(&self) -> f64 {
        2.0 * self.half_period
    }
}

/// Intervals where the sampled `y` is negative, with edges found by linear interpolation.
pub fn negative_stretches(t: &[f64], y: &[f64]) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    let mut open = if y.first().is_some_and(|v| *v < 0.0) {
        t.first().copied()
    } else {
        None
    };
    for i in 1..t.len().min(y.len()) {
        let (a, b) = (y[i - 1], y[i]);
        let cross = || t[i - 1] + (t[i] - t[i - 1]) * a / (a - b);
        match (a < 0.0, b < 0.0) {
            (false, true) => open = Some(cross()),
            (true, false) => {
                if let Some(s) = open.take() {
                    out.push([s, cross()]);
                }
            }
            _ => {}
        }
    }
    if let (Some(s), Some(&e)) = (open, t.last()) {
        out.push([s, e]);
    }
    out
}

/// Picks one point of a [`Pose`].
type PosePoint = fn(&Pose) -> (f64, f64);

/// The points of the walker's drawing at state `x`, stance foot at `(x_foot, 0)`.
pub(crate) struct Pose {
    pub(crate) stance_foot: (f64, f64),
    pub(crate) hip: (f64, f64),
    pub(crate) swing_foot: (f64, f64),
    pub(crate) torso_top: (f64, f64),
    pub(crate) coms: [(f64, f64); 3],
}

pub(crate) fn pose(p: &Params<f64>, x: &State<f64>, x_foot: f64) -> Pose {
    let l = p.leg_length;
    let (s1, c1) = x[0].sin_cos();
    let (s2, c2) = x[1].sin_cos();
    // θ3 = π + ψ: the torso points along e(θ3) = (−sin ψ, cos ψ).
    let (sp, cp) = x[2].sin_cos();
    let hip = (x_foot - l * s1, l * c1);
    let along = |dir: (f64, f64), d: f64| (hip.0 + d * dir.0, hip.1 + d * dir.1);
    Pose {
        stance_foot: (x_foot, 0.0),
        hip,
        swing_foot: along((s2, -c2), l),
        torso_top: along((-sp, cp), p.torso_length),
        coms: [
            along((s1, -c1), p.leg_com),
            along((s2, -c2), p.leg_com),
            along((-sp, cp), p.torso_com),
        ],
    }
}

type Chart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

fn draw_walker(chart: &mut Chart, pose: &Pose, alpha: f64, width: u32) -> DrawResult {
    let seg = |a: (f64, f64), b: (f64, f64), c: RGBColor| {
        PathElement::new(vec![a, b], c.mix(alpha).stroke_width(width))
    };
    chart.draw_series([
        seg(pose.hip, pose.swing_foot, SWING),
        seg(pose.hip, pose.torso_top, TORSO),
        seg(pose.hip, pose.stance_foot, STANCE),
    ])?;
    if alpha > 0.5 {
        let colors = [STANCE, SWING, TORSO];
        chart.draw_series(
            pose.coms
                .iter()
                .zip(colors)
                .map(|(&c, col)| Circle::new(c, width + 1, col.filled())),
        )?;
        chart.draw_series([Circle::new(pose.hip, width + 1, BLACK.filled())])?;
    }
    Ok(())
}

/// The paper's Fig. 2: snapshots of the walker evenly spaced in time over one step.
///
/// Top: a filmstrip of `snapshots` poses (odd, so that `t = 0, t*, 2t*` are among them), each
/// labelled with `Υ = t/T`; the symmetry points carry the paper's `*`. Bottom: the same step in
/// place (stance foot at the origin, to scale) with the paths of the hip, the swing foot (below
/// the ground where it scuffs) and the top of the torso.
pub fn gait_figure(g: &GaitSamples, snapshots: usize, path: &Path) -> Result<(), PlotError> {
    finish(path, draw_gait_figure(g, snapshots, path))
}

fn draw_gait_figure(g: &GaitSamples, snapshots: usize, path: &Path) -> DrawResult {
    let snapshots = (snapshots.max(3) / 2) * 2 + 1;
    let p = &g.params;
    let l = p.leg_length;
    let period = g.period();
    let reach = l + p.torso_length;
    // Filmstrip layout: hips 1.5 leg lengths apart, equal scale on both axes.
    let width = 1600.0;
    let spacing = 1.5 * l;
    let (fx_lo, fx_hi) = (-l, spacing * (snapshots - 1) as f64 + l);
    let (fy_lo, fy_hi) = (-0.3 * l, 1.25 * reach);
    let film_scale = (width - 30.0) / (fx_hi - fx_lo);
    let film_h = ((fy_hi - fy_lo) * film_scale).ceil() + 20.0;
    // In-place layout: 1.6 leg lengths each side of the stance foot, 260 px per leg length.
    let place_scale = 260.0 / l;
    let (py_lo, py_hi) = (-0.25 * l, 1.15 * reach);
    let place_h = ((py_hi - py_lo) * place_scale).ceil() + 70.0;
    let height = 45.0 + film_h + place_h;
    let root = SVGBackend::new(path, (width as u32, height as u32)).into_drawing_area();
    root.fill(&WHITE)?;
    let title = format!(
        "One step of the collisionless gait, snapshots evenly spaced in time; * marks the symmetry \
         points t = 0, t*, 2t* (half_phi = {:.12}, torso_rate = {:.11}, period {:.6})",
        g.root[0],
        g.root[1],
        period
    );
    let root = root.titled(&title, (FONT, 17))?;
    let (top, bottom) = root.split_vertically(film_h as u32);

    let mut chart = ChartBuilder::on(&top)
        .margin_left(15)
        .margin_right(15)
        .margin_top(10)
        .margin_bottom(10)
        .build_cartesian_2d(fx_lo..fx_hi, fy_lo..fy_hi)?;
    chart.draw_series([PathElement::new(
        vec![(fx_lo, 0.0), (fx_hi, 0.0)],
        BLACK.stroke_width(1),
    )])?;
    for k in 0..snapshots {
        let t = period * k as f64 / (snapshots - 1) as f64;
        let x = g.state_at(t);
        // Place the hip at k·spacing: the stance foot lies l sin θ1 ahead of it.
        let hip_x = spacing * k as f64;
        let ps = pose(p, &x, hip_x + l * x[0].sin());
        draw_walker(&mut chart, &ps, 1.0, 3)?;
        chart.draw_series([Text::new(
            format!("t/T = {:.3}", t / period),
            (hip_x - 0.42 * l, -0.1 * l),
            (FONT, 14).into_font(),
        )])?;
        if k == 0 || 2 * k == snapshots - 1 || k == snapshots - 1 {
            chart.draw_series([Text::new(
                "*",
                (hip_x - 0.05 * l, 1.2 * reach),
                (FONT, 32).into_font(),
            )])?;
        }
    }

    let (w, _) = bottom.dim_in_pixel();
    let half_w = (w as f64 - 110.0) / place_scale / 2.0;
    let mut chart = ChartBuilder::on(&bottom)
        .margin_left(10)
        .margin_right(20)
        .margin_top(10)
        .margin_bottom(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(-half_w..half_w, py_lo..py_hi)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (stance foot at 0; same units as leg_length)")
        .y_desc("y")
        .label_style((FONT, 14))
        .draw()?;
    chart.draw_series([PathElement::new(
        vec![(-half_w, 0.0), (half_w, 0.0)],
        BLACK.stroke_width(1),
    )])?;
    let fine = 4 * (snapshots - 1);
    for k in 0..=fine {
        let t = period * k as f64 / fine as f64;
        let ps = pose(p, &g.state_at(t), 0.0);
        let strong = k % (fine / 2) == 0;
        let (alpha, w) = if strong { (1.0, 3) } else { (0.25, 1) };
        draw_walker(&mut chart, &ps, alpha, w)?;
    }
    let poses: Vec<Pose> = g.x.iter().map(|x| pose(p, x, 0.0)).collect();
    let traces: [(&str, RGBColor, PosePoint); 3] = [
        ("hip", BLACK, |q| q.hip),
        (
            "swing foot (below y = 0: scuffing, ignored as in the paper)",
            SWING,
            |q| q.swing_foot,
        ),
        ("top of the torso", TORSO, |q| q.torso_top),
    ];
    for (name, color, f) in traces {
        chart
            .draw_series(LineSeries::new(poses.iter().map(f), color.stroke_width(2)))?
            .label(name)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
    }
    chart
        .draw_series([PathElement::new(
            vec![(0.0, 0.0), (0.0, 0.0)],
            STANCE.stroke_width(3),
        )])?
        .label("bold: t = 0, t* (midstance), 2t*")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], STANCE.stroke_width(3)));
    series_labels(&mut chart, SeriesLabelPosition::UpperLeft, 14)?;
    root.present()?;
    Ok(())
}

/// Angles, rates, ground reaction and swing-foot height over one step, the stretches with a
/// negative normal force shaded, the symmetry points `t = 0, t*, 2t*` marked.
pub fn gait_series_figure(g: &GaitSamples, path: &Path) -> Result<(), PlotError> {
    finish(path, draw_gait_series(g, path))
}

/// A legend entry drawn by hand (plotters clips its own legend to the plotting area).
enum Mark {
    Line(RGBColor),
    Dashed(RGBColor),
    Patch(RGBColor),
}

/// The series labels of `chart` in a framed, lightly shaded box at `position`.
pub(crate) fn series_labels<'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, CT>,
    position: SeriesLabelPosition,
    font_size: u32,
) -> DrawResult {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.9))
        .border_style(GREY)
        .label_font((FONT, font_size))
        .draw()?;
    Ok(())
}

/// Draw a legend with its top-left corner at pixel `(x, y)` of `area`.
fn legend(
    area: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    (x, y): (i32, i32),
    entries: &[(String, Mark)],
) -> DrawResult {
    for (i, (name, mark)) in entries.iter().enumerate() {
        let yc = y + 10 + 20 * i as i32;
        match mark {
            Mark::Line(c) => area.draw(&PathElement::new(
                vec![(x, yc), (x + 24, yc)],
                c.stroke_width(2),
            ))?,
            Mark::Dashed(c) => {
                for k in 0..3 {
                    let x0 = x + 9 * k;
                    area.draw(&PathElement::new(
                        vec![(x0, yc), (x0 + 5, yc)],
                        c.stroke_width(1),
                    ))?;
                }
            }
            Mark::Patch(c) => area.draw(&Rectangle::new(
                [(x, yc - 6), (x + 24, yc + 6)],
                c.mix(0.3).filled(),
            ))?,
        }
        area.draw(&Text::new(
            name.clone(),
            (x + 32, yc - 7),
            (FONT, 14).into_font(),
        ))?;
    }
    Ok(())
}

fn draw_gait_series(g: &GaitSamples, path: &Path) -> DrawResult {
    let root = SVGBackend::new(path, (1300, 1300)).into_drawing_area();
    root.fill(&WHITE)?;
    let fmin = g.force.iter().map(|f| f[1]).fold(f64::INFINITY, f64::min);
    let title = format!(
        "Over one step: shaded where the stance normal force F_y < 0 (minimum {fmin:.2}; \
         body weight {:.2}); dashed lines at the symmetry points *",
        model::body_weight(&g.params)
    );
    let root = root.titled(&title, (FONT, 18))?;
    let panels = root.split_evenly((4, 1));
    let period = g.period();
    type Curve = (&'static str, RGBColor, Vec<f64>);
    let col = |i: usize| -> Vec<f64> { g.x.iter().map(|x| x[i]).collect() };
    let panels_data: [(&str, Vec<Curve>); 4] = [
        (
            "angle (rad)",
            vec![
                ("θ1 (stance leg)", STANCE, col(0)),
                ("θ2 (swing leg)", SWING, col(1)),
                ("θ3 − π (torso)", TORSO, col(2)),
            ],
        ),
        (
            "rate (rad per unit time)",
            vec![
                ("θ1'", STANCE, col(3)),
                ("θ2'", SWING, col(4)),
                ("θ3'", TORSO, col(5)),
            ],
        ),
        (
            "ground reaction (units of m_l g)",
            vec![
                ("F_y (normal)", PULL, g.force.iter().map(|f| f[1]).collect()),
                (
                    "F_x (tangential)",
                    GREY,
                    g.force.iter().map(|f| f[0]).collect(),
                ),
            ],
        ),
        (
            "swing-foot height",
            vec![("height (< 0: scuffing)", SWING, g.foot_height.clone())],
        ),
    ];
    for (k, (area, (ylabel, curves))) in panels.iter().zip(panels_data).enumerate() {
        let lo = curves
            .iter()
            .flat_map(|c| c.2.iter())
            .fold(f64::INFINITY, |a, &b| a.min(b));
        let hi = curves
            .iter()
            .flat_map(|c| c.2.iter())
            .fold(f64::NEG_INFINITY, |a, &b| a.max(b));
        let pad = 0.08 * (hi - lo).max(1e-9);
        let (lo, hi) = (lo - pad, hi + 2.5 * pad);
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            .margin_right(250)
            .x_label_area_size(if k == 3 { 45 } else { 25 })
            .y_label_area_size(75)
            .build_cartesian_2d(0.0..period, lo..hi)?;
        let mut mesh = chart.configure_mesh();
        mesh.y_desc(ylabel)
            .label_style((FONT, 13))
            .light_line_style(WHITE.mix(0.0));
        if k == 3 {
            mesh.x_desc("t (units of sqrt(l/g)); the step ends at 2t*");
        }
        mesh.draw()?;
        chart.draw_series(
            g.pull_intervals
                .iter()
                .map(|&[a, b]| Rectangle::new([(a, lo), (b, hi)], PULL.mix(0.15).filled())),
        )?;
        chart.draw_series([PathElement::new(
            vec![(0.0, 0.0), (period, 0.0)],
            BLACK.mix(0.5),
        )])?;
        for s in 0..3 {
            let t = g.half_period * s as f64;
            chart.draw_series(DashedLineSeries::new(
                [(t, lo), (t, hi)],
                6,
                4,
                GREY.stroke_width(1),
            ))?;
            let label = ["* 0", "* t*", "* 2t*"][s];
            let x = (t - 0.02 * period).clamp(0.005 * period, 0.955 * period);
            chart.draw_series([Text::new(
                label,
                (x, hi - 0.3 * pad),
                (FONT, 14).into_font(),
            )])?;
        }
        let mut entries: Vec<(String, Mark)> = Vec::new();
        if k == 2 {
            let wgt = model::body_weight(&g.params);
            chart.draw_series(DashedLineSeries::new(
                [(0.0, wgt), (period, wgt)],
                8,
                5,
                BLACK.stroke_width(1),
            ))?;
            entries.push(("body weight".into(), Mark::Dashed(BLACK)));
        }
        for (name, color, ys) in curves {
            chart.draw_series(LineSeries::new(
                g.t.iter().copied().zip(ys),
                color.stroke_width(2),
            ))?;
            entries.push((name.into(), Mark::Line(color)));
        }
        entries.push(("F_y < 0: the ground must pull".into(), Mark::Patch(PULL)));
        let (w, _) = area.dim_in_pixel();
        legend(area, (w as i32 - 245, 20), &entries)?;
    }
    root.present()?;
    Ok(())
}

/// The paper's Fig. 3: `log10` relative error of the RK4 root against `log10 h`, both
/// coordinates, with the fitted slope-4 region shaded, a slope-4 reference line, the round-off
/// floor, and the paper's two-step (Richardson) error estimate as open markers.
pub fn convergence_figure(s: &ConvergenceStudy, path: &Path) -> Result<(), PlotError> {
    finish(path, draw_convergence(s, path))
}

fn draw_convergence(s: &ConvergenceStudy, path: &Path) -> DrawResult {
    let root = SVGBackend::new(path, (1000, 720)).into_drawing_area();
    root.fill(&WHITE)?;
    let pts: Vec<(f64, [f64; 2], [f64; 2])> = s
        .points
        .iter()
        .map(|q| {
            (
                q.log10_h,
                q.rel_err.map(f64::log10),
                q.richardson.map(f64::log10),
            )
        })
        .collect();
    let finite = |v: f64| v.is_finite();
    let all_y = pts
        .iter()
        .flat_map(|p| p.1.into_iter().chain(p.2))
        .filter(|v| finite(*v));
    let (ylo, yhi) = all_y.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let (ylo, yhi) = if ylo.is_finite() {
        ((ylo - 0.7).floor(), (yhi + 0.7).ceil())
    } else {
        (-16.0, 0.0)
    };
    let xs = pts.iter().map(|p| p.0);
    let (xlo, xhi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let (xlo, xhi) = if xlo.is_finite() {
        (xlo - 0.2, xhi + 0.2)
    } else {
        (-6.0, 0.0)
    };
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "RK4 + Hénon: relative error of the root vs step size (cf. Gomes & Ruina 2005, Fig. 3)",
            (FONT, 20),
        )
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(xlo..xhi, ylo..yhi)?;
    chart
        .configure_mesh()
        .x_desc("log10 h   (five step sizes per decade)")
        .y_desc("log10 relative error")
        .label_style((FONT, 15))
        .light_line_style(GREY.mix(0.1))
        .draw()?;
    // The straight-line region of half_phi (or of torso_rate if half_phi has none).
    if let Some(fit) = s.fit[0].or(s.fit[1]) {
        let [a, b] = fit.log10_h_range;
        chart
            .draw_series([Rectangle::new(
                [(a - 0.1, ylo), (b + 0.1, yhi)],
                RGBColor(200, 200, 230).mix(0.35).filled(),
            )])?
            .label(format!(
                "straight-line region (fitted slopes {})",
                s.fit
                    .iter()
                    .map(|f| f.map(|f| format!("{:.2}", f.slope)).unwrap_or("-".into()))
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
            .legend(|(x, y)| {
                Rectangle::new(
                    [(x, y - 5), (x + 20, y + 5)],
                    RGBColor(200, 200, 230).filled(),
                )
            });
        // Slope-4 reference line through the fitted region, offset below the data.
        let mid = 0.5 * (a + b);
        let y_mid = fit.slope * mid + fit.intercept - 1.0;
        let line = [
            (a - 0.3, y_mid + 4.0 * (a - 0.3 - mid)),
            (b + 0.6, y_mid + 4.0 * (b + 0.6 - mid)),
        ];
        chart
            .draw_series(DashedLineSeries::new(line, 10, 6, BLACK.stroke_width(2)))?
            .label("slope 4 (reference)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
        chart.draw_series([Text::new(
            "slope 4",
            (mid + 0.12, y_mid - 0.2),
            (FONT, 18).into_font(),
        )])?;
    }
    let names = ["half_phi = φ/2", "torso_rate = θ3'(0)"];
    let colors = [STANCE, PULL];
    for c in 0..2 {
        let color = colors[c];
        let line: Vec<(f64, f64)> = pts
            .iter()
            .map(|p| (p.0, p.1[c]))
            .filter(|p| finite(p.1))
            .collect();
        chart.draw_series(LineSeries::new(line.clone(), color.stroke_width(1)))?;
        if c == 0 {
            chart
                .draw_series(line.iter().map(|&p| Circle::new(p, 5, color.filled())))?
                .label(format!("{} vs reference", names[c]))
                .legend(move |(x, y)| Circle::new((x + 10, y), 5, color.filled()));
        } else {
            chart
                .draw_series(
                    line.iter()
                        .map(|&p| TriangleMarker::new(p, 6, color.filled())),
                )?
                .label(format!("{} vs reference", names[c]))
                .legend(move |(x, y)| TriangleMarker::new((x + 10, y), 6, color.filled()));
        }
        let rich: Vec<(f64, f64)> = pts
            .iter()
            .map(|p| (p.0, p.2[c]))
            .filter(|p| finite(p.1))
            .collect();
        chart
            .draw_series(
                rich.iter()
                    .map(|&p| Circle::new(p, 4, color.stroke_width(1))),
            )?
            .label(format!("{}: paper's two-step estimate", names[c]))
            .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.stroke_width(1)));
        if s.floor[c].is_finite() {
            let f = s.floor[c].log10();
            if c == 0 {
                chart.draw_series([Text::new(
                    "round-off floor",
                    (xlo + 0.1, f - 1.2),
                    (FONT, 18).into_font(),
                )])?;
            }
            chart
                .draw_series(DashedLineSeries::new(
                    [(xlo, f), (s.floor_from[c] + 0.3, f)],
                    4,
                    4,
                    color.mix(0.7).stroke_width(1),
                ))?
                .label(format!(
                    "round-off floor of {} ≈ {:.1e}",
                    names[c], s.floor[c]
                ))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.mix(0.7).stroke_width(1))
                });
        }
    }
    series_labels(&mut chart, SeriesLabelPosition::UpperLeft, 14)?;
    root.present()?;
    Ok(())
}

/// Write both gait figures into `dir` as `gait.svg` and `gait-series.svg`.
pub fn write_gait_figures(g: &GaitSamples, dir: &Path) -> Result<Vec<String>, PlotError> {
    let a = dir.join("gait.svg");
    let b = dir.join("gait-series.svg");
    gait_figure(g, 13, &a)?;
    gait_series_figure(g, &b)?;
    Ok(vec![a.display().to_string(), b.display().to_string()])
}

/// Enclosure widths along a validated trajectory: one labelled run's step start times and the
/// widths of the state's hull at each of them.
#[derive(Clone, Debug)]
pub struct WidthSeries {
    pub label: String,
    pub t: Vec<f64>,
    pub widths: Vec<[f64; 6]>,
}

/// How rigour is spent: log10 of the enclosure widths of every state component along the half
/// step, for one or more validated runs (e.g. the point enclosure and the C¹ box).
pub fn widths_figure(runs: &[WidthSeries], path: &Path) -> Result<(), PlotError> {
    finish(path, draw_widths(runs, path))
}

fn draw_widths(runs: &[WidthSeries], path: &Path) -> DrawResult {
    let root = SVGBackend::new(path, (1000, 360 * runs.len().max(1) as u32)).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.split_evenly((runs.len().max(1), 1));
    let names = ["θ1", "θ2", "θ3", "θ̇1", "θ̇2", "θ̇3"];
    // Angles in full colour, rates lighter.
    let colours = [
        STANCE,
        SWING,
        TORSO,
        RGBColor(130, 170, 230),
        RGBColor(245, 170, 110),
        RGBColor(120, 200, 140),
    ];
    for (run, area) in runs.iter().zip(panels.iter()) {
        let logs: Vec<[f64; 6]> = run
            .widths
            .iter()
            .map(|w| w.map(|v| if v > 0.0 { v.log10() } else { f64::NAN }))
            .collect();
        let finite = logs.iter().flatten().filter(|v| v.is_finite());
        let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
        let (lo, hi) = if lo.is_finite() {
            (lo.floor() - 0.5, hi.ceil() + 0.5)
        } else {
            (-17.0, 0.0)
        };
        let t_end = run.t.last().copied().unwrap_or(1.0).max(1e-9);
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!("enclosure widths along the half step: {}", run.label),
                (FONT, 18),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..t_end * 1.02, lo..hi)?;
        chart
            .configure_mesh()
            .x_desc("t (step start times)")
            .y_desc("log10 width")
            .label_style((FONT, 14))
            .light_line_style(GREY.mix(0.1))
            .draw()?;
        for i in 0..6 {
            let style = if i < 3 {
                colours[i].stroke_width(2)
            } else {
                colours[i].stroke_width(1)
            };
            let pts: Vec<(f64, f64)> = run
                .t
                .iter()
                .zip(&logs)
                .filter(|(_, l)| l[i].is_finite())
                .map(|(t, l)| (*t, l[i]))
                .collect();
            chart
                .draw_series(LineSeries::new(pts, style))?
                .label(names[i])
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        }
        series_labels(&mut chart, SeriesLabelPosition::LowerRight, 13)?;
    }
    root.present()?;
    Ok(())
}
