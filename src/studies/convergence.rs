//! The paper's Fig. 3: how the root found with fixed-step RK4 converges as the step shrinks.
//!
//! For step sizes `h_j = 10^(log10_h_max − j/per_decade)` the root of the RK4 + Hénon shooting
//! map ([`search::shooting_map_rk4`]) is found by Newton ([`search::newton`]) from the guess and
//! compared with a tight reference root (the default Taylor search). The relative error falls as
//! `h⁴` (a fourth-order method) until round-off, which grows with the number of steps, takes over.
//!
//! The paper estimated the error without the true root, from two consecutive step sizes
//! (Richardson): `|x_j − x_{j+1}| / (1 − C⁴)`, `C = h_{j+1}/h_j`. That estimate is kept too.
//!
//! Approximate throughout: nothing here is part of a proof.

use crate::models::gomes_ruina::Params;
use crate::studies::search::{self, SearchError};

/// The sweep of step sizes and the Newton settings of each run.
#[derive(Clone, Copy, Debug)]
pub struct ConvergenceSettings {
    /// `log10` of the largest step.
    pub log10_h_max: f64,
    /// `log10` of the smallest step (reached to within half a sweep interval).
    pub log10_h_min: f64,
    /// Step sizes per decade (the paper: 5, so `h_{j+1} = 10^−0.2 h_j`).
    pub per_decade: u32,
    /// Newton stops at `|H|∞` below this, then polishes (see [`search::newton`]).
    pub tolerance: f64,
    /// Newton iterations at most.
    pub max_iterations: usize,
    /// Longest integration before giving up on the section.
    pub t_max: f64,
}

impl Default for ConvergenceSettings {
    fn default() -> Self {
        ConvergenceSettings {
            log10_h_max: -1.0,
            log10_h_min: -5.4,
            per_decade: 5,
            tolerance: 1e-10,
            max_iterations: 30,
            t_max: 20.0,
        }
    }
}

impl ConvergenceSettings {
    /// `(log10 h, h)` of every run, largest step first.
    pub fn steps(&self) -> Vec<(f64, f64)> {
        let n = ((self.log10_h_max - self.log10_h_min) * self.per_decade as f64).round() as i64;
        (0..=n.max(0))
            .map(|j| {
                let e = self.log10_h_max - j as f64 / self.per_decade as f64;
                (e, 10f64.powf(e))
            })
            .collect()
    }
}

/// One run of the sweep.
#[derive(Clone, Debug)]
pub struct ConvergencePoint {
    /// `log10` of the step size, as swept.
    pub log10_h: f64,
    /// The step size.
    pub h: f64,
    /// The RK4 root `(half_phi, torso_rate)`, or why Newton gave none.
    pub root: Result<[f64; 2], SearchError>,
    /// `|H|∞` at the root (NaN without a root).
    pub residual: f64,
    /// Number of map evaluations Newton made.
    pub evaluations: usize,
    /// Relative error of each coordinate against the reference (NaN without a root).
    pub rel_err: [f64; 2],
    /// The paper's error estimate from this run and the next smaller step (NaN if unavailable).
    pub richardson: [f64; 2],
}

/// A least-squares line `log10 e = slope · log10 h + intercept` through a range of runs.
#[derive(Clone, Copy, Debug)]
pub struct LineFit {
    pub slope: f64,
    pub intercept: f64,
    /// `log10 h` range of the runs used.
    pub log10_h_range: [f64; 2],
    /// Number of runs used.
    pub points: usize,
}

/// The sweep, the reference, and what the errors show.
#[derive(Clone, Debug)]
pub struct ConvergenceStudy {
    /// The reference root `(half_phi, torso_rate)`.
    pub reference: [f64; 2],
    pub points: Vec<ConvergencePoint>,
    /// The round-off floor of each coordinate: the median relative error of the runs from the
    /// step size at which the error stops falling on to the smallest step.
    pub floor: [f64; 2],
    /// `log10 h` at which the floor of each coordinate starts.
    pub floor_from: [f64; 2],
    /// Fit over the straight-line (truncation-dominated) runs of each coordinate, if at least
    /// three runs qualify (see [`study`] for the rule).
    pub fit: [Option<LineFit>; 2],
}

/// Run the sweep: Newton on the RK4 map from `guess` at each step size, compared with
/// `reference`.
///
/// The floor of each coordinate starts where its error, read from the largest step down, is
/// smallest; its level is the median error from there on. The straight-line region is the
/// longest run of consecutive steps before that point with errors at least 100 times the floor
/// and local slopes (between neighbours) within `4 ± 0.5`.
pub fn study(
    p: &Params<f64>,
    guess: [f64; 2],
    reference: [f64; 2],
    settings: &ConvergenceSettings,
) -> ConvergenceStudy {
    let mut points: Vec<ConvergencePoint> = settings
        .steps()
        .into_iter()
        .map(|(log10_h, h)| {
            let evaluations = std::cell::Cell::new(0usize);
            let map = |aw: [f64; 2]| {
                evaluations.set(evaluations.get() + 1);
                search::shooting_map_rk4(p, aw, h, settings.t_max)
            };
            let r = search::newton(guess, settings.max_iterations, settings.tolerance, &map);
            let (root, residual, rel_err) = match r {
                Ok(r) => (
                    Ok(r.aw),
                    r.map.h[0].abs().max(r.map.h[1].abs()),
                    std::array::from_fn(|i| ((r.aw[i] - reference[i]) / reference[i]).abs()),
                ),
                Err(e) => (Err(e), f64::NAN, [f64::NAN; 2]),
            };
            ConvergencePoint {
                log10_h,
                h,
                root,
                residual,
                evaluations: evaluations.get(),
                rel_err,
                richardson: [f64::NAN; 2],
            }
        })
        .collect();
    for j in 0..points.len().saturating_sub(1) {
        if let (Ok(x), Ok(y)) = (&points[j].root, &points[j + 1].root) {
            let c4 = (points[j + 1].h / points[j].h).powi(4);
            points[j].richardson =
                std::array::from_fn(|i| ((x[i] - y[i]) / (1.0 - c4) / reference[i]).abs());
        }
    }
    let (floor, floor_from, fit) = analyse(&points);
    ConvergenceStudy {
        reference,
        points,
        floor,
        floor_from,
        fit,
    }
}

/// Locate the floor and fit the straight-line part, per coordinate (the rule of [`study`]):
/// 100 times the floor keeps round-off from bending the line, and the slope band leaves out the
/// largest steps, not yet in the asymptotic regime.
type Analysis = ([f64; 2], [f64; 2], [Option<LineFit>; 2]);

fn analyse(points: &[ConvergencePoint]) -> Analysis {
    let mut floor = [f64::NAN; 2];
    let mut floor_from = [f64::NAN; 2];
    let mut fit = [None, None];
    for c in 0..2 {
        let ok: Vec<(f64, f64)> = points
            .iter()
            .filter(|q| q.rel_err[c].is_finite() && q.rel_err[c] > 0.0)
            .map(|q| (q.log10_h, q.rel_err[c].log10()))
            .collect();
        if ok.is_empty() {
            continue;
        }
        let imin = ok
            .iter()
            .enumerate()
            .min_by(|a, b| a.1 .1.total_cmp(&b.1 .1))
            .map(|(i, _)| i)
            .unwrap_or(0);
        let mut tail: Vec<f64> = ok[imin..].iter().map(|&(_, e)| e).collect();
        tail.sort_by(f64::total_cmp);
        let median = tail[tail.len() / 2];
        floor[c] = 10f64.powf(median);
        floor_from[c] = ok[imin].0;
        let above = |i: usize| ok[i].1 >= median + 2.0;
        let joined = |i: usize| {
            let s = (ok[i + 1].1 - ok[i].1) / (ok[i + 1].0 - ok[i].0);
            above(i) && above(i + 1) && (s - 4.0).abs() <= 0.5
        };
        // Longest run [start, end] of points linked by admissible slopes.
        let (mut best, mut start) = ((0, 0), 0);
        for i in 0..imin {
            if !joined(i) {
                start = i + 1;
            } else if i + 1 - start > best.1 - best.0 {
                best = (start, i + 1);
            }
        }
        if best.1 > best.0 {
            fit[c] = least_squares(&ok[best.0..=best.1]);
        }
    }
    (floor, floor_from, fit)
}

fn least_squares(xy: &[(f64, f64)]) -> Option<LineFit> {
    if xy.len() < 3 {
        return None;
    }
    let n = xy.len() as f64;
    let mx = xy.iter().map(|p| p.0).sum::<f64>() / n;
    let my = xy.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = xy.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = xy.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let slope = sxy / sxx;
    let lo = xy.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let hi = xy.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
    Some(LineFit {
        slope,
        intercept: my - slope * mx,
        log10_h_range: [lo, hi],
        points: xy.len(),
    })
}

impl ConvergenceStudy {
    /// The table as CSV, one run a line.
    pub fn to_csv(&self) -> String {
        let mut s = String::from(
            "log10_h,h,half_phi,torso_rate,rel_err_half_phi,rel_err_torso_rate,\
             richardson_half_phi,richardson_torso_rate,residual,map_evaluations,note\n",
        );
        for q in &self.points {
            let (a, w, note) = match &q.root {
                Ok([a, w]) => (format!("{a:.17e}"), format!("{w:.17e}"), String::new()),
                Err(e) => (
                    "nan".into(),
                    "nan".into(),
                    e.to_string().replace([',', '"'], " "),
                ),
            };
            s += &format!(
                "{:.2},{:.17e},{a},{w},{:.6e},{:.6e},{:.6e},{:.6e},{:.3e},{},{note}\n",
                q.log10_h,
                q.h,
                q.rel_err[0],
                q.rel_err[1],
                q.richardson[0],
                q.richardson[1],
                q.residual,
                q.evaluations
            );
        }
        s
    }
}
