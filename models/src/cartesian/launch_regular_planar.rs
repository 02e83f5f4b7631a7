//! Phase 2 of the launch trajectory of NASA TN D-5117: the regular (maximum
//! turning rate) arc with the thrust direction held in the plane normal to `n`.
//!
//! F. Teren, O. F. Spurlock, NASA TN D-5117, 1969: (2a)-(2c), (3a)-(3c), turning
//! vector (9), appendix B (B1)-(B3).
//!
//! # Variables
//!
//! States `r`, `v`, `f` (thrust direction, integrated on this arc by (2c)) with
//! multipliers `mu`, `lambda`, `sigma`. Parameters `gm`, `n` (unit normal of the
//! attitude plane), `omega_max` (the paper's `omega_m`); input `a(t)`.
//! Control: the turning vector `omega = omega_m sign[(f x sigma).n] n` (9).
//!
//! # Hamiltonian
//!
//! `H = lambda.(-Gm r/r^3 + a f) + mu.v + sigma.(omega x f)`: the Bolza form of
//! (1a)-(1c) rewritten as in `launch_singular_planar` (whose docs show that its
//! canonical equations are (2a)-(2c), (3a)-(3c)).
//!
//! # Deviations from the paper
//!
//! - **The `rho b5` term is left out of H.** With `F = ... + rho b5` the term
//!   enters H as `-rho (omega x f).n`; it contributes `-rho omega x n` to (3c)
//!   and nothing else. For omega parallel to n, (9), both vanish identically, so
//!   the closed-loop equations are the same with or without it; leaving it out
//!   keeps floating-point residue of `n x n` out of the Jacobian.
//! - The paper integrates `f x sigma` instead of `sigma` on this arc, (B3). The
//!   model integrates sigma by (3c); (B3)'s rate of `f x sigma` follows from it
//!   by the chain rule, which `tests/tests/paper_equations.rs` checks.
//! - (B3) and (9) agree with the derivation. `sign` has derivative zero away from
//!   `(f x sigma).n = 0` (`delta omega = 0` in (B3)); the switching function
//!   `planar_turn` marks that kink for the runtime.

use costate_macros::hamiltonian;

hamiltonian! {
    /// TN D-5117 phase 2, regular planar arc: r, v, f with multipliers mu, lambda, sigma; turning vector omega = omega_m sign[(f x sigma).n] n (9).
    ///
    /// Switching function `planar_turn` = `(f x sigma).n` (the `s` of appendix A
    /// is its sign); boundary functions `energy`, `radius`.
    model LaunchRegularPlanar = "launch_regular_planar";
    independent t;
    param gm, omega_max;
    param n: vec3;
    input a;
    state r: vec3 -> mu, v: vec3 -> lambda, f: vec3 -> sigma;
    // (9)
    control omega: vec3 = omega_max*sign(dot(cross(f, sigma), n))*n;
    hamiltonian = dot(lambda, -gm*r/norm(r)^3 + a*f) + dot(mu, v) + dot(sigma, cross(omega, f));
    switching planar_turn = dot(cross(f, sigma), n);
    boundary energy = dot(v, v)/2 - gm/norm(r);
    boundary radius = norm(r);
}
