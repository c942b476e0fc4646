//! The model's `M(q)` and `v(q, q̇)` against an independent derivation: a Lagrangian written
//! here from the kinematics alone (positions of the three centres of mass, `T` and `V`),
//! differentiated numerically, at random states for random parameters.
//!
//! `T` is quadratic in `q̇`, so `M_ij = T(q, e_i + e_j) − T(q, e_i − e_j)` (polarisation, exact),
//! with COM velocities from finite differences of the positions. Euler–Lagrange then gives
//! `M q̈ = v` with `v = ∂L/∂q − (d/dε) M(q + ε q̇) q̇`.

use walker_prove::models::gomes_ruina::{self as model, Params};

/// Fourth-order central difference of `f` at 0.
fn d1(f: impl Fn(f64) -> f64, h: f64) -> f64 {
    (8.0 * (f(h) - f(-h)) - (f(2.0 * h) - f(-2.0 * h))) / (12.0 * h)
}

/// Absolute angles `th = (θ1, θ2, θ3)`; returns the COMs of stance leg, swing leg, torso.
fn coms(p: &Params<f64>, th: [f64; 3]) -> [[f64; 2]; 3] {
    let e = |a: f64| [a.sin(), -a.cos()];
    let (e1, e2, e3) = (e(th[0]), e(th[1]), e(th[2]));
    // Stance foot at the origin; the stance leg points from the hip to the foot.
    let hip = [-p.leg_length * e1[0], -p.leg_length * e1[1]];
    let at = |d: f64, u: [f64; 2]| [hip[0] + d * u[0], hip[1] + d * u[1]];
    [at(p.leg_com, e1), at(p.leg_com, e2), at(p.torso_com, e3)]
}

fn kinetic(p: &Params<f64>, th: [f64; 3], w: [f64; 3]) -> f64 {
    let masses = [p.leg_mass, p.leg_mass, p.torso_mass];
    let inertias = [p.leg_inertia, p.leg_inertia, p.torso_inertia];
    let mut t = 0.0;
    for i in 0..3 {
        let v = |c: usize| {
            d1(
                |s| coms(p, [th[0] + s * w[0], th[1] + s * w[1], th[2] + s * w[2]])[i][c],
                1e-3,
            )
        };
        t += 0.5 * masses[i] * (v(0).powi(2) + v(1).powi(2)) + 0.5 * inertias[i] * w[i] * w[i];
    }
    t
}

fn potential(p: &Params<f64>, th: [f64; 3]) -> f64 {
    let c = coms(p, th);
    let pi = std::f64::consts::PI;
    p.gravity * (p.leg_mass * (c[0][1] + c[1][1]) + p.torso_mass * c[2][1])
        + 0.5 * p.spring * ((th[2] - th[0] - pi).powi(2) + (th[2] - th[1] - pi).powi(2))
}

fn mass_matrix(p: &Params<f64>, th: [f64; 3]) -> [[f64; 3]; 3] {
    let unit = |i: usize| {
        let mut e = [0.0; 3];
        e[i] = 1.0;
        e
    };
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let (ei, ej) = (unit(i), unit(j));
            let plus = std::array::from_fn(|k| ei[k] + ej[k]);
            let minus = std::array::from_fn(|k| ei[k] - ej[k]);
            (kinetic(p, th, plus) - kinetic(p, th, minus)) / 2.0
        })
    })
}

fn rhs(p: &Params<f64>, th: [f64; 3], w: [f64; 3]) -> [f64; 3] {
    let lag = |th: [f64; 3]| kinetic(p, th, w) - potential(p, th);
    let mv = |s: f64, i: usize| {
        let q = std::array::from_fn(|k| th[k] + s * w[k]);
        let m = mass_matrix(p, q);
        (0..3).map(|j| m[i][j] * w[j]).sum::<f64>()
    };
    std::array::from_fn(|i| {
        let dl_dq = d1(
            |s| {
                let mut q = th;
                q[i] += s;
                lag(q)
            },
            1e-3,
        );
        dl_dq - d1(|s| mv(s, i), 1e-3)
    })
}

/// A small deterministic generator (xorshift64*), uniform in `[lo, hi)`.
struct Rng(u64);
impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}

fn random_params(r: &mut Rng) -> Params<f64> {
    let leg_length = r.uniform(0.5, 2.0);
    let torso_length = r.uniform(0.2, 1.5);
    Params {
        leg_mass: r.uniform(0.3, 3.0),
        leg_length,
        gravity: r.uniform(0.5, 10.0),
        leg_com: r.uniform(0.0, leg_length),
        leg_inertia: r.uniform(0.005, 0.3),
        torso_mass: r.uniform(0.1, 3.0),
        torso_length,
        torso_com: r.uniform(0.0, torso_length),
        torso_inertia: r.uniform(0.002, 0.2),
        spring: r.uniform(0.0, 5.0),
    }
}

#[test]
fn mass_matrix_and_rhs_agree_with_the_lagrangian() {
    let mut r = Rng(0x9E37_79B9_7F4A_7C15);
    let (mut worst_m, mut worst_v) = (0.0f64, 0.0f64);
    for case in 0..200 {
        let p = random_params(&mut r);
        let th = [
            r.uniform(-1.5, 1.5),
            r.uniform(-1.5, 1.5),
            std::f64::consts::PI + r.uniform(-1.5, 1.5),
        ];
        let w = [
            r.uniform(-5.0, 5.0),
            r.uniform(-5.0, 5.0),
            r.uniform(-10.0, 10.0),
        ];
        // The model carries ψ = θ3 − π; the rates are the same.
        let q = [th[0], th[1], th[2] - std::f64::consts::PI];
        let (m, v) = model::mass_matrix_and_rhs(&p, &q, &w);
        let mm = [[m[0], m[3], m[4]], [m[3], m[1], m[5]], [m[4], m[5], m[2]]];
        let me = mass_matrix(&p, th);
        let scale_m = me.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
        for i in 0..3 {
            for j in 0..3 {
                worst_m = worst_m.max((mm[i][j] - me[i][j]).abs() / scale_m);
                assert!(
                    (mm[i][j] - me[i][j]).abs() < 1e-10 * scale_m,
                    "case {case}: M[{i}][{j}] model {} vs Lagrangian {}",
                    mm[i][j],
                    me[i][j]
                );
            }
        }
        let ve = rhs(&p, th, w);
        let scale_v = ve.iter().fold(1.0f64, |a, b| a.max(b.abs()));
        for i in 0..3 {
            worst_v = worst_v.max((v[i] - ve[i]).abs() / scale_v);
            assert!(
                (v[i] - ve[i]).abs() < 1e-7 * scale_v,
                "case {case}: v[{i}] model {} vs Lagrangian {} ({p:?})",
                v[i],
                ve[i]
            );
        }
    }
    eprintln!("largest relative differences: M {worst_m:.1e}, v {worst_v:.1e}");
}

#[test]
fn the_check_detects_a_wrong_model() {
    // Control: perturbing a parameter the check depends on makes it fail.
    let mut r = Rng(12345);
    let p = random_params(&mut r);
    let th = [0.3, -0.4, std::f64::consts::PI + 0.2];
    let w = [1.0, -2.0, 3.0];
    let mut wrong = p.clone();
    wrong.torso_com *= 1.0 + 1e-4;
    let (m, v) =
        model::mass_matrix_and_rhs(&wrong, &[th[0], th[1], th[2] - std::f64::consts::PI], &w);
    let me = mass_matrix(&p, th);
    let ve = rhs(&p, th, w);
    let dm = (m[2] - me[2][2]).abs().max((m[4] - me[0][2]).abs());
    let dv = (0..3).map(|i| (v[i] - ve[i]).abs()).fold(0.0, f64::max);
    assert!(dm > 1e-8 && dv > 1e-8, "{dm:.2e} {dv:.2e}");
}
