//! A model's first derivatives as a model of their own, so that the validated pipeline's C¹
//! enclosure of it is a C² enclosure of the original map.
//!
//! For a model with state `x ∈ ℝⁿ`, unknowns `u ∈ ℝᵏ` and a distinguished parameter `γ`, the
//! augmented state is `(x, W)` with `W = ∂x/∂(u, γ)` (`n × (k+1)`), carried by the variational
//! equations `Ẇ = Df W + [0 | ∂f/∂γ]`. At the section the columns are projected along the flow,
//! `W ← W − f (∇g·W + [0 | ∂g/∂γ]) / (∇g·f)` (the crossing time's derivative), and then passed
//! through the reset's and the inverse chart's derivatives. The augmented unknowns are
//! `(u, S)` with `S` a `k × (k+1)` seed; at `S = [I | 0]` the augmented map is
//!
//! ```text
//! (u, [I | 0]) ↦ (P(u), [DP(u) | ∂P/∂γ(u)]),
//! ```
//!
//! so that its derivative in `u` and its parameter column (with `γ` continued) enclose the second
//! derivatives `∂²P/∂u²`, `∂²P/∂u∂γ` and `∂²P/∂γ²`. Every derivative is taken by forward-mode
//! duals over the model's own methods, so the augmented model is exact wherever the model is.

use crate::arith::dual::DualVec;
use crate::arith::scalar::Scalar;
use crate::models::model::Model;

/// The first-derivative model of `base`, with `param` the index of the differentiated parameter.
pub struct SecondOrder<'a, M: Model> {
    /// The model whose map is differentiated.
    pub base: &'a M,
    /// The parameter `γ` (an index into the base model's parameters).
    pub param: usize,
}

impl<M: Model> SecondOrder<'_, M> {
    fn n(&self) -> usize {
        self.base.variables().len()
    }
    fn k(&self) -> usize {
        self.base.unknowns().len()
    }
    /// Columns of `W` and of the seed: the unknowns and `γ`.
    fn cols(&self) -> usize {
        self.k() + 1
    }
    /// The parameters as duals: `γ` with its own direction (the last), the others constant.
    fn params<S: Scalar>(&self, p: &[S]) -> Vec<DualVec<S>> {
        let c = self.cols();
        p.iter()
            .enumerate()
            .map(|(i, v)| {
                if i == self.param {
                    DualVec::variable(v.clone(), c - 1, c)
                } else {
                    DualVec::constant(v.clone())
                }
            })
            .collect()
    }
    /// Values `v` with derivative rows read from `d` (`rows × cols`, row-major).
    fn duals<S: Scalar>(v: &[S], d: &[S], cols: usize) -> Vec<DualVec<S>> {
        v.iter()
            .enumerate()
            .map(|(i, x)| DualVec {
                v: x.clone(),
                d: d[i * cols..(i + 1) * cols].to_vec(),
            })
            .collect()
    }
    /// Values, then every partial, row-major.
    fn flatten<S: Scalar>(out: Vec<DualVec<S>>, cols: usize) -> Vec<S> {
        let mut flat: Vec<S> = out.iter().map(|o| o.v.clone()).collect();
        for o in &out {
            flat.extend((0..cols).map(|j| o.partial(j)));
        }
        flat
    }
}

impl<M: Model> Model for SecondOrder<'_, M> {
    fn variables(&self) -> Vec<String> {
        let vars = self.base.variables();
        let mut cols = self.base.unknowns();
        cols.push(self.base.parameters()[self.param].clone());
        let mut out = vars.clone();
        for v in &vars {
            out.extend(cols.iter().map(|c| format!("d{v}/d{c}")));
        }
        out
    }
    fn unknowns(&self) -> Vec<String> {
        let unknowns = self.base.unknowns();
        let mut cols = unknowns.clone();
        cols.push(self.base.parameters()[self.param].clone());
        let mut out = unknowns.clone();
        for u in &unknowns {
            out.extend(cols.iter().map(|c| format!("d{u}/d{c}")));
        }
        out
    }
    fn parameters(&self) -> Vec<String> {
        self.base.parameters()
    }
    fn field<S: Scalar>(&self, p: &[S], y: &[S]) -> Vec<S> {
        let (n, c) = (self.n(), self.cols());
        let x = Self::duals(&y[..n], &y[n..], c);
        Self::flatten(self.base.field(&self.params(p), &x), c)
    }
    fn section<S: Scalar>(&self, p: &[S], y: &[S]) -> S {
        self.base.section(p, &y[..self.n()])
    }
    fn counting_rule<S: Scalar>(&self, p: &[S], y: &[S]) -> Vec<S> {
        self.base.counting_rule(p, &y[..self.n()])
    }
    /// The projection along the flow (the crossing time's derivative), then the reset's
    /// derivative.
    fn reset<S: Scalar>(&self, p: &[S], y: &[S]) -> Vec<S> {
        let (n, c) = (self.n(), self.cols());
        let x = &y[..n];
        let pd = self.params(p);
        let g = self.base.section(&pd, &Self::duals(x, &y[n..], c));
        let f = self.base.field(p, x);
        let constants: Vec<DualVec<S>> = p.iter().cloned().map(DualVec::constant).collect();
        let along_f = self.base.section(&constants, &Self::duals(x, &f, 1));
        let g_f = along_f.partial(0);
        let mut w = y[n..].to_vec();
        for i in 0..n {
            for j in 0..c {
                w[i * c + j] = w[i * c + j].clone() - f[i].clone() * g.partial(j) / g_f.clone();
            }
        }
        Self::flatten(self.base.reset(&pd, &Self::duals(x, &w, c)), c)
    }
    fn chart<S: Scalar>(&self, p: &[S], u: &[S]) -> Vec<S> {
        let (k, c) = (self.k(), self.cols());
        let ud = Self::duals(&u[..k], &u[k..], c);
        Self::flatten(self.base.chart(&self.params(p), &ud), c)
    }
    fn unchart<S: Scalar>(&self, p: &[S], y: &[S]) -> Vec<S> {
        let (n, c) = (self.n(), self.cols());
        let x = Self::duals(&y[..n], &y[n..], c);
        Self::flatten(self.base.unchart(&self.params(p), &x), c)
    }
}
