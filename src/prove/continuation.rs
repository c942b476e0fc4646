//! Certified continuation of the gait in one model parameter `κ`.
//!
//! # The segment theorem
//!
//! A segment is a parameter interval `[κ_lo, κ_hi]` with a centre `κ0` (a double), an f64 point
//! `x0` of the branch at `κ0` and its f64 tangent `x′`. Its tube is
//! `x(κ, y) = x0 + x′ (κ − κ0) + y`, `y ∈ Y`. With `G(y, κ) = H(x(κ, y), κ)`, the segment is
//! certified when the parametric Krawczyk operator
//!
//! `K = −C·G(0, [κ]) + (I − C·D_yG(Y, [κ])) Y ⊂ int Y`,
//!
//! which proves, for every `κ` in the interval, a unique `y(κ) ∈ Y` with `G(y(κ), κ) = 0`: a unique
//! gait of the parameter value `κ` in the tube's slice (Krawczyk 1969; the parametric form as in
//! Neumaier, *Interval methods for systems of equations*, 1990, §5.1). The gait conditions are
//! then proved over the whole tube.
//!
//! # Why the tube, and how it is enclosed
//!
//! The branch is steep (`|dw/dκ| ≈ 3.7` at the published gait), so a box fixed over the segment
//! is wide in `w`, and with `κ` an independent interval `H` over it is about 10³ times wider than
//! the tube's. Both enclosures here keep the correlation between the initial state and `κ`, to
//! second order in `Δ = κ − κ0` ([`crate::flow::enclose::LohnerSet`], [`crate::flow::enclose::ParameterDirection`]):
//!
//! * the set is `c + B r + b Δ + b₂ Δ²`. Each step expands the flow along the centre curve
//!   `γ(Δ) = c + b Δ + b₂ Δ²`: the first-order column is the directional derivative `D_(b,1) φ`
//!   at the thin centre `(c, κ0)`, and the second-order one is `½ d²/dΔ² φ(γ(Δ), κ0 + Δ)` over
//!   the curve (hyper-dual series with their own a-priori bound). So `G(0, [κ])` from the thin
//!   tube is close to its true size `|G_ΔΔ| δ²/2`, not to the first-order overestimation;
//! * `DH` over the tube is kept affine in `Δ`: each step's Jacobian is split as
//!   `J(c + B r, κ0) + D_(b,1) J · Δ` and the variational matrix is carried as `V0 + V1 Δ`, so the
//!   Jacobian's dependence on the parameter stays correlated from step to step.
//!
//! With both, segments of width about 1e-4 certify at the published gait (about 2e-6 with a
//! first-order tube); the limit is then the C¹ overestimation over the offset box `Y`.

//! # Soundness
//! `κ0`, `x0`, `x′`, `C` and the segment sizes only steer. The parameter interval has double
//! endpoints (exact), every other parameter is the exact enclosure of the decimal written, and
//! every number of a claim is computed in outward-rounded interval arithmetic.

use crate::arith::interval::Interval as I;
use crate::flow::enclose::{EncloseSettings, FlowEncloser, LohnerSet, ParameterDirection};
use crate::flow::taylor::WalkerSeries;
use crate::models::gomes_ruina::{self as model, Params, PARAM_NAMES};
use crate::prove::certify::{self, Unilateral};
use crate::prove::krawczyk::{self, inverse2, KrawczykOutcome};
use crate::studies::search::{self, SearchError, TaylorControl};
use serde::{Deserialize, Serialize};

/// `E`: the initial state's Jacobian with respect to `(half_phi, torso_rate)`.
const EMBEDDING: [[f64; 2]; 6] = [
    [1.0, 0.0],
    [-1.0, 0.0],
    [0.0, 0.0],
    [0.0, 0.0],
    [0.0, 0.0],
    [0.0, 1.0],
];

/// The index of a model parameter by its parameter-file name.
pub fn parameter_index(name: &str) -> Option<usize> {
    PARAM_NAMES.iter().position(|n| *n == name)
}

/// An f64 point of the branch: the root at `kappa`, the branch's tangent `dx/dκ` there, and
/// `DH` (steering only).
#[derive(Clone, Debug)]
pub struct BranchPoint {
    pub kappa: f64,
    pub root: [f64; 2],
    pub tangent: [f64; 2],
    pub dh: [[f64; 2]; 2],
}

/// The f64 parameters with parameter `index` set to `kappa`.
fn with_parameter(p: &Params<f64>, index: usize, kappa: f64) -> Params<f64> {
    let mut a = p.to_array();
    a[index] = kappa;
    Params::from_array(a)
}

/// Newton at `kappa` from `guess`, and the tangent `x′ = −DH⁻¹ ∂H/∂κ` (central differences in
/// `κ`; steering only).
pub fn branch_point(
    ws: &WalkerSeries,
    p: &Params<f64>,
    index: usize,
    kappa: f64,
    guess: [f64; 2],
    tolerance: f64,
) -> Result<BranchPoint, SearchError> {
    let ctl = TaylorControl::default();
    let pk = with_parameter(p, index, kappa);
    let root = search::newton(guess, 30, tolerance, &|aw| {
        search::shooting_map_taylor(ws, &pk, aw, &ctl)
    })?;
    let dh = root.map.dh.expect("the Taylor map has a Jacobian");
    let eps = 1e-6 * kappa.abs().max(1.0);
    let h_at =
        |k: f64| search::shooting_map_taylor(ws, &with_parameter(p, index, k), root.aw, &ctl);
    let (hp, hm) = (h_at(kappa + eps)?, h_at(kappa - eps)?);
    let hk = [
        (hp.h[0] - hm.h[0]) / (2.0 * eps),
        (hp.h[1] - hm.h[1]) / (2.0 * eps),
    ];
    let c = inverse2(dh).ok_or(SearchError::SingularJacobian {
        a: root.aw[0],
        w: root.aw[1],
    })?;
    let tangent = [
        -(c[0][0] * hk[0] + c[0][1] * hk[1]),
        -(c[1][0] * hk[0] + c[1][1] * hk[1]),
    ];
    Ok(BranchPoint {
        kappa,
        root: root.aw,
        tangent,
        dh,
    })
}

/// Follow the f64 branch from `from` (a branch point) to `kappa`, in steps of at most
/// `max_step`, with the tangent as predictor. Fails where Newton does: a fold or the end of the
/// branch.
pub fn track_branch(
    ws: &WalkerSeries,
    p: &Params<f64>,
    index: usize,
    from: &BranchPoint,
    kappa: f64,
    tolerance: f64,
) -> Result<BranchPoint, SearchError> {
    let mut bp = from.clone();
    let mut step: f64 = 2e-3;
    while bp.kappa != kappa {
        let next = if kappa > bp.kappa {
            (bp.kappa + step).min(kappa)
        } else {
            (bp.kappa - step).max(kappa)
        };
        let guess = predict(&bp, next);
        match branch_point(ws, p, index, next, guess, tolerance) {
            Ok(b) => {
                bp = b;
                step = (step * 1.5).min(2e-2);
            }
            Err(e) if step < 1e-7 => return Err(e),
            Err(_) => step *= 0.5,
        }
    }
    Ok(bp)
}

/// The tangent predictor at `kappa`.
fn predict(bp: &BranchPoint, kappa: f64) -> [f64; 2] {
    let d = kappa - bp.kappa;
    [
        bp.root[0] + bp.tangent[0] * d,
        bp.root[1] + bp.tangent[1] * d,
    ]
}

/// What happened to a segment.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SegmentOutcome {
    /// A unique gait in the tube for every parameter value of the segment.
    Certified,
    /// Tried at the smallest width allowed, and not proved (the reason says why).
    NotCertified,
    /// Not tried: the budget ran out, or the f64 branch was lost before it.
    NotAttempted,
}

/// One segment of the continuation, as written in the JSON output and re-checked by
/// [`verify_segment`].
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Segment {
    /// The parameter interval (doubles, exact).
    pub lo: f64,
    pub hi: f64,
    /// The tube's steering data: `κ0`, `x0`, `x′`.
    pub centre: f64,
    pub root: [f64; 2],
    pub tangent: [f64; 2],
    pub outcome: SegmentOutcome,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// The proved offset box `Y` (`[lo, hi]` per unknown).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub y: Option<[[f64; 2]; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contraction: Option<f64>,
    /// The paper's conditions over the tube (lift-off, transversal and first crossing).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub admissible: Option<bool>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unilateral: Option<Unilateral>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lift_off_acceleration: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normal_force_min: Option<[f64; 2]>,
    /// The tube's hull in each unknown over the segment.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub half_phi: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torso_rate: Option<[f64; 2]>,
    pub seconds: f64,
}

impl Segment {
    /// A segment that was not certified (or not tried), with the reason.
    pub fn unproved(
        lo: f64,
        hi: f64,
        bp: &BranchPoint,
        outcome: SegmentOutcome,
        why: String,
    ) -> Self {
        Segment {
            lo,
            hi,
            centre: bp.kappa,
            root: bp.root,
            tangent: bp.tangent,
            outcome,
            reason: Some(why),
            y: None,
            contraction: None,
            admissible: None,
            unilateral: None,
            lift_off_acceleration: None,
            normal_force_min: None,
            half_phi: None,
            torso_rate: None,
            seconds: 0.0,
        }
    }

    /// Certified, and admissible by the paper's conditions.
    pub fn counts(&self) -> bool {
        self.outcome == SegmentOutcome::Certified && self.admissible == Some(true)
    }

    pub fn width(&self) -> f64 {
        self.hi - self.lo
    }
}

fn pair(x: I) -> [f64; 2] {
    [x.inf(), x.sup()]
}

/// The interval parameters of a segment: `params` with parameter `index` = `[lo, hi]`.
fn segment_params(params: &Params<I>, index: usize, lo: f64, hi: f64) -> Option<Params<I>> {
    let mut a = params.to_array();
    a[index] = I::new(lo, hi)?;
    Some(Params::from_array(a))
}

/// What the C¹ run over a tube proved.
struct TubeProof {
    krawczyk: KrawczykOutcome,
    contraction: f64,
    conditions: Option<certify::Conditions>,
    tube: [I; 2],
}

/// The encloser of a segment's tube, and its parameter offset `Δ ∋ κ − κ0`.
struct Tube<'a> {
    enc: FlowEncloser<'a>,
    offset: I,
    /// The generator `E x′` in state space.
    bk: [f64; 6],
    root: [f64; 2],
    tangent: [f64; 2],
}

impl<'a> Tube<'a> {
    fn new(
        sp: &'a Params<I>,
        index: usize,
        centre: f64,
        root: [f64; 2],
        tangent: [f64; 2],
        settings: &EncloseSettings,
    ) -> Result<Self, String> {
        let dir = ParameterDirection::new(sp, index, centre)
            .ok_or("the centre is outside the parameter interval")?;
        let offset = dir.offset;
        Ok(Tube {
            enc: FlowEncloser::new(sp, settings.clone()).with_parameter(dir),
            offset,
            bk: [tangent[0], -tangent[0], 0.0, 0.0, 0.0, tangent[1]],
            root,
            tangent,
        })
    }

    fn set(&self, y: [I; 2]) -> LohnerSet {
        let x = model::symmetric_initial_state(
            I::point(self.root[0]) + y[0],
            I::point(self.root[1]) + y[1],
        );
        LohnerSet::from_box_along(&x, self.bk, self.offset)
    }

    /// `G(0, κ)` for every `κ` of the segment, from the thin tube `{x0 + x′(κ − κ0)}`.
    fn g0(&self) -> Result<[I; 2], String> {
        let zero = [I::point(0.0), I::point(0.0)];
        self.enc
            .enclose_set(self.set(zero), &EMBEDDING, false, |_| {})
            .map(|e| e.h)
            .map_err(|e| format!("G(0, κ) over the thin tube: {e}"))
    }

    /// The C¹ run over the tube with offset box `y`, Krawczyk, and (if unique) the conditions.
    fn prove(
        &self,
        sp: &Params<I>,
        g0: [I; 2],
        y: [I; 2],
        c: [[f64; 2]; 2],
    ) -> Result<TubeProof, String> {
        let e = self
            .enc
            .enclose_set(self.set(y), &EMBEDDING, true, |_| {})
            .map_err(|e| format!("the C¹ enclosure over the tube: {e}"))?;
        let dh = e.dh.ok_or("no DH from the C¹ run")?;
        let k = krawczyk::krawczyk([0.0, 0.0], g0, c, dh, y);
        let contraction = krawczyk::contraction(&c, &dh);
        let tube = [
            I::point(self.root[0]) + I::point(self.tangent[0]) * self.offset + y[0],
            I::point(self.root[1]) + I::point(self.tangent[1]) * self.offset + y[1],
        ];
        let conditions = k.is_unique().then(|| certify::conditions(sp, tube, &e));
        Ok(TubeProof {
            krawczyk: k,
            contraction,
            conditions,
            tube,
        })
    }
}

/// Try to certify the segment `[lo, hi]` around the branch point `bp` (at its centre).
///
/// `Y` starts from `2 |C·G(0, [κ])|` and is inflated from `K` at most twice (ε-inflation).
pub fn certify_segment(
    params: &Params<I>,
    index: usize,
    lo: f64,
    hi: f64,
    bp: &BranchPoint,
    settings: &EncloseSettings,
) -> Segment {
    let start = std::time::Instant::now();
    let fail = |why: String| {
        let mut s = Segment::unproved(lo, hi, bp, SegmentOutcome::NotCertified, why);
        s.seconds = start.elapsed().as_secs_f64();
        s
    };
    let Some(c) = inverse2(bp.dh) else {
        return fail("DH is singular at the f64 branch point (a fold?)".into());
    };
    let Some(sp) = segment_params(params, index, lo, hi) else {
        return fail("empty parameter interval".into());
    };
    let tube = match Tube::new(&sp, index, bp.kappa, bp.root, bp.tangent, settings) {
        Ok(t) => t,
        Err(e) => return fail(e),
    };
    let g0 = match tube.g0() {
        Ok(g) => g,
        Err(e) => return fail(e),
    };
    // Y from 2 |C·G(0, [κ])|, then inflated from K at most twice (ε-inflation).
    let cg = |i: usize| {
        (I::point(c[i][0].abs()) * I::point(g0[0].mag())
            + I::point(c[i][1].abs()) * I::point(g0[1].mag()))
        .sup()
    };
    let mut radius = [
        2.0 * cg(0) + 1e-15 * (1.0 + bp.root[0].abs()),
        2.0 * cg(1) + 1e-15 * (1.0 + bp.root[1].abs()),
    ];
    let mut last = String::new();
    for _attempt in 0..3 {
        let (Some(y0), Some(y1)) = (I::new(-radius[0], radius[0]), I::new(-radius[1], radius[1]))
        else {
            return fail("non-finite offset box".into());
        };
        let y = [y0, y1];
        let proof = match tube.prove(&sp, g0, y, c) {
            Ok(p) => p,
            Err(e) => return fail(e),
        };
        if let (true, Some(cond)) = (proof.krawczyk.is_unique(), &proof.conditions) {
            return Segment {
                lo,
                hi,
                centre: bp.kappa,
                root: bp.root,
                tangent: bp.tangent,
                outcome: SegmentOutcome::Certified,
                reason: (!cond.admissible()).then(|| {
                    "certified, but the paper's conditions are not proved over the tube".to_string()
                }),
                y: Some([pair(y[0]), pair(y[1])]),
                contraction: Some(proof.contraction),
                admissible: Some(cond.admissible()),
                unilateral: Some(cond.unilateral),
                lift_off_acceleration: Some(pair(cond.lift_off_acceleration)),
                normal_force_min: Some(cond.stance_normal_force_min),
                half_phi: Some(pair(proof.tube[0])),
                torso_rate: Some(pair(proof.tube[1])),
                seconds: start.elapsed().as_secs_f64(),
            };
        }
        last = match &proof.krawczyk {
            KrawczykOutcome::Inconclusive { reason, .. } => reason.clone(),
            KrawczykOutcome::NoZero { .. } => "K(Y) ∩ Y is empty: no gait in the tube".into(),
            KrawczykOutcome::Unique { .. } => "unique, but the conditions are missing".into(),
        };
        if proof.contraction >= 1.0 {
            break;
        }
        let k = proof.krawczyk.k();
        radius = [
            radius[0].max(1.5 * k[0].mag()),
            radius[1].max(1.5 * k[1].mag()),
        ];
    }
    fail(last)
}

/// How a run covers its range.
#[derive(Clone, Debug)]
pub struct ContinuationSettings {
    pub index: usize,
    /// The range, as doubles enclosing the decimals asked for.
    pub from: f64,
    pub to: f64,
    /// First segment width, and the bounds of the adaptive width.
    pub initial_width: f64,
    pub min_width: f64,
    pub max_width: f64,
    /// Segments tried per piece before giving up on the rest of it.
    pub max_segments: usize,
    /// Pieces run in parallel.
    pub threads: usize,
    pub enclose: EncloseSettings,
    pub tolerance: f64,
}

/// Certify one piece `[lo, hi]` sequentially, starting at the end `bp.kappa` (one of `lo`, `hi`)
/// and moving away from it; widths grow by 1.5 after a success and halve after a failure.
#[allow(clippy::too_many_arguments)]
pub fn run_piece(
    ws: &WalkerSeries,
    params: &Params<I>,
    p64: &Params<f64>,
    start: &BranchPoint,
    lo: f64,
    hi: f64,
    s: &ContinuationSettings,
    mut progress: impl FnMut(f64),
) -> Vec<Segment> {
    let up = start.kappa <= lo;
    let mut k = if up { lo } else { hi };
    let end = if up { hi } else { lo };
    let mut width = s.initial_width;
    let mut bp = start.clone();
    let mut out = Vec::new();
    let mut tried = 0usize;
    let mut failures_in_a_row = 0;
    while k != end {
        if tried >= s.max_segments {
            let (a, b) = if up { (k, end) } else { (end, k) };
            out.push(Segment::unproved(
                a,
                b,
                &bp,
                SegmentOutcome::NotAttempted,
                format!("segment budget ({}) exhausted", s.max_segments),
            ));
            break;
        }
        tried += 1;
        // Take the rest of the piece when less than half a width would be left over.
        let next = if (end - k).abs() <= 1.5 * width {
            end
        } else if up {
            k + width
        } else {
            k - width
        };
        let (a, b) = if up { (k, next) } else { (next, k) };
        let centre = a + 0.5 * (b - a);
        let centre_bp = match branch_point(
            ws,
            p64,
            s.index,
            centre,
            predict(&bp, centre),
            s.tolerance,
        ) {
            Ok(c) => c,
            Err(e) => {
                let (a2, b2) = if up { (k, end) } else { (end, k) };
                out.push(Segment::unproved(
                    a2,
                    b2,
                    &bp,
                    SegmentOutcome::NotAttempted,
                    format!("the f64 branch was lost at κ = {centre} (a fold or the end of the branch?): {e}"),
                ));
                break;
            }
        };
        let seg = certify_segment(params, s.index, a, b, &centre_bp, &s.enclose);
        if seg.outcome == SegmentOutcome::Certified {
            failures_in_a_row = 0;
            width = (width * 1.5).min(s.max_width);
        } else if width > s.min_width {
            width = (width * 0.5).max(s.min_width);
            continue;
        } else {
            failures_in_a_row += 1;
        }
        out.push(seg);
        k = next;
        bp = centre_bp;
        progress(k);
        if failures_in_a_row >= 3 {
            let (a2, b2) = if up { (k, end) } else { (end, k) };
            if a2 < b2 {
                out.push(Segment::unproved(
                    a2,
                    b2,
                    &bp,
                    SegmentOutcome::NotAttempted,
                    "three segments in a row failed at the smallest width".into(),
                ));
            }
            break;
        }
    }
    out
}

/// Split `[from, to]` into pieces that each start next to `start` (the parameter value whose
/// f64 root is known): `start` itself if inside, else the nearer end. Returns `(lo, hi, start)`.
pub fn pieces(from: f64, to: f64, start: f64, n: usize) -> Vec<(f64, f64, f64)> {
    let n = n.max(1);
    let s = start.clamp(from, to);
    let mut out = Vec::new();
    let sides: Vec<(f64, f64)> = if s > from && s < to {
        vec![(s, to), (from, s)]
    } else {
        vec![(from, to)]
    };
    let per_side = n.div_ceil(sides.len());
    for (a, b) in sides {
        for i in 0..per_side {
            let lo = a + (b - a) * i as f64 / per_side as f64;
            let hi = if i + 1 == per_side {
                b
            } else {
                a + (b - a) * (i + 1) as f64 / per_side as f64
            };
            // Each piece starts at its end nearer to s.
            let st = if (lo - s).abs() <= (hi - s).abs() {
                lo
            } else {
                hi
            };
            out.push((lo, hi, st));
        }
    }
    out
}

/// The spots of a survey: `n` parameter values at the centres of `n` equal cells of
/// `[lo, hi]`, each with a segment of `width` around it (inside its cell). Returns
/// `(κ_lo, κ_hi, centre)`.
pub fn survey_spots(lo: f64, hi: f64, n: usize, width: f64) -> Vec<(f64, f64, f64)> {
    let n = n.max(1);
    let cell = (hi - lo) / n as f64;
    let half = 0.5 * width.min(cell);
    (0..n)
        .map(|i| {
            let centre = lo + cell * (i as f64 + 0.5);
            ((centre - half).max(lo), (centre + half).min(hi), centre)
        })
        .collect()
}

/// Fill the gaps of `[lo, hi]` between `segments` with not-attempted segments giving `why`, so
/// that the document accounts for the whole range.
pub fn fill_gaps(
    mut segments: Vec<Segment>,
    lo: f64,
    hi: f64,
    anchor: &BranchPoint,
    why: &str,
) -> Vec<Segment> {
    segments.sort_by(|a, b| a.lo.partial_cmp(&b.lo).unwrap_or(std::cmp::Ordering::Equal));
    let mut out = Vec::with_capacity(2 * segments.len() + 1);
    let mut at = lo;
    let gap = |a: f64, b: f64| {
        let mut g = Segment::unproved(a, b, anchor, SegmentOutcome::NotAttempted, why.into());
        g.centre = g.centre.clamp(a, b);
        g
    };
    for s in segments {
        if s.lo > at {
            out.push(gap(at, s.lo));
        }
        at = at.max(s.hi);
        out.push(s);
    }
    if at < hi {
        out.push(gap(at, hi));
    }
    out
}

/// The fraction of `[from, to]` covered by segments that are certified and admissible.
pub fn certified_fraction(segments: &[Segment], from: f64, to: f64) -> f64 {
    let covered: f64 = segments
        .iter()
        .filter(|s| s.counts())
        .map(|s| s.hi.min(to) - s.lo.max(from))
        .filter(|w| *w > 0.0)
        .sum();
    if to > from {
        covered / (to - from)
    } else {
        0.0
    }
}

/// Re-prove a certified segment from its stored data: the two enclosures, `K(Y) ⊂ int Y`, and
/// the claimed verdicts. Returns a description of the first claim that fails.
pub fn verify_segment(
    params: &Params<I>,
    index: usize,
    seg: &Segment,
    settings: &EncloseSettings,
) -> Result<(), String> {
    let y = seg.y.ok_or("a certified segment without its box Y")?;
    let y = [
        I::new(y[0][0], y[0][1]).ok_or("Y is empty")?,
        I::new(y[1][0], y[1][1]).ok_or("Y is empty")?,
    ];
    if !(seg.lo < seg.hi && seg.lo <= seg.centre && seg.centre <= seg.hi) {
        return Err("the segment's interval or centre is malformed".into());
    }
    let bp = BranchPoint {
        kappa: seg.centre,
        root: seg.root,
        tangent: seg.tangent,
        dh: [[0.0; 2]; 2],
    };
    // C only steers: rebuild it from a fresh f64 DH at the stored root.
    let p64 = with_parameter(&params.map(|v| v.mid()), index, seg.centre);
    let ws = WalkerSeries::new();
    let dh = search::shooting_map_taylor(&ws, &p64, seg.root, &TaylorControl::default())
        .map_err(|e| format!("the f64 map at the stored root: {e}"))?
        .dh
        .expect("Jacobian");
    let c = inverse2(dh).ok_or("DH is singular at the stored root")?;
    let sp = segment_params(params, index, seg.lo, seg.hi).ok_or("empty parameter interval")?;
    let tube = Tube::new(&sp, index, bp.kappa, bp.root, bp.tangent, settings)?;
    let proof = tube.prove(&sp, tube.g0()?, y, c)?;
    if !proof.krawczyk.is_unique() {
        return Err(format!(
            "K(Y) ⊄ int Y on [{}, {}] (‖I − C·DH‖∞ = {:.3e})",
            seg.lo, seg.hi, proof.contraction
        ));
    }
    let cond = proof.conditions.expect("computed when unique");
    if seg.admissible != Some(cond.admissible()) {
        return Err(format!(
            "admissible is claimed {:?} but recomputes to {}",
            seg.admissible,
            cond.admissible()
        ));
    }
    if seg.unilateral != Some(cond.unilateral) {
        return Err(format!(
            "unilateral contact is claimed {:?} but recomputes to {:?}",
            seg.unilateral, cond.unilateral
        ));
    }
    // The claimed enclosures must hold the recomputed ones.
    let inside = |name: &str, got: I, claimed: Option<[f64; 2]>| -> Result<(), String> {
        match claimed {
            Some([a, b]) if a <= got.inf() && got.sup() <= b => Ok(()),
            _ => Err(format!(
                "{name}: the recomputed {got} is not inside the claimed {claimed:?}"
            )),
        }
    };
    inside("half_phi over the tube", proof.tube[0], seg.half_phi)?;
    inside("torso_rate over the tube", proof.tube[1], seg.torso_rate)?;
    inside(
        "lift-off acceleration",
        cond.lift_off_acceleration,
        seg.lift_off_acceleration,
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pieces_start_next_to_the_known_root_and_tile_the_range() {
        let p = pieces(1.4, 1.6, 1.5, 2);
        assert_eq!(p, vec![(1.5, 1.6, 1.5), (1.4, 1.5, 1.5)]);
        let p = pieces(1.4, 1.6, 1.0, 3);
        assert_eq!(p.first().unwrap().0, 1.4);
        assert_eq!(p.last().unwrap().1, 1.6);
        for w in p.windows(2) {
            assert_eq!(w[0].1, w[1].0);
        }
        assert!(p.iter().all(|&(lo, hi, s)| s == lo || s == hi));
    }

    #[test]
    fn survey_spots_sit_in_their_cells_and_gaps_fill_the_range() {
        let spots = survey_spots(1.0, 2.0, 4, 0.01);
        assert_eq!(spots.len(), 4);
        for (i, &(a, b, c)) in spots.iter().enumerate() {
            let cell = (1.0 + 0.25 * i as f64, 1.0 + 0.25 * (i + 1) as f64);
            assert!(cell.0 <= a && a < c && c < b && b <= cell.1);
        }
        let bp = BranchPoint {
            kappa: 1.5,
            root: [0.0; 2],
            tangent: [0.0; 2],
            dh: [[1.0, 0.0], [0.0, 1.0]],
        };
        let segs: Vec<Segment> = spots
            .iter()
            .map(|&(a, b, c)| {
                let at = BranchPoint {
                    kappa: c,
                    ..bp.clone()
                };
                Segment::unproved(a, b, &at, SegmentOutcome::NotCertified, "x".into())
            })
            .collect();
        let all = fill_gaps(segs, 1.0, 2.0, &bp, "between survey points");
        assert_eq!(all.len(), 9);
        assert_eq!(all.first().unwrap().lo, 1.0);
        assert_eq!(all.last().unwrap().hi, 2.0);
        for w in all.windows(2) {
            assert_eq!(w[0].hi, w[1].lo);
        }
        assert!(all.iter().all(|s| s.lo <= s.centre && s.centre <= s.hi));
    }

    #[test]
    fn the_fraction_counts_only_certified_admissible_segments() {
        let bp = BranchPoint {
            kappa: 0.0,
            root: [0.0; 2],
            tangent: [0.0; 2],
            dh: [[1.0, 0.0], [0.0, 1.0]],
        };
        let mut a = Segment::unproved(0.0, 0.5, &bp, SegmentOutcome::Certified, String::new());
        a.admissible = Some(true);
        let mut b = Segment::unproved(0.5, 0.75, &bp, SegmentOutcome::Certified, String::new());
        b.admissible = Some(false);
        let c = Segment::unproved(0.75, 1.0, &bp, SegmentOutcome::NotCertified, String::new());
        assert_eq!(certified_fraction(&[a, b, c], 0.0, 1.0), 0.5);
    }
}

/// The continuation document's format name and version.
pub const FORMAT: &str = "walker-prove continuation";
pub const FORMAT_VERSION: u32 = 1;

/// The settings that make a segment's recomputation deterministic.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct SettingsRecord {
    pub order: usize,
    pub jacobian_order: usize,
    pub point_jacobian_order: usize,
    pub step_tolerance: f64,
    pub max_steps: usize,
    pub t_max: f64,
}

impl SettingsRecord {
    pub fn of(s: &EncloseSettings) -> Self {
        SettingsRecord {
            order: s.order,
            jacobian_order: s.jacobian_order,
            point_jacobian_order: s.point_jacobian_order,
            step_tolerance: s.step_tolerance,
            max_steps: s.max_steps,
            t_max: s.t_max,
        }
    }

    pub fn settings(&self) -> EncloseSettings {
        EncloseSettings {
            order: self.order,
            jacobian_order: self.jacobian_order,
            point_jacobian_order: self.point_jacobian_order,
            step_tolerance: self.step_tolerance,
            max_steps: self.max_steps,
            t_max: self.t_max,
            ..EncloseSettings::default()
        }
    }
}

/// A continuation run (or a merge of shards): the JSON written by `continue` and re-checked by
/// `verify`. Each certified segment is a certificate of its own: [`verify_segment`] re-proves it
/// from `params_toml` and the stored steering data.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct ContinuationDoc {
    pub format: String,
    pub format_version: u32,
    pub tool_version: String,
    /// The parameter continued, and the range asked for (as written).
    pub parameter: String,
    pub from: String,
    pub to: String,
    /// The whole range as doubles enclosing the decimals.
    pub full_range: [f64; 2],
    /// The part of it this document covers (a shard's part, or the whole range).
    pub range: [f64; 2],
    /// `[i, n]` for shard `i` of `n`; absent for a whole run or a merge.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<[usize; 2]>,
    /// With `--survey N`: the number of spot segments (the rest is not attempted by design).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub survey: Option<usize>,
    /// The parameter file's text (the continued parameter's own value is only the start).
    pub params_toml: String,
    pub settings: SettingsRecord,
    pub threads: usize,
    pub seconds: f64,
    /// The part of `range` covered by segments that are certified and admissible.
    pub certified_fraction: f64,
    pub certified_length: f64,
    pub segments_total: usize,
    pub segments_certified: usize,
    pub segments: Vec<Segment>,
}

impl ContinuationDoc {
    /// Recompute the summary fields from the segments.
    pub fn summarise(&mut self) {
        self.segments
            .sort_by(|a, b| a.lo.partial_cmp(&b.lo).unwrap_or(std::cmp::Ordering::Equal));
        let [lo, hi] = self.range;
        self.certified_fraction = certified_fraction(&self.segments, lo, hi);
        self.certified_length = self.certified_fraction * (hi - lo);
        self.segments_total = self.segments.len();
        self.segments_certified = self
            .segments
            .iter()
            .filter(|s| s.outcome == SegmentOutcome::Certified)
            .count();
    }

    /// Whether every part of the range is certified and admissible.
    pub fn complete(&self) -> bool {
        let [lo, hi] = self.range;
        let mut at = lo;
        for s in &self.segments {
            if !s.counts() || s.lo > at {
                return false;
            }
            at = at.max(s.hi);
        }
        at >= hi
    }
}

/// The part `i` of `n` of `[lo, hi]` (the same doubles in every shard, so the parts tile).
pub fn shard_range(lo: f64, hi: f64, i: usize, n: usize) -> [f64; 2] {
    let at = |k: usize| {
        if k == 0 {
            lo
        } else if k >= n {
            hi
        } else {
            lo + (hi - lo) * k as f64 / n as f64
        }
    };
    [at(i), at(i + 1)]
}

/// Join the documents of shards `0..n` of one run into one document over the whole range.
pub fn merge(docs: &[ContinuationDoc]) -> Result<ContinuationDoc, String> {
    let first = docs.first().ok_or("nothing to merge")?;
    let n = match first.shard {
        Some([_, n]) => n,
        None => return Err("the first document is not a shard".into()),
    };
    let mut seen = vec![false; n];
    for d in docs {
        if d.format != FORMAT || d.format_version != FORMAT_VERSION {
            return Err("not a continuation document of this version".into());
        }
        let same = d.parameter == first.parameter
            && d.from == first.from
            && d.to == first.to
            && d.full_range == first.full_range
            && d.params_toml == first.params_toml
            && d.settings == first.settings;
        if !same {
            return Err("the documents come from different runs (parameter, range, file or settings differ)".into());
        }
        match d.shard {
            Some([i, m]) if m == n && i < n => {
                if seen[i] {
                    return Err(format!("shard {i}/{n} appears twice"));
                }
                if d.range != shard_range(d.full_range[0], d.full_range[1], i, n) {
                    return Err(format!(
                        "shard {i}/{n} does not cover its part of the range"
                    ));
                }
                seen[i] = true;
            }
            _ => return Err("the documents are not shards of one split".into()),
        }
    }
    if let Some(i) = seen.iter().position(|s| !s) {
        return Err(format!("shard {i}/{n} is missing"));
    }
    let mut out = first.clone();
    out.shard = None;
    out.range = first.full_range;
    out.segments = docs.iter().flat_map(|d| d.segments.clone()).collect();
    out.seconds = docs.iter().map(|d| d.seconds).sum();
    out.threads = docs.iter().map(|d| d.threads).sum();
    out.summarise();
    Ok(out)
}

/// One checked claim of a continuation document.
#[derive(Clone, Debug, Serialize)]
pub struct Check {
    pub claim: String,
    pub holds: bool,
    pub detail: String,
}

/// Re-check a continuation document: every certified segment re-proved (in parallel), the
/// segments inside the range and disjoint, and the claimed fraction no larger than what the
/// re-proved segments cover. `Err` means the document is malformed.
pub fn verify_doc(
    doc: &ContinuationDoc,
    params: &Params<I>,
    index: usize,
    progress: impl Fn() + Sync,
) -> Result<Vec<Check>, String> {
    use rayon::prelude::*;
    if doc.format != FORMAT || doc.format_version != FORMAT_VERSION {
        return Err(format!(
            "not a {FORMAT} document of version {FORMAT_VERSION}"
        ));
    }
    let settings = doc.settings.settings();
    let [lo, hi] = doc.range;
    let mut checks = Vec::new();
    // The range the document speaks of is the one asked for: the doubles enclosing the decimals
    // `from` and `to` (or this shard's part of them), not a narrower one.
    let full = match (I::from_decimal(&doc.from), I::from_decimal(&doc.to)) {
        (Ok(a), Ok(b)) => [a.inf(), b.sup()],
        _ => return Err("`from` and `to` must be decimals".into()),
    };
    let expected = match doc.shard {
        Some([i, n]) if i < n => shard_range(full[0], full[1], i, n),
        Some(_) => return Err("a malformed shard".into()),
        None => full,
    };
    checks.push(Check {
        claim: format!("the range is [{}, {}]", doc.from, doc.to),
        holds: doc.full_range == full && doc.range == expected,
        detail: format!(
            "document range {:?} (whole {:?}); the decimals give {expected:?} (whole {full:?})",
            doc.range, doc.full_range
        ),
    });
    let mut sorted = doc.segments.clone();
    sorted.sort_by(|a, b| a.lo.partial_cmp(&b.lo).unwrap_or(std::cmp::Ordering::Equal));
    let disjoint = sorted.windows(2).all(|w| w[0].hi <= w[1].lo);
    let inside = sorted
        .iter()
        .all(|s| s.lo >= lo && s.hi <= hi && s.lo < s.hi);
    checks.push(Check {
        claim: "the segments are disjoint and inside the range".into(),
        holds: disjoint && inside,
        detail: format!("{} segments in [{lo}, {hi}]", sorted.len()),
    });
    let results: Vec<(usize, Result<(), String>)> = sorted
        .par_iter()
        .enumerate()
        .filter(|(_, s)| s.outcome == SegmentOutcome::Certified)
        .map(|(i, s)| {
            let r = verify_segment(params, index, s, &settings);
            progress();
            (i, r)
        })
        .collect();
    let mut reproved = vec![false; sorted.len()];
    for (i, r) in &results {
        let s = &sorted[*i];
        reproved[*i] = r.is_ok();
        checks.push(Check {
            claim: format!(
                "segment [{}, {}] holds a unique gait in its tube",
                s.lo, s.hi
            ),
            holds: r.is_ok(),
            detail: match r {
                Ok(()) => format!(
                    "re-proved; admissible {:?}, unilateral {:?}",
                    s.admissible, s.unilateral
                ),
                Err(e) => e.clone(),
            },
        });
    }
    let proved: Vec<Segment> = sorted
        .iter()
        .zip(&reproved)
        .filter(|(_, ok)| **ok)
        .map(|(s, _)| s.clone())
        .collect();
    let fraction = certified_fraction(&proved, lo, hi);
    checks.push(Check {
        claim: format!("certified_fraction = {}", doc.certified_fraction),
        holds: disjoint && doc.certified_fraction <= fraction * (1.0 + 1e-12) + 1e-300,
        detail: format!("the re-proved admissible segments cover {fraction}"),
    });
    Ok(checks)
}
