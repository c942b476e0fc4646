//! Every certificate under `proofs/` is re-verified with the current code (issue 4, "proofs/ and
//! CI"): a change to the model or the integrator that breaks a shipped proof turns CI red.
//!
//! Every file `certificate*.json` anywhere under `proofs/` (for example `certificate.json` and
//! `certificate-128bit.json`) is found and dispatched on its `format`; an unknown format fails,
//! so no certificate is skipped silently.
//!
//! * A gait certificate (`walker-prove certificate`) sits beside the parameter file it was made
//!   from, `params.toml`, and its `params_text` is that file verbatim. To add one, make the
//!   folder, write `proofs/NAME/params.toml` and run
//!   `walker-prove certify proofs/NAME/params.toml -o proofs/NAME/certificate.json`.
//! * A theorem certificate (`walker-prove theorem certificate`) sits beside its `region.toml`,
//!   and its `region_text` is that file verbatim.
//! * A continuation document (`walker-prove continuation`, e.g.
//!   `certificate-continuation-branch.json`) sits beside the `params.toml` it was made from; a
//!   sample of its certified segments is re-proved here (every verdict boundary and two more;
//!   `.ci/run` re-proves more), and a shipped one must cover its whole range (a survey,
//!   `--survey N`, certifies spots by design).

use serde_json::Value;
use std::path::{Path, PathBuf};
use walker_prove::arith::interval::Interval as I;
use walker_prove::models::gomes_ruina::params::ParamFile;
use walker_prove::prove::certificate::{self, Certificate};
use walker_prove::prove::certify::Verdict;
use walker_prove::prove::continuation;
use walker_prove::prove::model_certificate;
use walker_prove::prove::theorem;

fn proofs_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("proofs")
}

/// Every `certificate*.json` under `dir`, sorted.
fn certificates_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap_or_else(|e| panic!("{}: {e}", d.display())) {
            let p = e.expect("readable entry").path();
            if p.is_dir() {
                stack.push(p);
            } else if p
                .file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("certificate") && n.ends_with(".json"))
            {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

fn read_json(path: &Path) -> Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: not JSON: {e}", path.display()))
}

/// The text of the file `name` beside the certificate `path`.
fn sibling(path: &Path, name: &str) -> String {
    let p = path.with_file_name(name);
    std::fs::read_to_string(&p).unwrap_or_else(|e| {
        panic!(
            "{}: the certificate's {name} is missing ({e})",
            path.display()
        )
    })
}

/// Re-verify one certificate; the failing checks, or why it could not be checked.
fn reverify(path: &Path) -> Result<Vec<String>, String> {
    let json = read_json(path);
    let format = json["format"].as_str().unwrap_or_default().to_string();
    if format == certificate::FORMAT {
        let c = Certificate::read(path.to_str().unwrap()).map_err(|e| e.to_string())?;
        let params = sibling(path, "params.toml");
        if c.params_text != params {
            return Err(format!(
                "made from another parameter file than {}; regenerate it with `walker-prove \
                 certify {} -o {}`",
                path.with_file_name("params.toml").display(),
                path.with_file_name("params.toml").display(),
                path.display()
            ));
        }
        if !c.claims.certified {
            return Err("a shipped gait certificate must certify a root".into());
        }
        let v = certificate::verify(&c, |_, _| {})?;
        if v.checks.is_empty() {
            return Err("verify checked nothing".into());
        }
        Ok(v.checks
            .iter()
            .filter(|k| !k.holds)
            .map(|k| format!("{}: {}", k.claim, k.detail))
            .collect())
    } else if format == theorem::FORMAT {
        let region = sibling(path, "region.toml");
        if json["region_text"].as_str() != Some(region.as_str()) {
            return Err(format!(
                "made from another region than {}",
                path.with_file_name("region.toml").display()
            ));
        }
        let v = theorem::verify(&json, 1)?;
        if v.checks.is_empty() {
            return Err("verify checked nothing".into());
        }
        Ok(v.checks
            .iter()
            .filter(|k| !k.holds)
            .map(|k| format!("{}: {}", k.claim, k.detail))
            .collect())
    } else if format == continuation::FORMAT {
        let params = sibling(path, "params.toml");
        let doc: continuation::ContinuationDoc =
            serde_json::from_value(json).map_err(|e| e.to_string())?;
        if doc.params_toml != params {
            return Err(format!(
                "made from another parameter file than {}",
                path.with_file_name("params.toml").display()
            ));
        }
        // A continuation must cover its range; a survey (spot segments by design) must certify
        // at least one spot.
        let certified = doc
            .segments
            .iter()
            .filter(|s| s.outcome == continuation::SegmentOutcome::Certified)
            .count();
        if doc.survey.is_none() && !doc.certified_throughout() {
            return Err("a shipped continuation must certify its whole range".into());
        }
        if certified == 0 {
            return Err("a shipped continuation document must certify something".into());
        }
        let index = continuation::parameter_index(&doc.parameter).ok_or("unknown parameter")?;
        let pf = ParamFile::parse("params.toml", &params).map_err(|e| e.to_string())?;
        // The default run re-proves a sample (every verdict boundary and two more); `.ci/run`
        // re-proves more, and `walker-prove verify DOC` all of it.
        let sample = continuation::Selection::Sample {
            count: 2,
            seed: "the default test run".into(),
        };
        let checks = continuation::verify_doc(&doc, &pf.params_interval(), index, &sample, || {})?;
        if checks.len() < 2 {
            return Err("verify checked nothing".into());
        }
        Ok(checks
            .iter()
            .filter(|k| !k.holds)
            .map(|k| format!("{}: {}", k.claim, k.detail))
            .collect())
    } else if format == model_certificate::FORMAT {
        // certificate<suffix>.json is made from params<suffix>.toml.
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let suffix = name
            .strip_prefix("certificate")
            .and_then(|n| n.strip_suffix(".json"))
            .ok_or("a model certificate is named certificate<suffix>.json")?;
        let params_path = path.with_file_name(format!("params{suffix}.toml"));
        let file = walker_prove::models::model_file::ModelFile::read(params_path.to_str().unwrap())
            .map_err(|e| e.to_string())?;
        let doc: model_certificate::ModelCertificate =
            serde_json::from_value(json.clone()).map_err(|e| e.to_string())?;
        let texts: std::collections::BTreeMap<String, String> = file
            .parameters
            .iter()
            .map(|(k, n)| (k.clone(), n.text()))
            .collect();
        if doc.kind != file.kind
            || doc.parameters != texts
            || doc.period != file.period
            || doc.formulas != file.formulas
            || doc.order != file.order
            || doc.precision != file.precision
        {
            return Err(format!(
                "made from another file than {}",
                params_path.display()
            ));
        }
        let v = model_certificate::verify(&json)?;
        if !v.claims_a_theorem || v.checks.len() < 5 {
            return Err("the certificate claims no theorem, or verify checked nothing".into());
        }
        Ok(v.checks
            .iter()
            .filter(|k| !k.holds)
            .map(|k| format!("{}: {}", k.claim, k.detail))
            .collect())
    } else if format == walker_prove::prove::model_continuation::FORMAT {
        // The default run re-proves a sample: every verdict boundary, the ends and two more.
        let sample = continuation::Selection::Sample {
            count: 2,
            seed: "the default test run".into(),
        };
        let checks = walker_prove::prove::model_continuation::verify(&json, &sample, &mut |_| {})?;
        if checks.len() < 5 {
            return Err("verify checked nothing".into());
        }
        Ok(checks
            .iter()
            .filter(|k| !k.holds)
            .map(|k| format!("{}: {}", k.claim, k.detail))
            .collect())
    } else {
        Err(format!("unknown certificate format `{format}`"))
    }
}

#[test]
fn every_certificate_under_proofs_verifies() {
    let paths = certificates_under(&proofs_dir());
    assert!(
        paths
            .iter()
            .any(|p| p.ends_with("gomes-ruina-2005/certificate.json")),
        "the paper's proof is shipped: {paths:?}"
    );
    // One thread per certificate (each verification is independent).
    let results: Vec<(PathBuf, Result<Vec<String>, String>)> = std::thread::scope(|s| {
        let handles: Vec<_> = paths
            .iter()
            .map(|p| s.spawn(move || (p.clone(), reverify(p))))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("no panic"))
            .collect()
    });
    for (p, r) in results {
        match r {
            Ok(failing) => assert!(
                failing.is_empty(),
                "{}: claims fail: {failing:?}",
                p.display()
            ),
            Err(e) => panic!("{}: {e}", p.display()),
        }
    }
}

#[test]
fn every_gait_parameter_file_has_its_certificate() {
    // A proof folder with a parameter file but no certificate is a proof nobody re-checks.
    for entry in std::fs::read_dir(proofs_dir()).unwrap() {
        let dir = entry.unwrap().path();
        if dir.join("params.toml").is_file() {
            assert!(
                dir.join("certificate.json").is_file(),
                "{}: params.toml without certificate.json",
                dir.display()
            );
        }
    }
}

#[test]
fn the_papers_certificate_holds_the_true_root() {
    // The reference root of MODEL.md (260-bit Taylor, confirmed by a second method) lies in the
    // certified box, and the box is at least as tight as CAPD 6.1's (radius 3.4e-11).
    let path = proofs_dir().join("gomes-ruina-2005/certificate.json");
    let c = Certificate::read(path.to_str().unwrap()).unwrap();
    assert!(c.claims.certified && c.claims.admissible == Verdict::Holds);
    let root = ["0.71674972838629400515", "-7.4312060195342806689"];
    for (b, root) in c.claims.box_.iter().zip(root) {
        let (lo, hi): (f64, f64) = (b[0].parse().unwrap(), b[1].parse().unwrap());
        let x = I::new(lo, hi).unwrap();
        let r = I::from_decimal(root).unwrap();
        assert!(r.subset(x), "reference {r} ∉ box {x}");
        assert!(x.rad() <= 3.4e-11, "box radius {:e}", x.rad());
    }
    let t: Vec<f64> = c
        .claims
        .half_period
        .iter()
        .map(|s| s.parse().unwrap())
        .collect();
    let t = I::new(t[0], t[1]).unwrap();
    assert!(
        I::from_decimal("1.3105373550722952759").unwrap().subset(t),
        "t* ∉ {t}"
    );
}
