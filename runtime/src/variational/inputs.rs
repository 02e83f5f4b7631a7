//! The hook through which the runtime supplies time-dependent inputs.

/// Writes the time-dependent inputs of a model (its [`ParamKind::Input`]
/// slots of `p`, such as the thrust acceleration `a(t)` of a staged vehicle)
/// before each model evaluation at `t`.
///
/// `fill` receives the whole parameter vector and must write only the input
/// slots ([`Model::param_slot`] finds them); the constants it leaves alone are
/// the propagator's. It is called once per right-hand-side evaluation (a
/// dozen times per step), so it should not allocate. An input that jumps
/// (staging, a throttle switch) must be an arc boundary: the integrator
/// assumes a smooth right-hand side within a propagation.
///
/// [`ParamKind::Input`]: crate::ParamKind::Input
/// [`Model::param_slot`]: crate::Model::param_slot
pub trait Inputs {
    /// Writes the input slots of `p` for time `t`.
    fn fill(&mut self, t: f64, p: &mut [f64]);
}

/// A model without time-dependent inputs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct NoInputs;

impl Inputs for NoInputs {
    #[inline]
    fn fill(&mut self, _t: f64, _p: &mut [f64]) {}
}

impl<F: FnMut(f64, &mut [f64])> Inputs for F {
    #[inline]
    fn fill(&mut self, t: f64, p: &mut [f64]) {
        self(t, p)
    }
}
