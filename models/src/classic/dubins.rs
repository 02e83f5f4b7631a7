//! # `dubins`: the Dubins car, a planar problem with singular arcs
//!
//! `x' = cos(theta)`, `y' = sin(theta)`, `theta' = u`, `|u| <= 1`: the
//! shortest path of bounded curvature between two configurations of the
//! plane (L. E. Dubins, "On curves of minimal length with a constraint on
//! average curvature, and with prescribed initial and terminal positions and
//! tangents", American Journal of Mathematics 79 (1957) 497-516). With
//! `H = lam_x cos(theta) + lam_y sin(theta) + lam_theta u`: `h1 = lam_theta`,
//! `h10 = lam_x sin(theta) - lam_y cos(theta)`, `h100 = 0` and
//! `h101 = lam_x cos(theta) + lam_y sin(theta)`, so the singular arcs are the
//! straight segments (`u_s = 0`) of Dubins' CSC paths, and `glc = h101 = H`
//! is positive on them (H = 1 in minimum time).

use costate_macros::hamiltonian;

hamiltonian! {
    /// Dubins car: unit speed, turning rate |u| <= 1, minimum time.
    model Dubins = "dubins";
    independent t;
    state x -> lam_x, y -> lam_y, theta -> lam_theta;
    control u in -1..1;
    hamiltonian = lam_x*cos(theta) + lam_y*sin(theta) + lam_theta*u;
    sample theta in -3.0..3.0;
}
