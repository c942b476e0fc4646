//! The pieces a range is split into, the survey's spots and gaps, and the certified coverage of a
//! range by segments.

use super::segment::*;
use super::*;
use serde::{Deserialize, Serialize};

/// Split `[from, to]` into pieces that each start next to `start` (the parameter value whose
/// f64 root is known): `start` itself if inside, else the nearer end. Returns `(lo, hi, start)`.
pub fn pieces(from: f64, to: f64, start: f64, n: usize) -> Vec<(f64, f64, f64)> {
    let n = n.max(1);
    let s = start.clamp(from, to);
    let mut out = Vec::new();
    let sides: Vec<(f64, f64)> = if s > from && s < to {
        vec![(s, to), (from, s)]
    } else {
        vec![(from, to)]
    };
    let per_side = n.div_ceil(sides.len());
    for (a, b) in sides {
        for i in 0..per_side {
            let lo = a + (b - a) * i as f64 / per_side as f64;
            let hi = if i + 1 == per_side {
                b
            } else {
                a + (b - a) * (i + 1) as f64 / per_side as f64
            };
            // Each piece starts at its end nearer to s.
            let st = if (lo - s).abs() <= (hi - s).abs() {
                lo
            } else {
                hi
            };
            out.push((lo, hi, st));
        }
    }
    out
}

/// The spots of a survey: `n` parameter values at the centres of `n` equal cells of
/// `[lo, hi]`, each with a segment of `width` around it (inside its cell). Returns
/// `(κ_lo, κ_hi, centre)`.
pub fn survey_spots(lo: f64, hi: f64, n: usize, width: f64) -> Vec<(f64, f64, f64)> {
    let n = n.max(1);
    let cell = (hi - lo) / n as f64;
    let half = 0.5 * width.min(cell);
    (0..n)
        .map(|i| {
            let centre = lo + cell * (i as f64 + 0.5);
            ((centre - half).max(lo), (centre + half).min(hi), centre)
        })
        .collect()
}

/// Fill the gaps of `[lo, hi]` between `segments` with not-attempted segments giving `why`, so
/// that the document accounts for the whole range.
pub fn fill_gaps(
    mut segments: Vec<Segment>,
    lo: f64,
    hi: f64,
    anchor: &BranchPoint,
    why: &str,
) -> Vec<Segment> {
    segments.sort_by(|a, b| a.lo.partial_cmp(&b.lo).unwrap_or(std::cmp::Ordering::Equal));
    let mut out = Vec::with_capacity(2 * segments.len() + 1);
    let mut at = lo;
    let gap = |a: f64, b: f64| {
        let mut g = Segment::unproved(a, b, anchor, SegmentOutcome::NotAttempted, why.into());
        g.centre = g.centre.clamp(a, b);
        g
    };
    for s in segments {
        if s.lo > at {
            out.push(gap(at, s.lo));
        }
        at = at.max(s.hi);
        out.push(s);
    }
    if at < hi {
        out.push(gap(at, hi));
    }
    out
}

/// The exact union of the parameter intervals of `segments` that satisfy `keep`, clipped to
/// `[from, to]`: sorted, and adjacent intervals (sharing an endpoint as exact doubles) joined.
/// Only comparisons of doubles: no rounding, no tolerance.
pub fn union_of(
    segments: &[Segment],
    from: f64,
    to: f64,
    keep: impl Fn(&Segment) -> bool,
) -> Vec<[f64; 2]> {
    let mut parts: Vec<[f64; 2]> = segments
        .iter()
        .filter(|s| keep(s))
        .map(|s| [s.lo.max(from), s.hi.min(to)])
        .filter(|[a, b]| a < b)
        .collect();
    parts.sort_by(|a, b| a[0].total_cmp(&b[0]));
    let mut out: Vec<[f64; 2]> = Vec::with_capacity(parts.len());
    for p in parts {
        match out.last_mut() {
            Some(last) if p[0] <= last[1] => last[1] = last[1].max(p[1]),
            _ => out.push(p),
        }
    }
    out
}

/// The total length of disjoint intervals, in f64 (a summary for readers; the claim is the
/// union itself).
pub fn length_of(parts: &[[f64; 2]]) -> f64 {
    parts.iter().map(|[a, b]| b - a).sum()
}

/// What a document covers, as exact unions of certified segments.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Coverage {
    /// Where a unique gait is proved in its tube.
    pub certified: Vec<[f64; 2]>,
    /// Where, in addition, the paper's conditions are proved to hold.
    pub admissible: Vec<[f64; 2]>,
    /// Where, in addition, they are proved to fail.
    pub inadmissible: Vec<[f64; 2]>,
}

impl Coverage {
    /// The coverage of `[from, to]` by `segments` (taken as they claim).
    pub fn of(segments: &[Segment], from: f64, to: f64) -> Self {
        let certified = |s: &Segment| s.outcome == SegmentOutcome::Certified;
        Coverage {
            certified: union_of(segments, from, to, certified),
            admissible: union_of(segments, from, to, Segment::counts),
            inadmissible: union_of(segments, from, to, Segment::proved_inadmissible),
        }
    }

    /// Whether the admissible part is all of `[from, to]`.
    pub fn admissible_everywhere(&self, from: f64, to: f64) -> bool {
        self.admissible == [[from, to]]
    }

    /// Whether the certified part (admissible or not) is all of `[from, to]`.
    pub fn certified_everywhere(&self, from: f64, to: f64) -> bool {
        self.certified == [[from, to]]
    }
}

/// The fraction of `[from, to]` covered by segments that are certified and admissible.
pub fn certified_fraction(segments: &[Segment], from: f64, to: f64) -> f64 {
    fraction_of(&Coverage::of(segments, from, to).admissible, from, to)
}

pub(crate) fn fraction_of(parts: &[[f64; 2]], from: f64, to: f64) -> f64 {
    if to > from {
        length_of(parts) / (to - from)
    } else {
        0.0
    }
}
