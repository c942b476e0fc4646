//! The extended-precision point enclosure of H(m) (`src/enclose_mp.rs`) and the proof of the
//! paper's twelve published digits with `certify --precision 128`.

use num_traits::Zero;
use std::process::Command;
use std::sync::OnceLock;
use walker_prove::arith::interval::Interval as I;
use walker_prove::arith::mp_interval::{with_precision, MpInterval};
use walker_prove::flow::dynamics::Explicit;
use walker_prove::flow::enclose::{EncloseSettings, FlowEncloser};
use walker_prove::flow::enclose_mp::{
    enclose_point_mp, mp_to_interval, params_mp, MpEncloser, MpSettings,
};
use walker_prove::flow::taylor::Rec;
use walker_prove::models::gomes_ruina::params::ParamFile;
use walker_prove::prove::certificate::{self, Certificate};
use walker_prove::prove::certify::{self, BoxPolicy, Certification};
use walker_prove::prove::krawczyk::KrawczykOutcome;

const PARAMS: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/proofs/gomes-ruina-2005/params.toml"
);

/// The reference root of MODEL.md (260-bit Taylor, confirmed by a second method).
const A_REF: &str = "0.71674972838629400515";
const W_REF: &str = "-7.4312060195342806689";

/// A double near the root (the f64 search's result), where H(m) is of the order of 1e-16.
const M: [f64; 2] = [0.7167497283862961, -7.431206019534307];

fn paper() -> ParamFile {
    ParamFile::read(PARAMS).expect("the shipped case parses")
}

/// One 128-bit certification, shared by the tests that inspect it.
fn certified_128() -> &'static (ParamFile, Certification) {
    static RUN: OnceLock<(ParamFile, Certification)> = OnceLock::new();
    RUN.get_or_init(|| {
        let pf = paper();
        let settings = certify::settings_from(&pf);
        let mp = certify::mp_settings_for(&pf, 128).expect("128 bits is extended precision");
        let run = certify::certify_with(
            &pf,
            &settings,
            &BoxPolicy::default(),
            Some(&mp),
            &mut |_, _| {},
        )
        .expect("the certifier runs to the end");
        (pf, run)
    })
}

fn tight_box(run: &Certification) -> [I; 2] {
    match &run.tight {
        KrawczykOutcome::Unique { x, .. }
        | KrawczykOutcome::NoZero { x, .. }
        | KrawczykOutcome::Inconclusive { x, .. } => *x,
    }
}

#[test]
fn h_at_a_point_in_128_bits_is_inside_the_double_enclosure_and_far_narrower() {
    let pf = paper();
    let params = pf.params_interval();
    let pm = params_mp(&pf, 128);
    let settings = MpSettings::for_precision(128);
    let e = enclose_point_mp(&params, &pm, M, &settings, |_| {}).expect("encloses");
    let f = FlowEncloser::new(&params, EncloseSettings::default())
        .enclose_map(I::point(M[0]), I::point(M[1]), false, |_| {})
        .expect("encloses in double");
    let h = e.h_f64();
    for (i, hi) in h.iter().enumerate() {
        assert!(
            hi.subset(f.h[i]),
            "H[{i}]: {} not inside the double enclosure {}",
            e.h[i],
            f.h[i]
        );
        let w = e.h[i].width_f64();
        assert!(w < 1e-24, "H[{i}] width {w:e} at 128 bits");
        assert!(
            w < 1e-10 * f.h[i].wid(),
            "not far narrower: {w:e} vs {:e}",
            f.h[i].wid()
        );
    }
    let t = e.crossing_time_f64();
    assert!(
        t.subset(f.crossing_time),
        "crossing time {t} vs {}",
        f.crossing_time
    );
    assert!(e.crossing_time.width_f64() < 1e-24);
    // Energy is conserved, and both enclosures are tight.
    let (e0, e1) = (
        e.energy_initial.clone().unwrap(),
        e.energy_at_section.clone().unwrap(),
    );
    assert!(e0.intersect(&e1).is_some(), "energy {e0} vs {e1}");
    assert!(e1.width_f64() < 1e-24, "energy at the section {e1}");
    assert_eq!(e.order, settings.order);
    assert_eq!(e.bits, 128);
}

#[test]
fn more_bits_give_a_nested_and_narrower_enclosure() {
    let pf = paper();
    let params = pf.params_interval();
    let s96 = MpSettings::for_precision(96);
    let s160 = MpSettings::for_precision(160);
    let e96 = enclose_point_mp(&params, &params_mp(&pf, 96), M, &s96, |_| {}).expect("96 bits");
    let e160 = enclose_point_mp(&params, &params_mp(&pf, 160), M, &s160, |_| {}).expect("160 bits");
    for i in 0..2 {
        // Both enclose the same number: they must intersect, and the finer one is far narrower.
        assert!(
            e96.h[i].intersect(&e160.h[i]).is_some(),
            "{} vs {}",
            e96.h[i],
            e160.h[i]
        );
        assert!(e160.h[i].width_f64() < 1e-6 * e96.h[i].width_f64());
    }
}

#[test]
fn harmonic_oscillator_crossing_time_is_pi_over_two() {
    // x0' = x1, x1' = −x0 from (1, 0): x0 = cos t first vanishes at t = π/2, with x1 = −1 there;
    // x2 = 1/2 is constant.
    let sho = Explicit::new(|_p, x: &[Rec]| {
        let z = Rec::zero();
        [x[1], -x[0], z, z, z, z]
    });
    let pf = paper();
    let params = pf.params_interval();
    let pm = params_mp(&pf, 128);
    let enc = MpEncloser::with_dynamics(sho, &params, &pm, MpSettings::for_precision(128));
    let one = |v: f64| MpInterval::from_f64_interval(v, v);
    let x0 = [one(1.0), one(0.0), one(0.5), one(0.0), one(0.0), one(0.0)];
    let e = enc
        .enclose_section(&x0, |_| {})
        .expect("reaches the section");
    with_precision(128, || {
        let half_pi = MpInterval::pi() * one(0.5);
        assert!(
            half_pi.subset(&e.crossing_time),
            "τ ∈ {} should contain π/2",
            e.crossing_time
        );
    });
    assert!(e.crossing_time.width_f64() < 1e-28, "{}", e.crossing_time);
    assert!(
        e.h[0].contains_f64(-1.0) && e.h[0].width_f64() < 1e-28,
        "{}",
        e.h[0]
    );
    assert!(e.h[1].contains_f64(0.5), "{}", e.h[1]);
}

#[test]
fn the_twelve_published_digits_are_proved_at_128_bits() {
    let (_, run) = certified_128();
    assert!(run.certified(), "{:?}", run.tight);
    assert!(run.conditions.admissible());
    assert_eq!(run.precision, 128);
    assert_eq!(
        run.digits.inside,
        [true, true],
        "rounding intervals {:?}",
        run.digits.intervals
    );
    let x = tight_box(run);
    // The true root lies 2.1e-13 and 7.2e-13 from the rounding intervals' edges: the box is
    // far tighter than that.
    assert!(
        x[0].rad() < 1e-14 && x[1].rad() < 1e-13,
        "radii {:e}, {:e}",
        x[0].rad(),
        x[1].rad()
    );
    let h = run.h_m_mp.as_ref().expect("extended precision");
    assert!(h[0].width_f64() < 1e-24 && h[1].width_f64() < 1e-24);
}

#[test]
fn the_128_bit_box_contains_the_reference_root() {
    let (_, run) = certified_128();
    let x = tight_box(run);
    with_precision(128, || {
        for (i, text) in [A_REF, W_REF].iter().enumerate() {
            let r = MpInterval::from_decimal(text).unwrap();
            let b = MpInterval::from_f64_interval(x[i].inf(), x[i].sup());
            assert!(r.subset(&b), "the reference {text} is not in {}", x[i]);
        }
    });
    // The half period too (reference t* = 1.3105373550722952759).
    let t = run.conditions.half_period;
    assert!(t.contains(1.310_537_355_072_295_3), "{t}");
    assert!(t.wid() < 1e-14, "{t}");
}

#[test]
fn a_128_bit_certificate_verifies_and_records_its_precision() {
    let (pf, run) = certified_128();
    let cert = Certificate::from_run(pf, run);
    assert_eq!(cert.settings.precision, 128);
    assert_eq!(cert.settings.precision_order, Some(run.point_order));
    assert_eq!(cert.claims.digits_proved, [true, true]);
    let text = serde_json::to_string(&cert).unwrap();
    let back: Certificate = serde_json::from_str(&text).unwrap();
    assert_eq!(back, cert);
    let v = certificate::verify(&back, |_, _| {}).expect("well formed");
    assert!(
        v.all_hold(),
        "{:?}",
        v.checks.iter().filter(|c| !c.holds).collect::<Vec<_>>()
    );
}

#[test]
fn the_tight_box_does_not_verify_in_double_precision() {
    // The same certificate re-checked with the f64 point enclosure: H(m) is then ~1e-12 wide,
    // so the 1e-15 box cannot be proved.
    let (pf, run) = certified_128();
    let mut cert = Certificate::from_run(pf, run);
    cert.settings.precision = 53;
    cert.settings.precision_order = None;
    cert.settings.precision_step_tolerance = None;
    let v = certificate::verify(&cert, |_, _| {}).expect("well formed");
    assert!(!v.all_hold());
}

#[test]
fn h_at_m_in_extended_precision_is_consistent_with_the_double_run() {
    let (_, run) = certified_128();
    let h = run.h_m_mp.as_ref().unwrap();
    for (i, hi) in h.iter().enumerate() {
        assert!(mp_to_interval(hi).subset(run.h_m[i]));
        // m is refined in extended precision, so H(m) is of the order of double rounding.
        assert!(run.h_m[i].mag() < 1e-13, "H(m)[{i}] = {}", run.h_m[i]);
    }
}

#[test]
fn the_steered_128_bit_box_is_a_few_doubles_wide() {
    // The steering Newton step (at 80 bits) brings m to within a double's rounding of the root,
    // and that is what makes the box this tight: from the f64 root itself it is about 20 to 30
    // doubles wide in each unknown.
    let (_, run) = certified_128();
    assert!(run.tight.is_unique());
    for (i, (x, m)) in run.tight.x().iter().zip(run.m).enumerate() {
        let ulp = m.abs().next_up() - m.abs();
        let radius_in_doubles = 0.5 * x.wid() / ulp;
        assert!(
            radius_in_doubles <= 12.0,
            "box[{i}] = {x} is {radius_in_doubles:.1} doubles in radius"
        );
    }
}

fn walker_prove() -> Command {
    Command::new(env!("CARGO_BIN_EXE_walker-prove"))
}

#[test]
fn cli_enclose_and_certify_with_precision() {
    let out = walker_prove()
        .args(["enclose", PARAMS, "--precision", "128", "--json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["precision"], 128);
    for i in 0..2 {
        let w = j["h_width"][i].as_f64().unwrap();
        assert!(w < 1e-24, "width {w:e}");
        let lo = j["h"][i][0].as_f64().unwrap();
        let hi = j["h"][i][1].as_f64().unwrap();
        assert!(lo <= hi);
    }
    let out = walker_prove()
        .args(["certify", PARAMS, "--precision", "128", "--json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["certified"], true);
    assert_eq!(j["admissible"], "holds");
    assert_eq!(j["precision"], 128);
    assert_eq!(j["digits_proved"], serde_json::json!([true, true]));
}

#[test]
fn cli_rejects_unsupported_precisions() {
    for args in [
        vec!["certify", PARAMS, "--precision", "1000"],
        vec!["certify", PARAMS, "--precision", "32"],
        vec!["enclose", PARAMS, "--precision", "128", "--radius", "1e-10"],
        vec!["enclose", PARAMS, "--precision", "40"],
    ] {
        let out = walker_prove().args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
    }
}

/// Figures for the README: `BITS=192 cargo test --release --test extended_precision -- --ignored`.
#[test]
#[ignore]
fn report_widths_and_time() {
    let pf = paper();
    let params = pf.params_interval();
    let bits: u32 = std::env::var("BITS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(128);
    let order: usize = std::env::var("ORDER")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    let s = MpSettings::for_precision(bits).with_order(order);
    let pm = params_mp(&pf, bits);
    let t0 = std::time::Instant::now();
    let e = enclose_point_mp(&params, &pm, M, &s, |_| {}).expect("encloses");
    let dt = t0.elapsed().as_secs_f64();
    for st in &e.steps {
        println!(
            "t {:.5} h {:.4e} spread {:.2e} remainder {:.2e} (at the centre {:.2e})",
            st.t, st.h, st.width, st.remainder, st.remainder_at_centre
        );
    }
    println!(
        "bits {bits} order {} steps {} time {dt:.3} s",
        e.order,
        e.steps.len()
    );
    println!("H = {} × {}; widths {:?}", e.h[0], e.h[1], e.h_width());
}

/// Any model's map in extended precision (`flow::poincare_mp`) against exact values: the harmonic
/// oscillator `x' = y, y' = −x` returns to `x = 0` (upwards) at the same point after exactly
/// `2π`, so at 128 bits the image of `(0, 3/2)` must hold `(0, 3/2)`, and its time `2π`, within
/// about 1e-30; at 192 bits within about 1e-45, inside the 128-bit enclosure.
#[test]
fn a_models_map_in_extended_precision_holds_the_exact_return() {
    use walker_prove::flow::poincare_mp::enclose_mp;
    use walker_prove::models::model_file::ModelFile;
    use walker_prove::prove::model_certificate::map_of;
    let text = r#"
[model]
kind = "ode"
variables = ["x", "y"]
field = ["y", "-x"]
[section]
function = "x"
direction = "increasing"
[guess]
point = [0, 1.5]
"#;
    let file = ModelFile::parse("harmonic.toml", text).expect("parses");
    let tapes = file.tapes();
    let map = map_of(&file, &tapes).expect("a map");
    let run = |bits: u32| {
        with_precision(bits, || {
            let start = [MpInterval::zero(), MpInterval::from_decimal("1.5").unwrap()];
            let image = enclose_mp(&map, &[], &start).expect("encloses");
            let two_pi = MpInterval::pi() + MpInterval::pi();
            (image, start, two_pi)
        })
    };
    let mut previous: Option<Vec<MpInterval>> = None;
    for (bits, tol) in [(128, 1e-29), (192, 1e-44)] {
        let (image, start, two_pi) = run(bits);
        for (k, (got, want)) in image.unknowns.iter().zip(&start).enumerate() {
            assert!(
                want.subset(got) && got.width_f64() < tol,
                "{bits} bits, unknown {k}: {got} does not hold {want} within {tol:e}"
            );
        }
        assert!(
            two_pi.subset(&image.time) && image.time.width_f64() < tol,
            "{bits} bits: time {} against 2π {}",
            image.time,
            two_pi
        );
        if let Some(p) = &previous {
            assert!(
                image
                    .unknowns
                    .iter()
                    .zip(p)
                    .all(|(a, b)| a.intersect(b).is_some() && a.width_f64() < b.width_f64()),
                "more bits: nested and narrower"
            );
        }
        previous = Some(image.unknowns);
    }
}

/// The multiprecision parameters must be the map's: passed in another order, the map refuses.
#[test]
fn a_models_map_in_extended_precision_refuses_other_parameters() {
    use walker_prove::arith::scalar::Scalar;
    use walker_prove::flow::poincare_mp::enclose_mp;
    use walker_prove::models::model_file::ModelFile;
    use walker_prove::prove::model_certificate::map_of;
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/proofs/brusselator/params.toml"
    );
    let file = ModelFile::read(path).expect("parses");
    let tapes = file.tapes();
    let map = map_of(&file, &tapes).expect("a map");
    let start = [
        MpInterval::from_exact(1.0),
        MpInterval::from_exact(4.4688930562),
    ];
    let one = MpInterval::from_exact(1.0);
    let three = MpInterval::from_exact(3.0);
    let right = with_precision(128, || {
        enclose_mp(&map, &[one.clone(), three.clone()], &start)
    });
    assert!(right.is_ok(), "{:?}", right.err());
    let swapped = with_precision(128, || enclose_mp(&map, &[three, one], &start));
    let err = swapped.expect_err("swapped parameters are refused");
    assert!(err.0.contains("not the map's"), "{err}");
}
