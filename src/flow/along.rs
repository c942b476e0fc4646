//! A model's condition quantities along the orbit segment of one map application: bounds of
//! their minima and proofs that they turn negative ([`AlongBounds`]), from the validated steps.
//!
//! Each step contributes its span of times with the set over it as a Taylor form,
//! `x(τ) ∈ T(c, τ) + x_p(U) τ^p + S` (`S = J(span) B r`, the set's spread over the whole span,
//! which holds its spread over every part of it). A quantity `q` is enclosed over a span by
//! evaluating it over that form, which overestimates less over shorter times, and on a short
//! piece also by the mean value form in time, `q(x(τ_m)) + (∇q · f)(x(τ)) (τ − τ_m)`, tight
//! where `q` varies slowly along the flow. Refining costs evaluations, so it is spent where it
//! can matter (steering: every enclosure used is sound either way): branch and bound on the
//! lower bound (the enclosure with the least lower bound is refined until it is final), and,
//! where no failure is proved yet, the enclosures whose sign is open and whose midpoint is
//! negative.

use crate::arith::interval::Interval as I;
use crate::flow::series::{eval, eval_jacobian, horner};
use crate::models::model::{ModelTapes, Where};

/// How many pieces a span is split into when refined.
const PIECES: usize = 8;

/// Bounds of one quantity `q(x(t))` along the segment `t ∈ [0, τ]` of the orbit from every
/// initial state of the set to its counted crossing at `τ`.
#[derive(Clone, Debug, PartialEq)]
pub struct AlongBounds {
    /// A lower bound of `min q` over the segment: the least lower bound over enclosures that
    /// cover it (every step, the last one up to the crossing time's upper end, and the crossing).
    pub lo: f64,
    /// An upper bound of `min q`: the least upper bound over enclosures at times certainly on
    /// the segment (step starts, whole steps before the last, the crossing point).
    pub hi: f64,
    /// The enclosure with the least upper bound among those certainly negative at times
    /// certainly on the segment, as `(time, value)`: a proof that the quantity is negative
    /// somewhere on the segment, for every initial state of the set.
    pub negative: Option<(I, I)>,
}

impl AlongBounds {
    fn new() -> Self {
        AlongBounds {
            lo: f64::INFINITY,
            hi: f64::INFINITY,
            negative: None,
        }
    }

    /// Take in an enclosure `value` of `q` over the times `time`: one that covers part of the
    /// segment (`on_segment = false`: it may also hold times past the crossing) or one at times
    /// certainly on it.
    fn note(&mut self, time: I, value: I, on_segment: bool) {
        self.lo = self.lo.min(value.inf());
        if on_segment {
            self.hi = self.hi.min(value.sup());
            let deeper = self
                .negative
                .as_ref()
                .is_none_or(|(_, v)| value.sup() < v.sup());
            if value.sup() < 0.0 && value.inf().is_finite() && deeper {
                self.negative = Some((time, value));
            }
        }
    }

    /// Both segments' bounds: the first followed by the second, which starts at `offset` (an
    /// iterated map).
    pub(crate) fn then(&self, next: &AlongBounds, offset: I) -> AlongBounds {
        let mut b = self.clone();
        b.lo = b.lo.min(next.lo);
        b.hi = b.hi.min(next.hi);
        if let Some((t, v)) = next.negative {
            b.note(t + offset, v, true);
        }
        b
    }
}

/// One step's span of times and the set over it.
#[derive(Clone, Debug)]
struct Span {
    /// The step's start time.
    start: I,
    /// The span `[from, to]` in the step's local time.
    from: f64,
    to: f64,
    on_segment: bool,
    /// The centre's Taylor coefficients and the remainder coefficient `x_p(U)`.
    centre: Vec<Vec<I>>,
    remainder: Vec<I>,
    /// `J(span) B r`.
    spread: Vec<I>,
    /// The set over the whole span.
    set: Vec<I>,
    /// The quantities over the whole span.
    direct: Vec<I>,
}

/// A piece of a refined span: its local times, the quantities over it directly, and (once
/// refined) intersected with the mean value form.
#[derive(Clone, Debug)]
struct Piece {
    tau: I,
    direct: Vec<I>,
    refined: Option<Vec<I>>,
}

impl Piece {
    fn value(&self, k: usize) -> I {
        self.refined.as_ref().map_or(self.direct[k], |r| r[k])
    }
}

/// The quantities met along one application of the map.
#[derive(Clone, Debug, Default)]
pub(crate) struct Along {
    /// `(time, values)` at thin times: step starts and the crossing.
    points: Vec<(I, Vec<I>)>,
    spans: Vec<Span>,
}

/// The evaluation context: the model, its parameters, the Taylor order.
pub(crate) struct Quantities<'a> {
    pub tapes: &'a ModelTapes,
    pub params: &'a [I],
    pub order: usize,
}

impl Quantities<'_> {
    fn state(&self, span: &Span, tau: I) -> Vec<I> {
        let p = self.order;
        let taup = (0..p).fold(I::point(1.0), |a, _| a * tau);
        let centre = horner(&span.centre, p, &tau);
        (0..self.tapes.dim())
            .map(|i| centre[i] + span.remainder[i] * taup + span.spread[i])
            .collect()
    }

    fn values(&self, x: &[I]) -> Vec<I> {
        eval(&self.tapes.condition_values, self.params, x)
    }

    fn pieces(&self, span: &Span) -> Vec<Piece> {
        let width = (span.to - span.from) / PIECES as f64;
        (0..PIECES)
            .filter_map(|k| {
                let lo = span.from + k as f64 * width;
                let hi = if k + 1 == PIECES {
                    span.to
                } else {
                    span.from + (k + 1) as f64 * width
                };
                let tau = I::new(lo.min(hi), hi)?;
                Some(Piece {
                    tau,
                    direct: self.values(&self.state(span, tau)),
                    refined: None,
                })
            })
            .collect()
    }

    /// The mean value form in time over a piece, intersected with its direct enclosure.
    fn refine(&self, span: &Span, piece: &Piece) -> Vec<I> {
        let over = self.state(span, piece.tau);
        let mid = I::point(piece.tau.mid());
        let at_mid = self.values(&self.state(span, mid));
        let (_, grad) = eval_jacobian(&self.tapes.condition_values, self.params, &over);
        let f = eval(&self.tapes.field, self.params, &over);
        (0..piece.direct.len())
            .map(|k| {
                let rate = (grad[k].iter().zip(&f)).fold(I::point(0.0), |s, (&g, &v)| s + g * v);
                piece.direct[k]
                    .intersect(at_mid[k] + rate * (piece.tau - mid))
                    .unwrap_or(piece.direct[k])
            })
            .collect()
    }
}

/// An enclosure of the current partition: a point, a whole span, or a piece of a split one.
#[derive(Clone, Copy, Debug)]
enum Leaf {
    Point(usize),
    Span(usize),
    Piece(usize, usize),
}

impl Along {
    /// Take in the quantities at a thin time (a step start, the crossing).
    pub(crate) fn point(&mut self, time: I, values: Vec<I>) {
        self.points.push((time, values));
    }

    /// Take in a step's span `[from, to]` (local times) starting at `start`, at times
    /// certainly on the segment or only covering it, with the set's Taylor form over it.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn span(
        &mut self,
        q: &Quantities,
        start: I,
        (from, to): (f64, f64),
        on_segment: bool,
        centre: &[Vec<I>],
        remainder: &[I],
        spread: Vec<I>,
    ) {
        let Some(whole) = I::new(from, to) else {
            return;
        };
        let mut span = Span {
            start,
            from,
            to,
            on_segment,
            centre: centre.to_vec(),
            remainder: remainder.to_vec(),
            spread,
            set: Vec::new(),
            direct: Vec::new(),
        };
        span.set = q.state(&span, whole);
        span.direct = q.values(&span.set);
        self.spans.push(span);
    }

    /// The set over each span with the span's times, in time order: together they enclose
    /// the orbit from every initial state over the whole segment (and past the crossing up to
    /// the crossing time's upper end).
    pub(crate) fn sets(&self) -> Vec<(I, Vec<I>)> {
        self.spans
            .iter()
            .map(|s| (s.start + I::new(s.from, s.to).expect("span"), s.set.clone()))
            .collect()
    }

    /// Each quantity's bounds, refined where it matters (module documentation).
    pub(crate) fn bounds(&self, q: &Quantities) -> Vec<AlongBounds> {
        let mut split: Vec<Option<Vec<Piece>>> = vec![None; self.spans.len()];
        let count = q.tapes.conditions.len();
        let leaves = |split: &[Option<Vec<Piece>>]| -> Vec<Leaf> {
            let mut out: Vec<Leaf> = (0..self.points.len()).map(Leaf::Point).collect();
            for (i, s) in split.iter().enumerate() {
                match s {
                    None => out.push(Leaf::Span(i)),
                    Some(p) => out.extend((0..p.len()).map(|j| Leaf::Piece(i, j))),
                }
            }
            out
        };
        let value = |split: &[Option<Vec<Piece>>], leaf: Leaf, k: usize| -> (I, bool) {
            match leaf {
                Leaf::Point(i) => (self.points[i].1[k], true),
                Leaf::Span(i) => (self.spans[i].direct[k], false),
                Leaf::Piece(i, j) => {
                    let p = &split[i].as_ref().expect("split")[j];
                    (p.value(k), p.refined.is_some())
                }
            }
        };
        // Refine a leaf one level: a span into pieces, a piece by the mean value form.
        let deepen = |split: &mut Vec<Option<Vec<Piece>>>, leaf: Leaf| match leaf {
            Leaf::Point(_) => {}
            Leaf::Span(i) => split[i] = Some(q.pieces(&self.spans[i])),
            Leaf::Piece(i, j) => {
                let refined = {
                    let p = &split[i].as_ref().expect("split")[j];
                    q.refine(&self.spans[i], p)
                };
                split[i].as_mut().expect("split")[j].refined = Some(refined);
            }
        };
        for k in 0..count {
            if q.tapes.conditions[k].at != Where::Along {
                continue;
            }
            // Branch and bound on the lower bound: refine the least leaf until it is final.
            loop {
                let least = leaves(&split).into_iter().min_by(|&a, &b| {
                    value(&split, a, k)
                        .0
                        .inf()
                        .total_cmp(&value(&split, b, k).0.inf())
                });
                match least {
                    Some(leaf) if !value(&split, leaf, k).1 => deepen(&mut split, leaf),
                    _ => break,
                }
            }
            // Where no failure is proved, the open leaves on the segment that lean negative
            // (their midpoint below zero), least first.
            let on_segment = |leaf: Leaf| match leaf {
                Leaf::Point(_) => true,
                Leaf::Span(i) | Leaf::Piece(i, _) => self.spans[i].on_segment,
            };
            loop {
                let all = leaves(&split);
                let proved = all
                    .iter()
                    .any(|&l| on_segment(l) && value(&split, l, k).0.sup() < 0.0);
                let open = all
                    .into_iter()
                    .filter(|&l| {
                        let (v, fin) = value(&split, l, k);
                        on_segment(l) && !fin && v.inf() < 0.0 && v.mid() < 0.0
                    })
                    .min_by(|&a, &b| {
                        value(&split, a, k)
                            .0
                            .inf()
                            .total_cmp(&value(&split, b, k).0.inf())
                    });
                match open {
                    Some(leaf) if !proved => deepen(&mut split, leaf),
                    _ => break,
                }
            }
        }
        (0..count)
            .map(|k| {
                let mut b = AlongBounds::new();
                for leaf in leaves(&split) {
                    let (v, _) = value(&split, leaf, k);
                    let (time, on) = match leaf {
                        Leaf::Point(i) => (self.points[i].0, true),
                        Leaf::Span(i) => {
                            let s = &self.spans[i];
                            (s.start + I::new(s.from, s.to).expect("span"), s.on_segment)
                        }
                        Leaf::Piece(i, j) => {
                            let s = &self.spans[i];
                            (
                                s.start + split[i].as_ref().expect("split")[j].tau,
                                s.on_segment,
                            )
                        }
                    };
                    b.note(time, v, on);
                }
                b
            })
            .collect()
    }
}
