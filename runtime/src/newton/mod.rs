//! Damped Newton-Raphson for square nonlinear systems `R(x) = 0`.
//!
//! TN D-5117 solves its two-point boundary-value problem by Newton-Raphson on the
//! unknown initial costates and switching times, with the Jacobian from integrated
//! partial derivatives ((26)-(27) and appendix B). This module is the iteration
//! only: it knows nothing of trajectories. A [`System`] names its unknowns and
//! residuals (each with a scale), evaluates the residuals and, on request, their
//! Jacobian. [`solve`] works in scaled variables (`x / scale` and `R / scale`),
//! damps each step by a backtracking line search on the scaled residual norm, and
//! always returns a [`Report`]: the per-iteration history and, when it did not
//! converge, a typed [`NewtonError`]. Nothing here panics on bad input.

mod error;
mod linear;
mod report;
mod solve;
mod system;

pub use error::NewtonError;
pub use report::{Iteration, Report};
pub use solve::{solve, Options};
pub use system::{Residual, System, Unknown};
