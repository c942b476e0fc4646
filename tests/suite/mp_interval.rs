//! Tests of the multiprecision interval type: containment against exact rationals, tightness,
//! known high-precision digits of π, sin 1 and cos 1, conversions and edge cases.

use num_bigint::BigInt;
use num_traits::{One, Signed, Zero};
use proptest::prelude::*;
use std::cmp::Ordering;
use std::time::Instant;
use walker_prove::arith::mp_interval::{with_precision, MpFloat, MpInterval, MAX_PRECISION};
use walker_prove::arith::scalar::Scalar;

// ---------------------------------------------------------------------------------------------
// Exact rationals for reference
// ---------------------------------------------------------------------------------------------

/// An exact rational `n/d`, `d > 0`.
#[derive(Clone, Debug)]
struct Q {
    n: BigInt,
    d: BigInt,
}

impl Q {
    fn int(n: i64) -> Q {
        Q {
            n: BigInt::from(n),
            d: BigInt::one(),
        }
    }
    fn ratio(n: i64, d: i64) -> Q {
        assert!(d > 0);
        Q {
            n: BigInt::from(n),
            d: BigInt::from(d),
        }
    }
    fn of(f: &MpFloat) -> Q {
        let (m, e) = f.to_bigint_exp().expect("finite endpoint");
        if e >= 0 {
            Q {
                n: m << e as usize,
                d: BigInt::one(),
            }
        } else {
            Q {
                n: m,
                d: BigInt::one() << (-e) as usize,
            }
        }
    }
    fn of_f64(x: f64) -> Q {
        Q::of(&MpFloat::from_f64(x))
    }
    fn add(&self, o: &Q) -> Q {
        Q {
            n: &self.n * &o.d + &o.n * &self.d,
            d: &self.d * &o.d,
        }
    }
    fn sub(&self, o: &Q) -> Q {
        Q {
            n: &self.n * &o.d - &o.n * &self.d,
            d: &self.d * &o.d,
        }
    }
    fn mul(&self, o: &Q) -> Q {
        Q {
            n: &self.n * &o.n,
            d: &self.d * &o.d,
        }
    }
    fn div(&self, o: &Q) -> Q {
        assert!(!o.n.is_zero());
        let (n, d) = (&self.n * &o.d, &self.d * &o.n);
        if d.is_negative() {
            Q { n: -n, d: -d }
        } else {
            Q { n, d }
        }
    }
    fn cmp(&self, o: &Q) -> Ordering {
        (&self.n * &o.d).cmp(&(&o.n * &self.d))
    }
    fn abs(&self) -> Q {
        Q {
            n: self.n.abs(),
            d: self.d.clone(),
        }
    }
    /// `2^k`
    fn pow2(k: i64) -> Q {
        if k >= 0 {
            Q {
                n: BigInt::one() << k as usize,
                d: BigInt::one(),
            }
        } else {
            Q {
                n: BigInt::one(),
                d: BigInt::one() << (-k) as usize,
            }
        }
    }
    /// `⌊log₂|q|⌋ + 1` for `q ≠ 0`, i.e. `2^(t−1) ≤ |q| < 2^t`.
    fn top(&self) -> i64 {
        let mut t = self.n.bits() as i64 - self.d.bits() as i64;
        // adjust so that 2^(t-1) <= |q| < 2^t
        while self.abs().cmp(&Q::pow2(t)) != Ordering::Less {
            t += 1;
        }
        while self.abs().cmp(&Q::pow2(t - 1)) == Ordering::Less {
            t -= 1;
        }
        t
    }
}

fn contains_q(x: &MpInterval, q: &Q) -> bool {
    if x.is_entire() {
        return true;
    }
    Q::of(x.lo()).cmp(q) != Ordering::Greater && Q::of(x.hi()).cmp(q) != Ordering::Less
}

/// The result of a point operation must contain the exact value `q`, be thin exactly when `q`
/// is representable with `p` bits, and otherwise have endpoints one `p`-bit ulp apart.
fn check_tight(x: &MpInterval, q: &Q, p: u32) -> Result<(), TestCaseError> {
    prop_assert!(!x.is_entire());
    prop_assert!(contains_q(x, q), "{:?} does not contain {:?}", x, q);
    let (lo, hi) = (Q::of(x.lo()), Q::of(x.hi()));
    if lo.cmp(&hi) == Ordering::Equal {
        return Ok(());
    }
    prop_assert!(lo.cmp(q) == Ordering::Less && q.cmp(&hi) == Ordering::Less);
    // representable? q = m 2^e with m < 2^p  <=>  q·2^(p - t) is an integer, t = top(q)
    let t = q.top();
    let scaled = q.mul(&Q::pow2(p as i64 - t));
    prop_assert!(
        &scaled.n % &scaled.d != BigInt::zero(),
        "exact value representable but result not thin"
    );
    let w = hi.sub(&lo);
    prop_assert!(
        w.cmp(&Q::pow2(t - p as i64)) != Ordering::Greater,
        "not tight: width {:?} at precision {}",
        w,
        p
    );
    Ok(())
}

/// Thin interval holding exactly `m·2^e` (m has at most 512 bits).
fn exact(m: &BigInt, e: i64) -> MpInterval {
    let x = with_precision(MAX_PRECISION, || MpInterval::from_bigint_exp(m, e));
    assert!(x.is_thin());
    x
}

fn thin_f64(x: f64) -> MpInterval {
    MpInterval::from_f64_interval(x, x)
}

fn dec(s: &str) -> MpInterval {
    MpInterval::from_decimal(s).unwrap()
}

/// Interval guaranteed to contain a real known by its first decimal digits `digits`
/// (truncated after `ndec` decimals): `[digits, digits + 10^-ndec]`, at 512 bits.
fn truth(digits: &str, ndec: usize) -> MpInterval {
    with_precision(MAX_PRECISION, || {
        let lo = dec(digits);
        let hi = lo.clone() + dec(&format!("1e-{ndec}"));
        lo.hull(&hi)
    })
}

fn random_bigint(limbs: &[u64], neg: bool) -> BigInt {
    let mut m = BigInt::zero();
    for &l in limbs.iter().rev() {
        m = (m << 64usize) + BigInt::from(l);
    }
    if neg {
        -m
    } else {
        m
    }
}

// ---------------------------------------------------------------------------------------------
// Basic containment
// ---------------------------------------------------------------------------------------------

#[test]
fn one_third_times_three_contains_one() {
    for p in [2, 10, 53, 64, 100, 128, 200, 256, 512] {
        with_precision(p, || {
            let three = MpInterval::from_exact(3.0);
            let third = MpInterval::one() / three.clone();
            assert!(!third.is_thin());
            assert!(contains_q(&third, &Q::ratio(1, 3)), "p={p}");
            let one = third * three;
            assert!(contains_q(&one, &Q::int(1)), "p={p}");
            assert!(one.contains_f64(1.0));
        });
    }
}

#[test]
fn decimal_tenth_times_ten_contains_one() {
    with_precision(128, || {
        let tenth = dec("0.1");
        assert!(contains_q(&tenth, &Q::ratio(1, 10)));
        assert!(tenth.width_f64() <= 2f64.powi(-131));
        assert!(!tenth.contains_f64(0.1)); // 0.1f64 > 1/10
        let one = tenth * MpInterval::from_exact(10.0);
        assert!(one.contains_f64(1.0));
        assert!(one.width_f64() < 1e-37);
    });
}

#[test]
fn decimal_parsing() {
    with_precision(128, || {
        assert!(dec("-2.5").is_thin());
        assert!(dec("-2.5").contains_f64(-2.5));
        assert!(!dec("1_000.5e-3").is_thin());
        assert!(contains_q(&dec("1_000.5e-3"), &Q::ratio(10005, 10000)));
        assert!(dec("+1_000_000").is_thin());
        assert!(dec("1e3").contains_f64(1000.0) && dec("1e3").is_thin());
        assert!(dec("1E+3").is_thin() && dec("1E+3").contains_f64(1000.0));
        assert!(dec("0.0").is_zero() && dec("-0.0").is_zero() && dec("0e10").is_zero());
        assert!(dec("0.125").is_thin() && dec("0.125").contains_f64(0.125));
        assert!(contains_q(&dec("-3.75e-2"), &Q::ratio(-375, 10000)));
        let big = dec("1e400");
        assert!(big.is_certainly_positive() && !big.is_entire());
        assert_eq!(big.to_f64_outward(), (f64::MAX, f64::INFINITY));
        assert_eq!(
            dec("-1e400").to_f64_outward(),
            (f64::NEG_INFINITY, -f64::MAX)
        );
        // many digits
        let long = dec("0.33333333333333333333333333333333333333333333333333333333333");
        assert!(
            long.hi()
                .to_f64(walker_prove::arith::mp_interval::Round::Up)
                >= 0.333333333
        );
        for bad in [
            "",
            "+",
            "-",
            "1__0",
            "_1",
            "1_",
            "1.",
            ".5",
            "1e",
            "1e_5",
            "abc",
            "inf",
            "nan",
            "1.2.3",
            "0x10",
            "1e5.0",
            "--1",
            "1 0",
            "1e1000000",
        ] {
            assert!(MpInterval::from_decimal(bad).is_err(), "accepted {bad:?}");
        }
    });
}

#[test]
fn decimal_exact_rationals() {
    let cases: &[(&str, i64, i64)] = &[
        ("0.1", 1, 10),
        ("-0.7", -7, 10),
        ("2.718281828", 2718281828, 1000000000),
        ("1e-5", 1, 100000),
        ("123.456e2", 123456, 10),
        ("9.81", 981, 100),
    ];
    for p in [2, 24, 53, 64, 113, 128, 256, 512] {
        with_precision(p, || {
            for &(s, n, d) in cases {
                let x = dec(s);
                check_tight(&x, &Q::ratio(n, d), p).unwrap();
            }
        });
    }
}

#[test]
fn f64_conversions_outward() {
    with_precision(128, || {
        let t = dec("0.1");
        let (lo, hi) = t.to_f64_outward();
        assert_eq!(hi, 0.1);
        assert_eq!(lo, f64::from_bits(0.1f64.to_bits() - 1));
        // subnormals
        for s in [
            "1e-320",
            "-1e-320",
            "4e-324",
            "2.2250738585072011e-308",
            "1e-330",
        ] {
            let x = dec(s);
            let (lo, hi) = x.to_f64_outward();
            let near: f64 = s.parse().unwrap();
            assert!(lo <= hi);
            assert!(lo == near || hi == near, "{s}: {lo:e} {hi:e} {near:e}");
            let ql = Q::of_f64(lo);
            let qh = Q::of_f64(hi);
            assert!(ql.cmp(&Q::of(x.lo())) != Ordering::Greater);
            assert!(qh.cmp(&Q::of(x.hi())) != Ordering::Less);
        }
        assert_eq!(dec("1e-330").to_f64_outward(), (0.0, f64::from_bits(1)));
        // exact doubles come back exactly
        for v in [
            1.0,
            -3.5,
            1e300,
            -1e-300,
            5e-324,
            f64::MAX,
            f64::MIN_POSITIVE,
        ] {
            assert_eq!(thin_f64(v).to_f64_outward(), (v, v));
        }
        let x = MpInterval::from_f64_interval(-1.0, 2.0);
        assert_eq!(x.inf_f64(), -1.0);
        assert_eq!(x.sup_f64(), 2.0);
        assert!(MpInterval::from_f64_interval(f64::NAN, 1.0).is_entire());
        assert!(MpInterval::from_f64_interval(2.0, 1.0).is_entire());
        assert!(MpInterval::from_f64_interval(f64::NEG_INFINITY, 1.0).is_entire());
    });
}

#[test]
fn low_precision_from_exact_rounds_outward() {
    with_precision(2, || {
        let x = MpInterval::from_exact(5.0); // 101b needs 3 bits
        assert!(x.contains_f64(5.0));
        assert_eq!(x.to_f64_outward(), (4.0, 6.0));
    });
}

#[test]
fn set_operations_and_predicates() {
    with_precision(128, || {
        let a = MpInterval::from_f64_interval(1.0, 3.0);
        let b = MpInterval::from_f64_interval(2.0, 5.0);
        let c = MpInterval::from_f64_interval(4.0, 6.0);
        assert_eq!(a.hull(&b), MpInterval::from_f64_interval(1.0, 5.0));
        assert_eq!(
            a.intersect(&b),
            Some(MpInterval::from_f64_interval(2.0, 3.0))
        );
        assert_eq!(a.intersect(&c), None);
        assert!(MpInterval::from_f64_interval(2.0, 3.0).subset(&a));
        assert!(!b.subset(&a));
        assert!(MpInterval::from_f64_interval(1.5, 2.5).interior(&a));
        assert!(!a.interior(&a));
        assert!(a.subset(&a));
        assert!(a.is_certainly_positive() && !a.is_certainly_negative());
        assert!((-a.clone()).is_certainly_negative());
        let m = MpInterval::from_f64_interval(-1.0, 1.0);
        assert!(!m.is_certainly_positive() && !m.is_certainly_negative());
        assert!(a.contains_f64(1.0) && a.contains_f64(3.0) && !a.contains_f64(3.0000000000000004));
        assert!(!a.contains_f64(f64::NAN));
        assert_eq!(a.mid_f64(), 2.0);
        assert!(a.mid().is_thin() && a.mid().subset(&a));
        assert_eq!(a.rad_f64(), 1.0);
        let inf = a.inflate(0.5);
        assert_eq!(inf.to_f64_outward(), (0.5, 3.5));
        assert!(a.interior(&a.inflate(1e-30)));
        assert!(MpInterval::entire().contains_f64(1e308));
        assert!(a.subset(&MpInterval::entire()));
        assert_eq!(MpInterval::entire().rad_f64(), f64::INFINITY);
        assert!(m.abs() == MpInterval::from_f64_interval(0.0, 1.0));
        assert_eq!(m.mag(), 1.0);
    });
}

#[test]
fn division_by_zero_containing_and_entire_propagation() {
    with_precision(128, || {
        let a = MpInterval::from_f64_interval(1.0, 2.0);
        assert!((a.clone() / MpInterval::from_f64_interval(-1.0, 1.0)).is_entire());
        assert!((a.clone() / MpInterval::zero()).is_entire());
        assert!((a.clone() / MpInterval::from_f64_interval(0.0, 1.0)).is_entire());
        let e = MpInterval::entire();
        assert!((e.clone() + a.clone()).is_entire());
        assert!((a.clone() - e.clone()).is_entire());
        assert!((e.clone() * a.clone()).is_entire());
        assert!((a.clone() / e.clone()).is_entire());
        assert!((-e.clone()).is_entire());
        assert!(e.sqr().is_entire());
        let (s, c) = e.sin_cos();
        assert_eq!(s, MpInterval::unit());
        assert_eq!(c, MpInterval::unit());
        assert!(e.mid().is_zero());
        // division by negative intervals
        let q = a.clone() / MpInterval::from_f64_interval(-4.0, -2.0);
        assert_eq!(q.to_f64_outward(), (-1.0, -0.25));
        let q = MpInterval::from_f64_interval(-3.0, 2.0) / MpInterval::from_f64_interval(2.0, 4.0);
        assert_eq!(q.to_f64_outward(), (-1.5, 1.0));
    });
}

#[test]
fn exponent_overflow_gives_entire_without_panic() {
    with_precision(128, || {
        let mut x = MpInterval::from_exact(2.0);
        let mut y = MpInterval::from_exact(0.5);
        for _ in 0..70 {
            x = x.sqr();
            y = y.clone() * y;
        }
        assert!(x.is_entire());
        assert!(y.is_entire()); // underflow beyond 2^-(2^60) is also reported as entire
        let (s, c) = x.sin_cos();
        assert_eq!((s, c), (MpInterval::unit(), MpInterval::unit()));
    });
}

#[test]
fn sqr_is_tight_and_nonnegative() {
    with_precision(128, || {
        let x = MpInterval::from_f64_interval(-2.0, 3.0);
        assert_eq!(x.sqr(), MpInterval::from_f64_interval(0.0, 9.0));
        assert_eq!((x.clone() * x).to_f64_outward(), (-6.0, 9.0));
        let y = MpInterval::from_f64_interval(-3.0, -2.0);
        assert_eq!(y.sqr(), MpInterval::from_f64_interval(4.0, 9.0));
    });
}

#[test]
fn far_apart_exponents_sticky_path() {
    for p in [2, 53, 128, 300, 512] {
        with_precision(p, || {
            let one = MpInterval::one();
            let tiny = exact(&BigInt::from(3), -5000);
            let q1 = Q::int(1);
            let qt = Q::of(tiny.lo());
            check_tight(&(one.clone() + tiny.clone()), &q1.add(&qt), p).unwrap();
            check_tight(&(one.clone() - tiny.clone()), &q1.sub(&qt), p).unwrap();
            check_tight(&(tiny.clone() - one.clone()), &qt.sub(&q1), p).unwrap();
            check_tight(&(-one.clone() - tiny.clone()), &Q::int(-1).sub(&qt), p).unwrap();
        });
    }
}

// ---------------------------------------------------------------------------------------------
// Random tests against exact rationals
// ---------------------------------------------------------------------------------------------

fn arb_mp() -> impl Strategy<Value = (BigInt, i64)> {
    (
        prop::collection::vec(any::<u64>(), 1..=8),
        any::<bool>(),
        -2000i64..2000,
        0u32..64,
    )
        .prop_map(|(limbs, neg, e, sh)| {
            // vary the bit length
            let m = random_bigint(&limbs, neg) >> sh as usize;
            (m, e)
        })
}

/// Significands made of extreme limbs (all ones, top bit only, ...), which stress carries,
/// borrows and the quotient estimate of long division.
fn arb_mp_adversarial() -> impl Strategy<Value = (BigInt, i64)> {
    let limb = prop_oneof![
        Just(0u64),
        Just(1u64),
        Just(u64::MAX),
        Just(1u64 << 63),
        Just((1u64 << 63) - 1),
        Just(u64::MAX - 1),
        any::<u64>(),
    ];
    (
        prop::collection::vec(limb, 1..=8),
        any::<bool>(),
        -200i64..200,
        0u32..3,
    )
        .prop_map(|(mut limbs, neg, e, sh)| {
            if let Some(top) = limbs.last_mut() {
                *top |= 1 << 63;
            }
            (random_bigint(&limbs, neg) >> sh as usize, e)
        })
}

fn finite_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<f64>().prop_filter("finite", |x| x.is_finite()),
        -1e3f64..1e3,
        Just(0.0),
        Just(1.0),
        Just(-1.0),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    #[test]
    fn f64_point_ops_are_tight_enclosures(x in finite_f64(), y in finite_f64(), p in 2u32..=512) {
        with_precision(p, || -> Result<(), TestCaseError> {
            let (ix, iy) = with_precision(MAX_PRECISION, || (thin_f64(x), thin_f64(y)));
            let (qx, qy) = (Q::of_f64(x), Q::of_f64(y));
            check_tight(&(ix.clone() + iy.clone()), &qx.add(&qy), p)?;
            check_tight(&(ix.clone() - iy.clone()), &qx.sub(&qy), p)?;
            check_tight(&(ix.clone() * iy.clone()), &qx.mul(&qy), p)?;
            check_tight(&ix.sqr(), &qx.mul(&qx), p)?;
            if y != 0.0 {
                check_tight(&(ix.clone() / iy.clone()), &qx.div(&qy), p)?;
            }
            Ok(())
        })?;
    }

    #[test]
    fn multiprecision_point_ops_are_tight_enclosures(a in arb_mp(), b in arb_mp(), p in 2u32..=512) {
        let (x, y) = (exact(&a.0, a.1), exact(&b.0, b.1));
        let (qx, qy) = (Q::of(x.lo()), Q::of(y.lo()));
        with_precision(p, || -> Result<(), TestCaseError> {
            check_tight(&(x.clone() + y.clone()), &qx.add(&qy), p)?;
            check_tight(&(x.clone() - y.clone()), &qx.sub(&qy), p)?;
            check_tight(&(x.clone() * y.clone()), &qx.mul(&qy), p)?;
            check_tight(&x.sqr(), &qx.mul(&qx), p)?;
            if !qy.n.is_zero() {
                check_tight(&(x.clone() / y.clone()), &qx.div(&qy), p)?;
            }
            check_tight(&x.to_precision(p), &qx, p)?;
            Ok(())
        })?;
    }

    #[test]
    fn adversarial_limbs_division_and_products(a in arb_mp_adversarial(), b in arb_mp_adversarial(), p in prop_oneof![2u32..=512, Just(64u32), Just(128), Just(256), Just(512)]) {
        let (x, y) = (exact(&a.0, a.1), exact(&b.0, b.1));
        let (qx, qy) = (Q::of(x.lo()), Q::of(y.lo()));
        with_precision(p, || -> Result<(), TestCaseError> {
            check_tight(&(x.clone() / y.clone()), &qx.div(&qy), p)?;
            check_tight(&(y.clone() / x.clone()), &qy.div(&qx), p)?;
            check_tight(&(x.clone() * y.clone()), &qx.mul(&qy), p)?;
            check_tight(&(x.clone() + y.clone()), &qx.add(&qy), p)?;
            check_tight(&(x.clone() - y.clone()), &qx.sub(&qy), p)?;
            Ok(())
        })?;
    }

    #[test]
    fn close_exponents_cancellation(a in arb_mp(), d in -140i64..140, p in 2u32..=512) {
        // operands of similar magnitude: exercises cancellation in addition
        let x = exact(&a.0, a.1);
        let y = exact(&(a.0.clone() + BigInt::from(d)), a.1);
        let (qx, qy) = (Q::of(x.lo()), Q::of(y.lo()));
        with_precision(p, || -> Result<(), TestCaseError> {
            check_tight(&(x.clone() - y.clone()), &qx.sub(&qy), p)?;
            check_tight(&(x.clone() + (-y.clone())), &qx.sub(&qy), p)?;
            Ok(())
        })?;
    }

    #[test]
    fn interval_ops_contain_pointwise_results(
        a in -1e3f64..1e3, b in -1e3f64..1e3, c in -1e3f64..1e3, d in -1e3f64..1e3,
        s in 0.0f64..=1.0, t in 0.0f64..=1.0, p in 2u32..=256,
    ) {
        let (x0, x1) = (a.min(b), a.max(b));
        let (y0, y1) = (c.min(d), c.max(d));
        let xs = x0 + s * (x1 - x0);
        let ys = y0 + t * (y1 - y0);
        prop_assume!(xs >= x0 && xs <= x1 && ys >= y0 && ys <= y1);
        with_precision(p, || -> Result<(), TestCaseError> {
            let x = MpInterval::from_f64_interval(x0, x1);
            let y = MpInterval::from_f64_interval(y0, y1);
            for (u, v) in [(x0, y0), (x0, y1), (x1, y0), (x1, y1), (xs, ys)] {
                let (qu, qv) = (Q::of_f64(u), Q::of_f64(v));
                prop_assert!(contains_q(&(x.clone() + y.clone()), &qu.add(&qv)));
                prop_assert!(contains_q(&(x.clone() - y.clone()), &qu.sub(&qv)));
                prop_assert!(contains_q(&(x.clone() * y.clone()), &qu.mul(&qv)));
                prop_assert!(contains_q(&x.sqr(), &qu.mul(&qu)));
                if !qv.n.is_zero() {
                    prop_assert!(contains_q(&(x.clone() / y.clone()), &qu.div(&qv)));
                }
            }
            // the product and square are tight: they contain no point beyond the endpoint products
            let prod = x.clone() * y.clone();
            let cands = [x0 * y0, x0 * y1, x1 * y0, x1 * y1];
            let (mn, mx) = cands.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| (l.min(v), h.max(v)));
            if p >= 106 {
                // products of doubles are exact at 106 bits
                prop_assert_eq!(prod.to_f64_outward().0 <= mn, true);
                prop_assert!(prod.inf_f64() >= mn - mn.abs() * 1e-15 && prod.sup_f64() <= mx + mx.abs() * 1e-15);
            }
            Ok(())
        })?;
    }

    #[test]
    fn sin_cos_thin_matches_f64(x in -20.0f64..20.0) {
        with_precision(128, || -> Result<(), TestCaseError> {
            let (s, c) = thin_f64(x).sin_cos();
            prop_assert!(s.width_f64() < 1e-37 && c.width_f64() < 1e-37);
            let (fs, fc) = x.sin_cos();
            prop_assert!((s.mid_f64() - fs).abs() <= 2.5e-16, "sin {} {:?} {}", x, s, fs);
            prop_assert!((c.mid_f64() - fc).abs() <= 2.5e-16, "cos {} {:?} {}", x, c, fc);
            // identity sin² + cos² = 1
            let one = s.sqr() + c.sqr();
            prop_assert!(one.contains_f64(1.0));
            // consistent with a 512-bit evaluation
            let (s5, c5) = with_precision(512, || thin_f64(x).sin_cos());
            prop_assert!(s5.subset(&s) && c5.subset(&c));
            Ok(())
        })?;
    }

    #[test]
    fn sin_cos_large_and_near_quadrant_boundaries(
        x in prop_oneof![-1e15f64..1e15, (-1_000_000i64..1_000_000).prop_map(|k| k as f64 * std::f64::consts::FRAC_PI_2)],
        p in prop_oneof![Just(64u32), Just(128), Just(200)],
    ) {
        with_precision(p, || -> Result<(), TestCaseError> {
            let (s, c) = thin_f64(x).sin_cos();
            let tol = 2f64.powi(-(p as i32) + 2);
            prop_assert!(s.width_f64() <= tol && c.width_f64() <= tol, "{:?} {:?}", s, c);
            let (s5, c5) = with_precision(512, || thin_f64(x).sin_cos());
            prop_assert!(s5.subset(&s) && c5.subset(&c), "x={} {:?} {:?}", x, s, s5);
            Ok(())
        })?;
    }

    #[test]
    fn sin_cos_wide_contains_samples(a in -30.0f64..30.0, w in 0.0f64..8.0, f in 0.0f64..=1.0, p in 60u32..=200) {
        let b = a + w;
        let xs = a + f * (b - a);
        prop_assume!(xs >= a && xs <= b);
        with_precision(p, || -> Result<(), TestCaseError> {
            let x = MpInterval::from_f64_interval(a, b);
            let (s, c) = x.sin_cos();
            for v in [a, b, xs] {
                let (ps, pc) = thin_f64(v).sin_cos();
                prop_assert!(ps.subset(&s), "sin {:?} not in {:?} (x = {:?})", ps, s, x);
                prop_assert!(pc.subset(&c), "cos {:?} not in {:?} (x = {:?})", pc, c, x);
            }
            prop_assert!(s.subset(&MpInterval::unit()) && c.subset(&MpInterval::unit()));
            Ok(())
        })?;
    }

    #[test]
    fn sin_cos_narrow_intervals(a in -10.0f64..10.0, k in 1u32..200, f in 0.0f64..=1.0) {
        with_precision(128, || -> Result<(), TestCaseError> {
            let lo = MpInterval::from_f64_interval(a, a);
            let width = MpInterval::from_bigint_exp(&BigInt::from(1), -(k as i64));
            let x = lo.hull(&(lo.clone() + width.clone()));
            let pt = lo.clone() + width * MpInterval::from_f64_interval(f, f);
            let (s, c) = x.sin_cos();
            for v in [x.lo(), x.hi(), pt.lo()] {
                let (ps, pc) = MpInterval::from_bigint_exp(&v.to_bigint_exp().unwrap().0, v.to_bigint_exp().unwrap().1).sin_cos();
                prop_assert!(ps.subset(&s) && pc.subset(&c));
            }
            // near-optimal width: |cos| and |sin| bound the derivative
            let wd = 2f64.powi(-(k as i32));
            prop_assert!(s.width_f64() <= wd * (a.cos().abs() + 1e-6) + 1e-36 + wd * wd);
            prop_assert!(c.width_f64() <= wd * (a.sin().abs() + 1e-6) + 1e-36 + wd * wd);
            Ok(())
        })?;
    }
}

// ---------------------------------------------------------------------------------------------
// sin, cos and π against known digits
// ---------------------------------------------------------------------------------------------

const PI_100: &str = "3.1415926535897932384626433832795028841971693993751058209749445923078164062862089986280348253421170679";
const SIN1_50: &str = "0.84147098480789650665250232163029899962256306079837";
const COS1_50: &str = "0.54030230586813971740093660744297660373231042061792";

#[test]
fn pi_contains_known_digits() {
    for p in [64, 128, 256, 330] {
        with_precision(p, || {
            let pi = MpInterval::pi();
            let t = truth(PI_100, 100);
            assert!(t.subset(&pi), "p={p}: {pi:?}");
            assert!(pi.width_f64() <= 4.0 * 2f64.powi(-(p as i32) + 2), "p={p}");
            assert!(pi.contains_f64(std::f64::consts::PI) || p > 53);
        });
    }
    with_precision(128, || {
        let pi = MpInterval::pi();
        assert!(pi.width_f64() < 1e-37);
        let (lo, hi) = pi.to_f64_outward();
        assert!(lo <= std::f64::consts::PI && std::f64::consts::PI <= hi);
    });
}

#[test]
fn sin_cos_one_known_digits_128() {
    with_precision(128, || {
        let (s, c) = MpInterval::one().sin_cos();
        assert!(truth(SIN1_50, 50).subset(&s), "{s:?}");
        assert!(truth(COS1_50, 50).subset(&c), "{c:?}");
        assert!(s.width_f64() < 1e-35, "{}", s.width_f64());
        assert!(c.width_f64() < 1e-35, "{}", c.width_f64());
        println!(
            "sin(1) at 128 bits: {s:.45}, width {:e}; cos(1): {c:.45}, width {:e}",
            s.width_f64(),
            c.width_f64()
        );
    });
}

#[test]
fn sin_cos_special_points() {
    with_precision(128, || {
        let (s, c) = MpInterval::zero().sin_cos();
        assert!(s.is_zero() && c == MpInterval::one());
        // sin(π) encloses 0 with a tiny width, cos(π) ∋ −1
        let (s, c) = MpInterval::pi().sin_cos();
        assert!(s.contains_f64(0.0) && s.width_f64() < 1e-36);
        assert!(c.contains_f64(-1.0));
        // interval containing π/2: max of sin is exactly 1
        let x = MpInterval::from_f64_interval(1.0, 2.0);
        let (s, c) = x.sin_cos();
        assert_eq!(s.sup_f64(), 1.0);
        assert!(s.inf_f64() <= 1f64.sin() && s.inf_f64() > 0.84);
        assert!(c.inf_f64() <= 2f64.cos() && c.sup_f64() >= 1f64.cos());
        let x = MpInterval::from_f64_interval(3.0, 3.5);
        let (_, c) = x.sin_cos();
        assert_eq!(c.inf_f64(), -1.0);
        let (s, c) = MpInterval::from_f64_interval(-100.0, 100.0).sin_cos();
        assert_eq!((s, c), (MpInterval::unit(), MpInterval::unit()));
        // odd/even symmetry on thin points
        for x in [0.3, 1.7, 5.5, 123.456, 1e6, 1e15] {
            let (s1, c1) = thin_f64(x).sin_cos();
            let (s2, c2) = thin_f64(-x).sin_cos();
            assert!((-s2).intersect(&s1).is_some() && c1.intersect(&c2).is_some());
            assert!(s1.width_f64() < 1e-36, "x={x}");
            let (fs, fc) = x.sin_cos();
            assert!((s1.mid_f64() - fs).abs() < 1e-15 && (c1.mid_f64() - fc).abs() < 1e-15);
        }
        // tiny and huge arguments
        let (s, c) = MpInterval::from_bigint_exp(&BigInt::from(1), -300).sin_cos();
        assert!(
            contains_q(&s, &Q::pow2(-300))
                || s.hi().to_f64(walker_prove::arith::mp_interval::Round::Up) > 0.0
        );
        assert!(c.contains_f64(1.0));
        let (s, _) = MpInterval::from_bigint_exp(&BigInt::from(1), 70).sin_cos();
        assert_eq!(s, MpInterval::unit());
    });
}

#[test]
fn widths_shrink_with_precision() {
    let mut last = [f64::INFINITY; 4];
    for p in [64, 96, 128, 192, 256, 384, 512] {
        with_precision(p, || {
            let (s, c) = MpInterval::one().sin_cos();
            let third = MpInterval::one() / MpInterval::from_exact(3.0);
            let pi = MpInterval::pi();
            let w = [
                s.width_f64(),
                c.width_f64(),
                third.width_f64(),
                pi.width_f64(),
            ];
            for i in 0..4 {
                assert!(w[i] < last[i], "p={p}, i={i}: {} !< {}", w[i], last[i]);
                assert!(w[i] <= 2f64.powi(-(p as i32) + 3), "p={p}, i={i}: {}", w[i]);
            }
            last = w;
        });
    }
}

#[test]
fn long_computation_keeps_narrow_enclosure() {
    // x_{n+1} = x_n + h·cos(x_n) (a toy integrator): 2000 steps at 128 bits stay very narrow
    // (the naive interval evaluation widens by about (1 + h|sin x|) per step)
    with_precision(128, || {
        let h = dec("0.001");
        let mut x = dec("0.3");
        for _ in 0..2000 {
            let (s, c) = x.sin_cos();
            x = x.clone() + h.clone() * c - h.clone() * h.clone() * s.scale_half();
        }
        assert!(x.width_f64() < 1e-30, "{}", x.width_f64());
    });
}

trait Half {
    fn scale_half(self) -> Self;
}
impl Half for MpInterval {
    fn scale_half(self) -> Self {
        self / MpInterval::from_exact(2.0)
    }
}

#[test]
fn display_is_outward() {
    with_precision(128, || {
        let t = dec("0.1");
        let s = format!("{t:.5}");
        assert_eq!(s, "[9.9999e-2, 1.0001e-1]");
        assert_eq!(
            format!("{:.1}", MpInterval::from_exact(-2.0)),
            "[-2e0, -2e0]"
        );
        assert_eq!(
            format!("{:.3}", MpInterval::from_exact(-2.0)),
            "[-2.00e0, -2.00e0]"
        );
        assert_eq!(format!("{:.3}", dec("9.9999")), "[9.99e0, 1.00e1]");
        assert_eq!(format!("{:.3}", dec("-9.9999")), "[-1.00e1, -9.99e0]");
        let _ = format!("{t:?}");
    });
}

// ---------------------------------------------------------------------------------------------
// Timing (informational, no assertion)
// ---------------------------------------------------------------------------------------------

#[test]
fn timing_report() {
    for p in [128u32, 256] {
        with_precision(p, || {
            let a = dec("1.000000000000000000000000000001").inflate(1e-30);
            let b = dec("0.999999999999999999999999999999").inflate(1e-30);
            let n = 200_000;
            let t = Instant::now();
            let mut x = a.clone();
            for _ in 0..n {
                x = &x * &b;
                x = &x * &a;
            }
            let mul = t.elapsed().as_nanos() as f64 / (2 * n) as f64;
            let t = Instant::now();
            let mut y = a.clone();
            for _ in 0..n {
                y = &y + &b;
                y = &y - &a;
            }
            let add = t.elapsed().as_nanos() as f64 / (2 * n) as f64;
            let t = Instant::now();
            let mut z = b.clone();
            for _ in 0..n / 10 {
                z = &a / &z;
            }
            let div = t.elapsed().as_nanos() as f64 / (n / 10) as f64;
            let m = 2000;
            let t = Instant::now();
            let mut acc = MpInterval::zero();
            for i in 0..m {
                let (s, c) = MpInterval::from_exact(0.001 * i as f64 + 0.3).sin_cos();
                acc = acc + s + c;
            }
            let sc_thin = t.elapsed().as_nanos() as f64 / m as f64;
            let t = Instant::now();
            for i in 0..m {
                let (s, c) =
                    (MpInterval::from_exact(0.001 * i as f64 + 0.3).inflate(1e-25)).sin_cos();
                acc = acc + s + c;
            }
            let sc_narrow = t.elapsed().as_nanos() as f64 / m as f64;
            println!(
                "[{p} bits] mul {mul:.0} ns, add/sub {add:.0} ns, div {div:.0} ns, sin_cos thin {sc_thin:.0} ns, sin_cos narrow {sc_narrow:.0} ns (x={:.3}, y={:.3}, z={:.3}, acc={:.3})",
                x.mid_f64(), y.mid_f64(), z.mid_f64(), acc.mid_f64()
            );
        });
    }
}

#[test]
fn precision_setting_is_scoped_and_clamped() {
    use walker_prove::arith::mp_interval::{precision, DEFAULT_PRECISION, MIN_PRECISION};
    assert_eq!(precision(), DEFAULT_PRECISION);
    with_precision(200, || {
        assert_eq!(precision(), 200);
        with_precision(10_000, || assert_eq!(precision(), MAX_PRECISION));
        with_precision(0, || assert_eq!(precision(), MIN_PRECISION));
        assert_eq!(precision(), 200);
    });
    let r = std::panic::catch_unwind(|| with_precision(300, || panic!("boom")));
    assert!(r.is_err());
    assert_eq!(precision(), DEFAULT_PRECISION);
    // values made at one precision stay valid enclosures at another
    let third = with_precision(64, || MpInterval::one() / MpInterval::from_exact(3.0));
    let x = with_precision(256, || third.clone() * MpInterval::from_exact(3.0));
    assert!(x.contains_f64(1.0));
    assert!(MpInterval::from_bigint_exp(&BigInt::from(1), i64::MAX).is_entire());
    assert!(MpInterval::from_bigint_exp(&BigInt::from(0), i64::MAX).is_zero());
}
