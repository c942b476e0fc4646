//! The map in doubles, for searches and figures (never part of a proof).

use super::*;

impl PoincareMap<'_> {
    /// The map in doubles (for searches; never part of a proof): the unknowns after one
    /// application and the time of the counted crossing.
    pub fn float_map(&self, u: &[f64]) -> Result<(Vec<f64>, f64), MapFailure> {
        let mut u = u.to_vec();
        let mut time = 0.0;
        for _ in 0..self.period {
            let (next, t) = self.float_map_once(&u)?;
            u = next;
            time += t;
        }
        Ok((u, time))
    }

    pub(super) fn float_map_once(&self, u: &[f64]) -> Result<(Vec<f64>, f64), MapFailure> {
        let (unknowns, time, _) = self.float_flow(u, 0)?;
        Ok((unknowns, time))
    }

    /// The orbit in doubles over one application of the map (pictures; never a proof): states
    /// `(t, x)` at `per_step` points within every Taylor step, ending at the crossing (before
    /// the reset); the applications of a `k`-fold map follow each other, time running on.
    pub fn float_orbit(
        &self,
        u: &[f64],
        per_step: usize,
    ) -> Result<Vec<(f64, Vec<f64>)>, MapFailure> {
        let mut u = u.to_vec();
        let mut out: Vec<(f64, Vec<f64>)> = Vec::new();
        let mut t0 = 0.0;
        for _ in 0..self.period {
            let (next, time, samples) = self.float_flow(&u, per_step.max(1))?;
            out.extend(samples.into_iter().map(|(t, x)| (t0 + t, x)));
            t0 += time;
            u = next;
        }
        Ok(out)
    }

    /// One application in doubles: the unknowns after it, the crossing time, and samples.
    #[allow(clippy::type_complexity)]
    pub(super) fn float_flow(
        &self,
        u: &[f64],
        per_step: usize,
    ) -> Result<(Vec<f64>, f64, Vec<(f64, Vec<f64>)>), MapFailure> {
        let t = self.tapes;
        let pf = self.params_f64();
        let p = self.settings.order;
        let mut x = eval(&t.chart, &pf, u);
        let mut time = 0.0;
        let mut samples = Vec::new();
        for _ in 0..self.settings.max_steps {
            if time > self.settings.max_time || x.iter().any(|v| !v.is_finite()) {
                break;
            }
            let c = series(t, &pf, &x, p);
            let h = self.step_size_from(&c);
            let crossing = self.predicted_crossing(&c, h, time);
            let end = crossing.unwrap_or(h);
            for j in 0..per_step {
                let s = end * j as f64 / per_step as f64;
                samples.push((time + s, horner(&c, p + 1, &s)));
            }
            if let Some(tc) = crossing {
                let xc = horner(&c, p + 1, &tc);
                if per_step > 0 {
                    samples.push((time + tc, xc.clone()));
                }
                let y = eval(&t.reset, &pf, &xc);
                let mut image = eval(&t.unchart, &pf, &y);
                if t.symmetric {
                    image.iter_mut().zip(u).for_each(|(h, v)| *h += v);
                }
                return Ok((image, time + tc, samples));
            }
            x = horner(&c, p + 1, &h);
            time += h;
        }
        fail("section not reached (double-precision map)")
    }
}
