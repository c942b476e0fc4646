//! Temporary minimal duals (to be replaced by the full module).
use crate::scalar::Scalar;
use num_traits::{One, Zero};
use std::ops::{Add, Div, Mul, Neg, Sub};

#[derive(Clone, Debug)]
pub struct Dual<S, const N: usize> {
    pub v: S,
    pub d: [S; N],
}
impl<S: Scalar, const N: usize> Dual<S, N> {
    pub fn constant(v: S) -> Self {
        Dual { v, d: std::array::from_fn(|_| S::zero()) }
    }
    pub fn variable(v: S, i: usize) -> Self {
        let mut x = Self::constant(v);
        x.d[i] = S::one();
        x
    }
}
impl<S: Scalar, const N: usize> Add for Dual<S, N> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Dual { v: self.v + o.v, d: std::array::from_fn(|i| self.d[i].clone() + o.d[i].clone()) }
    }
}
impl<S: Scalar, const N: usize> Sub for Dual<S, N> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Dual { v: self.v - o.v, d: std::array::from_fn(|i| self.d[i].clone() - o.d[i].clone()) }
    }
}
impl<S: Scalar, const N: usize> Mul for Dual<S, N> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Dual {
            d: std::array::from_fn(|i| self.d[i].clone() * o.v.clone() + self.v.clone() * o.d[i].clone()),
            v: self.v * o.v,
        }
    }
}
impl<S: Scalar, const N: usize> Div for Dual<S, N> {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        let q = self.v / o.v.clone();
        Dual {
            d: std::array::from_fn(|i| (self.d[i].clone() - q.clone() * o.d[i].clone()) / o.v.clone()),
            v: q,
        }
    }
}
impl<S: Scalar, const N: usize> Neg for Dual<S, N> {
    type Output = Self;
    fn neg(self) -> Self {
        Dual { v: -self.v, d: self.d.map(|x| -x) }
    }
}
impl<S: Scalar, const N: usize> Zero for Dual<S, N> {
    fn zero() -> Self { Self::constant(S::zero()) }
    fn is_zero(&self) -> bool { false }
}
impl<S: Scalar, const N: usize> One for Dual<S, N> {
    fn one() -> Self { Self::constant(S::one()) }
}
impl<S: Scalar, const N: usize> Scalar for Dual<S, N> {
    fn from_exact(x: f64) -> Self { Self::constant(S::from_exact(x)) }
    fn sin_cos(&self) -> (Self, Self) {
        let (s, c) = self.v.sin_cos();
        (
            Dual { d: std::array::from_fn(|i| c.clone() * self.d[i].clone()), v: s.clone() },
            Dual { d: std::array::from_fn(|i| -(s.clone() * self.d[i].clone())), v: c },
        )
    }
    fn mag(&self) -> f64 { self.v.mag() }
}
