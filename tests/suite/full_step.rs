//! The full step's stability of the Gomes–Ruina model (`claims.full_step`): the walker's
//! touchdown argument run over the generic pipeline's proof, checked against the walker engine's
//! `stability` (two routes to the same quantities), and forged claims, which `verify` refuses.

use crate::common::{code, json, project, run, stderr, verify_restated};
use serde_json::Value;
use walker_prove::arith::interval::Interval as I;

const MODEL_FILE: &str = "proofs/gomes-ruina-2005/params-model.toml";
const MODEL_CERT: &str = "proofs/gomes-ruina-2005/certificate-model.json";
const PAPER: &str = "proofs/gomes-ruina-2005/params.toml";
const DIRECTIONS: [&str; 4] = ["torso_rate", "half_phi", "leg_rates", "stance_rate"];

fn interval(v: &Value) -> I {
    I::new(v[0].as_f64().unwrap(), v[1].as_f64().unwrap()).unwrap()
}

fn meet(a: I, b: I, what: &str) {
    assert!(a.intersect(b).is_some(), "{what}: {a} misses {b}");
}

#[test]
fn the_walker_model_proves_the_full_step_unstable_as_the_engine_does() {
    let model = run(&["certify", &project(MODEL_FILE), "--json"]);
    assert_eq!(code(&model), 0, "{}", stderr(&model));
    let model = json(&model);
    let f = &model["full_step"];
    assert_eq!(model["stability"], "unstable", "{model}");
    assert_eq!(f["verdict"], "unstable", "{f}");
    assert_eq!(f["tangential"], true, "{f}");
    // 2t* from the certified half period; the touchdown's vertical acceleration is the lift-off
    // acceleration (the model is odd in q at rest), the model's own condition at the start.
    let half = interval(&model["half_period"]);
    assert!((half * I::point(2.0)).subset(interval(&f["touchdown_time"])));
    let lift = model["conditions"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "lift_off_acceleration")
        .unwrap();
    meet(
        interval(&f["touchdown_acceleration"]),
        interval(&lift["bound"]),
        "touchdown against lift-off acceleration",
    );
    // The engine's route: its own box, its own half-step enclosure; the same quantities.
    let engine = run(&["stability", &project(PAPER), "--json"]);
    assert_eq!(code(&engine), 0, "{}", stderr(&engine));
    let engine = json(&engine);
    let e = &engine["certified"];
    assert_eq!(e["instability"], true, "{e}");
    for (i, d) in DIRECTIONS.iter().enumerate() {
        let law = e["sqrt_law"]
            .as_array()
            .unwrap()
            .iter()
            .find(|l| l["direction"] == *d)
            .unwrap_or_else(|| panic!("the engine has no law along {d}"));
        let c0 = interval(&f["c0"][d]);
        meet(c0, interval(&law["c0"]), &format!("c0 along {d} ({i})"));
        meet(
            interval(&f["k"][d]),
            interval(&law["k"]),
            &format!("k along {d}"),
        );
        assert!(c0.sup() < 0.0 || c0.inf() > 0.0, "c0 along {d}: {c0}");
    }
    let jump = &e["jump"];
    meet(
        interval(&f["landing_delay"]),
        interval(&jump["landing_delay"]),
        "landing delay",
    );
    meet(
        interval(&f["impact_speed"]),
        interval(&jump["impact_speed"]),
        "impact speed",
    );
    let (d_model, d_engine) = (
        f["distance_lower"].as_f64().unwrap(),
        jump["deviation_lower_bound"].as_f64().unwrap(),
    );
    assert!(d_model > 0.0 && (d_model - d_engine).abs() < 1e-3 * d_engine);
}

/// Each forgery edits one claim and regenerates the statement as a forger would; `verify` must
/// fail that claim's check (exit 1). Unknown keys and a claim on the wrong model are malformed
/// (exit 2). A document without the claim (as written before it existed) claims less and
/// verifies.
#[test]
fn forged_full_step_claims_are_refused() {
    let doc: Value =
        serde_json::from_str(&std::fs::read_to_string(project(MODEL_CERT)).unwrap()).unwrap();
    assert_eq!(doc["claims"]["full_step"]["verdict"], "unstable");
    let (c, out) = verify_restated(doc.clone(), "full-step-genuine");
    assert_eq!(c, 0, "{out}");
    type Forge = fn(&mut Value);
    let forgeries: [(&str, Forge, &str); 7] = [
        (
            "c0",
            |d| {
                let v = &mut d["claims"]["full_step"]["c0"]["torso_rate"];
                let m = 0.5 * (v[0].as_f64().unwrap() + v[1].as_f64().unwrap());
                *v = serde_json::json!([m, m]);
            },
            "full_step.c0",
        ),
        (
            "k",
            |d| {
                let v = &mut d["claims"]["full_step"]["k"]["half_phi"];
                v[0] = (v[1].as_f64().unwrap() - 1e-6).into();
            },
            "full_step.k",
        ),
        (
            "distance",
            |d| d["claims"]["full_step"]["distance_lower"] = 0.2.into(),
            "full_step.distance_lower",
        ),
        (
            "touchdown time",
            |d| {
                let v = &mut d["claims"]["full_step"]["touchdown_time"];
                v[1] = v[0].clone();
            },
            "full_step.touchdown_time",
        ),
        (
            "landing",
            |d| d["claims"]["full_step"]["landing_delay"] = serde_json::json!([0.0215, 0.02152]),
            "full_step.landing_delay",
        ),
        (
            "tangential",
            |d| d["claims"]["full_step"]["tangential"] = false.into(),
            "full_step.tangential",
        ),
        (
            "verdict",
            |d| {
                d["claims"]["full_step"]["verdict"] = "undecided".into();
                d["claims"]["stability"] = "undecided".into();
            },
            "full_step.verdict",
        ),
    ];
    for (name, forge, check) in forgeries {
        let mut d = doc.clone();
        forge(&mut d);
        let (c, out) = verify_restated(d, &format!("full-step-{}", name.replace(' ', "-")));
        assert_eq!(c, 1, "{name}: {out}");
        assert!(
            out.contains(&format!("[FAILS] {check} ")),
            "{name}: {check} does not fail: {out}"
        );
    }
    // The stability claim follows the full step's verdict.
    let mut d = doc.clone();
    d["claims"]["stability"] = "undecided".into();
    let (c, out) = verify_restated(d, "full-step-stability");
    assert_eq!(c, 1, "{out}");
    assert!(out.contains("[FAILS] stability "), "{out}");
    // Malformed: an unknown key, an unknown direction, the claim on another model.
    let vdp: Value = serde_json::from_str(
        &std::fs::read_to_string(project("proofs/van-der-pol/certificate.json")).unwrap(),
    )
    .unwrap();
    let malformed: [(&str, Value, &str); 3] = [
        (
            "unknown key",
            with(&doc, |d| d["claims"]["full_step"]["note"] = "x".into()),
            "note",
        ),
        (
            "unknown direction",
            with(&doc, |d| {
                d["claims"]["full_step"]["c0"]["ankle"] = serde_json::json!([-1.0, 1.0])
            }),
            "ankle",
        ),
        (
            "another model",
            with(&vdp, |d| {
                d["claims"]["full_step"] = doc["claims"]["full_step"].clone();
            }),
            "full_step",
        ),
    ];
    for (name, d, says) in malformed {
        let (c, out) = verify_restated(d, &format!("full-step-{}", name.replace(' ', "-")));
        assert_eq!(c, 2, "{name}: {out}");
        assert!(out.contains(says), "{name}: {out}");
    }
    // Without the claim, the document claims what it did before the claim existed.
    let mut before = doc.clone();
    before["claims"]
        .as_object_mut()
        .unwrap()
        .remove("full_step");
    before["claims"]["stability"] = "undecided".into();
    let (c, out) = verify_restated(before, "full-step-absent");
    assert_eq!(c, 0, "{out}");
    assert!(out.contains("its stability is not decided") && !out.contains("Lyapunov"));
}

fn with(doc: &Value, edit: impl FnOnce(&mut Value)) -> Value {
    let mut d = doc.clone();
    edit(&mut d);
    d
}
