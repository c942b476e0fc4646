//! Taylor coefficients of the walker's flow, from the model's own generic code.
//!
//! The model is recorded once into a [`Tape`] ([`crate::arith::tape`]) and the tape is replayed
//! order by order over any coefficient [`Scalar`]. This is automatic differentiation of the
//! model itself, as TaylorIntegration.jl's `@taylorize` and
//! CAPD's DAG maps do it: the whole series up to order p costs O(p²) per operation, not O(p³).
//!
//! # The mass-matrix series solve
//!
//! With `q̇ = u` and `M(q) u̇ = v(q, u)`, the coefficients satisfy (ALGORITHMS.md §1)
//!
//! ```text
//! a_[k] = M_[0]⁻¹ ( v_[k] − Σ_{j=1..k} M_[j] a_[k−j] ),   u_[k+1] = a_[k]/(k+1),   q_[k+1] = u_[k]/(k+1)
//! ```
//!
//! `M_[0]⁻¹` is formed once per series (by the adjugate, [`crate::models::gomes_ruina::inverse_sym3`]).
//!
//! # Soundness
//! Every coefficient is computed by the coefficient type's own arithmetic. For an interval type,
//! the coefficients therefore enclose the true Taylor coefficients of every solution starting in
//! the initial enclosure, for every parameter value in the parameter enclosures.

use crate::arith::scalar::Scalar;
use crate::models::gomes_ruina::{self as model, Params};
use num_traits::{One, Zero};
use std::ops::{Add, Div, Mul, Neg, Sub};

pub use crate::arith::tape::{
    product_coefficient, quotient_coefficient, sin_cos_coefficient, sqrt_coefficient,
    square_coefficient, Op, Rec, Tape, TapeEval,
};

impl Tape {
    /// Record `f` evaluated on `n_vars` variables and the walker's parameters.
    pub fn record(n_vars: usize, f: impl FnOnce(&Params<Rec>, &[Rec]) -> Vec<Rec>) -> Tape {
        Tape::record_with(model::PARAM_NAMES.len(), n_vars, |p, x| {
            let params = Params::from_array(std::array::from_fn(|i| p[i]));
            f(&params, x)
        })
    }

    /// The walker's `M(q)` (six packed entries) and `v(q, u)`, as outputs 0..6 and 6..9, over the
    /// variables `(θ1, θ2, ψ, θ̇1, θ̇2, ψ̇)`.
    pub fn walker() -> Tape {
        Tape::record(6, |p, x| {
            let (m, v) = model::mass_matrix_and_rhs(p, &x[0..3], &x[3..6]);
            m.into_iter().chain(v).collect()
        })
    }
}

impl<'t, C: Scalar> TapeEval<'t, C> {
    /// Prepare to compute coefficients 0..=max_order with the given parameter values.
    pub fn new(tape: &'t Tape, params: &Params<C>, max_order: usize) -> Self {
        Self::with_params(tape, &params.to_array(), max_order)
    }
}

/// Taylor coefficients `x[k][i]` of the walker's state, `k = 0..=order+1`.
#[derive(Clone, Debug)]
pub struct StateSeries<C> {
    pub coef: Vec<[C; 6]>,
}

impl<C: Scalar> StateSeries<C> {
    /// The polynomial `Σ_{k ≤ n} x_[k] h^k` by Horner's rule, for `n` = `upto`.
    pub fn eval(&self, h: &C, upto: usize) -> [C; 6] {
        let mut s = self.coef[upto].clone();
        for k in (0..upto).rev() {
            for i in 0..6 {
                s[i] = s[i].clone() * h.clone() + self.coef[k][i].clone();
            }
        }
        s
    }

    /// The derivative of the polynomial of degree `upto` at `h`.
    pub fn eval_derivative(&self, h: &C, upto: usize) -> [C; 6] {
        let mut s: [C; 6] =
            std::array::from_fn(|i| C::from_exact(upto as f64) * self.coef[upto][i].clone());
        for k in (1..upto).rev() {
            for i in 0..6 {
                s[i] = s[i].clone() * h.clone() + C::from_exact(k as f64) * self.coef[k][i].clone();
            }
        }
        s
    }
}

/// Computes walker state series with one tape and reusable work space.
pub struct WalkerSeries {
    tape: Tape,
}

impl Default for WalkerSeries {
    fn default() -> Self {
        Self::new()
    }
}

impl WalkerSeries {
    /// Record the walker's equations.
    pub fn new() -> Self {
        WalkerSeries {
            tape: Tape::walker(),
        }
    }

    /// The tape.
    pub fn tape(&self) -> &Tape {
        &self.tape
    }

    /// The Taylor coefficients `0..=order+1` of the solution through `x0`.
    ///
    /// # Soundness
    /// Over an interval coefficient type the result encloses the coefficients of every solution
    /// with initial state in `x0` and parameters in `params` (the interval solve with `M_[0]`
    /// included), provided the determinant enclosure excludes zero; if it does not, the
    /// coefficients are non-finite or unbounded and every later inclusion test fails.
    pub fn series<C: Scalar>(
        &self,
        params: &Params<C>,
        x0: &[C; 6],
        order: usize,
    ) -> StateSeries<C> {
        let mut ev = TapeEval::new(&self.tape, params, order + 1);
        let mut x: Vec<[C; 6]> = vec![std::array::from_fn(|_| C::zero()); order + 2];
        x[0] = x0.clone();
        for (i, xi) in x0.iter().enumerate() {
            ev.set_var(i, 0, xi.clone());
        }
        let mut minv: Option<[C; 6]> = None;
        let mut acc: Vec<[C; 3]> = Vec::with_capacity(order + 1);
        let mut inv_k: Vec<C> = Vec::with_capacity(order + 2);
        inv_k.push(C::zero());
        for k in 1..=order + 1 {
            inv_k.push(C::one() / C::from_exact(k as f64));
        }
        for k in 0..=order {
            ev.eval_order(k);
            let m_k: [C; 6] = std::array::from_fn(|i| ev.output(i)[k].clone());
            let mut rhs: [C; 3] = std::array::from_fn(|i| ev.output(6 + i)[k].clone());
            if k == 0 {
                minv = Some(model::inverse_sym3(&m_k));
            } else {
                // rhs −= Σ_{j=1..k} M_[j] a_[k−j], skipping entries constant in time.
                for e in 0..6 {
                    if ev.output_is_constant(e) {
                        continue;
                    }
                    let (r, c) = SYM_INDEX[e];
                    let mj = ev.output(e);
                    let mut sr = C::zero();
                    let mut sc = C::zero();
                    for j in 1..=k {
                        sr = sr + mj[j].clone() * acc[k - j][c].clone();
                        if r != c {
                            sc = sc + mj[j].clone() * acc[k - j][r].clone();
                        }
                    }
                    rhs[r] = rhs[r].clone() - sr;
                    if r != c {
                        rhs[c] = rhs[c].clone() - sc;
                    }
                }
            }
            let a = model::apply_sym3(minv.as_ref().expect("set at k = 0"), &rhs);
            let mut next: [C; 6] = std::array::from_fn(|_| C::zero());
            for i in 0..3 {
                next[i] = x[k][3 + i].clone() * inv_k[k + 1].clone();
                next[3 + i] = a[i].clone() * inv_k[k + 1].clone();
            }
            acc.push(a);
            for (i, v) in next.iter().enumerate() {
                if k < order {
                    ev.set_var(i, k + 1, v.clone());
                }
            }
            x[k + 1] = next;
        }
        StateSeries { coef: x }
    }
}

/// `(row, column)` of the packed symmetric entries `[M11, M22, M33, M12, M13, M23]`.
const SYM_INDEX: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)];

/// A truncated Taylor series over any [`Scalar`], with the series arithmetic of this module.
///
/// All operands of a binary operation must have the same length (the truncation order + 1).
/// The walker's flow uses the faster tape replay ([`WalkerSeries`]); `Jet` serves for series of
/// derived quantities (foot height, ground force) and for tests.
#[derive(Clone, Debug, PartialEq)]
pub struct Jet<S>(pub Vec<S>);

impl<S: Scalar> Jet<S> {
    /// The series `x0 + t` truncated to `len` coefficients.
    pub fn variable(x0: S, len: usize) -> Self {
        let mut v = vec![S::zero(); len];
        v[0] = x0;
        if len > 1 {
            v[1] = S::one();
        }
        Jet(v)
    }
    /// A constant series of `len` coefficients.
    pub fn constant(c: S, len: usize) -> Self {
        let mut v = vec![S::zero(); len];
        v[0] = c;
        Jet(v)
    }
    fn len_with(&self, o: &Self) -> usize {
        self.0.len().max(o.0.len())
    }
    fn padded(&self, n: usize) -> Vec<S> {
        let mut v = self.0.clone();
        v.resize(n, S::zero());
        v
    }
}

impl<S: Scalar> Add for Jet<S> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        let n = self.len_with(&o);
        let (a, b) = (self.padded(n), o.padded(n));
        Jet(a.into_iter().zip(b).map(|(x, y)| x + y).collect())
    }
}
impl<S: Scalar> Sub for Jet<S> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        let n = self.len_with(&o);
        let (a, b) = (self.padded(n), o.padded(n));
        Jet(a.into_iter().zip(b).map(|(x, y)| x - y).collect())
    }
}
impl<S: Scalar> Neg for Jet<S> {
    type Output = Self;
    fn neg(self) -> Self {
        Jet(self.0.into_iter().map(|x| -x).collect())
    }
}
impl<S: Scalar> Mul for Jet<S> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        let n = self.len_with(&o);
        let (a, b) = (self.padded(n), o.padded(n));
        Jet((0..n).map(|k| product_coefficient(&a, &b, k)).collect())
    }
}
impl<S: Scalar> Div for Jet<S> {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        let n = self.len_with(&o);
        let (a, b) = (self.padded(n), o.padded(n));
        let mut q: Vec<S> = Vec::with_capacity(n);
        for k in 0..n {
            q.push(S::zero());
            q[k] = quotient_coefficient(&a, &b, &q, k);
        }
        Jet(q)
    }
}
impl<S: Scalar> Zero for Jet<S> {
    fn zero() -> Self {
        Jet(vec![S::zero()])
    }
    fn is_zero(&self) -> bool {
        false
    }
}
impl<S: Scalar> One for Jet<S> {
    fn one() -> Self {
        Jet(vec![S::one()])
    }
}
impl<S: Scalar> Scalar for Jet<S> {
    fn from_exact(x: f64) -> Self {
        Jet(vec![S::from_exact(x)])
    }
    fn sin_cos(&self) -> (Self, Self) {
        let n = self.0.len();
        let mut s = vec![S::zero(); n];
        let mut c = vec![S::zero(); n];
        (s[0], c[0]) = self.0[0].sin_cos();
        for k in 1..n {
            (s[k], c[k]) = sin_cos_coefficient(&self.0, &s, &c, k);
        }
        (Jet(s), Jet(c))
    }
    fn sqrt(&self) -> Self {
        let n = self.0.len();
        let mut r = vec![S::zero(); n];
        r[0] = self.0[0].sqrt();
        for k in 1..n {
            r[k] = sqrt_coefficient(&self.0, &r, k);
        }
        Jet(r)
    }
    fn sqr(&self) -> Self {
        Jet((0..self.0.len())
            .map(|k| square_coefficient(&self.0, k))
            .collect())
    }
    fn mag(&self) -> f64 {
        self.0[0].mag()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::models::gomes_ruina::tests::paper;

    #[test]
    fn jet_sin_matches_derivatives() {
        let x = Jet::variable(0.3_f64, 6);
        let (s, c) = x.sin_cos();
        let fact = [1.0, 1.0, 2.0, 6.0, 24.0, 120.0];
        let ds = [
            0.3f64.sin(),
            0.3f64.cos(),
            -0.3f64.sin(),
            -0.3f64.cos(),
            0.3f64.sin(),
            0.3f64.cos(),
        ];
        for k in 0..6 {
            assert!((s.0[k] - ds[k] / fact[k]).abs() < 1e-15);
        }
        let one = s.sqr() + c.sqr();
        assert!((one.0[0] - 1.0).abs() < 1e-15);
        for k in 1..6 {
            assert!(one.0[k].abs() < 1e-15);
        }
    }

    #[test]
    fn series_first_coefficients_match_the_vector_field() {
        let p = paper();
        let x0 = [0.7, -0.6, 0.1, 0.2, -0.3, -7.0];
        let ws = WalkerSeries::new();
        let s = ws.series(&p, &x0, 4);
        let f = model::vector_field(&p, &x0);
        for i in 0..6 {
            assert!((s.coef[1][i] - f[i]).abs() < 1e-13, "{i}");
        }
        // Second coefficient: half the time derivative of f, by central differences.
        let h = 1e-5;
        let fwd: Vec<f64> = (0..6).map(|i| x0[i] + h * f[i]).collect();
        let bwd: Vec<f64> = (0..6).map(|i| x0[i] - h * f[i]).collect();
        let ff = model::vector_field(&p, &fwd);
        let fb = model::vector_field(&p, &bwd);
        for i in 0..6 {
            let d = (ff[i] - fb[i]) / (2.0 * h) / 2.0;
            assert!(
                (s.coef[2][i] - d).abs() < 1e-7,
                "{i}: {} vs {d}",
                s.coef[2][i]
            );
        }
    }

    #[test]
    fn jet_model_agrees_with_tape_series() {
        // Evaluate the vector field on a jet of the series truncated at order 3: its coefficient k
        // must equal (k+1) x_[k+1].
        let p = paper();
        let x0 = [0.7, -0.6, 0.1, 0.2, -0.3, -7.0];
        let s = WalkerSeries::new().series(&p, &x0, 5);
        let n = 4;
        let xj: Vec<Jet<f64>> = (0..6)
            .map(|i| Jet((0..n).map(|k| s.coef[k][i]).collect()))
            .collect();
        let pj = p.map(|v| Jet::constant(v, n));
        let f = model::vector_field(&pj, &xj);
        for i in 0..6 {
            for k in 0..n - 1 {
                let expect = (k as f64 + 1.0) * s.coef[k + 1][i];
                assert!(
                    (f[i].0[k] - expect).abs() < 1e-11 * (1.0 + expect.abs()),
                    "{i} {k}"
                );
            }
        }
    }
}
