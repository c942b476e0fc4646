//! Multiprecision interval arithmetic in pure Rust, for extended-precision enclosures of a single
//! trajectory.
//!
//! [`MpInterval`] is a closed interval `[lo, hi]` whose endpoints are binary floating-point
//! numbers [`MpFloat`] (an inline significand of at most [`MAX_LIMBS`] 64-bit limbs and an `i64`
//! exponent). Every operation rounds its lower endpoint toward −∞ and its upper endpoint toward
//! +∞ at the *working precision* of the current thread, set with [`with_precision`] (default
//! [`DEFAULT_PRECISION`] = 128 bits, at most [`MAX_PRECISION`] = 512). No C library is involved.
//!
//! # Design
//!
//! * The endpoint type is a compact soft float: significand limbs held inline (no heap
//!   allocation in `+ − × ÷` and `sin_cos`), a sign and an `i64` exponent. All rounding goes
//!   through one routine (`round_mag`) that truncates an exact integer plus a "sticky" flag to
//!   `p` bits and increments the last kept bit when rounding away from zero. Addition computes
//!   the exact sum in a fixed buffer; a summand lying entirely below the rounding position is
//!   replaced by a single sticky bit (Brent & Zimmermann, *Modern Computer Arithmetic*, CUP 2010,
//!   §3.1–3.2; Muller et al., *Handbook of Floating-Point Arithmetic*). Multiplication is an exact
//!   schoolbook product; division computes the exact integer quotient and remainder by Knuth's
//!   Algorithm D (TAOCP vol. 2, §4.3.1; MCA §1.4.1) with enough quotient bits that the remainder
//!   only acts as sticky bit.
//! * `sin_cos` follows the usual multiple-precision recipe (MCA §4.3 argument reduction, §4.4
//!   power series): a rigorous enclosure of π from Machin's formula
//!   `π = 16 atan(1/5) − 4 atan(1/239)`, evaluated in interval arithmetic with a Leibniz bound on
//!   the alternating tail and cached per precision; argument reduction `r = x − kπ/2` in interval
//!   arithmetic with guard bits growing with `log₂|x|`; Taylor series evaluated by Horner's rule
//!   in interval arithmetic with the Lagrange remainder `|R| ≤ |r|ⁿ/n!`.
//!
//! # Soundness
//!
//! For every operation `∘` and all reals `x ∈ X`, `y ∈ Y`, the true real `x ∘ y` lies in
//! `X ∘ Y` (inclusion isotonicity, see `crate::arith::scalar`). This holds because each endpoint is
//! obtained from an exact intermediate (or an exact intermediate plus a sticky bit that provably
//! does not change the directed rounding) rounded in the direction away from the interval's
//! interior. Situations that cannot be enclosed by finite endpoints (division by an interval
//! containing 0, a binary exponent leaving `±2⁶⁰` — overflow, and also underflow below
//! `2^(−2⁶⁰)`) yield the *entire* real line, which is always a valid enclosure; callers detect it
//! with [`MpInterval::is_entire`]. No operation panics.

use num_bigint::{BigInt, BigUint, Sign};
use num_traits::{One, Zero};
use std::cell::{Cell, RefCell};
use std::cmp::Ordering;
use std::fmt;
use std::ops::{Add, Div, Mul, Neg, Sub};
use std::rc::Rc;

use crate::arith::mp_float::*;

mod sin_cos;

pub use crate::arith::mp_float::{MpFloat, Round, MAX_LIMBS};
use sin_cos::*;

/// Largest supported working precision in bits.
pub const MAX_PRECISION: u32 = 512;
/// Smallest supported working precision in bits.
pub const MIN_PRECISION: u32 = 2;
/// Working precision of a thread that never called [`with_precision`].
pub const DEFAULT_PRECISION: u32 = 128;

/// Largest decimal exponent accepted by [`MpInterval::from_decimal`].
const MAX_DECIMAL_EXPONENT: i64 = 100_000;

thread_local! {
    static PRECISION: Cell<u32> = const { Cell::new(DEFAULT_PRECISION) };
    static TRIG_CACHE: RefCell<Vec<(u32, Rc<TrigConsts>)>> = const { RefCell::new(Vec::new()) };
}

fn clamp_precision(bits: u32) -> u32 {
    bits.clamp(MIN_PRECISION, MAX_PRECISION)
}

/// Working precision `p` plus `extra` guard bits, capped at what an endpoint can hold.
fn guarded(p: u32, extra: u32) -> u32 {
    p.saturating_add(extra).min(INTERNAL_MAX)
}

/// The working precision (bits) of the current thread.
pub fn precision() -> u32 {
    PRECISION.with(|p| p.get())
}

/// Sets the working precision of the current thread and returns the previous one.
///
/// `bits` is clamped to `[MIN_PRECISION, MAX_PRECISION]`. Prefer [`with_precision`], which
/// restores the previous setting.
pub fn set_precision(bits: u32) -> u32 {
    PRECISION.with(|p| p.replace(clamp_precision(bits)))
}

/// Runs `f` with the working precision of the current thread set to `bits` (clamped to
/// `[MIN_PRECISION, MAX_PRECISION]`), restoring the previous precision afterwards, also when `f`
/// unwinds. The setting is per thread: other threads (e.g. workers spawned inside `f`) keep
/// their own setting, [`DEFAULT_PRECISION`] unless they set one.
///
/// # Soundness
///
/// The precision only affects tightness: values created at another precision remain valid
/// enclosures and may be mixed freely; every result is rounded outward to the precision in force
/// when it is computed.
pub fn with_precision<R>(bits: u32, f: impl FnOnce() -> R) -> R {
    struct Restore(u32);
    impl Drop for Restore {
        fn drop(&mut self) {
            PRECISION.with(|p| p.set(self.0));
        }
    }
    let _restore = Restore(set_precision(bits));
    f()
}

// ---------------------------------------------------------------------------------------------
// Intervals
// ---------------------------------------------------------------------------------------------

/// A closed interval `[lo, hi]` of reals with multiprecision endpoints, or the entire real line.
///
/// Arithmetic rounds outward at the working precision of the current thread ([`precision`],
/// set with [`with_precision`]).
///
/// # Soundness
///
/// Every operation is inclusion isotone: if `x ∈ X` and `y ∈ Y` then `x ∘ y ∈ X ∘ Y`. The
/// endpoints are finite unless the interval is the entire line (`lo = −∞`, `hi = +∞`), which is
/// the result whenever no finite enclosure is available.
#[derive(Clone)]
pub struct MpInterval {
    lo: MpFloat,
    hi: MpFloat,
}

/// Error of [`MpInterval::from_decimal`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseDecimalError {
    /// The rejected text.
    pub text: String,
    /// What is wrong with it.
    pub reason: &'static str,
}

impl fmt::Display for ParseDecimalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "invalid decimal literal {:?}: {}",
            self.text, self.reason
        )
    }
}

impl std::error::Error for ParseDecimalError {}

#[derive(Clone, Copy, PartialEq, Eq)]
enum SignClass {
    /// `lo ≥ 0`
    Pos,
    /// `hi ≤ 0` and `lo < 0`
    Neg,
    /// `lo < 0 < hi`
    Mixed,
}

impl MpInterval {
    fn raw(lo: MpFloat, hi: MpFloat) -> MpInterval {
        if lo.inf || hi.inf {
            MpInterval::entire()
        } else {
            MpInterval { lo, hi }
        }
    }

    fn thin(x: MpFloat) -> MpInterval {
        MpInterval::raw(x, x)
    }

    /// The entire real line `(−∞, +∞)`.
    pub fn entire() -> MpInterval {
        MpInterval {
            lo: MpFloat::infinity(true),
            hi: MpFloat::infinity(false),
        }
    }

    /// `[−1, 1]`.
    pub fn unit() -> MpInterval {
        MpInterval {
            lo: MpFloat::from_i64(-1),
            hi: MpFloat::from_i64(1),
        }
    }

    /// Whether this is the entire line (the result of operations without finite enclosure).
    pub fn is_entire(&self) -> bool {
        self.lo.inf
    }

    /// Lower endpoint (−∞ for the entire line).
    pub fn lo(&self) -> &MpFloat {
        &self.lo
    }

    /// Upper endpoint (+∞ for the entire line).
    pub fn hi(&self) -> &MpFloat {
        &self.hi
    }

    /// Whether `lo = hi`.
    pub fn is_thin(&self) -> bool {
        !self.is_entire() && self.lo == self.hi
    }

    /// Enclosure of a double interval `[lo, hi]`, rounded outward to the working precision
    /// (exact when the precision is at least 53 bits).
    ///
    /// Infinite endpoints, NaN or `lo > hi` give the entire line.
    pub fn from_f64_interval(lo: f64, hi: f64) -> MpInterval {
        if lo.is_nan() || hi.is_nan() || lo > hi || lo.is_infinite() || hi.is_infinite() {
            return MpInterval::entire();
        }
        let p = precision();
        MpInterval::raw(
            round_float(&MpFloat::from_f64(lo), Round::Down, p),
            round_float(&MpFloat::from_f64(hi), Round::Up, p),
        )
    }

    /// Enclosure of the exact value `m · 2^e`, tight at the working precision (exact when
    /// representable).
    pub fn from_bigint_exp(m: &BigInt, e: i64) -> MpInterval {
        if m.is_zero() {
            return MpInterval::zero();
        }
        if e.unsigned_abs() > EXP_LIMIT as u64 {
            return MpInterval::entire();
        }
        let p = precision();
        let neg = m.sign() == Sign::Minus;
        let mut digits = m.magnitude().to_u64_digits();
        let mut digits2 = digits.clone();
        MpInterval::raw(
            round_mag(&mut digits, e, false, Round::Down.mag_up(neg), p, neg),
            round_mag(&mut digits2, e, false, Round::Up.mag_up(neg), p, neg),
        )
    }

    /// Enclosure of a decimal literal in TOML syntax: optional sign, decimal digits (single
    /// underscores allowed between digits), an optional fraction `.digits`, an optional exponent
    /// `e`/`E` with optional sign and digits. Leading zeros are accepted. `inf` and `nan` are
    /// rejected, as are decimal exponents beyond ±100000.
    ///
    /// # Soundness
    ///
    /// The literal denotes the rational `D·10^E`. The integer `D·10^E` (for `E ≥ 0`) or the
    /// quotient `⌊D·2^s / 10^(−E)⌋` with at least `p + 2` bits and the remainder as sticky flag
    /// (for `E < 0`) is rounded down for the lower and up for the upper endpoint. The result
    /// contains the exact value, is exact (thin) when the value is representable at the working
    /// precision `p`, and otherwise has consecutive `p`-bit endpoints.
    pub fn from_decimal(text: &str) -> Result<MpInterval, ParseDecimalError> {
        let err = |reason| ParseDecimalError {
            text: text.to_string(),
            reason,
        };
        let s = text.trim();
        let (neg, s) = match s.as_bytes().first() {
            Some(b'-') => (true, &s[1..]),
            Some(b'+') => (false, &s[1..]),
            _ => (false, s),
        };
        let (mant, exp_part) = match s.find(['e', 'E']) {
            Some(i) => (&s[..i], Some(&s[i + 1..])),
            None => (s, None),
        };
        let (int_part, frac_part) = match mant.find('.') {
            Some(i) => (&mant[..i], Some(&mant[i + 1..])),
            None => (mant, None),
        };
        /// Digits with single underscores between digits; returns the digits without them.
        fn digits(s: &str) -> Option<String> {
            let b = s.as_bytes();
            if b.is_empty() || b[0] == b'_' || b[b.len() - 1] == b'_' {
                return None;
            }
            let mut out = String::with_capacity(b.len());
            let mut prev_us = false;
            for &c in b {
                match c {
                    b'0'..=b'9' => {
                        out.push(c as char);
                        prev_us = false;
                    }
                    b'_' if !prev_us => prev_us = true,
                    _ => return None,
                }
            }
            Some(out)
        }
        let mut all = digits(int_part).ok_or_else(|| err("bad integer part"))?;
        let frac_len = match frac_part {
            Some(f) => {
                let f = digits(f).ok_or_else(|| err("bad fraction"))?;
                all.push_str(&f);
                f.len() as i64
            }
            None => 0,
        };
        let e10: i64 = match exp_part {
            Some(e) => {
                let (eneg, e) = match e.as_bytes().first() {
                    Some(b'-') => (true, &e[1..]),
                    Some(b'+') => (false, &e[1..]),
                    _ => (false, e),
                };
                let d = digits(e).ok_or_else(|| err("bad exponent"))?;
                let d = d.trim_start_matches('0');
                if d.len() > 12 {
                    return Err(err("exponent out of range"));
                }
                let v: i64 = if d.is_empty() {
                    0
                } else {
                    d.parse().map_err(|_| err("bad exponent"))?
                };
                if eneg {
                    -v
                } else {
                    v
                }
            }
            None => 0,
        };
        let e = e10 - frac_len;
        let d = BigUint::parse_bytes(all.as_bytes(), 10).ok_or_else(|| err("bad digits"))?;
        if d.is_zero() {
            return Ok(MpInterval::zero());
        }
        if e.abs() > MAX_DECIMAL_EXPONENT {
            return Err(err("exponent out of range"));
        }
        let p = precision();
        let ten = BigUint::from(10u32);
        let (mut q, bexp, sticky) = if e >= 0 {
            ((d * ten.pow(e as u32)).to_u64_digits(), 0i64, false)
        } else {
            let den = ten.pow((-e) as u32);
            let s = (p as i64 + 2 + den.bits() as i64 - d.bits() as i64).max(0);
            let num = d << s as u64;
            let (q, r) = num_integer_div_rem(&num, &den);
            (q.to_u64_digits(), -s, !r.is_zero())
        };
        let mut q2 = q.clone();
        let lo = round_mag(&mut q, bexp, sticky, Round::Down.mag_up(neg), p, neg);
        let hi = round_mag(&mut q2, bexp, sticky, Round::Up.mag_up(neg), p, neg);
        Ok(MpInterval::raw(lo, hi))
    }

    /// The endpoints rounded outward to doubles: `(lo↓, hi↑)`, so `[lo, hi] ⊆ [a, b]` for the
    /// returned `(a, b)`. The entire line gives `(−∞, +∞)`.
    pub fn to_f64_outward(&self) -> (f64, f64) {
        (self.inf_f64(), self.sup_f64())
    }

    /// Lower endpoint rounded down to a double.
    pub fn inf_f64(&self) -> f64 {
        self.lo.to_f64(Round::Down)
    }

    /// Upper endpoint rounded up to a double.
    pub fn sup_f64(&self) -> f64 {
        self.hi.to_f64(Round::Up)
    }

    /// A point of the interval (its midpoint rounded to the working precision, clamped into the
    /// interval); zero for the entire line.
    pub fn mid_float(&self) -> MpFloat {
        self.mid_float_p(precision())
    }

    fn mid_float_p(&self, p: u32) -> MpFloat {
        if self.is_entire() {
            return MpFloat::ZERO;
        }
        let m = add_r(&self.lo, &self.hi, Round::Down, p).scale2(-1);
        if m.inf {
            return self.lo;
        }
        *min_f(max_f(&m, &self.lo), &self.hi)
    }

    /// The thin interval at [`MpInterval::mid_float`].
    pub fn mid(&self) -> MpInterval {
        MpInterval::thin(self.mid_float())
    }

    /// The midpoint as a double (approximate, not rigorous).
    pub fn mid_f64(&self) -> f64 {
        let m = self.mid_float();
        let d = m.to_f64(Round::Down);
        let u = m.to_f64(Round::Up);
        if d == u || !d.is_finite() || !u.is_finite() {
            return d;
        }
        // pick the nearer of the two bracketing doubles
        let md = sub_r(&m, &MpFloat::from_f64(d), Round::Up, 64);
        let mu = sub_r(&MpFloat::from_f64(u), &m, Round::Up, 64);
        if cmp_float(&md, &mu) == Ordering::Greater {
            u
        } else {
            d
        }
    }

    /// An upper bound of the radius `(hi − lo)/2`, as a double (`+∞` for the entire line).
    pub fn rad_f64(&self) -> f64 {
        self.width_upper().scale2(-1).to_f64(Round::Up)
    }

    /// An upper bound of the width `hi − lo`, as a double (`+∞` for the entire line).
    pub fn width_f64(&self) -> f64 {
        self.width_upper().to_f64(Round::Up)
    }

    fn width_upper(&self) -> MpFloat {
        if self.is_entire() {
            return MpFloat::infinity(false);
        }
        sub_r(&self.hi, &self.lo, Round::Up, precision())
    }

    /// Upper bound of `max(|lo|, |hi|)`.
    fn mag_upper(&self) -> MpFloat {
        if self.is_entire() {
            return MpFloat::infinity(false);
        }
        *max_f(&self.lo.abs(), &self.hi.abs())
    }

    /// Whether the real `x` lies in the interval (exact comparison; NaN is never contained).
    pub fn contains_f64(&self, x: f64) -> bool {
        if x.is_nan() {
            return false;
        }
        if self.is_entire() {
            return true;
        }
        let v = MpFloat::from_f64(x);
        self.lo <= v && v <= self.hi
    }

    /// Whether every element is `> 0`.
    pub fn is_certainly_positive(&self) -> bool {
        !self.is_entire() && cmp_float(&self.lo, &MpFloat::ZERO) == Ordering::Greater
    }

    /// Whether every element is `< 0`.
    pub fn is_certainly_negative(&self) -> bool {
        !self.is_entire() && cmp_float(&self.hi, &MpFloat::ZERO) == Ordering::Less
    }

    /// Whether `0 ∈ self`.
    pub fn contains_zero(&self) -> bool {
        self.lo <= MpFloat::ZERO && MpFloat::ZERO <= self.hi
    }

    /// The smallest interval containing both (exact, no rounding).
    pub fn hull(&self, other: &MpInterval) -> MpInterval {
        MpInterval::raw(*min_f(&self.lo, &other.lo), *max_f(&self.hi, &other.hi))
    }

    /// The intersection, or `None` when it is empty (exact, no rounding).
    pub fn intersect(&self, other: &MpInterval) -> Option<MpInterval> {
        let lo = *max_f(&self.lo, &other.lo);
        let hi = *min_f(&self.hi, &other.hi);
        if cmp_float(&lo, &hi) == Ordering::Greater {
            None
        } else if lo.inf || hi.inf {
            Some(MpInterval::entire())
        } else {
            Some(MpInterval { lo, hi })
        }
    }

    /// Whether `self ⊆ other`.
    pub fn subset(&self, other: &MpInterval) -> bool {
        other.lo <= self.lo && self.hi <= other.hi
    }

    /// Whether `self` lies in the interior of `other`: `other.lo < self.lo` and
    /// `self.hi < other.hi` (the entire line is in the interior of nothing).
    pub fn interior(&self, other: &MpInterval) -> bool {
        other.lo < self.lo && self.hi < other.hi
    }

    /// `[lo − eps, hi + eps]` rounded outward at the working precision (`|eps|` is used; NaN
    /// or infinite `eps` gives the entire line).
    pub fn inflate(&self, eps: f64) -> MpInterval {
        if !eps.is_finite() || self.is_entire() {
            return MpInterval::entire();
        }
        let p = precision();
        let e = MpFloat::from_f64(eps.abs());
        MpInterval::raw(
            sub_r(&self.lo, &e, Round::Down, p),
            add_r(&self.hi, &e, Round::Up, p),
        )
    }

    /// The interval rounded outward to `bits` bits of precision.
    pub fn to_precision(&self, bits: u32) -> MpInterval {
        self.round_out(clamp_precision(bits))
    }

    fn round_out(&self, p: u32) -> MpInterval {
        if self.is_entire() {
            return self.clone();
        }
        MpInterval::raw(
            round_float(&self.lo, Round::Down, p),
            round_float(&self.hi, Round::Up, p),
        )
    }

    /// Enclosure of π at the working precision (tight: consecutive endpoints).
    pub fn pi() -> MpInterval {
        let p = precision();
        pi_enclosure(guarded(p, 16)).round_out(p)
    }

    /// `|x|` as an interval (tight).
    pub fn abs(&self) -> MpInterval {
        if self.is_entire() {
            return MpInterval::entire();
        }
        match self.sign_class() {
            SignClass::Pos => self.clone(),
            SignClass::Neg => -self.clone(),
            SignClass::Mixed => MpInterval::raw(MpFloat::ZERO, self.mag_upper()),
        }
    }

    fn sign_class(&self) -> SignClass {
        if !self.lo.is_sign_negative() {
            SignClass::Pos
        } else if self.hi <= MpFloat::ZERO {
            SignClass::Neg
        } else {
            SignClass::Mixed
        }
    }

    // --- operations at an explicit precision ---------------------------------------------

    fn add_p(&self, o: &MpInterval, p: u32) -> MpInterval {
        if self.is_entire() || o.is_entire() {
            return MpInterval::entire();
        }
        MpInterval::raw(
            add_r(&self.lo, &o.lo, Round::Down, p),
            add_r(&self.hi, &o.hi, Round::Up, p),
        )
    }

    fn sub_p(&self, o: &MpInterval, p: u32) -> MpInterval {
        if self.is_entire() || o.is_entire() {
            return MpInterval::entire();
        }
        MpInterval::raw(
            sub_r(&self.lo, &o.hi, Round::Down, p),
            sub_r(&self.hi, &o.lo, Round::Up, p),
        )
    }

    fn neg_i(&self) -> MpInterval {
        if self.is_entire() {
            return MpInterval::entire();
        }
        MpInterval {
            lo: self.hi.negate(),
            hi: self.lo.negate(),
        }
    }

    /// Product by sign classes (at most two endpoint products except when both straddle 0).
    fn mul_p(&self, o: &MpInterval, p: u32) -> MpInterval {
        use SignClass::*;
        if self.is_entire() || o.is_entire() {
            return MpInterval::entire();
        }
        let (a, b, c, d) = (&self.lo, &self.hi, &o.lo, &o.hi);
        let dn = |x: &MpFloat, y: &MpFloat| mul_r(x, y, Round::Down, p);
        let up = |x: &MpFloat, y: &MpFloat| mul_r(x, y, Round::Up, p);
        let (lo, hi) = match (self.sign_class(), o.sign_class()) {
            (Pos, Pos) => (dn(a, c), up(b, d)),
            (Pos, Neg) => (dn(b, c), up(a, d)),
            (Pos, Mixed) => (dn(b, c), up(b, d)),
            (Neg, Pos) => (dn(a, d), up(b, c)),
            (Neg, Neg) => (dn(b, d), up(a, c)),
            (Neg, Mixed) => (dn(a, d), up(a, c)),
            (Mixed, Pos) => (dn(a, d), up(b, d)),
            (Mixed, Neg) => (dn(b, c), up(a, c)),
            (Mixed, Mixed) => {
                let (l1, l2) = (dn(a, d), dn(b, c));
                let (h1, h2) = (up(a, c), up(b, d));
                (*min_f(&l1, &l2), *max_f(&h1, &h2))
            }
        };
        MpInterval::raw(lo, hi)
    }

    /// Quotient; the entire line when `0 ∈ o`.
    fn div_p(&self, o: &MpInterval, p: u32) -> MpInterval {
        if self.is_entire() || o.is_entire() || o.contains_zero() {
            return MpInterval::entire();
        }
        if o.lo.is_sign_negative() {
            // o < 0: x/o = (−x)/(−o)
            return self.neg_i().div_p(&o.neg_i(), p);
        }
        // o > 0: x/y is increasing in x; for fixed x its minimum over y is at y = hi if x ≥ 0,
        // at y = lo if x < 0 (and symmetrically for the maximum).
        let (a, b, c, d) = (&self.lo, &self.hi, &o.lo, &o.hi);
        let lo = div_r(a, if a.is_sign_negative() { c } else { d }, Round::Down, p);
        let hi = div_r(b, if b.is_sign_negative() { d } else { c }, Round::Up, p);
        MpInterval::raw(lo, hi)
    }

    /// Division by a positive integer.
    fn div_u64_p(&self, d: u64, p: u32) -> MpInterval {
        if self.is_entire() || d == 0 {
            return MpInterval::entire();
        }
        MpInterval::raw(
            div_u64_r(&self.lo, d, Round::Down, p),
            div_u64_r(&self.hi, d, Round::Up, p),
        )
    }

    fn sqr_p(&self, p: u32) -> MpInterval {
        if self.is_entire() {
            return MpInterval::entire();
        }
        let (a, b) = (&self.lo, &self.hi);
        match self.sign_class() {
            SignClass::Pos => {
                MpInterval::raw(mul_r(a, a, Round::Down, p), mul_r(b, b, Round::Up, p))
            }
            SignClass::Neg => {
                MpInterval::raw(mul_r(b, b, Round::Down, p), mul_r(a, a, Round::Up, p))
            }
            SignClass::Mixed => {
                let m = self.mag_upper();
                MpInterval::raw(MpFloat::ZERO, mul_r(&m, &m, Round::Up, p))
            }
        }
    }

    /// `√X` at precision `p` if `X` is certainly positive (`lo > 0`), else the entire line.
    ///
    /// # Soundness
    ///
    /// `√` is increasing: the upper endpoint is [`sqrt_up`] of `hi` (an upper bound of `√hi`),
    /// and the lower one is `lo / u` rounded down with `u = sqrt_up(lo) ≥ √lo`, so that
    /// `lo / u ≤ lo / √lo = √lo`.
    fn sqrt_p(&self, p: u32) -> MpInterval {
        if self.is_entire() || self.lo.is_zero() || self.lo.is_sign_negative() {
            return MpInterval::entire();
        }
        let up_lo = sqrt_up(&self.lo, p);
        let up_hi = if self.is_thin() {
            up_lo
        } else {
            sqrt_up(&self.hi, p)
        };
        MpInterval::raw(div_r(&self.lo, &up_lo, Round::Down, p), up_hi)
    }

    fn scale2(&self, k: i64) -> MpInterval {
        if self.is_entire() {
            return MpInterval::entire();
        }
        MpInterval::raw(self.lo.scale2(k), self.hi.scale2(k))
    }

    fn clamp_unit(self) -> MpInterval {
        let one = MpFloat::from_i64(1);
        let m_one = MpFloat::from_i64(-1);
        if self.is_entire() {
            return MpInterval::unit();
        }
        let lo = *max_f(&self.lo, &m_one);
        let hi = *min_f(&self.hi, &one);
        if lo > hi {
            // cannot happen for sound inputs; stay sound anyway
            return MpInterval::unit();
        }
        MpInterval { lo, hi }
    }

    fn width_upper_p(&self, p: u32) -> MpFloat {
        sub_r(&self.hi, &self.lo, Round::Up, p)
    }
}

// ---------------------------------------------------------------------------------------------
// Trait implementations
// ---------------------------------------------------------------------------------------------

impl PartialEq for MpInterval {
    /// Equality of the endpoints (exact).
    fn eq(&self, other: &Self) -> bool {
        self.lo == other.lo && self.hi == other.hi
    }
}

impl fmt::Debug for MpInterval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_entire() {
            return write!(f, "[-inf, inf]");
        }
        let bits = self
            .lo
            .significant_bits()
            .max(self.hi.significant_bits())
            .max(1);
        let digits = (bits as f64 * std::f64::consts::LOG10_2) as usize + 2;
        write!(
            f,
            "[{}, {}]",
            self.lo.to_decimal_string(digits, Round::Down),
            self.hi.to_decimal_string(digits, Round::Up)
        )
    }
}

impl fmt::Display for MpInterval {
    /// Outward-rounded decimal endpoints; the precision (`{:.N}`) gives significant digits
    /// (default 20).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_entire() {
            return write!(f, "[-inf, inf]");
        }
        let digits = f.precision().unwrap_or(20);
        write!(
            f,
            "[{}, {}]",
            self.lo.to_decimal_string(digits, Round::Down),
            self.hi.to_decimal_string(digits, Round::Up)
        )
    }
}

macro_rules! binop {
    ($Tr:ident, $m:ident, $f:ident) => {
        impl $Tr for MpInterval {
            type Output = MpInterval;
            #[inline]
            fn $m(self, o: MpInterval) -> MpInterval {
                self.$f(&o, precision())
            }
        }
        impl $Tr<&MpInterval> for MpInterval {
            type Output = MpInterval;
            #[inline]
            fn $m(self, o: &MpInterval) -> MpInterval {
                self.$f(o, precision())
            }
        }
        impl $Tr<MpInterval> for &MpInterval {
            type Output = MpInterval;
            #[inline]
            fn $m(self, o: MpInterval) -> MpInterval {
                self.$f(&o, precision())
            }
        }
        impl $Tr<&MpInterval> for &MpInterval {
            type Output = MpInterval;
            #[inline]
            fn $m(self, o: &MpInterval) -> MpInterval {
                self.$f(o, precision())
            }
        }
    };
}

binop!(Add, add, add_p);
binop!(Sub, sub, sub_p);
binop!(Mul, mul, mul_p);
binop!(Div, div, div_p);

impl Neg for MpInterval {
    type Output = MpInterval;
    fn neg(self) -> MpInterval {
        self.neg_i()
    }
}

impl Neg for &MpInterval {
    type Output = MpInterval;
    fn neg(self) -> MpInterval {
        self.neg_i()
    }
}

impl Zero for MpInterval {
    fn zero() -> Self {
        MpInterval::thin(MpFloat::ZERO)
    }
    fn is_zero(&self) -> bool {
        self.lo.is_zero() && self.hi.is_zero()
    }
}

impl One for MpInterval {
    fn one() -> Self {
        MpInterval::thin(MpFloat::from_i64(1))
    }
}

impl crate::arith::scalar::Scalar for MpInterval {
    /// Exact embedding of a double (rounded outward if the working precision is below 53 bits;
    /// NaN and infinities give the entire line).
    fn from_exact(x: f64) -> Self {
        MpInterval::from_f64_interval(x, x)
    }

    /// `(sin X, cos X)` at the working precision, tight (a few ulps) on thin arguments.
    ///
    /// # Soundness
    ///
    /// * Thin `X = {x}` with `|x| < 2⁶²`: see `sin_cos_point` (Machin π, interval argument
    ///   reduction with `log₂|x| + 48` guard bits, Taylor series with Lagrange remainder).
    /// * Narrow `X` (width below `2⁻²⁰`) of radius `ρ` around a point `m ∈ X`: by Taylor's theorem with
    ///   Lagrange remainder, `sin x ∈ sin m + cos m·[−ρ, ρ] + [−ρ²/2, ρ²/2]` and
    ///   `cos x ∈ cos m − sin m·[−ρ, ρ] + [−ρ²/2, ρ²/2]` for `|x − m| ≤ ρ`.
    /// * Wider `X = [a, b]`: the extrema of `sin` on `[a, b]` are attained at `a`, `b` or at
    ///   interior critical points `π/2 + jπ`, where `sin = (−1)^j`; the integers `j` are
    ///   enclosed by `(X − π/2)/π` in interval arithmetic, and similarly `jπ` for `cos`. The
    ///   result is the hull of the endpoint enclosures and of `±1` where a critical point may lie.
    /// * Width `≥ 7 > 2π`, `|x| ≥ 2⁶²` or the entire line: `[−1, 1]`.
    ///
    /// All results are intersected with `[−1, 1]`.
    fn sin_cos(&self) -> (Self, Self) {
        self.sin_cos_p(precision())
    }

    /// `√X` at the working precision if `X` is certainly positive, else the entire line (see
    /// `sqrt_p`).
    fn sqrt(&self) -> Self {
        self.sqrt_p(precision())
    }

    /// Tight square: `[min x², max x²]` over the interval, never negative.
    fn sqr(&self) -> Self {
        self.sqr_p(precision())
    }

    /// `max(|lo|, |hi|)` as a double (approximate; `+∞` for the entire line).
    fn mag(&self) -> f64 {
        self.mag_upper().to_f64(Round::Up)
    }
}
