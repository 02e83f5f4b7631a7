//! Multi-arc shooting: arcs, junctions, and the sensitivities that cross them.
//!
//! A [`Problem`] is an initial state `y0(z)` at a fixed `t0` followed by a
//! sequence of [`Arc`]s, each with its own model, parameters and inputs, joined
//! by [`Junction`] maps. `z` are the Newton unknowns (initial costates,
//! switching times, jump multipliers, ...). An arc ends at a fixed time, at a
//! time that is itself an unknown, or on an event `g(t, y) = 0` ([`End`]).
//! [`Problem::shoot`] integrates the arcs and, on request, the sensitivities
//! `dy/dz` with them, and returns a [`Trajectory`] whose arc boundaries carry
//! *total* derivatives: how the state at the (moving) boundary changes with `z`.
//! [`ShootingSystem`] turns a problem plus named boundary [`Condition`]s into a
//! [`newton::System`](crate::newton::System).
//!
//! # Usage
//!
//! ```text
//! // y0(z): writes the initial state and, when asked, dy0/dz (dim x k, row-major).
//! let initial = Box::new(|z: &[f64], y: &mut [f64], d: Option<&mut [f64]>| { ... });
//! let mut problem = Problem::single(0.0, initial,
//!     Arc::new(&powered, p_powered, End::Unknown(4)), 5, Options::new(1e-12, 1e-12));
//! problem.arcs.push(Arc::new(&coast, p_coast, End::Event {
//!     surface: Surface::Function(k), direction: Direction::Falling, t_max: 40.0 }));
//! problem.junctions.push(Box::new(Select { sources: drop_mass }));
//! let traj = problem.shoot(&z, true)?;          // boundaries with dt/dz and Dy/dz
//! let conditions = vec![Condition::slot_equals("u(tf)", Point::End(1), 2, 0.0), ...];
//! let mut system = ShootingSystem::new(problem, unknowns, conditions);
//! let report = newton::solve(&mut system, &guess, &newton::Options::default());
//! ```
//!
//! Worked examples: `runtime/tests/arcs_sensitivities.rs` (every end and
//! junction kind against central differences), `runtime/tests/newton_multi_arc.rs`
//! (Newton through a junction and an event) and the `max-radius` mission in
//! `costate-models`.
//!
//! An arc with a closed-form [`Flow`] (a Kepler coast) is not integrated: its
//! end is the flow's map and its fixed-time sensitivity `Phi S` with the
//! flow's Jacobian `Phi` (see [`Flow`]).
//!
//! # How sensitivities cross arc boundaries
//!
//! Inside an arc the fixed-time sensitivity `S = dy/dz` obeys the variational
//! equations `S' = A S` with `A = dF/dy` (the model's closed-loop Jacobian),
//! plus the forcing `dF/dp` in the column of an unknown that is a parameter of
//! the arc ([`Arc::with_param_unknown`]); the
//! [`variational::Propagator`](crate::variational::Propagator) integrates them
//! with the state, error control on the state only unless
//! [`Problem::control_sensitivities`] is set.
//! At the end time `t_e(z)` of an arc the total derivative of the state there is
//!
//! `Dy_e = S(t_e) + F^-(t_e) Dt_e`,
//!
//! where `Dt_e` is `0` for a fixed end, the unit row `e_j` when the end is
//! unknown `z_j`, and, for an event `g(t, y) = 0` (TN D-5117, the `delta t_f`
//! of (B14)),
//!
//! `Dt_e = -(dg/dy . S(t_e)) / g'`, with `g' = dg/dt + dg/dy . F^-`
//!
//! (plus `-(dg/dp dp/dz) / g'` when a parameter of the arc is an unknown; `dg/dp`
//! is the exact [`Model::function_param_gradient`](crate::Model::function_param_gradient)
//! of generated models, or [`EventFunction::param_gradient`], and a central
//! difference of `g` in `p` only when the surface provides none). A grazing crossing (`g'` zero to rounding) is
//! [`ShootingError::TangentialEvent`].
//!
//! A junction `y+ = J(t, y-, z)` maps that to `Dy+ = J_y Dy_e + J_t Dt_e + J_z`,
//! and the next arc starts from the fixed-time sensitivity
//!
//! `S+ = Dy+ - F^+ Dt_e`.
//!
//! With the identity junction this is `S+ = S- + (F^- - F^+) Dt_e`: TN D-5117
//! (B12). **Sign:** (B12) is printed as `(dx)+ = (dx)- + (x'+ - x'-) dt`; a
//! perturbed trajectory whose switch comes `dt` later follows the old law for
//! `dt` longer, which gives `(x'- - x'+) dt`, and this is the sign the paper
//! itself uses in its worked instance at `t3`,
//! `(dv)+ = (dv)- + a (f - lambda-hat)- dt3` (before `t3`, `v' = a f + G`; after,
//! `v' = a lambda-hat + G`). The code follows the derivation; the tests compare
//! it with central finite differences of whole trajectories.

mod arc;
mod condition;
mod crossing;
mod error;
mod flow;
mod flow_run;
mod junction;
mod problem;
mod propagate;
mod record;
mod system;
mod trajectory;

pub use arc::{Arc, End, EventClosures, EventFunction, Inputs, Surface};
pub use condition::{Condition, ConditionPartials, Point};
pub use error::ShootingError;
pub use flow::Flow;
pub use junction::{Junction, Map, Select, Source};
pub use problem::{InitialState, Problem};
pub use record::{ArcObserver, Recorder, Sample};
pub use system::{PartialsMode, ShootingSystem};
pub use trajectory::{ArcRun, Boundary, Trajectory};
