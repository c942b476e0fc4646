//! Energy conservation along a full step of the f64 Taylor integration: single stance is
//! conservative, so `T + V` must stay at its initial value.

use walker_prove::flow::taylor::WalkerSeries;
use walker_prove::models::gomes_ruina::{self as model, Params};
use walker_prove::studies::search::{self, TaylorControl};

fn paper() -> Params<f64> {
    Params {
        leg_mass: 1.0,
        leg_length: 1.0,
        gravity: 1.0,
        leg_com: 0.5,
        leg_inertia: 0.09,
        torso_mass: 0.7,
        torso_length: 0.6,
        torso_com: 0.3,
        torso_inertia: 0.0196,
        spring: 1.5,
    }
}

/// `max |E(t) − E(0)|` at every step end and on a fine grid of one full step from `(a, w)`.
fn drift(p: &Params<f64>, a: f64, w: f64, duration: f64) -> (f64, f64) {
    let ws = WalkerSeries::new();
    let x0 = model::symmetric_initial_state(a, w);
    let traj = search::integrate_for(&ws, p, &x0, duration, &TaylorControl::default()).unwrap();
    assert!((traj.t_end() - duration).abs() < 1e-12);
    let e0 = model::energy(p, &x0);
    let mut d: f64 = 0.0;
    for (t0, _, _) in &traj.steps {
        d = d.max((model::energy(p, &traj.state_at(*t0)) - e0).abs());
    }
    for i in 0..=5000 {
        let x = traj.state_at(duration * i as f64 / 5000.0);
        d = d.max((model::energy(p, &x) - e0).abs());
    }
    d = d.max((model::energy(p, &traj.state_at(duration)) - e0).abs());
    (e0, d)
}

#[test]
fn energy_is_conserved_over_the_published_step() {
    let p = paper();
    let (e0, d) = drift(
        &p,
        0.716_749_728_386_294,
        -7.431_206_019_534_281,
        2.621_074_710_144_591,
    );
    assert!((e0 - 4.543_004_232_654_946).abs() < 1e-13, "energy {e0}");
    assert!(d < 1e-12, "energy drift {d:.3e}");
}

#[test]
fn energy_is_conserved_for_other_parameters_and_longer_runs() {
    let mut p = paper();
    p.spring = 0.8;
    p.torso_mass = 1.3;
    p.leg_com = 0.35;
    p.torso_inertia = 0.05;
    let (e0, d) = drift(&p, 0.4, -3.0, 6.0);
    assert!(
        d < 1e-12 * e0.abs().max(1.0),
        "energy drift {d:.3e} (E = {e0})"
    );
}
