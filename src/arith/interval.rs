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
use num_bigint::BigUint;
use num_traits::{One, Zero};
use std::cmp::Ordering;
use std::fmt;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};
use std::sync::OnceLock;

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

// ---------------------------------------------------------------------------------------------
// Kernel arithmetic of sin/cos: next-after intervals and double-plus-error numbers
// ---------------------------------------------------------------------------------------------

/// A double `≥ succ(c)` for a finite `c` (the next double above `c`, or the one after).
///
/// The gap `succ(c) − c` is at most `2⁻⁵²|c| + 2⁻¹⁰⁷⁴`. With `φ = 2⁻⁵²(1 + 2⁻⁵²)` and
/// `η = 2⁻¹⁰⁷³`, `e = fl(φ|c| + η)` still exceeds that bound after its own rounding (relative
/// error ≤ 2⁻⁵³, or absolute ≤ 2⁻¹⁰⁷⁵ in the subnormal range), so `c + e ≥ succ(c)`; rounding
/// to nearest is monotone and fixes the double `succ(c)`, hence `fl(c + e) ≥ succ(c)`.
/// (Same idea as Rump, Zimmermann, Boldo & Melquiond, "Computing predecessor and successor in
/// rounding to nearest", BIT 49, 2009.) Branch-free, unlike `f64::next_up`.
#[inline(always)]
fn up(c: f64) -> f64 {
    debug_assert!(c.is_finite());
    c + c.abs().mul_add(UP_PHI, UP_ETA)
}

const UP_PHI: f64 = f64::from_bits(0x3cb0_0000_0000_0001); // 2^-52 (1 + 2^-52)
const UP_ETA: f64 = f64::from_bits(2); // 2^-1073

/// A double `≤ pred(c)` for a finite `c`; see [`up`].
#[inline(always)]
fn down(c: f64) -> f64 {
    debug_assert!(c.is_finite());
    c - c.abs().mul_add(UP_PHI, UP_ETA)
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

/// A real interval `[lo, hi]` with cheap outward rounding: each bound is computed in the default
/// round-to-nearest mode and then moved outward past the neighbouring double ([`up`], [`down`]).
/// Since a correctly rounded result is within half an ulp of the exact one, this brackets it.
/// It costs one or two ulps per operation, negligible for the tiny error terms it is used for,
/// and avoids switching the rounding mode (which is what makes inari's operations slow on CPUs
/// without AVX-512). Only finite bounds occur (the kernel's quantities are bounded).
#[derive(Clone, Copy, Debug)]
struct Niv {
    lo: f64,
    hi: f64,
}

impl Niv {
    const ZERO: Niv = Niv { lo: 0.0, hi: 0.0 };

    #[inline]
    fn point(x: f64) -> Self {
        Niv { lo: x, hi: x }
    }

    #[inline]
    fn from_iv(x: Iv) -> Self {
        Niv {
            lo: x.inf(),
            hi: x.sup(),
        }
    }

    #[inline]
    fn to_iv(self) -> Iv {
        Iv::try_from((self.lo, self.hi)).unwrap_or(Iv::ENTIRE)
    }

    #[inline]
    fn add(self, o: Self) -> Self {
        Niv {
            lo: down(self.lo + o.lo),
            hi: up(self.hi + o.hi),
        }
    }

    #[inline]
    fn neg(self) -> Self {
        Niv {
            lo: -self.hi,
            hi: -self.lo,
        }
    }

    #[inline]
    fn mul(self, o: Self) -> Self {
        let (a, b, c, d) = (
            self.lo * o.lo,
            self.lo * o.hi,
            self.hi * o.lo,
            self.hi * o.hi,
        );
        Niv {
            lo: down(min2(min2(a, b), min2(c, d))),
            hi: up(max2(max2(a, b), max2(c, d))),
        }
    }

    /// Multiplication by an interval `o` with `o.lo ≥ 0`.
    #[inline]
    fn mul_nonneg(self, o: Self) -> Self {
        debug_assert!(o.lo >= 0.0);
        let lo = if self.lo >= 0.0 {
            self.lo * o.lo
        } else {
            self.lo * o.hi
        };
        let hi = if self.hi >= 0.0 {
            self.hi * o.hi
        } else {
            self.hi * o.lo
        };
        Niv {
            lo: down(lo),
            hi: up(hi),
        }
    }

    /// Multiplication by a double.
    #[inline]
    fn scale(self, x: f64) -> Self {
        let (a, b) = (self.lo * x, self.hi * x);
        Niv {
            lo: down(min2(a, b)),
            hi: up(max2(a, b)),
        }
    }

    /// An upper bound of `max |e|` over the interval.
    #[inline]
    fn mag(self) -> f64 {
        max2(self.lo.abs(), self.hi.abs())
    }
}

/// The set `{hi + e : e ∈ err}`: a leading double plus a tiny interval error term.
///
/// Products and sums of the leading parts are split exactly with the error-free transformations
/// TwoSum (Knuth, TAOCP vol. 2, §4.2.2) and TwoProduct via FMA (Ogita, Rump & Oishi, "Accurate sum
/// and dot product", SIAM J. Sci. Comput. 26, 2005); everything else is interval arithmetic on the
/// error terms. Every operation returns a set containing all exact results, so the accuracy is
/// about twice the double precision while soundness never rests on a rounding-error analysis.
#[derive(Clone, Copy, Debug)]
struct Dd {
    hi: f64,
    err: Niv,
}

/// Bound under which the leading parts are kept (no overflow in the error-free transformations).
const DD_BIG: f64 = 1.0e300;
/// Bound above which an FMA product error is exactly representable (no underflow of the error).
const DD_TINY: f64 = 1.0e-280;

impl Dd {
    #[inline(always)]
    fn point(x: f64) -> Self {
        Dd {
            hi: x,
            err: Niv::ZERO,
        }
    }

    /// The set `x`, as its midpoint plus the offsets of the bounds (so that the error term stays
    /// small and the outward steps of [`Niv`] stay negligible).
    #[inline(always)]
    fn from_niv(x: Niv) -> Self {
        let m = 0.5 * x.lo + 0.5 * x.hi;
        Dd {
            hi: m,
            err: Niv {
                lo: down(x.lo - m),
                hi: up(x.hi - m),
            },
        }
    }

    /// `a + b` exactly, as `s + [e, e]` (TwoSum; exact in round-to-nearest without overflow).
    #[inline(always)]
    fn two_sum(a: f64, b: f64) -> Self {
        if a.is_nan() || b.is_nan() || a.abs() >= DD_BIG || b.abs() >= DD_BIG {
            return Dd::from_niv(Niv::point(a).add(Niv::point(b)));
        }
        let s = a + b;
        let bb = s - a;
        let e = (a - (s - bb)) + (b - bb);
        Dd {
            hi: s,
            err: Niv::point(e),
        }
    }

    /// `a · b` as `p + err` with `p = fl(a·b)` and `e = fma(a, b, −p) = fl(a·b − p)`. The FMA
    /// result is exact when `DD_TINY ≤ |p| < DD_BIG` (the error `a·b − p` is then a multiple of
    /// at least 2⁻¹⁰³⁵ with at most 53 significant bits); for smaller products it may be rounded
    /// (underflow), so it is widened to its neighbours. Huge or non-finite products are enclosed
    /// by interval multiplication.
    #[inline(always)]
    fn two_prod(a: f64, b: f64) -> Self {
        let p = a * b;
        let ap = p.abs();
        if (DD_TINY..DD_BIG).contains(&ap) {
            let e = a.mul_add(b, -p);
            Dd {
                hi: p,
                err: Niv::point(e),
            }
        } else if a == 0.0 || b == 0.0 {
            Dd::point(0.0)
        } else if ap < DD_TINY {
            let e = a.mul_add(b, -p);
            Dd {
                hi: p,
                err: Niv {
                    lo: down(e),
                    hi: up(e),
                },
            }
        } else {
            Dd::from_niv(Niv::point(a).scale(b))
        }
    }

    #[inline(always)]
    fn add(self, o: Self) -> Self {
        let s = Dd::two_sum(self.hi, o.hi);
        Dd {
            hi: s.hi,
            err: s.err.add(self.err.add(o.err)),
        }
    }

    #[inline(always)]
    fn neg(self) -> Self {
        Dd {
            hi: -self.hi,
            err: self.err.neg(),
        }
    }

    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        self.add(o.neg())
    }

    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        // (a + ea)(b + eb) = ab + a·eb + ea·(b + eb)
        let p = Dd::two_prod(self.hi, o.hi);
        let b_full = o.err.add(Niv::point(o.hi));
        Dd {
            hi: p.hi,
            err: p.err.add(o.err.scale(self.hi).add(self.err.mul(b_full))),
        }
    }

    /// A tight inari interval enclosing the set (one directed-rounding addition).
    #[inline(always)]
    fn to_iv(self) -> Iv {
        ipt(self.hi) + self.err.to_iv()
    }
}

// ---------------------------------------------------------------------------------------------
// sin / cos
// ---------------------------------------------------------------------------------------------

/// π/2 = P1 + P2 + P3 + P4 + τ with τ ∈ [TAU_LO, TAU_HI]. P1, P2, P3 have at most 32 significant
/// bits (so `k·Pi` is exact for `|k| < 2^21`), P4 is a full double. This is Cody & Waite's
/// multi-part constant (Muller, "Elementary Functions", 3rd ed. 2016, §11.2); the bits are
/// re-derived from Machin's formula with exact integers in the unit test
/// `pi_over_2_split_encloses_pi_over_2`.
const PIO2_P1: f64 = f64::from_bits(0x3ff9_21fb_5440_0000); // 0x1.921fb544p+0
const PIO2_P2: f64 = f64::from_bits(0x3dd0_b461_1a60_0000); // 0x1.0b4611a6p-34
const PIO2_P3: f64 = f64::from_bits(0x3ba3_198a_2e00_0000); // 0x1.3198a2ep-69
const PIO2_P4: f64 = f64::from_bits(0x397b_839a_2520_49c1); // 0x1.b839a252049c1p-104
const PIO2_TAU_LO: f64 = f64::from_bits(0x35f1_4cf9_8e80_4177); // 0x1.14cf98e804177p-160
const PIO2_TAU_HI: f64 = f64::from_bits(0x35f1_4cf9_8e80_4178); // 0x1.14cf98e804178p-160

/// Largest |x| reduced accurately; beyond it `sin_cos` returns `[−1, 1]` (still sound). It keeps
/// `|k| = |round(2x/π)| < 2^21`, where the products `k·P1`, `k·P2`, `k·P3` are exact.
pub const SIN_COS_MAX_ARG: f64 = 3.0e6;

/// Number of Taylor terms of each series (degrees ≤ 21 for sin, ≤ 20 for cos).
const TAYLOR_TERMS: usize = 11;
/// The first `DD_TERMS` terms of each series are evaluated in [`Dd`], the rest in [`Niv`]
/// (for `|r| ≤ π/4` that tail is below 3·10⁻⁸ relative, so its coarser rounding stays ~10⁻⁷ ulp).
const DD_TERMS: usize = 5;
const N_FACT: usize = 2 * TAYLOR_TERMS + 2;

struct SinCosTables {
    /// `1/n!` for `n < N_FACT` in [`Dd`] form.
    inv_fact: [Dd; N_FACT],
    /// The signed coefficients `(−1)^j / (2j+1)!` (sin) and `(−1)^j / (2j)!` (cos).
    sin_dd: [Dd; TAYLOR_TERMS],
    cos_dd: [Dd; TAYLOR_TERMS],
    /// The same as plain enclosures, for the tails.
    sin_tail: [Niv; TAYLOR_TERMS],
    cos_tail: [Niv; TAYLOR_TERMS],
    /// `τ`.
    tau: Niv,
}

/// `c/n` for a [`Dd`] `c` and a small positive integer `n`: `hi = fl(c.hi/n)`; the residual
/// `c.hi − n·hi` is a multiple of `ulp(hi)` of magnitude at most `n·ulp(hi)/2`, hence exactly
/// representable and computed exactly by the FMA; the error term is the interval quotient
/// `([residual] + c.err)/[n]`. (The unit test `dd_tables_are_exact_enclosures` re-checks the
/// resulting table with exact rationals.)
fn dd_div_small(c: Dd, n: f64) -> Dd {
    let hi = c.hi / n;
    let residual = (-n).mul_add(hi, c.hi);
    Dd {
        hi,
        err: Niv::from_iv((ipt(residual) + c.err.to_iv()) / ipt(n)),
    }
}

fn tables() -> &'static SinCosTables {
    static T: OnceLock<SinCosTables> = OnceLock::new();
    T.get_or_init(|| {
        let mut inv_fact = [Dd::point(1.0); N_FACT];
        for n in 1..N_FACT {
            inv_fact[n] = dd_div_small(inv_fact[n - 1], n as f64);
        }
        let signed = |j: usize, c: Dd| if j.is_multiple_of(2) { c } else { c.neg() };
        let sin_dd = std::array::from_fn(|j| signed(j, inv_fact[2 * j + 1]));
        let cos_dd = std::array::from_fn(|j| signed(j, inv_fact[2 * j]));
        let plain = |c: &Dd| Niv::from_iv(c.to_iv());
        SinCosTables {
            inv_fact,
            sin_tail: std::array::from_fn(|j| plain(&sin_dd[j])),
            cos_tail: std::array::from_fn(|j| plain(&cos_dd[j])),
            sin_dd,
            cos_dd,
            tau: Niv {
                lo: PIO2_TAU_LO,
                hi: PIO2_TAU_HI,
            },
        }
    })
}

/// A reduced argument: `x = k·π/2 + r` with the exact `r` in the set `r`, `|r| < 1.5 < π/2`.
#[derive(Clone, Copy, Debug)]
struct Reduced {
    k: i64,
    r: Dd,
    side: Side,
}

/// Where the exact `x` lies relative to the multiple `k·π/2`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Side {
    /// `x > k·π/2` proved.
    Above,
    /// `x < k·π/2` proved.
    Below,
    /// Not decided (only when `x` is exactly, or extremely close to, `k·π/2`).
    Unknown,
}

/// Cody–Waite reduction of a double `x` with `|x| ≤ SIN_COS_MAX_ARG`:
/// `r = x − k·(P1 + P2 + P3 + P4 + τ)`, every product and sum split exactly ([`Dd`]).
///
/// # Soundness
/// `x − k·π/2 ∈ r` for the returned `k` (any integer `k` would be sound; the nearest one makes
/// `|r| ≤ π/4 + tiny`), and `|r| < 1.5` is checked, so `Above` proves
/// `k·π/2 < x < (k+1)·π/2` and `Below` proves `(k−1)·π/2 < x < k·π/2`. The error term stays
/// ~2⁻¹⁰⁰ relative to `x`, so the side is decided for every double in range except `x = 0`.
fn reduce(x: f64) -> Option<Reduced> {
    if x.is_nan() || x.abs() > SIN_COS_MAX_ARG {
        return None;
    }
    let kf = (x * std::f64::consts::FRAC_2_PI).round();
    let mut r = Dd::point(x);
    if kf != 0.0 {
        r = r
            .sub(Dd::two_prod(kf, PIO2_P1))
            .sub(Dd::two_prod(kf, PIO2_P2))
            .sub(Dd::two_prod(kf, PIO2_P3))
            .sub(Dd::two_prod(kf, PIO2_P4));
        r.err = r.err.add(tables().tau.scale(-kf));
    }
    let ri = r.to_iv();
    if ri.is_empty() || ri.mag() >= 1.5 {
        return None; // never happens for the nearest k; stay sound regardless
    }
    let side = if ri.inf() > 0.0 {
        Side::Above
    } else if ri.sup() < 0.0 {
        Side::Below
    } else {
        Side::Unknown
    };
    Some(Reduced {
        k: kf as i64,
        r,
        side,
    })
}

/// An upper bound of `m^n / n!` for `m ≥ 0` (binary powering, every product rounded upward).
fn lagrange_bound(m: f64, n: usize) -> f64 {
    let mut acc = tables().inv_fact[n].to_iv().sup();
    let mut base = m;
    let mut e = n;
    while e > 0 {
        if e & 1 == 1 {
            acc = up(acc * base);
        }
        base = up(base * base);
        e >>= 1;
    }
    acc
}

/// Enclosures of `(sin r, cos r)` for every exact `r` in the set `r` (meant for `|r| ≲ π/4`).
///
/// `sin r = r·(1 − r²/3! + r⁴/5! − …)` and `cos r = 1 − r²/2! + r⁴/4! − …` are truncated after
/// [`TAYLOR_TERMS`] terms and evaluated by Horner's rule, the first [`DD_TERMS`] terms in
/// [`Dd`], the tails (relative size below 3·10⁻⁸) in [`Niv`] interval arithmetic. Every
/// derivative of sin and cos is bounded by 1, so the Lagrange remainder of the polynomial of
/// degree `n − 1` is at most `|r|ⁿ/n!` (Tucker, "Validated Numerics", Princeton 2011, ch. 3–4);
/// it is added as `[−R, R]`.
fn sin_cos_kernel(r: Dd) -> (Iv, Iv) {
    let t = tables();
    let n = TAYLOR_TERMS;
    // u = r² ≥ 0, so its plain enclosure may be cut at 0.
    let u = r.mul(r);
    let mut ui = u.err.add(Niv::point(u.hi));
    ui.lo = max2(ui.lo, 0.0);
    ui.hi = max2(ui.hi, 0.0);
    let rmag = up(r.hi.abs() + r.err.mag());

    let d = DD_TERMS;
    // sin r = r·S(u), S(u) = Σ_{j<n} (−1)^j u^j / (2j+1)!, by Horner: tail in Niv, head in Dd.
    let mut ts = t.sin_tail[n - 1];
    for j in (d..n - 1).rev() {
        ts = t.sin_tail[j].add(ts.mul_nonneg(ui));
    }
    let mut p = Dd::from_niv(ts);
    for j in (0..d).rev() {
        p = t.sin_dd[j].add(u.mul(p));
    }
    let mut s = r.mul(p);
    let rs = lagrange_bound(rmag, 2 * n + 1);
    s.err = s.err.add(Niv { lo: -rs, hi: rs });

    // cos r = C(u), C(u) = Σ_{j<n} (−1)^j u^j / (2j)!.
    let mut tc = t.cos_tail[n - 1];
    for j in (d..n - 1).rev() {
        tc = t.cos_tail[j].add(tc.mul_nonneg(ui));
    }
    let mut c = Dd::from_niv(tc);
    for j in (0..d).rev() {
        c = t.cos_dd[j].add(u.mul(c));
    }
    let rc = lagrange_bound(rmag, 2 * n);
    c.err = c.err.add(Niv { lo: -rc, hi: rc });

    (s.to_iv(), c.to_iv())
}

/// Below this magnitude [`sin_cos_tiny`] is used.
const TINY_ARG: f64 = f64::from_bits(0x3e10_0000_0000_0000); // 2^-30

/// The tightest enclosures of `(sin x, cos x)` for a double `0 < |x| < 2⁻³⁰`.
///
/// For `0 < x`: `x − x³/6 < sin x < x` and `1 − x²/2 < cos x < 1` (alternating series with
/// decreasing terms). The gap below `x` is at least `max(2⁻⁵³x, 2⁻¹⁰⁷⁴) > x³/6`, and the gap
/// below 1 is `2⁻⁵³ > x²/2`, so `sin x ∈ [pred(x), x]` and `cos x ∈ [pred(1), 1]`; sin is odd.
fn sin_cos_tiny(x: f64) -> (Iv, Iv) {
    let s = if x > 0.0 {
        (x.next_down(), x)
    } else {
        (x, x.next_up())
    };
    let s = Iv::try_from(s).unwrap_or(Interval::UNIT.0);
    let c = Iv::try_from((1.0f64.next_down(), 1.0)).unwrap_or(Interval::UNIT.0);
    (s, c)
}

/// `(sin x, cos x)` for a reduced point: the quadrant `k mod 4` applied to the kernel.
fn sin_cos_reduced(red: &Reduced) -> (Iv, Iv) {
    let r = red.r;
    if red.k == 0 && r.err.lo == 0.0 && r.err.hi == 0.0 && r.hi != 0.0 && r.hi.abs() < TINY_ARG {
        return sin_cos_tiny(r.hi);
    }
    let (s, c) = sin_cos_kernel(r);
    match red.k.rem_euclid(4) {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

impl Interval {
    /// Rigorous enclosures of `(sin X, cos X) = ({sin x : x ∈ X}, {cos x : x ∈ X})`.
    ///
    /// # Method
    /// 1. Each endpoint `x` is reduced, `x = k·π/2 + r`, with a four-part Cody–Waite
    ///    representation of π/2 and error-free transformations, so `r` is known to ~2⁻¹⁰⁰
    ///    relative for `|x| ≤` [`SIN_COS_MAX_ARG`] (Muller, "Elementary Functions", ch. 11).
    /// 2. `sin r`, `cos r` are Taylor polynomials in double-plus-error arithmetic with a
    ///    rigorous Lagrange remainder (Tucker, "Validated Numerics", 2011), so a point argument
    ///    gets an enclosure one ulp wide (the tightest possible: `sin x`, `cos x` are irrational
    ///    for doubles `x ≠ 0`).
    /// 3. For a non-point `X = [a, b]`, the critical points of sin and cos are the multiples
    ///    `m·π/2`; which of them lie in `[a, b]` is decided from the signs of the reduced
    ///    endpoints (undecided ones are included). Between consecutive critical points both
    ///    functions are monotone, so the range is the hull of the endpoint enclosures and of the
    ///    extreme values `±1` at the included critical points. Four or more critical points (in
    ///    particular whenever `b − a ≥ 2π`) give `[−1, 1]`.
    /// 4. Every result is intersected with `[−1, 1]`.
    ///
    /// Unbounded, non-finite or too large (`|x| >` [`SIN_COS_MAX_ARG`]) arguments give
    /// `([−1, 1], [−1, 1])`; the empty interval gives empty results.
    ///
    /// # Soundness
    /// For every real `x ∈ X`, `sin x` lies in the first and `cos x` in the second result.
    pub fn sin_cos(self) -> (Self, Self) {
        if self.0.is_empty() {
            return (self, self);
        }
        let unit = (Self::UNIT, Self::UNIT);
        let (a, b) = (self.inf(), self.sup());
        if a == 0.0 && b == 0.0 {
            return (Interval::point(0.0), Interval::point(1.0));
        }
        let (Some(ra), Some(rb)) = (reduce(a), reduce(b)) else {
            return unit;
        };
        if a == b {
            let (s, c) = sin_cos_reduced(&ra);
            return (clamp_unit(s), clamp_unit(c));
        }
        // Smallest m with m·π/2 ≥ a and largest m with m·π/2 ≤ b (supersets when undecided).
        let m_min = if ra.side == Side::Above {
            ra.k + 1
        } else {
            ra.k
        };
        let m_max = if rb.side == Side::Below {
            rb.k - 1
        } else {
            rb.k
        };
        if m_max - m_min >= 3 {
            return unit;
        }
        let (sa, ca) = sin_cos_reduced(&ra);
        let (sb, cb) = sin_cos_reduced(&rb);
        let mut s = sa.convex_hull(sb);
        let mut c = ca.convex_hull(cb);
        let one = ipt(1.0);
        for m in m_min..=m_max {
            match m.rem_euclid(4) {
                0 => c = c.convex_hull(one),  // cos(2jπ) = 1
                1 => s = s.convex_hull(one),  // sin(π/2 + 2jπ) = 1
                2 => c = c.convex_hull(-one), // cos(π + 2jπ) = −1
                _ => s = s.convex_hull(-one), // sin(3π/2 + 2jπ) = −1
            }
        }
        (clamp_unit(s), clamp_unit(c))
    }

    /// `sin X`; see [`Interval::sin_cos`].
    pub fn sin(self) -> Self {
        self.sin_cos().0
    }

    /// `cos X`; see [`Interval::sin_cos`].
    pub fn cos(self) -> Self {
        self.sin_cos().1
    }
}

/// `x ∩ [−1, 1]` (sound for sin/cos enclosures: the true values lie in both).
fn clamp_unit(x: Iv) -> Interval {
    let r = x.intersection(Interval::UNIT.0);
    if r.is_empty() {
        // Cannot happen for a true enclosure; stay sound regardless.
        Interval::UNIT
    } else {
        Interval(r)
    }
}

// ---------------------------------------------------------------------------------------------
// Decimal input
// ---------------------------------------------------------------------------------------------

/// Why a decimal literal was rejected.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum DecimalError {
    /// The text is empty (after trimming whitespace).
    #[error("empty number literal")]
    Empty,
    /// The text is not a TOML decimal number literal.
    #[error("malformed decimal literal `{text}`: {reason}")]
    Malformed {
        /// The offending text.
        text: String,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// `inf` or `nan` (with or without sign).
    #[error("`{0}` is not a finite number")]
    NotFinite(String),
    /// The magnitude exceeds the largest finite double.
    #[error("decimal literal `{0}` is outside the range of finite doubles")]
    OutOfRange(String),
}

/// A parsed literal: the value is `(-1)^neg · digits · 10^exp10`.
struct DecimalParts {
    neg: bool,
    /// All mantissa digits (integer then fraction), leading zeros removed, no underscores.
    digits: String,
    exp10: i64,
}

/// Reads a run of digits in which single underscores may separate digits (TOML rule).
/// Returns the digits without underscores and the rest of the input.
fn digit_run<'a>(s: &'a str, text: &str) -> Result<(String, &'a str), DecimalError> {
    let bytes = s.as_bytes();
    let mut out = String::new();
    let mut i = 0;
    let mut prev_digit = false;
    while i < bytes.len() {
        let ch = bytes[i];
        if ch.is_ascii_digit() {
            out.push(ch as char);
            prev_digit = true;
        } else if ch == b'_' {
            let next_digit = bytes.get(i + 1).is_some_and(|c| c.is_ascii_digit());
            if !prev_digit || !next_digit {
                return Err(malformed(text, "an underscore must be between two digits"));
            }
            prev_digit = false;
        } else {
            break;
        }
        i += 1;
    }
    if out.is_empty() {
        return Err(malformed(text, "expected a digit"));
    }
    Ok((out, &s[i..]))
}

fn malformed(text: &str, reason: &'static str) -> DecimalError {
    DecimalError::Malformed {
        text: text.to_string(),
        reason,
    }
}

/// Parses a TOML decimal number literal (integer or float; no hex/octal/binary, no inf/nan).
fn parse_decimal(text: &str) -> Result<DecimalParts, DecimalError> {
    let t = text.trim();
    if t.is_empty() {
        return Err(DecimalError::Empty);
    }
    let (neg, body) = match t.as_bytes()[0] {
        b'+' => (false, &t[1..]),
        b'-' => (true, &t[1..]),
        _ => (false, t),
    };
    if matches!(body, "inf" | "nan") {
        return Err(DecimalError::NotFinite(t.to_string()));
    }
    let (int_digits, rest) = digit_run(body, t)?;
    if int_digits.len() > 1 && int_digits.starts_with('0') {
        return Err(malformed(t, "leading zeros are not allowed"));
    }
    let (frac_digits, rest) = if let Some(r) = rest.strip_prefix('.') {
        digit_run(r, t)?
    } else {
        (String::new(), rest)
    };
    let (exp, rest) = if let Some(r) = rest.strip_prefix(['e', 'E']) {
        let (eneg, r) = match r.as_bytes().first() {
            Some(b'+') => (false, &r[1..]),
            Some(b'-') => (true, &r[1..]),
            _ => (false, r),
        };
        let (edigits, r) = digit_run(r, t)?;
        // Saturate: beyond 10^15 the value is certainly zero-like or out of range.
        let trimmed = edigits.trim_start_matches('0');
        let mag: i64 = if trimmed.len() > 15 {
            1_000_000_000_000_000
        } else if trimmed.is_empty() {
            0
        } else {
            trimmed.parse().expect("at most 15 ASCII digits")
        };
        (if eneg { -mag } else { mag }, r)
    } else {
        (0, rest)
    };
    if !rest.is_empty() {
        return Err(malformed(t, "unexpected trailing characters"));
    }
    let frac_len = frac_digits.len() as i64;
    let mut digits = int_digits;
    digits.push_str(&frac_digits);
    let digits = digits.trim_start_matches('0').to_string();
    Ok(DecimalParts {
        neg,
        digits,
        exp10: exp - frac_len,
    })
}

/// `x = m · 2^q` exactly, for a finite `x ≥ 0`.
fn f64_parts(x: f64) -> (u64, i64) {
    let bits = x.to_bits();
    let e = ((bits >> 52) & 0x7ff) as i64;
    let f = bits & ((1u64 << 52) - 1);
    if e == 0 {
        (f, -1074)
    } else {
        (f | (1u64 << 52), e - 1075)
    }
}

/// Exact comparison of `m10 · 10^e10` (with `m10 > 0`) against a finite double `c ≥ 0`.
fn cmp_decimal_f64(m10: &BigUint, e10: i64, c: f64) -> Ordering {
    if c == 0.0 {
        return Ordering::Greater;
    }
    let (m2, q) = f64_parts(c);
    let ten = BigUint::from(10u32);
    // m10·10^e10 vs m2·2^q, both sides multiplied by 10^max(-e10,0)·2^max(-q,0).
    let mut lhs = m10.clone();
    let mut rhs = BigUint::from(m2);
    if e10 >= 0 {
        lhs *= ten.pow(e10 as u32);
    } else {
        rhs *= ten.pow((-e10) as u32);
    }
    if q >= 0 {
        rhs <<= q as u64;
    } else {
        lhs <<= (-q) as u64;
    }
    lhs.cmp(&rhs)
}

/// Converts a TOML decimal literal to the nearest double (ties to even), for the `f64` path.
///
/// Accepts exactly the literals accepted by [`Interval::from_decimal`] and rejects the same ones.
pub fn decimal_to_f64(text: &str) -> Result<f64, DecimalError> {
    let parts = parse_decimal(text)?;
    // Validates the range exactly, like `from_decimal`.
    Interval::from_parts(&parts, text)?;
    let normalized = format!(
        "{}{}e{}",
        if parts.neg { "-" } else { "" },
        if parts.digits.is_empty() {
            "0"
        } else {
            &parts.digits
        },
        parts.exp10
    );
    // Rust's float parsing is correctly rounded (round half to even).
    let v: f64 = normalized
        .parse()
        .map_err(|_| malformed(text, "not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(DecimalError::OutOfRange(text.trim().to_string()))
    }
}

impl Interval {
    /// The interval as two decimals of `digits` significant digits, rounded outward: the
    /// printed interval contains this one (each end is checked against the exact value of the
    /// decimal printed, and moved one unit in the last digit outward until it does).
    pub fn outward_decimals(self, digits: usize) -> (String, String) {
        let digits = digits.clamp(1, 17);
        let end = |x: f64, up: bool| -> String {
            if !x.is_finite() {
                return format!("{x}");
            }
            let outward = |text: &str| {
                Interval::from_decimal(text)
                    .is_ok_and(|d| if up { d.inf() >= x } else { d.sup() <= x })
            };
            let mut text = format!("{:.*e}", digits - 1, x);
            for _ in 0..4 {
                if outward(&text) {
                    return text;
                }
                // One unit in the last printed digit outward.
                let (mantissa, exp) = text.split_once('e').unwrap_or((&text, "0"));
                let m: f64 = mantissa.parse().unwrap_or(0.0);
                let unit = 10f64.powi(-(digits as i32 - 1));
                let m2 = if up { m + unit } else { m - unit };
                text = format!("{:.*}e{exp}", digits - 1, m2);
            }
            if outward(&text) {
                return text;
            }
            // Never reached in practice; the double's exact decimal expansion is always outward.
            let exact = format!("{x:.1100e}");
            let (mantissa, exp) = exact.split_once('e').unwrap_or((&exact, "0"));
            format!(
                "{}e{exp}",
                mantissa.trim_end_matches('0').trim_end_matches('.')
            )
        };
        (end(self.inf(), false), end(self.sup(), true))
    }

    /// The enclosure of the decimal a setting means: the shortest decimal that rounds to `x`
    /// (what `{x}` prints, so `0.6` for the double nearest 0.6), enclosed exactly. A threshold
    /// written as an f64 literal then enters a proof as the real number written, not as its
    /// nearest double. A non-finite `x` gives the whole line.
    pub fn of_shortest_decimal(x: f64) -> Interval {
        Interval::from_decimal(&format!("{x:e}")).unwrap_or_else(|_| Interval::entire())
    }

    /// The tightest interval of doubles containing the exact decimal number written in `text`, a
    /// TOML number literal: optional sign, integer digits (no leading zeros, single underscores
    /// between digits allowed), optional `.` and fraction digits, optional exponent
    /// `e`/`E` with optional sign. The result is a point interval exactly when the decimal value
    /// is a double, and otherwise has width one ulp.
    ///
    /// Rejects empty or malformed text, `inf`/`nan`, and values whose magnitude exceeds the
    /// largest finite double. Magnitudes below the smallest subnormal give `[0, 2⁻¹⁰⁷⁴]` (or its
    /// negative).
    ///
    /// # Soundness
    /// The candidate double comes from Rust's parser, but the bounds are *proved*: the exact
    /// rational value of the literal is compared with the candidate (and its neighbours) using
    /// big-integer arithmetic, so the result contains the exact value even if the parser erred.
    pub fn from_decimal(text: &str) -> Result<Interval, DecimalError> {
        let parts = parse_decimal(text)?;
        Interval::from_parts(&parts, text)
    }

    fn from_parts(parts: &DecimalParts, text: &str) -> Result<Interval, DecimalError> {
        if parts.digits.is_empty() {
            return Ok(Interval::point(0.0));
        }
        let out_of_range = || DecimalError::OutOfRange(text.trim().to_string());
        let nd = parts.digits.len() as i64;
        // |v| ∈ [10^(nd−1+e10), 10^(nd+e10)).
        let (lo, hi) = if nd - 1 + parts.exp10 > 308 {
            return Err(out_of_range());
        } else if nd + parts.exp10 < -324 {
            // |v| < 10^-324 < 2^-1074, the smallest positive double.
            (0.0, f64::from_bits(1))
        } else {
            let m10: BigUint = parts.digits.parse().expect("ASCII digits");
            let e10 = parts.exp10;
            let candidate: f64 = format!("{}e{}", parts.digits, e10)
                .parse()
                .map_err(|_| malformed(text, "not a number"))?;
            if !candidate.is_finite() {
                return Err(out_of_range());
            }
            let cmp = |c: f64| cmp_decimal_f64(&m10, e10, c);
            match cmp(candidate) {
                Ordering::Equal => (candidate, candidate),
                Ordering::Less => {
                    // v < hi: walk down until lo ≤ v (one step if the candidate is the nearest).
                    let mut hi = candidate;
                    let mut lo = hi.next_down();
                    loop {
                        match cmp(lo) {
                            Ordering::Less => {
                                hi = lo;
                                lo = lo.next_down();
                            }
                            Ordering::Equal => break (lo, lo),
                            Ordering::Greater => break (lo, hi),
                        }
                    }
                }
                Ordering::Greater => {
                    let mut lo = candidate;
                    let mut hi = lo.next_up();
                    loop {
                        if !hi.is_finite() {
                            return Err(out_of_range());
                        }
                        match cmp(hi) {
                            Ordering::Greater => {
                                lo = hi;
                                hi = hi.next_up();
                            }
                            Ordering::Equal => break (hi, hi),
                            Ordering::Less => break (lo, hi),
                        }
                    }
                }
            }
        };
        let (lo, hi) = if parts.neg { (-hi, -lo) } else { (lo, hi) };
        Ok(Interval::new(lo, hi).expect("ordered finite bounds"))
    }
}

// ---------------------------------------------------------------------------------------------
// Tests
// ---------------------------------------------------------------------------------------------

#[cfg(test)]
mod tests {
    use super::*;
    use num_bigint::{BigInt, Sign};

    /// `x` as an exact rational `num / 2^shift` with a common shift (for small tests).
    fn f64_scaled(x: f64, shift: u64) -> BigInt {
        let (m, q) = f64_parts(x.abs());
        let mut v = BigInt::from(m);
        let s = q + shift as i64;
        assert!(s >= 0, "shift too small");
        v <<= s as u64;
        if x < 0.0 {
            -v
        } else {
            v
        }
    }

    /// `floor(2^bits · atan(1/n))` approximately, with the number of terms used (error ≤ terms+1).
    fn atan_inv_scaled(n: u32, bits: u64) -> (BigInt, u64) {
        let one = BigInt::from(1) << bits;
        let n2 = BigInt::from(n * n);
        let mut power = BigInt::from(n); // n^(2k+1)
        let mut sum = BigInt::from(0);
        let mut k = 0u64;
        loop {
            let term = &one / (&power * BigInt::from(2 * k + 1));
            if term.sign() == Sign::NoSign {
                break;
            }
            if k.is_multiple_of(2) {
                sum += term;
            } else {
                sum -= term;
            }
            power *= &n2;
            k += 1;
        }
        (sum, k)
    }

    /// Rigorous bounds `lo ≤ π·2^bits ≤ hi` from Machin's formula π = 16 atan(1/5) − 4 atan(1/239).
    fn pi_scaled_bounds(bits: u64) -> (BigInt, BigInt) {
        let (a5, k5) = atan_inv_scaled(5, bits);
        let (a239, k239) = atan_inv_scaled(239, bits);
        let approx = a5 * 16 - a239 * 4;
        let err = BigInt::from(16 * (k5 + 1) + 4 * (k239 + 1));
        (&approx - &err, &approx + &err)
    }

    #[test]
    fn pi_over_2_split_encloses_pi_over_2() {
        let bits = 400;
        let (lo, hi) = pi_scaled_bounds(bits);
        // π/2 ∈ [lo, hi] / 2^(bits+1)
        let s = bits + 1;
        let parts: BigInt = [PIO2_P1, PIO2_P2, PIO2_P3, PIO2_P4]
            .iter()
            .map(|&p| f64_scaled(p, s))
            .sum();
        assert!(&parts + f64_scaled(PIO2_TAU_LO, s) <= lo);
        assert!(&parts + f64_scaled(PIO2_TAU_HI, s) >= hi);
        // Parts have at most 32 significant bits.
        for p in [PIO2_P1, PIO2_P2, PIO2_P3] {
            let (m, _) = f64_parts(p);
            assert!(64 - m.leading_zeros() - m.trailing_zeros() <= 32);
        }
        // inari's π and π/2 enclosures.
        let pi = Interval::pi();
        assert!(f64_scaled(pi.inf(), bits) <= lo && f64_scaled(pi.sup(), bits) >= hi);
        let h = Interval::frac_pi_2();
        assert!(f64_scaled(h.inf(), s) <= lo && f64_scaled(h.sup(), s) >= hi);
    }

    #[test]
    fn dd_tables_are_exact_enclosures() {
        // 1/n! ∈ hi + err ⇔ n!·(hi + err.lo) ≤ 1 ≤ n!·(hi + err.hi), checked exactly.
        let shift = 1300;
        let t = tables();
        let mut fact = BigInt::from(1);
        for (n, c) in t.inv_fact.iter().enumerate() {
            if n > 0 {
                fact *= n as u64;
            }
            let one = BigInt::from(1) << shift;
            let lo = (f64_scaled(c.hi, shift) + f64_scaled(c.err.lo, shift)) * &fact;
            let hi = (f64_scaled(c.hi, shift) + f64_scaled(c.err.hi, shift)) * &fact;
            assert!(lo <= one && one <= hi, "1/{n}!");
            // Twice double precision.
            assert!(c.err.hi - c.err.lo <= c.hi * 1e-29, "1/{n}!: {c:?}");
        }
        for j in 0..TAYLOR_TERMS {
            let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
            assert_eq!(t.sin_dd[j].hi, sign * t.inv_fact[2 * j + 1].hi);
            assert_eq!(t.cos_dd[j].hi, sign * t.inv_fact[2 * j].hi);
            assert!(t.sin_tail[j].to_iv().contains(t.sin_dd[j].hi));
            assert!(t.cos_tail[j].to_iv().contains(t.cos_dd[j].hi));
        }
    }

    #[test]
    fn two_sum_two_prod_are_exact() {
        let shift = 1200;
        for &(a, b) in &[(1.0, 1e-17), (0.1, 0.2), (1e10, -3.3e-7), (-2.5, 2.5)] {
            let s = Dd::two_sum(a, b);
            assert_eq!(s.err.lo, s.err.hi);
            assert_eq!(
                f64_scaled(s.hi, shift) + f64_scaled(s.err.lo, shift),
                f64_scaled(a, shift) + f64_scaled(b, shift)
            );
            let p = Dd::two_prod(a, b);
            assert_eq!(p.err.lo, p.err.hi);
            assert_eq!(
                f64_scaled(p.hi, 2 * shift) + f64_scaled(p.err.lo, 2 * shift),
                f64_scaled(a, shift) * f64_scaled(b, shift)
            );
        }
        // Tiny products fall back to an interval enclosure.
        let p = Dd::two_prod(1e-200, 1e-200);
        assert!(p.to_iv().contains(0.0) && p.to_iv().sup() > 0.0);
    }

    fn ulp(x: f64) -> f64 {
        let a = x.abs();
        a.next_up() - a
    }

    #[test]
    fn sin_cos_thin_points_are_tight() {
        for &x in &[
            0.7,
            3.0,
            100.0,
            -0.3,
            1e-8,
            std::f64::consts::FRAC_PI_2,
            std::f64::consts::PI,
            10.0,
            -10.0,
            0.785,
            2.356,
            1e5,
            2.9e6,
            7.0921936459584005, // true sin within 3e-20 of a double
        ] {
            let (s, c) = Interval::point(x).sin_cos();
            assert!(
                s.contains(x.sin())
                    || s.contains(x.sin().next_up())
                    || s.contains(x.sin().next_down()),
                "sin {x} {s}"
            );
            assert!(
                c.contains(x.cos())
                    || c.contains(x.cos().next_up())
                    || c.contains(x.cos().next_down()),
                "cos {x} {c}"
            );
            assert!(s.wid() <= ulp(s.mag()), "sin {x}: {s} width {}", s.wid());
            assert!(c.wid() <= ulp(c.mag()), "cos {x}: {c} width {}", c.wid());
        }
        assert_eq!(
            Interval::point(0.0).sin_cos(),
            (Interval::point(0.0), Interval::point(1.0))
        );
    }

    #[test]
    fn sin_cos_wide_and_degenerate() {
        let (s, c) = Interval::new(0.0, 7.0).unwrap().sin_cos();
        assert_eq!((s.inf(), s.sup(), c.inf(), c.sup()), (-1.0, 1.0, -1.0, 1.0));
        let (s, c) = Interval::ENTIRE.sin_cos();
        assert_eq!(s, Interval::UNIT);
        assert_eq!(c, Interval::UNIT);
        let (s, _) = Interval::point(1e7).sin_cos();
        assert_eq!(s, Interval::UNIT);
        // [1, 2] contains π/2: sin max 1, cos decreasing.
        let (s, c) = Interval::new(1.0, 2.0).unwrap().sin_cos();
        assert_eq!(s.sup(), 1.0);
        assert!(s.inf() <= 1f64.sin().min(2f64.sin()) && s.inf() > 0.84);
        assert!(c.contains(1f64.cos()) && c.contains(2f64.cos()) && c.wid() < 0.957);
        // Empty stays empty.
        let e = Interval(Iv::EMPTY);
        assert!(e.sin_cos().0.is_empty());
    }

    #[test]
    fn from_decimal_examples() {
        let shift = 1200u64;
        // 0.7: one ulp wide and contains 7/10 exactly.
        let x = Interval::from_decimal("0.7").unwrap();
        assert_eq!(x.sup(), x.inf().next_up());
        let seven = BigInt::from(7) << shift;
        assert!(f64_scaled(x.inf(), shift) * 10 < seven && seven < f64_scaled(x.sup(), shift) * 10);
        for (t, v) in [
            ("1.5", 1.5),
            ("0.5", 0.5),
            ("1", 1.0),
            ("1e3", 1000.0),
            ("-2.25", -2.25),
            ("+0.0", 0.0),
            ("-0", 0.0),
            ("1_000.5", 1000.5),
            ("6.25E-2", 0.0625),
            ("2_5e0_1", 250.0),
        ] {
            assert_eq!(
                Interval::from_decimal(t).unwrap(),
                Interval::point(v),
                "{t}"
            );
            assert_eq!(decimal_to_f64(t).unwrap(), v);
        }
        let x = Interval::from_decimal("0.1").unwrap();
        assert_eq!(x.sup(), x.inf().next_up());
        assert!(x.contains(0.1));
        let x = Interval::from_decimal("-0.1").unwrap();
        assert_eq!(x, -Interval::from_decimal("0.1").unwrap());
        let tiny = Interval::from_decimal("1e-400").unwrap();
        assert_eq!((tiny.inf(), tiny.sup()), (0.0, f64::from_bits(1)));
        let tiny = Interval::from_decimal("-1e-99999999999999999999999").unwrap();
        assert_eq!((tiny.inf(), tiny.sup()), (-f64::from_bits(1), 0.0));
        assert_eq!(
            Interval::from_decimal("0e999999999999999999").unwrap(),
            Interval::zero()
        );
        let m = Interval::from_decimal("1.7976931348623157e308").unwrap();
        assert!(m.contains(f64::MAX) && m.sup().is_finite());
        for bad in ["1e309", "1.8e308", "1e99999999999999999999"] {
            assert!(
                matches!(
                    Interval::from_decimal(bad),
                    Err(DecimalError::OutOfRange(_))
                ),
                "{bad}"
            );
            assert!(decimal_to_f64(bad).is_err());
        }
        for bad in ["inf", "-nan", "+inf"] {
            assert!(matches!(
                Interval::from_decimal(bad),
                Err(DecimalError::NotFinite(_))
            ));
        }
        assert_eq!(Interval::from_decimal("  "), Err(DecimalError::Empty));
        for bad in [
            "1__0", "_1", "1_", "1._5", "1.", ".5", "01", "1e", "1e+", "0x10", "1.5.2", "1,5",
            "--1", "1e_5", "1 2", "abc",
        ] {
            assert!(
                matches!(
                    Interval::from_decimal(bad),
                    Err(DecimalError::Malformed { .. })
                ),
                "{bad}"
            );
        }
        // 5e-324 lies strictly between the two smallest positive doubles.
        let s = Interval::from_decimal("5e-324").unwrap();
        assert_eq!((s.inf(), s.sup()), (f64::from_bits(1), f64::from_bits(2)));
    }

    #[test]
    fn predicates_are_conservative_on_empty() {
        let e = Interval(Iv::EMPTY);
        let x = Interval::new(1.0, 2.0).unwrap();
        assert!(!e.subset(x) && !e.interior(x));
        assert!(!e.is_certainly_positive() && !e.is_certainly_negative());
        assert!(x.is_certainly_positive());
        assert!(Interval::new(1.2, 1.8).unwrap().interior(x));
        assert!(!x.interior(x) && x.subset(x));
        assert_eq!(x / Interval::new(-1.0, 1.0).unwrap(), Interval::ENTIRE);
        assert_eq!(x / Interval::zero(), Interval::ENTIRE);
        assert_eq!(Interval::new(-2.0, -1.0).unwrap().sqrt(), Interval::ENTIRE);
        assert_eq!(
            Interval::new(-1.0, 4.0).unwrap().sqrt(),
            Interval::new(0.0, 2.0).unwrap()
        );
        assert!(Interval::new(-1.0, 4.0).unwrap().sqrt_checked().is_none());
        assert_eq!(
            Interval::new(-3.0, 2.0).unwrap().sqr(),
            Interval::new(0.0, 9.0).unwrap()
        );
        let w = x.inflate(0.5, 0.25);
        assert!(w.inf() <= 0.0 && w.sup() >= 3.0 && x.interior(w));
        let (l, r) = x.split_mid().unwrap();
        assert_eq!(l.hull(r), x);
        assert_eq!(x.intersect(Interval::new(3.0, 4.0).unwrap()), None);
    }

    #[test]
    fn usable_in_nalgebra_matrices() {
        use nalgebra::{Matrix2, Vector2};
        let a = Matrix2::new(
            Interval::point(1.0),
            Interval::point(2.0),
            Interval::point(3.0),
            Interval::point(4.0),
        );
        let v = Vector2::new(Interval::from_decimal("0.1").unwrap(), Interval::one());
        let w = a * v;
        assert!(w[0].contains(2.1) && w[1].contains(4.3));
        let mut m = a;
        m *= Matrix2::identity();
        assert_eq!(m, a);
    }
}
