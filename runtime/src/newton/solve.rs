//! The damped Newton iteration.

use nalgebra::{DMatrix, DVector};

use super::{linear, Iteration, NewtonError, Report, System};

/// Iteration controls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Converged when the scaled residual norm is below this.
    pub tolerance: f64,
    /// Newton steps allowed.
    pub max_iterations: usize,
    /// Smallest step factor the line search tries before giving up.
    pub min_damping: f64,
    /// Largest scaled step norm; longer Newton steps are shortened to it first
    /// (a trust bound that keeps a poor first guess from jumping far away).
    pub max_step: f64,
    /// Sufficient-decrease constant of the Armijo test on `|R|`.
    pub armijo: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            tolerance: 1e-10,
            max_iterations: 50,
            min_damping: 1.0 / 1024.0,
            max_step: f64::INFINITY,
            armijo: 1e-4,
        }
    }
}

/// Solve `R(x) = 0` from `x0`. Always returns a report; see [`Report::outcome`].
///
/// Each iteration evaluates `R` and its Jacobian at the current point, solves the
/// scaled Newton equations, and backtracks (halving) until the scaled residual
/// norm decreases by the Armijo fraction. A trial point where evaluation fails
/// (an event not reached, a non-finite value) counts as no decrease, so the
/// search steps back toward the last good point instead of stopping.
pub fn solve<S: System>(system: &mut S, x0: &[f64], options: &Options) -> Report<S::Error> {
    let unknown_names: Vec<String> = system.unknowns().iter().map(|u| u.name.clone()).collect();
    let residual_names: Vec<String> = system.residuals().iter().map(|r| r.name.clone()).collect();
    let xs: Vec<f64> = system.unknowns().iter().map(|u| u.scale).collect();
    let rs: Vec<f64> = system.residuals().iter().map(|r| r.scale).collect();
    let n = xs.len();
    let mut report = Report {
        unknown_names,
        residual_names,
        iterations: Vec::new(),
        x: x0.to_vec(),
        residuals: Vec::new(),
        residual_norm: f64::INFINITY,
        outcome: Ok(()),
    };
    if let Err(e) = check_setup(&xs, &rs, x0, &report.unknown_names) {
        report.outcome = Err(NewtonError::BadSetup(e));
        return report;
    }

    let mut x = x0.to_vec();
    let mut r = vec![0.0; n];
    let mut jac = vec![0.0; n * n];
    let mut trial = vec![0.0; n];
    let mut r_trial = vec![0.0; n];

    let mut jac_trial = vec![0.0; n * n];
    // Whether `r` and `jac` already hold the values at `x`: the accepted
    // trial was evaluated with its Jacobian (see `speculate` below).
    let mut have_point = false;
    // The last step was a full one: the next full step will likely be
    // accepted too, so its trial point is evaluated with the Jacobian at
    // once and the next iteration need not shoot it again (in the linear
    // tail of a degenerate root every step is full, and this saves a
    // residual-only shot per iteration; the residuals are the same either
    // way, so the path does not change).
    let mut speculate = false;

    let mut iteration = 0;
    loop {
        if !have_point {
            if let Err(source) = system.evaluate(&x, &mut r, Some(&mut jac)) {
                report.outcome = Err(NewtonError::Evaluation { iteration, source });
                return report;
            }
        }
        have_point = false;
        if let Some(i) = r.iter().position(|v| !v.is_finite()) {
            report.outcome = Err(NewtonError::NonFinite {
                iteration,
                what: "residual",
                name: report.residual_names[i].clone(),
            });
            return report;
        }
        let norm = scaled_norm(&r, &rs);
        report.x.clone_from(&x);
        report.residuals.clone_from(&r);
        report.residual_norm = norm;
        if norm < options.tolerance {
            report.iterations.push(Iteration {
                index: iteration,
                residual_norm: norm,
                step_norm: 0.0,
                damping: 0.0,
            });
            return report;
        }
        if iteration == options.max_iterations {
            report.iterations.push(Iteration {
                index: iteration,
                residual_norm: norm,
                step_norm: 0.0,
                damping: 0.0,
            });
            report.outcome = Err(NewtonError::IterationLimit {
                iterations: options.max_iterations,
                residual_norm: norm,
            });
            return report;
        }
        if let Some(k) = jac.iter().position(|v| !v.is_finite()) {
            report.outcome = Err(NewtonError::NonFinite {
                iteration,
                what: "Jacobian entry of residual",
                name: format!(
                    "{}` by `{}",
                    report.residual_names[k / n],
                    report.unknown_names[k % n]
                ),
            });
            return report;
        }

        // Scaled Jacobian: d(R_i / rs_i) / d(x_j / xs_j).
        let a = DMatrix::from_fn(n, n, |i, j| jac[i * n + j] * xs[j] / rs[i]);
        let b = DVector::from_fn(n, |i, _| -r[i] / rs[i]);
        let dz = match linear::solve(a, &b) {
            Ok(dz) => dz,
            Err(rcond) => {
                report.outcome = Err(NewtonError::SingularJacobian { iteration, rcond });
                return report;
            }
        };
        let full = dz.norm();
        let mut alpha = if full > options.max_step {
            options.max_step / full
        } else {
            1.0
        };
        let mut last_error = None;
        let mut first = true;
        let accepted = loop {
            for j in 0..n {
                trial[j] = x[j] + alpha * dz[j] * xs[j];
            }
            let with_jacobian = first && speculate && alpha == 1.0;
            first = false;
            let jt = with_jacobian.then_some(&mut jac_trial[..]);
            match system.evaluate(&trial, &mut r_trial, jt) {
                Ok(()) => {
                    let t = scaled_norm(&r_trial, &rs);
                    if t.is_finite() && t <= (1.0 - options.armijo * alpha) * norm {
                        have_point = with_jacobian;
                        break true;
                    }
                }
                Err(e) => last_error = Some(e.to_string()),
            }
            alpha *= 0.5;
            if alpha < options.min_damping {
                break false;
            }
        };
        if !accepted {
            report.iterations.push(Iteration {
                index: iteration,
                residual_norm: norm,
                step_norm: 0.0,
                damping: 0.0,
            });
            report.outcome = Err(NewtonError::LineSearchFailed {
                iteration,
                residual_norm: norm,
                last_error,
            });
            return report;
        }
        report.iterations.push(Iteration {
            index: iteration,
            residual_norm: norm,
            step_norm: alpha * full,
            damping: alpha,
        });
        x.copy_from_slice(&trial);
        if have_point {
            r.copy_from_slice(&r_trial);
            std::mem::swap(&mut jac, &mut jac_trial);
        }
        speculate = alpha == 1.0;
        iteration += 1;
    }
}

fn scaled_norm(r: &[f64], scale: &[f64]) -> f64 {
    r.iter()
        .zip(scale)
        .map(|(v, s)| (v / s) * (v / s))
        .sum::<f64>()
        .sqrt()
}

fn check_setup(xs: &[f64], rs: &[f64], x0: &[f64], names: &[String]) -> Result<(), String> {
    if xs.len() != rs.len() {
        return Err(format!(
            "{} unknowns but {} residuals (the system must be square)",
            xs.len(),
            rs.len()
        ));
    }
    if xs.is_empty() {
        return Err("no unknowns".into());
    }
    if x0.len() != xs.len() {
        return Err(format!(
            "initial guess has {} values for {} unknowns",
            x0.len(),
            xs.len()
        ));
    }
    for (i, v) in x0.iter().enumerate() {
        if !v.is_finite() {
            return Err(format!("initial guess for `{}` is {v}", names[i]));
        }
    }
    if let Some(s) = xs.iter().chain(rs).find(|s| !(s.is_finite() && **s > 0.0)) {
        return Err(format!("scale {s} is not a positive finite number"));
    }
    Ok(())
}
