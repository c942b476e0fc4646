//! The parsers under generated and mutated inputs (issue 10): the parameter file, the theorem's
//! region file, the gait certificate and the continuation document. In-process, at least 10⁵
//! inputs in all: never a panic, never a hang (each parse is timed), and a refused input gets a
//! message that names the place (a line, a key, a field). A mutant that is still valid may be
//! accepted: it is then a valid input.

use std::path::Path;
use std::time::{Duration, Instant};
use walker_prove::models::gomes_ruina::params::ParamFile;
use walker_prove::prove::certificate::Certificate;
use walker_prove::prove::continuation::ContinuationDoc;
use walker_prove::prove::theorem::Region;

/// splitmix64: a small deterministic generator (the same inputs every run).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const NASTY: &[&str] = &[
    "1e999999",
    "-1e-999999",
    "99999999999999999999999999999999999999999999999999999999999999999999",
    "0x1p3",
    "nan",
    "inf",
    "-0",
    "3e-324",
    "[1, 2, 3]",
    "[2, 1]",
    "\"text\"",
    "{ a = 1 }",
    "true",
    "1_000_000",
    "1e308",
    "-1.7976931348623157e308",
    "",
    "[",
    "]",
    "\"",
    "=",
    "# comment",
    "\u{0}",
    "é",
];

/// One mutant of `text`: truncated, bit-flipped, a line deleted or duplicated (duplicate
/// keys), a value replaced by a nasty one, or a few of these at once.
fn mutate(rng: &mut Rng, text: &str) -> String {
    let mut s: Vec<u8> = text.as_bytes().to_vec();
    for _ in 0..1 + rng.below(3) {
        match rng.below(7) {
            0 => {
                let n = rng.below(s.len() + 1);
                s.truncate(n);
            }
            1 if !s.is_empty() => {
                let i = rng.below(s.len());
                s[i] ^= 1 << rng.below(8);
            }
            2 | 3 => {
                let t = String::from_utf8_lossy(&s).into_owned();
                let mut lines: Vec<String> = t.lines().map(str::to_string).collect();
                if !lines.is_empty() {
                    let i = rng.below(lines.len());
                    if rng.below(2) == 0 {
                        lines.remove(i);
                    } else {
                        let l = lines[i].clone();
                        lines.insert(rng.below(lines.len() + 1), l);
                    }
                }
                s = (lines.join("\n") + "\n").into_bytes();
            }
            _ => {
                // Replace the value after some `=` or `:` with a nasty token.
                let t = String::from_utf8_lossy(&s).into_owned();
                let marks: Vec<usize> = t
                    .char_indices()
                    .filter(|(_, c)| *c == '=' || *c == ':')
                    .map(|(i, _)| i)
                    .collect();
                if let Some(&at) = marks.get(rng.below(marks.len())) {
                    let end = t[at..].find(['\n', ',']).map_or(t.len(), |k| at + k);
                    let nasty = NASTY[rng.below(NASTY.len())];
                    s = format!("{} {nasty}{}", &t[..=at], &t[end..]).into_bytes();
                }
            }
        }
    }
    String::from_utf8_lossy(&s).into_owned()
}

/// Whether a message names a place: a line, a key or a field.
fn names_a_place(message: &str) -> bool {
    ["line", "`", "field", "section", "column"]
        .iter()
        .any(|p| message.contains(p))
}

struct Stats {
    inputs: usize,
    accepted: usize,
    refused: usize,
    slowest: Duration,
}

/// Parse `n` mutants of `base` with `parse` (which returns the error message of a refusal).
fn fuzz(
    name: &str,
    base: &str,
    n: usize,
    seed: u64,
    parse: impl Fn(&str) -> Option<String>,
) -> Stats {
    let mut rng = Rng(seed);
    let mut st = Stats {
        inputs: 0,
        accepted: 0,
        refused: 0,
        slowest: Duration::ZERO,
    };
    for _ in 0..n {
        let input = mutate(&mut rng, base);
        let start = Instant::now();
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| parse(&input)));
        st.slowest = st.slowest.max(start.elapsed());
        st.inputs += 1;
        match outcome {
            Err(_) => panic!("{name}: the parser panicked on {input:?}"),
            Ok(None) => st.accepted += 1,
            Ok(Some(message)) => {
                st.refused += 1;
                assert!(
                    names_a_place(&message),
                    "{name}: the message does not name a place: {message:?} (input {input:?})"
                );
            }
        }
    }
    assert!(
        st.slowest < Duration::from_secs(1),
        "{name}: one parse took {:?}",
        st.slowest
    );
    eprintln!(
        "{name}: {} inputs, {} accepted, {} refused, slowest {:?}",
        st.inputs, st.accepted, st.refused, st.slowest
    );
    st
}

fn shipped(path: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("proofs")
            .join(path),
    )
    .unwrap()
}

#[test]
fn parsers_survive_mutated_inputs() {
    let params = shipped("gomes-ruina-2005/params.toml");
    let region = shipped("pull-at-liftoff/region.toml");
    let cert = shipped("gomes-ruina-2005/certificate.json");
    let survey = shipped("gomes-ruina-2005/certificate-survey-spring.json");
    // A few segments of the survey keep each continuation parse short.
    let mut doc: serde_json::Value = serde_json::from_str(&survey).unwrap();
    doc["segments"].as_array_mut().unwrap().truncate(4);
    let small_doc = serde_json::to_string_pretty(&doc).unwrap();
    let total: usize = [
        fuzz("params.toml", &params, 50_000, 1, |t| {
            ParamFile::parse("fuzz.toml", t)
                .err()
                .map(|e| e.to_string())
        }),
        fuzz("region.toml", &region, 20_000, 2, |t| {
            Region::parse("fuzz.toml", t).err().map(|e| e.to_string())
        }),
        fuzz("certificate.json", &cert, 20_000, 3, |t| {
            Certificate::parse("fuzz.json", t)
                .err()
                .map(|e| e.to_string())
        }),
        fuzz("continuation.json", &small_doc, 10_000, 4, |t| {
            ContinuationDoc::parse(t).err()
        }),
    ]
    .iter()
    .map(|s| s.inputs)
    .sum();
    assert!(total >= 100_000);
}
