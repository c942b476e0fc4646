//! Pictures of any model's orbit, from its double-precision flow (never part of a proof): the
//! orbit in the plane of its first two variables and every variable over time; for the simplest
//! walker, stick figures over one step and an animation of a few steps.

use crate::flow::poincare::{MapFailure, PoincareMap};
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::Path;

type DrawResult = Result<(), Box<dyn std::error::Error>>;

const FONT: &str = "sans-serif";
const STANCE: RGBColor = RGBColor(31, 90, 180);
const SWING: RGBColor = RGBColor(220, 100, 20);
const GREY: RGBColor = RGBColor(120, 120, 120);

/// A figure could not be drawn.
#[derive(Debug)]
pub struct FigureError(pub String);

impl std::fmt::Display for FigureError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl From<MapFailure> for FigureError {
    fn from(e: MapFailure) -> Self {
        FigureError(e.0)
    }
}

fn drawn(path: &Path, r: DrawResult) -> Result<(), FigureError> {
    r.map_err(|e| FigureError(format!("cannot draw {}: {e}", path.display())))
}

fn range(v: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    let lo = v.clone().fold(f64::INFINITY, f64::min);
    let hi = v.fold(f64::NEG_INFINITY, f64::max);
    let pad = 0.05 * (hi - lo).max(1e-12);
    (lo - pad, hi + pad)
}

/// The orbit in the plane of the first two variables, and every variable against time.
pub fn orbit_figure(
    samples: &[(f64, Vec<f64>)],
    names: &[String],
    title: &str,
    path: &Path,
) -> Result<(), FigureError> {
    drawn(path, draw_orbit(samples, names, title, path))
}

fn draw_orbit(
    samples: &[(f64, Vec<f64>)],
    names: &[String],
    title: &str,
    path: &Path,
) -> DrawResult {
    let root = SVGBackend::new(path, (1200, 560)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, (FONT, 18))?;
    let (left, right) = root.split_horizontally(560);
    let second = usize::from(names.len() > 1);
    let (x0, x1) = range(samples.iter().map(|(_, x)| x[0]));
    let (y0, y1) = range(samples.iter().map(|(_, x)| x[second]));
    let mut chart = ChartBuilder::on(&left)
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(names[0].as_str())
        .y_desc(names[second].as_str())
        .x_label_formatter(&|v| format!("{v:.2}"))
        .y_label_formatter(&|v| format!("{v:.2}"))
        .draw()?;
    chart.draw_series(LineSeries::new(
        samples.iter().map(|(_, x)| (x[0], x[second])),
        STANCE.stroke_width(2),
    ))?;
    if let (Some((_, a)), Some((_, b))) = (samples.first(), samples.last()) {
        chart.draw_series([
            Circle::new((a[0], a[second]), 5, SWING.filled()),
            Circle::new((b[0], b[second]), 3, BLACK.filled()),
        ])?;
    }
    let (t0, t1) = range(samples.iter().map(|(t, _)| *t));
    let (v0, v1) = range(samples.iter().flat_map(|(_, x)| x.iter().copied()));
    let mut chart = ChartBuilder::on(&right)
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(t0..t1, v0..v1)?;
    chart
        .configure_mesh()
        .x_desc("time")
        .x_label_formatter(&|v| format!("{v:.2}"))
        .y_label_formatter(&|v| format!("{v:.2}"))
        .draw()?;
    let colours = [
        STANCE,
        SWING,
        RGBColor(30, 140, 60),
        RGBColor(150, 50, 150),
        GREY,
    ];
    for (k, name) in names.iter().enumerate() {
        let c = colours[k % colours.len()];
        chart
            .draw_series(LineSeries::new(
                samples.iter().map(|(t, x)| (*t, x[k])),
                c.stroke_width(2),
            ))?
            .label(name.as_str())
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], c.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(GREY)
        .label_font((FONT, 14))
        .draw()?;
    root.present()?;
    Ok(())
}

/// A pose: stance foot, hip, swing foot.
type Pose = [(f64, f64); 3];

/// The simplest walker's pose in world coordinates: stance foot, hip, swing foot.
fn pose(foot: (f64, f64), theta: f64, phi: f64, slope: f64) -> [(f64, f64); 3] {
    // Slope frame: x down the slope, y along the normal; then rotated by the slope.
    let (c, s) = (slope.cos(), slope.sin());
    let world = |(x, y): (f64, f64)| (foot.0 + c * x + s * y, foot.1 - s * x + c * y);
    let hip = (-theta.sin(), theta.cos());
    let swing = (hip.0 + (theta - phi).sin(), hip.1 - (theta - phi).cos());
    [world((0.0, 0.0)), world(hip), world(swing)]
}

/// The simplest walker over `steps` steps from the certified gait: the poses, each step starting
/// at the previous step's heelstrike point (the swing foot there becomes the stance foot).
fn walk(
    map: &PoincareMap,
    u: &[f64],
    steps: usize,
    per_step: usize,
) -> Result<Vec<[(f64, f64); 3]>, MapFailure> {
    let slope = map.params()[0].mid();
    let once = PoincareMap::new(map.tapes(), map.params().to_vec(), map.settings());
    let map = &once;
    let mut foot = (0.0, 0.0);
    let mut u = u.to_vec();
    let mut poses = Vec::new();
    for _ in 0..steps {
        let orbit = map.float_orbit(&u, per_step)?;
        for (_, x) in &orbit {
            poses.push(pose(foot, x[0], x[1], slope));
        }
        let last = orbit.last().expect("at least the crossing").1.clone();
        foot = pose(foot, last[0], last[1], slope)[2];
        let (next, _) = map.float_map(&u)?;
        u = next;
    }
    Ok(poses)
}

/// Stick figures of the simplest walker over one application of the map (one step, or two for
/// a period-two gait), with the hip's and the swing foot's paths.
pub fn simplest_walker_figure(
    map: &PoincareMap,
    u: &[f64],
    title: &str,
    path: &Path,
) -> Result<(), FigureError> {
    let poses = walk(map, u, map.period(), 40)?;
    drawn(
        path,
        draw_walker(&poses, map.params()[0].mid(), title, path),
    )
}

fn draw_walker(poses: &[[(f64, f64); 3]], slope: f64, title: &str, path: &Path) -> DrawResult {
    let root = SVGBackend::new(path, (1100, 620)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, (FONT, 18))?;
    let xs = poses.iter().flat_map(|p| p.iter().map(|q| q.0));
    let (x0, x1) = range(xs);
    let (x0, x1) = (x0 - 0.2, x1 + 0.2);
    let mut chart = ChartBuilder::on(&root)
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(x0..x1, -0.2 - slope * x1..1.15)?;
    chart
        .configure_mesh()
        .x_desc("x (leg lengths)")
        .y_desc("height (leg lengths)")
        .x_label_formatter(&|v| format!("{v:.2}"))
        .y_label_formatter(&|v| format!("{v:.2}"))
        .draw()?;
    chart.draw_series(LineSeries::new(
        [(x0, -slope * x0), (x1, -slope * x1)],
        BLACK.stroke_width(2),
    ))?;
    chart.draw_series(LineSeries::new(
        poses.iter().map(|p| p[1]),
        GREY.stroke_width(1),
    ))?;
    chart.draw_series(LineSeries::new(
        poses.iter().map(|p| p[2]),
        SWING.mix(0.6).stroke_width(1),
    ))?;
    let n = poses.len();
    for k in 0..9 {
        let p = poses[(k * (n - 1)) / 8];
        let alpha = 0.35 + 0.65 * k as f64 / 8.0;
        chart.draw_series(LineSeries::new(
            [p[0], p[1]],
            STANCE.mix(alpha).stroke_width(3),
        ))?;
        chart.draw_series(LineSeries::new(
            [p[1], p[2]],
            SWING.mix(alpha).stroke_width(3),
        ))?;
        chart.draw_series([Circle::new(p[1], 5, BLACK.mix(alpha).filled())])?;
    }
    root.present()?;
    Ok(())
}

/// An animated SVG (SMIL, no script) of the simplest walker over `steps` steps.
pub fn simplest_walker_animation(
    map: &PoincareMap,
    u: &[f64],
    steps: usize,
    path: &Path,
) -> Result<(), FigureError> {
    let poses = walk(map, u, steps.max(1), 12)?;
    let slope = map.params()[0].mid();
    let xs: Vec<f64> = poses.iter().flat_map(|p| p.iter().map(|q| q.0)).collect();
    let (x0, x1) = range(xs.iter().copied());
    let (x0, x1) = (x0 - 0.3, x1 + 0.3);
    let (w, h) = (1000.0, 420.0);
    let scale = w / (x1 - x0);
    let y_top = 1.2;
    let to_svg = |(x, y): (f64, f64)| ((x - x0) * scale, (y_top - y) * scale);
    let dur = 1.2 * steps as f64;
    let values = |pick: &dyn Fn(&Pose) -> f64| -> String {
        poses
            .iter()
            .map(|p| format!("{:.2}", pick(p)))
            .collect::<Vec<_>>()
            .join(";")
    };
    let mut svg = String::new();
    let _ = write!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">
<rect width="100%" height="100%" fill="white"/>
<text x="10" y="24" font-family="sans-serif" font-size="16">The simplest walker, slope {slope}: {steps} steps of the certified gait (double-precision flow)</text>
"#
    );
    let (a, b) = (to_svg((x0, -slope * x0)), to_svg((x1, -slope * x1)));
    let _ = writeln!(
        svg,
        r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="black" stroke-width="2"/>"#,
        a.0, a.1, b.0, b.1
    );
    for (from, to, colour) in [(0, 1, "rgb(31,90,180)"), (1, 2, "rgb(220,100,20)")] {
        let _ = writeln!(
            svg,
            r#"<line stroke="{colour}" stroke-width="5" stroke-linecap="round">"#
        );
        for (attr, idx, coord) in [
            ("x1", from, 0),
            ("y1", from, 1),
            ("x2", to, 0),
            ("y2", to, 1),
        ] {
            let v = values(&|p: &Pose| {
                let q = to_svg(p[idx]);
                if coord == 0 {
                    q.0
                } else {
                    q.1
                }
            });
            let _ = writeln!(
                svg,
                r#"  <animate attributeName="{attr}" dur="{dur}s" repeatCount="indefinite" values="{v}"/>"#
            );
        }
        svg += "</line>\n";
    }
    let cx = values(&|p: &Pose| to_svg(p[1]).0);
    let cy = values(&|p: &Pose| to_svg(p[1]).1);
    let _ = writeln!(
        svg,
        r#"<circle r="8" fill="black"><animate attributeName="cx" dur="{dur}s" repeatCount="indefinite" values="{cx}"/><animate attributeName="cy" dur="{dur}s" repeatCount="indefinite" values="{cy}"/></circle>
</svg>"#
    );
    std::fs::write(path, svg)
        .map_err(|e| FigureError(format!("cannot write {}: {e}", path.display())))
}

/// A model continuation's branch: the enclosure of `1 + tr + det` (the characteristic polynomial
/// at −1) over each segment, and below it the largest multiplier modulus from the enclosures'
/// midpoints (a reading aid, not a claim); the boundary intervals shaded. Below them, one panel
/// per condition: its bound over each segment, coloured by verdict, with the intervals where the
/// verdict changes.
pub fn model_branch_figure(
    doc: &crate::prove::model_continuation::ModelContinuation,
    path: &Path,
) -> Result<(), FigureError> {
    drawn(path, draw_model_branch(doc, path))
}

fn draw_model_branch(
    doc: &crate::prove::model_continuation::ModelContinuation,
    path: &Path,
) -> DrawResult {
    use crate::prove::fixed_point::Stability;
    let segs = &doc.segments;
    let (Some(first), Some(last)) = (segs.first(), segs.last()) else {
        return Err("no segment to draw".into());
    };
    let (x0, x1) = (first.lo, last.hi);
    let conditions = first.conditions.len();
    let height = 720 + 330 * conditions as u32;
    let root = SVGBackend::new(path, (1000, height)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(
        &format!("{}: the certified branch in {}", doc.kind, doc.param),
        (FONT, 18),
    )?;
    let (top, rest) = root.split_vertically(360);
    let (bottom, below) = rest.split_vertically(340);
    let colour = |s: Stability| match s {
        Stability::AsymptoticallyStable => STANCE,
        Stability::Unstable => SWING,
        Stability::Undecided => GREY,
    };
    let (y0, y1) = range(segs.iter().flat_map(|s| s.char_at_minus_one));
    let stability_shading: Vec<(f64, f64)> = doc.boundaries.iter().map(|b| (b.lo, b.hi)).collect();
    let mut chart = branch_panel(
        &top,
        "1 + tr DP + det DP, enclosed over each segment (blue: stable, orange: unstable, grey: undecided)",
        doc,
        &stability_shading,
        (x0, x1, y0, y1),
    )?;
    chart.draw_series(segs.iter().map(|s| {
        Rectangle::new(
            [
                (s.lo, s.char_at_minus_one[0]),
                (s.hi, s.char_at_minus_one[1]),
            ],
            colour(s.stability).filled(),
        )
    }))?;
    chart.draw_series(LineSeries::new([(x0, 0.0), (x1, 0.0)], BLACK))?;
    // Each boundary interval, however narrow, as a line and its numbers.
    for b in &doc.boundaries {
        let x = 0.5 * (b.lo + b.hi);
        chart.draw_series(LineSeries::new([(x, y0), (x, y1)], RED.stroke_width(2)))?;
        chart.draw_series(std::iter::once(Text::new(
            format!("{} → {} in [{:.12}, {:.12}]", b.below, b.above, b.lo, b.hi),
            (x0 + 0.02 * (x1 - x0), y0 + 0.1 * (y1 - y0)),
            (FONT, 13).into_font().color(&RED),
        )))?;
    }
    // The largest multiplier modulus from the midpoints of the trace and determinant.
    let modulus = |s: &crate::prove::model_continuation::Segment| {
        let tr = 0.5 * (s.trace[0] + s.trace[1]);
        let det = 0.5 * (s.determinant[0] + s.determinant[1]);
        let disc = tr * tr - 4.0 * det;
        if disc < 0.0 {
            det.abs().sqrt()
        } else {
            let r = disc.sqrt();
            (0.5 * (tr + r)).abs().max((0.5 * (tr - r)).abs())
        }
    };
    let (m0, m1) = range(segs.iter().map(modulus).chain([1.0]));
    let mut chart = branch_panel(
        &bottom,
        "largest multiplier modulus (from the enclosures' midpoints; the verdicts above are the proof)",
        doc,
        &stability_shading,
        (x0, x1, m0, m1),
    )?;
    chart.draw_series(LineSeries::new([(x0, 1.0), (x1, 1.0)], BLACK))?;
    for b in &doc.boundaries {
        let x = 0.5 * (b.lo + b.hi);
        chart.draw_series(LineSeries::new([(x, m0), (x, m1)], RED.stroke_width(2)))?;
    }
    chart.draw_series(segs.iter().map(|s| {
        let m = modulus(s);
        Circle::new((0.5 * (s.lo + s.hi), m), 2, colour(s.stability).filled())
    }))?;
    if conditions > 0 {
        for (i, area) in below.split_evenly((conditions, 1)).iter().enumerate() {
            draw_condition_panel(area, doc, i, (x0, x1))?;
        }
    }
    root.present()?;
    Ok(())
}

/// Condition `i`'s bound over each segment (blue: holds, orange: violated, grey: undecided),
/// zero, and the intervals where its verdict changes.
fn draw_condition_panel(
    area: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    doc: &crate::prove::model_continuation::ModelContinuation,
    i: usize,
    (x0, x1): (f64, f64),
) -> DrawResult {
    use crate::prove::certify::Verdict;
    let segs = &doc.segments;
    let name = segs[0].conditions[i].name.clone();
    let bound =
        |s: &crate::prove::model_continuation::Segment| s.conditions.get(i).map(|c| c.bound);
    let (y0, y1) = range(segs.iter().filter_map(bound).flatten().chain([0.0]));
    let changes: Vec<_> = doc
        .condition_boundaries
        .iter()
        .filter(|b| b.name == name)
        .collect();
    let shading: Vec<(f64, f64)> = changes.iter().map(|b| (b.lo, b.hi)).collect();
    let what = if segs[0].conditions[i].at == "start" {
        "at the start"
    } else {
        "its minimum along the orbit"
    };
    let mut chart = branch_panel(
        area,
        &format!(
            "condition `{name}`, {what}, enclosed over each segment (blue: holds, orange: violated, grey: undecided)"
        ),
        doc,
        &shading,
        (x0, x1, y0, y1),
    )?;
    chart.draw_series(segs.iter().filter_map(|s| {
        let c = s.conditions.get(i)?;
        let colour = match c.verdict {
            Verdict::Holds => STANCE,
            Verdict::Violated => SWING,
            Verdict::Undecided => GREY,
        };
        Some(Rectangle::new(
            [(s.lo, c.bound[0]), (s.hi, c.bound[1])],
            colour.filled(),
        ))
    }))?;
    chart.draw_series(LineSeries::new([(x0, 0.0), (x1, 0.0)], BLACK))?;
    for (k, b) in changes.iter().enumerate() {
        chart.draw_series(std::iter::once(Text::new(
            format!("{} → {} in [{:.12}, {:.12}]", b.below, b.above, b.lo, b.hi),
            (
                x0 + 0.02 * (x1 - x0),
                y1 - (0.08 + 0.08 * k as f64) * (y1 - y0),
            ),
            (FONT, 13).into_font().color(&RED),
        )))?;
    }
    Ok(())
}

type BranchChart<'a> = ChartContext<
    'a,
    SVGBackend<'a>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// One panel of the model branch figure: axes in plain decimals (as many digits as the range
/// needs), the `shaded` intervals (where a verdict changes) shaded.
fn branch_panel<'a>(
    area: &DrawingArea<SVGBackend<'a>, plotters::coord::Shift>,
    caption: &str,
    doc: &crate::prove::model_continuation::ModelContinuation,
    shaded: &[(f64, f64)],
    (x0, x1, y0, y1): (f64, f64, f64, f64),
) -> Result<BranchChart<'a>, Box<dyn std::error::Error>> {
    let digits = (-(x1 - x0).log10()).ceil().max(0.0) as usize + 2;
    let y_digits = ((-(y1 - y0).log10()).ceil().max(0.0) as usize + 1).clamp(2, 12);
    let mut chart = ChartBuilder::on(area)
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .caption(caption, (FONT, 14))
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_labels(6)
        .x_desc(doc.param.as_str())
        .x_label_formatter(&|v| format!("{v:.digits$}"))
        .y_label_formatter(&|v| format!("{v:.y_digits$}"))
        .draw()?;
    for &(lo, hi) in shaded {
        chart.draw_series(std::iter::once(Rectangle::new(
            [(lo, y0), (hi, y1)],
            RGBColor(250, 220, 120).filled(),
        )))?;
    }
    Ok(chart)
}
