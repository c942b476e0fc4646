//! A recorded computation and its replay over Taylor coefficients.
//!
//! Generic code is evaluated once on a *recording* scalar ([`Rec`]), which writes the sequence of
//! elementary operations to a [`Tape`]. The tape is then replayed order by order over any
//! coefficient [`Scalar`] (f64, intervals, duals of intervals, multiprecision intervals): the
//! k-th Taylor coefficient of every intermediate quantity follows from the lower ones by the usual
//! O(k) recurrences for +, −, ×, ÷, √, sin and cos (Moore 1966; Jorba & Zou 2005, §2). At order 0 the
//! replay is plain evaluation. Every coefficient is computed by the coefficient type's own
//! arithmetic, so over an interval type the replay encloses the true coefficients.

use crate::arith::scalar::Scalar;
use num_traits::{One, Zero};
use std::cell::RefCell;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// One elementary operation of a recorded computation. Operands are node indices.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Op {
    /// An exactly representable constant.
    Const(f64),
    /// The i-th parameter.
    Param(usize),
    /// The i-th independent series variable.
    Var(usize),
    Add(usize, usize),
    Sub(usize, usize),
    Mul(usize, usize),
    Div(usize, usize),
    Neg(usize),
    Sqr(usize),
    /// `√` of the operand.
    Sqrt(usize),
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
    fn sqrt(&self) -> Self {
        push(Op::Sqrt(self.0))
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
    /// Number of parameters (nodes `0..n_params`; the variables follow).
    pub n_params: usize,
}

impl Tape {
    /// Record `f` evaluated on `n_params` parameters and `n_vars` variables, for any model.
    pub fn record_with(
        n_params: usize,
        n_vars: usize,
        f: impl FnOnce(&[Rec], &[Rec]) -> Vec<Rec>,
    ) -> Tape {
        RECORDING.with(|r| r.borrow_mut().clear());
        let params: Vec<Rec> = (0..n_params).map(|i| push(Op::Param(i))).collect();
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
                Op::Neg(a) | Op::Sqr(a) | Op::Sqrt(a) | Op::Sin(a) | Op::Cos(a) => constant[a],
            };
            constant.push(c);
        }
        Tape {
            ops,
            constant,
            outputs,
            n_vars,
            n_params,
        }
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
        s = s.add_product(&a[j], &b[k - j]);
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
        s = s.add_product(&a[j], &a[k - j]);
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

/// The k-th coefficient (k ≥ 1) of `r = √a`, given `r_0..r_{k−1}`:
/// `r_k = (a_k − Σ_{j=1..k−1} r_j r_{k−j}) / (2 r_0)` (from `r² = a`).
#[inline]
pub fn sqrt_coefficient<C: Scalar>(a: &[C], r: &[C], k: usize) -> C {
    let mut s = C::zero();
    for j in 1..k.div_ceil(2) {
        s = s.add_product(&r[j], &r[k - j]);
    }
    s = s.clone() + s;
    if k.is_multiple_of(2) && k > 0 {
        s = s + r[k / 2].sqr();
    }
    (a[k].clone() - s) / (r[0].clone() + r[0].clone())
}

/// The k-th coefficients (k ≥ 1) of `sin a` and `cos a` from the lower ones:
/// `k s_k = Σ_{j=1..k} j a_j c_{k−j}`, `k c_k = −Σ_{j=1..k} j a_j s_{k−j}`.
#[inline]
pub fn sin_cos_coefficient<C: Scalar>(a: &[C], s: &[C], c: &[C], k: usize) -> (C, C) {
    let mut ss = C::zero();
    let mut cc = C::zero();
    for j in 1..=k {
        let ja = C::from_exact(j as f64) * a[j].clone();
        ss = ss.add_product(&ja, &c[k - j]);
        cc = cc.add_product(&ja, &s[k - j]);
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
    /// Prepare to compute coefficients 0..=max_order with the given parameter values (in the
    /// order of the tape's parameter nodes).
    pub fn with_params(tape: &'t Tape, params: &[C], max_order: usize) -> Self {
        assert_eq!(params.len(), tape.n_params, "parameter count of the tape");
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
        self.coef[i + self.tape.n_params][k] = value;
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
            Op::Sqrt(a) => {
                if k == 0 {
                    self.coef[a][0].sqrt()
                } else {
                    sqrt_coefficient(&self.coef[a], &self.coef[n], k)
                }
            }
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
