//! de Veubeke's orbital-parameter formulation with the polar angle as
//! independent variable: the Hamiltonian L of (1.12).
//!
//! B. Fraeijs de Veubeke, *Optimal steering and cutoff-relight programs for
//! orbital transfers*, Astronautica Acta 1966, section 1: the canonical
//! transformation (1.4)-(1.8) with theta as new independent variable, the
//! Hamiltonian (1.12) with H1 from (1.11), the time equation (1.13) and (1.14).
//! Units with GM = 1.
//!
//! # Variables
//!
//! - Independent: `theta`, the polar angle.
//! - States: time `t`, inverse angular momentum `z` (1.1), `a_orb = A` and
//!   `b_orb = B` (1.2), and the mass ratio `mu` (as in `polar_veubeke`).
//! - Costates: `lam_t`, `lam_z`, `lam_a`, `lam_b`, `lam_mu`.
//! - Parameters: `a`, `c`, and the throttle `xi` (1.9): unlike Phi of section
//!   4, theta advances on coasts too (`dtheta/dt = u_theta/r > 0`), so this
//!   form covers thrust and coast arcs alike.
//!
//! # Derived, not written
//!
//! Declared as a transformation of `polar_veubeke` (`transformation of`):
//! the generator derives the polar momenta in the new variables, which are
//! (1.4)-(1.7) at `L = 0` (the part of `lam_theta` proportional to the new
//! independent variable's momentum `-L` is handled by the derivation), and
//! the Hamiltonian `L = (H + lam_t) / (dtheta/dt)` with `dtheta/dt = u_theta/r
//! = z u_theta^2`, which is (1.12): H0 at `L = 0` vanishes by (1.10).
//! `tests/tests/veubeke_theta_form.rs` compares it with (1.12) and (1.13) as
//! printed, and propagates a powered arc in the three forms.
//!
//! # Deviations from the paper
//!
//! - The canonical transformation above (1.4) prints `lambda_iota dt +
//!   lambda_sigma dz` for `lam_t dt + lam_z dz` (scan errors, as noted in
//!   `orbital_veubeke`).
//! - (1.4)-(1.7) are printed in the new variables; the derived momenta are
//!   written in the old ones where shorter (`r`, `u_theta` as named
//!   auxiliaries), which is the same function.

use costate_macros::hamiltonian;

hamiltonian! {
    /// de Veubeke (1966) orbital parameters z, A, B and mass ratio mu with the polar angle theta as independent variable, Hamiltonian L (1.12), thrust and coast, GM = 1.
    ///
    /// Declared as the canonical transformation of `polar_veubeke` of the
    /// paper's section 1. The switching function `relight` is (1.18).
    model OrbitalVeubekeTheta = "orbital_veubeke_theta";
    transformation of polar_veubeke in crate::polar::polar_veubeke {
        // theta becomes the independent variable, time a state.
        independent theta = theta;
        state t -> lam_t, z -> lam_z, a_orb -> lam_a, b_orb -> lam_b, mu -> lam_mu;
        t = t;
        // (1.1) and (1.3)
        z = 1/(r*u_theta);
        a_orb = u_r*sin(theta) + (u_theta - z)*cos(theta);
        b_orb = -u_r*cos(theta) + (u_theta - z)*sin(theta);
        mu = mu;
        // Orbits of positive angular momentum (theta increases, (1.1) regular);
        // the steering (1.16) needs lambda > 0.
        require r > 0, u_theta > 0, lam_ur^2 + lam_utheta^2 > 0;
        inverse {
            t = t;
            theta = theta;
            mu = mu;
            // (4.6), then (1.1) and (1.3) solved for r and u_r
            u_theta = z + a_orb*cos(theta) + b_orb*sin(theta);
            r = 1/(z*u_theta);
            u_r = a_orb*sin(theta) - b_orb*cos(theta);
            require z > 0, u_theta > 0;
        }
    }
    // (1.18): H1 at the optimal steering; thrust when positive.
    switching relight = lam + mu*lam_mu/c;
    sample z in 0.8..1.2, a_orb in 0.05..0.3, b_orb in 0.05..0.3, mu in 1.0..2.0;
}
