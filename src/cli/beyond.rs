//! Beyond the paper: `perturb` (the hybrid walk with foot collisions, f64) and `stability` (the
//! verdict, with its certified and numerical evidence).

use crate::cli::read_params;
use clap::{Subcommand, ValueEnum};
use serde_json::json;
use std::process::ExitCode;
use walker_prove::flow::taylor::WalkerSeries;
use walker_prove::prove::stability::{self as st, Direction, Run, Study, StudySettings, Verdict};
use walker_prove::studies::hybrid::HybridSettings;

const NEGATIVE: u8 = 1;
const BAD_INPUT: u8 = 2;

/// The perturbed quantity of the initial state.
#[derive(Clone, Copy, ValueEnum)]
pub enum DirectionArg {
    /// The torso rate θ̇3(0) = w + δ.
    #[value(name = "torso_rate", alias = "torso-rate")]
    TorsoRate,
    /// The half angle a + δ (both legs).
    #[value(name = "half_phi", alias = "half-phi")]
    HalfPhi,
    /// Both leg rates θ̇1(0) = θ̇2(0) = δ.
    #[value(name = "leg_rates", alias = "leg-rates")]
    LegRates,
    /// The stance-leg rate θ̇1(0) = δ.
    #[value(name = "stance_rate", alias = "stance-rate")]
    StanceRate,
}

impl From<DirectionArg> for Direction {
    fn from(d: DirectionArg) -> Direction {
        match d {
            DirectionArg::TorsoRate => Direction::TorsoRate,
            DirectionArg::HalfPhi => Direction::HalfPhi,
            DirectionArg::LegRates => Direction::LegRates,
            DirectionArg::StanceRate => Direction::StanceRate,
        }
    }
}

#[derive(Subcommand)]
pub enum BeyondCommand {
    /// Perturb the gait and walk on with foot collisions (f64, approximate): impact speed,
    /// energy lost and deviation per step, and how the walk ends.
    Perturb {
        /// Parameter file (TOML).
        file: String,
        /// Signed size δ of the perturbation (|δ| ≤ 0.1; 0 walks the f64 gait itself).
        #[arg(long, allow_hyphen_values = true, requires = "direction")]
        size: Option<f64>,
        /// The perturbed quantity.
        #[arg(long, value_enum, requires = "size")]
        direction: Option<DirectionArg>,
        /// Every direction, |δ| = 10^-2 … 10^-11, both signs.
        #[arg(long, conflicts_with_all = ["size", "direction"])]
        sweep: bool,
        /// Steps to simulate at most.
        #[arg(long, default_value_t = 10)]
        steps: usize,
        /// Print one JSON object on stdout.
        #[arg(long)]
        json: bool,
        /// Write perturb.svg (deviation and energy against the step number) into DIR.
        #[arg(short = 'o', long = "out", value_name = "DIR")]
        out: Option<String>,
    },
    /// The stability verdict with its evidence: certified statements from the validated
    /// enclosures and numerical ones from a perturbation sweep (each labelled).
    Stability {
        /// Parameter file (TOML).
        file: String,
        /// Print one JSON object on stdout.
        #[arg(long)]
        json: bool,
        /// Steps per perturbed walk.
        #[arg(long, default_value_t = 10)]
        steps: usize,
        /// Only the numerical part (no certification).
        #[arg(long)]
        no_certify: bool,
    },
}

/// Dispatch.
pub fn run(c: BeyondCommand) -> ExitCode {
    match c {
        BeyondCommand::Perturb {
            file,
            size,
            direction,
            sweep,
            steps,
            json,
            out,
        } => cmd_perturb(
            &file,
            size.zip(direction.map(Direction::from)),
            sweep,
            steps,
            json,
            out.as_deref(),
        ),
        BeyondCommand::Stability {
            file,
            json,
            steps,
            no_certify,
        } => cmd_stability(&file, json, steps, !no_certify),
    }
}

fn check_steps(steps: usize) -> Result<(), ExitCode> {
    if (1..=1000).contains(&steps) {
        Ok(())
    } else {
        eprintln!("error: --steps must be in 1..=1000");
        Err(ExitCode::from(BAD_INPUT))
    }
}

fn cmd_perturb(
    file: &str,
    single: Option<(f64, Direction)>,
    sweep: bool,
    steps: usize,
    json: bool,
    out: Option<&str>,
) -> ExitCode {
    if let Err(c) = check_steps(steps) {
        return c;
    }
    if !sweep && single.is_none() {
        eprintln!("error: give --size δ --direction NAME, or --sweep");
        return ExitCode::from(BAD_INPUT);
    }
    if let Some((d, _)) = single {
        if !(d.is_finite() && d.abs() <= 0.1) {
            eprintln!("error: --size must be a number with |δ| ≤ 0.1");
            return ExitCode::from(BAD_INPUT);
        }
    }
    let pf = match read_params(file) {
        Ok(p) => p,
        Err(c) => return c,
    };
    let ws = WalkerSeries::new();
    let gait = match st::Gait::find(&pf, &ws) {
        Ok(g) => g,
        Err(e) => {
            eprintln!("perturb: no gait from the guess: {e}");
            return ExitCode::from(NEGATIVE);
        }
    };
    let hs = HybridSettings::default();
    let runs: Vec<Run> = match single {
        Some((delta, d)) => vec![st::perturb(&ws, &gait, d, delta, steps, &hs)],
        None => st::sweep(
            &ws,
            &gait,
            &Direction::ALL,
            &st::default_sizes(),
            steps,
            &hs,
        ),
    };
    let mut svg = None;
    if let Some(dir) = out {
        if let Err(e) = std::fs::create_dir_all(dir) {
            eprintln!("error: cannot create output directory {dir}: {e}");
            return ExitCode::from(BAD_INPUT);
        }
        let path = std::path::Path::new(dir).join("perturb.svg");
        if let Err(e) = walker_prove::pictures::perturb::perturb_figure(&runs, &gait, &path) {
            eprintln!("error: {e}");
            return ExitCode::from(BAD_INPUT);
        }
        svg = Some(path.display().to_string());
    }
    if json {
        let out = json!({
            "label": "numerical",
            "gait": {"half_phi": gait.aw[0], "torso_rate": gait.aw[1],
                     "half_period": gait.half_period, "period": gait.period(),
                     "energy": gait.energy},
            "runs": runs.iter().map(|r| json!({
                "direction": r.direction.name(),
                "delta": r.delta,
                "initial_deviation": r.walk.initial_deviation,
                "initial_energy": r.walk.initial_energy,
                "steps": r.walk.steps,
                "end": r.walk.end,
                "fell": r.walk.end.is_fall(),
            })).collect::<Vec<_>>(),
            "svg": svg,
        });
        println!("{out}");
        return ExitCode::SUCCESS;
    }
    println!(
        "gait (f64 root): half_phi = {:.15}, torso_rate = {:.14}, period 2t* = {:.12}, energy {:.12}",
        gait.aw[0],
        gait.aw[1],
        gait.period(),
        gait.energy
    );
    println!("numerical (f64 Taylor, plastic foot collisions, stance foot pinned)");
    if single.is_some() {
        for r in &runs {
            print_run(r, &gait);
        }
    } else {
        println!(
            "  direction      δ          collisions  1st: T−2t*    speed       ΔE          deviation   end"
        );
        for r in &runs {
            let f = r.walk.steps.first();
            let fmt = |v: Option<f64>| v.map(|x| format!("{x:+.3e}")).unwrap_or("-".into());
            println!(
                "  {:<12} {:>+7.0e}   {:>3}        {:<11}  {:<10}  {:<10}  {:<10}  {}",
                r.direction.name(),
                r.delta,
                r.walk.steps.len(),
                fmt(f.map(|s| s.duration - gait.period())),
                fmt(f.map(|s| s.impact_speed)),
                fmt(f.map(|s| s.energy_lost)),
                fmt(f.map(|s| s.deviation)),
                r.walk.end.describe()
            );
        }
        let fell = runs.iter().filter(|r| r.walk.end.is_fall()).count();
        println!("{fell} of {} runs fell within {steps} steps", runs.len());
    }
    if let Some(s) = svg {
        println!("wrote {s}");
    }
    ExitCode::SUCCESS
}

fn print_run(r: &Run, gait: &st::Gait) {
    println!(
        "{} δ = {:+e}: initial deviation {:.3e}, energy {:.12}",
        r.direction.name(),
        r.delta,
        r.walk.initial_deviation,
        r.walk.initial_energy
    );
    println!(
        "  step  T − 2t*      foot ahead  impact speed  energy lost   energy after   deviation    min F_y   trailing foot v_y"
    );
    for s in &r.walk.steps {
        println!(
            "  {:>4}  {:+.5e}  {:.6}    {:.5e}   {:.5e}   {:.10}   {:.5e}  {:+8.3}  {:+.3e}",
            s.step,
            s.duration - gait.period(),
            s.foot_ahead,
            s.impact_speed,
            s.energy_lost,
            s.energy_after,
            s.deviation,
            s.normal_force_min,
            s.trailing_foot_vy,
        );
    }
    if r.walk.steps.iter().any(|s| s.stance_unloads) {
        println!("  min F_y < 0: the stance foot would unload (reported only: it is pinned, as in the paper)");
    }
    if r.walk.steps.iter().any(|s| s.trailing_foot_vy < 0.0) {
        println!("  trailing foot v_y < 0 just after a collision: the old stance foot would be driven into the ground (reported only)");
    }
    println!("  end: {}", r.walk.end.describe());
}

fn cmd_stability(file: &str, json: bool, steps: usize, certify: bool) -> ExitCode {
    if let Err(c) = check_steps(steps) {
        return c;
    }
    let pf = match read_params(file) {
        Ok(p) => p,
        Err(c) => return c,
    };
    let settings = StudySettings {
        steps,
        certify,
        ..StudySettings::default()
    };
    let study: Study = match st::study(&pf, &settings) {
        Ok(s) => s,
        Err(e) => {
            if json {
                println!(
                    "{}",
                    json!({"verdict": "undecided", "reason": e.to_string()})
                );
            }
            eprintln!("stability: no gait from the guess: {e}");
            return ExitCode::from(NEGATIVE);
        }
    };
    let (verdict, basis) = study.verdict();
    let code = if verdict == Verdict::Undecided {
        ExitCode::from(NEGATIVE)
    } else {
        ExitCode::SUCCESS
    };
    if json {
        println!("{}", study.to_json());
        return code;
    }
    let statements = study.statements();
    for (label, title) in [
        (
            "certified",
            "CERTIFIED (validated enclosures, outward-rounded interval arithmetic):",
        ),
        (
            "numerical",
            "NUMERICAL (f64 simulation of the hybrid walk; approximate):",
        ),
    ] {
        let list: Vec<_> = statements.iter().filter(|s| s.label == label).collect();
        if list.is_empty() {
            continue;
        }
        println!("{title}");
        for s in list {
            println!("  [{}] {}", s.label, s.claim);
        }
    }
    let m = &study.monodromy;
    println!(
        "  [numerical] monodromy of the smooth single-stance flow over one step, relabelled (NOT Floquet multipliers of the walker: the step-to-step map is not differentiable at the gait): spectral radius {:.4}, eigenvalues {}",
        m.spectral_radius,
        m.eigenvalues
            .iter()
            .map(|e| if e[1].abs() > 1e-12 {
                format!("{:.4}{:+.4}i", e[0], e[1])
            } else {
                format!("{:.4}", e[0])
            })
            .collect::<Vec<_>>()
            .join(", ")
    );
    println!("touchdown tangential: {}", study.touchdown_tangential());
    println!("VERDICT: {} ({basis})", verdict.name().to_uppercase());
    code
}
