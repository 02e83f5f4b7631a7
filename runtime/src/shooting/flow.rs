//! Arcs whose flow is a closed-form map instead of an integration.
//!
//! Some arcs have an exact solution: a Kepler coast in polar variables is
//! Kepler's equation plus the adjoint of its state map (de Veubeke 1966,
//! section 3, "coasts without integration"). A [`Flow`] supplies that map and
//! its fixed-time Jacobian `Phi = dy(t1)/dy(t0)`; the shooting then carries the
//! sensitivities across the arc as `S(t1) = Phi S(t0)` (the variational
//! equations' solution, which the integrated arc approximates), and the end
//! time enters through `Dy = S + F dt` exactly as for an integrated arc. The
//! arc keeps its model: the model's right-hand side is what `F` is at the
//! boundaries, and what the flow must be the exact solution of (checked by
//! [`Flow::check`] when the arc is planned, and by the tests of every flow).

use crate::Model;

/// The exact flow of a model's arc.
pub trait Flow: Send + Sync {
    /// The name a mission gives it.
    fn name(&self) -> &str;
    /// Why the flow is not the exact flow of `model` with parameters `p`, if
    /// it is not (a coast flow needs the throttle off).
    fn check(&self, model: &dyn Model, p: &[f64]) -> Result<(), String>;
    /// Writes `y(t1)` for `y(t0) = y0` into `y1` and, when asked, the
    /// fixed-time Jacobian `dy(t1)/dy(t0)` (`n x n`, row-major) into `jac`.
    /// A point the closed form does not cover (an unbound orbit) is an error.
    fn map(
        &self,
        t0: f64,
        y0: &[f64],
        t1: f64,
        p: &[f64],
        y1: &mut [f64],
        jac: Option<&mut [f64]>,
    ) -> Result<(), String>;
}
