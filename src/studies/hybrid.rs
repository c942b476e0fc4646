//! The hybrid step: single stance, touchdown, the plastic foot collision, and the relabelling of
//! the legs; and what ends a walk.
//!
//! The kinematics, the collision map and the relabelling are written once over [`Scalar`], like
//! the model, so that they run on doubles, on intervals (for enclosures of a collision) and on
//! duals. The event search that drives a simulation ([`single_stance`], [`walk`]) is in f64: it
//! is approximate and never part of a proof.
//!
//! # The collision
//!
//! The swing foot strikes the ground and sticks (a perfectly plastic impact, no slip, no
//! rebound); the old stance foot leaves the ground without an impulse of its own. This is the
//! classical impact model of bipedal walking: Hurmuzlu & Marghitu, *Int. J. Robotics Research*
//! 13 (1994) 82–92, for planar multi-link walkers, and Garcia, Chatterjee, Ruina & Coleman,
//! "The simplest walking model", *J. Biomech. Eng.* 120 (1998) 281–288 (their eqs. for the
//! heel strike), for the two-link case. During the impact the configuration is fixed, forces are
//! impulsive only at the new contact and in the hip joint, and the springs and gravity give no
//! impulse. Hence three angular-momentum balances, each with no impulsive moment:
//!
//! 1. the whole mechanism about the new contact point (the only external impulse acts there);
//! 2. the old stance leg (the new swing leg) about the hip (the hip impulse passes through the
//!    hip, and its free foot carries none);
//! 3. the torso about the hip.
//!
//! Before the impact the velocities are those of the mechanism pinned at the old stance foot,
//! after it those of the mechanism pinned at the new one. Each balance is linear in the rates, so
//! the map is `Q⁺(q) u⁺ = Q⁻(q) u⁻`, solved by Cramer's rule. The rule is equivalent to the
//! impulse–momentum balance `M_e Δq̇_e = Jᵀ P` of the unconstrained (floating) mechanism with the
//! new foot at rest afterwards, `J q̇_e⁺ = 0`; `tests/hybrid.rs` checks the two against each
//! other with the floating mass matrix and the constraint Jacobian built independently. The
//! kinetic energy lost is `½ Δq̇_eᵀ M_e Δq̇_e` (Carnot's theorem for a plastic impact).
//!
//! # Touchdown detection
//!
//! The swing-foot height `h = l (cos θ1 − cos θ2) = 2 l sin((θ1+θ2)/2) sin((θ2−θ1)/2)` crosses
//! zero twice near midstance (scuffing, ignored as in the paper) and touches zero *tangentially*
//! at the end of the gait's step. A perturbed step may therefore cross zero twice within a tiny
//! time (a near-tangential double crossing) or miss it altogether. The detector works on the
//! Taylor polynomial of `h` over each integration step: it samples `h` and `ḣ`, locates every
//! interior minimum of `h` first (a sign change of `ḣ`), and declares a downward crossing when a
//! sample pair changes sign or when a located minimum is non-positive; the crossing is then
//! bracketed and bisected. A crossing counts as touchdown only with the swing foot at least
//! [`HybridSettings::min_foot_ahead`] in front of the stance foot; earlier ones are scuffing.
//!
//! # What ends a walk
//!
//! A fall (the hip below [`HybridSettings::hip_min`], or the torso's top below the ground), a
//! swing foot that never lands within [`HybridSettings::step_time_max`], or a non-finite state.
//! A stance foot that would unload (the ground's normal force negative) is reported and does not
//! end the walk: the model, like the paper, pins the stance foot.

use crate::arith::scalar::Scalar;
use crate::flow::taylor::{Jet, WalkerSeries};
use crate::models::gomes_ruina::{self as model, Params, State};
use crate::studies::search::{jorba_zou_step, TaylorControl};

/// A plane vector.
pub type V2<S> = [S; 2];

fn cross<S: Scalar>(a: &V2<S>, b: &V2<S>) -> S {
    a[0].clone() * b[1].clone() - a[1].clone() * b[0].clone()
}

fn add<S: Scalar>(a: &V2<S>, b: &V2<S>) -> V2<S> {
    [a[0].clone() + b[0].clone(), a[1].clone() + b[1].clone()]
}

fn sub<S: Scalar>(a: &V2<S>, b: &V2<S>) -> V2<S> {
    [a[0].clone() - b[0].clone(), a[1].clone() - b[1].clone()]
}

fn scale<S: Scalar>(s: &S, a: &V2<S>) -> V2<S> {
    [s.clone() * a[0].clone(), s.clone() * a[1].clone()]
}

/// Which foot is at rest on the ground.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pinned {
    /// The stance foot (leg 1): single stance, and the instant before a collision.
    Stance,
    /// The swing foot (leg 2): the instant after a collision, before relabelling.
    Swing,
}

/// Positions (relative to the hip) and absolute velocities of the mechanism's points, for the
/// state `x = (θ1, θ2, ψ, θ̇1, θ̇2, ψ̇)` with the given foot at rest.
#[derive(Clone, Debug)]
pub struct Kinematics<S> {
    pub hip_velocity: V2<S>,
    /// Centres of mass relative to the hip: stance leg, swing leg, torso.
    pub com: [V2<S>; 3],
    pub com_velocity: [V2<S>; 3],
    /// Feet relative to the hip: stance foot, swing foot.
    pub foot: [V2<S>; 2],
    pub foot_velocity: [V2<S>; 2],
    /// Link rates `(θ̇1, θ̇2, θ̇3)` (`θ̇3 = ψ̇`).
    pub rates: [S; 3],
}

/// The [`Kinematics`] of state `x` with foot `pinned` at rest.
pub fn kinematics<S: Scalar>(p: &Params<S>, x: &[S], pinned: Pinned) -> Kinematics<S> {
    let (s1, c1) = x[0].sin_cos();
    let (s2, c2) = x[1].sin_cos();
    let (sp, cp) = x[2].sin_cos();
    let l = p.leg_length.clone();
    let (u1, u2, u3) = (x[3].clone(), x[4].clone(), x[5].clone());
    // e(θ) = (sin θ, −cos θ), e'(θ) = (cos θ, sin θ); the torso points along e(θ3) = (−sin ψ, cos ψ)
    // with e'(θ3) = (−cos ψ, −sin ψ).
    let e1 = [s1.clone(), -c1.clone()];
    let d1 = [c1, s1];
    let e2 = [s2.clone(), -c2.clone()];
    let d2 = [c2, s2];
    let et = [-sp.clone(), cp.clone()];
    let dt = [-cp, -sp];
    let hip_velocity = match pinned {
        Pinned::Stance => scale(&-(l.clone() * u1.clone()), &d1),
        Pinned::Swing => scale(&-(l.clone() * u2.clone()), &d2),
    };
    let pl = p.leg_com.clone();
    let pt = p.torso_com.clone();
    let com = [scale(&pl, &e1), scale(&pl, &e2), scale(&pt, &et)];
    let com_velocity = [
        add(&hip_velocity, &scale(&(pl.clone() * u1.clone()), &d1)),
        add(&hip_velocity, &scale(&(pl * u2.clone()), &d2)),
        add(&hip_velocity, &scale(&(pt * u3.clone()), &dt)),
    ];
    let foot = [scale(&l, &e1), scale(&l, &e2)];
    let foot_velocity = [
        add(&hip_velocity, &scale(&(l.clone() * u1.clone()), &d1)),
        add(&hip_velocity, &scale(&(l * u2.clone()), &d2)),
    ];
    Kinematics {
        hip_velocity,
        com,
        com_velocity,
        foot,
        foot_velocity,
        rates: [u1, u2, u3],
    }
}

fn masses<S: Scalar>(p: &Params<S>) -> ([S; 3], [S; 3]) {
    (
        [p.leg_mass.clone(), p.leg_mass.clone(), p.torso_mass.clone()],
        [
            p.leg_inertia.clone(),
            p.leg_inertia.clone(),
            p.torso_inertia.clone(),
        ],
    )
}

/// The three angular momenta the collision conserves, for state `x` with foot `pinned` at rest:
/// `[stance leg about the hip, torso about the hip, whole mechanism about the swing foot]`.
/// `L_P = Σ m (r − P) × v + I ω` with absolute velocities (the configuration is fixed during the
/// impact, so the balance about the instantaneous hip position is exact).
pub fn impact_momenta<S: Scalar>(p: &Params<S>, x: &[S], pinned: Pinned) -> [S; 3] {
    let k = kinematics(p, x, pinned);
    let (m, i) = masses(p);
    let about = |j: usize, point: &V2<S>| -> S {
        m[j].clone() * cross(&sub(&k.com[j], point), &k.com_velocity[j])
            + i[j].clone() * k.rates[j].clone()
    };
    let hip = [S::zero(), S::zero()];
    let total = about(0, &k.foot[1]) + about(1, &k.foot[1]) + about(2, &k.foot[1]);
    [about(0, &hip), about(2, &hip), total]
}

/// Kinetic energy `Σ ½ m |v|² + ½ I ω²` from the velocities of state `x` with foot `pinned`.
pub fn kinetic_energy<S: Scalar>(p: &Params<S>, x: &[S], pinned: Pinned) -> S {
    let k = kinematics(p, x, pinned);
    let (m, i) = masses(p);
    let mut t = S::zero();
    for j in 0..3 {
        let v = &k.com_velocity[j];
        t = t + m[j].clone() * (v[0].sqr() + v[1].sqr()) + i[j].clone() * k.rates[j].sqr();
    }
    t / S::from_exact(2.0)
}

/// Linear momentum `Σ m v` of the mechanism.
pub fn linear_momentum<S: Scalar>(p: &Params<S>, x: &[S], pinned: Pinned) -> V2<S> {
    let k = kinematics(p, x, pinned);
    let (m, _) = masses(p);
    let mut s = [S::zero(), S::zero()];
    for (mj, v) in m.iter().zip(&k.com_velocity) {
        s = add(&s, &scale(mj, v));
    }
    s
}

/// Solve the general 3×3 system `A x = r` (`a[row][col]`) by Cramer's rule, over [`Scalar`].
pub fn solve3<S: Scalar>(a: &[[S; 3]; 3], r: &[S; 3]) -> [S; 3] {
    let det3 = |m: &[[S; 3]; 3]| -> S {
        m[0][0].clone() * (m[1][1].clone() * m[2][2].clone() - m[1][2].clone() * m[2][1].clone())
            - m[0][1].clone()
                * (m[1][0].clone() * m[2][2].clone() - m[1][2].clone() * m[2][0].clone())
            + m[0][2].clone()
                * (m[1][0].clone() * m[2][1].clone() - m[1][1].clone() * m[2][0].clone())
    };
    let d = det3(a);
    std::array::from_fn(|j| {
        let mut m = a.clone();
        for (row, ri) in m.iter_mut().zip(r) {
            row[j] = ri.clone();
        }
        det3(&m) / d.clone()
    })
}

/// Exchange the legs' roles: `(θ1, θ2, ψ, θ̇1, θ̇2, ψ̇) ↦ (θ2, θ1, ψ, θ̇2, θ̇1, ψ̇)`.
pub fn relabel<S: Clone>(x: &State<S>) -> State<S> {
    [
        x[1].clone(),
        x[0].clone(),
        x[2].clone(),
        x[4].clone(),
        x[3].clone(),
        x[5].clone(),
    ]
}

/// The reflection in the vertical through the stance foot combined with time reversal:
/// `(q, q̇) ↦ (−q, q̇)`. The single-stance flow is reversible under it (see [`crate::prove::stability`]).
pub fn reflect<S: Scalar>(x: &State<S>) -> State<S> {
    [
        -x[0].clone(),
        -x[1].clone(),
        -x[2].clone(),
        x[3].clone(),
        x[4].clone(),
        x[5].clone(),
    ]
}

/// What a collision does.
#[derive(Clone, Debug)]
pub struct Impact<S> {
    /// The state after the collision, legs relabelled (the new stance foot at the origin).
    pub post: State<S>,
    /// Rates `(θ̇1, θ̇2, ψ̇)` before and after, in the *old* labels.
    pub rates_before: [S; 3],
    pub rates_after: [S; 3],
    /// The ground's impulse on the new stance foot (`P_y > 0`: a push).
    pub impulse: V2<S>,
    /// The striking foot's velocity just before the impact.
    pub impact_velocity: V2<S>,
    /// The old stance foot's velocity just after (it must not move into the ground: `v_y ≥ 0`).
    pub trailing_foot_velocity: V2<S>,
    pub kinetic_before: S,
    pub kinetic_after: S,
    /// `T⁻ − T⁺ ≥ 0`.
    pub energy_lost: S,
    /// The new stance foot relative to the old one.
    pub step: V2<S>,
}

/// The plastic collision of the swing foot at state `x` (stance foot pinned before), followed
/// by the relabelling of the legs. See the module documentation for the model.
///
/// The configuration is not checked: the caller provides a state with the swing foot on the
/// ground (a detected touchdown).
pub fn collision<S: Scalar>(p: &Params<S>, x: &State<S>) -> Impact<S> {
    let before = impact_momenta(p, x, Pinned::Stance);
    // Q⁺ column by column: the momenta are linear in the rates.
    let cols: [[S; 3]; 3] = std::array::from_fn(|j| {
        let mut e = x.clone();
        for k in 0..3 {
            e[3 + k] = if k == j { S::one() } else { S::zero() };
        }
        impact_momenta(p, &e, Pinned::Swing)
    });
    let q_plus: [[S; 3]; 3] = std::array::from_fn(|r| std::array::from_fn(|c| cols[c][r].clone()));
    let rates_after = solve3(&q_plus, &before);
    let mut after = x.clone();
    after[3..6].clone_from_slice(&rates_after);
    let k_before = kinematics(p, x, Pinned::Stance);
    let k_after = kinematics(p, &after, Pinned::Swing);
    let impulse = sub(
        &linear_momentum(p, &after, Pinned::Swing),
        &linear_momentum(p, x, Pinned::Stance),
    );
    let kinetic_before = kinetic_energy(p, x, Pinned::Stance);
    let kinetic_after = kinetic_energy(p, &after, Pinned::Swing);
    Impact {
        post: relabel(&after),
        rates_before: [x[3].clone(), x[4].clone(), x[5].clone()],
        rates_after,
        impulse,
        impact_velocity: k_before.foot_velocity[1].clone(),
        trailing_foot_velocity: k_after.foot_velocity[0].clone(),
        energy_lost: kinetic_before.clone() - kinetic_after.clone(),
        kinetic_before,
        kinetic_after,
        step: sub(&k_before.foot[1], &k_before.foot[0]),
    }
}

/// How far the swing foot is in front of the stance foot, `l (sin θ2 − sin θ1)`.
pub fn foot_ahead<S: Scalar>(p: &Params<S>, x: &[S]) -> S {
    model::swing_foot_position(p, x)[0].clone()
}

/// Height of the hip `l cos θ1` and of the torso's top `l cos θ1 + l_t cos ψ`.
pub fn fall_heights<S: Scalar>(p: &Params<S>, x: &[S]) -> (S, S) {
    let (_, c1) = x[0].sin_cos();
    let (_, cp) = x[2].sin_cos();
    let hip = p.leg_length.clone() * c1;
    (hip.clone(), hip + p.torso_length.clone() * cp)
}

/// Settings of the f64 hybrid simulation.
#[derive(Clone, Debug)]
pub struct HybridSettings {
    /// The Taylor integrator's control (its `t_max` is not used; see `step_time_max`).
    pub control: TaylorControl,
    /// A crossing of the ground counts as touchdown only with the swing foot at least this far
    /// in front of the stance foot (in leg lengths: multiplied by `l`).
    pub min_foot_ahead: f64,
    /// A fall: the hip below this height (in leg lengths).
    pub hip_min: f64,
    /// The swing foot never lands: no touchdown within this time of the step's start.
    pub step_time_max: f64,
    /// Samples of the foot height per integration step for the event search.
    pub samples_per_step: usize,
}

impl Default for HybridSettings {
    fn default() -> Self {
        HybridSettings {
            control: TaylorControl {
                tolerance: 1e-18,
                t_max: 20.0,
            },
            min_foot_ahead: 0.6,
            hip_min: 0.5,
            step_time_max: 10.0,
            samples_per_step: 32,
        }
    }
}

/// Why a walk fell.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FallReason {
    HipTooLow,
    TorsoOnGround,
}

/// How one single-stance phase ended.
#[derive(Clone, Debug)]
pub enum StanceEnd {
    /// The swing foot landed in front: time from the phase's start and the state just before.
    Touchdown {
        time: f64,
        state: State<f64>,
    },
    Fell {
        time: f64,
        state: State<f64>,
        reason: FallReason,
    },
    NeverLanded {
        time: f64,
        state: State<f64>,
    },
    NonFinite {
        time: f64,
    },
}

/// A single-stance phase and what was seen on the way.
#[derive(Clone, Debug)]
pub struct Stance {
    pub end: StanceEnd,
    /// Smallest stance normal force seen (at the integration steps' starts and the end).
    pub normal_force_min: f64,
    /// `max |E − E(0)|` over the integration steps' starts and the end.
    pub energy_drift: f64,
    /// Downward ground crossings ignored because the foot was not far enough in front.
    pub scuff_crossings: usize,
    /// Local minima of the foot height with the foot in front that stayed above the ground
    /// before touchdown (near misses), as `(time, height)`.
    pub near_misses: Vec<(f64, f64)>,
    /// Number of integration steps.
    pub steps: usize,
}

fn poly(c: &[f64], t: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &a| acc * t + a)
}

fn dpoly(c: &[f64]) -> Vec<f64> {
    (1..c.len()).map(|k| k as f64 * c[k]).collect()
}

/// Bisection for a sign change of `f` on `[a, b]` with `f(a) > 0 ≥ f(b)` (or the reverse sign
/// pattern given by `positive_at_a`): the point where the sign changes, to f64 resolution.
fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64, positive_at_a: bool) -> f64 {
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        if (f(m) > 0.0) == positive_at_a {
            a = m;
        } else {
            b = m;
        }
    }
    b
}

/// Integrate single stance from `x0` until touchdown, a fall, or `step_time_max`.
pub fn single_stance(
    ws: &WalkerSeries,
    p: &Params<f64>,
    x0: &State<f64>,
    s: &HybridSettings,
) -> Stance {
    let order = s.control.order();
    let l = p.leg_length;
    let e0 = model::energy(p, x0);
    let mut x = *x0;
    let mut t = 0.0;
    let mut fmin = f64::INFINITY;
    let mut drift: f64 = 0.0;
    let mut scuffs = 0;
    let mut near = Vec::new();
    let mut steps = 0;
    let n = s.samples_per_step.max(4);
    let jet = |c: Vec<f64>| Jet(c);
    loop {
        if x.iter().any(|v| !v.is_finite()) {
            return Stance {
                end: StanceEnd::NonFinite { time: t },
                normal_force_min: fmin,
                energy_drift: drift,
                scuff_crossings: scuffs,
                near_misses: near,
                steps,
            };
        }
        fmin = fmin.min(model::ground_reaction(p, &x)[1]);
        drift = drift.max((model::energy(p, &x) - e0).abs());
        let done = |end: StanceEnd, fmin: f64, drift: f64, scuffs, near, steps| Stance {
            end,
            normal_force_min: fmin,
            energy_drift: drift,
            scuff_crossings: scuffs,
            near_misses: near,
            steps,
        };
        if t > s.step_time_max {
            return done(
                StanceEnd::NeverLanded { time: t, state: x },
                fmin,
                drift,
                scuffs,
                near,
                steps,
            );
        }
        let series = ws.series(p, &x, order);
        let h = jorba_zou_step(&series, order, s.control.tolerance)
            .min(s.step_time_max + 1e-9 - t)
            .max(1e-12);
        steps += 1;
        // Polynomials over the step of the foot height, the hip and the torso top.
        let col = |i: usize| -> Vec<f64> { (0..=order).map(|k| series.coef[k][i]).collect() };
        let (_, cos1) = jet(col(0)).sin_cos();
        let (_, cos2) = jet(col(1)).sin_cos();
        let (_, cosp) = jet(col(2)).sin_cos();
        let hp: Vec<f64> = (0..=order).map(|k| l * (cos1.0[k] - cos2.0[k])).collect();
        let dh = dpoly(&hp);
        let hip: Vec<f64> = cos1.0.iter().map(|c| l * c).collect();
        let top: Vec<f64> = (0..=order)
            .map(|k| hip[k] + p.torso_length * cosp.0[k])
            .collect();
        let taus: Vec<f64> = (0..=n).map(|i| h * i as f64 / n as f64).collect();
        let hv: Vec<f64> = taus.iter().map(|&tau| poly(&hp, tau)).collect();
        let dv: Vec<f64> = taus.iter().map(|&tau| poly(&dh, tau)).collect();
        for i in 0..n {
            let (a, b) = (taus[i], taus[i + 1]);
            // Falls first: the hip or the torso too low at the sample.
            let (hy, ty) = (poly(&hip, b), poly(&top, b));
            if hy < s.hip_min * l || ty < 0.0 {
                let reason = if hy < s.hip_min * l {
                    FallReason::HipTooLow
                } else {
                    FallReason::TorsoOnGround
                };
                let state = series.eval(&b, order);
                return done(
                    StanceEnd::Fell {
                        time: t + b,
                        state,
                        reason,
                    },
                    fmin,
                    drift,
                    scuffs,
                    near,
                    steps,
                );
            }
            // A bracket [a, c] with h(a) > 0 ≥ h(c), if any.
            let mut bracket = None;
            if hv[i] > 0.0 && hv[i + 1] <= 0.0 {
                bracket = Some(b);
            } else if hv[i] > 0.0 && dv[i] < 0.0 && dv[i + 1] > 0.0 {
                // An interior minimum: locate it first, then test its sign.
                let tm = bisect(|tau| -poly(&dh, tau), a, b, true);
                let hm = poly(&hp, tm);
                if hm <= 0.0 {
                    bracket = Some(tm);
                } else {
                    let xm = series.eval(&tm, order);
                    if foot_ahead(p, &xm) >= s.min_foot_ahead * l {
                        near.push((t + tm, hm));
                    }
                }
            }
            if let Some(c) = bracket {
                let tc = bisect(|tau| poly(&hp, tau), a, c, true);
                let state = series.eval(&tc, order);
                if foot_ahead(p, &state) >= s.min_foot_ahead * l {
                    let drift = drift.max((model::energy(p, &state) - e0).abs());
                    let fmin = fmin.min(model::ground_reaction(p, &state)[1]);
                    return done(
                        StanceEnd::Touchdown {
                            time: t + tc,
                            state,
                        },
                        fmin,
                        drift,
                        scuffs,
                        near,
                        steps,
                    );
                }
                scuffs += 1;
            }
        }
        x = series.eval(&h, order);
        t += h;
    }
}

/// One step of a walk: from a post-collision state (or the initial state) to the next collision.
#[derive(Clone, Debug, serde::Serialize)]
pub struct StepOutcome {
    /// 1-based step number.
    pub step: usize,
    /// Duration of the single-stance phase.
    pub duration: f64,
    /// The state just before the collision.
    pub touchdown_state: State<f64>,
    /// How far in front of the stance foot the swing foot landed.
    pub foot_ahead: f64,
    pub impact_velocity: [f64; 2],
    pub impact_speed: f64,
    pub impulse: [f64; 2],
    /// Energy (`T + V`) just before and just after the collision.
    pub energy_before: f64,
    pub energy_after: f64,
    pub energy_lost: f64,
    /// `‖x⁺ − x*‖∞`: the post-collision state against the gait's initial state.
    pub deviation: f64,
    /// The post-collision state (legs relabelled).
    pub post_state: State<f64>,
    pub normal_force_min: f64,
    /// The stance normal force became negative during the step (reported; the foot is pinned).
    pub stance_unloads: bool,
    /// `max |E − E(0)|` within the single-stance phase (conservation check).
    pub energy_drift: f64,
    /// The old stance foot's vertical velocity just after the collision (`< 0`: it would be
    /// driven into the ground).
    pub trailing_foot_vy: f64,
    pub scuff_crossings: usize,
    /// Near misses with the foot in front before touchdown, `(time, height)`.
    pub near_misses: Vec<(f64, f64)>,
}

/// How a walk ended.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum WalkEnd {
    /// All requested steps were taken.
    Completed { steps: usize },
    /// A fall during step `step` (1-based) at `time` from its start.
    Fell {
        step: usize,
        time: f64,
        reason: FallReason,
    },
    /// The swing foot never landed during step `step`.
    NeverLanded { step: usize, time: f64 },
    /// The state became non-finite during step `step`.
    NonFinite { step: usize, time: f64 },
}

impl WalkEnd {
    /// Whether the walk ended other than by taking every step.
    pub fn is_fall(&self) -> bool {
        !matches!(self, WalkEnd::Completed { .. })
    }
    /// A short description.
    pub fn describe(&self) -> String {
        match self {
            WalkEnd::Completed { steps } => format!("walked all {steps} steps"),
            WalkEnd::Fell { step, time, reason } => format!(
                "fell during step {step} at t = {time:.4} ({})",
                match reason {
                    FallReason::HipTooLow => "hip too low",
                    FallReason::TorsoOnGround => "torso on the ground",
                }
            ),
            WalkEnd::NeverLanded { step, time } => {
                format!("the swing foot never landed in step {step} (t = {time:.3})")
            }
            WalkEnd::NonFinite { step, time } => {
                format!("non-finite state in step {step} at t = {time:.4}")
            }
        }
    }
}

/// A simulated walk.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Walk {
    /// `‖x0 − x*‖∞` of the initial state.
    pub initial_deviation: f64,
    pub initial_energy: f64,
    pub steps: Vec<StepOutcome>,
    pub end: WalkEnd,
}

/// `‖x − y‖∞`.
pub fn deviation(x: &State<f64>, y: &State<f64>) -> f64 {
    (0..6).map(|i| (x[i] - y[i]).abs()).fold(0.0, f64::max)
}

/// Simulate up to `n_steps` steps from `x0`, measuring each post-collision state against the
/// gait's initial state `gait`.
pub fn walk(
    ws: &WalkerSeries,
    p: &Params<f64>,
    x0: &State<f64>,
    gait: &State<f64>,
    n_steps: usize,
    s: &HybridSettings,
) -> Walk {
    let mut x = *x0;
    let mut steps = Vec::new();
    for k in 1..=n_steps {
        let st = single_stance(ws, p, &x, s);
        let (time, pre) = match st.end {
            StanceEnd::Touchdown { time, state } => (time, state),
            StanceEnd::Fell { time, reason, .. } => {
                return finish(
                    x0,
                    gait,
                    p,
                    steps,
                    WalkEnd::Fell {
                        step: k,
                        time,
                        reason,
                    },
                )
            }
            StanceEnd::NeverLanded { time, .. } => {
                return finish(x0, gait, p, steps, WalkEnd::NeverLanded { step: k, time })
            }
            StanceEnd::NonFinite { time } => {
                return finish(x0, gait, p, steps, WalkEnd::NonFinite { step: k, time })
            }
        };
        let imp = collision(p, &pre);
        let energy_before = model::energy(p, &pre);
        let energy_after = model::energy(p, &imp.post);
        steps.push(StepOutcome {
            step: k,
            duration: time,
            touchdown_state: pre,
            foot_ahead: foot_ahead(p, &pre),
            impact_velocity: imp.impact_velocity,
            impact_speed: imp.impact_velocity[0].hypot(imp.impact_velocity[1]),
            impulse: imp.impulse,
            energy_before,
            energy_after,
            energy_lost: imp.energy_lost,
            deviation: deviation(&imp.post, gait),
            post_state: imp.post,
            normal_force_min: st.normal_force_min,
            stance_unloads: st.normal_force_min < 0.0,
            energy_drift: st.energy_drift,
            trailing_foot_vy: imp.trailing_foot_velocity[1],
            scuff_crossings: st.scuff_crossings,
            near_misses: st.near_misses,
        });
        x = imp.post;
    }
    finish(x0, gait, p, steps, WalkEnd::Completed { steps: n_steps })
}

fn finish(
    x0: &State<f64>,
    gait: &State<f64>,
    p: &Params<f64>,
    steps: Vec<StepOutcome>,
    end: WalkEnd,
) -> Walk {
    Walk {
        initial_deviation: deviation(x0, gait),
        initial_energy: model::energy(p, x0),
        steps,
        end,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::models::gomes_ruina::tests::paper;

    #[test]
    fn solve3_solves() {
        let a = [[2.0, 1.0, -0.5], [0.3, 3.0, 1.0], [-1.0, 0.2, 4.0]];
        let r = [1.0, 2.0, -3.0];
        let x = solve3(&a, &r);
        for i in 0..3 {
            let s: f64 = (0..3).map(|j| a[i][j] * x[j]).sum();
            assert!((s - r[i]).abs() < 1e-14);
        }
    }

    #[test]
    fn kinetic_energy_matches_the_model() {
        let p = paper();
        let x = [0.4, -0.3, 0.2, -1.1, 0.7, 3.0];
        let t = kinetic_energy(&p, &x, Pinned::Stance);
        let (m, _) = model::mass_matrix_and_rhs(&p, &x[0..3], &x[3..6]);
        let u = [x[3], x[4], x[5]];
        let mu = model::apply_sym3(&m, &u);
        let t2 = 0.5 * (u[0] * mu[0] + u[1] * mu[1] + u[2] * mu[2]);
        assert!((t - t2).abs() < 1e-13, "{t} {t2}");
    }

    #[test]
    fn the_collision_conserves_the_three_momenta() {
        let p = paper();
        let x = [-0.6, 0.6, 0.1, -1.0, 0.8, 2.0];
        let imp = collision(&p, &x);
        let mut after = x;
        after[3..6].copy_from_slice(&imp.rates_after);
        let l0 = impact_momenta(&p, &x, Pinned::Stance);
        let l1 = impact_momenta(&p, &after, Pinned::Swing);
        for i in 0..3 {
            assert!((l0[i] - l1[i]).abs() < 1e-14, "{i}: {} {}", l0[i], l1[i]);
        }
        assert!(imp.energy_lost > 0.0);
    }
}
