//! Phase 1 of the launch trajectory of NASA TN D-5117: the singular arc with the
//! thrust direction held in the plane normal to `n`.
//!
//! F. Teren, O. F. Spurlock, *Optimal three dimensional launch vehicle
//! trajectories with attitude and attitude rate constraints*, NASA TN D-5117,
//! 1969: equations of motion (2a), (2b), Euler-Lagrange equations (3a), (3b),
//! singular planar thrust direction (14) = (B10), appendix B (B1), (B2), (B11).
//!
//! # Variables
//!
//! States `r`, `v` (3-vectors, inertial Cartesian) with multipliers `mu` and
//! `lambda` (`lambda` is the primer vector). Parameters: `gm` (the paper's `Gm`),
//! `n` (unit normal of the attitude plane); input `a(t)`, the thrust
//! acceleration profile, "a definite function of time" (2a).
//!
//! # Bolza form and Hamiltonian
//!
//! The paper minimizes `J = t_f` (1a)-(1c) with the Lagrangian
//! `F = lambda.b1 + mu.b2 + sigma.b3 + gamma b4 + rho b5`. Since every constraint
//! `b1..b3` is `x' - (rate)`, `F = lambda.v' + mu.r' + sigma.f' - H` with
//! `H = lambda.(-Gm r/r^3 + a f) + mu.v + sigma.(omega x f) - gamma b4 - rho b5`,
//! and the Euler-Lagrange equations `d/dt dF/dx' = dF/dx` are exactly the
//! canonical equations `x' = dH/dlambda`, `lambda' = -dH/dx`: they give (2a)-(2c)
//! and (3a)-(3c) term by term. The Weierstrass condition (6)-(7), `E >= 0`, reads
//! `H(optimal) >= H(other)`, so the control laws maximize this H. The first
//! integral printed under (16) is `C = -H` (so `C = -1` means `H = 1`).
//! On this arc f is not integrated (no sigma); it is the maximizer of
//! `lambda.f` over unit f normal to n, (14).
//!
//! # Deviations from the paper
//!
//! - None in the equations used here: (2a), (2b), (3a), (3b), (14), (B1), (B2),
//!   (B10), (B11) agree with the derivation (`tests/tests/paper_references.rs`
//!   checks (B2) with (B11) against the derivative of (B1) with (B10)).
//! - (14) and (B10) assume `|n| = 1` (appendix A: "unit normal"); the model uses
//!   (B10) as printed, so `n` must be a unit vector. (The generated checks sample
//!   `n` with `|n| < 1`, where the formula is still smooth.)
//! - The appendix-B junction formulas for the end of this arc (at `t1`), which
//!   the runtime implements, have transcription errors: the expression printed
//!   for `(f-dot)_{t1}^-` has lost its dots (it must be the time derivative of
//!   (B10), `(ld - (ld.n)n)/sqrt(1 - (lh.n)^2) + [lh - (lh.n)n](lh.n)(ld.n)/[1 - (lh.n)^2]^(3/2)`
//!   with `lh` = lambda-hat and `ld` = its rate printed just below), and the
//!   jump it feeds is printed `(delta f)^+ = (delta f)^- + (f^+ - f^-) delta t1`
//!   where a rate difference is meant (f is continuous).
//! - **(B12)** itself prints `(delta x)^+ = (delta x)^- + (x-dot^+ - x-dot^-) delta t`.
//!   The sign is reversed: when the switch moves later by `delta t` the old rate
//!   acts for `delta t` longer, so `(delta x)^+ = (delta x)^- + (x-dot^- - x-dot^+) delta t`
//!   (take `x' = 0` before and `x' = 1` after `t1`: `x = t - t1`, `dx/dt1 = -1`).
//!   The paper's own jump of `delta v` at t3, `+a (f - lambda-hat)^- delta t3`,
//!   has this correct sign; the jump of `delta f` at t1 above and the t3
//!   end-condition partials before (B14) were written with the printed one. The
//!   label (B12) is also used twice. (Runtime matters, not this model's.)

use costate_macros::hamiltonian;

hamiltonian! {
    /// TN D-5117 phase 1, singular planar arc: r, v with multipliers mu, lambda; thrust direction f in the plane normal to n from (14)/(B10).
    ///
    /// Boundary functions: `energy` (the injection energy of (B14)) and
    /// `radius`.
    model LaunchSingularPlanar = "launch_singular_planar";
    independent t;
    param gm;
    param n: vec3;
    input a;
    state r: vec3 -> mu, v: vec3 -> lambda;
    let lam_hat = unit(lambda);
    // (B10)
    control f: vec3 = (lam_hat - dot(lam_hat, n)*n) / sqrt(1 - dot(lam_hat, n)^2);
    hamiltonian = dot(lambda, -gm*r/norm(r)^3 + a*f) + dot(mu, v);
    boundary energy = dot(v, v)/2 - gm/norm(r);
    boundary radius = norm(r);
    sample n in 0.1..0.5;
}
