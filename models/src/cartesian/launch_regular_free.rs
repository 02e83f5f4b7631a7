//! Phase 3 of the launch trajectory of NASA TN D-5117: the regular (maximum
//! turning rate) arc with unconstrained attitude.
//!
//! F. Teren, O. F. Spurlock, NASA TN D-5117, 1969: (2a)-(2c), (3a)-(3c) with
//! `rho = 0`, turning vector (8), appendix B (B1), (B2), (B4), first integral (B5).
//!
//! # Variables
//!
//! States `r`, `v`, `f` with multipliers `mu`, `lambda`, `sigma`. Parameters
//! `gm`, `omega_max` (`omega_m`); input `a(t)`. Control: the turning vector
//! `omega = omega_m (f x sigma)/|f x sigma|` (8).
//!
//! # Hamiltonian
//!
//! `H = lambda.(-Gm r/r^3 + a f) + mu.v + sigma.(omega x f)` (see
//! `launch_singular_planar` for its relation to the Bolza form (1a)-(1c)).
//! (8) maximizes `sigma.(omega x f) = omega.(f x sigma)` over `|omega| = omega_m`,
//! the Weierstrass condition (7).
//!
//! # Deviations from the paper
//!
//! - None in the equations: (8), (B4) (including its `delta omega`) and the
//!   linearized (B2) agree with the derivation. The paper does not integrate
//!   sigma on this arc but recovers `f x sigma` from the constant vector (B5),
//!   `lambda x v + mu x r - f x sigma`, via (B6)-(B9); the model integrates sigma
//!   by (3c), whose linearization the paper does not print. (B5) is a boundary
//!   function here (`b5_x`, `b5_y`, `b5_z`) so that its constancy can be checked.
//! - Appendix B's final-condition partials (B14) print, in the jump of
//!   `delta(lambda-hat . f)` at `t3`, the term `(lambda-hat . f) lambda-hat / lambda`
//!   (a vector in a scalar equation); the rate of `lambda-hat . f` gives
//!   `(lambda-hat . f)(lambda-hat . mu) / lambda`. Both t3 end-condition partials
//!   there also subtract `rate * delta t3`, following the sign of (B12) as
//!   printed; the variation of a value taken at the moving end of this arc is
//!   `delta x + x-dot^- delta t3` (see `launch_singular_planar` on (B12)). These
//!   formulas belong to the runtime's junction code, not to this model.

use costate_macros::hamiltonian;

hamiltonian! {
    /// TN D-5117 phase 3, regular unconstrained arc: r, v, f with multipliers mu, lambda, sigma; turning vector omega = omega_m (f x sigma)/|f x sigma| (8).
    ///
    /// Boundary functions: the singular-arc entry conditions of (27),
    /// `lambda_hat_dot_f` (= 1 at t3) and `turn_x/y/z` (f x sigma = 0 at t3), the
    /// (B5) vector `b5_x/y/z`, and `energy`.
    model LaunchRegularFree = "launch_regular_free";
    independent t;
    param gm, omega_max;
    input a;
    state r: vec3 -> mu, v: vec3 -> lambda, f: vec3 -> sigma;
    // (8)
    control omega: vec3 = omega_max*unit(cross(f, sigma));
    hamiltonian = dot(lambda, -gm*r/norm(r)^3 + a*f) + dot(mu, v) + dot(sigma, cross(omega, f));
    let b5 = cross(lambda, v) + cross(mu, r) - cross(f, sigma);
    boundary lambda_hat_dot_f = dot(unit(lambda), f);
    boundary turn_x = cross(f, sigma)[0];
    boundary turn_y = cross(f, sigma)[1];
    boundary turn_z = cross(f, sigma)[2];
    boundary b5_x = b5[0];
    boundary b5_y = b5[1];
    boundary b5_z = b5[2];
    boundary energy = dot(v, v)/2 - gm/norm(r);
}
