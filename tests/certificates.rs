//! Every certificate under `proofs/` is re-verified with the current code (issue 4, "proofs/ and
//! CI"): a change to the model or the integrator that breaks a shipped proof turns CI red.
//!
//! Layout: `proofs/NAME/params.toml` and `proofs/NAME/certificate.json`, where the certificate's
//! `params_text` is the parameter file verbatim. To add a proof, make the folder, write the
//! parameter file and run `walker-prove certify proofs/NAME/params.toml -o
//! proofs/NAME/certificate.json`.

use std::path::{Path, PathBuf};
use walker_prove::certificate::{self, Certificate};
use walker_prove::interval::Interval as I;

fn proofs_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("proofs")
}

/// The proof folders, sorted.
fn proof_folders() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(proofs_dir())
        .expect("proofs/ exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.is_dir())
        .collect();
    v.sort();
    v
}

fn read_certificate(folder: &Path) -> Certificate {
    let path = folder.join("certificate.json");
    Certificate::read(path.to_str().unwrap()).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn every_proof_folder_has_parameters_and_a_matching_certificate() {
    let folders = proof_folders();
    assert!(
        folders.iter().any(|f| f.ends_with("gomes-ruina-2005")),
        "the paper's proof is shipped: {folders:?}"
    );
    for f in &folders {
        let params = f.join("params.toml");
        let text = std::fs::read_to_string(&params)
            .unwrap_or_else(|e| panic!("{}: {e}", params.display()));
        let c = read_certificate(f);
        assert_eq!(
            c.params_text,
            text,
            "{}: the certificate was made from another parameter file; regenerate it with \
             `walker-prove certify {} -o {}`",
            f.display(),
            params.display(),
            f.join("certificate.json").display()
        );
        assert!(c.claims.certified, "{}: a shipped certificate certifies a root", f.display());
    }
}

#[test]
fn every_certificate_verifies() {
    let folders = proof_folders();
    assert!(!folders.is_empty());
    // One thread per certificate (each verification is independent).
    let results: Vec<(PathBuf, Result<Vec<String>, String>)> = std::thread::scope(|s| {
        let handles: Vec<_> = folders
            .iter()
            .map(|f| {
                s.spawn(move || {
                    let c = read_certificate(f);
                    let r = certificate::verify(&c, |_, _| {}).map(|v| {
                        assert!(!v.checks.is_empty(), "{}: verify checked something", f.display());
                        v.checks
                            .iter()
                            .filter(|k| !k.holds)
                            .map(|k| format!("{}: {}", k.claim, k.detail))
                            .collect()
                    });
                    (f.clone(), r)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().expect("no panic")).collect()
    });
    for (f, r) in results {
        match r {
            Ok(failing) => assert!(failing.is_empty(), "{}: claims fail: {failing:?}", f.display()),
            Err(e) => panic!("{}: malformed: {e}", f.display()),
        }
    }
}

#[test]
fn the_papers_certificate_holds_the_true_root() {
    // The reference root of MODEL.md (260-bit Taylor, confirmed by a second method) lies in the
    // certified box, and the box is at least as tight as CAPD 6.1's (radius 3.4e-11).
    let c = read_certificate(&proofs_dir().join("gomes-ruina-2005"));
    assert!(c.claims.certified && c.claims.admissible);
    let root = ["0.71674972838629400515", "-7.4312060195342806689"];
    for i in 0..2 {
        let b = &c.claims.box_[i];
        let (lo, hi): (f64, f64) = (b[0].parse().unwrap(), b[1].parse().unwrap());
        let x = I::new(lo, hi).unwrap();
        let r = I::from_decimal(root[i]).unwrap();
        assert!(r.subset(x), "reference {r} ∉ box {x}");
        assert!(x.rad() <= 3.4e-11, "box radius {:e}", x.rad());
    }
    let t: Vec<f64> = c.claims.half_period.iter().map(|s| s.parse().unwrap()).collect();
    let t = I::new(t[0], t[1]).unwrap();
    assert!(I::from_decimal("1.3105373550722952759").unwrap().subset(t), "t* ∉ {t}");
}
