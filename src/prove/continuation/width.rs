//! The width controller and the run over one piece: each segment's width from what the last
//! attempt measured (steering), shrinking on failure, and the refinement of undecided segments.

use super::segment::*;
use super::*;
use crate::arith::interval::Interval as I;
use crate::flow::enclose::EncloseSettings;
use crate::flow::taylor::WalkerSeries;
use crate::models::gomes_ruina::Params;
use crate::prove::certify::Verdict;

/// What a segment's attempt measured, to steer the next one.
#[derive(Clone, Copy, Debug, Default)]
pub struct Steering {
    /// The radii `2 |C·G(0, [κ])|` (plus rounding), when `G(0, [κ])` was enclosed.
    pub needed: Option<[f64; 2]>,
    /// The last C¹ run's contraction in `Y`'s own scale ([`krawczyk::scaled_contraction`]).
    pub scaled_contraction: Option<f64>,
}

/// A guess at `Y`'s radii for a segment of width `width`, from the radii `2 |C·G(0, [κ])|`
/// (`needed`) of a segment of width `previous`: where segments are widest `|Y|` grows like
/// `w^2.8`, so the guess scales by the cube when growing and by `w^2.5` when shrinking (both a
/// little generous). Only for widths from half to 1.25 times `previous` (further out, near the
/// rounding floor `|Y|` grows more slowly and a guess would be far off): `None` otherwise.
pub fn scaled_radius(needed: [f64; 2], previous: f64, width: f64) -> Option<[f64; 2]> {
    let ratio = width / previous;
    let scale = if ratio >= 1.0 {
        ratio.powi(3)
    } else {
        ratio.powf(2.5)
    };
    (ratio.is_finite() && (0.5..=1.25).contains(&ratio)).then(|| needed.map(|r| r * scale))
}

/// The integrator's settings for continuation segments: Taylor order 14, the C¹ run's at 8, and
/// a step tolerance of 1e-13. A segment's enclosures are about 1e-7 wide, so the single gait's
/// 1e-18 tolerance and order 20 only cost time: measured on one segment of width 1.6e-4 at
/// spring 1.3, these take 0.51 s against 0.67 s, with a slightly smaller `‖I − C·D_yG‖` (more,
/// shorter steps wrap less). The Jacobian's split `J0 + J1 Δ` to order 4 only (above it, the
/// coefficients over the hull): the segment's C¹ run a fifth cheaper, its contraction 2 to 5%
/// larger at the same width. Recorded in every document and re-run by `verify`.
pub fn segment_settings() -> EncloseSettings {
    EncloseSettings {
        order: 14,
        jacobian_order: 8,
        point_jacobian_order: 4,
        split_jacobian_order: Some(4),
        step_tolerance: 1e-13,
        ..EncloseSettings::default()
    }
}

/// How a run covers its range.
#[derive(Clone, Debug)]
pub struct ContinuationSettings {
    pub index: usize,
    /// The range, as doubles enclosing the decimals asked for.
    pub from: f64,
    pub to: f64,
    /// First segment width, and the bounds of the adaptive width.
    pub initial_width: f64,
    pub min_width: f64,
    pub max_width: f64,
    /// Segments tried per piece before giving up on the rest of it.
    pub max_segments: usize,
    /// Pieces run in parallel.
    pub threads: usize,
    pub enclose: EncloseSettings,
    pub tolerance: f64,
    /// A certified segment whose paper's conditions or unilateral contact is undecided is
    /// bisected until its parts are decided or narrower than this (0: never), so that a verdict
    /// boundary is located to a few times this width.
    pub refine_width: f64,
}

/// The segment width, steered by the contraction measured in `Y`'s own scale (steering only:
/// any widths give valid segments).
///
/// With `Y = 2 |C·G(0, [κ])|`, `K(Y) ⊂ int Y` needs the scaled contraction
/// `s = ‖D⁻¹ |I − C·DH| D‖∞` (`D = diag(Y)`, [`krawczyk::scaled_contraction`]) below about ½, and
/// along a branch `s` grows like a power of the width (about `w^3.3` on the walker's, above a
/// rounding floor near 1e-3). So every next width is the one predicted to reach
/// [`TARGET_SCALED_CONTRACTION`], with the exponent fitted from the last two measurements above
/// the floor (certified or failed; 3 until then, and within 2 to 4), growing by 8 at most
/// (and by 8 from below the floor).
/// A failure with a measured `s` steps back to the width predicted from it (at most 0.9 of the
/// failed one), and lowers the target if the failure came below it; without one, a failure
/// takes 0.7 of the width (0.25 before any success).
pub(super) struct WidthControl {
    pub(super) width: f64,
    pub(super) min: f64,
    pub(super) max: f64,
    pub(super) target: f64,
    pub(super) exponent: f64,
    /// The last certified segment's width and `s`.
    pub(super) last: Option<(f64, f64)>,
}

/// The scaled contraction the width controller aims at: `K(Y)` then fills about 0.9 of `Y`.
pub(super) const TARGET_SCALED_CONTRACTION: f64 = 0.4;

/// Below this, `s` is mostly rounding and says little about how it grows with the width.
pub(super) const SCALED_CONTRACTION_FLOOR: f64 = 0.02;

impl WidthControl {
    pub(super) fn new(width: f64, min: f64, max: f64) -> Self {
        WidthControl {
            width: width.clamp(min, max),
            min,
            max,
            target: TARGET_SCALED_CONTRACTION,
            exponent: 3.0,
            last: None,
        }
    }

    /// Refit the exponent from the last certified segment and a new measurement.
    pub(super) fn fit(&mut self, width: f64, s: f64) {
        if let Some((w0, s0)) = self.last {
            let ratio = width / w0;
            if (ratio - 1.0).abs() > 0.05 && s0.min(s) >= SCALED_CONTRACTION_FLOOR {
                let e = (s / s0).ln() / ratio.ln();
                if e.is_finite() {
                    self.exponent = e.clamp(2.0, 4.0);
                }
            }
        }
    }

    /// The width predicted to reach the target from a segment of width `w` with `s` (8 times
    /// `w` from below the floor, where `s` grows slowly).
    pub(super) fn aim(&self, w: f64, s: f64) -> f64 {
        if s < SCALED_CONTRACTION_FLOOR {
            return 8.0 * w;
        }
        w * (self.target / s).powf(1.0 / self.exponent).clamp(0.5, 8.0)
    }

    pub(super) fn certified(&mut self, width: f64, scaled: Option<f64>) {
        let Some(s) = scaled.filter(|s| s.is_finite() && *s > 0.0) else {
            self.width = (width * 1.5).clamp(self.min, self.max);
            return;
        };
        self.fit(width, s);
        self.last = Some((width, s));
        self.width = self.aim(width, s).clamp(self.min, self.max);
    }

    /// A segment of width `width` (at most the controller's) failed, with the scaled contraction
    /// of its last attempt when its C¹ run got that far.
    pub(super) fn failed(&mut self, width: f64, scaled: Option<f64>) {
        // Before any success the first width was a guess: step down faster.
        let shrunk = width.min(self.width) * if self.last.is_none() { 0.25 } else { 0.7 };
        let next = match scaled.filter(|s| s.is_finite() && *s > 0.0) {
            Some(s) => {
                if self.last.is_some_and(|(w0, _)| w0 < width) {
                    self.fit(width, s);
                }
                if s < self.target {
                    self.target = (0.9 * s).max(0.25 * TARGET_SCALED_CONTRACTION);
                }
                self.aim(width, s).min(0.9 * width)
            }
            None => shrunk,
        };
        self.width = next.clamp(self.min, self.max);
    }
}

/// Certify one piece `[lo, hi]` sequentially, starting at the end `bp.kappa` (one of `lo`, `hi`)
/// and moving away from it, with widths from [`WidthControl`].
#[allow(clippy::too_many_arguments)]
pub fn run_piece(
    ws: &WalkerSeries,
    params: &Params<I>,
    p64: &Params<f64>,
    start: &BranchPoint,
    lo: f64,
    hi: f64,
    s: &ContinuationSettings,
    mut progress: impl FnMut(f64),
) -> Vec<Segment> {
    let up = start.kappa <= lo;
    let mut k = if up { lo } else { hi };
    let end = if up { hi } else { lo };
    let mut control = WidthControl::new(s.initial_width, s.min_width, s.max_width);
    let mut bp = start.clone();
    let mut out = Vec::new();
    let mut tried = 0usize;
    let mut failures_in_a_row = 0;
    // The last certified segment's width and `2 |C·G(0, [κ])|` (steering the next `Y`).
    let mut last_needed: Option<(f64, [f64; 2])> = None;
    while k != end {
        if tried >= s.max_segments {
            let (a, b) = if up { (k, end) } else { (end, k) };
            out.push(Segment::unproved(
                a,
                b,
                &bp,
                SegmentOutcome::NotAttempted,
                format!("segment budget ({}) exhausted", s.max_segments),
            ));
            break;
        }
        tried += 1;
        let width = control.width;
        // Never wider than the controller's width, and no sliver left at the end: the rest of
        // the piece when it fits, half of it when it fits in two.
        let rest = (end - k).abs();
        let step = if rest <= 2.0 * width && rest > width {
            0.5 * rest
        } else {
            width
        };
        let next = if rest <= width {
            end
        } else if up {
            k + step
        } else {
            k - step
        };
        let (a, b) = if up { (k, next) } else { (next, k) };
        let centre = a + 0.5 * (b - a);
        let centre_bp = match branch_point(
            ws,
            p64,
            s.index,
            centre,
            predict(&bp, centre),
            s.tolerance,
        ) {
            Ok(c) => c,
            Err(e) => {
                let (a2, b2) = if up { (k, end) } else { (end, k) };
                out.push(Segment::unproved(
                    a2,
                    b2,
                    &bp,
                    SegmentOutcome::NotAttempted,
                    format!("the f64 branch was lost at κ = {centre} (a fold or the end of the branch?): {e}"),
                ));
                break;
            }
        };
        let guess = last_needed.and_then(|(w, needed)| scaled_radius(needed, w, b - a));
        let (seg, steering) =
            certify_segment_near(params, s.index, a, b, &centre_bp, &s.enclose, guess);
        if seg.outcome == SegmentOutcome::Certified {
            failures_in_a_row = 0;
            control.certified(b - a, steering.scaled_contraction);
            last_needed = steering.needed.map(|n| (b - a, n));
        } else if width > s.min_width {
            control.failed(b - a, steering.scaled_contraction);
            continue;
        } else {
            failures_in_a_row += 1;
        }
        let mut budget = REFINEMENTS_PER_SEGMENT;
        let parts = refine(ws, params, p64, &centre_bp, seg, s, &mut budget);
        if up {
            out.extend(parts);
        } else {
            out.extend(parts.into_iter().rev());
        }
        k = next;
        bp = centre_bp;
        progress(k);
        if failures_in_a_row >= 3 {
            let (a2, b2) = if up { (k, end) } else { (end, k) };
            if a2 < b2 {
                out.push(Segment::unproved(
                    a2,
                    b2,
                    &bp,
                    SegmentOutcome::NotAttempted,
                    "three segments in a row failed at the smallest width".into(),
                ));
            }
            break;
        }
    }
    out
}

/// The most segments certified while refining one segment.
pub(super) const REFINEMENTS_PER_SEGMENT: usize = 400;

/// Whether a verdict that bisection can decide (the paper's conditions, unilateral contact) is
/// undecided on a certified segment.
pub(crate) fn undecided(seg: &Segment) -> bool {
    seg.outcome == SegmentOutcome::Certified
        && (seg.admissible == Some(Verdict::Undecided)
            || seg.unilateral == Some(Verdict::Undecided))
}

/// Bisect a certified segment with an undecided verdict until every part is decided or narrower
/// than `s.refine_width`, each half certified afresh around its own branch point (found from
/// `bp`, the segment's). A half that does not certify, or an exhausted `budget`, leaves its
/// parent as it was. Returns the parts in increasing order of the parameter.
pub(super) fn refine(
    ws: &WalkerSeries,
    params: &Params<I>,
    p64: &Params<f64>,
    bp: &BranchPoint,
    seg: Segment,
    s: &ContinuationSettings,
    budget: &mut usize,
) -> Vec<Segment> {
    let mid = seg.lo + 0.5 * (seg.hi - seg.lo);
    if !undecided(&seg)
        || seg.width() <= s.refine_width
        || *budget < 2
        || !(seg.lo < mid && mid < seg.hi)
    {
        return vec![seg];
    }
    *budget -= 2;
    let mut halves = Vec::with_capacity(2);
    for (a, b) in [(seg.lo, mid), (mid, seg.hi)] {
        let centre = a + 0.5 * (b - a);
        let Ok(at) = branch_point(ws, p64, s.index, centre, predict(bp, centre), s.tolerance)
        else {
            return vec![seg];
        };
        let half = certify_segment(params, s.index, a, b, &at, &s.enclose);
        if half.outcome != SegmentOutcome::Certified {
            return vec![seg];
        }
        halves.push((half, at));
    }
    halves
        .into_iter()
        .flat_map(|(half, at)| refine(ws, params, p64, &at, half, s, budget))
        .collect()
}
