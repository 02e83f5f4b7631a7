//! Boundary conditions: the residuals of a shooting problem.

use crate::newton::Residual;
use crate::Model;

/// Where along the trajectory a condition is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Point {
    /// Start of arc `i` (after the junction that precedes it).
    Start(usize),
    /// End of arc `i` (before the junction that follows it).
    End(usize),
}

/// Partial derivatives a condition writes (all pre-zeroed).
pub struct ConditionPartials<'b> {
    /// `dc/dy` at the point.
    pub y: &'b mut [f64],
    /// Direct `dc/dz` (for conditions that involve an unknown explicitly).
    pub z: &'b mut [f64],
    /// Explicit `dc/dt`.
    pub t: f64,
}

/// Closure type of a condition: `c(t, y, z)`, filling the partials when asked.
pub type ConditionFn<'a> =
    Box<dyn Fn(f64, &[f64], &[f64], Option<&mut ConditionPartials<'_>>) -> f64 + Send + Sync + 'a>;

/// One named residual `c(t, y, z) = 0` at a point of the trajectory. The shooting
/// system chains its partials with the point's total derivatives:
/// `dc/dz = c_y Dy + c_t Dt + c_z`.
pub struct Condition<'a> {
    pub residual: Residual,
    pub at: Point,
    pub f: ConditionFn<'a>,
}

impl<'a> Condition<'a> {
    pub fn new(
        name: impl Into<String>,
        scale: f64,
        at: Point,
        f: impl Fn(f64, &[f64], &[f64], Option<&mut ConditionPartials<'_>>) -> f64 + Send + Sync + 'a,
    ) -> Self {
        Condition {
            residual: Residual::new(name, scale),
            at,
            f: Box::new(f),
        }
    }

    /// `y[slot] - target`.
    pub fn slot_equals(name: impl Into<String>, at: Point, slot: usize, target: f64) -> Self {
        Condition::new(name, 1.0, at, move |_t, y, _z, d| {
            if let Some(d) = d {
                d.y[slot] = 1.0;
            }
            y[slot] - target
        })
    }

    /// A declared [`Model::function`] of `model` (a generated boundary function,
    /// with its generated gradient) at parameters `params`, equal to `target`.
    pub fn function(
        name: impl Into<String>,
        scale: f64,
        at: Point,
        model: &'a dyn Model,
        k: usize,
        params: Vec<f64>,
        target: f64,
    ) -> Self {
        Condition::new(name, scale, at, move |t, y, _z, d| {
            if let Some(d) = d {
                d.t = model.function_gradient(k, t, y, &params, d.y);
            }
            model.function(k, t, y, &params) - target
        })
    }
}
