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

mod jump;
mod sqrt_law;
mod touchdown;

pub use jump::{certify_jump, CertifiedJump};
pub use sqrt_law::{certify_sqrt_law, CertifiedSqrt};
pub use touchdown::{certify_touchdown, unique_box, CertifiedTouchdown, HalfStep};

// ---------------------------------------------------------------------------------------------
// The certified part
// ---------------------------------------------------------------------------------------------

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
