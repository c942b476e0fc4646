//! Step-size control: steering only. A step size chosen here is used by the validated flow, whose
//! enclosures hold for whatever step it took; nothing here enters a claim.

use crate::arith::dual::Dual;
use crate::arith::scalar::Scalar;
use crate::flow::taylor::StateSeries;

/// An approximate f64 value of a scalar, for steering (step sizes, diagnostics) only.
pub trait Approx: Scalar {
    fn approx(&self) -> f64;
}
impl Approx for f64 {
    fn approx(&self) -> f64 {
        *self
    }
}
impl<S: Approx, const N: usize> Approx for Dual<S, N> {
    fn approx(&self) -> f64 {
        self.v.approx()
    }
}

/// Jorba–Zou step size from the last two coefficients of a series of order `p`:
/// `h = min_j (ε / ‖x_[j]‖∞)^{1/j}` for `j = p−1, p`, with a safety factor.
pub fn jorba_zou_step<C: Approx>(s: &StateSeries<C>, p: usize, tol: f64) -> f64 {
    let scale = s.coef[0]
        .iter()
        .map(|x| x.approx().abs())
        .fold(1.0, f64::max);
    let eps = tol * scale;
    let mut h = f64::INFINITY;
    for j in [p - 1, p] {
        let n = s.coef[j]
            .iter()
            .map(|x| x.approx().abs())
            .fold(0.0, f64::max);
        if n > 0.0 {
            h = h.min((eps / n).powf(1.0 / j as f64));
        }
    }
    // Safety factor exp(−2/(p−1)) on the step (Jorba & Zou 2005, §3.2.1).
    h * (-2.0f64 / (p as f64 - 1.0)).exp()
}
