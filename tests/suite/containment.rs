//! Containment of the validated flow against closed forms (STYLE.md, "Tests that fit a
//! verification tool", items 1–3).
//!
//! Every case samples points of the initial box, computes the exact answer in interval arithmetic
//! (a closed form, or the interval AGM for the elliptic integral) and asserts that it lies in the
//! enclosure: the crossing time, the state at the section, `H`, `DH` and the a-priori box of
//! every step over that step's time interval. A width bound goes with each case, so that an
//! enclosure that is sound only because it is useless (the whole line) fails too.
//!
//! The walker itself has no closed form: there f64 Taylor trajectories from sampled points of a
//! small box must lie in every step's a-priori box and in the final enclosures, and the energy
//! enclosure at the section must contain the energy of the reference root's trajectory.
//!
//! Grazing and unreachable sections must be errors, never enclosures.

use num_traits::{One, Zero};
use walker_prove::arith::interval::Interval as I;
use walker_prove::arith::scalar::Scalar;
use walker_prove::flow::dynamics::Explicit;
use walker_prove::flow::enclose::{EncloseError, EncloseSettings, FlowEncloser, MapEnclosure};
use walker_prove::flow::taylor::{Rec, WalkerSeries};
use walker_prove::models::gomes_ruina::params::ParamFile;
use walker_prove::models::gomes_ruina::{self as model, Params};
use walker_prove::studies::search::{self, TaylorControl};

const PAPER: &str = include_str!("../../proofs/gomes-ruina-2005/params.toml");

/// The reference root and energy of MODEL.md (260-bit Taylor computation).
const REF_A: &str = "0.71674972838629400515";
const REF_W: &str = "-7.4312060195342806689";
const REF_ENERGY: &str = "4.5430042326549460";

fn paper() -> ParamFile {
    ParamFile::parse("paper", PAPER).expect("the shipped case parses")
}

/// Parameters for the explicit test systems (which ignore them).
fn any_params() -> Params<I> {
    paper().params_interval()
}

fn settings(t_max: f64) -> EncloseSettings {
    EncloseSettings {
        t_max,
        ..EncloseSettings::default()
    }
}

fn pt(x: f64) -> I {
    I::point(x)
}

fn dec(s: &str) -> I {
    I::from_decimal(s).expect("a decimal")
}

/// A box of the given centre and radii (radius 0: a thin component).
fn make_box(centre: [f64; 6], radius: [f64; 6]) -> [I; 6] {
    std::array::from_fn(|i| I::new(centre[i] - radius[i], centre[i] + radius[i]).unwrap())
}

/// A small deterministic generator (splitmix64) for sample points.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Sample points of a box: the centre, every corner of the components that are wide (up to
/// 2⁶ = 64), and `extra` random points. All are doubles inside the box.
fn samples(b: &[I; 6], extra: usize, seed: u64) -> Vec<[f64; 6]> {
    let wide: Vec<usize> = (0..6).filter(|&i| b[i].wid() > 0.0).collect();
    let mut out = vec![std::array::from_fn(|i| b[i].mid())];
    for mask in 0..(1u32 << wide.len()) {
        let mut x: [f64; 6] = std::array::from_fn(|i| b[i].mid());
        for (bit, &i) in wide.iter().enumerate() {
            x[i] = if mask & (1 << bit) != 0 {
                b[i].sup()
            } else {
                b[i].inf()
            };
        }
        out.push(x);
    }
    let mut rng = Rng(seed);
    for _ in 0..extra {
        out.push(std::array::from_fn(|i| {
            (b[i].inf() + rng.next() * (b[i].sup() - b[i].inf())).clamp(b[i].inf(), b[i].sup())
        }));
    }
    out
}

/// Sample times in `[t_k, t_k + h]` for a step starting at an (enclosed) time `t` with size `h`:
/// both ends (taken inside, so that they are in the step whatever `t_k ∈ t` is; flagged `true`)
/// and interior points.
fn step_times(t: I, h: f64) -> Vec<(f64, bool)> {
    assert!(
        t.wid() < 1e-3 * h,
        "the step's start time is known well enough to sample it"
    );
    let mut v = vec![(t.sup(), true), ((pt(t.inf()) + pt(h)).inf(), true)];
    for k in 1..8 {
        v.push((t.mid() + h * k as f64 / 8.0, false));
    }
    v
}

fn assert_in(what: &str, exact: I, enclosure: I) {
    assert!(
        exact.subset(enclosure),
        "{what}: the exact value {exact} is not in the enclosure {enclosure}"
    );
}

/// Containment where the enclosure is much wider than the reference; where it is about as
/// tight (thin inputs at the double-precision limit), meeting is all that can be checked.
fn assert_close(what: &str, exact: I, enclosure: I) {
    if enclosure.wid() > 100.0 * exact.wid() {
        assert_in(what, exact, enclosure);
    } else {
        assert_meets(what, exact, enclosure);
    }
}

/// For thin inputs, where the enclosure is a few ulps wide and the reference (enclosed in
/// intervals itself) is about as wide: both contain the truth, so they must meet. (Each such
/// case also bounds the enclosure's width.)
fn assert_meets(what: &str, exact: I, enclosure: I) {
    assert!(
        exact.intersect(enclosure).is_some(),
        "{what}: the exact value {exact} misses the enclosure {enclosure}"
    );
}

// ---------------------------------------------------------------------------------------------
// Harmonic oscillators: three of them, x_i'' = −x_i (i = 0, 1, 2), velocities x_{i+3}.
// ---------------------------------------------------------------------------------------------

fn oscillators() -> Explicit {
    Explicit::new(|_, x| [x[3], x[4], x[5], -x[0], -x[1], -x[2]])
}

/// The exact state at time `s` from `x0`: `x_i = x_i(0) cos s + x_{i+3}(0) sin s`.
fn oscillators_at(x0: &[f64; 6], s: f64) -> [I; 6] {
    let (sn, cs) = pt(s).sin_cos();
    std::array::from_fn(|i| {
        if i < 3 {
            pt(x0[i]) * cs + pt(x0[i + 3]) * sn
        } else {
            -pt(x0[i - 3]) * sn + pt(x0[i]) * cs
        }
    })
}

/// `x0(t) = A cos t + B sin t`.
fn first_oscillator(x0: &[f64; 6], t: f64) -> I {
    let (sn, cs) = pt(t).sin_cos();
    pt(x0[0]) * cs + pt(x0[3]) * sn
}

/// Every step's a-priori box contains the exact solution from `x0` at sampled times of the step.
/// At a step's ends an a-priori box may be as tight as the set it starts from, so there the
/// exact value (itself enclosed in a few ulps) need only meet it; inside it must be contained.
fn check_apriori(m: &MapEnclosure, x0: &[f64; 6], exact: impl Fn(&[f64; 6], f64) -> [I; 6]) {
    for (k, s) in m.steps.iter().enumerate() {
        for (t, at_end) in step_times(s.t, s.h) {
            let x = exact(x0, t);
            for (i, (xi, yi)) in x.iter().zip(&s.apriori).enumerate() {
                let ok = if at_end {
                    xi.intersect(*yi).is_some()
                } else {
                    xi.subset(*yi)
                };
                assert!(
                    ok,
                    "step {k} (t ∈ {}, h = {}): x{i}({t}) = {xi} ∉ a-priori {yi}",
                    s.t, s.h
                );
            }
        }
    }
}

/// `DH` and `∇τ` with respect to the unknowns `(A, B) = (x0(0), x3(0))` contain the exact
/// derivatives at `x0`; the `f·∇τ` term carries all of `∂H/∂B`.
fn check_oscillator_dh(m: &MapEnclosure, x0: &[f64; 6]) {
    let dh = m.dh.expect("C¹ requested");
    let (a, b, bb, c, d, ee) = (
        pt(x0[0]),
        pt(x0[3]),
        pt(x0[1]),
        pt(x0[4]),
        pt(x0[2]),
        pt(x0[5]),
    );
    let r = (a.sqr() + b.sqr()).sqrt();
    let r3 = r * r * r;
    let exact_dh = [
        [b * (c * b + bb * a) / r3, -(a * (bb * a + c * b)) / r3],
        [b * (ee * b + d * a) / r3, -(a * (d * a + ee * b)) / r3],
    ];
    for i in 0..2 {
        for j in 0..2 {
            assert_close(&format!("DH[{i}][{j}] at {x0:?}"), exact_dh[i][j], dh[i][j]);
        }
    }
    let grad = m.grad_tau.expect("C¹ has ∇τ");
    assert_close("∂τ/∂A", -b / (r * r), grad[0]);
    assert_close("∂τ/∂B", a / (r * r), grad[1]);
}

/// The embedding of the unknowns `(A, B) = (x0(0), x3(0))`.
fn oscillator_embedding() -> [[f64; 2]; 6] {
    let mut e = [[0.0; 2]; 6];
    e[0][0] = 1.0;
    e[3][1] = 1.0;
    e
}

#[test]
fn harmonic_oscillator_crossing_state_apriori_and_dh() {
    let params = any_params();
    // Unknowns (A, B) = (x0(0), x3(0)): x0 = A cos t + B sin t crosses 0 decreasing at
    // τ = π/2 + atan(B/A). The passengers x1, x2 give H.
    let x0_box = make_box([1.0, 0.4, -0.3, 0.0, 0.2, 0.6], [1e-3; 6]);
    let e = oscillator_embedding();
    let enc = FlowEncloser::with_dynamics(oscillators(), &params, settings(10.0));
    let m = enc
        .enclose_section(&x0_box, &e, true, |_| {})
        .expect("the oscillator crosses transversally");
    let dh = m.dh.expect("C¹ requested");

    // Not sound by uselessness: the spreads over the box are about 2e-3.
    assert!(
        m.crossing_time.wid() < 2e-2,
        "crossing time {}",
        m.crossing_time
    );
    for (i, (h, row)) in m.h.iter().zip(&dh).enumerate() {
        assert!(h.wid() < 2e-2, "H[{i}] = {h}");
        for (j, d) in row.iter().enumerate() {
            assert!(d.wid() < 0.1, "DH[{i}][{j}] = {d}");
        }
    }
    assert!(m.transversal_rate.is_certainly_negative());

    for x0 in samples(&x0_box, 40, 1) {
        let (a, b, c, d, ee) = (pt(x0[0]), pt(x0[3]), pt(x0[4]), pt(x0[2]), pt(x0[5]));
        let bb = pt(x0[1]);
        // The crossing time: the exact first crossing is the only sign change of x0(t) from + to
        // − in (0, 2π) shorter than π, so the enclosure contains it iff x0 > 0 at its lower end
        // and x0 < 0 at its upper end.
        let (lo, hi) = (m.crossing_time.inf(), m.crossing_time.sup());
        assert!(lo > 0.0 && hi < 2.0 * std::f64::consts::PI && hi - lo < 1.0);
        assert!(
            first_oscillator(&x0, lo).is_certainly_positive()
                && first_oscillator(&x0, hi).is_certainly_negative(),
            "the exact crossing time from {x0:?} is not in {}",
            m.crossing_time
        );
        if x0[3] == 0.0 {
            assert_in("crossing time (B = 0)", I::frac_pi_2(), m.crossing_time);
        }
        // At the crossing cos τ = −B/R, sin τ = A/R, R = √(A² + B²).
        let r = (a.sqr() + b.sqr()).sqrt();
        let state = [
            I::zero(),
            (c * a - bb * b) / r,
            (ee * a - d * b) / r,
            -r,
            -(bb * a + c * b) / r,
            -(d * a + ee * b) / r,
        ];
        for (i, (e, x)) in state.iter().zip(&m.state_at_section).enumerate() {
            assert_in(&format!("x{i} at the section from {x0:?}"), *e, *x);
        }
        assert_in("H[0]", state[1], m.h[0]);
        assert_in("H[1]", state[2], m.h[1]);
        check_oscillator_dh(&m, &x0);
        check_apriori(&m, &x0, oscillators_at);
    }
}

/// Low order with a loose step tolerance: the Lagrange remainders are far above the rounding
/// errors, so an enclosure that dropped or under-estimated them would miss the exact values.
fn low_order() -> EncloseSettings {
    EncloseSettings {
        order: 5,
        step_tolerance: 1e-6,
        ..settings(10.0)
    }
}

#[test]
fn harmonic_oscillator_from_a_point() {
    // A thin initial state: the enclosures are tight and still contain the exact values.
    let params = any_params();
    let x0 = [0.75, 0.5, 0.25, 0.0, -0.5, 1.0];
    let x0_box = make_box(x0, [0.0; 6]);
    for (s, width) in [(settings(10.0), 1e-12), (low_order(), 1e-5)] {
        let order = s.order;
        let enc = FlowEncloser::with_dynamics(oscillators(), &params, s);
        let m = enc
            .enclose_section(&x0_box, &oscillator_embedding(), true, |_| {})
            .expect("crosses");
        assert_eq!(m.order, order);
        check_oscillator_dh(&m, &x0);
        // The flow's Jacobian is carried at a lower order than the state
        // (`jacobian_order`), so DH is wider than H even from a point.
        let dh = m.dh.unwrap();
        assert!(
            dh.iter().flatten().all(|d| d.wid() < 1e-6),
            "order {order}: DH {dh:?}"
        );
        assert_in("τ = π/2", I::frac_pi_2(), m.crossing_time);
        assert!(
            m.crossing_time.wid() < width,
            "order {order}: crossing time {}",
            m.crossing_time
        );
        // x1(π/2) = x4(0), x2(π/2) = x5(0).
        assert_in("H[0]", pt(-0.5), m.h[0]);
        assert_in("H[1]", pt(1.0), m.h[1]);
        assert_in("x3", pt(-0.75), m.state_at_section[3]);
        for i in 0..2 {
            assert!(m.h[i].wid() < width, "order {order}: H[{i}] = {}", m.h[i]);
        }
        check_apriori(&m, &x0, oscillators_at);
    }
}

// ---------------------------------------------------------------------------------------------
// ẋ = x², a passenger while the oscillator x0 drives the section.
// ---------------------------------------------------------------------------------------------

#[test]
fn riccati_passenger() {
    let params = any_params();
    // x0'' = −x0 (A cos t, crossing at π/2), x1' = x1² (x1 = u/(1 − u t)), x2' = 1 (a clock).
    let sys = Explicit::new(|_, x| {
        let z = Rec::zero();
        [x[3], x[1].sqr(), Rec::one(), -x[0], z, z]
    });
    let x0_box = make_box(
        [1.0, 0.3, 0.0, 0.0, 0.0, 0.0],
        [1e-3, 1e-3, 1e-3, 0.0, 0.0, 0.0],
    );
    // Unknowns (A, u).
    let mut e = [[0.0; 2]; 6];
    e[0][0] = 1.0;
    e[1][1] = 1.0;
    let enc = FlowEncloser::with_dynamics(sys, &params, settings(10.0));
    let m = enc
        .enclose_section(&x0_box, &e, true, |_| {})
        .expect("crosses");
    let dh = m.dh.expect("C¹");
    let tau = I::frac_pi_2();
    assert_in("τ = π/2", tau, m.crossing_time);
    assert!(
        m.crossing_time.wid() < 1e-6,
        "crossing time {}",
        m.crossing_time
    );
    assert!(m.h[0].wid() < 1e-2 && m.h[1].wid() < 1e-2, "H = {:?}", m.h);
    for x0 in samples(&x0_box, 30, 2) {
        let u = pt(x0[1]);
        let one = I::one();
        assert_in(
            &format!("H[0] = u/(1 − uπ/2), u = {}", x0[1]),
            u / (one - u * tau),
            m.h[0],
        );
        assert_in("H[1] = x2(0) + π/2", pt(x0[2]) + tau, m.h[1]);
        assert_in("x3 = −A", pt(-x0[0]), m.state_at_section[3]);
        // ∂H0/∂u = 1/(1 − uτ)², and nothing depends on A (τ does not).
        assert_in("∂H0/∂u", one / (one - u * tau).sqr(), dh[0][1]);
        assert_in("∂H0/∂A", I::zero(), dh[0][0]);
        assert_in("∂H1/∂A", I::zero(), dh[1][0]);
        assert_in("∂H1/∂u", I::zero(), dh[1][1]);
        check_apriori(&m, &x0, |x0, s| {
            let (sn, cs) = pt(s).sin_cos();
            let (a, u) = (pt(x0[0]), pt(x0[1]));
            [
                a * cs,
                u / (I::one() - u * pt(s)),
                pt(x0[2]) + pt(s),
                -a * sn,
                I::zero(),
                I::zero(),
            ]
        });
    }
}

// ---------------------------------------------------------------------------------------------
// The pendulum: the quarter period is the complete elliptic integral K(sin(a/2)).
// ---------------------------------------------------------------------------------------------

/// An enclosure of AGM(a, b) for intervals `0 < b ≤ a`: for the true sequences
/// `b_n ≤ AGM ≤ a_n` at every iteration (the arithmetic-geometric inequality), and the interval
/// iterates enclose the true ones, so `AGM ∈ [inf B_n, sup A_n]`.
fn agm(a: I, b: I) -> I {
    assert!(b.is_certainly_positive());
    let (mut a, mut b) = (a, b);
    let half = pt(0.5);
    for _ in 0..60 {
        let an = (a + b) * half;
        let bn = (a * b).sqrt();
        a = an;
        b = bn;
        if a.sup() - b.inf() < 1e-15 * a.sup() {
            break;
        }
    }
    I::new(b.inf(), a.sup()).expect("b_n ≤ a_n")
}

/// `K(k) = π / (2 AGM(1, √(1 − k²)))`.
fn elliptic_k(k: I) -> I {
    let kp = (I::one() - k.sqr()).sqrt();
    I::pi() / (pt(2.0) * agm(I::one(), kp))
}

#[test]
fn interval_agm_encloses_known_values() {
    // K(0) = π/2, and K(1/√2) = Γ(1/4)² / (4√π) = 1.854074677301372...
    assert_in("K(0)", I::frac_pi_2(), elliptic_k(I::zero()));
    let k = (pt(0.5)).sqrt();
    let v = elliptic_k(k);
    assert_in(
        "K(1/√2)",
        dec("1.8540746773013719184"),
        v.inflate(1e-18, 0.0),
    );
    assert!(v.wid() < 1e-13, "{v}");
}

fn pendulum() -> Explicit {
    // x0 = θ, x3 = θ̇, θ̈ = −sin θ; x1' = θ̇ (x1 − θ is constant); x2' = 1 (a clock).
    Explicit::new(|_, x| {
        let z = Rec::zero();
        [x[3], x[3], Rec::one(), -x[0].sin_cos().0, z, z]
    })
}

fn pendulum_case(a_box: I, expect_width: f64, settings: EncloseSettings) {
    let params = any_params();
    let mut x0_box = [I::zero(); 6];
    x0_box[0] = a_box;
    let mut e = [[0.0; 2]; 6];
    e[0][0] = 1.0;
    e[2][1] = 1.0;
    let enc = FlowEncloser::with_dynamics(pendulum(), &params, settings);
    let m = enc
        .enclose_section(&x0_box, &e, true, |_| {})
        .expect("the pendulum crosses");
    assert!(
        m.crossing_time.wid() < expect_width,
        "crossing time {}",
        m.crossing_time
    );
    let dh = m.dh.expect("C¹");
    // At the double-precision limit the reference is as wide as the enclosure.
    let thin = m.crossing_time.wid() < 1e-13;
    for x0 in samples(&x0_box, 20, 3) {
        let a = pt(x0[0]);
        let kk = elliptic_k((a * pt(0.5)).sin());
        let rate = -(pt(2.0) * (a * pt(0.5)).sin());
        if thin {
            // The crossing time is enclosed to a few ulps, as tight as the reference.
            assert_meets(
                &format!("quarter period K(sin(a/2)), a = {}", x0[0]),
                kk,
                m.crossing_time,
            );
            assert_meets("H[1] = τ", kk, m.h[1]);
            assert_meets("θ̇ at the section", rate, m.state_at_section[3]);
        } else {
            assert_in(
                &format!("quarter period K(sin(a/2)), a = {}", x0[0]),
                kk,
                m.crossing_time,
            );
            assert_in("H[1] = τ", kk, m.h[1]);
            assert_in("θ̇ at the section", rate, m.state_at_section[3]);
        }
        // H[0] = x1(τ) = −a; θ̇ at the bottom is −2 sin(a/2) (energy).
        assert_in("H[0] = −a", -a, m.h[0]);
        // ∂H0/∂a = −1; ∂H/∂x2(0) = (0, 1).
        assert_in("∂H0/∂a", pt(-1.0), dh[0][0]);
        assert_in("∂H0/∂x2", I::zero(), dh[0][1]);
        assert_in("∂H1/∂x2", I::one(), dh[1][1]);
        // No closed form inside the step, but every step's box meets the trajectory's energy
        // level ½θ̇² − cos θ = −cos a.
        let level = -a.cos();
        for (k, s) in m.steps.iter().enumerate() {
            let y = &s.apriori;
            let energy = y[3].sqr() * pt(0.5) - y[0].cos();
            assert!(
                energy.intersect(level).is_some(),
                "step {k}: the a-priori box (energy {energy}) misses the level {level}"
            );
        }
    }
}

#[test]
fn pendulum_quarter_period_is_the_elliptic_integral() {
    // A thin amplitude, a box of amplitudes, and a large amplitude (K ≈ 2.8).
    pendulum_case(pt(1.0), 1e-10, settings(20.0));
    pendulum_case(I::new(0.999, 1.001).unwrap(), 1e-2, settings(20.0));
    pendulum_case(pt(2.5), 1e-9, settings(20.0));
    // Low order: the remainders dominate the widths.
    pendulum_case(pt(1.0), 1e-4, low_order());
    pendulum_case(I::new(0.999, 1.001).unwrap(), 1e-2, low_order());
}

// ---------------------------------------------------------------------------------------------
// Grazing and unreachable sections: errors, never guesses.
// ---------------------------------------------------------------------------------------------

/// x0' = x3, x3' = 2, x1' = 1: x0 = x0(0) + x3(0) t + t², x1 = t.
fn parabola() -> Explicit {
    Explicit::new(|_, x| {
        let z = Rec::zero();
        [x[3], Rec::one(), z, Rec::from_exact(2.0), z, z]
    })
}

fn parabola_from(x0: [I; 6]) -> Result<MapEnclosure, EncloseError> {
    let params = any_params();
    let enc = FlowEncloser::with_dynamics(parabola(), &params, settings(4.0));
    enc.enclose_section(&x0, &[[0.0; 2]; 6], false, |_| {})
}

#[test]
fn grazing_section_is_an_error() {
    // x0 = (1 − t)²: touches 0 at t = 1 with zero velocity, and never crosses.
    let mut x0 = [I::zero(); 6];
    x0[0] = I::one();
    x0[3] = pt(-2.0);
    let r = parabola_from(x0);
    assert!(
        r.is_err(),
        "a tangency was reported as a crossing: {:?}",
        r.map(|m| m.crossing_time)
    );
    // A box of initial velocities around the tangency: some solutions cross, some do not.
    x0[3] = I::new(-2.001, -1.999).unwrap();
    let r = parabola_from(x0);
    assert!(
        r.is_err(),
        "a box straddling a tangency was enclosed: {:?}",
        r.map(|m| m.crossing_time)
    );
    // x0 = (1 − t)² + ε: comes within ε of the section and leaves. Any Ok would be false.
    for eps in ["1e-6", "1e-12"] {
        let mut x0 = [I::zero(); 6];
        x0[0] = I::one() + dec(eps);
        x0[3] = pt(-2.0);
        let r = parabola_from(x0);
        assert!(
            r.is_err(),
            "ε = {eps}: a near miss was reported as a crossing"
        );
    }
}

#[test]
fn nearly_grazing_crossing_is_an_error_or_correct() {
    // x0 = (1 − t)² − ε crosses at t = 1 − √ε with rate −2√ε. The integrator may refuse it,
    // but if it answers, the answer must contain the truth.
    for eps in ["1e-2", "1e-4", "1e-8", "1e-12", "1e-16"] {
        let e = dec(eps);
        let mut x0 = [I::zero(); 6];
        x0[0] = I::one() - e;
        x0[3] = pt(-2.0);
        match parabola_from(x0) {
            Ok(m) => {
                let tau = I::one() - e.sqrt();
                assert_in(&format!("ε = {eps}: crossing time"), tau, m.crossing_time);
                assert_in(&format!("ε = {eps}: H[0] = τ"), tau, m.h[0]);
                assert_in(
                    &format!("ε = {eps}: rate"),
                    -(pt(2.0) * e.sqrt()),
                    m.state_at_section[3],
                );
                assert!(m.transversal_rate.is_certainly_negative());
            }
            Err(err) => {
                // Refusing is allowed only near tangency.
                assert!(
                    e.sup() < 1e-6,
                    "ε = {eps}: a clear crossing was refused: {err}"
                );
            }
        }
    }
}

#[test]
fn crossing_after_a_flat_point_is_transversal_or_an_error() {
    // x0 = c − (t − 1)³: decreasing, flat at t = 1 (where x0 = c > 0), crossing at 1 + c^(1/3)
    // with rate −3 c^(2/3). A last step that still holds the flat point has θ̇1 ∋ 0 and must not
    // be taken: an answer must come with a certainly negative rate.
    let params = any_params();
    let cubic = || {
        Explicit::new(|_, x| {
            let z = Rec::zero();
            [x[3], Rec::one(), z, x[4], Rec::from_exact(-6.0), z]
        })
    };
    let x0_at = |c: I, t: f64| c - (pt(t) - I::one()) * (pt(t) - I::one()) * (pt(t) - I::one());
    for c in ["1e-1", "1e-3", "1e-6"] {
        let cc = dec(c);
        let mut x0 = [I::zero(); 6];
        x0[0] = cc + I::one();
        x0[3] = pt(-3.0);
        x0[4] = pt(6.0);
        let enc = FlowEncloser::with_dynamics(cubic(), &params, settings(4.0));
        match enc.enclose_section(&x0, &[[0.0; 2]; 6], false, |_| {}) {
            Ok(m) => {
                assert!(
                    m.transversal_rate.is_certainly_negative(),
                    "c = {c}: rate {}",
                    m.transversal_rate
                );
                // The exact crossing is the only zero of x0: bracketed by the enclosure.
                for (what, e) in [
                    ("crossing time", m.crossing_time),
                    ("H[0] (a clock)", m.h[0]),
                ] {
                    assert!(e.wid() < 1e-3, "c = {c}: {what} {e}");
                    assert!(
                        x0_at(cc, e.inf()).is_certainly_positive()
                            && x0_at(cc, e.sup()).is_certainly_negative(),
                        "c = {c}: the exact crossing is not in the {what} {e}"
                    );
                }
            }
            Err(err) => assert!(
                cc.sup() < 1e-4,
                "c = {c}: a clear crossing was refused: {err}"
            ),
        }
    }
}

#[test]
fn unreachable_section_is_an_error() {
    // x0 = 1 + t²: never reaches 0.
    let mut x0 = [I::zero(); 6];
    x0[0] = I::one();
    assert!(matches!(
        parabola_from(x0),
        Err(EncloseError::SectionNotReached { .. } | EncloseError::TooManySteps { .. })
    ));
    // x0 = 2 + cos t (an oscillator about 2): never reaches 0 either.
    let params = any_params();
    let sys = Explicit::new(|_, x| {
        let z = Rec::zero();
        [x[3], z, z, Rec::from_exact(2.0) - x[0], z, z]
    });
    let enc = FlowEncloser::with_dynamics(sys, &params, settings(8.0));
    let mut x0 = [I::zero(); 6];
    x0[0] = pt(3.0);
    let r = enc.enclose_section(&x0, &[[0.0; 2]; 6], false, |_| {});
    assert!(
        matches!(
            r,
            Err(EncloseError::SectionNotReached { .. } | EncloseError::TooManySteps { .. })
        ),
        "{:?}",
        r.map(|m| m.crossing_time)
    );
}

// ---------------------------------------------------------------------------------------------
// The walker: f64 trajectories inside the enclosures; energy.
// ---------------------------------------------------------------------------------------------

/// The f64 trajectories carry their own rounding and truncation errors (Taylor order 23, local
/// tolerance 1e-19, about 65 steps): far below this, and far below the enclosure widths of
/// a radius-1e-9 box (about 1e-9 to 1e-7).
const F64_SLACK: f64 = 1e-12;

fn contains_f64(enclosure: I, x: f64) -> bool {
    enclosure.inflate(F64_SLACK, 0.0).contains(x)
}

#[test]
fn walker_f64_trajectories_lie_in_every_step_enclosure() {
    let pf = paper();
    let params = pf.params_interval();
    let pmid = pf.params_f64();
    let [ga, gw] = pf.guess_f64();
    let r = 1e-9;
    let a = I::new(ga - r, ga + r).unwrap();
    let w = I::new(gw - r, gw + r).unwrap();
    let m = FlowEncloser::new(&params, EncloseSettings::default())
        .enclose_map(a, w, true, |_| {})
        .expect("the walker's box encloses");
    let dh = m.dh.expect("C¹");
    assert!(m.crossing_time.wid() < 1e-6 && m.h[0].wid() < 1e-6 && m.h[1].wid() < 1e-6);
    let t_end = m.steps.iter().map(|s| s.t.sup() + s.h).fold(0.0, f64::max);
    let ws = WalkerSeries::new();
    let ctl = TaylorControl::default();
    let mut rng = Rng(4);
    let mut points: Vec<[f64; 2]> = vec![[ga, gw]];
    for sa in [-1.0, 1.0] {
        for sw in [-1.0, 1.0] {
            points.push([ga + sa * r, gw + sw * r]);
        }
    }
    for _ in 0..4 {
        points.push([
            ga + r * (2.0 * rng.next() - 1.0),
            gw + r * (2.0 * rng.next() - 1.0),
        ]);
    }
    for aw in points {
        assert!(a.contains(aw[0]) && w.contains(aw[1]));
        let x0 = model::symmetric_initial_state(aw[0], aw[1]);
        let traj = search::integrate_for(&ws, &pmid, &x0, t_end, &ctl).expect("f64 integrates");
        for (k, s) in m.steps.iter().enumerate() {
            for (t, _) in step_times(s.t, s.h) {
                let x = traj.state_at(t);
                for (i, (xi, yi)) in x.iter().zip(&s.apriori).enumerate() {
                    assert!(
                        contains_f64(*yi, *xi),
                        "{aw:?}: step {k}, t = {t}: x{i} = {xi} ∉ a-priori {yi}"
                    );
                }
            }
        }
        let c = search::taylor_to_section(&ws, &pmid, &x0, &ctl).expect("f64 reaches the section");
        assert!(
            contains_f64(m.crossing_time, c.time),
            "{aw:?}: t* = {} ∉ {}",
            c.time,
            m.crossing_time
        );
        for i in 1..6 {
            assert!(
                contains_f64(m.state_at_section[i], c.state[i]),
                "{aw:?}: x{i}(t*) = {} ∉ {}",
                c.state[i],
                m.state_at_section[i]
            );
        }
        assert!(contains_f64(m.h[0], c.state[1]) && contains_f64(m.h[1], c.state[2]));
        // DH from the f64 variational equations (duals).
        let map = search::shooting_map_taylor(&ws, &pmid, aw, &ctl).expect("f64 map");
        let d = map.dh.expect("duals give DH");
        for i in 0..2 {
            for j in 0..2 {
                assert!(
                    dh[i][j]
                        .inflate(1e-9 * d[i][j].abs(), 0.0)
                        .contains(d[i][j]),
                    "{aw:?}: DH[{i}][{j}] = {} ∉ {}",
                    d[i][j],
                    dh[i][j]
                );
            }
        }
        // The energy of this trajectory, enclosed at its thin start, meets the enclosure at the
        // section (both contain the true value).
        let e0 = model::energy(&params, &x0.map(I::point));
        assert!(
            e0.intersect(m.energy_at_section).is_some(),
            "{aw:?}: energy {e0} vs {}",
            m.energy_at_section
        );
        assert!(contains_f64(
            m.energy_at_section,
            model::energy(&pmid, &c.state)
        ));
    }
}

#[test]
fn walker_energy_at_the_section_contains_the_initial_energy() {
    // A box around the reference root: its trajectory's energy (MODEL.md, 17 digits, so within
    // 5e-17 of the decimal) must lie in both energy enclosures.
    let pf = paper();
    let params = pf.params_interval();
    let r = pt(1e-9) * I::new(-1.0, 1.0).unwrap();
    let (a, w) = (dec(REF_A) + r, dec(REF_W) + r);
    let m = FlowEncloser::new(&params, EncloseSettings::default())
        .enclose_map(a, w, false, |_| {})
        .expect("encloses");
    let e_ref = dec(REF_ENERGY).inflate(1e-16, 0.0);
    assert_in("reference energy at the start", e_ref, m.energy_initial);
    assert_in(
        "reference energy at the section",
        e_ref,
        m.energy_at_section,
    );
    assert!(m.energy_at_section.wid() < 1e-6, "{}", m.energy_at_section);
    // The thin point: the section's energy enclosure contains the (tight) initial one.
    let point = FlowEncloser::new(&params, EncloseSettings::default())
        .enclose_map(pt(a.mid()), pt(w.mid()), false, |_| {})
        .expect("encloses");
    assert!(point.energy_initial.wid() < 1e-13);
    assert!(
        point.energy_initial.subset(point.energy_at_section),
        "{} ⊄ {}",
        point.energy_initial,
        point.energy_at_section
    );
    // The reference crossing time and midstance rates lie in the box's enclosures.
    assert_in("t*", dec("1.3105373550722952759"), m.crossing_time);
    assert_in(
        "θ̇1 at midstance",
        dec("-2.2124490565028268").inflate(1e-16, 0.0),
        m.state_at_section[3],
    );
    assert_in(
        "θ̇2 at midstance",
        dec("-2.5046632169806837").inflate(1e-16, 0.0),
        m.state_at_section[4],
    );
    assert_in(
        "θ̇3 at midstance",
        dec("9.5954794500171246").inflate(1e-15, 0.0),
        m.state_at_section[5],
    );
    assert!(
        m.h[0].contains(0.0) && m.h[1].contains(0.0),
        "the root's H = 0 is in H(box)"
    );
}

// ---------------------------------------------------------------------------------------------
// Sets correlated with a parameter (issue 6)
// ---------------------------------------------------------------------------------------------

#[test]
fn parameter_correlated_set_encloses_the_closed_form_family_tightly() {
    // Three oscillators of frequency ω = √κ, κ = `spring` ∈ [1, 1.01] (κ0 = 1.005), from
    // x(0) = (1, 0, 0.2), v(0) = (0, 0.7 + 0.5 (κ − κ0), 0.3): the initial state moves with κ
    // along the generator b_κ = 0.5 e_4. The first crosses x_0 = 0 at t* = π/(2ω), where
    // H = (x_1, x_2) = ((0.7 + 0.5 (κ − κ0))/ω, 0.3/ω), for every κ. The enclosures must contain
    // these for every sampled κ and, since the set keeps each state with its own κ, be nearly as
    // narrow as the family's true spread.
    let sys = Explicit::new(|p, x| {
        [
            x[3],
            x[4],
            x[5],
            -(p.spring * x[0]),
            -(p.spring * x[1]),
            -(p.spring * x[2]),
        ]
    });
    let (k_lo, k_hi, k0) = (1.0, 1.01, 1.005);
    let mut a = any_params().to_array();
    let spring = walker_prove::models::gomes_ruina::PARAM_NAMES
        .iter()
        .position(|n| *n == "spring")
        .unwrap();
    a[spring] = I::new(k_lo, k_hi).unwrap();
    let params = Params::from_array(a);
    let dir = walker_prove::flow::enclose::ParameterDirection::new(&params, spring, k0).unwrap();
    let offset = dir.offset;
    let enc = FlowEncloser::with_dynamics(sys, &params, settings(5.0)).with_parameter(dir);
    let x0 = [pt(1.0), pt(0.0), pt(0.2), pt(0.0), pt(0.7), pt(0.3)];
    let bk = [0.0, 0.0, 0.0, 0.0, 0.5, 0.0];
    let m = enc
        .enclose_set(
            walker_prove::flow::enclose::LohnerSet::from_box_along(&x0, bk, offset),
            &oscillator_embedding(),
            false,
            |_| {},
        )
        .expect("encloses");
    let exact = |k: f64| {
        let kk = pt(k);
        let w = kk.sqrt();
        let d = kk - pt(k0);
        (
            I::pi() / (pt(2.0) * w),
            (pt(0.7) + pt(0.5) * d) / w,
            pt(0.3) / w,
        )
    };
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for i in 0..=20 {
        let k = k_lo + (k_hi - k_lo) * i as f64 / 20.0;
        let (t, h1, h2) = exact(k);
        assert_in("t*", t, m.crossing_time);
        assert_in("x_1(t*)", h1, m.h[0]);
        assert_in("x_2(t*)", h2, m.h[1]);
        for (j, v) in [t, h1, h2].iter().enumerate() {
            lo[j] = lo[j].min(v.inf());
            hi[j] = hi[j].max(v.sup());
        }
    }
    // Tight: within a few per cent of the family's spread (an uncorrelated box of initial states
    // and an independent κ would give H_1 about twice as wide).
    for (j, e) in [m.crossing_time, m.h[0], m.h[1]].iter().enumerate() {
        let spread = hi[j] - lo[j];
        assert!(
            e.wid() <= 1.05 * spread + 1e-12,
            "component {j}: width {:e} against the spread {spread:e}",
            e.wid()
        );
    }
    // A parameter centre outside the interval is refused.
    assert!(walker_prove::flow::enclose::ParameterDirection::new(&params, spring, 1.02).is_none());
}
