//! Why a Newton iteration stopped without converging.

use std::fmt;

/// A typed failure; the [`Report`](super::Report) that carries it also holds the
/// iteration history up to the failure.
#[derive(Debug, Clone, PartialEq)]
pub enum NewtonError<E> {
    /// The system is not square, a scale is not a positive finite number, or the
    /// initial guess has the wrong length or a non-finite entry.
    BadSetup(String),
    /// The residual function failed (at the initial guess, or at an accepted
    /// point when the Jacobian was requested).
    Evaluation { iteration: usize, source: E },
    /// A residual or Jacobian entry is NaN or infinite.
    NonFinite {
        iteration: usize,
        what: &'static str,
        name: String,
    },
    /// The scaled Jacobian is singular to working precision (`rcond` is the ratio
    /// of the smallest to the largest LU pivot magnitude).
    SingularJacobian { iteration: usize, rcond: f64 },
    /// No step length down to the minimum reduced the residual norm.
    LineSearchFailed {
        iteration: usize,
        residual_norm: f64,
        last_error: Option<String>,
    },
    /// The iteration limit was reached before the tolerance.
    IterationLimit {
        iterations: usize,
        residual_norm: f64,
    },
}

impl<E: fmt::Display> fmt::Display for NewtonError<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NewtonError::BadSetup(m) => write!(f, "bad Newton setup: {m}"),
            NewtonError::Evaluation { iteration, source } => {
                write!(
                    f,
                    "residual evaluation failed at iteration {iteration}: {source}"
                )
            }
            NewtonError::NonFinite {
                iteration,
                what,
                name,
            } => write!(f, "non-finite {what} `{name}` at iteration {iteration}"),
            NewtonError::SingularJacobian { iteration, rcond } => write!(
                f,
                "singular Jacobian at iteration {iteration} (pivot ratio {rcond:.3e})"
            ),
            NewtonError::LineSearchFailed {
                iteration,
                residual_norm,
                last_error,
            } => {
                write!(
                    f,
                    "line search failed at iteration {iteration} (residual norm {residual_norm:.3e})"
                )?;
                if let Some(e) = last_error {
                    write!(f, "; last trial: {e}")?;
                }
                Ok(())
            }
            NewtonError::IterationLimit {
                iterations,
                residual_norm,
            } => write!(
                f,
                "no convergence in {iterations} iterations (residual norm {residual_norm:.3e})"
            ),
        }
    }
}

impl<E: fmt::Display + fmt::Debug> std::error::Error for NewtonError<E> {}
