//! The last step of the map: the crossing time interval (one zero of `g`, transversal, counting),
//! narrowed by interval Newton, the crossing state, the reset, the unknowns and the derivative
//! `DP = (I − f ∇gᵀ / (∇g·f)) V(T)`.

use super::*;

impl PoincareMap<'_> {
    /// The last step: the crossing time interval, the crossing state and its derivative.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn resolve(
        &self,
        st: &Step,
        tc: f64,
        basis: &DMatrix<f64>,
        r: &[I],
        v: &JacobianSet,
        time: I,
        c1: bool,
        (steps, split_steps, step_tries): (usize, usize, usize),
        m: usize,
        mut along: Option<Along>,
    ) -> Result<MapEnclosure, MapFailure> {
        let t = self.tapes;
        let n = t.dim();
        let g_at = |tau: I| self.section_over(st, tau, basis, r);
        let slope_over = |tt: I| -> (Vec<I>, I) {
            let (xt, _) = self.at(st, tt, basis, r);
            let (_, grad) = eval_jacobian(&t.section, &self.params, &xt);
            let f = eval(&t.field, &self.params, &xt);
            let slope = grad[0]
                .iter()
                .zip(&f)
                .fold(I::point(0.0), |s, (&a, &b)| s + a * b);
            (xt, slope)
        };
        // A time interval T = [lo, hi] around the predicted crossing with g(lo) < 0 < g(hi),
        // ∇g·f > 0 and the counting rule positive over x(T), and no counting zero before it:
        // then every solution has exactly one zero in T, and it is the first that counts.
        let mut found = None;
        let mut reasons = Vec::new();
        // Windows around tc relative to it, then (for wide sets, whose g is wide at tc) wider
        // ones relative to the step, clipped to it.
        let windows = [1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8]
            .map(|frac| (tc - frac * tc, tc + frac * tc))
            .into_iter()
            .chain([0.03, 0.1, 0.3].map(|frac| {
                let d = frac * st.h;
                (
                    (tc - d).max(0.05 * tc),
                    (tc + d).min(tc + 0.95 * (st.h - tc)),
                )
            }));
        for (lo, hi) in windows {
            let delta = 0.5 * (hi - lo);
            if lo <= 0.0 || hi >= st.h || lo >= hi {
                continue;
            }
            let (g_lo, g_hi) = (g_at(I::point(lo))?, g_at(I::point(hi))?);
            if g_lo.sup() >= 0.0 || g_hi.inf() <= 0.0 {
                reasons.push(format!(
                    "±{delta:.1e}: the sign of g is not certain at the ends (g ∈ {g_lo} and {g_hi})"
                ));
                continue;
            }
            let tt = I::new(lo, hi).expect("lo < hi");
            let (xt, slope) = slope_over(tt);
            if slope.inf() <= 0.0 {
                reasons.push(format!(
                    "±{delta:.1e}: ∇g·f ∈ {slope} is not certainly positive"
                ));
                continue;
            }
            let rule = eval(&t.rule, &self.params, &xt);
            if rule.iter().any(|q| q.inf() <= 0.0) {
                reasons.push(format!("±{delta:.1e}: the counting rule is not certain"));
                continue;
            }
            let from = (self.settings.min_time - time.sup()).max(0.0);
            if (time + I::point(lo)).inf() < self.settings.min_time {
                reasons.push(format!(
                    "±{delta:.1e}: the crossing may come before min_time"
                ));
                continue;
            }
            if !self.clear_over(st, (from.min(lo), lo), basis, r, 10) {
                reasons.push(format!(
                    "±{delta:.1e}: a zero that may count is not excluded before"
                ));
                continue;
            }
            found = Some(tt);
            break;
        }
        let Some(mut tt) = found else {
            return fail(format!(
                "the crossing near t ≈ {:.9} is not proved: {}",
                time.mid() + tc,
                reasons.join("; ")
            ));
        };
        // Interval Newton: t* ∈ t_m − g(x(t_m)) / (∇g·f)(T).
        for _ in 0..12 {
            let (_, slope) = slope_over(tt);
            let tm = I::point(tt.mid());
            let newton = tm - g_at(tm)? / slope;
            match newton.intersect(tt) {
                Some(x) if x.wid() < 0.9 * tt.wid() => tt = x,
                Some(x) => {
                    tt = x;
                    break;
                }
                None => return fail("interval Newton found no crossing (inconsistent)"),
            }
        }
        // x* ∈ x(t_m) + f(x(T)) (T − t_m).
        let tm = I::point(tt.mid());
        let (xm, _, xc, jb) = self.at_parts(st, tm, basis, r);
        let (xt, jac_t) = self.at(st, tt, basis, r);
        let f_t = eval(&t.field, &self.params, &xt);
        // With t* − t_m = −g(x(t_m))/s (s = ∇g·f at an intermediate time, in `slope_t`) and
        // x(t_m) = x_c + J B r: x* = x_c − f g(x_c)/s + (J B − f (∇g J B)/s) r, each factor
        // enclosed, the matrix formed before it meets r.
        let (_, slope_t) = slope_over(tt);
        let (_, grad_m) = eval_jacobian(&t.section, &self.params, &xm);
        let g_c = eval(&t.section, &self.params, &xc)[0];
        let row: Vec<I> = (0..r.len())
            .map(|k| (0..n).fold(I::point(0.0), |s, i| s + grad_m[0][i] * jb[i][k]))
            .collect();
        let crossing: Vec<I> = (0..n)
            .map(|i| {
                let shift = f_t[i] / slope_t;
                let coeffs: Vec<I> = (0..r.len()).map(|k| jb[i][k] - shift * row[k]).collect();
                let mv = coeffs
                    .iter()
                    .zip(r)
                    .fold(xc[i] - shift * g_c, |s, (&a, &b)| s + a * b);
                let a = xm[i] + f_t[i] * (tt - tm);
                meet(
                    mv,
                    meet(a, xt[i], "the crossing point")?,
                    "the crossing point",
                )
            })
            .collect::<Result<_, _>>()?;
        // f and ∇g at the crossing point itself (not over the whole of x(T)).
        let f_c = eval(&t.field, &self.params, &crossing);
        let (_, grad) = eval_jacobian(&t.section, &self.params, &crossing);
        let slope = grad[0]
            .iter()
            .zip(&f_c)
            .fold(I::point(0.0), |s, (&a, &b)| s + a * b);
        if slope.inf() <= 0.0 {
            return fail(format!(
                "the crossing is not certainly transversal: ∇g·f ∈ {slope}"
            ));
        }
        let k = self.continued;
        let na = n + usize::from(k.is_some());
        let (after_reset, mut dreset) = eval_jacobian_with(&t.reset, &self.params, &crossing, k);
        let (unknowns, dunchart) = eval_jacobian_with(&t.unchart, &self.params, &after_reset, k);
        let e_last: Vec<I> = (0..na)
            .map(|i| I::point(if i + 1 == na { 1.0 } else { 0.0 }))
            .collect();
        let (jacobian, param_jacobian, time_gradient) = if c1 {
            // In z = (x, γ): DP = (I − f ∇gᵀ / (∇g·f)) V(T), with f_γ = 0.
            let mut jac_z = jac_t.clone();
            let (_, grad_z) = eval_jacobian_with(&t.section, &self.params, &crossing, k);
            if k.is_some() {
                jac_z.push(e_last.clone());
                dreset.push(e_last.clone());
            }
            let vt = v.left(&jac_z)?;
            let f_z = |i: usize| if i < n { f_c[i] } else { I::point(0.0) };
            let proj: IMat = (0..na)
                .map(|i| {
                    (0..na)
                        .map(|j| {
                            let id = if i == j { 1.0 } else { 0.0 };
                            I::point(id) - f_z(i) * grad_z[0][j] / slope
                        })
                        .collect()
                })
                .collect();
            let dp = mat_mul(&proj, &vt);
            let d = mat_mul(&dunchart, &mat_mul(&dreset, &dp));
            debug_assert_eq!(d.len(), m);
            let jac: IMat = d.iter().map(|row| row[..m].to_vec()).collect();
            let col = k.map(|_| d.iter().map(|row| row[m]).collect());
            // τ(u) solves g(φ(τ, chart(u))) = 0: ∇τ = −∇g · V / (∇g · f), all at the crossing.
            let grad_t: Vec<I> = (0..m)
                .map(|j| {
                    let dg = (0..na).fold(I::point(0.0), |s, i| s + grad_z[0][i] * vt[i][j]);
                    -(dg / slope)
                })
                .collect();
            (Some(jac), col, Some(grad_t))
        } else {
            (None, None, None)
        };
        if let Some(along) = along.as_mut() {
            // The last step up to the crossing: certainly on the segment until the crossing
            // time's lower end, covering it until the upper end; then the crossing point.
            self.note_along(along, st, (0.0, tt.inf()), time, true, basis, r);
            self.note_along(along, st, (tt.inf(), tt.sup()), time, false, basis, r);
            let values = eval(&t.condition_values, &self.params, &crossing);
            along.point(time + tt, values);
        }
        Ok(MapEnclosure {
            along_sets: along.as_ref().map(Along::sets).unwrap_or_default(),
            along: along
                .map(|a| a.bounds(&self.quantities()))
                .unwrap_or_default(),
            time: time + tt,
            crossing,
            after_reset,
            unknowns,
            transversality: slope,
            rule: eval(&t.rule, &self.params, &xt),
            jacobian,
            param_jacobian,
            time_gradient,
            steps,
            split_steps,
            step_tries,
        })
    }
}
