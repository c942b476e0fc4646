//! Forward-mode automatic differentiation with `N` directions.
//!
//! [`Dual<S, N>`] carries a value `v` and its partial derivatives `d[i] = ∂v/∂xᵢ` with respect to
//! `N` independent variables, over any [`Scalar`] `S`. With `S = f64` it computes derivatives;
//! with `S = Interval` it encloses them: every rule below is an arithmetic expression in `S`, so
//! inclusion isotonicity of `S` carries over to the value and to each partial derivative.
//!
//! Fixed-size arrays only: no allocation.

use crate::arith::scalar::Scalar;
use num_traits::{One, Zero};
use std::array;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A value with `N` partial derivatives.
#[derive(Clone, Debug)]
pub struct Dual<S, const N: usize> {
    /// The value.
    pub v: S,
    /// Partial derivatives with respect to the `N` variables.
    pub d: [S; N],
}

impl<S: Scalar, const N: usize> Dual<S, N> {
    /// The `i`-th independent variable with value `v` (derivative `eᵢ`).
    ///
    /// # Panics
    /// If `i >= N`.
    pub fn variable(v: S, i: usize) -> Self {
        assert!(
            i < N,
            "Dual::variable: index {i} out of range for {N} directions"
        );
        Dual {
            v,
            d: array::from_fn(|j| if j == i { S::one() } else { S::zero() }),
        }
    }

    /// A constant (all derivatives zero).
    pub fn constant(v: S) -> Self {
        Dual {
            v,
            d: array::from_fn(|_| S::zero()),
        }
    }
}

impl<S: Scalar, const N: usize> Add for Dual<S, N> {
    type Output = Self;
    fn add(self, rhs: Self) -> Self {
        let Dual { v: bv, d: bd } = rhs;
        let mut bd = bd.into_iter();
        Dual {
            v: self.v + bv,
            d: self.d.map(|a| a + bd.next().expect("N elements")),
        }
    }
}

impl<S: Scalar, const N: usize> Sub for Dual<S, N> {
    type Output = Self;
    fn sub(self, rhs: Self) -> Self {
        let Dual { v: bv, d: bd } = rhs;
        let mut bd = bd.into_iter();
        Dual {
            v: self.v - bv,
            d: self.d.map(|a| a - bd.next().expect("N elements")),
        }
    }
}

impl<S: Scalar, const N: usize> Mul for Dual<S, N> {
    type Output = Self;
    /// `(uv)' = u'v + uv'`.
    #[allow(clippy::suspicious_arithmetic_impl)]
    fn mul(self, rhs: Self) -> Self {
        let (a, b) = (&self, &rhs);
        Dual {
            v: a.v.clone() * b.v.clone(),
            d: array::from_fn(|i| a.d[i].clone() * b.v.clone() + a.v.clone() * b.d[i].clone()),
        }
    }
}

impl<S: Scalar, const N: usize> Div for Dual<S, N> {
    type Output = Self;
    /// `(u/v)' = (u' − (u/v)·v') / v`.
    #[allow(clippy::suspicious_arithmetic_impl)]
    fn div(self, rhs: Self) -> Self {
        let q = self.v.clone() / rhs.v.clone();
        let (a, b) = (&self, &rhs);
        let d = array::from_fn(|i| (a.d[i].clone() - q.clone() * b.d[i].clone()) / b.v.clone());
        Dual { v: q, d }
    }
}

impl<S: Scalar, const N: usize> Neg for Dual<S, N> {
    type Output = Self;
    fn neg(self) -> Self {
        Dual {
            v: -self.v,
            d: self.d.map(|x| -x),
        }
    }
}

impl<S: Scalar, const N: usize> Zero for Dual<S, N> {
    fn zero() -> Self {
        Dual::constant(S::zero())
    }
    fn is_zero(&self) -> bool {
        self.v.is_zero() && self.d.iter().all(Zero::is_zero)
    }
}

impl<S: Scalar, const N: usize> One for Dual<S, N> {
    fn one() -> Self {
        Dual::constant(S::one())
    }
}

impl<S: Scalar, const N: usize> Scalar for Dual<S, N> {
    fn from_exact(x: f64) -> Self {
        Dual::constant(S::from_exact(x))
    }

    /// `(sin u)' = cos u · u'`, `(cos u)' = −sin u · u'`, with one call of `S::sin_cos`.
    fn sin_cos(&self) -> (Self, Self) {
        let (s, c) = self.v.sin_cos();
        let ds = array::from_fn(|i| c.clone() * self.d[i].clone());
        let dc = array::from_fn(|i| -(s.clone() * self.d[i].clone()));
        (Dual { v: s, d: ds }, Dual { v: c, d: dc })
    }

    /// `(√u)' = u' / (2√u)`.
    fn sqrt(&self) -> Self {
        let r = self.v.sqrt();
        let two_r = r.clone() + r.clone();
        Dual {
            d: array::from_fn(|i| self.d[i].clone() / two_r.clone()),
            v: r,
        }
    }

    /// `(u²)' = 2u·u'`, with the value from `S::sqr` (tight for intervals).
    fn sqr(&self) -> Self {
        let two_v = self.v.clone() + self.v.clone();
        Dual {
            v: self.v.sqr(),
            d: array::from_fn(|i| two_v.clone() * self.d[i].clone()),
        }
    }

    fn mag(&self) -> f64 {
        self.v.mag()
    }
}

/// A value with a run-time number of partial derivatives, for models whose dimension is read
/// from a file. The rules are those of [`Dual`]; operands must carry the same number of
/// directions, except constants (no directions), which act as zero derivatives.
#[derive(Clone, Debug)]
pub struct DualVec<S> {
    /// The value.
    pub v: S,
    /// Partial derivatives; empty for a constant.
    pub d: Vec<S>,
}

impl<S: Scalar> DualVec<S> {
    /// The `i`-th of `n` independent variables with value `v`.
    pub fn variable(v: S, i: usize, n: usize) -> Self {
        DualVec {
            v,
            d: (0..n)
                .map(|j| if j == i { S::one() } else { S::zero() })
                .collect(),
        }
    }

    /// A constant (no derivatives).
    pub fn constant(v: S) -> Self {
        DualVec { v, d: Vec::new() }
    }

    /// The `i`-th partial derivative (zero for a constant).
    pub fn partial(&self, i: usize) -> S {
        self.d.get(i).cloned().unwrap_or_else(S::zero)
    }

    /// `f` applied to the partials pairwise (a missing partial is zero), written into `a`'s own
    /// storage when it is long enough (the operators take their operands by value, so this saves
    /// an allocation per operation).
    fn zip(mut a: Vec<S>, b: &[S], f: impl Fn(S, S) -> S) -> Vec<S> {
        if a.len() < b.len() {
            a.resize(b.len(), S::zero());
        }
        for (i, x) in a.iter_mut().enumerate() {
            let y = b.get(i).cloned().unwrap_or_else(S::zero);
            *x = f(std::mem::replace(x, S::zero()), y);
        }
        a
    }
}

impl<S: Scalar> Add for DualVec<S> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        DualVec {
            d: Self::zip(self.d, &o.d, |a, b| a + b),
            v: self.v + o.v,
        }
    }
}

impl<S: Scalar> Sub for DualVec<S> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        DualVec {
            d: Self::zip(self.d, &o.d, |a, b| a - b),
            v: self.v - o.v,
        }
    }
}

impl<S: Scalar> Mul for DualVec<S> {
    type Output = Self;
    #[allow(clippy::suspicious_arithmetic_impl)]
    fn mul(self, o: Self) -> Self {
        let d = if o.d.is_empty() {
            let mut d = self.d;
            for a in d.iter_mut() {
                *a = std::mem::replace(a, S::zero()) * o.v.clone();
            }
            d
        } else if self.d.is_empty() {
            let mut d = o.d;
            for b in d.iter_mut() {
                *b = self.v.clone() * std::mem::replace(b, S::zero());
            }
            d
        } else {
            let (sv, ov) = (self.v.clone(), o.v.clone());
            Self::zip(self.d, &o.d, |a, b| a * ov.clone() + sv.clone() * b)
        };
        DualVec { v: self.v * o.v, d }
    }
}

impl<S: Scalar> Div for DualVec<S> {
    type Output = Self;
    #[allow(clippy::suspicious_arithmetic_impl)]
    fn div(self, o: Self) -> Self {
        let q = self.v.clone() / o.v.clone();
        let d = if o.d.is_empty() {
            let mut d = self.d;
            for a in d.iter_mut() {
                *a = std::mem::replace(a, S::zero()) / o.v.clone();
            }
            d
        } else {
            Self::zip(self.d, &o.d, |a, b| (a - q.clone() * b) / o.v.clone())
        };
        DualVec { v: q, d }
    }
}

impl<S: Scalar> Neg for DualVec<S> {
    type Output = Self;
    fn neg(self) -> Self {
        DualVec {
            v: -self.v,
            d: self.d.into_iter().map(|x| -x).collect(),
        }
    }
}

impl<S: Scalar> Zero for DualVec<S> {
    fn zero() -> Self {
        DualVec::constant(S::zero())
    }
    fn is_zero(&self) -> bool {
        self.v.is_zero() && self.d.iter().all(Zero::is_zero)
    }
}

impl<S: Scalar> One for DualVec<S> {
    fn one() -> Self {
        DualVec::constant(S::one())
    }
}

impl<S: Scalar> Scalar for DualVec<S> {
    fn from_exact(x: f64) -> Self {
        DualVec::constant(S::from_exact(x))
    }
    fn sin_cos(&self) -> (Self, Self) {
        let (s, c) = self.v.sin_cos();
        let ds = self.d.iter().map(|d| c.clone() * d.clone()).collect();
        let dc = self.d.iter().map(|d| -(s.clone() * d.clone())).collect();
        (DualVec { v: s, d: ds }, DualVec { v: c, d: dc })
    }
    fn sqrt(&self) -> Self {
        let r = self.v.sqrt();
        let two_r = r.clone() + r.clone();
        DualVec {
            d: self.d.iter().map(|d| d.clone() / two_r.clone()).collect(),
            v: r,
        }
    }
    fn sqr(&self) -> Self {
        let two_v = self.v.clone() + self.v.clone();
        DualVec {
            v: self.v.sqr(),
            d: self.d.iter().map(|d| two_v.clone() * d.clone()).collect(),
        }
    }
    fn mag(&self) -> f64 {
        self.v.mag()
    }
    /// The partials `self'_i + (a'_i b + a b'_i)` in place (a constant's partials are zero, as
    /// in `*`), so the Taylor convolutions allocate nothing.
    fn add_product(mut self, a: &Self, b: &Self) -> Self {
        let n = a.d.len().max(b.d.len());
        if self.d.len() < n {
            self.d.resize(n, S::zero());
        }
        for (i, x) in self.d.iter_mut().enumerate().take(n) {
            let term = match (a.d.get(i), b.d.get(i)) {
                (Some(da), Some(db)) => da.clone() * b.v.clone() + a.v.clone() * db.clone(),
                (Some(da), None) => da.clone() * b.v.clone(),
                (None, Some(db)) => a.v.clone() * db.clone(),
                (None, None) => continue,
            };
            *x = std::mem::replace(x, S::zero()) + term;
        }
        self.v = self.v + a.v.clone() * b.v.clone();
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arith::interval::Interval;

    type D2 = Dual<f64, 2>;

    fn f<S: Scalar>(x: S, y: S) -> S {
        let (s, _) = (x.clone() * y.clone()).sin_cos();
        s + x / y
    }

    #[test]
    fn derivative_of_sin_xy_plus_x_over_y() {
        let (x, y) = (0.7, 1.3);
        let r = f(D2::variable(x, 0), D2::variable(y, 1));
        assert_eq!(r.v, f(x, y));
        let dx = (x * y).cos() * y + 1.0 / y;
        let dy = (x * y).cos() * x - x / (y * y);
        assert!((r.d[0] - dx).abs() < 1e-15 && (r.d[1] - dy).abs() < 1e-15);
    }

    #[test]
    fn interval_dual_encloses_f64_dual() {
        let (x, y) = (0.7, 1.3);
        let r = f(D2::variable(x, 0), D2::variable(y, 1));
        let ri = f(
            Dual::<Interval, 2>::variable(Interval::point(x), 0),
            Dual::<Interval, 2>::variable(Interval::point(y), 1),
        );
        for (a, b) in [(ri.v, r.v), (ri.d[0], r.d[0]), (ri.d[1], r.d[1])] {
            assert!(a.inflate(0.0, 1e-15).contains(b) && a.wid() < 1e-14);
        }
    }

    #[test]
    fn sqr_zero_one_constant() {
        let x = Dual::<f64, 1>::variable(3.0, 0);
        let s = x.sqr();
        assert_eq!((s.v, s.d[0]), (9.0, 6.0));
        assert!(Dual::<f64, 3>::zero().is_zero());
        assert!(!Dual::<f64, 3>::variable(0.0, 2).is_zero());
        let o = Dual::<f64, 1>::one() * x.clone() - Dual::from_exact(2.0);
        assert_eq!((o.v, o.d[0]), (1.0, 1.0));
        let n = -(x.clone() / Dual::constant(2.0));
        assert_eq!((n.v, n.d[0]), (-1.5, -0.5));
    }

    #[test]
    fn dual_vec_agrees_with_dual() {
        let (x, y) = (0.7, 1.3);
        let r = f(D2::variable(x, 0), D2::variable(y, 1));
        let rv = f(DualVec::variable(x, 0, 2), DualVec::variable(y, 1, 2));
        assert_eq!(rv.v, r.v);
        assert_eq!(rv.d, r.d.to_vec());
        // Constants mix with variables as zero derivatives.
        let c = DualVec::variable(2.0, 1, 2) * DualVec::constant(3.0) + DualVec::from_exact(1.0);
        assert_eq!((c.v, c.partial(0), c.partial(1)), (7.0, 0.0, 3.0));
        let q = DualVec::constant(1.0) / DualVec::variable(2.0, 0, 1);
        assert_eq!((q.v, q.partial(0)), (0.5, -0.25));
    }

    #[test]
    fn add_product_in_place_is_the_sum_of_the_product() {
        // Intervals with rounding in every operation: the in-place form must give the same
        // bounds as `s + a·b`, for variables and constants in every position.
        let iv = |lo: f64, hi: f64| Interval::new(lo, hi).unwrap();
        let var = |v: Interval, d: [Interval; 2]| DualVec { v, d: d.to_vec() };
        let values = [
            var(iv(0.1, 0.3), [iv(1.0, 1.1), iv(-0.7, 0.2)]),
            var(iv(-2.0, -1.9), [iv(0.3, 0.3), iv(1e-17, 3e-17)]),
            DualVec::constant(iv(1.0 / 3.0, 0.5)),
            DualVec::constant(iv(-0.1, 0.1)),
        ];
        let same = |x: &Interval, y: &Interval| x.inf() == y.inf() && x.sup() == y.sup();
        for s in &values {
            for a in &values {
                for b in &values {
                    let want = s.clone() + a.clone() * b.clone();
                    let got = s.clone().add_product(a, b);
                    assert!(same(&got.v, &want.v), "value {got:?} against {want:?}");
                    for i in 0..2 {
                        assert!(
                            same(&got.partial(i), &want.partial(i)),
                            "partial {i}: {got:?} against {want:?}"
                        );
                    }
                }
            }
        }
    }
}
