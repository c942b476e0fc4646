//! The branch tracked in doubles: the gait at each parameter value by Newton from the previous
//! one, with the tangent for the next prediction (steering for the segments' proofs).

use crate::flow::taylor::WalkerSeries;
use crate::models::gomes_ruina::{Params, PARAM_NAMES};
use crate::prove::krawczyk::inverse2;
use crate::studies::search::{self, SearchError, TaylorControl};

/// The index of a model parameter by its parameter-file name.
pub fn parameter_index(name: &str) -> Option<usize> {
    PARAM_NAMES.iter().position(|n| *n == name)
}

/// An f64 point of the branch: the root at `kappa`, the branch's tangent `dx/dκ` there, and
/// `DH` (steering only).
#[derive(Clone, Debug)]
pub struct BranchPoint {
    pub kappa: f64,
    pub root: [f64; 2],
    pub tangent: [f64; 2],
    pub dh: [[f64; 2]; 2],
}

/// The f64 parameters with parameter `index` set to `kappa`.
pub(super) fn with_parameter(p: &Params<f64>, index: usize, kappa: f64) -> Params<f64> {
    let mut a = p.to_array();
    a[index] = kappa;
    Params::from_array(a)
}

/// Newton at `kappa` from `guess`, and the tangent `x′ = −DH⁻¹ ∂H/∂κ` (central differences in
/// `κ`; steering only).
pub fn branch_point(
    ws: &WalkerSeries,
    p: &Params<f64>,
    index: usize,
    kappa: f64,
    guess: [f64; 2],
    tolerance: f64,
) -> Result<BranchPoint, SearchError> {
    let ctl = TaylorControl::default();
    let pk = with_parameter(p, index, kappa);
    let root = search::newton(guess, 30, tolerance, &|aw| {
        search::shooting_map_taylor(ws, &pk, aw, &ctl)
    })?;
    let dh = root.map.dh.expect("the Taylor map has a Jacobian");
    let eps = 1e-6 * kappa.abs().max(1.0);
    let h_at =
        |k: f64| search::shooting_map_taylor(ws, &with_parameter(p, index, k), root.aw, &ctl);
    let (hp, hm) = (h_at(kappa + eps)?, h_at(kappa - eps)?);
    let hk = [
        (hp.h[0] - hm.h[0]) / (2.0 * eps),
        (hp.h[1] - hm.h[1]) / (2.0 * eps),
    ];
    let c = inverse2(dh).ok_or(SearchError::SingularJacobian {
        a: root.aw[0],
        w: root.aw[1],
    })?;
    let tangent = [
        -(c[0][0] * hk[0] + c[0][1] * hk[1]),
        -(c[1][0] * hk[0] + c[1][1] * hk[1]),
    ];
    Ok(BranchPoint {
        kappa,
        root: root.aw,
        tangent,
        dh,
    })
}

/// The longest step [`track_branch`] takes.
pub(super) const MAX_TRACKING_STEP: f64 = 0.1;

/// Follow the f64 branch from `from` (a branch point) to `kappa` with the tangent as predictor,
/// in steps that grow by 1.5 up to [`MAX_TRACKING_STEP`] while Newton lands within a tenth of
/// the predicted move from the prediction (so that a long step cannot jump to another branch),
/// and halve otherwise. Fails where Newton does (a fold or the end of the branch), or with
/// [`SearchError::OffTheBranch`] when even a step of 1e-7 lands off the prediction.
pub fn track_branch(
    ws: &WalkerSeries,
    p: &Params<f64>,
    index: usize,
    from: &BranchPoint,
    kappa: f64,
    tolerance: f64,
) -> Result<BranchPoint, SearchError> {
    let mut bp = from.clone();
    let mut step: f64 = 2e-3;
    while bp.kappa != kappa {
        let next = if kappa > bp.kappa {
            (bp.kappa + step).min(kappa)
        } else {
            (bp.kappa - step).max(kappa)
        };
        let guess = predict(&bp, next);
        // The predicted move, counted as at least |Δκ| so that a flat branch (x′ ≈ 0) still
        // allows for its curvature.
        let moved = (next - bp.kappa).abs() * bp.tangent[0].abs().max(bp.tangent[1].abs()).max(1.0);
        let found = branch_point(ws, p, index, next, guess, tolerance);
        let distance = found.as_ref().map_or(f64::INFINITY, |b| {
            (b.root[0] - guess[0])
                .abs()
                .max((b.root[1] - guess[1]).abs())
        });
        match found {
            Ok(b) if distance <= 0.1 * moved + 1e-9 => {
                bp = b;
                step = (step * 1.5).min(MAX_TRACKING_STEP);
            }
            Err(e) if step < 1e-7 => return Err(e),
            Ok(_) if step < 1e-7 => {
                return Err(SearchError::OffTheBranch {
                    kappa: next,
                    distance,
                    step,
                })
            }
            _ => step *= 0.5,
        }
    }
    Ok(bp)
}

/// The tangent predictor at `kappa`.
pub(super) fn predict(bp: &BranchPoint, kappa: f64) -> [f64; 2] {
    let d = kappa - bp.kappa;
    [
        bp.root[0] + bp.tangent[0] * d,
        bp.root[1] + bp.tangent[1] * d,
    ]
}
