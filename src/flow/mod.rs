//! The validated flow: Taylor coefficients from the model's own code, a-priori enclosures,
//! Lohner sets, the C¹ flow and the section crossing, in double and in multiprecision.

pub mod along;
pub mod dynamics;
pub mod enclose;
pub mod enclose_mp;
pub mod lohner;
pub mod poincare;
pub mod poincare_mp;
pub mod series;
pub mod step;
pub mod taylor;
