//! The rigorous subcommands: `enclose`, `certify`, `verify`.

use crate::cli::read_params;
use clap::Subcommand;
use serde_json::json;
use std::process::ExitCode;
use std::time::Instant;
use walker_prove::arith::interval::Interval as I;
use walker_prove::flow::enclose::{EncloseSettings, FlowEncloser};
use walker_prove::flow::taylor::WalkerSeries;
use walker_prove::prove::certificate::Certificate;
use walker_prove::prove::certify::Verdict;
use walker_prove::prove::continuation::Selection;
use walker_prove::prove::krawczyk::KrawczykOutcome;
use walker_prove::studies::search::{self, TaylorControl};

const NEGATIVE: u8 = 1;
const BAD_INPUT: u8 = 2;

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum WrappingArg {
    /// B' = mid(J B), falling back to QR when ill-conditioned.
    Parallelepiped,
    /// B' = Q of a pivoted QR of mid(J B) (Lohner's QR method).
    Qr,
}

#[derive(Subcommand)]
pub enum ProofCommand {
    /// Prove that a box holds exactly one gait, and prove or refute its conditions.
    Certify {
        file: String,
        /// Print one JSON object on stdout.
        #[arg(long)]
        json: bool,
        /// Write a certificate (JSON) that `verify` re-checks.
        #[arg(short = 'o', long = "out")]
        out: Option<String>,
        /// Working precision in bits of the point enclosure (53 = double).
        #[arg(long)]
        precision: Option<u32>,
        /// Taylor order (default: [certify] order).
        #[arg(long)]
        order: Option<usize>,
        /// Grow the isolating box to the largest radius Krawczyk still proves (more C¹ runs).
        #[arg(long)]
        maximise_isolating: bool,
        /// Conditions that must also hold for exit code 0: for the walker's engine
        /// `unilateral` (a positive stance normal force); for a model, the names of its
        /// conditions (`certify --json` lists them).
        #[arg(long, value_name = "CONDITION")]
        require: Vec<String>,
    },
    /// Re-prove a document (gait certificate, continuation document or theorem certificate):
    /// re-run its inputs, recompute its claims, and refuse unknown fields.
    Verify {
        /// The document (JSON) to re-prove.
        #[arg(required_unless_present = "fields", value_name = "DOCUMENT")]
        cert: Option<String>,
        /// Print one JSON object on stdout.
        #[arg(long)]
        json: bool,
        /// Continuation documents: re-prove every segment at a verdict boundary and N others
        /// (chosen from --seed); the rest are taken as claimed, and the output says so.
        #[arg(long, value_name = "N")]
        sample: Option<usize>,
        /// The seed of --sample (CI passes the commit).
        #[arg(long, default_value = "", requires = "sample")]
        seed: String,
        /// Continuation documents: re-prove part i of n of the certified segments (the rest
        /// are taken as claimed); the n parts together re-prove all of them.
        #[arg(long, value_name = "i/n", conflicts_with = "sample")]
        shard: Option<String>,
        /// Print the kind of every field of every document (input, claim, steering, record)
        /// as Markdown tables, and exit.
        #[arg(long)]
        fields: bool,
    },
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
        /// Taylor order of the flow's Jacobian (default 10, at most the Taylor order).
        #[arg(long)]
        jacobian_order: Option<usize>,
        /// Wrapping control of the Lohner set (default: parallelepiped).
        #[arg(long, value_enum)]
        wrapping: Option<WrappingArg>,
        /// Print the enclosure widths at every step.
        #[arg(long)]
        trace: bool,
        /// Working precision in bits of the point enclosure (53 = double; more needs --radius 0).
        #[arg(long)]
        precision: Option<u32>,
    },
}

/// Dispatch a rigorous subcommand.
pub fn run(c: ProofCommand) -> ExitCode {
    match c {
        ProofCommand::Certify {
            file,
            json,
            out,
            precision,
            order,
            require,
            maximise_isolating,
        } => {
            let policy = walker_prove::prove::certify::BoxPolicy {
                maximise_isolating,
                ..Default::default()
            };
            cmd_certify(
                &file,
                json,
                out.as_deref(),
                precision,
                order,
                &require,
                &policy,
            )
        }
        ProofCommand::Verify {
            cert,
            json,
            sample,
            seed,
            shard,
            fields,
        } => {
            if fields {
                print!("{}", walker_prove::prove::fields_tables());
                return ExitCode::SUCCESS;
            }
            let selection = match (sample, shard) {
                (Some(count), _) => Selection::Sample { count, seed },
                (None, Some(text)) => match crate::cli::continuation::parse_shard(&text) {
                    Some([index, count]) => Selection::Shard { index, count },
                    None => {
                        eprintln!("error: --shard {text}: expected i/n with 0 ≤ i < n");
                        return ExitCode::from(BAD_INPUT);
                    }
                },
                (None, None) => Selection::All,
            };
            cmd_verify(cert.as_deref().unwrap_or_default(), json, &selection)
        }
        ProofCommand::Enclose {
            file,
            radius,
            order,
            json,
            trace,
            step_tolerance,
            jacobian_order,
            wrapping,
            precision,
        } => {
            let walker_only =
                trace || step_tolerance.is_some() || jacobian_order.is_some() || wrapping.is_some();
            if let Some(code) = crate::cli::models::enclose_if_model(
                &file,
                radius,
                order,
                precision,
                walker_only,
                json,
            ) {
                return code;
            }
            cmd_enclose(
                &file,
                radius,
                order,
                json,
                trace,
                step_tolerance,
                jacobian_order,
                wrapping.unwrap_or(WrappingArg::Parallelepiped),
                precision,
            )
        }
    }
}

fn interval_json(x: I) -> serde_json::Value {
    json!([x.inf(), x.sup()])
}

#[allow(clippy::too_many_arguments)]
fn cmd_enclose(
    file: &str,
    radius: f64,
    order: Option<usize>,
    json: bool,
    trace: bool,
    step_tolerance: Option<f64>,
    jacobian_order: Option<usize>,
    wrapping: WrappingArg,
    precision: Option<u32>,
) -> ExitCode {
    let pf = match read_params(file) {
        Ok(p) => p,
        Err(c) => return c,
    };
    if !(radius.is_finite() && radius >= 0.0) {
        eprintln!("error: --radius must be a non-negative number");
        return ExitCode::from(BAD_INPUT);
    }
    let precision = precision.unwrap_or(53);
    if !(53..=walker_prove::arith::mp_interval::MAX_PRECISION).contains(&precision) {
        eprintln!(
            "error: --precision must be in 53..={} (53 = double)",
            walker_prove::arith::mp_interval::MAX_PRECISION
        );
        return ExitCode::from(BAD_INPUT);
    }
    if precision > 53 {
        if radius > 0.0 {
            eprintln!("error: --precision above 53 is for the point enclosure (--radius 0); the C¹ box enclosure is in double");
            return ExitCode::from(BAD_INPUT);
        }
        return cmd_enclose_mp(&pf, precision, order, json, trace, step_tolerance);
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
    if let Some(q) = jacobian_order {
        if !(1..=settings.order).contains(&q) {
            eprintln!(
                "error: --jacobian-order must be in 1..={} (the Taylor order)",
                settings.order
            );
            return ExitCode::from(BAD_INPUT);
        }
        settings.jacobian_order = q;
        settings.point_jacobian_order = q;
    }
    settings.wrapping = match wrapping {
        WrappingArg::Parallelepiped => walker_prove::flow::enclose::Wrapping::Parallelepiped,
        WrappingArg::Qr => walker_prove::flow::enclose::Wrapping::Qr,
    };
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
    if trace {
        println!("a-priori iterations: {}", m.apriori_iterations);
    }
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
        let c = walker_prove::prove::krawczyk::inverse2(centre.dh?)?;
        Some(walker_prove::prove::krawczyk::contraction(&c, &dh))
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
    println!(
        "  θ̇1 over the last step ∈ {} (transversal)",
        m.transversal_rate
    );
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

/// `enclose --precision BITS`: H at the guess's decimals (enclosed exactly) in extended precision.
fn cmd_enclose_mp(
    pf: &walker_prove::models::gomes_ruina::params::ParamFile,
    bits: u32,
    order: Option<usize>,
    json: bool,
    trace: bool,
    step_tolerance: Option<f64>,
) -> ExitCode {
    use walker_prove::arith::mp_interval::{self, MpInterval};
    use walker_prove::flow::enclose_mp::{self, MpEncloser};
    let Some(mut settings) = walker_prove::prove::certify::mp_settings_for(pf, bits) else {
        return ExitCode::from(BAD_INPUT);
    };
    if let Some(o) = order {
        if !(4..=120).contains(&o) {
            eprintln!("error: --order must be in 4..=120 with --precision");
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
    let params = pf.params_interval();
    let params_mp = enclose_mp::params_mp(pf, bits);
    let [a, w] = mp_interval::with_precision(bits, || {
        pf.guess
            .clone()
            .map(|n| MpInterval::from_decimal(&n.text).expect("validated at parse time"))
    });
    let start = Instant::now();
    let enc = MpEncloser::new(&params, &params_mp, settings);
    let e = match enc.enclose_box(&a, &w, |_| {}) {
        Ok(e) => e,
        Err(e) => {
            if json {
                println!("{}", json!({"enclosed": false, "reason": e.to_string()}));
            }
            eprintln!("enclose: no enclosure: {e}");
            return ExitCode::from(NEGATIVE);
        }
    };
    let elapsed = start.elapsed().as_secs_f64();
    let h = e.h_f64();
    let t = e.crossing_time_f64();
    let energy = |x: &Option<MpInterval>| {
        x.as_ref()
            .map_or(I::entire(), walker_prove::flow::enclose_mp::mp_to_interval)
    };
    if trace && !json {
        for (k, s) in e.steps.iter().enumerate() {
            println!(
                "step {k:3} t = {:.6} h = {:.4e} spread {:.3e} remainder {:.3e} (at the centre {:.3e})",
                s.t, s.h, s.width, s.remainder, s.remainder_at_centre
            );
        }
    }
    let digits = (bits as f64 * std::f64::consts::LOG10_2).ceil() as usize + 2;
    if json {
        println!(
            "{}",
            json!({
                "enclosed": true,
                "h": [interval_json(h[0]), interval_json(h[1])],
                "h_width": e.h_width(),
                "h_decimal": [format!("{:.*}", digits, e.h[0]), format!("{:.*}", digits, e.h[1])],
                "half_period": interval_json(t),
                "half_period_decimal": format!("{:.*}", digits, e.crossing_time),
                "half_period_width": e.crossing_time.width_f64(),
                "steps": e.steps.len(),
                "order": e.order,
                "precision": bits,
                "seconds": elapsed,
                "energy_initial": interval_json(energy(&e.energy_initial)),
                "energy_at_section": interval_json(energy(&e.energy_at_section)),
                "transversal_rate": interval_json(e.transversal_rate),
            })
        );
        return ExitCode::SUCCESS;
    }
    println!(
        "Enclosure of H at a = {}, w = {} (exact decimals; {bits} bits, order {}, {} steps, {elapsed:.3} s):",
        pf.guess[0].text,
        pf.guess[1].text,
        e.order,
        e.steps.len()
    );
    let [w0, w1] = e.h_width();
    println!("  θ2(t*)     ∈ {:.*}   width {w0:.3e}", digits, e.h[0]);
    println!("  θ3(t*) − π ∈ {:.*}   width {w1:.3e}", digits, e.h[1]);
    println!(
        "  t*         ∈ {:.*}   width {:.3e}",
        digits,
        e.crossing_time,
        e.crossing_time.width_f64()
    );
    println!(
        "  θ̇1 over the last step ∈ {} (transversal)",
        e.transversal_rate
    );
    if let (Some(e0), Some(e1)) = (&e.energy_initial, &e.energy_at_section) {
        println!("  energy: initial ∈ {e0:.30}, at the section ∈ {e1:.30}");
    }
    ExitCode::SUCCESS
}

/// A progress bar (0 to 1000) on a terminal; nothing otherwise.
fn progress_bar() -> Option<indicatif::ProgressBar> {
    crate::cli::progress_bar(1000, "{spinner} {msg:20} [{bar:40}] {elapsed_precise}")
}

fn ijson(x: I) -> serde_json::Value {
    json!([x.inf(), x.sup()])
}

fn cmd_certify(
    file: &str,
    json_out: bool,
    out: Option<&str>,
    precision: Option<u32>,
    order: Option<usize>,
    require: &[String],
    policy: &walker_prove::prove::certify::BoxPolicy,
) -> ExitCode {
    if let Some(code) =
        crate::cli::models::certify_if_model(file, json_out, out, precision, order, require)
    {
        return code;
    }
    if let Some(unknown) = require.iter().find(|r| r.as_str() != "unilateral") {
        eprintln!(
            "error: --require `{unknown}`: the walker's engine knows one condition to require, `unilateral`"
        );
        return ExitCode::from(BAD_INPUT);
    }
    let start = Instant::now();
    let pf = match read_params(file) {
        Ok(p) => p,
        Err(c) => return c,
    };
    let precision = precision.unwrap_or(pf.certify.precision);
    if precision < 53 {
        eprintln!("error: --precision must be at least 53 (53 = double)");
        return ExitCode::from(BAD_INPUT);
    }
    if precision > walker_prove::arith::mp_interval::MAX_PRECISION {
        eprintln!(
            "error: --precision must be at most {} bits",
            walker_prove::arith::mp_interval::MAX_PRECISION
        );
        return ExitCode::from(BAD_INPUT);
    }
    let mp_settings = walker_prove::prove::certify::mp_settings_for(&pf, precision);
    let mut settings = walker_prove::prove::certify::settings_from(&pf);
    if let Some(o) = order {
        if !(4..=60).contains(&o) {
            eprintln!("error: --order must be in 4..=60");
            return ExitCode::from(BAD_INPUT);
        }
        settings.order = o;
    }
    let pb = progress_bar();
    let mut progress = |stage: &str, f: f64| {
        if let Some(pb) = &pb {
            pb.set_message(stage.to_string());
            pb.set_position((f * 1000.0) as u64);
        }
    };
    let run = walker_prove::prove::certify::certify_with(
        &pf,
        &settings,
        policy,
        mp_settings.as_ref(),
        &mut progress,
    );
    if let Some(pb) = &pb {
        pb.finish_and_clear();
    }
    let run = match run {
        Ok(r) => r,
        Err(e) => {
            if json_out {
                println!(
                    "{}",
                    json!({"certified": false, "admissible": Verdict::Undecided, "reason": e.to_string()})
                );
            }
            eprintln!("certify: NOT certified: {e}");
            return ExitCode::from(NEGATIVE);
        }
    };
    let cond = &run.conditions;
    let certified = run.certified();
    let admissible = certified && cond.admissible();
    // Without a certified root nothing about the gait is proved, so nothing is violated either.
    let admissibility = if certified {
        cond.admissibility()
    } else {
        Verdict::Undecided
    };
    let cert = Certificate::from_run(&pf, &run);
    if let Some(path) = out {
        if let Err(e) = cert.write(path) {
            eprintln!("error: cannot write {path}: {e}");
            return ExitCode::from(BAD_INPUT);
        }
    }
    let elapsed = start.elapsed().as_secs_f64();
    let x = match &run.tight {
        KrawczykOutcome::Unique { x, .. }
        | KrawczykOutcome::NoZero { x, .. }
        | KrawczykOutcome::Inconclusive { x, .. } => *x,
    };
    let k = run.tight.k();
    let unilateral_ok = cond.unilateral == Verdict::Holds;
    let required_ok = require.is_empty() || unilateral_ok;
    if json_out {
        let mut o = json!({
            "certified": certified,
            "admissible": admissibility,
            "box": [ijson(x[0]), ijson(x[1])],
            "krawczyk_image": [ijson(k[0]), ijson(k[1])],
            "box_radius": [x[0].rad(), x[1].rad()],
            "contraction": run.tight_contraction,
            "h_at_m": [ijson(run.h_m[0]), ijson(run.h_m[1])],
            "h_at_m_width": [
                run.h_m_mp.as_ref().map_or(run.h_m[0].wid(), |h| h[0].width_f64()),
                run.h_m_mp.as_ref().map_or(run.h_m[1].wid(), |h| h[1].width_f64()),
            ],
            "m": run.m,
            "half_period": ijson(cond.half_period),
            "period": ijson(cond.half_period + cond.half_period),
            "lift_off_acceleration": ijson(cond.lift_off_acceleration),
            "transversal_rate": ijson(cond.transversal_rate),
            "first_crossing_theta1_min": cond.theta1_min_before,
            "unilateral": cond.unilateral,
            "stance_normal_force_min": cond.stance_normal_force_min,
            "friction_ratio_max": cond.friction_ratio_max,
            "clearance": cond.clearance,
            "scuff": cond.scuff.as_ref().map(|w| json!({"time": ijson(w.time), "height": ijson(w.height)})),
            "swing_foot_height_min": cond.swing_height_min,
            "energy_initial": ijson(cond.energy_initial),
            "energy_at_section": ijson(cond.energy_at_section),
            "digits_proved": run.digits.inside,
            "order": run.settings.order,
            "point_steps": run.point_steps,
            "point_order": run.point_order,
            "box_steps": run.box_steps,
            "precision": precision,
            "seconds": elapsed,
        });
        if let KrawczykOutcome::Inconclusive { reason, .. } = &run.tight {
            o["reason"] = json!(reason);
        }
        if let KrawczykOutcome::NoZero { .. } = &run.tight {
            o["reason"] = json!("K(X) ∩ X = ∅: no zero in the box");
        }
        match &run.isolating {
            Some(KrawczykOutcome::Unique { x, .. }) => {
                o["isolating_box"] = json!([ijson(x[0]), ijson(x[1])]);
                o["isolating_radius"] = json!(x[0].rad().max(x[1].rad()));
                o["isolating_contraction"] = json!(run.isolating_contraction);
            }
            _ => o["isolating_box"] = serde_json::Value::Null,
        }
        if let Some(p) = &cond.pull {
            o["pull"] = json!({"time": ijson(p.time), "force": ijson(p.force)});
        }
        println!("{o}");
    } else {
        print_theorem(&pf, &run, x, k, elapsed, precision);
    }
    if !certified {
        eprintln!("certify: NOT certified");
        return ExitCode::from(NEGATIVE);
    }
    if !admissible {
        match admissibility {
            Verdict::Violated => eprintln!(
                "certify: a root exists, but the gait is NOT admissible (proved: the lift-off \
                 acceleration is not positive)"
            ),
            _ => eprintln!(
                "certify: a root exists, but the gait is NOT admissible as far as proved \
                 (admissibility undecided: {})",
                cond.admissibility_gap()
            ),
        }
        return ExitCode::from(NEGATIVE);
    }
    if !required_ok {
        eprintln!(
            "certify: certified and admissible, but unilateral contact is {:?} (required)",
            cond.unilateral
        );
        return ExitCode::from(NEGATIVE);
    }
    ExitCode::SUCCESS
}

fn print_theorem(
    pf: &walker_prove::models::gomes_ruina::params::ParamFile,
    run: &walker_prove::prove::certify::Certification,
    x: [I; 2],
    k: [I; 2],
    elapsed: f64,
    precision: u32,
) {
    let cond = &run.conditions;
    println!("walker-prove certify {}", pf.path);
    println!(
        "  parameters enclosed as written (spring = {}, torso_inertia = {}, ...)",
        pf.model.spring.text(),
        pf.model.torso_inertia.text()
    );
    match &run.tight {
        KrawczykOutcome::Unique { .. } => {
            println!("THEOREM. The shooting map H has exactly one zero in the box");
        }
        KrawczykOutcome::NoZero { .. } => println!("PROVED: H has NO zero in the box"),
        KrawczykOutcome::Inconclusive { reason, .. } => {
            println!("NOT CERTIFIED ({reason}). The box tried was")
        }
    }
    println!("    half_phi   ∈ {}   (radius {:.2e})", x[0], x[0].rad());
    println!("    torso_rate ∈ {}   (radius {:.2e})", x[1], x[1].rad());
    println!("  Krawczyk: K(X) = {} × {}", k[0], k[1]);
    println!(
        "            ‖I − C·DH(X)‖∞ = {:.3e};  H(m) ∈ {} × {}",
        run.tight_contraction, run.h_m[0], run.h_m[1]
    );
    if let Some(h) = &run.h_m_mp {
        println!(
            "            H(m) in {} bits: widths {:.2e}, {:.2e}",
            run.precision,
            h[0].width_f64(),
            h[1].width_f64()
        );
    }
    match &run.isolating {
        Some(KrawczykOutcome::Unique { x, .. }) => println!(
            "  uniqueness also holds in the isolating box of radius {:.2e} (‖I − C·DH‖∞ = {:.3e})",
            x[0].rad().max(x[1].rad()),
            run.isolating_contraction.unwrap_or(f64::NAN)
        ),
        _ => println!("  no larger isolating box was proved"),
    }
    println!("  For every point of the box:");
    println!(
        "    the half period t* ∈ {} (period ∈ {})",
        cond.half_period,
        cond.half_period + cond.half_period
    );
    println!(
        "    lift-off acceleration ∈ {}: {}",
        cond.lift_off_acceleration,
        if cond.lift_off_positive {
            "positive (the new swing foot lifts off)"
        } else {
            "NOT proved positive"
        }
    );
    println!(
        "    the crossing of θ1 = 0 is {} (θ̇1 ∈ {}) and {} (θ1 ≥ {:.4} before it)",
        if cond.transversal {
            "transversal"
        } else {
            "NOT proved transversal"
        },
        cond.transversal_rate,
        if cond.first_crossing {
            "the first"
        } else {
            "NOT proved the first"
        },
        cond.theta1_min_before
    );
    println!(
        "    energy ∈ {} at the start and ∈ {} at the section",
        cond.energy_initial, cond.energy_at_section
    );
    println!(
        "  Paper's conditions: {}",
        if run.certified() && cond.admissible() {
            "ADMISSIBLE"
        } else {
            "NOT admissible"
        }
    );
    let [lo, hi] = cond.stance_normal_force_min;
    match cond.unilateral {
        Verdict::Holds => println!(
            "  Unilateral contact HOLDS: normal force ≥ {lo:.6} > 0; friction needed |F_x/F_y| ≤ {:.6}",
            cond.friction_ratio_max.unwrap_or(f64::NAN)
        ),
        Verdict::Violated => {
            let p = cond.pull.as_ref().expect("violated has a witness");
            println!(
                "  Unilateral contact FAILS (proved): the normal force is in {} < 0 for t ∈ {}; \
the ground must pull on the stance foot (minimum ∈ [{lo:.4}, {hi:.4}], body weight {:.4})",
                p.force,
                p.time,
                model_weight(pf)
            );
        }
        Verdict::Undecided => {
            println!("  Unilateral contact undecided (normal force minimum ∈ [{lo:.4}, {hi:.4}])")
        }
    }
    let [h_lo, h_hi] = cond.swing_height_min;
    match &cond.scuff {
        Some(w) => println!(
            "  Clearance FAILS (proved): the swing foot is below the ground, height in {} < 0, for t ∈ {} (scuffing, which the paper ignores; minimum height ∈ [{h_lo:.4}, {h_hi:.4}])",
            w.height, w.time
        ),
        None => println!(
            "  Clearance undecided (minimum swing-foot height ∈ [{h_lo:.4}, {h_hi:.4}])"
        ),
    }
    for i in 0..2 {
        let (name, x, r) = (
            ["half_phi", "torso_rate"][i],
            run.box_enclosure_x()[i],
            run.digits.intervals[i],
        );
        let verdict = if run.digits.inside[i] {
            "proved (the box lies inside)".to_string()
        } else if x.intersect(r).is_none() {
            "refuted (the box lies outside)".to_string()
        } else if run.precision <= 53 {
            "undecided at 53 bits (the box straddles an end); `--precision 128` decides it"
                .to_string()
        } else {
            format!(
                "undecided at {} bits (the box straddles an end)",
                run.precision
            )
        };
        println!(
            "  published digits {} of {name}, rounding interval {r}: {verdict}",
            run.digits.texts[i]
        );
    }
    if run.precision > 53 {
        println!(
            "  Taylor order {} and {} steps (point, {} bits); order {} and {} steps (box, double); {elapsed:.3} s",
            run.point_order, run.point_steps, run.precision, run.settings.order, run.box_steps
        );
    } else {
        println!(
            "  Taylor order {}, {} steps (point) and {} steps (box), precision {precision} bits, {elapsed:.3} s",
            run.settings.order, run.point_steps, run.box_steps
        );
    }
}

fn model_weight(pf: &walker_prove::models::gomes_ruina::params::ParamFile) -> f64 {
    walker_prove::models::gomes_ruina::body_weight(&pf.params_f64())
}

fn cmd_verify(path: &str, json_out: bool, selection: &Selection) -> ExitCode {
    if let Some(code) = crate::cli::theorem::verify_if_theorem(path, json_out) {
        return code;
    }
    if let Some(code) = crate::cli::continuation::verify_if_continuation(path, json_out, selection)
    {
        return code;
    }
    if let Some(code) = crate::cli::models::verify_if_model(path, json_out) {
        return code;
    }
    if let Some(code) = crate::cli::models::verify_if_model_continuation(path, json_out, selection)
    {
        return code;
    }
    let cert = match Certificate::read(path) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(BAD_INPUT);
        }
    };
    let pb = progress_bar();
    let v = walker_prove::prove::certificate::verify(&cert, |stage, f| {
        if let Some(pb) = &pb {
            pb.set_message(stage.to_string());
            pb.set_position((f * 1000.0) as u64);
        }
    });
    if let Some(pb) = &pb {
        pb.finish_and_clear();
    }
    let v = match v {
        Ok(v) => v,
        Err(e) => {
            eprintln!("error: malformed certificate {path}: {e}");
            return ExitCode::from(BAD_INPUT);
        }
    };
    if json_out {
        println!(
            "{}",
            json!({"holds": v.all_hold(), "checks": v.checks, "tool_version_matches": v.tool_version_matches})
        );
    } else {
        for c in &v.checks {
            println!(
                "  [{}] {} — {}",
                if c.holds { "ok" } else { "FAILS" },
                c.claim,
                c.detail
            );
        }
        if !v.tool_version_matches {
            println!(
                "  note: written by walker-prove {}, re-checked with {}",
                cert.tool_version,
                env!("CARGO_PKG_VERSION")
            );
        }
        println!(
            "{}",
            if v.all_hold() {
                "all claims hold"
            } else {
                "A CLAIM FAILS"
            }
        );
    }
    if v.all_hold() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(NEGATIVE)
    }
}
