//! The stance foot's normal force over the half step, from the engine's step records: bounds of
//! its minimum, refined where it matters.

use super::*;

impl MapEnclosure {
    /// `[lo, hi]` enclosing the minimum of the stance normal force over `[0, t*]`, for every
    /// initial state in the box.
    ///
    /// From the steps' a-priori boxes: `lo` is the smallest lower bound over all steps (and the
    /// section), `hi` the smallest upper bound at the steps' starts and over whole steps. When
    /// that does not decide the sign of the minimum, the steps whose lower bound reaches 0 are
    /// refined ([`Self::refine_normal_force`]): `lo` rises to the refined lower bound and `hi`
    /// falls to the smallest value at times certainly before the crossing.
    pub fn normal_force_min(&self, p: &Params<I>) -> [f64; 2] {
        let b = self.normal_force_bounds(p);
        [b.lo, b.hi]
    }

    /// [`Self::normal_force_min`] with, when the refinement finds one, a time at which the
    /// normal force is certainly negative (before the crossing).
    pub fn normal_force_bounds(&self, p: &Params<I>) -> NormalForceBounds {
        let at_section = model::ground_reaction(p, &self.state_at_section)[1];
        let mut lo = at_section.inf();
        let mut hi = at_section.sup();
        for s in &self.steps {
            lo = lo.min(s.normal_force.inf());
            hi = hi.min(s.normal_force.sup()).min(s.normal_force_start.sup());
        }
        let crude = NormalForceBounds {
            lo,
            hi,
            negative_at: None,
        };
        if lo > 0.0 || hi < 0.0 || !lo.is_finite() || !hi.is_finite() {
            return crude;
        }
        self.refine_normal_force(p, crude, at_section.inf())
    }

    /// The refinement of [`Self::normal_force_min`]: each step `[t0, t0 + h]` whose normal force
    /// may reach 0 is cut adaptively into pieces `S = [a, b]` (budgeted; steering only).
    ///
    /// # Soundness
    ///
    /// For `s ∈ [0, h]`, every solution satisfies `x(t0 + s) ∈ Σ_{k≤p} X_k s^k + Z s^(p+1)`, with
    /// `X_k` the Taylor coefficients over the hull at the step's start and `Z` the order-(p+1)
    /// coefficient over the a-priori box (Lagrange remainder), so the polynomial over `S`
    /// encloses the states `X(S)` on the piece, and at the point `m` the states `X(m)`. By the
    /// mean-value theorem in time, `N(x(t0 + s)) ∈ N(X(m)) + (∇N · f)(X(S)) (S − m)` for `s ∈ S`
    /// (`∇N` by duals, `f` the field); intersected with `N(X(S))`, that bounds `N` on the piece
    /// from below. An upper bound of the minimum is `N(X(m))` at any `m` certainly before the
    /// crossing (`t0 + m ≤ inf t*`). Pieces not cut further keep their bound, so `lo` is a lower
    /// bound over every step, and `hi` never exceeds the unrefined one.
    pub fn refine_normal_force(
        &self,
        p: &Params<I>,
        crude: NormalForceBounds,
        at_section: f64,
    ) -> NormalForceBounds {
        self.refine_recording(p, crude, at_section, &mut None)
    }

    /// The pieces the refinement ends with, `(time, lower bound of the normal force over it)`,
    /// for every step whose own lower bound reaches 0 (a diagnostic; tests check each bound
    /// against the force along an independent trajectory).
    pub fn normal_force_pieces(&self, p: &Params<I>) -> Vec<(I, f64)> {
        let at_section = model::ground_reaction(p, &self.state_at_section)[1];
        let crude = NormalForceBounds {
            lo: f64::NEG_INFINITY,
            hi: f64::INFINITY,
            negative_at: None,
        };
        let mut pieces = Some(Vec::new());
        self.refine_recording(p, crude, at_section.inf(), &mut pieces);
        pieces.unwrap_or_default()
    }

    pub(super) fn refine_recording(
        &self,
        p: &Params<I>,
        crude: NormalForceBounds,
        at_section: f64,
        pieces: &mut Option<Vec<(I, f64)>>,
    ) -> NormalForceBounds {
        const MAX_DEPTH: usize = 22;
        let mut budget = 4000usize;
        let ws = crate::flow::taylor::WalkerSeries::new();
        let order = self.order;
        let pd: Params<Dual<I, 6>> = p.clone().map(Dual::constant);
        let mut lo = at_section;
        let mut hi = crude.hi;
        let mut negative_at: Option<(I, I)> = None;
        for step in &self.steps {
            let crude_step = step.normal_force.inf();
            if crude_step > 0.0 {
                lo = lo.min(crude_step);
                continue;
            }
            let xs = ws.series(p, &step.hull, order);
            let z = ws.series(p, &step.apriori, order + 1).coef[order + 1];
            let states = |t: I| -> IVec {
                let poly = xs.eval(&t, order);
                let tp = pow_interval(t, order + 1);
                std::array::from_fn(|i| poly[i] + z[i] * tp)
            };
            // Offsets `m` from the step's start up to this are certainly before the crossing
            // (the difference's lower bound, rounded down).
            let before_crossing = (I::point(self.crossing_time.inf()) - step.t).inf();
            let mut step_lo = f64::INFINITY;
            let mut stack = vec![(0.0, step.h, 0usize)];
            while let Some((a, b, depth)) = stack.pop() {
                let (Some(piece), m) = (I::new(a, b), 0.5 * (a + b)) else {
                    step_lo = f64::NEG_INFINITY;
                    break;
                };
                let over = states(piece);
                let at_m = model::ground_reaction(p, &states(I::point(m)))[1];
                if m <= before_crossing && at_m.sup() < hi {
                    hi = at_m.sup();
                    if at_m.is_certainly_negative() {
                        negative_at = Some((step.t + I::point(m), at_m));
                    }
                }
                let seeds: [Dual<I, 6>; 6] = std::array::from_fn(|i| Dual::variable(over[i], i));
                let grad = model::ground_reaction(&pd, &seeds)[1].d;
                let field = ws.series(p, &over, 1).coef[1];
                let rate = (0..6).fold(I::zero(), |acc, i| acc + grad[i] * field[i]);
                let mean_value = at_m + rate * (piece - I::point(m));
                let direct = model::ground_reaction(p, &over)[1];
                let bound = mean_value.inf().max(direct.inf());
                if bound > 0.0 || depth >= MAX_DEPTH || budget == 0 || bound.is_nan() {
                    let bound = if bound.is_nan() {
                        f64::NEG_INFINITY
                    } else {
                        bound
                    };
                    step_lo = step_lo.min(bound);
                    if let Some(v) = pieces.as_mut() {
                        v.push((step.t + piece, bound));
                    }
                } else {
                    budget -= 1;
                    stack.push((a, m, depth + 1));
                    stack.push((m, b, depth + 1));
                }
            }
            lo = lo.min(step_lo.max(crude_step));
        }
        NormalForceBounds {
            lo: lo.max(crude.lo),
            hi,
            negative_at,
        }
    }
}

/// Bounds of the minimum of the stance normal force over `[0, t*]` (see
/// [`MapEnclosure::normal_force_bounds`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalForceBounds {
    pub lo: f64,
    pub hi: f64,
    /// A time (enclosed) certainly before the crossing, and the normal force there, certainly
    /// negative for every initial state in the box.
    pub negative_at: Option<(I, I)>,
}
