//! The model interface: what a system supplies for its periodic orbits to be proved.
//!
//! A model is an autonomous ODE `ẋ = f(p, x)` of any dimension (optionally also in mass-matrix
//! form `M(q) q̈ = v`, which makes its Taylor series cheaper), a section `g(x) = 0` crossed with
//! `g` increasing, an optional rule a crossing must satisfy to count, an optional reset applied at
//! the section, and a chart from the unknowns of the fixed-point problem to a state. The periodic
//! orbit is a zero of
//!
//! ```text
//! F(u) = unchart(reset(P(chart(u)))) − u,
//! ```
//!
//! with `P` the flow to the first counting crossing. A model with a reversor (a symmetric orbit,
//! as the Gomes–Ruina walker's) instead says [`Model::symmetric`]: its `unchart` is then the
//! residual `H(x)`, zero exactly where the state at the section is fixed by the reversor, and
//! the orbit is a zero of `F(u) = H(reset(P(chart(u))))`: half of the period, shot from one
//! symmetric state to the next. The pipeline poses it as the fixed point of
//! `G(u) = u + F(u)` (the same zeros, `DG = I + DF`), so that every consumer of a fixed point
//! serves both; the eigenvalues of `DG` are then not the orbit's multipliers, and its stability
//! is left undecided.
//!
//! Every method is written once over
//! [`Scalar`] and recorded into a [`Tape`] ([`ModelTapes::record`]); the validated pipeline
//! ([`crate::flow::poincare`], [`crate::prove::fixed_point`]) replays the tapes over intervals,
//! duals of intervals and Taylor coefficients.
//!
//! # What a model must guarantee for the proofs to be sound
//! - Each method is one function of its arguments, the same for every scalar: no branch on
//!   values (a branch would be recorded for the recording point only), no state, no `mag()` in a
//!   formula.
//! - Constants are exact (`S::from_exact` of a double, or a parameter enclosed from its decimal).
//! - A condition's quantity ([`Model::condition_values`]) is, like every method, one function of
//!   the state; a verdict on it is a statement about that function along the map as written
//!   (for `along`, from the start to the counted crossing, before the reset).
//! - `unchart(chart(u)) = u` where the orbit is sought, and `unchart` after `reset` reads the
//!   unknowns of the next step; the proof is of the map as written, so a wrong chart proves a
//!   different map, never a false theorem about the one written.

use crate::arith::scalar::Scalar;
use crate::arith::tape::{Rec, Tape};

/// A model written once over [`Scalar`]. See the module documentation for what it must guarantee.
pub trait Model: Sync {
    /// The names of the state variables (their number is the dimension).
    fn variables(&self) -> Vec<String>;

    /// The names of the unknowns of the fixed-point problem.
    fn unknowns(&self) -> Vec<String>;

    /// The names of the parameters, in the order of the `p` slices.
    fn parameters(&self) -> Vec<String>;

    /// The vector field `f(p, x)`.
    fn field<S: Scalar>(&self, p: &[S], x: &[S]) -> Vec<S>;

    /// The same field in mass-matrix form `M(p, q) q̈ = v(p, q, q̇)`, for a state `x = (q, q̇)` of
    /// even dimension `2k`: the `k²` entries of `M` (row by row; symmetric positive definite)
    /// followed by the `k` entries of `v`. `None` (the default) for an explicit field.
    ///
    /// When given, every Taylor series is computed from it: `M q̈ = v` is solved order by order
    /// with the inverse of `M`'s value, which costs far less than replaying a solve recorded
    /// inside [`Model::field`]. For the proofs to be sound, `field` must be the same function,
    /// `(q̇, M⁻¹ v)`: the crossing and the transversality use it.
    fn mass_matrix<S: Scalar>(&self, _p: &[S], _x: &[S]) -> Option<Vec<S>> {
        None
    }

    /// The section function; a crossing is a zero at which it increases.
    fn section<S: Scalar>(&self, p: &[S], x: &[S]) -> S;

    /// Quantities that must all be positive for a zero of the section to count (for example the
    /// swing foot ahead). Zeros where one is certainly not positive are passed over.
    fn counting_rule<S: Scalar>(&self, _p: &[S], _x: &[S]) -> Vec<S> {
        Vec::new()
    }

    /// The reset applied at the counted crossing (identity by default).
    fn reset<S: Scalar>(&self, _p: &[S], x: &[S]) -> Vec<S> {
        x.to_vec()
    }

    /// The state the unknowns `u` stand for.
    fn chart<S: Scalar>(&self, p: &[S], u: &[S]) -> Vec<S>;

    /// The unknowns read from a state (after the reset); for a [`Model::symmetric`] model, the
    /// residual `H(x)` (as many outputs as unknowns).
    fn unchart<S: Scalar>(&self, p: &[S], x: &[S]) -> Vec<S>;

    /// Whether `unchart` is a symmetry residual: the orbit is then a zero of
    /// `H(reset(P(chart(u))))`, half of a symmetric orbit (the reversor's fixed states at both
    /// ends), not a fixed point of the return map.
    fn symmetric(&self) -> bool {
        false
    }

    /// The physical conditions the model asks to be certified, each a quantity that must be
    /// positive ([`Condition`]); empty by default. Their values are [`Model::condition_values`],
    /// in the same order.
    fn conditions(&self) -> Vec<Condition> {
        Vec::new()
    }

    /// The conditions' quantities at the state `x`, one per [`Model::conditions`] entry.
    fn condition_values<S: Scalar>(&self, _p: &[S], _x: &[S]) -> Vec<S> {
        Vec::new()
    }
}

/// Where a condition's quantity must be positive.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Where {
    /// At the initial state `chart(u)`, for every `u` of the box.
    Start,
    /// Along the whole segment of the orbit from the initial state to the counted crossing
    /// (before the reset), for every initial state of the box.
    Along,
}

impl Where {
    /// The word documents use: `start` or `along`.
    pub fn word(self) -> &'static str {
        match self {
            Where::Start => "start",
            Where::Along => "along",
        }
    }
}

/// A physical condition of a model: a quantity of the state that must be positive, at the start
/// or along the orbit. A certificate proves it holds (a positive lower bound), proves it fails
/// (the quantity certainly not positive at the start, or over a time interval certainly on the
/// orbit), or says neither.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Condition {
    /// A name for documents: lowercase words joined by `_`.
    pub name: String,
    /// Where the quantity must be positive.
    pub at: Where,
    /// Whether the orbit is admissible only when it holds (else it is reported, as the walker's
    /// unilateral contact, which the paper does not ask for).
    pub required: bool,
    /// What the quantity is, for statements (a noun phrase).
    pub meaning: String,
}

/// A model method as the recorder calls it: parameters and inputs to outputs.
type Method<'a> = dyn Fn(&[Rec], &[Rec]) -> Vec<Rec> + 'a;

/// A model's methods recorded once, the form every validated computation uses.
#[derive(Clone, Debug)]
pub struct ModelTapes {
    /// `f`: `n` outputs over the `n` state variables.
    pub field: Tape,
    /// The mass-matrix form ([`Model::mass_matrix`]), when the model gives one: `k² + k`
    /// outputs over the `n = 2k` state variables.
    pub mass: Option<Tape>,
    /// `g`: one output.
    pub section: Tape,
    /// The counting rule: its quantities as outputs (possibly none).
    pub rule: Tape,
    /// The reset: `n` outputs.
    pub reset: Tape,
    /// The chart: `n` outputs over the `m` unknowns.
    pub chart: Tape,
    /// The inverse chart: `m` outputs over the state.
    pub unchart: Tape,
    /// State variable names.
    pub variables: Vec<String>,
    /// Unknown names.
    pub unknowns: Vec<String>,
    /// Parameter names.
    pub parameters: Vec<String>,
    /// Whether the reset is more than the identity.
    pub has_reset: bool,
    /// Whether `unchart` is a symmetry residual ([`Model::symmetric`]).
    pub symmetric: bool,
    /// The conditions' quantities ([`Model::condition_values`]): one output per condition.
    pub condition_values: Tape,
    /// The conditions ([`Model::conditions`]).
    pub conditions: Vec<Condition>,
}

impl ModelTapes {
    /// Record every method of `model`.
    ///
    /// # Panics
    /// If a method returns the wrong number of outputs (a programming error in the model).
    pub fn record<M: Model>(model: &M) -> ModelTapes {
        let variables = model.variables();
        let unknowns = model.unknowns();
        let parameters = model.parameters();
        let (n, m, np) = (variables.len(), unknowns.len(), parameters.len());
        let tape = |inputs: usize, outputs: usize, f: &Method| {
            let t = Tape::record_with(np, inputs, |p, x| f(p, x));
            assert!(
                outputs == usize::MAX || t.outputs.len() == outputs,
                "model method returned {} values, expected {outputs}",
                t.outputs.len()
            );
            t
        };
        let reset = tape(n, n, &|p, x| model.reset(p, x));
        let mut given = true;
        let mass = Tape::record_with(np, n, |p, x| {
            model.mass_matrix(p, x).unwrap_or_else(|| {
                given = false;
                Vec::new()
            })
        });
        let k = n / 2;
        assert!(
            !given || (n % 2 == 0 && mass.outputs.len() == k * k + k),
            "model mass matrix returned {} values for {n} state variables",
            mass.outputs.len()
        );
        let has_reset = reset
            .outputs
            .iter()
            .enumerate()
            .any(|(i, &node)| node != np + i);
        let conditions = model.conditions();
        let condition_values = tape(n, conditions.len(), &|p, x| model.condition_values(p, x));
        ModelTapes {
            condition_values,
            conditions,
            has_reset,
            symmetric: model.symmetric(),
            field: tape(n, n, &|p, x| model.field(p, x)),
            mass: given.then_some(mass),
            section: tape(n, 1, &|p, x| vec![model.section(p, x)]),
            rule: tape(n, usize::MAX, &|p, x| model.counting_rule(p, x)),
            reset,
            chart: tape(m, n, &|p, u| model.chart(p, u)),
            unchart: tape(n, m, &|p, x| model.unchart(p, x)),
            variables,
            unknowns,
            parameters,
        }
    }

    /// The state dimension.
    pub fn dim(&self) -> usize {
        self.variables.len()
    }

    /// The number of unknowns.
    pub fn n_unknowns(&self) -> usize {
        self.unknowns.len()
    }
}
