//! The certifier: from a parameter file to a theorem.
//!
//! 1. **Steer** (f64): Newton on H from the guess gives a point `m` near the root and
//!    `C ≈ DH(m)⁻¹`.
//! 2. **Point enclosure**: `H(m)` from the thin initial state, as tight as possible: in double
//!    ([`crate::flow::enclose`]), or with `--precision BITS` in multiprecision
//!    ([`crate::flow::enclose_mp`], after one steering Newton step on `m` in multiprecision), which
//!    makes the tight box small enough to prove the paper's twelve digits.
//! 3. **Tight box**: `X = hull(m, m − C·H(m))`, inflated a little and shaped by `C·H(m)`
//!    (its width is limited by the width of `H(m)`); `DH(X)` from the C¹ run over `X`; Krawczyk.
//! 4. **Isolating box**: a larger box, sized from the measured contraction, in which uniqueness
//!    is also proved by Krawczyk.
//! 5. **Conditions** over the tight box: the paper's (lift-off acceleration > 0, a transversal
//!    first crossing, the half-period enclosure) and, separately, unilateral contact.
//!
//! # The theorem a certificate asserts
//! For the parameters enclosed as written (decimal inputs enclosed exactly): the shooting map
//! `H` has exactly one zero in `X`; for every point of `X` the first crossing of θ1 = 0 is
//! transversal and happens at a time in the stated interval; and the lift-off acceleration is
//! positive on all of `X`. Separately, the stance normal force over the half step either has a
//! positive lower bound (unilateral contact holds), or is certainly negative somewhere (it fails:
//! the ground must pull), or neither is proved.

use crate::arith::interval::Interval as I;
use crate::arith::mp_interval::MpInterval;
use crate::flow::enclose::{EncloseError, EncloseSettings, FlowEncloser, MapEnclosure};
use crate::flow::enclose_mp::{self, MpEncloser, MpSettings};
use crate::flow::taylor::WalkerSeries;
use crate::models::gomes_ruina::params::ParamFile;
use crate::models::gomes_ruina::{self as model, Params};
use crate::prove::krawczyk::{self, KrawczykOutcome};
use crate::studies::search::{self, SearchError, TaylorControl};
use num_bigint::BigInt;
use std::time::Instant;
use thiserror::Error;

/// The working precision of the steering Newton step on `m` before an extended-precision run:
/// about 1e-24 relative, far below a double's rounding of `m`, which limits the tight box.
const STEERING_BITS: u32 = 80;

/// Why certification could not even be attempted to the end.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CertifyError {
    #[error("the f64 search found no root to certify: {0}")]
    Search(#[from] SearchError),
    #[error("the point enclosure of H(m) failed: {0}")]
    PointEnclosure(EncloseError),
    #[error("the C¹ enclosure over the box failed: {0}")]
    BoxEnclosure(EncloseError),
    #[error("DH(m) is singular: no preconditioner")]
    SingularJacobian,
    #[error("the two enclosures of the half period are disjoint (one of them is wrong)")]
    DisjointHalfPeriod,
}

/// A three-valued verdict on a condition: proved to hold, proved to fail, or neither. A boolean
/// cannot tell a proved failure from an undecided one.
///
/// For unilateral contact (a push-only floor): `Holds` is a positive lower bound of the normal
/// force over every step enclosure, `Violated` a normal force certainly negative somewhere (the
/// ground must pull). For the paper's conditions (admissibility): `Holds` is a certainly
/// positive lift-off acceleration with a transversal first crossing, `Violated` a lift-off
/// acceleration certainly not positive.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    Holds,
    Violated,
    Undecided,
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Verdict::Holds => "holds",
            Verdict::Violated => "violated",
            Verdict::Undecided => "undecided",
        })
    }
}

/// Where the swing foot was proved below the ground (scuffing).
#[derive(Clone, Debug, PartialEq)]
pub struct ScuffWitness {
    /// A time interval over which the swing-foot height is certainly negative (a whole step,
    /// or a step's start).
    pub time: I,
    /// The height's enclosure there (`sup < 0`).
    pub height: I,
}

/// Where the normal force was proved negative.
#[derive(Clone, Debug, PartialEq)]
pub struct PullWitness {
    /// The time interval (a step) over which it is certainly negative.
    pub time: I,
    /// The force's enclosure there.
    pub force: I,
}

/// The certified gait conditions.
#[derive(Clone, Debug)]
pub struct Conditions {
    pub lift_off_acceleration: I,
    pub lift_off_positive: bool,
    pub half_period: I,
    pub transversal_rate: I,
    pub transversal: bool,
    /// Smallest lower bound of θ1 over the steps before the crossing step.
    pub theta1_min_before: f64,
    pub first_crossing: bool,
    pub unilateral: Verdict,
    pub stance_normal_force_min: [f64; 2],
    pub pull: Option<PullWitness>,
    /// `max |F_x/F_y|` upper bound, when unilateral contact holds.
    pub friction_ratio_max: Option<f64>,
    /// Whether the swing foot stays above the ground over the half step: `Violated` with a
    /// witness where it is certainly below (scuffing, which the paper ignores), else
    /// `Undecided` (the midstance double zero of the height is not handled, so `Holds` is never
    /// claimed).
    pub clearance: Verdict,
    pub scuff: Option<ScuffWitness>,
    /// An enclosure of the minimum swing-foot height over the half step: below, the least
    /// lower bound over the steps' a-priori boxes; above, the least upper bound at a step's start
    /// or over a step (any enclosure of the height at some time bounds the minimum from above).
    pub swing_height_min: [f64; 2],
    pub energy_initial: I,
    pub energy_at_section: I,
    pub energy_conserved: bool,
}

impl Conditions {
    /// The paper's own conditions.
    pub fn admissible(&self) -> bool {
        self.lift_off_positive && self.transversal && self.first_crossing
    }

    /// Which of the paper's conditions is not proved, for a message (empty when all are).
    pub fn admissibility_gap(&self) -> String {
        let mut gaps = Vec::new();
        if !self.lift_off_positive {
            gaps.push("lift-off acceleration not certainly positive");
        }
        if !self.transversal {
            gaps.push("crossing not certainly transversal");
        }
        if !self.first_crossing {
            gaps.push("first crossing not proved");
        }
        gaps.join("; ")
    }

    /// The paper's conditions as a verdict: `Violated` only when the lift-off acceleration is
    /// certainly not positive (a proved failure), `Undecided` when nothing is proved.
    pub fn admissibility(&self) -> Verdict {
        if self.admissible() {
            Verdict::Holds
        } else if self.lift_off_acceleration.sup() <= 0.0 {
            Verdict::Violated
        } else {
            Verdict::Undecided
        }
    }
}

/// Everything the certifier computed.
#[derive(Clone, Debug)]
pub struct Certification {
    /// The f64 point `m` and preconditioner `C`.
    pub m: [f64; 2],
    pub c: [[f64; 2]; 2],
    /// `H(m)` (rounded outward to doubles in extended precision).
    pub h_m: [I; 2],
    /// `H(m)` in multiprecision, with `precision > 53`.
    pub h_m_mp: Option<[MpInterval; 2]>,
    pub point_steps: usize,
    /// Working precision (bits) of the point enclosure: 53 is double.
    pub precision: u32,
    /// Taylor order of the point enclosure.
    pub point_order: usize,
    /// The extended-precision settings of the point enclosure, with `precision > 53`.
    pub mp_settings: Option<MpSettings>,
    /// The tight box and its Krawczyk outcome.
    pub tight: KrawczykOutcome,
    pub tight_contraction: f64,
    pub box_steps: usize,
    /// The isolating box, if proved.
    pub isolating: Option<KrawczykOutcome>,
    pub isolating_contraction: Option<f64>,
    pub conditions: Conditions,
    /// Whether the box lies inside the rounding intervals of the guess's decimal digits.
    pub digits: DigitsCheck,
    pub settings: EncloseSettings,
    pub policy: BoxPolicy,
    /// The box over which `DH` was enclosed (the first isolating box).
    pub dh_box: [I; 2],
    pub seconds: f64,
    /// The C¹ enclosure over the isolating box (for plots and diagnostics).
    pub box_enclosure: MapEnclosure,
}

impl Certification {
    /// A unique root in the tight box.
    pub fn certified(&self) -> bool {
        self.tight.is_unique()
    }

    /// The tight box `X` of the Krawczyk test (proved to hold the zero when certified).
    pub fn box_enclosure_x(&self) -> [I; 2] {
        self.tight.x()
    }
}

/// The rounding intervals of the guess's digits, and whether the box lies inside them.
#[derive(Clone, Debug)]
pub struct DigitsCheck {
    pub texts: [String; 2],
    /// `[x − ½ ulp_10, x + ½ ulp_10]` of each decimal, enclosed.
    pub intervals: [I; 2],
    pub inside: [bool; 2],
}

/// The rounding interval `[x − 5·10^{−d−1}, x + 5·10^{−d−1}]` of a decimal with `d` fraction
/// digits, as an outward enclosure of each endpoint hulled.
pub fn rounding_interval(text: &str) -> Option<I> {
    let t: String = text.trim().chars().filter(|c| *c != '_').collect();
    let lower = t.to_ascii_lowercase();
    if lower.contains('e') {
        return None;
    }
    let (sign, body) = match t.strip_prefix('-') {
        Some(b) => (-1, b),
        None => (1, t.strip_prefix('+').unwrap_or(&t)),
    };
    let (int_part, frac) = body.split_once('.').unwrap_or((body, ""));
    let digits = format!("{int_part}{frac}");
    let n: BigInt = digits.parse().ok()?;
    let n = n * 10 * sign;
    let d = frac.len() + 1;
    let lo = I::from_decimal(&format!("{}e-{d}", &n - 5)).ok()?;
    let hi = I::from_decimal(&format!("{}e-{d}", &n + 5)).ok()?;
    I::new(lo.inf(), hi.sup())
}

/// Progress callback: a stage name and a fraction in [0, 1].
pub type Progress<'a> = &'a mut (dyn FnMut(&str, f64) + Send);

/// How the certifier sizes its boxes.
#[derive(Clone, Copy, Debug)]
pub struct BoxPolicy {
    /// Radius of the first isolating box, whose `DH` also serves the tight box.
    pub isolating_radius: f64,
    /// Grow the isolating box (×4 per try) to the largest radius Krawczyk still proves.
    pub maximise_isolating: bool,
}

impl Default for BoxPolicy {
    fn default() -> Self {
        BoxPolicy {
            isolating_radius: 1e-8,
            maximise_isolating: false,
        }
    }
}

/// Certify the gait of a parameter file.
///
/// The point enclosure of `H(m)` and the C¹ enclosure over the isolating box run in parallel.
/// `DH` over the isolating box also encloses `DH` over the tight box inside it, so one C¹ run
/// serves both Krawczyk tests.
///
/// # Errors
/// [`CertifyError`] when a stage cannot be completed (no f64 root, a failed enclosure). A
/// completed run whose Krawczyk test fails is not an error: it is reported in the outcome.
pub fn certify(
    pf: &ParamFile,
    settings: &EncloseSettings,
    policy: &BoxPolicy,
    progress: Progress,
) -> Result<Certification, CertifyError> {
    certify_with(pf, settings, policy, None, progress)
}

/// [`certify`] with the point enclosure of `H(m)` in extended precision when `point_mp` is given
/// (see [`crate::flow::enclose_mp`]); the C¹ enclosure over the box stays in double.
///
/// In extended precision, `m` is first refined by one Newton step `m − C·H̃(m)` with a
/// non-rigorous multiprecision value `H̃(m)` (it only steers: the box and the theorem are proved
/// for whatever `m` results), so that the tight box is limited by double rounding of `m`, not by
/// the f64 search's accuracy. That step runs at 80 bits whatever the working precision, beside
/// the C¹ run over the isolating box (centred on the f64 root; the step is at most half its
/// radius, so that `m` stays inside it).
///
/// # Errors
/// As [`certify`].
pub fn certify_with(
    pf: &ParamFile,
    settings: &EncloseSettings,
    policy: &BoxPolicy,
    point_mp: Option<&MpSettings>,
    progress: Progress,
) -> Result<Certification, CertifyError> {
    let start = Instant::now();
    let params = pf.params_interval();
    let pmid = pf.params_f64();
    let ws = WalkerSeries::new();
    progress("search", 0.0);
    let root = search::newton(
        pf.guess_f64(),
        pf.search.max_iterations,
        pf.search.tolerance,
        &|aw| search::shooting_map_taylor(&ws, &pmid, aw, &TaylorControl::default()),
    )?;
    let m0 = root.aw;
    let c = krawczyk::inverse2(root.map.dh.expect("Taylor map has DH"))
        .ok_or(CertifyError::SingularJacobian)?;
    let params_mp = point_mp.map(|s| enclose_mp::params_mp(pf, s.bits));
    let t_est = root.map.half_period;
    let r_iso = policy.isolating_radius;
    // The isolating boxes are centred on the f64 root, so that the C¹ run over them can start
    // at once; the Krawczyk centre `m` (refined below in extended precision) lies inside them.
    let iso_box = |r: f64| -> [I; 2] {
        let d = I::new(-r, r).expect("r > 0");
        [I::point(m0[0]) + d, I::point(m0[1]) + d]
    };
    let x_iso = iso_box(r_iso);

    // (Steering in extended precision, then the point enclosure) ‖ C¹ enclosure over the
    // isolating box.
    let progress = std::sync::Mutex::new(progress);
    let report = |stage: &str, f: f64| {
        if let Ok(mut p) = progress.lock() {
            p(stage, f)
        }
    };
    let (m, point, over_iso) = std::thread::scope(|scope| {
        let c1 = scope.spawn(|| {
            FlowEncloser::new(&params, settings.clone()).enclose_map(
                x_iso[0],
                x_iso[1],
                true,
                |_| {},
            )
        });
        let mut m = m0;
        if let (Some(s), Some(pm)) = (point_mp, &params_mp) {
            report("steering in extended precision", 0.0);
            m = steer_in_extended_precision(pf, &params, pm, s, c, m0, 0.5 * r_iso);
        }
        let point = point_enclosure(
            &params,
            params_mp.as_ref().zip(point_mp),
            settings,
            m,
            |t| report("point and C¹ enclosures", (t / t_est).min(1.0)),
        );
        (m, point, c1.join().expect("the C¹ thread does not panic"))
    });
    let point = point.map_err(CertifyError::PointEnclosure)?;
    let over_iso = over_iso.map_err(CertifyError::BoxEnclosure)?;
    let h_m = point.h;
    let dh_iso = over_iso.dh.expect("C¹ run has DH");

    // The tight box, shaped by C·H(m), inside the isolating box.
    let ch: [I; 2] =
        std::array::from_fn(|i| I::point(c[i][0]) * h_m[0] + I::point(c[i][1]) * h_m[1]);
    let mut inflate = 0.05;
    let mut tight = None;
    for _attempt in 0..4 {
        let x: [I; 2] = std::array::from_fn(|i| {
            let h = (I::point(m[i]) - ch[i]).hull(I::point(m[i]));
            h.inflate(inflate * h.wid() + 4.0 * f64::EPSILON * m[i].abs(), 0.0)
        });
        if !(x[0].subset(x_iso[0]) && x[1].subset(x_iso[1])) {
            tight = Some(KrawczykOutcome::Inconclusive {
                x,
                k: [I::entire(), I::entire()],
                reason: format!(
                    "the tight box is wider than the isolating radius {r_iso:e}: H(m) is too wide"
                ),
            });
            break;
        }
        let out = krawczyk::krawczyk(m, h_m, c, dh_iso, x);
        let done = out.is_unique() || matches!(out, KrawczykOutcome::NoZero { .. });
        tight = Some(out);
        if done {
            break;
        }
        inflate *= 4.0;
    }
    let tight = tight.expect("at least one attempt");
    let tight_contraction = krawczyk::contraction(&c, &dh_iso);

    // The isolating box itself, optionally grown.
    let mut isolating = None;
    let mut isolating_contraction = None;
    let out = krawczyk::krawczyk(m, h_m, c, dh_iso, x_iso);
    if out.is_unique() {
        isolating = Some(out);
        isolating_contraction = Some(tight_contraction);
        if policy.maximise_isolating {
            let mut r = r_iso * 4.0;
            for _ in 0..8 {
                let xi = iso_box(r);
                report("growing the isolating box", 0.5);
                let Ok(e) = FlowEncloser::new(&params, settings.clone()).enclose_map(
                    xi[0],
                    xi[1],
                    true,
                    |_| {},
                ) else {
                    break;
                };
                let dh = e.dh.expect("C¹");
                let out = krawczyk::krawczyk(m, h_m, c, dh, xi);
                if !out.is_unique() {
                    break;
                }
                isolating_contraction = Some(krawczyk::contraction(&c, &dh));
                isolating = Some(out);
                r *= 4.0;
            }
        }
    }

    let x = match &tight {
        KrawczykOutcome::Unique { x, .. }
        | KrawczykOutcome::NoZero { x, .. }
        | KrawczykOutcome::Inconclusive { x, .. } => *x,
    };
    // The conditions over the tight box follow from the enclosure over the isolating box that
    // contains it (a superset gives valid, slightly wider bounds).
    let mut conditions = conditions(&params, x, &over_iso);
    conditions.half_period = tight_half_period_at(point.crossing_time, &over_iso, m, x)
        .ok_or(CertifyError::DisjointHalfPeriod)?;
    let digits = digits_check(pf, x);
    report("done", 1.0);
    Ok(Certification {
        m,
        c,
        h_m,
        h_m_mp: point.h_mp,
        point_steps: point.steps,
        precision: point.precision,
        point_order: point.order,
        mp_settings: point_mp.cloned(),
        tight,
        tight_contraction,
        box_steps: over_iso.steps.len(),
        isolating,
        isolating_contraction,
        conditions,
        digits,
        settings: settings.clone(),
        policy: *policy,
        dh_box: x_iso,
        seconds: start.elapsed().as_secs_f64(),
        box_enclosure: over_iso,
    })
}

/// One steering Newton step `m − C·H̃(m)` with a non-rigorous multiprecision value `H̃(m)`,
/// taken only when it is a small correction (the f64 root is already close) of at most
/// `max_step` in each unknown, so that the refined `m` stays well inside the isolating box
/// centred on the f64 root; else `m`.
fn steer_in_extended_precision(
    pf: &ParamFile,
    params: &Params<I>,
    pm: &Params<MpInterval>,
    s: &MpSettings,
    c: [[f64; 2]; 2],
    m: [f64; 2],
    max_step: f64,
) -> [f64; 2] {
    // The step only has to bring `m` to well within a double's rounding of the root, so an
    // approximate value at `STEERING_BITS` serves for any working precision.
    let steer = MpSettings::for_precision(s.bits.min(STEERING_BITS));
    let steer_params = (steer.bits < s.bits).then(|| enclose_mp::params_mp(pf, steer.bits));
    let steer_pm = steer_params.as_ref().unwrap_or(pm);
    let Some(h) = MpEncloser::new(params, steer_pm, steer).approximate_point(m) else {
        return m;
    };
    let step: [f64; 2] = std::array::from_fn(|i| c[i][0] * h[0] + c[i][1] * h[1]);
    let next: [f64; 2] = std::array::from_fn(|i| m[i] - step[i]);
    let small = |i: usize| step[i].abs() <= max_step.min(1e-9 * (1.0 + m[i].abs()));
    if (0..2).all(|i| next[i].is_finite() && small(i)) {
        next
    } else {
        m
    }
}

/// The point enclosure of `H(m)` that the certifier and `verify` use.
#[derive(Clone, Debug)]
pub struct PointEnclosure {
    /// `H(m)`, rounded outward to doubles.
    pub h: [I; 2],
    /// `H(m)` in multiprecision (extended precision only).
    pub h_mp: Option<[MpInterval; 2]>,
    /// The crossing time from `m`.
    pub crossing_time: I,
    pub steps: usize,
    pub order: usize,
    /// Working precision in bits (53: double).
    pub precision: u32,
}

/// Enclose `H(m)`: in double with `settings`, or in extended precision with
/// `mp = Some((params_mp, mp_settings))` (`params_mp` from [`enclose_mp::params_mp`]).
///
/// # Errors
/// A failed enclosure proof.
pub fn point_enclosure(
    params: &Params<I>,
    mp: Option<(&Params<MpInterval>, &MpSettings)>,
    settings: &EncloseSettings,
    m: [f64; 2],
    progress: impl FnMut(f64),
) -> Result<PointEnclosure, EncloseError> {
    match mp {
        None => {
            let e = FlowEncloser::new(params, settings.clone()).enclose_map(
                I::point(m[0]),
                I::point(m[1]),
                false,
                progress,
            )?;
            Ok(PointEnclosure {
                h: e.h,
                h_mp: None,
                crossing_time: e.crossing_time,
                steps: e.steps.len(),
                order: e.order,
                precision: 53,
            })
        }
        Some((pm, s)) => {
            let e = MpEncloser::new(params, pm, s.clone()).enclose_point(m, progress)?;
            Ok(PointEnclosure {
                h: e.h_f64(),
                crossing_time: e.crossing_time_f64(),
                steps: e.steps.len(),
                order: e.order,
                precision: e.bits,
                h_mp: Some(e.h),
            })
        }
    }
}

/// The crossing time over the tight box `x ⊂ X_iso` by the mean value theorem,
/// `τ(X) ⊆ τ(m) + ∇τ(X_iso)·(X − m)`, intersected with the enclosure over `X_iso`.
pub fn tight_half_period(
    point: &MapEnclosure,
    over_iso: &MapEnclosure,
    m: [f64; 2],
    x: [I; 2],
) -> Option<I> {
    tight_half_period_at(point.crossing_time, over_iso, m, x)
}

/// [`tight_half_period`] from the crossing time `tau_m` at `m`; `None` if the two enclosures
/// are disjoint (which no correct computation gives).
pub fn tight_half_period_at(
    tau_m: I,
    over_iso: &MapEnclosure,
    m: [f64; 2],
    x: [I; 2],
) -> Option<I> {
    let Some(g) = over_iso.grad_tau else {
        return Some(over_iso.crossing_time);
    };
    let t = tau_m + g[0] * (x[0] - I::point(m[0])) + g[1] * (x[1] - I::point(m[1]));
    t.intersect(over_iso.crossing_time)
}

/// Whether the box lies inside the rounding intervals of the guess's decimals.
pub fn digits_check(pf: &ParamFile, x: [I; 2]) -> DigitsCheck {
    let texts = [pf.guess[0].text.clone(), pf.guess[1].text.clone()];
    let intervals: [I; 2] =
        std::array::from_fn(|i| rounding_interval(&texts[i]).unwrap_or_else(I::entire));
    let inside = std::array::from_fn(|i| {
        intervals[i].inf().is_finite() && x[i].subset(intervals[i]) && x[i].interior(intervals[i])
    });
    DigitsCheck {
        texts,
        intervals,
        inside,
    }
}

/// The gait conditions over the box `x`, from the C¹ enclosure over it.
pub fn conditions(params: &Params<I>, x: [I; 2], e: &MapEnclosure) -> Conditions {
    let lift = model::lift_off_acceleration(params, x[0], x[1]);
    let bounds = e.normal_force_bounds(params);
    let [lo, hi] = [bounds.lo, bounds.hi];
    let mut pull: Option<PullWitness> = None;
    let mut all_positive = true;
    let mut ratio: f64 = 0.0;
    let mut consider = |time: I, force: I, tangential: I| {
        if force.is_certainly_negative()
            && pull
                .as_ref()
                .map(|p| force.sup() < p.force.sup())
                .unwrap_or(true)
        {
            pull = Some(PullWitness { time, force });
        }
        if force.is_certainly_positive() {
            ratio = ratio.max((tangential.abs() / force).sup());
        } else {
            all_positive = false;
        }
    };
    for s in &e.steps {
        consider(
            s.t + I::new(0.0, s.h).expect("h ≥ 0"),
            s.normal_force,
            s.tangential_force,
        );
    }
    let [fx, fy] = model::ground_reaction(params, &e.state_at_section);
    consider(e.crossing_time, fy, fx);
    // Where the steps' own enclosures do not decide, the refined bounds may: a time at which
    // the force is certainly negative, or a positive lower bound over the whole half step (then
    // |F_x / F_y| ≤ max |F_x| / lo over the steps and the section).
    if pull.is_none() {
        if let Some((time, force)) = bounds.negative_at {
            pull = Some(PullWitness { time, force });
        }
    }
    if pull.is_none() && !all_positive && lo > 0.0 {
        all_positive = true;
        let floor = I::point(lo);
        ratio = e
            .steps
            .iter()
            .map(|s| s.tangential_force)
            .chain([fx])
            .fold(0.0f64, |r, f| {
                r.max((I::point(f.abs().sup()) / floor).sup())
            });
    }
    let unilateral = if pull.is_some() {
        Verdict::Violated
    } else if all_positive {
        Verdict::Holds
    } else {
        Verdict::Undecided
    };
    // The witness is a whole step where possible (the deepest), else a step's start.
    let mut scuff_step: Option<ScuffWitness> = None;
    let mut scuff_point: Option<ScuffWitness> = None;
    let (mut h_lo, mut h_hi) = (f64::INFINITY, f64::INFINITY);
    for s in &e.steps {
        h_lo = h_lo.min(s.swing_height.inf());
        h_hi = h_hi
            .min(s.swing_height.sup())
            .min(s.swing_height_start.sup());
        for (slot, time, height) in [
            (
                &mut scuff_step,
                s.t + I::new(0.0, s.h).expect("h ≥ 0"),
                s.swing_height,
            ),
            (&mut scuff_point, s.t, s.swing_height_start),
        ] {
            let deeper = slot.as_ref().is_none_or(|w| height.sup() < w.height.sup());
            if height.is_certainly_negative() && deeper {
                *slot = Some(ScuffWitness { time, height });
            }
        }
    }
    let scuff = scuff_step.or(scuff_point);
    let at_section = model::swing_foot_height(params, &e.state_at_section);
    h_lo = h_lo.min(at_section.inf());
    h_hi = h_hi.min(at_section.sup());
    let clearance = if scuff.is_some() {
        Verdict::Violated
    } else {
        Verdict::Undecided
    };
    Conditions {
        lift_off_acceleration: lift,
        lift_off_positive: lift.is_certainly_positive(),
        half_period: e.crossing_time,
        transversal_rate: e.transversal_rate,
        transversal: e.transversal_rate.is_certainly_negative(),
        theta1_min_before: e.theta1_min_before,
        first_crossing: e.theta1_min_before > 0.0,
        unilateral,
        stance_normal_force_min: [lo, hi],
        pull,
        friction_ratio_max: if unilateral == Verdict::Holds {
            Some(ratio)
        } else {
            None
        },
        clearance,
        scuff,
        swing_height_min: [h_lo, h_hi],
        energy_initial: e.energy_initial,
        energy_at_section: e.energy_at_section,
        energy_conserved: e.energy_initial.intersect(e.energy_at_section).is_some(),
    }
}

/// Default settings from the parameter file's `[certify]` section.
pub fn settings_from(pf: &ParamFile) -> EncloseSettings {
    settings_for_order(pf.certify.order)
}

/// The settings for Taylor order `order` of the state: the Jacobians' orders rise with it (half
/// of it for the C¹ run, three tenths for the point's mean-value form: 10 and 6 at the default
/// order 20), so that the larger steps a higher order takes keep the Jacobian's remainder small.
pub fn settings_for_order(order: usize) -> EncloseSettings {
    EncloseSettings {
        order,
        jacobian_order: (order / 2).clamp(4, order),
        point_jacobian_order: (3 * order / 10).clamp(4, order),
        ..EncloseSettings::default()
    }
}

/// The extended-precision settings for `bits` of working precision, with the parameter file's
/// `[certify] precision_order` (0: automatic); `None` for 53 bits (double).
pub fn mp_settings_for(pf: &ParamFile, bits: u32) -> Option<MpSettings> {
    (bits > 53).then(|| MpSettings::for_precision(bits).with_order(pf.certify.precision_order))
}
