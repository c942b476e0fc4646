//! walker-prove: computer-assisted proofs about walking machines.
//!
//! The crate is layered; each layer uses only the ones above it in this list:
//!
//! 1. [`arith`]: the [`Scalar`](arith::scalar::Scalar) trait and its implementations: rigorous
//!    intervals, multiprecision intervals, duals.
//! 2. [`models`]: the models, written once over `Scalar` (the Gomes–Ruina walker).
//! 3. [`flow`]: the validated flow: Taylor tapes, the a-priori enclosure, Lohner sets, C¹, the
//!    section crossing, and the step control that steers them.
//! 4. [`studies`]: floating-point studies (search, convergence, the hybrid walk). Approximate:
//!    they steer proofs, never enter them.
//! 5. [`prove`]: the proofs: Krawczyk, certify, certificates, continuation, theorems, stability.
//! 6. [`pictures`]: figures and animations.
//!
//! The command line (`src/cli/`, in the binary) sits on top. See the README for the theorem a
//! certificate asserts and how each part is proved.

// Index loops mirror the mathematics (matrix and Taylor-coefficient indices).
#![allow(clippy::needless_range_loop)]
pub mod arith;
pub mod flow;
pub mod models;
pub mod pictures;
pub mod prove;
pub mod studies;
