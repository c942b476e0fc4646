//! Helpers shared by the test modules: the real binary, scratch directories, JSON, a generator.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use walker_prove::prove::model_certificate as mc;

/// Run the real binary.
pub fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_walker-prove"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// The exit code (−1 if killed).
pub fn code(o: &Output) -> i32 {
    o.status.code().unwrap_or(-1)
}

/// Standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Standard output as JSON.
pub fn json(o: &Output) -> Value {
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| {
        panic!(
            "stdout is not JSON ({e}): {}",
            String::from_utf8_lossy(&o.stdout)
        )
    })
}

/// A fresh scratch directory under the target directory.
pub fn scratch(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("common-{name}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch dir");
    d
}

/// Write `text` to `dir/name` and return the path.
pub fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write");
    p.to_string_lossy().into_owned()
}

/// A path under the project root.
pub fn project(rel: &str) -> String {
    format!("{}/{rel}", env!("CARGO_MANIFEST_DIR"))
}

/// Write `doc` with its statement generated anew from its (edited) claims, as a forger would,
/// and verify it: the exit code and the output.
pub fn verify_restated(mut doc: Value, name: &str) -> (i32, String) {
    if let Ok(cert) = serde_json::from_value::<mc::ModelCertificate>(doc.clone()) {
        if let Ok((tapes, _, _)) =
            mc::recorded_model(&cert.kind, cert.formulas.as_ref(), &cert.parameters)
        {
            doc["statement"] = mc::statement(
                &cert.kind,
                &tapes,
                &cert.parameters,
                cert.min_time,
                cert.formulas.as_ref(),
                &cert.claims,
            )
            .into();
        }
    }
    let d = scratch(&format!("restated-{name}"));
    let p = write(&d, "cert.json", &serde_json::to_string(&doc).unwrap());
    let o = run(&["verify", &p]);
    (
        code(&o),
        format!("{}{}", String::from_utf8_lossy(&o.stdout), stderr(&o)),
    )
}
