//! Declared maps between models: a point of one model (independent variable,
//! states, costates, parameters) carried to the corresponding point of another.
//!
//! The maps are generated: a model declared as `transformation of SOURCE`
//! (today `orbital_veubeke`, de Veubeke's canonical transformation of
//! `polar_veubeke`, sections 1 and 4 of the paper) comes with its
//! `<Type>Map`, which carries points both ways
//! ([`costate_runtime::transformation`]). The registered ones are
//! [`crate::registry::transformations`].
//!
//! # The de Veubeke pair
//!
//! Polar to orbital: `z = 1/(r u_theta)` (1.1), A and B (1.3), `theta`
//! unchanged, the time a state, `Phi = c ln mu` (4.1) the independent
//! variable; the costates through the transpose of the Jacobian with
//! `lam_t = -H` (1.8), which gives `Lambda_theta = -L` (4.2), i.e. the first
//! integral (4.15). `lam_mu` has no image: it is the value of the new
//! Hamiltonian, `M = -mu lam_mu / c` (**deviation, (4.3)**: the paper prints
//! `1/a`; see `orbital_veubeke`). Orbital to polar: the declared inverse, the
//! polar costates through the same Jacobian with `p_Phi = -M`; the polar
//! throttle is `xi = 1`.
//!
//! # Refused points
//!
//! The declaration's requirements: `r > 0`, `u_theta > 0` (orbits of positive
//! angular momentum; (1.1) and its inverse `r = 1/(z u_theta)` are singular
//! at 0), `mu > 0` ((4.1)), `a > 0`, `c > 0`, `lambda > 0` (the steering
//! (1.16)), `z > 0`; the fixed throttle `xi = 1` (on a coast
//! `dPhi/dt = a xi mu = 0`, so Phi is no independent variable: the paper's
//! coasts use the transfer of variables (3.8)-(3.17) instead). Every map also
//! refuses images that are not finite or that the other direction does not
//! bring back (a singular point of the map). The angle of pericenter
//! `theta_0`, singular at `e = 0`, is not a variable of either model (A and B
//! replace it, (1.2)), so no point is refused for `e = 0`.

use costate_runtime::transformation::{map_backward, map_forward};
use costate_runtime::{Model, Transformation};

/// The pairs of models related by a declared transformation, `(from, to)`, both directions.
pub fn pairs() -> Vec<(&'static str, &'static str)> {
    crate::registry::transformations()
        .into_iter()
        .flat_map(|t| [(t.source(), t.target()), (t.target(), t.source())])
        .collect()
}

/// A point of a model: the independent variable, `y` (states then costates, in
/// the model's order) and the parameters (in the model's slots).
#[derive(Debug, Clone, PartialEq)]
pub struct ModelPoint {
    pub t: f64,
    pub y: Vec<f64>,
    pub p: Vec<f64>,
}

/// Maps a point of `from` to `to`; `Err` names why the pair or the point is refused.
pub fn map(from: &dyn Model, to: &dyn Model, point: &ModelPoint) -> Result<ModelPoint, String> {
    let (f, t) = (from.name(), to.name());
    let found: Option<(&'static dyn Transformation, bool)> = crate::registry::transformations()
        .into_iter()
        .find_map(|tr| {
            if (tr.source(), tr.target()) == (f, t) {
                Some((tr, true))
            } else if (tr.target(), tr.source()) == (f, t) {
                Some((tr, false))
            } else {
                None
            }
        });
    let Some((tr, forward)) = found else {
        let known: Vec<String> = pairs().iter().map(|(a, b)| format!("{a} -> {b}")).collect();
        return Err(format!(
            "no declared transformation from {f} to {t} (declared: {})",
            known.join(", ")
        ));
    };
    if point.y.len() != from.dim() || point.p.len() != from.n_params() {
        return Err(format!(
            "a {f} point has {} values and {} parameters",
            from.dim(),
            from.n_params()
        ));
    }
    let mut z = vec![point.t];
    z.extend_from_slice(&point.y);
    let mut names = vec![to.independent()];
    names.extend_from_slice(to.order());
    let image = if forward {
        map_forward(tr, &z, &point.p, &names)
    } else {
        map_backward(tr, &z, &point.p, &names)
    }?;
    Ok(ModelPoint {
        t: image.z[0],
        y: image.z[1..].to_vec(),
        p: image.p,
    })
}
