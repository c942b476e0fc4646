//! `walker-prove theorem ...` and the `verify` branch for theorem certificates.

use serde_json::{json, Value as Json};
use std::process::ExitCode;
use walker_prove::prove::theorem::*;

const NEGATIVE: u8 = 1;
const BAD_INPUT: u8 = 2;

/// The theorems.
#[derive(clap::Subcommand)]
pub enum TheoremCommand {
    /// Prove, for a whole box of parameters and every torso rate, that wherever the new swing
    /// foot can lift off at the support transfer, the ground must pull on the stance foot.
    PullAtLiftoff {
        /// Region file (TOML, a [region] table of [lo, hi] ranges); default: the built-in
        /// generous region (printed in the report).
        #[arg(long)]
        region: Option<String>,
        /// Print one JSON object on stdout.
        #[arg(long)]
        json: bool,
        /// Write a certificate (JSON) that `verify` re-checks.
        #[arg(short = 'o', long = "out")]
        out: Option<String>,
        /// Largest depth of the bisection.
        #[arg(long, default_value_t = 60)]
        max_depth: usize,
        /// Largest number of boxes examined.
        #[arg(long, default_value_t = 5_000_000)]
        max_boxes: u64,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Where the facts at w = 0 (lift-off < 0, det M > 0) come from: the tight closed
        /// forms (intersected with the model's enclosures), or the model's own interval code
        /// alone (many more boxes).
        #[arg(long, value_enum, default_value = "closed-form")]
        evidence: EvidenceArg,
    },
}

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum EvidenceArg {
    ClosedForm,
    Model,
}

/// Run a theorem subcommand.
pub fn run(c: TheoremCommand) -> ExitCode {
    match c {
        TheoremCommand::PullAtLiftoff {
            region,
            json,
            out,
            max_depth,
            max_boxes,
            threads,
            evidence,
        } => {
            let region = match region {
                Some(path) => match Region::read(&path) {
                    Ok(r) => r,
                    Err(e) => {
                        eprintln!("error: {e}");
                        return ExitCode::from(BAD_INPUT);
                    }
                },
                None => Region::default_region(),
            };
            if threads == Some(0) || max_depth > 200 {
                eprintln!("error: need --threads >= 1 and --max-depth <= 200");
                return ExitCode::from(BAD_INPUT);
            }
            let mut limits = Limits {
                max_depth,
                max_boxes,
                evidence: match evidence {
                    EvidenceArg::ClosedForm => Evidence::ClosedForm,
                    EvidenceArg::Model => Evidence::Model,
                },
                ..Limits::default()
            };
            if let Some(t) = threads {
                limits.threads = t;
            }
            let proof = prove(&region, &limits);
            let cert_path = match out {
                Some(path) => {
                    let text = match serde_json::to_string_pretty(&certificate(&proof)) {
                        Ok(t) => t,
                        Err(e) => {
                            eprintln!("error: cannot serialise the certificate: {e}");
                            return ExitCode::from(BAD_INPUT);
                        }
                    };
                    if let Err(e) = std::fs::write(&path, text + "\n") {
                        eprintln!("error: cannot write {path}: {e}");
                        return ExitCode::from(BAD_INPUT);
                    }
                    Some(path)
                }
                None => None,
            };
            report(&proof, json, cert_path.as_deref());
            if proof.proved() {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(NEGATIVE)
            }
        }
    }
}

fn report(p: &Proof, json_out: bool, cert: Option<&str>) {
    let s = &p.stats;
    if json_out {
        let undecided: Vec<Json> = s
            .undecided
            .iter()
            .map(|u| json!({"box": cube_json(&u.cube), "depth": u.depth, "reason": u.reason}))
            .collect();
        println!(
            "{}",
            json!({
                "theorem": THEOREM,
                "proved": p.proved(),
                "statement": STATEMENT,
                "region": p.region.bounds_json(),
                "region_file": p.region.path,
                "boxes": s.boxes,
                "leaves": s.leaf_count(),
                "leaves_by_kind": kinds_json(&s.leaves),
                "undecided_boxes": s.undecided_count,
                "undecided": undecided,
                "undecided_listed": s.undecided.len(),
                "max_depth": s.max_depth,
                "weakest_pull_bound": finite_or_null(s.weakest_bound),
                "elapsed_seconds": p.elapsed_seconds,
                "threads": p.threads,
                "certificate": cert,
            })
        );
        return;
    }
    println!("theorem pull-at-liftoff (units m_l = l_l = g = 1)");
    println!("region {}:", p.region.path);
    for line in p.region.describe() {
        println!("  {line}");
    }
    println!(
        "statement: for every point of the region and every torso rate w, at the symmetric \
double-support state the lift-off acceleration is negative or F_y(0) < 0 (the ground must pull)."
    );
    println!(
        "{} boxes, {} leaves ({} pull, {} no-lift, {} split, {} undecided), depth {}, {:.3} s on {} thread(s)",
        s.boxes,
        s.leaf_count(),
        s.leaves[0],
        s.leaves[1],
        s.leaves[2],
        s.undecided_count,
        s.max_depth,
        p.elapsed_seconds,
        p.threads
    );
    if s.leaves[0] > 0 {
        println!(
            "on the pull leaves, wherever the foot can lift: F_y <= -P X cos^2 a / (D sin a) <= {:.6e}",
            s.weakest_bound
        );
    }
    const SHOW: usize = 50;
    for u in s.undecided.iter().take(SHOW) {
        let b: Vec<String> = COORDS
            .iter()
            .zip(&u.cube)
            .map(|(n, c)| format!("{n} {c}"))
            .collect();
        println!("  undecided (depth {}): {}", u.depth, b.join(", "));
        println!("    reason: {}", u.reason);
    }
    if s.undecided_count > SHOW as u64 {
        println!(
            "  ... and {} more undecided boxes (--json lists up to {})",
            s.undecided_count - SHOW as u64,
            s.undecided.len()
        );
    }
    if let Some(c) = cert {
        println!("wrote certificate {c}");
    }
    println!(
        "{}",
        if p.proved() {
            "PROVED over the whole region"
        } else {
            "NOT PROVED: some sub-boxes are undecided"
        }
    );
}

/// The `verify` branch: if `path` holds a theorem certificate, re-check it and return the
/// exit code; otherwise `None` (not ours, or unreadable: the caller reports it).
pub fn verify_if_theorem(path: &str, json_out: bool) -> Option<ExitCode> {
    let text = std::fs::read_to_string(path).ok()?;
    let cert: Json = serde_json::from_str(&text).ok()?;
    if cert.get("format").and_then(Json::as_str) != Some(FORMAT) {
        return None;
    }
    let threads = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let v = match verify(&cert, threads) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("error: malformed theorem certificate {path}: {e}");
            return Some(ExitCode::from(BAD_INPUT));
        }
    };
    if json_out {
        println!(
            "{}",
            json!({
                "theorem": THEOREM,
                "holds": v.all_hold(),
                "proved": v.all_hold(),
                "checks": v.checks,
                "boxes": v.boxes,
                "leaves": v.leaves,
                "undecided_boxes": v.undecided,
                "region": v.region.bounds_json(),
                "elapsed_seconds": v.elapsed_seconds,
            })
        );
    } else {
        println!("theorem pull-at-liftoff, region:");
        for line in v.region.describe() {
            println!("  {line}");
        }
        for c in &v.checks {
            println!(
                "  [{}] {} — {}",
                if c.holds { "ok" } else { "FAILS" },
                c.claim,
                c.detail
            );
        }
        println!(
            "{} ({:.3} s)",
            if v.all_hold() {
                "all claims hold: the theorem is proved over the region"
            } else {
                "A CLAIM FAILS"
            },
            v.elapsed_seconds
        );
    }
    Some(if v.all_hold() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(NEGATIVE)
    })
}
