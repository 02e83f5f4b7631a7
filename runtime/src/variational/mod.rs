//! Variational propagation: a [`Model`](crate::Model)'s `y` together with its
//! sensitivity matrix, by the model's Jacobian or by central differences.
//!
//! For `y' = F(t, y, p)` the sensitivities `S = dy(t)/d(unknowns)` obey the
//! variational equations `S' = J S` with `J = dF/dy` for state directions,
//! and `S' = J S + dF/dp` for a parameter `p_j` (TN D-5117 appendix B calls
//! their solutions the integrated partial derivatives). [`Propagator`]
//! integrates `z = [y, S]` with [`Dop853`](crate::integrate::Dop853), calling
//! [`Model::rhs_and_jacobian`](crate::Model::rhs_and_jacobian) once per stage.
//!
//! # Usage
//!
//! ```text
//! let mut prop = Propagator::new(&model, &params, Options::new(1e-12, 1e-12))?;
//! let mut y = y0.clone();
//! let mut phi = vec![0.0; dim * dim];               // column-major
//! let out = prop.propagate_stm(t0, t1, &mut y, &mut phi, &mut [])?;
//! // dim x k: k seeded directions, then parameter columns for p[2] and p[3]
//! let mut s = seeds;                                // dim * (k + 2)
//! prop.propagate_sensitivities(t0, t1, &mut y, &mut s, &[2, 3], &mut events, &mut ())?;
//! // the same partials by central differences of whole propagations
//! prop.finite_differences(t0, t1, &y0, Some(&dirs), &[2, 3], Differences::central(1e-6), &mut [], &mut y1, &mut s_fd)?;
//! ```
//!
//! * Time-dependent inputs come through [`Inputs`]: `fill(t, p)` runs before
//!   every model evaluation; [`NoInputs`] for none, or any `FnMut(t, &mut p)`.
//! * By default only `y` is error-controlled
//!   ([`SensitivityControl::StateOnly`]); then `S` is exactly the derivative
//!   of the discrete map the integrator computes. `Include` adds the
//!   sensitivity entries to the error norm.
//! * Events see `z = [y, S]` (the first `dim` entries are `y`), so at a
//!   terminal event the caller has `S` there for the `dt = -dg/g'` correction.
//! * [`central_differences`] differentiates any vector function by central
//!   differences (for whole multi-arc trajectories).

mod finite_difference;
mod inputs;
mod propagator;
mod system;

pub use finite_difference::central_differences;
pub use inputs::{Inputs, NoInputs};
pub use propagator::{DifferenceOrder, Differences, Propagator, SensitivityControl};
