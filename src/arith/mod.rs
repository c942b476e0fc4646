//! The arithmetic: the [`scalar::Scalar`] trait every model is written over, and its rigorous
//! implementations (intervals, multiprecision intervals) and derivative carriers (duals).

pub mod dual;
pub mod interval;
pub mod mp_float;
pub mod mp_interval;
pub mod scalar;
pub mod tape;
