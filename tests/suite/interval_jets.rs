//! Property tests of the Taylor-jet arithmetic over intervals (issue 3, "Proptests of interval
//! and jet arithmetic check inclusion"):
//!
//! * inclusion: for thin jets `a ∈ A`, `op(a) ⊆ op(A)` coefficient by coefficient, for every jet
//!   operation and for the tape series of the walker and of an explicit system;
//! * against f64: the f64 jet of a point lies in the interval jet of that point, up to the f64
//!   computation's own rounding;
//! * against closed forms: the series of `sin`, `cos`, `1/x`, `x²` of the variable `x + t`, and
//!   identities (`sin² + cos² = 1`, `(a·b)/b = a`, `(a + b) − b = a`) hold inside the enclosures.

use num_traits::One;
use proptest::prelude::*;
use walker_prove::arith::interval::Interval as I;
use walker_prove::arith::scalar::Scalar;
use walker_prove::flow::dynamics::{Dynamics, Explicit};
use walker_prove::flow::taylor::{Jet, Rec, WalkerSeries};
use walker_prove::models::gomes_ruina::params::ParamFile;
use walker_prove::models::gomes_ruina::{self as model, Params};

const PAPER: &str = include_str!("../../proofs/gomes-ruina-2005/params.toml");
const LEN: usize = 8;

/// One coefficient: an interval `[c, c + w]` and a point in it (fraction `t` of the width).
fn coefficient(range: f64) -> impl Strategy<Value = (I, f64)> {
    (
        -range..range,
        prop_oneof![Just(0.0), 0.0f64..1e-12, 0.0f64..1e-4, 0.0f64..0.5],
        0.0f64..=1.0,
    )
        .prop_map(|(c, w, t)| {
            let x = I::new(c, c + w).unwrap();
            let p = (x.inf() + t * (x.sup() - x.inf())).clamp(x.inf(), x.sup());
            (x, p)
        })
}

/// An interval jet and a thin point jet inside it (as intervals and as doubles).
fn jet(range: f64) -> impl Strategy<Value = (Jet<I>, Jet<I>, Jet<f64>)> {
    prop::collection::vec(coefficient(range), LEN).prop_map(|v| {
        let wide = Jet(v.iter().map(|(x, _)| *x).collect());
        let thin = Jet(v.iter().map(|(_, p)| I::point(*p)).collect());
        let f = Jet(v.iter().map(|(_, p)| *p).collect());
        (wide, thin, f)
    })
}

/// A jet whose constant term is at least 1 (a safe divisor): `|c| + s` with `s ∈ [1, 3]`.
fn divisor() -> impl Strategy<Value = (Jet<I>, Jet<I>, Jet<f64>)> {
    (jet(1.0), 1.0f64..3.0).prop_map(|((mut w, mut t, mut f), s)| {
        // The outward-rounded |X| + s contains the nearest double to |p| + s, for p ∈ X.
        w.0[0] = w.0[0].abs() + I::point(s);
        f.0[0] = f.0[0].abs() + s;
        t.0[0] = I::point(f.0[0]);
        (w, t, f)
    })
}

fn subset_jet(what: &str, thin: &Jet<I>, wide: &Jet<I>) -> Result<(), TestCaseError> {
    prop_assert_eq!(thin.0.len(), wide.0.len());
    for (k, (a, b)) in thin.0.iter().zip(&wide.0).enumerate() {
        prop_assert!(a.subset(*b), "{}: coefficient {}: {} ⊄ {}", what, k, a, b);
    }
    Ok(())
}

/// The f64 jet lies in the interval jet of the same point, widened by the f64 computation's
/// rounding (a few ulps of the largest intermediate).
fn f64_in_jet(what: &str, f: &Jet<f64>, thin: &Jet<I>) -> Result<(), TestCaseError> {
    let scale = f.0.iter().map(|v| v.abs()).fold(1.0, f64::max);
    for (k, (v, x)) in f.0.iter().zip(&thin.0).enumerate() {
        prop_assert!(v.is_finite());
        prop_assert!(
            x.inflate(1e-13 * scale, 0.0).contains(*v),
            "{}: coefficient {}: f64 {} ∉ {}",
            what,
            k,
            v,
            x
        );
    }
    Ok(())
}

/// `sin(x)·y − cos(x·y)/(1 + y²) + x²`: a composite of every operation.
fn composite<S: Scalar>(x: S, y: S) -> S {
    let (s, _) = x.sin_cos();
    let (_, c) = (x.clone() * y.clone()).sin_cos();
    s * y.clone() - c / (S::one() + y.sqr()) + x.sqr()
}

/// Lift a scalar jet function to the three representations and check inclusion and f64.
macro_rules! check_op {
    ($what:expr, $a:expr, $b:expr, $op:expr) => {{
        let (aw, at, af) = $a;
        let (bw, bt, bf) = $b;
        let wide = $op(aw.clone(), bw.clone());
        let thin = $op(at.clone(), bt.clone());
        let f = $op(af.clone(), bf.clone());
        subset_jet($what, &thin, &wide)?;
        f64_in_jet($what, &f, &thin)?;
    }};
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn jet_operations_are_inclusion_isotone(a in jet(2.0), b in jet(2.0), d in divisor()) {
        check_op!("a + b", &a, &b, |x: Jet<_>, y: Jet<_>| x + y);
        check_op!("a − b", &a, &b, |x: Jet<_>, y: Jet<_>| x - y);
        check_op!("a · b", &a, &b, |x: Jet<_>, y: Jet<_>| x * y);
        check_op!("−a", &a, &b, |x: Jet<_>, _y: Jet<_>| -x);
        check_op!("a / d", &a, &d, |x: Jet<_>, y: Jet<_>| x / y);
        check_op!("a²", &a, &b, |x: Jet<_>, _y: Jet<_>| x.sqr());
        check_op!("sin a", &a, &b, |x: Jet<_>, _y: Jet<_>| x.sin_cos().0);
        check_op!("cos a", &a, &b, |x: Jet<_>, _y: Jet<_>| x.sin_cos().1);
        check_op!("composite", &a, &b, |x: Jet<_>, y: Jet<_>| composite(x, y));
    }

    #[test]
    fn jet_identities_hold_inside_the_enclosures(a in jet(2.0), b in jet(2.0), d in divisor()) {
        let (aw, at, _) = a;
        let (bw, _, _) = b;
        let (dw, dt, _) = d;
        // sin² + cos² = 1 for every jet in A.
        let (s, c) = aw.sin_cos();
        let one = s.sqr() + c.sqr();
        prop_assert!(one.0[0].contains(1.0), "{}", one.0[0]);
        for k in 1..LEN {
            prop_assert!(one.0[k].contains(0.0), "k = {}: {}", k, one.0[k]);
        }
        // (a·d)/d = a and (a + b) − b = a, for the thin a.
        let q = (at.clone() * dt.clone()) / dt.clone();
        let r = (aw.clone() + bw.clone()) - bw.clone();
        let qw = (aw.clone() * dw.clone()) / dw.clone();
        for k in 0..LEN {
            let ak = at.0[k].inf();
            prop_assert!(q.0[k].contains(ak), "(a·d)/d, k = {}: {} ∌ {}", k, q.0[k], ak);
            prop_assert!(qw.0[k].contains(ak), "(A·D)/D, k = {}: {} ∌ {}", k, qw.0[k], ak);
            prop_assert!(r.0[k].contains(ak), "(A + B) − B, k = {}: {} ∌ {}", k, r.0[k], ak);
        }
    }

    #[test]
    fn jets_of_the_variable_match_closed_forms(
        (x, p) in coefficient(4.0),
        (y, q) in (0.5f64..3.0, prop_oneof![Just(0.0), 0.0f64..1e-3]).prop_map(|(c, w)| {
            let y = I::new(c, c + w).unwrap();
            (y, y.mid())
        }),
    ) {
        // sin(x + t) = Σ sin(x + kπ/2)/k! t^k: the k-th coefficient is ±sin x or ±cos x over k!.
        for (xx, pp) in [(x, p), (I::point(p), p)] {
            let (s, c) = Jet::variable(xx, LEN).sin_cos();
            let (sp, cp) = I::point(pp).sin_cos();
            let mut fact = I::one();
            for k in 0..LEN {
                if k > 0 {
                    fact *= I::point(k as f64);
                }
                let (es, ec) = match k % 4 {
                    0 => (sp, cp),
                    1 => (cp, -sp),
                    2 => (-sp, -cp),
                    _ => (-cp, sp),
                };
                prop_assert!((es / fact).intersect(s.0[k]).is_some(), "sin, k = {}: {} vs {}", k, es / fact, s.0[k]);
                prop_assert!((ec / fact).intersect(c.0[k]).is_some(), "cos, k = {}: {} vs {}", k, ec / fact, c.0[k]);
            }
        }
        // 1/(y + t) = Σ (−1)^k t^k / y^(k+1), and (y + t)² = y² + 2y t + t².
        for yy in [y, I::point(q)] {
            let inv = Jet::constant(I::one(), LEN) / Jet::variable(yy, LEN);
            let sq = Jet::variable(yy, LEN).sqr();
            let qi = I::point(q);
            let mut pw = qi;
            for k in 0..LEN {
                let sign = if k % 2 == 0 { I::one() } else { -I::one() };
                let e = sign / pw;
                prop_assert!(e.intersect(inv.0[k]).is_some(), "1/y, k = {}: {} vs {}", k, e, inv.0[k]);
                pw *= qi;
            }
            prop_assert!(qi.sqr().intersect(sq.0[0]).is_some());
            prop_assert!((I::point(2.0) * qi).intersect(sq.0[1]).is_some());
            prop_assert!(sq.0[2].contains(1.0));
            for k in 3..LEN {
                prop_assert!(sq.0[k].contains(0.0));
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Tape series: the walker and an explicit system
// ---------------------------------------------------------------------------------------------

fn params() -> (Params<I>, Params<f64>) {
    let pf = ParamFile::parse("paper", PAPER).unwrap();
    (pf.params_interval(), pf.params_f64())
}

/// A state box in the walker's range of motion and a point in it.
fn state_box() -> impl Strategy<Value = ([I; 6], [f64; 6])> {
    let ranges = [
        (0.05, 0.8),
        (-0.8, 0.8),
        (-0.3, 0.3),
        (-3.0, 3.0),
        (-3.0, 3.0),
        (-10.0, 10.0),
    ];
    (
        ranges.map(|(lo, hi)| lo..hi),
        prop_oneof![Just(0.0), 1e-12f64..1e-9, 1e-6f64..1e-3],
        prop::array::uniform6(0.0f64..=1.0),
    )
        .prop_map(|(c, r, t)| {
            let b: [I; 6] = std::array::from_fn(|i| I::new(c[i] - r, c[i] + r).unwrap());
            let p = std::array::from_fn(|i| {
                (b[i].inf() + t[i] * (b[i].sup() - b[i].inf())).clamp(b[i].inf(), b[i].sup())
            });
            (b, p)
        })
}

fn series_inclusion(
    what: &str,
    wide: &[[I; 6]],
    thin: &[[I; 6]],
    f: &[[f64; 6]],
) -> Result<(), TestCaseError> {
    for k in 0..wide.len() {
        let scale = f[k].iter().map(|v| v.abs()).fold(1e-300, f64::max);
        for i in 0..6 {
            prop_assert!(
                thin[k][i].subset(wide[k][i]),
                "{}: x{}[{}]: {} ⊄ {}",
                what,
                i,
                k,
                thin[k][i],
                wide[k][i]
            );
            // The f64 series carries its own rounding, relative to the coefficients' size.
            prop_assert!(
                thin[k][i].inflate(1e-11 * scale, 0.0).contains(f[k][i]),
                "{}: x{}[{}]: f64 {} ∉ {}",
                what,
                i,
                k,
                f[k][i],
                thin[k][i]
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn walker_series_over_a_box_contains_the_series_at_its_points((b, p) in state_box()) {
        let (pi, pf) = params();
        let ws = WalkerSeries::new();
        let order = 12;
        let wide = ws.series(&pi, &b, order);
        let thin = ws.series(&pi, &p.map(I::point), order);
        let f = ws.series(&pf, &p, order);
        series_inclusion("walker", &wide.coef, &thin.coef, &f.coef)?;
        // The first coefficient is the vector field (evaluated directly, not through the tape).
        let v = model::vector_field(&pi, &p.map(I::point));
        for (i, (vi, ti)) in v.iter().zip(&thin.coef[1]).enumerate() {
            prop_assert!(vi.intersect(*ti).is_some(), "x{}[1] {} vs f {}", i, ti, vi);
        }
    }

    #[test]
    fn explicit_series_over_a_box_contains_the_series_at_its_points((b, p) in state_box()) {
        let (pi, pf) = params();
        // Every tape operation, with a parameter: x0' = x3, x3' = −g sin x0 + x1 x2 / (2 + x4²), …
        let sys = Explicit::new(|p, x| {
            let two = Rec::from_exact(2.0);
            [
                x[3],
                x[4] - x[1] * x[0],
                x[5].sqr() * Rec::from_exact(0.5),
                -(p.gravity * x[0].sin_cos().0) + x[1] * x[2] / (two + x[4].sqr()),
                x[2].sin_cos().1 - x[1],
                -x[5] * p.spring,
            ]
        });
        let order = 10;
        let wide = sys.series(&pi, &b, order);
        let thin = sys.series(&pi, &p.map(I::point), order);
        let f = sys.series(&pf, &p, order);
        series_inclusion("explicit", &wide.coef, &thin.coef, &f.coef)?;
        let v = sys.vector_field(&pi, &p.map(I::point));
        for (i, (vi, ti)) in v.iter().zip(&thin.coef[1]).enumerate() {
            prop_assert!(vi.intersect(*ti).is_some(), "x{}[1] {} vs f {}", i, ti, vi);
        }
        // x_[k+1] = f(x)_[k] / (k + 1): the recurrence, checked on the constant field x5' = −K x5:
        // x5_[k] = x5 (−K)^k / k!.
        let mut e = I::point(p[5]);
        for k in 0..=order {
            prop_assert!(e.intersect(thin.coef[k][5]).is_some(), "x5[{}]: {} vs {}", k, thin.coef[k][5], e);
            e = e * -pi.spring / I::point((k + 1) as f64);
        }
    }
}
