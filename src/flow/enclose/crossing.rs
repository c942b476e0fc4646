//! The engine's last step: the crossing of θ1 = 0 over the set (transversality, existence, the
//! affine section), `H` and `DH` there, and the second-order section of a continuation's tube.

use super::*;

impl<D: Dynamics> FlowEncloser<'_, D> {
    /// Try to prove the crossing within a step of the centre's predicted crossing offset
    /// `s_cross`, and evaluate H (and DH) there.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn crossing_step(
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
pub(super) struct SetAt<'s> {
    ys: &'s IVec,
    a: &'s IMat,
    ak: &'s IVec,
    ak2: &'s IVec,
}

/// What [`FlowEncloser::section_values`] proves about one set at the section.
pub(super) struct SectionValues {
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
pub(super) enum CrossingFallback {
    /// Take a shorter ordinary step first.
    Shorten,
    Fail(EncloseError),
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
