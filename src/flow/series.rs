//! Taylor series of a model's solutions over any scalar: from its explicit field or its
//! mass-matrix form, with derivatives in the state (and a continued parameter) over duals, and
//! the tapes' evaluation with Jacobians.

use crate::arith::dual::{Dual, DualVec};
use crate::arith::interval::Interval as I;
use crate::arith::scalar::Scalar;
use crate::arith::tape::{Tape, TapeEval};
use crate::flow::lohner::IMat;
use crate::models::model::ModelTapes;

/// Taylor coefficients `x_0..=x_order` of the solution through `x0`, over any coefficient type:
/// from the model's mass-matrix form when it gives one, else from its explicit field.
pub fn series<C: Scalar>(tapes: &ModelTapes, params: &[C], x0: &[C], order: usize) -> Vec<Vec<C>> {
    match &tapes.mass {
        Some(mass) => mass_matrix_series(mass, params, x0, order),
        None => explicit_series(&tapes.field, params, x0, order),
    }
}

/// [`series`] of `ẋ = f(x)`: `x_[j+1] = f(x)_[j] / (j + 1)`.
pub fn explicit_series<C: Scalar>(
    field: &Tape,
    params: &[C],
    x0: &[C],
    order: usize,
) -> Vec<Vec<C>> {
    let n = x0.len();
    let mut ev = TapeEval::with_params(field, params, order);
    let mut coef = vec![vec![C::zero(); n]; order + 1];
    coef[0] = x0.to_vec();
    for (i, v) in x0.iter().enumerate() {
        ev.set_var(i, 0, v.clone());
    }
    for k in 0..order {
        ev.eval_order(k);
        let inv = C::one() / C::from_exact((k + 1) as f64);
        for i in 0..n {
            let next = ev.output(i)[k].clone() * inv.clone();
            ev.set_var(i, k + 1, next.clone());
            coef[k + 1][i] = next;
        }
    }
    coef
}

/// [`series`] of `x = (q, q̇)` with `M(q) q̈ = v(q, q̇)` (`mass`: `M` row by row, then `v`):
/// `q_[j+1] = q̇_[j] / (j + 1)`, `q̇_[j+1] = a_[j] / (j + 1)`, where
/// `M_[0] a_[j] = v_[j] − Σ_{i=1..j} M_[i] a_[j−i]` (the `j`-th coefficient of `M q̈ = v`) is
/// solved with `M_[0]⁻¹`, inverted once by [`inverse`].
///
/// # Soundness
/// Over an interval type every step is an enclosure, so the result encloses the coefficients of
/// every solution from `x0`, provided each pivot of `M_[0]` excludes 0; if one does not, the
/// coefficients are unbounded and every later inclusion test fails.
pub fn mass_matrix_series<C: Scalar>(
    mass: &Tape,
    params: &[C],
    x0: &[C],
    order: usize,
) -> Vec<Vec<C>> {
    let n = x0.len();
    let k = n / 2;
    let mut ev = TapeEval::with_params(mass, params, order);
    let mut coef = vec![vec![C::zero(); n]; order + 1];
    coef[0] = x0.to_vec();
    for (i, v) in x0.iter().enumerate() {
        ev.set_var(i, 0, v.clone());
    }
    // Entries of M that vary along the solution (the others have no coefficients above 0).
    let varying: Vec<usize> = (0..k * k).filter(|&e| !ev.output_is_constant(e)).collect();
    let mut m_inv: Vec<C> = Vec::new();
    let mut acc: Vec<Vec<C>> = Vec::with_capacity(order);
    for j in 0..order {
        ev.eval_order(j);
        let mut rhs: Vec<C> = (0..k).map(|i| ev.output(k * k + i)[j].clone()).collect();
        if j == 0 {
            m_inv = inverse(k, (0..k * k).map(|e| ev.output(e)[0].clone()).collect());
        } else {
            for &e in &varying {
                let (row, col) = (e / k, e % k);
                let m = ev.output(e);
                let mut s = C::zero();
                for i in 1..=j {
                    s = s + m[i].clone() * acc[j - i][col].clone();
                }
                rhs[row] = rhs[row].clone() - s;
            }
        }
        let a: Vec<C> = (0..k)
            .map(|row| {
                (0..k).fold(C::zero(), |s, col| {
                    s + m_inv[row * k + col].clone() * rhs[col].clone()
                })
            })
            .collect();
        let inv = C::one() / C::from_exact((j + 1) as f64);
        for i in 0..k {
            coef[j + 1][i] = coef[j][k + i].clone() * inv.clone();
            coef[j + 1][k + i] = a[i].clone() * inv.clone();
        }
        for i in 0..n {
            ev.set_var(i, j + 1, coef[j + 1][i].clone());
        }
        acc.push(a);
    }
    coef
}

/// The inverse of the `k × k` matrix `m` (row by row) by Gauss–Jordan elimination without
/// pivoting, over any scalar: over intervals an enclosure of the inverse of every matrix in
/// `m`, finite when every pivot excludes 0 (as for a positive definite mass matrix).
pub fn inverse<C: Scalar>(k: usize, mut m: Vec<C>) -> Vec<C> {
    let mut inv: Vec<C> = (0..k * k)
        .map(|e| if e / k == e % k { C::one() } else { C::zero() })
        .collect();
    for piv in 0..k {
        let d = C::one() / m[piv * k + piv].clone();
        for col in 0..k {
            m[piv * k + col] = m[piv * k + col].clone() * d.clone();
            inv[piv * k + col] = inv[piv * k + col].clone() * d.clone();
        }
        for row in (0..k).filter(|&r| r != piv) {
            let f = m[row * k + piv].clone();
            for col in 0..k {
                m[row * k + col] = m[row * k + col].clone() - f.clone() * m[piv * k + col].clone();
                inv[row * k + col] =
                    inv[row * k + col].clone() - f.clone() * inv[piv * k + col].clone();
            }
        }
    }
    inv
}

/// The outputs of `tape` at `x` (plain evaluation).
pub fn eval<C: Scalar>(tape: &Tape, params: &[C], x: &[C]) -> Vec<C> {
    let mut ev = TapeEval::with_params(tape, params, 0);
    for (i, v) in x.iter().enumerate() {
        ev.set_var(i, 0, v.clone());
    }
    ev.eval_order(0);
    (0..tape.outputs.len())
        .map(|i| ev.output(i)[0].clone())
        .collect()
}

/// The outputs of `tape` at `x` and their Jacobian (rows: outputs), by forward differentiation.
pub fn eval_jacobian(tape: &Tape, params: &[I], x: &[I]) -> (Vec<I>, IMat) {
    eval_jacobian_with(tape, params, x, None)
}

/// As [`eval_jacobian`], with one more column: the derivative in parameter `param`.
pub fn eval_jacobian_with(
    tape: &Tape,
    params: &[I],
    x: &[I],
    param: Option<usize>,
) -> (Vec<I>, IMat) {
    let n = x.len();
    let na = n + usize::from(param.is_some());
    let (p, xd) = seeded::<DualVec<I>>(params, param, x, na);
    let out = eval(tape, &p, &xd);
    let values = out.iter().map(Directions::value).collect();
    let jac = out
        .iter()
        .map(|d| (0..na).map(|j| d.partial_of(j)).collect())
        .collect();
    (values, jac)
}

/// Taylor coefficients with their first derivatives in `na` directions: the state's
/// `x.len()`, then (when `na` is one more) the parameter `param`'s.
#[derive(Clone, Debug)]
pub(crate) struct DerivativeSeries {
    /// `values[k][i]`: the `k`-th coefficient of component `i`.
    pub(crate) values: Vec<Vec<I>>,
    /// `partials[k][i][j]`: its derivative in direction `j`.
    pub(crate) partials: Vec<IMat>,
}

impl DerivativeSeries {
    /// Orders `0..upto` only.
    pub(crate) fn truncated(mut self, upto: usize) -> Self {
        self.values.truncate(upto);
        self.partials.truncate(upto);
        self
    }

    /// `Σ_{k<q} ∂x_k τ^k` by Horner's rule, `q` the number of orders kept.
    pub(crate) fn jacobian_at(&self, tau: I) -> IMat {
        let mut acc = self.partials[self.partials.len() - 1].clone();
        for coef in self.partials.iter().rev().skip(1) {
            for (row, c_row) in acc.iter_mut().zip(coef) {
                for (a, &c) in row.iter_mut().zip(c_row) {
                    *a = *a * tau + c;
                }
            }
        }
        acc
    }
}

/// [`series`] over duals of intervals, with the state `x` as directions `0..x.len()` of `na`
/// and the parameter `param` as direction `na − 1` when `na > x.len()`. Fixed-size duals (no
/// allocation per operation) up to 8 directions, run-time ones above; the same rules, so the
/// same enclosures.
pub(crate) fn derivative_series(
    tapes: &ModelTapes,
    params: &[I],
    param: Option<usize>,
    x: &[I],
    na: usize,
    order: usize,
) -> DerivativeSeries {
    let param = param.filter(|_| na > x.len());
    macro_rules! fixed {
        ($($n:literal)*) => {
            match na {
                $($n => return derivative_series_in::<Dual<I, $n>>(tapes, params, param, x, na, order),)*
                _ => {}
            }
        };
    }
    fixed!(1 2 3 4 5 6 7 8);
    derivative_series_in::<DualVec<I>>(tapes, params, param, x, na, order)
}

/// A dual number over intervals, seeded and read by [`derivative_series_in`].
pub(crate) trait Directions: Scalar {
    /// Direction `i` of `na`, with value `v`.
    fn variable_of(v: I, i: usize, na: usize) -> Self;
    /// A constant (no derivative).
    fn constant_of(v: I) -> Self;
    /// The value.
    fn value(&self) -> I;
    /// The derivative in direction `j`.
    fn partial_of(&self, j: usize) -> I;
}

impl<const N: usize> Directions for Dual<I, N> {
    fn variable_of(v: I, i: usize, _na: usize) -> Self {
        Dual::variable(v, i)
    }
    fn constant_of(v: I) -> Self {
        Dual::constant(v)
    }
    fn value(&self) -> I {
        self.v
    }
    fn partial_of(&self, j: usize) -> I {
        self.d[j]
    }
}

impl Directions for DualVec<I> {
    fn variable_of(v: I, i: usize, na: usize) -> Self {
        DualVec::variable(v, i, na)
    }
    fn constant_of(v: I) -> Self {
        DualVec::constant(v)
    }
    fn value(&self) -> I {
        self.v
    }
    fn partial_of(&self, j: usize) -> I {
        self.partial(j)
    }
}

/// Parameters and state as duals of `na` directions: the state `x` as directions
/// `0..x.len()`, the parameter `param` (if any) as direction `na − 1`, the other parameters
/// constants.
pub(crate) fn seeded<C: Directions>(
    params: &[I],
    param: Option<usize>,
    x: &[I],
    na: usize,
) -> (Vec<C>, Vec<C>) {
    let pd = params
        .iter()
        .enumerate()
        .map(|(i, &v)| {
            if Some(i) == param {
                C::variable_of(v, na - 1, na)
            } else {
                C::constant_of(v)
            }
        })
        .collect();
    let xd = x
        .iter()
        .enumerate()
        .map(|(i, &v)| C::variable_of(v, i, na))
        .collect();
    (pd, xd)
}

/// [`derivative_series`] over the dual type `C`.
pub(crate) fn derivative_series_in<C: Directions>(
    tapes: &ModelTapes,
    params: &[I],
    param: Option<usize>,
    x: &[I],
    na: usize,
    order: usize,
) -> DerivativeSeries {
    let (pd, xd) = seeded::<C>(params, param, x, na);
    let s = series(tapes, &pd, &xd, order);
    DerivativeSeries {
        values: s
            .iter()
            .map(|row| row.iter().map(C::value).collect())
            .collect(),
        partials: s
            .iter()
            .map(|row| {
                row.iter()
                    .map(|d| (0..na).map(|j| d.partial_of(j)).collect())
                    .collect()
            })
            .collect(),
    }
}

/// `Σ_k c_k t^k` by Horner's rule, componentwise.
pub(crate) fn horner<C: Scalar>(coef: &[Vec<C>], upto: usize, t: &C) -> Vec<C> {
    let n = coef[0].len();
    let mut acc = coef[upto - 1].clone();
    for k in (0..upto - 1).rev() {
        for i in 0..n {
            acc[i] = acc[i].clone() * t.clone() + coef[k][i].clone();
        }
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::gomes_ruina::model::GomesRuina;

    /// The fixed-size duals give the run-time duals' enclosures to the bit (the same rules), for
    /// the state's directions alone and with a parameter's; a planted change to either would
    /// show here.
    #[test]
    fn fixed_size_duals_give_the_runtime_duals_bounds_to_the_bit() {
        let walker = ModelTapes::record(&GomesRuina);
        let params: Vec<I> = [1.0, 1.0, 1.0, 0.5, 0.09, 0.7, 0.6, 0.3, 0.0196, 1.5]
            .iter()
            .map(|&v| I::new(v, v + 1e-9).unwrap())
            .collect();
        let x: Vec<I> = [0.7, -0.4, 0.1, -2.0, 1.5, -7.4]
            .iter()
            .map(|&v| I::new(v - 1e-6, v + 1e-6).unwrap())
            .collect();
        let bits = |s: &DerivativeSeries| -> Vec<u64> {
            let values = s.values.iter().flatten();
            let partials = s.partials.iter().flatten().flatten();
            values
                .chain(partials)
                .flat_map(|v| [v.inf().to_bits(), v.sup().to_bits()])
                .collect()
        };
        for (param, na) in [(None, 6), (Some(9), 7)] {
            let fixed = derivative_series(&walker, &params, param, &x, na, 8);
            let runtime = derivative_series_in::<DualVec<I>>(&walker, &params, param, &x, na, 8);
            assert_eq!(fixed.partials[8].len(), 6);
            assert_eq!(fixed.partials[8][0].len(), na);
            assert!(fixed.partials[3][0].iter().all(|d| d.wid().is_finite()));
            assert_eq!(bits(&fixed), bits(&runtime), "{na} directions");
        }
    }
}
