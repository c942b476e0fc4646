//! One validated step of the map: the a-priori box, the series, the remainder, the set and its
//! Jacobian over any part of the step, and the section's sign over it.

use super::*;

/// The state of one validated step: the a-priori box, the series it needs, and the set.
pub(crate) struct Step {
    pub(crate) h: f64,
    /// Point-centre series (orders `0..p`), over the thin centre.
    pub(crate) centre: Vec<Vec<I>>,
    /// Series over the hull with derivatives, orders `0..q` (`q` the Jacobian order).
    pub(super) hull: DerivativeSeries,
    /// Whether `q` is the Taylor order `p`.
    pub(super) full_order: bool,
    /// The remainder coefficient `x_p(U)` over the a-priori box.
    pub(crate) remainder: Vec<I>,
    /// `Dx_q(U) W_U`: the remainder of the variational equations, with `W_U` an a-priori
    /// enclosure of the flow Jacobian over `[0, h]` (the entire line when not computed, so that
    /// nothing can be concluded from it).
    pub(super) remainder_jacobian: IMat,
}

impl Step {
    /// `Σ_{k<q} Dx_k(H) τ^k`: the Jacobian of the Taylor polynomial over the set's hull.
    pub(super) fn polynomial_jacobian(&self, tau: I) -> IMat {
        self.hull.jacobian_at(tau)
    }

    /// The flow Jacobian `Σ_{k<q} Dx_k(H) τ^k + Dx_q(U) W_U τ^q` over the set, for
    /// `τ ⊆ [0, h]` (rows: the state; columns: the set's coordinates).
    pub(crate) fn flow_jacobian(&self, tau: I) -> IMat {
        let q = self.hull.partials.len();
        let tauq = (0..q).fold(I::point(1.0), |a, _| a * tau);
        let mut jac = self.polynomial_jacobian(tau);
        for (row, rem) in jac.iter_mut().zip(&self.remainder_jacobian) {
            for (e, &r) in row.iter_mut().zip(rem) {
                *e += r * tauq;
            }
        }
        jac
    }

    /// The matrix `J` of the mean value form `x(τ) ∈ T(x̂, τ) + x_p(U) τ^p + J B r`: at the
    /// full order the Jacobian of the Taylor polynomial (its own mean value theorem), below it
    /// the flow Jacobian (the flow's).
    pub(crate) fn set_jacobian(&self, tau: I) -> IMat {
        if self.full_order {
            self.polynomial_jacobian(tau)
        } else {
            self.flow_jacobian(tau)
        }
    }
}

impl PoincareMap<'_> {
    /// A validated step of length `h` from the set `c + B r` (hull `hull`): the a-priori box
    /// `U` of the solutions over `[0, h]` (Taylor order `p`) and the a-priori box `W_U` of
    /// their flow Jacobian (order [`Self::jacobian_order`]), with the series the set's
    /// propagation needs.
    pub(crate) fn step(&self, c: &[I], hull: &[I], h: f64, c1: bool) -> Result<Step, MapFailure> {
        let p = self.settings.order;
        let q = self.jacobian_order(c1, c.len() > self.tapes.dim());
        let n = self.tapes.dim();
        let na = c.len();
        let tapes = self.tapes;
        // Over the hull, the continued parameter ranges over the set's last component.
        let p_hull = if na > n {
            self.params_at(hull[n])
        } else {
            self.params.clone()
        };
        let span = I::new(0.0, h).expect("h ≥ 0");
        let power = |k: usize| (0..k).fold(I::point(1.0), |a, _| a * span);
        let with_partials = |x: &[I], order: usize| {
            derivative_series(tapes, &p_hull, self.continued, &x[..n], na, order)
        };
        let p_centre = if na > n {
            self.params_at(c[n])
        } else {
            self.params.clone()
        };
        let needs_w = c1 || q < p;
        // Two independent halves: the series with derivatives over the hull and the centre's
        // series; and the a-priori box with, where `W_U` is needed, the derivatives' remainder
        // coefficient over it.
        let with_derivatives = || {
            (
                with_partials(hull, q),
                series(tapes, &p_centre, &c[..n], p - 1),
            )
        };
        // `hull_values`: the values over the hull to the Taylor order, if already known.
        let apriori = |hull_values: Option<Vec<Vec<I>>>| -> Option<APriori> {
            let hull_values = hull_values.unwrap_or_else(|| series(tapes, &p_hull, &hull[..n], p));
            let base = horner(&hull_values[..p], p, &span);
            // A-priori box by inflation: U ⊇ base + x_p(U)[0,h]^p.
            let spanp = power(p);
            let (u, remainder) = match self.settings.stepping {
                Stepping::Retried => {
                    let u = validate(&base, |u| {
                        let rem = series(tapes, &p_hull, u, p).swap_remove(p);
                        base.iter()
                            .zip(&rem)
                            .map(|(&b, &r)| b + r * spanp)
                            .collect()
                    })?;
                    let remainder = series(tapes, &p_hull, &u, p).swap_remove(p);
                    (u, remainder)
                }
                Stepping::Predicted => {
                    // From a first guess that adds the remainder estimated over the hull with
                    // a generous slack (tiny next to the box itself), so that the first
                    // inclusion test succeeds in most steps.
                    let start: Vec<I> = base
                        .iter()
                        .zip(&hull_values[p])
                        .map(|(&b, &r)| {
                            let slack = 1e3 * (r * spanp).mag() + 1e-9 * b.wid() + 1e-14 * b.mag();
                            b.inflate(slack + 1e-300, 0.0)
                        })
                        .collect();
                    apriori_box(&start, |u| {
                        let rem = series(tapes, &p_hull, u, p).swap_remove(p);
                        let image = base.iter().zip(&rem).map(|(&b, &r)| b + r * spanp);
                        (image.collect(), rem)
                    })?
                }
            };
            let at_u = needs_w.then(|| with_partials(&u, q).partials.swap_remove(q));
            Some((remainder, at_u))
        };
        // For states of dimension 4 and more the halves run on two threads (rayon's pool);
        // below, a step is too short to repay the hand-over, and at the full Jacobian order the
        // hull's values are the duals' own (the same operations), not a second series.
        let ((hull_series, centre), apriori) = if n >= 4 {
            rayon::join(with_derivatives, || apriori(None))
        } else {
            let first = with_derivatives();
            let values = (q == p).then(|| first.0.values.clone());
            (first, apriori(values))
        };
        let Some((remainder, at_u)) = apriori else {
            return fail(format!("no a-priori enclosure for a step of {h:e}"));
        };
        // The variational part: W_U ⊇ Σ_{k<q} Dx_k(H)[0,h]^k + Dx_q(U) W_U [0,h]^q, the same
        // criterion for the augmented system (x, Dφ).
        // In the set's coordinates z = (x, γ): the γ row of the flow Jacobian is (0, …, 0, 1).
        let Some(at_u) = at_u else {
            // The polynomial's own Jacobian serves the mean value form; no W_U is needed.
            return Ok(Step {
                h,
                centre,
                hull: hull_series.truncated(q),
                full_order: true,
                remainder,
                remainder_jacobian: vec![vec![I::entire(); na]; n],
            });
        };
        let dxq: IMat = at_u;
        let hull_series = hull_series.truncated(q);
        let base_jacobian = hull_series.jacobian_at(span);
        let identity_row = |i: usize| -> Vec<I> {
            (0..na)
                .map(|k| I::point(if i == k { 1.0 } else { 0.0 }))
                .collect()
        };
        let base_w: Vec<I> = (0..na)
            .flat_map(|i| {
                if i < n {
                    base_jacobian[i].clone()
                } else {
                    identity_row(i)
                }
            })
            .collect();
        let as_mat = |flat: &[I]| -> IMat { flat.chunks(na).map(<[I]>::to_vec).collect() };
        let spanq = power(q);
        let Some(w) = validate(&base_w, |w| {
            let prod = mat_mul(&dxq, &as_mat(w)).concat();
            base_w
                .iter()
                .enumerate()
                .map(|(idx, &b)| {
                    if idx < n * na {
                        b + prod[idx] * spanq
                    } else {
                        b
                    }
                })
                .collect()
        }) else {
            return fail(format!(
                "no a-priori enclosure of the flow Jacobian for a step of {h:e}"
            ));
        };
        let remainder_jacobian = mat_mul(&dxq, &as_mat(&w));
        Ok(Step {
            h,
            centre,
            hull: hull_series,
            full_order: q == p,
            remainder,
            remainder_jacobian,
        })
    }

    /// `x(τ) ⊆ T(c, τ) + x_p(U) τ^p + J(τ) B r` for `τ ⊆ [0, h]` ([`Step::set_jacobian`]), and
    /// the flow Jacobian over the set ([`Step::flow_jacobian`]).
    pub(crate) fn at(&self, st: &Step, tau: I, b: &DMatrix<f64>, r: &[I]) -> (Vec<I>, IMat) {
        let (x, flow_jac, _, _) = self.at_parts(st, tau, b, r);
        (x, flow_jac)
    }

    /// As [`Self::at`], also returning the centre part `T(c, τ) + x_p(U) τ^p` and `J(τ) B`,
    /// for mean-value forms over the set.
    pub(super) fn at_parts(
        &self,
        st: &Step,
        tau: I,
        b: &DMatrix<f64>,
        r: &[I],
    ) -> (Vec<I>, IMat, Vec<I>, IMat) {
        let p = self.settings.order;
        let n = self.tapes.dim();
        let taup = (0..p).fold(I::point(1.0), |a, _| a * tau);
        let mut xc = horner(&st.centre, p, &tau);
        for i in 0..n {
            xc[i] += st.remainder[i] * taup;
        }
        let jb = mat_mul(&st.set_jacobian(tau), &point_mat(b));
        let flow_jac = st.flow_jacobian(tau);
        let jbr = mat_vec(&jb, r);
        let x: Vec<I> = (0..n).map(|i| xc[i] + jbr[i]).collect();
        (x, flow_jac, xc, jb)
    }

    /// `g(x(τ))` over the set by the mean value form `g(x_c) + (∇g(x(τ)) J B) r`, intersected
    /// with the direct enclosure: the row `∇g J B` is formed before it meets `r`, so the set is
    /// not wrapped into a box first.
    pub(super) fn section_over(
        &self,
        st: &Step,
        tau: I,
        b: &DMatrix<f64>,
        r: &[I],
    ) -> Result<I, MapFailure> {
        let t = self.tapes;
        let (x, _, xc, jb) = self.at_parts(st, tau, b, r);
        let direct = eval(&t.section, &self.params, &x)[0];
        let (_, grad) = eval_jacobian(&t.section, &self.params, &x);
        let row: Vec<I> = (0..r.len())
            .map(|k| (0..xc.len()).fold(I::point(0.0), |s, i| s + grad[0][i] * jb[i][k]))
            .collect();
        let g_c = eval(&t.section, &self.params, &xc)[0];
        let mv = row.iter().zip(r).fold(g_c, |s, (&a, &b)| s + a * b);
        meet(mv, direct, "g on the set")
    }

    /// Whether no zero of the section that counts lies in the enclosure `x`.
    pub(super) fn no_counting_zero(&self, x: &[I]) -> bool {
        let g = eval(&self.tapes.section, &self.params, x)[0];
        if g.sup() < 0.0 {
            return true;
        }
        let rule = eval(&self.tapes.rule, &self.params, x);
        rule.iter().any(|q| q.sup() <= 0.0)
    }

    /// No counting zero for `τ ∈ [a, b]`, by splitting the time interval (up to `depth` halvings).
    pub(super) fn clear_over(
        &self,
        st: &Step,
        (a, b): (f64, f64),
        basis: &DMatrix<f64>,
        r: &[I],
        depth: u32,
    ) -> bool {
        let tau = I::new(a, b).expect("a ≤ b");
        let (x, _) = self.at(st, tau, basis, r);
        if self.no_counting_zero(&x) {
            return true;
        }
        if depth == 0 {
            return false;
        }
        let m = 0.5 * (a + b);
        self.clear_over(st, (a, m), basis, r, depth - 1)
            && self.clear_over(st, (m, b), basis, r, depth - 1)
    }
}
