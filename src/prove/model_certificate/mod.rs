//! Certificates of periodic orbits of any model ([`crate::models::model_file`]): the run that
//! proves one, the document it writes, and `verify`, which re-proves every claim from the stored
//! parameter text.

use crate::arith::interval::Interval as I;
use crate::flow::poincare::{MapFailure, MapSettings, PoincareMap};
use crate::flow::step::Wrapping;
use crate::models::model::ModelTapes;
use crate::models::model_file::{tapes_of, ModelFile};
use crate::prove::fixed_point::{self, FixedPointProof, Multipliers, Search, Stability};
use crate::prove::full_step::{self, FullStepClaim};
use crate::prove::model_conditions::{self, ConditionClaim};
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};
use std::collections::BTreeMap;

mod verify;

pub use verify::{is_model_certificate, verify, ModelVerification};

/// The document's format name.
pub const FORMAT: &str = "walker-prove model certificate";
/// The document's format version.
pub const FORMAT_VERSION: u64 = 1;

/// Every field `verify` reads, with its kind.
#[rustfmt::skip]
pub const FIELDS: &[crate::prove::document::Field] = {
    use crate::prove::document::{field, Kind};
    &[
        field("format", Kind::Input, "must name this format"),
        field("format_version", Kind::Input, "must be this version"),
        field("kind", Kind::Input, "the model, recorded anew from this tool's code"),
        field("parameters", Kind::Input, "each decimal text, or range `[lo, hi]` (every value in it), re-enclosed exactly"),
        field("order", Kind::Input, "the Taylor order, re-run"),
        field("jacobian_order", Kind::Input, "the Taylor order of the C¹ runs' Jacobian series (absent: order), re-run"),
        field("precision", Kind::Input, "bits of the extended-precision enclosures of F(m) and of the return time (absent: 53, double), re-run"),
        field("wrapping", Kind::Input, "the Lohner sets' basis, qr or parallelepiped (absent: qr), re-run"),
        field("integrator", Kind::Input, "the validated integrator's stepping revision, 1 (absent) or 2 (flow::poincare::Stepping), re-run with it"),
        field("period", Kind::Input, "the period: fixed points of the period-fold map, re-run"),
        field("min_time", Kind::Input, "crossings before this time do not count (part of the map's definition), re-run"),
        field("formulas", Kind::Input, "kind ode: the variables, field, section and direction as written, re-parsed"),
        field("formulas.variables", Kind::Input, "the state variables' names, re-parsed"),
        field("formulas.field", Kind::Input, "one formula per variable, re-parsed"),
        field("formulas.section", Kind::Input, "the section function, re-parsed"),
        field("formulas.direction", Kind::Input, "increasing or decreasing, re-read"),
        field("formulas.conditions", Kind::Input, "the file's [conditions] (absent: none), re-parsed"),
        field("formulas.conditions[].name", Kind::Input, "the condition's name"),
        field("formulas.conditions[].at", Kind::Input, "start or along"),
        field("formulas.conditions[].function", Kind::Input, "the quantity that must be positive, re-parsed"),
        field("formulas.conditions[].required", Kind::Input, "whether the orbit is admissible only when it holds (absent: false)"),
        field("m", Kind::Steering, "the Krawczyk centre, used (it must lie in the box), never trusted"),
        field("derivative_box", Kind::Steering, "the box over which DP is enclosed (absent: the box itself), used (it must contain the box), never trusted"),
        field("claims", Kind::Claim, "the claims below"),
        field("claims.unique", Kind::Claim, "must equal the recomputed verdict K(X) ⊆ int X"),
        field("claims.box", Kind::Claim, "the box X of the theorem: Krawczyk re-run on it"),
        field("claims.krawczyk_image", Kind::Claim, "must contain the recomputed K(X)"),
        field("claims.return_time", Kind::Claim, "must contain the recomputed time enclosure over X"),
        field("claims.transversality", Kind::Claim, "must contain the recomputed ∇g·f at the crossing over the derivative box (and be positive)"),
        field("claims.derivative", Kind::Claim, "must contain the recomputed DP over the derivative box, entry by entry (symmetric shooting: DG = I + DH)"),
        field("claims.trace", Kind::Claim, "must contain the recomputed trace of DP"),
        field("claims.determinant", Kind::Claim, "must contain the recomputed determinant of DP"),
        field("claims.multipliers", Kind::Claim, "must contain the recomputed eigenvalue enclosures, of the same shape"),
        field("claims.stability", Kind::Claim, "must equal the recomputed verdict"),
        field("claims.first_image", Kind::Claim, "period 2: must contain the recomputed image of the box under one step"),
        field("claims.excludes_period_one", Kind::Claim, "period 2: must equal the recomputed verdict that the box and its one-step image are disjoint (no period-one orbit in the box)"),
        field("claims.conditions", Kind::Claim, "the model's conditions (absent: it has none), each recomputed; they must be the model's, in its order"),
        field("claims.conditions[].name", Kind::Claim, "must be the model's name of the condition"),
        field("claims.conditions[].at", Kind::Claim, "must be the model's: start (at the initial states of the box) or along (over the segment from the start to the crossing)"),
        field("claims.conditions[].bound", Kind::Claim, "start: must contain the recomputed quantity over the box; along: must contain the recomputed enclosure of its minimum over the segment"),
        field("claims.conditions[].verdict", Kind::Claim, "must equal the recomputed holds, violated or undecided, and follow from the stored bound or witness"),
        field("claims.conditions[].witness", Kind::Claim, "along, when violated (and only then): where the quantity is certainly negative"),
        field("claims.conditions[].witness.time", Kind::Claim, "must contain the recomputed time interval"),
        field("claims.conditions[].witness.value", Kind::Claim, "must contain the recomputed value there (and be certainly negative)"),
        field("claims.full_step", Kind::Claim, "kind gomes-ruina: the full step's stability (prove::full_step), recomputed over the re-proved box (absent: not claimed, and the stability is the half map's)"),
        field("claims.full_step.touchdown_time", Kind::Claim, "must contain the recomputed 2t*"),
        field("claims.full_step.touchdown_acceleration", Kind::Claim, "must contain the recomputed vertical acceleration of the swing foot at touchdown"),
        field("claims.full_step.tangential", Kind::Claim, "must equal the recomputed verdict: tangential, and the first touchdown"),
        field("claims.full_step.c0", Kind::Claim, "per perturbation direction (below), for the same directions as recomputed"),
        field("claims.full_step.c0.torso_rate", Kind::Claim, "must contain the recomputed c0 = −∂(min h)/∂δ along the torso rate"),
        field("claims.full_step.c0.half_phi", Kind::Claim, "the same, along half_phi"),
        field("claims.full_step.c0.leg_rates", Kind::Claim, "the same, along both leg rates"),
        field("claims.full_step.c0.stance_rate", Kind::Claim, "the same, along the stance leg's rate"),
        field("claims.full_step.k", Kind::Claim, "per direction, as c0"),
        field("claims.full_step.k.torso_rate", Kind::Claim, "must contain the recomputed square-root coefficient k (impact speed k √|δ|)"),
        field("claims.full_step.k.half_phi", Kind::Claim, "the same, along half_phi"),
        field("claims.full_step.k.leg_rates", Kind::Claim, "the same, along both leg rates"),
        field("claims.full_step.k.stance_rate", Kind::Claim, "the same, along the stance leg's rate"),
        field("claims.full_step.landing_delay", Kind::Claim, "must contain the recomputed landing time after the tangency"),
        field("claims.full_step.impact_speed", Kind::Claim, "must contain the recomputed impact speed there"),
        field("claims.full_step.distance_lower", Kind::Claim, "must be at most the recomputed lower bound of the jump's distance"),
        field("claims.full_step.verdict", Kind::Claim, "must equal the recomputed verdict (unstable or undecided); claims.stability must equal it"),
        field("claims.full_step.reason", Kind::Record, "why undecided: kept, never a claim"),
        field("statement", Kind::Claim, "must be the statement generated from the verified claims"),
        field("tool_version", Kind::Record, "kept"),
        field("seconds", Kind::Record, "kept"),
        field("contraction", Kind::Record, "kept (‖I − C DF‖ of the proving run)"),
    ]
};

pub use crate::prove::document::Stored;
use crate::prove::document::{interval as iv, show, stored as st};

/// The claims of a model certificate.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Claims {
    /// `K(X) ⊆ int X`: exactly one fixed point in the box.
    pub unique: bool,
    /// The box `X`.
    #[serde(rename = "box")]
    pub x: Vec<Stored>,
    /// `K(X)`.
    pub krawczyk_image: Vec<Stored>,
    /// The return (step) time over `X`.
    pub return_time: Stored,
    /// `∇g · f` at the crossing, over `X`.
    pub transversality: Stored,
    /// `DP` over `X`.
    pub derivative: Vec<Vec<Stored>>,
    /// Its trace.
    pub trace: Stored,
    /// Its determinant.
    pub determinant: Stored,
    /// The eigenvalue enclosures: `{"real": [...]}`, `{"complex": {"re", "im"}}` or
    /// `"unresolved"`.
    pub multipliers: Value,
    /// The stability verdict.
    pub stability: Stability,
    /// Period 2: the box's image under one step.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub first_image: Option<Vec<Stored>>,
    /// Period 2: whether the box and its one-step image are disjoint.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub excludes_period_one: Option<bool>,
    /// The model's conditions ([`crate::models::model::Model::conditions`]), in its order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub conditions: Vec<ConditionClaim>,
    /// Kind `gomes-ruina`: the full step's stability ([`full_step`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub full_step: Option<FullStepClaim>,
}

/// A model certificate.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ModelCertificate {
    pub format: String,
    pub format_version: u64,
    pub kind: String,
    pub parameters: BTreeMap<String, String>,
    pub order: usize,
    /// The C¹ runs' Jacobian order (absent: `order`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jacobian_order: Option<usize>,
    #[serde(default = "double", skip_serializing_if = "is_double")]
    pub precision: u32,
    #[serde(default = "qr", skip_serializing_if = "is_qr")]
    pub wrapping: String,
    /// The stepping revision ([`Stepping::revision`]; absent: 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub integrator: Option<u64>,
    #[serde(default = "one")]
    pub period: usize,
    #[serde(default)]
    pub min_time: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub formulas: Option<crate::models::formula::Formulas>,
    pub m: Vec<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub derivative_box: Option<Vec<Stored>>,
    pub claims: Claims,
    pub statement: String,
    pub tool_version: String,
    pub seconds: f64,
    pub contraction: f64,
}

fn one() -> usize {
    1
}

fn qr() -> String {
    Wrapping::Qr.name().into()
}

fn is_qr(w: &str) -> bool {
    w == Wrapping::Qr.name()
}

fn double() -> u32 {
    53
}

fn is_double(bits: &u32) -> bool {
    *bits == 53
}

/// The extended-precision settings for `bits` (`None` at 53), from the parameters' texts
/// (each decimal, not a range) and the formulas' decimal constants, enclosed at that precision.
///
/// # Errors
/// A precision outside 53..=MAX_PRECISION, a range parameter, a text that is not a decimal.
pub fn precise_for(
    bits: u32,
    texts: &[String],
    decimals: &[String],
) -> Result<Option<fixed_point::Precise>, String> {
    use crate::arith::mp_interval::{with_precision, MpInterval, MAX_PRECISION};
    if !(53..=MAX_PRECISION).contains(&bits) {
        return Err(format!("precision must be in 53..={MAX_PRECISION} bits"));
    }
    if bits == 53 {
        return Ok(None);
    }
    if texts.iter().any(|t| t.trim_start().starts_with('[')) {
        return Err(
            "precision above 53 bits needs point parameters: with a range, its width, not \
             rounding, limits the box"
                .into(),
        );
    }
    let params = with_precision(bits, || {
        texts
            .iter()
            .chain(decimals)
            .map(|t| MpInterval::from_decimal(t.trim()).map_err(|e| format!("`{t}`: {e}")))
            .collect::<Result<Vec<_>, _>>()
    })?;
    Ok(Some(fixed_point::Precise::new(bits, params)))
}

/// Period 2: the one-step image of the box, and whether it misses the box (then the box holds
/// no fixed point of the one-step map).
fn lower_period(map: &PoincareMap, x: &[I]) -> Result<(Vec<I>, bool), MapFailure> {
    let once = PoincareMap::new(map.tapes(), map.params().to_vec(), map.settings());
    let image = once.enclose(x, false)?.unknowns;
    let disjoint = image.iter().zip(x).any(|(a, b)| a.intersect(*b).is_none());
    Ok((image, disjoint))
}

fn multipliers_json(m: &Multipliers) -> Value {
    match m {
        Multipliers::Real(v) => json!({"real": v.iter().map(|&x| st(x)).collect::<Vec<_>>()}),
        Multipliers::ComplexPair { re, im } => json!({"complex": {"re": st(*re), "im": st(*im)}}),
        Multipliers::Unresolved => json!("unresolved"),
    }
}

/// The parameters of a statement, from their recorded texts: " with a = 1 and every
/// mu ∈ [0.99, 1.01] (each decimal exactly)", or nothing for a model without parameters.
pub fn parameter_phrase<'a>(parameters: impl Iterator<Item = (&'a str, &'a str)>) -> String {
    let (mut points, mut ranges) = (Vec::new(), Vec::new());
    for (k, v) in parameters {
        if v.trim_start().starts_with('[') {
            ranges.push(format!("{k} ∈ {v}"));
        } else {
            points.push(format!("{k} = {v}"));
        }
    }
    let ranges = if ranges.is_empty() {
        String::new()
    } else {
        format!("every {}", ranges.join(" and every "))
    };
    match (points.is_empty(), ranges.is_empty()) {
        (true, true) => String::new(),
        (false, true) => format!(" with {} (each decimal exactly)", points.join(", ")),
        (true, false) => format!(" with {ranges} (each decimal exactly)"),
        (false, false) => format!(
            " with {} and {ranges} (each decimal exactly)",
            points.join(", ")
        ),
    }
}

/// The model as a statement names it: the formulas for kind `ode`, else the kind.
pub fn describe_model(kind: &str, formulas: Option<&crate::models::formula::Formulas>) -> String {
    match formulas {
        Some(f) => format!(
            "the ODE ({})' = ({}) with the section {} = 0 crossed {}",
            f.variables.join(", "),
            f.field.join(", "),
            f.section,
            f.direction
        ),
        None => format!("the {kind} model"),
    }
}

/// `" after time T"` for a map whose crossings count only after `T` (nothing for `T = 0`).
pub fn after_time(min_time: f64) -> String {
    if min_time > 0.0 {
        format!(" after time {min_time}")
    } else {
        String::new()
    }
}

/// The statement, generated from the claims (and nothing else).
pub fn statement(
    kind: &str,
    tapes: &ModelTapes,
    parameters: &BTreeMap<String, String>,
    min_time: f64,
    formulas: Option<&crate::models::formula::Formulas>,
    c: &Claims,
) -> String {
    if !c.unique {
        return "nothing is proved: K(X) is not inside X".into();
    }
    let params = parameter_phrase(parameters.iter().map(|(k, v)| (k.as_str(), v.as_str())));
    let bx: Vec<String> = tapes
        .unknowns
        .iter()
        .zip(&c.x)
        .map(|(n, s)| format!("{n} ∈ {}", show(s)))
        .collect();
    let stab = match c.stability {
        Stability::AsymptoticallyStable => {
            "it is asymptotically stable: every multiplier lies inside the unit circle".to_string()
        }
        Stability::Unstable => {
            "it is unstable: a multiplier lies outside the unit circle".to_string()
        }
        Stability::Undecided => "its stability is not decided".to_string(),
    };
    let model = describe_model(kind, formulas);
    let after = after_time(min_time);
    let reset = if tapes.has_reset {
        " (then the reset)"
    } else {
        ""
    };
    let (bx, time) = (bx.join(", "), show(&c.return_time));
    let conditions = model_conditions::sentence(tapes, &c.conditions);
    if tapes.symmetric {
        let (stab, full) = match &c.full_step {
            Some(f) => (String::new(), full_step::sentence(f)),
            None => (format!("; {stab}"), String::new()),
        };
        return format!(
            "For {model}{params}, the symmetric-shooting residual H (read at the first counting \
             crossing of the section{after}{reset}) has exactly one zero in the box {bx}: half of \
             a symmetric periodic orbit, fixed by the reversor at both ends; the half period lies \
             in {time}; the crossing is transversal and satisfies the counting rule{stab} \
             (symmetric shooting does not give the orbit's multipliers).{full}{conditions}"
        );
    }
    let what = match c.excludes_period_one {
        Some(true) => "the two-step map (an orbit of period two: the box and its image under one step are disjoint, so no period-one orbit lies in it)",
        Some(false) => "the two-step map (the box may hold a period-one orbit)",
        None => "the map",
    };
    format!(
        "For {model}{params}, {what} from the unknowns to the first counting \
         crossing of the section{after}{reset} has exactly one fixed point in the box {bx}; its \
         return time lies in {time}; the crossing is transversal and satisfies the counting rule; \
         {stab}.{conditions}"
    )
}

/// The outcome of `certify` on a model file.
pub struct ModelRun {
    pub search: Search,
    pub proof: FixedPointProof,
    pub certificate: ModelCertificate,
    /// The time to the proof of the fixed point (the search, Krawczyk and what they need),
    /// before the claims built on it.
    pub existence_seconds: f64,
}

/// The claims of a proof; with `full_step` (kind gomes-ruina: the full step's stability
/// argument's claim over this proof), its verdict is the stability's.
fn claims_of(
    map: &PoincareMap,
    p: &FixedPointProof,
    lower: Option<&(Vec<I>, bool)>,
    full_step: Option<FullStepClaim>,
) -> Result<Claims, MapFailure> {
    Ok(Claims {
        stability: full_step
            .as_ref()
            .map_or(p.stability.verdict, |f| f.verdict),
        full_step,
        conditions: model_conditions::claims(map.tapes(), map.params(), &p.x, &p.over_box)
            .map_err(MapFailure)?,
        first_image: lower.map(|(img, _)| img.iter().map(|&v| st(v)).collect()),
        excludes_period_one: lower.map(|&(_, d)| d),
        unique: p.unique,
        x: p.x.iter().map(|&v| st(v)).collect(),
        krawczyk_image: p.k.iter().map(|&v| st(v)).collect(),
        return_time: st(p.time),
        transversality: st(p.over_box.transversality),
        derivative: p
            .dp
            .iter()
            .map(|row| row.iter().map(|&v| st(v)).collect())
            .collect(),
        trace: st(p.stability.trace),
        determinant: st(p.stability.determinant),
        multipliers: multipliers_json(&p.stability.multipliers),
    })
}

/// The map, with the widest parameter given as a range (`texts[k]` starting with `[`), if any,
/// carried in the Lohner set: then `F(m)` is enclosed by the mean-value form in it, as in a
/// continuation's box segment, instead of being wrapped at every step. A range's width is
/// never narrowed: the proof holds for every value in every range.
fn map_for<'a>(
    tapes: &'a ModelTapes,
    params: Vec<I>,
    texts: &[String],
    s: MapSettings,
    period: usize,
) -> PoincareMap<'a> {
    let widest = (0..texts.len())
        .filter(|&k| texts[k].trim_start().starts_with('['))
        .max_by(|&a, &b| params[a].wid().total_cmp(&params[b].wid()));
    let map = PoincareMap::new(tapes, params, s).iterated(period);
    match widest {
        Some(k) => map.continuing(k),
        None => map,
    }
}

/// A file's parameters' texts, in the model's order.
fn texts_of(file: &ModelFile) -> Vec<String> {
    file.parameters.iter().map(|(_, v)| v.text()).collect()
}

/// The recorded model a document names (by `kind`, and for kind `ode` by its formulas as
/// written), with its parameters' exact enclosures (the named ones in the tape's order, then the
/// formulas' decimal constants).
///
/// # Errors
/// An unknown kind, formulas that do not parse or do not go with the kind, parameters that are
/// not exactly the model's, bad decimals.
pub fn recorded_model(
    kind: &str,
    formulas: Option<&crate::models::formula::Formulas>,
    parameters: &std::collections::BTreeMap<String, String>,
) -> Result<
    (
        ModelTapes,
        Option<crate::models::formula::FormulaModel>,
        Vec<I>,
    ),
    String,
> {
    let names: Vec<String> = parameters.keys().cloned().collect();
    let formula_model = match (kind, formulas) {
        ("ode", Some(f)) => Some(
            crate::models::formula::FormulaModel::parse(f, &names)
                .map_err(|e| format!("`formulas`: {e}"))?,
        ),
        ("ode", None) => return Err("kind ode needs `formulas`".into()),
        (_, Some(_)) => return Err("`formulas` go with kind ode only".into()),
        _ => None,
    };
    let tapes = match &formula_model {
        Some(m) => ModelTapes::record(m),
        None => tapes_of(kind).ok_or_else(|| format!("unknown model kind `{kind}`"))?,
    };
    let mut expected: Vec<&String> = tapes
        .parameters
        .iter()
        .filter(|p| !p.starts_with('#'))
        .collect();
    expected.sort();
    if names.iter().ne(expected.iter().copied()) {
        return Err(format!(
            "`parameters` must name exactly: {}",
            tapes
                .parameters
                .iter()
                .filter(|p| !p.starts_with('#'))
                .cloned()
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    let mut params = Vec::new();
    for name in tapes.parameters.iter().filter(|p| !p.starts_with('#')) {
        let text = &parameters[name];
        params.push(
            crate::models::gomes_ruina::params::enclose_recorded(text)
                .map_err(|e| format!("parameter `{name}`: {e}"))?,
        );
    }
    for d in formula_model.iter().flat_map(|m| m.decimals.iter()) {
        params.push(I::from_decimal(d).map_err(|e| format!("constant `{d}`: {e}"))?);
    }
    Ok((tapes, formula_model, params))
}

/// The map's `min_time` for a file: for an ODE (whose guess lies on the section) half the return
/// time from the guess, rounded to six digits (steering that becomes part of the map's
/// definition, recorded as an input); zero for models with a reset.
pub fn min_time_for(file: &ModelFile, tapes: &ModelTapes) -> Result<f64, MapFailure> {
    if file.formulas.is_none() {
        return Ok(0.0);
    }
    let map = map_for(
        tapes,
        file.params_interval(),
        &[],
        settings_of(file, tapes, 0.0)?,
        1,
    );
    let (_, t) = map.float_map(&file.guess_f64())?;
    let half: f64 = format!("{:.5e}", 0.5 * t).parse().unwrap_or(0.0);
    Ok(half)
}

/// The map a file asks for.
pub fn map_of<'a>(file: &ModelFile, tapes: &'a ModelTapes) -> Result<PoincareMap<'a>, MapFailure> {
    let min_time = min_time_for(file, tapes)?;
    Ok(map_for(
        tapes,
        file.params_interval(),
        &texts_of(file),
        settings_of(file, tapes, min_time)?,
        file.period,
    ))
}

/// The map settings a file asks for, with the map's `min_time`.
fn settings_of(
    file: &ModelFile,
    tapes: &ModelTapes,
    min_time: f64,
) -> Result<MapSettings, MapFailure> {
    let wrapping = Wrapping::parse(&file.wrapping)
        .ok_or_else(|| MapFailure(format!("unknown wrapping `{}`", file.wrapping)))?;
    Ok(MapSettings {
        order: file.order,
        min_time,
        wrapping,
        c1_jacobian_order: Some(file.c1_order(tapes.symmetric).map_err(MapFailure)?),
        ..MapSettings::default()
    })
}

/// Search from the file's guess, then prove the fixed point.
///
/// # Errors
/// The search diverged, or the proof failed (with the reason).
pub fn certify(file: &ModelFile) -> Result<ModelRun, MapFailure> {
    certify_with(file, 53)
}

/// [`precise_for`] for a file's parameters and its formulas' constants.
///
/// # Errors
/// As [`precise_for`].
pub fn precise_of(file: &ModelFile, bits: u32) -> Result<Option<fixed_point::Precise>, String> {
    let decimals = file.formula_model().map(|m| m.decimals).unwrap_or_default();
    precise_for(bits, &texts_of(file), &decimals)
}

/// [`certify`] with `F(m)` and the return time enclosed at `bits` of working precision.
///
/// # Errors
/// As [`certify`], and a precision that cannot be used (a range parameter, out of range).
pub fn certify_with(file: &ModelFile, bits: u32) -> Result<ModelRun, MapFailure> {
    let start = std::time::Instant::now();
    let tapes = file.tapes();
    let precise = precise_of(file, bits).map_err(MapFailure)?;
    let map = map_of(file, &tapes)?;
    let search = fixed_point::search(&map, &file.guess_f64())?;
    let proof = fixed_point::prove_with(&map, &search.point, precise.as_ref())?;
    let lower = if file.period == 2 {
        Some(lower_period(&map, &proof.x)?)
    } else {
        None
    };
    let parameters: BTreeMap<String, String> = file
        .parameters
        .iter()
        .map(|(k, n)| (k.clone(), n.text()))
        .collect();
    let existence_seconds = start.elapsed().as_secs_f64();
    let full_step = (full_step::applies_to(&file.kind) && file.period == 1)
        .then(|| full_step::claim(map.params(), file.order, &proof))
        .flatten();
    let claims = claims_of(&map, &proof, lower.as_ref(), full_step)?;
    let certificate = ModelCertificate {
        format: FORMAT.into(),
        format_version: FORMAT_VERSION,
        kind: file.kind.clone(),
        statement: statement(
            &file.kind,
            &tapes,
            &parameters,
            map.settings().min_time,
            file.formulas.as_ref(),
            &claims,
        ),
        parameters,
        order: file.order,
        integrator: Some(map.settings().stepping.revision()),
        jacobian_order: map
            .settings()
            .c1_jacobian_order
            .filter(|&q| q != file.order),
        precision: bits,
        wrapping: file.wrapping.clone(),
        period: file.period,
        min_time: map.settings().min_time,
        formulas: file.formulas.clone(),
        m: proof.m.clone(),
        derivative_box: (proof.derivative_box.iter().zip(&proof.x))
            .any(|(d, x)| d.inf() != x.inf() || d.sup() != x.sup())
            .then(|| proof.derivative_box.iter().map(|&v| st(v)).collect()),
        claims,
        tool_version: env!("CARGO_PKG_VERSION").into(),
        seconds: start.elapsed().as_secs_f64(),
        contraction: proof.contraction,
    };
    Ok(ModelRun {
        search,
        proof,
        certificate,
        existence_seconds,
    })
}
