//! Reference implementation of NASA TM X-67886 (Weyers & Teren 1971), appendix
//! B, equations (B1)-(B6), written by hand for comparison with the generated
//! `space_tug` model.
//!
//! Layout (docs/design.md): `y = [v, r, m, tau, lambda, mu, sigma, rho]` (16 scalars).
//!
//! Printed typos corrected here, all checked against the derivation from (B2):
//! (B1a) prints `-Gm/r^3 (e/r)` for `-Gm_e/r^3 r`; (B3b) prints
//! `Gm_e/r^3 lambda/lambda` for `Gm_e/r^3 lambda`; (B3d) prints `rho-hat` for
//! `rho-dot`.

use crate::vec3::*;

#[derive(Debug, Clone, Copy)]
pub struct Tug {
    pub gm: f64,
    pub c: f64,
    pub beta: f64,
    pub u: f64,
}

/// Right-hand side of (B1) and (B3) with f = lambda-hat (B4). beta is constant
/// on every arc (beta_max or 0, appendix B), so d beta/dt = 0 in (B3d).
pub fn rhs(y: &[f64], p: &Tug) -> Vec<f64> {
    let (v, r, m, _tau) = (part(y, 0), part(y, 1), y[6], y[7]);
    let (lambda, mu, _sigma, _rho) = ([y[8], y[9], y[10]], [y[11], y[12], y[13]], y[14], y[15]);
    let rr = norm(r);
    let f = unit(lambda); // (B4)
    let thrust = p.c * p.beta * p.u / m;
    let vdot = add(scale(-p.gm / rr.powi(3), r), scale(thrust, f)); // (B1a)
    let rdot = v; // (B1b)
    let mdot = -p.beta * p.u; // (B1c)
    let taudot = 1.0; // (B1d)
    let lambdadot = scale(-1.0, mu); // (B3a)
    let mudot = sub(
        scale(p.gm / rr.powi(3), lambda),
        scale(3.0 * p.gm / rr.powi(5) * dot(lambda, r), r),
    ); // (B3b)
    let sigmadot = p.c * p.beta * p.u / (m * m) * dot(lambda, f); // (B3c)
    let rhodot = 0.0; // (B3d) with d beta/dt = 0
    let mut out = flat(&[vdot, rdot]);
    out.extend([mdot, taudot]);
    out.extend(flat(&[lambdadot, mudot]));
    out.extend([sigmadot, rhodot]);
    out
}

/// The Hamiltonian (B2) with f = lambda-hat.
pub fn hamiltonian(y: &[f64], p: &Tug) -> f64 {
    let (v, r, m) = (part(y, 0), part(y, 1), y[6]);
    let (lambda, mu, sigma, rho) = ([y[8], y[9], y[10]], [y[11], y[12], y[13]], y[14], y[15]);
    let rr = norm(r);
    let f = unit(lambda);
    dot(
        lambda,
        add(
            scale(-p.gm / rr.powi(3), r),
            scale(p.c * p.beta * p.u / m, f),
        ),
    ) + dot(mu, v)
        - sigma * p.beta * p.u
        + rho
}

/// The power-coast switching function (B6): `kappa = c lambda / m - sigma`.
pub fn kappa(y: &[f64], p: &Tug) -> f64 {
    p.c * norm([y[8], y[9], y[10]]) / y[6] - y[14]
}
