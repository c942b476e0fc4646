//! Certified continuation of a model's fixed point in one parameter, with its stability, and the
//! parameter intervals where the stability verdict changes.
//!
//! Each segment `[a, b]` of the parameter (exact doubles) is proved by the parametric Krawczyk
//! test of [`crate::prove::tube`]: for every parameter value `γ` in it, exactly one fixed point
//! in the tube's slice `m + v (γ − γ̂) + Y`, and the stability verdict from mean-value
//! enclosures of the trace, the determinant and `1 ± tr + det` along the branch (second
//! derivatives from the first-derivative model). Adjacent segments share an endpoint `c`; a
//! **junction** proof at `c` (Krawczyk on the intersection of the two slices, with the parameter
//! `c`) shows that both tubes hold the same fixed point there, so the segments are one branch.
//! Where stability is undecided the segment is halved, down to a smallest width; the undecided
//! stretch between a stable and an unstable segment is the **boundary interval** of the
//! stability change.
//!
//! A model's conditions ([`crate::models::model::Model::conditions`]) are claimed per segment
//! too, over every parameter value in it at once: from a C¹ run over the box
//! `m + v (Γ − γ̂) + (K(Y) ∩ Y)` (which holds every one of the segment's fixed points, by the
//! Krawczyk test) with the parameter interval `Γ` carried in the Lohner set. Where a condition is
//! undecided the segment is halved down to a refinement width, so that the stretch where a
//! condition changes from holding to failing is located as a **condition boundary**; the range
//! is admissible when every required condition holds on every segment. Steering (the predictor,
//! the widths, the tube's centre and slope) is doubles; every claim is recomputed by `verify`.

use crate::arith::interval::Interval as I;
use crate::flow::poincare::{MapFailure, MapSettings, PoincareMap, Stepping};
use crate::models::model::ModelTapes;
use crate::models::model_file::{second_order_tapes_of, ModelFile};
use crate::prove::certify::Verdict;
use crate::prove::fixed_point::{self, Stability};
use crate::prove::model_conditions::{self, ConditionClaim};
use crate::prove::tube::{TubeMaps, TubeProof};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The document's format name.
pub const FORMAT: &str = "walker-prove model continuation";
/// The document's format version.
pub const FORMAT_VERSION: u64 = 2;

/// Every field `verify` reads, with its kind.
#[rustfmt::skip]
pub const FIELDS: &[crate::prove::document::Field] = {
    use crate::prove::document::{field, Kind};
    &[
        field("format", Kind::Input, "must name this format"),
        field("format_version", Kind::Input, "must be this version"),
        field("kind", Kind::Input, "the model, recorded anew from this tool's code"),
        field("parameters", Kind::Input, "each decimal text or range `[lo, hi]` re-enclosed exactly (the continued one is replaced by each segment's interval)"),
        field("param", Kind::Input, "the continued parameter"),
        field("from", Kind::Input, "the range's start (decimal): the first segment must start at or below it"),
        field("to", Kind::Input, "the range's end (decimal): the last segment must end at or above it"),
        field("order", Kind::Input, "the Taylor order, re-run"),
        field("min_time", Kind::Input, "crossings before this time do not count (part of the map's definition), re-run"),
        field("integrator", Kind::Input, "the validated integrator's stepping revision, 1 (absent) or 2 (flow::poincare::Stepping), re-run with it"),
        field("formulas", Kind::Input, "kind ode: the variables, field, section and direction as written, re-parsed"),
        field("formulas.variables", Kind::Input, "the state variables' names, re-parsed"),
        field("formulas.field", Kind::Input, "one formula per variable, re-parsed"),
        field("formulas.section", Kind::Input, "the section function, re-parsed"),
        field("formulas.direction", Kind::Input, "increasing or decreasing, re-read"),
        field("formulas.conditions", Kind::Input, "the file's [conditions] (absent: none), re-parsed"),
        field("formulas.conditions[].name", Kind::Input, "the condition's name"),
        field("formulas.conditions[].at", Kind::Input, "start or along"),
        field("formulas.conditions[].function", Kind::Input, "the quantity that must be positive, re-parsed"),
        field("formulas.conditions[].required", Kind::Input, "whether the orbit is admissible only when it holds (absent: false)"),
        field("segments", Kind::Claim, "each segment re-proved"),
        field("segments[].lo", Kind::Claim, "the segment's start (exact double); must equal the previous segment's end"),
        field("segments[].hi", Kind::Claim, "the segment's end (exact double)"),
        field("segments[].centre", Kind::Steering, "the parameter γ̂ the tube's Taylor forms are centred on (inside the segment), used, never trusted"),
        field("segments[].m", Kind::Steering, "the tube's point at γ̂, used, never trusted"),
        field("segments[].v", Kind::Steering, "the tube's slope, used, never trusted"),
        field("segments[].y", Kind::Claim, "the offset box Y: the parametric Krawczyk test K(Y) ⊂ int Y re-run over the segment"),
        field("segments[].box", Kind::Claim, "the tube's hull m + v(Γ − γ̂) + Y: must contain the recomputed hull"),
        field("segments[].return_time", Kind::Claim, "must contain the recomputed time enclosure"),
        field("segments[].trace", Kind::Claim, "must contain the recomputed trace of DP"),
        field("segments[].determinant", Kind::Claim, "must contain the recomputed determinant of DP"),
        field("segments[].char_at_minus_one", Kind::Claim, "must contain the recomputed 1 + tr + det"),
        field("segments[].stability", Kind::Claim, "must equal the recomputed verdict"),
        field("segments[].conditions", Kind::Claim, "the model's conditions over every fixed point of the segment (absent: the model has none), each recomputed; they must be the model's, in its order"),
        field("segments[].conditions[].name", Kind::Claim, "must be the model's name of the condition"),
        field("segments[].conditions[].at", Kind::Claim, "must be the model's: start or along"),
        field("segments[].conditions[].bound", Kind::Claim, "must contain the recomputed enclosure (start: of the quantity; along: of its minimum), over the segment's parameters and fixed points"),
        field("segments[].conditions[].verdict", Kind::Claim, "must equal the recomputed holds, violated or undecided, and follow from the stored bound or witness"),
        field("segments[].conditions[].witness", Kind::Claim, "along, when violated (and only then): where the quantity is certainly negative"),
        field("segments[].conditions[].witness.time", Kind::Claim, "must contain the recomputed time interval"),
        field("segments[].conditions[].witness.value", Kind::Claim, "must contain the recomputed value there (and be certainly negative)"),
        field("junctions_proved", Kind::Claim, "must equal: every junction re-proved (the same fixed point in both boxes)"),
        field("boundaries", Kind::Claim, "must equal the boundary intervals computed from the verified segments"),
        field("condition_boundaries", Kind::Claim, "must equal the intervals where a condition's verdict changes, computed from the verified segments (absent: none)"),
        field("condition_boundaries[].name", Kind::Claim, "the condition"),
        field("condition_boundaries[].below", Kind::Claim, "its verdict up to `lo`"),
        field("condition_boundaries[].above", Kind::Claim, "its verdict from `hi`"),
        field("condition_boundaries[].lo", Kind::Claim, "where the stretch without a verdict begins"),
        field("condition_boundaries[].hi", Kind::Claim, "where it ends"),
        field("admissible", Kind::Claim, "with conditions: must equal whether every required condition holds on every segment"),
        field("statement", Kind::Claim, "must be the statement generated from the verified claims"),
        field("tool_version", Kind::Record, "kept"),
        field("seconds", Kind::Record, "kept"),
    ]
};

use crate::prove::document::{contains, stored as st, Stored};

/// One certified segment.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Segment {
    pub lo: f64,
    pub hi: f64,
    pub centre: f64,
    pub m: Vec<f64>,
    pub v: Vec<f64>,
    pub y: Vec<Stored>,
    #[serde(rename = "box")]
    pub x: Vec<Stored>,
    pub return_time: Stored,
    pub trace: Stored,
    pub determinant: Stored,
    pub char_at_minus_one: Stored,
    pub stability: Stability,
    /// The model's conditions over every parameter value and fixed point of the segment.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub conditions: Vec<ConditionClaim>,
}

/// Where a condition's verdict changes: `below` on `[.., lo]`, `above` on `[hi, ..]`, nothing
/// claimed inside.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct ConditionBoundary {
    pub name: String,
    pub below: Verdict,
    pub above: Verdict,
    pub lo: f64,
    pub hi: f64,
}

/// Where the stability verdict changes: `below` holds on `[.., lo]`, `above` on `[hi, ..]`,
/// and nothing is claimed inside.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Boundary {
    pub below: Stability,
    pub above: Stability,
    pub lo: f64,
    pub hi: f64,
}

/// A continuation document.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ModelContinuation {
    pub format: String,
    pub format_version: u64,
    pub kind: String,
    pub parameters: BTreeMap<String, String>,
    pub param: String,
    pub from: String,
    pub to: String,
    pub order: usize,
    pub min_time: f64,
    /// The stepping revision ([`Stepping::revision`]; absent: 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub integrator: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub formulas: Option<crate::models::formula::Formulas>,
    pub segments: Vec<Segment>,
    pub junctions_proved: bool,
    pub boundaries: Vec<Boundary>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub condition_boundaries: Vec<ConditionBoundary>,
    /// With conditions: every required condition holds on every segment.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub admissible: Option<bool>,
    pub statement: String,
    pub tool_version: String,
    pub seconds: f64,
}

fn settings(order: usize, min_time: f64, stepping: Stepping) -> MapSettings {
    MapSettings {
        order,
        min_time,
        point_jacobian_order: Some(order),
        stepping,
        ..MapSettings::default()
    }
}

/// The first-derivative model of a recorded one, in parameter `index`.
fn second_order(
    kind: &str,
    formula_model: Option<&crate::models::formula::FormulaModel>,
    index: usize,
) -> Option<ModelTapes> {
    match formula_model {
        Some(m) => Some(ModelTapes::record(
            &crate::models::second_order::SecondOrder {
                base: m,
                param: index,
            },
        )),
        None => second_order_tapes_of(kind, index),
    }
}

fn params_with(base: &[I], index: usize, value: I) -> Vec<I> {
    let mut p = base.to_vec();
    p[index] = value;
    p
}

/// The boundary intervals, from the verdicts of consecutive segments: a stretch of undecided
/// segments between two decided, different verdicts (or two adjacent different verdicts).
pub fn boundaries(segments: &[Segment]) -> Vec<Boundary> {
    let mut out = Vec::new();
    let mut last_decided: Option<(Stability, f64)> = None;
    for s in segments {
        if s.stability == Stability::Undecided {
            continue;
        }
        if let Some((v, end)) = last_decided {
            if v != s.stability {
                out.push(Boundary {
                    below: v,
                    above: s.stability,
                    lo: end,
                    hi: s.lo,
                });
            }
        }
        last_decided = Some((s.stability, s.hi));
    }
    out
}

/// The intervals where a condition's verdict changes between holding and failing (undecided
/// segments skipped), condition by condition, in the segments' order of conditions.
pub fn condition_boundaries(segments: &[Segment]) -> Vec<ConditionBoundary> {
    let count = segments.first().map_or(0, |s| s.conditions.len());
    let mut out = Vec::new();
    for i in 0..count {
        let mut last: Option<(Verdict, f64)> = None;
        for s in segments {
            let Some(c) = s.conditions.get(i) else {
                continue;
            };
            if c.verdict == Verdict::Undecided {
                continue;
            }
            if let Some((v, end)) = last {
                if v != c.verdict {
                    out.push(ConditionBoundary {
                        name: c.name.clone(),
                        below: v,
                        above: c.verdict,
                        lo: end,
                        hi: s.lo,
                    });
                }
            }
            last = Some((c.verdict, s.hi));
        }
    }
    out
}

/// The width of the widest undecided condition bound (0 when every condition is decided).
fn open_width(claims: &[ConditionClaim]) -> f64 {
    claims
        .iter()
        .filter(|c| c.verdict == Verdict::Undecided)
        .fold(0.0, |a, c| a.max(c.bound[1] - c.bound[0]))
}

/// With conditions: whether every required condition holds on every segment.
pub fn admissible(tapes: &ModelTapes, segments: &[Segment]) -> Option<bool> {
    (!tapes.conditions.is_empty()).then(|| {
        segments
            .iter()
            .all(|s| model_conditions::admissible(tapes, &s.conditions))
    })
}

/// The conditions over a proved segment `[lo, hi]`: a C¹ run over `m + v (Γ − γ̂) + (K(Y) ∩ Y)`,
/// which holds every fixed point of the segment, with `Γ = [lo, hi]` carried in the Lohner set.
///
/// # Errors
/// The run fails, or a condition's enclosure is unbounded.
fn segment_conditions(
    maps: &TubeMaps,
    (lo, hi): (f64, f64),
    p: &TubeProof,
) -> Result<Vec<ConditionClaim>, MapFailure> {
    if maps.base.conditions.is_empty() || !p.unique {
        return Ok(Vec::new());
    }
    let range = I::new(lo, hi).ok_or_else(|| MapFailure("not an interval".into()))?;
    let delta = range - I::point(p.centre);
    let x: Vec<I> = (0..p.m.len())
        .map(|l| {
            let k = p.k[l].intersect(p.y[l]).unwrap_or(p.y[l]);
            I::point(p.m[l]) + I::point(p.v[l]) * delta + k
        })
        .collect();
    let params = params_with(&maps.params, maps.index, range);
    let map = PoincareMap::new(maps.base, params.clone(), maps.settings).continuing(maps.index);
    let e = map.enclose(&x, true)?;
    model_conditions::claims(maps.base, &params, &x, &e).map_err(MapFailure)
}

fn segment_of(lo: f64, hi: f64, p: &TubeProof, conditions: Vec<ConditionClaim>) -> Segment {
    Segment {
        lo,
        hi,
        centre: p.centre,
        m: p.m.clone(),
        v: p.v.clone(),
        y: p.y.iter().map(|&v| st(v)).collect(),
        x: p.hull.iter().map(|&v| st(v)).collect(),
        return_time: st(p.time),
        trace: st(p.stability.trace),
        determinant: st(p.stability.determinant),
        char_at_minus_one: st(p.stability.char_at_minus_one),
        stability: p.stability.verdict,
        conditions,
    }
}

/// The parametric Krawczyk test on `[lo, hi]`: offset boxes of growing radius from `r0` until
/// `K(Y) ⊆ int Y` (steering; each attempt is a complete test).
fn prove_tube(
    maps: &TubeMaps,
    (lo, hi): (f64, f64),
    guess: &[f64],
    r0: f64,
) -> Result<TubeProof, MapFailure> {
    let centre = 0.5 * (lo + hi);
    let (m, v) = maps.steer(centre, guess)?;
    let mut r = r0;
    let mut last = String::new();
    for _ in 0..6 {
        let y: Vec<I> = m.iter().map(|_| I::new(-r, r).expect("r > 0")).collect();
        let p = maps.krawczyk((lo, hi), centre, &m, &v, &y)?;
        if p.unique {
            return Ok(p);
        }
        let spread =
            p.k.iter()
                .fold(0.0f64, |a, k| a.max(k.inf().abs()).max(k.sup().abs()));
        last = format!(
            " (offset radius {r:.2e}, ‖I − C DF‖ = {:.3})",
            p.contraction
        );
        if !spread.is_finite() || p.contraction >= 1.0 {
            break;
        }
        r = (4.0 * r).max(1.5 * spread);
    }
    Err(MapFailure(format!(
        "the tube's Krawczyk test did not prove a unique fixed point{last}"
    )))
}

/// The tube's slice at parameter `c`: `m + v (c − γ̂) + Y`.
fn slice(seg: &Segment, c: f64) -> Option<Vec<I>> {
    let d = I::point(c) - I::point(seg.centre);
    (0..seg.m.len())
        .map(|l| {
            Some(I::point(seg.m[l]) + I::point(seg.v[l]) * d + I::new(seg.y[l][0], seg.y[l][1])?)
        })
        .collect()
}

/// Progress of a continuation: the parameter reached.
pub type Progress<'a> = &'a mut dyn FnMut(f64);

/// Continue the fixed point of `file` in `param` from `from` to `to` (decimals).
///
/// # Errors
/// A parameter that is not the model's, a range that is not increasing, or a failure with its
/// reason (the search at the start, or a segment that cannot be proved at the smallest width).
#[allow(clippy::too_many_arguments)]
pub fn run(
    file: &ModelFile,
    param: &str,
    from: &str,
    to: &str,
    (width, min_width, max_width): (f64, f64, f64),
    refine_width: f64,
    progress: Progress,
) -> Result<ModelContinuation, MapFailure> {
    let start = std::time::Instant::now();
    let tapes = file.tapes();
    let formula_model = file.formula_model();
    let index = tapes
        .parameters
        .iter()
        .position(|p| p == param && !p.starts_with('#'))
        .ok_or_else(|| MapFailure(format!("--param {param}: not a parameter of {}", file.kind)))?;
    let (Ok(a), Ok(b)) = (I::from_decimal(from), I::from_decimal(to)) else {
        return Err(MapFailure("--from and --to must be decimals".into()));
    };
    if a.sup() >= b.inf() {
        return Err(MapFailure("--from must be below --to".into()));
    }
    let base = file.params_interval();
    let min_time = crate::prove::model_certificate::min_time_for(file, &tapes)?;
    let s = settings(file.order, min_time, MapSettings::default().stepping);
    let second = second_order(&file.kind, formula_model.as_ref(), index).ok_or_else(|| {
        MapFailure(format!(
            "--param: {} has no first-derivative model",
            file.kind
        ))
    })?;
    let maps = TubeMaps {
        base: &tapes,
        second: &second,
        params: base.clone(),
        index,
        settings: s,
    };
    let point_map = |v: f64| PoincareMap::new(&tapes, params_with(&base, index, I::point(v)), s);
    let mut guess = fixed_point::search(&point_map(a.inf()), &file.guess_f64())?.point;
    let mut lo = a.inf();
    let mut w = width;
    let mut segments: Vec<Segment> = Vec::new();
    let mut junctions = true;
    // The last offset radius and width, to start the next segment's radius near its need.
    let mut last_r: Option<(f64, f64)> = None;
    // The widest undecided condition bound of the last attempt at this segment's start.
    let mut last_open: Option<f64> = None;
    let mut stalled: Option<f64> = None;
    while lo < b.sup() {
        let hi = (lo + w).min(b.sup());
        let hi = if b.sup() - hi < 0.25 * w { b.sup() } else { hi };
        let scale = 1.0 + guess.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let r0 = last_r.map_or(1e-12 * scale, |(r, wr)| {
            (0.5 * r * ((hi - lo) / wr).powi(2)).max(1e-15 * scale)
        });
        let attempt = prove_tube(&maps, (lo, hi), &guess, r0)
            .and_then(|p| Ok((segment_conditions(&maps, (lo, hi), &p)?, p)));
        let stability_decided =
            matches!(&attempt, Ok((_, p)) if p.stability.verdict != Stability::Undecided);
        let conditions_decided = matches!(&attempt, Ok((c, _))
            if c.iter().all(|c| c.verdict != Verdict::Undecided));
        let open = attempt.as_ref().map_or(0.0, |(c, _)| open_width(c));
        // Refinement stops at the refinement width, or once halving no longer narrows the
        // undecided bounds by a tenth (their width is then the enclosure's, not the segment's);
        // the width where it stalled then serves the rest of the undecided stretch.
        let refined = refine_width == 0.0
            || w <= refine_width
            || stalled.is_some_and(|s| w <= s)
            || last_open.is_some_and(|prev| open > 0.9 * prev);
        let decided = stability_decided && conditions_decided;
        match attempt {
            Ok((c, p))
                if (stability_decided || w <= min_width) && (conditions_decided || refined) =>
            {
                last_open = None;
                stalled = (!conditions_decided).then_some(w);
                let seg = segment_of(lo, hi, &p, c);
                if let Some(prev) = segments.last() {
                    junctions &= junction(&tapes, &base, index, s, prev, &seg);
                }
                last_r = Some((p.y[0].sup(), hi - lo));
                guess = p.m.clone();
                segments.push(seg);
                lo = hi;
                progress(lo);
                if decided {
                    w = (1.5 * w).min(max_width);
                }
            }
            Ok(_) => {
                if !conditions_decided {
                    last_open = Some(open);
                }
                w *= 0.5;
            }
            Err(e) if w <= min_width => {
                return Err(MapFailure(format!(
                    "stopped at {param} = {lo:e}: the segment of width {w:.1e} is not proved: {e}"
                )))
            }
            Err(_) => w *= 0.5,
        }
    }
    let parameters = file
        .parameters
        .iter()
        .map(|(k, n)| (k.clone(), n.text()))
        .collect();
    let mut doc = ModelContinuation {
        format: FORMAT.into(),
        format_version: FORMAT_VERSION,
        kind: file.kind.clone(),
        parameters,
        param: param.into(),
        from: from.into(),
        to: to.into(),
        order: file.order,
        min_time,
        integrator: Some(s.stepping.revision()),
        formulas: file.formulas.clone(),
        boundaries: boundaries(&segments),
        condition_boundaries: condition_boundaries(&segments),
        admissible: admissible(&tapes, &segments),
        segments,
        junctions_proved: junctions,
        statement: String::new(),
        tool_version: env!("CARGO_PKG_VERSION").into(),
        seconds: start.elapsed().as_secs_f64(),
    };
    doc.statement = statement(&doc);
    Ok(doc)
}

/// The junction of two adjacent segments: at their shared endpoint `c`, Krawczyk on the
/// intersection of the two slices at `c` proves a fixed point there, which is then the unique
/// one of both slices.
fn junction(
    tapes: &ModelTapes,
    base: &[I],
    index: usize,
    s: MapSettings,
    a: &Segment,
    b: &Segment,
) -> bool {
    if a.hi != b.lo {
        return false;
    }
    let (Some(sa), Some(sb)) = (slice(a, a.hi), slice(b, b.lo)) else {
        return false;
    };
    let Some(x): Option<Vec<I>> = sa.iter().zip(&sb).map(|(p, q)| p.intersect(*q)).collect() else {
        return false;
    };
    let map = PoincareMap::new(tapes, params_with(base, index, I::point(a.hi)), s);
    let guess: Vec<f64> = x.iter().map(|v| v.mid()).collect();
    let m = fixed_point::search(&map, &guess)
        .map(|f| f.point)
        .unwrap_or(guess.clone());
    let m: Vec<f64> = m
        .iter()
        .zip(&x)
        .map(|(&v, b)| if b.contains(v) { v } else { b.mid() })
        .collect();
    fixed_point::krawczyk(&map, &m, &x).is_ok_and(|p| p.unique)
}

mod document;
pub use document::*;
