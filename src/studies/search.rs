//! The floating-point modes: find and inspect gaits (approximate, never part of a proof).
//!
//! Two integrators for the single-stance flow to the section θ1 = 0:
//!
//! * [`Method::Taylor`], the default: Taylor series of the model's own equations
//!   ([`crate::flow::taylor`]) with Jorba–Zou order and step control (Jorba & Zou, *Experiment. Math.*
//!   14, 2005, §3.2), the last step landed on the section by Newton on the step polynomial, and
//!   the exact Jacobian of the shooting map from dual numbers (variational equations);
//! * [`Method::Rk4`], the paper's: fixed-step classical RK4 with Hénon's change of independent
//!   variable for the last step (Hénon, *Physica D* 5, 1982), and a finite-difference Jacobian.

use crate::arith::dual::Dual;
pub use crate::flow::step::{jorba_zou_step, Approx};
use crate::flow::taylor::{StateSeries, WalkerSeries};
use crate::models::gomes_ruina::{self as model, Params, State};
use thiserror::Error;

/// An approximate value of a scalar, for step control and steering.
/// Why an f64 computation gave no answer.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SearchError {
    #[error("the section θ1 = 0 was never reached before t = {t_max} (θ1 = {theta1:.3e} there)")]
    SectionNotReached { t_max: f64, theta1: f64 },
    #[error("the state became non-finite at t = {t}")]
    NonFinite { t: f64 },
    #[error("the crossing of θ1 = 0 at t = {t} is grazing (θ̇1 = {rate:.3e})")]
    Grazing { t: f64, rate: f64 },
    #[error("Newton did not converge in {iterations} iterations (last |H| = {residual:.3e})")]
    NewtonDiverged { iterations: usize, residual: f64 },
    #[error("the Jacobian of H is singular at ({a}, {w})")]
    SingularJacobian { a: f64, w: f64 },
    #[error("Newton at parameter {kappa} lands {distance:.3e} from the tangent's prediction even for a step of {step:.1e} (a fold, or another branch?)")]
    OffTheBranch {
        kappa: f64,
        distance: f64,
        step: f64,
    },
}

/// Integration method of the f64 modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    Taylor,
    Rk4,
}

/// Jorba–Zou control for the f64 Taylor integrator.
#[derive(Clone, Copy, Debug)]
pub struct TaylorControl {
    /// Local error tolerance (absolute and relative).
    pub tolerance: f64,
    /// Longest integration before giving up on the section.
    pub t_max: f64,
}

impl Default for TaylorControl {
    fn default() -> Self {
        TaylorControl {
            tolerance: 1e-19,
            t_max: 20.0,
        }
    }
}

impl TaylorControl {
    /// Jorba–Zou order: `p = ⌈−ln(ε)/2⌉ + 1`.
    pub fn order(&self) -> usize {
        ((-self.tolerance.ln()) / 2.0).ceil() as usize + 1
    }
}

/// A dense f64 trajectory: the series of each step.
#[derive(Clone, Debug)]
pub struct Trajectory {
    /// `(t_start, h, series)` of each step.
    pub steps: Vec<(f64, f64, StateSeries<f64>)>,
    pub order: usize,
}

impl Trajectory {
    /// The state at time `t` (clamped to the integrated range).
    pub fn state_at(&self, t: f64) -> State<f64> {
        let i = self
            .steps
            .partition_point(|(t0, _, _)| *t0 <= t)
            .saturating_sub(1);
        let (t0, _, s) = &self.steps[i];
        s.eval(&(t - t0), self.order)
    }
    /// The end time.
    pub fn t_end(&self) -> f64 {
        self.steps.last().map(|(t0, h, _)| t0 + h).unwrap_or(0.0)
    }
}

/// Integrate the single-stance flow for a time `duration` with the f64 Taylor method.
pub fn integrate_for(
    ws: &WalkerSeries,
    p: &Params<f64>,
    x0: &State<f64>,
    duration: f64,
    ctl: &TaylorControl,
) -> Result<Trajectory, SearchError> {
    let order = ctl.order();
    let mut x = *x0;
    let mut t = 0.0;
    let mut steps = Vec::new();
    while t < duration {
        let s = ws.series(p, &x, order);
        let h = jorba_zou_step(&s, order, ctl.tolerance).min(duration - t);
        x = s.eval(&h, order);
        if x.iter().any(|v| !v.is_finite()) {
            return Err(SearchError::NonFinite { t });
        }
        steps.push((t, h, s));
        t += h;
    }
    Ok(Trajectory { steps, order })
}

/// The first crossing of θ1 = 0 with θ1 decreasing.
#[derive(Clone, Debug)]
pub struct Crossing<C> {
    /// Crossing time `t*`.
    pub time: C,
    /// The state at the crossing.
    pub state: State<C>,
    /// Number of Taylor steps.
    pub steps: usize,
}

/// Integrate from `x0` (over any approximate scalar, e.g. duals for derivatives) to the first
/// crossing of θ1 = 0 with θ1 decreasing, with the Taylor method.
pub fn taylor_to_section<C: Approx>(
    ws: &WalkerSeries,
    p: &Params<C>,
    x0: &State<C>,
    ctl: &TaylorControl,
) -> Result<Crossing<C>, SearchError> {
    let order = ctl.order();
    let mut x = x0.clone();
    let mut t = C::zero();
    let mut steps = 0;
    loop {
        let s = ws.series(p, &x, order);
        let h = jorba_zou_step(&s, order, ctl.tolerance);
        let hc = C::from_exact(h);
        let next = s.eval(&hc, order);
        steps += 1;
        if next.iter().any(|v| !v.approx().is_finite()) {
            return Err(SearchError::NonFinite { t: t.approx() });
        }
        if next[0].approx() <= 0.0 && x[0].approx() > 0.0 {
            // Land on the section: Newton on θ1(s) = 0 for the step polynomial, in f64.
            let mut sc = h * x[0].approx() / (x[0].approx() - next[0].approx());
            for _ in 0..60 {
                let v = s.eval(&C::from_exact(sc), order);
                let d = s.eval_derivative(&C::from_exact(sc), order);
                let ds = v[0].approx() / d[0].approx();
                sc -= ds;
                if ds.abs() <= 1e-17 * (1.0 + sc.abs()) {
                    break;
                }
            }
            let sv = C::from_exact(sc);
            let state = s.eval(&sv, order);
            let rate = state[3].approx();
            if rate >= -1e-9 {
                return Err(SearchError::Grazing {
                    t: t.approx() + sc,
                    rate,
                });
            }
            // First-order correction of the crossing time carries the derivative parts:
            // τ = s − θ1(s)/θ̇1(s), exact to first order in any perturbation.
            let dtau = -(state[0].clone() / state[3].clone());
            let f = model::vector_field(p, &state);
            let state: State<C> =
                std::array::from_fn(|i| state[i].clone() + f[i].clone() * dtau.clone());
            return Ok(Crossing {
                time: t + sv + dtau,
                state,
                steps,
            });
        }
        x = next;
        t = t + hc;
        if t.approx() > ctl.t_max {
            return Err(SearchError::SectionNotReached {
                t_max: ctl.t_max,
                theta1: x[0].approx(),
            });
        }
    }
}

/// The shooting map `H(a, w) = (θ2(t*), θ3(t*) − π)` and its Jacobian, in f64.
#[derive(Clone, Debug)]
pub struct MapValue {
    pub h: [f64; 2],
    /// `dh[i][j] = ∂H_i/∂(a, w)_j`, when computed.
    pub dh: Option<[[f64; 2]; 2]>,
    pub half_period: f64,
    pub state: State<f64>,
    pub steps: usize,
}

/// Evaluate H with the Taylor method, with the exact Jacobian from duals.
pub fn shooting_map_taylor(
    ws: &WalkerSeries,
    p: &Params<f64>,
    aw: [f64; 2],
    ctl: &TaylorControl,
) -> Result<MapValue, SearchError> {
    let pd: Params<Dual<f64, 2>> = p.map(Dual::constant);
    let x0 = model::symmetric_initial_state(Dual::variable(aw[0], 0), Dual::variable(aw[1], 1));
    let c = taylor_to_section(ws, &pd, &x0, ctl)?;
    let h = [c.state[1].v, c.state[2].v];
    let dh = [
        [c.state[1].d[0], c.state[1].d[1]],
        [c.state[2].d[0], c.state[2].d[1]],
    ];
    Ok(MapValue {
        h,
        dh: Some(dh),
        half_period: c.time.v,
        state: c.state.map(|d| d.v),
        steps: c.steps,
    })
}

/// A vector field in f64.
type Field<'a> = &'a dyn Fn(&Params<f64>, &State<f64>) -> State<f64>;

/// One classical RK4 step of `ẋ = f(x)`.
fn rk4_step(p: &Params<f64>, x: &State<f64>, h: f64, f: Field) -> State<f64> {
    let add = |a: &State<f64>, b: &State<f64>, s: f64| -> State<f64> {
        std::array::from_fn(|i| a[i] + s * b[i])
    };
    let k1 = f(p, x);
    let k2 = f(p, &add(x, &k1, h / 2.0));
    let k3 = f(p, &add(x, &k2, h / 2.0));
    let k4 = f(p, &add(x, &k3, h));
    std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// The paper's method: fixed-step RK4 to the section, the last step taken in the independent
/// variable θ1 (Hénon's trick), so the section is hit to the method's accuracy.
/// Returns the crossing state, the crossing time and the number of steps.
pub fn rk4_to_section(
    p: &Params<f64>,
    x0: &State<f64>,
    h: f64,
    t_max: f64,
) -> Result<(State<f64>, f64, usize), SearchError> {
    let field = |p: &Params<f64>, x: &State<f64>| model::vector_field(p, x);
    let mut x = *x0;
    let mut t = 0.0;
    let mut n = 0;
    loop {
        let next = rk4_step(p, &x, h, &field);
        n += 1;
        if next.iter().any(|v| !v.is_finite()) {
            return Err(SearchError::NonFinite { t });
        }
        if next[0] <= 0.0 && x[0] > 0.0 {
            // Hénon: integrate (x, t) in the independent variable θ1 from θ1(x) down to 0.
            // Augment the state with time as the 6th... use a 7-vector via two RK4 passes.
            let g = |y: &[f64; 7]| -> [f64; 7] {
                let xs: State<f64> = std::array::from_fn(|i| y[i]);
                let f = model::vector_field(p, &xs);
                let r = 1.0 / f[0];
                std::array::from_fn(|i| if i < 6 { f[i] * r } else { r })
            };
            let mut y = [0.0; 7];
            y[..6].copy_from_slice(&x);
            y[6] = t;
            let d = -x[0];
            let add = |a: &[f64; 7], b: &[f64; 7], s: f64| -> [f64; 7] {
                std::array::from_fn(|i| a[i] + s * b[i])
            };
            let k1 = g(&y);
            let k2 = g(&add(&y, &k1, d / 2.0));
            let k3 = g(&add(&y, &k2, d / 2.0));
            let k4 = g(&add(&y, &k3, d));
            let y: [f64; 7] = std::array::from_fn(|i| {
                y[i] + d / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            });
            let mut xs: State<f64> = std::array::from_fn(|i| y[i]);
            xs[0] = 0.0;
            if xs[3] >= -1e-9 {
                return Err(SearchError::Grazing {
                    t: y[6],
                    rate: xs[3],
                });
            }
            return Ok((xs, y[6], n));
        }
        x = next;
        t += h;
        if t > t_max {
            return Err(SearchError::SectionNotReached {
                t_max,
                theta1: x[0],
            });
        }
    }
}

/// H with the paper's RK4 method and a central finite-difference Jacobian.
pub fn shooting_map_rk4(
    p: &Params<f64>,
    aw: [f64; 2],
    h: f64,
    t_max: f64,
) -> Result<MapValue, SearchError> {
    let eval = |a: f64, w: f64| -> Result<(State<f64>, f64, usize), SearchError> {
        rk4_to_section(p, &model::symmetric_initial_state(a, w), h, t_max)
    };
    let (x, t, n) = eval(aw[0], aw[1])?;
    let mut dh = [[0.0; 2]; 2];
    for j in 0..2 {
        let d = 1e-6 * (1.0 + aw[j].abs());
        let mut plus = aw;
        let mut minus = aw;
        plus[j] += d;
        minus[j] -= d;
        let (xp, _, _) = eval(plus[0], plus[1])?;
        let (xm, _, _) = eval(minus[0], minus[1])?;
        dh[0][j] = (xp[1] - xm[1]) / (2.0 * d);
        dh[1][j] = (xp[2] - xm[2]) / (2.0 * d);
    }
    Ok(MapValue {
        h: [x[1], x[2]],
        dh: Some(dh),
        half_period: t,
        state: x,
        steps: n,
    })
}

/// One Newton iterate, for the history.
#[derive(Clone, Debug, serde::Serialize)]
pub struct NewtonIterate {
    pub half_phi: f64,
    pub torso_rate: f64,
    pub residual: f64,
}

/// A converged root and what the map said there.
#[derive(Clone, Debug)]
pub struct Root {
    pub aw: [f64; 2],
    pub map: MapValue,
    pub history: Vec<NewtonIterate>,
}

/// 2-D Newton on H from `guess`, with the given map evaluator.
///
/// Converges when `|H|∞ < tolerance`; two more iterations then polish the root to the map's
/// accuracy, keeping the iterate with the smallest residual.
pub fn newton(
    guess: [f64; 2],
    max_iterations: usize,
    tolerance: f64,
    map: &dyn Fn([f64; 2]) -> Result<MapValue, SearchError>,
) -> Result<Root, SearchError> {
    let mut aw = guess;
    let mut history = Vec::new();
    let mut polish = 0;
    let mut best: Option<([f64; 2], MapValue)> = None;
    for _ in 0..=max_iterations {
        let m = map(aw)?;
        let r = m.h[0].abs().max(m.h[1].abs());
        history.push(NewtonIterate {
            half_phi: aw[0],
            torso_rate: aw[1],
            residual: r,
        });
        let better = best
            .as_ref()
            .map(|(_, b)| r < b.h[0].abs().max(b.h[1].abs()))
            .unwrap_or(true);
        if better {
            best = Some((aw, m.clone()));
        }
        if r < tolerance {
            polish += 1;
            if polish > 2 {
                break;
            }
        }
        let dh = m.dh.expect("Newton needs the Jacobian");
        let det = dh[0][0] * dh[1][1] - dh[0][1] * dh[1][0];
        if det == 0.0 || !det.is_finite() {
            return Err(SearchError::SingularJacobian { a: aw[0], w: aw[1] });
        }
        let da = (dh[1][1] * m.h[0] - dh[0][1] * m.h[1]) / det;
        let dw = (-dh[1][0] * m.h[0] + dh[0][0] * m.h[1]) / det;
        aw = [aw[0] - da, aw[1] - dw];
        if !aw[0].is_finite() || !aw[1].is_finite() {
            break;
        }
    }
    let (aw, m) = best.expect("at least one evaluation");
    let r = m.h[0].abs().max(m.h[1].abs());
    if r < tolerance {
        Ok(Root {
            aw,
            map: m,
            history,
        })
    } else {
        Err(SearchError::NewtonDiverged {
            iterations: history.len(),
            residual: r,
        })
    }
}

/// What the f64 mode reports about a gait, besides the root.
#[derive(Clone, Debug, serde::Serialize)]
pub struct GaitReport {
    pub half_period: f64,
    pub period: f64,
    /// `(θ1, θ2, θ3, θ̇1, θ̇2, θ̇3)` at midstance (θ3 absolute).
    pub midstance: [f64; 6],
    pub lift_off_acceleration: f64,
    /// Minimum of the stance normal force over the step, and where (time).
    pub normal_force_min: f64,
    pub normal_force_min_time: f64,
    /// The body weight, for scale.
    pub body_weight: f64,
    /// Time intervals of the step in which the normal force is negative.
    pub pull_intervals: Vec<[f64; 2]>,
    /// `max |F_x / F_y|` over the step, only when `F_y > 0` throughout.
    pub friction_ratio_max: Option<f64>,
    /// `max |E(t) − E(0)|` over the step.
    pub energy_drift: f64,
    pub energy: f64,
}

/// Inspect the full step of the gait through `aw` (period `2 half_period`) on a fine grid.
pub fn gait_report(
    ws: &WalkerSeries,
    p: &Params<f64>,
    aw: [f64; 2],
    half_period: f64,
    midstance: &State<f64>,
) -> Result<GaitReport, SearchError> {
    let x0 = model::symmetric_initial_state(aw[0], aw[1]);
    let period = 2.0 * half_period;
    let traj = integrate_for(ws, p, &x0, period, &TaylorControl::default())?;
    let e0 = model::energy(p, &x0);
    let n = 4000;
    let mut fmin = f64::INFINITY;
    let mut fmin_t = 0.0;
    let mut drift: f64 = 0.0;
    let mut ratio: f64 = 0.0;
    let mut pulls: Vec<[f64; 2]> = Vec::new();
    let mut open: Option<f64> = None;
    for i in 0..=n {
        let t = period * i as f64 / n as f64;
        let x = traj.state_at(t);
        let [fx, fy] = model::ground_reaction(p, &x);
        if fy < fmin {
            fmin = fy;
            fmin_t = t;
        }
        ratio = ratio.max((fx / fy).abs());
        drift = drift.max((model::energy(p, &x) - e0).abs());
        match (fy < 0.0, open) {
            (true, None) => open = Some(t),
            (false, Some(t0)) => {
                pulls.push([t0, t]);
                open = None;
            }
            _ => {}
        }
    }
    if let Some(t0) = open {
        pulls.push([t0, period]);
    }
    let mut mid = *midstance;
    mid[2] += std::f64::consts::PI;
    Ok(GaitReport {
        half_period,
        period,
        midstance: mid,
        lift_off_acceleration: model::lift_off_acceleration(p, aw[0], aw[1]),
        normal_force_min: fmin,
        normal_force_min_time: fmin_t,
        body_weight: model::body_weight(p),
        friction_ratio_max: if fmin > 0.0 { Some(ratio) } else { None },
        pull_intervals: pulls,
        energy_drift: drift,
        energy: e0,
    })
}
