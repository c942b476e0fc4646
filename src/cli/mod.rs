//! Subcommands and exit codes.
//!
//! | code | meaning |
//! |---|---|
//! | 0 | the command did what was asked |
//! | 1 | a negative answer (not certified, not admissible, Newton diverged, section not reached, a claim fails) |
//! | 2 | unusable input or internal error |

mod beyond;
mod continuation;
mod models;
mod proof;
mod theorem;

use clap::{Parser, Subcommand, ValueEnum};
use serde_json::json;
use std::process::ExitCode;
use walker_prove::flow::taylor::WalkerSeries;
use walker_prove::models::gomes_ruina as model;
use walker_prove::models::gomes_ruina::params::ParamFile;
use walker_prove::models::model_file::peek_kind;
use walker_prove::pictures::animate;
use walker_prove::pictures::plot;
use walker_prove::studies::convergence::{self, ConvergenceSettings};
use walker_prove::studies::search::{self, Method, TaylorControl};

/// Exit code of a negative answer.
const NEGATIVE: u8 = 1;
/// Exit code of unusable input or an internal error.
const BAD_INPUT: u8 = 2;

#[derive(Parser)]
#[command(
    name = "walker-prove",
    version,
    about = "Certify the Gomes–Ruina collisionless walking gait with interval arithmetic",
    long_about = "Certify, with outward-rounded interval arithmetic and a validated ODE enclosure, \
that a box of initial conditions holds exactly one collisionless periodic gait of the Gomes–Ruina \
three-link walker, and prove or refute its physical conditions. The f64 modes (search, simulate, \
convergence) are approximate and never part of a proof.\n\nExit codes: 0 success, 1 negative \
answer, 2 unusable input or internal error."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum MethodArg {
    Taylor,
    Rk4,
}

#[derive(Clone, Copy, ValueEnum)]
enum Format {
    Csv,
    Json,
}

#[derive(Subcommand)]
enum Command {
    /// The rigorous commands: enclose, certify, verify.
    #[command(flatten)]
    Proof(crate::cli::proof::ProofCommand),
    /// Beyond the paper: perturb, stability.
    #[command(flatten)]
    Beyond(crate::cli::beyond::BeyondCommand),
    /// Certified continuation: continue, continue-merge.
    #[command(flatten)]
    Continue(crate::cli::continuation::ContinueCommand),
    /// Theorems about the whole model family, proved by interval branch-and-bound.
    Theorem {
        #[command(subcommand)]
        which: crate::cli::theorem::TheoremCommand,
    },
    /// Newton on the shooting map H from the guess (f64, approximate).
    Search {
        /// Parameter file (TOML).
        file: String,
        /// Integration method: Taylor series (default) or the paper's RK4 + Hénon.
        #[arg(long, value_enum, default_value = "taylor")]
        method: MethodArg,
        /// RK4 step size (with --method rk4); default 10^-4.5 or [search] rk4_step.
        #[arg(long)]
        step: Option<f64>,
        /// Print one JSON object on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Simulate the full step from the guess (f64) and write the trajectory.
    Simulate {
        file: String,
        /// Override the half angle a = φ/2.
        #[arg(long, allow_hyphen_values = true)]
        half_phi: Option<f64>,
        /// Override the torso rate w.
        #[arg(long, allow_hyphen_values = true)]
        torso_rate: Option<f64>,
        /// Duration (default: one full step, twice the time to the section).
        #[arg(long)]
        duration: Option<f64>,
        /// Number of output samples (the walker; default 200).
        #[arg(long)]
        samples: Option<usize>,
        #[arg(long, value_enum, default_value = "csv")]
        format: Format,
        /// Model files: start from these unknowns instead of the guess (comma-separated).
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        start: Option<Vec<f64>>,
    },
    /// The paper's Fig. 3: RK4 root error against step size (f64); writes convergence.svg and
    /// convergence.csv into DIR.
    Convergence {
        file: String,
        /// Output directory (created if missing).
        #[arg(short = 'o', long = "out", default_value = ".")]
        out: String,
        /// log10 of the largest RK4 step.
        #[arg(long, default_value_t = -1.0, allow_hyphen_values = true)]
        log10_h_max: f64,
        /// log10 of the smallest RK4 step.
        #[arg(long, default_value_t = -5.4, allow_hyphen_values = true)]
        log10_h_min: f64,
    },
    /// Figures of the gait found by search (f64): the paper's Fig. 2 and its time series.
    Plot {
        /// What to draw.
        #[arg(value_enum)]
        what: PlotWhat,
        file: String,
        /// Output directory (created if missing).
        #[arg(short = 'o', long = "out", default_value = ".")]
        out: String,
        /// With `animate`: the number of steps walked.
        #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u32).range(1..=64))]
        steps: u32,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum PlotWhat {
    /// gait.svg (snapshots over one step, Fig. 2) and gait-series.svg (angles, rates, ground
    /// reaction, swing-foot height).
    Gait,
    /// widths.svg: the validated enclosures' widths along the half step (point and C¹ box).
    Widths,
    /// walk.svg: an animated SVG (SMIL) of the walker walking several steps.
    Animate,
    /// branch.svg from a continuation document (FILE is the JSON `continue` wrote).
    Branch,
}

/// Run the command line; never panics on bad input.
pub fn run() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { BAD_INPUT } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match cli.command {
        Command::Proof(c) => crate::cli::proof::run(c),
        Command::Beyond(c) => crate::cli::beyond::run(c),
        Command::Continue(c) => crate::cli::continuation::run(c),
        Command::Theorem { which } => crate::cli::theorem::run(which),
        Command::Search {
            file,
            method,
            step,
            json,
        } => cmd_search(&file, method, step, json),
        Command::Simulate {
            file,
            half_phi,
            torso_rate,
            duration,
            samples,
            format,
            start,
        } => {
            let walker_only = half_phi.is_some()
                || torso_rate.is_some()
                || duration.is_some()
                || samples.is_some();
            if let Some(code) = models::simulate_if_model(
                &file,
                start.as_deref(),
                walker_only,
                matches!(format, Format::Json),
            ) {
                return code;
            }
            if start.is_some() {
                eprintln!("error: --start is for model files; the walker's start is --half-phi and --torso-rate");
                return ExitCode::from(BAD_INPUT);
            }
            cmd_simulate(
                &file,
                half_phi,
                torso_rate,
                duration,
                samples.unwrap_or(200),
                format,
            )
        }
        Command::Convergence {
            file,
            out,
            log10_h_max,
            log10_h_min,
        } => cmd_convergence(&file, &out, log10_h_max, log10_h_min),
        Command::Plot {
            what,
            file,
            out,
            steps,
        } => match what {
            PlotWhat::Gait => cmd_plot_gait(&file, &out, None),
            PlotWhat::Animate => cmd_plot_gait(&file, &out, Some(steps as usize)),
            PlotWhat::Widths => cmd_plot_widths(&file, &out),
            PlotWhat::Branch => cmd_plot_branch(&file, &out),
        },
    }
}

/// A progress bar of `len` steps with `template` on a terminal's stderr; nothing otherwise.
pub(crate) fn progress_bar(len: u64, template: &str) -> Option<indicatif::ProgressBar> {
    use std::io::IsTerminal;
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let pb = indicatif::ProgressBar::new(len);
    pb.set_style(
        indicatif::ProgressStyle::with_template(template)
            .expect("valid template")
            .progress_chars("=> "),
    );
    Some(pb)
}

/// The walker's parameter file: a file without `kind`, or a model file of kind `gomes-ruina`
/// for the engine's commands the generic pipeline does not run ([`ParamFile::parse_model_file`]).
pub(crate) fn read_params(file: &str) -> Result<ParamFile, ExitCode> {
    let walker_model = std::fs::read_to_string(file)
        .ok()
        .filter(|text| peek_kind(text).as_deref() == Some(model::model::KIND));
    match walker_model {
        Some(text) => ParamFile::parse_model_file(file, &text),
        None => ParamFile::read(file),
    }
    .map_err(|e| {
        eprintln!("error: {e}");
        ExitCode::from(BAD_INPUT)
    })
}

fn cmd_search(file: &str, method: MethodArg, step: Option<f64>, json: bool) -> ExitCode {
    if let Some(code) = models::search_if_model(file, json) {
        return code;
    }
    let pf = match read_params(file) {
        Ok(p) => p,
        Err(c) => return c,
    };
    let p = pf.params_f64();
    let ws = WalkerSeries::new();
    let ctl = TaylorControl::default();
    let method = match method {
        MethodArg::Taylor => Method::Taylor,
        MethodArg::Rk4 => Method::Rk4,
    };
    let h = step.unwrap_or(pf.search.rk4_step);
    if !(h.is_finite() && h > 0.0) {
        eprintln!("error: --step must be a positive number");
        return ExitCode::from(BAD_INPUT);
    }
    let (tol, map): (f64, Box<dyn Fn([f64; 2]) -> _>) = match method {
        Method::Taylor => (
            pf.search.tolerance,
            Box::new(|aw| search::shooting_map_taylor(&ws, &p, aw, &ctl)),
        ),
        // RK4's accuracy is limited by its step: accept what it can reach.
        Method::Rk4 => (
            pf.search.tolerance.max(1e-10),
            Box::new(|aw| search::shooting_map_rk4(&p, aw, h, ctl.t_max)),
        ),
    };
    let root = match search::newton(pf.guess_f64(), pf.search.max_iterations, tol, &*map) {
        Ok(r) => r,
        Err(e) => {
            if json {
                println!("{}", json!({"converged": false, "reason": e.to_string()}));
            }
            eprintln!("search: no root: {e}");
            return ExitCode::from(NEGATIVE);
        }
    };
    let report = match search::gait_report(&ws, &p, root.aw, root.map.half_period, &root.map.state)
    {
        Ok(r) => r,
        Err(e) => {
            eprintln!("search: root found but the full step could not be integrated: {e}");
            return ExitCode::from(NEGATIVE);
        }
    };
    let admissible = report.lift_off_acceleration > 0.0;
    if json {
        let out = json!({
            "converged": true,
            "method": match method { Method::Taylor => "taylor", Method::Rk4 => "rk4" },
            "root": root.aw,
            "residual": root.map.h,
            "iterations": root.history,
            "jacobian": root.map.dh,
            "steps": root.map.steps,
            "half_period": report.half_period,
            "period": report.period,
            "midstance": report.midstance,
            "lift_off_acceleration": report.lift_off_acceleration,
            "admissible": admissible,
            "energy": report.energy,
            "energy_drift": report.energy_drift,
            "normal_force_min": report.normal_force_min,
            "normal_force_min_time": report.normal_force_min_time,
            "body_weight": report.body_weight,
            "ground_must_pull": !report.pull_intervals.is_empty(),
            "pull_intervals": report.pull_intervals,
            "friction_ratio_max": report.friction_ratio_max,
        });
        println!("{out}");
        return ExitCode::SUCCESS;
    }
    println!(
        "Newton on H from the guess ({}):",
        match method {
            Method::Taylor => format!(
                "Taylor order {}, tolerance {:.0e}",
                ctl.order(),
                ctl.tolerance
            ),
            Method::Rk4 => format!("RK4 + Hénon, h = {h:.3e}"),
        }
    );
    for (i, it) in root.history.iter().enumerate() {
        println!(
            "  {i:2}  half_phi = {:.15}  torso_rate = {:.14}  |H| = {:.3e}",
            it.half_phi, it.torso_rate, it.residual
        );
    }
    println!("root        half_phi = {:.15}", root.aw[0]);
    println!("            torso_rate = {:.14}", root.aw[1]);
    println!(
        "residual    H = ({:.3e}, {:.3e})",
        root.map.h[0], root.map.h[1]
    );
    println!(
        "half period t* = {:.15}   period = {:.12}   ({} steps)",
        report.half_period, report.period, root.map.steps
    );
    let m = report.midstance;
    println!(
        "midstance   θ = ({:.3e}, {:.12}, {:.12})  rates = ({:.12}, {:.12}, {:.12})",
        m[0], m[1], m[2], m[3], m[4], m[5]
    );
    println!(
        "lift-off acceleration ÿ_swing(0) = {:.15} ({})",
        report.lift_off_acceleration,
        if admissible {
            "positive: the new swing foot lifts off"
        } else {
            "NOT positive: the swing foot would go through the floor; gait not admissible"
        }
    );
    println!(
        "energy E = {:.15}, drift over the step {:.2e}",
        report.energy, report.energy_drift
    );
    println!(
        "stance normal force: minimum {:.6} at t = {:.6} (body weight {:.4})",
        report.normal_force_min, report.normal_force_min_time, report.body_weight
    );
    match report.friction_ratio_max {
        Some(r) => println!("friction needed: max |F_x/F_y| = {r:.6}"),
        None => {
            let spans: Vec<String> = report
                .pull_intervals
                .iter()
                .map(|[a, b]| {
                    format!(
                        "t ∈ [{a:.4}, {b:.4}] (t/T ∈ [{:.3}, {:.3}])",
                        a / report.period,
                        b / report.period
                    )
                })
                .collect();
            println!(
                "the ground must PULL on the stance foot (normal force < 0) during {}: the gait needs a pinned (bilateral) stance foot",
                spans.join(", ")
            );
        }
    }
    ExitCode::SUCCESS
}

/// The default (Taylor) root from the file's guess, or the exit code of the failure.
fn taylor_root(pf: &ParamFile, ws: &WalkerSeries, what: &str) -> Result<search::Root, ExitCode> {
    let p = pf.params_f64();
    let ctl = TaylorControl::default();
    let map = |aw| search::shooting_map_taylor(ws, &p, aw, &ctl);
    search::newton(
        pf.guess_f64(),
        pf.search.max_iterations,
        pf.search.tolerance,
        &map,
    )
    .map_err(|e| {
        eprintln!("{what}: no root from the guess: {e}");
        ExitCode::from(NEGATIVE)
    })
}

fn create_dir(dir: &str) -> Result<(), ExitCode> {
    std::fs::create_dir_all(dir).map_err(|e| {
        eprintln!("error: cannot create output directory {dir}: {e}");
        ExitCode::from(BAD_INPUT)
    })
}

fn cmd_convergence(file: &str, out: &str, log10_h_max: f64, log10_h_min: f64) -> ExitCode {
    if !(log10_h_max.is_finite()
        && log10_h_min.is_finite()
        && log10_h_min < log10_h_max
        && log10_h_max <= 0.0
        && log10_h_min >= -7.0)
    {
        eprintln!("error: need -7 <= --log10-h-min < --log10-h-max <= 0");
        return ExitCode::from(BAD_INPUT);
    }
    let pf = match read_params(file) {
        Ok(p) => p,
        Err(c) => return c,
    };
    let ws = WalkerSeries::new();
    let reference = match taylor_root(&pf, &ws, "convergence") {
        Ok(r) => r.aw,
        Err(c) => return c,
    };
    if let Err(c) = create_dir(out) {
        return c;
    }
    let settings = ConvergenceSettings {
        log10_h_max,
        log10_h_min,
        max_iterations: pf.search.max_iterations,
        ..ConvergenceSettings::default()
    };
    let study = convergence::study(&pf.params_f64(), pf.guess_f64(), reference, &settings);
    let csv = std::path::Path::new(out).join("convergence.csv");
    let svg = std::path::Path::new(out).join("convergence.svg");
    if let Err(e) = std::fs::write(&csv, study.to_csv()) {
        eprintln!("error: cannot write {}: {e}", csv.display());
        return ExitCode::from(BAD_INPUT);
    }
    if let Err(e) = plot::convergence_figure(&study, &svg) {
        eprintln!("error: {e}");
        return ExitCode::from(BAD_INPUT);
    }
    println!(
        "reference (Taylor search): half_phi = {:.16}, torso_rate = {:.15}",
        reference[0], reference[1]
    );
    println!("  log10 h   rel. error half_phi   rel. error torso_rate   |H| at the RK4 root");
    for q in &study.points {
        match &q.root {
            Ok(_) => println!(
                "  {:7.2}   {:19.3e}   {:21.3e}   {:.1e}",
                q.log10_h, q.rel_err[0], q.rel_err[1], q.residual
            ),
            Err(e) => println!("  {:7.2}   no root: {e}", q.log10_h),
        }
    }
    for (c, name) in ["half_phi", "torso_rate"].iter().enumerate() {
        match study.fit[c] {
            Some(f) => println!(
                "{name}: slope {:.3} over log10 h in [{:.1}, {:.1}] ({} runs); round-off floor {:.1e}",
                f.slope, f.log10_h_range[0], f.log10_h_range[1], f.points, study.floor[c]
            ),
            None => println!(
                "{name}: no straight-line region of at least three runs; floor {:.1e}",
                study.floor[c]
            ),
        }
    }
    println!("wrote {} and {}", svg.display(), csv.display());
    ExitCode::SUCCESS
}

/// `plot branch`: the figure of a continuation document.
fn cmd_plot_branch(file: &str, out: &str) -> ExitCode {
    if let Some(code) = crate::cli::models::plot_model_branch(file, out) {
        return code;
    }
    let doc = match crate::cli::continuation::read_doc(file) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(BAD_INPUT);
        }
    };
    if let Err(c) = create_dir(out) {
        return c;
    }
    let path = std::path::Path::new(out).join("branch.svg");
    match plot::branch_figure(&doc, &path) {
        Ok(()) => {
            println!("wrote {}", path.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(BAD_INPUT)
        }
    }
}

/// `plot gait` (the two still figures) or, with `walk_steps`, `plot animate` (walk.svg).
fn cmd_plot_gait(file: &str, out: &str, walk_steps: Option<usize>) -> ExitCode {
    if let Some(code) = models::plot_if_model(file, out, walk_steps) {
        return code;
    }
    let pf = match read_params(file) {
        Ok(p) => p,
        Err(c) => return c,
    };
    let ws = WalkerSeries::new();
    let root = match taylor_root(&pf, &ws, "plot") {
        Ok(r) => r,
        Err(c) => return c,
    };
    if let Err(c) = create_dir(out) {
        return c;
    }
    let g = match plot::GaitSamples::compute(
        &ws,
        &pf.params_f64(),
        root.aw,
        root.map.half_period,
        2001,
    ) {
        Ok(g) => g,
        Err(e) => {
            eprintln!("plot: root found but the full step could not be integrated: {e}");
            return ExitCode::from(NEGATIVE);
        }
    };
    let written = match walk_steps {
        Some(steps) => {
            let path = std::path::Path::new(out).join("walk.svg");
            let settings = animate::WalkSettings {
                steps,
                ..Default::default()
            };
            animate::write_walking_svg(&g, &settings, &path)
                .map(|()| vec![path.display().to_string()])
        }
        None => plot::write_gait_figures(&g, std::path::Path::new(out)),
    };
    match written {
        Ok(files) => {
            println!(
                "gait: half_phi = {:.15}, torso_rate = {:.14}, period {:.12}",
                root.aw[0],
                root.aw[1],
                g.period()
            );
            if !g.pull_intervals.is_empty() {
                let share: f64 =
                    g.pull_intervals.iter().map(|[a, b]| b - a).sum::<f64>() / g.period();
                println!(
                    "normal force negative (shaded) over {:.1}% of the step, in {} stretches",
                    100.0 * share,
                    g.pull_intervals.len()
                );
            }
            for f in files {
                println!("wrote {f}");
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(BAD_INPUT)
        }
    }
}

fn cmd_simulate(
    file: &str,
    half_phi: Option<f64>,
    torso_rate: Option<f64>,
    duration: Option<f64>,
    samples: usize,
    format: Format,
) -> ExitCode {
    let pf = match read_params(file) {
        Ok(p) => p,
        Err(c) => return c,
    };
    let p = pf.params_f64();
    let [ga, gw] = pf.guess_f64();
    let aw = [half_phi.unwrap_or(ga), torso_rate.unwrap_or(gw)];
    if !aw.iter().all(|v| v.is_finite()) || samples < 2 {
        eprintln!("error: --half-phi/--torso-rate must be finite and --samples at least 2");
        return ExitCode::from(BAD_INPUT);
    }
    let ws = WalkerSeries::new();
    let ctl = TaylorControl::default();
    let x0 = model::symmetric_initial_state(aw[0], aw[1]);
    let duration = match duration {
        Some(d) if d.is_finite() && d > 0.0 => d,
        Some(_) => {
            eprintln!("error: --duration must be positive");
            return ExitCode::from(BAD_INPUT);
        }
        None => match search::taylor_to_section(&ws, &p, &x0, &ctl) {
            Ok(c) => 2.0 * c.time,
            Err(e) => {
                eprintln!("simulate: {e}; give --duration");
                return ExitCode::from(NEGATIVE);
            }
        },
    };
    let traj = match search::integrate_for(&ws, &p, &x0, duration, &ctl) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("simulate: {e}");
            return ExitCode::from(NEGATIVE);
        }
    };
    let rows: Vec<[f64; 11]> = (0..samples)
        .map(|i| {
            let t = duration * i as f64 / (samples - 1) as f64;
            let x = traj.state_at(t);
            let e = model::energy(&p, &x);
            let h = model::swing_foot_height(&p, &x);
            let [fx, fy] = model::ground_reaction(&p, &x);
            [
                t,
                x[0],
                x[1],
                x[2] + std::f64::consts::PI,
                x[3],
                x[4],
                x[5],
                e,
                h,
                fx,
                fy,
            ]
        })
        .collect();
    let names = [
        "t",
        "theta1",
        "theta2",
        "theta3",
        "theta1_rate",
        "theta2_rate",
        "theta3_rate",
        "energy",
        "swing_foot_height",
        "ground_fx",
        "ground_fy",
    ];
    match format {
        Format::Csv => {
            println!("{}", names.join(","));
            for r in &rows {
                let s: Vec<String> = r.iter().map(|v| format!("{v:.17e}")).collect();
                println!("{}", s.join(","));
            }
        }
        Format::Json => {
            let cols: serde_json::Map<String, serde_json::Value> = names
                .iter()
                .enumerate()
                .map(|(j, n)| {
                    (
                        n.to_string(),
                        json!(rows.iter().map(|r| r[j]).collect::<Vec<_>>()),
                    )
                })
                .collect();
            println!(
                "{}",
                json!({"half_phi": aw[0], "torso_rate": aw[1], "duration": duration, "samples": cols})
            );
        }
    }
    ExitCode::SUCCESS
}

fn cmd_plot_widths(file: &str, out: &str) -> ExitCode {
    use walker_prove::arith::interval::Interval as I;
    use walker_prove::flow::enclose::{EncloseSettings, FlowEncloser};
    use walker_prove::pictures::plot::{widths_figure, WidthSeries};
    let pf = match read_params(file) {
        Ok(p) => p,
        Err(c) => return c,
    };
    let p = pf.params_f64();
    let ws = WalkerSeries::new();
    let root = match search::newton(
        pf.guess_f64(),
        pf.search.max_iterations,
        pf.search.tolerance,
        &|aw| search::shooting_map_taylor(&ws, &p, aw, &TaylorControl::default()),
    ) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("plot widths: no root: {e}");
            return ExitCode::from(NEGATIVE);
        }
    };
    let params = pf.params_interval();
    let settings = EncloseSettings {
        order: pf.certify.order,
        ..EncloseSettings::default()
    };
    let enc = FlowEncloser::new(&params, settings);
    let m = root.aw;
    let r = I::new(-1e-8, 1e-8).expect("radius");
    let runs = [
        (
            "point enclosure of H(m)",
            I::point(m[0]),
            I::point(m[1]),
            false,
        ),
        (
            "C¹ enclosure over the box of radius 1e-8",
            I::point(m[0]) + r,
            I::point(m[1]) + r,
            true,
        ),
    ];
    let mut series = Vec::new();
    for (label, a, w, c1) in runs {
        match enc.enclose_map(a, w, c1, |_| {}) {
            Ok(e) => series.push(WidthSeries {
                label: label.to_string(),
                t: e.steps.iter().map(|s| s.t.mid()).collect(),
                widths: e.steps.iter().map(|s| s.width).collect(),
            }),
            Err(e) => {
                eprintln!("plot widths: {label}: {e}");
                return ExitCode::from(NEGATIVE);
            }
        }
    }
    let dir = std::path::Path::new(out);
    if let Err(e) = std::fs::create_dir_all(dir) {
        eprintln!("error: cannot create {out}: {e}");
        return ExitCode::from(BAD_INPUT);
    }
    let path = dir.join("widths.svg");
    if let Err(e) = widths_figure(&series, &path) {
        eprintln!("error: {e}");
        return ExitCode::from(BAD_INPUT);
    }
    println!("wrote {}", path.display());
    ExitCode::SUCCESS
}
