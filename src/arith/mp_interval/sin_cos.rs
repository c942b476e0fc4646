//! `sin` and `cos` of multiprecision intervals: π from Machin's formula, argument reduction with
//! guard bits, Taylor series by Horner's rule with the Lagrange remainder (module [`super`]).

use super::*;
use crate::arith::mp_float::*;
use num_traits::{One, Zero};
use std::rc::Rc;

impl MpInterval {
    /// `(sin X, cos X)` at precision `p`; see the `Scalar::sin_cos` implementation.
    pub(super) fn sin_cos_p(&self, p: u32) -> (MpInterval, MpInterval) {
        let p = clamp_precision(p);
        let unit = || (MpInterval::unit(), MpInterval::unit());
        if self.is_entire() || self.mag_upper().top() > 62 {
            return unit();
        }
        if self.lo == self.hi {
            return sin_cos_point(&self.lo, p);
        }
        let width = self.width_upper_p(p);
        if width >= MpFloat::from_i64(7) {
            return unit();
        }
        if width.top() < -20 {
            // midpoint form
            let w = guarded(p, 16);
            let m = self.mid_float_p(w);
            let rho = *max_f(
                &sub_r(&self.hi, &m, Round::Up, w),
                &sub_r(&m, &self.lo, Round::Up, w),
            );
            let (sm, cm) = sin_cos_point(&m, w);
            let r = MpInterval::raw(rho.negate(), rho);
            let e2 = mul_r(&rho, &rho, Round::Up, w).scale2(-1);
            let e = MpInterval::raw(e2.negate(), e2);
            let s = sm.add_p(&cm.mul_p(&r, w), w).add_p(&e, w);
            let c = cm.sub_p(&sm.mul_p(&r, w), w).add_p(&e, w);
            return (s.round_out(p).clamp_unit(), c.round_out(p).clamp_unit());
        }
        // endpoint form with critical points
        let (sa, ca) = sin_cos_point(&self.lo, p);
        let (sb, cb) = sin_cos_point(&self.hi, p);
        let w = guarded(p, 16);
        let pi = pi_enclosure(w);
        let half_pi = pi.scale2(-1);
        // sin: critical points π/2 + jπ (value (−1)^j); cos: jπ (value (−1)^j)
        let js = self.sub_p(&half_pi, w).div_p(&pi, w);
        let jc = self.div_p(&pi, w);
        let extend = |lo_hi: MpInterval, j: &MpInterval| -> MpInterval {
            let (Some(jl), Some(jh)) = (j.lo.floor_i64(), j.hi.floor_i64()) else {
                return MpInterval::unit();
            };
            // integers in j: ceil(j.lo) ..= floor(j.hi)
            let first = if MpFloat::from_i64(jl) == j.lo {
                jl
            } else {
                jl + 1
            };
            let (mut has_even, mut has_odd) = (false, false);
            if first <= jh {
                if jh - first >= 1 {
                    has_even = true;
                    has_odd = true;
                } else if first.rem_euclid(2) == 0 {
                    has_even = true;
                } else {
                    has_odd = true;
                }
            }
            let mut r = lo_hi;
            if has_even {
                r = r.hull(&MpInterval::thin(MpFloat::from_i64(1)));
            }
            if has_odd {
                r = r.hull(&MpInterval::thin(MpFloat::from_i64(-1)));
            }
            r
        };
        let s = extend(sa.hull(&sb), &js);
        let c = extend(ca.hull(&cb), &jc);
        (s.clamp_unit(), c.clamp_unit())
    }
}

/// Constants for `sin_cos` at one internal precision `w`.
pub(super) struct TrigConsts {
    /// Enclosure of π.
    pi: MpInterval,
    /// An approximation of 2/π (only used to choose the reduction multiple `k`).
    two_over_pi: MpFloat,
    /// Enclosures of `1/n!`, `n = 0, 1, …`.
    inv_fact: Vec<MpInterval>,
}

/// The constants for precision `w` with at least `nfact + 1` inverse factorials, cached per
/// thread (a few precisions at a time).
pub(super) fn trig_consts(w: u32, nfact: usize) -> Rc<TrigConsts> {
    let cached = TRIG_CACHE.with(|c| {
        c.borrow()
            .iter()
            .find(|(p, _)| *p == w)
            .map(|(_, v)| v.clone())
    });
    if let Some(tc) = &cached {
        if tc.inv_fact.len() > nfact {
            return tc.clone();
        }
    }
    let (pi, two_over_pi) = match &cached {
        Some(tc) => (tc.pi.clone(), tc.two_over_pi),
        None => {
            let pi = compute_pi(w);
            let t = MpInterval::thin(MpFloat::from_i64(2)).div_p(&pi, w);
            (pi, t.mid_float_p(w))
        }
    };
    let n_max = nfact.max(2 * (w as usize / 4) + 8);
    let mut inv_fact = Vec::with_capacity(n_max + 1);
    inv_fact.push(MpInterval::one());
    for n in 1..=n_max {
        let next = inv_fact[n - 1].div_u64_p(n as u64, w);
        inv_fact.push(next);
    }
    let tc = Rc::new(TrigConsts {
        pi,
        two_over_pi,
        inv_fact,
    });
    TRIG_CACHE.with(|c| {
        let mut c = c.borrow_mut();
        c.retain(|(p, _)| *p != w);
        if c.len() >= 8 {
            c.remove(0);
        }
        c.push((w, tc.clone()));
    });
    tc
}

/// Enclosure of π at precision `w` (cached).
pub(super) fn pi_enclosure(w: u32) -> MpInterval {
    trig_consts(w, 0).pi.clone()
}

/// Enclosure of π at precision `w`.
///
/// # Soundness
///
/// Machin's formula `π = 16 atan(1/5) − 4 atan(1/239)` (Brent & Zimmermann, MCA §4.9.1) with
/// each arctangent series `atan(1/n) = Σ (−1)^k / ((2k+1) n^(2k+1))` summed in interval
/// arithmetic at `w + 16` bits; the alternating tail with decreasing terms is bounded by the
/// first omitted term (Leibniz), whose enclosure's upper endpoint `t` is added as `[−t, t]`.
pub(super) fn compute_pi(w: u32) -> MpInterval {
    let wp = guarded(w, 16);
    let atan_inv = |n: u64| -> MpInterval {
        let n2 = n * n;
        let mut pw = MpInterval::one().div_u64_p(n, wp); // 1/n^(2k+1)
        let mut sum = MpInterval::zero();
        let mut k: u64 = 0;
        loop {
            let term = pw.div_u64_p(2 * k + 1, wp);
            if term.hi.top() < -(wp as i64) - 8 {
                let t = term.hi;
                return sum.add_p(&MpInterval::raw(t.negate(), t), wp);
            }
            sum = if k.is_multiple_of(2) {
                sum.add_p(&term, wp)
            } else {
                sum.sub_p(&term, wp)
            };
            pw = pw.div_u64_p(n2, wp);
            k += 1;
        }
    };
    atan_inv(5)
        .scale2(4)
        .sub_p(&atan_inv(239).scale2(2), wp)
        .round_out(w)
}

/// `(sin x, cos x)` for a point `x`, rounded outward to `p` bits.
///
/// # Soundness
///
/// With `w = max(p, 64) + 48 + max(0, ⌈log₂|x|⌉)` bits: `k` is an integer (exactly representable;
/// any integer is valid, the nearest to `x·2/π` keeps `|r| ≲ π/4`); `r = x − k·π/2` is enclosed
/// using the interval `π/2`, so the true reduced argument lies in `r`, and `sin x`, `cos x`
/// follow exactly from `sin r`, `cos r` by the quadrant `k mod 4`. `sin r`, `cos r` come from
/// [`taylor_sin_cos`] at `r/2^j` (exact scaling) followed by `j` interval evaluations of the
/// double-angle identities `sin 2a = 2 sin a cos a`, `cos 2a = 1 − 2 sin² a` (MCA §4.3), which
/// cost about `j` of the guard bits. Outward rounding to `p` bits keeps the enclosure; intersecting with
/// `[−1, 1]` is exact.
pub(super) fn sin_cos_point(x: &MpFloat, p: u32) -> (MpInterval, MpInterval) {
    if x.inf || x.top() > 62 {
        return (MpInterval::unit(), MpInterval::unit());
    }
    if x.len == 0 {
        return (MpInterval::zero(), MpInterval::one());
    }
    let w = guarded(p.max(64), 48 + x.top().max(0) as u32);
    let tc = trig_consts(w, 0);
    let xi = MpInterval::thin(*x);
    let half_pi = tc.pi.scale2(-1);
    let q = mul_r(x, &tc.two_over_pi, Round::Down, w);
    let k = add_r(&q, &MpFloat::pow2(false, -1), Round::Down, w)
        .floor_i64()
        .unwrap_or(0);
    let kf = MpInterval::thin(MpFloat::from_i64(k));
    let r = xi.sub_p(&kf.mul_p(&half_pi, w), w);
    // halve the argument j times (fewer Taylor terms), then double back with
    // sin 2a = 2 sin a cos a, cos 2a = 1 − 2 sin² a (exact identities, evaluated in intervals)
    let j = (r.mag_upper().top() + 6).clamp(0, 12);
    let Some((mut s, mut c)) = taylor_sin_cos(&r.scale2(-j), w) else {
        return (MpInterval::unit(), MpInterval::unit());
    };
    let one = MpInterval::one();
    for _ in 0..j {
        let s2 = s.mul_p(&c, w).scale2(1);
        c = one.sub_p(&s.sqr_p(w).scale2(1), w);
        s = s2;
    }
    let (s, c) = match k.rem_euclid(4) {
        0 => (s, c),
        1 => (c, s.neg_i()),
        2 => (s.neg_i(), c.neg_i()),
        _ => (c.neg_i(), s),
    };
    (s.round_out(p).clamp_unit(), c.round_out(p).clamp_unit())
}

/// An upper bound of `√x` for a finite `x > 0`, within a few ulps at precision `p`.
///
/// # Soundness
///
/// For any `s > 0`, `(s + x/s)/2 ≥ √x` (arithmetic–geometric mean inequality). Every Newton
/// step here is computed with upward rounding, so each iterate after the first is at least the
/// exact `(s + x/s)/2` and hence `≥ √x`, whatever the start. The start (a double's square root of
/// `x` scaled to `[1/2, 2)`) only decides how many steps reach full precision.
pub(super) fn sqrt_up(x: &MpFloat, p: u32) -> MpFloat {
    debug_assert!(x.is_finite() && !x.is_zero() && !x.is_sign_negative());
    let top = x.exp + 64 * i64::from(x.len);
    let k = top.div_euclid(2);
    let y = x.scale2(-2 * k).to_f64(Round::Up);
    let mut s = MpFloat::from_f64(y.sqrt()).scale2(k);
    // 53 correct bits at the start, doubling per step; two more steps absorb the rounding.
    let mut steps = 2;
    let mut bits = 53;
    while bits < p {
        bits *= 2;
        steps += 1;
    }
    for _ in 0..steps {
        let q = div_r(x, &s, Round::Up, p);
        s = add_r(&s, &q, Round::Up, p).scale2(-1);
    }
    s
}

/// `x^n` rounded up, for `x ≥ 0` (binary powering at precision `p`).
pub(super) fn pow_up(x: &MpFloat, mut n: u64, p: u32) -> MpFloat {
    let mut result = MpFloat::from_i64(1);
    let mut base = round_float(x, Round::Up, p);
    while n > 0 {
        if n & 1 == 1 {
            result = mul_r(&result, &base, Round::Up, p);
        }
        n >>= 1;
        if n > 0 {
            base = mul_r(&base, &base, Round::Up, p);
        }
    }
    result
}

/// `(sin r, cos r)` for an interval `r` (meant for `|r| ≲ 1`) at precision `w`, or `None` if
/// `r` is too large for a reasonable number of terms.
///
/// # Soundness
///
/// `sin r = Σ_{k<N} (−1)^k r^(2k+1)/(2k+1)! + R_s` with `|R_s| ≤ ρ^(2N+1)/(2N+1)!`, and
/// `cos r = Σ_{k<N} (−1)^k r^(2k)/(2k)! + R_c` with `|R_c| ≤ ρ^(2N)/(2N)!` (Lagrange form of
/// the Taylor remainder; all derivatives of sin and cos are bounded by 1 in magnitude), for
/// `ρ ≥ |r|`. The polynomials in `t = r²` are evaluated by Horner's rule in interval arithmetic
/// with interval enclosures of the coefficients `1/n!`; the remainder bounds are computed with
/// upward rounding from the upper endpoints of those enclosures.
pub(super) fn taylor_sin_cos(r: &MpInterval, w: u32) -> Option<(MpInterval, MpInterval)> {
    let rho = r.mag_upper();
    // choose N: smallest with ρ^(2N)/(2N)! < 2^-(w+4) (estimate; rigor comes from the bound)
    let l = rho.to_f64(Round::Up).log2();
    let target = -(w as f64) - 4.0;
    let mut n_terms = 1usize;
    if rho.len > 0 {
        let mut lf = 0.0f64;
        let mut n = 0usize;
        loop {
            n += 1;
            lf += (n as f64).log2();
            if n.is_multiple_of(2) && n as f64 * l - lf < target {
                n_terms = n / 2;
                break;
            }
            if n > 2000 {
                return None;
            }
        }
    }
    let tc = trig_consts(w, 2 * n_terms + 1);
    let f = &tc.inv_fact;
    let t = r.sqr_p(w);
    // Horner: acc = a_{N-1}; acc = a_k + acc·t, with a_k = (−1)^k f[2k+1] (sin), f[2k] (cos)
    let signed = |x: &MpInterval, k: usize| {
        if k.is_multiple_of(2) {
            x.clone()
        } else {
            x.neg_i()
        }
    };
    let mut acc_s = signed(&f[2 * n_terms - 1], n_terms - 1);
    let mut acc_c = signed(&f[2 * n_terms - 2], n_terms - 1);
    for k in (0..n_terms - 1).rev() {
        let (fs, fc) = (&f[2 * k + 1], &f[2 * k]);
        let (ms, mc) = (acc_s.mul_p(&t, w), acc_c.mul_p(&t, w));
        if k.is_multiple_of(2) {
            acc_s = fs.add_p(&ms, w);
            acc_c = fc.add_p(&mc, w);
        } else {
            acc_s = ms.sub_p(fs, w);
            acc_c = mc.sub_p(fc, w);
        }
    }
    let sin_poly = r.mul_p(&acc_s, w);
    // remainder bounds (only need to be upper bounds: computed at 64 bits, rounded up)
    let rn = |n: usize| {
        let v = mul_r(&pow_up(&rho, n as u64, 64), &f[n].hi, Round::Up, 64);
        MpInterval::raw(v.negate(), v)
    };
    let sin = sin_poly.add_p(&rn(2 * n_terms + 1), w);
    let cos = acc_c.add_p(&rn(2 * n_terms), w);
    Some((sin, cos))
}
