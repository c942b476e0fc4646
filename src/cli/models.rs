//! `search`, `certify` and `verify` for models other than the Gomes–Ruina walker (files with
//! `[model] kind`, documents with the model-certificate format).

use crate::cli::{BAD_INPUT, NEGATIVE};
use serde_json::{json, Value};
use std::process::ExitCode;
use walker_prove::arith::interval::Interval as I;
use walker_prove::models::model_file::{peek_kind, ModelFile, ORDERS};
use walker_prove::prove::certify::Verdict;
use walker_prove::prove::fixed_point::{self, Stability};
use walker_prove::prove::model_certificate::{self as mc, ModelCertificate};
use walker_prove::prove::model_conditions;
use walker_prove::prove::model_continuation as mcont;

fn ij(x: I) -> Value {
    json!([x.inf(), x.sup()])
}

/// The model file at `path`, if it declares a `kind` (a file without one is the walker's, for
/// its own engine); exit 2 on a malformed one.
fn model_file(path: &str) -> Option<Result<ModelFile, ExitCode>> {
    let source = std::fs::read_to_string(path).ok()?;
    peek_kind(&source)?;
    Some(ModelFile::parse(path, &source).map_err(|e| {
        eprintln!("error: {e}");
        ExitCode::from(BAD_INPUT)
    }))
}

/// `--order`, checked against [`ORDERS`], replacing the file's.
fn set_order(file: &mut ModelFile, order: Option<usize>) -> Result<(), ExitCode> {
    if let Some(o) = order {
        if !ORDERS.contains(&o) {
            eprintln!(
                "error: --order must be in {}..={}",
                ORDERS.start(),
                ORDERS.end()
            );
            return Err(ExitCode::from(BAD_INPUT));
        }
        file.order = o;
        if let Some(q) = file.jacobian_order.filter(|&q| q > o) {
            eprintln!("error: --order {o} is below the file's `certify.jacobian_order` = {q}");
            return Err(ExitCode::from(BAD_INPUT));
        }
    }
    Ok(())
}

/// `search` on a model file; `None` if the file is the walker's.
pub fn search_if_model(path: &str, json_out: bool) -> Option<ExitCode> {
    let file = match model_file(path)? {
        Ok(f) => f,
        Err(c) => return Some(c),
    };
    let tapes = file.tapes();
    let map = match mc::map_of(&file, &tapes) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("search: {e}");
            return Some(ExitCode::from(NEGATIVE));
        }
    };
    // A search runs in doubles: a parameter range is taken at its midpoint, and says so.
    let midpoints: serde_json::Map<String, serde_json::Value> = file
        .parameters
        .iter()
        .filter(|(_, v)| !v.is_point())
        .map(|(k, v)| (k.clone(), json!(v.mid())))
        .collect();
    Some(match fixed_point::search(&map, &file.guess_f64()) {
        Ok(s) => {
            if json_out {
                let mut j = json!({"converged": true, "kind": file.kind, "point": s.point,
                           "unknowns": tapes.unknowns, "residual": s.residual,
                           "iterations": s.iterations, (time_label(&tapes).0): s.time});
                if !midpoints.is_empty() {
                    j["ranges_at_midpoints"] = serde_json::Value::Object(midpoints.clone());
                }
                println!("{j}");
            } else {
                if !midpoints.is_empty() {
                    let at: Vec<String> = midpoints
                        .iter()
                        .map(|(k, v)| format!("{k} = {v}"))
                        .collect();
                    println!(
                        "(a search in doubles: the parameter ranges are taken at their midpoints, {})",
                        at.join(", ")
                    );
                }
                println!(
                    "{} ({}): converged in {} Newton iterations",
                    file.kind, path, s.iterations
                );
                for (n, v) in tapes.unknowns.iter().zip(&s.point) {
                    println!("  {n} = {v:.15}");
                }
                println!(
                    "  {} = {:.12}, residual {:.1e}",
                    time_label(&tapes).1,
                    s.time,
                    s.residual
                );
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            if json_out {
                println!("{}", json!({"converged": false, "reason": e.to_string()}));
            }
            eprintln!("search: {e}");
            ExitCode::from(NEGATIVE)
        }
    })
}

/// The time enclosure's JSON key and its name in text: `half_period` for symmetric shooting,
/// else `return_time`.
fn time_label(tapes: &walker_prove::models::model::ModelTapes) -> (&'static str, &'static str) {
    if tapes.symmetric {
        ("half_period", "half period")
    } else {
        ("return_time", "return time")
    }
}

/// `certify` on a model file; `None` if the file is the walker's.
pub fn certify_if_model(
    path: &str,
    json_out: bool,
    out: Option<&str>,
    precision: Option<u32>,
    order: Option<usize>,
    require: &[String],
) -> Option<ExitCode> {
    let mut file = match model_file(path)? {
        Ok(f) => f,
        Err(c) => return Some(c),
    };
    let tapes = file.tapes();
    let names: Vec<String> = tapes.conditions.iter().map(|c| c.name.clone()).collect();
    if let Some(unknown) = require.iter().find(|r| !names.contains(r)) {
        eprintln!(
            "error: --require `{unknown}`: the {} model's conditions are: {}",
            file.kind,
            if names.is_empty() {
                "none".to_string()
            } else {
                names.join(", ")
            }
        );
        return Some(ExitCode::from(BAD_INPUT));
    }
    let bits = precision.unwrap_or(file.precision);
    if let Err(e) = mc::precise_of(&file, bits) {
        eprintln!("error: --precision: {e}");
        return Some(ExitCode::from(BAD_INPUT));
    }
    if let Err(code) = set_order(&mut file, order) {
        return Some(code);
    }
    let run = match mc::certify_with(&file, bits) {
        Ok(r) => r,
        Err(e) => {
            if json_out {
                println!(
                    "{}",
                    json!({"certified": false, "kind": file.kind, "reason": e.to_string()})
                );
            }
            eprintln!("certify: NOT certified: {e}");
            return Some(ExitCode::from(NEGATIVE));
        }
    };
    let cert = &run.certificate;
    if let Some(o) = out {
        let text = serde_json::to_string_pretty(cert).expect("serialisable") + "\n";
        if let Err(e) = std::fs::write(o, text) {
            eprintln!("error: cannot write {o}: {e}");
            return Some(ExitCode::from(BAD_INPUT));
        }
    }
    let p = &run.proof;
    let admissible = model_conditions::admissible(&tapes, &cert.claims.conditions);
    let unmet: Vec<&str> = (cert.claims.conditions.iter())
        .filter(|k| require.contains(&k.name) && k.verdict != Verdict::Holds)
        .map(|k| k.name.as_str())
        .collect();
    if json_out {
        let c = &cert.claims;
        println!(
            "{}",
            json!({
                "certified": p.unique,
                "kind": cert.kind,
                "unknowns": tapes.unknowns,
                "box": p.x.iter().map(|&v| ij(v)).collect::<Vec<_>>(),
                "krawczyk_image": p.k.iter().map(|&v| ij(v)).collect::<Vec<_>>(),
                "box_radius": p.x.iter().map(|v| v.rad()).collect::<Vec<_>>(),
                "contraction": p.contraction,
                "m": p.m,
                (time_label(&tapes).0): ij(p.time),
                "transversality": ij(p.over_box.transversality),
                "counting_rule": p.over_box.rule.iter().map(|&v| ij(v)).collect::<Vec<_>>(),
                "derivative": c.derivative,
                "trace": c.trace,
                "determinant": c.determinant,
                "multipliers": c.multipliers,
                "stability": c.stability,
                "full_step": c.full_step,
                "conditions": c.conditions,
                "admissible": p.unique && admissible,
                "steps": p.over_box.steps,
                "order": file.order,
                "jacobian_order": cert.jacobian_order.unwrap_or(file.order),
                "seconds": cert.seconds,
                "existence_seconds": run.existence_seconds,
            })
        );
    } else {
        println!("THEOREM ({}): {}", path, cert.statement);
        println!("  multipliers: {}", cert.claims.multipliers);
        for k in &cert.claims.conditions {
            let witness = k
                .witness
                .as_ref()
                .map(|w| format!(", below zero at t ∈ [{:e}, {:e}]", w.time[0], w.time[1]))
                .unwrap_or_default();
            let what = if k.at == "start" { "value" } else { "minimum" };
            println!(
                "  condition {} ({}): {what} ∈ [{:e}, {:e}]: {}{witness}",
                k.name, k.at, k.bound[0], k.bound[1], k.verdict
            );
        }
        println!(
            "  (search: {} Newton iterations; Krawczyk contraction {:.2e}; {} steps; {:.2} s, \
             {:.2} s to the fixed point's proof)",
            run.search.iterations,
            p.contraction,
            p.over_box.steps,
            cert.seconds,
            run.existence_seconds
        );
    }
    Some(if !p.unique {
        eprintln!("certify: NOT certified");
        ExitCode::from(NEGATIVE)
    } else if !admissible {
        eprintln!(
            "certify: proved, but a required condition is not proved to hold: not admissible"
        );
        ExitCode::from(NEGATIVE)
    } else if !unmet.is_empty() {
        eprintln!(
            "certify: proved and admissible, but not proved to hold (required by --require): {}",
            unmet.join(", ")
        );
        ExitCode::from(NEGATIVE)
    } else {
        ExitCode::SUCCESS
    })
}

/// `verify` on a model certificate; `None` if the document is not one.
pub fn verify_if_model(path: &str, json_out: bool) -> Option<ExitCode> {
    let text = std::fs::read_to_string(path).ok()?;
    let doc: Value = serde_json::from_str(&text).ok()?;
    if !mc::is_model_certificate(&doc) {
        return None;
    }
    let v = match mc::verify(&doc) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("error: malformed model certificate {path}: {e}");
            return Some(ExitCode::from(BAD_INPUT));
        }
    };
    if json_out {
        println!("{}", json!({"holds": v.all_hold(), "checks": v.checks}));
    } else {
        for c in &v.checks {
            println!(
                "  [{}] {} — {}",
                if c.holds { "ok" } else { "FAILS" },
                c.claim,
                c.detail
            );
        }
    }
    if !v.claims_a_theorem {
        eprintln!("verify: {path} claims no theorem (unique: false): it proves nothing");
        return Some(ExitCode::from(NEGATIVE));
    }
    if v.all_hold() {
        let cert: Option<ModelCertificate> = serde_json::from_value(doc).ok();
        if let Some(c) = cert.filter(|_| !json_out) {
            println!("all claims hold: {}", c.statement);
            if c.claims.stability == Stability::Undecided {
                println!("(stability undecided)");
            }
        }
        Some(ExitCode::SUCCESS)
    } else {
        eprintln!("verify: a claim FAILS");
        Some(ExitCode::from(NEGATIVE))
    }
}

/// `continue` on a model file; `None` if the file is the walker's.
#[allow(clippy::too_many_arguments)]
pub fn continue_if_model(
    path: &str,
    param: &str,
    from: &str,
    to: &str,
    widths: (f64, f64, f64),
    refine_width: f64,
    walker_only: &[&str],
    outputs: &ModelOutputs,
) -> Option<ExitCode> {
    let file = match model_file(path)? {
        Ok(f) => f,
        Err(c) => return Some(c),
    };
    if file.kind == walker_prove::models::gomes_ruina::model::KIND {
        // The walker model's continuation is the walker engine's tube argument, on the file's
        // parameters and guess (cli::read_params).
        return None;
    }
    if let Some(option) = walker_only.first() {
        eprintln!(
            "error: {path}: {option} applies to the walker's own file only (a model's \
             continuation runs one piece, in order); use continue-merge to join pieces"
        );
        return Some(ExitCode::from(BAD_INPUT));
    }
    let json_out = outputs.json;
    if file.tapes().symmetric {
        eprintln!(
            "error: {path}: the {} model is shot over half a symmetric orbit; its continuation \
             needs the return map's stability, which symmetric shooting does not give. The \
             walker's own file (without `kind`) has a certified continuation",
            file.kind
        );
        return Some(ExitCode::from(BAD_INPUT));
    }
    let (w, min_w, max_w) = widths;
    if !(min_w > 0.0
        && min_w <= w
        && w <= max_w
        && max_w.is_finite()
        && refine_width.is_finite()
        && refine_width >= 0.0)
    {
        eprintln!(
            "error: widths must satisfy 0 < --min-width ≤ --width ≤ --max-width and --refine-width ≥ 0"
        );
        return Some(ExitCode::from(BAD_INPUT));
    }
    let pb = crate::cli::progress_bar(1000, "{spinner} {msg} [{bar:40}] {elapsed_precise}");
    let (lo, hi) = (
        I::from_decimal(from).map(|v| v.inf()).unwrap_or(0.0),
        I::from_decimal(to).map(|v| v.sup()).unwrap_or(1.0),
    );
    let mut progress = |x: f64| {
        if let Some(pb) = &pb {
            pb.set_message(format!("{param} = {x:.9}"));
            pb.set_position((1000.0 * (x - lo) / (hi - lo)).clamp(0.0, 1000.0) as u64);
        }
    };
    let doc = mcont::run(&file, param, from, to, widths, refine_width, &mut progress);
    if let Some(pb) = &pb {
        pb.finish_and_clear();
    }
    let doc = match doc {
        Ok(d) => d,
        Err(e) => {
            if json_out {
                println!("{}", json!({"certified": false, "reason": e.to_string()}));
            }
            eprintln!("continue: {e}");
            let code = if e.0.starts_with("--") {
                BAD_INPUT
            } else {
                NEGATIVE
            };
            return Some(ExitCode::from(code));
        }
    };
    Some(finish_model_continuation(&doc, outputs))
}

/// Where a model continuation goes: `-o` (the document), `--csv` (the segment table),
/// `--plot` (the branch figure), `--json` (the document on stdout instead of the statement).
pub struct ModelOutputs<'a> {
    pub out: Option<&'a str>,
    pub csv: Option<&'a str>,
    pub plot: Option<&'a str>,
    pub json: bool,
}

/// Write a model continuation's outputs and print it; exit 0 when the branch is one (every
/// junction proved) and, with conditions, admissible over the whole range, else 1; a file that
/// cannot be written is exit 2.
fn finish_model_continuation(doc: &mcont::ModelContinuation, o: &ModelOutputs) -> ExitCode {
    let document = || serde_json::to_string_pretty(doc).expect("serialisable") + "\n";
    for (path, text) in [
        (o.out, o.out.map(|_| document())),
        (o.csv, o.csv.map(|_| model_csv_table(doc))),
    ] {
        if let (Some(path), Some(text)) = (path, text) {
            if let Err(e) = std::fs::write(path, text) {
                eprintln!("error: cannot write {path}: {e}");
                return ExitCode::from(BAD_INPUT);
            }
        }
    }
    if let Some(path) = o.plot {
        let figure = walker_prove::pictures::model_plot::model_branch_figure(
            doc,
            std::path::Path::new(path),
        );
        if let Err(e) = figure {
            eprintln!("error: {e}");
            return ExitCode::from(BAD_INPUT);
        }
    }
    if o.json {
        println!("{}", serde_json::to_string(doc).expect("serialisable"));
    } else {
        println!("{}", doc.statement);
        println!(
            "  ({} segments, junctions proved: {}, {:.1} s)",
            doc.segments.len(),
            doc.junctions_proved,
            doc.seconds
        );
        for path in [o.out, o.csv, o.plot].into_iter().flatten() {
            println!("wrote {path}");
        }
    }
    if doc.junctions_proved && doc.admissible != Some(false) {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(NEGATIVE)
    }
}

/// The segment table of a model continuation: one row per segment with its parameter interval,
/// box, return time, stability quantities and verdict, and each condition's bound and verdict.
fn model_csv_table(doc: &mcont::ModelContinuation) -> String {
    let Some(first) = doc.segments.first() else {
        return String::new();
    };
    let mut head = vec!["lo".to_string(), "hi".to_string()];
    for k in 0..first.x.len() {
        head.extend([format!("box{k}_lo"), format!("box{k}_hi")]);
    }
    for q in ["return_time", "trace", "determinant", "char_at_minus_one"] {
        head.extend([format!("{q}_lo"), format!("{q}_hi")]);
    }
    head.push("stability".into());
    for c in &first.conditions {
        let n = &c.name;
        head.extend([format!("{n}_lo"), format!("{n}_hi"), format!("{n}_verdict")]);
    }
    let mut out = head.join(",") + "\n";
    for s in &doc.segments {
        let mut row = vec![format!("{:e}", s.lo), format!("{:e}", s.hi)];
        let pair = |v: &[f64; 2]| [format!("{:e}", v[0]), format!("{:e}", v[1])];
        for b in &s.x {
            row.extend(pair(b));
        }
        for q in [
            &s.return_time,
            &s.trace,
            &s.determinant,
            &s.char_at_minus_one,
        ] {
            row.extend(pair(q));
        }
        row.push(s.stability.to_string());
        for c in &s.conditions {
            row.extend(pair(&c.bound));
            row.push(c.verdict.to_string());
        }
        out += &(row.join(",") + "\n");
    }
    out
}

/// `verify` on a model continuation; `None` if the document is not one.
pub fn verify_if_model_continuation(
    path: &str,
    json_out: bool,
    selection: &walker_prove::prove::continuation::Selection,
) -> Option<ExitCode> {
    let text = std::fs::read_to_string(path).ok()?;
    let doc: Value = serde_json::from_str(&text).ok()?;
    if !mcont::is_model_continuation(&doc) {
        return None;
    }
    let pb = crate::cli::progress_bar(1000, "{spinner} re-proving [{bar:40}] {elapsed_precise}");
    let mut progress = |f: f64| {
        if let Some(pb) = &pb {
            pb.set_position((f * 1000.0) as u64);
        }
    };
    let checks = mcont::verify(&doc, selection, &mut progress);
    if let Some(pb) = &pb {
        pb.finish_and_clear();
    }
    let checks = match checks {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: malformed model continuation {path}: {e}");
            return Some(ExitCode::from(BAD_INPUT));
        }
    };
    let holds = checks.iter().all(|c| c.holds);
    if json_out {
        println!("{}", json!({"holds": holds, "checks": checks}));
    } else {
        for c in checks.iter().filter(|c| !c.holds) {
            println!("  [FAILS] {} — {}", c.claim, c.detail);
        }
        println!(
            "  {} checks, {} fail",
            checks.len(),
            checks.iter().filter(|c| !c.holds).count()
        );
        let sampled = checks.iter().find(|c| c.claim == "sample");
        match (holds, sampled) {
            (true, Some(c)) => println!(
                "the re-proved sample holds ({}): {}",
                c.detail,
                doc["statement"].as_str().unwrap_or("")
            ),
            (true, None) => println!(
                "all claims hold: {}",
                doc["statement"].as_str().unwrap_or("")
            ),
            _ => {}
        }
    }
    Some(if holds {
        ExitCode::SUCCESS
    } else {
        eprintln!("verify: a claim FAILS");
        ExitCode::from(NEGATIVE)
    })
}

/// `plot gait|animate` on a model file; `None` if the file is the walker's.
pub fn plot_if_model(path: &str, out: &str, walk_steps: Option<usize>) -> Option<ExitCode> {
    use walker_prove::pictures::model_plot;
    let file = match model_file(path)? {
        Ok(f) => f,
        Err(c) => return Some(c),
    };
    let tapes = file.tapes();
    let run = || -> Result<Vec<String>, String> {
        let map = mc::map_of(&file, &tapes).map_err(|e| e.to_string())?;
        let found = fixed_point::search(&map, &file.guess_f64()).map_err(|e| e.to_string())?;
        std::fs::create_dir_all(out).map_err(|e| format!("cannot create {out}: {e}"))?;
        let dir = std::path::Path::new(out);
        let mut written = Vec::new();
        let samples = map
            .float_orbit(&found.point, 20)
            .map_err(|e| e.to_string())?;
        let title = format!(
            "{} ({}): the orbit from the certified fixed point",
            file.kind, path
        );
        let orbit = dir.join("orbit.svg");
        model_plot::orbit_figure(&samples, &tapes.variables, &title, &orbit)
            .map_err(|e| e.to_string())?;
        written.push(orbit.display().to_string());
        if file.kind == "simplest-walker" {
            let slope = file.parameters[0].1.text();
            let gait = dir.join("gait.svg");
            let title = format!("The simplest walker on the slope {slope}: one period of the gait");
            model_plot::simplest_walker_figure(&map, &found.point, &title, &gait)
                .map_err(|e| e.to_string())?;
            written.push(gait.display().to_string());
            if let Some(steps) = walk_steps {
                let walk = dir.join("walk.svg");
                model_plot::simplest_walker_animation(&map, &found.point, steps, &walk)
                    .map_err(|e| e.to_string())?;
                written.push(walk.display().to_string());
            }
        }
        Ok(written)
    };
    Some(match run() {
        Ok(files) => {
            for f in files {
                println!("wrote {f}");
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("plot: {e}");
            ExitCode::from(NEGATIVE)
        }
    })
}

/// `plot branch` on a model continuation; `None` if the document is not one.
pub fn plot_model_branch(file: &str, out: &str) -> Option<ExitCode> {
    let text = std::fs::read_to_string(file).ok()?;
    let value: Value = serde_json::from_str(&text).ok()?;
    if !mcont::is_model_continuation(&value) {
        return None;
    }
    let doc: mcont::ModelContinuation = match serde_json::from_value(value) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("error: malformed model continuation {file}: {e}");
            return Some(ExitCode::from(BAD_INPUT));
        }
    };
    if let Err(e) = std::fs::create_dir_all(out) {
        eprintln!("error: cannot create {out}: {e}");
        return Some(ExitCode::from(BAD_INPUT));
    }
    let path = std::path::Path::new(out).join("branch.svg");
    Some(
        match walker_prove::pictures::model_plot::model_branch_figure(&doc, &path) {
            Ok(()) => {
                println!("wrote {}", path.display());
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(BAD_INPUT)
            }
        },
    )
}

/// `continue-merge` on model continuations; `None` if the first document is not one.
pub fn merge_if_model(inputs: &[String], outputs: &ModelOutputs) -> Option<ExitCode> {
    let text = std::fs::read_to_string(inputs.first()?).ok()?;
    let value: Value = serde_json::from_str(&text).ok()?;
    if !mcont::is_model_continuation(&value) {
        return None;
    }
    let mut docs = Vec::new();
    for path in inputs {
        let parsed = std::fs::read_to_string(path)
            .map_err(|e| e.to_string())
            .and_then(|t| serde_json::from_str::<Value>(&t).map_err(|e| e.to_string()))
            .and_then(|v| {
                walker_prove::prove::document::check_fields(&v, mcont::FIELDS)?;
                serde_json::from_value::<mcont::ModelContinuation>(v).map_err(|e| e.to_string())
            });
        match parsed {
            Ok(d) => docs.push(d),
            Err(e) => {
                eprintln!("error: {path}: {e}");
                return Some(ExitCode::from(BAD_INPUT));
            }
        }
    }
    let doc = match mcont::merge(docs) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("error: cannot merge: {e}");
            return Some(ExitCode::from(BAD_INPUT));
        }
    };
    Some(finish_model_continuation(&doc, outputs))
}

/// `simulate` on a model file; `None` if the file is the walker's. One application of the map
/// (the period's steps) in doubles from the guess, or from `start` (the unknowns), sampled within
/// every Taylor step; `json` or CSV on stdout.
pub fn simulate_if_model(
    path: &str,
    start: Option<&[f64]>,
    walker_options: bool,
    json_out: bool,
) -> Option<ExitCode> {
    let file = match model_file(path)? {
        Ok(f) => f,
        Err(c) => return Some(c),
    };
    if walker_options {
        eprintln!(
            "error: --half-phi, --torso-rate, --duration and --samples are the walker's; a model's \
             start is --start, and it runs one application of its map"
        );
        return Some(ExitCode::from(BAD_INPUT));
    }
    let tapes = file.tapes();
    let u = start.map_or_else(|| file.guess_f64(), <[f64]>::to_vec);
    if u.len() != tapes.n_unknowns() || !u.iter().all(|v| v.is_finite()) {
        eprintln!(
            "error: the start needs {} finite values ({})",
            tapes.n_unknowns(),
            tapes.unknowns.join(", ")
        );
        return Some(ExitCode::from(BAD_INPUT));
    }
    let orbit = mc::map_of(&file, &tapes).and_then(|map| map.float_orbit(&u, 10));
    let samples = match orbit {
        Ok(s) => s,
        Err(e) => {
            eprintln!("simulate: {e}");
            return Some(ExitCode::from(NEGATIVE));
        }
    };
    if json_out {
        let rows: Vec<Value> = samples
            .iter()
            .map(|(t, x)| json!({"t": t, "state": x}))
            .collect();
        println!(
            "{}",
            json!({"kind": file.kind, "variables": tapes.variables, "start": u, "samples": rows})
        );
    } else {
        println!("t,{}", tapes.variables.join(","));
        for (t, x) in &samples {
            let row: Vec<String> = x.iter().map(|v| format!("{v:.15e}")).collect();
            println!("{t:.15e},{}", row.join(","));
        }
    }
    Some(ExitCode::SUCCESS)
}

/// `enclose` on a model file; `None` if the file is the walker's. The validated map with its
/// derivative over the box of radius `radius` around the guess: the image, `P(u) − u`, the return
/// time, the transversality at the crossing and `DP`.
pub fn enclose_if_model(
    path: &str,
    radius: f64,
    order: Option<usize>,
    precision: Option<u32>,
    walker_options: bool,
    json_out: bool,
) -> Option<ExitCode> {
    let mut file = match model_file(path)? {
        Ok(f) => f,
        Err(c) => return Some(c),
    };
    if walker_options {
        eprintln!(
            "error: --trace, --step-tolerance, --jacobian-order and --wrapping are the walker's \
             integrator's; a model's map takes --order (and the file's [certify] wrapping)"
        );
        return Some(ExitCode::from(BAD_INPUT));
    }
    if !(radius.is_finite() && radius >= 0.0) {
        eprintln!("error: --radius must be a non-negative number");
        return Some(ExitCode::from(BAD_INPUT));
    }
    if let Err(code) = set_order(&mut file, order) {
        return Some(code);
    }
    if let Some(bits) = precision.filter(|&p| p != 53) {
        if radius != 0.0 {
            eprintln!("error: --precision above 53 is for the point enclosure (--radius 0)");
            return Some(ExitCode::from(BAD_INPUT));
        }
        return Some(enclose_model_mp(&file, bits, json_out));
    }
    let tapes = file.tapes();
    let guess = file.guess_f64();
    let x: Vec<I> = guess
        .iter()
        .map(|&v| I::new(v - radius, v + radius).expect("finite"))
        .collect();
    let e = match mc::map_of(&file, &tapes).and_then(|map| map.enclose(&x, true)) {
        Ok(e) => e,
        Err(err) => {
            if json_out {
                println!("{}", json!({"enclosed": false, "reason": err.to_string()}));
            }
            eprintln!("enclose: {err}");
            return Some(ExitCode::from(NEGATIVE));
        }
    };
    let residual: Vec<I> = e.unknowns.iter().zip(&x).map(|(&a, &b)| a - b).collect();
    let dp = e.jacobian.clone().unwrap_or_default();
    if json_out {
        println!(
            "{}",
            json!({
                "enclosed": true, "kind": file.kind, "unknowns": tapes.unknowns,
                "box": x.iter().map(|&v| ij(v)).collect::<Vec<_>>(),
                "image": e.unknowns.iter().map(|&v| ij(v)).collect::<Vec<_>>(),
                "residual": residual.iter().map(|&v| ij(v)).collect::<Vec<_>>(),
                (time_label(&tapes).0): ij(e.time), "transversality": ij(e.transversality),
                "derivative": dp.iter().map(|r| r.iter().map(|&v| ij(v)).collect::<Vec<_>>()).collect::<Vec<_>>(),
                "steps": e.steps,
            })
        );
    } else {
        println!(
            "{} ({path}), box of radius {radius:e} around the guess:",
            file.kind
        );
        for (k, name) in tapes.unknowns.iter().enumerate() {
            println!(
                "  {name}: P ∈ {}, P − u ∈ {} (width {:.1e})",
                e.unknowns[k],
                residual[k],
                residual[k].wid()
            );
        }
        println!(
            "  {} ∈ {}, ∇g·f ∈ {}",
            time_label(&tapes).1,
            e.time,
            e.transversality
        );
        for row in &dp {
            let cells: Vec<String> = row.iter().map(|v| v.to_string()).collect();
            println!("  DP row: {}", cells.join("  "));
        }
        println!("  {} steps", e.steps);
    }
    Some(ExitCode::SUCCESS)
}

/// `enclose --precision BITS` on a model file: the map at the guess's decimals (each enclosed
/// exactly) in extended precision.
fn enclose_model_mp(file: &ModelFile, bits: u32, json_out: bool) -> ExitCode {
    use walker_prove::arith::mp_interval::{with_precision, MpInterval};
    use walker_prove::flow::poincare_mp::{enclose_mp, to_interval};
    let precise = match mc::precise_of(file, bits) {
        Ok(Some(p)) => p,
        Ok(None) => unreachable!("bits above 53"),
        Err(e) => {
            eprintln!("error: --precision: {e}");
            return ExitCode::from(BAD_INPUT);
        }
    };
    let tapes = file.tapes();
    let result = with_precision(bits, || {
        let u: Vec<MpInterval> = file
            .guess
            .iter()
            .map(|n| MpInterval::from_decimal(&n.text))
            .collect::<Result<_, _>>()
            .map_err(|e| walker_prove::flow::poincare::MapFailure(format!("the guess: {e}")))?;
        let map = mc::map_of(file, &tapes)?;
        let image = enclose_mp(&map, &precise.params, &u)?;
        let residual: Vec<MpInterval> = image
            .unknowns
            .iter()
            .zip(&u)
            .map(|(a, b)| a.clone() - b.clone())
            .collect();
        Ok::<_, walker_prove::flow::poincare::MapFailure>((image, residual))
    });
    let (image, residual) = match result {
        Ok(r) => r,
        Err(err) => {
            if json_out {
                println!("{}", json!({"enclosed": false, "reason": err.to_string()}));
            }
            eprintln!("enclose: {err}");
            return ExitCode::from(NEGATIVE);
        }
    };
    let digits = |x: &MpInterval| x.to_string();
    if json_out {
        println!(
            "{}",
            json!({
                "enclosed": true, "kind": file.kind, "unknowns": tapes.unknowns, "precision": bits,
                "image": image.unknowns.iter().map(|v| ij(to_interval(v))).collect::<Vec<_>>(),
                "image_decimal": image.unknowns.iter().map(digits).collect::<Vec<_>>(),
                "residual": residual.iter().map(|v| ij(to_interval(v))).collect::<Vec<_>>(),
                (time_label(&tapes).0): ij(to_interval(&image.time)),
                (format!("{}_decimal", time_label(&tapes).0)): digits(&image.time),
                "steps": image.steps,
            })
        );
    } else {
        println!(
            "{} ({}), at the guess in {bits} bits:",
            file.kind, file.path
        );
        for (k, name) in tapes.unknowns.iter().enumerate() {
            println!(
                "  {name}: P ∈ {}, P − u ∈ {} (width {:.1e})",
                image.unknowns[k],
                to_interval(&residual[k]),
                residual[k].width_f64()
            );
        }
        println!("  {} ∈ {}", time_label(&tapes).1, image.time);
        println!("  {} steps", image.steps);
    }
    ExitCode::SUCCESS
}
