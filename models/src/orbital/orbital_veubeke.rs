//! de Veubeke's orbital-parameter formulation with the reduced characteristic
//! velocity as independent variable.
//!
//! B. Fraeijs de Veubeke, *Optimal steering and cutoff-relight programs for
//! orbital transfers*, Astronautica Acta 1966, section 4: Hamiltonian M (4.4) in
//! powered flight (`xi = 1`), state equations (4.5), auxiliary quantities
//! (4.6)-(4.11), adjoint equations (4.13), switching function (4.14), first
//! integral (4.15). Units with GM = 1.
//!
//! # Derived, not written
//!
//! The model is declared as de Veubeke's canonical transformation of
//! `polar_veubeke` (`transformation of polar_veubeke`): the new coordinates in
//! the polar ones, (1.1), (1.3), (4.1), and their inverse, (4.6) and the lines
//! below it. The generator derives the rest (`costate_codegen::model::transform`):
//! the polar momenta in the new variables through the transpose of the
//! Jacobian, which are (4.7)-(4.10) (`lam_ur`, `lam_utheta`, ... appear as
//! named auxiliaries in `costate audit orbital_veubeke`); the Hamiltonian
//! `M = (H + lam_t) / (dPhi/dt)` with `dPhi/dt = a xi mu`, which is (4.4) with
//! `xi = 1`; and the maps of points both ways (`OrbitalVeubekeMap`), which
//! `costate map` uses. The hand-written model it replaces is kept as a test
//! fixture and the two are compared (`tests/tests/transformed_orbital_veubeke.rs`).
//!
//! # Variables
//!
//! - Independent: `phi`, the reduced characteristic velocity `Phi = c ln mu` (4.1).
//! - States: time `t`, polar angle `theta`, inverse angular momentum `z` (1.1),
//!   and `a_orb = A = z e cos theta_0`, `b_orb = B = z e sin theta_0` (1.2).
//! - Costates: `lam_t`, `cap_lam_theta` (the paper's capital `Lambda_theta`,
//!   conjugate to theta after the transformation of section 4), `lam_z`, `lam_a`,
//!   `lam_b`.
//! - Parameters: `a` (thrust acceleration at departure), `c` (jet velocity).
//!
//! # Deviations from the paper
//!
//! - **(4.3)** prints `M = -(1/a) mu lam_mu`. The canonical transformation above
//!   it, `lam_mu d mu - L d theta = Lambda_theta d theta - M d Phi` with
//!   `d Phi = c d mu / mu` from (4.1), gives `M = -(1/c) mu lam_mu`. Only `1/c`
//!   makes `s = lambda - M` (4.14) the relight signal (1.18), `lambda + mu lam_mu / c`,
//!   as the text says it is. The generator derives it: the costate map gives
//!   `lam_mu = (dPhi/dmu) p_Phi = (c/mu) p_Phi` with `p_Phi = -M`.
//! - **(4.14)** prints `dM/dPhi = dM/dPhi(partial) = 1/c - s`. Differentiating
//!   (4.4) in Phi gives `-(1/c) exp(-Phi/c)(lam_t + z u_theta^2 Lambda_theta)/a
//!   = (lambda - M)/c = s/c`; the text's own remark that M increases in powered
//!   flight (`s > 0`) agrees with `s/c`, not with `1/c - s`. The derived
//!   Hamiltonian depends on Phi through `mu = exp(Phi/c)` of the inverse, so
//!   its Phi-dependence is exactly this.
//! - **(4.7), (4.10), (4.11)** print the subscripts of `lambda_{u_r}` as
//!   `u_n`, `u_alpha`, `u_x` (scan errors); **(4.2)** prints `A_theta` for
//!   `Lambda_theta`; the transformation under (1.3) prints `lambda_iota dt +
//!   lambda_sigma dz` for `lam_t dt + lam_z dz`.
//! - **(4.13)** is derived by the paper for open time, `lam_t = 0`, after
//!   eliminating `Lambda_theta` with (4.12). The model keeps `lam_t` and
//!   `Lambda_theta` as variables and differentiates the derived (4.4), so its adjoint
//!   equations equal (4.13) when `lam_t = 0` and stay correct otherwise. The
//!   equation for `Lambda_theta` is not printed (the paper uses (4.15) instead);
//!   the generated one keeps (4.15) constant, which `tests/tests/paper_equations.rs` checks.
//! - (4.5) and (4.13) themselves agree with the derivation from (4.4).

use costate_macros::hamiltonian;

hamiltonian! {
    /// de Veubeke (1966) orbital parameters z, A, B with characteristic velocity Phi as independent variable, Hamiltonian M (4.4) in powered flight, steering (4.11), GM = 1.
    ///
    /// Declared as the canonical transformation of `polar_veubeke` of the
    /// paper's section 4. The switching function `s` is (4.14);
    /// `polar_first_integral` is the left-hand side of (4.15), constant along
    /// every arc.
    model OrbitalVeubeke = "orbital_veubeke";
    transformation of polar_veubeke in crate::polar::polar_veubeke {
        // Powered flight: Phi is no independent variable on a coast (dPhi/dt = a xi mu).
        param xi = 1;
        // (4.1)
        independent phi = c*ln(mu);
        state t -> lam_t, theta -> cap_lam_theta, z -> lam_z, a_orb -> lam_a, b_orb -> lam_b;
        // Time becomes a state; theta stays.
        t = t;
        theta = theta;
        // (1.1) and (1.3)
        z = 1/(r*u_theta);
        a_orb = u_r*sin(theta) + (u_theta - z)*cos(theta);
        b_orb = -u_r*cos(theta) + (u_theta - z)*sin(theta);
        // Orbits of positive angular momentum; (4.1) and (4.4) need mu, a, c > 0;
        // the steering (1.16) needs lambda > 0.
        require r > 0, u_theta > 0, mu > 0, a > 0, c > 0, lam_ur^2 + lam_utheta^2 > 0;
        inverse {
            t = t;
            theta = theta;
            // (4.1)
            mu = exp(phi/c);
            // (4.6), then (1.1) and (1.3) solved for r and u_r
            u_theta = z + a_orb*cos(theta) + b_orb*sin(theta);
            r = 1/(z*u_theta);
            u_r = a_orb*sin(theta) - b_orb*cos(theta);
            require z > 0, u_theta > 0, a > 0, c > 0;
        }
    }
    // (4.4) with xi = 1, as the paper prints it (exp(-Phi/c) = 1/mu by (4.1);
    // the (4.3) correction, 1/c for 1/a, is already in): the Kepler part of H0 vanishes in z, A, B ((1.10)),
    // which leaves the time and angle term. The generator derives M itself and
    // uses this form only because the two agree, with every canonical
    // equation, at sample points (the audit says how closely).
    hamiltonian = (lam_t + z*u_theta^2*cap_lam_theta)/(a*mu)
        + sin_psi*(lam_a*sin(theta) - lam_b*cos(theta))
        + cos_psi*(lam_a*cos(theta) + lam_b*sin(theta)
            + z*(-lam_z + lam_a*cos(theta) + lam_b*sin(theta))/u_theta);
    // (4.14): s = lambda - M, with M = (H0 + lam_t)/(a mu) + lambda at the
    // optimal steering (4.11); h0 is the polar H0, here in the new variables.
    switching s = -(h0 + lam_t)/(a*mu);
    // (4.15)
    boundary polar_first_integral = a_orb*lam_b - b_orb*lam_a + cap_lam_theta;
    // (1.2): A^2 + B^2 = z^2 e^2
    boundary eccentricity = sqrt(a_orb^2 + b_orb^2)/z;
    sample z in 0.8..1.2, a_orb in 0.05..0.3, b_orb in 0.05..0.3, c in 0.5..1.5;
}
