//! Tolerances and step-size limits of the adaptive integrator.

use super::IntegrationError;

/// A tolerance given once for every component or per component.
#[derive(Debug, Clone, PartialEq)]
pub enum Tol {
    /// The same value for every error-controlled component.
    Scalar(f64),
    /// One value per error-controlled component (the length must be at least
    /// the number of controlled components).
    Vector(Vec<f64>),
}

impl Tol {
    #[inline]
    pub(crate) fn at(&self, i: usize) -> f64 {
        match self {
            Tol::Scalar(v) => *v,
            Tol::Vector(v) => v[i],
        }
    }

    fn check(&self, controlled: usize, which: &'static str) -> Result<(), IntegrationError> {
        let ok = |v: f64| v.is_finite() && v >= 0.0;
        match self {
            Tol::Scalar(v) if ok(*v) => Ok(()),
            Tol::Vector(v) if v.len() >= controlled && v[..controlled].iter().all(|&x| ok(x)) => {
                Ok(())
            }
            _ => Err(IntegrationError::InvalidTolerance { which }),
        }
    }
}

impl From<f64> for Tol {
    fn from(v: f64) -> Self {
        Tol::Scalar(v)
    }
}

impl From<Vec<f64>> for Tol {
    fn from(v: Vec<f64>) -> Self {
        Tol::Vector(v)
    }
}

/// The Runge-Kutta pair an integrator uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Dormand-Prince 8(5,3), 12 stages per step (first same as last), with
    /// its 7th-order dense output: events, observers with dense output.
    #[default]
    Dop853,
    /// Verner's "most efficient" 9(8) pair, 16 stages per step: fewer
    /// evaluations than DOP853 at tolerances near 1e-13 (see BENCHMARKS.md).
    /// No dense output, so no events: a call with events, or with an
    /// observer that wants dense output, returns
    /// [`IntegrationError::Unsupported`]. [`Options::beta`] applies; the
    /// norm is the plain root-mean-square of the 8th-order estimate (no
    /// blended estimator).
    Vern9,
}

/// Settings of [`Dop853`](super::Dop853).
///
/// The local error of component `i` is measured against
/// `atol_i + rtol_i * max(|y_i(t)|, |y_i(t + h)|)` and a step is accepted when
/// the root-mean-square of the scaled errors (Hairer's DOP853 norm, which blends
/// the 5th- and 3rd-order estimators) is at most 1.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Relative tolerance.
    pub rtol: Tol,
    /// Absolute tolerance.
    pub atol: Tol,
    /// Only components `0..controlled` enter the error norm (`None`: all).
    /// The variational propagator uses this to leave the sensitivities out of
    /// the step-size control.
    pub controlled: Option<usize>,
    /// Splits the controlled components in two blocks, `0..k` and
    /// `k..controlled`, whose error norms are formed separately; a step is
    /// accepted when both are at most 1 (`None`: one norm over all). The
    /// variational propagator uses this so that 100 sensitivity entries do
    /// not dilute the error of 10 states.
    pub norm_split: Option<usize>,
    /// Maximum number of attempted steps (accepted plus rejected) per call.
    pub max_steps: usize,
    /// Largest step magnitude (`None`: the whole interval).
    pub h_max: Option<f64>,
    /// Smallest step magnitude before [`IntegrationError::StepTooSmall`]; a
    /// floor of a few ulps of `t` always applies.
    pub h_min: f64,
    /// First step magnitude (`None`: Hairer's starting-step heuristic).
    pub h_init: Option<f64>,
    /// Safety factor of the step-size controller.
    pub safety: f64,
    /// The step may shrink by at most this factor per step (< 1).
    pub shrink_limit: f64,
    /// The step may grow by at most this factor per step (> 1).
    pub grow_limit: f64,
    /// Hairer's PI (Lund) stabilization exponent `beta` of the step-size
    /// controller, in `[0, 0.1]`: the new step is scaled by
    /// `err^-(1/8 - beta/5) * err_old^beta`. `0` (Hairer's DOP853 default)
    /// uses the current error only; he suggests `0.04` where the controller
    /// oscillates (a step rejected after every accepted one).
    pub beta: f64,
    /// Gustafsson's predictive bound on the step after an accepted one
    /// (on by default): the step is the shorter of the standard
    /// controller's and the one extrapolated from the last two accepted
    /// steps' errors, which avoids the rejections where the error constant
    /// grows from step to step. See `predictive.rs` for the rule and the
    /// numbers; `false` is Hairer's controller alone.
    pub predictive: bool,
    /// The Runge-Kutta pair ([`Method::Dop853`] by default).
    pub method: Method,
}

impl Options {
    /// Scalar relative and absolute tolerances, every other setting at its
    /// default (100 000 steps, Hairer's controller constants).
    pub fn new(rtol: f64, atol: f64) -> Self {
        Options {
            rtol: Tol::Scalar(rtol),
            atol: Tol::Scalar(atol),
            controlled: None,
            norm_split: None,
            max_steps: 100_000,
            h_max: None,
            h_min: 0.0,
            h_init: None,
            safety: 0.9,
            shrink_limit: 0.333,
            grow_limit: 6.0,
            beta: 0.0,
            predictive: true,
            method: Method::Dop853,
        }
    }

    /// Per-component tolerances.
    pub fn with_tolerances(mut self, rtol: impl Into<Tol>, atol: impl Into<Tol>) -> Self {
        self.rtol = rtol.into();
        self.atol = atol.into();
        self
    }

    /// Limits the number of attempted steps.
    pub fn with_max_steps(mut self, max_steps: usize) -> Self {
        self.max_steps = max_steps;
        self
    }

    /// Bounds the step magnitude from above.
    pub fn with_h_max(mut self, h_max: f64) -> Self {
        self.h_max = Some(h_max);
        self
    }

    /// Bounds the step magnitude from below.
    pub fn with_h_min(mut self, h_min: f64) -> Self {
        self.h_min = h_min;
        self
    }

    /// Sets the magnitude of the first step.
    pub fn with_h_init(mut self, h_init: f64) -> Self {
        self.h_init = Some(h_init);
        self
    }

    /// Sets the PI stabilization exponent of the step-size controller.
    pub fn with_beta(mut self, beta: f64) -> Self {
        self.beta = beta;
        self
    }

    /// Turns [`Options::predictive`] on or off.
    pub fn with_predictive(mut self, predictive: bool) -> Self {
        self.predictive = predictive;
        self
    }

    /// Selects the Runge-Kutta pair.
    pub fn with_method(mut self, method: Method) -> Self {
        self.method = method;
        self
    }

    /// Restricts error control to components `0..n`.
    pub fn with_controlled(mut self, n: usize) -> Self {
        self.controlled = Some(n);
        self
    }

    pub(crate) fn validate(&self, dim: usize) -> Result<usize, IntegrationError> {
        let controlled = self.controlled.unwrap_or(dim);
        if controlled > dim {
            return Err(IntegrationError::DimensionMismatch {
                expected: dim,
                got: controlled,
            });
        }
        self.rtol.check(controlled, "rtol")?;
        self.atol.check(controlled, "atol")?;
        let positive = |v: f64| v.is_finite() && v > 0.0;
        if (0..controlled).any(|i| self.rtol.at(i) == 0.0 && self.atol.at(i) == 0.0) {
            return Err(IntegrationError::InvalidTolerance {
                which: "rtol and atol both zero",
            });
        }
        if !(self.h_min.is_finite() && self.h_min >= 0.0)
            || self.h_max.is_some_and(|h| !positive(h))
            || self.h_init.is_some_and(|h| !positive(h))
            || !(self.safety > 0.0 && self.safety < 1.0)
            || !(self.shrink_limit > 0.0 && self.shrink_limit < 1.0)
            || !(self.grow_limit > 1.0 && self.grow_limit.is_finite())
            || !(0.0..=0.1).contains(&self.beta)
        {
            return Err(IntegrationError::InvalidOption);
        }
        Ok(controlled)
    }
}

impl Default for Options {
    /// `rtol = 1e-10`, `atol = 1e-12`.
    fn default() -> Self {
        Options::new(1e-10, 1e-12)
    }
}
