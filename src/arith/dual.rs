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
}
