//! de Veubeke's orbital-parameter formulation with the reduced characteristic
//! velocity as independent variable.
//!
//! B. Fraeijs de Veubeke, *Optimal steering and cutoff-relight programs for
//! orbital transfers*, Astronautica Acta 1966, section 4: Hamiltonian M (4.4) in
//! powered flight (`xi = 1`), state equations (4.5), auxiliary quantities
//! (4.6)-(4.11), adjoint equations (4.13), switching function (4.14), first
//! integral (4.15). Units with GM = 1.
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
//!   as the text says it is. Not used by the model (M is written directly), but
//!   it matters when mapping `lam_mu` of `polar_veubeke` to M.
//! - **(4.14)** prints `dM/dPhi = dM/dPhi(partial) = 1/c - s`. Differentiating
//!   (4.4) in Phi gives `-(1/c) exp(-Phi/c)(lam_t + z u_theta^2 Lambda_theta)/a
//!   = (lambda - M)/c = s/c`; the text's own remark that M increases in powered
//!   flight (`s > 0`) agrees with `s/c`, not with `1/c - s`. The generated
//!   Hamiltonian contains `exp(-phi/c)` explicitly, so its Phi-dependence is
//!   exactly this.
//! - **(4.7), (4.10), (4.11)** print the subscripts of `lambda_{u_r}` as
//!   `u_n`, `u_alpha`, `u_x` (scan errors); **(4.2)** prints `A_theta` for
//!   `Lambda_theta`; the transformation under (1.3) prints `lambda_iota dt +
//!   lambda_sigma dz` for `lam_t dt + lam_z dz`.
//! - **(4.13)** is derived by the paper for open time, `lam_t = 0`, after
//!   eliminating `Lambda_theta` with (4.12). The model keeps `lam_t` and
//!   `Lambda_theta` as variables and differentiates (4.4) itself, so its adjoint
//!   equations equal (4.13) when `lam_t = 0` and stay correct otherwise. The
//!   equation for `Lambda_theta` is not printed (the paper uses (4.15) instead);
//!   the generated one keeps (4.15) constant, which `tests/tests/paper_equations.rs` checks.
//! - (4.5) and (4.13) themselves agree with the derivation from (4.4).

use costate_macros::hamiltonian;

hamiltonian! {
    /// de Veubeke (1966) orbital parameters z, A, B with characteristic velocity Phi as independent variable, Hamiltonian M (4.4) in powered flight, steering (4.11), GM = 1.
    ///
    /// The switching function `s` is (4.14); `polar_first_integral` is the
    /// left-hand side of (4.15), constant along every arc.
    model OrbitalVeubeke = "orbital_veubeke";
    independent phi;
    param a, c;
    state t -> lam_t, theta -> cap_lam_theta, z -> lam_z, a_orb -> lam_a, b_orb -> lam_b;
    // (4.6)-(4.10)
    let u_theta = z + a_orb*cos(theta) + b_orb*sin(theta);
    let lam_ur = lam_a*sin(theta) - lam_b*cos(theta);
    let cap_lam_z = lam_z - (lam_a*cos(theta) + lam_b*sin(theta));
    let lam_utheta = lam_z - (1 + z/u_theta)*cap_lam_z;
    let lam = sqrt(lam_ur^2 + lam_utheta^2);
    // (4.11)
    control sin_psi = lam_ur / lam;
    control cos_psi = lam_utheta / lam;
    // (4.4) with xi = 1
    let time_and_angle = exp(-phi/c)/a*(lam_t + z*u_theta^2*cap_lam_theta);
    hamiltonian = time_and_angle
        + sin_psi*(lam_a*sin(theta) - lam_b*cos(theta))
        + cos_psi*(lam_a*cos(theta) + lam_b*sin(theta)
            + z*(-lam_z + lam_a*cos(theta) + lam_b*sin(theta))/u_theta);
    // (4.14) with M from (4.12): s = lambda - M
    switching s = -time_and_angle;
    // (4.15)
    boundary polar_first_integral = a_orb*lam_b - b_orb*lam_a + cap_lam_theta;
    // (1.2): A^2 + B^2 = z^2 e^2
    boundary eccentricity = sqrt(a_orb^2 + b_orb^2)/z;
    sample z in 0.8..1.2, a_orb in 0.05..0.3, b_orb in 0.05..0.3, c in 0.5..1.5;
}
