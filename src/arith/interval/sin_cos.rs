//! `sin` and `cos` of intervals: the kernel arithmetic (next-after bounds and double-plus-error
//! numbers), Cody–Waite argument reduction and Taylor bounds with a Lagrange remainder.

use super::{ipt, max2, min2, Interval, Iv};
use std::sync::OnceLock;

// ---------------------------------------------------------------------------------------------
// Kernel arithmetic of sin/cos: next-after intervals and double-plus-error numbers
// ---------------------------------------------------------------------------------------------

/// A double `≥ succ(c)` for a finite `c` (the next double above `c`, or the one after).
///
/// The gap `succ(c) − c` is at most `2⁻⁵²|c| + 2⁻¹⁰⁷⁴`. With `φ = 2⁻⁵²(1 + 2⁻⁵²)` and
/// `η = 2⁻¹⁰⁷³`, `e = fl(φ|c| + η)` still exceeds that bound after its own rounding (relative
/// error ≤ 2⁻⁵³, or absolute ≤ 2⁻¹⁰⁷⁵ in the subnormal range), so `c + e ≥ succ(c)`; rounding
/// to nearest is monotone and fixes the double `succ(c)`, hence `fl(c + e) ≥ succ(c)`.
/// (Same idea as Rump, Zimmermann, Boldo & Melquiond, "Computing predecessor and successor in
/// rounding to nearest", BIT 49, 2009.) Branch-free, unlike `f64::next_up`.
#[inline(always)]
pub(super) fn up(c: f64) -> f64 {
    debug_assert!(c.is_finite());
    c + c.abs().mul_add(UP_PHI, UP_ETA)
}

pub(super) const UP_PHI: f64 = f64::from_bits(0x3cb0_0000_0000_0001); // 2^-52 (1 + 2^-52)
pub(super) const UP_ETA: f64 = f64::from_bits(2); // 2^-1073

/// A double `≤ pred(c)` for a finite `c`; see [`up`].
#[inline(always)]
pub(super) fn down(c: f64) -> f64 {
    debug_assert!(c.is_finite());
    c - c.abs().mul_add(UP_PHI, UP_ETA)
}

/// A real interval `[lo, hi]` with cheap outward rounding: each bound is computed in the default
/// round-to-nearest mode and then moved outward past the neighbouring double ([`up`], [`down`]).
/// Since a correctly rounded result is within half an ulp of the exact one, this brackets it.
/// It costs one or two ulps per operation, negligible for the tiny error terms it is used for,
/// and avoids switching the rounding mode (which is what makes inari's operations slow on CPUs
/// without AVX-512). Only finite bounds occur (the kernel's quantities are bounded).
#[derive(Clone, Copy, Debug)]
pub(super) struct Niv {
    pub(super) lo: f64,
    pub(super) hi: f64,
}

impl Niv {
    const ZERO: Niv = Niv { lo: 0.0, hi: 0.0 };

    #[inline]
    pub(super) fn point(x: f64) -> Self {
        Niv { lo: x, hi: x }
    }

    #[inline]
    pub(super) fn from_iv(x: Iv) -> Self {
        Niv {
            lo: x.inf(),
            hi: x.sup(),
        }
    }

    #[inline]
    pub(super) fn to_iv(self) -> Iv {
        Iv::try_from((self.lo, self.hi)).unwrap_or(Iv::ENTIRE)
    }

    #[inline]
    pub(super) fn add(self, o: Self) -> Self {
        Niv {
            lo: down(self.lo + o.lo),
            hi: up(self.hi + o.hi),
        }
    }

    #[inline]
    pub(super) fn neg(self) -> Self {
        Niv {
            lo: -self.hi,
            hi: -self.lo,
        }
    }

    #[inline]
    pub(super) fn mul(self, o: Self) -> Self {
        let (a, b, c, d) = (
            self.lo * o.lo,
            self.lo * o.hi,
            self.hi * o.lo,
            self.hi * o.hi,
        );
        Niv {
            lo: down(min2(min2(a, b), min2(c, d))),
            hi: up(max2(max2(a, b), max2(c, d))),
        }
    }

    /// Multiplication by an interval `o` with `o.lo ≥ 0`.
    #[inline]
    pub(super) fn mul_nonneg(self, o: Self) -> Self {
        debug_assert!(o.lo >= 0.0);
        let lo = if self.lo >= 0.0 {
            self.lo * o.lo
        } else {
            self.lo * o.hi
        };
        let hi = if self.hi >= 0.0 {
            self.hi * o.hi
        } else {
            self.hi * o.lo
        };
        Niv {
            lo: down(lo),
            hi: up(hi),
        }
    }

    /// Multiplication by a double.
    #[inline]
    pub(super) fn scale(self, x: f64) -> Self {
        let (a, b) = (self.lo * x, self.hi * x);
        Niv {
            lo: down(min2(a, b)),
            hi: up(max2(a, b)),
        }
    }

    /// An upper bound of `max |e|` over the interval.
    #[inline]
    pub(super) fn mag(self) -> f64 {
        max2(self.lo.abs(), self.hi.abs())
    }
}

/// The set `{hi + e : e ∈ err}`: a leading double plus a tiny interval error term.
///
/// Products and sums of the leading parts are split exactly with the error-free transformations
/// TwoSum (Knuth, TAOCP vol. 2, §4.2.2) and TwoProduct via FMA (Ogita, Rump & Oishi, "Accurate sum
/// and dot product", SIAM J. Sci. Comput. 26, 2005); everything else is interval arithmetic on the
/// error terms. Every operation returns a set containing all exact results, so the accuracy is
/// about twice the double precision while soundness never rests on a rounding-error analysis.
#[derive(Clone, Copy, Debug)]
pub(super) struct Dd {
    pub(super) hi: f64,
    pub(super) err: Niv,
}

/// Bound under which the leading parts are kept (no overflow in the error-free transformations).
pub(super) const DD_BIG: f64 = 1.0e300;
/// Bound above which an FMA product error is exactly representable (no underflow of the error).
pub(super) const DD_TINY: f64 = 1.0e-280;

impl Dd {
    #[inline(always)]
    pub(super) fn point(x: f64) -> Self {
        Dd {
            hi: x,
            err: Niv::ZERO,
        }
    }

    /// The set `x`, as its midpoint plus the offsets of the bounds (so that the error term stays
    /// small and the outward steps of [`Niv`] stay negligible).
    #[inline(always)]
    pub(super) fn from_niv(x: Niv) -> Self {
        let m = 0.5 * x.lo + 0.5 * x.hi;
        Dd {
            hi: m,
            err: Niv {
                lo: down(x.lo - m),
                hi: up(x.hi - m),
            },
        }
    }

    /// `a + b` exactly, as `s + [e, e]` (TwoSum; exact in round-to-nearest without overflow).
    #[inline(always)]
    pub(super) fn two_sum(a: f64, b: f64) -> Self {
        if a.is_nan() || b.is_nan() || a.abs() >= DD_BIG || b.abs() >= DD_BIG {
            return Dd::from_niv(Niv::point(a).add(Niv::point(b)));
        }
        let s = a + b;
        let bb = s - a;
        let e = (a - (s - bb)) + (b - bb);
        Dd {
            hi: s,
            err: Niv::point(e),
        }
    }

    /// `a · b` as `p + err` with `p = fl(a·b)` and `e = fma(a, b, −p) = fl(a·b − p)`. The FMA
    /// result is exact when `DD_TINY ≤ |p| < DD_BIG` (the error `a·b − p` is then a multiple of
    /// at least 2⁻¹⁰³⁵ with at most 53 significant bits); for smaller products it may be rounded
    /// (underflow), so it is widened to its neighbours. Huge or non-finite products are enclosed
    /// by interval multiplication.
    #[inline(always)]
    pub(super) fn two_prod(a: f64, b: f64) -> Self {
        let p = a * b;
        let ap = p.abs();
        if (DD_TINY..DD_BIG).contains(&ap) {
            let e = a.mul_add(b, -p);
            Dd {
                hi: p,
                err: Niv::point(e),
            }
        } else if a == 0.0 || b == 0.0 {
            Dd::point(0.0)
        } else if ap < DD_TINY {
            let e = a.mul_add(b, -p);
            Dd {
                hi: p,
                err: Niv {
                    lo: down(e),
                    hi: up(e),
                },
            }
        } else {
            Dd::from_niv(Niv::point(a).scale(b))
        }
    }

    #[inline(always)]
    pub(super) fn add(self, o: Self) -> Self {
        let s = Dd::two_sum(self.hi, o.hi);
        Dd {
            hi: s.hi,
            err: s.err.add(self.err.add(o.err)),
        }
    }

    #[inline(always)]
    pub(super) fn neg(self) -> Self {
        Dd {
            hi: -self.hi,
            err: self.err.neg(),
        }
    }

    #[inline(always)]
    pub(super) fn sub(self, o: Self) -> Self {
        self.add(o.neg())
    }

    #[inline(always)]
    pub(super) fn mul(self, o: Self) -> Self {
        // (a + ea)(b + eb) = ab + a·eb + ea·(b + eb)
        let p = Dd::two_prod(self.hi, o.hi);
        let b_full = o.err.add(Niv::point(o.hi));
        Dd {
            hi: p.hi,
            err: p.err.add(o.err.scale(self.hi).add(self.err.mul(b_full))),
        }
    }

    /// A tight inari interval enclosing the set (one directed-rounding addition).
    #[inline(always)]
    pub(super) fn to_iv(self) -> Iv {
        ipt(self.hi) + self.err.to_iv()
    }
}

// ---------------------------------------------------------------------------------------------
// sin / cos
// ---------------------------------------------------------------------------------------------

/// π/2 = P1 + P2 + P3 + P4 + τ with τ ∈ [TAU_LO, TAU_HI]. P1, P2, P3 have at most 32 significant
/// bits (so `k·Pi` is exact for `|k| < 2^21`), P4 is a full double. This is Cody & Waite's
/// multi-part constant (Muller, "Elementary Functions", 3rd ed. 2016, §11.2); the bits are
/// re-derived from Machin's formula with exact integers in the unit test
/// `pi_over_2_split_encloses_pi_over_2`.
pub(super) const PIO2_P1: f64 = f64::from_bits(0x3ff9_21fb_5440_0000); // 0x1.921fb544p+0
pub(super) const PIO2_P2: f64 = f64::from_bits(0x3dd0_b461_1a60_0000); // 0x1.0b4611a6p-34
pub(super) const PIO2_P3: f64 = f64::from_bits(0x3ba3_198a_2e00_0000); // 0x1.3198a2ep-69
pub(super) const PIO2_P4: f64 = f64::from_bits(0x397b_839a_2520_49c1); // 0x1.b839a252049c1p-104
pub(super) const PIO2_TAU_LO: f64 = f64::from_bits(0x35f1_4cf9_8e80_4177); // 0x1.14cf98e804177p-160
pub(super) const PIO2_TAU_HI: f64 = f64::from_bits(0x35f1_4cf9_8e80_4178); // 0x1.14cf98e804178p-160

/// Largest |x| reduced accurately; beyond it `sin_cos` returns `[−1, 1]` (still sound). It keeps
/// `|k| = |round(2x/π)| < 2^21`, where the products `k·P1`, `k·P2`, `k·P3` are exact.
pub const SIN_COS_MAX_ARG: f64 = 3.0e6;

/// Number of Taylor terms of each series (degrees ≤ 21 for sin, ≤ 20 for cos).
pub(super) const TAYLOR_TERMS: usize = 11;
/// The first `DD_TERMS` terms of each series are evaluated in [`Dd`], the rest in [`Niv`]
/// (for `|r| ≤ π/4` that tail is below 3·10⁻⁸ relative, so its coarser rounding stays ~10⁻⁷ ulp).
pub(super) const DD_TERMS: usize = 5;
pub(super) const N_FACT: usize = 2 * TAYLOR_TERMS + 2;

pub(super) struct SinCosTables {
    /// `1/n!` for `n < N_FACT` in [`Dd`] form.
    pub(super) inv_fact: [Dd; N_FACT],
    /// The signed coefficients `(−1)^j / (2j+1)!` (sin) and `(−1)^j / (2j)!` (cos).
    pub(super) sin_dd: [Dd; TAYLOR_TERMS],
    pub(super) cos_dd: [Dd; TAYLOR_TERMS],
    /// The same as plain enclosures, for the tails.
    pub(super) sin_tail: [Niv; TAYLOR_TERMS],
    pub(super) cos_tail: [Niv; TAYLOR_TERMS],
    /// `τ`.
    pub(super) tau: Niv,
}

/// `c/n` for a [`Dd`] `c` and a small positive integer `n`: `hi = fl(c.hi/n)`; the residual
/// `c.hi − n·hi` is a multiple of `ulp(hi)` of magnitude at most `n·ulp(hi)/2`, hence exactly
/// representable and computed exactly by the FMA; the error term is the interval quotient
/// `([residual] + c.err)/[n]`. (The unit test `dd_tables_are_exact_enclosures` re-checks the
/// resulting table with exact rationals.)
pub(super) fn dd_div_small(c: Dd, n: f64) -> Dd {
    let hi = c.hi / n;
    let residual = (-n).mul_add(hi, c.hi);
    Dd {
        hi,
        err: Niv::from_iv((ipt(residual) + c.err.to_iv()) / ipt(n)),
    }
}

pub(super) fn tables() -> &'static SinCosTables {
    static T: OnceLock<SinCosTables> = OnceLock::new();
    T.get_or_init(|| {
        let mut inv_fact = [Dd::point(1.0); N_FACT];
        for n in 1..N_FACT {
            inv_fact[n] = dd_div_small(inv_fact[n - 1], n as f64);
        }
        let signed = |j: usize, c: Dd| if j.is_multiple_of(2) { c } else { c.neg() };
        let sin_dd = std::array::from_fn(|j| signed(j, inv_fact[2 * j + 1]));
        let cos_dd = std::array::from_fn(|j| signed(j, inv_fact[2 * j]));
        let plain = |c: &Dd| Niv::from_iv(c.to_iv());
        SinCosTables {
            inv_fact,
            sin_tail: std::array::from_fn(|j| plain(&sin_dd[j])),
            cos_tail: std::array::from_fn(|j| plain(&cos_dd[j])),
            sin_dd,
            cos_dd,
            tau: Niv {
                lo: PIO2_TAU_LO,
                hi: PIO2_TAU_HI,
            },
        }
    })
}

/// A reduced argument: `x = k·π/2 + r` with the exact `r` in the set `r`, `|r| < 1.5 < π/2`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Reduced {
    pub(super) k: i64,
    pub(super) r: Dd,
    pub(super) side: Side,
}

/// Where the exact `x` lies relative to the multiple `k·π/2`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Side {
    /// `x > k·π/2` proved.
    Above,
    /// `x < k·π/2` proved.
    Below,
    /// Not decided (only when `x` is exactly, or extremely close to, `k·π/2`).
    Unknown,
}

/// Cody–Waite reduction of a double `x` with `|x| ≤ SIN_COS_MAX_ARG`:
/// `r = x − k·(P1 + P2 + P3 + P4 + τ)`, every product and sum split exactly ([`Dd`]).
///
/// # Soundness
/// `x − k·π/2 ∈ r` for the returned `k` (any integer `k` would be sound; the nearest one makes
/// `|r| ≤ π/4 + tiny`), and `|r| < 1.5` is checked, so `Above` proves
/// `k·π/2 < x < (k+1)·π/2` and `Below` proves `(k−1)·π/2 < x < k·π/2`. The error term stays
/// ~2⁻¹⁰⁰ relative to `x`, so the side is decided for every double in range except `x = 0`.
pub(super) fn reduce(x: f64) -> Option<Reduced> {
    if x.is_nan() || x.abs() > SIN_COS_MAX_ARG {
        return None;
    }
    let kf = (x * std::f64::consts::FRAC_2_PI).round();
    let mut r = Dd::point(x);
    if kf != 0.0 {
        r = r
            .sub(Dd::two_prod(kf, PIO2_P1))
            .sub(Dd::two_prod(kf, PIO2_P2))
            .sub(Dd::two_prod(kf, PIO2_P3))
            .sub(Dd::two_prod(kf, PIO2_P4));
        r.err = r.err.add(tables().tau.scale(-kf));
    }
    let ri = r.to_iv();
    if ri.is_empty() || ri.mag() >= 1.5 {
        return None; // never happens for the nearest k; stay sound regardless
    }
    let side = if ri.inf() > 0.0 {
        Side::Above
    } else if ri.sup() < 0.0 {
        Side::Below
    } else {
        Side::Unknown
    };
    Some(Reduced {
        k: kf as i64,
        r,
        side,
    })
}

/// An upper bound of `m^n / n!` for `m ≥ 0` (binary powering, every product rounded upward).
pub(super) fn lagrange_bound(m: f64, n: usize) -> f64 {
    let mut acc = tables().inv_fact[n].to_iv().sup();
    let mut base = m;
    let mut e = n;
    while e > 0 {
        if e & 1 == 1 {
            acc = up(acc * base);
        }
        base = up(base * base);
        e >>= 1;
    }
    acc
}

/// Enclosures of `(sin r, cos r)` for every exact `r` in the set `r` (meant for `|r| ≲ π/4`).
///
/// `sin r = r·(1 − r²/3! + r⁴/5! − …)` and `cos r = 1 − r²/2! + r⁴/4! − …` are truncated after
/// [`TAYLOR_TERMS`] terms and evaluated by Horner's rule, the first [`DD_TERMS`] terms in
/// [`Dd`], the tails (relative size below 3·10⁻⁸) in [`Niv`] interval arithmetic. Every
/// derivative of sin and cos is bounded by 1, so the Lagrange remainder of the polynomial of
/// degree `n − 1` is at most `|r|ⁿ/n!` (Tucker, "Validated Numerics", Princeton 2011, ch. 3–4);
/// it is added as `[−R, R]`.
pub(super) fn sin_cos_kernel(r: Dd) -> (Iv, Iv) {
    let t = tables();
    let n = TAYLOR_TERMS;
    // u = r² ≥ 0, so its plain enclosure may be cut at 0.
    let u = r.mul(r);
    let mut ui = u.err.add(Niv::point(u.hi));
    ui.lo = max2(ui.lo, 0.0);
    ui.hi = max2(ui.hi, 0.0);
    let rmag = up(r.hi.abs() + r.err.mag());

    let d = DD_TERMS;
    // sin r = r·S(u), S(u) = Σ_{j<n} (−1)^j u^j / (2j+1)!, by Horner: tail in Niv, head in Dd.
    let mut ts = t.sin_tail[n - 1];
    for j in (d..n - 1).rev() {
        ts = t.sin_tail[j].add(ts.mul_nonneg(ui));
    }
    let mut p = Dd::from_niv(ts);
    for j in (0..d).rev() {
        p = t.sin_dd[j].add(u.mul(p));
    }
    let mut s = r.mul(p);
    let rs = lagrange_bound(rmag, 2 * n + 1);
    s.err = s.err.add(Niv { lo: -rs, hi: rs });

    // cos r = C(u), C(u) = Σ_{j<n} (−1)^j u^j / (2j)!.
    let mut tc = t.cos_tail[n - 1];
    for j in (d..n - 1).rev() {
        tc = t.cos_tail[j].add(tc.mul_nonneg(ui));
    }
    let mut c = Dd::from_niv(tc);
    for j in (0..d).rev() {
        c = t.cos_dd[j].add(u.mul(c));
    }
    let rc = lagrange_bound(rmag, 2 * n);
    c.err = c.err.add(Niv { lo: -rc, hi: rc });

    (s.to_iv(), c.to_iv())
}

/// Below this magnitude [`sin_cos_tiny`] is used.
pub(super) const TINY_ARG: f64 = f64::from_bits(0x3e10_0000_0000_0000); // 2^-30

/// The tightest enclosures of `(sin x, cos x)` for a double `0 < |x| < 2⁻³⁰`.
///
/// For `0 < x`: `x − x³/6 < sin x < x` and `1 − x²/2 < cos x < 1` (alternating series with
/// decreasing terms). The gap below `x` is at least `max(2⁻⁵³x, 2⁻¹⁰⁷⁴) > x³/6`, and the gap
/// below 1 is `2⁻⁵³ > x²/2`, so `sin x ∈ [pred(x), x]` and `cos x ∈ [pred(1), 1]`; sin is odd.
pub(super) fn sin_cos_tiny(x: f64) -> (Iv, Iv) {
    let s = if x > 0.0 {
        (x.next_down(), x)
    } else {
        (x, x.next_up())
    };
    let s = Iv::try_from(s).unwrap_or(Interval::UNIT.0);
    let c = Iv::try_from((1.0f64.next_down(), 1.0)).unwrap_or(Interval::UNIT.0);
    (s, c)
}

/// `(sin x, cos x)` for a reduced point: the quadrant `k mod 4` applied to the kernel.
pub(super) fn sin_cos_reduced(red: &Reduced) -> (Iv, Iv) {
    let r = red.r;
    if red.k == 0 && r.err.lo == 0.0 && r.err.hi == 0.0 && r.hi != 0.0 && r.hi.abs() < TINY_ARG {
        return sin_cos_tiny(r.hi);
    }
    let (s, c) = sin_cos_kernel(r);
    match red.k.rem_euclid(4) {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

impl Interval {
    /// Rigorous enclosures of `(sin X, cos X) = ({sin x : x ∈ X}, {cos x : x ∈ X})`.
    ///
    /// # Method
    /// 1. Each endpoint `x` is reduced, `x = k·π/2 + r`, with a four-part Cody–Waite
    ///    representation of π/2 and error-free transformations, so `r` is known to ~2⁻¹⁰⁰
    ///    relative for `|x| ≤` [`SIN_COS_MAX_ARG`] (Muller, "Elementary Functions", ch. 11).
    /// 2. `sin r`, `cos r` are Taylor polynomials in double-plus-error arithmetic with a
    ///    rigorous Lagrange remainder (Tucker, "Validated Numerics", 2011), so a point argument
    ///    gets an enclosure one ulp wide (the tightest possible: `sin x`, `cos x` are irrational
    ///    for doubles `x ≠ 0`).
    /// 3. For a non-point `X = [a, b]`, the critical points of sin and cos are the multiples
    ///    `m·π/2`; which of them lie in `[a, b]` is decided from the signs of the reduced
    ///    endpoints (undecided ones are included). Between consecutive critical points both
    ///    functions are monotone, so the range is the hull of the endpoint enclosures and of the
    ///    extreme values `±1` at the included critical points. Four or more critical points (in
    ///    particular whenever `b − a ≥ 2π`) give `[−1, 1]`.
    /// 4. Every result is intersected with `[−1, 1]`.
    ///
    /// Unbounded, non-finite or too large (`|x| >` [`SIN_COS_MAX_ARG`]) arguments give
    /// `([−1, 1], [−1, 1])`; the empty interval gives empty results.
    ///
    /// # Soundness
    /// For every real `x ∈ X`, `sin x` lies in the first and `cos x` in the second result.
    pub fn sin_cos(self) -> (Self, Self) {
        if self.0.is_empty() {
            return (self, self);
        }
        let unit = (Self::UNIT, Self::UNIT);
        let (a, b) = (self.inf(), self.sup());
        if a == 0.0 && b == 0.0 {
            return (Interval::point(0.0), Interval::point(1.0));
        }
        let (Some(ra), Some(rb)) = (reduce(a), reduce(b)) else {
            return unit;
        };
        if a == b {
            let (s, c) = sin_cos_reduced(&ra);
            return (clamp_unit(s), clamp_unit(c));
        }
        // Smallest m with m·π/2 ≥ a and largest m with m·π/2 ≤ b (supersets when undecided).
        let m_min = if ra.side == Side::Above {
            ra.k + 1
        } else {
            ra.k
        };
        let m_max = if rb.side == Side::Below {
            rb.k - 1
        } else {
            rb.k
        };
        if m_max - m_min >= 3 {
            return unit;
        }
        let (sa, ca) = sin_cos_reduced(&ra);
        let (sb, cb) = sin_cos_reduced(&rb);
        let mut s = sa.convex_hull(sb);
        let mut c = ca.convex_hull(cb);
        let one = ipt(1.0);
        for m in m_min..=m_max {
            match m.rem_euclid(4) {
                0 => c = c.convex_hull(one),  // cos(2jπ) = 1
                1 => s = s.convex_hull(one),  // sin(π/2 + 2jπ) = 1
                2 => c = c.convex_hull(-one), // cos(π + 2jπ) = −1
                _ => s = s.convex_hull(-one), // sin(3π/2 + 2jπ) = −1
            }
        }
        (clamp_unit(s), clamp_unit(c))
    }

    /// `sin X`; see [`Interval::sin_cos`].
    pub fn sin(self) -> Self {
        self.sin_cos().0
    }

    /// `cos X`; see [`Interval::sin_cos`].
    pub fn cos(self) -> Self {
        self.sin_cos().1
    }
}

/// `x ∩ [−1, 1]` (sound for sin/cos enclosures: the true values lie in both).
pub(super) fn clamp_unit(x: Iv) -> Interval {
    let r = x.intersection(Interval::UNIT.0);
    if r.is_empty() {
        // Cannot happen for a true enclosure; stay sound regardless.
        Interval::UNIT
    } else {
        Interval(r)
    }
}
