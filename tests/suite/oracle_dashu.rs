//! A pure-Rust multiprecision oracle (dashu) for the crate's hand-written sin/cos and for the
//! multiprecision interval type.
//!
//! * (a) [`Interval::sin_cos`] on point intervals over the whole range it reduces (subnormals up
//!   to 3·10⁶, both signs, ±0, doubles next to multiples of π/2) and on intervals of all widths
//!   must be the **tightest** interval of doubles containing the true range.
//! * (b) [`MpInterval`] `+ − × ÷` at precisions 2 … 512 bits, on thin and on wide arguments, must
//!   contain the exact result and be tight (correctly rounded outward: no `p`-bit number strictly
//!   between a bound and the exact extreme); `sin_cos` at 64, 128, 256 and 512 bits must contain
//!   the oracle's value and be at most 2 ulps (`2^(top − p)`) wide on points, with documented
//!   allowances for narrow intervals (midpoint form) and for arguments next to multiples of π/2.
//!
//! # The oracle
//!
//! Values are exact dyadic rationals `m·2^e` ([`Dy`], on [`IBig`]) or fixed-point enclosures
//! `[(v − ε)/2^s, (v + ε)/2^s]` ([`Encl`]). π comes from Machin's formula
//! `π = 16 atan(1/5) − 4 atan(1/239)` with exactly floored terms (each term of
//! `atan(1/n)·2^W = Σ (−1)^k 2^W/((2k+1) n^(2k+1))` is computed as a nested floor, which equals the
//! floor of the exact term), so `|π·2^W − P| ≤ 16(K₅+1) + 4(K₂₃₉+1)` (`K` terms each, tail below
//! one unit by Leibniz); it is cross-checked against dashu-float's own π (Chudnovsky). The
//! argument is reduced exactly, `r = x − kπ/2` with `k` the nearest integer, at 96 guard bits
//! beyond the target scale, and `sin r`, `cos r` are Taylor series in fixed point whose truncation
//! errors are bounded term by term (below 2.2 units per term, see [`taylor`]) plus the Leibniz
//! tail. The oracle is cross-checked against dashu-float's own (correctly rounded) `sin`/`cos`.
//!
//! For a double `x ≠ 0`, `sin x` and `cos x` are transcendental (Lindemann–Weierstrass), so they
//! are never doubles and the tightest enclosure is `[d, succ d]` with `d = RD(sin x)`. The
//! oracle's enclosure is refined (Ziv's strategy, doubling the scale) until it lies between two
//! consecutive doubles; the scale starts at `256 + 3·max(0, −log₂|x|)` bits (absolute error
//! about `2^(10−s)`), so the oracle's enclosure is narrower than an ulp of the result by a factor
//! above 2¹⁸⁰ (checked against dashu), also where `sin x` differs from `x` only in its `x³/6`
//! term (subnormal `x`).

use dashu_float::round::mode::HalfEven;
use dashu_float::FBig;
use dashu_int::ops::{BitTest, DivEuclid, UnsignedAbs};
use dashu_int::{IBig, Sign, UBig};
use num_traits::{One, Zero};
use std::cell::RefCell;
use std::cmp::Ordering;
use std::time::Instant;
use walker_prove::arith::interval::{Interval, SIN_COS_MAX_ARG};
use walker_prove::arith::mp_interval::{with_precision, MpFloat, MpInterval};
use walker_prove::arith::scalar::Scalar;

// ---------------------------------------------------------------------------------------------
// A deterministic generator
// ---------------------------------------------------------------------------------------------

/// splitmix64.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: u64) -> u64 {
        ((self.next() as u128 * n as u128) >> 64) as u64
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn coin(&mut self) -> bool {
        self.next() >> 63 == 1
    }
}

// ---------------------------------------------------------------------------------------------
// Exact dyadic and rational numbers
// ---------------------------------------------------------------------------------------------

/// The exact dyadic rational `m·2^e`.
#[derive(Clone, Debug)]
struct Dy {
    m: IBig,
    e: isize,
}

fn pow2(k: usize) -> IBig {
    IBig::ONE << k
}

impl Dy {
    fn int(m: i64) -> Dy {
        Dy {
            m: IBig::from(m),
            e: 0,
        }
    }

    fn of_f64(x: f64) -> Dy {
        assert!(x.is_finite());
        let bits = x.to_bits();
        let be = ((bits >> 52) & 0x7ff) as isize;
        let frac = bits & ((1 << 52) - 1);
        let (m, e) = if be == 0 {
            (frac, -1074)
        } else {
            (frac | (1 << 52), be - 1075)
        };
        let m = IBig::from(m);
        Dy {
            m: if x < 0.0 { -m } else { m },
            e,
        }
    }

    fn of_mp(f: &MpFloat) -> Dy {
        let (m, e) = f.to_bigint_exp().expect("finite endpoint");
        let (sign, bytes) = m.to_bytes_le();
        let mag = IBig::from(UBig::from_le_bytes(&bytes));
        Dy {
            m: if sign == num_bigint::Sign::Minus {
                -mag
            } else {
                mag
            },
            e: e as isize,
        }
    }

    fn to_num(&self) -> (num_bigint::BigInt, i64) {
        let (sign, mag) = self.m.clone().into_parts();
        let mag = num_bigint::BigInt::from_bytes_le(num_bigint::Sign::Plus, &mag.to_le_bytes());
        (
            if sign == Sign::Negative { -mag } else { mag },
            self.e as i64,
        )
    }

    fn is_zero(&self) -> bool {
        self.m.is_zero()
    }

    fn neg(&self) -> Dy {
        Dy {
            m: -&self.m,
            e: self.e,
        }
    }

    /// `2^(top−1) ≤ |x| < 2^top` (for `x ≠ 0`).
    fn top(&self) -> isize {
        self.m.bit_len() as isize + self.e
    }

    /// Both significands at the smaller exponent.
    fn aligned(&self, o: &Dy) -> (IBig, IBig, isize) {
        let e = self.e.min(o.e);
        (
            &self.m << (self.e - e) as usize,
            &o.m << (o.e - e) as usize,
            e,
        )
    }

    fn add(&self, o: &Dy) -> Dy {
        let (a, b, e) = self.aligned(o);
        Dy { m: a + b, e }
    }

    fn sub(&self, o: &Dy) -> Dy {
        self.add(&o.neg())
    }

    fn mul(&self, o: &Dy) -> Dy {
        Dy {
            m: &self.m * &o.m,
            e: self.e + o.e,
        }
    }

    fn cmp(&self, o: &Dy) -> Ordering {
        let (sa, sb) = (self.m.signum(), o.m.signum());
        if sa != sb {
            return sa.cmp(&sb);
        }
        if sa.is_zero() {
            return Ordering::Equal;
        }
        // Same sign, nonzero: compare magnitudes by their binary size first.
        let mag = match self.top().cmp(&o.top()) {
            Ordering::Equal => {
                let (a, b, _) = self.aligned(o);
                return a.cmp(&b);
            }
            ord => ord,
        };
        if sa > IBig::ZERO {
            mag
        } else {
            mag.reverse()
        }
    }

    fn le(&self, o: &Dy) -> bool {
        self.cmp(o) != Ordering::Greater
    }

    fn lt(&self, o: &Dy) -> bool {
        self.cmp(o) == Ordering::Less
    }

    fn to_f64_approx(&self) -> f64 {
        FBig::<HalfEven, 2>::from_parts(self.m.clone(), self.e)
            .to_f64()
            .value()
    }

    /// The largest double `≤ self` (finite range).
    fn round_down_f64(&self) -> f64 {
        let mut c = self.to_f64_approx();
        if !c.is_finite() {
            c = c.signum() * f64::MAX;
        }
        while !Dy::of_f64(c).le(self) {
            c = c.next_down();
        }
        while c.next_up().is_finite() && Dy::of_f64(c.next_up()).le(self) {
            c = c.next_up();
        }
        c
    }

    /// Whether the number has at most `p` significant bits.
    fn fits(&self, p: u32) -> bool {
        let m = &self.m;
        m.is_zero() || m.bit_len() - m.trailing_zeros().unwrap_or(0) <= p as usize
    }

    /// The next `p`-bit number above `self` (which must have at most `p` bits and be nonzero).
    fn next_up_p(&self, p: u32) -> Dy {
        assert!(self.fits(p) && !self.is_zero());
        let p = p as usize;
        let b = self.m.bit_len();
        let (mag, e) = if b <= p {
            (
                IBig::from((&self.m).unsigned_abs()) << (p - b),
                self.e - (p - b) as isize,
            )
        } else {
            let s = b - p; // only zero bits are dropped (fits)
            (
                IBig::from((&self.m).unsigned_abs()) >> s,
                self.e + s as isize,
            )
        };
        if self.m > IBig::ZERO {
            Dy {
                m: mag + IBig::ONE,
                e,
            }
        } else if mag == pow2(p - 1) {
            // −2^(p−1)·2^e: the next one up lies in the finer binade below.
            Dy {
                m: -(pow2(p) - IBig::ONE),
                e: e - 1,
            }
        } else {
            Dy {
                m: -(mag - IBig::ONE),
                e,
            }
        }
    }

    fn next_down_p(&self, p: u32) -> Dy {
        self.neg().next_up_p(p).neg()
    }
}

/// An exact rational `n/d`, `d > 0`.
#[derive(Clone, Debug)]
struct Q {
    n: IBig,
    d: IBig,
}

impl Q {
    fn of(x: &Dy) -> Q {
        if x.e >= 0 {
            Q {
                n: &x.m << x.e as usize,
                d: IBig::ONE,
            }
        } else {
            Q {
                n: x.m.clone(),
                d: pow2((-x.e) as usize),
            }
        }
    }
    fn div(a: &Dy, b: &Dy) -> Q {
        let (qa, qb) = (Q::of(a), Q::of(b));
        let (n, d) = (&qa.n * &qb.d, &qa.d * &qb.n);
        if d < IBig::ZERO {
            Q { n: -n, d: -d }
        } else {
            Q { n, d }
        }
    }
    fn cmp(&self, o: &Q) -> Ordering {
        (&self.n * &o.d).cmp(&(&o.n * &self.d))
    }
    fn cmp_dy(&self, x: &Dy) -> Ordering {
        self.cmp(&Q::of(x))
    }
}

// ---------------------------------------------------------------------------------------------
// π, argument reduction and the Taylor series in fixed point
// ---------------------------------------------------------------------------------------------

/// Scale of the cached π.
const PI_BITS: usize = 8192;

/// `atan(1/n)·2^w` as `(sum, terms)` with `|atan(1/n)·2^w − sum| ≤ terms + 1`.
fn atan_inv(n: u64, w: usize) -> (IBig, u64) {
    let n2 = IBig::from(n * n);
    let mut t = pow2(w) / IBig::from(n); // ⌊2^w / n^(2k+1)⌋ (nested floors are exact floors)
    let mut sum = IBig::ZERO;
    let mut k = 0u64;
    loop {
        let term = &t / IBig::from(2 * k + 1);
        if term.is_zero() {
            return (sum, k);
        }
        if k.is_multiple_of(2) {
            sum += term;
        } else {
            sum -= term;
        }
        t /= &n2;
        k += 1;
    }
}

thread_local! {
    static PI: RefCell<Option<(IBig, u64)>> = const { RefCell::new(None) };
}

/// `(P, ε)` with `|π·2^w − P| ≤ ε`, for `w ≤ PI_BITS − 32` (then `ε ≤ 2`).
fn pi_fixed(w: usize) -> (IBig, u64) {
    assert!(w <= PI_BITS - 32, "scale {w} beyond the cached π");
    let (p, err) = PI.with(|c| {
        c.borrow_mut()
            .get_or_insert_with(|| {
                let (a5, k5) = atan_inv(5, PI_BITS);
                let (a239, k239) = atan_inv(239, PI_BITS);
                (a5 * 16 - a239 * 4, 16 * (k5 + 1) + 4 * (k239 + 1))
            })
            .clone()
    });
    assert!(err < 1 << 31);
    (p >> (PI_BITS - w), 2)
}

/// The enclosure `[(v − ε)/2^s, (v + ε)/2^s]`.
#[derive(Clone, Debug)]
struct Encl {
    v: IBig,
    err: IBig,
    s: usize,
}

impl Encl {
    fn lo(&self) -> Dy {
        Dy {
            m: &self.v - &self.err,
            e: -(self.s as isize),
        }
    }
    fn hi(&self) -> Dy {
        Dy {
            m: &self.v + &self.err,
            e: -(self.s as isize),
        }
    }
    fn neg(&self) -> Encl {
        Encl {
            v: -&self.v,
            err: self.err.clone(),
            s: self.s,
        }
    }
    /// `(lo, hi)` intersected with `[−1, 1]` (the range of sin and cos).
    fn unit_bounds(&self) -> (Dy, Dy) {
        let (mut lo, mut hi) = (self.lo(), self.hi());
        if lo.lt(&Dy::int(-1)) {
            lo = Dy::int(-1);
        }
        if Dy::int(1).lt(&hi) {
            hi = Dy::int(1);
        }
        (lo, hi)
    }
}

/// `Σ_{j≥0} (−1)^j r^(2j+i)/(2j+i)!` for `i = 1` (sin) or `i = 0` (cos), `r = v/2^s` exact with
/// `|r| ≤ 1.2`.
///
/// Each term `t_{j+1} = ⌊⌊t_j·r2/2^s⌋/d⌋` (`r2 = ⌊v²/2^s⌋`, `d = (2j+i+1)(2j+i+2)`) has an error
/// `e_{j+1} ≤ (e_j·1.44 + |T_j|/2^s + 1)/d + 1`, which stays below 2.2 units (`d ≥ 2`, and
/// `d ≥ 6` after the first step). Summing stops at the first zero term `t_J`, whose exact value is
/// below 3.2 units and bounds the alternating tail. Total: at most `3J + 4` units; `4J + 8` is used.
fn taylor(v: &IBig, s: usize, odd: bool) -> Encl {
    assert!(v.bit_len() <= s + 1, "|r| > 2");
    let r2 = (v * v) >> s;
    let mut t = if odd { v.clone() } else { pow2(s) };
    let mut sum = t.clone();
    let mut j: usize = 0;
    let i = usize::from(odd);
    loop {
        let d = IBig::from(((2 * j + i + 1) * (2 * j + i + 2)) as u64);
        t = ((&t * &r2) >> s) / d;
        j += 1;
        if t.is_zero() {
            break;
        }
        if j % 2 == 1 {
            sum -= &t;
        } else {
            sum += &t;
        }
    }
    Encl {
        v: sum,
        err: IBig::from(4 * j as u64 + 8),
        s,
    }
}

/// The quadrant `k` and `r = x − kπ/2` at scale `s`, with the nearest `k`. `|x| < 2^62`.
fn reduce(x: &Dy, s: usize) -> (i64, Encl) {
    // Work at scale w + 1 where x·2^w is an integer and 2^(w−s) dwarfs k·ε(π).
    let w = (s + 96).max((-x.e).max(0) as usize);
    let (p, ep) = pi_fixed(w);
    assert!(x.e + w as isize >= 0);
    // x·2^w exactly, and k = ⌊2x/π + 1/2⌋ = ⌊(4·xw + P)/(2P)⌋.
    let xw = &x.m << (x.e + w as isize) as usize;
    let num: IBig = xw.clone() * IBig::from(4) + &p;
    let den: IBig = &p * IBig::from(2);
    let k: IBig = num.div_euclid(&den);
    let k = i64::try_from(k).expect("|x| < 2^62");
    // r·2^(w+1) = 2·xw − k·P ± |k|·ε
    let rw = xw * IBig::from(2) - &p * IBig::from(k);
    let shift = w + 1 - s;
    let err_w = IBig::from(k.unsigned_abs()) * IBig::from(ep);
    let v = rw >> shift;
    let err = (err_w >> shift) + IBig::from(2);
    (k, Encl { v, err, s })
}

/// Enclosures of `(sin x, cos x)` at scale `s` (absolute error about `2^(12−s)`).
fn sin_cos_encl(x: &Dy, s: usize) -> (Encl, Encl) {
    assert!(x.top() <= 62);
    let (k, r) = reduce(x, s);
    // The series are evaluated at the exact v/2^s; |sin r − sin r'| ≤ |r − r'| (likewise cos).
    let mut sn = taylor(&r.v, s, true);
    let mut cs = taylor(&r.v, s, false);
    sn.err += &r.err;
    cs.err += &r.err;
    match k.rem_euclid(4) {
        0 => (sn, cs),
        1 => (cs, sn.neg()),
        2 => (sn.neg(), cs.neg()),
        _ => (cs.neg(), sn),
    }
}

/// The initial oracle scale for an argument of binary size `top`.
fn base_scale(top: isize, extra: usize) -> usize {
    256 + extra + 3 * (-top).max(0) as usize
}

/// The tightest interval of doubles `[d, succ d]` containing the irrational value enclosed by
/// `e`, if the enclosure is narrow enough to decide it.
fn tight_f64(e: &Encl) -> Option<(f64, f64)> {
    let (lo, hi) = e.unit_bounds();
    let d = lo.round_down_f64();
    let u = d.next_up();
    hi.le(&Dy::of_f64(u)).then_some((d, u))
}

/// The tightest intervals of doubles containing `sin x` and `cos x` for a double `x`
/// (`|x| < 2^62`), refining the scale until decided.
fn oracle_point(x: f64) -> ((f64, f64), (f64, f64)) {
    if x == 0.0 {
        return ((0.0, 0.0), (1.0, 1.0));
    }
    let dx = Dy::of_f64(x);
    let mut s = base_scale(dx.top(), 0);
    loop {
        let (se, ce) = sin_cos_encl(&dx, s);
        if let (Some(a), Some(b)) = (tight_f64(&se), tight_f64(&ce)) {
            return (a, b);
        }
        s *= 2;
        assert!(s <= PI_BITS - 200, "sin/cos({x:e}) undecided");
    }
}

/// The multiples `m·π/2` in `[a, b]`, decided exactly (`None` if one is undecidable at 8000
/// bits, or `Some(None)` if there are more than eight, then the range is `[−1, 1]`).
fn critical_points(a: &Dy, b: &Dy) -> Option<Option<Vec<i64>>> {
    let (fa, fb) = (a.to_f64_approx(), b.to_f64_approx());
    let two_over_pi = std::f64::consts::FRAC_2_PI;
    let m0 = (fa * two_over_pi).floor() as i64 - 1;
    let m1 = (fb * two_over_pi).ceil() as i64 + 1;
    if m1 - m0 > 12 {
        return Some(None);
    }
    // x vs m·π/2 exactly: compare 2·x·2^w with m·P ± |m|·ε.
    let side = |x: &Dy, m: i64| -> Option<Ordering> {
        if m == 0 {
            return Some(x.m.signum().cmp(&IBig::ZERO));
        }
        let w = (PI_BITS - 200).min(((-x.e).max(0) as usize).max(400));
        assert!(x.e + w as isize >= 0, "argument too fine for the cached π");
        let (p, ep) = pi_fixed(w);
        let d = (&x.m << (x.e + w as isize) as usize) * 2 - p * IBig::from(m);
        let tol = IBig::from(m.unsigned_abs()) * IBig::from(ep);
        if d > tol {
            Some(Ordering::Greater)
        } else if d < -tol {
            Some(Ordering::Less)
        } else {
            None
        }
    };
    let mut inside = Vec::new();
    for m in m0..=m1 {
        let ge_a = side(a, m)? != Ordering::Greater; // m·π/2 ≥ a
        let le_b = side(b, m)? != Ordering::Less; // m·π/2 ≤ b
        if ge_a && le_b {
            inside.push(m);
        }
    }
    Some(Some(inside))
}

/// `[lo, hi]` extended by the extreme values at the critical points `m` (`sin`: `m ≡ 1, 3`;
/// `cos`: `m ≡ 0, 2 (mod 4)`).
fn extend_f64(mut lo: f64, mut hi: f64, ms: &[i64], sine: bool) -> (f64, f64) {
    for &m in ms {
        match (m.rem_euclid(4), sine) {
            (1, true) | (0, false) => hi = 1.0,
            (3, true) | (2, false) => lo = -1.0,
            _ => {}
        }
    }
    (lo, hi)
}

/// The tightest intervals of doubles containing `sin X`, `cos X` for `X = [a, b]`.
fn oracle_interval(a: f64, b: f64) -> ((f64, f64), (f64, f64)) {
    let (sa, ca) = oracle_point(a);
    if a == b {
        return (sa, ca);
    }
    let (sb, cb) = oracle_point(b);
    let Some(ms) = critical_points(&Dy::of_f64(a), &Dy::of_f64(b)).expect("decided") else {
        return ((-1.0, 1.0), (-1.0, 1.0));
    };
    (
        extend_f64(sa.0.min(sb.0), sa.1.max(sb.1), &ms, true),
        extend_f64(ca.0.min(cb.0), ca.1.max(cb.1), &ms, false),
    )
}

// ---------------------------------------------------------------------------------------------
// The oracle itself
// ---------------------------------------------------------------------------------------------

#[test]
fn oracle_pi_matches_dashu_chudnovsky() {
    // Machin (ours) against dashu-float's Chudnovsky π at 4000 bits, to within 4 units.
    let w = 4000;
    let (p, ep) = pi_fixed(w);
    let d = FBig::<HalfEven, 2>::pi(w + 8);
    let (m, e) = d.into_repr().into_parts();
    let scaled = if e + w as isize >= 0 {
        m << (e + w as isize) as usize
    } else {
        m >> (-(e + w as isize)) as usize
    };
    let diff = (&scaled - &p).unsigned_abs();
    assert!(diff <= UBig::from(ep + 2), "π differs by {diff} units");
    // And the first digits: π = 3.14159265358979323846264338327950288…
    let digits = (p * IBig::from(10u64).pow(36)) >> w;
    assert_eq!(digits.to_string(), "3141592653589793238462643383279502884");
}

#[test]
fn oracle_matches_dashu_sin_cos() {
    // Our Taylor/Machin enclosures contain dashu-float's correctly rounded 320-bit sin and cos.
    let mut rng = Rng(0x0dd5_eed5);
    let mut n = 0;
    for i in 0..300 {
        let x = match i % 3 {
            0 => rng.range(-10.0, 10.0),
            1 => rng.range(-3e6, 3e6),
            _ => rng.range(-1.0, 1.0) * 2f64.powi(-(rng.below(60) as i32)),
        };
        let dx = Dy::of_f64(x);
        let s = base_scale(dx.top(), 0);
        let (se, ce) = sin_cos_encl(&dx, s);
        let f = FBig::<HalfEven, 2>::try_from(x)
            .expect("finite")
            .with_precision(320)
            .value();
        let (fs, fc) = f.sin_cos();
        for (ours, theirs, name) in [(&se, fs, "sin"), (&ce, fc, "cos")] {
            let (m, e) = theirs.into_repr().into_parts();
            let t = Dy { m, e };
            // dashu's value is within 2^-319 relative of the truth.
            let slack = Dy {
                m: IBig::ONE,
                e: t.top() - 318,
            };
            assert!(
                ours.lo().sub(&slack).le(&t) && t.le(&ours.hi().add(&slack)),
                "{name}({x:e}): dashu {} outside the oracle's enclosure",
                t.to_f64_approx()
            );
            // The oracle's own error is far below an ulp of the result.
            let width = Dy {
                m: &ours.err * 2,
                e: -(ours.s as isize),
            };
            let ulp = Dy {
                m: IBig::ONE,
                e: t.top() - 53,
            };
            assert!(
                width.top() < ulp.top() - 180,
                "{name}({x:e}): oracle too coarse"
            );
            n += 1;
        }
    }
    assert_eq!(n, 600);
}

#[test]
fn oracle_known_values() {
    // sin 1, cos 1 (digits from the literature) and the extremes of the range.
    let (s, c) = sin_cos_encl(&Dy::int(1), 300);
    let digits = |e: &Encl| (e.v.clone() * IBig::from(10u64).pow(30)) >> e.s;
    assert_eq!(digits(&s).to_string(), "841470984807896506652502321630");
    assert_eq!(digits(&c).to_string(), "540302305868139717400936607442");
    // The smallest subnormal: sin x ∈ (pred x, x), cos x ∈ (pred 1, 1).
    let tiny = f64::from_bits(1);
    assert_eq!(oracle_point(tiny), ((0.0, tiny), (1f64.next_down(), 1.0)));
    assert_eq!(
        oracle_point(-tiny),
        ((-tiny, -0.0), (1f64.next_down(), 1.0))
    );
    // sin(fl(π)) = 1.2246467991473532e-16…, the ITF1788 value.
    let (sp, _) = oracle_point(std::f64::consts::PI);
    assert_eq!(
        sp,
        (
            f64::from_bits(0x3ca1_a626_3314_5c06),
            f64::from_bits(0x3ca1_a626_3314_5c07)
        )
    );
}

// ---------------------------------------------------------------------------------------------
// (a) Interval::sin_cos
// ---------------------------------------------------------------------------------------------

fn pair(x: Interval) -> (f64, f64) {
    (x.inf(), x.sup())
}

/// `Interval::sin_cos` of the point `x` must be the tightest enclosure.
fn check_point(x: f64) {
    let (s, c) = Interval::point(x).sin_cos();
    let (os, oc) = oracle_point(x);
    assert_eq!(pair(s), os, "sin({x:e} = {:#018x})", x.to_bits());
    assert_eq!(pair(c), oc, "cos({x:e} = {:#018x})", x.to_bits());
}

/// A double with a random significand and binary exponent in `lo..=hi` (unbiased), random sign.
fn random_binade(rng: &mut Rng, lo: i64, hi: i64) -> f64 {
    let e = lo + rng.below((hi - lo + 1) as u64) as i64;
    let m = rng.next() & ((1 << 52) - 1);
    let x = if e < -1022 {
        // subnormal: 2^e ≤ x < 2^(e+1) with e ≥ −1074
        f64::from_bits((1u64 << (e + 1074)) | (m >> (-1022 - e)))
    } else {
        f64::from_bits((((e + 1023) as u64) << 52) | m)
    };
    if rng.coin() {
        -x
    } else {
        x
    }
}

#[test]
fn interval_sin_cos_points_are_tightest() {
    let t0 = Instant::now();
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut n = 0;
    let mut check = |x: f64| {
        check_point(x);
        n += 1;
    };
    // Fixed points: zeros, subnormals, the tiny-argument threshold 2^-30, the reduction limit.
    let tiny_arg = 2f64.powi(-30);
    for x in [
        0.0,
        -0.0,
        f64::from_bits(1),
        f64::from_bits(2),
        f64::MIN_POSITIVE.next_down(),
        f64::MIN_POSITIVE,
        1e-300,
        1e-8,
        tiny_arg.next_down(),
        tiny_arg,
        tiny_arg.next_up(),
        0.785,
        1.0,
        std::f64::consts::FRAC_PI_4,
        std::f64::consts::FRAC_PI_2,
        std::f64::consts::PI,
        7.0921936459584005,
        1e5,
        2.9e6,
        SIN_COS_MAX_ARG.next_down(),
        SIN_COS_MAX_ARG,
    ] {
        check(x);
        check(-x);
    }
    for i in 0..80_000 {
        let x = match i % 8 {
            0 => rng.range(-10.0, 10.0),
            1 => rng.range(-1e3, 1e3),
            2 => rng.range(-SIN_COS_MAX_ARG, SIN_COS_MAX_ARG),
            3 => rng.range(-1e-6, 1e-6),
            4 => rng.range(-1.0, 1.0) * 10f64.powi(-(rng.below(300) as i32)),
            // Every binade from the subnormals to [2^20, 2^21) (3e6 < 2^22).
            5 => random_binade(&mut rng, -1074, 20),
            6 => random_binade(&mut rng, -1074, -1023), // subnormals
            _ => random_binade(&mut rng, -40, 20),
        };
        check(x);
    }
    // Doubles next to multiples of π/2 (hardest for the reduction), four on each side.
    let ks: Vec<i64> = (-2000..=2000)
        .chain((0..400).map(|_| rng.below(1_909_859) as i64 * if rng.coin() { 1 } else { -1 }))
        .chain([1_000_000, -1_234_567, 1_909_858, -1_909_858])
        .collect();
    for &k in &ks {
        let x = k as f64 * std::f64::consts::FRAC_PI_2;
        let (mut up, mut dn) = (x, x);
        check(x);
        for _ in 0..4 {
            up = up.next_up();
            dn = dn.next_down();
            check(up);
            check(dn);
        }
    }
    // Beyond the reduction range: [−1, 1] (sound, no information).
    for x in [SIN_COS_MAX_ARG.next_up(), 1e7, 1e300, f64::MAX] {
        let (s, c) = Interval::point(x).sin_cos();
        assert_eq!((pair(s), pair(c)), ((-1.0, 1.0), (-1.0, 1.0)));
    }
    println!(
        "oracle (a): {n} points, every sin and cos the tightest enclosure ({:.2} s)",
        t0.elapsed().as_secs_f64()
    );
}

/// The allowance for an endpoint 0 of a non-point interval: the crate encloses `sin` at that
/// endpoint by `[−12·2⁻¹⁰⁷⁴, 12·2⁻¹⁰⁷⁴]` instead of `[0, 0]` (sound; `sin_cos` is exact only for
/// the point `[0, 0]` and runs the Taylor kernel on `r = 0` for an endpoint, see the ITF1788
/// test), so a bound may be off by up to that much. Returns whether it applied.
fn zero_endpoint_allowance(x: (f64, f64), ours: (f64, f64), tight: (f64, f64)) -> bool {
    let tiny = 12.0 * f64::from_bits(1);
    let near = |o: f64, t: f64| (o - t).abs() <= tiny;
    x.0 < x.1 && (x.0 == 0.0 || x.1 == 0.0) && near(ours.0, tight.0) && near(ours.1, tight.1)
}

#[test]
fn interval_sin_cos_intervals_are_tightest() {
    let t0 = Instant::now();
    let mut rng = Rng(0x1234_5678_9abc_def1);
    let (mut n, mut zero_endpoint, mut with_zero_bound) = (0, 0, 0);
    let mut check = |a: f64, b: f64| {
        with_zero_bound += usize::from(a < b && (a == 0.0 || b == 0.0));
        let x = Interval::new(a, b).expect("ordered");
        let (s, c) = x.sin_cos();
        let (os, oc) = oracle_interval(a, b);
        for (ours, tight, name) in [(pair(s), os, "sin"), (pair(c), oc, "cos")] {
            // Sound: the tightest enclosure is inside ours.
            assert!(
                ours.0 <= tight.0 && tight.1 <= ours.1,
                "{name}([{a:e}, {b:e}]): {ours:?} misses {tight:?}"
            );
            if ours != tight {
                assert!(
                    zero_endpoint_allowance((a, b), ours, tight),
                    "{name}([{a:e}, {b:e}]): {ours:?} is not the tightest {tight:?}"
                );
                zero_endpoint += 1;
            }
        }
        n += 1;
    };
    for i in 0..20_000 {
        let scale = [1e-12, 1e-6, 1e-3, 0.1, 1.0, 4.0][i % 6];
        let cen = match i % 4 {
            0 | 1 => rng.range(-100.0, 100.0),
            2 => rng.range(-SIN_COS_MAX_ARG, SIN_COS_MAX_ARG),
            _ => rng.range(-1.0, 1.0) * 10f64.powi(-(rng.below(30) as i32)),
        };
        let a = cen;
        let b = (cen + scale * rng.unit()).min(SIN_COS_MAX_ARG);
        if a <= b {
            check(a, b);
        }
    }
    // Around 0 and with a bound 0.
    for &t in &[f64::from_bits(1), 1e-300, 1e-20, 1e-5, 0.5, 1.0, 3.0, 7.0] {
        check(-t, t);
        check(0.0, t);
        check(-t, 0.0);
        check(-t, 2.0 * t);
    }
    // [pred x, succ x] around x = fl(k·π/2): the extreme value at k·π/2 must be included.
    for k in (-3000i64..=3000).chain([1_000_000, -1_234_567, 1_909_858]) {
        let x = k as f64 * std::f64::consts::FRAC_PI_2;
        check(x.next_down(), x.next_up());
        check(x, x.next_up());
        check(x.next_down(), x);
    }
    // Wider than 2π, and unbounded: [−1, 1].
    for (a, b) in [
        (0.0, 7.0),
        (-1e6, 1e6),
        (1.0, 1.0 + 2.0 * std::f64::consts::PI),
    ] {
        let (s, c) = Interval::new(a, b).unwrap().sin_cos();
        assert_eq!((pair(s), pair(c)), ((-1.0, 1.0), (-1.0, 1.0)));
        check(a, b);
    }
    let (s, c) = Interval::ENTIRE.sin_cos();
    assert_eq!((pair(s), pair(c)), ((-1.0, 1.0), (-1.0, 1.0)));
    println!(
        "oracle (a): {n} intervals tightest except {zero_endpoint} bounds next to a zero \
         endpoint ({:.2} s)",
        t0.elapsed().as_secs_f64()
    );
    // The allowance is only ever used for intervals with a bound 0.
    assert!(
        zero_endpoint <= 2 * with_zero_bound,
        "{zero_endpoint} of {with_zero_bound}"
    );
}

// ---------------------------------------------------------------------------------------------
// (b) MpInterval
// ---------------------------------------------------------------------------------------------

/// A random nonzero number with at most `p` significant bits and exponent in `±exp_range`.
fn random_dy(rng: &mut Rng, p: u32, exp_range: i64) -> Dy {
    let bits = 1 + rng.below(u64::from(p)) as usize;
    let bits = if rng.coin() { p as usize } else { bits };
    let mut m = IBig::ZERO;
    let mut have = 0;
    while have < bits {
        m = (m << 64) + IBig::from(rng.next());
        have += 64;
    }
    let mut m = m >> (have - bits);
    m |= pow2(bits - 1); // exactly `bits` bits
    let e = rng.below((2 * exp_range + 1) as u64) as i64 - exp_range - bits as i64;
    Dy {
        m: if rng.coin() { -m } else { m },
        e: e as isize,
    }
}

/// The smallest `p`-bit number `≥ d`.
fn round_up_p(d: &Dy, p: u32) -> Dy {
    if d.fits(p) {
        return d.clone();
    }
    let shift = d.m.bit_len() - p as usize;
    Dy {
        m: (&d.m >> shift) + 1, // floor, then up: the dropped bits are not all zero
        e: d.e + shift as isize,
    }
}

fn mp_of(x: &Dy) -> MpInterval {
    let (m, e) = x.to_num();
    let r = MpInterval::from_bigint_exp(&m, e);
    assert!(r.is_thin());
    r
}

fn bounds(x: &MpInterval) -> (Dy, Dy) {
    assert!(!x.is_entire());
    (Dy::of_mp(x.lo()), Dy::of_mp(x.hi()))
}

/// An exact extreme value: dyadic for `+ − ×`, rational for `÷`.
#[derive(Clone, Debug)]
enum Exact {
    Dy(Dy),
    Q(Q),
}

impl Exact {
    fn cmp_dy(&self, x: &Dy) -> Ordering {
        match self {
            Exact::Dy(d) => d.cmp(x),
            Exact::Q(q) => q.cmp_dy(x),
        }
    }
    fn cmp(&self, o: &Exact) -> Ordering {
        let q = |e: &Exact| match e {
            Exact::Dy(d) => Q::of(d),
            Exact::Q(q) => q.clone(),
        };
        q(self).cmp(&q(o))
    }
}

/// `lo` is the `p`-bit rounding down of `v`: `lo ≤ v < next_p(lo)` (or `lo = v`).
fn is_round_down(lo: &Dy, v: &Exact, p: u32) -> bool {
    match v.cmp_dy(lo) {
        Ordering::Equal => true,
        Ordering::Less => false,
        Ordering::Greater => lo.is_zero() || v.cmp_dy(&lo.next_up_p(p)) == Ordering::Less,
    }
}

fn is_round_up(hi: &Dy, v: &Exact, p: u32) -> bool {
    match v.cmp_dy(hi) {
        Ordering::Equal => true,
        Ordering::Greater => false,
        Ordering::Less => hi.is_zero() || v.cmp_dy(&hi.next_down_p(p)) == Ordering::Greater,
    }
}

/// The exact range of `X ∘ Y`: min and max over the endpoint combinations.
fn exact_range(op: char, x: &(Dy, Dy), y: &(Dy, Dy)) -> (Exact, Exact) {
    let mut vals: Vec<Exact> = Vec::new();
    for a in [&x.0, &x.1] {
        for b in [&y.0, &y.1] {
            vals.push(match op {
                '+' => Exact::Dy(a.add(b)),
                '-' => Exact::Dy(a.sub(b)),
                '*' => Exact::Dy(a.mul(b)),
                _ => Exact::Q(Q::div(a, b)),
            });
        }
    }
    let min = vals
        .iter()
        .min_by(|a, b| a.cmp(b))
        .expect("four values")
        .clone();
    let max = vals
        .iter()
        .max_by(|a, b| a.cmp(b))
        .expect("four values")
        .clone();
    (min, max)
}

/// `X ∘ Y` at precision `p` must be `[RD_p(min), RU_p(max)]` of the exact range.
fn check_mp_op(op: char, x: &MpInterval, y: &MpInterval, p: u32) {
    let r = match op {
        '+' => x + y,
        '-' => x - y,
        '*' => x * y,
        _ => x / y,
    };
    let (bx, by) = (bounds(x), bounds(y));
    if op == '/' && by.0.le(&Dy::int(0)) && Dy::int(0).le(&by.1) {
        assert!(r.is_entire(), "{x:?} / {y:?} with 0 in the divisor");
        return;
    }
    let (min, max) = exact_range(op, &bx, &by);
    let (lo, hi) = bounds(&r);
    assert!(
        is_round_down(&lo, &min, p) && is_round_up(&hi, &max, p),
        "p = {p}: {x:?} {op} {y:?} = {r:?}, exact range [{min:?}, {max:?}]"
    );
    assert!(
        lo.fits(p) && hi.fits(p),
        "p = {p}: bounds wider than p bits"
    );
}

#[test]
fn mp_interval_arithmetic_is_tight() {
    let t0 = Instant::now();
    let mut rng = Rng(0xa11c_e5ee_d000_0001);
    let mut n = 0;
    for p in [2, 3, 24, 53, 64, 113, 128, 256, 512] {
        with_precision(p, || {
            for i in 0..1_500 {
                let er = if i % 10 == 0 { 3000 } else { 40 };
                let (a, b) = (random_dy(&mut rng, p, er), random_dy(&mut rng, p, er));
                // Thin operands, plus cancellation: b a few p-bit steps away from ±a.
                let b = if i % 5 == 0 {
                    let mut c = a.clone();
                    for _ in 0..=rng.below(3) {
                        c = c.next_up_p(p);
                    }
                    if rng.coin() {
                        c.neg()
                    } else {
                        c
                    }
                } else {
                    b
                };
                let (x, y) = (mp_of(&a), mp_of(&b));
                // Wide operands: hulls of two random numbers each.
                let (c, d) = (random_dy(&mut rng, p, 40), random_dy(&mut rng, p, 40));
                let (wx, wy) = (x.hull(&mp_of(&c)), y.hull(&mp_of(&d)));
                for op in ['+', '-', '*', '/'] {
                    check_mp_op(op, &x, &y, p);
                    check_mp_op(op, &x, &x, p);
                    check_mp_op(op, &wx, &wy, p);
                    check_mp_op(op, &wx, &y, p);
                    n += 4;
                }
            }
        });
    }
    println!(
        "oracle (b): {n} MpInterval + − × ÷ results, all the tightest outward rounding ({:.2} s)",
        t0.elapsed().as_secs_f64()
    );
}

/// The oracle's enclosures of `sin x`, `cos x` for a dyadic `x`, accurate to about
/// `2^-(p+128)` relative.
fn oracle_dy(x: &Dy, p: u32) -> (Encl, Encl) {
    let s = base_scale(x.top(), p as usize + 128);
    sin_cos_encl(x, s)
}

/// Width of `r` in ulps of precision `p`, the ulp `2^(top − p)` taken at the larger magnitude
/// of its bounds, `2^(top−1) ≤ max(|lo|, |hi|) < 2^top`. (Next to a power of two the tight
/// enclosure straddles two binades: `[2^t − 2^(t−p), 2^t + 2^(t+1−p)]` is 1.5 ulps.)
fn width_ulps(r: &MpInterval, p: u32) -> f64 {
    let (lo, hi) = bounds(r);
    let w = hi.sub(&lo);
    if w.is_zero() {
        return 0.0;
    }
    let t = |d: &Dy| if d.is_zero() { isize::MIN } else { d.top() };
    Dy {
        m: w.m,
        e: w.e - (t(&lo).max(t(&hi)) - p as isize),
    }
    .to_f64_approx()
}

/// `r ⊇ [lo, hi]`.
fn contains(r: &MpInterval, lo: &Dy, hi: &Dy) -> bool {
    let (a, b) = bounds(r);
    a.le(lo) && hi.le(&b)
}

#[test]
fn mp_interval_sin_cos_points() {
    let t0 = Instant::now();
    let mut rng = Rng(0x5151_c0c0_5151_c0c0);
    let (mut n, mut one_ulp) = (0, 0);
    let mut near_half_pi_worst = f64::NEG_INFINITY; // log2 of the relative width
    for p in [64u32, 128, 256, 512] {
        let count = if p == 512 { 500 } else { 3_000 };
        with_precision(p, || {
            let mut check = |x: &Dy, near_critical: bool| {
                let (s, c) = mp_of(x).sin_cos();
                let (os, oc) = oracle_dy(x, p);
                for (r, o, name) in [(&s, &os, "sin"), (&c, &oc, "cos")] {
                    let (lo, hi) = o.unit_bounds();
                    assert!(
                        contains(r, &lo, &hi),
                        "p = {p}: {name}({}) = {r:?} misses the oracle",
                        x.to_f64_approx()
                    );
                    let k = width_ulps(r, p);
                    if near_critical {
                        near_half_pi_worst = near_half_pi_worst.max(k.log2() - f64::from(p));
                    } else {
                        assert!(
                            k <= 2.0,
                            "p = {p}: {name}({}) = {r:?} is {k} ulps wide",
                            x.to_f64_approx()
                        );
                        one_ulp += usize::from(k <= 1.0);
                    }
                }
                n += 1;
            };
            for i in 0..count {
                let x = match i % 4 {
                    0 => random_dy(&mut rng, p, 2),
                    1 => random_dy(&mut rng, p, 20),
                    2 => random_dy(&mut rng, p, 300),
                    _ => {
                        let mut d = random_dy(&mut rng, p, 0);
                        d.e += 40 - d.top(); // |x| in [2^39, 2^40)
                        d
                    }
                };
                let x = if x.top() > 60 {
                    random_dy(&mut rng, p, 2)
                } else {
                    x
                };
                check(&x, false);
            }
            for x in [
                Dy::int(1),
                Dy::int(-3),
                Dy::of_f64(1e-300),
                Dy::int(1 << 50),
            ] {
                check(&x, false);
            }
            // p-bit numbers next to k·π/2: sin or cos is tiny, and cancels about p bits.
            for k in [1i64, 2, 3, -7, 1000, 123_456_789] {
                let (pi, _) = pi_fixed(4000);
                let v = Dy {
                    m: pi * IBig::from(k),
                    e: -4001,
                };
                let shift = v.m.bit_len() - p as usize;
                let mut x = Dy {
                    m: &v.m >> shift,
                    e: v.e + shift as isize,
                };
                for _ in 0..3 {
                    check(&x, true);
                    x = x.next_up_p(p);
                }
            }
        });
        // The point 0 is exact.
        with_precision(p, || {
            let (s, c) = MpInterval::zero().sin_cos();
            assert!(s.is_zero() && c == MpInterval::one());
        });
    }
    println!(
        "oracle (b): {n} MpInterval sin_cos points, each ⊇ the oracle and ≤ 2 ulps wide \
         ({one_ulp} of them 1 ulp wide); next to k·π/2 the width is up to 2^{near_half_pi_worst:.1} \
         relative ({:.2} s)",
        t0.elapsed().as_secs_f64()
    );
    // Next to k·π/2 the fixed guard bits (48 + log2|x|) bound the relative width (documented
    // limitation of `sin_cos_point`, no Ziv loop): never worse than 2^-40 relative.
    assert!(near_half_pi_worst <= -40.0, "{near_half_pi_worst}");
}

#[test]
fn mp_interval_sin_cos_intervals() {
    let t0 = Instant::now();
    let mut rng = Rng(0x7777_1234_4321_7777);
    let mut n = 0;
    for p in [64u32, 128, 256] {
        with_precision(p, || {
            for i in 0..700 {
                let a = {
                    let d = random_dy(&mut rng, p, 3);
                    if d.top() > 8 {
                        Dy::int(1)
                    } else {
                        d
                    }
                };
                // Widths from 2^-60 (midpoint form) to about 4 (endpoint form, critical points).
                let wexp = [-60isize, -30, -21, -19, -8, 0, 2][i % 7];
                let w = Dy {
                    m: IBig::from(1 + rng.below(1 << 20)),
                    e: wexp - 20,
                };
                let b = round_up_p(&a.add(&w), p);
                let x = mp_of(&a).hull(&mp_of(&b));
                let (s, c) = x.sin_cos();
                let (sa, ca) = oracle_dy(&a, p);
                let (sb, cb) = oracle_dy(&b, p);
                let ms = critical_points(&a, &b)
                    .expect("decided")
                    .expect("few critical points");
                for (r, ea, eb, sine) in [(&s, &sa, &sb, true), (&c, &ca, &cb, false)] {
                    // The true range lies in [min lo, max hi] ∪ extremes, and contains
                    // [max lo, min hi] of the extreme bounds' enclosures.
                    let (la, ha) = ea.unit_bounds();
                    let (lb, hb) = eb.unit_bounds();
                    let (mut lo, mut hi) = (
                        if la.lt(&lb) { la } else { lb },
                        if ha.lt(&hb) { hb } else { ha },
                    );
                    for &m in &ms {
                        match (m.rem_euclid(4), sine) {
                            (1, true) | (0, false) => hi = Dy::int(1),
                            (3, true) | (2, false) => lo = Dy::int(-1),
                            _ => {}
                        }
                    }
                    assert!(contains(r, &lo, &hi), "p = {p}: {x:?}: {r:?}");
                    // Excess over the true range: at most 4 ulps per side, plus ρ² in the
                    // midpoint form (width < 2^-20), ρ = radius.
                    let (rl, rh) = bounds(r);
                    let ulp = Dy {
                        m: IBig::ONE,
                        e: 0 - p as isize,
                    };
                    let rho = b.sub(&a);
                    let allowance = ulp.mul(&Dy::int(4)).add(&rho.mul(&rho));
                    assert!(
                        lo.sub(&rl).le(&allowance) && rh.sub(&hi).le(&allowance),
                        "p = {p}: {x:?}: {r:?} too wide"
                    );
                }
                n += 1;
            }
        });
    }
    println!(
        "oracle (b): {n} MpInterval sin_cos intervals, each ⊇ the true range ({:.2} s)",
        t0.elapsed().as_secs_f64()
    );
}

/// How many `p`-bit steps `hi` lies above the tightest upper bound of `√b` (`hi² ≥ b` is
/// asserted), and `lo` below the tightest lower bound of `√a` (`lo² ≤ a` asserted), counted
/// exactly by squaring the stepped endpoints.
fn sqrt_steps(lo: &Dy, hi: &Dy, a: &Dy, b: &Dy, p: u32) -> (usize, usize) {
    assert!(lo.mul(lo).le(a), "lo² > a: lo = {lo:?}, a = {a:?}");
    assert!(b.le(&hi.mul(hi)), "hi² < b: hi = {hi:?}, b = {b:?}");
    let mut up_steps = 0;
    let mut h = hi.next_down_p(p);
    while !h.is_zero() && b.le(&h.mul(&h)) {
        up_steps += 1;
        h = h.next_down_p(p);
    }
    let mut down_steps = 0;
    let mut l = lo.next_up_p(p);
    while l.mul(&l).le(a) {
        down_steps += 1;
        l = l.next_up_p(p);
    }
    (down_steps, up_steps)
}

#[test]
fn sqrt_is_sound_and_tight_over_the_whole_range() {
    let t0 = Instant::now();
    let mut rng = Rng(0x5a27_0000_0000_0001);
    let mut n = 0;
    // MpInterval at 24 … 512 bits: thin and wide operands with exponents up to ±3000 (far outside
    // the doubles' range), and exact squares; within 2 p-bit steps of the tightest bounds.
    for p in [24, 53, 64, 113, 128, 256, 512] {
        with_precision(p, || {
            for i in 0..400 {
                let er = if i % 4 == 0 { 3000 } else { 40 };
                let mut a = random_dy(&mut rng, p, er);
                if a.m < IBig::ZERO {
                    a = a.neg();
                }
                let a = if i % 7 == 0 {
                    // an exact square of a p/2-bit number: √ is then a p-bit number
                    let r = random_dy(&mut rng, p / 2, 40);
                    r.mul(&r)
                } else {
                    a
                };
                let x = mp_of(&a);
                let r = x.sqrt();
                let (lo, hi) = bounds(&r);
                let (d, u) = sqrt_steps(&lo, &hi, &a, &a, p);
                assert!(d <= 2 && u <= 2, "p = {p}: √{a:?} = {r:?}: {d}, {u} steps");
                let mut c = random_dy(&mut rng, p, 40);
                if c.m < IBig::ZERO {
                    c = c.neg();
                }
                let w = x.hull(&mp_of(&c));
                let (wa, wb) = bounds(&w);
                let (lo, hi) = bounds(&w.sqrt());
                let (d, u) = sqrt_steps(&lo, &hi, &wa, &wb, p);
                assert!(d <= 2 && u <= 2, "p = {p}: √{w:?}: {d}, {u} steps");
                n += 2;
            }
            // No information where √ is not analytic on the whole operand.
            for x in [
                MpInterval::from_f64_interval(0.0, 0.0),
                MpInterval::from_f64_interval(-0.0, 4.0),
                MpInterval::from_f64_interval(-1.0, 4.0),
                MpInterval::from_f64_interval(-2.0, -1.0),
                MpInterval::entire(),
            ] {
                assert!(x.sqrt().is_entire(), "√{x:?} must be the entire line");
            }
        });
    }
    // Doubles (inari's √ behind `Scalar::sqrt`): the tightest bounds over the whole range,
    // subnormals to MAX, and no information at or below 0 or for NaN-free unbounded operands'
    // negative parts.
    let mut points = vec![
        f64::from_bits(1),
        f64::MIN_POSITIVE,
        f64::MIN_POSITIVE / 3.0,
        0.5,
        1.0,
        2.0,
        4.0,
        f64::MAX,
    ];
    for _ in 0..2_000 {
        let e = rng.below(2098) as i32 - 1074;
        points.push(rng.range(1.0, 2.0) * 2f64.powi(e));
    }
    for &x in points.iter().filter(|x| **x > 0.0 && x.is_finite()) {
        let r = Scalar::sqrt(&Interval::point(x));
        let (lo, hi) = (r.inf(), r.sup());
        let a = Dy::of_f64(x);
        let (l, h) = (Dy::of_f64(lo), Dy::of_f64(hi));
        assert!(l.mul(&l).le(&a) && a.le(&h.mul(&h)), "√{x:e} = {r:?}");
        let (l1, h1) = (Dy::of_f64(lo.next_up()), Dy::of_f64(hi.next_down()));
        assert!(
            a.lt(&l1.mul(&l1)) && h1.mul(&h1).lt(&a),
            "√{x:e} = {r:?} is not the tightest"
        );
        n += 1;
    }
    for (a, b) in [
        (0.0, 0.0),
        (-0.0, 1.0),
        (-1.0, 1.0),
        (-f64::MAX, -f64::MIN_POSITIVE),
    ] {
        let r = Scalar::sqrt(&Interval::new(a, b).expect("a valid interval"));
        assert_eq!(r, Interval::ENTIRE, "√[{a}, {b}]");
    }
    let r = Scalar::sqrt(&Interval::new(4.0, f64::INFINITY).expect("a valid interval"));
    assert!(
        r.inf() == 2.0 && r.sup() == f64::INFINITY,
        "√[4, ∞] = {r:?}"
    );
    println!(
        "oracle: {n} square roots (MpInterval at 24 … 512 bits and doubles), sound and within 2 steps of the tightest ({:.2} s)",
        t0.elapsed().as_secs_f64()
    );
}
