//! The test suite, one module per concern, built as one binary (one link instead of nineteen).
//!
//! Run it with `cargo test --release` (the README's test command).

#![allow(clippy::excessive_precision)]

mod arith_full_range;
mod certificates;
mod certify_cli;
mod cli;
mod common;
mod conditions;
mod containment;
mod continuation;
mod energy;
mod extended_precision;
mod forgeries;
mod full_step;
mod hybrid;
mod interval_jets;
mod interval_props;
mod itf1788;
mod lagrangian;
mod models;
mod mp_interval;
mod oracle_dashu;
mod parsers;
mod reference_root;
mod rk4_method;
mod soundness;
mod spring_family;
mod stability;
mod symbolic;
mod symmetry;
mod theorem;
mod walker_model;
