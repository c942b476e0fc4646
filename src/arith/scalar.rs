//! The scalar abstraction the walker model is written over.
//!
//! The model (`crate::models::gomes_ruina`) is generic over [`Scalar`] and written once. It is instantiated with
//! `f64` (fast search), with [`crate::arith::interval::Interval`] (proofs), with Taylor jets and with
//! the recording scalar of [`crate::flow::taylor`] (Taylor coefficients of the flow), and with duals
//! (derivatives).
//!
//! # Law for set-valued implementations
//!
//! For an interval-like implementation every operation must be *inclusion isotone*:
//! `x ∈ X, y ∈ Y ⇒ x ∘ y ∈ X ∘ Y`. No comparison is part of the trait: on intervals comparisons
//! are three-valued and belong where decisions are made, not in the model.

use num_traits::{One, Zero};
use std::fmt::Debug;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// Operations the walker equations use.
pub trait Scalar:
    Clone
    + Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Zero
    + One
{
    /// Exact embedding of a double. Only for constants that are exactly representable
    /// (small integers, halves); decimal inputs go through the parameter file's enclosures.
    fn from_exact(x: f64) -> Self;

    /// `(sin x, cos x)`, together because every use needs both and the series recurrences
    /// compute them jointly.
    fn sin_cos(&self) -> (Self, Self);

    /// `√x`. Interval implementations enclose `√x` for every `x` in the operand when the operand
    /// is certainly positive (`inf > 0`, where `√` is analytic), and return no information (the
    /// whole line) otherwise: the domain is never restricted silently, so a proof that meets
    /// `√` of a set reaching 0 or below fails instead of holding on a part of the set.
    fn sqrt(&self) -> Self;

    /// `x²`. Interval implementations should return the tight square (never negative).
    fn sqr(&self) -> Self {
        self.clone() * self.clone()
    }

    /// An approximate magnitude, for step control and diagnostics only, never for a proof.
    fn mag(&self) -> f64;

    /// `self + a·b`, grouped so (the same operations as `self + a.clone() * b.clone()`). Types
    /// that allocate override it to work in `self`'s storage.
    fn add_product(self, a: &Self, b: &Self) -> Self {
        self + a.clone() * b.clone()
    }
}

impl Scalar for f64 {
    #[inline]
    fn from_exact(x: f64) -> Self {
        x
    }
    #[inline]
    fn sin_cos(&self) -> (Self, Self) {
        f64::sin_cos(*self)
    }
    #[inline]
    fn sqrt(&self) -> Self {
        f64::sqrt(*self)
    }
    #[inline]
    fn sqr(&self) -> Self {
        self * self
    }
    #[inline]
    fn mag(&self) -> f64 {
        self.abs()
    }
}
