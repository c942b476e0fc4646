//! The default search finds roots for nearby parameter sets from the paper's guess, without
//! tuning. Admissibility (lift-off, the normal force) is reported, not assumed.

use walker_prove::flow::taylor::WalkerSeries;
use walker_prove::models::gomes_ruina as model;
use walker_prove::models::gomes_ruina::params::ParamFile;
use walker_prove::studies::search::{self, TaylorControl};

#[test]
fn search_converges_for_springs_in_1_4_to_1_6() {
    let pf = ParamFile::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/proofs/gomes-ruina-2005/params.toml"
    ))
    .unwrap();
    let ws = WalkerSeries::new();
    let ctl = TaylorControl::default();
    let mut previous: Option<[f64; 2]> = None;
    for spring in [1.4, 1.45, 1.5, 1.55, 1.6] {
        let mut p = pf.params_f64();
        p.spring = spring;
        let map = |aw| search::shooting_map_taylor(&ws, &p, aw, &ctl);
        let r = search::newton(pf.guess_f64(), 30, 1e-12, &map)
            .unwrap_or_else(|e| panic!("spring {spring}: {e}"));
        let residual = r.map.h[0].abs().max(r.map.h[1].abs());
        assert!(residual < 1e-12, "spring {spring}: |H| = {residual:.2e}");
        // A genuine zero: re-evaluating the map at the returned root agrees.
        let again = map(r.aw).unwrap();
        assert!(again.h[0].abs().max(again.h[1].abs()) < 1e-12);
        // Transversal first crossing.
        assert!(
            r.map.state[3] < 0.0,
            "spring {spring}: θ̇1 at the section {}",
            r.map.state[3]
        );
        let lift = model::lift_off_acceleration(&p, r.aw[0], r.aw[1]);
        assert!(lift.is_finite());
        let fy0 = model::ground_reaction(&p, &model::symmetric_initial_state(r.aw[0], r.aw[1]))[1];
        eprintln!(
            "spring {spring}: half_phi {:.12}, torso_rate {:.11}, t* {:.9}, |H| {residual:.1e}, \
             lift-off {lift:+.6} ({}), F_y(0) {fy0:+.4}",
            r.aw[0],
            r.aw[1],
            r.map.half_period,
            if lift > 0.0 {
                "admissible"
            } else {
                "NOT admissible"
            }
        );
        // The family is continuous here: neighbouring springs give nearby roots.
        if let Some(q) = previous {
            assert!(
                (q[0] - r.aw[0]).abs() < 0.05 && (q[1] - r.aw[1]).abs() < 0.5,
                "{q:?} -> {:?}",
                r.aw
            );
        }
        previous = Some(r.aw);
    }
}
