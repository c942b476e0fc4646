//! A model's physical conditions (`Model::conditions`, a formula file's `[conditions]`): their
//! enclosures against closed forms, the walker model's against the walker engine's, the exit
//! codes, and forged condition claims, which `verify` must refuse.

use crate::common::{code, json, project, run, scratch, stderr, verify_restated, write};
use serde_json::Value;
use walker_prove::arith::interval::Interval as I;
use walker_prove::prove::model_certificate as mc;

/// The unit circle, an attracting cycle `x = sin t, y = −cos t` from `(0, −1)` with period 2π,
/// with conditions whose extrema over the cycle are known: `min (x + 2) = 1`,
/// `min (1.5 − x² − y²) = 0.5`, `min (x + 0.5) = −0.5` (at `t = 3π/2`), and `−y = 1` at the
/// start.
const CIRCLE: &str = r#"
[model]
kind = "ode"
variables = ["x", "y"]
field = ["x*(1 - x^2 - y^2) - y", "y*(1 - x^2 - y^2) + x"]
[section]
function = "x"
direction = "increasing"
[conditions]
x_above = { along = "x + 2" }
radius = { along = "1.5 - x^2 - y^2", required = true }
x_above_half = { along = "x + 0.5" }
below = { start = "-y", required = true }
[guess]
point = [0, -1.01]
"#;

const WALKER_MODEL: &str = "proofs/gomes-ruina-2005/params-model.toml";
const WALKER_MODEL_CERT: &str = "proofs/gomes-ruina-2005/certificate-model.json";
const PAPER: &str = "proofs/gomes-ruina-2005/params.toml";

fn interval(v: &Value) -> I {
    I::new(v[0].as_f64().unwrap(), v[1].as_f64().unwrap()).unwrap()
}

fn condition<'a>(j: &'a Value, name: &str) -> &'a Value {
    j["conditions"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == name)
        .unwrap_or_else(|| panic!("no condition {name} in {j}"))
}

#[test]
fn formula_conditions_enclose_their_closed_form_extrema() {
    let dir = scratch("conditions-circle");
    let file = write(&dir, "circle.toml", CIRCLE);
    let o = run(&["certify", &file, "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let j = json(&o);
    assert_eq!(j["admissible"], true);
    for (name, extremum, verdict) in [
        ("x_above", 1.0, "holds"),
        ("radius", 0.5, "holds"),
        ("x_above_half", -0.5, "violated"),
        ("below", 1.0, "holds"),
    ] {
        let c = condition(&j, name);
        let b = interval(&c["bound"]);
        assert!(b.contains(extremum), "{name}: {b} misses {extremum}");
        assert!(b.wid() < 1e-2, "{name}: {b} is wide");
        assert_eq!(c["verdict"], verdict, "{name}");
    }
    // The witness: x + 0.5 = sin t + 0.5 < 0 there, and the enclosure holds the closed form.
    let w = &condition(&j, "x_above_half")["witness"];
    let (t, v) = (interval(&w["time"]), interval(&w["value"]));
    assert!(v.sup() < 0.0, "{v}");
    assert!(
        t.inf() > std::f64::consts::PI && t.sup() < std::f64::consts::TAU,
        "{t}"
    );
    let exact = t.mid().sin() + 0.5;
    assert!(
        v.inf() - 1e-9 <= exact && exact <= v.sup() + 1e-9,
        "{v} vs sin({}) + 0.5 = {exact}",
        t.mid()
    );
    // The certificate verifies, its statement names each condition, and without conditions the
    // same file proves the same box.
    let cert = dir.join("circle.json");
    let cert = cert.to_str().unwrap();
    assert_eq!(code(&run(&["certify", &file, "-o", cert])), 0);
    let o = run(&["verify", cert]);
    assert_eq!(code(&o), 0, "{}", String::from_utf8_lossy(&o.stdout));
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(cert).unwrap()).unwrap();
    let statement = doc["statement"].as_str().unwrap();
    for name in ["x_above", "radius", "x_above_half", "below"] {
        assert!(statement.contains(&format!("(`{name}`)")), "{statement}");
    }
    assert!(statement.contains("the orbit is admissible"), "{statement}");
    let plain =
        CIRCLE.split("[conditions]").next().unwrap().to_string() + "[guess]\npoint = [0, -1.01]\n";
    let bare = write(&dir, "bare.toml", &plain);
    let o = run(&["certify", &bare, "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(json(&o)["box"], j["box"]);
    assert!(json(&o)["conditions"].as_array().unwrap().is_empty());
}

#[test]
fn a_required_condition_that_fails_exits_1_and_require_names_conditions() {
    let dir = scratch("conditions-required");
    let strict = CIRCLE.replace(
        r#"x_above_half = { along = "x + 0.5" }"#,
        r#"x_above_half = { along = "x + 0.5", required = true }"#,
    );
    let file = write(&dir, "strict.toml", &strict);
    let o = run(&["certify", &file, "--json"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let j = json(&o);
    assert_eq!(j["certified"], true);
    assert_eq!(j["admissible"], false);
    assert!(stderr(&o).contains("not admissible"), "{}", stderr(&o));
    // The walker model: `--require` takes its conditions' names.
    let walker = project(WALKER_MODEL);
    for (require, expected) in [
        ("lift_off_acceleration", 0),
        ("stance_normal_force", 1),
        ("swing_foot_height", 1),
        ("unilateral", 2),
    ] {
        let o = run(&["certify", &walker, "--require", require]);
        assert_eq!(code(&o), expected, "--require {require}: {}", stderr(&o));
    }
    let o = run(&[
        "certify",
        &project(PAPER),
        "--require",
        "stance_normal_force",
    ]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
}

/// The walker model's conditions, through the generic pipeline, against the walker engine's
/// (two integrators of the same equations): the same verdicts, enclosures that meet, and the
/// generic minima inside the engine's bounds of them.
#[test]
fn the_walker_model_proves_the_papers_conditions_as_the_engine_does() {
    let o = run(&["certify", &project(WALKER_MODEL), "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let generic = json(&o);
    let o = run(&["certify", &project(PAPER), "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let engine = json(&o);
    let lift = condition(&generic, "lift_off_acceleration");
    assert_eq!(lift["verdict"], "holds");
    let (g, e) = (
        interval(&lift["bound"]),
        interval(&engine["lift_off_acceleration"]),
    );
    assert!(g.intersect(e).is_some() && g.inf() > 0.0, "{g} vs {e}");
    for (name, verdict, minimum) in [
        (
            "stance_normal_force",
            "unilateral",
            "stance_normal_force_min",
        ),
        ("swing_foot_height", "clearance", "swing_foot_height_min"),
    ] {
        let c = condition(&generic, name);
        assert_eq!(c["verdict"], engine[verdict], "{name}");
        assert_eq!(c["verdict"], "violated", "{name}");
        let b = interval(&c["bound"]);
        assert!(b.sup() < 0.0, "{name}: {b}");
        if let Some(m) = engine.get(minimum).filter(|m| m.is_array()) {
            let m = interval(m);
            assert!(
                b.intersect(m).is_some(),
                "{name}: {b} misses the engine's {m}"
            );
            assert!(b.inf() >= m.inf(), "{name}: {b} below the engine's {m}");
        }
        let w = &c["witness"];
        assert!(interval(&w["value"]).sup() < 0.0, "{name}: {w}");
        // At times on the half step: the witness starts before its end.
        let half = interval(&generic["half_period"]);
        let t = interval(&w["time"]);
        assert!(t.inf() >= 0.0 && t.inf() <= half.sup(), "{name}: {w}");
    }
}

#[test]
fn forged_condition_claims_are_refused() {
    let text = std::fs::read_to_string(project(WALKER_MODEL_CERT)).unwrap();
    let mut honest: Value = serde_json::from_str(&text).unwrap();
    // The conditions' claims without the full step's (tests/suite/full_step.rs forges those):
    // the document then claims less, and each verify skips that argument's runs.
    honest["claims"]
        .as_object_mut()
        .unwrap()
        .remove("full_step")
        .expect("the shipped certificate claims the full step");
    honest["claims"]["stability"] = "undecided".into();
    let (c, out) = verify_restated(honest.clone(), "honest");
    assert_eq!(c, 0, "{out}");
    type Edit = fn(&mut Value);
    let cases: Vec<(&str, Edit, i32, &str)> = vec![
        (
            "pull proved to hold",
            |v| v["claims"]["conditions"][1]["verdict"] = "holds".into(),
            1,
            "conditions.stance_normal_force.verdict",
        ),
        (
            "pull held, its bound moved to match",
            |v| {
                let c = &mut v["claims"]["conditions"][1];
                c["verdict"] = "holds".into();
                c["bound"] = serde_json::json!([0.1, 30.0]);
                c.as_object_mut().unwrap().remove("witness");
            },
            1,
            "conditions.stance_normal_force.bound",
        ),
        (
            "scuffing undecided",
            |v| {
                let c = &mut v["claims"]["conditions"][2];
                c["verdict"] = "undecided".into();
                c.as_object_mut().unwrap().remove("witness");
            },
            1,
            "conditions.swing_foot_height.verdict",
        ),
        (
            "lift-off bound narrowed",
            |v| {
                let b = &mut v["claims"]["conditions"][0]["bound"];
                let (lo, hi) = (b[0].as_f64().unwrap(), b[1].as_f64().unwrap());
                *b = serde_json::json!([lo + 0.3 * (hi - lo), hi]);
            },
            1,
            "conditions.lift_off_acceleration.bound",
        ),
        (
            "witness moved in time",
            |v| {
                let t = &mut v["claims"]["conditions"][1]["witness"]["time"];
                *t = serde_json::json!([0.5, 0.6]);
            },
            1,
            "conditions.stance_normal_force.witness",
        ),
        (
            "witness made positive",
            |v| {
                v["claims"]["conditions"][2]["witness"]["value"] = serde_json::json!([-1.0, 1.0]);
            },
            1,
            "conditions.swing_foot_height.verdict",
        ),
        (
            "a condition dropped",
            |v| {
                v["claims"]["conditions"].as_array_mut().unwrap().remove(1);
            },
            1,
            "conditions",
        ),
        (
            "two conditions swapped",
            |v| v["claims"]["conditions"].as_array_mut().unwrap().swap(1, 2),
            1,
            "conditions",
        ),
        (
            "all conditions dropped",
            |v| {
                v["claims"].as_object_mut().unwrap().remove("conditions");
            },
            1,
            "conditions",
        ),
        (
            "an unknown field in a condition",
            |v| v["claims"]["conditions"][0]["margin"] = 1.0.into(),
            2,
            "claims.conditions[].margin",
        ),
        (
            "an unknown field in a witness",
            |v| v["claims"]["conditions"][1]["witness"]["step"] = 3.into(),
            2,
            "claims.conditions[].witness.step",
        ),
    ];
    for (what, edit, expected, named) in cases {
        let mut doc = honest.clone();
        edit(&mut doc);
        let (c, out) = verify_restated(doc, what);
        assert_eq!(c, expected, "{what}: {out}");
        if expected == 1 {
            assert!(
                out.contains(&format!("[FAILS] {named} ")),
                "{what}: {named} should fail: {out}"
            );
            assert!(
                out.contains("[ok] statement"),
                "{what}: only the claim should fail: {out}"
            );
        } else {
            assert!(out.contains(named), "{what}: {out}");
        }
    }
}

#[test]
fn formula_conditions_are_inputs_that_verify_re_runs() {
    let dir = scratch("conditions-inputs");
    let file = write(&dir, "circle.toml", CIRCLE);
    let cert = dir.join("circle.json");
    let cert = cert.to_str().unwrap();
    assert_eq!(code(&run(&["certify", &file, "-o", cert])), 0);
    let honest: Value = serde_json::from_str(&std::fs::read_to_string(cert).unwrap()).unwrap();
    type Edit = fn(&mut Value);
    let cases: Vec<(&str, Edit, i32)> = vec![
        // A different quantity: its claims no longer hold.
        (
            "function changed",
            |v| v["formulas"]["conditions"][0]["function"] = "x + 1.9".into(),
            1,
        ),
        // A condition made required changes the statement's verdict on admissibility only.
        (
            "required flipped",
            |v| v["formulas"]["conditions"][2]["required"] = true.into(),
            0,
        ),
        (
            "unknown field",
            |v| v["formulas"]["conditions"][0]["weight"] = 1.into(),
            2,
        ),
        // Inside `formulas` too (before the field table listed its keys, this verified).
        (
            "unknown formulas field",
            |v| v["formulas"]["bogus"] = 1.into(),
            2,
        ),
        (
            "bad place",
            |v| v["formulas"]["conditions"][0]["at"] = "end".into(),
            2,
        ),
        (
            "bad formula",
            |v| v["formulas"]["conditions"][0]["function"] = "x +".into(),
            2,
        ),
    ];
    for (what, edit, expected) in cases {
        let mut doc = honest.clone();
        edit(&mut doc);
        let (c, out) = verify_restated(doc, what);
        assert_eq!(c, expected, "{what}: {out}");
    }
}

#[test]
fn bad_condition_tables_exit_2_naming_the_condition() {
    let dir = scratch("conditions-bad");
    for (line, named) in [
        (r#"c = { along = 3 }"#, "conditions.c"),
        (r#"c = { at = "x" }"#, "conditions.c"),
        (r#"c = { along = "x", start = "y" }"#, "conditions.c"),
        (r#"c = { along = "x", required = "yes" }"#, "conditions.c"),
        (r#"c = "x""#, "conditions.c"),
        (r#"Big = { along = "x" }"#, "condition `Big`"),
        (r#"c = { along = "x +" }"#, "conditions.c, at character 4"),
        (r#"c = { along = "z" }"#, "conditions.c"),
    ] {
        let text = CIRCLE.replace(r#"x_above = { along = "x + 2" }"#, line);
        let file = write(&dir, "bad.toml", &text);
        let o = run(&["certify", &file]);
        assert_eq!(code(&o), 2, "{line}: {}", stderr(&o));
        assert!(stderr(&o).contains(named), "{line}: {}", stderr(&o));
    }
}

/// Over a wide set of initial states the bounds must cover every orbit from it, not only the
/// centre's. From `(0, y0)` the circle's orbit is `x = r(t) sin t` with
/// `r(t)² = 1 / (1 + (1/y0² − 1) e^{−2t})`, increasing for `|y0| < 1`. Over
/// `y0 ∈ [−1.05, −0.93]`, with `q = 2 − x`:
/// - the orbit from `−1.05` has `q = 2 − r(π/2) < 1` at `t = π/2`, so the lower bound is below it;
/// - the orbit from `−0.93` has its least `q` near `t = π/2`, about 1.0033; the upper bound of the
///   least minimum holds for every orbit, so it is at least that (with the set's spread left out
///   it came out 1.0014).
#[test]
fn the_bounds_along_hold_every_orbit_from_a_wide_set() {
    use walker_prove::models::model_file::ModelFile;
    let dir = scratch("conditions-wide");
    let text = CIRCLE
        .split("[conditions]")
        .next()
        .unwrap()
        .to_string()
        + "[conditions]\nleft = { along = \"2 - x\" }\nhalf = { along = \"x + 0.5\" }\n[guess]\npoint = [0, -1.01]\n";
    let path = write(&dir, "circle.toml", &text);
    let file = ModelFile::read(&path).unwrap();
    let tapes = file.tapes();
    let map = mc::map_of(&file, &tapes).unwrap();
    let set = [I::new(-1e-9, 1e-9).unwrap(), I::new(-1.05, -0.93).unwrap()];
    let e = map.enclose(&set, true).unwrap();
    let r = |y0: f64, t: f64| (1.0 / (1.0 + (1.0 / (y0 * y0) - 1.0) * (-2.0 * t).exp())).sqrt();
    let pi = std::f64::consts::PI;
    let deepest = 2.0 - r(-1.05, 0.5 * pi);
    // The orbit's largest x, sampled every 1e-4 (its error below 1e-8 = max |ẍ| dt²/8 with
    // margin), so 2 − (sampled max + 1e-8) is below the orbit's least q.
    let x_max_shallow = (0..=40_000)
        .map(|k| {
            let t = k as f64 * 1e-4;
            r(-0.93, t) * t.sin()
        })
        .fold(f64::NEG_INFINITY, f64::max);
    let shallowest = 2.0 - (x_max_shallow + 1e-8);
    let b = &e.along[0];
    assert!(
        b.lo <= deepest,
        "lo {} above the deepest orbit's {deepest}",
        b.lo
    );
    assert!(b.lo > deepest - 0.05, "lo {} far below {deepest}", b.lo);
    assert!(b.hi >= shallowest, "hi {} below {shallowest}", b.hi);
    // x + 0.5 reaches about −0.5 on every orbit: a failure proved for the whole set.
    let (_, v) = e.along[1].negative.expect("x + 0.5 < 0 on every orbit");
    assert!(v.sup() < 0.0);
}

/// A ring of radius `r` (the attracting cycle `x² + y² = r²`, period 2π, met on `x = 0` at
/// `y = −r`), with a condition along it, `x + 1` (its minimum is `1 − r`), and one at the start,
/// `−y − 1 = r − 1`: both change sign at `r = 1`.
const RING: &str = r#"
[model]
kind = "ode"
variables = ["x", "y"]
parameters = { r = 1 }
field = ["x*(r^2 - x^2 - y^2) - y", "y*(r^2 - x^2 - y^2) + x"]
[section]
function = "x"
direction = "increasing"
[conditions]
left_of = { along = "x + 1", required = true }
deep = { start = "-y - 1" }
[guess]
point = [0, -1.01]
"#;

fn continue_ring(dir: &std::path::Path, from: &str, to: &str, name: &str) -> (i32, String) {
    let file = write(dir, "ring.toml", RING);
    let out = dir.join(name).to_string_lossy().into_owned();
    let o = run(&[
        "continue",
        &file,
        "--param",
        "r",
        "--from",
        from,
        "--to",
        to,
        "--width",
        "1e-4",
        "--max-width",
        "2e-4",
        "--refine-width",
        "2e-5",
        "-o",
        &out,
        "--csv",
        &format!("{out}.csv"),
        "--plot",
        &format!("{out}.svg"),
    ]);
    (code(&o), out)
}

fn read_json(path: &str) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// `continue` on a model with conditions claims them on every segment, for every parameter
/// value in it at once (each bound contains the closed form's values over the segment), locates
/// where each changes sign around `r = 1`, and exits 1 because the required one fails above it;
/// the document verifies.
#[test]
fn model_continuations_claim_conditions_and_locate_where_they_change() {
    let dir = scratch("conditions-continuation");
    let (c, path) = continue_ring(&dir, "0.9998", "1.0002", "ring.json");
    assert_eq!(c, 1, "the required condition fails above r = 1");
    let doc = read_json(&path);
    assert_eq!(doc["admissible"], false);
    let segments = doc["segments"].as_array().unwrap();
    for s in segments {
        let (lo, hi) = (s["lo"].as_f64().unwrap(), s["hi"].as_f64().unwrap());
        let range = I::new(lo, hi).unwrap();
        let one = I::point(1.0);
        let left = interval(&s["conditions"][0]["bound"]);
        let deep = interval(&s["conditions"][1]["bound"]);
        assert!(
            (one - range).subset(left),
            "min x + 1 over [{lo}, {hi}]: {left}"
        );
        assert!(
            (range - one).subset(deep),
            "−y − 1 over [{lo}, {hi}]: {deep}"
        );
        assert!(
            (-range).subset(interval(&s["box"][1])),
            "y* = −r: {}",
            s["box"]
        );
        let v = &s["conditions"][0]["verdict"];
        assert!(
            (v != "holds" || lo < 1.0) && (v != "violated" || hi > 1.0),
            "[{lo}, {hi}]: {v}"
        );
    }
    let b = doc["condition_boundaries"].as_array().unwrap();
    assert_eq!(b.len(), 2, "{b:?}");
    for (k, name, below, above, width) in [
        (0, "left_of", "holds", "violated", 2e-4),
        (1, "deep", "violated", "holds", 5e-5),
    ] {
        let (lo, hi) = (b[k]["lo"].as_f64().unwrap(), b[k]["hi"].as_f64().unwrap());
        assert_eq!(b[k]["name"], name);
        assert_eq!(
            (&b[k]["below"], &b[k]["above"]),
            (&below.into(), &above.into())
        );
        assert!(
            lo <= 1.0 && 1.0 <= hi && hi - lo < width,
            "{name}: [{lo}, {hi}]"
        );
    }
    // The segment table and the figure, with a column triple and a panel per condition.
    let csv = std::fs::read_to_string(format!("{path}.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.ends_with("left_of_lo,left_of_hi,left_of_verdict,deep_lo,deep_hi,deep_verdict"));
    assert_eq!(csv.lines().count(), segments.len() + 1);
    let svg = std::fs::read_to_string(format!("{path}.svg")).unwrap();
    for name in ["left_of", "deep"] {
        assert!(
            svg.contains(&format!("condition `{name}`")),
            "no panel for {name}"
        );
    }
    let statement = doc["statement"].as_str().unwrap();
    assert!(
        statement.contains("`left_of` changes from holds to violated"),
        "{statement}"
    );
    assert!(statement.contains("not proved admissible"), "{statement}");
    let o = run(&["verify", &path]);
    assert_eq!(code(&o), 0, "{}", String::from_utf8_lossy(&o.stdout));
    // Where the required condition holds, the range is admissible: exit 0.
    let (c, path) = continue_ring(&dir, "0.9996", "0.9997", "inside.json");
    assert_eq!(c, 0);
    assert_eq!(read_json(&path)["admissible"], true);
}

/// Forged condition claims of a model continuation, each with the statement regenerated as a
/// forger would, so that only the targeted check can fail; unknown keys inside them exit 2.
#[test]
fn forged_continuation_conditions_are_refused() {
    use walker_prove::prove::model_continuation::{self as mcont, ModelContinuation};
    let dir = scratch("conditions-continuation-forgery");
    let (c, path) = continue_ring(&dir, "0.9996", "0.9997", "short.json");
    assert_eq!(c, 0);
    let doc = read_json(&path);
    let verify = |d: &Value, name: &str| -> (i32, Vec<String>) {
        let mut d = d.clone();
        if let Ok(m) = serde_json::from_value::<ModelContinuation>(d.clone()) {
            d["statement"] = mcont::statement(&m).into();
        }
        let p = write(
            &dir,
            &format!("{name}.json"),
            &serde_json::to_string(&d).unwrap(),
        );
        let o = run(&["verify", &p, "--json"]);
        let failing = serde_json::from_slice::<Value>(&o.stdout)
            .ok()
            .and_then(|j| j["checks"].as_array().cloned())
            .unwrap_or_default()
            .iter()
            .filter(|c| c["holds"] == false)
            .map(|c| c["claim"].as_str().unwrap().to_string())
            .collect();
        (code(&o), failing)
    };
    let (c, failing) = verify(&doc, "genuine");
    assert_eq!((c, failing.len()), (0, 0), "{failing:?}");
    type Forge = fn(&mut Value);
    let forgeries: [(&str, Forge, &str); 6] = [
        (
            "bound narrowed",
            |d| d["segments"][0]["conditions"][0]["bound"][0] = 0.00035.into(),
            "conditions.left_of.bound",
        ),
        (
            "start bound narrowed",
            |d| d["segments"][0]["conditions"][1]["bound"][1] = (-0.00035).into(),
            "conditions.deep.bound",
        ),
        (
            "verdict undecided",
            |d| d["segments"][0]["conditions"][0]["verdict"] = "undecided".into(),
            "conditions.left_of.verdict",
        ),
        (
            "conditions dropped",
            |d| {
                d["segments"][0]
                    .as_object_mut()
                    .unwrap()
                    .remove("conditions");
            },
            "conditions",
        ),
        (
            "a boundary invented",
            |d| {
                d["condition_boundaries"] = serde_json::json!([{"name": "left_of",
                    "below": "holds", "above": "violated", "lo": 0.99965, "hi": 0.99966}])
            },
            "condition_boundaries",
        ),
        (
            "admissibility denied",
            |d| d["admissible"] = false.into(),
            "admissible",
        ),
    ];
    for (what, forge, target) in forgeries {
        let mut d = doc.clone();
        forge(&mut d);
        let (c, failing) = verify(&d, what);
        assert_eq!(c, 1, "{what}: {failing:?}");
        assert!(
            failing.iter().any(|f| f.ends_with(target)),
            "{what}: {failing:?}"
        );
    }
    let mut d = doc.clone();
    d["segments"][0]["conditions"][0]["margin"] = 1.0.into();
    assert_eq!(verify(&d, "unknown key").0, 2);
}
