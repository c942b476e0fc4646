//! Certificates: what is written, read and re-verified.
//!
//! A certificate is JSON holding everything needed to re-check the claim without trusting the
//! run that wrote it: the parameter file's text, the boxes and the steering values (`m`, `C`)
//! exactly (as round-trip decimals of doubles, parsed back with correct rounding), the settings,
//! the tool version, and the claimed enclosures. [`verify`] recomputes every enclosure from the
//! stored parameter text with the current code and checks that each lies inside the claimed one
//! and that `K(X) ⊂ int X`. A certificate whose parameters were changed consistently therefore
//! fails on the recomputation itself, not on a hash.

use crate::arith::interval::Interval as I;
use crate::flow::enclose::{EncloseSettings, FlowEncloser, Wrapping};
use crate::models::gomes_ruina::params::ParamFile;
use crate::prove::certify::{self, Certification, Verdict};
pub use crate::prove::document::Check;
use crate::prove::document::{field, Field, Kind};
use crate::prove::krawczyk::{self, KrawczykOutcome};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The certificate format's name and version.
pub const FORMAT: &str = "walker-prove certificate";
pub const FORMAT_VERSION: u32 = 2;

/// An interval as two round-trip decimal strings.
pub type IText = [String; 2];

fn f2s(x: f64) -> String {
    format!("{x:?}")
}

fn i2t(x: I) -> IText {
    [f2s(x.inf()), f2s(x.sup())]
}

/// The settings that make the recomputation deterministic.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SettingsRecord {
    pub order: usize,
    /// Taylor order of the flow's Jacobian.
    #[serde(default)]
    pub jacobian_order: Option<usize>,
    /// Taylor order of the flow's Jacobian in the point enclosure.
    #[serde(default)]
    pub point_jacobian_order: Option<usize>,
    pub step_tolerance: String,
    pub wrapping: String,
    pub max_condition: String,
    pub max_steps: usize,
    pub t_max: String,
    /// Working precision (bits) of the point enclosure of `H(m)`: 53 is double.
    pub precision: u32,
    /// With `precision > 53`: the Taylor order of the extended-precision point enclosure.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub precision_order: Option<usize>,
    /// With `precision > 53`: its Jorba–Zou step tolerance.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub precision_step_tolerance: Option<String>,
}

/// The claims of a certificate.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Claims {
    /// A unique zero of H in `box`.
    pub certified: bool,
    /// The paper's conditions over `box`: hold, violated (lift-off certainly not positive), or
    /// undecided. Only a certified certificate has a verdict other than undecided.
    pub admissible: Verdict,
    #[serde(rename = "box")]
    pub box_: [IText; 2],
    /// `K(box)`, claimed to lie in the interior of `box`.
    pub krawczyk_image: [IText; 2],
    pub h_at_m: [IText; 2],
    /// The box over which `DH` was enclosed for the tight box's Krawczyk test (it contains the
    /// tight box; the conditions are enclosed over it too).
    pub dh_box: [IText; 2],
    pub isolating_box: Option<[IText; 2]>,
    pub isolating_krawczyk_image: Option<[IText; 2]>,
    pub half_period: IText,
    pub lift_off_acceleration: IText,
    pub transversal_rate: IText,
    pub unilateral: Verdict,
    pub stance_normal_force_min: [String; 2],
    /// Where the ground must pull, when unilateral contact fails.
    pub pull_time: Option<IText>,
    pub pull_force: Option<IText>,
    pub friction_ratio_max: Option<String>,
    /// Whether the swing foot stays above the ground over the half step (violated: scuffing).
    pub clearance: Verdict,
    /// Where the swing foot is certainly below the ground, when clearance is violated.
    pub scuff_time: Option<IText>,
    pub scuff_height: Option<IText>,
    /// An enclosure of the minimum swing-foot height over the half step.
    pub swing_foot_height_min: [String; 2],
    /// The box lies inside the rounding intervals of the guess's digits.
    pub digits_proved: [bool; 2],
    pub digits_intervals: [IText; 2],
}

/// A certificate file.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Certificate {
    pub format: String,
    pub format_version: u32,
    pub tool_version: String,
    /// The theorem in words, generated from the claims ([`statement`]).
    pub statement: String,
    /// The parameter file, verbatim.
    pub params_text: String,
    pub settings: SettingsRecord,
    /// The steering point `m` and preconditioner `C` (they steer; the claims hold for the values
    /// stored, whatever they are).
    pub m: [String; 2],
    pub c: [[String; 2]; 2],
    pub claims: Claims,
    /// Informational: steps of the point and box runs, time taken.
    pub point_steps: usize,
    pub box_steps: usize,
    pub seconds: f64,
}

/// Why a certificate could not be read.
#[derive(Debug, Error)]
pub enum CertificateError {
    #[error("cannot read {path}: {message}")]
    Io { path: String, message: String },
    #[error("malformed certificate {path}: {message}")]
    Malformed { path: String, message: String },
}

fn wrapping_name(w: Wrapping) -> &'static str {
    w.name()
}

/// The theorem in words, generated from the claims: each sentence states only what a claim
/// that `verify` recomputes says.
pub fn statement(cl: &Claims) -> String {
    if !cl.certified {
        return "No theorem: the Krawczyk test did not prove a zero of H in box.".into();
    }
    let mut s =
        "For the model parameters enclosed exactly as written in params_text, the shooting \
map H(a, w) = (θ2(t*), θ3(t*) − π) has exactly one zero in box (half_phi × torso_rate); for every \
point of box the first crossing of θ1 = 0 is transversal (θ̇1 in transversal_rate) and happens at \
t* in half_period."
            .to_string();
    if cl.isolating_box.is_some() {
        s += " The zero is also the only one in isolating_box.";
    }
    s += match cl.admissible {
        Verdict::Holds => {
            " The paper's conditions hold: the lift-off acceleration, enclosed in \
lift_off_acceleration, is positive on all of box."
        }
        Verdict::Violated => {
            " The paper's conditions fail: the lift-off acceleration, enclosed in \
lift_off_acceleration, is not positive on box."
        }
        Verdict::Undecided => {
            " Whether the paper's conditions hold is not decided (lift-off \
acceleration in lift_off_acceleration)."
        }
    };
    s += match cl.unilateral {
        Verdict::Holds => {
            " Unilateral contact holds: the stance normal force stays positive over \
the half step (its minimum in stance_normal_force_min), and the friction it needs is at most \
friction_ratio_max."
        }
        Verdict::Violated => {
            " Unilateral contact fails: the stance normal force is certainly \
negative (in pull_force) over pull_time, so the ground must pull."
        }
        Verdict::Undecided => {
            " Whether the stance normal force stays positive is not decided \
(its minimum in stance_normal_force_min)."
        }
    };
    s += match cl.clearance {
        Verdict::Holds => " The swing foot stays above the ground over the step.",
        Verdict::Violated => {
            " The swing foot passes below the ground (scuffing): its height is \
certainly negative (in scuff_height) over scuff_time; its minimum over the half step lies in \
swing_foot_height_min."
        }
        Verdict::Undecided => {
            " Whether the swing foot stays above the ground is not decided (its \
minimum height over the half step in swing_foot_height_min)."
        }
    };
    let names = ["half_phi", "torso_rate"];
    for (i, name) in names.iter().enumerate() {
        if cl.digits_proved[i] {
            s += &format!(
                " The guess's digits of {name} are proved: box lies inside their rounding \
interval digits_intervals[{i}]."
            );
        }
    }
    s
}

impl Certificate {
    /// Build a certificate from a certification run.
    pub fn from_run(pf: &ParamFile, run: &Certification) -> Self {
        let s = &run.settings;
        let (x, k) = match &run.tight {
            KrawczykOutcome::Unique { x, k }
            | KrawczykOutcome::NoZero { x, k }
            | KrawczykOutcome::Inconclusive { x, k, .. } => (*x, *k),
        };
        let (ix, ik) = match &run.isolating {
            Some(KrawczykOutcome::Unique { x, k }) => (Some(x.map(i2t)), Some(k.map(i2t))),
            _ => (None, None),
        };
        let cond = &run.conditions;
        Certificate {
            format: FORMAT.into(),
            format_version: FORMAT_VERSION,
            tool_version: env!("CARGO_PKG_VERSION").into(),
            statement: String::new(),
            params_text: pf.source.clone(),
            settings: SettingsRecord {
                order: s.order,
                jacobian_order: Some(s.jacobian_order),
                point_jacobian_order: Some(s.point_jacobian_order),
                step_tolerance: f2s(s.step_tolerance),
                wrapping: wrapping_name(s.wrapping).into(),
                max_condition: f2s(s.max_condition),
                max_steps: s.max_steps,
                t_max: f2s(s.t_max),
                precision: run.precision,
                precision_order: run.mp_settings.as_ref().map(|m| m.order),
                precision_step_tolerance: run.mp_settings.as_ref().map(|m| f2s(m.step_tolerance)),
            },
            m: run.m.map(f2s),
            c: run.c.map(|row| row.map(f2s)),
            claims: Claims {
                certified: run.certified(),
                admissible: if run.certified() {
                    cond.admissibility()
                } else {
                    Verdict::Undecided
                },
                box_: x.map(i2t),
                krawczyk_image: k.map(i2t),
                h_at_m: run.h_m.map(i2t),
                dh_box: run.dh_box.map(i2t),
                isolating_box: ix,
                isolating_krawczyk_image: ik,
                half_period: i2t(cond.half_period),
                lift_off_acceleration: i2t(cond.lift_off_acceleration),
                transversal_rate: i2t(cond.transversal_rate),
                unilateral: cond.unilateral,
                stance_normal_force_min: cond.stance_normal_force_min.map(f2s),
                pull_time: cond.pull.as_ref().map(|p| i2t(p.time)),
                pull_force: cond.pull.as_ref().map(|p| i2t(p.force)),
                friction_ratio_max: cond.friction_ratio_max.map(f2s),
                clearance: cond.clearance,
                scuff_time: cond.scuff.as_ref().map(|w| i2t(w.time)),
                scuff_height: cond.scuff.as_ref().map(|w| i2t(w.height)),
                swing_foot_height_min: cond.swing_height_min.map(f2s),
                digits_proved: run.digits.inside,
                digits_intervals: run.digits.intervals.map(i2t),
            },
            point_steps: run.point_steps,
            box_steps: run.box_steps,
            seconds: run.seconds,
        }
        .with_statement()
    }

    /// The certificate with its statement generated from its claims.
    pub fn with_statement(mut self) -> Self {
        self.statement = statement(&self.claims);
        self
    }

    /// Read a certificate file.
    pub fn read(path: &str) -> Result<Self, CertificateError> {
        let text = std::fs::read_to_string(path).map_err(|e| CertificateError::Io {
            path: path.into(),
            message: e.to_string(),
        })?;
        Self::parse(path, &text)
    }

    /// Parse a certificate's text (`path` names it in messages). Unknown fields are refused.
    pub fn parse(path: &str, text: &str) -> Result<Self, CertificateError> {
        let malformed = |message: String| CertificateError::Malformed {
            path: path.into(),
            message,
        };
        let value: serde_json::Value =
            serde_json::from_str(text).map_err(|e| malformed(e.to_string()))?;
        crate::prove::document::check_fields(&value, FIELDS).map_err(malformed)?;
        // Typed from the text (not the value) so that an error names its line and column.
        let c: Certificate = serde_json::from_str(text).map_err(|e| malformed(e.to_string()))?;
        if c.format != FORMAT || c.format_version != FORMAT_VERSION {
            return Err(CertificateError::Malformed {
                path: path.into(),
                message: format!(
                    "not a {FORMAT} version {FORMAT_VERSION} (found `{}` version {})",
                    c.format, c.format_version
                ),
            });
        }
        Ok(c)
    }

    /// Write as pretty JSON.
    pub fn write(&self, path: &str) -> std::io::Result<()> {
        let text = serde_json::to_string_pretty(self).expect("serialisable");
        std::fs::write(path, text + "\n")
    }
}

/// The result of re-verification.
#[derive(Clone, Debug, Serialize)]
pub struct Verification {
    pub checks: Vec<Check>,
    pub tool_version_matches: bool,
}

impl Verification {
    /// Whether every claim holds.
    pub fn all_hold(&self) -> bool {
        self.checks.iter().all(|c| c.holds)
    }
}

fn parse_f(s: &str, what: &str) -> Result<f64, String> {
    s.trim()
        .parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| format!("{what}: `{s}` is not a finite number"))
}

fn parse_i(t: &IText, what: &str) -> Result<I, String> {
    let lo = parse_f(&t[0], what)?;
    let hi = parse_f(&t[1], what)?;
    I::new(lo, hi).ok_or_else(|| format!("{what}: [{lo}, {hi}] is not an interval"))
}

fn parse_box(b: &[IText; 2], what: &str) -> Result<[I; 2], String> {
    Ok([parse_i(&b[0], what)?, parse_i(&b[1], what)?])
}

/// Re-verify a certificate with the current code.
///
/// # Errors
/// A message when the certificate is malformed (unparsable numbers, a bad parameter text,
/// unknown settings): exit code 2. Failed claims are not errors: they are in the checks.
pub fn verify(
    cert: &Certificate,
    mut progress: impl FnMut(&str, f64),
) -> Result<Verification, String> {
    let pf = ParamFile::parse("certificate params_text", &cert.params_text)
        .map_err(|e| e.to_string())?;
    let s = &cert.settings;
    if !(53..=crate::arith::mp_interval::MAX_PRECISION).contains(&s.precision) {
        return Err(format!(
            "precision {} is not supported by this verifier (53..={})",
            s.precision,
            crate::arith::mp_interval::MAX_PRECISION
        ));
    }
    // The extended-precision point enclosure, with the recorded order and step tolerance.
    let mp_settings = match certify::mp_settings_for(&pf, s.precision) {
        None => None,
        Some(mut mps) => {
            if let Some(o) = s.precision_order {
                if !(4..=200).contains(&o) {
                    return Err("precision_order out of range".into());
                }
                mps.order = o;
            }
            if let Some(t) = &s.precision_step_tolerance {
                let t = parse_f(t, "precision_step_tolerance")?;
                if !(t > 0.0 && t < 1.0) {
                    return Err("precision_step_tolerance out of range".into());
                }
                mps.step_tolerance = t;
            }
            Some(mps)
        }
    };
    let settings = EncloseSettings {
        order: s.order,
        jacobian_order: s
            .jacobian_order
            .unwrap_or(EncloseSettings::default().jacobian_order),
        point_jacobian_order: s
            .point_jacobian_order
            .unwrap_or(EncloseSettings::default().point_jacobian_order),
        split_jacobian_order: None,
        step_tolerance: parse_f(&s.step_tolerance, "step_tolerance")?,
        wrapping: Wrapping::parse(&s.wrapping)
            .ok_or_else(|| format!("unknown wrapping `{}`", s.wrapping))?,
        max_condition: parse_f(&s.max_condition, "max_condition")?,
        max_steps: s.max_steps,
        t_max: parse_f(&s.t_max, "t_max")?,
    };
    settings.check()?;
    let m = [parse_f(&cert.m[0], "m")?, parse_f(&cert.m[1], "m")?];
    let c = [
        [parse_f(&cert.c[0][0], "C")?, parse_f(&cert.c[0][1], "C")?],
        [parse_f(&cert.c[1][0], "C")?, parse_f(&cert.c[1][1], "C")?],
    ];
    let cl = &cert.claims;
    if !cl.certified && cl.admissible != Verdict::Undecided {
        return Err(format!(
            "admissible is `{}` but certified is false: a verdict on the conditions needs a certified zero",
            cl.admissible
        ));
    }
    if cl.pull_time.is_some() != cl.pull_force.is_some() {
        return Err("pull_time and pull_force must come together".into());
    }
    if cl.scuff_time.is_some() != cl.scuff_height.is_some() {
        return Err("scuff_time and scuff_height must come together".into());
    }
    let x = parse_box(&cl.box_, "box")?;
    let dh_box = parse_box(&cl.dh_box, "dh_box")?;
    let k_claim = parse_box(&cl.krawczyk_image, "krawczyk_image")?;
    let h_claim = parse_box(&cl.h_at_m, "h_at_m")?;
    let half_claim = parse_i(&cl.half_period, "half_period")?;
    let lift_claim = parse_i(&cl.lift_off_acceleration, "lift_off_acceleration")?;
    let rate_claim = parse_i(&cl.transversal_rate, "transversal_rate")?;
    let fmin_claim = [
        parse_f(&cl.stance_normal_force_min[0], "stance_normal_force_min")?,
        parse_f(&cl.stance_normal_force_min[1], "stance_normal_force_min")?,
    ];
    let iso = match (&cl.isolating_box, &cl.isolating_krawczyk_image) {
        (Some(b), Some(k)) => Some((
            parse_box(b, "isolating_box")?,
            parse_box(k, "isolating_krawczyk_image")?,
        )),
        (None, None) => None,
        _ => return Err("isolating_box and isolating_krawczyk_image must come together".into()),
    };

    let params = pf.params_interval();
    let enc = FlowEncloser::new(&params, settings.clone());
    let mut checks = Vec::new();
    let mut check = |claim: &str, holds: bool, detail: String| {
        checks.push(Check {
            claim: claim.into(),
            holds,
            detail,
        })
    };
    check(
        "the statement is the one generated from the claims",
        cert.statement == statement(cl),
        "the statement is regenerated from the claims and compared word for word".into(),
    );
    if !cl.certified {
        check(
            "the certificate claims a theorem",
            false,
            "certified is false: the document proves nothing, so it is not a valid certificate"
                .into(),
        );
        return Ok(Verification {
            checks,
            tool_version_matches: cert.tool_version == env!("CARGO_PKG_VERSION"),
        });
    }
    let inside2 = |a: &[I; 2], b: &[I; 2]| a[0].subset(b[0]) && a[1].subset(b[1]);

    progress("point enclosure", 0.0);
    let params_mp = mp_settings
        .as_ref()
        .map(|mps| crate::flow::enclose_mp::params_mp(&pf, mps.bits));
    let point = match certify::point_enclosure(
        &params,
        params_mp.as_ref().zip(mp_settings.as_ref()),
        &settings,
        m,
        |_| {},
    ) {
        Ok(p) => p,
        Err(e) => {
            check("H(m) enclosure", false, e.to_string());
            return Ok(Verification {
                checks,
                tool_version_matches: cert.tool_version == env!("CARGO_PKG_VERSION"),
            });
        }
    };
    check(
        "H(m) ⊆ claimed",
        inside2(&point.h, &h_claim),
        format!("recomputed [{}, {}]", point.h[0], point.h[1]),
    );
    progress("C¹ box enclosure", 0.3);
    // DH over dh_box serves the tight box only if the box lies inside it: a failed claim.
    if !(x[0].subset(dh_box[0]) && x[1].subset(dh_box[1])) {
        check(
            "the tight box lies inside dh_box",
            false,
            format!(
                "box [{}, {}] is not inside dh_box [{}, {}]",
                x[0], x[1], dh_box[0], dh_box[1]
            ),
        );
        return Ok(Verification {
            checks,
            tool_version_matches: cert.tool_version == env!("CARGO_PKG_VERSION"),
        });
    }
    let over_box = match enc.enclose_map(dh_box[0], dh_box[1], true, |_| {}) {
        Ok(b) => b,
        Err(e) => {
            check("DH enclosure over dh_box", false, e.to_string());
            return Ok(Verification {
                checks,
                tool_version_matches: cert.tool_version == env!("CARGO_PKG_VERSION"),
            });
        }
    };
    let dh = over_box.dh.expect("C¹ run");
    let out = krawczyk::krawczyk(m, point.h, c, dh, x);
    let k = out.k();
    check(
        "K(X) ⊂ int X (a unique zero in the box)",
        out.is_unique(),
        format!("K(X) = [{}, {}]", k[0], k[1]),
    );
    check(
        "K(X) ⊆ claimed",
        inside2(&k, &k_claim),
        format!("recomputed [{}, {}]", k[0], k[1]),
    );
    let mut cond = certify::conditions(&params, x, &over_box);
    match certify::tight_half_period_at(point.crossing_time, &over_box, m, x) {
        Some(t) => {
            cond.half_period = t;
            check(
                "half period ⊆ claimed",
                t.subset(half_claim),
                format!("recomputed {t}"),
            );
        }
        None => check(
            "half period ⊆ claimed",
            false,
            "the two enclosures of the half period are disjoint".to_string(),
        ),
    }
    check(
        "lift-off acceleration ⊆ claimed",
        cond.lift_off_acceleration.subset(lift_claim),
        format!("recomputed {}", cond.lift_off_acceleration),
    );
    check(
        "transversal rate ⊆ claimed",
        cond.transversal_rate.subset(rate_claim),
        format!("recomputed {}", cond.transversal_rate),
    );
    check(
        &format!(
            "the paper's conditions (lift-off > 0, transversal first crossing): {}",
            cl.admissible
        ),
        cond.admissibility() == cl.admissible
            && match cl.admissible {
                Verdict::Holds => {
                    lift_claim.is_certainly_positive() && rate_claim.is_certainly_negative()
                }
                Verdict::Violated => lift_claim.sup() <= 0.0,
                Verdict::Undecided => true,
            },
        format!(
            "recomputed {}: lift-off {}, θ̇1 {}, min θ1 before the crossing {:.6}",
            cond.admissibility(),
            cond.lift_off_acceleration,
            cond.transversal_rate,
            cond.theta1_min_before
        ),
    );
    check(
        "unilateral verdict",
        cond.unilateral == cl.unilateral,
        format!(
            "recomputed {:?}, claimed {:?}",
            cond.unilateral, cl.unilateral
        ),
    );
    let [lo, hi] = cond.stance_normal_force_min;
    check(
        "stance normal force minimum ⊆ claimed",
        lo >= fmin_claim[0] && hi <= fmin_claim[1],
        format!("recomputed [{lo}, {hi}]"),
    );
    let friction_claim = cl
        .friction_ratio_max
        .as_ref()
        .map(|t| parse_f(t, "friction_ratio_max"))
        .transpose()?;
    check(
        "friction ratio bound ⊇ recomputed",
        match (cond.friction_ratio_max, friction_claim) {
            (Some(r), Some(c)) => r <= c,
            (None, None) => true,
            _ => false,
        },
        format!(
            "recomputed {:?}, claimed {:?}",
            cond.friction_ratio_max, friction_claim
        ),
    );
    check(
        "a pull is claimed exactly when unilateral contact is violated",
        cl.pull_time.is_some() == (cl.unilateral == Verdict::Violated),
        format!(
            "unilateral {}, pull claimed: {}",
            cl.unilateral,
            cl.pull_time.is_some()
        ),
    );
    if let (Some(t), Some(f)) = (&cl.pull_time, &cl.pull_force) {
        let (t, f) = (parse_i(t, "pull_time")?, parse_i(f, "pull_force")?);
        let holds = f.is_certainly_negative()
            && cond
                .pull
                .as_ref()
                .map(|p| p.force.subset(f) && p.time.subset(t))
                .unwrap_or(false);
        check(
            "the ground must pull (force < 0) where claimed",
            holds,
            format!("claimed {f} over {t}"),
        );
    }
    check(
        "clearance verdict",
        cond.clearance == cl.clearance
            && cl.scuff_time.is_some() == (cl.clearance == Verdict::Violated),
        format!(
            "recomputed {}, claimed {}, witness claimed: {}",
            cond.clearance,
            cl.clearance,
            cl.scuff_time.is_some()
        ),
    );
    if let (Some(t), Some(hgt)) = (&cl.scuff_time, &cl.scuff_height) {
        let (t, hgt) = (parse_i(t, "scuff_time")?, parse_i(hgt, "scuff_height")?);
        let holds = hgt.is_certainly_negative()
            && cond
                .scuff
                .as_ref()
                .is_some_and(|w| w.height.subset(hgt) && w.time.subset(t));
        check(
            "the swing foot is below the ground (height < 0) where claimed",
            holds,
            format!("claimed {hgt} over {t}"),
        );
    }
    let hmin_claim = [
        parse_f(&cl.swing_foot_height_min[0], "swing_foot_height_min")?,
        parse_f(&cl.swing_foot_height_min[1], "swing_foot_height_min")?,
    ];
    let [h_lo, h_hi] = cond.swing_height_min;
    check(
        "minimum swing-foot height ⊆ claimed",
        hmin_claim[0] <= h_lo && h_hi <= hmin_claim[1],
        format!("recomputed [{h_lo}, {h_hi}]"),
    );
    let digits = certify::digits_check(&pf, x);
    for i in 0..2 {
        check(
            &format!(
                "box {} the rounding interval of {}",
                if cl.digits_proved[i] {
                    "inside"
                } else {
                    "not proved inside"
                },
                digits.texts[i]
            ),
            digits.inside[i] == cl.digits_proved[i]
                && i2t(digits.intervals[i]) == cl.digits_intervals[i],
            format!(
                "rounding interval {} (claimed [{}, {}]), box inside: {}",
                digits.intervals[i],
                cl.digits_intervals[i][0],
                cl.digits_intervals[i][1],
                digits.inside[i]
            ),
        );
    }
    if let Some((xi, ki)) = iso {
        progress("isolating box", 0.6);
        let dh_iso = if xi == dh_box {
            Ok(dh)
        } else {
            enc.enclose_map(xi[0], xi[1], true, |_| {})
                .map(|e| e.dh.expect("C¹"))
        };
        match dh_iso {
            Ok(dh_iso) => {
                let out = krawczyk::krawczyk(m, point.h, c, dh_iso, xi);
                let k = out.k();
                check(
                    "isolating box: K ⊂ int X",
                    out.is_unique(),
                    format!("K = [{}, {}]", k[0], k[1]),
                );
                check(
                    "isolating box: K ⊆ claimed",
                    inside2(&k, &ki),
                    format!("recomputed [{}, {}]", k[0], k[1]),
                );
            }
            Err(e) => check("isolating box enclosure", false, e.to_string()),
        }
    }
    progress("done", 1.0);
    Ok(Verification {
        checks,
        tool_version_matches: cert.tool_version == env!("CARGO_PKG_VERSION"),
    })
}

/// The fields of a gait certificate (see [`crate::prove::document`]).
#[rustfmt::skip]
pub const FIELDS: &[Field] = &[
    field("format", Kind::Input, "must name this format"),
    field("format_version", Kind::Input, "must be this version"),
    field("tool_version", Kind::Record, "kept; a mismatch is reported, never a failure"),
    field("statement", Kind::Claim, "must be the one generated from the claims"),
    field("params_text", Kind::Input, "the parameter file, re-parsed and re-run"),
    field("settings", Kind::Input, "the integrator's settings, re-run"),
    field("settings.order", Kind::Input, "re-run, 4 to 60"),
    field("settings.jacobian_order", Kind::Input, "re-run, 1 to `order`"),
    field("settings.point_jacobian_order", Kind::Input, "re-run, 1 to `order`"),
    field("settings.step_tolerance", Kind::Input, "re-run, in (0, 1)"),
    field("settings.wrapping", Kind::Input, "re-run"),
    field("settings.max_condition", Kind::Input, "re-run, positive"),
    field("settings.max_steps", Kind::Input, "re-run, at least 1"),
    field("settings.t_max", Kind::Input, "re-run, positive and finite"),
    field("settings.precision", Kind::Input, "re-run"),
    field("settings.precision_order", Kind::Input, "re-run"),
    field("settings.precision_step_tolerance", Kind::Input, "re-run"),
    field("m", Kind::Steering, "the Krawczyk centre: used, the proof holds for any m in box"),
    field("c", Kind::Steering, "the preconditioner: used, the proof holds for any C"),
    field("claims", Kind::Claim, "every entry recomputed"),
    field("claims.certified", Kind::Claim, "must be true (a document that proves nothing is refused)"),
    field("claims.admissible", Kind::Claim, "verdict, must equal the recomputed one"),
    field("claims.box", Kind::Claim, "K(box) ⊂ int box recomputed"),
    field("claims.krawczyk_image", Kind::Claim, "must contain the recomputed K(box)"),
    field("claims.h_at_m", Kind::Claim, "must contain the recomputed H(m)"),
    field("claims.dh_box", Kind::Claim, "must contain box; DH re-enclosed over it"),
    field("claims.isolating_box", Kind::Claim, "K ⊂ int recomputed"),
    field("claims.isolating_krawczyk_image", Kind::Claim, "must contain the recomputed K"),
    field("claims.half_period", Kind::Claim, "must contain the recomputed enclosure"),
    field("claims.lift_off_acceleration", Kind::Claim, "must contain the recomputed enclosure"),
    field("claims.transversal_rate", Kind::Claim, "must contain the recomputed enclosure"),
    field("claims.unilateral", Kind::Claim, "verdict, must equal the recomputed one"),
    field("claims.stance_normal_force_min", Kind::Claim, "must contain the recomputed enclosure"),
    field("claims.pull_time", Kind::Claim, "must contain the recomputed witness's time"),
    field("claims.pull_force", Kind::Claim, "must contain the recomputed witness's force, < 0"),
    field("claims.friction_ratio_max", Kind::Claim, "must bound the recomputed ratio"),
    field("claims.clearance", Kind::Claim, "verdict, must equal the recomputed one"),
    field("claims.scuff_time", Kind::Claim, "must contain the recomputed witness's time"),
    field("claims.scuff_height", Kind::Claim, "must contain the recomputed witness's height, < 0"),
    field("claims.swing_foot_height_min", Kind::Claim, "must contain the recomputed enclosure"),
    field("claims.digits_proved", Kind::Claim, "verdicts, must equal the recomputed ones"),
    field("claims.digits_intervals", Kind::Claim, "must equal the recomputed rounding intervals"),
    field("point_steps", Kind::Record, "kept"),
    field("box_steps", Kind::Record, "kept"),
    field("seconds", Kind::Record, "kept"),
];
