//! The parameter file: model parameters, the initial guess and method settings.
//!
//! Numbers keep their **decimal text**: the certifier encloses `0.7` as the decimal written, not
//! as the nearest double. A model parameter may also be a narrow range `[lo, hi]`, meaning every
//! value in it.
//!
//! ```toml
//! [model]            # non-dimensional: leg mass, leg length and gravity are the units
//! leg_mass = 1
//! leg_length = 1
//! gravity = 1
//! leg_com = 0.5        # distance from the hip
//! leg_inertia = 0.09   # central moment of inertia
//! torso_mass = 0.7
//! torso_length = 0.6   # for drawing and the COM check
//! torso_com = 0.3      # distance from the hip
//! torso_inertia = 0.0196
//! spring = 1.5         # each hip spring
//! [guess]
//! half_phi = 0.716749728386
//! torso_rate = -7.43120601953
//! ```
//!
//! Centres of mass are measured from the hip. Moments of inertia are central moments (about the
//! link's own centre of mass), given directly: no radius of gyration, so no ambiguity about which
//! mass it refers to (see `MODEL.md` on the paper's torso inertia).

use crate::arith::interval::Interval;
use crate::models::gomes_ruina::{Params, PARAM_NAMES};
use std::ops::Range;
use thiserror::Error;
use toml_edit::{ImDocument, Item, Value};

/// Unusable input: the message names the key and the line.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum InputError {
    #[error("{path}: {message}")]
    Invalid { path: String, message: String },
    #[error("{path}: cannot read: {message}")]
    Io { path: String, message: String },
}

/// A number as written in the file, with its double value (for the f64 modes) and its line.
#[derive(Clone, Debug, PartialEq)]
pub struct Number {
    /// The literal's text, as written (underscores included).
    pub text: String,
    /// The nearest double, for approximate computations only.
    pub value: f64,
    /// 1-based line in the file.
    pub line: usize,
}

/// A model parameter: a single decimal, or a range of values `[lo, hi]`.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamValue {
    pub lo: Number,
    pub hi: Number,
}

impl ParamValue {
    /// A point value.
    pub fn point(n: Number) -> Self {
        ParamValue {
            lo: n.clone(),
            hi: n,
        }
    }
    /// Whether this is a single value.
    pub fn is_point(&self) -> bool {
        self.lo.text == self.hi.text
    }
    /// The approximate midpoint, for f64 modes.
    pub fn mid(&self) -> f64 {
        0.5 * (self.lo.value + self.hi.value)
    }
    /// The exact enclosure: the hull of the two decimals' enclosures.
    pub fn enclosure(&self) -> Interval {
        let e = |n: &Number| Interval::from_decimal(&n.text).expect("validated at parse time");
        e(&self.lo).hull(e(&self.hi))
    }
    /// The value as written, for messages and certificates.
    pub fn text(&self) -> String {
        if self.is_point() {
            self.lo.text.clone()
        } else {
            format!("[{}, {}]", self.lo.text, self.hi.text)
        }
    }
}

/// Settings of the f64 search.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchSettings {
    /// Newton iterations at most.
    pub max_iterations: usize,
    /// Convergence: `|H|∞` below this.
    pub tolerance: f64,
    /// RK4 step for `--method rk4`.
    pub rk4_step: f64,
}

impl Default for SearchSettings {
    fn default() -> Self {
        SearchSettings {
            max_iterations: 30,
            tolerance: 1e-13,
            rk4_step: 10f64.powf(-4.5),
        }
    }
}

/// The Taylor orders `[certify] order` accepts: the ones with which the paper's gait certifies.
pub const CERTIFY_ORDERS: std::ops::RangeInclusive<usize> = 10..=28;

/// Settings of the validated integrator and the certifier.
#[derive(Clone, Debug, PartialEq)]
pub struct CertifySettings {
    /// Taylor order of the validated steps.
    pub order: usize,
    /// Working precision in bits of the point enclosure (53 = double).
    pub precision: u32,
    /// Taylor order of the extended-precision point enclosure (0 = automatic).
    pub precision_order: usize,
}

impl Default for CertifySettings {
    fn default() -> Self {
        CertifySettings {
            order: 20,
            precision: 53,
            precision_order: 0,
        }
    }
}

/// A parsed parameter file.
#[derive(Clone, Debug)]
pub struct ParamFile {
    /// Where it came from, for messages.
    pub path: String,
    /// The whole text, kept verbatim for certificates.
    pub source: String,
    /// The model parameters as written.
    pub model: Params<ParamValue>,
    /// The guess `(half_phi, torso_rate)`.
    pub guess: [Number; 2],
    pub search: SearchSettings,
    pub certify: CertifySettings,
}

impl ParamFile {
    /// Read and validate a parameter file.
    pub fn read(path: &str) -> Result<Self, InputError> {
        let source = std::fs::read_to_string(path).map_err(|e| InputError::Io {
            path: path.to_string(),
            message: e.to_string(),
        })?;
        Self::parse(path, &source)
    }

    /// The walker's parameter file of a model file of kind `gomes-ruina` (`[model] kind`), for
    /// the engine's commands the generic pipeline does not run (`continue`, `stability`): the
    /// same parameters and guess, and `[certify]`'s order and precision. The generic
    /// pipeline's own keys (`kind`, `[certify] wrapping` and `jacobian_order`, steering of its
    /// certify, and `period = 1`) are blanked in place, so that every line keeps its number;
    /// any other period is refused.
    ///
    /// # Errors
    /// Malformed TOML, another kind, a period other than 1, and everything [`ParamFile::parse`]
    /// refuses.
    pub fn parse_model_file(path: &str, source: &str) -> Result<Self, InputError> {
        let err = |message: String| InputError::Invalid {
            path: path.to_string(),
            message,
        };
        let doc = toml_document(source, &err)?;
        let root = doc.as_table();
        let mut blanks: Vec<std::ops::Range<usize>> = Vec::new();
        let mut take = |table: &str, key: &str| -> Option<String> {
            let t = root.get(table)?.as_table()?;
            let (k, item) = t.get_key_value(key)?;
            let (from, to) = (k.span()?.start, item.span()?.end);
            blanks.push(from..to);
            Some(item.as_value()?.to_string().trim().to_string())
        };
        let kind = take("model", "kind");
        if kind.as_deref() != Some("\"gomes-ruina\"") {
            return Err(err(format!(
                "not a model file of kind gomes-ruina (kind {})",
                kind.unwrap_or_else(|| "absent".into())
            )));
        }
        if let Some(period) = take("certify", "period") {
            if period != "1" {
                return Err(err(format!(
                    "certify.period = {period}: the walker's engine proves period-one gaits only"
                )));
            }
        }
        take("certify", "wrapping");
        take("certify", "jacobian_order");
        let mut text = source.to_string();
        for r in blanks {
            let spaces: String = text[r.clone()]
                .chars()
                .map(|c| if c == '\n' { '\n' } else { ' ' })
                .collect();
            text.replace_range(r, &spaces);
        }
        Self::parse(path, &text)
    }

    /// Parse and validate parameter-file text.
    ///
    /// # Errors
    /// Malformed TOML; unknown, missing or duplicated keys; non-numbers, inf and nan;
    /// non-positive masses, lengths, inertias or gravity; a negative spring; a centre of mass
    /// outside its link. Each message names the key and the line.
    pub fn parse(path: &str, source: &str) -> Result<Self, InputError> {
        let err = |message: String| InputError::Invalid {
            path: path.to_string(),
            message,
        };
        let doc = toml_document(source, &err)?;
        let root = doc.as_table();
        for (key, item) in root.iter() {
            if !["model", "guess", "search", "certify"].contains(&key) {
                let line = item.span().map(|s| line_of(source, s.start)).unwrap_or(0);
                return Err(err(format!(
                    "unknown section or key `{key}` (line {line}); expected [model], [guess], [search], [certify]"
                )));
            }
        }
        let section = |name: &str| -> Result<Option<&toml_edit::Table>, InputError> {
            match root.get(name) {
                None => Ok(None),
                Some(Item::Table(t)) => Ok(Some(t)),
                Some(other) => {
                    let line = other.span().map(|s| line_of(source, s.start)).unwrap_or(0);
                    Err(err(format!("`{name}` must be a table (line {line})")))
                }
            }
        };
        let model_t = section("model")?.ok_or_else(|| err("missing section [model]".into()))?;
        let guess_t = section("guess")?.ok_or_else(|| err("missing section [guess]".into()))?;

        check_keys(model_t, "model", &PARAM_NAMES, source, &err)?;
        let mut values = Vec::with_capacity(10);
        for name in PARAM_NAMES {
            let item = model_t.get(name).ok_or_else(|| {
                err(format!(
                    "missing key `model.{name}` in [model] (line {})",
                    table_line(model_t, source)
                ))
            })?;
            values.push(param_value(item, &format!("model.{name}"), source, &err)?);
        }
        let model = Params::from_array(values.try_into().expect("ten parameters"));
        validate_model(&model, &err)?;

        check_keys(guess_t, "guess", &["half_phi", "torso_rate"], source, &err)?;
        let guess_item = |k: &str| {
            guess_t
                .get(k)
                .ok_or_else(|| {
                    err(format!(
                        "missing key `guess.{k}` in [guess] (line {})",
                        table_line(guess_t, source)
                    ))
                })
                .and_then(|item| number(item, &format!("guess.{k}"), source, &err))
        };
        let guess = [guess_item("half_phi")?, guess_item("torso_rate")?];

        let mut search = SearchSettings::default();
        if let Some(t) = section("search")? {
            check_keys(
                t,
                "search",
                &["max_iterations", "tolerance", "rk4_step"],
                source,
                &err,
            )?;
            if let Some(i) = t.get("max_iterations") {
                search.max_iterations =
                    positive_integer(i, "search.max_iterations", 1000, source, &err)?;
            }
            if let Some(i) = t.get("tolerance") {
                search.tolerance = positive_number(i, "search.tolerance", source, &err)?;
            }
            if let Some(i) = t.get("rk4_step") {
                search.rk4_step = positive_number(i, "search.rk4_step", source, &err)?;
            }
        }
        let mut certify = CertifySettings::default();
        if let Some(t) = section("certify")? {
            check_keys(
                t,
                "certify",
                &["order", "precision", "precision_order"],
                source,
                &err,
            )?;
            if let Some(i) = t.get("order") {
                certify.order = positive_integer(i, "certify.order", 60, source, &err)?;
                if !CERTIFY_ORDERS.contains(&certify.order) {
                    return Err(err(format!(
                        "`certify.order` (line {}) must be in {}..={}: below, the half step needs \
                         more than 2000 steps; above, the steps grow so long that H(m) widens until \
                         Krawczyk fails (the box radius is 1.7e-12 at order 20, 3.9e-10 at 28, and \
                         certification fails from 30)",
                        item_line(i, source),
                        CERTIFY_ORDERS.start(),
                        CERTIFY_ORDERS.end()
                    )));
                }
            }
            if let Some(i) = t.get("precision") {
                certify.precision =
                    positive_integer(i, "certify.precision", 4096, source, &err)? as u32;
                if certify.precision < 53 {
                    return Err(err(format!(
                        "`certify.precision` must be at least 53 bits (line {})",
                        item_line(i, source)
                    )));
                }
            }
            if let Some(i) = t.get("precision_order") {
                certify.precision_order =
                    positive_integer(i, "certify.precision_order", 120, source, &err)?;
            }
        }
        Ok(ParamFile {
            path: path.to_string(),
            source: source.to_string(),
            model,
            guess,
            search,
            certify,
        })
    }

    /// The model parameters as doubles (range midpoints), for the f64 modes.
    pub fn params_f64(&self) -> Params<f64> {
        self.model.map(|v| v.mid())
    }

    /// The model parameters as enclosures of the decimals written (ranges as their hulls).
    ///
    /// # Soundness
    /// Each enclosure is the tightest interval of doubles around the exact decimal value, so the
    /// parameters of the proof are the ones written, not their nearest doubles.
    pub fn params_interval(&self) -> Params<Interval> {
        self.model.map(|v| {
            let lo = Interval::from_decimal(&v.lo.text).expect("validated at parse time");
            let hi = Interval::from_decimal(&v.hi.text).expect("validated at parse time");
            lo.hull(hi)
        })
    }

    /// The guess as enclosures of the decimals written.
    pub fn guess_interval(&self) -> [Interval; 2] {
        self.guess
            .clone()
            .map(|n| Interval::from_decimal(&n.text).expect("validated at parse time"))
    }

    /// The guess as doubles.
    pub fn guess_f64(&self) -> [f64; 2] {
        [self.guess[0].value, self.guess[1].value]
    }

    /// Whether some model parameter is a range.
    pub fn has_parameter_ranges(&self) -> bool {
        self.model.to_array().iter().any(|v| !v.is_point())
    }
}

/// The TOML document of `source`, or the parse error with its line.
pub(crate) fn toml_document(
    source: &str,
    err: &dyn Fn(String) -> InputError,
) -> Result<ImDocument<String>, InputError> {
    ImDocument::parse(source.to_string()).map_err(|e| {
        let line = e.span().map(|s| line_of(source, s.start)).unwrap_or(0);
        err(format!(
            "malformed TOML at line {line}: {}",
            e.message().trim()
        ))
    })
}

pub(crate) fn line_of(source: &str, offset: usize) -> usize {
    source[..offset.min(source.len())].matches('\n').count() + 1
}

/// The line of a table's header.
pub(crate) fn table_line(t: &toml_edit::Table, source: &str) -> usize {
    t.span().map(|s| line_of(source, s.start)).unwrap_or(0)
}

fn item_line(item: &Item, source: &str) -> usize {
    item.span().map(|s| line_of(source, s.start)).unwrap_or(0)
}

fn value_span(v: &Value) -> Option<Range<usize>> {
    v.span()
}

pub(crate) fn check_keys(
    t: &toml_edit::Table,
    section: &str,
    allowed: &[&str],
    source: &str,
    err: &dyn Fn(String) -> InputError,
) -> Result<(), InputError> {
    for (key, item) in t.iter() {
        if !allowed.contains(&key) {
            let line = t
                .key(key)
                .and_then(|k| k.span())
                .or_else(|| item.span())
                .map(|s| line_of(source, s.start))
                .unwrap_or(0);
            return Err(err(format!(
                "unknown key `{section}.{key}` (line {line}); allowed: {}",
                allowed.join(", ")
            )));
        }
    }
    Ok(())
}

pub(crate) fn number_from_value(
    v: &Value,
    key: &str,
    source: &str,
    err: &dyn Fn(String) -> InputError,
) -> Result<Number, InputError> {
    let span = value_span(v);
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
    if let Err(e) = Interval::from_decimal(&text) {
        return Err(err(format!(
            "`{key}` (line {line}): cannot enclose {text} exactly: {e}"
        )));
    }
    Ok(Number { text, value, line })
}

pub(crate) fn number(
    item: &Item,
    key: &str,
    source: &str,
    err: &dyn Fn(String) -> InputError,
) -> Result<Number, InputError> {
    match item {
        Item::Value(v) => number_from_value(v, key, source, err),
        _ => Err(err(format!(
            "`{key}` (line {}) must be a number",
            item_line(item, source)
        ))),
    }
}

pub(crate) fn param_value(
    item: &Item,
    key: &str,
    source: &str,
    err: &dyn Fn(String) -> InputError,
) -> Result<ParamValue, InputError> {
    match item {
        Item::Value(v) => param_value_from_value(v, key, source, err),
        _ => Ok(ParamValue::point(number(item, key, source, err)?)),
    }
}

/// A parameter's value: a decimal, or a range `[lo, hi]` of two decimals with `lo ≤ hi`.
pub(crate) fn param_value_from_value(
    v: &Value,
    key: &str,
    source: &str,
    err: &dyn Fn(String) -> InputError,
) -> Result<ParamValue, InputError> {
    if let Value::Array(a) = v {
        let line = value_span(v).map(|s| line_of(source, s.start)).unwrap_or(0);
        if a.len() != 2 {
            return Err(err(format!(
                "`{key}` (line {line}): a range is written [lo, hi] with two numbers"
            )));
        }
        let lo = number_from_value(a.get(0).expect("len 2"), key, source, err)?;
        let hi = number_from_value(a.get(1).expect("len 2"), key, source, err)?;
        if lo.value > hi.value {
            return Err(err(format!(
                "`{key}` (line {line}): range [{}, {}] has lo > hi",
                lo.text, hi.text
            )));
        }
        return Ok(ParamValue { lo, hi });
    }
    Ok(ParamValue::point(number_from_value(v, key, source, err)?))
}

/// The exact enclosure of a parameter's recorded text (as [`ParamValue::text`] writes it): a
/// decimal, or `[lo, hi]`, enclosed as the hull of the two decimals' enclosures.
///
/// # Errors
/// The text is neither, or a range has `lo > hi`.
pub fn enclose_recorded(text: &str) -> Result<Interval, String> {
    let t = text.trim();
    let Some(inner) = t.strip_prefix('[').and_then(|r| r.strip_suffix(']')) else {
        return Interval::from_decimal(t).map_err(|e| e.to_string());
    };
    let parts: Vec<&str> = inner.split(',').map(str::trim).collect();
    let [lo, hi] = parts[..] else {
        return Err(format!(
            "`{t}`: a range is written [lo, hi] with two numbers"
        ));
    };
    let (lo, hi) = (
        Interval::from_decimal(lo).map_err(|e| e.to_string())?,
        Interval::from_decimal(hi).map_err(|e| e.to_string())?,
    );
    if lo.inf() > hi.sup() {
        return Err(format!("`{t}`: the range has lo > hi"));
    }
    Ok(lo.hull(hi))
}

fn positive_number(
    item: &Item,
    key: &str,
    source: &str,
    err: &dyn Fn(String) -> InputError,
) -> Result<f64, InputError> {
    let n = number(item, key, source, err)?;
    if n.value <= 0.0 {
        return Err(err(format!(
            "`{key}` (line {}) must be positive, found {}",
            n.line, n.text
        )));
    }
    Ok(n.value)
}

pub(crate) fn positive_integer(
    item: &Item,
    key: &str,
    max: usize,
    source: &str,
    err: &dyn Fn(String) -> InputError,
) -> Result<usize, InputError> {
    let line = item_line(item, source);
    match item.as_integer() {
        Some(i) if i >= 1 && (i as usize) <= max => Ok(i as usize),
        _ => Err(err(format!(
            "`{key}` (line {line}) must be an integer in 1..={max}"
        ))),
    }
}

/// The walker's physical checks: positive masses, lengths, gravity and inertias, a spring that
/// does not push, centres of mass on their links (on the decimals' exact enclosures).
pub(crate) fn validate_model(
    m: &Params<ParamValue>,
    err: &dyn Fn(String) -> InputError,
) -> Result<(), InputError> {
    let positive = [
        ("leg_mass", &m.leg_mass, "a mass"),
        ("leg_length", &m.leg_length, "a length"),
        ("gravity", &m.gravity, "gravity"),
        ("leg_inertia", &m.leg_inertia, "an inertia"),
        ("torso_mass", &m.torso_mass, "a mass"),
        ("torso_length", &m.torso_length, "a length"),
        ("torso_inertia", &m.torso_inertia, "an inertia"),
    ];
    // The checks look at the enclosures of the decimals, not at their nearest doubles: a
    // literal such as `3e-324` rounds to a positive double but encloses to `[0, 5e-324]`.
    let enclosure = |v: &ParamValue| {
        let e = |n: &Number| Interval::from_decimal(&n.text).expect("validated at parse time");
        e(&v.lo).hull(e(&v.hi))
    };
    for (name, v, what) in positive {
        if !enclosure(v).is_certainly_positive() {
            return Err(err(format!(
                "`model.{name}` (line {}) is {what} and must be positive, found {} (enclosed in {})",
                v.lo.line,
                v.text(),
                enclosure(v)
            )));
        }
    }
    if enclosure(&m.spring).inf() < 0.0 {
        return Err(err(format!(
            "`model.spring` (line {}) must not be negative, found {} (enclosed in {})",
            m.spring.lo.line,
            m.spring.text(),
            enclosure(&m.spring)
        )));
    }
    let coms = [
        ("leg_com", &m.leg_com, "leg_length", &m.leg_length),
        ("torso_com", &m.torso_com, "torso_length", &m.torso_length),
    ];
    for (name, com, lname, len) in coms {
        let (c, l) = (enclosure(com), enclosure(len));
        if c.inf() < 0.0 || c.sup() > l.inf() {
            return Err(err(format!(
                "`model.{name}` (line {}) = {} lies outside [0, {lname} = {}]",
                com.lo.line,
                com.text(),
                len.text()
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    pub const PAPER: &str = "[model]\nleg_mass = 1\nleg_length = 1\ngravity = 1\nleg_com = 0.5\nleg_inertia = 0.09\ntorso_mass = 0.7\ntorso_length = 0.6\ntorso_com = 0.3\ntorso_inertia = 0.0196\nspring = 1.5\n[guess]\nhalf_phi = 0.716749728386\ntorso_rate = -7.43120601953\n";

    #[test]
    fn parses_the_paper_case_keeping_text() {
        let f = ParamFile::parse("t", PAPER).unwrap();
        assert_eq!(f.model.torso_mass.lo.text, "0.7");
        assert_eq!(f.model.torso_mass.lo.line, 7);
        assert_eq!(f.guess[1].text, "-7.43120601953");
        assert_eq!(f.params_f64().spring, 1.5);
    }

    #[test]
    fn refuses_bad_inputs_naming_key_and_line() {
        let cases = [
            (
                PAPER.replace("spring = 1.5", "spring = -1"),
                "model.spring",
                "line 11",
            ),
            (
                PAPER.replace("gravity = 1", "gravity = 0"),
                "model.gravity",
                "line 4",
            ),
            (
                PAPER.replace("leg_com = 0.5", "leg_com = 1.5"),
                "model.leg_com",
                "line 5",
            ),
            (
                PAPER.replace("torso_mass = 0.7", "torso_mass = nan"),
                "model.torso_mass",
                "line 7",
            ),
            (
                PAPER.replace("torso_mass = 0.7", "torso_mass = \"a\""),
                "model.torso_mass",
                "line 7",
            ),
            (
                PAPER.replace("spring = 1.5", "spring = 1.5\nspirng = 2"),
                "model.spirng",
                "line 12",
            ),
            (
                PAPER.replace("leg_inertia = 0.09\n", ""),
                "model.leg_inertia",
                "",
            ),
        ];
        for (text, key, line) in cases {
            let e = ParamFile::parse("t", &text).unwrap_err().to_string();
            assert!(e.contains(key) && e.contains(line), "{e}");
        }
    }

    #[test]
    fn ranges() {
        let f = ParamFile::parse(
            "t",
            &PAPER.replace("spring = 1.5", "spring = [1.4999, 1.5001]"),
        )
        .unwrap();
        assert!(!f.model.spring.is_point());
        assert!((f.model.spring.mid() - 1.5).abs() < 1e-15);
        assert!(
            ParamFile::parse("t", &PAPER.replace("spring = 1.5", "spring = [1.6, 1.5]")).is_err()
        );
    }
}
