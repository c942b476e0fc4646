//! Forgeries: every claim field of every document kind, mutated toward a stronger claim, must
//! be refused by `verify`; and the holes found by review (issue 10) stay closed.
//!
//! The mutation test runs in the default suite: each mutation of a gait certificate re-runs its
//! verification (about 0.4 s), each mutation of a continuation document re-proves only the
//! segment it touches (or none, when it touches a summary), and theorem certificates re-check
//! in milliseconds. The counts are printed (`cargo test --release --test suite forgeries --
//! --nocapture`).

use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;
use walker_prove::models::gomes_ruina::params::ParamFile;
use walker_prove::prove::certificate::{self, Certificate};
use walker_prove::prove::continuation::{self, ContinuationDoc, Selection};
use walker_prove::prove::document::check_fields;
use walker_prove::prove::theorem;

fn proofs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("proofs")
}

fn read(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_walker-prove"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("walker-prove-forge-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(dir: &Path, name: &str, v: &Value) -> String {
    let p = dir.join(name);
    std::fs::write(&p, serde_json::to_string_pretty(v).unwrap()).unwrap();
    p.display().to_string()
}

/// What `verify` made of a document.
#[derive(Debug, PartialEq)]
enum Verdict {
    /// Every claim holds.
    Holds,
    /// A claim fails (exit 1), with the failing checks.
    Fails(Vec<String>),
    /// Malformed (exit 2), with the message.
    Malformed(String),
}

impl Verdict {
    fn refused(&self) -> bool {
        *self != Verdict::Holds
    }
}

fn failing(checks: &[walker_prove::prove::document::Check]) -> Verdict {
    let f: Vec<String> = checks
        .iter()
        .filter(|c| !c.holds)
        .map(|c| format!("{}: {}", c.claim, c.detail))
        .collect();
    if f.is_empty() {
        Verdict::Holds
    } else {
        Verdict::Fails(f)
    }
}

fn verify_gait(v: &Value) -> Verdict {
    if let Err(e) = check_fields(v, certificate::FIELDS) {
        return Verdict::Malformed(e);
    }
    let c: Certificate = match serde_json::from_value(v.clone()) {
        Ok(c) => c,
        Err(e) => return Verdict::Malformed(e.to_string()),
    };
    if c.format != certificate::FORMAT || c.format_version != certificate::FORMAT_VERSION {
        return Verdict::Malformed("format".into());
    }
    match certificate::verify(&c, |_, _| {}) {
        Ok(v) => failing(&v.checks),
        Err(e) => Verdict::Malformed(e),
    }
}

fn verify_continuation(v: &Value, selection: &Selection) -> Verdict {
    if let Err(e) = check_fields(v, continuation::FIELDS) {
        return Verdict::Malformed(e);
    }
    let doc: ContinuationDoc = match serde_json::from_value(v.clone()) {
        Ok(d) => d,
        Err(e) => return Verdict::Malformed(e.to_string()),
    };
    let Some(index) = continuation::parameter_index(&doc.parameter) else {
        return Verdict::Malformed("parameter".into());
    };
    let pf = match ParamFile::parse("params_toml", &doc.params_toml) {
        Ok(p) => p,
        Err(e) => return Verdict::Malformed(e.to_string()),
    };
    match continuation::verify_doc(&doc, &pf.params_interval(), index, selection, || {}) {
        Ok(checks) => failing(&checks),
        Err(e) => Verdict::Malformed(e),
    }
}

fn verify_theorem(v: &Value) -> Verdict {
    match theorem::verify(v, 2) {
        Ok(v) => failing(&v.checks),
        Err(e) => Verdict::Malformed(e),
    }
}

/// Move both ends of an interval `[lo, hi]` (two decimal strings or two numbers) inward by a
/// quarter of its width: a narrower, stronger enclosure.
fn narrow(iv: &mut Value) {
    let get = |x: &Value| {
        x.as_f64()
            .or_else(|| x.as_str().and_then(|s| s.parse().ok()))
            .unwrap()
    };
    let (lo, hi) = (get(&iv[0]), get(&iv[1]));
    let q = 0.25 * (hi - lo);
    let (lo, hi) = if q > 0.0 {
        (lo + q, hi - q)
    } else {
        (lo.next_up(), lo.next_up())
    };
    let as_kind = |orig: &Value, x: f64| {
        if orig.is_string() {
            Value::from(format!("{x:?}"))
        } else {
            Value::from(x)
        }
    };
    *iv = json!([as_kind(&iv[0], lo), as_kind(&iv[1], hi)]);
}

/// Shift an interval of decimal strings by `d`.
fn shift(iv: &mut Value, d: f64) {
    for k in 0..2 {
        let x: f64 = iv[k].as_str().unwrap().parse().unwrap();
        iv[k] = Value::from(format!("{:?}", x + d));
    }
}

type Mutation = (&'static str, Box<dyn Fn(&mut Value) + Send + Sync>);

fn m(name: &'static str, f: impl Fn(&mut Value) + Send + Sync + 'static) -> Mutation {
    (name, Box::new(f))
}

struct Tally {
    tried: usize,
    refused: usize,
    /// Mutations listed in [`TRUE_CLAIMS`] that verify: true theorems, not forgeries.
    true_claims: usize,
    still_true: Vec<String>,
}

/// Mutations that are still true claims, and why. `verify` re-proves them and must accept them.
const TRUE_CLAIMS: &[(&str, &str, &str)] = &[
    (
        "certificate-128bit.json",
        "claims.box[0] narrowed",
        "the 128-bit H(m) is so thin that the box (sized from the double-precision DH over it) is \
         wider than its Krawczyk floor: half of it is still a proved unique-zero box",
    ),
    (
        "certificate-128bit.json",
        "claims.box[1] narrowed",
        "as for claims.box[0]",
    ),
];

impl Tally {
    fn new() -> Self {
        Tally {
            tried: 0,
            refused: 0,
            true_claims: 0,
            still_true: Vec::new(),
        }
    }
    fn record(&mut self, doc: &str, name: &str, v: &Verdict) {
        self.tried += 1;
        if TRUE_CLAIMS.iter().any(|(d, n, _)| *d == doc && *n == name) && !v.refused() {
            self.true_claims += 1;
            return;
        }
        if v.refused() {
            self.refused += 1;
        } else {
            self.still_true.push(format!("{doc}: {name}"));
        }
    }
}

fn gait_mutations() -> Vec<Mutation> {
    let mut out = vec![
        m("claims.certified = false", |c| {
            c["claims"]["certified"] = json!(false)
        }),
        m("claims.admissible flipped", |c| {
            c["claims"]["admissible"] = json!("violated")
        }),
        m("claims.box shifted by 1e-6", |c| {
            shift(&mut c["claims"]["box"][0], 1e-6);
            shift(&mut c["claims"]["box"][1], 1e-6);
        }),
        m("claims.box widened tenfold in torso_rate", |c| {
            let b = &mut c["claims"]["box"][1];
            let lo: f64 = b[0].as_str().unwrap().parse().unwrap();
            let hi: f64 = b[1].as_str().unwrap().parse().unwrap();
            let w = hi - lo;
            b[0] = Value::from(format!("{:?}", lo - 5.0 * w));
            b[1] = Value::from(format!("{:?}", hi + 5.0 * w));
        }),
        m("claims.dh_box narrowed inside the box", |c| {
            narrow(&mut c["claims"]["dh_box"][0]);
            let b = c["claims"]["box"][0].clone();
            let mut nb = b;
            narrow(&mut nb);
            c["claims"]["dh_box"][0] = nb;
        }),
        m("claims.isolating_box ten times larger", |c| {
            for i in 0..2 {
                let b = &mut c["claims"]["isolating_box"][i];
                let lo: f64 = b[0].as_str().unwrap().parse().unwrap();
                let hi: f64 = b[1].as_str().unwrap().parse().unwrap();
                let (mid, r) = (0.5 * (lo + hi), 0.5 * (hi - lo));
                b[0] = Value::from(format!("{:?}", mid - 10.0 * r));
                b[1] = Value::from(format!("{:?}", mid + 10.0 * r));
            }
        }),
        m("claims.unilateral = holds", |c| {
            c["claims"]["unilateral"] = json!("holds")
        }),
        m("claims.unilateral = undecided", |c| {
            c["claims"]["unilateral"] = json!("undecided")
        }),
        m("claims.friction_ratio_max = 0.001", |c| {
            c["claims"]["friction_ratio_max"] = json!("0.001")
        }),
        m("claims.digits_proved = [true, true]", |c| {
            c["claims"]["digits_proved"] = json!([true, true])
        }),
        m("claims.pull_force moved above 0", |c| {
            c["claims"]["pull_force"] = json!(["1.0", "2.0"])
        }),
        m("claims.clearance = holds", |c| {
            c["claims"]["clearance"] = json!("holds");
            c["claims"]["scuff_time"] = Value::Null;
            c["claims"]["scuff_height"] = Value::Null;
        }),
        m("claims.clearance = undecided", |c| {
            c["claims"]["clearance"] = json!("undecided")
        }),
        m("claims.scuff_height moved above 0", |c| {
            c["claims"]["scuff_height"] = json!(["0.01", "0.02"])
        }),
        m("claims.pull removed", |c| {
            c["claims"]["pull_time"] = Value::Null;
            c["claims"]["pull_force"] = Value::Null;
        }),
        m("statement edited", |c| {
            let s = c["statement"]
                .as_str()
                .unwrap()
                .replace("exactly one zero", "a zero");
            c["statement"] = json!(s + " The gait walks on any floor.");
        }),
        m("unknown field claims.proved_by", |c| {
            c["claims"]["proved_by"] = json!("hand")
        }),
        m("unknown top-level field", |c| {
            c["signature"] = json!("trust me")
        }),
        m("format_version = 1", |c| c["format_version"] = json!(1)),
    ];
    for key in [
        "box",
        "krawczyk_image",
        "h_at_m",
        "isolating_krawczyk_image",
    ] {
        for i in 0..2 {
            out.push((
                Box::leak(format!("claims.{key}[{i}] narrowed").into_boxed_str()),
                Box::new(move |c: &mut Value| narrow(&mut c["claims"][key][i])),
            ));
        }
    }
    for key in [
        "half_period",
        "lift_off_acceleration",
        "transversal_rate",
        "stance_normal_force_min",
        "pull_time",
        "pull_force",
        "digits_intervals",
        "scuff_time",
        "scuff_height",
        "swing_foot_height_min",
    ] {
        out.push((
            Box::leak(format!("claims.{key} narrowed").into_boxed_str()),
            Box::new(move |c: &mut Value| {
                if key == "digits_intervals" {
                    narrow(&mut c["claims"][key][0])
                } else {
                    narrow(&mut c["claims"][key])
                }
            }),
        ));
    }
    out
}

/// A small continuation document (a few segments), made once through the binary.
fn small_continuation() -> &'static Value {
    static DOC: OnceLock<Value> = OnceLock::new();
    DOC.get_or_init(|| {
        let d = scratch("small");
        let out = d.join("c.json").display().to_string();
        let params = proofs().join("gomes-ruina-2005/params.toml");
        let o = run(&[
            "continue",
            params.to_str().unwrap(),
            "--param",
            "spring",
            "--from",
            "1.4999997",
            "--to",
            "1.5000003",
            "--width",
            "1.5e-7",
            "-o",
            &out,
        ]);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        read(Path::new(&out))
    })
}

/// Mutations of a continuation document, each with the segments it touches (`None`: only the
/// summaries, so no segment needs re-proof).
fn continuation_mutations() -> Vec<(Mutation, Option<usize>)> {
    let seg = |k: usize, name: &'static str, f: fn(&mut Value)| -> (Mutation, Option<usize>) {
        (m(name, move |d| f(&mut d["segments"][k])), Some(k))
    };
    vec![
        seg(0, "segment 0: lo moved one tenth outward", |s| {
            let (lo, hi) = (s["lo"].as_f64().unwrap(), s["hi"].as_f64().unwrap());
            s["lo"] = json!(lo - 0.1 * (hi - lo));
        }),
        seg(1, "segment 1: y narrowed", |s| {
            let mut y0 = s["y"][0].clone();
            let mut y1 = s["y"][1].clone();
            for _ in 0..8 {
                narrow(&mut y0);
                narrow(&mut y1);
            }
            s["y"] = json!([y0, y1]);
        }),
        seg(1, "segment 1: root moved off the branch", |s| {
            let w = s["root"][1].as_f64().unwrap();
            s["root"][1] = json!(w + 1e-6);
        }),
        seg(0, "segment 0: admissible = violated", |s| {
            s["admissible"] = json!("violated")
        }),
        seg(0, "segment 0: unilateral = holds", |s| {
            s["unilateral"] = json!("holds")
        }),
        seg(1, "segment 1: lift-off enclosure narrowed", |s| {
            narrow(&mut s["lift_off_acceleration"])
        }),
        seg(1, "segment 1: normal force claimed in [5, 6]", |s| {
            s["normal_force_min"] = json!([5.0, 6.0])
        }),
        seg(0, "segment 0: half_phi hull narrowed", |s| {
            narrow(&mut s["half_phi"])
        }),
        seg(0, "segment 0: torso_rate hull narrowed", |s| {
            narrow(&mut s["torso_rate"])
        }),
        seg(1, "segment 1: unknown field", |s| {
            s["proved_by"] = json!("hand")
        }),
        (
            m("a one-double gap between segments 0 and 1", |d| {
                let lo = d["segments"][1]["lo"].as_f64().unwrap();
                d["segments"][1]["lo"] = json!(lo.next_up());
            }),
            Some(1),
        ),
        (
            m("the last segment dropped", |d| {
                d["segments"].as_array_mut().unwrap().pop();
            }),
            None,
        ),
        (
            m(
                "the last segment dropped, counts and coverage adjusted",
                |d| {
                    let last = d["segments"].as_array_mut().unwrap().pop().unwrap();
                    let lo = last["lo"].clone();
                    d["segments_total"] = json!(d["segments_total"].as_u64().unwrap() - 1);
                    d["segments_certified"] = json!(d["segments_certified"].as_u64().unwrap() - 1);
                    d["coverage"]["certified"][0][1] = lo.clone();
                    d["coverage"]["admissible"][0][1] = lo;
                },
            ),
            None,
        ),
        (
            m("range narrowed", |d| {
                d["range"][1] = d["segments"][1]["hi"].clone()
            }),
            None,
        ),
        (m("to edited", |d| d["to"] = json!("1.6")), None),
        (
            m("coverage.inadmissible invented", |d| {
                d["coverage"]["inadmissible"] = json!([[1.6, 1.7]])
            }),
            None,
        ),
        (
            m("coverage.admissible widened", |d| {
                d["coverage"]["admissible"][0][1] = json!(1.6)
            }),
            None,
        ),
        (
            m("certified_fraction changed", |d| {
                d["certified_fraction"] = json!(0.5)
            }),
            None,
        ),
        (
            m("certified_length changed", |d| {
                d["certified_length"] = json!(1.0)
            }),
            None,
        ),
        (
            m("segments_total changed", |d| {
                d["segments_total"] = json!(99)
            }),
            None,
        ),
        (
            m("unknown top-level field", |d| d["verified"] = json!(true)),
            None,
        ),
        (
            m("format_version = 1", |d| d["format_version"] = json!(1)),
            None,
        ),
    ]
}

fn theorem_mutations() -> Vec<Mutation> {
    vec![
        m("tree: a leaf changed", |c| {
            let t = c["tree"].as_str().unwrap();
            let t = if let Some(i) = t.find('S') {
                let mut s = t.to_string();
                s.replace_range(i..i + 1, "P");
                s
            } else {
                t.replace('P', "N")
            };
            c["tree"] = json!(t);
        }),
        m("tree: truncated", |c| {
            let t = c["tree"].as_str().unwrap();
            c["tree"] = json!(t[..t.len() - 1].to_string());
        }),
        m("statement edited", |c| {
            c["statement"] = json!("Every walker walks.")
        }),
        m("region widened", |c| {
            c["region"]["spring"][1] = json!("500")
        }),
        m("region_text widened", |c| {
            let t = c["region_text"].as_str().unwrap();
            let line = t.lines().find(|l| l.starts_with("spring")).unwrap();
            let wider = format!(
                "spring = [0, 5000]{}",
                line.find('#').map(|i| &line[i - 1..]).unwrap_or("")
            );
            c["region_text"] = json!(t.replace(line, &wider));
        }),
        m("coordinates edited", |c| c["coordinates"][0] = json!("phi")),
        m("encoding edited", |c| c["encoding"] = json!("anything")),
        m("boxes changed", |c| {
            c["boxes"] = json!(c["boxes"].as_u64().unwrap() + 1)
        }),
        m("leaves changed", |c| {
            c["leaves"] = json!(c["leaves"].as_u64().unwrap() + 1)
        }),
        m("leaves_by_kind changed", |c| {
            c["leaves_by_kind"]["pull"] = json!(c["leaves_by_kind"]["pull"].as_u64().unwrap() + 1)
        }),
        m("max_depth changed", |c| {
            c["max_depth"] = json!(c["max_depth"].as_u64().unwrap() + 1)
        }),
        m("undecided_boxes changed", |c| {
            c["undecided_boxes"] = json!(1)
        }),
        m("unknown field", |c| c["reviewed"] = json!(true)),
        m("theorem renamed", |c| c["theorem"] = json!("walks-on-ice")),
    ]
}

impl Tally {
    /// Every mutation refused (or listed as a true claim), and at least `min` of them tried.
    fn assert_all_refused(&self, what: &str, min: usize) {
        eprintln!(
            "{what}: mutations tried {}, refused {}, true claims (listed) {}, unexpectedly accepted {:?}",
            self.tried, self.refused, self.true_claims, self.still_true
        );
        assert!(self.tried >= min, "{what}: {} mutations", self.tried);
        assert!(
            self.still_true.is_empty(),
            "{what}: mutations that verify: {:?}",
            self.still_true
        );
    }
}

/// Each mutation of a shipped gait certificate, verified on two threads.
fn gait_forgeries(name: &str) -> Tally {
    let mut tally = Tally::new();
    let honest = read(&proofs().join("gomes-ruina-2005").join(name));
    assert_eq!(verify_gait(&honest), Verdict::Holds, "{name} verifies");
    let muts = gait_mutations();
    let verdicts: Vec<(&str, Verdict)> = std::thread::scope(|s| {
        let handles: Vec<_> = muts
            .chunks(muts.len().div_ceil(2))
            .map(|part| {
                let honest = &honest;
                s.spawn(move || {
                    part.iter()
                        .filter_map(|(n, f)| {
                            let mut c = honest.clone();
                            f(&mut c);
                            // A mutation that changes nothing (a claim already at its
                            // strongest) is not a forgery.
                            (c != *honest).then(|| (*n, verify_gait(&c)))
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    for (n, v) in &verdicts {
        tally.record(name, n, v);
    }
    tally
}

// The mutations are split over four tests so that the two test threads share them.

#[test]
fn every_mutation_of_the_double_gait_certificate_is_refused() {
    gait_forgeries("certificate.json").assert_all_refused("certificate.json", 30);
}

#[test]
fn every_mutation_of_the_128bit_gait_certificate_is_refused() {
    gait_forgeries("certificate-128bit.json").assert_all_refused("certificate-128bit.json", 30);
}

#[test]
fn every_mutation_of_a_continuation_document_is_refused() {
    let mut tally = Tally::new();
    let honest = small_continuation();
    let n = honest["segments"].as_array().unwrap().len();
    assert!(n >= 3, "a few segments: {n}");
    assert_eq!(
        verify_continuation(honest, &Selection::All),
        Verdict::Holds,
        "the honest continuation document verifies"
    );
    for ((name, f), touched) in continuation_mutations() {
        let mut d = honest.clone();
        f(&mut d);
        assert_ne!(d, *honest, "{name} changes the document");
        let selection = Selection::Segments(touched.into_iter().collect());
        tally.record("continuation", name, &verify_continuation(&d, &selection));
    }
    tally.assert_all_refused("continuation", 15);
}

#[test]
fn every_mutation_of_the_theorem_certificates_is_refused() {
    let mut tally = Tally::new();
    // The shipped one and the model-evidence one.
    for dir in ["pull-at-liftoff", "pull-at-liftoff/model-evidence"] {
        let honest = read(&proofs().join(dir).join("certificate.json"));
        assert_eq!(verify_theorem(&honest), Verdict::Holds, "{dir} verifies");
        for (name, f) in theorem_mutations() {
            let mut c = honest.clone();
            f(&mut c);
            assert_ne!(c, honest, "{dir}: {name} changes the document");
            tally.record(dir, name, &verify_theorem(&c));
        }
    }
    tally.assert_all_refused("theorem certificates", 20);
}

/// Issue 10, hole 2: the shipped certificate made to prove nothing is not a certificate.
#[test]
fn a_certificate_that_proves_nothing_is_refused_through_the_binary() {
    let d = scratch("nothing");
    let mut c = read(&proofs().join("gomes-ruina-2005/certificate.json"));
    for key in ["box", "dh_box"] {
        for i in 0..2 {
            shift(&mut c["claims"][key][i], 1e-6);
        }
    }
    for i in 0..2 {
        let x: f64 = c["m"][i].as_str().unwrap().parse().unwrap();
        c["m"][i] = json!(format!("{:?}", x + 1e-6));
    }
    c["claims"]["isolating_box"] = Value::Null;
    c["claims"]["isolating_krawczyk_image"] = Value::Null;
    for key in ["half_period", "lift_off_acceleration", "transversal_rate"] {
        let iv = &mut c["claims"][key];
        let lo: f64 = iv[0].as_str().unwrap().parse().unwrap();
        let hi: f64 = iv[1].as_str().unwrap().parse().unwrap();
        *iv = json!([format!("{:?}", lo - 1.0), format!("{:?}", hi + 1.0)]);
    }
    c["claims"]["certified"] = json!(false);
    let mut admissible = c.clone();
    admissible["claims"]["admissible"] = json!("holds");
    let o = run(&["verify", &write(&d, "admissible.json", &admissible)]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "admissible without certified is malformed"
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("certified is false"));

    let mut nothing = c.clone();
    nothing["claims"]["admissible"] = json!("undecided");
    let o = run(&["verify", &write(&d, "nothing.json", &nothing)]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(
        o.status.code(),
        Some(1),
        "a document that claims no theorem: {out}"
    );
    assert!(out.contains("proves nothing"), "{out}");
    // Even with its statement regenerated from its claims it proves nothing.
    let generated = certificate::statement(
        &serde_json::from_value::<Certificate>(nothing.clone())
            .unwrap()
            .claims,
    );
    nothing["statement"] = json!(generated);
    let o = run(&["verify", &write(&d, "nothing2.json", &nothing)]);
    assert_eq!(o.status.code(), Some(1));
}

/// Issue 10, hole 3: stored claims that were never recomputed.
#[test]
fn invented_statements_friction_and_rounding_intervals_are_refused() {
    let d = scratch("invented");
    let honest = read(&proofs().join("gomes-ruina-2005/certificate.json"));
    let cases: [Mutation; 3] = [
        (
            "statement",
            Box::new(|c| c["statement"] = json!("The ground never pulls.")),
        ),
        (
            "friction",
            Box::new(|c| c["claims"]["friction_ratio_max"] = json!("0.001")),
        ),
        (
            "digits",
            Box::new(|c| narrow(&mut c["claims"]["digits_intervals"][1])),
        ),
    ];
    for (name, edit) in cases {
        let mut c = honest.clone();
        edit(&mut c);
        let o = run(&["verify", &write(&d, &format!("{name}.json"), &c)]);
        assert_eq!(
            o.status.code(),
            Some(1),
            "{name}: {}",
            String::from_utf8_lossy(&o.stdout)
        );
    }
}

/// Issue 10, hole 5: a parameter is checked on its enclosure, not on its nearest double.
#[test]
fn parameters_are_checked_on_their_enclosures() {
    let d = scratch("params");
    let paper = std::fs::read_to_string(proofs().join("gomes-ruina-2005/params.toml")).unwrap();
    for (from, to, key) in [
        ("leg_mass = 1\n", "leg_mass = 3e-324\n", "leg_mass"),
        ("spring = 1.5 ", "spring = -1e-400 ", "spring"),
        (
            "torso_inertia = 0.0196\n",
            "torso_inertia = 1e-330\n",
            "torso_inertia",
        ),
    ] {
        assert!(paper.contains(from), "{from}");
        let p = d.join(format!("{key}.toml"));
        std::fs::write(&p, paper.replace(from, to)).unwrap();
        let o = run(&["certify", p.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{to}: {err}");
        assert!(err.contains(key) && err.contains("line"), "{err}");
    }
}

/// The README's table of fields is the tool's own (`verify --fields`), and every field a
/// freshly written document has is listed.
#[test]
fn the_readme_lists_every_field_with_its_kind() {
    let o = run(&["verify", "--fields"]);
    assert_eq!(o.status.code(), Some(0));
    let tables = String::from_utf8(o.stdout).unwrap();
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    assert!(
        readme.contains(tables.trim()),
        "README.md must contain the output of `walker-prove verify --fields`"
    );
    for (path, fields) in [
        (
            "gomes-ruina-2005/certificate-128bit.json",
            certificate::FIELDS,
        ),
        (
            "gomes-ruina-2005/certificate-survey-spring.json",
            continuation::FIELDS,
        ),
        ("pull-at-liftoff/certificate.json", theorem::FIELDS),
    ] {
        assert_eq!(
            check_fields(&read(&proofs().join(path)), fields),
            Ok(()),
            "{path}"
        );
    }
    assert_eq!(
        check_fields(small_continuation(), continuation::FIELDS),
        Ok(())
    );
}

/// The GitHub workflow runs `.ci/run`, the one definition of CI.
#[test]
fn the_workflow_runs_the_ci_script() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let wf = std::fs::read_to_string(root.join(".github/workflows/proofs.yml")).unwrap();
    let runs: Vec<&str> = wf
        .lines()
        .filter_map(|l| l.trim().strip_prefix("run:"))
        .map(str::trim)
        .collect();
    assert_eq!(
        runs,
        ["bash .ci/run"],
        "the workflow's only command is .ci/run"
    );
    let ci = std::fs::read_to_string(root.join(".ci/run")).unwrap();
    assert!(ci.lines().any(|l| l.trim() == "cargo test --release"));
}

/// Issue 10, hole 7: every Taylor order the parameter file accepts certifies the paper's gait,
/// and the others are refused with a message (the Jacobians' orders rise with the state's).
#[test]
fn every_accepted_taylor_order_certifies() {
    let d = scratch("orders");
    let paper = std::fs::read_to_string(proofs().join("gomes-ruina-2005/params.toml")).unwrap();
    let with_order = |o: usize| {
        let p = d.join(format!("order{o}.toml"));
        std::fs::write(&p, format!("{paper}\n[certify]\norder = {o}\n")).unwrap();
        p.display().to_string()
    };
    let range = walker_prove::models::gomes_ruina::params::CERTIFY_ORDERS;
    for o in [*range.start(), 20, *range.end()] {
        let o_out = run(&["certify", &with_order(o)]);
        assert_eq!(
            o_out.status.code(),
            Some(0),
            "order {o}: {}",
            String::from_utf8_lossy(&o_out.stdout)
        );
    }
    for o in [4, range.start() - 1, range.end() + 1, 40, 60] {
        let o_out = run(&["certify", &with_order(o)]);
        let err = String::from_utf8_lossy(&o_out.stderr);
        assert_eq!(o_out.status.code(), Some(2), "order {o}: {err}");
        assert!(
            err.contains("certify.order") && err.contains("line"),
            "{err}"
        );
    }
}

/// Issue 10, hole 6: a threshold written as a decimal enters a proof as the decimal, not as its
/// nearest double (the double nearest 0.6 lies below 0.6).
#[test]
fn thresholds_enclose_the_decimal_written() {
    use walker_prove::arith::interval::Interval;
    let real = Interval::from_decimal("0.6").unwrap();
    assert!(!real.subset(Interval::point(0.6)), "0.6 is not a double");
    assert!(real.subset(Interval::of_shortest_decimal(0.6)));
    for x in [0.6, 0.1, 1.0 / 3.0, 1e-300, 2.5, 0.0] {
        let text = format!("{x:e}");
        assert!(Interval::from_decimal(&text)
            .unwrap()
            .subset(Interval::of_shortest_decimal(x)));
        assert!(Interval::of_shortest_decimal(x).contains(x));
    }
}

/// Printed enclosures are rounded outward: the decimals printed contain the interval, at every
/// number of digits, at the ends of the range and next to a decimal.
#[test]
fn printed_enclosures_contain_the_interval() {
    use walker_prove::arith::interval::Interval;
    let mut x = 0x9e37_79b9_7f4a_7c15u64;
    let mut ends = vec![
        0.02152767433608306,
        0.021527833505061638,
        -0.1,
        0.1,
        1.0,
        -1.0,
    ];
    ends.extend([5e-324, -5e-324, f64::MAX, -f64::MAX, 0.0, 9.9999999999e-3]);
    for _ in 0..2000 {
        x = x
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let v = f64::from_bits(x >> 1);
        if v.is_finite() {
            ends.push(if x & 1 == 0 { v } else { -v });
        }
    }
    for w in ends.windows(2) {
        let iv = Interval::new(w[0].min(w[1]), w[0].max(w[1])).unwrap();
        for digits in [1, 3, 10, 17] {
            let (lo, hi) = iv.outward_decimals(digits);
            let printed = Interval::from_decimal(&lo)
                .unwrap()
                .hull(Interval::from_decimal(&hi).unwrap());
            assert!(iv.subset(printed), "{iv} ⊄ [{lo}, {hi}] at {digits} digits");
        }
    }
}
