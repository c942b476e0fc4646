//! Time of the model kernel (`flow::poincare`, `prove::fixed_point`) against a yardstick measured
//! in the same run: the Gomes–Ruina walker's whole `certify` as a library call.
//!
//! * the simplest walker's stable gait at slope 0.009: search, Krawczyk, stability;
//! * the van der Pol cycle (a formula file): the same, in double and at 128 bits;
//! * the Gomes–Ruina walker through the generic pipeline (`kind = "gomes-ruina"`), against its
//!   own engine (the yardstick);
//! * the yardstick: the walker's certification of the paper's case.
//!
//! Run with `cargo bench --bench models -- --warm-up-time 1 --measurement-time 5
//! --sample-size 10`; the ratios to the yardstick are what to compare between machines.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use walker_prove::models::gomes_ruina::params::ParamFile;
use walker_prove::models::model_file::ModelFile;
use walker_prove::prove::certify::{self, BoxPolicy};
use walker_prove::prove::model_certificate;

fn file(rel: &str) -> String {
    format!("{}/{rel}", env!("CARGO_MANIFEST_DIR"))
}

fn models(c: &mut Criterion) {
    let walker = ParamFile::read(&file("proofs/gomes-ruina-2005/params.toml")).expect("parses");
    let settings = certify::settings_from(&walker);
    c.bench_function("yardstick: Gomes–Ruina certify", |b| {
        b.iter(|| {
            let r = certify::certify_with(
                &walker,
                &settings,
                &BoxPolicy::default(),
                None,
                &mut |_, _| {},
            );
            black_box(r.expect("certified").certified())
        })
    });
    for (name, rel) in [
        (
            "simplest walker certify (slope 0.009)",
            "proofs/simplest-walker/params.toml",
        ),
        (
            "van der Pol certify (formula file)",
            "proofs/van-der-pol/params.toml",
        ),
        (
            "van der Pol certify at 128 bits",
            "proofs/van-der-pol/params-128bit.toml",
        ),
        (
            "Gomes–Ruina walker certify as a library model",
            "proofs/gomes-ruina-2005/params-model.toml",
        ),
    ] {
        let f = ModelFile::read(&file(rel)).expect("parses");
        c.bench_function(name, |b| {
            b.iter(|| {
                black_box(
                    model_certificate::certify_with(&f, f.precision)
                        .expect("certified")
                        .proof
                        .unique,
                )
            })
        });
    }
}

criterion_group!(benches, models);
criterion_main!(benches);
