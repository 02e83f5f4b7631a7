//! The iteration history a Newton run returns, converged or not.

use std::fmt;

use super::NewtonError;

/// One Newton iteration: the point it started from and the step it took.
#[derive(Debug, Clone, PartialEq)]
pub struct Iteration {
    /// 0 for the initial guess.
    pub index: usize,
    /// Scaled residual norm (Euclidean) at the start of the iteration.
    pub residual_norm: f64,
    /// Scaled norm of the step actually taken (after damping); 0 when none was.
    pub step_norm: f64,
    /// Step length factor accepted by the line search (1 = full Newton step).
    pub damping: f64,
}

/// Everything a Newton run produced: the history, the last accepted point and,
/// unless it converged, why it stopped.
#[derive(Debug, Clone)]
pub struct Report<E> {
    pub unknown_names: Vec<String>,
    pub residual_names: Vec<String>,
    pub iterations: Vec<Iteration>,
    /// Last accepted unknowns (the solution when converged).
    pub x: Vec<f64>,
    /// Unscaled residuals at `x` (empty if the first evaluation failed).
    pub residuals: Vec<f64>,
    /// Scaled residual norm at `x` (infinite if the first evaluation failed).
    pub residual_norm: f64,
    /// `Ok` when the residual norm met the tolerance.
    pub outcome: Result<(), NewtonError<E>>,
}

impl<E> Report<E> {
    pub fn converged(&self) -> bool {
        self.outcome.is_ok()
    }

    /// Number of Newton steps taken (the initial evaluation is not a step).
    pub fn steps(&self) -> usize {
        self.iterations.iter().filter(|i| i.step_norm > 0.0).count()
    }

    /// Value of the unknown called `name` at the last accepted point.
    pub fn unknown(&self, name: &str) -> Option<f64> {
        self.unknown_names
            .iter()
            .position(|n| n == name)
            .map(|i| self.x[i])
    }
}

impl<E: fmt::Display> fmt::Display for Report<E> {
    /// The iteration table, the outcome, then the residuals at the last
    /// accepted point by name: what `costate solve` prints.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{:>4}  {:>12}  {:>12}  {:>8}",
            "iter", "|R|", "|dx|", "damping"
        )?;
        for it in &self.iterations {
            write!(f, "{:>4}  {:>12.4e}  ", it.index, it.residual_norm)?;
            if it.step_norm > 0.0 {
                writeln!(f, "{:>12.4e}  {:>8.4}", it.step_norm, it.damping)?;
            } else {
                writeln!(f, "{:>12}  {:>8}", "-", "-")?;
            }
        }
        match &self.outcome {
            Ok(()) => write!(
                f,
                "converged: residual norm {:.3e} after {} steps",
                self.residual_norm,
                self.steps()
            )?,
            Err(e) => write!(f, "not converged: {e}")?,
        }
        // The residuals by name show which condition is not met.
        for (name, r) in self.residual_names.iter().zip(&self.residuals) {
            write!(f, "\n  {name} = {r:.3e}")?;
        }
        Ok(())
    }
}
