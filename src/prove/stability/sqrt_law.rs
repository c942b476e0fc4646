//! The coefficient `c0` of the minimum foot height near touchdown, per perturbation direction,
//! from the derivatives of section maps (a forward and a time-reversed C¹ run), and the
//! square-root law's coefficient `k`.

use super::*;

/// The certified coefficient `c0` and square-root coefficient `k` of one direction.
#[derive(Clone, Debug)]
pub struct CertifiedSqrt {
    pub direction: Direction,
    /// `H_d`: the derivative of `(θ2, ψ)` at midstance along the direction.
    pub dh: [I; 2],
    pub c0: I,
    /// `k = |α| √(|c0|/A)`, exponent ½.
    pub k: I,
    /// The side `sign(c0)` on which the foot crosses, when `c0` excludes zero.
    pub crossing_side: Option<f64>,
}

/// The section function `g = ψ + 2(θ1 + θ2) + θ̇1/4` of the backward run, and coordinates
/// `z = (−g, θ1, θ2, ψ, θ̇2, ψ̇)`; `x(z)` has `θ̇1 = −4 z0 − 4 z3 − 8 (z1 + z2)`.
pub(super) fn backward_x_of_z<S: Scalar>(z: &[S]) -> State<S> {
    let four = S::from_exact(4.0);
    let eight = S::from_exact(8.0);
    let u1 = -(four.clone() * z[0].clone())
        - four * z[3].clone()
        - eight * (z[1].clone() + z[2].clone());
    [
        z[1].clone(),
        z[2].clone(),
        z[3].clone(),
        u1,
        z[4].clone(),
        z[5].clone(),
    ]
}

pub(super) fn backward_z_of_x<S: Scalar>(x: &[S]) -> [S; 6] {
    let two = S::from_exact(2.0);
    let quarter = S::from_exact(0.25);
    let g = x[2].clone() + two * (x[0].clone() + x[1].clone()) + quarter * x[3].clone();
    [
        -g,
        x[0].clone(),
        x[1].clone(),
        x[2].clone(),
        x[4].clone(),
        x[5].clone(),
    ]
}

/// The time-reversed walker in the coordinates of [`backward_x_of_z`]: `dz/ds = −(dz/dt)`.
pub(super) fn backward_dynamics() -> Explicit {
    Explicit::new(|p, z| {
        let x = backward_x_of_z(z);
        let f = model::vector_field(p, &x);
        let two = Rec::from_exact(2.0);
        let quarter = Rec::from_exact(0.25);
        // d(−g)/ds = +dg/dt.
        let dg = f[2] + two * (f[0] + f[1]) + quarter * f[3];
        [dg, -f[0], -f[1], -f[2], -f[4], -f[5]]
    })
}

/// Certify `c0` (and `k`) for every direction (see the module documentation).
///
/// # Errors
/// A failed enclosure.
pub fn certify_sqrt_law(
    params: &Params<I>,
    settings: &EncloseSettings,
    root_box: [I; 2],
    touchdown: &CertifiedTouchdown,
) -> Result<(Vec<CertifiedSqrt>, [I; 2]), EncloseError> {
    let x0 = model::symmetric_initial_state(root_box[0], root_box[1]);
    let mut e_aw = [[0.0; 2]; 6];
    e_aw[0][0] = 1.0;
    e_aw[1][0] = -1.0;
    e_aw[5][1] = 1.0;
    let mut e_rates = [[0.0; 2]; 6];
    e_rates[3][0] = 1.0;
    e_rates[4][0] = 1.0;
    e_rates[3][1] = 1.0;
    let enc = FlowEncloser::new(params, settings.clone());
    let (aw, rates) = std::thread::scope(|s| {
        let r = s.spawn(|| enc.enclose_section(&x0, &e_rates, true, |_| {}));
        let aw = enc.enclose_section(&x0, &e_aw, true, |_| {});
        (aw, r.join().expect("the enclosure thread does not panic"))
    });
    let (aw, rates) = (aw?, rates?);
    let dh_aw = aw.dh.expect("C¹");
    let dh_rates = rates.dh.expect("C¹");
    // ∂F at the midstance: the backward run from the midstance box.
    let y0 = aw.state_at_section;
    let z0: IVec = backward_z_of_x(&y0);
    let mut e_back = [[0.0; 2]; 6];
    e_back[0][0] = -2.0; // e_θ2: z0 = −g changes by −2, z2 by 1
    e_back[2][0] = 1.0;
    e_back[0][1] = -1.0; // e_ψ: z0 changes by −1, z3 by 1
    e_back[3][1] = 1.0;
    let back = FlowEncloser::with_dynamics(backward_dynamics(), params, settings.clone())
        .enclose_section(&z0, &e_back, true, |_| {})?;
    let dhb = back.dh.expect("C¹");
    let (s1, _) = back.h[0].sin_cos();
    let (s2, _) = back.h[1].sin_cos();
    let l = params.leg_length;
    let df: [I; 2] = std::array::from_fn(|j| -(l * s1 * dhb[0][j]) + l * s2 * dhb[1][j]);
    let two = I::from_exact(2.0);
    let out = Direction::ALL
        .iter()
        .map(|&d| {
            let col = |m: &[[I; 2]; 2], j: usize| [m[0][j], m[1][j]];
            let dh = match d {
                Direction::HalfPhi => col(&dh_aw, 0),
                Direction::TorsoRate => col(&dh_aw, 1),
                Direction::LegRates => col(&dh_rates, 0),
                Direction::StanceRate => col(&dh_rates, 1),
            };
            let c0 = two * (df[0] * dh[0] + df[1] * dh[1]);
            let k =
                touchdown.acceleration_norm * (c0.abs() / touchdown.quadratic_coefficient).sqrt();
            let crossing_side = if c0.is_certainly_positive() {
                Some(1.0)
            } else if c0.is_certainly_negative() {
                Some(-1.0)
            } else {
                None
            };
            CertifiedSqrt {
                direction: d,
                dh,
                c0,
                k,
                crossing_side,
            }
        })
        .collect();
    Ok((out, df))
}
