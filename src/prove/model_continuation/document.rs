//! A model continuation as a document: the statement generated from its claims, `verify` (every
//! selected segment, its conditions and its junctions re-proved; the boundaries, admissibility
//! and statement recomputed) and `merge` of pieces that meet end to end.

use super::*;
use crate::arith::interval::Interval as I;
use crate::flow::poincare::Stepping;
use crate::models::model::ModelTapes;
use crate::models::model_file::ORDERS;
use crate::prove::continuation::{select_by, Selection};
use crate::prove::document::{check_fields, Check};
use crate::prove::model_conditions;
use crate::prove::tube::TubeMaps;
use serde_json::Value;

/// The statement, generated from the claims.
pub fn statement(doc: &ModelContinuation) -> String {
    let (Some(first), Some(last)) = (doc.segments.first(), doc.segments.last()) else {
        return "nothing is proved: no segment".into();
    };
    if !doc.junctions_proved {
        return "nothing is proved about a branch: a junction is not proved".into();
    }
    let others = crate::prove::model_certificate::parameter_phrase(
        doc.parameters
            .iter()
            .filter(|(k, _)| **k != doc.param)
            .map(|(k, v)| (k.as_str(), v.as_str())),
    );
    let mut s = format!(
        "For {}{others}, for every {} in [{:e}, {:e}] (which contains [{}, {}]), the map to the first \
         counting crossing of the section{} has exactly one fixed point in the tube of {} \
         boxes, one branch;",
        crate::prove::model_certificate::describe_model(&doc.kind, doc.formulas.as_ref()),
        doc.param,
        first.lo,
        last.hi,
        doc.from,
        doc.to,
        crate::prove::model_certificate::after_time(doc.min_time),
        doc.segments.len()
    );
    let parts: Vec<String> = runs(&doc.segments, |seg| Some(seg.stability))
        .iter()
        .map(|(v, lo, hi)| format!(" {v} for {} in [{lo:e}, {hi:e}]", doc.param))
        .collect();
    s += &parts.join(";");
    for b in &doc.boundaries {
        s += &format!(
            "; the verdict changes from {} to {} {}",
            b.below,
            b.above,
            within(b.lo, b.hi)
        );
    }
    s + &conditions_phrase(doc) + "."
}

/// Maximal runs of one value along the segments, `(value, lo, hi)` (segments without a value
/// skipped).
fn runs<V: PartialEq + Copy>(
    segments: &[Segment],
    value: impl Fn(&Segment) -> Option<V>,
) -> Vec<(V, f64, f64)> {
    let mut out: Vec<(V, f64, f64)> = Vec::new();
    for seg in segments {
        let Some(v) = value(seg) else {
            continue;
        };
        match out.last_mut() {
            Some((w, _, hi)) if *w == v => *hi = seg.hi,
            _ => out.push((v, seg.lo, seg.hi)),
        }
    }
    out
}

/// `within [lo, hi] (width …)`, for where a verdict changes.
fn within(lo: f64, hi: f64) -> String {
    format!("within [{lo:e}, {hi:e}] (width {:.1e})", hi - lo)
}

/// The statement's part on the conditions: each one's runs of verdicts, where they change, and
/// the range's admissibility.
fn conditions_phrase(doc: &ModelContinuation) -> String {
    let count = doc.segments.first().map_or(0, |s| s.conditions.len());
    let mut s = String::new();
    for i in 0..count {
        let Some(name) = doc.segments[0].conditions.get(i).map(|c| c.name.clone()) else {
            continue;
        };
        let parts: Vec<String> = runs(&doc.segments, |seg| {
            seg.conditions.get(i).map(|c| c.verdict)
        })
        .iter()
        .map(|(v, lo, hi)| format!("{v} for {} in [{lo:e}, {hi:e}]", doc.param))
        .collect();
        s += &format!("; the condition `{name}` {}", parts.join(", "));
    }
    for b in &doc.condition_boundaries {
        s += &format!(
            "; `{}` changes from {} to {} {}",
            b.name,
            b.below,
            b.above,
            within(b.lo, b.hi)
        );
    }
    match doc.admissible {
        Some(true) => s += "; every required condition holds on every segment: admissible over the whole range",
        Some(false) => s += "; a required condition is not proved to hold on every segment: the range is not proved admissible",
        None => {}
    }
    s
}

/// The document's recorded model, its parameters' enclosures and the continued parameter's
/// index.
fn recorded(
    d: &ModelContinuation,
) -> Result<
    (
        ModelTapes,
        Option<crate::models::formula::FormulaModel>,
        Vec<I>,
        usize,
    ),
    String,
> {
    let (tapes, formula_model, base) = crate::prove::model_certificate::recorded_model(
        &d.kind,
        d.formulas.as_ref(),
        &d.parameters,
    )?;
    let index = tapes
        .parameters
        .iter()
        .position(|p| *p == d.param && !p.starts_with('#'))
        .ok_or_else(|| format!("`param` {} is not a parameter", d.param))?;
    Ok((tapes, formula_model, base, index))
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
pub fn verify(
    doc: &Value,
    selection: &Selection,
    progress: Progress,
) -> Result<Vec<Check>, String> {
    check_fields(doc, FIELDS)?;
    let d: ModelContinuation =
        serde_json::from_value(doc.clone()).map_err(|e| format!("malformed: {e}"))?;
    if d.format != FORMAT || d.format_version != FORMAT_VERSION {
        return Err(format!(
            "unsupported format (this tool reads {FORMAT} version {FORMAT_VERSION})"
        ));
    }
    if !ORDERS.contains(&d.order) {
        return Err("`order` out of range".into());
    }
    if !(d.min_time.is_finite() && d.min_time >= 0.0) {
        return Err("`min_time` must be a non-negative number".into());
    }
    let (tapes, formula_model, base, index) = recorded(&d)?;
    let (from, to) = (
        I::from_decimal(&d.from).map_err(|e| format!("`from`: {e}"))?,
        I::from_decimal(&d.to).map_err(|e| format!("`to`: {e}"))?,
    );
    let n = tapes.n_unknowns();
    if d.segments
        .iter()
        .any(|s| s.x.len() != n || s.m.len() != n || s.v.len() != n || s.y.len() != n)
    {
        return Err(format!(
            "every segment's box, y, m and v must have {n} entries"
        ));
    }
    let second = second_order(&d.kind, formula_model.as_ref(), index)
        .ok_or_else(|| format!("`kind` {} has no first-derivative model", d.kind))?;
    let s = settings(d.order, d.min_time, Stepping::recorded(d.integrator)?);
    let maps = TubeMaps {
        base: &tapes,
        second: &second,
        params: base.clone(),
        index,
        settings: s,
    };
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
    let pick = select_by(
        d.segments.len(),
        &|_| true,
        // A sample always re-proves where a stability or condition verdict changes.
        &|i| {
            let seg = &d.segments[i];
            (
                seg.stability,
                seg.conditions.iter().map(|c| c.verdict).collect::<Vec<_>>(),
            )
        },
        selection,
    );
    let total = pick.iter().filter(|&&p| p).count();
    if total < d.segments.len() {
        checks.push(Check::new(
            "sample",
            true,
            format!(
                "{total} of {} segments re-proved (every verdict boundary, the first and the \
                 last, and a selection); the others and their junctions are taken as claimed",
                d.segments.len()
            ),
        ));
    }
    let mut done = 0usize;
    for (k, seg) in d.segments.iter().enumerate() {
        if !pick[k] {
            continue;
        }
        done += 1;
        let label = format!("segment {k} [{:e}, {:e}]", seg.lo, seg.hi);
        let y: Option<Vec<I>> = seg.y.iter().map(|v| I::new(v[0], v[1])).collect();
        let Some(y) = y else {
            checks.push(Check::new(
                label,
                false,
                "an offset entry is not an interval",
            ));
            continue;
        };
        match maps.krawczyk((seg.lo, seg.hi), seg.centre, &seg.m, &seg.v, &y) {
            Ok(p) => {
                match segment_conditions(&maps, (seg.lo, seg.hi), &p) {
                    Ok(fresh) if p.unique => {
                        for c in model_conditions::checks(&seg.conditions, &fresh) {
                            checks.push(Check::new(
                                format!("{label} {}", c.claim),
                                c.holds,
                                c.detail,
                            ));
                        }
                    }
                    Ok(_) => {}
                    Err(e) => checks.push(Check::new(
                        format!("{label} conditions"),
                        false,
                        format!("not recomputed: {e}"),
                    )),
                }
                let st = &p.stability;
                let ok = p.unique
                    && seg.x.iter().zip(&p.hull).all(|(b, h)| contains(b, *h))
                    && contains(&seg.return_time, p.time)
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
        progress(done as f64 / total.max(1) as f64);
    }
    // The junctions at the re-proved segments' ends.
    let all_junctions = d
        .segments
        .windows(2)
        .enumerate()
        .filter(|(i, _)| pick[*i] || pick[i + 1])
        .all(|(_, w)| junction(&tapes, &base, index, s, &w[0], &w[1]));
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
    if !tapes.conditions.is_empty() || !d.condition_boundaries.is_empty() {
        checks.push(Check::new(
            "condition_boundaries",
            d.condition_boundaries == condition_boundaries(&d.segments),
            "must follow from the segments' condition verdicts",
        ));
    }
    let fresh_admissible = admissible(&tapes, &d.segments);
    checks.push(Check::new(
        "admissible",
        d.admissible == fresh_admissible,
        format!(
            "recomputed from the segments' required conditions: {}",
            fresh_admissible.map_or("no conditions".to_string(), |a| a.to_string())
        ),
    ));
    checks.push(Check::new(
        "statement",
        d.statement == statement(&d),
        "must be the statement generated from the claims",
    ));
    Ok(checks)
}

/// Join continuation documents of one model and parameter whose ranges meet end to end (each
/// one's last segment ending exactly where the next one's first begins), proving the junction
/// at every join; boundaries and the statement are recomputed from the joined segments.
///
/// # Errors
/// Documents of different models, parameters, orders or other parameter values; ranges that do
/// not meet exactly; an unknown kind.
pub fn merge(mut docs: Vec<ModelContinuation>) -> Result<ModelContinuation, String> {
    docs.retain(|d| !d.segments.is_empty());
    docs.sort_by(|a, b| a.segments[0].lo.total_cmp(&b.segments[0].lo));
    let Some(first) = docs.first().cloned() else {
        return Err("no document with a segment".into());
    };
    let others = |d: &ModelContinuation| {
        let mut p = d.parameters.clone();
        p.remove(&d.param);
        p
    };
    for d in &docs {
        if d.format_version != FORMAT_VERSION
            || d.kind != first.kind
            || d.param != first.param
            || d.order != first.order
            || d.min_time != first.min_time
            || Stepping::recorded(d.integrator) != Stepping::recorded(first.integrator)
            || d.formulas != first.formulas
            || others(d) != others(&first)
        {
            return Err("the documents are not of one model, parameter and order".into());
        }
    }
    let (tapes, _, base, index) = recorded(&first)?;
    let admissible_of = |segments: &[Segment]| admissible(&tapes, segments);
    let s = settings(
        first.order,
        first.min_time,
        Stepping::recorded(first.integrator)?,
    );
    let mut segments: Vec<Segment> = Vec::new();
    let mut junctions = true;
    for d in &docs {
        if let Some(prev) = segments.last() {
            if prev.hi != d.segments[0].lo {
                return Err(format!(
                    "the ranges do not meet: one ends at {:e}, the next begins at {:e}",
                    prev.hi, d.segments[0].lo
                ));
            }
            junctions &= junction(&tapes, &base, index, s, prev, &d.segments[0]);
        }
        junctions &= d.junctions_proved;
        segments.extend(d.segments.iter().cloned());
    }
    let last = docs.last().expect("one document");
    let mut doc = ModelContinuation {
        from: first.from.clone(),
        to: last.to.clone(),
        boundaries: boundaries(&segments),
        condition_boundaries: condition_boundaries(&segments),
        admissible: admissible_of(&segments),
        segments,
        junctions_proved: junctions,
        statement: String::new(),
        seconds: docs.iter().map(|d| d.seconds).sum(),
        ..first
    };
    doc.statement = statement(&doc);
    Ok(doc)
}
