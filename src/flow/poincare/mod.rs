//! The validated map to a section for any model ([`ModelTapes`]): Taylor steps with a
//! high-order a-priori enclosure, Lohner's QR sets for the state, the C¹ flow over a box, the
//! first counting crossing of `g = 0`, the reset and the chart.
//!
//! One step from the set `x̂ + B r` (`x̂` a thin interval vector, `B` a double matrix, `r` an
//! interval vector):
//! 1. **A-priori enclosure** (Nedialkov, Jackson & Pryce 2001): a box `U` with
//!    `Σ_{k<p} x_k(H) [0,h]^k + x_p(U) [0,h]^p ⊆ U`, `H` the set's hull, encloses every solution
//!    from `H` over `[0, h]`, and `x_p(U) h^p` the Lagrange remainder.
//! 2. **Mean value form**: `x(h) ∈ T(x̂, h) + x_p(U) h^p + J(H, h) B r`, with `T` the Taylor
//!    polynomial of order `p − 1` and `J` its Jacobian over `H`, from the series over duals.
//! 3. **QR** (Lohner 1988): `B' = Q` of `mid(J B)`, `r' = (B'⁻¹ J B) r + B'⁻¹ e`, with `B'⁻¹`
//!    enclosed by a verified inverse, so the wrapping of rotations does not accumulate.
//! 4. **C¹**: `V' = (J(H, h) + Dx_p(U) h^p) V`, the Jacobian of the flow over the whole set.
//!
//! The crossing: every step's `U` either has `g < 0`, or a counting-rule quantity certainly
//! `≤ 0`, or is split into sub-intervals of time that do; in the last step the crossing time is an
//! interval `T` with `g < 0` at its start, `g > 0` at its end, `∇g·f > 0` and the rule positive
//! over it (exactly one zero, and it counts), narrowed by interval Newton. Then
//! `DP = (I − f ∇gᵀ / (∇g·f)) V(T)`.
//!
//! Steering (step sizes, where the crossing is expected, the QR basis) comes from doubles and is
//! never part of a claim.

use crate::arith::interval::Interval as I;
use crate::arith::scalar::Scalar;
use crate::arith::tape::TapeEval;
pub use crate::flow::along::AlongBounds;
use crate::flow::along::{Along, Quantities};
use crate::flow::step::Wrapping;
use crate::models::model::ModelTapes;
use nalgebra::DMatrix;

pub(crate) use crate::flow::lohner::{
    apriori_box, fail, hull_of, meet, parallelepiped_basis, point_mat, qr_basis, validate,
    JacobianSet,
};
pub use crate::flow::lohner::{mat_mul, mat_vec, verified_inverse, IMat, MapFailure};
pub(crate) use crate::flow::series::{derivative_series, horner, DerivativeSeries};
pub use crate::flow::series::{
    eval, eval_jacobian, eval_jacobian_with, explicit_series, inverse, mass_matrix_series, series,
};

/// Settings of the validated map.
#[derive(Clone, Copy, Debug)]
pub struct MapSettings {
    /// Taylor order `p` (the remainder is the `p`-th coefficient).
    pub order: usize,
    /// Largest step.
    pub max_step: f64,
    /// Time limit: the section must be reached before it.
    pub max_time: f64,
    /// Largest number of steps.
    pub max_steps: usize,
    /// Crossings before this time do not count (part of the map's definition: for a return map
    /// whose start lies on the section, half the expected period).
    pub min_time: f64,
    /// The Lohner set's basis (steering).
    pub wrapping: Wrapping,
    /// The Jacobian order of steps without `C¹` (steering; `None`: half the Taylor order).
    /// The model continuation pins it to the Taylor order, the computation its documents were
    /// proved with.
    pub point_jacobian_order: Option<usize>,
    /// The Jacobian order of C¹ steps (steering; `None`: the Taylor order).
    pub c1_jacobian_order: Option<usize>,
    /// How steps are chosen (steering; documents record it, so that `verify` replays the
    /// computation they were proved with).
    pub stepping: Stepping,
}

/// How the validated integrator chooses its steps. Both revisions are sound (every step is
/// validated the same way); they differ in the step sizes, and so in the enclosures' last
/// digits, which is why a document records the one it was proved with (`integrator`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stepping {
    /// Revision 1 (documents without `integrator`): the step from the series' radius of
    /// convergence, shrunk by validated retries until the remainder is at the rounding level
    /// (most steps ran twice); the a-priori box inflated from the Taylor polynomial; steps
    /// without C¹ take the Jacobian to half the Taylor order.
    Retried,
    /// Revision 2: the step predicted from the centre's remainder term, scaled by how much
    /// the last step's remainder over its a-priori box exceeded the centre's (a retry is now
    /// rare); the a-priori box inflated from the remainder estimated over the hull; steps
    /// without C¹ take the Jacobian to 3/10 of the Taylor order, as the walker's engine.
    Predicted,
}

impl Stepping {
    /// The revision number documents record.
    pub fn revision(self) -> u64 {
        match self {
            Stepping::Retried => 1,
            Stepping::Predicted => 2,
        }
    }

    /// The stepping a document's `integrator` names (absent: revision 1, the documents written
    /// before the field existed).
    ///
    /// # Errors
    /// An unknown revision.
    pub fn recorded(integrator: Option<u64>) -> Result<Stepping, String> {
        let revision = integrator.unwrap_or(1);
        Stepping::from_revision(revision)
            .ok_or_else(|| format!("`integrator` = {revision}: this tool knows revisions 1 and 2"))
    }

    /// The stepping of a revision number, `None` for an unknown one.
    pub fn from_revision(revision: u64) -> Option<Stepping> {
        match revision {
            1 => Some(Stepping::Retried),
            2 => Some(Stepping::Predicted),
            _ => None,
        }
    }
}

impl Default for MapSettings {
    fn default() -> Self {
        MapSettings {
            order: 20,
            max_step: 0.5,
            max_time: 100.0,
            max_steps: 5000,
            min_time: 0.0,
            wrapping: Wrapping::Qr,
            point_jacobian_order: None,
            c1_jacobian_order: None,
            stepping: Stepping::Predicted,
        }
    }
}

/// The enclosure of one application of the map.
#[derive(Clone, Debug)]
pub struct MapEnclosure {
    /// The time of the counted crossing.
    pub time: I,
    /// The state at the crossing, before the reset.
    pub crossing: Vec<I>,
    /// The state after the reset.
    pub after_reset: Vec<I>,
    /// The unknowns read from it.
    pub unknowns: Vec<I>,
    /// `∇g · f` at the crossing (certainly positive).
    pub transversality: I,
    /// The counting rule's quantities at the crossing (certainly positive).
    pub rule: Vec<I>,
    /// The derivative of the unknowns with respect to the initial unknowns (with C¹ only).
    pub jacobian: Option<IMat>,
    /// Their derivative in the continued parameter, over the box and its interval (with C¹ and
    /// a continued parameter only).
    pub param_jacobian: Option<Vec<I>>,
    /// The derivative of the crossing time with respect to the initial unknowns, over the box
    /// (with C¹ only): `∇τ = −∇g · V / (∇g · f)` at the crossing.
    pub time_gradient: Option<Vec<I>>,
    /// Validated steps taken.
    pub steps: usize,
    /// Steps whose counting check needed sub-intervals of time.
    pub split_steps: usize,
    /// Validated steps computed, the taken ones and those shrunk and computed again (steering
    /// cost: [`Stepping::Predicted`] makes it close to `steps`).
    pub step_tries: usize,
    /// The model's condition quantities ([`crate::models::model::Model::conditions`]) along the
    /// segment from the start to the counted crossing, one entry per condition.
    pub along: Vec<AlongBounds>,
    /// The state over each step's span of times, in time order ([`crate::flow::along`]): an
    /// enclosure of the orbit from every initial state over the whole segment, from the C¹ runs
    /// of a model with conditions (empty otherwise, and for an iterated map).
    pub along_sets: Vec<(I, Vec<I>)>,
}

/// The remainder coefficient `x_p(U)` over the a-priori box `U`, and (where `W_U` is needed)
/// the derivatives' remainder coefficient over `U`.
type APriori = (Vec<I>, Option<IMat>);

mod crossing;
mod float;
mod validated_step;

pub(crate) use validated_step::Step;

/// The validated map of `tapes` with parameters `params`.
///
/// With a *continued* parameter ([`PoincareMap::continuing`]), that parameter's interval is
/// carried as one more (constant) component of the Lohner set, so that its influence is
/// propagated by the mean-value form like an initial condition's, not wrapped step by step.
pub struct PoincareMap<'a> {
    tapes: &'a ModelTapes,
    params: Vec<I>,
    settings: MapSettings,
    continued: Option<usize>,
    period: usize,
}

impl<'a> PoincareMap<'a> {
    /// The map with parameter enclosures `params`.
    pub fn new(tapes: &'a ModelTapes, params: Vec<I>, settings: MapSettings) -> Self {
        PoincareMap {
            tapes,
            params,
            settings,
            continued: None,
            period: 1,
        }
    }

    /// The `k`-fold map (its fixed points are the orbits of period dividing `k`).
    pub fn iterated(mut self, k: usize) -> Self {
        self.period = k.max(1);
        self
    }

    /// The recorded model.
    pub fn tapes(&self) -> &'a ModelTapes {
        self.tapes
    }

    /// The parameter enclosures.
    pub fn params(&self) -> &[I] {
        &self.params
    }

    /// The settings.
    pub fn settings(&self) -> MapSettings {
        self.settings
    }

    /// How many applications of the return map make one application of this map.
    pub fn period(&self) -> usize {
        self.period
    }

    /// Carry parameter `index` (an interval) in the Lohner set.
    pub fn continuing(mut self, index: usize) -> Self {
        self.continued = Some(index);
        self
    }

    /// The continued parameter's index and interval, if any.
    pub fn continued_parameter(&self) -> Option<(usize, I)> {
        self.continued.map(|k| (k, self.params[k]))
    }

    /// The same map with the continued parameter fixed at the double nearest its midpoint.
    pub fn at_parameter_centre(&self) -> PoincareMap<'a> {
        let mut params = self.params.clone();
        if let Some(k) = self.continued {
            params[k] = I::point(params[k].mid());
        }
        PoincareMap::new(self.tapes, params, self.settings).iterated(self.period)
    }

    /// The parameters with the continued one replaced by `value`.
    fn params_at(&self, value: I) -> Vec<I> {
        let mut p = self.params.clone();
        if let Some(k) = self.continued {
            p[k] = value;
        }
        p
    }

    pub(crate) fn params_f64(&self) -> Vec<f64> {
        self.params.iter().map(|p| p.mid()).collect()
    }

    /// [`Self::step_size`] from the centre's double series `c` (orders `0..=p`), shortened so
    /// that its remainder term `|x_p| h^p`, scaled by `overestimate` (how much the last step's
    /// remainder over its a-priori box exceeded the centre's), is below `0.8^p tol`; with the
    /// centre's `max |x_p|`. Steering only: the validated step is still shrunk while its own
    /// remainder exceeds `tol`.
    pub(crate) fn step_size_within(
        &self,
        c: &[Vec<f64>],
        tol: f64,
        overestimate: f64,
    ) -> (f64, f64) {
        let p = self.settings.order;
        let np = c[p].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let within = if np > 0.0 {
            0.8 * (tol / (np * overestimate)).powf(1.0 / p as f64)
        } else {
            f64::INFINITY
        };
        (
            Self::radius_step(c, p)
                .min(within)
                .min(self.settings.max_step),
            np,
        )
    }

    /// `ρ / e²`, with `ρ` the radius of convergence estimated from the coefficients `p − 1`
    /// and `p` (Jorba and Zou 2005).
    fn radius_step(c: &[Vec<f64>], p: usize) -> f64 {
        let norm = |k: usize| c[k].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut rho = f64::INFINITY;
        for k in [p - 1, p] {
            let nk = norm(k);
            if nk > 0.0 {
                rho = rho.min((1.0 / nk).powf(1.0 / k as f64));
            }
        }
        rho / std::f64::consts::E.powi(2)
    }

    /// Step size from the double series at the centre (Jorba & Zou 2005): steering only.
    pub(crate) fn step_size(&self, centre: &[f64]) -> f64 {
        let p = self.settings.order;
        let c = series(self.tapes, &self.params_f64(), centre, p);
        self.step_size_from(&c)
    }

    /// [`Self::step_size`] from the centre's double series (orders `0..=p`).
    fn step_size_from(&self, c: &[Vec<f64>]) -> f64 {
        Self::radius_step(c, self.settings.order).min(self.settings.max_step)
    }

    /// Where the double Taylor polynomial from `centre` first crosses the section in a way that
    /// counts, within `(0, h]`: steering only.
    fn predicted_crossing(&self, c: &[Vec<f64>], h: f64, t0: f64) -> Option<f64> {
        let p = self.settings.order;
        let pf = self.params_f64();
        // One evaluator per tape, replayed at each time (the same arithmetic as a fresh one).
        let at = |ev: &mut TapeEval<f64>, t: f64| {
            for (i, v) in horner(c, p + 1, &t).into_iter().enumerate() {
                ev.set_var(i, 0, v);
            }
            ev.eval_order(0);
        };
        let mut section = TapeEval::with_params(&self.tapes.section, &pf, 0);
        let mut g = |t: f64| {
            at(&mut section, t);
            section.output(0)[0]
        };
        let mut rule = TapeEval::with_params(&self.tapes.rule, &pf, 0);
        let n_rule = self.tapes.rule.outputs.len();
        let mut counts = |t: f64| {
            at(&mut rule, t);
            (0..n_rule).all(|i| rule.output(i)[0] > 0.0)
        };
        let samples = 64;
        let mut prev = g(0.0);
        for j in 1..=samples {
            let t = h * j as f64 / samples as f64;
            let gt = g(t);
            if prev < 0.0 && gt >= 0.0 {
                let (mut lo, mut hi) = (t - h / samples as f64, t);
                for _ in 0..60 {
                    let m = 0.5 * (lo + hi);
                    if g(m) < 0.0 {
                        lo = m
                    } else {
                        hi = m
                    }
                }
                let tc = 0.5 * (lo + hi);
                if counts(tc) && t0 + tc > self.settings.min_time {
                    return Some(tc);
                }
            }
            prev = gt;
        }
        None
    }

    /// The Jacobian order `q` of a step (steering: any `q` is sound). Below the Taylor order
    /// `p` the set moves by the flow Jacobian, the polynomial of order `q − 1` with its
    /// remainder `Dx_q(U) W_U τ^q`.
    /// - With `c1` the map's derivative is wanted to the last digits, and `q = p` (in a trial
    ///   while choosing, two thirds of it widened van der Pol's `DP` by orders of magnitude),
    ///   unless [`MapSettings::c1_jacobian_order`] says otherwise.
    /// - With a continued parameter, whose whole interval the Jacobian multiplies, `q = p`.
    /// - Otherwise the Jacobian only multiplies the set's small radius in the mean value form,
    ///   and [`MapSettings::point_jacobian_order`] serves (by default `p/2`, which leaves the
    ///   shipped models' boxes as they were; in a trial `p/3` widened the Brusselator's).
    fn jacobian_order(&self, c1: bool, continued: bool) -> usize {
        let p = self.settings.order;
        if continued {
            return p;
        }
        if c1 {
            return self
                .settings
                .c1_jacobian_order
                .unwrap_or(p)
                .clamp(4.min(p), p);
        }
        let default = match self.settings.stepping {
            Stepping::Retried => p / 2,
            Stepping::Predicted => 3 * p / 10,
        };
        self.settings
            .point_jacobian_order
            .unwrap_or(default)
            .clamp(4.min(p), p)
    }

    /// Encloses the map from the unknowns `u` (a box; a thin box for a point). With `c1`, also
    /// the derivative of the map over the box. For the `k`-fold map, the applications are
    /// chained: each starts from the previous image box, and the derivatives multiply (the
    /// parameter column by the chain rule `D_γ(P∘Q) = DP_u D_γQ + D_γP`).
    pub fn enclose(&self, u: &[I], c1: bool) -> Result<MapEnclosure, MapFailure> {
        if self.tapes.symmetric && self.period > 1 {
            return fail("a symmetric shooting map has no k-fold iterate");
        }
        let mut e = self.enclose_once(u, c1)?;
        for _ in 1..self.period {
            let next = self.enclose_once(&e.unknowns, c1)?;
            let jacobian = match (&next.jacobian, &e.jacobian) {
                (Some(a), Some(b)) => Some(mat_mul(a, b)),
                _ => None,
            };
            let param_jacobian = match (&next.jacobian, &next.param_jacobian, &e.param_jacobian) {
                (Some(a), Some(pa), Some(pb)) => Some(
                    mat_vec(a, pb)
                        .iter()
                        .zip(pa)
                        .map(|(&x, &y)| x + y)
                        .collect(),
                ),
                _ => None,
            };
            // ∇(τ1 + τ2 ∘ P1) = ∇τ1 + ∇τ2 DP1.
            let time_gradient = match (&e.time_gradient, &next.time_gradient, &e.jacobian) {
                (Some(g1), Some(g2), Some(a)) => Some(
                    (0..g1.len())
                        .map(|j| (0..g2.len()).fold(g1[j], |s, i| s + g2[i] * a[i][j]))
                        .collect(),
                ),
                _ => None,
            };
            let (lo, hi) = (e.transversality, next.transversality);
            e = MapEnclosure {
                time: e.time + next.time,
                jacobian,
                param_jacobian,
                time_gradient,
                transversality: I::point(lo.inf().min(hi.inf()))
                    .hull(I::point(lo.sup().max(hi.sup()))),
                steps: e.steps + next.steps,
                split_steps: e.split_steps + next.split_steps,
                step_tries: e.step_tries + next.step_tries,
                along: (e.along.iter().zip(&next.along))
                    .map(|(a, b)| a.then(b, e.time))
                    .collect(),
                along_sets: Vec::new(),
                rule: e
                    .rule
                    .iter()
                    .zip(&next.rule)
                    .map(|(&a, &b)| a.hull(b))
                    .collect(),
                ..next
            };
        }
        Ok(e)
    }

    /// One application of the return map.
    fn enclose_once(&self, u: &[I], c1: bool) -> Result<MapEnclosure, MapFailure> {
        let t = self.tapes;
        let n = t.dim();
        let m = t.n_unknowns();
        if u.len() != m {
            return fail(format!("{} unknowns given, the model has {m}", u.len()));
        }
        // Initial set: chart(û, γ̂) + Dchart(U, Γ)(u − û, γ − γ̂), with γ the continued
        // parameter (if any) as the set's last component.
        let extra = usize::from(self.continued.is_some());
        let na = n + extra;
        let gamma_hat = self
            .continued
            .map(|k| I::point(self.params[k].mid()))
            .unwrap_or(I::point(0.0));
        let u_mid: Vec<I> = u.iter().map(|v| I::point(v.mid())).collect();
        let centre0 = eval(&t.chart, &self.params_at(gamma_hat), &u_mid);
        let (_, dchart) = eval_jacobian_with(&t.chart, &self.params, u, self.continued);
        // As a Lohner set: B = Q of mid(M0), r = B⁻¹ (M0 offsets + centre error), where M0 has
        // Dchart_u in the first m columns and Dchart_γ (over 1 in the last row) in the last.
        let mut c: Vec<I> = centre0.iter().map(|v| I::point(v.mid())).collect();
        let mut e0: Vec<I> = centre0.iter().zip(&c).map(|(&a, &b)| a - b).collect();
        let zero = I::point(0.0);
        let mut m0: IMat = vec![vec![zero; na]; na];
        for i in 0..n {
            m0[i][..m].copy_from_slice(&dchart[i][..m]);
            if extra == 1 {
                m0[i][n] = dchart[i][m];
            }
        }
        let mut off = vec![zero; na];
        for j in 0..m {
            off[j] = u[j] - u_mid[j];
        }
        if let Some(k) = self.continued {
            m0[n][n] = I::point(1.0);
            off[n] = self.params[k] - gamma_hat;
            c.push(gamma_hat);
            e0.push(zero);
        }
        let (mut basis, basis_inv, mut r) = self.rebase(&m0, &off, &e0)?;
        // ∂z/∂(u, γ): na × (m + extra).
        let mut v0: IMat = dchart.clone();
        if extra == 1 {
            let mut last = vec![zero; m + 1];
            last[m] = I::point(1.0);
            v0.push(last);
        }
        let mut v = JacobianSet::new(&v0, &basis, &basis_inv);
        let mut time = I::point(0.0);
        let mut steps = 0;
        let mut split_steps = 0;
        let mut step_tries = 0;
        // A cap on the next step after one that could not exclude a crossing, and how often.
        let mut h_cap: Option<f64> = None;
        let mut shortened = 0;
        // The conditions along the segment, in the C¹ runs (the ones a proof's claims over its
        // box come from).
        let mut along = (c1 && !t.conditions.is_empty()).then(Along::default);
        // How much the last step's remainder over its a-priori box exceeded the centre's.
        let mut overestimate = 1.0f64;
        loop {
            if steps >= self.settings.max_steps || time.inf() > self.settings.max_time {
                return fail(format!(
                    "section not reached within {} steps / time {}",
                    self.settings.max_steps, self.settings.max_time
                ));
            }
            let hull: Vec<I> = hull_of(&c, &basis, &r)
                .iter()
                .zip(&c)
                .map(|(&a, &b)| a.hull(b))
                .collect();
            if let Some(along) = along.as_mut() {
                // The set at the step's start, a time certainly on the segment.
                let values = eval(&t.condition_values, &self.params, &hull[..n]);
                along.point(time, values);
            }
            let centre_f: Vec<f64> = c[..n].iter().map(|x| x.mid()).collect();
            if centre_f.iter().any(|x| !x.is_finite()) {
                return fail("the state left the range of doubles");
            }
            let scale = 1.0 + centre_f.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let tol = 1e-16 * scale;
            let centre_series = series(t, &self.params_f64(), &centre_f, self.settings.order);
            let (mut h, centre_remainder) = match self.settings.stepping {
                Stepping::Retried => (self.step_size_from(&centre_series), 0.0),
                Stepping::Predicted => self.step_size_within(&centre_series, tol, overestimate),
            };
            if let Some(cap) = h_cap {
                h = h.min(cap);
            }
            let predicted = self.predicted_crossing(&centre_series, h, time.mid());
            if let Some(tc) = predicted {
                if tc > 0.8 * h {
                    h = 0.5 * tc; // let the crossing fall inside the next step
                }
            }
            let final_step = matches!(predicted, Some(tc) if tc <= 0.8 * h);
            // Steering: halve on failure, and shrink until the remainder is at the rounding level.
            let mut st = self.step(&c, &hull, h, c1);
            let mut tries = 0;
            while tries < 12 {
                let shrink = match &st {
                    Err(_) => 0.5,
                    Ok(s) => {
                        let hp = s.h.powi(self.settings.order as i32);
                        let err = s.remainder.iter().fold(0.0f64, |a, r| a.max(r.mag())) * hp;
                        if err <= tol {
                            break;
                        }
                        (0.9 * (tol / err).powf(1.0 / self.settings.order as f64)).clamp(0.2, 0.9)
                    }
                };
                h *= shrink;
                tries += 1;
                st = self.step(&c, &hull, h, c1);
            }
            step_tries += 1 + tries;
            let st = st?;
            let h = st.h;
            let remainder = st.remainder.iter().fold(0.0f64, |a, r| a.max(r.mag()));
            if centre_remainder > 0.0 && remainder.is_finite() {
                overestimate = (remainder / centre_remainder).max(1.0);
            }
            let final_step = final_step && predicted.is_some_and(|tc| tc < h);
            steps += 1;
            if final_step {
                let tc = predicted.expect("final step");
                let mut e = self.resolve(
                    &st,
                    tc,
                    &basis,
                    &r,
                    &v,
                    time,
                    c1,
                    (steps, split_steps, step_tries),
                    m,
                    along,
                )?;
                if t.symmetric {
                    // A symmetric model's unchart is the residual H; the map is G(u) = u + H(…),
                    // and DG = I + DH.
                    e.unknowns = e.unknowns.iter().zip(u).map(|(&h, &v)| v + h).collect();
                    if let Some(jac) = e.jacobian.as_mut() {
                        for (i, row) in jac.iter_mut().enumerate() {
                            row[i] += I::point(1.0);
                        }
                    }
                }
                return Ok(e);
            }
            // No counting zero anywhere in this step.
            // Crossings before min_time do not count: check from there (from earlier, to be safe).
            let from = (self.settings.min_time - time.sup()).max(0.0);
            let (whole, _) = self.at(&st, I::new(from.min(h), h).expect("from ≤ h"), &basis, &r);
            if from < h && !self.no_counting_zero(&whole) {
                split_steps += 1;
                if !self.clear_over(&st, (from, h), &basis, &r, 6) {
                    // Steering: a step ending just before a crossing (where g's enclosure
                    // already reaches 0) is redone shorter, so that the crossing falls well
                    // inside a later step.
                    if shortened < 4 {
                        shortened += 1;
                        h_cap = Some(0.5 * h);
                        continue;
                    }
                    return fail(format!(
                        "a crossing that may count is not excluded in the step from t ≈ {:.6} \
                         (length {h:.3e})",
                        time.mid()
                    ));
                }
            }
            h_cap = None;
            if let Some(along) = along.as_mut() {
                // The whole step, before the crossing.
                self.note_along(along, &st, (0.0, h), time, true, &basis, &r);
            }
            // Advance the set and the C¹ part: x(h) ∈ T(c, h) + x_p(U) h^p + J(H, h) B r, with
            // T(c, h) − c evaluated without its constant term, so that its rounding errors are
            // relative to the (small) increment rather than to the state.
            let p = self.settings.order;
            let hp = I::point(h);
            let hpp = (0..p).fold(I::point(1.0), |a, _| a * hp);
            let mut increment_series = st.centre.clone();
            increment_series[0] = vec![zero; n];
            let increment: Vec<I> = horner(&increment_series, p, &hp)
                .iter()
                .zip(&st.remainder)
                .map(|(&x, &rem)| x + rem * hpp)
                .collect();
            // The step's Jacobians in the set's coordinates: [J_x J_γ; 0 1].
            let last_row = || {
                let mut last = vec![zero; na];
                last[n] = I::point(1.0);
                last
            };
            let mut jt = st.set_jacobian(hp);
            if extra == 1 {
                jt.push(last_row());
            }
            m0 = mat_mul(&jt, &point_mat(&basis));
            // The new centre c' = c + mid(increment) only steers; the offset (c − c') +
            // increment is enclosed (c − c' is exact for nearby doubles, by Sterbenz's lemma).
            let moved: Vec<f64> = c[..n]
                .iter()
                .zip(&increment)
                .map(|(x, d)| x.mid() + d.mid())
                .collect();
            if moved.iter().any(|x| !x.is_finite()) {
                return fail("the state left the range of doubles");
            }
            let mut new_c: Vec<I> = moved.into_iter().map(I::point).collect();
            let mut e: Vec<I> = c[..n]
                .iter()
                .zip(&new_c)
                .zip(&increment)
                .map(|((&old, &new), &d)| (old - new) + d)
                .collect();
            if extra == 1 {
                new_c.push(c[n]);
                e.push(zero);
            }
            let (nb, nb_inv, nr) = self.rebase(&m0, &r, &e)?;
            r = nr;
            c = new_c;
            if c1 {
                let mut f_z = st.flow_jacobian(hp);
                if extra == 1 {
                    f_z.push(last_row());
                }
                v.advance(&f_z, &nb, &nb_inv)?;
            }
            basis = nb;
            time += hp;
        }
    }

    /// Take in the step's times `span = [from, to]` (local), at times certainly on the segment
    /// (`on_segment`) or only covering it, with the set's Taylor form over them
    /// ([`crate::flow::along`]).
    #[allow(clippy::too_many_arguments)]
    fn note_along(
        &self,
        along: &mut Along,
        st: &Step,
        (from, to): (f64, f64),
        time: I,
        on_segment: bool,
        basis: &DMatrix<f64>,
        r: &[I],
    ) {
        let Some(whole) = I::new(from, to) else {
            return;
        };
        let spread = mat_vec(&mat_mul(&st.set_jacobian(whole), &point_mat(basis)), r);
        along.span(
            &self.quantities(),
            time,
            (from, to),
            on_segment,
            &st.centre,
            &st.remainder,
            spread,
        );
    }

    /// The condition quantities' evaluation context.
    fn quantities(&self) -> Quantities<'_> {
        Quantities {
            tapes: self.tapes,
            params: &self.params,
            order: self.settings.order,
        }
    }

    /// A new Lohner set for `e + M r`: `B` from `mid(M)` by the map's [`Wrapping`] (its `Q`, or
    /// itself), `r' = (B⁻¹M) r + B⁻¹ e` with `B⁻¹` enclosed.
    pub(crate) fn rebase(
        &self,
        m: &IMat,
        r: &[I],
        e: &[I],
    ) -> Result<(DMatrix<f64>, IMat, Vec<I>), MapFailure> {
        let (q, qinv) = match self.settings.wrapping {
            Wrapping::Parallelepiped => parallelepiped_basis(m).unwrap_or_else(|| qr_basis(m)),
            Wrapping::Qr => qr_basis(m),
        };
        let qinv_m = mat_mul(&qinv, m);
        let a = mat_vec(&qinv_m, r);
        let b = mat_vec(&qinv, e);
        let nr: Vec<I> = a.iter().zip(&b).map(|(&x, &y)| x + y).collect();
        if nr
            .iter()
            .any(|v| !v.inf().is_finite() || !v.sup().is_finite())
        {
            return fail("the enclosure blew up");
        }
        Ok((q, qinv, nr))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two enclosures of one quantity meet; disjoint ones are a failure naming the quantity,
    /// never a silent choice of either.
    #[test]
    fn disjoint_enclosures_fail_instead_of_choosing_one() {
        let a = I::new(1.0, 2.0).unwrap();
        let b = I::new(1.5, 3.0).unwrap();
        assert_eq!(meet(a, b, "x"), Ok(I::new(1.5, 2.0).unwrap()));
        let c = I::new(2.5, 3.0).unwrap();
        let e = meet(a, c, "the return time").unwrap_err();
        assert!(e.0.contains("the return time"), "{e}");
        assert!(e.0.contains("disjoint"), "{e}");
    }
}
