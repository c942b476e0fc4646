//! The default (Taylor) search on the paper's case against the high-precision reference values
//! of `MODEL.md` (260-bit Taylor, confirmed by a second method) and the published digits.

// The reference digits are kept as written in MODEL.md, beyond double precision.

use walker_prove::flow::taylor::WalkerSeries;
use walker_prove::models::gomes_ruina as model;
use walker_prove::models::gomes_ruina::params::ParamFile;
use walker_prove::studies::search::{self, TaylorControl};

const A_REF: f64 = 0.716_749_728_386_294_005_15;
const W_REF: f64 = -7.431_206_019_534_280_668_9;
const T_STAR_REF: f64 = 1.310_537_355_072_295_275_9;
const MID_RATES_REF: [f64; 3] = [
    -2.212_449_056_502_826_8,
    -2.504_663_216_980_683_7,
    9.595_479_450_017_124_6,
];
const LIFT_OFF_REF: f64 = 0.478_913_734_009_567_70;
const ENERGY_REF: f64 = 4.543_004_232_654_946_0;

fn paper_root() -> (walker_prove::models::gomes_ruina::Params<f64>, search::Root) {
    let pf = ParamFile::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/proofs/gomes-ruina-2005/params.toml"
    ))
    .expect("the shipped case parses");
    let p = pf.params_f64();
    let ws = WalkerSeries::new();
    let ctl = TaylorControl::default();
    let root = search::newton(
        pf.guess_f64(),
        pf.search.max_iterations,
        pf.search.tolerance,
        &|aw| search::shooting_map_taylor(&ws, &p, aw, &ctl),
    )
    .expect("Newton converges on the paper's case");
    (p, root)
}

#[test]
fn root_matches_the_reference_digits() {
    let (_, r) = paper_root();
    let [a, w] = r.aw;
    assert!(
        (a - A_REF).abs() < 1e-13,
        "half_phi {a:.17} vs {A_REF:.17}: {:.2e}",
        a - A_REF
    );
    assert!(
        (w - W_REF).abs() < 1e-12,
        "torso_rate {w:.16} vs {W_REF:.16}: {:.2e}",
        w - W_REF
    );
    assert!(
        r.map.h[0].abs().max(r.map.h[1].abs()) < 1e-13,
        "residual {:?}",
        r.map.h
    );
}

#[test]
fn root_matches_the_published_digits() {
    let (_, r) = paper_root();
    assert!((r.aw[0] - 0.716_749_728_386).abs() < 1e-12);
    assert!((r.aw[1] + 7.431_206_019_53).abs() < 1e-11);
}

#[test]
fn half_period_midstance_and_lift_off_match_the_reference() {
    let (p, r) = paper_root();
    let t = r.map.half_period;
    assert!(
        (t - T_STAR_REF).abs() < 1e-12,
        "t* {t:.16}: {:.2e}",
        t - T_STAR_REF
    );
    assert!((2.0 * t - 2.621).abs() < 5e-4, "period {}", 2.0 * t);
    let x = r.map.state;
    assert!(x[0].abs() < 1e-15, "θ1 at the section {}", x[0]);
    for i in 0..3 {
        let d = x[3 + i] - MID_RATES_REF[i];
        assert!(
            d.abs() < 1e-11,
            "midstance rate {i}: {} vs {}: {d:.2e}",
            x[3 + i],
            MID_RATES_REF[i]
        );
    }
    // The paper's rounded midstance rates.
    assert!((x[3] + 2.2).abs() < 0.05 && (x[4] + 2.5).abs() < 0.05);
    let l = model::lift_off_acceleration(&p, r.aw[0], r.aw[1]);
    assert!(
        (l - LIFT_OFF_REF).abs() < 1e-12,
        "lift-off {l:.17}: {:.2e}",
        l - LIFT_OFF_REF
    );
    let e = model::energy(&p, &model::symmetric_initial_state(r.aw[0], r.aw[1]));
    assert!(
        (e - ENERGY_REF).abs() < 1e-12,
        "energy {e:.17}: {:.2e}",
        e - ENERGY_REF
    );
}
