//! `continue` (certified continuation in one parameter) and `continue-merge` (join shards).

use crate::cli::read_params;
use clap::Subcommand;
use rayon::prelude::*;
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;
use walker_prove::arith::interval::Interval as I;
use walker_prove::flow::taylor::WalkerSeries;
use walker_prove::models::gomes_ruina::params::ParamFile;
use walker_prove::models::gomes_ruina::PARAM_NAMES;
use walker_prove::pictures::plot;
use walker_prove::prove::certify::Verdict;
use walker_prove::prove::continuation::{
    self as cont, BranchPoint, ContinuationDoc, ContinuationSettings, SegmentOutcome,
    SettingsRecord,
};

const NEGATIVE: u8 = 1;
const BAD_INPUT: u8 = 2;
/// `--max-segments` when not given (the engine's continuation only).
const DEFAULT_MAX_SEGMENTS: usize = 50;

#[derive(Subcommand)]
pub enum ContinueCommand {
    /// Certify the gait's branch over a parameter range, in segments with parameter-dependent
    /// boxes (each a certificate `verify` re-proves). Exit 0 only if the whole range is
    /// certified and admissible.
    Continue {
        file: String,
        /// The model parameter to continue in (a key of [model]).
        #[arg(long)]
        param: String,
        /// The range, as decimals.
        #[arg(long, allow_hyphen_values = true)]
        from: String,
        #[arg(long, allow_hyphen_values = true)]
        to: String,
        /// First segment width (and a survey's spot width). Steering: the widths then follow
        /// the measured contraction.
        #[arg(long, default_value_t = 1e-4)]
        width: f64,
        /// Smallest segment width tried before a stretch is reported as not certified.
        #[arg(long, default_value_t = 1e-9)]
        min_width: f64,
        /// Largest segment width.
        #[arg(long, default_value_t = 1e-3)]
        max_width: f64,
        /// Segments tried per piece before the rest of the piece is reported as not attempted.
        #[arg(long, default_value_t = DEFAULT_MAX_SEGMENTS)]
        max_segments: usize,
        /// Bisect a certified segment whose paper's conditions or unilateral contact (a model
        /// file: its conditions) is undecided until its parts are decided or narrower than this
        /// (0: never; for a model, also once halving no longer narrows the undecided bounds); a
        /// verdict boundary is then located to a few times this width.
        #[arg(long, default_value_t = 5e-8)]
        refine_width: f64,
        /// Pieces certified in parallel (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Run only part `i` of `n` of the range (0 ≤ i < n), e.g. from a job array; join the
        /// outputs with `continue-merge`.
        #[arg(long)]
        shard: Option<String>,
        /// Instead of covering the range, certify N spot segments of `--width` at evenly spaced
        /// parameter values (a certified survey of where the gait exists and is admissible).
        #[arg(long, default_value_t = 0)]
        survey: usize,
        #[command(flatten)]
        outputs: Outputs,
    },
    /// Join the documents of shards 0..n of one `continue` run into one; for model files, pieces
    /// whose ranges meet at an exact double (the junction at each join is proved).
    ContinueMerge {
        /// The shards' documents.
        #[arg(required = true)]
        inputs: Vec<String>,
        #[command(flatten)]
        outputs: Outputs,
    },
}

/// Where a continuation document goes.
#[derive(clap::Args)]
pub struct Outputs {
    /// Write the continuation document (JSON) here.
    #[arg(short = 'o', long = "out")]
    pub out: Option<String>,
    /// Write the segment table as CSV here.
    #[arg(long)]
    csv: Option<String>,
    /// Draw the branch (SVG) here.
    #[arg(long)]
    plot: Option<String>,
    /// Print the document as one JSON object on stdout.
    #[arg(long)]
    json: bool,
}

impl Outputs {
    /// The same outputs for a model continuation.
    fn for_models(&self) -> crate::cli::models::ModelOutputs<'_> {
        crate::cli::models::ModelOutputs {
            out: self.out.as_deref(),
            csv: self.csv.as_deref(),
            plot: self.plot.as_deref(),
            json: self.json,
        }
    }
}

pub fn run(c: ContinueCommand) -> ExitCode {
    match c {
        ContinueCommand::Continue {
            file,
            param,
            from,
            to,
            width,
            min_width,
            max_width,
            max_segments,
            refine_width,
            threads,
            shard,
            survey,
            outputs,
        } => {
            // Options of the walker engine's continuation that a model's does not take.
            let walker_only: Vec<&str> = [
                (survey > 0, "--survey"),
                (shard.is_some(), "--shard"),
                (threads.is_some(), "--threads"),
                (max_segments != DEFAULT_MAX_SEGMENTS, "--max-segments"),
            ]
            .into_iter()
            .filter_map(|(given, name)| given.then_some(name))
            .collect();
            if let Some(code) = crate::cli::models::continue_if_model(
                &file,
                &param,
                &from,
                &to,
                (width, min_width, max_width),
                refine_width,
                &walker_only,
                &outputs.for_models(),
            ) {
                return code;
            }
            let request = Request {
                survey,
                file,
                param,
                from,
                to,
                width,
                min_width,
                max_width,
                max_segments,
                refine_width,
                threads,
                shard,
            };
            match cmd_continue(&request) {
                Ok(doc) => finish(&doc, outputs),
                Err(code) => code,
            }
        }
        ContinueCommand::ContinueMerge { inputs, outputs } => {
            if let Some(code) = crate::cli::models::merge_if_model(&inputs, &outputs.for_models()) {
                return code;
            }
            let mut docs = Vec::new();
            for path in &inputs {
                match read_doc(path) {
                    Ok(d) => docs.push(d),
                    Err(e) => {
                        eprintln!("error: {e}");
                        return ExitCode::from(BAD_INPUT);
                    }
                }
            }
            match cont::merge(&docs) {
                Ok(doc) => finish(&doc, outputs),
                Err(e) => {
                    eprintln!("error: cannot merge: {e}");
                    ExitCode::from(BAD_INPUT)
                }
            }
        }
    }
}

struct Request {
    file: String,
    param: String,
    from: String,
    to: String,
    width: f64,
    min_width: f64,
    max_width: f64,
    max_segments: usize,
    refine_width: f64,
    threads: Option<usize>,
    shard: Option<String>,
    survey: usize,
}

fn bad(msg: String) -> ExitCode {
    eprintln!("error: {msg}");
    ExitCode::from(BAD_INPUT)
}

/// `i/n` with `0 ≤ i < n`.
pub(crate) fn parse_shard(s: &str) -> Option<[usize; 2]> {
    let (i, n) = s.split_once('/')?;
    let (i, n): (usize, usize) = (i.trim().parse().ok()?, n.trim().parse().ok()?);
    (n > 0 && i < n).then_some([i, n])
}

/// The parameter file with `name = [from, to]`: the whole range goes through the file's own
/// validation (physical ranges, exact decimals).
fn with_range(pf: &ParamFile, index: usize, from: &str, to: &str) -> Result<ParamFile, String> {
    let line = pf.model.to_array()[index].lo.line;
    let name = PARAM_NAMES[index];
    let mut lines: Vec<String> = pf.source.lines().map(str::to_string).collect();
    let slot = line
        .checked_sub(1)
        .and_then(|l| lines.get_mut(l))
        .ok_or_else(|| format!("cannot find the line of {name}"))?;
    if !slot.trim_start().starts_with(name) {
        return Err(format!(
            "{name} must be written as `{name} = value` on its own line to be continued"
        ));
    }
    *slot = format!("{name} = [{from}, {to}]");
    ParamFile::parse(&pf.path, &lines.join("\n")).map_err(|e| format!("the range: {e}"))
}

fn cmd_continue(r: &Request) -> Result<ContinuationDoc, ExitCode> {
    let pf = read_params(&r.file)?;
    let index = cont::parameter_index(&r.param).ok_or_else(|| {
        bad(format!(
            "--param {}: not a model parameter (one of {})",
            r.param,
            PARAM_NAMES.join(", ")
        ))
    })?;
    if !pf.model.to_array()[index].is_point() {
        return Err(bad(format!(
            "{} is a range in {}: the continued parameter must be one value (the branch's start)",
            r.param, r.file
        )));
    }
    let (Ok(lo), Ok(hi)) = (I::from_decimal(&r.from), I::from_decimal(&r.to)) else {
        return Err(bad("--from and --to must be decimal numbers".into()));
    };
    if lo.inf() >= hi.sup() {
        return Err(bad(format!(
            "--from {} must be less than --to {}",
            r.from, r.to
        )));
    }
    let positive = |x: f64| x.is_finite() && x > 0.0;
    if !(positive(r.width) && positive(r.min_width) && positive(r.max_width))
        || r.min_width > r.width
        || r.width > r.max_width
        || r.max_segments == 0
        || !(r.refine_width.is_finite() && r.refine_width >= 0.0)
    {
        return Err(bad(
            "the widths must be positive with --min-width ≤ --width ≤ --max-width, --refine-width ≥ 0, and --max-segments ≥ 1"
                .into(),
        ));
    }
    with_range(&pf, index, &r.from, &r.to).map_err(bad)?;
    let shard = match &r.shard {
        Some(s) => Some(
            parse_shard(s)
                .ok_or_else(|| bad(format!("--shard {s}: expected i/n with 0 ≤ i < n")))?,
        ),
        None => None,
    };
    let threads = r
        .threads
        .unwrap_or_else(|| {
            std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1)
        })
        .max(1);
    // The doubles enclosing the decimal range: the segments cover every real value in it.
    let full = [lo.inf(), hi.sup()];
    let range = match shard {
        Some([i, n]) => cont::shard_range(full[0], full[1], i, n),
        None => full,
    };
    let settings = ContinuationSettings {
        index,
        from: range[0],
        to: range[1],
        initial_width: r.width,
        min_width: r.min_width,
        max_width: r.max_width,
        max_segments: r.max_segments,
        threads,
        enclose: cont::segment_settings(),
        tolerance: pf.search.tolerance,
        refine_width: r.refine_width,
    };
    let started = Instant::now();
    let ws = WalkerSeries::new();
    let p64 = pf.params_f64();
    let file_value = p64.to_array()[index];
    let start = cont::branch_point(
        &ws,
        &p64,
        index,
        file_value,
        pf.guess_f64(),
        settings.tolerance,
    )
    .map_err(|e| {
        eprintln!(
            "continue: no f64 gait at the file's {} = {file_value}: {e}",
            r.param
        );
        ExitCode::from(NEGATIVE)
    })?;
    let params = pf.params_interval();
    if r.survey > 0 {
        let spots = cont::survey_spots(range[0], range[1], r.survey, r.width);
        eprintln!(
            "continue: survey of {} ∈ [{}, {}] at {} spots of width {:e} on {threads} threads",
            r.param, range[0], range[1], r.survey, r.width
        );
        let pb = progress_bar(spots.len());
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| bad(format!("cannot start {threads} threads: {e}")))?;
        let found: Vec<cont::Segment> = pool.install(|| {
            spots
                .par_iter()
                .map(|&(a, b, c)| {
                    let ws = WalkerSeries::new();
                    let seg = match cont::track_branch(&ws, &p64, index, &start, c, settings.tolerance) {
                        Ok(bp) => cont::certify_segment(&params, index, a, b, &bp, &settings.enclose),
                        Err(e) => lost(a, b, &start, &format!(
                            "the f64 branch from the file's value could not be followed to {c} (a fold, or the end of the branch?): {e}"
                        )),
                    };
                    if let Some(pb) = &pb {
                        pb.inc(1);
                    }
                    seg
                })
                .collect()
        });
        if let Some(pb) = &pb {
            pb.finish_and_clear();
        }
        let segments = cont::fill_gaps(found, range[0], range[1], &start, "between survey points");
        return Ok(document(
            r, &pf, full, range, shard, &settings, threads, started, segments,
        ));
    }
    let pieces = cont::pieces(range[0], range[1], file_value, threads);
    eprintln!(
        "continue: {} ∈ [{}, {}]{}, {} pieces on {threads} threads, from the gait at {} = {file_value}",
        r.param,
        range[0],
        range[1],
        shard
            .map(|[i, n]| format!(" (shard {i}/{n})"))
            .unwrap_or_default(),
        pieces.len(),
        r.param
    );
    let pb = progress_bar(pieces.len() * r.max_segments);
    let done = AtomicUsize::new(0);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| bad(format!("cannot start {threads} threads: {e}")))?;
    let results: Vec<Vec<cont::Segment>> = pool.install(|| {
        pieces
            .par_iter()
            .map(|&(lo, hi, st)| {
                let ws = WalkerSeries::new();
                let first = match cont::track_branch(&ws, &p64, index, &start, st, settings.tolerance)
                {
                    Ok(bp) => bp,
                    Err(e) => {
                        return vec![lost(lo, hi, &start, &format!(
                            "the f64 branch from the file's value could not be followed to {st}: {e}"
                        ))]
                    }
                };
                cont::run_piece(&ws, &params, &p64, &first, lo, hi, &settings, |_| {
                    let n = done.fetch_add(1, Ordering::Relaxed) + 1;
                    if let Some(pb) = &pb {
                        pb.set_position(n as u64);
                    }
                })
            })
            .collect()
    });
    if let Some(pb) = &pb {
        pb.finish_and_clear();
    }
    let segments = results.into_iter().flatten().collect();
    Ok(document(
        r, &pf, full, range, shard, &settings, threads, started, segments,
    ))
}

/// The continuation document of a run.
#[allow(clippy::too_many_arguments)]
fn document(
    r: &Request,
    pf: &ParamFile,
    full: [f64; 2],
    range: [f64; 2],
    shard: Option<[usize; 2]>,
    settings: &ContinuationSettings,
    threads: usize,
    started: Instant,
    segments: Vec<cont::Segment>,
) -> ContinuationDoc {
    let mut doc = ContinuationDoc {
        format: cont::FORMAT.into(),
        format_version: cont::FORMAT_VERSION,
        tool_version: env!("CARGO_PKG_VERSION").into(),
        parameter: r.param.clone(),
        from: r.from.clone(),
        to: r.to.clone(),
        full_range: full,
        range,
        shard,
        survey: (r.survey > 0).then_some(r.survey),
        params_toml: pf.source.clone(),
        settings: SettingsRecord::of(&settings.enclose),
        threads,
        seconds: started.elapsed().as_secs_f64(),
        coverage: Default::default(),
        certified_fraction: 0.0,
        certified_length: 0.0,
        segments_total: 0,
        segments_certified: 0,
        segments,
    };
    doc.summarise();
    doc
}

fn lost(lo: f64, hi: f64, bp: &BranchPoint, why: &str) -> cont::Segment {
    let mut s = cont::Segment::unproved(lo, hi, bp, SegmentOutcome::NotAttempted, why.into());
    s.centre = s.centre.clamp(lo, hi);
    s
}

fn progress_bar(len: usize) -> Option<indicatif::ProgressBar> {
    crate::cli::progress_bar(
        len as u64,
        "{spinner} segments {pos} (budget {len}) [{bar:40}] {elapsed_precise}",
    )
}

pub(crate) fn read_doc(path: &str) -> Result<ContinuationDoc, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: cannot read: {e}"))?;
    ContinuationDoc::parse(&text).map_err(|e| format!("{path}: not a continuation document: {e}"))
}

/// Write the outputs, print the summary, and choose the exit code.
fn finish(doc: &ContinuationDoc, outputs: Outputs) -> ExitCode {
    let Outputs {
        out,
        csv,
        plot: plot_path,
        json,
    } = outputs;
    let text = match serde_json::to_string_pretty(doc) {
        Ok(t) => t,
        Err(e) => return bad(format!("cannot serialise the result: {e}")),
    };
    if let Some(path) = &out {
        if let Err(e) = std::fs::write(path, &text) {
            return bad(format!("cannot write {path}: {e}"));
        }
    }
    if let Some(path) = &csv {
        if let Err(e) = std::fs::write(path, csv_table(doc)) {
            return bad(format!("cannot write {path}: {e}"));
        }
    }
    if let Some(path) = &plot_path {
        if let Err(e) = plot::branch_figure(doc, std::path::Path::new(path)) {
            return bad(e.to_string());
        }
    }
    if json {
        println!("{text}");
    } else {
        print_summary(doc);
        for p in [&out, &csv, &plot_path].into_iter().flatten() {
            println!("wrote {p}");
        }
    }
    if doc.complete() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(NEGATIVE)
    }
}

/// The located verdict changes, one line each (derived from the segments' claims).
/// `sampled`: the segments between were taken as claimed, and the line says so.
fn print_boundaries(segments: &[cont::Segment], parameter: &str, sampled: bool) {
    for b in cont::verdict_boundaries(segments) {
        println!(
            "  {}; certified throughout{}",
            b.describe(parameter),
            if sampled {
                " (as claimed: the sample re-proved the segments at the change, not every one between)"
            } else {
                ""
            }
        );
    }
}

fn print_summary(doc: &ContinuationDoc) {
    let count = |o: SegmentOutcome| doc.segments.iter().filter(|s| s.outcome == o).count();
    let unilateral = |u: Verdict| {
        doc.segments
            .iter()
            .filter(|s| s.outcome == SegmentOutcome::Certified && s.unilateral == Some(u))
            .count()
    };
    let [lo, hi] = doc.range;
    println!(
        "continuation in {} over [{lo}, {hi}]: {} segments, {} certified, {} not certified, {} not attempted ({:.2} s on {} threads)",
        doc.parameter,
        doc.segments_total,
        doc.segments_certified,
        count(SegmentOutcome::NotCertified),
        count(SegmentOutcome::NotAttempted),
        doc.seconds,
        doc.threads
    );
    println!(
        "  certified and admissible: {:.6e} of the range (length {:.6e})",
        doc.certified_fraction, doc.certified_length
    );
    println!(
        "  unilateral contact over the certified segments: holds in {}, fails (proved) in {}, undecided in {}",
        unilateral(Verdict::Holds),
        unilateral(Verdict::Violated),
        unilateral(Verdict::Undecided)
    );
    let widths: Vec<f64> = doc
        .segments
        .iter()
        .filter(|s| s.outcome == SegmentOutcome::Certified)
        .map(|s| s.width())
        .collect();
    if !widths.is_empty() {
        let max = widths.iter().cloned().fold(0.0, f64::max);
        let min = widths.iter().cloned().fold(f64::INFINITY, f64::min);
        let secs: f64 = doc
            .segments
            .iter()
            .filter(|s| s.outcome == SegmentOutcome::Certified)
            .map(|s| s.seconds)
            .sum::<f64>()
            / widths.len() as f64;
        println!(
            "  certified segment widths {min:.3e} to {max:.3e}; {secs:.2} s of CPU per certified segment"
        );
    }
    print_boundaries(&doc.segments, &doc.parameter, false);
    if doc.survey.is_some() {
        println!(
            "  {:>14}  {:<14} {:<10} {:<10} {:>24}  {:>22}",
            doc.parameter,
            "outcome",
            "admissible",
            "unilateral",
            "lift-off acceleration",
            "min normal force"
        );
        for s in doc.segments.iter().filter(|s| {
            s.outcome != SegmentOutcome::NotAttempted
                || !s
                    .reason
                    .as_deref()
                    .unwrap_or("")
                    .contains("between survey points")
        }) {
            let iv = |v: Option<[f64; 2]>| {
                v.map(|[a, b]| format!("[{a:.6}, {b:.6}]"))
                    .unwrap_or_else(|| "—".into())
            };
            println!(
                "  {:>14.8}  {:<14} {:<10} {:<10} {:>24}  {:>22}",
                s.centre,
                format!("{:?}", s.outcome),
                s.admissible
                    .map(|a| a.to_string())
                    .unwrap_or_else(|| "—".into()),
                s.unilateral
                    .map(|u| format!("{u:?}").to_lowercase())
                    .unwrap_or_else(|| "—".into()),
                iv(s.lift_off_acceleration),
                iv(s.normal_force_min),
            );
            if s.outcome != SegmentOutcome::Certified {
                println!("      {}", s.reason.as_deref().unwrap_or(""));
            }
        }
        return;
    }
    // The stretches not covered, merged, with their reasons.
    for (shown, s) in doc.segments.iter().filter(|s| !s.counts()).enumerate() {
        if shown == 8 {
            println!("  ... (see the JSON for all)");
            break;
        }
        println!(
            "  [{}, {}] {:?}: {}",
            s.lo,
            s.hi,
            s.outcome,
            s.reason.as_deref().unwrap_or("")
        );
    }
}

fn csv_table(doc: &ContinuationDoc) -> String {
    let mut s = String::from(
        "lo,hi,centre,outcome,admissible,unilateral,half_phi_lo,half_phi_hi,torso_rate_lo,torso_rate_hi,y_half_phi,y_torso_rate,contraction,seconds,reason\n",
    );
    let opt = |v: Option<f64>| v.map(|x| format!("{x:e}")).unwrap_or_default();
    for g in &doc.segments {
        let iv = |v: Option<[f64; 2]>, k: usize| opt(v.map(|p| p[k]));
        let y = |k: usize| opt(g.y.map(|y| y[k][1]));
        let _ = std::fmt::Write::write_fmt(
            &mut s,
            format_args!(
                "{:?},{:?},{:?},{:?},{},{},{},{},{},{},{},{},{},{:.4},\"{}\"\n",
                g.lo,
                g.hi,
                g.centre,
                g.outcome,
                g.admissible.map(|a| a.to_string()).unwrap_or_default(),
                g.unilateral
                    .map(|u| format!("{u:?}").to_lowercase())
                    .unwrap_or_default(),
                iv(g.half_phi, 0),
                iv(g.half_phi, 1),
                iv(g.torso_rate, 0),
                iv(g.torso_rate, 1),
                y(0),
                y(1),
                opt(g.contraction),
                g.seconds,
                g.reason.as_deref().unwrap_or("").replace('"', "'")
            ),
        );
    }
    s
}

/// The `verify` branch for continuation documents; `None` if `path` is not one.
pub fn verify_if_continuation(
    path: &str,
    json_out: bool,
    selection: &cont::Selection,
) -> Option<ExitCode> {
    let text = std::fs::read_to_string(path).ok()?;
    let value: serde_json::Value = serde_json::from_str(&text).ok()?;
    if value.get("format").and_then(|f| f.as_str()) != Some(cont::FORMAT) {
        return None;
    }
    let doc = match ContinuationDoc::parse(&text) {
        Ok(d) => d,
        Err(e) => return Some(bad(format!("malformed continuation document {path}: {e}"))),
    };
    let Some(index) = cont::parameter_index(&doc.parameter) else {
        return Some(bad(format!("{path}: unknown parameter {}", doc.parameter)));
    };
    let pf = match ParamFile::parse(path, &doc.params_toml) {
        Ok(p) => p,
        Err(e) => return Some(bad(format!("{path}: the stored parameter file: {e}"))),
    };
    let started = Instant::now();
    let mut sorted = doc.segments.clone();
    sorted.sort_by(|a, b| a.lo.total_cmp(&b.lo));
    let to_prove = cont::selected(&sorted, selection)
        .iter()
        .filter(|p| **p)
        .count();
    let certified = sorted
        .iter()
        .filter(|s| s.outcome == SegmentOutcome::Certified)
        .count();
    let pb = progress_bar(to_prove);
    let checks = cont::verify_doc(&doc, &pf.params_interval(), index, selection, || {
        if let Some(pb) = &pb {
            pb.inc(1);
        }
    });
    if let Some(pb) = &pb {
        pb.finish_and_clear();
    }
    let checks = match checks {
        Ok(c) => c,
        Err(e) => return Some(bad(format!("{path}: {e}"))),
    };
    let holds = checks.iter().all(|c| c.holds);
    let sampled = to_prove < certified;
    if json_out {
        println!(
            "{}",
            serde_json::json!({
                "holds": holds,
                "parameter": doc.parameter,
                "range": doc.range,
                "coverage": doc.coverage,
                "certified_fraction": doc.certified_fraction,
                "segments_certified": certified,
                "segments_reproved": to_prove,
                "sampled": sampled,
                "checks": checks,
                "elapsed_seconds": started.elapsed().as_secs_f64(),
            })
        );
    } else {
        println!(
            "continuation in {} over [{}, {}]: {to_prove} of {certified} certified segments re-proved{}",
            doc.parameter,
            doc.range[0],
            doc.range[1],
            if sampled {
                " (a sample or a shard: the others are taken as claimed)"
            } else {
                ""
            }
        );
        if holds {
            for (name, parts) in [
                ("certified", &doc.coverage.certified),
                ("admissible", &doc.coverage.admissible),
                ("proved inadmissible", &doc.coverage.inadmissible),
            ] {
                println!("  {name}: {}", cont::describe_parts(parts));
            }
            print_boundaries(&doc.segments, &doc.parameter, sampled);
        }
        for c in checks.iter().filter(|c| !c.holds).take(10) {
            println!("  [FAILS] {} — {}", c.claim, c.detail);
        }
        println!(
            "{} ({:.2} s)",
            match (holds, sampled) {
                (true, false) => "all claims hold",
                (true, true) => "all re-proved claims hold (the others are taken as claimed)",
                _ => "A CLAIM FAILS",
            },
            started.elapsed().as_secs_f64()
        );
    }
    Some(if holds {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(NEGATIVE)
    })
}
