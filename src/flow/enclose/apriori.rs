//! The engine's step internals: the Taylor series over the set's hull (with the Jacobians and
//! parameter derivatives the mean-value form needs) and the step's proved a-priori enclosure.

use super::*;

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

impl<D: Dynamics> FlowEncloser<'_, D> {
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
    pub(super) fn split_order(&self, q: usize) -> usize {
        self.settings.split_jacobian_order.unwrap_or(q).clamp(1, q)
    }

    /// `J0(s) + J1(s) Δ`'s two parts at `s` (with the variational remainder in `J0`).
    ///
    /// Coefficient by coefficient, `V_[i](x, κ) ∈ V_[i](c + B r, κ0) + D_(b,1)V_[i] Δ` for
    /// `i ≤` [`Self::split_order`] (mean value along the generator), and `V_[i]` over the hull
    /// and the parameter interval above it; then `s^{q+1} V_[q+1](Y, W)`.
    pub(super) fn split_jacobian_at(
        &self,
        hs: &HullSeries,
        ap: &APriori,
        s: I,
    ) -> Option<(IMat, IMat)> {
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
    pub(super) fn ksecond_poly(k2: &StateSeries<Dual<Dual<I, 1>, 1>>, t: I, q: usize) -> IVec {
        let mut v: IVec = std::array::from_fn(|i| k2.coef[q][i].d[0].d[0]);
        for k in (0..q).rev() {
            for (i, e) in v.iter_mut().enumerate() {
                *e = *e * t + k2.coef[k][i].d[0].d[0];
            }
        }
        v
    }

    /// `Σ_{i≤q} ∂x_[i]/∂κ t^i`: the parameter derivative of the Taylor polynomial at fixed state.
    pub(super) fn kcol_poly(kjac: &StateSeries<Dual<I, 1>>, t: I, q: usize) -> IVec {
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
}
