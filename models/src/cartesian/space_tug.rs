//! The powered and coasting arcs of the round-trip space tug of NASA TM X-67886.
//!
//! V. J. Weyers, F. Teren, *Optimal round trip space tug trajectories for Earth
//! escape missions*, NASA TM X-67886, 1971, appendix B: equations of motion
//! (B1), Hamiltonian (B2), costate equations (B3), thrust direction (B4),
//! throttle switching function (B5)-(B6).
//!
//! # Variables
//!
//! States `v`, `r` (3-vectors), mass `m`, and `tau` ("equivalent to time",
//! introduced to make the system autonomous), with multipliers `lambda`, `mu`,
//! `sigma`, `rho`. Parameters: `gm` (`G m_e`), jet velocity `c`, throttle `u`
//! (0 or 1 on an arc, (B5)); input `beta(t)`, the maximum mass flow rate
//! (`beta_max` on the burns, 0 on the turn-around coast).
//!
//! # Hamiltonian
//!
//! (B2): `H = lambda.(-Gm_e r/r^3 + c beta u f/m) + mu.v - sigma beta u + rho`,
//! maximized by `f = lambda-hat` (B4); `u` follows the sign of
//! `kappa = c lambda/m - sigma` (B6), which is the switching function `kappa`.
//!
//! # Deviations from the paper
//!
//! - **(B1a)** prints `-(Gm/r^3)(e/r)` for `-(G m_e/r^3) r` (the gravity term of
//!   (B2)).
//! - **(B3b)** prints `mu' = (G m_e/r^3) lambda/lambda - ...`; the derivative of
//!   (B2) gives `(G m_e/r^3) lambda - 3 (G m_e/r^5)(lambda.r) r` (the vector
//!   lambda, not lambda-hat or its norm; it is also (3b) of TN D-5117).
//! - **(B3d)** prints `rho-hat` for `rho-dot`; **(B9f)** prints `1/mu` for the
//!   vector `mu`; the label (B3) is printed after (B4).
//! - **beta.** The paper writes `beta = beta(tau)`, which gives (B3d)
//!   `rho' = -(c lambda.f/m - sigma) u d beta/d tau`. Its beta is piecewise
//!   constant (appendix B: `beta_max` on the burns, 0 between t1 and t2), so
//!   `d beta/d tau = 0` on every arc and `rho' = 0`, as the paper notes ("if beta
//!   is constant, rho is also constant"). The model takes beta as an input
//!   supplied per arc; the jumps of `rho - H` at t1 and t2, (B12)-(B13), are
//!   junction conditions for the runtime.
//! - (B3a), (B3c), (B4), (B6) agree with the derivation.
//!
//! The missions `space-tug` (appendix B's approximate method) and
//! `space-tug-exact` (all seven phases) are built on this model; the misprints
//! of (B17), (B22), (B23a) and (B26) are documented in their files and in
//! `docs/space-tug.md`.

use costate_macros::hamiltonian;

hamiltonian! {
    /// TM X-67886 space tug: v, r, m, tau with multipliers lambda, mu, sigma, rho; Hamiltonian (B2), thrust direction f = lambda-hat (B4), throttle switching function kappa (B6).
    ///
    /// Boundary function `energy` (the energy E of the payload jettison and
    /// retro-burnout conditions (B10)).
    model SpaceTug = "space_tug";
    independent t;
    param gm, c, u;
    input beta;
    state v: vec3 -> lambda, r: vec3 -> mu, m -> sigma, tau -> rho;
    // (B4)
    control f: vec3 = unit(lambda);
    // (B2)
    hamiltonian = dot(lambda, -gm*r/norm(r)^3 + c*beta*u/m*f) + dot(mu, v) - sigma*beta*u + rho;
    // (B6)
    switching kappa = c*norm(lambda)/m - sigma;
    boundary energy = dot(v, v)/2 - gm/norm(r);
}
