//! The rule every document `verify` reads follows: each field has one of four kinds, and a field
//! that is not listed is refused.
//!
//! | kind | what `verify` does with it |
//! |---|---|
//! | [`Kind::Input`] | re-runs it (parameter text, settings) |
//! | [`Kind::Claim`] | recomputes it: a stored enclosure must contain the recomputed one, a verdict must equal it, a statement must be the one generated from the verified claims, a summary must follow from the re-proved parts |
//! | [`Kind::Steering`] | uses it, never trusts it (midpoints, preconditioners, boxes to try): the proof holds whatever value it has |
//! | [`Kind::Record`] | keeps it for the reader (timings, thread counts, versions, reasons); never printed as a claim |
//!
//! Each document type lists its fields once ([`Field`] tables beside its definition); the same
//! table refuses unknown fields ([`check_fields`]) and is printed by `walker-prove verify
//! --fields` (the README's table is that output).

use serde::Serialize;
use serde_json::Value;

/// The kind of a document field.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    Input,
    Claim,
    Steering,
    Record,
}

impl Kind {
    pub fn name(self) -> &'static str {
        match self {
            Kind::Input => "input",
            Kind::Claim => "claim",
            Kind::Steering => "steering",
            Kind::Record => "record",
        }
    }
}

/// One field of a document: its path (`a.b` for a nested key, `a[].b` for a key of the objects
/// of array `a`), its kind, and what `verify` does with it.
#[derive(Clone, Copy, Debug)]
pub struct Field {
    pub path: &'static str,
    pub kind: Kind,
    pub meaning: &'static str,
}

/// Shorthand for the tables.
pub const fn field(path: &'static str, kind: Kind, meaning: &'static str) -> Field {
    Field {
        path,
        kind,
        meaning,
    }
}

/// An interval as documents store it: `[inf, sup]`.
pub type Stored = [f64; 2];

/// `x` as stored.
pub fn stored(x: crate::arith::interval::Interval) -> Stored {
    [x.inf(), x.sup()]
}

/// The stored interval, if it is one (`inf ≤ sup`, no NaN).
pub fn interval(s: &Stored) -> Option<crate::arith::interval::Interval> {
    crate::arith::interval::Interval::new(s[0], s[1])
}

/// A stored interval as statements and checks print it: `[lo, hi]` in shortest round-trip
/// exponent form (the stored doubles exactly).
pub fn show(s: &Stored) -> String {
    format!("[{:e}, {:e}]", s[0], s[1])
}

/// Whether a stored interval contains `x` (a recomputed enclosure): the check of a claim.
pub fn contains(s: &Stored, x: crate::arith::interval::Interval) -> bool {
    interval(s).is_some_and(|v| x.subset(v))
}

/// One checked claim.
#[derive(Clone, Debug, Serialize)]
pub struct Check {
    pub claim: String,
    pub holds: bool,
    pub detail: String,
}

impl Check {
    pub fn new(claim: impl Into<String>, holds: bool, detail: impl Into<String>) -> Self {
        Check {
            claim: claim.into(),
            holds,
            detail: detail.into(),
        }
    }
}

/// Refuse any key of `doc` that `fields` does not list (recursively, through objects and arrays
/// of objects). A listed path whose value is an object or array without listed sub-paths is a
/// leaf: its contents are the field's own (an interval, a matrix, a table of counts).
///
/// # Errors
/// The path of the first unknown field.
pub fn check_fields(doc: &Value, fields: &[Field]) -> Result<(), String> {
    walk(doc, "", fields)
}

fn has_children(prefix: &str, fields: &[Field]) -> bool {
    fields.iter().any(|f| {
        f.path.len() > prefix.len()
            && f.path.starts_with(prefix)
            && matches!(f.path.as_bytes()[prefix.len()], b'.' | b'[')
    })
}

fn walk(v: &Value, prefix: &str, fields: &[Field]) -> Result<(), String> {
    match v {
        Value::Object(map) => {
            for (k, child) in map {
                let path = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                if !fields.iter().any(|f| f.path == path) {
                    return Err(format!("unknown field `{path}`"));
                }
                if has_children(&path, fields) {
                    walk(child, &path, fields)?;
                }
            }
            Ok(())
        }
        Value::Array(items) => {
            let path = format!("{prefix}[]");
            for item in items {
                if item.is_object() {
                    walk(item, &path, fields)?;
                }
            }
            Ok(())
        }
        _ => Ok(()),
    }
}

/// The table of `fields` as Markdown rows (`| field | kind | meaning |`).
pub fn markdown(title: &str, fields: &[Field]) -> String {
    let mut out = format!("{title}\n\n| field | kind | what verify does |\n|---|---|---|\n");
    for f in fields {
        out += &format!("| `{}` | {} | {} |\n", f.path, f.kind.name(), f.meaning);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: &[Field] = &[
        field("a", Kind::Claim, ""),
        field("s", Kind::Input, ""),
        field("s.x", Kind::Input, ""),
        field("seg", Kind::Claim, ""),
        field("seg[].lo", Kind::Claim, ""),
        field("iv", Kind::Claim, ""),
    ];

    #[test]
    fn unknown_fields_are_refused_at_every_depth() {
        let ok = serde_json::json!({"a": 1, "s": {"x": 2}, "seg": [{"lo": 1}], "iv": [[1, 2]]});
        assert!(check_fields(&ok, T).is_ok());
        for (bad, path) in [
            (serde_json::json!({"b": 1}), "b"),
            (serde_json::json!({"s": {"y": 1}}), "s.y"),
            (
                serde_json::json!({"seg": [{"lo": 1}, {"hi": 2}]}),
                "seg[].hi",
            ),
        ] {
            assert_eq!(
                check_fields(&bad, T),
                Err(format!("unknown field `{path}`"))
            );
        }
    }
}
