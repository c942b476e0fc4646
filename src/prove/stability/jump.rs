//! The gait's orbit continued through the tangency without a collision, to the next landing of
//! the swing foot, and the collision there: the jump of the step-to-step map.

use super::*;

/// The offset `c` of the continuation run's section `θ1 + θ2 = −c` (exact: 2⁻³⁰).
pub(super) const JUMP_OFFSET: f64 = 1.0 / 1_073_741_824.0;

/// Coordinates of the continuation run: `z = (θ1 + θ2 + c, θ2, ψ, θ̇1 + θ̇2, θ̇2, ψ̇)`.
pub(super) fn jump_x_of_z<S: Scalar>(z: &[S]) -> State<S> {
    let c = S::from_exact(JUMP_OFFSET);
    [
        z[0].clone() - c - z[1].clone(),
        z[1].clone(),
        z[2].clone(),
        z[3].clone() - z[4].clone(),
        z[4].clone(),
        z[5].clone(),
    ]
}

pub(super) fn jump_dynamics() -> Explicit {
    Explicit::new(|p, z| {
        let x = jump_x_of_z(z);
        let f = model::vector_field(p, &x);
        [z[3], z[4], z[5], f[3] + f[4], f[4], f[5]]
    })
}

/// The certified landing of the gait's orbit continued through the tangency.
#[derive(Clone, Debug)]
pub struct CertifiedJump {
    /// Time of the landing after the tangency, `s_J`.
    pub landing_delay: I,
    pub landing_state: IVec,
    pub foot_ahead: I,
    pub impact_velocity: [I; 2],
    pub impact_speed: I,
    /// The speed into the ground at the landing, `−v_y` (most of the impact speed is tangential).
    pub normal_approach_speed: I,
    /// The ground's impulse on the landing foot; `P_y < 0` means the landing itself needs an
    /// adhesive (pulling) impulse.
    pub impulse: [I; 2],
    pub energy_lost: I,
    pub post_state: IVec,
    /// `max_i mig(x⁺_i − x*_i)` over the root box: a lower bound of `‖x⁺ − x*‖∞`.
    pub deviation_lower: f64,
    /// The index of the state component that gives the bound.
    pub deviation_component: usize,
}

/// Enclose the gait's continuation through the tangential touchdown to the next landing of the
/// swing foot (in front), and the collision there (see the module documentation).
///
/// # Errors
/// A failed enclosure or a failed check, as a message.
pub fn certify_jump(
    params: &Params<I>,
    settings: &EncloseSettings,
    root_box: [I; 2],
    min_foot_ahead: f64,
    hip_min: f64,
) -> Result<CertifiedJump, String> {
    let c = I::from_exact(JUMP_OFFSET);
    // R x0 = (−a, a, 0, 0, 0, w): θ1 + θ2 = 0 and θ̇1 + θ̇2 = 0 exactly.
    let z0: IVec = [c, root_box[0], I::zero(), I::zero(), I::zero(), root_box[1]];
    let enc = FlowEncloser::with_dynamics(jump_dynamics(), params, settings.clone());
    let e = enc
        .enclose_section(&z0, &[[0.0; 2]; 6], false, |_| {})
        .map_err(|e| format!("the continuation through the tangency: {e}"))?;
    let n = e.steps.len();
    let l = params.leg_length;
    let ahead_min = l * I::of_shortest_decimal(min_foot_ahead);
    let two_pi = I::pi() * I::from_exact(2.0);
    for (k, s) in e.steps.iter().enumerate() {
        let x = jump_x_of_z(&s.apriori);
        // sign h = sign(θ1 + θ2) needs θ2 − θ1 ∈ (0, 2π).
        let spread = x[1] - x[0];
        if !(spread.is_certainly_positive() && (two_pi - spread).is_certainly_positive()) {
            return Err(format!(
                "step {k}: the legs' spread {spread} is not in (0, 2π)"
            ));
        }
        let (hip, top) = hybrid::fall_heights(params, &x);
        if !((hip - l * I::of_shortest_decimal(hip_min)).is_certainly_positive()
            && top.is_certainly_positive())
        {
            return Err(format!(
                "step {k}: a fall is not excluded (hip {hip}, torso top {top})"
            ));
        }
        if k == 0 {
            sigma_positive_first_step(params, &z0, s.h, &s.apriori, settings.order)?;
        } else if k + 1 < n && !(s.apriori[0] - c).is_certainly_positive() {
            return Err(format!(
                "step {k}: θ1 + θ2 ∈ {} is not certainly positive",
                s.apriori[0] - c
            ));
        }
    }
    // The landing σ = 0 precedes the hit σ = −c by Δ ∈ c / [−σ̇] over the last step.
    let rate = -e.transversal_rate;
    let delta = c / rate;
    let last = jump_x_of_z(&e.steps[n - 1].apriori);
    let f = model::vector_field(params, &last);
    let hit = jump_x_of_z(&e.state_at_section);
    let landing_state: IVec = std::array::from_fn(|i| hit[i] - delta * f[i]);
    let landing_time = e.crossing_time - delta;
    let foot_ahead = hybrid::foot_ahead(params, &landing_state);
    if !(foot_ahead - ahead_min).is_certainly_positive() {
        return Err(format!(
            "the landing foot is {foot_ahead} in front, not certainly more than {min_foot_ahead}"
        ));
    }
    let imp = hybrid::collision(params, &landing_state);
    let x0 = model::symmetric_initial_state(root_box[0], root_box[1]);
    let (mut best, mut comp) = (0.0, 0);
    for (i, (post, start)) in imp.post.iter().zip(&x0).enumerate() {
        let m = (*post - *start).mig();
        if m > best {
            best = m;
            comp = i;
        }
    }
    let v = imp.impact_velocity;
    Ok(CertifiedJump {
        landing_delay: landing_time,
        landing_state,
        foot_ahead,
        impact_speed: (v[0].sqr() + v[1].sqr()).sqrt(),
        normal_approach_speed: -v[1],
        impulse: imp.impulse,
        impact_velocity: v,
        energy_lost: imp.energy_lost,
        post_state: imp.post,
        deviation_lower: best,
        deviation_component: comp,
    })
}

/// `σ = θ1 + θ2 > 0` on `(0, h]` of the continuation's first step, from its Taylor polynomial:
/// `σ(s) = s² (σ_2 + σ_3 s + … + σ_p s^{p−2} + R s^{p−1})` with `σ_0 = σ_1 = 0` exactly (the
/// start is `R x0`), the coefficients enclosed over the start box and the Lagrange remainder
/// coefficient `R = σ_[p+1](Y)` over the step's a-priori box `Y`; the bracket is evaluated in
/// interval arithmetic on 64 pieces of `[0, h]`.
pub(super) fn sigma_positive_first_step(
    params: &Params<I>,
    z0: &IVec,
    h: f64,
    y: &IVec,
    p: usize,
) -> Result<(), String> {
    use crate::flow::dynamics::Dynamics;
    let dynamics = jump_dynamics();
    let s = dynamics.series(params, z0, p);
    let c = I::from_exact(JUMP_OFFSET);
    let s0 = s.coef[0][0] - c;
    let s1 = s.coef[1][0];
    if !(s0.inf() == 0.0 && s0.sup() == 0.0 && s1.inf() == 0.0 && s1.sup() == 0.0) {
        return Err(format!("σ(0) = {s0}, σ'(0) = {s1} are not exactly zero"));
    }
    let r = dynamics.series(params, y, p).coef[p + 1][0];
    let pieces = 64;
    for i in 0..pieces {
        let lo = h * i as f64 / pieces as f64;
        let hi = h * (i + 1) as f64 / pieces as f64;
        let t = I::new(lo, hi).ok_or("bad step")?;
        let mut q = r;
        for k in (2..=p).rev() {
            q = q * t + s.coef[k][0];
        }
        if !q.is_certainly_positive() {
            return Err(format!(
                "σ(s)/s² ∈ {q} on s ∈ {t} of the first step is not certainly positive"
            ));
        }
    }
    Ok(())
}
