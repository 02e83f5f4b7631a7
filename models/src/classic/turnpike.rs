//! # `turnpike`: the bang-singular-bang turnpike
//!
//! `x' = u`, `|u| <= 1`, minimize the integral of `x^2` from `x(0) = 1` to
//! `x(2) = 1/2`, in Mayer form with the extra state `z' = x^2`
//! (minimize `z(2)`). `H = lam_x u + lam_z x^2`: `h1 = lam_x`,
//! `h10 = -2 lam_z x`, `h100 = 0` and `h101 = -2 lam_z`, so the singular arc
//! is `x = 0` with `u_s = 0`. Analytic solution: `u = -1` to `t1 = 1`,
//! `u = 0` to `t2 = 3/2`, `u = +1` to 2; cost `1/3 + 1/24 = 3/8`.

use costate_macros::hamiltonian;

hamiltonian! {
    /// Turnpike: x' = u, |u| <= 1, minimize the integral of x^2 (z' = x^2).
    model Turnpike = "turnpike";
    independent t;
    state x -> lam_x, z -> lam_z;
    control u in -1..1;
    hamiltonian = lam_x*u + lam_z*x^2;
    sample lam_z in -1.5..-0.5;
}
