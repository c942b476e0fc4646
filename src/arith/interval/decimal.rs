//! Decimal input: a decimal literal enclosed exactly ([`Interval::from_decimal`]), with exact
//! integer arithmetic.

use super::Interval;
use num_bigint::BigUint;
use std::cmp::Ordering;

// ---------------------------------------------------------------------------------------------
// Decimal input
// ---------------------------------------------------------------------------------------------

/// Why a decimal literal was rejected.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum DecimalError {
    /// The text is empty (after trimming whitespace).
    #[error("empty number literal")]
    Empty,
    /// The text is not a TOML decimal number literal.
    #[error("malformed decimal literal `{text}`: {reason}")]
    Malformed {
        /// The offending text.
        text: String,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// `inf` or `nan` (with or without sign).
    #[error("`{0}` is not a finite number")]
    NotFinite(String),
    /// The magnitude exceeds the largest finite double.
    #[error("decimal literal `{0}` is outside the range of finite doubles")]
    OutOfRange(String),
}

/// A parsed literal: the value is `(-1)^neg · digits · 10^exp10`.
pub(super) struct DecimalParts {
    pub(super) neg: bool,
    /// All mantissa digits (integer then fraction), leading zeros removed, no underscores.
    pub(super) digits: String,
    pub(super) exp10: i64,
}

/// Reads a run of digits in which single underscores may separate digits (TOML rule).
/// Returns the digits without underscores and the rest of the input.
pub(super) fn digit_run<'a>(s: &'a str, text: &str) -> Result<(String, &'a str), DecimalError> {
    let bytes = s.as_bytes();
    let mut out = String::new();
    let mut i = 0;
    let mut prev_digit = false;
    while i < bytes.len() {
        let ch = bytes[i];
        if ch.is_ascii_digit() {
            out.push(ch as char);
            prev_digit = true;
        } else if ch == b'_' {
            let next_digit = bytes.get(i + 1).is_some_and(|c| c.is_ascii_digit());
            if !prev_digit || !next_digit {
                return Err(malformed(text, "an underscore must be between two digits"));
            }
            prev_digit = false;
        } else {
            break;
        }
        i += 1;
    }
    if out.is_empty() {
        return Err(malformed(text, "expected a digit"));
    }
    Ok((out, &s[i..]))
}

pub(super) fn malformed(text: &str, reason: &'static str) -> DecimalError {
    DecimalError::Malformed {
        text: text.to_string(),
        reason,
    }
}

/// Parses a TOML decimal number literal (integer or float; no hex/octal/binary, no inf/nan).
pub(super) fn parse_decimal(text: &str) -> Result<DecimalParts, DecimalError> {
    let t = text.trim();
    if t.is_empty() {
        return Err(DecimalError::Empty);
    }
    let (neg, body) = match t.as_bytes()[0] {
        b'+' => (false, &t[1..]),
        b'-' => (true, &t[1..]),
        _ => (false, t),
    };
    if matches!(body, "inf" | "nan") {
        return Err(DecimalError::NotFinite(t.to_string()));
    }
    let (int_digits, rest) = digit_run(body, t)?;
    if int_digits.len() > 1 && int_digits.starts_with('0') {
        return Err(malformed(t, "leading zeros are not allowed"));
    }
    let (frac_digits, rest) = if let Some(r) = rest.strip_prefix('.') {
        digit_run(r, t)?
    } else {
        (String::new(), rest)
    };
    let (exp, rest) = if let Some(r) = rest.strip_prefix(['e', 'E']) {
        let (eneg, r) = match r.as_bytes().first() {
            Some(b'+') => (false, &r[1..]),
            Some(b'-') => (true, &r[1..]),
            _ => (false, r),
        };
        let (edigits, r) = digit_run(r, t)?;
        // Saturate: beyond 10^15 the value is certainly zero-like or out of range.
        let trimmed = edigits.trim_start_matches('0');
        let mag: i64 = if trimmed.len() > 15 {
            1_000_000_000_000_000
        } else if trimmed.is_empty() {
            0
        } else {
            trimmed.parse().expect("at most 15 ASCII digits")
        };
        (if eneg { -mag } else { mag }, r)
    } else {
        (0, rest)
    };
    if !rest.is_empty() {
        return Err(malformed(t, "unexpected trailing characters"));
    }
    let frac_len = frac_digits.len() as i64;
    let mut digits = int_digits;
    digits.push_str(&frac_digits);
    let digits = digits.trim_start_matches('0').to_string();
    Ok(DecimalParts {
        neg,
        digits,
        exp10: exp - frac_len,
    })
}

/// `x = m · 2^q` exactly, for a finite `x ≥ 0`.
pub(super) fn f64_parts(x: f64) -> (u64, i64) {
    let bits = x.to_bits();
    let e = ((bits >> 52) & 0x7ff) as i64;
    let f = bits & ((1u64 << 52) - 1);
    if e == 0 {
        (f, -1074)
    } else {
        (f | (1u64 << 52), e - 1075)
    }
}

/// Exact comparison of `m10 · 10^e10` (with `m10 > 0`) against a finite double `c ≥ 0`.
pub(super) fn cmp_decimal_f64(m10: &BigUint, e10: i64, c: f64) -> Ordering {
    if c == 0.0 {
        return Ordering::Greater;
    }
    let (m2, q) = f64_parts(c);
    let ten = BigUint::from(10u32);
    // m10·10^e10 vs m2·2^q, both sides multiplied by 10^max(-e10,0)·2^max(-q,0).
    let mut lhs = m10.clone();
    let mut rhs = BigUint::from(m2);
    if e10 >= 0 {
        lhs *= ten.pow(e10 as u32);
    } else {
        rhs *= ten.pow((-e10) as u32);
    }
    if q >= 0 {
        rhs <<= q as u64;
    } else {
        lhs <<= (-q) as u64;
    }
    lhs.cmp(&rhs)
}

/// Converts a TOML decimal literal to the nearest double (ties to even), for the `f64` path.
///
/// Accepts exactly the literals accepted by [`Interval::from_decimal`] and rejects the same ones.
pub fn decimal_to_f64(text: &str) -> Result<f64, DecimalError> {
    let parts = parse_decimal(text)?;
    // Validates the range exactly, like `from_decimal`.
    Interval::from_parts(&parts, text)?;
    let normalized = format!(
        "{}{}e{}",
        if parts.neg { "-" } else { "" },
        if parts.digits.is_empty() {
            "0"
        } else {
            &parts.digits
        },
        parts.exp10
    );
    // Rust's float parsing is correctly rounded (round half to even).
    let v: f64 = normalized
        .parse()
        .map_err(|_| malformed(text, "not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(DecimalError::OutOfRange(text.trim().to_string()))
    }
}

impl Interval {
    /// The interval as two decimals of `digits` significant digits, rounded outward: the
    /// printed interval contains this one (each end is checked against the exact value of the
    /// decimal printed, and moved one unit in the last digit outward until it does).
    pub fn outward_decimals(self, digits: usize) -> (String, String) {
        let digits = digits.clamp(1, 17);
        let end = |x: f64, up: bool| -> String {
            if !x.is_finite() {
                return format!("{x}");
            }
            let outward = |text: &str| {
                Interval::from_decimal(text)
                    .is_ok_and(|d| if up { d.inf() >= x } else { d.sup() <= x })
            };
            let mut text = format!("{:.*e}", digits - 1, x);
            for _ in 0..4 {
                if outward(&text) {
                    return text;
                }
                // One unit in the last printed digit outward.
                let (mantissa, exp) = text.split_once('e').unwrap_or((&text, "0"));
                let m: f64 = mantissa.parse().unwrap_or(0.0);
                let unit = 10f64.powi(-(digits as i32 - 1));
                let m2 = if up { m + unit } else { m - unit };
                text = format!("{:.*}e{exp}", digits - 1, m2);
            }
            if outward(&text) {
                return text;
            }
            // Never reached in practice; the double's exact decimal expansion is always outward.
            let exact = format!("{x:.1100e}");
            let (mantissa, exp) = exact.split_once('e').unwrap_or((&exact, "0"));
            format!(
                "{}e{exp}",
                mantissa.trim_end_matches('0').trim_end_matches('.')
            )
        };
        (end(self.inf(), false), end(self.sup(), true))
    }

    /// The enclosure of the decimal a setting means: the shortest decimal that rounds to `x`
    /// (what `{x}` prints, so `0.6` for the double nearest 0.6), enclosed exactly. A threshold
    /// written as an f64 literal then enters a proof as the real number written, not as its
    /// nearest double. A non-finite `x` gives the whole line.
    pub fn of_shortest_decimal(x: f64) -> Interval {
        Interval::from_decimal(&format!("{x:e}")).unwrap_or_else(|_| Interval::entire())
    }

    /// The tightest interval of doubles containing the exact decimal number written in `text`, a
    /// TOML number literal: optional sign, integer digits (no leading zeros, single underscores
    /// between digits allowed), optional `.` and fraction digits, optional exponent
    /// `e`/`E` with optional sign. The result is a point interval exactly when the decimal value
    /// is a double, and otherwise has width one ulp.
    ///
    /// Rejects empty or malformed text, `inf`/`nan`, and values whose magnitude exceeds the
    /// largest finite double. Magnitudes below the smallest subnormal give `[0, 2⁻¹⁰⁷⁴]` (or its
    /// negative).
    ///
    /// # Soundness
    /// The candidate double comes from Rust's parser, but the bounds are *proved*: the exact
    /// rational value of the literal is compared with the candidate (and its neighbours) using
    /// big-integer arithmetic, so the result contains the exact value even if the parser erred.
    pub fn from_decimal(text: &str) -> Result<Interval, DecimalError> {
        let parts = parse_decimal(text)?;
        Interval::from_parts(&parts, text)
    }

    pub(super) fn from_parts(parts: &DecimalParts, text: &str) -> Result<Interval, DecimalError> {
        if parts.digits.is_empty() {
            return Ok(Interval::point(0.0));
        }
        let out_of_range = || DecimalError::OutOfRange(text.trim().to_string());
        let nd = parts.digits.len() as i64;
        // |v| ∈ [10^(nd−1+e10), 10^(nd+e10)).
        let (lo, hi) = if nd - 1 + parts.exp10 > 308 {
            return Err(out_of_range());
        } else if nd + parts.exp10 < -324 {
            // |v| < 10^-324 < 2^-1074, the smallest positive double.
            (0.0, f64::from_bits(1))
        } else {
            let m10: BigUint = parts.digits.parse().expect("ASCII digits");
            let e10 = parts.exp10;
            let candidate: f64 = format!("{}e{}", parts.digits, e10)
                .parse()
                .map_err(|_| malformed(text, "not a number"))?;
            if !candidate.is_finite() {
                return Err(out_of_range());
            }
            let cmp = |c: f64| cmp_decimal_f64(&m10, e10, c);
            match cmp(candidate) {
                Ordering::Equal => (candidate, candidate),
                Ordering::Less => {
                    // v < hi: walk down until lo ≤ v (one step if the candidate is the nearest).
                    let mut hi = candidate;
                    let mut lo = hi.next_down();
                    loop {
                        match cmp(lo) {
                            Ordering::Less => {
                                hi = lo;
                                lo = lo.next_down();
                            }
                            Ordering::Equal => break (lo, lo),
                            Ordering::Greater => break (lo, hi),
                        }
                    }
                }
                Ordering::Greater => {
                    let mut lo = candidate;
                    let mut hi = lo.next_up();
                    loop {
                        if !hi.is_finite() {
                            return Err(out_of_range());
                        }
                        match cmp(hi) {
                            Ordering::Greater => {
                                lo = hi;
                                hi = hi.next_up();
                            }
                            Ordering::Equal => break (hi, hi),
                            Ordering::Less => break (lo, hi),
                        }
                    }
                }
            }
        };
        let (lo, hi) = if parts.neg { (-hi, -lo) } else { (lo, hi) };
        Ok(Interval::new(lo, hi).expect("ordered finite bounds"))
    }
}
