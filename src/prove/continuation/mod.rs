//! Certified continuation of the gait in one model parameter `κ`.
//!
//! # The segment theorem
//!
//! A segment is a parameter interval `[κ_lo, κ_hi]` with a centre `κ0` (a double), an f64 point
//! `x0` of the branch at `κ0` and its f64 tangent `x′`. Its tube is
//! `x(κ, y) = x0 + x′ (κ − κ0) + y`, `y ∈ Y`. With `G(y, κ) = H(x(κ, y), κ)`, the segment is
//! certified when the parametric Krawczyk operator
//!
//! `K = −C·G(0, [κ]) + (I − C·D_yG(Y, [κ])) Y ⊂ int Y`,
//!
//! which proves, for every `κ` in the interval, a unique `y(κ) ∈ Y` with `G(y(κ), κ) = 0`: a unique
//! gait of the parameter value `κ` in the tube's slice (Krawczyk 1969; the parametric form as in
//! Neumaier, *Interval methods for systems of equations*, 1990, §5.1). The gait conditions are
//! then proved over the whole tube.
//!
//! # Why the tube, and how it is enclosed
//!
//! The branch is steep (`|dw/dκ| ≈ 3.7` at the published gait), so a box fixed over the segment
//! is wide in `w`, and with `κ` an independent interval `H` over it is about 10³ times wider than
//! the tube's. Both enclosures here keep the correlation between the initial state and `κ`, to
//! second order in `Δ = κ − κ0` ([`crate::flow::enclose::LohnerSet`], [`crate::flow::enclose::ParameterDirection`]):
//!
//! * the set is `c + B r + b Δ + b₂ Δ²`. Each step expands the flow along the centre curve
//!   `γ(Δ) = c + b Δ + b₂ Δ²`: the first-order column is the directional derivative `D_(b,1) φ`
//!   at the thin centre `(c, κ0)`, and the second-order one is `½ d²/dΔ² φ(γ(Δ), κ0 + Δ)` over
//!   the curve (hyper-dual series with their own a-priori bound). So `G(0, [κ])` from the thin
//!   tube is close to its true size `|G_ΔΔ| δ²/2`, not to the first-order overestimation;
//! * `DH` over the tube is kept affine in `Δ`: each step's Jacobian is split as
//!   `J(c + B r, κ0) + D_(b,1) J · Δ` and the variational matrix is carried as `V0 + V1 Δ`, so the
//!   Jacobian's dependence on the parameter stays correlated from step to step.
//!
//! With both, segments of width about 1e-4 certify at the published gait (about 2e-6 with a
//! first-order tube); the limit is then the C¹ overestimation over the offset box `Y`.

//! # Soundness
//! `κ0`, `x0`, `x′`, `C` and the segment sizes only steer. The parameter interval has double
//! endpoints (exact), every other parameter is the exact enclosure of the decimal written, and
//! every number of a claim is computed in outward-rounded interval arithmetic.

pub mod branch;
pub mod coverage;
pub mod document;
pub mod segment;
pub mod width;

pub use branch::*;
pub use coverage::*;
pub use document::*;
pub use segment::*;
pub use width::*;
