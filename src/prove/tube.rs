//! A fixed point over a parameter interval, proved in a **tube** that follows the branch, with
//! second-order enclosures from the first-derivative model ([`crate::models::second_order`]).
//!
//! For `γ ∈ Γ = γ̂ + Δ`, the tube is `T(γ) = m + v (γ − γ̂) + Y`: `m`, `v` (the branch's point and
//! slope at `γ̂`) are steering doubles and `Y` is a box of offsets around 0. With
//! `G(y, γ) = F(m + v(γ − γ̂) + y, γ)` and `F(u) = P(u) − u`, the parametric Krawczyk operator
//!
//! ```text
//! K(Y) = −C G(0, Γ) + (I − C DF(T)) Y
//! ```
//!
//! proves, when `K(Y) ⊆ int Y`, that for **every** `γ ∈ Γ` the map has exactly one fixed point
//! in `T(γ)`, and that it lies in `m + v(γ − γ̂) + K(Y)` (Krawczyk for each `γ`, with enclosures
//! valid for all of them). The enclosures are Taylor forms around `(m, γ̂)`, the point one from a
//! C¹ enclosure at `(m, γ̂)` and the second derivatives `H` over the tube's hull `X × Γ`:
//! - `G(0, Γ) ⊆ F(m, γ̂) + (DF v + ∂F/∂γ)(m, γ̂) Δ + ½ D²F(X, Γ)[(v, 1), (v, 1)] Δ²`;
//! - `DF(T) ⊆ DF(m, γ̂) + (H v + ∂DF/∂γ)(X, Γ) Δ + H(X, Γ) Y` (a path from `(m, γ̂)` to a point of
//!   the tube stays in the tube, as `Y` is a box around 0).
//!
//! The stability quantities `φ(DP)` (trace, determinant, `1 ± tr + det`) are enclosed by the
//! mean-value form along the same paths, `φ(DP(m, γ̂)) + Σ ∂φ(DP(T)) (S Δ + H K(Y))`, so that
//! their enclosure shrinks with the segment like the branch's own variation rather than with the
//! hull's width. `m`, `v`, `C` and `γ̂` steer; any values give a valid proof.

use crate::arith::interval::Interval as I;
use crate::flow::poincare::{meet, MapFailure, MapSettings, PoincareMap};
use crate::models::model::ModelTapes;
use crate::prove::fixed_point::{stability_from, StabilityProof};
use nalgebra::DMatrix;

/// A tube proof over one parameter interval.
#[derive(Clone, Debug)]
pub struct TubeProof {
    /// `γ̂`, the double the Taylor forms are centred on (steering, inside the interval).
    pub centre: f64,
    /// The branch's point at `γ̂` (steering).
    pub m: Vec<f64>,
    /// The branch's slope (steering).
    pub v: Vec<f64>,
    /// The offset box `Y`.
    pub y: Vec<I>,
    /// `K(Y)`; inside `int Y` when `unique`.
    pub k: Vec<I>,
    /// Whether `K(Y) ⊆ int Y`.
    pub unique: bool,
    /// The tube's hull `X = m + v Δ + Y`.
    pub hull: Vec<I>,
    /// The return time over the hull.
    pub time: I,
    /// The stability verdict over the segment, from mean-value enclosures.
    pub stability: StabilityProof,
    /// `‖I − C DF(T)‖∞` (a record).
    pub contraction: f64,
}

/// The model's two validated maps.
pub struct TubeMaps<'a> {
    /// The model.
    pub base: &'a ModelTapes,
    /// Its first-derivative model, differentiated in the continued parameter.
    pub second: &'a ModelTapes,
    /// The parameters; entry `index` is replaced by the segment.
    pub params: Vec<I>,
    /// The continued parameter.
    pub index: usize,
    /// The integrator's settings.
    pub settings: MapSettings,
}

impl TubeMaps<'_> {
    fn with(&self, value: I) -> Vec<I> {
        let mut p = self.params.clone();
        p[self.index] = value;
        p
    }

    /// The branch's point and slope near `centre` (doubles, steering): Newton from `guess`, then
    /// `v = −(DP − I)⁻¹ ∂P/∂γ` from the C¹ enclosure's midpoints.
    ///
    /// # Errors
    /// Newton diverges or the map fails at the point.
    pub fn steer(&self, centre: f64, guess: &[f64]) -> Result<(Vec<f64>, Vec<f64>), MapFailure> {
        let map = PoincareMap::new(self.base, self.with(I::point(centre)), self.settings)
            .continuing(self.index);
        let m = crate::prove::fixed_point::search(&map, guess)?.point;
        let mi: Vec<I> = m.iter().map(|&v| I::point(v)).collect();
        let e = map.enclose(&mi, true)?;
        let (Some(dp), Some(dg)) = (e.jacobian, e.param_jacobian) else {
            return Err(MapFailure("no derivative at the branch point".into()));
        };
        let k = m.len();
        let a = DMatrix::from_fn(k, k, |i, j| dp[i][j].mid() - if i == j { 1.0 } else { 0.0 });
        let inv = a
            .try_inverse()
            .ok_or_else(|| MapFailure("DF is singular on the branch".into()))?;
        let v = (0..k)
            .map(|i| -(0..k).map(|j| inv[(i, j)] * dg[j].mid()).sum::<f64>())
            .collect();
        Ok((m, v))
    }

    /// The parametric Krawczyk test on `[lo, hi]` with the tube `(m, v, Y)`.
    ///
    /// # Errors
    /// A map failure (section not reached, not transversal, …), or a steering point outside the
    /// segment.
    pub fn krawczyk(
        &self,
        (lo, hi): (f64, f64),
        centre: f64,
        m: &[f64],
        v: &[f64],
        y: &[I],
    ) -> Result<TubeProof, MapFailure> {
        let k = m.len();
        let cols = k + 1;
        let range = I::new(lo, hi).ok_or_else(|| MapFailure("not an interval".into()))?;
        if !range.contains(centre) || v.len() != k || y.len() != k {
            return Err(MapFailure(
                "the tube's centre must lie in its segment, with one slope and offset per unknown"
                    .into(),
            ));
        }
        if !y.iter().all(|b| b.contains(0.0)) {
            return Err(MapFailure("the offset box must contain 0".into()));
        }
        let delta = range - I::point(centre);
        let vi: Vec<I> = v.iter().map(|&x| I::point(x)).collect();
        let hull: Vec<I> = (0..k)
            .map(|l| I::point(m[l]) + vi[l] * delta + y[l])
            .collect();
        // At the centre: F, DF and ∂F/∂γ.
        let point = PoincareMap::new(self.base, self.with(I::point(centre)), self.settings)
            .continuing(self.index);
        let mi: Vec<I> = m.iter().map(|&x| I::point(x)).collect();
        let at = point.enclose(&mi, true)?;
        let (Some(dp0), Some(dg0)) = (at.jacobian.clone(), at.param_jacobian.clone()) else {
            return Err(MapFailure("no derivative at the centre".into()));
        };
        let f0: Vec<I> = (0..k).map(|i| at.unknowns[i] - mi[i]).collect();
        // Over the hull: the second derivatives.
        let second =
            PoincareMap::new(self.second, self.with(range), self.settings).continuing(self.index);
        let mut seed = hull.clone();
        for a in 0..k {
            seed.extend((0..cols).map(|j| I::point(if a == j { 1.0 } else { 0.0 })));
        }
        let over = second.enclose(&seed, true)?;
        let (Some(j2), Some(p2)) = (over.jacobian, over.param_jacobian) else {
            return Err(MapFailure("no second derivative over the hull".into()));
        };
        let row = |a: usize, j: usize| k + a * cols + j;
        // H[a][j][l] = ∂²P_a/∂u_j∂u_l; Hg[a][j] = ∂²P_a/∂u_j∂γ (two enclosures, intersected);
        // Hgg[a] = ∂²P_a/∂γ².
        // The two enclosures of each mixed partial must meet (checked once, up front), so the
        // fallbacks below are never taken.
        for a in 0..k {
            for j in 0..k {
                for l in 0..k {
                    meet(j2[row(a, j)][l], j2[row(a, l)][j], "a second derivative")?;
                }
                meet(p2[row(a, j)], j2[row(a, k)][j], "a second derivative")?;
            }
        }
        let h = |a: usize, j: usize, l: usize| {
            let x = j2[row(a, j)][l];
            x.intersect(j2[row(a, l)][j]).unwrap_or(x)
        };
        let hg = |a: usize, j: usize| {
            let x = p2[row(a, j)];
            x.intersect(j2[row(a, k)][j]).unwrap_or(x)
        };
        let hgg = |a: usize| p2[row(a, k)];
        let zero = I::point(0.0);
        let half = I::point(0.5);
        // S[a][j] = Σ_l H[a][j][l] v_l + Hg[a][j]: the derivative of DP along the tube.
        let s: Vec<Vec<I>> = (0..k)
            .map(|a| {
                (0..k)
                    .map(|j| (0..k).fold(hg(a, j), |acc, l| acc + h(a, j, l) * vi[l]))
                    .collect()
            })
            .collect();
        // DP over the tube with offsets `off`.
        let dp_over = |off: &[I]| -> Vec<Vec<I>> {
            (0..k)
                .map(|a| {
                    (0..k)
                        .map(|j| {
                            let lin = (0..k).fold(zero, |acc, l| acc + h(a, j, l) * off[l]);
                            dp0[a][j] + s[a][j] * delta + lin
                        })
                        .collect()
                })
                .collect()
        };
        let dp_t = dp_over(y);
        // G(0, Γ) = F0 + L Δ + ½ Q Δ².
        let l1: Vec<I> = (0..k)
            .map(|a| (0..k).fold(dg0[a] - vi[a], |acc, j| acc + dp0[a][j] * vi[j]))
            .collect();
        let q2: Vec<I> = (0..k)
            .map(|a| {
                let mut acc = hgg(a);
                for j in 0..k {
                    acc += I::point(2.0) * hg(a, j) * vi[j];
                    for l in 0..k {
                        acc += h(a, j, l) * vi[j] * vi[l];
                    }
                }
                acc
            })
            .collect();
        let d2 = delta.sqr();
        // C: the inverse of mid DF(T) (steering).
        let mid = DMatrix::from_fn(k, k, |i, j| {
            dp_t[i][j].mid() - if i == j { 1.0 } else { 0.0 }
        });
        let c = mid
            .try_inverse()
            .ok_or_else(|| MapFailure("DF over the tube is singular at its midpoint".into()))?;
        let ci = |i: usize, j: usize| I::point(c[(i, j)]);
        let mut kk = Vec::with_capacity(k);
        let mut contraction = 0.0f64;
        for i in 0..k {
            let (mut cf, mut cl, mut cq) = (zero, zero, zero);
            for j in 0..k {
                cf += ci(i, j) * f0[j];
                cl += ci(i, j) * l1[j];
                cq += ci(i, j) * q2[j];
            }
            let mut acc = -(cf + cl * delta + half * cq * d2);
            let mut row_norm = zero;
            for j in 0..k {
                let mut e = I::point(if i == j { 1.0 } else { 0.0 });
                for l in 0..k {
                    let df = dp_t[l][j] - I::point(if l == j { 1.0 } else { 0.0 });
                    e -= ci(i, l) * df;
                }
                row_norm += I::point(e.mag());
                acc += e * y[j];
            }
            contraction = contraction.max(row_norm.sup());
            kk.push(acc);
        }
        let unique = kk.iter().zip(y).all(|(a, b)| a.interior(*b));
        // Stability: mean-value forms along the paths to the fixed points, which lie in
        // m + vΔ + K(Y).
        let kbox: Vec<I> = kk
            .iter()
            .zip(y)
            .map(|(a, b)| a.intersect(*b).unwrap_or(*b))
            .collect();
        let stab = mean_value_stability(&dp0, &dp_t, &s, &|a, j, l| h(a, j, l), delta, &kbox)?;
        Ok(TubeProof {
            centre,
            m: m.to_vec(),
            v: v.to_vec(),
            y: y.to_vec(),
            k: kk,
            unique,
            hull,
            time: over.time,
            stability: stab,
            contraction,
        })
    }
}

/// `φ(A1) ∈ φ(A0) + Σ_aj ∂φ/∂A_aj(A_T) (S_aj Δ + Σ_l H_ajl K_l)` for the trace, determinant and
/// `1 ± tr + det`, intersected with their direct enclosures over `DP(m + vΔ + K)`.
fn mean_value_stability(
    dp0: &[Vec<I>],
    dp_t: &[Vec<I>],
    s: &[Vec<I>],
    h: &dyn Fn(usize, usize, usize) -> I,
    delta: I,
    kbox: &[I],
) -> Result<StabilityProof, MapFailure> {
    let k = dp0.len();
    let zero = I::point(0.0);
    let one = I::point(1.0);
    // D_aj = S_aj Δ + Σ_l H_ajl K_l, kept as its two parts so that Δ multiplies a sum.
    let lin = |a: usize, j: usize| (0..k).fold(zero, |acc, l| acc + h(a, j, l) * kbox[l]);
    // φ given by its value at A0 and its gradient over A_T.
    let form = |value: I, grad: &dyn Fn(usize, usize) -> I| {
        let (mut along, mut across) = (zero, zero);
        for a in 0..k {
            for j in 0..k {
                let g = grad(a, j);
                along += g * s[a][j];
                across += g * lin(a, j);
            }
        }
        value + along * delta + across
    };
    let direct = {
        let a1: Vec<Vec<I>> = (0..k)
            .map(|a| {
                (0..k)
                    .map(|j| dp0[a][j] + s[a][j] * delta + lin(a, j))
                    .collect()
            })
            .collect();
        crate::prove::fixed_point::stability(&a1)
    };
    // Both forms enclose the same numbers over the tube's fixed points: they meet.
    let meet = |x: I, y: I| meet(x, y, "a multiplier's polynomial");
    Ok(match k {
        1 => {
            let l = meet(form(dp0[0][0], &|_, _| one), direct.trace)?;
            stability_from(l, l, one + l, one - l, 1)
        }
        2 => {
            let id = |a: usize, j: usize| if a == j { one } else { zero };
            // ∂det/∂A: the cofactors.
            let cof = |a: usize, j: usize| match (a, j) {
                (0, 0) => dp_t[1][1],
                (1, 1) => dp_t[0][0],
                (0, 1) => -dp_t[1][0],
                _ => -dp_t[0][1],
            };
            let tr0 = dp0[0][0] + dp0[1][1];
            let det0 = dp0[0][0] * dp0[1][1] - dp0[0][1] * dp0[1][0];
            let tr = meet(form(tr0, &id), direct.trace)?;
            let det = meet(form(det0, &cof), direct.determinant)?;
            let pm1 = meet(
                form(one + tr0 + det0, &|a, j| id(a, j) + cof(a, j)),
                direct.char_at_minus_one,
            )?;
            let p1 = meet(
                form(one - tr0 + det0, &|a, j| cof(a, j) - id(a, j)),
                direct.char_at_one,
            )?;
            stability_from(tr, det, pm1, p1, 2)
        }
        _ => direct,
    })
}
