//! Numerical integration of `y' = f(t, y)`: adaptive DOP853 with dense output
//! and event location, adaptive Vern9 (one or four trajectories per call),
//! and a fixed-step RK4 for tests.
//!
//! # Why not a crate
//!
//! The crates available (for example `ode_solvers`) allocate per step or
//! per call, have no direction-aware event location on the dense output, and
//! cannot leave part of the state (the sensitivities) out of the error norm.
//! DOP853 is small enough to own: the coefficients in [`tableau`] are
//! Hairer's, checked by order-condition and convergence-order tests.
//!
//! # Usage
//!
//! ```
//! use costate_runtime::integrate::{Dop853, Event, Options, Stop};
//!
//! // Harmonic oscillator y'' = -y; stop where y falls through zero.
//! let mut sys = |_t: f64, y: &[f64], dy: &mut [f64]| {
//!     dy[0] = y[1];
//!     dy[1] = -y[0];
//! };
//! let mut integrator = Dop853::new(Options::new(1e-12, 1e-12));
//! let mut y = [1.0, 0.0];
//! let mut events = [Event::new(|_t, y: &[f64]| y[0]).falling()];
//! let out = integrator.integrate(&mut sys, 0.0, 10.0, &mut y, &mut events, &mut ()).unwrap();
//! assert_eq!(out.stop, Stop::Event { index: 0 });
//! assert!((out.t - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
//! ```
//!
//! * [`OdeSystem`]: the right-hand side; any `FnMut(t, y, dy)` closure is one.
//! * [`Dop853::integrate`]`(sys, t0, t1, y, events, observer)`: `y` is updated
//!   in place; returns [`Outcome`] (`t` reached, [`Stop`] reason, [`Stats`])
//!   or a typed [`IntegrationError`]. `t1 < t0` integrates backwards.
//! * [`Event`]: `g(t, y)`, a [`Direction`], terminal or not. Crossings are
//!   found by comparing signs at step ends and located by Brent's method on
//!   the 7th-order interpolant to a few ulps of `t`. Two crossings inside one
//!   step cancel and are not seen; bound the step with
//!   [`Options::with_h_max`] if that can happen.
//! * [`Observer`]: called on each accepted step ([`StepView`], with
//!   [`DenseOutput`] when asked for) and each event; `()` observes nothing,
//!   [`Sampler`] samples the solution at given times.
//! * [`Options`]: scalar or vector `rtol`/`atol`, which components are error
//!   controlled, step limits.
//! * [`Rk4`]: fixed steps, no error control.
//! * [`Method::Vern9`] (`Options::with_method`): Verner's 9(8) pair instead
//!   of DOP853, fewer evaluations at tight tolerances; no dense output, so
//!   no events (refused with [`IntegrationError::Unsupported`]).
//! * [`Vern9x4`]: Vern9 on four trajectories at once over
//!   [`F64x4`](crate::lanes::F64x4) lanes ([`OdeSystemX4`],
//!   [`Model::rhs_x4`](crate::Model::rhs_x4)), each lane with its own steps;
//!   used by [`Ensemble`](crate::ensemble::Ensemble) with `Method::Vern9`.
//!   On x86-64 processors with AVX the Vern9 step runs in a copy compiled
//!   for AVX, chosen at run time (same rounding, same results).
//!
//! The integrator owns its workspace (sized to the largest dimension seen):
//! a call allocates nothing once it has run at that dimension.

mod dense;
mod dop853;
mod error;
mod events;
mod lane;
mod observer;
mod options;
#[cfg(test)]
mod order_conditions;
mod predictive;
mod rk4;
mod system;
pub mod tableau;
mod vern9;
mod vern9_kernel;
pub mod vern9_tableau;
mod vern9x4;

pub use dense::DenseOutput;
pub use dop853::{Dop853, Outcome, Stats, Stop};
pub use error::IntegrationError;
pub use events::{Direction, Event};
pub use observer::{Flow, Observer, Sampler, StepView};
pub use options::{Method, Options, Tol};
pub use rk4::Rk4;
pub use system::{OdeSystem, OdeSystemX4};
pub use vern9x4::Vern9x4;
