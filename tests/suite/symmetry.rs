//! The reversal symmetry of the found gait.
//!
//! Reflecting the walker in the vertical line through the stance foot negates every absolute
//! angle measured from the vertical (θ1 → −θ1, θ2 → −θ2, θ3 → 2π − θ3, i.e. ψ → −ψ) and every
//! angular rate; reversing time negates the rates again. The stance foot stays the stance foot, so
//! the legs keep their roles. A zero of H is a gait with
//!
//! ```text
//! q(t* + s) = −q(t* − s),   q̇(t* + s) = q̇(t* − s),
//! ```
//!
//! and the legs swap roles only at the end of the step: the state at `2t*` with the legs
//! exchanged is the initial state again (a period of the walking motion).

use walker_prove::flow::taylor::WalkerSeries;
use walker_prove::models::gomes_ruina::params::ParamFile;
use walker_prove::models::gomes_ruina::{self as model, Params, State};
use walker_prove::studies::search::{self, TaylorControl, Trajectory};

fn gait() -> (Params<f64>, [f64; 2], f64, Trajectory) {
    let pf = ParamFile::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/proofs/gomes-ruina-2005/params.toml"
    ))
    .unwrap();
    let p = pf.params_f64();
    let ws = WalkerSeries::new();
    let ctl = TaylorControl::default();
    let r = search::newton(pf.guess_f64(), 30, 1e-13, &|aw| {
        search::shooting_map_taylor(&ws, &p, aw, &ctl)
    })
    .unwrap();
    let x0 = model::symmetric_initial_state(r.aw[0], r.aw[1]);
    let t_star = r.map.half_period;
    let traj = search::integrate_for(&ws, &p, &x0, 2.0 * t_star, &ctl).unwrap();
    (p, r.aw, t_star, traj)
}

/// Reflection in the vertical plus time reversal, legs kept.
fn reflect(x: &State<f64>) -> State<f64> {
    [-x[0], -x[1], -x[2], x[3], x[4], x[5]]
}

#[test]
fn second_half_mirrors_the_first_about_midstance() {
    let (_, _, t_star, traj) = gait();
    let mut worst: f64 = 0.0;
    for i in 0..=400 {
        let s = t_star * i as f64 / 400.0;
        let after = traj.state_at(t_star + s);
        let mirrored = reflect(&traj.state_at(t_star - s));
        for k in 0..6 {
            worst = worst.max((after[k] - mirrored[k]).abs());
        }
    }
    assert!(worst < 1e-10, "symmetry defect {worst:.3e}");
}

#[test]
fn the_step_ends_in_the_initial_state_with_legs_swapped() {
    let (p, aw, t_star, traj) = gait();
    let x0 = model::symmetric_initial_state(aw[0], aw[1]);
    let e = traj.state_at(2.0 * t_star);
    let swapped = [e[1], e[0], e[2], e[4], e[3], e[5]];
    for k in 0..6 {
        assert!(
            (swapped[k] - x0[k]).abs() < 1e-10,
            "component {k}: {} vs {}",
            swapped[k],
            x0[k]
        );
    }
    // Touchdown: the swing foot is back on the ground with zero velocity.
    assert!(model::swing_foot_height(&p, &e).abs() < 1e-10);
    let v = model::swing_foot_velocity(&p, &e);
    assert!(v[0].abs() < 1e-10 && v[1].abs() < 1e-10, "{v:?}");
}

#[test]
fn a_non_root_is_not_symmetric() {
    // Control: the same check fails off the root, so the test above has teeth.
    let (p, aw, _, _) = gait();
    let ws = WalkerSeries::new();
    let ctl = TaylorControl::default();
    let x0 = model::symmetric_initial_state(aw[0] + 1e-6, aw[1]);
    let c = search::taylor_to_section(&ws, &p, &x0, &ctl).unwrap();
    let traj = search::integrate_for(&ws, &p, &x0, 2.0 * c.time, &ctl).unwrap();
    let after = traj.state_at(c.time + 0.5);
    let mirrored = reflect(&traj.state_at(c.time - 0.5));
    let worst = (0..6)
        .map(|k| (after[k] - mirrored[k]).abs())
        .fold(0.0, f64::max);
    assert!(worst > 1e-7, "defect off the root {worst:.3e}");
}
