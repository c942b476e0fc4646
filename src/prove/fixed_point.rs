//! Periodic orbits of any model ([`crate::models::model`]) as zeros of `F(u) = P(u) − u`: a
//! double-precision Newton search, the Krawczyk operator in any dimension, and the stability
//! verdict from an enclosure of `DP` over the isolating box.
//!
//! **Krawczyk** (Krawczyk 1969; Moore, Kearfott & Cloud 2009, §8.2): with `m ∈ X`, `C` any
//! matrix, `K(X) = m − C F(m) + (I − C DF(X))(X − m)`. If `K(X) ⊆ int X`, `F` has exactly one
//! zero in `X` (and it lies in `K(X)`). `m` and `C` are steering: any choice gives a valid proof.
//!
//! **Stability** of a fixed point of a map with `DP` enclosed over `X` (which contains the fixed
//! point): for a 2 × 2 map with trace `τ` and determinant `δ`, both eigenvalues lie inside the
//! unit circle iff `|δ| < 1` and `|τ| < 1 + δ` (the Jury conditions), and an eigenvalue lies
//! outside if `p(1) = 1 − τ + δ < 0`, `p(−1) = 1 + τ + δ < 0` or `|δ| > 1`; for a 1 × 1 map the
//! multiplier is `DP` itself.

use crate::arith::interval::Interval as I;
use crate::arith::mp_interval::{with_precision, MpInterval};
use crate::arith::scalar::Scalar;
use crate::flow::poincare::{meet, MapEnclosure, MapFailure, PoincareMap};
use crate::flow::poincare_mp::{enclose_mp, from_interval, to_interval};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// The stability verdict of a fixed point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Stability {
    /// Every multiplier certainly inside the unit circle.
    #[serde(rename = "asymptotically stable")]
    AsymptoticallyStable,
    /// A multiplier certainly outside the unit circle.
    #[serde(rename = "unstable")]
    Unstable,
    /// Neither is proved.
    #[serde(rename = "undecided")]
    Undecided,
}

impl std::fmt::Display for Stability {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Stability::AsymptoticallyStable => "asymptotically stable",
            Stability::Unstable => "unstable",
            Stability::Undecided => "undecided",
        })
    }
}

/// Enclosures of the multipliers (eigenvalues of `DP`).
#[derive(Clone, Debug, PartialEq)]
pub enum Multipliers {
    /// Real eigenvalues, each enclosed.
    Real(Vec<I>),
    /// A complex pair `re ± i·im`.
    ComplexPair {
        /// Real part.
        re: I,
        /// Imaginary part (positive).
        im: I,
    },
    /// The discriminant's sign is not decided; no separate enclosures.
    Unresolved,
}

/// What the stability verdict rests on.
#[derive(Clone, Debug, PartialEq)]
pub struct StabilityProof {
    /// Trace of `DP` over the box (2 × 2) or `DP` itself (1 × 1).
    pub trace: I,
    /// Determinant of `DP` over the box (2 × 2); the multiplier itself (1 × 1).
    pub determinant: I,
    /// `1 + τ + δ`, the characteristic polynomial at −1 (2 × 2).
    pub char_at_minus_one: I,
    /// `1 − τ + δ`, the characteristic polynomial at +1 (2 × 2).
    pub char_at_one: I,
    /// The eigenvalue enclosures.
    pub multipliers: Multipliers,
    /// The verdict.
    pub verdict: Stability,
}

/// The stability verdict from an enclosure of `DP` (1 × 1 or 2 × 2; larger maps are undecided).
pub fn stability(dp: &[Vec<I>]) -> StabilityProof {
    let one = I::point(1.0);
    match dp.len() {
        1 => {
            let l = dp[0][0];
            stability_from(l, l, one + l, one - l, 1)
        }
        2 => {
            let tr = dp[0][0] + dp[1][1];
            let det = dp[0][0] * dp[1][1] - dp[0][1] * dp[1][0];
            stability_from(tr, det, one + tr + det, one - tr + det, 2)
        }
        _ => StabilityProof {
            trace: I::entire(),
            determinant: I::entire(),
            char_at_minus_one: I::entire(),
            char_at_one: I::entire(),
            multipliers: Multipliers::Unresolved,
            verdict: Stability::Undecided,
        },
    }
}

/// For symmetric shooting (`DG = I + DH`, half of the orbit): `DG`'s trace and determinant as
/// enclosed, but its eigenvalues are not the orbit's multipliers, so none are claimed and the
/// verdict is undecided.
pub fn symmetric_stability(dg: &[Vec<I>]) -> StabilityProof {
    StabilityProof {
        multipliers: Multipliers::Unresolved,
        verdict: Stability::Undecided,
        ..stability(dg)
    }
}

/// The verdict from enclosures of the trace `τ`, the determinant `δ`, `1 + τ + δ` and
/// `1 − τ + δ` of a `dim × dim` map (`dim` 1: the multiplier is `τ = δ`; 2: the Jury
/// conditions). Each enclosure may come from its own form (direct or mean-value).
pub fn stability_from(tr: I, det: I, pm1: I, p1: I, dim: usize) -> StabilityProof {
    let one = I::point(1.0);
    if dim == 1 {
        let l = tr;
        let verdict = if l.mag() < 1.0 {
            Stability::AsymptoticallyStable
        } else if l.mig() > 1.0 {
            Stability::Unstable
        } else {
            Stability::Undecided
        };
        return StabilityProof {
            trace: l,
            determinant: l,
            char_at_minus_one: pm1,
            char_at_one: p1,
            multipliers: Multipliers::Real(vec![l]),
            verdict,
        };
    }
    // |δ| < 1 and |τ| < 1 + δ, i.e. 1 + τ + δ > 0 and 1 − τ + δ > 0.
    let stable =
        det.mag() < 1.0 && (tr.mag() < (one + det).inf() || (pm1.inf() > 0.0 && p1.inf() > 0.0));
    let unstable = pm1.sup() < 0.0 || p1.sup() < 0.0 || det.mig() > 1.0;
    let verdict = if stable {
        Stability::AsymptoticallyStable
    } else if unstable {
        Stability::Unstable
    } else {
        Stability::Undecided
    };
    let disc = tr.sqr() - I::point(4.0) * det;
    let half = I::point(0.5);
    let multipliers = if disc.inf() > 0.0 {
        let root = disc.sqrt();
        Multipliers::Real(vec![(tr + root) * half, (tr - root) * half])
    } else if disc.sup() < 0.0 {
        Multipliers::ComplexPair {
            re: tr * half,
            im: (-disc).sqrt() * half,
        }
    } else {
        Multipliers::Unresolved
    };
    StabilityProof {
        trace: tr,
        determinant: det,
        char_at_minus_one: pm1,
        char_at_one: p1,
        multipliers,
        verdict,
    }
}

/// A converged double-precision search.
#[derive(Clone, Debug)]
pub struct Search {
    /// The approximate fixed point.
    pub point: Vec<f64>,
    /// `max |P(u) − u|` there.
    pub residual: f64,
    /// Newton iterations.
    pub iterations: usize,
    /// The return time there.
    pub time: f64,
}

/// Newton's method on `P(u) − u` in doubles, with a central-difference Jacobian. Steering only.
pub fn search(map: &PoincareMap, guess: &[f64]) -> Result<Search, MapFailure> {
    let m = guess.len();
    let mut u = guess.to_vec();
    let residual = |u: &[f64]| -> Result<(Vec<f64>, f64), MapFailure> {
        let (pu, t) = map.float_map(u)?;
        Ok((pu.iter().zip(u).map(|(a, b)| a - b).collect(), t))
    };
    for it in 0..40 {
        let (f, t) = residual(&u)?;
        let norm = f.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        if norm < 1e-13 * (1.0 + u.iter().fold(0.0f64, |a, v| a.max(v.abs()))) {
            return Ok(Search {
                point: u,
                residual: norm,
                iterations: it,
                time: t,
            });
        }
        let Some(inv) = float_jacobian(map, &u)?.try_inverse() else {
            return Err(MapFailure("Newton: singular Jacobian".into()));
        };
        let step = inv * nalgebra::DVector::from_column_slice(&f);
        for i in 0..m {
            u[i] -= step[i];
        }
        if u.iter().any(|v| !v.is_finite()) {
            break;
        }
    }
    Err(MapFailure(
        "Newton diverged (no convergence in 40 iterations)".into(),
    ))
}

/// `DF(u)` for `F(u) = P(u) − u`, by central differences in doubles. Steering only.
pub fn float_jacobian(map: &PoincareMap, u: &[f64]) -> Result<DMatrix<f64>, MapFailure> {
    let m = u.len();
    let residual = |u: &[f64]| -> Result<Vec<f64>, MapFailure> {
        let (pu, _) = map.float_map(u)?;
        Ok(pu.iter().zip(u).map(|(a, b)| a - b).collect())
    };
    let mut jac = DMatrix::zeros(m, m);
    for j in 0..m {
        let d = 1e-7 * (1.0 + u[j].abs());
        let mut up = u.to_vec();
        let mut um = u.to_vec();
        up[j] += d;
        um[j] -= d;
        let (fp, fm) = (residual(&up)?, residual(&um)?);
        for i in 0..m {
            jac[(i, j)] = (fp[i] - fm[i]) / (2.0 * d);
        }
    }
    Ok(jac)
}

/// A Krawczyk proof of one fixed point, with what it rests on.
#[derive(Clone, Debug)]
pub struct FixedPointProof {
    /// The point `m` (steering).
    pub m: Vec<f64>,
    /// The box `X`.
    pub x: Vec<I>,
    /// `K(X)`; inside `int X` when `unique`.
    pub k: Vec<I>,
    /// Whether `K(X) ⊆ int X`: exactly one fixed point in `X`.
    pub unique: bool,
    /// `P(m) − m`.
    pub f_m: Vec<I>,
    /// `DP` over the derivative box.
    pub dp: Vec<Vec<I>>,
    /// The box over which `DP` and the map were enclosed: `X` itself, or a larger box that
    /// contains it (steering: `DF(X) ⊆ DF(D)` for every `D ⊇ X`).
    pub derivative_box: Vec<I>,
    /// The map over the derivative box (transversality, counting rule at the crossing).
    pub over_box: MapEnclosure,
    /// The return time over `X`: the direct enclosure over the derivative box intersected with
    /// the mean value form `τ(m) + ∇τ(D) (X − m)`.
    pub time: I,
    /// The map at `m`.
    pub at_m: MapEnclosure,
    /// `‖I − C DF(X)‖∞` (a record).
    pub contraction: f64,
    /// The stability verdict from `dp`.
    pub stability: StabilityProof,
}

/// Extended precision for `F(m)` and the return time over the box
/// ([`crate::flow::poincare_mp`]): the working precision and the parameters' multiprecision
/// enclosures (of the same decimals as the map's).
#[derive(Clone, Debug)]
pub struct Precise {
    /// Working precision in bits.
    pub bits: u32,
    /// The parameters, in the map's order.
    pub params: Vec<MpInterval>,
    /// `F(m)` and the return time at `m` for the centres met so far (the search's boxes grow
    /// around one centre); one `Precise` serves one map.
    cache: std::cell::RefCell<Vec<PreciseRun>>,
}

/// A centre `m`, `F(m)` and the return time at `m`, in extended precision rounded to doubles.
type PreciseRun = (Vec<f64>, Vec<I>, I);

impl Precise {
    /// Extended precision at `bits` with the parameters' enclosures `params` (in the map's
    /// order), for one map.
    pub fn new(bits: u32, params: Vec<MpInterval>) -> Self {
        Precise {
            bits,
            params,
            cache: Default::default(),
        }
    }

    /// `F(m)` in extended precision, rounded outward to doubles.
    fn f_at(&self, map: &PoincareMap, m: &[f64]) -> Result<Vec<I>, MapFailure> {
        Ok(self.at(map, m)?.0)
    }

    /// `F(m)` and the return time at the point `m`, in extended precision.
    fn at(&self, map: &PoincareMap, m: &[f64]) -> Result<(Vec<I>, I), MapFailure> {
        if let Some((_, f, t)) = self.cache.borrow().iter().find(|(c, _, _)| c == m) {
            return Ok((f.clone(), *t));
        }
        let u: Vec<MpInterval> = m.iter().map(|&v| MpInterval::from_exact(v)).collect();
        let image = with_precision(self.bits, || enclose_mp(map, &self.params, &u))?;
        let f: Vec<I> = image
            .unknowns
            .iter()
            .zip(&u)
            .map(|(a, b)| to_interval(&(a.clone() - b.clone())))
            .collect();
        let t = to_interval(&image.time);
        self.cache.borrow_mut().push((m.to_vec(), f.clone(), t));
        Ok((f, t))
    }

    /// The return time over the box `x` by the mean value form around its point `m`,
    /// `τ(m) + ∇τ(D)(X − m)`, with `τ(m)` in extended precision and `∇τ` over the derivative box
    /// `D ⊇ X` (convex, the crossing transversal on it); `None` where the map gives no `∇τ` or
    /// carries a continued parameter (whose interval `τ(m)` would have to cover).
    fn time_by_mean_value(
        &self,
        map: &PoincareMap,
        p: &FixedPointProof,
    ) -> Result<Option<I>, MapFailure> {
        let (None, Some(grad)) = (map.continued_parameter(), &p.over_box.time_gradient) else {
            return Ok(None);
        };
        let (_, tau_m) = self.at(map, &p.m)?;
        Ok(Some(
            p.x.iter()
                .zip(&p.m)
                .zip(grad)
                .fold(tau_m, |s, ((&x, &m), &g)| s + g * (x - I::point(m))),
        ))
    }

    /// The return time over the box `x` in extended precision.
    fn time_over(&self, map: &PoincareMap, x: &[I]) -> Result<I, MapFailure> {
        let u: Vec<MpInterval> = x.iter().map(|&v| from_interval(v)).collect();
        let image = with_precision(self.bits, || enclose_mp(map, &self.params, &u))?;
        Ok(to_interval(&image.time))
    }
}

/// `K(X)` for the box `x` around `m`, with `C` the inverse of `mid DF(X)`.
pub fn krawczyk(map: &PoincareMap, m: &[f64], x: &[I]) -> Result<FixedPointProof, MapFailure> {
    krawczyk_with(map, m, x, None)
}

/// [`krawczyk`], with `F(m)` and the return time over `X` enclosed in extended precision when
/// `precise` is given (point parameters only). The double enclosures are kept where they are
/// tighter: the intersection of two enclosures of the same value is one.
pub fn krawczyk_with(
    map: &PoincareMap,
    m: &[f64],
    x: &[I],
    precise: Option<&Precise>,
) -> Result<FixedPointProof, MapFailure> {
    krawczyk_over(map, m, x, x, precise)
}

/// [`krawczyk_with`] with `DF` (and the map's crossing) enclosed over the derivative box
/// `d ⊇ X`: `DF(X) ⊆ DF(d)`, so the proof is valid for any such `d` (steering), and one C¹
/// run over `d` serves every box inside it.
pub fn krawczyk_over(
    map: &PoincareMap,
    m: &[f64],
    x: &[I],
    d: &[I],
    precise: Option<&Precise>,
) -> Result<FixedPointProof, MapFailure> {
    // Checked before the C¹ run too (krawczyk_from checks it again), so as not to spend one.
    if !inside(x, d) {
        return Err(MapFailure(
            "the derivative box does not contain the box".into(),
        ));
    }
    let over = map.enclose(d, true)?;
    let mut p = krawczyk_from(map, m, x, d, &over, precise, &ThinRuns::default())?;
    if let Some(pr) = precise {
        // Both the direct run over X and the mean value form (what `prove_with` stores), so
        // that a recomputation lies inside a stored time from either.
        let t = pr.time_over(map, x)?;
        p.time = meet(t, p.time, "the return time")?;
        if let Some(mv) = pr.time_by_mean_value(map, &p)? {
            p.time = meet(mv, p.time, "the return time")?;
        }
    }
    Ok(p)
}

/// The map's double enclosures at thin centres met so far, for one map (a proof's boxes grow and
/// shrink around one centre; its `P(m)` is the same each time).
#[derive(Default)]
struct ThinRuns(std::cell::RefCell<Vec<(Vec<f64>, bool, MapEnclosure)>>);

impl ThinRuns {
    /// `map.enclose(m, false)`, or with the continued parameter at its centre (`centred`), once
    /// per centre.
    fn at(&self, map: &PoincareMap, m: &[f64], centred: bool) -> Result<MapEnclosure, MapFailure> {
        let known = self
            .0
            .borrow()
            .iter()
            .find(|(c, k, _)| c == m && *k == centred)
            .map(|(_, _, e)| e.clone());
        if let Some(e) = known {
            return Ok(e);
        }
        let mi: Vec<I> = m.iter().map(|&v| I::point(v)).collect();
        let e = if centred {
            map.at_parameter_centre().enclose(&mi, false)?
        } else {
            map.enclose(&mi, false)?
        };
        self.0.borrow_mut().push((m.to_vec(), centred, e.clone()));
        Ok(e)
    }
}

/// `K(X)` from `over`, the C¹ enclosure of the map over the derivative box `d ⊇ x`, with `F(m)`
/// in extended precision when `precise` is given (the return time over `X` in double); `P(m)`
/// in double from `thin`, which serves one map.
fn krawczyk_from(
    map: &PoincareMap,
    m: &[f64],
    x: &[I],
    d: &[I],
    over: &MapEnclosure,
    precise: Option<&Precise>,
    thin: &ThinRuns,
) -> Result<FixedPointProof, MapFailure> {
    let n = m.len();
    let mi: Vec<I> = m.iter().map(|&v| I::point(v)).collect();
    if !x.iter().zip(m).all(|(b, &v)| b.contains(v)) {
        return Err(MapFailure("the box does not contain its centre m".into()));
    }
    if !inside(x, d) {
        return Err(MapFailure(
            "the derivative box does not contain the box".into(),
        ));
    }
    // F(m): with a continued parameter Γ, by the mean value form in it,
    // F(m, Γ) ⊆ F(m, γ̂) + ∂P/∂γ(X, Γ) (Γ − γ̂), which keeps the correlation that the direct
    // enclosure loses at the crossing.
    let (at_m, f_m, centre_terms) = match (map.continued_parameter(), &over.param_jacobian) {
        (Some((_, range)), Some(dp_gamma)) => {
            let at_m = thin.at(map, m, true)?;
            let offset = range - I::point(range.mid());
            let f0: Vec<I> = (0..n).map(|i| at_m.unknowns[i] - mi[i]).collect();
            let f: Vec<I> = (0..n).map(|i| f0[i] + dp_gamma[i] * offset).collect();
            (at_m, f, Some((f0, offset)))
        }
        _ => {
            let at_m = thin.at(map, m, false)?;
            let mut f: Vec<I> = at_m
                .unknowns
                .iter()
                .zip(&mi)
                .map(|(&a, &b)| a - b)
                .collect();
            if let Some(pr) = precise {
                let fine = pr.f_at(map, m)?;
                for (a, b) in f.iter_mut().zip(fine) {
                    *a = meet(b, *a, "F(m)")?;
                }
            }
            (at_m, f, None)
        }
    };
    let dp = over
        .jacobian
        .clone()
        .ok_or_else(|| MapFailure("no derivative".into()))?;
    let df: Vec<Vec<I>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| dp[i][j] - I::point(if i == j { 1.0 } else { 0.0 }))
                .collect()
        })
        .collect();
    let mid = DMatrix::from_fn(n, n, |i, j| df[i][j].mid());
    let c = mid
        .try_inverse()
        .ok_or_else(|| MapFailure("DF(X) is singular at its midpoint".into()))?;
    let ci = |i: usize, j: usize| I::point(c[(i, j)]);
    // `C F(m)`: with a continued parameter, `C F(m, γ̂) + (C ∂P/∂γ)(Γ − γ̂)`, the product
    // `C ∂P/∂γ` taken first, so that the cancellation within it is not lost to the offset's
    // width (the branch's true slope is far smaller than |C| |∂P/∂γ|).
    let c_f_m: Vec<I> = match (&centre_terms, &over.param_jacobian) {
        (Some((f0, offset)), Some(dp_gamma)) => (0..n)
            .map(|i| {
                let mut at_centre = I::point(0.0);
                let mut slope = I::point(0.0);
                for j in 0..n {
                    at_centre += ci(i, j) * f0[j];
                    slope += ci(i, j) * dp_gamma[j];
                }
                at_centre + slope * *offset
            })
            .collect(),
        _ => (0..n)
            .map(|i| (0..n).fold(I::point(0.0), |a, j| a + ci(i, j) * f_m[j]))
            .collect(),
    };
    let mut k = Vec::with_capacity(n);
    let mut contraction = 0.0f64;
    for i in 0..n {
        // The small terms summed first and added to m once, so that m's rounding enters once.
        let mut acc = -c_f_m[i];
        let mut row_norm = I::point(0.0);
        for j in 0..n {
            // (I − C DF)_{ij}
            let mut e = I::point(if i == j { 1.0 } else { 0.0 });
            for l in 0..n {
                e -= ci(i, l) * df[l][j];
            }
            row_norm += I::point(e.mag());
            acc += e * (x[j] - mi[j]);
        }
        contraction = contraction.max(row_norm.sup());
        k.push(mi[i] + acc);
    }
    let unique = k.iter().zip(x).all(|(a, b)| a.interior(*b));
    let stability = if map.tapes().symmetric {
        symmetric_stability(&dp)
    } else {
        stability(&dp)
    };
    // The return time over X: τ(X) ⊆ τ(m) + ∇τ(D)(X − m) (τ is C¹ on the convex box D, the
    // crossing being transversal there), intersected with the direct enclosure over D. With a
    // continued parameter, τ(m) is at the parameter's centre, and only the direct one holds.
    let mut time = over.time;
    if let (None, Some(grad)) = (map.continued_parameter(), &over.time_gradient) {
        let mv = (0..n).fold(at_m.time, |s, j| s + grad[j] * (x[j] - mi[j]));
        time = meet(mv, time, "the return time")?;
    }
    Ok(FixedPointProof {
        m: m.to_vec(),
        x: x.to_vec(),
        k,
        unique,
        f_m,
        dp,
        derivative_box: d.to_vec(),
        over_box: over.clone(),
        time,
        at_m,
        contraction,
        stability,
    })
}

/// Prove a fixed point near `m`: first on the box that `F(m)` predicts (one run at `m`, then
/// one C¹ run over the box), shrunk around `K(X)` with the same `DF`; failing that, boxes of
/// growing radius, each with its own C¹ run, until `K(X) ⊆ int X`, then the tightest box `K`
/// suggests (steering), keeping the best proof.
pub fn prove(map: &PoincareMap, m: &[f64]) -> Result<FixedPointProof, MapFailure> {
    prove_with(map, m, None)
}

/// [`prove`] with `F(m)` in extended precision when `precise` is given. Then, once a box is
/// proved, the centre moves to the midpoint of `K(X)` (a Newton step in extended precision,
/// steering) and the box shrinks around it, to a few units in the last place.
pub fn prove_with(
    map: &PoincareMap,
    m: &[f64],
    precise: Option<&Precise>,
) -> Result<FixedPointProof, MapFailure> {
    let p = prove_around(map, m, precise)?;
    let Some(pr) = precise else {
        return Ok(p);
    };
    // The time over the final box: by the mean value form around its centre, whose
    // extended-precision run the last Krawczyk test made; else by a run over the box.
    let finish = |mut p: FixedPointProof| -> Result<FixedPointProof, MapFailure> {
        let t = match pr.time_by_mean_value(map, &p)? {
            Some(t) => t,
            None => pr.time_over(map, &p.x)?,
        };
        p.time = meet(t, p.time, "the return time")?;
        Ok(p)
    };
    let mut best = p;
    for _ in 0..4 {
        let centre: Vec<f64> = best.k.iter().map(|v| v.mid()).collect();
        // Per coordinate: twice K's spread around its midpoint, plus two units in the last place.
        let boxed: Vec<I> = best
            .k
            .iter()
            .zip(&centre)
            .map(|(k, &v)| {
                let spread = (k.inf() - v).abs().max((k.sup() - v).abs());
                let r = 1.5 * spread + f64::EPSILON * v.abs();
                I::new(v - r, v + r).expect("finite")
            })
            .collect();
        if boxed
            .iter()
            .zip(&best.x)
            .all(|(a, b)| a.wid() >= 0.9 * b.wid())
        {
            break;
        }
        let next = if inside(&boxed, &best.derivative_box) {
            let (d, over) = (best.derivative_box.clone(), best.over_box.clone());
            krawczyk_from(
                map,
                &centre,
                &boxed,
                &d,
                &over,
                Some(pr),
                &ThinRuns::default(),
            )
        } else {
            krawczyk_over(map, &centre, &boxed, &boxed, Some(pr))
        };
        match next {
            Ok(q) if q.unique => best = q,
            _ => break,
        }
    }
    finish(best)
}

/// Whether the box `d` certainly contains the box `x` (of the same dimension).
fn inside(x: &[I], d: &[I]) -> bool {
    x.len() == d.len() && x.iter().zip(d).all(|(a, b)| a.subset(*b))
}

/// The box that `F(m)` predicts, `hull(m, m − C F(m))` with `C ≈ DF(m)⁻¹` in doubles, widened
/// by a quarter and a few units in the last place; one C¹ run over it (the derivative box), then
/// Krawczyk on it and on boxes shaped by `K(X)` inside it, with no further run. `None` when it
/// is not proved.
fn prove_in_predicted_box(
    map: &PoincareMap,
    m: &[f64],
    precise: Option<&Precise>,
    thin: &ThinRuns,
) -> Option<FixedPointProof> {
    let n = m.len();
    let at_m = thin.at(map, m, map.continued_parameter().is_some()).ok()?;
    let mut f: Vec<I> = (0..n).map(|i| at_m.unknowns[i] - I::point(m[i])).collect();
    if let (Some(pr), None) = (precise, map.continued_parameter()) {
        let fine = pr.f_at(map, m).ok()?;
        for (a, b) in f.iter_mut().zip(fine) {
            *a = meet(b, *a, "F(m)").ok()?;
        }
    }
    let c = float_jacobian(map, m).ok()?.try_inverse()?;
    let shape = |k: &[I], widen: f64| -> Vec<I> {
        k.iter()
            .zip(m)
            .map(|(k, &v)| {
                let h = k.hull(I::point(v));
                h.inflate(widen * h.wid() + 4.0 * f64::EPSILON * v.abs(), 0.0)
            })
            .collect()
    };
    let newton: Vec<I> = (0..n)
        .map(|i| I::point(m[i]) - (0..n).fold(I::point(0.0), |s, j| s + I::point(c[(i, j)]) * f[j]))
        .collect();
    if newton.iter().any(|v| !v.wid().is_finite()) {
        return None;
    }
    let d = shape(&newton, 0.25);
    let over = map.enclose(&d, true).ok()?;
    let mut best = krawczyk_from(map, m, &d, &d, &over, precise, thin).ok()?;
    if !best.unique {
        return None;
    }
    // Boxes shaped by K: hull(m, K(X)), widened by 5% and a few units in the last place (as
    // the engine's tight box, hull(m, m − C H(m))), while each is proved and narrower.
    for _ in 0..8 {
        let x = shape(&best.k, 0.05);
        if !inside(&x, &d) || x.iter().zip(&best.x).all(|(a, b)| a.wid() >= 0.9 * b.wid()) {
            break;
        }
        match krawczyk_from(map, m, &x, &d, &over, precise, thin) {
            Ok(q) if q.unique => best = q,
            _ => break,
        }
    }
    Some(best)
}

fn prove_around(
    map: &PoincareMap,
    m: &[f64],
    precise: Option<&Precise>,
) -> Result<FixedPointProof, MapFailure> {
    let thin = ThinRuns::default();
    if let Some(p) = prove_in_predicted_box(map, m, precise, &thin) {
        return Ok(p);
    }
    let scale = 1.0 + m.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let box_of = |r: f64| -> Vec<I> {
        m.iter()
            .map(|&v| I::new(v - r, v + r).expect("finite"))
            .collect()
    };
    let spread = |p: &FixedPointProof| {
        p.k.iter().zip(m).fold(0.0f64, |a, (k, &v)| {
            a.max((k.inf() - v).abs()).max((k.sup() - v).abs())
        })
    };
    let run = |x: &[I]| -> Result<FixedPointProof, MapFailure> {
        let over = map.enclose(x, true)?;
        krawczyk_from(map, m, x, x, &over, precise, &thin)
    };
    let mut r = 1e-12 * scale;
    let mut last = None;
    for _ in 0..16 {
        let p = run(&box_of(r))?;
        if p.unique {
            // Tighten: a box just around K(X).
            let mut best = p;
            for _ in 0..3 {
                let r2 = 1.5 * spread(&best);
                if r2 >= 0.9 * best.x[0].rad() {
                    break;
                }
                match run(&box_of(r2)) {
                    Ok(q) if q.unique => best = q,
                    _ => break,
                }
            }
            return Ok(best);
        }
        r = (4.0 * r).max(2.0 * spread(&p));
        last = Some(p);
    }
    let reason = last.map_or(String::new(), |p| {
        format!(
            " (last box radius {:.3e}, ‖I − C DF‖ = {:.3})",
            p.x[0].rad(),
            p.contraction
        )
    });
    Err(MapFailure(format!(
        "Krawczyk did not prove a unique fixed point{reason}"
    )))
}
