//! Soundness on purpose (STYLE.md, "Tests that fit a verification tool", item 5): a box shifted
//! off the root, a perturbed parameter and a wrong certificate must all fail.
//!
//! The tampered certificates are *consistent forgeries* where that matters: the claimed
//! enclosures are widened so that no inclusion check can catch the change, and only the
//! recomputed theorem (`K(X) ⊂ int X`) can. A control shows that the widening alone verifies.

use std::process::Command;
use std::sync::OnceLock;
use walker_prove::arith::interval::Interval as I;
use walker_prove::flow::enclose::{EncloseSettings, FlowEncloser};
use walker_prove::flow::taylor::WalkerSeries;
use walker_prove::models::gomes_ruina::params::ParamFile;
use walker_prove::prove::certificate::{self, Certificate, IText, Verification};
use walker_prove::prove::certify::{self, BoxPolicy, Verdict};
use walker_prove::prove::krawczyk::{self, KrawczykOutcome};
use walker_prove::studies::search::{self, TaylorControl};

const PAPER: &str = include_str!("../../proofs/gomes-ruina-2005/params.toml");
const REF_A: &str = "0.71674972838629400515";
const REF_W: &str = "-7.4312060195342806689";

fn paper() -> ParamFile {
    ParamFile::parse("paper", PAPER).expect("the shipped case parses")
}

fn certificate_of(pf: &ParamFile) -> Certificate {
    let run = certify::certify(
        pf,
        &certify::settings_from(pf),
        &BoxPolicy::default(),
        &mut |_, _| {},
    )
    .expect("certification runs to the end");
    Certificate::from_run(pf, &run)
}

/// A fresh certificate of the paper's gait (computed once per test binary).
fn paper_certificate() -> &'static Certificate {
    static C: OnceLock<Certificate> = OnceLock::new();
    C.get_or_init(|| {
        let c = certificate_of(&paper());
        assert!(
            c.claims.certified && c.claims.admissible == Verdict::Holds,
            "the paper's gait certifies"
        );
        c
    })
}

fn verify(c: &Certificate) -> Verification {
    certificate::verify(c, |_, _| {}).expect("well-formed")
}

fn failing(v: &Verification) -> Vec<String> {
    v.checks
        .iter()
        .filter(|c| !c.holds)
        .map(|c| format!("{}: {}", c.claim, c.detail))
        .collect()
}

/// The verification fails, and every failing check's name mentions one of `keywords`. The
/// statement is regenerated from the tampered claims first, as a forger would do, so that the
/// check that fails is the one about the claim itself.
fn assert_fails_on(c: &Certificate, keywords: &[&str]) -> Verification {
    let v = verify(&c.clone().with_statement());
    let f = failing(&v);
    assert!(
        !v.all_hold() && !f.is_empty(),
        "a tampered certificate verified"
    );
    for fc in &f {
        let l = fc.to_lowercase();
        assert!(
            keywords.iter().any(|k| l.contains(&k.to_lowercase())),
            "unexpected failing check `{fc}` (expected one about {keywords:?}); all failing: {f:?}"
        );
    }
    v
}

/// Each of `keywords` names a failing check.
fn assert_each_fails(v: &Verification, keywords: &[&str]) {
    let f = failing(v);
    for k in keywords {
        assert!(
            f.iter()
                .any(|fc| fc.to_lowercase().contains(&k.to_lowercase())),
            "no failing check about `{k}`; failing: {f:?}"
        );
    }
}

fn num(s: &str) -> f64 {
    s.parse().expect("a number")
}

fn text(x: f64) -> String {
    format!("{x:?}")
}

fn itext(lo: f64, hi: f64) -> IText {
    [text(lo), text(hi)]
}

/// The middle half of a claimed interval.
fn shrink(t: &IText) -> IText {
    let (lo, hi) = (num(&t[0]), num(&t[1]));
    let w = hi - lo;
    assert!(w > 0.0, "a claimed interval of positive width");
    itext(lo + 0.25 * w, hi - 0.25 * w)
}

/// Widen every claimed enclosure so that only the theorem itself can fail: `K(X) ⊆ X` is the
/// weakest image claim compatible with uniqueness.
fn weaken(c: &mut Certificate) {
    let cl = &mut c.claims;
    cl.h_at_m = [itext(-1.0, 1.0), itext(-1.0, 1.0)];
    cl.krawczyk_image = cl.box_.clone();
    if let Some(b) = &cl.isolating_box {
        cl.isolating_krawczyk_image = Some(b.clone());
    }
    cl.half_period = itext(0.0, 100.0);
    cl.lift_off_acceleration = itext(1e-300, 1e3);
    cl.transversal_rate = itext(-1e3, -1e-300);
    cl.stance_normal_force_min = [text(-1e6), text(1e6)];
    if cl.pull_force.is_some() {
        cl.pull_force = Some(itext(-1e6, -1e-300));
        cl.pull_time = Some(itext(0.0, 100.0));
    }
    cl.swing_foot_height_min = [text(-1e6), text(1e6)];
    if cl.scuff_height.is_some() {
        cl.scuff_height = Some(itext(-1e6, -1e-300));
        cl.scuff_time = Some(itext(0.0, 100.0));
    }
}

fn replace_once(haystack: &str, from: &str, to: &str) -> String {
    assert_eq!(haystack.matches(from).count(), 1, "`{from}` occurs once");
    haystack.replace(from, to)
}

// ---------------------------------------------------------------------------------------------
// Krawczyk with the real enclosures
// ---------------------------------------------------------------------------------------------

#[test]
fn krawczyk_refuses_boxes_shifted_off_the_root() {
    let pf = paper();
    let params = pf.params_interval();
    let pmid = pf.params_f64();
    let ws = WalkerSeries::new();
    let map = |aw| search::shooting_map_taylor(&ws, &pmid, aw, &TaylorControl::default());
    let root = search::newton(pf.guess_f64(), 30, 1e-13, &map).expect("f64 root");
    let c = krawczyk::inverse2(root.map.dh.unwrap()).unwrap();
    let enc = FlowEncloser::new(&params, EncloseSettings::default());
    let r = 1e-10;
    let reference = [
        I::from_decimal(REF_A).unwrap(),
        I::from_decimal(REF_W).unwrap(),
    ];
    let outcome = |centre: [f64; 2]| -> (KrawczykOutcome, [I; 2]) {
        let d = I::new(-r, r).unwrap();
        let x = [I::point(centre[0]) + d, I::point(centre[1]) + d];
        let hm = enc
            .enclose_map(I::point(centre[0]), I::point(centre[1]), false, |_| {})
            .expect("point enclosure")
            .h;
        let dh = enc
            .enclose_map(x[0], x[1], true, |_| {})
            .expect("C¹ enclosure")
            .dh
            .unwrap();
        (krawczyk::krawczyk(centre, hm, c, dh, x), x)
    };
    // Control: the box around the root is certified (so the refusals below are not a Krawczyk
    // that never says yes).
    let (at_root, x) = outcome(root.aw);
    assert!(at_root.is_unique(), "{at_root:?}");
    assert!(reference[0].subset(x[0]) && reference[1].subset(x[1]));
    let m = root.aw;
    // Boxes whose edge lies just past the root, by a quarter of K(X)'s radius: K(X) then
    // overlaps X without lying inside it, the case a sloppy inclusion test would accept.
    let k = at_root.k();
    let (ka, kw) = (k[0].rad(), k[1].rad());
    let mut no_zero = 0;
    let mut inconclusive = 0;
    for shift in [
        [r + 0.25 * ka, 0.0],
        [0.0, -(r + 0.25 * kw)],
        [1.5 * r, 0.0],
        [-3.0 * r, 0.0],
        [0.0, 1.5 * r],
        [0.0, -10.0 * r],
        [2.0 * r, -2.0 * r],
    ] {
        let (out, x) = outcome([m[0] + shift[0], m[1] + shift[1]]);
        // The shifted box certainly misses the true root.
        assert!(
            reference[0].intersect(x[0]).is_none() || reference[1].intersect(x[1]).is_none(),
            "the shifted box {x:?} still holds the root"
        );
        assert!(
            !out.is_unique(),
            "a box without the root was certified: {out:?}"
        );
        match out {
            KrawczykOutcome::NoZero { .. } => no_zero += 1,
            KrawczykOutcome::Inconclusive { .. } => inconclusive += 1,
            KrawczykOutcome::Unique { .. } => unreachable!(),
        }
    }
    assert!(no_zero > 0, "no shifted box was proved empty");
    assert!(
        inconclusive > 0,
        "no box just past the root was left undecided"
    );
}

// ---------------------------------------------------------------------------------------------
// Certificates that must verify (controls)
// ---------------------------------------------------------------------------------------------

#[test]
fn untouched_weakened_and_recommented_certificates_verify() {
    let c = paper_certificate();
    let v = verify(c);
    assert!(v.all_hold(), "{:?}", failing(&v));
    assert!(
        v.checks.len() >= 8,
        "verify checks the claims: {:?}",
        v.checks
    );
    // Widening every claimed enclosure keeps a true theorem true.
    let mut weak = c.clone();
    weaken(&mut weak);
    let v = verify(&weak);
    assert!(v.all_hold(), "{:?}", failing(&v));
    // The parameter text is data, not a hash: a comment may change.
    let mut recommented = c.clone();
    recommented.params_text =
        replace_once(&c.params_text, "# each hip spring", "# both hip springs");
    let v = verify(&recommented);
    assert!(v.all_hold(), "{:?}", failing(&v));
}

// ---------------------------------------------------------------------------------------------
// Consistent forgeries: only the recomputation can catch them
// ---------------------------------------------------------------------------------------------

#[test]
fn changed_spring_fails_on_the_recomputation() {
    let mut c = paper_certificate().clone();
    weaken(&mut c);
    c.params_text = replace_once(&c.params_text, "spring = 1.5 ", "spring = 1.5001 ");
    let v = assert_fails_on(&c, &["K(X)", "isolating box: K"]);
    assert_each_fails(&v, &["K(X) ⊂ int X"]);
}

#[test]
fn changed_torso_mass_fails_on_the_recomputation() {
    let mut c = paper_certificate().clone();
    weaken(&mut c);
    c.params_text = replace_once(
        &c.params_text,
        "torso_mass = 0.7\n",
        "torso_mass = 0.7001\n",
    );
    assert_fails_on(&c, &["K(X)", "isolating box: K"]);
}

#[test]
fn shifted_box_fails() {
    let base = paper_certificate();
    // Shift the box and the steering point m together by three widths of the box in torso_rate
    // (still inside dh_box): a genuine Krawczyk test on a box without the root.
    let mut c = base.clone();
    weaken(&mut c);
    let w = &c.claims.box_[1];
    let width = num(&w[1]) - num(&w[0]);
    let d = 3.0 * width;
    c.claims.box_[1] = itext(num(&w[0]) + d, num(&w[1]) + d);
    c.m[1] = text(num(&c.m[1]) + d);
    c.claims.krawczyk_image = c.claims.box_.clone();
    assert_fails_on(&c, &["K(X)"]);
    // The same in half_phi, without moving m (m then lies outside the box).
    let mut c = base.clone();
    weaken(&mut c);
    let a = &c.claims.box_[0];
    let d = 2.0 * (num(&a[1]) - num(&a[0]));
    c.claims.box_[0] = itext(num(&a[0]) - d, num(&a[1]) - d);
    c.claims.krawczyk_image = c.claims.box_.clone();
    assert_fails_on(&c, &["K(X)"]);
}

#[test]
fn box_outside_dh_box_is_a_failed_claim() {
    // A box moved far outside the box over which DH is recomputed: DH cannot serve it, and the
    // verifier says so as a failed claim (exit 1), not as a malformed certificate.
    let mut c = paper_certificate().clone();
    weaken(&mut c);
    let w = &c.claims.box_[1];
    let d = 1e-3;
    c.claims.box_[1] = itext(num(&w[0]) + d, num(&w[1]) + d);
    c.m[1] = text(num(&c.m[1]) + d);
    let v = assert_fails_on(&c, &["inside dh_box", "H(m)"]);
    assert_each_fails(&v, &["inside dh_box"]);
}

// ---------------------------------------------------------------------------------------------
// Narrowed claims and flipped verdicts
// ---------------------------------------------------------------------------------------------

/// Narrow every claimed enclosure at once, component `i` of the two-component ones: each
/// narrowed claim must fail its own check.
fn narrowed(i: usize) -> Certificate {
    let mut c = paper_certificate().clone();
    let cl = &mut c.claims;
    cl.h_at_m[i] = shrink(&cl.h_at_m[i]);
    cl.krawczyk_image[i] = shrink(&cl.krawczyk_image[i]);
    let k = cl
        .isolating_krawczyk_image
        .as_mut()
        .expect("the paper has an isolating box");
    k[i] = shrink(&k[i]);
    if i == 0 {
        cl.half_period = shrink(&cl.half_period);
        cl.lift_off_acceleration = shrink(&cl.lift_off_acceleration);
        cl.transversal_rate = shrink(&cl.transversal_rate);
        // The normal-force pair: raise the claimed lower bound.
        let (lo, hi) = (
            num(&cl.stance_normal_force_min[0]),
            num(&cl.stance_normal_force_min[1]),
        );
        cl.stance_normal_force_min[0] = text(lo + 0.25 * (hi - lo));
    } else {
        // The pull witness: its force and where it acts.
        let f = cl
            .pull_force
            .as_ref()
            .expect("the paper's gait needs a pull");
        cl.pull_force = Some(shrink(f));
        // The normal-force pair: lower the claimed upper bound.
        let (lo, hi) = (
            num(&cl.stance_normal_force_min[0]),
            num(&cl.stance_normal_force_min[1]),
        );
        cl.stance_normal_force_min[1] = text(hi - 0.25 * (hi - lo));
    }
    c
}

#[test]
fn narrowed_claims_fail_first_components() {
    let v = verify(&narrowed(0));
    assert_each_fails(
        &v,
        &[
            "H(m) ⊆ claimed",
            "K(X) ⊆ claimed",
            "isolating box: K ⊆ claimed",
            "half period",
            "lift-off",
            "transversal rate",
            "normal force",
        ],
    );
}

#[test]
fn narrowed_claims_fail_second_components() {
    let v = verify(&narrowed(1));
    assert_each_fails(
        &v,
        &[
            "H(m) ⊆ claimed",
            "K(X) ⊆ claimed",
            "isolating box: K ⊆ claimed",
            "pull",
            "normal force",
        ],
    );
    let mut c = paper_certificate().clone();
    let t = c
        .claims
        .pull_time
        .as_ref()
        .expect("the paper's gait needs a pull");
    c.claims.pull_time = Some(shrink(t));
    assert_fails_on(&c, &["pull"]);
}

#[test]
fn flipped_verdicts_fail() {
    let base = paper_certificate();
    assert_eq!(base.claims.unilateral, Verdict::Violated);
    // The double-precision box is wider than the published digits' rounding intervals.
    assert_eq!(
        base.claims.digits_proved,
        [false, false],
        "double precision cannot prove the digits"
    );
    let mut c = base.clone();
    c.claims.unilateral = Verdict::Holds;
    c.claims.digits_proved = [true, true];
    let v = assert_fails_on(&c, &["unilateral", "rounding interval"]);
    assert_each_fails(
        &v,
        &[
            "unilateral",
            "rounding interval of 0.7",
            "rounding interval of -7.4",
        ],
    );
    let mut c = base.clone();
    c.claims.unilateral = Verdict::Undecided;
    assert_fails_on(&c, &["unilateral"]);
}

#[test]
fn non_admissible_gait_claimed_admissible_fails() {
    // Spring 4: a root exists whose lift-off acceleration is negative.
    let text = PAPER
        .replace("spring = 1.5 ", "spring = 4 ")
        .replace("half_phi = 0.716749728386", "half_phi = 0.79308")
        .replace("torso_rate = -7.43120601953", "torso_rate = -10.54");
    let pf = ParamFile::parse("spring 4", &text).unwrap();
    let honest = certificate_of(&pf);
    assert!(honest.claims.certified && honest.claims.admissible == Verdict::Violated);
    assert!(num(&honest.claims.lift_off_acceleration[1]) < 0.0);
    let v = verify(&honest);
    assert!(
        v.all_hold(),
        "the honest certificate verifies: {:?}",
        failing(&v)
    );
    let mut c = honest.clone();
    c.claims.admissible = Verdict::Holds;
    assert_fails_on(&c, &["paper's conditions"]);
}

// ---------------------------------------------------------------------------------------------
// Unreadable and malformed certificates: exit code 2 through the binary
// ---------------------------------------------------------------------------------------------

fn verify_exit_code(name: &str, contents: Option<&str>) -> (i32, String) {
    let dir = std::env::temp_dir().join(format!("walker-prove-soundness-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    if let Some(t) = contents {
        std::fs::write(&path, t).unwrap();
    }
    let out = Command::new(env!("CARGO_BIN_EXE_walker-prove"))
        .args(["verify", path.to_str().unwrap()])
        .output()
        .expect("the binary runs");
    (
        out.status.code().expect("exited"),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn malformed_certificates_exit_2() {
    let good = serde_json::to_value(paper_certificate()).unwrap();
    let edit = |f: &dyn Fn(&mut serde_json::Value)| -> String {
        let mut v = good.clone();
        f(&mut v);
        serde_json::to_string(&v).unwrap()
    };
    let cases: Vec<(&str, Option<String>)> = vec![
        ("missing.json", None),
        ("empty.json", Some(String::new())),
        ("not-json.json", Some("this is not JSON".into())),
        (
            "truncated.json",
            Some(serde_json::to_string(&good).unwrap()[..200].to_string()),
        ),
        ("object.json", Some("{}".into())),
        (
            "format.json",
            Some(edit(&|v| v["format"] = "something else".into())),
        ),
        (
            "version.json",
            Some(edit(&|v| v["format_version"] = 99.into())),
        ),
        (
            "number.json",
            Some(edit(&|v| v["claims"]["box"][0][0] = "abc".into())),
        ),
        ("nan.json", Some(edit(&|v| v["m"][0] = "NaN".into()))),
        (
            "reversed.json",
            Some(edit(&|v| {
                let lo = v["claims"]["box"][1][0].clone();
                v["claims"]["box"][1][0] = v["claims"]["box"][1][1].clone();
                v["claims"]["box"][1][1] = lo;
            })),
        ),
        (
            "params.json",
            Some(edit(&|v| v["params_text"] = "[model\nspring = ".into())),
        ),
        (
            "param-value.json",
            Some(edit(&|v| {
                let t = v["params_text"]
                    .as_str()
                    .unwrap()
                    .replace("spring = 1.5 ", "spring = -1 ");
                v["params_text"] = t.into();
            })),
        ),
        (
            "order.json",
            Some(edit(&|v| v["settings"]["order"] = 1000.into())),
        ),
        (
            "wrapping.json",
            Some(edit(&|v| v["settings"]["wrapping"] = "spiral".into())),
        ),
        // Orders beyond the Taylor order and other settings out of range: refused, not clamped.
        (
            "jacobian-order.json",
            Some(edit(&|v| v["settings"]["jacobian_order"] = 21.into())),
        ),
        (
            "jacobian-order-zero.json",
            Some(edit(&|v| v["settings"]["jacobian_order"] = 0.into())),
        ),
        (
            "point-jacobian-order.json",
            Some(edit(&|v| v["settings"]["point_jacobian_order"] = 40.into())),
        ),
        (
            "step-tolerance.json",
            Some(edit(&|v| v["settings"]["step_tolerance"] = "2".into())),
        ),
        (
            "t-max.json",
            Some(edit(&|v| v["settings"]["t_max"] = "-1".into())),
        ),
        (
            "max-condition.json",
            Some(edit(&|v| v["settings"]["max_condition"] = "-1".into())),
        ),
        (
            "isolating.json",
            Some(edit(&|v| {
                v["claims"]["isolating_krawczyk_image"] = serde_json::Value::Null
            })),
        ),
    ];
    for (name, contents) in &cases {
        let (code, err) = verify_exit_code(name, contents.as_deref());
        assert_eq!(code, 2, "{name}: exit code {code}, stderr: {err}");
        assert!(!err.trim().is_empty(), "{name}: an error message");
    }
}
