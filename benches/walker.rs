//! Time of the f64 searches on the paper's case: the default Taylor search (the whole Newton
//! from the guess) and the paper's RK4 + Hénon search at h = 10^-4.5.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use walker_prove::flow::taylor::WalkerSeries;
use walker_prove::models::gomes_ruina::params::ParamFile;
use walker_prove::studies::search::{self, TaylorControl};

fn paper() -> ParamFile {
    ParamFile::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/proofs/gomes-ruina-2005/params.toml"
    ))
    .expect("the shipped case parses")
}

fn searches(c: &mut Criterion) {
    let pf = paper();
    let p = pf.params_f64();
    let guess = pf.guess_f64();
    let tol = pf.search.tolerance;
    let ws = WalkerSeries::new();
    let ctl = TaylorControl::default();
    c.bench_function("search taylor (Newton from the guess)", |b| {
        b.iter(|| {
            let map = |aw| search::shooting_map_taylor(&ws, &p, aw, &ctl);
            black_box(search::newton(black_box(guess), 30, tol, &map).expect("converges"))
        })
    });
    let h = 10f64.powf(-4.5);
    let mut g = c.benchmark_group("rk4");
    g.sample_size(10);
    g.bench_function("search rk4 h = 10^-4.5 (Newton from the guess)", |b| {
        b.iter(|| {
            let map = |aw| search::shooting_map_rk4(&p, aw, h, ctl.t_max);
            black_box(
                search::newton(black_box(guess), 30, tol.max(1e-10), &map).expect("converges"),
            )
        })
    });
    g.finish();
}

criterion_group!(benches, searches);
criterion_main!(benches);
