//! Step-size control: steering only. A step size chosen here is used by the validated flow, whose
//! enclosures hold for whatever step it took; nothing here enters a claim.

use crate::arith::dual::Dual;
use crate::arith::scalar::Scalar;
use crate::flow::taylor::StateSeries;

/// The shape of a Lohner set's basis `B` (steering: any invertible basis is sound).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Wrapping {
    /// `B' = mid(J B)`: the parallelepiped method (Lohner 1988, §3; Nedialkov & Jackson 2001).
    /// Propagates the set's shape without re-wrapping; on the Gomes–Ruina walker's half step it
    /// is about 35 times tighter than QR. Falls back to QR when `B'` becomes ill-conditioned.
    Parallelepiped,
    /// `B' = Q` of a pivoted QR factorisation of `mid(J B)` (Lohner's QR method).
    #[default]
    Qr,
}

impl Wrapping {
    /// The name written in files and documents.
    pub fn name(self) -> &'static str {
        match self {
            Wrapping::Parallelepiped => "parallelepiped",
            Wrapping::Qr => "qr",
        }
    }

    /// The wrapping of a name written in a file or document.
    pub fn parse(name: &str) -> Option<Wrapping> {
        match name {
            "parallelepiped" => Some(Wrapping::Parallelepiped),
            "qr" => Some(Wrapping::Qr),
            _ => None,
        }
    }
}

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

#[cfg(test)]
mod wrapping_tests {
    use super::Wrapping;

    #[test]
    fn every_wrapping_a_model_file_accepts_is_one_the_flow_knows() {
        for name in crate::models::model_file::WRAPPINGS {
            let w = Wrapping::parse(name).expect("a known wrapping");
            assert_eq!(w.name(), *name);
        }
        assert_eq!(
            Wrapping::parse(crate::models::model_file::WRAPPINGS[0]),
            Some(Wrapping::default())
        );
        assert_eq!(Wrapping::parse("QR"), None);
    }
}
