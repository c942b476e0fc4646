//! The hybrid step: the collision map against an independent impulse balance, energy
//! bookkeeping, the touchdown detector on near-tangential cases, and the reflection symmetry.

use nalgebra::{SMatrix, SVector};
use walker_prove::flow::taylor::WalkerSeries;
use walker_prove::models::gomes_ruina::params::ParamFile;
use walker_prove::models::gomes_ruina::{self as model, Params, State};
use walker_prove::prove::stability::{self as st, Direction, Gait};
use walker_prove::studies::hybrid::{self, HybridSettings, Pinned, StanceEnd};
use walker_prove::studies::search::TaylorControl;

fn gait() -> (WalkerSeries, Gait) {
    let pf = ParamFile::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/proofs/gomes-ruina-2005/params.toml"
    ))
    .unwrap();
    let ws = WalkerSeries::new();
    let g = Gait::find(&pf, &ws).unwrap();
    (ws, g)
}

/// The floating mechanism in `q_e = (x_h, y_h, θ1, θ2, θ3)` (absolute torso angle θ3, no ψ):
/// its mass matrix, built from `T = Σ ½ m |v_cm|² + ½ I ω²` with `v_cm = J_i q̇_e`, and the
/// Jacobian of the swing foot `(x_h, y_h) + l e(θ2)`. Independent of the crate's kinematics.
fn floating(p: &Params<f64>, th: [f64; 3]) -> (SMatrix<f64, 5, 5>, SMatrix<f64, 2, 5>) {
    let de = |t: f64| [t.cos(), t.sin()]; // d/dθ (sin θ, −cos θ)
    let bodies = [
        (p.leg_mass, p.leg_inertia, p.leg_com, 2usize, th[0]),
        (p.leg_mass, p.leg_inertia, p.leg_com, 3, th[1]),
        (p.torso_mass, p.torso_inertia, p.torso_com, 4, th[2]),
    ];
    let mut m = SMatrix::<f64, 5, 5>::zeros();
    for (mass, inertia, d, col, angle) in bodies {
        let mut j = SMatrix::<f64, 2, 5>::zeros();
        j[(0, 0)] = 1.0;
        j[(1, 1)] = 1.0;
        let e = de(angle);
        j[(0, col)] = d * e[0];
        j[(1, col)] = d * e[1];
        m += mass * j.transpose() * j;
        m[(col, col)] += inertia;
    }
    let mut jf = SMatrix::<f64, 2, 5>::zeros();
    jf[(0, 0)] = 1.0;
    jf[(1, 1)] = 1.0;
    let e = de(th[1]);
    jf[(0, 3)] = p.leg_length * e[0];
    jf[(1, 3)] = p.leg_length * e[1];
    (m, jf)
}

/// Solve `M Δq̇ = Jᵀ P`, `J q̇⁺ = 0` for the floating mechanism with the pre-impact velocity of
/// the stance foot pinned: returns `(q̇⁻, q̇⁺, P, M)`.
#[allow(clippy::type_complexity)]
fn impulse_balance(
    p: &Params<f64>,
    x: &State<f64>,
) -> (
    SVector<f64, 5>,
    SVector<f64, 5>,
    SVector<f64, 2>,
    SMatrix<f64, 5, 5>,
) {
    let th3 = x[2] + std::f64::consts::PI;
    let (m, j) = floating(p, [x[0], x[1], th3]);
    // Hip = −l e(θ1) with the stance foot at rest.
    let vh = [
        -p.leg_length * x[3] * x[0].cos(),
        -p.leg_length * x[3] * x[0].sin(),
    ];
    let qd = SVector::<f64, 5>::from([vh[0], vh[1], x[3], x[4], x[5]]);
    let mut k = SMatrix::<f64, 7, 7>::zeros();
    k.fixed_view_mut::<5, 5>(0, 0).copy_from(&m);
    k.fixed_view_mut::<5, 2>(0, 5).copy_from(&(-j.transpose()));
    k.fixed_view_mut::<2, 5>(5, 0).copy_from(&j);
    let mut rhs = SVector::<f64, 7>::zeros();
    rhs.fixed_rows_mut::<5>(0).copy_from(&(m * qd));
    let sol = k.lu().solve(&rhs).expect("the KKT matrix is invertible");
    let plus = SVector::<f64, 5>::from_fn(|i, _| sol[i]);
    let imp = SVector::<f64, 2>::from([sol[5], sol[6]]);
    (qd, plus, imp, m)
}

/// Pre-impact states with both feet on the ground (θ2 = −θ1) and assorted rates.
fn touchdown_states() -> Vec<State<f64>> {
    vec![
        [-0.7167, 0.7167, 0.0, -0.3, 0.8, -7.4],
        [-0.5, 0.5, 0.2, -1.2, -0.4, 3.0],
        [-0.3, 0.3, -0.6, -0.8, 1.9, -1.5],
        [-0.9, 0.9, 0.05, 0.4, 0.1, 9.6],
        [-0.65, 0.65, 1.0, -2.2, -2.5, 0.0],
    ]
}

#[test]
fn collision_matches_an_independent_impulse_balance() {
    let (_, g) = gait();
    let p = &g.params;
    for x in touchdown_states() {
        let imp = hybrid::collision(p, &x);
        let (qd, plus, pimp, m) = impulse_balance(p, &x);
        for i in 0..3 {
            let e = (imp.rates_after[i] - plus[2 + i]).abs();
            assert!(
                e < 1e-12,
                "rate {i} at {x:?}: {} vs {}",
                imp.rates_after[i],
                plus[2 + i]
            );
        }
        for i in 0..2 {
            assert!((imp.impulse[i] - pimp[i]).abs() < 1e-12, "impulse {i}");
        }
        // Carnot: the energy lost is ½ Δq̇ᵀ M Δq̇, and so is T⁻ − T⁺ of the crate's kinematics.
        let dq = qd - plus;
        let lost = 0.5 * (dq.transpose() * m * dq)[(0, 0)];
        assert!(
            (imp.energy_lost - lost).abs() < 1e-12,
            "{} vs {lost}",
            imp.energy_lost
        );
        let t_minus = 0.5 * (qd.transpose() * m * qd)[(0, 0)];
        assert!((imp.kinetic_before - t_minus).abs() < 1e-12);
        // With both feet on the ground the potential is unchanged: E⁻ − E⁺ is the same loss.
        let de = model::energy(p, &x) - model::energy(p, &imp.post);
        assert!((de - lost).abs() < 1e-12, "{de} vs {lost}");
        // The relabelling: the new stance leg is the old swing leg.
        assert_eq!(imp.post[0], x[1]);
        assert_eq!(imp.post[1], x[0]);
        assert_eq!(imp.post[3], imp.rates_after[1]);
        assert_eq!(imp.post[4], imp.rates_after[0]);
        // The new foot is at rest after the impact in the floating solve.
        let j = floating(p, [x[0], x[1], x[2] + std::f64::consts::PI]).1;
        assert!((j * plus).norm() < 1e-13);
    }
}

#[test]
fn zero_impulse_at_the_gaits_touchdown() {
    let (ws, g) = gait();
    let p = &g.params;
    // The state at 2t* from the f64 flow, and its exact form R x*.
    let x_end = st::flow_for(&ws, p, &g.x0, g.period(), &TaylorControl::default());
    for x in [x_end, hybrid::reflect(&g.x0)] {
        let imp = hybrid::collision(p, &x);
        let speed = imp.impact_velocity[0].hypot(imp.impact_velocity[1]);
        assert!(speed < 1e-10, "impact speed {speed}");
        assert!(
            imp.impulse[0].abs() < 1e-10 && imp.impulse[1].abs() < 1e-10,
            "{:?}",
            imp.impulse
        );
        assert!(imp.energy_lost.abs() < 1e-12, "{}", imp.energy_lost);
        // After relabelling the step ends where it began.
        assert!(hybrid::deviation(&imp.post, &g.x0) < 1e-10);
    }
    let exact = hybrid::collision(p, &hybrid::reflect(&g.x0));
    assert!(exact.impulse[0].abs() < 1e-15 && exact.impulse[1].abs() < 1e-15);
    assert!(hybrid::deviation(&exact.post, &g.x0) < 1e-15);
}

#[test]
fn energy_is_conserved_between_collisions_and_lost_at_them() {
    let (ws, g) = gait();
    let s = HybridSettings::default();
    let x = Direction::TorsoRate.perturb(&g.x0, -1e-6);
    let w = hybrid::walk(&ws, &g.params, &x, &g.x0, 6, &s);
    assert!(w.steps.len() >= 2, "{:?}", w.end);
    let mut e_start = w.initial_energy;
    for st in &w.steps {
        // Single stance conserves T + V.
        assert!(st.energy_drift < 1e-12, "drift {}", st.energy_drift);
        assert!((st.energy_before - e_start).abs() < 1e-12);
        // The collision loses exactly what it dissipates, and loses something.
        assert!(st.energy_lost > 0.0);
        assert!((st.energy_before - st.energy_after - st.energy_lost).abs() < 1e-12);
        let (qd, plus, _, m) = impulse_balance(&g.params, &st.touchdown_state);
        let dq = qd - plus;
        let lost = 0.5 * (dq.transpose() * m * dq)[(0, 0)];
        assert!((st.energy_lost - lost).abs() < 1e-12 * (1.0 + lost));
        e_start = st.energy_after;
    }
}

#[test]
fn touchdown_detector_finds_a_near_tangential_double_crossing() {
    let (ws, g) = gait();
    let fo = st::first_order(&ws, &g);
    let j = 0; // torso_rate
    assert!(fo.c0[j] < 0.0, "the torso-rate side that crosses is δ < 0");
    for delta in [-1e-10, -1e-12] {
        let x = Direction::TorsoRate.perturb(&g.x0, delta);
        // The double crossing is ~2 s* ≈ 5e-6 wide, far inside one integration step: sampling h
        // at the step's points alone would miss it, locating the minimum first does not.
        for samples in [4, 32, 128] {
            let s = HybridSettings {
                samples_per_step: samples,
                ..HybridSettings::default()
            };
            let stance = hybrid::single_stance(&ws, &g.params, &x, &s);
            let StanceEnd::Touchdown { time, state } = stance.end else {
                panic!(
                    "no touchdown for δ = {delta} with {samples} samples: {:?}",
                    stance.end
                );
            };
            let s_star = ((fo.c0[j] * delta) / fo.quadratic).sqrt();
            let early = g.period() - time;
            assert!(
                (early - s_star).abs() < 0.02 * s_star,
                "δ = {delta}: {early} early, theory {s_star}"
            );
            let v = model::swing_foot_velocity(&g.params, &state);
            let speed = v[0].hypot(v[1]);
            let k = speed / delta.abs().sqrt();
            assert!((k / fo.k_predicted[j] - 1.0).abs() < 0.02, "k = {k}");
            assert!(hybrid::foot_ahead(&g.params, &state) > 1.3);
            assert!(model::swing_foot_height(&g.params, &state).abs() < 1e-14);
        }
    }
}

#[test]
fn touchdown_detector_lets_a_near_miss_pass_and_skips_scuffing() {
    let (ws, g) = gait();
    let fo = st::first_order(&ws, &g);
    let s = HybridSettings::default();
    let delta = 1e-10;
    let x = Direction::TorsoRate.perturb(&g.x0, delta);
    let stance = hybrid::single_stance(&ws, &g.params, &x, &s);
    let StanceEnd::Touchdown { time, .. } = stance.end else {
        panic!("{:?}", stance.end);
    };
    // The foot clears the tangency by about |c0 δ| and lands about 0.0215 later.
    let late = time - g.period();
    assert!(
        late > 0.02 && late < 0.023,
        "lands {late} after the tangency"
    );
    let miss = stance
        .near_misses
        .iter()
        .find(|(t, _)| (t - g.period()).abs() < 1e-3)
        .expect("the near miss at the tangency is recorded");
    assert!(
        (miss.1 / (fo.c0[0].abs() * delta) - 1.0).abs() < 0.05,
        "clearance {} vs |c0 δ| = {}",
        miss.1,
        fo.c0[0].abs() * delta
    );
    // The dips near midstance were crossed with the foot near the stance foot: scuffing.
    assert!(stance.scuff_crossings >= 2, "{}", stance.scuff_crossings);
    assert!(
        stance.normal_force_min < 0.0,
        "the stance foot unloads (reported only)"
    );
}

#[test]
fn the_single_stance_flow_is_reversible_and_the_collision_mirror_symmetric() {
    let (ws, g) = gait();
    let p = &g.params;
    let ctl = TaylorControl::default();
    // Φ_T(R Φ_T(x)) = R x for any state: reflection with time reversal.
    for x in [
        [0.6, -0.5, 0.1, -0.7, 0.4, -6.0],
        Direction::HalfPhi.perturb(&g.x0, 1e-3),
    ] {
        let y = st::flow_for(&ws, p, &x, 0.9, &ctl);
        let back = st::flow_for(&ws, p, &hybrid::reflect(&y), 0.9, &ctl);
        let rx = hybrid::reflect(&x);
        assert!(hybrid::deviation(&back, &rx) < 1e-11, "{back:?} vs {rx:?}");
    }
    // The gait's own step: the second half mirrors the first, so it ends at R x*.
    let end = st::flow_for(&ws, p, &g.x0, g.period(), &ctl);
    assert!(hybrid::deviation(&end, &hybrid::reflect(&g.x0)) < 1e-10);
    // The collision commutes with the spatial mirror (q, q̇) ↦ (−q, −q̇).
    for x in touchdown_states() {
        let mirror = |v: &State<f64>| v.map(|c| -c);
        let a = hybrid::collision(p, &mirror(&x));
        let b = hybrid::collision(p, &x);
        for i in 0..3 {
            assert!((a.rates_after[i] + b.rates_after[i]).abs() < 1e-12);
        }
        assert!((a.energy_lost - b.energy_lost).abs() < 1e-12);
        assert!((a.impulse[0] + b.impulse[0]).abs() < 1e-12);
        assert!((a.impulse[1] - b.impulse[1]).abs() < 1e-12);
    }
    // Kinetic energy before the impact is the model's ½ q̇ᵀ M q̇.
    let x = touchdown_states()[1];
    let (m, _) = model::mass_matrix_and_rhs(p, &x[0..3], &x[3..6]);
    let u = [x[3], x[4], x[5]];
    let mu = model::apply_sym3(&m, &u);
    let t = 0.5 * (u[0] * mu[0] + u[1] * mu[1] + u[2] * mu[2]);
    assert!((hybrid::kinetic_energy(p, &x, Pinned::Stance) - t).abs() < 1e-13);
}
