//! The validated flow: rigorous enclosures of the walker's single-stance flow from a box of
//! initial conditions to the section θ1 = 0, with the derivative of the shooting map over the box.
//!
//! # Method (ALGORITHMS.md §§2–6)
//!
//! Each step of size `h` (chosen in f64 from the series at the set's centre, Jorba–Zou; it steers
//! and never enters a claim):
//!
//! 1. **Taylor coefficients over the set.** The model's own code is replayed on the tape with
//!    duals of intervals seeded with the identity, on the interval hull of the current set: this
//!    encloses the coefficients `x_[i]` and their Jacobians `∂x_[i]/∂x_k` over the whole set.
//! 2. **A-priori enclosure** (Nedialkov–Jackson–Corliss; Zgliczyński 2002): a box `Y` with
//!    `Σ_{i≤p} x_[i]([x_k]) [0,h]^i + [0,h]^{p+1} x_[p+1](Y) ⊆ int Y`, found by iteration with
//!    inflation. If it holds, every solution from the set exists on `[t_k, t_k + h]` and stays in
//!    `Y`, and `x_[p+1](Y)` bounds the Lagrange remainder (the system is autonomous, so the
//!    remainder's (p+1)-th derivative is the (p+1)-th coefficient at some point of the
//!    trajectory). With C¹, the same is proved jointly for the variational matrix with a box `W`.
//! 3. **Lohner's wrapping control.** The set is `x = c + B r` (a point `c`, an f64 matrix `B`, an
//!    interval vector `r`). The step is taken in mean-value form,
//!    `x(t_k + s) ∈ T_s(c) + J_s B r + s^{p+1} x_[p+1](Y)`, where `T_s(c)` is the Taylor
//!    polynomial from the thin centre and `J_s` encloses its Jacobian over the set. The new basis
//!    is `mid(J_s B)` itself (the parallelepiped method) while it is well conditioned, else the
//!    `Q` of a QR factorisation with Lohner's column pivoting; its inverse is enclosed rigorously
//!    (a verified inverse, `B'⁻¹ ∈ X ± δ` from an approximate inverse `X`).
//! 4. **C¹.** `DΦ E`, the flow's Jacobian applied to the embedding `E` of the unknowns, is carried
//!    as `V_{k+1} = (J_h + h^{p+1} V_[p+1](Y, W)) V_k`.
//! 5. **The section.** Before the crossing, θ1 > 0 is proved over every step's `Y` (no earlier
//!    crossing). On the last step, `θ̇1 < 0` over the whole `Y` (transversality: at most one zero),
//!    θ1 > 0 at its start and θ1 < 0 at its end over the set (existence). The crossing time is
//!    `τ = s̃ − θ1(s̃)/θ̇1(ξ)`, and `H` is evaluated in the affine form
//!    `H_j ∈ (c_j − ρ_j c_1) + (A_j − ρ_j A_1) r`, `ρ_j ∈ ẋ_j(Y)/θ̇1(Y)`, which keeps the
//!    correlation between the state and the crossing time (CAPD's affine section, Kapela et al.
//!    2022). `DH = P (DΦ E + f ∇τ)`, `∇τ = −(e1ᵀ DΦ E)/θ̇1`.
//!
//! # Soundness
//! Every number that enters a returned enclosure is computed in outward-rounded interval
//! arithmetic, from parameter enclosures of the decimal inputs. Midpoints, `B`, `Q`, step sizes
//! and the predicted crossing time only steer: each enclosure is proved for whatever values they
//! took. Any failed proof is an [`EncloseError`], never a warning.

use crate::arith::dual::Dual;
use crate::arith::interval::Interval as I;
use crate::flow::dynamics::{Dynamics, Walker};
use crate::flow::step::jorba_zou_step;
use crate::flow::taylor::StateSeries;
use crate::models::gomes_ruina::{self as model, Params};
use nalgebra::{Matrix6, Vector6};
use num_traits::{One, Zero};
use std::sync::atomic::{AtomicUsize, Ordering};
use thiserror::Error;

/// An interval vector of the state.
pub type IVec = [I; 6];
/// An interval 6×6 matrix.
pub type IMat = [[I; 6]; 6];
/// Jacobian of the state with respect to the two unknowns `(a, w)`.
pub type IJac = [[I; 2]; 6];

/// Why an enclosure could not be proved.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum EncloseError {
    #[error("a-priori enclosure not proved at t ≈ {t:.6} even with step {h:.3e}")]
    APrioriFailed { t: f64, h: f64 },
    #[error("the section θ1 = 0 was not reached before t = {t_max}")]
    SectionNotReached { t_max: f64 },
    #[error("more than {max_steps} steps")]
    TooManySteps { max_steps: usize },
    #[error("θ1 > 0 could not be proved before the crossing at t ≈ {t:.6} (θ1 ∈ {theta1}): a crossing may happen earlier")]
    EarlierCrossingNotExcluded { t: f64, theta1: I },
    #[error("grazing or non-transversal crossing near t ≈ {t:.6}: θ̇1 ∈ {rate} is not certainly negative over the last step")]
    Grazing { t: f64, rate: I },
    #[error("the crossing near t ≈ {t:.6} could not be separated: {reason}")]
    CrossingNotSeparated { t: f64, reason: String },
    #[error("the enclosure blew up (non-finite) at t ≈ {t:.6}")]
    BlowUp { t: f64 },
}

/// Settings of the validated integrator (they steer only).
#[derive(Clone, Debug)]
pub struct EncloseSettings {
    /// Taylor order `p` of the state.
    pub order: usize,
    /// Taylor order `q ≤ p` of the flow's Jacobian (the mean-value form and C¹). The Jacobian
    /// multiplies the set's small radius, so a lower order costs little accuracy and saves the
    /// expensive dual-number series.
    pub jacobian_order: usize,
    /// Taylor order of the flow's Jacobian without C¹ (a thin set, e.g. the point `m`).
    pub point_jacobian_order: usize,
    /// With a parameter direction and C¹: the order to which the Jacobian is split as
    /// `J0 + J1 Δ` (above it, the coefficients are taken over the hull and the parameter
    /// interval). `None`: the whole Jacobian order.
    pub split_jacobian_order: Option<usize>,
    /// Jorba–Zou tolerance for the step size.
    pub step_tolerance: f64,
    /// Give up after this many steps.
    pub max_steps: usize,
    /// Give up after this time.
    pub t_max: f64,
    /// How the set's shape is carried from step to step.
    pub wrapping: Wrapping,
    /// With [`Wrapping::Parallelepiped`], fall back to QR when `cond(B')` exceeds this.
    pub max_condition: f64,
}

pub use crate::flow::step::Wrapping;

impl Default for EncloseSettings {
    fn default() -> Self {
        EncloseSettings {
            order: 20,
            jacobian_order: 10,
            point_jacobian_order: 6,
            split_jacobian_order: None,
            step_tolerance: 1e-18,
            max_steps: 2000,
            t_max: 20.0,
            wrapping: Wrapping::Parallelepiped,
            max_condition: 1e8,
        }
    }
}

impl EncloseSettings {
    /// Whether every setting is in the range the integrator runs as written (a document's
    /// settings are inputs, re-run, never clamped into range).
    ///
    /// # Errors
    /// The first setting out of range, named as a document field `settings.NAME`.
    pub fn check(&self) -> Result<(), String> {
        if !(4..=60).contains(&self.order) {
            return Err(format!("`settings.order` {} is not in 4..=60", self.order));
        }
        for (name, q) in [
            ("jacobian_order", self.jacobian_order),
            ("point_jacobian_order", self.point_jacobian_order),
        ] {
            if !(1..=self.order).contains(&q) {
                return Err(format!(
                    "`settings.{name}` {q} is not in 1..={} (the Taylor order)",
                    self.order
                ));
            }
        }
        if let Some(q1) = self.split_jacobian_order {
            if !(1..=self.jacobian_order).contains(&q1) {
                return Err(format!(
                    "`settings.split_jacobian_order` {q1} is not in 1..={}",
                    self.jacobian_order
                ));
            }
        }
        if !(self.step_tolerance > 0.0 && self.step_tolerance < 1.0) {
            return Err(format!(
                "`settings.step_tolerance` {:e} is not in (0, 1)",
                self.step_tolerance
            ));
        }
        if self.max_steps == 0 {
            return Err("`settings.max_steps` must be at least 1".into());
        }
        if !(self.t_max > 0.0 && self.t_max.is_finite()) {
            return Err("`settings.t_max` must be positive and finite".into());
        }
        if self.max_condition.is_nan() || self.max_condition <= 0.0 {
            return Err("`settings.max_condition` must be positive".into());
        }
        Ok(())
    }
}

/// The set `c + B r + b_κ Δ + b_κκ Δ²` of Lohner's method.
///
/// `Δ` is the exact enclosure of `κ − κ0` for the parameter direction of a
/// [`ParameterDirection`] (zero without one): every state of the set belongs to one parameter
/// value, and the generators `b_κ`, `b_κκ` keep that correlation from step to step, to second
/// order, so that a family of solutions over a parameter interval is carried as a thin set
/// rather than as a box.
#[derive(Clone, Debug)]
pub struct LohnerSet {
    pub c: Vector6<f64>,
    pub b: Matrix6<f64>,
    pub r: IVec,
    /// The parameter generator `b_κ`.
    pub bk: Vector6<f64>,
    /// The second-order generator `b_κκ` (of `Δ²`).
    pub bk2: Vector6<f64>,
    /// `Δ ∋ κ − κ0`.
    pub dk: I,
    /// The offsets `r` of a second set with the same centre, basis and generators (so the same
    /// pairing of states with parameter values), carried through the same run: one run then
    /// encloses `H` over both (the thin tube `G(0, κ)` inside a continuation's tube). Every
    /// enclosure of the run (hulls, a-priori boxes, the crossing's checks) covers it too.
    pub inner: Option<IVec>,
}

impl LohnerSet {
    /// The box `[x0]` itself as a Lohner set: centre `mid`, `B = I`, `r = [x0] − mid`.
    pub fn from_box(x0: &IVec) -> Self {
        let c = Vector6::from_fn(|i, _| x0[i].mid());
        let r = std::array::from_fn(|i| x0[i] - I::point(c[i]));
        LohnerSet {
            c,
            b: Matrix6::identity(),
            r,
            bk: Vector6::zeros(),
            bk2: Vector6::zeros(),
            dk: I::zero(),
            inner: None,
        }
    }

    /// This set with the box `inner` carried beside it as [`Self::inner`] (its offsets about
    /// this set's centre, the same generators and `Δ`).
    pub fn with_inner(mut self, inner: &IVec) -> Self {
        self.inner = Some(std::array::from_fn(|i| inner[i] - I::point(self.c[i])));
        self
    }

    /// The inner set as a set of its own (its offsets as `r`).
    pub fn inner_set(&self) -> Option<LohnerSet> {
        self.inner.map(|r| LohnerSet {
            r,
            inner: None,
            ..self.clone()
        })
    }

    /// The box `[x0]` moved along `b_κ (κ − κ0)`: the set `{x + b_κ (κ − κ0)}` for
    /// `κ − κ0 ∈ Δ`.
    pub fn from_box_along(x0: &IVec, bk: [f64; 6], dk: I) -> Self {
        LohnerSet {
            bk: Vector6::from_fn(|i, _| bk[i]),
            dk,
            ..Self::from_box(x0)
        }
    }

    /// The hull joined with the centre line `c + b_κ Δ`: the Taylor polynomial is taken at `c`
    /// and the mean-value form passes through `c + b_κ Δ`, so the a-priori enclosure and the
    /// Jacobians must cover those points too (rounding may leave `0 ∉ r`).
    /// With an [`Self::inner`] set, its hull is joined too.
    pub fn hull_with_centre(&self) -> IVec {
        let h = self.hull();
        let curve = self.curve();
        let mut out: IVec = std::array::from_fn(|i| h[i].hull(curve[i]).hull(I::point(self.c[i])));
        if let Some(inner) = self.inner_set() {
            let hi = inner.hull();
            out = std::array::from_fn(|i| out[i].hull(hi[i]));
        }
        out
    }

    /// The hull of `c + B r` (without the generator), joined with `c` (and with the
    /// [`Self::inner`] set's `c + B r`).
    pub fn hull_without_generator(&self) -> IVec {
        let of = |r: &IVec| -> IVec { std::array::from_fn(|i| self.basis_row(r, i)) };
        let mut out = of(&self.r);
        if let Some(inner) = &self.inner {
            let hi = of(inner);
            out = std::array::from_fn(|i| out[i].hull(hi[i]));
        }
        std::array::from_fn(|i| out[i].hull(I::point(self.c[i])))
    }

    /// `(c + B r)_i`.
    fn basis_row(&self, r: &IVec, i: usize) -> I {
        let mut s = I::point(self.c[i]);
        for j in 0..6 {
            s += I::point(self.b[(i, j)]) * r[j];
        }
        s
    }

    /// The interval hull `c + B r + b_κ Δ`.
    pub fn hull(&self) -> IVec {
        std::array::from_fn(|i| {
            self.basis_row(&self.r, i)
                + I::point(self.bk[i]) * self.dk
                + I::point(self.bk2[i]) * self.dk.sqr()
        })
    }

    /// The centre curve `c + b_κ Δ + b_κκ Δ²` over `Δ ∈ dk`, as a box.
    pub fn curve(&self) -> IVec {
        std::array::from_fn(|i| {
            I::point(self.c[i])
                + I::point(self.bk[i]) * self.dk
                + I::point(self.bk2[i]) * self.dk.sqr()
        })
    }

    /// The curve's tangent `b_κ + 2 b_κκ Δ` over `Δ ∈ dk`.
    pub fn curve_tangent(&self) -> IVec {
        std::array::from_fn(|i| I::point(self.bk[i]) + I::point(2.0 * self.bk2[i]) * self.dk)
    }
}

/// A record of one validated step, for diagnostics and plots.
#[derive(Clone, Debug)]
pub struct StepRecord {
    /// Enclosure of the step's start time.
    pub t: I,
    /// Step size.
    pub h: f64,
    /// Widths of the state's hull at the step's start.
    pub width: [f64; 6],
    /// The state's hull at the step's start (every solution of the run is in it then).
    pub hull: IVec,
    /// The a-priori enclosure over the step.
    pub apriori: IVec,
    /// Stance normal force over the step (from `Y`).
    pub normal_force: I,
    /// Tangential ground force over the step.
    pub tangential_force: I,
    /// Normal force at the step's start (from the narrow hull).
    pub normal_force_start: I,
    /// θ1's lower bound over the step.
    pub theta1: I,
    /// Swing-foot height over the step (from `Y`).
    pub swing_height: I,
    /// Swing-foot height at the step's start (from the narrow hull).
    pub swing_height_start: I,
}

/// The enclosure of the shooting map over a box.
#[derive(Clone, Debug)]
pub struct MapEnclosure {
    /// `H(a, w) = (θ2(t*), θ3(t*) − π)` over the box.
    pub h: [I; 2],
    /// `H` over the initial set's [`LohnerSet::inner`] set, when it has one.
    pub inner_h: Option<[I; 2]>,
    /// `DH` over the box (`dh[i][j] = ∂H_i/∂(a, w)_j`), when requested.
    pub dh: Option<[[I; 2]; 2]>,
    /// `∇τ`, the gradient of the crossing time with respect to `(a, w)` over the box, with `dh`.
    pub grad_tau: Option<[I; 2]>,
    /// The crossing time over the box.
    pub crossing_time: I,
    /// The state at the crossing over the box (θ1 = 0 exactly).
    pub state_at_section: IVec,
    /// θ̇1 over the last step's a-priori box (certainly negative).
    pub transversal_rate: I,
    /// The smallest lower bound of θ1 over the steps before the crossing step (certainly > 0).
    pub theta1_min_before: f64,
    /// Energy at the section over the box.
    pub energy_at_section: I,
    /// Energy at the start over the box.
    pub energy_initial: I,
    pub steps: Vec<StepRecord>,
    pub order: usize,
    /// Inclusion tests tried by the a-priori enclosures of this run (a diagnostic).
    pub apriori_iterations: usize,
}

impl MapEnclosure {
    /// `[lo, hi]` enclosing the minimum of the stance normal force over `[0, t*]`, for every
    /// initial state in the box.
    ///
    /// From the steps' a-priori boxes: `lo` is the smallest lower bound over all steps (and the
    /// section), `hi` the smallest upper bound at the steps' starts and over whole steps. When
    /// that does not decide the sign of the minimum, the steps whose lower bound reaches 0 are
    /// refined ([`Self::refine_normal_force`]): `lo` rises to the refined lower bound and `hi`
    /// falls to the smallest value at times certainly before the crossing.
    pub fn normal_force_min(&self, p: &Params<I>) -> [f64; 2] {
        let b = self.normal_force_bounds(p);
        [b.lo, b.hi]
    }

    /// [`Self::normal_force_min`] with, when the refinement finds one, a time at which the
    /// normal force is certainly negative (before the crossing).
    pub fn normal_force_bounds(&self, p: &Params<I>) -> NormalForceBounds {
        let at_section = model::ground_reaction(p, &self.state_at_section)[1];
        let mut lo = at_section.inf();
        let mut hi = at_section.sup();
        for s in &self.steps {
            lo = lo.min(s.normal_force.inf());
            hi = hi.min(s.normal_force.sup()).min(s.normal_force_start.sup());
        }
        let crude = NormalForceBounds {
            lo,
            hi,
            negative_at: None,
        };
        if lo > 0.0 || hi < 0.0 || !lo.is_finite() || !hi.is_finite() {
            return crude;
        }
        self.refine_normal_force(p, crude, at_section.inf())
    }

    /// The refinement of [`Self::normal_force_min`]: each step `[t0, t0 + h]` whose normal force
    /// may reach 0 is cut adaptively into pieces `S = [a, b]` (budgeted; steering only).
    ///
    /// # Soundness
    ///
    /// For `s ∈ [0, h]`, every solution satisfies `x(t0 + s) ∈ Σ_{k≤p} X_k s^k + Z s^(p+1)`, with
    /// `X_k` the Taylor coefficients over the hull at the step's start and `Z` the order-(p+1)
    /// coefficient over the a-priori box (Lagrange remainder), so the polynomial over `S`
    /// encloses the states `X(S)` on the piece, and at the point `m` the states `X(m)`. By the
    /// mean-value theorem in time, `N(x(t0 + s)) ∈ N(X(m)) + (∇N · f)(X(S)) (S − m)` for `s ∈ S`
    /// (`∇N` by duals, `f` the field); intersected with `N(X(S))`, that bounds `N` on the piece
    /// from below. An upper bound of the minimum is `N(X(m))` at any `m` certainly before the
    /// crossing (`t0 + m ≤ inf t*`). Pieces not cut further keep their bound, so `lo` is a lower
    /// bound over every step, and `hi` never exceeds the unrefined one.
    pub fn refine_normal_force(
        &self,
        p: &Params<I>,
        crude: NormalForceBounds,
        at_section: f64,
    ) -> NormalForceBounds {
        self.refine_recording(p, crude, at_section, &mut None)
    }

    /// The pieces the refinement ends with, `(time, lower bound of the normal force over it)`,
    /// for every step whose own lower bound reaches 0 (a diagnostic; tests check each bound
    /// against the force along an independent trajectory).
    pub fn normal_force_pieces(&self, p: &Params<I>) -> Vec<(I, f64)> {
        let at_section = model::ground_reaction(p, &self.state_at_section)[1];
        let crude = NormalForceBounds {
            lo: f64::NEG_INFINITY,
            hi: f64::INFINITY,
            negative_at: None,
        };
        let mut pieces = Some(Vec::new());
        self.refine_recording(p, crude, at_section.inf(), &mut pieces);
        pieces.unwrap_or_default()
    }

    fn refine_recording(
        &self,
        p: &Params<I>,
        crude: NormalForceBounds,
        at_section: f64,
        pieces: &mut Option<Vec<(I, f64)>>,
    ) -> NormalForceBounds {
        const MAX_DEPTH: usize = 22;
        let mut budget = 4000usize;
        let ws = crate::flow::taylor::WalkerSeries::new();
        let order = self.order;
        let pd: Params<Dual<I, 6>> = p.clone().map(Dual::constant);
        let mut lo = at_section;
        let mut hi = crude.hi;
        let mut negative_at: Option<(I, I)> = None;
        for step in &self.steps {
            let crude_step = step.normal_force.inf();
            if crude_step > 0.0 {
                lo = lo.min(crude_step);
                continue;
            }
            let xs = ws.series(p, &step.hull, order);
            let z = ws.series(p, &step.apriori, order + 1).coef[order + 1];
            let states = |t: I| -> IVec {
                let poly = xs.eval(&t, order);
                let tp = pow_interval(t, order + 1);
                std::array::from_fn(|i| poly[i] + z[i] * tp)
            };
            // Offsets `m` from the step's start up to this are certainly before the crossing
            // (the difference's lower bound, rounded down).
            let before_crossing = (I::point(self.crossing_time.inf()) - step.t).inf();
            let mut step_lo = f64::INFINITY;
            let mut stack = vec![(0.0, step.h, 0usize)];
            while let Some((a, b, depth)) = stack.pop() {
                let (Some(piece), m) = (I::new(a, b), 0.5 * (a + b)) else {
                    step_lo = f64::NEG_INFINITY;
                    break;
                };
                let over = states(piece);
                let at_m = model::ground_reaction(p, &states(I::point(m)))[1];
                if m <= before_crossing && at_m.sup() < hi {
                    hi = at_m.sup();
                    if at_m.is_certainly_negative() {
                        negative_at = Some((step.t + I::point(m), at_m));
                    }
                }
                let seeds: [Dual<I, 6>; 6] = std::array::from_fn(|i| Dual::variable(over[i], i));
                let grad = model::ground_reaction(&pd, &seeds)[1].d;
                let field = ws.series(p, &over, 1).coef[1];
                let rate = (0..6).fold(I::zero(), |acc, i| acc + grad[i] * field[i]);
                let mean_value = at_m + rate * (piece - I::point(m));
                let direct = model::ground_reaction(p, &over)[1];
                let bound = mean_value.inf().max(direct.inf());
                if bound > 0.0 || depth >= MAX_DEPTH || budget == 0 || bound.is_nan() {
                    let bound = if bound.is_nan() {
                        f64::NEG_INFINITY
                    } else {
                        bound
                    };
                    step_lo = step_lo.min(bound);
                    if let Some(v) = pieces.as_mut() {
                        v.push((step.t + piece, bound));
                    }
                } else {
                    budget -= 1;
                    stack.push((a, m, depth + 1));
                    stack.push((m, b, depth + 1));
                }
            }
            lo = lo.min(step_lo.max(crude_step));
        }
        NormalForceBounds {
            lo: lo.max(crude.lo),
            hi,
            negative_at,
        }
    }
}

/// Bounds of the minimum of the stance normal force over `[0, t*]` (see
/// [`MapEnclosure::normal_force_bounds`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalForceBounds {
    pub lo: f64,
    pub hi: f64,
    /// A time (enclosed) certainly before the crossing, and the normal force there, certainly
    /// negative for every initial state in the box.
    pub negative_at: Option<(I, I)>,
}

/// Interval enclosure of `[0, h]^n` for `h ≥ 0`.
pub(crate) fn pow_interval(h: I, n: usize) -> I {
    let mut s = I::one();
    for _ in 0..n {
        s *= h;
    }
    s
}

pub(crate) fn ivec_add(a: &IVec, b: &IVec) -> IVec {
    std::array::from_fn(|i| a[i] + b[i])
}

pub(crate) fn scale(a: &IVec, s: I) -> IVec {
    std::array::from_fn(|i| a[i] * s)
}

pub(crate) fn finite(v: &IVec) -> bool {
    v.iter().all(|x| x.inf().is_finite() && x.sup().is_finite())
}

/// `a ⊂ int b` componentwise.
pub(crate) fn interior(a: &IVec, b: &IVec) -> bool {
    a.iter().zip(b).all(|(x, y)| x.interior(*y))
}

/// Hull then inflate (relative 1e-2 of the width, plus a tiny absolute amount).
pub(crate) fn widen(a: &IVec, b: &IVec) -> IVec {
    std::array::from_fn(|i| {
        let h = a[i].hull(b[i]);
        h.inflate(1e-2 * h.wid() + 1e-15 * h.mag() + 1e-300, 0.0)
    })
}

/// `Σ_{k≤p} ∂x_[k]/∂x0 · t^k`: the Jacobian of the Taylor polynomial, by Horner.
pub(crate) fn jacobian_poly(s: &StateSeries<Dual<I, 6>>, t: I, p: usize) -> IMat {
    let mut m: IMat = std::array::from_fn(|i| s.coef[p][i].d);
    for k in (0..p).rev() {
        for (i, row) in m.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                *e = *e * t + s.coef[k][i].d[j];
            }
        }
    }
    m
}

pub(crate) fn imat_add(a: &IMat, b: &IMat) -> IMat {
    std::array::from_fn(|i| std::array::from_fn(|j| a[i][j] + b[i][j]))
}

pub(crate) fn imat_scale(a: &IMat, s: I) -> IMat {
    std::array::from_fn(|i| std::array::from_fn(|j| a[i][j] * s))
}

/// Interval matrix times a point matrix.
pub(crate) fn imat_fmat(a: &IMat, b: &Matrix6<f64>) -> IMat {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let mut s = I::zero();
            for k in 0..6 {
                s += a[i][k] * I::point(b[(k, j)]);
            }
            s
        })
    })
}

pub(crate) fn imat_mul(a: &IMat, b: &IMat) -> IMat {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let mut s = I::zero();
            for k in 0..6 {
                s += a[i][k] * b[k][j];
            }
            s
        })
    })
}

pub(crate) fn imat_ivec(a: &IMat, v: &IVec) -> IVec {
    std::array::from_fn(|i| {
        let mut s = I::zero();
        for k in 0..6 {
            s += a[i][k] * v[k];
        }
        s
    })
}

pub(crate) fn ijac_add(a: &IJac, b: &IJac) -> IJac {
    std::array::from_fn(|i| std::array::from_fn(|j| a[i][j] + b[i][j]))
}

pub(crate) fn ijac_scale(a: &IJac, s: I) -> IJac {
    std::array::from_fn(|i| std::array::from_fn(|j| a[i][j] * s))
}

pub(crate) fn imat_ijac(a: &IMat, v: &IJac) -> IJac {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let mut s = I::zero();
            for k in 0..6 {
                s += a[i][k] * v[k][j];
            }
            s
        })
    })
}

pub(crate) fn imat_mid(a: &IMat) -> Matrix6<f64> {
    Matrix6::from_fn(|i, j| a[i][j].mid())
}

/// A rigorous enclosure of `Q⁻¹` for a nearly orthogonal `Q`: with `X = Qᵀ` and
/// `E = I − X Q` (in interval arithmetic), `‖E‖∞ < 1` gives
/// `Q⁻¹ = (I − E)⁻¹ X ∈ X ± ‖E‖∞ ‖X‖∞ / (1 − ‖E‖∞)` entrywise.
/// Returns `None` if `‖E‖∞ < 1` cannot be proved.
pub(crate) fn verified_inverse_orthogonal(q: &Matrix6<f64>) -> Option<IMat> {
    verified_inverse_with(q, &q.transpose())
}

/// A rigorous enclosure of `M⁻¹` from an approximate inverse `X`, as in
/// [`verified_inverse_orthogonal`].
pub(crate) fn verified_inverse_with(q: &Matrix6<f64>, x: &Matrix6<f64>) -> Option<IMat> {
    let mut e_norm = I::zero();
    let mut x_norm = I::zero();
    for i in 0..6 {
        let mut row = I::zero();
        let mut xrow = I::zero();
        for j in 0..6 {
            let mut s = if i == j { I::one() } else { I::zero() };
            for k in 0..6 {
                s -= I::point(x[(i, k)]) * I::point(q[(k, j)]);
            }
            row += I::point(s.mag());
            xrow += I::point(x[(i, j)].abs());
        }
        e_norm = I::point(e_norm.sup().max(row.sup()));
        x_norm = I::point(x_norm.sup().max(xrow.sup()));
    }
    let one_minus = I::one() - e_norm;
    if !one_minus.is_certainly_positive() {
        return None;
    }
    let delta = (e_norm * x_norm / one_minus).sup();
    let d = I::new(-delta, delta)?;
    Some(std::array::from_fn(|i| {
        std::array::from_fn(|j| I::point(x[(i, j)]) + d)
    }))
}

/// QR of `mid(A)` with Lohner's pivoting: columns sorted by `‖a_i‖ · wid(r_i)`, decreasing.
pub(crate) fn lohner_basis(a_mid: &Matrix6<f64>, r: &IVec) -> Matrix6<f64> {
    let mut idx: Vec<usize> = (0..6).collect();
    let key = |j: usize| a_mid.column(j).norm() * r[j].wid();
    idx.sort_by(|&i, &j| {
        key(j)
            .partial_cmp(&key(i))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let permuted = Matrix6::from_fn(|i, j| a_mid[(i, idx[j])]);
    let qr = permuted.qr();
    qr.q()
}

/// The proved a-priori enclosure of one step.
/// Coefficients over the set's hull (see [`FlowEncloser::hull_series`]).
pub(crate) struct HullSeries {
    pub(crate) values: StateSeries<I>,
    pub(crate) jac: StateSeries<Dual<I, 6>>,
    /// With a parameter direction: the generator's column along the curve's tangent over the
    /// hull, to the Taylor order `p` (for the a-priori bound `W_κ`).
    pub(crate) kjac: Option<StateSeries<Dual<I, 1>>>,
    /// With a parameter direction: the generator's column `D_(b,1) x_[i]` at the thin centre
    /// `(c, κ0)`, to the order `p`.
    pub(crate) kcentre: Option<StateSeries<Dual<I, 1>>>,
    /// With a parameter direction: `d²/dΔ² x_[i]` along the centre curve, over the curve and the
    /// parameter interval (hyper-duals), to the order `q`.
    pub(crate) ksecond: Option<StateSeries<Dual<Dual<I, 1>, 1>>>,
    /// With a parameter direction and C¹: the Jacobian coefficients over the set without its
    /// generator (`c + B r`) at `κ = κ0`, and their derivative along the generator `(b, 1)` over
    /// the hull and the parameter interval: `J(x, κ) ∈ J0 + J1 (κ − κ0)`.
    pub(crate) jac0: Option<StateSeries<Dual<I, 6>>>,
    pub(crate) jac1: Option<StateSeries<Dual<Dual<I, 1>, 6>>>,
    /// The Jacobian order of `jac`.
    pub(crate) q: usize,
}

/// Duals with values `x` and derivative rows `w`.
pub(crate) fn dual_seed(x: &IVec, w: &IMat) -> [Dual<I, 6>; 6] {
    std::array::from_fn(|i| Dual { v: x[i], d: w[i] })
}

pub(crate) struct APriori {
    /// `Y`: every solution from the set stays in it on `[0, h]`.
    pub(crate) y: IVec,
    /// `x_[p+1](Y)`, the remainder coefficient.
    pub(crate) z: IVec,
    /// `V_[q+1](Y, W)`, the variational remainder coefficient at the Jacobian order `q`.
    pub(crate) zd: IMat,
    /// With a parameter direction: the remainder coefficient (order `p + 1`) of `∂φ/∂κ`, over
    /// `(Y, W_κ)`.
    pub(crate) zk: Option<IVec>,
    /// With a parameter direction: the remainder coefficient (order `q + 1`) of the second
    /// derivative along the curve, over `(Y, W_κ, W_κκ)`.
    pub(crate) zk2: Option<IVec>,
}

/// A parameter `κ` the flow is differentiated in, and the centre `κ0` of its interval.
///
/// With it, the encloser carries sets `c + B r + b_κ (κ − κ0)` ([`LohnerSet`]): the Taylor
/// polynomial is taken at `(c, κ0)`, and the mean-value form adds `(J b_κ + ∂φ/∂κ)(κ − κ0)` with
/// `∂φ/∂κ` enclosed over the hull and the whole parameter interval.
pub struct ParameterDirection {
    /// Index of the parameter in [`Params::to_array`].
    pub index: usize,
    /// `Δ ∋ κ − κ0` for every `κ` of the parameter enclosure.
    pub offset: I,
    /// The parameter enclosures with `κ = κ0` exactly.
    pub(crate) params_centre: Params<I>,
    /// The parameter enclosures with `κ` seeded as the dual direction.
    pub(crate) params_kdual: Params<Dual<I, 1>>,
    /// `κ = κ0` exactly, as constants of the state-Jacobian duals.
    pub(crate) params_centre_dual: Params<Dual<I, 6>>,
    /// `κ = κ0` exactly, seeded as the dual direction (the generator's column at the centre).
    pub(crate) params_centre_kdual: Params<Dual<I, 1>>,
    /// `κ` seeded in both directions of a hyper-dual (second derivatives along the curve).
    pub(crate) params_kdual2: Params<Dual<Dual<I, 1>, 1>>,
    /// The parameter enclosures for the Jacobian's derivative along the generator: state duals
    /// outside, `κ` seeded inside.
    pub(crate) params_jac_kdual: Params<Dual<Dual<I, 1>, 6>>,
}

impl ParameterDirection {
    /// The direction of parameter `index` of `params`, centred at the double `centre` (which must
    /// lie in the parameter's enclosure). Returns `None` if it does not.
    pub fn new(params: &Params<I>, index: usize, centre: f64) -> Option<Self> {
        let mut a = params.to_array();
        let k = *a.get(index)?;
        if !k.contains(centre) {
            return None;
        }
        let offset = k - I::point(centre);
        let kdual = params
            .to_array()
            .into_iter()
            .enumerate()
            .map(|(i, v)| {
                if i == index {
                    Dual::variable(v, 0)
                } else {
                    Dual::constant(v)
                }
            })
            .collect::<Vec<_>>();
        let params_kdual: Params<Dual<I, 1>> =
            Params::from_array(std::array::from_fn(|i| kdual[i].clone()));
        let v = params.to_array();
        let params_kdual2 = Params::from_array(std::array::from_fn(|i| {
            if i == index {
                Dual {
                    v: Dual::variable(v[i], 0),
                    d: [Dual::constant(I::one())],
                }
            } else {
                Dual::constant(Dual::constant(v[i]))
            }
        }));
        a[index] = I::point(centre);
        let params_centre = Params::from_array(a);
        let c = params_centre.to_array();
        let params_centre_kdual = Params::from_array(std::array::from_fn(|i| {
            if i == index {
                Dual::variable(c[i], 0)
            } else {
                Dual::constant(c[i])
            }
        }));
        Some(ParameterDirection {
            index,
            offset,
            params_centre_kdual,
            params_kdual2,
            params_centre_dual: params_centre.map(Dual::constant),
            params_centre,
            params_jac_kdual: params_kdual.map(Dual::constant),
            params_kdual,
        })
    }
}

/// The validated integrator for one parameter enclosure.
pub struct FlowEncloser<'a, D: Dynamics = Walker> {
    pub(crate) params: &'a Params<I>,
    pub(crate) params_dual: Params<Dual<I, 6>>,
    pub(crate) params_mid: Params<f64>,
    pub(crate) ws: D,
    pub(crate) settings: EncloseSettings,
    /// The parameter the sets are correlated with, if any.
    pub(crate) param: Option<ParameterDirection>,
    /// A-priori inclusion tests tried so far (a diagnostic, reported in [`MapEnclosure`]).
    pub(crate) apriori_iterations: AtomicUsize,
}

impl<'a> FlowEncloser<'a, Walker> {
    /// Prepare for the walker with the parameter enclosure `params`.
    pub fn new(params: &'a Params<I>, settings: EncloseSettings) -> Self {
        Self::with_dynamics(Walker::new(), params, settings)
    }

    /// Enclose the walker's shooting map over the box `a × w` (with `dh` if `c1`).
    ///
    /// # Soundness
    /// On success, for every `(a, w)` in the box and every parameter value in the parameter
    /// enclosures: the solution from the symmetric state reaches θ1 = 0 for the first time at a
    /// time in `crossing_time`, θ̇1 < 0 there, `H(a, w) ∈ h`, and (with C¹) `DH(a, w) ∈ dh`.
    ///
    /// # Errors
    /// Any step whose a-priori enclosure, first-crossing, transversality or existence proof fails.
    pub fn enclose_map(
        &self,
        a: I,
        w: I,
        c1: bool,
        progress: impl FnMut(f64),
    ) -> Result<MapEnclosure, EncloseError> {
        let x0: IVec = model::symmetric_initial_state(a, w);
        // E = [e1 − e2, e6]: the initial state's Jacobian with respect to (a, w).
        let mut e = [[0.0; 2]; 6];
        e[0][0] = 1.0;
        e[1][0] = -1.0;
        e[5][1] = 1.0;
        self.enclose_section(&x0, &e, c1, progress)
    }
}

impl<'a, D: Dynamics> FlowEncloser<'a, D> {
    /// Prepare for any [`Dynamics`] with the parameter enclosure `params`.
    pub fn with_dynamics(dynamics: D, params: &'a Params<I>, settings: EncloseSettings) -> Self {
        FlowEncloser {
            params,
            params_dual: params.map(Dual::constant),
            params_mid: params.map(|v| v.mid()),
            ws: dynamics,
            settings,
            param: None,
            apriori_iterations: AtomicUsize::new(0),
        }
    }

    /// Carry the sets' dependence on one parameter (see [`ParameterDirection`]).
    pub fn with_parameter(mut self, direction: ParameterDirection) -> Self {
        self.param = Some(direction);
        self
    }

    /// Taylor coefficients over the set's hull: the values to the Taylor order `p` (for the
    /// a-priori polynomial) and, with duals seeded by the identity, the variational
    /// coefficients to the Jacobian order `q ≤ p`.
    ///
    /// With `c1` the Jacobian order is [`EncloseSettings::jacobian_order`]; without, the
    /// Jacobian only multiplies the set's radius in the mean-value form, and
    /// [`EncloseSettings::point_jacobian_order`] serves.
    pub(crate) fn hull_series(&self, hull: &IVec, c1: bool) -> HullSeries {
        self.hull_series_along(hull, c1, &LohnerSet::from_box(hull))
    }

    /// [`Self::hull_series`], with the parameter column taken along the set's generator: with a
    /// parameter direction, `kjac` holds the Taylor coefficients of the directional derivative
    /// `D_{(b_κ, 1)} x_[i] = ∂x_[i]/∂x · b_κ + ∂x_[i]/∂κ` over the hull and the parameter
    /// interval (one dual direction, so it can afford the full order).
    pub(crate) fn hull_series_along(&self, hull: &IVec, c1: bool, set: &LohnerSet) -> HullSeries {
        let bk = &set.bk;
        let q = if c1 {
            self.settings.jacobian_order
        } else {
            self.settings.point_jacobian_order
        }
        .clamp(1, self.settings.order);
        HullSeries {
            values: self.ws.series(self.params, hull, self.settings.order),
            jac: self
                .ws
                .series(&self.params_dual, &dual_seed(hull, &identity_imat()), q),
            // The generator's column multiplies the whole parameter interval (not the set's
            // small radius), so it takes the full Taylor order; one direction keeps it cheap.
            kjac: self.param.as_ref().map(|d| {
                let tangent = set.curve_tangent();
                let x: [Dual<I, 1>; 6] = std::array::from_fn(|i| Dual {
                    v: hull[i],
                    d: [tangent[i]],
                });
                self.ws.series(&d.params_kdual, &x, self.settings.order)
            }),
            kcentre: self.param.as_ref().map(|d| {
                let x: [Dual<I, 1>; 6] = std::array::from_fn(|i| Dual {
                    v: I::point(set.c[i]),
                    d: [I::point(bk[i])],
                });
                self.ws
                    .series(&d.params_centre_kdual, &x, self.settings.order)
            }),
            ksecond: self.param.as_ref().map(|d| {
                let (curve, tangent) = (set.curve(), set.curve_tangent());
                let x: [Dual<Dual<I, 1>, 1>; 6] = std::array::from_fn(|i| Dual {
                    v: Dual {
                        v: curve[i],
                        d: [tangent[i]],
                    },
                    d: [Dual {
                        v: tangent[i],
                        d: [I::point(2.0 * set.bk2[i])],
                    }],
                });
                self.ws
                    .series(&d.params_kdual2, &x, self.settings.jacobian_order)
            }),
            jac0: self.param.as_ref().filter(|_| c1).map(|d| {
                let r_hull = set.hull_without_generator();
                self.ws.series(
                    &d.params_centre_dual,
                    &dual_seed(&r_hull, &identity_imat()),
                    self.split_order(q),
                )
            }),
            jac1: self.param.as_ref().filter(|_| c1).map(|d| {
                let tangent = set.curve_tangent();
                let x: [Dual<Dual<I, 1>, 6>; 6] = std::array::from_fn(|i| Dual {
                    v: Dual {
                        v: hull[i],
                        d: [tangent[i]],
                    },
                    d: std::array::from_fn(|j| {
                        Dual::constant(if i == j { I::one() } else { I::zero() })
                    }),
                });
                self.ws.series(&d.params_jac_kdual, &x, self.split_order(q))
            }),
            q,
        }
    }

    /// The order of the split `J0 + J1 Δ` for the Jacobian order `q`
    /// ([`EncloseSettings::split_jacobian_order`], at most `q`).
    fn split_order(&self, q: usize) -> usize {
        self.settings.split_jacobian_order.unwrap_or(q).clamp(1, q)
    }

    /// `J0(s) + J1(s) Δ`'s two parts at `s` (with the variational remainder in `J0`).
    ///
    /// Coefficient by coefficient, `V_[i](x, κ) ∈ V_[i](c + B r, κ0) + D_(b,1)V_[i] Δ` for
    /// `i ≤` [`Self::split_order`] (mean value along the generator), and `V_[i]` over the hull
    /// and the parameter interval above it; then `s^{q+1} V_[q+1](Y, W)`.
    fn split_jacobian_at(&self, hs: &HullSeries, ap: &APriori, s: I) -> Option<(IMat, IMat)> {
        let (j0, j1) = (hs.jac0.as_ref()?, hs.jac1.as_ref()?);
        let q = hs.q;
        let q1 = self.split_order(q);
        let mut m0: IMat = imat_scale(&ap.zd, I::one());
        for k in (0..=q).rev() {
            let coef = |i: usize| {
                if k <= q1 {
                    j0.coef[k][i].d
                } else {
                    hs.jac.coef[k][i].d
                }
            };
            for (i, row) in m0.iter_mut().enumerate() {
                let c = coef(i);
                for (j, e) in row.iter_mut().enumerate() {
                    *e = *e * s + c[j];
                }
            }
        }
        let mut m1: IMat =
            std::array::from_fn(|i| std::array::from_fn(|j| j1.coef[q1][i].d[j].d[0]));
        for k in (0..q1).rev() {
            for (i, row) in m1.iter_mut().enumerate() {
                for (j, e) in row.iter_mut().enumerate() {
                    *e = *e * s + j1.coef[k][i].d[j].d[0];
                }
            }
        }
        Some((m0, m1))
    }

    /// `Σ_{i≤q} (d²/dΔ² x_[i]) t^i` from the hyper-dual series.
    fn ksecond_poly(k2: &StateSeries<Dual<Dual<I, 1>, 1>>, t: I, q: usize) -> IVec {
        let mut v: IVec = std::array::from_fn(|i| k2.coef[q][i].d[0].d[0]);
        for k in (0..q).rev() {
            for (i, e) in v.iter_mut().enumerate() {
                *e = *e * t + k2.coef[k][i].d[0].d[0];
            }
        }
        v
    }

    /// `Σ_{i≤q} ∂x_[i]/∂κ t^i`: the parameter derivative of the Taylor polynomial at fixed state.
    fn kcol_poly(kjac: &StateSeries<Dual<I, 1>>, t: I, q: usize) -> IVec {
        let mut v: IVec = std::array::from_fn(|i| kjac.coef[q][i].d[0]);
        for k in (0..q).rev() {
            for (i, e) in v.iter_mut().enumerate() {
                *e = *e * t + kjac.coef[k][i].d[0];
            }
        }
        v
    }

    /// Find and prove the a-priori enclosure over `[0, h]`: a box `Y` for the state and a box
    /// `W` for the flow's Jacobian (the variational equation `V̇ = Df(x) V`, `V(0) = I`).
    ///
    /// # Soundness
    /// `Σ_{i≤p} x_[i]([x]) [0,h]^i + [0,h]^{p+1} x_[p+1](Y) ⊆ int Y` proves that every solution
    /// from the hull `[x]` stays in `Y` on `[0, h]`; then
    /// `Σ_{i≤q} V_[i]([x]) [0,h]^i + [0,h]^{q+1} V_[q+1](Y, W) ⊆ int W` proves that the flow's
    /// Jacobian stays in `W` (the joint system is autonomous, so its Lagrange remainders are its
    /// coefficients at points of the trajectory). Returns `None` when the inclusions fail.
    pub(crate) fn apriori(&self, hs: &HullSeries, h: f64) -> Option<APriori> {
        let p = self.settings.order;
        let q = hs.q;
        let t = I::new(0.0, h)?;
        let tp1 = pow_interval(t, p + 1);
        let tq1 = pow_interval(t, q + 1);
        let p_enc = hs.values.eval(&t, p);
        let vpoly = jacobian_poly(&hs.jac, t, q);
        // First guesses: the polynomial parts plus the remainders estimated over the set. The
        // remainders over Y are larger than over the set; a generous slack (tiny next to the
        // boxes themselves) makes the first inclusion test succeed in most steps.
        let slack = |enc: &IVec, z: &IVec, tt: I| -> IVec {
            std::array::from_fn(|i| {
                let r = (z[i] * tt).mag();
                enc[i].inflate(
                    1e3 * r + 1e-9 * enc[i].wid() + 1e-14 * enc[i].mag() + 1e-300,
                    0.0,
                )
            })
        };
        let z0 = hs.values.coef[p + 1];
        let zd0: IMat = std::array::from_fn(|i| hs.jac.coef[q + 1][i].d);
        let mut y = slack(&p_enc, &z0, tp1);
        let mut w: IMat = std::array::from_fn(|i| slack(&vpoly[i], &zd0[i], tq1));
        // The parameter column V_κ = ∂φ/∂κ (V_κ(0) = 0) of the joint system, likewise.
        let kpoly = hs.kjac.as_ref().map(|kj| Self::kcol_poly(kj, t, p));
        let mut wk: Option<IVec> = hs.kjac.as_ref().zip(kpoly.as_ref()).map(|(kj, kp)| {
            let zk0: IVec = std::array::from_fn(|i| kj.coef[p + 1][i].d[0]);
            slack(kp, &zk0, tp1)
        });
        // The second derivative w along the curve (ẇ = Df w + D²f[(v,1),(v,1)]), likewise.
        let q2 = self.settings.jacobian_order.clamp(1, p);
        let tq21 = pow_interval(t, q2 + 1);
        let k2poly = hs.ksecond.as_ref().map(|k2| Self::ksecond_poly(k2, t, q2));
        let mut wk2: Option<IVec> = hs.ksecond.as_ref().zip(k2poly.as_ref()).map(|(k2, k2p)| {
            let z0: IVec = std::array::from_fn(|i| k2.coef[q2 + 1][i].d[0].d[0]);
            slack(k2p, &z0, tq21)
        });
        for _iteration in 0..10 {
            self.apriori_iterations.fetch_add(1, Ordering::Relaxed);
            if !finite(&y) || !w.iter().all(finite) || !wk.as_ref().is_none_or(finite) {
                return None;
            }
            let z = self.ws.series(self.params, &y, p).coef[p + 1];
            let sd = self.ws.series(&self.params_dual, &dual_seed(&y, &w), q);
            let zd: IMat = std::array::from_fn(|i| sd.coef[q + 1][i].d);
            let y_new = ivec_add(&p_enc, &scale(&z, tp1));
            let w_new = imat_add(&vpoly, &imat_scale(&zd, tq1));
            let ok_y = interior(&y_new, &y);
            let ok_w = (0..6).all(|i| interior(&w_new[i], &w[i]));
            // V̇_κ = Df V_κ + ∂f/∂κ: seed the state with W_κ and the parameter with 1.
            let k_step = match (&self.param, &wk, &kpoly) {
                (Some(dir), Some(wk), Some(kp)) => {
                    let x: [Dual<I, 1>; 6] = std::array::from_fn(|i| Dual {
                        v: y[i],
                        d: [wk[i]],
                    });
                    let sk = self.ws.series(&dir.params_kdual, &x, p);
                    let zk: IVec = std::array::from_fn(|i| sk.coef[p + 1][i].d[0]);
                    let wk_new = ivec_add(kp, &scale(&zk, tp1));
                    let ok = interior(&wk_new, wk);
                    Some((zk, wk_new, ok))
                }
                _ => None,
            };
            let ok_k = k_step.as_ref().is_none_or(|(_, _, ok)| *ok);
            let k2_step = match (&self.param, &wk, &wk2, &k2poly) {
                (Some(dir), Some(wk), Some(wk2), Some(k2p)) => {
                    let x: [Dual<Dual<I, 1>, 1>; 6] = std::array::from_fn(|i| Dual {
                        v: Dual {
                            v: y[i],
                            d: [wk[i]],
                        },
                        d: [Dual {
                            v: wk[i],
                            d: [wk2[i]],
                        }],
                    });
                    let s2 = self.ws.series(&dir.params_kdual2, &x, q2);
                    let z2: IVec = std::array::from_fn(|i| s2.coef[q2 + 1][i].d[0].d[0]);
                    let wk2_new = ivec_add(k2p, &scale(&z2, tq21));
                    let ok = interior(&wk2_new, wk2);
                    Some((z2, wk2_new, ok))
                }
                _ => None,
            };
            let ok_k2 = k2_step.as_ref().is_none_or(|(_, _, ok)| *ok);
            if ok_y && ok_w && ok_k && ok_k2 {
                return Some(APriori {
                    y: y_new,
                    z,
                    zd,
                    zk: k_step.map(|(zk, _, _)| zk),
                    zk2: k2_step.map(|(z2, _, _)| z2),
                });
            }
            if let (Some(wk2), Some((_, wk2_new, _))) = (wk2.as_mut(), k2_step.as_ref()) {
                *wk2 = widen(wk2, wk2_new);
            }
            y = widen(&y, &y_new);
            w = std::array::from_fn(|i| widen(&w[i], &w_new[i]));
            if let (Some(wk), Some((_, wk_new, _))) = (wk.as_mut(), k_step.as_ref()) {
                *wk = widen(wk, wk_new);
            }
        }
        None
    }

    /// The flow's Jacobian at time `s ∈ [0, h]` over the set:
    /// `Dφ_s ∈ Σ_{i≤q} V_[i]([x]) s^i + s^{q+1} V_[q+1](Y, W)`.
    pub(crate) fn jacobian_at(&self, hs: &HullSeries, ap: &APriori, s: I) -> IMat {
        let q = hs.q;
        imat_add(
            &jacobian_poly(&hs.jac, s, q),
            &imat_scale(&ap.zd, pow_interval(s, q + 1)),
        )
    }

    /// Enclose the flow from the box `x0` to the section `x0 = 0` (decreasing), with
    /// `H = (x_1, x_2)` there; with `c1`, also `DH = P (DΦ E + f ∇τ)` for the embedding `E` of
    /// the unknowns (the initial state's Jacobian with respect to them).
    ///
    /// # Soundness
    /// On success, for every initial state in `x0` and every parameter value in the parameter
    /// enclosures: the solution reaches the section for the first time at a time in
    /// `crossing_time`, with `ẋ_0 < 0` there; `H ∈ h`; with C¹, `DH ∈ dh` over `x0`.
    ///
    /// # Errors
    /// Any step whose a-priori enclosure, first-crossing, transversality or existence proof fails.
    pub fn enclose_section(
        &self,
        x0: &IVec,
        embedding: &[[f64; 2]; 6],
        c1: bool,
        progress: impl FnMut(f64),
    ) -> Result<MapEnclosure, EncloseError> {
        self.enclose_set(LohnerSet::from_box(x0), embedding, c1, progress)
    }

    /// [`Self::enclose_section`] from any initial [`LohnerSet`]; with a parameter direction, the
    /// set `c + B r + b_κ (κ − κ0)` pairs each initial state with its parameter value.
    ///
    /// # Soundness
    /// As [`Self::enclose_section`], for every point of the set (with its own `κ`); `DH` is the
    /// derivative with respect to the unknowns at fixed `κ`.
    pub fn enclose_set(
        &self,
        initial: LohnerSet,
        embedding: &[[f64; 2]; 6],
        c1: bool,
        mut progress: impl FnMut(f64),
    ) -> Result<MapEnclosure, EncloseError> {
        let p = self.settings.order;
        let energy_initial = self
            .ws
            .energy(self.params, &initial.hull())
            .unwrap_or_else(I::entire);
        self.apriori_iterations.store(0, Ordering::Relaxed);
        let mut set = initial;
        // R_V with DΦ E = B R_V: the state's Jacobian with respect to the unknowns, in the
        // coordinates of the set's basis B (the identity at the start).
        let mut ve: IJac = std::array::from_fn(|i| embedding[i].map(I::point));
        // With a parameter direction, DΦ E = B (ve + ve1 Δ) + O(Δ²), the O(Δ²) kept in ve: the
        // Jacobian's dependence on the parameter along the generator stays correlated.
        let mut ve1: Option<IJac> = (c1 && self.param.is_some()).then(|| [[I::zero(); 2]; 6]);
        let mut t = I::zero();
        let mut steps: Vec<StepRecord> = Vec::new();
        let mut theta1_min_before = f64::INFINITY;
        loop {
            if steps.len() >= self.settings.max_steps {
                return Err(EncloseError::TooManySteps {
                    max_steps: self.settings.max_steps,
                });
            }
            if t.inf() > self.settings.t_max {
                return Err(EncloseError::SectionNotReached {
                    t_max: self.settings.t_max,
                });
            }
            progress(t.mid());
            let hull = set.hull_with_centre();
            if !finite(&hull) {
                return Err(EncloseError::BlowUp { t: t.mid() });
            }
            let centre: [f64; 6] = std::array::from_fn(|i| set.c[i]);
            let s64 = self.ws.series(&self.params_mid, &centre, p);
            // A polynomial solution has an infinite Jorba–Zou step: never step past t_max.
            let mut h =
                jorba_zou_step(&s64, p, self.settings.step_tolerance).min(self.settings.t_max);
            // Does the centre cross θ1 = 0 within this step?
            if let Some(s_cross) = first_root_theta1(&s64, p, h * 1.02) {
                match self.crossing_step(
                    &set,
                    &ve,
                    ve1.as_ref(),
                    t,
                    s_cross,
                    c1,
                    &mut steps,
                    energy_initial,
                    theta1_min_before,
                ) {
                    Ok(m) => return Ok(m),
                    Err(CrossingFallback::Shorten) if s_cross > 1e-3 => {
                        h = 0.5 * s_cross;
                    }
                    Err(CrossingFallback::Shorten) => {
                        return Err(EncloseError::CrossingNotSeparated {
                            t: t.mid() + s_cross,
                            reason: "the crossing step could not be proved even when short".into(),
                        })
                    }
                    Err(CrossingFallback::Fail(e)) => return Err(e),
                }
            }
            let over_set = self.hull_series_along(&hull, c1, &set);
            let mut attempt = 0;
            // Halve the step until θ1 > 0 is proved over its a-priori box (12 halvings at most);
            // the error reports the last step actually tried.
            let ap = loop {
                match self.apriori(&over_set, h) {
                    Some(ap) if ap.y[0].is_certainly_positive() => break ap,
                    Some(ap) if attempt >= 12 => {
                        return Err(EncloseError::EarlierCrossingNotExcluded {
                            t: t.mid(),
                            theta1: ap.y[0],
                        })
                    }
                    None if attempt >= 12 => {
                        return Err(EncloseError::APrioriFailed { t: t.mid(), h })
                    }
                    _ => {}
                }
                attempt += 1;
                h *= 0.5;
            };
            theta1_min_before = theta1_min_before.min(ap.y[0].inf());
            steps.push(self.record(t, h, &hull, &ap.y));
            let (next, jstep, binv) = self.advance(&set, &over_set, &ap, h);
            let split = ve1
                .as_ref()
                .and_then(|_| self.split_jacobian_at(&over_set, &ap, I::point(h)));
            if let (Some(v1), Some((j0, j1))) = (ve1.as_mut(), split) {
                let m0 = imat_mul(&binv, &imat_fmat(&j0, &set.b));
                let m1 = imat_mul(&binv, &imat_fmat(&j1, &set.b));
                let d2 = set.dk.sqr();
                let new0 = ijac_add(&imat_ijac(&m0, &ve), &ijac_scale(&imat_ijac(&m1, v1), d2));
                let new1 = ijac_add(&imat_ijac(&m0, v1), &imat_ijac(&m1, &ve));
                ve = new0;
                *v1 = new1;
            } else if c1 {
                // DΦ E = B R_V: carried in the state's own basis, so that the interval product
                // B'⁻¹ J_step B ≈ I wraps little (the same idea as Lohner's method for the state).
                let m = imat_mul(&binv, &imat_fmat(&jstep, &set.b));
                ve = imat_ijac(&m, &ve);
            }
            set = next;
            t += I::point(h);
        }
    }

    fn record(&self, t: I, h: f64, hull: &IVec, y: &IVec) -> StepRecord {
        let e = I::entire();
        let [fx, fy] = self.ws.ground_reaction(self.params, y).unwrap_or([e, e]);
        let [_, fy0] = self.ws.ground_reaction(self.params, hull).unwrap_or([e, e]);
        StepRecord {
            t,
            h,
            width: std::array::from_fn(|i| hull[i].wid()),
            hull: *hull,
            apriori: *y,
            normal_force: fy,
            tangential_force: fx,
            normal_force_start: fy0,
            theta1: y[0],
            swing_height: model::swing_foot_height(self.params, y),
            swing_height_start: model::swing_foot_height(self.params, hull),
        }
    }

    /// The new basis `B'` for the image `A = J B` of the set, and an enclosure of `B'⁻¹`.
    ///
    /// Any invertible `B'` is sound (the coefficients `r' = (B'⁻¹ A) r + B'⁻¹ (y − c')` are
    /// enclosed rigorously); the choice only decides how much wrapping is left.
    pub(crate) fn new_basis(&self, a_mid: &Matrix6<f64>, r: &IVec) -> (Matrix6<f64>, IMat) {
        if self.settings.wrapping == Wrapping::Parallelepiped {
            if let Some(x) = a_mid.try_inverse() {
                let cond = a_mid.norm() * x.norm();
                if cond < self.settings.max_condition {
                    if let Some(inv) = verified_inverse_with(a_mid, &x) {
                        return (*a_mid, inv);
                    }
                }
            }
        }
        let q = lohner_basis(a_mid, r);
        match verified_inverse_orthogonal(&q) {
            Some(qi) => (q, qi),
            // The identity basis (an interval box) is always invertible exactly.
            None => (Matrix6::identity(), identity_imat()),
        }
    }

    /// The Lohner step to time `s ∈ [0, h]`: the new set and `J_s`.
    pub(crate) fn advance(
        &self,
        set: &LohnerSet,
        over_set: &HullSeries,
        ap: &APriori,
        s: f64,
    ) -> (LohnerSet, IMat, IMat) {
        let Affine { y, a, ak, ak2, js } = self.affine_at(set, over_set, ap, s);
        let a_finite = a
            .iter()
            .flatten()
            .all(|v| v.inf().is_finite() && v.sup().is_finite());
        if !finite(&y) || !a_finite {
            // An unbounded set: the next step reports the blow-up.
            let blown = LohnerSet {
                r: [I::entire(); 6],
                ..LohnerSet::from_box(&std::array::from_fn(|i| I::point(set.c[i])))
            };
            return (blown, js, identity_imat());
        }
        let c_new = Vector6::from_fn(|i, _| set.c[i] + y[i].mid());
        let a_mid = imat_mid(&a);
        let (b_new, qinv) = self.new_basis(&a_mid, &set.r);
        let qa = imat_mul(&qinv, &a);
        // The parameter generator follows mid(J b_κ + ∂φ/∂κ); the rest of that column joins r.
        let (bk_new, bk2_new) = if self.param.is_some() {
            (
                Vector6::from_fn(|i, _| ak[i].mid()),
                Vector6::from_fn(|i, _| ak2[i].mid()),
            )
        } else {
            (Vector6::zeros(), Vector6::zeros())
        };
        // (c − c') is exact for nearby doubles (Sterbenz), so only y's width enters.
        let shift: IVec = std::array::from_fn(|i| {
            (I::point(set.c[i]) - I::point(c_new[i]))
                + y[i]
                + (ak[i] - I::point(bk_new[i])) * set.dk
                + (ak2[i] - I::point(bk2_new[i])) * set.dk.sqr()
        });
        let moved = imat_ivec(&qinv, &shift);
        let r_new = ivec_add(&imat_ivec(&qa, &set.r), &moved);
        let inner = set.inner.map(|ri| ivec_add(&imat_ivec(&qa, &ri), &moved));
        (
            LohnerSet {
                c: c_new,
                b: b_new,
                r: r_new,
                bk: bk_new,
                bk2: bk2_new,
                dk: set.dk,
                inner,
            },
            js,
            qinv,
        )
    }

    /// The affine enclosure at time `s`: `x(s) ∈ c + y + A r + a_κ Δ + a_κκ Δ²` with
    /// `y = T_s(c) − c + s^{p+1} x_[p+1](Y)`, `A = J_s B`, `a_κ = D_(b,1) φ_s(c, κ0)` and
    /// `a_κκ = ½ d²/dΔ² φ_s(γ(Δ'), κ0 + Δ')` over `Δ' ∈ [Δ]` (both zero without a parameter
    /// direction). The Taylor polynomial is taken at `(c, κ0)`.
    ///
    /// # Soundness
    /// With `γ(Δ) = c + b Δ + b₂ Δ²`, `φ_s(γ(Δ) + B r, κ0 + Δ) − φ_s(c, κ0)` splits into
    /// `J_s(ξ) B r` (ξ between `γ(Δ)` and the point, at the point's `κ`, inside the hull of
    /// [`LohnerSet::hull_with_centre`]) and the Taylor expansion of `Δ ↦ φ_s(γ(Δ), κ0 + Δ)` at 0
    /// with its Lagrange remainder, whose second derivative is enclosed over the whole curve.
    pub(crate) fn affine_at(
        &self,
        set: &LohnerSet,
        over_set: &HullSeries,
        ap: &APriori,
        s: f64,
    ) -> Affine {
        let p = self.settings.order;
        let si = I::point(s);
        let centre: IVec = std::array::from_fn(|i| I::point(set.c[i]));
        let centre_params = self
            .param
            .as_ref()
            .map_or(self.params, |d| &d.params_centre);
        let mut increment = self.ws.series(centre_params, &centre, p);
        // T_s(c) − c = Σ_{k≥1} x_[k] s^k: evaluated without the constant term, its rounding
        // errors are relative to the (small) increment, not to the state.
        increment.coef[0] = std::array::from_fn(|_| I::zero());
        let tc = increment.eval(&si, p);
        let y = ivec_add(&tc, &scale(&ap.z, pow_interval(si, p + 1)));
        let js = self.jacobian_at(over_set, ap, si);
        let a = imat_fmat(&js, &set.b);
        // Along the centre curve γ(Δ) = c + b Δ + b₂ Δ², κ = κ0 + Δ:
        // φ_s(γ(Δ), κ) = φ_s(c, κ0) + a_κ Δ + a_κκ Δ², with a_κ = D_(b,1) φ_s at the thin centre
        // and a_κκ = ½ d²/dΔ² φ_s over the curve (Taylor with the Lagrange remainder).
        let (ak, ak2) = match (&over_set.kcentre, &over_set.ksecond, &ap.zk, &ap.zk2) {
            (Some(kc), Some(k2), Some(zk), Some(zk2)) => {
                let q2 = self.settings.jacobian_order.clamp(1, p);
                let ak = ivec_add(
                    &Self::kcol_poly(kc, si, p),
                    &scale(zk, pow_interval(si, p + 1)),
                );
                let second = ivec_add(
                    &Self::ksecond_poly(k2, si, q2),
                    &scale(zk2, pow_interval(si, q2 + 1)),
                );
                (ak, scale(&second, I::point(0.5)))
            }
            _ => ([I::zero(); 6], [I::zero(); 6]),
        };
        Affine { y, a, ak, ak2, js }
    }

    /// `c + y` for the affine enclosure's centre `c` and increment `y`.
    fn absolute(set: &LohnerSet, y: &IVec) -> IVec {
        std::array::from_fn(|i| I::point(set.c[i]) + y[i])
    }

    /// Try to prove the crossing within a step of the centre's predicted crossing offset
    /// `s_cross`, and evaluate H (and DH) there.
    #[allow(clippy::too_many_arguments)]
    fn crossing_step(
        &self,
        set: &LohnerSet,
        ve: &IJac,
        ve1: Option<&IJac>,
        t: I,
        s_cross: f64,
        c1: bool,
        steps: &mut Vec<StepRecord>,
        energy_initial: I,
        theta1_min_before: f64,
    ) -> Result<MapEnclosure, CrossingFallback> {
        let p = self.settings.order;
        let hull = set.hull_with_centre();
        if !hull[0].is_certainly_positive() {
            return Err(CrossingFallback::Fail(EncloseError::CrossingNotSeparated {
                t: t.mid(),
                reason: format!(
                    "θ1 ∈ {} is not certainly positive at the start of the crossing step",
                    hull[0]
                ),
            }));
        }
        let over_set = self.hull_series_along(&hull, c1, set);
        // Margin past the predicted crossing: enough for θ1 to be certainly negative at the end.
        let rate = self.ws.vector_field(self.params, &hull)[0]
            .mid()
            .abs()
            .max(1e-300);
        let margin = (1e-6 * (1.0 + s_cross)).max(8.0 * hull[0].wid() / rate);
        let h_y = s_cross + margin;
        let ap = self
            .apriori(&over_set, h_y)
            .ok_or(CrossingFallback::Shorten)?;
        // ẋ_0 over the whole a-priori box (θ̇1 for the walker).
        let f_y = self.ws.vector_field(self.params, &ap.y);
        let u1 = f_y[0];
        if !u1.is_certainly_negative() {
            // θ̇1 may vanish in this step: if the step is long, shorten it; else it is grazing.
            if s_cross > 1e-3 {
                return Err(CrossingFallback::Shorten);
            }
            return Err(CrossingFallback::Fail(EncloseError::Grazing {
                t: t.mid() + s_cross,
                rate: u1,
            }));
        }
        // θ1 < 0 at the end of [0, h_y] over the whole set (and the inner one): a crossing exists.
        let end = self.affine_at(set, &over_set, &ap, h_y);
        let y_end = Self::absolute(set, &end.y);
        let d2 = set.dk.sqr();
        let inner = set.inner_set();
        for one in std::iter::once(set).chain(inner.as_ref()) {
            let theta1_end =
                affine_row(&y_end, &end.a, &one.r, 0) + end.ak[0] * one.dk + end.ak2[0] * d2;
            if !theta1_end.is_certainly_negative() {
                return Err(CrossingFallback::Fail(EncloseError::CrossingNotSeparated {
                    t: t.mid() + h_y,
                    reason: format!(
                        "θ1 ∈ {theta1_end} at the end of the crossing step is not certainly negative"
                    ),
                }));
            }
        }
        steps.push(self.record(t, h_y, &hull, &ap.y));
        // The affine enclosure at the predicted crossing.
        let at = self.affine_at(set, &over_set, &ap, s_cross);
        let ys = Self::absolute(set, &at.y);
        let along = SetAt {
            ys: &ys,
            a: &at.a,
            ak: &at.ak,
            ak2: &at.ak2,
        };
        let empty = || {
            CrossingFallback::Fail(EncloseError::CrossingNotSeparated {
                t: t.mid() + s_cross,
                reason: "two enclosures at the crossing are disjoint (one of them is wrong)".into(),
            })
        };
        let at_section = |one: &LohnerSet| {
            self.section_values(one, &along, &ap.y, &f_y, s_cross, h_y)
                .ok_or_else(empty)
        };
        let SectionValues {
            h: [h1, h2],
            offset,
            xs_hull,
            f_between,
        } = at_section(set)?;
        let inner_h = match &inner {
            Some(one) => Some(at_section(one)?.h),
            None => None,
        };
        let crossing_time = t + offset;
        // The state over the crossing times: x(τ) ∈ x(s̃) + (τ − s̃) ẋ(Z).
        let dt = offset - I::point(s_cross);
        let mut x_tau: IVec = std::array::from_fn(|i| xs_hull[i] + dt * f_between[i]);
        x_tau[0] = I::zero();
        x_tau[1] = x_tau[1].intersect(h1).ok_or_else(empty)?;
        x_tau[2] = x_tau[2].intersect(h2).ok_or_else(empty)?;
        let mut grad = None;
        let split = ve1.and_then(|v1| {
            self.split_jacobian_at(&over_set, &ap, offset)
                .map(|j| (v1, j))
        });
        let dh = if let Some((v1, (j0, j1))) = split {
            // DΦ E at τ = d0 + d1 Δ + O(Δ²) (in d0), and DH = P (DΦ E + f ∇τ) kept affine in Δ:
            // DH_ij = (d0 − ρ_i d0_θ1) + (d1 − ρ_i d1_θ1) Δ with ρ_i = ẋ_{1+i}/θ̇1 at the crossing.
            let b0 = imat_fmat(&j0, &set.b);
            let b1 = imat_fmat(&j1, &set.b);
            let d2 = set.dk.sqr();
            let d0 = ijac_add(&imat_ijac(&b0, ve), &ijac_scale(&imat_ijac(&b1, v1), d2));
            let d1 = ijac_add(&imat_ijac(&b0, v1), &imat_ijac(&b1, ve));
            let f = self.ws.vector_field(self.params, &x_tau);
            let grad_tau: [I; 2] =
                std::array::from_fn(|j| -((d0[0][j] + d1[0][j] * set.dk) / f[0]));
            grad = Some(grad_tau);
            // The projection P (I − f e_θ1ᵀ/θ̇1), with ρ split as mid(ρ) + (ρ − mid ρ), applied
            // to the rows of J B before they multiply R_V: rows whose wide parts cancel under the
            // projection are combined before R_V's widths enter (4x tighter in DH's first row on
            // the walker's branch), and only ρ's own width meets the θ1 row of DΦ E.
            let project = |b: &IMat, i: usize, rho: I| -> [I; 6] {
                std::array::from_fn(|k| b[1 + i][k] - rho * b[0][k])
            };
            let times = |row: &[I; 6], v: &IJac, j: usize| -> I {
                (0..6).fold(I::zero(), |acc, k| acc + row[k] * v[k][j])
            };
            // Both forms enclose the same DH: they are intersected, and disjoint ones fail.
            let mut dh = [[I::zero(); 2]; 2];
            for (i, row) in dh.iter_mut().enumerate() {
                let rho = f[1 + i] / f[0];
                let rho_mid = I::point(rho.mid());
                let (p0, p1) = (project(&b0, i, rho_mid), project(&b1, i, rho_mid));
                for (j, entry) in row.iter_mut().enumerate() {
                    let direct =
                        (d0[1 + i][j] - rho * d0[0][j]) + (d1[1 + i][j] - rho * d1[0][j]) * set.dk;
                    let projected = times(&p0, ve, j)
                        + times(&p1, v1, j) * d2
                        + (times(&p0, v1, j) + times(&p1, ve, j)) * set.dk
                        - (rho - rho_mid) * (d0[0][j] + d1[0][j] * set.dk);
                    *entry = direct.intersect(projected).ok_or_else(empty)?;
                }
            }
            Some(dh)
        } else if c1 {
            // DΦ at τ: J_S V_k with J_S = Σ V_[i](hull) S^i + S^{q+1} V_[q+1](Y, W).
            let j_step = self.jacobian_at(&over_set, &ap, offset);
            let dphi_e = imat_ijac(&imat_fmat(&j_step, &set.b), ve);
            let f = self.ws.vector_field(self.params, &x_tau);
            let grad_tau: [I; 2] = std::array::from_fn(|j| -(dphi_e[0][j] / f[0]));
            grad = Some(grad_tau);
            Some(std::array::from_fn(|i| {
                std::array::from_fn(|j| dphi_e[1 + i][j] + f[1 + i] * grad_tau[j])
            }))
        } else {
            None
        };
        Ok(MapEnclosure {
            h: [h1, h2],
            inner_h,
            dh,
            grad_tau: grad,
            crossing_time,
            state_at_section: x_tau,
            transversal_rate: u1,
            theta1_min_before: theta1_min_before.min(hull[0].inf()),
            energy_at_section: self
                .ws
                .energy(self.params, &x_tau)
                .unwrap_or_else(I::entire),
            energy_initial,
            steps: std::mem::take(steps),
            order: p,
            apriori_iterations: self.apriori_iterations.load(Ordering::Relaxed),
        })
    }
}

/// The affine form `ys + A r + a_κ Δ + a_κκ Δ²` of the set at the predicted crossing offset.
struct SetAt<'s> {
    ys: &'s IVec,
    a: &'s IMat,
    ak: &'s IVec,
    ak2: &'s IVec,
}

/// What [`FlowEncloser::section_values`] proves about one set at the section.
struct SectionValues {
    h: [I; 2],
    offset: I,
    xs_hull: IVec,
    f_between: IVec,
}

impl<D: Dynamics> FlowEncloser<'_, D> {
    /// `H = (x_1, x_2)` at the section over one set, from its affine form at the predicted
    /// crossing `s̃` (`at`), the a-priori box and `ẋ` over it (`f_y`, with `ẋ_0 < 0`): the values,
    /// the crossing-time offset in `[0, h_y]`, the set's hull at `s̃` and `ẋ` between `s̃` and
    /// the crossing. `None` when two enclosures of one quantity are disjoint (one is wrong).
    ///
    /// `x_j(τ) = x_j(s̃) − θ1(s̃) ẋ_j(ξ_j)/θ̇1(ξ_1)` and `τ − t_k = s̃ − θ1(s̃)/θ̇1(ξ_1)`, with the
    /// ξ's between s̃ and τ. First with ẋ over the whole a-priori box; then, twice, with ẋ over
    /// Z, the states between s̃ and the crossing times just proved: Z is as narrow as the set, so
    /// the quotients ρ_j = ẋ_j/θ̇1 lose their first-order width.
    fn section_values(
        &self,
        set: &LohnerSet,
        at: &SetAt,
        apriori: &IVec,
        f_y: &IVec,
        s_cross: f64,
        h_y: f64,
    ) -> Option<SectionValues> {
        let (ys, a_s, ak_s, ak2_s) = (at.ys, at.a, at.ak, at.ak2);
        let d2 = set.dk.sqr();
        let u1 = f_y[0];
        let theta1_s = affine_row(ys, a_s, &set.r, 0) + ak_s[0] * set.dk + ak2_s[0] * d2;
        let h_of = |j: usize, rho: I| -> I {
            let mut acc = ys[j] - rho * ys[0];
            for k in 0..6 {
                acc += (a_s[j][k] - rho * a_s[0][k]) * set.r[k];
            }
            acc + (ak_s[j] - rho * ak_s[0]) * set.dk + (ak2_s[j] - rho * ak2_s[0]) * d2
        };
        let xs_hull: IVec = std::array::from_fn(|i| {
            affine_row(ys, a_s, &set.r, i) + ak_s[i] * set.dk + ak2_s[i] * d2
        });
        let mut h1 = h_of(1, f_y[1] / u1);
        let mut h2 = h_of(2, f_y[2] / u1);
        let mut offset = (I::point(s_cross) - theta1_s / u1).intersect(I::new(0.0, h_y)?)?;
        let mut f_between = *f_y;
        let mut between = *apriori;
        for _refinement in 0..2 {
            let dt_hull = (offset - I::point(s_cross)).hull(I::zero());
            // Both Z and the a-priori box hold the states between s̃ and the crossing, and both
            // f enclosures hold ẋ at the ξ's: disjoint enclosures fail, they are never chosen.
            let mut z: IVec = [I::zero(); 6];
            for i in 0..6 {
                z[i] = (xs_hull[i] + dt_hull * f_between[i]).intersect(apriori[i])?;
            }
            let f_z = self.ws.vector_field(self.params, &z);
            if !f_z[0].is_certainly_negative() {
                break;
            }
            between = z;
            h1 = h1.intersect(h_of(1, f_z[1] / f_z[0]))?;
            h2 = h2.intersect(h_of(2, f_z[2] / f_z[0]))?;
            offset = offset.intersect(I::point(s_cross) - theta1_s / f_z[0])?;
            for i in 0..6 {
                f_between[i] = f_z[i].intersect(f_between[i])?;
            }
        }
        if let Some(dir) = self.param.as_ref() {
            if let Some([s1, s2]) =
                self.section_to_second_order(dir, set, at, &xs_hull, apriori, &between)
            {
                h1 = h1.intersect(s1)?;
                h2 = h2.intersect(s2)?;
            }
        }
        Some(SectionValues {
            h: [h1, h2],
            offset,
            xs_hull,
            f_between,
        })
    }

    /// `H_j = x_j(τ)` (`j` = 1, 2) over the set, to second order in `Δ = κ − κ0`, so that its
    /// enclosure shrinks like `δ³` rather than `δ²`.
    ///
    /// Along one solution (κ fixed), with θ = θ1 as the independent variable near the section
    /// (θ̇1 < 0 on the a-priori box `Y`), `x_j` has `dx_j/dθ = ρ_j = ẋ_j/θ̇1` and
    /// `d²x_j/dθ² = σ_j = (∇_x ρ_j · ẋ)/θ̇1`; so, with `θ_s = θ1(s̃)`,
    ///
    /// `x_j(τ) = x_j(s̃) − θ_s ρ_j(x(s̃), κ) + ½ θ_s² σ_j(ξ)`, `ξ` between `s̃` and `τ` (in `Z`),
    ///
    /// and by the mean value theorem on the segment from `(x̂, κ0)` to `(x(s̃), κ)`, inside
    /// `X × K` (`X` = the set's hull at `s̃`, within `Y`),
    /// `ρ_j(x(s̃), κ) = ρ_j(x̂, κ0) + ∇_x ρ_j(X, K)·(x(s̃) − x̂) + ∂_κ ρ_j(X, K) Δ`.
    ///
    /// Every factor is an affine form in `(r, Δ)`; the products are expanded and their `Δ²`
    /// terms gathered into one coefficient, whose width is of order `δ`. The first-order form
    /// (ρ over all of `Z`) wraps `θ_s ∝ Δ` against `ρ`'s own `Δ`-width, a `δ²` term. `None`
    /// when a quotient's denominator is not certainly negative (the caller keeps the
    /// first-order enclosure, which holds in any case).
    fn section_to_second_order(
        &self,
        dir: &ParameterDirection,
        set: &LohnerSet,
        at: &SetAt,
        xs_hull: &IVec,
        apriori: &IVec,
        between: &IVec,
    ) -> Option<[I; 2]> {
        let mut x = [I::zero(); 6];
        for i in 0..6 {
            x[i] = xs_hull[i].intersect(apriori[i])?;
        }
        let dk = set.dk;
        let d2 = dk.sqr();
        let identity = identity_imat();
        // ρ_j and its gradients over X × K: ∇ρ_j = (∇f_j − ρ_j ∇f_0)/f_0.
        let jx = self
            .ws
            .vector_field(&self.params_dual, &dual_seed(&x, &identity));
        let kx = self
            .ws
            .vector_field(&dir.params_kdual, &x.map(Dual::constant));
        let f0 = jx[0].v;
        if !f0.is_certainly_negative() || !kx[0].v.is_certainly_negative() {
            return None;
        }
        let hat: IVec = std::array::from_fn(|i| I::point(x[i].mid()));
        let f_hat = self.ws.vector_field(&dir.params_centre, &hat);
        if !f_hat[0].is_certainly_negative() {
            return None;
        }
        // σ_j over Z (κ over K): (∇ρ_j(Z) · f(Z)) / f_0(Z).
        let jz = self
            .ws
            .vector_field(&self.params_dual, &dual_seed(between, &identity));
        let fz0 = jz[0].v;
        if !fz0.is_certainly_negative() {
            return None;
        }
        // θ_s = t_a + t_b Δ and x(s̃) − x̂ = e + (a_κ + a_κκ Δ) Δ.
        let row = |i: usize| affine_row(at.ys, at.a, &set.r, i);
        let t_a = row(0);
        let t_b = at.ak[0] + at.ak2[0] * dk;
        let e: IVec = std::array::from_fn(|i| row(i) - hat[i]);
        let slope: IVec = std::array::from_fn(|i| at.ak[i] + at.ak2[i] * dk);
        let half = I::point(0.5);
        Some(std::array::from_fn(|n| {
            let j = n + 1;
            let rho_x = jx[j].v / f0;
            let grad: [I; 6] = std::array::from_fn(|k| (jx[j].d[k] - rho_x * jx[0].d[k]) / f0);
            let grad_k = (kx[j].d[0] - (kx[j].v / kx[0].v) * kx[0].d[0]) / kx[0].v;
            let rho_z = jz[j].v / fz0;
            let sigma = (0..6).fold(I::zero(), |acc, k| {
                acc + (jz[j].d[k] - rho_z * jz[0].d[k]) / fz0 * jz[k].v
            }) / fz0;
            let rho_hat = f_hat[j] / f_hat[0];
            let u_a = (0..6).fold(I::zero(), |acc, i| acc + grad[i] * e[i]);
            let u_b = (0..6).fold(grad_k, |acc, i| acc + grad[i] * slope[i]);
            // x_j(s̃) − ρ̂ θ_s without its Δ² part, with the coefficients of r combined.
            let mut base = at.ys[j] - rho_hat * at.ys[0];
            for k in 0..6 {
                base += (at.a[j][k] - rho_hat * at.a[0][k]) * set.r[k];
            }
            base += (at.ak[j] - rho_hat * at.ak[0]) * dk;
            let c2 = (at.ak2[j] - rho_hat * at.ak2[0]) - t_b * u_b + half * sigma * t_b.sqr();
            base - t_a * u_a - (t_a * u_b + t_b * u_a) * dk
                + half * sigma * (t_a.sqr() + I::point(2.0) * t_a * t_b * dk)
                + c2 * d2
        }))
    }
}

/// The affine enclosure `c + y + A r + a_κ Δ + a_κκ Δ²` of the set at one time, and `J_s`.
pub(crate) struct Affine {
    pub(crate) y: IVec,
    pub(crate) a: IMat,
    pub(crate) ak: IVec,
    /// The coefficient of `Δ²`.
    pub(crate) ak2: IVec,
    pub(crate) js: IMat,
}

/// Why a crossing step was not taken.
enum CrossingFallback {
    /// Take a shorter ordinary step first.
    Shorten,
    Fail(EncloseError),
}

pub(crate) fn identity_imat() -> IMat {
    std::array::from_fn(|i| std::array::from_fn(|j| if i == j { I::one() } else { I::zero() }))
}

/// Row `i` of the affine enclosure `y + A r`.
pub(crate) fn affine_row(y: &IVec, a: &IMat, r: &IVec, i: usize) -> I {
    let mut acc = y[i];
    for k in 0..6 {
        acc += a[i][k] * r[k];
    }
    acc
}

/// The first root in `(0, h_max]` of the centre's θ1 polynomial, in f64 (steering only).
pub(crate) fn first_root_theta1(s: &StateSeries<f64>, p: usize, h_max: f64) -> Option<f64> {
    // 64 samples: a dip of θ1 below zero shorter than h/64 could still be missed, which makes a
    // later proof fail (an error), never an unsound enclosure.
    let n = 64;
    let mut prev = s.coef[0][0];
    let mut t_prev = 0.0;
    for k in 1..=n {
        let tk = h_max * k as f64 / n as f64;
        let v = s.eval(&tk, p)[0];
        if prev > 0.0 && v <= 0.0 {
            // Bisection then Newton.
            let (mut lo, mut hi) = (t_prev, tk);
            for _ in 0..60 {
                let m = 0.5 * (lo + hi);
                if s.eval(&m, p)[0] > 0.0 {
                    lo = m;
                } else {
                    hi = m;
                }
            }
            return Some(0.5 * (lo + hi));
        }
        prev = v;
        t_prev = tk;
    }
    None
}

/// Enclose the shooting map over `a × w` for parameters `params`: the library entry point.
pub fn enclose_map(
    params: &Params<I>,
    a: I,
    w: I,
    settings: &EncloseSettings,
    c1: bool,
) -> Result<MapEnclosure, EncloseError> {
    FlowEncloser::new(params, settings.clone()).enclose_map(a, w, c1, |_| {})
}
