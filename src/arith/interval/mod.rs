//! Rigorous interval arithmetic for the proofs.
//!
//! [`Interval`] wraps [`inari::Interval`] (a closed interval of doubles whose arithmetic rounds
//! outward, IEEE 1788 set semantics) so that it can implement this crate's [`Scalar`] trait and the
//! `num-traits` / `nalgebra` traits (orphan rule).
//!
//! # Soundness conventions
//!
//! * Every operation returns an interval that contains the exact real result for every choice of
//!   real arguments in the input intervals (inclusion isotonicity, see [`crate::arith::scalar`]).
//! * No operation of this module produces an empty interval from non-empty inputs. Where the real
//!   operation is undefined for some inputs (division by an interval containing `0`), the result is
//!   the whole line, which every certain predicate treats as "unknown".
//! * Decisions are made only by *certain* predicates ([`Interval::is_certainly_positive`],
//!   [`Interval::subset`], …): `true` means proved, `false` means "not proved". They all return
//!   `false` for an empty interval. There is deliberately no `PartialOrd`.
//! * `sin`/`cos` are computed here ([`Interval::sin_cos`]) from correctly rounded `+ − × ÷`,
//!   exact floating-point transformations and Taylor bounds, because the default build of inari
//!   (without GMP/MPFR) has no elementary functions.
//! * The exact floating-point transformations assume the IEEE default rounding mode
//!   (round-to-nearest-even), which Rust guarantees (changing it is undefined behaviour in Rust).
//! * Decimal input is converted by [`Interval::from_decimal`] with exact integer arithmetic.

use crate::arith::scalar::Scalar;
use num_traits::{One, Zero};
use std::fmt;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

mod decimal;
mod sin_cos;
#[cfg(test)]
mod tests;

pub use decimal::{decimal_to_f64, DecimalError};
pub use sin_cos::SIN_COS_MAX_ARG;

type Iv = inari::Interval;

/// A closed interval `[inf, sup]` of doubles with outward-rounded arithmetic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval(pub inari::Interval);

/// Point interval of a finite double (internal; callers guarantee finiteness).
#[inline]
fn ipt(x: f64) -> Iv {
    debug_assert!(x.is_finite());
    Iv::try_from((x, x)).unwrap_or(Iv::ENTIRE)
}

// ---------------------------------------------------------------------------------------------
// Basic constructors, accessors and set operations
// ---------------------------------------------------------------------------------------------

impl Interval {
    /// The whole real line `[-∞, +∞]`.
    pub const ENTIRE: Self = Interval(Iv::ENTIRE);

    /// `[-1, 1]`, the range of `sin` and `cos`.
    const UNIT: Self = Interval(inari::const_interval!(-1.0, 1.0));

    /// The point interval `[x, x]`.
    ///
    /// # Panics
    /// If `x` is NaN or infinite (a point interval of a non-finite value is meaningless).
    #[inline]
    pub fn point(x: f64) -> Self {
        assert!(x.is_finite(), "Interval::point of a non-finite value {x}");
        Interval(ipt(x))
    }

    /// `[lo, hi]`, or `None` if `lo > hi`, either bound is NaN, `lo = +∞` or `hi = -∞`.
    #[inline]
    pub fn new(lo: f64, hi: f64) -> Option<Self> {
        Iv::try_from((lo, hi)).ok().map(Interval)
    }

    /// The whole real line `[-∞, +∞]`.
    #[inline]
    pub fn entire() -> Self {
        Self::ENTIRE
    }

    /// `true` if the interval is empty (never produced from non-empty inputs by this module).
    #[inline]
    pub fn is_empty(self) -> bool {
        self.0.is_empty()
    }

    /// Lower bound (exact; `+∞` for the empty interval).
    #[inline]
    pub fn inf(self) -> f64 {
        self.0.inf()
    }

    /// Upper bound (exact; `-∞` for the empty interval).
    #[inline]
    pub fn sup(self) -> f64 {
        self.0.sup()
    }

    /// An approximate midpoint (a double inside the interval when it is non-empty and bounded;
    /// NaN when empty). For steering only.
    #[inline]
    pub fn mid(self) -> f64 {
        self.0.mid()
    }

    /// An upper bound of the radius: every point is within `rad()` of `mid()`.
    #[inline]
    pub fn rad(self) -> f64 {
        self.0.rad()
    }

    /// The width `sup - inf`, rounded up.
    #[inline]
    pub fn wid(self) -> f64 {
        self.0.wid()
    }

    /// The magnitude `max |x|` over the interval (exact).
    #[inline]
    pub fn mag(self) -> f64 {
        self.0.mag()
    }

    /// The mignitude `min |x|` over the interval (exact).
    #[inline]
    pub fn mig(self) -> f64 {
        self.0.mig()
    }

    /// The convex hull of `self ∪ other`.
    #[inline]
    pub fn hull(self, other: Self) -> Self {
        Interval(self.0.convex_hull(other.0))
    }

    /// `self ∩ other`, or `None` if the intersection is empty.
    #[inline]
    pub fn intersect(self, other: Self) -> Option<Self> {
        let r = self.0.intersection(other.0);
        if r.is_empty() {
            None
        } else {
            Some(Interval(r))
        }
    }

    /// Certainly `self ⊆ other`: `true` only if `self` is non-empty and every point of `self`
    /// lies in `other`.
    #[inline]
    pub fn subset(self, other: Self) -> bool {
        !self.0.is_empty() && self.0.subset(other.0)
    }

    /// Certainly `self ⊂ int(other)` (the interior, strict on both sides unless unbounded):
    /// `true` only if `self` is non-empty. This is the hypothesis of Brouwer/Krawczyk-type
    /// existence tests.
    #[inline]
    pub fn interior(self, other: Self) -> bool {
        !self.0.is_empty() && self.0.interior(other.0)
    }

    /// `x ∈ self` (false for NaN).
    #[inline]
    pub fn contains(self, x: f64) -> bool {
        self.0.contains(x)
    }

    /// Certainly positive: non-empty and `inf > 0`.
    #[inline]
    pub fn is_certainly_positive(self) -> bool {
        !self.0.is_empty() && self.0.inf() > 0.0
    }

    /// Certainly negative: non-empty and `sup < 0`.
    #[inline]
    pub fn is_certainly_negative(self) -> bool {
        !self.0.is_empty() && self.0.sup() < 0.0
    }

    /// Certainly non-zero: certainly positive or certainly negative.
    #[inline]
    pub fn is_certainly_nonzero(self) -> bool {
        self.is_certainly_positive() || self.is_certainly_negative()
    }

    /// A superset of `self` widened on both sides by at least `abs + rel · mag(self)`.
    ///
    /// # Soundness
    /// The result contains `self` (the widening is computed with upward rounding).
    ///
    /// # Panics
    /// If `abs` or `rel` is negative or NaN.
    pub fn inflate(self, abs: f64, rel: f64) -> Self {
        assert!(
            abs >= 0.0 && rel >= 0.0,
            "inflate: negative or NaN widening"
        );
        if self.0.is_empty() {
            return self;
        }
        let d = (Iv::try_from((abs, abs)).unwrap_or(Iv::ENTIRE)
            + Iv::try_from((rel, rel)).unwrap_or(Iv::ENTIRE)
                * Iv::try_from((self.mag(), self.mag())).unwrap_or(Iv::ENTIRE))
        .sup();
        if !d.is_finite() {
            return Self::ENTIRE;
        }
        let lo = if self.inf().is_finite() {
            (ipt(self.inf()) - ipt(d)).inf()
        } else {
            self.inf()
        };
        let hi = if self.sup().is_finite() {
            (ipt(self.sup()) + ipt(d)).sup()
        } else {
            self.sup()
        };
        Interval::new(lo, hi).unwrap_or(Self::ENTIRE)
    }

    /// An enclosure of π (width one ulp).
    #[inline]
    pub fn pi() -> Self {
        Interval(Iv::PI)
    }

    /// An enclosure of π/2 (width one ulp).
    #[inline]
    pub fn frac_pi_2() -> Self {
        Interval(Iv::FRAC_PI_2)
    }

    /// `{|x| : x ∈ self}` (tight).
    #[inline]
    pub fn abs(self) -> Self {
        Interval(self.0.abs())
    }

    /// Square root on the domain `x ≥ 0`.
    ///
    /// # Soundness
    /// Encloses `√x` for every `x ∈ self` with `x ≥ 0` (IEEE 1788 domain restriction). If `self`
    /// has no point `≥ 0` the whole line is returned (no information, never empty). Where the
    /// proof needs `x ≥ 0` itself, use [`Interval::sqrt_checked`].
    pub fn sqrt(self) -> Self {
        if self.0.is_empty() {
            return self;
        }
        if self.sup() < 0.0 {
            return Self::ENTIRE;
        }
        Interval(self.0.sqrt())
    }

    /// Square root, only if `self` is certainly `≥ 0` (non-empty and `inf ≥ 0`); otherwise `None`.
    pub fn sqrt_checked(self) -> Option<Self> {
        if !self.0.is_empty() && self.inf() >= 0.0 {
            Some(Interval(self.0.sqrt()))
        } else {
            None
        }
    }

    /// The tight square `{x² : x ∈ self}` (never negative).
    #[inline]
    pub fn sqr(self) -> Self {
        let (a, b) = (self.0.inf(), self.0.sup());
        if a.is_finite() && b.is_finite() {
            let r = if a >= 0.0 {
                product_down_up(a, a)
                    .zip(product_down_up(b, b))
                    .map(|(l, u)| (l.0, u.1))
            } else if b <= 0.0 {
                product_down_up(b, b)
                    .zip(product_down_up(a, a))
                    .map(|(l, u)| (l.0, u.1))
            } else {
                product_down_up(a, a)
                    .zip(product_down_up(b, b))
                    .map(|(x, y)| (0.0, x.1.max(y.1)))
            };
            if let Some((lo, hi)) = r {
                if let Ok(iv) = Iv::try_from((lo + 0.0, hi + 0.0)) {
                    return Interval(iv);
                }
            }
        }
        Interval(self.0.sqr())
    }

    /// Splits at the midpoint into two halves whose union is `self` (they share `mid`).
    /// Returns `None` for empty, unbounded or point intervals.
    pub fn split_mid(self) -> Option<(Self, Self)> {
        if self.0.is_empty() || !self.inf().is_finite() || !self.sup().is_finite() {
            return None;
        }
        let m = self.mid();
        if !(self.inf() < m && m < self.sup()) {
            return None;
        }
        Some((Interval::new(self.inf(), m)?, Interval::new(m, self.sup())?))
    }
}

impl From<inari::Interval> for Interval {
    fn from(x: inari::Interval) -> Self {
        Interval(x)
    }
}

impl fmt::Display for Interval {
    /// `[inf, sup]` with the bounds in Rust's shortest round-trip notation (exact doubles).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            write!(f, "[empty]")
        } else {
            write!(f, "[{:e}, {:e}]", self.inf(), self.sup())
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Arithmetic
// ---------------------------------------------------------------------------------------------

// The hot operations (+, −, ×) are computed in round-to-nearest with error-free
// transformations, then moved one ulp outward exactly when the rounded result is not exact:
// TwoSum (Knuth, TAOCP vol. 2, §4.2.2) for sums and the FMA residual `fma(a, b, −ab)` for
// products (Muller et al., *Handbook of Floating-Point Arithmetic*, 2nd ed., §4.4). The results
// are the correctly rounded (tightest) bounds, the same as inari's, without inari's switches of
// the rounding mode (about 10–16 ns per operation on this target). Anything non-finite, and
// products in the underflow range where the FMA residual may be inexact, falls back to inari.
// Both are written without branches on the operands' signs or on the residuals (a product is
// the hull of its four endpoint products, each moved outward by a select), so that the series
// loops do not mispredict: this halved `certify`'s time against Moore's sign table.

/// Products with a magnitude below this may underflow; their residual is not trusted.
const PRODUCT_UNDERFLOW_GUARD: f64 = 1e-290;

/// TwoSum: `a + b = s + err` exactly, with `s` the rounded sum. The transformation is exact
/// unless an intermediate overflows (possible near ±MAX even when `s` is finite); an overflow
/// gives a non-finite `s` or `err`, and then inari decides. A zero or subnormal `s` is exact
/// (`err = 0`).
#[inline(always)]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    let err = (a - (s - bb)) + (b - bb);
    (s, err)
}

/// `(round_down(ab), round_up(ab))`, or `None` when the residual cannot be trusted.
#[inline(always)]
fn product_down_up(a: f64, b: f64) -> Option<(f64, f64)> {
    let p = a * b;
    if !p.is_finite() || (p.abs() < PRODUCT_UNDERFLOW_GUARD && p != 0.0) {
        return None;
    }
    if p == 0.0 && a != 0.0 && b != 0.0 {
        return None;
    }
    let e = a.mul_add(b, -p);
    let down = if e < 0.0 { p.next_down() } else { p };
    let up = if e > 0.0 { p.next_up() } else { p };
    Some((down, up))
}

/// `x` one double toward `−∞` when `err < 0` (the exact value `x + err` lies below it), else
/// `x`. For finite `x` with `x ≠ 0` whenever `err ≠ 0`, as the trusted products and sums are
/// (a residual `err ≠ 0` can only come with a nonzero rounded value).
#[inline(always)]
fn down_by(x: f64, err: f64) -> f64 {
    let step: i64 = if x > 0.0 { -1 } else { 1 };
    let below = f64::from_bits((x.to_bits() as i64).wrapping_add(step) as u64);
    if err < 0.0 {
        below
    } else {
        x
    }
}

/// `x` one double toward `+∞` when `err > 0`, else `x` (as [`down_by`]).
#[inline(always)]
fn up_by(x: f64, err: f64) -> f64 {
    let step: i64 = if x > 0.0 { 1 } else { -1 };
    let above = f64::from_bits((x.to_bits() as i64).wrapping_add(step) as u64);
    if err > 0.0 {
        above
    } else {
        x
    }
}

/// Whether the FMA residual of `u·v = p` is exact: `p` finite and not in the underflow range,
/// or an exact zero from a zero factor.
#[inline(always)]
fn product_trusted(p: f64, u: f64, v: f64) -> bool {
    let m = p.abs();
    (PRODUCT_UNDERFLOW_GUARD..=f64::MAX).contains(&m) | ((p == 0.0) & ((u == 0.0) | (v == 0.0)))
}

#[inline(always)]
fn min2(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}

#[inline(always)]
fn max2(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

/// `[a, b] × [c, d]` as the hull of the four endpoint products, each rounded outward exactly
/// (correctly rounded bounds, the same as Moore's sign table gives), without branches on the
/// signs. `None` when a product is non-finite or may have underflowed (then inari decides).
#[inline(always)]
fn fast_mul(x: Interval, y: Interval) -> Option<Interval> {
    let (a, b, c, d) = (x.0.inf(), x.0.sup(), y.0.inf(), y.0.sup());
    let (p1, p2, p3, p4) = (a * c, a * d, b * c, b * d);
    let trusted = product_trusted(p1, a, c)
        & product_trusted(p2, a, d)
        & product_trusted(p3, b, c)
        & product_trusted(p4, b, d);
    if !trusted {
        return None;
    }
    let (e1, e2, e3, e4) = (
        a.mul_add(c, -p1),
        a.mul_add(d, -p2),
        b.mul_add(c, -p3),
        b.mul_add(d, -p4),
    );
    let lo = min2(
        min2(down_by(p1, e1), down_by(p2, e2)),
        min2(down_by(p3, e3), down_by(p4, e4)),
    );
    let hi = max2(
        max2(up_by(p1, e1), up_by(p2, e2)),
        max2(up_by(p3, e3), up_by(p4, e4)),
    );
    // −0 bounds are harmless; normalise them for equality with inari's results.
    Some(Interval(Iv::try_from((lo + 0.0, hi + 0.0)).ok()?))
}

impl Add for Interval {
    type Output = Self;
    #[inline]
    fn add(self, rhs: Self) -> Self {
        let (a, b, c, d) = (self.0.inf(), self.0.sup(), rhs.0.inf(), rhs.0.sup());
        let (lo, lo_err) = two_sum(a, c);
        let (hi, hi_err) = two_sum(b, d);
        // Finite sums and residuals imply finite operands (an infinite one gives ±∞ or NaN).
        let finite = (lo.abs() <= f64::MAX)
            & (hi.abs() <= f64::MAX)
            & (lo_err.abs() <= f64::MAX)
            & (hi_err.abs() <= f64::MAX);
        if finite {
            if let Ok(r) = Iv::try_from((down_by(lo, lo_err) + 0.0, up_by(hi, hi_err) + 0.0)) {
                return Interval(r);
            }
        }
        Interval(self.0 + rhs.0)
    }
}

impl Sub for Interval {
    type Output = Self;
    #[inline]
    fn sub(self, rhs: Self) -> Self {
        self + (-rhs)
    }
}

impl Mul for Interval {
    type Output = Self;
    #[inline]
    fn mul(self, rhs: Self) -> Self {
        fast_mul(self, rhs).unwrap_or_else(|| Interval(self.0 * rhs.0))
    }
}

impl Div for Interval {
    type Output = Self;
    /// Division. If the divisor contains `0` the whole line is returned (never empty, never a
    /// half-line), so that a possibly undefined quotient can never take part in a proof.
    #[inline]
    fn div(self, rhs: Self) -> Self {
        if rhs.0.contains(0.0) {
            if self.0.is_empty() || rhs.0.is_empty() {
                return Interval(Iv::EMPTY);
            }
            return Self::ENTIRE;
        }
        Interval(self.0 / rhs.0)
    }
}

impl Neg for Interval {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Interval(-self.0)
    }
}

impl AddAssign for Interval {
    #[inline]
    fn add_assign(&mut self, rhs: Self) {
        *self = *self + rhs;
    }
}

impl SubAssign for Interval {
    #[inline]
    fn sub_assign(&mut self, rhs: Self) {
        *self = *self - rhs;
    }
}

impl MulAssign for Interval {
    #[inline]
    fn mul_assign(&mut self, rhs: Self) {
        *self = *self * rhs;
    }
}

impl DivAssign for Interval {
    #[inline]
    fn div_assign(&mut self, rhs: Self) {
        *self = *self / rhs;
    }
}

impl Zero for Interval {
    #[inline]
    fn zero() -> Self {
        Interval::point(0.0)
    }
    #[inline]
    fn is_zero(&self) -> bool {
        !self.0.is_empty() && self.inf() == 0.0 && self.sup() == 0.0
    }
}

impl One for Interval {
    #[inline]
    fn one() -> Self {
        Interval::point(1.0)
    }
}

impl Scalar for Interval {
    /// The point interval `[x, x]`.
    ///
    /// # Panics
    /// If `x` is not finite.
    #[inline]
    fn from_exact(x: f64) -> Self {
        Interval::point(x)
    }

    #[inline]
    fn sin_cos(&self) -> (Self, Self) {
        Interval::sin_cos(*self)
    }

    /// `√x` if `self` is certainly positive (inari's outward-rounded `sqrt`), else the whole line.
    #[inline]
    fn sqrt(&self) -> Self {
        if !self.0.is_empty() && self.inf() > 0.0 {
            Interval(self.0.sqrt())
        } else {
            Self::ENTIRE
        }
    }

    #[inline]
    fn sqr(&self) -> Self {
        Interval::sqr(*self)
    }

    #[inline]
    fn mag(&self) -> f64 {
        self.0.mag()
    }
}
