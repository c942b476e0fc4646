//! Full-range differential test of the fast interval kernel: `+ − × sqr` of [`Interval`] must
//! equal inari's own operations (which round correctly, so they give the tightest interval of
//! doubles) for endpoints anywhere in the range of doubles.
//!
//! `Interval`'s `+ − ×` and `sqr` run in round-to-nearest with error-free transformations
//! (TwoSum, the FMA residual) and fall back to inari only for non-finite values, for intermediate
//! overflow and for products in the FMA guard band below 1e-290. The proptest
//! `fast_kernel_equals_inari` (interval_props.rs) draws moderate endpoints only; here the endpoints
//! come from every corner where those transformations can break: subnormals, ±0, ±MIN_POSITIVE,
//! ±MAX and its neighbourhood (overflow of TwoSum's intermediates), products landing in and around
//! the guard band (near 1e-290 and the underflow threshold 2⁻¹⁰²²), random exponents over the
//! whole range, and ±∞ (unbounded intervals).
//!
//! Two parts: every pair of intervals built from a fixed list of special endpoints (exhaustive),
//! and several million random pairs from a deterministic generator (splitmix64). Every result
//! must equal inari's, bound for bound. No superset exception turned out to be needed.

use walker_prove::arith::interval::Interval;

type Iv = inari::Interval;

/// splitmix64 (Steele, Lea & Flood, "Fast splittable pseudorandom number generators", 2014).
struct SplitMix64(u64);

impl SplitMix64 {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `0..n` (Lemire's multiply-shift; the bias is irrelevant here).
    fn below(&mut self, n: u64) -> u64 {
        ((self.next() as u128 * n as u128) >> 64) as u64
    }

    fn coin(&mut self) -> bool {
        self.next() >> 63 == 1
    }

    /// A random sign applied to `x`.
    fn signed(&mut self, x: f64) -> f64 {
        if self.coin() {
            -x
        } else {
            x
        }
    }

    /// `x` moved by up to `k` ulps in either direction (stays finite when `x` is).
    fn jitter(&mut self, x: f64, k: u64) -> f64 {
        let mut y = x;
        let steps = self.below(2 * k + 1) as i64 - k as i64;
        for _ in 0..steps.abs() {
            let z = if steps > 0 {
                y.next_up()
            } else {
                y.next_down()
            };
            if z.is_finite() {
                y = z;
            }
        }
        y
    }

    /// A double with random significand and biased exponent in `lo..=hi`.
    fn with_biased_exponent(&mut self, lo: u64, hi: u64) -> f64 {
        let e = lo + self.below(hi - lo + 1);
        let m = self.next() & ((1 << 52) - 1);
        f64::from_bits((e << 52) | m)
    }
}

/// The underflow threshold `2⁻¹⁰²²` and the fast kernel's product guard (`1e-290`, see
/// `PRODUCT_UNDERFLOW_GUARD` in src/arith/interval/mod.rs).
const GUARD: f64 = 1e-290;

/// Targets for products: around the guard band and around the underflow threshold.
fn product_target(rng: &mut SplitMix64) -> f64 {
    match rng.below(4) {
        0 => rng.jitter(GUARD, 4),
        1 => GUARD * 2f64.powi(rng.below(17) as i32 - 8),
        2 => f64::MIN_POSITIVE * 2f64.powi(rng.below(121) as i32 - 60),
        _ => rng.jitter(f64::MIN_POSITIVE, 4),
    }
}

/// One endpoint from a mixture of the interesting regions.
fn endpoint(rng: &mut SplitMix64) -> f64 {
    let max_sub = f64::MIN_POSITIVE.next_down();
    let x = match rng.below(12) {
        0 => 0.0,
        // Subnormals: random, the smallest few, the largest.
        1 => match rng.below(3) {
            0 => f64::from_bits(1 + rng.below(4)),
            1 => f64::from_bits(max_sub.to_bits() - rng.below(4)),
            _ => f64::from_bits(1 + (rng.next() & ((1 << 52) - 2))),
        },
        // ±MIN_POSITIVE and neighbours.
        2 => rng.jitter(f64::MIN_POSITIVE, 3),
        // MAX and a few ulps below.
        3 => f64::from_bits(f64::MAX.to_bits() - rng.below(8)),
        // Within a factor 2⁻³ of MAX (the top four binades), random significand.
        4 => rng.with_biased_exponent(2043, 2046),
        // MAX/2, MAX/4, MAX/8 and 2¹⁰²³, 2¹⁰²², 2¹⁰²¹, a few ulps around.
        5 => {
            let j = 1 + rng.below(3) as i32;
            let base = if rng.coin() {
                f64::MAX * 2f64.powi(-j)
            } else {
                2f64.powi(1024 - j)
            };
            rng.jitter(base, 3)
        }
        // Random exponent over the whole finite range (subnormals included).
        6 | 7 => rng.with_biased_exponent(0, 2046),
        // Square roots of product targets: x·x and x·y land in the guard band.
        8 => {
            let t = product_target(rng).sqrt();
            rng.jitter(t, 2)
        }
        // Simple values (exact sums and products, ties).
        9 => (rng.below(129) as f64 - 64.0) * 0.125,
        // Moderate magnitudes, log-uniform in [1e-10, 1e10].
        10 => 10f64.powf(rng.below(1 << 20) as f64 / (1 << 20) as f64 * 20.0 - 10.0),
        _ => f64::INFINITY,
    };
    rng.signed(x)
}

/// `[min(p, q), max(p, q)]`, repaired when both are the same infinity.
fn hull_of(p: f64, q: f64) -> Interval {
    let (mut lo, mut hi) = if p <= q { (p, q) } else { (q, p) };
    if lo == f64::INFINITY {
        lo = f64::MAX;
    }
    if hi == f64::NEG_INFINITY {
        hi = -f64::MAX;
    }
    Interval::new(lo, hi).expect("ordered, not NaN")
}

fn random_interval(rng: &mut SplitMix64) -> Interval {
    let p = endpoint(rng);
    if rng.below(4) == 0 {
        // A point interval (finite).
        let p = if p.is_finite() {
            p
        } else {
            rng.signed(f64::MAX)
        };
        return hull_of(p, p);
    }
    hull_of(p, endpoint(rng))
}

/// A partner for `x` whose endpoint products with `x`'s endpoints land near the guard band or the
/// underflow threshold (random signs), so that the product's four candidates straddle it.
fn product_partner(rng: &mut SplitMix64, x: Interval) -> Interval {
    let pick = |rng: &mut SplitMix64, e: f64| {
        let e = if e == 0.0 || !e.is_finite() { 1.0 } else { e };
        let t = product_target(rng) / e;
        let t = rng.jitter(t, 2);
        rng.signed(t)
    };
    let c = pick(rng, x.inf());
    let d = pick(rng, x.sup());
    hull_of(c, d)
}

/// A partner for sums near cancellation or overflow: the negated (or same) endpoints of `x`,
/// moved by a few ulps.
fn sum_partner(rng: &mut SplitMix64, x: Interval) -> Interval {
    let f = |rng: &mut SplitMix64, e: f64| {
        let e = if e.is_finite() { e } else { f64::MAX };
        let e = if rng.coin() { -e } else { e };
        rng.jitter(e, 3)
    };
    let c = f(rng, x.inf());
    let d = f(rng, x.sup());
    hull_of(c, d)
}

fn hex(x: Interval) -> String {
    format!(
        "[{:e} ({:#018x}), {:e} ({:#018x})]",
        x.inf(),
        x.inf().to_bits(),
        x.sup(),
        x.sup().to_bits()
    )
}

#[derive(Default)]
struct Tally {
    pairs: u64,
    unbounded: u64,
    equal: u64,
    failures: Vec<String>,
}

impl Tally {
    /// `ours` must equal inari's `theirs` bound for bound (`−0 = +0`).
    fn check(&mut self, op: &str, x: Interval, y: Option<Interval>, ours: Interval, theirs: Iv) {
        self.pairs += 1;
        let unbounded = |v: Interval| !(v.inf().is_finite() && v.sup().is_finite());
        if unbounded(x) || y.is_some_and(unbounded) {
            self.unbounded += 1;
        }
        if ours.0 == theirs {
            self.equal += 1;
            return;
        }
        let kind = if theirs.subset(ours.0) {
            "wider than inari"
        } else {
            "UNSOUND (misses part of inari's enclosure)"
        };
        if self.failures.len() < 20 {
            self.failures.push(format!(
                "{op}: {kind}: x = {}, y = {}: ours {}, inari {}",
                hex(x),
                y.map_or("-".into(), hex),
                hex(ours),
                hex(Interval(theirs))
            ));
        }
    }
}

#[derive(Default)]
struct Tallies {
    add: Tally,
    sub: Tally,
    mul: Tally,
    sqr: Tally,
}

impl Tallies {
    fn pair(&mut self, x: Interval, y: Interval) {
        self.add.check("add", x, Some(y), x + y, x.0 + y.0);
        self.sub.check("sub", x, Some(y), x - y, x.0 - y.0);
        self.mul.check("mul", x, Some(y), x * y, x.0 * y.0);
    }

    fn unary(&mut self, x: Interval) {
        self.sqr.check("sqr", x, None, x.sqr(), x.0.sqr());
    }

    fn finish(self, label: &str) -> [u64; 4] {
        let mut failures = Vec::new();
        for (name, t) in [
            ("add", &self.add),
            ("sub", &self.sub),
            ("mul", &self.mul),
            ("sqr", &self.sqr),
        ] {
            println!(
                "{label} {name}: {} cases ({} with an unbounded operand), {} equal to inari",
                t.pairs, t.unbounded, t.equal
            );
            failures.extend(t.failures.iter().cloned());
        }
        assert!(
            failures.is_empty(),
            "{label}: results differing from inari's:\n{}",
            failures.join("\n")
        );
        [
            self.add.pairs,
            self.sub.pairs,
            self.mul.pairs,
            self.sqr.pairs,
        ]
    }
}

/// Special endpoints; every interval with two of them as bounds is paired with every other.
fn specials() -> Vec<f64> {
    let max_sub = f64::MIN_POSITIVE.next_down();
    let positive = [
        0.0,
        f64::from_bits(1),
        f64::from_bits(2),
        f64::from_bits(3),
        max_sub,
        f64::MIN_POSITIVE,
        f64::MIN_POSITIVE.next_up(),
        2f64.powi(-537), // its square is just below 2^-1022 … (2^-1074)
        2f64.powi(-511), // … and 2^-1022 exactly
        GUARD.sqrt(),
        GUARD.sqrt().next_up(),
        GUARD.next_down(),
        GUARD,
        GUARD.next_up(),
        0.1,
        0.5,
        1.0,
        1.0f64.next_up(),
        3.0,
        2f64.powi(511),
        f64::MAX.sqrt(),
        f64::MAX.sqrt().next_up(),
        f64::MAX / 8.0,
        f64::MAX / 4.0,
        f64::from_bits(0x7FD0_0000_0000_0001),
        f64::from_bits(0x7FD0_0000_0000_0003), // − MAX overflowed TwoSum (see below)
        f64::from_bits(0x7FDF_FFFF_FFFF_FFFE),
        f64::MAX / 2.0,
        2f64.powi(1023),
        f64::MAX.next_down(),
        f64::MAX,
        f64::INFINITY,
    ];
    let mut v: Vec<f64> = positive.iter().flat_map(|&x| [-x, x]).collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

#[test]
fn special_endpoints_all_pairs_equal_inari() {
    let s = specials();
    let mut intervals = Vec::new();
    for (i, &a) in s.iter().enumerate() {
        for &b in &s[i..] {
            if let Some(x) = Interval::new(a, b) {
                intervals.push(x);
            }
        }
    }
    let mut t = Tallies::default();
    for &x in &intervals {
        t.unary(x);
        for &y in &intervals {
            t.pair(x, y);
        }
    }
    let n = intervals.len() as u64;
    let counts = t.finish("special endpoints");
    assert_eq!(counts, [n * n, n * n, n * n, n]);
    assert!(n * n > 1_000_000, "{n} intervals");
}

#[test]
fn random_full_range_pairs_equal_inari() {
    const PAIRS: u64 = 1_500_000;
    let mut rng = SplitMix64(0x5eed_1788_f00d_cafe);
    let mut t = Tallies::default();
    for i in 0..PAIRS {
        let x = random_interval(&mut rng);
        let y = match i % 8 {
            // Products in the guard band / around the underflow threshold.
            0 | 1 => product_partner(&mut rng, x),
            // Sums near cancellation and overflow.
            2 => sum_partner(&mut rng, x),
            _ => random_interval(&mut rng),
        };
        t.pair(x, y);
        t.pair(y, x);
        t.unary(x);
    }
    let counts = t.finish("random");
    assert_eq!(counts, [2 * PAIRS, 2 * PAIRS, 2 * PAIRS, PAIRS]);
}

/// The fixed TwoSum overflow. For `a = 2¹⁰²² + 3·2⁹⁷⁰` and `b = −MAX`, the exact sum
/// `−(3·2⁵² − 5)·2⁹⁷⁰` is a tie and rounds to the even `s = −(3·2⁵² − 4)·2⁹⁷⁰` (finite, one
/// unit `2⁹⁷⁰` below the exact sum), but `s − a = −(2⁵⁴ − 1)·2⁹⁷⁰` is exactly the overflow
/// threshold and rounds to −∞, so the error term is NaN. Before the fix both bounds were then
/// `s`, and the upper bound lay below the exact sum. (`0x7FDF_FFFF_FFFF_FFFE − MAX = −2¹⁰²³` is
/// exact and never overflowed.)
#[test]
fn two_sum_overflow_regression() {
    let a = f64::from_bits(0x7FD0_0000_0000_0003);
    let d = Interval::point(a) - Interval::point(f64::MAX);
    let e = Interval(Iv::try_from((a, a)).unwrap() - Iv::try_from((f64::MAX, f64::MAX)).unwrap());
    assert_eq!(d, e, "{} vs inari {}", hex(d), hex(e));
    let s = a - f64::MAX;
    assert_eq!(s, -(3.0 * 2f64.powi(52) - 4.0) * 2f64.powi(970));
    assert_eq!((d.inf(), d.sup()), (s, s.next_up()), "{}", hex(d));
    assert_eq!(Interval::point(-a) + Interval::point(f64::MAX), -d);
    assert_eq!(Interval::point(f64::MAX) - Interval::point(a), -d);

    let a = f64::from_bits(0x7FDF_FFFF_FFFF_FFFE);
    let d = Interval::point(a) - Interval::point(f64::MAX);
    assert_eq!(d, Interval::point(-(2f64.powi(1023))), "{}", hex(d));
}
