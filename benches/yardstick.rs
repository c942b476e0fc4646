//! Whole `walker-prove` processes of this build against a frozen yardstick build of the tool,
//! alternating in one run on the same machine, reported as ratios (yardstick over this build).
//!
//! ```text
//! git worktree add --detach ../yardstick e7dad97
//! (cd ../yardstick && CARGO_TARGET_DIR=../yardstick-target cargo build --release --bin walker-prove)
//! YARDSTICK=../yardstick-target/release/walker-prove cargo bench --bench yardstick [-- CASE…]
//! ```
//!
//! Cases: `certify` and `certify-128` (the paper's file, in double and at 128 bits; the default),
//! and `continue-1.300`, `continue-2.000`, `continue-3.000` (a cold `continue` on one thread over
//! a stretch of length 0.005 with no segment budget; minutes each). `RUNS` (default 7) sets the number of runs of each
//! binary per case. Without `YARDSTICK` it says how to build one and measures nothing.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Instant;

/// CPU seconds (user + system) of all waited-for children so far.
fn children_cpu_seconds() -> f64 {
    // SAFETY: `getrusage` writes one `rusage` struct, which is zero-initialised here.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let status = unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, &mut usage) };
    if status != 0 {
        return f64::NAN;
    }
    let seconds = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    seconds(usage.ru_utime) + seconds(usage.ru_stime)
}

/// One whole process: (wall seconds, CPU seconds), or why it could not be run. A negative
/// answer (exit 1: a stretch not certified) is a measured run too; only exit 2 or a signal fail.
fn run_once(binary: &Path, args: &[String]) -> Result<(f64, f64), String> {
    let cpu = children_cpu_seconds();
    let start = Instant::now();
    let status = Command::new(binary)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .map_err(|e| format!("{}: {e}", binary.display()))?;
    let wall = start.elapsed().as_secs_f64();
    if !matches!(status.code(), Some(0 | 1)) {
        return Err(format!("{} {}: {status}", binary.display(), args.join(" ")));
    }
    Ok((wall, children_cpu_seconds() - cpu))
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// The arguments of a case, with `out` a scratch path for documents.
fn case_args(case: &str, file: &str, out: &str) -> Option<Vec<String>> {
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    match case {
        "certify" => Some(s(&["certify", file, "--json"])),
        "certify-128" => Some(s(&["certify", file, "--precision", "128", "--json"])),
        _ => {
            let from: f64 = case.strip_prefix("continue-")?.parse().ok()?;
            let to = format!("{:.3}", from + 0.005);
            let from = format!("{from:.3}");
            Some(s(&[
                "continue",
                file,
                "--param",
                "spring",
                "--from",
                &from,
                "--to",
                &to,
                "--threads",
                "1",
                "-o",
                out,
            ]))
        }
    }
}

fn main() {
    let Some(yardstick) = std::env::var_os("YARDSTICK") else {
        println!(
            "yardstick: set YARDSTICK to a walker-prove binary built from the frozen commit \
             (see benches/yardstick.rs); nothing measured"
        );
        return;
    };
    let yardstick = Path::new(&yardstick).to_path_buf();
    let this = Path::new(env!("CARGO_BIN_EXE_walker-prove")).to_path_buf();
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/proofs/gomes-ruina-2005/params.toml"
    );
    let runs: usize = std::env::var("RUNS")
        .ok()
        .and_then(|r| r.parse().ok())
        .filter(|&r| r > 0)
        .unwrap_or(7);
    let mut cases: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    if cases.is_empty() {
        cases = vec!["certify".into(), "certify-128".into()];
    }
    let out = std::env::temp_dir().join(format!(
        "walker-prove-yardstick-{}.json",
        std::process::id()
    ));
    let out = out.to_string_lossy().into_owned();
    println!(
        "this build: {}\nyardstick:  {}\nruns: {runs} of each, alternating\n",
        this.display(),
        yardstick.display()
    );
    println!("| case | yardstick wall / CPU (s) | this build wall / CPU (s) | ratio wall / CPU |");
    println!("|---|---|---|---|");
    for case in &cases {
        let Some(args) = case_args(case, file, &out) else {
            println!("| {case} | unknown case | | |");
            continue;
        };
        let (mut old, mut new) = (Vec::new(), Vec::new());
        let mut failure = None;
        for _ in 0..runs {
            for (binary, times) in [(&yardstick, &mut old), (&this, &mut new)] {
                match run_once(binary, &args) {
                    Ok(t) => times.push(t),
                    Err(e) => failure = Some(e),
                }
            }
            if failure.is_some() {
                break;
            }
        }
        if let Some(e) = failure {
            println!("| {case} | failed: {e} | | |");
            continue;
        }
        let wall = |v: &[(f64, f64)]| median(v.iter().map(|t| t.0).collect());
        let cpu = |v: &[(f64, f64)]| median(v.iter().map(|t| t.1).collect());
        println!(
            "| {case} | {:.3} / {:.3} | {:.3} / {:.3} | {:.2} / {:.2} |",
            wall(&old),
            cpu(&old),
            wall(&new),
            cpu(&new),
            wall(&old) / wall(&new),
            cpu(&old) / cpu(&new),
        );
    }
    let _ = std::fs::remove_file(&out);
}
