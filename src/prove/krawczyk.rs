//! The Krawczyk operator on the 2-D shooting map.
//!
//! `K(X) = m − C·H(m) + (I − C·DH(X))·(X − m)`, with `m ∈ X` and any real matrix `C`
//! (Krawczyk 1969; Moore, Kearfott & Cloud 2009, §8.2):
//!
//! * `K(X) ⊂ int X` ⇒ `H` has exactly one zero in `X`;
//! * `K(X) ∩ X = ∅` ⇒ `H` has no zero in `X`.
//!
//! # Soundness
//! `m` and `C` are doubles that only steer: the statements hold for whatever values they take,
//! because `H(m)` and `DH(X)` are enclosures and every operation below is in interval arithmetic.

use crate::arith::interval::Interval as I;
use num_traits::{One, Zero};

/// The outcome of a Krawczyk test.
#[derive(Clone, Debug, PartialEq)]
pub enum KrawczykOutcome {
    /// `K(X) ⊂ int X`: exactly one zero in `X`.
    Unique { x: [I; 2], k: [I; 2] },
    /// `K(X) ∩ X = ∅`: no zero in `X`.
    NoZero { x: [I; 2], k: [I; 2] },
    /// Neither.
    Inconclusive {
        x: [I; 2],
        k: [I; 2],
        reason: String,
    },
}

impl KrawczykOutcome {
    /// Whether uniqueness was proved.
    pub fn is_unique(&self) -> bool {
        matches!(self, KrawczykOutcome::Unique { .. })
    }
    /// `K(X)`.
    pub fn k(&self) -> [I; 2] {
        match self {
            KrawczykOutcome::Unique { k, .. }
            | KrawczykOutcome::NoZero { k, .. }
            | KrawczykOutcome::Inconclusive { k, .. } => *k,
        }
    }

    /// The box the operator was applied to.
    pub fn x(&self) -> [I; 2] {
        match self {
            KrawczykOutcome::Unique { x, .. }
            | KrawczykOutcome::NoZero { x, .. }
            | KrawczykOutcome::Inconclusive { x, .. } => *x,
        }
    }
}

/// `‖I − C·DH‖∞` as an upper bound.
pub fn contraction(c: &[[f64; 2]; 2], dh: &[[I; 2]; 2]) -> f64 {
    let m = identity_minus_c_dh(c, dh);
    m.iter()
        .map(|row| (I::point(row[0].mag()) + I::point(row[1].mag())).sup())
        .fold(0.0, f64::max)
}

/// `‖D⁻¹ |I − C·DH| D‖∞` with `D = diag(radius)`: the contraction measured in the box's own
/// scale (steering: `K(X) ⊂ int X` needs it below `1 − |C·H(m)|/radius` in each row).
pub fn scaled_contraction(c: &[[f64; 2]; 2], dh: &[[I; 2]; 2], radius: [f64; 2]) -> f64 {
    let m = identity_minus_c_dh(c, dh);
    (0..2)
        .map(|i| (0..2).map(|j| m[i][j].mag() * radius[j]).sum::<f64>() / radius[i])
        .fold(0.0, f64::max)
}

fn identity_minus_c_dh(c: &[[f64; 2]; 2], dh: &[[I; 2]; 2]) -> [[I; 2]; 2] {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let mut e = if i == j { I::one() } else { I::zero() };
            for (k, row) in dh.iter().enumerate() {
                e -= I::point(c[i][k]) * row[j];
            }
            e
        })
    })
}

/// The Krawczyk operator and its verdict.
///
/// * `m`: a point of `X` (checked);
/// * `h_m`: an enclosure of `H(m)`;
/// * `c`: an approximate inverse of `DH(m)`;
/// * `dh`: an enclosure of `DH` over all of `X`.
pub fn krawczyk(
    m: [f64; 2],
    h_m: [I; 2],
    c: [[f64; 2]; 2],
    dh: [[I; 2]; 2],
    x: [I; 2],
) -> KrawczykOutcome {
    if !(x[0].contains(m[0]) && x[1].contains(m[1])) {
        return KrawczykOutcome::Inconclusive {
            x,
            k: [I::entire(), I::entire()],
            reason: "the centre m is not in X".into(),
        };
    }
    let a = identity_minus_c_dh(&c, &dh);
    let d = [x[0] - I::point(m[0]), x[1] - I::point(m[1])];
    let k: [I; 2] = std::array::from_fn(|i| {
        let ch = I::point(c[i][0]) * h_m[0] + I::point(c[i][1]) * h_m[1];
        I::point(m[i]) - ch + a[i][0] * d[0] + a[i][1] * d[1]
    });
    let finite = k.iter().all(|v| v.inf().is_finite() && v.sup().is_finite());
    if !finite {
        return KrawczykOutcome::Inconclusive {
            x,
            k,
            reason: "K(X) is unbounded".into(),
        };
    }
    if k[0].interior(x[0]) && k[1].interior(x[1]) {
        KrawczykOutcome::Unique { x, k }
    } else if k[0].intersect(x[0]).is_none() || k[1].intersect(x[1]).is_none() {
        KrawczykOutcome::NoZero { x, k }
    } else {
        let norm = contraction(&c, &dh);
        KrawczykOutcome::Inconclusive {
            x,
            k,
            reason: if norm >= 1.0 {
                format!("‖I − C·DH(X)‖∞ = {norm:.3e} ≥ 1: X is too wide for Krawczyk to contract")
            } else {
                format!("K(X) is not inside int X (‖I − C·DH(X)‖∞ = {norm:.3e})")
            },
        }
    }
}

/// The approximate inverse of a 2×2 matrix (steering only).
pub fn inverse2(d: [[f64; 2]; 2]) -> Option<[[f64; 2]; 2]> {
    let det = d[0][0] * d[1][1] - d[0][1] * d[1][0];
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    Some([
        [d[1][1] / det, -d[0][1] / det],
        [-d[1][0] / det, d[0][0] / det],
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// H(x, y) = (x² − 2, y − x): the zero (√2, √2).
    fn h(x: I, y: I) -> [I; 2] {
        [x * x - I::point(2.0), y - x]
    }
    fn dh(x: I) -> [[I; 2]; 2] {
        [[x + x, I::zero()], [-I::one(), I::one()]]
    }

    fn run(centre: [f64; 2], r: f64) -> KrawczykOutcome {
        let x = [
            I::new(centre[0] - r, centre[0] + r).unwrap(),
            I::new(centre[1] - r, centre[1] + r).unwrap(),
        ];
        let m = centre;
        let dm = dh(I::point(m[0])).map(|row| row.map(|v| v.mid()));
        let c = inverse2(dm).unwrap();
        krawczyk(m, h(I::point(m[0]), I::point(m[1])), c, dh(x[0]), x)
    }

    #[test]
    fn proves_the_root_of_a_known_map() {
        let s = std::f64::consts::SQRT_2;
        let out = run([s, s], 1e-6);
        assert!(out.is_unique(), "{out:?}");
        let k = out.k();
        assert!(k[0].contains(s) && k[1].contains(s));
    }

    #[test]
    fn refuses_a_box_without_a_root() {
        let out = run([1.6, 1.6], 0.05);
        assert!(matches!(out, KrawczykOutcome::NoZero { .. }), "{out:?}");
    }

    #[test]
    fn too_wide_a_box_is_inconclusive() {
        let out = run([1.5, 1.5], 2.5);
        assert!(
            matches!(out, KrawczykOutcome::Inconclusive { .. }),
            "{out:?}"
        );
    }
}
