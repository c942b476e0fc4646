//! Time of the validated enclosures on the paper's case (issue 3 and 4 benchmarks):
//!
//! * the point enclosure `H(m)` at the f64 root `m` (CAPD 6.1: about 0.25 s);
//! * the C¹ enclosure of `H` and `DH` over the box of radius 1e-10 around `m` (CAPD: 0.61 s);
//! * the whole certification, as a library call: search, both enclosures (in parallel), the
//!   Krawczyk tests and the conditions (CAPD's whole proof: 0.86 s);
//! * one certified continuation segment (the thin tube, the C¹ tube, Krawczyk, the conditions).
//!
//! Run with `cargo bench --bench enclose -- --warm-up-time 1 --measurement-time 5
//! --sample-size 10`. The Taylor order and step counts are printed once.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use walker_prove::arith::interval::Interval as I;
use walker_prove::flow::enclose::FlowEncloser;
use walker_prove::flow::taylor::WalkerSeries;
use walker_prove::models::gomes_ruina::params::ParamFile;
use walker_prove::prove::certify::{self, BoxPolicy};
use walker_prove::prove::continuation;
use walker_prove::studies::search::{self, TaylorControl};

fn paper() -> ParamFile {
    ParamFile::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/proofs/gomes-ruina-2005/params.toml"
    ))
    .expect("the shipped case parses")
}

fn enclosures(c: &mut Criterion) {
    let pf = paper();
    let params = pf.params_interval();
    let settings = certify::settings_from(&pf);
    let ws = WalkerSeries::new();
    let pmid = pf.params_f64();
    let map = |aw| search::shooting_map_taylor(&ws, &pmid, aw, &TaylorControl::default());
    let m = search::newton(pf.guess_f64(), 30, pf.search.tolerance, &map)
        .expect("the f64 root")
        .aw;
    let r = I::new(-1e-10, 1e-10).unwrap();
    let enc = FlowEncloser::new(&params, settings.clone());

    let point = enc
        .enclose_map(I::point(m[0]), I::point(m[1]), false, |_| {})
        .expect("point enclosure");
    let boxed = enc
        .enclose_map(I::point(m[0]) + r, I::point(m[1]) + r, true, |_| {})
        .expect("C¹ enclosure");
    eprintln!(
        "order {} (Jacobian orders {} with C¹, {} for the point): point enclosure {} steps, \
         widths {:.2e} {:.2e}; C¹ box (radius 1e-10) {} steps",
        point.order,
        settings.jacobian_order,
        settings.point_jacobian_order,
        point.steps.len(),
        point.h[0].wid(),
        point.h[1].wid(),
        boxed.steps.len()
    );

    let mut g = c.benchmark_group("enclose");
    g.sample_size(10);
    g.bench_function("H(m) point enclosure", |b| {
        b.iter(|| {
            black_box(
                enc.enclose_map(I::point(black_box(m[0])), I::point(m[1]), false, |_| {})
                    .expect("point enclosure"),
            )
        })
    });
    g.bench_function("H, DH over radius 1e-10 (C1)", |b| {
        b.iter(|| {
            black_box(
                enc.enclose_map(
                    I::point(black_box(m[0])) + r,
                    I::point(m[1]) + r,
                    true,
                    |_| {},
                )
                .expect("C¹ enclosure"),
            )
        })
    });
    g.bench_function("certify (library, whole proof)", |b| {
        b.iter(|| {
            let run = certify::certify(
                black_box(&pf),
                &settings,
                &BoxPolicy::default(),
                &mut |_, _| {},
            )
            .expect("certifies");
            assert!(run.certified());
            black_box(run)
        })
    });
    // One continuation segment of width 1e-4 in the spring at the published gait: the thin tube,
    // the C¹ tube and Krawczyk (issue 6); the f64 branch point is computed outside the loop. With
    // the single gait's settings, and with `continue`'s own (`continuation::segment_settings`).
    let index = continuation::parameter_index("spring").expect("a parameter");
    let bp = continuation::branch_point(&ws, &pmid, index, 1.5, m, pf.search.tolerance)
        .expect("the branch point");
    for (name, settings) in [
        ("continuation segment, width 1e-4", settings.clone()),
        (
            "continuation segment, width 1e-4, continue's settings",
            continuation::segment_settings(),
        ),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                let s = continuation::certify_segment(
                    black_box(&params),
                    index,
                    1.5 - 5e-5,
                    1.5 + 5e-5,
                    &bp,
                    &settings,
                );
                assert_eq!(s.outcome, continuation::SegmentOutcome::Certified);
                black_box(s)
            })
        });
    }
    // As `continue` runs a segment after the first: `Y` guessed from the last segment's
    // `G(0, [κ])` (here the same segment's), the thin tube carried through the C¹ run.
    let segment = continuation::segment_settings();
    let (_, steering) = continuation::certify_segment_near(
        &params,
        index,
        1.5 - 5e-5,
        1.5 + 5e-5,
        &bp,
        &segment,
        None,
    );
    let guess = steering.needed;
    g.bench_function(
        "continuation segment, width 1e-4, continue's settings, the thin tube carried",
        |b| {
            b.iter(|| {
                let (s, _) = continuation::certify_segment_near(
                    black_box(&params),
                    index,
                    1.5 - 5e-5,
                    1.5 + 5e-5,
                    &bp,
                    &segment,
                    guess,
                );
                assert_eq!(s.outcome, continuation::SegmentOutcome::Certified);
                black_box(s)
            })
        },
    );
    g.finish();
}

criterion_group!(benches, enclosures);
criterion_main!(benches);
