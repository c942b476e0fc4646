//! `certify`, `enclose` and `verify` through the real binary: exit codes (0 certified and
//! admissible, 1 a negative answer with its reason, 2 bad input), the JSON fields, and the
//! numbers checked against the independent reference values of MODEL.md.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use walker_prove::arith::interval::Interval as I;

const PAPER: &str = include_str!("../../proofs/gomes-ruina-2005/params.toml");
const PAPER_PATH: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/proofs/gomes-ruina-2005/params.toml"
);

/// MODEL.md, "Facts about the published gait": a 260-bit Taylor computation confirmed by a
/// second method.
const REF_A: &str = "0.71674972838629400515";
const REF_W: &str = "-7.4312060195342806689";
const REF_T: &str = "1.3105373550722952759";
const REF_LIFT_OFF: &str = "0.47891373400956770";
const REF_RATES: [&str; 3] = [
    "-2.2124490565028268",
    "-2.5046632169806837",
    "9.5954794500171246",
];

/// CAPD 6.1 on this problem: H at a point to widths 8e-13 and 4.6e-12; a unique root in a box
/// of radius 3.4e-11.
const CAPD_H_WIDTHS: [f64; 2] = [8e-13, 4.6e-12];
const CAPD_RADIUS: f64 = 3.4e-11;

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_walker-prove"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn code(o: &Output) -> i32 {
    o.status.code().expect("exited normally")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn json(o: &Output) -> Value {
    let s = String::from_utf8_lossy(&o.stdout);
    serde_json::from_str(s.trim())
        .unwrap_or_else(|e| panic!("stdout is one JSON object ({e}): {s}"))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "walker-prove-certify-cli-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

fn dec(s: &str) -> I {
    I::from_decimal(s).unwrap()
}

/// A JSON `[lo, hi]` as an interval, widened by one ulp on each side in case the JSON reader
/// rounds a decimal to a neighbouring double (the writer prints round-trip decimals).
fn interval(v: &Value) -> I {
    let a = v.as_array().unwrap_or_else(|| panic!("[lo, hi], got {v}"));
    assert_eq!(a.len(), 2, "[lo, hi], got {v}");
    let (lo, hi) = (a[0].as_f64().unwrap(), a[1].as_f64().unwrap());
    assert!(lo <= hi, "[lo, hi] with lo ≤ hi, got {v}");
    I::new(lo.next_down(), hi.next_up()).unwrap()
}

/// The same, without widening: for checks that the claimed interval is *narrow*.
fn interval_exact(v: &Value) -> I {
    let a = v.as_array().unwrap();
    I::new(a[0].as_f64().unwrap(), a[1].as_f64().unwrap()).unwrap()
}

fn paper_with(replacements: &[(&str, &str)]) -> String {
    let mut t = PAPER.to_string();
    for (from, to) in replacements {
        assert_eq!(t.matches(from).count(), 1, "`{from}` occurs once");
        t = t.replace(from, to);
    }
    t
}

/// The stance normal force at midstance (θ1 = θ2 = ψ = 0), MODEL.md's closed form in units
/// `m_l = l_l = g = 1`: `F_y = W − (2 − p_l + m_t) θ̇1² + p_l θ̇2² − m_t p_t θ̇3²`, from the
/// reference rates.
fn midstance_normal_force() -> I {
    let r = REF_RATES.map(|s| dec(s).inflate(1e-15, 0.0));
    let (pl, mt, pt) = (dec("0.5"), dec("0.7"), dec("0.3"));
    let w = dec("2") + mt;
    w - (dec("2") - pl + mt) * r[0].sqr() + pl * r[1].sqr() - mt * pt * r[2].sqr()
}

#[test]
fn certify_the_paper() {
    let d = scratch("paper");
    let cert = d.join("cert.json").display().to_string();
    let o = run(&["certify", PAPER_PATH, "--json", "-o", &cert]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let j = json(&o);
    assert_eq!(j["certified"], true);
    assert_eq!(j["admissible"], "holds");
    assert_eq!(j["unilateral"], "violated");

    // The box holds the true root, and is at least as tight as CAPD's.
    let b = [interval(&j["box"][0]), interval(&j["box"][1])];
    let root = [dec(REF_A), dec(REF_W)];
    for i in 0..2 {
        assert!(
            root[i].subset(b[i]),
            "the reference root {} ∉ box {}",
            root[i],
            b[i]
        );
        let r = interval_exact(&j["box"][i]).rad();
        assert!(
            r > 0.0 && r <= CAPD_RADIUS,
            "box radius {r:e} > CAPD's {CAPD_RADIUS:e}"
        );
    }
    // K(X) ⊂ int X, as claimed.
    let k = [
        interval_exact(&j["krawczyk_image"][0]),
        interval_exact(&j["krawczyk_image"][1]),
    ];
    for i in 0..2 {
        assert!(
            k[i].interior(interval_exact(&j["box"][i])),
            "K(X) = {} not inside X",
            k[i]
        );
    }
    // The isolating box holds the tight box.
    let iso = [
        interval(&j["isolating_box"][0]),
        interval(&j["isolating_box"][1]),
    ];
    for i in 0..2 {
        assert!(
            b[i].subset(iso[i]) && iso[i].wid() > b[i].wid(),
            "isolating {} vs box {}",
            iso[i],
            b[i]
        );
    }

    let half = interval(&j["half_period"]);
    assert!(dec(REF_T).subset(half), "t* {} ∉ {half}", REF_T);
    assert!(half.wid() < 1e-9, "half period {half}");
    let period = interval(&j["period"]);
    assert!((dec(REF_T) * dec("2")).subset(period));
    let lift = interval(&j["lift_off_acceleration"]);
    assert!(
        dec(REF_LIFT_OFF).subset(lift),
        "lift-off {REF_LIFT_OFF} ∉ {lift}"
    );
    assert!(lift.is_certainly_positive() && lift.wid() < 1e-6);
    let rate = interval(&j["transversal_rate"]);
    assert!(rate.is_certainly_negative());
    assert!(
        dec(REF_RATES[0]).inflate(1e-15, 0.0).subset(rate),
        "θ̇1 at midstance ∉ {rate}"
    );

    // The normal force's minimum is at midstance (about −24.27): the pair encloses it.
    let f = j["stance_normal_force_min"].as_array().unwrap();
    let (lo, hi) = (f[0].as_f64().unwrap(), f[1].as_f64().unwrap());
    let fm = midstance_normal_force();
    assert!(fm.inf() > -24.28 && fm.sup() < -24.26, "{fm}");
    assert!(
        lo <= fm.inf() && fm.sup() <= hi.next_up(),
        "[{lo}, {hi}] does not enclose {fm}"
    );
    assert!(hi < 0.0, "the ground must pull: {hi}");
    assert!(j["pull"]["force"][1].as_f64().unwrap() < 0.0);

    // The certificate it wrote verifies.
    let o = run(&["verify", &cert]);
    assert_eq!(
        code(&o),
        0,
        "{}\n{}",
        String::from_utf8_lossy(&o.stdout),
        stderr(&o)
    );
    let o = run(&["verify", &cert, "--json"]);
    assert_eq!(code(&o), 0);
    assert_eq!(json(&o)["holds"], true);

    // Tampered: a narrowed half period fails with exit 1 and names the claim.
    let mut c: Value = serde_json::from_str(&std::fs::read_to_string(&cert).unwrap()).unwrap();
    let hp = &c["claims"]["half_period"];
    let (lo, hi): (f64, f64) = (
        hp[0].as_str().unwrap().parse().unwrap(),
        hp[1].as_str().unwrap().parse().unwrap(),
    );
    c["claims"]["half_period"] = serde_json::json!([
        format!("{:?}", lo + 0.25 * (hi - lo)),
        format!("{:?}", hi - 0.25 * (hi - lo))
    ]);
    let bad = write(
        &d,
        "tampered.json",
        &serde_json::to_string_pretty(&c).unwrap(),
    );
    let o = run(&["verify", &bad]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("FAILS") && out.contains("half period"),
        "{out}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn certify_requiring_unilateral_contact_exits_1() {
    let o = run(&["certify", PAPER_PATH, "--require", "unilateral"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(
        stderr(&o).to_lowercase().contains("unilateral"),
        "{}",
        stderr(&o)
    );
    // The theorem itself is still printed.
    assert!(String::from_utf8_lossy(&o.stdout).contains("THEOREM"));
}

#[test]
fn certify_a_root_whose_gait_is_not_admissible_exits_1() {
    // Spring 4 (found by continuation in the spring with `walker-prove search`): a root exists,
    // but the new swing foot would accelerate down through the floor at lift-off.
    let d = scratch("non-admissible");
    let f = write(
        &d,
        "spring4.toml",
        &paper_with(&[
            ("spring = 1.5 ", "spring = 4 "),
            ("half_phi = 0.716749728386", "half_phi = 0.79308"),
            ("torso_rate = -7.43120601953", "torso_rate = -10.54"),
        ]),
    );
    let o = run(&["certify", &f, "--json"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let j = json(&o);
    assert_eq!(j["certified"], true, "the root is proved");
    assert_eq!(
        j["admissible"], "violated",
        "a proved failure, not an undecided one"
    );
    let lift = interval_exact(&j["lift_off_acceleration"]);
    assert!(lift.is_certainly_negative(), "lift-off {lift}");
    let e = stderr(&o).to_lowercase();
    assert!(
        e.contains("root exists") && e.contains("not admissible"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn certify_without_a_root_exits_1_with_the_reason() {
    let d = scratch("no-root");
    // No torso spin: the walker falls and never reaches the section.
    let f = write(
        &d,
        "still.toml",
        &paper_with(&[("torso_rate = -7.43120601953", "torso_rate = 0")]),
    );
    let o = run(&["certify", &f, "--json"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let j = json(&o);
    assert_eq!(j["certified"], false);
    assert_eq!(
        j["admissible"], "undecided",
        "nothing is proved about a gait with no root"
    );
    let reason = j["reason"].as_str().expect("a reason");
    assert!(reason.contains("section"), "{reason}");
    assert!(stderr(&o).contains("NOT certified"), "{}", stderr(&o));
    // A weak spring: no gait near the guess either.
    let f = write(
        &d,
        "weak.toml",
        &paper_with(&[
            ("spring = 1.5 ", "spring = 0.5 "),
            ("half_phi = 0.716749728386", "half_phi = 0.19"),
            ("torso_rate = -7.43120601953", "torso_rate = -1.73"),
        ]),
    );
    let o = run(&["certify", &f]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(stderr(&o).contains("NOT certified"), "{}", stderr(&o));
    // Enclosing toward an unreachable section is a negative answer too.
    let o = run(&[
        "enclose",
        &d.join("still.toml").display().to_string(),
        "--json",
    ]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let j = json(&o);
    assert_eq!(j["enclosed"], false);
    assert!(!j["reason"].as_str().unwrap().is_empty());
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bad_input_exits_2() {
    let d = scratch("bad-input");
    let missing = d.join("missing.toml").display().to_string();
    let malformed = write(&d, "malformed.toml", "[model\nspring = 1.5");
    let negative = write(
        &d,
        "negative.toml",
        &paper_with(&[("torso_mass = 0.7\n", "torso_mass = -0.7\n")]),
    );
    let cases: Vec<Vec<&str>> = vec![
        vec!["certify", &missing],
        vec!["certify", &malformed],
        vec!["certify", &negative, "--json"],
        vec!["certify", PAPER_PATH, "--precision", "20"],
        vec!["certify", PAPER_PATH, "--order", "2"],
        vec!["certify", PAPER_PATH, "--require", "nothing"],
        vec!["enclose", &missing],
        vec!["enclose", PAPER_PATH, "--radius", "-1"],
        vec!["enclose", PAPER_PATH, "--order", "100"],
        // Above the Taylor order a Jacobian order is refused, not clamped to it.
        vec!["enclose", PAPER_PATH, "--jacobian-order", "21"],
        vec![
            "enclose",
            PAPER_PATH,
            "--order",
            "12",
            "--jacobian-order",
            "13",
        ],
        vec!["verify", &missing],
        vec!["verify", &malformed],
    ];
    for args in cases {
        let o = run(&args);
        assert_eq!(code(&o), 2, "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).trim().is_empty(), "{args:?}: an error message");
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn enclose_at_the_point_beats_capd() {
    let o = run(&["enclose", PAPER_PATH, "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let j = json(&o);
    assert_eq!(j["enclosed"], true);
    for i in 0..2 {
        let h = interval_exact(&j["h"][i]);
        assert!(
            h.wid() > 0.0 && h.wid() <= CAPD_H_WIDTHS[i],
            "H[{i}] = {h}: width {:e}",
            h.wid()
        );
        // The guess is within about 1e-12 of the root, so H there is tiny.
        assert!(h.mag() < 1e-10, "H[{i}] = {h}");
    }
    let t = interval_exact(&j["half_period"]);
    assert!(t.wid() > 0.0 && t.wid() < 1e-11, "{t}");
    // Within ∇τ·(guess − root) ≈ 1e-11 of the root's t*.
    assert!(dec(REF_T).inflate(1e-10, 0.0).intersect(t).is_some(), "{t}");
    assert!(
        j.get("contraction").is_none() || j["contraction"].is_null(),
        "no contraction for a point"
    );
    assert!(j["steps"].as_u64().unwrap() > 0 && j["order"].as_u64().unwrap() >= 4);
}

#[test]
fn enclose_over_a_box_contracts() {
    let o = run(&["enclose", PAPER_PATH, "--json", "--radius", "1e-10"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let j = json(&o);
    let c = j["contraction"]
        .as_f64()
        .expect("contraction present for R > 0");
    assert!(c > 0.0 && c < 1.0, "‖I − C·DH(X)‖∞ = {c}");
    // The root lies within 1e-10 of the guess, so H over the box contains 0.
    for i in 0..2 {
        let h = interval(&j["h"][i]);
        assert!(h.contains(0.0), "H[{i}] = {h}");
        assert!(h.wid() < 1e-8, "H[{i}] = {h}");
    }
    let dh = &j["dh"];
    // DH ≈ [[1.28, 0.085], [14.76, 1.196]] (determinant ≈ 0.278, MODEL.md).
    let e = |i: usize, k: usize| interval(&dh[i][k]);
    let det = e(0, 0) * e(1, 1) - e(0, 1) * e(1, 0);
    assert!(det.inf() > 0.27 && det.sup() < 0.29, "det DH = {det}");
    let t = interval(&j["half_period"]);
    assert!(dec(REF_T).subset(t), "t* ∉ {t}");
}
