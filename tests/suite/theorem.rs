//! `walker-prove theorem pull-at-liftoff`: the identities it rests on, checked against the
//! model's own equations (exactly in rational arithmetic, in `f64` and in intervals); the default
//! region proved with no undecided box; the certificate re-checked, and refused when tampered
//! with; bad regions refused with the key and the line; a region where the statement is false
//! not proved.

use num_bigint::BigInt;
use num_traits::{One, Signed, Zero};
use serde_json::Value as Json;
use std::cell::RefCell;
use std::ops::{Add, Div, Mul, Neg, Sub};
use std::path::PathBuf;
use std::process::{Command, Output};
use walker_prove::arith::interval::Interval as I;
use walker_prove::arith::scalar::Scalar;
use walker_prove::models::gomes_ruina as model;
use walker_prove::prove::theorem::{self, Evidence, Kind, Limits, Region};

const SHIPPED_REGION: &str = include_str!("../../proofs/pull-at-liftoff/region.toml");
const SHIPPED_CERT: &str = "proofs/pull-at-liftoff/certificate.json";
const MODEL_REGION: &str = include_str!("../../proofs/pull-at-liftoff/model-evidence/region.toml");
const MODEL_CERT: &str = "proofs/pull-at-liftoff/model-evidence/certificate.json";

// ---------------------------------------------------------------------------------------------
// Exact rationals, with the trigonometric values of a few fixed angles
// ---------------------------------------------------------------------------------------------

/// An exact rational number. `sin_cos` is answered from a per-thread table of angles whose sine
/// and cosine are rational (Pythagorean triples): the identities are algebraic in
/// `(sin a, cos a)` with `sin² + cos² = 1` and the double-angle formulas, and use the angle itself
/// only through the spring term `K a`, so a rational stand-in for `a` with exact rational
/// `(sin a, cos a)` tests them exactly.
#[derive(Clone, Debug, PartialEq)]
struct Q {
    n: BigInt,
    d: BigInt,
}

fn gcd(mut a: BigInt, mut b: BigInt) -> BigInt {
    while !b.is_zero() {
        let r = &a % &b;
        a = b;
        b = r;
    }
    a.abs()
}

impl Q {
    fn new(n: BigInt, d: BigInt) -> Q {
        assert!(!d.is_zero(), "rational division by zero");
        let g = gcd(n.clone(), d.clone());
        let (mut n, mut d) = (n / &g, d / &g);
        if d.is_negative() {
            n = -n;
            d = -d;
        }
        Q { n, d }
    }
    fn r(n: i64, d: i64) -> Q {
        Q::new(BigInt::from(n), BigInt::from(d))
    }
    fn to_f64(&self) -> f64 {
        // Good enough for `mag` (steering only).
        let s = 1u64 << 52;
        let q = (&self.n * BigInt::from(s)) / &self.d;
        q.to_string().parse::<f64>().unwrap_or(f64::NAN) / s as f64
    }
}

impl Add for Q {
    type Output = Q;
    fn add(self, o: Q) -> Q {
        Q::new(&self.n * &o.d + &o.n * &self.d, &self.d * &o.d)
    }
}
impl Sub for Q {
    type Output = Q;
    fn sub(self, o: Q) -> Q {
        self + (-o)
    }
}
impl Mul for Q {
    type Output = Q;
    fn mul(self, o: Q) -> Q {
        Q::new(&self.n * &o.n, &self.d * &o.d)
    }
}
impl Div for Q {
    type Output = Q;
    fn div(self, o: Q) -> Q {
        Q::new(&self.n * &o.d, &self.d * &o.n)
    }
}
impl Neg for Q {
    type Output = Q;
    fn neg(self) -> Q {
        Q {
            n: -self.n,
            d: self.d,
        }
    }
}
impl Zero for Q {
    fn zero() -> Q {
        Q::r(0, 1)
    }
    fn is_zero(&self) -> bool {
        self.n.is_zero()
    }
}
impl One for Q {
    fn one() -> Q {
        Q::r(1, 1)
    }
}

thread_local! {
    /// `(angle, sin, cos)` for the angles the model may ask about.
    static TRIG: RefCell<Vec<(Q, Q, Q)>> = const { RefCell::new(Vec::new()) };
}

impl Scalar for Q {
    fn from_exact(x: f64) -> Q {
        assert!(x.is_finite());
        if x == 0.0 {
            return Q::zero();
        }
        let bits = x.to_bits();
        let exp = ((bits >> 52) & 0x7ff) as i64;
        let frac = bits & ((1u64 << 52) - 1);
        let (mant, e) = if exp == 0 {
            (frac, -1074)
        } else {
            (frac | (1u64 << 52), exp - 1075)
        };
        let mut n = BigInt::from(mant);
        let mut d = BigInt::one();
        if e >= 0 {
            n <<= e as usize;
        } else {
            d <<= (-e) as usize;
        }
        let q = Q::new(n, d);
        if x < 0.0 {
            -q
        } else {
            q
        }
    }
    fn sqrt(&self) -> Q {
        panic!("the model under test takes no square roots")
    }
    fn sin_cos(&self) -> (Q, Q) {
        TRIG.with(|t| {
            t.borrow()
                .iter()
                .find(|(a, _, _)| a == self)
                .map(|(_, s, c)| (s.clone(), c.clone()))
                .unwrap_or_else(|| panic!("no exact sin/cos for {self:?}"))
        })
    }
    fn mag(&self) -> f64 {
        self.to_f64().abs()
    }
}

/// Register the angle `alpha` (a rational stand-in) with `tan(alpha/2) = tau`, i.e.
/// `sin = 2τ/(1 + τ²)`, `cos = (1 − τ²)/(1 + τ²)`, and the angles `−alpha`, `2 alpha`, `0`.
fn register_angle(alpha: &Q, tau: &Q) -> (Q, Q) {
    let one = Q::one();
    let two = Q::r(2, 1);
    let den = one.clone() + tau.clone() * tau.clone();
    let s = two.clone() * tau.clone() / den.clone();
    let c = (one - tau.clone() * tau.clone()) / den;
    TRIG.with(|t| {
        let mut t = t.borrow_mut();
        t.clear();
        t.push((Q::zero(), Q::zero(), Q::one()));
        t.push((alpha.clone(), s.clone(), c.clone()));
        t.push((-alpha.clone(), -s.clone(), c.clone()));
        t.push((
            two.clone() * alpha.clone(),
            two * s.clone() * c.clone(),
            c.clone() * c.clone() - s.clone() * s.clone(),
        ));
    });
    (s, c)
}

/// A small deterministic generator (SplitMix64).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn int(&mut self, lo: i64, hi: i64) -> i64 {
        lo + (self.next() % (hi - lo + 1) as u64) as i64
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        (lo.ln() + (hi.ln() - lo.ln()) * self.unit()).exp()
    }
}

/// The `MODEL.md` definitions, written out here independently of `src/theorem.rs`.
struct Defs<S> {
    j: S,
    i3: S,
    d: S,
    a2: S,
    x: S,
    n: S,
    p: S,
}

fn defs<S: Scalar>(x: &[S; 7], sin_a: &S, cos_a: &S) -> Defs<S> {
    let [a, pl, s, mt, pt, it, k] = x.clone();
    let one = S::one();
    let two = S::from_exact(2.0);
    let il = s * pl.clone() * (one.clone() - pl.clone());
    let j = il + pl.clone() * pl.clone();
    let i3 = it.clone() + mt.clone() * pt.clone() * pt;
    let cos2a = cos_a.clone() * cos_a.clone() - sin_a.clone() * sin_a.clone();
    let cc = cos_a.clone() * cos_a.clone();
    let d = j.clone() + pl.clone() * cos2a;
    let a2 = j.clone() - pl.clone() * cc.clone();
    let xx = two * (one - pl.clone()) + mt * it / i3.clone();
    let n = a2.clone() * d.clone() + j.clone() * xx.clone() * cc;
    let p = k * a + pl * sin_a.clone();
    Defs {
        j,
        i3,
        d,
        a2,
        x: xx,
        n,
        p,
    }
}

/// `det M` from the model's mass matrix at the symmetric state.
fn det_m<S: Scalar>(params: &model::Params<S>, state: &[S; 6]) -> S {
    let (m, _) = model::mass_matrix_and_rhs(params, &state[0..3], &state[3..6]);
    let [a, d, f, b, c, e] = m;
    a.clone() * (d.clone() * f.clone() - e.clone() * e.clone())
        - b.clone() * (b.clone() * f - c.clone() * e.clone())
        + c.clone() * (b * e - c * d)
}

#[test]
fn identities_hold_exactly_in_the_models_own_equations() {
    let mut rng = Rng(7);
    for case in 0..60 {
        let tau = Q::r(rng.int(1, 40), 41); // a ∈ (0, π/2)
        let alpha = Q::r(rng.int(1, 1500), 1000); // stand-in for the angle in K a
        let (sa, ca) = register_angle(&alpha, &tau);
        let pl = Q::r(rng.int(1, 96), 97);
        let s = Q::r(rng.int(0, 24), 16); // includes s > 1
        let mt = Q::r(rng.int(1, 50), 10);
        let pt = Q::r(rng.int(0, 20), 20);
        let it = Q::r(rng.int(1, 100), 100);
        let k = Q::r(rng.int(0, 500), 10);
        let w = Q::r(rng.int(-200, 200), 7);
        let x = [alpha, pl, s, mt, pt, it, k];
        check_identities(x, w, sa, ca, case);
    }
}

/// The identities of `MODEL.md` and the prover's rewritten forms, as equalities in `S`.
pub(crate) fn check_identities<S: Scalar + PartialEq>(x: [S; 7], w: S, sa: S, ca: S, case: usize) {
    let [alpha, _, _, mt, pt, _, _] = x.clone();
    let params = theorem::model_params(&x);
    let state = model::symmetric_initial_state(alpha.clone(), w.clone());
    let rest = model::symmetric_initial_state(alpha.clone(), S::zero());
    let acc = model::accelerations(&params, &state);
    let acc0 = model::accelerations(&params, &rest);
    let [_, fy] = model::ground_reaction(&params, &state);
    let lift = model::lift_off_acceleration(&params, alpha.clone(), w.clone());
    let lift0 = model::lift_off_acceleration(&params, alpha.clone(), S::zero());
    let df = defs(&x, &sa, &ca);
    let schur = det_m(&params, &state) / (df.j.clone() * df.i3.clone());
    let sum = acc[0].clone() + acc[1].clone();

    // The identities of MODEL.md, exactly.
    assert_eq!(
        df.j.clone() * sa.clone() * fy.clone(),
        df.n.clone() * acc[0].clone() + df.a2.clone() * df.p.clone(),
        "case {case}: J sin(a) F_y = N θ̈1 + A2 P"
    );
    assert_eq!(
        df.j.clone() * sum.clone(),
        df.d.clone() * acc[0].clone() + df.p.clone(),
        "case {case}: J (θ̈1 + θ̈2) = D θ̈1 + P"
    );
    assert_eq!(lift, -(sa.clone() * sum), "case {case}: lift-off");
    // The torso's spin only lowers θ̈1, linearly in w².
    assert_eq!(
        acc[0].clone() - acc0[0].clone(),
        -(mt.clone() * pt.clone() * sa.clone() * w.clone() * w.clone()) / schur.clone(),
        "case {case}: θ̈1(w) − θ̈1(0)"
    );

    // The prover's rewritten forms, exactly equal to the definitions.
    let cf = theorem::closed_forms(&x, sa.clone(), ca.clone());
    let v = sa.clone() * sa.clone();
    let u = ca.clone() * ca.clone();
    assert_eq!(cf.j, df.j, "case {case}: J");
    assert_eq!(cf.i3, df.i3, "case {case}: I3");
    assert_eq!(cf.d, df.d, "case {case}: D");
    assert_eq!(cf.a2, df.a2, "case {case}: A2");
    assert_eq!(cf.x, df.x, "case {case}: X");
    assert_eq!(cf.p, df.p, "case {case}: P");
    assert_eq!(cf.n, df.n, "case {case}: N");
    let pl = x[1].clone();
    assert_eq!(
        cf.n_plus,
        df.n.clone() - pl.clone() * v.clone() * df.d.clone(),
        "case {case}: N⁺"
    );
    assert_eq!(cf.schur, schur, "case {case}: S = det M / (J I3)");
    let m = mt.clone() * x[5].clone() / df.i3.clone();
    let weight = S::from_exact(2.0) + mt.clone();
    let q_def = df.d.clone() * weight * sa.clone()
        + df.p.clone()
            * (S::from_exact(2.0) * (S::one() - pl) + mt.clone() * v.clone() + m * u.clone());
    assert_eq!(cf.q_rest, q_def, "case {case}: Q");
    assert_eq!(cf.lift_off_rest, lift0, "case {case}: lift-off at w = 0");
    if !df.d.is_zero() {
        assert_eq!(
            cf.bound,
            -(df.p.clone() * df.x.clone() * u) / (df.d.clone() * sa.clone()),
            "case {case}: B"
        );
    }
}

fn random_point(rng: &mut Rng) -> [f64; 7] {
    [
        rng.uniform(0.01, 1.5),
        rng.uniform(0.02, 0.98),
        rng.unit(),
        rng.log_uniform(0.05, 5.0),
        rng.uniform(0.02, 1.0),
        rng.log_uniform(1e-4, 1.0),
        rng.uniform(0.0, 50.0),
    ]
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + scale)
}

#[test]
fn identities_hold_against_the_model_in_f64() {
    let mut rng = Rng(11);
    for case in 0..20_000 {
        let x = random_point(&mut rng);
        let w = rng.uniform(-30.0, 30.0);
        let (sa, ca) = x[0].sin_cos();
        let params = theorem::model_params(&x);
        let state = model::symmetric_initial_state(x[0], w);
        let acc = model::accelerations(&params, &state);
        let [_, fy] = model::ground_reaction(&params, &state);
        let lift = model::lift_off_acceleration(&params, x[0], w);
        let lift0 = model::lift_off_acceleration(&params, x[0], 0.0);
        let df = defs(&x, &sa, &ca);
        let cf = theorem::closed_forms(&x, sa, ca);
        let lhs = df.j * sa * fy;
        let rhs = df.n * acc[0] + df.a2 * df.p;
        assert!(
            close(lhs, rhs, lhs.abs().max(rhs.abs())),
            "case {case}: {lhs} vs {rhs}"
        );
        let lhs = df.j * (acc[0] + acc[1]);
        let rhs = df.d * acc[0] + df.p;
        assert!(
            close(lhs, rhs, (df.d * acc[0]).abs()),
            "case {case}: {lhs} vs {rhs}"
        );
        assert!(close(lift, -sa * (acc[0] + acc[1]), lift.abs()));
        for (a, b) in [(cf.n, df.n), (cf.d, df.d), (cf.j, df.j), (cf.x, df.x)] {
            assert!(close(a, b, a.abs()), "case {case}: {a} vs {b}");
        }
        assert!(
            close(cf.lift_off_rest, lift0, lift0.abs()),
            "case {case}: {} vs {lift0}",
            cf.lift_off_rest
        );
    }
}

#[test]
fn identities_hold_against_the_model_in_intervals() {
    let mut rng = Rng(13);
    for case in 0..5_000 {
        let xf = random_point(&mut rng);
        let w = I::point(rng.uniform(-30.0, 30.0));
        let x = xf.map(I::point);
        let (sa, ca) = x[0].sin_cos();
        let params = theorem::model_params(&x);
        let state = model::symmetric_initial_state(x[0], w);
        let acc = model::accelerations(&params, &state);
        let [_, fy] = model::ground_reaction(&params, &state);
        let lift0 = model::lift_off_acceleration(&params, x[0], I::point(0.0));
        let df = defs(&x, &sa, &ca);
        let cf = theorem::closed_forms(&x, sa, ca);
        let residuals = [
            df.j * sa * fy - (df.n * acc[0] + df.a2 * df.p),
            df.j * (acc[0] + acc[1]) - (df.d * acc[0] + df.p),
            cf.n - df.n,
            cf.d - df.d,
            cf.lift_off_rest - lift0,
            cf.schur - det_m(&params, &state) / (df.j * df.i3),
        ];
        for (i, r) in residuals.iter().enumerate() {
            assert!(r.contains(0.0), "case {case}, identity {i}: residual {r}");
        }
    }
}

/// Brute force in f64 over many parameter points and torso rates: wherever the foot can lift,
/// F_y < 0, and F_y ≤ B when D > 0. And the statement fails at a = 0 (feet together, standing),
/// which is why a region must keep `half_phi` away from 0.
#[test]
fn the_statement_holds_at_sampled_points_and_fails_at_a_zero() {
    let mut rng = Rng(17);
    let mut lifting = 0;
    for _ in 0..4_000 {
        let x = random_point(&mut rng);
        let params = theorem::model_params(&x);
        let (sa, ca) = x[0].sin_cos();
        let cf = theorem::closed_forms(&x, sa, ca);
        for i in 0..60 {
            let w = if i < 40 {
                (i as f64 - 20.0) * 1.5
            } else {
                rng.uniform(-300.0, 300.0)
            };
            let state = model::symmetric_initial_state(x[0], w);
            let lift = model::lift_off_acceleration(&params, x[0], w);
            let [_, fy] = model::ground_reaction(&params, &state);
            if lift >= 0.0 {
                lifting += 1;
                assert!(
                    fy < 0.0,
                    "x = {x:?}, w = {w}: lift-off {lift} but F_y = {fy}"
                );
                assert!(cf.d > 0.0, "x = {x:?}: lift-off with D = {}", cf.d);
                assert!(
                    fy <= cf.bound + 1e-9 * (1.0 + fy.abs()),
                    "x = {x:?}: F_y {fy} > B {}",
                    cf.bound
                );
            }
        }
    }
    assert!(
        lifting > 10_000,
        "the sample should contain lift-off points: {lifting}"
    );
    let x = [0.0, 0.5, 0.36, 0.7, 0.3, 0.0196, 1.5];
    let params = theorem::model_params(&x);
    let state = model::symmetric_initial_state(0.0, 0.0);
    let lift = model::lift_off_acceleration(&params, 0.0, 0.0);
    let [_, fy] = model::ground_reaction(&params, &state);
    assert_eq!(lift, 0.0);
    assert!((fy - model::body_weight(&params)).abs() < 1e-12 && fy > 0.0);
}

/// Every leaf argument the prover accepts, checked pointwise at sample points of the box (f64).
#[test]
fn decided_boxes_are_right_at_their_points() {
    let mut rng = Rng(19);
    let mut decided = [0usize; 3];
    for evidence in [Evidence::ClosedForm, Evidence::Model] {
        for _ in 0..3_000 {
            let c = random_point(&mut rng);
            let r = rng.log_uniform(1e-4, 0.3);
            let cube: theorem::Cube = std::array::from_fn(|i| {
                let (lo, hi) = match i {
                    0 => (0.01, 1.5),
                    1 => (0.02, 0.98),
                    2 => (0.0, 1.0),
                    3 => (0.05, 5.0),
                    4 => (0.02, 1.0),
                    5 => (1e-4, 1.0),
                    _ => (0.0, 50.0),
                };
                let h = r * (hi - lo);
                I::new((c[i] - h).max(lo), (c[i] + h).min(hi)).unwrap()
            });
            let Some((kind, _)) = theorem::decide(&cube, evidence) else {
                continue;
            };
            assert!(theorem::check(kind, &cube, evidence));
            decided[match kind {
                Kind::Pull => 0,
                Kind::NoLift => 1,
                Kind::Split => 2,
            }] += 1;
            for _ in 0..10 {
                let x: [f64; 7] =
                    std::array::from_fn(|i| rng.uniform(cube[i].inf(), cube[i].sup()));
                let params = theorem::model_params(&x);
                let (sa, ca) = x[0].sin_cos();
                let cf = theorem::closed_forms(&x, sa, ca);
                let lift0 = model::lift_off_acceleration(&params, x[0], 0.0);
                match kind {
                    Kind::Pull => assert!(cf.d > 0.0 && cf.n > 0.0 && cf.bound < 0.0),
                    Kind::NoLift => assert!(cf.d <= 0.0 && lift0 < 0.0),
                    Kind::Split => assert!(lift0 < 0.0 && (cf.d <= 0.0 || cf.n > 0.0)),
                }
            }
        }
    }
    assert!(
        decided.iter().all(|&n| n > 0),
        "every kind exercised: {decided:?}"
    );
}

// ---------------------------------------------------------------------------------------------
// The proof, its certificate, and tampering
// ---------------------------------------------------------------------------------------------

fn limits(evidence: Evidence) -> Limits {
    Limits {
        evidence,
        ..Limits::default()
    }
}

#[test]
fn the_default_region_is_proved_with_no_undecided_box() {
    let region = Region::default_region();
    assert_eq!(
        region.text, SHIPPED_REGION,
        "the shipped region is the default"
    );
    let p = theorem::prove(&region, &limits(Evidence::ClosedForm));
    assert!(p.proved(), "undecided: {:?}", p.stats.undecided);
    assert_eq!(p.stats.undecided_count, 0);
    assert!(p.stats.boxes >= 1 && p.stats.leaf_count() >= 1);
    let v = theorem::verify(&theorem::certificate(&p), 2).unwrap();
    assert!(v.all_hold(), "{:?}", v.checks);
}

/// In the rewritten forms every term is non-negative, so far wider regions than the default are
/// proved just as quickly: `a` up to just below π/2, `leg_com` over (0, 1), leg inertias beyond
/// the slender-leg bound (`leg_inertia_ratio` up to 10), masses, inertias and springs over many
/// decades.
#[test]
fn a_far_wider_region_is_proved_too() {
    let text = "[region]\nhalf_phi = [1e-6, 1.5707]\nleg_com = [1e-6, 0.999999]\nleg_inertia_ratio = [0, 10]\ntorso_mass = [1e-6, 1e6]\ntorso_com = [0, 1e3]\ntorso_inertia = [1e-9, 1e6]\nspring = [0, 1e6]\n";
    let region = Region::parse("wide", text).unwrap();
    let p = theorem::prove(&region, &limits(Evidence::ClosedForm));
    assert!(p.proved(), "undecided: {:?}", p.stats.undecided);
    assert!(p.stats.boxes <= 15, "{} boxes", p.stats.boxes);
}

#[test]
fn the_model_evidence_region_is_proved_from_the_models_own_enclosures() {
    let region = Region::parse("model-evidence", MODEL_REGION).unwrap();
    let p = theorem::prove(&region, &limits(Evidence::Model));
    assert!(p.proved(), "undecided: {}", p.stats.undecided_count);
    assert!(
        p.stats.boxes > 1000,
        "real branch-and-bound: {}",
        p.stats.boxes
    );
    // Each of the no-lift and split leaves was decided by the model's own enclosure.
    assert_eq!(p.stats.model_decided, p.stats.leaves[1] + p.stats.leaves[2]);
    assert!(p.stats.weakest_bound < 0.0);
}

fn read_json(path: &str) -> Json {
    let text = std::fs::read_to_string(path).unwrap();
    serde_json::from_str(&text).unwrap()
}

#[test]
fn the_shipped_certificates_verify() {
    for (path, region) in [(SHIPPED_CERT, SHIPPED_REGION), (MODEL_CERT, MODEL_REGION)] {
        let cert = read_json(path);
        assert_eq!(cert["format"], theorem::FORMAT);
        assert_eq!(cert["region_text"].as_str(), Some(region));
        let v = theorem::verify(&cert, 2).unwrap();
        assert!(v.all_hold(), "{path}: {:?}", v.checks);
    }
}

/// A small region that needs real bisection (model evidence), for the tampering tests.
const SMALL: &str = "[region]\nhalf_phi = [0.6, 1.1]\nleg_com = [0.4, 0.6]\nleg_inertia_ratio = [0.3, 0.6]\ntorso_mass = [0.5, 1]\ntorso_com = [0.2, 0.4]\ntorso_inertia = [0.01, 0.05]\nspring = [0, 2]\n";

fn small_certificate() -> Json {
    let region = Region::parse("small", SMALL).unwrap();
    let p = theorem::prove(&region, &limits(Evidence::Model));
    assert!(p.proved());
    assert!(
        p.tree.contains('P') && (p.tree.contains('N') || p.tree.contains('S')),
        "{}",
        p.tree.len()
    );
    theorem::certificate(&p)
}

#[test]
fn tampered_certificates_are_refused() {
    let good = small_certificate();
    assert!(theorem::verify(&good, 2).unwrap().all_hold());
    let tree = good["tree"].as_str().unwrap().to_string();

    // A leaf's argument swapped: the pull argument claimed where D is not certainly positive.
    let mut bad = good.clone();
    let i = tree.find(['N', 'S']).unwrap();
    let mut t = tree.clone();
    t.replace_range(i..i + 1, "P");
    bad["tree"] = Json::from(t);
    let v = theorem::verify(&bad, 2).unwrap();
    assert!(!v.all_hold(), "a wrong leaf argument must fail");

    // The region widened to include a = 0, where the statement is false: the claims fail.
    let mut bad = good.clone();
    bad["region_text"] = Json::from(SMALL.replace("half_phi = [0.6, 1.1]", "half_phi = [0, 1.1]"));
    let v = theorem::verify(&bad, 2).unwrap();
    assert!(!v.all_hold(), "a region containing a = 0 must fail");

    // The tree cut: not a complete bisection (malformed).
    let mut bad = good.clone();
    bad["tree"] = Json::from(&tree[..tree.len() - 1]);
    assert!(theorem::verify(&bad, 2).is_err());
    let mut bad = good.clone();
    bad["tree"] = Json::from(format!("{tree}P"));
    assert!(theorem::verify(&bad, 2).is_err());
    let mut bad = good.clone();
    bad["tree"] = Json::from(tree.replacen('P', "x", 1));
    assert!(theorem::verify(&bad, 2).is_err());

    // A leaf replaced by an undecided one: the theorem is then not proved.
    let mut bad = good.clone();
    bad["tree"] = Json::from(tree.replacen('P', "U", 1));
    let v = theorem::verify(&bad, 2).unwrap();
    assert!(!v.all_hold());

    // Stated counts that disagree with the tree.
    let mut bad = good.clone();
    bad["boxes"] = Json::from(good["boxes"].as_u64().unwrap() + 1);
    assert!(!theorem::verify(&bad, 2).unwrap().all_hold());

    // Not this format.
    let mut bad = good;
    bad["format_version"] = Json::from(99);
    assert!(theorem::verify(&bad, 2).is_err());
}

// ---------------------------------------------------------------------------------------------
// The command line
// ---------------------------------------------------------------------------------------------

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_walker-prove"))
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("the binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "walker-prove-theorem-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn stdout_json(o: &Output) -> Json {
    serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&o.stdout)))
}

#[test]
fn cli_proves_the_default_region_and_verify_rechecks_it() {
    let dir = scratch("default");
    let cert = dir.join("cert.json").display().to_string();
    let o = run(&["theorem", "pull-at-liftoff", "--json", "-o", &cert]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let j = stdout_json(&o);
    assert_eq!(j["proved"], Json::Bool(true));
    assert!(j["boxes"].as_u64().unwrap() >= 1);
    assert_eq!(j["undecided_boxes"].as_u64(), Some(0));
    let o = run(&["verify", &cert]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("all claims hold"));
    let o = run(&["verify", "--json", SHIPPED_CERT]);
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(stdout_json(&o)["holds"], Json::Bool(true));
    // The text report names the region and the figures.
    let o = run(&[
        "theorem",
        "pull-at-liftoff",
        "--region",
        "proofs/pull-at-liftoff/region.toml",
    ]);
    assert_eq!(o.status.code(), Some(0));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("leg_inertia_ratio") && out.contains("PROVED"),
        "{out}"
    );
}

#[test]
fn cli_verify_refuses_a_tampered_certificate() {
    let dir = scratch("tamper");
    let mut bad = read_json(SHIPPED_CERT);
    bad["region_text"] =
        Json::from(SHIPPED_REGION.replace("half_phi = [0.01, 1.5]", "half_phi = [0, 1.5]"));
    let path = dir.join("bad.json");
    std::fs::write(&path, bad.to_string()).unwrap();
    let o = run(&["verify", path.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("FAILS"));
    bad["tree"] = Json::from("7");
    std::fs::write(&path, bad.to_string()).unwrap();
    let o = run(&["verify", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn cli_refuses_bad_regions_naming_key_and_line() {
    let dir = scratch("bad");
    let cases: [(String, &str, &str); 8] = [
        (
            SHIPPED_REGION.replace("spring = [0, 50]", "spring = [50, 0]"),
            "region.spring",
            "lo > hi",
        ),
        (
            SHIPPED_REGION.replace("leg_com = [0.02, 0.98]", "leg_com = [0.02, 1.5]"),
            "region.leg_com",
            "line 5",
        ),
        (
            SHIPPED_REGION.replace("torso_mass = [0.05, 5]", "torso_mass = [\"a\", 5]"),
            "region.torso_mass",
            "line 7",
        ),
        (
            SHIPPED_REGION.replace("torso_mass = [0.05, 5]", "torso_mass = [0.05, 5, 6]"),
            "region.torso_mass",
            "two numbers",
        ),
        (
            SHIPPED_REGION.replace("half_phi = [0.01, 1.5]", "half_phi = [0.01, 1.6]"),
            "region.half_phi",
            "pi/2",
        ),
        (
            SHIPPED_REGION.replace("spring = [0, 50]", "spring = [0, 50]\nsprnig = 1"),
            "region.sprnig",
            "line 11",
        ),
        (
            SHIPPED_REGION.replace("spring = [0, 50]", ""),
            "region.spring",
            "missing",
        ),
        (
            SHIPPED_REGION.replace("[region]", "[region"),
            "malformed TOML",
            "line 3",
        ),
    ];
    for (i, (text, key, what)) in cases.iter().enumerate() {
        let path = dir.join(format!("r{i}.toml"));
        std::fs::write(&path, text).unwrap();
        let o = run(&[
            "theorem",
            "pull-at-liftoff",
            "--region",
            path.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "case {i}: {err}");
        assert!(err.contains(key) && err.contains(what), "case {i}: {err}");
    }
    // Inverted bounds give the line too.
    let text = SHIPPED_REGION.replace("spring = [0, 50]", "spring = [50, 0]");
    let line = text.lines().position(|l| l.starts_with("spring")).unwrap() + 1;
    let path = dir.join("inverted.toml");
    std::fs::write(&path, &text).unwrap();
    let o = run(&[
        "theorem",
        "pull-at-liftoff",
        "--region",
        path.to_str().unwrap(),
    ]);
    assert!(String::from_utf8_lossy(&o.stderr).contains(&format!("line {line}")));
    let o = run(&[
        "theorem",
        "pull-at-liftoff",
        "--region",
        "/nonexistent/region.toml",
    ]);
    assert_eq!(o.status.code(), Some(2));
}

/// A region containing a = 0, where the statement is false (lift-off 0, F_y = weight): not
/// proved, exit 1, with the undecided boxes and the reason reported.
#[test]
fn cli_does_not_prove_a_region_where_the_statement_fails() {
    let dir = scratch("false");
    let path = dir.join("zero.toml");
    std::fs::write(
        &path,
        SHIPPED_REGION.replace("half_phi = [0.01, 1.5]", "half_phi = [0, 0.2]"),
    )
    .unwrap();
    let o = run(&[
        "theorem",
        "pull-at-liftoff",
        "--region",
        path.to_str().unwrap(),
        "--json",
        "--max-depth",
        "10",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let j = stdout_json(&o);
    assert_eq!(j["proved"], Json::Bool(false));
    assert!(j["undecided_boxes"].as_u64().unwrap() > 0);
    let reasons: Vec<&str> = j["undecided"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|u| u["reason"].as_str())
        .collect();
    assert!(
        reasons
            .iter()
            .any(|r| r.contains("sin a not certainly positive")),
        "{reasons:?}"
    );
    // Every undecided box touches a = 0; every other box was decided.
    for u in j["undecided"].as_array().unwrap() {
        let lo: f64 = u["box"]["half_phi"][0].as_str().unwrap().parse().unwrap();
        assert_eq!(lo, 0.0, "{u}");
    }
}
