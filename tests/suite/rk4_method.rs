//! The paper's method (fixed-step RK4, Hénon's last step, finite-difference Jacobian) and its
//! convergence: fourth order down to a round-off floor (the paper's Fig. 3).

// The reference digits are kept as written in MODEL.md, beyond double precision.

use walker_prove::models::gomes_ruina::params::ParamFile;
use walker_prove::studies::convergence::{self, ConvergenceSettings};
use walker_prove::studies::search;

const A_REF: f64 = 0.716_749_728_386_294_005_15;
const W_REF: f64 = -7.431_206_019_534_280_668_9;

fn paper() -> ParamFile {
    ParamFile::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/proofs/gomes-ruina-2005/params.toml"
    ))
    .unwrap()
}

#[test]
fn rk4_root_at_h_1e_minus_3_agrees_with_the_reference() {
    let pf = paper();
    let p = pf.params_f64();
    let r = search::newton(pf.guess_f64(), 30, 1e-10, &|aw| {
        search::shooting_map_rk4(&p, aw, 1e-3, 20.0)
    })
    .unwrap();
    let ea = ((r.aw[0] - A_REF) / A_REF).abs();
    let ew = ((r.aw[1] - W_REF) / W_REF).abs();
    // RK4's truncation error at this step is a few 1e-10, relative.
    assert!(ea < 2e-9 && ew < 2e-9, "relative errors {ea:.2e} {ew:.2e}");
    // ... and not far below: the error really is the method's.
    assert!(
        ea > 1e-12 && ew > 1e-12,
        "relative errors {ea:.2e} {ew:.2e}"
    );
}

#[test]
fn convergence_is_fourth_order_then_floors() {
    let pf = paper();
    let settings = ConvergenceSettings {
        log10_h_max: -1.4,
        log10_h_min: -4.8,
        ..ConvergenceSettings::default()
    };
    let s = convergence::study(&pf.params_f64(), pf.guess_f64(), [A_REF, W_REF], &settings);
    assert_eq!(s.points.len(), 18);
    assert!(s.points.iter().all(|q| q.root.is_ok()));
    for w in s.points.windows(2) {
        assert!((w[1].log10_h - w[0].log10_h + 0.2).abs() < 1e-12);
        assert!((w[1].h / w[0].h - 10f64.powf(-0.2)).abs() < 1e-12);
    }
    for c in 0..2 {
        let fit = s.fit[c].expect("a straight-line region");
        assert!(
            (fit.slope - 4.0).abs() < 0.15,
            "coordinate {c}: slope {}",
            fit.slope
        );
        assert!(fit.points >= 8, "coordinate {c}: {} runs", fit.points);
        assert!(
            s.floor[c] < 1e-12 && s.floor[c] > 1e-16,
            "coordinate {c}: floor {:.2e}",
            s.floor[c]
        );
        // The floor sets in between h = 10^-4.4 and 10^-3.6.
        assert!(
            (-4.4..=-3.6).contains(&s.floor_from[c]),
            "floor from {}",
            s.floor_from[c]
        );
    }
    // The paper's two-step estimate tracks the true error in the straight-line region.
    for q in s
        .points
        .iter()
        .filter(|q| q.log10_h <= -1.6 && q.log10_h >= -3.0)
    {
        for c in 0..2 {
            let ratio = q.richardson[c] / q.rel_err[c];
            assert!(
                (0.7..1.4).contains(&ratio),
                "log10 h {}: estimate/true {ratio}",
                q.log10_h
            );
        }
    }
    let csv = s.to_csv();
    assert_eq!(csv.lines().count(), 19);
    assert!(csv.lines().skip(1).all(|l| l.split(',').count() == 11));
}
