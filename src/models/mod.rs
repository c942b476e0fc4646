//! The models, each written once over [`crate::arith::scalar::Scalar`].

pub mod formula;
pub mod gomes_ruina;
pub mod model;
pub mod model_file;
pub mod second_order;
pub mod simplest_walker;
