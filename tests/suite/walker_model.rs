//! The Gomes–Ruina walker as a model of the library (`kind = "gomes-ruina"`): symmetric shooting
//! through the generic pipeline, checked against the walker engine's own certificate (two
//! independent integrators of the same equations must prove the same gait), and its file and
//! command-line refusals.

use crate::common::{code, json, project, run, scratch, stderr, write};
use walker_prove::arith::interval::Interval as I;
use walker_prove::models::model_file::ModelFile;
use walker_prove::prove::fixed_point;
use walker_prove::prove::model_certificate as mc;

const MODEL_FILE: &str = "proofs/gomes-ruina-2005/params-model.toml";
const ENGINE_CERT: &str = "proofs/gomes-ruina-2005/certificate.json";

/// A stored `["lo", "hi"]` of the walker engine's certificate.
fn stored(v: &serde_json::Value) -> I {
    let e = |k: usize| v[k].as_str().unwrap().parse::<f64>().unwrap();
    I::new(e(0), e(1)).unwrap()
}

#[test]
fn the_library_proves_the_walker_engines_gait_by_symmetric_shooting() {
    let engine: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(project(ENGINE_CERT)).unwrap()).unwrap();
    let engine_box = [
        stored(&engine["claims"]["box"][0]),
        stored(&engine["claims"]["box"][1]),
    ];
    let engine_half_period = stored(&engine["claims"]["half_period"]);
    let file = ModelFile::read(&project(MODEL_FILE)).unwrap();
    let tapes = file.tapes();
    assert!(tapes.symmetric);
    let map = mc::map_of(&file, &tapes).unwrap();
    // A box around the engine's, wide enough for the generic pipeline's own rounding.
    let m: Vec<f64> = engine_box.iter().map(|v| v.mid()).collect();
    let x: Vec<I> = m
        .iter()
        .map(|&v| I::new(v - 2e-10, v + 2e-10).unwrap())
        .collect();
    let p = fixed_point::krawczyk_with(&map, &m, &x, None).unwrap();
    assert!(p.unique, "K(X) ⊄ int X: {:?}", p.k);
    // Each pipeline proves exactly one zero in its box, and the engine's box lies inside X: the
    // zeros are the same, so K(X), which holds it, meets the engine's box.
    for i in 0..2 {
        assert!(
            x[i].contains(engine_box[i].inf()) && x[i].contains(engine_box[i].sup()),
            "{i}"
        );
        assert!(
            p.k[i].intersect(engine_box[i]).is_some(),
            "unknown {i}: K = {} misses the engine's box {}",
            p.k[i],
            engine_box[i]
        );
    }
    let t = p.time;
    assert!(
        t.intersect(engine_half_period).is_some(),
        "half period {t} misses the engine's {engine_half_period}"
    );
    // DG = I + DH: its eigenvalues are not multipliers, and no stability is claimed.
    assert_eq!(p.stability.verdict, fixed_point::Stability::Undecided);
}

#[test]
fn the_generic_pipelines_box_and_half_period_are_no_wider_than_the_engines() {
    // Issue 12's bar for the walker as a model: no enclosure wider than the engine's.
    let width = |v: &serde_json::Value| v[1].as_f64().unwrap() - v[0].as_f64().unwrap();
    let engine = run(&[
        "certify",
        &project("proofs/gomes-ruina-2005/params.toml"),
        "--json",
    ]);
    let model = run(&["certify", &project(MODEL_FILE), "--json"]);
    assert_eq!(code(&engine), 0, "{}", stderr(&engine));
    assert_eq!(code(&model), 0, "{}", stderr(&model));
    let (engine, model) = (json(&engine), json(&model));
    for i in 0..2 {
        let (e, g) = (width(&engine["box"][i]), width(&model["box"][i]));
        assert!(
            g <= e,
            "unknown {i}: the generic box is {g:e} wide, the engine's {e:e}"
        );
    }
    let (e, g) = (width(&engine["half_period"]), width(&model["half_period"]));
    assert!(g <= e, "half period: generic {g:e}, engine {e:e}");
}

#[test]
fn the_walker_model_file_refuses_what_the_walker_engine_refuses() {
    let d = scratch("walker-model-files");
    let good = std::fs::read_to_string(project(MODEL_FILE)).unwrap();
    for (name, from, to, says) in [
        ("mass", "leg_mass = 1", "leg_mass = -1", "model.leg_mass"),
        (
            "com",
            "torso_com = 0.3",
            "torso_com = 0.7",
            "model.torso_com",
        ),
        (
            "key",
            "spring = 1.5",
            "spring = 1.5\nsprung = 1",
            "model.sprung",
        ),
        (
            "period",
            "wrapping = \"parallelepiped\"",
            "wrapping = \"parallelepiped\"\nperiod = 2",
            "certify.period",
        ),
        (
            "wrapping",
            "wrapping = \"parallelepiped\"",
            "wrapping = \"lohner\"",
            "certify.wrapping",
        ),
        (
            "guess",
            "torso_rate = -7.43120601953",
            "",
            "guess.torso_rate",
        ),
        (
            "jacobian-order",
            "wrapping = \"parallelepiped\"",
            "wrapping = \"parallelepiped\"\njacobian_order = 21",
            "certify.jacobian_order",
        ),
    ] {
        assert!(good.contains(from), "{name}: the shipped file has `{from}`");
        let f = write(&d, &format!("{name}.toml"), &good.replace(from, to));
        let o = run(&["certify", &f]);
        assert_eq!(code(&o), 2, "{name}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{name}: {}", stderr(&o));
    }
    // `--order` below the file's Jacobian order is refused, not clamped.
    let f = write(
        &d,
        "jacobian-12.toml",
        &good.replace(
            "wrapping = \"parallelepiped\"",
            "wrapping = \"parallelepiped\"\njacobian_order = 12",
        ),
    );
    let o = run(&["certify", &f, "--order", "10"]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("jacobian_order"), "{}", stderr(&o));
    // The engine's commands (its continuation, its stability study) read the same file and
    // refuse a period the engine does not prove.
    let f = write(
        &d,
        "period-2.toml",
        &good.replace(
            "wrapping = \"parallelepiped\"",
            "wrapping = \"parallelepiped\"\nperiod = 2",
        ),
    );
    for cmd in [
        vec![
            "continue", &f, "--param", "spring", "--from", "1.5", "--to", "1.5001",
        ],
        vec!["stability", &f],
    ] {
        let o = run(&cmd);
        assert_eq!(code(&o), 2, "{cmd:?}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("certify.period"),
            "{cmd:?}: {}",
            stderr(&o)
        );
    }
    // The double-precision search through the binary: the half period, the published root.
    let o = run(&["search", MODEL_FILE, "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let j = json(&o);
    assert!(j.get("return_time").is_none(), "{j}");
    let half = j["half_period"].as_f64().unwrap();
    assert!((half - 1.31053735507).abs() < 1e-9, "{half}");
    assert!(j["residual"].as_f64().unwrap() < 1e-10, "{j}");
}

/// The walker model's series from its mass-matrix form (the form the pipeline uses) and from its
/// explicit field `(q̇, M⁻¹ v)` are two enclosures of the same coefficients: over a box they must
/// meet at every order, and in doubles agree to rounding.
#[test]
fn the_mass_matrix_series_encloses_the_explicit_fields_coefficients() {
    use walker_prove::flow::poincare::{explicit_series, mass_matrix_series};
    let file = ModelFile::read(&project(MODEL_FILE)).unwrap();
    let tapes = file.tapes();
    let mass = tapes
        .mass
        .as_ref()
        .expect("the walker model gives its mass matrix");
    let params: Vec<I> = file.params_interval();
    let pf: Vec<f64> = params.iter().map(|p| p.mid()).collect();
    let order = 18;
    for state in [
        [0.3, -0.2, 0.1, -1.1, 0.7, 2.0],
        [-0.5, 0.4, -0.3, 0.9, -1.6, 0.4],
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    ] {
        let x: Vec<I> = state
            .iter()
            .map(|&v| I::new(v - 1e-3, v + 1e-3).unwrap())
            .collect();
        let by_mass = mass_matrix_series(mass, &params, &x, order);
        let by_field = explicit_series(&tapes.field, &params, &x, order);
        for (k, (a, b)) in by_mass.iter().zip(&by_field).enumerate() {
            for (i, (u, v)) in a.iter().zip(b).enumerate() {
                assert!(
                    u.intersect(*v).is_some(),
                    "coefficient {k} of x{i}: {u} and {v} are disjoint"
                );
            }
        }
        let fm = mass_matrix_series(mass, &pf, &state, order);
        let ff = explicit_series(&tapes.field, &pf, &state, order);
        for (a, b) in fm.iter().flatten().zip(ff.iter().flatten()) {
            assert!((a - b).abs() <= 1e-10 * (1.0 + b.abs()), "{a} against {b}");
        }
        // The interval series encloses the double one.
        for (a, b) in by_mass.iter().flatten().zip(fm.iter().flatten()) {
            assert!(a.contains(*b));
        }
    }
}

/// The generic Gauss–Jordan inverse over intervals encloses the inverse of the midpoint matrix
/// and of its corners, and over doubles it inverts.
#[test]
fn the_scalar_inverse_encloses_the_inverse_of_every_matrix_in_the_box() {
    use walker_prove::flow::poincare::inverse;
    let a = [4.0, 1.0, -0.5, 1.0, 3.0, 0.25, -0.5, 0.25, 2.0];
    let inv = inverse(3, a.to_vec());
    let m = nalgebra::Matrix3::from_row_slice(&a);
    let exact = m.try_inverse().unwrap();
    for e in 0..9 {
        assert!((inv[e] - exact[(e / 3, e % 3)]).abs() < 1e-14);
    }
    let boxed: Vec<I> = a
        .iter()
        .map(|&v| I::new(v - 1e-3, v + 1e-3).unwrap())
        .collect();
    let enclosure = inverse(3, boxed);
    for corner in 0..8u32 {
        let mut pa = a;
        for (bit, e) in [0usize, 4, 8].iter().enumerate() {
            pa[*e] += if corner >> bit & 1 == 1 { 1e-3 } else { -1e-3 };
        }
        let pi = nalgebra::Matrix3::from_row_slice(&pa)
            .try_inverse()
            .unwrap();
        for e in 0..9 {
            assert!(enclosure[e].contains(pi[(e / 3, e % 3)]), "entry {e}");
        }
    }
}

/// The symmetric model's C¹ runs use half the Taylor order (recorded as `jacobian_order`, an
/// input): the shipped certificate says so, a certificate re-run at a lower order than the one
/// its claims came from fails, and an order above the Taylor order is malformed.
/// The shipped certificate of the walker through the generic pipeline.
fn shipped_model_certificate() -> serde_json::Value {
    let path = project("proofs/gomes-ruina-2005/certificate-model.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn the_walker_models_jacobian_order_is_an_input_that_verify_re_runs() {
    let d = scratch("walker-model-jacobian-order");
    let honest = shipped_model_certificate();
    let order = honest["order"].as_u64().unwrap();
    assert_eq!(
        honest["jacobian_order"].as_u64(),
        Some(order / 2),
        "{honest}"
    );
    let mut low = honest.clone();
    low["jacobian_order"] = 4.into();
    let o = run(&["verify", &write(&d, "low.json", &low.to_string())]);
    assert_eq!(code(&o), 1, "{}", String::from_utf8_lossy(&o.stdout));
    assert!(String::from_utf8_lossy(&o.stdout).contains("FAILS"));
    for (name, q) in [("high", order + 1), ("zero", 0)] {
        let mut bad = honest.clone();
        bad["jacobian_order"] = q.into();
        let o = run(&[
            "verify",
            &write(&d, &format!("{name}.json"), &bad.to_string()),
        ]);
        assert_eq!(code(&o), 2, "{name}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("jacobian_order"),
            "{name}: {}",
            stderr(&o)
        );
    }
}

/// Integrator revision 2 predicts its steps: over the walker's half step it computes hardly a
/// step twice (revision 1 shrank and recomputed most of them), and its enclosures of the map at
/// the certified point and over a box around it are no wider than revision 1's and meet them
/// (one map, two steppings).
#[test]
fn predicted_steps_are_rarely_recomputed_and_no_wider_for_the_walker() {
    use walker_prove::flow::poincare::{PoincareMap, Stepping};
    let file = ModelFile::read(&project(MODEL_FILE)).unwrap();
    let tapes = file.tapes();
    let base = mc::map_of(&file, &tapes).unwrap().settings();
    assert_eq!(base.stepping, Stepping::Predicted, "certify's default");
    let map = |stepping: Stepping| {
        PoincareMap::new(
            &tapes,
            file.params_interval(),
            walker_prove::flow::poincare::MapSettings { stepping, ..base },
        )
    };
    let (new, old) = (map(Stepping::Predicted), map(Stepping::Retried));
    let m = file.guess_f64();
    let point: Vec<I> = m.iter().map(|&v| I::point(v)).collect();
    let around: Vec<I> = m
        .iter()
        .map(|&v| I::new(v - 1e-10, v + 1e-10).unwrap())
        .collect();
    for (what, u, c1) in [("point", &point, false), ("box", &around, true)] {
        let (a, b) = (new.enclose(u, c1).unwrap(), old.enclose(u, c1).unwrap());
        assert!(
            a.step_tries * 10 <= a.steps * 11,
            "{what}: {} steps computed for {} taken",
            a.step_tries,
            a.steps
        );
        assert!(
            b.step_tries > a.step_tries,
            "{what}: revision 1 computed {} steps",
            b.step_tries
        );
        for i in 0..2 {
            let (x, y) = (a.unknowns[i], b.unknowns[i]);
            assert!(
                x.intersect(y).is_some(),
                "{what} {i}: {x} and {y} are disjoint"
            );
            assert!(x.wid() <= y.wid(), "{what} {i}: {x} wider than {y}");
        }
        assert!(
            a.time.wid() <= b.time.wid(),
            "{what}: time {} against {}",
            a.time,
            b.time
        );
    }
}

/// The stepping revision is an input `verify` re-runs: the shipped walker-model certificate
/// (revision 2) verifies, and replayed with revision 1's stepping (`integrator` 1, or absent as
/// in documents written before the field) its claims are not those of that computation.
#[test]
fn the_integrator_revision_is_an_input_that_verify_re_runs() {
    let d = scratch("walker-model-integrator");
    let honest = shipped_model_certificate();
    assert_eq!(
        honest["integrator"], 2,
        "the shipped certificate is revision 2"
    );
    let o = run(&["verify", &write(&d, "honest.json", &honest.to_string())]);
    assert_eq!(code(&o), 0, "{}", String::from_utf8_lossy(&o.stdout));
    let mut one = honest.clone();
    one["integrator"] = 1.into();
    let mut absent = honest.clone();
    absent.as_object_mut().unwrap().remove("integrator");
    for (name, doc) in [("one", one), ("absent", absent)] {
        let o = run(&[
            "verify",
            &write(&d, &format!("{name}.json"), &doc.to_string()),
        ]);
        let out = String::from_utf8_lossy(&o.stdout);
        assert_eq!(code(&o), 1, "{name}: {out}");
        assert!(out.contains("FAILS"), "{name}: {out}");
    }
}

/// The walker model's continuation is the walker engine's tube argument on the file's parameters
/// and guess: the same document as from the engine's own file, which `verify` re-proves.
#[test]
fn the_walker_models_continuation_is_the_engines() {
    let d = scratch("walker-model-continuation");
    let args = ["--param", "spring", "--from", "1.5", "--to", "1.50002"];
    let mut docs = Vec::new();
    for (name, file) in [
        ("model", MODEL_FILE),
        ("engine", "proofs/gomes-ruina-2005/params.toml"),
    ] {
        let out = d
            .join(format!("{name}.json"))
            .to_string_lossy()
            .into_owned();
        let file = project(file);
        let mut cmd = vec!["continue", file.as_str()];
        cmd.extend(args);
        cmd.extend(["-o", out.as_str()]);
        let o = run(&cmd);
        assert_eq!(code(&o), 0, "{name}: {}", stderr(&o));
        let doc: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
        assert!(
            !doc["segments"].as_array().unwrap().is_empty(),
            "{name}: {doc}"
        );
        docs.push((out, doc));
    }
    // The same segments, record fields (timings) aside.
    let claims = |doc: &serde_json::Value| -> Vec<serde_json::Value> {
        let mut segments = doc["segments"].as_array().unwrap().clone();
        for s in &mut segments {
            s.as_object_mut().unwrap().remove("seconds");
        }
        segments
    };
    assert_eq!(claims(&docs[0].1), claims(&docs[1].1));
    let o = run(&["verify", &docs[0].0]);
    assert_eq!(code(&o), 0, "{}", String::from_utf8_lossy(&o.stdout));
}
