//! The proofs: the Krawczyk operator, the certifier and its certificates, certified
//! continuation, the theorem about the model family, and the stability verdict.

pub mod certificate;
pub mod certify;
pub mod continuation;
pub mod krawczyk;
pub mod stability;
pub mod theorem;
