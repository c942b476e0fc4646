//! walker-prove: a computer-assisted proof of the Gomes–Ruina collisionless walking gait.
//!
//! See the README for the theorem a certificate asserts and how each part is proved.

// Index loops mirror the mathematics (matrix and Taylor-coefficient indices).
#![allow(clippy::needless_range_loop)]
pub mod animate;
pub mod certificate;
pub mod certify;
pub mod continuation;
pub mod convergence;
pub mod dual;
pub mod dynamics;
pub mod enclose;
pub mod enclose_mp;
pub mod hybrid;
pub mod interval;
pub mod krawczyk;
pub mod model;
pub mod mp_interval;
pub mod params;
pub mod plot;
pub mod scalar;
pub mod search;
pub mod stability;
pub mod taylor;
pub mod theorem;
