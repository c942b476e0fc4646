//! The continuation document: its format, settings record and summary, shards and their merge,
//! the sample `verify` re-proves, `verify` itself, the verdict boundaries and the field table.

use super::segment::*;
use super::*;
use crate::arith::interval::Interval as I;
use crate::flow::enclose::EncloseSettings;
use crate::models::gomes_ruina::Params;
use crate::prove::certify::Verdict;
use crate::prove::document::{field, Field, Kind};
use serde::{Deserialize, Serialize};

/// The continuation document's format name and version.
pub const FORMAT: &str = "walker-prove continuation";
pub const FORMAT_VERSION: u32 = 2;

/// The settings that make a segment's recomputation deterministic.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SettingsRecord {
    pub order: usize,
    pub jacobian_order: usize,
    pub point_jacobian_order: usize,
    /// Absent in documents written before it (the whole Jacobian order).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub split_jacobian_order: Option<usize>,
    pub step_tolerance: f64,
    pub max_steps: usize,
    pub t_max: f64,
}

impl SettingsRecord {
    pub fn of(s: &EncloseSettings) -> Self {
        SettingsRecord {
            order: s.order,
            jacobian_order: s.jacobian_order,
            point_jacobian_order: s.point_jacobian_order,
            split_jacobian_order: s.split_jacobian_order,
            step_tolerance: s.step_tolerance,
            max_steps: s.max_steps,
            t_max: s.t_max,
        }
    }

    pub fn settings(&self) -> EncloseSettings {
        EncloseSettings {
            order: self.order,
            jacobian_order: self.jacobian_order,
            point_jacobian_order: self.point_jacobian_order,
            split_jacobian_order: self.split_jacobian_order,
            step_tolerance: self.step_tolerance,
            max_steps: self.max_steps,
            t_max: self.t_max,
            ..EncloseSettings::default()
        }
    }
}

/// A continuation run (or a merge of shards): the JSON written by `continue` and re-checked by
/// `verify`. Each certified segment is a certificate of its own: [`verify_segment`] re-proves it
/// from `params_toml` and the stored steering data.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ContinuationDoc {
    pub format: String,
    pub format_version: u32,
    pub tool_version: String,
    /// The parameter continued, and the range asked for (as written).
    pub parameter: String,
    pub from: String,
    pub to: String,
    /// The whole range as doubles enclosing the decimals.
    pub full_range: [f64; 2],
    /// The part of it this document covers (a shard's part, or the whole range).
    pub range: [f64; 2],
    /// `[i, n]` for shard `i` of `n`; absent for a whole run or a merge.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<[usize; 2]>,
    /// With `--survey N`: the number of spot segments (the rest is not attempted by design).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub survey: Option<usize>,
    /// The parameter file's text (the continued parameter's own value is only the start).
    pub params_toml: String,
    pub settings: SettingsRecord,
    pub threads: usize,
    pub seconds: f64,
    /// What the re-proved segments cover: exact unions.
    pub coverage: Coverage,
    /// The part of `range` covered by segments that are certified and admissible.
    pub certified_fraction: f64,
    pub certified_length: f64,
    pub segments_total: usize,
    pub segments_certified: usize,
    pub segments: Vec<Segment>,
}

impl ContinuationDoc {
    /// Parse a document's text: unknown fields are refused, and so is another format.
    ///
    /// # Errors
    /// A message naming the place (a field's path, or serde's line and column).
    pub fn parse(text: &str) -> Result<Self, String> {
        let value: serde_json::Value = serde_json::from_str(text).map_err(|e| e.to_string())?;
        if value.get("format").and_then(|f| f.as_str()) != Some(FORMAT) {
            return Err(format!("`format` is not \"{FORMAT}\""));
        }
        crate::prove::document::check_fields(&value, FIELDS)?;
        // Typed from the text (not the value) so that an error names its line and column.
        let doc: ContinuationDoc = serde_json::from_str(text).map_err(|e| e.to_string())?;
        if doc.format_version != FORMAT_VERSION {
            return Err(format!(
                "`format_version` {} is not {FORMAT_VERSION}",
                doc.format_version
            ));
        }
        // An input is re-run as written, never clamped into range.
        doc.settings.settings().check()?;
        Ok(doc)
    }

    /// Recompute the summary fields from the segments.
    pub fn summarise(&mut self) {
        self.segments
            .sort_by(|a, b| a.lo.partial_cmp(&b.lo).unwrap_or(std::cmp::Ordering::Equal));
        let [lo, hi] = self.range;
        let summary = Summary::of(&self.segments, lo, hi);
        self.coverage = summary.coverage;
        self.certified_fraction = summary.certified_fraction;
        self.certified_length = summary.certified_length;
        self.segments_total = summary.segments_total;
        self.segments_certified = summary.segments_certified;
    }

    /// The stored summary, for comparison with a recomputed one.
    pub fn summary(&self) -> Summary {
        Summary {
            coverage: self.coverage.clone(),
            certified_fraction: self.certified_fraction,
            certified_length: self.certified_length,
            segments_total: self.segments_total,
            segments_certified: self.segments_certified,
        }
    }

    /// Whether every part of the range is certified and admissible (as the segments claim).
    pub fn complete(&self) -> bool {
        let [lo, hi] = self.range;
        Coverage::of(&self.segments, lo, hi).admissible_everywhere(lo, hi)
    }

    /// Whether a unique gait is certified for every parameter value of the range (admissible
    /// or not).
    pub fn certified_throughout(&self) -> bool {
        let [lo, hi] = self.range;
        Coverage::of(&self.segments, lo, hi).certified_everywhere(lo, hi)
    }
}

/// Everything a document states about its segments as a whole; each field follows from the
/// segments (see [`Summary::of`]), and `verify` recomputes it from the re-proved ones.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    pub coverage: Coverage,
    pub certified_fraction: f64,
    pub certified_length: f64,
    pub segments_total: usize,
    pub segments_certified: usize,
}

impl Summary {
    /// The summary of `segments` over `[lo, hi]`.
    pub fn of(segments: &[Segment], lo: f64, hi: f64) -> Self {
        let coverage = Coverage::of(segments, lo, hi);
        Summary {
            certified_fraction: fraction_of(&coverage.admissible, lo, hi),
            certified_length: length_of(&coverage.admissible),
            segments_total: segments.len(),
            segments_certified: segments
                .iter()
                .filter(|s| s.outcome == SegmentOutcome::Certified)
                .count(),
            coverage,
        }
    }
}

/// The part `i` of `n` of `[lo, hi]` (the same doubles in every shard, so the parts tile).
pub fn shard_range(lo: f64, hi: f64, i: usize, n: usize) -> [f64; 2] {
    let at = |k: usize| {
        if k == 0 {
            lo
        } else if k >= n {
            hi
        } else {
            lo + (hi - lo) * k as f64 / n as f64
        }
    };
    [at(i), at(i + 1)]
}

/// Join the documents of shards `0..n` of one run into one document over the whole range.
pub fn merge(docs: &[ContinuationDoc]) -> Result<ContinuationDoc, String> {
    let first = docs.first().ok_or("nothing to merge")?;
    let n = match first.shard {
        Some([_, n]) => n,
        None => return Err("the first document is not a shard".into()),
    };
    let mut seen = vec![false; n];
    for d in docs {
        if d.format != FORMAT || d.format_version != FORMAT_VERSION {
            return Err("not a continuation document of this version".into());
        }
        let same = d.parameter == first.parameter
            && d.from == first.from
            && d.to == first.to
            && d.full_range == first.full_range
            && d.params_toml == first.params_toml
            && d.settings == first.settings;
        if !same {
            return Err("the documents come from different runs (parameter, range, file or settings differ)".into());
        }
        match d.shard {
            Some([i, m]) if m == n && i < n => {
                if seen[i] {
                    return Err(format!("shard {i}/{n} appears twice"));
                }
                if d.range != shard_range(d.full_range[0], d.full_range[1], i, n) {
                    return Err(format!(
                        "shard {i}/{n} does not cover its part of the range"
                    ));
                }
                seen[i] = true;
            }
            _ => return Err("the documents are not shards of one split".into()),
        }
    }
    if let Some(i) = seen.iter().position(|s| !s) {
        return Err(format!("shard {i}/{n} is missing"));
    }
    let mut out = first.clone();
    out.shard = None;
    out.range = first.full_range;
    out.segments = docs.iter().flat_map(|d| d.segments.clone()).collect();
    out.seconds = docs.iter().map(|d| d.seconds).sum();
    out.threads = docs.iter().map(|d| d.threads).sum();
    out.summarise();
    Ok(out)
}

/// Which certified segments `verify` re-proves.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Selection {
    /// Every one.
    All,
    /// Every certified segment at a verdict boundary (a verdict differs from the previous or
    /// next certified segment's, and the first and last), plus `count` others chosen deterministically from
    /// `seed` (CI passes the commit, so successive commits cover different segments). The
    /// others are taken as they claim.
    Sample { count: usize, seed: String },
    /// Part `index` of `count`: the certified segments whose rank among the certified ones is
    /// `index` modulo `count`; the others are taken as claimed. All parts together re-prove
    /// every segment.
    Shard { index: usize, count: usize },
    /// The certified segments at these positions (in the order of `lo`); the others are taken
    /// as claimed. For re-proving only what an edit touched.
    Segments(Vec<usize>),
}

/// The indices of `sorted` (certified or not) that `selection` re-proves.
pub fn selected(sorted: &[Segment], selection: &Selection) -> Vec<bool> {
    let certified = |i: usize| sorted[i].outcome == SegmentOutcome::Certified;
    let key = |i: usize| {
        let s = &sorted[i];
        (s.admissible, s.unilateral, s.clearance)
    };
    select_by(sorted.len(), &certified, &key, selection)
}

/// The positions among `n` segments that `selection` re-proves, given which are certified and
/// the verdicts (`key`) whose changes mark the boundaries a sample always includes.
pub fn select_by<K: PartialEq>(
    n: usize,
    certified: &dyn Fn(usize) -> bool,
    key: &dyn Fn(usize) -> K,
    selection: &Selection,
) -> Vec<bool> {
    match selection {
        Selection::All => (0..n).map(certified).collect(),
        Selection::Segments(which) => (0..n).map(|i| certified(i) && which.contains(&i)).collect(),
        Selection::Shard { index, count } => {
            let mut rank = 0usize;
            (0..n)
                .map(|i| {
                    let c = certified(i);
                    let mine = c && rank % (*count).max(1) == *index;
                    rank += c as usize;
                    mine
                })
                .collect()
        }
        Selection::Sample { count, seed } => {
            // Boundaries among the certified segments, in order: where a verdict changes.
            let cert: Vec<usize> = (0..n).filter(|&i| certified(i)).collect();
            let mut pick = vec![false; n];
            for (j, &i) in cert.iter().enumerate() {
                let first_or_last = j == 0 || j + 1 == cert.len();
                let changes = (j > 0 && key(cert[j - 1]) != key(i))
                    || (j + 1 < cert.len() && key(cert[j + 1]) != key(i));
                pick[i] = first_or_last || changes;
            }
            // FNV-1a of the seed, then splitmix64 steps: the same seed, the same sample.
            let mut state = seed.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
                (h ^ b as u64).wrapping_mul(0x100_0000_01b3)
            });
            let mut next = || {
                state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
                let mut z = state;
                z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
                z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
                z ^ (z >> 31)
            };
            let mut rest: Vec<usize> = (0..n).filter(|&i| certified(i) && !pick[i]).collect();
            for k in 0..(*count).min(rest.len()) {
                let j = k + (next() % (rest.len() - k) as u64) as usize;
                rest.swap(k, j);
                pick[rest[k]] = true;
            }
            pick
        }
    }
}

/// Re-check a continuation document: the selected certified segments re-proved (in parallel),
/// the segments inside the range and disjoint, and every summary (the exact unions of
/// [`Coverage`], the fraction, the counts) equal to the one that follows from the re-proved
/// segments (and, with a sample, the others as claimed). `Err` means the document is malformed.
pub fn verify_doc(
    doc: &ContinuationDoc,
    params: &Params<I>,
    index: usize,
    selection: &Selection,
    progress: impl Fn() + Sync,
) -> Result<Vec<Check>, String> {
    use rayon::prelude::*;
    if doc.format != FORMAT || doc.format_version != FORMAT_VERSION {
        return Err(format!(
            "not a {FORMAT} document of version {FORMAT_VERSION}"
        ));
    }
    let settings = doc.settings.settings();
    let [lo, hi] = doc.range;
    let mut checks = Vec::new();
    // The range the document speaks of is the one asked for: the doubles enclosing the decimals
    // `from` and `to` (or this shard's part of them), not a narrower one.
    let full = match (I::from_decimal(&doc.from), I::from_decimal(&doc.to)) {
        (Ok(a), Ok(b)) => [a.inf(), b.sup()],
        _ => return Err("`from` and `to` must be decimals".into()),
    };
    let expected = match doc.shard {
        Some([i, n]) if i < n => shard_range(full[0], full[1], i, n),
        Some(_) => return Err("a malformed shard".into()),
        None => full,
    };
    checks.push(Check::new(
        format!("the range is [{}, {}]", doc.from, doc.to),
        doc.full_range == full && doc.range == expected,
        format!(
            "document range {:?} (whole {:?}); the decimals give {expected:?} (whole {full:?})",
            doc.range, doc.full_range
        ),
    ));
    let mut sorted = doc.segments.clone();
    sorted.sort_by(|a, b| a.lo.total_cmp(&b.lo));
    let disjoint = sorted.windows(2).all(|w| w[0].hi <= w[1].lo);
    let inside = sorted
        .iter()
        .all(|s| s.lo >= lo && s.hi <= hi && s.lo < s.hi);
    checks.push(Check::new(
        "the segments are disjoint and inside the range",
        disjoint && inside,
        format!("{} segments in [{lo}, {hi}]", sorted.len()),
    ));
    let pick = selected(&sorted, selection);
    let results: Vec<(usize, Result<(), String>)> = sorted
        .par_iter()
        .enumerate()
        .filter(|(i, _)| pick[*i])
        .map(|(i, s)| {
            let r = verify_segment(params, index, s, &settings);
            progress();
            (i, r)
        })
        .collect();
    // A segment counts as claimed when it was not re-proved by choice (a sample), and not at
    // all when its re-proof failed.
    let mut counted: Vec<bool> = sorted
        .iter()
        .map(|s| s.outcome == SegmentOutcome::Certified)
        .collect();
    for (i, r) in &results {
        let s = &sorted[*i];
        counted[*i] = r.is_ok();
        checks.push(Check::new(
            format!(
                "segment [{}, {}] holds a unique gait in its tube",
                s.lo, s.hi
            ),
            r.is_ok(),
            match r {
                Ok(()) => format!(
                    "re-proved; admissible {:?}, unilateral {:?}",
                    s.admissible, s.unilateral
                ),
                Err(e) => e.clone(),
            },
        ));
    }
    let reproved = results.len();
    let taken = counted
        .iter()
        .zip(&pick)
        .filter(|(c, p)| **c && !**p)
        .count();
    let proved: Vec<Segment> = sorted
        .iter()
        .zip(&counted)
        .filter(|(_, ok)| **ok)
        .map(|(s, _)| s.clone())
        .collect();
    let mut recomputed = Summary::of(&proved, lo, hi);
    // The counts speak of all segments, certified or not; only the coverage needs re-proof.
    recomputed.segments_total = sorted.len();
    recomputed.segments_certified = sorted
        .iter()
        .filter(|s| s.outcome == SegmentOutcome::Certified)
        .count();
    let stored = doc.summary();
    let basis = if taken == 0 {
        format!("{reproved} re-proved segments")
    } else {
        format!("{reproved} re-proved segments and {taken} sampled out (taken as claimed)")
    };
    let same = |a: &[[f64; 2]], b: &[[f64; 2]]| a == b;
    for (name, a, b) in [
        (
            "certified",
            &stored.coverage.certified,
            &recomputed.coverage.certified,
        ),
        (
            "admissible",
            &stored.coverage.admissible,
            &recomputed.coverage.admissible,
        ),
        (
            "inadmissible",
            &stored.coverage.inadmissible,
            &recomputed.coverage.inadmissible,
        ),
    ] {
        checks.push(Check::new(
            format!("coverage.{name} is the exact union of its segments"),
            disjoint && same(a, b),
            format!(
                "stored {} parts, recomputed {} from {basis}: {}",
                a.len(),
                b.len(),
                describe_parts(b)
            ),
        ));
    }
    checks.push(Check::new(
        format!(
            "certified_fraction = {}, certified_length = {}, {} segments, {} certified",
            doc.certified_fraction,
            doc.certified_length,
            doc.segments_total,
            doc.segments_certified
        ),
        stored == recomputed,
        format!(
            "recomputed {}, {}, {}, {} from {basis}",
            recomputed.certified_fraction,
            recomputed.certified_length,
            recomputed.segments_total,
            recomputed.segments_certified
        ),
    ));
    Ok(checks)
}

/// Where a verdict changes along a certified branch: `verdict` is `before` on every segment of
/// the certified, gap-free run that ends at `lo`, `after` on the one that starts at `hi`, and
/// every segment between (undecided) is certified too, so the gait exists, unique in its tube,
/// for every parameter value of `[lo, hi]`, and the change lies in it.
#[derive(Clone, Debug, PartialEq)]
pub struct VerdictBoundary {
    /// `admissible`, `unilateral` or `clearance`.
    pub verdict: &'static str,
    pub before: Verdict,
    pub after: Verdict,
    pub lo: f64,
    pub hi: f64,
}

impl VerdictBoundary {
    /// The boundary interval's width, rounded up.
    pub fn width(&self) -> f64 {
        (I::point(self.hi) - I::point(self.lo)).sup()
    }

    /// "admissible changes from violated to holds inside spring ∈ [a, b] (width w)".
    pub fn describe(&self, parameter: &str) -> String {
        format!(
            "{} changes from {} to {} inside {parameter} ∈ [{:?}, {:?}] (width {:.2e})",
            self.verdict,
            self.before,
            self.after,
            self.lo,
            self.hi,
            self.width()
        )
    }
}

/// Every change of a decided verdict (holds ↔ violated) between segments joined by certified
/// segments sharing endpoints exactly (a gap, or a segment not certified, starts afresh), from
/// the segments' claims: as trustworthy as the segments are (after `verify`, proved).
pub fn verdict_boundaries(segments: &[Segment]) -> Vec<VerdictBoundary> {
    let mut sorted: Vec<&Segment> = segments.iter().collect();
    sorted.sort_by(|a, b| a.lo.total_cmp(&b.lo));
    type VerdictOf = fn(&Segment) -> Option<Verdict>;
    let verdicts: [(&'static str, VerdictOf); 3] = [
        ("admissible", |s| s.admissible),
        ("unilateral", |s| s.unilateral),
        ("clearance", |s| s.clearance),
    ];
    let mut out = Vec::new();
    for (name, get) in verdicts {
        // The last decided verdict of the current gap-free run, and where it was last seen.
        let mut last: Option<(Verdict, f64)> = None;
        let mut end: Option<f64> = None;
        for s in &sorted {
            let joined = end == Some(s.lo);
            if s.outcome != SegmentOutcome::Certified || !joined {
                last = None;
            }
            if s.outcome != SegmentOutcome::Certified {
                end = None;
                continue;
            }
            end = Some(s.hi);
            if let Some(v @ (Verdict::Holds | Verdict::Violated)) = get(s) {
                if let Some((before, at)) = last {
                    if before != v {
                        out.push(VerdictBoundary {
                            verdict: name,
                            before,
                            after: v,
                            lo: at,
                            hi: s.lo,
                        });
                    }
                }
                last = Some((v, s.hi));
            }
        }
    }
    out
}

/// `[a, b] ∪ [c, d] …`, for messages (at most a few parts).
pub fn describe_parts(parts: &[[f64; 2]]) -> String {
    if parts.is_empty() {
        return "∅".into();
    }
    let mut s: Vec<String> = parts
        .iter()
        .take(4)
        .map(|[a, b]| format!("[{a}, {b}]"))
        .collect();
    if parts.len() > 4 {
        s.push(format!("… ({} parts)", parts.len()));
    }
    s.join(" ∪ ")
}

/// The fields of a continuation document (see [`crate::prove::document`]).
#[rustfmt::skip]
pub const FIELDS: &[Field] = &[
    field("format", Kind::Input, "must name this format"),
    field("format_version", Kind::Input, "must be this version"),
    field("tool_version", Kind::Record, "kept"),
    field("parameter", Kind::Input, "the parameter continued, re-run"),
    field("from", Kind::Input, "the range asked for, enclosed exactly"),
    field("to", Kind::Input, "the range asked for, enclosed exactly"),
    field("full_range", Kind::Claim, "must equal the doubles enclosing `from`, `to`"),
    field("range", Kind::Claim, "must equal `full_range`, or the shard's part of it"),
    field("shard", Kind::Input, "which part of the range this document covers"),
    field("survey", Kind::Record, "kept (a survey certifies spots by design)"),
    field("params_toml", Kind::Input, "the parameter file, re-parsed and re-run"),
    field("settings", Kind::Input, "the integrator's settings, re-run"),
    field("settings.order", Kind::Input, "re-run, 4 to 60"),
    field("settings.jacobian_order", Kind::Input, "re-run, 1 to `order`"),
    field("settings.point_jacobian_order", Kind::Input, "re-run, 1 to `order`"),
    field(
        "settings.split_jacobian_order",
        Kind::Input,
        "re-run, 1 to `jacobian_order` (absent: the whole order)",
    ),
    field("settings.step_tolerance", Kind::Input, "re-run, in (0, 1)"),
    field("settings.max_steps", Kind::Input, "re-run, at least 1"),
    field("settings.t_max", Kind::Input, "re-run, positive and finite"),
    field("threads", Kind::Record, "kept"),
    field("seconds", Kind::Record, "kept"),
    field("coverage", Kind::Claim, "exact unions, recomputed from the re-proved segments"),
    field("coverage.certified", Kind::Claim, "must equal the union of re-proved segments"),
    field("coverage.admissible", Kind::Claim, "must equal the union of re-proved segments whose conditions hold"),
    field("coverage.inadmissible", Kind::Claim, "must equal the union of re-proved segments whose conditions are proved to fail"),
    field("certified_fraction", Kind::Claim, "must equal |coverage.admissible| / |range|"),
    field("certified_length", Kind::Claim, "must equal |coverage.admissible|"),
    field("segments_total", Kind::Claim, "must equal the number of segments"),
    field("segments_certified", Kind::Claim, "must equal the number of certified segments"),
    field("segments", Kind::Claim, "each certified one re-proved"),
    field("segments[].lo", Kind::Claim, "the parameter interval of the segment's theorem"),
    field("segments[].hi", Kind::Claim, "the parameter interval of the segment's theorem"),
    field("segments[].centre", Kind::Steering, "the tube's centre κ0"),
    field("segments[].root", Kind::Steering, "the tube's f64 point at κ0"),
    field("segments[].tangent", Kind::Steering, "the tube's f64 tangent"),
    field("segments[].outcome", Kind::Claim, "`certified` is re-proved; the others claim nothing"),
    field("segments[].reason", Kind::Record, "kept (why a segment is not certified)"),
    field("segments[].y", Kind::Claim, "the offset box: K(Y) ⊂ int Y recomputed"),
    field("segments[].contraction", Kind::Record, "kept: ‖I − C·DH‖∞ of the proving run; it depends on C (steering), which verify rebuilds"),
    field("segments[].admissible", Kind::Claim, "verdict, must equal the recomputed one"),
    field("segments[].unilateral", Kind::Claim, "verdict, must equal the recomputed one"),
    field("segments[].lift_off_acceleration", Kind::Claim, "must contain the recomputed enclosure"),
    field("segments[].normal_force_min", Kind::Claim, "must contain the recomputed enclosure"),
    field("segments[].clearance", Kind::Claim, "verdict, must equal the recomputed one (absent: not claimed)"),
    field("segments[].swing_foot_height_min", Kind::Claim, "must contain the recomputed enclosure"),
    field("segments[].half_phi", Kind::Claim, "the tube's hull: must contain the recomputed one"),
    field("segments[].torso_rate", Kind::Claim, "the tube's hull: must contain the recomputed one"),
    field("segments[].seconds", Kind::Record, "kept"),
];
