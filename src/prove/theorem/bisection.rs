//! The branch and bound over the region: bisect until each box is decided by one of the three
//! arguments ([`super::decide`]), and record the tree.

use super::*;
use crate::arith::interval::Interval as I;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::time::Instant;

/// Halve `x` along coordinate `k` at the double `0.5·lo + 0.5·hi`; `None` if that double is not
/// strictly inside (a coordinate of zero or one-ulp width).
pub fn split_at(x: &Cube, k: usize) -> Option<(Cube, Cube)> {
    let (lo, hi) = (x[k].inf(), x[k].sup());
    if !(lo.is_finite() && hi.is_finite()) {
        return None;
    }
    let m = 0.5 * lo + 0.5 * hi;
    if !(lo < m && m < hi) {
        return None;
    }
    let (mut l, mut r) = (*x, *x);
    l[k] = I::new(lo, m)?;
    r[k] = I::new(m, hi)?;
    Some((l, r))
}

/// The coordinate to split: the widest relative to the root's width (first on ties), skipping
/// coordinates of zero root width and those too narrow to split.
fn choose_split(root_wid: &[f64; 7], x: &Cube) -> Option<(usize, Cube, Cube)> {
    let mut order: Vec<(f64, usize)> = (0..7)
        .filter(|&i| root_wid[i] > 0.0)
        .map(|i| (x[i].wid() / root_wid[i], i))
        .collect();
    order.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    order
        .into_iter()
        .find_map(|(_, i)| split_at(x, i).map(|(l, r)| (i, l, r)))
}

/// Limits of a proof run.
#[derive(Clone, Debug)]
pub struct Limits {
    /// Largest depth of the tree (the root has depth 0).
    pub max_depth: usize,
    /// Largest number of boxes examined.
    pub max_boxes: u64,
    /// Worker threads (1: sequential).
    pub threads: usize,
    /// How many undecided boxes to keep for the report (all are counted).
    pub keep_undecided: usize,
    /// Where the facts at rest come from.
    pub evidence: Evidence,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_depth: 60,
            max_boxes: 5_000_000,
            threads: std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1),
            keep_undecided: 10_000,
            evidence: Evidence::ClosedForm,
        }
    }
}

/// A box no argument decided.
#[derive(Clone, Debug)]
pub struct Undecided {
    pub cube: Cube,
    pub depth: usize,
    pub reason: String,
}

/// Counts of a tree (or a subtree).
#[derive(Clone, Debug)]
pub struct Stats {
    /// Boxes examined (internal nodes and leaves).
    pub boxes: u64,
    /// Decided leaves per [`Kind`] (in the order of [`Kind::ALL`]).
    pub leaves: [u64; 3],
    pub undecided_count: u64,
    /// The first undecided boxes (at most [`Limits::keep_undecided`]).
    pub undecided: Vec<Undecided>,
    pub max_depth: usize,
    /// The largest upper end of the enclosures of `B` over the pull leaves: wherever the foot
    /// can lift on those leaves, `F_y ≤ B ≤ weakest_bound`.
    pub weakest_bound: f64,
    /// No-lift and split leaves whose lift-off enclosure from the model alone is negative.
    pub model_decided: u64,
}

impl Stats {
    fn new() -> Stats {
        Stats {
            boxes: 0,
            leaves: [0; 3],
            undecided_count: 0,
            undecided: Vec::new(),
            max_depth: 0,
            weakest_bound: f64::NEG_INFINITY,
            model_decided: 0,
        }
    }

    fn merge(&mut self, o: Stats, keep: usize) {
        self.boxes += o.boxes;
        for i in 0..3 {
            self.leaves[i] += o.leaves[i];
        }
        self.undecided_count += o.undecided_count;
        for u in o.undecided {
            if self.undecided.len() < keep {
                self.undecided.push(u);
            }
        }
        self.max_depth = self.max_depth.max(o.max_depth);
        self.weakest_bound = self.weakest_bound.max(o.weakest_bound);
        self.model_decided += o.model_decided;
    }

    /// All leaves, decided or not.
    pub fn leaf_count(&self) -> u64 {
        self.leaves.iter().sum::<u64>() + self.undecided_count
    }
}

struct Ctx {
    root_wid: [f64; 7],
    limits: Limits,
    /// Threads at work (the caller's included).
    active: AtomicUsize,
    examined: AtomicU64,
}

impl Ctx {
    /// Claim a worker slot if one is free.
    fn acquire_worker(&self) -> bool {
        let mut a = self.active.load(Ordering::Acquire);
        while a < self.limits.threads {
            match self
                .active
                .compare_exchange_weak(a, a + 1, Ordering::AcqRel, Ordering::Acquire)
            {
                Ok(_) => return true,
                Err(now) => a = now,
            }
        }
        false
    }

    fn release_worker(&self) {
        self.active.fetch_sub(1, Ordering::AcqRel);
    }
}

fn undecided(ctx: &Ctx, st: &mut Stats, out: &mut String, x: &Cube, depth: usize, why: String) {
    out.push('U');
    st.undecided_count += 1;
    if st.undecided.len() < ctx.limits.keep_undecided {
        st.undecided.push(Undecided {
            cube: *x,
            depth,
            reason: why,
        });
    }
}

fn solve(ctx: &Ctx, x: Cube, depth: usize, out: &mut String, st: &mut Stats) {
    if ctx.examined.fetch_add(1, Ordering::Relaxed) >= ctx.limits.max_boxes {
        undecided(
            ctx,
            st,
            out,
            &x,
            depth,
            "box limit reached (--max-boxes); not examined".into(),
        );
        return;
    }
    st.boxes += 1;
    st.max_depth = st.max_depth.max(depth);
    if let Some((kind, e)) = decide(&x, ctx.limits.evidence) {
        out.push(kind.code());
        st.leaves[kind.index()] += 1;
        if kind == Kind::Pull {
            st.weakest_bound = st.weakest_bound.max(e.cf.bound.sup());
        }
        if e.l0
            .is_some_and(|l| kind != Kind::Pull && l.model.is_certainly_negative())
        {
            st.model_decided += 1;
        }
        return;
    }
    if depth >= ctx.limits.max_depth {
        let why = format!("depth limit {} reached: {}", depth, diagnose(&x));
        undecided(ctx, st, out, &x, depth, why);
        return;
    }
    let Some((k, l, r)) = choose_split(&ctx.root_wid, &x) else {
        let why = format!("too narrow to split: {}", diagnose(&x));
        undecided(ctx, st, out, &x, depth, why);
        return;
    };
    out.push(char::from(b'0' + k as u8));
    if !ctx.acquire_worker() {
        solve(ctx, l, depth + 1, out, st);
        solve(ctx, r, depth + 1, out, st);
        return;
    }
    // A worker is idle: hand it the left half. The output does not depend on the scheduling:
    // the two subtrees' strings are joined left then right.
    let run = |c: Cube| {
        let (mut o, mut s) = (String::new(), Stats::new());
        solve(ctx, c, depth + 1, &mut o, &mut s);
        (o, s)
    };
    let (left, right) = std::thread::scope(|scope| {
        let spawned = std::thread::Builder::new().spawn_scoped(scope, || {
            let res = run(l);
            ctx.release_worker();
            res
        });
        match spawned {
            Ok(handle) => {
                let right = run(r);
                // Idle while waiting: let another split use this core.
                ctx.release_worker();
                let left = handle
                    .join()
                    .unwrap_or_else(|e| std::panic::resume_unwind(e));
                ctx.active.fetch_add(1, Ordering::AcqRel);
                (left, right)
            }
            Err(_) => {
                ctx.release_worker();
                (run(l), run(r))
            }
        }
    });
    let keep = ctx.limits.keep_undecided;
    out.push_str(&left.0);
    st.merge(left.1, keep);
    out.push_str(&right.0);
    st.merge(right.1, keep);
}

/// The outcome of a proof run.
#[derive(Clone, Debug)]
pub struct Proof {
    pub region: Region,
    /// The bisection tree in preorder (see the module documentation).
    pub tree: String,
    pub stats: Stats,
    pub elapsed_seconds: f64,
    pub threads: usize,
    pub evidence: Evidence,
}

impl Proof {
    /// Every leaf decided.
    pub fn proved(&self) -> bool {
        self.stats.undecided_count == 0
    }
}

/// Run the branch-and-bound over the region.
pub fn prove(region: &Region, limits: &Limits) -> Proof {
    let start = Instant::now();
    let threads = limits.threads.max(1);
    let ctx = Ctx {
        root_wid: region.root.map(|c| c.wid()),
        limits: Limits {
            threads,
            ..limits.clone()
        },
        active: AtomicUsize::new(1),
        examined: AtomicU64::new(0),
    };
    let mut tree = String::new();
    let mut stats = Stats::new();
    solve(&ctx, region.root, 0, &mut tree, &mut stats);
    Proof {
        region: region.clone(),
        tree,
        stats,
        elapsed_seconds: start.elapsed().as_secs_f64(),
        threads,
        evidence: limits.evidence,
    }
}
