//! Reference implementation of NASA TN D-5117 (Teren & Spurlock 1969), written
//! by hand from the printed equations, for comparison with the generated
//! `launch_*` models. Nothing here is derived symbolically: each line is an
//! equation of the paper, cited.
//!
//! Layout (the docs/cli.md contract): phases 1 and 4 use `y = [r, v, mu, lambda]`
//! (12 scalars), phases 2 and 3 `y = [r, v, f, mu, lambda, sigma]` (18 scalars).
//!
//! Corrections to the printed text used here (documented with the models too):
//! none of the equations used below needed one. (B1)-(B4), (B10), (B11), (3a)-(3c),
//! (8), (9) agree with the derivation from
//! `H = lambda.(-Gm r/r^3 + a f) + mu.v + sigma.(omega x f)`.

use crate::vec3::*;

/// Parameters of a launch arc: `Gm`, the thrust acceleration `a(t)` at the
/// instant, the unit normal `n` of the attitude plane (phases 1, 2) and the
/// maximum turning rate `omega_m` (phases 2, 3).
#[derive(Debug, Clone, Copy)]
pub struct Launch {
    pub gm: f64,
    pub a: f64,
    pub n: V3,
    pub omega_max: f64,
}

/// The four phases of table I / appendix B.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Singular planar arc: f from (B10).
    SingularPlanar,
    /// Regular planar arc: f integrated, omega from (9).
    RegularPlanar,
    /// Regular unconstrained arc: f integrated, omega from (8).
    RegularFree,
    /// Singular unconstrained arc: f = lambda-hat (12).
    SingularFree,
}

impl Phase {
    pub fn integrates_f(self) -> bool {
        matches!(self, Phase::RegularPlanar | Phase::RegularFree)
    }
    pub fn dim(self) -> usize {
        if self.integrates_f() {
            18
        } else {
            12
        }
    }
}

/// The variables of one point, unpacked from the contract layout.
struct Vars {
    r: V3,
    v: V3,
    f: Option<V3>,
    mu: V3,
    lambda: V3,
    sigma: Option<V3>,
}

fn unpack(phase: Phase, y: &[f64]) -> Vars {
    if phase.integrates_f() {
        Vars {
            r: part(y, 0),
            v: part(y, 1),
            f: Some(part(y, 2)),
            mu: part(y, 3),
            lambda: part(y, 4),
            sigma: Some(part(y, 5)),
        }
    } else {
        Vars {
            r: part(y, 0),
            v: part(y, 1),
            f: None,
            mu: part(y, 2),
            lambda: part(y, 3),
            sigma: None,
        }
    }
}

/// Thrust direction of the singular arcs: (B10) in phase 1, (12) in phase 4.
fn singular_f(phase: Phase, lambda: V3, n: V3) -> V3 {
    let lh = unit(lambda);
    match phase {
        Phase::SingularPlanar => {
            let c = dot(lh, n);
            scale(1.0 / (1.0 - c * c).sqrt(), sub(lh, scale(c, n)))
        }
        _ => lh,
    }
}

/// Turning vector omega: (9) on the planar arc, (8) on the unconstrained arc.
fn omega(phase: Phase, f: V3, sigma: V3, p: &Launch) -> V3 {
    let fs = cross(f, sigma);
    match phase {
        Phase::RegularPlanar => scale(p.omega_max * dot(fs, p.n).signum(), p.n),
        _ => scale(p.omega_max / norm(fs), fs),
    }
}

/// Closed-loop right-hand side in the contract layout.
pub fn rhs(phase: Phase, y: &[f64], p: &Launch) -> Vec<f64> {
    let x = unpack(phase, y);
    let r = norm(x.r);
    let f = x.f.unwrap_or_else(|| singular_f(phase, x.lambda, p.n));
    // (B1): v' = -Gm r/r^3 + a f, r' = v, lambda' = -mu,
    //       mu' = Gm/r^3 lambda - 3 Gm/r^5 (lambda.r) r.
    let vdot = add(scale(-p.gm / r.powi(3), x.r), scale(p.a, f));
    let rdot = x.v;
    let lambdadot = scale(-1.0, x.mu);
    let mudot = sub(
        scale(p.gm / r.powi(3), x.lambda),
        scale(3.0 * p.gm / r.powi(5) * dot(x.lambda, x.r), x.r),
    );
    match x.sigma {
        None => flat(&[rdot, vdot, mudot, lambdadot]),
        Some(sigma) => {
            let w = omega(phase, f, sigma, p);
            // (2c): f' = omega x f; (3c): sigma' = -a lambda - sigma x omega - rho omega x n,
            // where the rho term vanishes on the planar arc because omega is parallel to n (9),
            // and rho = 0 on the unconstrained arc.
            let fdot = cross(w, f);
            let sigmadot = sub(scale(-p.a, x.lambda), cross(sigma, w));
            flat(&[rdot, vdot, fdot, mudot, lambdadot, sigmadot])
        }
    }
}

/// The linearized equations of appendix B for one perturbation `dy` (same layout):
/// (B2) for r, v, lambda, mu with `delta f` from (B11) (phase 1), from the
/// variation of (12) (phase 4) or integrated by (B3)/(B4) (phases 2, 3).
pub fn linearized(phase: Phase, y: &[f64], dy: &[f64], p: &Launch) -> Vec<f64> {
    let x = unpack(phase, y);
    let d = unpack(phase, dy);
    let gm = p.gm;
    let r = norm(x.r);
    let lam = norm(x.lambda);
    // delta lambda-hat, printed under (B11) and again for phase 4.
    let dlh = sub(
        scale(1.0 / lam, d.lambda),
        scale(dot(d.lambda, x.lambda) / lam.powi(3), x.lambda),
    );
    let df = match (phase, d.f) {
        (_, Some(df)) => df,
        (Phase::SingularPlanar, None) => {
            // (B11)
            let lh = unit(x.lambda);
            let c = dot(lh, p.n);
            let dc = dot(dlh, p.n);
            let s = 1.0 - c * c;
            add(
                scale(1.0 / s.sqrt(), sub(dlh, scale(dc, p.n))),
                scale(c * dc / s.powf(1.5), sub(lh, scale(c, p.n))),
            )
        }
        (_, None) => dlh,
    };
    // (B2), each line solved for the derivative.
    let dv = add(
        sub(
            scale(-gm / r.powi(3), d.r),
            scale(-3.0 * gm / r.powi(5) * dot(x.r, d.r), x.r),
        ),
        scale(p.a, df),
    );
    let dr = d.v;
    let dlambda = scale(-1.0, d.mu);
    let bracket = add(
        add(
            scale(dot(x.r, d.r), x.lambda),
            scale(dot(d.lambda, x.r), x.r),
        ),
        add(
            scale(dot(x.lambda, d.r), x.r),
            scale(dot(x.lambda, x.r), d.r),
        ),
    );
    let dmu = add(
        sub(
            scale(gm / r.powi(3), d.lambda),
            scale(3.0 * gm / r.powi(5), bracket),
        ),
        scale(
            15.0 * gm / r.powi(7) * dot(x.lambda, x.r) * dot(x.r, d.r),
            x.r,
        ),
    );
    match (x.f, x.sigma, d.sigma) {
        (Some(f), Some(sigma), Some(dsigma)) => {
            let w = omega(phase, f, sigma, p);
            let dw = match phase {
                // (9) is piecewise constant: delta omega = 0 away from the switch.
                Phase::RegularPlanar => [0.0; 3],
                _ => {
                    // (B4): delta omega from the variation of (8).
                    let fs = cross(f, sigma);
                    let dfs = add(cross(df, sigma), cross(f, dsigma));
                    let m = norm(fs);
                    scale(
                        p.omega_max,
                        sub(scale(1.0 / m, dfs), scale(dot(fs, dfs) / m.powi(3), fs)),
                    )
                }
            };
            // (B3)/(B4): delta f' = omega x delta f + delta omega x f.
            let dfdot = add(cross(w, df), cross(dw, f));
            // Variation of (3c) (rho omega x n = 0 for omega parallel to n): the paper
            // integrates f x sigma instead of sigma in phase 2 and uses (B6) in phase 3.
            let dsigma_dot = sub(
                sub(scale(-p.a, d.lambda), cross(dsigma, w)),
                cross(sigma, dw),
            );
            flat(&[dr, dv, dfdot, dmu, dlambda, dsigma_dot])
        }
        _ => flat(&[dr, dv, dmu, dlambda]),
    }
}

/// The Jacobian of the closed-loop system from the linearized equations,
/// column by column (`jac[i][j] = d rhs[i] / d y[j]`).
pub fn jacobian(phase: Phase, y: &[f64], p: &Launch) -> Vec<Vec<f64>> {
    let n = phase.dim();
    let mut jac = vec![vec![0.0; n]; n];
    for j in 0..n {
        let mut e = vec![0.0; n];
        e[j] = 1.0;
        let col = linearized(phase, y, &e, p);
        for i in 0..n {
            jac[i][j] = col[i];
        }
    }
    jac
}

/// The Hamiltonian whose canonical equations (with omega and f held fixed) are
/// (2a)-(2c), (3a)-(3c): `-C` of the first integral printed under (16).
pub fn hamiltonian(phase: Phase, y: &[f64], p: &Launch) -> f64 {
    let x = unpack(phase, y);
    let r = norm(x.r);
    let f = x.f.unwrap_or_else(|| singular_f(phase, x.lambda, p.n));
    let mut c = p.gm / r.powi(3) * dot(x.lambda, x.r) - dot(x.mu, x.v) - p.a * dot(x.lambda, f);
    if let Some(sigma) = x.sigma {
        c -= dot(sigma, cross(omega(phase, f, sigma, p), f));
    }
    -c
}

/// The vector of (B5), constant on the unconstrained arcs:
/// `lambda x v + mu x r - f x sigma`.
pub fn b5_vector(phase: Phase, y: &[f64]) -> V3 {
    let x = unpack(phase, y);
    let mut s = add(cross(x.lambda, x.v), cross(x.mu, x.r));
    if let (Some(f), Some(sigma)) = (x.f, x.sigma) {
        s = sub(s, cross(f, sigma));
    }
    s
}

/// (B3), first line: `d/dt (f x sigma) = a lambda x f - omega x (sigma x f)`.
pub fn b3_f_cross_sigma_rate(y: &[f64], p: &Launch) -> V3 {
    let x = unpack(Phase::RegularPlanar, y);
    let (f, sigma) = (x.f.unwrap(), x.sigma.unwrap());
    let w = omega(Phase::RegularPlanar, f, sigma, p);
    sub(scale(p.a, cross(x.lambda, f)), cross(w, cross(sigma, f)))
}
