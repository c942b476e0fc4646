//! The extended-precision point enclosure of H(m) and the 12-digit proof.

use walker_prove::enclose::{EncloseSettings, FlowEncloser};
use walker_prove::enclose_mp::{enclose_point_mp, params_mp, MpSettings};
use walker_prove::interval::Interval as I;
use walker_prove::params::ParamFile;

fn paper() -> ParamFile {
    ParamFile::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/proofs/gomes-ruina-2005/params.toml"
    ))
    .expect("the shipped case parses")
}

const M: [f64; 2] = [0.7167497283862961, -7.431206019534307];

#[test]
#[ignore]
fn measure() {
    let pf = paper();
    let params = pf.params_interval();
    let bits: u32 = std::env::var("BITS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(128);
    let order: usize = std::env::var("ORDER")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    let tol: f64 = std::env::var("TOL")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.0);
    let pm = params_mp(&pf, bits);
    let mut s = MpSettings::for_precision(bits).with_order(order);
    if tol > 0.0 {
        s.step_tolerance = tol;
    }
    let t0 = std::time::Instant::now();
    let e = enclose_point_mp(&params, &pm, M, &s, |_| {}).expect("encloses");
    let dt = t0.elapsed().as_secs_f64();
    for st in &e.steps {
        println!(
            "t {:.5} h {:.4e} width {:.2e} rem {:.2e} rem@c {:.2e}",
            st.t, st.h, st.width, st.remainder, st.remainder_at_centre
        );
    }
    println!(
        "bits {bits} order {} steps {} time {dt:.3}s",
        e.order,
        e.steps.len()
    );
    println!("H = {} , {}", e.h[0], e.h[1]);
    println!("widths {:?}", e.h_width());
    println!("t* = {}", e.crossing_time);
    println!(
        "E0 = {:?}\nE1 = {:?}",
        e.energy_initial, e.energy_at_section
    );
    let f = FlowEncloser::new(&params, EncloseSettings::default())
        .enclose_map(I::point(M[0]), I::point(M[1]), false, |_| {})
        .unwrap();
    println!("f64 H = {} , {}", f.h[0], f.h[1]);
}
