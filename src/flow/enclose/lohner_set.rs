//! The engine's Lohner set `c + B r`, with the parameter generators `b_κ (κ − κ0)` and
//! `b_κκ (κ − κ0)²` and an optional inner set carried through the same run.

use super::*;

/// The set `c + B r + b_κ Δ + b_κκ Δ²` of Lohner's method.
///
/// `Δ` is the exact enclosure of `κ − κ0` for the parameter direction of a
/// [`ParameterDirection`] (zero without one): every state of the set belongs to one parameter
/// value, and the generators `b_κ`, `b_κκ` keep that correlation from step to step, to second
/// order, so that a family of solutions over a parameter interval is carried as a thin set
/// rather than as a box.
#[derive(Clone, Debug)]
pub struct LohnerSet {
    pub c: Vector6<f64>,
    pub b: Matrix6<f64>,
    pub r: IVec,
    /// The parameter generator `b_κ`.
    pub bk: Vector6<f64>,
    /// The second-order generator `b_κκ` (of `Δ²`).
    pub bk2: Vector6<f64>,
    /// `Δ ∋ κ − κ0`.
    pub dk: I,
    /// The offsets `r` of a second set with the same centre, basis and generators (so the same
    /// pairing of states with parameter values), carried through the same run: one run then
    /// encloses `H` over both (the thin tube `G(0, κ)` inside a continuation's tube). Every
    /// enclosure of the run (hulls, a-priori boxes, the crossing's checks) covers it too.
    pub inner: Option<IVec>,
}

impl LohnerSet {
    /// The box `[x0]` itself as a Lohner set: centre `mid`, `B = I`, `r = [x0] − mid`.
    pub fn from_box(x0: &IVec) -> Self {
        let c = Vector6::from_fn(|i, _| x0[i].mid());
        let r = std::array::from_fn(|i| x0[i] - I::point(c[i]));
        LohnerSet {
            c,
            b: Matrix6::identity(),
            r,
            bk: Vector6::zeros(),
            bk2: Vector6::zeros(),
            dk: I::zero(),
            inner: None,
        }
    }

    /// This set with the box `inner` carried beside it as [`Self::inner`] (its offsets about
    /// this set's centre, the same generators and `Δ`).
    pub fn with_inner(mut self, inner: &IVec) -> Self {
        self.inner = Some(std::array::from_fn(|i| inner[i] - I::point(self.c[i])));
        self
    }

    /// The inner set as a set of its own (its offsets as `r`).
    pub fn inner_set(&self) -> Option<LohnerSet> {
        self.inner.map(|r| LohnerSet {
            r,
            inner: None,
            ..self.clone()
        })
    }

    /// The box `[x0]` moved along `b_κ (κ − κ0)`: the set `{x + b_κ (κ − κ0)}` for
    /// `κ − κ0 ∈ Δ`.
    pub fn from_box_along(x0: &IVec, bk: [f64; 6], dk: I) -> Self {
        LohnerSet {
            bk: Vector6::from_fn(|i, _| bk[i]),
            dk,
            ..Self::from_box(x0)
        }
    }

    /// The hull joined with the centre line `c + b_κ Δ`: the Taylor polynomial is taken at `c`
    /// and the mean-value form passes through `c + b_κ Δ`, so the a-priori enclosure and the
    /// Jacobians must cover those points too (rounding may leave `0 ∉ r`).
    /// With an [`Self::inner`] set, its hull is joined too.
    pub fn hull_with_centre(&self) -> IVec {
        let h = self.hull();
        let curve = self.curve();
        let mut out: IVec = std::array::from_fn(|i| h[i].hull(curve[i]).hull(I::point(self.c[i])));
        if let Some(inner) = self.inner_set() {
            let hi = inner.hull();
            out = std::array::from_fn(|i| out[i].hull(hi[i]));
        }
        out
    }

    /// The hull of `c + B r` (without the generator), joined with `c` (and with the
    /// [`Self::inner`] set's `c + B r`).
    pub fn hull_without_generator(&self) -> IVec {
        let of = |r: &IVec| -> IVec { std::array::from_fn(|i| self.basis_row(r, i)) };
        let mut out = of(&self.r);
        if let Some(inner) = &self.inner {
            let hi = of(inner);
            out = std::array::from_fn(|i| out[i].hull(hi[i]));
        }
        std::array::from_fn(|i| out[i].hull(I::point(self.c[i])))
    }

    /// `(c + B r)_i`.
    pub(super) fn basis_row(&self, r: &IVec, i: usize) -> I {
        let mut s = I::point(self.c[i]);
        for j in 0..6 {
            s += I::point(self.b[(i, j)]) * r[j];
        }
        s
    }

    /// The interval hull `c + B r + b_κ Δ`.
    pub fn hull(&self) -> IVec {
        std::array::from_fn(|i| {
            self.basis_row(&self.r, i)
                + I::point(self.bk[i]) * self.dk
                + I::point(self.bk2[i]) * self.dk.sqr()
        })
    }

    /// The centre curve `c + b_κ Δ + b_κκ Δ²` over `Δ ∈ dk`, as a box.
    pub fn curve(&self) -> IVec {
        std::array::from_fn(|i| {
            I::point(self.c[i])
                + I::point(self.bk[i]) * self.dk
                + I::point(self.bk2[i]) * self.dk.sqr()
        })
    }

    /// The curve's tangent `b_κ + 2 b_κκ Δ` over `Δ ∈ dk`.
    pub fn curve_tangent(&self) -> IVec {
        std::array::from_fn(|i| I::point(self.bk[i]) + I::point(2.0 * self.bk2[i]) * self.dk)
    }
}
