//! One arc: a model, its parameters and inputs, and how it ends.

use super::Flow;
use crate::integrate::Direction;
use crate::Model;

/// Time-dependent inputs (such as the thrust acceleration `a(t)` of a staged
/// vehicle): writes the model's input slots of the whole parameter vector `p`
/// for time `t` (the [`crate::variational::Inputs`] convention; the constants
/// must be left alone). Called before every right-hand-side evaluation, so it
/// must not allocate.
pub type Inputs<'a> = &'a (dyn Fn(f64, &mut [f64]) + Send + Sync);

/// A scalar function `g(t, y, p)` that ends an arc when it crosses zero, when it
/// is not one of the model's declared functions.
pub trait EventFunction: Send + Sync {
    fn value(&self, t: f64, y: &[f64], p: &[f64]) -> f64;
    /// Writes `dg/dy` into `grad` (all `y.len()` entries) and returns `dg/dt`.
    fn gradient(&self, t: f64, y: &[f64], p: &[f64], grad: &mut [f64]) -> f64;
    /// Writes `dg/dp` into `grad` (all `p.len()` entries) and returns `true`, or
    /// returns `false` (the default) to have it differenced.
    fn param_gradient(&self, _t: f64, _y: &[f64], _p: &[f64], _grad: &mut [f64]) -> bool {
        false
    }
}

/// An [`EventFunction`] from two closures: the value `g(t, y, p)` and the
/// gradient (writes `dg/dy`, returns `dg/dt`).
pub struct EventClosures<V, G>(pub V, pub G);

impl<V, G> EventFunction for EventClosures<V, G>
where
    V: Fn(f64, &[f64], &[f64]) -> f64 + Send + Sync,
    G: Fn(f64, &[f64], &[f64], &mut [f64]) -> f64 + Send + Sync,
{
    fn value(&self, t: f64, y: &[f64], p: &[f64]) -> f64 {
        (self.0)(t, y, p)
    }
    fn gradient(&self, t: f64, y: &[f64], p: &[f64], grad: &mut [f64]) -> f64 {
        grad.fill(0.0);
        (self.1)(t, y, p, grad)
    }
}

/// The event surface of an event-ended arc.
#[derive(Clone, Copy)]
pub enum Surface<'a> {
    /// A declared [`Model::function`] of the arc's model, by index.
    Function(usize),
    /// Any other function with its gradient.
    Custom(&'a dyn EventFunction),
}

impl Surface<'_> {
    pub(crate) fn value(&self, model: &dyn Model, t: f64, y: &[f64], p: &[f64]) -> f64 {
        match self {
            Surface::Function(k) => model.function(*k, t, y, p),
            Surface::Custom(g) => g.value(t, y, p),
        }
    }

    pub(crate) fn gradient(
        &self,
        model: &dyn Model,
        t: f64,
        y: &[f64],
        p: &[f64],
        grad: &mut [f64],
    ) -> f64 {
        match self {
            Surface::Function(k) => model.function_gradient(*k, t, y, p, grad),
            Surface::Custom(g) => g.gradient(t, y, p, grad),
        }
    }

    /// `dg/dp` into `grad` if the surface provides it (see
    /// [`Model::function_param_gradient`]).
    pub(crate) fn param_gradient(
        &self,
        model: &dyn Model,
        t: f64,
        y: &[f64],
        p: &[f64],
        grad: &mut [f64],
    ) -> bool {
        match self {
            Surface::Function(k) => model.function_param_gradient(*k, t, y, p, grad),
            Surface::Custom(g) => g.param_gradient(t, y, p, grad),
        }
    }
}

/// How an arc ends.
#[derive(Clone, Copy)]
pub enum End<'a> {
    /// At a fixed value of the independent variable.
    At(f64),
    /// At the value of Newton unknown `z[index]` (a switching time).
    Unknown(usize),
    /// At the first crossing of `surface` in `direction` before `t_max`; not
    /// reaching it is [`ShootingError::EventNotReached`](super::ShootingError).
    Event {
        surface: Surface<'a>,
        direction: Direction,
        t_max: f64,
    },
}

/// One arc of a multi-arc problem.
#[derive(Clone)]
pub struct Arc<'a> {
    pub model: &'a dyn Model,
    /// The full parameter vector `p` (`model.n_params()` scalars); input slots are
    /// overwritten by `inputs` before each evaluation.
    pub params: Vec<f64>,
    pub inputs: Option<Inputs<'a>>,
    /// Parameters that are Newton unknowns: `(slot in p, unknown index)`.
    /// Their sensitivity columns are forced by `dF/dp` on this arc.
    pub param_unknowns: Vec<(usize, usize)>,
    pub end: End<'a>,
    /// A closed-form flow that replaces the integration ([`Flow`]); the arc
    /// must then end at a time (fixed or unknown), not on an event.
    pub flow: Option<&'a dyn Flow>,
}

impl<'a> Arc<'a> {
    pub fn new(model: &'a dyn Model, params: Vec<f64>, end: End<'a>) -> Self {
        Arc {
            model,
            params,
            inputs: None,
            param_unknowns: Vec::new(),
            end,
            flow: None,
        }
    }

    pub fn with_inputs(mut self, inputs: Inputs<'a>) -> Self {
        self.inputs = Some(inputs);
        self
    }

    /// Replaces the integration of this arc by the closed-form `flow`.
    pub fn with_flow(mut self, flow: &'a dyn Flow) -> Self {
        self.flow = Some(flow);
        self
    }

    /// Makes parameter `slot` of this arc equal to unknown `z[unknown]`.
    pub fn with_param_unknown(mut self, slot: usize, unknown: usize) -> Self {
        self.param_unknowns.push((slot, unknown));
        self
    }
}
