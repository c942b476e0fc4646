//! The parameter file of a model other than the Gomes–Ruina walker: `[model] kind = "…"`, the
//! model's parameters (decimal text kept exactly; a range `[lo, hi]` means every value in it),
//! `[guess]` with one key per unknown, and an
//! optional `[certify]` with `order` and `period` (2: an orbit of period two, a fixed point of
//! the two-step map). A file without `kind` is the Gomes–Ruina walker's
//! ([`crate::models::gomes_ruina::params`]).
//!
//! ```toml
//! [model]
//! kind = "simplest-walker"
//! slope = 0.009
//! [guess]
//! stance_angle = 0.2003
//! stance_rate = -0.1998
//! ```

use crate::arith::interval::Interval;
use crate::models::formula::{FormulaCondition, FormulaModel, Formulas};
use crate::models::gomes_ruina::model::GomesRuina;
use crate::models::gomes_ruina::params::validate_model;
use crate::models::gomes_ruina::params::{
    check_keys, line_of, number, number_from_value, param_value, param_value_from_value,
    positive_integer, table_line, toml_document, InputError, Number, ParamValue,
};
use crate::models::gomes_ruina::Params;
use crate::models::model::ModelTapes;
use crate::models::second_order::SecondOrder;
use crate::models::simplest_walker::SimplestWalker;
use toml_edit::{ImDocument, Item};

/// The model kinds this tool ships. A file without `kind` is the Gomes–Ruina walker run by its
/// own engine (with the paper's conditions, stability, theorems and continuation);
/// `gomes-ruina` is the same walker run by the library's generic pipeline.
pub const KINDS: &[&str] = &["gomes-ruina", "simplest-walker", "ode"];

/// Taylor orders `[certify] order` accepts.
pub const ORDERS: std::ops::RangeInclusive<usize> = 8..=32;

/// The Lohner-set wrappings `[certify] wrapping` accepts (the validated flow's names); the first
/// is the default.
pub const WRAPPINGS: &[&str] = &["qr", "parallelepiped"];

/// The default Taylor order.
pub const DEFAULT_ORDER: usize = 20;

/// A parsed model file.
#[derive(Clone, Debug)]
pub struct ModelFile {
    /// Where it was read from (for messages).
    pub path: String,
    /// The model kind.
    pub kind: String,
    /// The parameters as written (a decimal, or a range `[lo, hi]` meaning every value in it),
    /// in the model's order.
    pub parameters: Vec<(String, ParamValue)>,
    /// The guess, one number per unknown, in the model's order.
    pub guess: Vec<Number>,
    /// The Taylor order.
    pub order: usize,
    /// The period sought: fixed points of the `period`-fold map (1 or 2).
    pub period: usize,
    /// Bits of the extended-precision enclosures of `F(m)` and the return time (53: double).
    pub precision: u32,
    /// The Lohner sets' basis (`[certify] wrapping`, one of [`WRAPPINGS`]; steering).
    pub wrapping: String,
    /// The Taylor order of the C¹ runs' Jacobian series (`[certify] jacobian_order`; steering,
    /// any order is sound); `None`: [`ModelFile::c1_order`]'s default.
    pub jacobian_order: Option<usize>,
    /// For `kind = "ode"`: the formulas (the parameters are then sorted by name).
    pub formulas: Option<Formulas>,
}

/// The `[model] kind` of a file, if it has one (`None` for the Gomes–Ruina walker's files and for
/// text that is not TOML, which the walker's parser then reports).
pub fn peek_kind(source: &str) -> Option<String> {
    let doc = ImDocument::parse(source.to_string()).ok()?;
    let kind = doc.get("model")?.get("kind")?;
    Some(kind.as_str().unwrap_or("<not a string>").to_string())
}

/// The recorded model of a kind, or `None` for a kind this tool does not ship.
pub fn tapes_of(kind: &str) -> Option<ModelTapes> {
    match kind {
        "simplest-walker" => Some(ModelTapes::record(&SimplestWalker)),
        "gomes-ruina" => Some(ModelTapes::record(&GomesRuina)),
        _ => None,
    }
}

/// The recorded first-derivative model ([`SecondOrder`]) of a kind, differentiated in parameter
/// `param`, or `None` for a kind this tool does not ship.
pub fn second_order_tapes_of(kind: &str, param: usize) -> Option<ModelTapes> {
    match kind {
        "simplest-walker" => Some(ModelTapes::record(&SecondOrder {
            base: &SimplestWalker,
            param,
        })),
        "gomes-ruina" => Some(ModelTapes::record(&SecondOrder {
            base: &GomesRuina,
            param,
        })),
        _ => None,
    }
}

/// Physical ranges of a kind's parameters, checked on the exact enclosures: `(name, lo, hi)`.
fn physical_ranges(kind: &str) -> &'static [(&'static str, f64, f64)] {
    match kind {
        // Downhill, and below the slope at which the stance leg could not stay on the ground.
        "simplest-walker" => &[("slope", 0.0, 0.5)],
        _ => &[],
    }
}

impl ModelFile {
    /// The Jacobian order of the C¹ runs: the file's `[certify] jacobian_order`, else the
    /// Taylor order, or half of it for a symmetric model (whose `DG` claims no multiplier and
    /// serves only Krawczyk, multiplying the box's radius: for the Gomes–Ruina walker a third
    /// less time, the box 0.3% wider).
    ///
    /// # Errors
    /// The file's order is above the Taylor order (lowered by `--order`).
    pub fn c1_order(&self, symmetric: bool) -> Result<usize, String> {
        match self.jacobian_order {
            Some(q) if jacobian_orders(self.order).contains(&q) => Ok(q),
            Some(q) => Err(format!(
                "`certify.jacobian_order` = {q} is above the Taylor order {}",
                self.order
            )),
            None if symmetric => Ok((self.order / 2).max(*jacobian_orders(self.order).start())),
            None => Ok(self.order),
        }
    }

    /// Read and parse `path`.
    ///
    /// # Errors
    /// As [`ModelFile::parse`], or the file cannot be read.
    pub fn read(path: &str) -> Result<Self, InputError> {
        let source = std::fs::read_to_string(path).map_err(|e| InputError::Io {
            path: path.to_string(),
            message: e.to_string(),
        })?;
        Self::parse(path, &source)
    }

    /// Parse a model file.
    ///
    /// # Errors
    /// Malformed TOML; an unknown kind; unknown, missing or non-numeric keys; a parameter whose
    /// exact enclosure leaves its physical range; an order outside [`ORDERS`]. Each message
    /// names the key and the line.
    pub fn parse(path: &str, source: &str) -> Result<Self, InputError> {
        let err = |message: String| InputError::Invalid {
            path: path.to_string(),
            message,
        };
        let doc = toml_document(source, &err)?;
        let root = doc.as_table();
        let table = |name: &str| -> Result<Option<&toml_edit::Table>, InputError> {
            match root.get(name) {
                None => Ok(None),
                Some(Item::Table(t)) => Ok(Some(t)),
                Some(other) => {
                    let line = other.span().map(|s| line_of(source, s.start)).unwrap_or(0);
                    Err(err(format!("`{name}` must be a table (line {line})")))
                }
            }
        };
        let model_t = table("model")?.ok_or_else(|| err("missing section [model]".into()))?;
        let kind = match model_t.get("kind").map(|k| (k.as_str(), k)) {
            Some((Some(k), _)) => k.to_string(),
            Some((None, item)) => {
                let line = item.span().map(|s| line_of(source, s.start)).unwrap_or(0);
                return Err(err(format!("`model.kind` (line {line}) must be a string")));
            }
            None => return Err(err("missing key `model.kind`".into())),
        };
        if kind == "ode" {
            return parse_ode(path, source, root, model_t, &err);
        }
        for (key, item) in root.iter() {
            if !["model", "guess", "certify"].contains(&key) {
                let line = item.span().map(|s| line_of(source, s.start)).unwrap_or(0);
                return Err(err(format!(
                    "unknown section or key `{key}` (line {line}); expected [model], [guess], [certify]"
                )));
            }
        }
        let Some(tapes) = tapes_of(&kind) else {
            return Err(err(format!(
                "unknown model kind `{kind}` (line {}); this tool ships: {} (a file without `kind` is the Gomes–Ruina walker for its own engine)",
                table_line(model_t, source),
                KINDS.join(", ")
            )));
        };
        let mut allowed: Vec<&str> = vec!["kind"];
        allowed.extend(tapes.parameters.iter().map(String::as_str));
        check_keys(model_t, "model", &allowed, source, &err)?;
        let mut parameters = Vec::new();
        for name in &tapes.parameters {
            let item = model_t.get(name).ok_or_else(|| {
                err(format!(
                    "missing key `model.{name}` in [model] (line {})",
                    table_line(model_t, source)
                ))
            })?;
            let n = param_value(item, &format!("model.{name}"), source, &err)?;
            parameters.push((name.clone(), n));
        }
        for &(name, lo, hi) in physical_ranges(&kind) {
            let (_, n) = parameters
                .iter()
                .find(|(k, _)| k == name)
                .expect("ranges name parameters");
            let x = n.enclosure();
            if !(x.inf() >= lo && x.sup() <= hi) {
                return Err(err(format!(
                    "`model.{name}` (line {}) = {} is outside the physical range [{lo}, {hi}]",
                    n.lo.line,
                    n.text()
                )));
            }
        }
        if kind == "gomes-ruina" {
            let values: Vec<ParamValue> = parameters.iter().map(|(_, v)| v.clone()).collect();
            let walker = Params::from_array(std::array::from_fn(|i| values[i].clone()));
            validate_model(&walker, &err)?;
        }
        let guess_t = table("guess")?.ok_or_else(|| err("missing section [guess]".into()))?;
        let names: Vec<&str> = tapes.unknowns.iter().map(String::as_str).collect();
        check_keys(guess_t, "guess", &names, source, &err)?;
        let mut guess = Vec::new();
        for name in &names {
            let item = guess_t.get(name).ok_or_else(|| {
                err(format!(
                    "missing key `guess.{name}` in [guess] (line {})",
                    table_line(guess_t, source)
                ))
            })?;
            guess.push(number(item, &format!("guess.{name}"), source, &err)?);
        }
        let CertifyKeys {
            order,
            period,
            precision,
            wrapping,
            jacobian_order,
        } = certify_settings(table("certify")?, source, &err)?;
        if tapes.symmetric && period != 1 {
            return Err(err(format!(
                "`certify.period` = {period}: the {kind} model is shot over half a symmetric \
                 orbit, which has no k-fold iterate; use period 1"
            )));
        }
        Ok(ModelFile {
            path: path.to_string(),
            kind,
            parameters,
            guess,
            order,
            period,
            precision,
            wrapping,
            jacobian_order,
            formulas: None,
        })
    }

    /// The formula model of an `ode` file.
    pub fn formula_model(&self) -> Option<FormulaModel> {
        let names: Vec<String> = self.parameters.iter().map(|(k, _)| k.clone()).collect();
        self.formulas
            .as_ref()
            .map(|f| FormulaModel::parse(f, &names).expect("checked by parse"))
    }

    /// The recorded model.
    pub fn tapes(&self) -> ModelTapes {
        match self.formula_model() {
            Some(m) => ModelTapes::record(&m),
            None => tapes_of(&self.kind).expect("checked by parse"),
        }
    }

    /// The parameters' exact enclosures (for an `ode` file, followed by the formulas' decimal
    /// constants).
    pub fn params_interval(&self) -> Vec<Interval> {
        let mut p: Vec<Interval> = self.parameters.iter().map(|(_, n)| n.enclosure()).collect();
        if let Some(m) = self.formula_model() {
            p.extend(
                m.decimals
                    .iter()
                    .map(|d| Interval::from_decimal(d).expect("checked by the parser")),
            );
        }
        p
    }

    /// The guess in doubles (steering).
    pub fn guess_f64(&self) -> Vec<f64> {
        self.guess.iter().map(|n| n.value).collect()
    }
}

fn string_list(
    t: &toml_edit::Table,
    key: &str,
    section: &str,
    source: &str,
    err: &dyn Fn(String) -> InputError,
) -> Result<Vec<String>, InputError> {
    let line = table_line(t, source);
    let item = t
        .get(key)
        .ok_or_else(|| err(format!("missing key `{section}.{key}` (line {line})")))?;
    let arr = item.as_array().ok_or_else(|| {
        err(format!(
            "`{section}.{key}` (line {line}) must be a list of strings"
        ))
    })?;
    arr.iter()
        .map(|v| {
            v.as_str().map(str::to_string).ok_or_else(|| {
                err(format!(
                    "`{section}.{key}` (line {line}) must be a list of strings"
                ))
            })
        })
        .collect()
}

fn string_key(
    t: &toml_edit::Table,
    key: &str,
    section: &str,
    source: &str,
    err: &dyn Fn(String) -> InputError,
) -> Result<String, InputError> {
    let line = table_line(t, source);
    t.get(key)
        .and_then(|i| i.as_str())
        .map(str::to_string)
        .ok_or_else(|| err(format!("`{section}.{key}` (line {line}) must be a string")))
}

/// The optional `[conditions]` table: `name = { along = "formula" }` or `{ start = "formula" }`,
/// with `required = true` for a condition the orbit must satisfy to be admissible.
fn conditions_of(
    root: &toml_edit::Table,
    source: &str,
    err: &dyn Fn(String) -> InputError,
) -> Result<Vec<FormulaCondition>, InputError> {
    let Some(item) = root.get("conditions") else {
        return Ok(Vec::new());
    };
    let Item::Table(t) = item else {
        return Err(err("`conditions` must be a table [conditions]".into()));
    };
    let line = table_line(t, source);
    let mut out = Vec::new();
    for (name, item) in t.iter() {
        let shape = || {
            err(format!(
                "`conditions.{name}` (line {line}) must be {{ along = \"formula\" }} or \
                 {{ start = \"formula\" }}, optionally with required = true"
            ))
        };
        let Some(c) = item.as_inline_table() else {
            return Err(shape());
        };
        let mut at = None;
        let mut required = false;
        for (k, v) in c.iter() {
            match (k, v.as_str(), v.as_bool()) {
                ("start" | "along", Some(f), _) if at.is_none() => {
                    at = Some((k.to_string(), f.to_string()))
                }
                ("required", _, Some(b)) => required = b,
                _ => return Err(shape()),
            }
        }
        let Some((at, function)) = at else {
            return Err(shape());
        };
        out.push(FormulaCondition {
            name: name.to_string(),
            at,
            function,
            required,
        });
    }
    Ok(out)
}

/// `kind = "ode"`: variables, parameters (an inline table of decimals), field formulas, the
/// section and the guess point.
fn parse_ode(
    path: &str,
    source: &str,
    root: &toml_edit::Table,
    model_t: &toml_edit::Table,
    err: &dyn Fn(String) -> InputError,
) -> Result<ModelFile, InputError> {
    for (key, item) in root.iter() {
        if !["model", "section", "conditions", "guess", "certify"].contains(&key) {
            let line = item.span().map(|s| line_of(source, s.start)).unwrap_or(0);
            return Err(err(format!(
                "unknown section or key `{key}` (line {line}); expected [model], [section], [conditions], [guess], [certify]"
            )));
        }
    }
    check_keys(
        model_t,
        "model",
        &["kind", "variables", "parameters", "field"],
        source,
        err,
    )?;
    let variables = string_list(model_t, "variables", "model", source, err)?;
    let field = string_list(model_t, "field", "model", source, err)?;
    let mut parameters: Vec<(String, ParamValue)> = Vec::new();
    if let Some(item) = model_t.get("parameters") {
        let Some(table) = item.as_inline_table() else {
            return Err(err(format!(
                "`model.parameters` (line {}) must be an inline table, e.g. {{ mu = 1 }}",
                table_line(model_t, source)
            )));
        };
        for (k, v) in table.iter() {
            parameters.push((
                k.to_string(),
                param_value_from_value(v, &format!("model.parameters.{k}"), source, err)?,
            ));
        }
    }
    parameters.sort_by(|a, b| a.0.cmp(&b.0));
    let Some(Item::Table(section_t)) = root.get("section") else {
        return Err(err(
            "missing section [section] (with `function` and `direction`)".into(),
        ));
    };
    check_keys(
        section_t,
        "section",
        &["function", "direction"],
        source,
        err,
    )?;
    let formulas = Formulas {
        variables: variables.clone(),
        field,
        section: string_key(section_t, "function", "section", source, err)?,
        direction: string_key(section_t, "direction", "section", source, err)?,
        conditions: conditions_of(root, source, err)?,
    };
    let names: Vec<String> = parameters.iter().map(|(k, _)| k.clone()).collect();
    FormulaModel::parse(&formulas, &names).map_err(err)?;
    let Some(Item::Table(guess_t)) = root.get("guess") else {
        return Err(err("missing section [guess] (with `point`)".into()));
    };
    check_keys(guess_t, "guess", &["point"], source, err)?;
    let line = table_line(guess_t, source);
    let point = guess_t
        .get("point")
        .and_then(|i| i.as_array())
        .ok_or_else(|| {
            err(format!(
                "`guess.point` (line {line}) must be a list of numbers"
            ))
        })?;
    if point.len() != variables.len() {
        return Err(err(format!(
            "`guess.point` (line {line}) has {} numbers for {} variables",
            point.len(),
            variables.len()
        )));
    }
    let guess = point
        .iter()
        .map(|v| number_from_value(v, "guess.point", source, err))
        .collect::<Result<Vec<_>, _>>()?;
    let certify = match root.get("certify") {
        Some(Item::Table(t)) => Some(t),
        _ => None,
    };
    let CertifyKeys {
        order,
        period,
        precision,
        wrapping,
        jacobian_order,
    } = certify_settings(certify, source, err)?;
    Ok(ModelFile {
        path: path.to_string(),
        kind: "ode".into(),
        parameters,
        guess,
        order,
        period,
        precision,
        wrapping,
        jacobian_order,
        formulas: Some(formulas),
    })
}

/// The keys of a model file's `[certify]` table.
struct CertifyKeys {
    order: usize,
    period: usize,
    precision: u32,
    wrapping: String,
    jacobian_order: Option<usize>,
}

/// The `[certify]` table: the Taylor order, the period, the working precision in bits, the
/// Lohner sets' wrapping and the C¹ runs' Jacobian order.
fn certify_settings(
    t: Option<&toml_edit::Table>,
    source: &str,
    err: &dyn Fn(String) -> InputError,
) -> Result<CertifyKeys, InputError> {
    let (mut order, mut period, mut precision) = (DEFAULT_ORDER, 1, 53);
    let mut wrapping = WRAPPINGS[0].to_string();
    let Some(t) = t else {
        return Ok(CertifyKeys {
            order,
            period,
            precision,
            wrapping,
            jacobian_order: None,
        });
    };
    check_keys(
        t,
        "certify",
        &["order", "period", "precision", "wrapping", "jacobian_order"],
        source,
        err,
    )?;
    if let Some(i) = t.get("order") {
        order = positive_integer(i, "certify.order", *ORDERS.end(), source, err)?;
        if !ORDERS.contains(&order) {
            return Err(err(format!(
                "`certify.order` must be in {}..={}",
                ORDERS.start(),
                ORDERS.end()
            )));
        }
    }
    if let Some(i) = t.get("period") {
        period = positive_integer(i, "certify.period", 2, source, err)?;
    }
    if let Some(i) = t.get("precision") {
        let max = crate::arith::mp_interval::MAX_PRECISION as usize;
        let bits = positive_integer(i, "certify.precision", max, source, err)?;
        if bits < 53 {
            return Err(err(format!(
                "`certify.precision` must be in 53..={max} (53 = double)"
            )));
        }
        precision = bits as u32;
    }
    if let Some(i) = t.get("wrapping") {
        wrapping = i
            .as_str()
            .filter(|w| WRAPPINGS.contains(w))
            .ok_or_else(|| {
                err(format!(
                    "`certify.wrapping` (line {}) must be one of: {}",
                    i.span().map(|s| line_of(source, s.start)).unwrap_or(0),
                    WRAPPINGS.join(", ")
                ))
            })?
            .to_string();
    }
    let jacobian_order = match t.get("jacobian_order") {
        Some(i) => {
            let q = positive_integer(i, "certify.jacobian_order", *ORDERS.end(), source, err)?;
            if !jacobian_orders(order).contains(&q) {
                return Err(err(format!(
                    "`certify.jacobian_order` = {q} must be in {}..={order} (at most the Taylor \
                     order)",
                    jacobian_orders(order).start()
                )));
            }
            Some(q)
        }
        None => None,
    };
    Ok(CertifyKeys {
        order,
        period,
        precision,
        wrapping,
        jacobian_order,
    })
}

/// The Jacobian orders a C¹ run of Taylor order `order` accepts.
pub fn jacobian_orders(order: usize) -> std::ops::RangeInclusive<usize> {
    4.min(order)..=order
}
