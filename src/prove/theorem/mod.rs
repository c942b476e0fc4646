//! Theorems about the whole model family, proved by interval branch-and-bound.
//!
//! # `pull-at-liftoff`
//!
//! **Statement.** For every parameter point of the region (units `m_l = l_l = g = 1`) and every
//! torso rate `w`, at the symmetric double-support state `θ1 = a`, `θ2 = −a`, `θ3 = π`,
//! `θ̇1 = θ̇2 = 0`, `θ̇3 = w`: the lift-off acceleration `ÿ_swing(0)` is negative (the new swing
//! foot cannot lift) or the stance normal force `F_y(0)` is negative (the ground must pull).
//! Equivalently: wherever the new swing foot can lift off, a push-only floor cannot hold the
//! stance foot. No gait of the family walks on a push-only floor.
//!
//! **Region.** A box in `x = (a, p_l, s, m_t, p_t, I_t, K)` with the leg's central inertia
//! `I_l = s · p_l (1 − p_l)`. For a leg whose mass lies along its length, `I_l ≤ p_l (1 − p_l)`
//! (equality: the mass split between hip and foot), so `s ∈ [0, 1]` is the whole physical range;
//! the coupled constraint is handled exactly by this parametrisation. The default region is
//! [`DEFAULT_REGION`].
//!
//! # The identities (`MODEL.md`, last section)
//!
//! With `J = I_l + p_l²`, `I3 = I_t + m_t p_t²`, `D = J + p_l cos 2a`, `A2 = J − p_l cos² a`,
//! `X = 2(1 − p_l) + m_t I_t / I3`, `N = A2 D + J X cos² a`, `P = K a + p_l sin a`, `W = 2 + m_t`
//! (the weight) and `m = m_t I_t / I3`, the equations of motion at the symmetric state give, for
//! every `w`,
//!
//! ```text
//! J sin(a) F_y = N θ̈1 + A2 P,      J (θ̈1 + θ̈2) = D θ̈1 + P,      lift-off = −sin(a) (θ̈1 + θ̈2),
//! θ̈1(w) = θ̈1(0) − m_t p_t sin(a) w² / S,       S = det M / (J I3),
//! lift-off(w = 0) = −sin(a) Q / (J S),      Q = D W sin a + P (2(1 − p_l) + m_t sin² a + m cos² a).
//! ```
//!
//! The first two eliminate `w`; the third says that the torso's spin only ever lowers `θ̈1`
//! (`S > 0`, the Schur complement of the positive definite `M`); the last is the second at `w = 0`
//! with `θ̈1(0)` solved from the equations. `tests/suite/symbolic.rs` checks all of them against
//! the model's own code ([`crate::models::gomes_ruina`]: `accelerations`, `ground_reaction`,
//! `lift_off_acceleration`, `mass_matrix_and_rhs`) *as identities*, by running that generic code
//! on rational functions of `sin a`, `cos a` (modulo `sin² + cos² = 1`), `a`, the parameters and
//! `w`; `tests/suite/theorem.rs` also checks them in rationals, `f64` and intervals.
//!
//! # The rewritten forms used for enclosures
//!
//! With `q = 1 − p_l`, `t = q (1 − s)`, `r = 1 − t` (so `J = p_l r`), `u = cos² a`, `v = sin² a`
//! and `m = 1 / (1/m_t + p_t²/I_t)`:
//!
//! ```text
//! D = p_l (2u − t)
//! N = N⁺ + p_l v D,    N⁺ = p_l u (2 q s + r m) + p_l² t²
//! S = [p_l q² + s q (p_l (r + p_l) + 2q) + 4 p_l u v] / r + m_t v + m u
//! Q = p_l sin a (4u + 2 q s + m_t (u + r) + m u) + K a (2q + m_t v + m u)
//! ```
//!
//! These equal the definitions (checked exactly in the tests, against the definitions and the
//! model) and repeat few variables, so their interval enclosures are tight. They also show why
//! the theorem holds: every term is non-negative, so `N ≥ N⁺ > 0` wherever `D ≥ 0` (`N ≤ 0`
//! happens only where `D < 0`), `S > 0`, and `Q > 0` everywhere: at `w = 0` the foot never lifts,
//! only the torso's spin can lift it. In these forms one interval evaluation decides the whole
//! default region (and far wider ones); the branch-and-bound does real work with model evidence
//! (below) and where a region reaches `a = 0`, where the statement is false.
//!
//! # The proof per sub-box
//!
//! Each leaf of the bisection is proved by one of three arguments, every inequality checked
//! *certainly* in outward-rounded interval arithmetic over the whole leaf:
//!
//! * **pull** (`P`): `sin a > 0`, `J > 0`, `p_l > 0`, `D > 0`, `N⁺ > 0` (so
//!   `N = N⁺ + p_l v D > 0`) and `B = −P X cos² a / (D sin a) < 0`. If lift-off `≥ 0` then
//!   `θ̈1 + θ̈2 ≤ 0`, so `D θ̈1 + P ≤ 0` and `θ̈1 ≤ −P/D`; with `N > 0`,
//!   `J sin(a) F_y ≤ −N P/D + A2 P = −J X P cos² a / D`, i.e. `F_y ≤ B < 0`.
//! * **no-lift** (`N`): `sin a > 0`, `J > 0`, `p_l > 0`, `S > 0`, `m_t, p_t ≥ 0`, `D ≤ 0` and the
//!   lift-off acceleration at `w = 0`, `L0`, negative. Then `θ̈1(w) ≤ θ̈1(0)`, so
//!   `D θ̈1(w) ≥ D θ̈1(0)` and `lift-off(w) = −sin(a) (D θ̈1(w) + P)/J ≤ L0 < 0` for every `w`.
//! * **split** (`S`): the sign of `D` is unknown, but `N⁺ > 0`, `P > 0`, `X > 0`, `cos a > 0`
//!   and the no-lift conditions other than `D ≤ 0` hold. At each point either `D > 0` (then
//!   `N > N⁺ > 0`, `B < 0`, and the pull argument applies) or `D ≤ 0` (the no-lift argument
//!   applies).
//!
//! # Evidence for the facts at rest
//!
//! The facts at `w = 0`, `L0 < 0` and `S > 0`, come from one of two sources ([`Evidence`]):
//!
//! * **closed form** (default): `S` in its rewritten form, and `L0` enclosed as the intersection of
//!   the closed form `−sin(a) Q/(J S)` with the model's own enclosure (below). Each contains the
//!   true value at every point of the leaf, so the intersection does.
//! * **model**: `det M > 0` from the model's mass matrix ([`crate::models::gomes_ruina::mass_matrix_and_rhs`];
//!   `S = det M/(J I3)`), and `L0` from the model's own interval instantiation alone, no ODE:
//!   `ÿ_swing` by [`crate::models::gomes_ruina::swing_foot_acceleration_with`] from `θ̈` by
//!   [`crate::models::gomes_ruina::solve_sym3`] (that is, [`crate::models::gomes_ruina::accelerations`]), intersected with
//!   `−sin(a) (D θ̈1(0) + P)/J`, the second identity applied to the model's `θ̈1(0)`. Cramer's rule
//!   in intervals loses the cancellations that the closed forms keep, badly where
//!   `J = I_l + p_l²` is small, so this needs many boxes and is practical on moderate regions
//!   (`proofs/pull-at-liftoff/model-evidence/`), not on the default one.
//!
//! Either way the elimination of `w` rests on the first three identities, and the pull argument
//! on `D` and `N⁺` in closed form.
//!
//! # Bisection and certificate
//!
//! A box that no argument decides is halved along its widest coordinate, widths measured
//! relative to the region's (coordinates of zero width are never split), at the double
//! `0.5·lo + 0.5·hi`, left half first. The tree is written in preorder as one character per
//! box: `'0'`–`'6'` a split along that coordinate, `P`/`N`/`S` a leaf and its argument, `U` an
//! undecided leaf. The certificate stores this string with the region's text and the evidence;
//! [`verify`] re-encloses the region from the text, replays the splits (two halves always cover
//! their box, so the leaves cover the region) and re-checks every leaf's argument with the
//! current code.

use crate::arith::interval::Interval as I;
use crate::arith::scalar::Scalar;
use crate::models::gomes_ruina::params::InputError;
use crate::models::gomes_ruina::{self as model, Params};
use serde_json::{json, Value as Json};
use toml_edit::{ImDocument, Item, Value};

/// The certificate format's name and version.
pub const FORMAT: &str = "walker-prove theorem certificate";
pub const FORMAT_VERSION: u64 = 1;

/// How `tree` encodes the bisection.
pub const ENCODING: &str = "preorder, one character per box: '0'-'6' = split along that coordinate at the double 0.5*lo + 0.5*hi, left half first; P = pull, N = no-lift, S = split leaf; U = undecided";

/// The fields of a theorem certificate (see [`crate::prove::document`]).
#[rustfmt::skip]
pub const FIELDS: &[crate::prove::document::Field] = {
    use crate::prove::document::{field, Kind};
    &[
        field("format", Kind::Input, "must name this format"),
        field("format_version", Kind::Input, "must be this version"),
        field("theorem", Kind::Input, "must name this theorem"),
        field("statement", Kind::Claim, "must be this theorem's statement"),
        field("tool_version", Kind::Record, "kept"),
        field("region_text", Kind::Input, "the region, re-parsed and enclosed exactly"),
        field("region", Kind::Claim, "must equal the region parsed from region_text"),
        field("coordinates", Kind::Claim, "must equal this theorem's coordinates"),
        field("encoding", Kind::Claim, "must equal this tool's encoding of the tree"),
        field("evidence", Kind::Input, "which facts each leaf is checked with, re-run"),
        field("tree", Kind::Claim, "replayed: every split re-done, every leaf re-checked"),
        field("proved", Kind::Claim, "must equal: no undecided leaf"),
        field("boxes", Kind::Claim, "must equal the count in the replayed tree"),
        field("leaves", Kind::Claim, "must equal the count in the replayed tree"),
        field("leaves_by_kind", Kind::Claim, "must equal the counts in the replayed tree"),
        field("undecided_boxes", Kind::Claim, "must equal the count in the replayed tree"),
        field("max_depth", Kind::Claim, "must equal the replayed tree's depth"),
        field("weakest_pull_bound", Kind::Record, "kept (the proving run's diagnostic); never printed by verify"),
        field("elapsed_seconds", Kind::Record, "kept"),
        field("threads", Kind::Record, "kept"),
    ]
};
/// The theorem's name.
pub const THEOREM: &str = "pull-at-liftoff";

/// The statement, as written into certificates and reports.
pub const STATEMENT: &str = "For every parameter point of the region (units m_l = l_l = g = 1, \
leg_inertia = leg_inertia_ratio * leg_com * (1 - leg_com)) and every torso rate w, at the \
symmetric double-support state (theta1 = a, theta2 = -a, theta3 = pi, leg rates 0, torso rate w) \
the lift-off acceleration of the new swing foot is negative or the stance normal force F_y(0) is \
negative: wherever the foot can lift off, the ground must pull.";

/// The region's coordinates, in the order of a box.
pub const COORDS: [&str; 7] = [
    "half_phi",
    "leg_com",
    "leg_inertia_ratio",
    "torso_mass",
    "torso_com",
    "torso_inertia",
    "spring",
];

/// The default region (shipped as `proofs/pull-at-liftoff/region.toml`).
pub const DEFAULT_REGION: &str = "\
# The region of `walker-prove theorem pull-at-liftoff`, in units m_l = l_l = g = 1.
# Every key is a closed range [lo, hi] of decimals (or one decimal), enclosed exactly.
[region]
half_phi = [0.01, 1.5]         # a = phi/2 (rad), half the angle between the legs
leg_com = [0.02, 0.98]         # p_l, leg centre of mass from the hip
leg_inertia_ratio = [0, 1]     # s: leg_inertia I_l = s * p_l * (1 - p_l); [0, 1] is all of 0 <= I_l <= p_l (1 - p_l)
torso_mass = [0.05, 5]         # m_t
torso_com = [0.02, 1]          # p_t, torso centre of mass from the hip
torso_inertia = [0.0001, 1]    # I_t, central moment of inertia of the torso
spring = [0, 50]               # K, stiffness of each hip spring
";

/// A box of the region: one enclosure per coordinate of [`COORDS`].
pub type Cube = [I; 7];

/// A parsed region.
#[derive(Clone, Debug)]
pub struct Region {
    /// Where it came from, for messages.
    pub path: String,
    /// The whole text, kept verbatim for certificates.
    pub text: String,
    /// The bounds as written, `[lo, hi]` per coordinate.
    pub bounds: [[String; 2]; 7],
    /// The root box: per coordinate the hull of the exact enclosures of `lo` and `hi`.
    pub root: Cube,
}

fn line_of(source: &str, offset: usize) -> usize {
    source[..offset.min(source.len())].matches('\n').count() + 1
}

impl Region {
    /// The default region [`DEFAULT_REGION`].
    pub fn default_region() -> Region {
        Region::parse("(default region)", DEFAULT_REGION).expect("the default region parses")
    }

    /// Read and validate a region file.
    pub fn read(path: &str) -> Result<Region, InputError> {
        let text = std::fs::read_to_string(path).map_err(|e| InputError::Io {
            path: path.to_string(),
            message: e.to_string(),
        })?;
        Region::parse(path, &text)
    }

    /// Parse and validate region text: a `[region]` table holding every key of [`COORDS`] as
    /// `[lo, hi]` (or a single number), decimals only.
    ///
    /// # Errors
    /// Malformed TOML; unknown, missing or duplicated keys; non-numbers, inf, nan, hexadecimal;
    /// `lo > hi`; values outside the model's domain (`0 ≤ half_phi < π/2`, `0 < leg_com < 1`,
    /// `leg_inertia_ratio ≥ 0`, `torso_mass > 0`, `torso_com ≥ 0`, `torso_inertia > 0`,
    /// `spring ≥ 0`). Each message names the key and the line.
    pub fn parse(path: &str, text: &str) -> Result<Region, InputError> {
        let err = |message: String| InputError::Invalid {
            path: path.to_string(),
            message,
        };
        let doc = ImDocument::parse(text.to_string()).map_err(|e| {
            let line = e.span().map(|s| line_of(text, s.start)).unwrap_or(0);
            err(format!(
                "malformed TOML at line {line}: {}",
                e.message().trim()
            ))
        })?;
        let root = doc.as_table();
        for (key, item) in root.iter() {
            if key != "region" {
                let line = item.span().map(|s| line_of(text, s.start)).unwrap_or(0);
                return Err(err(format!(
                    "unknown section or key `{key}` (line {line}); expected only [region]"
                )));
            }
        }
        let table = match root.get("region") {
            Some(Item::Table(t)) => t,
            Some(other) => {
                let line = other.span().map(|s| line_of(text, s.start)).unwrap_or(0);
                return Err(err(format!("`region` must be a table (line {line})")));
            }
            None => return Err(err("missing section [region]".into())),
        };
        let table_line = table.span().map(|s| line_of(text, s.start)).unwrap_or(0);
        for (key, item) in table.iter() {
            if !COORDS.contains(&key) {
                let line = table
                    .key(key)
                    .and_then(|k| k.span())
                    .or_else(|| item.span())
                    .map(|s| line_of(text, s.start))
                    .unwrap_or(0);
                return Err(err(format!(
                    "unknown key `region.{key}` (line {line}); allowed: {}",
                    COORDS.join(", ")
                )));
            }
        }
        let mut bounds: Vec<[String; 2]> = Vec::with_capacity(7);
        let mut root_box = Vec::with_capacity(7);
        for name in COORDS {
            let key = format!("region.{name}");
            let item = table.get(name).ok_or_else(|| {
                err(format!(
                    "missing key `{key}` in [region] (line {table_line}); every one of {} is required",
                    COORDS.join(", ")
                ))
            })?;
            let line = item.span().map(|s| line_of(text, s.start)).unwrap_or(0);
            let (lo, hi) = match item {
                Item::Value(Value::Array(a)) => {
                    if a.len() != 2 {
                        return Err(err(format!(
                            "`{key}` (line {line}): a range is written [lo, hi] with two numbers, found {} entries",
                            a.len()
                        )));
                    }
                    let lo = number(a.get(0).expect("two entries"), &key, text, &err)?;
                    let hi = number(a.get(1).expect("two entries"), &key, text, &err)?;
                    (lo, hi)
                }
                Item::Value(v) => {
                    let n = number(v, &key, text, &err)?;
                    (n.clone(), n)
                }
                _ => {
                    return Err(err(format!(
                        "`{key}` (line {line}) must be [lo, hi] or a number"
                    )))
                }
            };
            if lo.1 > hi.1 {
                return Err(err(format!(
                    "`{key}` (line {line}): range [{}, {}] has lo > hi",
                    lo.0, hi.0
                )));
            }
            let enclosure = lo.2.hull(hi.2);
            domain_check(name, &lo, &hi, enclosure)
                .map_err(|m| err(format!("`{key}` (line {line}): {m}")))?;
            bounds.push([lo.0, hi.0]);
            root_box.push(enclosure);
        }
        Ok(Region {
            path: path.to_string(),
            text: text.to_string(),
            bounds: bounds.try_into().expect("seven coordinates"),
            root: root_box.try_into().expect("seven coordinates"),
        })
    }

    /// One line per coordinate, as written.
    pub fn describe(&self) -> Vec<String> {
        COORDS
            .iter()
            .zip(&self.bounds)
            .map(|(name, [lo, hi])| {
                let extra = if *name == "leg_inertia_ratio" {
                    "   (leg_inertia = leg_inertia_ratio * leg_com * (1 - leg_com))"
                } else {
                    ""
                };
                format!("{name:18} in [{lo}, {hi}]{extra}")
            })
            .collect()
    }

    /// The region's bounds as JSON.
    pub fn bounds_json(&self) -> Json {
        let m: serde_json::Map<String, Json> = COORDS
            .iter()
            .zip(&self.bounds)
            .map(|(n, b)| (n.to_string(), json!(b)))
            .collect();
        Json::Object(m)
    }
}

/// A number as written: text, nearest double, exact enclosure.
type Num = (String, f64, I);

fn number(
    v: &Value,
    key: &str,
    source: &str,
    err: &dyn Fn(String) -> InputError,
) -> Result<Num, InputError> {
    let span = v.span();
    let line = span.clone().map(|s| line_of(source, s.start)).unwrap_or(0);
    let text = span
        .map(|s| source[s].trim().to_string())
        .unwrap_or_default();
    let value = match v {
        Value::Integer(i) => *i.value() as f64,
        Value::Float(f) => *f.value(),
        other => {
            return Err(err(format!(
                "`{key}` (line {line}) must be a number, found {}",
                other.type_name()
            )))
        }
    };
    if !value.is_finite() {
        return Err(err(format!(
            "`{key}` (line {line}) must be a finite number, found {text}"
        )));
    }
    let lower = text.to_ascii_lowercase();
    if lower.starts_with("0x") || lower.starts_with("0o") || lower.starts_with("0b") {
        return Err(err(format!(
            "`{key}` (line {line}): write numbers in decimal, found {text}"
        )));
    }
    let enclosure = I::from_decimal(&text).map_err(|e| {
        err(format!(
            "`{key}` (line {line}): cannot enclose {text} exactly: {e}"
        ))
    })?;
    Ok((text, value, enclosure))
}

fn domain_check(name: &str, lo: &Num, hi: &Num, enc: I) -> Result<(), String> {
    let problem = match name {
        "half_phi" if lo.1 < 0.0 => Some("half_phi must not be negative"),
        "half_phi" if enc.sup() >= I::frac_pi_2().inf() => Some("half_phi must stay below pi/2"),
        "leg_com" if lo.1 <= 0.0 || hi.1 >= 1.0 => {
            Some("leg_com must lie strictly between 0 and the leg length 1")
        }
        "leg_inertia_ratio" | "torso_com" | "spring" if lo.1 < 0.0 => Some("must not be negative"),
        "torso_mass" | "torso_inertia" if lo.1 <= 0.0 => Some("must be positive"),
        _ => None,
    };
    match problem {
        Some(what) => Err(format!("[{}, {}]: {what}", lo.0, hi.0)),
        None => Ok(()),
    }
}

// ---------------------------------------------------------------------------------------------
// Closed forms
// ---------------------------------------------------------------------------------------------

/// The quantities of the identities at one parameter point (or enclosures over a box).
#[derive(Clone, Debug)]
pub struct ClosedForms<S> {
    pub sin_a: S,
    pub cos_a: S,
    /// `J = I_l + p_l²`.
    pub j: S,
    /// `I3 = I_t + m_t p_t²`.
    pub i3: S,
    /// `D = J + p_l cos 2a`.
    pub d: S,
    /// `A2 = J − p_l cos² a`.
    pub a2: S,
    /// `X = 2(1 − p_l) + m_t I_t / I3`.
    pub x: S,
    /// `N = A2 D + J X cos² a` (rewritten form `N⁺ + p_l sin² a · D`).
    pub n: S,
    /// `N⁺ = N − p_l sin² a · D`, a lower bound of `N` wherever `D ≥ 0`.
    pub n_plus: S,
    /// `P = K a + p_l sin a`.
    pub p: S,
    /// `S = det M / (J I3)`, the Schur complement of `M` on `θ1` (rewritten form).
    pub schur: S,
    /// The bound `B = −P X cos² a / (D sin a)` on `F_y` where lift-off `≥ 0` (if `D, N > 0`).
    pub bound: S,
    /// `Q = D W sin a + P (2(1 − p_l) + m_t sin² a + m cos² a)`, `W = 2 + m_t`.
    pub q_rest: S,
    /// The lift-off acceleration at `w = 0`, `−sin(a) Q / (J S)`.
    pub lift_off_rest: S,
}

/// The closed forms at `x = (a, p_l, s, m_t, p_t, I_t, K)`, given `sin a` and `cos a` (passed in
/// so that exact arithmetic can be used in tests).
pub fn closed_forms<S: Scalar>(x: &[S; 7], sin_a: S, cos_a: S) -> ClosedForms<S> {
    let [a, pl, s, mt, pt, it, k] = x.clone();
    let one = S::one();
    let two = S::from_exact(2.0);
    let q = one.clone() - pl.clone();
    let t = q.clone() * (one.clone() - s.clone());
    let r = one.clone() - t.clone();
    let j = pl.clone() * r.clone();
    let i3 = it.clone() + mt.clone() * pt.sqr();
    let u = cos_a.sqr();
    let v = sin_a.sqr();
    let d = pl.clone() * (two.clone() * u.clone() - t.clone());
    let m = one.clone() / (one / mt.clone() + pt.sqr() / it);
    let x_ = two.clone() * q.clone() + m.clone();
    let a2 = pl.clone() * (r.clone() - u.clone());
    let p = k.clone() * a.clone() + pl.clone() * sin_a.clone();
    let n_plus =
        pl.clone() * u.clone() * (two.clone() * q.clone() * s.clone() + r.clone() * m.clone())
            + (pl.clone() * t).sqr();
    let n = n_plus.clone() + pl.clone() * v.clone() * d.clone();
    let four = S::from_exact(4.0);
    let schur = (pl.clone() * q.sqr()
        + s.clone()
            * q.clone()
            * (pl.clone() * (r.clone() + pl.clone()) + two.clone() * q.clone())
        + four.clone() * pl.clone() * u.clone() * v.clone())
        / r.clone()
        + mt.clone() * v.clone()
        + m.clone() * u.clone();
    let bound = -(p.clone() * x_.clone() * u.clone()) / (d.clone() * sin_a.clone());
    let q_rest = pl
        * sin_a.clone()
        * (four * u.clone()
            + two.clone() * q.clone() * s
            + mt.clone() * (u.clone() + r)
            + m.clone() * u.clone())
        + k * a * (two * q + mt * v + m * u);
    let lift_off_rest = -(sin_a.clone() * q_rest.clone()) / (j.clone() * schur.clone());
    ClosedForms {
        sin_a,
        cos_a,
        j,
        i3,
        d,
        a2,
        x: x_,
        n,
        n_plus,
        p,
        schur,
        bound,
        q_rest,
        lift_off_rest,
    }
}

/// The model's parameters at `x`: unit leg mass, leg length and gravity,
/// `I_l = s · p_l (1 − p_l)`, torso length 1 (it does not enter the dynamics).
pub fn model_params<S: Scalar>(x: &[S; 7]) -> Params<S> {
    let [_, pl, s, mt, pt, it, k] = x.clone();
    Params {
        leg_mass: S::one(),
        leg_length: S::one(),
        gravity: S::one(),
        leg_com: pl.clone(),
        leg_inertia: s * pl.clone() * (S::one() - pl),
        torso_mass: mt,
        torso_length: S::one(),
        torso_com: pt,
        torso_inertia: it,
        spring: k,
    }
}

/// Enclosures of the lift-off acceleration at `w = 0` over a box.
#[derive(Clone, Copy, Debug)]
pub struct RestLiftOff {
    /// From the model's own equations (`θ̈` by [`model::accelerations`], `ÿ_swing` by
    /// [`model::swing_foot_acceleration_with`]) intersected with `−sin(a) (D θ̈1(0) + P) / J`
    /// (the second identity, with the model's `θ̈1(0)`).
    pub model: I,
    /// The closed form `−sin(a) Q / (J S)`.
    pub closed: I,
    /// The intersection of the two.
    pub both: I,
    /// `det M` from the model's mass matrix ([`model::mass_matrix_and_rhs`]).
    pub det_m: I,
}

/// The lift-off acceleration at `w = 0` over a box, enclosed from the model and in closed form.
pub fn lift_off_at_rest(x: &Cube, cf: &ClosedForms<I>) -> RestLiftOff {
    let params = model_params(x);
    let state = model::symmetric_initial_state(x[0], I::point(0.0));
    // `model::accelerations` is exactly these two calls; the mass matrix is kept for `det M`.
    let (mm, rhs) = model::mass_matrix_and_rhs(&params, &state[0..3], &state[3..6]);
    let acc = model::solve_sym3(&mm, &rhs);
    let [m11, m22, m33, m12, m13, m23] = mm;
    let det_m = m11 * (m22 * m33 - m23.sqr()) - m12 * (m12 * m33 - m13 * m23)
        + m13 * (m12 * m23 - m13 * m22);
    let direct = model::swing_foot_acceleration_with(&params, &state, &acc)[1];
    let via = -(cf.sin_a * (cf.d * acc[0] + cf.p)) / cf.j;
    // Every enclosure contains the true values, so the intersections are never empty in exact
    // terms; an empty one would be a bug, and is treated as "no information".
    let model = direct.intersect(via).unwrap_or(I::ENTIRE);
    let closed = cf.lift_off_rest;
    let both = model.intersect(closed).unwrap_or(I::ENTIRE);
    RestLiftOff {
        model,
        closed,
        both,
        det_m,
    }
}

// ---------------------------------------------------------------------------------------------
// The three arguments
// ---------------------------------------------------------------------------------------------

/// Where the facts at rest (`w = 0`: the lift-off acceleration `L0 < 0` and `S > 0`) come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Evidence {
    /// The closed forms `−sin(a) Q/(J S)` and `S`, intersected with the model's enclosures.
    ClosedForm,
    /// The model's own interval code for the facts at rest: `L0` from [`model::accelerations`]
    /// (with the second identity) and `det M > 0` from [`model::mass_matrix_and_rhs`]. The
    /// w-elimination (the identities of `MODEL.md`) and the pull bound `−P X cos²a / (D sin a)`
    /// still come from the closed forms in both modes.
    Model,
}

impl Evidence {
    pub fn name(self) -> &'static str {
        match self {
            Evidence::ClosedForm => "closed-form",
            Evidence::Model => "model",
        }
    }
    pub fn from_name(s: &str) -> Option<Evidence> {
        [Evidence::ClosedForm, Evidence::Model]
            .into_iter()
            .find(|e| e.name() == s)
    }
}

/// The argument that proves a leaf.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// `D > 0`, `N⁺ > 0`: where lift-off `≥ 0`, `F_y ≤ B < 0`.
    Pull,
    /// `D ≤ 0`: lift-off `< 0` for every `w`.
    NoLift,
    /// Sign of `D` unknown: each point is covered by one of the two.
    Split,
}

impl Kind {
    pub const ALL: [Kind; 3] = [Kind::Pull, Kind::NoLift, Kind::Split];

    /// The character in the tree string.
    pub fn code(self) -> char {
        match self {
            Kind::Pull => 'P',
            Kind::NoLift => 'N',
            Kind::Split => 'S',
        }
    }

    fn index(self) -> usize {
        match self {
            Kind::Pull => 0,
            Kind::NoLift => 1,
            Kind::Split => 2,
        }
    }

    /// The name used in reports.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Pull => "pull",
            Kind::NoLift => "no-lift",
            Kind::Split => "split",
        }
    }

    fn from_code(c: char) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.code() == c)
    }
}

/// An evaluation of a box: the closed forms and (if computed) the lift-off acceleration at rest.
pub struct BoxEval {
    pub cf: ClosedForms<I>,
    pub l0: Option<RestLiftOff>,
}

/// Evaluate the closed forms over a box.
pub fn evaluate(x: &Cube) -> BoxEval {
    let (sin_a, cos_a) = x[0].sin_cos();
    BoxEval {
        cf: closed_forms(x, sin_a, cos_a),
        l0: None,
    }
}

fn pos(x: I) -> bool {
    x.is_certainly_positive()
}

/// `sin a > 0`, `J > 0` and `p_l > 0` (the last for `N = N⁺ + p_l sin² a · D ≥ N⁺` where
/// `D ≥ 0`).
fn common_ok(x: &Cube, cf: &ClosedForms<I>) -> bool {
    pos(cf.sin_a) && pos(cf.j) && pos(x[1])
}

fn pull_ok(x: &Cube, cf: &ClosedForms<I>) -> bool {
    common_ok(x, cf) && pos(cf.d) && pos(cf.n_plus) && cf.bound.is_certainly_negative()
}

/// The no-lift argument's conditions other than the sign of `D`.
fn rest_ok(x: &Cube, cf: &ClosedForms<I>, l0: &RestLiftOff, ev: Evidence) -> bool {
    let (schur_pos, l0_neg) = match ev {
        Evidence::ClosedForm => (pos(cf.schur), l0.both.is_certainly_negative()),
        // S = det M / (J I3), with J > 0 and I3 > 0.
        Evidence::Model => (
            pos(l0.det_m) && pos(cf.i3),
            l0.model.is_certainly_negative(),
        ),
    };
    common_ok(x, cf) && schur_pos && x[3].inf() >= 0.0 && x[4].inf() >= 0.0 && l0_neg
}

fn no_lift_ok(x: &Cube, cf: &ClosedForms<I>, l0: &RestLiftOff, ev: Evidence) -> bool {
    rest_ok(x, cf, l0, ev) && !cf.d.is_empty() && cf.d.sup() <= 0.0
}

fn split_ok(x: &Cube, cf: &ClosedForms<I>, l0: &RestLiftOff, ev: Evidence) -> bool {
    rest_ok(x, cf, l0, ev) && pos(cf.n_plus) && pos(cf.p) && pos(cf.x) && pos(cf.cos_a)
}

/// Whether `kind`'s argument proves the statement over the box (every check certain).
pub fn check(kind: Kind, x: &Cube, ev: Evidence) -> bool {
    let e = evaluate(x);
    match kind {
        Kind::Pull => pull_ok(x, &e.cf),
        Kind::NoLift => no_lift_ok(x, &e.cf, &lift_off_at_rest(x, &e.cf), ev),
        Kind::Split => split_ok(x, &e.cf, &lift_off_at_rest(x, &e.cf), ev),
    }
}

/// The first argument that proves the statement over the box, if any.
pub fn decide(x: &Cube, ev: Evidence) -> Option<(Kind, BoxEval)> {
    let mut e = evaluate(x);
    if pull_ok(x, &e.cf) {
        return Some((Kind::Pull, e));
    }
    if !common_ok(x, &e.cf) {
        return None;
    }
    let l0 = lift_off_at_rest(x, &e.cf);
    e.l0 = Some(l0);
    if no_lift_ok(x, &e.cf, &l0, ev) {
        return Some((Kind::NoLift, e));
    }
    if split_ok(x, &e.cf, &l0, ev) {
        return Some((Kind::Split, e));
    }
    None
}

/// Why no argument decides the box: the enclosures of the deciding quantities.
pub fn diagnose(x: &Cube) -> String {
    let e = evaluate(x);
    let cf = &e.cf;
    let l0 = lift_off_at_rest(x, cf);
    let mut why = Vec::new();
    if !pos(cf.sin_a) {
        why.push(format!(
            "sin a not certainly positive ({}; at a = 0 the statement fails: lift-off = 0, F_y = weight)",
            cf.sin_a
        ));
    }
    why.push(format!("D ∈ {}", cf.d));
    why.push(format!("N ∈ {}, N⁺ ∈ {}", cf.n, cf.n_plus));
    why.push(format!(
        "lift-off at w = 0 ∈ {} (model {}, closed form {})",
        l0.both, l0.model, l0.closed
    ));
    why.push(format!("S ∈ {}, det M (model) ∈ {}", cf.schur, l0.det_m));
    why.join("; ")
}

mod bisection;
mod certificate;
pub use bisection::*;
pub use certificate::*;
