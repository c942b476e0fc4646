//! Floating-point studies: the f64 search (the paper's method and a fast Taylor mode), the
//! convergence study of its Fig. 3, the hybrid walk with foot collisions, and the perturbation
//! studies of the gait's stability. Approximate throughout: a result here may steer a proof,
//! never be part of one.

pub mod convergence;
pub mod hybrid;
pub mod perturbation;
pub mod search;
