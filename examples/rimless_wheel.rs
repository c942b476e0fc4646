//! A model written in Rust, in one file: the rimless wheel rolling down a slope (McGeer 1990;
//! Coleman, Chatterjee & Ruina 1997). Between impacts it is an inverted pendulum about the
//! stance spoke's tip, `θ̈ = sin θ` (θ from the vertical); a spoke hits the slope when
//! `θ = γ + α` (`γ` the slope, `2α` the angle between spokes); the impact keeps `cos 2α` of the
//! angular rate and the new spoke starts at `θ = γ − α`. The unknown is the rate just after an
//! impact. Energy gives the fixed point and its multiplier in closed form:
//! `u*² = 4 sin γ sin α cos² 2α / (1 − cos² 2α)` and `λ = cos² 2α`.
//!
//! `cargo run --release --example rimless_wheel` certifies it and compares.

use walker_prove::arith::interval::Interval as I;
use walker_prove::arith::scalar::Scalar;
use walker_prove::flow::poincare::{MapSettings, PoincareMap};
use walker_prove::models::model::{Model, ModelTapes};
use walker_prove::prove::fixed_point;

/// Parameters: `slope` γ and `half_spoke_angle` α.
pub struct RimlessWheel;

impl Model for RimlessWheel {
    fn variables(&self) -> Vec<String> {
        vec!["angle".into(), "rate".into()]
    }
    fn unknowns(&self) -> Vec<String> {
        vec!["rate".into()]
    }
    fn parameters(&self) -> Vec<String> {
        vec!["slope".into(), "half_spoke_angle".into()]
    }
    fn field<S: Scalar>(&self, _p: &[S], x: &[S]) -> Vec<S> {
        vec![x[1].clone(), x[0].sin_cos().0]
    }
    /// The next spoke touches the slope: `θ − (γ + α)` increases through zero.
    fn section<S: Scalar>(&self, p: &[S], x: &[S]) -> S {
        x[0].clone() - (p[0].clone() + p[1].clone())
    }
    /// The impact: the new spoke is `2α` behind, and keeps `cos 2α` of the rate.
    fn reset<S: Scalar>(&self, p: &[S], x: &[S]) -> Vec<S> {
        let two_alpha = S::from_exact(2.0) * p[1].clone();
        vec![
            x[0].clone() - two_alpha.clone(),
            two_alpha.sin_cos().1 * x[1].clone(),
        ]
    }
    fn chart<S: Scalar>(&self, p: &[S], u: &[S]) -> Vec<S> {
        vec![p[0].clone() - p[1].clone(), u[0].clone()]
    }
    fn unchart<S: Scalar>(&self, _p: &[S], x: &[S]) -> Vec<S> {
        vec![x[1].clone()]
    }
}

/// `(u*, λ)` from the closed form, in intervals.
pub fn closed_form(slope: I, alpha: I) -> (I, I) {
    let c2 = (I::point(2.0) * alpha).cos().sqr();
    let u2 = I::point(4.0) * slope.sin() * alpha.sin() * c2 / (I::point(1.0) - c2);
    (u2.sqrt(), c2)
}

/// Certify the wheel with `slope = 0.1`, `α = 0.3` (both decimals enclosed exactly).
pub fn certify() -> Result<fixed_point::FixedPointProof, String> {
    let tapes = ModelTapes::record(&RimlessWheel);
    let params = vec![
        I::from_decimal("0.1").unwrap(),
        I::from_decimal("0.3").unwrap(),
    ];
    let map = PoincareMap::new(&tapes, params, MapSettings::default());
    let found = fixed_point::search(&map, &[0.5]).map_err(|e| e.to_string())?;
    fixed_point::prove(&map, &found.point).map_err(|e| e.to_string())
}

#[allow(dead_code)]
fn main() {
    match certify() {
        Ok(p) => {
            let (u, l) = closed_form(
                I::from_decimal("0.1").unwrap(),
                I::from_decimal("0.3").unwrap(),
            );
            println!("unique fixed point: {}  (closed form {u})", p.unique);
            println!("rate after impact ∈ {}", p.x[0]);
            println!("step time ∈ {}", p.time);
            println!("multiplier ∈ {}  (closed form cos² 2α ∈ {l})", p.dp[0][0]);
            println!("stability: {}", p.stability.verdict);
        }
        Err(e) => {
            eprintln!("not certified: {e}");
            std::process::exit(1);
        }
    }
}
