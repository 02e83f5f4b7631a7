//! # `planar_thrust`: planar Cartesian two-body motion with constant thrust acceleration
//!
//! States `x, y` (position), `vx, vy` (velocity), costates `lam_x`, `lam_y`,
//! `lam_vx`, `lam_vy`; parameters `mu` (gravitational parameter) and `accel`
//! (thrust acceleration magnitude, constant: the mass change is neglected).
//!
//! `H = lam_x vx + lam_y vy + lam_vx (-mu x/r^3 + accel ux) + lam_vy (-mu y/r^3 + accel uy)`,
//! maximized by the thrust direction along the primer vector,
//! `(ux, uy) = (lam_vx, lam_vy)/|lam_v|`. Used by the `geo-min-time` mission
//! (minimum-time transfer to a circular orbit).

use costate_macros::hamiltonian;

hamiltonian! {
    /// Planar two-body motion in Cartesian variables with a constant thrust
    /// acceleration `accel` along the primer vector (lam_vx, lam_vy).
    model PlanarThrust = "planar_thrust";
    independent t;
    param mu, accel;
    state x -> lam_x, y -> lam_y, vx -> lam_vx, vy -> lam_vy;
    let r = sqrt(x^2 + y^2);
    let p = sqrt(lam_vx^2 + lam_vy^2);
    control ux = lam_vx / p;
    control uy = lam_vy / p;
    hamiltonian = lam_x*vx + lam_y*vy
        + lam_vx*(-mu*x/r^3 + accel*ux)
        + lam_vy*(-mu*y/r^3 + accel*uy);
    boundary radius = r;
    sample x in 0.7..1.3, y in -0.5..0.5, mu in 0.5..1.5, accel in 0.01..0.1;
}
