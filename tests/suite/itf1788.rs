//! The ITF1788 test vectors for IEEE Std 1788-2015 interval arithmetic (file
//! `libieeep1788_elem.itl` of the ITF1788 suite by Nehmeier, Kiesner and Heimlich, Apache 2.0;
//! vendored unchanged in tests/data/itf1788/ with its LICENSE and NOTICE) run against
//! [`Interval`]: every case of `add`, `sub`, `mul`, `div`, `sqr`, `sqrt`, `sin` and `cos`.
//!
//! Each case gives the tightest IEEE 1788 result. The crate's result must contain it in every
//! case (soundness, no exception), and must equal it except in these documented categories:
//!
//! * **divisor contains 0** — `X / Y` with `0 ∈ Y` is the whole line by design (see the doc
//!   comment of `Div for Interval`: a possibly undefined quotient never takes part in a proof),
//!   where IEEE 1788 gives a half-line, the line or the empty set (for `Y = [0, 0]`).
//! * **empty from non-empty** — the crate never returns the empty set from non-empty arguments
//!   (module doc of src/arith/interval/mod.rs); `sqrt` of an interval of negative numbers is the whole
//!   line where IEEE 1788 gives the empty set.
//! * **sin at a zero endpoint** — for a non-point interval with a bound ±0, e.g. `sin [0, π/2]`,
//!   the crate's bound next to 0 is `∓6·10⁻³²³` (12 subnormal ulps) instead of 0: `sin_cos`
//!   handles only the point `[0, 0]` exactly, and for an endpoint 0 inside a wider interval the
//!   Taylor kernel runs on `r = 0`, whose Lagrange remainder and outward steps (`up`, with its
//!   absolute floor 2⁻¹⁰⁷³) give `sin 0 ∈ [−12·2⁻¹⁰⁷⁴, 12·2⁻¹⁰⁷⁴]`. Sound, and negligible in
//!   absolute terms, but not tight (12 cases, all in `minimal_sin_test`); reported, not fixed here.
//! * **sin/cos within [`TRIG_ULPS`] ulps** — tolerated but, as the counts show, not needed: every
//!   other sin/cos case of the file is tight.
//! * **sin/cos beyond the reduction range** — `[−1, 1]` for arguments beyond `SIN_COS_MAX_ARG`
//!   (3·10⁶); the file has no such bounded case.
//!
//! Decorated cases (`…_dec_test`) are run for their bare intervals, decorations ignored; the
//! `[nai]` cases (not an interval) are skipped. Number literals: hexadecimal floats
//! (`0x1.8p+1`) are parsed exactly by the parser below and must be doubles; decimal literals
//! must be doubles too, except five input bounds (`0.1`, `-0.1`, `-0.7`, `-3.2`, `-2.9`, in seven
//! cases), which are taken as the nearest double, as in the C++ suite the file was converted from
//! (a double literal in `I<double>(-0.7, 0.1)`); the expected results were computed from those
//! doubles (and the crate's results for them are tight).

use num_bigint::BigInt;
use std::collections::BTreeMap;
use walker_prove::arith::interval::Interval;
use walker_prove::arith::scalar::Scalar;

type Iv = inari::Interval;

const ITL: &str = include_str!("../data/itf1788/libieeep1788_elem.itl");

/// Largest tolerated distance of a sin/cos bound from the tightest one.
const TRIG_ULPS: u64 = 4;

/// The operations of the crate checked here.
const OPS: [&str; 8] = ["add", "sub", "mul", "div", "sqr", "sqrt", "sin", "cos"];

// ---------------------------------------------------------------------------------------------
// Parsing
// ---------------------------------------------------------------------------------------------

/// An interval literal of the file: `[empty]`, or `[a, b]` (with `[entire] = [−∞, +∞]`).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Lit {
    Empty,
    Bounds(f64, f64),
    Nai,
}

/// `m · 2^e` as a double, or `None` if it is not exactly a double.
fn dyadic_to_f64(m: u128, e: i64) -> Option<f64> {
    if m == 0 {
        return Some(0.0);
    }
    let tz = m.trailing_zeros();
    let (m, e) = (m >> tz, e + i64::from(tz));
    let bits = 128 - i64::from(m.leading_zeros());
    if bits > 53 {
        return None;
    }
    let top = bits - 1 + e; // the value is in [2^top, 2^(top+1))
    if top > 1023 {
        return None;
    }
    if top >= -1022 {
        let frac = ((m << (52 - (bits - 1))) as u64) & ((1 << 52) - 1);
        Some(f64::from_bits((((top + 1023) as u64) << 52) | frac))
    } else {
        // Subnormal: m·2^e = k·2^-1074 with an integer k < 2^52.
        let shift = e + 1074;
        if shift < 0 {
            return None;
        }
        Some(f64::from_bits((m << shift) as u64))
    }
}

/// A hexadecimal floating-point literal `[±]0x<hex>[.<hex>]p[±]<dec>` (exactly a double).
fn parse_hex(body: &str) -> Result<f64, String> {
    let (mant, exp) = body
        .split_once(['p', 'P'])
        .ok_or_else(|| format!("hex literal without exponent: {body}"))?;
    let (int, frac) = mant.split_once('.').unwrap_or((mant, ""));
    if int.is_empty() && frac.is_empty() {
        return Err(format!("hex literal without digits: {body}"));
    }
    let mut m: u128 = 0;
    for c in int.chars().chain(frac.chars()) {
        let d = c
            .to_digit(16)
            .ok_or_else(|| format!("bad hex digit in {body}"))?;
        m = m
            .checked_mul(16)
            .and_then(|m| m.checked_add(u128::from(d)))
            .ok_or_else(|| format!("hex literal too long: {body}"))?;
    }
    let e: i64 = exp.parse().map_err(|_| format!("bad exponent in {body}"))?;
    dyadic_to_f64(m, e - 4 * frac.len() as i64)
        .ok_or_else(|| format!("hex literal {body} is not a double"))
}

/// Whether the decimal literal `text` equals the double `v` exactly.
fn decimal_is_exact(text: &str, v: f64) -> bool {
    let t = text.trim_start_matches(['+', '-']);
    let (mant, exp) = t.split_once(['e', 'E']).unwrap_or((t, "0"));
    let (int, frac) = mant.split_once('.').unwrap_or((mant, ""));
    let digits: BigInt = format!("{int}{frac}").parse().expect("decimal digits");
    let e10: i64 = exp.parse::<i64>().expect("decimal exponent") - frac.len() as i64;
    // |v| = m·2^q
    let bits = v.abs().to_bits();
    let be = ((bits >> 52) & 0x7ff) as i64;
    let (m, q) = if be == 0 {
        (bits & ((1 << 52) - 1), -1074)
    } else {
        ((bits & ((1 << 52) - 1)) | (1 << 52), be - 1075)
    };
    let (mut lhs, mut rhs) = (digits, BigInt::from(m));
    let ten = BigInt::from(10);
    if e10 >= 0 {
        lhs *= ten.pow(e10 as u32);
    } else {
        rhs *= ten.pow((-e10) as u32);
    }
    if q >= 0 {
        rhs <<= q as usize;
    } else {
        lhs <<= (-q) as usize;
    }
    lhs == rhs
}

/// One bound; returns the double and whether the literal is exactly that double.
fn parse_number(text: &str) -> Result<(f64, bool), String> {
    let t = text.trim();
    let (neg, body) = match t.as_bytes().first() {
        Some(b'-') => (true, &t[1..]),
        Some(b'+') => (false, &t[1..]),
        _ => (false, t),
    };
    let (v, exact) = if body.eq_ignore_ascii_case("infinity") || body.eq_ignore_ascii_case("inf") {
        (f64::INFINITY, true)
    } else if let Some(hex) = body.strip_prefix("0x").or_else(|| body.strip_prefix("0X")) {
        (parse_hex(hex)?, true)
    } else {
        if !body
            .bytes()
            .all(|c| c.is_ascii_digit() || matches!(c, b'.' | b'e' | b'E' | b'+' | b'-'))
        {
            return Err(format!("bad number {t}"));
        }
        // Rust's parser rounds to nearest (ties to even), correctly.
        let v: f64 = body.parse().map_err(|_| format!("bad number {t}"))?;
        (v, decimal_is_exact(body, v))
    };
    Ok((if neg { -v } else { v }, exact))
}

/// An interval literal without its brackets and decoration, e.g. `-1.0, 0x1p-1` or `empty`.
fn parse_interval(inner: &str) -> Result<(Lit, bool), String> {
    match inner.trim() {
        "empty" => return Ok((Lit::Empty, true)),
        "entire" => return Ok((Lit::Bounds(f64::NEG_INFINITY, f64::INFINITY), true)),
        "nai" => return Ok((Lit::Nai, true)),
        _ => {}
    }
    let (a, b) = inner
        .split_once(',')
        .ok_or_else(|| format!("interval literal [{inner}] without two bounds"))?;
    let (lo, ea) = parse_number(a)?;
    let (hi, eb) = parse_number(b)?;
    if lo > hi || lo == f64::INFINITY || hi == f64::NEG_INFINITY {
        return Err(format!("invalid interval [{inner}]"));
    }
    Ok((Lit::Bounds(lo, hi), ea && eb))
}

/// The interval literals `[…]` (with optional decorations `_com`, …) in `s`.
fn parse_intervals(s: &str) -> Result<Vec<(Lit, bool)>, String> {
    let mut out = Vec::new();
    let mut rest = s.trim();
    while !rest.is_empty() {
        let open = rest
            .strip_prefix('[')
            .ok_or_else(|| format!("expected '[' at `{rest}`"))?;
        let close = open
            .find(']')
            .ok_or_else(|| format!("unclosed '[' at `{rest}`"))?;
        out.push(parse_interval(&open[..close])?);
        rest = open[close + 1..].trim_start();
        if let Some(dec) = rest.strip_prefix('_') {
            let end = dec
                .find(|c: char| !c.is_ascii_alphabetic())
                .unwrap_or(dec.len());
            if !matches!(&dec[..end], "com" | "dac" | "def" | "trv" | "ill") {
                return Err(format!("unknown decoration at `{rest}`"));
            }
            rest = dec[end..].trim_start();
        }
    }
    Ok(out)
}

struct Case {
    line: usize,
    testcase: String,
    op: &'static str,
    args: Vec<Lit>,
    expected: Lit,
    /// Some input bound is a decimal literal that is not a double (taken to nearest).
    inexact_input: bool,
}

/// All cases of the operations in [`OPS`]; panics on anything it cannot parse.
fn cases() -> Vec<Case> {
    let mut out = Vec::new();
    let mut testcase = String::new();
    let mut in_comment = false;
    for (i, raw) in ITL.lines().enumerate() {
        let line = raw.trim();
        if in_comment {
            in_comment = !line.contains("*/");
            continue;
        }
        if line.starts_with("/*") {
            in_comment = !line.contains("*/");
            continue;
        }
        if let Some(name) = line.strip_prefix("testcase ") {
            testcase = name.trim_end_matches('{').trim().to_string();
            continue;
        }
        let Some((op, rest)) = line.split_once(char::is_whitespace) else {
            continue;
        };
        let Some(&op) = OPS.iter().find(|&&o| o == op) else {
            continue;
        };
        let body = rest
            .trim()
            .strip_suffix(';')
            .unwrap_or_else(|| panic!("line {}: no ';': {raw}", i + 1));
        let (lhs, rhs) = body
            .split_once('=')
            .unwrap_or_else(|| panic!("line {}: no '=': {raw}", i + 1));
        let fail = |e: String| -> ! { panic!("line {}: {e}: {raw}", i + 1) };
        let args = parse_intervals(lhs).unwrap_or_else(|e| fail(e));
        let res = parse_intervals(rhs).unwrap_or_else(|e| fail(e));
        let arity = if matches!(op, "add" | "sub" | "mul" | "div") {
            2
        } else {
            1
        };
        assert!(
            args.len() == arity && res.len() == 1,
            "line {}: arity: {raw}",
            i + 1
        );
        assert!(
            res[0].1,
            "line {}: inexact decimal in a result: {raw}",
            i + 1
        );
        out.push(Case {
            line: i + 1,
            testcase: testcase.clone(),
            op,
            inexact_input: args.iter().any(|a| !a.1),
            args: args.iter().map(|a| a.0).collect(),
            expected: res[0].0,
        });
    }
    out
}

// ---------------------------------------------------------------------------------------------
// Running
// ---------------------------------------------------------------------------------------------

fn to_interval(l: Lit) -> Interval {
    match l {
        Lit::Empty => Interval(Iv::EMPTY),
        Lit::Bounds(a, b) => Interval::new(a, b).expect("valid literal"),
        Lit::Nai => unreachable!("NaI cases are skipped"),
    }
}

fn apply(op: &str, x: Interval, y: Option<Interval>) -> Interval {
    let y = || y.expect("binary operation");
    match op {
        "add" => x + y(),
        "sub" => x - y(),
        "mul" => x * y(),
        "div" => x / y(),
        "sqr" => x.sqr(),
        "sqrt" => x.sqrt(),
        "sin" => Scalar::sin_cos(&x).0,
        "cos" => Scalar::sin_cos(&x).1,
        _ => unreachable!("{op}"),
    }
}

/// Distance in ulps of two finite doubles (`−0 = +0`).
fn ulps(a: f64, b: f64) -> u64 {
    let key = |x: f64| {
        let b = x.to_bits() as i64;
        if b < 0 {
            i64::MIN - b
        } else {
            b
        }
    };
    key(a).abs_diff(key(b))
}

/// Why a sound result is wider than the tightest one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Wider {
    DivisorContainsZero,
    EmptyFromNonEmpty,
    TrigZeroEndpoint,
    TrigWithinUlps,
    TrigBeyondReduction,
}

#[derive(Debug, PartialEq, Eq)]
enum Outcome {
    Tight,
    Wider(Wider),
    /// Sound but wider for a reason not documented above.
    Unexplained,
    /// Misses part of the expected result.
    Unsound,
}

fn classify(op: &str, args: &[Interval], r: Interval, expected: Interval) -> Outcome {
    // Soundness: the expected (tightest) result is a subset of ours; ∅ ⊆ anything.
    let sound = expected.0.subset(r.0);
    if !sound {
        return Outcome::Unsound;
    }
    if r.0 == expected.0 {
        return Outcome::Tight;
    }
    let all_nonempty = args.iter().all(|a| !a.is_empty());
    if op == "div" && all_nonempty && args[1].contains(0.0) {
        return if r == Interval::ENTIRE {
            Outcome::Wider(Wider::DivisorContainsZero)
        } else {
            Outcome::Unexplained
        };
    }
    if expected.is_empty() && all_nonempty {
        return if r == Interval::ENTIRE {
            Outcome::Wider(Wider::EmptyFromNonEmpty)
        } else {
            Outcome::Unexplained
        };
    }
    if matches!(op, "sin" | "cos") && !expected.is_empty() {
        let x = args[0];
        let bounded = x.inf().is_finite() && x.sup().is_finite();
        if bounded && x.mag() > walker_prove::arith::interval::SIN_COS_MAX_ARG {
            return if r.inf() == -1.0 && r.sup() == 1.0 {
                Outcome::Wider(Wider::TrigBeyondReduction)
            } else {
                Outcome::Unexplained
            };
        }
        // A bound 0 of a non-point argument, whose sin is computed as ±12·2⁻¹⁰⁷⁴ instead of 0.
        let near_zero = |ours: f64, tight: f64| {
            ours == tight || (tight == 0.0 && ours.abs() <= 12.0 * f64::from_bits(1))
        };
        if x.inf() < x.sup()
            && (x.inf() == 0.0 || x.sup() == 0.0)
            && near_zero(r.inf(), expected.inf())
            && near_zero(r.sup(), expected.sup())
        {
            return Outcome::Wider(Wider::TrigZeroEndpoint);
        }
        if ulps(r.inf(), expected.inf()) <= TRIG_ULPS && ulps(r.sup(), expected.sup()) <= TRIG_ULPS
        {
            return Outcome::Wider(Wider::TrigWithinUlps);
        }
    }
    Outcome::Unexplained
}

#[derive(Default, Debug, PartialEq, Eq)]
struct Counts {
    run: usize,
    tight: usize,
    wider: BTreeMap<Wider, usize>,
    unexplained: usize,
    unsound: usize,
    nai_skipped: usize,
    inexact_decimal_inputs: usize,
}

#[test]
fn itf1788_vectors() {
    let all = cases();
    let mut counts: BTreeMap<&str, Counts> = OPS.iter().map(|&o| (o, Counts::default())).collect();
    let mut problems = Vec::new();
    for c in &all {
        let k = counts.get_mut(c.op).expect("known op");
        if c.args.contains(&Lit::Nai) || c.expected == Lit::Nai {
            k.nai_skipped += 1;
            continue;
        }
        let args: Vec<Interval> = c.args.iter().map(|&a| to_interval(a)).collect();
        let expected = to_interval(c.expected);
        let r = apply(c.op, args[0], args.get(1).copied());
        k.run += 1;
        k.inexact_decimal_inputs += usize::from(c.inexact_input);
        let outcome = classify(c.op, &args, r, expected);
        match outcome {
            Outcome::Tight => k.tight += 1,
            Outcome::Wider(w) => *k.wider.entry(w).or_default() += 1,
            Outcome::Unexplained => k.unexplained += 1,
            Outcome::Unsound => k.unsound += 1,
        }
        if matches!(outcome, Outcome::Unexplained | Outcome::Unsound) {
            let args: Vec<String> = args.iter().map(|a| a.to_string()).collect();
            problems.push(format!(
                "line {} ({}): {outcome:?}: {} {} = ours {r}, expected {expected}",
                c.line,
                c.testcase,
                c.op,
                args.join(" ")
            ));
        }
    }
    println!("ITF1788 libieeep1788_elem.itl: {} cases parsed", all.len());
    println!(
        "{:<5} {:>4} {:>6} {:>11} {:>7} {:>10} {:>10} {:>9} {:>8} {:>4}",
        "op",
        "run",
        "tight",
        "div∋0→line",
        "∅→line",
        "sin(0)≠0",
        "trig≤ulps",
        "trig>3e6",
        "unsound",
        "nai"
    );
    for (op, k) in &counts {
        let w = |c: Wider| k.wider.get(&c).copied().unwrap_or(0);
        println!(
            "{op:<5} {:>4} {:>6} {:>11} {:>7} {:>10} {:>10} {:>9} {:>8} {:>4}",
            k.run,
            k.tight,
            w(Wider::DivisorContainsZero),
            w(Wider::EmptyFromNonEmpty),
            w(Wider::TrigZeroEndpoint),
            w(Wider::TrigWithinUlps),
            w(Wider::TrigBeyondReduction),
            k.unsound,
            k.nai_skipped
        );
    }
    assert!(
        problems.is_empty(),
        "{} unsound or unexplained results:\n{}",
        problems.len(),
        problems.join("\n")
    );
    // The counts, pinned: (run, tight, divisor ∋ 0, empty from non-empty, sin at a zero
    // endpoint, trig within ulps, trig beyond reduction, NaI skipped). A deliberate change of the
    // kernel updates this table.
    let expect: [(&str, [usize; 8]); 8] = [
        ("add", [36, 36, 0, 0, 0, 0, 0, 1]),
        ("sub", [36, 36, 0, 0, 0, 0, 0, 1]),
        ("mul", [121, 121, 0, 0, 0, 0, 0, 1]),
        ("div", [346, 187, 159, 0, 0, 0, 0, 1]),
        ("sqr", [16, 16, 0, 0, 0, 0, 0, 0]),
        ("sqrt", [17, 16, 0, 1, 0, 0, 0, 0]),
        ("sin", [55, 43, 0, 0, 12, 0, 0, 0]),
        ("cos", [55, 55, 0, 0, 0, 0, 0, 0]),
    ];
    for (op, e) in expect {
        let k = &counts[op];
        let w = |c: Wider| k.wider.get(&c).copied().unwrap_or(0);
        let got = [
            k.run,
            k.tight,
            w(Wider::DivisorContainsZero),
            w(Wider::EmptyFromNonEmpty),
            w(Wider::TrigZeroEndpoint),
            w(Wider::TrigWithinUlps),
            w(Wider::TrigBeyondReduction),
            k.nai_skipped,
        ];
        assert_eq!(got, e, "{op}: counts changed");
        assert_eq!(k.unsound, 0, "{op}");
    }
    assert_eq!(
        counts
            .values()
            .map(|k| k.inexact_decimal_inputs)
            .sum::<usize>(),
        7
    );
}

#[test]
fn hex_and_decimal_literals() {
    assert_eq!(parse_number("0x1.8p+1"), Ok((3.0, true)));
    assert_eq!(parse_number("-0X1P-1"), Ok((-0.5, true)));
    assert_eq!(parse_number("0x1.FFFFFFFFFFFFFp1023"), Ok((f64::MAX, true)));
    assert_eq!(
        parse_number("0x0.0000000000001p-1022"),
        Ok((f64::from_bits(1), true))
    );
    assert_eq!(
        parse_number("0X1.999999999999AP-4"),
        Ok((f64::from_bits(0x3fb9_9999_9999_999a), true))
    );
    assert_eq!(parse_number("-0x0p+0"), Ok((-0.0, true)));
    assert_eq!(parse_number("infinity"), Ok((f64::INFINITY, true)));
    assert_eq!(parse_number("-infinity"), Ok((f64::NEG_INFINITY, true)));
    assert_eq!(parse_number("2.5"), Ok((2.5, true)));
    assert_eq!(parse_number("-0.1"), Ok((-0.1, false)));
    assert_eq!(parse_number("0.0000000000001"), Ok((1e-13, false)));
    assert_eq!(parse_number("1e3"), Ok((1000.0, true)));
    // Not doubles, or malformed.
    assert!(parse_number("0x1.00000000000001p0").is_err());
    assert!(parse_number("0x1p-1075").is_err());
    assert!(parse_number("0x1p1024").is_err());
    assert!(parse_number("0x1.8").is_err());
    assert!(parse_number("0x1.gp0").is_err());
    assert!(parse_number("abc").is_err());
    assert_eq!(
        parse_intervals("[1.0, 2.0]_com [empty]_trv [entire]"),
        Ok(vec![
            (Lit::Bounds(1.0, 2.0), true),
            (Lit::Empty, true),
            (Lit::Bounds(f64::NEG_INFINITY, f64::INFINITY), true)
        ])
    );
    assert!(parse_intervals("[2.0, 1.0]").is_err());
    assert!(parse_intervals("[1.0]").is_err());
}
