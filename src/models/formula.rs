//! Models from formulas: an ODE `ẋ = f(x)` written as text, parsed once, evaluated over any
//! [`Scalar`] (so recorded into the same tapes as a Rust model).
//!
//! Grammar: `+ − * /`, `^` with an integer exponent, unary minus, `sin`, `cos`, `sqrt`, parentheses,
//! numbers, parameters and variables. A number that is not exactly a double (`0.1`) is enclosed
//! from its decimal text like a parameter, never rounded to a double; integers and other exact
//! doubles are exact constants.
//!
//! The periodic orbit is a fixed point of the return map `x ↦ φ(τ(x), x)`, `τ(x)` the first
//! time after `min_time` at which `g = 0` is crossed in the stated direction (the counting rule
//! is `±∇g · f > 0`, with `∇g` differentiated symbolically). The unknowns are the
//! whole state: `P` maps a neighbourhood of the section to the section, so `DP` has the
//! eigenvalue 0 along the flow and `DP − I` is invertible at a hyperbolic orbit; the other
//! eigenvalues are the orbit's multipliers.

use crate::arith::interval::Interval;
use crate::arith::scalar::Scalar;
use crate::models::model::{Condition, Model, Where};

/// A parsed expression.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// An exact double.
    Exact(f64),
    /// Parameter slot `i` (a named parameter or an enclosed decimal constant).
    Param(usize),
    /// State variable `i`.
    Var(usize),
    Neg(Box<Expr>),
    Add(Box<Expr>, Box<Expr>),
    Sub(Box<Expr>, Box<Expr>),
    Mul(Box<Expr>, Box<Expr>),
    Div(Box<Expr>, Box<Expr>),
    /// An integer power.
    Pow(Box<Expr>, i32),
    Sin(Box<Expr>),
    Cos(Box<Expr>),
    /// `√`, defined (for proofs) where the argument is certainly positive: on a set reaching 0
    /// or below its enclosure is the whole line, so no proof goes through there.
    Sqrt(Box<Expr>),
}

impl Expr {
    /// The derivative in variable `v`, symbolically (exact: no new constants but integers).
    pub fn derivative(&self, v: usize) -> Expr {
        use Expr::*;
        let b = |e: Expr| Box::new(e);
        match self {
            Exact(_) | Param(_) => Exact(0.0),
            Var(i) => Exact(if *i == v { 1.0 } else { 0.0 }),
            Neg(a) => Neg(b(a.derivative(v))),
            Add(x, y) => Add(b(x.derivative(v)), b(y.derivative(v))),
            Sub(x, y) => Sub(b(x.derivative(v)), b(y.derivative(v))),
            Mul(x, y) => Add(
                b(Mul(b(x.derivative(v)), y.clone())),
                b(Mul(x.clone(), b(y.derivative(v)))),
            ),
            Div(x, y) => Div(
                b(Sub(
                    b(Mul(b(x.derivative(v)), y.clone())),
                    b(Mul(x.clone(), b(y.derivative(v)))),
                )),
                b(Pow(y.clone(), 2)),
            ),
            Pow(x, n) => Mul(
                b(Mul(b(Exact(f64::from(*n))), b(Pow(x.clone(), n - 1)))),
                b(x.derivative(v)),
            ),
            Sin(x) => Mul(b(Cos(x.clone())), b(x.derivative(v))),
            Cos(x) => Neg(b(Mul(b(Sin(x.clone())), b(x.derivative(v))))),
            Sqrt(x) => Div(
                b(x.derivative(v)),
                b(Mul(b(Exact(2.0)), b(Sqrt(x.clone())))),
            ),
        }
    }

    /// The value over any scalar.
    pub fn eval<S: Scalar>(&self, p: &[S], x: &[S]) -> S {
        match self {
            Expr::Exact(c) => S::from_exact(*c),
            Expr::Param(i) => p[*i].clone(),
            Expr::Var(i) => x[*i].clone(),
            Expr::Neg(a) => -a.eval(p, x),
            Expr::Add(a, b) => a.eval(p, x) + b.eval(p, x),
            Expr::Sub(a, b) => a.eval(p, x) - b.eval(p, x),
            Expr::Mul(a, b) => a.eval(p, x) * b.eval(p, x),
            Expr::Div(a, b) => a.eval(p, x) / b.eval(p, x),
            Expr::Pow(a, n) => {
                let base = a.eval(p, x);
                let k = n.unsigned_abs();
                let mut acc = S::one();
                let mut sq = base;
                let mut e = k;
                // Binary powering; x² by the tight square.
                while e > 0 {
                    if e & 1 == 1 {
                        acc = acc * sq.clone();
                    }
                    e >>= 1;
                    if e > 0 {
                        sq = sq.sqr();
                    }
                }
                if *n < 0 {
                    S::one() / acc
                } else {
                    acc
                }
            }
            Expr::Sin(a) => a.eval(p, x).sin_cos().0,
            Expr::Cos(a) => a.eval(p, x).sin_cos().1,
            Expr::Sqrt(a) => a.eval(p, x).sqrt(),
        }
    }
}

/// The function names of the grammar (never names of variables or parameters).
pub const FUNCTIONS: [&str; 3] = ["sin", "cos", "sqrt"];

/// A parse error, with the byte position in the formula.
#[derive(Clone, Debug, PartialEq)]
pub struct ParseError {
    pub position: usize,
    pub message: String,
}

struct Parser<'a> {
    text: &'a str,
    pos: usize,
    variables: &'a [String],
    parameters: &'a [String],
    decimals: &'a mut Vec<String>,
}

impl Parser<'_> {
    fn err<T>(&self, message: impl Into<String>) -> Result<T, ParseError> {
        Err(ParseError {
            position: self.pos,
            message: message.into(),
        })
    }
    fn skip_ws(&mut self) {
        while self.text[self.pos..].starts_with(char::is_whitespace) {
            self.pos += self.text[self.pos..]
                .chars()
                .next()
                .map_or(1, char::len_utf8);
        }
    }
    fn peek(&mut self) -> Option<char> {
        self.skip_ws();
        self.text[self.pos..].chars().next()
    }
    fn eat(&mut self, c: char) -> bool {
        if self.peek() == Some(c) {
            self.pos += c.len_utf8();
            true
        } else {
            false
        }
    }
    /// sum := term (('+' | '-') term)*
    fn sum(&mut self, depth: usize) -> Result<Expr, ParseError> {
        let mut e = self.term(depth)?;
        loop {
            if self.eat('+') {
                e = Expr::Add(Box::new(e), Box::new(self.term(depth)?));
            } else if self.eat('-') {
                e = Expr::Sub(Box::new(e), Box::new(self.term(depth)?));
            } else {
                return Ok(e);
            }
        }
    }
    /// term := unary (('*' | '/') unary)*
    fn term(&mut self, depth: usize) -> Result<Expr, ParseError> {
        let mut e = self.unary(depth)?;
        loop {
            if self.eat('*') {
                e = Expr::Mul(Box::new(e), Box::new(self.unary(depth)?));
            } else if self.eat('/') {
                e = Expr::Div(Box::new(e), Box::new(self.unary(depth)?));
            } else {
                return Ok(e);
            }
        }
    }
    /// unary := '-' unary | power
    fn unary(&mut self, depth: usize) -> Result<Expr, ParseError> {
        if depth > 200 {
            return self.err("the formula nests too deeply");
        }
        if self.eat('-') {
            return Ok(Expr::Neg(Box::new(self.unary(depth + 1)?)));
        }
        self.power(depth)
    }
    /// power := atom ('^' integer)?
    fn power(&mut self, depth: usize) -> Result<Expr, ParseError> {
        let base = self.atom(depth)?;
        if self.eat('^') {
            let negative = self.eat('-');
            self.skip_ws();
            let start = self.pos;
            while self.text[self.pos..].starts_with(|c: char| c.is_ascii_digit()) {
                self.pos += 1;
            }
            let digits = &self.text[start..self.pos];
            let fractional = self.text[self.pos..].starts_with(['.', 'e', 'E']);
            if fractional {
                self.pos = start;
            }
            let Some(n) = digits.parse::<i32>().ok().filter(|_| !fractional) else {
                return self.err("`^` takes an integer exponent (at most 2^31 − 1)");
            };
            if self.peek() == Some('^') {
                return self.err("write a^(b c) as a^n with one integer n; `^` does not chain");
            }
            return Ok(Expr::Pow(Box::new(base), if negative { -n } else { n }));
        }
        Ok(base)
    }
    fn atom(&mut self, depth: usize) -> Result<Expr, ParseError> {
        match self.peek() {
            Some('(') => {
                self.pos += 1;
                let e = self.sum(depth + 1)?;
                if !self.eat(')') {
                    return self.err("expected `)`");
                }
                Ok(e)
            }
            Some(c) if c.is_ascii_digit() || c == '.' => self.number(),
            Some(c) if c.is_alphabetic() || c == '_' => {
                let start = self.pos;
                while self.text[self.pos..].starts_with(|c: char| c.is_alphanumeric() || c == '_') {
                    self.pos += self.text[self.pos..]
                        .chars()
                        .next()
                        .map_or(1, char::len_utf8);
                }
                let name = &self.text[start..self.pos];
                if FUNCTIONS.contains(&name) {
                    if !self.eat('(') {
                        return self.err(format!("`{name}` takes an argument in parentheses"));
                    }
                    let a = self.sum(depth + 1)?;
                    if !self.eat(')') {
                        return self.err("expected `)`");
                    }
                    return Ok(match name {
                        "sin" => Expr::Sin(Box::new(a)),
                        "cos" => Expr::Cos(Box::new(a)),
                        _ => Expr::Sqrt(Box::new(a)),
                    });
                }
                if let Some(i) = self.variables.iter().position(|v| v == name) {
                    return Ok(Expr::Var(i));
                }
                if let Some(i) = self.parameters.iter().position(|v| v == name) {
                    return Ok(Expr::Param(i));
                }
                self.pos = start;
                self.err(format!(
                    "unknown name `{name}` (variables: {}; parameters: {}; functions: sin, cos, sqrt)",
                    self.variables.join(", "),
                    self.parameters.join(", ")
                ))
            }
            Some(c) => self.err(format!("unexpected `{c}`")),
            None => self.err("unexpected end of formula"),
        }
    }
    fn number(&mut self) -> Result<Expr, ParseError> {
        let start = self.pos;
        let bytes = self.text.as_bytes();
        while self.pos < bytes.len()
            && (bytes[self.pos].is_ascii_digit() || bytes[self.pos] == b'.')
        {
            self.pos += 1;
        }
        if self.pos < bytes.len() && (bytes[self.pos] == b'e' || bytes[self.pos] == b'E') {
            self.pos += 1;
            if self.pos < bytes.len() && (bytes[self.pos] == b'+' || bytes[self.pos] == b'-') {
                self.pos += 1;
            }
            while self.pos < bytes.len() && bytes[self.pos].is_ascii_digit() {
                self.pos += 1;
            }
        }
        let text = &self.text[start..self.pos];
        let Ok(x) = Interval::from_decimal(text) else {
            self.pos = start;
            return self.err(format!("`{text}` is not a decimal number"));
        };
        if x.inf() == x.sup() && x.inf().is_finite() {
            return Ok(Expr::Exact(x.inf()));
        }
        if !x.inf().is_finite() || !x.sup().is_finite() {
            self.pos = start;
            return self.err(format!("`{text}` overflows the doubles"));
        }
        let slot = self.parameters.len() + self.decimals.len();
        self.decimals.push(text.to_string());
        Ok(Expr::Param(slot))
    }
}

/// Parse one formula over the given variables and parameters; decimal constants that are not
/// doubles are appended to `decimals` and become parameter slots after the named ones.
///
/// # Errors
/// The first syntax error or unknown name, with its position.
pub fn parse(
    text: &str,
    variables: &[String],
    parameters: &[String],
    decimals: &mut Vec<String>,
) -> Result<Expr, ParseError> {
    let mut p = Parser {
        text,
        pos: 0,
        variables,
        parameters,
        decimals,
    };
    let e = p.sum(0)?;
    if p.peek().is_some() {
        return p.err("unexpected text after the formula");
    }
    Ok(e)
}

/// An ODE model from formulas.
#[derive(Clone, Debug)]
pub struct FormulaModel {
    pub variables: Vec<String>,
    /// Named parameters, in order.
    pub parameters: Vec<String>,
    /// Decimal constants of the formulas, enclosed like parameters (slots after the named ones).
    pub decimals: Vec<String>,
    pub field: Vec<Expr>,
    pub section: Expr,
    /// `true` if the section is crossed with `g` decreasing (then `−g` is used).
    pub decreasing: bool,
    /// The conditions, with their quantities.
    pub conditions: Vec<(Condition, Expr)>,
}

/// The formulas as written, which a certificate stores.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Formulas {
    pub variables: Vec<String>,
    pub field: Vec<String>,
    pub section: String,
    pub direction: String,
    /// The file's `[conditions]`, in the file's order (absent: none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub conditions: Vec<FormulaCondition>,
}

/// A condition as written: a formula that must be positive at the start or along the orbit
/// ([`crate::models::model::Condition`]).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FormulaCondition {
    pub name: String,
    /// `start` or `along`.
    pub at: String,
    pub function: String,
    /// Whether the orbit is admissible only when it holds.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub required: bool,
}

impl FormulaModel {
    /// Parse `formulas` with the named parameters.
    ///
    /// # Errors
    /// A message naming the formula and the position.
    pub fn parse(formulas: &Formulas, parameters: &[String]) -> Result<FormulaModel, String> {
        let vars = &formulas.variables;
        if vars.is_empty() {
            return Err("`variables` must name at least one variable".into());
        }
        if let Some(f) = parameters.iter().find(|p| FUNCTIONS.contains(&p.as_str())) {
            return Err(format!(
                "parameter `{f}`: the name of a function ({})",
                FUNCTIONS.join(", ")
            ));
        }
        for (i, v) in vars.iter().enumerate() {
            let ok = v
                .chars()
                .next()
                .is_some_and(|c| c.is_alphabetic() || c == '_')
                && v.chars().all(|c| c.is_alphanumeric() || c == '_')
                && !FUNCTIONS.contains(&v.as_str());
            if !ok || vars[..i].contains(v) || parameters.contains(v) {
                return Err(format!(
                    "variable `{v}`: a new name of letters, digits and _"
                ));
            }
        }
        if formulas.field.len() != vars.len() {
            return Err(format!(
                "`field` has {} formulas for {} variables",
                formulas.field.len(),
                vars.len()
            ));
        }
        let decreasing = match formulas.direction.as_str() {
            "increasing" => false,
            "decreasing" => true,
            d => {
                return Err(format!(
                    "`section.direction` is \"increasing\" or \"decreasing\", not \"{d}\""
                ))
            }
        };
        let mut decimals = Vec::new();
        let mut field = Vec::new();
        for (k, f) in formulas.field.iter().enumerate() {
            field.push(parse(f, vars, parameters, &mut decimals).map_err(|e| {
                format!(
                    "field[{k}] (for {}), at character {}: {}",
                    vars[k],
                    e.position + 1,
                    e.message
                )
            })?);
        }
        let section = parse(&formulas.section, vars, parameters, &mut decimals).map_err(|e| {
            format!(
                "section.function, at character {}: {}",
                e.position + 1,
                e.message
            )
        })?;
        let mut conditions: Vec<(Condition, Expr)> = Vec::new();
        for c in &formulas.conditions {
            let name_ok = c
                .name
                .chars()
                .next()
                .is_some_and(|ch| ch.is_ascii_lowercase())
                && c.name
                    .chars()
                    .all(|ch| ch.is_ascii_lowercase() || ch.is_ascii_digit() || ch == '_');
            if !name_ok || conditions.iter().any(|(k, _)| k.name == c.name) {
                return Err(format!(
                    "condition `{}`: a new name of lowercase letters, digits and _",
                    c.name
                ));
            }
            let at = match c.at.as_str() {
                "start" => Where::Start,
                "along" => Where::Along,
                other => {
                    return Err(format!(
                        "condition `{}`: `start` or `along`, not `{other}`",
                        c.name
                    ))
                }
            };
            let e = parse(&c.function, vars, parameters, &mut decimals).map_err(|e| {
                format!(
                    "conditions.{}, at character {}: {}",
                    c.name,
                    e.position + 1,
                    e.message
                )
            })?;
            let condition = Condition {
                name: c.name.clone(),
                at,
                required: c.required,
                meaning: format!("`{}`", c.function),
            };
            conditions.push((condition, e));
        }
        Ok(FormulaModel {
            variables: vars.clone(),
            parameters: parameters.to_vec(),
            decimals,
            field,
            section,
            decreasing,
            conditions,
        })
    }
}

impl Model for FormulaModel {
    fn variables(&self) -> Vec<String> {
        self.variables.clone()
    }
    fn unknowns(&self) -> Vec<String> {
        self.variables.clone()
    }
    fn parameters(&self) -> Vec<String> {
        let mut p = self.parameters.clone();
        p.extend((0..self.decimals.len()).map(|i| format!("#{i}")));
        p
    }
    fn field<S: Scalar>(&self, p: &[S], x: &[S]) -> Vec<S> {
        self.field.iter().map(|e| e.eval(p, x)).collect()
    }
    fn section<S: Scalar>(&self, p: &[S], x: &[S]) -> S {
        let g = self.section.eval(p, x);
        if self.decreasing {
            -g
        } else {
            g
        }
    }
    /// A zero counts only if the section is crossed in the stated direction: `±∇g · f > 0`.
    fn counting_rule<S: Scalar>(&self, p: &[S], x: &[S]) -> Vec<S> {
        let f = self.field(p, x);
        let rate = (0..self.variables.len()).fold(S::zero(), |acc, i| {
            acc + self.section.derivative(i).eval(p, x) * f[i].clone()
        });
        vec![if self.decreasing { -rate } else { rate }]
    }
    fn chart<S: Scalar>(&self, _p: &[S], u: &[S]) -> Vec<S> {
        u.to_vec()
    }
    fn unchart<S: Scalar>(&self, _p: &[S], x: &[S]) -> Vec<S> {
        x.to_vec()
    }
    fn conditions(&self) -> Vec<Condition> {
        self.conditions.iter().map(|(c, _)| c.clone()).collect()
    }
    fn condition_values<S: Scalar>(&self, p: &[S], x: &[S]) -> Vec<S> {
        self.conditions.iter().map(|(_, e)| e.eval(p, x)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn parses_and_evaluates_with_precedence() {
        let mut d = Vec::new();
        let vars = names(&["x", "y"]);
        let e = parse("mu*(1 - x^2)*y - x", &vars, &names(&["mu"]), &mut d).unwrap();
        let v: f64 = e.eval(&[2.0], &[0.5, 3.0]);
        assert_eq!(v, 2.0 * (1.0 - 0.25) * 3.0 - 0.5);
        let e = parse("-x^2 + 2^-1 + sin(0*y) + cos(0)", &vars, &[], &mut d).unwrap();
        assert_eq!(e.eval::<f64>(&[], &[3.0, 0.0]), -9.0 + 0.5 + 0.0 + 1.0);
        assert!(d.is_empty(), "exact constants are not slots");
        let e = parse("0.1*x", &vars, &[], &mut d).unwrap();
        assert_eq!(d, vec!["0.1".to_string()]);
        assert_eq!(
            e,
            Expr::Mul(Box::new(Expr::Param(0)), Box::new(Expr::Var(0)))
        );
    }

    #[test]
    fn derivatives_match_differences() {
        let vars = names(&["x", "y"]);
        let e = parse(
            "sin(x*y)/(1 + x^2) - cos(y)^-2 + sqrt(x^2 + y^4 + 1)*y",
            &vars,
            &[],
            &mut Vec::new(),
        )
        .unwrap();
        let (x, y, h) = (0.7, -0.4, 1e-6);
        for v in 0..2 {
            let d: f64 = e.derivative(v).eval(&[], &[x, y]);
            let (mut a, mut b) = ([x, y], [x, y]);
            a[v] += h;
            b[v] -= h;
            let fd = (e.eval::<f64>(&[], &a) - e.eval::<f64>(&[], &b)) / (2.0 * h);
            assert!((d - fd).abs() < 1e-8, "∂/∂{v}: {d} vs {fd}");
        }
    }

    #[test]
    fn refuses_bad_formulas_with_a_position() {
        let vars = names(&["x"]);
        for (text, at) in [
            ("x +", 3),
            ("z", 0),
            ("x^1.5", 2),
            ("sin x", 4),
            ("(x", 2),
            ("x x", 2),
            ("1e999", 0),
        ] {
            let e = parse(text, &vars, &[], &mut Vec::new()).unwrap_err();
            assert_eq!(e.position, at, "{text}: {e:?}");
        }
    }
}
