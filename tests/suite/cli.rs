//! The command line through the real binary: exit codes (0 success, 1 negative answer, 2 bad
//! input), messages naming the key and the line, and well-formed outputs.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const PAPER: &str = include_str!("../../proofs/gomes-ruina-2005/params.toml");

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_walker-prove"))
}

/// A fresh scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("walker-prove-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("the binary runs")
}

/// A minimal XML check: every element opened is closed, in order, and the text ends there.
fn assert_well_formed(svg: &str) {
    let mut stack: Vec<String> = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find('<') {
        let j = rest[i..].find('>').expect("an unclosed tag") + i;
        let tag = &rest[i + 1..j];
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(stack.pop().as_deref(), Some(name), "mismatched </{name}>");
        } else if !tag.ends_with('/') && !tag.starts_with('?') && !tag.starts_with('!') {
            stack.push(tag.split_whitespace().next().unwrap_or("").to_string());
        }
        rest = &rest[j + 1..];
    }
    assert!(stack.is_empty(), "unclosed elements {stack:?}");
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The 1-based line of the first line of `text` starting with `prefix`.
fn line_of(text: &str, prefix: &str) -> usize {
    text.lines()
        .position(|l| l.starts_with(prefix))
        .expect("line present")
        + 1
}

/// Replace the line starting with `key =` by `new`.
fn replace_line(key: &str, new: &str) -> String {
    PAPER
        .lines()
        .map(|l| {
            if l.starts_with(&format!("{key} =")) {
                new.to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

#[test]
fn bad_values_exit_2_naming_key_and_line() {
    let d = scratch("bad-values");
    let cases: &[(&str, &str, &str)] = &[
        ("leg_mass", "leg_mass = 0", "model.leg_mass"),
        ("torso_mass", "torso_mass = -0.7", "model.torso_mass"),
        ("leg_length", "leg_length = 0", "model.leg_length"),
        ("torso_length", "torso_length = -1", "model.torso_length"),
        ("leg_inertia", "leg_inertia = 0", "model.leg_inertia"),
        (
            "torso_inertia",
            "torso_inertia = -0.0196",
            "model.torso_inertia",
        ),
        ("gravity", "gravity = 0.0", "model.gravity"),
        ("gravity", "gravity = -1", "model.gravity"),
        ("spring", "spring = -1.5", "model.spring"),
        ("leg_com", "leg_com = 1.5", "model.leg_com"),
        ("leg_com", "leg_com = -0.1", "model.leg_com"),
        ("torso_com", "torso_com = 0.7", "model.torso_com"),
        ("torso_mass", "torso_mass = inf", "model.torso_mass"),
        ("torso_mass", "torso_mass = -inf", "model.torso_mass"),
        ("spring", "spring = nan", "model.spring"),
        ("torso_mass", "torso_mass = \"0.7\"", "model.torso_mass"),
        ("torso_mass", "torso_mass = true", "model.torso_mass"),
        ("leg_com", "leg_com = 1979-05-27", "model.leg_com"),
        ("half_phi", "half_phi = \"0.7\"", "guess.half_phi"),
        ("torso_rate", "torso_rate = nan", "guess.torso_rate"),
    ];
    for (i, (key, new, name)) in cases.iter().enumerate() {
        let text = replace_line(key, new);
        let line = line_of(&text, new);
        let f = write(&d, &format!("case{i}.toml"), &text);
        let o = run(&["search", &f]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "`{new}`: {e}");
        assert!(
            e.contains(name),
            "`{new}`: message does not name {name}: {e}"
        );
        assert!(
            e.contains(&format!("line {line}")),
            "`{new}`: message does not name line {line}: {e}"
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn unknown_and_missing_keys_exit_2() {
    let d = scratch("keys");
    let text = PAPER.replace("spring = 1.5", "spring = 1.5\nspirng = 2");
    let f = write(&d, "unknown.toml", &text);
    let o = run(&["search", &f]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("model.spirng") && e.contains(&format!("line {}", line_of(&text, "spirng"))),
        "{e}"
    );

    let text = format!("{PAPER}\n[extra]\nx = 1\n");
    let f = write(&d, "section.toml", &text);
    let o = run(&["search", &f]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("extra") && e.contains(&format!("line {}", line_of(&text, "[extra]"))),
        "{e}"
    );

    for key in ["leg_inertia", "torso_com", "spring", "half_phi"] {
        let text: String = PAPER
            .lines()
            .filter(|l| !l.starts_with(&format!("{key} =")))
            .map(|l| format!("{l}\n"))
            .collect();
        let f = write(&d, &format!("missing-{key}.toml"), &text);
        let o = run(&["search", &f]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{e}");
        assert!(e.contains("missing") && e.contains(key), "{e}");
    }
    let text = PAPER.split("[guess]").next().unwrap();
    let f = write(&d, "no-guess.toml", text);
    let o = run(&["search", &f]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("guess"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn malformed_and_unreadable_files_exit_2() {
    let d = scratch("files");
    let text = PAPER.replace("torso_mass = 0.7", "torso_mass = = 0.7");
    let f = write(&d, "malformed.toml", &text);
    let o = run(&["search", &f]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("malformed") && e.contains(&format!("line {}", line_of(&text, "torso_mass"))),
        "{e}"
    );

    let missing = d.join("does-not-exist.toml").display().to_string();
    let o = run(&["search", &missing]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("cannot read"), "{}", stderr(&o));

    let o = run(&["search", &d.display().to_string()]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "a directory is not a parameter file"
    );

    let f = write(&d, "binary.toml", "\u{0}\u{1}garbage = [");
    assert_eq!(run(&["search", &f]).status.code(), Some(2));

    // The other subcommands refuse bad input the same way.
    for sub in [&["simulate"][..], &["convergence"], &["plot", "gait"]] {
        let mut args: Vec<&str> = sub.to_vec();
        args.push(&missing);
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{sub:?}: {}", stderr(&o));
    }
    assert_eq!(run(&["search"]).status.code(), Some(2), "missing argument");
    assert_eq!(run(&["no-such-command"]).status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn search_on_the_paper_exits_0_with_json() {
    let o = run(&[
        "search",
        "--json",
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/proofs/gomes-ruina-2005/params.toml"
        ),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
    let root = v["root"].as_array().expect("root");
    assert_eq!(root.len(), 2);
    assert!((root[0].as_f64().unwrap() - 0.716_749_728_386).abs() < 1e-12);
    assert!((root[1].as_f64().unwrap() + 7.431_206_019_53).abs() < 1e-11);
    let res = v["residual"].as_array().expect("residual");
    assert!(res.len() == 2 && res.iter().all(|r| r.as_f64().unwrap().abs() < 1e-12));
    assert!((v["half_period"].as_f64().unwrap() - 1.310_537_355_072_3).abs() < 1e-10);
    assert!(v["lift_off_acceleration"].as_f64().unwrap() > 0.0);
    assert_eq!(v["ground_must_pull"], serde_json::Value::Bool(true));
}

#[test]
fn search_rk4_exits_0() {
    let o = run(&[
        "search",
        "--json",
        "--method",
        "rk4",
        "--step",
        "1e-3",
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/proofs/gomes-ruina-2005/params.toml"
        ),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["method"], "rk4");
    assert!((v["root"][0].as_f64().unwrap() - 0.716_749_728_386_294).abs() < 1e-8);
    let o = run(&[
        "search",
        "--method",
        "rk4",
        "--step",
        "-1",
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/proofs/gomes-ruina-2005/params.toml"
        ),
    ]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn no_root_exits_1_with_the_reason() {
    let d = scratch("negative");
    // From an upright, nearly closed stance with a still torso the walker falls backwards:
    // θ1 never comes down to 0.
    let text = replace_line("half_phi", "half_phi = 0.05")
        .replace("torso_rate = -7.43120601953", "torso_rate = 0");
    let f = write(&d, "never.toml", &text);
    let o = run(&["search", &f]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("never reached"), "{}", stderr(&o));
    let o = run(&["search", "--json", &f]);
    assert_eq!(o.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["converged"], serde_json::Value::Bool(false));

    // A tolerance below the map's accuracy: Newton cannot converge.
    let text = format!("{PAPER}\n[search]\ntolerance = 1e-30\nmax_iterations = 4\n");
    let f = write(&d, "tight.toml", &text);
    let o = run(&["search", &f]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("did not converge"), "{}", stderr(&o));

    // simulate reports the same negative answer when it cannot find the section by itself.
    let o = run(&[
        "simulate",
        &write(
            &d,
            "never2.toml",
            &replace_line("half_phi", "half_phi = 0.05")
                .replace("torso_rate = -7.43120601953", "torso_rate = 0"),
        ),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn simulate_csv_and_json_are_well_formed() {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/proofs/gomes-ruina-2005/params.toml"
    );
    let o = run(&["simulate", file, "--format", "csv", "--samples", "50"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for col in [
        "t",
        "theta1",
        "theta2",
        "theta3",
        "theta1_rate",
        "energy",
        "swing_foot_height",
        "ground_fy",
    ] {
        assert!(header.contains(&col), "missing column {col}: {header:?}");
    }
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse::<f64>().expect("a number"))
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), 50);
    assert!(rows
        .iter()
        .all(|r| r.len() == header.len() && r.iter().all(|v| v.is_finite())));
    let ie = header.iter().position(|c| *c == "energy").unwrap();
    assert!(rows.iter().all(|r| (r[ie] - rows[0][ie]).abs() < 1e-11));
    assert!(
        (rows[49][0] - 2.0 * 1.310_537_355_072_3).abs() < 1e-6,
        "full step by default"
    );

    let o = run(&[
        "simulate",
        file,
        "--format",
        "json",
        "--samples",
        "20",
        "--half-phi",
        "0.7",
        "--torso-rate",
        "-7.4",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    assert_eq!(v["half_phi"].as_f64(), Some(0.7));
    let cols = v["samples"].as_object().expect("columns");
    for (name, c) in cols {
        let c = c.as_array().unwrap_or_else(|| panic!("{name}"));
        assert_eq!(c.len(), 20, "{name}");
        assert!(
            c.iter().all(|x| x.as_f64().is_some_and(f64::is_finite)),
            "{name}"
        );
    }
    assert_eq!(
        run(&["simulate", file, "--samples", "1"]).status.code(),
        Some(2)
    );
    assert_eq!(
        run(&["simulate", file, "--duration", "-1"]).status.code(),
        Some(2)
    );
    assert_eq!(
        run(&["simulate", file, "--format", "xml"]).status.code(),
        Some(2)
    );
}

#[test]
fn convergence_and_plot_write_svg_and_csv() {
    let d = scratch("figures");
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/proofs/gomes-ruina-2005/params.toml"
    );
    let out = d.join("conv").display().to_string();
    let o = run(&[
        "convergence",
        file,
        "-o",
        &out,
        "--log10-h-max",
        "-1.4",
        "--log10-h-min",
        "-3",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("slope"), "{stdout}");
    let csv = std::fs::read_to_string(d.join("conv/convergence.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 9);
    let svg = std::fs::read_to_string(d.join("conv/convergence.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert!(svg.contains("<text") && svg.contains("slope 4") && svg.contains("log10 h"));
    let o = run(&[
        "convergence",
        file,
        "-o",
        &out,
        "--log10-h-max",
        "-3",
        "--log10-h-min",
        "-2",
    ]);
    assert_eq!(o.status.code(), Some(2));

    let out = d.join("plots").display().to_string();
    let o = run(&["plot", "gait", file, "-o", &out]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for name in ["gait.svg", "gait-series.svg"] {
        let svg = std::fs::read_to_string(d.join("plots").join(name)).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{name}"
        );
        assert!(svg.contains("<text") && svg.contains("<polyline"), "{name}");
    }
    // The animated walk: well formed, with the animated parts, continuous across the steps.
    let o = run(&["plot", "animate", file, "-o", &out, "--steps", "3"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let svg = std::fs::read_to_string(d.join("plots").join("walk.svg")).unwrap();
    assert_well_formed(&svg);
    for id in ["leg-a", "leg-b", "torso", "hip", "stance-foot", "cursor"] {
        assert!(svg.contains(&format!("id=\"{id}\"")), "walk.svg lacks {id}");
    }
    assert_eq!(svg.matches("class=\"footprint\"").count(), 4);
    assert!(svg.contains("repeatCount=\"indefinite\""));
    // The paper's gait pulls on the ground: the stance foot turns red, and the timeline shades it.
    assert!(svg.contains("#e63c3c") && svg.contains("class=\"pull\""));
    let leg_a = &svg[svg.find("id=\"leg-a\"").unwrap()..];
    let x2 = &leg_a[leg_a.find("attributeName=\"x2\"").unwrap()..];
    let list = &x2[x2.find("values=\"").unwrap() + 8..];
    let values: Vec<f64> = list[..list.find('"').unwrap()]
        .split(';')
        .map(|v| v.parse().expect("a number"))
        .collect();
    assert_eq!(values.len(), 3 * 48 + 1);
    let jump = values
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(0.0, f64::max);
    // 48 frames per step: a foot moves at most a few pixels per frame; swapping the legs' roles
    // wrongly at a step boundary would jump by a leg length (160 px).
    assert!(jump < 40.0, "leg A jumps by {jump} px between frames");
    let o = run(&["plot", "animate", file, "-o", &out, "--steps", "0"]);
    assert_eq!(o.status.code(), Some(2));
    // An output directory that cannot be created.
    let blocker = write(&d, "a-file", "x");
    let o = run(&["plot", "gait", file, "-o", &format!("{blocker}/sub")]);
    assert_eq!(o.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_closed_pipe_ends_quietly() {
    // `walker-prove simulate ... | head -1`: the reader goes away; no panic message follows.
    use std::io::Read;
    use std::process::Stdio;
    let d = scratch("pipe");
    let file = write(&d, "p.toml", PAPER);
    let mut child = bin()
        .args(["simulate", &file, "--samples", "20000"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    let mut first = [0u8; 16];
    let mut out = child.stdout.take().unwrap();
    let _ = out.read(&mut first);
    drop(out);
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    let status = child.wait().unwrap();
    assert!(!err.contains("panicked"), "{err}");
    assert_ne!(status.code(), Some(101), "a panic exit");
    let _ = std::fs::remove_dir_all(&d);
}
