//! Models through the kernel's model interface: the simplest walker's two gaits certified with
//! their stability (through the real binary), checked against the paper and against an
//! independent RK4 shooting written here; forged model certificates refused; bad model files
//! refused with exit 2; the rimless wheel (a Rust model in `examples/`) against its closed form.

use crate::common::{code, json, project, run, scratch, stderr, write};
use serde_json::Value;
use walker_prove::arith::interval::Interval as I;

#[path = "../../examples/rimless_wheel.rs"]
mod rimless_wheel;

const STABLE: &str = "proofs/simplest-walker/params.toml";
const UNSTABLE: &str = "proofs/simplest-walker/params-unstable.toml";
const STABLE_CERT: &str = "proofs/simplest-walker/certificate.json";

fn interval(v: &Value) -> I {
    I::new(v[0].as_f64().expect("lo"), v[1].as_f64().expect("hi")).expect("an interval")
}

/// The simplest walker's equations, written again here: RK4 with a fixed step, the heelstrike
/// located by bisection on the RK4 step, the reset, and Newton on the step map. Independent of
/// the tool's tapes, series and intervals.
fn rk4_fixed_point(slope: f64, guess: [f64; 2]) -> ([f64; 2], f64) {
    let f = |x: [f64; 4]| {
        let s = (x[0] - slope).sin();
        [
            x[2],
            x[3],
            s,
            s + (x[2] * x[2] - (x[0] - slope).cos()) * x[1].sin(),
        ]
    };
    let rk4 = |x: [f64; 4], h: f64| {
        let add = |a: [f64; 4], b: [f64; 4], k: f64| std::array::from_fn(|i| a[i] + k * b[i]);
        let k1 = f(x);
        let k2 = f(add(x, k1, h / 2.0));
        let k3 = f(add(x, k2, h / 2.0));
        let k4 = f(add(x, k3, h));
        std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
    };
    let step_map = |u: [f64; 2]| -> ([f64; 2], f64) {
        let mut x = [u[0], 2.0 * u[0], u[1], (1.0 - (2.0 * u[0]).cos()) * u[1]];
        let h = 1e-3;
        let mut t = 0.0;
        loop {
            let y = rk4(x, h);
            let g = |z: [f64; 4]| z[1] - 2.0 * z[0];
            if y[0] < 0.0 && g(x) < 0.0 && g(y) >= 0.0 {
                let (mut lo, mut hi) = (0.0, h);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if g(rk4(x, mid)) < 0.0 {
                        lo = mid
                    } else {
                        hi = mid
                    }
                }
                let z = rk4(x, 0.5 * (lo + hi));
                let c = (2.0 * z[0]).cos();
                return ([-z[0], c * z[2]], t + 0.5 * (lo + hi));
            }
            x = y;
            t += h;
        }
    };
    let mut u = guess;
    for _ in 0..20 {
        let (p, _) = step_map(u);
        let r = [p[0] - u[0], p[1] - u[1]];
        let d = 1e-7;
        let mut j = [[0.0; 2]; 2];
        for k in 0..2 {
            let mut v = u;
            v[k] += d;
            let (q, _) = step_map(v);
            j[0][k] = (q[0] - v[0] - r[0]) / d;
            j[1][k] = (q[1] - v[1] - r[1]) / d;
        }
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        u[0] -= (j[1][1] * r[0] - j[0][1] * r[1]) / det;
        u[1] -= (-j[1][0] * r[0] + j[0][0] * r[1]) / det;
    }
    let (_, t) = step_map(u);
    (u, t)
}

#[test]
fn the_simplest_walkers_gaits_are_certified_with_their_stability() {
    let o = run(&["certify", &project(STABLE), "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let j = json(&o);
    assert_eq!(j["certified"], true);
    assert_eq!(j["stability"], "asymptotically stable");
    let (theta, rate) = (interval(&j["box"][0]), interval(&j["box"][1]));
    let time = interval(&j["return_time"]);
    // The paper's four digits: θ ≈ 0.2003, θ̇ ≈ −0.1998, step time ≈ 3.88.
    assert!(theta.subset(I::new(0.20025, 0.20035).unwrap()), "{theta}");
    assert!(rate.subset(I::new(-0.19985, -0.19975).unwrap()), "{rate}");
    assert!(time.subset(I::new(3.875, 3.885).unwrap()), "{time}");
    assert!(theta.rad() < 1e-11 && rate.rad() < 1e-11, "a tight box");
    // The Jury conditions, re-checked from the trace and determinant printed.
    let (tr, det) = (interval(&j["trace"]), interval(&j["determinant"]));
    assert!(det.mag() < 1.0 && tr.mag() < 1.0 + det.inf());
    // A complex pair, whose modulus² is the determinant.
    let re = interval(&j["multipliers"]["complex"]["re"]);
    let im = interval(&j["multipliers"]["complex"]["im"]);
    assert!((re.sqr() + im.sqr()).intersect(det).is_some(), "|λ|² = det");

    let o = run(&["certify", &project(UNSTABLE), "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let j = json(&o);
    assert_eq!(j["stability"], "unstable");
    let big = interval(&j["multipliers"]["real"][0]);
    let small = interval(&j["multipliers"]["real"][1]);
    // The reference values: about 4.0 and 0.46.
    assert!(
        big.subset(I::new(3.9, 4.1).unwrap()) && big.inf() > 1.0,
        "{big}"
    );
    assert!(small.subset(I::new(0.45, 0.47).unwrap()), "{small}");
    assert!(interval(&j["box"][0]).subset(I::new(0.19385, 0.19395).unwrap()));
    assert!(interval(&j["box"][1]).subset(I::new(-0.20395, -0.20385).unwrap()));
}

#[test]
fn past_the_flip_the_period_one_gait_is_unstable_and_a_stable_period_two_gait_is_certified() {
    // The period-one gait at γ = 0.0155: a multiplier below −1 (1 + tr + det < 0).
    let o = run(&[
        "certify",
        &project("proofs/simplest-walker/params-0.0155.toml"),
        "--json",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let j = json(&o);
    assert_eq!(j["stability"], "unstable");
    let (tr, det) = (interval(&j["trace"]), interval(&j["determinant"]));
    assert!(
        (I::point(1.0) + tr + det).sup() < 0.0,
        "a flip multiplier: 1 + tr + det < 0"
    );
    let low = interval(&j["multipliers"]["real"][1]);
    assert!(low.sup() < -1.0, "{low}");
    let period_one = [interval(&j["box"][0]), interval(&j["box"][1])];
    // The period-two gait: stable, and its box holds no period-one orbit.
    let path = project("proofs/simplest-walker/params-period-two.toml");
    let d = scratch("period-two");
    let cert = d.join("cert.json").to_string_lossy().into_owned();
    let o = run(&["certify", &path, "--json", "-o", &cert]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let j = json(&o);
    assert_eq!(j["stability"], "asymptotically stable");
    let bx = [interval(&j["box"][0]), interval(&j["box"][1])];
    assert!(bx
        .iter()
        .zip(&period_one)
        .any(|(a, b)| a.intersect(*b).is_none()));
    // Two steps: the return time is about twice the period-one step time.
    assert!(interval(&j["return_time"]).subset(I::new(7.7, 7.9).unwrap()));
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&cert).unwrap()).unwrap();
    assert_eq!(doc["claims"]["excludes_period_one"], true);
    assert_eq!(doc["period"], 2);
    assert_eq!(code(&run(&["verify", &cert])), 0);
    let mut forged = doc.clone();
    forged["period"] = 1.into();
    assert_eq!(
        verify_code(&forged, "period").0,
        2,
        "period 1 with a first image is malformed"
    );
    let mut forged = doc.clone();
    let img = forged["claims"]["first_image"][0].clone();
    let (lo, hi) = (img[0].as_f64().unwrap(), img[1].as_f64().unwrap());
    forged["claims"]["first_image"][0] = serde_json::json!([lo + 0.4 * (hi - lo), hi]);
    assert_eq!(verify_code(&forged, "first-image").0, 1);
}

#[test]
fn an_independent_rk4_shooting_lands_in_the_certified_boxes() {
    for (file, guess) in [(STABLE, [0.2003, -0.1998]), (UNSTABLE, [0.1939, -0.2039])] {
        let o = run(&["certify", &project(file), "--json"]);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
        let j = json(&o);
        let (u, t) = rk4_fixed_point(0.009, guess);
        for (k, &v) in u.iter().enumerate() {
            let b = interval(&j["box"][k]);
            assert!((v - b.mid()).abs() < 1e-9, "{file}: RK4 {v} vs box {b}");
        }
        assert!((t - interval(&j["return_time"]).mid()).abs() < 1e-9);
    }
}

fn verify_code(doc: &Value, name: &str) -> (i32, String) {
    let d = scratch(&format!("model-forgery-{name}"));
    let p = write(&d, "cert.json", &serde_json::to_string(doc).unwrap());
    let o = run(&["verify", &p]);
    (
        code(&o),
        format!("{}{}", String::from_utf8_lossy(&o.stdout), stderr(&o)),
    )
}

#[test]
fn forged_model_certificates_are_refused() {
    let text = std::fs::read_to_string(project(STABLE_CERT)).expect("shipped certificate");
    let honest: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(
        verify_code(&honest, "honest").0,
        0,
        "the shipped certificate verifies"
    );
    type Edit = fn(&mut Value);
    let shift_box: Edit = |v| {
        for k in 0..2 {
            for e in 0..2 {
                let x = v["claims"]["box"][k][e].as_f64().unwrap();
                v["claims"]["box"][k][e] = (x + 1e-6).into();
            }
        }
    };
    let narrow_image: Edit = |v| {
        let x = &mut v["claims"]["krawczyk_image"][0];
        let (lo, hi) = (x[0].as_f64().unwrap(), x[1].as_f64().unwrap());
        *x = serde_json::json!([lo + 0.4 * (hi - lo), hi - 0.4 * (hi - lo)]);
    };
    let narrow_time: Edit = |v| {
        let x = &mut v["claims"]["return_time"];
        let (lo, hi) = (x[0].as_f64().unwrap(), x[1].as_f64().unwrap());
        *x = serde_json::json!([lo + 0.3 * (hi - lo), hi]);
    };
    let flip: Edit = |v| v["claims"]["stability"] = "unstable".into();
    let statement: Edit = |v| {
        let s = v["statement"]
            .as_str()
            .unwrap()
            .replace("asymptotically stable", "stable");
        v["statement"] = s.into();
    };
    let slope: Edit = |v| v["parameters"]["slope"] = "0.0091".into();
    let multipliers: Edit =
        |v| v["claims"]["multipliers"] = serde_json::json!({"real": [[0.1, 0.2], [0.3, 0.4]]});
    let determinant: Edit = |v| {
        let x = &mut v["claims"]["determinant"];
        let (lo, hi) = (x[0].as_f64().unwrap(), x[1].as_f64().unwrap());
        *x = serde_json::json!([lo + 0.4 * (hi - lo), hi - 0.4 * (hi - lo)]);
    };
    // Steering that does not contain the box, or so wide that the proof fails.
    let derivative_box_off: Edit = |v| {
        for k in 0..2 {
            for e in 0..2 {
                let x = v["derivative_box"][k][e].as_f64().unwrap();
                v["derivative_box"][k][e] = (x + 1e-3).into();
            }
        }
    };
    let derivative_box_wide: Edit = |v| {
        for k in 0..2 {
            let lo = v["derivative_box"][k][0].as_f64().unwrap();
            let hi = v["derivative_box"][k][1].as_f64().unwrap();
            v["derivative_box"][k] = serde_json::json!([lo - 0.1, hi + 0.1]);
        }
    };
    for (name, edit) in [
        ("shift-box", shift_box),
        ("narrow-image", narrow_image),
        ("narrow-time", narrow_time),
        ("flip-stability", flip),
        ("statement", statement),
        ("slope", slope),
        ("multipliers", multipliers),
        ("determinant", determinant),
        ("derivative-box-off", derivative_box_off),
        ("derivative-box-wide", derivative_box_wide),
    ] {
        let mut v = honest.clone();
        edit(&mut v);
        let (c, out) = verify_code(&v, name);
        assert_eq!(c, 1, "{name} must be refused as a failing claim: {out}");
        assert!(out.contains("FAILS"), "{name}: {out}");
    }
    // Steering is never trusted, so without it the claims still verify (over the box itself).
    assert!(
        honest["derivative_box"].is_array(),
        "the certificate steers DP"
    );
    let mut v = honest.clone();
    v.as_object_mut().unwrap().remove("derivative_box");
    let (c, out) = verify_code(&v, "no-derivative-box");
    assert_eq!(c, 0, "without the steering box: {out}");
    // Claims no theorem: exit 1, saying so.
    let mut v = honest.clone();
    v["claims"]["unique"] = false.into();
    let (c, out) = verify_code(&v, "unique-false");
    assert_eq!(c, 1);
    assert!(out.contains("proves nothing"), "{out}");
    // Malformed: exit 2.
    for (name, edit) in [
        (
            "unknown-field",
            (|v: &mut Value| v["claims"]["extra"] = 1.into()) as Edit,
        ),
        ("unknown-kind", |v| v["kind"] = "spring-mass".into()),
        ("order", |v| v["order"] = 99.into()),
        ("wrapping", |v| v["wrapping"] = "lohner".into()),
        ("integrator-unknown", |v| v["integrator"] = 3.into()),
        ("integrator-zero", |v| v["integrator"] = 0.into()),
        ("integrator-text", |v| v["integrator"] = "2".into()),
        ("bad-decimal", |v| v["parameters"]["slope"] = "0.0.9".into()),
        ("extra-parameter", |v| {
            v["parameters"]["gravity"] = "1".into()
        }),
        ("derivative-box-length", |v| {
            v["derivative_box"].as_array_mut().unwrap().pop();
        }),
        ("derivative-box-entry", |v| {
            v["derivative_box"][0] = "wide".into()
        }),
    ] {
        let mut v = honest.clone();
        edit(&mut v);
        let (c, out) = verify_code(&v, name);
        assert_eq!(c, 2, "{name} is malformed: {out}");
    }
}

#[test]
fn bad_model_files_exit_2_naming_the_key() {
    let d = scratch("model-files");
    let good = std::fs::read_to_string(project(STABLE)).unwrap();
    for (name, from, to, says) in [
        (
            "kind",
            "kind = \"simplest-walker\"",
            "kind = \"simplest-walkr\"",
            "unknown model kind",
        ),
        (
            "key",
            "slope = 0.009",
            "slope = 0.009\nslop = 1",
            "model.slop",
        ),
        ("missing", "slope = 0.009", "", "model.slope"),
        ("range", "slope = 0.009", "slope = -0.001", "physical range"),
        (
            "string",
            "slope = 0.009",
            "slope = \"0.009\"",
            "model.slope",
        ),
        ("guess", "stance_rate = -0.1998", "", "guess.stance_rate"),
        ("toml", "[guess]", "[guess", "malformed TOML"),
    ] {
        let f = write(&d, &format!("{name}.toml"), &good.replace(from, to));
        let o = run(&["certify", &f]);
        assert_eq!(code(&o), 2, "{name}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{name}: {}", stderr(&o));
    }
    let f = write(
        &d,
        "order.toml",
        &format!("{good}\n[certify]\norder = 50\n"),
    );
    assert_eq!(code(&run(&["certify", &f])), 2);
    // Extended precision needs a precision in range, and point parameters.
    for (bad, says) in [
        (vec!["certify", STABLE, "--precision", "40"], "53..="),
        (vec!["certify", STABLE, "--precision", "100000"], "53..="),
    ] {
        let o = run(&bad);
        assert_eq!(code(&o), 2, "{bad:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{bad:?}: {}", stderr(&o));
    }
    let ranged = write(
        &d,
        "ranged.toml",
        &good.replace("slope = 0.009", "slope = [0.009, 0.0090001]"),
    );
    assert!(
        good.contains("slope = 0.009"),
        "the shipped file names slope = 0.009"
    );
    let o = run(&["certify", &ranged, "--precision", "128"]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("point parameters"), "{}", stderr(&o));
    let low = write(
        &d,
        "low.toml",
        &format!("{good}\n[certify]\nprecision = 40\n"),
    );
    assert_eq!(code(&run(&["certify", &low])), 2);
}

#[test]
fn level_ground_has_no_gait_and_certify_says_so() {
    let d = scratch("model-level");
    let good = std::fs::read_to_string(project(STABLE)).unwrap();
    let f = write(
        &d,
        "level.toml",
        &good.replace("slope = 0.009", "slope = 0"),
    );
    let o = run(&["certify", &f, "--json"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert_eq!(json(&o)["certified"], false);
    assert!(stderr(&o).contains("NOT certified"), "{}", stderr(&o));
}

#[test]
fn the_rimless_wheel_matches_its_closed_form() {
    let p = rimless_wheel::certify().expect("certified");
    assert!(p.unique);
    let (u, lambda) = rimless_wheel::closed_form(
        I::from_decimal("0.1").unwrap(),
        I::from_decimal("0.3").unwrap(),
    );
    assert!(
        p.x[0].intersect(u).is_some(),
        "box {} vs closed form {u}",
        p.x[0]
    );
    assert!(u.subset(p.x[0].inflate(1e-15, 0.0)) || p.x[0].interior(u.inflate(1e-9, 0.0)));
    assert!(
        p.dp[0][0].intersect(lambda).is_some(),
        "{} vs {lambda}",
        p.dp[0][0]
    );
    assert!(p.x[0].rad() < 1e-12 && p.dp[0][0].rad() < 1e-9);
    assert_eq!(
        p.stability.verdict,
        walker_prove::prove::fixed_point::Stability::AsymptoticallyStable
    );
}

#[test]
fn a_short_continuation_in_the_slope_verifies_and_forgeries_of_it_are_refused() {
    let d = scratch("model-continuation");
    let doc_path = d.join("doc.json").to_string_lossy().into_owned();
    let o = run(&[
        "continue",
        &project(STABLE),
        "--param",
        "slope",
        "--from",
        "0.009",
        "--to",
        "0.0090001",
        "--width",
        "5e-8",
        "--min-width",
        "1e-9",
        "--max-width",
        "1e-7",
        "-o",
        &doc_path,
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&doc_path).unwrap()).unwrap();
    let segments = doc["segments"].as_array().unwrap();
    assert!(segments.len() >= 2, "several segments");
    assert!(segments
        .iter()
        .all(|s| s["stability"] == "asymptotically stable"));
    assert_eq!(doc["junctions_proved"], true);
    assert_eq!(doc["integrator"], 2, "a new document records its stepping");
    assert_eq!(code(&run(&["verify", &doc_path])), 0);
    type Edit = fn(&mut Value);
    let gap: Edit = |v| {
        let lo = v["segments"][1]["lo"].as_f64().unwrap();
        v["segments"][1]["lo"] = f64::from_bits(lo.to_bits() + 1).into();
    };
    let flip: Edit = |v| v["segments"][0]["stability"] = "unstable".into();
    let statement: Edit = |v| v["statement"] = "every slope walks".into();
    let shift: Edit = |v| {
        for k in 0..2 {
            for e in 0..2 {
                let x = v["segments"][0]["box"][k][e].as_f64().unwrap();
                v["segments"][0]["box"][k][e] = (x + 1e-5).into();
            }
        }
    };
    let drop_last: Edit = |v| {
        v["segments"].as_array_mut().unwrap().pop();
    };
    for (name, edit) in [
        ("gap", gap),
        ("flip", flip),
        ("statement", statement),
        ("shift", shift),
        ("drop-last", drop_last),
    ] {
        let mut v = doc.clone();
        edit(&mut v);
        let (c, out) = verify_code(&v, &format!("cont-{name}"));
        assert_eq!(c, 1, "{name} must be refused: {out}");
    }
    let mut v = doc.clone();
    v["segments"][0]["extra"] = 1.into();
    assert_eq!(verify_code(&v, "cont-unknown").0, 2);
    for bad in [0, 3] {
        let mut v = doc.clone();
        v["integrator"] = bad.into();
        let (c, out) = verify_code(&v, &format!("cont-integrator-{bad}"));
        assert_eq!(c, 2, "integrator = {bad}: {out}");
        assert!(
            out.contains("integrator"),
            "the error names the field: {out}"
        );
    }
}

#[test]
fn formula_files_van_der_pol_and_the_brusselator_certify() {
    let o = run(&[
        "certify",
        &project("proofs/van-der-pol/params.toml"),
        "--json",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let j = json(&o);
    assert_eq!(j["stability"], "asymptotically stable");
    // The literature's period, 6.66328685932…: its twelve digits lie in the enclosure's rounding.
    let period = interval(&j["return_time"]);
    assert!(
        period.subset(I::new(6.663286859315, 6.663286859325).unwrap()),
        "{period}"
    );
    assert!(period.wid() < 1e-12);
    // One multiplier is the flow direction's 0, the other the cycle's (about 8.6e-4).
    let ms: Vec<I> = (0..2)
        .map(|k| interval(&j["multipliers"]["real"][k]))
        .collect();
    assert!(ms.iter().any(|m| m.contains(0.0)));
    assert!(ms.iter().any(|m| m.subset(I::new(8.5e-4, 8.7e-4).unwrap())));

    let o = run(&[
        "certify",
        &project("proofs/brusselator/params.toml"),
        "--json",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let j = json(&o);
    let search = json(&run(&[
        "search",
        &project("proofs/brusselator/params.toml"),
        "--json",
    ]));
    let t = search["return_time"].as_f64().unwrap();
    let period = interval(&j["return_time"]);
    assert!(
        (period.mid() - t).abs() < 1e-9,
        "{period} vs the f64 search {t}"
    );
    assert_eq!(j["stability"], "asymptotically stable");
}

/// `ẋ = x(1 − r) − y`, `ẏ = y(1 − r) + x` with `r = √(x² + y²)`: in polar form `ṙ = r(1 − r)`,
/// `θ̇ = 1`, so the cycle is the unit circle, it meets `x = 0` upwards at `(0, −1)`, its period is
/// `2π` and its multiplier `e^(−2π)` (from `ṙ`'s derivative −1 at `r = 1`).
const ROUND_CYCLE: &str = r#"
[model]
kind = "ode"
variables = ["x", "y"]
field = ["x*(1 - sqrt(x^2 + y^2)) - y", "y*(1 - sqrt(x^2 + y^2)) + x"]
[section]
function = "x"
direction = "increasing"
[guess]
point = [0, -1.01]
"#;

#[test]
fn a_formula_with_square_roots_certifies_its_closed_form_cycle() {
    let dir = scratch("sqrt-cycle");
    let file = write(&dir, "round.toml", ROUND_CYCLE);
    let o = run(&["certify", &file, "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let j = json(&o);
    let b: Vec<I> = (0..2).map(|k| interval(&j["box"][k])).collect();
    assert!(b[0].contains(0.0) && b[1].contains(-1.0), "box {b:?}");
    assert!(b[1].wid() < 1e-10, "box {b:?}");
    let period = interval(&j["return_time"]);
    assert!(
        period.contains(std::f64::consts::TAU) && period.wid() < 1e-10,
        "{period}"
    );
    let decay = (-std::f64::consts::TAU).exp();
    let ms: Vec<I> = (0..2)
        .map(|k| interval(&j["multipliers"]["real"][k]))
        .collect();
    assert!(
        ms.iter().any(|m| m.contains(decay) && m.wid() < 1e-9),
        "{ms:?} vs e^(−2π) = {decay}"
    );
    assert_eq!(j["stability"], "asymptotically stable");
    // A guess at the origin, where √ is not analytic: a negative answer (exit 1), not a crash.
    let near_origin = ROUND_CYCLE.replace("[0, -1.01]", "[0, -1e-300]");
    let file = write(&dir, "origin.toml", &near_origin);
    let o = run(&["certify", &file]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
}

/// At 128 bits, `F(m)` and the return time are enclosed in extended precision: the closed-form
/// cycle's box shrinks to a few units in the last place and still holds `(0, −1)`, its period
/// to below 1e-14 and still holds `2π`, each far inside the double-precision run's; the
/// certificate records the precision and verifies, and without it (at 53 bits) it does not.
#[test]
fn extended_precision_tightens_a_model_proof_around_its_closed_form() {
    let dir = scratch("sqrt-cycle-128");
    let file = write(&dir, "round.toml", ROUND_CYCLE);
    let cert = dir.join("certificate.json");
    let o = run(&["certify", &file, "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let double = json(&o);
    let o = run(&[
        "certify",
        &file,
        "--precision",
        "128",
        "--json",
        "-o",
        cert.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let fine = json(&o);
    let b: Vec<I> = (0..2).map(|k| interval(&fine["box"][k])).collect();
    let b53: Vec<I> = (0..2).map(|k| interval(&double["box"][k])).collect();
    assert!(b[0].contains(0.0) && b[1].contains(-1.0), "box {b:?}");
    assert!(b[1].wid() < 8.0 * f64::EPSILON, "box {b:?}");
    // The double run's box is about 19 ulps wide since its steps take the increment form, so
    // the 128-bit box (about 4.5 ulps, limited by the doubles of m) is 4 times narrower, and
    // its period (4.4e-15 against 3.2e-14 with the predicted steps of integrator revision 2)
    // 7 times.
    assert!(b[1].wid() * 3.5 < b53[1].wid(), "{b:?} against {b53:?}");
    let period = interval(&fine["return_time"]);
    let period53 = interval(&double["return_time"]);
    assert!(
        period.contains(std::f64::consts::TAU) && period.wid() < 1e-14,
        "{period}"
    );
    assert!(
        period.wid() * 6.0 < period53.wid(),
        "{period} against {period53}"
    );
    let o = run(&["verify", cert.to_str().unwrap()]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let mut doc: Value = serde_json::from_str(&std::fs::read_to_string(&cert).unwrap()).unwrap();
    assert_eq!(doc["precision"], 128, "the precision is recorded");
    // The same claims at 53 bits: the box is too tight for a double-precision F(m).
    doc.as_object_mut().unwrap().remove("precision");
    let forged = write(&dir, "forged.json", &doc.to_string());
    let o = run(&["verify", &forged]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    // A precision this verifier cannot use: unusable input.
    doc["precision"] = 20.into();
    let forged = write(&dir, "forged-20.json", &doc.to_string());
    assert_eq!(code(&run(&["verify", &forged])), 2);
}

/// Van der Pol's file with `mu` replaced by `value` (a decimal or a range).
fn van_der_pol_with(dir: &std::path::Path, name: &str, value: &str) -> String {
    let text = std::fs::read_to_string(project("proofs/van-der-pol/params.toml")).unwrap();
    let changed = text.replace("{ mu = 1 }", &format!("{{ mu = {value} }}"));
    assert!(text.contains("{ mu = 1 }"), "the shipped file names mu = 1");
    write(dir, name, &changed)
}

#[test]
fn a_parameter_range_is_proved_for_every_value_in_it() {
    let dir = scratch("parameter-range");
    let range = van_der_pol_with(&dir, "range.toml", "[0.9999, 1.0001]");
    let cert = dir.join("range.json").display().to_string();
    let o = run(&["certify", &range, "--json", "-o", &cert]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let j = json(&o);
    let mut doc: Value = serde_json::from_str(&std::fs::read_to_string(&cert).unwrap()).unwrap();
    let statement = doc["statement"].as_str().unwrap().to_string();
    assert!(
        statement.contains("every mu ∈ [0.9999, 1.0001]"),
        "{statement}"
    );
    let b: Vec<I> = (0..2).map(|k| interval(&j["box"][k])).collect();
    let period = interval(&j["return_time"]);
    // The fixed points at both ends and inside, each certified on its own, lie in the range's box.
    for mu in ["0.9999", "1", "1.0001"] {
        let f = van_der_pol_with(&dir, &format!("mu-{mu}.toml"), mu);
        let p = json(&run(&["certify", &f, "--json"]));
        for k in 0..2 {
            let e = interval(&p["box"][k]);
            assert!(e.subset(b[k]), "mu = {mu}: {e} not in {}", b[k]);
        }
        assert!(interval(&p["return_time"]).subset(period), "mu = {mu}");
    }
    assert_eq!(code(&run(&["verify", &cert])), 0);
    // A search runs in doubles and says where in the range.
    let s = json(&run(&["search", &range, "--json"]));
    assert_eq!(s["ranges_at_midpoints"]["mu"], 1.0, "{s}");
    // The range widened in the document (statement regenerated): the stored claims fail.
    doc["parameters"]["mu"] = Value::from("[0.999, 1.001]");
    let st = statement.replace("[0.9999, 1.0001]", "[0.999, 1.001]");
    doc["statement"] = Value::from(st);
    let (c, out) = verify_code(&doc, "widened-range");
    assert_eq!(c, 1, "{out}");
    doc["parameters"]["mu"] = Value::from("[0.9999]");
    assert_eq!(verify_code(&doc, "one-ended-range").0, 2);
    // Malformed ranges in the file are unusable input.
    for bad in ["[1.0001, 0.9999]", "[1]", "[0.99, 1, 1.01]", "[\"a\", 1]"] {
        let f = van_der_pol_with(&dir, "bad.toml", bad);
        let o = run(&["certify", &f]);
        assert_eq!(code(&o), 2, "{bad}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("model.parameters.mu"),
            "{bad}: {}",
            stderr(&o)
        );
    }
}

#[test]
fn formula_files_refuse_bad_formulas_and_forged_formulas() {
    let d = scratch("formulas");
    let good = std::fs::read_to_string(project("proofs/van-der-pol/params.toml")).unwrap();
    for (name, from, to, says) in [
        (
            "name",
            "mu*(1 - x^2)*y - x",
            "mu*(1 - z^2)*y - x",
            "unknown name `z`",
        ),
        (
            "syntax",
            "mu*(1 - x^2)*y - x",
            "mu*(1 - x^2*y - x",
            "expected `)`",
        ),
        (
            "power",
            "mu*(1 - x^2)*y - x",
            "mu*(1 - x^0.5)*y - x",
            "integer exponent",
        ),
        (
            "count",
            "field = [\"y\", ",
            "field = [",
            "formulas for 2 variables",
        ),
        ("direction", "\"increasing\"", "\"upwards\"", "increasing"),
        ("guess", "point = [0, 2.17]", "point = [0]", "guess.point"),
    ] {
        let f = write(&d, &format!("{name}.toml"), &good.replace(from, to));
        let o = run(&["certify", &f]);
        assert_eq!(code(&o), 2, "{name}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{name}: {}", stderr(&o));
    }
    // A centre, not a limit cycle: the harmonic oscillator's orbits are not isolated.
    let f = write(
        &d,
        "centre.toml",
        &good
            .replace("mu*(1 - x^2)*y - x", "-x")
            .replace("2.17", "1"),
    );
    assert_eq!(
        code(&run(&["certify", &f])),
        1,
        "a non-hyperbolic orbit is not certified"
    );
    // A certificate whose formula is edited does not verify.
    let text = std::fs::read_to_string(project("proofs/van-der-pol/certificate.json")).unwrap();
    let mut v: Value = serde_json::from_str(&text).unwrap();
    v["formulas"]["field"][1] = "mu*(1 - x^2)*y - 1.01*x".into();
    assert_eq!(
        verify_code(&v, "formula").0,
        1,
        "another ODE: its claims fail"
    );
    let mut v: Value = serde_json::from_str(&text).unwrap();
    v["min_time"] = 0.0.into();
    assert_eq!(
        verify_code(&v, "min-time").0,
        1,
        "another map: its claims fail"
    );
}

#[test]
fn pictures_of_models_are_drawn() {
    let d = scratch("model-pictures");
    let out = d.to_string_lossy().into_owned();
    let o = run(&[
        "plot",
        "animate",
        &project(STABLE),
        "-o",
        &out,
        "--steps",
        "3",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    for f in ["gait.svg", "orbit.svg", "walk.svg"] {
        let text = std::fs::read_to_string(d.join(f)).expect(f);
        assert!(text.contains("<svg") && text.len() > 2000, "{f}");
    }
    let walk = std::fs::read_to_string(d.join("walk.svg")).unwrap();
    assert_eq!(
        walk.matches("<animate ").count(),
        10,
        "two legs × four ends, the hip × two"
    );
    let o = run(&[
        "plot",
        "gait",
        &project("proofs/van-der-pol/params.toml"),
        "-o",
        &out,
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let orbit = std::fs::read_to_string(d.join("orbit.svg")).unwrap();
    assert!(
        orbit.contains("van-der-pol") && orbit.contains("time"),
        "titled, with a time axis"
    );
}

/// The first-derivative model's C¹ enclosure is a C² enclosure of the map: for the rimless
/// wheel, `P(u) = c √(u² + K)` with `c = cos 2α` and `K = 4 sin γ sin α` (energy), so every
/// first and second derivative in `u` and `γ` (which enters the section and the chart) has a
/// closed form.
#[test]
fn the_first_derivative_model_encloses_the_rimless_wheels_second_derivatives() {
    use walker_prove::flow::poincare::{MapSettings, PoincareMap};
    use walker_prove::models::model::ModelTapes;
    use walker_prove::models::second_order::SecondOrder;
    let tapes = ModelTapes::record(&SecondOrder {
        base: &rimless_wheel::RimlessWheel,
        param: 0,
    });
    let (g, a) = (
        I::from_decimal("0.1").unwrap(),
        I::from_decimal("0.3").unwrap(),
    );
    let u = I::point(0.5);
    let map = PoincareMap::new(&tapes, vec![g, a], MapSettings::default()).continuing(0);
    let e = map
        .enclose(&[u, I::point(1.0), I::point(0.0)], true)
        .expect("enclosed");
    let (jac, col) = (e.jacobian.unwrap(), e.param_jacobian.unwrap());
    let one = I::point(1.0);
    let (two, four) = (I::point(2.0), I::point(4.0));
    let c = (two * a).cos();
    let k = four * g.sin() * a.sin();
    let k_g = four * g.cos() * a.sin();
    let k_gg = -k;
    let s = u.sqr() + k;
    let root = s.sqrt();
    let closed = [
        ("P", e.unknowns[0], c * root),
        ("P_u", e.unknowns[1], c * u / root),
        ("P_γ", e.unknowns[2], c * k_g / (two * root)),
        ("P_uu", jac[1][0], c * k / (s * root)),
        ("P_γu", jac[2][0], -(c * u * k_g) / (two * s * root)),
        ("P_uγ", col[1], -(c * u * k_g) / (two * s * root)),
        (
            "P_γγ",
            col[2],
            c / two * (k_gg / root - k_g.sqr() / (two * s * root)),
        ),
        ("∂P_u/∂(seed)", jac[1][1], c * u / root),
        ("∂P/∂(seed)", jac[0][1] + one, one),
    ];
    for (name, enclosure, exact) in closed {
        assert!(
            enclosure.intersect(exact).is_some() && enclosure.wid() < 1e-9,
            "{name}: {enclosure} against the closed form {exact}"
        );
    }
}

/// The tube's claims contain what a double-precision computation finds inside the segment: the
/// fixed point lies in its slice `m + v(γ − γ̂) + K(Y)`, and the trace, determinant and
/// `1 + tr + det` of its derivative lie in the mean-value enclosures, at several slopes across a
/// segment near the flip, where those enclosures are far narrower than the hull's.
#[test]
fn the_tube_encloses_the_fixed_points_and_their_stability_across_a_segment() {
    use walker_prove::flow::poincare::{MapSettings, PoincareMap};
    use walker_prove::models::model_file::{second_order_tapes_of, tapes_of};
    use walker_prove::prove::fixed_point;
    use walker_prove::prove::tube::TubeMaps;
    let base = tapes_of("simplest-walker").unwrap();
    let second = second_order_tapes_of("simplest-walker", 0).unwrap();
    let settings = MapSettings::default();
    let maps = TubeMaps {
        base: &base,
        second: &second,
        params: vec![I::point(0.015)],
        index: 0,
        settings,
    };
    let (lo, hi) = (0.01508836, 0.01508838);
    let centre = 0.5 * (lo + hi);
    let (m, v) = maps.steer(centre, &[0.2367, -0.2315]).unwrap();
    let y: Vec<I> = (0..2).map(|_| I::new(-1e-12, 1e-12).unwrap()).collect();
    let p = maps.krawczyk((lo, hi), centre, &m, &v, &y).unwrap();
    assert!(p.unique, "K(Y) = {:?} inside Y", p.k);
    let st = &p.stability;
    assert!(
        st.char_at_minus_one.wid() < 1e-4,
        "{}",
        st.char_at_minus_one
    );
    for t in [0.0, 0.3, 0.7, 1.0] {
        let g = lo + t * (hi - lo);
        let map = PoincareMap::new(&base, vec![I::point(g)], settings);
        let u = fixed_point::search(&map, &m).unwrap().point;
        for l in 0..2 {
            let slice = I::point(m[l]) + I::point(v[l]) * (I::point(g) - I::point(centre)) + p.k[l];
            assert!(
                slice.inflate(0.0, 1e-13).contains(u[l]),
                "γ = {g}: {} ∉ {slice}",
                u[l]
            );
        }
        let ui: Vec<I> = u.iter().map(|&x| I::point(x)).collect();
        let dp = map.enclose(&ui, true).unwrap().jacobian.unwrap();
        let tr = dp[0][0] + dp[1][1];
        let det = dp[0][0] * dp[1][1] - dp[0][1] * dp[1][0];
        let pm1 = I::point(1.0) + tr + det;
        for (name, at_point, tube) in [
            ("trace", tr, st.trace),
            ("determinant", det, st.determinant),
            ("1 + tr + det", pm1, st.char_at_minus_one),
        ] {
            assert!(
                tube.inflate(0.0, 1e-9).contains(at_point.mid()),
                "γ = {g}: {name} {at_point} ∉ {tube}"
            );
        }
    }
}

/// The shipped continuation proves the loss of stability in an interval of width at most 1e-6:
/// stable segments below it, flip-unstable ones above (1 + tr + det certainly negative), one
/// branch throughout; its boundaries are the ones its verdicts imply.
#[test]
fn the_shipped_continuation_locates_the_flip_to_within_a_millionth() {
    let path = project("proofs/simplest-walker/certificate-continuation-slope.json");
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let b = &doc["boundaries"].as_array().unwrap()[0];
    assert_eq!(b["below"], "asymptotically stable");
    assert_eq!(b["above"], "unstable");
    let (lo, hi) = (b["lo"].as_f64().unwrap(), b["hi"].as_f64().unwrap());
    assert!(hi - lo <= 1e-6 && lo < hi, "[{lo}, {hi}]");
    assert_eq!(doc["junctions_proved"], true);
    for s in doc["segments"].as_array().unwrap() {
        let (a, z) = (s["lo"].as_f64().unwrap(), s["hi"].as_f64().unwrap());
        let pm1 = interval(&s["char_at_minus_one"]);
        if z <= lo {
            assert_eq!(s["stability"], "asymptotically stable");
        } else if a >= hi {
            assert_eq!(s["stability"], "unstable");
            assert!(pm1.sup() < 0.0, "above the flip 1 + tr + det < 0: {pm1}");
        }
    }
}

/// `simulate` and `enclose` on a model file, through the binary: the validated image of the
/// guess contains where the double-precision orbit from it meets the section; bad options exit 2.
#[test]
fn simulate_and_enclose_run_on_model_files() {
    let vdp = project("proofs/van-der-pol/params.toml");
    let o = run(&["simulate", &vdp]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,x,y"));
    let last: Vec<f64> = lines
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let o = run(&["enclose", &vdp, "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let j = json(&o);
    let y = interval(&j["image"][1]);
    assert!(
        y.inflate(0.0, 1e-9).contains(last[2]) && y.wid() < 1e-9,
        "{y} against the orbit's {}",
        last[2]
    );
    assert!(interval(&j["return_time"])
        .inflate(0.0, 1e-9)
        .contains(last[0]));
    let o = run(&["enclose", &vdp, "--radius", "1e-6", "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(json(&o)["derivative"].as_array().unwrap().len(), 2);
    // At 128 bits, the point enclosure lies inside the double one and is far narrower.
    let o = run(&["enclose", &vdp, "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let double = json(&o);
    let o = run(&["enclose", &vdp, "--precision", "128", "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let fine = json(&o);
    for (key, k) in [
        ("image", Some(0)),
        ("image", Some(1)),
        ("return_time", None),
    ] {
        let (a, b) = match k {
            Some(k) => (interval(&fine[key][k]), interval(&double[key][k])),
            None => (interval(&fine[key]), interval(&double[key])),
        };
        assert!(
            a.subset(b) && a.wid() * 10.0 < b.wid(),
            "{key}: {a} against {b}"
        );
    }
    for bad in [
        vec!["enclose", &vdp, "--precision", "128", "--radius", "1e-6"],
        vec!["enclose", &vdp, "--precision", "20"],
        vec!["enclose", &vdp, "--radius", "-1"],
        vec!["simulate", &vdp, "--start", "0"],
        // The walker's options are refused on a model file, and a model's on the walker's.
        vec!["enclose", &vdp, "--trace"],
        vec!["enclose", &vdp, "--wrapping", "qr"],
        vec!["simulate", &vdp, "--samples", "5"],
        vec![
            "simulate",
            &project("proofs/gomes-ruina-2005/params.toml"),
            "--start",
            "1,2",
        ],
    ] {
        assert_eq!(code(&run(&bad)), 2, "{bad:?}");
    }
}

/// `continue` on a formula file, in two pieces that meet at an exact double, joined by
/// `continue-merge` (the junction at the join proved) and re-verified; pieces with a gap between
/// them are refused.
#[test]
fn formula_files_continue_in_pieces_that_merge_and_verify() {
    let d = scratch("ode-continuation");
    let vdp = project("proofs/van-der-pol/params.toml");
    let join = "1.000005"; // not a double: its enclosure's ends differ
    let exact = "1.0000050000000000327560201185406185686588287353515625"; // the double above it
    let piece = |from: &str, to: &str, name: &str| {
        let path = d.join(name).to_string_lossy().into_owned();
        let o = run(&[
            "continue",
            &vdp,
            "--param",
            "mu",
            "--from",
            from,
            "--to",
            to,
            "--width",
            "2e-6",
            "--min-width",
            "1e-9",
            "--max-width",
            "4e-6",
            "-o",
            &path,
        ]);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
        path
    };
    let a = piece("1", exact, "a.json");
    let b = piece(exact, "1.00001", "b.json");
    let merged = d.join("merged.json").to_string_lossy().into_owned();
    let o = run(&["continue-merge", &a, &b, "-o", &merged]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&merged).unwrap()).unwrap();
    assert_eq!(doc["formulas"]["field"][1], "mu*(1 - x^2)*y - x");
    assert!(doc["min_time"].as_f64().unwrap() > 0.0);
    assert!(doc["segments"]
        .as_array()
        .unwrap()
        .iter()
        .all(|s| s["stability"] == "asymptotically stable"));
    assert_eq!(code(&run(&["verify", &merged])), 0);
    let c = piece(join, "1.00001", "c.json");
    let o = run(&["continue-merge", &a, &c, "-o", &merged]);
    assert_eq!(code(&o), 2, "a gap of one ulp is refused: {}", stderr(&o));
    // The hidden decimal constants of the formulas are not parameters to continue in.
    let o = run(&[
        "continue", &vdp, "--param", "#0", "--from", "1", "--to", "1.1",
    ]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    // Options of the walker engine's continuation are refused, never silently ignored.
    for extra in [
        &["--survey", "3"][..],
        &["--shard", "0/2"],
        &["--threads", "2"],
        &["--max-segments", "7"],
    ] {
        let mut args = vec![
            "continue", &vdp, "--param", "mu", "--from", "1", "--to", "1.00001",
        ];
        args.extend_from_slice(extra);
        let o = run(&args);
        assert_eq!(code(&o), 2, "{extra:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(extra[0]), "{}", stderr(&o));
    }
}

/// The C¹ enclosure over a box of radius 1e-6 around a fixed point: the crossing time's
/// gradient and `DP` must contain the central differences of the double map across the box (each
/// is, by the mean value theorem, a value of the derivative at a point of the box), for the
/// simplest walker (a reset, dimension 4: the step's halves on two threads) and van der Pol.
#[test]
fn the_crossing_times_gradient_and_the_derivative_contain_central_differences() {
    use walker_prove::models::model_file::ModelFile;
    use walker_prove::prove::fixed_point;
    for path in [STABLE, "proofs/van-der-pol/params.toml"] {
        let file = ModelFile::read(&project(path)).unwrap();
        let tapes = file.tapes();
        let map = walker_prove::prove::model_certificate::map_of(&file, &tapes).unwrap();
        let guess = file.guess_f64();
        let m = fixed_point::search(&map, &guess).unwrap().point;
        // Radius 1e-6, except in a coordinate pinned near 0 by the section (van der Pol's x).
        let pinned = |v: f64| v.abs() < 1e-3;
        let radius = |v: f64| if pinned(v) { 1e-15 } else { 1e-6 };
        let d: Vec<I> = m
            .iter()
            .map(|&v| I::new(v - radius(v), v + radius(v)).unwrap())
            .collect();
        let over = map.enclose(&d, true).unwrap();
        let grad = over.time_gradient.as_ref().expect("C¹ gives ∇τ");
        let dp = over.jacobian.as_ref().expect("C¹ gives DP");
        for j in (0..m.len()).filter(|&j| !pinned(m[j])) {
            let delta = 0.5 * radius(m[j]);
            let (mut up, mut down) = (m.clone(), m.clone());
            up[j] += delta;
            down[j] -= delta;
            let (p_up, t_up) = map.float_map(&up).unwrap();
            let (p_down, t_down) = map.float_map(&down).unwrap();
            // The doubles' own error, about 1e-13 in each value, over 2δ = 1e-6.
            let slack = 1e-6;
            let dt = (t_up - t_down) / (2.0 * delta);
            assert!(
                grad[j].inflate(slack, 0.0).contains(dt),
                "∂τ/∂u{j}: {dt} ∉ {}",
                grad[j]
            );
            assert!(
                grad[j].wid() < 0.1 * grad[j].mag().max(1.0),
                "∂τ/∂u{j} = {} is too wide",
                grad[j]
            );
            for i in 0..m.len() {
                let fd = (p_up[i] - p_down[i]) / (2.0 * delta);
                assert!(
                    dp[i][j].inflate(slack, 0.0).contains(fd),
                    "DP[{i}][{j}]: {fd} ∉ {}",
                    dp[i][j]
                );
            }
        }
        // The proof's time over its box: the mean value form in ∇τ, inside the direct one.
        let proof = fixed_point::prove(&map, &m).unwrap();
        assert!(proof.unique);
        assert!(proof.time.subset(proof.over_box.time));
        let (_, t_m) = map.float_map(&m).unwrap();
        assert!(
            proof.time.inflate(1e-12, 0.0).contains(t_m),
            "{t_m} ∉ {}",
            proof.time
        );
    }
}

/// At 128 bits the return time over a box is the mean value form around its centre (what
/// `certify` stores) met with a run over the box: it must hold the extended-precision time at
/// every corner (each a thin run), on the certified box and on one wide enough (radius 1e-9)
/// that the form's gradient term, not rounding, sets its width.
#[test]
fn the_128_bit_time_over_a_box_holds_the_time_at_every_corner() {
    use walker_prove::arith::mp_interval::{with_precision, MpInterval};
    use walker_prove::flow::poincare_mp::{enclose_mp, to_interval};
    use walker_prove::models::model_file::ModelFile;
    use walker_prove::prove::{fixed_point, model_certificate};
    let file = ModelFile::read(&project("proofs/brusselator/params-128bit.toml")).unwrap();
    let run = model_certificate::certify_with(&file, 128).unwrap();
    assert!(run.proof.unique);
    let tapes = file.tapes();
    let map = model_certificate::map_of(&file, &tapes).unwrap();
    let precise = model_certificate::precise_of(&file, 128).unwrap().unwrap();
    let m = run.proof.m.clone();
    let wide: Vec<I> = m
        .iter()
        .map(|&v| I::new(v - 1e-9, v + 1e-9).unwrap())
        .collect();
    let over_wide = fixed_point::krawczyk_over(&map, &m, &wide, &wide, Some(&precise)).unwrap();
    for (x, time, name) in [
        (&run.proof.x, run.proof.time, "certified"),
        (&wide, over_wide.time, "wide"),
    ] {
        let n = x.len();
        let mut spread = I::point(time.mid());
        for corner in 0..(1usize << n) {
            let u: Vec<MpInterval> = (0..n)
                .map(|i| {
                    let v = if corner >> i & 1 == 1 {
                        x[i].sup()
                    } else {
                        x[i].inf()
                    };
                    MpInterval::from_f64_interval(v, v)
                })
                .collect();
            let at = with_precision(128, || enclose_mp(&map, &precise.params, &u)).unwrap();
            let t = to_interval(&at.time);
            spread = spread.hull(t);
            assert!(
                t.subset(time),
                "{name}, corner {corner}: τ ∈ {t} is not inside the box's time {time}"
            );
        }
        if name == "wide" {
            // The corners' times span most of the enclosure: one that left out part of the
            // variation over the box would miss a corner.
            assert!(spread.wid() > 0.5 * time.wid(), "{spread} vs {time}");
        }
    }
}
