//! The full step's stability of the Gomes–Ruina model ([`crate::models::gomes_ruina::model`]),
//! claimed in its model certificates.
//!
//! The library's symmetric shooting proves half of the gait; its `DG = I + DH` has no
//! multipliers of the orbit, and the walker's step-to-step map has none either: its touchdown is
//! tangential, so the map is not continuous at the gait ([`crate::prove::stability`]). What
//! decides the full step is the walker's own argument (tangential first touchdown, the
//! square-root law, the jump at the landing), run here over the generic pipeline's proof: the
//! box `X` with exactly one zero of `H`, the half period over it, and the orbit's sets over the
//! half step from the proof's C¹ run. Its further runs (the sensitivities and the continuation
//! through the tangency) use the walker's validated integrator on the same equations.

use crate::arith::interval::Interval as I;
use crate::models::gomes_ruina::Params;
use crate::prove::document::Check;
use crate::prove::fixed_point::{FixedPointProof, Stability};
use crate::prove::stability::{self, CertifiedPart, Direction, HalfStep};
use crate::studies::hybrid::HybridSettings;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The model kind the argument belongs to.
pub use crate::models::gomes_ruina::model::KIND;

use crate::prove::document::{contains, show, stored as st, Stored};

/// The full step's claim: the facts the instability rests on, and the verdict.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FullStepClaim {
    /// `2t*`, when the swing foot touches the ground again.
    pub touchdown_time: Stored,
    /// The swing foot's vertical acceleration there (the lift-off acceleration, by symmetry).
    pub touchdown_acceleration: Stored,
    /// Whether the touchdown is proved tangential and the first one with the foot
    /// [`HybridSettings::min_foot_ahead`] leg lengths or more in front.
    pub tangential: bool,
    /// Per perturbation direction, `c0 = −∂(min h)/∂δ` (absent where the run failed).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub c0: BTreeMap<String, Stored>,
    /// Per direction, the square-root law's coefficient `k` (impact speed `k √|δ|`).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub k: BTreeMap<String, Stored>,
    /// On the side that misses the tangency: when the continued orbit lands after it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub landing_delay: Option<Stored>,
    /// Its impact speed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub impact_speed: Option<Stored>,
    /// A lower bound of the post-collision state's distance from the gait's, `‖x⁺ − x*‖∞`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub distance_lower: Option<f64>,
    /// `unstable` when every fact above is proved (the step-to-step map jumps at the gait, so
    /// it is not Lyapunov stable), else `undecided`.
    pub verdict: Stability,
    /// What failed, when undecided (a record: kept, never a claim).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

/// Whether a model kind has the argument.
pub fn applies_to(kind: &str) -> bool {
    kind == KIND
}

/// The walker's parameters from the model's, in the model's order.
fn params_of(p: &[I]) -> Params<I> {
    Params::from_array(std::array::from_fn(|i| p[i]))
}

/// Run the argument over a proof of the half step (`params` in the model's order, `order` the
/// Taylor order of the further runs). A box without a unique zero claims nothing.
pub fn claim(params: &[I], order: usize, proof: &FixedPointProof) -> Option<FullStepClaim> {
    if !proof.unique || proof.x.len() != 2 {
        return None;
    }
    let half = HalfStep {
        root_box: [proof.x[0], proof.x[1]],
        half_period: proof.time,
        sets: proof
            .over_box
            .along_sets
            .iter()
            .map(|(t, x)| (*t, std::array::from_fn(|i| x[i])))
            .collect(),
    };
    let part =
        stability::certified_part_of(&params_of(params), order, &half, &HybridSettings::default());
    Some(claim_of(&part))
}

fn claim_of(part: &CertifiedPart) -> FullStepClaim {
    let t = &part.touchdown;
    let (mut c0, mut k) = (BTreeMap::new(), BTreeMap::new());
    if let Ok(laws) = &part.sqrt_law {
        for law in laws {
            c0.insert(law.direction.name().to_string(), st(law.c0));
            k.insert(law.direction.name().to_string(), st(law.k));
        }
    }
    let jump = part.jump.as_ref().ok();
    let reason = if part.instability_certified() {
        None
    } else if let Err(e) = &t.first_touchdown {
        Some(format!("first touchdown: {e}"))
    } else if !t.tangential {
        Some("the touchdown is not proved tangential".into())
    } else if let Err(e) = &part.sqrt_law {
        Some(format!("square-root law: {e}"))
    } else if let Err(e) = &part.jump {
        Some(format!("jump: {e}"))
    } else {
        Some("a coefficient c0 does not exclude 0, or the jump's distance is not positive".into())
    };
    FullStepClaim {
        touchdown_time: st(t.touchdown_time),
        touchdown_acceleration: st(t.vertical_acceleration),
        tangential: t.tangential,
        c0,
        k,
        landing_delay: jump.map(|j| st(j.landing_delay)),
        impact_speed: jump.map(|j| st(j.impact_speed)),
        distance_lower: jump.map(|j| j.deviation_lower),
        verdict: if reason.is_none() {
            Stability::Unstable
        } else {
            Stability::Undecided
        },
        reason,
    }
}

/// The checks of a stored claim against the recomputed one, labelled `full_step.FIELD`.
pub fn checks(stored: &FullStepClaim, fresh: &FullStepClaim) -> Vec<Check> {
    let label = |f: &str| format!("full_step.{f}");
    let show = |v: Option<Stored>| v.as_ref().map_or("none".to_string(), show);
    let mut out = vec![
        Check::new(
            label("touchdown_time"),
            contains(&stored.touchdown_time, iv(fresh.touchdown_time)),
            format!("recomputed {}", show(Some(fresh.touchdown_time))),
        ),
        Check::new(
            label("touchdown_acceleration"),
            contains(
                &stored.touchdown_acceleration,
                iv(fresh.touchdown_acceleration),
            ),
            format!("recomputed {}", show(Some(fresh.touchdown_acceleration))),
        ),
        Check::new(
            label("tangential"),
            stored.tangential == fresh.tangential,
            format!("recomputed: {}", fresh.tangential),
        ),
    ];
    for (name, s, f) in [("c0", &stored.c0, &fresh.c0), ("k", &stored.k, &fresh.k)] {
        let same_directions = s.keys().eq(f.keys());
        let all = same_directions && s.iter().zip(f).all(|((_, a), (_, b))| contains(a, iv(*b)));
        out.push(Check::new(
            label(name),
            all,
            format!(
                "stored ⊇ recomputed for each of {:?}",
                f.keys().collect::<Vec<_>>()
            ),
        ));
    }
    let optional = |a: Option<Stored>, b: Option<Stored>| match (a, b) {
        (Some(a), Some(b)) => contains(&a, iv(b)),
        (None, None) => true,
        _ => false,
    };
    out.push(Check::new(
        label("landing_delay"),
        optional(stored.landing_delay, fresh.landing_delay),
        format!("recomputed {}", show(fresh.landing_delay)),
    ));
    out.push(Check::new(
        label("impact_speed"),
        optional(stored.impact_speed, fresh.impact_speed),
        format!("recomputed {}", show(fresh.impact_speed)),
    ));
    out.push(Check::new(
        label("distance_lower"),
        match (stored.distance_lower, fresh.distance_lower) {
            (Some(a), Some(b)) => a <= b,
            (None, None) => true,
            _ => false,
        },
        format!(
            "stored ≤ recomputed lower bound {}",
            fresh
                .distance_lower
                .map_or("none".into(), |d| format!("{d:e}"))
        ),
    ));
    out.push(Check::new(
        label("verdict"),
        stored.verdict == fresh.verdict,
        format!("recomputed: {}", fresh.verdict),
    ));
    out
}

/// A recomputed claim's interval (always one: it was stored from an interval).
fn iv(s: Stored) -> I {
    crate::prove::document::interval(&s).unwrap_or_else(I::entire)
}

/// The sentence a statement ends with, from the (verified) claim.
pub fn sentence(c: &FullStepClaim) -> String {
    if c.verdict != Stability::Unstable {
        return " The full step's stability is not decided.".into();
    }
    let c0: Vec<String> = Direction::ALL
        .iter()
        .filter_map(|d| {
            c.c0.get(d.name())
                .map(|v| format!("{} {}", d.name(), show(v)))
        })
        .collect();
    format!(
        " The full step is not Lyapunov stable: the swing foot touches the ground again at \
         2t* ∈ {} tangentially (velocity exactly 0, vertical acceleration in {}), the first \
         touchdown with the foot {} leg lengths or more in front; in each of the four \
         perturbation directions the minimum of its height near there moves at the rate −c0 with c0 ≠ 0 ({}); \
         on the side that misses the tangency the continued orbit lands {} later at speed {} \
         and the collision leaves a state at distance at least {:e} from the gait's, however \
         small the perturbation, so the step-to-step map jumps at the gait (assuming, as the \
         model does, that the floor acts on the swing foot only at such a heelstrike).",
        show(&c.touchdown_time),
        show(&c.touchdown_acceleration),
        HybridSettings::default().min_foot_ahead,
        c0.join(", "),
        c.landing_delay.as_ref().map_or("?".into(), show),
        c.impact_speed.as_ref().map_or("?".into(), show),
        c.distance_lower.unwrap_or(0.0),
    )
}
