//! The gait's step-to-step map in floating point: the f64 gait, the smooth flow's linearisation
//! over one step ([`monodromy`]), perturbation sweeps of the hybrid walk ([`sweep`]), the fits of
//! the square-root law and of the jump ([`fit`]), and the numerical verdict they support.
//! Approximate throughout; what the validated enclosures prove about the same questions is in
//! [`crate::prove::stability`], whose module documentation explains why the classical Floquet
//! multipliers do not decide the gait's stability (the swing foot touches down tangentially).

use crate::arith::dual::Dual;
use crate::arith::scalar::Scalar;
use crate::flow::step::jorba_zou_step;
use crate::flow::taylor::{Jet, WalkerSeries};
use crate::models::gomes_ruina::params::ParamFile;
use crate::models::gomes_ruina::{self as model, Params, State};
use crate::studies::hybrid::{self, HybridSettings, Walk};
use crate::studies::search::{self, Approx, SearchError, TaylorControl};
use serde::Serialize;

/// The gait to perturb: the f64 root of the parameter file (Newton from the guess). It lies in
/// the certified box; the f64 studies use it, the certified statements the box.
#[derive(Clone, Debug)]
pub struct Gait {
    pub params: Params<f64>,
    pub aw: [f64; 2],
    pub half_period: f64,
    /// The symmetric double-support state `x*`.
    pub x0: State<f64>,
    pub energy: f64,
}

impl Gait {
    /// Newton on `H` (f64 Taylor) from the file's guess.
    ///
    /// # Errors
    /// When Newton does not converge.
    pub fn find(pf: &ParamFile, ws: &WalkerSeries) -> Result<Gait, SearchError> {
        let p = pf.params_f64();
        let root = search::newton(
            pf.guess_f64(),
            pf.search.max_iterations,
            pf.search.tolerance,
            &|aw| search::shooting_map_taylor(ws, &p, aw, &TaylorControl::default()),
        )?;
        let x0 = model::symmetric_initial_state(root.aw[0], root.aw[1]);
        Ok(Gait {
            energy: model::energy(&p, &x0),
            params: p,
            aw: root.aw,
            half_period: root.map.half_period,
            x0,
        })
    }

    /// The period `2 t*`.
    pub fn period(&self) -> f64 {
        2.0 * self.half_period
    }
}

/// A perturbation direction, named after the perturbed quantity of the initial state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// `θ̇3(0) = w + δ`.
    TorsoRate,
    /// `a + δ` in both legs: `θ1 = a + δ`, `θ2 = −(a + δ)`.
    HalfPhi,
    /// `θ̇1(0) = θ̇2(0) = δ`.
    LegRates,
    /// `θ̇1(0) = δ`.
    StanceRate,
}

impl Direction {
    pub const ALL: [Direction; 4] = [
        Direction::TorsoRate,
        Direction::HalfPhi,
        Direction::LegRates,
        Direction::StanceRate,
    ];

    /// The name used on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Direction::TorsoRate => "torso_rate",
            Direction::HalfPhi => "half_phi",
            Direction::LegRates => "leg_rates",
            Direction::StanceRate => "stance_rate",
        }
    }

    /// Parse a name.
    pub fn from_name(s: &str) -> Option<Direction> {
        Direction::ALL.into_iter().find(|d| d.name() == s)
    }

    /// The direction `d` in the state space: the initial state is `x* + δ d`.
    pub fn vector(self) -> State<f64> {
        match self {
            Direction::TorsoRate => [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
            Direction::HalfPhi => [1.0, -1.0, 0.0, 0.0, 0.0, 0.0],
            Direction::LegRates => [0.0, 0.0, 0.0, 1.0, 1.0, 0.0],
            Direction::StanceRate => [0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
        }
    }

    /// `x + δ d`.
    pub fn perturb(self, x: &State<f64>, delta: f64) -> State<f64> {
        let d = self.vector();
        std::array::from_fn(|i| x[i] + delta * d[i])
    }

    pub fn index(self) -> usize {
        Direction::ALL
            .iter()
            .position(|d| *d == self)
            .expect("listed")
    }
}

/// The state after time `duration` of the single-stance flow (f64 Taylor steering, any
/// approximate scalar: doubles for states, duals for derivatives).
pub fn flow_for<C: Approx>(
    ws: &WalkerSeries,
    p: &Params<C>,
    x0: &State<C>,
    duration: f64,
    ctl: &TaylorControl,
) -> State<C> {
    let order = ctl.order();
    let mut x = x0.clone();
    let mut t = 0.0;
    while t < duration {
        let s = ws.series(p, &x, order);
        let h = jorba_zou_step(&s, order, ctl.tolerance).min(duration - t);
        x = s.eval(&C::from_exact(h), order);
        t += h;
    }
    x
}

/// The gait's data at touchdown and the first-order effect of each perturbation (f64; the
/// derivatives are exact variational derivatives from duals).
#[derive(Clone, Debug, Serialize)]
pub struct FirstOrder {
    /// The foot height near touchdown, `h(2t* + s) ≈ A s² + B s³`.
    pub quadratic: f64,
    pub cubic: f64,
    /// The foot's velocity and acceleration vector at `2t*`.
    pub foot_velocity: [f64; 2],
    pub acceleration: [f64; 2],
    pub acceleration_norm: f64,
    /// `−A/B`: where the cubic model of `h` returns to zero after the tangency.
    pub cubic_return_estimate: f64,
    /// Per direction (order of [`Direction::ALL`]): `c0 = −∂(min h)/∂δ`; the foot crosses the
    /// ground for `c0 δ > 0`.
    pub c0: [f64; 4],
    /// `k = |α| √(|c0|/A)`.
    pub k_predicted: [f64; 4],
}

/// Compute [`FirstOrder`] at the gait.
pub fn first_order(ws: &WalkerSeries, g: &Gait) -> FirstOrder {
    let ctl = TaylorControl::default();
    let p4: Params<Dual<f64, 4>> = g.params.map(Dual::constant);
    let x: State<Dual<f64, 4>> = std::array::from_fn(|i| Dual {
        v: g.x0[i],
        d: std::array::from_fn(|j| Direction::ALL[j].vector()[i]),
    });
    let xe = flow_for(ws, &p4, &x, g.period(), &ctl);
    let h = model::swing_foot_height(&p4, &xe);
    let c0: [f64; 4] = std::array::from_fn(|j| -h.d[j]);
    let xe: State<f64> = std::array::from_fn(|i| xe[i].v);
    let p = &g.params;
    let acc = model::accelerations(p, &xe);
    let alpha = model::swing_foot_acceleration_with(p, &xe, &acc);
    let order = ctl.order();
    let s = ws.series(p, &xe, order);
    let col = |i: usize| Jet((0..=order).map(|k| s.coef[k][i]).collect::<Vec<f64>>());
    let (_, c1) = col(0).sin_cos();
    let (_, c2) = col(1).sin_cos();
    let hj: Vec<f64> = (0..=order)
        .map(|k| p.leg_length * (c1.0[k] - c2.0[k]))
        .collect();
    let a = alpha[1] / 2.0;
    let norm = alpha[0].hypot(alpha[1]);
    FirstOrder {
        quadratic: a,
        cubic: hj[3],
        foot_velocity: model::swing_foot_velocity(p, &xe),
        acceleration: alpha,
        acceleration_norm: norm,
        cubic_return_estimate: -a / hj[3],
        k_predicted: std::array::from_fn(|j| norm * (c0[j].abs() / a).sqrt()),
        c0,
    }
}

/// The monodromy of the smooth single-stance flow over one full step with the legs relabelled,
/// `S DΦ_{2t*}(x*)`. **Not** the linearisation of the step-to-step map (which does not exist at
/// the gait): the linearisation of a collisionless continuation through the tangential touchdown.
#[derive(Clone, Debug, Serialize)]
pub struct Monodromy {
    pub matrix: [[f64; 6]; 6],
    /// Eigenvalues as `[re, im]`.
    pub eigenvalues: Vec<[f64; 2]>,
    pub spectral_radius: f64,
    pub note: &'static str,
}

/// Compute [`Monodromy`] (f64 variational equations from duals).
pub fn monodromy(ws: &WalkerSeries, g: &Gait) -> Monodromy {
    let p6: Params<Dual<f64, 6>> = g.params.map(Dual::constant);
    let x: State<Dual<f64, 6>> = std::array::from_fn(|i| Dual::variable(g.x0[i], i));
    let xe = flow_for(ws, &p6, &x, g.period(), &TaylorControl::default());
    let xe = hybrid::relabel(&xe);
    let matrix: [[f64; 6]; 6] = std::array::from_fn(|i| xe[i].d);
    let m = nalgebra::Matrix6::from_fn(|i, j| matrix[i][j]);
    let ev = m.complex_eigenvalues();
    let mut eigenvalues: Vec<[f64; 2]> = ev.iter().map(|c| [c.re, c.im]).collect();
    eigenvalues.sort_by(|a, b| {
        b[0].hypot(b[1])
            .partial_cmp(&a[0].hypot(a[1]))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let spectral_radius = eigenvalues
        .iter()
        .map(|e| e[0].hypot(e[1]))
        .fold(0.0, f64::max);
    Monodromy {
        matrix,
        eigenvalues,
        spectral_radius,
        note:
            "linearisation of the smooth single-stance flow over one step (relabelled), continued \
               through the tangential touchdown without a collision; not the step-to-step map, \
               which is not differentiable (and on one side not continuous) at the gait, so these \
               are not Floquet multipliers of the walker",
    }
}

/// One perturbed walk.
#[derive(Clone, Debug, Serialize)]
pub struct Run {
    pub direction: Direction,
    pub delta: f64,
    pub walk: Walk,
}

/// Simulate `n_steps` steps from `x* + δ d`.
pub fn perturb(
    ws: &WalkerSeries,
    g: &Gait,
    direction: Direction,
    delta: f64,
    n_steps: usize,
    s: &HybridSettings,
) -> Run {
    let x = direction.perturb(&g.x0, delta);
    Run {
        direction,
        delta,
        walk: hybrid::walk(ws, &g.params, &x, &g.x0, n_steps, s),
    }
}

/// The default sweep sizes `10^-2, …, 10^-11`.
pub fn default_sizes() -> Vec<f64> {
    (2..=11).map(|k| 10f64.powi(-k)).collect()
}

/// Every direction, every size, both signs.
pub fn sweep(
    ws: &WalkerSeries,
    g: &Gait,
    directions: &[Direction],
    sizes: &[f64],
    n_steps: usize,
    s: &HybridSettings,
) -> Vec<Run> {
    let mut runs = Vec::new();
    for &d in directions {
        for sign in [1.0, -1.0] {
            for &size in sizes {
                runs.push(perturb(ws, g, d, sign * size.abs(), n_steps, s));
            }
        }
    }
    runs
}

/// The square-root law of one direction, fitted on the crossing side.
#[derive(Clone, Debug, Serialize)]
pub struct SqrtLaw {
    pub direction: Direction,
    /// The sign of δ on which the foot crosses the ground near the tangency.
    pub crossing_side: f64,
    /// `v ≈ k √|δ|`: the fit with the exponent fixed at ½ (geometric mean of `v/√|δ|`).
    pub k: f64,
    /// The exponent of a free power-law fit `v ≈ K |δ|^e`.
    pub exponent: f64,
    /// `ΔE ≈ E_k |δ|^{E_e}` (the energy lost at that collision).
    pub energy_exponent: f64,
    pub energy_coefficient: f64,
    /// The theory's `k = |α| √(|c0|/A)` from [`FirstOrder`].
    pub k_predicted: f64,
    pub c0: f64,
    /// The fitted sizes `[min, max]` of `|δ|`, the number of decades and of points.
    pub delta_range: [f64; 2],
    pub decades: f64,
    pub points: usize,
}

/// The jump on the other side of one direction.
#[derive(Clone, Debug, Serialize)]
pub struct Jump {
    pub direction: Direction,
    pub delta: f64,
    /// Touchdown time after the tangency, `T − 2t*`.
    pub landing_delay: f64,
    pub impact_speed: f64,
    pub energy_lost: f64,
    /// The deviation after the collision.
    pub deviation: f64,
}

fn fit_line(pts: &[(f64, f64)]) -> (f64, f64) {
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let slope = sxy / sxx;
    (slope, my - slope * mx)
}

/// Fit the square-root law per direction over the crossing-side runs with `|δ| ≤ fit_max` whose
/// first touchdown came before `2t*` (the near-tangential crossing), and collect the jumps on
/// the other side (the smallest `|δ|` there). Directions with fewer than three points get no
/// fit.
pub fn fit(runs: &[Run], g: &Gait, fo: &FirstOrder, fit_max: f64) -> (Vec<SqrtLaw>, Vec<Jump>) {
    let mut laws = Vec::new();
    let mut jumps = Vec::new();
    for d in Direction::ALL {
        let j = d.index();
        let side = if fo.c0[j] >= 0.0 { 1.0 } else { -1.0 };
        let crossing: Vec<(f64, hybrid::StepOutcome)> = runs
            .iter()
            .filter(|r| r.direction == d && r.delta * side > 0.0 && r.delta.abs() <= fit_max)
            .filter_map(|r| r.walk.steps.first().map(|s| (r.delta.abs(), s.clone())))
            .filter(|(_, s)| s.duration < g.period() && s.impact_speed > 0.0)
            .collect();
        if crossing.len() >= 3 {
            let v: Vec<(f64, f64)> = crossing
                .iter()
                .map(|(dl, s)| (dl.ln(), s.impact_speed.ln()))
                .collect();
            let e: Vec<(f64, f64)> = crossing
                .iter()
                .filter(|(_, s)| s.energy_lost > 0.0)
                .map(|(dl, s)| (dl.ln(), s.energy_lost.ln()))
                .collect();
            let (slope, _) = fit_line(&v);
            let k = (v.iter().map(|(x, y)| y - 0.5 * x).sum::<f64>() / v.len() as f64).exp();
            let (es, ei) = if e.len() >= 2 {
                fit_line(&e)
            } else {
                (f64::NAN, f64::NAN)
            };
            let lo = crossing.iter().map(|c| c.0).fold(f64::INFINITY, f64::min);
            let hi = crossing.iter().map(|c| c.0).fold(0.0, f64::max);
            laws.push(SqrtLaw {
                direction: d,
                crossing_side: side,
                k,
                exponent: slope,
                energy_exponent: es,
                energy_coefficient: ei.exp(),
                k_predicted: fo.k_predicted[j],
                c0: fo.c0[j],
                delta_range: [lo, hi],
                decades: (hi / lo).log10(),
                points: crossing.len(),
            });
        }
        let other = runs
            .iter()
            .filter(|r| r.direction == d && r.delta * side < 0.0 && !r.walk.steps.is_empty())
            .min_by(|a, b| {
                a.delta
                    .abs()
                    .partial_cmp(&b.delta.abs())
                    .unwrap_or(std::cmp::Ordering::Equal)
            });
        if let Some(r) = other {
            let s = &r.walk.steps[0];
            jumps.push(Jump {
                direction: d,
                delta: r.delta,
                landing_delay: s.duration - g.period(),
                impact_speed: s.impact_speed,
                energy_lost: s.energy_lost,
                deviation: s.deviation,
            });
        }
    }
    (laws, jumps)
}

/// What the runs show, summarised.
#[derive(Clone, Debug, Serialize)]
pub struct Evidence {
    pub runs: usize,
    /// Runs that ended in a fall (or a foot that never landed).
    pub fell: usize,
    /// Collisions before the fall: min and max over the fallen runs.
    pub collisions_before_fall: [usize; 2],
    /// Runs whose deviation after the first collision exceeded `|δ|`.
    pub grew: usize,
    /// The smallest ratio (deviation after the first collision) / `|δ|`.
    pub min_growth: f64,
    /// `max |E − E(0)|` within any single-stance phase of any run.
    pub energy_drift_max: f64,
    /// Runs whose stance foot would unload (always reported, never the end of a walk).
    pub stance_unloads: usize,
}

/// Summarise the runs.
pub fn evidence(runs: &[Run]) -> Evidence {
    let fell: Vec<&Run> = runs.iter().filter(|r| r.walk.end.is_fall()).collect();
    let coll: Vec<usize> = fell.iter().map(|r| r.walk.steps.len()).collect();
    let growth: Vec<f64> = runs
        .iter()
        .map(|r| {
            r.walk
                .steps
                .first()
                .map(|s| s.deviation / r.delta.abs())
                .unwrap_or(f64::INFINITY)
        })
        .collect();
    Evidence {
        runs: runs.len(),
        fell: fell.len(),
        collisions_before_fall: [
            coll.iter().copied().min().unwrap_or(0),
            coll.iter().copied().max().unwrap_or(0),
        ],
        grew: growth.iter().filter(|g| **g > 1.0).count(),
        min_growth: growth.iter().copied().fold(f64::INFINITY, f64::min),
        energy_drift_max: runs
            .iter()
            .flat_map(|r| r.walk.steps.iter().map(|s| s.energy_drift))
            .fold(0.0, f64::max),
        stance_unloads: runs
            .iter()
            .filter(|r| r.walk.steps.iter().any(|s| s.stance_unloads))
            .count(),
    }
}

/// The stability verdict.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    Unstable,
    Stable,
    Undecided,
}

impl Verdict {
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Unstable => "unstable",
            Verdict::Stable => "stable",
            Verdict::Undecided => "undecided",
        }
    }
}

/// The numerical verdict from the runs: unstable if every run fell and every deviation grew at
/// the first collision; stable if no run fell and every run ended closer to the gait than it
/// started; otherwise undecided.
pub fn numerical_verdict(e: &Evidence, runs: &[Run]) -> Verdict {
    if e.runs == 0 {
        return Verdict::Undecided;
    }
    if e.fell == e.runs && e.grew == e.runs {
        return Verdict::Unstable;
    }
    let closer = runs.iter().all(|r| {
        !r.walk.end.is_fall()
            && r.walk
                .steps
                .last()
                .is_some_and(|s| s.deviation < r.walk.initial_deviation)
    });
    if closer {
        Verdict::Stable
    } else {
        Verdict::Undecided
    }
}
