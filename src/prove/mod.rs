//! The proofs: the Krawczyk operator, the certifier and its certificates, certified
//! continuation, the theorem about the model family, and the stability verdict.

pub mod certificate;
pub mod certify;
pub mod continuation;
pub mod document;
pub mod fixed_point;
pub mod full_step;
pub mod krawczyk;
pub mod model_certificate;
pub mod model_conditions;
pub mod model_continuation;
pub mod stability;
pub mod theorem;
pub mod tube;

/// The field tables of every document `verify` reads, as Markdown (`verify --fields`).
pub fn fields_tables() -> String {
    [
        document::markdown(
            "### Gait certificate (`walker-prove certificate`)",
            certificate::FIELDS,
        ),
        document::markdown(
            "### Continuation document (`walker-prove continuation`)",
            continuation::FIELDS,
        ),
        document::markdown(
            "### Theorem certificate (`walker-prove theorem certificate`)",
            theorem::FIELDS,
        ),
        document::markdown(
            "### Model certificate (`walker-prove model certificate`)",
            model_certificate::FIELDS,
        ),
        document::markdown(
            "### Model continuation (`walker-prove model continuation`)",
            model_continuation::FIELDS,
        ),
    ]
    .join("\n")
}
