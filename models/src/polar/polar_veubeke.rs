//! de Veubeke's polar formulation of the planar thrust-coast-thrust transfer.
//!
//! B. Fraeijs de Veubeke, *Optimal steering and cutoff-relight programs for
//! orbital transfers*, Astronautica Acta 1966, equations (1.9)-(1.11), (1.16),
//! (1.18), in the polar variables of its section 1 (units with GM = 1).
//!
//! # Variables
//!
//! - `r`, `theta`: polar radius and angle; `u_r`, `u_theta`: radial and
//!   transverse velocity; `mu`: the mass ratio `m0/m` (`mu = 1` at departure,
//!   (5.5); it grows while thrusting, see below).
//! - `lam_r`, `lam_theta`, `lam_ur`, `lam_utheta`, `lam_mu`: their multipliers.
//! - `a`: thrust acceleration at departure (thrust over initial mass), `c`: jet
//!   velocity, `xi`: the throttle of (1.9)/(1.18), 1 powered and 0 coasting.
//! - `psi`: steering angle from the local horizontal towards the radius, given by
//!   (1.16): `lambda sin psi = lam_ur`, `lambda cos psi = lam_utheta`.
//!
//! # Hamiltonian
//!
//! `H = H0 + a xi mu H1` (1.9) with
//! `H0 = lam_r u_r + lam_theta u_theta/r + lam_ur (u_theta^2/r - 1/r^2) - lam_utheta u_r u_theta/r`
//! and `H1 = mu lam_mu / c + lam_ur sin psi + lam_utheta cos psi`.
//!
//! # Deviations from the paper
//!
//! - **H0 and H1 in polar variables are not printed.** The paper gives them by
//!   reference (eqs. (3.2), (3.3) of its ref. \[1\]) and prints only `H1` in the
//!   orbital variables, (1.11). `H1` above is (1.11) written back through (1.6)
//!   and (1.7), which is exact. `H0` is the Kepler Hamiltonian in polar
//!   variables; its substitution by (1.4)-(1.7) gives (1.10),
//!   `H0 = -z u_theta^2 L`, which is how it was checked (`tests/tests/paper_references.rs`).
//! - **Meaning of `mu`.** (1.9) and (1.11) make the thrust acceleration `a mu`
//!   and `mu' = a xi mu^2 / c`, so `mu` is `m0/m` (an inverse mass fraction), not
//!   `m/m0`; this is also what makes (4.1) `Phi = c ln mu` the characteristic
//!   velocity, increasing from 0 at departure (5.5).
//! - The canonical equations in polar variables are not printed either; the
//!   generated ones are compared with hand-derived ones in
//!   `tests/tests/paper_equations.rs`.

use costate_macros::hamiltonian;

hamiltonian! {
    /// de Veubeke (1966) polar thrust-coast-thrust transfer: r, theta, u_r, u_theta and mass ratio mu, Hamiltonian (1.9)-(1.11), steering (1.16), GM = 1.
    ///
    /// The relight signal (1.18) is the switching function `relight`; the orbital
    /// parameters z (1.1), A and B (1.3) are boundary functions, so that a polar
    /// arc can be handed to the orbital formulation (`orbital_veubeke`).
    model PolarVeubeke = "polar_veubeke";
    // `orbital_veubeke` is declared as a transformation of this model.
    export source;
    independent t;
    param a, c, xi;
    state r -> lam_r, theta -> lam_theta, u_r -> lam_ur, u_theta -> lam_utheta, mu -> lam_mu;
    // (1.16)
    let lam = sqrt(lam_ur^2 + lam_utheta^2);
    control sin_psi = lam_ur / lam;
    control cos_psi = lam_utheta / lam;
    let h0 = lam_r*u_r + lam_theta*u_theta/r
        + lam_ur*(u_theta^2/r - 1/r^2)
        - lam_utheta*u_r*u_theta/r;
    let h1 = mu*lam_mu/c + lam_ur*sin_psi + lam_utheta*cos_psi;
    // (1.9)
    hamiltonian = h0 + a*xi*mu*h1;
    // (1.18): H1 at the optimal psi; thrust when positive.
    switching relight = lam + mu*lam_mu/c;
    // (1.1) and (1.3)
    boundary inverse_momentum = 1/(r*u_theta);
    boundary a_orb = u_r*sin(theta) + (u_theta - 1/(r*u_theta))*cos(theta);
    boundary b_orb = -u_r*cos(theta) + (u_theta - 1/(r*u_theta))*sin(theta);
    sample r in 0.8..1.6, u_theta in 0.6..1.2, mu in 1.0..2.0;
}
