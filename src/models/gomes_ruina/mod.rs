//! The three-link walker, written once over [`Scalar`].
//!
//! Conventions are those of `MODEL.md`: absolute link angles measured counter-clockwise from the
//! downward vertical, `e(θ) = (sin θ, −cos θ)`, the stance foot pinned at the origin, the hip at
//! `−l e(θ1)`, centres of mass measured from the hip, two equal torsional hip springs relaxed when
//! standing upright.
//!
//! # The torso coordinate
//!
//! Internally the torso angle is carried as its lean from upright, `ψ = θ3 − π`. This is an exact
//! change of variable (`sin θ3 = −sin ψ`, `cos θ3 = −cos ψ`) that keeps π out of the equations of
//! motion, so no enclosure of π enters the flow. The shooting map's second component
//! `θ3(t*) − π` is then simply `ψ(t*)`.
//!
//! # Equations of motion
//!
//! With `c12 = cos(θ1 − θ2)`, `s12 = sin(θ1 − θ2)`, `c13 = cos(θ1 − ψ)`, `s13 = sin(θ1 − ψ)`,
//! `A = m_l l p_l`, `B = m_t l p_t` and `G1 = m_l (l − p_l) + m_l l + m_t l`, Lagrange's equations
//! give `M(q) q̈ = v(q, q̇)` with
//!
//! ```text
//! M11 = m_l (l − p_l)² + I_l + (m_l + m_t) l²,  M22 = m_l p_l² + I_l,  M33 = m_t p_t² + I_t,
//! M12 = −A c12,  M13 = B c13,  M23 = 0,
//! v1 = A s12 θ̇2² − B s13 ψ̇² + g G1 sin θ1 + K (ψ − θ1),
//! v2 = −A s12 θ̇1² − g m_l p_l sin θ2 + K (ψ − θ2),
//! v3 = B s13 θ̇1² + g m_t p_t sin ψ − K (2ψ − θ1 − θ2).
//! ```
//!
//! The tests check these against finite differences of the Lagrangian, independently derived.

pub mod model;
pub mod params;

use crate::arith::scalar::Scalar;

/// The model parameters, as scalars of any kind (doubles, enclosures, series constants).
#[derive(Clone, Debug)]
pub struct Params<S> {
    /// Mass of each leg, `m_l`.
    pub leg_mass: S,
    /// Leg length `l`.
    pub leg_length: S,
    /// Gravity `g`.
    pub gravity: S,
    /// Leg centre of mass, distance from the hip, `p_l`.
    pub leg_com: S,
    /// Leg central moment of inertia, `I_l`.
    pub leg_inertia: S,
    /// Torso mass `m_t`.
    pub torso_mass: S,
    /// Torso length `l_t` (drawing and the COM check only).
    pub torso_length: S,
    /// Torso centre of mass, distance from the hip, `p_t`.
    pub torso_com: S,
    /// Torso central moment of inertia `I_t`.
    pub torso_inertia: S,
    /// Stiffness `K` of each hip spring.
    pub spring: S,
}

/// The names of the model parameters, in the order of [`Params::to_array`].
pub const PARAM_NAMES: [&str; 10] = [
    "leg_mass",
    "leg_length",
    "gravity",
    "leg_com",
    "leg_inertia",
    "torso_mass",
    "torso_length",
    "torso_com",
    "torso_inertia",
    "spring",
];

impl<S> Params<S> {
    /// Build from values in the order of [`PARAM_NAMES`].
    pub fn from_array(a: [S; 10]) -> Self {
        let [leg_mass, leg_length, gravity, leg_com, leg_inertia, torso_mass, torso_length, torso_com, torso_inertia, spring] =
            a;
        Params {
            leg_mass,
            leg_length,
            gravity,
            leg_com,
            leg_inertia,
            torso_mass,
            torso_length,
            torso_com,
            torso_inertia,
            spring,
        }
    }
}

impl<S: Clone> Params<S> {
    /// The parameters in the order of [`PARAM_NAMES`].
    pub fn to_array(&self) -> [S; 10] {
        [
            self.leg_mass.clone(),
            self.leg_length.clone(),
            self.gravity.clone(),
            self.leg_com.clone(),
            self.leg_inertia.clone(),
            self.torso_mass.clone(),
            self.torso_length.clone(),
            self.torso_com.clone(),
            self.torso_inertia.clone(),
            self.spring.clone(),
        ]
    }

    /// Convert every parameter with `f`.
    pub fn map<T>(&self, f: impl FnMut(S) -> T) -> Params<T> {
        Params::from_array(self.to_array().map(f))
    }
}

/// Configuration `q = (θ1, θ2, ψ)` and rates `u = (θ̇1, θ̇2, ψ̇)`, `ψ = θ3 − π`.
pub type State<S> = [S; 6];

/// The symmetric double-support state of the shooting map: `θ1 = a`, `θ2 = −a`, `θ3 = π`,
/// `θ̇1 = θ̇2 = 0`, `θ̇3 = w`.
pub fn symmetric_initial_state<S: Scalar>(half_phi: S, torso_rate: S) -> State<S> {
    [
        half_phi.clone(),
        -half_phi,
        S::zero(),
        S::zero(),
        S::zero(),
        torso_rate,
    ]
}

/// Trigonometric values the equations share, computed once per evaluation.
struct Trig<S> {
    s1: S,
    c1: S,
    s2: S,
    c2: S,
    sp: S,
    cp: S,
    s12: S,
    c12: S,
    s13: S,
    c13: S,
}

fn trig<S: Scalar>(q: &[S]) -> Trig<S> {
    let (s1, c1) = q[0].sin_cos();
    let (s2, c2) = q[1].sin_cos();
    let (sp, cp) = q[2].sin_cos();
    let (s12, c12) = (q[0].clone() - q[1].clone()).sin_cos();
    let (s13, c13) = (q[0].clone() - q[2].clone()).sin_cos();
    Trig {
        s1,
        c1,
        s2,
        c2,
        sp,
        cp,
        s12,
        c12,
        s13,
        c13,
    }
}

/// The symmetric mass matrix as its six distinct entries `[M11, M22, M33, M12, M13, M23]` and
/// the right-hand side `v`, at configuration `q` and rates `u`.
pub fn mass_matrix_and_rhs<S: Scalar>(p: &Params<S>, q: &[S], u: &[S]) -> ([S; 6], [S; 3]) {
    let t = trig(q);
    mass_matrix_and_rhs_with(p, q, u, &t)
}

fn mass_matrix_and_rhs_with<S: Scalar>(
    p: &Params<S>,
    q: &[S],
    u: &[S],
    t: &Trig<S>,
) -> ([S; 6], [S; 3]) {
    let ml = p.leg_mass.clone();
    let l = p.leg_length.clone();
    let pl = p.leg_com.clone();
    let mt = p.torso_mass.clone();
    let pt = p.torso_com.clone();
    let g = p.gravity.clone();
    let k = p.spring.clone();
    let a = ml.clone() * l.clone() * pl.clone();
    let b = mt.clone() * l.clone() * pt.clone();
    let lp = l.clone() - pl.clone();
    let m11 = ml.clone() * lp.sqr() + p.leg_inertia.clone() + (ml.clone() + mt.clone()) * l.sqr();
    let m22 = ml.clone() * pl.sqr() + p.leg_inertia.clone();
    let m33 = mt.clone() * pt.sqr() + p.torso_inertia.clone();
    let m12 = -(a.clone() * t.c12.clone());
    let m13 = b.clone() * t.c13.clone();
    let g1 = ml.clone() * lp + (ml.clone() + mt.clone()) * l;
    let (th1, th2, psi) = (q[0].clone(), q[1].clone(), q[2].clone());
    let (u1sq, u2sq, u3sq) = (u[0].sqr(), u[1].sqr(), u[2].sqr());
    let v1 = a.clone() * t.s12.clone() * u2sq - b.clone() * t.s13.clone() * u3sq
        + g.clone() * g1 * t.s1.clone()
        + k.clone() * (psi.clone() - th1.clone());
    let v2 = -(a * t.s12.clone() * u1sq.clone()) - g.clone() * ml * pl * t.s2.clone()
        + k.clone() * (psi.clone() - th2.clone());
    let v3 =
        b * t.s13.clone() * u1sq + g * mt * pt * t.sp.clone() - k * (psi.clone() + psi - th1 - th2);
    ([m11, m22, m33, m12, m13, S::zero()], [v1, v2, v3])
}

/// Solve `M x = r` for the symmetric 3×3 `M` given as `[M11, M22, M33, M12, M13, M23]`, by
/// Cramer's rule written over [`Scalar`].
///
/// # Soundness
/// For interval scalars the formula is evaluated in interval arithmetic, so the result encloses
/// `M⁻¹ r` for every matrix and right-hand side in the given enclosures (whenever the determinant
/// enclosure excludes zero; otherwise the interval division returns a non-informative result that
/// later checks refuse).
pub fn solve_sym3<S: Scalar>(m: &[S; 6], r: &[S; 3]) -> [S; 3] {
    let inv = inverse_sym3(m);
    apply_sym3(&inv, r)
}

/// The inverse of a symmetric 3×3 matrix (same packing as [`solve_sym3`]) by the adjugate.
pub fn inverse_sym3<S: Scalar>(m: &[S; 6]) -> [S; 6] {
    let [a, d, f, b, c, e] = m.clone();
    // M = [[a b c], [b d e], [c e f]]
    let c11 = d.clone() * f.clone() - e.sqr();
    let c12 = c.clone() * e.clone() - b.clone() * f.clone();
    let c13 = b.clone() * e.clone() - c.clone() * d.clone();
    let c22 = a.clone() * f - c.sqr();
    let c23 = b.clone() * c.clone() - a.clone() * e;
    let c33 = a.clone() * d - b.sqr();
    let det = a * c11.clone() + b * c12.clone() + c * c13.clone();
    [
        c11 / det.clone(),
        c22 / det.clone(),
        c33 / det.clone(),
        c12 / det.clone(),
        c13 / det.clone(),
        c23 / det,
    ]
}

/// `M r` for a packed symmetric 3×3 matrix.
pub fn apply_sym3<S: Scalar>(m: &[S; 6], r: &[S; 3]) -> [S; 3] {
    let [a, d, f, b, c, e] = m.clone();
    let [x, y, z] = r.clone();
    [
        a * x.clone() + b.clone() * y.clone() + c.clone() * z.clone(),
        b * x.clone() + d * y.clone() + e.clone() * z.clone(),
        c * x + e * y + f * z,
    ]
}

/// Angular accelerations `q̈ = M(q)⁻¹ v(q, q̇)`.
pub fn accelerations<S: Scalar>(p: &Params<S>, x: &[S]) -> [S; 3] {
    let (m, v) = mass_matrix_and_rhs(p, &x[0..3], &x[3..6]);
    solve_sym3(&m, &v)
}

/// The first-order vector field `ẋ = f(x)` of single stance, `x = (q, q̇)`.
pub fn vector_field<S: Scalar>(p: &Params<S>, x: &[S]) -> State<S> {
    let a = accelerations(p, x);
    let [a1, a2, a3] = a;
    [x[3].clone(), x[4].clone(), x[5].clone(), a1, a2, a3]
}

/// Total energy `T + V`: potential measured from the ground, springs zero when relaxed.
pub fn energy<S: Scalar>(p: &Params<S>, x: &[S]) -> S {
    let t = trig(&x[0..3]);
    let (m, _) = mass_matrix_and_rhs_with(p, &x[0..3], &x[3..6], &t);
    let u = &x[3..6];
    let mu = apply_sym3(&m, &[u[0].clone(), u[1].clone(), u[2].clone()]);
    let two = S::from_exact(2.0);
    let kinetic = (u[0].clone() * mu[0].clone()
        + u[1].clone() * mu[1].clone()
        + u[2].clone() * mu[2].clone())
        / two.clone();
    let ml = p.leg_mass.clone();
    let l = p.leg_length.clone();
    let mt = p.torso_mass.clone();
    let g1 = ml.clone() * (l.clone() - p.leg_com.clone()) + (ml.clone() + mt.clone()) * l;
    let gravity = p.gravity.clone()
        * (g1 * t.c1 - ml * p.leg_com.clone() * t.c2 + mt * p.torso_com.clone() * t.cp);
    let springs = p.spring.clone()
        * ((x[2].clone() - x[0].clone()).sqr() + (x[2].clone() - x[1].clone()).sqr())
        / two;
    kinetic + gravity + springs
}

/// Swing-foot height `l (cos θ1 − cos θ2)`.
pub fn swing_foot_height<S: Scalar>(p: &Params<S>, x: &[S]) -> S {
    let (_, c1) = x[0].sin_cos();
    let (_, c2) = x[1].sin_cos();
    p.leg_length.clone() * (c1 - c2)
}

/// Swing-foot position `(x, y)` relative to the stance foot.
pub fn swing_foot_position<S: Scalar>(p: &Params<S>, x: &[S]) -> [S; 2] {
    let (s1, c1) = x[0].sin_cos();
    let (s2, c2) = x[1].sin_cos();
    let l = p.leg_length.clone();
    [l.clone() * (s2 - s1), l * (c1 - c2)]
}

/// Swing-foot velocity `(ẋ, ẏ)`.
pub fn swing_foot_velocity<S: Scalar>(p: &Params<S>, x: &[S]) -> [S; 2] {
    let (s1, c1) = x[0].sin_cos();
    let (s2, c2) = x[1].sin_cos();
    let l = p.leg_length.clone();
    [
        l.clone() * (c2 * x[4].clone() - c1 * x[3].clone()),
        l * (s2 * x[4].clone() - s1 * x[3].clone()),
    ]
}

/// Swing-foot acceleration `(ẍ, ÿ)` given the state and its angular accelerations.
pub fn swing_foot_acceleration_with<S: Scalar>(p: &Params<S>, x: &[S], acc: &[S; 3]) -> [S; 2] {
    let (s1, c1) = x[0].sin_cos();
    let (s2, c2) = x[1].sin_cos();
    let l = p.leg_length.clone();
    let (u1, u2) = (x[3].clone(), x[4].clone());
    let ax = c2.clone() * acc[1].clone() - s2.clone() * u2.sqr() - c1.clone() * acc[0].clone()
        + s1.clone() * u1.sqr();
    let ay = s2 * acc[1].clone() + c2 * u2.sqr() - s1 * acc[0].clone() - c1 * u1.sqr();
    [l.clone() * ax, l * ay]
}

/// Swing-foot vertical acceleration `ÿ` along the single-stance flow.
pub fn swing_foot_vertical_acceleration<S: Scalar>(p: &Params<S>, x: &[S]) -> S {
    let acc = accelerations(p, x);
    let [_, ay] = swing_foot_acceleration_with(p, x, &acc);
    ay
}

/// The lift-off condition of the paper's appendix B: the new swing foot's vertical acceleration
/// at the symmetric double-support state, `ÿ(0) = −l sin(a) (θ̈1(0) + θ̈2(0))`. The gait is
/// admissible only if it is positive.
pub fn lift_off_acceleration<S: Scalar>(p: &Params<S>, half_phi: S, torso_rate: S) -> S {
    let x = symmetric_initial_state(half_phi, torso_rate);
    swing_foot_vertical_acceleration(p, &x)
}

/// The ground reaction force `(F_x, F_y)` on the stance foot, from the balance of linear momentum
/// of the whole mechanism: `F = Σ m_i a_i + (Σ m_i) g ŷ`. `F_y` is the normal force; a push-only
/// floor needs `F_y > 0`, and the friction it needs is `|F_x / F_y|`.
pub fn ground_reaction<S: Scalar>(p: &Params<S>, x: &[S]) -> [S; 2] {
    let acc = accelerations(p, x);
    ground_reaction_with(p, x, &acc)
}

/// [`ground_reaction`] given the angular accelerations already computed.
pub fn ground_reaction_with<S: Scalar>(p: &Params<S>, x: &[S], acc: &[S; 3]) -> [S; 2] {
    let (s1, c1) = x[0].sin_cos();
    let (s2, c2) = x[1].sin_cos();
    let (sp, cp) = x[2].sin_cos();
    let (u1sq, u2sq, u3sq) = (x[3].sqr(), x[4].sqr(), x[5].sqr());
    let ml = p.leg_mass.clone();
    let l = p.leg_length.clone();
    let pl = p.leg_com.clone();
    let mt = p.torso_mass.clone();
    let pt = p.torso_com.clone();
    // d/dt (θ̇ e'(θ)) = θ̈ e'(θ) − θ̇² e(θ), with e = (sin, −cos), e' = (cos, sin).
    // For the torso, e'(θ3) = −e'(ψ) and e(θ3) = −e(ψ).
    let stance = [
        acc[0].clone() * c1.clone() - u1sq.clone() * s1.clone(),
        acc[0].clone() * s1 + u1sq * c1,
    ];
    let swing = [
        acc[1].clone() * c2.clone() - u2sq.clone() * s2.clone(),
        acc[1].clone() * s2 + u2sq * c2,
    ];
    let torso = [
        acc[2].clone() * cp.clone() - u3sq.clone() * sp.clone(),
        acc[2].clone() * sp + u3sq * cp,
    ];
    // Σ m_i a_i = −(m_l (l − p_l) + m_l l + m_t l) stance + m_l p_l swing − m_t p_t torso.
    let g1 = ml.clone() * (l.clone() - pl.clone()) + (ml.clone() + mt.clone()) * l;
    let weight = (ml.clone() + ml.clone() + mt.clone()) * p.gravity.clone();
    let mlpl = ml * pl;
    let mtpt = mt * pt;
    let fx = -(g1.clone() * stance[0].clone()) + mlpl.clone() * swing[0].clone()
        - mtpt.clone() * torso[0].clone();
    let fy = -(g1 * stance[1].clone()) + mlpl * swing[1].clone() - mtpt * torso[1].clone() + weight;
    [fx, fy]
}

/// Total weight `(2 m_l + m_t) g`.
pub fn body_weight<S: Scalar>(p: &Params<S>) -> S {
    (p.leg_mass.clone() + p.leg_mass.clone() + p.torso_mass.clone()) * p.gravity.clone()
}

/// Hip position relative to the stance foot.
pub fn hip_position<S: Scalar>(p: &Params<S>, x: &[S]) -> [S; 2] {
    let (s1, c1) = x[0].sin_cos();
    [-(p.leg_length.clone() * s1), p.leg_length.clone() * c1]
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub(crate) fn paper() -> Params<f64> {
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

    #[test]
    fn reference_energy_at_the_reference_root() {
        let p = paper();
        let x = symmetric_initial_state(0.716_749_728_386_294, -7.431_206_019_534_281);
        let e = energy(&p, &x);
        assert!((e - 4.543_004_232_654_946).abs() < 1e-13, "{e}");
    }

    #[test]
    fn reference_lift_off_acceleration() {
        let p = paper();
        let l = lift_off_acceleration(&p, 0.716_749_728_386_294, -7.431_206_019_534_281);
        assert!((l - 0.478_913_734_009_567_7).abs() < 1e-12, "{l}");
    }

    #[test]
    fn inverse_is_an_inverse() {
        let m = [2.0, 3.0, 4.0, 0.5, -0.3, 0.2];
        let inv = inverse_sym3(&m);
        let r = [1.0, -2.0, 0.5];
        let x = apply_sym3(&inv, &r);
        let back = apply_sym3(&m, &x);
        for i in 0..3 {
            assert!((back[i] - r[i]).abs() < 1e-14);
        }
    }
}
