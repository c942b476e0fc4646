//! Taylor coefficients of the walker's flow, from the model's own generic code.
//!
//! The model is evaluated once on a *recording* scalar ([`Rec`]), which writes the sequence of
//! elementary operations to a [`Tape`]. The tape is then replayed order by order over any
//! coefficient [`Scalar`] (f64, intervals, duals of intervals, multiprecision intervals): the
//! k-th Taylor coefficient of every intermediate quantity follows from the lower ones by the usual
//! O(k) recurrences for +, −, ×, ÷, sin and cos (Moore 1966; Jorba & Zou 2005, §2). This is
//! automatic differentiation of the model itself, as TaylorIntegration.jl's `@taylorize` and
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
use std::cell::RefCell;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// One elementary operation of a recorded computation. Operands are node indices.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Op {
    /// An exactly representable constant.
    Const(f64),
    /// The i-th parameter (see [`crate::models::gomes_ruina::PARAM_NAMES`]).
    Param(usize),
    /// The i-th independent series variable.
    Var(usize),
    Add(usize, usize),
    Sub(usize, usize),
    Mul(usize, usize),
    Div(usize, usize),
    Neg(usize),
    Sqr(usize),
    /// `sin` of the operand; always immediately followed by the matching [`Op::Cos`].
    Sin(usize),
    Cos(usize),
}

thread_local! {
    static RECORDING: RefCell<Vec<Op>> = const { RefCell::new(Vec::new()) };
}

fn push(op: Op) -> Rec {
    RECORDING.with(|r| {
        let mut r = r.borrow_mut();
        r.push(op);
        Rec(r.len() - 1)
    })
}

/// The recording scalar: a node of the tape under construction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rec(pub usize);

macro_rules! rec_binop {
    ($tr:ident, $f:ident, $op:ident) => {
        impl $tr for Rec {
            type Output = Rec;
            fn $f(self, o: Rec) -> Rec {
                push(Op::$op(self.0, o.0))
            }
        }
    };
}
rec_binop!(Add, add, Add);
rec_binop!(Sub, sub, Sub);
rec_binop!(Mul, mul, Mul);
rec_binop!(Div, div, Div);

impl Neg for Rec {
    type Output = Rec;
    fn neg(self) -> Rec {
        push(Op::Neg(self.0))
    }
}
impl Zero for Rec {
    fn zero() -> Rec {
        push(Op::Const(0.0))
    }
    fn is_zero(&self) -> bool {
        false
    }
}
impl One for Rec {
    fn one() -> Rec {
        push(Op::Const(1.0))
    }
}
impl Scalar for Rec {
    fn from_exact(x: f64) -> Self {
        push(Op::Const(x))
    }
    fn sin_cos(&self) -> (Self, Self) {
        let s = push(Op::Sin(self.0));
        let c = push(Op::Cos(self.0));
        (s, c)
    }
    fn sqr(&self) -> Self {
        push(Op::Sqr(self.0))
    }
    fn mag(&self) -> f64 {
        f64::NAN
    }
}

/// A recorded computation: a straight-line program over parameters and series variables.
#[derive(Clone, Debug)]
pub struct Tape {
    /// The operations, in evaluation order.
    pub ops: Vec<Op>,
    /// Whether each node is constant in time (depends on parameters and constants only).
    pub constant: Vec<bool>,
    /// The output nodes.
    pub outputs: Vec<usize>,
    /// Number of series variables.
    pub n_vars: usize,
}

impl Tape {
    /// Record `f` evaluated on `n_vars` variables and the model parameters.
    pub fn record(n_vars: usize, f: impl FnOnce(&Params<Rec>, &[Rec]) -> Vec<Rec>) -> Tape {
        RECORDING.with(|r| r.borrow_mut().clear());
        let params = Params::from_array(std::array::from_fn(|i| push(Op::Param(i))));
        let vars: Vec<Rec> = (0..n_vars).map(|i| push(Op::Var(i))).collect();
        let outputs = f(&params, &vars).into_iter().map(|r| r.0).collect();
        let ops = RECORDING.with(|r| std::mem::take(&mut *r.borrow_mut()));
        let mut constant = Vec::with_capacity(ops.len());
        for op in &ops {
            let c = match *op {
                Op::Const(_) | Op::Param(_) => true,
                Op::Var(_) => false,
                Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) | Op::Div(a, b) => {
                    constant[a] && constant[b]
                }
                Op::Neg(a) | Op::Sqr(a) | Op::Sin(a) | Op::Cos(a) => constant[a],
            };
            constant.push(c);
        }
        Tape {
            ops,
            constant,
            outputs,
            n_vars,
        }
    }

    /// The walker's `M(q)` (six packed entries) and `v(q, u)`, as outputs 0..6 and 6..9, over the
    /// variables `(θ1, θ2, ψ, θ̇1, θ̇2, ψ̇)`.
    pub fn walker() -> Tape {
        Tape::record(6, |p, x| {
            let (m, v) = model::mass_matrix_and_rhs(p, &x[0..3], &x[3..6]);
            m.into_iter().chain(v).collect()
        })
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.ops.len()
    }

    /// Whether the tape is empty.
    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }
}

/// `Σ_{j=0..k} a_j b_{k−j}`: the k-th coefficient of a product.
#[inline]
pub fn product_coefficient<C: Scalar>(a: &[C], b: &[C], k: usize) -> C {
    let mut s = a[0].clone() * b[k].clone();
    for j in 1..=k {
        s = s + a[j].clone() * b[k - j].clone();
    }
    s
}

/// The k-th coefficient of `a²`, using the symmetry of the product.
#[inline]
pub fn square_coefficient<C: Scalar>(a: &[C], k: usize) -> C {
    if k == 0 {
        return a[0].sqr();
    }
    let mut s = C::zero();
    for j in 0..k.div_ceil(2) {
        s = s + a[j].clone() * a[k - j].clone();
    }
    s = s.clone() + s;
    if k.is_multiple_of(2) {
        s = s + a[k / 2].sqr();
    }
    s
}

/// The k-th coefficient of `q = a / b`, given `q_0..q_{k−1}`: `q_k = (a_k − Σ_{j=1..k} b_j q_{k−j}) / b_0`.
#[inline]
pub fn quotient_coefficient<C: Scalar>(a: &[C], b: &[C], q: &[C], k: usize) -> C {
    let mut s = a[k].clone();
    for j in 1..=k {
        s = s - b[j].clone() * q[k - j].clone();
    }
    s / b[0].clone()
}

/// The k-th coefficients (k ≥ 1) of `sin a` and `cos a` from the lower ones:
/// `k s_k = Σ_{j=1..k} j a_j c_{k−j}`, `k c_k = −Σ_{j=1..k} j a_j s_{k−j}`.
#[inline]
pub fn sin_cos_coefficient<C: Scalar>(a: &[C], s: &[C], c: &[C], k: usize) -> (C, C) {
    let mut ss = C::zero();
    let mut cc = C::zero();
    for j in 1..=k {
        let ja = C::from_exact(j as f64) * a[j].clone();
        ss = ss + ja.clone() * c[k - j].clone();
        cc = cc + ja * s[k - j].clone();
    }
    let kk = C::from_exact(k as f64);
    (ss / kk.clone(), -(cc / kk))
}

/// Replays a [`Tape`] order by order over the coefficient type `C`.
pub struct TapeEval<'t, C> {
    tape: &'t Tape,
    /// `coef[node][k]`.
    coef: Vec<Vec<C>>,
    max_order: usize,
}

impl<'t, C: Scalar> TapeEval<'t, C> {
    /// Prepare to compute coefficients 0..=max_order with the given parameter values.
    pub fn new(tape: &'t Tape, params: &Params<C>, max_order: usize) -> Self {
        let params = params.to_array();
        let coef = tape
            .ops
            .iter()
            .map(|op| {
                let mut v = vec![C::zero(); max_order + 1];
                match *op {
                    Op::Const(c) => v[0] = C::from_exact(c),
                    Op::Param(i) => v[0] = params[i].clone(),
                    _ => {}
                }
                v
            })
            .collect();
        let mut e = TapeEval {
            tape,
            coef,
            max_order,
        };
        // Constant nodes are computed once; their higher coefficients stay zero.
        for n in 0..tape.len() {
            if tape.constant[n] && !matches!(tape.ops[n], Op::Const(_) | Op::Param(_)) {
                e.eval_node(n, 0);
            }
        }
        e
    }

    /// Set coefficient `k` of variable `i`.
    #[inline]
    pub fn set_var(&mut self, i: usize, k: usize, value: C) {
        self.coef[i + 10][k] = value;
    }

    /// The coefficients of node `n`.
    #[inline]
    pub fn node(&self, n: usize) -> &[C] {
        &self.coef[n]
    }

    /// The coefficients of output `i`.
    #[inline]
    pub fn output(&self, i: usize) -> &[C] {
        &self.coef[self.tape.outputs[i]]
    }

    /// Whether output `i` is constant in time.
    #[inline]
    pub fn output_is_constant(&self, i: usize) -> bool {
        self.tape.constant[self.tape.outputs[i]]
    }

    /// Compute coefficient `k` of every non-constant node. The variables' coefficients `0..=k`
    /// must have been set.
    pub fn eval_order(&mut self, k: usize) {
        debug_assert!(k <= self.max_order);
        for n in 0..self.tape.len() {
            if !self.tape.constant[n] && !matches!(self.tape.ops[n], Op::Var(_) | Op::Cos(_)) {
                self.eval_node(n, k);
            }
        }
    }

    fn eval_node(&mut self, n: usize, k: usize) {
        let t = self.tape;
        let konst = |i: usize| t.constant[i];
        let value = match t.ops[n] {
            Op::Const(_) | Op::Param(_) | Op::Var(_) => return,
            Op::Add(a, b) => self.coef[a][k].clone() + self.coef[b][k].clone(),
            Op::Sub(a, b) => self.coef[a][k].clone() - self.coef[b][k].clone(),
            Op::Neg(a) => -self.coef[a][k].clone(),
            Op::Mul(a, b) => {
                if konst(a) {
                    self.coef[a][0].clone() * self.coef[b][k].clone()
                } else if konst(b) {
                    self.coef[a][k].clone() * self.coef[b][0].clone()
                } else {
                    product_coefficient(&self.coef[a], &self.coef[b], k)
                }
            }
            Op::Div(a, b) => {
                if konst(b) {
                    self.coef[a][k].clone() / self.coef[b][0].clone()
                } else {
                    quotient_coefficient(&self.coef[a], &self.coef[b], &self.coef[n], k)
                }
            }
            Op::Sqr(a) => square_coefficient(&self.coef[a], k),
            Op::Sin(a) => {
                let (s, c) = if k == 0 {
                    self.coef[a][0].sin_cos()
                } else {
                    sin_cos_coefficient(&self.coef[a], &self.coef[n], &self.coef[n + 1], k)
                };
                self.coef[n + 1][k] = c;
                s
            }
            Op::Cos(_) => return,
        };
        self.coef[n][k] = value;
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
