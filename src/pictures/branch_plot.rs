//! The walker engine's continuation figure: the certified branch, the segment widths and the
//! proved offset boxes, and what is certified over the whole range.

use crate::pictures::plot::{
    finish, series_labels, DrawResult, PlotError, FONT, GREY, PULL, STANCE, SWING,
};
use plotters::prelude::*;
use std::path::Path;

/// A tick label for the offset `v` on an axis spanning `span`, in plain decimals (rounding noise
/// shown as 0).
/// `name − reference` as an axis caption, `name + |reference|` for a negative reference.
fn offset_caption(name: &str, reference: &str) -> String {
    match reference.strip_prefix('-') {
        Some(magnitude) => format!("{name} + {magnitude}"),
        None => format!("{name} − {reference}"),
    }
}

fn tick(v: f64, span: f64) -> String {
    if v.abs() <= 1e-9 * span.abs() {
        return "0".into();
    }
    // Plain decimals with two digits below the span's decade.
    let digits = if span.is_finite() && span > 0.0 {
        (2.0 - span.log10().floor()).clamp(0.0, 20.0) as usize
    } else {
        3
    };
    format!("{v:.digits$}")
}

/// `x` rounded to the decade of `span`, for an axis reference, with its decimal text.
fn round_for_axis(x: f64, span: f64) -> (f64, String) {
    if span.is_nan() || span <= 0.0 || !x.is_finite() {
        return (x, format!("{x}"));
    }
    let decade = span.log10().floor();
    let unit = 10f64.powf(decade);
    let r = (x / unit).round() * unit;
    let digits = (-decade).max(0.0) as usize;
    (r, format!("{r:.digits$}"))
}

/// The certified branch of a continuation: half_phi and torso_rate against the parameter over
/// the stretch that was worked on, with the certified tubes coloured by the unilateral-contact
/// verdict, and every located verdict change marked; the segment widths and the proved offset
/// boxes `|Y|` (log10); and a strip over the whole range showing what is certified, not
/// certified, or not attempted.
pub fn branch_figure(
    doc: &crate::prove::continuation::ContinuationDoc,
    path: &Path,
) -> Result<(), PlotError> {
    finish(path, draw_branch(doc, path))
}

fn draw_branch(doc: &crate::prove::continuation::ContinuationDoc, path: &Path) -> DrawResult {
    use crate::prove::certify::Verdict;
    use crate::prove::continuation::SegmentOutcome;
    const HOLDS: RGBColor = RGBColor(30, 150, 70);
    const UNDECIDED: RGBColor = RGBColor(240, 170, 30);
    const NOT_ADMISSIBLE: RGBColor = RGBColor(140, 60, 170);
    let root = SVGBackend::new(path, (1200, 1150)).into_drawing_area();
    root.fill(&WHITE)?;
    let (from, to) = if doc.range == doc.full_range {
        (doc.from.clone(), doc.to.clone())
    } else {
        (doc.range[0].to_string(), doc.range[1].to_string())
    };
    let title = format!(
        "Certified {} in {} over [{from}, {to}]: {} segments, certified and admissible over {:.2} % of the range",
        if doc.survey.is_some() { "survey" } else { "continuation" },
        doc.parameter,
        doc.segments_total,
        100.0 * doc.certified_fraction
    );
    let root = root.titled(&title, (FONT, 17))?;
    let (top, strip) = root.split_vertically(1000);
    let panels = top.split_evenly((3, 1));
    let tried: Vec<_> = doc
        .segments
        .iter()
        .filter(|s| s.outcome != SegmentOutcome::NotAttempted)
        .collect();
    let (k_lo, k_hi) = if tried.is_empty() {
        (doc.range[0], doc.range[1])
    } else {
        (
            tried.iter().map(|s| s.lo).fold(f64::INFINITY, f64::min),
            tried.iter().map(|s| s.hi).fold(f64::NEG_INFINITY, f64::max),
        )
    };
    let k_pad = 0.02 * (k_hi - k_lo).max(1e-300);
    // Offsets from a reference keep the tick labels readable on narrow ranges.
    let (k_ref, k_text) = round_for_axis(0.5 * (k_lo + k_hi), k_hi - k_lo);
    let k_desc = offset_caption(&doc.parameter, &k_text);
    let k_span = k_hi - k_lo;
    let k_fmt = move |x: &f64| tick(x - k_ref, k_span);
    let colour = |s: &crate::prove::continuation::Segment| match (s.admissible, s.unilateral) {
        (Some(Verdict::Violated | Verdict::Undecided), _) => NOT_ADMISSIBLE,
        (_, Some(Verdict::Holds)) => HOLDS,
        (_, Some(Verdict::Violated)) => PULL,
        _ => UNDECIDED,
    };
    let certified: Vec<_> = tried
        .iter()
        .filter(|s| s.outcome == SegmentOutcome::Certified)
        .collect();
    // A long branch is drawn from about MAX_DRAWN evenly spaced segments, and every segment
    // whose colour differs from a neighbour's (a picture, not a claim: the document holds all).
    const MAX_DRAWN: usize = 2500;
    let step = (certified.len() / MAX_DRAWN).max(1);
    let certified: Vec<_> = (0..certified.len())
        .filter(|&i| {
            let c = colour(certified[i]);
            i % step == 0
                || (i > 0 && colour(certified[i - 1]) != c)
                || (i + 1 < certified.len() && colour(certified[i + 1]) != c)
        })
        .map(|i| certified[i])
        .collect();
    let tried: Vec<_> = tried.iter().copied().step_by(step).collect();
    let boundaries = crate::prove::continuation::verdict_boundaries(&doc.segments);
    for (k, (area, (label, pick))) in panels
        .iter()
        .take(2)
        .zip([
            (
                "half_phi",
                (|s: &crate::prove::continuation::Segment| s.half_phi)
                    as fn(&crate::prove::continuation::Segment) -> Option<[f64; 2]>,
            ),
            ("torso_rate", |s: &crate::prove::continuation::Segment| {
                s.torso_rate
            }),
        ])
        .enumerate()
    {
        let root_of = |s: &crate::prove::continuation::Segment| s.root[k];
        let mut lo = tried
            .iter()
            .map(|s| root_of(s))
            .fold(f64::INFINITY, f64::min);
        let mut hi = tried
            .iter()
            .map(|s| root_of(s))
            .fold(f64::NEG_INFINITY, f64::max);
        for s in &certified {
            if let Some([a, b]) = pick(s) {
                lo = lo.min(a);
                hi = hi.max(b);
            }
        }
        if !lo.is_finite() {
            (lo, hi) = (0.0, 1.0);
        }
        let pad = 0.08 * (hi - lo).max(1e-12 * lo.abs().max(1.0));
        let (y_ref, y_text) = round_for_axis(0.5 * (lo + hi), hi - lo);
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            .x_label_area_size(35)
            .y_label_area_size(110)
            .build_cartesian_2d((k_lo - k_pad)..(k_hi + k_pad), (lo - pad)..(hi + pad))?;
        chart
            .configure_mesh()
            .y_desc(offset_caption(label, &y_text))
            .x_desc(k_desc.as_str())
            .x_label_formatter(&k_fmt)
            .y_label_formatter(&|y| tick(y - y_ref, hi - lo))
            .label_style((FONT, 13))
            .draw()?;
        chart
            .draw_series(LineSeries::new(
                tried.iter().map(|s| (s.centre, root_of(s))),
                GREY.stroke_width(1),
            ))?
            .label("f64 branch (segment centres)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], GREY));
        // The tube itself: x0 + x′(κ − κ0) ± |Y| over the segment.
        chart
            .draw_series(certified.iter().filter_map(|s| {
                let y = s.y?[k][1];
                let at = |kappa: f64| s.root[k] + s.tangent[k] * (kappa - s.centre);
                pick(s)?;
                Some(Polygon::new(
                    vec![
                        (s.lo, at(s.lo) - y),
                        (s.hi, at(s.hi) - y),
                        (s.hi, at(s.hi) + y),
                        (s.lo, at(s.lo) + y),
                    ],
                    colour(s).mix(0.8).filled(),
                ))
            }))?
            .label("certified tube (red: the ground must pull; green: contact holds; purple: not admissible)")
            .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 18, y + 5)], PULL.filled()));
        // Markers at the certified segments' centres, visible however narrow the tubes are.
        chart.draw_series(
            certified
                .iter()
                .map(|s| Circle::new((s.centre, s.root[k]), 4, colour(s).filled())),
        )?;
        // Each located verdict change, however narrow, as a line (and, once, its numbers).
        for (i, b) in boundaries.iter().enumerate() {
            let x = 0.5 * (b.lo + b.hi);
            chart.draw_series(LineSeries::new(
                [(x, lo - pad), (x, hi + pad)],
                RED.stroke_width(2),
            ))?;
            if k == 0 {
                chart.draw_series(std::iter::once(Text::new(
                    b.describe(&doc.parameter),
                    (
                        k_lo,
                        lo - pad + (0.08 + 0.07 * i as f64) * (hi - lo + 2.0 * pad),
                    ),
                    (FONT, 13).into_font().color(&RED),
                )))?;
            }
        }
        series_labels(&mut chart, SeriesLabelPosition::UpperLeft, 13)?;
    }
    // Widths: segment widths and the offset boxes.
    let log = |v: f64| v.max(1e-300).log10();
    let mut ys: Vec<f64> = certified.iter().map(|s| log(s.width())).collect();
    ys.extend(
        certified
            .iter()
            .filter_map(|s| s.y.map(|y| log(y[1][1].max(y[0][1])))),
    );
    let (w_lo, w_hi) = if ys.is_empty() {
        (-12.0, 0.0)
    } else {
        (
            ys.iter().cloned().fold(f64::INFINITY, f64::min) - 0.5,
            ys.iter().cloned().fold(f64::NEG_INFINITY, f64::max) + 1.0,
        )
    };
    let mut chart = ChartBuilder::on(&panels[2])
        .margin(12)
        .x_label_area_size(35)
        .y_label_area_size(110)
        .build_cartesian_2d((k_lo - k_pad)..(k_hi + k_pad), w_lo..w_hi)?;
    chart
        .configure_mesh()
        .y_desc("log10 width")
        .x_desc(k_desc.as_str())
        .x_label_formatter(&k_fmt)
        .label_style((FONT, 13))
        .draw()?;
    chart
        .draw_series(
            certified
                .iter()
                .map(|s| Circle::new((s.centre, log(s.width())), 3, STANCE.filled())),
        )?
        .label("segment width (κ_hi − κ_lo)")
        .legend(|(x, y)| Circle::new((x + 9, y), 3, STANCE.filled()));
    chart
        .draw_series(certified.iter().filter_map(|s| {
            s.y.map(|y| Circle::new((s.centre, log(y[1][1].max(y[0][1]))), 3, SWING.filled()))
        }))?
        .label("proved offset box |Y| (the tube's radius around the tangent line)")
        .legend(|(x, y)| Circle::new((x + 9, y), 3, SWING.filled()));
    series_labels(&mut chart, SeriesLabelPosition::UpperLeft, 13)?;
    // The coverage strip over the whole range.
    let [r_lo, r_hi] = doc.range;
    let (s_ref, s_text) = round_for_axis(0.5 * (r_lo + r_hi), r_hi - r_lo);
    let mut chart = ChartBuilder::on(&strip)
        .margin(12)
        .margin_top(0)
        .x_label_area_size(30)
        .y_label_area_size(110)
        .build_cartesian_2d(r_lo..r_hi, 0.0..1.0)?;
    chart
        .configure_mesh()
        .disable_y_mesh()
        .disable_y_axis()
        .x_desc(format!(
            "{} over the whole range. Certified: red (the ground must pull), green (contact holds), purple (not admissible); black: not certified; grey: not attempted",
            offset_caption(&doc.parameter, &s_text)
        ))
        .x_label_formatter(&|x| tick(x - s_ref, r_hi - r_lo))
        .label_style((FONT, 12))
        .draw()?;
    let min_w = 2.0 * (r_hi - r_lo) / 1100.0;
    // Runs of adjacent segments of one colour as one rectangle each.
    let mut runs: Vec<(f64, f64, RGBColor)> = Vec::new();
    for s in &doc.segments {
        let c = match s.outcome {
            SegmentOutcome::Certified => colour(s),
            SegmentOutcome::NotCertified => BLACK,
            SegmentOutcome::NotAttempted => RGBColor(210, 210, 210),
        };
        match runs.last_mut() {
            Some((_, hi, rc)) if *hi == s.lo && *rc == c => *hi = s.hi,
            _ => runs.push((s.lo, s.hi, c)),
        }
    }
    chart.draw_series(runs.iter().map(|&(lo, hi, c)| {
        let w = (hi - lo).max(min_w);
        let x0 = (lo + hi) / 2.0 - w / 2.0;
        Rectangle::new([(x0, 0.1), (x0 + w, 0.9)], c.filled())
    }))?;
    root.present()?;
    Ok(())
}
