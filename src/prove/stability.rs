//! Stability of the collisionless gait: perturbation studies (f64), the square-root law, and
//! what the validated enclosures prove.
//!
//! The paper leaves stability open ("They cannot be formally stable … it is possible that the
//! gaits have a one-sided stability … Alternatively, the solution could also be unstable").
//! The notion used here is the standard one for walking models: the gait's post-collision state
//! `x*` (the symmetric double-support state) is a fixed point of the step-to-step map `G` that
//! takes a post-collision state to the next post-collision state (a Poincaré map on the
//! collision surface; McGeer 1990, Garcia et al. 1998). Deviations are `‖x − x*‖∞` on that
//! surface.
//!
//! # Why classical Floquet multipliers do not decide it
//!
//! At the gait the swing foot meets the ground *tangentially* (zero velocity, positive
//! acceleration). A perturbation of size δ moves the minimum of the foot height near touchdown
//! by `−c0·δ` to first order. On the side `c0 δ > 0` the foot crosses the ground a time
//! `s* = √(c0 δ / A)` early (`A` = half the vertical acceleration at touchdown) and strikes it at
//! a speed `≈ |α| s* = k √|δ|` with `k = |α| √(|c0|/A)` (`α` the foot's acceleration vector at
//! touchdown). On the side `c0 δ < 0` it clears the tangency and lands a finite time later at a
//! finite speed. `G` is therefore not differentiable at `x*` on one side and not even continuous
//! on the other: its "multipliers" do not exist. [`monodromy`] computes the linearisation of the
//! *smooth single-stance flow* over one full step, relabelled, and reports it for what it is:
//! the linearisation of a collisionless continuation that no perturbed walker follows.
//!
//! # The certified statements
//!
//! All enclosures below come from [`crate::prove::certify::certify`] (the box `X` with a unique root
//! of `H`, the lift-off acceleration over `X`, the C¹ enclosure over the isolating box) and from
//! further runs of the validated integrator [`FlowEncloser`], in outward-rounded interval
//! arithmetic.
//!
//! **Reversibility.** With `R(q, q̇) = (−q, q̇)` (reflection in the vertical through the stance
//! foot with time reversal), `M(−q) = M(q)` and `v(−q, q̇) = −v(q, q̇)` in `M q̈ = v` (cosines of
//! differences are even, sines odd, the springs linear, the rates enter squared). Hence if
//! `q(t)` solves the single-stance equations so does `q̃(t) = −q(c − t)`. At a zero of `H` the
//! state at the crossing `t*` is `(0, 0, 0, u)`, fixed by `R`; with `c = 2t*`, `q̃` and `q` have
//! the same state at `t*`, so by uniqueness `q(2t* − s) = −q(s)` and `q̇(2t* − s) = q̇(s)`
//! wherever either side exists. In particular the state at `2t*` is exactly
//! `R x0 = (−a, a, 0, 0, 0, w)`, the foot height satisfies `h(2t* − s) = h(s)` and the foot's
//! horizontal position `x_f(2t* − s) = −x_f(s)`.
//!
//! **Tangential touchdown** ([`certify_touchdown`]). At `R x0` the swing foot has height
//! `l (cos a − cos a) = 0`, velocity exactly zero (the leg rates vanish), is `2 l sin a` in front,
//! and has vertical acceleration `−l sin a (θ̈1(0) + θ̈2(0))` (the model is odd in `q` at rest),
//! which is the lift-off acceleration certified positive over `X`. So `h(2t* + s) = A s² + O(s³)`
//! with `A = ÿ/2`, enclosed. It is the *first* touchdown: on every step box of the certified
//! half-step enclosure either `h > 0` or `|x_f| < 0.6 l` (for the first box, which starts at the
//! lift-off, `h(0) = ḣ(0) = 0` and `ḧ > 0` over the box give `h > 0` after 0), and by the mirror
//! relations the same holds on the second half; so no crossing with the foot 0.6 l or more in
//! front happens in `(0, 2t*)`. The acceleration vector `α` is the model's
//! `swing_foot_acceleration` evaluated in intervals at `R x0(X)`.
//!
//! **The coefficient `c0`** ([`certify_sqrt_law`]), certified, from derivatives of section
//! maps only. Let `y(δ)` be the state where the orbit from `x0 + δ d` crosses `θ1 = 0`
//! (midstance); its `(θ2, ψ)` components are `H` along `d`, with derivative `H_d`, enclosed by a
//! C¹ run with the embedding `d`. Let `B` be the *backward* flow's first hit of the section
//! `Σ' = {g = 0}`, `g = ψ + 2(θ1 + θ2) + θ̇1/4`, which contains every symmetric double-support
//! state at rest (so `B(y(0)) = x0` exactly, whatever the digits of the root) and is
//! transversal there (`ġ = w + θ̈1(0)/4 < 0`); and `F = h ∘ B`. Since `ḣ(x0) = 0`, `F` agrees to
//! first order with the minimum of `h` along the backward orbit near `x0`. The forward orbit
//! from `y` is `R` applied to the backward orbit from `R y`, and `h ∘ R = h`; the backward
//! orbit from `y(δ)` itself passes through `x0 + δ d`, where `h = 0` and `ḣ = O(δ)`. So the
//! minimum of `h` near touchdown is
//! `m(δ) = F(R y(δ)) − F(y(δ)) + O(δ²) = −2 (∂_{θ2}F · H_{d,1} + ∂_ψ F · H_{d,2}) δ + O(δ²)`,
//! and `c0 = −m'(0) = 2 (∂_{θ2}F · H_{d,1} + ∂_ψ F · H_{d,2})`. `∂F` comes from one C¹ run of
//! the time-reversed flow, in coordinates `z = (−g, θ1, θ2, ψ, θ̇2, ψ̇)` in which `Σ'` is
//! `z0 = 0` (an exact linear change of variables, [`Explicit`] dynamics), from a box containing
//! the certified midstance state.
//!
//! **The square-root law** then follows by Taylor's theorem (an analytic step, not numerics):
//! `h(2t* + s; δ) = A s² − c0 δ + O(|s|³ + |δ| |s| + δ²)`, so for `c0 δ > 0` small the foot
//! first reaches the ground at `s = −√(c0 δ/A) (1 + o(1))` with speed
//! `|α| √(c0 δ/A) (1 + o(1))`: the exponent is ½ and the coefficient is the enclosed `k`.
//!
//! **The jump and instability** ([`certify_jump`]). The gait's orbit continued through the
//! tangency without a collision (from the exact state `R x0`) is enclosed in coordinates
//! `z = (θ1 + θ2 + c, θ2, ψ, θ̇1 + θ̇2, θ̇2, ψ̇)` with a tiny exact `c > 0`: with the foot in
//! front, `sign h = sign(θ1 + θ2)`. The run proves `θ1 + θ2 > 0` on every step until the swing
//! foot lands (first step: `σ(0) = σ̇(0) = 0`, `σ̈ > 0` over its box), a transversal landing at a
//! time `2t* + s_J` with `s_J` enclosed, and — applying the collision map in intervals — a
//! post-collision state whose distance from `x*` is at least `D_J > 0`. For a perturbation on the
//! side `c0 δ < 0`, the minimum near `2t*` is `|c0 δ| + O(δ²) > 0` (no touchdown there); every
//! other certified strict inequality is on a compact piece of the orbit and persists for small
//! δ; so the first touchdown converges to the certified landing as δ → 0, and so does the
//! post-collision state. Hence, for every direction with `c0 ≠ 0`, perturbations of arbitrarily
//! small size on that side leave the ball of radius `D_J` after one step: **the step-to-step map
//! is discontinuous at `x*` and `x*` is not Lyapunov stable.** The continuity argument is
//! analytic; every number in it is certified.

use crate::arith::interval::Interval as I;
use crate::arith::scalar::Scalar;
use crate::flow::dynamics::Explicit;
use crate::flow::enclose::{EncloseError, EncloseSettings, FlowEncloser, IVec};
use crate::flow::taylor::{Rec, WalkerSeries};
use crate::models::gomes_ruina::params::ParamFile;
use crate::models::gomes_ruina::{self as model, Params, State};
use crate::prove::certify::Certification;
use crate::prove::krawczyk::KrawczykOutcome;
use crate::studies::hybrid::{self, HybridSettings};
use crate::studies::search::SearchError;
use num_traits::Zero;
use serde::Serialize;

pub use crate::studies::perturbation::*;

// ---------------------------------------------------------------------------------------------
// The certified part
// ---------------------------------------------------------------------------------------------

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
fn first_touchdown(params: &Params<I>, sets: &[(I, IVec)], ahead_min: I) -> Result<(), String> {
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

/// The certified coefficient `c0` and square-root coefficient `k` of one direction.
#[derive(Clone, Debug)]
pub struct CertifiedSqrt {
    pub direction: Direction,
    /// `H_d`: the derivative of `(θ2, ψ)` at midstance along the direction.
    pub dh: [I; 2],
    pub c0: I,
    /// `k = |α| √(|c0|/A)`, exponent ½.
    pub k: I,
    /// The side `sign(c0)` on which the foot crosses, when `c0` excludes zero.
    pub crossing_side: Option<f64>,
}

/// The section function `g = ψ + 2(θ1 + θ2) + θ̇1/4` of the backward run, and coordinates
/// `z = (−g, θ1, θ2, ψ, θ̇2, ψ̇)`; `x(z)` has `θ̇1 = −4 z0 − 4 z3 − 8 (z1 + z2)`.
fn backward_x_of_z<S: Scalar>(z: &[S]) -> State<S> {
    let four = S::from_exact(4.0);
    let eight = S::from_exact(8.0);
    let u1 = -(four.clone() * z[0].clone())
        - four * z[3].clone()
        - eight * (z[1].clone() + z[2].clone());
    [
        z[1].clone(),
        z[2].clone(),
        z[3].clone(),
        u1,
        z[4].clone(),
        z[5].clone(),
    ]
}

fn backward_z_of_x<S: Scalar>(x: &[S]) -> [S; 6] {
    let two = S::from_exact(2.0);
    let quarter = S::from_exact(0.25);
    let g = x[2].clone() + two * (x[0].clone() + x[1].clone()) + quarter * x[3].clone();
    [
        -g,
        x[0].clone(),
        x[1].clone(),
        x[2].clone(),
        x[4].clone(),
        x[5].clone(),
    ]
}

/// The time-reversed walker in the coordinates of [`backward_x_of_z`]: `dz/ds = −(dz/dt)`.
fn backward_dynamics() -> Explicit {
    Explicit::new(|p, z| {
        let x = backward_x_of_z(z);
        let f = model::vector_field(p, &x);
        let two = Rec::from_exact(2.0);
        let quarter = Rec::from_exact(0.25);
        // d(−g)/ds = +dg/dt.
        let dg = f[2] + two * (f[0] + f[1]) + quarter * f[3];
        [dg, -f[0], -f[1], -f[2], -f[4], -f[5]]
    })
}

/// Certify `c0` (and `k`) for every direction (see the module documentation).
///
/// # Errors
/// A failed enclosure.
pub fn certify_sqrt_law(
    params: &Params<I>,
    settings: &EncloseSettings,
    root_box: [I; 2],
    touchdown: &CertifiedTouchdown,
) -> Result<(Vec<CertifiedSqrt>, [I; 2]), EncloseError> {
    let x0 = model::symmetric_initial_state(root_box[0], root_box[1]);
    let mut e_aw = [[0.0; 2]; 6];
    e_aw[0][0] = 1.0;
    e_aw[1][0] = -1.0;
    e_aw[5][1] = 1.0;
    let mut e_rates = [[0.0; 2]; 6];
    e_rates[3][0] = 1.0;
    e_rates[4][0] = 1.0;
    e_rates[3][1] = 1.0;
    let enc = FlowEncloser::new(params, settings.clone());
    let (aw, rates) = std::thread::scope(|s| {
        let r = s.spawn(|| enc.enclose_section(&x0, &e_rates, true, |_| {}));
        let aw = enc.enclose_section(&x0, &e_aw, true, |_| {});
        (aw, r.join().expect("the enclosure thread does not panic"))
    });
    let (aw, rates) = (aw?, rates?);
    let dh_aw = aw.dh.expect("C¹");
    let dh_rates = rates.dh.expect("C¹");
    // ∂F at the midstance: the backward run from the midstance box.
    let y0 = aw.state_at_section;
    let z0: IVec = backward_z_of_x(&y0);
    let mut e_back = [[0.0; 2]; 6];
    e_back[0][0] = -2.0; // e_θ2: z0 = −g changes by −2, z2 by 1
    e_back[2][0] = 1.0;
    e_back[0][1] = -1.0; // e_ψ: z0 changes by −1, z3 by 1
    e_back[3][1] = 1.0;
    let back = FlowEncloser::with_dynamics(backward_dynamics(), params, settings.clone())
        .enclose_section(&z0, &e_back, true, |_| {})?;
    let dhb = back.dh.expect("C¹");
    let (s1, _) = back.h[0].sin_cos();
    let (s2, _) = back.h[1].sin_cos();
    let l = params.leg_length;
    let df: [I; 2] = std::array::from_fn(|j| -(l * s1 * dhb[0][j]) + l * s2 * dhb[1][j]);
    let two = I::from_exact(2.0);
    let out = Direction::ALL
        .iter()
        .map(|&d| {
            let col = |m: &[[I; 2]; 2], j: usize| [m[0][j], m[1][j]];
            let dh = match d {
                Direction::HalfPhi => col(&dh_aw, 0),
                Direction::TorsoRate => col(&dh_aw, 1),
                Direction::LegRates => col(&dh_rates, 0),
                Direction::StanceRate => col(&dh_rates, 1),
            };
            let c0 = two * (df[0] * dh[0] + df[1] * dh[1]);
            let k =
                touchdown.acceleration_norm * (c0.abs() / touchdown.quadratic_coefficient).sqrt();
            let crossing_side = if c0.is_certainly_positive() {
                Some(1.0)
            } else if c0.is_certainly_negative() {
                Some(-1.0)
            } else {
                None
            };
            CertifiedSqrt {
                direction: d,
                dh,
                c0,
                k,
                crossing_side,
            }
        })
        .collect();
    Ok((out, df))
}

/// The offset `c` of the continuation run's section `θ1 + θ2 = −c` (exact: 2⁻³⁰).
const JUMP_OFFSET: f64 = 1.0 / 1_073_741_824.0;

/// Coordinates of the continuation run: `z = (θ1 + θ2 + c, θ2, ψ, θ̇1 + θ̇2, θ̇2, ψ̇)`.
fn jump_x_of_z<S: Scalar>(z: &[S]) -> State<S> {
    let c = S::from_exact(JUMP_OFFSET);
    [
        z[0].clone() - c - z[1].clone(),
        z[1].clone(),
        z[2].clone(),
        z[3].clone() - z[4].clone(),
        z[4].clone(),
        z[5].clone(),
    ]
}

fn jump_dynamics() -> Explicit {
    Explicit::new(|p, z| {
        let x = jump_x_of_z(z);
        let f = model::vector_field(p, &x);
        [z[3], z[4], z[5], f[3] + f[4], f[4], f[5]]
    })
}

/// The certified landing of the gait's orbit continued through the tangency.
#[derive(Clone, Debug)]
pub struct CertifiedJump {
    /// Time of the landing after the tangency, `s_J`.
    pub landing_delay: I,
    pub landing_state: IVec,
    pub foot_ahead: I,
    pub impact_velocity: [I; 2],
    pub impact_speed: I,
    /// The speed into the ground at the landing, `−v_y` (most of the impact speed is tangential).
    pub normal_approach_speed: I,
    /// The ground's impulse on the landing foot; `P_y < 0` means the landing itself needs an
    /// adhesive (pulling) impulse.
    pub impulse: [I; 2],
    pub energy_lost: I,
    pub post_state: IVec,
    /// `max_i mig(x⁺_i − x*_i)` over the root box: a lower bound of `‖x⁺ − x*‖∞`.
    pub deviation_lower: f64,
    /// The index of the state component that gives the bound.
    pub deviation_component: usize,
}

/// Enclose the gait's continuation through the tangential touchdown to the next landing of the
/// swing foot (in front), and the collision there (see the module documentation).
///
/// # Errors
/// A failed enclosure or a failed check, as a message.
pub fn certify_jump(
    params: &Params<I>,
    settings: &EncloseSettings,
    root_box: [I; 2],
    min_foot_ahead: f64,
    hip_min: f64,
) -> Result<CertifiedJump, String> {
    let c = I::from_exact(JUMP_OFFSET);
    // R x0 = (−a, a, 0, 0, 0, w): θ1 + θ2 = 0 and θ̇1 + θ̇2 = 0 exactly.
    let z0: IVec = [c, root_box[0], I::zero(), I::zero(), I::zero(), root_box[1]];
    let enc = FlowEncloser::with_dynamics(jump_dynamics(), params, settings.clone());
    let e = enc
        .enclose_section(&z0, &[[0.0; 2]; 6], false, |_| {})
        .map_err(|e| format!("the continuation through the tangency: {e}"))?;
    let n = e.steps.len();
    let l = params.leg_length;
    let ahead_min = l * I::of_shortest_decimal(min_foot_ahead);
    let two_pi = I::pi() * I::from_exact(2.0);
    for (k, s) in e.steps.iter().enumerate() {
        let x = jump_x_of_z(&s.apriori);
        // sign h = sign(θ1 + θ2) needs θ2 − θ1 ∈ (0, 2π).
        let spread = x[1] - x[0];
        if !(spread.is_certainly_positive() && (two_pi - spread).is_certainly_positive()) {
            return Err(format!(
                "step {k}: the legs' spread {spread} is not in (0, 2π)"
            ));
        }
        let (hip, top) = hybrid::fall_heights(params, &x);
        if !((hip - l * I::of_shortest_decimal(hip_min)).is_certainly_positive()
            && top.is_certainly_positive())
        {
            return Err(format!(
                "step {k}: a fall is not excluded (hip {hip}, torso top {top})"
            ));
        }
        if k == 0 {
            sigma_positive_first_step(params, &z0, s.h, &s.apriori, settings.order)?;
        } else if k + 1 < n && !(s.apriori[0] - c).is_certainly_positive() {
            return Err(format!(
                "step {k}: θ1 + θ2 ∈ {} is not certainly positive",
                s.apriori[0] - c
            ));
        }
    }
    // The landing σ = 0 precedes the hit σ = −c by Δ ∈ c / [−σ̇] over the last step.
    let rate = -e.transversal_rate;
    let delta = c / rate;
    let last = jump_x_of_z(&e.steps[n - 1].apriori);
    let f = model::vector_field(params, &last);
    let hit = jump_x_of_z(&e.state_at_section);
    let landing_state: IVec = std::array::from_fn(|i| hit[i] - delta * f[i]);
    let landing_time = e.crossing_time - delta;
    let foot_ahead = hybrid::foot_ahead(params, &landing_state);
    if !(foot_ahead - ahead_min).is_certainly_positive() {
        return Err(format!(
            "the landing foot is {foot_ahead} in front, not certainly more than {min_foot_ahead}"
        ));
    }
    let imp = hybrid::collision(params, &landing_state);
    let x0 = model::symmetric_initial_state(root_box[0], root_box[1]);
    let (mut best, mut comp) = (0.0, 0);
    for (i, (post, start)) in imp.post.iter().zip(&x0).enumerate() {
        let m = (*post - *start).mig();
        if m > best {
            best = m;
            comp = i;
        }
    }
    let v = imp.impact_velocity;
    Ok(CertifiedJump {
        landing_delay: landing_time,
        landing_state,
        foot_ahead,
        impact_speed: (v[0].sqr() + v[1].sqr()).sqrt(),
        normal_approach_speed: -v[1],
        impulse: imp.impulse,
        impact_velocity: v,
        energy_lost: imp.energy_lost,
        post_state: imp.post,
        deviation_lower: best,
        deviation_component: comp,
    })
}

/// `σ = θ1 + θ2 > 0` on `(0, h]` of the continuation's first step, from its Taylor polynomial:
/// `σ(s) = s² (σ_2 + σ_3 s + … + σ_p s^{p−2} + R s^{p−1})` with `σ_0 = σ_1 = 0` exactly (the
/// start is `R x0`), the coefficients enclosed over the start box and the Lagrange remainder
/// coefficient `R = σ_[p+1](Y)` over the step's a-priori box `Y`; the bracket is evaluated in
/// interval arithmetic on 64 pieces of `[0, h]`.
fn sigma_positive_first_step(
    params: &Params<I>,
    z0: &IVec,
    h: f64,
    y: &IVec,
    p: usize,
) -> Result<(), String> {
    use crate::flow::dynamics::Dynamics;
    let dynamics = jump_dynamics();
    let s = dynamics.series(params, z0, p);
    let c = I::from_exact(JUMP_OFFSET);
    let s0 = s.coef[0][0] - c;
    let s1 = s.coef[1][0];
    if !(s0.inf() == 0.0 && s0.sup() == 0.0 && s1.inf() == 0.0 && s1.sup() == 0.0) {
        return Err(format!("σ(0) = {s0}, σ'(0) = {s1} are not exactly zero"));
    }
    let r = dynamics.series(params, y, p).coef[p + 1][0];
    let pieces = 64;
    for i in 0..pieces {
        let lo = h * i as f64 / pieces as f64;
        let hi = h * (i + 1) as f64 / pieces as f64;
        let t = I::new(lo, hi).ok_or("bad step")?;
        let mut q = r;
        for k in (2..=p).rev() {
            q = q * t + s.coef[k][0];
        }
        if !q.is_certainly_positive() {
            return Err(format!(
                "σ(s)/s² ∈ {q} on s ∈ {t} of the first step is not certainly positive"
            ));
        }
    }
    Ok(())
}

/// Everything certified.
#[derive(Clone, Debug)]
pub struct CertifiedPart {
    pub touchdown: CertifiedTouchdown,
    pub sqrt_law: Result<Vec<CertifiedSqrt>, String>,
    /// `(∂_{θ2} F, ∂_ψ F)` of the backward run.
    pub df: Option<[I; 2]>,
    pub jump: Result<CertifiedJump, String>,
}

/// Run the certified part from a certification (the root box must be unique).
pub fn certified_part(
    pf: &ParamFile,
    cert: &Certification,
    hs: &HybridSettings,
) -> Result<CertifiedPart, String> {
    let half = HalfStep::of_certification(cert)
        .ok_or_else(|| "no box with a unique root: nothing to build on".to_string())?;
    Ok(certified_part_of(
        &pf.params_interval(),
        pf.certify.order,
        &half,
        hs,
    ))
}

/// Run the certified part over a proved half step, with the engine's validated integrator at
/// Taylor order `order` for the runs it adds (the sensitivities and the continuation through
/// the tangency).
pub fn certified_part_of(
    params: &Params<I>,
    order: usize,
    half: &HalfStep,
    hs: &HybridSettings,
) -> CertifiedPart {
    // The flow's Jacobian to the full Taylor order: the derivatives here are the results, not
    // only a preconditioner, and a lower order widens `c0` several-fold.
    let base = crate::prove::certify::settings_for_order(order);
    let settings = EncloseSettings {
        jacobian_order: base.order,
        ..base
    };
    let touchdown = certify_touchdown(params, half, hs.min_foot_ahead);
    let x = touchdown.root_box;
    let (sqrt, jump) = std::thread::scope(|s| {
        let j = s.spawn(|| certify_jump(params, &settings, x, hs.min_foot_ahead, hs.hip_min));
        let q = certify_sqrt_law(params, &settings, x, &touchdown);
        (q, j.join().expect("the enclosure thread does not panic"))
    });
    let (sqrt_law, df) = match sqrt {
        Ok((v, df)) => (Ok(v), Some(df)),
        Err(e) => (Err(e.to_string()), None),
    };
    CertifiedPart {
        touchdown,
        sqrt_law,
        df,
        jump,
    }
}

impl CertifiedPart {
    /// Whether instability is certified: tangency, every `c0` excluding zero, and the jump with
    /// a positive deviation bound.
    pub fn instability_certified(&self) -> bool {
        self.touchdown.tangential
            && self
                .sqrt_law
                .as_ref()
                .is_ok_and(|v| v.iter().all(|c| c.crossing_side.is_some()))
            && self.jump.as_ref().is_ok_and(|j| j.deviation_lower > 0.0)
    }
}

/// A labelled statement of the report.
#[derive(Clone, Debug, Serialize)]
pub struct Statement {
    /// `"certified"` or `"numerical"`.
    pub label: &'static str,
    pub claim: String,
}

/// An enclosure printed with 10 significant digits, rounded outward.
fn iv(x: I) -> String {
    let (lo, hi) = x.outward_decimals(10);
    format!("[{lo}, {hi}]")
}

/// The labelled statements of a study.
pub fn statements(
    g: &Gait,
    fo: &FirstOrder,
    laws: &[SqrtLaw],
    jumps: &[Jump],
    ev: &Evidence,
    cp: Option<&Result<CertifiedPart, String>>,
) -> Vec<Statement> {
    let mut out = Vec::new();
    let num = |claim: String| Statement {
        label: "numerical",
        claim,
    };
    let cert = |claim: String| Statement {
        label: "certified",
        claim,
    };
    match cp {
        Some(Ok(c)) => {
            let t = &c.touchdown;
            if t.tangential {
                out.push(cert(format!(
                    "touchdown on the certified gait is tangential and the first one: at 2t* ∈ {} the swing foot is {} in front with velocity exactly 0 and vertical acceleration {} > 0; no earlier crossing with the foot 0.6 in front",
                    iv(t.touchdown_time), iv(t.foot_ahead), iv(t.vertical_acceleration)
                )));
            } else {
                out.push(cert(format!(
                    "tangency NOT proved ({})",
                    t.first_touchdown.clone().err().unwrap_or_default()
                )));
            }
            out.push(cert(format!(
                "h(2t* + s) = A s² + O(s³) with A ∈ {}; foot acceleration α ∈ ({}, {}), |α| ∈ {}",
                iv(t.quadratic_coefficient),
                iv(t.acceleration[0]),
                iv(t.acceleration[1]),
                iv(t.acceleration_norm)
            )));
            match &c.sqrt_law {
                Ok(v) => {
                    for s in v {
                        out.push(cert(format!(
                            "{}: c0 ∈ {} (crossing for {}), so the impact speed is k √|δ| (1 + o(1)) with exponent 1/2 and k ∈ {}",
                            s.direction.name(),
                            iv(s.c0),
                            match s.crossing_side {
                                Some(x) if x > 0.0 => "δ > 0",
                                Some(_) => "δ < 0",
                                None => "an undetermined side",
                            },
                            iv(s.k)
                        )));
                    }
                }
                Err(e) => out.push(cert(format!("c0 NOT enclosed: {e}"))),
            }
            match &c.jump {
                Ok(j) => out.push(cert(format!(
                    "on the other side the foot misses the tangency: the continued orbit lands at 2t* + s_J, s_J ∈ {}, with impact speed ∈ {} (normal approach speed only {}, the rest tangential) and ground impulse P = ({}, {}){}, energy lost ∈ {}, and the post-collision state is at distance ≥ {:.4e} from x*: the step-to-step map jumps at the gait",
                    iv(j.landing_delay), iv(j.impact_speed), iv(j.normal_approach_speed),
                    iv(j.impulse[0]), iv(j.impulse[1]),
                    if j.impulse[1].is_certainly_negative() {
                        ": P_y < 0, so the landing itself needs an adhesive impulse at the new foot"
                    } else {
                        ""
                    },
                    iv(j.energy_lost), j.deviation_lower
                ))),
                Err(e) => out.push(cert(format!("the jump is NOT proved: {e}"))),
            }
            if c.instability_certified() {
                let d = c.jump.as_ref().map(|j| j.deviation_lower).unwrap_or(0.0);
                out.push(cert(format!(
                    "the gait is not Lyapunov stable: in each of the four directions, perturbations of arbitrarily small size on the missing side leave every ball of radius below {d:.3e} around x* after one step (continuity argument over certified strict inequalities). This assumes, as the model does, that the floor does not act on the swing foot except at a heelstrike with the foot 0.6 or more in front: in the leg_rates and stance_rate directions on the missing side the trailing foot starts by moving into the floor"
                )));
            }
        }
        Some(Err(e)) => out.push(cert(format!("nothing certified: {e}"))),
        None => {}
    }
    out.push(num(format!(
        "at touchdown h ≈ {:.4} s² {:+.3} s³ (the quadratic term dominates for |s| < {:.4}); |α| = {:.4}",
        fo.quadratic, fo.cubic, fo.cubic_return_estimate.abs(), fo.acceleration_norm
    )));
    for l in laws {
        out.push(num(format!(
            "{}: c0 = {:.4}; on the crossing side δ {} 0 the impact speed is k √|δ| with k = {:.4} (theory |α|√(|c0|/A) = {:.4}); free fit exponent {:.4}; energy lost ∝ |δ|^{:.3}; over {:.1} decades of δ ({} runs)",
            l.direction.name(),
            l.c0,
            if l.crossing_side > 0.0 { ">" } else { "<" },
            l.k, l.k_predicted, l.exponent, l.energy_exponent, l.decades, l.points
        )));
    }
    for j in jumps {
        out.push(num(format!(
            "{} δ = {:.0e}: the foot clears the tangency and lands {:.5} later at speed {:.4}, losing {:.3e}; deviation {:.3e}",
            j.direction.name(), j.delta, j.landing_delay, j.impact_speed, j.energy_lost, j.deviation
        )));
    }
    out.push(num(format!(
        "{} of {} perturbed runs fell, after {}–{} collisions; the deviation grew at the first collision in {} runs (smallest growth factor {:.3e}); energy drift within single stance ≤ {:.1e}",
        ev.fell, ev.runs, ev.collisions_before_fall[0], ev.collisions_before_fall[1], ev.grew, ev.min_growth, ev.energy_drift_max
    )));
    out.push(num(format!(
        "the gait's energy is {:.6}; in {} of {} runs the stance normal force became negative during a step (reported, not the end of the walk): the walker needs the stance foot pinned, as the paper assumes",
        g.energy, ev.stance_unloads, ev.runs
    )));
    out
}

// ---------------------------------------------------------------------------------------------
// The whole study
// ---------------------------------------------------------------------------------------------

/// Settings of [`study`].
#[derive(Clone, Debug)]
pub struct StudySettings {
    /// Perturbation sizes `|δ|` (both signs are run).
    pub sizes: Vec<f64>,
    /// Steps per walk.
    pub steps: usize,
    /// The square-root law is fitted over `|δ| ≤ fit_max` (the quadratic regime).
    pub fit_max: f64,
    pub hybrid: HybridSettings,
    /// Run the certified part (certification plus three validated runs, a few seconds).
    pub certify: bool,
}

impl Default for StudySettings {
    fn default() -> Self {
        StudySettings {
            sizes: default_sizes(),
            steps: 10,
            fit_max: 1e-7,
            hybrid: HybridSettings::default(),
            certify: true,
        }
    }
}

/// A stability study: the numerical evidence and, optionally, the certified part.
#[derive(Clone, Debug)]
pub struct Study {
    pub gait: Gait,
    pub first_order: FirstOrder,
    pub monodromy: Monodromy,
    pub runs: Vec<Run>,
    pub laws: Vec<SqrtLaw>,
    pub jumps: Vec<Jump>,
    pub evidence: Evidence,
    pub numerical_verdict: Verdict,
    pub certified: Option<Result<CertifiedPart, String>>,
}

/// Run a study.
///
/// # Errors
/// When the f64 search finds no gait.
pub fn study(pf: &ParamFile, s: &StudySettings) -> Result<Study, SearchError> {
    let ws = WalkerSeries::new();
    let gait = Gait::find(pf, &ws)?;
    let first_order = first_order(&ws, &gait);
    let monodromy = monodromy(&ws, &gait);
    let runs = sweep(&ws, &gait, &Direction::ALL, &s.sizes, s.steps, &s.hybrid);
    let (laws, jumps) = fit(&runs, &gait, &first_order, s.fit_max);
    let evidence = evidence(&runs);
    let numerical_verdict = numerical_verdict(&evidence, &runs);
    let certified = s.certify.then(|| {
        let settings = crate::prove::certify::settings_from(pf);
        crate::prove::certify::certify(pf, &settings, &Default::default(), &mut |_, _| {})
            .map_err(|e| format!("certification failed: {e}"))
            .and_then(|c| certified_part(pf, &c, &s.hybrid))
    });
    Ok(Study {
        gait,
        first_order,
        monodromy,
        runs,
        laws,
        jumps,
        evidence,
        numerical_verdict,
        certified,
    })
}

impl Study {
    /// The verdict and its basis: `"certified"` when instability is certified, else the
    /// numerical verdict.
    pub fn verdict(&self) -> (Verdict, &'static str) {
        match &self.certified {
            Some(Ok(c)) if c.instability_certified() => (Verdict::Unstable, "certified"),
            _ => (self.numerical_verdict, "numerical"),
        }
    }

    /// `"certified"`, `"numerical"` (the f64 gait's foot velocity at `2t*` below 1e-9 and a
    /// positive acceleration) or `"no"`.
    pub fn touchdown_tangential(&self) -> &'static str {
        if let Some(Ok(c)) = &self.certified {
            if c.touchdown.tangential {
                return "certified";
            }
        }
        let v = self.first_order.foot_velocity;
        if v[0].hypot(v[1]) < 1e-9 && self.first_order.quadratic > 0.0 {
            "numerical"
        } else {
            "no"
        }
    }

    /// The labelled statements.
    pub fn statements(&self) -> Vec<Statement> {
        statements(
            &self.gait,
            &self.first_order,
            &self.laws,
            &self.jumps,
            &self.evidence,
            self.certified.as_ref(),
        )
    }

    /// The certified `c0` and `k` of a direction, if any.
    pub fn certified_sqrt(&self, d: Direction) -> Option<&CertifiedSqrt> {
        match &self.certified {
            Some(Ok(CertifiedPart {
                sqrt_law: Ok(v), ..
            })) => v.iter().find(|c| c.direction == d),
            _ => None,
        }
    }

    /// One JSON object with the verdict and its evidence.
    pub fn to_json(&self) -> serde_json::Value {
        use serde_json::json;
        let ij = |x: I| json!([x.inf(), x.sup()]);
        let (verdict, basis) = self.verdict();
        let sqrt_law: Vec<serde_json::Value> = self
            .laws
            .iter()
            .map(|l| {
                let c = self.certified_sqrt(l.direction).map(|c| {
                    json!({"label": "certified", "c0": ij(c.c0), "k": ij(c.k), "exponent": 0.5,
                           "crossing_side": c.crossing_side, "dh": [ij(c.dh[0]), ij(c.dh[1])]})
                });
                json!({
                    "direction": l.direction.name(),
                    "label": "numerical",
                    "k": l.k,
                    "exponent": l.exponent,
                    "crossing_side": l.crossing_side,
                    "c0": l.c0,
                    "k_predicted": l.k_predicted,
                    "energy_exponent": l.energy_exponent,
                    "energy_coefficient": l.energy_coefficient,
                    "delta_range": l.delta_range,
                    "decades": l.decades,
                    "points": l.points,
                    "certified": c,
                })
            })
            .collect();
        let certified = match &self.certified {
            None => json!({"available": false, "reason": "not requested"}),
            Some(Err(e)) => json!({"available": false, "reason": e}),
            Some(Ok(c)) => {
                let t = &c.touchdown;
                let sq = match &c.sqrt_law {
                    Ok(v) => json!(v
                        .iter()
                        .map(|s| json!({"direction": s.direction.name(), "c0": ij(s.c0),
                                        "k": ij(s.k), "exponent": 0.5,
                                        "crossing_side": s.crossing_side,
                                        "dh": [ij(s.dh[0]), ij(s.dh[1])]}))
                        .collect::<Vec<_>>()),
                    Err(e) => json!({"error": e}),
                };
                let jump = match &c.jump {
                    Ok(j) => json!({
                        "landing_delay": ij(j.landing_delay),
                        "impact_speed": ij(j.impact_speed),
                        "impact_velocity": [ij(j.impact_velocity[0]), ij(j.impact_velocity[1])],
                        "normal_approach_speed": ij(j.normal_approach_speed),
                        "impulse": [ij(j.impulse[0]), ij(j.impulse[1])],
                        "energy_lost": ij(j.energy_lost),
                        "foot_ahead": ij(j.foot_ahead),
                        "post_state": j.post_state.iter().map(|x| ij(*x)).collect::<Vec<_>>(),
                        "deviation_lower_bound": j.deviation_lower,
                        "deviation_component": j.deviation_component,
                    }),
                    Err(e) => json!({"error": e}),
                };
                json!({
                    "available": true,
                    "root_box": [ij(t.root_box[0]), ij(t.root_box[1])],
                    "touchdown_time": ij(t.touchdown_time),
                    "foot_height": ij(t.foot_height),
                    "foot_velocity": [ij(t.foot_velocity[0]), ij(t.foot_velocity[1])],
                    "foot_ahead": ij(t.foot_ahead),
                    "vertical_acceleration": ij(t.vertical_acceleration),
                    "quadratic_coefficient": ij(t.quadratic_coefficient),
                    "acceleration": [ij(t.acceleration[0]), ij(t.acceleration[1])],
                    "acceleration_norm": ij(t.acceleration_norm),
                    "first_touchdown": match &t.first_touchdown {
                        Ok(()) => json!("proved"),
                        Err(e) => json!(e),
                    },
                    "tangential": t.tangential,
                    "sqrt_law": sq,
                    "backward_derivatives": c.df.map(|d| json!([ij(d[0]), ij(d[1])])),
                    "jump": jump,
                    "instability": c.instability_certified(),
                })
            }
        };
        let g = &self.gait;
        json!({
            "verdict": verdict.name(),
            "verdict_basis": basis,
            "touchdown_tangential": self.touchdown_tangential(),
            "sqrt_law": sqrt_law,
            "jump": self.jumps,
            "certified": certified,
            "numerical": {
                "label": "numerical",
                "gait": {"half_phi": g.aw[0], "torso_rate": g.aw[1],
                         "half_period": g.half_period, "energy": g.energy},
                "first_order": self.first_order,
                "monodromy": self.monodromy,
                "evidence": self.evidence,
                "verdict": self.numerical_verdict.name(),
                "runs": self.runs.iter().map(|r| json!({
                    "direction": r.direction.name(),
                    "delta": r.delta,
                    "collisions": r.walk.steps.len(),
                    "end": r.walk.end,
                    "first_impact_speed": r.walk.steps.first().map(|s| s.impact_speed),
                    "first_deviation": r.walk.steps.first().map(|s| s.deviation),
                })).collect::<Vec<_>>(),
            },
            "statements": self.statements(),
        })
    }
}
