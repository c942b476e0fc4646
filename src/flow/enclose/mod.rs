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

mod apriori;
mod crossing;
mod linalg;
mod lohner_set;
mod normal_force;
mod parameter;

pub(crate) use apriori::{dual_seed, APriori, HullSeries};
use crossing::CrossingFallback;
pub(crate) use crossing::{first_root_theta1, Affine};
pub(crate) use linalg::*;
pub use lohner_set::LohnerSet;
pub use normal_force::NormalForceBounds;
pub use parameter::ParameterDirection;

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
