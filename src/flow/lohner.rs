//! Interval matrices, the Lohner sets' bases (QR, parallelepiped) with verified inverses, the
//! flow Jacobian carried in two bases, and the a-priori box's inclusion test.

use crate::arith::interval::Interval as I;
use nalgebra::DMatrix;

/// An interval matrix, row-major.
pub type IMat = Vec<Vec<I>>;

/// Why a map enclosure failed: an outcome with a reason, never a panic.
#[derive(Clone, Debug, PartialEq)]
pub struct MapFailure(pub String);

impl std::fmt::Display for MapFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

pub(crate) fn fail<T>(msg: impl Into<String>) -> Result<T, MapFailure> {
    Err(MapFailure(msg.into()))
}

/// `a ∩ b` for two enclosures of one quantity. Both contain it, so they meet; if they do not,
/// one of them is wrong, and the step fails naming `what` instead of choosing one.
pub(crate) fn meet(a: I, b: I, what: &str) -> Result<I, MapFailure> {
    a.intersect(b).ok_or_else(|| {
        MapFailure(format!(
            "the two enclosures of {what} are disjoint ({a} and {b}): one of them is wrong"
        ))
    })
}

/// `A B` for interval matrices.
pub fn mat_mul(a: &IMat, b: &IMat) -> IMat {
    let (n, m, q) = (a.len(), b.len(), b.first().map_or(0, Vec::len));
    (0..n)
        .map(|i| {
            (0..q)
                .map(|j| (0..m).fold(I::point(0.0), |s, k| s + a[i][k] * b[k][j]))
                .collect()
        })
        .collect()
}

/// `A v` for an interval matrix and vector.
pub fn mat_vec(a: &IMat, v: &[I]) -> Vec<I> {
    a.iter()
        .map(|row| {
            row.iter()
                .zip(v)
                .fold(I::point(0.0), |s, (&x, &y)| s + x * y)
        })
        .collect()
}

pub(crate) fn point_mat(a: &DMatrix<f64>) -> IMat {
    (0..a.nrows())
        .map(|i| (0..a.ncols()).map(|j| I::point(a[(i, j)])).collect())
        .collect()
}

pub(crate) fn mid_mat(a: &IMat) -> DMatrix<f64> {
    let (n, m) = (a.len(), a.first().map_or(0, Vec::len));
    DMatrix::from_fn(n, m, |i, j| a[i][j].mid())
}

/// An enclosure of `A⁻¹` for a double matrix `A`: with `X ≈ A⁻¹` and `δ = ‖I − X A‖∞ < 1`,
/// `‖A⁻¹ − X‖∞ ≤ δ ‖X‖∞ / (1 − δ)`, added to every entry of `X`.
pub fn verified_inverse(a: &DMatrix<f64>) -> Option<IMat> {
    let n = a.nrows();
    let x = a.clone().try_inverse()?;
    let xi = point_mat(&x);
    let xa = mat_mul(&xi, &point_mat(a));
    let row_sum = |m: &IMat, i: usize| {
        m[i].iter()
            .fold(I::point(0.0), |s, &v| s + I::point(v.mag()))
    };
    let mut delta = 0.0f64;
    let mut r = xa.clone();
    for (i, row) in r.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            let id = if i == j { 1.0 } else { 0.0 };
            *v = I::point(id) - *v;
        }
    }
    for i in 0..n {
        delta = delta.max(row_sum(&r, i).sup());
    }
    let norm_x = (0..n).map(|i| row_sum(&xi, i).sup()).fold(0.0, f64::max);
    if delta.is_nan() || delta >= 1.0 {
        return None;
    }
    let bound = (I::point(delta) * I::point(norm_x) / (I::point(1.0) - I::point(delta))).sup();
    let pad = I::new(-bound, bound)?;
    Some(
        xi.into_iter()
            .map(|row| row.into_iter().map(|v| v + pad).collect())
            .collect(),
    )
}

pub(crate) fn hull_of(c: &[I], b: &DMatrix<f64>, r: &[I]) -> Vec<I> {
    let br = mat_vec(&point_mat(b), r);
    c.iter().zip(br).map(|(&a, d)| a + d).collect()
}

pub(crate) fn subset(a: &[I], b: &[I]) -> bool {
    a.iter().zip(b).all(|(x, y)| x.subset(*y))
}

/// A box `U` with `image(U) ⊆ U`, by inflation from `start`, or `None` after 30 tries.
pub(crate) fn validate(start: &[I], image: impl Fn(&[I]) -> Vec<I>) -> Option<Vec<I>> {
    apriori_box(start, |u| (image(u), Vec::new())).map(|(u, _)| u)
}

/// [`validate`], with a second output of `image`: the remainder coefficient, computed over the
/// `U` that passed (it contains the returned image, so it holds the Lagrange remainder of every
/// solution that stays there).
pub(crate) fn apriori_box(
    start: &[I],
    image: impl Fn(&[I]) -> (Vec<I>, Vec<I>),
) -> Option<(Vec<I>, Vec<I>)> {
    let mut u = start.to_vec();
    for _ in 0..30 {
        let (next, remainder) = image(&u);
        if next.iter().any(|v| v.is_empty() || !v.wid().is_finite()) {
            return None;
        }
        if subset(&next, &u) {
            return Some((next, remainder));
        }
        u = next
            .iter()
            .zip(&u)
            .map(|(&a, &b)| {
                let w = a.hull(b);
                w.inflate(1e-300 + 0.1 * w.rad() + 1e-15 * w.mag(), 0.0)
            })
            .collect();
    }
    None
}

/// The flow Jacobian as a Lohner set of matrices, `V = V̂ + B S` (`V̂`, `B` doubles, `S` an
/// interval matrix), so that the rotation of its columns is not wrapped at every step (the C¹
/// analogue of the state's QR sets; Zgliczyński 2002, "C¹ Lohner algorithm").
pub(crate) struct OwnBasisJacobian {
    centre: DMatrix<f64>,
    basis: DMatrix<f64>,
    s: IMat,
}

/// The flow Jacobian carried in the state set's own basis, `V = B R` (`B` the Lohner set's
/// basis, doubles; `R` an interval matrix): each step `R ← (B'⁻¹ J B) R`, whose interval
/// factor is near a rotation-free matrix, so that `V`'s growth along the orbit is not wrapped
/// (Zgliczyński 2002, "C¹ Lohner algorithm"; the engine's representation).
pub(crate) struct StateBasisJacobian {
    basis: DMatrix<f64>,
    r: IMat,
}

/// A Lohner basis for the set `M r`: `Q` of the QR decomposition of `mid(M)` (steering), with
/// an enclosure of its inverse. Where `Q` is not usable or its inverse cannot be verified, the
/// identity, basis and inverse together, so that the returned pair always belongs together.
pub(crate) fn qr_basis(m: &IMat) -> (DMatrix<f64>, IMat) {
    let n = m.len();
    let q = mid_mat(m).qr().q();
    if q.iter().all(|v| v.is_finite()) && q.nrows() == n && q.ncols() == n {
        if let Some(inv) = verified_inverse(&q) {
            return (q, inv);
        }
    }
    let id = DMatrix::identity(n, n);
    let inv = point_mat(&id);
    (id, inv)
}

/// The parallelepiped basis `B' = mid(M)` (Lohner 1988, §3), with an enclosure of its inverse,
/// while its condition number stays below 1e8; `None` otherwise.
pub(crate) fn parallelepiped_basis(m: &IMat) -> Option<(DMatrix<f64>, IMat)> {
    let b = mid_mat(m);
    let x = b.clone().try_inverse()?;
    if b.norm() * x.norm() >= 1e8 {
        return None;
    }
    let inv = verified_inverse(&b)?;
    Some((b, inv))
}

/// `A − C` for an interval matrix `A` and a double matrix `C`.
pub(crate) fn minus(a: &IMat, c: &DMatrix<f64>) -> IMat {
    a.iter()
        .enumerate()
        .map(|(i, row)| {
            row.iter()
                .enumerate()
                .map(|(j, &x)| x - I::point(c[(i, j)]))
                .collect()
        })
        .collect()
}

impl OwnBasisJacobian {
    pub(crate) fn new(v: &IMat) -> Self {
        let centre = mid_mat(v);
        let rows = v.len();
        let s = minus(v, &centre);
        OwnBasisJacobian {
            centre,
            basis: DMatrix::identity(rows, rows),
            s,
        }
    }

    /// `A V` enclosed as `A V̂ + (A B) S`.
    pub(crate) fn left(&self, a: &IMat) -> IMat {
        let av = mat_mul(a, &point_mat(&self.centre));
        let abs = mat_mul(&mat_mul(a, &point_mat(&self.basis)), &self.s);
        av.iter()
            .zip(abs)
            .map(|(r1, r2)| r1.iter().zip(r2).map(|(&x, y)| x + y).collect())
            .collect()
    }

    /// `V ← F V`: `V̂' = mid(F V̂)`, `Z = F V̂ − V̂'`, `B' = Q` of `mid(F B)`,
    /// `S' = (B'⁻¹ F B) S + B'⁻¹ Z`.
    pub(crate) fn advance(&mut self, f: &IMat) -> Result<(), MapFailure> {
        let fv = mat_mul(f, &point_mat(&self.centre));
        let centre = mid_mat(&fv);
        let z = minus(&fv, &centre);
        let fb = mat_mul(f, &point_mat(&self.basis));
        let (q, qinv) = qr_basis(&fb);
        let a = mat_mul(&mat_mul(&qinv, &fb), &self.s);
        let b = mat_mul(&qinv, &z);
        let s: IMat = a
            .iter()
            .zip(b)
            .map(|(r1, r2)| r1.iter().zip(r2).map(|(&x, y)| x + y).collect())
            .collect();
        if s.iter().flatten().any(|v| !v.wid().is_finite()) {
            return fail("the flow Jacobian's enclosure blew up");
        }
        *self = OwnBasisJacobian {
            centre,
            basis: q,
            s,
        };
        Ok(())
    }
}

/// The flow Jacobian in both representations, whose enclosures are intersected: its own basis
/// is the tighter for the planar ODEs (by about 15% in `DP`), the state's for the walker's half
/// step (by a factor of about 7).
pub(crate) struct JacobianSet {
    own: OwnBasisJacobian,
    state: StateBasisJacobian,
}

impl JacobianSet {
    pub(crate) fn new(v: &IMat, basis: &DMatrix<f64>, basis_inv: &IMat) -> Self {
        JacobianSet {
            own: OwnBasisJacobian::new(v),
            state: StateBasisJacobian::new(v, basis, basis_inv),
        }
    }

    /// `A V`, the intersection of the two enclosures; disjoint enclosures (which no correct
    /// computation gives) are a failure, not a choice between them.
    pub(crate) fn left(&self, a: &IMat) -> Result<IMat, MapFailure> {
        let own = self.own.left(a);
        let state = self.state.left(a);
        own.iter()
            .zip(&state)
            .map(|(r1, r2)| {
                r1.iter()
                    .zip(r2)
                    .map(|(&x, &y)| meet(x, y, "the flow Jacobian"))
                    .collect()
            })
            .collect()
    }

    /// `V ← F V` in both, the state's set now in the basis `basis`.
    pub(crate) fn advance(
        &mut self,
        f: &IMat,
        basis: &DMatrix<f64>,
        basis_inv: &IMat,
    ) -> Result<(), MapFailure> {
        self.own.advance(f)?;
        self.state.advance(f, basis, basis_inv)
    }
}

impl StateBasisJacobian {
    /// `V = v` in the basis `basis` (with `basis_inv` an enclosure of its inverse).
    pub(crate) fn new(v: &IMat, basis: &DMatrix<f64>, basis_inv: &IMat) -> Self {
        StateBasisJacobian {
            basis: basis.clone(),
            r: mat_mul(basis_inv, v),
        }
    }

    /// `A V` enclosed as `(A B) R`.
    pub(crate) fn left(&self, a: &IMat) -> IMat {
        mat_mul(&mat_mul(a, &point_mat(&self.basis)), &self.r)
    }

    /// `V ← F V` with the new basis `B'` (inverse enclosed by `basis_inv`): `R' = (B'⁻¹ F B) R`.
    pub(crate) fn advance(
        &mut self,
        f: &IMat,
        basis: &DMatrix<f64>,
        basis_inv: &IMat,
    ) -> Result<(), MapFailure> {
        let fb = mat_mul(f, &point_mat(&self.basis));
        let r = mat_mul(&mat_mul(basis_inv, &fb), &self.r);
        if r.iter().flatten().any(|v| !v.wid().is_finite()) {
            return fail("the flow Jacobian's enclosure blew up");
        }
        *self = StateBasisJacobian {
            basis: basis.clone(),
            r,
        };
        Ok(())
    }
}
