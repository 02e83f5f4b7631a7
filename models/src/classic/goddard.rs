//! # `goddard`: the Goddard rocket, with its singular and boundary arcs derived
//!
//! Maximize the final altitude of a vertically ascending rocket with drag,
//! normalized as in the control-toolbox examples: `r' = v`,
//! `v' = (u Tmax - D(r, v))/m - 1/r^2`, `m' = -b Tmax u`, with
//! `D = Cd v^2 exp(-beta (r - 1))`, `Cd = 310`, `Tmax = 3.5`, `beta = 500`,
//! `b = 2`, `0 <= u <= 1`, and the speed limit `v <= vmax` (0.1).
//!
//! `H = lam_r v + lam_v ((u Tmax - D)/m - 1/r^2) - lam_m b Tmax u` is affine
//! in the bounded control `u`, so the generator (`costate_codegen::model::affine`)
//! derives the switching function `h1 = lam_v Tmax/m - lam_m b Tmax`, the
//! brackets `h10`, `h100`, `h101`, the order-one singular control
//! `u_s = -h100/h101` (model `goddard_singular`), the Legendre-Clebsch
//! function `glc` and, for the speed limit, the boundary control and
//! multiplier (model `goddard_boundary_vmax`).

use costate_macros::hamiltonian;

hamiltonian! {
    /// Goddard rocket (normalized): maximize r(tf) with 0 <= u <= 1 and v <= vmax.
    model Goddard = "goddard";
    independent t;
    param cd, tmax, beta, b, vmax;
    state r -> lam_r, v -> lam_v, m -> lam_m;
    control u in 0..1;
    let drag = cd*v^2*exp(-beta*(r - 1));
    hamiltonian = lam_r*v + lam_v*((u*tmax - drag)/m - 1/r^2) - lam_m*b*tmax*u;
    constraint vmax = v - vmax;
    sample r in 1.0..1.02, v in 0.01..0.1, m in 0.6..1.0, lam_r in 0.5..1.5, lam_v in 0.05..0.5,
        lam_m in 0.01..0.2, cd in 300.0..320.0, tmax in 3.0..4.0, beta in 450.0..550.0, b in 1.5..2.5,
        vmax in 0.05..0.15;
}
