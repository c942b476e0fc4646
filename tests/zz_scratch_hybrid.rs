use walker_prove::params::ParamFile;
use walker_prove::taylor::WalkerSeries;
use walker_prove::hybrid::HybridSettings;
use walker_prove::stability as st;

#[test]
fn explore() {
    let pf = ParamFile::read(concat!(env!("CARGO_MANIFEST_DIR"), "/proofs/gomes-ruina-2005/params.toml")).unwrap();
    let ws = WalkerSeries::new();
    let g = st::Gait::find(&pf, &ws).unwrap();
    let t0 = std::time::Instant::now();
    let fo = st::first_order(&ws, &g);
    println!("{fo:?}");
    let m = st::monodromy(&ws, &g);
    println!("eig {:?}", m.eigenvalues);
    let hs = HybridSettings::default();
    let runs = st::sweep(&ws, &g, &st::Direction::ALL, &st::default_sizes(), 8, &hs);
    let (laws, jumps) = st::fit(&runs, &g, &fo, 1e-7);
    for l in &laws { println!("{l:?}"); }
    for j in &jumps { println!("{j:?}"); }
    let ev = st::evidence(&runs);
    println!("{ev:?} {:?}", st::numerical_verdict(&ev, &runs));
    println!("numerical {:?}", t0.elapsed());
    let t1 = std::time::Instant::now();
    let cert = walker_prove::certify::certify(&pf, &walker_prove::certify::settings_from(&pf), &Default::default(), &mut |_, _| {}).unwrap();
    println!("certify {:?}", t1.elapsed());
    let cp = st::certified_part(&pf, &cert, &hs);
    println!("certified part {:?}", t1.elapsed());
    match &cp {
        Ok(c) => {
            println!("{:#?}", c.touchdown);
            println!("{:#?}", c.sqrt_law);
            println!("df {:?}", c.df);
            println!("{:#?}", c.jump);
        }
        Err(e) => println!("ERR {e}"),
    }
    for s in st::statements(&g, &fo, &laws, &jumps, &ev, Some(&cp)) { println!("[{}] {}", s.label, s.claim); }
    st::perturb_figure(&runs, &g, std::path::Path::new("/tmp/scratch/sweep.svg")).unwrap();
}
