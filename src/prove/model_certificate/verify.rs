//! `verify` on a model certificate: every input re-run, every claim recomputed and compared, the
//! statement regenerated from the verified claims.

use super::*;
use crate::arith::interval::Interval as I;
use crate::flow::poincare::{MapSettings, Stepping};
use crate::flow::step::Wrapping;
use crate::models::model_file::{jacobian_orders, ORDERS};
use crate::prove::document::{check_fields, Check};
use crate::prove::fixed_point::{self, Multipliers};
use crate::prove::full_step::{self};
use crate::prove::model_conditions::{self};
use serde_json::Value;
use std::collections::BTreeMap;

/// The result of re-proving a model certificate.
pub struct ModelVerification {
    pub checks: Vec<Check>,
    /// Whether the document claims a theorem at all.
    pub claims_a_theorem: bool,
}

impl ModelVerification {
    /// Whether every check holds.
    pub fn all_hold(&self) -> bool {
        self.claims_a_theorem && self.checks.iter().all(|c| c.holds)
    }
}

use crate::prove::document::contains;

/// Whether `doc` is a model certificate (by its `format`).
pub fn is_model_certificate(doc: &Value) -> bool {
    doc.get("format").and_then(Value::as_str) == Some(FORMAT)
}

/// Re-prove a model certificate.
///
/// # Errors
/// Malformed: unknown fields, wrong format or version, unknown kind, parameter text that is not
/// a decimal, an order outside the accepted range, wrong dimensions.
pub fn verify(doc: &Value) -> Result<ModelVerification, String> {
    check_fields(doc, FIELDS)?;
    let cert: ModelCertificate =
        serde_json::from_value(doc.clone()).map_err(|e| format!("malformed: {e}"))?;
    if cert.format != FORMAT || cert.format_version != FORMAT_VERSION {
        return Err(format!(
            "unsupported format (this tool reads {FORMAT} version {FORMAT_VERSION})"
        ));
    }
    let (tapes, formula_model, params) =
        recorded_model(&cert.kind, cert.formulas.as_ref(), &cert.parameters)?;
    if !(cert.min_time.is_finite() && cert.min_time >= 0.0) {
        return Err("`min_time` must be a non-negative number".into());
    }
    if !ORDERS.contains(&cert.order) {
        return Err(format!(
            "`order` must be in {}..={}",
            ORDERS.start(),
            ORDERS.end()
        ));
    }
    let jacobian_order = cert.jacobian_order.unwrap_or(cert.order);
    if !jacobian_orders(cert.order).contains(&jacobian_order) {
        return Err(format!(
            "`jacobian_order` must be in {}..={} (at most `order`)",
            jacobian_orders(cert.order).start(),
            cert.order
        ));
    }
    let m = tapes.n_unknowns();
    let c = &cert.claims;
    if c.x.len() != m || c.krawczyk_image.len() != m || cert.m.len() != m {
        return Err(format!("the box, its image and m must have {m} entries"));
    }
    if c.derivative.len() != m || c.derivative.iter().any(|r| r.len() != m) {
        return Err(format!("`claims.derivative` must be {m} × {m}"));
    }
    let x: Vec<I> =
        c.x.iter()
            .map(|s| iv(s).ok_or_else(|| "a box entry is not an interval".to_string()))
            .collect::<Result<_, _>>()?;
    let d: Vec<I> = match &cert.derivative_box {
        None => x.clone(),
        Some(stored) if stored.len() == m => stored
            .iter()
            .map(|s| iv(s).ok_or_else(|| "a derivative box entry is not an interval".to_string()))
            .collect::<Result<_, _>>()?,
        Some(_) => return Err(format!("`derivative_box` must have {m} entries")),
    };
    if !c.unique {
        return Ok(ModelVerification {
            checks: vec![Check::new(
                "unique",
                false,
                "the document claims no theorem",
            )],
            claims_a_theorem: false,
        });
    }
    if !(1..=2).contains(&cert.period) {
        return Err("`period` must be 1 or 2".into());
    }
    if (cert.period == 2) != (c.first_image.is_some() && c.excludes_period_one.is_some()) {
        return Err(
            "`first_image` and `excludes_period_one` go with period 2, and only with it".into(),
        );
    }
    let texts: Vec<String> = tapes
        .parameters
        .iter()
        .filter(|p| !p.starts_with('#'))
        .map(|p| cert.parameters[p].clone())
        .collect();
    let wrapping = Wrapping::parse(&cert.wrapping).ok_or_else(|| {
        format!(
            "unknown wrapping `{}` (qr or parallelepiped)",
            cert.wrapping
        )
    })?;
    let stepping = Stepping::recorded(cert.integrator)?;
    let settings = MapSettings {
        order: cert.order,
        min_time: cert.min_time,
        wrapping,
        c1_jacobian_order: Some(jacobian_order),
        stepping,
        ..MapSettings::default()
    };
    let map = map_for(&tapes, params, &texts, settings, cert.period);
    let decimals = formula_model.map(|m| m.decimals).unwrap_or_default();
    let precise = precise_for(cert.precision, &texts, &decimals)?;
    let mut checks = Vec::new();
    let proof = match fixed_point::krawczyk_over(&map, &cert.m, &x, &d, precise.as_ref()) {
        Ok(p) => p,
        Err(e) => {
            checks.push(Check::new("unique", false, format!("re-proof failed: {e}")));
            return Ok(ModelVerification {
                checks,
                claims_a_theorem: true,
            });
        }
    };
    let lower = if cert.period == 2 {
        match lower_period(&map, &x) {
            Ok(l) => Some(l),
            Err(e) => {
                checks.push(Check::new(
                    "first_image",
                    false,
                    format!("re-run failed: {e}"),
                ));
                None
            }
        }
    } else {
        None
    };
    if c.full_step.is_some() && !(full_step::applies_to(&cert.kind) && cert.period == 1) {
        return Err(format!(
            "`claims.full_step` goes with kind {} and period 1 only",
            full_step::KIND
        ));
    }
    let full_step = c
        .full_step
        .as_ref()
        .and_then(|_| full_step::claim(map.params(), cert.order, &proof));
    let re = match claims_of(&map, &proof, lower.as_ref(), full_step) {
        Ok(re) => re,
        Err(e) => {
            checks.push(Check::new(
                "conditions",
                false,
                format!("re-run failed: {e}"),
            ));
            return Ok(ModelVerification {
                checks,
                claims_a_theorem: true,
            });
        }
    };
    if let (Some(stored), Some((image, disjoint))) = (&c.first_image, &lower) {
        checks.push(Check::new(
            "first_image",
            stored.len() == image.len() && stored.iter().zip(image).all(|(s, &f)| contains(s, f)),
            "stored ⊇ recomputed one-step image of the box",
        ));
        checks.push(Check::new(
            "excludes_period_one",
            c.excludes_period_one == Some(*disjoint) && *disjoint,
            format!("recomputed: box and image disjoint: {disjoint}"),
        ));
    }
    checks.push(Check::new(
        "unique",
        proof.unique,
        if proof.unique {
            "K(X) ⊆ int X recomputed on the stored box".to_string()
        } else {
            "K(X) is not inside the stored box".to_string()
        },
    ));
    let all_contain = |stored: &[Stored], fresh: &[I]| {
        stored.len() == fresh.len() && stored.iter().zip(fresh).all(|(s, &f)| contains(s, f))
    };
    checks.push(Check::new(
        "krawczyk_image",
        all_contain(&c.krawczyk_image, &proof.k),
        "stored ⊇ recomputed K(X)",
    ));
    checks.push(Check::new(
        "return_time",
        contains(&c.return_time, proof.time),
        format!("recomputed {}", proof.time),
    ));
    checks.push(Check::new(
        "transversality",
        contains(&c.transversality, proof.over_box.transversality) && c.transversality[0] > 0.0,
        format!("recomputed {}", proof.over_box.transversality),
    ));
    let dp_ok = c
        .derivative
        .iter()
        .zip(&proof.dp)
        .all(|(s, f)| all_contain(s, f));
    checks.push(Check::new(
        "derivative",
        dp_ok,
        "stored ⊇ recomputed DP, entry by entry",
    ));
    checks.push(Check::new(
        "trace",
        contains(&c.trace, proof.stability.trace),
        format!("recomputed {}", proof.stability.trace),
    ));
    checks.push(Check::new(
        "determinant",
        contains(&c.determinant, proof.stability.determinant),
        format!("recomputed {}", proof.stability.determinant),
    ));
    let mult_ok = match (&proof.stability.multipliers, &c.multipliers) {
        (Multipliers::Real(v), Value::Object(o)) if o.len() == 1 => o
            .get("real")
            .and_then(|r| serde_json::from_value::<Vec<Stored>>(r.clone()).ok())
            .is_some_and(|s| all_contain(&s, v)),
        (Multipliers::ComplexPair { re, im }, Value::Object(o)) if o.len() == 1 => o
            .get("complex")
            .and_then(|r| serde_json::from_value::<BTreeMap<String, Stored>>(r.clone()).ok())
            .is_some_and(|s| {
                s.len() == 2
                    && s.get("re").is_some_and(|x| contains(x, *re))
                    && s.get("im").is_some_and(|x| contains(x, *im))
            }),
        (Multipliers::Unresolved, Value::String(s)) => s == "unresolved",
        _ => false,
    };
    checks.push(Check::new(
        "multipliers",
        mult_ok,
        format!(
            "recomputed {}",
            multipliers_json(&proof.stability.multipliers)
        ),
    ));
    checks.push(Check::new(
        "stability",
        c.stability == re.stability,
        format!("recomputed: {}", re.stability),
    ));
    checks.extend(model_conditions::checks(&c.conditions, &re.conditions));
    match (&c.full_step, &re.full_step) {
        (Some(stored), Some(fresh)) => checks.extend(full_step::checks(stored, fresh)),
        (Some(_), None) => checks.push(Check::new(
            "full_step",
            false,
            "the box has no unique zero to build on",
        )),
        _ => {}
    }
    let expected_statement = statement(
        &cert.kind,
        &tapes,
        &cert.parameters,
        cert.min_time,
        cert.formulas.as_ref(),
        c,
    );
    checks.push(Check::new(
        "statement",
        cert.statement == expected_statement,
        "must be the statement generated from the claims",
    ));
    Ok(ModelVerification {
        checks,
        claims_a_theorem: true,
    })
}
