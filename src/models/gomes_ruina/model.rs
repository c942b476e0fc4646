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
//! - Conditions ([`Model::conditions`]): the paper's lift-off (the new swing foot's vertical
//!   acceleration positive at the start: required), and two it never checked, reported: the
//!   stance foot's normal force along the half step (a push-only floor needs it positive) and
//!   the swing foot's height (zero at lift-off, so it is never proved positive; a certainly
//!   negative value proves scuffing).
//!
//! Through this model the library proves the gait's existence, its uniqueness in the box, its
//! half period and the conditions above; its certificates also claim the full step's
//! instability ([`crate::prove::full_step`]: the walker's tangential-touchdown argument over
//! this proof). Its continuation is the walker engine's (`continue` on a model file of this
//! kind runs it, [`super::params::ParamFile::parse_model_file`]).

use super::{
    accelerations, ground_reaction_with, mass_matrix_and_rhs, swing_foot_acceleration_with,
    swing_foot_height, symmetric_initial_state, vector_field, Params, PARAM_NAMES,
};
use crate::arith::scalar::Scalar;
use crate::models::model::{Condition, Model, Where};

/// The model kind of parameter files that name this model (`[model] kind`).
pub const KIND: &str = "gomes-ruina";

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
    fn conditions(&self) -> Vec<Condition> {
        let condition = |name: &str, at, required, meaning: &str| Condition {
            name: name.into(),
            at,
            required,
            meaning: meaning.into(),
        };
        vec![
            condition(
                "lift_off_acceleration",
                Where::Start,
                true,
                "the new swing foot's vertical acceleration at lift-off",
            ),
            condition(
                "stance_normal_force",
                Where::Along,
                false,
                "the normal force on the stance foot",
            ),
            condition(
                "swing_foot_height",
                Where::Along,
                false,
                "the swing foot's height above the ground",
            ),
        ]
    }
    fn condition_values<S: Scalar>(&self, p: &[S], x: &[S]) -> Vec<S> {
        let p = params(p);
        let acc = accelerations(&p, x);
        let [_, vertical] = swing_foot_acceleration_with(&p, x, &acc);
        let [_, normal] = ground_reaction_with(&p, x, &acc);
        vec![vertical, normal, swing_foot_height(&p, x)]
    }
}
