//! The perturbation studies and the stability verdict: the instability, the square-root law
//! over at least three decades in each of the four directions, the jump, and the `perturb` and
//! `stability` commands (with the certified part).

use std::process::Command;
use walker_prove::flow::taylor::WalkerSeries;
use walker_prove::models::gomes_ruina::params::ParamFile;
use walker_prove::prove::stability::{self as st, Direction, Gait, Verdict};
use walker_prove::studies::hybrid::HybridSettings;

const PARAMS: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/proofs/gomes-ruina-2005/params.toml"
);

fn gait() -> (WalkerSeries, Gait) {
    let pf = ParamFile::read(PARAMS).unwrap();
    let ws = WalkerSeries::new();
    let g = Gait::find(&pf, &ws).unwrap();
    (ws, g)
}

#[test]
fn the_gaits_touchdown_data_match_the_independent_study() {
    let (ws, g) = gait();
    let fo = st::first_order(&ws, &g);
    // h(s) ≈ 0.2395 s² − 10.18 s³; α ≈ (−5.55, 0.479).
    assert!((fo.quadratic - 0.2395).abs() < 5e-4, "{}", fo.quadratic);
    assert!((fo.cubic + 10.18).abs() < 0.02, "{}", fo.cubic);
    assert!((fo.cubic_return_estimate.abs() - 0.0235).abs() < 5e-4);
    assert!(
        (fo.acceleration[0] + 5.547).abs() < 5e-3 && (fo.acceleration[1] - 0.4789).abs() < 1e-3
    );
    assert!(fo.foot_velocity[0].hypot(fo.foot_velocity[1]) < 1e-10);
    // c0 (magnitudes): 0.67 torso rate, 8.1 half angle, about 6.3–6.5 for leg rates; all
    // four cross on δ < 0 with these sign conventions.
    let c0 = fo.c0.map(f64::abs);
    assert!((c0[0] - 0.6735).abs() < 0.01, "{c0:?}");
    assert!((c0[1] - 8.07).abs() < 0.1, "{c0:?}");
    assert!(
        c0[2] > 6.0 && c0[2] < 7.0 && c0[3] > 6.0 && c0[3] < 7.0,
        "{c0:?}"
    );
    assert!(fo.c0.iter().all(|c| *c < 0.0));
    // k = |α| √(|c0|/A): 9.3 and 32.
    assert!((fo.k_predicted[0] - 9.34).abs() < 0.05 && (fo.k_predicted[1] - 32.3).abs() < 0.3);
}

#[test]
fn perturb_reproduces_the_instability_and_the_square_root_law() {
    let (ws, g) = gait();
    let fo = st::first_order(&ws, &g);
    let hs = HybridSettings::default();
    let sizes: Vec<f64> = (7..=11).map(|k| 10f64.powi(-k)).collect();
    let t = std::time::Instant::now();
    let runs = st::sweep(&ws, &g, &Direction::ALL, &sizes, 6, &hs);
    assert!(t.elapsed().as_secs_f64() < 10.0);
    let ev = st::evidence(&runs);
    // Every perturbation, both sides, every direction, falls within a few collisions.
    assert_eq!(ev.fell, runs.len(), "{ev:?}");
    assert!(
        ev.collisions_before_fall[0] >= 1 && ev.collisions_before_fall[1] <= 4,
        "{ev:?}"
    );
    assert_eq!(ev.grew, runs.len());
    assert!(ev.energy_drift_max < 1e-12);
    assert_eq!(st::numerical_verdict(&ev, &runs), Verdict::Unstable);
    let (laws, jumps) = st::fit(&runs, &g, &fo, 1e-7);
    assert_eq!(laws.len(), 4);
    for l in &laws {
        assert!(l.decades >= 3.0, "{l:?}");
        assert!((l.exponent - 0.5).abs() < 0.01, "{l:?}");
        assert!((l.k / l.k_predicted - 1.0).abs() < 0.02, "{l:?}");
        assert!((l.energy_exponent - 1.0).abs() < 0.02, "{l:?}");
        assert_eq!(l.crossing_side, -1.0);
    }
    let k = |d: Direction| laws.iter().find(|l| l.direction == d).unwrap().k;
    assert!((k(Direction::TorsoRate) - 9.3).abs() < 0.2);
    assert!((k(Direction::HalfPhi) - 32.0).abs() < 0.6);
    // The other side: the foot clears the tangency, lands ~0.0215 later at ~0.117, losing
    // ~5.8e-3, and the deviation jumps to ~0.16.
    assert_eq!(jumps.len(), 4);
    for j in &jumps {
        assert!(j.delta > 0.0);
        assert!((j.landing_delay - 0.02153).abs() < 2e-4, "{j:?}");
        assert!((j.impact_speed - 0.117).abs() < 2e-3, "{j:?}");
        assert!((j.energy_lost - 5.76e-3).abs() < 1e-4, "{j:?}");
        assert!(j.deviation > 0.15, "{j:?}");
    }
}

#[test]
fn the_smooth_monodromy_is_reported_for_what_it_is() {
    let (ws, g) = gait();
    let m = st::monodromy(&ws, &g);
    // Reversibility pairs the eigenvalues as λ, 1/λ (and conjugates on the unit circle).
    let prod: f64 = m.eigenvalues.iter().map(|e| e[0].hypot(e[1])).product();
    assert!((prod - 1.0).abs() < 1e-6, "{:?}", m.eigenvalues);
    assert!(m.spectral_radius > 1.0);
    assert!(m.note.contains("not the step-to-step map"));
}

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_walker-prove"))
}

#[test]
fn perturb_command_json_and_svg() {
    let dir = std::env::temp_dir().join(format!("walker-perturb-{}", std::process::id()));
    let out = bin()
        .args([
            "perturb",
            PARAMS,
            "--size",
            "-1e-8",
            "--direction",
            "half_phi",
        ])
        .args(["--steps", "5", "--json", "-o"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let run = &v["runs"][0];
    assert_eq!(run["direction"], "half_phi");
    assert_eq!(run["fell"], true);
    let first = &run["steps"][0];
    let speed = first["impact_speed"].as_f64().unwrap();
    assert!((speed / 1e-4 - 32.0).abs() < 1.0, "{speed}");
    assert!(first["energy_lost"].as_f64().unwrap() > 0.0);
    assert!(first["deviation"].as_f64().unwrap() > 1e-8);
    let svg = std::fs::read_to_string(dir.join("perturb.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("deviation"));
    let _ = std::fs::remove_dir_all(&dir);
    // Bad input: exit code 2, no panic.
    for args in [
        vec!["perturb", PARAMS],
        vec![
            "perturb",
            PARAMS,
            "--size",
            "0.5",
            "--direction",
            "half_phi",
        ],
        vec![
            "perturb",
            PARAMS,
            "--size",
            "1e-3",
            "--direction",
            "nowhere",
        ],
        vec!["perturb", PARAMS, "--sweep", "--steps", "0"],
        vec!["stability", "/nonexistent.toml"],
    ] {
        let o = bin().args(&args).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
    }
}

#[test]
fn stability_command_states_a_certified_verdict() {
    let out = bin()
        .args(["stability", PARAMS, "--json", "--steps", "6"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["verdict"], "unstable");
    assert_eq!(v["verdict_basis"], "certified");
    assert_eq!(v["touchdown_tangential"], "certified");
    let laws = v["sqrt_law"].as_array().unwrap();
    let names: Vec<&str> = laws
        .iter()
        .map(|l| l["direction"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        ["torso_rate", "half_phi", "leg_rates", "stance_rate"]
    );
    for l in laws {
        let k = l["k"].as_f64().unwrap();
        let e = l["exponent"].as_f64().unwrap();
        assert!((e - 0.5).abs() < 0.01);
        // The fitted k lies near the certified enclosure of the predicted k.
        let ck = &l["certified"]["k"];
        let (lo, hi) = (ck[0].as_f64().unwrap(), ck[1].as_f64().unwrap());
        assert!(lo > 0.0 && lo <= hi && (k / lo - 1.0).abs() < 0.02, "{l}");
        let c0 = &l["certified"]["c0"];
        assert!(c0[1].as_f64().unwrap() < 0.0, "c0 certainly negative: {l}");
        // The numerical c0 lies in the certified enclosure.
        let c = l["c0"].as_f64().unwrap();
        assert!(
            c0[0].as_f64().unwrap() <= c && c <= c0[1].as_f64().unwrap(),
            "{l}"
        );
    }
    let c = &v["certified"];
    assert_eq!(c["first_touchdown"], "proved");
    assert_eq!(c["instability"], true);
    let a = &c["quadratic_coefficient"];
    assert!(a[0].as_f64().unwrap() > 0.2394 && a[1].as_f64().unwrap() < 0.2396);
    assert!(c["jump"]["deviation_lower_bound"].as_f64().unwrap() > 0.15);
    let sj = &c["jump"]["landing_delay"];
    assert!(sj[0].as_f64().unwrap() > 0.0215 && sj[1].as_f64().unwrap() < 0.0216);
    // Every statement is labelled.
    for s in v["statements"].as_array().unwrap() {
        let l = s["label"].as_str().unwrap();
        assert!(l == "certified" || l == "numerical");
    }
    assert!(v["statements"]
        .as_array()
        .unwrap()
        .iter()
        .any(|s| s["label"] == "certified"
            && s["claim"].as_str().unwrap().contains("not Lyapunov stable")));
}
