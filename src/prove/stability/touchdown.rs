//! The tangential touchdown: at `R x0` the swing foot is on the ground with velocity exactly zero
//! and positive vertical acceleration, and no earlier touchdown with the foot in front (see the
//! parent module's documentation).

use super::*;

/// The certified facts about the gait's touchdown (see the module documentation).
#[derive(Clone, Debug)]
pub struct CertifiedTouchdown {
    /// The box `X` with the unique root.
    pub root_box: [I; 2],
    /// `2 t*`.
    pub touchdown_time: I,
    /// Foot height, velocity and position ahead at `R x0(X)`.
    pub foot_height: I,
    pub foot_velocity: [I; 2],
    pub foot_ahead: I,
    /// Vertical acceleration at touchdown (the lift-off acceleration) and `A`.
    pub vertical_acceleration: I,
    pub quadratic_coefficient: I,
    /// The acceleration vector `α` and `|α|`.
    pub acceleration: [I; 2],
    pub acceleration_norm: I,
    /// No earlier touchdown with the foot `min_foot_ahead` or more in front, or why not proved.
    pub first_touchdown: Result<(), String>,
    /// All of: velocity zero, acceleration positive, foot in front, first touchdown.
    pub tangential: bool,
}

/// The box of a Krawczyk outcome, if uniqueness was proved.
pub fn unique_box(c: &Certification) -> Option<[I; 2]> {
    match &c.tight {
        KrawczykOutcome::Unique { x, .. } => Some(*x),
        _ => None,
    }
}

/// What the touchdown argument takes from a proof of the half step, by either route (the
/// walker's engine or the library's generic pipeline).
#[derive(Clone, Debug)]
pub struct HalfStep {
    /// The box `X` of `(half_phi, torso_rate)` with exactly one zero of `H`.
    pub root_box: [I; 2],
    /// The half period `t*` over `X`.
    pub half_period: I,
    /// The orbit from every state of `X` over the half step, as sets with their times in time
    /// order (from 0; any validated enclosure of the same flow).
    pub sets: Vec<(I, IVec)>,
}

impl HalfStep {
    /// The engine's certification, when its box has a unique root.
    pub fn of_certification(c: &Certification) -> Option<HalfStep> {
        Some(HalfStep {
            root_box: unique_box(c)?,
            half_period: c.conditions.half_period,
            sets: c
                .box_enclosure
                .steps
                .iter()
                .map(|s| (s.t + I::new(0.0, s.h).unwrap_or_else(I::entire), s.apriori))
                .collect(),
        })
    }
}

/// Prove that the certified gait's touchdown is tangential and the first one (see the module
/// documentation for the argument).
pub fn certify_touchdown(
    params: &Params<I>,
    half: &HalfStep,
    min_foot_ahead: f64,
) -> CertifiedTouchdown {
    let x = half.root_box;
    let x0 = model::symmetric_initial_state(x[0], x[1]);
    let rx0 = hybrid::reflect(&x0);
    let foot_height = model::swing_foot_height(params, &rx0);
    let foot_velocity = model::swing_foot_velocity(params, &rx0);
    let foot_ahead = hybrid::foot_ahead(params, &rx0);
    let acc = model::accelerations(params, &rx0);
    let alpha = model::swing_foot_acceleration_with(params, &rx0, &acc);
    // Both enclose the same number (the model is odd in q at rest): intersect. Disjoint ones
    // (which no correct computation gives) leave the touchdown unproved.
    let lift = model::lift_off_acceleration(params, x[0], x[1]);
    let vertical = alpha[1].intersect(lift);
    let ahead_min = params.leg_length * I::of_shortest_decimal(min_foot_ahead);
    let first_touchdown = match vertical {
        Some(_) => first_touchdown(params, &half.sets, ahead_min),
        None => Err(format!(
            "the vertical accelerations at touchdown {} and at lift-off {lift} are disjoint",
            alpha[1]
        )),
    };
    let vertical = vertical.unwrap_or(alpha[1]);
    let quadratic = vertical / I::from_exact(2.0);
    let acceleration_norm = (alpha[0].sqr() + vertical.sqr()).sqrt();
    let zero = |v: I| v.inf() == 0.0 && v.sup() == 0.0;
    let tangential = zero(foot_velocity[0])
        && zero(foot_velocity[1])
        && vertical.is_certainly_positive()
        && (foot_ahead - ahead_min).is_certainly_positive()
        && foot_height.contains(0.0)
        && first_touchdown.is_ok();
    CertifiedTouchdown {
        root_box: x,
        touchdown_time: half.half_period * I::from_exact(2.0),
        foot_height,
        foot_velocity,
        foot_ahead,
        vertical_acceleration: vertical,
        quadratic_coefficient: quadratic,
        acceleration: [alpha[0], vertical],
        acceleration_norm,
        first_touchdown,
        tangential,
    }
}

/// On every set of the half step, `h > 0` or `|x_f| < ahead_min`, except on the first sets
/// from the lift-off, where `h(0) = ḣ(0) = 0` and `ḧ > 0` over each set (so `h` is convex and
/// positive after 0 there). By the mirror relations this excludes a touchdown with the foot
/// `ahead_min` in front during `(0, 2t*)`.
pub(super) fn first_touchdown(
    params: &Params<I>,
    sets: &[(I, IVec)],
    ahead_min: I,
) -> Result<(), String> {
    if sets.is_empty() {
        return Err("no enclosure of the half step's orbit".into());
    }
    let mut convex = true;
    for (k, (t, y)) in sets.iter().enumerate() {
        if convex {
            let acc = model::swing_foot_vertical_acceleration(params, y);
            if acc.is_certainly_positive() {
                continue;
            }
            if k == 0 {
                return Err(format!(
                    "the foot's vertical acceleration over the first step is {acc}, not certainly positive"
                ));
            }
            convex = false;
        }
        let h = model::swing_foot_height(params, y);
        let xf = hybrid::foot_ahead(params, y);
        let near =
            (ahead_min - xf).is_certainly_positive() && (xf + ahead_min).is_certainly_positive();
        if !(h.is_certainly_positive() || near) {
            return Err(format!(
                "step {k} (t ∈ {t}): foot height {h} and position {xf} do not exclude a touchdown"
            ));
        }
    }
    Ok(())
}
