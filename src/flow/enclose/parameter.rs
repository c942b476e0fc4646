//! A parameter the engine's flow is differentiated in ([`ParameterDirection`]).

use super::*;

/// A parameter `κ` the flow is differentiated in, and the centre `κ0` of its interval.
///
/// With it, the encloser carries sets `c + B r + b_κ (κ − κ0)` ([`LohnerSet`]): the Taylor
/// polynomial is taken at `(c, κ0)`, and the mean-value form adds `(J b_κ + ∂φ/∂κ)(κ − κ0)` with
/// `∂φ/∂κ` enclosed over the hull and the whole parameter interval.
pub struct ParameterDirection {
    /// Index of the parameter in [`Params::to_array`].
    pub index: usize,
    /// `Δ ∋ κ − κ0` for every `κ` of the parameter enclosure.
    pub offset: I,
    /// The parameter enclosures with `κ = κ0` exactly.
    pub(crate) params_centre: Params<I>,
    /// The parameter enclosures with `κ` seeded as the dual direction.
    pub(crate) params_kdual: Params<Dual<I, 1>>,
    /// `κ = κ0` exactly, as constants of the state-Jacobian duals.
    pub(crate) params_centre_dual: Params<Dual<I, 6>>,
    /// `κ = κ0` exactly, seeded as the dual direction (the generator's column at the centre).
    pub(crate) params_centre_kdual: Params<Dual<I, 1>>,
    /// `κ` seeded in both directions of a hyper-dual (second derivatives along the curve).
    pub(crate) params_kdual2: Params<Dual<Dual<I, 1>, 1>>,
    /// The parameter enclosures for the Jacobian's derivative along the generator: state duals
    /// outside, `κ` seeded inside.
    pub(crate) params_jac_kdual: Params<Dual<Dual<I, 1>, 6>>,
}

impl ParameterDirection {
    /// The direction of parameter `index` of `params`, centred at the double `centre` (which must
    /// lie in the parameter's enclosure). Returns `None` if it does not.
    pub fn new(params: &Params<I>, index: usize, centre: f64) -> Option<Self> {
        let mut a = params.to_array();
        let k = *a.get(index)?;
        if !k.contains(centre) {
            return None;
        }
        let offset = k - I::point(centre);
        let kdual = params
            .to_array()
            .into_iter()
            .enumerate()
            .map(|(i, v)| {
                if i == index {
                    Dual::variable(v, 0)
                } else {
                    Dual::constant(v)
                }
            })
            .collect::<Vec<_>>();
        let params_kdual: Params<Dual<I, 1>> =
            Params::from_array(std::array::from_fn(|i| kdual[i].clone()));
        let v = params.to_array();
        let params_kdual2 = Params::from_array(std::array::from_fn(|i| {
            if i == index {
                Dual {
                    v: Dual::variable(v[i], 0),
                    d: [Dual::constant(I::one())],
                }
            } else {
                Dual::constant(Dual::constant(v[i]))
            }
        }));
        a[index] = I::point(centre);
        let params_centre = Params::from_array(a);
        let c = params_centre.to_array();
        let params_centre_kdual = Params::from_array(std::array::from_fn(|i| {
            if i == index {
                Dual::variable(c[i], 0)
            } else {
                Dual::constant(c[i])
            }
        }));
        Some(ParameterDirection {
            index,
            offset,
            params_centre_kdual,
            params_kdual2,
            params_centre_dual: params_centre.map(Dual::constant),
            params_centre,
            params_jac_kdual: params_kdual.map(Dual::constant),
            params_kdual,
        })
    }
}
