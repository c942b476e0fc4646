//! The perturbation figure of the stability study: deviation and energy after each collision.
//! Approximate (f64) data only.

use crate::pictures::plot::PlotError;
use crate::prove::stability::{Gait, Run};

const COLOURS: [plotters::style::RGBColor; 4] = [
    plotters::style::RGBColor(30, 140, 60),
    plotters::style::RGBColor(31, 90, 180),
    plotters::style::RGBColor(220, 100, 20),
    plotters::style::RGBColor(150, 40, 160),
];

/// Deviation from the gait (log scale) and energy against the step number, one line per run
/// (colour: direction; solid: δ > 0, dashed: δ < 0; a cross: the walk ended in a fall during the
/// next step). Step 0 is the perturbed initial state; step k the state after the k-th collision.
pub fn perturb_figure(runs: &[Run], g: &Gait, path: &std::path::Path) -> Result<(), PlotError> {
    draw_perturb(runs, g, path).map_err(|e| PlotError {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

type Points = Vec<(f64, f64)>;

fn run_series(r: &Run) -> (Points, Points) {
    let mut dev = vec![(0.0, r.walk.initial_deviation.max(1e-300).log10())];
    let mut en = vec![(0.0, r.walk.initial_energy)];
    for s in &r.walk.steps {
        dev.push((s.step as f64, s.deviation.max(1e-300).log10()));
        en.push((s.step as f64, s.energy_after));
    }
    (dev, en)
}

fn draw_perturb(
    runs: &[Run],
    g: &Gait,
    path: &std::path::Path,
) -> Result<(), Box<dyn std::error::Error>> {
    use plotters::prelude::*;
    let root = SVGBackend::new(path, (1100, 900)).into_drawing_area();
    root.fill(&WHITE)?;
    let title = format!(
        "Perturbed gait: deviation and energy after each collision ({} run{}; gait energy {:.5})",
        runs.len(),
        if runs.len() == 1 { "" } else { "s" },
        g.energy
    );
    let root = root.titled(&title, ("sans-serif", 20))?;
    let (top, bottom) = root.split_vertically(520);
    let series: Vec<(Points, Points)> = runs.iter().map(run_series).collect();
    let n_max = series.iter().map(|s| s.0.len()).max().unwrap_or(1).max(2) as f64 - 1.0;
    let (dlo, dhi) = series
        .iter()
        .flat_map(|s| s.0.iter().map(|p| p.1))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    let (dlo, dhi) = if dlo.is_finite() {
        (dlo.floor() - 0.5, dhi.ceil() + 0.5)
    } else {
        (-12.0, 1.0)
    };
    let (elo, ehi) = series
        .iter()
        .flat_map(|s| s.1.iter().map(|p| p.1))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    let pad = 0.05 * (ehi - elo).max(1e-6);
    let (elo, ehi) = (elo - pad, ehi + pad);
    let mut dchart = ChartBuilder::on(&top)
        .margin(15)
        .margin_right(30)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(-0.2..n_max + 0.3, dlo..dhi)?;
    dchart
        .configure_mesh()
        .x_desc("step (collisions so far)")
        .x_labels(n_max as usize + 2)
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_desc("log10 ‖x − x*‖∞ after the collision")
        .label_style(("sans-serif", 14))
        .light_line_style(RGBColor(120, 120, 120).mix(0.1))
        .draw()?;
    let mut echart = ChartBuilder::on(&bottom)
        .margin(15)
        .margin_right(30)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(-0.2..n_max + 0.3, elo..ehi)?;
    echart
        .configure_mesh()
        .x_desc("step (collisions so far)")
        .x_labels(n_max as usize + 2)
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_desc("energy T + V after the collision (dashed black: the gait)")
        .label_style(("sans-serif", 14))
        .light_line_style(RGBColor(120, 120, 120).mix(0.1))
        .draw()?;
    echart.draw_series(DashedLineSeries::new(
        [(-0.2, g.energy), (n_max + 0.3, g.energy)],
        8,
        5,
        BLACK.stroke_width(1),
    ))?;
    let mut labelled = [[false; 2]; 4];
    for (r, (dev, en)) in runs.iter().zip(&series) {
        let j = r.direction.index();
        let c = COLOURS[j];
        let side = usize::from(r.delta < 0.0);
        let style = c.mix(0.75).stroke_width(2);
        let draw_dev: Vec<(f64, f64)> = dev.clone();
        if side == 0 {
            let s = dchart.draw_series(LineSeries::new(draw_dev, style))?;
            if !labelled[j][0] {
                labelled[j][0] = true;
                s.label(format!("{} δ > 0", r.direction.name()))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], style));
            }
            echart.draw_series(LineSeries::new(en.clone(), style))?;
        } else {
            let s = dchart.draw_series(DashedLineSeries::new(draw_dev, 6, 4, style))?;
            if !labelled[j][1] {
                labelled[j][1] = true;
                s.label(format!("{} δ < 0 (dashed)", r.direction.name()))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 8, y)], style));
            }
            echart.draw_series(DashedLineSeries::new(en.clone(), 6, 4, style))?;
        }
        dchart.draw_series(dev.iter().map(|&p| Circle::new(p, 3, c.filled())))?;
        if r.walk.end.is_fall() {
            if let (Some(&pd), Some(&pe)) = (dev.last(), en.last()) {
                dchart.draw_series([Cross::new(pd, 7, BLACK.stroke_width(2))])?;
                echart.draw_series([Cross::new(pe, 7, BLACK.stroke_width(2))])?;
            }
        }
    }
    dchart
        .draw_series(Vec::<Cross<(f64, f64), i32>>::new())?
        .label("the walk falls during the next step")
        .legend(|(x, y)| Cross::new((x + 10, y), 6, BLACK.stroke_width(2)));
    dchart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.9))
        .border_style(RGBColor(120, 120, 120))
        .label_font(("sans-serif", 13))
        .draw()?;
    root.present()?;
    Ok(())
}
