//! Certified continuation (issue 6): the real binary on short ranges, its documents re-proved
//! by `verify`, tampered documents refused, shards merged, the loss of admissibility reported,
//! and the tubes checked against independent f64 roots.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use walker_prove::flow::taylor::WalkerSeries;
use walker_prove::models::gomes_ruina::params::ParamFile;
use walker_prove::prove::continuation::{self, BranchPoint, SegmentOutcome};

const PAPER: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/proofs/gomes-ruina-2005/params.toml"
);

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_walker-prove"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("walker-prove-cont-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

fn read(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn write(path: &Path, v: &Value) -> String {
    std::fs::write(path, serde_json::to_string_pretty(v).unwrap()).unwrap();
    path.display().to_string()
}

/// `continue` over `[from, to]` of the spring, writing the document to `out`.
fn continue_spring(from: &str, to: &str, out: &Path, extra: &[&str]) -> Output {
    let out = out.display().to_string();
    let mut args = vec![
        "continue", PAPER, "--param", "spring", "--from", from, "--to", to, "-o", &out,
    ];
    args.extend_from_slice(extra);
    run(&args)
}

#[test]
fn a_short_range_is_certified_verified_and_tampering_is_refused() {
    let d = scratch("short");
    let doc_path = d.join("c.json");
    let csv = d.join("c.csv").display().to_string();
    let svg = d.join("c.svg").display().to_string();
    let o = continue_spring(
        "1.4999996",
        "1.5000004",
        &doc_path,
        &["--json", "--csv", &csv, "--plot", &svg],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let printed: Value = serde_json::from_slice(&o.stdout).expect("--json prints one object");
    assert_eq!(printed["certified_fraction"].as_f64(), Some(1.0));
    let segments = printed["segments"].as_array().unwrap();
    assert!(segments.len() >= 2, "both sides of the file's value");
    for s in segments {
        assert_eq!(s["outcome"], "certified");
        assert_eq!(s["admissible"], "holds");
        // The published gait's ground pulls, all along the branch near it.
        assert_eq!(s["unilateral"], "violated");
    }
    let doc = read(&doc_path);
    assert_eq!(doc, printed, "the file and --json hold the same document");

    // CSV: a header and one row per segment; SVG: well formed, with the tube.
    let table = std::fs::read_to_string(&csv).unwrap();
    assert!(table.starts_with("lo,hi,centre,outcome"));
    assert_eq!(table.lines().count(), segments.len() + 1);
    let figure = std::fs::read_to_string(&svg).unwrap();
    assert!(figure.starts_with("<svg") && figure.trim_end().ends_with("</svg>"));
    assert!(figure.contains("certified tube") && figure.contains("<polygon"));

    let doc_arg = doc_path.display().to_string();
    let o = run(&["verify", &doc_arg, "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["holds"], true);
    assert_eq!(v["segments_reproved"].as_u64(), Some(segments.len() as u64));

    // Each tampering must be caught by the recomputation itself.
    let tamper = |name: &str, edit: &dyn Fn(&mut Value)| -> i32 {
        let mut t = doc.clone();
        edit(&mut t);
        let p = write(&d.join(format!("{name}.json")), &t);
        run(&["verify", &p]).status.code().unwrap_or(-1)
    };
    // The tube moved off the branch by 1e-6 in torso_rate.
    let moved = tamper("moved", &|t| {
        let w = t["segments"][0]["root"][1].as_f64().unwrap();
        t["segments"][0]["root"][1] = Value::from(w + 1e-6);
    });
    assert_eq!(moved, 1, "a tube off the branch");
    // A segment claiming ten times its parameter interval.
    let widened = tamper("widened", &|t| {
        let s = &mut t["segments"][0];
        let (lo, hi) = (s["lo"].as_f64().unwrap(), s["hi"].as_f64().unwrap());
        s["lo"] = Value::from(lo - 9.0 * (hi - lo));
    });
    assert_eq!(widened, 1, "a widened parameter interval");
    // A flipped verdict on contact.
    let flipped = tamper("flipped", &|t| {
        t["segments"][1]["unilateral"] = Value::from("holds");
    });
    assert_eq!(flipped, 1, "a flipped unilateral verdict");
    // A perturbed parameter in the stored file (the published gait needs I_t = 0.0196).
    let perturbed = tamper("perturbed", &|t| {
        let toml = t["params_toml"]
            .as_str()
            .unwrap()
            .replace("torso_inertia = 0.0196", "torso_inertia = 0.0197");
        assert!(toml.contains("0.0197"));
        t["params_toml"] = Value::from(toml);
    });
    assert_eq!(perturbed, 1, "a perturbed parameter");
    // A fraction larger than the segments cover.
    let inflated = tamper("inflated", &|t| {
        let s = t["segments"].as_array_mut().unwrap();
        s.pop();
        t["certified_fraction"] = Value::from(1.0);
    });
    assert_eq!(inflated, 1, "a claimed fraction beyond the segments");
    // The split order is an input re-run as written: out of range it is refused, not clamped.
    assert_eq!(doc["settings"]["split_jacobian_order"].as_u64(), Some(4));
    for bad in [0, 9, 100] {
        let refused = tamper(&format!("split{bad}"), &|t| {
            t["settings"]["split_jacobian_order"] = Value::from(bad);
        });
        assert_eq!(refused, 2, "split_jacobian_order = {bad}");
    }
    // So is every other setting: never clamped into range by the integrator.
    let bad_settings: [(&str, Value); 10] = [
        ("order", Value::from(2)),
        ("order", Value::from(99)),
        ("jacobian_order", Value::from(0)),
        ("jacobian_order", Value::from(21)),
        ("point_jacobian_order", Value::from(0)),
        ("point_jacobian_order", Value::from(40)),
        ("step_tolerance", Value::from(0.0)),
        ("step_tolerance", Value::from(2.0)),
        ("max_steps", Value::from(0)),
        ("t_max", Value::from(-1.0)),
    ];
    for (name, bad) in bad_settings {
        let refused = tamper(&format!("{name}-{bad}"), &|t| {
            t["settings"][name] = bad.clone();
        });
        assert_eq!(refused, 2, "settings.{name} = {bad}");
    }
    // A gap of one double between two segments: the reals in it are unproved, so the claimed
    // coverage (one part, fraction 1) no longer follows from the segments.
    let gap = tamper("gap", &|t| {
        let lo = t["segments"][1]["lo"].as_f64().unwrap();
        t["segments"][1]["lo"] = Value::from(lo.next_up());
    });
    assert_eq!(gap, 1, "a one-double gap between segments");
    // The same gap with every summary made consistent with it except the fraction.
    let gap_summarised = tamper("gap-summarised", &|t| {
        let lo = t["segments"][1]["lo"].as_f64().unwrap();
        t["segments"][1]["lo"] = Value::from(lo.next_up());
        let end = t["range"][1].clone();
        let start = t["range"][0].clone();
        t["coverage"]["certified"] = serde_json::json!([[start, lo], [lo.next_up(), end]]);
        t["coverage"]["admissible"] = t["coverage"]["certified"].clone();
    });
    assert_eq!(gap_summarised, 1, "a gap with a fraction of 1");
    // A summary count changed.
    let recounted = tamper("recounted", &|t| {
        t["segments_certified"] = Value::from(t["segments_certified"].as_u64().unwrap() + 1);
    });
    assert_eq!(
        recounted, 1,
        "a segment count that does not follow from the segments"
    );
    // A claimed normal force the recomputation does not give.
    let force = tamper("force", &|t| {
        t["segments"][0]["normal_force_min"] = serde_json::json!([5.0, 6.0]);
    });
    assert_eq!(force, 1, "a normal force enclosure that is not recomputed");
    // An unknown field is refused as malformed.
    let unknown = tamper("unknown", &|t| {
        t["segments"][0]["proved_by"] = Value::from("hand");
    });
    assert_eq!(unknown, 2, "an unknown field");
    // A narrower range than the one asked for, with the fraction still 1.
    let narrowed = tamper("narrowed", &|t| {
        let s = t["segments"].as_array_mut().unwrap();
        let last = s.pop().unwrap();
        t["range"][1] = last["lo"].clone();
        t["full_range"][1] = last["lo"].clone();
    });
    assert_eq!(narrowed, 1, "a narrowed range");
    // A claimed lift-off enclosure that the recomputation does not fit in.
    let lift = tamper("lift", &|t| {
        let l = &mut t["segments"][0]["lift_off_acceleration"];
        let (a, b) = (l[0].as_f64().unwrap(), l[1].as_f64().unwrap());
        l[0] = Value::from(a + 0.25 * (b - a));
    });
    assert_eq!(lift, 1, "a narrowed lift-off claim");
    // Malformed: a segment without its outcome.
    let malformed = tamper("malformed", &|t| {
        t["segments"][0].as_object_mut().unwrap().remove("outcome");
    });
    assert_eq!(malformed, 2, "a malformed document");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn shards_merge_into_the_whole_range() {
    let d = scratch("shards");
    let (from, to) = ("1.4999997", "1.5000003");
    let mut parts = Vec::new();
    for i in 0..2 {
        let p = d.join(format!("shard{i}.json"));
        let shard = format!("{i}/2");
        let o = continue_spring(from, to, &p, &["--shard", &shard, "--threads", "1"]);
        assert_eq!(o.status.code(), Some(0), "shard {i}: {}", text(&o));
        let doc = read(&p);
        assert_eq!(doc["shard"], serde_json::json!([i, 2]));
        parts.push(p.display().to_string());
    }
    let merged = d.join("merged.json").display().to_string();
    let o = run(&[
        "continue-merge",
        &parts[0],
        &parts[1],
        "-o",
        &merged,
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let m: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(m["certified_fraction"].as_f64(), Some(1.0));
    assert!(m.get("shard").is_none());
    let full = m["full_range"].clone();
    assert_eq!(m["range"], full);
    let o = run(&["verify", &merged]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    // A missing or repeated shard is not a merge.
    assert_eq!(run(&["continue-merge", &parts[0]]).status.code(), Some(2));
    assert_eq!(
        run(&["continue-merge", &parts[0], &parts[0]]).status.code(),
        Some(2)
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// The verdicts `(outcome, admissible, unilateral, clearance)` of the segment holding `k`.
fn verdicts_at(doc: &Value, k: f64) -> Option<(Value, Value, Value, Value)> {
    doc["segments"].as_array().unwrap().iter().find_map(|s| {
        let (lo, hi) = (s["lo"].as_f64().unwrap(), s["hi"].as_f64().unwrap());
        (lo <= k && k <= hi).then(|| {
            (
                s["outcome"].clone(),
                s["admissible"].clone(),
                s["unilateral"].clone(),
                s["clearance"].clone(),
            )
        })
    })
}

/// Issue 11: shards run as separate processes (`xargs -P`, as a lab's scheduler would run a job
/// array), merged, give a document that verifies, with the same coverage and the same verdicts at
/// every parameter value as a single run (the segments themselves differ).
#[test]
fn shards_as_separate_processes_merge_to_the_single_run() {
    let d = scratch("xargs");
    let (from, to) = ("1.4999997", "1.5000003");
    let single = d.join("single.json");
    let o = continue_spring(from, to, &single, &["--threads", "1"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let bin = env!("CARGO_BIN_EXE_walker-prove");
    let script = format!(
        "seq 0 2 | xargs -P 2 -I{{}} '{bin}' continue '{PAPER}' --param spring --from {from} \
         --to {to} --threads 1 --shard {{}}/3 -o '{dir}/shard{{}}.json'",
        dir = d.display()
    );
    let o = Command::new("sh").args(["-c", &script]).output().unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let parts: Vec<String> = (0..3)
        .map(|i| d.join(format!("shard{i}.json")).display().to_string())
        .collect();
    let merged = d.join("merged.json");
    let merged_arg = merged.display().to_string();
    let mut args = vec!["continue-merge"];
    args.extend(parts.iter().map(String::as_str));
    args.extend(["-o", &merged_arg]);
    let o = run(&args);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let o = run(&["verify", &merged_arg]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let (a, b) = (read(&single), read(&merged));
    assert_eq!(a["coverage"], b["coverage"], "the same coverage");
    assert_eq!(a["certified_fraction"], b["certified_fraction"]);
    // Every parameter value: the midpoints of the pieces cut by both documents' segment ends.
    let mut cuts: Vec<f64> = [&a, &b]
        .iter()
        .flat_map(|doc| doc["segments"].as_array().unwrap().iter())
        .flat_map(|s| [s["lo"].as_f64().unwrap(), s["hi"].as_f64().unwrap()])
        .collect();
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    assert!(cuts.len() > 3);
    for w in cuts.windows(2) {
        let k = 0.5 * (w[0] + w[1]);
        assert_eq!(verdicts_at(&a, k), verdicts_at(&b, k), "verdicts at {k}");
        assert!(verdicts_at(&a, k).is_some());
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn the_loss_of_admissibility_is_reported_not_hidden() {
    // Near spring = 3.4 the branch still exists (certified) but the new stance foot would have to
    // be pulled off the ground at lift-off: the paper's condition fails.
    let d = scratch("admissible");
    let p = d.join("c.json");
    let o = continue_spring("3.4", "3.4000002", &p, &["--threads", "1", "--json"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let doc: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(doc["certified_fraction"].as_f64(), Some(0.0));
    let s = &doc["segments"][0];
    assert_eq!(s["outcome"], "certified");
    assert_eq!(
        s["admissible"], "violated",
        "a proved failure, not undecided"
    );
    let lift = s["lift_off_acceleration"].as_array().unwrap();
    assert!(lift[1].as_f64().unwrap() < 0.0, "lift-off {lift:?}");
    assert!(s["reason"].as_str().unwrap().contains("conditions"));
    // And the verdict re-checks.
    let o = run(&["verify", &p.display().to_string()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn unusable_requests_exit_2() {
    let d = scratch("bad");
    let p = d.join("c.json");
    for (from, to, extra, why) in [
        ("1.5", "1.4", vec![], "from ≥ to"),
        ("abc", "1.6", vec![], "not a number"),
        ("-1", "1.5", vec![], "a negative spring"),
        ("1.4", "1.6", vec!["--shard", "2/2"], "shard out of range"),
        ("1.4", "1.6", vec!["--width", "0"], "zero width"),
    ] {
        let o = continue_spring(from, to, &p, &extra);
        assert_eq!(o.status.code(), Some(2), "{why}: {}", text(&o));
    }
    let o = run(&[
        "continue", PAPER, "--param", "nope", "--from", "1", "--to", "2",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o).contains("spring"),
        "the message lists the parameters"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn long_tracking_steps_land_on_the_branch_short_steps_follow() {
    // track_branch takes steps up to 0.1 from the file's spring 1.5; stepping Newton by 0.01
    // from the same start, each from the last root, must reach the same roots at both ends of
    // the branch's certified range.
    let pf = ParamFile::read(PAPER).unwrap();
    let ws = WalkerSeries::new();
    let p64 = pf.params_f64();
    let index = continuation::parameter_index("spring").unwrap();
    let start = continuation::branch_point(&ws, &p64, index, 1.5, pf.guess_f64(), 1e-13).unwrap();
    for (end, steps) in [(0.85, 65), (3.6, 210)] {
        let long = continuation::track_branch(&ws, &p64, index, &start, end, 1e-13).unwrap();
        let mut short = start.clone();
        for k in 1..=steps {
            let kappa = 1.5 + (end - 1.5) * k as f64 / steps as f64;
            short = continuation::branch_point(&ws, &p64, index, kappa, short.root, 1e-13).unwrap();
        }
        assert_eq!(long.kappa, end);
        for i in 0..2 {
            assert!(
                (long.root[i] - short.root[i]).abs() < 1e-10,
                "at spring {end}: {:?} against {:?}",
                long.root,
                short.root
            );
        }
    }
}

#[test]
fn independent_f64_roots_lie_in_the_certified_tube() {
    // The tube claims: for every κ of the segment the gait is at x0 + x′(κ − κ0) + y, y ∈ Y.
    // Newton at parameter values across the segment (from a guess off the tube) must land there.
    let pf = ParamFile::read(PAPER).unwrap();
    let ws = WalkerSeries::new();
    let p64 = pf.params_f64();
    let index = continuation::parameter_index("spring").unwrap();
    let (lo, hi) = (1.5 - 4e-7, 1.5 + 4e-7);
    let centre = 1.5;
    let bp: BranchPoint =
        continuation::branch_point(&ws, &p64, index, centre, pf.guess_f64(), 1e-13).unwrap();
    let seg = continuation::certify_segment(
        &pf.params_interval(),
        index,
        lo,
        hi,
        &bp,
        &walker_prove::flow::enclose::EncloseSettings::default(),
    );
    assert_eq!(seg.outcome, SegmentOutcome::Certified, "{:?}", seg.reason);
    let y = seg.y.unwrap();
    for k in 0..=8 {
        let kappa = lo + (hi - lo) * k as f64 / 8.0;
        let guess = [bp.root[0] + 1e-4, bp.root[1] - 1e-3];
        let r = continuation::branch_point(&ws, &p64, index, kappa, guess, 1e-13).unwrap();
        for (i, yi) in y.iter().enumerate() {
            let off = r.root[i] - (seg.root[i] + seg.tangent[i] * (kappa - seg.centre));
            // The f64 root is accurate to about 1e-13; Y is far wider than that.
            assert!(
                off >= yi[0] - 1e-12 && off <= yi[1] + 1e-12,
                "κ = {kappa}: offset {off:e} ∉ {yi:?}"
            );
        }
    }
    // The same segment shifted off the branch is refused.
    let mut off = bp.clone();
    off.root[1] += 1e-5;
    let refused = continuation::certify_segment(
        &pf.params_interval(),
        index,
        lo,
        hi,
        &off,
        &walker_prove::flow::enclose::EncloseSettings::default(),
    );
    assert_ne!(refused.outcome, SegmentOutcome::Certified);
}

#[test]
fn a_survey_certifies_spots_and_accounts_for_the_gaps() {
    let d = scratch("survey");
    let p = d.join("s.json");
    let o = continue_spring(
        "1.4",
        "1.6",
        &p,
        &["--survey", "3", "--width", "1e-7", "--json"],
    );
    // Spots only: the range is not covered, so the answer is negative (exit 1), not an error.
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let doc: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(doc["survey"].as_u64(), Some(3));
    let segs = doc["segments"].as_array().unwrap();
    let spots: Vec<&Value> = segs
        .iter()
        .filter(|s| s["outcome"] == "certified")
        .collect();
    assert_eq!(spots.len(), 3);
    for s in &spots {
        assert_eq!(s["admissible"], "holds");
        assert_eq!(s["unilateral"], "violated");
    }
    // The gaps tile the rest of the range.
    assert_eq!(segs.len(), 7);
    for w in segs.windows(2) {
        assert_eq!(w[0]["hi"], w[1]["lo"]);
    }
    let fraction = doc["certified_fraction"].as_f64().unwrap();
    assert!((fraction - 3.0 * 1e-7 / 0.2).abs() < 1e-9, "{fraction}");
    let o = run(&["verify", &p.display().to_string()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let _ = std::fs::remove_dir_all(&d);
}

/// Issue 11: lift-off acceleration changes sign twice on the branch. The shipped documents
/// locate each change, proved: certainly negative (inadmissible) on one side, certainly positive
/// on the other, the gait certified (unique in its tube) on every segment between, in an
/// interval at most 1e-6 wide. The segments' claims are re-proved by `certificates.rs` (the
/// boundary segments) and by `.ci/run` (all of them); `verify` prints the same boundaries.
#[test]
fn the_shipped_documents_locate_both_lift_off_sign_changes_to_a_millionth() {
    for (name, before, after, near) in [
        ("1.2479", "violated", "holds", 1.2479456),
        ("3.3363", "holds", "violated", 3.3362975),
    ] {
        let path = format!(
            "{}/proofs/gomes-ruina-2005/certificate-continuation-liftoff-{name}.json",
            env!("CARGO_MANIFEST_DIR")
        );
        let doc: continuation::ContinuationDoc =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        assert!(
            doc.certified_throughout(),
            "{name}: the whole stretch is certified"
        );
        let b: Vec<_> = continuation::verdict_boundaries(&doc.segments)
            .into_iter()
            .filter(|b| b.verdict == "admissible")
            .collect();
        assert_eq!(b.len(), 1, "{name}: one change of admissibility, {b:?}");
        let b = &b[0];
        assert_eq!(
            (b.before.to_string().as_str(), b.after.to_string().as_str()),
            (before, after),
            "{name}"
        );
        assert!(b.width() <= 1e-6, "{name}: width {}", b.width());
        assert!(b.lo < near && near < b.hi, "{name}: [{}, {}]", b.lo, b.hi);
        // The sides: lift-off certainly of one sign up to `lo`, of the other from `hi`.
        for s in &doc.segments {
            let [a, c] = s
                .lift_off_acceleration
                .expect("certified segments carry lift-off");
            if s.hi <= b.lo {
                assert!(
                    if before == "holds" { a > 0.0 } else { c < 0.0 },
                    "{name}: {s:?}"
                );
            } else if s.lo >= b.hi {
                assert!(
                    if after == "holds" { a > 0.0 } else { c < 0.0 },
                    "{name}: {s:?}"
                );
            }
        }
        if name == "3.3363" {
            // Through the binary: the boundary segments re-proved, and the change printed.
            let o = run(&["verify", &path, "--sample", "0", "--seed", "boundaries"]);
            let out = String::from_utf8_lossy(&o.stdout);
            assert_eq!(o.status.code(), Some(0), "{out}");
            let line = format!(
                "admissible changes from holds to violated inside spring ∈ [{:?}, {:?}]",
                b.lo, b.hi
            );
            assert!(out.contains(&line), "{out}");
            // The branch figure marks it.
            let dir = scratch("liftoff-figure");
            let o = run(&["plot", "branch", &path, "-o", dir.to_str().unwrap()]);
            assert_eq!(o.status.code(), Some(0));
            let svg = std::fs::read_to_string(dir.join("branch.svg")).unwrap();
            let mark = format!(
                "admissible changes from holds to violated inside spring ∈ [{:?}, {:?}]",
                b.lo, b.hi
            );
            assert!(svg.contains(&mark), "the figure names the boundary");
        }
    }
}

/// Issue 11: the normal-force boundary. The shipped document proves unilateral contact holds
/// (the minimum normal force over the half step is certainly positive) up to one spring and
/// fails (certainly negative at some time) from the next segment on, the change inside 1e-7.
/// Each segment's enclosure of the minimum is checked against an independent double-precision
/// minimum: the f64 gait at three springs of the segment, its normal force sampled densely over
/// the half step and the smallest sample refined by golden-section search.
#[test]
fn the_normal_force_boundary_is_located_and_its_bounds_hold_against_f64_minima() {
    use walker_prove::models::gomes_ruina as model;
    use walker_prove::studies::search::{self, TaylorControl};
    let path = format!(
        "{}/proofs/gomes-ruina-2005/certificate-continuation-contact-0.97751.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let doc: continuation::ContinuationDoc =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert!(doc.certified_throughout());
    let b: Vec<_> = continuation::verdict_boundaries(&doc.segments)
        .into_iter()
        .filter(|b| b.verdict == "unilateral")
        .collect();
    assert_eq!(b.len(), 1, "{b:?}");
    assert_eq!(
        (b[0].before.to_string(), b[0].after.to_string()),
        ("holds".into(), "violated".into())
    );
    assert!(b[0].width() <= 1e-6, "width {}", b[0].width());

    let pf = ParamFile::read(PAPER).unwrap();
    let ws = WalkerSeries::new();
    let p64 = pf.params_f64();
    let index = continuation::parameter_index("spring").unwrap();
    let ctl = TaylorControl::default();
    // The shipped claims, and the same segments' minima recomputed now at the boundary and on
    // either side of it (so that a change to the code is checked, not only the document).
    type Checked = (f64, f64, f64, [f64; 2], [f64; 2], [f64; 2]);
    let mut checked: Vec<Checked> = doc
        .segments
        .iter()
        .map(|s| {
            let m = s
                .normal_force_min
                .expect("certified segments carry the minimum");
            (s.lo, s.hi, s.centre, s.root, s.tangent, m)
        })
        .collect();
    for s in doc
        .segments
        .iter()
        .filter(|s| s.hi >= b[0].lo - 1.5e-7 && s.lo <= b[0].hi + 1.5e-7)
    {
        let bp = continuation::branch_point(&ws, &p64, index, s.centre, s.root, 1e-14).unwrap();
        let again = continuation::certify_segment(
            &pf.params_interval(),
            index,
            s.lo,
            s.hi,
            &bp,
            &walker_prove::flow::enclose::EncloseSettings::default(),
        );
        assert_eq!(
            again.outcome,
            SegmentOutcome::Certified,
            "{:?}",
            again.reason
        );
        assert_eq!(
            again.unilateral, s.unilateral,
            "segment [{}, {}]",
            s.lo, s.hi
        );
        let m = again.normal_force_min.expect("recomputed minimum");
        checked.push((s.lo, s.hi, bp.kappa, bp.root, bp.tangent, m));
    }
    assert!(checked.len() >= doc.segments.len() + 3);
    for (s_lo, s_hi, centre, root, tangent, [lo, hi]) in checked {
        for kappa in [s_lo, 0.5 * (s_lo + s_hi), s_hi] {
            let guess = [
                root[0] + tangent[0] * (kappa - centre),
                root[1] + tangent[1] * (kappa - centre),
            ];
            let bp = continuation::branch_point(&ws, &p64, index, kappa, guess, 1e-14).unwrap();
            let mut pk = p64.clone();
            pk.spring = kappa;
            let map = search::shooting_map_taylor(&ws, &pk, bp.root, &ctl).unwrap();
            let x0 = model::symmetric_initial_state(bp.root[0], bp.root[1]);
            let traj = search::integrate_for(&ws, &pk, &x0, map.half_period, &ctl).unwrap();
            let force = |t: f64| model::ground_reaction(&pk, &traj.state_at(t))[1];
            let n = 20_000;
            let dt = map.half_period / n as f64;
            let k = (0..=n)
                .min_by(|&a, &b| force(a as f64 * dt).total_cmp(&force(b as f64 * dt)))
                .unwrap();
            // Golden-section search around the smallest sample.
            let (mut a, mut c) = (
                (k as f64 - 1.0).max(0.0) * dt,
                (k as f64 + 1.0).min(n as f64) * dt,
            );
            let g = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..80 {
                let (x1, x2) = (c - g * (c - a), a + g * (c - a));
                if force(x1) < force(x2) {
                    c = x2;
                } else {
                    a = x1;
                }
            }
            let fmin = force(0.5 * (a + c)).min(force(k as f64 * dt));
            // The f64 minimum is accurate to about 1e-12; the enclosure must hold it.
            assert!(
                lo <= fmin + 1e-11 && fmin <= hi + 1e-11,
                "spring {kappa}: f64 minimum {fmin:e} ∉ [{lo:e}, {hi:e}]"
            );
        }
    }
}

/// The refinement behind the normal-force verdict, piece by piece: certify the gait at spring
/// 0.97751345 (where the minimum is about 1e-7 above 0, and the steps' own enclosures reach
/// −0.19), then check every final piece's lower bound against the force along the double-
/// precision trajectory from the certified box's centre, sampled within the piece.
#[test]
fn every_refined_normal_force_piece_bounds_the_force_along_an_independent_trajectory() {
    use walker_prove::models::gomes_ruina as model;
    use walker_prove::prove::certify::{self, BoxPolicy, Verdict};
    use walker_prove::studies::search::{self, TaylorControl};
    let text = std::fs::read_to_string(PAPER).unwrap();
    // The guess from the shipped boundary document's tube at this spring.
    let doc: continuation::ContinuationDoc = serde_json::from_str(
        &std::fs::read_to_string(format!(
            "{}/proofs/gomes-ruina-2005/certificate-continuation-contact-0.97751.json",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap(),
    )
    .unwrap();
    let kappa = 0.97751345;
    let s = &doc.segments[4];
    assert!(s.lo <= kappa && kappa <= s.hi);
    let g = |i: usize| s.root[i] + s.tangent[i] * (kappa - s.centre);
    let changed = text
        .replace("spring = 1.5 ", "spring = 0.97751345 ")
        .replace(
            "half_phi = 0.716749728386",
            &format!("half_phi = {:?}", g(0)),
        )
        .replace(
            "torso_rate = -7.43120601953",
            &format!("torso_rate = {:?}", g(1)),
        );
    assert!(changed.contains("spring = 0.97751345") && !changed.contains("0.716749728386"));
    let pf = ParamFile::parse("near the contact boundary", &changed).unwrap();
    let run = certify::certify(
        &pf,
        &certify::settings_from(&pf),
        &BoxPolicy::default(),
        &mut |_, _| {},
    )
    .unwrap();
    assert_eq!(
        run.conditions.unilateral,
        Verdict::Holds,
        "the refinement decides"
    );
    let pieces = run.box_enclosure.normal_force_pieces(&pf.params_interval());
    assert!(pieces.len() >= 10, "{} pieces", pieces.len());
    let ws = WalkerSeries::new();
    let p64 = pf.params_f64();
    let ctl = TaylorControl::default();
    let map = search::shooting_map_taylor(&ws, &p64, run.m, &ctl).unwrap();
    let x0 = model::symmetric_initial_state(run.m[0], run.m[1]);
    let traj = search::integrate_for(&ws, &p64, &x0, map.half_period, &ctl).unwrap();
    let mut sampled = 0;
    for (t, bound) in &pieces {
        for k in 0..=40 {
            let time = t.inf() + (t.sup() - t.inf()) * k as f64 / 40.0;
            if time > map.half_period {
                continue;
            }
            let force = model::ground_reaction(&p64, &traj.state_at(time))[1];
            assert!(
                force >= bound - 1e-9,
                "N({time}) = {force:e} below the piece's bound {bound:e} on {t}"
            );
            sampled += 1;
        }
    }
    assert!(sampled > 400, "{sampled} samples");
}

/// The paper's file, its f64 branch tracked from spring 1.5 to 1.3, and the spring's index.
fn branch_at_1_3() -> (ParamFile, BranchPoint, usize) {
    let pf = ParamFile::read(PAPER).unwrap();
    let ws = WalkerSeries::new();
    let p64 = pf.params_f64();
    let index = continuation::parameter_index("spring").unwrap();
    let start = continuation::branch_point(&ws, &p64, index, 1.5, pf.guess_f64(), 1e-13).unwrap();
    let bp = continuation::track_branch(&ws, &p64, index, &start, 1.3, 1e-13).unwrap();
    (pf, bp, index)
}

/// The interval parameters of the segment `1.3 ± half_width` and its parameter direction.
fn segment_around_1_3(
    pf: &ParamFile,
    index: usize,
    half_width: f64,
) -> (
    walker_prove::models::gomes_ruina::Params<walker_prove::arith::interval::Interval>,
    walker_prove::flow::enclose::ParameterDirection,
) {
    use walker_prove::arith::interval::Interval as I;
    let mut a = pf.params_interval().to_array();
    a[index] = I::new(1.3 - half_width, 1.3 + half_width).unwrap();
    let sp = walker_prove::models::gomes_ruina::Params::from_array(a);
    let dir = walker_prove::flow::enclose::ParameterDirection::new(&sp, index, 1.3).unwrap();
    (sp, dir)
}

/// The tube's enclosures against independent f64 evaluations at spring 1.3.
/// - On a thin tube of width 4e-5, where `G(0, κ)` is a parabola in `κ − κ0` (the tube
///   follows the branch's tangent) and its enclosure is within a few times the parabola's
///   height, `G(0, κ)` and `DH(0, κ)` must contain the f64 `H` and `DH` on the tube's centre
///   line.
/// - On a segment of width 2.4e-4 (about the widths continuation now takes there; before the
///   crossing was enclosed to second order in the parameter and DH projected before the
///   Jacobian's widths enter, segments there stopped near 1.9e-4), `DH` over the tube with an
///   offset box `Y` must contain the f64 `DH` at the centre and corners of `Y`, and the segment
///   certifies (`K(Y) ⊂ int Y`).
#[test]
fn wide_tubes_hold_the_f64_map_and_jacobian_and_certify() {
    use walker_prove::arith::interval::Interval as I;
    use walker_prove::flow::enclose::{FlowEncloser, LohnerSet};
    use walker_prove::models::gomes_ruina::{self as model, Params};
    use walker_prove::prove::continuation::EMBEDDING;
    use walker_prove::studies::search::{self, TaylorControl};
    let (pf, bp, index) = branch_at_1_3();
    let (ws, p64) = (WalkerSeries::new(), pf.params_f64());
    let settings = continuation::segment_settings();
    let t = bp.tangent;
    let ctl = TaylorControl::default();
    let inside = |what: &str, e: I, v: f64, slack: f64| {
        assert!(
            e.inf() - slack <= v && v <= e.sup() + slack,
            "{what} = {v} outside {e}"
        );
    };
    for (half_width, r) in [(2e-5, [0.0, 0.0]), (1.2e-4, [2e-7, 2.5e-6])] {
        let (lo, hi) = (1.3 - half_width, 1.3 + half_width);
        let (sp, dir) = segment_around_1_3(&pf, index, half_width);
        let offset = dir.offset;
        let enc = FlowEncloser::new(&sp, settings.clone()).with_parameter(dir);
        let y = [I::new(-r[0], r[0]).unwrap(), I::new(-r[1], r[1]).unwrap()];
        let x = model::symmetric_initial_state(
            I::point(bp.root[0]) + y[0],
            I::point(bp.root[1]) + y[1],
        );
        let set = LohnerSet::from_box_along(&x, [t[0], -t[0], 0.0, 0.0, 0.0, t[1]], offset);
        let e = enc.enclose_set(set, &EMBEDDING, true, |_| {}).unwrap();
        let dh = e.dh.unwrap();
        let mut pk = p64.to_array();
        for k in 0..=16 {
            let kappa = lo + (hi - lo) * k as f64 / 16.0;
            pk[index] = kappa;
            let p = Params::from_array(pk);
            let d = kappa - 1.3;
            let line = [bp.root[0] + t[0] * d, bp.root[1] + t[1] * d];
            let corners: &[(f64, f64)] = if r[0] == 0.0 {
                &[(0.0, 0.0)]
            } else {
                &[
                    (0.0, 0.0),
                    (1.0, 1.0),
                    (1.0, -1.0),
                    (-1.0, 1.0),
                    (-1.0, -1.0),
                ]
            };
            for &(s0, s1) in corners {
                let x = [line[0] + s0 * r[0], line[1] + s1 * r[1]];
                let f = search::shooting_map_taylor(&ws, &p, x, &ctl).unwrap();
                for (i, row) in dh.iter().enumerate() {
                    if r[0] == 0.0 {
                        inside(&format!("H[{i}] at κ = {kappa}"), e.h[i], f.h[i], 1e-13);
                    }
                    for (j, &e) in row.iter().enumerate() {
                        let what = format!("DH[{i}][{j}] at κ = {kappa}, y = ({s0}, {s1})");
                        inside(&what, e, f.dh.unwrap()[i][j], 1e-9);
                    }
                }
            }
        }
    }
    let (lo, hi) = (1.3 - 1.2e-4, 1.3 + 1.2e-4);
    let seg = continuation::certify_segment(&pf.params_interval(), index, lo, hi, &bp, &settings);
    assert_eq!(seg.outcome, SegmentOutcome::Certified, "{:?}", seg.reason);
}

/// The thin tube carried through a segment's C¹ run ([`LohnerSet::inner`]) encloses `G(0, κ)`
/// as its own run does: the two enclosures meet, the carried one is at most a quarter wider, it
/// is far narrower than `H` over the whole tube, and it holds the f64 map along the thin tube.
#[test]
fn the_thin_tube_carried_in_the_c1_run_encloses_g0_as_its_own_run_does() {
    use walker_prove::arith::interval::Interval as I;
    use walker_prove::flow::enclose::{FlowEncloser, LohnerSet};
    use walker_prove::models::gomes_ruina::{self as model, Params};
    use walker_prove::prove::continuation::EMBEDDING;
    use walker_prove::studies::search::{self, TaylorControl};
    let (pf, bp, index) = branch_at_1_3();
    let (ws, p64) = (WalkerSeries::new(), pf.params_f64());
    let settings = continuation::segment_settings();
    let t = bp.tangent;
    let (lo, hi) = (1.3 - 1.2e-4, 1.3 + 1.2e-4);
    let (sp, dir) = segment_around_1_3(&pf, index, 1.2e-4);
    let offset = dir.offset;
    let enc = FlowEncloser::new(&sp, settings).with_parameter(dir);
    let bk = [t[0], -t[0], 0.0, 0.0, 0.0, t[1]];
    let r = [2e-7, 2.5e-6];
    let tube = model::symmetric_initial_state(
        I::point(bp.root[0]) + I::new(-r[0], r[0]).unwrap(),
        I::point(bp.root[1]) + I::new(-r[1], r[1]).unwrap(),
    );
    let thin = model::symmetric_initial_state(I::point(bp.root[0]), I::point(bp.root[1]));
    let carried = LohnerSet::from_box_along(&tube, bk, offset).with_inner(&thin);
    let e = enc.enclose_set(carried, &EMBEDDING, true, |_| {}).unwrap();
    let g0 = e.inner_h.expect("H over the inner set");
    let own = enc
        .enclose_set(
            LohnerSet::from_box_along(&thin, bk, offset),
            &EMBEDDING,
            false,
            |_| {},
        )
        .unwrap()
        .h;
    for i in 0..2 {
        assert!(
            g0[i].intersect(own[i]).is_some(),
            "G0[{i}]: {} and {}",
            g0[i],
            own[i]
        );
        assert!(
            g0[i].wid() <= 1.25 * own[i].wid(),
            "G0[{i}] carried {:e} against its own run's {:e}",
            g0[i].wid(),
            own[i].wid()
        );
        assert!(
            g0[i].wid() < 0.1 * e.h[i].wid(),
            "G0[{i}] {:e} is not narrower than H over the tube {:e}",
            g0[i].wid(),
            e.h[i].wid()
        );
    }
    let mut pk = p64.to_array();
    for k in 0..=16 {
        let kappa = lo + (hi - lo) * k as f64 / 16.0;
        pk[index] = kappa;
        let d = kappa - 1.3;
        let x = [bp.root[0] + t[0] * d, bp.root[1] + t[1] * d];
        let f =
            search::shooting_map_taylor(&ws, &Params::from_array(pk), x, &TaylorControl::default())
                .unwrap();
        for (i, (g, h)) in g0.iter().zip(f.h).enumerate() {
            assert!(
                g.inf() - 1e-13 <= h && h <= g.sup() + 1e-13,
                "H[{i}] at κ = {kappa}: {h} outside {g}"
            );
        }
    }
}

/// `Y` guessed for a segment only steers: a guess far too small is rebuilt from the run's own
/// `G(0, κ)`, and one far too wide (no a-priori enclosure, or no contraction) falls back to
/// the thin tube's own run; the segment certifies either way, with the same `Y` as without a
/// guess when the guess was unusable.
#[test]
fn a_wrong_guess_at_y_only_costs_runs() {
    let (pf, bp, index) = branch_at_1_3();
    let settings = continuation::segment_settings();
    let params = pf.params_interval();
    let (lo, hi) = (1.3 - 5e-5, 1.3 + 5e-5);
    let (plain, steering) =
        continuation::certify_segment_near(&params, index, lo, hi, &bp, &settings, None);
    assert_eq!(
        plain.outcome,
        SegmentOutcome::Certified,
        "{:?}",
        plain.reason
    );
    let needed = steering.needed.expect("G(0, κ) was enclosed");
    for guess in [[1e-15, 1e-15], [0.05, 0.5], [1e-4, 1e-3]] {
        let (seg, again) =
            continuation::certify_segment_near(&params, index, lo, hi, &bp, &settings, Some(guess));
        assert_eq!(
            seg.outcome,
            SegmentOutcome::Certified,
            "guess {guess:?}: {:?}",
            seg.reason
        );
        let rebuilt = again.needed.expect("G(0, κ) was enclosed");
        for i in 0..2 {
            assert!(
                (rebuilt[i] - needed[i]).abs() <= 0.25 * needed[i],
                "guess {guess:?}: 2|C·G0| {rebuilt:?} against {needed:?}"
            );
        }
    }
}

/// Issue 11, section 2: the whole branch in one document. It certifies spring ∈ [0.85, 3.6]
/// throughout (a unique gait in its tube for every spring) and locates each verdict change
/// inside 1e-6: admissibility twice (violated → holds near 1.2479456, holds → violated near
/// 3.3362975) and unilateral contact once (holds → violated near 0.977513). So, from its claims
/// (which `verify` re-proves: every boundary segment in the tests and CI, all of them with
/// `--full`): the paper's conditions hold for every spring in [K1⁺, K2⁻] and the ground must
/// pull there, and they fail, proved, on [0.85, K1⁻] and [K2⁺, 3.6].
#[test]
fn the_whole_branch_is_certified_and_its_admissible_range_located() {
    use walker_prove::prove::certify::Verdict;
    let path = format!(
        "{}/proofs/gomes-ruina-2005/certificate-continuation-branch.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let doc: continuation::ContinuationDoc =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!((doc.from.as_str(), doc.to.as_str()), ("0.85", "3.6"));
    assert!(doc.certified_throughout(), "certified over the whole range");
    let b = continuation::verdict_boundaries(&doc.segments);
    let of = |v: &str| -> Vec<_> { b.iter().filter(|x| x.verdict == v).collect() };
    let (adm, uni) = (of("admissible"), of("unilateral"));
    assert_eq!(adm.len(), 2, "{adm:?}");
    assert_eq!(uni.len(), 1, "{uni:?}");
    for (x, before, after, near) in [
        (adm[0], Verdict::Violated, Verdict::Holds, 1.2479456),
        (adm[1], Verdict::Holds, Verdict::Violated, 3.3362975),
        (uni[0], Verdict::Holds, Verdict::Violated, 0.977513),
    ] {
        assert_eq!((x.before, x.after), (before, after), "{x:?}");
        assert!(x.width() <= 1e-6, "{x:?}: width {}", x.width());
        assert!((x.lo - near).abs() < 2e-6, "{x:?}");
    }
    let (k1, k2) = (adm[0], adm[1]);
    for s in &doc.segments {
        if s.hi <= k1.lo || s.lo >= k2.hi {
            assert_eq!(s.admissible, Some(Verdict::Violated), "{s:?}");
        } else if s.lo >= k1.hi && s.hi <= k2.lo {
            assert_eq!(s.admissible, Some(Verdict::Holds), "{s:?}");
            assert_eq!(
                s.unilateral,
                Some(Verdict::Violated),
                "the ground must pull: {s:?}"
            );
        }
    }
}
