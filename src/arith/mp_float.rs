//! The endpoints of [`crate::arith::mp_interval::MpInterval`]: binary floating-point numbers
//! with an inline significand of up to [`MAX_LIMBS`] limbs, and their basic operations, each
//! rounded in a stated direction ([`Round`]) at a stated precision.

use num_bigint::{BigInt, BigUint, Sign};
use num_traits::One;
use std::cmp::Ordering;
use std::fmt;

/// Maximum number of 64-bit limbs of an endpoint's significand.
pub const MAX_LIMBS: usize = 10;
/// Largest precision used internally (working precision plus guard bits), `64 · MAX_LIMBS`.
pub(crate) const INTERNAL_MAX: u32 = 64 * MAX_LIMBS as u32;
/// Results whose binary exponent leaves `[-2⁶⁰, 2⁶⁰]` are treated as overflow (entire line).
pub(crate) const EXP_LIMIT: i64 = 1 << 60;
/// Scratch buffer size (limbs) for exact sums: enough for two aligned operands (see `add_r`).
pub(crate) const BUF: usize = 2 * MAX_LIMBS + 4;

/// Rounding direction of one endpoint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Round {
    /// Toward −∞ (lower endpoints).
    Down,
    /// Toward +∞ (upper endpoints).
    Up,
}

impl Round {
    /// Whether a result of sign `neg` must have its magnitude rounded up (away from zero).
    #[inline]
    pub(crate) fn mag_up(self, neg: bool) -> bool {
        (self == Round::Up) != neg
    }
}

// ---------------------------------------------------------------------------------------------
// Endpoint type
// ---------------------------------------------------------------------------------------------

/// A binary floating-point number `(-1)^neg · m · 2^exp` with an inline significand of at most
/// [`MAX_LIMBS`] limbs, or ±∞ (only used for the endpoints of the entire line).
///
/// Invariants: `m = Σ_{i<len} limbs[i]·2^(64 i)`; for a nonzero finite value the top limb
/// `limbs[len-1]` has its most significant bit set and `limbs[0] ≠ 0` (normalized, no zero low
/// limbs); zero has `len = 0`, `neg = false`, `exp = 0`; unused limbs are zero.
#[derive(Clone, Copy)]
pub struct MpFloat {
    pub(crate) limbs: [u64; MAX_LIMBS],
    pub(crate) exp: i64,
    pub(crate) len: u8,
    pub(crate) neg: bool,
    pub(crate) inf: bool,
}

impl MpFloat {
    pub(crate) const ZERO: MpFloat = MpFloat {
        limbs: [0; MAX_LIMBS],
        exp: 0,
        len: 0,
        neg: false,
        inf: false,
    };

    pub(crate) const fn infinity(neg: bool) -> MpFloat {
        MpFloat {
            limbs: [0; MAX_LIMBS],
            exp: 0,
            len: 0,
            neg,
            inf: true,
        }
    }

    /// `±2^e`.
    pub(crate) fn pow2(neg: bool, e: i64) -> MpFloat {
        let mut limbs = [0; MAX_LIMBS];
        limbs[0] = 1 << 63;
        MpFloat::checked(limbs, 1, e - 63, neg)
    }

    /// Builds a normalized value, mapping an out-of-range exponent to ±∞.
    pub(crate) fn checked(limbs: [u64; MAX_LIMBS], len: usize, exp: i64, neg: bool) -> MpFloat {
        let top = exp.saturating_add(64 * len as i64);
        if !(-EXP_LIMIT..=EXP_LIMIT).contains(&exp) || top > EXP_LIMIT {
            return MpFloat::infinity(neg);
        }
        MpFloat {
            limbs,
            exp,
            len: len as u8,
            neg,
            inf: false,
        }
    }

    /// Exact conversion of a finite double (±∞ for infinities, ∞ for NaN).
    pub fn from_f64(x: f64) -> MpFloat {
        if x.is_nan() {
            return MpFloat::infinity(false);
        }
        if x.is_infinite() {
            return MpFloat::infinity(x < 0.0);
        }
        if x == 0.0 {
            return MpFloat::ZERO;
        }
        let bits = x.to_bits();
        let neg = bits >> 63 == 1;
        let biased = ((bits >> 52) & 0x7ff) as i64;
        let frac = bits & ((1 << 52) - 1);
        let (m, e) = if biased == 0 {
            (frac, -1074)
        } else {
            (frac | (1 << 52), biased - 1075)
        };
        MpFloat::from_u64_exp(neg, m, e)
    }

    /// Exact `±m·2^e` for a nonzero `m` (zero for `m = 0`).
    pub(crate) fn from_u64_exp(neg: bool, m: u64, e: i64) -> MpFloat {
        if m == 0 {
            return MpFloat::ZERO;
        }
        let lz = m.leading_zeros();
        let mut limbs = [0; MAX_LIMBS];
        limbs[0] = m << lz;
        MpFloat::checked(limbs, 1, e - lz as i64, neg)
    }

    /// Exact conversion of an `i64`.
    pub fn from_i64(k: i64) -> MpFloat {
        MpFloat::from_u64_exp(k < 0, k.unsigned_abs(), 0)
    }

    #[inline]
    pub(crate) fn mag(&self) -> &[u64] {
        &self.limbs[..self.len as usize]
    }

    /// `|x| < 2^top()` and `|x| ≥ 2^(top()-1)` for finite nonzero `x`.
    #[inline]
    pub(crate) fn top(&self) -> i64 {
        self.exp + 64 * self.len as i64
    }

    /// Whether this is exactly zero.
    #[inline]
    pub fn is_zero(&self) -> bool {
        !self.inf && self.len == 0
    }

    /// Whether this is finite (not ±∞).
    #[inline]
    pub fn is_finite(&self) -> bool {
        !self.inf
    }

    /// Whether this is strictly negative (including −∞).
    #[inline]
    pub fn is_sign_negative(&self) -> bool {
        self.neg && (self.inf || self.len > 0)
    }

    pub(crate) fn negate(&self) -> MpFloat {
        let mut r = *self;
        if r.inf || r.len > 0 {
            r.neg = !r.neg;
        }
        r
    }

    pub(crate) fn abs(&self) -> MpFloat {
        let mut r = *self;
        r.neg = false;
        r
    }

    /// Exact multiplication by `2^k`.
    pub(crate) fn scale2(&self, k: i64) -> MpFloat {
        if self.inf || self.len == 0 {
            return *self;
        }
        MpFloat::checked(self.limbs, self.len as usize, self.exp + k, self.neg)
    }

    /// Exact value as `(m, e)` with value `m·2^e`; `None` for ±∞.
    pub fn to_bigint_exp(&self) -> Option<(BigInt, i64)> {
        if self.inf {
            return None;
        }
        let digits: Vec<u32> = self
            .mag()
            .iter()
            .flat_map(|&w| [w as u32, (w >> 32) as u32])
            .collect();
        let m = BigUint::new(digits);
        let sign = if self.neg { Sign::Minus } else { Sign::Plus };
        Some((BigInt::from_biguint(sign, m), self.exp))
    }

    /// Number of significant bits of the significand (0 for zero and ±∞).
    pub fn significant_bits(&self) -> u32 {
        if self.inf || self.len == 0 {
            return 0;
        }
        64 * self.len as u32 - self.limbs[0].trailing_zeros()
    }

    /// Conversion to a double rounded in direction `rnd` (overflow gives ±∞ or ±`f64::MAX`
    /// according to the direction; subnormals are rounded correctly).
    ///
    /// # Soundness
    ///
    /// `to_f64(Round::Down) ≤ x ≤ to_f64(Round::Up)` for every value `x`.
    pub fn to_f64(&self, rnd: Round) -> f64 {
        if self.inf {
            return if self.neg {
                f64::NEG_INFINITY
            } else {
                f64::INFINITY
            };
        }
        if self.len == 0 {
            return 0.0;
        }
        let up = rnd.mag_up(self.neg);
        let t = self.top();
        let m = if t > 1024 {
            if up {
                f64::INFINITY
            } else {
                f64::MAX
            }
        } else if t <= -1074 {
            // |x| < 2^-1074, the smallest subnormal.
            if up {
                f64::from_bits(1)
            } else {
                0.0
            }
        } else {
            let bits = (t + 1074).min(53) as u32;
            let mut buf = [0u64; MAX_LIMBS];
            buf[..self.len as usize].copy_from_slice(self.mag());
            let r = round_mag(
                &mut buf[..self.len as usize],
                self.exp,
                false,
                up,
                bits,
                false,
            );
            if r.inf || r.top() > 1024 {
                if up {
                    f64::INFINITY
                } else {
                    f64::MAX
                }
            } else {
                // r has one limb with at most 53 significant bits at the top.
                ldexp_exact(r.limbs[0] >> 11, r.exp + 11)
            }
        };
        if self.neg {
            -m
        } else {
            m
        }
    }

    /// The largest `i64` not above `self`, if `|self| < 2^62`.
    pub(crate) fn floor_i64(&self) -> Option<i64> {
        if self.inf {
            return None;
        }
        if self.len == 0 {
            return Some(0);
        }
        if self.top() > 62 {
            return None;
        }
        // exp < 0 here since top ≤ 62 and len ≥ 1.
        let shift = (-self.exp) as u64;
        let m = self.mag();
        let wi = (shift / 64) as usize;
        let bi = (shift % 64) as u32;
        let int = if wi >= m.len() {
            0
        } else {
            let mut v = m[wi] >> bi;
            if bi > 0 && wi + 1 < m.len() {
                v |= m[wi + 1] << (64 - bi);
            }
            v
        };
        let frac = m[..wi.min(m.len())].iter().any(|&w| w != 0)
            || (wi < m.len() && bi > 0 && m[wi] & ((1u64 << bi) - 1) != 0);
        let int = int as i64;
        Some(if self.neg {
            -int - i64::from(frac)
        } else {
            int
        })
    }

    /// Decimal string with `digits` significant digits, rounded in direction `rnd`.
    pub fn to_decimal_string(&self, digits: usize, rnd: Round) -> String {
        if self.inf {
            return if self.neg {
                "-inf".into()
            } else {
                "inf".into()
            };
        }
        if self.len == 0 {
            return "0".into();
        }
        let digits = digits.max(1);
        let up = rnd.mag_up(self.neg);
        let (m, e) = self.to_bigint_exp().expect("finite");
        let m = m.magnitude().clone();
        // Decimal exponent estimate d ≈ floor(log10 |x|), corrected below so that exactly
        // `digits` digits are printed.
        let d = ((self.top() as f64 - 0.5) * std::f64::consts::LOG10_2).floor() as i64;
        let mut j = digits as i64 - 1 - d; // print round(|x|·10^j)·10^-j
        let mut s = String::new();
        let mut s_j = j;
        for _ in 0..4 {
            let mut num = m.clone();
            let mut den = BigUint::one();
            if e >= 0 {
                num <<= e as u64;
            } else {
                den <<= (-e) as u64;
            }
            if j >= 0 {
                num *= BigUint::from(10u32).pow(j as u32);
            } else {
                den *= BigUint::from(10u32).pow((-j) as u32);
            }
            let q = &num / &den;
            let exact = &q * &den == num;
            let q = if up && !exact { q + 1u32 } else { q };
            s = q.to_str_radix(10);
            s_j = j;
            match s.len().cmp(&digits) {
                Ordering::Greater => j -= 1,
                Ordering::Less => j += 1,
                Ordering::Equal => break,
            }
        }
        let exp10 = s.len() as i64 - 1 - s_j;
        let mut out = String::new();
        if self.neg {
            out.push('-');
        }
        out.push_str(&s[..1]);
        if s.len() > 1 {
            out.push('.');
            out.push_str(&s[1..]);
        }
        out.push('e');
        out.push_str(&exp10.to_string());
        out
    }
}

/// `m·2^e` as a double, exact when the result is representable (as arranged by the caller).
pub(crate) fn ldexp_exact(m: u64, mut e: i64) -> f64 {
    let mut v = m as f64;
    let p = |k: i64| f64::from_bits(((k + 1023) as u64) << 52);
    while e > 1000 {
        v *= p(1000);
        e -= 1000;
    }
    while e < -1000 {
        v *= p(-1000);
        e += 1000;
    }
    v * p(e)
}

impl PartialEq for MpFloat {
    fn eq(&self, other: &Self) -> bool {
        cmp_float(self, other) == Ordering::Equal
    }
}

impl PartialOrd for MpFloat {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(cmp_float(self, other))
    }
}

impl fmt::Debug for MpFloat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let digits = (self.significant_bits() as f64 * std::f64::consts::LOG10_2) as usize + 2;
        write!(f, "{}", self.to_decimal_string(digits, Round::Down))
    }
}

/// Exact comparison, with −∞ < finite < +∞.
pub(crate) fn cmp_float(a: &MpFloat, b: &MpFloat) -> Ordering {
    fn class(x: &MpFloat) -> i8 {
        match (x.inf, x.len == 0, x.neg) {
            (true, _, true) => -2,
            (true, _, false) => 2,
            (false, true, _) => 0,
            (false, false, true) => -1,
            (false, false, false) => 1,
        }
    }
    let (ca, cb) = (class(a), class(b));
    if ca != cb {
        return ca.cmp(&cb);
    }
    match ca {
        1 => cmp_mag(a, b),
        -1 => cmp_mag(b, a),
        _ => Ordering::Equal,
    }
}

/// Compares magnitudes of finite nonzero values.
pub(crate) fn cmp_mag(a: &MpFloat, b: &MpFloat) -> Ordering {
    match a.top().cmp(&b.top()) {
        Ordering::Equal => {}
        o => return o,
    }
    let (la, lb) = (a.len as usize, b.len as usize);
    for i in 0..la.max(lb) {
        let x = if i < la { a.limbs[la - 1 - i] } else { 0 };
        let y = if i < lb { b.limbs[lb - 1 - i] } else { 0 };
        match x.cmp(&y) {
            Ordering::Equal => {}
            o => return o,
        }
    }
    Ordering::Equal
}

pub(crate) fn min_f<'a>(a: &'a MpFloat, b: &'a MpFloat) -> &'a MpFloat {
    if cmp_float(a, b) == Ordering::Greater {
        b
    } else {
        a
    }
}

pub(crate) fn max_f<'a>(a: &'a MpFloat, b: &'a MpFloat) -> &'a MpFloat {
    if cmp_float(a, b) == Ordering::Less {
        b
    } else {
        a
    }
}

// ---------------------------------------------------------------------------------------------
// Rounding and the basic operations on endpoints
// ---------------------------------------------------------------------------------------------

/// Rounds the magnitude `(n + δ)·2^exp` to `prec` bits and attaches the sign `neg`.
///
/// `n` is the unsigned integer held little-endian in `buf` (any length, leading zero limbs
/// allowed; the buffer is used as scratch), and `δ ∈ [0, 1)` is an unknown remainder, `δ > 0`
/// exactly when `sticky`. The magnitude is truncated when `!up` and rounded away from zero when
/// `up`.
///
/// # Soundness
///
/// * `!up`: the result is `n'·2^exp ≤ n·2^exp ≤ (n+δ)·2^exp`, obtained by clearing low bits.
/// * `up`: if any cleared bit or `δ` is nonzero the last kept bit is incremented, giving a value
///   `≥ (n+δ)·2^exp` since `δ < 1 ≤` the weight of the last kept bit. When `n` already has at most
///   `prec` bits and `δ > 0` the result is `(n+1)·2^exp`, an upper bound that has at most `prec`
///   bits or is a power of two. (Tightness then relies on callers supplying at least `prec + 1`
///   bits when `sticky`, which they do.)
pub(crate) fn round_mag(
    buf: &mut [u64],
    exp: i64,
    mut sticky: bool,
    up: bool,
    prec: u32,
    neg: bool,
) -> MpFloat {
    debug_assert!((1..=INTERNAL_MAX).contains(&prec));
    let prec = prec.clamp(1, INTERNAL_MAX);
    let mut top = buf.len();
    while top > 0 && buf[top - 1] == 0 {
        top -= 1;
    }
    if top == 0 {
        return if sticky && up {
            MpFloat::pow2(neg, exp)
        } else {
            MpFloat::ZERO
        };
    }
    let nbits = 64 * top as i64 - buf[top - 1].leading_zeros() as i64;
    let cut = nbits - prec as i64; // number of low bits to drop
    let (cl, cb) = if cut > 0 {
        let cl = (cut / 64) as usize;
        let cb = (cut % 64) as u32;
        for w in &mut buf[..cl] {
            if *w != 0 {
                sticky = true;
                *w = 0;
            }
        }
        if cb > 0 {
            let mask = (1u64 << cb) - 1;
            if buf[cl] & mask != 0 {
                sticky = true;
                buf[cl] &= !mask;
            }
        }
        (cl, cb)
    } else {
        (0, 0)
    };
    if sticky && up {
        // add 2^cut (or 1 when cut ≤ 0)
        let mut carry = 1u64 << cb;
        let mut i = cl;
        while carry != 0 && i < top {
            let (s, c) = buf[i].overflowing_add(carry);
            buf[i] = s;
            carry = u64::from(c);
            i += 1;
        }
        if carry != 0 {
            // n' = 2^(64·top): a power of two
            return MpFloat::pow2(neg, exp + 64 * top as i64);
        }
    }
    // Normalize: shift left so that the top limb's top bit is set, strip zero low limbs.
    let s = buf[top - 1].leading_zeros();
    let mut j = 0;
    while buf[j] == 0 {
        j += 1;
    }
    if s > 0 {
        for i in (j + 1..top).rev() {
            buf[i] = (buf[i] << s) | (buf[i - 1] >> (64 - s));
        }
        buf[j] <<= s;
        while buf[j] == 0 {
            j += 1;
        }
    }
    let len = top - j;
    debug_assert!(len <= MAX_LIMBS);
    let new_exp = exp + 64 * j as i64 - s as i64;
    if !(-EXP_LIMIT..=EXP_LIMIT).contains(&new_exp) || new_exp + 64 * len as i64 > EXP_LIMIT {
        return MpFloat::infinity(neg);
    }
    // built in place (avoids a store-forwarding stall of copying a temporary array)
    let mut out = MpFloat {
        limbs: [0u64; MAX_LIMBS],
        exp: new_exp,
        len: len as u8,
        neg,
        inf: false,
    };
    for (d, &w) in out.limbs.iter_mut().zip(&buf[j..top]) {
        *d = w;
    }
    out
}

/// `a` rounded to `p` bits in direction `rnd`.
pub(crate) fn round_float(a: &MpFloat, rnd: Round, p: u32) -> MpFloat {
    if a.inf || a.len == 0 || a.len as u32 * 64 <= p {
        return *a;
    }
    let mut buf = [0u64; MAX_LIMBS];
    buf[..a.len as usize].copy_from_slice(a.mag());
    round_mag(
        &mut buf[..a.len as usize],
        a.exp,
        false,
        rnd.mag_up(a.neg),
        p,
        a.neg,
    )
}

/// `dst = src << shift` (`dst` zeroed beforehand); returns the number of limbs touched.
pub(crate) fn shl_into(dst: &mut [u64], src: &[u64], shift: u64) -> usize {
    let ls = (shift / 64) as usize;
    let bs = (shift % 64) as u32;
    if bs == 0 {
        dst[ls..ls + src.len()].copy_from_slice(src);
        return ls + src.len();
    }
    let mut carry = 0u64;
    for (d, &w) in dst[ls..].iter_mut().zip(src) {
        *d = (w << bs) | carry;
        carry = w >> (64 - bs);
    }
    dst[ls + src.len()] = carry;
    ls + src.len() + 1
}

/// `a += b` (equal lengths); returns the carry out.
pub(crate) fn add_in_place(a: &mut [u64], b: &[u64]) -> bool {
    let mut carry = false;
    for (x, &y) in a.iter_mut().zip(b) {
        let (s1, c1) = x.overflowing_add(y);
        let (s2, c2) = s1.overflowing_add(u64::from(carry));
        *x = s2;
        carry = c1 || c2;
    }
    carry
}

/// `a -= b` (equal lengths, `a ≥ b`).
pub(crate) fn sub_in_place(a: &mut [u64], b: &[u64]) {
    let mut borrow = false;
    for (x, &y) in a.iter_mut().zip(b) {
        let (d1, b1) = x.overflowing_sub(y);
        let (d2, b2) = d1.overflowing_sub(u64::from(borrow));
        *x = d2;
        borrow = b1 || b2;
    }
    debug_assert!(!borrow);
}

pub(crate) fn cmp_limbs(a: &[u64], b: &[u64]) -> Ordering {
    for (x, y) in a.iter().rev().zip(b.iter().rev()) {
        match x.cmp(y) {
            Ordering::Equal => {}
            o => return o,
        }
    }
    Ordering::Equal
}

/// `a + b` rounded to `p` bits in direction `rnd` (finite operands).
///
/// # Soundness
///
/// Let `|x| ≥ |y|` by top exponent `tx ≥ ty`, and `k = min(exp(x), tx − p − 2)`. If `|y| < 2^ty ≤
/// 2^k`, `y` is replaced by `±2^(k−1)`. Both the true sum and the replaced one lie strictly
/// inside the same open interval `(|x|, |x| + 2^k)` or `(|x| − 2^k, |x|)` between consecutive
/// multiples of `2^k` (`x` is such a multiple because `k ≤ exp(x)`), while every `p`-bit float
/// near the sum (which exceeds `2^(tx−2)`) is a multiple of `2^(tx−1−p) ≥ 2^(k+1)`; so no
/// rounding boundary separates the two and both round identically in either direction
/// (the "sticky bit" argument, Brent & Zimmermann, MCA §3.1–3.2). Otherwise the exact sum is formed in a buffer
/// of `BUF` limbs (the aligned span is below `tx − exp(y) < 1026` bits) and rounded once.
pub(crate) fn add_r(a: &MpFloat, b: &MpFloat, rnd: Round, p: u32) -> MpFloat {
    let p = p.clamp(1, INTERNAL_MAX); // the buffer bound below assumes p ≤ INTERNAL_MAX
    if b.len == 0 {
        return round_float(a, rnd, p);
    }
    if a.len == 0 {
        return round_float(b, rnd, p);
    }
    let (x, y) = if a.top() >= b.top() { (a, b) } else { (b, a) };
    let tx = x.top();
    let k = x.exp.min(tx - p as i64 - 2);
    let one = [1u64];
    let (ymag, yexp): (&[u64], i64) = if y.top() <= k {
        (&one, k - 1)
    } else {
        (y.mag(), y.exp)
    };
    let low = x.exp.min(yexp);
    let mut bx = [0u64; BUF];
    let mut by = [0u64; BUF];
    let nx = shl_into(&mut bx, x.mag(), (x.exp - low) as u64);
    let ny = shl_into(&mut by, ymag, (yexp - low) as u64);
    let n = nx.max(ny) + 1;
    if x.neg == y.neg {
        add_in_place(&mut bx[..n], &by[..n]);
        round_mag(&mut bx[..n], low, false, rnd.mag_up(x.neg), p, x.neg)
    } else {
        match cmp_limbs(&bx[..n], &by[..n]) {
            Ordering::Equal => MpFloat::ZERO,
            Ordering::Greater => {
                sub_in_place(&mut bx[..n], &by[..n]);
                round_mag(&mut bx[..n], low, false, rnd.mag_up(x.neg), p, x.neg)
            }
            Ordering::Less => {
                sub_in_place(&mut by[..n], &bx[..n]);
                round_mag(&mut by[..n], low, false, rnd.mag_up(y.neg), p, y.neg)
            }
        }
    }
}

pub(crate) fn sub_r(a: &MpFloat, b: &MpFloat, rnd: Round, p: u32) -> MpFloat {
    add_r(a, &b.negate(), rnd, p)
}

/// `a · b` rounded to `p` bits in direction `rnd` (finite operands): exact schoolbook product,
/// rounded once.
pub(crate) fn mul_r(a: &MpFloat, b: &MpFloat, rnd: Round, p: u32) -> MpFloat {
    if a.len == 0 || b.len == 0 {
        return MpFloat::ZERO;
    }
    let neg = a.neg != b.neg;
    let (la, lb) = (a.len as usize, b.len as usize);
    let mut buf = [0u64; 2 * MAX_LIMBS];
    for (i, &ai) in a.mag().iter().enumerate() {
        let ai = ai as u128;
        let mut carry = 0u64;
        for (j, &bj) in b.mag().iter().enumerate() {
            let t = ai * bj as u128 + buf[i + j] as u128 + carry as u128;
            buf[i + j] = t as u64;
            carry = (t >> 64) as u64;
        }
        buf[i + lb] = carry;
    }
    round_mag(
        &mut buf[..la + lb],
        a.exp + b.exp,
        false,
        rnd.mag_up(neg),
        p,
        neg,
    )
}

/// `a / d` for an integer `d ≥ 1`, rounded to `p` bits in direction `rnd`: long division by one
/// word with `p + 2` or more quotient bits; the remainder sets the sticky flag.
pub(crate) fn div_u64_r(a: &MpFloat, d: u64, rnd: Round, p: u32) -> MpFloat {
    let p = p.clamp(1, INTERNAL_MAX);
    debug_assert!(d > 0);
    if a.len == 0 || a.inf {
        return *a;
    }
    let la = a.len as usize;
    let extra = (p as usize + 66).div_ceil(64); // quotient has ≥ 64(la+extra) − 64 ≥ p+2 bits
    let n = la + extra;
    let mut q = [0u64; BUF];
    let mut rem: u128 = 0;
    for i in (0..n).rev() {
        let w = if i >= extra { a.limbs[i - extra] } else { 0 };
        let cur = (rem << 64) | w as u128;
        q[i] = (cur / d as u128) as u64;
        rem = cur % d as u128;
    }
    round_mag(
        &mut q[..n],
        a.exp - 64 * extra as i64,
        rem != 0,
        rnd.mag_up(a.neg),
        p,
        a.neg,
    )
}

/// `a / b` (`b ≠ 0`, finite) rounded to `p` bits in direction `rnd`.
///
/// # Soundness
///
/// With significands `A`, `B` of `la`, `lb` limbs (top bits set), the integer quotient
/// `q = ⌊A·2^(64e) / B⌋` has at least `64(la + e − lb) ≥ p + 2` bits for
/// `e = max(0, ⌈(p+2)/64⌉ + lb − la)`, and `A·2^(64e)/B = q + δ` with `δ ∈ [0,1)`, `δ > 0` iff the
/// remainder is nonzero; `round_mag` then rounds `q + δ` correctly. `q` and the remainder are
/// computed exactly by schoolbook long division (Knuth, TAOCP vol. 2, §4.3.1, Algorithm D;
/// Brent & Zimmermann, MCA §1.4.1).
pub(crate) fn div_r(a: &MpFloat, b: &MpFloat, rnd: Round, p: u32) -> MpFloat {
    let p = p.clamp(1, INTERNAL_MAX);
    if a.len == 0 {
        return MpFloat::ZERO;
    }
    let neg = a.neg != b.neg;
    let (la, lb) = (a.len as usize, b.len as usize);
    let e = ((p as usize + 2).div_ceil(64) + lb).saturating_sub(la);
    let nu = la + e;
    let mut u = [0u64; BUF + 2];
    u[e..nu].copy_from_slice(a.mag());
    let mut q = [0u64; BUF + 2];
    let (qlen, sticky) = if lb == 1 {
        let d = b.limbs[0] as u128;
        let mut rem: u128 = 0;
        for i in (0..nu).rev() {
            let cur = (rem << 64) | u[i] as u128;
            q[i] = (cur / d) as u64;
            rem = cur % d;
        }
        (nu, rem != 0)
    } else {
        let m = nu - lb;
        knuth_divrem(&mut u[..nu + 1], b.mag(), &mut q[..m + 1]);
        (m + 1, u[..lb].iter().any(|&w| w != 0))
    };
    round_mag(
        &mut q[..qlen],
        a.exp - 64 * e as i64 - b.exp,
        sticky,
        rnd.mag_up(neg),
        p,
        neg,
    )
}

/// Knuth's Algorithm D: divides `u` (`m + n + 1` limbs, top limb zero) by `v` (`n ≥ 2` limbs,
/// top bit of `v[n-1]` set, so no normalization shift is needed), writing the `m + 1` quotient
/// limbs to `q` and leaving the remainder in `u[..n]` (higher limbs become zero).
pub(crate) fn knuth_divrem(u: &mut [u64], v: &[u64], q: &mut [u64]) {
    let n = v.len();
    let m = u.len() - n - 1;
    debug_assert!(n >= 2 && v[n - 1] >> 63 == 1 && u[m + n] == 0 && q.len() == m + 1);
    pub(crate) const B: u128 = 1 << 64;
    let vtop = v[n - 1] as u128;
    let vnext = v[n - 2] as u128;
    for j in (0..=m).rev() {
        // estimate q̂ from the top two limbs; the partial remainder u[j..=j+n] is < B·v
        let num = ((u[j + n] as u128) << 64) | u[j + n - 1] as u128;
        let mut qhat = num / vtop;
        let mut rhat = num % vtop;
        while qhat >= B || qhat * vnext > ((rhat << 64) | u[j + n - 2] as u128) {
            qhat -= 1;
            rhat += vtop;
            if rhat >= B {
                break;
            }
        }
        // u[j..=j+n] -= q̂·v
        let mut borrow = false;
        let mut carry: u64 = 0;
        for i in 0..n {
            let prod = qhat * v[i] as u128 + carry as u128;
            carry = (prod >> 64) as u64;
            let (t, b1) = u[i + j].overflowing_sub(prod as u64);
            let (t, b2) = t.overflowing_sub(u64::from(borrow));
            u[i + j] = t;
            borrow = b1 || b2;
        }
        let (t, b1) = u[j + n].overflowing_sub(carry);
        let (t, b2) = t.overflowing_sub(u64::from(borrow));
        u[j + n] = t;
        if b1 || b2 {
            // q̂ was one too large: add v back
            qhat -= 1;
            let mut c = false;
            for i in 0..n {
                let (s1, c1) = u[i + j].overflowing_add(v[i]);
                let (s2, c2) = s1.overflowing_add(u64::from(c));
                u[i + j] = s2;
                c = c1 || c2;
            }
            u[j + n] = u[j + n].wrapping_add(u64::from(c));
        }
        debug_assert!(qhat < B);
        q[j] = qhat as u64;
    }
}

pub(crate) fn num_integer_div_rem(a: &BigUint, b: &BigUint) -> (BigUint, BigUint) {
    let q = a / b;
    let r = a - &q * b;
    (q, r)
}
