//! Any model's map to its section in extended precision: the state of a nearly thin set carried
//! with a multiprecision centre, for `certify --precision BITS` on model files.
//!
//! The Krawczyk box can never be tighter than the enclosure of `F(m)`, and a double-precision
//! integrator leaves that at about 1e-14 after a few dozen steps (each step rounds the state at
//! about 1e-16 relative). With the centre in multiprecision and a Taylor order raised to
//! `p ≈ bits·ln 2 / 2` (Jorba & Zou 2005, §3.2), `F(m)` is enclosed to about `2^−bits`, and the
//! box shrinks to a few units in the last place of a double.
//!
//! # Method (ALGORITHMS.md §8, as [`crate::flow::enclose_mp`] does for the walker)
//! The set is `c + B r`: the centre `c` a thin multiprecision vector, the basis `B` a double
//! matrix, the coefficients `r` double intervals (they hold only the accumulated rounding and
//! remainder errors, and the initial box's own width). One step of size `h` from it:
//! 1. the a-priori box `U` over `[0, h]`, the remainder coefficient `x_p(U)` and `J(H, h)`, the
//!    Jacobian of the Taylor polynomial over the set's hull `H`, in double intervals
//!    ([`PoincareMap::step`] at order `p`); `h` is shrunk (steering) until
//!    `|x_p(U)| h^p ≤ 2^−bits`;
//! 2. `T(c, h)` from the multiprecision series at the thin centre;
//! 3. `x(h) ∈ c' + shift + J(H, h) B r` with *`c' = mid(T(c, h) + x_p(U) h^p)`*, and the new set
//!    by Lohner's QR step ([`PoincareMap::rebase`]).
//!
//! **The crossing.** Which zero of `g` counts is decided by the double-precision enclosure of the
//! same map over the set's hull ([`PoincareMap::enclose`]): it proves, for every solution from
//! the hull, that the first counting zero lies in an absolute time interval `T` and is the only
//! zero there. This run steps (steering) until one step covers `T`, and then narrows the zero in
//! `T` by one interval Newton step in multiprecision, `τ ∈ s̃ − g(x(s̃)) / S` with
//! `S ⊇ ∇g·f` over `x(T)` certainly positive, and encloses the crossing state as
//! `x(s̃) + f(x(T)) (τ − s̃)`. The point *`s̃`* is found by Newton's method on the centre's
//! polynomial in multiprecision, so that `g(x(s̃))` is at the level of the working precision.
//!
//! # Soundness
//! Every number in the result is computed in outward-rounded interval arithmetic, multiprecision
//! or double, from the parameters' exact enclosures; conversions between the two are outward.
//! The centres, the bases, the step sizes and `s̃` only steer.

use crate::arith::interval::Interval as I;
use crate::arith::mp_interval::MpInterval;
use crate::arith::scalar::Scalar;
use crate::flow::poincare::{
    eval, eval_jacobian, fail, horner, hull_of, mat_mul, mat_vec, point_mat, series, MapFailure,
    MapSettings, PoincareMap, Stepping,
};
use nalgebra::DMatrix;

/// The enclosure of one application of the map (or of all `k` of a `k`-fold map) in extended
/// precision.
#[derive(Clone, Debug)]
pub struct MpMapEnclosure {
    /// The unknowns after the map.
    pub unknowns: Vec<MpInterval>,
    /// The time of the (last) counted crossing, from the start.
    pub time: MpInterval,
    /// The state at the last crossing, before the reset.
    pub crossing: Vec<MpInterval>,
    /// Validated multiprecision steps.
    pub steps: usize,
}

/// The Taylor order for `bits` of working precision: `p ≈ −ln(2^−bits)/2`.
pub fn order_for_precision(bits: u32) -> usize {
    ((bits as f64 * std::f64::consts::LN_2 / 2.0).ceil() as usize).clamp(20, 120)
}

/// The double interval enclosing a multiprecision one (outward).
pub fn to_interval(x: &MpInterval) -> I {
    let (lo, hi) = x.to_f64_outward();
    I::new(lo, hi).unwrap_or_else(I::entire)
}

/// The multiprecision interval of a double one (exact at 53 bits or more).
pub fn from_interval(x: I) -> MpInterval {
    if x.is_empty() {
        return MpInterval::entire();
    }
    MpInterval::from_f64_interval(x.inf(), x.sup())
}

/// The map of `map`'s model in the working precision of the current thread
/// ([`crate::arith::mp_interval::with_precision`]), with the parameters' multiprecision
/// enclosures `params` (the same values `map`'s double enclosures hold), from the box `u`.
///
/// # Errors
/// Where the double-precision map over the hull of `u` fails (the crossing's facts rest on it),
/// where no step covers its crossing time, or where the Newton step is not proved.
pub fn enclose_mp(
    map: &PoincareMap,
    params: &[MpInterval],
    u: &[MpInterval],
) -> Result<MpMapEnclosure, MapFailure> {
    if map.continued_parameter().is_some() {
        return fail(
            "extended precision needs point parameters (a continued parameter is a range)",
        );
    }
    // The two enclosures of each parameter must be of the same value: a guard against passing
    // them in another order (they then hardly ever meet).
    if params.len() != map.params().len()
        || params
            .iter()
            .zip(map.params())
            .any(|(a, &b)| to_interval(a).intersect(b).is_none())
    {
        return fail("the multiprecision parameters are not the map's");
    }
    let bits = crate::arith::mp_interval::precision();
    let settings = map.settings();
    let once = PoincareMap::new(map.tapes(), map.params().to_vec(), settings);
    let high_order = order_for_precision(bits).max(settings.order);
    let high = PoincareMap::new(
        map.tapes(),
        map.params().to_vec(),
        MapSettings {
            order: high_order,
            // The extended-precision steps keep the full order in the mean value form.
            point_jacobian_order: Some(high_order),
            ..settings
        },
    );
    let mut u = u.to_vec();
    let mut time = MpInterval::from_f64_interval(0.0, 0.0);
    let mut steps = 0;
    let mut crossing = Vec::new();
    for _ in 0..map.period() {
        let hull: Vec<I> = u.iter().map(to_interval).collect();
        // The facts about the crossing, for every solution from the hull of `u`.
        let facts = once.enclose(&hull, false)?;
        let one = flow_once(&high, params, &u, facts.time, bits)?;
        time = time + one.time;
        steps += one.steps;
        // A symmetric model's unchart is the residual H; the map is G(u) = u + H(…).
        u = if map.tapes().symmetric {
            u.iter()
                .zip(one.unknowns)
                .map(|(v, h)| v.clone() + h)
                .collect()
        } else {
            one.unknowns
        };
        crossing = one.crossing;
    }
    Ok(MpMapEnclosure {
        unknowns: u,
        time,
        crossing,
        steps,
    })
}

/// One application, with `window` the proved absolute time interval of the counted crossing.
fn flow_once(
    map: &PoincareMap,
    params: &[MpInterval],
    u: &[MpInterval],
    window: I,
    bits: u32,
) -> Result<MpMapEnclosure, MapFailure> {
    let t = map.tapes();
    let n = t.dim();
    let p = map.settings().order;
    let x0 = eval(&t.chart, params, u);
    let mut c: Vec<MpInterval> = x0.iter().map(MpInterval::mid).collect();
    let mut r: Vec<I> = x0
        .iter()
        .zip(&c)
        .map(|(a, b)| to_interval(&(a.clone() - b.clone())))
        .collect();
    let mut basis = DMatrix::<f64>::identity(n, n);
    let window_mp = from_interval(window);
    let mut t0 = MpInterval::from_f64_interval(0.0, 0.0);
    let tol = 2f64.powi(-(bits.min(1000) as i32));
    // Revision 2 (Stepping::Predicted): how much the last step's remainder exceeded the centre's.
    let mut overestimate = 1.0f64;
    for steps in 1..=map.settings().max_steps {
        let c_f: Vec<I> = c.iter().map(to_interval).collect();
        let hull: Vec<I> = hull_of(&c_f, &basis, &r)
            .iter()
            .zip(&c_f)
            .map(|(&a, &b)| a.hull(b))
            .collect();
        let centre_f: Vec<f64> = c.iter().map(MpInterval::mid_f64).collect();
        if centre_f.iter().any(|x| !x.is_finite()) {
            return fail("the state left the range of doubles");
        }
        // What remains to the crossing window, from this step's start.
        let left = to_interval(&(window_mp.clone() - t0.clone()));
        if left.inf() <= 0.0 {
            return fail("a step ended inside the crossing window");
        }
        let scale = 1.0 + centre_f.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let (mut h, centre_remainder) = match map.settings().stepping {
            Stepping::Retried => (map.step_size(&centre_f), 0.0),
            Stepping::Predicted => {
                let c64 = series(t, &map.params_f64(), &centre_f, p);
                map.step_size_within(&c64, tol * scale, overestimate)
            }
        };
        // Steering: a step either ends well before the window or covers it with a margin.
        let margin = 1e-6 * left.sup();
        if h > 0.5 * left.inf() && h < left.sup() + margin {
            h = if h > 0.9 * left.inf() {
                left.sup() + margin
            } else {
                0.5 * left.inf()
            };
        }
        let mut st = map.step(&c_f, &hull, h, false);
        for _ in 0..40 {
            let shrink = match &st {
                Err(_) => 0.5,
                Ok(s) => {
                    let err =
                        s.remainder.iter().fold(0.0f64, |a, v| a.max(v.mag())) * s.h.powi(p as i32);
                    if err <= tol * scale {
                        break;
                    }
                    (0.9 * (tol * scale / err).powf(1.0 / p as f64)).clamp(0.2, 0.9)
                }
            };
            h *= shrink;
            st = map.step(&c_f, &hull, h, false);
        }
        let st = st?;
        let remainder = st.remainder.iter().fold(0.0f64, |a, v| a.max(v.mag()));
        if centre_remainder > 0.0 && remainder.is_finite() {
            overestimate = (remainder / centre_remainder).max(1.0);
        }
        let centre_series = series(t, params, &c, p - 1);
        let covers = st.h >= left.sup();
        if covers {
            return resolve(
                map,
                params,
                (&st, &centre_series),
                (&basis, &r),
                (&t0, &window_mp),
                steps,
            );
        }
        // A step that ends before the window: advance by τ = h' ≤ h (U covers [0, h]).
        let tau = if st.h >= left.inf() {
            0.5 * left.inf()
        } else {
            st.h
        };
        let tau_i = I::point(tau);
        let tau_p = (0..p).fold(I::point(1.0), |a, _| a * tau_i);
        let at_tau = horner(&centre_series, p, &MpInterval::from_exact(tau));
        let centre_end: Vec<MpInterval> = at_tau
            .into_iter()
            .zip(&st.remainder)
            .map(|(x, &rem)| x + from_interval(rem * tau_p))
            .collect();
        let new_c: Vec<MpInterval> = centre_end.iter().map(MpInterval::mid).collect();
        let shift: Vec<I> = centre_end
            .iter()
            .zip(&new_c)
            .map(|(a, b)| to_interval(&(a.clone() - b.clone())))
            .collect();
        let jt = st.set_jacobian(tau_i);
        let m0 = mat_mul(&jt, &point_mat(&basis));
        let (nb, _, nr) = map.rebase(&m0, &r, &shift)?;
        basis = nb;
        r = nr;
        c = new_c;
        t0 = t0 + MpInterval::from_exact(tau);
        if to_interval(&t0).sup() >= window.inf() {
            return fail("a step reached the crossing window without covering it");
        }
    }
    fail(format!(
        "the crossing window was not reached within {} steps",
        map.settings().max_steps
    ))
}

/// The step that covers the window: the crossing time by one interval Newton step, and the
/// crossing state, the reset and the unknowns.
fn resolve(
    map: &PoincareMap,
    params: &[MpInterval],
    (st, centre_series): (&crate::flow::poincare::Step, &[Vec<MpInterval>]),
    (basis, r): (&DMatrix<f64>, &[I]),
    (t0, window): (&MpInterval, &MpInterval),
    steps: usize,
) -> Result<MpMapEnclosure, MapFailure> {
    let t = map.tapes();
    let p = map.settings().order;
    let local = window.clone() - t0.clone();
    let local_f = to_interval(&local);
    if !(local_f.inf() >= 0.0 && local_f.sup() <= st.h) {
        return fail("the crossing window is not inside the last step");
    }
    let pf = map.params_f64();
    // x over the window, and S ⊇ ∇g·f there.
    let (x_w, _) = map.at(st, local_f, basis, r);
    let slope_of = |x: &[I]| -> I {
        let (_, grad) = eval_jacobian(&t.section, map.params(), x);
        let f = eval(&t.field, map.params(), x);
        grad[0]
            .iter()
            .zip(&f)
            .fold(I::point(0.0), |s, (&a, &b)| s + a * b)
    };
    let slope = slope_of(&x_w);
    if slope.inf() <= 0.0 {
        return fail(format!(
            "∇g·f ∈ {slope} over the crossing window is not certainly positive"
        ));
    }
    // Steering: Newton's method on g of the centre's polynomial, in multiprecision.
    let mut s = MpInterval::from_exact(local_f.mid());
    for _ in 0..8 {
        let xs = horner(centre_series, p, &s);
        let gs = eval(&t.section, params, &xs)[0].mid();
        let xs_f: Vec<f64> = xs.iter().map(MpInterval::mid_f64).collect();
        let (_, grad) = eval_jacobian(&t.section, map.params(), &point(&xs_f));
        let f = eval(&t.field, &pf, &xs_f);
        let d = grad[0]
            .iter()
            .zip(&f)
            .fold(0.0, |a, (g, &fi)| a + g.mid() * fi);
        if !(d.is_finite() && d != 0.0) {
            break;
        }
        let next = (s.clone() - gs / MpInterval::from_exact(d)).mid();
        if !local.contains_f64(next.mid_f64()) {
            break;
        }
        s = next;
    }
    // The mean value form below needs s̃ in the window (where S holds).
    if !s.subset(&local) {
        return fail("the Newton point left the crossing window");
    }
    let s_f = to_interval(&s);
    let s_p = (0..p).fold(I::point(1.0), |a, _| a * s_f);
    // x(s̃) ∈ T(c, s̃) + x_p(U) s̃^p + J(s̃) B r.
    let js = st.set_jacobian(s_f);
    let jbr = mat_vec(&mat_mul(&js, &point_mat(basis)), r);
    let x_s: Vec<MpInterval> = horner(centre_series, p, &s)
        .into_iter()
        .enumerate()
        .map(|(i, x)| x + from_interval(st.remainder[i] * s_p + jbr[i]))
        .collect();
    let g_s = eval(&t.section, params, &x_s)[0].clone();
    // τ ∈ s̃ − g(x(s̃)) / S, within the window (which holds the only zero).
    let newton = s.clone() - g_s / from_interval(slope);
    let Some(tau) = newton.intersect(&local) else {
        return fail("interval Newton found no crossing in the window (inconsistent)");
    };
    let f_w = eval(&t.field, map.params(), &x_w);
    let offset = tau.clone() - s;
    let crossing: Vec<MpInterval> = x_s
        .into_iter()
        .zip(&f_w)
        .map(|(x, &f)| x + from_interval(f) * offset.clone())
        .collect();
    let after = eval(&t.reset, params, &crossing);
    let unknowns = eval(&t.unchart, params, &after);
    Ok(MpMapEnclosure {
        unknowns,
        time: t0.clone() + tau,
        crossing,
        steps,
    })
}

fn point(x: &[f64]) -> Vec<I> {
    x.iter().map(|&v| I::point(v)).collect()
}
