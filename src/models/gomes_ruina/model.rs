//! The Gomes–Ruina walker as a [`Model`] of the library: the same equations as the walker's own
//! engine ([`crate::flow::enclose`]), shot by the generic pipeline ([`crate::flow::poincare`],
//! [`crate::prove::fixed_point`]).
//!
//! - State `(θ1, θ2, ψ, θ̇1, θ̇2, ψ̇)`, `ψ = θ3 − π`; the field is [`super::vector_field`], and
//!   its series come from the mass-matrix form [`super::mass_matrix_and_rhs`], as in the engine.
//! - Chart: the symmetric double-support state [`super::symmetric_initial_state`] of
//!   `(half_phi, torso_rate)`.
//! - Section `θ1 = 0` with `θ1` decreasing (`g = −θ1` increasing): the first zero counts, as the
//!   walker's engine proves `θ1 > 0` before it.
//! - Symmetric shooting ([`Model::symmetric`]): the residual is `H = (θ2, ψ)` at the section,
//!   zero exactly when the state there is fixed by the walker's reversor (time reversal with the
//!   legs swapped), so that a zero is half of a symmetric gait.
//!
//! The paper's conditions (lift-off, contact, clearance), the stability of the full step, the
//! theorems and the continuation are the walker engine's; through this model the library proves
//! the gait's existence, its uniqueness in the box and its half period.

use super::{mass_matrix_and_rhs, symmetric_initial_state, vector_field, Params, PARAM_NAMES};
use crate::arith::scalar::Scalar;
use crate::models::model::Model;

/// The Gomes–Ruina walker in single stance, shot from the symmetric state to the section.
#[derive(Clone, Copy, Debug, Default)]
pub struct GomesRuina;

fn params<S: Scalar>(p: &[S]) -> Params<S> {
    Params::from_array(std::array::from_fn(|i| p[i].clone()))
}

impl Model for GomesRuina {
    fn variables(&self) -> Vec<String> {
        [
            "theta1",
            "theta2",
            "psi",
            "theta1_rate",
            "theta2_rate",
            "psi_rate",
        ]
        .map(String::from)
        .to_vec()
    }
    fn unknowns(&self) -> Vec<String> {
        ["half_phi", "torso_rate"].map(String::from).to_vec()
    }
    fn parameters(&self) -> Vec<String> {
        PARAM_NAMES.map(String::from).to_vec()
    }
    fn field<S: Scalar>(&self, p: &[S], x: &[S]) -> Vec<S> {
        vector_field(&params(p), x).to_vec()
    }
    fn mass_matrix<S: Scalar>(&self, p: &[S], x: &[S]) -> Option<Vec<S>> {
        let ([m11, m22, m33, m12, m13, m23], v) =
            mass_matrix_and_rhs(&params(p), &x[0..3], &x[3..6]);
        let m = [
            m11,
            m12.clone(),
            m13.clone(),
            m12,
            m22,
            m23.clone(),
            m13,
            m23,
            m33,
        ];
        Some(m.into_iter().chain(v).collect())
    }
    fn section<S: Scalar>(&self, _p: &[S], x: &[S]) -> S {
        -x[0].clone()
    }
    fn chart<S: Scalar>(&self, _p: &[S], u: &[S]) -> Vec<S> {
        symmetric_initial_state(u[0].clone(), u[1].clone()).to_vec()
    }
    fn unchart<S: Scalar>(&self, _p: &[S], x: &[S]) -> Vec<S> {
        vec![x[1].clone(), x[2].clone()]
    }
    fn symmetric(&self) -> bool {
        true
    }
}
