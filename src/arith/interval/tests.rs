//! Unit tests of the interval kernel: the EFT arithmetic, sin/cos and decimal input against exact
//! integer oracles.

use super::decimal::*;
use super::sin_cos::*;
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
            s.contains(x.sin()) || s.contains(x.sin().next_up()) || s.contains(x.sin().next_down()),
            "sin {x} {s}"
        );
        assert!(
            c.contains(x.cos()) || c.contains(x.cos().next_up()) || c.contains(x.cos().next_down()),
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
        "1__0", "_1", "1_", "1._5", "1.", ".5", "01", "1e", "1e+", "0x10", "1.5.2", "1,5", "--1",
        "1e_5", "1 2", "abc",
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
