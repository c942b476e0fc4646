//! A model's physical conditions ([`crate::models::model::Model::conditions`]) over a proved
//! box: their verdicts, the claims a model certificate stores, `verify`'s checks of them, and the
//! sentence of the statement they make.
//!
//! A condition is a quantity `q` of the state that must be positive:
//! - at the start (`Where::Start`): `q(chart(u))` enclosed over the box `X` itself; it holds when
//!   the enclosure is certainly positive and is violated when it is certainly negative (every
//!   point of `X`, so the one orbit in it);
//! - along the segment from the start to the counted crossing (`Where::Along`): `min q` enclosed
//!   from the C¹ run over the derivative box `D ⊇ X` ([`AlongBounds`]); it holds when the lower
//!   bound is positive, and is violated when some enclosure at times certainly on the segment is
//!   certainly negative, which the claim's `witness` names (a time interval and the value there).

use crate::arith::interval::Interval as I;
use crate::flow::poincare::{eval, AlongBounds, MapEnclosure};
use crate::models::model::{ModelTapes, Where};
use crate::prove::certify::Verdict;
use crate::prove::document::Check;
use serde::{Deserialize, Serialize};

pub use crate::prove::document::Stored;
use crate::prove::document::{interval as iv, show, stored as st};

/// Where a condition was proved to fail.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Witness {
    /// The times (an enclosure of a step, or of the crossing time).
    pub time: Stored,
    /// The quantity's enclosure there (certainly negative).
    pub value: Stored,
}

/// One condition's claim in a model certificate.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct ConditionClaim {
    /// The model's name of the condition.
    pub name: String,
    /// `start` or `along`.
    pub at: String,
    /// At the start: the quantity over the box's initial states. Along: an enclosure of its
    /// minimum over the segment.
    pub bound: Stored,
    /// Proved to hold, proved to fail, or neither.
    pub verdict: Verdict,
    /// Along, when violated: where the quantity is certainly negative.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub witness: Option<Witness>,
}

/// The conditions' claims over the box `x` of a proof whose C¹ map over the derivative box is
/// `over_box`, in the model's order.
///
/// # Errors
/// A condition whose enclosure is unbounded (a division by an interval holding 0, say): it can
/// be neither decided nor stored.
pub fn claims(
    tapes: &ModelTapes,
    params: &[I],
    x: &[I],
    over_box: &MapEnclosure,
) -> Result<Vec<ConditionClaim>, String> {
    if tapes.conditions.is_empty() {
        return Ok(Vec::new());
    }
    let start = eval(&tapes.chart, params, x);
    let at_start = eval(&tapes.condition_values, params, &start);
    let mut out = Vec::new();
    for (k, c) in tapes.conditions.iter().enumerate() {
        let claim = match (c.at, over_box.along.get(k)) {
            (Where::Start, _) => start_claim(&c.name, at_start[k]),
            (Where::Along, Some(b)) => along_claim(&c.name, b),
            (Where::Along, None) => {
                return Err(format!(
                    "condition `{}`: no enclosure along the orbit (not a C¹ run)",
                    c.name
                ))
            }
        };
        if claim.bound.iter().any(|v| !v.is_finite()) {
            return Err(format!(
                "condition `{}`: its enclosure is unbounded ([{}, {}])",
                c.name, claim.bound[0], claim.bound[1]
            ));
        }
        out.push(claim);
    }
    Ok(out)
}

fn start_claim(name: &str, value: I) -> ConditionClaim {
    let verdict = if value.inf() > 0.0 {
        Verdict::Holds
    } else if value.sup() < 0.0 {
        Verdict::Violated
    } else {
        Verdict::Undecided
    };
    ConditionClaim {
        name: name.into(),
        at: Where::Start.word().into(),
        bound: st(value),
        verdict,
        witness: None,
    }
}

fn along_claim(name: &str, b: &AlongBounds) -> ConditionClaim {
    let verdict = if b.negative.is_some() {
        Verdict::Violated
    } else if b.lo > 0.0 {
        Verdict::Holds
    } else {
        Verdict::Undecided
    };
    ConditionClaim {
        name: name.into(),
        at: Where::Along.word().into(),
        bound: [b.lo, b.hi],
        verdict,
        witness: b.negative.map(|(t, v)| Witness {
            time: st(t),
            value: st(v),
        }),
    }
}

/// Whether the orbit is admissible: every required condition holds.
pub fn admissible(tapes: &ModelTapes, claims: &[ConditionClaim]) -> bool {
    tapes
        .conditions
        .iter()
        .zip(claims)
        .all(|(c, k)| !c.required || k.verdict == Verdict::Holds)
}

fn contains(stored: &Stored, x: &Stored) -> bool {
    iv(stored).zip(iv(x)).is_some_and(|(s, x)| x.subset(s))
}

/// `verify`'s checks of stored condition claims against the recomputed ones: the same
/// conditions in the model's order, each stored bound (and witness) containing the recomputed
/// one, the same verdict, and each verdict following from the stored numbers themselves.
pub fn checks(stored: &[ConditionClaim], fresh: &[ConditionClaim]) -> Vec<Check> {
    let names = |c: &[ConditionClaim]| {
        c.iter()
            .map(|k| format!("{} ({})", k.name, k.at))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if stored.len() != fresh.len()
        || stored
            .iter()
            .zip(fresh)
            .any(|(s, f)| s.name != f.name || s.at != f.at)
    {
        return vec![Check::new(
            "conditions",
            false,
            format!(
                "must be the model's conditions, in order: {} (stored: {})",
                names(fresh),
                names(stored)
            ),
        )];
    }
    let mut out = Vec::new();
    for (s, f) in stored.iter().zip(fresh) {
        let claim = format!("conditions.{}", s.name);
        out.push(Check::new(
            format!("{claim}.bound"),
            contains(&s.bound, &f.bound),
            format!("recomputed {}", show(&f.bound)),
        ));
        let follows = match (s.verdict, s.at.as_str(), &s.witness) {
            (Verdict::Holds, _, None) => s.bound[0] > 0.0,
            (Verdict::Violated, "start", None) => s.bound[1] < 0.0,
            (Verdict::Violated, "along", Some(w)) => w.value[1] < 0.0,
            (Verdict::Undecided, _, None) => true,
            _ => false,
        };
        out.push(Check::new(
            format!("{claim}.verdict"),
            s.verdict == f.verdict && follows,
            format!(
                "recomputed: {}{}",
                f.verdict,
                if follows {
                    ""
                } else {
                    " (and the stored numbers do not give the stored verdict)"
                }
            ),
        ));
        let witness_ok = match (&s.witness, &f.witness) {
            (None, None) => true,
            (Some(a), Some(b)) => contains(&a.time, &b.time) && contains(&a.value, &b.value),
            _ => false,
        };
        out.push(Check::new(
            format!("{claim}.witness"),
            witness_ok,
            match &f.witness {
                Some(w) => format!("recomputed: {} at t ∈ {}", show(&w.value), show(&w.time)),
                None => "recomputed: none".into(),
            },
        ));
    }
    out
}

/// The statement's sentence on the conditions, from the stored claims (empty without
/// conditions).
pub fn sentence(tapes: &ModelTapes, claims: &[ConditionClaim]) -> String {
    if tapes.conditions.is_empty() {
        return String::new();
    }
    let parts: Vec<String> = tapes
        .conditions
        .iter()
        .zip(claims)
        .map(|(c, k)| {
            let what = match c.at {
                Where::Start => format!(
                    "{} (`{}`) lies in {} at the start",
                    c.meaning,
                    c.name,
                    show(&k.bound)
                ),
                Where::Along => format!(
                    "the minimum of {} (`{}`) over the segment to the crossing lies in {}",
                    c.meaning,
                    c.name,
                    show(&k.bound)
                ),
            };
            let verdict = match (k.verdict, &k.witness) {
                (Verdict::Holds, _) => "positive: it holds".to_string(),
                (Verdict::Violated, Some(w)) => format!(
                    "it fails: the quantity lies in {} < 0 for t ∈ {}",
                    show(&w.value),
                    show(&w.time)
                ),
                (Verdict::Violated, None) => "negative: it fails".to_string(),
                (Verdict::Undecided, _) => "neither positive nor negative is proved".to_string(),
            };
            let role = if c.required { "required" } else { "reported" };
            format!("{what}, {verdict} ({role})")
        })
        .collect();
    let verdict = if admissible(tapes, claims) {
        "every required condition holds: the orbit is admissible"
    } else {
        "a required condition is not proved: the orbit is not shown admissible"
    };
    format!(" Conditions: {}; {verdict}.", parts.join("; "))
}
