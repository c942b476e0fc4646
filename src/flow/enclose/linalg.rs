//! Fixed-size interval vectors and matrices of the engine's 6-dimensional state: sums, products,
//! verified inverses and Lohner's pivoted QR basis.

use super::*;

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

pub(crate) fn identity_imat() -> IMat {
    std::array::from_fn(|i| std::array::from_fn(|j| if i == j { I::one() } else { I::zero() }))
}
