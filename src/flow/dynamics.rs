//! The dynamical systems the validated integrator can enclose.
//!
//! The integrator ([`crate::flow::enclose`]) needs only Taylor coefficients and the vector field, over
//! any coefficient [`Scalar`]. The walker supplies them from its mass-matrix form; explicit test
//! systems with closed-form solutions (harmonic oscillator, `ẋ = x²`, the pendulum) supply them
//! from a recorded right-hand side. The state has six components; the section is `x0 = 0` with
//! `x0` decreasing, and `H` reads components 1 and 2 there.

use crate::arith::scalar::Scalar;
use crate::flow::taylor::{Rec, StateSeries, Tape, TapeEval, WalkerSeries};
use crate::models::gomes_ruina::{self as model, Params};

/// A six-dimensional autonomous system with parameters.
pub trait Dynamics: Sync {
    /// Taylor coefficients `0..=order+1` of the solution through `x0`.
    ///
    /// # Soundness
    /// Over an interval type, the coefficients of every solution from `x0` must be enclosed.
    fn series<C: Scalar>(&self, params: &Params<C>, x0: &[C; 6], order: usize) -> StateSeries<C>;

    /// The vector field.
    fn vector_field<C: Scalar>(&self, params: &Params<C>, x: &[C; 6]) -> [C; 6];

    /// The ground reaction `(F_x, F_y)` on the stance foot, for systems that have one.
    fn ground_reaction<C: Scalar>(&self, _params: &Params<C>, _x: &[C; 6]) -> Option<[C; 2]> {
        None
    }

    /// A conserved energy, for systems that have one.
    fn energy<C: Scalar>(&self, _params: &Params<C>, _x: &[C; 6]) -> Option<C> {
        None
    }
}

/// The walker in single stance.
#[derive(Default)]
pub struct Walker {
    series: WalkerSeries,
}

impl Walker {
    /// Record the walker's equations.
    pub fn new() -> Self {
        Walker {
            series: WalkerSeries::new(),
        }
    }
}

impl Dynamics for Walker {
    fn series<C: Scalar>(&self, params: &Params<C>, x0: &[C; 6], order: usize) -> StateSeries<C> {
        self.series.series(params, x0, order)
    }
    fn vector_field<C: Scalar>(&self, params: &Params<C>, x: &[C; 6]) -> [C; 6] {
        model::vector_field(params, x)
    }
    fn ground_reaction<C: Scalar>(&self, params: &Params<C>, x: &[C; 6]) -> Option<[C; 2]> {
        Some(model::ground_reaction(params, x))
    }
    fn energy<C: Scalar>(&self, params: &Params<C>, x: &[C; 6]) -> Option<C> {
        Some(model::energy(params, x))
    }
}

/// An explicit system `ẋ = f(x)` recorded once from generic code; its series follow from
/// `x_[k+1] = f(x)_[k] / (k + 1)`.
pub struct Explicit {
    tape: Tape,
}

impl Explicit {
    /// Record `f` (six outputs) over six variables.
    pub fn new(f: impl FnOnce(&Params<Rec>, &[Rec]) -> [Rec; 6]) -> Self {
        Explicit {
            tape: Tape::record(6, |p, x| f(p, x).to_vec()),
        }
    }
}

impl Dynamics for Explicit {
    fn series<C: Scalar>(&self, params: &Params<C>, x0: &[C; 6], order: usize) -> StateSeries<C> {
        let mut ev = TapeEval::new(&self.tape, params, order + 1);
        let mut coef: Vec<[C; 6]> = vec![std::array::from_fn(|_| C::zero()); order + 2];
        coef[0] = x0.clone();
        for (i, v) in x0.iter().enumerate() {
            ev.set_var(i, 0, v.clone());
        }
        for k in 0..=order {
            ev.eval_order(k);
            let inv = C::one() / C::from_exact((k + 1) as f64);
            for i in 0..6 {
                // Constant outputs keep zero coefficients above order 0.
                let next = ev.output(i)[k].clone() * inv.clone();
                if k < order {
                    ev.set_var(i, k + 1, next.clone());
                }
                coef[k + 1][i] = next;
            }
        }
        StateSeries { coef }
    }

    fn vector_field<C: Scalar>(&self, params: &Params<C>, x: &[C; 6]) -> [C; 6] {
        let mut ev = TapeEval::new(&self.tape, params, 0);
        for (i, v) in x.iter().enumerate() {
            ev.set_var(i, 0, v.clone());
        }
        ev.eval_order(0);
        std::array::from_fn(|i| ev.output(i)[0].clone())
    }
}
