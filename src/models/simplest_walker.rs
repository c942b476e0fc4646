//! The simplest walking model (Garcia, Chatterjee, Ruina & Coleman, "The simplest walking model:
//! stability, complexity, and scaling", J. Biomech. Eng. 120, 1998): point feet, a point mass at
//! the hip, infinitesimal feet masses, nondimensional, one parameter, the slope `γ`.
//!
//! State `x = (θ, φ, θ̇, φ̇)`: `θ` the stance leg's angle from the slope normal, `φ` the angle
//! between the legs.
//! - Stance: `θ̈ = sin(θ − γ)`, `φ̈ = sin(θ − γ) + (θ̇² − cos(θ − γ)) sin φ`.
//! - Heelstrike: a zero of `g = φ − 2θ` with the swing foot ahead (`θ < 0`) and moving into the
//!   slope (`φ̇ − 2θ̇ > 0`); other zeros (the swing foot passing through the slope near midstance,
//!   scuffing, which the paper ignores) do not count.
//! - Plastic collision and exchange of legs: `θ⁺ = −θ⁻`, `φ⁺ = −2θ⁻`, `θ̇⁺ = cos(2θ⁻) θ̇⁻`,
//!   `φ̇⁺ = cos(2θ⁻)(1 − cos(2θ⁻)) θ̇⁻`.
//! - Unknowns: the state just after heelstrike, `(θ, θ̇)`, with `φ = 2θ` and
//!   `φ̇ = (1 − cos 2θ) θ̇` (the chart).

use crate::arith::scalar::Scalar;
use crate::models::model::Model;

/// The simplest walker; its one parameter is the slope `γ`.
#[derive(Clone, Copy, Debug, Default)]
pub struct SimplestWalker;

fn two<S: Scalar>() -> S {
    S::from_exact(2.0)
}

impl Model for SimplestWalker {
    fn variables(&self) -> Vec<String> {
        ["stance_angle", "leg_angle", "stance_rate", "leg_rate"]
            .map(String::from)
            .to_vec()
    }
    fn unknowns(&self) -> Vec<String> {
        ["stance_angle", "stance_rate"].map(String::from).to_vec()
    }
    fn parameters(&self) -> Vec<String> {
        vec!["slope".into()]
    }
    fn field<S: Scalar>(&self, p: &[S], x: &[S]) -> Vec<S> {
        let (s, c) = (x[0].clone() - p[0].clone()).sin_cos();
        let (sphi, _) = x[1].sin_cos();
        vec![
            x[2].clone(),
            x[3].clone(),
            s.clone(),
            s + (x[2].sqr() - c) * sphi,
        ]
    }
    fn section<S: Scalar>(&self, _p: &[S], x: &[S]) -> S {
        x[1].clone() - two::<S>() * x[0].clone()
    }
    fn counting_rule<S: Scalar>(&self, _p: &[S], x: &[S]) -> Vec<S> {
        vec![-x[0].clone(), x[3].clone() - two::<S>() * x[2].clone()]
    }
    fn reset<S: Scalar>(&self, _p: &[S], x: &[S]) -> Vec<S> {
        let (_, c2) = (two::<S>() * x[0].clone()).sin_cos();
        vec![
            -x[0].clone(),
            -(two::<S>() * x[0].clone()),
            c2.clone() * x[2].clone(),
            c2.clone() * (S::one() - c2) * x[2].clone(),
        ]
    }
    fn chart<S: Scalar>(&self, _p: &[S], u: &[S]) -> Vec<S> {
        let (_, c2) = (two::<S>() * u[0].clone()).sin_cos();
        vec![
            u[0].clone(),
            two::<S>() * u[0].clone(),
            u[1].clone(),
            (S::one() - c2) * u[1].clone(),
        ]
    }
    fn unchart<S: Scalar>(&self, _p: &[S], x: &[S]) -> Vec<S> {
        vec![x[0].clone(), x[2].clone()]
    }
}
