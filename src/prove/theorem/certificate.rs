//! The theorem certificate: the proof tree in preorder, and `verify`, which replays it box by
//! box (every leaf re-decided by its recorded argument).

use super::*;
use serde_json::{json, Value as Json};
use std::time::Instant;

/// A box as JSON: each coordinate's name with its `[lo, hi]` (the doubles as round-trip strings).
pub fn cube_json(x: &Cube) -> Json {
    let m: serde_json::Map<String, Json> = COORDS
        .iter()
        .zip(x)
        .map(|(n, c)| {
            (
                n.to_string(),
                json!([format!("{:?}", c.inf()), format!("{:?}", c.sup())]),
            )
        })
        .collect();
    Json::Object(m)
}

/// The leaves' counts by argument, as JSON.
pub fn kinds_json(leaves: &[u64; 3]) -> Json {
    json!({"pull": leaves[0], "no_lift": leaves[1], "split": leaves[2]})
}

/// The certificate of a run (JSON).
pub fn certificate(p: &Proof) -> Json {
    json!({
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "theorem": THEOREM,
        "statement": STATEMENT,
        "tool_version": env!("CARGO_PKG_VERSION"),
        "region_text": p.region.text,
        "region": p.region.bounds_json(),
        "coordinates": COORDS,
        "encoding": ENCODING,
        "evidence": p.evidence.name(),
        "tree": p.tree,
        "proved": p.proved(),
        "boxes": p.stats.boxes,
        "leaves": p.stats.leaf_count(),
        "leaves_by_kind": kinds_json(&p.stats.leaves),
        "undecided_boxes": p.stats.undecided_count,
        "max_depth": p.stats.max_depth,
        "weakest_pull_bound": finite_or_null(p.stats.weakest_bound),
        "elapsed_seconds": p.elapsed_seconds,
        "threads": p.threads,
    })
}

/// `x` as JSON, `null` when it is not finite.
pub fn finite_or_null(x: f64) -> Json {
    if x.is_finite() {
        json!(x)
    } else {
        Json::Null
    }
}

pub use crate::prove::document::Check;

/// The outcome of [`verify`].
#[derive(Clone, Debug)]
pub struct Verification {
    pub checks: Vec<Check>,
    pub region: Region,
    pub boxes: u64,
    pub leaves: u64,
    pub undecided: u64,
    pub max_depth: usize,
    pub elapsed_seconds: f64,
}

impl Verification {
    /// Every check holds (which includes: no undecided leaf).
    pub fn all_hold(&self) -> bool {
        self.checks.iter().all(|c| c.holds)
    }
}

/// Per kind: leaves that hold, leaves that fail; and the first failing leaf.
type LeafTally = ([u64; 3], [u64; 3], Option<(char, Cube)>);

/// Deepest tree a certificate may hold.
const MAX_TREE_DEPTH: usize = 400;

/// Re-check a certificate with the current code: re-enclose the region from its text, replay
/// the splits of the tree, and re-check every leaf's argument.
///
/// # Errors
/// A certificate that is not one (wrong format, version or theorem, missing fields, a region
/// text that does not parse, a tree string that is not a complete bisection tree).
pub fn verify(cert: &Json, threads: usize) -> Result<Verification, String> {
    let start = Instant::now();
    crate::prove::document::check_fields(cert, FIELDS)?;
    let field = |k: &str| cert.get(k).ok_or_else(|| format!("missing field `{k}`"));
    if field("format")?.as_str() != Some(FORMAT) {
        return Err(format!("`format` is not \"{FORMAT}\""));
    }
    if field("format_version")?.as_u64() != Some(FORMAT_VERSION) {
        return Err(format!(
            "unsupported `format_version` (this tool reads {FORMAT_VERSION})"
        ));
    }
    if field("theorem")?.as_str() != Some(THEOREM) {
        return Err(format!("unknown `theorem` (this tool knows \"{THEOREM}\")"));
    }
    let text = field("region_text")?
        .as_str()
        .ok_or("`region_text` must be a string")?;
    let region = Region::parse("certificate region_text", text).map_err(|e| e.to_string())?;
    let tree = field("tree")?.as_str().ok_or("`tree` must be a string")?;
    let evidence = field("evidence")?
        .as_str()
        .and_then(Evidence::from_name)
        .ok_or("`evidence` must be \"closed-form\" or \"model\"")?;

    // Replay the tree; collect the leaves.
    let mut leaves: Vec<(char, Cube)> = Vec::new();
    let mut stack: Vec<(Cube, usize)> = vec![(region.root, 0)];
    let mut boxes = 0u64;
    let mut max_depth = 0usize;
    let mut chars = tree.chars().enumerate();
    while let Some((x, depth)) = stack.pop() {
        let Some((pos, c)) = chars.next() else {
            return Err("`tree` ends before every box is decided or split".into());
        };
        boxes += 1;
        max_depth = max_depth.max(depth);
        match c {
            '0'..='6' => {
                if depth >= MAX_TREE_DEPTH {
                    return Err(format!("`tree` deeper than {MAX_TREE_DEPTH}"));
                }
                let k = (c as u8 - b'0') as usize;
                let (l, r) = split_at(&x, k).ok_or_else(|| {
                    format!(
                        "`tree` position {pos}: coordinate {} cannot be split",
                        COORDS[k]
                    )
                })?;
                stack.push((r, depth + 1));
                stack.push((l, depth + 1));
            }
            'P' | 'N' | 'S' | 'U' => leaves.push((c, x)),
            other => {
                return Err(format!(
                    "`tree` position {pos}: unexpected character {other:?}"
                ))
            }
        }
    }
    if chars.next().is_some() {
        return Err("`tree` has characters after the last box".into());
    }

    // Re-check the leaves, in parallel.
    let threads = threads.max(1).min(leaves.len().max(1));
    let chunk = leaves.len().div_ceil(threads).max(1);
    let results: Vec<LeafTally> = std::thread::scope(|scope| {
        let work = |part: &[(char, Cube)]| {
            let mut ok = [0u64; 3];
            let mut bad = [0u64; 3];
            let mut first_bad = None;
            for (c, x) in part {
                if let Some(kind) = Kind::from_code(*c) {
                    if check(kind, x, evidence) {
                        ok[kind.index()] += 1;
                    } else {
                        bad[kind.index()] += 1;
                        first_bad.get_or_insert((*c, *x));
                    }
                }
            }
            (ok, bad, first_bad)
        };
        let handles: Vec<_> = leaves
            .chunks(chunk)
            .map(|part| {
                std::thread::Builder::new()
                    .spawn_scoped(scope, move || work(part))
                    .map_err(|_| part)
            })
            .collect();
        handles
            .into_iter()
            .map(|h| match h {
                Ok(h) => h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)),
                Err(part) => work(part),
            })
            .collect()
    });
    let mut ok = [0u64; 3];
    let mut bad = [0u64; 3];
    let mut first_bad: Option<(char, Cube)> = None;
    for (o, b, f) in results {
        for i in 0..3 {
            ok[i] += o[i];
            bad[i] += b[i];
        }
        if first_bad.is_none() {
            first_bad = f;
        }
    }
    let undecided = leaves.iter().filter(|(c, _)| *c == 'U').count() as u64;

    let mut checks = vec![Check {
        claim: "the tree is a complete bisection of the region".into(),
        holds: true,
        detail: format!(
            "{boxes} boxes, {} leaves, depth {max_depth}; the region re-enclosed from its text, every split replayed (two halves cover their box); facts at w = 0 from the {}",
            leaves.len(),
            match evidence {
                Evidence::ClosedForm => "closed forms (with the model's enclosures)",
                Evidence::Model => "model's own interval code for the facts at rest (L0, det M); the w-elimination and the pull bound from the closed forms",
            }
        ),
    }];
    let what = [
        "pull leaves: D > 0, N > 0, so F_y <= -P X cos^2 a / (D sin a) < 0 wherever lift-off >= 0",
        "no-lift leaves: D <= 0, S > 0, lift-off at w = 0 negative, so lift-off < 0 for every w",
        "split leaves: N > 0 where D > 0, S > 0, lift-off at w = 0 negative: one of the two at each point",
    ];
    for kind in Kind::ALL {
        let i = kind.index();
        let detail = if bad[i] == 0 {
            format!("{} leaves re-checked", ok[i])
        } else {
            let mut d = format!("{} of {} leaves FAIL", bad[i], ok[i] + bad[i]);
            if let Some((c, x)) = first_bad.filter(|(c, _)| *c == kind.code()) {
                d += &format!("; first: {} ({c})", cube_json(&x));
            }
            d
        };
        checks.push(Check {
            claim: what[i].into(),
            holds: bad[i] == 0,
            detail,
        });
    }
    checks.push(Check {
        claim: "no undecided leaf".into(),
        holds: undecided == 0,
        detail: format!("{undecided} undecided"),
    });
    let stated = (
        cert.get("boxes").and_then(Json::as_u64),
        cert.get("leaves").and_then(Json::as_u64),
        cert.get("undecided_boxes").and_then(Json::as_u64),
        cert.get("proved").and_then(Json::as_bool),
    );
    let recomputed = (
        Some(boxes),
        Some(leaves.len() as u64),
        Some(undecided),
        Some(undecided == 0),
    );
    let by_kind =
        [b'P', b'N', b'S'].map(|k| leaves.iter().filter(|(c, _)| *c as u8 == k).count() as u64);
    let descriptive = [
        ("statement", json!(STATEMENT)),
        ("region", region.bounds_json()),
        ("coordinates", json!(COORDS)),
        ("encoding", json!(ENCODING)),
        ("leaves_by_kind", kinds_json(&by_kind)),
        ("max_depth", json!(max_depth)),
    ];
    for (key, want) in descriptive {
        checks.push(Check {
            claim: format!("`{key}` is the one the tree and the region give"),
            holds: cert.get(key) == Some(&want),
            detail: format!("recomputed {want}"),
        });
    }
    checks.push(Check {
        claim: "the stated counts match the tree".into(),
        holds: stated == recomputed,
        detail: format!(
            "stated boxes {:?}, leaves {:?}, undecided {:?}, proved {:?}",
            stated.0, stated.1, stated.2, stated.3
        ),
    });
    Ok(Verification {
        checks,
        region,
        boxes,
        leaves: leaves.len() as u64,
        undecided,
        max_depth,
        elapsed_seconds: start.elapsed().as_secs_f64(),
    })
}
