//! Variational propagation: a [`Model`](crate::Model)'s `y` together with its
//! sensitivity matrix, by the model's Jacobian or by central differences.
//!
//! For `y' = F(t, y, p)` the sensitivities `S = dy(t)/d(unknowns)` obey the
//! variational equations `S' = J S` with `J = dF/dy` for state directions,
//! and `S' = J S + dF/dp` for a parameter `p_j` (TN D-5117 appendix B calls
//! their solutions the integrated partial derivatives). [`Propagator`]
//! integrates `z = [y, S]` with [`Dop853`](crate::integrate::Dop853), calling
//! [`Model::jacobian_times`](crate::Model::jacobian_times) once per stage
//! (generated models apply only the nonzero Jacobian entries to `S`).
//!
//! # Usage
//!
//! A harmonic oscillator with costates, `H = lam_x v - w^2 lam_v x`, whose
//! state transition matrix is known in closed form:
//!
//! ```
//! use costate_runtime::integrate::Options;
//! use costate_runtime::variational::{Differences, Propagator};
//! # use costate_runtime::{ControlInfo, FunctionInfo, Model, ParamInfo, ParamKind, Shape, StateInfo};
//! # struct Oscillator;
//! # impl Model for Oscillator {
//! #     fn name(&self) -> &'static str { "oscillator" }
//! #     fn independent(&self) -> &'static str { "t" }
//! #     fn states(&self) -> &'static [StateInfo] {
//! #         &[StateInfo { name: "x", costate: "lam_x", shape: Shape::Scalar },
//! #           StateInfo { name: "v", costate: "lam_v", shape: Shape::Scalar }]
//! #     }
//! #     fn parameters(&self) -> &'static [ParamInfo] {
//! #         &[ParamInfo { name: "w2", shape: Shape::Scalar, kind: ParamKind::Constant }]
//! #     }
//! #     fn controls(&self) -> &'static [ControlInfo] { &[] }
//! #     fn functions(&self) -> &'static [FunctionInfo] { &[] }
//! #     fn order(&self) -> &'static [&'static str] { &["x", "v", "lam_x", "lam_v"] }
//! #     fn param_order(&self) -> &'static [&'static str] { &["w2"] }
//! #     fn rhs(&self, _t: f64, y: &[f64], p: &[f64], dy: &mut [f64]) {
//! #         dy.copy_from_slice(&[y[1], -p[0] * y[0], p[0] * y[3], -y[2]]);
//! #     }
//! #     fn jacobian(&self, _t: f64, _y: &[f64], p: &[f64], j: &mut [f64]) {
//! #         j.fill(0.0);
//! #         j[1] = 1.0; j[4] = -p[0]; j[2 * 4 + 3] = p[0]; j[3 * 4 + 2] = -1.0;
//! #     }
//! #     fn param_jacobian(&self, _t: f64, y: &[f64], _p: &[f64], j: &mut [f64]) {
//! #         j.copy_from_slice(&[0.0, -y[0], y[3], 0.0]);
//! #     }
//! #     fn hamiltonian(&self, _t: f64, y: &[f64], p: &[f64]) -> f64 {
//! #         y[2] * y[1] - p[0] * y[3] * y[0]
//! #     }
//! #     fn control_values(&self, _t: f64, _y: &[f64], _p: &[f64], _u: &mut [f64]) {}
//! #     fn function(&self, _k: usize, _t: f64, _y: &[f64], _p: &[f64]) -> f64 { 0.0 }
//! #     fn function_gradient(&self, _k: usize, _t: f64, _y: &[f64], _p: &[f64], g: &mut [f64]) -> f64 {
//! #         g.fill(0.0);
//! #         0.0
//! #     }
//! # }
//! let (w, t1) = (2.0_f64, 1.3);
//! let y0 = [1.0, 0.0, 0.3, -0.2]; // x, v, lam_x, lam_v
//! let mut prop = Propagator::new(&Oscillator, &[w * w], Options::new(1e-12, 1e-12))?;
//!
//! // Full STM, column-major (column j = dy(t1)/dy0_j).
//! let mut y = y0;
//! let mut phi = [0.0; 16];
//! prop.propagate_stm(0.0, t1, &mut y, &mut phi, &mut [])?;
//! assert!((phi[0] - (w * t1).cos()).abs() < 1e-10); // dx/dx0
//! assert!((phi[4] - (w * t1).sin() / w).abs() < 1e-10); // dx/dv0
//!
//! // One seeded direction plus the parameter column d y / d w2 (started at 0).
//! let mut y = y0;
//! let mut s = [1.0, 0.0, 0.0, 0.0, /* parameter column: */ 0.0, 0.0, 0.0, 0.0];
//! prop.propagate_sensitivities(0.0, t1, &mut y, &mut s, &[0], &mut [], &mut ())?;
//! // x = cos(sqrt(w2) t): dx/dw2 = -t sin(w t) / (2 w)
//! assert!((s[4] + t1 * (w * t1).sin() / (2.0 * w)).abs() < 1e-9);
//!
//! // The same partials by central differences of whole propagations.
//! let (mut y_fd, mut s_fd) = ([0.0; 4], [0.0; 8]);
//! let dirs = [1.0, 0.0, 0.0, 0.0];
//! prop.finite_differences(0.0, t1, &y0, Some(&dirs), &[0], Differences::central(1e-5),
//!                         &mut [], &mut y_fd, &mut s_fd)?;
//! assert!((s_fd[4] - s[4]).abs() < 1e-8);
//! # Ok::<(), costate_runtime::integrate::IntegrationError>(())
//! ```
//!
//! * Time-dependent inputs come through [`Inputs`]: `fill(t, p)` runs before
//!   every model evaluation; [`NoInputs`] for none, or any `FnMut(t, &mut p)`.
//! * By default the sensitivities are error-controlled with 100 times the
//!   state's tolerances ([`SensitivityControl::Scaled`]; on the max-radius
//!   transfer at 1e-12 that costs 1.3x an uncontrolled propagation and
//!   makes the STM 6x more accurate, see BENCHMARKS.md).
//!   [`SensitivityControl::StateOnly`] lets `S` ride on the steps `y`
//!   chooses: it is then the exact derivative of the Runge-Kutta map with
//!   that step sequence held fixed ("internal differentiation"), accurate to
//!   far less than `y` (6e-10 against 4e-12 there). `Include` sets the
//!   sensitivities' tolerances explicitly.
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
