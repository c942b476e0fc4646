//! Property tests of `Interval` (inclusion, tightness of `sin_cos`, decimal input) and `Dual`.

use num_bigint::BigInt;
use num_traits::{One, Zero};
use proptest::prelude::*;
use std::f64::consts::FRAC_PI_2;
use walker_prove::arith::dual::Dual;
use walker_prove::arith::interval::{decimal_to_f64, Interval};
use walker_prove::arith::scalar::Scalar;

fn ulp(x: f64) -> f64 {
    let a = x.abs();
    a.next_up() - a
}

/// An interval `[c, c + w]` with `|c| < 10³` and a width from zero (a point) up to 10.
fn interval() -> impl Strategy<Value = Interval> {
    (
        -1e3f64..1e3,
        prop_oneof![Just(0.0), 0.0f64..1e-10, 0.0f64..1e-3, 0.0f64..10.0],
    )
        .prop_map(|(c, w)| Interval::new(c, c + w).unwrap())
}

/// The point `inf + t·wid`, clamped into the interval.
fn at(x: Interval, t: f64) -> f64 {
    (x.inf() + t * (x.sup() - x.inf())).clamp(x.inf(), x.sup())
}

fn check_binop(
    x: Interval,
    y: Interval,
    px: f64,
    py: f64,
    op: fn(Interval, Interval) -> Interval,
    fop: fn(f64, f64) -> f64,
) -> Result<(), TestCaseError> {
    let exact = op(Interval::point(px), Interval::point(py));
    prop_assert!(exact.subset(op(x, y)), "{exact} ⊄ {}", op(x, y));
    prop_assert!(exact.contains(fop(px, py)));
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn arithmetic_is_inclusion_isotone(x in interval(), y in interval(), s in 0.0f64..=1.0, t in 0.0f64..=1.0) {
        let (px, py) = (at(x, s), at(y, t));
        check_binop(x, y, px, py, |a, b| a + b, |a, b| a + b)?;
        check_binop(x, y, px, py, |a, b| a - b, |a, b| a - b)?;
        check_binop(x, y, px, py, |a, b| a * b, |a, b| a * b)?;
        if y.contains(0.0) {
            prop_assert_eq!(x / y, Interval::entire());
        } else {
            check_binop(x, y, px, py, |a, b| a / b, |a, b| a / b)?;
        }
        let n = -Interval::point(px);
        prop_assert!(n.subset(-x) && n.contains(-px));
        let sq = Interval::point(px).sqr();
        prop_assert!(sq.subset(x.sqr()) && sq.contains(px * px));
        prop_assert!(x.sqr().subset(x * x) && x.sqr().inf() >= 0.0);
        prop_assert!(Interval::point(px).abs().subset(x.abs()));
        if px >= 0.0 {
            prop_assert!(Interval::point(px).sqrt().subset(x.sqrt()));
        }
        let mut acc = x;
        acc += y;
        acc -= y;
        acc *= y;
        prop_assert!(((Interval::point(px) + Interval::point(py) - Interval::point(py))
            * Interval::point(py)).subset(acc));
    }

    #[test]
    fn set_helpers(x in interval(), y in interval(), t in 0.0f64..=1.0, a in 0.0f64..1.0, r in 0.0f64..1e-3) {
        let p = at(x, t);
        prop_assert!(x.contains(p) && x.subset(x.hull(y)) && y.subset(x.hull(y)));
        if let Some(i) = x.intersect(y) {
            prop_assert!(i.subset(x) && i.subset(y));
        }
        let w = x.inflate(a, r);
        prop_assert!(x.subset(w));
        prop_assert!(w.inf() <= x.inf() - a && w.sup() >= x.sup() + a);
        if a > 0.0 {
            prop_assert!(x.interior(w));
        }
        prop_assert!(x.mig() <= x.mag() && x.rad() * 2.0 >= x.wid() * (1.0 - 1e-15));
        prop_assert!(x.mid() >= x.inf() && x.mid() <= x.sup());
        if let Some((l, h)) = x.split_mid() {
            prop_assert_eq!(l.hull(h), x);
            prop_assert!(l.subset(x) && h.subset(x));
        }
        prop_assert_eq!(x.is_certainly_positive(), x.inf() > 0.0);
        prop_assert_eq!(x.is_certainly_negative(), x.sup() < 0.0);
    }

    #[test]
    fn sin_cos_thin_is_tight(x in prop_oneof![-10.0f64..10.0, -1e4f64..1e4, -1e-5f64..1e-5, -3e6f64..3e6]) {
        let (s, c) = Interval::point(x).sin_cos();
        let limit = if x.abs() <= 10.0 { 4e-16 } else { 2.3e-16 };
        prop_assert!(s.wid() <= limit && c.wid() <= limit, "{x}: {s} {c}");
        // Exactly one ulp apart (sin x and cos x are irrational for doubles x ≠ 0).
        prop_assert!(s.wid() <= ulp(s.mag()) && c.wid() <= ulp(c.mag()), "{x}: {s} {c}");
        // libm's sin/cos are within one ulp of the true value.
        let fs = x.sin();
        let fc = x.cos();
        prop_assert!(s.inflate(ulp(fs), 0.0).contains(fs), "sin {x}: {s} vs {fs}");
        prop_assert!(c.inflate(ulp(fc), 0.0).contains(fc), "cos {x}: {c} vs {fc}");
        prop_assert_eq!(s, Interval::point(x).sin());
        prop_assert_eq!(c, Interval::point(x).cos());
    }

    #[test]
    fn sin_cos_wide_contains_samples(x in interval(), ts in proptest::collection::vec(0.0f64..=1.0, 8)) {
        let (s, c) = x.sin_cos();
        prop_assert!(s.inf() >= -1.0 && s.sup() <= 1.0 && c.inf() >= -1.0 && c.sup() <= 1.0);
        for t in ts.into_iter().chain([0.0, 1.0]) {
            let (ps, pc) = Interval::point(at(x, t)).sin_cos();
            prop_assert!(ps.subset(s) && pc.subset(c), "{x} at {t}: {ps} ⊄ {s} or {pc} ⊄ {c}");
        }
        if x.wid() >= 2.0 * std::f64::consts::PI {
            prop_assert_eq!((s.inf(), s.sup(), c.inf(), c.sup()), (-1.0, 1.0, -1.0, 1.0));
        }
    }

    /// Inside one monotone piece `(k·π/2, (k+1)·π/2)` the result is exactly the hull of the
    /// endpoint enclosures.
    #[test]
    fn sin_cos_monotone_piece_is_endpoint_hull(k in -600i64..600, t1 in 1e-6f64..1.0, t2 in 1e-6f64..1.0) {
        let (t1, t2) = if t1 <= t2 { (t1, t2) } else { (t2, t1) };
        let base = k as f64 * FRAC_PI_2;
        let (a, b) = (base + t1 * 0.999_999 * FRAC_PI_2, base + t2 * 0.999_999 * FRAC_PI_2);
        prop_assume!(a <= b);
        let (s, c) = Interval::new(a, b).unwrap().sin_cos();
        let (sa, ca) = Interval::point(a).sin_cos();
        let (sb, cb) = Interval::point(b).sin_cos();
        prop_assert_eq!(s, sa.hull(sb));
        prop_assert_eq!(c, ca.hull(cb));
    }

    /// Across one critical point `k·π/2` the result is the endpoint hull plus the extreme value.
    #[test]
    fn sin_cos_across_one_extremum(k in -600i64..600, d1 in 1e-6f64..1.5, d2 in 1e-6f64..1.5) {
        let m = k as f64 * FRAC_PI_2;
        let (a, b) = (m - d1, m + d2);
        let (s, c) = Interval::new(a, b).unwrap().sin_cos();
        let (sa, ca) = Interval::point(a).sin_cos();
        let (sb, cb) = Interval::point(b).sin_cos();
        let (mut es, mut ec) = (sa.hull(sb), ca.hull(cb));
        let one = Interval::one();
        match k.rem_euclid(4) {
            0 => ec = ec.hull(one),
            1 => es = es.hull(one),
            2 => ec = ec.hull(-one),
            _ => es = es.hull(-one),
        }
        prop_assert_eq!(s, es);
        prop_assert_eq!(c, ec);
    }

    #[test]
    fn decimal_encloses_exact_value(
        neg in any::<bool>(),
        int in 0u64..1_000_000_000,
        frac in proptest::option::of("[0-9]{1,25}"),
        exp in proptest::option::of(-340i32..320),
    ) {
        let mut text = format!("{}{int}", if neg { "-" } else { "" });
        if let Some(f) = &frac {
            text.push('.');
            text.push_str(f);
        }
        if let Some(e) = exp {
            text.push_str(&format!("e{e}"));
        }
        let digits = format!("{int}{}", frac.clone().unwrap_or_default());
        let e10 = exp.unwrap_or(0) as i64 - frac.as_ref().map_or(0, |f| f.len() as i64);
        let m: BigInt = digits.parse().unwrap();
        let magnitude_ok = m.is_zero() || (digits.trim_start_matches('0').len() as i64 + e10 - 1) < 308;
        prop_assume!(magnitude_ok);
        let iv = Interval::from_decimal(&text).unwrap();
        let v = if neg { -m } else { m };
        // lo ≤ v ≤ hi, exactly.
        prop_assert!(cmp_exact(iv.inf(), &v, e10) != std::cmp::Ordering::Greater, "{text}: {iv}");
        prop_assert!(cmp_exact(iv.sup(), &v, e10) != std::cmp::Ordering::Less, "{text}: {iv}");
        // Tightest: a point, or two adjacent doubles.
        prop_assert!(iv.inf() == iv.sup() || iv.inf().next_up() == iv.sup(), "{text}: {iv}");
        let thin = cmp_exact(iv.inf(), &v, e10) == std::cmp::Ordering::Equal;
        prop_assert_eq!(thin, iv.inf() == iv.sup());
        // The f64 path gives one of the bounds (the nearest double).
        let f = decimal_to_f64(&text).unwrap();
        prop_assert!(f == iv.inf() || f == iv.sup());
        let fpar: f64 = text.parse().unwrap();
        prop_assert_eq!(f, fpar);
        // Underscores between digits do not change the value.
        let with_underscores = text.replacen(&int.to_string(), &underscored(int), 1);
        prop_assert_eq!(Interval::from_decimal(&with_underscores).unwrap(), iv);
    }

    #[test]
    fn dual_derivative_matches_finite_differences(x in 0.1f64..3.0, y in 0.1f64..3.0) {
        let r = f(Dual::<f64, 2>::variable(x, 0), Dual::<f64, 2>::variable(y, 1));
        let h = 1e-6;
        let fdx = (f(x + h, y) - f(x - h, y)) / (2.0 * h);
        let fdy = (f(x, y + h) - f(x, y - h)) / (2.0 * h);
        prop_assert!((r.d[0] - fdx).abs() <= 1e-6 * (1.0 + fdx.abs()), "{} vs {fdx}", r.d[0]);
        prop_assert!((r.d[1] - fdy).abs() <= 1e-6 * (1.0 + fdy.abs()), "{} vs {fdy}", r.d[1]);
        prop_assert_eq!(r.v, f(x, y));
    }

    #[test]
    fn interval_dual_encloses_f64_dual(x in 0.1f64..3.0, y in 0.1f64..3.0, w in 0.0f64..1e-3, t in 0.0f64..=1.0) {
        let r = f(Dual::<f64, 2>::variable(x, 0), Dual::<f64, 2>::variable(y, 1));
        let pi = f(
            Dual::<Interval, 2>::variable(Interval::point(x), 0),
            Dual::<Interval, 2>::variable(Interval::point(y), 1),
        );
        for (iv, v) in [(pi.v, r.v), (pi.d[0], r.d[0]), (pi.d[1], r.d[1])] {
            // The f64 dual carries rounding errors of a few ulps.
            prop_assert!(iv.inflate(0.0, 1e-14).contains(v), "{iv} vs {v}");
            prop_assert!(iv.wid() <= 1e-14 * (1.0 + v.abs()));
        }
        // Inclusion isotonicity: the dual over a box contains the dual at a point in it.
        let bx = Interval::new(x, x + w).unwrap();
        let by = Interval::new(y, y + w).unwrap();
        let wide = f(Dual::<Interval, 2>::variable(bx, 0), Dual::<Interval, 2>::variable(by, 1));
        let (qx, qy) = (at(bx, t), at(by, 1.0 - t));
        let q = f(
            Dual::<Interval, 2>::variable(Interval::point(qx), 0),
            Dual::<Interval, 2>::variable(Interval::point(qy), 1),
        );
        prop_assert!(q.v.subset(wide.v) && q.d[0].subset(wide.d[0]) && q.d[1].subset(wide.d[1]));
    }

    #[test]
    fn dual_sqr_and_cos(x in -3.0f64..3.0) {
        let d = Dual::<f64, 1>::variable(x, 0);
        let s = d.sqr();
        prop_assert_eq!((s.v, s.d[0]), (x * x, 2.0 * x));
        let (sn, cs) = d.sin_cos();
        prop_assert_eq!((sn.v, sn.d[0]), (x.sin(), x.cos()));
        prop_assert_eq!((cs.v, cs.d[0]), (x.cos(), -x.sin()));
        let di = Dual::<Interval, 1>::variable(Interval::point(x), 0);
        prop_assert!(di.sqr().d[0].contains(2.0 * x) && di.sqr().v.contains(x * x));
    }
}

/// `sin(x·y) + x/y`.
fn f<S: Scalar>(x: S, y: S) -> S {
    let (s, _) = (x.clone() * y.clone()).sin_cos();
    s + x / y
}

fn underscored(n: u64) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, ch) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push('_');
        }
        out.push(ch);
    }
    out
}

/// Exact comparison of a double `d` with `v·10^e10`.
fn cmp_exact(d: f64, v: &BigInt, e10: i64) -> std::cmp::Ordering {
    // d = m·2^q
    let bits = d.abs().to_bits();
    let be = ((bits >> 52) & 0x7ff) as i64;
    let frac = bits & ((1u64 << 52) - 1);
    let (m, q) = if be == 0 {
        (frac, -1074)
    } else {
        (frac | (1 << 52), be - 1075)
    };
    let mut lhs = BigInt::from(m);
    if d < 0.0 {
        lhs = -lhs;
    }
    let mut rhs = v.clone();
    let ten = BigInt::from(10);
    if e10 >= 0 {
        rhs *= ten.pow(e10 as u32);
    } else {
        lhs *= ten.pow((-e10) as u32);
    }
    if q >= 0 {
        lhs <<= q as u64;
    } else {
        rhs <<= (-q) as u64;
    }
    lhs.cmp(&rhs)
}

#[test]
fn decimal_fixed_examples() {
    // 0.7 is one ulp wide and contains 7/10 (exact comparison).
    let x = Interval::from_decimal("0.7").unwrap();
    assert_eq!(x.inf().next_up(), x.sup());
    let seven = BigInt::from(7);
    assert_eq!(cmp_exact(x.inf(), &seven, -1), std::cmp::Ordering::Less);
    assert_eq!(cmp_exact(x.sup(), &seven, -1), std::cmp::Ordering::Greater);
    for (t, v) in [
        ("1.5", 1.5),
        ("0.5", 0.5),
        ("1", 1.0),
        ("1e3", 1e3),
        ("-2.25", -2.25),
        ("1_000.5", 1000.5),
    ] {
        assert_eq!(
            Interval::from_decimal(t).unwrap(),
            Interval::point(v),
            "{t}"
        );
    }
    let x = Interval::from_decimal("0.1").unwrap();
    assert_eq!(x.inf().next_up(), x.sup());
    assert!(Interval::from_decimal("1e400").is_err());
    assert!(Interval::from_decimal("1e-400").unwrap().contains(0.0));
    assert!(Interval::from_decimal("nan").is_err() && Interval::from_decimal("").is_err());
    assert!(Interval::from_decimal("1__0").is_err());
}

#[test]
fn sin_cos_reported_widths() {
    for x in [0.7, 3.0, 100.0] {
        let (s, c) = Interval::point(x).sin_cos();
        assert!(s.wid() <= 2.3e-16 && c.wid() <= 2.3e-16, "{x}: {s} {c}");
    }
    let (s, c) = Interval::new(0.5, 0.6).unwrap().sin_cos();
    assert!(s.contains(0.5f64.sin()) && s.contains(0.6f64.sin()));
    assert!(s.wid() <= 0.6f64.sin() - 0.5f64.sin() + 4e-16);
    assert!(c.wid() <= 0.5f64.cos() - 0.6f64.cos() + 4e-16);
}

#[test]
fn nalgebra_matrix_of_intervals() {
    use nalgebra::Matrix2;
    let m = Matrix2::new(
        Interval::point(1.0),
        Interval::from_decimal("0.1").unwrap(),
        Interval::zero(),
        Interval::point(2.0),
    );
    let p = m * m;
    // The exact entry 3/10 lies in both enclosures.
    assert!(p[(0, 1)]
        .intersect(Interval::from_decimal("0.3").unwrap())
        .is_some());
    assert_eq!(p[(1, 1)], Interval::from_exact(4.0));
}

/// Endpoints over many magnitudes and both signs, including exact zeros.
fn endpoint() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        (-1e3..1e3f64),
        (-1.0..1.0f64).prop_map(|x| x * 1e-150),
        (-1.0..1.0f64).prop_map(|x| x * 1e150),
        (-20i32..20).prop_map(|k| k as f64 * 0.125),
    ]
}

fn interval_from(a: f64, b: f64) -> Interval {
    Interval::new(a.min(b), a.max(b)).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]

    /// The fast +, −, × and sqr (error-free transformations, no rounding-mode switches) give
    /// exactly inari's correctly rounded results.
    #[test]
    fn fast_kernel_equals_inari(a in endpoint(), b in endpoint(), c in endpoint(), d in endpoint()) {
        let x = interval_from(a, b);
        let y = interval_from(c, d);
        prop_assert_eq!((x + y).0, x.0 + y.0);
        prop_assert_eq!((x - y).0, x.0 - y.0);
        prop_assert_eq!((x * y).0, x.0 * y.0);
        prop_assert_eq!(x.sqr().0, x.0.sqr());
    }
}
