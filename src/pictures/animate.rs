//! An animated SVG of the walker walking several steps.
//!
//! plotters draws still images only, so this figure is written directly: a few `<line>` and
//! `<circle>` elements whose coordinates are animated with SMIL `<animate>` (no scripts, so it
//! plays in browsers and in an `<img>` tag). One step of the f64 gait is sampled evenly in time;
//! the steps that follow are the same motion with the legs' roles exchanged and the stance foot
//! moved forward by the step length, which is exactly what the gait's period-one symmetry says.
//! The stance foot turns red where the ground must pull on it (`F_y < 0`), and a timeline under
//! the walker shows where in the step the animation is, with the pull stretches shaded.
//! Approximate (f64) data only.

use crate::models::gomes_ruina as model;
use crate::pictures::plot::{pose, GaitSamples, PlotError};
use std::fmt::Write as _;
use std::path::Path;

/// The animation's layout.
#[derive(Clone, Copy, Debug)]
pub struct WalkSettings {
    /// Number of steps shown.
    pub steps: usize,
    /// Frames per step (evenly spaced in time).
    pub frames_per_step: usize,
    /// Seconds of animation per unit of the model's time `√(l/g)`.
    pub seconds_per_time_unit: f64,
}

impl Default for WalkSettings {
    fn default() -> Self {
        WalkSettings {
            steps: 4,
            frames_per_step: 48,
            seconds_per_time_unit: 1.0,
        }
    }
}

/// Pixels per unit of length, and the margins around the walk.
const SCALE: f64 = 160.0;
const MARGIN: f64 = 0.9;
const LEG_A: &str = "#1f5ab4";
const LEG_B: &str = "#dc6414";
const TORSO: &str = "#1e8c3c";
const PULL: &str = "#e63c3c";

/// The step length: where the swing foot lands at `t = 2 t*`, measured from the stance foot.
pub fn step_length(g: &GaitSamples) -> f64 {
    let end = g.state_at(g.period());
    pose(&g.params, &end, 0.0).swing_foot.0
}

/// One animated attribute: `attribute` takes `values` in turn over `dur` seconds, forever.
fn animate(attribute: &str, values: &[f64], dur: f64, discrete: bool) -> String {
    let list: Vec<String> = values.iter().map(|v| format!("{v:.4}")).collect();
    format!(
        r#"<animate attributeName="{attribute}" dur="{dur:.3}s" repeatCount="indefinite"{} values="{}"/>"#,
        if discrete {
            r#" calcMode="discrete""#
        } else {
            ""
        },
        list.join(";")
    )
}

/// The animated SVG document of the walker walking `settings.steps` steps of the gait `g`.
pub fn walking_svg(g: &GaitSamples, settings: &WalkSettings) -> String {
    let steps = settings.steps.max(1);
    let fps = settings.frames_per_step.max(2);
    let period = g.period();
    let length = step_length(g);
    let n = steps * fps + 1;
    // World coordinates of every frame; leg A is the stance leg in even steps.
    let mut cols: Vec<Vec<f64>> = (0..13).map(|_| Vec::with_capacity(n)).collect();
    let mut foot_colour: Vec<bool> = Vec::with_capacity(n);
    let mut y_max: f64 = 0.0;
    for f in 0..n {
        let (k, j) = (f / fps, f % fps);
        let t = period * j as f64 / fps as f64;
        let x = g.state_at(t);
        let p = pose(&g.params, &x, k as f64 * length);
        let (a, b) = if k % 2 == 0 {
            (p.stance_foot, p.swing_foot)
        } else {
            (p.swing_foot, p.stance_foot)
        };
        let row = [
            a.0,
            a.1,
            b.0,
            b.1,
            p.hip.0,
            p.hip.1,
            p.torso_top.0,
            p.torso_top.1,
            p.stance_foot.0,
            p.coms[2].0,
            p.coms[2].1,
            p.swing_foot.0,
            p.swing_foot.1,
        ];
        for (c, v) in cols.iter_mut().zip(row) {
            c.push(v);
        }
        y_max = y_max.max(p.hip.1).max(p.torso_top.1);
        foot_colour.push(model::ground_reaction(&g.params, &x)[1] < 0.0);
    }
    // The trailing foot starts one step behind the stance foot.
    let x_min = -length.abs() - 0.3;
    let x_max = steps as f64 * length + MARGIN;
    let y_top = y_max + 0.35;
    let timeline = 0.45;
    let width = (x_max - x_min) * SCALE;
    let height = (y_top + timeline + 0.2) * SCALE;
    // Screen coordinates: x right, y down from the top.
    let sx = |x: f64| (x - x_min) * SCALE;
    let sy = |y: f64| (y_top - y) * SCALE;
    let px = |c: &[f64]| c.iter().map(|&v| sx(v)).collect::<Vec<_>>();
    let py = |c: &[f64]| c.iter().map(|&v| sy(v)).collect::<Vec<_>>();
    let dur = steps as f64 * period * settings.seconds_per_time_unit;
    let ground = sy(0.0);

    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.1} {height:.1}" font-family="sans-serif">"#
    );
    let _ = writeln!(
        s,
        r#"<title>The Gomes–Ruina walker: {steps} steps of the collisionless gait</title>"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="12" y="22" font-size="16">Gomes–Ruina walker, {steps} steps: half_phi = {:.6}, torso_rate = {:.5}, period {:.4}</text>"#,
        g.root[0], g.root[1], period
    );
    let _ = writeln!(
        s,
        r#"<text x="12" y="42" font-size="14">blue and orange: the two legs; green: the torso; the stance foot turns red where the ground must pull</text>"#
    );
    // The ground and the footprints.
    let _ = writeln!(
        s,
        r##"<line x1="0" y1="{ground:.1}" x2="{width:.1}" y2="{ground:.1}" stroke="#555" stroke-width="2"/>"##
    );
    for k in 0..=steps {
        let x = sx(k as f64 * length);
        let _ = writeln!(
            s,
            r##"<line class="footprint" x1="{:.1}" y1="{ground:.1}" x2="{:.1}" y2="{:.1}" stroke="#999" stroke-width="2"/>"##,
            x - 8.0,
            x + 8.0,
            ground + 6.0
        );
    }
    // The swing foot's path over the walk, faint.
    let path: Vec<String> = (0..n)
        .map(|i| format!("{:.1},{:.1}", sx(cols[11][i]), sy(cols[12][i])))
        .collect();
    let _ = writeln!(
        s,
        r##"<polyline points="{}" fill="none" stroke="#bbb" stroke-dasharray="4 3"/>"##,
        path.join(" ")
    );
    // Legs and torso.
    for (name, colour, (x1, y1, x2, y2)) in [
        ("leg-a", LEG_A, (4, 5, 0, 1)),
        ("leg-b", LEG_B, (4, 5, 2, 3)),
        ("torso", TORSO, (4, 5, 6, 7)),
    ] {
        let _ = writeln!(
            s,
            r#"<line id="{name}" stroke="{colour}" stroke-width="6" stroke-linecap="round">{}{}{}{}</line>"#,
            animate("x1", &px(&cols[x1]), dur, false),
            animate("y1", &py(&cols[y1]), dur, false),
            animate("x2", &px(&cols[x2]), dur, false),
            animate("y2", &py(&cols[y2]), dur, false),
        );
    }
    let _ = writeln!(
        s,
        r##"<circle id="torso-com" r="5" fill="{TORSO}">{}{}</circle>"##,
        animate("cx", &px(&cols[9]), dur, false),
        animate("cy", &py(&cols[10]), dur, false)
    );
    let _ = writeln!(
        s,
        r##"<circle id="hip" r="7" fill="black">{}{}</circle>"##,
        animate("cx", &px(&cols[4]), dur, false),
        animate("cy", &py(&cols[5]), dur, false)
    );
    // The stance foot: red while the ground pulls.
    let fill: Vec<String> = foot_colour
        .iter()
        .map(|&pull| if pull { PULL } else { "#333" }.to_string())
        .collect();
    let _ = writeln!(
        s,
        r#"<circle id="stance-foot" cy="{ground:.1}" r="7">{}<animate attributeName="fill" dur="{dur:.3}s" repeatCount="indefinite" calcMode="discrete" values="{}"/></circle>"#,
        animate("cx", &px(&cols[8]), dur, true),
        fill.join(";")
    );
    // The timeline: one step, with the pull stretches shaded and a moving cursor.
    let (t0, t1) = (sx(0.0), sx(length.max(1.0)));
    let ty = ground + 0.22 * SCALE;
    let th = 0.12 * SCALE;
    let _ = writeln!(
        s,
        r##"<rect x="{t0:.1}" y="{ty:.1}" width="{:.1}" height="{th:.1}" fill="#eee" stroke="#999"/>"##,
        t1 - t0
    );
    for [a, b] in &g.pull_intervals {
        let xa = t0 + (t1 - t0) * a / period;
        let xb = t0 + (t1 - t0) * b / period;
        let _ = writeln!(
            s,
            r#"<rect class="pull" x="{xa:.1}" y="{ty:.1}" width="{:.1}" height="{th:.1}" fill="{PULL}" fill-opacity="0.45"/>"#,
            (xb - xa).max(0.5)
        );
    }
    // The cursor sweeps the timeline once per step.
    let step_dur = period * settings.seconds_per_time_unit;
    let cursor = [t0, t1];
    let _ = writeln!(
        s,
        r#"<line id="cursor" y1="{:.1}" y2="{:.1}" stroke="black" stroke-width="2">{}{}</line>"#,
        ty - 4.0,
        ty + th + 4.0,
        animate("x1", &cursor, step_dur, false),
        animate("x2", &cursor, step_dur, false)
    );
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" font-size="14">one step, t/T from 0 to 1; shaded: F_y &lt; 0 (the ground pulls)</text>"#,
        t1 + 12.0,
        ty + th - 2.0
    );
    let _ = writeln!(s, "</svg>");
    s
}

/// Write [`walking_svg`] to `path`.
pub fn write_walking_svg(
    g: &GaitSamples,
    settings: &WalkSettings,
    path: &Path,
) -> Result<(), PlotError> {
    std::fs::write(path, walking_svg(g, settings)).map_err(|e| PlotError {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}
