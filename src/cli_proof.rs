//! The rigorous subcommands: `enclose`, `certify`, `verify`.

use crate::cli::read_params;
use clap::Subcommand;
use serde_json::json;
use num_traits::{One, Zero};
use std::process::ExitCode;
use std::time::Instant;
use walker_prove::enclose::{EncloseSettings, FlowEncloser};
use walker_prove::interval::Interval as I;
use walker_prove::search::{self, TaylorControl};
use walker_prove::taylor::WalkerSeries;

const NEGATIVE: u8 = 1;
const BAD_INPUT: u8 = 2;

#[derive(Subcommand)]
pub enum ProofCommand {
    /// Enclose H (and DH) rigorously over the box of radius R around the guess.
    Enclose {
        file: String,
        /// Half-width of the box in both unknowns (0: the point).
        #[arg(long, default_value_t = 0.0)]
        radius: f64,
        /// Taylor order (default: [certify] order).
        #[arg(long)]
        order: Option<usize>,
        /// Print one JSON object on stdout.
        #[arg(long)]
        json: bool,
        /// Jorba–Zou tolerance steering the step size (default 1e-18).
        #[arg(long)]
        step_tolerance: Option<f64>,
        /// Print the enclosure widths at every step.
        #[arg(long)]
        trace: bool,
    },
}

/// Dispatch a rigorous subcommand.
pub fn run(c: ProofCommand) -> ExitCode {
    match c {
        ProofCommand::Enclose {
            file,
            radius,
            order,
            json,
            trace,
            step_tolerance,
        } => cmd_enclose(&file, radius, order, json, trace, step_tolerance),
    }
}

fn interval_json(x: I) -> serde_json::Value {
    json!([x.inf(), x.sup()])
}

fn cmd_enclose(
    file: &str,
    radius: f64,
    order: Option<usize>,
    json: bool,
    trace: bool,
    step_tolerance: Option<f64>,
) -> ExitCode {
    let pf = match read_params(file) {
        Ok(p) => p,
        Err(c) => return c,
    };
    if !(radius.is_finite() && radius >= 0.0) {
        eprintln!("error: --radius must be a non-negative number");
        return ExitCode::from(BAD_INPUT);
    }
    let params = pf.params_interval();
    let mut settings = EncloseSettings {
        order: pf.certify.order,
        ..EncloseSettings::default()
    };
    if let Some(o) = order {
        if !(4..=60).contains(&o) {
            eprintln!("error: --order must be in 4..=60");
            return ExitCode::from(BAD_INPUT);
        }
        settings.order = o;
    }
    if let Some(t) = step_tolerance {
        if !(t > 0.0 && t < 1.0) {
            eprintln!("error: --step-tolerance must be in (0, 1)");
            return ExitCode::from(BAD_INPUT);
        }
        settings.step_tolerance = t;
    }
    let [ga, gw] = pf.guess_interval();
    let r = I::new(-radius, radius).expect("radius ≥ 0");
    let (a, w) = (ga + r, gw + r);
    let c1 = radius > 0.0;
    let start = Instant::now();
    let enc = FlowEncloser::new(&params, settings.clone());
    let m = match enc.enclose_map(a, w, c1, |_| {}) {
        Ok(m) => m,
        Err(e) => {
            if json {
                println!("{}", json!({"enclosed": false, "reason": e.to_string()}));
            }
            eprintln!("enclose: no enclosure: {e}");
            return ExitCode::from(NEGATIVE);
        }
    };
    let elapsed = start.elapsed().as_secs_f64();
    // Krawczyk contraction ‖I − C·DH(X)‖∞ with C the f64 inverse of DH at the centre.
    let contraction = m.dh.and_then(|dh| {
        let ws = WalkerSeries::new();
        let centre = search::shooting_map_taylor(
            &ws,
            &pf.params_f64(),
            [a.mid(), w.mid()],
            &TaylorControl::default(),
        )
        .ok()?;
        let d = centre.dh?;
        let det = d[0][0] * d[1][1] - d[0][1] * d[1][0];
        let c = [[d[1][1] / det, -d[0][1] / det], [-d[1][0] / det, d[0][0] / det]];
        let mut norm: f64 = 0.0;
        for (i, ci) in c.iter().enumerate() {
            let mut row = 0.0;
            for j in 0..2 {
                let mut e = if i == j { I::one() } else { I::zero() };
                for (k, cik) in ci.iter().enumerate() {
                    e = e - I::point(*cik) * dh[k][j];
                }
                row += e.mag();
            }
            norm = norm.max(row);
        }
        Some(norm)
    });
    let steps = m.steps.len();
    if trace {
        for (k, s) in m.steps.iter().enumerate() {
            let wmax = s.width.iter().cloned().fold(0.0, f64::max);
            println!(
                "step {k:3} t = {:.6} h = {:.4e} max width {wmax:.3e}  widths {:?}",
                s.t.mid(),
                s.h,
                s.width.map(|w| format!("{w:.1e}"))
            );
        }
    }
    if json {
        let mut out = json!({
            "enclosed": true,
            "h": [interval_json(m.h[0]), interval_json(m.h[1])],
            "h_width": [m.h[0].wid(), m.h[1].wid()],
            "half_period": interval_json(m.crossing_time),
            "steps": steps,
            "order": m.order,
            "seconds": elapsed,
            "energy_initial": interval_json(m.energy_initial),
            "energy_at_section": interval_json(m.energy_at_section),
            "transversal_rate": interval_json(m.transversal_rate),
        });
        if let Some(dh) = m.dh {
            out["dh"] = json!(dh.map(|row| row.map(interval_json)));
        }
        if let Some(c) = contraction {
            out["contraction"] = json!(c);
        }
        println!("{out}");
        return ExitCode::SUCCESS;
    }
    println!(
        "Enclosure of H over a = {a}, w = {w} (order {}, {steps} steps, {elapsed:.3} s):",
        m.order
    );
    println!("  θ2(t*)     ∈ {}   width {:.3e}", m.h[0], m.h[0].wid());
    println!("  θ3(t*) − π ∈ {}   width {:.3e}", m.h[1], m.h[1].wid());
    println!(
        "  t*         ∈ {}   width {:.3e}",
        m.crossing_time,
        m.crossing_time.wid()
    );
    println!("  θ̇1 over the last step ∈ {} (transversal)", m.transversal_rate);
    println!(
        "  energy: initial ∈ {}, at the section ∈ {}",
        m.energy_initial, m.energy_at_section
    );
    if let Some(dh) = m.dh {
        for (i, row) in dh.iter().enumerate() {
            println!("  DH[{i}] = [{}, {}]", row[0], row[1]);
        }
    }
    if let Some(c) = contraction {
        println!("  Krawczyk contraction ‖I − C·DH(X)‖∞ = {c:.3e}");
    }
    ExitCode::SUCCESS
}
