//! Certified continuation of a model's fixed point in one parameter, with its stability, and the
//! parameter intervals where the stability verdict changes.
//!
//! Each segment `[a, b]` of the parameter (exact doubles) is proved by Krawczyk with the
//! parameter enclosed as the interval `[a, b]`: for every parameter value in it, exactly one
//! fixed point in the segment's box `X`, and the stability verdict from `DP` over `X × [a, b]`.
//! Adjacent segments share an endpoint `c`; a **junction** proof at `c` (Krawczyk on `X_i ∩ X_j`
//! with the parameter `c`) shows that both boxes hold the same fixed point there, so the
//! segments are one branch. Where stability is undecided the segment is halved, down to a
//! smallest width; the undecided stretch between a stable and an unstable segment is the
//! **boundary interval** of the stability change. Steering (the predictor, the widths) is
//! doubles; every claim is recomputed by `verify`.

use crate::arith::interval::Interval as I;
use crate::flow::poincare::{MapFailure, MapSettings, PoincareMap};
use crate::models::model::ModelTapes;
use crate::models::model_file::{tapes_of, ModelFile, ORDERS};
use crate::prove::document::{check_fields, Check};
use crate::prove::fixed_point::{self, FixedPointProof, Stability};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::collections::BTreeMap;

/// The document's format name.
pub const FORMAT: &str = "walker-prove model continuation";
/// The document's format version.
pub const FORMAT_VERSION: u64 = 1;

/// Every field `verify` reads, with its kind.
#[rustfmt::skip]
pub const FIELDS: &[crate::prove::document::Field] = {
    use crate::prove::document::{field, Kind};
    &[
        field("format", Kind::Input, "must name this format"),
        field("format_version", Kind::Input, "must be this version"),
        field("kind", Kind::Input, "the model, recorded anew from this tool's code"),
        field("parameters", Kind::Input, "each decimal text re-enclosed exactly (the continued one is replaced by each segment's interval)"),
        field("param", Kind::Input, "the continued parameter"),
        field("from", Kind::Input, "the range's start (decimal): the first segment must start at or below it"),
        field("to", Kind::Input, "the range's end (decimal): the last segment must end at or above it"),
        field("order", Kind::Input, "the Taylor order, re-run"),
        field("segments", Kind::Claim, "each segment re-proved"),
        field("segments[].lo", Kind::Claim, "the segment's start (exact double); must equal the previous segment's end"),
        field("segments[].hi", Kind::Claim, "the segment's end (exact double)"),
        field("segments[].m", Kind::Steering, "the Krawczyk centre, used, never trusted"),
        field("segments[].box", Kind::Claim, "the box X: Krawczyk re-run on it over the segment"),
        field("segments[].return_time", Kind::Claim, "must contain the recomputed time enclosure"),
        field("segments[].trace", Kind::Claim, "must contain the recomputed trace of DP"),
        field("segments[].determinant", Kind::Claim, "must contain the recomputed determinant of DP"),
        field("segments[].char_at_minus_one", Kind::Claim, "must contain the recomputed 1 + tr + det"),
        field("segments[].stability", Kind::Claim, "must equal the recomputed verdict"),
        field("junctions_proved", Kind::Claim, "must equal: every junction re-proved (the same fixed point in both boxes)"),
        field("boundaries", Kind::Claim, "must equal the boundary intervals computed from the verified segments"),
        field("statement", Kind::Claim, "must be the statement generated from the verified claims"),
        field("tool_version", Kind::Record, "kept"),
        field("seconds", Kind::Record, "kept"),
    ]
};

type Stored = [f64; 2];

fn st(x: I) -> Stored {
    [x.inf(), x.sup()]
}

fn contains(s: &Stored, x: I) -> bool {
    I::new(s[0], s[1]).is_some_and(|v| x.subset(v))
}

/// One certified segment.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Segment {
    pub lo: f64,
    pub hi: f64,
    pub m: Vec<f64>,
    #[serde(rename = "box")]
    pub x: Vec<Stored>,
    pub return_time: Stored,
    pub trace: Stored,
    pub determinant: Stored,
    pub char_at_minus_one: Stored,
    pub stability: Stability,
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
    pub segments: Vec<Segment>,
    pub junctions_proved: bool,
    pub boundaries: Vec<Boundary>,
    pub statement: String,
    pub tool_version: String,
    pub seconds: f64,
}

fn settings(order: usize) -> MapSettings {
    MapSettings {
        order,
        ..MapSettings::default()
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

fn segment_of(lo: f64, hi: f64, p: &FixedPointProof) -> Segment {
    Segment {
        lo,
        hi,
        m: p.m.clone(),
        x: p.x.iter().map(|&v| st(v)).collect(),
        return_time: st(p.over_box.time),
        trace: st(p.stability.trace),
        determinant: st(p.stability.determinant),
        char_at_minus_one: st(p.stability.char_at_minus_one),
        stability: p.stability.verdict,
    }
}

/// The statement, generated from the claims.
pub fn statement(doc: &ModelContinuation) -> String {
    let (Some(first), Some(last)) = (doc.segments.first(), doc.segments.last()) else {
        return "nothing is proved: no segment".into();
    };
    if !doc.junctions_proved {
        return "nothing is proved about a branch: a junction is not proved".into();
    }
    let mut s = format!(
        "For the {} model, for every {} in [{:e}, {:e}] (which contains [{}, {}]), the map has \
         exactly one fixed point in the tube of {} boxes, one branch;",
        doc.kind,
        doc.param,
        first.lo,
        last.hi,
        doc.from,
        doc.to,
        doc.segments.len()
    );
    // Maximal runs of one verdict.
    let mut runs: Vec<(Stability, f64, f64)> = Vec::new();
    for seg in &doc.segments {
        match runs.last_mut() {
            Some((v, _, hi)) if *v == seg.stability => *hi = seg.hi,
            _ => runs.push((seg.stability, seg.lo, seg.hi)),
        }
    }
    let parts: Vec<String> = runs
        .iter()
        .map(|(v, lo, hi)| format!(" {v} for {} in [{lo:e}, {hi:e}]", doc.param))
        .collect();
    s += &parts.join(";");
    for b in &doc.boundaries {
        s += &format!(
            "; the verdict changes from {} to {} within [{:e}, {:e}] (width {:.1e})",
            b.below,
            b.above,
            b.lo,
            b.hi,
            b.hi - b.lo
        );
    }
    s + "."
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
    progress: Progress,
) -> Result<ModelContinuation, MapFailure> {
    let start = std::time::Instant::now();
    if file.formulas.is_some() {
        // Its map needs `min_time` and the formulas in the document; neither is carried yet.
        return Err(MapFailure(
            "--param: continuation of formula (kind = \"ode\") models is not available yet".into(),
        ));
    }
    let tapes = file.tapes();
    let index = tapes
        .parameters
        .iter()
        .position(|p| p == param)
        .ok_or_else(|| MapFailure(format!("--param {param}: not a parameter of {}", file.kind)))?;
    let (Ok(a), Ok(b)) = (I::from_decimal(from), I::from_decimal(to)) else {
        return Err(MapFailure("--from and --to must be decimals".into()));
    };
    if a.sup() >= b.inf() {
        return Err(MapFailure("--from must be below --to".into()));
    }
    let base = file.params_interval();
    let s = settings(file.order);
    let point_map = |v: f64| PoincareMap::new(&tapes, params_with(&base, index, I::point(v)), s);
    let mut guess = fixed_point::search(&point_map(a.inf()), &file.guess_f64())?.point;
    let mut lo = a.inf();
    let mut w = width;
    let mut segments: Vec<Segment> = Vec::new();
    let mut junctions = true;
    while lo < b.sup() {
        let hi = (lo + w).min(b.sup());
        let hi = if b.sup() - hi < 0.25 * w { b.sup() } else { hi };
        let centre = 0.5 * (lo + hi);
        let found = fixed_point::search(&point_map(centre), &guess);
        let attempt = found.and_then(|f| {
            let map = PoincareMap::new(
                &tapes,
                params_with(&base, index, I::new(lo, hi).expect("lo < hi")),
                s,
            )
            .continuing(index);
            fixed_point::prove(&map, &f.point)
        });
        let decided = matches!(&attempt, Ok(p) if p.stability.verdict != Stability::Undecided);
        match attempt {
            Ok(p) if decided || w <= min_width => {
                let seg = segment_of(lo, hi, &p);
                if let Some(prev) = segments.last() {
                    junctions &= junction(&tapes, &base, index, s, prev, &seg);
                }
                guess = p.m.clone();
                segments.push(seg);
                lo = hi;
                progress(lo);
                if decided {
                    w = (1.5 * w).min(max_width);
                }
            }
            Ok(_) => w *= 0.5,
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
        .map(|(k, n)| (k.clone(), n.text.clone()))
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
        boundaries: boundaries(&segments),
        segments,
        junctions_proved: junctions,
        statement: String::new(),
        tool_version: env!("CARGO_PKG_VERSION").into(),
        seconds: start.elapsed().as_secs_f64(),
    };
    doc.statement = statement(&doc);
    Ok(doc)
}

/// The junction of two adjacent segments: at their shared endpoint, Krawczyk on `X_i ∩ X_j`
/// proves a fixed point there, which is then the unique one of both boxes.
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
    let Some(x): Option<Vec<I>> =
        a.x.iter()
            .zip(&b.x)
            .map(|(p, q)| I::new(p[0].max(q[0]), p[1].min(q[1])))
            .collect()
    else {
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

/// Whether `doc` is a model continuation (by its `format`).
pub fn is_model_continuation(doc: &Value) -> bool {
    doc.get("format").and_then(Value::as_str) == Some(FORMAT)
}

/// Re-prove every segment and junction of a model continuation.
///
/// # Errors
/// Malformed documents (unknown fields, wrong format, unknown kind or parameter, bad decimals,
/// wrong dimensions).
pub fn verify(doc: &Value, progress: Progress) -> Result<Vec<Check>, String> {
    check_fields(doc, FIELDS)?;
    let d: ModelContinuation =
        serde_json::from_value(doc.clone()).map_err(|e| format!("malformed: {e}"))?;
    if d.format != FORMAT || d.format_version != FORMAT_VERSION {
        return Err(format!(
            "unsupported format (this tool reads {FORMAT} version {FORMAT_VERSION})"
        ));
    }
    let tapes = tapes_of(&d.kind).ok_or_else(|| format!("unknown model kind `{}`", d.kind))?;
    if !ORDERS.contains(&d.order) {
        return Err("`order` out of range".into());
    }
    let mut expected = tapes.parameters.clone();
    expected.sort();
    if d.parameters.keys().ne(expected.iter()) {
        return Err(format!(
            "`parameters` must name exactly: {}",
            tapes.parameters.join(", ")
        ));
    }
    let index = tapes
        .parameters
        .iter()
        .position(|p| *p == d.param)
        .ok_or_else(|| format!("`param` {} is not a parameter", d.param))?;
    let mut base = Vec::new();
    for name in &tapes.parameters {
        base.push(I::from_decimal(&d.parameters[name]).map_err(|e| format!("`{name}`: {e}"))?);
    }
    let (from, to) = (
        I::from_decimal(&d.from).map_err(|e| format!("`from`: {e}"))?,
        I::from_decimal(&d.to).map_err(|e| format!("`to`: {e}"))?,
    );
    let n = tapes.n_unknowns();
    if d.segments.iter().any(|s| s.x.len() != n || s.m.len() != n) {
        return Err(format!("every segment's box and m must have {n} entries"));
    }
    let s = settings(d.order);
    let mut checks = Vec::new();
    let (Some(first), Some(last)) = (d.segments.first(), d.segments.last()) else {
        checks.push(Check::new("segments", false, "no segment"));
        return Ok(checks);
    };
    checks.push(Check::new(
        "coverage",
        first.lo <= from.inf()
            && last.hi >= to.sup()
            && d.segments.windows(2).all(|w| w[0].hi == w[1].lo)
            && d.segments.iter().all(|s| s.lo < s.hi),
        format!(
            "segments [{:e}, {:e}], adjacent ones sharing an exact endpoint, over [{}, {}]",
            first.lo, last.hi, d.from, d.to
        ),
    ));
    for (k, seg) in d.segments.iter().enumerate() {
        let label = format!("segment {k} [{:e}, {:e}]", seg.lo, seg.hi);
        let Some(range) = I::new(seg.lo, seg.hi) else {
            checks.push(Check::new(label, false, "not an interval"));
            continue;
        };
        let x: Option<Vec<I>> = seg.x.iter().map(|v| I::new(v[0], v[1])).collect();
        let Some(x) = x else {
            checks.push(Check::new(label, false, "a box entry is not an interval"));
            continue;
        };
        let map = PoincareMap::new(&tapes, params_with(&base, index, range), s).continuing(index);
        match fixed_point::krawczyk(&map, &seg.m, &x) {
            Ok(p) => {
                let st = &p.stability;
                let ok = p.unique
                    && contains(&seg.return_time, p.over_box.time)
                    && contains(&seg.trace, st.trace)
                    && contains(&seg.determinant, st.determinant)
                    && contains(&seg.char_at_minus_one, st.char_at_minus_one)
                    && seg.stability == st.verdict;
                checks.push(Check::new(
                    label,
                    ok,
                    format!(
                        "unique: {}, stability recomputed: {}, 1 + tr + det ∈ {}",
                        p.unique, st.verdict, st.char_at_minus_one
                    ),
                ));
            }
            Err(e) => checks.push(Check::new(label, false, format!("re-proof failed: {e}"))),
        }
        progress((k + 1) as f64 / d.segments.len() as f64);
    }
    let all_junctions = d
        .segments
        .windows(2)
        .all(|w| junction(&tapes, &base, index, s, &w[0], &w[1]));
    checks.push(Check::new(
        "junctions_proved",
        d.junctions_proved == all_junctions && all_junctions,
        format!("every junction re-proved: {all_junctions}"),
    ));
    checks.push(Check::new(
        "boundaries",
        d.boundaries == boundaries(&d.segments),
        "must follow from the segments' verdicts",
    ));
    checks.push(Check::new(
        "statement",
        d.statement == statement(&d),
        "must be the statement generated from the claims",
    ));
    Ok(checks)
}
