//! The continuation's computation: the branch tracked in doubles, each segment's tube proved
//! by the parametric Krawczyk test with its conditions, the width controller, the pieces and
//! their coverage, and the re-proof of one stored segment (module [`super`] for the theorem).

use super::{branch::*, width::*};
use crate::arith::interval::Interval as I;
use crate::flow::enclose::{
    EncloseSettings, FlowEncloser, LohnerSet, MapEnclosure, ParameterDirection,
};
use crate::flow::taylor::WalkerSeries;
use crate::models::gomes_ruina::{self as model, Params};
use crate::prove::certify::{self, Verdict};
pub use crate::prove::document::Check;
use crate::prove::krawczyk::{self, inverse2, KrawczykOutcome};
use crate::studies::search::{self, TaylorControl};
use serde::{Deserialize, Serialize};

/// `E`: the initial state's Jacobian with respect to `(half_phi, torso_rate)`.
pub const EMBEDDING: [[f64; 2]; 6] = [
    [1.0, 0.0],
    [-1.0, 0.0],
    [0.0, 0.0],
    [0.0, 0.0],
    [0.0, 0.0],
    [0.0, 1.0],
];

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
#[serde(deny_unknown_fields)]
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
    /// `‖I − C·DH‖∞` of the proving run (a record: it depends on `C`, which steers).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contraction: Option<f64>,
    /// The paper's conditions over the tube (lift-off, transversal and first crossing):
    /// holds, violated (lift-off certainly not positive) or undecided.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub admissible: Option<Verdict>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unilateral: Option<Verdict>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lift_off_acceleration: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normal_force_min: Option<[f64; 2]>,
    /// Whether the swing foot stays above the ground (violated: scuffing), and an enclosure of
    /// its minimum height over the half step. Absent in documents written before the claim.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clearance: Option<Verdict>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub swing_foot_height_min: Option<[f64; 2]>,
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
            clearance: None,
            swing_foot_height_min: None,
            half_phi: None,
            torso_rate: None,
            seconds: 0.0,
        }
    }

    /// Certified, and admissible by the paper's conditions.
    pub fn counts(&self) -> bool {
        self.outcome == SegmentOutcome::Certified && self.admissible == Some(Verdict::Holds)
    }

    /// Certified, and the paper's conditions proved to fail.
    pub fn proved_inadmissible(&self) -> bool {
        self.outcome == SegmentOutcome::Certified && self.admissible == Some(Verdict::Violated)
    }

    pub fn width(&self) -> f64 {
        self.hi - self.lo
    }
}

pub(super) fn pair(x: I) -> [f64; 2] {
    [x.inf(), x.sup()]
}

/// `Ok` when the claimed `[a, b]` contains the recomputed `[lo, hi]`.
pub(super) fn inside_pair(
    name: &str,
    got: [f64; 2],
    claimed: Option<[f64; 2]>,
) -> Result<(), String> {
    match claimed {
        Some([a, b]) if a <= got[0] && got[1] <= b => Ok(()),
        _ => Err(format!(
            "{name}: the recomputed [{}, {}] is not inside the claimed {claimed:?}",
            got[0], got[1]
        )),
    }
}

/// The interval parameters of a segment: `params` with parameter `index` = `[lo, hi]`.
pub(super) fn segment_params(
    params: &Params<I>,
    index: usize,
    lo: f64,
    hi: f64,
) -> Option<Params<I>> {
    let mut a = params.to_array();
    a[index] = I::new(lo, hi)?;
    Some(Params::from_array(a))
}

/// What the C¹ run over a tube proved.
pub(super) struct TubeProof {
    krawczyk: KrawczykOutcome,
    contraction: f64,
    /// The contraction in `Y`'s own scale (steering).
    scaled: f64,
    conditions: Option<certify::Conditions>,
    tube: [I; 2],
}

/// The encloser of a segment's tube, and its parameter offset `Δ ∋ κ − κ0`.
pub(super) struct Tube<'a> {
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

    /// The C¹ run over the tube with offset box `y`; with `thin`, the thin tube `y = 0` is
    /// carried through the same run ([`LohnerSet::inner`]), and its `H` is `G(0, κ)`.
    fn run(&self, y: [I; 2], thin: bool) -> Result<MapEnclosure, String> {
        let mut set = self.set(y);
        if thin {
            let x0 = model::symmetric_initial_state(I::point(self.root[0]), I::point(self.root[1]));
            set = set.with_inner(&x0);
        }
        self.enc
            .enclose_set(set, &EMBEDDING, true, |_| {})
            .map_err(|e| format!("the C¹ enclosure over the tube: {e}"))
    }

    /// Krawczyk from `G(0, κ)` and the C¹ run `e` over the tube with offset box `y`, and (if
    /// unique) the conditions.
    fn conclude(
        &self,
        sp: &Params<I>,
        g0: [I; 2],
        y: [I; 2],
        c: [[f64; 2]; 2],
        e: &MapEnclosure,
    ) -> Result<TubeProof, String> {
        let dh = e.dh.ok_or("no DH from the C¹ run")?;
        let k = krawczyk::krawczyk([0.0, 0.0], g0, c, dh, y);
        let contraction = krawczyk::contraction(&c, &dh);
        let scaled = krawczyk::scaled_contraction(&c, &dh, [y[0].mag(), y[1].mag()]);
        let tube = [
            I::point(self.root[0]) + I::point(self.tangent[0]) * self.offset + y[0],
            I::point(self.root[1]) + I::point(self.tangent[1]) * self.offset + y[1],
        ];
        let conditions = k.is_unique().then(|| certify::conditions(sp, tube, e));
        Ok(TubeProof {
            krawczyk: k,
            contraction,
            scaled,
            conditions,
            tube,
        })
    }

    /// The C¹ run over the tube with offset box `y`, Krawczyk, and (if unique) the conditions.
    fn prove(
        &self,
        sp: &Params<I>,
        g0: [I; 2],
        y: [I; 2],
        c: [[f64; 2]; 2],
    ) -> Result<TubeProof, String> {
        self.conclude(sp, g0, y, c, &self.run(y, false)?)
    }

    /// [`Self::prove`] with `G(0, κ)` from the same run (the thin tube carried beside the
    /// tube); also returns `G(0, κ)` and the run.
    fn prove_with_thin(
        &self,
        sp: &Params<I>,
        y: [I; 2],
        c: [[f64; 2]; 2],
    ) -> Result<(TubeProof, [I; 2], MapEnclosure), String> {
        let e = self.run(y, true)?;
        let g0 = e.inner_h.ok_or("no G(0, κ) from the thin tube")?;
        Ok((self.conclude(sp, g0, y, c, &e)?, g0, e))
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
    certify_segment_near(params, index, lo, hi, bp, settings, None).0
}

/// [`certify_segment`], with a guess at the radii of `Y` (steering; for example the last
/// segment's, scaled to this width by [`scaled_radius`]). With a guess, the first run carries
/// the thin tube beside the tube ([`LohnerSet::inner`]), so `G(0, [κ])` and `D_yG` come from
/// one run instead of two; if `K(Y) ⊄ int Y`, `Y` is rebuilt from that `G(0, [κ])` as without a
/// guess. Three C¹ runs at most. Also returns what the attempt measured, to steer the next.
pub fn certify_segment_near(
    params: &Params<I>,
    index: usize,
    lo: f64,
    hi: f64,
    bp: &BranchPoint,
    settings: &EncloseSettings,
    guess: Option<[f64; 2]>,
) -> (Segment, Steering) {
    let start = std::time::Instant::now();
    let mut steering = Steering::default();
    let fail = |why: String| {
        let mut s = Segment::unproved(lo, hi, bp, SegmentOutcome::NotCertified, why);
        s.seconds = start.elapsed().as_secs_f64();
        s
    };
    let Some(c) = inverse2(bp.dh) else {
        return (
            fail("DH is singular at the f64 branch point (a fold?)".into()),
            steering,
        );
    };
    let Some(sp) = segment_params(params, index, lo, hi) else {
        return (fail("empty parameter interval".into()), steering);
    };
    let tube = match Tube::new(&sp, index, bp.kappa, bp.root, bp.tangent, settings) {
        Ok(t) => t,
        Err(e) => return (fail(e), steering),
    };
    // The rounding floor of Y's radii.
    let floor = [
        1e-15 * (1.0 + bp.root[0].abs()),
        1e-15 * (1.0 + bp.root[1].abs()),
    ];
    // Y from 2 |C·G(0, [κ])|.
    let from_g0 = |g0: &[I; 2]| -> [f64; 2] {
        std::array::from_fn(|i| {
            let cg = (I::point(c[i][0].abs()) * I::point(g0[0].mag())
                + I::point(c[i][1].abs()) * I::point(g0[1].mag()))
            .sup();
            2.0 * cg + floor[i]
        })
    };
    // What this attempt measured, with `2 |C·G(0, [κ])|` once `G(0, [κ])` is known.
    let measured = |g0: &Option<[I; 2]>, s: Steering| Steering {
        needed: g0.as_ref().map(from_g0),
        ..s
    };
    let guess = guess.filter(|g| g.iter().all(|r| r.is_finite() && *r > 0.0));
    let (mut g0, mut radius) = match guess {
        Some(g) => (None, [g[0].max(floor[0]), g[1].max(floor[1])]),
        None => match tube.g0() {
            Ok(g) => (Some(g), from_g0(&g)),
            Err(e) => return (fail(e), steering),
        },
    };
    let mut last = String::new();
    for _attempt in 0..3 {
        let (Some(y0), Some(y1)) = (I::new(-radius[0], radius[0]), I::new(-radius[1], radius[1]))
        else {
            return (
                fail("non-finite offset box".into()),
                measured(&g0, steering),
            );
        };
        let y = [y0, y1];
        let (proof, guessed) = match g0 {
            Some(g) => (tube.prove(&sp, g, y, c), false),
            None => match tube.prove_with_thin(&sp, y, c) {
                Ok((p, g, _)) => {
                    g0 = Some(g);
                    (Ok(p), true)
                }
                // The guessed Y may be what failed (too wide for an a-priori enclosure): go on
                // from the thin tube's own run, as without a guess.
                Err(e) => match tube.g0() {
                    Ok(g) => {
                        g0 = Some(g);
                        radius = from_g0(&g);
                        last = e;
                        continue;
                    }
                    Err(_) => (Err(e), true),
                },
            },
        };
        let proof = match proof {
            Ok(p) => {
                steering.scaled_contraction = Some(p.scaled);
                p
            }
            Err(e) => return (fail(e), measured(&g0, steering)),
        };
        if let (true, Some(cond)) = (proof.krawczyk.is_unique(), &proof.conditions) {
            let segment = Segment {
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
                admissible: Some(cond.admissibility()),
                unilateral: Some(cond.unilateral),
                lift_off_acceleration: Some(pair(cond.lift_off_acceleration)),
                normal_force_min: Some(cond.stance_normal_force_min),
                clearance: Some(cond.clearance),
                swing_foot_height_min: Some(cond.swing_height_min),
                half_phi: Some(pair(proof.tube[0])),
                torso_rate: Some(pair(proof.tube[1])),
                seconds: start.elapsed().as_secs_f64(),
            };
            return (segment, measured(&g0, steering));
        }
        last = match &proof.krawczyk {
            KrawczykOutcome::Inconclusive { reason, .. } => reason.clone(),
            KrawczykOutcome::NoZero { .. } => "K(Y) ∩ Y is empty: no gait in the tube".into(),
            KrawczykOutcome::Unique { .. } => "unique, but the conditions are missing".into(),
        };
        let k = proof.krawczyk.k();
        let grown = |r: [f64; 2]| [r[0].max(1.5 * k[0].mag()), r[1].max(1.5 * k[1].mag())];
        radius = match (guessed, g0.as_ref()) {
            // A guessed Y that did not contract was too wide: start again from G(0, [κ]).
            (true, Some(g)) if proof.contraction >= 1.0 => from_g0(g),
            (true, Some(g)) => grown(from_g0(g)),
            _ if proof.contraction >= 1.0 => break,
            _ => grown(radius),
        };
    }
    (fail(last), measured(&g0, steering))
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
    // G(0, κ) from the thin tube carried through the C¹ run; if Krawczyk fails with it, also
    // from a run of its own (as documents written before this were proved), intersected: both enclose it.
    let (mut proof, g0, e) = tube.prove_with_thin(&sp, y, c)?;
    if !proof.krawczyk.is_unique() {
        let own = tube.g0()?;
        let both = [g0[0].intersect(own[0]), g0[1].intersect(own[1])];
        let [Some(a), Some(b)] = both else {
            return Err("two enclosures of G(0, κ) are disjoint (one of them is wrong)".into());
        };
        proof = tube.conclude(&sp, [a, b], y, c, &e)?;
    }
    if !proof.krawczyk.is_unique() {
        return Err(format!(
            "K(Y) ⊄ int Y on [{}, {}] (‖I − C·DH‖∞ = {:.3e})",
            seg.lo, seg.hi, proof.contraction
        ));
    }
    let cond = proof.conditions.expect("computed when unique");
    if seg.admissible != Some(cond.admissibility()) {
        return Err(format!(
            "admissible is claimed {:?} but recomputes to {:?}",
            seg.admissible,
            cond.admissibility()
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
    if let Some(c) = seg.clearance {
        if c != cond.clearance {
            return Err(format!(
                "clearance is claimed {c} but recomputes to {}",
                cond.clearance
            ));
        }
        inside_pair(
            "minimum swing-foot height",
            cond.swing_height_min,
            seg.swing_foot_height_min,
        )?;
    } else if seg.swing_foot_height_min.is_some() {
        return Err("swing_foot_height_min without a clearance verdict".into());
    }
    let [f_lo, f_hi] = cond.stance_normal_force_min;
    match seg.normal_force_min {
        Some([a, b]) if a <= f_lo && f_hi <= b => {}
        claimed => {
            return Err(format!(
                "normal force minimum: the recomputed [{f_lo}, {f_hi}] is not inside the claimed {claimed:?}"
            ))
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::document::*;
    use super::*;
    use crate::prove::continuation::*;

    /// A branch whose segments certify while the scaled contraction
    /// `s = 0.5 (w / w*)^3.3 + 0.001` stays below ½ (as the walker's at spring 1.3, with
    /// `w* = 2.6e-4`): the controller's attempts from a cold start at `first`.
    fn controlled_attempts(first: f64, n: usize) -> Vec<(f64, bool)> {
        let limit = 2.6e-4;
        let mut control = WidthControl::new(first, 1e-9, 1e-3);
        (0..n)
            .map(|_| {
                let w = control.width;
                let s = 0.5 * (w / limit).powf(3.3) + 0.001;
                let ok = s < 0.5;
                if ok {
                    control.certified(w, Some(s));
                } else {
                    control.failed(w, Some(s));
                }
                (w, ok)
            })
            .collect()
    }

    #[test]
    fn the_width_control_settles_near_the_limit_with_few_failures() {
        for first in [1e-5, 1e-4, 1e-3] {
            let attempts = controlled_attempts(first, 200);
            let failures = attempts.iter().filter(|a| !a.1).count();
            assert!(
                failures <= 3,
                "from {first:e}: {failures} failures in 200 attempts"
            );
            let late: Vec<f64> = attempts[20..].iter().filter(|a| a.1).map(|a| a.0).collect();
            let mean = late.iter().sum::<f64>() / late.len() as f64;
            assert!(
                mean > 0.9 * 2.6e-4,
                "from {first:e}: mean certified width {mean:e}"
            );
            // The limit is reached within five attempts.
            assert!(
                attempts[..5].iter().any(|a| a.1 && a.0 > 0.8 * 2.6e-4),
                "from {first:e}: {attempts:?}"
            );
        }
    }

    #[test]
    fn a_failure_shrinks_the_width_below_the_segment_that_failed() {
        // At a piece's end the segment taken may be wider than the controller's width: a
        // failure there must still shrink the next one, or the same remainder is retried forever.
        // (the segment that failed, its scaled contraction, the largest next width allowed)
        for (failed, scaled, most) in [
            (1.8e-4, None, 0.25 * 1.8e-4),
            (5e-5, None, 0.25 * 5e-5),
            (1.8e-4, Some(0.45), 0.9 * 1.8e-4),
            (1.8e-4, Some(4.0), 0.5 * 1.8e-4),
        ] {
            let mut control = WidthControl::new(1e-4, 1e-9, 1e-3);
            control.failed(failed, scaled);
            assert!(
                control.width <= most * (1.0 + 1e-12),
                "after {failed:e} failed: {}",
                control.width
            );
        }
        // After a success, a failure without a measurement takes 0.7 of the width.
        let mut control = WidthControl::new(1e-4, 1e-9, 1e-3);
        control.certified(1e-4, Some(0.39));
        control.failed(1.8e-4, None);
        assert!(control.width <= 0.7 * 1.8e-4 * (1.0 + 1e-12));
    }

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

    fn segment(lo: f64, hi: f64, outcome: SegmentOutcome, admissible: Option<Verdict>) -> Segment {
        let bp = BranchPoint {
            kappa: lo,
            root: [0.0; 2],
            tangent: [0.0; 2],
            dh: [[1.0, 0.0], [0.0, 1.0]],
        };
        let mut s = Segment::unproved(lo, hi, &bp, outcome, String::new());
        s.admissible = admissible;
        s
    }

    #[test]
    fn verdict_boundaries_span_the_undecided_segments_between_decided_ones() {
        use SegmentOutcome::{Certified, NotCertified};
        use Verdict::{Holds, Undecided, Violated};
        let run = |v: &[Option<Verdict>], gap_at: Option<usize>, broken: Option<usize>| {
            let segs: Vec<Segment> = v
                .iter()
                .enumerate()
                .map(|(i, &a)| {
                    let lo = i as f64 + if gap_at == Some(i) { 0.5 } else { 0.0 };
                    let outcome = if broken == Some(i) {
                        NotCertified
                    } else {
                        Certified
                    };
                    segment(lo, i as f64 + 1.0, outcome, a)
                })
                .rev()
                .collect();
            verdict_boundaries(&segs)
        };
        let v = [
            Some(Violated),
            Some(Violated),
            Some(Undecided),
            Some(Undecided),
            Some(Holds),
            Some(Holds),
            Some(Violated),
        ];
        let b = run(&v, None, None);
        assert_eq!(b.len(), 2, "{b:?}");
        assert_eq!(
            (b[0].before, b[0].after, b[0].lo, b[0].hi),
            (Violated, Holds, 2.0, 4.0)
        );
        assert_eq!(
            (b[1].before, b[1].after, b[1].lo, b[1].hi),
            (Holds, Violated, 6.0, 6.0)
        );
        assert_eq!(b[0].width(), 2.0);
        // A gap, or a segment not certified, between the decided ones: nothing is located there.
        assert_eq!(run(&v, Some(3), None).len(), 1);
        assert_eq!(run(&v, None, Some(2)).len(), 1);
        assert!(run(&v[..4], None, None).is_empty());
    }

    #[test]
    fn the_fraction_counts_only_certified_admissible_segments() {
        let a = segment(0.0, 0.5, SegmentOutcome::Certified, Some(Verdict::Holds));
        let b = segment(
            0.5,
            0.75,
            SegmentOutcome::Certified,
            Some(Verdict::Violated),
        );
        let c = segment(0.75, 1.0, SegmentOutcome::NotCertified, None);
        assert_eq!(certified_fraction(&[a, b, c], 0.0, 1.0), 0.5);
    }

    #[test]
    fn coverage_is_exact_a_one_double_gap_is_a_gap() {
        use SegmentOutcome::Certified;
        let h = Some(Verdict::Holds);
        let gap = 0.5f64.next_up();
        let with_gap = [
            segment(0.0, 0.5, Certified, h),
            segment(gap, 1.0, Certified, h),
        ];
        let cov = Coverage::of(&with_gap, 0.0, 1.0);
        assert_eq!(cov.admissible, vec![[0.0, 0.5], [gap, 1.0]]);
        assert!(!cov.admissible_everywhere(0.0, 1.0));
        let adjacent = [
            segment(0.5, 1.0, Certified, h),
            segment(0.0, 0.5, Certified, h),
        ];
        let cov = Coverage::of(&adjacent, 0.0, 1.0);
        assert_eq!(cov.admissible, vec![[0.0, 1.0]]);
        assert!(cov.admissible_everywhere(0.0, 1.0));
        let mixed = [
            segment(0.0, 0.25, Certified, Some(Verdict::Violated)),
            segment(0.25, 0.5, Certified, Some(Verdict::Undecided)),
            segment(0.5, 1.0, Certified, h),
        ];
        let cov = Coverage::of(&mixed, 0.0, 1.0);
        assert_eq!(cov.certified, vec![[0.0, 1.0]]);
        assert_eq!(cov.admissible, vec![[0.5, 1.0]]);
        assert_eq!(cov.inadmissible, vec![[0.0, 0.25]]);
    }

    #[test]
    fn a_sample_holds_every_verdict_boundary_and_depends_on_the_seed() {
        use SegmentOutcome::Certified;
        let v = |i: usize| {
            if i < 10 {
                Verdict::Violated
            } else {
                Verdict::Holds
            }
        };
        let segs: Vec<Segment> = (0..40)
            .map(|i| segment(i as f64, i as f64 + 1.0, Certified, Some(v(i))))
            .collect();
        let pick = |seed: &str| {
            selected(
                &segs,
                &Selection::Sample {
                    count: 3,
                    seed: seed.into(),
                },
            )
        };
        let a = pick("commit-a");
        for i in [0, 9, 10, 39] {
            assert!(a[i], "boundary segment {i} is re-proved");
        }
        assert_eq!(a.iter().filter(|p| **p).count(), 4 + 3);
        assert_eq!(a, pick("commit-a"), "deterministic");
        assert_ne!(a, pick("commit-b"), "another commit, another sample");
        assert!(selected(&segs, &Selection::All).iter().all(|p| *p));
    }
}
