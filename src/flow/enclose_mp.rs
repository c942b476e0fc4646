//! The extended-precision point enclosure: `H(m)` from a thin initial state, with the centre of
//! the Lohner set carried in multiprecision interval arithmetic ([`MpInterval`]).
//!
//! The Krawczyk box can never be tighter than about `|DH⁻¹|·width(H(m))`, and `DH⁻¹` amplifies a
//! width by up to about 50 on the walker. Proving the paper's twelve digits needs `H(m)` to about
//! 1e-14, which no double-precision integrator reaches: each step's rounding error of the state
//! (about 1e-16 relative) accumulates. For a *thin* initial set the set's own width is zero, so
//! only the rounding of the centre and the Taylor remainder enter, and both are removed by
//! carrying the centre in multiprecision and raising the Taylor order (ALGORITHMS.md §8).
//!
//! # Method
//!
//! Lohner's method (Lohner 1988; Nedialkov, Jackson & Corliss 1999, §4) with a split of the
//! precision between the parts of the set `x = c + B r`:
//!
//! * the **centre** `c` is a thin multiprecision vector;
//! * the **basis** `B` is an f64 matrix (the parallelepiped method, falling back to QR, exactly as
//!   in [`crate::flow::enclose`]);
//! * the **coefficients** `r` are f64 intervals. They only hold the accumulated rounding and
//!   remainder errors (about 1e-30 at 128 bits); an f64 interval encloses numbers that small with
//!   full relative accuracy, so nothing is lost by keeping them in double.
//!
//! One step of size `h` (steering values in *italics*: they never enter a claim):
//!
//! 1. *`h`* from the f64 series at the centre (Jorba & Zou 2005) with the higher order `p`;
//! 2. the a-priori box `Y` over `[0, h]` and the remainder coefficient `x_[p+1](Y)`, in f64
//!    intervals, by the a-priori test of [`crate::flow::enclose`] on the f64 hull of the set; the
//!    remainder `h^{p+1} x_[p+1](Y)` is tiny because `p` is high (interval evaluation over the
//!    wide `Y` overestimates the coefficient by a factor of 1e6–1e9 against its value at the
//!    centre at order 45, measured; the step tolerance `2^−bits` leaves it near 1e-31 anyway);
//! 3. `J_h`, the Jacobian of the Taylor polynomial over the set's hull, in f64 intervals (it only
//!    multiplies `r`);
//! 4. the increment `T_h(c) − c = Σ_{k≥1} x_[k](c) h^k` from the multiprecision series at the thin
//!    centre: its rounding errors are relative to the increment, at the working precision;
//! 5. the new centre *`c' = c + mid(increment)`*, the shift `(c − c') + increment + remainder`
//!    (multiprecision, then enclosed in f64: it is of the size of the errors), and
//!    `r' = (B'⁻¹ J_h B) r + B'⁻¹ shift` with *`B' = mid(J_h B)`* and a verified enclosure of
//!    `B'⁻¹`.
//!
//! **The section.** As in [`crate::flow::enclose`]: θ1 > 0 is proved over every step's `Y` before the
//! crossing; on the last step θ̇1 < 0 over the whole `Y` (so at most one zero) and θ1 > 0 at its
//! start, θ1 < 0 at its end (so exactly one). The crossing time is `τ = s̃ − θ1(s̃)/θ̇1(ξ)` and `H`
//! is evaluated in the affine form `H_j ∈ (x_j(s̃) − ρ_j x_0(s̃)) + (A_j − ρ_j A_0) r`,
//! `ρ_j ∈ ẋ_j(Y)/θ̇1(Y)` (CAPD's affine section; Kapela, Wilczak & Zgliczyński 2022). `ρ` is only an
//! f64 enclosure over the wide `Y`, so the point *`s̃`* is found by Newton's method in
//! multiprecision on the centre's θ1 polynomial: `θ1(s̃)` is then of the order of the working
//! precision's unit roundoff and the width of `ρ` hardly enters `H`.
//!
//! # Measured (the paper's case at the f64 root, one core of the 2-core test machine)
//!
//! | bits | order | steps | width of `H(m)` | time |
//! | --- | --- | --- | --- | --- |
//! | 53 (double, [`crate::flow::enclose`]) | 20 | 78 | 3.9e-13, 4.4e-12 | 0.45 s |
//! | 128 | 45 | 66 | 1.5e-29, 1.7e-28 | 2.0 s |
//! | 192 | 67 | 66 | 5.6e-44, 6.3e-43 | 4.4 s |
//! | 256 | 89 | 67 | 2.6e-58, 2.9e-57 | 7.4 s |
//!
//! Most of the time (over 80%, profiled) goes to the f64 interval series at the high order: the
//! dual-interval series over the hull for `J_h` and the a-priori iterations. The multiprecision
//! series at the centre takes about an eighth.
//!
//! # Soundness
//! Every number that enters the returned enclosures is computed in outward-rounded interval
//! arithmetic (multiprecision or f64) from parameter enclosures of the decimal inputs. The centre
//! `c`, the basis `B`, the step sizes, the crossing point `s̃` and the approximate inverse inside the
//! verified inverse only steer: each enclosure is proved for whatever values they took. Conversions
//! between the two interval types are outward (f64 → multiprecision is exact at ≥ 53 bits).
//! A failed proof is an [`EncloseError`].

use crate::arith::interval::Interval as I;
use crate::arith::mp_interval::{self, MpInterval};
use crate::arith::scalar::Scalar;
use crate::flow::dynamics::{Dynamics, Walker};
use crate::flow::enclose::{
    first_root_theta1, imat_fmat, imat_ivec, imat_mid, imat_mul, ivec_add, pow_interval, scale,
    APriori, EncloseError, EncloseSettings, FlowEncloser, HullSeries, IMat, IVec, Wrapping,
};
use crate::flow::step::jorba_zou_step;
use crate::flow::taylor::StateSeries;
use crate::models::gomes_ruina::params::ParamFile;
use crate::models::gomes_ruina::{self as model, Params};
use nalgebra::Matrix6;
use num_traits::Zero;

/// A multiprecision interval vector of the state.
pub type MpVec = [MpInterval; 6];

/// Settings of the extended-precision point enclosure (they steer only).
#[derive(Clone, Debug, PartialEq)]
pub struct MpSettings {
    /// Working precision in bits.
    pub bits: u32,
    /// Taylor order `p`.
    pub order: usize,
    /// Jorba–Zou tolerance for the step size.
    pub step_tolerance: f64,
    /// Give up after this many steps.
    pub max_steps: usize,
    /// Give up after this time.
    pub t_max: f64,
    /// Fall back from the parallelepiped basis to QR when `cond(B')` exceeds this.
    pub max_condition: f64,
}

impl MpSettings {
    /// Settings for `bits` of working precision: the unit roundoff `u = 2^−bits`, the order
    /// `p ≈ −ln(u)/2` (Jorba & Zou 2005, §3.2) and the step tolerance `u`.
    pub fn for_precision(bits: u32) -> Self {
        let bits = bits.clamp(53, mp_interval::MAX_PRECISION);
        let ln_u = -(bits as f64) * std::f64::consts::LN_2;
        let order = ((-ln_u / 2.0).ceil() as usize).clamp(20, 120);
        MpSettings {
            bits,
            order,
            step_tolerance: (ln_u.exp()).max(1e-300),
            max_steps: 4000,
            t_max: 20.0,
            max_condition: 1e8,
        }
    }

    /// These settings with the Taylor order `order` (0 keeps the automatic one).
    pub fn with_order(mut self, order: usize) -> Self {
        if order > 0 {
            self.order = order;
        }
        self
    }
}

/// A record of one step, for diagnostics.
#[derive(Clone, Debug)]
pub struct MpStepRecord {
    /// Approximate start time.
    pub t: f64,
    /// Step size.
    pub h: f64,
    /// Largest width of the hull of `B r` at the step's start (the set's spread around `c`).
    pub width: f64,
    /// Largest magnitude of the rigorous remainder `h^{p+1} x_[p+1](Y)`.
    pub remainder: f64,
    /// Largest magnitude of `h^{p+1} x_[p+1](c)` at the centre (what the remainder would be
    /// without the overestimation over `Y`).
    pub remainder_at_centre: f64,
}

/// The extended-precision enclosure of the shooting map at a point.
#[derive(Clone, Debug)]
pub struct PointEnclosureMp {
    /// `H = (x_1, x_2)` at the crossing, in multiprecision.
    pub h: [MpInterval; 2],
    /// The crossing time.
    pub crossing_time: MpInterval,
    /// The state at the crossing (`x_0 = 0` exactly).
    pub state_at_section: MpVec,
    /// `ẋ_0` over the last step's a-priori box (certainly negative).
    pub transversal_rate: I,
    /// The smallest lower bound of `x_0` over the steps before the crossing step (certainly > 0).
    pub theta1_min_before: f64,
    /// Energy at the start and at the section, for systems that have one.
    pub energy_initial: Option<MpInterval>,
    pub energy_at_section: Option<MpInterval>,
    pub steps: Vec<MpStepRecord>,
    pub order: usize,
    /// Working precision in bits.
    pub bits: u32,
}

impl PointEnclosureMp {
    /// `H` rounded outward to f64 intervals.
    pub fn h_f64(&self) -> [I; 2] {
        [mp_to_interval(&self.h[0]), mp_to_interval(&self.h[1])]
    }

    /// The crossing time rounded outward to an f64 interval.
    pub fn crossing_time_f64(&self) -> I {
        mp_to_interval(&self.crossing_time)
    }

    /// Upper bounds of the widths of `H`.
    pub fn h_width(&self) -> [f64; 2] {
        [self.h[0].width_f64(), self.h[1].width_f64()]
    }
}

/// An outward f64 enclosure of a multiprecision interval (the entire line if it has none).
pub fn mp_to_interval(x: &MpInterval) -> I {
    let (lo, hi) = x.to_f64_outward();
    if lo.is_finite() && hi.is_finite() {
        I::new(lo, hi).unwrap_or_else(I::entire)
    } else {
        I::entire()
    }
}

/// The multiprecision interval of an f64 interval (exact at ≥ 53 bits, outward below).
pub fn interval_to_mp(x: I) -> MpInterval {
    MpInterval::from_f64_interval(x.inf(), x.sup())
}

/// The model parameters as multiprecision enclosures of the decimals written (ranges as their
/// hulls), at `bits` of precision.
///
/// # Soundness
/// Each enclosure contains the exact decimal value: the parameters of the proof are the ones
/// written, not their nearest binary numbers.
pub fn params_mp(pf: &ParamFile, bits: u32) -> Params<MpInterval> {
    mp_interval::with_precision(bits, || {
        pf.model.map(|v| {
            let lo = MpInterval::from_decimal(&v.lo.text).expect("validated at parse time");
            let hi = MpInterval::from_decimal(&v.hi.text).expect("validated at parse time");
            lo.hull(&hi)
        })
    })
}

/// The Lohner set `c + B r` with a multiprecision centre.
#[derive(Clone, Debug)]
struct MpSet {
    /// Thin.
    c: MpVec,
    b: Matrix6<f64>,
    r: IVec,
}

impl MpSet {
    fn from_box(x0: &MpVec) -> Self {
        let c: MpVec = std::array::from_fn(|i| x0[i].mid());
        let r = std::array::from_fn(|i| mp_to_interval(&(x0[i].clone() - c[i].clone())));
        MpSet {
            c,
            b: Matrix6::identity(),
            r,
        }
    }

    /// `B r` in f64 intervals.
    fn spread(&self) -> IVec {
        std::array::from_fn(|i| {
            let mut s = I::zero();
            for j in 0..6 {
                s += I::point(self.b[(i, j)]) * self.r[j];
            }
            s
        })
    }

    /// The f64 interval hull of the set.
    /// The set's hull, joined with its centre: the Taylor polynomial is taken at the centre, so
    /// the a-priori enclosure must cover the solution from it even if rounding left `0 ∉ r`.
    fn hull(&self) -> IVec {
        let d = self.spread();
        std::array::from_fn(|i| {
            let c = mp_to_interval(&self.c[i]);
            (c + d[i]).hull(c)
        })
    }

    fn centre_f64(&self) -> [f64; 6] {
        std::array::from_fn(|i| self.c[i].mid_f64())
    }
}

/// `Σ_k a_ik r_k` for row `i`, in f64 intervals.
fn row_times(a: &IMat, r: &IVec, i: usize) -> I {
    let mut acc = I::zero();
    for k in 0..6 {
        acc += a[i][k] * r[k];
    }
    acc
}

/// Why a crossing step was not taken.
enum Fallback {
    Shorten,
    Fail(EncloseError),
}

/// The parts of the affine enclosure at time `s`: `x(s) ∈ c + inc + rem + A r`.
struct Affine {
    /// `T_s(c) − c`, multiprecision.
    inc: MpVec,
    /// `s^{p+1} x_[p+1](Y)`, f64 intervals.
    rem: IVec,
    /// `J_s B`.
    a: IMat,
}

/// The extended-precision validated integrator for one parameter enclosure.
pub struct MpEncloser<'a, D: Dynamics = Walker> {
    fe: FlowEncloser<'a, D>,
    params_mp: &'a Params<MpInterval>,
    settings: MpSettings,
}

impl<'a> MpEncloser<'a, Walker> {
    /// Prepare for the walker. `params` and `params_mp` must both enclose the model's parameters
    /// (each is used where its precision is needed; both must be valid enclosures).
    pub fn new(
        params: &'a Params<I>,
        params_mp: &'a Params<MpInterval>,
        settings: MpSettings,
    ) -> Self {
        Self::with_dynamics(Walker::new(), params, params_mp, settings)
    }

    /// Enclose the walker's shooting map at the point `m = (a, w)` (doubles, exact).
    ///
    /// # Soundness
    /// On success, for every parameter value in both parameter enclosures: the solution from the
    /// symmetric state at `m` reaches θ1 = 0 for the first time at a time in `crossing_time`,
    /// θ̇1 < 0 there, and `H(m) ∈ h`.
    ///
    /// # Errors
    /// Any failed a-priori, first-crossing, transversality or existence proof.
    pub fn enclose_point(
        &self,
        m: [f64; 2],
        progress: impl FnMut(f64),
    ) -> Result<PointEnclosureMp, EncloseError> {
        mp_interval::with_precision(self.settings.bits, || {
            let x0 = model::symmetric_initial_state(
                MpInterval::from_exact(m[0]),
                MpInterval::from_exact(m[1]),
            );
            self.run(&x0, progress)
        })
    }

    /// Enclose the walker's shooting map over the narrow multiprecision box `a × w` (for example
    /// the exact enclosures of decimal texts), with the same guarantees as
    /// [`MpEncloser::enclose_point`] for every `(a, w)` in it.
    ///
    /// # Errors
    /// As [`MpEncloser::enclose_point`].
    pub fn enclose_box(
        &self,
        a: &MpInterval,
        w: &MpInterval,
        progress: impl FnMut(f64),
    ) -> Result<PointEnclosureMp, EncloseError> {
        mp_interval::with_precision(self.settings.bits, || {
            let x0 = model::symmetric_initial_state(a.clone(), w.clone());
            self.run(&x0, progress)
        })
    }

    /// A non-rigorous multiprecision value of `H(m)`, for steering only (a Newton step on the
    /// point `m` before the rigorous run): the centre's series without enclosures of the
    /// remainder or of the set. `None` if the section is not reached.
    pub fn approximate_point(&self, m: [f64; 2]) -> Option<[f64; 2]> {
        mp_interval::with_precision(self.settings.bits, || {
            let x0 = model::symmetric_initial_state(
                MpInterval::from_exact(m[0]),
                MpInterval::from_exact(m[1]),
            );
            self.approximate(&x0)
        })
    }
}

impl<'a, D: Dynamics> MpEncloser<'a, D> {
    /// Prepare for any [`Dynamics`].
    pub fn with_dynamics(
        dynamics: D,
        params: &'a Params<I>,
        params_mp: &'a Params<MpInterval>,
        settings: MpSettings,
    ) -> Self {
        let f64_settings = EncloseSettings {
            order: settings.order,
            // The Jacobian multiplies the set's radius (~1e-29): a modest order is plenty.
            jacobian_order: settings.order.min(16),
            point_jacobian_order: settings.order.min(16),
            split_jacobian_order: None,
            step_tolerance: settings.step_tolerance,
            max_steps: settings.max_steps,
            t_max: settings.t_max,
            wrapping: Wrapping::Parallelepiped,
            max_condition: settings.max_condition,
        };
        MpEncloser {
            fe: FlowEncloser::with_dynamics(dynamics, params, f64_settings),
            params_mp,
            settings,
        }
    }

    /// The settings.
    pub fn settings(&self) -> &MpSettings {
        &self.settings
    }

    /// Enclose the flow from the (narrow) multiprecision box `x0` to the section `x_0 = 0`
    /// (decreasing), with `H = (x_1, x_2)` there.
    ///
    /// # Soundness
    /// On success, for every initial state in `x0` and every parameter value in the parameter
    /// enclosures: the solution reaches the section for the first time at a time in
    /// `crossing_time`, with `ẋ_0 < 0` there, and `H ∈ h`.
    ///
    /// # Errors
    /// Any failed a-priori, first-crossing, transversality or existence proof.
    pub fn enclose_section(
        &self,
        x0: &MpVec,
        progress: impl FnMut(f64),
    ) -> Result<PointEnclosureMp, EncloseError> {
        mp_interval::with_precision(self.settings.bits, || self.run(x0, progress))
    }

    fn run(
        &self,
        x0: &MpVec,
        mut progress: impl FnMut(f64),
    ) -> Result<PointEnclosureMp, EncloseError> {
        let p = self.settings.order;
        let energy_initial = self.fe.ws.energy(self.params_mp, x0);
        let mut set = MpSet::from_box(x0);
        if !crate::flow::enclose::finite(&set.r) {
            return Err(EncloseError::BlowUp { t: 0.0 });
        }
        let mut t = MpInterval::zero();
        let mut steps: Vec<MpStepRecord> = Vec::new();
        let mut theta1_min_before = f64::INFINITY;
        loop {
            let t_f = t.mid_f64();
            if steps.len() >= self.settings.max_steps {
                return Err(EncloseError::TooManySteps {
                    max_steps: self.settings.max_steps,
                });
            }
            if t_f > self.settings.t_max {
                return Err(EncloseError::SectionNotReached {
                    t_max: self.settings.t_max,
                });
            }
            progress(t_f);
            let hull = set.hull();
            if !crate::flow::enclose::finite(&hull) {
                return Err(EncloseError::BlowUp { t: t_f });
            }
            let s64 = self.fe.ws.series(&self.fe.params_mid, &set.centre_f64(), p);
            let mut h = jorba_zou_step(&s64, p, self.settings.step_tolerance);
            if !(h.is_finite() && h > 0.0) {
                return Err(EncloseError::BlowUp { t: t_f });
            }
            // The multiprecision series at the thin centre (without its constant term) and,
            // away from the section, the f64 interval series over the hull with the a-priori
            // box, on two threads (the working precision is per thread).
            let crossing = first_root_theta1(&s64, p, h * 1.02);
            let bits = self.settings.bits;
            let (inc, early) = if crossing.is_some() {
                (self.increment_series(&set.c), None)
            } else {
                let (inc, early) = rayon::join(
                    || mp_interval::with_precision(bits, || self.increment_series(&set.c)),
                    || self.apriori_step(&hull, h, t_f),
                );
                (inc, Some(early))
            };
            if let Some(s_cross) = crossing {
                match self.crossing_step(
                    &set,
                    &inc,
                    &t,
                    s_cross,
                    theta1_min_before,
                    &mut steps,
                    &energy_initial,
                ) {
                    Ok(e) => return Ok(e),
                    Err(Fallback::Shorten) if s_cross > 1e-3 => h = 0.5 * s_cross,
                    Err(Fallback::Shorten) => {
                        return Err(EncloseError::CrossingNotSeparated {
                            t: t_f + s_cross,
                            reason: "the crossing step could not be proved even when short".into(),
                        })
                    }
                    Err(Fallback::Fail(e)) => return Err(e),
                }
            }
            let (over_set, ap, h) = match early {
                Some(done) => done?,
                None => self.apriori_step(&hull, h, t_f)?,
            };
            theta1_min_before = theta1_min_before.min(ap.y[0].inf());
            let h_mp = MpInterval::from_exact(h);
            let aff = self.affine(&set, &inc, &over_set, &ap, &h_mp);
            steps.push(self.record(t_f, h, &set, &inc, &aff));
            set = self.advance(&set, &aff)?;
            t = t + h_mp;
        }
    }

    /// The centre's trajectory to the section in multiprecision, without any enclosure
    /// (steering only): `H ≈ (x_1, x_2)` at the refined crossing point.
    fn approximate(&self, x0: &MpVec) -> Option<[f64; 2]> {
        let p = self.settings.order;
        let mut c: MpVec = std::array::from_fn(|i| x0[i].mid());
        let mut t = 0.0;
        for _ in 0..self.settings.max_steps {
            if t > self.settings.t_max {
                return None;
            }
            let centre: [f64; 6] = std::array::from_fn(|i| c[i].mid_f64());
            let s64 = self.fe.ws.series(&self.fe.params_mid, &centre, p);
            let h = jorba_zou_step(&s64, p, self.settings.step_tolerance);
            if !(h.is_finite() && h > 0.0) {
                return None;
            }
            let inc = self.increment_series(&c);
            if let Some(s_cross) = first_root_theta1(&s64, p, h * 1.02) {
                let s = self.refine_crossing(&c[0], &inc, s_cross, 2.0 * h);
                let x = inc.eval(&s, p);
                let hv = [
                    (c[1].clone() + x[1].clone()).mid_f64(),
                    (c[2].clone() + x[2].clone()).mid_f64(),
                ];
                return hv.iter().all(|v| v.is_finite()).then_some(hv);
            }
            let x = inc.eval(&MpInterval::from_exact(h), p);
            c = std::array::from_fn(|i| (c[i].clone() + x[i].mid()).mid());
            t += h;
        }
        None
    }

    /// The f64 interval series over the set's hull and an a-priori box over `[0, h]` in which
    /// θ1 is certainly positive, halving `h` until one is found; with the step size taken.
    fn apriori_step(
        &self,
        hull: &IVec,
        mut h: f64,
        t_f: f64,
    ) -> Result<(HullSeries, APriori, f64), EncloseError> {
        let over_set = self.fe.hull_series(hull, false);
        let mut attempt = 0;
        loop {
            if let Some(ap) = self.fe.apriori(&over_set, h) {
                if ap.y[0].is_certainly_positive() {
                    return Ok((over_set, ap, h));
                }
            }
            attempt += 1;
            h *= 0.5;
            if attempt > 12 {
                let y = self
                    .fe
                    .apriori(&over_set, h)
                    .map(|a| a.y[0])
                    .unwrap_or_else(I::entire);
                if !y.is_certainly_positive() && y.inf().is_finite() {
                    return Err(EncloseError::EarlierCrossingNotExcluded { t: t_f, theta1: y });
                }
                return Err(EncloseError::APrioriFailed { t: t_f, h });
            }
        }
    }

    /// `x_[k](c)` for `k = 1..=p+1` in multiprecision, with the constant term zeroed.
    fn increment_series(&self, c: &MpVec) -> StateSeries<MpInterval> {
        let mut s = self.fe.ws.series(self.params_mp, c, self.settings.order);
        s.coef[0] = std::array::from_fn(|_| MpInterval::zero());
        s
    }

    fn record(
        &self,
        t: f64,
        h: f64,
        set: &MpSet,
        inc: &StateSeries<MpInterval>,
        aff: &Affine,
    ) -> MpStepRecord {
        let p = self.settings.order;
        let spread = set.spread();
        let hp1 = pow_interval(I::point(h), p + 1).sup();
        MpStepRecord {
            t,
            h,
            width: spread.iter().map(|x| x.wid()).fold(0.0, f64::max),
            remainder: aff.rem.iter().map(|x| x.mag()).fold(0.0, f64::max),
            remainder_at_centre: inc.coef[p + 1]
                .iter()
                .map(|x| x.mag() * hp1)
                .fold(0.0, f64::max),
        }
    }

    /// The affine enclosure at the (thin) time `s ∈ [0, h]` of a proved a-priori step with
    /// remainder coefficient `z`.
    fn affine(
        &self,
        set: &MpSet,
        inc: &StateSeries<MpInterval>,
        over_set: &HullSeries,
        ap: &APriori,
        s: &MpInterval,
    ) -> Affine {
        let p = self.settings.order;
        let s_f = mp_to_interval(s);
        let incv = inc.eval(s, p);
        let rem = scale(&ap.z, pow_interval(s_f, p + 1));
        let js = self.fe.jacobian_at(over_set, ap, s_f);
        Affine {
            inc: incv,
            rem,
            a: imat_fmat(&js, &set.b),
        }
    }

    /// The Lohner step: `c' = c + mid(inc)`, `r' = (B'⁻¹ A) r + B'⁻¹ ((c − c') + inc + rem)`.
    fn advance(&self, set: &MpSet, aff: &Affine) -> Result<MpSet, EncloseError> {
        let c_new: MpVec = std::array::from_fn(|i| (set.c[i].clone() + aff.inc[i].mid()).mid());
        let shift: IVec = std::array::from_fn(|i| {
            let d = (set.c[i].clone() - c_new[i].clone()) + aff.inc[i].clone();
            mp_to_interval(&d) + aff.rem[i]
        });
        let a_mid = imat_mid(&aff.a);
        let (b_new, binv) = self.fe.new_basis(&a_mid, &set.r);
        let ba = imat_mul(&binv, &aff.a);
        let r_new = ivec_add(&imat_ivec(&ba, &set.r), &imat_ivec(&binv, &shift));
        Ok(MpSet {
            c: c_new,
            b: b_new,
            r: r_new,
        })
    }

    /// A point `s̃ ∈ (0, h_max)` where the centre's θ1 polynomial is (nearly) zero, by Newton's
    /// method in multiprecision from the f64 estimate (steering only).
    fn refine_crossing(
        &self,
        c0: &MpInterval,
        inc: &StateSeries<MpInterval>,
        s_f64: f64,
        h_max: f64,
    ) -> MpInterval {
        let p = self.settings.order;
        let coef: Vec<MpInterval> = (0..=p)
            .map(|k| {
                if k == 0 {
                    c0.mid()
                } else {
                    inc.coef[k][0].mid()
                }
            })
            .collect();
        let mut s = MpInterval::from_exact(s_f64);
        for _ in 0..12 {
            let mut v = coef[p].clone();
            let mut d = MpInterval::zero();
            for k in (0..p).rev() {
                d = d * s.clone() + v.clone();
                v = v * s.clone() + coef[k].clone();
            }
            if !d.is_certainly_negative() {
                break;
            }
            let next = (s.clone() - (v / d)).mid();
            let nf = next.mid_f64();
            if !(nf > 0.0 && nf < h_max) {
                break;
            }
            if next == s {
                break;
            }
            s = next;
        }
        s
    }

    /// Try to prove the crossing within a step of the centre's predicted crossing offset
    /// `s_cross`, and enclose `H` there.
    #[allow(clippy::too_many_arguments)]
    fn crossing_step(
        &self,
        set: &MpSet,
        inc: &StateSeries<MpInterval>,
        t: &MpInterval,
        s_cross: f64,
        theta1_min_before: f64,
        steps: &mut Vec<MpStepRecord>,
        energy_initial: &Option<MpInterval>,
    ) -> Result<PointEnclosureMp, Fallback> {
        let t_f = t.mid_f64();
        let hull = set.hull();
        if !hull[0].is_certainly_positive() {
            return Err(Fallback::Fail(EncloseError::CrossingNotSeparated {
                t: t_f,
                reason: format!(
                    "θ1 ∈ {} is not certainly positive at the start of the crossing step",
                    hull[0]
                ),
            }));
        }
        let over_set = self.fe.hull_series(&hull, false);
        let rate = self.fe.ws.vector_field(self.fe.params, &hull)[0]
            .mid()
            .abs()
            .max(1e-300);
        let margin = (1e-6 * (1.0 + s_cross)).max(8.0 * hull[0].wid() / rate);
        let h_y = s_cross + margin;
        let ap = self.fe.apriori(&over_set, h_y).ok_or(Fallback::Shorten)?;
        let f_y = self.fe.ws.vector_field(self.fe.params, &ap.y);
        let u1 = f_y[0];
        if !u1.is_certainly_negative() {
            if s_cross > 1e-3 {
                return Err(Fallback::Shorten);
            }
            return Err(Fallback::Fail(EncloseError::Grazing {
                t: t_f + s_cross,
                rate: u1,
            }));
        }
        // θ1 < 0 at the end of [0, h_y] over the whole set: a crossing exists.
        let end = self.affine(set, inc, &over_set, &ap, &MpInterval::from_exact(h_y));
        let theta1_end = set.c[0].clone()
            + end.inc[0].clone()
            + interval_to_mp(end.rem[0] + row_times(&end.a, &set.r, 0));
        if !theta1_end.is_certainly_negative() {
            return Err(Fallback::Fail(EncloseError::CrossingNotSeparated {
                t: t_f + h_y,
                reason: format!(
                    "θ1 ∈ {theta1_end} at the end of the crossing step is not certainly negative"
                ),
            }));
        }
        let s_t = self.refine_crossing(&set.c[0], inc, s_cross, h_y);
        let at = self.affine(set, inc, &over_set, &ap, &s_t);
        steps.push(self.record(t_f, h_y, set, inc, &at));
        // x(s̃) ∈ xs + A r, with xs = c + inc + rem in multiprecision.
        let xs: MpVec = std::array::from_fn(|i| {
            set.c[i].clone() + at.inc[i].clone() + interval_to_mp(at.rem[i])
        });
        let theta1_s = xs[0].clone() + interval_to_mp(row_times(&at.a, &set.r, 0));
        let h_of = |j: usize| -> MpInterval {
            let rho = f_y[j] / u1;
            let mut lin = I::zero();
            for k in 0..6 {
                lin += (at.a[j][k] - rho * at.a[0][k]) * set.r[k];
            }
            xs[j].clone() - interval_to_mp(rho) * xs[0].clone() + interval_to_mp(lin)
        };
        let h1 = h_of(1);
        let h2 = h_of(2);
        // τ − t_k = s̃ − θ1(s̃)/θ̇1(ξ), within [0, h_y].
        let u1_mp = interval_to_mp(u1);
        let window = MpInterval::from_f64_interval(0.0, h_y);
        let offset = (s_t.clone() - theta1_s / u1_mp)
            .intersect(&window)
            .ok_or(Fallback::Fail(EncloseError::CrossingNotSeparated {
                t: t_f + s_cross,
                reason: "the crossing-time enclosure is empty".into(),
            }))?;
        let crossing_time = t.clone() + offset.clone();
        // The state over the crossing times: x(τ) ∈ x(s̃) + (τ − s̃) f(Y).
        let dt = offset - s_t;
        let mut x_tau: MpVec = std::array::from_fn(|i| {
            xs[i].clone()
                + interval_to_mp(row_times(&at.a, &set.r, i))
                + dt.clone() * interval_to_mp(f_y[i])
        });
        x_tau[0] = MpInterval::zero();
        let disjoint = || {
            Fallback::Fail(EncloseError::CrossingNotSeparated {
                t: t_f + s_cross,
                reason: "the two enclosures of the state at the section are disjoint".into(),
            })
        };
        x_tau[1] = x_tau[1].intersect(&h1).ok_or_else(disjoint)?;
        x_tau[2] = x_tau[2].intersect(&h2).ok_or_else(disjoint)?;
        let energy_at_section = self.fe.ws.energy(self.params_mp, &x_tau);
        Ok(PointEnclosureMp {
            h: [h1, h2],
            crossing_time,
            state_at_section: x_tau,
            transversal_rate: u1,
            theta1_min_before: theta1_min_before.min(hull[0].inf()),
            energy_initial: energy_initial.clone(),
            energy_at_section,
            steps: std::mem::take(steps),
            order: self.settings.order,
            bits: self.settings.bits,
        })
    }
}

/// Enclose the walker's shooting map at the point `m` in extended precision: the library entry
/// point. `params` and `params_mp` enclose the same parameters (see [`params_mp`]).
///
/// # Errors
/// As [`MpEncloser::enclose_point`].
pub fn enclose_point_mp(
    params: &Params<I>,
    params_mp: &Params<MpInterval>,
    m: [f64; 2],
    settings: &MpSettings,
    progress: impl FnMut(f64),
) -> Result<PointEnclosureMp, EncloseError> {
    MpEncloser::new(params, params_mp, settings.clone()).enclose_point(m, progress)
}
